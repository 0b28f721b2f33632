//! The PPIDE round (with any static planner): sense, predict, build the world, plan,
//! choose the motion. Each stage is a function of its own; [`RoundPlanner::decide`] runs them
//! in order.

use crate::candidates::{Candidate, Setting, candidates};
use crate::choose::{Budget, Lookout, Needs, Verdict, choose, reaches, take_as_is};
use crate::cspace::{PLAN_EXTRA, PlanningWorld, planning_world};
use crate::forecast::Forecast;
use crate::forecast::Forecaster;
use crate::receding::{Ahead, RouteGuide, plan_ahead};
use crate::sense::Sensor;
use crate::timed::{TimedPath, advance};
use crate::uncertainty::{PredictionErrors, Uncertainty};
use crate::{Controller, Decision, RoundRecord, SimConfig};
use ppide_geometry::path_length;
use ppide_geometry::{DVec2, Workspace, World};
use ppide_motion::{MovingObstacle, Pose, Trajectory};
use ppide_scene::DynamicProblem;
use ppide_search::Plan;
use ppide_sipp::Guide;
use ppide_trace::Safety;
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

/// How far (relative to the coordinates) a stop point may lie off its plan's leg and still be
/// taken as on it: the stop point is a rounded interpolation. Only decides whether last
/// round's plan is offered again; whether it is taken is decided exactly (`path_defect`).
const ON_PLAN: f64 = 1e-9;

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

/// The PPIDE controller: one per run.
pub struct RoundPlanner {
    cfg: SimConfig,
    sensor: Sensor,
    forecaster: Forecaster,
    /// What is left of last round's plan, for the hysteresis.
    remaining: Option<Vec<DVec2>>,
    /// Last round's chosen motion over the horizon (timed mode), followed by its escape.
    previous: Option<TimedPath>,
    /// Last round's receding-horizon trajectory, when it was taken (the warm start).
    planned: Option<TimedPath>,
    /// The robot's earlier positions, oldest first.
    trail: Vec<DVec2>,
    /// How wrong the predictions have been, per obstacle.
    errors: Uncertainty,
    /// Rounds decided so far.
    round: usize,
}

/// A round's stages' results, gathered for the trace.
struct Predictions {
    sensed: Vec<Pose>,
    /// Per obstacle, its predicted poses over the horizon and lookout; `None` for one that does
    /// not exist now (a recorded pedestrian may not yet, or no longer).
    ahead: Vec<Option<Vec<Pose>>>,
    /// Obstacles whose prediction was implausible and replaced by constant velocity.
    implausible: usize,
    micros: f64,
}

impl RoundPlanner {
    /// A controller for a problem with `n` obstacles.
    pub fn new(cfg: SimConfig, n: usize) -> RoundPlanner {
        RoundPlanner {
            sensor: Sensor::new(cfg.sensor_noise, cfg.noise_seed),
            forecaster: Forecaster::new(cfg.forecast, n),
            errors: Uncertainty::Recent(PredictionErrors::new(n, cfg.horizon)),
            cfg,
            remaining: None,
            previous: None,
            planned: None,
            trail: Vec::new(),
            round: 0,
        }
    }

    /// Rounds of lead the predictions must cover before the lookout: the timed check's
    /// horizon, and in `receding` mode at least the lookahead.
    fn lead_rounds(&self, round: f64) -> usize {
        match self.cfg.safety {
            Safety::Receding => {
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
    fn uncertainty(&self, p: &DynamicProblem) -> Uncertainty {
        let n = p.obstacles.len();
        let leads = self.lead_rounds(p.round) + self.lookout_rounds(p.round);
        match (self.cfg.safety, self.cfg.forecast) {
            (Safety::Receding, Forecast::Oracle) => Uncertainty::Exact,
            (Safety::Receding, _) => Uncertainty::calibrated(n, self.cfg.alpha, leads, p.round)
                .unwrap_or_else(|_| Uncertainty::Recent(PredictionErrors::new(n, leads))),
            _ => Uncertainty::Recent(PredictionErrors::new(n, self.lead_rounds(p.round))),
        }
    }

    /// The clearance the robot's centre keeps from predicted obstacles: radius plus margin
    /// (at least [`NEED_FLOOR`] in timed mode).
    fn need(&self, problem: &DynamicProblem) -> f64 {
        let need = problem.radius + self.cfg.margin;
        if self.cfg.safety.checks_in_time() {
            need.max(NEED_FLOOR)
        } else {
            need
        }
    }

    /// The clearance to keep from each obstacle in the timed check, per round of lead: the
    /// need plus the obstacle's recent prediction error at that lead.
    fn needs(&self, problem: &DynamicProblem, t: f64) -> Needs {
        let need = self.need(problem);
        let leads = self.lead_rounds(problem.round) + self.lookout_rounds(problem.round);
        Needs {
            t,
            round: problem.round,
            by_lead: (0..problem.obstacles.len())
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
    fn sets_drawn(&self, problem: &DynamicProblem, pred: &Predictions) -> Vec<Vec<(DVec2, f64)>> {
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
    fn growth(&self, problem: &DynamicProblem) -> Vec<f64> {
        let need = self.need(problem);
        match self.cfg.safety {
            Safety::Timed | Safety::Receding => (0..problem.obstacles.len())
                .map(|i| {
                    let e = self.errors.extra(i, self.cfg.horizon);
                    need + e.last().copied().unwrap_or(0.0) + PLAN_EXTRA
                })
                .collect(),
            _ => vec![need; problem.obstacles.len()],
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

    /// Stage 1 and 2: sense the poses, predict them over the horizon.
    fn sense_and_predict(&mut self, p: &DynamicProblem, t: f64) -> Predictions {
        if self.round == 0 {
            // The leads measured depend on the round length, known only now.
            self.errors = self.uncertainty(p);
        }
        let (sensed, present) = self.sensor.sense(&p.obstacles, t);
        let reach: Vec<f64> = p.obstacles.iter().map(|o| o.reach()).collect();
        self.errors.observe(self.round, &sensed, &present, &reach);
        self.forecaster.sense_present(&sensed, &present);
        let clock = Instant::now();
        let steps = self.lead_rounds(p.round) + self.lookout_rounds(p.round);
        let mut ahead = self.forecaster.predict(&p.obstacles, t, p.round, steps);
        let implausible = if self.cfg.safety.checks_in_time() {
            self.forecaster.screen(&mut ahead, &reach, p.round)
        } else {
            0
        };
        self.errors.record(self.round, &ahead);
        Predictions {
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
        p: &DynamicProblem,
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
    fn futures(&self, p: &DynamicProblem, pred: &Predictions, t: f64) -> Vec<MovingObstacle> {
        self.forecaster
            .futures(&p.obstacles, &pred.sensed, &pred.ahead, t, p.round)
    }

    /// Stage 5, timed mode: the candidates over the horizon, checked against the predicted
    /// trajectories (`futures`, keeping `needs`) within what is left of the round's `budget`;
    /// the chosen one's first round.
    fn choose_motion(
        &mut self,
        p: &DynamicProblem,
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
    /// otherwise the timed candidates (`choose_motion`).
    fn receding_motion(
        &mut self,
        p: &DynamicProblem,
        pred: &Predictions,
        world: &World,
        plan: Option<&Plan>,
        t: f64,
        pos: DVec2,
    ) -> (TimedPath, bool) {
        let futures = self.futures(p, pred, t);
        let needs = self.needs(p, t);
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
            let cost = (end - t) + crate::receding::SEARCH_WEIGHT * guide.finish(tail.end().1)?;
            Some((tail, taken, cost))
        });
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
        };
        let ceiling = warm.as_ref().map_or(f64::INFINITY, |w| w.2);
        let fresh = plan_ahead(&ahead, &guide, ceiling).and_then(|planned| {
            let taken = take_as_is(
                &planned.motion,
                &futures,
                &reach,
                &needs,
                &lookout,
                &mut budget,
            )?;
            Some((planned.motion, taken))
        });
        let chosen = fresh.or_else(|| warm.map(|(tail, taken, _)| (tail, taken)));
        match chosen {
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
        }
    }

    /// Whether the robot can never arrive: no plan now, and nothing can change before the time
    /// limit (every obstacle stands still, and none appears or disappears). A presence window
    /// that opens or closes later is a change: the way may open then.
    fn hopeless(p: &DynamicProblem, plan: Option<&Plan>, t: f64) -> bool {
        plan.is_none()
            && p.obstacles
                .iter()
                .all(|o| never_changes(o, t, p.time_limit))
    }
}

/// Whether `o` looks the same at every time from `t` to `until`: it stands still and is present
/// (or absent) throughout.
fn never_changes(o: &MovingObstacle, t: f64, until: f64) -> bool {
    let still = o.motion.spin == 0.0 && o.motion.path == Trajectory::Static;
    let steady = o.presence().is_none_or(|(a, b)| {
        let appears = t < a && a <= until;
        let disappears = t <= b && b < until;
        !(appears || disappears)
    });
    still && steady
}

impl Controller for RoundPlanner {
    fn setup(&self, p: &DynamicProblem) -> crate::RunSetup {
        crate::RunSetup {
            planner: self.cfg.method.clone(),
            predictor: Some(self.cfg.forecast.name().to_string()),
            safety: Some(self.cfg.safety),
            radius: p.radius,
            margin: self.cfg.margin,
            sensor_noise: Some(self.cfg.sensor_noise),
        }
    }

    fn decide(&mut self, p: &DynamicProblem, t: f64, pos: DVec2) -> Decision {
        let pred = self.sense_and_predict(p, t);
        let clock = Instant::now();
        let growth = self.growth(p);
        // The planning world's predictions: the swept modes' horizon, or, for the receding
        // mode's route, the lookahead (its obstacles stand where they will be after it).
        let leads = match self.cfg.safety {
            Safety::Receding => self.lead_rounds(p.round),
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
        let (motion, unsafe_round) = match self.cfg.safety {
            Safety::Receding => self.receding_motion(p, &pred, &world, plan.as_ref(), t, pos),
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
                predicted_poses: pred
                    .ahead
                    .iter()
                    .map(|a| a.as_ref().map(|a| a[0]))
                    .collect(),
                regions: (growth.iter().any(|&g| g > 0.0) || self.cfg.safety != Safety::Snapshot)
                    .then(|| world.obstacles().to_vec()),
                path: plan.as_ref().map(|pl| pl.path.clone()).unwrap_or_default(),
                planned: match self.cfg.safety {
                    Safety::Receding => self
                        .planned
                        .as_ref()
                        .map(|m| m.samples().to_vec())
                        .unwrap_or_default(),
                    _ => Vec::new(),
                },
                sets: match self.cfg.safety {
                    Safety::Receding => self.sets_drawn(p, &pred),
                    _ => Vec::new(),
                },
            },
            hopeless: Self::hopeless(p, plan.as_ref(), t),
            motion,
            plan_micros,
            round_micros,
            predict_micros: pred.micros,
            swept_fallbacks: fallbacks,
            implausible_predictions: pred.implausible,
            unsafe_round,
            self_check_failed,
        }
    }
}

/// The rest of a timed path from `t`, if the robot is where it says at `t` (it was followed).
fn still_on(path: &TimedPath, t: f64, pos: DVec2, ws: &Workspace) -> Option<TimedPath> {
    (path.end().0 > t && ws.clamp(path.position(t)) == pos).then(|| path.between(t, path.end().0))
}

/// What is left of a plan once the robot stands at `at` (a point on it), for the hysteresis.
fn rest_of_plan(path: &[DVec2], at: DVec2) -> Option<Vec<DVec2>> {
    let mut best: Option<(f64, usize)> = None;
    for (k, w) in path.windows(2).enumerate() {
        let d = ppide_geometry::distance_point_segment(at, w[0], w[1]);
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, k));
        }
    }
    let (d, k) = best?;
    if d > ON_PLAN * (1.0 + at.length()) {
        return None;
    }
    let mut rest = vec![at];
    rest.extend(path[k + 1..].iter().copied().filter(|v| *v != at));
    (rest.len() >= 2).then_some(rest)
}
