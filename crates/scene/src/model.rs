//! The scenario file model, its parsing and its validation.

use crate::limits::{MAX_MOVE_PER_ROUND, MAX_ROUNDS, MAX_SAMPLES, MAX_VERTICES, check_numbers};
use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, ShapeError, Workspace, World};
use ppide_motion::{Motion, MovingObstacle, Track, TrackError, Trajectory};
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

impl Kind {
    /// Both kinds, in a fixed order.
    pub const ALL: [Kind; 2] = [Kind::Segment, Kind::Polygon];

    /// The kind's name as the file writes it: `segment` or `polygon`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Segment => "segment",
            Kind::Polygon => "polygon",
        }
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not an obstacle kind's: the error of [`Kind`]'s `FromStr`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownKind(pub String);

impl fmt::Display for UnknownKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown obstacle kind `{}`; one of segment, polygon",
            self.0
        )
    }
}

impl std::error::Error for UnknownKind {}

impl std::str::FromStr for Kind {
    type Err = UnknownKind;
    fn from_str(s: &str) -> Result<Kind, UnknownKind> {
        Kind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownKind(s.to_string()))
    }
}

/// One obstacle as written in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Segment or polygon.
    pub kind: Kind,
    /// The vertices, in order (either orientation for polygons): the pose at t = 0 (for a
    /// `trajectory` motion: the shape, moved so that its reference point follows the samples).
    pub vertices: Vec<[f64; 2]>,
    /// How it moves (absent: it stands still).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
    /// When set, `[from, until]` in seconds: the obstacle exists only then and blocks nothing
    /// before or after (a recorded pedestrian before it enters the recording and after it
    /// leaves).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub present: Option<[f64; 2]>,
}

/// An obstacle's motion as written in the file: the `type` field picks the variant, and each
/// variant takes exactly its own fields (the schema is the type). Every variant may add `spin`
/// (rad/s about the reference point) and `bounce` (reflect off the workspace walls).
///
/// Deserialised by hand (through a JSON value, then the variant's own struct) so that an
/// error inside a motion still names its field, `velocity[1]` say: serde's derived internally
/// tagged enums buffer their content and lose the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum MotionSpec {
    /// Stands still.
    Static(StaticSpec),
    /// Constant velocity, m/s.
    Linear(LinearSpec),
    /// `velocity` and constant `acceleration`.
    Accelerated(AcceleratedSpec),
    /// The reference point runs on a circle about `center` at `angular_speed`.
    Circular(CircularSpec),
    /// A patrol through `points` at `speed`, `cyclic` or not.
    Waypoints(WaypointsSpec),
    /// Recorded positions of the reference point.
    Trajectory(TrajectorySpec),
}

/// The motion types by name, in the order of [`MotionSpec`].
pub const MOTION_TYPES: [&str; 6] = [
    "static",
    "linear",
    "accelerated",
    "circular",
    "waypoints",
    "trajectory",
];

/// Spin and bounce, which every motion type may add.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticSpec {
    /// Rotation about the reference point, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin: Option<f64>,
    /// Reflect off the workspace walls (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounce: Option<bool>,
}

/// `linear`: constant velocity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSpec {
    /// m/s.
    pub velocity: [f64; 2],
    /// Rotation about the reference point, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin: Option<f64>,
    /// Reflect off the workspace walls (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounce: Option<bool>,
}

/// `accelerated`: p0 + v t + a t² / 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AcceleratedSpec {
    /// m/s at t = 0.
    pub velocity: [f64; 2],
    /// m/s².
    pub acceleration: [f64; 2],
    /// Rotation about the reference point, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin: Option<f64>,
    /// Reflect off the workspace walls (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounce: Option<bool>,
}

/// `circular`: on the circle about `center` through the t = 0 position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircularSpec {
    /// Circle centre.
    pub center: [f64; 2],
    /// rad/s, counter-clockwise positive.
    pub angular_speed: f64,
    /// Rotation about the reference point, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin: Option<f64>,
    /// Reflect off the workspace walls (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounce: Option<bool>,
}

/// `waypoints`: a patrol.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointsSpec {
    /// Patrol points.
    pub points: Vec<[f64; 2]>,
    /// m/s, positive.
    pub speed: f64,
    /// Return to the start and repeat (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cyclic: Option<bool>,
    /// Rotation about the reference point, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin: Option<f64>,
    /// Reflect off the workspace walls (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounce: Option<bool>,
}

/// `trajectory`: `[t, x, y]` samples of the reference point at strictly increasing times,
/// linear between them and held before the first and after the last.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// `[t, x, y]`, seconds and metres.
    pub samples: Vec<[f64; 3]>,
    /// Rotation about the reference point, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin: Option<f64>,
    /// Reflect off the workspace walls (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounce: Option<bool>,
}

impl<'de> Deserialize<'de> for MotionSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<MotionSpec, D::Error> {
        use serde::de::Error;
        let mut value = serde_json::Value::deserialize(d)?;
        let fields = value
            .as_object_mut()
            .ok_or_else(|| D::Error::custom("expected an object with a `type` field"))?;
        let kind = match fields.remove("type") {
            Some(serde_json::Value::String(k)) => k,
            Some(_) => return Err(D::Error::custom("type: expected a string")),
            None => return Err(D::Error::missing_field("type")),
        };
        fn variant<T: serde::de::DeserializeOwned, E: Error>(
            value: serde_json::Value,
        ) -> Result<T, E> {
            serde_path_to_error::deserialize(value).map_err(|e| {
                let path = e.path().to_string();
                if path.is_empty() || path == "." {
                    E::custom(e.inner())
                } else {
                    E::custom(format!("{path}: {}", e.inner()))
                }
            })
        }
        Ok(match kind.as_str() {
            "static" => MotionSpec::Static(variant(value)?),
            "linear" => MotionSpec::Linear(variant(value)?),
            "accelerated" => MotionSpec::Accelerated(variant(value)?),
            "circular" => MotionSpec::Circular(variant(value)?),
            "waypoints" => MotionSpec::Waypoints(variant(value)?),
            "trajectory" => MotionSpec::Trajectory(variant(value)?),
            other => return Err(D::Error::unknown_variant(other, &MOTION_TYPES)),
        })
    }
}

impl MotionSpec {
    /// Spin and bounce, whatever the type.
    fn extras(&self) -> (Option<f64>, Option<bool>) {
        match self {
            MotionSpec::Static(m) => (m.spin, m.bounce),
            MotionSpec::Linear(m) => (m.spin, m.bounce),
            MotionSpec::Accelerated(m) => (m.spin, m.bounce),
            MotionSpec::Circular(m) => (m.spin, m.bounce),
            MotionSpec::Waypoints(m) => (m.spin, m.bounce),
            MotionSpec::Trajectory(m) => (m.spin, m.bounce),
        }
    }

    /// The spin, rad/s, if given.
    pub fn spin(&self) -> Option<f64> {
        self.extras().0
    }

    /// Whether it bounces off the walls.
    pub fn bounce(&self) -> bool {
        self.extras().1.unwrap_or(false)
    }

    /// Sets the spin, rad/s.
    pub fn set_spin(&mut self, w: f64) {
        let spin = match self {
            MotionSpec::Static(m) => &mut m.spin,
            MotionSpec::Linear(m) => &mut m.spin,
            MotionSpec::Accelerated(m) => &mut m.spin,
            MotionSpec::Circular(m) => &mut m.spin,
            MotionSpec::Waypoints(m) => &mut m.spin,
            MotionSpec::Trajectory(m) => &mut m.spin,
        };
        *spin = Some(w);
    }

    /// How many waypoints it lists (they count as vertices: a patrol's pose walks them).
    pub fn points(&self) -> usize {
        match self {
            MotionSpec::Waypoints(m) => m.points.len(),
            _ => 0,
        }
    }

    /// How many trajectory samples it lists.
    pub fn samples(&self) -> usize {
        match self {
            MotionSpec::Trajectory(m) => m.samples.len(),
            _ => 0,
        }
    }
}

/// The robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Top speed v0, m/s (default 3: the paper's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// The robot's radius, m (default 0: the paper's point robot). A disc robot plans in
    /// configuration space and the judge counts a collision when its centre comes closer than
    /// this to an obstacle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
}

/// The robot speed when the file gives none: the paper's 3 m/s.
pub const DEFAULT_SPEED: f64 = 3.0;
/// The round length t0 when the file gives none, seconds.
pub const DEFAULT_ROUND: f64 = 1.0;
/// The time limit when the file gives none, seconds.
pub const DEFAULT_TIME_LIMIT: f64 = 600.0;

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
    /// The robot (default: speed 3 m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<RobotSpec>,
    /// The round length t0, seconds (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub round: Option<f64>,
    /// Simulated time after which a run gives up, seconds (default 600).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit: Option<f64>,
}

/// A validated dynamic scenario: moving obstacles and the robot's parameters.
#[derive(Debug, Clone)]
pub struct DynamicProblem {
    /// The workspace.
    pub workspace: Workspace,
    /// The obstacles with their motions, in file order.
    pub obstacles: Vec<MovingObstacle>,
    /// The start p.
    pub start: DVec2,
    /// The goal q.
    pub goal: DVec2,
    /// The robot's speed v0, m/s.
    pub speed: f64,
    /// The robot's radius, m (0 for a point).
    pub radius: f64,
    /// The round length t0, s.
    pub round: f64,
    /// The time limit, s.
    pub time_limit: f64,
}

impl DynamicProblem {
    /// The world at time t.
    pub fn world_at(&self, t: f64) -> World {
        World::new(
            self.workspace,
            self.obstacles
                .iter()
                .filter(|o| o.present_at(t))
                .map(|o| o.at(t))
                .collect(),
        )
    }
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
    /// The robot's radius, m (0 for a point). Plan a disc robot in the world grown by it
    /// ([`Problem::configuration_space`]).
    pub radius: f64,
}

impl Problem {
    /// The world a point at the robot's centre sees: every obstacle grown by `radius + margin`
    /// (`ppide_geometry::inflate`); the world itself when that is 0.
    pub fn configuration_space(&self, margin: f64) -> World {
        let delta = self.radius + margin;
        if delta <= 0.0 {
            return self.world.clone();
        }
        World::new(
            *self.world.workspace(),
            ppide_geometry::inflate_all(self.world.obstacles(), delta),
        )
    }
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

fn v(p: [f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

impl Scenario {
    /// Parses a scenario, refusing unknown fields; errors carry the field path.
    pub fn from_json(text: &str) -> Result<Scenario, ScenarioError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let scenario =
            serde_path_to_error::deserialize(&mut *de).map_err(|e| ScenarioError::Parse {
                path: e.path().to_string(),
                message: e.inner().to_string(),
            })?;
        // One JSON value and nothing after it (but whitespace): trailing text is an error.
        de.end().map_err(|e| ScenarioError::Parse {
            path: String::new(),
            message: e.to_string(),
        })?;
        Ok(scenario)
    }

    /// The scenario as pretty-printed JSON (deterministic: same scenario, same bytes).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The size and range limits of [`crate::limits`] that do not need the built shapes.
    fn check_limits(&self) -> Result<(), ScenarioError> {
        let value = serde_json::to_value(self).map_err(|e| ScenarioError::Parse {
            path: String::new(),
            message: e.to_string(),
        })?;
        check_numbers(&value)?;
        let vertices: usize = self
            .obstacles
            .iter()
            .map(|o| o.vertices.len() + o.motion.as_ref().map_or(0, MotionSpec::points))
            .fold(0, usize::saturating_add);
        let samples: usize = self
            .obstacles
            .iter()
            .map(|o| o.motion.as_ref().map_or(0, MotionSpec::samples))
            .fold(0, usize::saturating_add);
        if samples > MAX_SAMPLES {
            return Err(ScenarioError::Field {
                path: "obstacles".into(),
                message: format!(
                    "{samples} trajectory samples in all, more than the limit of {MAX_SAMPLES}"
                ),
            });
        }
        if vertices > MAX_VERTICES {
            return Err(ScenarioError::Field {
                path: "obstacles".into(),
                message: format!(
                    "{vertices} vertices and waypoints in all, more than the limit of {MAX_VERTICES}"
                ),
            });
        }
        Ok(())
    }

    /// Every `present` interval must be `[from, until]` with `from <= until`.
    fn check_presence(&self) -> Result<(), ScenarioError> {
        for (i, o) in self.obstacles.iter().enumerate() {
            if let Some([a, b]) = o.present
                && (a.is_nan() || b.is_nan() || a > b)
            {
                return Err(ScenarioError::Field {
                    path: format!("obstacles[{i}].present"),
                    message: "must be [from, until] with from <= until".into(),
                });
            }
        }
        Ok(())
    }

    /// Builds the obstacles in file order.
    pub fn build_obstacles(&self) -> Result<Vec<Obstacle>, ScenarioError> {
        self.obstacles
            .iter()
            .enumerate()
            .map(|(index, o)| o.build().map_err(|e| e.at(index)))
            .collect()
    }

    /// Validates everything, motions included, and builds the dynamic problem.
    pub fn validate_dynamic(&self) -> Result<DynamicProblem, ScenarioError> {
        let (problem, obstacles) = self.validate_with_motions()?;
        let (speed, round, time_limit) = self.timing()?;
        for (i, o) in obstacles.iter().enumerate() {
            within_a_round(
                format!("obstacles[{i}].motion"),
                o.max_vertex_speed(0.0, time_limit),
                round,
            )?;
        }
        Ok(DynamicProblem {
            workspace: *problem.world.workspace(),
            obstacles,
            start: problem.start,
            goal: problem.goal,
            speed,
            radius: problem.radius,
            round,
            time_limit,
        })
    }

    /// Every obstacle with its motion (bouncing off the workspace walls, present only when the
    /// file says), in file order.
    fn moving_obstacles(
        &self,
        shapes: &[Obstacle],
        ws: &Workspace,
    ) -> Result<Vec<MovingObstacle>, ScenarioError> {
        self.obstacles
            .iter()
            .zip(shapes)
            .enumerate()
            .map(|(i, (spec, shape))| moving_obstacle(i, spec, shape, ws))
            .collect()
    }

    /// The robot's speed, the round and the time limit (defaults where absent), checked: each
    /// positive, not too many rounds, the robot not too fast for a round.
    fn timing(&self) -> Result<(f64, f64, f64), ScenarioError> {
        let speed = positive(
            "robot.speed",
            self.robot.as_ref().and_then(|r| r.speed),
            DEFAULT_SPEED,
        )?;
        let round = positive("round", self.round, DEFAULT_ROUND)?;
        let time_limit = positive("time_limit", self.time_limit, DEFAULT_TIME_LIMIT)?;
        if time_limit / round > MAX_ROUNDS {
            return Err(ScenarioError::Field {
                path: "time_limit".into(),
                message: format!(
                    "time_limit / round is {:e} rounds, more than the limit of {MAX_ROUNDS}",
                    time_limit / round
                ),
            });
        }
        within_a_round("robot.speed".into(), speed, round)?;
        Ok((speed, round, time_limit))
    }

    /// Validates everything and builds the planning problem: the world at t = 0.
    ///
    /// An obstacle has one pose at each time, the same for every part of the program: at t = 0
    /// it stands where its motion puts it then. For every motion but `trajectory` that is where
    /// its `vertices` are; a `trajectory` places the shape's reference point at its samples
    /// (held before the first), so its `vertices` give only the shape, and validation, `plan`,
    /// the start and goal checks, the simulation and the judge all see it at its first sample.
    pub fn validate(&self) -> Result<Problem, ScenarioError> {
        self.validate_with_motions().map(|(problem, _)| problem)
    }

    /// [`Scenario::validate`], with the moving obstacles it placed at t = 0.
    fn validate_with_motions(&self) -> Result<(Problem, Vec<MovingObstacle>), ScenarioError> {
        self.check_limits()?;
        let ws = Workspace::new(v(self.workspace.min), v(self.workspace.max))
            .map_err(ScenarioError::Workspace)?;
        let shapes = self.build_obstacles()?;
        self.check_presence()?;
        let moving = self.moving_obstacles(&shapes, &ws)?;
        // The world at t = 0: obstacles that exist then (indices in errors stay the file's).
        let here: Vec<usize> = (0..moving.len())
            .filter(|&i| moving[i].present_at(0.0))
            .collect();
        let world = World::new(ws, here.iter().map(|&i| moving[i].at(0.0)).collect());
        let radius = match self.robot.as_ref().and_then(|r| r.radius) {
            None => 0.0,
            Some(r) if r >= 0.0 => r,
            Some(_) => {
                return Err(ScenarioError::Field {
                    path: "robot.radius".into(),
                    message: "must be 0 or positive".into(),
                });
            }
        };
        let in_file = |e: ScenarioError| match e {
            ScenarioError::InsideObstacle { field, index } => ScenarioError::InsideObstacle {
                field,
                index: here[index],
            },
            other => other,
        };
        let start = check_point(&world, "start", self.start, radius, &here).map_err(in_file)?;
        let goal = check_point(&world, "goal", self.goal, radius, &here).map_err(in_file)?;
        let problem = Problem {
            world,
            start,
            goal,
            radius,
        };
        Ok((problem, moving))
    }
}

/// A field that must be a positive finite number, or its default when absent.
fn positive(path: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
    match v {
        None => Ok(default),
        Some(x) if x.is_finite() && x > 0.0 => Ok(x),
        Some(_) => Err(ScenarioError::Field {
            path: path.into(),
            message: "must be a positive finite number".into(),
        }),
    }
}

/// Refuses a speed that moves more than [`MAX_MOVE_PER_ROUND`] in one round.
fn within_a_round(path: String, speed: f64, round: f64) -> Result<(), ScenarioError> {
    if speed * round > MAX_MOVE_PER_ROUND {
        return Err(ScenarioError::Field {
            path,
            message: format!(
                "moves up to {:e} m in a round of {round} s, more than the limit of \
                 {MAX_MOVE_PER_ROUND} m",
                speed * round
            ),
        });
    }
    Ok(())
}

/// Obstacle `i` with its motion, bouncing off the workspace walls and present only when the
/// file says.
fn moving_obstacle(
    i: usize,
    spec: &ObstacleSpec,
    shape: &Obstacle,
    ws: &Workspace,
) -> Result<MovingObstacle, ScenarioError> {
    let motion = match &spec.motion {
        None => Motion::new(Trajectory::Static),
        Some(m) => m.build(&format!("obstacles[{i}].motion"))?,
    };
    let plain = MovingObstacle::new(shape.clone(), motion.clone());
    let bounce = spec.motion.as_ref().is_some_and(MotionSpec::bounce);
    let moving = if bounce {
        MovingObstacle::new(shape.clone(), motion.with_bounce(ws, plain.reach()))
    } else {
        plain
    };
    Ok(match spec.present {
        Some([from, until]) => moving.present_only(from, until),
        None => moving,
    })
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

impl MotionSpec {
    /// Builds the motion, naming `at.field` in every error.
    fn build(&self, at: &str) -> Result<Motion, ScenarioError> {
        let err = |field: &str, message: &str| ScenarioError::Field {
            path: format!("{at}.{field}"),
            message: message.into(),
        };
        let point = |field: &str, p: [f64; 2]| -> Result<DVec2, ScenarioError> {
            let d = DVec2::new(p[0], p[1]);
            if d.is_finite() {
                Ok(d)
            } else {
                Err(err(field, "not a finite point"))
            }
        };
        let path = match self {
            MotionSpec::Static(_) => Trajectory::Static,
            MotionSpec::Linear(m) => Trajectory::Linear {
                velocity: point("velocity", m.velocity)?,
            },
            MotionSpec::Accelerated(m) => Trajectory::Accelerated {
                velocity: point("velocity", m.velocity)?,
                acceleration: point("acceleration", m.acceleration)?,
            },
            MotionSpec::Circular(m) => Trajectory::Circular {
                center: point("center", m.center)?,
                angular_speed: m.angular_speed,
            },
            MotionSpec::Waypoints(m) => {
                if m.points.is_empty() {
                    return Err(err("points", "needs at least one point"));
                }
                if m.speed.is_nan() || m.speed <= 0.0 {
                    return Err(err("speed", "must be positive"));
                }
                let points = m
                    .points
                    .iter()
                    .enumerate()
                    .map(|(k, p)| point(&format!("points[{k}]"), *p))
                    .collect::<Result<Vec<_>, _>>()?;
                Trajectory::Waypoints {
                    points,
                    speed: m.speed,
                    cyclic: m.cyclic.unwrap_or(false),
                }
            }
            MotionSpec::Trajectory(m) => {
                let samples: Vec<(f64, DVec2)> = m
                    .samples
                    .iter()
                    .map(|s| (s[0], DVec2::new(s[1], s[2])))
                    .collect();
                let track = Track::new(&samples).map_err(|e| match e {
                    TrackError::TooFew => err("samples", "needs at least 2 samples"),
                    TrackError::NonFinite { index } => {
                        err(&format!("samples[{index}]"), "not finite")
                    }
                    TrackError::NotIncreasing { index } => err(
                        &format!("samples[{index}]"),
                        "its time must be later than the sample before it",
                    ),
                })?;
                Trajectory::Sampled(track)
            }
        };
        Ok(Motion::new(path).with_spin(self.spin().unwrap_or(0.0)))
    }
}

/// A start or goal must be a free point at t = 0, and a disc robot there must not overlap an
/// obstacle.
fn check_point(
    world: &World,
    field: &'static str,
    p: [f64; 2],
    radius: f64,
    file_index: &[usize],
) -> Result<DVec2, ScenarioError> {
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
    // The disc must fit, and its centre must be free among the obstacles as grown for planning
    // (the grown shapes stick out up to 2 cm beyond the radius: the same test as the planner's).
    if radius > 0.0
        && let Some(index) = world.obstacles().iter().position(|o| {
            o.signed_distance(x) < radius
                || ppide_geometry::inflate(o, radius)
                    .iter()
                    .any(|g| g.collides(x, x))
        })
    {
        return Err(ScenarioError::Field {
            path: field.into(),
            message: format!(
                "the robot's disc (radius {radius} m) overlaps obstacles[{}]",
                file_index[index]
            ),
        });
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
    fn kind_names_are_the_files_names() {
        for kind in Kind::ALL {
            let json = serde_json::to_string(&kind).unwrap();
            assert_eq!(json, format!("\"{kind}\""));
            assert_eq!(serde_json::from_str::<Kind>(&json).unwrap(), kind);
            assert_eq!(kind.name().parse::<Kind>(), Ok(kind));
        }
        assert!("circle".parse::<Kind>().is_err());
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
    fn trailing_text_after_the_scenario_is_refused() {
        let e = err(&format!("{BASE} UUUU"));
        assert!(e.contains("trailing characters"), "{e}");
        assert_eq!(err(&format!("{BASE} \n")), "ok");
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

    /// A 2 m square whose vertices stand at (20..22, 49..51) but whose recorded trajectory
    /// puts it at (60, 50) from t = 0, with the start at `start`.
    fn recorded_square_elsewhere(start: &str) -> String {
        format!(
            r#"{{"workspace": {{"min": [0, 0], "max": [100, 100]}}, "start": {start}, "goal": [95, 50],
                "obstacles": [{{"kind": "polygon", "vertices": [[20, 49], [22, 49], [22, 51], [20, 51]],
                  "motion": {{"type": "trajectory", "samples": [[0, 60, 50], [10, 60, 50]]}}}}]}}"#
        )
    }

    #[test]
    fn a_recorded_obstacle_is_where_its_first_sample_is_at_t_0() {
        // Where the trajectory puts it at t = 0: refused, by `validate` as by `validate_dynamic`.
        let there = recorded_square_elsewhere("[60.5, 50]");
        assert_eq!(err(&there), "start: inside obstacles[0]");
        assert_eq!(dyn_err(&there), "start: inside obstacles[0]");
        // Where only its vertices are: free, for both, and the t = 0 worlds agree.
        let vertices = recorded_square_elsewhere("[21, 50]");
        assert_eq!(err(&vertices), "ok");
        assert_eq!(dyn_err(&vertices), "ok");
        let s = Scenario::from_json(&vertices).unwrap();
        let (plan, sim) = (s.validate().unwrap(), s.validate_dynamic().unwrap());
        assert_eq!(plan.world.obstacles(), sim.world_at(0.0).obstacles());
        assert!(
            !plan
                .world
                .reach(DVec2::new(55.0, 50.0), DVec2::new(65.0, 50.0))
        );
    }

    fn dyn_err(text: &str) -> String {
        match Scenario::from_json(text).and_then(|s| s.validate_dynamic().map(|_| ())) {
            Ok(()) => "ok".into(),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn motions_validate_with_field_paths() {
        let with = |m: &str| BASE.replace(r#"[4, 6]]}"#, &format!(r#"[4, 6]], "motion": {m}}}"#));
        assert_eq!(
            dyn_err(&with(
                r#"{"type": "linear", "velocity": [1, 0], "bounce": true}"#
            )),
            "ok"
        );
        assert!(
            dyn_err(&with(r#"{"type": "linear"}"#))
                .starts_with("obstacles[0].motion: missing field `velocity`")
        );
        assert!(
            dyn_err(&with(
                r#"{"type": "circular", "center": [0, 0], "angular_speed": 1, "velocity": [1, 0]}"#
            ))
            .starts_with("obstacles[0].motion: velocity: unknown field `velocity`")
        );
        assert!(
            dyn_err(&with(r#"{"type": "linear", "velocity": [1, "x"]}"#))
                .starts_with("obstacles[0].motion: velocity[1]: invalid type")
        );
        assert_eq!(
            dyn_err(&with(r#"{"type": "waypoints", "points": [], "speed": 1}"#)),
            "obstacles[0].motion.points: needs at least one point"
        );
        assert_eq!(
            dyn_err(&with(
                r#"{"type": "trajectory", "samples": [[0, 5, 5], [2, 6, 5], [2, 7, 5]]}"#
            )),
            "obstacles[0].motion.samples[2]: its time must be later than the sample before it"
        );
        assert_eq!(
            dyn_err(&with(
                r#"{"type": "trajectory", "samples": [[0, 5, 5], [1, 5, 5]]}"#
            )),
            "ok"
        );
        assert!(
            dyn_err(&with(r#"{"type": "teleport"}"#))
                .starts_with("obstacles[0].motion: unknown variant `teleport`")
        );
        assert!(
            dyn_err(&with(r#"{"type": "static", "colour": 1}"#))
                .starts_with("obstacles[0].motion: colour: unknown field")
        );
        assert_eq!(
            dyn_err(&BASE.replace(r#""goal""#, r#""round": 0, "goal""#)),
            "round: must be a positive finite number"
        );
        assert_eq!(
            dyn_err(&BASE.replace(r#""goal""#, r#""robot": {"speed": -1}, "goal""#)),
            "robot.speed: must be a positive finite number"
        );
        assert_eq!(
            dyn_err(&BASE.replace(r#""goal""#, r#""robot": {"radius": -1}, "goal""#)),
            "robot.radius: must be 0 or positive"
        );
        assert_eq!(
            dyn_err(&BASE.replace(r#""goal""#, r#""robot": {"radius": 3.5}, "goal""#)),
            "start: the robot's disc (radius 3.5 m) overlaps obstacles[0]"
        );
        assert_eq!(
            dyn_err(&BASE.replace(r#""goal""#, r#""robot": {"radius": 0.5}, "goal""#)),
            "ok"
        );
    }

    #[test]
    fn json_round_trip_keeps_the_file() {
        let s = Scenario::from_json(BASE).unwrap();
        assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
    }
}
