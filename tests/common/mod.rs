//! Helpers shared by the end-to-end tests: run the binary, read its output, temporary files.

#![allow(dead_code)]

use std::io::Write;
use std::process::{Command, Output, Stdio};

pub fn ppide(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ppide"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("ppide runs");
    if let Some(text) = stdin {
        child
            .stdin
            .take()
            .unwrap()
            .write_all(text.as_bytes())
            .unwrap();
    } else {
        drop(child.stdin.take());
    }
    child.wait_with_output().unwrap()
}

/// A fresh directory for one test's files (`ppide-NAME-` and a unique suffix), removed when
/// dropped.
pub struct TempDir(tempfile::TempDir);

impl TempDir {
    pub fn new(name: &str) -> TempDir {
        TempDir(
            tempfile::Builder::new()
                .prefix(&format!("ppide-{name}-"))
                .tempdir()
                .unwrap(),
        )
    }
    pub fn at(&self, file: &str) -> String {
        self.0.path().join(file).to_str().unwrap().to_string()
    }
}

/// `ppide gen --dynamic` with these counts and seed, checked to succeed.
pub fn gen_dynamic(obstacles: &str, vertices: &str, seed: &str) -> String {
    let o = ppide(
        &[
            "gen",
            "--obstacles",
            obstacles,
            "--vertices",
            vertices,
            "--seed",
            seed,
            "--dynamic",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    stdout(&o)
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}
pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}
