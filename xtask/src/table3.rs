//! Table 3 (PPIDE against A* in dynamic worlds), the obstacle-speed sweep the paper lacks and
//! the timed mode's margin: the batches of runs they need ([`batches`]), and their markdown
//! built from those batches' records ([`full_markdown`]). The smoke version runs in-process.
//! A new row is one more entry in a row list; a new table, one more batch list and renderer.

use crate::TaskError;
use crate::paper::TABLE3;
use crate::records::RecordSet;
use ppide_astar::GridAstar;
use ppide_planner::bench::batch;
use ppide_planner::{Forecast, Safety, SimConfig};
use ppide_predict::{PredictorKind, Settings};
use ppide_records::{BenchSetup, TABLE3_HEADER, or_na, pct, table3_row};
use ppide_sim::bench::{BatchRun, SETUP, Setup, Summary, shown, summarize};
use ppide_spacetime::{Comparison, SeededReference, Yardstick, compare, compare_with};
use std::collections::HashMap;
use std::fmt::Write;
use std::sync::Arc;

/// Runs per batch of each table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Scale {
    /// Runs per Table 3 row (the paper's 500).
    pub table3: u64,
    /// Runs per point of the speed sweep.
    pub sweep: u64,
    /// Runs per margin.
    pub margin: u64,
}

/// The full tables' scale.
pub const FULL: Scale = Scale {
    table3: 500,
    sweep: 100,
    margin: 200,
};

impl Scale {
    /// The full scale with at most `sims` runs per batch (a preview, or a test).
    pub fn at_most(sims: u64) -> Scale {
        Scale {
            table3: FULL.table3.min(sims),
            sweep: FULL.sweep.min(sims),
            margin: FULL.margin.min(sims),
        }
    }
}

/// Runs per cell of the smoke version that `cargo test` regenerates.
pub const SMOKE_SIMS: u64 = 4;
/// Obstacle speeds of the sweep, as fractions of the robot's speed.
pub const SWEEP_FRACTIONS: [f64; 7] = [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5];
/// The modes of the speed sweep: the paper's and the timed mode, whose records are committed
/// (the receding mode's sweep is not run yet).
const SWEEP_SAFETY: [Safety; 3] = [Safety::Snapshot, Safety::Swept, Safety::Timed];
/// Margins tried for the timed mode's default.
pub const MARGINS: [f64; 5] = [0.0, 0.05, 0.1, 0.2, 0.4];

/// One row's settings (PPIDE and A* alike).
#[derive(Clone, Copy)]
struct Row {
    kind: Option<PredictorKind>,
    safety: Safety,
    radius: f64,
    noise: f64,
}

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

    const fn receding(kind: Option<PredictorKind>, radius: f64, noise: f64) -> Row {
        Row {
            kind,
            safety: Safety::Receding,
            radius,
            noise,
        }
    }

    const fn guarded(kind: Option<PredictorKind>, radius: f64, noise: f64) -> Row {
        Row {
            kind,
            safety: Safety::Guarded,
            radius,
            noise,
        }
    }
}

/// Table 3's rows: the paper's modes, then every predictor in the timed, the receding (default)
/// and the guarded mode at radius 0 and 0.5, and AR with sensing noise.
const ROWS: [Row; 25] = [
    Row::paper(Some(PredictorKind::Bp), Safety::Snapshot),
    Row::paper(Some(PredictorKind::Bp), Safety::Swept),
    Row::paper(Some(PredictorKind::Ar), Safety::Snapshot),
    Row::paper(Some(PredictorKind::Ar), Safety::Swept),
    Row::timed(None, 0.0, 0.0),
    Row::timed(Some(PredictorKind::Ar), 0.0, 0.0),
    Row::timed(Some(PredictorKind::Bp), 0.0, 0.0),
    Row::timed(None, 0.5, 0.0),
    Row::timed(Some(PredictorKind::Ar), 0.5, 0.0),
    Row::timed(Some(PredictorKind::Bp), 0.5, 0.0),
    Row::timed(Some(PredictorKind::Ar), 0.0, 0.05),
    Row::receding(None, 0.0, 0.0),
    Row::receding(Some(PredictorKind::Ar), 0.0, 0.0),
    Row::receding(Some(PredictorKind::Bp), 0.0, 0.0),
    Row::receding(None, 0.5, 0.0),
    Row::receding(Some(PredictorKind::Ar), 0.5, 0.0),
    Row::receding(Some(PredictorKind::Bp), 0.5, 0.0),
    Row::receding(Some(PredictorKind::Ar), 0.0, 0.05),
    Row::guarded(None, 0.0, 0.0),
    Row::guarded(Some(PredictorKind::Ar), 0.0, 0.0),
    Row::guarded(Some(PredictorKind::Bp), 0.0, 0.0),
    Row::guarded(None, 0.5, 0.0),
    Row::guarded(Some(PredictorKind::Ar), 0.5, 0.0),
    Row::guarded(Some(PredictorKind::Bp), 0.5, 0.0),
    Row::guarded(Some(PredictorKind::Ar), 0.0, 0.05),
];

/// The smoke version's rows.
const SMOKE_ROWS: [Row; 4] = [
    Row::paper(Some(PredictorKind::Ar), Safety::Swept),
    Row::timed(Some(PredictorKind::Ar), 0.0, 0.0),
    Row::receding(Some(PredictorKind::Ar), 0.0, 0.0),
    Row::timed(Some(PredictorKind::Ar), 0.5, 0.0),
];

/// The oracle (`None`) or a predictor with the default settings.
pub(crate) fn forecast(kind: Option<PredictorKind>) -> Forecast {
    kind.map_or(Forecast::Oracle, |k| {
        Forecast::Predictor(k, Settings::default())
    })
}

/// A row's batch: PPIDE and A* on `sims` scenes of `n` obstacles and `v` vertices.
fn row_setup((n, v): (usize, usize), sims: u64, row: &Row) -> BenchSetup {
    let mut s = BenchSetup::new(n, v, sims);
    s.predictor = forecast(row.kind).name().to_string();
    s.safety = row.safety;
    s.radius = row.radius;
    s.sensor_noise = row.noise;
    s
}

/// The space-time reference's batch at one radius (margin 0), carrying its own verdicts.
fn reference_setup((n, v): (usize, usize), sims: u64, radius: f64) -> BenchSetup {
    let mut s = BenchSetup::new(n, v, sims);
    s.planners = vec!["spacetime".to_string()];
    s.predictor = Forecast::Oracle.name().to_string();
    s.reference = true;
    s.radius = radius;
    s
}

/// A sweep point's batch: PPIDE alone, obstacles up to `fraction` of the robot's speed.
fn sweep_setup(
    sims: u64,
    kind: Option<PredictorKind>,
    safety: Safety,
    fraction: f64,
) -> BenchSetup {
    let mut s = row_setup((10, 50), sims, &Row::paper(kind, safety));
    s.planners = vec!["ppide".to_string()];
    s.max_obstacle_speed = fraction * ppide_scene::DEFAULT_SPEED;
    s
}

/// A margin row's batch: PPIDE and A*, AR prediction, timed, point robot.
fn margin_setup(size: (usize, usize), sims: u64, margin: f64) -> BenchSetup {
    let mut s = row_setup(size, sims, &Row::timed(Some(PredictorKind::Ar), 0.0, 0.0));
    s.margin = Some(margin);
    s
}

/// The sweep's predictors.
const SWEEP_KINDS: [Option<PredictorKind>; 3] =
    [None, Some(PredictorKind::Ar), Some(PredictorKind::Bp)];
/// The margin table's sizes.
const MARGIN_SIZES: [(usize, usize); 2] = [(10, 50), (50, 250)];

/// Every batch the full section needs, each once, in the order the tables use them.
pub fn batches(scale: Scale) -> Vec<BenchSetup> {
    let mut out: Vec<BenchSetup> = Vec::new();
    let mut add = |s: BenchSetup| {
        if !out.contains(&s) {
            out.push(s);
        }
    };
    for &(n, v, ..) in &TABLE3 {
        for row in &ROWS {
            add(reference_setup((n, v), scale.table3, row.radius));
            add(row_setup((n, v), scale.table3, row));
        }
    }
    for kind in SWEEP_KINDS {
        for safety in SWEEP_SAFETY {
            for f in SWEEP_FRACTIONS {
                add(sweep_setup(scale.sweep, kind, safety, f));
            }
        }
    }
    for size in MARGIN_SIZES {
        for m in MARGINS {
            add(margin_setup(size, scale.margin, m));
        }
    }
    out
}

/// One row's result: its summary, the R of each arrived run, and the comparison with the
/// reference.
struct Outcome {
    summary: Summary,
    ratios: Vec<f64>,
    vs: Comparison,
}

impl Outcome {
    fn of(runs: &[BatchRun], verdicts: &HashMap<u64, Yardstick>) -> Outcome {
        Outcome {
            summary: summarize(runs),
            ratios: runs.iter().filter_map(|r| r.report.result.ratio).collect(),
            vs: compare_with(runs, |s| verdicts.get(&s).copied()),
        }
    }
}

/// The smoke rows, run in-process, each radius's reference row before its first row.
fn smoke_rows(sims: u64, n: usize, v: usize) -> Vec<Outcome> {
    let mut out = Vec::new();
    let mut references: Vec<(f64, Vec<SeededReference>)> = Vec::new();
    for row in &SMOKE_ROWS {
        let setup = Setup {
            radius: row.radius,
            ..SETUP
        };
        if !references.iter().any(|(r, _)| *r == row.radius) {
            let settings = ppide_spacetime::ReferenceSettings::default();
            let Ok(refs) =
                ppide_spacetime::reference_batch(sims, 1, (n, v), setup, &settings, &|| {})
            else {
                continue;
            };
            let runs: Vec<_> = refs.iter().map(SeededReference::batch_run).collect();
            out.push(Outcome {
                summary: summarize(&runs),
                ratios: Vec::new(),
                vs: compare(&runs, &refs),
            });
            references.push((row.radius, refs));
        }
        let yardstick = references
            .iter()
            .find(|(r, _)| *r == row.radius)
            .map_or(&[][..], |(_, refs)| refs.as_slice());
        let configs = [Which::Ppide, Which::Astar].map(|w| config(w, row));
        let Ok(results) = batch(sims, 1, n, v, setup, &configs, &|| {}) else {
            continue;
        };
        for runs in &results {
            out.push(Outcome {
                summary: summarize(runs),
                ratios: Vec::new(),
                vs: compare(runs, yardstick),
            });
        }
    }
    out
}

/// The round planners of the smoke rows.
#[derive(Clone, Copy)]
enum Which {
    Ppide,
    Astar,
}

/// The loop as `ppide bench` configures it for a row.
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

fn setup_text(setup: &Setup) -> String {
    format!(
        "Scenes: `ppide gen --dynamic` with seeds 1..N: a {0} m × {0} m workspace, obstacles in \
         disjoint discs (about a third of the area), 15% static, 35% linear, 15% uniformly \
         decelerated, 20% circular (all bouncing off the walls), 15% patrolling waypoints, 30% \
         of polygons spinning, speeds up to {1} m/s; the robot at {2} m/s, rounds of {3} s, a \
         {4} s time limit; A* on cells of 0.5 m (the workspace side / 200). These are our choices: \
         the paper gives only the robot speed and the obstacle counts. All in \
         `ppide_sim::bench::SETUP` and `ppide_scene` defaults.\n",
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
    out.push_str(TABLE3_HEADER);
    for o in smoke_rows(SMOKE_SIMS, 10, 50) {
        let _ = writeln!(out, "{}", table3_row(&o.summary, Some(&o.vs)));
    }
    out
}

/// The compute-time row of a summary (measured when the records were made).
fn timing_row(n: usize, s: &Summary) -> String {
    let t = &s.timings;
    format!(
        "| {n} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        s.setup.planner,
        or_na(s.setup.predictor.as_deref()),
        or_na(s.setup.safety),
        s.setup.radius,
        or_na(s.setup.sensor_noise),
        shown(t.mean_plan_micros.map(|x| x / 1000.0), 3),
        shown(t.median_round_plan_micros, 1),
        shown(t.median_round_micros, 1),
        // Prediction time applies only to a planner that predicts.
        or_na(
            s.setup
                .predictor
                .as_ref()
                .map(|_| shown(t.mean_predict_micros.map(|x| x / 1000.0), 3))
        )
    )
}

/// The reference's verdicts on a batch's scenes, by seed.
fn verdicts(records: &ppide_records::Records) -> HashMap<u64, Yardstick> {
    records
        .runs
        .iter()
        .filter_map(|r| Some((r.key, r.yardstick()?)))
        .collect()
}

/// Table 3 at one size from the records: every row's outcomes, each radius's reference first.
fn size_outcomes(
    records: &RecordSet,
    size: (usize, usize),
    sims: u64,
) -> Result<Vec<Outcome>, TaskError> {
    let mut out = Vec::new();
    let mut references: Vec<(f64, HashMap<u64, Yardstick>)> = Vec::new();
    for row in &ROWS {
        if !references.iter().any(|(r, _)| *r == row.radius) {
            let refs = records.get(&reference_setup(size, sims, row.radius))?;
            let v = verdicts(refs);
            let mut o = Outcome::of(&refs.batch_runs("spacetime"), &v);
            o.ratios.clear();
            out.push(o);
            references.push((row.radius, v));
        }
        let v = references
            .iter()
            .find(|(r, _)| *r == row.radius)
            .map(|(_, v)| v)
            .ok_or("no reference")?;
        let rec = records.get(&row_setup(size, sims, row))?;
        for p in &rec.header.planners {
            out.push(Outcome::of(&rec.batch_runs(p), v));
        }
    }
    Ok(out)
}

/// The full Table 3, the speed sweep and the margin table, from their records, with their
/// plots.
pub fn full_markdown(
    records: &RecordSet,
    scale: Scale,
) -> Result<(String, crate::Files), TaskError> {
    let mut files = Vec::new();
    let mut out = String::new();
    out.push_str("## Table 3: PPIDE against A* among moving obstacles\n\n");
    out.push_str(&setup_text(&SETUP));
    let sims = scale.table3;
    let _ = writeln!(
        out,
        "\n{sims} runs a row (seeds 1..{sims}, the same scenes in every row). \"Average Time Cost/s\" \
         in the paper is ambiguous: Matlab compute time, or the robot's travel time at 3 m/s. We report both: \
         the travel time (simulated seconds, waiting included) and the compute time per round on this 2-core \
         machine. R and the travel time are over the runs that reached the goal; R* is the exact optimum's on \
         the t = 0 snapshot of the same runs. The paper's own modes (snapshot: plan against the predicted \
         poses; swept: against the regions swept over two rounds) follow the plan at v0 with a point robot; \
         timed checks a finite set of timed motions against the predictions, receding (the default) \
         plans the next seconds in space-time among calibrated prediction sets (docs/dynamic.md), and \
         guarded keeps the receding mode's committed motion out of where the obstacles could be under \
         the scenes' declared speed bound (docs/dynamic.md, \"The guarded mode\"); all three \
         with the default margin of 0.1 m. Min clearance is the \
         smallest over all runs of a row: negative means some run penetrated an obstacle. The \
         spacetime rows are the space-time reference (docs/reference.md): a planner that knows every \
         obstacle's true motion and finds the earliest collision-free arrival, one row per robot radius, \
         on the same scenes. The last two columns measure every row against it, scene by scene: the mean \
         of the row's travel time over the reference's (runs where both arrived), and the row's \
         collisions in scenes where the reference found a collision-free trajectory (collisions that \
         could have been avoided).\n\n{}\n",
        records.provenance()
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
        out.push_str(TABLE3_HEADER);
        let results = size_outcomes(records, (n, v), sims)?;
        for o in &results {
            let _ = writeln!(out, "{}", table3_row(&o.summary, Some(&o.vs)));
            let _ = writeln!(timing, "{}", timing_row(n, &o.summary));
        }
        let _ = writeln!(
            out,
            "\n![Distribution of R, {n} obstacles](images/table3-r-{n}.svg)\n"
        );
        files.push(r_histogram((n, v), &results));
    }
    out.push_str(
        "### Compute time (measured when the records were made; they differ between runs)\n\n",
    );
    out.push_str(&timing);
    let (sweep, plot) = sweep_markdown(records, scale.sweep)?;
    out.push_str(&sweep);
    files.push(("docs/images/speed-sweep.svg".to_string(), plot));
    out.push_str(&margin_markdown(records, scale.margin)?);
    Ok((out, files))
}

/// The distribution of R at `n` obstacles (`v` vertices) for every row that plans with a
/// real predictor in a mode of its own (not the snapshot), point robot, no noise: its file and
/// its picture.
fn r_histogram((n, v): (usize, usize), results: &[Outcome]) -> (String, String) {
    let ratios: Vec<(String, Vec<f64>)> = results
        .iter()
        .map(|o| (&o.summary, &o.ratios))
        .filter(|(s, _)| {
            s.setup.radius == 0.0
                && s.setup.sensor_noise == Some(0.0)
                && s.setup
                    .predictor
                    .as_deref()
                    .is_some_and(|p| p != Forecast::Oracle.name())
        })
        .filter(|(s, _)| s.setup.safety.is_some_and(|m| m != Safety::Snapshot))
        .map(|(s, r)| {
            (
                format!(
                    "{} + {}, {}",
                    s.setup.planner,
                    or_na(s.setup.predictor.as_deref()),
                    or_na(s.setup.safety)
                ),
                r.clone(),
            )
        })
        .collect();
    (
        format!("docs/images/table3-r-{n}.svg"),
        ppide_viz::plot::histogram(
            &format!("Table 3: distribution of R, {n} obstacles ({v} vertices)"),
            "R = length / |pq|",
            &ratios,
            1.0,
            1.6,
            24,
        ),
    )
}

/// The timed mode's outcome against its margin: what the default is chosen from.
fn margin_markdown(records: &RecordSet, sims: u64) -> Result<String, TaskError> {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\n## The timed mode's margin\n\nTimed safety, point robot, {sims} runs a row (seeds 1..{sims}), \
         at 10 obstacles / 50 vertices and 50 / 250, AR prediction; the default margin is chosen from this table.\n"
    );
    out.push_str("| obstacles | planner | predictor | margin / m | runs without collision | collisions | mean travel time / s |\n|---|---|---|---|---|---|---|\n");
    // AR only: the default is chosen on it, and BP's rows would add about half an hour.
    for size in MARGIN_SIZES {
        for m in MARGINS {
            let rec = records.get(&margin_setup(size, sims, m))?;
            for p in &rec.header.planners {
                let s = summarize(&rec.batch_runs(p));
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {m} | {} | {} | {} |",
                    size.0,
                    s.setup.planner,
                    or_na(s.setup.predictor.as_deref()),
                    pct(s.outcome.collision_free_rate),
                    s.outcome.collisions,
                    shown(s.outcome.mean_travel_time, 1)
                );
            }
        }
    }
    Ok(out)
}

/// Success against obstacle speed for every safety mode, with its plot.
fn sweep_markdown(records: &RecordSet, sims: u64) -> Result<(String, String), TaskError> {
    use ppide_viz::plot::{Series, line_plot};
    let mut out = String::new();
    out.push_str("\n## Success against obstacle speed (beyond the paper)\n\n");
    let _ = writeln!(
        out,
        "PPIDE, 10 obstacles / 50 vertices, point robot, {sims} runs a point, obstacle speeds up to the given \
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
    for kind in SWEEP_KINDS {
        for safety in SWEEP_SAFETY {
            let name = forecast(kind).name();
            let _ = write!(out, "| {name} | {safety} |");
            let mut points = Vec::new();
            for f in SWEEP_FRACTIONS {
                let s = summarize(
                    &records
                        .get(&sweep_setup(sims, kind, safety, f))?
                        .batch_runs("ppide"),
                );
                let _ = write!(
                    out,
                    " {} / {} / {} |",
                    pct(s.outcome.success_rate),
                    pct(s.outcome.collision_free_rate),
                    shown(s.outcome.mean_ratio, 3)
                );
                points.push((f, s.outcome.collision_free_rate));
            }
            curves.push(Series {
                name: format!("{name}, {safety}"),
                points,
            });
            out.push('\n');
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
    Ok((out, plot))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_batch_has_its_own_file_name() {
        let all = batches(FULL);
        assert_eq!(all.len(), 2 * (2 + ROWS.len()) + 3 * 3 * 7 + 2 * 5);
        let mut names: Vec<String> = all.iter().map(BenchSetup::name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), all.len());
    }
}
