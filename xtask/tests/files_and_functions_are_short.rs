//! The source stays readable in pieces: no source file over 700 lines before its unit tests,
//! and no function over 80 lines, outside tests, benches and examples (docs/ARCHITECTURE.md).
//! A function's length is counted from its `fn` line to the closing brace at its indentation,
//! as rustfmt lays it out.

use std::path::{Path, PathBuf};

/// The most lines of a source file before its `#[cfg(test)]` module.
const MAX_FILE_LINES: usize = 700;
/// The most lines of one function, signature and closing brace included.
const MAX_FUNCTION_LINES: usize = 80;

/// Every `.rs` file under `dir`, skipping build output and test-only directories.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if p.is_dir() {
            if !matches!(name, "target" | "tests" | "benches" | "examples") {
                sources(&p, out);
            }
        } else if name.ends_with(".rs") {
            out.push(p);
        }
    }
}

/// The lines before the file's unit tests.
fn code_lines(text: &str) -> Vec<&str> {
    text.lines()
        .take_while(|l| !l.starts_with("#[cfg(test)]"))
        .collect()
}

/// (first line, length, name) of every function longer than the limit.
fn long_functions(lines: &[&str]) -> Vec<(usize, usize, String)> {
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let body = line.trim_start();
        let indent = &line[..line.len() - body.len()];
        let rest = ["pub ", "pub(crate) ", "pub(super) ", "const ", "async "]
            .iter()
            .fold(body, |b, p| b.strip_prefix(p).unwrap_or(b));
        let Some(sig) = rest.strip_prefix("fn ") else {
            continue;
        };
        if line.ends_with(';') {
            continue;
        }
        let close = format!("{indent}}}");
        if let Some(end) = lines[i + 1..].iter().position(|l| *l == close) {
            let len = end + 2;
            if len > MAX_FUNCTION_LINES {
                let name = sig.split(['(', '<']).next().unwrap_or(sig).to_string();
                out.push((i + 1, len, name));
            }
        }
    }
    out
}

#[test]
fn no_source_file_or_function_is_too_long() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let mut files = Vec::new();
    for dir in [
        "crates",
        "xtask/src",
        "fuzz/src",
        "fuzz/fuzz_targets",
        "python/src",
    ] {
        sources(&root.join(dir), &mut files);
    }
    assert!(files.len() > 50, "found only {} source files", files.len());
    let mut faults = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let lines = code_lines(&text);
        let shown = f.strip_prefix(root).unwrap().display();
        if lines.len() > MAX_FILE_LINES {
            faults.push(format!("{shown}: {} lines before its tests", lines.len()));
        }
        for (at, len, name) in long_functions(&lines) {
            faults.push(format!("{shown}:{at}: fn {name} has {len} lines"));
        }
    }
    assert!(
        faults.is_empty(),
        "over {MAX_FILE_LINES} lines a file or {MAX_FUNCTION_LINES} a function:\n{}",
        faults.join("\n")
    );
}

#[test]
fn the_counter_sees_a_long_function() {
    let mut text = String::from("pub fn long() {\n");
    for _ in 0..MAX_FUNCTION_LINES {
        text.push_str("    step();\n");
    }
    text.push_str("}\nfn short() {\n}\n");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        long_functions(&lines),
        vec![(1, MAX_FUNCTION_LINES + 2, "long".to_string())]
    );
}
