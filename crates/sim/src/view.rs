//! What a controller is given: the robot's mission and, every round, what it senses
//! ([`View`]); and, for the controllers meant to know the future, the truth ([`Oracle`]), a
//! different type that only the harness makes.

use ppide_geometry::{DVec2, Obstacle, Workspace};
use ppide_motion::{Motion, MovingObstacle, Pose, Trajectory};
use ppide_scene::DynamicProblem;

/// An obstacle's outline as the robot knows it: a shape to place at a sensed or predicted pose.
/// It holds no motion, and says nothing of where the obstacle is or will be: the shape is kept
/// in its own frame, its reference point at the origin and its heading 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// The shape in its own frame, on no motion.
    body: MovingObstacle,
    mapped: bool,
}

impl Outline {
    /// The outline of `o`, without its motion and without where it stood at t = 0; `mapped`
    /// when it is on the robot's static map.
    pub fn of(o: &MovingObstacle, mapped: bool) -> Outline {
        let body = o.base().moved(o.origin(), 0.0, -o.origin());
        Outline {
            body: MovingObstacle::new(body, Motion::new(Trajectory::Static)),
            mapped,
        }
    }

    /// The obstacle placed at `pose` (its reference point's position and its heading).
    pub fn at_pose(&self, pose: Pose) -> Obstacle {
        self.body.at_pose(pose)
    }

    /// The largest distance from the reference point to a vertex, m.
    pub fn reach(&self) -> f64 {
        self.body.reach()
    }

    /// Whether it is a segment (set L) rather than a polygon (set S).
    pub fn is_segment(&self) -> bool {
        matches!(self.body.base(), Obstacle::Segment(_))
    }

    /// Whether it is on the robot's static map: the scenario declares it fixed (no motion, no
    /// spin, present throughout), as a map of walls would.
    pub fn is_mapped(&self) -> bool {
        self.mapped
    }

    /// The outline moving along a motion the robot supposes (a prediction), as the safety
    /// checks measure against; `motion` is the robot's guess, not the truth. Its positions are
    /// where the reference point is (a sampled track's), not offsets from a start.
    pub fn moving(&self, motion: Motion) -> MovingObstacle {
        MovingObstacle::new(self.body.base().clone(), motion)
    }
}

/// What the robot is told before it moves: the task, itself, and the outlines of the obstacles
/// it will sense. Nothing here says how any obstacle moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    /// The declared bounds of the workspace.
    pub workspace: Workspace,
    /// Where the robot starts.
    pub start: DVec2,
    /// The goal.
    pub goal: DVec2,
    /// The robot's top speed v0, m/s.
    pub speed: f64,
    /// The robot's radius, m (0 for the paper's point robot).
    pub radius: f64,
    /// The round length t0, s: the robot senses and decides once a round.
    pub round: f64,
    /// The time limit, s.
    pub time_limit: f64,
    /// Every obstacle's outline, in the order of the sensed poses.
    pub outlines: Vec<Outline>,
    /// Per obstacle, what the robot may assume of how fast it moves (declared, not measured).
    pub bounds: Vec<Option<ppide_motion::SpeedBound>>,
}

impl Mission {
    /// The mission of a problem: all of it but the obstacles' motions.
    pub fn of(problem: &DynamicProblem) -> Mission {
        Mission {
            workspace: problem.workspace,
            start: problem.start,
            goal: problem.goal,
            speed: problem.speed,
            radius: problem.radius,
            round: problem.round,
            time_limit: problem.time_limit,
            outlines: problem
                .obstacles
                .iter()
                .map(|o| Outline::of(o, is_fixed(o)))
                .collect(),
            bounds: problem.bounds.clone(),
        }
    }
}

/// Whether an obstacle never moves, never turns, and is always there.
fn is_fixed(o: &MovingObstacle) -> bool {
    o.motion.path == Trajectory::Static && o.motion.spin == 0.0 && o.presence().is_none()
}

/// What the robot has at the start of a round: its mission, where it is, and the poses it
/// senses. A controller that reads only this cannot know the obstacles' future.
#[derive(Debug, Clone, Copy)]
pub struct View<'a> {
    /// The mission.
    pub mission: &'a Mission,
    /// The round (0-based).
    pub round: usize,
    /// When the round starts, s.
    pub t: f64,
    /// Where the robot is.
    pub pos: DVec2,
    /// Per obstacle, its pose as sensed (with the sensor's noise), or `None` when it is not
    /// there to be sensed.
    pub sensed: &'a [Option<Pose>],
}

/// The obstacles' true motions, for the controllers that are meant to know the future (an
/// oracle predictor, the space-time reference). Only the harness makes one, and only
/// [`crate::run_with_oracle`] hands it out.
///
/// Nothing outside this crate can make one, from a view or from the obstacles themselves:
///
/// ```compile_fail
/// let oracle = ppide_sim::Oracle::new(&[]); // private: only the harness makes one
/// ```
///
/// ```compile_fail
/// let oracle = ppide_sim::Oracle { obstacles: &[] }; // its field is private too
/// ```
///
/// and a [`View`] holds no oracle, so a [`crate::Controller`] never sees one:
///
/// ```compile_fail
/// fn peek(view: &ppide_sim::View) -> ppide_sim::Oracle<'_> {
///     view.oracle // a view has no such field
/// }
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Oracle<'a> {
    obstacles: &'a [MovingObstacle],
}

impl<'a> Oracle<'a> {
    pub(crate) fn new(obstacles: &'a [MovingObstacle]) -> Oracle<'a> {
        Oracle { obstacles }
    }

    /// Every obstacle with its true motion, in the order of the view's poses.
    pub fn obstacles(&self) -> &'a [MovingObstacle] {
        self.obstacles
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_geometry::Polygon;

    fn square_at(x: f64, y: f64) -> MovingObstacle {
        let v = |a: f64, b: f64| DVec2::new(x + a, y + b);
        let shape = Polygon::new(vec![v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.)]).unwrap();
        MovingObstacle::new(
            Obstacle::Polygon(shape),
            Motion::new(Trajectory::Linear {
                velocity: DVec2::new(1.0, 0.5),
            }),
        )
    }

    #[test]
    fn an_outline_says_nothing_of_where_its_obstacle_stood() {
        // The same square at two places, on the same motion: one outline, and placing it at a
        // pose puts it where the true obstacle at that pose is.
        let (a, b) = (square_at(10., 20.), square_at(70., 5.));
        assert_eq!(Outline::of(&a, false), Outline::of(&b, false));
        let pose = a.pose(3.0);
        let placed = Outline::of(&a, false).at_pose(pose);
        for (p, q) in placed.vertices().iter().zip(a.at(3.0).vertices()) {
            assert!(p.distance(*q) < 1e-12, "{p} {q}");
        }
        let hypothesis = Outline::of(&a, false).moving(Motion::new(Trajectory::Static));
        assert_eq!(
            hypothesis.origin(),
            DVec2::ZERO,
            "its frame, not the world's"
        );
    }
}
