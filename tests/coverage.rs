//! End-to-end tests of `ppide evaluate --coverage`: the prediction sets' coverage per lead on
//! a recording and on generated scenes (docs/coverage.md), and its bad input.

mod common;

use common::{ppide, stderr, stdout};

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap()
}

#[test]
fn coverage_on_a_recording_is_near_one_minus_alpha_at_every_lead() {
    let zara1 = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/eth-ucy/crowds_zara01.txt"
    );
    let args = [
        "evaluate",
        "--coverage",
        "--predictor",
        "cv",
        "--dataset",
        zara1,
    ];
    let o = ppide(&args, None);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&stdout(&o));
    assert_eq!(
        (v["predictor"].as_str(), v["alpha"].as_f64()),
        (Some("cv"), Some(0.05))
    );
    let leads = v["leads"].as_array().unwrap();
    assert_eq!(leads.len(), 12);
    assert_eq!(leads[2]["seconds"], 1.2);
    for l in leads {
        let c = l["coverage"].as_f64().unwrap();
        assert!((0.93..=0.97).contains(&c), "{l}");
        assert!(l["scored"].as_u64().unwrap() > 1000 && l["mean_radius"].as_f64().unwrap() > 0.0);
    }
    // Deterministic: the same bytes again.
    assert_eq!(stdout(&ppide(&args, None)), stdout(&o));
}

#[test]
fn coverage_on_generated_scenes_names_them_and_takes_the_leads_asked_for() {
    let o = ppide(
        &[
            "evaluate",
            "--coverage",
            "--predictor",
            "ar",
            "--scenes",
            "3",
            "--obstacles",
            "10",
            "--vertices",
            "50",
            "--scene-seed",
            "7",
            "--leads",
            "3",
            "--alpha",
            "0.1",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&stdout(&o));
    assert_eq!(
        v["data"][0],
        "3 scenes of 10 obstacles / 50 vertices, seeds 7..9"
    );
    assert_eq!(v["alpha"], 0.1);
    let seconds: Vec<f64> = v["leads"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["seconds"].as_f64().unwrap())
        .collect();
    assert_eq!(seconds, vec![1.0, 2.0, 3.0]);
}

#[test]
fn a_lead_with_nothing_scored_reports_null_not_zero() {
    // A scene runs 40 rounds: a prediction 40 rounds ahead or more never meets its truth.
    let o = ppide(
        &[
            "evaluate",
            "--coverage",
            "--predictor",
            "cv",
            "--scenes",
            "1",
            "--obstacles",
            "4",
            "--vertices",
            "14",
            "--leads",
            "41",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&stdout(&o));
    let leads = v["leads"].as_array().unwrap();
    assert_eq!(leads.len(), 41);
    let last = &leads[40];
    assert_eq!(last["scored"], 0);
    assert!(
        last["coverage"].is_null() && last["mean_radius"].is_null(),
        "{last}"
    );
    let first = &leads[0];
    assert!(first["coverage"].as_f64().is_some() && first["mean_radius"].as_f64().is_some());
}

#[test]
fn bad_coverage_input_is_one_error_line_and_exit_code_2() {
    let expect = |args: &[&str], message: &str| {
        let mut all = vec!["evaluate", "--coverage", "--predictor", "cv"];
        all.extend_from_slice(args);
        let o = ppide(&all, None);
        assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "one line expected: {err}");
        assert_eq!(err.trim_end(), format!("error: {message}"));
        assert!(stdout(&o).is_empty());
    };
    expect(
        &["--scenes", "2", "--alpha", "1.5"],
        "--alpha: must be between 0 and 1, got 1.5",
    );
    expect(
        &["--scenes", "2", "--leads", "0"],
        "--leads: must be 1 to 256, got 0",
    );
    expect(&["--scenes", "0"], "--scenes: must be 1 to 10000, got 0");
    expect(
        &["--scenes", "1", "--obstacles", "10", "--vertices", "3"],
        "--vertices: 3 vertices cannot make 10 obstacles (at least 2 each)",
    );
    // --scenes needs --coverage.
    let o = ppide(&["evaluate", "--predictor", "cv", "--scenes", "2"], None);
    assert_eq!(o.status.code(), Some(2));
}
