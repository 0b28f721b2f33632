//! End-to-end tests of the `ppide` binary: what a user sees on stdout, stderr and in the exit
//! code.

mod common;

use common::{TempDir, gen_dynamic, ppide, stderr, stdout};

const SCENE: &str = r#"{
  "workspace": {"min": [0.0, 0.0], "max": [100.0, 100.0]},
  "start": [5.0, 50.0],
  "goal": [95.0, 50.0],
  "obstacles": [
    {"kind": "segment", "vertices": [[40.0, 20.0], [40.0, 60.0]]},
    {"kind": "polygon", "vertices": [[60.0, 40.0], [70.0, 40.0], [70.0, 60.0], [60.0, 60.0]]}
  ]
}"#;

/// Runs `ppide plan -` on a scene and expects exit code `code` and exactly one stderr line
/// equal to `message`.
fn expect_error(scene: &str, code: i32, message: &str) {
    let o = ppide(&["plan", "-"], Some(scene));
    assert_eq!(o.status.code(), Some(code), "stderr: {}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    assert!(
        err.starts_with(&format!("error: {message}")),
        "got {err:?}, want {message:?}"
    );
    assert!(stdout(&o).is_empty());
}

#[test]
fn no_arguments_prints_the_comparison_table_and_writes_the_pictures() {
    let dir = TempDir::new("default");
    let o = ppide(&["--out", &dir.at("")], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for name in ["paper ", "paper+smooth", "visgraph"] {
        assert!(out.contains(name), "{out}");
    }
    let err = stderr(&o);
    for file in [
        "ppide-default-plan.svg",
        "ppide-default-strip.svg",
        "ppide-default-replay.html",
    ] {
        assert!(
            std::path::Path::new(&dir.at(file)).exists(),
            "{file} not written"
        );
        assert!(
            err.lines()
                .any(|l| l.starts_with("wrote ") && l.contains(file)),
            "stderr says where {file} is: {err}"
        );
    }
}

#[test]
fn plan_prints_one_json_object_with_the_documented_fields() {
    for planner in ["paper", "visgraph"] {
        let o = ppide(&["plan", "-", "--planner", planner], Some(SCENE));
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        assert_eq!(out.lines().count(), 1);
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["planner"], planner);
        for key in ["length", "straight", "ratio", "micros"] {
            assert!(v[key].as_f64().is_some(), "{key} in {out}");
        }
        assert_eq!(v["straight"], 90.0);
        let ratio = v["length"].as_f64().unwrap() / 90.0;
        assert!((v["ratio"].as_f64().unwrap() - ratio).abs() < 1e-12);
        let path = v["path"].as_array().unwrap();
        assert_eq!(path[0], serde_json::json!([5.0, 50.0]));
        assert_eq!(path[path.len() - 1], serde_json::json!([95.0, 50.0]));
        assert_eq!(v["fallback"], false);
        assert!(v["repairs"].as_u64().is_some());
    }
}

#[test]
fn plan_reads_a_file_and_smooth_never_lengthens() {
    let dir = TempDir::new("plan");
    let file = dir.at("scene.json");
    std::fs::write(&file, SCENE).unwrap();
    let f = file.as_str();
    let len = |args: &[&str]| -> f64 {
        let o = ppide(args, None);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        v["length"].as_f64().unwrap()
    };
    let raw = len(&["plan", f]);
    let smooth = len(&["plan", f, "--smooth"]);
    let best = len(&["plan", f, "--planner", "visgraph"]);
    assert!(
        smooth <= raw + 1e-9 && best <= smooth + 1e-9,
        "{raw} {smooth} {best}"
    );
}

#[test]
fn gen_is_deterministic_and_pipes_into_plan() {
    let args = [
        "gen",
        "--obstacles",
        "10",
        "--vertices",
        "50",
        "--seed",
        "3",
    ];
    let a = ppide(&args, None);
    let b = ppide(&args, None);
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(a.stdout, b.stdout);
    let scene = stdout(&a);
    let v: serde_json::Value = serde_json::from_str(&scene).unwrap();
    assert_eq!(v["obstacles"].as_array().unwrap().len(), 10);
    for planner in ["paper", "visgraph"] {
        let o = ppide(&["plan", "-", "--planner", planner], Some(&scene));
        assert!(o.status.success(), "{planner}: {}", stderr(&o));
    }
}

#[test]
fn gen_refuses_an_impossible_vertex_budget() {
    let o = ppide(&["gen", "--obstacles", "10", "--vertices", "5"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error: vertices:"), "{}", stderr(&o));
}

#[test]
fn malformed_json_is_exit_code_2() {
    expect_error("{\"workspace\": [", 2, "");
    expect_error(&SCENE.replace("5.0, 50.0", "NaN, 50.0"), 2, "start");
}

#[test]
fn unknown_field_is_named() {
    expect_error(
        &SCENE.replace("\"goal\"", "\"speed\": 3, \"goal\""),
        2,
        "speed: unknown field `speed`",
    );
}

#[test]
fn infinite_number_is_named() {
    expect_error(&SCENE.replace("95.0, 50.0", "1e400, 50.0"), 2, "goal");
}

#[test]
fn polygon_with_two_vertices_is_named() {
    expect_error(
        &SCENE.replace(
            "[[60.0, 40.0], [70.0, 40.0], [70.0, 60.0], [60.0, 60.0]]",
            "[[60.0, 40.0], [70.0, 40.0]]",
        ),
        2,
        "obstacles[1]: polygon needs at least 3 vertices, got 2",
    );
}

#[test]
fn zero_area_polygon_is_named() {
    expect_error(
        &SCENE.replace(
            "[[60.0, 40.0], [70.0, 40.0], [70.0, 60.0], [60.0, 60.0]]",
            "[[60.0, 40.0], [65.0, 40.0], [70.0, 40.0]]",
        ),
        2,
        "obstacles[1]: polygon has zero area",
    );
}

#[test]
fn self_intersecting_polygon_names_the_edges() {
    expect_error(
        &SCENE.replace(
            "[[60.0, 40.0], [70.0, 40.0], [70.0, 60.0], [60.0, 60.0]]",
            "[[60.0, 40.0], [70.0, 60.0], [70.0, 40.0], [60.0, 60.0]]",
        ),
        2,
        "obstacles[1]: polygon edges 0 and 2 cross",
    );
}

#[test]
fn zero_length_segment_is_named() {
    expect_error(
        &SCENE.replace(
            "[[40.0, 20.0], [40.0, 60.0]]",
            "[[40.0, 20.0], [40.0, 20.0]]",
        ),
        2,
        "obstacles[0]: segment has zero length",
    );
}

#[test]
fn start_outside_the_workspace_is_named() {
    expect_error(
        &SCENE.replace("[5.0, 50.0]", "[-5.0, 50.0]"),
        2,
        "start: outside the workspace",
    );
}

#[test]
fn goal_inside_an_obstacle_is_named() {
    expect_error(
        &SCENE.replace("[95.0, 50.0]", "[65.0, 50.0]"),
        2,
        "goal: inside obstacles[1]",
    );
}

#[test]
fn unreachable_goal_is_exit_code_1() {
    let boxed = SCENE.replace(
        r#"{"kind": "segment", "vertices": [[40.0, 20.0], [40.0, 60.0]]},"#,
        r#"{"kind": "polygon", "vertices": [[85.0, 40.0], [100.0, 40.0], [100.0, 60.0], [85.0, 60.0], [85.0, 52.0], [90.0, 52.0], [90.0, 48.0], [85.0, 48.0]]},
           {"kind": "segment", "vertices": [[85.0, 48.0], [85.0, 52.0]]},"#,
    );
    let boxed = boxed.replace("[95.0, 50.0]", "[87.0, 50.0]");
    for planner in ["paper", "visgraph"] {
        let o = ppide(&["plan", "-", "--planner", planner], Some(&boxed));
        assert_eq!(o.status.code(), Some(1), "{planner}: {}", stderr(&o));
        assert_eq!(stderr(&o), "error: no path\n");
    }
}

#[test]
fn an_output_that_cannot_be_written_is_exit_code_3() {
    let dir = TempDir::new("unwritable");
    // A regular file where the records' directory should be: no one, root included, can make it.
    std::fs::write(dir.at("file"), "").unwrap();
    let out = dir.at("file/records.jsonl");
    let args = [
        "bench",
        "--sims",
        "1",
        "--obstacles",
        "1",
        "--vertices",
        "3",
        "--out",
        &out,
    ];
    let o = ppide(&args, None);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: ") && err.contains("file"), "{err}");
}

#[test]
fn missing_file_is_exit_code_2() {
    let o = ppide(&["plan", "/nonexistent/scene.json"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error: /nonexistent/scene.json:"));
}

#[test]
fn predict_prints_the_predictions() {
    let o = ppide(
        &[
            "predict",
            "--predictor",
            "ar",
            "--history",
            "0.3,0.9,1.5,2.1,2.7",
            "--steps",
            "2",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["predictor"], "ar");
    let p = v["predictions"].as_array().unwrap();
    assert_eq!(p.len(), 2);
    assert!((p[0].as_f64().unwrap() - 3.3).abs() < 1e-9);
    for predictor in ["bp", "rbf", "cv", "ca", "last"] {
        let o = ppide(
            &[
                "predict",
                "--predictor",
                predictor,
                "--history",
                "-0.1,-0.4,-0.9,-1.6,-2.5",
            ],
            None,
        );
        assert!(o.status.success(), "{predictor}: {}", stderr(&o));
    }
}

#[test]
fn predict_bad_history_is_exit_code_2() {
    let o = ppide(&["predict", "--predictor", "cv", "--history", "1.0"], None);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "error: history: needs at least 2 samples, got 1\n"
    );
    let o = ppide(
        &["predict", "--predictor", "cv", "--history", "1.0,abc"],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o), "error: history[1]: `abc` is not a number\n");
    let o = ppide(
        &["predict", "--predictor", "cv", "--history", "1.0,NaN"],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o), "error: history[1]: not a finite number\n");
    let o = ppide(
        &[
            "predict",
            "--predictor",
            "bp",
            "--history",
            "1,2,3",
            "--framing",
            "window",
            "--window",
            "5",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error: history: needs at least 6"));
}

#[test]
fn simulate_a_generated_dynamic_scene_with_a_trace() {
    let scene = gen_dynamic("5", "20", "2");
    let v: serde_json::Value = serde_json::from_str(&scene).unwrap();
    assert!(v["obstacles"][0]["motion"]["type"].is_string());
    assert_eq!(v["robot"]["speed"], 3.0);
    let dir = TempDir::new("sim");
    let trace = dir.at("trace.json");
    let o = ppide(
        &["simulate", "-", "--predictor", "ar", "--trace", &trace],
        Some(&scene),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "reached",
        "collisions",
        "rounds",
        "travel_time",
        "length",
        "ratio",
        "plan_micros",
        "plan_micros_median",
        "predict_micros",
        "optimum_ratio",
        "min_clearance",
        "round_micros_median",
        "round_micros_max",
        "round_micros_p99",
    ] {
        assert!(!r[key].is_null(), "{key} missing in {r}");
    }
    let executed = t_rounds_executed(&trace);
    assert!(executed > 0, "every round records its executed motion");
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&trace).unwrap()).unwrap();
    assert_eq!(
        t["rounds"].as_array().unwrap().len() as u64,
        r["rounds"].as_u64().unwrap()
    );
    // Same input, same output but for the compute times.
    let again = ppide(&["simulate", "-", "--predictor", "ar"], Some(&scene));
    let mut a: serde_json::Value = serde_json::from_str(&stdout(&again)).unwrap();
    let mut b = r.clone();
    for k in [
        "plan_micros",
        "plan_micros_median",
        "round_micros_median",
        "round_micros_max",
        "round_micros_p99",
        "predict_micros",
    ] {
        a[k] = serde_json::Value::Null;
        b[k] = serde_json::Value::Null;
    }
    assert_eq!(a, b);
}

/// How many executed samples a trace holds, checking each round's start at its own time.
fn t_rounds_executed(trace: &str) -> usize {
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(trace).unwrap()).unwrap();
    let mut n = 0;
    for r in t["rounds"].as_array().unwrap() {
        let ex = r["executed"].as_array().unwrap();
        assert_eq!(
            ex[0][0], r["t"],
            "a round's motion starts at the round's start"
        );
        n += ex.len();
    }
    n
}

#[test]
fn simulate_names_a_bad_motion_field() {
    let bad = SCENE.replace(
        r#"[[40.0, 20.0], [40.0, 60.0]]}"#,
        r#"[[40.0, 20.0], [40.0, 60.0]], "motion": {"type": "circular", "center": [1, 1]}}"#,
    );
    let o = ppide(&["simulate", "-"], Some(&bad));
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("error: obstacles[0].motion: missing field `angular_speed`"),
        "{err}"
    );
}

#[test]
fn bench_summarises_and_prints_jsonl() {
    let o = ppide(
        &[
            "bench",
            "--sims",
            "3",
            "--obstacles",
            "4",
            "--vertices",
            "14",
            "--predictor",
            "cv",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("ppide") && out.contains("astar"), "{out}");
    let o = ppide(
        &[
            "bench",
            "--sims",
            "3",
            "--obstacles",
            "4",
            "--vertices",
            "14",
            "--planner",
            "ppide",
            "--jsonl",
            "--predictor",
            "oracle",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // The records' header (the setup), then one line per run.
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0]["records"], 1);
    assert_eq!(lines[0]["setup"]["predictor"], "oracle");
    assert_eq!(lines[1]["seed"], 1);
    assert_eq!(lines[3]["seed"], 3);
    assert_eq!(lines[1]["predictor"], "oracle");
    let o = ppide(
        &[
            "bench",
            "--sims",
            "2",
            "--obstacles",
            "4",
            "--vertices",
            "3",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error: vertices:"));
}

#[test]
fn simulate_draws_and_replay_refuses_broken_or_foreign_traces() {
    let dir = TempDir::new("replay");
    let at = |name: &str| dir.at(name);
    let generated = gen_dynamic("4", "14", "5");
    std::fs::write(at("d.json"), &generated).unwrap();
    let o = ppide(
        &[
            "simulate",
            &at("d.json"),
            "--predictor",
            "cv",
            "--trace",
            &at("t.json"),
            "--html",
            &at("r.html"),
            "--svg",
            &at("s.svg"),
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(at("r.html"))
            .unwrap()
            .starts_with("<!doctype html>")
    );
    assert!(
        std::fs::read_to_string(at("s.svg"))
            .unwrap()
            .starts_with("<svg")
    );
    let o = ppide(
        &[
            "replay",
            &at("t.json"),
            "--scenario",
            &at("d.json"),
            "--html",
            &at("r2.html"),
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let trace = std::fs::read_to_string(at("t.json")).unwrap();
    std::fs::write(at("cut.json"), &trace[..trace.len() / 2]).unwrap();
    let o = ppide(&["replay", &at("cut.json"), "--html", &at("x.html")], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error: trace: "), "{}", stderr(&o));
    assert_eq!(stderr(&o).lines().count(), 1);
    let other = gen_dynamic("4", "14", "6");
    std::fs::write(at("other.json"), &other).unwrap();
    let o = ppide(
        &[
            "replay",
            &at("t.json"),
            "--scenario",
            &at("other.json"),
            "--html",
            &at("x.html"),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with("error: trace: from another scenario"),
        "{}",
        stderr(&o)
    );
    assert!(
        !std::path::Path::new(&at("x.html")).exists(),
        "no broken page is written"
    );
}

#[test]
fn plan_overlays_several_planners_in_one_svg() {
    let dir = TempDir::new("svg");
    let svg = dir.at("plan.svg");
    let o = ppide(
        &["plan", "-", "--planner", "paper,visgraph", "--svg", &svg],
        Some(SCENE),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 2, "one JSON line per planner");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text.matches("class=\"plan\"").count(), 2);
    assert_eq!(text.matches("class=\"obstacle").count(), 2);
}

/// Two pedestrians over frames 100..=290 (docs of crates/pedestrians/tests/evaluate.rs): one
/// walks x = t and sidesteps to y = 1 when the prediction starts, the other zigzags and then
/// stands still. By hand: cv ADE (1 + 6.5) / 2 = 3.75 and FDE (1 + 12) / 2 = 6.5; linear ADE
/// (1 + 1/7) / 2 and FDE (1 + 5/21) / 2.
fn tiny_pedestrians() -> String {
    (0..20)
        .map(|t| {
            let f = 100 + 10 * t;
            let y1 = if t < 8 { 0 } else { 1 };
            let x2 = if t < 8 { t % 2 } else { 1 };
            format!("{f}\t1\t{t}\t{y1}\n{f}\t2\t{x2}\t5\n")
        })
        .collect()
}

#[test]
fn evaluate_scores_a_hand_computed_recording() {
    let dir = TempDir::new("evaluate");
    std::fs::write(dir.at("tiny.txt"), tiny_pedestrians()).unwrap();
    let run = |predictor: &str| {
        let o = ppide(
            &[
                "evaluate",
                "--predictor",
                predictor,
                "--dataset",
                &dir.at("tiny.txt"),
            ],
            None,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(v["predictor"], predictor);
        assert_eq!(v["windows"], 2);
        assert!(v["micros_per_window"].as_f64().unwrap() >= 0.0);
        (v["ade"].as_f64().unwrap(), v["fde"].as_f64().unwrap())
    };
    let (ade, fde) = run("cv");
    assert!((ade - 3.75).abs() < 1e-12 && (fde - 6.5).abs() < 1e-12);
    let (ade, fde) = run("linear");
    assert!((ade - 4.0 / 7.0).abs() < 1e-12, "{ade}");
    assert!((fde - 13.0 / 21.0).abs() < 1e-12, "{fde}");
    // The same file twice is pooled: twice the windows, the same scores.
    let o = ppide(
        &[
            "evaluate",
            "--predictor",
            "cv",
            "--dataset",
            &dir.at("tiny.txt"),
            "--dataset",
            &dir.at("tiny.txt"),
        ],
        None,
    );
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(
        (v["windows"].clone(), v["scenes"].clone()),
        (4.into(), 2.into())
    );
    assert!((v["ade"].as_f64().unwrap() - 3.75).abs() < 1e-12);
}

#[test]
fn evaluate_reproduces_the_constant_velocity_figure_on_hotel() {
    let hotel = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/eth-ucy/biwi_hotel.txt"
    );
    let o = ppide(&["evaluate", "--predictor", "cv", "--dataset", hotel], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["windows"], 1197);
    let (ade, fde) = (v["ade"].as_f64().unwrap(), v["fde"].as_f64().unwrap());
    // Schöller et al. (RA-L 2020): HOTEL 0.32 / 0.61.
    assert_eq!(format!("{ade:.3} {fde:.3}"), "0.319 0.614");
}

#[test]
fn evaluate_malformed_or_missing_datasets_are_one_error_line_and_exit_code_2() {
    let dir = TempDir::new("evaluate-bad");
    let mut text = tiny_pedestrians();
    text.push_str("300\t1\t20\n");
    std::fs::write(dir.at("bad.txt"), &text).unwrap();
    std::fs::write(dir.at("good.txt"), tiny_pedestrians()).unwrap();
    std::fs::write(dir.at("short.txt"), "0\t1\t0\t0\n10\t1\t1\t0\n").unwrap();
    let expect = |args: &[&str], message: &str| {
        let mut all = vec!["evaluate", "--predictor", "cv"];
        all.extend_from_slice(args);
        let o = ppide(&all, None);
        assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "one line expected: {err}");
        assert_eq!(err.trim_end(), format!("error: {message}"));
        assert!(stdout(&o).is_empty());
    };
    let (good, bad, short) = (dir.at("good.txt"), dir.at("bad.txt"), dir.at("short.txt"));
    expect(
        &["--dataset", &good, "--dataset", &bad],
        &format!("{bad}: line 41: expected 4 fields (frame, pedestrian id, x, y), found 3"),
    );
    expect(
        &["--dataset", &short],
        &format!(
            "{short}: no window: no frames in which enough pedestrians are present throughout"
        ),
    );
    expect(
        &["--dataset", &good, "--history", "9"],
        &format!("{good}: history: 9 frames asked for, must be 1 to the 8 observed"),
    );
    let missing = dir.at("missing.txt");
    let o = ppide(
        &["evaluate", "--predictor", "cv", "--dataset", &missing],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with(&format!("error: {missing}: ")), "{err}");
}

#[test]
fn every_scenario_in_the_docs_simulates() {
    let doc = include_str!("../docs/scenario.md");
    let mut found = 0;
    for block in doc.split("```json\n").skip(1) {
        let json = block.split("```").next().unwrap();
        let o = ppide(&["simulate", "-", "--predictor", "cv"], Some(json));
        assert!(o.status.success(), "{json}\n{}", stderr(&o));
        found += 1;
    }
    assert!(found >= 3, "the docs show scenarios");
}

#[test]
fn import_writes_a_scenario_that_simulates_and_names_a_bad_line() {
    let dir = TempDir::new("import");
    let file = dir.at("walk.txt");
    let mut text = String::new();
    for f in 0..30 {
        text += &format!(
            "{}\t1\t{}\t4.0\n{}\t2\t8.0\t{}\n",
            10 * f,
            0.3 * f as f64,
            10 * f,
            9.0 - 0.25 * f as f64
        );
    }
    std::fs::write(&file, &text).unwrap();
    let o = ppide(&["import", "eth-ucy", &file], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let scenario = stdout(&o);
    let v: serde_json::Value = serde_json::from_str(&scenario).unwrap();
    assert_eq!(v["obstacles"].as_array().unwrap().len(), 2);
    assert_eq!(v["obstacles"][0]["motion"]["type"], "trajectory");
    let o = ppide(&["simulate", "-", "--predictor", "cv"], Some(&scenario));
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(&file, format!("{text}300\t1\tx\t4.0\n")).unwrap();
    let o = ppide(&["import", "eth-ucy", &file], None);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("line 61"), "{err}");
}

#[test]
fn plan_keeps_a_disc_robot_out_of_a_gap_narrower_than_its_diameter() {
    let scene = |radius: f64| {
        format!(
            r#"{{"workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": [20, 50], "goal": [80, 50],
                "robot": {{"radius": {radius}}},
                "obstacles": [{{"kind": "segment", "vertices": [[50, 0], [50, 49.6]]}},
                              {{"kind": "segment", "vertices": [[50, 50.4], [50, 100]]}}]}}"#
        )
    };
    for planner in ["paper", "visgraph"] {
        let o = ppide(&["plan", "-", "--planner", planner], Some(&scene(0.5)));
        assert_eq!(o.status.code(), Some(1), "{planner}: {}", stdout(&o));
        assert_eq!(stderr(&o), "error: no path\n");
        let o = ppide(&["plan", "-", "--planner", planner], Some(&scene(0.3)));
        assert!(o.status.success(), "{planner}: {}", stderr(&o));
    }
}

/// The JSON line of `ppide simulate -` on `scene` with `args`, checked to succeed.
fn simulate_report(scene: &str, args: &[&str]) -> serde_json::Value {
    let mut all = vec!["simulate", "-"];
    all.extend_from_slice(args);
    let o = ppide(&all, Some(scene));
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

#[test]
fn a_pair_overtaking_the_robot_in_zara1_is_dodged_with_exact_prediction() {
    // ZARA1 from 120 s, the crowd crossing of docs/pedestrians.md: two people appear 1 m
    // behind the robot at t = 1.6 s and walk 0.1 m/s faster than it. The timed check skipped
    // a piece that began exactly on a round boundary, so the lookout's escapes went unchecked
    // and a cornered state passed for recoverable: 10 collisions with the oracle.
    let zara = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/eth-ucy/crowds_zara01.txt"
    );
    let o = ppide(
        &["import", "eth-ucy", zara, "--from", "120", "--to", "160"],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mut scene: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    scene["time_limit"] = 40.0.into();
    let r = simulate_report(&scene.to_string(), &["--predictor", "oracle"]);
    assert_eq!(r["reached"], true, "{r}");
    assert_eq!(r["collisions"], 0, "{r}");
}

#[test]
fn a_robot_steered_into_the_workspace_edge_stays_inside_and_arrives() {
    // Seed 19, AR: an escape aimed at the wall x = 100 was interpolated to 100 + 1 ulp; outside
    // the workspace no candidate is valid, and the robot stood there for 560 rounds.
    let r = simulate_report(&gen_dynamic("10", "50", "19"), &["--predictor", "ar"]);
    assert_eq!(r["reached"], true, "{r}");
    assert_eq!(r["collisions"], 0, "{r}");
}

#[test]
fn a_mistyped_value_is_reported_as_clap_lays_it_out() {
    let o = ppide(&["plan", "-", "--planner", "visgrap"], None);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "error: invalid value 'visgrap' for '--planner <PLANNER>'\n  [possible values: paper, \
         visgraph, astar]\n\n  tip: a similar value exists: 'visgraph'\n\nFor more information, \
         try '--help'.\n"
    );
    let o = ppide(&["plan"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o)
            .starts_with("error: the following required arguments were not provided:\n  <FILE>\n"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn top_level_help_shows_what_ppide_does_not_how_it_is_built() {
    let o = ppide(&["--help"], None);
    assert!(o.status.success());
    let help = stdout(&o);
    assert!(
        help.starts_with("Path planning for a mobile robot among linear and polygonal obstacles"),
        "{help}"
    );
    assert!(!help.contains("The only crate that does IO"), "{help}");
}

#[test]
fn plan_offers_grid_astar_beside_the_others() {
    let len = |args: &[&str]| -> serde_json::Value {
        let o = ppide(args, Some(SCENE));
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str(&stdout(&o)).unwrap()
    };
    let best = len(&["plan", "-", "--planner", "visgraph"]);
    let astar = len(&["plan", "-", "--planner", "astar"]);
    let smooth = len(&["plan", "-", "--planner", "astar", "--smooth"]);
    assert_eq!(
        (astar["planner"].clone(), astar["smooth"].clone()),
        ("astar".into(), false.into())
    );
    assert_eq!(smooth["smooth"], true);
    let (b, a, s) = (
        best["length"].as_f64().unwrap(),
        astar["length"].as_f64().unwrap(),
        smooth["length"].as_f64().unwrap(),
    );
    assert!(b <= s + 1e-9 && s <= a + 1e-9, "{b} {s} {a}");
    let o = ppide(
        &["plan", "-", "--planner", "astar", "--cell", "1e-5"],
        Some(SCENE),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with("error: cell: a grid of"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn every_file_written_is_named_on_stderr() {
    let dir = TempDir::new("wrote");
    let at = |name: &str| dir.at(name);
    std::fs::write(at("d.json"), gen_dynamic("4", "14", "5")).unwrap();
    let o = ppide(
        &[
            "simulate",
            &at("d.json"),
            "--predictor",
            "cv",
            "--trace",
            &at("t.json"),
            "--html",
            &at("r.html"),
            "--svg",
            &at("s.svg"),
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        format!(
            "wrote {}\nwrote {} (open it in a browser)\nwrote {}\n",
            at("t.json"),
            at("r.html"),
            at("s.svg")
        )
    );
    let o = ppide(
        &[
            "replay",
            &at("t.json"),
            "--html",
            &at("r2.html"),
            "--svg",
            &at("s2.svg"),
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        format!(
            "wrote {} (open it in a browser)\nwrote {}\n",
            at("r2.html"),
            at("s2.svg")
        )
    );
    let o = ppide(&["plan", "-", "--svg", &at("p.svg")], Some(SCENE));
    assert_eq!(stderr(&o), format!("wrote {}\n", at("p.svg")));
}

#[test]
fn the_bench_radius_has_one_message_with_its_real_range() {
    let message = "error: radius: must be a number from 0 to 3 m (the room the generator keeps \
                   free around the start and goal)\n";
    for radius in ["-0.5", "5", "NaN"] {
        let o = ppide(&["bench", "--sims", "1", "--radius", radius], None);
        assert_eq!(o.status.code(), Some(2), "{radius}");
        assert_eq!(stderr(&o), message, "{radius}");
    }
}

#[test]
fn every_query_line_names_its_query_and_failures_set_the_exit_code() {
    let dir = TempDir::new("queries");
    let q = dir.at("q.json");
    let run = |pairs: &str| {
        std::fs::write(&q, pairs).unwrap();
        let o = ppide(
            &["plan", "-", "--planner", "visgraph,paper", "--queries", &q],
            Some(SCENE),
        );
        let lines: Vec<serde_json::Value> = stdout(&o)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        (o, lines)
    };
    let (o, lines) = run("[[[5, 50], [95, 50]], [[10, 10], [90, 90]]]");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(lines[0]["planner"], "visgraph");
    assert!(lines[0]["prepare_micros"].as_f64().is_some());
    let queries: Vec<_> = lines[1..]
        .iter()
        .map(|l| (l["index"].clone(), l["planner"].clone()))
        .collect();
    assert_eq!(
        queries,
        [(0, "visgraph"), (1, "visgraph"), (0, "paper"), (1, "paper")]
            .map(|(i, p)| (i.into(), p.into()))
    );
    assert_eq!(lines[2]["start"], serde_json::json!([10.0, 10.0]));
    assert_eq!(lines[2]["goal"], serde_json::json!([90.0, 90.0]));
    assert!(lines[2]["length"].as_f64().unwrap() >= 80.0 * 2f64.sqrt());
    // Inside the polygon: bad input, exit code 2, after every line was printed.
    let (o, lines) = run("[[[5, 50], [95, 50]], [[5, 50], [65, 50]]]");
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(lines.len(), 5);
    assert_eq!(lines[2]["index"], 1);
    assert_eq!(
        lines[2]["error"],
        "goal: outside the workspace or inside an obstacle"
    );
    assert_eq!(
        stderr(&o),
        "error: queries: 2 of 4 failed; bad input at index 1\n"
    );
}

#[test]
fn a_query_with_no_path_is_exit_code_1() {
    let dir = TempDir::new("queries-nopath");
    let q = dir.at("q.json");
    // A pocket closed by a segment (as in unreachable_goal_is_exit_code_1); the query's goal
    // is inside it.
    std::fs::write(&q, "[[[5, 50], [87, 50]]]").unwrap();
    let walled = r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [50, 80],
        "obstacles": [
          {"kind": "polygon", "vertices": [[85, 40], [100, 40], [100, 60], [85, 60], [85, 52], [90, 52], [90, 48], [85, 48]]},
          {"kind": "segment", "vertices": [[85, 48], [85, 52]]}]}"#;
    let o = ppide(
        &["plan", "-", "--planner", "visgraph", "--queries", &q],
        Some(walled),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let last: serde_json::Value = serde_json::from_str(stdout(&o).lines().last().unwrap()).unwrap();
    assert_eq!(
        (last["index"].clone(), last["error"].clone()),
        (0.into(), "no path".into())
    );
    assert_eq!(
        stderr(&o),
        "error: queries: 1 of 1 failed; no path at index 0\n"
    );
}

#[test]
fn gen_writes_one_obstacle_a_line() {
    let o = ppide(
        &[
            "gen",
            "--obstacles",
            "10",
            "--vertices",
            "50",
            "--seed",
            "1",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 12, "{text}");
    assert!(lines[0].ends_with("\"obstacles\":["), "{}", lines[0]);
    assert!(
        lines[1..11].iter().all(|l| l.starts_with("{\"kind\":")),
        "{text}"
    );
    assert_eq!(lines[11], "]}");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["obstacles"].as_array().unwrap().len(), 10);
    let o = ppide(&["plan", "-"], Some(&text));
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn evaluate_finds_the_bundled_benchmarks_from_any_folder() {
    let dir = TempDir::new("bench-anywhere");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ppide"))
        .args(["evaluate", "--predictor", "cv", "--benchmark", "hotel"])
        .current_dir(dir.at(""))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["benchmark"], "hotel");
    assert_eq!(v["datasets"], serde_json::json!(["biwi_hotel.txt"]));
    assert_eq!(v["windows"], 1197);
    assert_eq!(format!("{:.3}", v["ade"].as_f64().unwrap()), "0.319");
}

#[test]
fn evaluate_all_prints_each_benchmark_and_their_average() {
    let o = ppide(
        &["evaluate", "--predictor", "cv", "--benchmark", "all"],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let names: Vec<_> = lines
        .iter()
        .map(|l| l["benchmark"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["eth", "hotel", "univ", "zara1", "zara2", "average"]);
    assert_eq!(
        lines[2]["datasets"],
        serde_json::json!(["students001.txt", "students003.txt"])
    );
    let mean = |key: &str| {
        lines[..5]
            .iter()
            .map(|l| l[key].as_f64().unwrap())
            .sum::<f64>()
            / 5.0
    };
    assert_eq!(lines[5]["ade"].as_f64().unwrap(), mean("ade"));
    assert_eq!(lines[5]["fde"].as_f64().unwrap(), mean("fde"));
    let windows: u64 = lines[..5]
        .iter()
        .map(|l| l["windows"].as_u64().unwrap())
        .sum();
    assert_eq!(lines[5]["windows"], windows);
    // Schöller et al. (RA-L 2020), constant velocity: average 0.53 / 1.15.
    assert_eq!(
        format!("{:.2} {:.2}", mean("ade"), mean("fde")),
        "0.53 1.15"
    );
}

#[test]
fn evaluate_data_overrides_the_bundled_recordings() {
    let dir = TempDir::new("bench-data");
    std::fs::write(dir.at("biwi_hotel.txt"), tiny_pedestrians()).unwrap();
    let o = ppide(
        &[
            "evaluate",
            "--predictor",
            "cv",
            "--benchmark",
            "hotel",
            "--data",
            &dir.at(""),
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["windows"], 2);
    assert!((v["ade"].as_f64().unwrap() - 3.75).abs() < 1e-12);
    let o = ppide(
        &[
            "evaluate",
            "--predictor",
            "cv",
            "--benchmark",
            "eth",
            "--data",
            &dir.at(""),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with(&format!("error: {}: ", dir.at("biwi_eth.txt"))),
        "{}",
        stderr(&o)
    );
    let o = ppide(&["evaluate", "--predictor", "cv"], None);
    assert_eq!(
        o.status.code(),
        Some(2),
        "a benchmark or a dataset is needed"
    );
}

/// The rows of docs/output.md: (output, field) for every field a row names.
fn documented_fields() -> Vec<(String, String)> {
    let doc = include_str!("../docs/output.md");
    let mut rows = Vec::new();
    for line in doc.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.split(" | ").collect();
        let output = cells[0].trim_start_matches("| ").replace('`', "");
        for field in cells[1].split(", ") {
            rows.push((output.clone(), field.trim_matches('`').to_string()));
        }
    }
    rows
}

/// Fails naming every key of a JSON line that no row of `outputs` documents.
fn assert_documented(line: &str, outputs: &[&str], rows: &[(String, String)]) {
    let v: serde_json::Value = serde_json::from_str(line).unwrap();
    for key in v.as_object().unwrap().keys() {
        assert!(
            rows.iter()
                .any(|(o, f)| f == key && outputs.contains(&o.as_str())),
            "docs/output.md does not document `{key}` of {outputs:?}: {line}"
        );
    }
}

/// The documented columns of a table output, in order, as words.
fn documented_columns(output: &str, rows: &[(String, String)]) -> Vec<String> {
    rows.iter()
        .filter(|(o, _)| o == output)
        .flat_map(|(_, f)| f.split_whitespace().map(str::to_string).collect::<Vec<_>>())
        .collect()
}

#[test]
fn every_printed_field_is_documented() {
    let rows = documented_fields();
    let dir = TempDir::new("fields");
    let q = dir.at("q.json");
    std::fs::write(&q, "[[[5, 50], [95, 50]], [[5, 50], [65, 50]]]").unwrap();
    let o = ppide(
        &["plan", "-", "--planner", "paper,visgraph,astar"],
        Some(SCENE),
    );
    for line in stdout(&o).lines() {
        assert_documented(line, &["plan"], &rows);
    }
    let o = ppide(
        &["plan", "-", "--planner", "visgraph", "--queries", &q],
        Some(SCENE),
    );
    for line in stdout(&o).lines() {
        assert_documented(line, &["plan", "plan --queries"], &rows);
    }
    let scene = gen_dynamic("4", "14", "5");
    let o = ppide(&["simulate", "-", "--predictor", "cv"], Some(&scene));
    assert_documented(stdout(&o).trim(), &["simulate"], &rows);
    let bench = [
        "bench",
        "--sims",
        "1",
        "--obstacles",
        "4",
        "--vertices",
        "14",
        "--predictor",
        "cv",
    ];
    let o = ppide(&[&bench[..], &["--jsonl", "--reference"]].concat(), None);
    assert!(o.status.success(), "{}", stderr(&o));
    let outputs = ["simulate", "bench --jsonl", "bench --jsonl --reference"];
    for line in stdout(&o).lines() {
        assert_documented(line, &outputs, &rows);
    }
    let o = ppide(&[&bench[..], &["--reference"]].concat(), None);
    let table = stdout(&o);
    let headers: Vec<&str> = table.lines().filter(|l| l.starts_with("planner")).collect();
    assert_eq!(headers.len(), 2, "{table}");
    for (header, output) in headers
        .iter()
        .zip(["bench (table)", "bench --reference (table)"])
    {
        let words: Vec<&str> = header.split_whitespace().collect();
        assert_eq!(words, documented_columns(output, &rows), "{output}");
    }
    let o = ppide(
        &[
            "evaluate",
            "--predictor",
            "cv",
            "--benchmark",
            "hotel",
            "--history",
            "2",
        ],
        None,
    );
    assert_documented(stdout(&o).trim(), &["evaluate"], &rows);
    let o = ppide(
        &["evaluate", "--predictor", "last", "--benchmark", "all"],
        None,
    );
    let last = stdout(&o).lines().last().unwrap().to_string();
    assert_documented(&last, &["evaluate", "evaluate --benchmark all"], &rows);
    let o = ppide(&["predict", "--predictor", "cv", "--history", "1,2"], None);
    assert_documented(stdout(&o).trim(), &["predict"], &rows);
    let o = ppide(&["--out", &dir.at("")], None);
    let header = stdout(&o)
        .lines()
        .find(|l| l.starts_with("planner"))
        .unwrap()
        .to_string();
    let words: Vec<&str> = header.split_whitespace().collect();
    assert_eq!(words, documented_columns("ppide (table)", &rows));
}

#[test]
fn bench_in_guarded_mode_says_what_the_guarantee_cost_and_a_bad_bound_is_named() {
    let args = [
        "bench",
        "--sims",
        "2",
        "--obstacles",
        "4",
        "--vertices",
        "14",
    ];
    let o = ppide(
        &[&args[..], &["--predictor", "cv", "--safety", "guarded"]].concat(),
        None,
    );
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(&o));
    let out = stdout(&o);
    let guard = out.lines().find(|l| l.starts_with("ppide: ")).unwrap_or("");
    assert!(
        guard.contains("rounds with no motion out of the reachable sets"),
        "{out}"
    );
    assert!(
        guard.ends_with(" 0 (round, obstacle) breaches of the declared bound"),
        "{out}"
    );
    // Under a bound below the scenes' 1.5 m/s, the breaches are counted, whatever the mode.
    let o = ppide(
        &[
            &args[..],
            &["--predictor", "cv", "--obstacle-speed-bound", "0.5"],
        ]
        .concat(),
        None,
    );
    let out = stdout(&o);
    assert!(!out.contains(" 0 (round, obstacle) breaches"), "{out}");
    for bad in ["-1", "1e6", "nan"] {
        let o = ppide(
            &[&args[..], &["--obstacle-speed-bound", bad]].concat(),
            None,
        );
        assert_eq!(o.status.code(), Some(2), "{bad}");
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.starts_with("error: obstacle-speed-bound: must be a number from 0 to 200 m/s"),
            "{err}"
        );
    }
}
