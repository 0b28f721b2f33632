//! The harness holds every controller to its contract: deliberately wrong controllers fail
//! their run with a typed reason, and none of their motion is executed.

use ppide_geometry::DVec2;
use ppide_planner::{
    Controller, Decision, RoundRecord, RunOutcome, RunSetup, Safety, TimedPath, Violation, run_with,
};
use ppide_scene::{DynamicProblem, Scenario};

/// An empty 100 m square, start (5, 50), goal (95, 50), v0 = 3 m/s, rounds of 1 s.
fn open_field() -> DynamicProblem {
    Scenario::from_json(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "obstacles": []}"#,
    )
    .unwrap()
    .validate_dynamic()
    .unwrap()
}

/// A controller that answers every round with the motion `make` builds from (t, pos).
struct Scripted<F: FnMut(f64, DVec2) -> TimedPath> {
    make: F,
}

impl<F: FnMut(f64, DVec2) -> TimedPath> Controller for Scripted<F> {
    fn setup(&self, p: &DynamicProblem) -> RunSetup {
        RunSetup {
            planner: "scripted".into(),
            predictor: Some("oracle".into()),
            safety: Some(Safety::Timed),
            radius: p.radius,
            margin: 0.0,
            sensor_noise: None,
        }
    }

    fn decide(&mut self, _: &DynamicProblem, t: f64, pos: DVec2) -> Decision {
        Decision {
            motion: (self.make)(t, pos),
            record: RoundRecord::default(),
            hopeless: false,
            plan_micros: 0.0,
            round_micros: 0.0,
            predict_micros: 0.0,
            swept_fallbacks: 0,
            implausible_predictions: 0,
            unsafe_round: false,
            self_check_failed: false,
        }
    }
}

fn run_scripted(make: impl FnMut(f64, DVec2) -> TimedPath) -> ppide_planner::RunReport {
    let p = open_field();
    let (report, trace) = run_with(&p, &mut Scripted { make }, true);
    // Whatever was refused was not executed: the trace ends where the robot really stood.
    let trace = trace.unwrap();
    let last = trace.rounds.last().unwrap();
    assert_eq!(last.executed.last().map(|s| [s[1], s[2]]), Some(trace.end));
    report
}

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

#[test]
fn a_teleport_in_zero_time_fails_the_run() {
    let r = run_scripted(|t, pos| {
        TimedPath::from_samples(vec![(t, pos), (t, v(95., 50.)), (t + 1.0, v(95., 50.))])
    });
    assert_eq!(r.result.outcome, RunOutcome::ContractViolation);
    assert_eq!(
        r.result.violation,
        Some(Violation::Teleport {
            round: 0,
            sample: 1
        })
    );
    assert!(
        !r.result.reached && r.result.length == 0.0 && r.result.ratio.is_none(),
        "{r:?}"
    );
}

#[test]
fn a_move_faster_than_v0_fails_the_run_in_the_round_it_happens() {
    // Two honest rounds at v0, then 4 m/s.
    let r = run_scripted(|t, pos| {
        let speed = if t < 2.0 { 3.0 } else { 4.0 };
        TimedPath::from_samples(vec![(t, pos), (t + 1.0, pos + v(speed, 0.))])
    });
    assert_eq!(r.result.outcome, RunOutcome::ContractViolation);
    match r.result.violation {
        Some(Violation::TooFast {
            round: 2,
            sample: 1,
            speed,
            limit: 3.0,
        }) => assert!((speed - 4.0).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
    assert_eq!(r.result.rounds, 3);
    assert!(
        (r.result.length - 6.0).abs() < 1e-9,
        "only the honest rounds ran: {r:?}"
    );
}

#[test]
fn a_motion_starting_elsewhere_or_running_backwards_or_too_long_fails() {
    let elsewhere = run_scripted(|t, pos| TimedPath::wait(pos + v(0.5, 0.), t, t + 1.0));
    assert_eq!(
        elsewhere.result.violation,
        Some(Violation::StartsElsewhere { round: 0 })
    );
    let backwards = run_scripted(|t, pos| {
        TimedPath::from_samples(vec![(t, pos), (t + 0.5, pos), (t + 0.25, pos)])
    });
    assert_eq!(
        backwards.result.violation,
        Some(Violation::TimeRunsBackwards {
            round: 0,
            sample: 2
        })
    );
    let long = run_scripted(|t, pos| TimedPath::wait(pos, t, t + 1.5));
    assert_eq!(
        long.result.violation,
        Some(Violation::EndsAfterRound { round: 0 })
    );
    let outside =
        run_scripted(|t, pos| TimedPath::from_samples(vec![(t, pos), (t + 1.0, v(-1.0, 50.))]));
    assert_eq!(
        outside.result.violation,
        Some(Violation::LeavesWorkspace {
            round: 0,
            sample: 1
        })
    );
    let nan =
        run_scripted(|t, pos| TimedPath::from_samples(vec![(t, pos), (t + 1.0, v(f64::NAN, 50.))]));
    assert_eq!(
        nan.result.violation,
        Some(Violation::NotFinite {
            round: 0,
            sample: 1
        })
    );
}

#[test]
fn an_honest_controller_at_exactly_v0_arrives() {
    // Straight at v0, cut at the round's end: the harness accepts what interpolation rounds.
    let r = run_scripted(|t, pos| TimedPath::along(&[pos, v(95., 50.)], 3.0, t, t + 1.0));
    assert_eq!(r.result.outcome, RunOutcome::Reached);
    assert_eq!(r.result.violation, None);
    assert!((r.result.travel_time - 30.0).abs() < 1e-9, "{r:?}");
}
