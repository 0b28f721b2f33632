//! The simulation harness: senses for the robot, asks the controller for each round's motion,
//! holds it to the contract, executes it, judges it against the true obstacles, and records
//! the report and the trace.

use crate::judge::{RoundJudgement, judge};
use crate::sense::Sensor;
use crate::{
    Controller, Decision, Mission, Oracle, OracleController, Sensing, TimedPath, View,
    check_contract, median,
};
use ppide_geometry::{DVec2, Obstacle, World, inflate_all};
use ppide_motion::{MovingObstacle, Pose, Trajectory};
use ppide_scene::DynamicProblem;
use ppide_search::{Planner, Visgraph};
use ppide_trace::{
    RunOutcome, RunReport, RunResult, RunSetup, RunTimings, Trace, TraceReachable, TraceRound,
};

fn arr(p: DVec2) -> [f64; 2] {
    [p.x, p.y]
}

fn verts(o: &Obstacle) -> Vec<[f64; 2]> {
    o.vertices().iter().copied().map(arr).collect()
}

fn pose3(p: &Pose) -> [f64; 3] {
    [p.position.x, p.position.y, p.heading]
}

fn empty_report(problem: &DynamicProblem, setup: RunSetup, sensing: &Sensing) -> RunReport {
    let at_goal = problem.start == problem.goal;
    // The report says what was judged and sensed: the problem's radius and the harness's
    // noise, whatever the controller says (a controller that senses nothing says `None`).
    let setup = RunSetup {
        radius: problem.radius,
        sensor_noise: setup.sensor_noise.map(|_| sensing.noise),
        ..setup
    };
    RunReport {
        setup,
        result: RunResult {
            reached: at_goal,
            outcome: if at_goal {
                RunOutcome::Reached
            } else {
                RunOutcome::TimeLimit
            },
            violation: None,
            collisions: 0,
            collisions_moving: 0,
            collisions_waiting: 0,
            min_clearance: None,
            rounds: 0,
            waits: 0,
            held_rounds: 0,
            unguarded_rounds: 0,
            bound_violations: 0,
            unsafe_rounds: 0,
            swept_fallbacks: 0,
            implausible_predictions: 0,
            travel_time: 0.0,
            length: 0.0,
            ratio: None,
            optimum_ratio: optimum_ratio(problem),
            self_check_failures: 0,
            collision_list: Vec::new(),
        },
        timings: RunTimings::default(),
    }
}

/// A run in progress: the report so far and the per-round compute times.
struct Tally {
    report: RunReport,
    plan_times: Vec<f64>,
    round_times: Vec<f64>,
}

impl Tally {
    /// Adds one executed round and its judgement (`held`: the harness held the robot still
    /// after a motion that ended early).
    fn add(&mut self, d: &Decision, motion: &TimedPath, verdict: &RoundJudgement, held: bool) {
        let r = &mut self.report.result;
        r.waits += usize::from(motion.is_still() && !r.reached);
        r.held_rounds += usize::from(held);
        r.unsafe_rounds += usize::from(d.unsafe_round);
        r.unguarded_rounds += usize::from(d.unguarded_round);
        r.swept_fallbacks += d.swept_fallbacks;
        r.implausible_predictions += d.implausible_predictions;
        r.self_check_failures += usize::from(d.self_check_failed);
        r.length += motion.length();
        if verdict.min_clearance.is_finite() {
            let m = r.min_clearance.unwrap_or(f64::INFINITY);
            r.min_clearance = Some(m.min(verdict.min_clearance));
        }
        for c in &verdict.collisions {
            r.collisions += 1;
            if c.moving {
                r.collisions_moving += 1;
            } else {
                r.collisions_waiting += 1;
            }
        }
        r.collision_list.extend(verdict.collisions.iter().copied());
        let time = &mut self.report.timings;
        time.plan_micros += d.plan_micros;
        time.predict_micros += d.predict_micros;
        self.plan_times.push(d.plan_micros);
        self.round_times.push(d.round_micros);
    }

    /// The report, once the run has ended at time `t`. Per-round compute figures are absent
    /// for a planner that does not plan round by round ([`ppide_trace::RunSetup::plays_rounds`]).
    fn finish(mut self, problem: &DynamicProblem, t: f64) -> RunReport {
        let r = &mut self.report.result;
        r.travel_time = t;
        r.ratio = r
            .reached
            .then(|| ppide_geometry::ratio(r.length, problem.start, problem.goal));
        if self.report.setup.plays_rounds() {
            self.plan_times.sort_by(f64::total_cmp);
            self.round_times.sort_by(f64::total_cmp);
            let time = &mut self.report.timings;
            time.plan_micros_median = median(&self.plan_times);
            time.round_micros_median = median(&self.round_times);
            time.round_micros_max = self.round_times.last().copied();
            time.round_micros_p99 = nearest_rank(&self.round_times, 0.99);
        }
        self.report
    }
}

/// The `q`-quantile of sorted values by nearest rank (the smallest value with at least `q` of
/// them at or below it); `None` for none.
fn nearest_rank(sorted: &[f64], q: f64) -> Option<f64> {
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted.get(rank.clamp(1, sorted.len().max(1)) - 1).copied()
}

/// The harness's clock: where and when each round starts, from the motions executed so far.
/// A round starts where the last one's motion ended, a round length after it started (or at
/// the arrival, which ends the run); rounds stop at the goal or at the time limit.
/// [`run_with`] and [`judge_plan`] both step through rounds with it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoundClock {
    /// The round to play next (0-based): the rounds played so far.
    pub index: usize,
    /// When it starts, s.
    pub t: f64,
    /// Where the robot is then.
    pub pos: DVec2,
    /// Whether the robot has reached the goal (from the start when the start is the goal).
    pub reached: bool,
    round: f64,
    time_limit: f64,
    goal: DVec2,
}

impl RoundClock {
    /// At t = 0, the robot at the start.
    pub fn new(problem: &DynamicProblem) -> RoundClock {
        let p = problem;
        RoundClock::start(p.start, p.goal, p.round, p.time_limit)
    }

    /// At t = 0, the robot at the mission's start.
    pub fn of(mission: &Mission) -> RoundClock {
        let m = mission;
        RoundClock::start(m.start, m.goal, m.round, m.time_limit)
    }

    fn start(start: DVec2, goal: DVec2, round: f64, time_limit: f64) -> RoundClock {
        RoundClock {
            index: 0,
            t: 0.0,
            pos: start,
            reached: start == goal,
            round,
            time_limit,
            goal,
        }
    }

    /// Whether another round is played.
    pub fn running(&self) -> bool {
        !self.reached && self.t < self.time_limit
    }

    /// When the next round ends, unless the robot arrives earlier, s.
    pub fn round_end(&self) -> f64 {
        self.t + self.round
    }

    /// Moves on past a round whose executed motion is `motion`; returns its arrival at the
    /// goal, if it arrives.
    pub fn advance(&mut self, motion: &TimedPath) -> Option<f64> {
        let arrival = motion.arrival(self.goal);
        self.index += 1;
        self.reached = arrival.is_some();
        self.pos = motion.end().1;
        self.t = arrival.unwrap_or(self.t + self.round);
        arrival
    }
}

/// Runs a controller that sees only what the robot senses ([`View`]); with `trace`, also
/// returns every round.
///
/// Each round the harness senses the obstacles (with `sensing`'s noise), asks the controller,
/// and checks its motion against the contract ([`check_contract`]); a motion that breaks it is
/// not executed, and the run ends there with the outcome `contract_violation` and the typed
/// reason. A motion that ends early, short of the goal, is executed and the robot held still
/// for the rest of the round, judged too and counted (`held_rounds`).
///
/// The run ends at the goal, at the time limit, or when the simulator finds that the robot can
/// never arrive: the controller reports no route, nothing in the world can change before the
/// time limit (every obstacle stands still, none appears or disappears), and the exact
/// optimum in the true world, grown by the robot's radius, finds no way from where it stands.
/// That decision is the simulator's, made on the truth; the robot only says it has no route.
pub fn run_with(
    problem: &DynamicProblem,
    sensing: &Sensing,
    controller: &mut dyn Controller,
    trace: bool,
) -> (RunReport, Option<Trace>) {
    let mission = Mission::of(problem);
    let setup = controller.setup(&mission);
    let mut decide = |view: &View| controller.decide(view);
    play(problem, &mission, (sensing, setup), trace, &mut decide)
}

/// As [`run_with`], for a controller that is meant to know the future: each round it gets the
/// [`Oracle`] (the true motions) beside the view.
pub fn run_with_oracle(
    problem: &DynamicProblem,
    sensing: &Sensing,
    controller: &mut dyn OracleController,
    trace: bool,
) -> (RunReport, Option<Trace>) {
    let mission = Mission::of(problem);
    let setup = controller.setup(&mission);
    let oracle = Oracle::new(&problem.obstacles);
    let mut decide = |view: &View| controller.decide(view, &oracle);
    play(problem, &mission, (sensing, setup), trace, &mut decide)
}

/// The rounds of one run.
fn play(
    problem: &DynamicProblem,
    mission: &Mission,
    (sensing, setup): (&Sensing, RunSetup),
    trace: bool,
    decide: &mut dyn FnMut(&View) -> Decision,
) -> (RunReport, Option<Trace>) {
    let mut tally = Tally {
        report: empty_report(problem, setup, sensing),
        plan_times: Vec::new(),
        round_times: Vec::new(),
    };
    let mut sensor = Sensor::new(sensing);
    let mut rounds = Vec::new();
    let mut clock = RoundClock::of(mission);
    while clock.running() {
        let (index, t, pos) = (clock.index, clock.t, clock.pos);
        tally.report.result.rounds += 1;
        let sensed = sensor.sense(&problem.obstacles, t);
        let d = decide(&View {
            mission,
            round: index,
            t,
            pos,
            sensed: &sensed,
        });
        if let Err(v) = check_contract(&d.motion, index, t, pos, mission) {
            tally.report.result.outcome = RunOutcome::ContractViolation;
            tally.report.result.violation = Some(v);
            if trace {
                let still = TimedPath::wait(pos, t, t);
                rounds.push(trace_round(problem, &d, &still, t, pos, Vec::new()));
            }
            break;
        }
        let (motion, held) = covering(&d.motion, problem.goal, clock.round_end());
        let verdict = judge(&problem.obstacles, &motion, problem.radius);
        tally.report.result.bound_violations += bound_violations(problem, t, motion.end().0);
        let arrival = clock.advance(&motion);
        tally.report.result.reached = clock.reached;
        tally.add(&d, &motion, &verdict, held);
        if trace {
            rounds.push(trace_round(
                problem,
                &d,
                &motion,
                t,
                pos,
                verdict.collisions,
            ));
        }
        if arrival.is_some() {
            tally.report.result.outcome = RunOutcome::Reached;
        } else if d.no_route && never_arrives(problem, clock.t, clock.pos) {
            tally.report.result.outcome = RunOutcome::NoPath;
            break;
        }
    }
    let report = tally.finish(problem, clock.t);
    let trace = trace.then(|| whole_trace(problem, &report, rounds, clock.pos, clock.t));
    (report, trace)
}

/// The obstacles present in [t0, t1] whose true motion then breaks the declared bound.
fn bound_violations(problem: &DynamicProblem, t0: f64, t1: f64) -> usize {
    problem
        .obstacles
        .iter()
        .zip(&problem.bounds)
        .filter_map(|(o, b)| Some((o, (*b)?, o.present_during(t0, t1)?)))
        .filter(|&(o, bound, (a, b))| bound.broken_by(o, a, b))
        .count()
}

/// The motion the harness executes: the controller's, and, when it ends before the round
/// does without arriving, the robot held still where it ended until the round's end (`true`).
fn covering(motion: &TimedPath, goal: DVec2, round_end: f64) -> (TimedPath, bool) {
    let short = motion.end().0 < round_end && motion.arrival(goal).is_none();
    if short {
        (motion.clone().hold_until(round_end), true)
    } else {
        (motion.clone(), false)
    }
}

/// Whether the robot, standing at `pos` at `t`, can never arrive: nothing can change from `t`
/// to the time limit, and in the world as it stands, every obstacle grown by the robot's
/// radius, the exact optimum finds no way to the goal.
fn never_arrives(problem: &DynamicProblem, t: f64, pos: DVec2) -> bool {
    if !problem
        .obstacles
        .iter()
        .all(|o| never_changes(o, t, problem.time_limit))
    {
        return false;
    }
    Visgraph
        .plan(&grown_world(problem, t), pos, problem.goal)
        .is_err()
}

/// Whether `o` looks the same at every time from `t` to `until`: it stands still and is present
/// (or absent) throughout. A presence window that opens or closes later is a change: the way
/// may open then.
fn never_changes(o: &MovingObstacle, t: f64, until: f64) -> bool {
    let still = o.motion.spin == 0.0 && o.motion.path == Trajectory::Static;
    let steady = o.presence().is_none_or(|(a, b)| {
        let appears = t < a && a <= until;
        let disappears = t <= b && b < until;
        !(appears || disappears)
    });
    still && steady
}

/// What the judge says of a planned trajectory executed round by round as [`run_with`] executes
/// a controller that follows it (the same rounds, cut by [`TimedPath::round_of`], the same
/// judge, the problem's radius).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlanVerdict {
    /// Collision-free, and it arrives within the time limit.
    Clear,
    /// The first collision of the first round that has one (the lowest obstacle index there).
    Collision(ppide_trace::Collision),
    /// Collision-free, but the run would stop at the time limit before the arrival.
    Late,
}

/// Judges a planned trajectory that ends on the goal as the harness would execute it
/// ([`PlanVerdict`]); it stops at the first collision.
pub fn judge_plan(problem: &DynamicProblem, plan: &TimedPath) -> PlanVerdict {
    let mut clock = RoundClock::new(problem);
    while clock.running() {
        let motion = plan.round_of(problem.goal, clock.t, clock.pos, clock.round_end());
        let judged = judge(&problem.obstacles, &motion, problem.radius);
        if let Some(c) = judged.collisions.first() {
            return PlanVerdict::Collision(*c);
        }
        clock.advance(&motion);
    }
    if clock.reached {
        PlanVerdict::Clear
    } else {
        PlanVerdict::Late
    }
}

/// The R* of the exact optimum on the t = 0 snapshot, grown by the robot's radius.
fn optimum_ratio(problem: &DynamicProblem) -> Option<f64> {
    Visgraph
        .plan(&grown_world(problem, 0.0), problem.start, problem.goal)
        .ok()
        .map(|p| ppide_geometry::ratio(p.length(), problem.start, problem.goal))
}

/// The true world at `t`, every obstacle grown by the robot's radius.
fn grown_world(problem: &DynamicProblem, t: f64) -> World {
    let world = problem.world_at(t);
    if problem.radius > 0.0 {
        World::new(
            problem.workspace,
            inflate_all(world.obstacles(), problem.radius),
        )
    } else {
        world
    }
}

fn trace_round(
    problem: &DynamicProblem,
    d: &Decision,
    motion: &TimedPath,
    t: f64,
    pos: DVec2,
    collisions: Vec<ppide_trace::Collision>,
) -> TraceRound {
    let predicted: Vec<Vec<[f64; 2]>> = problem
        .obstacles
        .iter()
        .zip(&d.record.predicted_poses)
        .map(|(o, p)| p.map_or_else(Vec::new, |p| verts(&o.at_pose(p))))
        .collect();
    TraceRound {
        t,
        robot: arr(pos),
        poses: problem
            .obstacles
            .iter()
            .map(|o| pose3(&o.pose(t)))
            .collect(),
        predicted_poses: d
            .record
            .predicted_poses
            .iter()
            .map(|p| p.as_ref().map(pose3))
            .collect(),
        obstacles: problem.obstacles.iter().map(|o| verts(&o.at(t))).collect(),
        predicted,
        regions: d
            .record
            .regions
            .as_ref()
            .map(|r| r.iter().map(verts).collect()),
        path: d.record.path.iter().copied().map(arr).collect(),
        planned: d
            .record
            .planned
            .iter()
            .map(|(t, p)| [*t, p.x, p.y])
            .collect(),
        sets: d
            .record
            .sets
            .iter()
            .map(|s| s.iter().map(|(p, r)| [p.x, p.y, *r]).collect())
            .collect(),
        reachable: d
            .record
            .reachable
            .iter()
            .map(|r| TraceReachable {
                obstacle: r.obstacle,
                vertices: verts(&r.shape),
                centre: arr(r.centre),
                grow: r.grow,
                turn: r.turn,
            })
            .collect(),
        executed: motion
            .samples()
            .iter()
            .map(|(t, p)| [*t, p.x, p.y])
            .collect(),
        waited: motion.is_still(),
        collisions,
        absent: problem
            .obstacles
            .iter()
            .enumerate()
            .filter(|(_, o)| !o.present_at(t))
            .map(|(i, _)| i)
            .collect(),
    }
}

fn whole_trace(
    problem: &DynamicProblem,
    report: &RunReport,
    rounds: Vec<TraceRound>,
    end: DVec2,
    end_time: f64,
) -> Trace {
    Trace {
        workspace: [arr(problem.workspace.min()), arr(problem.workspace.max())],
        start: arr(problem.start),
        goal: arr(problem.goal),
        setup: report.setup.clone(),
        segments: problem
            .obstacles
            .iter()
            .map(|o| matches!(o.base(), Obstacle::Segment(_)))
            .collect(),
        shapes: problem.obstacles.iter().map(|o| verts(o.base())).collect(),
        origins: problem.obstacles.iter().map(|o| arr(o.origin())).collect(),
        round: problem.round,
        rounds,
        end: arr(end),
        end_time,
    }
}

#[cfg(test)]
mod tests {
    use super::nearest_rank;

    #[test]
    fn the_99th_percentile_is_the_slowest_but_for_one_round_in_a_hundred() {
        let rounds: Vec<f64> = (1..=200).map(f64::from).collect();
        assert_eq!(nearest_rank(&rounds, 0.99), Some(198.0));
        assert_eq!(nearest_rank(&rounds[..50], 0.99), Some(50.0));
        assert_eq!(nearest_rank(&[7.0], 0.99), Some(7.0));
        assert_eq!(nearest_rank(&[], 0.99), None);
    }
}
