//! Property tests of reach. `cargo test` runs a modest number of cases; `cargo xtask proptest`
//! runs many more (it sets PROPTEST_CASES).

use ppide_geometry::{DVec2, Obstacle, World};
use ppide_scene::strategy::{config, continuous_point, continuous_world, grid_point, grid_world};
use proptest::prelude::*;

/// Closer than this to a vertex or an edge, the sampling oracle cannot tell grazing from
/// entering, so such cases are skipped (the exact cases are covered by the grid tests).
const ORACLE_MARGIN: f64 = 1e-3;
/// Samples along pq for the oracle.
const ORACLE_SAMPLES: usize = 20_000;

fn dist_point_segment(x: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let t = ((x - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
    x.distance(a + d * t)
}

/// Crossing-number point-in-polygon in plain floating point: an independent implementation.
fn inside_float(poly: &[DVec2], x: DVec2) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > x.y) != (b.y > x.y) {
            let xi = a.x + (x.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if x.x < xi {
                inside = !inside;
            }
        }
    }
    inside
}

/// Dense sampling along pq; `None` when pq comes too close to a boundary to judge.
fn oracle(world: &World, p: DVec2, q: DVec2) -> Option<bool> {
    for o in world.obstacles() {
        for &v in o.vertices() {
            if dist_point_segment(v, p, q) < ORACLE_MARGIN {
                return None;
            }
        }
        for (a, b) in o.edges() {
            if dist_point_segment(p, a, b) < ORACLE_MARGIN
                || dist_point_segment(q, a, b) < ORACLE_MARGIN
            {
                return None;
            }
        }
    }
    let c = |u: DVec2, v: DVec2, w: DVec2| (v - u).perp_dot(w - u);
    let crosses =
        |a: DVec2, b: DVec2| c(p, q, a) * c(p, q, b) < 0.0 && c(a, b, p) * c(a, b, q) < 0.0;
    for o in world.obstacles() {
        // Crossing any edge away from its ends blocks (a thin sliver may hide between samples).
        if o.edges().any(|(a, b)| crosses(a, b)) {
            return Some(false);
        }
        match o {
            Obstacle::Segment(_) => {}
            Obstacle::Polygon(poly) => {
                for k in 0..=ORACLE_SAMPLES {
                    let x = p.lerp(q, k as f64 / ORACLE_SAMPLES as f64);
                    if inside_float(poly.vertices(), x) {
                        return Some(false);
                    }
                }
            }
        }
    }
    Some(true)
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn reach_is_symmetric_on_grid_worlds(w in grid_world(6), p in grid_point(), q in grid_point()) {
        prop_assert_eq!(w.reach(p, q), w.reach(q, p));
    }

    #[test]
    fn reach_from_obstacle_vertices_is_symmetric(w in grid_world(6), i in 0usize..40, j in 0usize..40) {
        let vs: Vec<DVec2> = w.obstacles().iter().flat_map(|o| o.vertices().to_vec()).collect();
        prop_assume!(!vs.is_empty());
        let (p, q) = (vs[i % vs.len()], vs[j % vs.len()]);
        prop_assert_eq!(w.reach(p, q), w.reach(q, p));
    }

    #[test]
    fn reach_agrees_with_a_sampling_oracle(w in continuous_world(6), p in continuous_point(), q in continuous_point()) {
        prop_assume!(w.point_is_free(p) && w.point_is_free(q));
        if let Some(expected) = oracle(&w, p, q) {
            prop_assert_eq!(w.reach(p, q), expected, "p={} q={}", p, q);
        }
    }

    #[test]
    fn reach_never_enters_a_polygon_on_grid_worlds(w in grid_world(6), p in grid_point(), q in grid_point()) {
        // Whatever the coincidences, a reachable segment has no sample strictly inside a polygon.
        // Samples are rounded, so only those clear of every boundary are judged.
        if w.reach(p, q) {
            for k in 0..=200 {
                let x = p + (q - p) * (k as f64 / 200.0);
                let near_boundary = w.obstacles().iter().any(|o| {
                    o.edges().any(|(a, b)| dist_point_segment(x, a, b) < 1e-9)
                });
                prop_assert!(near_boundary || w.point_is_free(x), "sample {} of {}-{} is inside", x, p, q);
            }
        }
    }
}

/// The sampling oracle of the configuration space: the independent float point-in-polygon and
/// point-to-edge distance above, not the crate's own.
fn distance_float(o: &Obstacle, x: DVec2) -> f64 {
    let v = o.vertices();
    let edges = if v.len() == 2 { 1 } else { v.len() };
    let d = (0..edges)
        .map(|i| dist_point_segment(x, v[i], v[(i + 1) % v.len()]))
        .fold(f64::INFINITY, f64::min);
    if v.len() > 2 && inside_float(v, x) {
        0.0
    } else {
        d
    }
}

fn covered_float(pieces: &[Obstacle], x: DVec2) -> bool {
    pieces
        .iter()
        .any(|p| p.vertices().len() > 2 && inside_float(p.vertices(), x))
}

/// The same world without the spatial index (every query scans every obstacle).
fn unindexed(w: &World) -> World {
    World::new_unindexed(*w.workspace(), w.obstacles().to_vec())
}

/// Every query of an indexed world answers as the unindexed one does.
fn same_answers(w: &World, pts: &[DVec2]) -> Result<(), TestCaseError> {
    let u = unindexed(w);
    let w = &World::new_indexed(*w.workspace(), w.obstacles().to_vec());
    for &p in pts {
        prop_assert_eq!(
            w.point_is_free(p),
            u.point_is_free(p),
            "point_is_free {}",
            p
        );
        prop_assert_eq!(w.obstacle_containing(p), u.obstacle_containing(p));
        prop_assert_eq!(
            format!("{:?}", w.junction(p)),
            format!("{:?}", u.junction(p))
        );
        for &q in pts {
            prop_assert_eq!(w.reach(p, q), u.reach(p, q), "reach {} {}", p, q);
            prop_assert_eq!(
                w.leg_profile(p, q),
                u.leg_profile(p, q),
                "profile {} {}",
                p,
                q
            );
        }
    }
    prop_assert_eq!(w.path_defect(pts), u.path_defect(pts));
    Ok(())
}

proptest! {
    #![proptest_config(config(64))]

    /// Every point within δ of an obstacle is inside its grown shape, and no point of the
    /// grown shape is farther than the documented excess.
    #[test]
    fn inflation_covers_every_point_within_delta_and_little_more(
        world in grid_world(4),
        delta in 0.05f64..8.0,
        samples in proptest::collection::vec(continuous_point(), 200),
    ) {
        let sides = ppide_geometry::sides_for(delta) as f64;
        let excess = 1.0 / (std::f64::consts::PI / sides).cos();
        // The documented bound: within INFLATE_TOLERANCE, except where the most sides still
        // leave more (past about 2 m), and there no more than those sides leave.
        let most = ppide_geometry::INFLATE_SIDES.1 as f64;
        let capped = delta * (1.0 / (std::f64::consts::PI / most).cos() - 1.0);
        let bound = ppide_geometry::INFLATE_TOLERANCE.max(capped);
        prop_assert!(delta * (excess - 1.0) <= bound * 1.000001, "δ = {delta}, {sides} sides");
        for o in world.obstacles() {
            let grown = ppide_geometry::inflate(o, delta);
            for &x in &samples {
                let d = distance_float(o, x);
                // A hair of slack on both sides for the float oracle itself.
                if d < delta * (1.0 - 1e-9) {
                    prop_assert!(covered_float(&grown, x), "{x} at {d} from {o:?}, δ = {delta}");
                }
                if covered_float(&grown, x) {
                    prop_assert!(d <= delta * excess * (1.0 + 1e-6), "{x} at {d}, δ = {delta}");
                }
            }
        }
    }

    #[test]
    fn the_index_changes_no_answer_on_grid_worlds(
        w in grid_world(8),
        pts in proptest::collection::vec(grid_point(), 1..6),
        picks in proptest::collection::vec(0usize..60, 0..5),
    ) {
        let vs: Vec<DVec2> = w.obstacles().iter().flat_map(|o| o.vertices().to_vec()).collect();
        let mut all = pts;
        all.extend(picks.iter().filter(|_| !vs.is_empty()).map(|&k| vs[k % vs.len()]));
        same_answers(&w, &all)?;
    }

    #[test]
    fn the_index_changes_no_answer_on_continuous_worlds(
        w in continuous_world(30),
        pts in proptest::collection::vec(continuous_point(), 1..5),
        picks in proptest::collection::vec(0usize..200, 0..5),
    ) {
        let vs: Vec<DVec2> = w.obstacles().iter().flat_map(|o| o.vertices().to_vec()).collect();
        let mut all = pts;
        all.extend(picks.iter().filter(|_| !vs.is_empty()).map(|&k| vs[k % vs.len()]));
        same_answers(&w, &all)?;
    }
}
