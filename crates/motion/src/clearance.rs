//! How close a robot's centre, moving straight from `a` at time `t0` to `b` at `t1`, comes to a
//! moving obstacle. The collision judge asks it about the motion actually executed; the loop's
//! safety check asks it about candidate motions against predicted obstacles.
//!
//! It walks the [`Sweep`] (the judge's exact point-robot test walks the same one): one chord per
//! piece where the obstacle translates uniformly, measured directly, and elsewhere one per
//! sub-step of at most `step` of obstacle motion; the true relative path stays within `step` of
//! such a chord, so a conservative check ([`Check::conservative`]) subtracts it. Sub-steps that
//! are sure to stay at least the cap away are skipped, not measured (conservative advancement:
//! the answer is the one measuring them gives), so a fast-turning obstacle far from the robot
//! costs a chord now and then rather than one every `step` of its fastest point's motion.

use crate::MovingObstacle;
use crate::sweep::{Piece, Sweep, substeps_for};
use ppide_geometry::DVec2;

pub use crate::sweep::{MAX_SUBSTEPS, SUBSTEP_MOVE};

/// Samples along a relative chord that enters a polygon, to estimate how deep it goes.
const DEPTH_SAMPLES: usize = 16;

/// What to look for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check {
    /// A distance below this is a violation; its first time is reported.
    pub need: f64,
    /// Distances at or above this need not be exact: a lower bound is enough. Set it to
    /// `need` to only detect violations cheaply, or to infinity for the true minimum.
    pub cap: f64,
    /// The largest obstacle motion within one sub-step, metres.
    pub step: f64,
    /// Subtract `step` from sub-stepped distances, so the result never overstates clearance.
    pub conservative: bool,
}

/// The outcome of a check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// The smallest distance from the robot's centre to the obstacle over the interval:
    /// 0 when touching, negative inside a polygon (minus the depth, estimated by sampling);
    /// when it is at least `cap`, only a lower bound.
    pub min: f64,
    /// The first time the distance was below `need`, if it was.
    pub first_below: Option<f64>,
    /// The distance evaluations the check took (the broad phase's counts one): its cost, for
    /// callers that bound their work.
    pub substeps: usize,
}

/// The distance from the relative chord pq (body frame) to the obstacle's base shape, with the
/// depth estimated when it enters a polygon, and the distance evaluations that took (one, or
/// one and the depth's samples: what [`Clearance::substeps`] counts).
fn chord_distance(o: &MovingObstacle, p: DVec2, q: DVec2) -> (f64, usize) {
    let d = o.base().distance_to_segment(p, q);
    if d > 0.0 {
        return (d, 1);
    }
    let depth = (0..=DEPTH_SAMPLES)
        .map(|k| {
            o.base()
                .signed_distance(p.lerp(q, k as f64 / DEPTH_SAMPLES as f64))
        })
        .fold(0.0, f64::min);
    (depth, 2 + DEPTH_SAMPLES)
}

/// How close the robot, moving straight from `a` at `t0` to `b` at `t1`, comes to `o`.
pub fn check(o: &MovingObstacle, a: DVec2, b: DVec2, t0: f64, t1: f64, c: &Check) -> Clearance {
    // An obstacle that does not exist during the interval is never near.
    let Some(sweep) = Sweep::new(o, a, b, t0, t1) else {
        return Clearance {
            min: f64::INFINITY,
            first_below: None,
            substeps: 0,
        };
    };
    // The broad phase bounds the true distance, but where the obstacle does not translate
    // uniformly the chords measured below stand within `step` of the true relative path, and
    // a conservative check subtracts `step` again: the bound must clear both to stand for what
    // measuring them gives (found at 100,000 cases: a conservative chord below `need` that
    // the bound had declared clear).
    let margin = if o.uniform_on(t0, t1) {
        0.0
    } else if c.conservative {
        2.0 * c.step
    } else {
        c.step
    };
    let far = sweep.lower_bound() - margin;
    if far >= c.cap.max(c.need) {
        return Clearance {
            min: far,
            first_below: None,
            substeps: 1,
        };
    }
    let mut out = Clearance {
        min: f64::INFINITY,
        first_below: None,
        substeps: 1,
    };
    for piece in sweep.pieces(c.step) {
        check_piece(&sweep, &piece, c, &mut out);
    }
    out
}

/// Checks one piece of the sweep: exactly in one chord if the obstacle translates uniformly,
/// else in sub-steps; adds to `out`.
fn check_piece(sweep: &Sweep, piece: &Piece, c: &Check, out: &mut Clearance) {
    let o = sweep.obstacle();
    let slack = if !piece.uniform && c.conservative {
        c.step
    } else {
        0.0
    };
    let steps = piece.steps;
    let skip = Skip::new(sweep, piece, slack, c);
    let mut k = 0;
    while k < steps {
        let (ua, ub) = piece.substep(k);
        let (p, q) = sweep.chord(piece, k);
        let (raw, cost) = chord_distance(o, p, q);
        let d = raw - slack;
        out.substeps += cost;
        out.min = out.min.min(d);
        if d < c.need && out.first_below.is_none() {
            out.first_below = Some(if piece.uniform {
                let (t, n) = first_below_on_chord(o, p, q, ua, ub, c);
                out.substeps += n;
                t
            } else {
                ua
            });
        }
        k += 1;
        let far = skip
            .chords_after(raw, || sweep.robot(ub).distance(o.pose(ub).position))
            .min(steps - k);
        if far > 0 {
            // Every skipped chord is at least `skip.floor` away: only a lower bound is
            // owed there, and no violation can hide in it.
            out.min = out.min.min(skip.floor);
            k += far;
        }
    }
}

/// A margin on [`Skip`]'s bound for rounding in the distances it stands for: absolute, m,
/// and relative to the size of the coordinates (the distances are computed in floats from
/// coordinates up to 1e9, validated in ppide_scene::limits).
const SKIP_TOLERANCE: (f64, f64) = (1e-6, 1e-12);

/// Conservative advancement over a piece's sub-steps: after a chord measured `raw` away, how
/// many of the following chords are sure to be at least `floor` away (the check's cap), so
/// that they need not be measured. The answer is exactly the one measuring them would give:
/// skipped chords change no violation and no distance below the cap.
///
/// Why it holds: the robot's true distance to the obstacle changes at most at the speed of the
/// robot plus that of the obstacle's fastest point (`closing`), and it is at least `raw` where
/// the last chord ends. A later chord joins two true relative positions, so each of its points
/// is within half its length of one of them; its length, in the body frame, is bounded by the
/// relative speed there, which grows with the robot's distance from the reference point.
struct Skip {
    /// No chord is skipped unless it is sure to be at least this far, m (the check's cap).
    floor: f64,
    /// What the bound must clear beyond `floor`: the slack and the rounding margin, m.
    extra: f64,
    /// The duration of one sub-step, s.
    step: f64,
    /// The robot's speed plus the obstacle's fastest point's, m/s.
    closing: f64,
    /// The robot's speed plus the reference point's, m/s.
    drift: f64,
    /// The obstacle's largest turn rate, rad/s.
    turn: f64,
}

impl Skip {
    fn new(sweep: &Sweep, piece: &Piece, slack: f64, c: &Check) -> Skip {
        let o = sweep.obstacle();
        let (a, b, _, _) = sweep.motion();
        let (ta, tb, steps) = (piece.ta, piece.tb, piece.steps);
        let speed = sweep.speed();
        let size = a.abs().max_element().max(b.abs().max_element())
            + o.origin().abs().max_element()
            + o.reach();
        Skip {
            // A piece measured in one chord has nothing to skip.
            floor: if steps > 1 {
                c.cap.max(c.need)
            } else {
                f64::INFINITY
            },
            extra: slack + SKIP_TOLERANCE.0 + SKIP_TOLERANCE.1 * size,
            step: (tb - ta) / steps as f64,
            closing: speed + o.max_vertex_speed(ta, tb),
            drift: speed + o.max_reference_speed(ta, tb),
            turn: o.max_turn_rate(ta, tb),
        }
    }

    /// How many chords after one that measured `raw` (ending where the robot is `from_ref`
    /// away from the obstacle's reference point) are sure to be at least `floor` away.
    fn chords_after(&self, raw: f64, from_ref: impl FnOnce() -> f64) -> usize {
        let room = raw - self.floor - self.extra;
        if room.is_nan() || room <= 0.0 {
            return 0;
        }
        let spread = self.step * (self.drift + self.turn * from_ref()) / 2.0;
        let rate = self.closing + self.step * self.turn * self.drift / 2.0;
        let chords = (room - spread) / rate / self.step;
        if chords >= 1.0 {
            // Saturates at usize::MAX for a still robot beside a still-standing bound.
            chords as usize
        } else {
            0
        }
    }
}

/// The first time along a straight relative chord (from `p` at `ta` to `q` at `tb`) that the
/// distance drops below `need`, to within `step` of relative motion, and the evaluations it
/// took.
fn first_below_on_chord(
    o: &MovingObstacle,
    p: DVec2,
    q: DVec2,
    ta: f64,
    tb: f64,
    c: &Check,
) -> (f64, usize) {
    let n = substeps_for(p.distance(q), c.step);
    let mut cost = 0;
    for k in 0..n {
        let (sa, sb) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        let (d, spent) = chord_distance(o, p.lerp(q, sa), p.lerp(q, sb));
        cost += spent;
        if d < c.need {
            return (ta + (tb - ta) * sa, cost);
        }
    }
    (ta, cost)
}

/// The smallest distance over the interval, exactly where the obstacle translates uniformly
/// and to within `step` elsewhere (a convenience over [`check`]).
pub fn clearance(o: &MovingObstacle, a: DVec2, b: DVec2, t0: f64, t1: f64, need: f64) -> Clearance {
    check(
        o,
        a,
        b,
        t0,
        t1,
        &Check {
            need,
            cap: f64::INFINITY,
            step: SUBSTEP_MOVE,
            conservative: false,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Motion, Trajectory};
    use ppide_geometry::{Obstacle, Polygon, Segment, Workspace};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn square_at(x: f64, y: f64, motion: Motion) -> MovingObstacle {
        let sq = Polygon::new(vec![v(x, y), v(x + 2., y), v(x + 2., y + 2.), v(x, y + 2.)]);
        MovingObstacle::new(Obstacle::Polygon(sq.unwrap()), motion)
    }

    #[test]
    fn a_passing_wall_comes_within_its_closest_distance() {
        // A wall moving right at 1 m/s; the robot waits at (5, 1): closest at t = 5, distance 0.
        let wall = Obstacle::Segment(Segment::new(v(0., 0.), v(0., 2.)).unwrap());
        let m = MovingObstacle::new(
            wall,
            Motion::new(Trajectory::Linear {
                velocity: v(1., 0.),
            }),
        );
        let c = clearance(&m, v(5., 1.), v(5., 1.), 0.0, 4.0, 0.5);
        assert!((c.min - 1.0).abs() < 1e-12, "{c:?}");
        assert_eq!(c.first_below, None);
        let c = clearance(&m, v(5., 1.), v(5., 1.), 0.0, 10.0, 0.5);
        assert_eq!(c.min, 0.0);
        let t = c.first_below.unwrap();
        assert!((t - 4.5).abs() < 0.03, "{t}");
    }

    #[test]
    fn an_obstacle_counts_only_while_present() {
        let m = square_at(0., 0., Motion::new(Trajectory::Static)).present_only(2.0, 3.0);
        // The robot stands inside it from t = 0 to 5: in contact only from 2 to 3.
        let c = clearance(&m, v(1., 1.), v(1., 1.), 0.0, 5.0, 0.0);
        assert_eq!(c.first_below, Some(2.0));
        let before = clearance(&m, v(1., 1.), v(1., 1.), 0.0, 1.5, 0.5);
        assert_eq!(before.first_below, None);
        assert_eq!(before.min, f64::INFINITY);
    }

    #[test]
    fn depth_inside_a_polygon_is_negative() {
        let m = square_at(0., 0., Motion::new(Trajectory::Static));
        let c = clearance(&m, v(-1., 1.), v(3., 1.), 0.0, 1.0, 0.0);
        assert!((c.min + 1.0).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn a_bouncing_block_is_checked_exactly_piece_by_piece() {
        let ws = Workspace::new(v(0., 0.), v(10., 10.)).unwrap();
        let plain = square_at(
            6.,
            4.,
            Motion::new(Trajectory::Linear {
                velocity: v(2., 0.),
            }),
        );
        let m = square_at(
            6.,
            4.,
            Motion::new(Trajectory::Linear {
                velocity: v(2., 0.),
            })
            .with_bounce(&ws, plain.reach()),
        );
        // The centre starts at x = 7, meets the wall limit x = 10 - √2 at t = (3 - √2) / 2.
        let bp = m.breakpoints(0.0, 2.0);
        assert_eq!(bp.len(), 1);
        assert!((bp[0] - (3.0 - 2f64.sqrt()) / 2.0).abs() < 1e-12);
        assert!(m.uniform_on(0.0, bp[0]) && m.uniform_on(bp[0], 2.0));
        assert!(!m.uniform_on(0.0, 2.0));
        // A robot waiting just left of where the block comes back to: x = 5 at t = 2.
        let c = clearance(&m, v(4.5, 5.), v(4.5, 5.), 0.0, 2.0, 0.0);
        let back_at = 10.0 - 2f64.sqrt() - 2.0 * (2.0 - bp[0]);
        assert!((c.min - (back_at - 1.0 - 4.5)).abs() < 1e-9, "{c:?}");
    }

    #[test]
    fn conservative_substeps_never_overstate_clearance() {
        let m = square_at(-1., -1., Motion::new(Trajectory::Static).with_spin(1.0));
        let exact = clearance(&m, v(0., 3.), v(0., 3.), 0.0, 1.0, 0.0).min;
        let safe = check(
            &m,
            v(0., 3.),
            v(0., 3.),
            0.0,
            1.0,
            &Check {
                need: 0.0,
                cap: f64::INFINITY,
                step: 0.1,
                conservative: true,
            },
        );
        // The corner of the spinning square comes within 3 - √2 of the robot.
        assert!(safe.min <= 3.0 - 2f64.sqrt() + 1e-9, "{safe:?}");
        // Unconservative sub-steps are within a step's deviation of the truth.
        assert!((exact - (3.0 - 2f64.sqrt())).abs() < 0.02, "{exact}");
    }
}
