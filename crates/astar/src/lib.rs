//! The grid A* baseline the paper compares PPIDE with (Table 3).
//!
//! [`Grid::rasterize`] turns a world into an occupancy grid, conservatively: every cell an
//! obstacle touches is blocked. [`Grid::astar`] finds the grid-optimal 8-connected path (no
//! corner cutting: a diagonal step needs both orthogonal neighbours free) with the octile
//! heuristic. [`GridAstar`] wraps both behind `ppide_search::Planner`.
//!
//! ```
//! use ppide_geometry::{DVec2, Obstacle, Segment, Workspace, World};
//! use ppide_search::Planner;
//! use ppide_astar::GridAstar;
//!
//! let ws = Workspace::new(DVec2::ZERO, DVec2::splat(100.0)).unwrap();
//! let wall = Segment::new(DVec2::new(40.0, 20.0), DVec2::new(40.0, 60.0)).unwrap();
//! let world = World::new(ws, vec![Obstacle::Segment(wall)]);
//! let plan = GridAstar::default().plan(&world, DVec2::new(5.0, 50.0), DVec2::new(95.0, 50.0)).unwrap();
//! assert!(plan.length() > 90.0);
//! ```
//!
//! The first and last legs (from the start point to its cell's neighbour centre, and into the
//! goal) are not checked against the obstacles: a grid cannot represent positions finer than a
//! cell. The interior of the path never touches an obstacle, because it runs between centres
//! of free cells.

use ppide_geometry::{DVec2, Obstacle, World};
use ppide_search::{OpenEntry, Plan, PlanError, Planner, check_endpoints, shortcut, verified};
use std::collections::BinaryHeap;

/// The default number of cells along the workspace's longer side.
pub const DEFAULT_CELLS: f64 = 200.0;
/// The most cells a grid may have (1024 × 1024): A* and the rasterisation use memory and time
/// in proportion, about 40 bytes a cell. `--cell 0.1` on a 100 m workspace is exactly at it.
pub const MAX_GRID_CELLS: usize = 1 << 20;
/// How many path vertices [`GridAstar`] may skip at each end to join the exact start and goal
/// to the cell path validly (at most (2 · 8 + 1)² exact path checks, and only when the direct
/// joins fail).
pub const MAX_END_SKIP: usize = 8;
/// Relative widening of each edge's clipped extent when marking cells, so that rounding in the
/// clip can only block more cells, never fewer.
const CLIP_SLACK: f64 = 1e-9;

/// An occupancy grid over the workspace.
#[derive(Debug, Clone)]
pub struct Grid {
    origin: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    blocked: Vec<bool>,
}

impl Grid {
    /// An empty grid of `nx` × `ny` cells of side `cell` from `origin`.
    pub fn new(origin: DVec2, cell: f64, nx: usize, ny: usize) -> Grid {
        Grid {
            origin,
            cell,
            nx,
            ny,
            blocked: vec![false; nx * ny],
        }
    }

    /// Cells along x and y.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Whether cell (i, j) is blocked.
    pub fn is_blocked(&self, i: usize, j: usize) -> bool {
        self.blocked[j * self.nx + i]
    }

    /// Blocks or frees cell (i, j).
    pub(crate) fn set(&mut self, i: usize, j: usize, blocked: bool) {
        self.blocked[j * self.nx + i] = blocked;
    }

    /// The cell holding point p (clamped to the grid).
    pub fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let f = (p - self.origin) / self.cell;
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        (clamp(f.x, self.nx), clamp(f.y, self.ny))
    }

    /// The centre of cell (i, j).
    pub fn center(&self, i: usize, j: usize) -> DVec2 {
        self.origin + DVec2::new(i as f64 + 0.5, j as f64 + 0.5) * self.cell
    }

    /// The grid of a world with cells of side `cell`; every cell an obstacle touches is
    /// blocked. Refused when it would have more than [`MAX_GRID_CELLS`] cells (or `cell` is not
    /// a positive number).
    pub fn rasterize(world: &World, cell: f64) -> Result<Grid, PlanError> {
        let needed = cells_needed(world, cell);
        if !(cell.is_finite() && cell > 0.0) || needed > MAX_GRID_CELLS {
            return Err(PlanError::TooLarge {
                needed,
                limit: MAX_GRID_CELLS,
            });
        }
        let ws = world.workspace();
        let ext = ws.max() - ws.min();
        let nx = ((ext.x / cell).ceil() as usize).max(1);
        let ny = ((ext.y / cell).ceil() as usize).max(1);
        let mut g = Grid::new(ws.min(), cell, nx, ny);
        for o in world.obstacles() {
            for (a, b) in o.edges() {
                g.mark_segment(a, b);
            }
            if let Obstacle::Polygon(poly) = o {
                g.fill_interior(poly.vertices());
            }
        }
        // Whole cells overhang the workspace when a side is not a multiple of the cell; the
        // last row or column's centres may then lie outside it, where the robot may not go.
        for j in 0..ny {
            for i in 0..nx {
                if !ws.contains(g.center(i, j)) {
                    g.set(i, j, true);
                }
            }
        }
        Ok(g)
    }

    /// Blocks every cell the closed segment ab touches, row by row.
    fn mark_segment(&mut self, a: DVec2, b: DVec2) {
        let c = self.cell;
        let (ylo, yhi) = (a.y.min(b.y), a.y.max(b.y));
        let j0 = ((ylo - self.origin.y) / c).floor() as i64;
        let j1 = ((yhi - self.origin.y) / c).floor() as i64;
        for j in j0.max(0)..=j1.min(self.ny as i64 - 1) {
            let (s0, s1) = (
                self.origin.y + j as f64 * c,
                self.origin.y + (j + 1) as f64 * c,
            );
            // The part of ab inside the closed strip s0 <= y <= s1.
            let (xa, xb) = if a.y == b.y {
                (a.x.min(b.x), a.x.max(b.x))
            } else {
                let t = |y: f64| ((y - a.y) / (b.y - a.y)).clamp(0.0, 1.0);
                let (t0, t1) = (t(s0), t(s1));
                let (x0, x1) = (a.x + (b.x - a.x) * t0, a.x + (b.x - a.x) * t1);
                (x0.min(x1), x0.max(x1))
            };
            let slack = CLIP_SLACK * (1.0 + xa.abs().max(xb.abs()));
            let i0 = ((xa - slack - self.origin.x) / c).floor() as i64;
            let i1 = ((xb + slack - self.origin.x) / c).floor() as i64;
            for i in i0.max(0)..=i1.min(self.nx as i64 - 1) {
                self.set(i as usize, j as usize, true);
            }
        }
    }

    /// Blocks cells whose centre is inside the polygon (the boundary cells are already
    /// blocked by its edges).
    fn fill_interior(&mut self, poly: &[DVec2]) {
        let c = self.cell;
        let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in poly {
            ylo = ylo.min(v.y);
            yhi = yhi.max(v.y);
        }
        let j0 = ((ylo - self.origin.y) / c - 0.5).ceil().max(0.0) as usize;
        let mut xs = Vec::new();
        for j in j0..self.ny {
            let y = self.origin.y + (j as f64 + 0.5) * c;
            if y > yhi {
                break;
            }
            xs.clear();
            for k in 0..poly.len() {
                let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
                if (a.y > y) != (b.y > y) {
                    xs.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
                }
            }
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                let i0 = ((pair[0] - self.origin.x) / c - 0.5).ceil().max(0.0) as usize;
                let i1 = ((pair[1] - self.origin.x) / c - 0.5).floor();
                if i1 < 0.0 {
                    continue;
                }
                for i in i0..=(i1 as usize).min(self.nx - 1) {
                    self.set(i, j, true);
                }
            }
        }
    }

    /// The grid-optimal path of cells from `start` to `goal` (8-connected, no corner cutting,
    /// step costs 1 and √2 cells), by A* with the octile heuristic. The start and goal cells
    /// count as free even when blocked: the robot is there.
    pub fn astar(
        &self,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Option<Vec<(usize, usize)>> {
        let n = self.nx * self.ny;
        let idx = |(i, j): (usize, usize)| j * self.nx + i;
        let free = |i: usize, j: usize| !self.is_blocked(i, j) || (i, j) == start || (i, j) == goal;
        let h = |(i, j): (usize, usize)| {
            let dx = i.abs_diff(goal.0) as f64;
            let dy = j.abs_diff(goal.1) as f64;
            dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)
        };
        let mut g = vec![f64::INFINITY; n];
        let mut parent = vec![u32::MAX; n];
        let mut heap = BinaryHeap::new();
        g[idx(start)] = 0.0;
        // The entry carries its g, so that a superseded one is recognised.
        heap.push(OpenEntry {
            f: h(start),
            node: idx(start),
            extra: 0.0,
        });
        while let Some(OpenEntry {
            node: cell,
            extra: gc,
            ..
        }) = heap.pop()
        {
            if gc > g[cell] {
                continue;
            }
            let (i, j) = (cell % self.nx, cell / self.nx);
            if (i, j) == goal {
                let mut path = vec![(i, j)];
                let mut k = cell;
                while parent[k] != u32::MAX {
                    k = parent[k] as usize;
                    path.push((k % self.nx, k / self.nx));
                }
                path.reverse();
                return Some(path);
            }
            for (di, dj) in NEIGHBOURS {
                let (ni, nj) = (i as i64 + di, j as i64 + dj);
                if ni < 0 || nj < 0 || ni >= self.nx as i64 || nj >= self.ny as i64 {
                    continue;
                }
                let (ni, nj) = (ni as usize, nj as usize);
                if !free(ni, nj) {
                    continue;
                }
                let diagonal = di != 0 && dj != 0;
                if diagonal && (!free(ni, j) || !free(i, nj)) {
                    continue;
                }
                let step = if diagonal {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                let k = nj * self.nx + ni;
                let cand = gc + step;
                if cand < g[k] {
                    g[k] = cand;
                    parent[k] = cell as u32;
                    heap.push(OpenEntry {
                        f: cand + h((ni, nj)),
                        node: k,
                        extra: cand,
                    });
                }
            }
        }
        None
    }
}

/// The 8 neighbour offsets.
pub(crate) const NEIGHBOURS: [(i64, i64); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

/// Grid A* as a static planner.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GridAstar {
    /// Cell side in metres; `None`: the workspace's longer side / [`DEFAULT_CELLS`].
    pub cell: Option<f64>,
    /// Shortcut the cell path with reach afterwards.
    pub shortcut: bool,
}

impl GridAstar {
    /// The cell side used for a world.
    pub fn cell_for(&self, world: &World) -> f64 {
        self.cell.unwrap_or_else(|| {
            let ext = world.workspace().max() - world.workspace().min();
            ext.x.max(ext.y) / DEFAULT_CELLS
        })
    }
}

impl Planner for GridAstar {
    fn name(&self) -> &'static str {
        if self.shortcut {
            "astar+shortcut"
        } else {
            "astar"
        }
    }

    fn plan(&self, world: &World, start: DVec2, goal: DVec2) -> Result<Plan, PlanError> {
        check_endpoints(world, start, goal)?;
        let grid = Grid::rasterize(world, self.cell_for(world))?;
        let cells = grid
            .astar(grid.cell_of(start), grid.cell_of(goal))
            .ok_or(PlanError::NoPath)?;
        let mut path = vec![start];
        // Interior cells only: the start and goal cells are represented by the points.
        for &(i, j) in cells.get(1..cells.len() - 1).unwrap_or(&[]) {
            path.push(grid.center(i, j));
        }
        path.push(goal);
        path.dedup();
        let mut path = valid_ends(world, drop_collinear(path))?;
        if self.shortcut {
            path = shortcut(world, path);
        }
        verified(world, start, goal, Plan::new(path))
    }
}

/// The number of cells a grid of side `cell` over the world's workspace has (saturating).
pub fn cells_needed(world: &World, cell: f64) -> usize {
    let ext = world.workspace().max() - world.workspace().min();
    let side = |e: f64| -> usize {
        let n = (e / cell).ceil();
        if n.is_finite() && n < u32::MAX as f64 {
            (n as usize).max(1)
        } else {
            usize::MAX
        }
    };
    side(ext.x).saturating_mul(side(ext.y))
}

/// Keeps the turns of a run of cell centres: collinear runs carry no information.
fn drop_collinear(path: Vec<DVec2>) -> Vec<DVec2> {
    let mut slim = vec![path[0]];
    for k in 1..path.len() {
        if k + 1 < path.len() {
            let (a, b, c) = (slim[slim.len() - 1], path[k], path[k + 1]);
            if (b - a).perp_dot(c - b) == 0.0 && (b - a).dot(c - b) > 0.0 {
                continue;
            }
        }
        slim.push(path[k]);
    }
    slim
}

/// The cell path's first and last legs join the exact start and goal to cell centres and are
/// not represented in the grid, so they can clip an obstacle in the start or goal cell. If the
/// path fails the exact check, this skips ahead along the path from the start, and back from
/// the goal, to the nearest joins that pass it; if none does, the grid has no valid path here.
fn valid_ends(world: &World, path: Vec<DVec2>) -> Result<Vec<DVec2>, PlanError> {
    let Some(mut defect) = world.path_defect(&path) else {
        return Ok(path);
    };
    let interior = path.len() - 2;
    let most = interior.min(MAX_END_SKIP);
    // Fewest skipped vertices first, so the result stays close to the grid path.
    for total in 1..=2 * most {
        for front in total.saturating_sub(most)..=total.min(most) {
            let back = total - front;
            if front + back > interior {
                continue;
            }
            let mut cand = Vec::with_capacity(interior + 2 - total);
            cand.push(path[0]);
            cand.extend_from_slice(&path[1 + front..path.len() - 1 - back]);
            cand.push(path[path.len() - 1]);
            match world.path_defect(&cand) {
                None => return Ok(cand),
                Some(d) => defect = d,
            }
        }
    }
    Err(PlanError::InvalidPath(defect))
}

#[cfg(test)]
mod tests;
