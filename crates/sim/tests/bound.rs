//! The judge counts the obstacles that move faster than the scenario's declared bound: a
//! broken assumption, reported beside the collisions.

use ppide_scene::Scenario;
use ppide_sim::{Controller, Decision, Mission, RunSetup, Sensing, TimedPath, View, run_with};

/// Stands still every round.
struct Stand;

impl Controller for Stand {
    fn setup(&self, _: &Mission) -> RunSetup {
        RunSetup {
            planner: "stand".into(),
            predictor: None,
            safety: None,
            radius: 0.0,
            margin: 0.0,
            sensor_noise: None,
        }
    }

    fn decide(&mut self, view: &View) -> Decision {
        let end = view.t + view.mission.round;
        Decision::moving(TimedPath::wait(view.pos, view.t, end))
    }
}

fn with_bound(bound: &str) -> ppide_scene::DynamicProblem {
    let json = format!(
        r#"{{"workspace": {{"min": [0, 0], "max": [40, 40]}}, "start": [2, 2], "goal": [38, 38],
            "time_limit": 5, {bound}
            "obstacles": [
              {{"kind": "segment", "vertices": [[10, 30], [12, 30]],
                "motion": {{"type": "linear", "velocity": [2, 0]}}}},
              {{"kind": "polygon", "vertices": [[20, 10], [22, 10], [22, 12]],
                "motion": {{"type": "static", "spin": 0.5}}}}]}}"#
    );
    Scenario::from_json(&json)
        .unwrap()
        .validate_dynamic()
        .unwrap()
}

fn violations(bound: &str) -> usize {
    let (report, _) = run_with(&with_bound(bound), &Sensing::EXACT, &mut Stand, false);
    assert_eq!(report.result.rounds, 5);
    report.result.bound_violations
}

#[test]
fn an_obstacle_faster_than_its_declared_bound_is_counted_every_round() {
    // The segment moves at 2 m/s: over a bound of 1.5 m/s, every one of the 5 rounds.
    // The triangle only turns, at 0.5 rad/s, and its points move at most 0.5 times its
    // reach (under 1.5 m/s): within the bound alone, and over a declared spin bound of 0.2.
    assert_eq!(violations(r#""obstacle_speed_bound": 1.5,"#), 5);
    assert_eq!(
        violations(r#""obstacle_speed_bound": 1.5, "obstacle_spin_bound": 0.2,"#),
        10
    );
    assert_eq!(violations(r#""obstacle_speed_bound": 2,"#), 0);
    assert_eq!(violations(""), 0);
}

#[test]
fn a_spin_bound_without_a_speed_bound_is_refused() {
    let json = r#"{"workspace": {"min": [0, 0], "max": [40, 40]}, "start": [2, 2],
        "goal": [38, 38], "obstacle_spin_bound": 0.2, "obstacles": []}"#;
    let err = Scenario::from_json(json)
        .unwrap()
        .validate_dynamic()
        .unwrap_err();
    assert!(err.to_string().starts_with("obstacle_spin_bound:"), "{err}");
}
