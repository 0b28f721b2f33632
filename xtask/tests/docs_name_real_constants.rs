//! Every constant the docs name exists in the code: a doc that cites a bound by name (say
//! `MAX_SUBSTEPS`) must not outlive the constant (one once cited `MAX_JUDGE_STEPS`, which never
//! existed).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The markdown files a user reads: README.md and docs/*.md.
fn docs(root: &Path) -> Vec<PathBuf> {
    let mut files = vec![root.join("README.md")];
    let mut more: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    more.sort();
    files.extend(more);
    files
}

/// The SCREAMING_SNAKE_CASE names in backticks (the last path segment of `a::b::NAME`).
fn names_in(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (k, quoted) in text.split('`').enumerate() {
        if k % 2 == 0 {
            continue;
        }
        let last = quoted.rsplit("::").next().unwrap_or("");
        let shaped = last.contains('_')
            && last.starts_with(|c: char| c.is_ascii_uppercase())
            && last
                .chars()
                .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_');
        if shaped {
            out.insert(last.to_string());
        }
    }
    out
}

/// Every source and configuration file that can define a name: Rust (constants, statics, and
/// the environment variables the code reads, as string literals), TOML, and the CI script.
fn sources(dir: &Path, out: &mut String) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name == "target" || name.starts_with('.') && name != ".ci" && name != ".cargo" {
            continue;
        }
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs" || x == "toml") || name == "run" {
            out.push_str(&std::fs::read_to_string(&p).unwrap_or_default());
            out.push('\n');
        }
    }
}

/// Names the docs cite that other tools define: maturin sets PYO3_BUILD_EXTENSION_MODULE
/// when it builds the wheel (docs/python.md).
const EXTERNAL: [&str; 1] = ["PYO3_BUILD_EXTENSION_MODULE"];

fn defined(code: &str, name: &str) -> bool {
    EXTERNAL.contains(&name)
        || [
            format!("const {name}:"),
            format!("static {name}:"),
            format!("\"{name}\""),
            format!("{name} ="),
            format!("{name}="),
        ]
        .iter()
        .any(|pattern| code.contains(pattern.as_str()))
}

#[test]
fn every_constant_named_in_the_docs_exists() {
    let root = xtask::workspace_root();
    let mut code = String::new();
    for dir in ["crates", "xtask", "fuzz", "tests", ".ci", ".cargo"] {
        sources(&root.join(dir), &mut code);
    }
    let mut missing = Vec::new();
    for file in docs(&root) {
        let text = std::fs::read_to_string(&file).unwrap();
        for name in names_in(&text) {
            if !defined(&code, &name) {
                missing.push(format!("{}: {name}", file.display()));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "names in the docs that the code does not define: {missing:?}"
    );
}

#[test]
fn a_made_up_name_is_caught() {
    let names =
        names_in("bounded by `MAX_JUDGE_STEPS` and `ppide_motion::clearance::MAX_SUBSTEPS`");
    assert_eq!(
        names.into_iter().collect::<Vec<_>>(),
        ["MAX_JUDGE_STEPS", "MAX_SUBSTEPS"]
    );
    assert!(!defined(
        "pub const MAX_SUBSTEPS: usize = 1;",
        "MAX_JUDGE_STEPS"
    ));
    assert!(defined(
        "pub const MAX_SUBSTEPS: usize = 1;",
        "MAX_SUBSTEPS"
    ));
}
