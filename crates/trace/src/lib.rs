//! The records of a ppide run, as plain data: what the round loop produces and what the
//! pictures draw, so that neither depends on the other.
//!
//! - [`RunReport`]: one run in three layers, the JSON line `ppide simulate` prints: its
//!   [`RunSetup`] (planner, predictor, safety mode, radius, margin, noise: written once, also
//!   what a controller says of itself and what a batch summary repeats), its [`RunResult`]
//!   (reached, collisions, clearance, travel time, R) and its [`RunTimings`] (compute times).
//! - [`Trace`] and [`TraceRound`]: every round (true and predicted obstacle poses, the regions
//!   planned against, the plan, and the robot's timed motion as executed), the input of the
//!   replay.
//! - [`Safety`]: the safety modes by name, with one `Display`/`FromStr` pair used by the CLI,
//!   the JSON and the reports alike.
//!
//! ```
//! use ppide_trace::Safety;
//!
//! let s: Safety = "timed".parse().unwrap();
//! assert_eq!(s, Safety::Timed);
//! assert_eq!(s.to_string(), "timed");
//! assert!("careful".parse::<Safety>().is_err());
//! ```
//!
//! Depends on serde only; no geometry, no IO.

mod report;

pub use report::{RunReport, RunResult, RunSetup, RunTimings};

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// How the loop keeps the robot clear of moving obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Safety {
    /// Plan against the obstacles' predicted poses at the end of the round and follow the plan
    /// (the paper).
    Snapshot,
    /// Plan against the regions the obstacles are predicted to sweep over two rounds and
    /// follow the plan.
    Swept,
    /// Plan as `swept`, then choose each round's motion among timed candidates checked against
    /// every obstacle's predicted trajectory at every instant of the horizon.
    Timed,
    /// Plan the next seconds in space-time (safe-interval search among the predicted obstacles,
    /// guided by the static route beyond), check that trajectory as `timed` checks its
    /// candidates, and fall back to them when it fails (the default).
    Receding,
    /// As `receding`, and the round's committed motion must also stay out of every obstacle's
    /// reachable set under the scenario's declared speed bound, and end where a contingency
    /// stays out of them for the next rounds (docs/dynamic.md, "The guarded mode"). Without a
    /// declared bound it is `receding`.
    Guarded,
}

impl Safety {
    /// Every mode, in a fixed order.
    pub const ALL: [Safety; 5] = [
        Safety::Snapshot,
        Safety::Swept,
        Safety::Timed,
        Safety::Receding,
        Safety::Guarded,
    ];

    /// The mode's name.
    pub fn name(self) -> &'static str {
        match self {
            Safety::Snapshot => "snapshot",
            Safety::Swept => "swept",
            Safety::Timed => "timed",
            Safety::Receding => "receding",
            Safety::Guarded => "guarded",
        }
    }

    /// Whether the mode checks motions against the predicted trajectories in time (`timed`
    /// and `receding`), rather than following the plan (the paper's modes).
    pub fn checks_in_time(self) -> bool {
        matches!(self, Safety::Timed | Safety::Receding | Safety::Guarded)
    }

    /// Whether the mode plans the next seconds in space-time (`receding` and `guarded`).
    pub fn plans_ahead(self) -> bool {
        matches!(self, Safety::Receding | Safety::Guarded)
    }
}

impl fmt::Display for Safety {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a safety mode.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownSafety(pub String);

impl fmt::Display for UnknownSafety {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown safety mode `{}`; one of snapshot, swept, timed, receding, guarded",
            self.0
        )
    }
}

impl std::error::Error for UnknownSafety {}

impl FromStr for Safety {
    type Err = UnknownSafety;
    fn from_str(s: &str) -> Result<Safety, UnknownSafety> {
        Safety::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownSafety(s.to_string()))
    }
}

/// One collision: the robot came closer to obstacle `obstacle` than its radius (a point robot:
/// entered a polygon or crossed a segment) during one round.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Collision {
    /// When it was first found (to within the judge's sub-step), seconds.
    pub time: f64,
    /// The obstacle's index.
    pub obstacle: usize,
    /// Whether the robot was moving (false: it stood still).
    pub moving: bool,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunOutcome {
    /// The robot reached the goal within the time limit.
    Reached,
    /// The controller found no path, and nothing could change before the time limit (every
    /// obstacle static, none appearing or disappearing): the run stopped early.
    NoPath,
    /// The time limit passed before the robot arrived.
    TimeLimit,
    /// The controller broke the harness's contract (see [`Violation`]); its motion was not
    /// executed and the run stopped there.
    ContractViolation,
}

impl RunOutcome {
    /// Every outcome, in a fixed order.
    pub const ALL: [RunOutcome; 4] = [
        RunOutcome::Reached,
        RunOutcome::NoPath,
        RunOutcome::TimeLimit,
        RunOutcome::ContractViolation,
    ];

    /// The outcome's name, as in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            RunOutcome::Reached => "reached",
            RunOutcome::NoPath => "no_path",
            RunOutcome::TimeLimit => "time_limit",
            RunOutcome::ContractViolation => "contract_violation",
        }
    }
}

impl fmt::Display for RunOutcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How a controller's motion for a round broke the harness's contract: it must start where and
/// when the round does, at finite times and positions inside the workspace, with times that
/// never decrease, at a speed never above v0 (so no jump in zero time), and end by the round's
/// end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Violation {
    /// The first sample is not the round's start time and the robot's position.
    StartsElsewhere {
        /// The round (0-based).
        round: usize,
    },
    /// A sample's time or position is not finite.
    NotFinite {
        /// The round (0-based).
        round: usize,
        /// The sample's index.
        sample: usize,
    },
    /// A sample lies outside the workspace.
    LeavesWorkspace {
        /// The round (0-based).
        round: usize,
        /// The sample's index.
        sample: usize,
    },
    /// A sample's time is earlier than the one before it.
    TimeRunsBackwards {
        /// The round (0-based).
        round: usize,
        /// The sample's index.
        sample: usize,
    },
    /// The robot moves between two samples at the same time: a jump in zero time.
    Teleport {
        /// The round (0-based).
        round: usize,
        /// The index of the sample it jumps to.
        sample: usize,
    },
    /// The robot moves faster than v0 into this sample.
    TooFast {
        /// The round (0-based).
        round: usize,
        /// The sample's index.
        sample: usize,
        /// The speed, m/s.
        speed: f64,
        /// v0, m/s.
        limit: f64,
    },
    /// The motion ends after the round does.
    EndsAfterRound {
        /// The round (0-based).
        round: usize,
    },
    /// The motion has fewer than two samples: it does not say where the robot is at the
    /// round's end.
    TooFewSamples {
        /// The round (0-based).
        round: usize,
    },
    /// The motion has more samples than the harness judges in a round
    /// (`ppide_sim::MAX_MOTION_SAMPLES`).
    TooManySamples {
        /// The round (0-based).
        round: usize,
        /// How many it has.
        samples: usize,
    },
    /// The moves' excess over v0, each within the rounding slack, adds up past it by this
    /// sample: the slack chained into a jump.
    SlackChained {
        /// The round (0-based).
        round: usize,
        /// The sample's index.
        sample: usize,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Violation::StartsElsewhere { round } => write!(
                f,
                "round {round}: the motion does not start at the round's start and the robot's position"
            ),
            Violation::NotFinite { round, sample } => {
                write!(f, "round {round}: sample {sample} is not finite")
            }
            Violation::LeavesWorkspace { round, sample } => {
                write!(f, "round {round}: sample {sample} is outside the workspace")
            }
            Violation::TimeRunsBackwards { round, sample } => write!(
                f,
                "round {round}: sample {sample} is earlier than the one before it"
            ),
            Violation::Teleport { round, sample } => write!(
                f,
                "round {round}: the robot jumps to sample {sample} in zero time"
            ),
            Violation::TooFast {
                round,
                sample,
                speed,
                limit,
            } => write!(
                f,
                "round {round}: the robot moves at {speed} m/s into sample {sample}, above v0 = {limit} m/s"
            ),
            Violation::EndsAfterRound { round } => {
                write!(f, "round {round}: the motion ends after the round")
            }
            Violation::TooFewSamples { round } => {
                write!(f, "round {round}: the motion has fewer than two samples")
            }
            Violation::TooManySamples { round, samples } => write!(
                f,
                "round {round}: the motion has {samples} samples, more than the harness judges"
            ),
            Violation::SlackChained { round, sample } => write!(
                f,
                "round {round}: by sample {sample} the moves exceed v0 by more than the rounding slack"
            ),
        }
    }
}

/// One round of a trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TraceRound {
    /// Round start time, s.
    pub t: f64,
    /// Robot position at the start of the round.
    pub robot: [f64; 2],
    /// True obstacle poses at the start of the round: reference point x, y and heading.
    pub poses: Vec<[f64; 3]>,
    /// Predicted poses at the end of the round (`None` for an obstacle that is absent, which
    /// has no prediction).
    pub predicted_poses: Vec<Option<[f64; 3]>>,
    /// True obstacle vertices at the start of the round.
    pub obstacles: Vec<Vec<[f64; 2]>>,
    /// Predicted obstacle vertices at the end of the round (empty for an absent obstacle).
    pub predicted: Vec<Vec<[f64; 2]>>,
    /// The regions the planner planned against (swept and grown by the clearance), when they
    /// differ from `predicted`; any number of polygons or segments.
    pub regions: Option<Vec<Vec<[f64; 2]>>>,
    /// The path planned this round (empty when there was none).
    pub path: Vec<[f64; 2]>,
    /// The receding mode's trajectory planned over its lookahead: `[t, x, y]` samples, linear
    /// between (absent in the other modes, and when the round fell back to the timed choice).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub planned: Vec<[f64; 3]>,
    /// The receding mode's prediction sets, per obstacle (empty for an absent one): for each
    /// round of lead, `[x, y, r]`, the predicted reference point and the clearance held there
    /// beyond the robot's radius and the margin, m (absent in the other modes).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sets: Vec<Vec<[f64; 3]>>,
    /// The guarded mode's reachable sets at the round's end, which the committed motion was
    /// kept out of (absent in the other modes; obstacles that never move have none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reachable: Vec<TraceReachable>,
    /// The robot's motion in this round as executed: `[t, x, y]` samples, linear between, from
    /// the round's start to its end (or to the arrival). This is what the judge checks.
    pub executed: Vec<[f64; 3]>,
    /// Whether the robot stood still for the whole round.
    pub waited: bool,
    /// Collisions found this round.
    pub collisions: Vec<Collision>,
    /// Obstacles that do not exist at the round's start (a recorded pedestrian before it
    /// enters or after it leaves); their poses are not drawn.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub absent: Vec<usize>,
}

/// One obstacle's reachable set in a [`TraceRound`]: its sensed shape turned about `centre` by
/// up to `turn` radians either way, grown by `grow` metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TraceReachable {
    /// The obstacle's index.
    pub obstacle: usize,
    /// Its vertices as sensed (2 for a segment).
    pub vertices: Vec<[f64; 2]>,
    /// The point it may turn about.
    pub centre: [f64; 2],
    /// How far every point of the turned shape may have moved, m.
    pub grow: f64,
    /// How far it may have turned either way, rad.
    pub turn: f64,
}

/// A whole run, round by round.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trace {
    /// Workspace corners.
    pub workspace: [[f64; 2]; 2],
    /// Start and goal.
    pub start: [f64; 2],
    /// The goal.
    pub goal: [f64; 2],
    /// The run's setup (its planner, predictor, safety mode, the robot's radius, ...), the
    /// same as its report's.
    #[serde(flatten)]
    pub setup: RunSetup,
    /// Which obstacles are segments (drawn as lines) rather than polygons.
    pub segments: Vec<bool>,
    /// Each obstacle's vertices at t = 0.
    pub shapes: Vec<Vec<[f64; 2]>>,
    /// Each obstacle's reference point at t = 0 (poses move it from there).
    pub origins: Vec<[f64; 2]>,
    /// The round length, s.
    pub round: f64,
    /// The rounds.
    pub rounds: Vec<TraceRound>,
    /// The robot's position at the end.
    pub end: [f64; 2],
    /// The simulated time at the end.
    pub end_time: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcome_names_round_trip_through_json() {
        for o in RunOutcome::ALL {
            let json = serde_json::to_string(&o).unwrap();
            assert_eq!(json, format!("\"{o}\""));
            assert_eq!(serde_json::from_str::<RunOutcome>(&json).unwrap(), o);
        }
        let v = Violation::TooFast {
            round: 2,
            sample: 1,
            speed: 4.0,
            limit: 3.0,
        };
        let json = serde_json::to_string(&v).unwrap();
        assert_eq!(
            json,
            r#"{"kind":"too_fast","round":2,"sample":1,"speed":4.0,"limit":3.0}"#
        );
        assert_eq!(serde_json::from_str::<Violation>(&json).unwrap(), v);
    }

    #[test]
    fn safety_names_round_trip_through_json_and_strings() {
        for s in Safety::ALL {
            let json = serde_json::to_string(&s).unwrap();
            assert_eq!(json, format!("\"{s}\""));
            assert_eq!(serde_json::from_str::<Safety>(&json).unwrap(), s);
            assert_eq!(s.name().parse::<Safety>().unwrap(), s);
        }
    }
}
