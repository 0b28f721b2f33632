//! The scenario file model, its parsing and its validation.

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, ShapeError, Workspace, World};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The workspace rectangle as written in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceSpec {
    /// Lower-left corner.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
}

/// The kind of an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// A line segment (the paper's set L): exactly two vertices.
    Segment,
    /// A simple polygon (the paper's set S): three or more vertices.
    Polygon,
}

/// One obstacle as written in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Segment or polygon.
    pub kind: Kind,
    /// The vertices, in order (either orientation for polygons).
    pub vertices: Vec<[f64; 2]>,
}

/// A scenario file, exactly as written; validation never rewrites it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The bounded workspace.
    pub workspace: WorkspaceSpec,
    /// Where the robot starts.
    pub start: [f64; 2],
    /// Where it must go.
    pub goal: [f64; 2],
    /// The obstacles.
    pub obstacles: Vec<ObstacleSpec>,
}

/// A validated scenario: what planners take.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The workspace and obstacles.
    pub world: World,
    /// The start p.
    pub start: DVec2,
    /// The goal q.
    pub goal: DVec2,
}

/// Why a scenario was refused. `Display` gives one line starting with the field path.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioError {
    /// The JSON is malformed, has an unknown field, or a value of the wrong type.
    Parse {
        /// The field path where parsing failed (empty at the top level).
        path: String,
        /// serde_json's message.
        message: String,
    },
    /// The workspace rectangle is empty or not finite.
    Workspace(ShapeError),
    /// Obstacle `index` is malformed.
    Obstacle {
        /// Index into `obstacles`.
        index: usize,
        /// What is wrong.
        error: ShapeError,
    },
    /// A segment obstacle without exactly two vertices.
    SegmentArity {
        /// Index into `obstacles`.
        index: usize,
        /// How many vertices it has.
        got: usize,
    },
    /// The start or goal is not a finite point.
    NonFinite {
        /// "start" or "goal".
        field: &'static str,
    },
    /// The start or goal lies outside the workspace.
    OutsideWorkspace {
        /// "start" or "goal".
        field: &'static str,
    },
    /// The start or goal lies strictly inside an obstacle.
    InsideObstacle {
        /// "start" or "goal".
        field: &'static str,
        /// Index of the obstacle holding it.
        index: usize,
    },
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScenarioError::Parse { path, message } if path.is_empty() || path == "." => {
                write!(f, "{message}")
            }
            ScenarioError::Parse { path, message } => write!(f, "{path}: {message}"),
            ScenarioError::Workspace(e) => write!(f, "workspace: {e}"),
            ScenarioError::Obstacle { index, error } => write!(f, "obstacles[{index}]: {error}"),
            ScenarioError::SegmentArity { index, got } => write!(
                f,
                "obstacles[{index}]: a segment has exactly 2 vertices, got {got}"
            ),
            ScenarioError::NonFinite { field } => write!(f, "{field}: not a finite point"),
            ScenarioError::OutsideWorkspace { field } => {
                write!(f, "{field}: outside the workspace")
            }
            ScenarioError::InsideObstacle { field, index } => {
                write!(f, "{field}: inside obstacles[{index}]")
            }
        }
    }
}

impl std::error::Error for ScenarioError {}

fn v(p: [f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

impl Scenario {
    /// Parses a scenario, refusing unknown fields; errors carry the field path.
    pub fn from_json(text: &str) -> Result<Scenario, ScenarioError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| ScenarioError::Parse {
            path: e.path().to_string(),
            message: e.inner().to_string(),
        })
    }

    /// The scenario as pretty-printed JSON (deterministic: same scenario, same bytes).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Builds the obstacles in file order.
    pub fn build_obstacles(&self) -> Result<Vec<Obstacle>, ScenarioError> {
        self.obstacles
            .iter()
            .enumerate()
            .map(|(index, o)| o.build().map_err(|e| e.at(index)))
            .collect()
    }

    /// Validates everything and builds the planning problem.
    pub fn validate(&self) -> Result<Problem, ScenarioError> {
        let ws = Workspace::new(v(self.workspace.min), v(self.workspace.max))
            .map_err(ScenarioError::Workspace)?;
        let world = World::new(ws, self.build_obstacles()?);
        let start = check_point(&world, "start", self.start)?;
        let goal = check_point(&world, "goal", self.goal)?;
        Ok(Problem { world, start, goal })
    }
}

/// An obstacle error before its index is known.
#[derive(Debug)]
pub(crate) enum SpecError {
    Shape(ShapeError),
    Arity(usize),
}

impl SpecError {
    fn at(self, index: usize) -> ScenarioError {
        match self {
            SpecError::Shape(error) => ScenarioError::Obstacle { index, error },
            SpecError::Arity(got) => ScenarioError::SegmentArity { index, got },
        }
    }
}

impl ObstacleSpec {
    pub(crate) fn build(&self) -> Result<Obstacle, SpecError> {
        let pts: Vec<DVec2> = self.vertices.iter().copied().map(v).collect();
        match self.kind {
            Kind::Segment => {
                if pts.len() != 2 {
                    return Err(SpecError::Arity(pts.len()));
                }
                Segment::new(pts[0], pts[1])
                    .map(Obstacle::Linear)
                    .map_err(SpecError::Shape)
            }
            Kind::Polygon => Polygon::new(pts)
                .map(Obstacle::Planar)
                .map_err(SpecError::Shape),
        }
    }
}

fn check_point(world: &World, field: &'static str, p: [f64; 2]) -> Result<DVec2, ScenarioError> {
    let x = v(p);
    if !x.is_finite() {
        return Err(ScenarioError::NonFinite { field });
    }
    if !world.workspace().contains(x) {
        return Err(ScenarioError::OutsideWorkspace { field });
    }
    if let Some(index) = world.obstacle_containing(x) {
        return Err(ScenarioError::InsideObstacle { field, index });
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"{"workspace": {"min": [0, 0], "max": [10, 10]},
        "start": [1, 5], "goal": [9, 5], "obstacles": [
        {"kind": "polygon", "vertices": [[4, 4], [6, 4], [6, 6], [4, 6]]}]}"#;

    fn err(text: &str) -> String {
        match Scenario::from_json(text).and_then(|s| s.validate().map(|_| ())) {
            Ok(()) => "ok".into(),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn unknown_field_names_its_path() {
        let e = err(&BASE.replace(r#""kind": "polygon""#, r#""kind": "polygon", "colour": 1"#));
        assert!(
            e.starts_with("obstacles[0].colour: unknown field `colour`"),
            "{e}"
        );
    }

    #[test]
    fn wrong_kind_names_its_path() {
        let e = err(&BASE.replace("polygon", "circle"));
        assert!(
            e.starts_with("obstacles[0].kind: unknown variant `circle`"),
            "{e}"
        );
    }

    #[test]
    fn malformed_json_is_a_parse_error() {
        assert!(err("{\"workspace\": ").contains("EOF"));
    }

    #[test]
    fn overflowing_number_is_refused() {
        let e = err(&BASE.replace("[1, 5]", "[1e999, 5]"));
        assert!(e.starts_with("start"), "{e}");
    }

    #[test]
    fn start_inside_an_obstacle_names_it() {
        assert_eq!(
            err(&BASE.replace("[1, 5]", "[5, 5]")),
            "start: inside obstacles[0]"
        );
    }

    #[test]
    fn start_on_an_obstacle_boundary_is_allowed() {
        assert_eq!(err(&BASE.replace("[1, 5]", "[4, 5]")), "ok");
    }

    #[test]
    fn goal_outside_the_workspace() {
        assert_eq!(
            err(&BASE.replace("[9, 5]", "[19, 5]")),
            "goal: outside the workspace"
        );
    }

    #[test]
    fn self_intersecting_polygon_names_index_and_edges() {
        let e = err(&BASE.replace(
            "[[4, 4], [6, 4], [6, 6], [4, 6]]",
            "[[4, 4], [6, 6], [6, 4], [4, 6]]",
        ));
        assert_eq!(e, "obstacles[0]: polygon edges 0 and 2 cross");
    }

    #[test]
    fn zero_length_segment_and_wrong_arity() {
        let s = BASE.replace(
            r#"{"kind": "polygon""#,
            r#"{"kind": "segment", "vertices": [[1, 1], [1, 1]]}, {"kind": "polygon""#,
        );
        assert_eq!(err(&s), "obstacles[0]: segment has zero length");
        let s = BASE.replace(r#""kind": "polygon""#, r#""kind": "segment""#);
        assert_eq!(
            err(&s),
            "obstacles[0]: a segment has exactly 2 vertices, got 4"
        );
    }

    #[test]
    fn empty_workspace_is_refused() {
        assert!(err(&BASE.replace("[10, 10]", "[0, 10]")).starts_with("workspace:"));
    }

    #[test]
    fn json_round_trip_keeps_the_file() {
        let s = Scenario::from_json(BASE).unwrap();
        assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
    }
}
