//! `cargo xtask tables`: Table 3 and the paper's tables from the committed records, their
//! check and verification, and the shards that make new records (docs/cluster.md).

use crate::TaskError;
use crate::records::{RecordSet, SHARDS_DIR, TABLES_RECORDS, plan, ppide_binary, run_missing};
use crate::table3::Scale;
use clap::Args;
use std::path::{Path, PathBuf};

/// What `cargo xtask tables` does: by default, make every batch's shards that are not made
/// yet (in target/records/tables, resumable), then as `--from` that directory.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("mode").multiple(false)))]
pub struct TablesArgs {
    /// Rewrite docs/tables.md from the fast sections and the committed records (no runs).
    #[arg(long, group = "mode")]
    pub quick: bool,
    /// Write nothing; fail when a section or picture is not what the code and the committed
    /// records give (the full section byte for byte).
    #[arg(long, group = "mode")]
    pub check: bool,
    /// As --check, then rerun N runs chosen at random among the committed records (the seed
    /// printed) and fail unless each reproduces its record in every outcome field.
    #[arg(long, group = "mode", value_name = "N")]
    pub verify: Option<usize>,
    /// The seed that chooses --verify's runs (default: a fresh one, printed).
    #[arg(long, requires = "verify")]
    pub seed: Option<u64>,
    /// Build the full section from the shards in DIR (`ppide bench --out` files of every batch
    /// the tables need, e.g. from a cluster), replacing the committed records with them.
    #[arg(long, group = "mode", value_name = "DIR")]
    pub from: Option<PathBuf>,
    /// Print the `ppide bench` command of every shard the full section needs, one a line, each
    /// writing its records into DIR (for GNU parallel, Slurm, any scheduler: docs/cluster.md).
    #[arg(long, group = "mode", value_name = "DIR")]
    pub plan: Option<PathBuf>,
    /// Shards per batch (--plan and the default run; at most one per run).
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    pub shards: u64,
    /// At most this many runs per batch (a preview of the full tables, or a test).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub sims: Option<u64>,
    /// With --plan: only the shards whose output file does not exist yet (a resume).
    #[arg(long, requires = "plan")]
    pub missing: bool,
    /// The binary --plan's commands call.
    #[arg(long, default_value = "ppide", requires = "plan")]
    pub bin: String,
}

/// Runs `cargo xtask tables` as `args` say.
pub fn tables(args: &TablesArgs) -> Result<(), TaskError> {
    let root = crate::workspace_root();
    let scale = args
        .sims
        .map_or(crate::table3::FULL, crate::table3::Scale::at_most);
    if let Some(dir) = &args.plan {
        print_plan(args, scale, dir);
        return Ok(());
    }
    if args.check || args.verify.is_some() {
        let (set, scale) = crate::committed_records(&root)?;
        check_tables(&root, &set, scale)?;
        if let Some(n) = args.verify {
            verify_runs(&root, set, n, args.seed)?;
        }
        return Ok(());
    }
    let set = if args.quick {
        crate::committed_records(&root)?
    } else {
        let dir = match &args.from {
            Some(dir) => dir.clone(),
            None => run_shards(&root, args.shards, scale)?,
        };
        records_from(&root, &dir, scale)?
    };
    let (text, mut files) = crate::tables_files(&set.0, set.1)?;
    files.push((crate::TABLES_PATH.to_string(), text));
    crate::write_files(&root, &files)
}

/// `--plan DIR`: the `ppide bench` command of every shard, one a line.
fn print_plan(args: &TablesArgs, scale: Scale, dir: &Path) {
    let jobs = plan(&crate::table3::batches(scale), args.shards, dir);
    for job in jobs
        .into_iter()
        .filter(|j| !(args.missing && j.out.exists()))
    {
        let words: Vec<String> = std::iter::once(args.bin.clone())
            .chain(job.args)
            .map(|w| crate::records::shell_word(&w))
            .collect();
        println!("{}", words.join(" "));
    }
}

/// `--verify N`: reruns `n` runs chosen from `seed` (or a fresh one) among the committed
/// records of the tables and the crossings; fails unless each reproduces its record.
fn verify_runs(root: &Path, set: RecordSet, n: usize, seed: Option<u64>) -> Result<(), TaskError> {
    let crossings = check_crossings(root)?;
    let mut set = set;
    set.batches.extend(crossings.batches);
    let seed = seed.unwrap_or_else(fresh_seed);
    eprintln!(
        "xtask: verifying {n} runs of {TABLES_RECORDS}/ and {}/ chosen from seed {seed} (repeat with --seed {seed})",
        crate::crowds::CROSSINGS_RECORDS
    );
    let bin = ppide_binary(root)?;
    let chosen = crate::verify::choose(&set, n, seed);
    let failures = crate::verify::verify(&bin, &set, &chosen, &progress);
    if !failures.is_empty() {
        return Err(format!(
            "{} of {} runs differ from their records (seed {seed}):\n{}",
            failures.len(),
            chosen.len(),
            failures.join("\n")
        )
        .into());
    }
    eprintln!(
        "xtask: {} runs reproduced their records in every outcome field",
        chosen.len()
    );
    Ok(())
}

/// Makes every shard not made yet in target/records/tables (resumable); returns the directory.
fn run_shards(root: &Path, shards: u64, scale: Scale) -> Result<PathBuf, TaskError> {
    let dir = root.join(SHARDS_DIR);
    let bin = ppide_binary(root)?;
    let clock = std::time::Instant::now();
    run_missing(
        &bin,
        &plan(&crate::table3::batches(scale), shards, &dir),
        &progress,
    )?;
    progress(&format!(
        "the shards took {:.0} s",
        clock.elapsed().as_secs_f64()
    ));
    Ok(dir)
}

/// The tables' records from the shards in `dir`, committed in place of the old ones.
fn records_from(root: &Path, dir: &Path, scale: Scale) -> Result<(RecordSet, Scale), TaskError> {
    let (set, extra) = RecordSet::load(dir)?.select(&crate::table3::batches(scale))?;
    if !extra.is_empty() {
        progress(&format!(
            "{}: left out, of no table: {}",
            dir.display(),
            extra.join(", ")
        ));
    }
    crate::records::write_committed(root, &set, scale)?;
    Ok((set, scale))
}

fn progress(msg: &str) {
    eprintln!("xtask: {msg}");
}

/// The crossings' records, after checking that docs/pedestrians.md's crossings are what they
/// give, byte for byte.
fn check_crossings(root: &Path) -> Result<crate::records::RecordSet, TaskError> {
    use crate::pedestrians as ped;
    let set = crate::records::RecordSet::load(&root.join(crate::crowds::CROSSINGS_RECORDS))?;
    let current = std::fs::read_to_string(root.join(ped::PEDESTRIANS_PATH)).unwrap_or_default();
    if crate::crowds::section_of(&current).trim() != crate::crowds::markdown(&set)?.trim() {
        return Err(format!(
            "stale: {}: its crossings are not what {} give: run `cargo xtask pedestrians --quick`",
            ped::PEDESTRIANS_PATH,
            crate::crowds::CROSSINGS_RECORDS
        )
        .into());
    }
    Ok(set)
}

/// A seed from the clock, for random choices that print it.
pub fn fresh_seed() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64)
}

/// Fails unless docs/tables.md and its pictures are what the code and the records give: the
/// fast sections at their printed precision, the full section and its plots byte for byte.
fn check_tables(
    root: &Path,
    set: &crate::records::RecordSet,
    scale: crate::table3::Scale,
) -> Result<(), TaskError> {
    let (text, files) = crate::tables_files(set, scale)?;
    let current = std::fs::read_to_string(root.join(crate::TABLES_PATH)).unwrap_or_default();
    let mut stale: Vec<String> = files
        .iter()
        .filter(|(f, text)| {
            !std::fs::read_to_string(root.join(f))
                .is_ok_and(|committed| crate::fresh::same_at_printed_precision(&committed, text))
        })
        .map(|(f, _)| f.clone())
        .collect();
    if !crate::fresh::same_at_printed_precision(&current, &text)
        || crate::TABLES_FULL.of(&current) != crate::TABLES_FULL.of(&text)
    {
        stale.insert(0, crate::TABLES_PATH.to_string());
    }
    if !stale.is_empty() {
        return Err(format!(
            "stale: {}: run `cargo xtask tables --quick` (or `cargo xtask tables`) and commit",
            stale.join(", ")
        )
        .into());
    }
    eprintln!(
        "{} and its pictures are what the code and {} give",
        crate::TABLES_PATH,
        crate::records::TABLES_RECORDS
    );
    Ok(())
}
