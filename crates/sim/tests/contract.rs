//! The harness holds every controller to its contract: deliberately wrong controllers fail
//! their run with a typed reason, and none of their motion is executed.

use ppide_geometry::DVec2;
use ppide_scene::{DynamicProblem, Scenario};
use ppide_sim::{
    Controller, Decision, MAX_MOTION_SAMPLES, MOVE_SLACK, Mission, RunOutcome, RunReport, RunSetup,
    Safety, Sensing, TimedPath, View, Violation, run_with,
};

/// An empty 100 m square, start (5, 50), goal (95, 50), v0 = 3 m/s, rounds of 1 s.
fn open_field() -> DynamicProblem {
    field(r#"[]"#)
}

/// The same square with these obstacles.
fn field(obstacles: &str) -> DynamicProblem {
    Scenario::from_json(&format!(
        r#"{{"workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": [5, 50], "goal": [95, 50],
            "obstacles": {obstacles}}}"#
    ))
    .unwrap()
    .validate_dynamic()
    .unwrap()
}

/// A controller that answers every round with the motion `make` builds from (t, pos).
struct Scripted<F: FnMut(f64, DVec2) -> TimedPath> {
    make: F,
}

impl<F: FnMut(f64, DVec2) -> TimedPath> Controller for Scripted<F> {
    fn setup(&self, m: &Mission) -> RunSetup {
        RunSetup {
            planner: "scripted".into(),
            predictor: None,
            safety: Some(Safety::Timed),
            radius: m.radius,
            margin: 0.0,
            sensor_noise: Some(0.0),
        }
    }

    fn decide(&mut self, view: &View) -> Decision {
        Decision::moving((self.make)(view.t, view.pos))
    }
}

fn run_in(p: &DynamicProblem, make: impl FnMut(f64, DVec2) -> TimedPath) -> RunReport {
    let (report, trace) = run_with(p, &Sensing::EXACT, &mut Scripted { make }, true);
    // Whatever was refused was not executed: the trace ends where the robot really stood.
    let trace = trace.unwrap();
    let last = trace.rounds.last().unwrap();
    assert_eq!(last.executed.last().map(|s| [s[1], s[2]]), Some(trace.end));
    report
}

fn run_scripted(make: impl FnMut(f64, DVec2) -> TimedPath) -> RunReport {
    run_in(&open_field(), make)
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

#[test]
fn a_motion_of_one_sample_or_none_fails_the_run() {
    for n in [0, 1] {
        let r = run_scripted(|t, pos| TimedPath::from_samples(vec![(t, pos); n]));
        assert_eq!(r.result.outcome, RunOutcome::ContractViolation, "{n}");
        assert_eq!(
            r.result.violation,
            Some(Violation::TooFewSamples { round: 0 })
        );
    }
}

#[test]
fn a_motion_of_more_samples_than_the_harness_judges_fails_the_run() {
    let r = run_scripted(|t, pos| {
        let n = MAX_MOTION_SAMPLES + 1;
        let step = 1.0 / (n - 1) as f64;
        TimedPath::from_samples((0..n).map(|k| (t + k as f64 * step, pos)).collect())
    });
    assert_eq!(
        r.result.violation,
        Some(Violation::TooManySamples {
            round: 0,
            samples: MAX_MOTION_SAMPLES + 1
        })
    );
}

#[test]
fn zero_time_moves_within_the_slack_cannot_be_chained_into_a_jump() {
    // Each jump alone is within the rounding slack; ten of them are ten times it.
    let r = run_scripted(|t, pos| {
        let mut s = vec![(t, pos)];
        for k in 1..=10 {
            s.push((t, pos + v(0.9 * MOVE_SLACK * k as f64, 0.)));
        }
        s.push((t + 1.0, s[s.len() - 1].1));
        TimedPath::from_samples(s)
    });
    assert_eq!(
        r.result.violation,
        Some(Violation::SlackChained {
            round: 0,
            sample: 2
        })
    );
    // One jump within the slack is rounding, and accepted.
    let once = run_scripted(|t, pos| {
        let at = pos + v(0.9 * MOVE_SLACK, 0.);
        TimedPath::from_samples(vec![(t, pos), (t, at), (t + 1.0, at)])
    });
    assert_ne!(once.result.outcome, RunOutcome::ContractViolation);
}

#[test]
fn a_motion_that_ends_early_is_held_still_judged_and_counted() {
    // A wall sweeps down across the robot's line (from y = 53.4 at t = 0 at 2 m/s: it reaches
    // y = 50 at 1.7 s). The robot moves for the first half of each round only and stands for
    // the rest: the harness holds it there, and the judge sees the wall cross it at 1.7 s,
    // while it is held (it stood still from 1.5 s).
    let p = field(
        r#"[{"kind": "segment", "vertices": [[0, 53.4], [100, 53.4]],
             "motion": {"type": "linear", "velocity": [0, -2]}}]"#,
    );
    let r = run_in(&p, |t, pos| {
        TimedPath::along(&[pos, v(95., 50.)], 3.0, t, t + 0.5)
    });
    assert_ne!(r.result.outcome, RunOutcome::ContractViolation);
    assert!(r.result.held_rounds >= 1, "{r:?}");
    let first = r
        .result
        .collision_list
        .first()
        .expect("the held robot is hit");
    // Found on the held chord, [1.5, 2] (the point robot's test reports the chord it is on).
    assert!((1.5..=1.7).contains(&first.time), "{first:?}");
    // The held part is executed: the clock moved on a whole round each time.
    let (_, trace) = run_with(
        &p,
        &Sensing::EXACT,
        &mut Scripted {
            make: |t: f64, pos| TimedPath::along(&[pos, v(95., 50.)], 3.0, t, t + 0.5),
        },
        true,
    );
    let round = &trace.unwrap().rounds[0];
    assert_eq!(round.executed.last().map(|s| s[0]), Some(1.0));
}

/// Stands still every round and says it has no route.
struct GivesUp;

impl Controller for GivesUp {
    fn setup(&self, m: &Mission) -> RunSetup {
        RunSetup {
            planner: "gives-up".into(),
            radius: m.radius,
            ..RunSetup::default()
        }
    }

    fn decide(&mut self, view: &View) -> Decision {
        let mut d = Decision::moving(TimedPath::wait(
            view.pos,
            view.t,
            view.t + view.mission.round,
        ));
        d.no_route = true;
        d
    }
}

#[test]
fn giving_up_is_the_simulators_decision_not_the_robots() {
    // A robot that claims no route in a frozen world that has one plays on to the time limit.
    let mut open = field(r#"[{"kind": "segment", "vertices": [[50, 0], [50, 90]]}]"#);
    open.time_limit = 20.0;
    let (r, _) = run_with(&open, &Sensing::EXACT, &mut GivesUp, false);
    assert_eq!(r.result.outcome, RunOutcome::TimeLimit);
    assert_eq!(r.result.rounds, 20);
    // Where the true world is sealed and nothing can change, the simulator ends it at once.
    let sealed = field(r#"[{"kind": "segment", "vertices": [[50, 0], [50, 100]]}]"#);
    let (r, _) = run_with(&sealed, &Sensing::EXACT, &mut GivesUp, false);
    assert_eq!((r.result.outcome, r.result.rounds), (RunOutcome::NoPath, 1));
    // Sealed, but the wall moves: the way may open, so the run goes on.
    let mut moving = field(
        r#"[{"kind": "segment", "vertices": [[50, 0], [50, 100]],
             "motion": {"type": "linear", "velocity": [1, 0]}}]"#,
    );
    moving.time_limit = 5.0;
    let (r, _) = run_with(&moving, &Sensing::EXACT, &mut GivesUp, false);
    assert_eq!(
        (r.result.outcome, r.result.rounds),
        (RunOutcome::TimeLimit, 5)
    );
}

#[test]
fn the_view_holds_the_sensed_poses_with_their_noise_and_none_for_the_absent() {
    // One block present from 0 to 2 s; sensed with 0.5 m of noise.
    struct Records(Vec<Vec<Option<ppide_motion::Pose>>>);
    impl Controller for Records {
        fn setup(&self, m: &Mission) -> RunSetup {
            RunSetup {
                radius: m.radius,
                sensor_noise: Some(0.0),
                ..RunSetup::default()
            }
        }
        fn decide(&mut self, view: &View) -> Decision {
            self.0.push(view.sensed.to_vec());
            Decision::moving(TimedPath::wait(view.pos, view.t, view.t + 1.0))
        }
    }
    let mut p = field(
        r#"[{"kind": "polygon", "vertices": [[40, 40], [42, 40], [42, 42], [40, 42]],
             "present": [0, 2]}]"#,
    );
    p.time_limit = 4.0;
    let sensing = Sensing {
        noise: 0.5,
        seed: 7,
    };
    let mut c = Records(Vec::new());
    let (r, _) = run_with(&p, &sensing, &mut c, false);
    assert_eq!(
        r.setup.sensor_noise,
        Some(0.5),
        "the harness says how it sensed"
    );
    let seen: Vec<bool> = c.0.iter().map(|s| s[0].is_some()).collect();
    assert_eq!(seen, [true, true, true, false]);
    let first = c.0[0][0].unwrap();
    let truth = p.obstacles[0].pose(0.0);
    assert_ne!(first.position, truth.position, "noisy");
    assert!(first.position.distance(truth.position) < 5.0);
    // The same seed senses the same noise.
    let mut again = Records(Vec::new());
    run_with(&p, &sensing, &mut again, false);
    assert_eq!(c.0, again.0);
}
