//! CrowdNav-style crowds as ppide scenarios: a benchmark that crowd-navigation users know.
//!
//! CrowdNav (Chen et al., "Crowd-Robot Interaction", ICRA 2019) tests a robot of radius 0.3 m
//! at 1 m/s crossing from (0, −4) to (0, 4) among five humans who walk by ORCA and do not see
//! the robot (its "invisible" setting), in rounds of 0.25 s with a 25 s limit. This crate
//! builds the same episodes: [`place`] puts the humans by CrowdNav's rules ([`Crossing::Circle`]:
//! on a circle of 4 m with noise, each walking to the opposite point; [`Crossing::Square`]: from
//! one side of a 10 m square to the other), [`simulate`] walks them with ORCA (the `dodgy_2d`
//! crate, a port of the RVO2 library CrowdNav uses, with CrowdNav's parameters
//! [`CROWDNAV_ORCA`]), and [`generate`] writes the episode as a [`Scenario`]: every human a
//! 12-gon covering its disc on a `trajectory` of its positions every round, the robot, the
//! round and the time limit. docs/crowdnav.md has the benchmark; docs/scenario.md the file.
//!
//! ```
//! use ppide_crowd::{CrowdParams, Crossing, generate};
//!
//! let params = CrowdParams { crossing: "circle".parse().unwrap(), humans: 5, seed: 1 };
//! let scenario = generate(&params).unwrap();
//! assert_eq!(scenario.obstacles.len(), 5);
//! assert_eq!((scenario.start, scenario.goal), ([0.0, -4.0], [0.0, 4.0]));
//! let problem = scenario.validate_dynamic().unwrap();
//! assert_eq!((problem.round, problem.time_limit), (0.25, 25.0));
//! // The same seed, the same bytes.
//! assert_eq!(generate(&params).unwrap().to_json(), scenario.to_json());
//! assert!("triangle".parse::<Crossing>().is_err());
//! ```
//!
//! Bounded work: at most [`MAX_HUMANS`] humans, [`MAX_PLACEMENT_TRIES`] tries to place each,
//! and [`orca::STEPS`] rounds of ORCA, each O(humans² log humans). Deterministic: the
//! placement is seeded (ChaCha8) and ORCA is plain f32 arithmetic without randomness (dodgy_2d
//! draws a random direction only when two overlapping agents' relative velocity equals their
//! offset divided by the round, exactly, in f32: a coincidence the same-bytes tests would
//! expose). No IO.

pub mod orca;
mod placement;

pub use orca::{CROWDNAV_ORCA, OrcaParams, simulate};
pub use placement::{Human, place};

use ppide_scene::{
    MotionSpec, ObstacleSpec, RobotSpec, Scenario, ShapeKind, TrajectorySpec, WorkspaceSpec,
    disc_polygon,
};
use std::fmt;

/// The circle the robot crosses and the circle-crossing humans start on, radius m (CrowdNav's
/// `circle_radius`).
pub const CIRCLE_RADIUS: f64 = 4.0;
/// The square the square-crossing humans cross, side m (CrowdNav's `square_width`).
pub const SQUARE_WIDTH: f64 = 10.0;
/// A human's radius, m.
pub const HUMAN_RADIUS: f64 = 0.3;
/// A human's preferred (and top) speed, m/s.
pub const HUMAN_SPEED: f64 = 1.0;
/// The bound the crowds declare on every point's speed, m/s: a human's top speed, and 0.01 m/s
/// for the tracks' millimetre rounding (up to 0.006 m/s over a 0.25 s step).
pub const SPEED_BOUND: f64 = HUMAN_SPEED + 0.01;
/// The robot's radius, m.
pub const ROBOT_RADIUS: f64 = 0.3;
/// The robot's top speed, m/s.
pub const ROBOT_SPEED: f64 = 1.0;
/// The round, s (CrowdNav's `time_step`).
pub const ROUND: f64 = 0.25;
/// The time limit, s (CrowdNav's `time_limit`).
pub const TIME_LIMIT: f64 = 25.0;
/// Extra room between discs at placement, m (CrowdNav's `discomfort_dist`).
pub const DISCOMFORT_DIST: f64 = 0.2;
/// The default crowd: CrowdNav's `human_num`.
pub const DEFAULT_HUMANS: usize = 5;
/// The most humans in one scenario.
pub const MAX_HUMANS: usize = 30;
/// Tries to place one human before the placement gives up (CrowdNav tries for ever).
pub const MAX_PLACEMENT_TRIES: usize = 10_000;
/// The workspace: the square of this half-side about the origin, m, unless a human walks
/// further out (then it grows: see [`workspace`]).
pub const WORKSPACE_HALF_SIDE: f64 = 7.0;
/// Room kept between every human's disc and the workspace's wall, m: three robot radii (its
/// diameter plus its radius), so that the wall never stops the robot from going round a human.
pub const WALL_ROOM: f64 = 0.9;

/// How far two humans' discs may overlap, m: ORCA keeps them apart only approximately here.
/// dodgy_2d departs from RVO2 on purpose (its per-agent `avoidance_responsibility`): an agent
/// of a pair that is not yet on a collision course may take all of the avoidance slack rather
/// than half of it, so two humans turning towards each other can overshoot into overlap. With
/// five humans, over 10,000 exploration episodes of each crossing (seeds 100001 to 110000),
/// the closest two centres came was 0.479 m (circle) and 0.416 m (square), where discs 0.6 m
/// apart touch; 13% and 4% of the episodes had an overlap, at 0.022% and 0.005% of the pairs'
/// samples. With RVO2's half share patched into dodgy_2d (a measurement outside the
/// repository), the closest in 1,000 episodes of each was 0.617 m, no overlap. This tolerance
/// covers every one of those 20,000 episodes.
pub const SEPARATION_TOLERANCE: f64 = 0.2;

/// The robot's start, (0, −[`CIRCLE_RADIUS`]).
pub fn robot_start() -> [f64; 2] {
    [0.0, -CIRCLE_RADIUS]
}

/// The robot's goal, (0, [`CIRCLE_RADIUS`]).
pub fn robot_goal() -> [f64; 2] {
    [0.0, CIRCLE_RADIUS]
}

/// How the humans are placed: CrowdNav's `circle_crossing` or `square_crossing`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// On a circle, each to the opposite point.
    Circle,
    /// From one side of a square to the other.
    Square,
}

impl fmt::Display for Crossing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Crossing::Circle => "circle",
            Crossing::Square => "square",
        })
    }
}

impl std::str::FromStr for Crossing {
    type Err = CrowdError;
    fn from_str(s: &str) -> Result<Crossing, CrowdError> {
        match s {
            "circle" => Ok(Crossing::Circle),
            "square" => Ok(Crossing::Square),
            _ => Err(CrowdError::UnknownCrossing(s.to_string())),
        }
    }
}

/// One episode's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrowdParams {
    /// The placement rule.
    pub crossing: Crossing,
    /// How many humans (0 to [`MAX_HUMANS`]).
    pub humans: usize,
    /// The placement's seed.
    pub seed: u64,
}

/// Why no crowd was made.
#[derive(Debug, Clone, PartialEq)]
pub enum CrowdError {
    /// Not `circle` or `square`.
    UnknownCrossing(String),
    /// More than [`MAX_HUMANS`].
    Humans(usize),
    /// Human `index` found no free place in [`MAX_PLACEMENT_TRIES`] tries.
    Placement {
        /// The human, from 0.
        index: usize,
    },
}

impl fmt::Display for CrowdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CrowdError::UnknownCrossing(s) => {
                write!(
                    f,
                    "crowd: unknown crossing `{s}`, expected `circle` or `square`"
                )
            }
            CrowdError::Humans(n) => write!(f, "humans: {n} humans, at most {MAX_HUMANS}"),
            CrowdError::Placement { index } => write!(
                f,
                "humans: no free place for human {index} in {MAX_PLACEMENT_TRIES} tries"
            ),
        }
    }
}

impl std::error::Error for CrowdError {}

/// Rounds to the millimetre, as `ppide gen` writes coordinates.
fn mm(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// The square about the origin that holds every human's disc with [`WALL_ROOM`] to spare:
/// half-side [`WORKSPACE_HALF_SIDE`], or more (in whole metres) if a human walks further out.
pub fn workspace(samples: &[Vec<[f64; 3]>]) -> WorkspaceSpec {
    let reach = samples
        .iter()
        .flatten()
        .map(|s| s[1].abs().max(s[2].abs()))
        .fold(CIRCLE_RADIUS, f64::max);
    let half = WORKSPACE_HALF_SIDE.max((reach + HUMAN_RADIUS + WALL_ROOM).ceil());
    WorkspaceSpec {
        min: [-half, -half],
        max: [half, half],
    }
}

/// One CrowdNav-style episode as a scenario.
pub fn generate(params: &CrowdParams) -> Result<Scenario, CrowdError> {
    if params.humans > MAX_HUMANS {
        return Err(CrowdError::Humans(params.humans));
    }
    let humans = place(params.crossing, params.humans, params.seed)?;
    let samples: Vec<Vec<[f64; 3]>> = simulate(&humans, &CROWDNAV_ORCA)
        .into_iter()
        .map(|track| {
            track
                .into_iter()
                .map(|[t, x, y]| [t, mm(x), mm(y)])
                .collect()
        })
        .collect();
    let obstacles = samples
        .iter()
        .map(|track| ObstacleSpec {
            kind: ShapeKind::Polygon,
            vertices: disc_polygon([track[0][1], track[0][2]], HUMAN_RADIUS),
            motion: Some(MotionSpec::Trajectory(TrajectorySpec {
                samples: track.clone(),
                spin: None,
                bounce: None,
            })),
            present: None,
            spin_bound: None,
        })
        .collect();
    Ok(Scenario {
        workspace: workspace(&samples),
        start: robot_start(),
        goal: robot_goal(),
        obstacles,
        robot: Some(RobotSpec {
            speed: Some(ROBOT_SPEED),
            radius: Some(ROBOT_RADIUS),
        }),
        round: Some(ROUND),
        time_limit: Some(TIME_LIMIT),
        obstacle_speed_bound: Some(SPEED_BOUND),
        obstacle_spin_bound: None,
    })
}
