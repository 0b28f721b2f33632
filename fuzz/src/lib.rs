//! The per-input logic of the fuzz targets, in small functions so that an API change in the
//! crates under test touches one place. Each function returns quietly on input the library
//! refuses (that is correct behaviour) and panics when the library misbehaves: libFuzzer
//! reports the panic as a crash and saves the input.
//!
//! What counts as misbehaviour:
//! - any panic, abort, overflow (the build enables overflow checks and debug assertions),
//!   a run over libFuzzer's `-timeout` or over its `-rss_limit_mb`;
//! - a static plan whose path `World::path_defect` rejects, that does not run from start to
//!   goal, or whose length is not finite; a path from one planner when the exact optimum
//!   (`Visgraph`) says there is none, or shorter than that optimum; "no path" from an exact
//!   planner (the paper's search, the optimum) when another exact planner found one; a plan
//!   whose own self-check failed (`Plan::self_check_failed`);
//! - a simulation report or trace with a NaN or infinite number (serialised as `null`; the
//!   optional figures are checked on the values themselves, where `None` and NaN differ), a
//!   prediction missing for an obstacle that is present, a controller of ours breaking the
//!   harness's contract, a trace that does not round-trip through JSON, that `check_trace`
//!   rejects as not belonging to its own scenario, or that the replay cannot draw;
//! - on small bounded scenes, a space-time reference trajectory that the judge finds
//!   colliding, that arrives sooner than the straight line at v0, that breaks the contract, or
//!   that the search itself rejects (`NoTrajectory::Rejected`).

use ppide_astar::GridAstar;
use ppide_geometry::{DVec2, World, path_length};
use ppide_planner::{Forecast, Safety, SimConfig};
use ppide_sim::{RunOutcome, RunReport, Trace};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::{DynamicProblem, Problem, Scenario};
use ppide_search::{PaperSearch, Planner, Visgraph, shortcut};
use serde_json::Value;
use std::sync::Arc;

/// How many rounds a fuzzed simulation may play at most (the time limit is cut to this many
/// rounds), so that one input stays in the milliseconds.
pub const MAX_ROUNDS: f64 = 5.0;

/// Cells along the workspace's longer side of the A* grid in the simulation loop.
pub const LOOP_ASTAR_CELLS: f64 = 50.0;

/// Target `scenario`: bytes → UTF-8 → scenario → static plans → a short simulation.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scenario) = Scenario::from_json(text) else {
        return;
    };
    // What from_json accepts is one JSON value (bug "from-json-trailing-garbage", fixed).
    let whole = serde_json::from_str::<Value>(text);
    assert!(whole.is_ok(), "from_json accepted text that is not JSON");
    round_trip(&scenario);
    if let Ok(problem) = scenario.validate() {
        plan_static(&problem);
    }
    if let Ok(problem) = scenario.validate_dynamic() {
        let problem = shorten(problem);
        simulate(&scenario, problem.clone(), data.len());
        reference(&problem);
    }
}

/// The scenario writes itself back as the same scenario.
fn round_trip(scenario: &Scenario) {
    let json = scenario.to_json();
    let back = Scenario::from_json(&json)
        .unwrap_or_else(|e| panic!("to_json output does not parse: {e}\n{json}"));
    if let Err(at) = same(&to_value(scenario), &to_value(&back)) {
        panic!("Scenario::to_json does not round-trip: {at}");
    }
}

fn to_value<T: serde::Serialize>(x: &T) -> Value {
    serde_json::to_value(x).expect("serialises")
}

/// Whether two JSON values are equal, numbers bit for bit now that serde_json parses exactly
/// (bug "json-float-roundtrip", fixed by its `float_roundtrip` feature; reproducers
/// fuzz/reproducers/scenario/json-float-roundtrip*); else where not.
fn same(a: &Value, b: &Value) -> Result<(), String> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            if x.to_bits() == y.to_bits() || x == y {
                Ok(())
            } else {
                Err(format!("{x:?} became {y:?}"))
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (x, y)) in x.iter().zip(y).enumerate() {
                same(x, y).map_err(|e| format!("[{i}]: {e}"))?;
            }
            Ok(())
        }
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() => {
            for (k, x) in x {
                let y = y.get(k).ok_or_else(|| format!("{k}: missing"))?;
                same(x, y).map_err(|e| format!("{k}.{e}"))?;
            }
            Ok(())
        }
        _ if a == b => Ok(()),
        _ => Err(format!("{a} became {b}")),
    }
}

/// Every static planner; each returned path must be valid and finite, and none shorter than,
/// or existing where there is no, exact optimum.
fn plan_static(problem: &Problem) {
    let (world, start, goal) = (&problem.world, problem.start, problem.goal);
    let optimum = Visgraph.plan(world, start, goal).ok();
    let planners: [(&str, Box<dyn Planner>); 4] = [
        ("paper", Box::new(PaperSearch { smooth: false })),
        ("paper+smooth", Box::new(PaperSearch { smooth: true })),
        ("visgraph", Box::new(Visgraph)),
        ("astar", Box::new(GridAstar::default())),
    ];
    for (name, planner) in planners {
        let plan = match planner.plan(world, start, goal) {
            Ok(plan) => plan,
            // Grid A* may miss a gap narrower than its cells, and has a size limit; the exact
            // planners may not say "no path" where the optimum found one.
            Err(e) if name == "astar" => {
                let _ = e;
                continue;
            }
            Err(e) => {
                assert!(
                    optimum.is_none(),
                    "{name}: {e} where visgraph found {:?}",
                    optimum.as_ref().map(|p| &p.path)
                );
                continue;
            }
        };
        assert!(
            !plan.self_check_failed,
            "{name}: its own path failed its exact check: {plan:?}"
        );
        let path = &plan.path;
        // Every planner verifies its path now, grid A*'s end legs included (bugs
        // "astar-end-legs", "astar-cell-centre-outside", "shortcut-breaks-valid-path": fixed).
        if let Some(defect) = world.path_defect(path) {
            panic!("{name}: returned path has defect {defect:?}: {path:?}");
        }
        assert_eq!(
            path.first(),
            Some(&start),
            "{name}: path does not start at the start"
        );
        assert_eq!(
            path.last(),
            Some(&goal),
            "{name}: path does not end at the goal"
        );
        smooth(world, path, name);
        let length = plan.length();
        assert!(length.is_finite(), "{name}: path length {length}: {path:?}");
        let Some(best) = &optimum else {
            panic!("{name}: found a path where visgraph found none: {path:?}");
        };
        let best = best.length();
        assert!(
            length >= best * (1.0 - 1e-9),
            "{name}: length {length} below the optimum {best}: {path:?}"
        );
    }
}

/// The shortcut pass keeps a valid path valid, its ends in place, and no longer.
fn smooth(world: &World, path: &[DVec2], name: &str) {
    let short = shortcut(world, path.to_vec());
    if let Some(defect) = world.path_defect(&short) {
        panic!("shortcut made {name}'s valid path invalid ({defect:?}): {path:?} -> {short:?}");
    }
    assert!(
        short.first() == path.first() && short.last() == path.last(),
        "shortcut moved an end of {name}'s path: {path:?} -> {short:?}"
    );
    let (before, after) = (path_length(path), path_length(&short));
    assert!(
        after <= before * (1.0 + 1e-12),
        "shortcut lengthened {name}'s path from {before} to {after}: {path:?} -> {short:?}"
    );
}

/// The dynamic problem cut to at most [`MAX_ROUNDS`] rounds.
fn shorten(mut problem: DynamicProblem) -> DynamicProblem {
    problem.time_limit = problem.time_limit.min(MAX_ROUNDS * problem.round);
    problem
}

/// The loop's settings for one input: every predictor (and the oracle) and every safety mode
/// are reached, chosen by the input's length so that the choice is part of the input.
///
/// The loop's A* uses a grid of [`LOOP_ASTAR_CELLS`] cells along the longer side instead of
/// the default 200: grid A* is most of a fuzzed input's time (the static part still plans
/// with `GridAstar::default()`).
fn configs(len: usize, problem: &DynamicProblem) -> [SimConfig; 2] {
    let ext = problem.workspace.max() - problem.workspace.min();
    let astar = GridAstar {
        cell: Some(ext.x.max(ext.y) / LOOP_ASTAR_CELLS),
        shortcut: false,
    };
    let forecasts = [
        Forecast::Oracle,
        Forecast::Predictor(PredictorKind::Bp, Settings::default()),
        Forecast::Predictor(PredictorKind::Rbf, Settings::default()),
        Forecast::Predictor(PredictorKind::Ar, Settings::default()),
        Forecast::Predictor(PredictorKind::Cv, Settings::default()),
        Forecast::Predictor(PredictorKind::Ca, Settings::default()),
        Forecast::Predictor(PredictorKind::Last, Settings::default()),
    ];
    let forecast = forecasts[len % forecasts.len()];
    let safety = Safety::ALL[(len / forecasts.len()) % Safety::ALL.len()];
    let smooth = (len / (3 * forecasts.len())) % 2 == 1;
    let mut ppide =
        SimConfig::with_planner(Arc::new(PaperSearch { smooth }), "ppide", forecast).safety(safety);
    let mut astar = SimConfig::with_planner(Arc::new(astar), "astar", forecast).safety(safety);
    // Sensing noise on some inputs, so that its seeded path is exercised too.
    if (len / (6 * forecasts.len())) % 2 == 1 {
        ppide.sensor_noise = 0.05;
        astar.sensor_noise = 0.05;
    }
    [ppide, astar]
}

/// A short simulation with the PPIDE and the A* planner; its report and trace must be finite,
/// the trace must round-trip, belong to its scenario and be drawable.
fn simulate(scenario: &Scenario, problem: DynamicProblem, len: usize) {
    for config in configs(len, &problem) {
        let (report, trace) = ppide_planner::run(&problem, &config, true);
        let name = config.method.as_str();
        check_report(&report, name);
        let trace = trace.expect("run(.., true) returns a trace");
        assert!(trace.rounds.len() == report.result.rounds, "{name}: trace rounds");
        check_trace_round_trip(&trace, name);
        for (k, r) in trace.rounds.iter().enumerate() {
            for (i, p) in r.predicted_poses.iter().enumerate() {
                assert_eq!(
                    p.is_none(),
                    r.absent.contains(&i),
                    "{name}: round {k}: obstacle {i} is absent iff it has no prediction"
                );
                assert!(
                    p.is_none_or(|p| p.iter().all(|x| x.is_finite())),
                    "{name}: round {k}: prediction {p:?}"
                );
            }
        }
        if trace.rounds.is_empty() {
            continue; // started at the goal: nothing to replay
        }
        let shapes: Vec<_> = scenario
            .obstacles
            .iter()
            .map(|o| o.vertices.clone())
            .collect();
        let own = ppide_viz::TraceScenario {
            workspace: [scenario.workspace.min, scenario.workspace.max],
            start: scenario.start,
            goal: scenario.goal,
            shapes: &shapes,
        };
        if let Err(e) = ppide_viz::check_trace(&trace, Some(own)) {
            panic!("{name}: the run's own trace is refused: {e}");
        }
        draw(&trace);
    }
}

/// A run's report: bounded rounds, every figure finite, our own controller within the
/// contract.
fn check_report(report: &RunReport, name: &str) {
    assert!(
        report.result.rounds as f64 <= MAX_ROUNDS + 1.0,
        "{name}: {} rounds",
        report.result.rounds
    );
    assert_ne!(
        report.result.outcome,
        RunOutcome::ContractViolation,
        "{name}: our controller broke the contract: {:?}",
        report.result.violation
    );
    // Optional figures: `None` and NaN both serialise as null, so check the values.
    for (field, x) in [
        ("optimum_ratio", report.result.optimum_ratio),
        ("min_clearance", report.result.min_clearance),
        ("ratio", report.result.ratio),
        ("plan_micros_median", report.timings.plan_micros_median),
        ("round_micros_median", report.timings.round_micros_median),
        ("round_micros_max", report.timings.round_micros_max),
        ("round_micros_p99", report.timings.round_micros_p99),
    ] {
        assert!(x.is_none_or(f64::is_finite), "{name}: {field} {x:?}");
    }
    assert!(
        report.result.collisions == 0 || report.result.min_clearance.is_some(),
        "{name}: collisions without a clearance"
    );
    assert_eq!(report.result.ratio.is_some(), report.result.reached, "{name}: R iff arrived");
    let report_json = serde_json::to_value(report).expect("a report serialises");
    assert_finite(&report_json, &format!("{name}: report"));
}

/// The trace is finite and reads back as itself.
fn check_trace_round_trip(trace: &Trace, name: &str) {
    let text = serde_json::to_string(trace).expect("a trace serialises");
    assert_finite(
        &serde_json::from_str(&text).expect("serde_json reads its own output"),
        &format!("{name}: trace"),
    );
    let back: Trace = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{name}: trace does not parse back: {e}"));
    if let Err(at) = same(&to_value(trace), &to_value(&back)) {
        panic!("{name}: trace does not round-trip: {at}");
    }
}

/// Lattice cells along the workspace's longer side for the fuzzed reference: coarse, so that a
/// search over [`MAX_ROUNDS`] rounds stays in the milliseconds.
pub const REFERENCE_CELLS: f64 = 24.0;

/// The space-time reference on the (shortened) problem: what it returns is judged collision
/// free, never faster than the straight line, and executed within the contract; a trajectory
/// the search itself rejects is a bug.
fn reference(problem: &DynamicProblem) {
    let ext = problem.workspace.max() - problem.workspace.min();
    let settings = ppide_spacetime::ReferenceSettings {
        cell: Some(ext.x.max(ext.y) / REFERENCE_CELLS),
        ..ppide_spacetime::ReferenceSettings::default()
    };
    let (run, _) = ppide_spacetime::reference_run_with(problem, &settings, false);
    check_report(&run.report, "spacetime");
    if let Some(f) = &run.failure {
        // The judge refusing the planned trajectory is a bug; the other reasons are the
        // problem's.
        assert!(
            !matches!(f, ppide_spacetime::NoTrajectory::Rejected { .. }),
            "spacetime: {f}"
        );
        return;
    }
    let r = &run.report;
    assert!(r.result.reached, "spacetime: planned but did not arrive: {r:?}");
    assert_eq!(r.result.collisions, 0, "spacetime: the judge found collisions: {r:?}");
    let straight = problem.start.distance(problem.goal) / problem.speed;
    assert!(
        r.result.travel_time >= straight * (1.0 - 1e-9),
        "spacetime: arrived in {} s, faster than the straight line's {straight} s",
        r.result.travel_time
    );
}

/// Fails on a `null` anywhere but in the fields that are optional (checked on the values by
/// [`check_report`] and [`simulate`]), which is how serde_json writes NaN and infinity.
fn assert_finite(value: &Value, what: &str) {
    const OPTIONAL: [&str; 9] = [
        "optimum_ratio",
        "regions",
        "min_clearance",
        "ratio",
        "plan_micros_median",
        "round_micros_median",
        "round_micros_max",
        "round_micros_p99",
        "predicted_poses",
    ];
    fn walk(v: &Value, key: &str, at: &mut Vec<String>, what: &str) {
        match v {
            Value::Null if OPTIONAL.contains(&key) => {}
            Value::Null => panic!("{what}: null (NaN or infinity) at {}", at.join(".")),
            Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    at.push(i.to_string());
                    // An absent obstacle's prediction is null; the entries are checked apart.
                    let inner = if key == "predicted_poses" && item.is_null() {
                        key
                    } else {
                        ""
                    };
                    walk(item, inner, at, what);
                    at.pop();
                }
            }
            Value::Object(map) => {
                for (k, item) in map {
                    at.push(k.clone());
                    walk(item, k, at, what);
                    at.pop();
                }
            }
            _ => {}
        }
    }
    walk(value, "", &mut Vec::new(), what);
}

/// The HTML replay and the SVG strip of a trace that `check_trace` accepted.
fn draw(trace: &Trace) {
    if let Err(e) = ppide_viz::replay_html("fuzz", trace, None) {
        panic!("replay_html refused a checked trace: {e}");
    }
    if let Err(e) = ppide_viz::strip_svg("fuzz", trace) {
        panic!("strip_svg refused a checked trace: {e}");
    }
}

/// Target `trace`: bytes → UTF-8 → trace → `check_trace` → the replay and the strip.
pub fn trace(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(trace) = serde_json::from_str::<Trace>(text) else {
        return;
    };
    if ppide_viz::check_trace(&trace, None).is_err() {
        return;
    }
    draw(&trace);
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn inputs(dir: &str) -> Vec<std::path::PathBuf> {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .map(|d| d.flatten().map(|e| e.path()).collect())
            .unwrap_or_default();
        files.sort();
        files
    }

    /// Every committed input passes its target without libFuzzer (a quick regression run on
    /// the stable toolchain; `cargo xtask fuzz` does the same with coverage).
    #[test]
    fn committed_inputs_pass() {
        for (target, run) in [("scenario", scenario as fn(&[u8])), ("trace", trace)] {
            for dir in ["corpus", "reproducers"] {
                for file in inputs(&format!("{dir}/{target}")) {
                    eprintln!("{}", file.display());
                    run(&std::fs::read(&file).unwrap());
                }
            }
        }
    }

    /// The trace seeds reach the drawing: each parses as a trace and passes `check_trace`, but
    /// for those named for what they break (a seed the parser refuses exercises only the
    /// parser; all of them did, before they were given the radius and margin a trace holds).
    #[test]
    fn trace_seeds_parse_unless_named_for_what_they_break() {
        let mut drawn = 0;
        for file in inputs("corpus/trace") {
            let name = file.file_name().unwrap().to_string_lossy().into_owned();
            let text = std::fs::read_to_string(&file).unwrap();
            let parsed = serde_json::from_str::<Trace>(&text);
            if name.starts_with("truncated-") {
                assert!(parsed.is_err(), "{name} parses");
                continue;
            }
            let trace = parsed.unwrap_or_else(|e| panic!("{name}: {e}"));
            drawn += usize::from(ppide_viz::check_trace(&trace, None).is_ok());
        }
        assert!(drawn >= 13, "only {drawn} trace seeds reach the drawing");
    }

    /// The seed for issue #8's smoothing case admits the path it is about.
    #[test]
    fn the_smoothing_seed_admits_its_path() {
        let text = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("corpus/scenario/smoothing-path-valid-before.json"),
        )
        .unwrap();
        let problem = Scenario::from_json(&text).unwrap().validate().unwrap();
        let path: Vec<DVec2> = [(8.0, 5.5), (8.0, 4.0), (6.0, 1.0), (1.0, 4.0), (1.0, 9.5)]
            .iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect();
        assert_eq!(problem.world.path_defect(&path), None);
        smooth(&problem.world, &path, "issue #8");
    }
}
