//! The contract every controller's motion is held to (the promises of
//! [`crate::Decision::motion`]), checked by the harness in release builds too.

use crate::{Mission, TimedPath};
use ppide_geometry::DVec2;
use ppide_trace::Violation;

/// Relative slack on the speed limit: a motion built at exactly v0 comes out a few ulps faster
/// after interpolation and clamping into the workspace.
pub const SPEED_SLACK: f64 = 1e-9;

/// Absolute slack on a move, m: rounding in interpolated positions (a few ulps of coordinates
/// up to 10⁹ m, `ppide_scene::limits`), so that a sample repeated with a rounded position is
/// not a jump. Far below anything the judge or a picture could tell apart. It is allowed once
/// per motion, not once per sample: the whole motion's length is held to v0 over its duration
/// plus this slack, so zero-time micro-moves cannot be chained into a jump.
pub const MOVE_SLACK: f64 = 1e-6;

/// The most samples a round's motion may have. The judge's work grows with the samples, and a
/// round of any built-in controller has a few dozen at most (a space-time plan cut to its
/// round); far more is a controller bug, refused rather than judged for ever.
pub const MAX_MOTION_SAMPLES: usize = 1024;

/// Checks a controller's motion for the round `round` starting at `t` with the robot at `pos`:
/// at least two and at most [`MAX_MOTION_SAMPLES`] samples, the first at `(t, pos)`, every
/// sample finite and inside the workspace, times never decreasing, no move faster than v0 (a
/// move in zero time is a jump) and the moves' excess over v0 within the slack in all, and ending by the round's
/// end. A violation is a failed run, never a silent correction: a controller bug must neither
/// teleport the robot nor be hidden. (A motion that ends early is no violation: the harness
/// holds the robot still for the rest of the round, judges that too, and records it.)
pub fn check_contract(
    motion: &TimedPath,
    round: usize,
    t: f64,
    pos: DVec2,
    mission: &Mission,
) -> Result<(), Violation> {
    let s = motion.samples();
    if s.len() < 2 {
        return Err(Violation::TooFewSamples { round });
    }
    if s.len() > MAX_MOTION_SAMPLES {
        return Err(Violation::TooManySamples {
            round,
            samples: s.len(),
        });
    }
    if s[0] != (t, pos) {
        return Err(Violation::StartsElsewhere { round });
    }
    for (k, &(time, p)) in s.iter().enumerate() {
        if !(time.is_finite() && p.is_finite()) {
            return Err(Violation::NotFinite { round, sample: k });
        }
        if !mission.workspace.contains(p) {
            return Err(Violation::LeavesWorkspace { round, sample: k });
        }
    }
    check_moves(s, round, mission.speed)?;
    let (end, _) = motion.end();
    if end > t + mission.round * (1.0 + SPEED_SLACK) {
        return Err(Violation::EndsAfterRound { round });
    }
    Ok(())
}

/// Every move between two samples: forward in time and no faster than v0, and what the moves
/// exceed v0 by, added up over the motion, within [`MOVE_SLACK`].
fn check_moves(s: &[(f64, DVec2)], round: usize, speed: f64) -> Result<(), Violation> {
    let mut excess = 0.0;
    for (k, w) in s.windows(2).enumerate() {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        let sample = k + 1;
        if t1 < t0 {
            return Err(Violation::TimeRunsBackwards { round, sample });
        }
        let dt = t1 - t0;
        let over = a.distance(b) - speed * dt * (1.0 + SPEED_SLACK);
        if over > MOVE_SLACK {
            let moved = a.distance(b);
            return Err(if dt == 0.0 {
                Violation::Teleport { round, sample }
            } else {
                Violation::TooFast {
                    round,
                    sample,
                    speed: moved / dt,
                    limit: speed,
                }
            });
        }
        excess += over.max(0.0);
        if excess > MOVE_SLACK {
            return Err(Violation::SlackChained { round, sample });
        }
    }
    Ok(())
}
