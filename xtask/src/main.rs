//! Repository chores, run as `cargo xtask <task>` (an alias in .cargo/config.toml); the
//! arguments are parsed by clap (`cargo xtask --help`, `cargo xtask <task> --help`).
//!
//! - `cargo xtask tables [--quick | --check | --verify N | --from DIR | --plan DIR]`: regenerate
//!   docs/tables.md (the paper's tables with our figures beside them). The full section (Table 3,
//!   the speed sweep, the margin table) is built from the records of its runs in
//!   data/records/tables/: by default every batch's shards not made yet are made in
//!   target/records/tables (about two hours on 2 cores, resumable) and then used as `--from`;
//!   `--from DIR` builds from the shards in DIR (from a cluster) and replaces the committed
//!   records; `--plan DIR` prints the shard commands, one a line (docs/cluster.md); `--quick`
//!   rebuilds from the committed records without running; `--check` fails when a section is not
//!   what the code and the records give (the full section byte for byte); `--verify N` checks,
//!   then reruns N runs chosen from a printed seed and fails unless each reproduces its record
//!   in every outcome field. `--sims N` caps the runs per batch (a preview).
//! - `cargo xtask cluster-test`: a single-node Slurm (munge, slurmctld, slurmd on localhost, as
//!   root) runs scripts/slurm/table3.sbatch as an array over a small batch's shards; the
//!   merged records must equal a single run's; a removed shard is resumed; then it stops.
//! - `cargo xtask pedestrians [--quick | --check | --crossings]`: regenerate docs/pedestrians.md
//!   and docs/images/pedestrians-scene.svg (our predictors on the ETH/UCY pedestrians beside the
//!   published results, and robot crossings of the crowds; a few minutes, for the BP rows);
//!   `--quick` regenerates every predictor but BP (seconds), the picture and the replay of one
//!   crossing (docs/images/pedestrians-crossing.html), keeps the slow
//!   section (BP rows and fit times) and builds the crossings from their records in
//!   data/records/crossings/; `--crossings` reruns the crossings (their records too), then as
//!   `--quick`; `--check` fails when those are stale or the slow section does not hold
//!   together (fit times are measured, so only their labels are checked).
//!   `cargo test` checks the kinematic baselines, the crossings against their records, the
//!   picture and the replay (AR and RBF are slow in a debug build).
//! - `cargo xtask crowdnav [--episodes N] [--quick | --check]`: regenerate docs/crowdnav.md
//!   (PPIDE and A* with every predictor, and the space-time reference, over N CrowdNav-style
//!   circle crossings, default 1,000, beside CrowdNav's published rows); `--quick` regenerates
//!   the setup and the smoke table and keeps the full table; `--check` fails when those are
//!   stale or the full table does not hold together (`cargo test` runs it).
//! - `cargo xtask coverage [--quick | --check]`: regenerate docs/coverage.md (the coverage of
//!   the calibrated prediction sets per lead time on Table 3's scenes and ETH/UCY, and the
//!   tuning of their settings on held-out seeds; about ten minutes on 2 cores, for BP and the
//!   tuning grid); `--quick` regenerates the fast section (the kinematic predictors) and keeps
//!   the full one; `--check` (run by `cargo test`) fails when the fast section is stale or the
//!   full one does not hold together (read back: `xtask::sections`).
//! - `cargo xtask docs [--check]`: run every `ppide` command of README.md and docs/*.md (in
//!   a scratch folder each, with the release binary) and write the outputs they show under
//!   `<!-- output: COMMAND -->`; `--check` writes nothing and fails when a command fails or a
//!   shown output is stale (CI runs it; `cargo test` runs the same check with the debug
//!   binary, leaving the dynamic runs to it: tests/docs.rs). Regenerate after changing what
//!   ppide prints.
//! - `cargo xtask browser-test`: open the default replay in headless Chromium and check from
//!   the page that it plays (CI installs Chromium first).
//! - `cargo xtask proptest [--cases N] [--run-cases M] [--seed S]`: random exploration of every
//!   property test, in release mode, from a fresh seed (printed; `--seed` repeats a run): the
//!   static properties (reach, the planners, exact numbers, grid A*) with N cases each (default
//!   20000), the ones whose every case is a whole dynamic run (the safety properties of the
//!   loop, the space-time reference) with M (default 500). `cargo test` runs the same
//!   properties from the fixed seed in .cargo/config.toml, so it gives the same result every
//!   time.
//! - `cargo xtask static-stats [--sims N] [--seed S]`: the paper's search against the exact
//!   optimum on random static scenes of 10/50 and 50/250: mean R, how often the paper's
//!   algorithm needed repairs or fell back. Run it with `--release` semantics (it builds itself
//!   in the dev profile; the figures are lengths, not times).
//! - `cargo xtask perf [--check]`: run the peer benchmark (our exact optimum against the
//!   polyanya crate, side by side; about 10 minutes) and write its table into
//!   docs/performance.md; `--check` reruns only its facts (sizes, bytes, lengths: no timing)
//!   and fails when the table's are stale.
//! - `cargo xtask fuzz --seconds N [--runs N] [--target NAME]`: build the libFuzzer targets in fuzz/
//!   (stable toolchain), replay their committed inputs, fuzz each (or NAME) for N seconds;
//!   fails on any crash, timeout or out-of-memory, naming the saved input
//!   (docs/reliability.md).

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser};
use std::process::{Command, ExitCode};
use xtask::{TaskError, at};

/// Repository chores for ppide.
#[derive(Parser)]
#[command(name = "cargo xtask", bin_name = "cargo xtask")]
enum Task {
    /// Regenerate docs/tables.md and its pictures; the full section from the records of its
    /// runs (about two hours on 2 cores to make them all, for Table 3's BP rows).
    Tables(xtask::tables_task::TablesArgs),
    /// Regenerate docs/pedestrians.md and its pictures (a few minutes, for the BP rows).
    Pedestrians {
        #[command(flatten)]
        mode: Mode,
        /// Rerun the crowd crossings only (their records in data/records/crossings/, their
        /// section and replay), then as --quick.
        #[arg(long, conflicts_with_all = ["quick", "check"])]
        crossings: bool,
    },
    /// Regenerate docs/crowdnav.md: every planner and predictor among CrowdNav-style crowds.
    Crowdnav {
        /// Episodes of the full table (seeds 1 to N).
        #[arg(long, default_value_t = xtask::crowdnav::DEFAULT_EPISODES, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        episodes: u64,
        #[command(flatten)]
        mode: Mode,
    },
    /// Regenerate docs/coverage.md (about ten minutes on 2 cores, for BP and the tuning grid).
    Coverage(Mode),
    /// Run every ppide command of README.md and docs/*.md and write the outputs they show.
    Docs {
        /// Write nothing; fail when a command fails or a shown output is stale.
        #[arg(long)]
        check: bool,
    },
    /// Open the default replay in headless Chromium and check from the page that it plays.
    BrowserTest,
    /// Start a single-node Slurm here (as root; Debian's slurm-wlm and munge), submit the
    /// array script over a batch's shards, check the merged records equal a single run's,
    /// resume a failed shard, and stop what it started.
    ClusterTest,
    /// Random exploration of every property test with many cases, in release mode, from a
    /// fresh seed (printed).
    Proptest {
        /// Cases per static property (reach, the planners, exact numbers, grid A*).
        #[arg(long, default_value_t = 20000)]
        cases: u32,
        /// Cases per property whose every case is a whole dynamic run (the loop's safety, the
        /// space-time reference).
        #[arg(long, default_value_t = 500)]
        run_cases: u32,
        /// The seed to draw from (default: a fresh one, from the clock).
        #[arg(long)]
        seed: Option<u64>,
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
    /// Run the peer benchmark (ours against polyanya) and write its table into
    /// docs/performance.md (about 10 minutes).
    Perf {
        /// Write nothing; rerun only the facts (no timing) and fail when the table's are stale.
        #[arg(long)]
        check: bool,
        /// Do not run the benchmark: take the facts from this saved output of it and the
        /// timings from its criterion estimates in target/criterion.
        #[arg(long, conflicts_with = "check")]
        reuse: Option<std::path::PathBuf>,
    },
    /// Build the libFuzzer targets, replay their committed inputs, fuzz each for a while.
    Fuzz {
        /// Seconds of fuzzing per target.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        seconds: u64,
        /// Fuzz only this target.
        #[arg(long, value_parser = PossibleValuesParser::new(xtask::fuzz::TARGETS))]
        target: Option<String>,
        /// Stop each target after this many executions, if that comes before the seconds
        /// (`-runs` of libFuzzer: a run of exactly 10^6, docs/reliability.md).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        runs: Option<u64>,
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
        Task::Tables(args) => match xtask::tables_task::tables(&args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("xtask: {e}");
                ExitCode::FAILURE
            }
        },
        Task::Pedestrians {
            mode,
            crossings: again,
        } => {
            if again {
                let root = xtask::workspace_root();
                if let Err(e) = crossings(&root, &|m| eprintln!("xtask: {m}")) {
                    eprintln!("xtask: {e}");
                    return ExitCode::FAILURE;
                }
            }
            let (check, quick) = mode.flags();
            pedestrians((check, quick || again))
        }
        Task::Crowdnav { episodes, mode } => crowdnav(episodes, mode.flags()),
        Task::Coverage(mode) => coverage(mode.flags()),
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
        Task::ClusterTest => {
            match xtask::cluster::cluster_test(&xtask::workspace_root(), &|m| {
                eprintln!("xtask: {m}")
            }) {
                Ok(()) => {
                    eprintln!("xtask: cluster test passed");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("xtask: cluster test FAILED: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Task::Proptest {
            cases,
            run_cases,
            seed,
        } => proptest(cases, run_cases, seed),
        Task::StaticStats { sims, seed } => static_stats(sims, seed),
        Task::Fuzz {
            seconds,
            target,
            runs,
        } => fuzz((seconds, runs), target.as_deref()),
        Task::Perf { check, reuse } => perf(check, reuse.as_deref()),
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

fn perf(check: bool, reuse: Option<&std::path::Path>) -> ExitCode {
    use xtask::perf;
    let root = xtask::workspace_root();
    let path = root.join(perf::PERF_PATH);
    let current = std::fs::read_to_string(&path).unwrap_or_default();
    let table_lines = |s: &str| -> String {
        s.lines()
            .filter(|l| l.starts_with('|'))
            .map(|l| l.to_string() + "\n")
            .collect()
    };
    let run = match reuse {
        Some(f) => std::fs::read(f)
            .map(|b| String::from_utf8_lossy(&b).into_owned())
            .map_err(at(f.display())),
        None => perf::run_bench(&root, check),
    };
    let stdout = match run {
        Ok(s) => s,
        Err(e) => {
            eprintln!("xtask: {e}");
            return ExitCode::FAILURE;
        }
    };
    let facts = match perf::parse_facts(&stdout) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("xtask: {e}");
            return ExitCode::FAILURE;
        }
    };
    if check {
        let fresh = perf::table(&facts, None);
        let committed = perf::section(&current).map(table_lines).unwrap_or_default();
        if perf::untimed(&committed) != fresh {
            eprintln!(
                "stale: {}: run `cargo xtask perf` and commit",
                perf::PERF_PATH
            );
            return ExitCode::FAILURE;
        }
        eprintln!("{}: the peer table's facts are up to date", perf::PERF_PATH);
        return ExitCode::SUCCESS;
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let loads: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("load\t"))
        .collect();
    let (before, after) = (
        loads.first().copied().unwrap_or("unknown"),
        loads.last().copied().unwrap_or("unknown"),
    );
    let body = format!(
        "\nGenerated by `cargo xtask perf` (criterion medians of `cargo bench -p ppide-search \
         --bench peer -- {}`, ours and polyanya in one run; load average {before} before and {} \
         after, on 2 cores). Ratios are polyanya's time over ours: above 1, ours is faster.\n\n{}",
        perf::BENCH_ARGS.join(" "),
        after,
        perf::table(&facts, Some(&target))
    );
    let Some(text) = perf::replace_section(&current, &body) else {
        eprintln!(
            "xtask: {}: no `{}` ... `{}` markers",
            perf::PERF_PATH,
            perf::BEGIN,
            perf::END
        );
        return ExitCode::FAILURE;
    };
    write_files(&root, &[(perf::PERF_PATH.to_string(), text)])
}

/// The property tests with cheap cases: (package, test target) pairs; `--lib` for a crate's
/// own unit tests.
const STATIC_PROPERTIES: [(&str, &str); 5] = [
    ("ppide-geometry", "--test=props"),
    ("ppide-motion", "--test=props"),
    ("ppide-search", "--test=props"),
    ("ppide-scene", "--test=exact_numbers"),
    ("ppide-astar", "--lib"),
];

/// The property tests whose every case is a whole dynamic run.
const RUN_PROPERTIES: [(&str, &str); 3] = [
    ("ppide-planner", "--test=safety"),
    ("ppide-planner", "--test=guarded"),
    ("ppide-spacetime", "--test=planning"),
];

fn proptest(cases: u32, run_cases: u32, seed: Option<u64>) -> ExitCode {
    let seed = seed.unwrap_or_else(xtask::tables_task::fresh_seed);
    eprintln!("xtask: property tests from seed {seed} (repeat with --seed {seed})");
    let mut failed = false;
    let runs = STATIC_PROPERTIES
        .iter()
        .map(|t| (t, cases))
        .chain(RUN_PROPERTIES.iter().map(|t| (t, run_cases)));
    for ((package, target), n) in runs {
        let args = ["test", "--release", "-p", package, target];
        eprintln!("xtask: PROPTEST_CASES={n} cargo {}", args.join(" "));
        let status = Command::new(env!("CARGO"))
            .args(args)
            .env("PROPTEST_CASES", n.to_string())
            .env("PROPTEST_RNG_SEED", seed.to_string())
            .status();
        match status {
            Ok(s) if s.success() => {}
            Ok(_) => failed = true,
            Err(e) => {
                eprintln!("xtask: cannot run cargo: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if failed {
        eprintln!("xtask: a property failed (seed {seed})");
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn fuzz((seconds, runs): (u64, Option<u64>), only: Option<&str>) -> ExitCode {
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
        let outcome = match run_target(&root, &bin, target, (seconds, runs)) {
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
    print!("{}", xtask::static_stats::table(sims, seed));
    ExitCode::SUCCESS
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
    let mut fast_rows = Vec::new();
    let files = if quick {
        let (fast, rows) = ped::fast_markdown(&data, &|_| {});
        fast_rows = rows;
        match ped::files_keeping_with(&data, &fast, &current, true) {
            Ok(files) => files,
            Err(e) => {
                eprintln!("xtask: {e}");
                return ExitCode::FAILURE;
            }
        }
    } else {
        let progress = |msg: &str| eprintln!("xtask: {msg}");
        let (fast, mut rows) = ped::fast_markdown(&data, &progress);
        let (medium, medium_rows) = ped::medium_markdown(&data, &progress);
        rows.extend(medium_rows);
        let slow_rows = ped::run(&ped::slow_methods(), &data, &progress);
        let slow = ped::slow_markdown(&rows, &slow_rows);
        let crossings = match crossings(&root, &progress) {
            Ok(text) => text,
            Err(e) => {
                eprintln!("xtask: {e}");
                return ExitCode::FAILURE;
            }
        };
        let mut files = vec![
            (
                ped::PEDESTRIANS_PATH.to_string(),
                ped::assemble(&fast, &medium, &slow, &crossings),
            ),
            (ped::PICTURE_PATH.to_string(), ped::picture(&data)),
        ];
        files.extend(xtask::crowds::replay().map(|r| (xtask::crowds::REPLAY_PATH.to_string(), r)));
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
        let problems = ped::kept_problems(&current, &fast_rows);
        if !problems.is_empty() {
            eprintln!(
                "{}: the slow section does not hold together (run `cargo xtask pedestrians`):\n{problems}",
                ped::PEDESTRIANS_PATH
            );
            return ExitCode::FAILURE;
        }
        eprintln!("{} and its picture are up to date", ped::PEDESTRIANS_PATH);
        return ExitCode::SUCCESS;
    }
    write_files(&root, &files)
}

/// Runs every crowd crossing, replaces the committed records with the runs' and returns the
/// section built from them.
fn crossings(root: &std::path::Path, progress: &dyn Fn(&str)) -> Result<String, TaskError> {
    let commit = xtask::records::git_commit(root);
    let batches = xtask::crowds::run_records(&commit, progress)?;
    let set = xtask::records::RecordSet { batches };
    xtask::records::write_set(root, xtask::crowds::CROSSINGS_RECORDS, &set)?;
    xtask::crowds::markdown(&set)
}

fn crowdnav(episodes: u64, (check, quick): (bool, bool)) -> ExitCode {
    use xtask::crowdnav as cn;
    let root = xtask::workspace_root();
    let current = std::fs::read_to_string(root.join(cn::CROWDNAV_PATH)).unwrap_or_default();
    let full = if quick {
        cn::FULL_SECTION.of(&current)
    } else {
        let clock = std::time::Instant::now();
        let full = cn::full_markdown(episodes, &|msg| eprintln!("xtask: {msg}"));
        eprintln!(
            "xtask: crowdnav took {:.0} s",
            clock.elapsed().as_secs_f64()
        );
        full
    };
    let smoke = cn::smoke_tallies();
    let fresh = cn::FULL_SECTION.assemble(&cn::fast_text(&smoke), &full);
    if check {
        if !xtask::fresh::same_at_printed_precision(&current, &fresh) {
            eprintln!(
                "stale: {}: run `cargo xtask crowdnav --quick` (or `cargo xtask crowdnav`) and commit",
                cn::CROWDNAV_PATH
            );
            return ExitCode::FAILURE;
        }
        let problems = cn::full_problems(&full, &smoke);
        if !problems.is_empty() {
            eprintln!(
                "{}: the full table does not hold together (run `cargo xtask crowdnav`):\n{problems}",
                cn::CROWDNAV_PATH
            );
            return ExitCode::FAILURE;
        }
        eprintln!("{} is up to date", cn::CROWDNAV_PATH);
        return ExitCode::SUCCESS;
    }
    write_files(&root, &[(cn::CROWDNAV_PATH.to_string(), fresh)])
}

fn coverage((check, quick): (bool, bool)) -> ExitCode {
    use xtask::coverage as cov;
    let root = xtask::workspace_root();
    let data = match cov::load() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("xtask: {}: {e}", xtask::pedestrians::DATA_DIR);
            return ExitCode::FAILURE;
        }
    };
    let current = std::fs::read_to_string(root.join(cov::COVERAGE_PATH)).unwrap_or_default();
    if check {
        return coverage_check(&data, &current);
    }
    let fresh = if quick {
        cov::markdown_keeping_full(&data, &current)
    } else {
        let clock = std::time::Instant::now();
        let full = cov::full_markdown(&data, &|msg| eprintln!("xtask: {msg}"));
        eprintln!(
            "xtask: coverage took {:.0} s",
            clock.elapsed().as_secs_f64()
        );
        cov::FULL_SECTION.assemble(&cov::fast_markdown(&data), &full)
    };
    write_files(&root, &[(cov::COVERAGE_PATH.to_string(), fresh)])
}

/// `coverage --check`: the fast section regenerated and compared, the full one read back and
/// checked (what `cargo test` runs: xtask/tests/coverage_is_fresh.rs).
fn coverage_check(
    data: &[(&'static str, Vec<ppide_pedestrians::Recording>)],
    current: &str,
) -> ExitCode {
    use xtask::coverage as cov;
    let cheap = cov::cheap(data);
    let full = cov::FULL_SECTION.of(current);
    let fresh = cov::FULL_SECTION.assemble(&cov::fast_text(&cheap.fast), &full);
    if !xtask::fresh::same_at_printed_precision(current, &fresh) {
        eprintln!(
            "stale: {}: run `cargo xtask coverage --quick` (or `cargo xtask coverage`) and commit",
            cov::COVERAGE_PATH
        );
        return ExitCode::FAILURE;
    }
    let problems = cov::full_problems(&full, &cheap);
    if !problems.is_empty() {
        eprintln!(
            "{}: the full section does not hold together (run `cargo xtask coverage`):\n{problems}",
            cov::COVERAGE_PATH
        );
        return ExitCode::FAILURE;
    }
    eprintln!("{} is up to date", cov::COVERAGE_PATH);
    ExitCode::SUCCESS
}

/// Writes generated files under the workspace root ([`xtask::write_files`]).
fn write_files(root: &std::path::Path, files: &[(String, String)]) -> ExitCode {
    match xtask::write_files(root, files) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
