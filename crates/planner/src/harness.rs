//! The simulation harness: asks the controller for each round's motion, executes it, judges it
//! against the true obstacles, and records the report and the trace.

use crate::judge::judge;
use crate::{Controller, Decision, TimedPath, median, optimum_ratio};
use ppide_geometry::{DVec2, Obstacle};
use ppide_motion::Pose;
use ppide_scene::DynamicProblem;
use ppide_trace::{RunReport, Trace, TraceRound};

fn arr(p: DVec2) -> [f64; 2] {
    [p.x, p.y]
}

fn verts(o: &Obstacle) -> Vec<[f64; 2]> {
    o.vertices().iter().copied().map(arr).collect()
}

fn pose3(p: &Pose) -> [f64; 3] {
    [p.position.x, p.position.y, p.heading]
}

/// The controller's motion, made safe to execute: it must start where and when the round
/// does, never run backwards in time, and end by the round's end; anything else is replaced
/// by standing still (a controller bug must not teleport the robot).
fn executable(d: &Decision, t: f64, pos: DVec2, round: f64) -> TimedPath {
    let s = d.motion.samples();
    let ok = s[0] == (t, pos)
        && s.windows(2).all(|w| w[1].0 >= w[0].0)
        && d.motion.end().0 <= t + round * (1.0 + 1e-12);
    if ok {
        d.motion.clone()
    } else {
        TimedPath::wait(pos, t, t + round)
    }
}

fn empty_report(problem: &DynamicProblem, c: &dyn Controller) -> RunReport {
    let info = c.info();
    RunReport {
        planner: info.planner,
        predictor: info.predictor,
        safety: info.safety,
        radius: problem.radius,
        margin: info.margin,
        sensor_noise: info.sensor_noise,
        reached: problem.start == problem.goal,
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
        ratio: 0.0,
        optimum_ratio: optimum_ratio(problem),
        plan_micros: 0.0,
        plan_micros_median: 0.0,
        round_micros_median: 0.0,
        predict_micros: 0.0,
        collision_list: Vec::new(),
    }
}

/// Runs a controller through a problem; with `trace`, also returns every round.
pub fn run_with(
    problem: &DynamicProblem,
    controller: &mut dyn Controller,
    trace: bool,
) -> (RunReport, Option<Trace>) {
    let round = problem.round;
    let mut report = empty_report(problem, controller);
    let mut rounds = Vec::new();
    let (mut plan_times, mut round_times) = (Vec::new(), Vec::new());
    let (mut t, mut pos) = (0.0, problem.start);
    while !report.reached && t < problem.time_limit {
        report.rounds += 1;
        let d = controller.decide(problem, t, pos);
        let motion = executable(&d, t, pos, round);
        let verdict = judge(&problem.obstacles, &motion, problem.radius);
        let arrival = motion.arrival(problem.goal);
        let waited = motion.is_still();
        report.reached = arrival.is_some();
        report.waits += usize::from(waited && !report.reached);
        report.unsafe_rounds += usize::from(d.unsafe_round);
        report.swept_fallbacks += d.swept_fallbacks;
        report.implausible_predictions += d.implausible_predictions;
        report.length += motion.length();
        report.plan_micros += d.plan_micros;
        report.predict_micros += d.predict_micros;
        if verdict.min_clearance.is_finite() {
            let m = report.min_clearance.unwrap_or(f64::INFINITY);
            report.min_clearance = Some(m.min(verdict.min_clearance));
        }
        plan_times.push(d.plan_micros);
        round_times.push(d.round_micros);
        for c in &verdict.collisions {
            report.collisions += 1;
            if c.moving {
                report.collisions_moving += 1;
            } else {
                report.collisions_waiting += 1;
            }
        }
        report
            .collision_list
            .extend(verdict.collisions.iter().copied());
        if trace {
            rounds.push(trace_round(
                problem,
                &d,
                &motion,
                t,
                pos,
                verdict.collisions,
                waited,
            ));
        }
        pos = motion.end().1;
        t = arrival.unwrap_or(t + round);
        if d.hopeless {
            break;
        }
    }
    report.travel_time = t;
    report.ratio = ppide_geometry::ratio(report.length, problem.start, problem.goal);
    plan_times.sort_by(f64::total_cmp);
    round_times.sort_by(f64::total_cmp);
    report.plan_micros_median = median(&plan_times);
    report.round_micros_median = median(&round_times);
    let trace = trace.then(|| whole_trace(problem, &report, rounds, pos, t));
    (report, trace)
}

fn trace_round(
    problem: &DynamicProblem,
    d: &Decision,
    motion: &TimedPath,
    t: f64,
    pos: DVec2,
    collisions: Vec<ppide_trace::Collision>,
    waited: bool,
) -> TraceRound {
    let predicted: Vec<Vec<[f64; 2]>> = problem
        .obstacles
        .iter()
        .zip(&d.record.predicted_poses)
        .map(|(o, p)| verts(&o.at_pose(*p)))
        .collect();
    TraceRound {
        t,
        robot: arr(pos),
        poses: problem
            .obstacles
            .iter()
            .map(|o| pose3(&o.pose(t)))
            .collect(),
        predicted_poses: d.record.predicted_poses.iter().map(pose3).collect(),
        obstacles: problem.obstacles.iter().map(|o| verts(&o.at(t))).collect(),
        predicted,
        regions: d
            .record
            .regions
            .as_ref()
            .map(|r| r.iter().map(verts).collect()),
        path: d.record.path.iter().copied().map(arr).collect(),
        executed: motion
            .samples()
            .iter()
            .map(|(t, p)| [*t, p.x, p.y])
            .collect(),
        waited,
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
        radius: problem.radius,
        segments: problem
            .obstacles
            .iter()
            .map(|o| matches!(o.base(), Obstacle::Linear(_)))
            .collect(),
        shapes: problem.obstacles.iter().map(|o| verts(o.base())).collect(),
        origins: problem.obstacles.iter().map(|o| arr(o.origin())).collect(),
        safety: report.safety,
        planner: report.planner.clone(),
        predictor: report.predictor.clone(),
        round: problem.round,
        rounds,
        end: arr(end),
        end_time,
    }
}
