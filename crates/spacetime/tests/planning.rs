//! The reference against cases with known answers, and against the judge on random scenes;
//! and the loop's receding-horizon mode against the reference where their answers must agree.

use ppide_astar::GridAstar;
use ppide_geometry::DVec2;
use ppide_planner::{Forecast, SimConfig, run};
use ppide_scene::{DynamicProblem, GenParams, Scenario, generate};
use ppide_sim::TimedPath;
use ppide_sim::judge::judge;
use ppide_spacetime::{
    Moves, NoTrajectory, ReferenceSettings, plan, reference_run, reference_run_with,
};
use proptest::prelude::*;
use std::sync::Arc;

fn problem(json: &str) -> DynamicProblem {
    Scenario::from_json(json)
        .unwrap()
        .validate_dynamic()
        .unwrap()
}

/// Whether the judge finds any collision in a whole motion, judged round by round as the
/// harness cuts it.
fn collides(p: &DynamicProblem, motion: &TimedPath) -> bool {
    let end = motion.end().0;
    let mut t = 0.0;
    while t < end {
        let piece = motion.between(t, t + p.round);
        if !judge(&p.obstacles, &piece, p.radius).collisions.is_empty() {
            return true;
        }
        t += p.round;
    }
    false
}

/// A 4 m square centred at (50, 65), moving down at 1 m/s across the robot's straight line
/// from (5, 50) to (95, 50).
const CROSSING: &str = r#"{
  "workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
  "obstacles": [{"kind": "polygon", "vertices": [[48, 63], [52, 63], [52, 67], [48, 67]],
                 "motion": {"type": "linear", "velocity": [0, -1]}}]
}"#;

#[test]
fn never_slower_than_waiting_for_a_crossing_obstacle_then_driving_straight() {
    let p = problem(CROSSING);
    let straight = |wait: f64| {
        TimedPath::from_samples(vec![(0.0, p.start), (wait, p.start), (wait + 30.0, p.goal)])
    };
    assert!(
        collides(&p, &straight(0.0)),
        "driving straight at once is hit"
    );
    // Wait until the square's top (67 - t) is 0.5 m below the line when the robot comes within
    // 0.5 m of its side (x = 47.5, reached 42.5 / 3 s after leaving).
    let wait = 17.5 - 42.5 / 3.0;
    assert!(
        !collides(&p, &straight(wait)),
        "waiting {wait} s and driving straight is safe"
    );
    let found = plan(&p, &ReferenceSettings::default()).unwrap();
    assert!(
        found.arrival <= wait + 30.0,
        "{} > {}",
        found.arrival,
        wait + 30.0
    );
    assert!(
        found.arrival > 30.0,
        "the straight line is blocked: {}",
        found.arrival
    );
    let run = reference_run(&p, 0.0);
    assert!(
        run.report.result.reached && run.report.result.collisions == 0,
        "{:?}",
        run.report
    );
    assert_eq!(run.report.result.travel_time, found.arrival);
}

#[test]
fn the_loop_lets_a_crossing_obstacle_pass_and_arrives_within_a_round_of_the_reference() {
    // The receding-horizon loop with exact prediction, the paper's search or grid A* as its
    // route: it must time its way past the square as the reference does, within one round.
    let p = problem(CROSSING);
    let best = reference_run(&p, 0.0).report.result.travel_time;
    for cfg in [
        SimConfig::ppide(Forecast::Oracle),
        SimConfig::with_planner(Arc::new(GridAstar::default()), "astar", Forecast::Oracle),
    ] {
        let (r, _) = run(&p, &cfg, false);
        assert!(r.result.reached && r.result.collisions == 0, "{r:?}");
        assert!(
            r.result.travel_time <= best + p.round,
            "{}: {} s, the reference {best} s",
            cfg.method,
            r.result.travel_time
        );
    }
}

/// A wall along x = 50 across the whole workspace, but for a door between y = 45 and 55 that a
/// 36 m leaf (y from 44 to 80 at t = 0) closes. The leaf slides down 27 m at 1 m/s and back up:
/// only from t = 25 to 29 does its top end clear W2's end at y = 55, and never by more than 2 m.
fn door(leaf_moves: bool) -> String {
    let motion = if leaf_moves {
        r#", "motion": {"type": "waypoints", "points": [[50, 35], [50, 62]], "speed": 1}"#
    } else {
        ""
    };
    format!(
        r#"{{
  "workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": [5, 50], "goal": [95, 50],
  "time_limit": 100,
  "obstacles": [
    {{"kind": "segment", "vertices": [[50, -10], [50, 45]]}},
    {{"kind": "segment", "vertices": [[50, 55], [50, 110]]}},
    {{"kind": "segment", "vertices": [[50, 44], [50, 80]]{motion}}}
  ]
}}"#
    )
}

#[test]
fn finds_the_trajectory_through_a_gap_that_opens_for_a_few_seconds() {
    let p = problem(&door(true));
    let found = plan(&p, &ReferenceSettings::default()).unwrap();
    // When the robot crosses x = 50.
    let s = found.motion.samples();
    let k = s.iter().position(|x| x.1.x > 50.0).unwrap();
    let (a, b) = (s[k - 1], s[k]);
    let crossing = a.0 + (b.0 - a.0) * (50.0 - a.1.x) / (b.1.x - a.1.x);
    assert!((25.0..=29.0).contains(&crossing), "crossed at {crossing} s");
    // Then at most v0 to the goal, from a point of the door (y in [53, 55]).
    let from_door = DVec2::new(50.0, 53.0).distance(p.goal) / p.speed;
    assert!(found.arrival >= 25.0 + from_door - 0.1, "{}", found.arrival);
    assert!(found.arrival <= 29.0 + from_door + 0.5, "{}", found.arrival);
    let run = reference_run(&p, 0.0);
    assert!(
        run.report.result.reached && run.report.result.collisions == 0,
        "{:?}",
        run.report
    );
    // With the leaf fixed the door never opens: no trajectory, and the run does not arrive.
    let shut = problem(&door(false));
    assert_eq!(
        plan(&shut, &ReferenceSettings::default()),
        Err(NoTrajectory::Unreachable { time_limit: 100.0 })
    );
    let run = reference_run(&shut, 0.0);
    assert!(!run.report.result.reached && !run.avoidable() && run.failure.is_some());
}

#[test]
fn a_free_straight_line_costs_no_more_than_the_lattice_directions_do() {
    let p = problem(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 20], "goal": [95, 61],
            "obstacles": []}"#,
    );
    let straight = p.start.distance(p.goal) / p.speed;
    for (moves, bound) in [(Moves::Eight, 1.0824), (Moves::Sixteen, 1.0275)] {
        let found = plan(
            &p,
            &ReferenceSettings {
                moves,
                ..ReferenceSettings::default()
            },
        )
        .unwrap();
        assert!(found.arrival >= straight * (1.0 - 1e-12));
        // The lattice's worst direction, plus the start's and goal's joins.
        assert!(
            found.arrival <= straight * bound + 1.0,
            "{moves:?}: {}",
            found.arrival
        );
    }
}

#[test]
fn the_start_and_goal_may_lie_closer_to_obstacles_than_the_lattice_keeps() {
    // Walls 0.1 m from the start and the goal: closer than a lattice point may be (radius +
    // slack + half a knight move, 0.30 m on a 0.25 m lattice), so the joins are checked
    // continuously.
    let scene = |gap: f64| {
        problem(&format!(
            r#"{{"workspace": {{"min": [0, 0], "max": [20, 20]}}, "start": [5, 10], "goal": [15, 10],
                "obstacles": [{{"kind": "segment", "vertices": [[{a}, 5], [{a}, 15]]}},
                              {{"kind": "segment", "vertices": [[{b}, 5], [{b}, 15]]}}]}}"#,
            a = 5.0 - gap,
            b = 15.0 + gap,
        ))
    };
    let settings = ReferenceSettings {
        cell: Some(0.25),
        ..ReferenceSettings::default()
    };
    let found = plan(&scene(0.1), &settings).unwrap();
    assert!(
        found.arrival <= 10.0 / 3.0 * 1.03 + 0.5,
        "{}",
        found.arrival
    );
    let run = reference_run_with(&scene(0.1), &settings, false).0;
    assert!(run.report.result.reached && run.report.result.collisions == 0);
    // Within radius + margin + slack at t = 0 the start is reported.
    assert_eq!(
        plan(&scene(0.01), &settings),
        Err(NoTrajectory::StartBlocked)
    );
}

#[test]
fn a_lattice_too_fine_for_the_workspace_is_refused() {
    let p = problem(CROSSING);
    let settings = ReferenceSettings {
        cell: Some(0.01),
        ..ReferenceSettings::default()
    };
    assert_eq!(
        plan(&p, &settings),
        Err(NoTrajectory::Lattice { cell: 0.01 })
    );
}

/// A random dynamic scene of `ppide gen --dynamic` on a small workspace, with a robot radius.
fn scene(seed: u64, obstacles: usize, size: f64, speed: f64, radius: f64) -> DynamicProblem {
    let scenario = generate(&GenParams {
        obstacles,
        vertices: obstacles * 4,
        seed,
        size,
        max_obstacle_speed: Some(speed),
    })
    .unwrap();
    let mut p = scenario.validate_dynamic().unwrap();
    p.radius = radius;
    p
}

proptest! {
    #![proptest_config(ppide_scene::strategy::config(12))]

    #[test]
    fn the_trajectory_is_collision_free_under_the_judge_and_never_beats_the_straight_line(
        seed in 0u64..1_000_000,
        obstacles in 1usize..8,
        size in 30.0f64..60.0,
        speed in 0.3f64..3.0,
        radius in prop_oneof![Just(0.0), 0.05f64..0.6],
        margin in prop_oneof![Just(0.0), Just(0.1)],
        eight in any::<bool>(),
    ) {
        let p = scene(seed, obstacles, size, speed, radius);
        let settings = ReferenceSettings {
            margin,
            cell: Some(size / 200.0),
            moves: if eight { Moves::Eight } else { Moves::Sixteen },
        };
        let (run, trace) = reference_run_with(&p, &settings, true);
        let trace = trace.unwrap();
        match plan(&p, &settings) {
            Ok(found) => {
                prop_assert!(run.report.result.reached);
                prop_assert_eq!(run.report.result.collisions, 0);
                prop_assert_eq!(run.report.result.travel_time, found.arrival);
                let clearance = run.report.result.min_clearance;
                prop_assert!(clearance.is_none_or(|c| c >= margin), "{:?}", clearance);
                let straight = p.start.distance(p.goal) / p.speed;
                prop_assert!(found.arrival >= straight * (1.0 - 1e-12));
                prop_assert!(found.arrival <= found.lattice_arrival);
                // At most v0 on every piece, inside the workspace, from the start to the goal.
                for (a, b, t0, t1) in found.motion.pieces() {
                    prop_assert!(a.distance(b) <= p.speed * (t1 - t0) * (1.0 + 1e-9) + 1e-12);
                }
                prop_assert!(found.motion.inside(&p.workspace));
                prop_assert_eq!(found.motion.start(), (0.0, p.start));
                prop_assert_eq!(found.motion.end(), (found.arrival, p.goal));
                // The trace holds the executed motion, and it is the plan.
                for r in &trace.rounds {
                    for s in &r.executed {
                        let at = found.motion.position(s[0]);
                        prop_assert!((at - DVec2::new(s[1], s[2])).length() < 1e-9);
                    }
                }
            }
            Err(e) => {
                // The judge's veto is a bug guard: it must never fire.
                prop_assert!(!matches!(e, NoTrajectory::Rejected { .. }), "{}", e);
                prop_assert!(!run.report.result.reached && run.reference_time.is_none());
            }
        }
    }
}
