//! The limits every validated scenario keeps, so that every piece of work on it is bounded.
//! docs/scenario.md ("Limits") explains each one and the bounds on time and memory they give.

use crate::model::ScenarioError;
use serde_json::Value;

/// The largest magnitude of any number in a scenario. Coordinates, distances and their
/// squares then stay far from overflow (a squared distance is at most about 1e19), so lengths
/// and ratios are always finite numbers.
pub const MAX_MAGNITUDE: f64 = 1e9;

/// The smallest magnitude of a non-zero number in a scenario. The exact predicates
/// (Shewchuk's orient2d) are exact only while no product underflows; with every coordinate 0 or
/// at least this large, coordinate differences are 0 or above about 1e-116 and their products
/// stay far above the smallest normal double (about 2.2e-308), also after rigid motion.
pub const MIN_MAGNITUDE: f64 = 1e-100;

/// The most vertices (polygon and segment vertices, plus waypoints) a scenario may have.
/// Polygon validation is O(n²) in a polygon's vertices and the exact optimum is superlinear in
/// all of them, so this bounds the work of validating and planning one scenario.
pub const MAX_VERTICES: usize = 10_000;

/// The most trajectory samples a scenario may have, in all. A pose on a sampled trajectory is
/// found by binary search, so samples cost little; this bounds memory (a recording of a few
/// hundred people over minutes has tens of thousands).
pub const MAX_SAMPLES: usize = 200_000;

/// The most rounds a dynamic run may take: `time_limit / round` is at most this.
pub const MAX_ROUNDS: f64 = 10_000.0;

/// The farthest any obstacle point, or the robot, may move in one round, metres. The collision
/// judge cuts a round into sub-steps of at most 2 cm of obstacle motion, so this bounds its
/// sub-steps to 10 000 per obstacle and round; it also bounds the rotation the swept regions
/// sample.
pub const MAX_MOVE_PER_ROUND: f64 = 200.0;

/// The largest `obstacle_speed_bound` a scenario may declare, m/s: the fastest a scenario's
/// obstacles may move in a round of a second ([`MAX_MOVE_PER_ROUND`]).
pub const MAX_BOUND: f64 = MAX_MOVE_PER_ROUND;

/// The largest `obstacle_spin_bound` a scenario may declare, rad/s: one turn a round of a
/// tenth of a second is more than any rigid obstacle the loop is meant for.
pub const MAX_SPIN_BOUND: f64 = 100.0;

/// Checks that every number in `value` (a scenario as JSON) is 0 or within
/// [`MIN_MAGNITUDE`, `MAX_MAGNITUDE`], naming the first that is not by its field path.
pub(crate) fn check_numbers(value: &Value) -> Result<(), ScenarioError> {
    let mut path = String::new();
    walk(value, &mut path)
}

fn walk(value: &Value, path: &mut String) -> Result<(), ScenarioError> {
    match value {
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::INFINITY);
            if x != 0.0 && !(MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&x.abs()) {
                return Err(ScenarioError::Field {
                    path: path.clone(),
                    message: format!(
                        "{x:e} is out of range (every number must be 0 or between \
                         {MIN_MAGNITUDE:e} and {MAX_MAGNITUDE:e} in magnitude)"
                    ),
                });
            }
            Ok(())
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                walk(item, path)?;
                path.truncate(len);
            }
            Ok(())
        }
        Value::Object(fields) => {
            for (key, item) in fields {
                let len = path.len();
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
                walk(item, path)?;
                path.truncate(len);
            }
            Ok(())
        }
        Value::Null | Value::Bool(_) | Value::String(_) => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_out_of_range_are_named_by_path() {
        let v: Value =
            serde_json::from_str(r#"{"a": [0, 1e-5, {"b": [2, -1e300]}], "c": 1e-200}"#).unwrap();
        let e = check_numbers(&v).unwrap_err().to_string();
        assert!(e.starts_with("a[2].b[1]: -1e300 is out of range"), "{e}");
        let v: Value = serde_json::from_str(r#"{"c": 1e-200}"#).unwrap();
        assert!(
            check_numbers(&v)
                .unwrap_err()
                .to_string()
                .starts_with("c: 1e-200")
        );
        let v: Value = serde_json::from_str(r#"{"c": [0, -0.0, 1e9, -1e-100]}"#).unwrap();
        assert!(check_numbers(&v).is_ok());
    }
}
