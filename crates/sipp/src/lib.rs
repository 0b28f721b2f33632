//! Safe-interval path planning in space-time for ppide: a lattice over (part of) the workspace,
//! the safe intervals of its points among moving obstacles, and the SIPP search over them.
//!
//! One machinery serves two planners. The space-time reference (crate ppide-spacetime) asks
//! for the earliest arrival at the goal among the *true* obstacle motions ([`Target::Goal`]).
//! The loop's receding-horizon planner (crate ppide-planner) asks, every round, for the best
//! trajectory over the next seconds among the *predicted* motions, with a clearance that grows
//! with the time ahead ([`Need`]), judged by a [`Guide`]'s time to go beyond the horizon
//! ([`Target::Horizon`]).
//!
//! - [`Lattice`]: points every `cell` metres, 8- or 16-connected ([`Moves`]), plus the exact
//!   start and goal joined to the points near them.
//! - [`Field`]: each vertex's safe intervals, computed lazily from distance bounds, after a
//!   time origin ([`FieldFrame`]).
//! - [`search`]: SIPP (Phillips and Likhachev 2011) over (vertex, safe interval) states;
//!   [`samples`] turns its [`Hop`]s into timed samples, and [`shorten`] straightens them with
//!   the continuous check ([`clear`]), never later than the lattice schedule.
//!
//! ```
//! use ppide_geometry::{DVec2, Obstacle, Segment, Workspace};
//! use ppide_motion::{Motion, MovingObstacle, Trajectory};
//! use ppide_sipp::{Bounds, Field, FieldFrame, Lattice, Moves, Need, SearchOutcome, Target, search};
//!
//! // A wall sliding down across the straight line from (1, 5) to (9, 5) at 1 m/s.
//! let ws = Workspace::new(DVec2::ZERO, DVec2::splat(10.0)).unwrap();
//! let wall = Obstacle::Segment(Segment::new(DVec2::new(5.0, 6.0), DVec2::new(5.0, 9.0)).unwrap());
//! let obstacles = [MovingObstacle::new(
//!     wall,
//!     Motion::new(Trajectory::Linear { velocity: DVec2::new(0.0, -1.0) }),
//! )];
//! let needs = [Need::constant(0.3)];
//! let (start, goal) = (DVec2::new(1.0, 5.0), DVec2::new(9.0, 5.0));
//! let lattice = Lattice::new(&ws, 0.25, Moves::Sixteen, start, goal, 1 << 20).unwrap();
//! let frame = FieldFrame { quantum: ppide_sipp::QUANTUM, origin: 0.0, horizon: 60.0, speed: 2.0 };
//! let mut field = Field::new(&obstacles, &needs, &lattice, frame);
//! let bounds = Bounds {
//!     horizon: 60.0,
//!     max_expansions: 1_000_000,
//!     max_states: 1_000_000,
//!     ceiling: f64::INFINITY,
//!     weight: 1.0,
//! };
//! let (outcome, _) = search(&mut field, &lattice, 2.0, bounds, Target::Goal);
//! let SearchOutcome::Found(hops, arrival) = outcome else { panic!("{outcome:?}") };
//! assert_eq!(hops.last().unwrap().vertex, lattice.goal());
//! // Never sooner than the straight line at v0.
//! assert!(arrival >= 8.0 / 2.0);
//! ```
//!
//! Depends on geometry and motion only; no IO, no clocks, deterministic.

mod field;
mod lattice;
mod search;
mod shorten;

pub use field::{BLOCK, Field, FieldFrame, MAX_STEPS, Need, QUANTUM, Span, clear};
pub use lattice::{Lattice, Moves, Vertex};
pub use search::{Bounds, Guide, Hop, JOIN_STEP, MAX_JOIN_TRIALS, SearchOutcome, Target, search};
pub use shorten::{Among, LOOKAHEAD, shorten};

use ppide_geometry::DVec2;

/// The timed samples of the hops: wait where the robot is, then move. A run of equal lattice
/// moves without waiting is one straight piece at v0, so only its ends are kept.
pub fn samples(lattice: &Lattice, hops: &[Hop]) -> Vec<(f64, DVec2)> {
    let mut out: Vec<(f64, DVec2)> = vec![(0.0, lattice.position(lattice.start()))];
    let offset = |a: Hop, b: Hop| -> Option<(i64, i64)> {
        let ((i0, j0), (i1, j1)) = (lattice.coords(a.vertex)?, lattice.coords(b.vertex)?);
        Some((i1 as i64 - i0 as i64, j1 as i64 - j0 as i64))
    };
    for k in 1..hops.len() {
        let (from, to) = (hops[k - 1], hops[k]);
        let moved_on = k >= 2 && to.depart == from.arrive && from.depart == hops[k - 2].arrive;
        let same =
            moved_on && offset(hops[k - 2], from).is_some_and(|o| offset(from, to) == Some(o));
        if same {
            // Extend the straight piece that ends at `from`.
            out.pop();
        } else if out.last() != Some(&(to.depart, lattice.position(from.vertex))) {
            out.push((to.depart, lattice.position(from.vertex)));
        }
        out.push((to.arrive, lattice.position(to.vertex)));
    }
    out
}
