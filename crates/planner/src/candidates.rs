//! The timed candidate motions the safety check chooses from each round, over a horizon of at
//! least two rounds: follow the plan at full speed or slower, stop along it and wait, wait
//! where the robot stands, evasive straight moves in many headings and at two speeds (in the
//! spirit of the dynamic window approach), back along the way the robot came, and the rest of
//! last round's choice.

use ppide_geometry::{DVec2, Workspace, World};
use ppide_sim::TimedPath;

/// Speeds (fractions of v0) at which the plan is followed.
pub const FOLLOW_SPEEDS: [f64; 4] = [1.0, 0.75, 0.5, 0.25];
/// Where along the plan the robot may stop and wait, as fractions of one round's travel.
pub const STOP_FRACTIONS: [f64; 3] = [0.25, 0.5, 0.75];
/// Headings of the evasive moves (evenly spaced).
pub const HEADINGS: usize = 16;
/// Speeds (fractions of v0) of the evasive moves.
pub const EVASIVE_SPEEDS: [f64; 2] = [1.0, 0.5];

/// One candidate: a timed motion over the horizon and the planned distance left from its end.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// What kind of move it is (for traces and tests).
    pub kind: CandidateKind,
    /// The motion, from the robot's position now to the horizon's end.
    pub motion: TimedPath,
    /// The planned remaining distance to the goal from where it ends (an estimate off the
    /// plan: straight to a plan vertex, then along the plan).
    pub remaining: f64,
}

/// The kinds of candidate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CandidateKind {
    /// Along the plan at this fraction of v0.
    Follow(f64),
    /// Along the plan at v0 for this fraction of a round's travel, then waiting.
    StopAt(f64),
    /// Standing still.
    Wait,
    /// Straight in this heading (rad) at this fraction of v0, for the whole horizon or (when
    /// the flag is set) for one round and then waiting.
    Evade(f64, f64, bool),
    /// Back along the robot's own trail.
    Back,
    /// The rest of last round's choice.
    Tail,
}

/// What the candidates are made from.
pub struct Setting<'a> {
    /// The robot's position and the round's start time.
    pub pos: DVec2,
    /// The round's start time, s.
    pub t: f64,
    /// The robot's top speed, m/s.
    pub speed: f64,
    /// The round length, s.
    pub round: f64,
    /// The horizon's end, s.
    pub until: f64,
    /// The goal.
    pub goal: DVec2,
    /// The workspace (the robot's centre stays in it).
    pub workspace: &'a Workspace,
    /// The world the plan was made in (to tell which plan vertices an end point reaches).
    pub world: &'a World,
    /// This round's plan, from the robot's position to the goal, if there is one.
    pub plan: Option<&'a [DVec2]>,
    /// The robot's earlier positions, oldest first (where it stands now is `pos`).
    pub trail: &'a [DVec2],
    /// Last round's chosen motion.
    pub previous: Option<&'a TimedPath>,
}

/// Plan vertices an off-plan candidate may rejoin the plan at (the first few: the horizon is
/// a few rounds, so the robot is never far from the plan's start).
const REJOIN: usize = 4;

/// The planned remaining distance from `e`: the length of a path that is valid in the planning
/// world, straight from `e` to one of the plan's first vertices that it reaches, then along the
/// plan; `None` when it reaches none of them. (For a point on the plan, follow candidates give
/// the exact rest of the plan instead.) Without a plan, straight to the goal.
fn remaining(plan: Option<&[DVec2]>, world: &World, goal: DVec2, e: DVec2) -> Option<f64> {
    let Some(plan) = plan.filter(|p| p.len() >= 2) else {
        return Some(e.distance(goal));
    };
    let mut rest: Vec<f64> = vec![0.0; plan.len()];
    for k in (0..plan.len() - 1).rev() {
        rest[k] = rest[k + 1] + plan[k].distance(plan[k + 1]);
    }
    (0..plan.len().min(REJOIN + 1))
        .rev()
        .filter(|&j| e == plan[j] || world.reach(e, plan[j]))
        .map(|j| e.distance(plan[j]) + rest[j])
        .min_by(f64::total_cmp)
}

/// The rest of a polyline beyond arclength `s` from its start.
fn beyond(plan: &[DVec2], s: f64) -> f64 {
    let total: f64 = plan.windows(2).map(|w| w[0].distance(w[1])).sum();
    (total - s).max(0.0)
}

/// How far a ray from `p` in direction `d` (unit) runs inside the workspace.
pub(crate) fn room(ws: &Workspace, p: DVec2, d: DVec2) -> f64 {
    let (lo, hi) = (ws.min(), ws.max());
    let axis = |x: f64, dx: f64, lo: f64, hi: f64| {
        if dx > 0.0 {
            (hi - x) / dx
        } else if dx < 0.0 {
            (lo - x) / dx
        } else {
            f64::INFINITY
        }
    };
    axis(p.x, d.x, lo.x, hi.x)
        .min(axis(p.y, d.y, lo.y, hi.y))
        .max(0.0)
}

/// Every candidate for this round.
pub fn candidates(s: &Setting) -> Vec<Candidate> {
    let mut out = Vec::with_capacity(8 + 4 * HEADINGS);
    // Ends that rejoin no plan vertex count as worse than standing still.
    let stuck = s.plan.map_or(0.0, |p| beyond(p, 0.0)) + s.speed * (s.until - s.t);
    let mut push = |kind: CandidateKind, motion: TimedPath| {
        if !motion.inside(s.workspace) || motion.start() != (s.t, s.pos) {
            return;
        }
        let end = motion.end().1;
        let remaining = match (kind, s.plan) {
            (CandidateKind::Follow(_) | CandidateKind::StopAt(_), Some(plan)) => {
                beyond(plan, motion.length())
            }
            _ => remaining(s.plan, s.world, s.goal, end).unwrap_or(stuck + s.pos.distance(end)),
        };
        out.push(Candidate {
            kind,
            motion,
            remaining,
        });
    };
    if let Some(plan) = s.plan.filter(|p| p.len() >= 2) {
        for f in FOLLOW_SPEEDS {
            push(
                CandidateKind::Follow(f),
                TimedPath::along(plan, s.speed * f, s.t, s.until),
            );
        }
        for f in STOP_FRACTIONS {
            let stop_at = s.t + f * s.round;
            push(
                CandidateKind::StopAt(f),
                TimedPath::along(plan, s.speed, s.t, stop_at).hold_until(s.until),
            );
        }
    }
    push(CandidateKind::Wait, TimedPath::wait(s.pos, s.t, s.until));
    if let Some(prev) = s.previous
        && prev.end().0 > s.t
        && s.workspace.clamp(prev.position(s.t)) == s.pos
    {
        let tail = prev.between(s.t, s.until).clamped(s.workspace);
        push(CandidateKind::Tail, tail.hold_until(s.until));
    }
    if !s.trail.is_empty() {
        let mut back = vec![s.pos];
        back.extend(s.trail.iter().rev().copied().filter(|&p| p != s.pos));
        if back.len() >= 2 {
            push(
                CandidateKind::Back,
                TimedPath::along(&back, s.speed, s.t, s.until),
            );
        }
    }
    for k in 0..HEADINGS {
        let heading = k as f64 * std::f64::consts::TAU / HEADINGS as f64;
        let d = DVec2::from_angle(heading);
        let free = room(s.workspace, s.pos, d);
        for f in EVASIVE_SPEEDS {
            let speed = s.speed * f;
            for one_round in [false, true] {
                let secs = if one_round { s.round } else { s.until - s.t };
                let len = (speed * secs).min(free);
                let end = s.pos + d * len;
                push(
                    CandidateKind::Evade(heading, f, one_round),
                    TimedPath::along(&[s.pos, end], speed, s.t, s.until),
                );
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn remaining_rejoins_the_plan_where_it_can() {
        let ws = Workspace::new(v(0., 0.), v(20., 20.)).unwrap();
        // A wall the plan goes round: from (4, 2) the robot cannot cut to (10, 10).
        let wall = ppide_geometry::Segment::new(v(5., -1.), v(5., 9.)).unwrap();
        let world = World::new(ws, vec![ppide_geometry::Obstacle::Segment(wall)]);
        let plan = [v(0., 0.), v(5., 9.), v(10., 10.)];
        let goal = v(10., 10.);
        let to_corner = v(0., 0.).distance(v(5., 9.));
        let last = v(5., 9.).distance(v(10., 10.));
        let r = remaining(Some(&plan), &world, goal, v(2., 4.)).unwrap();
        assert!((r - (v(2., 4.).distance(v(5., 9.)) + last)).abs() < 1e-12);
        assert!((beyond(&plan, 1.0) - (to_corner + last - 1.0)).abs() < 1e-12);
        // Behind the wall it reaches the goal directly.
        assert_eq!(remaining(Some(&plan), &world, goal, v(7., 10.)), Some(3.0));
        assert_eq!(remaining(None, &world, goal, v(10., 7.)), Some(3.0));
    }

    #[test]
    fn every_kind_is_offered_and_stays_in_the_workspace() {
        let ws = Workspace::new(v(0., 0.), v(20., 20.)).unwrap();
        let plan = [v(1., 1.), v(19., 10.)];
        let trail = [v(0.2, 0.2), v(0.5, 0.5)];
        let world = World::new(ws, Vec::new());
        let s = Setting {
            world: &world,
            pos: v(1., 1.),
            t: 3.0,
            speed: 2.0,
            round: 1.0,
            until: 5.0,
            goal: v(19., 10.),
            workspace: &ws,
            plan: Some(&plan),
            trail: &trail,
            previous: None,
        };
        let c = candidates(&s);
        assert!(c.iter().all(|c| c.motion.inside(&ws)));
        assert!(c.iter().all(|c| c.motion.start() == (3.0, v(1., 1.))));
        assert!(c.iter().all(|c| c.motion.end().0 == 5.0));
        for kind in [
            CandidateKind::Follow(1.0),
            CandidateKind::StopAt(0.5),
            CandidateKind::Wait,
            CandidateKind::Back,
        ] {
            assert!(c.iter().any(|c| c.kind == kind), "{kind:?}");
        }
        let best = c
            .iter()
            .min_by(|a, b| a.remaining.total_cmp(&b.remaining))
            .unwrap();
        assert_eq!(best.kind, CandidateKind::Follow(1.0));
        // Evasive moves toward the near walls are cut at the wall.
        assert!(
            c.iter()
                .any(|c| matches!(c.kind, CandidateKind::Evade(h, _, _) if h > 3.0))
        );
    }
}
