//! End-to-end tests of the space-time reference: `ppide simulate --planner spacetime` and
//! `ppide bench --reference`.

mod common;

use common::{TempDir, gen_dynamic, ppide, stderr, stdout};

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap()
}

#[test]
fn simulate_spacetime_reaches_without_collision_and_traces_its_motion() {
    let scene = gen_dynamic("6", "24", "3");
    let dir = TempDir::new("reference-sim");
    let (trace, html) = (dir.at("trace.json"), dir.at("replay.html"));
    let args = [
        "simulate",
        "-",
        "--planner",
        "spacetime",
        "--trace",
        &trace,
        "--html",
        &html,
    ];
    let o = ppide(&args, Some(&scene));
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        format!("wrote {trace}\nwrote {html} (open it in a browser)\n"),
        "no note but the files written"
    );
    let r = json(&stdout(&o));
    assert_eq!(r["planner"], "spacetime");
    // It knows the future, plans once and senses nothing: no predictor, safety mode or noise,
    // and no per-round compute figures.
    for absent in ["predictor", "safety", "sensor_noise"] {
        assert!(r.get(absent).is_none(), "{absent} in {r}");
    }
    assert_eq!(r["round_micros_median"], serde_json::Value::Null);
    assert_eq!(r["margin"], 0.0);
    assert_eq!(r["reached"], true);
    assert_eq!(r["collisions"], 0);
    let s = json(&scene);
    let (p, q) = (&s["start"], &s["goal"]);
    let straight = ((q[0].as_f64().unwrap() - p[0].as_f64().unwrap()).powi(2)
        + (q[1].as_f64().unwrap() - p[1].as_f64().unwrap()).powi(2))
    .sqrt();
    let travel = r["travel_time"].as_f64().unwrap();
    assert!(travel >= straight / 3.0 * (1.0 - 1e-12), "{travel}");
    let length = r["length"].as_f64().unwrap();
    assert!((r["ratio"].as_f64().unwrap() - length / straight).abs() < 1e-12);
    // Every round records what was executed, ending on the goal at the travel time.
    let t = json(&std::fs::read_to_string(&trace).unwrap());
    let rounds = t["rounds"].as_array().unwrap();
    assert_eq!(rounds.len() as u64, r["rounds"].as_u64().unwrap());
    assert_eq!(t["planner"], "spacetime");
    let last = rounds.last().unwrap()["executed"].as_array().unwrap();
    let end = last.last().unwrap();
    assert_eq!(end[0].as_f64().unwrap(), travel);
    assert_eq!((&end[1], &end[2]), (&q[0], &q[1]));
    assert!(std::fs::read_to_string(&html).unwrap().contains("<html"));
    // The same input gives the same output but for the compute times.
    let again = json(&stdout(&ppide(
        &["simulate", "-", "--planner", "spacetime"],
        Some(&scene),
    )));
    let mut a = r.clone();
    let mut b = again;
    for k in [
        "plan_micros",
        "plan_micros_median",
        "round_micros_median",
        "round_micros_max",
        "round_micros_p99",
    ] {
        a[k] = serde_json::Value::Null;
        b[k] = serde_json::Value::Null;
    }
    assert_eq!(a, b);
}

#[test]
fn simulate_spacetime_without_a_trajectory_does_not_arrive_and_says_why() {
    // The goal is walled in for good: four walls that touch at their ends.
    let sealed = r#"{
      "workspace": {"min": [0, 0], "max": [20, 20]}, "start": [2, 10], "goal": [15, 10],
      "time_limit": 30,
      "obstacles": [{"kind": "segment", "vertices": [[13, 8], [17, 8]]},
                    {"kind": "segment", "vertices": [[17, 8], [17, 12]]},
                    {"kind": "segment", "vertices": [[17, 12], [13, 12]]},
                    {"kind": "segment", "vertices": [[13, 12], [13, 8]],
                     "motion": {"type": "static"}}]
    }"#;
    let o = ppide(&["simulate", "-", "--planner", "spacetime"], Some(sealed));
    assert!(o.status.success(), "{}", stderr(&o));
    let r = json(&stdout(&o));
    assert_eq!(r["reached"], false);
    let err = stderr(&o);
    assert!(
        err.starts_with("note: spacetime: no collision-free trajectory"),
        "{err}"
    );
}

#[test]
fn bench_reference_adds_the_yardstick_to_every_line_and_the_summary() {
    let base = [
        "bench",
        "--sims",
        "2",
        "--obstacles",
        "4",
        "--vertices",
        "14",
        "--predictor",
        "cv",
        "--reference",
    ];
    let mut args = base.to_vec();
    args.extend(["--planner", "ppide,spacetime", "--jsonl"]);
    let o = ppide(&args, None);
    assert!(o.status.success(), "{}", stderr(&o));
    // After the records' header, one line per run.
    let lines: Vec<serde_json::Value> = stdout(&o).lines().skip(1).map(json).collect();
    assert_eq!(lines.len(), 4);
    for l in &lines {
        assert_eq!(l["avoidable"], true, "{l}");
        assert!(l["reference_time"].as_f64().is_some(), "{l}");
    }
    let reference: Vec<_> = lines
        .iter()
        .filter(|l| l["planner"] == "spacetime")
        .collect();
    assert_eq!(reference.len(), 2);
    for l in reference {
        assert_eq!(l["travel_time"], l["reference_time"]);
        assert_eq!(l["collisions"], 0);
    }
    let mut args = base.to_vec();
    args.extend(["--planner", "ppide"]);
    let o = ppide(&args, None);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("reference (spacetime, margin 0): a collision-free trajectory in 2 of 2 runs"),
        "{out}"
    );
    assert!(
        out.contains("time/ref mean") && out.contains("collisions avoidable"),
        "{out}"
    );
    // Without --reference the lines are as before.
    let o = ppide(&base[..9], None);
    assert!(!stdout(&o).contains("reference"), "{}", stdout(&o));
}

#[test]
fn bad_reference_options_are_one_error_line_and_exit_code_2() {
    let scene = gen_dynamic("2", "6", "1");
    for (extra, message) in [
        (
            ["--reference-cell", "0"],
            "error: reference-cell: must be a positive number",
        ),
        (
            ["--reference-cell", "0.01"],
            "error: reference-cell: a lattice of 0.01 m cells",
        ),
        (
            ["--reference-moves", "9"],
            "error: reference-moves: must be 8 or 16",
        ),
        (
            ["--margin", "-1"],
            "error: margin: must be a number from 0 to 1e9",
        ),
    ] {
        let mut args = vec!["simulate", "-", "--planner", "spacetime"];
        args.extend(extra);
        let o = ppide(&args, Some(&scene));
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with(message), "{extra:?}: {err}");
        let mut args = vec!["bench", "--sims", "1", "--reference"];
        args.extend(extra);
        let o = ppide(&args, None);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).starts_with(message), "{}", stderr(&o));
    }
}

/// Two blocks overtaking the robot from behind at 1.1 times its speed, side by side, in a
/// corridor: the gap between them is narrower than the robot. PPIDE with exact prediction
/// follows its plan until it is cornered (docs/dynamic.md, "What remains"); the reference
/// steps aside in time, so those collisions are avoidable.
const OVERTAKING_PAIR: &str = r#"{"workspace": {"min": [0, 0], "max": [30, 10]}, "start": [2, 5], "goal": [28, 5],
 "robot": {"radius": 0.3, "speed": 1.2}, "round": 0.4, "time_limit": 60,
 "obstacles": [
  {"kind": "polygon", "vertices": [[0.2, 4.1], [0.8, 4.1], [0.8, 4.7], [0.2, 4.7]], "motion": {"type": "linear", "velocity": [1.32, 0]}},
  {"kind": "polygon", "vertices": [[0.2, 5.3], [0.8, 5.3], [0.8, 5.9], [0.2, 5.9]], "motion": {"type": "linear", "velocity": [1.32, 0]}},
  {"kind": "segment", "vertices": [[0, 3.0], [20, 3.0]]},
  {"kind": "segment", "vertices": [[0, 7.0], [20, 7.0]]}
 ]}"#;

#[test]
fn an_overtaking_pair_in_a_corridor_is_dodged_by_the_loop_with_exact_prediction() {
    // The timed mode's single straight escapes never saw "sidestep, then run", and the pair
    // cornered it (4 collisions); planning the next seconds in space-time finds it.
    for planner in ["ppide", "astar"] {
        let o = ppide(
            &[
                "simulate",
                "-",
                "--planner",
                planner,
                "--predictor",
                "oracle",
            ],
            Some(OVERTAKING_PAIR),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let r = json(&stdout(&o));
        assert_eq!(r["safety"], "receding", "{r}");
        assert_eq!(r["reached"], true, "{r}");
        assert_eq!(r["collisions"], 0, "{planner}: {r}");
    }
}

#[test]
fn an_overtaking_pair_in_a_corridor_is_avoidable_with_the_margin() {
    let o = ppide(
        &["simulate", "-", "--planner", "spacetime", "--margin", "0.1"],
        Some(OVERTAKING_PAIR),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let r = json(&stdout(&o));
    assert_eq!(r["reached"], true, "{r}");
    assert_eq!(r["collisions"], 0, "{r}");
    assert!(r["min_clearance"].as_f64().unwrap() >= 0.1, "{r}");
}

#[test]
fn bad_loop_options_are_one_error_line_naming_the_option_and_exit_code_2() {
    for (extra, message) in [
        (
            ["--lookahead", "0.1"],
            "error: lookahead: must be from 0.5 to 30",
        ),
        (["--horizon", "11"], "error: horizon: must be from 2 to 10"),
        (["--alpha", "0"], "error: alpha: must be from 0.001 to 0.5"),
        (
            ["--alpha", "0.9"],
            "error: alpha: must be from 0.001 to 0.5",
        ),
    ] {
        let mut args = vec!["simulate", "-", "--predictor", "cv"];
        args.extend(extra);
        let o = ppide(&args, Some(OVERTAKING_PAIR));
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with(message), "{extra:?}: {err}");
    }
}
