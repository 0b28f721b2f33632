//! The node grid: node ids by workspace cell, for visiting only the nodes a bounded search
//! (or an occlusion sweep) can use.

use super::{MARGIN, Node};
use ppide_geometry::{DVec2, World};

/// A uniform grid of node ids over the workspace (compressed rows), for visiting only the
/// nodes a bounded search can use.
pub(super) struct NodeCells {
    origin: DVec2,
    cell: DVec2,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    ids: Vec<u32>,
}

/// Nodes per cell, on average: small enough that a thin ellipse visits few nodes outside it,
/// large enough that the cell loop costs little beside the node tests.
const NODES_PER_CELL: f64 = 4.0;

impl NodeCells {
    pub(super) fn new(world: &World, nodes: &[Node]) -> NodeCells {
        let (lo, hi) = (world.workspace().min(), world.workspace().max());
        let size = hi - lo;
        let cells = (nodes.len() as f64 / NODES_PER_CELL).max(1.0);
        let nx = ((cells * size.x / size.y).sqrt().round() as usize).clamp(1, 256);
        let ny = ((cells / nx as f64).round() as usize).clamp(1, 256);
        let cell = DVec2::new(size.x / nx as f64, size.y / ny as f64);
        let mut g = NodeCells {
            origin: lo,
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            ids: vec![0; nodes.len()],
        };
        let at: Vec<usize> = nodes.iter().map(|n| g.cell_of(n.pos)).collect();
        for &c in &at {
            g.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        for (id, &c) in at.iter().enumerate() {
            g.ids[fill[c] as usize] = id as u32;
            fill[c] += 1;
        }
        g
    }

    fn cell_of(&self, x: DVec2) -> usize {
        let (c, r) = self.col_row(x);
        r * self.nx + c
    }

    /// The column and row of the cell holding `x` (border cells hold what lies beyond).
    pub(super) fn col_row(&self, x: DVec2) -> (usize, usize) {
        let c = (((x.x - self.origin.x) / self.cell.x).floor().max(0.0) as usize).min(self.nx - 1);
        let r = (((x.y - self.origin.y) / self.cell.y).floor().max(0.0) as usize).min(self.ny - 1);
        (c, r)
    }

    /// Columns and rows.
    pub(super) fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The shorter side of a cell.
    pub(super) fn cell_side(&self) -> f64 {
        self.cell.min_element()
    }

    /// The node ids of cell `c` (index row * columns + column).
    pub(super) fn ids(&self, c: usize) -> &[u32] {
        &self.ids[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// Calls `f` with the node ids of every cell that may hold a point x with
    /// |ux| + |x goal| ≤ `budget`; returns whether some non-empty cell was left out.
    pub(super) fn within(
        &self,
        u: DVec2,
        goal: DVec2,
        budget: f64,
        mut f: impl FnMut(&[u32]),
    ) -> bool {
        let ids = |c: usize| &self.ids[self.start[c] as usize..self.start[c + 1] as usize];
        if !budget.is_finite() {
            (0..self.nx * self.ny).for_each(|c| f(ids(c)));
            return false;
        }
        // The ellipse with foci u and goal, and its bounding box (padded against rounding).
        let focal = goal - u;
        let dist = focal.length();
        let a = budget / 2.0;
        let b = (a * a - dist * dist / 4.0).max(0.0).sqrt();
        let e = if dist > 0.0 { focal / dist } else { DVec2::X };
        let half = DVec2::new(
            (a * a * e.x * e.x + b * b * e.y * e.y).sqrt(),
            (a * a * e.y * e.y + b * b * e.x * e.x).sqrt(),
        ) * (1.0 + MARGIN)
            + DVec2::splat(budget.abs() * MARGIN);
        let mid = (u + goal) / 2.0;
        let (lo, hi) = (mid - half, mid + half);
        let col = |x: f64| ((x - self.origin.x) / self.cell.x).floor().max(0.0) as usize;
        let row = |y: f64| ((y - self.origin.y) / self.cell.y).floor().max(0.0) as usize;
        let (c0, c1) = (col(lo.x), col(hi.x).min(self.nx - 1));
        let (r0, r1) = (row(lo.y), row(hi.y).min(self.ny - 1));
        // Cells outside the box are cut off (counted as such even when empty: only the
        // unbounded round must prove that no path exists).
        let mut cut = c0 > 0 || r0 > 0 || c1 + 1 < self.nx || r1 + 1 < self.ny;
        for r in r0..=r1 {
            let y0 = self.origin.y + r as f64 * self.cell.y;
            for c in c0..=c1 {
                let cell = ids(r * self.nx + c);
                if cell.is_empty() {
                    continue;
                }
                let cmin = DVec2::new(self.origin.x + c as f64 * self.cell.x, y0);
                let cmax = cmin + self.cell;
                let near = |p: DVec2| p.distance(p.clamp(cmin, cmax));
                if near(u) + near(goal) > budget {
                    cut = true;
                } else {
                    f(cell);
                }
            }
        }
        cut
    }
}
