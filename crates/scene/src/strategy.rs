//! proptest strategies for random worlds (feature `proptest`).
//!
//! [`grid_world`] puts every coordinate on a small integer grid, so touching obstacles, shared
//! vertices, collinear edges and vertex grazes are common: the cases exact predicates exist for.
//! [`junction_world`] makes those coincidences the rule: walls that share ends, end on each
//! other's interiors, on polygon edges and on the workspace wall. [`continuous_world`] uses
//! arbitrary real coordinates, where such coincidences have probability zero, for comparison
//! with sampling oracles.

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, Workspace, World};
use proptest::prelude::*;

/// Side of the square workspace of the generated worlds.
pub const SIDE: f64 = 10.0;

fn build(raw: Vec<Vec<(f64, f64)>>) -> World {
    let obstacles = raw
        .into_iter()
        .filter_map(|pts| {
            let pts: Vec<DVec2> = pts.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
            if pts.len() == 2 {
                Segment::new(pts[0], pts[1]).ok().map(Obstacle::Segment)
            } else {
                Polygon::new(pts).ok().map(Obstacle::Polygon)
            }
        })
        .collect();
    World::new(
        Workspace::new(DVec2::ZERO, DVec2::splat(SIDE)).expect("valid workspace"),
        obstacles,
    )
}

/// One to `max_obstacles` segments and 3-5-gons with integer coordinates in [0, 10]
/// (invalid polygons are dropped, so a world may have fewer).
pub fn grid_world(max_obstacles: usize) -> impl Strategy<Value = World> {
    let coord = (0i32..=10).prop_map(f64::from);
    let pt = (coord.clone(), coord);
    proptest::collection::vec(
        proptest::collection::vec(pt, 2..=5),
        1..=max_obstacles.max(1),
    )
    .prop_map(build)
}

/// One piece of a [`junction_world`]: where it is anchored and where it goes.
type Piece = (prop::sample::Index, prop::sample::Index, (i32, i32), u8);

/// Worlds built around junctions on purpose, on the integer grid of [0, 10]: each of one to
/// `max_pieces` pieces starts at a lattice point of the pieces before it (an end, a corner, or
/// a grid point of an edge's interior) and is a wall to another such point, a wall to any grid
/// point, or a right triangle with a corner there. So walls share ends, end on each other's
/// interiors, on polygon edges and on the workspace wall, and enclose regions.
pub fn junction_world(max_pieces: usize) -> impl Strategy<Value = World> {
    let coord = || 0i32..=10;
    let piece = (
        any::<prop::sample::Index>(),
        any::<prop::sample::Index>(),
        (coord(), coord()),
        0u8..4,
    );
    (
        (coord(), coord()),
        proptest::collection::vec(piece, 1..=max_pieces.max(1)),
    )
        .prop_map(|(first, pieces)| build(junction_shapes(first, &pieces)))
}

/// The shapes of a [`junction_world`] whose first anchor is `first`.
fn junction_shapes(first: (i32, i32), pieces: &[Piece]) -> Vec<Vec<(f64, f64)>> {
    let mut lattice = vec![first];
    let mut shapes = Vec::new();
    for (anchor, other, free, kind) in pieces {
        let a = lattice[anchor.index(lattice.len())];
        let shape = match kind {
            0 => vec![a, lattice[other.index(lattice.len())]],
            1 | 2 => vec![a, *free],
            _ => vec![a, *free, (free.0, a.1)],
        };
        for (k, &p) in shape.iter().enumerate() {
            lattice.extend(lattice_points(p, shape[(k + 1) % shape.len()]));
        }
        let to_f64 = |&(x, y): &(i32, i32)| (f64::from(x), f64::from(y));
        shapes.push(shape.iter().map(to_f64).collect());
    }
    shapes
}

/// The grid points of the segment ab, a included, b excluded (none when a = b).
fn lattice_points(a: (i32, i32), b: (i32, i32)) -> impl Iterator<Item = (i32, i32)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let steps = gcd(dx.abs(), dy.abs());
    let (sx, sy) = if steps == 0 {
        (0, 0)
    } else {
        (dx / steps, dy / steps)
    };
    (0..steps).map(move |k| (a.0 + k * sx, a.1 + k * sy))
}

fn gcd(a: i32, b: i32) -> i32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// A point on the half-integer grid of [0, 10]: on vertices, edges and in between.
pub fn grid_point() -> impl Strategy<Value = DVec2> {
    ((0i32..=20), (0i32..=20)).prop_map(|(x, y)| DVec2::new(f64::from(x) / 2.0, f64::from(y) / 2.0))
}

/// Up to `max_obstacles` segments and star-shaped polygons with real coordinates.
pub fn continuous_world(max_obstacles: usize) -> impl Strategy<Value = World> {
    let shape = (
        0.5f64..9.5,
        0.5f64..9.5,
        0.3f64..2.5,
        2usize..=6,
        proptest::collection::vec((0.0f64..1.0, 0.3f64..1.0), 6),
    )
        .prop_map(|(cx, cy, r, k, draws)| {
            let mut ang: Vec<f64> = draws[..k]
                .iter()
                .map(|d| d.0 * std::f64::consts::TAU)
                .collect();
            ang.sort_by(f64::total_cmp);
            ang.iter()
                .zip(&draws)
                .map(|(a, d)| (cx + r * d.1 * a.cos(), cy + r * d.1 * a.sin()))
                .collect::<Vec<_>>()
        });
    proptest::collection::vec(shape, 0..=max_obstacles).prop_map(build)
}

/// A point anywhere in the workspace.
pub fn continuous_point() -> impl Strategy<Value = DVec2> {
    (0.0f64..=SIDE, 0.0f64..=SIDE).prop_map(|(x, y)| DVec2::new(x, y))
}

/// The number of proptest cases: `PROPTEST_CASES` if set (as `cargo xtask proptest` does),
/// else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// A proptest configuration with [`cases`] cases whose failing seeds are kept in a
/// `*.proptest-regressions` file beside the test source, to be committed.
pub fn config(default_cases: u32) -> ProptestConfig {
    let cases = cases(default_cases);
    ProptestConfig {
        cases,
        // Random endpoints land inside obstacles often; allow for that in large runs.
        max_global_rejects: cases.saturating_mul(4).max(1024),
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
        )),
        ..ProptestConfig::default()
    }
}
