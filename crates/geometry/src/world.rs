//! The static world: a workspace and its obstacles, with the paper's `reach(p, q)`.

use crate::junction::{Contact, Dir, Junction};
use crate::predicates::{SegmentsMeet, on_segment, orient, segments_meet};
use crate::shapes::{Aabb, Location, Obstacle, Workspace};
use glam::DVec2;
use std::cmp::Ordering;

/// The paper's `dis(p, q)`: the Euclidean distance.
#[inline]
pub fn dis(p: DVec2, q: DVec2) -> f64 {
    p.distance(q)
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

/// A workspace with obstacles: the input of every planner.
#[derive(Debug, Clone)]
pub struct World {
    workspace: Workspace,
    obstacles: Vec<Obstacle>,
    boxes: Vec<Aabb>,
}

impl World {
    /// A world of validated obstacles. Obstacles may touch, overlap, or reach outside the
    /// workspace.
    pub fn new(workspace: Workspace, obstacles: Vec<Obstacle>) -> World {
        let boxes = obstacles.iter().map(Obstacle::aabb).collect();
        World {
            workspace,
            obstacles,
            boxes,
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
        x.is_finite()
            && self.workspace.contains(x)
            && self.obstacles.iter().zip(&self.boxes).all(|(o, b)| match o {
                Obstacle::Planar(poly) if b.contains(x) => poly.locate(x) != Location::Inside,
                _ => true,
            })
    }

    /// The obstacle (by index) that holds `x` strictly inside, if any.
    pub fn obstacle_containing(&self, x: DVec2) -> Option<usize> {
        self.obstacles
            .iter()
            .zip(&self.boxes)
            .position(|(o, b)| match o {
                Obstacle::Planar(poly) => b.contains(x) && poly.locate(x) == Location::Inside,
                Obstacle::Linear(_) => false,
            })
    }

    /// The paper's `reach(p, q)`: whether the robot can move straight from `p` to `q`.
    ///
    /// True iff the closed segment pq stays in the workspace, crosses no segment obstacle, never
    /// enters the open interior of a polygon, and never passes between obstacles that touch
    /// (including the workspace wall). Grazing a vertex and sliding along an edge are allowed.
    /// Every decision is exact.
    pub fn reach(&self, p: DVec2, q: DVec2) -> bool {
        self.leg(p, q, true, Only::All)
    }

    /// Like [`World::reach`], but without the direction checks at `p` and `q` themselves, for
    /// callers (the visibility graph) that check those directions against a known free wedge.
    pub fn reach_interior(&self, p: DVec2, q: DVec2) -> bool {
        self.leg(p, q, false, Only::All)
    }

    /// Whether obstacle `i` on its own (with the workspace wall) blocks the segment pq.
    pub fn blocks(&self, i: usize, p: DVec2, q: DVec2) -> bool {
        !self.leg(p, q, true, Only::One(i))
    }

    /// The free wedges around `x`, from every obstacle touching it and the workspace wall.
    pub fn junction(&self, x: DVec2) -> Junction {
        let mut contacts = Vec::new();
        let mut solid = !self.workspace.contains(x);
        for (i, b) in self.boxes.iter().enumerate() {
            if b.contains(x) {
                solid |= self.contacts_at(i, x, &mut contacts);
            }
        }
        self.workspace_contacts(x, &mut contacts);
        Junction::new(x, &contacts, solid)
    }

    /// The first defect of a polyline path, or `None` when the robot can follow it: every
    /// vertex is free, every leg passes [`World::reach`], and at every interior vertex the path
    /// stays within one free wedge.
    pub fn path_defect(&self, path: &[DVec2]) -> Option<Defect> {
        if let Some(i) = path.iter().position(|&x| !self.point_is_free(x)) {
            return Some(Defect::Vertex(i));
        }
        for i in 0..path.len().saturating_sub(1) {
            if !self.reach(path[i], path[i + 1]) {
                return Some(Defect::Leg(i));
            }
        }
        for i in 1..path.len().saturating_sub(1) {
            if !self.turn_is_free(path[i - 1], path[i], path[i + 1]) {
                return Some(Defect::Turn(i));
            }
        }
        None
    }

    /// Whether a path arriving at `x` from `a` may leave toward `b`.
    pub fn turn_is_free(&self, a: DVec2, x: DVec2, b: DVec2) -> bool {
        if a == x || b == x {
            return true;
        }
        let j = self.junction(x);
        j.is_open() || j.admits_pair(Dir::Toward(a), Dir::Toward(b))
    }

    /// Records the contacts of obstacle `i` at `x`; returns true when `x` is strictly inside it.
    fn contacts_at(&self, i: usize, x: DVec2, out: &mut Vec<Contact>) -> bool {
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
            Obstacle::Planar(poly) => {
                if let Some(k) = poly.vertices().iter().position(|&v| v == x) {
                    let (prev, next) = poly.ccw_neighbours(k);
                    out.push(Contact::Sector(Dir::Toward(next), Dir::Toward(prev)));
                    return false;
                }
                for k in 0..poly.vertices().len() {
                    let (a, b) = poly.ccw_edge(k);
                    if on_segment(a, b, x) {
                        out.push(Contact::Sector(Dir::Toward(b), Dir::Toward(a)));
                        return false;
                    }
                }
                poly.locate(x) == Location::Inside
            }
        }
    }

    fn workspace_contacts(&self, x: DVec2, out: &mut Vec<Contact>) {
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

    fn leg(&self, p: DVec2, q: DVec2, check_ends: bool, only: Only) -> bool {
        if !p.is_finite() || !q.is_finite() {
            return false;
        }
        if !self.workspace.contains(p) || !self.workspace.contains(q) {
            return false;
        }
        if p == q {
            return self.point_is_free(p);
        }
        let seg_box = Aabb::of_segment(p, q);
        // (touch point, obstacle) pairs; empty in the common case, so no allocation.
        let mut touches: Vec<(DVec2, usize)> = Vec::new();
        let range = match only {
            Only::All => 0..self.obstacles.len(),
            Only::One(i) => i..i + 1,
        };
        for i in range {
            if !self.boxes[i].overlaps(&seg_box) {
                continue;
            }
            let o = &self.obstacles[i];
            let before = touches.len();
            for (a, b) in o.edges() {
                match segments_meet(p, q, a, b) {
                    SegmentsMeet::Apart => {}
                    SegmentsMeet::Cross => return false,
                    SegmentsMeet::Touch => {
                        for x in [a, b] {
                            if orient(p, q, x) == Ordering::Equal && on_segment(p, q, x) {
                                touches.push((x, i));
                            }
                        }
                        for x in [p, q] {
                            if on_segment(a, b, x) {
                                touches.push((x, i));
                            }
                        }
                    }
                }
            }
            // A polygon the segment never touches holds it wholly inside or wholly outside.
            if touches.len() == before
                && let Obstacle::Planar(poly) = o
                && self.boxes[i].contains(p)
                && poly.locate(p) == Location::Inside
            {
                return false;
            }
        }
        if touches.is_empty() {
            return true;
        }
        touches.sort_by(|a, b| {
            (a.0.x.total_cmp(&b.0.x))
                .then(a.0.y.total_cmp(&b.0.y))
                .then(a.1.cmp(&b.1))
        });
        touches.dedup();
        let mut contacts = Vec::new();
        let mut k = 0;
        while k < touches.len() {
            let x = touches[k].0;
            let mut end = k;
            contacts.clear();
            while end < touches.len() && touches[end].0 == x {
                self.contacts_at(touches[end].1, x, &mut contacts);
                end += 1;
            }
            k = end;
            let at_p = x == p;
            let at_q = x == q;
            if (at_p || at_q) && !check_ends {
                continue;
            }
            self.workspace_contacts(x, &mut contacts);
            let j = Junction::new(x, &contacts, false);
            let ok = if at_p {
                j.admits(Dir::Toward(q))
            } else if at_q {
                j.admits(Dir::Toward(p))
            } else {
                j.admits_pair(Dir::Toward(p), Dir::Toward(q))
            };
            if !ok {
                return false;
            }
        }
        true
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
        let w = world(vec![seg((5., 2.), (5., 8.)), poly(&[(1., 1.), (3., 1.), (3., 3.), (1., 3.)])]);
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
}
