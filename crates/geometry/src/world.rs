//! The static world: a workspace and its obstacles, with the paper's `reach(p, q)`.
//!
//! Here are the world and the questions it answers. How a leg or a point is tested against
//! the obstacles (the query engine: contact scans and leg profiles) is in `query`; path
//! metrics and the path check in `path`; remembered answers in `memo`.

mod memo;
mod path;
mod query;

pub use memo::Memo;
pub use path::{Defect, PathFacts, dis, path_length, ratio};
pub use query::LegProfile;

use crate::grid::Grid;
use crate::junction::Junction;
use crate::shapes::{Aabb, Location, Obstacle, Workspace};
use glam::DVec2;
use memo::{Memoised, key2};
use path::{Direct, defect};
use query::{ContactList, Only};
use smallvec::SmallVec;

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
            Obstacle::Polygon(poly) => {
                self.boxes[i].contains(x) && poly.locate(x) == Location::Inside
            }
            Obstacle::Segment(_) => false,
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
        // Strictly inside an obstacle nothing is free: the other contacts are not needed.
        let solid = self.all_contacts_at(x, &mut contacts, true) || !self.workspace.contains(x);
        self.workspace_contacts(x, &mut contacts);
        Junction::new(x, &contacts, solid)
    }

    /// Records the contacts of every obstacle at `x`; returns true when `x` is strictly inside
    /// one of them, at once when `until_solid` (the contacts then stop there).
    fn all_contacts_at(&self, x: DVec2, out: &mut ContactList, until_solid: bool) -> bool {
        let mut solid = false;
        let Some(g) = &self.grid else {
            for (i, b) in self.boxes.iter().enumerate() {
                if b.contains(x) && self.contacts_at(i, x, out) {
                    solid = true;
                    if until_solid {
                        return true;
                    }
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
            .filter(|&i| matches!(self.obstacles[i as usize], Obstacle::Segment(_)))
            .chain(g.polygons_in(cell).iter().copied())
            .filter(|&i| self.boxes[i as usize].contains(x))
            .collect();
        near.sort_unstable();
        near.dedup();
        for i in near {
            if self.contacts_at(i as usize, x, out) {
                solid = true;
                if until_solid {
                    return true;
                }
            }
        }
        solid
    }

    /// The first defect of a polyline path, or `None` when the robot can follow it: every
    /// vertex is free, every leg is clear between its ends, and along every run of contact with
    /// obstacles (sliding along walls and edges, through the path's own vertices) the path can
    /// be pushed off to one consistent side into free space. Where a run turns straight back,
    /// that side is the one the hairpin stays on ([`Passage`](crate::Passage)); a repeated
    /// vertex is no motion and joins the legs on either side of it.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{Polygon, Segment};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }
    fn seg(a: (f64, f64), b: (f64, f64)) -> Obstacle {
        Obstacle::Segment(Segment::new(v(a.0, a.1), v(b.0, b.1)).unwrap())
    }
    fn poly(pts: &[(f64, f64)]) -> Obstacle {
        Obstacle::Polygon(Polygon::new(pts.iter().map(|&(x, y)| v(x, y)).collect()).unwrap())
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
