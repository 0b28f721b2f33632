//! `ppide summarize`: the records of `ppide bench` (shards in any order, plain or gzipped)
//! merged and summarised as `bench` prints them, or as Table 3 rows.

use crate::Failure;
use clap::Args;
use ppide_records::{BenchSetup, Records, merge, or_na};
use ppide_sim::bench::{shown, summarize};
use std::io::Read;

/// The options of `ppide summarize`.
#[derive(Args)]
pub struct SummarizeArgs {
    /// Record files of one batch (`ppide bench --out` or `--jsonl`; its shards in any order;
    /// gzipped or not; `-` for stdin).
    #[arg(required = true)]
    files: Vec<String>,
    /// Print the Table 3 rows (markdown) instead of the summary.
    #[arg(long)]
    markdown: bool,
}

/// A file's bytes (stdin for `-`), at most [`crate::plan::MAX_INPUT_BYTES`].
fn read_bytes(file: &str) -> Result<Vec<u8>, Failure> {
    let limit = crate::plan::MAX_INPUT_BYTES;
    let reader: Box<dyn Read> = if file == "-" {
        Box::new(std::io::stdin())
    } else {
        Box::new(std::fs::File::open(file).map_err(|e| Failure::input(format!("{file}: {e}")))?)
    };
    let mut bytes = Vec::new();
    reader
        .take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Failure::input(format!("{file}: {e}")))?;
    if bytes.len() as u64 > limit {
        return Err(Failure::input(format!(
            "{file}: larger than the limit of {limit} bytes"
        )));
    }
    Ok(bytes)
}

/// `ppide summarize`: merges the files' records (every run accounted for, or an error naming
/// the file and line) and prints the summary or the Table 3 rows.
pub fn run(args: &SummarizeArgs) -> Result<(), Failure> {
    let files = args
        .files
        .iter()
        .map(|f| {
            let text = ppide_records::text(&read_bytes(f)?)
                .map_err(|e| Failure::input(format!("{f}: {e}")))?;
            Ok((f.clone(), text))
        })
        .collect::<Result<Vec<_>, Failure>>()?;
    let records = merge(&files).map_err(|e| Failure::input(e.to_string()))?;
    let first = &args.files[0];
    if records.header.kind != "bench" {
        return Err(Failure::input(format!(
            "{first}:1: records of `{}`, not of `ppide bench`",
            records.header.kind
        )));
    }
    let setup: BenchSetup = serde_json::from_value(records.header.setup.clone())
        .map_err(|e| Failure::input(format!("{first}:1: setup: {e}")))?;
    if args.markdown {
        out!("{}", ppide_records::TABLE3_HEADER.trim_end());
        for p in &records.header.planners {
            let s = summarize(&records.batch_runs(p));
            out!(
                "{}",
                ppide_records::table3_row(&s, records.comparison(p).as_ref())
            );
        }
        return Ok(());
    }
    print_summary(&setup, &records)
}

/// What `ppide bench` prints: a heading, one summary line per planner, and with
/// `--reference` the yardstick's summary; from the records alone, so that `bench` and
/// `summarize` print the same.
pub fn print_summary(setup: &BenchSetup, records: &Records) -> Result<(), Failure> {
    let keys = records.header.keys.to_vec();
    let (a, b) = (
        keys.first().copied().unwrap_or(0),
        keys.last().copied().unwrap_or(0),
    );
    let shard = records.header.shard;
    let part = if shard.count > 1 {
        format!(
            " (shard {shard} of seeds {}..{})",
            setup.seed,
            setup.seed + setup.sims - 1
        )
    } else {
        String::new()
    };
    out!(
        "{} runs each, {} obstacles / {} vertices, obstacles up to {} m/s, seeds {a}..{b}{part}",
        keys.len(),
        setup.obstacles,
        setup.vertices,
        setup.max_obstacle_speed,
    );
    out!(
        "{:<9} {:<7} {:<9} {:>8} {:>9} {:>10} {:>9} {:>7} {:>7} {:>7} {:>9} {:>10} {:>10}",
        "planner",
        "predict",
        "safety",
        "success",
        "no-crash",
        "collisions",
        "min clr/m",
        "unsafe",
        "R",
        "R*",
        "travel/s",
        "plan us",
        "round us"
    );
    for p in &records.header.planners {
        let s = summarize(&records.batch_runs(p));
        out!(
            "{:<9} {:<7} {:<9} {:>7.1}% {:>8.1}% {:>10} {:>9} {:>7} {:>7} {:>7} {:>9} {:>10} {:>10}",
            s.setup.planner,
            or_na(s.setup.predictor.as_deref()),
            or_na(s.setup.safety),
            100.0 * s.outcome.success_rate,
            100.0 * s.outcome.collision_free_rate,
            s.outcome.collisions,
            shown(s.outcome.min_clearance, 3),
            s.outcome.unsafe_rounds,
            shown(s.outcome.mean_ratio, 4),
            shown(s.outcome.mean_optimum_ratio, 4),
            shown(s.outcome.mean_travel_time, 1),
            shown(s.timings.median_round_plan_micros, 1),
            shown(s.timings.median_round_micros, 1)
        );
    }
    print_guard(setup, records)?;
    if setup.reference {
        print_yardstick(records)?;
    }
    Ok(())
}

/// The price of the guarded mode's guarantee and the bound's breaches, a line per planner:
/// printed in guarded mode, or when some obstacle broke the declared bound.
fn print_guard(setup: &BenchSetup, records: &Records) -> Result<(), Failure> {
    for p in &records.header.planners {
        let runs = records.batch_runs(p);
        let sum = |f: fn(&ppide_trace::RunResult) -> usize| -> usize {
            runs.iter().map(|r| f(&r.report.result)).sum()
        };
        let (waits, unguarded) = (sum(|r| r.waits), sum(|r| r.unguarded_rounds));
        let broken = sum(|r| r.bound_violations);
        if setup.safety == ppide_trace::Safety::Guarded || broken > 0 {
            out!(
                "{p}: {waits} rounds waited, {unguarded} rounds with no motion out of the reachable sets, {broken} (round, obstacle) breaches of the declared bound"
            );
        }
    }
    Ok(())
}

/// The yardstick's summary: how often the reference found a trajectory (and why not), and
/// every planner's travel time against it and collisions in avoidable runs.
fn print_yardstick(records: &Records) -> Result<(), Failure> {
    let Some(first) = records.header.planners.first() else {
        return Ok(());
    };
    let verdicts = records.of(first);
    let found = verdicts
        .iter()
        .filter(|r| r.fields["avoidable"] == true)
        .count();
    let mut micros: Vec<f64> = verdicts
        .iter()
        .filter_map(|r| r.fields.get("reference_micros")?.as_f64())
        .collect();
    micros.sort_by(f64::total_cmp);
    out!(
        "reference (spacetime, margin 0): a collision-free trajectory in {found} of {} runs; \
         plan time median {} ms, max {} ms",
        verdicts.len(),
        shown(ppide_sim::median(&micros).map(|m| m / 1e3), 1),
        shown(micros.last().map(|m| m / 1e3), 1)
    );
    for r in verdicts.iter().filter(|r| r.fields["avoidable"] != true) {
        let why = r.fields.get("reference_failure").and_then(|f| f.as_str());
        out!("  seed {}: {}", r.key, why.unwrap_or(""));
    }
    out!(
        "{:<9} {:<7} {:<9} {:>8} {:>14} {:>12} {:>20} {:>16}",
        "planner",
        "predict",
        "safety",
        "compared",
        "time/ref mean",
        "median",
        "collisions avoidable",
        "collisions other"
    );
    for p in &records.header.planners {
        let s = summarize(&records.batch_runs(p));
        let Some(c) = records.comparison(p) else {
            continue;
        };
        out!(
            "{:<9} {:<7} {:<9} {:>8} {:>14} {:>12} {:>20} {:>16}",
            s.setup.planner,
            or_na(s.setup.predictor.as_deref()),
            or_na(s.setup.safety),
            c.compared,
            shown(c.mean_time_ratio, 4),
            shown(c.median_time_ratio, 4),
            c.collisions_avoidable,
            c.collisions_other
        );
    }
    Ok(())
}
