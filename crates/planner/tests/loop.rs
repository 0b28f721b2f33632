//! The PPIDE loop end to end on hand-made dynamic scenes.

use ppide_astar::GridAstar;
use ppide_planner::{Forecast, Safety, SimConfig, run};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::{GenParams, Scenario, generate};
use ppide_search::{PaperSearch, Planner};
use ppide_sim::RunReport;
use std::sync::Arc;

/// Grid A* (the paper's baseline) in the loop, timed mode, default margin.
fn grid_astar(forecast: Forecast) -> SimConfig {
    SimConfig::with_planner(Arc::new(GridAstar::default()), "astar", forecast)
}

fn v(x: f64, y: f64) -> ppide_geometry::DVec2 {
    ppide_geometry::DVec2::new(x, y)
}

fn scene(json: &str) -> ppide_scene::DynamicProblem {
    Scenario::from_json(json)
        .unwrap()
        .validate_dynamic()
        .unwrap()
}

#[derive(Clone, Copy)]
enum Which {
    Ppide,
    Astar,
}

fn cfg(planner: Which, forecast: Forecast, safety: Safety) -> SimConfig {
    match planner {
        Which::Ppide => SimConfig::ppide(forecast),
        Which::Astar => grid_astar(forecast),
    }
    .safety(safety)
}

const AR: Forecast = Forecast::Predictor(
    PredictorKind::Ar,
    Settings {
        framing: ppide_predict::DEFAULT_FRAMING,
        window: ppide_predict::DEFAULT_WINDOW,
        seed: 1,
        ar_order: ppide_predict::DEFAULT_AR_ORDER,
    },
);

#[test]
fn with_static_obstacles_ppide_travels_the_static_search_path() {
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "obstacles": [{"kind": "segment", "vertices": [[40, 20], [40, 60]]},
                          {"kind": "polygon", "vertices": [[60, 40], [70, 40], [70, 65], [60, 65]]}]}"#,
    );
    let world = p.world_at(0.0);
    let static_len = PaperSearch::default()
        .plan(&world, p.start, p.goal)
        .unwrap()
        .length();
    for safety in [Safety::Snapshot, Safety::Swept] {
        for forecast in [Forecast::Oracle, AR] {
            let (r, _) = run(&p, &cfg(Which::Ppide, forecast, safety), false);
            assert!(r.result.reached && r.result.collisions == 0, "{r:?}");
            assert!(
                (r.result.length - static_len).abs() < 1e-6,
                "{} vs {static_len}",
                r.result.length
            );
            assert!(r.result.ratio.unwrap() + 1e-9 >= r.result.optimum_ratio.unwrap());
            // Travel time is length / speed: the robot never waits with static obstacles.
            assert!((r.result.travel_time - static_len / p.speed).abs() < 1e-6);
            assert_eq!(r.result.waits, 0);
        }
    }
}

#[test]
fn a_robot_blocked_for_a_while_waits_then_reaches_the_goal() {
    // A door spanning the whole corridor height slides up and out at 2 m/s.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 20]}, "start": [5, 10], "goal": [95, 10],
            "obstacles": [{"kind": "polygon", "vertices": [[48, 0], [52, 0], [52, 20], [48, 20]],
                           "motion": {"type": "linear", "velocity": [0, 2]}}]}"#,
    );
    for planner in [Which::Ppide, Which::Astar] {
        let (r, _) = run(&p, &cfg(planner, Forecast::Oracle, Safety::Swept), false);
        assert!(r.result.reached, "{r:?}");
        assert!(
            r.result.waits >= 1,
            "the door seals the corridor at first: {r:?}"
        );
        assert_eq!(r.result.collisions, 0, "{r:?}");
        assert!(r.result.travel_time > 90.0 / p.speed, "waiting costs time");
    }
}

#[test]
fn a_wall_crossing_the_robot_between_rounds_is_judged_a_collision() {
    // Snapshot planning with the "last" predictor cannot see a fast wall coming: the judge
    // must catch the crossing even though it happens between two round boundaries.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "round": 2.0,
            "obstacles": [{"kind": "segment", "vertices": [[30, 0], [30, 100]],
                           "motion": {"type": "linear", "velocity": [-4, 0]}}]}"#,
    );
    let last = Forecast::Predictor(PredictorKind::Last, Settings::default());
    let (r, _) = run(&p, &cfg(Which::Ppide, last, Safety::Snapshot), false);
    assert!(r.result.collisions >= 1, "{r:?}");
    assert!(r.result.collision_list[0].time > 0.0);
}

fn without_times(mut r: RunReport) -> RunReport {
    r.timings.plan_micros = 0.0;
    r.timings.plan_micros_median = None;
    r.timings.round_micros_median = None;
    r.timings.round_micros_max = None;
    r.timings.round_micros_p99 = None;
    r.timings.predict_micros = 0.0;
    r
}

#[test]
fn the_loop_is_deterministic_for_a_seed() {
    let s = generate(&GenParams::new(10, 50, 3).moving(1.5)).unwrap();
    let p = s.validate_dynamic().unwrap();
    for c in [
        cfg(
            Which::Ppide,
            Forecast::Predictor(PredictorKind::Bp, Settings::default()),
            Safety::Swept,
        ),
        cfg(Which::Astar, AR, Safety::Snapshot),
    ] {
        let (a, ta) = run(&p, &c, true);
        let (b, tb) = run(&p, &c, true);
        assert_eq!(without_times(a), without_times(b));
        assert_eq!(ta, tb);
    }
}

#[test]
fn replanning_does_not_livelock_between_two_routes() {
    // Seed 79 with static obstacles: without hysteresis the paper's search, replanned from a
    // new point every round, alternated between the routes above and below an obstacle and
    // never arrived.
    let s = generate(&GenParams::new(10, 50, 79).moving(0.0)).unwrap();
    let p = s.validate_dynamic().unwrap();
    let (r, _) = run(
        &p,
        &cfg(Which::Ppide, Forecast::Oracle, Safety::Swept),
        false,
    );
    assert!(r.result.reached, "{r:?}");
    assert!(r.result.travel_time < 60.0, "{}", r.result.travel_time);
}

#[test]
fn a_receding_trace_holds_the_planned_trajectory_and_the_prediction_sets_and_a_timed_one_neither() {
    let s = generate(&GenParams::new(10, 50, 3).moving(1.5)).unwrap();
    let p = s.validate_dynamic().unwrap();
    let n = p.obstacles.len();
    let (_, trace) = run(&p, &cfg(Which::Ppide, AR, Safety::Receding), true);
    let trace = trace.expect("traced");
    let planned: Vec<_> = trace
        .rounds
        .iter()
        .filter(|r| !r.planned.is_empty())
        .collect();
    assert!(
        planned.len() * 2 > trace.rounds.len(),
        "most rounds plan in space-time: {} of {}",
        planned.len(),
        trace.rounds.len()
    );
    for r in &planned {
        // The plan starts where and when the round does and looks past it.
        assert_eq!(r.planned[0], [r.t, r.robot[0], r.robot[1]]);
        assert!(r.planned[r.planned.len() - 1][0] > r.t + p.round);
    }
    for r in &trace.rounds {
        assert_eq!(r.sets.len(), n);
        for (i, s) in r.sets.iter().enumerate() {
            // A present obstacle has one set per round of lead, growing or level.
            assert_eq!(s.is_empty(), r.absent.contains(&i));
            assert!(s.windows(2).all(|w| w[1][2] >= w[0][2]), "{s:?}");
        }
    }
    let (_, timed) = run(&p, &cfg(Which::Ppide, AR, Safety::Timed), true);
    assert!(
        timed
            .expect("traced")
            .rounds
            .iter()
            .all(|r| r.planned.is_empty() && r.sets.is_empty())
    );
}

#[test]
fn a_plan_is_judged_round_by_round_as_the_harness_executes_it() {
    use ppide_sim::{PlanVerdict, TimedPath, judge_plan};
    // A wall falling at 4 m/s across x = 20 covers the robot's line y = 50 from t = 2.5 to 12.5.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5.6, 50], "goal": [25, 50],
            "round": 0.5, "time_limit": 30,
            "obstacles": [{"kind": "segment", "vertices": [[20, 60], [20, 100]],
                           "motion": {"type": "linear", "velocity": [0, -4]}}]}"#,
    );
    assert_eq!(p.speed, 3.0);
    let (start, goal) = (p.start, p.goal);
    let straight = |depart: f64| {
        let arrive = depart + start.distance(goal) / p.speed;
        TimedPath::from_samples(vec![(0.0, start), (depart, start), (arrive, goal)])
    };
    // Leaving at once, the robot reaches x = 20 at t = 4.8, inside the wall's passage.
    let PlanVerdict::Collision(c) = judge_plan(&p, &straight(0.0)) else {
        panic!("no collision")
    };
    assert_eq!(c.obstacle, 0);
    assert!(c.moving);
    // The judge reports the start of the piece that hits: the round in which it crosses.
    assert!(c.time > 4.8 - p.round && c.time <= 4.8, "{c:?}");
    // Leaving at t = 8, it crosses at 12.8, after the wall has passed: clear.
    assert_eq!(judge_plan(&p, &straight(8.0)), PlanVerdict::Clear);
    // Leaving after the time limit, it is late.
    assert_eq!(judge_plan(&p, &straight(31.0)), PlanVerdict::Late);
    // Starting on the goal, it has arrived before any round, as in the harness: the wall that
    // will cross the start later does not count.
    let mut at_goal = p.clone();
    at_goal.start = v(20.0, 50.0);
    at_goal.goal = at_goal.start;
    let stay = TimedPath::wait(at_goal.start, 0.0, 30.0);
    assert_eq!(judge_plan(&at_goal, &stay), PlanVerdict::Clear);
    let (r, _) = run(&at_goal, &SimConfig::ppide(Forecast::Oracle), false);
    assert_eq!((r.result.reached, r.result.rounds), (true, 0));
}

#[test]
fn the_controller_decides_from_views_made_by_hand_and_the_oracle_is_no_predictor() {
    use ppide_motion::Pose;
    use ppide_sim::{Controller, Mission, View};
    // The mission of a scene whose one wall moves; the controller is handed views built here,
    // with poses of our choosing: it needs nothing else, and cannot see the wall's motion.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "obstacles": [{"kind": "segment", "vertices": [[50, 30], [50, 70]],
                           "motion": {"type": "linear", "velocity": [0, 1]}}]}"#,
    );
    let mission = Mission::of(&p);
    let ar = Forecast::Predictor(PredictorKind::Ar, Settings::default());
    let mut planner = ppide_planner::RoundPlanner::new(SimConfig::ppide(ar), 1).unwrap();
    let mut pos = mission.start;
    for round in 0..3 {
        let t = round as f64;
        // The wall as if it stood still, whatever its true motion.
        let sensed = [Some(Pose {
            position: v(50., 50.),
            heading: 0.0,
        })];
        let view = View {
            mission: &mission,
            round,
            t,
            pos,
            sensed: &sensed,
        };
        let d = planner.decide(&view);
        assert_eq!(d.motion.start(), (t, pos));
        assert!(d.motion.end().0 <= t + mission.round);
        pos = d.motion.end().1;
    }
    assert!(
        pos.x > mission.start.x,
        "it moved towards the goal: {pos:?}"
    );
    // The oracle's loop is another type: a real predictor's controller cannot be the oracle.
    assert!(ppide_planner::RoundPlanner::new(SimConfig::ppide(Forecast::Oracle), 1).is_err());
}
