//! A greedy any-angle pass over the lattice trajectory: the lattice's 16 directions make a
//! straight stretch up to 2.7% longer than it is, and its vertices keep half an edge more
//! clearance than the robot needs. From where the robot is, the pass jumps straight at v0 to
//! the farthest later sample it can reach no later than the lattice trajectory does, with the
//! continuous check clear, and from where it could wait for the lattice trajectory to catch up.
//! When no jump is clear it waits and follows the lattice trajectory's next piece. Every time
//! stays at or ahead of the lattice schedule, so the arrival never gets later.

use crate::field::clear;
use ppide_geometry::DVec2;
use ppide_motion::MovingObstacle;

/// How many samples ahead a jump may reach (besides the goal, which is always tried).
pub const LOOKAHEAD: usize = 48;

/// The shortened samples of `s` (a valid trajectory for clearance `need` at `speed`).
pub(crate) fn shorten(
    obstacles: &[MovingObstacle],
    need: f64,
    speed: f64,
    s: &[(f64, DVec2)],
) -> Vec<(f64, DVec2)> {
    let last = s.len() - 1;
    let mut out = vec![s[0]];
    // At sample k's position at time t <= s[k].0, free to wait there until s[k].0.
    let (mut t, mut k) = (s[0].0, 0);
    while k < last {
        let from = s[k].1;
        // The goal first, then the samples within reach, farthest first.
        let near = (k + 1..=last.min(k + LOOKAHEAD)).rev();
        let jump = std::iter::once(last).chain(near).find_map(|j| {
            let (due, to) = s[j];
            let arrive = t + from.distance(to) / speed;
            let useful = to != from && arrive <= due;
            let fits = useful
                && clear(obstacles, need, (from, to), (t, arrive))
                && (j == last || clear(obstacles, need, (to, to), (arrive, due)));
            fits.then_some((j, arrive))
        });
        match jump {
            Some((j, arrive)) => {
                out.push((arrive, s[j].1));
                (t, k) = (arrive, j);
            }
            None => {
                // Wait for the lattice schedule, then follow its next piece.
                if t < s[k].0 {
                    out.push(s[k]);
                }
                out.push(s[k + 1]);
                (t, k) = (s[k + 1].0, k + 1);
            }
        }
    }
    out
}
