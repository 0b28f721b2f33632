//! The prepared edges: every edge between two obstacle nodes, found once by an occlusion sweep
//! around each node.
//!
//! From a node u the sweep visits the node grid's cells ring by ring, outward. Each obstacle
//! met on the way casts a *shadow* once every vertex of it lies nearer to u than the rings
//! still to come: the open cone of directions strictly between its extreme vertices as seen
//! from u (narrower than a half turn, so u lies outside its convex hull). A leg from u in a
//! shadowed direction to a node farther than the obstacle must cross the obstacle's interior
//! (its vertices lie strictly on both sides of the leg's line, its interior is connected, and
//! all of it lies between u and the node), or, for a segment, cross the segment properly: it
//! is blocked, and no exact test is needed. When the shadows cover every direction, nothing
//! beyond can be seen and the sweep stops.
//!
//! Shadows are a floating-point filter in front of the exact edge test, so they are shrunk by
//! a margin ([`ANGLE_SLACK`]) far wider than the rounding of the directions: a leg is skipped
//! only when it is blocked for certain. Every other leg goes through the same exact test as a
//! lazy edge of the one-shot search.

use super::{End, Graph, edge_profile, leaves};
use ppide_geometry::LegProfile;
use ppide_geometry::{DVec2, World, dis};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The most directed edges a prepared graph holds (17 bytes each with its length and leg
/// profile: 34 MB; building them needs about as much again for a moment). A world whose graph
/// has more is prepared without them: its queries test edges lazily, as a one-shot plan does,
/// and return the same paths.
pub const MAX_PREPARED_EDGES: usize = 2_000_000;

/// Directions are *pseudo-angles* ([`direction`]): a monotone function of the angle, a
/// whole turn being [`TURN`] and a half turn [`HALF`], one division instead of an `atan2`.
pub(super) const TURN: f64 = 4.0;
/// Half a turn in pseudo-angle units: the direction opposite `a` is `a ± HALF`.
pub(super) const HALF: f64 = 2.0;
/// The relative margin by which shadows are shrunk, and a direction widened, before one is
/// compared with the other: a pseudo-angle computed from a difference of coordinates of
/// magnitude M at distance d is off by at most about 4e-16 (1 + M / d) (one rounding of each
/// coordinate difference, moving it by at most twice its share of the length, and one of the
/// division), so 1e-12 (1 + M / d) is more than a thousand times that.
pub(super) const ANGLE_SLACK: f64 = 1e-12;
/// Relative margin on the distance comparisons of the sweep.
pub(super) const DISTANCE_SLACK: f64 = 1e-9;

/// Directed edges in compressed rows: the edges of node u are `to[first[u]..first[u + 1]]`,
/// with their lengths, shortest first.
pub(super) struct Edges {
    first: Vec<u32>,
    to: Vec<u32>,
    len: Vec<f64>,
    /// Each edge's [`World::leg_profile`], for checking the paths found.
    profile: Vec<LegProfile>,
}

impl Edges {
    /// Every edge between two of the graph's nodes; `None` when there are more than
    /// [`MAX_PREPARED_EDGES`].
    pub(super) fn new(world: &World, graph: &Graph) -> Option<Edges> {
        Edges::at_most(world, graph, MAX_PREPARED_EDGES)
    }

    /// [`Edges::new`] with a cap of `cap` directed edges.
    fn at_most(world: &World, graph: &Graph, cap: usize) -> Option<Edges> {
        let n = graph.nodes.len();
        let mut pairs: Vec<(u32, u32, LegProfile)> = Vec::new();
        let mut sweep = Sweep::new(world, graph);
        for u in 0..n {
            sweep.visible_from(u, &mut pairs);
            if 2 * pairs.len() > cap {
                return None;
            }
        }
        let mut rows: Vec<(u32, f64, u32, LegProfile)> = Vec::with_capacity(2 * pairs.len());
        for &(u, v, forth) in &pairs {
            let (pu, pv) = (graph.nodes[u as usize].pos, graph.nodes[v as usize].pos);
            let len = dis(pu, pv);
            rows.push((u, len, v, forth));
            // Legs are blocked or clear both ways; the profile of the way back is its own.
            if let Some(back) = world.leg_profile(pv, pu) {
                rows.push((v, len, u, back));
            }
        }
        drop(pairs);
        rows.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut first = vec![0u32; n + 1];
        for r in &rows {
            first[r.0 as usize + 1] += 1;
        }
        for u in 0..n {
            first[u + 1] += first[u];
        }
        Some(Edges {
            first,
            to: rows.iter().map(|r| r.2).collect(),
            len: rows.iter().map(|r| r.1).collect(),
            profile: rows.iter().map(|r| r.3).collect(),
        })
    }

    /// The profile of edge u → v, if it is one.
    pub(super) fn profile(&self, u: usize, v: usize) -> Option<LegProfile> {
        let r = self.first[u] as usize..self.first[u + 1] as usize;
        let k = self.to[r.clone()].iter().position(|&w| w as usize == v)?;
        Some(self.profile[r.start + k])
    }

    /// The number of directed edges.
    pub(super) fn len(&self) -> usize {
        self.to.len()
    }

    /// The edges of node `u` (graph index) as (node, length), shortest first.
    pub(super) fn of(&self, u: usize) -> impl Iterator<Item = (u32, f64)> + '_ {
        let r = self.first[u] as usize..self.first[u + 1] as usize;
        self.to[r.clone()]
            .iter()
            .copied()
            .zip(self.len[r].iter().copied())
    }
}

/// The state of the sweep around one node, reused from node to node.
struct Sweep<'a> {
    world: &'a World,
    graph: &'a Graph,
    /// Per obstacle, 1 + the node whose sweep last met it.
    met: Vec<u32>,
    /// Obstacles met but not yet casting a shadow, nearest farthest-vertex first.
    pending: BinaryHeap<Reverse<(u64, u32)>>,
    shadows: Shadows,
    /// The largest coordinate magnitude of the world (for the angular margin).
    magnitude: f64,
}

impl<'a> Sweep<'a> {
    fn new(world: &'a World, graph: &'a Graph) -> Sweep<'a> {
        let magnitude = graph.magnitude;
        Sweep {
            world,
            graph,
            met: vec![0; world.obstacles().len()],
            pending: BinaryHeap::new(),
            shadows: Shadows::default(),
            magnitude,
        }
    }

    /// Appends (u, v, profile) for every edge from node `u` to a node v > u.
    fn visible_from(&mut self, u: usize, out: &mut Vec<(u32, u32, LegProfile)>) {
        let graph = self.graph;
        let cells = &graph.cells;
        let here = graph.end(u);
        let pu = here.0.pos;
        self.pending.clear();
        self.shadows.clear();
        let (cu, ru) = cells.col_row(pu);
        let (nx, ny) = cells.size();
        let last = cu.max(nx - 1 - cu).max(ru).max(ny - 1 - ru);
        let side = cells.cell_side();
        let stamp = u as u32 + 1;
        for r in 0..=last {
            // Every node of ring r or beyond is at least this far from u (one cell of slack
            // against the rounding of cell assignment).
            let nearest = r.saturating_sub(2) as f64 * side * (1.0 - DISTANCE_SLACK);
            self.cast_shadows(pu, nearest);
            if self.shadows.covers(-HALF, HALF) {
                return;
            }
            for c in ring(cu, ru, r, nx, ny) {
                for &id in cells.ids(c) {
                    let v = id as usize;
                    let there = graph.end(v);
                    if there.0.obstacle != here.0.obstacle {
                        self.meet(there.0.obstacle, stamp, pu);
                    }
                    if v > u
                        && there.0.pos != pu
                        && let Some(profile) = self.edge(here, there)
                    {
                        out.push((u as u32, v as u32, profile));
                    }
                }
            }
        }
    }

    /// The leg's profile if the leg from `here` to `there` is an edge: tangent at `here`, not
    /// shadowed, and the exact test holds.
    fn edge(&self, here: End<'_>, there: End<'_>) -> Option<LegProfile> {
        let (pu, pv) = (here.0.pos, there.0.pos);
        if !leaves(here, pv) {
            return None;
        }
        let d = pv - pu;
        let (theta, m) = (direction(d), slack(self.magnitude, d.length()));
        if self.shadows.covers(theta - m, theta + m) {
            return None;
        }
        edge_profile(self.world, here, there)
    }

    /// Records obstacle `i` as met by the sweep from `pu` (once per sweep).
    fn meet(&mut self, i: u32, stamp: u32, pu: DVec2) {
        let Some(seen) = self.met.get_mut(i as usize) else {
            return;
        };
        if *seen == stamp {
            return;
        }
        *seen = stamp;
        let far = self.world.obstacles()[i as usize]
            .vertices()
            .iter()
            .map(|&x| dis(pu, x))
            .fold(0.0, f64::max);
        // Non-negative doubles order as their bits.
        self.pending.push(Reverse((far.to_bits(), i)));
    }

    /// Casts the shadow of every pending obstacle whose vertices all lie nearer than
    /// `nearest`.
    fn cast_shadows(&mut self, pu: DVec2, nearest: f64) {
        while let Some(&Reverse((far, i))) = self.pending.peek() {
            if f64::from_bits(far) * (1.0 + DISTANCE_SLACK) >= nearest {
                return;
            }
            self.pending.pop();
            let vs = self.world.obstacles()[i as usize].vertices();
            if let Some((from, width)) = cone(pu, vs, self.magnitude) {
                self.shadows.add(from, width);
            }
        }
    }
}

/// The cone of directions from `pu` strictly between the extreme points of `vs`, shrunk by
/// the margin, as (first direction, width); `None` when it is not narrower than a half turn
/// (or `pu` is
/// one of the points). `magnitude` bounds the coordinates (for the margin).
pub(super) fn cone(pu: DVec2, vs: &[DVec2], magnitude: f64) -> Option<(f64, f64)> {
    let mut near = f64::INFINITY;
    let mut angles: Vec<f64> = Vec::with_capacity(vs.len());
    for &x in vs {
        let d = x - pu;
        let l = d.length();
        if l == 0.0 {
            return None;
        }
        near = near.min(l);
        angles.push(direction(d));
    }
    angles.sort_unstable_by(f64::total_cmp);
    // The cone starts after the widest gap between consecutive directions.
    let k = angles.len();
    let (mut gap, mut from) = (angles[0] + TURN - angles[k - 1], angles[0]);
    for w in angles.windows(2) {
        if w[1] - w[0] > gap {
            (gap, from) = (w[1] - w[0], w[1]);
        }
    }
    let width = TURN - gap;
    let m = slack(magnitude, near);
    (width + 4.0 * m < HALF && width > 2.0 * m).then_some((from + m, width - 2.0 * m))
}

/// The pseudo-angle of direction `d` in [−2, 2): 0 along +x, 1 along +y, −1 along −y, ±2
/// along −x, strictly increasing counter-clockwise in between ("diamond angle").
pub(super) fn direction(d: DVec2) -> f64 {
    let (x, y) = (d.x, d.y);
    let s = x.abs() + y.abs();
    if y >= 0.0 {
        if x >= 0.0 { y / s } else { 2.0 - y / s }
    } else if x < 0.0 {
        -2.0 - y / s
    } else {
        y / s
    }
}

/// The angular margin of a direction toward a point at `distance` (see [`ANGLE_SLACK`]).
pub(super) fn slack(magnitude: f64, distance: f64) -> f64 {
    ANGLE_SLACK * (1.0 + magnitude / distance)
}

/// The largest coordinate magnitude of a world: its workspace corners and obstacle vertices.
pub(super) fn magnitude(world: &World) -> f64 {
    let (lo, hi) = (world.workspace().min(), world.workspace().max());
    world
        .obstacles()
        .iter()
        .flat_map(|o| o.vertices())
        .fold(lo.abs().max(hi.abs()).max_element(), |m, v| {
            m.max(v.abs().max_element())
        })
}

/// The cells at Chebyshev distance `r` from cell (c, r0) of an nx × ny grid.
fn ring(c: usize, r0: usize, r: usize, nx: usize, ny: usize) -> impl Iterator<Item = usize> {
    let (c, r0, r) = (c as isize, r0 as isize, r as isize);
    let (nx, ny) = (nx as isize, ny as isize);
    let inside = move |(x, y): (isize, isize)| x >= 0 && y >= 0 && x < nx && y < ny;
    let rows = if r == 0 {
        vec![r0]
    } else {
        vec![r0 - r, r0 + r]
    };
    let horizontal = rows
        .into_iter()
        .flat_map(move |y| (c - r..=c + r).map(move |x| (x, y)));
    let vertical = (r0 - r + 1..=r0 + r - 1)
        .filter(move |_| r > 0)
        .flat_map(move |y| [(c - r, y), (c + r, y)]);
    horizontal
        .chain(vertical)
        .filter(move |&p| inside(p))
        .map(move |(x, y)| (y * nx + x) as usize)
}

/// Merged closed intervals of directions in [−π, π], sorted.
#[derive(Default)]
struct Shadows {
    spans: Vec<(f64, f64)>,
}

impl Shadows {
    fn clear(&mut self) {
        self.spans.clear();
    }

    /// Adds the directions from `from` to `from + width` (width < π), wrapping at π.
    fn add(&mut self, from: f64, width: f64) {
        let to = from + width;
        if to > HALF {
            self.insert(from, HALF);
            self.insert(-HALF, to - TURN);
        } else {
            self.insert(from, to);
        }
    }

    fn insert(&mut self, lo: f64, hi: f64) {
        // The first span ending at or after lo, and the first starting after hi.
        let a = self.spans.partition_point(|s| s.1 < lo);
        let b = self.spans.partition_point(|s| s.0 <= hi);
        if a >= b {
            self.spans.insert(a, (lo, hi));
            return;
        }
        let merged = (lo.min(self.spans[a].0), hi.max(self.spans[b - 1].1));
        self.spans.splice(a..b, [merged]);
    }

    /// Whether every direction from `lo` to `hi` is shadowed (the range may wrap at ±π).
    fn covers(&self, lo: f64, hi: f64) -> bool {
        if lo < -HALF {
            return self.covers_within(lo + TURN, HALF) && self.covers_within(-HALF, hi);
        }
        if hi > HALF {
            return self.covers_within(lo, HALF) && self.covers_within(-HALF, hi - TURN);
        }
        self.covers_within(lo, hi)
    }

    fn covers_within(&self, lo: f64, hi: f64) -> bool {
        let k = self.spans.partition_point(|s| s.0 <= lo);
        k > 0 && self.spans[k - 1].1 >= hi
    }
}

#[cfg(test)]
mod tests {
    use super::super::edge;
    use super::*;
    use ppide_scene::strategy::{config, continuous_world, grid_world};
    use proptest::prelude::*;

    /// The sweep's edges against every directed pair tested exactly.
    fn check_edges(w: &World) -> Result<(), TestCaseError> {
        let graph = Graph::new(w);
        let edges = Edges::new(w, &graph).expect("small graphs are prepared");
        let n = graph.nodes.len();
        for u in 0..n {
            let mut got: Vec<u32> = edges.of(u).map(|(v, _)| v).collect();
            got.sort_unstable();
            let want: Vec<u32> = (0..n)
                .filter(|&v| {
                    graph.nodes[v].pos != graph.nodes[u].pos && edge(w, graph.end(u), graph.end(v))
                })
                .map(|v| v as u32)
                .collect();
            prop_assert_eq!(got, want, "edges of node {}", u);
            let lens: Vec<f64> = edges.of(u).map(|(_, l)| l).collect();
            prop_assert!(lens.windows(2).all(|l| l[0] <= l[1]));
        }
        Ok(())
    }

    #[test]
    fn a_graph_over_the_cap_is_prepared_without_edges_and_answers_the_same() {
        let p = ppide_scene::generate(&ppide_scene::GenParams::new(20, 80, 3))
            .unwrap()
            .validate()
            .unwrap();
        let graph = Graph::new(&p.world);
        assert!(Edges::at_most(&p.world, &graph, 10).is_none());
        let lazy = super::super::Prepared {
            world: &p.world,
            graph,
            edges: None,
        };
        assert_eq!(lazy.edge_count(), None);
        let full = crate::Visgraph::prepare(&p.world);
        assert!(full.edge_count().unwrap() > 10);
        use crate::Planner;
        let one_shot = crate::Visgraph.plan(&p.world, p.start, p.goal);
        assert_eq!(lazy.query(p.start, p.goal), one_shot);
        assert_eq!(full.query(p.start, p.goal), one_shot);
    }

    proptest! {
        #![proptest_config(config(64))]

        #[test]
        fn prepared_edges_are_every_edge_on_grid_worlds(w in grid_world(8)) {
            check_edges(&w)?;
        }

        #[test]
        fn prepared_edges_are_every_edge_on_continuous_worlds(w in continuous_world(30)) {
            check_edges(&w)?;
        }
    }

    #[test]
    fn shadows_merge_and_wrap() {
        let mut s = Shadows::default();
        s.add(0.0, 0.5);
        s.add(1.0, 0.5);
        assert!(s.covers(0.1, 0.4) && !s.covers(0.3, 1.2));
        s.add(0.25, 1.0);
        assert!(s.covers(0.0, 1.5));
        s.add(1.5, 1.0);
        assert!(s.covers(1.6, HALF) && s.covers(-HALF, 2.5 - TURN));
        assert!(s.covers(1.9, 2.1) && !s.covers(-HALF, -1.0));
        s.add(2.5 - TURN, 1.0);
        assert!(!s.covers(-HALF, HALF));
        s.add(-HALF, 2.1);
        assert!(s.covers(-HALF, HALF));
    }

    #[test]
    fn pseudo_angles_increase_counter_clockwise() {
        let turn: Vec<f64> = (0..64)
            .map(|k| {
                let a = -std::f64::consts::PI + (k as f64 + 0.5) * std::f64::consts::TAU / 64.0;
                direction(DVec2::new(a.cos(), a.sin()))
            })
            .collect();
        assert!(turn.windows(2).all(|w| w[0] < w[1]), "{turn:?}");
        assert_eq!(direction(DVec2::X), 0.0);
        assert_eq!(direction(DVec2::Y), 1.0);
        assert_eq!(direction(-DVec2::Y), -1.0);
        assert_eq!(direction(-DVec2::X), HALF);
    }

    #[test]
    fn rings_tile_the_grid() {
        let (nx, ny) = (5, 3);
        let mut all: Vec<usize> = (0..5).flat_map(|r| ring(1, 1, r, nx, ny)).collect();
        all.sort_unstable();
        assert_eq!(all, (0..nx * ny).collect::<Vec<_>>());
    }
}
