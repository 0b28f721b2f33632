//! PPIDE in a dynamic world: the paper's round-by-round planner (Fig. 3), running any static
//! planner in the loop (the paper's search; grid A*, the paper's baseline, from ppide-astar),
//! made safe by a timed check of every motion, judged in continuous time.
//!
//! Every round of t0 seconds the robot senses every obstacle's pose (optionally with noise),
//! predicts its poses over a horizon of at least two rounds ([`Forecast`]), plans from where it
//! stands to the goal against the regions the obstacles are predicted to occupy, grown by the
//! robot's radius plus a margin (configuration space), and then moves ([`Safety`]): along the
//! plan at v0 (the paper's `snapshot`, and `swept`); in `receding` mode (the default) along a
//! trajectory planned in space-time over the next seconds among the predictions and checked,
//! falling back to the `timed` choice; or, in `timed` mode, on the best of many timed
//! candidate motions (follow the plan, slower, stop and wait, wait, evasive
//! moves, back the way it came) checked against every obstacle's predicted trajectory at every
//! instant of the horizon. The judge ([`judge`]) checks the motion actually executed against
//! the true obstacles.
//!
//! The loop ([`run_with`]) takes any [`Controller`]: [`RoundPlanner`] runs any
//! `ppide_search::Planner` through these stages; a reference that knows the future can drive
//! the same harness.
//!
//! ```
//! use ppide_planner::{Forecast, SimConfig, run};
//! use ppide_scene::Scenario;
//!
//! let scenario = Scenario::from_json(r#"{
//!   "workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
//!   "robot": {"radius": 0.5},
//!   "obstacles": [{"kind": "segment", "vertices": [[50, 30], [50, 70]],
//!                  "motion": {"type": "linear", "velocity": [0, 1]}}]
//! }"#).unwrap();
//! let problem = scenario.validate_dynamic().unwrap();
//! let config = SimConfig::ppide(Forecast::Oracle);
//! let (report, _) = run(&problem, &config, false);
//! let r = &report.result;
//! assert!(r.reached && r.collisions == 0 && r.min_clearance.unwrap() > 0.0);
//! ```
//!
//! This crate does no IO. It measures compute time (the `*_micros` fields), the only outputs
//! that differ between two runs of the same input.

pub mod bench;
mod candidates;
mod choose;
mod cspace;
mod forecast;
pub mod judge;
mod ppide;
pub mod receding;
mod sense;
pub mod swept;
mod timed;
mod uncertainty;

pub use candidates::{Candidate, CandidateKind};
pub use choose::{MAX_CHECK_SUBSTEPS, SAFETY_STEP};
pub use cspace::PLAN_EXTRA;
pub use forecast::{Forecast, Forecaster, MAX_SENSED, PLAUSIBLE_FACTOR, PLAUSIBLE_SLACK};
pub use judge::{Collision, SUBSTEP_MOVE};
pub use ppide::{NEED_FLOOR, REPLAN_HYSTERESIS, RoundPlanner};
pub use ppide_predict::conformal::DEFAULT_ALPHA;
pub use ppide_trace::{
    RunOutcome, RunReport, RunResult, RunSetup, RunTimings, Safety, Trace, TraceRound, Violation,
};
pub use timed::TimedPath;
pub use uncertainty::{ERROR_WINDOW, PredictionErrors, SET_GROWTH_ROUNDS, Uncertainty};

use ppide_geometry::{DVec2, Obstacle};
use ppide_motion::Pose;
use ppide_scene::DynamicProblem;
use ppide_search::{PaperSearch, Planner, Visgraph};
use std::sync::Arc;

/// The default margin of the timed mode, m: clearance held against predicted obstacles beyond
/// the robot's radius, to absorb prediction error (chosen by measurement: docs/dynamic.md).
pub const DEFAULT_MARGIN: f64 = 0.1;

/// The default horizon of the timed check and the swept regions, rounds.
pub const DEFAULT_HORIZON: usize = 2;

/// The default lookahead of the receding-horizon planner, s: how far ahead it plans in
/// space-time every round (chosen by measurement: docs/dynamic.md).
pub const DEFAULT_LOOKAHEAD: f64 = 4.0;

/// One simulation's settings.
#[derive(Clone)]
pub struct SimConfig {
    /// The static planner run every round.
    pub planner: Arc<dyn Planner + Send + Sync>,
    /// The method's name in reports and tables ([`RunSetup::planner`]): "ppide" is PPIDE, the
    /// loop around the paper's search. It names the loop with its search, and so differs from
    /// the search's own [`Planner::name`] ("paper"), which names Algorithm 1 alone.
    pub method: String,
    /// Where predictions come from.
    pub forecast: Forecast,
    /// The safety mode.
    pub safety: Safety,
    /// Clearance beyond the robot's radius held against predicted obstacles, m.
    pub margin: f64,
    /// Standard deviation of the Gaussian noise on sensed positions, m.
    pub sensor_noise: f64,
    /// The seed of the sensing noise.
    pub noise_seed: u64,
    /// Rounds the predictions, the swept regions and the timed check look ahead (at least 2).
    pub horizon: usize,
    /// Seconds the receding-horizon planner plans ahead (`receding` mode).
    pub lookahead: f64,
    /// The miscoverage of the receding mode's prediction sets: each holds the truth with
    /// probability at least 1 − alpha.
    pub alpha: f64,
}

impl std::fmt::Debug for SimConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimConfig")
            .field("method", &self.method)
            .field("planner", &self.planner.name())
            .field("forecast", &self.forecast)
            .field("safety", &self.safety)
            .field("margin", &self.margin)
            .field("sensor_noise", &self.sensor_noise)
            .field("horizon", &self.horizon)
            .field("lookahead", &self.lookahead)
            .field("alpha", &self.alpha)
            .finish()
    }
}

impl SimConfig {
    /// PPIDE (the paper's search every round) in the default mode (`receding`) with the default
    /// margin.
    pub fn ppide(forecast: Forecast) -> SimConfig {
        SimConfig::with_planner(Arc::new(PaperSearch { smooth: false }), "ppide", forecast)
    }

    /// Any planner in the loop, reported as `method`, default mode and margin: grid A* (the
    /// paper's baseline, crate ppide-astar) is
    /// `SimConfig::with_planner(Arc::new(GridAstar::default()), "astar", forecast)`.
    pub fn with_planner(
        planner: Arc<dyn Planner + Send + Sync>,
        method: &str,
        forecast: Forecast,
    ) -> SimConfig {
        SimConfig {
            planner,
            method: method.to_string(),
            forecast,
            safety: Safety::Receding,
            margin: DEFAULT_MARGIN,
            sensor_noise: 0.0,
            noise_seed: 1,
            horizon: DEFAULT_HORIZON,
            lookahead: DEFAULT_LOOKAHEAD,
            alpha: ppide_predict::conformal::DEFAULT_ALPHA,
        }
    }

    /// The same with another safety mode; the paper's modes get no margin.
    pub fn safety(mut self, safety: Safety) -> SimConfig {
        self.safety = safety;
        if !safety.checks_in_time() {
            self.margin = 0.0;
        }
        self
    }
}

/// What a round's decision records for the trace.
#[derive(Debug, Clone, Default)]
pub struct RoundRecord {
    /// The predicted poses at the end of the round, per obstacle (`None` for one that is
    /// absent: it has no prediction).
    pub predicted_poses: Vec<Option<Pose>>,
    /// The regions planned against, if they differ from the predicted obstacles.
    pub regions: Option<Vec<Obstacle>>,
    /// The path planned this round (empty if none).
    pub path: Vec<DVec2>,
    /// The receding mode's trajectory planned over its lookahead, `(t, position)` samples
    /// (empty in the other modes, and when the round fell back to the timed choice).
    pub planned: Vec<(f64, DVec2)>,
    /// The receding mode's prediction sets, per obstacle: for each round of lead, the
    /// predicted reference point and the clearance held beyond radius and margin (the set's
    /// radius plus the heading's part), m. Empty in the other modes; empty for an absent
    /// obstacle.
    pub sets: Vec<Vec<(DVec2, f64)>>,
}

/// One round's decision.
#[derive(Debug, Clone)]
pub struct Decision {
    /// The robot's motion this round: from the round's start and the robot's position, to the
    /// round's end or the arrival at the goal. Speed never above v0.
    pub motion: TimedPath,
    /// For the trace.
    pub record: RoundRecord,
    /// The controller knows the goal can never be reached (no path, nothing moves).
    pub hopeless: bool,
    /// Planning compute time, µs.
    pub plan_micros: f64,
    /// Planning plus choosing the motion, µs.
    pub round_micros: f64,
    /// Prediction compute time, µs.
    pub predict_micros: f64,
    /// Obstacles planned against a smaller region.
    pub swept_fallbacks: usize,
    /// Obstacles whose prediction was implausibly fast and replaced by constant velocity.
    pub implausible_predictions: usize,
    /// No candidate was predicted safe over the horizon.
    pub unsafe_round: bool,
    /// The static planner's own path failed its exact check this round
    /// (`ppide_search::Plan::self_check_failed`).
    pub self_check_failed: bool,
}

/// Decides the robot's motion round by round. The harness ([`run_with`]) senses nothing
/// itself: it asks, executes, judges and records.
pub trait Controller {
    /// What it is, on this problem, for the report: its names and settings, with what does
    /// not apply to it absent.
    fn setup(&self, problem: &DynamicProblem) -> RunSetup;
    /// The motion for the round starting at `t` with the robot at `pos`.
    fn decide(&mut self, problem: &DynamicProblem, t: f64, pos: DVec2) -> Decision;
}

/// Simulates one run of the configured planner; with `trace`, also returns every round.
pub fn run(problem: &DynamicProblem, cfg: &SimConfig, trace: bool) -> (RunReport, Option<Trace>) {
    let mut controller = RoundPlanner::new(cfg.clone(), problem.obstacles.len());
    run_with(problem, &mut controller, trace)
}

mod harness;
pub use harness::{
    MOVE_SLACK, PlanVerdict, RoundClock, SPEED_SLACK, check_contract, judge_plan, run_with,
};

/// The median of sorted values (`None` for none).
pub fn median(sorted: &[f64]) -> Option<f64> {
    match sorted.len() {
        0 => None,
        n if n % 2 == 1 => Some(sorted[n / 2]),
        n => Some(0.5 * (sorted[n / 2 - 1] + sorted[n / 2])),
    }
}

/// The R* of the exact optimum on the t = 0 snapshot, grown by the robot's radius.
fn optimum_ratio(problem: &DynamicProblem) -> Option<f64> {
    let world = problem.world_at(0.0);
    let world = if problem.radius > 0.0 {
        ppide_geometry::World::new(
            problem.workspace,
            ppide_geometry::inflate_all(world.obstacles(), problem.radius),
        )
    } else {
        world
    };
    Visgraph
        .plan(&world, problem.start, problem.goal)
        .ok()
        .map(|p| ppide_geometry::ratio(p.length(), problem.start, problem.goal))
}
