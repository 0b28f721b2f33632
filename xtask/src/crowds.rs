//! Navigation among the recorded crowds: robot crossings through the ETH/UCY pedestrians at
//! pedestrian-like settings (1.2 m/s, radius 0.3 m, rounds of 0.4 s, the data's rate), with
//! the people not reacting to the robot ("invisible robot"), for docs/pedestrians.md.

use ppide_pedestrians::{BENCHMARKS, ImportOptions, import, parse};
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

/// The crossings of one benchmark (its first recording), as dynamic problems.
fn crossings(files: &[&str]) -> Vec<(usize, DynamicProblem)> {
    let dir = crate::workspace_root().join(crate::pedestrians::DATA_DIR);
    let Ok(bytes) = std::fs::read(dir.join(files[0])) else {
        return Vec::new();
    };
    let Ok(rec) = parse(&bytes) else {
        return Vec::new();
    };
    (0..CROSSINGS)
        .filter_map(|k| {
            let from = k as f64 * CROSSING_SECONDS;
            let opts = ImportOptions {
                from: Some(from),
                to: Some(from + CROSSING_SECONDS),
                ..ImportOptions::default()
            };
            let mut s = import(&rec, &opts).ok()?;
            s.time_limit = Some(CROSSING_SECONDS);
            let p = s.validate_dynamic().ok()?;
            Some((k, p))
        })
        .collect()
}

/// One row: a benchmark and predictor over its crossings.
struct Row {
    runs: usize,
    success: usize,
    collided: usize,
    times: Vec<f64>,
    min_clearance: f64,
}

impl Row {
    /// The crossings of `problems` with `cfg`, summed up.
    fn run(problems: &[(usize, DynamicProblem)], cfg: &SimConfig) -> Row {
        let reports: Vec<_> = problems
            .par_iter()
            .map(|(_, p)| run(p, cfg, false).0)
            .collect();
        Row::of(&reports)
    }

    /// The space-time reference's crossings (docs/reference.md), summed up.
    fn reference(problems: &[(usize, DynamicProblem)]) -> Row {
        let reports: Vec<_> = problems
            .par_iter()
            .map(|(_, p)| reference_run(p, 0.0).report)
            .collect();
        Row::of(&reports)
    }

    fn of(reports: &[RunReport]) -> Row {
        let mut row = Row {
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
        let mean = self.times.iter().sum::<f64>() / self.times.len().max(1) as f64;
        format!(
            "| {name} | {planner} | {predictor} | {} | {}/{} | {} | {:.1} | {:.3} |",
            self.runs, self.success, self.runs, self.collided, mean, self.min_clearance
        )
    }
}

/// The crossings section of docs/pedestrians.md, and the replay of [`REPLAY`].
pub fn markdown(progress: &dyn Fn(&str)) -> (String, Option<String>) {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "## Navigation among the recorded crowds\n\n\
         Robot crossings of each recording's first file: {CROSSINGS} windows of {CROSSING_SECONDS} s, \
         starting every {CROSSING_SECONDS} s, each imported with `ppide import eth-ucy --from T --to T+{CROSSING_SECONDS}` \
         (every pedestrian a 12-gon of radius 0.3 m on its recorded track, present only while recorded), the \
         robot at 1.2 m/s with radius 0.3 m, rounds of 0.4 s, from the middle of the scene's left side to \
         the middle of its right side (moved along the side to a free spot when a person stands there at \
         t = 0), PPIDE in timed mode with the default margin. The people do not react to the robot, as in \
         CrowdNav's \"invisible robot\" setting. Success: the goal reached within the {CROSSING_SECONDS} s with no \
         collision. The spacetime rows are the space-time reference (docs/reference.md, margin 0): it knows \
         the recorded future, so its time to goal is what the best collision-free crossing takes, and where \
         it fails no crossing was possible on its lattice.\n"
    );
    out.push_str("| benchmark | planner | predictor | crossings | success | with a collision | mean time to goal / s | min clearance / m |\n|---|---|---|---|---|---|---|---|\n");
    let mut replay = None;
    for &(name, files) in &BENCHMARKS {
        let problems = crossings(files);
        let clock = std::time::Instant::now();
        let reference = Row::reference(&problems);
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
                Row::run(&problems, &cfg).markdown(name, "ppide", forecast.name())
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
