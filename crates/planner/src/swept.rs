//! The region an obstacle sweeps between two poses: the swept safety mode's obstacles.

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, convex_hull};
use ppide_motion::Pose;
use ppide_sim::Outline;

/// Rotation covered by one intermediate pose of the swept hull. Between two sampled poses a
/// vertex at distance r from the reference point strays at most r (1 - cos(STEP / 2)) outside
/// the chord, under 0.9% of r for this step: the hull is conservative up to that.
pub const ROTATION_STEP: f64 = std::f64::consts::PI / 12.0;

/// Sides of the polygon that stands in for a disc in a swept region.
const DISC_SIDES: usize = 24;

/// The vertices of a regular polygon circumscribed about the disc (c, r): it covers the disc.
fn disc_points(c: DVec2, r: f64) -> impl Iterator<Item = DVec2> {
    let step = std::f64::consts::TAU / DISC_SIDES as f64;
    let big = r / (step / 2.0).cos();
    (0..DISC_SIDES).map(move |k| c + DVec2::from_angle(k as f64 * step) * big)
}

/// The obstacle covering everything `o` occupies while its pose runs from `now` to `next`
/// (translation and rotation interpolated linearly): the convex hull of its poses at both ends
/// and every [`ROTATION_STEP`] of rotation between. Exact for a translating convex polygon or
/// segment; conservative (larger) for non-convex shapes.
pub fn swept(o: &Outline, now: Pose, next: Pose) -> Obstacle {
    swept_through(o, &[now, next])
}

/// The region swept along a sequence of poses (each step interpolated linearly): the convex
/// hull of all of them, with intermediate poses every [`ROTATION_STEP`] of rotation.
pub fn swept_through(o: &Outline, poses: &[Pose]) -> Obstacle {
    let mut pts = Vec::new();
    for w in poses.windows(2) {
        let (now, next) = (w[0], w[1]);
        let turn = (next.heading - now.heading).abs();
        if turn >= std::f64::consts::TAU || turn.is_nan() {
            // A full turn or more: every orientation occurs at every point between, so the
            // region is the hull of the discs the shape covers when turning, at both ends.
            for c in [now.position, next.position] {
                pts.extend(disc_points(c, o.reach()));
            }
            continue;
        }
        let steps = ((turn / ROTATION_STEP).ceil() as usize).max(1);
        for k in 0..=steps {
            let f = k as f64 / steps as f64;
            let pose = Pose {
                position: now.position.lerp(next.position, f),
                heading: now.heading + (next.heading - now.heading) * f,
            };
            pts.extend_from_slice(o.at_pose(pose).vertices());
        }
    }
    let next = poses[poses.len() - 1];
    let hull = convex_hull(pts);
    if let Some(p) = Polygon::hull_of(hull.clone()) {
        return Obstacle::Polygon(p);
    }
    // All points on one line (a segment sliding along itself): the covering segment.
    match (hull.first(), hull.last()) {
        (Some(&a), Some(&b)) if a != b => Segment::new(a, b)
            .map(Obstacle::Segment)
            .unwrap_or_else(|_| o.at_pose(next)),
        _ => o.at_pose(next),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_motion::{Motion, MovingObstacle, Trajectory};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn swept_segment_covers_both_poses_and_between() {
        let seg = Obstacle::Segment(Segment::new(v(0., 0.), v(0., 2.)).unwrap());
        let o = MovingObstacle::new(
            seg,
            Motion::new(Trajectory::Linear {
                velocity: v(1., 0.),
            }),
        );
        let region = swept(&Outline::of(&o, false), o.pose(0.0), o.pose(3.0));
        let Obstacle::Polygon(poly) = region else {
            panic!("a parallelogram")
        };
        assert_eq!(poly.vertices().len(), 4);
        for t in [0.0, 0.5, 1.7, 3.0] {
            for p in o.at(t).vertices() {
                assert_ne!(
                    poly.locate(*p),
                    ppide_geometry::Location::Outside,
                    "t = {t}"
                );
            }
        }
        assert_eq!(poly.locate(v(1.5, 1.0)), ppide_geometry::Location::Inside);
    }

    #[test]
    fn a_full_turn_or_more_is_bounded_by_discs() {
        let bar = Obstacle::Polygon(
            Polygon::new(vec![v(-3., -0.1), v(3., -0.1), v(3., 0.1), v(-3., 0.1)]).unwrap(),
        );
        // Spinning a billion radians a second: the sweep must not sample every 15 degrees.
        let o = MovingObstacle::new(bar, Motion::new(Trajectory::Static).with_spin(1e9));
        let Obstacle::Polygon(region) = swept(&Outline::of(&o, false), o.pose(0.0), o.pose(1.0))
        else {
            panic!("a polygon")
        };
        assert!(region.vertices().len() <= 2 * DISC_SIDES);
        for k in 0..36 {
            let p = DVec2::from_angle(k as f64 * 0.1745) * 2.99;
            assert_eq!(region.locate(p), ppide_geometry::Location::Inside);
        }
    }

    #[test]
    fn swept_along_its_own_line_is_a_longer_segment() {
        let seg = Obstacle::Segment(Segment::new(v(0., 0.), v(2., 0.)).unwrap());
        let o = MovingObstacle::new(
            seg,
            Motion::new(Trajectory::Linear {
                velocity: v(1., 0.),
            }),
        );
        let Obstacle::Segment(s) = swept(&Outline::of(&o, false), o.pose(0.0), o.pose(1.0)) else {
            panic!("a segment")
        };
        assert_eq!(*s.ends(), [v(0., 0.), v(3., 0.)]);
    }
}
