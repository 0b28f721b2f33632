//! Static path search for ppide, behind one trait: [`Planner`].
//!
//! Two planners: [`PaperSearch`], the paper's Algorithm 1 (left and right candidate paths,
//! path1 and path2, around the obstacles that cut pq; the shorter wins), made safe by checking
//! every leg with reach and repairing it, and [`Visgraph`], the exact Euclidean shortest path,
//! the reference every other planner is judged against. Both return a [`Plan`].
//!
//! ```
//! use ppide_geometry::{DVec2, Obstacle, Segment, Workspace, World};
//! use ppide_search::{PaperSearch, Planner, Visgraph};
//!
//! let ws = Workspace::new(DVec2::ZERO, DVec2::splat(100.0)).unwrap();
//! let wall = Segment::new(DVec2::new(40.0, 20.0), DVec2::new(40.0, 60.0)).unwrap();
//! let world = World::new(ws, vec![Obstacle::Linear(wall)]);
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

mod paper;
mod smooth;
mod visgraph;

pub use paper::{MAX_REPAIR_DEPTH, MAX_SEARCH_CALLS, PaperSearch};
pub use smooth::shortcut;
pub use visgraph::{Visgraph, shortest_path};

use ppide_geometry::{DVec2, World};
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
}

impl Plan {
    /// A plan that needed neither repair nor fallback.
    pub fn new(path: Vec<DVec2>) -> Plan {
        Plan {
            path,
            repairs: 0,
            fallback: false,
        }
    }

    /// Total Euclidean length.
    pub fn length(&self) -> f64 {
        path_length(&self.path)
    }
}

/// Total Euclidean length of a polyline.
pub fn path_length(path: &[DVec2]) -> f64 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Why no plan was returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanError {
    /// No collision-free path exists.
    NoPath,
    /// The start or goal is outside the workspace or inside an obstacle.
    BlockedEndpoint {
        /// "start" or "goal".
        which: &'static str,
    },
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::NoPath => write!(f, "no path"),
            PlanError::BlockedEndpoint { which } => {
                write!(f, "{which}: outside the workspace or inside an obstacle")
            }
        }
    }
}

impl std::error::Error for PlanError {}

/// A static planner: a path from start to goal in one world.
pub trait Planner {
    /// The planner's name in outputs (`paper`, `visgraph`, ...).
    fn name(&self) -> &'static str;
    /// Plans from `start` to `goal`.
    fn plan(&self, world: &World, start: DVec2, goal: DVec2) -> Result<Plan, PlanError>;
}

pub(crate) fn check_endpoints(world: &World, start: DVec2, goal: DVec2) -> Result<(), PlanError> {
    if !world.point_is_free(start) {
        return Err(PlanError::BlockedEndpoint { which: "start" });
    }
    if !world.point_is_free(goal) {
        return Err(PlanError::BlockedEndpoint { which: "goal" });
    }
    Ok(())
}
