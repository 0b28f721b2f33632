//! What is wrong with a scenario, naming the field or index.

use ppide_geometry::ShapeError;

use std::fmt;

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
    /// A motion, robot or timing field is missing, irrelevant or out of range.
    Field {
        /// The field path, such as `obstacles[2].motion.velocity`.
        path: String,
        /// What is wrong.
        message: String,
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
            ScenarioError::Field { path, message } => write!(f, "{path}: {message}"),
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
