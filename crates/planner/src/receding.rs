//! The receding-horizon stage of the `receding` mode: every round, the robot's trajectory over
//! the next [`SimConfig::lookahead`](crate::SimConfig) seconds, planned in space-time among the
//! predicted obstacles by the safe-interval search of ppide-sipp, guided beyond the horizon by
//! the static route.
//!
//! The search runs on a lattice over the square the robot can reach within the lookahead,
//! aligned to a fixed grid so that consecutive rounds see the same points. Each obstacle is an
//! obstacle moving along its prediction; the clearance kept from it grows with the time ahead
//! as its prediction errors do (a [`Need`] through the timed check's per-lead clearances, which
//! it bounds from above, so that the check can agree). The plan minimises the estimated
//! arrival: when the robot can stand clear until the horizon (or reaches the goal), plus the
//! route's time to go from there ([`RouteGuide`]). Last round's trajectory, still clear, is the
//! ceiling the search must beat (the warm start). When neither passes the loop's check (no
//! straight escape from its end stays clear through the lookout), the same search, held clear
//! through the lookout ([`plan_clear_for`]), looks for a plan that is its own escape.

use crate::choose::Needs;
use ppide_geometry::{DVec2, Workspace, World};
use ppide_motion::MovingObstacle;
use ppide_sim::TimedPath;
use ppide_sipp::{
    Among, Bounds, Field, FieldFrame, Guide, Lattice, Moves, Need, SearchOutcome, Target, samples,
    search,
};

/// Lattice cells along the lookahead's reach (v0 × lookahead): the lattice spacing scales with
/// the robot's speed and lookahead, 0.25 m for Table 3's 3 m/s over 4 s.
pub const CELLS_PER_REACH: f64 = 48.0;

/// The most states one round's search expands; past it the round falls back to the timed
/// candidates.
pub const MAX_ROUND_EXPANSIONS: usize = 60_000;

/// The most search states one round creates.
pub const MAX_ROUND_STATES: usize = 400_000;

/// The most rounds of lead the predictions cover for the lookahead (with very short rounds).
pub const MAX_LEAD_ROUNDS: usize = 80;

/// The heuristic's weight in the round's search (weighted A*): the search expands an order of
/// magnitude fewer states than exact A* (1.0), which explores every detour as good as the best
/// when obstacles delay the robot; the plan's time to go is within this factor of the best.
pub const SEARCH_WEIGHT: f64 = 1.5;

/// The smallest obstacle motion the round's safe intervals resolve, m: the reference's 1 cm.
/// At 5 cm the intervals lost the overtaking pair's only escape (tests/reference.rs), 5 cm
/// wide, and the robot fell back to the timed candidates and was cornered; 1 cm costs no
/// measurable time (held-out seeds 100001..100030, 50 obstacles, oracle: round median
/// 1218 µs against 1230 µs at 5 cm).
pub const ROUND_QUANTUM: f64 = 0.01;

/// The most lattice points of one round's window (a 193 × 193 lattice at the default cells).
const MAX_WINDOW_POINTS: usize = 1 << 16;

/// The static route as a time to go: the distance from a point to one of the route's vertices
/// plus the route beyond it, at v0. The estimate takes the best vertex as the crow flies (a
/// lower bound, consistent); finishing takes only vertices in sight in the planning world.
pub struct RouteGuide<'a> {
    route: Vec<DVec2>,
    /// Route length from each vertex to the goal, m.
    rest: Vec<f64>,
    world: &'a World,
    speed: f64,
}

impl<'a> RouteGuide<'a> {
    /// The guide along `route` (from the robot to the goal) in `world`; with no route, straight
    /// to the goal.
    pub fn new(route: Option<&[DVec2]>, goal: DVec2, world: &'a World, speed: f64) -> Self {
        let route: Vec<DVec2> = match route {
            Some(r) if r.len() >= 2 => r.to_vec(),
            _ => vec![goal],
        };
        let mut rest = vec![0.0; route.len()];
        for k in (0..route.len() - 1).rev() {
            rest[k] = rest[k + 1] + route[k].distance(route[k + 1]);
        }
        RouteGuide {
            route,
            rest,
            world,
            speed,
        }
    }
}

impl Guide for RouteGuide<'_> {
    fn estimate(&self, x: DVec2) -> f64 {
        self.route
            .iter()
            .zip(&self.rest)
            .map(|(r, rest)| x.distance(*r) + rest)
            .fold(f64::INFINITY, f64::min)
            / self.speed
    }

    fn finish(&self, x: DVec2) -> Option<f64> {
        // The cheapest vertex in sight: try them cheapest first, so that only the leg tests of
        // the vertices cheaper than the answer are paid for (a route hugging a star of 2,000
        // vertices has hundreds, and testing every leg made a round take seconds).
        let mut by_cost: Vec<(f64, DVec2)> = self
            .route
            .iter()
            .zip(&self.rest)
            .map(|(r, rest)| (x.distance(*r) + rest, *r))
            .collect();
        by_cost.sort_by(|a, b| a.0.total_cmp(&b.0));
        by_cost
            .into_iter()
            .find(|(_, r)| *r == x || self.world.reach(x, *r))
            .map(|(d, _)| d / self.speed)
    }
}

/// One round's question to the planner.
pub struct Ahead<'a> {
    /// The obstacles along their predictions (absolute times).
    pub futures: &'a [MovingObstacle],
    /// The clearance each obstacle needs, per round of lead (the timed check's).
    pub needs: &'a Needs,
    /// The workspace.
    pub workspace: &'a Workspace,
    /// The robot's position and the round's start, s.
    pub pos: DVec2,
    /// The round's start, s.
    pub t: f64,
    /// The goal.
    pub goal: DVec2,
    /// v0, m/s.
    pub speed: f64,
    /// How far ahead to plan, s.
    pub lookahead: f64,
    /// The static route from the robot's position, if there is one.
    pub route: Option<&'a [DVec2]>,
    /// Obstacles the plan must also keep clear of, each with its own need: the guarded mode's
    /// reachable sets of the round (`crate::guard::Guard::sets_near`); empty otherwise.
    pub also: &'a [(MovingObstacle, Need)],
}

/// A planned trajectory.
pub struct Planned {
    /// From (t, pos) to the horizon (or the goal), absolute times.
    pub motion: TimedPath,
    /// The estimated arrival at the goal, s after the round's start.
    pub estimate: f64,
    /// States expanded.
    pub expansions: usize,
}

/// The clearance profile that bounds a per-round step function from above: during the k-th
/// round of lead the check needs `by_lead[k]`; the profile runs through (k round, by_lead[k]).
fn profile(by_lead: &[f64], round: f64) -> Need {
    let knots: Vec<(f64, f64)> = by_lead
        .iter()
        .enumerate()
        .map(|(k, &n)| (k as f64 * round, n))
        .collect();
    Need::through(&knots)
        .unwrap_or_else(|| Need::constant(by_lead.iter().copied().fold(0.0, f64::max)))
}

/// The window the lattice covers: the square of half-side `reach` about `pos`, in the
/// workspace, its lower corner on the grid of `cell` from the workspace's corner.
fn window(ws: &Workspace, pos: DVec2, reach: f64, cell: f64) -> Option<Workspace> {
    let lo = ws.min()
        + ((pos - DVec2::splat(reach) - ws.min()) / cell)
            .floor()
            .max(DVec2::ZERO)
            * cell;
    let hi = (pos + DVec2::splat(reach)).min(ws.max());
    Workspace::new(lo.min(hi), hi).ok()
}

/// Whether a timed motion stays clear of every obstacle by its need, piece by piece, each cut
/// at round boundaries so that each part is held to its own lead's need.
fn clear_throughout(motion: &TimedPath, among: Among<'_>, round: f64) -> bool {
    let t0 = among.origin;
    motion.pieces().all(|(a, b, ta, tb)| {
        let mut cuts = vec![ta];
        let mut k = ((ta - t0) / round).floor() + 1.0;
        while t0 + k * round < tb {
            cuts.push(t0 + k * round);
            k += 1.0;
        }
        cuts.push(tb);
        let at = |t: f64| {
            if tb > ta {
                a.lerp(b, (t - ta) / (tb - ta))
            } else {
                a
            }
        };
        cuts.windows(2).all(|w| {
            ppide_sipp::clear(
                among.obstacles,
                among.needs,
                t0,
                (at(w[0]), at(w[1])),
                (w[0] - t0, w[1] - t0),
            )
        })
    })
}

/// Following the route at v0 for `hold` seconds, if that is clear: the plan the search must
/// beat (it can only by cutting the route's corners), and exactly straight where the route is.
fn straight_along_route(
    q: &Ahead<'_>,
    among: Among<'_>,
    guide: &dyn Guide,
    hold: f64,
) -> Option<Planned> {
    let route = q.route.filter(|r| r.len() >= 2 && r[0] == q.pos)?;
    let motion = TimedPath::along(route, q.speed, q.t, q.t + hold);
    if !clear_throughout(&motion, among, q.needs.round) {
        return None;
    }
    let (end_time, end) = motion.end();
    let estimate = match motion.arrival(q.goal) {
        Some(at) => at - q.t,
        None => (end_time - q.t) + SEARCH_WEIGHT * guide.finish(end)?,
    };
    Some(Planned {
        motion,
        estimate,
        expansions: 0,
    })
}

/// The receding-horizon plan of this round, if the search finds one within its bounds; it is
/// no worse than `ceiling` (the estimated arrival of last round's trajectory, s after t).
pub fn plan_ahead(q: &Ahead<'_>, guide: &dyn Guide, ceiling: f64) -> Option<Planned> {
    plan_clear_for(q, guide, ceiling, q.lookahead)
}

/// The best plan (by the guide, no worse than `ceiling`) that stays clear for `hold` seconds
/// from the round's start, searched on the lattice of the lookahead's reach: with `hold` the
/// lookahead, the round's plan; with `hold` the lookout's end, a plan that is its own escape
/// (the robot may wait anywhere in the window, so a longer hold needs no larger window).
pub fn plan_clear_for(
    q: &Ahead<'_>,
    guide: &dyn Guide,
    ceiling: f64,
    hold: f64,
) -> Option<Planned> {
    let reach = q.speed * q.lookahead;
    let cell = reach / CELLS_PER_REACH;
    let ws = window(q.workspace, q.pos, reach, cell)?;
    let lattice = Lattice::new(&ws, cell, Moves::Sixteen, q.pos, q.goal, MAX_WINDOW_POINTS)?;
    let mut needs: Vec<Need> = q
        .needs
        .by_lead
        .iter()
        .map(|b| profile(b, q.needs.round))
        .collect();
    let mut obstacles = std::borrow::Cow::Borrowed(q.futures);
    if !q.also.is_empty() {
        let all = obstacles.to_mut();
        for (o, n) in q.also {
            all.push(o.clone());
            needs.push(n.clone());
        }
    }
    let among = Among {
        obstacles: &obstacles,
        needs: &needs,
        origin: q.t,
        speed: q.speed,
    };
    let straight = straight_along_route(q, among, guide, hold).filter(|s| s.estimate <= ceiling);
    let ceiling = straight.as_ref().map_or(ceiling, |s| s.estimate);
    // A move beyond the horizon, so that a vertex free at the horizon has an interval past it.
    let horizon = hold + lattice.longest_edge() / q.speed;
    let frame = FieldFrame {
        quantum: ROUND_QUANTUM,
        origin: q.t,
        horizon,
        speed: q.speed,
    };
    let mut field = Field::new(&obstacles, &needs, &lattice, frame);
    let bounds = Bounds {
        horizon,
        max_expansions: MAX_ROUND_EXPANSIONS,
        max_states: MAX_ROUND_STATES,
        ceiling,
        weight: SEARCH_WEIGHT,
    };
    let target = Target::Horizon { at: hold, guide };
    let (outcome, expansions) = search(&mut field, &lattice, q.speed, bounds, target);
    let SearchOutcome::Found(hops, estimate) = outcome else {
        return straight;
    };
    let at_goal = hops.last().is_some_and(|h| h.vertex == lattice.goal());
    let mut s = samples(&lattice, &hops);
    let (last, end) = s[s.len() - 1];
    if !at_goal && last < hold {
        s.push((hold, end));
    }
    let short = ppide_sipp::shorten(among, &s, at_goal);
    // A last move may end a little past the horizon; the plan is cut there (every round
    // replans long before). Shortening may end it a little before: it holds the end.
    let motion =
        TimedPath::from_samples(short.into_iter().map(|(tau, p)| (q.t + tau, p)).collect())
            .between(q.t, q.t + hold)
            .hold_until(q.t + hold);
    Some(Planned {
        motion,
        estimate,
        expansions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_geometry::{Obstacle, Segment};
    use ppide_motion::{Motion, Trajectory};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn the_guide_estimates_as_the_crow_flies_and_finishes_in_sight() {
        let ws = Workspace::new(v(0., 0.), v(20., 20.)).unwrap();
        let wall = Obstacle::Segment(Segment::new(v(10., 0.), v(10., 15.)).unwrap());
        let world = World::new(ws, vec![wall]);
        let route = [v(2., 5.), v(10., 15.), v(18., 5.)];
        let g = RouteGuide::new(Some(&route), v(18., 5.), &world, 2.0);
        // From (8, 5): the goal is 10 m away as the crow flies, but behind the wall.
        let x = v(8., 5.);
        assert!((g.estimate(x) - 5.0).abs() < 1e-12);
        let via_corner = (x.distance(v(10., 15.)) + v(10., 15.).distance(v(18., 5.))) / 2.0;
        assert!((g.finish(x).unwrap() - via_corner).abs() < 1e-12);
        assert!(g.finish(x).unwrap() >= g.estimate(x));
    }

    #[test]
    fn a_wall_crossing_later_is_let_pass_then_the_robot_drives_on() {
        // A wall across the robot's line, sliding down through it from t = 0: the plan over
        // 4 s gets the robot as far toward the goal as it can while keeping clear.
        let ws = Workspace::new(v(0., 0.), v(40., 40.)).unwrap();
        let wall = Obstacle::Segment(Segment::new(v(8., 22.), v(8., 30.)).unwrap());
        let futures = [MovingObstacle::new(
            wall,
            Motion::new(Trajectory::Linear {
                velocity: v(0., -3.),
            }),
        )];
        let needs = Needs {
            t: 0.0,
            round: 1.0,
            by_lead: vec![vec![0.5; 8]],
        };
        let world = World::new(ws, Vec::new());
        let goal = v(38., 20.);
        let guide = RouteGuide::new(None, goal, &world, 3.0);
        let q = Ahead {
            futures: &futures,
            needs: &needs,
            workspace: &ws,
            pos: v(2., 20.),
            t: 0.0,
            goal,
            speed: 3.0,
            lookahead: 4.0,
            route: None,
            also: &[],
        };
        let p = plan_ahead(&q, &guide, f64::INFINITY).unwrap();
        assert_eq!(p.motion.start(), (0.0, v(2., 20.)));
        assert_eq!(p.motion.end().0, 4.0);
        // Never faster than v0, and clear of the wall by the need at every sampled time.
        for (a, b, t0, t1) in p.motion.pieces() {
            assert!(a.distance(b) <= 3.0 * (t1 - t0) * (1.0 + 1e-9) + 1e-9);
        }
        for k in 0..=400 {
            let t = k as f64 * 0.01;
            let d = futures[0].at(t).signed_distance(p.motion.position(t));
            assert!(d >= 0.5, "t = {t}: {d}");
        }
        // It made progress: at least 3 m closer to the goal than standing still.
        assert!(
            p.motion.end().1.distance(goal) < 36.0 - 3.0,
            "{:?}",
            p.motion
        );
        assert!(p.estimate >= 36.0 / 3.0);
    }

    #[test]
    fn a_plan_held_through_the_lookout_gets_out_of_what_comes_after_the_lookahead() {
        // A 10 m block sweeping left at 5 m/s along the robot's line: over the 4 s lookahead
        // the robot can drive at the goal and still stand clear (the block reaches x = 20 at
        // t = 4), but wherever that leaves it on the line the block runs it over before t = 8.
        // Held clear for 8 s, the plan gets off the block's band instead.
        let ws = Workspace::new(v(0., 0.), v(40., 40.)).unwrap();
        let square = [v(40., 15.), v(50., 15.), v(50., 25.), v(40., 25.)];
        let block = Obstacle::Polygon(ppide_geometry::Polygon::new(square.to_vec()).unwrap());
        let futures = [MovingObstacle::new(
            block,
            Motion::new(Trajectory::Linear {
                velocity: v(-5., 0.),
            }),
        )];
        let needs = Needs {
            t: 0.0,
            round: 1.0,
            by_lead: vec![vec![0.5; 8]],
        };
        let world = World::new(ws, Vec::new());
        let goal = v(38., 20.);
        let guide = RouteGuide::new(None, goal, &world, 3.0);
        let q = Ahead {
            futures: &futures,
            needs: &needs,
            workspace: &ws,
            pos: v(2., 20.),
            t: 0.0,
            goal,
            speed: 3.0,
            lookahead: 4.0,
            route: None,
            also: &[],
        };
        let clearance = |m: &TimedPath, t: f64| futures[0].at(t).signed_distance(m.position(t));
        let ahead = plan_ahead(&q, &guide, f64::INFINITY).unwrap();
        assert!((0..=400).all(|k| clearance(&ahead.motion, k as f64 * 0.01) >= 0.5));
        let held = ahead.motion.hold_until(8.0);
        assert!((400..=800).any(|k| clearance(&held, k as f64 * 0.01) < 0.5));
        let p = plan_clear_for(&q, &guide, f64::INFINITY, 8.0).unwrap();
        assert_eq!(p.motion.start(), (0.0, v(2., 20.)));
        assert_eq!(p.motion.end().0, 8.0);
        for k in 0..=800 {
            let t = k as f64 * 0.01;
            assert!(clearance(&p.motion, t) >= 0.5, "t = {t}: {:?}", p.motion);
        }
    }
}
