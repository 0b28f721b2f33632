//! Static path search for ppide, behind one trait: [`Planner`].
//!
//! Two planners: [`PaperSearch`], the paper's Algorithm 1 (left and right candidate paths,
//! path1 and path2, around the obstacles that cut pq; the shorter wins), made safe by checking
//! every leg with reach and repairing it, and [`Visgraph`], the exact Euclidean shortest path,
//! the reference every other planner is judged against. Both return a [`Plan`]. For a static
//! world queried many times, [`Visgraph::prepare`] builds the optimum's visibility graph (its
//! nodes and every edge between them) once and [`Prepared::query`] answers each start/goal pair
//! as [`Visgraph::plan`] would, bit for bit.
//!
//! ```
//! use ppide_geometry::{DVec2, Obstacle, Segment, Workspace, World};
//! use ppide_search::{PaperSearch, Planner, Visgraph};
//!
//! let ws = Workspace::new(DVec2::ZERO, DVec2::splat(100.0)).unwrap();
//! let wall = Segment::new(DVec2::new(40.0, 20.0), DVec2::new(40.0, 60.0)).unwrap();
//! let world = World::new(ws, vec![Obstacle::Segment(wall)]);
//! let (p, q) = (DVec2::new(5.0, 50.0), DVec2::new(95.0, 50.0));
//!
//! let best = Visgraph.plan(&world, p, q).unwrap();
//! assert_eq!(best.path, vec![p, DVec2::new(40.0, 60.0), q]);
//! let paper = PaperSearch::default().plan(&world, p, q).unwrap();
//! assert!(paper.length() >= best.length());
//! assert_eq!(world.path_defect(&paper.path), None);
//! ```
//!
//! This crate depends only on ppide-geometry: it knows nothing of JSON, files or time.

mod open;
mod paper;
#[doc(hidden)]
pub mod reference;
mod smooth;
mod visgraph;

pub use open::OpenEntry;
pub use paper::{MAX_REPAIR_DEPTH, MAX_SEARCH_CALLS, PaperSearch};
pub use smooth::shortcut;
pub use visgraph::{MAX_PREPARED_EDGES, Prepared, Visgraph, shortest_path};

use ppide_geometry::{DVec2, Defect, World, path_length};
use std::fmt;

/// A planned path and what it took to get it.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// From start to goal; every leg passes reach.
    pub path: Vec<DVec2>,
    /// How many blocked legs or turns were re-planned (0 for planners that need none).
    pub repairs: u32,
    /// Whether the planner gave up and returned the exact optimum instead.
    pub fallback: bool,
    /// Whether the planner's own path failed its final exact check ([`verified`]) and the
    /// exact optimum was returned instead. That is a bug in the planner, not a give-up, so it
    /// is counted apart from `fallback` (which stays false then); it should never happen.
    pub self_check_failed: bool,
}

impl Plan {
    /// A plan that needed neither repair nor fallback.
    pub fn new(path: Vec<DVec2>) -> Plan {
        Plan {
            path,
            repairs: 0,
            fallback: false,
            self_check_failed: false,
        }
    }

    /// Total Euclidean length.
    pub fn length(&self) -> f64 {
        path_length(&self.path)
    }
}

/// Which end of a path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endpoint {
    /// The start p.
    Start,
    /// The goal q.
    Goal,
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

/// Why no plan was returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanError {
    /// No collision-free path exists.
    NoPath,
    /// The start or goal is outside the workspace or inside an obstacle.
    BlockedEndpoint(Endpoint),
    /// The planner found a path of its own kind (a grid path, say) but none that passes the
    /// exact check ([`World::path_defect`]); the defect is the last one found. Planners
    /// verify what they return, so this is said instead of returning an invalid path.
    InvalidPath(Defect),
    /// The problem is too large for this planner's documented limits (a grid of more than
    /// `limit` cells, say).
    TooLarge {
        /// What the problem needs.
        needed: usize,
        /// The limit.
        limit: usize,
    },
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::NoPath => write!(f, "no path"),
            PlanError::BlockedEndpoint(which) => {
                write!(f, "{which}: outside the workspace or inside an obstacle")
            }
            PlanError::InvalidPath(defect) => {
                write!(f, "no path that passes the exact check ({defect:?})")
            }
            PlanError::TooLarge { needed, limit } => {
                write!(
                    f,
                    "the problem needs {needed} cells, more than the limit of {limit}"
                )
            }
        }
    }
}

impl std::error::Error for PlanError {}

/// A static planner: a path from start to goal in one world.
///
/// Every implementation returns only paths that pass [`World::path_defect`] (use
/// [`verified`]), starting at `start` and ending at `goal`.
pub trait Planner {
    /// The planner's name in outputs (`paper`, `visgraph`, ...).
    fn name(&self) -> &'static str;
    /// Plans from `start` to `goal`.
    fn plan(&self, world: &World, start: DVec2, goal: DVec2) -> Result<Plan, PlanError>;
}

/// The start/goal check every planner begins with: both must be free points of `world`.
pub fn check_endpoints(world: &World, start: DVec2, goal: DVec2) -> Result<(), PlanError> {
    if !world.point_is_free(start) {
        return Err(PlanError::BlockedEndpoint(Endpoint::Start));
    }
    if !world.point_is_free(goal) {
        return Err(PlanError::BlockedEndpoint(Endpoint::Goal));
    }
    Ok(())
}

/// The plan, if its path runs from `start` to `goal` and passes the exact check; otherwise
/// the defect as [`PlanError::InvalidPath`]. Every planner's last step.
pub fn verified(world: &World, start: DVec2, goal: DVec2, plan: Plan) -> Result<Plan, PlanError> {
    let ends_ok = plan.path.first() == Some(&start) && plan.path.last() == Some(&goal);
    if !ends_ok {
        return Err(PlanError::InvalidPath(Defect::Vertex(0)));
    }
    match world.path_defect(&plan.path) {
        None => Ok(plan),
        Some(d) => Err(PlanError::InvalidPath(d)),
    }
}
