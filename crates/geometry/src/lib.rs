//! Exact 2D geometry for ppide: the bottom of the crate graph.
//!
//! The main types are [`World`] (a [`Workspace`] rectangle and its [`Obstacle`]s), the
//! obstacles themselves ([`Segment`], the paper's linear set L, and [`Polygon`], the planar set
//! S), and [`Junction`], the free wedges of directions around a point where obstacle boundaries
//! meet, which answers in [`Sides`], [`Passage`]s and [`Wedge`]s (the visibility graph of the exact optimum
//! is built on it). The paper's two primitives are [`World::reach`] and [`dis`].
//!
//! `reach(p, q)` is exact: every decision goes through Shewchuk's adaptive `orient2d` (the
//! `robust` crate) or plain coordinate comparisons, never an epsilon. A point robot may graze a
//! vertex or slide along an edge, but may not cross a segment, enter a polygon's interior, or
//! slip between obstacles that touch.
//!
//! ```
//! use glam::DVec2;
//! use ppide_geometry::{Obstacle, Polygon, Segment, Workspace, World, dis};
//!
//! let ws = Workspace::new(DVec2::ZERO, DVec2::splat(10.0)).unwrap();
//! let wall = Segment::new(DVec2::new(5.0, 2.0), DVec2::new(5.0, 8.0)).unwrap();
//! let square = Polygon::new(vec![
//!     DVec2::new(1.0, 1.0), DVec2::new(2.0, 1.0), DVec2::new(2.0, 2.0), DVec2::new(1.0, 2.0),
//! ]).unwrap();
//! let world = World::new(ws, vec![Obstacle::Segment(wall), Obstacle::Polygon(square)]);
//!
//! let (p, q) = (DVec2::new(3.0, 5.0), DVec2::new(7.0, 5.0));
//! assert!(!world.reach(p, q));                      // the wall is in the way
//! assert!(world.reach(p, DVec2::new(5.0, 8.0)));    // grazing its endpoint is fine
//! assert!(!world.reach(DVec2::new(1.0, 1.0), DVec2::new(2.0, 2.0))); // a polygon diagonal
//! assert_eq!(dis(p, q), 4.0);
//! ```
//!
//! This crate knows nothing of JSON, files, planners or time; it does no IO.

mod distance;
mod grid;
mod hull;
mod inflate;
mod junction;
mod predicates;
mod shapes;
mod world;

pub use distance::{distance_point_segment, distance_segment_segment};
pub use glam::DVec2;
pub use hull::convex_hull;
pub use inflate::{
    INFLATE_SIDES, INFLATE_SLACK, INFLATE_TOLERANCE, inflate, inflate_all, sides_for,
};
pub use junction::{Junction, Passage, Sides, Wedge};
pub use predicates::{SegmentsMeet, collinear_between, on_segment, orient, segments_meet};
pub use shapes::{Aabb, Location, Obstacle, Polygon, Segment, ShapeError, Workspace, rigid};
pub use world::{Defect, LegProfile, Memo, PathFacts, World, dis, path_length, ratio};
