//! The planned trajectory as the harness will execute it: cut into rounds exactly as
//! `ppide_planner::run_with` asks for them, and checked round by round by the same judge.

use ppide_geometry::DVec2;
use ppide_planner::TimedPath;
use ppide_planner::judge::judge;
use ppide_scene::DynamicProblem;

/// The position at time t on samples `s` (non-decreasing times; held outside them).
fn position(s: &[(f64, DVec2)], t: f64) -> DVec2 {
    let k = s.partition_point(|x| x.0 <= t);
    if k == 0 {
        return s[0].1;
    }
    if k == s.len() {
        return s[k - 1].1;
    }
    let ((ta, a), (tb, b)) = (s[k - 1], s[k]);
    if tb > ta {
        a.lerp(b, (t - ta) / (tb - ta))
    } else {
        b
    }
}

/// The round from `t` to `end` of a trajectory that ends on `goal`, starting exactly at
/// `(t, pos)` (where the harness has the robot) and stopping at the arrival: the last sample,
/// kept exactly so that the harness sees the goal.
pub(crate) fn round_motion(
    s: &[(f64, DVec2)],
    goal: DVec2,
    t: f64,
    pos: DVec2,
    end: f64,
) -> TimedPath {
    let mut out = vec![(t, pos)];
    let last = s.len() - 1;
    for (k, &(ts, p)) in s.iter().enumerate() {
        if ts <= t {
            continue;
        }
        if ts >= end && !(k == last && ts <= end) {
            break;
        }
        out.push((ts, p));
        if k == last && p == goal {
            return TimedPath::from_samples(out);
        }
    }
    out.push((end, position(s, end)));
    TimedPath::from_samples(out)
}

/// What the judge says of a whole trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Verdict {
    /// Collision-free, and it arrives within the time limit.
    Clear,
    /// The first collision: its time and obstacle.
    Collision(f64, usize),
    /// Collision-free, but the harness would stop at the time limit before the arrival.
    Late,
}

/// Judges the trajectory executed round by round as the harness does (the same cuts, the same
/// judge, the problem's radius).
pub(crate) fn verdict(problem: &DynamicProblem, s: &[(f64, DVec2)]) -> Verdict {
    let (mut t, mut pos) = (0.0, problem.start);
    while t < problem.time_limit {
        let motion = round_motion(s, problem.goal, t, pos, t + problem.round);
        let judged = judge(&problem.obstacles, &motion, problem.radius);
        if let Some(c) = judged.collisions.first() {
            return Verdict::Collision(c.time, c.obstacle);
        }
        if motion.arrival(problem.goal).is_some() {
            return Verdict::Clear;
        }
        pos = motion.end().1;
        t += problem.round;
    }
    Verdict::Late
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn rounds_start_where_the_robot_is_and_stop_on_the_goal() {
        let s = [(0.0, v(0., 0.)), (1.5, v(0., 0.)), (3.5, v(2., 0.))];
        let goal = v(2., 0.);
        let r0 = round_motion(&s, goal, 0.0, v(0., 0.), 1.0);
        assert_eq!(r0.samples(), &[(0.0, v(0., 0.)), (1.0, v(0., 0.))]);
        let r1 = round_motion(&s, goal, 1.0, v(0., 0.), 2.0);
        assert_eq!(
            r1.samples(),
            &[(1.0, v(0., 0.)), (1.5, v(0., 0.)), (2.0, v(0.5, 0.))]
        );
        let r3 = round_motion(&s, goal, 3.0, v(1.5, 0.), 4.0);
        assert_eq!(r3.end(), (3.5, goal));
        assert_eq!(r3.arrival(goal), Some(3.5));
        // Arriving exactly at the round's end is arriving in that round.
        let r = round_motion(&s, goal, 2.5, v(1.0, 0.), 3.5);
        assert_eq!(r.arrival(goal), Some(3.5));
    }
}
