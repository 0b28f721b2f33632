//! Table 3 (PPIDE against A* in dynamic worlds) and the obstacle-speed sweep the paper lacks.

use crate::paper::TABLE3;
use ppide_astar::GridAstar;
use ppide_planner::bench::{SETUP, Setup, Summary, batch, shown, summarize};
use ppide_planner::{Forecast, Safety, SimConfig};
use ppide_predict::{PredictorKind, Settings};
use ppide_spacetime::{Comparison, SeededReference, compare, reference_batch};
use std::fmt::Write;
use std::sync::Arc;

/// Runs per cell of the full Table 3 (the paper's 500).
pub const FULL_SIMS: u64 = 500;
/// Runs per cell of the smoke version that `cargo test` regenerates.
pub const SMOKE_SIMS: u64 = 4;
/// Runs per point of the speed sweep.
pub const SWEEP_SIMS: u64 = 100;
/// Obstacle speeds of the sweep, as fractions of the robot's speed.
pub const SWEEP_FRACTIONS: [f64; 7] = [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5];

/// The two round planners of Table 3.
#[derive(Clone, Copy)]
enum Which {
    Ppide,
    Astar,
}

/// One row's settings.
#[derive(Clone, Copy)]
struct Row {
    kind: Option<PredictorKind>,
    safety: Safety,
    radius: f64,
    noise: f64,
}

const ROWS_PAPER: [Row; 4] = [
    Row::paper(Some(PredictorKind::Bp), Safety::Snapshot),
    Row::paper(Some(PredictorKind::Bp), Safety::Swept),
    Row::paper(Some(PredictorKind::Ar), Safety::Snapshot),
    Row::paper(Some(PredictorKind::Ar), Safety::Swept),
];

impl Row {
    const fn paper(kind: Option<PredictorKind>, safety: Safety) -> Row {
        Row {
            kind,
            safety,
            radius: 0.0,
            noise: 0.0,
        }
    }

    const fn timed(kind: Option<PredictorKind>, radius: f64, noise: f64) -> Row {
        Row {
            kind,
            safety: Safety::Timed,
            radius,
            noise,
        }
    }
}

/// The timed rows: every predictor at radius 0 and 0.5, and AR with sensing noise.
const ROWS_TIMED: [Row; 7] = [
    Row::timed(None, 0.0, 0.0),
    Row::timed(Some(PredictorKind::Ar), 0.0, 0.0),
    Row::timed(Some(PredictorKind::Bp), 0.0, 0.0),
    Row::timed(None, 0.5, 0.0),
    Row::timed(Some(PredictorKind::Ar), 0.5, 0.0),
    Row::timed(Some(PredictorKind::Bp), 0.5, 0.0),
    Row::timed(Some(PredictorKind::Ar), 0.0, 0.05),
];

/// The oracle (`None`) or a predictor with the default settings.
pub(crate) fn forecast(kind: Option<PredictorKind>) -> Forecast {
    kind.map_or(Forecast::Oracle, |k| {
        Forecast::Predictor(k, Settings::default())
    })
}

fn config(planner: Which, row: &Row) -> SimConfig {
    let forecast = forecast(row.kind);
    let mut c = match planner {
        Which::Ppide => SimConfig::ppide(forecast),
        Which::Astar => SimConfig::with_planner(Arc::new(GridAstar::default()), "astar", forecast),
    }
    .safety(row.safety);
    c.sensor_noise = row.noise;
    c
}

fn pct(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

/// The deterministic columns of a summary (no compute times), as a markdown row, with the
/// planner's runs measured against the space-time reference's on the same scenes.
fn outcome_row(s: &Summary, vs: &Comparison) -> String {
    format!(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        s.planner,
        s.predictor,
        s.safety,
        s.radius,
        s.margin,
        s.sensor_noise,
        pct(s.success_rate),
        pct(s.collision_free_rate),
        s.collisions,
        shown(s.min_clearance, 3),
        s.unsafe_rounds,
        shown(s.mean_ratio, 4),
        shown(s.mean_optimum_ratio, 4),
        shown(s.mean_travel_time, 1),
        shown(vs.mean_time_ratio, 4),
        vs.collisions_avoidable
    )
}

const OUTCOME_HEADER: &str = "| planner | predictor | safety | radius / m | margin / m | noise / m | reached | runs without collision | collisions | min clearance / m | unsafe rounds | mean R | mean R* | mean travel time / s | travel time / reference's, mean | collisions the reference avoided |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

/// One row's result: its summary, the R of each arrived run, and the comparison with the
/// reference.
struct Outcome {
    summary: Summary,
    ratios: Vec<f64>,
    vs: Comparison,
}

/// The space-time reference on the same scenes, once per robot radius: its own row first.
fn reference_outcome(
    sims: u64,
    (n, v): (usize, usize),
    setup: Setup,
    progress: &dyn Fn(&str),
) -> Option<(Outcome, Vec<SeededReference>)> {
    let clock = std::time::Instant::now();
    let settings = ppide_spacetime::Settings::default();
    let references = reference_batch(sims, 1, (n, v), setup, &settings, &|| {}).ok()?;
    progress(&format!(
        "table 3, {n} obstacles, spacetime reference radius {}: {:.1} s",
        setup.radius,
        clock.elapsed().as_secs_f64()
    ));
    let runs: Vec<_> = references.iter().map(SeededReference::batch_run).collect();
    let outcome = Outcome {
        summary: summarize(&runs),
        ratios: Vec::new(),
        vs: compare(&runs, &references),
    };
    Some((outcome, references))
}

/// Runs every row for both planners at one size, each radius's reference row before its first
/// row; in order.
fn rows(sims: u64, n: usize, v: usize, rows: &[Row], progress: &dyn Fn(&str)) -> Vec<Outcome> {
    let mut out = Vec::new();
    let mut references: Vec<(f64, Vec<SeededReference>)> = Vec::new();
    for row in rows {
        let setup = Setup {
            radius: row.radius,
            ..SETUP
        };
        if !references.iter().any(|(r, _)| *r == row.radius) {
            if let Some((outcome, refs)) = reference_outcome(sims, (n, v), setup, progress) {
                out.push(outcome);
                references.push((row.radius, refs));
            }
        }
        let yardstick = references
            .iter()
            .find(|(r, _)| *r == row.radius)
            .map_or(&[][..], |(_, refs)| refs.as_slice());
        let configs = [config(Which::Ppide, row), config(Which::Astar, row)];
        let clock = std::time::Instant::now();
        let Ok(results) = batch(sims, 1, n, v, setup, &configs, &|| {}) else {
            continue;
        };
        progress(&format!(
            "table 3, {n} obstacles, {} {} radius {} noise {}: {:.1} s",
            forecast(row.kind).name(),
            row.safety,
            row.radius,
            row.noise,
            clock.elapsed().as_secs_f64()
        ));
        for runs in &results {
            let ratios = runs.iter().filter_map(|r| r.report.ratio).collect();
            out.push(Outcome {
                summary: summarize(runs),
                ratios,
                vs: compare(runs, yardstick),
            });
        }
    }
    out
}

fn setup_text(setup: &Setup) -> String {
    format!(
        "Scenes: `ppide gen --dynamic` with seeds 1..N: a {0} m × {0} m workspace, obstacles in \
         disjoint discs (about a third of the area), 15% static, 35% linear, 15% uniformly \
         decelerated, 20% circular (all bouncing off the walls), 15% patrolling waypoints, 30% \
         of polygons spinning, speeds up to {1} m/s; the robot at {2} m/s, rounds of {3} s, a \
         {4} s time limit; A* on cells of 0.5 m (the workspace side / 200). These are our choices: \
         the paper gives only the robot speed and the obstacle counts. All in \
         `ppide_planner::bench::SETUP` and `ppide_scene` defaults.\n",
        setup.size,
        setup.max_obstacle_speed,
        ppide_scene::DEFAULT_SPEED,
        ppide_scene::DEFAULT_ROUND,
        ppide_scene::DEFAULT_TIME_LIMIT
    )
}

/// The small, deterministic Table 3 that the freshness check regenerates.
pub fn smoke_markdown() -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "## Table 3 (smoke version, {SMOKE_SIMS} runs a row)\n\nA small version of Table 3 below, regenerated \
         by the check that `cargo test` runs, so that a change in the dynamic loop shows up as a \
         stale table. Outcome columns only (compute times differ between runs). 10 obstacles / 50 \
         vertices, AR predictor; the spacetime rows are the space-time reference, one per radius.\n"
    );
    out.push_str(OUTCOME_HEADER);
    let smoke = [
        Row::paper(Some(PredictorKind::Ar), Safety::Swept),
        Row::timed(Some(PredictorKind::Ar), 0.0, 0.0),
        Row::timed(Some(PredictorKind::Ar), 0.5, 0.0),
    ];
    for o in rows(SMOKE_SIMS, 10, 50, &smoke, &|_| {}) {
        let _ = writeln!(out, "{}", outcome_row(&o.summary, &o.vs));
    }
    out
}

/// The compute-time row of a summary (not checked: it differs between runs).
fn timing_row(n: usize, s: &Summary) -> String {
    format!(
        "| {n} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        s.planner,
        s.predictor,
        s.safety,
        s.radius,
        s.sensor_noise,
        shown(s.mean_plan_micros.map(|x| x / 1000.0), 3),
        shown(s.median_round_plan_micros, 1),
        shown(s.median_round_micros, 1),
        shown(s.mean_predict_micros.map(|x| x / 1000.0), 3)
    )
}

/// The full Table 3 and the speed sweep (slow: BP rows; `cargo xtask tables` prints timings),
/// with their plots.
pub fn full_markdown(progress: &dyn Fn(&str)) -> (String, crate::Files) {
    let mut files = Vec::new();
    let mut out = String::new();
    out.push_str("## Table 3: PPIDE against A* among moving obstacles\n\n");
    out.push_str(&setup_text(&SETUP));
    let _ = writeln!(
        out,
        "\n{FULL_SIMS} runs a row (seeds 1..{FULL_SIMS}, the same scenes in every row). \"Average Time Cost/s\" \
         in the paper is ambiguous: Matlab compute time, or the robot's travel time at 3 m/s. We report both: \
         the travel time (simulated seconds, waiting included) and the compute time per round on this 2-core \
         machine. R and the travel time are over the runs that reached the goal; R* is the exact optimum's on \
         the t = 0 snapshot of the same runs. The paper's own modes (snapshot: plan against the predicted \
         poses; swept: against the regions swept over two rounds) follow the plan at v0 with a point robot; \
         timed is our safety layer (docs/dynamic.md), with the default margin of 0.1 m. Min clearance is the \
         smallest over all runs of a row: negative means some run penetrated an obstacle. The \
         spacetime rows are the space-time reference (docs/reference.md): a planner that knows every \
         obstacle's true motion and finds the earliest collision-free arrival, one row per robot radius, \
         on the same scenes. The last two columns measure every row against it, scene by scene: the mean \
         of the row's travel time over the reference's (runs where both arrived), and the row's \
         collisions in scenes where the reference found a collision-free trajectory (collisions that \
         could have been avoided).\n"
    );
    let mut timing = String::from(
        "| obstacles | planner | predictor | safety | radius | noise | mean plan compute / run, ms | median plan per round, µs | median plan + safety check per round, µs | mean predict compute / run, ms |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for &(n, v, p_time, p_r, a_time, a_r) in &TABLE3 {
        let _ = writeln!(out, "### {n} obstacles ({v} vertices)\n");
        let _ = writeln!(
            out,
            "The paper: PPIDE average time cost {p_time} s, R = {p_r}; A* {a_time} s, R = {a_r}.\n"
        );
        out.push_str(OUTCOME_HEADER);
        let mut all: Vec<Row> = ROWS_PAPER.to_vec();
        all.extend(ROWS_TIMED);
        let results = rows(FULL_SIMS, n, v, &all, progress);
        for o in &results {
            let _ = writeln!(out, "{}", outcome_row(&o.summary, &o.vs));
            let _ = writeln!(timing, "{}", timing_row(n, &o.summary));
        }
        let ratios: Vec<(String, Vec<f64>)> = results
            .iter()
            .map(|o| (&o.summary, &o.ratios))
            .filter(|(s, _)| {
                s.radius == 0.0 && s.sensor_noise == 0.0 && s.predictor != Forecast::Oracle.name()
            })
            .filter(|(s, _)| s.safety != Safety::Snapshot)
            .map(|(s, r)| {
                (
                    format!("{} + {}, {}", s.planner, s.predictor, s.safety),
                    r.clone(),
                )
            })
            .collect();
        let file = format!("docs/images/table3-r-{n}.svg");
        let _ = writeln!(
            out,
            "\n![Distribution of R, {n} obstacles](images/table3-r-{n}.svg)\n"
        );
        files.push((
            file,
            ppide_viz::plot::histogram(
                &format!("Table 3: distribution of R, {n} obstacles ({v} vertices)"),
                "R = length / |pq|",
                &ratios,
                1.0,
                1.6,
                24,
            ),
        ));
    }
    out.push_str("### Compute time (measured when this file was generated; not checked, it differs between runs)\n\n");
    out.push_str(&timing);
    let (sweep, plot) = sweep_markdown(progress);
    out.push_str(&sweep);
    files.push(("docs/images/speed-sweep.svg".to_string(), plot));
    out.push_str(&margin_markdown(progress));
    (out, files)
}

/// Margins tried for the timed mode's default.
pub const MARGINS: [f64; 5] = [0.0, 0.05, 0.1, 0.2, 0.4];
/// Runs per margin.
pub const MARGIN_SIMS: u64 = 200;

/// The timed mode's outcome against its margin: what the default is chosen from.
fn margin_markdown(progress: &dyn Fn(&str)) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\n## The timed mode's margin\n\nTimed safety, point robot, {MARGIN_SIMS} runs a row (seeds 1..{MARGIN_SIMS}), \
         at 10 obstacles / 50 vertices and 50 / 250, AR prediction; the default margin is chosen from this table.\n"
    );
    out.push_str("| obstacles | planner | predictor | margin / m | runs without collision | collisions | mean travel time / s |\n|---|---|---|---|---|---|---|\n");
    for (n, v) in [(10, 50), (50, 250)] {
        // AR only: the default is chosen on it, and BP's rows would add about half an hour.
        for kind in [PredictorKind::Ar] {
            for m in MARGINS {
                let row = Row::timed(Some(kind), 0.0, 0.0);
                let mut configs = [config(Which::Ppide, &row), config(Which::Astar, &row)];
                for c in &mut configs {
                    c.margin = m;
                }
                let clock = std::time::Instant::now();
                let Ok(results) = batch(MARGIN_SIMS, 1, n, v, SETUP, &configs, &|| {}) else {
                    continue;
                };
                for runs in &results {
                    let s = summarize(runs);
                    let _ = writeln!(
                        out,
                        "| {n} | {} | {} | {m} | {} | {} | {} |",
                        s.planner,
                        s.predictor,
                        pct(s.collision_free_rate),
                        s.collisions,
                        shown(s.mean_travel_time, 1)
                    );
                }
                progress(&format!(
                    "margin {m}, {n} obstacles, {}: {:.1} s",
                    kind.name(),
                    clock.elapsed().as_secs_f64()
                ));
            }
        }
    }
    out
}

/// Success against obstacle speed for every safety mode, with its plot.
fn sweep_markdown(progress: &dyn Fn(&str)) -> (String, String) {
    use ppide_viz::plot::{Series, line_plot};
    let mut out = String::new();
    out.push_str("\n## Success against obstacle speed (beyond the paper)\n\n");
    let _ = writeln!(
        out,
        "PPIDE, 10 obstacles / 50 vertices, point robot, {SWEEP_SIMS} runs a point, obstacle speeds up to the given \
         multiple of the robot's 3 m/s; each cell: share of runs reaching the goal / share of runs without any \
         collision / mean R.\n"
    );
    out.push_str("| predictor | safety |");
    for f in SWEEP_FRACTIONS {
        let _ = write!(out, " {f} v0 |");
    }
    out.push_str("\n|---|---|");
    for _ in SWEEP_FRACTIONS {
        out.push_str("---|");
    }
    out.push('\n');
    let mut curves = Vec::new();
    for kind in [None, Some(PredictorKind::Ar), Some(PredictorKind::Bp)] {
        for safety in Safety::ALL {
            let clock = std::time::Instant::now();
            let name = forecast(kind).name();
            let _ = write!(out, "| {name} | {safety} |");
            let mut points = Vec::new();
            for f in SWEEP_FRACTIONS {
                let setup = Setup {
                    max_obstacle_speed: f * ppide_scene::DEFAULT_SPEED,
                    ..SETUP
                };
                let row = Row::paper(kind, safety);
                let summary = batch(
                    SWEEP_SIMS,
                    1,
                    10,
                    50,
                    setup,
                    &[config(Which::Ppide, &row)],
                    &|| {},
                )
                .ok()
                .and_then(|r| r.first().map(|runs| summarize(runs)));
                let cell = summary.as_ref().map_or("n/a".to_string(), |s| {
                    format!(
                        "{} / {} / {}",
                        pct(s.success_rate),
                        pct(s.collision_free_rate),
                        shown(s.mean_ratio, 3)
                    )
                });
                if let Some(s) = &summary {
                    points.push((f, s.collision_free_rate));
                }
                let _ = write!(out, " {cell} |");
            }
            curves.push(Series {
                name: format!("{name}, {safety}"),
                points,
            });
            out.push('\n');
            progress(&format!(
                "sweep {name} {safety}: {:.1} s",
                clock.elapsed().as_secs_f64()
            ));
        }
    }
    out.push_str("\n![Runs without collision against obstacle speed](images/speed-sweep.svg)\n");
    let plot = line_plot(
        "PPIDE: share of runs without collision against obstacle speed (10 obstacles)",
        "maximum obstacle speed / robot speed",
        "share of runs without collision",
        &curves,
        false,
    );
    (out, plot)
}
