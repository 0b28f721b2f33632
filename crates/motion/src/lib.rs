//! Rigid obstacle motion for ppide: where an obstacle is at time t, and how close it comes to
//! a moving robot.
//!
//! A [`Motion`] moves an obstacle's reference point (a polygon's centroid, a segment's
//! midpoint) along a continuous [`Trajectory`] and optionally spins the shape about it; a
//! [`MovingObstacle`] pairs it with the shape at t = 0 and gives the obstacle at any time.
//! Every pose is a closed form or an interpolation of samples ([`Track`]), so ground truth
//! never drifts. [`sweep`] walks a robot moving straight against a moving obstacle, in the
//! obstacle's frame, and decides the point robot's collisions exactly on it; [`clearance`]
//! measures on the same sweep how close the robot comes: the collision judge and the loop's
//! safety check both use the two.
//!
//! ```
//! use ppide_geometry::{DVec2, Obstacle, Segment};
//! use ppide_motion::{Motion, MovingObstacle, Trajectory};
//!
//! let wall = Obstacle::Segment(Segment::new(DVec2::new(0.0, 0.0), DVec2::new(0.0, 2.0)).unwrap());
//! let m = MovingObstacle::new(wall, Motion::new(Trajectory::Linear { velocity: DVec2::new(1.0, 0.0) }));
//! assert_eq!(m.pose(2.0).position, DVec2::new(2.0, 1.0));
//! assert_eq!(m.at(2.0).vertices()[1], DVec2::new(2.0, 2.0));
//! // A robot waiting at (3, 1) for a second from t = 2 is 1 m from the wall at first.
//! let c = ppide_motion::clearance::clearance(&m, DVec2::new(3.0, 1.0), DVec2::new(3.0, 1.0), 2.0, 2.5, 0.0);
//! assert!((c.min - 0.5).abs() < 1e-9);
//! ```
//!
//! Depends only on ppide-geometry; no IO.

pub mod bound;
pub mod clearance;
pub mod sweep;
mod track;

pub use bound::SpeedBound;
pub use track::{Track, TrackError};

use ppide_geometry::{DVec2, Obstacle, Workspace};

/// The trajectory of the reference point.
#[derive(Debug, Clone, PartialEq)]
pub enum Trajectory {
    /// Stands still.
    Static,
    /// Constant velocity (m/s).
    Linear {
        /// Velocity.
        velocity: DVec2,
    },
    /// Constant acceleration: p(t) = p0 + v t + a t² / 2 (the paper's uniformly decelerated
    /// motion has a opposite to v).
    Accelerated {
        /// Initial velocity.
        velocity: DVec2,
        /// Acceleration.
        acceleration: DVec2,
    },
    /// Uniform circular motion about `center`, through the t = 0 position, counter-clockwise
    /// for positive `angular_speed` (rad/s).
    Circular {
        /// Centre of the circle.
        center: DVec2,
        /// rad/s.
        angular_speed: f64,
    },
    /// A patrol: from the t = 0 position through `points` in order at `speed`; when `cyclic`,
    /// back to the start and around again, otherwise it stops at the last point.
    Waypoints {
        /// The points to visit.
        points: Vec<DVec2>,
        /// m/s, positive.
        speed: f64,
        /// Repeat forever.
        cyclic: bool,
    },
    /// Sampled positions (and headings, if the track has them), linear between samples and held
    /// outside them: a recorded pedestrian, or a prediction. The positions are absolute; the
    /// shape's t = 0 pose only gives its form.
    Sampled(Track),
}

/// A pose: where the reference point is, and how far the shape has turned (rad, unwrapped).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The reference point.
    pub position: DVec2,
    /// Rotation since t = 0, counter-clockwise, not wrapped to (-π, π].
    pub heading: f64,
}

/// A reference-point trajectory with optional spin and bouncing off the workspace walls.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// The trajectory.
    pub path: Trajectory,
    /// Rotation about the reference point, rad/s.
    pub spin: f64,
    /// When set: the reference point's coordinates are folded into these ranges (per axis)
    /// so the shape reflects off the workspace walls. See [`Motion::with_bounce`].
    bounce: Option<(DVec2, DVec2)>,
}

impl Motion {
    /// A motion along `path` without spin or bounce.
    pub fn new(path: Trajectory) -> Motion {
        Motion {
            path,
            spin: 0.0,
            bounce: None,
        }
    }

    /// Adds spin (rad/s).
    pub fn with_spin(mut self, spin: f64) -> Motion {
        self.spin = spin;
        self
    }

    /// Reflects the obstacle off the walls of `ws`: the reference point is kept at least
    /// `reach` (the largest distance from it to a vertex, so any rotation fits) inside each
    /// wall, by mirroring its free trajectory at the walls. If the obstacle is wider than the
    /// workspace on an axis, that axis is not folded.
    pub fn with_bounce(mut self, ws: &Workspace, reach: f64) -> Motion {
        let lo = ws.min() + DVec2::splat(reach);
        let hi = ws.max() - DVec2::splat(reach);
        self.bounce = Some((lo, hi));
        self
    }

    /// Whether, over [t0, t1], the reference point moves with constant velocity and the shape
    /// does not turn: then an obstacle's motion relative to a robot moving straight is straight
    /// too, and the collision judge can be exact. Split an interval at [`Motion::breakpoints`]
    /// first: a bounce or a track's sample is where a uniform piece ends.
    pub fn uniform_on(&self, p0: DVec2, t0: f64, t1: f64) -> bool {
        if self.spin != 0.0 {
            return false;
        }
        let straight = match &self.path {
            Trajectory::Static | Trajectory::Linear { .. } => true,
            Trajectory::Sampled(track) => {
                track.breakpoints(t0, t1).next().is_none() && track.heading_constant(t0, t1)
            }
            _ => false,
        };
        straight && self.bounce_breakpoints(p0, t0, t1).next().is_none()
    }

    /// Times in (t0, t1), in increasing order, where a piecewise-uniform motion changes
    /// velocity: a linear or sampled motion's bounces off the walls, and a track's samples.
    pub fn breakpoints(&self, p0: DVec2, t0: f64, t1: f64) -> Vec<f64> {
        let mut out: Vec<f64> = self.bounce_breakpoints(p0, t0, t1).collect();
        if let Trajectory::Sampled(track) = &self.path {
            out.extend(track.breakpoints(t0, t1));
        }
        out.retain(|t| !t.is_nan());
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }

    /// The times in (t0, t1) when a linear motion's folded coordinate meets a wall (none for
    /// other motions: they are sub-stepped anyway). At most [`MAX_BOUNCES`] are listed; past
    /// that the interval counts as non-uniform.
    fn bounce_breakpoints(&self, p0: DVec2, t0: f64, t1: f64) -> impl Iterator<Item = f64> {
        let mut out = Vec::new();
        if let (Some((lo, hi)), Trajectory::Linear { velocity }) = (self.bounce, &self.path) {
            for (x0, v, lo, hi) in [
                (p0.x, velocity.x, lo.x, hi.x),
                (p0.y, velocity.y, lo.y, hi.y),
            ] {
                let len = hi - lo;
                if v == 0.0 || len.is_nan() || len <= 0.0 {
                    continue;
                }
                // The free coordinate x0 + v t meets a wall at lo + k len for integer k.
                let (a, b) = (x0 + v * t0, x0 + v * t1);
                let (k0, k1) = (
                    ((a.min(b) - lo) / len).floor(),
                    ((a.max(b) - lo) / len).ceil(),
                );
                if k1 - k0 > MAX_BOUNCES as f64 {
                    out.push(f64::NAN);
                    continue;
                }
                let mut k = k0;
                while k <= k1 {
                    let t = (lo + k * len - x0) / v;
                    if t > t0 && t < t1 {
                        out.push(t);
                    }
                    k += 1.0;
                }
            }
        } else if self.bounce.is_some() && !matches!(self.path, Trajectory::Static) {
            // Folding bends other motions at times we do not solve for.
            out.push(f64::NAN);
        }
        out.into_iter()
    }
}

/// The most wall bounces [`Motion::breakpoints`] lists within one interval; an interval with
/// more is sub-stepped instead (a validated obstacle moves at most 200 m a round).
pub const MAX_BOUNCES: usize = 64;

impl Motion {
    /// The free (unfolded) reference-point position at time t, relative to its start `p0`.
    fn free_position(&self, p0: DVec2, t: f64) -> DVec2 {
        match &self.path {
            Trajectory::Static => p0,
            Trajectory::Linear { velocity } => p0 + *velocity * t,
            Trajectory::Accelerated {
                velocity,
                acceleration,
            } => p0 + *velocity * t + *acceleration * (0.5 * t * t),
            Trajectory::Circular {
                center,
                angular_speed,
            } => *center + DVec2::from_angle(angular_speed * t).rotate(p0 - *center),
            Trajectory::Sampled(track) => track.position(t),
            Trajectory::Waypoints {
                points,
                speed,
                cyclic,
            } => {
                let total = patrol_length(p0, points, *cyclic);
                if total.is_nan() || total <= 0.0 || *speed <= 0.0 {
                    return p0;
                }
                let mut s = speed * t.max(0.0);
                if *cyclic {
                    s %= total;
                } else if s >= total {
                    return points.last().copied().unwrap_or(p0);
                }
                for (a, b) in patrol_legs(p0, points, *cyclic) {
                    let len = a.distance(b);
                    if s <= len {
                        return if len > 0.0 { a.lerp(b, s / len) } else { a };
                    }
                    s -= len;
                }
                points.last().copied().unwrap_or(p0)
            }
        }
    }

    /// The pose at time t of a reference point that starts at `p0`.
    pub fn pose(&self, p0: DVec2, t: f64) -> Pose {
        let mut position = self.free_position(p0, t);
        if let Some((lo, hi)) = self.bounce {
            position = DVec2::new(fold(position.x, lo.x, hi.x), fold(position.y, lo.y, hi.y));
        }
        let tracked = match &self.path {
            Trajectory::Sampled(track) => track.heading(t),
            _ => 0.0,
        };
        Pose {
            position,
            heading: self.spin * t + tracked,
        }
    }

    /// An upper bound on the turn rate over [t0, t1], rad/s.
    pub fn max_turn_rate(&self, t0: f64, t1: f64) -> f64 {
        let tracked = match &self.path {
            Trajectory::Sampled(track) => track.max_turn_rate(t0, t1),
            _ => 0.0,
        };
        self.spin.abs() + tracked
    }

    /// An upper bound on the reference point's speed over [t0, t1].
    pub fn max_speed(&self, p0: DVec2, t0: f64, t1: f64) -> f64 {
        match &self.path {
            Trajectory::Static => 0.0,
            Trajectory::Linear { velocity } => velocity.length(),
            Trajectory::Accelerated {
                velocity,
                acceleration,
            } => (*velocity + *acceleration * t0)
                .length()
                .max((*velocity + *acceleration * t1).length()),
            Trajectory::Circular {
                center,
                angular_speed,
            } => angular_speed.abs() * p0.distance(*center),
            Trajectory::Sampled(track) => track.max_speed(t0, t1),
            Trajectory::Waypoints {
                points,
                speed,
                cyclic,
            } => {
                // A patrol of zero length never moves, whatever its nominal speed.
                if patrol_length(p0, points, *cyclic) > 0.0 {
                    speed.abs()
                } else {
                    0.0
                }
            }
        }
    }
}

/// The legs of a patrol from `p0` through `points` (and back to `p0` when cyclic).
fn patrol_legs(
    p0: DVec2,
    points: &[DVec2],
    cyclic: bool,
) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
    let back = cyclic.then(|| (points.last().copied().unwrap_or(p0), p0));
    std::iter::once(p0)
        .chain(points.iter().copied())
        .zip(points.iter().copied())
        .chain(back)
}

/// The length of one pass of a patrol.
fn patrol_length(p0: DVec2, points: &[DVec2], cyclic: bool) -> f64 {
    patrol_legs(p0, points, cyclic)
        .map(|(a, b)| a.distance(b))
        .sum()
}

/// Mirrors x into [lo, hi] as a ball bouncing between two walls would be.
fn fold(x: f64, lo: f64, hi: f64) -> f64 {
    let len = hi - lo;
    if len.is_nan() || len <= 0.0 {
        return x;
    }
    let u = (x - lo).rem_euclid(2.0 * len);
    lo + if u <= len { u } else { 2.0 * len - u }
}

/// An obstacle and its motion.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingObstacle {
    base: Obstacle,
    origin: DVec2,
    reach: f64,
    /// The motion.
    pub motion: Motion,
    /// When set, the obstacle exists only from the first time to the second (a recorded
    /// pedestrian, before it enters and after it leaves the recording); elsewhere it blocks
    /// nothing.
    presence: Option<(f64, f64)>,
}

impl MovingObstacle {
    /// An obstacle whose shape at t = 0 is `base`.
    pub fn new(base: Obstacle, motion: Motion) -> MovingObstacle {
        let origin = base.reference_point();
        let reach = base
            .vertices()
            .iter()
            .map(|v| v.distance(origin))
            .fold(0.0, f64::max);
        MovingObstacle {
            base,
            origin,
            reach,
            motion,
            presence: None,
        }
    }

    /// The same obstacle, existing only from `from` to `until` (seconds; `from <= until`).
    pub fn present_only(mut self, from: f64, until: f64) -> MovingObstacle {
        self.presence = Some((from, until.max(from)));
        self
    }

    /// When the obstacle exists, if not always.
    pub fn presence(&self) -> Option<(f64, f64)> {
        self.presence
    }

    /// Whether the obstacle exists at time t.
    pub fn present_at(&self, t: f64) -> bool {
        self.presence.is_none_or(|(a, b)| t >= a && t <= b)
    }

    /// The part of [t0, t1] in which the obstacle exists, if any.
    pub fn present_during(&self, t0: f64, t1: f64) -> Option<(f64, f64)> {
        match self.presence {
            None => Some((t0, t1)),
            Some((a, b)) => {
                let (lo, hi) = (t0.max(a), t1.min(b));
                (lo <= hi).then_some((lo, hi))
            }
        }
    }

    /// The shape at t = 0.
    pub fn base(&self) -> &Obstacle {
        &self.base
    }

    /// The largest distance from the reference point to a vertex.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// The reference point at t = 0 (where the base shape has it).
    pub fn origin(&self) -> DVec2 {
        self.origin
    }

    /// Whether over [t0, t1] the obstacle translates uniformly (see [`Motion::uniform_on`]).
    pub fn uniform_on(&self, t0: f64, t1: f64) -> bool {
        self.motion.uniform_on(self.origin, t0, t1)
    }

    /// Where the motion bends within (t0, t1) (see [`Motion::breakpoints`]).
    pub fn breakpoints(&self, t0: f64, t1: f64) -> Vec<f64> {
        self.motion.breakpoints(self.origin, t0, t1)
    }

    /// The pose at time t.
    pub fn pose(&self, t: f64) -> Pose {
        self.motion.pose(self.origin, t)
    }

    /// The obstacle at a given pose.
    pub fn at_pose(&self, pose: Pose) -> Obstacle {
        self.base
            .moved(self.origin, pose.heading, pose.position - self.origin)
    }

    /// The obstacle at time t.
    pub fn at(&self, t: f64) -> Obstacle {
        self.at_pose(self.pose(t))
    }

    /// An upper bound on the speed of any point of the obstacle over [t0, t1].
    pub fn max_vertex_speed(&self, t0: f64, t1: f64) -> f64 {
        self.max_reference_speed(t0, t1) + self.max_turn_rate(t0, t1) * self.reach
    }

    /// An upper bound on the reference point's speed over [t0, t1].
    pub fn max_reference_speed(&self, t0: f64, t1: f64) -> f64 {
        self.motion.max_speed(self.origin, t0, t1)
    }

    /// An upper bound on the turn rate over [t0, t1], rad/s.
    pub fn max_turn_rate(&self, t0: f64, t1: f64) -> f64 {
        self.motion.max_turn_rate(t0, t1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_geometry::{Polygon, Segment};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }
    fn square() -> Obstacle {
        Obstacle::Polygon(Polygon::new(vec![v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.)]).unwrap())
    }
    fn close(a: DVec2, b: DVec2) {
        assert!((a - b).length() < 1e-9, "{a} != {b}");
    }

    #[test]
    fn linear_and_accelerated_match_their_closed_forms() {
        let m = MovingObstacle::new(
            square(),
            Motion::new(Trajectory::Linear {
                velocity: v(0.5, -1.),
            }),
        );
        close(m.pose(4.0).position, v(1. + 2., 1. - 4.));
        let m = MovingObstacle::new(
            square(),
            Motion::new(Trajectory::Accelerated {
                velocity: v(2., 0.),
                acceleration: v(-0.2, 0.),
            }),
        );
        for t in [0.0, 1.0, 3.5, 10.0] {
            close(m.pose(t).position, v(1. + 2. * t - 0.1 * t * t, 1.));
        }
    }

    #[test]
    fn circular_runs_counter_clockwise_through_the_start() {
        let m = MovingObstacle::new(
            square(),
            Motion::new(Trajectory::Circular {
                center: v(1., -2.),
                angular_speed: std::f64::consts::FRAC_PI_2,
            }),
        );
        close(m.pose(0.0).position, v(1., 1.));
        close(m.pose(1.0).position, v(-2., -2.));
        close(m.pose(4.0).position, v(1., 1.));
        // The shape translates: its vertices keep their offsets from the centroid.
        close(m.at(1.0).vertices()[0], v(-3., -3.));
    }

    #[test]
    fn waypoints_patrol_and_stop() {
        let path = |cyclic| Trajectory::Waypoints {
            points: vec![v(5., 1.), v(5., 5.)],
            speed: 2.0,
            cyclic,
        };
        let m = MovingObstacle::new(square(), Motion::new(path(false)));
        close(m.pose(1.0).position, v(3., 1.));
        close(m.pose(3.0).position, v(5., 3.));
        close(m.pose(100.0).position, v(5., 5.));
        let m = MovingObstacle::new(square(), Motion::new(path(true)));
        // Loop: 4 + 4 + sqrt(32) metres.
        let lap = (8.0 + 32f64.sqrt()) / 2.0;
        close(m.pose(lap + 1.0).position, v(3., 1.));
    }

    #[test]
    fn spin_turns_about_the_reference_point() {
        let m = MovingObstacle::new(
            square(),
            Motion::new(Trajectory::Static).with_spin(std::f64::consts::PI),
        );
        assert_eq!(m.pose(0.5).heading, std::f64::consts::FRAC_PI_2);
        close(m.at(0.5).vertices()[0], v(2., 0.));
        close(m.at(1.0).vertices()[0], v(2., 2.));
    }

    #[test]
    fn bounce_reflects_off_the_walls() {
        let ws = Workspace::new(v(0., 0.), v(10., 10.)).unwrap();
        let seg = Obstacle::Segment(Segment::new(v(4., 5.), v(6., 5.)).unwrap());
        let m = MovingObstacle::new(
            seg,
            Motion::new(Trajectory::Linear {
                velocity: v(1., 0.),
            }),
        );
        let reach = m.reach();
        let m = MovingObstacle::new(
            m.base().clone(),
            Motion::new(Trajectory::Linear {
                velocity: v(1., 0.),
            })
            .with_bounce(&ws, reach),
        );
        // The midpoint may range over [1, 9]: at t = 4 it hits x = 9, at t = 6 it is back at 7.
        close(m.pose(4.0).position, v(9., 5.));
        close(m.pose(6.0).position, v(7., 5.));
        close(m.pose(4.0 + 16.0).position, v(9., 5.));
        for t in 0..40 {
            let o = m.at(t as f64 * 0.7);
            assert!(o.vertices().iter().all(|p| ws.contains(*p)));
        }
    }

    #[test]
    fn vertex_speed_bound_covers_spin() {
        let m = MovingObstacle::new(
            square(),
            Motion::new(Trajectory::Linear {
                velocity: v(3., 4.),
            })
            .with_spin(2.0),
        );
        let bound = m.max_vertex_speed(0.0, 1.0);
        let dt = 1e-4;
        for k in 0..100 {
            let t = k as f64 * 0.01;
            for (a, b) in m.at(t).vertices().iter().zip(m.at(t + dt).vertices()) {
                assert!(a.distance(*b) / dt <= bound + 1e-6);
            }
        }
    }
}
