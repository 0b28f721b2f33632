//! The guarded mode: with a declared speed bound, the committed motion keeps out of the
//! obstacles' reachable sets, so a wrong prediction cannot make the robot collide where the
//! guarantee's preconditions hold (obstacles within their bound, slower than the robot, few
//! enough that a way out exists). The property test makes the prediction deliberately wrong.

use ppide_geometry::{DVec2, Obstacle, Polygon};
use ppide_planner::{Forecast, Safety, SimConfig, run};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::strategy::config;
use ppide_scene::{DynamicProblem, Scenario};
use proptest::prelude::*;

/// Stands-still prediction: wrong for every moving obstacle.
const LAST: Forecast = Forecast::Predictor(
    PredictorKind::Last,
    Settings {
        framing: ppide_predict::DEFAULT_FRAMING,
        window: ppide_predict::DEFAULT_WINDOW,
        seed: 1,
        ar_order: ppide_predict::DEFAULT_AR_ORDER,
    },
);

/// The bound the scenes below declare, m/s: their patrols move at up to this.
const BOUND: f64 = 2.5;

/// A square's side, start, waypoints and speed.
type Patrol = (f64, [f64; 2], Vec<[f64; 2]>, f64);

/// A 50 m square crossed left to right among `patrols`: squares of side `side` m, each
/// starting at its centre and patrolling its waypoints (turns at each) at its speed.
fn patrolled(patrols: &[Patrol], radius: f64) -> DynamicProblem {
    let obstacles: Vec<String> = patrols
        .iter()
        .map(|(side, [x, y], points, speed)| {
            let h = side / 2.0;
            let pts: Vec<String> = points.iter().map(|[a, b]| format!("[{a}, {b}]")).collect();
            format!(
                r#"{{"kind": "polygon",
                    "vertices": [[{}, {}], [{}, {}], [{}, {}], [{}, {}]],
                    "motion": {{"type": "waypoints", "points": [{}], "speed": {speed},
                                "cyclic": true}}}}"#,
                x - h,
                y - h,
                x + h,
                y - h,
                x + h,
                y + h,
                x - h,
                y + h,
                pts.join(", ")
            )
        })
        .collect();
    let json = format!(
        r#"{{"workspace": {{"min": [0, 0], "max": [50, 50]}}, "start": [2, 25], "goal": [48, 25],
            "robot": {{"radius": {radius}}}, "time_limit": 120,
            "obstacle_speed_bound": {BOUND}, "obstacle_spin_bound": 0,
            "obstacles": [{}]}}"#,
        obstacles.join(", ")
    );
    Scenario::from_json(&json)
        .unwrap()
        .validate_dynamic()
        .unwrap()
}

fn guarded(forecast: Forecast) -> SimConfig {
    SimConfig::ppide(forecast).safety(Safety::Guarded)
}

/// A point in the middle band of the square, clear of the start and goal.
fn inner() -> impl Strategy<Value = [f64; 2]> {
    (12.0f64..38.0, 15.0f64..35.0).prop_map(|(x, y)| [x, y])
}

/// One patrol: side, start, two to four waypoints within 6 m of it (a turn every few
/// seconds), speed up to the bound.
fn patrol() -> impl Strategy<Value = Patrol> {
    let near = (-6.0f64..6.0, -6.0f64..6.0);
    (
        1.0f64..4.0,
        inner(),
        proptest::collection::vec(near, 2..=4),
        1.0f64..=BOUND,
    )
        .prop_map(|(side, [x, y], offsets, speed)| {
            let points = offsets.iter().map(|(dx, dy)| [x + dx, y + dy]).collect();
            (side, [x, y], points, speed)
        })
}

proptest! {
    #![proptest_config(config(12))]

    #[test]
    fn with_a_wrong_prediction_obstacles_within_their_bound_never_hit_the_guarded_robot(
        patrols in proptest::collection::vec(patrol(), 1..=6),
        radius in prop_oneof![Just(0.0), Just(0.5)],
    ) {
        let problem = patrolled(&patrols, radius);
        let (report, _) = run(&problem, &guarded(LAST), false);
        let r = &report.result;
        prop_assert_eq!(r.bound_violations, 0);
        prop_assert_eq!(r.collisions, 0, "{:?}", r);
    }
}

#[test]
fn without_a_declared_bound_guarded_is_receding() {
    let mut problem = patrolled(
        &[(2.0, [25.0, 25.0], vec![[25.0, 10.0], [25.0, 40.0]], 1.2)],
        0.5,
    );
    problem.bounds = vec![None];
    let (a, _) = run(&problem, &guarded(LAST), false);
    let (b, _) = run(&problem, &SimConfig::ppide(LAST), false);
    assert_eq!(a.result, b.result);
}

/// A square that stands 4 m above the robot's line until t = 5.5 s and then steps down across
/// it at 2.5 m/s (its declared bound), as the robot arrives.
fn steps_into_the_way() -> DynamicProblem {
    let json = r#"{"workspace": {"min": [0, 0], "max": [50, 50]}, "start": [2, 25], "goal": [48, 25],
        "robot": {"radius": 0.5}, "obstacle_speed_bound": 2.5, "obstacle_spin_bound": 0,
        "obstacles": [{"kind": "polygon", "vertices": [[24, 28], [26, 28], [26, 30], [24, 30]],
            "motion": {"type": "trajectory",
                       "samples": [[0, 25, 29], [5.5, 25, 29], [8.7, 25, 21], [60, 25, 21]]}}]}"#;
    Scenario::from_json(json)
        .unwrap()
        .validate_dynamic()
        .unwrap()
}

#[test]
fn an_obstacle_that_stands_then_steps_into_the_way_hits_receding_but_not_guarded() {
    // Predicted to stand still for ever, it runs the receding robot over (measured: one
    // collision); the guarded robot keeps out of where it could be by each round's end.
    let problem = steps_into_the_way();
    let (receding, _) = run(&problem, &SimConfig::ppide(LAST), false);
    assert!(receding.result.collisions > 0, "{:?}", receding.result);
    let (guarded, _) = run(&problem, &guarded(LAST), false);
    let r = &guarded.result;
    assert!(
        r.reached && r.collisions == 0 && r.bound_violations == 0,
        "{r:?}"
    );
    assert!(r.min_clearance.unwrap() > 0.0);
}

/// A corridor 3 m wide with a lay-by (x 20 to 24, 4 m deep), and a block as wide as the
/// corridor's free width overtaking the robot at 1.25 times its speed.
fn overtaken_in_a_corridor() -> DynamicProblem {
    let json = r#"{"workspace": {"min": [0, 10], "max": [80, 17]}, "start": [10, 11.5],
        "goal": [58, 11.5], "robot": {"radius": 0.3}, "time_limit": 60,
        "obstacle_speed_bound": 3.75, "obstacle_spin_bound": 0,
        "obstacles": [
          {"kind": "polygon", "vertices": [[0, 13], [20, 13], [20, 17], [0, 17]]},
          {"kind": "polygon", "vertices": [[24, 13], [80, 13], [80, 17], [24, 17]]},
          {"kind": "polygon", "vertices": [[0.2, 10.2], [2.8, 10.2], [2.8, 12.8], [0.2, 12.8]],
           "motion": {"type": "linear", "velocity": [3.75, 0]}}]}"#;
    Scenario::from_json(json)
        .unwrap()
        .validate_dynamic()
        .unwrap()
}

#[test]
fn with_exact_prediction_an_overtaking_block_is_let_pass_from_the_lay_by() {
    // The block is faster than the robot, so no bound keeps the robot safe (the guard finds
    // no way out): only the prediction can, and the exact one does, with a wait in the lay-by
    // (measured: 18.1 s, the space-time reference 18.0 s; 16 s is the corridor at top speed).
    // With AR or cv the robot is still hit in both modes (#29).
    let problem = overtaken_in_a_corridor();
    let (report, _) = run(&problem, &guarded(Forecast::Oracle), false);
    let r = &report.result;
    assert!(r.reached && r.collisions == 0, "{r:?}");
    assert!(r.min_clearance.unwrap() > 0.0);
    assert!(r.travel_time > 16.0 && r.travel_time < 20.0, "{r:?}");
}

/// The trace's reachable sets are what physics allows, no less: an obstacle within its bound
/// is inside its set at the round's end (every true vertex within `grow` of the sensed shape;
/// the scene declares no turning, so there is none to draw).
#[test]
fn the_traced_reachable_sets_hold_each_obstacle_at_the_rounds_end() {
    let problem = patrolled(
        &[
            (2.0, [25.0, 25.0], vec![[25.0, 10.0], [25.0, 40.0]], 2.4),
            (3.0, [15.0, 30.0], vec![[15.0, 30.0], [35.0, 20.0]], 1.0),
        ],
        0.5,
    );
    let (report, trace) = run(&problem, &guarded(LAST), true);
    let trace = trace.expect("a trace");
    assert_eq!(report.result.bound_violations, 0);
    let mut checked = 0;
    for (now, next) in trace.rounds.iter().zip(&trace.rounds[1..]) {
        for s in &now.reachable {
            assert_eq!(s.turn, 0.0);
            let vertices = s.vertices.iter().map(|&[x, y]| DVec2::new(x, y)).collect();
            let shape = Obstacle::Polygon(Polygon::new(vertices).expect("a square"));
            for &[x, y] in &next.obstacles[s.obstacle] {
                let v = DVec2::new(x, y);
                let d = shape.distance_to_segment(v, v);
                assert!(
                    d <= s.grow * (1.0 + 1e-9),
                    "t = {}: {d} > {}",
                    now.t,
                    s.grow
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} sets checked");
}
