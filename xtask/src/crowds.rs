//! Navigation among the recorded crowds: robot crossings through the ETH/UCY pedestrians at
//! pedestrian-like settings (1.2 m/s, radius 0.3 m, rounds of 0.4 s, the data's rate), with
//! the people not reacting to the robot ("invisible robot"), for docs/pedestrians.md.

use ppide_pedestrians::{BENCHMARKS, ImportOptions, Recording, SECONDS_PER_FRAME, import, parse};
use ppide_planner::{RunReport, SimConfig, run};
use ppide_predict::PredictorKind;
use ppide_scene::DynamicProblem;
use ppide_spacetime::reference_run;
use rayon::prelude::*;
use std::fmt::Write;

/// Seconds of recording per crossing (its time limit).
pub const CROSSING_SECONDS: f64 = 40.0;
/// Crossings per benchmark: windows starting every `CROSSING_SECONDS` from the start.
pub const CROSSINGS: usize = 8;
/// The benchmark and crossing whose replay docs/images/ keeps.
pub const REPLAY: (&str, usize) = ("ZARA1", 1);
/// Where that replay is written.
pub const REPLAY_PATH: &str = "docs/images/pedestrians-crossing.html";

/// The predictors the crossings are run with (and the oracle).
const FORECASTS: [Option<PredictorKind>; 4] = [
    None,
    Some(PredictorKind::Cv),
    Some(PredictorKind::Ar),
    Some(PredictorKind::Bp),
];

/// One attempted crossing: where it comes from and, if it imported, its problem.
pub struct Attempt {
    /// Its number within the benchmark, from 0.
    pub index: usize,
    /// The recording it is cut from.
    pub file: &'static str,
    /// The window's start, s from the recording's first frame.
    pub from: f64,
    /// The scenario, or why there is none.
    pub problem: Result<DynamicProblem, String>,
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
fn crossing(rec: &Recording, from: f64) -> Result<DynamicProblem, String> {
    let opts = ImportOptions {
        from: Some(from),
        to: Some(from + CROSSING_SECONDS),
        ..ImportOptions::default()
    };
    let mut s = import(rec, &opts).map_err(|e| format!("import: {e}"))?;
    s.time_limit = Some(CROSSING_SECONDS);
    s.validate_dynamic().map_err(|e| format!("scenario: {e}"))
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
            .map_err(|e| format!("{file}: {e}"))
            .and_then(|bytes| parse(&bytes).map_err(|e| format!("{file}: {e}")));
        let windows = match &rec {
            Ok(rec) => (duration(rec) / CROSSING_SECONDS).floor() as usize,
            Err(_) => CROSSINGS,
        };
        for k in 0..windows.min(CROSSINGS - out.len()) {
            let from = k as f64 * CROSSING_SECONDS;
            let problem = match &rec {
                Ok(rec) => crossing(rec, from),
                Err(e) => Err(e.clone()),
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
    /// The crossings of `problems` with `cfg`, summed up.
    fn run(attempted: usize, problems: &[(usize, DynamicProblem)], cfg: &SimConfig) -> Row {
        let reports: Vec<_> = problems
            .par_iter()
            .map(|(_, p)| run(p, cfg, false).0)
            .collect();
        Row::of(attempted, &reports)
    }

    /// The space-time reference's crossings (docs/reference.md), summed up.
    fn reference(attempted: usize, problems: &[(usize, DynamicProblem)]) -> Row {
        let reports: Vec<_> = problems
            .par_iter()
            .map(|(_, p)| reference_run(p, 0.0).report)
            .collect();
        Row::of(attempted, &reports)
    }

    fn of(attempted: usize, reports: &[RunReport]) -> Row {
        let mut row = Row {
            attempted,
            runs: reports.len(),
            success: 0,
            collided: 0,
            times: Vec::new(),
            min_clearance: f64::INFINITY,
        };
        for r in reports {
            row.success += usize::from(r.reached && r.collisions == 0);
            row.collided += usize::from(r.collisions > 0);
            if r.reached {
                row.times.push(r.travel_time);
            }
            row.min_clearance = row
                .min_clearance
                .min(r.min_clearance.unwrap_or(f64::INFINITY));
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

/// The crossings section of docs/pedestrians.md, and the replay of [`REPLAY`].
pub fn markdown(progress: &dyn Fn(&str)) -> (String, Option<String>) {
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
         t = 0), PPIDE in timed mode with the default margin. The people do not react to the robot, as in \
         CrowdNav's \"invisible robot\" setting. Every attempted crossing counts: one that fails to import \
         is counted in its own column and as no success. Success: the goal reached within the \
         {CROSSING_SECONDS} s with no collision. The spacetime rows are the space-time reference (docs/reference.md, \
         margin 0): it knows the recorded future, so its time to goal is what the best collision-free crossing \
         takes, and where it fails no crossing was possible on its lattice.\n"
    );
    let all: Vec<(&str, Vec<Attempt>)> = BENCHMARKS
        .iter()
        .map(|&(name, files)| (name, attempts(files)))
        .collect();
    out.push_str(&attempts_table(&all));
    out.push_str("\n| benchmark | planner | predictor | crossings attempted | not imported | success | with a collision | mean time to goal / s | min clearance / m |\n|---|---|---|---|---|---|---|---|---|\n");
    let mut replay = None;
    for (name, attempts) in &all {
        let (name, attempted) = (*name, attempts.len());
        let problems = problems(attempts);
        let clock = std::time::Instant::now();
        let reference = Row::reference(attempted, &problems);
        let _ = writeln!(out, "{}", reference.markdown(name, "spacetime", "oracle"));
        progress(&format!(
            "crowds {name} spacetime reference: {:.1} s",
            clock.elapsed().as_secs_f64()
        ));
        for kind in FORECASTS {
            let clock = std::time::Instant::now();
            let forecast = crate::table3::forecast(kind);
            let cfg = SimConfig::ppide(forecast);
            let _ = writeln!(
                out,
                "{}",
                Row::run(attempted, &problems, &cfg).markdown(name, "ppide", forecast.name())
            );
            progress(&format!(
                "crowds {name} {}: {:.1} s",
                forecast.name(),
                clock.elapsed().as_secs_f64()
            ));
            if name == REPLAY.0 && kind == Some(PredictorKind::Ar) {
                replay = crossing_replay(name, &problems, &cfg);
            }
        }
    }
    let _ = writeln!(
        out,
        "\nThe replay of {}'s crossing {} with AR prediction: [{}](images/pedestrians-crossing.html) \
         (download and open it in a browser).",
        REPLAY.0, REPLAY.1, REPLAY_PATH
    );
    (out, replay)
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

/// The replay of crossing `REPLAY.1` of benchmark `name`, if it has one.
fn crossing_replay(
    name: &str,
    problems: &[(usize, DynamicProblem)],
    cfg: &SimConfig,
) -> Option<String> {
    let (_, p) = problems.iter().find(|(k, _)| *k == REPLAY.1)?;
    let (report, Some(trace)) = run(p, cfg, true) else {
        return None;
    };
    ppide_viz::replay_html(
        &format!("{name}, crossing {} (recorded pedestrians)", REPLAY.1),
        &trace,
        Some(&report),
    )
    .ok()
}
