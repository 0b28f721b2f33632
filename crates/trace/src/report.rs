//! One run's report, in layers: what it was set up as, what happened, and what it cost. The
//! JSON line keeps one flat object (`#[serde(flatten)]`): the layers are for Rust readers.

use crate::{Collision, RunOutcome, Safety, Violation};
use serde::{Deserialize, Serialize};

/// What a run was: who planned, how it foresaw the obstacles, how it kept clear, how big the
/// robot was. Written once: a controller says it of itself, a report and a batch summary
/// carry it. What does not apply to a planner is absent (`None`, printed "n/a" in tables):
/// the space-time reference, which plans once with the true future, has no predictor, no
/// safety mode and no sensing.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSetup {
    /// The method, as tables name it ("ppide", "astar", "spacetime", ...): the loop and the
    /// search inside it together, not the static search's own `Planner::name()`.
    pub planner: String,
    /// The forecast: "oracle" for the true future, else the predictor's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predictor: Option<String>,
    /// The safety mode of a round-by-round loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety: Option<Safety>,
    /// The robot's radius, m (0: the paper's point robot).
    pub radius: f64,
    /// Extra clearance held against obstacles beyond the judge's rules, m.
    pub margin: f64,
    /// Standard deviation of the noise on sensed positions, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_noise: Option<f64>,
}

impl RunSetup {
    /// Whether the planner decides round by round (it has a safety mode): only then do the
    /// per-round figures (unsafe rounds, per-round compute) apply.
    pub fn plays_rounds(&self) -> bool {
        self.safety.is_some()
    }
}

/// What happened in a run, as the judge saw it on the motion executed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunResult {
    /// Whether the robot reached the goal within the time limit (`outcome` is `reached`).
    pub reached: bool,
    /// How the run ended.
    pub outcome: RunOutcome,
    /// The controller's broken contract, when `outcome` is `contract_violation`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub violation: Option<Violation>,
    /// How many (round, obstacle) pairs had a collision.
    pub collisions: usize,
    /// Collisions while moving.
    pub collisions_moving: usize,
    /// Collisions while standing still.
    pub collisions_waiting: usize,
    /// The smallest true distance between the robot's boundary and any obstacle over the run,
    /// m: negative when it penetrated a polygon (by about that much), and minus the radius when
    /// its centre touched or crossed a segment; `None` when no obstacle was ever there.
    pub min_clearance: Option<f64>,
    /// Rounds played.
    pub rounds: usize,
    /// Rounds the robot stood still for the whole round.
    pub waits: usize,
    /// Rounds whose motion ended before the round did, short of the goal: the harness held
    /// the robot still for the rest of the round and judged that too. Absent when none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub held_rounds: usize,
    /// Rounds whose committed motion (the `guarded` mode's) found no way out of the obstacles'
    /// reachable sets under the declared bound, so the best prediction-safe motion ran
    /// unguarded. Absent when none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub unguarded_rounds: usize,
    /// (round, obstacle) pairs in which the obstacle moved faster than the scenario's declared
    /// `obstacle_speed_bound` (or turned faster than its `obstacle_spin_bound`): a broken
    /// assumption, not a planner failure, but the guarded mode's guarantee does not hold there.
    /// Absent when none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub bound_violations: usize,
    /// Rounds in which no candidate motion was predicted safe over the horizon (timed mode),
    /// so the one with the longest predicted time to contact ran.
    pub unsafe_rounds: usize,
    /// (round, obstacle) pairs planned against a smaller region than the full swept one,
    /// because that region held the robot or the goal.
    pub swept_fallbacks: usize,
    /// (round, obstacle) pairs whose prediction implied an impossible speed and was replaced
    /// by constant velocity (timed mode).
    pub implausible_predictions: usize,
    /// Simulated seconds until the goal (or the time limit), waiting included.
    pub travel_time: f64,
    /// Metres travelled.
    pub length: f64,
    /// length / |pq|: the paper's R, for a run that reached the goal (`None` otherwise: the
    /// length of a run that stopped short is not a path's).
    pub ratio: Option<f64>,
    /// R* of the exact optimum on the t = 0 snapshot (None if it has no path).
    pub optimum_ratio: Option<f64>,
    /// Rounds whose static plan failed the planner's own exact check, so that the exact
    /// optimum was used instead (`ppide_search::Plan::self_check_failed`): a planner bug,
    /// counted apart from its legitimate fallbacks; it should stay 0.
    pub self_check_failures: usize,
    /// The collisions, in order.
    pub collision_list: Vec<Collision>,
}

/// What a run cost in compute: measured, so it differs between two runs of the same scene
/// (the only fields that may).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunTimings {
    /// Planning compute time over all rounds, µs.
    pub plan_micros: f64,
    /// Median planning compute time per round, µs (`None` when no round was played, or when
    /// the planner does not plan round by round).
    pub plan_micros_median: Option<f64>,
    /// Median compute time per round of planning plus choosing the motion (the safety check),
    /// µs (`None` as for `plan_micros_median`).
    pub round_micros_median: Option<f64>,
    /// The slowest round's planning plus choosing the motion, µs (`None` as for
    /// `plan_micros_median`; records made before this field existed read as `None`).
    #[serde(default)]
    pub round_micros_max: Option<f64>,
    /// The 99th percentile of the rounds' planning plus choosing the motion (nearest rank), µs
    /// (`None` as `round_micros_max`): what a controller's period must fit but for one round
    /// in a hundred.
    #[serde(default)]
    pub round_micros_p99: Option<f64>,
    /// Prediction compute time over all rounds, µs.
    pub predict_micros: f64,
}

/// What one run did: its setup, its result and its timings, one flat JSON object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunReport {
    /// What the run was.
    #[serde(flatten)]
    pub setup: RunSetup,
    /// What happened.
    #[serde(flatten)]
    pub result: RunResult,
    /// What it cost.
    #[serde(flatten)]
    pub timings: RunTimings,
}

/// Whether a count is zero (a field absent from the JSON line when it is).
fn is_zero(n: &usize) -> bool {
    *n == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report() -> RunReport {
        RunReport {
            setup: RunSetup {
                planner: "ppide".into(),
                predictor: Some("ar".into()),
                safety: Some(Safety::Receding),
                radius: 0.5,
                margin: 0.1,
                sensor_noise: Some(0.0),
            },
            result: RunResult {
                reached: true,
                outcome: RunOutcome::Reached,
                violation: None,
                collisions: 1,
                collisions_moving: 1,
                collisions_waiting: 0,
                min_clearance: Some(-0.25),
                rounds: 40,
                waits: 2,
                held_rounds: 0,
                unguarded_rounds: 0,
                bound_violations: 0,
                unsafe_rounds: 0,
                swept_fallbacks: 3,
                implausible_predictions: 0,
                travel_time: 20.0,
                length: 57.5,
                ratio: Some(1.05),
                optimum_ratio: Some(1.01),
                self_check_failures: 0,
                collision_list: vec![Collision {
                    time: 3.5,
                    obstacle: 4,
                    moving: true,
                }],
            },
            timings: RunTimings {
                plan_micros: 1000.0,
                plan_micros_median: Some(20.0),
                round_micros_median: Some(30.0),
                round_micros_max: Some(90.0),
                round_micros_p99: Some(85.0),
                predict_micros: 10.0,
            },
        }
    }

    #[test]
    fn a_report_is_one_flat_json_object_and_reads_back_the_same() {
        let r = report();
        let json = serde_json::to_string(&r).unwrap();
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let o = v.as_object().unwrap();
        for key in [
            "planner",
            "safety",
            "reached",
            "collision_list",
            "plan_micros",
        ] {
            assert!(o.contains_key(key), "{key} in {json}");
        }
        assert!(
            o.values()
                .all(|x| !x.is_object() || x.get("kind").is_some())
        );
        assert_eq!(serde_json::from_str::<RunReport>(&json).unwrap(), r);
    }

    #[test]
    fn an_unknown_field_in_a_report_is_refused() {
        let json = serde_json::to_string(&report()).unwrap();
        let extra = json.replacen('{', r#"{"speedup":2.0,"#, 1);
        assert!(serde_json::from_str::<RunReport>(&extra).is_err());
        let missing = json.replacen(r#""waits":2,"#, "", 1);
        assert!(serde_json::from_str::<RunReport>(&missing).is_err());
    }

    #[test]
    fn what_does_not_apply_is_absent_from_the_line() {
        let mut r = report();
        r.setup.predictor = None;
        r.setup.safety = None;
        r.setup.sensor_noise = None;
        let json = serde_json::to_string(&r).unwrap();
        for key in ["predictor", "safety", "sensor_noise"] {
            assert!(!json.contains(&format!("\"{key}\"")), "{json}");
        }
        assert_eq!(serde_json::from_str::<RunReport>(&json).unwrap(), r);
        assert!(!r.setup.plays_rounds());
    }
}
