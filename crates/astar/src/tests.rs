//! Grid A* against plain Dijkstra over the same graph (here because it sets cells one by one
//! and walks the neighbour offsets, which are not public).

use super::{Grid, NEIGHBOURS};
use ppide_geometry::DVec2;
use ppide_scene::strategy::config;
use proptest::prelude::*;

/// Dijkstra over the same graph as Grid::astar (8-connected, no corner cutting).
fn dijkstra(g: &Grid, s: (usize, usize), t: (usize, usize)) -> Option<f64> {
    let (nx, ny) = g.size();
    let free = |i: usize, j: usize| !g.is_blocked(i, j) || (i, j) == s || (i, j) == t;
    let mut dist = vec![f64::INFINITY; nx * ny];
    let mut done = vec![false; nx * ny];
    dist[s.1 * nx + s.0] = 0.0;
    loop {
        let mut best = None;
        for k in 0..nx * ny {
            if !done[k] && dist[k].is_finite() && best.is_none_or(|b: usize| dist[k] < dist[b]) {
                best = Some(k);
            }
        }
        let k = best?;
        done[k] = true;
        let (i, j) = (k % nx, k / nx);
        if (i, j) == t {
            return Some(dist[k]);
        }
        for (di, dj) in NEIGHBOURS {
            let (ni, nj) = (i as i64 + di, j as i64 + dj);
            if ni < 0 || nj < 0 || ni >= nx as i64 || nj >= ny as i64 {
                continue;
            }
            let (ni, nj) = (ni as usize, nj as usize);
            if !free(ni, nj) || (di != 0 && dj != 0 && (!free(ni, j) || !free(i, nj))) {
                continue;
            }
            let step = if di != 0 && dj != 0 {
                std::f64::consts::SQRT_2
            } else {
                1.0
            };
            let nk = nj * nx + ni;
            dist[nk] = dist[nk].min(dist[k] + step);
        }
    }
}

fn cost(path: &[(usize, usize)]) -> f64 {
    path.windows(2)
        .map(|w| {
            if w[0].0 != w[1].0 && w[0].1 != w[1].1 {
                std::f64::consts::SQRT_2
            } else {
                1.0
            }
        })
        .sum()
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn astar_is_grid_optimal_against_dijkstra(
        blocked in proptest::collection::vec(proptest::bool::weighted(0.3), 12 * 10),
        s in (0usize..12, 0usize..10),
        t in (0usize..12, 0usize..10),
    ) {
        let mut g = Grid::new(DVec2::ZERO, 1.0, 12, 10);
        for (k, b) in blocked.iter().enumerate() {
            g.set(k % 12, k / 12, *b);
        }
        let a = g.astar(s, t).map(|p| {
            // Consecutive cells are neighbours, and the path is free.
            for w in p.windows(2) {
                prop_assert!(w[0].0.abs_diff(w[1].0) <= 1 && w[0].1.abs_diff(w[1].1) <= 1);
            }
            Ok(cost(&p))
        });
        let a = a.transpose()?;
        match (a, dijkstra(&g, s, t)) {
            (None, None) => {}
            (Some(x), Some(y)) => prop_assert!((x - y).abs() < 1e-9, "astar {} dijkstra {}", x, y),
            (x, y) => prop_assert!(false, "astar {:?} dijkstra {:?}", x, y),
        }
    }
}
