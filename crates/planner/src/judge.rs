//! The collision judge: ground truth in continuous time, on the motion actually executed. The
//! planner never sees this; it sees only the poses sensed at round boundaries.
//!
//! A collision is, for a disc robot, its centre closer to an obstacle than its radius at some
//! instant; for the paper's point robot (radius 0), the point strictly inside a polygon or
//! crossing a segment, decided exactly. Each check is done in the obstacle's own (body) frame,
//! where the obstacle stands still and the robot moves relative to it, and is first cut where
//! the obstacle's motion bends (a bounce off a wall, a recorded sample):
//! - on a piece where the obstacle translates uniformly and the robot moves straight, the
//!   relative path is a straight segment and the check is exact (exact predicates for the
//!   point robot; a float distance, accurate to rounding, for the disc);
//! - otherwise the piece is cut into sub-steps in which no point of the obstacle moves more
//!   than [`SUBSTEP_MOVE`], and each sub-step's relative path is taken as straight. The true
//!   relative path stays within that distance of the straight one, so a miss or a graze closer
//!   than [`SUBSTEP_MOVE`] may be judged either way, and nothing deeper is missed.

use crate::timed::TimedPath;
use ppide_geometry::{DVec2, rigid};
use ppide_motion::MovingObstacle;
use ppide_motion::clearance::{Check, check};
pub use ppide_trace::Collision;

pub use ppide_motion::clearance::SUBSTEP_MOVE;

pub use ppide_motion::clearance::MAX_SUBSTEPS;

/// Whether the point robot, moving straight from `a` at time `t0` to `b` at `t1`, hits `o`
/// (exactly on uniform pieces). Returns the time of the first sub-step that hits.
pub fn hits(o: &MovingObstacle, a: DVec2, b: DVec2, t0: f64, t1: f64) -> Option<f64> {
    let (p0, p1) = o.present_during(t0, t1)?;
    if (p0, p1) != (t0, t1) {
        let at = |t: f64| {
            if t1 > t0 {
                a.lerp(b, (t - t0) / (t1 - t0))
            } else {
                a
            }
        };
        return hits(o, at(p0), at(p1), p0, p1);
    }
    let dt = t1 - t0;
    let vmax = o.max_vertex_speed(t0, t1);
    // Broad phase: the obstacle stays within reach + vmax dt of its reference point at t0.
    let c0 = o.pose(t0).position;
    if ppide_geometry::distance_point_segment(c0, a, b) > o.reach() + vmax * dt {
        return None;
    }
    let robot = |t: f64| {
        if dt > 0.0 {
            a.lerp(b, (t - t0) / dt)
        } else {
            a
        }
    };
    let origin = o.origin();
    // The robot's position in the obstacle's frame at t = 0 (where its base shape is).
    let body = |r: DVec2, t: f64| {
        let pose = o.pose(t);
        rigid(r, pose.position, -pose.heading, origin - pose.position)
    };
    let mut cuts = vec![t0];
    cuts.extend(o.breakpoints(t0, t1));
    cuts.push(t1);
    for w in cuts.windows(2) {
        let (ta, tb) = (w[0], w[1]);
        let steps = if o.uniform_on(ta, tb) {
            1
        } else {
            // Validated scenarios need at most 10 000 sub-steps a round (ppide_scene::limits);
            // the cap bounds the work for obstacles built by hand.
            let n = (o.max_vertex_speed(ta, tb) * (tb - ta) / SUBSTEP_MOVE).ceil();
            if n.is_finite() {
                (n as usize).clamp(1, MAX_SUBSTEPS)
            } else {
                MAX_SUBSTEPS
            }
        };
        for k in 0..steps {
            let (s0, s1) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            let (ua, ub) = (ta + (tb - ta) * s0, ta + (tb - ta) * s1);
            if o.base().collides(body(robot(ua), ua), body(robot(ub), ub)) {
                return Some(ua);
            }
        }
    }
    None
}

/// What the judge found in one round.
#[derive(Debug, Clone, PartialEq)]
pub struct RoundJudgement {
    /// At most one collision per obstacle: the first.
    pub collisions: Vec<Collision>,
    /// The smallest distance from the robot's boundary to any obstacle (negative inside).
    pub min_clearance: f64,
}

/// Judges a round's executed motion against the true obstacles, for a robot of `radius`.
pub fn judge(obstacles: &[MovingObstacle], motion: &TimedPath, radius: f64) -> RoundJudgement {
    let moving = !motion.is_still();
    let mut out = RoundJudgement {
        collisions: Vec::new(),
        min_clearance: f64::INFINITY,
    };
    for (i, o) in obstacles.iter().enumerate() {
        let mut hit = None;
        for (a, b, t0, t1) in motion.pieces() {
            // The clearance only matters if it may beat the smallest one so far.
            let c = check(
                o,
                a,
                b,
                t0,
                t1,
                &Check {
                    need: radius,
                    cap: out.min_clearance + radius,
                    step: SUBSTEP_MOVE,
                    conservative: false,
                },
            );
            out.min_clearance = out.min_clearance.min(c.min - radius);
            if hit.is_none() {
                hit = if radius > 0.0 {
                    c.first_below
                } else {
                    hits(o, a, b, t0, t1)
                };
            }
        }
        if let Some(time) = hit {
            out.collisions.push(Collision {
                time,
                obstacle: i,
                moving,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_geometry::{Obstacle, Polygon, Segment};
    use ppide_motion::{Motion, Trajectory};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn a_crossing_strictly_between_round_boundaries_is_caught() {
        // A wall sweeping right at 2 m/s meets a robot moving up; at the two round boundaries
        // (t = 0 and t = 2) the robot is clear of it, in between they cross.
        let wall = Obstacle::Segment(Segment::new(v(0., 0.), v(0., 4.)).unwrap());
        let o = MovingObstacle::new(
            wall,
            Motion::new(Trajectory::Linear {
                velocity: v(2., 0.),
            }),
        );
        assert!(!o.at(0.0).collides(v(2., -1.), v(2., -1.)));
        assert!(hits(&o, v(2., -1.), v(2., 5.), 0.0, 2.0).is_some());
        // Moving away in time: no hit.
        assert!(hits(&o, v(-2., -1.), v(-2., 5.), 0.0, 2.0).is_none());
    }

    #[test]
    fn a_spinning_bar_hits_a_waiting_robot() {
        let bar = Obstacle::Polygon(
            Polygon::new(vec![v(-3., -0.1), v(3., -0.1), v(3., 0.1), v(-3., 0.1)]).unwrap(),
        );
        let o = MovingObstacle::new(bar, Motion::new(Trajectory::Static).with_spin(1.0));
        let robot = v(0., 2.);
        // Clear at t = 0 and t = 0.2, hit when the bar passes a quarter turn.
        assert!(hits(&o, robot, robot, 0.0, 0.2).is_none());
        let t = hits(&o, robot, robot, 0.0, 2.0).expect("hit");
        assert!((t - std::f64::consts::FRAC_PI_2).abs() < 0.2, "{t}");
    }

    #[test]
    fn grazing_a_vertex_is_not_a_collision() {
        let sq = Obstacle::Polygon(
            Polygon::new(vec![v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.)]).unwrap(),
        );
        let o = MovingObstacle::new(sq, Motion::new(Trajectory::Static));
        assert!(hits(&o, v(-1., 1.), v(1., 3.), 0.0, 1.0).is_none());
        assert!(
            hits(&o, v(-1., 3.), v(3., -1.), 0.0, 1.0).is_some(),
            "corner to corner is a diagonal"
        );
        assert!(hits(&o, v(-1., 2.), v(3., 2.), 0.0, 1.0).is_none());
        assert!(hits(&o, v(-1., 1.), v(3., 1.), 0.0, 1.0).is_some());
    }
}
