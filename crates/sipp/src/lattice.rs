//! The grid the reference searches on: lattice points every `cell` metres from the workspace's
//! lower corner, 8- or 16-connected, plus the exact start and goal, each joined to every lattice
//! point within one longest move of it.
//!
//! Every edge is at most one longest move long. That is what lets the search reason about
//! vertices only (`field`): on an edge of length L the robot is never more than L / 2 from
//! the endpoint it is nearer to in time.

use ppide_geometry::{DVec2, Workspace};
use serde::Serialize;

/// The moves between lattice points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Moves {
    /// The 8 king moves: a straight path is at most 8.2% (1 / cos 22.5°) longer on the grid.
    Eight,
    /// The 8 king moves and the 8 knight moves: at most 2.7% (1 / cos 13.3°) longer.
    Sixteen,
}

const KING: [(i32, i32); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

const KNIGHT: [(i32, i32); 8] = [
    (2, 1),
    (1, 2),
    (-1, 2),
    (-2, 1),
    (-2, -1),
    (-1, -2),
    (1, -2),
    (2, -1),
];

impl Moves {
    /// The longest move, in cells: √2 or √5.
    pub fn longest(self) -> f64 {
        match self {
            Moves::Eight => std::f64::consts::SQRT_2,
            Moves::Sixteen => 5f64.sqrt(),
        }
    }

    fn offsets(self) -> impl Iterator<Item = (i32, i32)> {
        let knight: &[(i32, i32)] = match self {
            Moves::Eight => &[],
            Moves::Sixteen => &KNIGHT,
        };
        KING.into_iter().chain(knight.iter().copied())
    }
}

/// A vertex of the search graph: a lattice point's index, or [`Lattice::start`] or
/// [`Lattice::goal`].
pub type Vertex = u32;

/// The lattice and its two special vertices.
#[derive(Debug, Clone)]
pub struct Lattice {
    origin: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    moves: Moves,
    start: DVec2,
    goal: DVec2,
}

impl Lattice {
    /// The lattice of `cell` metres over `ws`: `None` if it would have more than `max_points`
    /// points (or the cell is not a positive number).
    pub fn new(
        ws: &Workspace,
        cell: f64,
        moves: Moves,
        start: DVec2,
        goal: DVec2,
        max_points: usize,
    ) -> Option<Lattice> {
        let extent = ws.max() - ws.min();
        let count = |side: f64| -> Option<usize> {
            let n = (side / cell).floor() + 1.0;
            (cell > 0.0 && n.is_finite() && n <= max_points as f64).then_some(n as usize)
        };
        let (nx, ny) = (count(extent.x)?, count(extent.y)?);
        if nx.checked_mul(ny)? > max_points {
            return None;
        }
        let mut l = Lattice {
            origin: ws.min(),
            cell,
            nx,
            ny,
            moves,
            start,
            goal,
        };
        // Rounding may put the last column or row a hair outside the workspace; drop it.
        while l.nx > 1 && l.point(l.nx - 1, 0).x > ws.max().x {
            l.nx -= 1;
        }
        while l.ny > 1 && l.point(0, l.ny - 1).y > ws.max().y {
            l.ny -= 1;
        }
        Some(l)
    }

    /// Lattice points.
    pub fn points(&self) -> usize {
        self.nx * self.ny
    }

    /// Lattice points plus the start and the goal.
    pub fn vertices(&self) -> usize {
        self.points() + 2
    }

    /// The start's vertex.
    pub fn start(&self) -> Vertex {
        self.points() as Vertex
    }

    /// The goal's vertex.
    pub fn goal(&self) -> Vertex {
        self.points() as Vertex + 1
    }

    /// The cell size, m.
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// The longest edge, m (a move, or a connection of the start or goal).
    pub fn longest_edge(&self) -> f64 {
        self.moves.longest() * self.cell
    }

    /// Lattice columns and rows.
    pub fn dims(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The lattice point in column `i`, row `j`.
    pub fn point(&self, i: usize, j: usize) -> DVec2 {
        self.origin + DVec2::new(i as f64 * self.cell, j as f64 * self.cell)
    }

    /// A lattice vertex's column and row (`None` for the start and goal).
    pub fn coords(&self, v: Vertex) -> Option<(usize, usize)> {
        let v = v as usize;
        (v < self.points()).then(|| (v % self.nx, v / self.nx))
    }

    /// Where a vertex is.
    pub fn position(&self, v: Vertex) -> DVec2 {
        match self.coords(v) {
            Some((i, j)) => self.point(i, j),
            None if v == self.start() => self.start,
            None => self.goal,
        }
    }

    /// The lattice vertex at a point, or the goal when the point is the goal (arriving there
    /// is arriving, whatever the route: the harness stops at the first sample on the goal).
    fn lattice_vertex(&self, i: usize, j: usize) -> Vertex {
        if self.point(i, j) == self.goal {
            self.goal()
        } else {
            (j * self.nx + i) as Vertex
        }
    }

    /// The vertices one edge from `v`, with the edge's length, into `out` (cleared first).
    /// The goal has none: arriving ends the search.
    pub fn neighbours(&self, v: Vertex, out: &mut Vec<(Vertex, f64)>) {
        out.clear();
        let from = self.position(v);
        let reach = self.longest_edge();
        match self.coords(v) {
            Some((i, j)) => {
                for (di, dj) in self.moves.offsets() {
                    let (a, b) = (i as i64 + di as i64, j as i64 + dj as i64);
                    if a >= 0 && b >= 0 && (a as usize) < self.nx && (b as usize) < self.ny {
                        let w = self.lattice_vertex(a as usize, b as usize);
                        out.push((w, from.distance(self.position(w))));
                    }
                }
                for special in [self.start(), self.goal()] {
                    let d = from.distance(self.position(special));
                    if d <= reach && !out.iter().any(|&(w, _)| w == special) {
                        out.push((special, d));
                    }
                }
            }
            None if v == self.start() => {
                self.near(from, reach, out);
                let d = from.distance(self.goal);
                if d <= reach && !out.iter().any(|&(w, _)| w == self.goal()) {
                    out.push((self.goal(), d));
                }
            }
            None => {}
        }
    }

    /// The lattice vertices within `reach` of `x`, with their distances.
    fn near(&self, x: DVec2, reach: f64, out: &mut Vec<(Vertex, f64)>) {
        let lo = ((x - self.origin - DVec2::splat(reach)) / self.cell).floor();
        let hi = ((x - self.origin + DVec2::splat(reach)) / self.cell).ceil();
        let clamp = |v: f64, n: usize| v.clamp(0.0, (n - 1) as f64) as usize;
        for j in clamp(lo.y, self.ny)..=clamp(hi.y, self.ny) {
            for i in clamp(lo.x, self.nx)..=clamp(hi.x, self.nx) {
                let d = x.distance(self.point(i, j));
                if d <= reach {
                    out.push((self.lattice_vertex(i, j), d));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn lattice(moves: Moves) -> Lattice {
        let ws = Workspace::new(v(0., 0.), v(10., 10.)).unwrap();
        Lattice::new(&ws, 0.5, moves, v(1.1, 1.2), v(9.0, 9.0), 1 << 20).unwrap()
    }

    #[test]
    fn the_lattice_covers_the_workspace_and_no_more() {
        let l = lattice(Moves::Eight);
        assert_eq!(l.dims(), (21, 21));
        assert_eq!(l.position(l.start()), v(1.1, 1.2));
        assert_eq!(l.point(20, 20), v(10., 10.));
        let ws = Workspace::new(v(0., 0.), v(10., 10.)).unwrap();
        assert!(Lattice::new(&ws, 0.001, Moves::Eight, v(1., 1.), v(2., 2.), 1 << 20).is_none());
        assert!(Lattice::new(&ws, 0.0, Moves::Eight, v(1., 1.), v(2., 2.), 1 << 20).is_none());
    }

    #[test]
    fn corners_have_fewer_moves_and_the_goal_replaces_its_lattice_point() {
        let mut out = Vec::new();
        let l = lattice(Moves::Sixteen);
        l.neighbours(0, &mut out);
        assert_eq!(out.len(), 5, "{out:?}");
        // (9, 9) is lattice point (18, 18): its neighbours reach the goal vertex instead.
        let next = (18 * 21 + 17) as Vertex;
        l.neighbours(next, &mut out);
        assert!(out.iter().any(|&(w, d)| w == l.goal() && d == 0.5));
        assert!(!out.iter().any(|&(w, _)| w == 18 * 21 + 18));
    }

    #[test]
    fn the_start_joins_every_lattice_point_within_a_longest_move() {
        let mut out = Vec::new();
        let l = lattice(Moves::Eight);
        l.neighbours(l.start(), &mut out);
        let reach = l.longest_edge();
        assert!(out.iter().all(|&(w, d)| d <= reach && w != l.goal()));
        let (nx, ny) = l.dims();
        let brute = (0..nx * ny)
            .filter(|&k| l.point(k % nx, k / nx).distance(v(1.1, 1.2)) <= reach)
            .count();
        assert_eq!(out.len(), brute, "{out:?}");
        assert!(brute >= 4);
        let from = l.position(out[0].0);
        l.neighbours(out[0].0, &mut out);
        assert!(
            out.iter()
                .any(|&(w, d)| w == l.start() && d == from.distance(v(1.1, 1.2)))
        );
    }
}
