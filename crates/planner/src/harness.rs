//! The simulation harness: asks the controller for each round's motion, executes it, judges it
//! against the true obstacles, and records the report and the trace.

use crate::judge::judge;
use crate::{Controller, Decision, TimedPath, median, optimum_ratio};
use ppide_geometry::{DVec2, Obstacle};
use ppide_motion::Pose;
use ppide_scene::DynamicProblem;
use ppide_trace::{
    RunOutcome, RunReport, RunResult, RunSetup, RunTimings, Trace, TraceRound, Violation,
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

/// Relative slack on the speed limit: a motion built at exactly v0 comes out a few ulps faster
/// after interpolation and clamping into the workspace.
pub const SPEED_SLACK: f64 = 1e-9;

/// Absolute slack on a move, m: rounding in interpolated positions (a few ulps of coordinates
/// up to 10⁹ m, `ppide_scene::limits`), so that a sample repeated with a rounded position is
/// not a jump. Far below anything the judge or a picture could tell apart.
pub const MOVE_SLACK: f64 = 1e-6;

/// Checks a controller's motion against the harness's contract (the promises of
/// [`Decision::motion`]): it starts where and when the round does, every sample is finite and
/// inside the workspace, times never decrease, no move is faster than v0 (a move in zero time
/// is a jump), and it ends by the round's end. A violation is a failed run, never a silent
/// correction: a controller bug must neither teleport the robot nor be hidden.
pub fn check_contract(
    motion: &TimedPath,
    round: usize,
    t: f64,
    pos: DVec2,
    problem: &DynamicProblem,
) -> Result<(), Violation> {
    let s = motion.samples();
    if s[0] != (t, pos) {
        return Err(Violation::StartsElsewhere { round });
    }
    for (k, &(time, p)) in s.iter().enumerate() {
        if !(time.is_finite() && p.is_finite()) {
            return Err(Violation::NotFinite { round, sample: k });
        }
        if !problem.workspace.contains(p) {
            return Err(Violation::LeavesWorkspace { round, sample: k });
        }
    }
    for (k, w) in s.windows(2).enumerate() {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        let sample = k + 1;
        if t1 < t0 {
            return Err(Violation::TimeRunsBackwards { round, sample });
        }
        let dt = t1 - t0;
        let moved = a.distance(b);
        if moved > problem.speed * dt * (1.0 + SPEED_SLACK) + MOVE_SLACK {
            return Err(if dt == 0.0 {
                Violation::Teleport { round, sample }
            } else {
                Violation::TooFast {
                    round,
                    sample,
                    speed: moved / dt,
                    limit: problem.speed,
                }
            });
        }
    }
    if motion.end().0 > t + problem.round * (1.0 + SPEED_SLACK) {
        return Err(Violation::EndsAfterRound { round });
    }
    Ok(())
}

fn empty_report(problem: &DynamicProblem, c: &dyn Controller) -> RunReport {
    let at_goal = problem.start == problem.goal;
    // The report says what was judged: the problem's radius, whatever the controller says.
    let setup = RunSetup {
        radius: problem.radius,
        ..c.setup(problem)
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
    /// Adds one executed round and its judgement.
    fn add(&mut self, d: &Decision, motion: &TimedPath, verdict: &crate::judge::RoundJudgement) {
        let r = &mut self.report.result;
        r.waits += usize::from(motion.is_still() && !r.reached);
        r.unsafe_rounds += usize::from(d.unsafe_round);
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
        }
        self.report
    }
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
        RoundClock {
            index: 0,
            t: 0.0,
            pos: problem.start,
            reached: problem.start == problem.goal,
            round: problem.round,
            time_limit: problem.time_limit,
            goal: problem.goal,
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

/// Runs a controller through a problem; with `trace`, also returns every round.
///
/// Each round the controller's motion is checked against the contract ([`check_contract`]);
/// a motion that breaks it is not executed, and the run ends there with the outcome
/// `contract_violation` and the typed reason.
pub fn run_with(
    problem: &DynamicProblem,
    controller: &mut dyn Controller,
    trace: bool,
) -> (RunReport, Option<Trace>) {
    let mut tally = Tally {
        report: empty_report(problem, controller),
        plan_times: Vec::new(),
        round_times: Vec::new(),
    };
    let mut rounds = Vec::new();
    let mut clock = RoundClock::new(problem);
    while clock.running() {
        let (index, t, pos) = (clock.index, clock.t, clock.pos);
        tally.report.result.rounds += 1;
        let d = controller.decide(problem, t, pos);
        if let Err(v) = check_contract(&d.motion, index, t, pos, problem) {
            tally.report.result.outcome = RunOutcome::ContractViolation;
            tally.report.result.violation = Some(v);
            if trace {
                let still = TimedPath::wait(pos, t, t);
                rounds.push(trace_round(problem, &d, &still, t, pos, Vec::new()));
            }
            break;
        }
        let motion = &d.motion;
        let verdict = judge(&problem.obstacles, motion, problem.radius);
        let arrival = clock.advance(motion);
        tally.report.result.reached = clock.reached;
        tally.add(&d, motion, &verdict);
        if trace {
            rounds.push(trace_round(problem, &d, motion, t, pos, verdict.collisions));
        }
        if arrival.is_some() {
            tally.report.result.outcome = RunOutcome::Reached;
        } else if d.hopeless {
            tally.report.result.outcome = RunOutcome::NoPath;
            break;
        }
    }
    let report = tally.finish(problem, clock.t);
    let trace = trace.then(|| whole_trace(problem, &report, rounds, clock.pos, clock.t));
    (report, trace)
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
