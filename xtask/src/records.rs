//! The records behind the slow tables: where they live, running their batches as shards of
//! `ppide bench`, gathering shards from a directory, and verifying them by rerunning runs.

use crate::table3::Scale;
use crate::{TaskError, at, spawn};
use ppide_records::{BenchSetup, Records, merge_all};
use std::path::{Path, PathBuf};

/// Where the records of docs/tables.md's full section are kept, relative to the workspace root:
/// one gzipped record file per batch, and `scale.json`.
pub const TABLES_RECORDS: &str = "data/records/tables";

/// Where the full tables' shards go by default, relative to the workspace root.
pub const SHARDS_DIR: &str = "target/records/tables";

/// Record files in a directory (`*.jsonl` and `*.jsonl.gz`), sorted by name.
fn record_files(dir: &Path) -> Result<Vec<PathBuf>, TaskError> {
    let entries = std::fs::read_dir(dir).map_err(at(dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            name.ends_with(".jsonl") || name.ends_with(".jsonl.gz")
        })
        .collect();
    files.sort();
    Ok(files)
}

/// Batches of records, each whole.
pub struct RecordSet {
    /// The batches, in the order their files sort.
    pub batches: Vec<Records>,
}

impl RecordSet {
    /// Every batch whose shards are in `dir`, merged (every shard of each present).
    pub fn load(dir: &Path) -> Result<RecordSet, TaskError> {
        let mut texts = Vec::new();
        for f in record_files(dir)? {
            let bytes = std::fs::read(&f).map_err(at(f.display()))?;
            let text = ppide_records::text(&bytes).map_err(at(f.display()))?;
            texts.push((f.display().to_string(), text));
        }
        let batches = merge_all(&texts)?;
        Ok(RecordSet { batches })
    }

    /// The batch of `ppide bench` with this setup.
    pub fn get(&self, setup: &BenchSetup) -> Result<&Records, TaskError> {
        // Compared as setups, not as JSON: a header written before a setting existed reads
        // as that setting's default.
        self.batches
            .iter()
            .find(|b| {
                b.header.kind == "bench"
                    && serde_json::from_value::<BenchSetup>(b.header.setup.clone())
                        .is_ok_and(|s| s == *setup)
            })
            .ok_or_else(|| {
                TaskError::Found(format!(
                    "no records of `ppide bench {}` ({})",
                    setup.args().join(" "),
                    setup.name()
                ))
            })
    }

    /// Exactly these batches, in this order: an error names the first missing one, and
    /// batches of no table are left out (named in `extra`).
    pub fn select(&self, setups: &[BenchSetup]) -> Result<(RecordSet, Vec<String>), TaskError> {
        let batches = setups
            .iter()
            .map(|s| self.get(s).cloned())
            .collect::<Result<Vec<_>, _>>()?;
        let extra = self
            .batches
            .iter()
            .filter(|b| !batches.iter().any(|c| c.header == b.header))
            .map(|b| batch_name(&b.header))
            .collect();
        Ok((RecordSet { batches }, extra))
    }

    /// A sentence saying where the records are and which build made them.
    pub fn provenance(&self) -> String {
        let mut commits: Vec<&str> = self
            .batches
            .iter()
            .map(|b| b.header.commit.as_str())
            .collect();
        commits.sort_unstable();
        commits.dedup();
        let runs: usize = self.batches.iter().map(|b| b.runs.len()).sum();
        format!(
            "Built from the records in {TABLES_RECORDS}/ ({} batches, {runs} runs, one JSON line \
             each; made by the build of commit {}); `cargo xtask tables --verify N` reruns N of \
             them and checks these tables against them.",
            self.batches.len(),
            commits.join(", ")
        )
    }

    /// The batches as record files: (name, gzipped record file).
    pub fn files(&self) -> Vec<(String, Vec<u8>)> {
        self.batches
            .iter()
            .map(|b| {
                (
                    format!("{}.jsonl.gz", batch_name(&b.header)),
                    ppide_records::gzip(&b.text()),
                )
            })
            .collect()
    }
}

/// A batch's name: its file name without the extension.
pub fn batch_name(h: &ppide_records::Header) -> String {
    if let Ok(s) = serde_json::from_value::<BenchSetup>(h.setup.clone()) {
        return s.name();
    }
    if let Ok(s) = serde_json::from_value::<crate::crowds::CrossingSetup>(h.setup.clone()) {
        return format!("{}-{}-{}", s.benchmark, s.planner, s.predictor);
    }
    h.kind.clone()
}

/// The commit of the working tree at `root` (`+dirty` when the code differs from it), as the
/// CLI's build names its own (crates/cli/build.rs), for records made in-process.
pub fn git_commit(root: &Path) -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .current_dir(root)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let dirty = git(&[
        "status",
        "--porcelain",
        "--untracked-files=no",
        "--",
        ":/crates",
        ":/xtask",
        ":/Cargo.toml",
        ":/Cargo.lock",
    ]);
    match (git(&["rev-parse", "HEAD"]), dirty) {
        (Some(c), Some(d)) if !d.is_empty() => format!("{c}+dirty"),
        (Some(c), _) => c,
        (None, _) => "unknown".to_string(),
    }
}

/// Replaces the record files in `dir` (relative to `root`) with the set's.
pub fn write_set(root: &Path, dir: &str, set: &RecordSet) -> Result<(), TaskError> {
    let path = root.join(dir);
    std::fs::create_dir_all(&path).map_err(at(path.display()))?;
    let files = set.files();
    for old in record_files(&path)? {
        let name = old.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if !files.iter().any(|(f, _)| f == name) {
            std::fs::remove_file(&old).map_err(at(old.display()))?;
        }
    }
    for (name, bytes) in &files {
        std::fs::write(path.join(name), bytes).map_err(at(&name))?;
    }
    eprintln!("wrote {dir}/: {} record files", files.len());
    Ok(())
}

/// The scale the committed records were made at (`scale.json` beside them).
pub fn committed_scale(root: &Path) -> Result<Scale, TaskError> {
    let path = root.join(TABLES_RECORDS).join("scale.json");
    let text = std::fs::read_to_string(&path).map_err(at(path.display()))?;
    serde_json::from_str(&text).map_err(at(path.display()))
}

/// Replaces the committed records with these (and their scale); files of other batches go.
pub fn write_committed(root: &Path, set: &RecordSet, scale: Scale) -> Result<(), TaskError> {
    write_set(root, TABLES_RECORDS, set)?;
    let scale = serde_json::to_string(&scale).unwrap_or_default() + "\n";
    let path = root.join(TABLES_RECORDS).join("scale.json");
    std::fs::write(&path, scale).map_err(at(path.display()))
}

/// One shard to make: its `ppide bench` arguments and its output file.
pub struct ShardJob {
    /// The arguments after `ppide`.
    pub args: Vec<String>,
    /// Where its records go.
    pub out: PathBuf,
}

/// Every batch split into (at most) `shards` shards, each writing into `dir`.
pub fn plan(setups: &[BenchSetup], shards: u64, dir: &Path) -> Vec<ShardJob> {
    let mut jobs = Vec::new();
    for s in setups {
        let n = shards.clamp(1, s.sims.max(1));
        for k in 1..=n {
            let out = dir.join(format!("{}.{k}-of-{n}.jsonl", s.name()));
            let mut args = vec!["bench".to_string()];
            args.extend(s.args());
            args.extend([
                "--shard".to_string(),
                format!("{k}/{n}"),
                "--out".to_string(),
                out.display().to_string(),
            ]);
            jobs.push(ShardJob { args, out });
        }
    }
    jobs
}

/// A word for a shell command line, quoted when it needs to be.
pub fn shell_word(w: &str) -> String {
    let plain = w
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_./,:=+@%".contains(c));
    if plain && !w.is_empty() {
        w.to_string()
    } else {
        format!("'{}'", w.replace('\'', "'\\''"))
    }
}

/// Builds `ppide` in the profile xtask itself was built in (release under `cargo xtask`, the
/// dev profile under `cargo run -p xtask`, where `cargo test` has built it already) and
/// returns its path.
pub fn ppide_binary(root: &Path) -> Result<PathBuf, TaskError> {
    let release = !cfg!(debug_assertions);
    let mut args = vec!["build", "--quiet", "-p", "ppide-cli"];
    if release {
        args.push("--release");
    }
    let status = std::process::Command::new(env!("CARGO"))
        .args(&args)
        .current_dir(root)
        .status()
        .map_err(spawn("cargo"))?;
    if !status.success() {
        return Err(format!("cargo {} failed", args.join(" ")).into());
    }
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    Ok(target
        .join(if release { "release" } else { "debug" })
        .join("ppide"))
}

/// Runs the jobs whose output file does not exist yet, one after the other (each uses every
/// core); so rerunning resumes after a failure.
pub fn run_missing(
    bin: &Path,
    jobs: &[ShardJob],
    progress: &dyn Fn(&str),
) -> Result<(), TaskError> {
    let todo: Vec<&ShardJob> = jobs.iter().filter(|j| !j.out.exists()).collect();
    progress(&format!(
        "{} of {} shards to make ({} already there)",
        todo.len(),
        jobs.len(),
        jobs.len() - todo.len()
    ));
    for (k, job) in todo.iter().enumerate() {
        if let Some(dir) = job.out.parent() {
            std::fs::create_dir_all(dir).map_err(at(dir.display()))?;
        }
        let clock = std::time::Instant::now();
        let out = std::process::Command::new(bin)
            .args(&job.args)
            .output()
            .map_err(spawn(bin.display()))?;
        if !out.status.success() {
            return Err(format!(
                "ppide {} failed: {}",
                job.args.join(" "),
                String::from_utf8_lossy(&out.stderr).trim()
            )
            .into());
        }
        progress(&format!(
            "[{}/{}] {}: {:.1} s",
            k + 1,
            todo.len(),
            job.out.display(),
            clock.elapsed().as_secs_f64()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_names_every_shard_and_its_own_file() {
        let mut a = BenchSetup::new(10, 50, 10);
        a.predictor = "ar".to_string();
        let b = BenchSetup::new(10, 50, 3);
        let jobs = plan(&[a.clone(), b], 4, Path::new("recs"));
        // Three runs make at most three shards.
        assert_eq!(jobs.len(), 4 + 3);
        let line = jobs[1].args.join(" ");
        assert!(line.starts_with("bench --sims 10 --obstacles 10"), "{line}");
        assert!(
            line.ends_with(&format!("--shard 2/4 --out recs/{}.2-of-4.jsonl", a.name())),
            "{line}"
        );
        let mut outs: Vec<&PathBuf> = jobs.iter().map(|j| &j.out).collect();
        outs.sort();
        outs.dedup();
        assert_eq!(outs.len(), jobs.len());
    }

    #[test]
    fn shell_words_are_quoted_only_when_they_must_be() {
        assert_eq!(shell_word("--planner"), "--planner");
        assert_eq!(shell_word("ppide,astar"), "ppide,astar");
        assert_eq!(shell_word("my dir/x"), "'my dir/x'");
        assert_eq!(shell_word("it's"), "'it'\\''s'");
        assert_eq!(shell_word(""), "''");
    }
}
