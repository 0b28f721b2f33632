//! The PPIDE round (with any static planner): sense, predict, build the world, plan,
//! choose the motion. Each stage is a function of its own; [`RoundPlanner::decide`] runs them
//! in order.

use crate::SimConfig;
use crate::advance::{advance, rest_of_plan};
use crate::candidates::{Candidate, Setting, candidates};
use crate::choose::{Budget, Lookout, Needs, Verdict, choose, reaches, take_as_is};
use crate::commit;
use crate::cspace::{PLAN_EXTRA, PlanningWorld, planning_world};
use crate::forecast::Forecast;
use crate::forecast::Forecaster;
use crate::guard::Guard;
use crate::receding::{Ahead, RouteGuide, plan_ahead, plan_clear_for};
use crate::uncertainty::{PredictionErrors, Uncertainty};
use ppide_geometry::path_length;
use ppide_geometry::{DVec2, Workspace, World};
use ppide_motion::{MovingObstacle, Pose};
use ppide_search::Plan;
use ppide_sim::{
    Controller, Decision, Mission, Oracle, OracleController, RoundRecord, RunSetup, Safety,
    TimedPath, View,
};
use ppide_sipp::Guide;
use std::time::Instant;

/// Keep following the rest of last round's plan while it is still valid in this round's world
/// and at most this much longer (relative) than the new plan. Without it the paper's search,
/// replanned from a slightly different point every round, can alternate between two routes
/// round an obstacle forever (seen on 2 of 100 static scenes before this was added).
pub const REPLAN_HYSTERESIS: f64 = 0.02;

/// The smallest clearance the timed check demands, m, even for a point robot with no margin:
/// with none, a motion grazing a wall would pass (its distance is 0, not less than 0), and so
/// would one crossing it.
pub const NEED_FLOOR: f64 = 0.01;

/// Rounds beyond the horizon over which some escape from a candidate's end must stay clear for
/// the candidate to count as recoverable (chosen by measurement: with 2 or 3, the oracle still
/// let the robot be cornered in 1 to 3% of runs; with 4, in none of 300).
pub const LOOKOUT: usize = 4;

/// The shortest lookout in seconds, whatever the round: how soon a trap closes does not depend
/// on how often the robot replans. With the pedestrians' 0.4 s rounds four rounds look only
/// 1.6 s ahead; measured on the 37 crowd crossings with exact prediction, 4 rounds left one
/// crossing with a collision and 4 s none (with cv and AR, 1 and 2 fewer crossings succeed:
/// within the noise of 37). Four seconds is four of Table 3's one-second rounds, so the lookout
/// there is [`LOOKOUT`] rounds exactly.
pub const LOOKOUT_SECONDS: f64 = 4.0;

/// The most rounds the lookout takes, to bound the work with very short rounds.
pub const MAX_LOOKOUT: usize = 40;

/// The robot's earlier positions kept for the "back the way it came" candidate.
const TRAIL: usize = 8;

/// The PPIDE controller with a real predictor: one per run. It sees only what the robot senses
/// (a [`Controller`]).
pub struct RoundPlanner(Loop);

/// The PPIDE loop given the obstacles' true future in place of a predictor: one per run. An
/// [`OracleController`], the one PPIDE run that reads the truth, and only through the oracle's
/// predictions: it senses, plans and moves as [`RoundPlanner`] does.
pub struct OraclePlanner(Loop);

/// The oracle was asked of [`RoundPlanner::new`]: it is no predictor, and its loop is an
/// [`OraclePlanner`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OracleIsNoPredictor;

impl std::fmt::Display for OracleIsNoPredictor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the oracle is no predictor: its loop is an OraclePlanner")
    }
}

impl std::error::Error for OracleIsNoPredictor {}

impl RoundPlanner {
    /// A controller for a problem with `n` obstacles, with the configuration's predictor; the
    /// oracle's loop is an [`OraclePlanner`] instead.
    pub fn new(cfg: SimConfig, n: usize) -> Result<RoundPlanner, OracleIsNoPredictor> {
        match cfg.forecast {
            Forecast::Oracle => Err(OracleIsNoPredictor),
            Forecast::Predictor(..) => Ok(RoundPlanner(Loop::new(cfg, n))),
        }
    }
}

impl OraclePlanner {
    /// The loop for a problem with `n` obstacles, predicting with the truth whatever the
    /// configuration's forecast says.
    pub fn new(cfg: SimConfig, n: usize) -> OraclePlanner {
        OraclePlanner(Loop::new(
            SimConfig {
                forecast: Forecast::Oracle,
                ..cfg
            },
            n,
        ))
    }
}

impl Controller for RoundPlanner {
    fn setup(&self, _: &Mission) -> RunSetup {
        self.0.setup()
    }

    fn decide(&mut self, view: &View) -> Decision {
        self.0.decide(view, None)
    }
}

impl OracleController for OraclePlanner {
    fn setup(&self, _: &Mission) -> RunSetup {
        self.0.setup()
    }

    fn decide(&mut self, view: &View, oracle: &Oracle) -> Decision {
        self.0.decide(view, Some(*oracle))
    }
}

/// The PPIDE loop's state over a run.
struct Loop {
    cfg: SimConfig,
    forecaster: Forecaster,
    /// What is left of last round's plan, for the hysteresis.
    remaining: Option<Vec<DVec2>>,
    /// Last round's chosen motion over the horizon (timed mode), followed by its escape.
    previous: Option<TimedPath>,
    /// Last round's receding-horizon trajectory, when it was taken (the warm start).
    planned: Option<TimedPath>,
    /// The robot's earlier positions, oldest first.
    trail: Vec<DVec2>,
    /// Last round's contingency (`guarded` mode): from the committed motion's end, a way that
    /// stays out of last round's reachable sets.
    contingency: Option<TimedPath>,
    /// How wrong the predictions have been, per obstacle.
    errors: Uncertainty,
    /// Rounds decided so far.
    round: usize,
}

/// A round's stages' results, gathered for the trace.
struct Predictions<'a> {
    /// The true motions, for the oracle's loop only (its predictions are them).
    truth: Option<Oracle<'a>>,
    /// The sensed poses; an absent obstacle's is never read (its `ahead` is `None`).
    sensed: Vec<Pose>,
    /// Per obstacle, its predicted poses over the horizon and lookout; `None` for one that does
    /// not exist now (a recorded pedestrian may not yet, or no longer).
    ahead: Vec<Option<Vec<Pose>>>,
    /// Obstacles whose prediction was implausible and replaced by constant velocity.
    implausible: usize,
    micros: f64,
}

impl Loop {
    fn new(cfg: SimConfig, n: usize) -> Loop {
        Loop {
            forecaster: Forecaster::new(cfg.forecast, n),
            errors: Uncertainty::Recent(PredictionErrors::new(n, cfg.horizon)),
            cfg,
            remaining: None,
            previous: None,
            planned: None,
            trail: Vec::new(),
            contingency: None,
            round: 0,
        }
    }

    /// Rounds of lead the predictions must cover before the lookout: the timed check's
    /// horizon, and in `receding` mode at least the lookahead.
    fn lead_rounds(&self, round: f64) -> usize {
        match self.cfg.safety {
            Safety::Receding | Safety::Guarded => {
                let by_time = (self.cfg.lookahead / round).ceil();
                if by_time > self.cfg.horizon as f64 {
                    (by_time as usize).min(crate::receding::MAX_LEAD_ROUNDS)
                } else {
                    self.cfg.horizon
                }
            }
            _ => self.cfg.horizon,
        }
    }

    /// How the mode measures its predictions' errors: the timed mode's recent margins, the
    /// receding mode's calibrated sets (nothing with exact prediction).
    fn uncertainty(&self, p: &Mission) -> Uncertainty {
        let n = p.outlines.len();
        let leads = self.lead_rounds(p.round) + self.lookout_rounds(p.round);
        match (self.cfg.safety, self.cfg.forecast) {
            (Safety::Receding | Safety::Guarded, Forecast::Oracle) => Uncertainty::Exact,
            (Safety::Receding | Safety::Guarded, _) => {
                Uncertainty::calibrated(n, self.cfg.alpha, leads, p.round)
                    .unwrap_or_else(|_| Uncertainty::Recent(PredictionErrors::new(n, leads)))
            }
            _ => Uncertainty::Recent(PredictionErrors::new(n, self.lead_rounds(p.round))),
        }
    }

    /// The clearance the robot's centre keeps from predicted obstacles: radius plus margin
    /// (at least [`NEED_FLOOR`] in timed mode).
    fn need(&self, problem: &Mission) -> f64 {
        let need = problem.radius + self.cfg.margin;
        if self.cfg.safety.checks_in_time() {
            need.max(NEED_FLOOR)
        } else {
            need
        }
    }

    /// The clearance to keep from each obstacle in the timed check, per round of lead: the
    /// need plus the obstacle's recent prediction error at that lead.
    fn needs(&self, problem: &Mission, t: f64) -> Needs {
        let need = self.need(problem);
        let leads = self.lead_rounds(problem.round) + self.lookout_rounds(problem.round);
        Needs {
            t,
            round: problem.round,
            by_lead: (0..problem.outlines.len())
                .map(|i| {
                    self.errors
                        .extra(i, leads)
                        .iter()
                        .map(|e| need + e)
                        .collect()
                })
                .collect(),
        }
    }

    /// The prediction sets for the trace: each present obstacle's predicted reference point at
    /// every round of lead the receding plan looks at, with the clearance held there beyond
    /// radius and margin.
    fn sets_drawn(&self, problem: &Mission, pred: &Predictions) -> Vec<Vec<(DVec2, f64)>> {
        let leads = self.lead_rounds(problem.round);
        pred.ahead
            .iter()
            .enumerate()
            .map(|(i, ahead)| {
                let Some(ahead) = ahead else {
                    return Vec::new();
                };
                let extra = self.errors.extra(i, leads);
                ahead
                    .iter()
                    .zip(&extra)
                    .map(|(pose, e)| (pose.position, *e))
                    .collect()
            })
            .collect()
    }

    /// How much each obstacle's region in the planning world is grown: in timed mode its need
    /// over the horizon plus [`PLAN_EXTRA`]; in the paper's modes the radius plus margin.
    fn growth(&self, problem: &Mission) -> Vec<f64> {
        let need = self.need(problem);
        match self.cfg.safety {
            Safety::Timed | Safety::Receding | Safety::Guarded => (0..problem.outlines.len())
                .map(|i| {
                    let e = self.errors.extra(i, self.cfg.horizon);
                    need + e.last().copied().unwrap_or(0.0) + PLAN_EXTRA
                })
                .collect(),
            _ => vec![need; problem.outlines.len()],
        }
    }

    /// Rounds beyond the horizon the timed mode predicts, to tell durable candidates: at least
    /// [`LOOKOUT`] rounds and [`LOOKOUT_SECONDS`], at most [`MAX_LOOKOUT`] rounds.
    fn lookout_rounds(&self, round: f64) -> usize {
        if !self.cfg.safety.checks_in_time() {
            return 0;
        }
        let by_time = (LOOKOUT_SECONDS / round).ceil();
        if by_time > LOOKOUT as f64 {
            (by_time as usize).min(MAX_LOOKOUT)
        } else {
            LOOKOUT
        }
    }

    /// Stage 1 and 2: take in the sensed poses, predict them over the horizon (from the truth
    /// only when the loop is the oracle's, given `truth`).
    fn sense_and_predict<'a>(&mut self, view: &View, truth: Option<Oracle<'a>>) -> Predictions<'a> {
        let (p, t) = (view.mission, view.t);
        if self.round == 0 {
            // The leads measured depend on the round length, known only now.
            self.errors = self.uncertainty(p);
        }
        let present: Vec<bool> = view.sensed.iter().map(Option::is_some).collect();
        let sensed: Vec<Pose> = view
            .sensed
            .iter()
            .map(|s| {
                s.unwrap_or(Pose {
                    position: DVec2::ZERO,
                    heading: 0.0,
                })
            })
            .collect();
        let reach: Vec<f64> = p.outlines.iter().map(|o| o.reach()).collect();
        self.errors.observe(self.round, &sensed, &present, &reach);
        self.forecaster.sense_present(&sensed, &present);
        let clock = Instant::now();
        let steps = self.lead_rounds(p.round) + self.lookout_rounds(p.round);
        let mut ahead = self.forecaster.predict(truth, &present, t, p.round, steps);
        let implausible = if self.cfg.safety.checks_in_time() {
            self.forecaster.screen(&mut ahead, &reach, p.round)
        } else {
            0
        };
        self.errors.record(self.round, &ahead);
        Predictions {
            truth,
            sensed,
            ahead,
            implausible,
            micros: clock.elapsed().as_secs_f64() * 1e6,
        }
    }

    /// Stage 4: plan in the planning world, keeping last round's plan under the hysteresis.
    fn plan(&mut self, world: &World, pos: DVec2, goal: DVec2) -> Option<Plan> {
        let fresh = self.cfg.planner.plan(world, pos, goal).ok();
        if let (Some(f), Some(old)) = (&fresh, &self.remaining)
            && old.first() == Some(&pos)
            && path_length(old) <= f.length() * (1.0 + REPLAN_HYSTERESIS)
            && world.path_defect(old).is_none()
        {
            return Some(Plan::new(old.clone()));
        }
        fresh
    }

    /// Stage 5, snapshot and swept modes: move v0·t0 along the plan (the paper's U and V
    /// update), or stand still when there is none.
    fn follow(
        &self,
        p: &Mission,
        world: &World,
        plan: Option<&Plan>,
        t: f64,
        pos: DVec2,
    ) -> TimedPath {
        match plan {
            Some(plan) if plan.path.len() >= 2 => {
                let (moved, _) = advance(world, &plan.path, p.speed * p.round);
                TimedPath::along(&moved, p.speed, t, t + p.round)
            }
            _ => TimedPath::wait(pos, t, t + p.round),
        }
    }

    /// The predicted trajectories of the obstacles from `t` (the sensed pose, then the
    /// predicted ones a round apart).
    fn futures(&self, p: &Mission, pred: &Predictions, t: f64) -> Vec<MovingObstacle> {
        self.forecaster.futures(
            &p.outlines,
            pred.truth,
            &pred.sensed,
            &pred.ahead,
            t,
            p.round,
        )
    }

    /// The predicted trajectories and their needs as the checks take them: in guarded mode
    /// with the prediction sets wider than physics allows replaced by the reachable sets.
    fn checked_futures(
        &self,
        p: &Mission,
        pred: &Predictions,
        guard: Option<&Guard>,
        t: f64,
    ) -> (Vec<MovingObstacle>, Needs) {
        let mut needs = self.needs(p, t);
        let Some(g) = guard else {
            return (self.futures(p, pred, t), needs);
        };
        let mut ahead = pred.ahead.clone();
        g.clip(&pred.sensed, &mut ahead, &mut needs);
        let (outlines, f) = (&p.outlines, &self.forecaster);
        let futures = f.futures(outlines, pred.truth, &pred.sensed, &ahead, t, p.round);
        (futures, needs)
    }

    /// The guarded mode's reachable sets this round (none with exact prediction, which needs
    /// no bound, nor without a declared bound).
    fn guard(&self, view: &View, exact: bool) -> Option<Guard> {
        let guarded = self.cfg.safety == Safety::Guarded && !exact;
        let c = self.cfg.contingency_rounds.max(1);
        let noise = self.cfg.sensor_noise;
        guarded
            .then(|| Guard::new(view.mission, view.sensed, view.t, noise, c))
            .flatten()
    }

    /// Stage 5, timed mode: the candidates over the horizon, checked against the predicted
    /// trajectories (`futures`, keeping `needs`) within what is left of the round's `budget`;
    /// the chosen one's first round.
    fn choose_motion(
        &mut self,
        p: &Mission,
        (futures, needs, budget): (&[MovingObstacle], &Needs, &mut Budget),
        world: &World,
        plan: Option<&Plan>,
        t: f64,
        pos: DVec2,
    ) -> (TimedPath, Verdict) {
        let until = t + self.cfg.horizon as f64 * p.round;
        let setting = Setting {
            pos,
            t,
            speed: p.speed,
            round: p.round,
            until,
            goal: p.goal,
            workspace: &p.workspace,
            world,
            plan: plan.map(|pl| pl.path.as_slice()),
            trail: &self.trail,
            previous: self.previous.as_ref(),
        };
        let cands: Vec<Candidate> = candidates(&setting);
        let lookout = Lookout {
            until: until + self.lookout_rounds(p.round) as f64 * p.round,
            speed: p.speed,
            workspace: p.workspace,
        };
        let reach = reaches(futures, t, lookout.until);
        // Standing still is always a candidate (the robot stands in the workspace), so there
        // is always a choice; without one, the robot waits where it stands, unchecked.
        let (chosen, verdict) = match choose(&cands, futures, &reach, needs, &lookout, budget) {
            Some((_, verdict, plan_b)) => (plan_b.clamped(&p.workspace), verdict),
            None => (
                TimedPath::wait(pos, t, until),
                Verdict {
                    safe_until: t,
                    min_clearance: f64::NEG_INFINITY,
                },
            ),
        };
        let executed = chosen.between(t, t + p.round).clamped(&p.workspace);
        self.previous = Some(chosen);
        (executed, verdict)
    }

    /// Stage 5, `receding` mode: the space-time plan over the lookahead (warm-started from last
    /// round's), taken when the timed check finds it clear over its span and recoverable after;
    /// failing both, a space-time plan clear through the lookout, checked likewise; otherwise
    /// the timed candidates (`choose_motion`).
    fn receding_motion(
        &mut self,
        p: &Mission,
        (pred, guard): (&Predictions, Option<&Guard>),
        world: &World,
        plan: Option<&Plan>,
        t: f64,
        pos: DVec2,
    ) -> (TimedPath, bool, bool) {
        let (futures, needs) = self.checked_futures(p, pred, guard, t);
        let guide = RouteGuide::new(plan.map(|pl| pl.path.as_slice()), p.goal, world, p.speed);
        let end = t + self.cfg.lookahead;
        let lookout = Lookout {
            until: end + self.lookout_rounds(p.round) as f64 * p.round,
            speed: p.speed,
            workspace: p.workspace,
        };
        let reach = reaches(&futures, t, lookout.until);
        let mut budget = Budget::new();
        let warm = self.planned.take().and_then(|prev| {
            let tail = still_on(&prev, t, pos, &p.workspace)?.hold_until(end);
            let taken = take_as_is(&tail, &futures, &reach, &needs, &lookout, &mut budget)?;
            // A plan held through the lookout ends after `end`: its cost counts its own span.
            let (until, at) = tail.end();
            let cost = (until - t) + crate::receding::SEARCH_WEIGHT * guide.finish(at)?;
            Some((tail, taken, cost))
        });
        let also = guard.map_or_else(Vec::new, |g| g.sets_near(pos));
        let ahead = Ahead {
            futures: &futures,
            needs: &needs,
            workspace: &p.workspace,
            pos,
            t,
            goal: p.goal,
            speed: p.speed,
            lookahead: self.cfg.lookahead,
            route: plan.map(|pl| pl.path.as_slice()),
            also: &also,
        };
        let ceiling = warm.as_ref().map_or(f64::INFINITY, |w| w.2);
        let mut checked = |m: TimedPath| {
            take_as_is(&m, &futures, &reach, &needs, &lookout, &mut budget).map(|k| (m, k))
        };
        let fresh = plan_ahead(&ahead, &guide, ceiling).and_then(|pl| checked(pl.motion));
        // Neither is recoverable: the plan's end has no straight escape, and the timed
        // candidates (all straight) would see no more. A plan that stays clear through the
        // lookout is its own escape, and can be the curved way back out of a closing gap that
        // no straight line finds (issue #29: the fallback drove on into one, and was caught).
        let chosen = fresh
            .or_else(|| warm.map(|(tail, taken, _)| (tail, taken)))
            .or_else(|| {
                let hold = lookout.until - t;
                checked(plan_clear_for(&ahead, &guide, f64::INFINITY, hold)?.motion)
            });
        let (executed, unsafe_round) = match chosen {
            Some((motion, (_, plan_b))) => {
                let executed = motion.between(t, t + p.round).clamped(&p.workspace);
                self.planned = Some(motion);
                self.previous = Some(plan_b.clamped(&p.workspace));
                (executed, false)
            }
            None => {
                // The same predictions and needs as the plan's, computed once, and what is
                // left of the round's budget: a round checks at most MAX_CHECK_SUBSTEPS.
                let fallback = (&futures[..], &needs, &mut budget);
                let (m, v) = self.choose_motion(p, fallback, world, plan, t, pos);
                (m, !v.safe(t + self.cfg.horizon as f64 * p.round))
            }
        };
        let Some(guard) = guard else {
            return (executed, unsafe_round, false);
        };
        let checks = (&futures[..], &reach[..], &needs, &mut budget);
        match self.guarded(p, (guard, executed.clone()), checks, &guide, (t, pos)) {
            Some(m) => (m, unsafe_round, false),
            None => (executed, unsafe_round, true),
        }
    }

    /// The guarded mode's committed motion ([`commit::commit`]), keeping its contingency and,
    /// when an alternative replaces the plan, that alternative as last round's choice. `None`
    /// when none is admitted: the round runs unguarded.
    fn guarded(
        &mut self,
        p: &Mission,
        (guard, chosen): (&Guard, TimedPath),
        checks: commit::Checks,
        guide: &RouteGuide,
        (t, pos): (f64, DVec2),
    ) -> Option<TimedPath> {
        let whole = self
            .planned
            .clone()
            .or(self.previous.clone())
            .filter(|w| w.start() == chosen.start());
        let kept = self
            .contingency
            .take()
            .and_then(|c| still_on(&c, t, pos, &p.workspace));
        let offer = commit::Offer {
            chosen,
            whole,
            kept,
        };
        let c = commit::commit(p, guard, offer, checks, guide, (t, pos))?;
        if c.replaced {
            self.planned = None;
            self.previous = Some(commit::join(&c.first, &c.way_out));
        }
        self.contingency = Some(c.way_out);
        Some(c.first)
    }
}

impl Loop {
    /// What the trace keeps of the round.
    fn round_record(
        &self,
        p: &Mission,
        pred: &Predictions,
        (growth, world): (&[f64], &World),
        plan: Option<&Plan>,
    ) -> RoundRecord {
        let ahead = self.cfg.safety.plans_ahead();
        RoundRecord {
            predicted_poses: pred
                .ahead
                .iter()
                .map(|a| a.as_ref().map(|a| a[0]))
                .collect(),
            regions: (growth.iter().any(|&g| g > 0.0) || self.cfg.safety != Safety::Snapshot)
                .then(|| world.obstacles().to_vec()),
            path: plan.map(|pl| pl.path.clone()).unwrap_or_default(),
            planned: match (ahead, &self.planned) {
                (true, Some(m)) => m.samples().to_vec(),
                _ => Vec::new(),
            },
            sets: if ahead {
                self.sets_drawn(p, pred)
            } else {
                Vec::new()
            },
            reachable: Vec::new(),
        }
    }

    fn setup(&self) -> RunSetup {
        RunSetup {
            planner: self.cfg.method.clone(),
            predictor: Some(self.cfg.forecast.name().to_string()),
            safety: Some(self.cfg.safety),
            // The harness writes the radius judged and the noise it sensed with.
            radius: 0.0,
            margin: self.cfg.margin,
            sensor_noise: Some(self.cfg.sensor_noise),
        }
    }

    fn decide(&mut self, view: &View, truth: Option<Oracle>) -> Decision {
        let (p, t, pos) = (view.mission, view.t, view.pos);
        let pred = self.sense_and_predict(view, truth);
        let clock = Instant::now();
        let growth = self.growth(p);
        // The planning world's predictions: the swept modes' horizon, or, for the receding
        // mode's route, the lookahead (its obstacles stand where they will be after it).
        let leads = match self.cfg.safety {
            Safety::Receding | Safety::Guarded => self.lead_rounds(p.round),
            _ => self.cfg.horizon,
        };
        let horizon: Vec<Option<Vec<Pose>>> = pred
            .ahead
            .iter()
            .map(|a| a.as_ref().map(|a| a[..leads.min(a.len())].to_vec()))
            .collect();
        let PlanningWorld { world, fallbacks } =
            planning_world(p, self.cfg.safety, &pred.sensed, &horizon, pos, &growth);
        let plan = self.plan(&world, pos, p.goal);
        let self_check_failed = plan.as_ref().is_some_and(|pl| pl.self_check_failed);
        let plan_micros = clock.elapsed().as_secs_f64() * 1e6;
        let (mut unguarded_round, mut reachable) = (false, Vec::new());
        let (motion, unsafe_round) = match self.cfg.safety {
            Safety::Receding | Safety::Guarded => {
                // Exact prediction needs no bound: the oracle's loop is the receding one.
                let guard = self.guard(view, truth.is_some());
                let (m, u, g) =
                    self.receding_motion(p, (&pred, guard.as_ref()), &world, plan.as_ref(), t, pos);
                unguarded_round = g;
                reachable = guard.as_ref().map(Guard::drawn).unwrap_or_default();
                (m, u)
            }
            Safety::Timed => {
                let (futures, needs) = (self.futures(p, &pred, t), self.needs(p, t));
                let checks = (&futures[..], &needs, &mut Budget::new());
                let (m, v) = self.choose_motion(p, checks, &world, plan.as_ref(), t, pos);
                (m, !v.safe(t + self.cfg.horizon as f64 * p.round))
            }
            Safety::Snapshot | Safety::Swept => {
                (self.follow(p, &world, plan.as_ref(), t, pos), false)
            }
        };
        let motion = match motion.arrival(p.goal) {
            Some(at) => motion.between(t, at),
            None => motion,
        };
        let round_micros = clock.elapsed().as_secs_f64() * 1e6;
        let end = motion.end().1;
        self.remaining = plan.as_ref().and_then(|pl| rest_of_plan(&pl.path, end));
        self.trail.push(pos);
        if self.trail.len() > TRAIL {
            self.trail.remove(0);
        }
        self.round += 1;
        Decision {
            record: RoundRecord {
                reachable,
                ..self.round_record(p, &pred, (&growth, &world), plan.as_ref())
            },
            no_route: plan.is_none(),
            motion,
            plan_micros,
            round_micros,
            predict_micros: pred.micros,
            swept_fallbacks: fallbacks,
            implausible_predictions: pred.implausible,
            unsafe_round,
            unguarded_round,
            self_check_failed,
        }
    }
}

/// The rest of a timed path from `t`, if the robot is where it says at `t` (it was followed).
fn still_on(path: &TimedPath, t: f64, pos: DVec2, ws: &Workspace) -> Option<TimedPath> {
    (path.end().0 > t && ws.clamp(path.position(t)) == pos).then(|| path.between(t, path.end().0))
}
