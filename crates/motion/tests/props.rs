//! Property tests of the clearance check. `cargo test` runs a fixed set of cases (the seed in
//! .cargo/config.toml); `cargo xtask proptest` runs many more from a fresh seed.

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, Workspace};
use ppide_motion::clearance::{Check, check};
use ppide_motion::{Motion, MovingObstacle, Trajectory};
use proptest::prelude::*;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// A spinning, drifting, sometimes accelerating and bouncing triangle or segment, with a
/// vertex up to 40 m out (the far vertex of the fuzz inputs that made the skipping worth it).
fn obstacle() -> impl Strategy<Value = MovingObstacle> {
    let point = || (-10.0f64..30.0, -10.0f64..30.0).prop_map(|(x, y)| DVec2::new(x, y));
    (
        prop::collection::vec(point(), 2..=3),
        (-2.0f64..2.0, -2.0f64..2.0),
        -1.0f64..1.0,
        prop_oneof![Just(0.0), -1.5f64..1.5],
        any::<bool>(),
    )
        .prop_filter_map("a degenerate shape", |(v, (vx, vy), acc, spin, bounce)| {
            let base = if v.len() == 2 {
                Obstacle::Segment(Segment::new(v[0], v[1]).ok()?)
            } else {
                Obstacle::Polygon(Polygon::new(v).ok()?)
            };
            let velocity = DVec2::new(vx, vy);
            let path = if acc == 0.0 {
                Trajectory::Linear { velocity }
            } else {
                Trajectory::Accelerated {
                    velocity,
                    acceleration: DVec2::new(acc, -acc / 2.0),
                }
            };
            let plain = MovingObstacle::new(base.clone(), Motion::new(path.clone()));
            let mut motion = Motion::new(path).with_spin(spin);
            if bounce {
                let ws = Workspace::new(DVec2::ZERO, DVec2::splat(20.0)).ok()?;
                motion = motion.with_bounce(&ws, plain.reach());
            }
            Some(MovingObstacle::new(base, motion))
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(256), ..ProptestConfig::default() })]

    /// With a cap, the check skips chords it can show are far. Its answer must be the one
    /// measuring every chord gives (a cap of infinity skips nothing): the same first violation,
    /// the same smallest distance below the cap, and nothing below the cap where there is none.
    #[test]
    fn skipping_far_chords_changes_no_answer(
        o in obstacle(),
        (ax, ay, bx, by) in (0.0f64..20.0, 0.0f64..20.0, 0.0f64..20.0, 0.0f64..20.0),
        (t0, dt) in (0.0f64..20.0, 0.0f64..4.0),
        need in 0.0f64..2.0,
        conservative in any::<bool>(),
        step in prop_oneof![Just(0.02), 0.005f64..0.5],
    ) {
        let (a, b) = (DVec2::new(ax, ay), DVec2::new(bx, by));
        let all = Check { need, cap: f64::INFINITY, step, conservative };
        let capped = Check { cap: need, ..all };
        let exact = check(&o, a, b, t0, t0 + dt, &all);
        let fast = check(&o, a, b, t0, t0 + dt, &capped);
        prop_assert_eq!(fast.first_below, exact.first_below);
        if exact.min < need {
            prop_assert_eq!(fast.min, exact.min);
        } else {
            prop_assert!(fast.min >= need, "{} below the cap {}", fast.min, need);
        }
        prop_assert!(fast.substeps <= exact.substeps);
    }
}

/// The case that made the skipping worth it (fuzz/reproducers/scenario/
/// timed-check-far-segment-vertex): a triangle with a vertex 57 m from its spinning centre,
/// in a 20 m workspace, far from a waiting robot most of the time.
#[test]
fn a_far_spinning_vertex_is_measured_only_when_it_comes_near() {
    let tri = Polygon::new(vec![
        DVec2::new(94.655, 4.373),
        DVec2::new(15.292, 5.822),
        DVec2::new(1.0, 8.95),
    ])
    .unwrap();
    let o = MovingObstacle::new(
        Obstacle::Polygon(tri),
        Motion::new(Trajectory::Linear {
            velocity: DVec2::new(-0.016, -1.2466),
        })
        .with_spin(0.945),
    );
    let robot = DVec2::new(1.0, 15.877);
    let need = 0.1;
    let all = Check {
        need,
        cap: f64::INFINITY,
        step: 0.02,
        conservative: true,
    };
    let exact = check(&o, robot, robot, 0.0, 4.0, &all);
    let fast = check(&o, robot, robot, 0.0, 4.0, &Check { cap: need, ..all });
    assert_eq!(fast.first_below, exact.first_below);
    // Sub-stepped at 2 cm of vertex motion, four seconds take about 10 000 chords.
    assert!(exact.substeps > 9_000, "{exact:?}");
    assert!(
        fast.substeps * 10 < exact.substeps,
        "{fast:?} against {exact:?}"
    );
}

/// The case `cargo xtask proptest --cases 100000` found (seed 20261224): a spinning segment
/// whose broad-phase bound cleared `need` while the first conservative chord, `step` below the
/// true distance, did not. The capped check must answer as the measured one does.
#[test]
fn broad_phase_clear_of_need_but_a_conservative_chord_is_not() {
    let ends = [
        DVec2::new(1.7835098136777592, 22.35738429673834),
        DVec2::new(0.0, 19.773305805785412),
    ];
    let motion = Motion::new(Trajectory::Linear {
        velocity: DVec2::new(0.6485578939126734, -1.9075886865315568),
    })
    .with_spin(0.590717358561663);
    let o = MovingObstacle::new(
        Obstacle::Segment(Segment::new(ends[0], ends[1]).unwrap()),
        motion,
    );
    let (a, b) = (
        DVec2::new(9.067831239364878, 0.0),
        DVec2::new(3.912241159573569, 14.490997756804948),
    );
    let (t0, t1) = (2.0349844278830354, 2.0349844278830354 + 0.1191815300754892);
    let all = Check {
        need: 1.0336005766067338,
        cap: f64::INFINITY,
        step: 0.4196637653931415,
        conservative: true,
    };
    let exact = check(&o, a, b, t0, t1, &all);
    let fast = check(
        &o,
        a,
        b,
        t0,
        t1,
        &Check {
            cap: all.need,
            ..all
        },
    );
    assert_eq!(exact.first_below, Some(t0));
    assert_eq!(fast.first_below, exact.first_below);
    assert_eq!(fast.min, exact.min);
}
