//! Navigation among the recorded crowds: robot crossings through the ETH/UCY pedestrians at
//! pedestrian-like settings (1.2 m/s, radius 0.3 m, rounds of 0.4 s, the data's rate), with
//! the people not reacting to the robot ("invisible robot"), for docs/pedestrians.md. Every
//! crossing's run is kept as a record (data/records/crossings/), and the table is built from
//! the records.

use crate::records::RecordSet;
use crate::{TaskError, at};
use ppide_pedestrians::{BENCHMARKS, ImportOptions, Recording, SECONDS_PER_FRAME, import, parse};
use ppide_planner::{SimConfig, run};
use ppide_predict::PredictorKind;
use ppide_records::{FORMAT, Header, Keys, Record, Records, Shard};
use ppide_scene::DynamicProblem;
use ppide_sim::RunReport;
use ppide_spacetime::reference_run;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// Seconds of recording per crossing (its time limit).
pub const CROSSING_SECONDS: f64 = 40.0;
/// Crossings per benchmark: windows starting every `CROSSING_SECONDS` from the start.
pub const CROSSINGS: usize = 8;
/// The benchmark and crossing whose replay docs/images/ keeps.
pub const REPLAY: (&str, usize) = ("ZARA1", 1);
/// Where that replay is written.
pub const REPLAY_PATH: &str = "docs/images/pedestrians-crossing.html";
/// Where the crossings' records are kept, relative to the workspace root.
pub const CROSSINGS_RECORDS: &str = "data/records/crossings";

/// Marks the start of the crossings in docs/pedestrians.md.
pub const CROSSINGS_BEGIN: &str = "<!-- crossings: begin (built from data/records/crossings/, which `cargo xtask pedestrians` rewrites; checked against them) -->";
/// Marks its end.
pub const CROSSINGS_END: &str = "<!-- crossings: end -->";

/// The crossings section of an existing file (empty if it has none).
pub fn section_of(file: &str) -> String {
    crate::pedestrians::between(file, CROSSINGS_BEGIN, CROSSINGS_END)
}

/// The crossings section, from the committed records.
pub fn committed_markdown() -> Result<String, TaskError> {
    let dir = crate::workspace_root().join(CROSSINGS_RECORDS);
    markdown(&RecordSet::load(&dir)?)
}

/// The predictors the crossings are run with (and the oracle).
const FORECASTS: [Option<PredictorKind>; 4] = [
    None,
    Some(PredictorKind::Cv),
    Some(PredictorKind::Ar),
    Some(PredictorKind::Bp),
];

/// One batch of crossings: a benchmark's, with one planner and predictor (the header's
/// setup of its records; kind `crossings`, key `crossing`, the window's index).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossingSetup {
    /// The benchmark's name.
    pub benchmark: String,
    /// The benchmark's recordings (in data/eth-ucy), taken in order: the crossings are cut
    /// from them ([`attempts`]).
    pub files: Vec<String>,
    /// Windows tried.
    pub crossings: usize,
    /// Seconds per window.
    pub seconds: f64,
    /// `ppide` (the default mode and margin) or `spacetime` (the reference, margin 0).
    pub planner: String,
    /// The predictor (`oracle` for the true future).
    pub predictor: String,
}

/// Every batch of the crossings table, in its order.
pub fn setups() -> Vec<CrossingSetup> {
    let mut out = Vec::new();
    for &(name, files) in &BENCHMARKS {
        let setup = |planner: &str, predictor: &str| CrossingSetup {
            benchmark: name.to_string(),
            files: files.iter().map(|f| f.to_string()).collect(),
            crossings: CROSSINGS,
            seconds: CROSSING_SECONDS,
            planner: planner.to_string(),
            predictor: predictor.to_string(),
        };
        out.push(setup("spacetime", "oracle"));
        for kind in FORECASTS {
            out.push(setup("ppide", crate::table3::forecast(kind).name()));
        }
    }
    out
}

/// One attempted crossing: where it comes from and, if it imported, its problem.
pub struct Attempt {
    /// Its number within the benchmark, from 0.
    pub index: usize,
    /// The recording it is cut from.
    pub file: &'static str,
    /// The window's start, s from the recording's first frame.
    pub from: f64,
    /// The scenario, or why there is none.
    pub problem: Result<DynamicProblem, TaskError>,
}

/// A recording's length, s (first to last frame).
fn duration(rec: &Recording) -> f64 {
    let frames = rec.observations.iter().map(|o| o.frame);
    let (lo, hi) = frames.fold((i64::MAX, i64::MIN), |(a, b), f| (a.min(f), b.max(f)));
    if lo > hi {
        0.0
    } else {
        (hi - lo) as f64 * SECONDS_PER_FRAME
    }
}

/// One window of a recording as a dynamic problem, or why it is none.
fn crossing(rec: &Recording, from: f64) -> Result<DynamicProblem, TaskError> {
    let opts = ImportOptions {
        from: Some(from),
        to: Some(from + CROSSING_SECONDS),
        ..ImportOptions::default()
    };
    let mut s = import(rec, &opts).map_err(at("import"))?;
    s.time_limit = Some(CROSSING_SECONDS);
    s.validate_dynamic().map_err(at("scenario"))
}

/// The crossings of one benchmark: [`CROSSINGS`] windows of [`CROSSING_SECONDS`], starting
/// every [`CROSSING_SECONDS`] from each recording's start, only windows the recording covers
/// whole, taking the benchmark's recordings in order until there are [`CROSSINGS`]. Every
/// attempt is returned, failures to import included; a recording that cannot be read or
/// parsed fails all the crossings still wanted, with the reason.
pub fn attempts(files: &[&'static str]) -> Vec<Attempt> {
    let dir = crate::workspace_root().join(crate::pedestrians::DATA_DIR);
    let mut out: Vec<Attempt> = Vec::new();
    for &file in files {
        let rec = std::fs::read(dir.join(file))
            .map_err(at(&file))
            .and_then(|bytes| parse(&bytes).map_err(at(&file)));
        let windows = match &rec {
            Ok(rec) => (duration(rec) / CROSSING_SECONDS).floor() as usize,
            Err(_) => CROSSINGS,
        };
        for k in 0..windows.min(CROSSINGS - out.len()) {
            let from = k as f64 * CROSSING_SECONDS;
            let problem = match &rec {
                Ok(rec) => crossing(rec, from),
                Err(e) => Err(TaskError::Found(e.to_string())),
            };
            out.push(Attempt {
                index: out.len(),
                file,
                from,
                problem,
            });
        }
        if out.len() == CROSSINGS {
            break;
        }
    }
    out
}

/// The imported crossings of a benchmark's attempts.
fn problems(attempts: &[Attempt]) -> Vec<(usize, DynamicProblem)> {
    attempts
        .iter()
        .filter_map(|a| a.problem.as_ref().ok().map(|p| (a.index, p.clone())))
        .collect()
}

/// The imported crossings of a batch's recordings.
fn crossings(files: &[String]) -> Vec<(usize, DynamicProblem)> {
    let files: Vec<&'static str> = files
        .iter()
        .filter_map(|f| {
            BENCHMARKS
                .iter()
                .flat_map(|(_, fs)| fs.iter())
                .find(|x| **x == f.as_str())
                .copied()
        })
        .collect();
    problems(&attempts(&files))
}

/// The loop of a batch (`None` for the reference).
fn config(setup: &CrossingSetup) -> Option<SimConfig> {
    let kind = FORECASTS
        .into_iter()
        .find(|k| crate::table3::forecast(*k).name() == setup.predictor)?;
    (setup.planner == "ppide").then(|| SimConfig::ppide(crate::table3::forecast(kind)))
}

/// One crossing's run.
fn run_one(problem: &DynamicProblem, setup: &CrossingSetup) -> RunReport {
    match config(setup) {
        Some(cfg) => run(problem, &cfg, false).0,
        None => reference_run(problem, 0.0).report,
    }
}

/// A run's record line: the report and its crossing's index.
fn record(k: usize, report: &RunReport) -> Result<Record, TaskError> {
    let mut v = serde_json::to_value(report).map_err(|e| e.to_string())?;
    v["crossing"] = serde_json::json!(k);
    let serde_json::Value::Object(fields) = v else {
        return Err("a run report is a JSON object".into());
    };
    Ok(Record::from_fields(fields, "crossing")?)
}

/// Runs every batch of crossings; `commit` names the build.
pub fn run_records(commit: &str, progress: &dyn Fn(&str)) -> Result<Vec<Records>, TaskError> {
    let mut out = Vec::new();
    for setup in setups() {
        let clock = std::time::Instant::now();
        let problems = crossings(&setup.files);
        let reports: Vec<(usize, RunReport)> = problems
            .par_iter()
            .map(|(k, p)| (*k, run_one(p, &setup)))
            .collect();
        let header = Header {
            records: FORMAT,
            kind: "crossings".to_string(),
            key: "crossing".to_string(),
            setup: serde_json::to_value(&setup).map_err(|e| e.to_string())?,
            planners: vec![setup.planner.clone()],
            commit: commit.to_string(),
            shard: Shard::WHOLE,
            keys: Keys::from_sorted(reports.iter().map(|(k, _)| *k as u64).collect()),
        };
        let runs = reports
            .iter()
            .map(|(k, r)| record(*k, r))
            .collect::<Result<_, _>>()?;
        out.push(Records { header, runs });
        progress(&format!(
            "crowds {} {} {}: {:.1} s",
            setup.benchmark,
            setup.planner,
            setup.predictor,
            clock.elapsed().as_secs_f64()
        ));
    }
    Ok(out)
}

/// Reruns one crossing of a batch; an error says what differs from its record.
pub fn rerun(batch: &Records, run: &Record) -> Result<(), TaskError> {
    let setup: CrossingSetup =
        serde_json::from_value(batch.header.setup.clone()).map_err(at("setup"))?;
    let (k, problem) = crossings(&setup.files)
        .into_iter()
        .find(|(k, _)| *k as u64 == run.key)
        .ok_or_else(|| format!("{}: no crossing {}", setup.files.join(", "), run.key))?;
    let again = record(k, &run_one(&problem, &setup))?;
    let diff = crate::verify::differences(&again.fields, &run.fields);
    if diff.is_empty() {
        Ok(())
    } else {
        Err(format!("does not reproduce its record: {}", diff.join("; ")).into())
    }
}

/// One row: a benchmark and predictor over its crossings.
struct Row {
    attempted: usize,
    runs: usize,
    success: usize,
    collided: usize,
    times: Vec<f64>,
    min_clearance: f64,
}

impl Row {
    fn of(attempted: usize, reports: &[&RunReport]) -> Row {
        let mut row = Row {
            attempted,
            runs: reports.len(),
            success: 0,
            collided: 0,
            times: Vec::new(),
            min_clearance: f64::INFINITY,
        };
        for r in reports {
            row.success += usize::from(r.result.reached && r.result.collisions == 0);
            row.collided += usize::from(r.result.collisions > 0);
            if r.result.reached {
                row.times.push(r.result.travel_time);
            }
            row.min_clearance = row
                .min_clearance
                .min(r.result.min_clearance.unwrap_or(f64::INFINITY));
        }
        row
    }

    /// The table row of benchmark `name` for `planner` with predictions from `predictor`.
    fn markdown(&self, name: &str, planner: &str, predictor: &str) -> String {
        let mean = if self.times.is_empty() {
            "-".to_string()
        } else {
            format!(
                "{:.1}",
                self.times.iter().sum::<f64>() / self.times.len() as f64
            )
        };
        format!(
            "| {name} | {planner} | {predictor} | {} | {} | {}/{} | {} | {mean} | {:.3} |",
            self.attempted,
            self.attempted - self.runs,
            self.success,
            self.attempted,
            self.collided,
            self.min_clearance
        )
    }
}

/// The batch of crossings with this setup.
fn get<'a>(set: &'a RecordSet, setup: &CrossingSetup) -> Result<&'a Records, TaskError> {
    let wanted = serde_json::to_value(setup).unwrap_or_default();
    set.batches
        .iter()
        .find(|b| b.header.kind == "crossings" && b.header.setup == wanted)
        .ok_or_else(|| {
            TaskError::Found(format!(
                "{CROSSINGS_RECORDS}: no records of {} {} {}: run `cargo xtask pedestrians`",
                setup.benchmark, setup.planner, setup.predictor
            ))
        })
}

/// The crossings section of docs/pedestrians.md, from the records of every batch.
pub fn markdown(set: &RecordSet) -> Result<String, TaskError> {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "## Navigation among the recorded crowds\n\n\
         Robot crossings through each benchmark's recorded people: {CROSSINGS} windows of {CROSSING_SECONDS} s, \
         starting every {CROSSING_SECONDS} s from a recording's start, only windows the recording covers whole, \
         taken from the benchmark's recordings in order until there are {CROSSINGS} (the list below names each), \
         each imported with `ppide import eth-ucy --from T --to T+{CROSSING_SECONDS}` \
         (every pedestrian a 12-gon of radius 0.3 m on its recorded track, present only while recorded), the \
         robot at 1.2 m/s with radius 0.3 m, rounds of 0.4 s, from the middle of the scene's left side to \
         the middle of its right side (moved along the side to a free spot when a person stands there at \
         t = 0), PPIDE in its default (receding) mode with the default margin. The people do not react to the robot, as in \
         CrowdNav's \"invisible robot\" setting. Every attempted crossing counts: one that fails to import \
         is counted in its own column and as no success. Success: the goal reached within the \
         {CROSSING_SECONDS} s with no collision. The spacetime rows are the space-time reference (docs/reference.md, \
         margin 0): it knows the recorded future, so its time to goal is what the best collision-free crossing \
         takes, and where it fails no crossing was possible on its lattice. Built from the records in {CROSSINGS_RECORDS}/ \
         (one JSON line per crossing), which `cargo xtask tables --verify N` reruns.\n"
    );
    let all: Vec<(&str, Vec<Attempt>)> = BENCHMARKS
        .iter()
        .map(|&(name, files)| (name, attempts(files)))
        .collect();
    out.push_str(&attempts_table(&all));
    out.push_str("\n| benchmark | planner | predictor | crossings attempted | not imported | success | with a collision | mean time to goal / s | min clearance / m |\n|---|---|---|---|---|---|---|---|---|\n");
    for setup in setups() {
        let attempted = all
            .iter()
            .find(|(name, _)| *name == setup.benchmark)
            .map_or(0, |(_, a)| a.len());
        let reports: Vec<&RunReport> = get(set, &setup)?.runs.iter().map(|r| &r.report).collect();
        // The predictor as the runs report it: none for the space-time reference.
        let predictor = reports.first().map_or_else(
            || setup.predictor.clone(),
            |r| ppide_records::or_na(r.setup.predictor.as_deref()),
        );
        let _ = writeln!(
            out,
            "{}",
            Row::of(attempted, &reports).markdown(&setup.benchmark, &setup.planner, &predictor)
        );
    }
    let _ = writeln!(
        out,
        "\nThe replay of {}'s crossing {} with AR prediction in the default loop (each round's \
         planned space-time trajectory, and the prediction sets growing with the lead): \
         [{}](images/pedestrians-crossing.html) (download and open it in a browser).",
        REPLAY.0, REPLAY.1, REPLAY_PATH
    );
    Ok(out)
}

/// The list of every attempted crossing: benchmark, number, recording, window, people.
fn attempts_table(all: &[(&str, Vec<Attempt>)]) -> String {
    let mut out = String::from(
        "\n| benchmark | crossing | recording | window / s | people | imported |\n|---|---|---|---|---|---|\n",
    );
    for (name, attempts) in all {
        for a in attempts {
            let (people, imported) = match &a.problem {
                Ok(p) => (p.obstacles.len().to_string(), "yes".to_string()),
                Err(e) => ("-".to_string(), format!("no: {e}")),
            };
            let _ = writeln!(
                out,
                "| {name} | {} | {} | {:.0} to {:.0} | {people} | {imported} |",
                a.index,
                a.file,
                a.from,
                a.from + CROSSING_SECONDS
            );
        }
        if attempts.len() < CROSSINGS {
            let _ = writeln!(
                out,
                "| {name} | - | - | - | - | {} crossings short: the recordings hold no more whole windows |",
                CROSSINGS - attempts.len()
            );
        }
    }
    out
}

/// The replay of crossing `REPLAY.1` of benchmark `REPLAY.0` with AR prediction.
pub fn replay() -> Option<String> {
    let (_, files) = BENCHMARKS.iter().find(|(n, _)| *n == REPLAY.0)?;
    let problems = problems(&attempts(files));
    let (_, p) = problems.iter().find(|(k, _)| *k == REPLAY.1)?;
    let cfg = SimConfig::ppide(crate::table3::forecast(Some(PredictorKind::Ar)));
    let (report, Some(trace)) = run(p, &cfg, true) else {
        return None;
    };
    ppide_viz::replay_html(
        &format!("{}, crossing {} (recorded pedestrians)", REPLAY.0, REPLAY.1),
        &trace,
        Some(&report),
    )
    .ok()
}
