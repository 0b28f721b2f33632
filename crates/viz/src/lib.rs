//! Pictures of ppide runs, as strings: this crate builds SVG and HTML, the CLI writes them.
//!
//! - [`plan_svg`]: a workspace with its obstacles, start, goal and the path of every planner
//!   asked for, each in its own colour with length and R in the legend (like the paper's
//!   Fig. 1); [`disc_plan_svg`] for a disc robot, with the grown obstacles drawn faintly and
//!   the robot's disc at the start and the goal.
//! - [`strip_svg`]: four representative states of a dynamic run side by side, earlier poses
//!   dotted and the current path solid with nodes (the paper's Fig. 4).
//! - [`replay_html`]: one self-contained HTML file (inline SVG and a small script; no network,
//!   fonts or libraries) that replays a run in real time (1× is one simulated second a
//!   second), the robot and the obstacles moving smoothly between rounds, with play/pause, a
//!   slider, a speed control, a legend and, at the end, the run's outcome ([`outcome_text`]).
//! - [`plot`]: line plots and histograms for the tables.
//!
//! ```
//! use ppide_geometry::{DVec2, Obstacle, Segment, Workspace, World};
//! use ppide_viz::{PlannedPath, plan_svg};
//!
//! let ws = Workspace::new(DVec2::ZERO, DVec2::splat(10.0)).unwrap();
//! let wall = Segment::new(DVec2::new(5.0, 2.0), DVec2::new(5.0, 8.0)).unwrap();
//! let world = World::new(ws, vec![Obstacle::Segment(wall)]);
//! let path = vec![DVec2::new(1.0, 5.0), DVec2::new(5.0, 8.0), DVec2::new(9.0, 5.0)];
//! let svg = plan_svg("demo", &world, path[0], path[2], &[PlannedPath { name: "visgraph".into(), path }]);
//! assert!(svg.starts_with("<svg") && svg.contains("visgraph"));
//! ```
//!
//! Hand-built SVG rather than a plotting crate: the pictures are a few dozen elements whose
//! exact form (classes, y-up coordinates, a scale bar, attributes the replay updates in place)
//! matters more than a plotting crate's general axes, and it keeps the dependency list short.

mod check;
pub mod plot;
mod replay;
mod svg;

pub use check::{TraceError, TraceScenario, check_trace};
pub use replay::{outcome_text, replay_html, strip_svg};
pub use svg::{DiscRobot, Frame, PALETTE, PlannedPath, disc_plan_svg, plan_svg};
