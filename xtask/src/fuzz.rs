//! `cargo xtask fuzz --seconds N [--target NAME]`: build the libFuzzer targets in fuzz/ with
//! the stable toolchain and sanitizer-coverage flags (no cargo-fuzz needed), replay every
//! committed input once, then fuzz each target for N seconds. See docs/reliability.md.
//!
//! Layout, relative to the workspace root:
//! - fuzz/corpus/TARGET/: the seed corpus (committed; read, never written);
//! - fuzz/reproducers/TARGET/: one input per bug the fuzzer found (committed; read);
//! - fuzz/TARGET.dict: the libFuzzer dictionary of the target;
//! - fuzz/target/corpus/TARGET/: the scratch corpus libFuzzer grows (not committed);
//! - fuzz/target/artifacts/TARGET/: crash-, timeout-, oom- and slow-unit- files;
//! - fuzz/target/logs/TARGET.log: libFuzzer's output.

use crate::{TaskError, at, spawn};
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The fuzz targets, in the order they run.
pub const TARGETS: [&str; 2] = ["scenario", "trace"];

/// libFuzzer's per-input time limit, seconds: an input slower than this is a bug.
pub const TIMEOUT_SECS: u32 = 10;
/// libFuzzer's memory limit, MB.
pub const RSS_LIMIT_MB: u32 = 2048;
/// The longest input libFuzzer generates, bytes (committed inputs replay at full length).
pub const MAX_LEN: u32 = 4096;

/// The compiler flags of a fuzz build: what cargo-fuzz passes (coverage counters, the PC
/// table and comparison tracing for libFuzzer, `cfg(fuzzing)`), plus debug assertions and
/// overflow checks so that arithmetic overflow is a crash. All of them work on stable Rust.
pub const RUSTFLAGS: &str = "-Cpasses=sancov-module \
    -Cllvm-args=-sanitizer-coverage-level=4 \
    -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
    -Cllvm-args=-sanitizer-coverage-pc-table \
    -Cllvm-args=-sanitizer-coverage-trace-compares \
    --cfg fuzzing -Cdebug-assertions -Coverflow-checks";

/// What libFuzzer's final statistics say (`-print_final_stats=1`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// `stat::number_of_executed_units`.
    pub executions: u64,
    /// `stat::average_exec_per_sec`.
    pub exec_per_sec: u64,
    /// `stat::new_units_added`.
    pub new_units: u64,
    /// `stat::slowest_unit_time_sec`.
    pub slowest_secs: u64,
    /// `stat::peak_rss_mb`.
    pub peak_rss_mb: u64,
}

/// Parses the `stat::` lines of a libFuzzer log (missing ones stay 0).
pub fn parse_stats(log: &str) -> Stats {
    let mut s = Stats::default();
    for line in log.lines() {
        let Some((key, value)) = line.trim().split_once(':').and_then(|(a, rest)| {
            let (k, v) = rest.trim_start_matches(':').split_once(':')?;
            (a == "stat").then_some((k.trim(), v.trim().parse::<u64>().ok()?))
        }) else {
            continue;
        };
        match key {
            "number_of_executed_units" => s.executions = value,
            "average_exec_per_sec" => s.exec_per_sec = value,
            "new_units_added" => s.new_units = value,
            "slowest_unit_time_sec" => s.slowest_secs = value,
            "peak_rss_mb" => s.peak_rss_mb = value,
            _ => {}
        }
    }
    s
}

/// A crash, timeout or out-of-memory that libFuzzer reported.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// `crash`, `timeout`, `out-of-memory`, `leak` or libFuzzer's own words.
    pub kind: String,
    /// The input it saved (`Test unit written to ...`), if any.
    pub artifact: Option<String>,
    /// The panic message and location (`panicked at FILE:LINE:COL:` and the next line).
    pub panic: Option<String>,
    /// Which committed input it was, when replaying them (`Running: FILE`).
    pub input: Option<String>,
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.kind)?;
        if let Some(p) = &self.panic {
            write!(f, ": {p}")?;
        }
        if let Some(i) = &self.input {
            write!(f, " (input {i})")?;
        }
        if let Some(a) = &self.artifact {
            write!(f, "; reproducer: {a}")?;
        }
        Ok(())
    }
}

/// The finding of a libFuzzer log, if it reports one.
pub fn parse_finding(log: &str) -> Option<Finding> {
    let error = log
        .lines()
        .find_map(|l| l.split_once("ERROR: libFuzzer: ").map(|(_, e)| e.trim()))?;
    let kind = match error {
        e if e.starts_with("deadly signal") => "crash".to_string(),
        e if e.starts_with("timeout") => "timeout".to_string(),
        e if e.starts_with("out-of-memory") => "out-of-memory".to_string(),
        e if e.starts_with("detected memory leaks") => "leak".to_string(),
        e => e.to_string(),
    };
    // The last one: a slow unit (`-report_slow_units`) may have been written before.
    let artifact = log.lines().rev().find_map(|l| {
        l.split_once("Test unit written to ")
            .map(|(_, a)| a.trim().to_string())
    });
    let lines: Vec<&str> = log.lines().collect();
    let panic = lines
        .iter()
        .position(|l| l.contains("panicked at "))
        .map(|i| {
            let at = lines[i].split_once("panicked at ").map_or("", |(_, a)| a);
            let message = lines.get(i + 1).copied().unwrap_or("").trim();
            format!("{message} at {}", at.trim_end_matches(':'))
        });
    let input = lines
        .iter()
        .rev()
        .find_map(|l| l.strip_prefix("Running: ").map(|f| f.trim().to_string()));
    Some(Finding {
        kind,
        artifact,
        panic,
        input,
    })
}

/// The slowest of the committed inputs in a replay log (`Executed FILE in N ms`).
pub fn slowest_replay(log: &str) -> Option<(String, u64)> {
    log.lines()
        .filter_map(|l| {
            let rest = l.strip_prefix("Executed ")?;
            let (file, ms) = rest.rsplit_once(" in ")?;
            Some((
                file.to_string(),
                ms.strip_suffix(" ms")?.trim().parse().ok()?,
            ))
        })
        .max_by_key(|(_, ms)| *ms)
}

/// The host's target triple (from `rustc -vV`): building for it explicitly keeps the
/// coverage flags off build scripts and proc macros, as cargo-fuzz does.
fn host_triple() -> Result<String, TaskError> {
    let out = Command::new("rustc")
        .arg("-vV")
        .output()
        .map_err(spawn("rustc"))?;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_string))
        .ok_or_else(|| "rustc -vV names no host".into())
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

/// One target's outcome.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The target.
    pub target: String,
    /// The committed inputs replayed, and the slowest of them (file, ms).
    pub replayed: usize,
    /// The slowest committed input.
    pub slowest_replay: Option<(String, u64)>,
    /// The fuzzing run's statistics.
    pub stats: Stats,
    /// What went wrong, if anything.
    pub finding: Option<Finding>,
}

/// Runs libFuzzer with `args`, its output to `log`; returns the log's text and whether it
/// exited successfully.
fn libfuzzer(binary: &Path, args: &[String], log: &Path) -> Result<(String, bool), TaskError> {
    let file = std::fs::File::create(log).map_err(at(log.display()))?;
    let status = Command::new(binary)
        .args(args)
        .stdin(Stdio::null())
        .stdout(file.try_clone().map_err(|e| e.to_string())?)
        .stderr(file)
        .status()
        .map_err(spawn(binary.display()))?;
    let text = std::fs::read_to_string(log).map_err(at(log.display()))?;
    Ok((text, status.success()))
}

/// Builds the fuzz crate; returns the directory of its binaries.
pub fn build(root: &Path) -> Result<PathBuf, TaskError> {
    let triple = host_triple()?;
    let manifest = root.join("fuzz/Cargo.toml");
    eprintln!("xtask: building the fuzz targets (stable toolchain, sanitizer coverage)");
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args([
            "build",
            "--release",
            "--locked",
            "--bins",
            "--target",
            &triple,
        ])
        .arg("--manifest-path")
        .arg(&manifest)
        .env("RUSTFLAGS", RUSTFLAGS)
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR")
        .status()
        .map_err(spawn("cargo"))?;
    if !status.success() {
        return Err("building fuzz/ failed".into());
    }
    Ok(root.join("fuzz/target").join(triple).join("release"))
}

/// Replays the committed inputs of `target` once each, at full length, then fuzzes it for
/// `seconds` (or until `runs` executions, if that comes first).
pub fn run_target(
    root: &Path,
    bin: &Path,
    target: &str,
    (seconds, runs): (u64, Option<u64>),
) -> Result<Outcome, TaskError> {
    let fuzz = root.join("fuzz");
    let binary = bin.join(target);
    let seeds = fuzz.join("corpus").join(target);
    let reproducers = fuzz.join("reproducers").join(target);
    let scratch = fuzz.join("target/corpus").join(target);
    let artifacts = fuzz.join("target/artifacts").join(target);
    let logs = fuzz.join("target/logs");
    for dir in [&scratch, &artifacts, &logs] {
        std::fs::create_dir_all(dir).map_err(at(dir.display()))?;
    }
    let common = vec![
        format!("-timeout={TIMEOUT_SECS}"),
        format!("-rss_limit_mb={RSS_LIMIT_MB}"),
        format!("-artifact_prefix={}/", artifacts.display()),
    ];
    let mut outcome = Outcome {
        target: target.to_string(),
        replayed: 0,
        slowest_replay: None,
        stats: Stats::default(),
        finding: None,
    };

    // Every committed input once, whole (libFuzzer cuts corpus inputs to -max_len when
    // fuzzing, so a long reproducer is only exercised in full here).
    let committed: Vec<PathBuf> = files_in(&seeds)
        .into_iter()
        .chain(files_in(&reproducers))
        .collect();
    if replay(&binary, &committed, (&common, &logs), &mut outcome)? {
        return Ok(outcome);
    }

    let mut args = common;
    args.extend([
        format!("-max_total_time={seconds}"),
        format!("-max_len={MAX_LEN}"),
        "-print_final_stats=1".to_string(),
        "-report_slow_units=1".to_string(),
    ]);
    args.extend(runs.map(|n| format!("-runs={n}")));
    let dict = fuzz.join(format!("{target}.dict"));
    if dict.is_file() {
        args.push(format!("-dict={}", dict.display()));
    }
    // The scratch corpus first: libFuzzer writes new inputs to the first directory only.
    for dir in [&scratch, &seeds, &reproducers] {
        if dir.is_dir() {
            args.push(dir.display().to_string());
        }
    }
    let log = logs.join(format!("{target}.log"));
    let (text, ok) = libfuzzer(&binary, &args, &log)?;
    outcome.stats = parse_stats(&text);
    if !ok {
        found(&mut outcome, &text, &log);
    }
    Ok(outcome)
}

/// Records what libFuzzer's `text` (logged in `log`) reports as found, or a bare failure.
fn found(outcome: &mut Outcome, text: &str, log: &Path) {
    outcome.finding = Some(parse_finding(text).unwrap_or(Finding {
        kind: "failure".into(),
        artifact: None,
        panic: None,
        input: None,
    }));
    eprintln!("xtask: see {}", log.display());
}

/// Replays `committed` once each with `common` flags, logging into `logs`; records the count,
/// the slowest input and any finding in `outcome`. True when it found something.
fn replay(
    binary: &Path,
    committed: &[PathBuf],
    (common, logs): (&[String], &Path),
    outcome: &mut Outcome,
) -> Result<bool, TaskError> {
    outcome.replayed = committed.len();
    if committed.is_empty() {
        return Ok(false);
    }
    let mut args = common.to_vec();
    args.extend(committed.iter().map(|p| p.display().to_string()));
    let log = logs.join(format!("{}-replay.log", outcome.target));
    let (text, ok) = libfuzzer(binary, &args, &log)?;
    outcome.slowest_replay = slowest_replay(&text);
    if !ok {
        found(outcome, &text, &log);
    }
    Ok(!ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    const CRASH: &str = "\
INFO: Seed: 1
Slowest unit: 1 s:
artifact_prefix='target/artifacts/scenario/'; Test unit written to target/artifacts/scenario/slow-unit-1
Running: fuzz/corpus/scenario/a.json

thread '<unnamed>' (18414) panicked at src/lib.rs:152:9:
assertion failed: ppide: trace does not round-trip
stack backtrace:
==18414== ERROR: libFuzzer: deadly signal
MS: 0 ; base unit: 0000000000000000000000000000000000000000
artifact_prefix='target/artifacts/scenario/'; Test unit written to target/artifacts/scenario/crash-2213
stat::number_of_executed_units: 2
stat::average_exec_per_sec:     0
stat::new_units_added:          0
stat::slowest_unit_time_sec:    0
stat::peak_rss_mb:              102
";

    #[test]
    fn stats_are_read() {
        let s = parse_stats(CRASH);
        assert_eq!(
            s,
            Stats {
                executions: 2,
                exec_per_sec: 0,
                new_units: 0,
                slowest_secs: 0,
                peak_rss_mb: 102
            }
        );
    }

    #[test]
    fn a_crash_names_its_panic_and_artifact() {
        let f = parse_finding(CRASH).unwrap();
        assert_eq!(f.kind, "crash");
        assert_eq!(
            f.artifact.as_deref(),
            Some("target/artifacts/scenario/crash-2213")
        );
        assert_eq!(
            f.panic.as_deref(),
            Some("assertion failed: ppide: trace does not round-trip at src/lib.rs:152:9")
        );
        assert_eq!(f.input.as_deref(), Some("fuzz/corpus/scenario/a.json"));
    }

    #[test]
    fn timeouts_and_clean_runs() {
        let t = "==1== ERROR: libFuzzer: timeout after 11 seconds\n\
                 Test unit written to x/timeout-ab\n";
        let f = parse_finding(t).unwrap();
        assert_eq!(
            (f.kind.as_str(), f.artifact.as_deref()),
            ("timeout", Some("x/timeout-ab"))
        );
        assert_eq!(parse_finding("Done 44190 runs in 31 second(s)\n"), None);
    }

    #[test]
    fn the_slowest_replayed_input() {
        let log = "Running: a\nExecuted a in 3 ms\nRunning: b c\nExecuted b c in 12 ms\n";
        assert_eq!(slowest_replay(log), Some(("b c".to_string(), 12)));
    }
}
