//! The exact Euclidean shortest path: a visibility graph over free wedges, searched within a
//! length bound, its edges tested lazily (one-shot) or read from an index (prepared).
//!
//! Nodes are (obstacle vertex, free wedge) pairs, one per free wedge wider than π at that point
//! (a shortest path bends only around obstacle material, and a bend inside a wedge narrower than
//! π can be cut through free space; this keeps convex polygon corners and segment ends and
//! drops reflex corners). Start and goal are nodes of their own. An edge u → v exists when its
//! direction lies in u's and v's wedges, is tangent there (its extension beyond the node stays
//! in the wedge, the other condition every shortest-path leg meets), and `reach` holds between.
//!
//! The search is A* with the Euclidean heuristic. In a one-shot plan its edges are *lazy*: the
//! expensive `reach` test of an edge runs only when the edge would improve its endpoint's
//! distance. That is why this is our own A* and not the `pathfinding` crate's, whose successor
//! callback cannot see the distances and would have to test every edge of every expanded node.
//!
//! What keeps the work local (docs/performance.md has the measurements):
//! - **A length bound.** Each run of A* is given a bound B on the path length and considers
//!   only nodes v with g(u) + |uv| + |v goal| ≤ B: for an expanded node u they lie in an
//!   ellipse with foci u and the goal, and only the cells of a node grid that the ellipse can
//!   reach are visited. If no path within B exists the run fails and B grows (a few rounds,
//!   from 0.4% above |start goal| to unbounded); the first path found is optimal, because A*
//!   with a consistent heuristic never needs a node whose f exceeds the optimum. The edges
//!   from the start and to the goal, tested once, are remembered across rounds.
//! - **Guard edges.** A leg from a polygon vertex that properly crosses one of the polygon's
//!   edges next to the vertex's neighbours is blocked; testing those two edges first rejects,
//!   for the price of two orientation tests each, most legs that cut through the polygon's own
//!   spikes (a star polygon's chords), before the full `reach`.
//! - **Preparation.** Nodes, their wedges, the node grid and every edge between two obstacle
//!   nodes depend on the world only: [`Visgraph::prepare`] builds them once (the edges by an
//!   occlusion sweep around each node, [`edges`]), and a query ([`Prepared::query`]) only tests
//!   the legs from its start and to its goal. It runs the same A* rounds over the same edges as
//!   the one-shot plan, so it returns the same path, bit for bit.
//!
//! Every pruning above only skips legs that are blocked or that cannot be on a path within the
//! bound (with a relative margin of 1e-9 against rounding of the summed lengths); decisions on
//! blocking stay with the exact predicates.

mod cells;
mod edges;
mod ends;

use crate::{OpenEntry, Plan, PlanError, Planner, check_endpoints, verified};
use cells::NodeCells;
use edges::Edges;
pub use edges::MAX_PREPARED_EDGES;
use ends::EndShadows;
use ppide_geometry::{
    DVec2, Junction, LegProfile, Obstacle, Passage, PathFacts, SegmentsMeet, Sides, Wedge, World,
    dis, segments_meet,
};
use std::collections::BinaryHeap;

/// The exact shortest-path planner (the reference optimum).
#[derive(Debug, Clone, Copy, Default)]
pub struct Visgraph;

impl Visgraph {
    /// The visibility graph of a static world, built once: its nodes and every edge between
    /// them. Query it for many start/goal pairs with [`Prepared::query`], which returns what
    /// [`Visgraph::plan`] returns.
    ///
    /// ```
    /// use ppide_geometry::{DVec2, Obstacle, Segment, Workspace, World};
    /// use ppide_search::{Planner, Visgraph};
    ///
    /// let ws = Workspace::new(DVec2::ZERO, DVec2::splat(100.0)).unwrap();
    /// let wall = Segment::new(DVec2::new(40.0, 20.0), DVec2::new(40.0, 60.0)).unwrap();
    /// let world = World::new(ws, vec![Obstacle::Segment(wall)]);
    /// let prepared = Visgraph::prepare(&world);
    /// assert_eq!((prepared.node_count(), prepared.edge_count()), (2, Some(1)));
    /// for y in [10.0, 50.0, 90.0] {
    ///     let (p, q) = (DVec2::new(5.0, y), DVec2::new(95.0, 50.0));
    ///     assert_eq!(prepared.query(p, q), Visgraph.plan(&world, p, q));
    /// }
    /// ```
    pub fn prepare(world: &World) -> Prepared<'_> {
        let graph = Graph::new(world);
        let edges = Edges::new(world, &graph);
        Prepared {
            world,
            graph,
            edges,
        }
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
    let graph = Graph::new(world);
    let ids = search(world, &graph, None, start, goal)?;
    Some(positions(&graph, &ids, start, goal))
}

/// The points of a path of node ids (0: start, 1: goal).
fn positions(graph: &Graph, ids: &[usize], start: DVec2, goal: DVec2) -> Vec<DVec2> {
    ids.iter()
        .map(|&k| match k {
            0 => start,
            1 => goal,
            _ => graph.nodes[k - 2].pos,
        })
        .collect()
}

struct Node {
    pos: DVec2,
    junction: u32,
    /// The obstacle whose vertex made the node (the first one, where several share it).
    obstacle: u32,
    /// The node's wedge; `None` for start and goal, which may leave in any free direction.
    arc: Option<Wedge>,
    /// Edges of the node's own polygon next to its neighbours (see the module docs).
    guards: [Option<(DVec2, DVec2)>; 2],
}

/// A node with its junction: everything an edge test needs at one end.
type End<'a> = (&'a Node, &'a Junction);

/// The nodes of a world's visibility graph, their junctions and the node grid.
struct Graph {
    /// Obstacle nodes; in a query, start and goal come first (ids 0 and 1), these after.
    nodes: Vec<Node>,
    junctions: Vec<Junction>,
    cells: NodeCells,
    /// The largest coordinate magnitude of the world (for the margins of the shadows).
    magnitude: f64,
}

impl Graph {
    fn new(world: &World) -> Graph {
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
            let ji = junctions.len() as u32;
            junctions.push(j);
            nodes.extend(arcs.into_iter().map(|a| Node {
                pos: x,
                junction: ji,
                obstacle: i as u32,
                arc: Some(a),
                guards,
            }));
        }
        let cells = NodeCells::new(world, &nodes);
        nodes.shrink_to_fit();
        junctions.shrink_to_fit();
        Graph {
            nodes,
            junctions,
            cells,
            magnitude: edges::magnitude(world),
        }
    }

    fn end(&self, k: usize) -> End<'_> {
        let n = &self.nodes[k];
        (n, &self.junctions[n.junction as usize])
    }
}

/// A static world's visibility graph, ready for queries: its nodes and every edge between two
/// of them ([`Visgraph::prepare`]).
pub struct Prepared<'w> {
    world: &'w World,
    graph: Graph,
    /// `None` when the graph has more than [`MAX_PREPARED_EDGES`] edges.
    edges: Option<Edges>,
}

impl std::fmt::Debug for Prepared<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Prepared({} nodes, {:?} edges)",
            self.node_count(),
            self.edge_count()
        )
    }
}

impl Prepared<'_> {
    /// The graph's obstacle nodes: (vertex, wide free wedge) pairs.
    pub fn node_count(&self) -> usize {
        self.graph.nodes.len()
    }

    /// The edges between obstacle nodes, each counted once (not once per direction); `None`
    /// when there were more than [`MAX_PREPARED_EDGES`] and queries test them lazily.
    pub fn edge_count(&self) -> Option<usize> {
        self.edges.as_ref().map(|e| e.len() / 2)
    }

    /// The exact shortest path, as [`Visgraph::plan`] plans it: endpoints checked, the path
    /// verified.
    pub fn query(&self, start: DVec2, goal: DVec2) -> Result<Plan, PlanError> {
        let world = self.world;
        check_endpoints(world, start, goal)?;
        if start == goal {
            return verified(world, start, goal, Plan::new(vec![start]));
        }
        if world.reach(start, goal) {
            return verified(world, start, goal, Plan::new(vec![start, goal]));
        }
        let edges = self.edges.as_ref();
        let ids = search(world, &self.graph, edges, start, goal).ok_or(PlanError::NoPath)?;
        let path = positions(&self.graph, &ids, start, goal);
        let Some(edges) = edges else {
            return verified(world, start, goal, Plan::new(path));
        };
        // The check of every path, with the legs and junctions the graph holds.
        let mut facts = Held {
            world,
            graph: &self.graph,
            edges,
            ids: &ids,
        };
        match world.path_defect_with(&path, &mut facts) {
            None => Ok(Plan::new(path)),
            Some(d) => Err(PlanError::InvalidPath(d)),
        }
    }
}

/// A prepared path's [`PathFacts`]: the world's answers, those about the graph's own nodes and
/// edges as the graph holds them (computed by the same calls when it was built).
struct Held<'a> {
    world: &'a World,
    graph: &'a Graph,
    edges: &'a Edges,
    /// The path's node ids (0: start, 1: goal).
    ids: &'a [usize],
}

impl PathFacts for Held<'_> {
    fn point_is_free(&mut self, _: usize, x: DVec2) -> bool {
        self.world.point_is_free(x)
    }

    fn leg_profile(&mut self, i: usize, p: DVec2, q: DVec2) -> Option<LegProfile> {
        let (u, v) = (self.ids[i], self.ids[i + 1]);
        if u >= 2
            && v >= 2
            && let Some(profile) = self.edges.profile(u - 2, v - 2)
        {
            return Some(profile);
        }
        self.world.leg_profile(p, q)
    }

    fn passage(&mut self, i: usize, x: DVec2, from: Option<DVec2>, to: Option<DVec2>) -> Passage {
        match self.ids[i] {
            k if k >= 2 => {
                self.graph.junctions[self.graph.nodes[k - 2].junction as usize].passage(from, to)
            }
            _ => self.world.junction(x).passage(from, to),
        }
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

/// Bounded A* rounds with growing bounds until a path is found or none can exist; the path as
/// node ids (0: start, 1: goal).
fn search(
    world: &World,
    graph: &Graph,
    edges: Option<&Edges>,
    start: DVec2,
    goal: DVec2,
) -> Option<Vec<usize>> {
    let q = Query {
        world,
        graph,
        edges,
        ends: [end_node(start), end_node(goal)],
        end_junctions: [world.junction(start), world.junction(goal)],
    };
    let mut s = State::new(
        graph.nodes.len() + 2,
        EndShadows::new(world, graph, start, goal),
    );
    let d = dis(start, goal);
    for factor in BOUNDS {
        s.reset();
        s.shadows.extend(world, graph, d * factor);
        match q.astar(d * factor, &mut s) {
            Round::Found(path) => return Some(path),
            // Nothing was cut off by the bound: the whole graph was searched.
            Round::Exhausted => return None,
            Round::Bounded => {}
        }
    }
    None
}

fn end_node(pos: DVec2) -> Node {
    Node {
        pos,
        junction: 0,
        obstacle: u32::MAX,
        arc: None,
        guards: [None, None],
    }
}

/// The polygon edges beyond vertex k's two neighbours (none for a segment end).
fn guards(o: &Obstacle, k: usize) -> [Option<(DVec2, DVec2)>; 2] {
    match o {
        Obstacle::Segment(_) => [None, None],
        Obstacle::Polygon(p) => {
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

/// Whether a leg may leave node `n` toward `other` (wedge and tangency at the node only).
fn leaves((n, j): End<'_>, other: DVec2) -> bool {
    match n.arc {
        None => j.is_open() || j.admits(other),
        Some(a) => j.tangent(a, other),
    }
}

/// The sides a leg may be pushed off to at node `n`, leaving toward (or arriving from)
/// `other`.
fn sides((n, j): End<'_>, other: DVec2, leaving: bool) -> Sides {
    match n.arc {
        Some(a) => j.wedge_sides(a, other, leaving),
        None if leaving => j.sides(None, Some(other)),
        None => j.sides(Some(other), None),
    }
}

/// Whether the leg u → v is an edge of the graph (the cheap tests first).
fn edge(world: &World, u: End<'_>, v: End<'_>) -> bool {
    edge_profile(world, u, v).is_some()
}

/// [`edge`], with the leg's profile when it is one.
fn edge_profile(world: &World, u: End<'_>, v: End<'_>) -> Option<LegProfile> {
    let (pu, pv) = (u.0.pos, v.0.pos);
    if !leaves(u, pv) || !leaves(v, pu) || guarded(u.0, pu, pv) || guarded(v.0, pu, pv) {
        return None;
    }
    let profile = world.leg_profile(pu, pv)?;
    profile
        .admits(sides(u, pv, true), sides(v, pu, false))
        .then_some(profile)
}

/// How one bounded A* run ended.
enum Round {
    Found(Vec<usize>),
    /// No path within the bound, and some node was cut off by it.
    Bounded,
    /// No path at all: nothing was cut off.
    Exhausted,
}

/// One query: the graph plus start (id 0) and goal (id 1).
struct Query<'a> {
    world: &'a World,
    graph: &'a Graph,
    /// The prepared edges between obstacle nodes; `None`: test them lazily.
    edges: Option<&'a Edges>,
    ends: [Node; 2],
    end_junctions: [Junction; 2],
}

/// Search state, allocated once per query and reset between rounds.
struct State {
    g: Vec<f64>,
    parent: Vec<usize>,
    closed: Vec<bool>,
    /// The nodes whose g was set in this round (what [`State::reset`] resets).
    touched: Vec<u32>,
    open: BinaryHeap<OpenEntry>,
    cut: bool,
    /// Candidate buffer, reused between expansions.
    ids: Vec<u32>,
    /// Per node, the edges from the start and to the goal tested so far (kept across rounds;
    /// see [`Query::end_edge`]).
    known: Vec<u8>,
    /// What the start and the goal cannot see, as far as found (see [`ends`]).
    shadows: EndShadows,
}

impl State {
    fn new(n: usize, shadows: EndShadows) -> State {
        State {
            g: vec![f64::INFINITY; n],
            parent: vec![usize::MAX; n],
            closed: vec![false; n],
            touched: Vec::new(),
            open: BinaryHeap::new(),
            cut: false,
            ids: Vec::new(),
            known: vec![0; n],
            shadows,
        }
    }

    /// Forgets the last round but for `known`.
    fn reset(&mut self) {
        for &v in &self.touched {
            let v = v as usize;
            (self.g[v], self.parent[v], self.closed[v]) = (f64::INFINITY, usize::MAX, false);
        }
        self.touched.clear();
        self.open.clear();
        self.cut = false;
    }

    fn set(&mut self, v: usize, g: f64, parent: usize) {
        if self.g[v] == f64::INFINITY {
            self.touched.push(v as u32);
        }
        (self.g[v], self.parent[v]) = (g, parent);
    }
}

/// Bits of [`State::known`].
const FROM_START_KNOWN: u8 = 1;
const FROM_START: u8 = 2;
const TO_GOAL_KNOWN: u8 = 4;
const TO_GOAL: u8 = 8;

impl Query<'_> {
    fn end(&self, id: usize) -> End<'_> {
        if id < 2 {
            (&self.ends[id], &self.end_junctions[id])
        } else {
            self.graph.end(id - 2)
        }
    }

    fn pos(&self, id: usize) -> DVec2 {
        self.end(id).0.pos
    }

    /// [`edge`] u → v, remembered in `known` when it leaves the start or reaches the goal
    /// (and first looked up in the ends' shadows).
    fn end_edge(&self, s: &mut State, u: usize, v: usize) -> bool {
        let (at, end, done, yes) = match (u, v) {
            (0, _) => (v, 0, FROM_START_KNOWN, FROM_START),
            (_, 1) => (u, 1, TO_GOAL_KNOWN, TO_GOAL),
            _ => return edge(self.world, self.end(u), self.end(v)),
        };
        if s.known[at] & done == 0 {
            let e =
                !s.shadows.blocked(end, self.pos(at)) && edge(self.world, self.end(u), self.end(v));
            s.known[at] |= done | if e { yes } else { 0 };
        }
        s.known[at] & yes != 0
    }

    /// One A* run over the nodes within `bound` (path length).
    fn astar(&self, bound: f64, s: &mut State) -> Round {
        let (start, goal) = (self.ends[0].pos, self.ends[1].pos);
        let limit = bound * (1.0 + MARGIN);
        s.set(0, 0.0, usize::MAX);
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
            let pu = self.pos(u);
            if pu != goal {
                self.relax(s, u, 1, dis(pu, goal), limit, false);
            }
            match self.edges {
                Some(edges) if u >= 2 => self.expand_prepared(s, edges, u, limit),
                _ => self.expand_lazy(s, u, limit),
            }
        }
        if s.cut {
            Round::Bounded
        } else {
            Round::Exhausted
        }
    }

    /// Relaxes u's edges to every node of the node-grid cells within the bound, testing each
    /// lazily.
    fn expand_lazy(&self, s: &mut State, u: usize, limit: f64) {
        let (pu, goal) = (self.pos(u), self.ends[1].pos);
        let budget = limit - s.g[u];
        let mut ids = std::mem::take(&mut s.ids);
        ids.clear();
        s.cut |= self.graph.cells.within(pu, goal, budget, |cell| {
            ids.extend_from_slice(cell);
        });
        for &id in &ids {
            let v = id as usize + 2;
            let pv = self.pos(v);
            if pv != pu {
                self.relax(s, u, v, dis(pu, pv), limit, false);
            }
        }
        s.ids = ids;
    }

    /// Relaxes u's prepared edges, shortest first, until the rest cannot be within the bound:
    /// an edge of length l reaches a node whose f is at least g(u) + 2l − h(u).
    fn expand_prepared(&self, s: &mut State, edges: &Edges, u: usize, limit: f64) {
        let gu = s.g[u];
        let hu = dis(self.pos(u), self.ends[1].pos);
        let reach = (limit - gu + hu) + MARGIN * (limit + hu);
        for (v, len) in edges.of(u - 2) {
            if 2.0 * len > reach {
                s.cut = true;
                break;
            }
            self.relax(s, u, v as usize + 2, len, limit, true);
        }
    }

    /// Tries the edge u → v of length `len`: records it when it improves v within the limit
    /// (`tested`: the edge is known to exist).
    fn relax(&self, s: &mut State, u: usize, v: usize, len: f64, limit: f64, tested: bool) {
        if s.closed[v] {
            return;
        }
        let cand = s.g[u] + len;
        if cand >= s.g[v] {
            return;
        }
        let f = cand + dis(self.pos(v), self.ends[1].pos);
        if f > limit {
            s.cut = true;
            return;
        }
        if !tested && !self.end_edge(s, u, v) {
            return;
        }
        s.set(v, cand, u);
        s.open.push(OpenEntry {
            f,
            node: v,
            extra: (),
        });
    }

    fn path(&self, parent: &[usize]) -> Vec<usize> {
        let mut path = vec![1];
        let mut k = 1;
        while k != 0 {
            k = parent[k];
            path.push(k);
        }
        path.reverse();
        path
    }
}
