//! The timed safety mode on the cases it exists for. Each regression test is named after the
//! case it pins; the property test runs random dynamic scenes with exact prediction, where a
//! collision-free run is always possible at these obstacle speeds and must be found.

use ppide_astar::GridAstar;
use ppide_planner::{Forecast, Safety, SimConfig, run};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::strategy::config;
use ppide_scene::{DynamicProblem, GenParams, Scenario, generate};
use ppide_sim::RunReport;
use proptest::prelude::*;
use std::sync::Arc;

/// Grid A* (the paper's baseline) in the loop, timed mode, default margin.
fn grid_astar(forecast: Forecast) -> SimConfig {
    SimConfig::with_planner(Arc::new(GridAstar::default()), "astar", forecast)
}

fn scene(json: &str) -> DynamicProblem {
    Scenario::from_json(json)
        .unwrap()
        .validate_dynamic()
        .unwrap()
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

fn both(forecast: Forecast) -> [SimConfig; 2] {
    [SimConfig::ppide(forecast), grid_astar(forecast)]
}

fn safe_and_arrived(r: &RunReport) {
    assert!(r.result.reached, "{r:?}");
    assert_eq!(r.result.collisions, 0, "{r:?}");
    assert!(r.result.min_clearance.is_none_or(|c| c >= 0.0), "{r:?}");
}

#[test]
fn an_obstacle_heading_for_the_spot_where_the_robot_waits() {
    // The channel to the goal is sealed by a block that slides out of it slowly; meanwhile a
    // second block comes straight for the start. The paper's modes wait for a path where they
    // stand and are run over; the timed mode gets out of the way.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [10, 50], "goal": [95, 50],
            "obstacles": [
              {"kind": "polygon", "vertices": [[80, 40], [84, 40], [84, 60], [80, 60]],
               "motion": {"type": "linear", "velocity": [0.5, 0]}},
              {"kind": "segment", "vertices": [[80, 60], [100, 60]]},
              {"kind": "segment", "vertices": [[80, 40], [100, 40]]},
              {"kind": "polygon", "vertices": [[40, 48], [44, 48], [44, 52], [40, 52]],
               "motion": {"type": "linear", "velocity": [-1.25, 0]}}]}"#,
    );
    let (paper, _) = run(
        &p,
        &SimConfig::ppide(Forecast::Oracle).safety(Safety::Swept),
        false,
    );
    assert!(
        paper.result.collisions_waiting > 0,
        "the case is a real one: {paper:?}"
    );
    for c in both(Forecast::Oracle).into_iter().chain(both(AR)) {
        let (r, _) = run(&p, &c, false);
        safe_and_arrived(&r);
    }
}

#[test]
fn a_wall_sweeping_across_the_path_at_2_5_m_s() {
    // A 55 m wall comes head-on at 2.5 m/s (the robot does 3): going round its end in time is
    // the only way. Planning against its predicted pose alone is hit while moving.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "obstacles": [{"kind": "segment", "vertices": [[70, 20], [70, 75]],
                           "motion": {"type": "linear", "velocity": [-2.5, 0]}}]}"#,
    );
    let (paper, _) = run(
        &p,
        &SimConfig::ppide(Forecast::Oracle).safety(Safety::Snapshot),
        false,
    );
    assert!(
        paper.result.collisions > 0,
        "the case is a real one: {paper:?}"
    );
    for c in both(Forecast::Oracle).into_iter().chain(both(AR)) {
        let (r, _) = run(&p, &c, false);
        safe_and_arrived(&r);
    }
}

/// 30 bouncing 3 m blocks on a grid, moving in a fixed pattern of headings at up to 1.5 m/s.
fn crowd() -> DynamicProblem {
    let mut obstacles = Vec::new();
    for k in 0..30 {
        let (x, y) = (20.0 + 12.0 * (k % 6) as f64, 10.0 + 16.0 * (k / 6) as f64);
        let a = k as f64 * 2.399;
        let s = 0.6 + 0.9 * ((k * 7) % 10) as f64 / 10.0;
        obstacles.push(format!(
            r#"{{"kind": "polygon", "vertices": [[{x}, {y}], [{}, {y}], [{}, {}], [{x}, {}]],
                "motion": {{"type": "linear", "velocity": [{:.3}, {:.3}], "bounce": true}}}}"#,
            x + 3.0,
            x + 3.0,
            y + 3.0,
            y + 3.0,
            s * a.cos(),
            s * a.sin()
        ));
    }
    scene(&format!(
        r#"{{"workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": [5, 50], "goal": [95, 50],
            "obstacles": [{}]}}"#,
        obstacles.join(",")
    ))
}

#[test]
fn a_crowd_of_bouncing_blocks() {
    let p = crowd();
    for c in both(Forecast::Oracle).into_iter().chain(both(AR)) {
        let (r, _) = run(&p, &c, false);
        safe_and_arrived(&r);
    }
}

#[test]
fn a_disc_robot_refuses_a_gap_narrower_than_its_diameter() {
    // One wall across the workspace with a 0.8 m gap: a point robot passes, a disc of radius
    // 0.5 cannot, and must neither squeeze through nor touch.
    let json = |radius: f64| {
        format!(
            r#"{{"workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": [20, 50], "goal": [80, 50],
                "robot": {{"radius": {radius}}}, "time_limit": 60,
                "obstacles": [{{"kind": "segment", "vertices": [[50, 0], [50, 49.6]]}},
                              {{"kind": "segment", "vertices": [[50, 50.4], [50, 100]]}}]}}"#
        )
    };
    let point = scene(&json(0.0));
    let (r, _) = run(&point, &SimConfig::ppide(Forecast::Oracle), false);
    safe_and_arrived(&r);
    let disc = scene(&json(0.5));
    for c in both(Forecast::Oracle) {
        let (r, trace) = run(&disc, &c, true);
        assert!(!r.result.reached, "{r:?}");
        assert_eq!(r.result.collisions, 0, "{r:?}");
        assert!(r.result.min_clearance.is_some_and(|c| c >= 0.0), "{r:?}");
        let crossed = trace
            .unwrap()
            .rounds
            .iter()
            .flat_map(|round| round.executed.iter())
            .any(|s| s[1] >= 50.0);
        assert!(!crossed, "the disc's centre stays on its side");
    }
}

#[test]
fn a_wall_faster_than_the_robot_corners_it_and_the_report_says_so() {
    // A wall across the whole workspace sweeps down at 4 m/s (the robot does 3): no motion
    // avoids it. The run reports the collision, and that no candidate was predicted safe.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [50, 10], "goal": [50, 95],
            "obstacles": [{"kind": "segment", "vertices": [[0, 80], [100, 80]],
                           "motion": {"type": "linear", "velocity": [0, -4]}}]}"#,
    );
    let (r, _) = run(&p, &SimConfig::ppide(Forecast::Oracle), false);
    assert!(r.result.collisions >= 1, "{r:?}");
    assert!(r.result.unsafe_rounds >= 1, "{r:?}");
    assert!(
        r.result.reached,
        "after it has passed, the goal is reached: {r:?}"
    );
}

#[test]
fn sensing_noise_is_seeded_and_absorbed() {
    let p = crowd();
    let mut c = SimConfig::ppide(AR);
    c.sensor_noise = 0.05;
    let (a, _) = run(&p, &c, false);
    let (b, _) = run(&p, &c, false);
    assert_eq!(
        a.result.travel_time, b.result.travel_time,
        "same seed, same run"
    );
    safe_and_arrived(&a);
    c.noise_seed = 2;
    let (d, _) = run(&p, &c, false);
    assert_ne!(
        a.result.length, d.result.length,
        "another seed, another run"
    );
}

proptest! {
    #![proptest_config(config(6))]

    /// With exact prediction, random Table 3 scenes (obstacles up to v0/2) are driven through
    /// without a collision by both planners, point and disc robot, never sooner than the
    /// straight line at v0 (the default, receding mode).
    #[test]
    fn with_exact_prediction_random_scenes_are_collision_free(
        seed in 1u64..1_000_000,
        disc in any::<bool>(),
        astar in any::<bool>(),
    ) {
        let mut p = generate(&GenParams::new(10, 50, seed).moving(1.5))
            .unwrap()
            .validate_dynamic()
            .unwrap();
        p.radius = if disc { 0.5 } else { 0.0 };
        let c = if astar { grid_astar(Forecast::Oracle) } else { SimConfig::ppide(Forecast::Oracle) };
        let (r, _) = run(&p, &c, false);
        prop_assert!(r.result.reached, "seed {seed}: {r:?}");
        prop_assert_eq!(r.result.collisions, 0, "seed {}: {:?}", seed, r);
        let straight = p.start.distance(p.goal) / p.speed;
        prop_assert!(r.result.travel_time >= straight * (1.0 - 1e-12), "seed {seed}: {r:?}");
    }
}

#[test]
fn an_obstacle_blocks_only_while_present() {
    // A block on the straight line, there only from t = 20 to 30: the robot (at x = 50 by
    // t = 15) drives straight through where it will be; present from the start, it goes round.
    let json = |present: &str| {
        format!(
            r#"{{"workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": [5, 50], "goal": [95, 50],
                "obstacles": [{{"kind": "polygon", "vertices": [[48, 45], [52, 45], [52, 55], [48, 55]],
                               "present": {present},
                               "motion": {{"type": "trajectory", "samples": [[0, 50, 50], [40, 50, 50]]}}}}]}}"#
        )
    };
    for forecast in [Forecast::Oracle, AR] {
        let (later, trace) = run(&scene(&json("[20, 30]")), &SimConfig::ppide(forecast), true);
        safe_and_arrived(&later);
        assert!((later.result.length - 90.0).abs() < 1e-6, "{later:?}");
        assert_eq!(trace.unwrap().rounds[0].absent, vec![0]);
        let (always, _) = run(
            &scene(&json("[0, 100]")),
            &SimConfig::ppide(forecast),
            false,
        );
        safe_and_arrived(&always);
        assert!(always.result.length > 90.5, "{always:?}");
    }
}

#[test]
fn a_way_closed_only_until_t_9_is_taken_once_it_opens() {
    // A wall across the workspace whose one gap is plugged by a block present from 0 to 9 s:
    // at 3 m/s the robot reaches the gap after 15 s, long after the block has gone. With "no
    // path now, and nothing moves" taken as hopeless, both planners stopped after one round.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "obstacles": [
              {"kind": "segment", "vertices": [[50, 0], [50, 48]]},
              {"kind": "segment", "vertices": [[50, 52], [50, 100]]},
              {"kind": "polygon", "vertices": [[49, 47], [51, 47], [51, 53], [49, 53]],
               "present": [0, 9]}]}"#,
    );
    let straight = p.start.distance(p.goal) / p.speed;
    for c in both(Forecast::Oracle).into_iter().chain(both(AR)) {
        let (r, _) = run(&p, &c, false);
        safe_and_arrived(&r);
        assert!(r.result.travel_time <= straight + 2.0 * p.round, "{r:?}");
    }
}

#[test]
fn a_static_wall_with_no_gap_is_hopeless_at_once() {
    // Nothing moves, nothing appears or disappears: the run stops after its first round.
    let p = scene(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "obstacles": [{"kind": "segment", "vertices": [[50, 0], [50, 100]]}]}"#,
    );
    for c in both(Forecast::Oracle) {
        let (r, _) = run(&p, &c, false);
        assert!(!r.result.reached && r.result.rounds == 1, "{r:?}");
    }
}

#[test]
fn seed_940433_with_a_disc_robot_arrives() {
    // Table 3's generator, 10 obstacles, radius 0.5, exact prediction: found by 100,000 random
    // cases of the safety property. The robot came within its planning growth of a static
    // segment; the segment was then left out of the planning world altogether, the plan ran
    // through it, following it was unsafe, and the robot waited 572 rounds until the time
    // limit (A* arrived in 39 rounds, the reference in 38). The segment is now planned against
    // grown by as much as leaves the robot free.
    let mut p = generate(&GenParams::new(10, 50, 940_433).moving(1.5))
        .unwrap()
        .validate_dynamic()
        .unwrap();
    p.radius = 0.5;
    for c in both(Forecast::Oracle) {
        let (r, _) = run(&p, &c, false);
        safe_and_arrived(&r);
        assert!(r.result.rounds <= 50, "{r:?}");
    }
}

#[test]
fn seed_358810_with_a_disc_robot_and_exact_prediction_is_collision_free() {
    // Table 3's generator, 10 obstacles, radius 0.5, exact prediction: found by 100,000 random
    // cases of the safety property (#29). Near (60, 43) a static segment and two blocks coming
    // from the left and from below close a gap. From t = 17 the receding plan toward the goal
    // had no straight escape from its end, and the timed fallback (straight candidates, a
    // shorter lookout) drove on into the gap; from where it stood at t = 22 no trajectory stays
    // clear for 5 s (a 5 cm lattice among the true motions), and it was caught at t = 26.95:
    // nine contacts, -3.42 m. The way out was back left and round below; a plan held clear
    // through the lookout now takes it.
    let mut p = generate(&GenParams::new(10, 50, 358_810).moving(1.5))
        .unwrap()
        .validate_dynamic()
        .unwrap();
    p.radius = 0.5;
    for c in both(Forecast::Oracle) {
        let (r, _) = run(&p, &c, false);
        safe_and_arrived(&r);
        assert_eq!(r.result.unsafe_rounds, 0, "{r:?}");
    }
}
