//! Hostile input, as issue #8 tried it: every case ends in bounded time with exit code 0, 1 or
//! 2, one `error:` line for 2, and no panic. Each test is named after the case it pins.

mod common;

use common::{ppide, stderr, stdout};

/// Expects exit code 2 and exactly one stderr line starting with `error: {prefix}`.
fn refused(args: &[&str], stdin: Option<&str>, prefix: &str) {
    let o = ppide(args, stdin);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(
        err.lines().count(),
        1,
        "{args:?}: one line expected: {err:?}"
    );
    assert!(
        err.starts_with(&format!("error: {prefix}")),
        "{args:?}: got {err:?}, want error: {prefix}"
    );
}

fn scene(extra: &str, obstacles: &str) -> String {
    format!(
        r#"{{"workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": [5, 50], "goal": [95, 50], {extra} "obstacles": [{obstacles}]}}"#
    )
}

const TRIANGLE: &str = r#""kind": "polygon", "vertices": [[40, 40], [50, 40], [50, 50]]"#;

fn moving(motion: &str) -> String {
    scene("", &format!(r#"{{{TRIANGLE}, "motion": {motion}}}"#))
}

#[test]
fn plan_prints_path_vertices_bit_for_bit_as_written() {
    // Full-precision coordinates, as serde_json, Python and JavaScript write them.
    let wall = [
        [40.123456789012345, 20.987654321098765],
        [40.31415926535898, 60.2718281828459],
    ];
    let (start, goal) = (
        [5.000000000000001, 50.1],
        [94.99999999999999, 49.87654321098766],
    );
    let text = format!(
        r#"{{"workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": {start:?}, "goal": {goal:?},
            "obstacles": [{{"kind": "segment", "vertices": {wall:?}}}]}}"#
    );
    for planner in ["paper", "visgraph"] {
        let o = ppide(&["plan", "-", "--planner", planner], Some(&text));
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let path: Vec<[f64; 2]> = serde_json::from_value(v["path"].clone()).unwrap();
        assert!(path.len() >= 3, "the wall is in the way: {path:?}");
        let inputs = [start, goal, wall[0], wall[1]];
        for p in &path {
            let bits = |q: &[f64; 2]| [q[0].to_bits(), q[1].to_bits()];
            assert!(
                inputs.iter().any(|q| bits(q) == bits(p)),
                "{planner}: {p:?} is not an input vertex bit for bit"
            );
        }
    }
}

#[test]
fn round_of_a_nanosecond_is_refused() {
    let s = scene(r#""round": 1e-9,"#, "");
    refused(
        &["simulate", "-"],
        Some(&s),
        "time_limit: time_limit / round is",
    );
    let s = scene(r#""round": 1e-7, "time_limit": 1e9,"#, "");
    refused(&["simulate", "-"], Some(&s), "time_limit:");
}

#[test]
fn unreachable_goal_with_a_huge_time_limit_is_refused() {
    let ring = r#"{"kind": "segment", "vertices": [[90, 40], [99, 40]]},
        {"kind": "segment", "vertices": [[99, 40], [99, 60]]},
        {"kind": "segment", "vertices": [[99, 60], [90, 60]]},
        {"kind": "segment", "vertices": [[90, 60], [90, 40]]}"#;
    refused(
        &["simulate", "-"],
        Some(&scene(r#""time_limit": 1e9,"#, ring)),
        "time_limit:",
    );
    refused(
        &["simulate", "-"],
        Some(&scene(r#""time_limit": 1e300,"#, ring)),
        "time_limit: 1e300 is out of range",
    );
    // Within the limits the robot waits out the time limit and says it did not arrive.
    let o = ppide(
        &["simulate", "-", "--predictor", "ar"],
        Some(&scene(r#""time_limit": 50,"#, ring)),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["reached"], false);
}

#[test]
fn obstacles_faster_than_the_per_round_limit_are_refused() {
    for motion in [
        r#"{"type": "static", "spin": 1e9}"#,
        r#"{"type": "circular", "center": [30, 30], "angular_speed": 1e9}"#,
        r#"{"type": "waypoints", "points": [[10, 10]], "speed": 1e9}"#,
        r#"{"type": "linear", "velocity": [1e5, 0], "bounce": true}"#,
    ] {
        refused(
            &["simulate", "-"],
            Some(&moving(motion)),
            "obstacles[0].motion: moves up to",
        );
    }
}

#[test]
fn zero_length_patrol_at_a_huge_speed_is_refused_or_still() {
    let zero = r#"{"type": "waypoints", "points": [[46.666666666666664, 43.333333333333336]], "speed": 1e308, "cyclic": true}"#;
    refused(
        &["simulate", "-"],
        Some(&moving(zero)),
        "obstacles[0].motion.speed: 1e308 is out of range",
    );
    // At a speed in range, a patrol of zero length is an obstacle standing still: its
    // recorded pose never changes, and the robot, which starts clear of it, never touches it.
    let dir = common::TempDir::new("zero-patrol");
    let trace = dir.at("trace.json");
    let o = ppide(
        &["simulate", "-", "--predictor", "oracle", "--trace", &trace],
        Some(&moving(&zero.replace("1e308", "1e9"))),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(report["collisions"], 0, "{report}");
    assert_eq!(report["reached"], true, "{report}");
    let trace: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&trace).unwrap()).unwrap();
    let poses: Vec<&serde_json::Value> = trace["rounds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| &r["poses"][0])
        .collect();
    assert!(
        poses.len() > 1 && poses.iter().all(|p| *p == poses[0]),
        "{poses:?}"
    );
}

#[test]
fn astar_grid_larger_than_the_limit_is_refused() {
    let s = scene("", TRIANGLE_OBSTACLE);
    refused(
        &["simulate", "-", "--planner", "astar", "--cell", "1e-6"],
        Some(&s),
        "cell: a grid of",
    );
    refused(
        &["simulate", "-", "--planner", "astar", "--cell", "0.01"],
        Some(&s),
        "cell: a grid of",
    );
}

const TRIANGLE_OBSTACLE: &str =
    r#"{"kind": "polygon", "vertices": [[40, 40], [50, 40], [50, 50]]}"#;

#[test]
fn generator_sizes_beyond_the_limits_are_refused() {
    refused(
        &["gen", "--obstacles", "1", "--vertices", "100000000"],
        None,
        "vertices:",
    );
    refused(
        &["gen", "--obstacles", "4294967296", "--vertices", "10"],
        None,
        "vertices:",
    );
    refused(
        &["gen", "--obstacles", "0", "--vertices", "1"],
        None,
        "vertices:",
    );
    refused(
        &[
            "gen",
            "--obstacles",
            "3",
            "--vertices",
            "9",
            "--dynamic",
            "--max-obstacle-speed",
            "1e308",
        ],
        None,
        "max-obstacle-speed:",
    );
    refused(
        &[
            "gen",
            "--obstacles",
            "3",
            "--vertices",
            "9",
            "--size",
            "1e300",
        ],
        None,
        "size:",
    );
}

#[test]
fn bench_sizes_and_seeds_beyond_the_limits_are_refused() {
    refused(&["bench", "--sims", "10000000"], None, "sims:");
    refused(&["bench", "--sims", "0", "--seed", "0"], None, "sims:");
    refused(
        &["bench", "--sims", "2", "--seed", "18446744073709551615"],
        None,
        "seed:",
    );
    refused(
        &[
            "bench",
            "--sims",
            "1",
            "--obstacles",
            "0",
            "--vertices",
            "5",
        ],
        None,
        "vertices:",
    );
}

#[test]
fn predict_steps_and_windows_beyond_the_limits_are_refused() {
    let h = ["--history", "1,2,3,4,5"];
    for (extra, prefix) in [
        (&["--steps", "1000000000"][..], "steps:"),
        (&["--steps", "18446744073709551615"][..], "steps:"),
        (
            &["--framing", "window", "--window", "18446744073709551615"][..],
            "window:",
        ),
    ] {
        let mut args = vec!["predict", "--predictor", "bp"];
        args.extend_from_slice(&h);
        args.extend_from_slice(extra);
        refused(&args, None, prefix);
    }
}

#[test]
fn huge_coordinates_are_refused_not_printed_as_null() {
    let at = |m: &str| {
        format!(
            r#"{{"workspace": {{"min": [-{m}, -{m}], "max": [{m}, {m}]}}, "start": [-10, 0], "goal": [10, 0],
                "obstacles": [{{"kind": "segment", "vertices": [[0, -1], [0, 1]]}}]}}"#
        )
    };
    for planner in ["paper", "visgraph"] {
        refused(
            &["plan", "-", "--planner", planner],
            Some(&at("1e300")),
            "workspace.max[0]: 1e300 is out of range",
        );
        refused(
            &["plan", "-", "--planner", planner],
            Some(&at("1e154")),
            "workspace.max[0]:",
        );
        // At the largest allowed magnitude the numbers are finite and a path is found.
        let o = ppide(&["plan", "-", "--planner", planner], Some(&at("1e9")));
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(!stdout(&o).contains("null"), "{}", stdout(&o));
    }
}

#[test]
fn tiny_nonzero_numbers_are_refused() {
    let s = scene(
        "",
        r#"{"kind": "segment", "vertices": [[1e-300, 40], [50, 40]]}"#,
    );
    refused(
        &["plan", "-"],
        Some(&s),
        "obstacles[0].vertices[0][0]: 1e-300",
    );
}

#[test]
fn control_characters_in_echoed_input_stay_on_one_line() {
    refused(
        &["plan", "-"],
        Some("{\"a\\nerror: b\": 1}"),
        "a\\nerror: b: unknown field",
    );
    refused(&["plan", "no\nsuch\nfile"], None, "no\\nsuch\\nfile:");
    // clap's usage errors keep clap's layout, and what the user typed stays on its line.
    let o = ppide(&["simulate", "-", "--predictor", "a\nerror: b"], Some(""));
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    let lines: Vec<&str> = err.lines().collect();
    assert!(
        lines[0].starts_with("error: invalid value 'a\\nerror: b'"),
        "{err:?}"
    );
    assert_eq!(
        lines.iter().filter(|l| l.starts_with("error:")).count(),
        1,
        "{err:?}"
    );
    assert_eq!(lines.last(), Some(&"For more information, try '--help'."));
}

#[test]
fn clap_usage_errors_are_printed_as_clap_lays_them_out() {
    let o = ppide(&["plan", "--no-such-flag"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stdout(&o).is_empty());
    assert_eq!(
        stderr(&o),
        "error: unexpected argument '--no-such-flag' found\n\n  tip: to pass '--no-such-flag' as \
         a value, use '-- --no-such-flag'\n\nUsage: ppide plan [OPTIONS] <FILE>\n\nFor more \
         information, try '--help'.\n"
    );
}

#[test]
fn a_huge_argument_is_cut_in_clap_errors_too() {
    let value = "x".repeat(100_000);
    let o = ppide(&["plan", "-", "--planner", &value], None);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.len() < 2000, "{} bytes", err.len());
    assert!(err.contains("more characters)"), "{err}");
}

#[test]
fn a_huge_key_gives_a_short_error_line() {
    let key = "A".repeat(1_000_000);
    let o = ppide(&["plan", "-"], Some(&format!("{{\"{key}\": 1}}")));
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1);
    assert!(err.len() < 1000, "{} bytes", err.len());
    assert!(err.contains("more characters)"), "{}", &err[..200]);
}

#[test]
fn negative_numbers_are_values_not_flags() {
    refused(
        &["simulate", "-", "--planner", "astar", "--cell", "-1"],
        Some(&scene("", "")),
        "cell: must be a positive number",
    );
    refused(
        &["gen", "--obstacles", "2", "--vertices", "4", "--size", "-5"],
        None,
        "size:",
    );
    let o = ppide(
        &["predict", "--predictor", "cv", "--history", "-1,-2,-3"],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("-4.0"), "{}", stdout(&o));
}
