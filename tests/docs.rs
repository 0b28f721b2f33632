//! Every output README.md and docs/*.md show is what ppide prints, and their commands run (the
//! rules: xtask/src/docs.rs; `cargo xtask docs` regenerates the outputs). This debug build
//! leaves the dynamic runs and the networks' evaluations to `cargo xtask docs --check`, which
//! CI runs with the release binary (`docs::heavy`). One test per document, so that they run in
//! parallel.

mod common;
#[path = "../xtask/src/docs.rs"]
#[allow(dead_code)]
mod docs;

use common::TempDir;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs one document's commands and compares its outputs; returns how many commands it has.
fn check(file: &str) -> usize {
    let root = root();
    let runner = docs::Runner {
        bin_dir: Path::new(env!("CARGO_BIN_EXE_ppide"))
            .parent()
            .unwrap()
            .to_path_buf(),
        root: root.clone(),
        light: true,
    };
    let text = std::fs::read_to_string(root.join(file)).unwrap();
    let dir = TempDir::new(&format!("docs-{}", file.replace('/', "-")));
    let report = docs::process(&text, &runner, Path::new(&dir.at(""))).unwrap();
    let mut problems = Vec::new();
    for (command, printed) in &report.failed {
        problems.push(format!("`{command}` failed:\n{printed}"));
    }
    for (command, shown, printed) in &report.stale {
        problems.push(format!(
            "the output of `{command}` is stale: the file shows\n{shown}\nppide prints\n{printed}"
        ));
    }
    assert!(
        problems.is_empty(),
        "{file}:\n{}\n(run `cargo xtask docs` to regenerate the outputs)",
        problems.join("\n")
    );
    report.ran + report.left_out
}

/// The documents with commands, each checked by a test below.
const CHECKED: [&str; 6] = [
    "README.md",
    "docs/dynamic.md",
    "docs/performance.md",
    "docs/pictures.md",
    "docs/predictors.md",
    "docs/reference.md",
];

#[test]
fn every_document_with_ppide_commands_is_checked() {
    let root = root();
    for doc in docs::documents(&root) {
        let text = std::fs::read_to_string(&doc).unwrap();
        let name = doc.strip_prefix(&root).unwrap().display().to_string();
        let has_commands = text.contains("<!-- output: ")
            || text.split("```sh\n").skip(1).any(|b| {
                b.split("```")
                    .next()
                    .unwrap()
                    .lines()
                    .any(|l| docs::runs_here(l.trim()))
            });
        assert_eq!(CHECKED.contains(&name.as_str()), has_commands, "{name}");
    }
}

#[test]
fn readme_commands_and_outputs() {
    assert!(check("README.md") >= 25);
}

#[test]
fn dynamic_md_commands() {
    assert!(check("docs/dynamic.md") >= 6);
}

#[test]
fn performance_md_commands() {
    assert!(check("docs/performance.md") >= 2);
}

#[test]
fn pictures_md_commands() {
    assert!(check("docs/pictures.md") >= 5);
}

#[test]
fn predictors_md_commands_and_outputs() {
    assert!(check("docs/predictors.md") >= 6);
}

#[test]
fn reference_md_commands() {
    assert!(check("docs/reference.md") >= 4);
}

#[test]
fn readme_dependency_lines_name_publishable_crates_at_their_version() {
    let root = root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let workspace = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let version = workspace
        .lines()
        .find_map(|l| l.strip_prefix("version = \""))
        .unwrap()
        .trim_end_matches('"');
    let mut lines = 0;
    for block in readme.split("```toml\n").skip(1) {
        for line in block.split("```").next().unwrap().lines() {
            let Some((name, req)) = line.split_once(" = ") else {
                continue;
            };
            if !name.starts_with("ppide-") {
                continue;
            }
            let dir = name.trim_start_matches("ppide-");
            let manifest =
                std::fs::read_to_string(root.join("crates").join(dir).join("Cargo.toml"))
                    .unwrap_or_else(|_| panic!("{name}: no crates/{dir}"));
            assert!(manifest.contains(&format!("name = \"{name}\"")), "{name}");
            assert!(
                !manifest.contains("publish = false"),
                "{name} is not publishable"
            );
            if req.starts_with('{') {
                assert!(req.contains(&format!("crates/{dir}\"")), "{line}");
            } else {
                let req = req.trim_matches('"');
                assert!(
                    version.starts_with(req),
                    "{name} = {req}, the crate is {version}"
                );
            }
            lines += 1;
        }
    }
    assert!(lines >= 2, "README shows the dependency lines");
}
