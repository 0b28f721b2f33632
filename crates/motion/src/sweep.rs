//! The one sweep of a robot moving straight against a moving obstacle: the collision judge's
//! exact test ([`hits`]) and the distance check ([`crate::clearance::check`]) both walk it.
//!
//! The robot moves straight from `a` at time `t0` to `b` at `t1`. The sweep happens in the
//! obstacle's own (body) frame, where the obstacle stands still and the robot moves relative to
//! it, over the part of the interval in which the obstacle exists. The interval is cut where
//! the obstacle's motion bends ([`MovingObstacle::breakpoints`]: bounces, a track's samples)
//! into [`Piece`]s. On a piece where the obstacle translates uniformly the relative path is a
//! straight chord and one chord covers the piece exactly; elsewhere the piece is cut into
//! sub-steps in which no point of the obstacle moves more than a given step, each taken as a
//! straight chord: the true relative path stays within that step of it.

use crate::MovingObstacle;
use ppide_geometry::{DVec2, distance_point_segment, rigid};

/// The largest distance any obstacle point moves within one sub-step of the collision judge,
/// metres: the judge may misjudge a graze closer than this, and planners that must satisfy
/// the judge keep this much more clearance (or check conservatively with this step).
pub const SUBSTEP_MOVE: f64 = 0.02;

/// The most sub-steps one piece takes; past it, sub-steps grow beyond the requested step.
/// A validated scenario needs at most 10 000 per obstacle and round (ppide_scene::limits).
pub const MAX_SUBSTEPS: usize = 100_000;

/// A robot's straight motion against one obstacle, clipped to the time the obstacle exists.
#[derive(Debug, Clone, Copy)]
pub struct Sweep<'a> {
    obstacle: &'a MovingObstacle,
    a: DVec2,
    b: DVec2,
    t0: f64,
    t1: f64,
}

/// A part of a sweep's interval in which the obstacle's motion does not bend, cut into
/// `steps` sub-steps of equal duration (one when it translates uniformly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// The piece's start, s.
    pub ta: f64,
    /// The piece's end, s.
    pub tb: f64,
    /// Whether the obstacle translates uniformly here: then the one chord is exact.
    pub uniform: bool,
    /// The sub-steps.
    pub steps: usize,
}

impl Piece {
    /// The times at which sub-step `k` (of [`Piece::steps`]) starts and ends.
    pub fn substep(&self, k: usize) -> (f64, f64) {
        let (sa, sb) = (
            k as f64 / self.steps as f64,
            (k + 1) as f64 / self.steps as f64,
        );
        (
            self.ta + (self.tb - self.ta) * sa,
            self.ta + (self.tb - self.ta) * sb,
        )
    }
}

/// How many sub-steps of at most `step` of motion `moves` metres takes, within
/// [1, [`MAX_SUBSTEPS`]] (the cap also for a motion that is not finite).
pub fn substeps_for(moves: f64, step: f64) -> usize {
    let n = (moves / step).ceil();
    if n.is_finite() {
        (n as usize).clamp(1, MAX_SUBSTEPS)
    } else {
        MAX_SUBSTEPS
    }
}

impl<'a> Sweep<'a> {
    /// The robot moving straight from `a` at `t0` to `b` at `t1` (an end before the start is
    /// the start) against `o`, over the part of the interval in which `o` exists: `None` when
    /// it does not exist then.
    pub fn new(o: &'a MovingObstacle, a: DVec2, b: DVec2, t0: f64, t1: f64) -> Option<Sweep<'a>> {
        let dt = (t1 - t0).max(0.0);
        let (p0, p1) = o.present_during(t0, t0 + dt)?;
        let whole = Sweep {
            obstacle: o,
            a,
            b,
            t0,
            t1,
        };
        if (p0, p1) == (t0, t0 + dt) {
            return Some(whole);
        }
        let (a, b) = (whole.robot(p0), whole.robot(p1));
        Some(Sweep {
            obstacle: o,
            a,
            b,
            t0: p0,
            t1: p1,
        })
    }

    /// The obstacle.
    pub fn obstacle(&self) -> &'a MovingObstacle {
        self.obstacle
    }

    /// The robot's straight motion: (from, to, t0, t1), after clipping.
    pub fn motion(&self) -> (DVec2, DVec2, f64, f64) {
        (self.a, self.b, self.t0, self.t1)
    }

    /// The duration, s (never negative).
    pub fn duration(&self) -> f64 {
        (self.t1 - self.t0).max(0.0)
    }

    /// The robot's speed, m/s.
    pub fn speed(&self) -> f64 {
        let dt = self.duration();
        if dt > 0.0 {
            self.a.distance(self.b) / dt
        } else {
            0.0
        }
    }

    /// The broad phase: a lower bound on the distance from the robot's path to the obstacle
    /// over the interval (the obstacle stays within its reach plus its fastest vertex's travel
    /// of its reference point at `t0`); negative when they may meet.
    pub fn lower_bound(&self) -> f64 {
        let o = self.obstacle;
        let reach = o.reach() + o.max_vertex_speed(self.t0, self.t1) * self.duration();
        distance_point_segment(o.pose(self.t0).position, self.a, self.b) - reach
    }

    /// The robot's position at time t (held at the ends).
    pub fn robot(&self, t: f64) -> DVec2 {
        let dt = self.duration();
        if dt > 0.0 {
            self.a.lerp(self.b, ((t - self.t0) / dt).clamp(0.0, 1.0))
        } else {
            self.a
        }
    }

    /// The robot's position at time t in the obstacle's body frame (where its base shape is).
    pub fn body(&self, t: f64) -> DVec2 {
        let pose = self.obstacle.pose(t);
        rigid(
            self.robot(t),
            pose.position,
            -pose.heading,
            self.obstacle.origin() - pose.position,
        )
    }

    /// The pieces, in time order, cut into sub-steps of at most `step` of obstacle motion.
    pub fn pieces(&self, step: f64) -> impl Iterator<Item = Piece> + '_ {
        let o = self.obstacle;
        let mut cuts = vec![self.t0];
        cuts.extend(o.breakpoints(self.t0, self.t1));
        cuts.push(self.t1.max(self.t0));
        (0..cuts.len() - 1).map(move |k| {
            let (ta, tb) = (cuts[k], cuts[k + 1]);
            let uniform = o.uniform_on(ta, tb);
            let steps = if uniform {
                1
            } else {
                substeps_for(o.max_vertex_speed(ta, tb) * (tb - ta), step)
            };
            Piece {
                ta,
                tb,
                uniform,
                steps,
            }
        })
    }

    /// The relative chord of sub-step `k` of `piece`, in the body frame.
    pub fn chord(&self, piece: &Piece, k: usize) -> (DVec2, DVec2) {
        let (ua, ub) = piece.substep(k);
        (self.body(ua), self.body(ub))
    }
}

/// Whether the point robot, moving straight from `a` at time `t0` to `b` at `t1` (an end
/// before the start is the start: the robot stands at `a` at `t0`), hits `o`:
/// its centre strictly inside a polygon or crossing a segment, decided with exact predicates
/// on each chord of the sweep (sub-steps of [`SUBSTEP_MOVE`]; exact on uniform pieces).
/// Returns the time of the first sub-step that hits.
pub fn hits(o: &MovingObstacle, a: DVec2, b: DVec2, t0: f64, t1: f64) -> Option<f64> {
    let sweep = Sweep::new(o, a, b, t0, t1)?;
    if sweep.lower_bound() > 0.0 {
        return None;
    }
    sweep.pieces(SUBSTEP_MOVE).find_map(|piece| {
        (0..piece.steps).find_map(|k| {
            let (p, q) = sweep.chord(&piece, k);
            o.base().collides(p, q).then(|| piece.substep(k).0)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Motion, Trajectory};
    use ppide_geometry::{Obstacle, Polygon, Segment};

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

    #[test]
    fn an_obstacle_that_leaves_is_swept_only_while_present() {
        let sq = Obstacle::Polygon(
            Polygon::new(vec![v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.)]).unwrap(),
        );
        let o = MovingObstacle::new(sq, Motion::new(Trajectory::Static)).present_only(2.0, 3.0);
        // The robot crosses the square from t = 0 to 1, before it exists: no hit.
        assert_eq!(hits(&o, v(-1., 1.), v(3., 1.), 0.0, 1.0), None);
        // Crossing it from t = 0 to 4, it is inside from t = 1 to 3: the first contact is when
        // the square appears.
        assert_eq!(hits(&o, v(-1., 1.), v(3., 1.), 0.0, 4.0), Some(2.0));
        let s = Sweep::new(&o, v(-1., 1.), v(3., 1.), 0.0, 4.0).unwrap();
        assert_eq!(s.motion(), (v(1., 1.), v(2., 1.), 2.0, 3.0));
        assert!(Sweep::new(&o, v(-1., 1.), v(3., 1.), 3.5, 4.0).is_none());
    }

    #[test]
    fn sub_steps_are_capped_and_never_zero() {
        assert_eq!(substeps_for(0.0, 0.02), 1);
        assert_eq!(substeps_for(0.05, 0.02), 3);
        assert_eq!(substeps_for(f64::INFINITY, 0.02), MAX_SUBSTEPS);
        assert_eq!(substeps_for(f64::NAN, 0.02), MAX_SUBSTEPS);
        assert_eq!(substeps_for(1e12, 0.02), MAX_SUBSTEPS);
    }
}
