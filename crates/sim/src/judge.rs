//! The collision judge: ground truth in continuous time, on the motion actually executed. No
//! controller sees this; it sees only the poses sensed at round boundaries.
//!
//! A collision is, for a disc robot, its centre closer to an obstacle than its radius at some
//! instant; for the paper's point robot (radius 0), the point strictly inside a polygon or
//! crossing a segment, decided exactly. Both are decided on ppide-motion's one sweep
//! ([`ppide_motion::sweep::Sweep`]), the same the loop's safety check walks: in the obstacle's
//! own (body) frame, where the obstacle stands still and the robot moves relative to it, first
//! cut where the obstacle's motion bends (a bounce off a wall, a recorded sample):
//! - on a piece where the obstacle translates uniformly and the robot moves straight, the
//!   relative path is a straight segment and the check is exact (exact predicates for the
//!   point robot; a float distance, accurate to rounding, for the disc);
//! - otherwise the piece is cut into sub-steps in which no point of the obstacle moves more
//!   than [`SUBSTEP_MOVE`], and each sub-step's relative path is taken as straight. The true
//!   relative path stays within that distance of the straight one, so a miss or a graze closer
//!   than [`SUBSTEP_MOVE`] may be judged either way, and nothing deeper is missed.
//!
//! One known limit of the point robot's exact test: it judges each straight chord alone, so a
//! crossing of a segment whose instant falls exactly on a chord's end (a sample of the motion,
//! a round boundary or a sub-step, with the robot's position in the obstacle's frame exactly on
//! the segment) is two touches, and a touch is not a collision. Found by a hand-made test (a
//! wall falling across a robot that reaches it exactly at a round boundary); it takes an exact
//! coincidence of floats (the crossing instant landing on a sample to the last bit), and
//! nothing counts how often it happens in runs. The disc robot (radius > 0) has no such case:
//! its test is a distance.

use crate::timed::TimedPath;
use ppide_motion::MovingObstacle;
use ppide_motion::clearance::{Check, check};
pub use ppide_trace::Collision;

pub use ppide_motion::clearance::SUBSTEP_MOVE;

pub use ppide_motion::clearance::MAX_SUBSTEPS;

/// The point robot's exact test, on the same sweep as the distance check.
pub use ppide_motion::sweep::hits;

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
