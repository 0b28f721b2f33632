//! The scenario file model: the serde types of a scenario file and the problems it validates
//! into. Reading the motion types' tagged form is in `deserialize`, validation (limits,
//! presence, timing, the start and goal) in `validate`, its errors in `error`, and the
//! conversion of specs into shapes and motions in `convert`.

mod convert;
mod deserialize;
mod error;
mod validate;

pub use error::ScenarioError;

use ppide_geometry::{DVec2, Workspace, World};
use ppide_motion::MovingObstacle;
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
pub enum ShapeKind {
    /// A line segment (the paper's set L): exactly two vertices.
    Segment,
    /// A simple polygon (the paper's set S): three or more vertices.
    Polygon,
}

impl ShapeKind {
    /// Both kinds, in a fixed order.
    pub const ALL: [ShapeKind; 2] = [ShapeKind::Segment, ShapeKind::Polygon];

    /// The kind's name as the file writes it: `segment` or `polygon`.
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Segment => "segment",
            ShapeKind::Polygon => "polygon",
        }
    }
}

impl fmt::Display for ShapeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not an obstacle kind's: the error of [`ShapeKind`]'s `FromStr`.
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

impl std::str::FromStr for ShapeKind {
    type Err = UnknownKind;
    fn from_str(s: &str) -> Result<ShapeKind, UnknownKind> {
        ShapeKind::ALL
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
    pub kind: ShapeKind,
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
    /// What the robot may assume of this obstacle's turn rate, rad/s, in place of the
    /// scenario's `obstacle_spin_bound` (a robot that knows its obstacles' kinds: a door
    /// turns, a person does not turn as a rigid body); only beside `obstacle_speed_bound`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin_bound: Option<f64>,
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
    /// What the robot may assume of the obstacles' speed, m/s: without `obstacle_spin_bound`,
    /// no point of any obstacle moves faster; with it, no reference point does. Absent: the
    /// robot assumes nothing (the guarded mode then guards nothing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_speed_bound: Option<f64>,
    /// With `obstacle_speed_bound`: no obstacle turns faster, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_spin_bound: Option<f64>,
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
    /// Per obstacle, the declared bound on its motion, if any (the robot's knowledge, not the
    /// truth): the scenario's `obstacle_speed_bound`, with the obstacle's own `spin_bound`
    /// or else the scenario's `obstacle_spin_bound`.
    pub bounds: Vec<Option<ppide_motion::SpeedBound>>,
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

fn v(p: [f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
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
        for kind in ShapeKind::ALL {
            let json = serde_json::to_string(&kind).unwrap();
            assert_eq!(json, format!("\"{kind}\""));
            assert_eq!(serde_json::from_str::<ShapeKind>(&json).unwrap(), kind);
            assert_eq!(kind.name().parse::<ShapeKind>(), Ok(kind));
        }
        assert!("circle".parse::<ShapeKind>().is_err());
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
