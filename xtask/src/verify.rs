//! `cargo xtask tables --verify N`: N runs chosen at random (from a printed seed) among the
//! committed records, rerun alone, must reproduce their records in every outcome field.

use crate::records::RecordSet;
use crate::{TaskError, at, spawn};
use ppide_records::{BenchSetup, Record, Records, outcome_fields};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Map, Value};
use std::path::Path;

/// N distinct runs of the set, drawn from `seed`: (batch, run) indices, in draw order.
pub fn choose(set: &RecordSet, n: usize, seed: u64) -> Vec<(usize, usize)> {
    let all: Vec<(usize, usize)> = set
        .batches
        .iter()
        .enumerate()
        .flat_map(|(b, r)| (0..r.runs.len()).map(move |k| (b, k)))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rand::seq::index::sample(&mut rng, all.len(), n.min(all.len()))
        .into_iter()
        .map(|k| all[k])
        .collect()
}

/// The fields in which two lines' outcomes differ, as "field: rerun A, record B".
pub fn differences(rerun: &Map<String, Value>, record: &Map<String, Value>) -> Vec<String> {
    let (a, b) = (outcome_fields(rerun), outcome_fields(record));
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| {
            let show =
                |m: &Map<String, Value>| m.get(k).map_or("absent".to_string(), Value::to_string);
            format!("`{k}`: rerun {}, record {}", show(&a), show(&b))
        })
        .collect()
}

/// The `ppide bench` arguments that make this one run alone: its scene's seed, its planner.
pub fn alone(setup: &BenchSetup, run: &Record) -> Vec<String> {
    let mut one = setup.clone();
    one.seed = run.key;
    one.sims = 1;
    one.planners = vec![run.planner.clone()];
    let mut args = vec!["bench".to_string()];
    args.extend(one.args());
    args.push("--jsonl".to_string());
    args
}

/// Reruns one run of a `ppide bench` batch with the binary; an error says what differs.
pub fn rerun(bin: &Path, batch: &Records, run: &Record) -> Result<(), TaskError> {
    let setup: BenchSetup =
        serde_json::from_value(batch.header.setup.clone()).map_err(at("setup"))?;
    let args = alone(&setup, run);
    let out = std::process::Command::new(bin)
        .args(&args)
        .output()
        .map_err(spawn(bin.display()))?;
    if !out.status.success() {
        return Err(format!(
            "ppide {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        )
        .into());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().nth(1).ok_or("no run line")?;
    let again = Record::parse(line, "seed")?;
    let diff = differences(&again.fields, &run.fields);
    if diff.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "`ppide {}` does not reproduce its record: {}",
            args.join(" "),
            diff.join("; ")
        )
        .into())
    }
}

/// Reruns the chosen runs; every mismatch, named by batch, planner and seed.
pub fn verify(
    bin: &Path,
    set: &RecordSet,
    chosen: &[(usize, usize)],
    progress: &dyn Fn(&str),
) -> Vec<String> {
    let mut failures = Vec::new();
    for (k, &(b, r)) in chosen.iter().enumerate() {
        let batch = &set.batches[b];
        let run = &batch.runs[r];
        let name = crate::records::batch_name(&batch.header);
        let clock = std::time::Instant::now();
        let result = match batch.header.kind.as_str() {
            "crossings" => crate::crowds::rerun(batch, run),
            _ => rerun(bin, batch, run),
        };
        progress(&format!(
            "[{}/{}] {name}: {} seed {}: {} ({:.1} s)",
            k + 1,
            chosen.len(),
            run.planner,
            run.key,
            if result.is_ok() {
                "reproduced"
            } else {
                "DIFFERS"
            },
            clock.elapsed().as_secs_f64()
        ));
        if let Err(e) = result {
            failures.push(format!("{name}: {} seed {}: {e}", run.planner, run.key));
        }
    }
    failures
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn fields(v: Value) -> Map<String, Value> {
        match v {
            Value::Object(m) => m,
            _ => Map::new(),
        }
    }

    #[test]
    fn differences_name_outcome_fields_and_exempt_compute_times() {
        let a = fields(json!({"seed": 3, "collisions": 1, "plan_micros": 10.0, "ratio": 1.25}));
        let b = fields(json!({"seed": 3, "collisions": 2, "plan_micros": 99.0, "ratio": 1.25}));
        assert_eq!(differences(&a, &b), ["`collisions`: rerun 1, record 2"]);
        let c = fields(json!({"seed": 3, "collisions": 1, "plan_micros": 5.0}));
        assert_eq!(differences(&a, &c), ["`ratio`: rerun 1.25, record absent"]);
        assert!(differences(&a, &a).is_empty());
    }

    #[test]
    fn the_runs_a_seed_chooses_are_distinct_and_the_same_every_time() {
        let setup = BenchSetup::new(4, 14, 5);
        let header = ppide_records::Header {
            records: ppide_records::FORMAT,
            kind: "bench".into(),
            key: "seed".into(),
            setup: serde_json::to_value(&setup).unwrap(),
            planners: vec!["ppide".into()],
            commit: "c".into(),
            shard: ppide_records::Shard::WHOLE,
            keys: ppide_records::Keys::Range { first: 1, count: 0 },
        };
        let set = RecordSet {
            batches: vec![
                Records {
                    header: header.clone(),
                    runs: Vec::new()
                };
                3
            ],
        };
        assert!(choose(&set, 5, 1).is_empty());
        let mut with_runs = set;
        let run = Record::from_fields(
            fields(json!({
                "seed": 1, "planner": "ppide", "predictor": "bp", "safety": "timed",
                "radius": 0.0, "margin": 0.1, "sensor_noise": 0.0, "reached": true,
                "outcome": "reached", "collisions": 0, "collisions_moving": 0,
                "collisions_waiting": 0, "min_clearance": null, "rounds": 1, "waits": 0,
                "unsafe_rounds": 0, "swept_fallbacks": 0, "implausible_predictions": 0,
                "travel_time": 1.0, "length": 1.0, "ratio": 1.0, "optimum_ratio": 1.0,
                "plan_micros": 1.0, "plan_micros_median": 1.0, "round_micros_median": 1.0,
                "self_check_failures": 0, "predict_micros": 1.0, "collision_list": []
            })),
            "seed",
        )
        .unwrap();
        for b in &mut with_runs.batches {
            b.runs = vec![run.clone(); 4];
        }
        let a = choose(&with_runs, 5, 7);
        assert_eq!(a, choose(&with_runs, 5, 7));
        let mut sorted = a.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), 5);
        assert_eq!(choose(&with_runs, 50, 7).len(), 12);
        let args = alone(&setup, &with_runs.batches[0].runs[0]).join(" ");
        assert!(
            args.starts_with(
                "bench --sims 1 --obstacles 4 --vertices 14 --seed 1 --planner ppide "
            ),
            "{args}"
        );
        assert!(args.ends_with(" --jsonl"), "{args}");
    }
}
