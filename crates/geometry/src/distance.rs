//! Euclidean distances between points, segments and obstacles: the clearance a robot of a
//! given radius keeps. These order and measure; unlike `reach`, they are floating-point and
//! accurate to rounding, not exact (a distance is a square root, so it could not be).

use crate::predicates::{SegmentsMeet, segments_meet};
use crate::shapes::{Location, Obstacle};
use glam::DVec2;

/// The distance from `x` to the closed segment ab.
pub fn distance_point_segment(x: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let len2 = d.length_squared();
    let t = if len2 > 0.0 {
        ((x - a).dot(d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    x.distance(a + d * t)
}

/// The distance between the closed segments pq and ab: 0 when they meet (decided exactly).
pub fn distance_segment_segment(p: DVec2, q: DVec2, a: DVec2, b: DVec2) -> f64 {
    if segments_meet(p, q, a, b) != SegmentsMeet::Apart {
        return 0.0;
    }
    distance_point_segment(p, a, b)
        .min(distance_point_segment(q, a, b))
        .min(distance_point_segment(a, p, q))
        .min(distance_point_segment(b, p, q))
}

impl Obstacle {
    /// The distance from the closed segment pq to the obstacle, 0 when it touches or enters
    /// it (a polygon is solid: a segment wholly inside is at distance 0).
    pub fn distance_to_segment(&self, p: DVec2, q: DVec2) -> f64 {
        let mut best = f64::INFINITY;
        for (a, b) in self.edges() {
            best = best.min(distance_segment_segment(p, q, a, b));
            if best == 0.0 {
                return 0.0;
            }
        }
        if let Obstacle::Polygon(poly) = self
            && poly.locate(p) != Location::Outside
        {
            return 0.0;
        }
        best
    }

    /// The signed distance from `x`: positive outside, 0 on the boundary (or on a segment),
    /// and minus the distance to the boundary inside a polygon.
    pub fn signed_distance(&self, x: DVec2) -> f64 {
        let d = self
            .edges()
            .map(|(a, b)| distance_point_segment(x, a, b))
            .fold(f64::INFINITY, f64::min);
        match self {
            Obstacle::Polygon(poly) if poly.locate(x) == Location::Inside => -d,
            _ => d,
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

    #[test]
    fn distances_to_a_square_and_a_wall() {
        let sq = Obstacle::Polygon(
            Polygon::new(vec![v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.)]).unwrap(),
        );
        assert_eq!(sq.distance_to_segment(v(3., -5.), v(3., 5.)), 1.0);
        assert_eq!(sq.distance_to_segment(v(-1., 1.), v(3., 1.)), 0.0);
        assert_eq!(sq.distance_to_segment(v(0.5, 0.5), v(1.5, 1.5)), 0.0);
        assert_eq!(sq.distance_to_segment(v(4., 5.), v(4., 5.)), 13f64.sqrt());
        assert_eq!(sq.signed_distance(v(1., 0.5)), -0.5);
        assert_eq!(sq.signed_distance(v(1., 0.)), 0.0);
        assert_eq!(sq.signed_distance(v(5., 1.)), 3.0);
        let wall = Obstacle::Segment(Segment::new(v(0., 0.), v(0., 4.)).unwrap());
        assert_eq!(wall.distance_to_segment(v(1., 6.), v(-1., 6.)), 2.0);
        assert_eq!(wall.distance_to_segment(v(1., 2.), v(-1., 2.)), 0.0);
        assert_eq!(wall.signed_distance(v(0., 2.)), 0.0);
    }
}
