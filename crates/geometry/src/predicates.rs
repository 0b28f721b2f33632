//! Exact orientation, the one predicate every geometric decision in ppide is built on.

use glam::DVec2;
use std::cmp::Ordering;

/// The sign of the turn a → b → c, computed exactly by Shewchuk's adaptive `orient2d`.
///
/// `Ordering::Greater` is a left (counter-clockwise) turn, `Less` a right turn and `Equal` means
/// the three points are exactly collinear. No epsilon is involved: two runs, or two machines,
/// never disagree on this answer.
#[inline]
pub fn orient(a: DVec2, b: DVec2, c: DVec2) -> Ordering {
    let det = robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    );
    // orient2d returns an approximation of the determinant whose *sign* is exact.
    if det > 0.0 {
        Ordering::Greater
    } else if det < 0.0 {
        Ordering::Less
    } else {
        Ordering::Equal
    }
}

/// Whether `x`, already known to be collinear with `a` and `b`, lies on the closed segment ab.
///
/// Only coordinate comparisons are used, so the answer is exact.
#[inline]
pub fn collinear_between(a: DVec2, b: DVec2, x: DVec2) -> bool {
    x.x >= a.x.min(b.x) && x.x <= a.x.max(b.x) && x.y >= a.y.min(b.y) && x.y <= a.y.max(b.y)
}

/// Whether `x` lies on the closed segment ab (exact).
#[inline]
pub fn on_segment(a: DVec2, b: DVec2, x: DVec2) -> bool {
    orient(a, b, x) == Ordering::Equal && collinear_between(a, b, x)
}

/// How two closed segments meet, decided exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentsMeet {
    /// No common point.
    Apart,
    /// A single common point interior to both segments: a true crossing.
    Cross,
    /// They touch: an endpoint of one lies on the other, or they overlap collinearly.
    Touch,
}

/// Classifies how the closed segments pq and ab meet.
#[inline]
pub fn segments_meet(p: DVec2, q: DVec2, a: DVec2, b: DVec2) -> SegmentsMeet {
    let o1 = orient(p, q, a);
    let o2 = orient(p, q, b);
    if o1 == o2 && o1 != Ordering::Equal {
        return SegmentsMeet::Apart;
    }
    let o3 = orient(a, b, p);
    let o4 = orient(a, b, q);
    if o3 == o4 && o3 != Ordering::Equal {
        return SegmentsMeet::Apart;
    }
    if o1 != Ordering::Equal
        && o2 != Ordering::Equal
        && o3 != Ordering::Equal
        && o4 != Ordering::Equal
    {
        return SegmentsMeet::Cross;
    }
    let touches = (o1 == Ordering::Equal && collinear_between(p, q, a))
        || (o2 == Ordering::Equal && collinear_between(p, q, b))
        || (o3 == Ordering::Equal && collinear_between(a, b, p))
        || (o4 == Ordering::Equal && collinear_between(a, b, q));
    if touches {
        SegmentsMeet::Touch
    } else {
        SegmentsMeet::Apart
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn orient_is_exact_for_nearly_collinear_points() {
        // A classic failure of the naive cross product: these points are exactly collinear.
        let a = v(0.5, 0.5);
        let b = v(12.0, 12.0);
        let c = v(24.0, 24.0);
        assert_eq!(orient(a, b, c), Ordering::Equal);
        let c_up = v(24.0, 24.0 + f64::EPSILON * 32.0);
        assert_eq!(orient(a, b, c_up), Ordering::Greater);
    }

    #[test]
    fn crossing_touching_and_apart_segments() {
        assert_eq!(
            segments_meet(v(0., 0.), v(2., 2.), v(0., 2.), v(2., 0.)),
            SegmentsMeet::Cross
        );
        assert_eq!(
            segments_meet(v(0., 0.), v(2., 0.), v(1., 0.), v(1., 5.)),
            SegmentsMeet::Touch
        );
        assert_eq!(
            segments_meet(v(0., 0.), v(4., 0.), v(1., 0.), v(6., 0.)),
            SegmentsMeet::Touch
        );
        assert_eq!(
            segments_meet(v(0., 0.), v(1., 0.), v(2., 0.), v(3., 0.)),
            SegmentsMeet::Apart
        );
        assert_eq!(
            segments_meet(v(0., 0.), v(1., 1.), v(0., 1.), v(0.4, 0.6)),
            SegmentsMeet::Apart
        );
    }
}
