//! Following a static plan for a given distance, as the paper's snapshot and swept modes move,
//! and what is left of a plan once the robot has moved along it.

use ppide_geometry::{DVec2, World};

/// How far (relative to the coordinates) a stop point may lie off its plan's leg and still be
/// taken as on it: the stop point is a rounded interpolation. Only decides whether last
/// round's plan is offered again; whether it is taken is decided exactly (`path_defect`).
const ON_PLAN: f64 = 1e-9;

/// The piece of `path` (from its start) of length at most `d`, and whether it ends at the end.
///
/// A stop point inside a leg is rounded, and on a leg that slides along an obstacle edge the
/// rounding can put it a hair inside the obstacle, from where no later plan could start. Such a
/// point is moved back along the leg (halving its distance from the leg's free start) until
/// `world`, the world the path was planned in, calls it free.
pub fn advance(world: &World, path: &[DVec2], d: f64) -> (Vec<DVec2>, bool) {
    let mut out = vec![path[0]];
    let mut left = d;
    for w in path.windows(2) {
        let len = w[0].distance(w[1]);
        if len <= left {
            out.push(w[1]);
            left -= len;
        } else {
            let mut f = left / len;
            let mut stop = w[0] + (w[1] - w[0]) * f;
            for _ in 0..64 {
                if world.point_is_free(stop) {
                    break;
                }
                f *= 0.5;
                stop = w[0] + (w[1] - w[0]) * f;
            }
            if !world.point_is_free(stop) {
                stop = w[0];
            }
            out.push(stop);
            return (out, false);
        }
    }
    (out, true)
}

/// What is left of a plan once the robot stands at `at` (a point on it), for the hysteresis.
pub(crate) fn rest_of_plan(path: &[DVec2], at: DVec2) -> Option<Vec<DVec2>> {
    let mut best: Option<(f64, usize)> = None;
    for (k, w) in path.windows(2).enumerate() {
        let d = ppide_geometry::distance_point_segment(at, w[0], w[1]);
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, k));
        }
    }
    let (d, k) = best?;
    if d > ON_PLAN * (1.0 + at.length()) {
        return None;
    }
    let mut rest = vec![at];
    rest.extend(path[k + 1..].iter().copied().filter(|v| *v != at));
    (rest.len() >= 2).then_some(rest)
}
