//! Repository chores, run as `cargo xtask <task>` (an alias in .cargo/config.toml); the
//! arguments are parsed by clap (`cargo xtask --help`, `cargo xtask <task> --help`).
//!
//! - `cargo xtask tables [--quick | --check]`: regenerate docs/tables.md (the paper's tables
//!   with our figures beside them; over an hour on 2 cores, for the BP rows of Table 3); `--quick`
//!   regenerates only the fast sections and keeps the full Table 3; `--check` fails when the
//!   fast sections are stale.
//! - `cargo xtask pedestrians [--quick | --check]`: regenerate docs/pedestrians.md and
//!   docs/images/pedestrians-scene.svg (our predictors on the ETH/UCY pedestrians beside the
//!   published results; a few minutes, for the BP rows); `--quick` regenerates every predictor
//!   but BP (seconds) and the picture and keeps the slow section (BP rows and fit times);
//!   `--check` fails when those are stale (fit times are measured, so never checked).
//!   `cargo test` checks the kinematic baselines and the picture only (AR and RBF are slow in a
//!   debug build).
//! - `cargo xtask docs [--check]`: run every `ppide` command of README.md and docs/*.md (in
//!   a scratch folder each, with the release binary) and write the outputs they show under
//!   `<!-- output: COMMAND -->`; `--check` writes nothing and fails when a command fails or a
//!   shown output is stale (CI runs it; `cargo test` runs the same check with the debug
//!   binary, leaving the dynamic runs to it: tests/docs.rs). Regenerate after changing what
//!   ppide prints.
//! - `cargo xtask browser-test`: open the default replay in headless Chromium and check from
//!   the page that it plays (CI installs Chromium first).
//! - `cargo xtask proptest [--cases N]`: the property tests of reach, the planners and the timed
//!   safety mode with many cases (default 20000; try `--cases 200` for the safety mode alone:
//!   each case is a whole dynamic run), in release mode.
//! - `cargo xtask static-stats [--sims N] [--seed S]`: the paper's search against the exact
//!   optimum on random static scenes of 10/50 and 50/250: mean R, how often the paper's
//!   algorithm needed repairs or fell back. Run it with `--release` semantics (it builds itself
//!   in the dev profile; the figures are lengths, not times).
//! - `cargo xtask fuzz --seconds N [--target NAME]`: build the libFuzzer targets in fuzz/
//!   (stable toolchain), replay their committed inputs, fuzz each (or NAME) for N seconds;
//!   fails on any crash, timeout or out-of-memory, naming the saved input
//!   (docs/reliability.md).

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser};
use std::process::{Command, ExitCode};

/// Repository chores for ppide.
#[derive(Parser)]
#[command(name = "cargo xtask", bin_name = "cargo xtask")]
enum Task {
    /// Regenerate docs/tables.md and its pictures (over an hour on 2 cores, for Table 3's BP rows).
    Tables(Mode),
    /// Regenerate docs/pedestrians.md and its pictures (a few minutes, for the BP rows).
    Pedestrians(Mode),
    /// Run every ppide command of README.md and docs/*.md and write the outputs they show.
    Docs {
        /// Write nothing; fail when a command fails or a shown output is stale.
        #[arg(long)]
        check: bool,
    },
    /// Open the default replay in headless Chromium and check from the page that it plays.
    BrowserTest,
    /// The property tests of reach, the planners and the timed safety mode with many cases, in
    /// release mode.
    Proptest {
        /// Cases per property (try 200 for the safety mode alone: each case is a whole run).
        #[arg(long, default_value_t = 20000)]
        cases: u32,
    },
    /// The paper's search against the exact optimum on random static scenes.
    StaticStats {
        /// Scenes per size.
        #[arg(long, default_value_t = 500)]
        sims: u64,
        /// The first scene's seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Build the libFuzzer targets, replay their committed inputs, fuzz each for a while.
    Fuzz {
        /// Seconds of fuzzing per target.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        seconds: u64,
        /// Fuzz only this target.
        #[arg(long, value_parser = PossibleValuesParser::new(xtask::fuzz::TARGETS))]
        target: Option<String>,
    },
}

/// How much of a generated document to redo.
#[derive(Args)]
#[group(multiple = false)]
struct Mode {
    /// Regenerate only the fast sections and keep the slow one from the file.
    #[arg(long)]
    quick: bool,
    /// Write nothing; fail when the fast sections or the pictures are stale.
    #[arg(long)]
    check: bool,
}

impl Mode {
    /// (check, quick): a check regenerates only what is quick.
    fn flags(&self) -> (bool, bool) {
        (self.check, self.quick || self.check)
    }
}

fn main() -> ExitCode {
    match Task::parse() {
        Task::Tables(mode) => tables(mode.flags()),
        Task::Pedestrians(mode) => pedestrians(mode.flags()),
        Task::Docs { check } => docs(check),
        Task::BrowserTest => match xtask::browser::run() {
            Ok(msg) => {
                eprintln!("xtask: browser test passed: {msg}");
                ExitCode::SUCCESS
            }
            Err(msg) => {
                eprintln!("xtask: browser test FAILED: {msg}");
                ExitCode::FAILURE
            }
        },
        Task::Proptest { cases } => proptest(cases),
        Task::StaticStats { sims, seed } => static_stats(sims, seed),
        Task::Fuzz { seconds, target } => fuzz(seconds, target.as_deref()),
    }
}

fn docs(check: bool) -> ExitCode {
    use xtask::docs::{Runner, documents, process};
    let root = xtask::workspace_root();
    let built = Command::new(env!("CARGO"))
        .args(["build", "--release", "--quiet", "-p", "ppide-cli"])
        .current_dir(&root)
        .status();
    if !built.is_ok_and(|s| s.success()) {
        eprintln!("xtask: cannot build the ppide binary");
        return ExitCode::FAILURE;
    }
    let runner = Runner {
        bin_dir: root.join("target/release"),
        root: root.clone(),
        light: false,
    };
    let mut bad = false;
    for doc in documents(&root) {
        let name = doc
            .strip_prefix(&root)
            .unwrap_or(&doc)
            .display()
            .to_string();
        let text = std::fs::read_to_string(&doc).unwrap_or_default();
        let scratch = root.join("target/docs").join(name.replace('/', "-"));
        let report = match process(&text, &runner, &scratch) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("xtask: {name}: {e}");
                return ExitCode::FAILURE;
            }
        };
        for (command, printed) in &report.failed {
            eprintln!("xtask: {name}: `{command}` failed:\n{printed}");
            bad = true;
        }
        if check {
            for (command, _, _) in &report.stale {
                eprintln!("xtask: {name}: the output of `{command}` is stale");
                bad = true;
            }
        } else if report.regenerated != text {
            if let Err(e) = std::fs::write(&doc, &report.regenerated) {
                eprintln!("xtask: {name}: {e}");
                return ExitCode::FAILURE;
            }
            eprintln!("wrote {name}");
        }
        eprintln!("xtask: {name}: {} commands run", report.ran);
    }
    if bad {
        eprintln!(
            "xtask: run `cargo xtask docs` to regenerate the outputs, and fix failing commands"
        );
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn proptest(cases: u32) -> ExitCode {
    eprintln!("xtask: property tests with PROPTEST_CASES={cases}");
    let status = Command::new(env!("CARGO"))
        .args([
            "test",
            "--release",
            "-p",
            "ppide-geometry",
            "-p",
            "ppide-search",
            "-p",
            "ppide-planner",
            "--test",
            "props",
            "--test",
            "safety",
        ])
        .env("PROPTEST_CASES", cases.to_string())
        .status();
    match status {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("xtask: cannot run cargo: {e}");
            ExitCode::FAILURE
        }
    }
}

fn fuzz(seconds: u64, only: Option<&str>) -> ExitCode {
    use xtask::fuzz::{TARGETS, build, run_target};
    let root = xtask::workspace_root();
    let bin = match build(&root) {
        Ok(bin) => bin,
        Err(e) => {
            eprintln!("xtask: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut failed = false;
    for target in TARGETS.iter().filter(|t| only.is_none_or(|o| o == **t)) {
        eprintln!("xtask: fuzzing {target} for {seconds} s");
        let outcome = match run_target(&root, &bin, target, seconds) {
            Ok(o) => o,
            Err(e) => {
                eprintln!("xtask: {target}: {e}");
                failed = true;
                continue;
            }
        };
        let s = &outcome.stats;
        let slowest = outcome
            .slowest_replay
            .as_ref()
            .map_or("-".to_string(), |(f, ms)| format!("{ms} ms ({f})"));
        println!(
            "fuzz {target}: {} committed inputs replayed (slowest {slowest}); {} executions, \
             {} exec/s, {} new units, slowest unit {} s, peak RSS {} MB",
            outcome.replayed,
            s.executions,
            s.exec_per_sec,
            s.new_units,
            s.slowest_secs,
            s.peak_rss_mb
        );
        if let Some(finding) = &outcome.finding {
            println!("fuzz {target}: FAILED: {finding}");
            failed = true;
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn static_stats(sims: u64, seed: u64) -> ExitCode {
    use ppide_scene::{GenParams, generate};
    use ppide_search::{PaperSearch, Planner, Visgraph};
    println!("| scene | planner | mean R | worst R / R* | runs repaired | fallbacks |");
    println!("|---|---|---|---|---|---|");
    for (n, v) in [(10, 50), (50, 250)] {
        let problems: Vec<_> = (seed..seed + sims)
            .map(|s| {
                generate(&GenParams::new(n, v, s))
                    .expect("generator parameters are valid")
                    .validate()
                    .expect("generated scenes validate")
            })
            .collect();
        let best: Vec<f64> = problems
            .iter()
            .map(|p| {
                Visgraph
                    .plan(&p.world, p.start, p.goal)
                    .map_or(f64::NAN, |pl| pl.length())
            })
            .collect();
        let planners: [Box<dyn Planner>; 3] = [
            Box::new(PaperSearch { smooth: false }),
            Box::new(PaperSearch { smooth: true }),
            Box::new(Visgraph),
        ];
        for planner in &planners {
            let (mut r_sum, mut worst, mut repaired, mut fallbacks, mut ok) =
                (0.0, 1.0f64, 0, 0, 0);
            for (p, b) in problems.iter().zip(&best) {
                let Ok(plan) = planner.plan(&p.world, p.start, p.goal) else {
                    continue;
                };
                ok += 1;
                r_sum += plan.length() / p.start.distance(p.goal);
                worst = worst.max(plan.length() / b);
                repaired += usize::from(plan.repairs > 0);
                fallbacks += usize::from(plan.fallback);
            }
            println!(
                "| {n} obstacles / {v} vertices | {} | {:.4} | {:.4} | {}/{ok} | {}/{ok} |",
                planner.name(),
                r_sum / ok as f64,
                worst,
                repaired,
                fallbacks
            );
        }
    }
    ExitCode::SUCCESS
}

fn tables((check, quick): (bool, bool)) -> ExitCode {
    let root = xtask::workspace_root();
    let path = root.join(xtask::TABLES_PATH);
    let current = std::fs::read_to_string(&path).unwrap_or_default();
    let mut files = xtask::quick_files();
    let fresh = if quick {
        xtask::tables_markdown_keeping_full(&current)
    } else {
        let clock = std::time::Instant::now();
        let (full, full_files) = xtask::table3::full_markdown(&|msg| eprintln!("xtask: {msg}"));
        eprintln!(
            "xtask: full tables took {:.0} s",
            clock.elapsed().as_secs_f64()
        );
        files.extend(full_files);
        xtask::assemble(&xtask::quick_markdown(), &full)
    };
    if check {
        let mut stale: Vec<String> = files
            .iter()
            .filter(|(f, text)| {
                !std::fs::read_to_string(root.join(f)).is_ok_and(|committed| {
                    xtask::fresh::same_at_printed_precision(&committed, text)
                })
            })
            .map(|(f, _)| f.clone())
            .collect();
        if !xtask::fresh::same_at_printed_precision(&current, &fresh) {
            stale.insert(0, xtask::TABLES_PATH.to_string());
        }
        if !stale.is_empty() {
            eprintln!(
                "stale: {}: run `cargo xtask tables --quick` (or `cargo xtask tables`) and commit",
                stale.join(", ")
            );
            return ExitCode::FAILURE;
        }
        eprintln!("{} and its pictures are up to date", xtask::TABLES_PATH);
        return ExitCode::SUCCESS;
    }
    files.push((xtask::TABLES_PATH.to_string(), fresh));
    write_files(&root, &files)
}

fn pedestrians((check, quick): (bool, bool)) -> ExitCode {
    use xtask::pedestrians as ped;
    let root = xtask::workspace_root();
    let data = match ped::load() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("xtask: {}: {e}", ped::DATA_DIR);
            return ExitCode::FAILURE;
        }
    };
    let current = std::fs::read_to_string(root.join(ped::PEDESTRIANS_PATH)).unwrap_or_default();
    let files = if quick {
        ped::files_keeping(&data, &current, true)
    } else {
        let progress = |msg: &str| eprintln!("xtask: {msg}");
        let (fast, mut rows) = ped::fast_markdown(&data, &progress);
        let (medium, medium_rows) = ped::medium_markdown(&data, &progress);
        rows.extend(medium_rows);
        let slow_rows = ped::run(&ped::slow_methods(), &data, &progress);
        let (crowds, replay) = xtask::crowds::markdown(&progress);
        let slow = format!("{}\n{crowds}", ped::slow_markdown(&rows, &slow_rows));
        let mut files = vec![
            (
                ped::PEDESTRIANS_PATH.to_string(),
                ped::assemble(&fast, &medium, &slow),
            ),
            (ped::PICTURE_PATH.to_string(), ped::picture(&data)),
        ];
        files.extend(replay.map(|r| (xtask::crowds::REPLAY_PATH.to_string(), r)));
        files
    };
    if check {
        let stale: Vec<&str> = files
            .iter()
            .filter(|(f, text)| {
                let committed = std::fs::read_to_string(root.join(f)).unwrap_or_default();
                !xtask::fresh::same_at_printed_precision(&committed, text)
            })
            .map(|(f, _)| f.as_str())
            .collect();
        if !stale.is_empty() {
            eprintln!(
                "stale: {}: run `cargo xtask pedestrians --quick` (or `cargo xtask pedestrians`) and commit",
                stale.join(", ")
            );
            return ExitCode::FAILURE;
        }
        eprintln!("{} and its picture are up to date", ped::PEDESTRIANS_PATH);
        return ExitCode::SUCCESS;
    }
    write_files(&root, &files)
}

/// Writes generated files under the workspace root, naming each; the first failure ends it.
fn write_files(root: &std::path::Path, files: &[(String, String)]) -> ExitCode {
    for (f, text) in files {
        let target = root.join(f);
        if let Some(dir) = target.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        if let Err(e) = std::fs::write(&target, text) {
            eprintln!("xtask: {}: {e}", target.display());
            return ExitCode::FAILURE;
        }
        eprintln!("wrote {f}");
    }
    ExitCode::SUCCESS
}
