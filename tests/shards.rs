//! Shards of `ppide bench` and `ppide summarize` end to end: every run's line is the same
//! whichever shard computes it (compute times aside), the merged shards summarise exactly as
//! the single run, through GNU parallel too, and bad merges are one error line, exit 2.

mod common;
use common::{TempDir, ppide, stderr, stdout};
use serde_json::{Map, Value};

/// A small batch that exercises what could make a run depend on its shard: two round
/// planners, noisy sensing (a seeded noise stream), AR prediction and the reference's verdicts.
const BATCH: [&str; 14] = [
    "bench",
    "--sims",
    "5",
    "--obstacles",
    "4",
    "--vertices",
    "14",
    "--predictor",
    "ar",
    "--sensor-noise",
    "0.05",
    "--planner",
    "ppide,astar",
    "--reference",
];

fn run_ok(args: &[&str]) -> String {
    let o = ppide(args, None);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

/// Every line's fields but the compute times.
fn outcomes(text: &str) -> Vec<Map<String, Value>> {
    text.lines()
        .skip(1)
        .map(|l| match serde_json::from_str(l).unwrap() {
            Value::Object(m) => ppide_records::outcome_fields(&m),
            other => panic!("not an object: {other}"),
        })
        .collect()
}

/// The summary without its two compute-time columns.
fn without_times(summary: &str) -> String {
    summary
        .lines()
        .map(|l| {
            let cols: Vec<&str> = l.split_whitespace().collect();
            match cols.first() {
                Some(&"ppide") | Some(&"astar") | Some(&"planner") if cols.len() == 13 => {
                    cols[..11].join(" ")
                }
                _ if l.starts_with("reference (spacetime") => {
                    l.split("; plan time").next().unwrap().to_string()
                }
                _ => l.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_run_is_the_same_whichever_shard_computes_it() {
    let dir = TempDir::new("shards");
    let mut single = BATCH.to_vec();
    let all = dir.at("all.jsonl");
    single.extend(["--out", &all]);
    let printed = run_ok(&single);
    // `summarize` on bench's own records prints what bench printed, byte for byte.
    assert_eq!(run_ok(&["summarize", &all]), printed);
    let mut files = Vec::new();
    for k in [3, 1, 2] {
        let file = dir.at(&format!("shard-{k}.jsonl"));
        let shard = format!("{k}/3");
        let mut args = BATCH.to_vec();
        args.extend(["--shard", &shard, "--out", &file]);
        // One shard on one thread: how many threads share a batch must not matter either.
        let threads = if k == 2 { "1" } else { "0" };
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_ppide"))
            .args(&args)
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let summary = stdout(&o);
        assert!(
            summary.contains(&format!("(shard {k}/3 of seeds 1..5)")),
            "{summary}"
        );
        assert!(!std::path::Path::new(&format!("{file}.partial")).exists());
        files.push(file);
    }
    let mut merge = vec!["summarize"];
    merge.extend(files.iter().map(String::as_str));
    assert_eq!(without_times(&run_ok(&merge)), without_times(&printed));
    merge.push("--markdown");
    assert_eq!(run_ok(&merge), run_ok(&["summarize", "--markdown", &all]));
    // The lines themselves: shard k's are the single run's for its seeds.
    let whole = std::fs::read_to_string(&all).unwrap();
    let mut pieces: Vec<Map<String, Value>> = [1, 2, 3]
        .iter()
        .flat_map(|k| {
            outcomes(&std::fs::read_to_string(dir.at(&format!("shard-{k}.jsonl"))).unwrap())
        })
        .collect();
    let key = |m: &Map<String, Value>| {
        (
            m["planner"].as_str().unwrap().to_string(),
            m["seed"].as_u64().unwrap(),
        )
    };
    pieces.sort_by_key(|m| (key(m).0 != "ppide", key(m).1));
    let whole = outcomes(&whole);
    assert_eq!(whole.len(), 10);
    assert_eq!(pieces, whole);
    assert!(
        whole
            .iter()
            .all(|m| m.contains_key("avoidable") && m["sensor_noise"] == 0.05)
    );
}

/// Set to 1 to skip the GNU parallel test where parallel cannot be installed; the test then
/// says on stderr that it skipped. Without it a missing parallel fails the test, so that no
/// run (CI's included: .ci/run installs parallel before `cargo test --workspace`) passes it
/// unseen.
const SKIP_PARALLEL: &str = "PPIDE_SKIP_PARALLEL";

#[test]
fn four_shards_through_gnu_parallel_merge_to_the_single_run() {
    let has_parallel = std::process::Command::new("parallel")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_parallel {
        let skip = std::env::var_os(SKIP_PARALLEL).is_some_and(|v| v == "1");
        assert!(
            skip,
            "GNU parallel is not installed: `apt-get install parallel`, or set {SKIP_PARALLEL}=1 \
             to skip this test"
        );
        eprintln!("note: SKIPPED: GNU parallel is not installed and {SKIP_PARALLEL}=1");
        return;
    }
    let dir = TempDir::new("parallel");
    let bin = env!("CARGO_BIN_EXE_ppide");
    let command = format!(
        "{bin} {} --shard {{}}/4 --out {}/shard-{{}}.jsonl",
        BATCH.join(" "),
        dir.at("")
    );
    let o = std::process::Command::new("parallel")
        .args([
            "--will-cite",
            "--halt",
            "now,fail=1",
            &command,
            ":::",
            "1",
            "2",
            "3",
            "4",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let files: Vec<String> = (1..=4)
        .map(|k| dir.at(&format!("shard-{k}.jsonl")))
        .collect();
    let mut merge = vec!["summarize"];
    merge.extend(files.iter().map(String::as_str));
    let all = dir.at("all.jsonl");
    let mut single = BATCH.to_vec();
    single.extend(["--out", &all]);
    let printed = run_ok(&single);
    assert_eq!(without_times(&run_ok(&merge)), without_times(&printed));
    merge.push("--markdown");
    assert_eq!(run_ok(&merge), run_ok(&["summarize", "--markdown", &all]));
}

/// `summarize` on these files: exit 2 and one error line, which is returned.
fn refused(files: &[&str]) -> String {
    let mut args = vec!["summarize"];
    args.extend(files);
    let o = ppide(&args, None);
    assert_eq!(o.status.code(), Some(2), "{files:?}: {}", stdout(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    err
}

#[test]
fn bad_merges_are_one_error_line_naming_the_file_and_line() {
    let dir = TempDir::new("bad-merges");
    let small = [
        "bench",
        "--sims",
        "3",
        "--obstacles",
        "2",
        "--vertices",
        "6",
        "--predictor",
        "cv",
        "--planner",
        "ppide",
    ];
    let shard = |k: u64, extra: &[&str]| {
        let file = dir.at(&format!("s{k}-{}.jsonl", extra.len()));
        let s = format!("{k}/3");
        let mut args = small.to_vec();
        args.extend(["--shard", &s, "--out", &file]);
        args.extend(extra);
        run_ok(&args);
        file
    };
    let (a, b, c) = (shard(1, &[]), shard(2, &[]), shard(3, &[]));
    let err = refused(&[&a, &c]);
    assert!(
        err.starts_with(&format!("error: {a}: shard 2/3 is missing")),
        "{err}"
    );
    let err = refused(&[&a, &b, &c, &b]);
    assert!(
        err.starts_with(&format!("error: {b}:1: shard 2/3 again")),
        "{err}"
    );
    let other = shard(2, &["--radius", "0.5"]);
    let err = refused(&[&a, &other, &c]);
    assert!(
        err.starts_with(&format!("error: {other}:1: a different setup from {a}'s: `header.setup.radius` is 0.5 here, 0.0 there")),
        "{err}"
    );
    let text = std::fs::read_to_string(&b).unwrap();
    let cut = dir.at("cut.jsonl");
    std::fs::write(&cut, &text[..text.len() - 30]).unwrap();
    let err = refused(&[&a, &cut, &c]);
    assert!(
        err.starts_with(&format!("error: {cut}:2: truncated or malformed record")),
        "{err}"
    );
    let doubled = dir.at("doubled.jsonl");
    let line = text.lines().nth(1).unwrap();
    std::fs::write(&doubled, format!("{text}{line}\n")).unwrap();
    let err = refused(&[&a, &doubled, &c]);
    assert!(
        err.starts_with(&format!(
            "error: {doubled}:3: duplicate run: ppide seed 2 (also line 2)"
        )),
        "{err}"
    );
    let err = refused(&[&dir.at("absent.jsonl")]);
    assert!(
        err.starts_with("error: ") && err.contains("absent.jsonl"),
        "{err}"
    );
    // And the bench refuses shards that cannot be.
    for (extra, message) in [
        (
            &["--shard", "4/3"][..],
            "error: invalid value '4/3' for '--shard <SHARD>': `4/3` is not a shard",
        ),
        (&["--shard", "4/4"][..], "error: shard: 4 parts of 3 runs"),
        (
            &["--planner", "astar,astar"][..],
            "error: planner: astar given twice",
        ),
    ] {
        let mut args = small.to_vec();
        args.extend(extra);
        let o = ppide(&args, None);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        assert!(stderr(&o).starts_with(message), "{extra:?}: {}", stderr(&o));
    }
}
