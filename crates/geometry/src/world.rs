//! The static world: a workspace and its obstacles, with the paper's `reach(p, q)`.

use crate::grid::Grid;
use crate::junction::{Contact, Dir, Junction, Sides};
use crate::predicates::{SegmentsMeet, collinear_between, on_segment, orient, segments_meet};
use crate::shapes::{Aabb, Location, Obstacle, Polygon, Workspace};
use glam::DVec2;
use smallvec::SmallVec;
use std::cmp::Ordering;
use std::collections::HashMap;

/// The paper's `dis(p, q)`: the Euclidean distance.
#[inline]
pub fn dis(p: DVec2, q: DVec2) -> f64 {
    p.distance(q)
}

/// Total Euclidean length of a polyline.
pub fn path_length(path: &[DVec2]) -> f64 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// The paper's R: a path's `length` over the straight-line distance |start goal| (1 when start
/// and goal coincide).
///
/// ```
/// use ppide_geometry::{DVec2, ratio};
/// assert_eq!(ratio(15.0, DVec2::ZERO, DVec2::new(10.0, 0.0)), 1.5);
/// assert_eq!(ratio(0.0, DVec2::ONE, DVec2::ONE), 1.0);
/// ```
pub fn ratio(length: f64, start: DVec2, goal: DVec2) -> f64 {
    let straight = start.distance(goal);
    if straight > 0.0 {
        length / straight
    } else {
        1.0
    }
}

/// What is wrong with a path, as found by [`World::path_defect`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defect {
    /// Vertex `i` is outside the workspace or inside an obstacle.
    Vertex(usize),
    /// The leg from vertex `i` to vertex `i + 1` is not reachable.
    Leg(usize),
    /// At vertex `i` the path passes between touching obstacles (arrives and leaves in
    /// different free wedges).
    Turn(usize),
}

/// Which obstacles a leg test considers.
#[derive(Clone, Copy)]
enum Only {
    All,
    One(usize),
}

/// Below this many obstacle edges a world has no spatial index: scanning every obstacle's box
/// is cheaper than walking the grid's cells (callgrind, docs/performance.md: the crossover is
/// near 100 obstacles of 5 edges, for both planners).
const GRID_MIN_EDGES: usize = 500;

/// A workspace with obstacles: the input of every planner.
#[derive(Debug, Clone)]
pub struct World {
    workspace: Workspace,
    obstacles: Vec<Obstacle>,
    boxes: Vec<Aabb>,
    /// The broad phase of every query over all obstacles; `None` in small worlds (see
    /// [`GRID_MIN_EDGES`]) and in the unindexed reference worlds of the tests.
    grid: Option<Grid>,
}

impl World {
    /// A world of validated obstacles. Obstacles may touch, overlap, or reach outside the
    /// workspace.
    pub fn new(workspace: Workspace, obstacles: Vec<Obstacle>) -> World {
        let edges: usize = obstacles.iter().map(Obstacle::edge_count).sum();
        if edges >= GRID_MIN_EDGES {
            World::new_indexed(workspace, obstacles)
        } else {
            World::new_unindexed(workspace, obstacles)
        }
    }

    /// The same world, always with the spatial index (for tests of the index on small worlds).
    #[doc(hidden)]
    pub fn new_indexed(workspace: Workspace, obstacles: Vec<Obstacle>) -> World {
        let mut w = World::new_unindexed(workspace, obstacles);
        w.grid = Some(Grid::new(&w.workspace, &w.obstacles, &w.boxes));
        w
    }

    /// The same world without the spatial index: every query scans every obstacle, as before
    /// the index existed. Answers are identical to [`World::new`]'s (the property tests check
    /// it); only for tests and reference implementations.
    #[doc(hidden)]
    pub fn new_unindexed(workspace: Workspace, obstacles: Vec<Obstacle>) -> World {
        let boxes = obstacles.iter().map(Obstacle::aabb).collect();
        World {
            workspace,
            obstacles,
            boxes,
            grid: None,
        }
    }

    /// The workspace.
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }

    /// The obstacles, in input order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The bounding box of obstacle `i`.
    pub fn aabb(&self, i: usize) -> Aabb {
        self.boxes[i]
    }

    /// Whether a point robot may stand at `x`: inside the closed workspace and not strictly
    /// inside any polygon (standing on a boundary is allowed).
    pub fn point_is_free(&self, x: DVec2) -> bool {
        x.is_finite() && self.workspace.contains(x) && self.obstacle_containing(x).is_none()
    }

    /// The obstacle (by index) that holds `x` strictly inside, if any.
    pub fn obstacle_containing(&self, x: DVec2) -> Option<usize> {
        let inside = |i: usize| match &self.obstacles[i] {
            Obstacle::Planar(poly) => {
                self.boxes[i].contains(x) && poly.locate(x) == Location::Inside
            }
            Obstacle::Linear(_) => false,
        };
        match &self.grid {
            // Listed in increasing index, so the first hit is the lowest index, as below.
            Some(g) => g
                .polygons_in(g.cell_of(x))
                .iter()
                .map(|&i| i as usize)
                .find(|&i| inside(i)),
            None => (0..self.obstacles.len()).find(|&i| inside(i)),
        }
    }

    /// The paper's `reach(p, q)`: whether the robot can move straight from `p` to `q`.
    ///
    /// True iff the closed segment pq stays in the workspace, crosses no segment obstacle, never
    /// enters the open interior of a polygon, and never passes between obstacles that touch
    /// (including the workspace wall). Grazing a vertex and sliding along an edge are allowed,
    /// as long as the robot could be pushed off the edge to one consistent side all along the
    /// slide. Every decision is exact.
    pub fn reach(&self, p: DVec2, q: DVec2) -> bool {
        self.leg_with_ends(p, q, Only::All)
    }

    /// Whether obstacle `i` on its own (with the workspace wall) blocks the segment pq.
    pub fn blocks(&self, i: usize, p: DVec2, q: DVec2) -> bool {
        !self.leg_with_ends(p, q, Only::One(i))
    }

    /// The contact structure of the leg pq for callers that check the directions at `p` and
    /// `q` themselves (the visibility graph, [`World::path_defect`]); `None` when the leg is
    /// blocked between its ends.
    pub fn leg_profile(&self, p: DVec2, q: DVec2) -> Option<LegProfile> {
        self.profile(p, q, Only::All).map(|(pr, _)| pr)
    }

    /// The free wedges around `x`, from every obstacle touching it and the workspace wall.
    pub fn junction(&self, x: DVec2) -> Junction {
        let mut contacts = ContactList::new();
        let solid = self.all_contacts_at(x, &mut contacts) || !self.workspace.contains(x);
        self.workspace_contacts(x, &mut contacts);
        Junction::new(x, &contacts, solid)
    }

    /// Records the contacts of every obstacle at `x`; returns true when `x` is strictly inside
    /// one of them.
    fn all_contacts_at(&self, x: DVec2, out: &mut ContactList) -> bool {
        let mut solid = false;
        let Some(g) = &self.grid else {
            for (i, b) in self.boxes.iter().enumerate() {
                if b.contains(x) {
                    solid |= self.contacts_at(i, x, out);
                }
            }
            return solid;
        };
        let cell = g.cell_of(x);
        // A segment through x is listed in x's cell (one that is not misses x), a polygon
        // whose box holds x too. In increasing index, as the full scan records them.
        let mut near: SmallVec<[u32; 16]> = g
            .edges_in(cell)
            .iter()
            .map(|&id| g.edges[id as usize].obstacle)
            .filter(|&i| matches!(self.obstacles[i as usize], Obstacle::Linear(_)))
            .chain(g.polygons_in(cell).iter().copied())
            .filter(|&i| self.boxes[i as usize].contains(x))
            .collect();
        near.sort_unstable();
        near.dedup();
        for i in near {
            solid |= self.contacts_at(i as usize, x, out);
        }
        solid
    }

    /// The first defect of a polyline path, or `None` when the robot can follow it: every
    /// vertex is free, every leg is clear between its ends, and along every run of contact with
    /// obstacles (sliding along walls and edges, through the path's own vertices) the path can
    /// be pushed off to one consistent side into free space.
    pub fn path_defect(&self, path: &[DVec2]) -> Option<Defect> {
        defect(&mut Direct(self), path)
    }

    /// [`World::path_defect`] with the leg, point and junction answers remembered in `memo`
    /// (which must only ever be used with this world): a planner that re-checks a path after
    /// changing part of it pays only for the new legs. The answer is the same.
    pub fn path_defect_memo(&self, path: &[DVec2], memo: &mut Memo) -> Option<Defect> {
        defect(&mut Memoised(self, memo), path)
    }

    /// [`World::path_defect`] with answers the caller already holds (see [`PathFacts`]).
    pub fn path_defect_with(&self, path: &[DVec2], facts: &mut impl PathFacts) -> Option<Defect> {
        defect(facts, path)
    }

    /// [`World::reach`], remembered in `memo` (used only with this world).
    pub fn reach_memo(&self, p: DVec2, q: DVec2, memo: &mut Memo) -> bool {
        *memo
            .reach
            .entry(key2(p, q))
            .or_insert_with(|| self.reach(p, q))
    }
}

/// The answers a path check ([`World::path_defect`]) is made of, for a caller that already
/// holds some of them (a prepared visibility graph tested its legs when it was built), indexed
/// by the path's vertex or leg (leg i runs from vertex i to vertex i + 1). Every answer must be
/// the one the world gives ([`World::point_is_free`], [`World::leg_profile`], and
/// [`Junction::sides`] of [`World::junction`]); [`World::path_defect_with`] then returns what
/// [`World::path_defect`] returns.
pub trait PathFacts {
    /// [`World::point_is_free`] of vertex `i`, at `x`.
    fn point_is_free(&mut self, i: usize, x: DVec2) -> bool;
    /// [`World::leg_profile`] of leg `i`, from `p` to `q`.
    fn leg_profile(&mut self, i: usize, p: DVec2, q: DVec2) -> Option<LegProfile>;
    /// [`Junction::sides`] of the junction at vertex `i`, at `x`.
    fn sides(&mut self, i: usize, x: DVec2, from: Option<DVec2>, to: Option<DVec2>) -> Sides;
}

struct Direct<'a>(&'a World);

impl PathFacts for Direct<'_> {
    fn point_is_free(&mut self, _: usize, x: DVec2) -> bool {
        self.0.point_is_free(x)
    }
    fn leg_profile(&mut self, _: usize, p: DVec2, q: DVec2) -> Option<LegProfile> {
        self.0.leg_profile(p, q)
    }
    fn sides(&mut self, _: usize, x: DVec2, from: Option<DVec2>, to: Option<DVec2>) -> Sides {
        self.0.junction(x).sides(from, to)
    }
}

struct Memoised<'a>(&'a World, &'a mut Memo);

impl PathFacts for Memoised<'_> {
    fn point_is_free(&mut self, _: usize, x: DVec2) -> bool {
        let w = self.0;
        *self
            .1
            .free
            .entry(key1(x))
            .or_insert_with(|| w.point_is_free(x))
    }
    fn leg_profile(&mut self, _: usize, p: DVec2, q: DVec2) -> Option<LegProfile> {
        let w = self.0;
        *self
            .1
            .legs
            .entry(key2(p, q))
            .or_insert_with(|| w.leg_profile(p, q))
    }
    fn sides(&mut self, _: usize, x: DVec2, from: Option<DVec2>, to: Option<DVec2>) -> Sides {
        let w = self.0;
        self.1
            .junctions
            .entry(key1(x))
            .or_insert_with(|| w.junction(x))
            .sides(from, to)
    }
}

/// The body of [`World::path_defect`], over any [`PathFacts`].
fn defect(w: &mut impl PathFacts, path: &[DVec2]) -> Option<Defect> {
    {
        if let Some(i) = (0..path.len()).find(|&i| !w.point_is_free(i, path[i])) {
            return Some(Defect::Vertex(i));
        }
        let n = path.len();
        let mut profiles = Vec::with_capacity(n.saturating_sub(1));
        for i in 0..n.saturating_sub(1) {
            match w.leg_profile(i, path[i], path[i + 1]) {
                Some(pr) => profiles.push(pr),
                None => return Some(Defect::Leg(i)),
            }
        }
        // The side mask of the contact run that reaches vertex i, if the leg into it slides.
        let mut run: Option<Sides> = None;
        for i in 0..n {
            let from = (i > 0 && path[i - 1] != path[i]).then(|| path[i - 1]);
            let to = (i + 1 < n && path[i + 1] != path[i]).then(|| path[i + 1]);
            let here = w.sides(i, path[i], from, to) & run.unwrap_or(Sides::BOTH);
            if here.is_empty() {
                return Some(if i == 0 {
                    Defect::Leg(0)
                } else if i + 1 == n {
                    Defect::Leg(i - 1)
                } else {
                    Defect::Turn(i)
                });
            }
            run = None;
            if let Some(pr) = profiles.get(i) {
                if let Some(head) = pr.head {
                    let carried = here & head;
                    if carried.is_empty() {
                        return Some(Defect::Leg(i));
                    }
                    if pr.through {
                        run = Some(carried);
                        continue;
                    }
                }
                run = pr.tail;
            }
        }
        None
    }
}

impl World {
    /// Whether a path arriving at `x` from `a` may leave toward `b` (ignoring what the legs do
    /// away from `x`).
    pub fn turn_is_free(&self, a: DVec2, x: DVec2, b: DVec2) -> bool {
        if a == x || b == x {
            return true;
        }
        !self.junction(x).sides(Some(a), Some(b)).is_empty()
    }

    /// Records the contacts of obstacle `i` at `x`; returns true when `x` is strictly inside it.
    fn contacts_at(&self, i: usize, x: DVec2, out: &mut ContactList) -> bool {
        match &self.obstacles[i] {
            Obstacle::Linear(s) => {
                let [a, b] = *s.ends();
                if x == a {
                    out.push(Contact::Ray(Dir::Toward(b)));
                } else if x == b {
                    out.push(Contact::Ray(Dir::Toward(a)));
                } else if on_segment(a, b, x) {
                    out.push(Contact::Ray(Dir::Toward(a)));
                    out.push(Contact::Ray(Dir::Toward(b)));
                }
                false
            }
            Obstacle::Planar(poly) if self.grid.is_some() => self.polygon_contacts(i, poly, x, out),
            Obstacle::Planar(poly) => match poly.contact_at(x) {
                Some(c) => {
                    out.push(c);
                    false
                }
                None => poly.locate(x) == Location::Inside,
            },
        }
    }

    /// [`World::contacts_at`] for polygon `i` through the grid: the edges through `x` are all
    /// listed in x's cell, so the first vertex equal to `x` and the first edge holding it are
    /// found there, as the full scan finds them.
    fn polygon_contacts(&self, i: usize, poly: &Polygon, x: DVec2, out: &mut ContactList) -> bool {
        let Some(g) = &self.grid else {
            return false;
        };
        let vs = poly.vertices();
        let n = vs.len();
        let mine = || {
            g.edges_in(g.cell_of(x))
                .iter()
                .map(|&id| &g.edges[id as usize])
                .filter(|e| e.obstacle as usize == i)
        };
        let vertex = mine()
            .flat_map(|e| [e.k as usize, (e.k as usize + 1) % n])
            .filter(|&k| vs[k] == x)
            .min();
        if let Some(k) = vertex {
            out.push(poly.vertex_contact(k));
            return false;
        }
        let edge = mine()
            .filter(|e| on_segment(e.a, e.b, x))
            .map(|e| e.k as usize)
            .min();
        if let Some(k) = edge {
            out.push(poly.edge_contact(k));
            return false;
        }
        poly.locate(x) == Location::Inside
    }

    fn workspace_contacts(&self, x: DVec2, out: &mut ContactList) {
        let (lo, hi) = (self.workspace.min(), self.workspace.max());
        if x.y == lo.y {
            out.push(Contact::Sector(Dir::Axis(-1, 0), Dir::Axis(1, 0)));
        }
        if x.y == hi.y {
            out.push(Contact::Sector(Dir::Axis(1, 0), Dir::Axis(-1, 0)));
        }
        if x.x == lo.x {
            out.push(Contact::Sector(Dir::Axis(0, 1), Dir::Axis(0, -1)));
        }
        if x.x == hi.x {
            out.push(Contact::Sector(Dir::Axis(0, -1), Dir::Axis(0, 1)));
        }
    }

    /// The exact scan of pq against the obstacles: `None` when pq crosses a segment, enters a
    /// polygon's interior between contacts, or lies in one; otherwise the contacts.
    fn scan(&self, p: DVec2, q: DVec2, only: Only) -> Option<Contacts> {
        if !p.is_finite() || !q.is_finite() {
            return None;
        }
        if !self.workspace.contains(p) || !self.workspace.contains(q) {
            return None;
        }
        let seg_box = Aabb::of_segment(p, q);
        // Empty in the common case, so no allocation.
        let mut c = Contacts::default();
        if let (Only::All, Some(g)) = (only, &self.grid) {
            return self.scan_grid(g, p, q, seg_box, c);
        }
        let range = match only {
            Only::All => 0..self.obstacles.len(),
            Only::One(i) => i..i + 1,
        };
        for i in range {
            if !self.boxes[i].overlaps(&seg_box) {
                continue;
            }
            let o = &self.obstacles[i];
            let before = c.touches.len();
            for (a, b) in o.edges() {
                if !c.meet(p, q, a, b, i) {
                    return None;
                }
            }
            // A polygon the segment never touches holds it wholly inside or wholly outside.
            if c.touches.len() == before
                && let Obstacle::Planar(poly) = o
                && self.boxes[i].contains(p)
                && poly.locate(p) == Location::Inside
            {
                return None;
            }
        }
        Some(c)
    }

    /// [`World::scan`] over all obstacles through the grid: the same edge tests on the edges
    /// listed in the cells pq passes through (an edge listed in several cells is tested, and its
    /// touches recorded, more than once; `profile` removes the duplicates).
    fn scan_grid(
        &self,
        g: &Grid,
        p: DVec2,
        q: DVec2,
        seg_box: Aabb,
        mut c: Contacts,
    ) -> Option<Contacts> {
        let clear = g.segment_cells(p, q, |cell| {
            g.edges_in(cell).iter().all(|&id| {
                let e = &g.edges[id as usize];
                !Aabb::of_segment(e.a, e.b).overlaps(&seg_box)
                    || c.meet(p, q, e.a, e.b, e.obstacle as usize)
            })
        });
        if !clear {
            return None;
        }
        // A polygon the segment never touches holds it wholly inside or wholly outside.
        for &i in g.polygons_in(g.cell_of(p)) {
            let i = i as usize;
            if let Obstacle::Planar(poly) = &self.obstacles[i]
                && self.boxes[i].contains(p)
                && !c.touches.iter().any(|t| t.1 == i)
                && poly.locate(p) == Location::Inside
            {
                return None;
            }
        }
        Some(c)
    }

    /// The leg's contact runs, and whether it touches any obstacle at all; `None` when
    /// blocked between its ends.
    fn profile(&self, p: DVec2, q: DVec2, only: Only) -> Option<(LegProfile, bool)> {
        let c = self.scan(p, q, only)?;
        if p == q {
            return self.point_is_free(p).then_some((LegProfile::FREE, false));
        }
        if c.touches.is_empty() {
            return Some((LegProfile::FREE, false));
        }
        let mut touches = c.touches;
        // Exact order along pq: collinear points are ordered by x, or by y on a vertical leg.
        let along = |a: &DVec2, b: &DVec2| -> Ordering {
            let o = if p.x != q.x {
                a.x.total_cmp(&b.x)
            } else {
                a.y.total_cmp(&b.y)
            };
            if (p.x != q.x && p.x > q.x) || (p.x == q.x && p.y > q.y) {
                o.reverse()
            } else {
                o
            }
        };
        touches.sort_by(|a, b| along(&a.0, &b.0).then(a.1.cmp(&b.1)));
        touches.dedup();
        // Stations along the leg: p, every distinct interior touch point, q; with side masks.
        let mut stations: SmallVec<[(DVec2, Sides); 8]> = smallvec::smallvec![(p, Sides::BOTH)];
        let mut contacts = ContactList::new();
        let mut k = 0;
        while k < touches.len() {
            let x = touches[k].0;
            contacts.clear();
            while k < touches.len() && touches[k].0 == x {
                self.contacts_at(touches[k].1, x, &mut contacts);
                k += 1;
            }
            if x == p || x == q {
                continue;
            }
            self.workspace_contacts(x, &mut contacts);
            let mask = Junction::new(x, &contacts, false).sides(Some(p), Some(q));
            if mask.is_empty() {
                return None;
            }
            stations.push((x, mask));
        }
        stations.push((q, Sides::BOTH));
        let slides = |a: DVec2, b: DVec2| {
            c.collinear
                .iter()
                .any(|&(e0, e1)| collinear_between(e0, e1, a) && collinear_between(e0, e1, b))
        };
        // Runs: maximal chains of stations joined by sliding intervals, with their masks.
        let last = stations.len() - 1;
        let mut runs: SmallVec<[(usize, usize, Sides); 8]> = SmallVec::new();
        let (mut first, mut mask) = (0, stations[0].1);
        for w in 1..=last {
            if slides(stations[w - 1].0, stations[w].0) {
                mask &= stations[w].1;
            } else {
                runs.push((first, w - 1, mask));
                (first, mask) = (w, stations[w].1);
            }
        }
        runs.push((first, last, mask));
        if runs.iter().any(|r| r.2.is_empty()) {
            return None;
        }
        let (h, t) = (runs[0], runs[runs.len() - 1]);
        let head = (h.1 > 0).then_some(h.2);
        let profile = LegProfile {
            head,
            tail: (t.0 < last).then_some(t.2),
            through: runs.len() == 1 && head.is_some(),
        };
        Some((profile, true))
    }

    /// A leg with the direction checks at its own ends, as a standalone `reach` needs.
    fn leg_with_ends(&self, p: DVec2, q: DVec2, only: Only) -> bool {
        let Some((profile, touched)) = self.profile(p, q, only) else {
            return false;
        };
        // Untouched ends lie on no obstacle; on the workspace wall every direction toward a
        // point of the workspace is free, so nothing is left to check.
        if !touched || p == q {
            return true;
        }
        let end = |x: DVec2, from: Option<DVec2>, to: Option<DVec2>| -> Sides {
            let mut contacts = ContactList::new();
            match only {
                Only::All => {
                    self.all_contacts_at(x, &mut contacts);
                }
                Only::One(i) => {
                    if self.boxes[i].contains(x) {
                        self.contacts_at(i, x, &mut contacts);
                    }
                }
            }
            self.workspace_contacts(x, &mut contacts);
            Junction::new(x, &contacts, false).sides(from, to)
        };
        let at_p = end(p, None, Some(q));
        let at_q = end(q, Some(p), None);
        !at_p.is_empty() && !at_q.is_empty() && profile.admits(at_p, at_q)
    }
}

/// Remembered answers of one world's queries (see [`World::path_defect_memo`]), keyed by the
/// exact bits of the points. Start a new one for every world.
#[derive(Default)]
pub struct Memo {
    reach: HashMap<[u64; 4], bool, Fx>,
    legs: HashMap<[u64; 4], Option<LegProfile>, Fx>,
    free: HashMap<[u64; 2], bool, Fx>,
    junctions: HashMap<[u64; 2], Junction, Fx>,
}

impl std::fmt::Debug for Memo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Memo({} legs)", self.legs.len())
    }
}

fn key1(x: DVec2) -> [u64; 2] {
    [x.x.to_bits(), x.y.to_bits()]
}

fn key2(p: DVec2, q: DVec2) -> [u64; 4] {
    [p.x.to_bits(), p.y.to_bits(), q.x.to_bits(), q.y.to_bits()]
}

/// The memo's hasher: Fx (the default SipHash costs more than many of the answers it would
/// cache; these keys are not attacker-chosen within one plan).
type Fx = rustc_hash::FxBuildHasher;

/// The contacts at one point, stored inline.
type ContactList = SmallVec<[Contact; 8]>;

/// Touch points and collinear edges found by one leg scan.
#[derive(Default)]
struct Contacts {
    touches: SmallVec<[(DVec2, usize); 8]>,
    collinear: SmallVec<[(DVec2, DVec2); 4]>,
}

impl Contacts {
    /// Tests pq against edge ab of obstacle `i`, recording touches; false when they cross.
    #[inline]
    fn meet(&mut self, p: DVec2, q: DVec2, a: DVec2, b: DVec2, i: usize) -> bool {
        match segments_meet(p, q, a, b) {
            SegmentsMeet::Apart => {}
            SegmentsMeet::Cross => return false,
            SegmentsMeet::Touch => {
                let oa = orient(p, q, a) == Ordering::Equal;
                let ob = orient(p, q, b) == Ordering::Equal;
                if oa && on_segment(p, q, a) {
                    self.touches.push((a, i));
                }
                if ob && on_segment(p, q, b) {
                    self.touches.push((b, i));
                }
                for x in [p, q] {
                    if on_segment(a, b, x) {
                        self.touches.push((x, i));
                    }
                }
                if oa && ob {
                    self.collinear.push((a, b));
                }
            }
        }
        true
    }
}

/// How a clear leg touches obstacles, for checking it against the path around it
/// ([`World::leg_profile`]).
///
/// A *run* is a stretch of the leg that slides along obstacle edges, with the [`Sides`] to which
/// the robot could be pushed off all along it. Runs inside the leg have already been checked;
/// the ones touching the ends are kept, because the path before and after must agree with them
/// ([`LegProfile::admits`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LegProfile {
    /// The sides of the run that starts at p, if the leg slides away from p.
    head: Option<Sides>,
    /// The sides of the run that ends at q, if the leg slides into q.
    tail: Option<Sides>,
    /// One run spans the whole leg (then `head == tail`).
    through: bool,
}

impl LegProfile {
    /// A leg that slides nowhere at its ends.
    const FREE: LegProfile = LegProfile {
        head: None,
        tail: None,
        through: false,
    };

    /// Whether the leg fits the sides available where it starts (`at_p`) and ends (`at_q`),
    /// as a junction's [`Junction::sides`] gives them: each run touching an end must share a
    /// side with it.
    pub fn admits(&self, at_p: Sides, at_q: Sides) -> bool {
        match (self.head, self.tail) {
            (Some(h), _) if self.through => !(h & at_p & at_q).is_empty(),
            (h, t) => {
                h.is_none_or(|h| !(h & at_p).is_empty()) && t.is_none_or(|t| !(t & at_q).is_empty())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{Polygon, Segment};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }
    fn seg(a: (f64, f64), b: (f64, f64)) -> Obstacle {
        Obstacle::Linear(Segment::new(v(a.0, a.1), v(b.0, b.1)).unwrap())
    }
    fn poly(pts: &[(f64, f64)]) -> Obstacle {
        Obstacle::Planar(Polygon::new(pts.iter().map(|&(x, y)| v(x, y)).collect()).unwrap())
    }
    fn world(obs: Vec<Obstacle>) -> World {
        World::new(Workspace::new(v(0., 0.), v(10., 10.)).unwrap(), obs)
    }
    fn both_ways(w: &World, p: DVec2, q: DVec2) -> bool {
        let r = w.reach(p, q);
        assert_eq!(r, w.reach(q, p), "reach not symmetric for {p} {q}");
        r
    }

    #[test]
    fn reach_blocked_by_a_single_wall() {
        let w = world(vec![seg((5., 2.), (5., 8.))]);
        assert!(!both_ways(&w, v(1., 5.), v(9., 5.)));
        assert!(both_ways(&w, v(1., 9.), v(9., 9.)));
    }

    #[test]
    fn reach_through_a_segment_endpoint_is_a_graze() {
        let w = world(vec![seg((5., 2.), (5., 8.))]);
        assert!(both_ways(&w, v(1., 8.), v(9., 8.)));
        assert!(both_ways(&w, v(1., 6.), v(9., 10.)));
    }

    #[test]
    fn reach_sliding_along_a_wall_and_an_edge() {
        let w = world(vec![
            seg((5., 2.), (5., 8.)),
            poly(&[(1., 1.), (3., 1.), (3., 3.), (1., 3.)]),
        ]);
        assert!(both_ways(&w, v(5., 0.), v(5., 9.)));
        assert!(both_ways(&w, v(0., 1.), v(4., 1.)));
        assert!(both_ways(&w, v(3., 0.), v(3., 4.)));
    }

    #[test]
    fn reach_polygon_diagonal_is_blocked() {
        let w = world(vec![poly(&[(1., 1.), (3., 1.), (3., 3.), (1., 3.)])]);
        assert!(!both_ways(&w, v(1., 1.), v(3., 3.)));
        assert!(!both_ways(&w, v(0., 0.), v(4., 4.)));
        // Starting on an edge and heading inside is blocked; heading outside is not.
        assert!(!both_ways(&w, v(2., 1.), v(2., 2.)));
        assert!(both_ways(&w, v(2., 1.), v(2., 0.)));
    }

    #[test]
    fn reach_grazing_a_polygon_vertex() {
        let w = world(vec![poly(&[(2., 2.), (4., 2.), (3., 4.)])]);
        assert!(both_ways(&w, v(1., 5.), v(5., 3.)));
        assert!(!both_ways(&w, v(1., 3.), v(5., 3.)));
    }

    #[test]
    fn reach_inside_a_non_convex_polygon_notch() {
        // A U open to the top: moving inside the notch is free, across the arms is not.
        let w = world(vec![poly(&[
            (1., 1.),
            (7., 1.),
            (7., 7.),
            (5., 7.),
            (5., 3.),
            (3., 3.),
            (3., 7.),
            (1., 7.),
        ])]);
        assert!(both_ways(&w, v(4., 4.), v(4., 9.)));
        assert!(!both_ways(&w, v(4., 4.), v(8., 4.)));
        // Along the notch's mouth, vertex to vertex.
        assert!(both_ways(&w, v(3., 7.), v(5., 7.)));
        // Between two arm tops the segment passes above the notch: free.
        assert!(both_ways(&w, v(1., 7.), v(7., 7.)));
    }

    #[test]
    fn reach_whole_segment_inside_a_polygon_is_blocked() {
        let w = world(vec![poly(&[(1., 1.), (6., 1.), (6., 6.), (1., 6.)])]);
        assert!(!both_ways(&w, v(2., 2.), v(3., 3.)));
        assert!(!w.point_is_free(v(2., 2.)));
    }

    #[test]
    fn reach_between_polygons_touching_at_a_corner_is_blocked() {
        let w = world(vec![
            poly(&[(2., 2.), (4., 2.), (4., 4.), (2., 4.)]),
            poly(&[(4., 4.), (6., 4.), (6., 6.), (4., 6.)]),
        ]);
        assert!(!both_ways(&w, v(3., 5.), v(5., 3.)));
        assert!(!both_ways(&w, v(1., 7.), v(7., 1.)));
        // The shared corner can be reached, and left again on the same side.
        assert!(both_ways(&w, v(3., 7.), v(4., 4.)));
        assert_eq!(w.path_defect(&[v(3., 7.), v(4., 4.), v(1., 5.)]), None);
        assert_eq!(
            w.path_defect(&[v(3., 7.), v(4., 4.), v(5., 1.)]),
            Some(Defect::Turn(1))
        );
    }

    #[test]
    fn reach_through_the_joint_of_a_polyline_wall_is_blocked() {
        let w = world(vec![seg((2., 5.), (5., 5.)), seg((5., 5.), (8., 5.))]);
        assert!(!both_ways(&w, v(5., 1.), v(5., 9.)));
        assert!(!both_ways(&w, v(4., 1.), v(6., 9.)));
        // Sliding along the joined wall is allowed.
        assert!(both_ways(&w, v(1., 5.), v(9., 5.)));
    }

    #[test]
    fn reach_at_a_t_junction_only_on_the_open_side() {
        // Wall along y = 5, a stem going up from (5, 5).
        let w = world(vec![seg((2., 5.), (8., 5.)), seg((5., 5.), (5., 8.))]);
        assert!(both_ways(&w, v(1., 5.), v(9., 5.)));
        assert!(!both_ways(&w, v(4., 7.), v(6., 3.)));
    }

    #[test]
    fn reach_wall_touching_the_workspace_boundary_seals_it() {
        let w = world(vec![seg((5., 0.), (5., 6.))]);
        assert!(!both_ways(&w, v(1., 0.), v(9., 0.)));
        assert!(both_ways(&w, v(1., 10.), v(9., 10.)));
        assert!(!both_ways(&w, v(1., 1.), v(11., 1.)));
    }

    #[test]
    fn reach_overlapping_obstacles_block_what_either_blocks() {
        let w = world(vec![
            poly(&[(2., 2.), (5., 2.), (5., 5.), (2., 5.)]),
            poly(&[(4., 4.), (7., 4.), (7., 7.), (4., 7.)]),
        ]);
        // From a vertex of one square that lies inside the other.
        assert!(!both_ways(&w, v(5., 5.), v(5., 9.)));
        assert!(!w.point_is_free(v(5., 4.5)));
        assert!(both_ways(&w, v(1., 9.), v(9., 9.)));
    }

    #[test]
    fn path_defect_finds_a_turn_between_touching_walls() {
        let w = world(vec![seg((2., 5.), (5., 5.)), seg((5., 5.), (5., 8.))]);
        // Legs that each only touch the joint, but together pass through it.
        let bad = [v(4., 7.), v(5., 5.), v(6., 4.)];
        assert_eq!(w.path_defect(&bad), Some(Defect::Turn(1)));
        let good = [v(6., 4.), v(5., 5.), v(6., 7.)];
        assert_eq!(w.path_defect(&good), None);
    }

    #[test]
    fn sliding_along_a_wall_cannot_switch_sides() {
        // Found by proptest: B ends on A's interior at (9, 6), A meets the right wall at
        // (10, 5), B starts in the corner (0, 0); the region holding (8, 0) is sealed. The
        // path slid along A on its lower side and left at (10, 5) on its upper side.
        let w = World::new(
            Workspace::new(v(0., 0.), v(10., 10.)).unwrap(),
            vec![seg((10., 5.), (7., 8.)), seg((0., 0.), (9., 6.))],
        );
        let sneaky = [v(8., 0.), v(9., 6.), v(10., 5.), v(7.5, 8.)];
        assert!(w.path_defect(&sneaky).is_some());
        // Each leg alone is fine: the defect lies in how they join.
        assert!(sneaky.windows(2).all(|l| w.reach(l[0], l[1])));
        // One leg sliding from a T-stem on one side to a T-stem on the other is blocked.
        let t = world(vec![
            seg((2., 5.), (8., 5.)),
            seg((4., 5.), (4., 8.)),
            seg((6., 5.), (6., 2.)),
        ]);
        assert!(!both_ways(&t, v(1., 5.), v(9., 5.)));
        assert!(both_ways(&t, v(1., 5.), v(5., 5.)));
    }
}
