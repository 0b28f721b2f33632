//! What the robot may assume of how fast obstacles move: a declared bound, never read from
//! the motions themselves. It gives the reachable sets the guarded loop keeps its committed
//! motion out of, and the judge counts the obstacles that broke it.

use crate::MovingObstacle;

/// A declared bound on obstacle motion.
///
/// With `spin` absent, `speed` bounds the speed of every point of every obstacle, translation
/// and turning together. With `spin` declared, `speed` bounds the reference point's speed and
/// `spin` the turn rate, so a point `reach` metres from the reference point moves at most at
/// `speed + spin · reach`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedBound {
    /// m/s.
    pub speed: f64,
    /// rad/s, when declared.
    pub spin: Option<f64>,
}

/// Relative slack of the judge's bound check: the motions' speed bounds are computed in
/// floating point from rounded inputs, and a motion exactly at its bound must not count.
pub const BOUND_CHECK_SLACK: f64 = 1e-9;

impl SpeedBound {
    /// The fastest any point of an obstacle with this `reach` (the largest distance from its
    /// reference point to a vertex, m) may move, m/s.
    pub fn point_speed(&self, reach: f64) -> f64 {
        match self.spin {
            Some(w) => self.speed + w * reach,
            None => self.speed,
        }
    }

    /// Whether `o`'s motion over [t0, t1] breaks the bound: some point of it moves faster
    /// than the bound allows (its reference point or turn rate, with a spin bound declared).
    pub fn broken_by(&self, o: &MovingObstacle, t0: f64, t1: f64) -> bool {
        let over = |got: f64, bound: f64| got > bound * (1.0 + BOUND_CHECK_SLACK) + f64::EPSILON;
        match self.spin {
            Some(w) => {
                over(o.max_reference_speed(t0, t1), self.speed) || over(o.max_turn_rate(t0, t1), w)
            }
            None => over(o.max_vertex_speed(t0, t1), self.speed),
        }
    }
}
