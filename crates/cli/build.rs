//! Names the git commit the binary is built from (`PPIDE_COMMIT`, `+dirty` when the code under
//! crates/ or the lock file differs from it, `unknown` outside a git checkout). Record files
//! carry it in their header, so that shards of two builds are never merged as one batch.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let commit = git(&["rev-parse", "HEAD"]);
    let dirty = git(&[
        "status",
        "--porcelain",
        "--untracked-files=no",
        "--",
        ":/crates",
        ":/Cargo.toml",
        ":/Cargo.lock",
    ]);
    let name = match (commit, dirty) {
        (Some(c), Some(d)) if !d.is_empty() => format!("{c}+dirty"),
        (Some(c), _) => c,
        (None, _) => "unknown".to_string(),
    };
    println!("cargo:rustc-env=PPIDE_COMMIT={name}");
    // Rerun when the commit moves (HEAD, the branch, packed refs, the index) or the code does.
    let mut watched = vec![
        "HEAD".to_string(),
        "index".to_string(),
        "packed-refs".to_string(),
    ];
    watched.extend(git(&["symbolic-ref", "-q", "HEAD"]));
    for w in watched {
        if let Some(p) = git(&["rev-parse", "--path-format=absolute", "--git-path", &w]) {
            println!("cargo:rerun-if-changed={p}");
        }
    }
    println!("cargo:rerun-if-changed=../../crates");
    println!("cargo:rerun-if-changed=../../Cargo.lock");
}
