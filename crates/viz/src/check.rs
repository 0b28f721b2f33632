//! A trace checked before it is drawn: every list of the right length, finite numbers, and,
//! when the scenario is given, the scenario it was made from.

use ppide_trace::Trace;
use std::fmt;

/// Why a trace cannot be drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum TraceError {
    /// The trace has no rounds.
    Empty,
    /// A round's data does not match the trace's obstacles.
    Inconsistent(String),
    /// The trace belongs to another scenario.
    OtherScenario(String),
}

impl fmt::Display for TraceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TraceError::Empty => write!(f, "trace: has no rounds"),
            TraceError::Inconsistent(m) => write!(f, "trace: {m}"),
            TraceError::OtherScenario(m) => write!(f, "trace: from another scenario ({m})"),
        }
    }
}

impl std::error::Error for TraceError {}

/// What a trace must agree with to belong to a scenario.
#[derive(Debug, Clone, Copy)]
pub struct TraceScenario<'a> {
    /// Workspace corners.
    pub workspace: [[f64; 2]; 2],
    /// The start.
    pub start: [f64; 2],
    /// The goal.
    pub goal: [f64; 2],
    /// The obstacles' vertices at t = 0.
    pub shapes: &'a [Vec<[f64; 2]>],
}

/// Checks a trace's internal consistency and, given a scenario, that it belongs to it.
pub fn check_trace(trace: &Trace, scenario: Option<TraceScenario<'_>>) -> Result<(), TraceError> {
    if trace.rounds.is_empty() {
        return Err(TraceError::Empty);
    }
    let n = trace.shapes.len();
    if trace.origins.len() != n || trace.segments.len() != n {
        return Err(TraceError::Inconsistent(format!(
            "{n} shapes but {} origins and {} segment flags",
            trace.origins.len(),
            trace.segments.len()
        )));
    }
    for (k, r) in trace.rounds.iter().enumerate() {
        check_round(k, r, n)?;
    }
    if let Some(scenario) = scenario {
        check_same_scenario(trace, scenario)?;
    }
    Ok(())
}

/// Round `k` of a trace with `n` obstacles: every list of the right length, finite numbers.
fn check_round(k: usize, r: &ppide_trace::TraceRound, n: usize) -> Result<(), TraceError> {
    for (field, len) in [
        ("poses", r.poses.len()),
        ("predicted_poses", r.predicted_poses.len()),
        ("obstacles", r.obstacles.len()),
    ] {
        if len != n {
            return Err(TraceError::Inconsistent(format!(
                "rounds[{k}].{field} has {len} entries, expected {n}"
            )));
        }
    }
    if !r.sets.is_empty() && r.sets.len() != n {
        return Err(TraceError::Inconsistent(format!(
            "rounds[{k}].sets has {} entries, expected {n} or none",
            r.sets.len()
        )));
    }
    if r.sets.iter().flatten().any(|s| s[2].is_nan() || s[2] < 0.0) {
        return Err(TraceError::Inconsistent(format!(
            "rounds[{k}].sets has a negative or undefined radius"
        )));
    }
    check_reachable(k, &r.reachable, n)?;
    if r.executed.is_empty() {
        return Err(TraceError::Inconsistent(format!(
            "rounds[{k}].executed is empty"
        )));
    }
    let finite = r
        .robot
        .iter()
        .chain(r.poses.iter().flatten())
        .chain(r.executed.iter().flatten())
        .chain(r.planned.iter().flatten())
        .chain(r.sets.iter().flatten().flatten())
        .all(|v| v.is_finite());
    if !finite {
        return Err(TraceError::Inconsistent(format!(
            "rounds[{k}] has a non-finite number"
        )));
    }
    Ok(())
}

/// Round `k`'s reachable sets: of obstacles that exist, with a shape, finite numbers and
/// growths and turns that are not negative.
fn check_reachable(
    k: usize,
    sets: &[ppide_trace::TraceReachable],
    n: usize,
) -> Result<(), TraceError> {
    for (j, s) in sets.iter().enumerate() {
        let bad = if s.obstacle >= n {
            Some(format!("obstacle {} of {n}", s.obstacle))
        } else if s.vertices.len() < 2 {
            Some("fewer than 2 vertices".to_string())
        } else if !(s.grow >= 0.0 && s.turn >= 0.0) {
            Some("a negative or undefined growth or turn".to_string())
        } else if !s
            .vertices
            .iter()
            .flatten()
            .chain(&s.centre)
            .chain([&s.grow, &s.turn])
            .all(|v| v.is_finite())
        {
            Some("a non-finite number".to_string())
        } else {
            None
        };
        if let Some(why) = bad {
            return Err(TraceError::Inconsistent(format!(
                "rounds[{k}].reachable[{j}] has {why}"
            )));
        }
    }
    Ok(())
}

/// The trace was made from `scenario`: the same workspace, start, goal and shapes.
fn check_same_scenario(trace: &Trace, scenario: TraceScenario<'_>) -> Result<(), TraceError> {
    let TraceScenario {
        workspace: ws,
        start,
        goal,
        shapes,
    } = scenario;
    let n = trace.shapes.len();
    if ws != trace.workspace {
        return Err(TraceError::OtherScenario("its workspace differs".into()));
    }
    if start != trace.start || goal != trace.goal {
        return Err(TraceError::OtherScenario(
            "its start or goal differs".into(),
        ));
    }
    if shapes.len() != n {
        return Err(TraceError::OtherScenario(format!(
            "it has {n} obstacles, the scenario {}",
            shapes.len()
        )));
    }
    if let Some(i) = (0..n).find(|&i| shapes[i] != trace.shapes[i]) {
        return Err(TraceError::OtherScenario(format!(
            "its obstacles[{i}] differs"
        )));
    }
    Ok(())
}
