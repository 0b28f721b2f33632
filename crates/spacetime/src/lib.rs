//! A space-time reference for ppide: the earliest-arrival collision-free trajectory of the
//! robot among the *true* moving obstacles, the yardstick PPIDE and A* are measured against.
//!
//! Like the oracle predictor, it is a reference and not a real-time method: it reads every
//! obstacle's motion from the scenario, plans the whole trajectory before the first round
//! ([`plan`]), and then replays it round by round in the same harness as the other planners
//! ([`Reference`], a `ppide_sim::OracleController`), so that its motion is executed, judged and
//! traced exactly like theirs.
//!
//! The search is safe interval path planning (SIPP, Phillips and Likhachev 2011) on a lattice
//! of [`ReferenceSettings::cell`] metres (default: the workspace's longer side / 400, 0.25 m on Table
//! 3's 100 m scenes), 16-connected by default ([`Moves`]), with the exact start and goal joined
//! to the lattice points near them. The robot moves at v0 along edges and may wait at any
//! vertex for any real time. A lattice point is safe when every obstacle is at least the
//! robot's radius + margin + [`CLEARANCE_SLACK`] plus half the longest edge away, which makes
//! every move between safe points safe; safe intervals come from the obstacles' closed-form
//! motions with a distance bound (the search and the intervals are crate ppide-sipp's, shared
//! with the loop's receding-horizon planner); the joins of the start and goal are
//! checked continuously. SIPP returns the earliest arrival on the lattice under these rules. A
//! greedy any-angle pass (`shorten`) then straightens it wherever the continuous check allows,
//! never arriving anywhere later than the lattice trajectory, so the arrival only improves
//! ([`ReferencePlan::lattice_arrival`] keeps the lattice's). The trajectory returned has passed the
//! collision judge round by round, exactly as the harness will execute it. How far above the
//! continuous optimum it can be is measured in docs/reference.md.
//!
//! - [`plan`]: the trajectory ([`ReferencePlan`]) or why there is none ([`NoTrajectory`]).
//! - [`Reference`]: the controller that replays it; [`reference_run`] runs it in the harness.
//! - [`reference_batch`] and [`compare`]: the reference on Table 3's scenes and the yardstick
//!   figures (time ratios, collisions in avoidable runs) for `ppide bench --reference`.
//!
//! ```
//! use ppide_scene::Scenario;
//! use ppide_spacetime::{ReferenceSettings, plan, reference_run};
//!
//! // A wall sweeping down across the robot's straight line just as the robot gets there.
//! let scenario = Scenario::from_json(r#"{
//!   "workspace": {"min": [0, 0], "max": [40, 40]}, "start": [2, 20], "goal": [38, 20],
//!   "obstacles": [{"kind": "segment", "vertices": [[15, 26], [25, 26]],
//!                  "motion": {"type": "linear", "velocity": [0, -1]}}]
//! }"#).unwrap();
//! let problem = scenario.validate_dynamic().unwrap();
//! let found = plan(&problem, &ReferenceSettings::default()).unwrap();
//! // Never faster than the straight line at v0, never slower than the lattice's optimum.
//! assert!(36.0 / 3.0 <= found.arrival && found.arrival <= found.lattice_arrival);
//! let run = reference_run(&problem, 0.0);
//! assert!(run.report.result.reached && run.report.result.collisions == 0);
//! assert_eq!(run.reference_time, Some(found.arrival));
//! assert_eq!(run.report.result.travel_time, found.arrival);
//! ```
//!
//! No IO. Deterministic: the same problem and settings give the same trajectory; only the
//! measured compute times differ.

mod batch;
mod controller;

pub use batch::{Comparison, SeededReference, Yardstick, compare, compare_with, reference_batch};
pub use controller::{Reference, ReferenceRun, reference_run, reference_run_with};
pub use ppide_sipp::Moves;

use ppide_geometry::Workspace;
use ppide_scene::DynamicProblem;
use ppide_sim::{PlanVerdict, TimedPath, judge_plan};
use ppide_sipp::{Among, Bounds, Field, FieldFrame, Hop, Lattice, Need, Target};
use serde::Serialize;
use std::fmt;

/// The planner name the reference's reports and records carry. It plans once, with every
/// obstacle's true future: tables print `n/a` for its predictor, safety mode, unsafe rounds and
/// per-round compute, which are the loop's and not its.
pub const REFERENCE_PLANNER: &str = "spacetime";

/// Clearance kept beyond the robot's radius and margin, m: the judge sub-steps motions that are
/// not uniform translations in steps of `SUBSTEP_MOVE` and may misjudge a graze closer than
/// that; keeping this much more makes its verdict certain.
pub const CLEARANCE_SLACK: f64 = ppide_sim::SUBSTEP_MOVE;

/// The default lattice: this many cells along the workspace's longer side (0.25 m on 100 m).
pub const DEFAULT_CELLS_PER_SIDE: f64 = 400.0;

/// The most lattice points (2²², a 0.05 m lattice on 100 m): memory is a few words a point.
pub const MAX_LATTICE_POINTS: usize = 1 << 22;

/// The most states one search may expand before it gives up.
pub const MAX_EXPANSIONS: usize = 4_000_000;

/// The most states (vertex, safe interval) one search may create before it gives up: about
/// 25 bytes each.
pub const MAX_STATES: usize = 8_000_000;

/// The first horizon, as a multiple of the straight-line time |pq| / v0 (at least
/// [`MIN_FIRST_HORIZON`]); it doubles, up to the time limit, while no trajectory is found. The
/// answer does not depend on it: only the work does.
pub const FIRST_HORIZON_FACTOR: f64 = 2.0;

/// The shortest first horizon, s.
pub const MIN_FIRST_HORIZON: f64 = 30.0;

/// How the reference plans.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReferenceSettings {
    /// Clearance beyond the robot's radius, m (0: collision-free by the judge's rules only).
    pub margin: f64,
    /// Lattice spacing, m (`None`: the workspace's longer side / [`DEFAULT_CELLS_PER_SIDE`]).
    pub cell: Option<f64>,
    /// The moves between lattice points.
    pub moves: Moves,
}

impl Default for ReferenceSettings {
    fn default() -> ReferenceSettings {
        ReferenceSettings {
            margin: 0.0,
            cell: None,
            moves: Moves::Sixteen,
        }
    }
}

impl ReferenceSettings {
    /// The default settings with a margin.
    pub fn with_margin(margin: f64) -> ReferenceSettings {
        ReferenceSettings {
            margin,
            ..ReferenceSettings::default()
        }
    }

    /// The lattice spacing on a workspace, m.
    pub fn cell_on(&self, ws: &Workspace) -> f64 {
        let extent = ws.max() - ws.min();
        self.cell
            .unwrap_or(extent.x.max(extent.y) / DEFAULT_CELLS_PER_SIDE)
    }

    /// Lattice points on a workspace (a float: it may be huge for a bad cell).
    pub fn lattice_points(&self, ws: &Workspace) -> f64 {
        let extent = ws.max() - ws.min();
        let cell = self.cell_on(ws);
        ((extent.x / cell).floor() + 1.0) * ((extent.y / cell).floor() + 1.0)
    }
}

/// A planned trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferencePlan {
    /// From (0, start) to (arrival, goal), at most v0 between samples, waiting where two
    /// samples share a position.
    pub motion: TimedPath,
    /// When it reaches the goal, s.
    pub arrival: f64,
    /// When the lattice trajectory, before the any-angle pass, reaches it, s.
    pub lattice_arrival: f64,
    /// What the search did.
    pub stats: ReferenceStats,
}

/// What a search did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReferenceStats {
    /// The lattice spacing, m.
    pub cell: f64,
    /// The moves.
    pub moves: Moves,
    /// The horizon of the search that succeeded (or the last one), s.
    pub horizon: f64,
    /// States expanded, over every horizon tried.
    pub expansions: usize,
    /// States created by the last search.
    pub states: usize,
    /// Distance queries made for the safe intervals, over every horizon tried.
    pub queries: u64,
}

/// Why there is no trajectory.
#[derive(Debug, Clone, PartialEq)]
pub enum NoTrajectory {
    /// At t = 0 an obstacle is closer to the start than the robot's radius + margin +
    /// [`CLEARANCE_SLACK`].
    StartBlocked,
    /// No lattice trajectory reaches the goal by the time limit.
    Unreachable {
        /// The time limit, s.
        time_limit: f64,
    },
    /// The search reached [`MAX_EXPANSIONS`] or [`MAX_STATES`].
    WorkLimit {
        /// States expanded.
        expansions: usize,
    },
    /// The lattice would have more than [`MAX_LATTICE_POINTS`] points, or the cell is not a
    /// positive number.
    Lattice {
        /// The cell asked for, m.
        cell: f64,
    },
    /// The judge found a collision in the planned trajectory. The rules above exclude it; this
    /// is a guard, never a silent pass.
    Rejected {
        /// When, s.
        time: f64,
        /// Which obstacle.
        obstacle: usize,
    },
}

impl fmt::Display for NoTrajectory {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NoTrajectory::StartBlocked => write!(
                f,
                "an obstacle is within the robot's radius + margin + {CLEARANCE_SLACK} m of the \
                 start at t = 0"
            ),
            NoTrajectory::Unreachable { time_limit } => write!(
                f,
                "no collision-free trajectory reaches the goal within the time limit of \
                 {time_limit} s"
            ),
            NoTrajectory::WorkLimit { expansions } => write!(
                f,
                "the search stopped at its bound after {expansions} expansions"
            ),
            NoTrajectory::Lattice { cell } => write!(
                f,
                "a lattice of {cell} m cells is not allowed here (at most {MAX_LATTICE_POINTS} \
                 points)"
            ),
            NoTrajectory::Rejected { time, obstacle } => write!(
                f,
                "the judge found a collision with obstacles[{obstacle}] at {time} s in the \
                 planned trajectory (a bug: please report it)"
            ),
        }
    }
}

impl std::error::Error for NoTrajectory {}

/// In JSON, the reason in words (a bench line's `reference_failure`).
impl Serialize for NoTrajectory {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// The earliest-arrival collision-free trajectory from the start to the goal, among the true
/// obstacle motions, on the lattice.
pub fn plan(
    problem: &DynamicProblem,
    settings: &ReferenceSettings,
) -> Result<ReferencePlan, NoTrajectory> {
    let cell = settings.cell_on(&problem.workspace);
    let mut stats = ReferenceStats {
        cell,
        moves: settings.moves,
        horizon: 0.0,
        expansions: 0,
        states: 0,
        queries: 0,
    };
    if problem.start == problem.goal {
        return Ok(ReferencePlan {
            motion: TimedPath::from_samples(vec![(0.0, problem.start)]),
            arrival: 0.0,
            lattice_arrival: 0.0,
            stats,
        });
    }
    let lattice = Lattice::new(
        &problem.workspace,
        cell,
        settings.moves,
        problem.start,
        problem.goal,
        MAX_LATTICE_POINTS,
    )
    .ok_or(NoTrajectory::Lattice { cell })?;
    let need = problem.radius + settings.margin + CLEARANCE_SLACK;
    let needs = vec![Need::constant(need); problem.obstacles.len()];
    let straight = problem.start.distance(problem.goal) / problem.speed;
    let mut horizon = (FIRST_HORIZON_FACTOR * straight)
        .max(MIN_FIRST_HORIZON)
        .min(problem.time_limit);
    loop {
        let frame = FieldFrame {
            quantum: ppide_sipp::QUANTUM,
            origin: 0.0,
            horizon,
            speed: problem.speed,
        };
        let mut field = Field::new(&problem.obstacles, &needs, &lattice, frame);
        let bounds = Bounds {
            horizon,
            max_expansions: MAX_EXPANSIONS,
            max_states: MAX_STATES,
            ceiling: f64::INFINITY,
            weight: 1.0,
        };
        let (outcome, expansions) =
            ppide_sipp::search(&mut field, &lattice, problem.speed, bounds, Target::Goal);
        stats.horizon = horizon;
        stats.expansions += expansions;
        stats.states = field.states();
        stats.queries += field.queries;
        match outcome {
            ppide_sipp::SearchOutcome::Found(hops, _) => {
                return finish(problem, &lattice, &hops, &needs, stats);
            }
            ppide_sipp::SearchOutcome::StartBlocked => return Err(NoTrajectory::StartBlocked),
            ppide_sipp::SearchOutcome::Limit => return Err(NoTrajectory::WorkLimit { expansions }),
            ppide_sipp::SearchOutcome::Exhausted if horizon >= problem.time_limit => {
                return Err(NoTrajectory::Unreachable {
                    time_limit: problem.time_limit,
                });
            }
            ppide_sipp::SearchOutcome::Exhausted => {
                horizon = (2.0 * horizon).min(problem.time_limit)
            }
        }
    }
}

/// The trajectory of a solution, shortened, and judged as the harness will execute it (the
/// lattice trajectory itself if the shortened one were refused).
fn finish(
    problem: &DynamicProblem,
    lattice: &Lattice,
    hops: &[Hop],
    needs: &[Need],
    stats: ReferenceStats,
) -> Result<ReferencePlan, NoTrajectory> {
    let coarse = ppide_sipp::samples(lattice, hops);
    let lattice_arrival = hops.last().map_or(0.0, |h| h.arrive);
    let among = Among {
        obstacles: &problem.obstacles,
        needs,
        origin: 0.0,
        speed: problem.speed,
    };
    let short = ppide_sipp::shorten(among, &coarse, true);
    let mut refusal = None;
    for s in [short, coarse] {
        let motion = TimedPath::from_samples(s);
        match judge_plan(problem, &motion) {
            PlanVerdict::Clear => {
                return Ok(ReferencePlan {
                    arrival: motion.end().0,
                    motion,
                    lattice_arrival,
                    stats,
                });
            }
            PlanVerdict::Collision(c) => {
                refusal.get_or_insert(NoTrajectory::Rejected {
                    time: c.time,
                    obstacle: c.obstacle,
                });
            }
            PlanVerdict::Late => {
                refusal.get_or_insert(NoTrajectory::Unreachable {
                    time_limit: problem.time_limit,
                });
            }
        }
    }
    Err(refusal.unwrap_or(NoTrajectory::StartBlocked))
}
