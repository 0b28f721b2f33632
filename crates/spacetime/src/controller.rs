//! The reference in the simulation harness: it plans before the first round and then hands the
//! harness each round's piece of the trajectory, so that the run is executed, judged, reported
//! and traced exactly like PPIDE's.

use crate::{NoTrajectory, ReferencePlan, ReferenceSettings, plan};
use ppide_scene::DynamicProblem;
use ppide_sim::{
    Decision, Mission, Oracle, OracleController, RoundRecord, RunReport, RunSetup, Sensing,
    TimedPath, Trace, View, run_with_oracle,
};
use serde::Serialize;
use std::time::Instant;

/// The controller: one per run, given the whole truth by its type: it is built from the
/// [`DynamicProblem`] itself (it plans before the first round, knowing every
/// obstacle's future) and is an [`OracleController`]. Without a trajectory it stands still and
/// reports no route (`reached` false at the time limit, or earlier where the simulator finds
/// the goal can never be reached).
pub struct Reference {
    outcome: Result<ReferencePlan, NoTrajectory>,
    margin: f64,
    plan_micros: f64,
    rounds: usize,
}

impl Reference {
    /// Plans the problem (the compute time is reported in the first round).
    pub fn new(problem: &DynamicProblem, settings: &ReferenceSettings) -> Reference {
        let clock = Instant::now();
        let outcome = plan(problem, settings);
        Reference {
            outcome,
            margin: settings.margin,
            plan_micros: clock.elapsed().as_secs_f64() * 1e6,
            rounds: 0,
        }
    }

    /// The planned trajectory, or why there is none.
    pub fn outcome(&self) -> Result<&ReferencePlan, &NoTrajectory> {
        self.outcome.as_ref()
    }

    /// The planning compute time, µs.
    pub fn plan_micros(&self) -> f64 {
        self.plan_micros
    }
}

impl OracleController for Reference {
    fn setup(&self, mission: &Mission) -> RunSetup {
        RunSetup {
            planner: crate::REFERENCE_PLANNER.into(),
            // It knows the future, senses nothing and plans once: no predictor, no safety mode
            // (its motion is checked at every instant against the true trajectories), no noise.
            predictor: None,
            safety: None,
            radius: mission.radius,
            margin: self.margin,
            sensor_noise: None,
        }
    }

    fn decide(&mut self, view: &View, oracle: &Oracle) -> Decision {
        let (t, pos, goal) = (view.t, view.pos, view.mission.goal);
        let end = t + view.mission.round;
        let micros = if self.rounds == 0 {
            self.plan_micros
        } else {
            0.0
        };
        self.rounds += 1;
        let (motion, path) = match &self.outcome {
            Ok(p) => {
                let s = p.motion.samples();
                let mut path = vec![pos];
                path.extend(s.iter().filter(|x| x.0 > t).map(|x| x.1));
                path.dedup();
                (p.motion.round_of(goal, t, pos, end), path)
            }
            Err(_) => (TimedPath::wait(pos, t, end), Vec::new()),
        };
        Decision {
            record: RoundRecord {
                // It knows the future: its "prediction" is the truth.
                predicted_poses: oracle
                    .obstacles()
                    .iter()
                    .map(|o| o.present_at(t).then(|| o.pose(end)))
                    .collect(),
                path,
                ..RoundRecord::default()
            },
            no_route: self.outcome.is_err(),
            plan_micros: micros,
            round_micros: micros,
            ..Decision::moving(motion)
        }
    }
}

/// One reference run through the harness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceRun {
    /// The harness's report (planner "spacetime"; no predictor, safety mode or noise).
    pub report: RunReport,
    /// The planned arrival time, s, when there is a collision-free trajectory (then equal to
    /// the report's `travel_time`).
    pub reference_time: Option<f64>,
    /// Why there is none, when there is none (in JSON, the reason in words).
    pub failure: Option<NoTrajectory>,
    /// The planning compute time, µs (also the report's `plan_micros`).
    pub plan_micros: f64,
    /// What the search did, when it ran.
    pub stats: Option<crate::ReferenceStats>,
}

impl ReferenceRun {
    /// Whether the reference found a collision-free trajectory: a collision in this run could
    /// have been avoided.
    pub fn avoidable(&self) -> bool {
        self.reference_time.is_some()
    }
}

/// The reference with the default settings and `margin` (0 for the judge's rules alone),
/// run through the harness.
pub fn reference_run(problem: &DynamicProblem, margin: f64) -> ReferenceRun {
    reference_run_with(problem, &ReferenceSettings::with_margin(margin), false).0
}

/// The reference with any settings, run through the harness; with `trace`, every round too.
pub fn reference_run_with(
    problem: &DynamicProblem,
    settings: &ReferenceSettings,
    trace: bool,
) -> (ReferenceRun, Option<Trace>) {
    let mut controller = Reference::new(problem, settings);
    // It senses nothing: it knows.
    let (report, trace) = run_with_oracle(problem, &Sensing::EXACT, &mut controller, trace);
    let outcome = controller.outcome();
    let run = ReferenceRun {
        report,
        reference_time: outcome.ok().map(|p| p.arrival),
        failure: outcome.err().cloned(),
        plan_micros: controller.plan_micros(),
        stats: outcome.ok().map(|p| p.stats),
    };
    (run, trace)
}
