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
//! instant of the horizon. The simulator (`ppide_sim`) senses for the robot, executes its
//! motion and judges it against the true obstacles.
//!
//! [`RoundPlanner`] is PPIDE's controller (a `ppide_sim::Controller`: it sees only what the
//! robot senses), running any `ppide_search::Planner` through these stages; [`OraclePlanner`]
//! is the same loop given the true future in place of a predictor (an upper bound on what
//! prediction can give), the one PPIDE run that reads the truth. [`run`] picks between them
//! from the configuration.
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

mod advance;
pub mod bench;
mod candidates;
mod choose;
mod commit;
mod cspace;
mod forecast;
pub mod guard;
mod ppide;
pub mod receding;
pub mod swept;
mod uncertainty;

pub use candidates::{Candidate, CandidateKind};
pub use choose::{MAX_CHECK_SUBSTEPS, SAFETY_STEP};
pub use cspace::PLAN_EXTRA;
pub use forecast::{Forecast, Forecaster, MAX_SENSED, PLAUSIBLE_FACTOR, PLAUSIBLE_SLACK};
pub use ppide::{NEED_FLOOR, OracleIsNoPredictor, OraclePlanner, REPLAN_HYSTERESIS, RoundPlanner};
pub use ppide_predict::conformal::DEFAULT_ALPHA;
pub use uncertainty::{ERROR_WINDOW, PredictionErrors, SET_GROWTH_ROUNDS, Uncertainty};

use ppide_scene::DynamicProblem;
use ppide_search::{PaperSearch, Planner};
use ppide_sim::{RunReport, Sensing, Trace};
pub use ppide_trace::Safety;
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
    /// The method's name in reports and tables ([`ppide_sim::RunSetup::planner`]): "ppide" is PPIDE, the
    /// loop around the paper's search. It names the loop with its search, and so differs from
    /// the search's own [`Planner::name`] ("paper"), which names Algorithm 1 alone.
    pub method: String,
    /// Where predictions come from.
    pub forecast: Forecast,
    /// The safety mode.
    pub safety: Safety,
    /// Clearance beyond the robot's radius held against predicted obstacles, m.
    pub margin: f64,
    /// Standard deviation of the Gaussian noise on sensed positions, m (the simulator's
    /// sensor, [`Sensing`]: the controller only sees what it gives).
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
    /// Rounds after the committed one through which the `guarded` mode's contingency must
    /// stay out of the reachable sets (at least 1).
    pub contingency_rounds: usize,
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
            .field("contingency_rounds", &self.contingency_rounds)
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
            contingency_rounds: guard::DEFAULT_CONTINGENCY_ROUNDS,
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

impl SimConfig {
    /// The simulator's sensor for this configuration.
    pub fn sensing(&self) -> Sensing {
        Sensing {
            noise: self.sensor_noise,
            seed: self.noise_seed,
        }
    }
}

/// Simulates one run of the configured planner; with `trace`, also returns every round. With
/// [`Forecast::Oracle`] the loop is an [`OraclePlanner`], run by the simulator's
/// `run_with_oracle`; with any real predictor a [`RoundPlanner`], which sees only the view.
pub fn run(problem: &DynamicProblem, cfg: &SimConfig, trace: bool) -> (RunReport, Option<Trace>) {
    let n = problem.obstacles.len();
    let sensing = cfg.sensing();
    match RoundPlanner::new(cfg.clone(), n) {
        Ok(mut planner) => ppide_sim::run_with(problem, &sensing, &mut planner, trace),
        Err(ppide::OracleIsNoPredictor) => {
            let mut planner = OraclePlanner::new(cfg.clone(), n);
            ppide_sim::run_with_oracle(problem, &sensing, &mut planner, trace)
        }
    }
}
