//! Merging shards: any order gives the batch; each kind of bad input is one error naming the
//! file and line.

use ppide_records::{BenchSetup, Header, Keys, Shard, merge, merge_all};

/// A run line as `ppide bench --jsonl` writes it (sorted keys).
fn run(planner: &str, seed: u64, collisions: usize) -> String {
    let v = serde_json::json!({
        "seed": seed, "planner": planner, "predictor": "ar", "safety": "timed", "radius": 0.0,
        "margin": 0.1, "sensor_noise": 0.0, "reached": true, "outcome": "reached",
        "collisions": collisions, "collisions_moving": collisions, "collisions_waiting": 0,
        "min_clearance": 0.25, "rounds": 30, "waits": 1, "unsafe_rounds": 0,
        "swept_fallbacks": 0, "implausible_predictions": 0, "travel_time": 30.5,
        "length": 91.0, "ratio": 1.01, "optimum_ratio": 1.0, "plan_micros": 1234.5,
        "plan_micros_median": 40.0, "round_micros_median": 50.0, "self_check_failures": 0,
        "predict_micros": 10.0, "collision_list": [],
    });
    v.to_string()
}

fn header(setup: &BenchSetup, shard: Shard, first: u64, count: u64) -> Header {
    Header {
        records: ppide_records::FORMAT,
        kind: "bench".into(),
        key: "seed".into(),
        setup: serde_json::to_value(setup).unwrap(),
        planners: vec!["ppide".into(), "astar".into()],
        commit: "abc".into(),
        shard,
        keys: Keys::Range { first, count },
    }
}

/// Shard `k` of 3 of seeds 1..=7, as a file.
fn shard(setup: &BenchSetup, k: u64) -> (String, String) {
    let s = Shard { index: k, count: 3 };
    let (first, count) = s.range(1, 7);
    let mut text = header(setup, s, first, count).line() + "\n";
    for p in ["ppide", "astar"] {
        for seed in first..first + count {
            text += &(run(p, seed, seed as usize % 2) + "\n");
        }
    }
    (format!("s{k}.jsonl"), text)
}

fn setup() -> BenchSetup {
    BenchSetup::new(10, 50, 7)
}

#[test]
fn shards_in_any_order_merge_to_the_batch() {
    let s = setup();
    let files = [shard(&s, 3), shard(&s, 1), shard(&s, 2)];
    let merged = merge(&files).unwrap();
    assert_eq!(merged.header.shard, Shard::WHOLE);
    assert_eq!(merged.header.keys, Keys::Range { first: 1, count: 7 });
    let order: Vec<(String, u64)> = merged
        .runs
        .iter()
        .map(|r| (r.planner.clone(), r.key))
        .collect();
    let expected: Vec<(String, u64)> = ["ppide", "astar"]
        .iter()
        .flat_map(|p| (1..=7).map(move |k| (p.to_string(), k)))
        .collect();
    assert_eq!(order, expected);
    // The merged text is a record file too, and merges to itself.
    let again = merge(&[("all.jsonl".to_string(), merged.text())]).unwrap();
    assert_eq!(again, merged);
    // Gzipped, the same.
    let gz = ppide_records::gzip(&merged.text());
    let text = ppide_records::text(&gz).unwrap();
    assert_eq!(text, merged.text());
}

/// The one error line of merging these files.
fn refusal(files: &[(String, String)]) -> String {
    merge(files).unwrap_err().to_string()
}

#[test]
fn a_missing_shard_is_refused() {
    let s = setup();
    let e = refusal(&[shard(&s, 1), shard(&s, 3)]);
    assert_eq!(
        e,
        "s1.jsonl: shard 2/3 is missing from this batch (shards given: [1, 3]): run it and merge again"
    );
}

#[test]
fn a_duplicated_shard_or_run_is_refused() {
    let s = setup();
    let e = refusal(&[shard(&s, 1), shard(&s, 2), shard(&s, 3), shard(&s, 2)]);
    assert_eq!(
        e,
        "s2.jsonl:1: shard 2/3 again (also s2.jsonl): duplicate runs"
    );
    let (name, mut text) = shard(&s, 1);
    text += &(run("astar", 2, 0) + "\n");
    let e = refusal(&[(name, text)]);
    assert_eq!(
        e, "s1.jsonl:6: duplicate run: astar seed 2 (also line 5)",
        "{e}"
    );
}

#[test]
fn shards_of_two_setups_or_builds_are_refused() {
    let s = setup();
    let mut other = s.clone();
    other.radius = 0.5;
    let e = refusal(&[shard(&s, 1), shard(&other, 2), shard(&s, 3)]);
    assert_eq!(
        e,
        "s2.jsonl:1: a different setup from s1.jsonl's: `header.setup.radius` is 0.5 here, 0.0 there"
    );
    let (name, text) = shard(&s, 2);
    let text = text.replacen("\"commit\":\"abc\"", "\"commit\":\"def\"", 1);
    let e = refusal(&[shard(&s, 1), (name, text), shard(&s, 3)]);
    assert!(
        e.starts_with("s2.jsonl:1: built from commit def, s1.jsonl from abc"),
        "{e}"
    );
    // Different batches side by side are grouped, not refused.
    let both = merge_all(&[shard(&s, 1), shard(&other, 1), shard(&s, 2), shard(&s, 3)]);
    let e = both.unwrap_err().to_string();
    assert!(e.starts_with("s1.jsonl: shard 2/3 is missing"), "{e}");
}

#[test]
fn a_truncated_or_foreign_line_is_refused() {
    let s = setup();
    let (name, text) = shard(&s, 2);
    let cut = &text[..text.len() - 40];
    let e = refusal(&[(name.clone(), cut.to_string())]);
    assert!(
        e.starts_with("s2.jsonl:5: truncated or malformed record: EOF while parsing"),
        "{e}"
    );
    // Cut at a line's end: the runs after it are missing.
    let lines: Vec<&str> = text.lines().collect();
    let short = lines[..4].join("\n") + "\n";
    let e = refusal(&[(name.clone(), short)]);
    assert_eq!(
        e,
        "s2.jsonl:5: missing run: astar seed 4 (the file ends after 3 runs: cut short?)"
    );
    let e = refusal(&[(name.clone(), run("ppide", 4, 0))]);
    assert!(e.starts_with("s2.jsonl:1: not a records header"), "{e}");
    let e = refusal(&[(name.clone(), String::new())]);
    assert_eq!(e, "s2.jsonl: empty: no header line");
    let mut foreign = lines.clone();
    let moved = run("ppide", 9, 0);
    foreign[1] = &moved;
    let e = refusal(&[(name.clone(), foreign.join("\n"))]);
    assert_eq!(e, "s2.jsonl:2: seed 9 is not in shard 2/3 (seeds 3..4)");
    let bad_field = run("ppide", 3, 0).replace("\"waits\"", "\"waited\"");
    foreign[1] = &bad_field;
    let e = refusal(&[(name.clone(), foreign.join("\n"))]);
    // The report's layers are read first, so the field it lacks is named before the one it
    // does not know.
    assert!(
        e.starts_with("s2.jsonl:2: record: missing field `waits`"),
        "{e}"
    );
    let extra_field = run("ppide", 3, 0).replace("\"waits\"", "\"speedup\":1,\"waits\"");
    foreign[1] = &extra_field;
    let e = refusal(&[(name, foreign.join("\n"))]);
    assert!(
        e.starts_with("s2.jsonl:2: record: unknown field `speedup`"),
        "{e}"
    );
}
