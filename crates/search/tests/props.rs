//! Property tests of the planners. `cargo test` runs a modest number of cases;
//! `cargo xtask proptest` runs many more (it sets PROPTEST_CASES).

use ppide_geometry::{DVec2, World};
use ppide_scene::strategy::{config, continuous_point, continuous_world, grid_point, grid_world};
use ppide_search::{PaperSearch, PlanError, Planner, Visgraph};
use proptest::prelude::*;

/// Slack for comparing path lengths summed in floating point (lengths are at most ~100).
const LENGTH_SLACK: f64 = 1e-9;

fn check_planners(w: &World, p: DVec2, q: DVec2) -> Result<(), TestCaseError> {
    let best = Visgraph.plan(w, p, q);
    for planner in [
        &Visgraph as &dyn Planner,
        &PaperSearch { smooth: false },
        &PaperSearch { smooth: true },
    ] {
        let got = planner.plan(w, p, q);
        prop_assert_eq!(
            &got,
            &planner.plan(w, p, q),
            "{} is not deterministic",
            planner.name()
        );
        match (&best, got) {
            (Err(PlanError::NoPath), Err(PlanError::NoPath)) => {}
            (Ok(best), Ok(plan)) => {
                prop_assert_eq!(plan.path.first(), Some(&p));
                prop_assert_eq!(plan.path.last(), Some(&q));
                prop_assert_eq!(
                    w.path_defect(&plan.path),
                    None,
                    "{}: {:?}",
                    planner.name(),
                    plan.path
                );
                prop_assert!(
                    plan.length() + LENGTH_SLACK >= best.length(),
                    "{} beats the optimum",
                    planner.name()
                );
                prop_assert!(best.length() + LENGTH_SLACK >= p.distance(q));
                prop_assert!(
                    !plan.self_check_failed,
                    "{}'s own path failed its exact check: {:?}",
                    planner.name(),
                    plan
                );
            }
            (b, g) => prop_assert!(
                false,
                "{}: optimum says {:?}, planner says {:?}",
                planner.name(),
                b.is_ok(),
                g.is_ok()
            ),
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn planners_are_valid_and_never_beat_the_optimum_on_grid_worlds(
        w in grid_world(6), p in grid_point(), q in grid_point()
    ) {
        prop_assume!(w.point_is_free(p) && w.point_is_free(q));
        check_planners(&w, p, q)?;
    }

    #[test]
    fn planners_are_valid_and_never_beat_the_optimum_on_continuous_worlds(
        w in continuous_world(8), p in continuous_point(), q in continuous_point()
    ) {
        prop_assume!(w.point_is_free(p) && w.point_is_free(q));
        check_planners(&w, p, q)?;
    }
}

/// The optimum equals the one before the performance work (`reference`, on a world without the
/// spatial index) in length, and the prepared query equals the one-shot plan.
fn check_optimum(w: &World, p: DVec2, q: DVec2) -> Result<(), TestCaseError> {
    let plan = Visgraph.plan(w, p, q);
    let old = World::new_unindexed(*w.workspace(), w.obstacles().to_vec());
    let reference = ppide_search::reference::shortest_path(&old, p, q);
    match (&plan, &reference) {
        (Ok(plan), Some(r)) => {
            let (a, b) = (plan.length(), ppide_geometry::path_length(r));
            prop_assert!(
                (a - b).abs() <= LENGTH_SLACK * b.max(1.0),
                "new {} {:?} != old {} {:?}",
                a,
                plan.path,
                b,
                r
            );
            prop_assert_eq!(w.path_defect(&plan.path), None);
        }
        (Err(PlanError::NoPath), None) => {}
        (n, o) => prop_assert!(false, "new says {:?}, old says {:?}", n, o),
    }
    prop_assert_eq!(Visgraph::prepare(w).query(p, q), plan.clone());
    // Small worlds have no spatial index; the planners must not care.
    let indexed = World::new_indexed(*w.workspace(), w.obstacles().to_vec());
    prop_assert_eq!(Visgraph.plan(&indexed, p, q), plan);
    Ok(())
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn the_optimum_is_unchanged_on_grid_worlds(
        w in grid_world(8), p in grid_point(), q in grid_point()
    ) {
        prop_assume!(w.point_is_free(p) && w.point_is_free(q));
        check_optimum(&w, p, q)?;
    }

    #[test]
    fn the_optimum_is_unchanged_on_continuous_worlds(
        w in continuous_world(30), p in continuous_point(), q in continuous_point()
    ) {
        prop_assume!(w.point_is_free(p) && w.point_is_free(q));
        check_optimum(&w, p, q)?;
    }
}

/// Random generated scenes (`ppide gen`: segments and polygons, 20 to 60 obstacles) and random
/// start/goal pairs in them: one prepared graph answers every query as the one-shot plan does.
fn check_prepared_on_generated(
    seed: u64,
    obstacles: usize,
    ends: &[(f64, f64)],
) -> Result<(), TestCaseError> {
    let s = ppide_scene::generate(&ppide_scene::GenParams::new(obstacles, 4 * obstacles, seed));
    let Ok(p) = s.map(|s| s.validate().expect("generated scenes validate")) else {
        return Ok(());
    };
    let prepared = Visgraph::prepare(&p.world);
    let points: Vec<DVec2> = ends
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .filter(|&x| p.world.point_is_free(x))
        .collect();
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        prop_assert_eq!(
            prepared.query(a, b),
            Visgraph.plan(&p.world, a, b),
            "{:?} -> {:?}",
            a,
            b
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(16))]

    #[test]
    fn prepared_queries_equal_one_shot_plans_on_generated_scenes(
        seed in 0u64..1_000_000,
        obstacles in 20usize..=60,
        ends in proptest::collection::vec((0.0f64..=100.0, 0.0f64..=100.0), 2..8),
    ) {
        check_prepared_on_generated(seed, obstacles, &ends)?;
    }
}
