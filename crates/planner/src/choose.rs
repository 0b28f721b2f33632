//! The timed safety check: every candidate motion against every obstacle's predicted
//! trajectory, at every instant of the horizon, in configuration space (the robot's centre
//! must stay `need` away: its radius plus the margin), and the choice among them.

use crate::candidates::Candidate;
use ppide_geometry::{DVec2, distance_point_segment};
use ppide_motion::MovingObstacle;
use ppide_motion::clearance::{Check, check};
use ppide_sim::TimedPath;

/// The largest obstacle motion within one sub-step of the safety check, m. Sub-stepped
/// distances are reduced by it (the check is conservative), so it is also the excess clearance
/// the check demands from rotating or accelerating obstacles.
pub const SAFETY_STEP: f64 = 0.02;

/// The most sub-steps the timed check measures in one round, over all candidates, escapes and
/// obstacles, the receding mode's plan and its fallback together. Obstacles that turn fast and
/// far (a vertex 80 m from the centre, at 1 rad/s: 4000 sub-steps a second where it is near)
/// made one round take a second and a run of thousands of rounds take hours. Once a round has
/// spent it (counted by `Clearance::substeps`, so the last check may overrun it by one check's
/// sub-steps), every check left is taken as failing at its start: conservative, never
/// optimistic. About 0.2 s of checking on this machine; Table 3's busiest round measures
/// 9.1·10⁵ (the speed sweep's 4.5 m/s obstacles; 4.0·10⁵ at 50 obstacles), so none of its
/// rounds reaches it (docs/scenario.md).
pub const MAX_CHECK_SUBSTEPS: usize = 1_000_000;

/// What is left of a round's [`MAX_CHECK_SUBSTEPS`].
#[derive(Debug)]
pub struct Budget {
    left: usize,
}

impl Budget {
    /// A whole round's budget.
    pub fn new() -> Budget {
        Budget {
            left: MAX_CHECK_SUBSTEPS,
        }
    }

    /// Whether any is left.
    fn any(&self) -> bool {
        self.left > 0
    }

    /// Spends what a check took (`Clearance::substeps`).
    fn spend(&mut self, substeps: usize) {
        self.left = self.left.saturating_sub(substeps);
    }
}

impl Default for Budget {
    fn default() -> Budget {
        Budget::new()
    }
}

/// What the check found for one candidate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// The first predicted time closer than `need` (the horizon's end if never).
    pub safe_until: f64,
    /// The smallest predicted clearance beyond what was needed (distance from the centre minus
    /// the obstacle's need), capped at 0: negative when the motion comes too close.
    pub min_clearance: f64,
}

impl Verdict {
    /// Whether the whole horizon was predicted clear.
    pub fn safe(&self, until: f64) -> bool {
        self.safe_until >= until
    }
}

/// Where an obstacle can be during the horizon: within `radius` of `centre`.
pub struct Reach {
    centre: DVec2,
    radius: f64,
}

/// The bounding discs of every obstacle over [t0, t1], for cheap rejection.
pub fn reaches(futures: &[MovingObstacle], t0: f64, t1: f64) -> Vec<Reach> {
    futures
        .iter()
        .map(|o| Reach {
            centre: o.pose(t0).position,
            radius: o.reach() + o.max_vertex_speed(t0, t1) * (t1 - t0),
        })
        .collect()
}

/// The clearance each obstacle needs, per round of lead: `by_lead[i][k]` during the
/// (k + 1)-th round after `t` (the last entry beyond).
pub struct Needs {
    /// The round's start, s.
    pub t: f64,
    /// The round length, s.
    pub round: f64,
    /// Per obstacle, per lead.
    pub by_lead: Vec<Vec<f64>>,
}

impl Needs {
    fn at(&self, i: usize, lead: usize) -> f64 {
        let n = &self.by_lead[i];
        n[lead.min(n.len() - 1)]
    }
}

/// Checks one motion against every obstacle's predicted trajectory; obstacle `i` must stay
/// `needs` away, by round of lead. The verdict's clearance is the smallest margin over the
/// need, so it is comparable across obstacles that need different clearances.
pub fn evaluate(
    motion: &TimedPath,
    futures: &[MovingObstacle],
    reach: &[Reach],
    needs: &Needs,
    budget: &mut Budget,
) -> Verdict {
    let until = motion.end().0;
    let mut v = Verdict {
        safe_until: until,
        min_clearance: 0.0,
    };
    for (i, (o, r)) in futures.iter().zip(reach).enumerate() {
        let most = needs.by_lead[i].iter().copied().fold(0.0, f64::max);
        let far = motion
            .pieces()
            .map(|(a, b, _, _)| distance_point_segment(r.centre, a, b))
            .fold(f64::INFINITY, f64::min);
        if far - r.radius >= most {
            continue;
        }
        'pieces: for (a, b, t0, t1) in motion.pieces() {
            // Cut the piece at round boundaries: each round of lead has its own need.
            let mut lead = ((t0 - needs.t) / needs.round).floor().max(0.0) as usize;
            let mut start = t0;
            let lerp = |t: f64| {
                if t1 > t0 {
                    a.lerp(b, (t - t0) / (t1 - t0))
                } else {
                    a
                }
            };
            loop {
                if start >= v.safe_until {
                    break 'pieces;
                }
                let boundary = needs.t + (lead + 1) as f64 * needs.round;
                if boundary <= start && start < t1 {
                    // The division rounded down across a boundary (a piece starting exactly
                    // on one): the piece belongs to the next lead. Checking an empty
                    // interval and stopping there left the whole piece unchecked.
                    lead += 1;
                    continue;
                }
                let end = boundary.min(t1);
                let need = needs.at(i, lead);
                let c = Check {
                    need,
                    cap: need,
                    step: SAFETY_STEP,
                    conservative: true,
                };
                if !budget.any() {
                    v.safe_until = v.safe_until.min(start);
                    break 'pieces;
                }
                let got = check(o, lerp(start), lerp(end), start, end, &c);
                budget.spend(got.substeps);
                v.min_clearance = v.min_clearance.min(got.min - need);
                if let Some(t) = got.first_below {
                    v.safe_until = v.safe_until.min(t);
                    break 'pieces;
                }
                if end >= t1 {
                    break;
                }
                start = end;
                lead += 1;
            }
        }
    }
    v
}

/// What comes after the horizon: from a candidate's end, the robot must still have a way
/// out until `until`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lookout {
    /// Until when an escape from a candidate's end must stay clear, s.
    pub until: f64,
    /// The robot's top speed, m/s.
    pub speed: f64,
    /// The workspace the escapes stay in.
    pub workspace: ppide_geometry::Workspace,
}

/// Headings of the escapes tried from a candidate's end.
pub const ESCAPE_HEADINGS: usize = 16;

/// How long the best escape from `end` (standing still, or straight at full or half speed in
/// one of [`ESCAPE_HEADINGS`] headings, stopping at the workspace's edge) stays clear after
/// `from`, and that escape: `lookout.until` if one stays clear all the way.
fn escape(
    end: DVec2,
    from: f64,
    futures: &[MovingObstacle],
    reach: &[Reach],
    needs: &Needs,
    lookout: &Lookout,
    budget: &mut Budget,
) -> (f64, Option<TimedPath>) {
    let mut best: (f64, Option<TimedPath>) = (f64::NEG_INFINITY, None);
    let mut try_one = |m: TimedPath| {
        if !m.inside(&lookout.workspace) {
            return false;
        }
        let lasting = evaluate(&m, futures, reach, needs, budget).safe_until;
        if lasting > best.0 {
            best = (lasting, Some(m));
        }
        best.0 >= lookout.until
    };
    if try_one(TimedPath::wait(end, from, lookout.until)) {
        return best;
    }
    let secs = lookout.until - from;
    for k in 0..ESCAPE_HEADINGS {
        let d = DVec2::from_angle(k as f64 * std::f64::consts::TAU / ESCAPE_HEADINGS as f64);
        let room = crate::candidates::room(&lookout.workspace, end, d);
        for f in [1.0, 0.5] {
            let to = end + d * (lookout.speed * f * secs).min(room);
            if try_one(TimedPath::along(
                &[end, to],
                lookout.speed * f,
                from,
                lookout.until,
            )) {
                return best;
            }
        }
    }
    best
}

/// The candidate's motion followed by its escape: the plan B that the next round is offered
/// again (as the rest of this round's choice), so that the escape the lookout found stays
/// available instead of only being known to exist.
fn with_escape(motion: &TimedPath, escape: Option<TimedPath>) -> TimedPath {
    let Some(e) = escape else {
        return motion.clone();
    };
    let mut samples = motion.samples().to_vec();
    samples.extend(e.samples().iter().skip(1).copied());
    TimedPath::from_samples(samples)
}

/// A motion the robot may take as it is: predicted clear over its whole span, and recoverable
/// (some escape from its end stays clear until `lookout.until`). Returns its verdict and the
/// motion followed by that escape; `None` when it is not both.
pub fn take_as_is(
    motion: &TimedPath,
    futures: &[MovingObstacle],
    reach: &[Reach],
    needs: &Needs,
    lookout: &Lookout,
    budget: &mut Budget,
) -> Option<(Verdict, TimedPath)> {
    let v = evaluate(motion, futures, reach, needs, budget);
    let (until, end) = motion.end();
    if !v.safe(until) {
        return None;
    }
    let (lasting, way_out) = escape(end, until, futures, reach, needs, lookout, budget);
    (lasting >= lookout.until).then(|| (v, with_escape(motion, way_out)))
}

/// The choice among the candidates.
///
/// A candidate is *safe* when it is predicted clear of every obstacle, by the clearances
/// `needs` (radius, margin and each obstacle's recent prediction error at each lead), over its
/// whole span (the horizon), and *recoverable* when, besides, some escape from its end (standing
/// still, or a straight move in one of many headings) stays clear until `lookout.until`: the
/// robot must not end the horizon where it can no longer get away. The recoverable candidate
/// leaving the least planned distance wins (ties: the earlier candidate, so following the plan
/// wins); failing that, the safe one whose best escape lasts longest; failing that, the one
/// predicted to stay clear longest, then the one with the greatest predicted clearance.
///
/// The issue that asked for this check ranked unsafe candidates by clearance alone; we rank
/// by time to predicted contact first, because a motion that is clear for the whole executed
/// round and fails later is better than one that fails now by less; with exact prediction the
/// rest of last round's choice is clear for this round, so the robot never walks into a
/// predicted contact it could have postponed.
///
/// Returns the chosen candidate's index, its verdict, and its motion followed by the best
/// escape found from its end (for the next round's "rest of last round's choice"); `None` when
/// there is no candidate at all.
pub fn choose(
    candidates: &[Candidate],
    futures: &[MovingObstacle],
    reach: &[Reach],
    needs: &Needs,
    lookout: &Lookout,
    budget: &mut Budget,
) -> Option<(usize, Verdict, TimedPath)> {
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    order.sort_by(|&a, &b| candidates[a].remaining.total_cmp(&candidates[b].remaining));
    let mut best_safe: Option<(usize, Verdict, f64, Option<TimedPath>)> = None;
    let mut best_unsafe: Option<(usize, Verdict)> = None;
    for i in order {
        let c = &candidates[i];
        let v = evaluate(&c.motion, futures, reach, needs, budget);
        let (until, end) = c.motion.end();
        if !v.safe(until) {
            let better = best_unsafe.is_none_or(|(_, b)| {
                v.safe_until > b.safe_until
                    || (v.safe_until == b.safe_until && v.min_clearance > b.min_clearance)
            });
            if better {
                best_unsafe = Some((i, v));
            }
            continue;
        }
        let (lasting, way_out) = escape(end, until, futures, reach, needs, lookout, budget);
        if lasting >= lookout.until {
            return Some((i, v, with_escape(&c.motion, way_out)));
        }
        if best_safe.as_ref().is_none_or(|b| lasting > b.2) {
            best_safe = Some((i, v, lasting, way_out));
        }
    }
    if let Some((i, v, _, way_out)) = best_safe {
        return Some((i, v, with_escape(&candidates[i].motion, way_out)));
    }
    best_unsafe.map(|(i, v)| (i, v, candidates[i].motion.clone()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_geometry::{Obstacle, Segment};
    use ppide_motion::{Motion, Trajectory};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    /// A wall sweeping right at 1 m/s, reaching x = 10 at t = 10 + `t`.
    fn wall_arriving_after(t: f64) -> MovingObstacle {
        let wall = Obstacle::Segment(Segment::new(v(-t, 0.), v(-t, 10.)).unwrap());
        MovingObstacle::new(
            wall,
            Motion::new(Trajectory::Linear {
                velocity: v(1., 0.),
            }),
        )
    }

    #[test]
    fn a_wait_starting_on_a_round_boundary_is_checked_all_the_way() {
        // The round starts accumulate like the harness's (t += round), so that for some of
        // them (t + 2 round - t) / round rounds below 2: the wait then began in an empty
        // interval at the boundary, and the check stopped there, leaving the whole wait
        // unchecked (a recorded crowd crossing was declared recoverable that way, and then
        // cornered).
        let round = 0.4;
        let mut t = 0.0;
        let mut missed = Vec::new();
        for k in 0..200 {
            let o = wall_arriving_after(t);
            let futures = [o];
            let until = t + 2.0 * round;
            let reach = reaches(&futures, t, until + 20.0);
            let needs = Needs {
                t,
                round,
                by_lead: vec![vec![0.4; 8]],
            };
            let wait = TimedPath::wait(v(10., 5.), until, until + 20.0);
            let verdict = evaluate(&wait, &futures, &reach, &needs, &mut Budget::new());
            // The wall is 10 m away at t and moves at 1 m/s: it comes within 0.4 m at t + 9.6.
            if (verdict.safe_until - (t + 9.6)).abs() > 0.05 {
                missed.push((k, t, verdict.safe_until));
            }
            t += round;
        }
        assert!(missed.is_empty(), "{missed:?}");
    }

    #[test]
    fn a_check_past_the_round_budget_fails_at_its_start() {
        // A 90 m bar spinning at 1 rad/s about its middle: its ends move at 45 m/s, 2250
        // sub-steps a second where they are near. It sweeps over (45, 10), 40 m below its
        // middle, after a quarter turn (about 1.56 s, with the 0.4 m need). With 3 sub-steps
        // left (the check skips the far ones without counting them), the first round of the
        // wait is checked (a check in progress finishes) and the rest fails at its start.
        let bar = Obstacle::Segment(Segment::new(v(0., 50.), v(90., 50.)).unwrap());
        let o = MovingObstacle::new(bar, Motion::new(Trajectory::Static).with_spin(1.0));
        let futures = [o];
        let reach = reaches(&futures, 0.0, 20.0);
        let needs = Needs {
            t: 0.0,
            round: 1.0,
            by_lead: vec![vec![0.4; 4]],
        };
        let wait = TimedPath::wait(v(45., 10.), 0.0, 20.0);
        let mut small = Budget { left: 3 };
        let verdict = evaluate(&wait, &futures, &reach, &needs, &mut small);
        assert_eq!(verdict.safe_until, 1.0);
        assert!(!small.any());
        // With a whole round's budget the same wait is checked until the bar arrives.
        let verdict = evaluate(&wait, &futures, &reach, &needs, &mut Budget::new());
        assert!((1.5..1.6).contains(&verdict.safe_until), "{verdict:?}");
    }

    #[test]
    fn the_choice_comes_with_its_escape() {
        // Nothing to avoid: the first candidate is recoverable, and its continuation is its
        // motion followed by the escape (standing still at its end until the lookout's end).
        let motion = TimedPath::along(&[v(1., 1.), v(3., 1.)], 1.0, 0.0, 2.0);
        let c = Candidate {
            kind: crate::candidates::CandidateKind::Wait,
            motion: motion.clone(),
            remaining: 0.0,
        };
        let lookout = Lookout {
            until: 6.0,
            speed: 1.0,
            workspace: ppide_geometry::Workspace::new(v(0., 0.), v(10., 10.)).unwrap(),
        };
        let needs = Needs {
            t: 0.0,
            round: 1.0,
            by_lead: Vec::new(),
        };
        let (i, verdict, plan_b) =
            choose(&[c], &[], &[], &needs, &lookout, &mut Budget::new()).unwrap();
        assert_eq!(i, 0);
        assert!(verdict.safe(2.0));
        assert_eq!(plan_b.end(), (6.0, v(3., 1.)));
        assert_eq!(plan_b.between(0.0, 2.0), motion);
    }
}
