//! A greedy any-angle pass over the lattice trajectory: the lattice's 16 directions make a
//! straight stretch up to 2.7% longer than it is, and its vertices keep half an edge more
//! clearance than the robot needs. From where the robot is, the pass jumps straight at v0 to
//! the farthest later sample it can reach no later than the lattice trajectory does, with the
//! continuous check clear, and from where it could wait for the lattice trajectory to catch up.
//! When no jump is clear it waits and follows the lattice trajectory's next piece. Every time
//! stays at or ahead of the lattice schedule, so the arrival never gets later.

use crate::field::{Need, clear};
use ppide_geometry::DVec2;
use ppide_motion::MovingObstacle;

/// How many samples ahead a jump may reach (besides the goal, which is always tried).
pub const LOOKAHEAD: usize = 48;

/// What a trajectory is checked against: the obstacles, the clearance needed from each, the
/// time its samples count from, and the robot's top speed.
#[derive(Clone, Copy)]
pub struct Among<'a> {
    /// The obstacles.
    pub obstacles: &'a [MovingObstacle],
    /// The clearance needed from each.
    pub needs: &'a [Need],
    /// The absolute time of τ = 0, s.
    pub origin: f64,
    /// v0, m/s.
    pub speed: f64,
}

/// The shortened samples of `s` (a valid trajectory among `among`). When the last sample is the
/// goal, arriving there early ends the run; otherwise (`ends_at_goal` false: a plan to a
/// horizon) the robot must also stand clear at the last position until the last sample's time.
pub fn shorten(among: Among<'_>, s: &[(f64, DVec2)], ends_at_goal: bool) -> Vec<(f64, DVec2)> {
    let Among {
        obstacles,
        needs,
        origin,
        speed,
    } = among;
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
                && clear(obstacles, needs, origin, (from, to), (t, arrive))
                && ((j == last && ends_at_goal)
                    || clear(obstacles, needs, origin, (to, to), (arrive, due)));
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
