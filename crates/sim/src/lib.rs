//! The ppide simulator: plays a run round by round, for any controller.
//!
//! Every round of t0 seconds the harness ([`run_with`]) senses the obstacles for the robot
//! (with seeded noise, [`Sensing`]), hands the [`Controller`] a [`View`] of what the robot
//! knows and senses (its [`Mission`], where it stands, the sensed poses), holds the motion it
//! answers to the contract ([`check_contract`]), executes it, and judges it ([`judge`]) in
//! continuous time against the true obstacles. Nothing a controller is given leads to the
//! obstacles' true motion: a controller meant to know the future (an oracle predictor, the
//! space-time reference) is an [`OracleController`], run by [`run_with_oracle`], and gets an
//! [`Oracle`] beside the view, a type only the harness makes.
//!
//! Main types: [`Controller`], [`View`], [`Decision`], [`TimedPath`] (a robot's timed motion),
//! [`RoundClock`] (where and when each round starts, shared with [`judge_plan`]), and
//! [`bench`](mod@bench) (Table 3's scenes, batch runs and their summary).
//!
//! A controller written against the view alone, outside the crates: it heads for the goal at
//! v0 and stops short of any obstacle it senses within 5 m.
//!
//! ```
//! use ppide_geometry::DVec2;
//! use ppide_scene::Scenario;
//! use ppide_sim::{Controller, Decision, Mission, RunSetup, Sensing, TimedPath, View, run_with};
//!
//! struct Cautious;
//!
//! impl Controller for Cautious {
//!     fn setup(&self, mission: &Mission) -> RunSetup {
//!         RunSetup {
//!             planner: "cautious".into(),
//!             radius: mission.radius,
//!             sensor_noise: Some(0.0),
//!             ..RunSetup::default()
//!         }
//!     }
//!
//!     fn decide(&mut self, view: &View) -> Decision {
//!         let m = view.mission;
//!         let end = view.t + m.round;
//!         let near = view.sensed.iter().flatten().any(|pose| pose.position.distance(view.pos) < 5.0);
//!         let motion = if near {
//!             TimedPath::wait(view.pos, view.t, end)
//!         } else {
//!             let to_goal = m.goal - view.pos;
//!             let step = to_goal.length().min(m.speed * m.round);
//!             let to = view.pos + to_goal.normalize_or_zero() * step;
//!             TimedPath::along(&[view.pos, to], m.speed, view.t, end)
//!         };
//!         Decision::moving(motion)
//!     }
//! }
//!
//! let problem = Scenario::from_json(r#"{
//!   "workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
//!   "obstacles": [{"kind": "segment", "vertices": [[50, 90], [52, 90]],
//!                  "motion": {"type": "linear", "velocity": [0, 1]}}]
//! }"#).unwrap().validate_dynamic().unwrap();
//! let (report, _) = run_with(&problem, &Sensing::EXACT, &mut Cautious, false);
//! assert!(report.result.reached && report.result.collisions == 0);
//! assert_eq!(report.result.travel_time, 30.0);
//! ```
//!
//! Deterministic: the same problem, sensing and controller give the same report; the only
//! fields that may differ are the compute times a controller measures. No IO.

pub mod bench;
mod contract;
mod harness;
pub mod judge;
mod sense;
mod timed;
mod view;

pub use bench::mean;
pub use contract::{MAX_MOTION_SAMPLES, MOVE_SLACK, SPEED_SLACK, check_contract};
pub use harness::{PlanVerdict, RoundClock, judge_plan, run_with, run_with_oracle};
pub use judge::{Collision, SUBSTEP_MOVE};
pub use ppide_trace::{
    RunOutcome, RunReport, RunResult, RunSetup, RunTimings, Safety, Trace, TraceReachable,
    TraceRound, Violation,
};
pub use sense::Sensing;
pub use timed::TimedPath;
pub use view::{Mission, Oracle, Outline, View};

use ppide_geometry::{DVec2, Obstacle};
use ppide_motion::Pose;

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
    /// A space-time plan over the controller's lookahead, `(t, position)` samples (empty when
    /// it has none).
    pub planned: Vec<(f64, DVec2)>,
    /// The prediction sets, per obstacle: for each round of lead, the predicted reference
    /// point and the clearance held beyond radius and margin, m. Empty when it has none; empty
    /// for an absent obstacle.
    pub sets: Vec<Vec<(DVec2, f64)>>,
    /// The reachable sets the committed motion was kept out of (the guarded mode's), at the
    /// round's end; empty in the other modes and for obstacles that never move.
    pub reachable: Vec<ReachableSet>,
}

/// Where an obstacle can be by some time under its declared bound: its shape as sensed,
/// turned about `centre` by up to `turn` either way, grown by `grow` (a drawing of what the
/// guarded mode checks, for the trace).
#[derive(Debug, Clone, PartialEq)]
pub struct ReachableSet {
    /// The obstacle's index.
    pub obstacle: usize,
    /// Its shape where it was sensed.
    pub shape: Obstacle,
    /// The point it may turn about (its sensed reference point).
    pub centre: DVec2,
    /// How far every point of the turned shape may have moved, m.
    pub grow: f64,
    /// How far it may have turned either way, rad.
    pub turn: f64,
}

/// One round's decision.
#[derive(Debug, Clone)]
pub struct Decision {
    /// The robot's motion this round: from the round's start and the robot's position, to the
    /// round's end or the arrival at the goal, never faster than v0 ([`check_contract`]). One
    /// that ends earlier is held still to the round's end by the harness.
    pub motion: TimedPath,
    /// For the trace.
    pub record: RoundRecord,
    /// The controller found no route to the goal this round. The harness then asks whether
    /// the robot can ever arrive, on the truth, and ends the run if it cannot.
    pub no_route: bool,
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
    /// No motion was predicted safe over the controller's horizon.
    pub unsafe_round: bool,
    /// No motion kept out of the reachable sets under the declared bound (`guarded` mode).
    pub unguarded_round: bool,
    /// The static planner's own path failed its exact check this round
    /// (`ppide_search::Plan::self_check_failed`).
    pub self_check_failed: bool,
}

impl Decision {
    /// A decision that is only a motion: nothing to record, no compute time measured.
    pub fn moving(motion: TimedPath) -> Decision {
        Decision {
            motion,
            record: RoundRecord::default(),
            no_route: false,
            plan_micros: 0.0,
            round_micros: 0.0,
            predict_micros: 0.0,
            swept_fallbacks: 0,
            implausible_predictions: 0,
            unsafe_round: false,
            unguarded_round: false,
            self_check_failed: false,
        }
    }
}

/// Decides the robot's motion round by round from what the robot senses. The harness
/// ([`run_with`]) senses for it, asks, executes, judges and records.
pub trait Controller {
    /// What it is, on this mission, for the report: its names and settings, with what does
    /// not apply to it absent (`sensor_noise: None` for a controller that senses nothing).
    fn setup(&self, mission: &Mission) -> RunSetup;
    /// The motion for the round the view describes.
    fn decide(&mut self, view: &View) -> Decision;
}

/// A controller that is meant to know the future: an oracle predictor (an upper bound on what
/// prediction can give) or a reference. Run by [`run_with_oracle`], never by [`run_with`].
pub trait OracleController {
    /// As [`Controller::setup`].
    fn setup(&self, mission: &Mission) -> RunSetup;
    /// The motion for the round the view describes, knowing the obstacles' true motions.
    fn decide(&mut self, view: &View, oracle: &Oracle) -> Decision;
}

/// The median of sorted values (`None` for none).
pub fn median(sorted: &[f64]) -> Option<f64> {
    match sorted.len() {
        0 => None,
        n if n % 2 == 1 => Some(sorted[n / 2]),
        n => Some(0.5 * (sorted[n / 2 - 1] + sorted[n / 2])),
    }
}
