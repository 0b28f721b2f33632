//! The ppide scenario file: the JSON contract between users and planners.
//!
//! [`Scenario`] is the file as written: a workspace rectangle, a start, a goal and a list of
//! [`ObstacleSpec`]s (segments and polygons). [`Scenario::from_json`] parses it, refusing unknown
//! fields and naming the field path of any error; [`Scenario::validate`] turns it into a
//! [`Problem`] (a `ppide_geometry::World` plus start and goal) or a [`ScenarioError`] that names
//! the offending field or obstacle index. [`generate`] makes seeded random scenarios; [`convex_field`], [`corridor`] and
//! [`star`] make the other scene families of the performance comparison.
//!
//! ```
//! use ppide_scene::Scenario;
//!
//! let json = r#"{
//!   "workspace": {"min": [0.0, 0.0], "max": [100.0, 100.0]},
//!   "start": [5.0, 50.0], "goal": [95.0, 50.0],
//!   "obstacles": [{"kind": "segment", "vertices": [[40.0, 20.0], [40.0, 60.0]]}]
//! }"#;
//! let problem = Scenario::from_json(json).unwrap().validate().unwrap();
//! assert!(!problem.world.reach(problem.start, problem.goal));
//!
//! let bad = json.replace("\"goal\"", "\"gaol\"");
//! let err = Scenario::from_json(&bad).unwrap_err();
//! assert!(err.to_string().starts_with("gaol: unknown field"), "{err}");
//! ```
//!
//! Dependencies: serde and serde_json are Rust's standard JSON stack; serde_path_to_error adds
//! the field path (`obstacles[3].vertices[1]`) to parse errors, which serde_json alone reports
//! only as line and column; rand and rand_chacha give a seeded generator whose stream is fixed
//! by its algorithm (ChaCha8), so the same seed gives the same scenario on every platform and
//! version. This crate does no IO: callers hand it strings.

mod disc;
mod families;
mod generate;
pub mod limits;
mod model;
#[cfg(feature = "proptest")]
pub mod strategy;

pub use disc::{DISC_SIDES, disc_polygon};
pub use families::{convex_field, corridor};
pub use generate::{
    DEFAULT_MAX_OBSTACLE_SPEED, DEFAULT_SIZE, GenError, GenParams, MAX_GEN_SPEED, MIN_GEN_SIZE,
    generate, generate_polygons, star,
};
pub use model::{
    AcceleratedSpec, CircularSpec, DEFAULT_ROUND, DEFAULT_SPEED, DEFAULT_TIME_LIMIT,
    DynamicProblem, LinearSpec, MOTION_TYPES, MotionSpec, ObstacleSpec, Problem, RobotSpec,
    Scenario, ScenarioError, ShapeKind, StaticSpec, TrajectorySpec, UnknownKind, WaypointsSpec,
    WorkspaceSpec,
};
