//! Configuration space for a disc robot: every obstacle grown by a clearance δ (the robot's
//! radius plus a margin), so that a point robot among the grown obstacles is a disc robot among
//! the real ones.
//!
//! The exact grown shape (the Minkowski sum with a disc) has circular arcs. We cover it with
//! polygons: the Minkowski sum of each convex piece with a regular k-gon *circumscribed*
//! about the disc, which contains the disc, so every point within δ of the obstacle is
//! covered. The excess is at most δ (1 / cos(π / k) − 1) beyond the true offset; k is chosen
//! per δ ([`sides_for`]) so that this stays within [`INFLATE_TOLERANCE`] (2 cm), from 6 sides
//! for small δ up to 32 (past δ ≈ 2 m the excess grows again, 1/200 of δ), plus
//! [`INFLATE_SLACK`] and a few ulps of the coordinates for rounding. docs/inflation.md
//! measures this means against capsules per edge and i_overlay's offset, and says why it was
//! kept.
//!
//! Convex shapes (segments, convex polygons, the swept regions of the dynamic loop) give one
//! convex polygon each, the hull of their vertices offset by the k-gon's. A non-convex polygon
//! is cut into triangles (ear clipping on exact orientation) and each is grown alone: the
//! pieces overlap, and overlapping obstacles already form one solid barrier for `reach`, so
//! their union is handled exactly, merged barriers included.

use crate::predicates::orient;
use crate::shapes::{Obstacle, Polygon};
use glam::DVec2;
use std::cmp::Ordering;

/// The most the grown shape may stick out beyond the true offset, m: the sides of the polygon
/// that stands in for the disc are chosen so that δ (1 / cos(π / k) − 1) stays below it.
pub const INFLATE_TOLERANCE: f64 = 0.02;

/// The fewest and the most sides the polygon standing in for the disc has.
pub const INFLATE_SIDES: (usize, usize) = (6, 32);

/// The sides k of the circumscribed polygon for a growth of `delta`: the fewest whose excess
/// δ (1 / cos(π / k) − 1) is within [`INFLATE_TOLERANCE`], within [`INFLATE_SIDES`].
pub fn sides_for(delta: f64) -> usize {
    let k = (std::f64::consts::PI / (delta / (delta + INFLATE_TOLERANCE)).acos()).ceil();
    let (lo, hi) = INFLATE_SIDES;
    if k.is_finite() {
        (k as usize).clamp(lo, hi)
    } else {
        hi
    }
}

/// Relative widening of the circumscribed polygon, so that rounding in the offset vertices can
/// only make the grown shape larger, never smaller.
pub const INFLATE_SLACK: f64 = 1e-9;

/// The offsets of a regular k-gon circumscribed about the disc of radius `delta`, widened by
/// `extra` metres more.
fn disc_offsets(delta: f64, extra: f64) -> impl Iterator<Item = DVec2> {
    let sides = sides_for(delta);
    let step = std::f64::consts::TAU / sides as f64;
    let big = delta / (step / 2.0).cos() * (1.0 + INFLATE_SLACK) + extra;
    (0..sides).map(move |k| DVec2::from_angle((k as f64 + 0.5) * step) * big)
}

/// `points` grown by `delta`: the convex hull of every point offset by the circumscribed
/// polygon's vertices. The sums `p + d` round relative to |p|, so far from the origin the
/// offset is widened by a few ulps of the largest coordinate too (without it, at 10⁹ m a point
/// within δ could be left out: found by measurement, docs/inflation.md).
fn grow_convex(points: &[DVec2], delta: f64) -> Option<Obstacle> {
    let scale = points
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(0.0, f64::max);
    let offsets: Vec<DVec2> = disc_offsets(delta, 8.0 * f64::EPSILON * scale).collect();
    let mut all = Vec::with_capacity(points.len() * offsets.len());
    for &p in points {
        all.extend(offsets.iter().map(|&d| p + d));
    }
    Polygon::hull_of(all).map(Obstacle::Polygon)
}

/// The obstacle grown by `delta` metres, as one or more overlapping polygons that together
/// cover every point within `delta` of it. `delta <= 0` (or not finite) leaves it as it is.
pub fn inflate(o: &Obstacle, delta: f64) -> Vec<Obstacle> {
    if !(delta.is_finite() && delta > 0.0) {
        return vec![o.clone()];
    }
    let pieces: Vec<Vec<DVec2>> = match o {
        Obstacle::Segment(s) => vec![s.ends().to_vec()],
        Obstacle::Polygon(p) if p.is_convex() => vec![p.vertices().to_vec()],
        Obstacle::Polygon(p) => triangles(p),
    };
    let grown: Vec<Obstacle> = pieces
        .iter()
        .filter_map(|piece| grow_convex(piece, delta))
        .collect();
    if grown.is_empty() {
        // Only for a degenerate shape no polygon could be built from; its hull covers it.
        return grow_convex(o.vertices(), delta).into_iter().collect();
    }
    grown
}

/// Every obstacle of a list grown by `delta` (see [`inflate`]).
pub fn inflate_all(obstacles: &[Obstacle], delta: f64) -> Vec<Obstacle> {
    obstacles.iter().flat_map(|o| inflate(o, delta)).collect()
}

/// A triangulation of a simple polygon by ear clipping, each triangle counter-clockwise.
/// Collinear vertices are dropped (they add no area). If rounding has made the polygon
/// slightly non-simple and no ear is left, the rest is returned as one piece, whose hull
/// covers it.
fn triangles(poly: &Polygon) -> Vec<Vec<DVec2>> {
    let mut rest: Vec<DVec2> = poly.vertices().to_vec();
    if !poly.is_ccw() {
        rest.reverse();
    }
    let mut out = Vec::with_capacity(rest.len());
    while rest.len() > 3 {
        let n = rest.len();
        let ear = (0..n).find(|&i| {
            let (a, b, c) = (rest[(i + n - 1) % n], rest[i], rest[(i + 1) % n]);
            match orient(a, b, c) {
                Ordering::Equal => true,
                Ordering::Less => false,
                Ordering::Greater => rest
                    .iter()
                    .all(|&x| x == a || x == b || x == c || !in_closed_triangle(a, b, c, x)),
            }
        });
        let Some(i) = ear else {
            out.push(rest);
            return out;
        };
        let (a, b, c) = (rest[(i + n - 1) % n], rest[i], rest[(i + 1) % n]);
        if orient(a, b, c) == Ordering::Greater {
            out.push(vec![a, b, c]);
        }
        rest.remove(i);
    }
    if rest.len() == 3 && orient(rest[0], rest[1], rest[2]) != Ordering::Equal {
        out.push(rest);
    }
    out
}

/// Whether `x` lies in the closed counter-clockwise triangle abc (exact).
fn in_closed_triangle(a: DVec2, b: DVec2, c: DVec2, x: DVec2) -> bool {
    orient(a, b, x) != Ordering::Less
        && orient(b, c, x) != Ordering::Less
        && orient(c, a, x) != Ordering::Less
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{Location, Segment};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn covered(pieces: &[Obstacle], x: DVec2) -> bool {
        pieces.iter().any(|p| match p {
            Obstacle::Polygon(poly) => poly.locate(x) != Location::Outside,
            Obstacle::Segment(_) => false,
        })
    }

    #[test]
    fn a_grown_segment_is_one_convex_stadium() {
        let wall = Obstacle::Segment(Segment::new(v(0., 0.), v(4., 0.)).unwrap());
        let grown = inflate(&wall, 0.5);
        assert_eq!(grown.len(), 1);
        assert!(covered(&grown, v(2., 0.5)));
        assert!(covered(&grown, v(-0.5, 0.)));
        assert!(covered(&grown, v(4. + 0.35, 0.35)));
        assert!(!covered(&grown, v(2., 0.52)));
    }

    #[test]
    fn far_from_the_origin_every_point_within_delta_is_still_covered() {
        // Found by measurement: without widening by the coordinates' ulps, this point at
        // 0.1499999765 m from the corner was left out.
        let c = 1e9;
        let sq = Obstacle::Polygon(
            Polygon::new(vec![
                v(c, c),
                v(c + 1.0, c),
                v(c + 1.0, c + 1.0),
                v(c, c + 1.0),
            ])
            .unwrap(),
        );
        let x = v(1000000001.0935658, 999999999.8827591);
        assert!((x - v(c + 1.0, c)).length() < 0.15);
        assert!(covered(&inflate(&sq, 0.15), x));
    }

    #[test]
    fn a_non_convex_polygon_is_grown_piece_by_piece() {
        // A U open to the top: its notch (2 m wide) closes when grown by more than 1 m.
        let u = Obstacle::Polygon(
            Polygon::new(vec![
                v(0., 0.),
                v(6., 0.),
                v(6., 6.),
                v(4., 6.),
                v(4., 2.),
                v(2., 2.),
                v(2., 6.),
                v(0., 6.),
            ])
            .unwrap(),
        );
        let thin = inflate(&u, 0.5);
        assert!(thin.len() > 1);
        assert!(!covered(&thin, v(3., 4.)), "the notch stays open");
        assert!(covered(&thin, v(2.45, 4.)));
        let fat = inflate(&u, 1.1);
        assert!(covered(&fat, v(3., 4.)), "the notch closes");
    }
}
