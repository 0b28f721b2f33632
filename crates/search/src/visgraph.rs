//! The exact Euclidean shortest path: a visibility graph over free wedges, searched lazily
//! within a length bound.
//!
//! Nodes are (obstacle vertex, free wedge) pairs, one per free wedge wider than π at that point
//! (a shortest path bends only around obstacle material, and a bend inside a wedge narrower than
//! π can be cut through free space; this keeps convex polygon corners and segment ends and
//! drops reflex corners). Start and goal are nodes of their own. An edge u → v exists when its
//! direction lies in u's and v's wedges, is tangent there (its extension beyond the node stays
//! in the wedge, the other condition every shortest-path leg meets), and `reach` holds between.
//!
//! The search is A* with the Euclidean heuristic and *lazy* edges: the expensive `reach` test of
//! an edge runs only when the edge would improve its endpoint's distance. That is why this is
//! our own A* and not the `pathfinding` crate's, whose successor callback cannot see the
//! distances and would have to test every edge of every expanded node.
//!
//! Three things keep the work local (docs/performance.md has the measurements):
//! - **A length bound.** Each run of A* is given a bound B on the path length and considers
//!   only nodes v with g(u) + |uv| + |v goal| ≤ B: for an expanded node u they lie in an
//!   ellipse with foci u and the goal, and only the cells of a node grid that the ellipse can
//!   reach are visited. If no path within B exists the run fails and B grows (a few rounds,
//!   from 0.4% above |start goal| to unbounded); the first path found is optimal, because A*
//!   with a consistent heuristic never needs a node whose f exceeds the optimum.
//! - **Guard edges.** A leg from a polygon vertex that properly crosses one of the polygon's
//!   edges next to the vertex's neighbours is blocked; testing those two edges first rejects,
//!   for the price of two orientation tests each, most legs that cut through the polygon's own
//!   spikes (a star polygon's chords), before the full `reach`.
//! - **Preparation.** Nodes, their wedges and the node grid depend on the world only:
//!   [`Visgraph::prepare`] builds them once for many queries ([`Prepared::query`]).
//!
//! Every pruning above only skips legs that are blocked or that cannot be on a path within the
//! bound (with a relative margin of 1e-9 against rounding of the summed lengths); decisions on
//! blocking stay with the exact predicates.

use crate::{OpenEntry, Plan, PlanError, Planner, check_endpoints, verified};
use ppide_geometry::{
    DVec2, Junction, Obstacle, SegmentsMeet, Sides, Wedge, World, dis, segments_meet,
};
use std::collections::BinaryHeap;

/// The exact shortest-path planner (the reference optimum).
#[derive(Debug, Clone, Copy, Default)]
pub struct Visgraph;

impl Visgraph {
    /// The graph's nodes for a static world, built once: query it for many start/goal pairs
    /// with [`Prepared::query`], which returns what [`Visgraph::plan`] returns.
    ///
    /// ```
    /// use ppide_geometry::{DVec2, Obstacle, Segment, Workspace, World};
    /// use ppide_search::{Planner, Visgraph};
    ///
    /// let ws = Workspace::new(DVec2::ZERO, DVec2::splat(100.0)).unwrap();
    /// let wall = Segment::new(DVec2::new(40.0, 20.0), DVec2::new(40.0, 60.0)).unwrap();
    /// let world = World::new(ws, vec![Obstacle::Linear(wall)]);
    /// let prepared = Visgraph::prepare(&world);
    /// for y in [10.0, 50.0, 90.0] {
    ///     let (p, q) = (DVec2::new(5.0, y), DVec2::new(95.0, 50.0));
    ///     assert_eq!(prepared.query(p, q), Visgraph.plan(&world, p, q));
    /// }
    /// ```
    pub fn prepare(world: &World) -> Prepared<'_> {
        Prepared::new(world)
    }
}

impl Planner for Visgraph {
    fn name(&self) -> &'static str {
        "visgraph"
    }

    fn plan(&self, world: &World, start: DVec2, goal: DVec2) -> Result<Plan, PlanError> {
        check_endpoints(world, start, goal)?;
        let path = shortest_path(world, start, goal).ok_or(PlanError::NoPath)?;
        verified(world, start, goal, Plan::new(path))
    }
}

/// The shortest collision-free path from `start` to `goal`, or `None` when there is none.
/// Both points must already be free (see [`World::point_is_free`]).
pub fn shortest_path(world: &World, start: DVec2, goal: DVec2) -> Option<Vec<DVec2>> {
    if start == goal {
        return Some(vec![start]);
    }
    if world.reach(start, goal) {
        return Some(vec![start, goal]);
    }
    Prepared::new(world).search(start, goal)
}

struct Node {
    pos: DVec2,
    junction: usize,
    /// The node's wedge; `None` for start and goal, which may leave in any free direction.
    arc: Option<Wedge>,
    /// Edges of the node's own polygon next to its neighbours (see the module docs).
    guards: [Option<(DVec2, DVec2)>; 2],
}

/// The nodes of a static world's visibility graph, ready for queries.
pub struct Prepared<'w> {
    world: &'w World,
    /// Obstacle nodes; in a query, start and goal come first (ids 0 and 1), these after.
    nodes: Vec<Node>,
    junctions: Vec<Junction>,
    cells: NodeCells,
}

impl std::fmt::Debug for Prepared<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Prepared({} nodes)", self.nodes.len())
    }
}

/// Bounds on the path length tried in turn, as multiples of |start goal|; the last is
/// unbounded. Each failed round costs about half the next (the searched ellipse's area grows
/// with the square root of the slack), and most optima are within a few percent of the
/// straight line (docs/algorithm-1.md), so most queries end in the first or second round.
const BOUNDS: [f64; 5] = [
    1.0 + 1.0 / 256.0,
    1.0 + 1.0 / 32.0,
    1.25,
    3.0,
    f64::INFINITY,
];
/// Relative margin on every bound test, far above the rounding of a sum of lengths.
const MARGIN: f64 = 1e-9;

impl<'w> Prepared<'w> {
    fn new(world: &'w World) -> Prepared<'w> {
        let mut points: Vec<(DVec2, usize, usize)> = world
            .obstacles()
            .iter()
            .enumerate()
            .flat_map(|(i, o)| {
                o.vertices()
                    .iter()
                    .enumerate()
                    .map(move |(k, &x)| (x, i, k))
            })
            .filter(|&(x, _, _)| world.workspace().contains(x))
            .collect();
        points.sort_by(|a, b| a.0.x.total_cmp(&b.0.x).then(a.0.y.total_cmp(&b.0.y)));
        points.dedup_by(|a, b| a.0 == b.0);
        let mut nodes = Vec::new();
        let mut junctions = Vec::new();
        for (x, i, k) in points {
            let j = world.junction(x);
            let arcs: Vec<Wedge> = j.wedges().collect();
            if arcs.is_empty() {
                continue;
            }
            let guards = guards(&world.obstacles()[i], k);
            let ji = junctions.len();
            junctions.push(j);
            nodes.extend(arcs.into_iter().map(|a| Node {
                pos: x,
                junction: ji,
                arc: Some(a),
                guards,
            }));
        }
        let cells = NodeCells::new(world, &nodes);
        Prepared {
            world,
            nodes,
            junctions,
            cells,
        }
    }

    /// The exact shortest path, as [`Visgraph::plan`] plans it: endpoints checked, the path
    /// verified.
    pub fn query(&self, start: DVec2, goal: DVec2) -> Result<Plan, PlanError> {
        let world = self.world;
        check_endpoints(world, start, goal)?;
        let path = if start == goal {
            vec![start]
        } else if world.reach(start, goal) {
            vec![start, goal]
        } else {
            self.search(start, goal).ok_or(PlanError::NoPath)?
        };
        verified(world, start, goal, Plan::new(path))
    }

    /// Bounded A* rounds with growing bounds until a path is found or none can exist.
    fn search(&self, start: DVec2, goal: DVec2) -> Option<Vec<DVec2>> {
        let ends = [self.world.junction(start), self.world.junction(goal)];
        let q = Query {
            prep: self,
            ends: [end_node(start, 0), end_node(goal, 1)],
            end_junctions: &ends,
        };
        let d = dis(start, goal);
        for factor in BOUNDS {
            match q.astar(d * factor) {
                Round::Found(path) => return Some(path),
                // Nothing was cut off by the bound: the whole graph was searched.
                Round::Exhausted => return None,
                Round::Bounded => {}
            }
        }
        None
    }
}

fn end_node(pos: DVec2, junction: usize) -> Node {
    Node {
        pos,
        junction,
        arc: None,
        guards: [None, None],
    }
}

/// The polygon edges beyond vertex k's two neighbours (none for a segment end).
fn guards(o: &Obstacle, k: usize) -> [Option<(DVec2, DVec2)>; 2] {
    match o {
        Obstacle::Linear(_) => [None, None],
        Obstacle::Planar(p) => {
            let vs = p.vertices();
            let n = vs.len();
            let at = |d: usize| vs[(k + d) % n];
            [Some((at(n - 2), at(n - 1))), Some((at(1), at(2)))]
        }
    }
}

/// Whether pq properly crosses one of `n`'s guard edges (then pq is blocked).
fn guarded(n: &Node, p: DVec2, q: DVec2) -> bool {
    n.guards
        .iter()
        .flatten()
        .any(|&(a, b)| segments_meet(p, q, a, b) == SegmentsMeet::Cross)
}

/// How one bounded A* run ended.
enum Round {
    Found(Vec<DVec2>),
    /// No path within the bound, and some node was cut off by it.
    Bounded,
    /// No path at all: nothing was cut off.
    Exhausted,
}

/// One query: the prepared nodes plus start (id 0) and goal (id 1).
struct Query<'a> {
    prep: &'a Prepared<'a>,
    ends: [Node; 2],
    end_junctions: &'a [Junction; 2],
}

/// Per-run search state.
struct State {
    g: Vec<f64>,
    parent: Vec<usize>,
    closed: Vec<bool>,
    open: BinaryHeap<OpenEntry>,
    cut: bool,
    /// Candidate buffer, reused between expansions.
    ids: Vec<u32>,
}

impl Query<'_> {
    fn node(&self, id: usize) -> &Node {
        if id < 2 {
            &self.ends[id]
        } else {
            &self.prep.nodes[id - 2]
        }
    }

    fn junction(&self, id: usize) -> &Junction {
        if id < 2 {
            &self.end_junctions[id]
        } else {
            &self.prep.junctions[self.prep.nodes[id - 2].junction]
        }
    }

    /// Whether a leg may leave node `id` toward `other` (wedge and tangency at the node only).
    fn leaves(&self, id: usize, other: DVec2) -> bool {
        let j = self.junction(id);
        match self.node(id).arc {
            None => j.is_open() || j.admits(other),
            Some(a) => j.tangent(a, other),
        }
    }

    /// The sides a leg may be pushed off to at node `id`, leaving toward (or arriving from)
    /// `other`.
    fn sides(&self, id: usize, other: DVec2, leaving: bool) -> Sides {
        let j = self.junction(id);
        match self.node(id).arc {
            Some(a) => j.wedge_sides(a, other, leaving),
            None if leaving => j.sides(None, Some(other)),
            None => j.sides(Some(other), None),
        }
    }

    /// Whether the leg u → v is an edge of the graph (the cheap tests first).
    fn edge(&self, u: usize, v: usize) -> bool {
        let (nu, nv) = (self.node(u), self.node(v));
        let (pu, pv) = (nu.pos, nv.pos);
        if !self.leaves(u, pv) || !self.leaves(v, pu) || guarded(nu, pu, pv) || guarded(nv, pu, pv)
        {
            return false;
        }
        let Some(profile) = self.prep.world.leg_profile(pu, pv) else {
            return false;
        };
        profile.admits(self.sides(u, pv, true), self.sides(v, pu, false))
    }

    /// One A* run over the nodes within `bound` (path length).
    fn astar(&self, bound: f64) -> Round {
        let n = self.prep.nodes.len() + 2;
        let (start, goal) = (self.ends[0].pos, self.ends[1].pos);
        let limit = bound * (1.0 + MARGIN);
        let mut s = State {
            g: vec![f64::INFINITY; n],
            parent: vec![usize::MAX; n],
            closed: vec![false; n],
            open: BinaryHeap::new(),
            cut: false,
            ids: Vec::new(),
        };
        s.g[0] = 0.0;
        s.open.push(OpenEntry {
            f: dis(start, goal),
            node: 0,
            extra: (),
        });
        while let Some(OpenEntry { node: u, .. }) = s.open.pop() {
            if s.closed[u] {
                continue;
            }
            if u == 1 {
                return Round::Found(self.path(&s.parent));
            }
            s.closed[u] = true;
            let pu = self.node(u).pos;
            self.relax(&mut s, u, 1, limit);
            let budget = limit - s.g[u];
            let mut ids = std::mem::take(&mut s.ids);
            ids.clear();
            s.cut |= self.prep.cells.within(pu, goal, budget, |cell| {
                ids.extend_from_slice(cell);
            });
            for &id in &ids {
                self.relax(&mut s, u, id as usize + 2, limit);
            }
            s.ids = ids;
        }
        if s.cut {
            Round::Bounded
        } else {
            Round::Exhausted
        }
    }

    /// Tries the edge u → v: records it when it improves v within the limit.
    fn relax(&self, s: &mut State, u: usize, v: usize, limit: f64) {
        let (pu, pv) = (self.node(u).pos, self.node(v).pos);
        if s.closed[v] || pv == pu {
            return;
        }
        let cand = s.g[u] + dis(pu, pv);
        if cand >= s.g[v] {
            return;
        }
        let f = cand + dis(pv, self.ends[1].pos);
        if f > limit {
            s.cut = true;
            return;
        }
        if !self.edge(u, v) {
            return;
        }
        s.g[v] = cand;
        s.parent[v] = u;
        s.open.push(OpenEntry {
            f,
            node: v,
            extra: (),
        });
    }

    fn path(&self, parent: &[usize]) -> Vec<DVec2> {
        let mut path = vec![self.ends[1].pos];
        let mut k = 1;
        while k != 0 {
            k = parent[k];
            path.push(self.node(k).pos);
        }
        path.reverse();
        path
    }
}

/// A uniform grid of node ids over the workspace (compressed rows), for visiting only the
/// nodes a bounded search can use.
struct NodeCells {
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
    fn new(world: &World, nodes: &[Node]) -> NodeCells {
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
        let c = (((x.x - self.origin.x) / self.cell.x).floor().max(0.0) as usize).min(self.nx - 1);
        let r = (((x.y - self.origin.y) / self.cell.y).floor().max(0.0) as usize).min(self.ny - 1);
        r * self.nx + c
    }

    /// Calls `f` with the node ids of every cell that may hold a point x with
    /// |ux| + |x goal| ≤ `budget`; returns whether some non-empty cell was left out.
    fn within(&self, u: DVec2, goal: DVec2, budget: f64, mut f: impl FnMut(&[u32])) -> bool {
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
