//! Reading and validating a scenario: its limits, presence windows, timing, start and goal.

use super::convert::moving_obstacle;
use super::{
    DEFAULT_ROUND, DEFAULT_SPEED, DEFAULT_TIME_LIMIT, DynamicProblem, MotionSpec, Problem,
    Scenario, ScenarioError, v,
};
use crate::limits::{
    MAX_BOUND, MAX_MOVE_PER_ROUND, MAX_ROUNDS, MAX_SAMPLES, MAX_SPIN_BOUND, MAX_VERTICES,
    check_numbers,
};
use ppide_geometry::{DVec2, Obstacle, Workspace, World};
use ppide_motion::MovingObstacle;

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
            bounds: self.bounds()?,
        })
    }

    /// The declared bound of each obstacle: each number finite from 0 to [`MAX_BOUND`] m/s
    /// or [`MAX_SPIN_BOUND`] rad/s (so a reachable set stays within the scenario limits), a
    /// spin bound only beside a speed bound.
    fn bounds(&self) -> Result<Vec<Option<ppide_motion::SpeedBound>>, ScenarioError> {
        let check = |path: String, v: f64, max: f64| {
            if v.is_finite() && (0.0..=max).contains(&v) {
                Ok(v)
            } else {
                Err(ScenarioError::Field {
                    path,
                    message: format!("must be a number from 0 to {max}"),
                })
            }
        };
        let needs_speed = |path: String| ScenarioError::Field {
            path,
            message: "needs obstacle_speed_bound beside it".into(),
        };
        let speed = self
            .obstacle_speed_bound
            .map(|s| check("obstacle_speed_bound".into(), s, MAX_BOUND))
            .transpose()?;
        let spin = self
            .obstacle_spin_bound
            .map(|w| check("obstacle_spin_bound".into(), w, MAX_SPIN_BOUND))
            .transpose()?;
        if speed.is_none() && spin.is_some() {
            return Err(needs_speed("obstacle_spin_bound".into()));
        }
        self.obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let own = o
                    .spin_bound
                    .map(|w| check(format!("obstacles[{i}].spin_bound"), w, MAX_SPIN_BOUND))
                    .transpose()?;
                match speed {
                    None if own.is_some() => Err(needs_speed(format!("obstacles[{i}].spin_bound"))),
                    None => Ok(None),
                    Some(speed) => Ok(Some(ppide_motion::SpeedBound {
                        speed,
                        spin: own.or(spin),
                    })),
                }
            })
            .collect()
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
