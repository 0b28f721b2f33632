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
    for file in [
        "ppide-default-plan.svg",
        "ppide-default-strip.svg",
        "ppide-default-replay.html",
    ] {
        assert!(
            std::path::Path::new(&dir.at(file)).exists(),
            "{file} not written"
        );
        assert!(out.contains(file), "the output says where {file} is");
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
