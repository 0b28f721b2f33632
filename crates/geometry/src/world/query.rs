//! The query engine: how a point, a leg and a junction are tested against the obstacles
//! (contact scans, over the grid in large worlds, and the profile of a leg's contacts).

use super::World;
use crate::grid::Grid;
use crate::junction::{Contact, Dir, Junction, Sides};
use crate::predicates::{SegmentsMeet, collinear_between, on_segment, orient, segments_meet};
use crate::shapes::{Aabb, Location, Obstacle, Polygon};
use glam::DVec2;
use smallvec::SmallVec;
use std::cmp::Ordering;

/// Which obstacles a leg test considers.
#[derive(Clone, Copy)]
pub(super) enum Only {
    All,
    One(usize),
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
    pub(super) fn contacts_at(&self, i: usize, x: DVec2, out: &mut ContactList) -> bool {
        match &self.obstacles[i] {
            Obstacle::Segment(s) => {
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
            Obstacle::Polygon(poly) if self.grid.is_some() => {
                self.polygon_contacts(i, poly, x, out)
            }
            Obstacle::Polygon(poly) => match poly.contact_at(x) {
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

    pub(super) fn workspace_contacts(&self, x: DVec2, out: &mut ContactList) {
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
                && let Obstacle::Polygon(poly) = o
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
            if let Obstacle::Polygon(poly) = &self.obstacles[i]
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
    pub(super) fn profile(&self, p: DVec2, q: DVec2, only: Only) -> Option<(LegProfile, bool)> {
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
    pub(super) fn leg_with_ends(&self, p: DVec2, q: DVec2, only: Only) -> bool {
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
                    self.all_contacts_at(x, &mut contacts, false);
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

/// The contacts at one point, stored inline.
pub(super) type ContactList = SmallVec<[Contact; 8]>;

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
    pub(super) head: Option<Sides>,
    /// The sides of the run that ends at q, if the leg slides into q.
    pub(super) tail: Option<Sides>,
    /// One run spans the whole leg (then `head == tail`).
    pub(super) through: bool,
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
