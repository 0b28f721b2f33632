//! CrowdNav-style crowds end to end: `ppide gen --crowd` writes the same bytes for a seed, the
//! scene simulates, and bad input is one error line with exit code 2.

mod common;

use common::{ppide, stderr, stdout};

#[test]
fn gen_crowd_is_deterministic_and_simulates() {
    for crowd in ["circle", "square"] {
        let args = ["gen", "--crowd", crowd, "--humans", "5", "--seed", "11"];
        let (a, b) = (ppide(&args, None), ppide(&args, None));
        assert!(a.status.success(), "{}", stderr(&a));
        assert_eq!(a.stdout, b.stdout);
        let other = ppide(&["gen", "--crowd", crowd, "--seed", "12"], None);
        assert_ne!(a.stdout, other.stdout);
        let scene = stdout(&a);
        let v: serde_json::Value = serde_json::from_str(&scene).unwrap();
        assert_eq!(v["obstacles"].as_array().unwrap().len(), 5);
        assert_eq!(v["obstacles"][0]["motion"]["type"], "trajectory");
        assert_eq!(
            (v["round"].as_f64(), v["time_limit"].as_f64()),
            (Some(0.25), Some(25.0))
        );
        let o = ppide(&["simulate", "-", "--predictor", "cv"], Some(&scene));
        assert!(o.status.success(), "{}", stderr(&o));
        let report: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
        assert_eq!(report["radius"], 0.3);
    }
    // Five humans by default, CrowdNav's.
    let o = ppide(&["gen", "--crowd", "circle"], None);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["obstacles"].as_array().unwrap().len(), 5);
}

/// Expects exit code 2 and exactly one stderr line starting with `error: {prefix}`.
fn refused(args: &[&str], prefix: &str) {
    let o = ppide(args, None);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(
        err.lines().count(),
        1,
        "{args:?}: one line expected: {err:?}"
    );
    assert!(
        err.starts_with(&format!("error: {prefix}")),
        "{args:?}: {err:?}"
    );
    assert!(stdout(&o).is_empty());
}

#[test]
fn a_bad_crowd_or_number_of_humans_is_one_error_line_and_exit_code_2() {
    refused(
        &["gen", "--crowd", "triangle"],
        "crowd: unknown crossing `triangle`",
    );
    refused(&["gen", "--crowd", ""], "crowd: unknown crossing");
    refused(
        &["gen", "--crowd", "circle", "--humans", "many"],
        "humans: `many`",
    );
    refused(
        &["gen", "--crowd", "circle", "--humans", "-1"],
        "humans: `-1`",
    );
    refused(
        &["gen", "--crowd", "square", "--humans", "31"],
        "humans: 31 humans, at most 30",
    );
    refused(
        &["gen", "--crowd", "circle", "--humans", "30"],
        "humans: no free place",
    );
    refused(
        &[
            "gen",
            "--humans",
            "5",
            "--obstacles",
            "3",
            "--vertices",
            "9",
        ],
        "humans: needs --crowd",
    );
}
