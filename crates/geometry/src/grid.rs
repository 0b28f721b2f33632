//! A uniform grid over the workspace: the broad phase of `reach`, `junction` and the point
//! queries of a [`crate::World`].
//!
//! Every obstacle edge is listed in each cell it passes through, and every polygon in each cell
//! its bounding box overlaps. A query visits only the cells its segment (or point) lies in, so
//! its cost follows the local obstacle density instead of the obstacle count.
//!
//! The grid only *selects* candidates; every decision is still made by the exact predicates.
//! It must therefore never miss a cell: cell ranges are computed in floating point and then
//! widened by a margin ([`Grid::pad`]) far larger than their rounding error, so that an edge and
//! a segment that share a point are both listed in (or visit) the cell holding it. Listing a
//! few extra cells costs time, never correctness.

use crate::shapes::{Aabb, Obstacle, Workspace};
use glam::DVec2;

/// One obstacle edge, with where it came from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub a: DVec2,
    pub b: DVec2,
    /// The obstacle's index in the world.
    pub obstacle: u32,
    /// The edge's index in the obstacle (edge k runs from vertex k to vertex k + 1).
    pub k: u32,
}

/// Cells per edge: about two cells per edge keeps a cell's list short (the measured optimum
/// between fewer, fuller cells and more cells visited per segment; see docs/performance.md).
const CELLS_PER_EDGE: f64 = 2.0;
/// The most cells along one side (bounds memory for huge edge counts).
const MAX_SIDE: usize = 512;

/// The grid: cell geometry and, per cell, the edges and polygons listed there (compressed rows:
/// the items of cell c are `ids[start[c]..start[c + 1]]`).
#[derive(Clone)]
pub(crate) struct Grid {
    origin: DVec2,
    inv: DVec2,
    cell: DVec2,
    nx: usize,
    ny: usize,
    pad: f64,
    pub edges: Vec<Edge>,
    edge_start: Vec<u32>,
    edge_ids: Vec<u32>,
    poly_start: Vec<u32>,
    poly_ids: Vec<u32>,
}

impl Grid {
    /// The grid of a world's obstacles over its workspace.
    pub fn new(ws: &Workspace, obstacles: &[Obstacle], boxes: &[Aabb]) -> Grid {
        let edges: Vec<Edge> = obstacles
            .iter()
            .enumerate()
            .flat_map(|(i, o)| {
                (0..o.edge_count()).map(move |k| {
                    let (a, b) = o.edge(k);
                    Edge {
                        a,
                        b,
                        obstacle: i as u32,
                        k: k as u32,
                    }
                })
            })
            .collect();
        let (lo, hi) = (ws.min(), ws.max());
        let size = hi - lo;
        let cells = (edges.len() as f64 * CELLS_PER_EDGE).max(1.0);
        let nx = ((cells * size.x / size.y).sqrt().round() as usize).clamp(1, MAX_SIDE);
        let ny = ((cells / nx as f64).round() as usize).clamp(1, MAX_SIDE);
        let cell = DVec2::new(size.x / nx as f64, size.y / ny as f64);
        // Far above the rounding error of any range computed below (a few ulps of the largest
        // coordinate), and far below a cell.
        let magnitude = lo.abs().max(hi.abs()).max_element();
        let pad = cell.min_element() * 1e-3 + magnitude * 1e-12;
        let mut g = Grid {
            origin: lo,
            inv: DVec2::ONE / cell,
            cell,
            nx,
            ny,
            pad,
            edges,
            edge_start: Vec::new(),
            edge_ids: Vec::new(),
            poly_start: Vec::new(),
            poly_ids: Vec::new(),
        };
        let mut lists: Vec<(u32, u32)> = Vec::with_capacity(g.edges.len() * 3);
        for (id, e) in g.edges.iter().enumerate() {
            g.segment_cells(e.a, e.b, |c| {
                lists.push((c as u32, id as u32));
                true
            });
        }
        (g.edge_start, g.edge_ids) = compress(nx * ny, &mut lists);
        lists.clear();
        for (i, (o, b)) in obstacles.iter().zip(boxes).enumerate() {
            if let Obstacle::Polygon(_) = o {
                g.box_cells(b, |c| lists.push((c as u32, i as u32)));
            }
        }
        (g.poly_start, g.poly_ids) = compress(nx * ny, &mut lists);
        g
    }

    fn col(&self, x: f64) -> usize {
        (((x - self.origin.x) * self.inv.x).floor().max(0.0) as usize).min(self.nx - 1)
    }

    fn row(&self, y: f64) -> usize {
        (((y - self.origin.y) * self.inv.y).floor().max(0.0) as usize).min(self.ny - 1)
    }

    /// The cell holding `x` (points outside the workspace go to the nearest border cell).
    pub fn cell_of(&self, x: DVec2) -> usize {
        self.row(x.y) * self.nx + self.col(x.x)
    }

    /// The edges listed in cell `c`.
    pub fn edges_in(&self, c: usize) -> &[u32] {
        &self.edge_ids[self.edge_start[c] as usize..self.edge_start[c + 1] as usize]
    }

    /// The polygons whose bounding box overlaps cell `c`, in increasing index.
    pub fn polygons_in(&self, c: usize) -> &[u32] {
        &self.poly_ids[self.poly_start[c] as usize..self.poly_start[c + 1] as usize]
    }

    /// Calls `f` for every cell of the padded box.
    fn box_cells(&self, b: &Aabb, mut f: impl FnMut(usize)) {
        let (c0, c1) = (self.col(b.min.x - self.pad), self.col(b.max.x + self.pad));
        let (r0, r1) = (self.row(b.min.y - self.pad), self.row(b.max.y + self.pad));
        for r in r0..=r1 {
            for c in c0..=c1 {
                f(r * self.nx + c);
            }
        }
    }

    /// Calls `f` for every cell the closed segment ab passes through (and possibly a few
    /// neighbours), row by row from a's row to b's, and within a row from a's side to b's, so
    /// that a scan stopping at the first blocking edge usually stops near `a`. Stops early when
    /// `f` returns false; returns whether it ran to the end.
    pub fn segment_cells(&self, a: DVec2, b: DVec2, mut f: impl FnMut(usize) -> bool) -> bool {
        let pad = self.pad;
        let (xmin, xmax) = (a.x.min(b.x), a.x.max(b.x));
        let (ymin, ymax) = (a.y.min(b.y), a.y.max(b.y));
        let (r0, r1) = (self.row(ymin - pad), self.row(ymax + pad));
        let x_at = |y: f64| a.x + (y - a.y) * ((b.x - a.x) / (b.y - a.y));
        let visit_row = |r: usize, f: &mut dyn FnMut(usize) -> bool| -> bool {
            let (lo, hi) = if a.y == b.y {
                (xmin, xmax)
            } else {
                // The border rows also hold everything beyond the workspace.
                let y0 = if r == 0 {
                    ymin
                } else {
                    (self.origin.y + r as f64 * self.cell.y - pad).max(ymin)
                };
                let y1 = if r + 1 == self.ny {
                    ymax
                } else {
                    (self.origin.y + (r + 1) as f64 * self.cell.y + pad).min(ymax)
                };
                let (u, v) = (x_at(y0), x_at(y1));
                (u.min(v).max(xmin), u.max(v).min(xmax))
            };
            let (c0, c1) = (self.col(lo - pad), self.col(hi + pad));
            if a.x <= b.x {
                (c0..=c1).all(|c| f(r * self.nx + c))
            } else {
                (c0..=c1).rev().all(|c| f(r * self.nx + c))
            }
        };
        if a.y <= b.y {
            (r0..=r1).all(|r| visit_row(r, &mut f))
        } else {
            (r0..=r1).rev().all(|r| visit_row(r, &mut f))
        }
    }
}

impl std::fmt::Debug for Grid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Grid({} x {} cells, {} edges)",
            self.nx,
            self.ny,
            self.edges.len()
        )
    }
}

/// Compressed rows from (cell, item) pairs; items keep their order within a cell when the
/// pairs were pushed in increasing item order.
fn compress(cells: usize, pairs: &mut [(u32, u32)]) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; cells + 1];
    for &(c, _) in pairs.iter() {
        start[c as usize + 1] += 1;
    }
    for c in 0..cells {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut ids = vec![0u32; pairs.len()];
    for &(c, id) in pairs.iter() {
        ids[fill[c as usize] as usize] = id;
        fill[c as usize] += 1;
    }
    (start, ids)
}
