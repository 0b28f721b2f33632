//! The crowd generator: CrowdNav's placement rules, ORCA's separation (within the measured
//! tolerance), the covering polygons, the workspace, determinism and the bounds.

use ppide_crowd::{
    CIRCLE_RADIUS, Crossing, CrowdError, CrowdParams, DISCOMFORT_DIST, HUMAN_RADIUS, HUMAN_SPEED,
    MAX_HUMANS, ROBOT_RADIUS, SEPARATION_TOLERANCE, SQUARE_WIDTH, WALL_ROOM, generate, orca, place,
    robot_goal, robot_start,
};
use ppide_scene::{MotionSpec, Scenario};

/// The seeds these tests look at (the benchmark's first reported episodes).
const SEEDS: std::ops::RangeInclusive<u64> = 1..=200;

fn params(crossing: Crossing, humans: usize, seed: u64) -> CrowdParams {
    CrowdParams {
        crossing,
        humans,
        seed,
    }
}

fn tracks(s: &Scenario) -> Vec<Vec<[f64; 3]>> {
    s.obstacles
        .iter()
        .map(|o| match &o.motion {
            Some(MotionSpec::Trajectory(t)) => t.samples.clone(),
            other => panic!("a human on {other:?}"),
        })
        .collect()
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_another_seed_another_crowd() {
    for crossing in [Crossing::Circle, Crossing::Square] {
        let a = generate(&params(crossing, 5, 7)).unwrap().to_json();
        assert_eq!(a, generate(&params(crossing, 5, 7)).unwrap().to_json());
        assert_ne!(a, generate(&params(crossing, 5, 8)).unwrap().to_json());
    }
}

#[test]
fn every_episode_validates_with_crowdnavs_settings() {
    for crossing in [Crossing::Circle, Crossing::Square] {
        for seed in 1..=20 {
            let s = generate(&params(crossing, 5, seed)).unwrap();
            let p = s.validate_dynamic().unwrap();
            assert_eq!((p.speed, p.radius), (1.0, 0.3));
            assert_eq!((p.round, p.time_limit), (0.25, 25.0));
            assert_eq!((s.start, s.goal), ([0.0, -4.0], [0.0, 4.0]));
            for t in tracks(&s) {
                assert_eq!(t.len(), orca::STEPS + 1);
                assert!(t.iter().enumerate().all(|(k, x)| x[0] == k as f64 * 0.25));
            }
        }
    }
}

#[test]
fn circle_crossing_humans_start_near_the_circle_and_walk_to_the_opposite_point() {
    for seed in SEEDS {
        let humans = place(Crossing::Circle, 5, seed).unwrap();
        for (i, h) in humans.iter().enumerate() {
            // Uniform noise of width v_pref on each coordinate.
            let r = h.start[0].hypot(h.start[1]);
            let slack = 0.5 * HUMAN_SPEED * std::f64::consts::SQRT_2;
            assert!((r - CIRCLE_RADIUS).abs() <= slack, "seed {seed}: r = {r}");
            assert_eq!(h.goal, [-h.start[0], -h.start[1]]);
            let min = 2.0 * HUMAN_RADIUS + DISCOMFORT_DIST;
            assert!(dist(h.start, robot_start()) >= min && dist(h.start, robot_goal()) >= min);
            for o in &humans[..i] {
                assert!(dist(h.start, o.start) >= min && dist(h.goal, o.goal) >= min);
            }
        }
    }
}

#[test]
fn square_crossing_humans_cross_from_one_side_to_the_other() {
    for seed in SEEDS {
        let humans = place(Crossing::Square, 5, seed).unwrap();
        let half = 0.5 * SQUARE_WIDTH;
        for (i, h) in humans.iter().enumerate() {
            assert!(
                h.start[0] * h.goal[0] <= 0.0,
                "seed {seed}: {h:?} stays on one side"
            );
            assert!(
                [h.start, h.goal]
                    .iter()
                    .all(|p| p[0].abs() <= half && p[1].abs() <= half)
            );
            let min = HUMAN_RADIUS + ROBOT_RADIUS + DISCOMFORT_DIST;
            assert!(dist(h.start, robot_start()) >= min && dist(h.start, robot_goal()) >= min);
            let min = 2.0 * HUMAN_RADIUS + DISCOMFORT_DIST;
            for o in &humans[..i] {
                assert!(dist(h.start, o.start) >= min && dist(h.goal, o.goal) >= min);
            }
        }
    }
}

#[test]
fn humans_keep_orcas_separation_within_the_measured_tolerance() {
    for crossing in [Crossing::Circle, Crossing::Square] {
        let (mut closest, mut below, mut pairs) = (f64::INFINITY, 0usize, 0usize);
        for seed in SEEDS {
            let t = tracks(&generate(&params(crossing, 5, seed)).unwrap());
            for (i, a) in t.iter().enumerate() {
                for b in &t[i + 1..] {
                    for (p, q) in a.iter().zip(b) {
                        let d = dist([p[1], p[2]], [q[1], q[2]]);
                        closest = closest.min(d);
                        below += usize::from(d < 2.0 * HUMAN_RADIUS);
                        pairs += 1;
                    }
                }
            }
        }
        assert!(
            closest >= 2.0 * HUMAN_RADIUS - SEPARATION_TOLERANCE,
            "{crossing}: two centres {closest} m apart"
        );
        // Overlap is the rare exception (measured: 0.022% and 0.005% of the samples).
        assert!(
            below * 1000 < pairs,
            "{crossing}: {below} of {pairs} samples overlap"
        );
    }
}

#[test]
fn humans_reach_their_goals_never_faster_than_their_preferred_speed() {
    let (mut arrived, mut all) = (0, 0);
    for seed in SEEDS {
        let humans = place(Crossing::Circle, 5, seed).unwrap();
        let s = generate(&params(Crossing::Circle, 5, seed)).unwrap();
        for (h, t) in humans.iter().zip(tracks(&s)) {
            let last = t[t.len() - 1];
            all += 1;
            arrived += usize::from(dist([last[1], last[2]], h.goal) < HUMAN_RADIUS);
            // Never faster than the preferred speed (millimetre rounding aside).
            for w in t.windows(2) {
                let step = dist([w[0][1], w[0][2]], [w[1][1], w[1][2]]);
                assert!(
                    step <= HUMAN_SPEED * 0.25 + 0.0015,
                    "seed {seed}: {step} m a round"
                );
            }
        }
    }
    assert!(
        arrived * 100 >= all * 99,
        "{arrived} of {all} humans at their goal at 25 s"
    );
}

#[test]
fn each_polygon_covers_its_humans_disc_and_the_workspace_holds_every_disc() {
    for crossing in [Crossing::Circle, Crossing::Square] {
        for seed in 1..=50 {
            let s = generate(&params(crossing, 5, seed)).unwrap();
            for (o, t) in s.obstacles.iter().zip(tracks(&s)) {
                let c = [t[0][1], t[0][2]];
                let v = &o.vertices;
                for k in 0..v.len() {
                    let (a, b) = (v[k], v[(k + 1) % v.len()]);
                    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                    // The centre's distance to the edge's line, inside (left of a ccw edge).
                    let d = (ex * (c[1] - a[1]) - ey * (c[0] - a[0])) / ex.hypot(ey);
                    assert!(
                        d >= HUMAN_RADIUS,
                        "seed {seed}: edge {k} cuts the disc ({d})"
                    );
                }
                let room = HUMAN_RADIUS + WALL_ROOM;
                assert!(t.iter().all(|p| (0..2).all(|i| {
                    p[i + 1] - room >= s.workspace.min[i] && p[i + 1] + room <= s.workspace.max[i]
                })));
            }
        }
    }
}

#[test]
fn bad_requests_are_typed_errors() {
    assert_eq!(
        "triangle".parse::<Crossing>(),
        Err(CrowdError::UnknownCrossing("triangle".into()))
    );
    assert_eq!("square".parse::<Crossing>(), Ok(Crossing::Square));
    let too_many = generate(&params(Crossing::Circle, MAX_HUMANS + 1, 1)).unwrap_err();
    assert_eq!(too_many, CrowdError::Humans(MAX_HUMANS + 1));
    assert!(too_many.to_string().starts_with("humans: "));
    // The circle holds about 30 humans 0.8 m apart: the placement gives up, it does not hang.
    let crowded = generate(&params(Crossing::Circle, MAX_HUMANS, 1)).unwrap_err();
    assert!(matches!(crowded, CrowdError::Placement { .. }), "{crowded}");
    let empty = generate(&params(Crossing::Circle, 0, 1)).unwrap();
    assert!(empty.obstacles.is_empty() && empty.validate_dynamic().is_ok());
}
