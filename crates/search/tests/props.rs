//! Property tests of the planners. `cargo test` runs a modest number of cases;
//! `cargo xtask proptest` runs many more (it sets PROPTEST_CASES).

use ppide_geometry::{DVec2, World, orient};
use ppide_scene::strategy::{
    config, continuous_point, continuous_world, grid_point, grid_world, junction_world,
};
use ppide_search::{PaperSearch, PlanError, Planner, Visgraph};
use proptest::prelude::*;
use proptest::sample::Index;
use std::cmp::Ordering;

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

/// Where a path crosses an obstacle's edge, by brute force and independently of the path check:
/// a leg that properly crosses an edge, or a stretch of the path lying on an edge that arrives
/// from one strict side of it and leaves to the other while touching only the edge's interior
/// or ends that the workspace wall seals (the path cannot wind round those). Sound, not
/// complete: it never blames a path that could be pushed off into free space, and it leaves
/// the crossings that need the other obstacles at a junction to the path check.
fn wall_crossing(w: &World, path: &[DVec2]) -> Option<String> {
    let mut stops = path.to_vec();
    stops.dedup();
    let ws = w.workspace();
    let on_wall =
        |x: DVec2| x.x == ws.min().x || x.x == ws.max().x || x.y == ws.min().y || x.y == ws.max().y;
    for (a, b) in w.obstacles().iter().flat_map(|o| o.edges()) {
        let side = |x: DVec2| orient(a, b, x);
        for l in stops.windows(2) {
            let (u, v) = (l[0], l[1]);
            let strict = |o1: Ordering, o2: Ordering| o1 != Ordering::Equal && o1 == o2.reverse();
            if strict(side(u), side(v)) && strict(orient(u, v, a), orient(u, v, b)) {
                return Some(format!("leg {u} {v} crosses {a} {b}"));
            }
        }
        let on = |x: DVec2| ppide_geometry::on_segment(a, b, x);
        let sealed = |x: DVec2| (x != a && x != b) || on_wall(x);
        let mut k = 1;
        while k + 1 < stops.len() {
            if !on(stops[k]) {
                k += 1;
                continue;
            }
            let first = k;
            while k + 1 < stops.len() && on(stops[k + 1]) {
                k += 1;
            }
            let (before, after) = (side(stops[first - 1]), stops.get(k + 1).map(|&x| side(x)));
            let opposite = after.is_some_and(|o| o != Ordering::Equal && o == before.reverse());
            if opposite && stops[first..=k].iter().all(|&x| sealed(x)) {
                return Some(format!(
                    "{:?} passes through {a} {b}",
                    &stops[first - 1..=k + 1]
                ));
            }
            k += 1;
        }
    }
    None
}

/// Points where paths meet junctions: every obstacle vertex, the grid points of every edge
/// and the midpoints between them (the junction worlds lie on the integer grid).
fn junction_points(w: &World) -> Vec<DVec2> {
    let mut out = Vec::new();
    for (a, b) in w.obstacles().iter().flat_map(|o| o.edges()) {
        let d = b - a;
        let steps = gcd(d.x.abs() as u32, d.y.abs() as u32).max(1);
        for k in 0..2 * steps {
            out.push(a + d * (f64::from(k) / f64::from(2 * steps)));
        }
    }
    out.sort_by(|p, q| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)));
    out.dedup();
    out
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// A path through junctions: each step goes to a junction point, to a grid point, straight
/// back to the vertex before the last, or stays where it is.
fn junction_path(w: &World, steps: &[(u8, Index, DVec2)]) -> Vec<DVec2> {
    let points = junction_points(w);
    let mut path: Vec<DVec2> = Vec::new();
    for &(kind, pick, free) in steps {
        let n = path.len();
        let next = match kind {
            0 | 1 if !points.is_empty() => points[pick.index(points.len())],
            2 if n >= 2 => path[n - 2],
            3 if n >= 1 => path[n - 1],
            _ => free,
        };
        path.push(next);
    }
    path
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn planners_agree_and_never_cross_a_wall_in_junction_worlds(
        w in junction_world(8), p in grid_point(), q in grid_point()
    ) {
        prop_assume!(w.point_is_free(p) && w.point_is_free(q));
        check_planners(&w, p, q)?;
        for planner in [
            &Visgraph as &dyn Planner,
            &PaperSearch { smooth: false },
            &PaperSearch { smooth: true },
        ] {
            if let Ok(plan) = planner.plan(&w, p, q) {
                let crossing = wall_crossing(&w, &plan.path);
                prop_assert_eq!(crossing, None, "{}: {:?}", planner.name(), plan.path);
            }
        }
    }

    #[test]
    fn a_path_judged_valid_never_crosses_a_wall(
        w in junction_world(8),
        steps in proptest::collection::vec((0u8..5, any::<Index>(), grid_point()), 1..=7),
    ) {
        let path = junction_path(&w, &steps);
        let defect = w.path_defect(&path);
        let mut back = path.clone();
        back.reverse();
        prop_assert_eq!(defect.is_some(), w.path_defect(&back).is_some(), "reversed");
        let indexed = World::new_indexed(*w.workspace(), w.obstacles().to_vec());
        prop_assert_eq!(indexed.path_defect(&path), defect, "indexed");
        if defect.is_none() {
            prop_assert_eq!(wall_crossing(&w, &path), None, "{:?}", path);
        }
    }
}

/// The oracle itself: it sees issue #28's two crossings, and passes a path that winds round a
/// lone wall's end and one that turns back at a sealed one.
#[test]
fn the_crossing_oracle_sees_the_paths_of_issue_28() {
    use ppide_geometry::{Obstacle, Segment, Workspace};
    let v = DVec2::new;
    let seg = |a: DVec2, b: DVec2| Obstacle::Segment(Segment::new(a, b).unwrap());
    let ws = Workspace::new(v(0., 0.), v(10., 10.)).unwrap();
    let w = World::new(
        ws,
        vec![
            seg(v(4., 4.), v(3., 4.)),
            seg(v(9., 0.), v(0., 6.)),
            seg(v(3., 4.), v(0., 0.)),
        ],
    );
    let (p, q) = (v(1.5, 3.5), v(6.5, 5.));
    let (x, wall) = (v(3., 4.), v(0., 6.));
    assert!(wall_crossing(&w, &[p, x, wall, x, q]).is_some());
    assert!(wall_crossing(&w, &[p, x, x, q]).is_some());
    assert_eq!(wall_crossing(&w, &[p, x, wall, x, p]), None);
    let lone = World::new(ws, vec![seg(v(2., 5.), v(6., 5.))]);
    let round = [v(3., 4.), v(4., 5.), v(6., 5.), v(4., 5.), v(3., 6.)];
    assert_eq!(wall_crossing(&lone, &round), None);
    assert!(wall_crossing(&lone, &[v(5., 4.), v(5., 6.)]).is_some());
}
