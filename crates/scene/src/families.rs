//! Scene families beyond [`crate::generate`]'s, for the performance comparison of the exact
//! optimum with its peer (docs/performance.md): many small convex polygons in a large
//! workspace, and a long serpentine corridor.

use crate::generate::{ATTEMPTS, GenError, round};
use crate::model::{ObstacleSpec, Scenario, ShapeKind, WorkspaceSpec};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// `obstacles` disjoint convex polygons of 3 to 7 vertices (each inscribed in a circle of
/// radius 0.4% to 1.2% of `size`, a clear gap of 0.25% between them) in a square of side
/// `size`; the start near the left wall and the goal near the right wall, each at a random
/// height. With 1000 obstacles in a 200 m square the polygons cover about a tenth of it.
pub fn convex_field(obstacles: usize, size: f64, seed: u64) -> Result<Scenario, GenError> {
    if !(size.is_finite() && (crate::MIN_GEN_SIZE..=crate::limits::MAX_MAGNITUDE).contains(&size)) {
        return Err(GenError::BadSize);
    }
    if obstacles.saturating_mul(7) > crate::limits::MAX_VERTICES {
        return Err(GenError::TooManyVertices {
            needed: obstacles.saturating_mul(7),
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let start = [round(0.02 * size), round(rng.random_range(0.1..0.9) * size)];
    let goal = [round(0.98 * size), round(rng.random_range(0.1..0.9) * size)];
    let gap = 0.0025 * size;
    let mut discs: Vec<([f64; 2], f64)> = vec![(start, 0.01 * size), (goal, 0.01 * size)];
    let mut specs = Vec::with_capacity(obstacles);
    for _ in 0..obstacles {
        let r = size * rng.random_range(0.004..0.012);
        let centre = (0..ATTEMPTS)
            .map(|_| {
                let lo = r + gap;
                [
                    rng.random_range(lo..size - lo),
                    rng.random_range(lo..size - lo),
                ]
            })
            .find(|c| {
                discs
                    .iter()
                    .all(|(d, dr)| (c[0] - d[0]).hypot(c[1] - d[1]) > r + dr + gap)
            })
            .ok_or(GenError::Crowded)?;
        discs.push((centre, r));
        let k = rng.random_range(3..=7usize);
        // Sorted angles at least a third of the mean apart: points on a circle, convex.
        let min_gap = TAU / k as f64 / 3.0;
        let mut cuts: Vec<f64> = (0..k)
            .map(|_| rng.random_range(0.0..TAU - min_gap * k as f64))
            .collect();
        cuts.sort_by(f64::total_cmp);
        let offset = rng.random_range(0.0..TAU);
        let vertices = cuts
            .iter()
            .enumerate()
            .map(|(i, &t)| {
                let a = offset + t + min_gap * i as f64;
                [
                    round(centre[0] + r * a.cos()),
                    round(centre[1] + r * a.sin()),
                ]
            })
            .collect();
        specs.push(polygon(vertices));
    }
    finish(size, start, goal, specs)
}

/// A serpentine corridor: `walls` walls across a square of side `size`, each a rectangle
/// reaching from the bottom or (alternately) the top wall to 15% of the side from the other,
/// so that the only way from the start (bottom left) to the goal (the far end) winds through
/// every gap.
pub fn corridor(walls: usize, size: f64) -> Result<Scenario, GenError> {
    if !(size.is_finite() && (crate::MIN_GEN_SIZE..=crate::limits::MAX_MAGNITUDE).contains(&size)) {
        return Err(GenError::BadSize);
    }
    if walls == 0 || walls.saturating_mul(4) > crate::limits::MAX_VERTICES {
        return Err(GenError::TooManyVertices {
            needed: walls.saturating_mul(4),
        });
    }
    let pitch = size / (walls + 1) as f64;
    let half = pitch * 0.1;
    let specs = (1..=walls)
        .map(|i| {
            let x = pitch * i as f64;
            let (y0, y1) = if i % 2 == 1 {
                (0.0, 0.85 * size)
            } else {
                (0.15 * size, size)
            };
            let (x0, x1) = (round(x - half), round(x + half));
            let (y0, y1) = (round(y0), round(y1));
            polygon(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
        })
        .collect();
    let start = [round(pitch / 2.0), round(0.5 * size)];
    let goal = [round(size - pitch / 2.0), round(0.5 * size)];
    finish(size, start, goal, specs)
}

fn polygon(vertices: Vec<[f64; 2]>) -> ObstacleSpec {
    ObstacleSpec {
        kind: ShapeKind::Polygon,
        vertices,
        motion: None,
        present: None,
        spin_bound: None,
    }
}

fn finish(
    size: f64,
    start: [f64; 2],
    goal: [f64; 2],
    obstacles: Vec<ObstacleSpec>,
) -> Result<Scenario, GenError> {
    let scenario = Scenario {
        workspace: WorkspaceSpec {
            min: [0.0, 0.0],
            max: [size, size],
        },
        start,
        goal,
        obstacles,
        robot: None,
        round: None,
        time_limit: None,
        obstacle_speed_bound: None,
        obstacle_spin_bound: None,
    };
    scenario.validate().map_err(GenError::Invalid)?;
    Ok(scenario)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convex_fields_are_convex_disjoint_and_deterministic() {
        let s = convex_field(300, 200.0, 3).unwrap();
        assert_eq!(s.obstacles.len(), 300);
        assert!(
            s.obstacles
                .iter()
                .all(|o| (3..=7).contains(&o.vertices.len()))
        );
        assert_eq!(s.to_json(), convex_field(300, 200.0, 3).unwrap().to_json());
        let p = s.validate().unwrap();
        for o in p.world.obstacles() {
            let ppide_geometry::Obstacle::Polygon(poly) = o else {
                panic!("a segment")
            };
            let hull = ppide_geometry::convex_hull(poly.vertices().to_vec());
            assert_eq!(hull.len(), poly.vertices().len(), "not convex");
        }
        assert!(p.world.point_is_free(p.start) && p.world.point_is_free(p.goal));
    }

    #[test]
    fn the_corridor_winds_through_every_gap() {
        let p = corridor(10, 100.0).unwrap().validate().unwrap();
        assert_eq!(p.world.obstacles().len(), 10);
        assert!(!p.world.reach(p.start, p.goal));
        assert!(matches!(
            corridor(0, 100.0),
            Err(GenError::TooManyVertices { .. })
        ));
    }
}
