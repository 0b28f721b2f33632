//! Segments, simple polygons, obstacles and the workspace rectangle, each validated on
//! construction so that the rest of the crate can rely on their invariants.

use crate::junction::{Contact, Dir, Junction};
use crate::predicates::{SegmentsMeet, collinear_between, on_segment, orient, segments_meet};
use glam::DVec2;
use std::cmp::Ordering;
use std::fmt;

/// An axis-aligned bounding box, used for cheap rejection before any exact test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Lower-left corner.
    pub min: DVec2,
    /// Upper-right corner.
    pub max: DVec2,
}

impl Aabb {
    /// The smallest box holding every point (`points` must be non-empty).
    pub fn of(points: &[DVec2]) -> Aabb {
        let mut b = Aabb {
            min: points[0],
            max: points[0],
        };
        for &p in &points[1..] {
            b.min = b.min.min(p);
            b.max = b.max.max(p);
        }
        b
    }

    /// The box of the segment pq.
    #[inline]
    pub fn of_segment(p: DVec2, q: DVec2) -> Aabb {
        Aabb {
            min: p.min(q),
            max: p.max(q),
        }
    }

    /// Whether the closed boxes share a point.
    #[inline]
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }

    /// Whether the closed box holds `p`.
    #[inline]
    pub fn contains(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}

/// Why a shape or workspace was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeError {
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the offending vertex.
        vertex: usize,
    },
    /// A segment whose endpoints coincide.
    ZeroLengthSegment,
    /// A polygon needs at least three vertices.
    TooFewVertices {
        /// How many were given.
        got: usize,
    },
    /// Two consecutive polygon vertices coincide.
    ZeroLengthEdge {
        /// Index of the edge (from vertex `edge` to vertex `edge + 1`).
        edge: usize,
    },
    /// All polygon vertices lie on one line.
    ZeroArea,
    /// Two polygon edges meet where they should not (cross, touch or overlap).
    EdgesCross {
        /// The lower edge index.
        a: usize,
        /// The higher edge index.
        b: usize,
    },
    /// The workspace rectangle is empty, inverted or not finite.
    BadWorkspace,
}

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShapeError::NonFinite { vertex } => {
                write!(f, "vertices[{vertex}] is not a finite number")
            }
            ShapeError::ZeroLengthSegment => write!(f, "segment has zero length"),
            ShapeError::TooFewVertices { got } => {
                write!(f, "polygon needs at least 3 vertices, got {got}")
            }
            ShapeError::ZeroLengthEdge { edge } => {
                write!(f, "polygon edge {edge} has zero length (repeated vertex)")
            }
            ShapeError::ZeroArea => write!(f, "polygon has zero area (all vertices collinear)"),
            ShapeError::EdgesCross { a, b } => write!(f, "polygon edges {a} and {b} cross"),
            ShapeError::BadWorkspace => {
                write!(f, "workspace needs finite min < max in both coordinates")
            }
        }
    }
}

impl std::error::Error for ShapeError {}

fn check_finite(points: &[DVec2]) -> Result<(), ShapeError> {
    match points.iter().position(|p| !p.is_finite()) {
        Some(vertex) => Err(ShapeError::NonFinite { vertex }),
        None => Ok(()),
    }
}

/// A line segment: the paper's linear obstacle (set L).
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    ends: [DVec2; 2],
}

impl Segment {
    /// A segment between two distinct finite points.
    pub fn new(a: DVec2, b: DVec2) -> Result<Segment, ShapeError> {
        check_finite(&[a, b])?;
        if a == b {
            return Err(ShapeError::ZeroLengthSegment);
        }
        Ok(Segment { ends: [a, b] })
    }

    /// The two endpoints, as given.
    pub fn ends(&self) -> &[DVec2; 2] {
        &self.ends
    }
}

/// A simple polygon (no two edges meet except consecutive ones at their shared vertex): the
/// paper's planar obstacle (set S). Convex or not, clockwise or counter-clockwise.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    vertices: Vec<DVec2>,
    ccw: bool,
    /// Every turn bends one way (or goes straight): a function of the vertices alone, kept
    /// because [`Polygon::locate`] is the inner loop of every junction on such a polygon.
    convex: bool,
}

impl Polygon {
    /// Validates and builds a polygon. The vertex order is kept as given.
    ///
    /// Validation is exact (orientation predicates) and costs O(n²) edge pairs, which is
    /// nothing for the obstacle sizes path planning uses.
    pub fn new(vertices: Vec<DVec2>) -> Result<Polygon, ShapeError> {
        check_finite(&vertices)?;
        let n = vertices.len();
        if n < 3 {
            return Err(ShapeError::TooFewVertices { got: n });
        }
        for i in 0..n {
            if vertices[i] == vertices[(i + 1) % n] {
                return Err(ShapeError::ZeroLengthEdge { edge: i });
            }
        }
        let a = vertices[0];
        let b = vertices[1];
        if vertices[2..]
            .iter()
            .all(|&c| orient(a, b, c) == Ordering::Equal)
        {
            return Err(ShapeError::ZeroArea);
        }
        for i in 0..n {
            let (a0, a1) = (vertices[i], vertices[(i + 1) % n]);
            for j in (i + 1)..n {
                let (b0, b1) = (vertices[j], vertices[(j + 1) % n]);
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let bad = if adjacent {
                    // Consecutive edges share one vertex; they are bad only if they fold back
                    // onto each other (a zero-angle spike).
                    let (shared, p, q) = if j == i + 1 {
                        (a1, a0, b1)
                    } else {
                        (a0, a1, b0)
                    };
                    orient(p, shared, q) == Ordering::Equal
                        && (collinear_between(shared, p, q) || collinear_between(shared, q, p))
                } else {
                    segments_meet(a0, a1, b0, b1) != SegmentsMeet::Apart
                };
                if bad {
                    return Err(ShapeError::EdgesCross { a: i, b: j });
                }
            }
        }
        let ccw = is_ccw(&vertices);
        let convex = turns_one_way(&vertices, ccw);
        Ok(Polygon {
            vertices,
            ccw,
            convex,
        })
    }

    /// The convex hull of `points` as a polygon, or `None` when the points are collinear
    /// (fewer than three corners). O(n log n): a hull needs no O(n²) simplicity check, only
    /// that its monotone chain turned left at every corner, which it did by construction.
    pub fn hull_of(points: Vec<DVec2>) -> Option<Polygon> {
        let vertices = crate::hull::convex_hull(points);
        if vertices.len() < 3 {
            return None;
        }
        let convex = turns_one_way(&vertices, true);
        Some(Polygon {
            vertices,
            ccw: true,
            convex,
        })
    }

    /// The vertices, in the order given.
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// Whether the vertices were given counter-clockwise.
    pub fn is_ccw(&self) -> bool {
        self.ccw
    }

    /// The neighbours of vertex `i` in counter-clockwise order: (previous, next), so that the
    /// interior lies to the left of previous → vertex → next.
    pub fn ccw_neighbours(&self, i: usize) -> (DVec2, DVec2) {
        let n = self.vertices.len();
        let prev = self.vertices[(i + n - 1) % n];
        let next = self.vertices[(i + 1) % n];
        if self.ccw { (prev, next) } else { (next, prev) }
    }

    /// Edge `i` directed counter-clockwise (interior on its left).
    pub fn ccw_edge(&self, i: usize) -> (DVec2, DVec2) {
        let n = self.vertices.len();
        let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
        if self.ccw { (a, b) } else { (b, a) }
    }

    /// The polygon's presence at its vertex `k`: the interior sector, counter-clockwise from
    /// the next vertex to the previous one.
    pub(crate) fn vertex_contact(&self, k: usize) -> Contact {
        let (prev, next) = self.ccw_neighbours(k);
        Contact::Sector(Dir::Toward(next), Dir::Toward(prev))
    }

    /// The polygon's presence at a point inside its edge `k`: the interior half-plane,
    /// counter-clockwise from the edge's end to its start.
    pub(crate) fn edge_contact(&self, k: usize) -> Contact {
        let (a, b) = self.ccw_edge(k);
        Contact::Sector(Dir::Toward(b), Dir::Toward(a))
    }

    /// The polygon's presence at a boundary point `x`: at the first vertex equal to `x`, else
    /// on the first edge holding it; `None` off the boundary.
    pub(crate) fn contact_at(&self, x: DVec2) -> Option<Contact> {
        if let Some(k) = self.vertices.iter().position(|&v| v == x) {
            return Some(self.vertex_contact(k));
        }
        (0..self.vertices.len()).find_map(|k| {
            let (a, b) = self.ccw_edge(k);
            on_segment(a, b, x).then(|| self.edge_contact(k))
        })
    }

    /// Where `x` lies relative to the polygon, decided exactly (winding number on orient2d).
    pub fn locate(&self, x: DVec2) -> Location {
        if self.convex {
            return self.locate_convex(x);
        }
        self.locate_winding(x)
    }

    /// [`Polygon::locate`] for any simple polygon, by the winding number.
    fn locate_winding(&self, x: DVec2) -> Location {
        let n = self.vertices.len();
        let mut winding = 0i32;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            if on_segment(a, b, x) {
                return Location::Boundary;
            }
            if a.y <= x.y {
                if b.y > x.y && orient(a, b, x) == Ordering::Greater {
                    winding += 1;
                }
            } else if b.y <= x.y && orient(a, b, x) == Ordering::Less {
                winding -= 1;
            }
        }
        if winding != 0 {
            Location::Inside
        } else {
            Location::Outside
        }
    }

    /// [`Polygon::locate`] for a convex polygon, the same answer from one orientation a
    /// vertex, stopping at the first edge with `x` strictly outside it: with none, `x` lies in
    /// the closed polygon, where the line of an edge meets only the boundary.
    fn locate_convex(&self, x: DVec2) -> Location {
        let outside = if self.ccw {
            Ordering::Less
        } else {
            Ordering::Greater
        };
        let n = self.vertices.len();
        let mut on_a_line = false;
        for i in 0..n {
            let o = orient(self.vertices[i], self.vertices[(i + 1) % n], x);
            if o == outside {
                return Location::Outside;
            }
            on_a_line |= o == Ordering::Equal;
        }
        if on_a_line {
            Location::Boundary
        } else {
            Location::Inside
        }
    }

    /// Whether every turn bends the same way (or goes straight).
    pub fn is_convex(&self) -> bool {
        self.convex
    }

    /// This polygon moved rigidly: rotated by `angle` about `pivot`, then translated by
    /// `shift`.
    ///
    /// A rigid motion keeps the shape, but the moved vertices are rounded, so the orientation
    /// is decided again from them (O(n), exact) rather than copied. Simplicity is not
    /// re-validated (O(n²) on every pose would dominate the dynamic loop): rounding moves each
    /// vertex by an ulp or so, and every query here stays well-defined (no panic) on a polygon
    /// whose edges touch after rounding.
    pub fn moved(&self, pivot: DVec2, angle: f64, shift: DVec2) -> Polygon {
        let vertices: Vec<DVec2> = self
            .vertices
            .iter()
            .map(|&v| rigid(v, pivot, angle, shift))
            .collect();
        let ccw = is_ccw(&vertices);
        let convex = turns_one_way(&vertices, ccw);
        Polygon {
            vertices,
            ccw,
            convex,
        }
    }

    /// The centroid of the enclosed area (the reference point for rigid motion). A polygon so
    /// thin that its area rounds to zero in floating point (exactly valid, but with coordinates
    /// far larger than its width) gets the mean of its vertices instead, so the point is
    /// always finite.
    pub fn centroid(&self) -> DVec2 {
        let c = self.area_centroid();
        if c.is_finite() {
            return c;
        }
        let n = self.vertices.len() as f64;
        self.vertices
            .iter()
            .fold(DVec2::ZERO, |acc, &v| acc + v / n)
    }

    fn area_centroid(&self) -> DVec2 {
        let n = self.vertices.len();
        let o = self.vertices[0];
        let (mut area2, mut c) = (0.0, DVec2::ZERO);
        for i in 0..n {
            let a = self.vertices[i] - o;
            let b = self.vertices[(i + 1) % n] - o;
            let cr = a.perp_dot(b);
            area2 += cr;
            c += (a + b) * cr;
        }
        o + c / (3.0 * area2)
    }
}

/// Whether a closed polyline (at least three vertices) runs counter-clockwise.
///
/// The lowest (then leftmost) vertex is convex, so its turn gives the orientation exactly; if
/// rounding has made that turn collinear, the sign of the shoelace area decides.
/// Whether no turn of `vertices` bends against the orientation (`ccw` or not); a simple
/// polygon that passes is convex.
fn turns_one_way(vertices: &[DVec2], ccw: bool) -> bool {
    let against = if ccw {
        Ordering::Less
    } else {
        Ordering::Greater
    };
    let n = vertices.len();
    (0..n).all(|i| orient(vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]) != against)
}

fn is_ccw(vertices: &[DVec2]) -> bool {
    let n = vertices.len();
    let lo = (0..n)
        .min_by(|&i, &j| {
            let (p, q) = (vertices[i], vertices[j]);
            p.y.total_cmp(&q.y).then(p.x.total_cmp(&q.x))
        })
        .unwrap_or(0);
    match orient(
        vertices[(lo + n - 1) % n],
        vertices[lo],
        vertices[(lo + 1) % n],
    ) {
        Ordering::Greater => true,
        Ordering::Less => false,
        Ordering::Equal => {
            let o = vertices[0];
            let area2: f64 = (0..n)
                .map(|i| (vertices[i] - o).perp_dot(vertices[(i + 1) % n] - o))
                .sum();
            area2 > 0.0
        }
    }
}

/// `v` rotated by `angle` about `pivot`, then translated by `shift`.
#[inline]
pub fn rigid(v: DVec2, pivot: DVec2, angle: f64, shift: DVec2) -> DVec2 {
    if angle == 0.0 {
        return v + shift;
    }
    pivot + DVec2::from_angle(angle).rotate(v - pivot) + shift
}

/// Where a point lies relative to a closed region.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// Strictly inside.
    Inside,
    /// On the boundary.
    Boundary,
    /// Strictly outside.
    Outside,
}

/// An obstacle: a segment (the paper's linear obstacles, its set L) or a simple polygon (its
/// planar obstacles, set S).
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacle {
    /// A wall of zero thickness.
    Segment(Segment),
    /// A solid simple polygon.
    Polygon(Polygon),
}

impl Obstacle {
    /// The vertices (a segment's two endpoints, or a polygon's corners), as given.
    pub fn vertices(&self) -> &[DVec2] {
        match self {
            Obstacle::Segment(s) => s.ends(),
            Obstacle::Polygon(p) => p.vertices(),
        }
    }

    /// The reference point of rigid motion: a polygon's area centroid, a segment's midpoint.
    pub fn reference_point(&self) -> DVec2 {
        match self {
            Obstacle::Segment(s) => (s.ends[0] + s.ends[1]) * 0.5,
            Obstacle::Polygon(p) => p.centroid(),
        }
    }

    /// This obstacle moved rigidly (see [`Polygon::moved`]). A segment's endpoints stay
    /// distinct under rotation and translation.
    pub fn moved(&self, pivot: DVec2, angle: f64, shift: DVec2) -> Obstacle {
        match self {
            Obstacle::Segment(s) => Obstacle::Segment(Segment {
                ends: s.ends.map(|v| rigid(v, pivot, angle, shift)),
            }),
            Obstacle::Polygon(p) => Obstacle::Polygon(p.moved(pivot, angle, shift)),
        }
    }

    /// Whether a point moving straight from `a` to `b` would hit this obstacle: cross a
    /// segment at a single interior point, or be strictly inside a polygon at some instant.
    /// Grazing a vertex and sliding along an edge do not count. Exact.
    pub fn collides(&self, a: DVec2, b: DVec2) -> bool {
        match self {
            Obstacle::Segment(s) => {
                segments_meet(a, b, s.ends[0], s.ends[1]) == SegmentsMeet::Cross
            }
            Obstacle::Polygon(poly) => {
                let n = poly.vertices.len();
                let mut touched = false;
                for k in 0..n {
                    let (e0, e1) = (poly.vertices[k], poly.vertices[(k + 1) % n]);
                    match segments_meet(a, b, e0, e1) {
                        SegmentsMeet::Cross => return true,
                        SegmentsMeet::Touch => touched = true,
                        SegmentsMeet::Apart => {}
                    }
                }
                if !touched || a == b {
                    return poly.locate(a) == Location::Inside;
                }
                // Every contact point: the directions toward a and b must not point inside.
                let on_ab =
                    |x: DVec2| orient(a, b, x) == Ordering::Equal && collinear_between(a, b, x);
                let points = poly
                    .vertices
                    .iter()
                    .copied()
                    .filter(|&v| on_ab(v))
                    .chain([a, b]);
                for x in points {
                    let Some(c) = poly.contact_at(x) else {
                        continue;
                    };
                    let j = Junction::new(x, &[c], false);
                    if (x != a && !j.admits(a)) || (x != b && !j.admits(b)) {
                        return true;
                    }
                }
                false
            }
        }
    }

    /// The bounding box.
    pub fn aabb(&self) -> Aabb {
        Aabb::of(self.vertices())
    }

    /// The number of edges: 1 for a segment, n for a polygon.
    pub fn edge_count(&self) -> usize {
        match self {
            Obstacle::Segment(_) => 1,
            Obstacle::Polygon(p) => p.vertices().len(),
        }
    }

    /// Edge `i` as its two endpoints.
    #[inline]
    pub fn edge(&self, i: usize) -> (DVec2, DVec2) {
        let v = self.vertices();
        (v[i], v[(i + 1) % v.len()])
    }

    /// The edges as endpoint pairs.
    pub fn edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        (0..self.edge_count()).map(move |i| self.edge(i))
    }
}

/// The bounded rectangular workspace the robot may not leave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    min: DVec2,
    max: DVec2,
}

impl Workspace {
    /// A workspace with finite corners and positive extent in both coordinates.
    pub fn new(min: DVec2, max: DVec2) -> Result<Workspace, ShapeError> {
        if !min.is_finite() || !max.is_finite() || min.x >= max.x || min.y >= max.y {
            return Err(ShapeError::BadWorkspace);
        }
        Ok(Workspace { min, max })
    }

    /// Lower-left corner.
    pub fn min(&self) -> DVec2 {
        self.min
    }

    /// Upper-right corner.
    pub fn max(&self) -> DVec2 {
        self.max
    }

    /// Whether the closed rectangle holds `p`.
    #[inline]
    pub fn contains(&self, p: DVec2) -> bool {
        Aabb {
            min: self.min,
            max: self.max,
        }
        .contains(p)
    }

    /// The nearest point of the closed rectangle: `p` itself when it is inside. For points
    /// computed by interpolation, which can land an ulp outside a wall they were aimed at.
    #[inline]
    pub fn clamp(&self, p: DVec2) -> DVec2 {
        p.clamp(self.min, self.max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<DVec2> {
        v.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
    }

    /// The convex shortcut of `locate` answers what the winding number answers, on the
    /// boundary (vertices, edge points, collinear runs) and off it, for either orientation,
    /// moved polygons included; and a non-convex polygon is never taken for convex.
    #[test]
    fn locate_on_a_convex_polygon_is_the_winding_numbers_answer() {
        let lattice = |k: i32| (-2 * k..=2 * k).map(move |i| f64::from(i) * 0.5);
        let shapes = [
            pts(&[(0., 0.), (4., 0.), (4., 3.), (0., 3.)]),
            pts(&[(0., 0.), (0., 3.), (4., 3.), (4., 0.)]),
            pts(&[(0., 0.), (2., 0.), (4., 0.), (4., 2.), (2., 4.), (0., 2.)]),
            pts(&[(1., -2.), (3., 1.), (-1., 3.), (-3., 0.5)]),
            pts(&[(-3., -3.), (3., -1.), (0., 3.)]),
        ];
        let mut checked = 0;
        for vs in shapes {
            let p = Polygon::new(vs).unwrap();
            assert!(p.is_convex());
            let moved = p.moved(DVec2::new(0.5, 0.5), 0.3, DVec2::new(1.0, -0.5));
            let hull = Polygon::hull_of(p.vertices().to_vec()).unwrap();
            for q in [&p, &moved, &hull] {
                assert!(q.is_convex());
                for x in lattice(5) {
                    for y in lattice(5) {
                        let at = DVec2::new(x, y);
                        assert_eq!(q.locate(at), q.locate_winding(at), "{at} in {q:?}");
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 5000);
        let notched = Polygon::new(pts(&[(0., 0.), (4., 0.), (2., 1.), (4., 4.), (0., 4.)]));
        assert!(!notched.unwrap().is_convex());
    }

    /// `rigid` rotates with glam's `from_angle(a).rotate(d)`: the same products in the same
    /// order as the formula written out, so every pose is the same bits as before.
    #[test]
    fn rigid_is_the_rotation_formula_bit_for_bit() {
        let (pivot, shift) = (DVec2::new(3.25, -1.5), DVec2::new(0.1, 7.0));
        for k in 0..200 {
            let angle = -7.0 + 0.07 * k as f64;
            let v = DVec2::new(1e3 * (k as f64 * 0.37).sin(), -0.3 * k as f64);
            let (s, c) = angle.sin_cos();
            let d = v - pivot;
            let formula = pivot + DVec2::new(c * d.x - s * d.y, s * d.x + c * d.y) + shift;
            let got = rigid(v, pivot, angle, shift);
            assert_eq!(got.x.to_bits(), formula.x.to_bits(), "{angle} {v}");
            assert_eq!(got.y.to_bits(), formula.y.to_bits(), "{angle} {v}");
        }
    }

    #[test]
    fn polygon_orientation_either_way() {
        let ccw = Polygon::new(pts(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)])).unwrap();
        assert!(ccw.is_ccw());
        let cw = Polygon::new(pts(&[(0., 0.), (0., 1.), (1., 1.), (1., 0.)])).unwrap();
        assert!(!cw.is_ccw());
    }

    #[test]
    fn polygon_bowtie_is_refused_with_edge_indices() {
        let e = Polygon::new(pts(&[(0., 0.), (2., 2.), (2., 0.), (0., 2.)])).unwrap_err();
        assert_eq!(e, ShapeError::EdgesCross { a: 0, b: 2 });
        assert_eq!(e.to_string(), "polygon edges 0 and 2 cross");
    }

    #[test]
    fn polygon_degenerate_cases_are_refused() {
        assert_eq!(
            Polygon::new(pts(&[(0., 0.), (1., 0.)])).unwrap_err(),
            ShapeError::TooFewVertices { got: 2 }
        );
        assert_eq!(
            Polygon::new(pts(&[(0., 0.), (1., 1.), (2., 2.)])).unwrap_err(),
            ShapeError::ZeroArea
        );
        assert_eq!(
            Polygon::new(pts(&[(0., 0.), (1., 0.), (1., 0.), (0., 1.)])).unwrap_err(),
            ShapeError::ZeroLengthEdge { edge: 1 }
        );
        // A spike folding back on its own edge.
        assert!(matches!(
            Polygon::new(pts(&[(0., 0.), (2., 0.), (1., 0.), (1., 1.)])).unwrap_err(),
            ShapeError::EdgesCross { .. }
        ));
        assert_eq!(
            Polygon::new(pts(&[(0., 0.), (f64::NAN, 0.), (0., 1.)])).unwrap_err(),
            ShapeError::NonFinite { vertex: 1 }
        );
    }

    #[test]
    fn polygon_with_collinear_consecutive_edges_is_accepted() {
        let p = Polygon::new(pts(&[(0., 0.), (1., 0.), (2., 0.), (2., 1.), (0., 1.)])).unwrap();
        assert_eq!(p.locate(DVec2::new(1.0, 0.0)), Location::Boundary);
        assert_eq!(p.locate(DVec2::new(1.0, 0.5)), Location::Inside);
    }

    #[test]
    fn locate_in_a_non_convex_polygon() {
        // A U open to the top.
        let u = Polygon::new(pts(&[
            (0., 0.),
            (3., 0.),
            (3., 3.),
            (2., 3.),
            (2., 1.),
            (1., 1.),
            (1., 3.),
            (0., 3.),
        ]))
        .unwrap();
        assert_eq!(u.locate(DVec2::new(1.5, 2.0)), Location::Outside);
        assert_eq!(u.locate(DVec2::new(0.5, 2.0)), Location::Inside);
        assert_eq!(u.locate(DVec2::new(1.5, 1.0)), Location::Boundary);
        assert_eq!(u.locate(DVec2::new(2.0, 3.0)), Location::Boundary);
    }

    #[test]
    fn centroid_of_a_square() {
        let s = Polygon::new(pts(&[(1., 1.), (3., 1.), (3., 3.), (1., 3.)])).unwrap();
        assert!((s.centroid() - DVec2::new(2.0, 2.0)).length() < 1e-12);
    }

    #[test]
    fn collides_only_on_strict_entry() {
        let sq = Obstacle::Polygon(
            Polygon::new(pts(&[(0., 0.), (2., 0.), (2., 2.), (0., 2.)])).unwrap(),
        );
        let v = DVec2::new;
        assert!(sq.collides(v(-1., 1.), v(3., 1.)));
        assert!(
            sq.collides(v(0., 0.), v(2., 2.)),
            "a diagonal enters the interior"
        );
        assert!(!sq.collides(v(-1., 0.), v(3., 0.)), "sliding along an edge");
        assert!(!sq.collides(v(-1., 1.), v(1., 3.)), "grazing a corner");
        assert!(sq.collides(v(1., 1.), v(1., 1.)), "standing inside");
        assert!(
            !sq.collides(v(0., 1.), v(0., 1.)),
            "standing on the boundary"
        );
        let wall = Obstacle::Segment(Segment::new(v(0., 0.), v(0., 2.)).unwrap());
        assert!(wall.collides(v(-1., 1.), v(1., 1.)));
        assert!(
            !wall.collides(v(-1., 2.), v(1., 2.)),
            "through the endpoint"
        );
    }

    #[test]
    fn a_thin_polygon_far_out_has_a_finite_centroid() {
        // Found by the fuzzer: valid (area 0.5), but the differences from the first vertex
        // round to the same vector, so the float area is 0.
        let t = Polygon::new(pts(&[(0., 1e93), (1., 6.), (1., 5.)])).unwrap();
        assert!(t.centroid().is_finite());
    }

    #[test]
    fn moved_rotates_about_the_pivot() {
        let s = Obstacle::Segment(Segment::new(DVec2::new(1., 0.), DVec2::new(3., 0.)).unwrap());
        let m = s.moved(
            DVec2::new(2., 0.),
            std::f64::consts::FRAC_PI_2,
            DVec2::new(0., 1.),
        );
        let [a, b] = *match &m {
            Obstacle::Segment(s) => s.ends(),
            _ => unreachable!(),
        };
        assert!(
            (a - DVec2::new(2., 0.)).length() < 1e-12 && (b - DVec2::new(2., 2.)).length() < 1e-12
        );
    }
}
