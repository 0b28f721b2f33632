//! The commands and outputs of README.md and docs/*.md, run and compared with what `ppide`
//! prints (`cargo xtask docs [--check]`, and `tests/docs.rs` in `cargo test`).
//!
//! In each file, top to bottom, in a scratch folder of its own (with `data/` linked to the
//! repository's, so that `--dataset data/eth-ucy/...` reads as from a checkout):
//!
//! - every line of a ```` ```sh ```` block whose command is `ppide` (or an `echo` or `printf`
//!   writing a file) runs with bash (pipes and redirections included; lines ending in `\`
//!   continue) and must exit 0. `--sims N` runs as `--sims` [`MAX_SIMS`] at most; everything
//!   else runs as written. Other commands (`cargo`, `pip`, `pytest`, `python`, a fuzz target)
//!   are the ones CI runs itself or the long chores, and are not run here. With
//!   [`Runner::light`] (the debug build of `cargo test`, 30 to 100 times slower), the
//!   [`heavy`] commands are left to `cargo xtask docs --check`, which CI runs in release.
//! - a fenced block right after a line `<!-- output: COMMAND -->` holds what COMMAND prints
//!   there (stdout and stderr together, in order; any exit code). `cargo xtask docs` writes
//!   it; the check compares it with a fresh run ([`same_output`]): compute times (JSON keys
//!   with `micros`, and the columns named in `<!-- output: COMMAND | volatile: NAME -->`)
//!   are not compared, and other numbers to within their printed precision (faer's SIMD
//!   path, and so a BP network's last digits, depends on the CPU).
//!
//! This file is also compiled into the end-to-end tests (`#[path]`), so it uses std and
//! serde_json only.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The most simulations a documented `ppide bench --sims N` runs here.
pub const MAX_SIMS: u64 = 2;

/// The marker before a generated output block.
const OUTPUT_MARKER: &str = "<!-- output: ";

/// The documents whose commands run: README.md and every docs/*.md.
pub fn documents(root: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .map(|dir| {
            dir.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "md"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files.insert(0, root.join("README.md"));
    files
}

/// What a document holds for this module, in order.
#[derive(Debug, Clone, PartialEq)]
enum Block {
    /// The commands of a sh block (continuation lines joined).
    Shell(Vec<String>),
    /// A generated output: the command, its volatile columns, and the byte range of the
    /// block's content in the document.
    Output {
        command: String,
        volatile: Vec<String>,
        content: std::ops::Range<usize>,
    },
}

/// The fenced block starting at byte `at` (its opening fence line): its language, and the
/// byte range of its content (the lines up to the next fence line, indented or not).
fn fenced(text: &str, at: usize) -> Option<(&str, std::ops::Range<usize>)> {
    let line_end = text[at..].find('\n').map_or(text.len(), |k| at + k);
    let lang = text[at..line_end].trim().strip_prefix("```")?;
    let start = (line_end + 1).min(text.len());
    let mut pos = start;
    while pos < text.len() {
        if text[pos..]
            .trim_start_matches([' ', '\t'])
            .starts_with("```")
        {
            return Some((lang.trim(), start..pos));
        }
        pos = text[pos..].find('\n').map_or(text.len(), |k| pos + k + 1);
    }
    None
}

/// The blocks of a document.
fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut pos = 0;
    let mut pending: Option<(String, Vec<String>)> = None;
    while pos < text.len() {
        let line_end = text[pos..].find('\n').map_or(text.len(), |k| pos + k);
        let line = &text[pos..line_end];
        if let Some(rest) = line.trim().strip_prefix(OUTPUT_MARKER) {
            let spec = rest.trim_end_matches("-->").trim();
            let (command, volatile) = match spec.split_once(" | volatile: ") {
                Some((c, v)) => (c, v.split(", ").map(str::to_string).collect()),
                None => (spec, Vec::new()),
            };
            pending = Some((command.to_string(), volatile));
        } else if line.trim_start().starts_with("```") {
            if let Some((lang, content)) = fenced(text, pos) {
                if let Some((command, volatile)) = pending.take() {
                    out.push(Block::Output {
                        command,
                        volatile,
                        content: content.clone(),
                    });
                } else if lang == "sh" {
                    out.push(Block::Shell(commands(&text[content.clone()])));
                }
                let after = text[content.end..]
                    .find('\n')
                    .map_or(text.len(), |k| content.end + k);
                pos = after + 1;
                continue;
            }
        } else if !line.trim().is_empty() {
            pending = None;
        }
        pos = line_end + 1;
    }
    out
}

/// A sh block's commands: lines ending in `\` joined with the next, blank lines and comment
/// lines dropped.
fn commands(block: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current = String::new();
    for line in block.lines() {
        if let Some(head) = line.strip_suffix('\\') {
            current.push_str(head);
            current.push(' ');
            continue;
        }
        current.push_str(line);
        let command = std::mem::take(&mut current);
        let trimmed = command.trim();
        if !trimmed.is_empty() && !trimmed.starts_with('#') {
            out.push(trimmed.to_string());
        }
    }
    out
}

/// Whether a sh line is run here: its first word is `ppide`, or it is an `echo` or `printf`
/// that writes a file for the commands after it.
pub fn runs_here(command: &str) -> bool {
    match command.split_whitespace().next() {
        Some("ppide") => true,
        Some("echo" | "printf") => command.contains(" > "),
        _ => false,
    }
}

/// Whether a command is one the light check leaves out: a dynamic run (`simulate`, `bench`,
/// `replay`) or a network predictor's evaluation (`evaluate --predictor bp` or `rbf`), which a
/// debug build takes minutes for. None of them writes a file another documented command
/// reads but `simulate --trace` for `replay` and `bench --out` for `summarize`, which go with
/// them.
pub fn heavy(command: &str) -> bool {
    let words: Vec<&str> = command.split_whitespace().collect();
    match words.get(1) {
        Some(&("simulate" | "bench" | "replay" | "summarize")) => true,
        Some(&"evaluate") => words
            .windows(2)
            .any(|w| w[0] == "--predictor" && matches!(w[1], "bp" | "rbf")),
        _ => false,
    }
}

/// `--sims N` capped at [`MAX_SIMS`].
fn capped(command: &str) -> String {
    let words: Vec<&str> = command.split(' ').collect();
    let mut out: Vec<String> = Vec::with_capacity(words.len());
    for (k, w) in words.iter().enumerate() {
        let after_sims = k > 0 && words[k - 1] == "--sims";
        match w.parse::<u64>() {
            Ok(n) if after_sims && n > MAX_SIMS => out.push(MAX_SIMS.to_string()),
            _ => out.push(w.to_string()),
        }
    }
    out.join(" ")
}

/// Runs commands as a reader of the docs would: bash, in a scratch folder, `ppide` on the
/// PATH.
pub struct Runner {
    /// The folder holding the `ppide` binary.
    pub bin_dir: PathBuf,
    /// The repository root (its `data/` is linked into every scratch folder).
    pub root: PathBuf,
    /// Leave the [`heavy`] commands of sh blocks out (the outputs shown are all compared).
    pub light: bool,
}

/// Why a document's commands could not be run: its scratch folder or the shell failed.
#[derive(Debug)]
pub struct DocsError {
    /// What failed ("cannot run bash", or the folder).
    pub what: String,
    /// Why.
    pub source: std::io::Error,
}

impl std::fmt::Display for DocsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.what, self.source)
    }
}

impl std::error::Error for DocsError {}

impl Runner {
    /// The command's exit status and what it printed (stdout and stderr together).
    fn run(&self, dir: &Path, command: &str) -> Result<(bool, String), DocsError> {
        let path = format!(
            "{}:{}",
            self.bin_dir.display(),
            std::env::var("PATH").unwrap_or_default()
        );
        let out = Command::new("bash")
            .args(["-c", &format!("{{ {command}\n}} 2>&1")])
            .current_dir(dir)
            .env("PATH", path)
            .output()
            .map_err(|source| DocsError {
                what: "cannot run bash".into(),
                source,
            })?;
        Ok((
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
        ))
    }

    /// A fresh scratch folder at `dir` with `data/` linked to the repository's.
    fn scratch(&self, dir: &Path) -> Result<(), DocsError> {
        let _ = std::fs::remove_dir_all(dir);
        let at = |source| DocsError {
            what: dir.display().to_string(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(at)?;
        std::os::unix::fs::symlink(self.root.join("data"), dir.join("data")).map_err(at)
    }
}

/// What [`process`] found in one document.
#[derive(Debug, Default)]
pub struct Report {
    /// The document with every stale output block as the commands print it now (blocks that
    /// differ only in compute times are kept).
    pub regenerated: String,
    /// Output blocks that differ from what the command prints (command, shown, printed).
    pub stale: Vec<(String, String, String)>,
    /// Commands that failed (command, what it printed).
    pub failed: Vec<(String, String)>,
    /// Commands run.
    pub ran: usize,
    /// Commands left out ([`Runner::light`]).
    pub left_out: usize,
}

/// Runs a document's commands in scratch folder `dir` and regenerates its output blocks.
pub fn process(text: &str, runner: &Runner, dir: &Path) -> Result<Report, DocsError> {
    runner.scratch(dir)?;
    let mut report = Report::default();
    let mut regenerated = String::with_capacity(text.len());
    let mut copied = 0;
    for block in blocks(text) {
        match block {
            Block::Shell(lines) => {
                for command in lines.iter().filter(|c| runs_here(c)) {
                    if runner.light && heavy(command) {
                        report.left_out += 1;
                        continue;
                    }
                    let (ok, printed) = runner.run(dir, &capped(command))?;
                    report.ran += 1;
                    if !ok {
                        report.failed.push((command.clone(), printed));
                    }
                }
            }
            Block::Output {
                command,
                volatile,
                content,
            } => {
                let (_, printed) = runner.run(dir, &command)?;
                report.ran += 1;
                let shown = &text[content.clone()];
                // A block that differs only in compute times is kept as it is (no churn).
                if same_output(shown, &printed, &volatile) {
                    continue;
                }
                report
                    .stale
                    .push((command, shown.to_string(), printed.clone()));
                regenerated.push_str(&text[copied..content.start]);
                regenerated.push_str(&printed);
                if !printed.ends_with('\n') && !printed.is_empty() {
                    regenerated.push('\n');
                }
                copied = content.end;
            }
        }
    }
    regenerated.push_str(&text[copied..]);
    report.regenerated = regenerated;
    Ok(report)
}

/// Whether an output shown in the docs is what the command printed: line by line, JSON
/// objects field by field without the compute times, other lines word by word with the
/// `volatile` columns left out; numbers to within their printed precision (JSON numbers,
/// printed in full, to within 1e-9 relative: faer's SIMD path, and so a BP network's last
/// digits, depends on the CPU).
pub fn same_output(shown: &str, printed: &str, volatile: &[String]) -> bool {
    let (a, b): (Vec<&str>, Vec<&str>) = (shown.lines().collect(), printed.lines().collect());
    if a.len() != b.len() {
        return false;
    }
    // The volatile columns' positions, and the width of the header that named them.
    let mut skip: (Vec<usize>, usize) = (Vec::new(), 0);
    a.iter().zip(&b).all(|(x, y)| {
        let words: Vec<&str> = x.split_whitespace().collect();
        if volatile.iter().any(|v| words.contains(&v.as_str())) {
            let at = words
                .iter()
                .enumerate()
                .filter(|(_, w)| volatile.iter().any(|v| v == *w))
                .map(|(k, _)| k)
                .collect();
            skip = (at, words.len());
        }
        match (
            serde_json::from_str::<serde_json::Value>(x),
            serde_json::from_str::<serde_json::Value>(y),
        ) {
            (Ok(p), Ok(q)) if p.is_object() => same_json(&p, &q),
            _ if words.len() == skip.1 => same_words(x, y, &skip.0),
            _ => same_words(x, y, &[]),
        }
    })
}

/// JSON values equal but for keys naming compute times, numbers to 1e-9 relative.
fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value::{Array, Number, Object};
    match (a, b) {
        (Object(p), Object(q)) => {
            let keys = |m: &serde_json::Map<String, serde_json::Value>| -> Vec<String> {
                m.keys()
                    .filter(|k| !k.contains("micros"))
                    .cloned()
                    .collect()
            };
            keys(p) == keys(q) && keys(p).iter().all(|k| same_json(&p[k], &q[k]))
        }
        (Array(p), Array(q)) => p.len() == q.len() && p.iter().zip(q).all(|(x, y)| same_json(x, y)),
        (Number(p), Number(q)) => match (p.as_f64(), q.as_f64()) {
            (Some(x), Some(y)) => (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
            _ => p == q,
        },
        _ => a == b,
    }
}

/// Two lines equal word by word but for the words at `skip`, numbers to within one unit in
/// the last printed digit.
fn same_words(a: &str, b: &str, skip: &[usize]) -> bool {
    let (p, q): (Vec<&str>, Vec<&str>) = (
        a.split_whitespace().collect(),
        b.split_whitespace().collect(),
    );
    p.len() == q.len()
        && p.iter()
            .zip(&q)
            .enumerate()
            .all(|(k, (x, y))| skip.contains(&k) || x == y || same_number(x, y))
}

/// Decimal numbers that differ by at most one unit in their last printed digit.
fn same_number(a: &str, b: &str) -> bool {
    let decimals = |t: &str| t.find('.').map_or(0, |k| t.len() - k - 1) as i32;
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) if a.contains('.') && b.contains('.') => {
            let unit = 10f64.powi(-decimals(a).min(decimals(b)));
            (x - y).abs() <= unit * (1.0 + 1e-9)
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_pair_markers_with_the_next_fence_and_join_continued_lines() {
        let doc = "text\n```sh\nppide a \\\n  --b 1   # note\n# comment\ncargo x\n```\n\n<!-- output: ppide c | volatile: time/us -->\n```text\nold\n```\n";
        let b = blocks(doc);
        assert_eq!(b.len(), 2);
        assert_eq!(
            b[0],
            Block::Shell(vec!["ppide a    --b 1   # note".into(), "cargo x".into()])
        );
        let Block::Output {
            command,
            volatile,
            content,
        } = &b[1]
        else {
            panic!("{b:?}")
        };
        assert_eq!(
            (command.as_str(), volatile.clone()),
            ("ppide c", vec!["time/us".to_string()])
        );
        assert_eq!(&doc[content.clone()], "old\n");
        assert!(runs_here("ppide a") && runs_here("echo x > q.json") && !runs_here("cargo x"));
        assert!(
            !runs_here("echo \"$spec\""),
            "an echo inside a loop of another block"
        );
    }

    #[test]
    fn heavy_commands_are_the_dynamic_runs_and_the_networks_evaluations() {
        assert!(heavy("ppide simulate d.json --html r.html"));
        assert!(heavy("ppide bench --sims 500"));
        assert!(heavy("ppide evaluate --predictor bp --benchmark hotel"));
        assert!(!heavy("ppide evaluate --predictor cv --benchmark all"));
        assert!(!heavy("ppide plan s.json --svg plan.svg"));
    }

    #[test]
    fn sims_are_capped_and_nothing_else_changes() {
        assert_eq!(
            capped("ppide bench --sims 500 --seed 500"),
            "ppide bench --sims 2 --seed 500"
        );
        assert_eq!(capped("ppide bench --sims 1"), "ppide bench --sims 1");
    }

    #[test]
    fn outputs_compare_without_times_and_to_printed_precision() {
        let shown = "{\"length\":1.5,\"micros\":12.0}\nplanner time/us R\npaper 62.2 1.1735\n";
        let printed = "{\"length\":1.5000000000000002,\"micros\":99.0}\nplanner time/us R\npaper 71.0 1.1736\n";
        assert!(same_output(shown, printed, &["time/us".into()]));
        assert!(
            !same_output(shown, printed, &[]),
            "time/us is compared unless volatile"
        );
        assert!(!same_output(
            shown,
            &printed.replace("1.1736", "1.1738"),
            &["time/us".into()]
        ));
        assert!(
            !same_output("{\"a\":1}", "{\"a\":1,\"b\":2}", &[]),
            "a new field is a change"
        );
        assert!(!same_output("x\n", "x\ny\n", &[]));
    }
}
