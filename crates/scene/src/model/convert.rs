//! From specs to geometry: an obstacle spec's shape, a motion spec's motion, and the moving
//! obstacle they make.

use super::{MotionSpec, ObstacleSpec, ScenarioError, ShapeKind, v};
use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, ShapeError, Workspace};
use ppide_motion::{Motion, MovingObstacle, Track, TrackError, Trajectory};

/// Obstacle `i` with its motion, bouncing off the workspace walls and present only when the
/// file says.
pub(super) fn moving_obstacle(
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
    pub(super) fn at(self, index: usize) -> ScenarioError {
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
            ShapeKind::Segment => {
                if pts.len() != 2 {
                    return Err(SpecError::Arity(pts.len()));
                }
                Segment::new(pts[0], pts[1])
                    .map(Obstacle::Segment)
                    .map_err(SpecError::Shape)
            }
            ShapeKind::Polygon => Polygon::new(pts)
                .map(Obstacle::Polygon)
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
