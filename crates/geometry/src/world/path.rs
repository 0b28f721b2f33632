//! Path metrics (the paper's `dis`, length, ratio) and the path check behind
//! [`World::path_defect`].

use super::World;
use super::query::LegProfile;
use crate::junction::{Passage, Sides};
use glam::DVec2;
use smallvec::SmallVec;

/// The paper's `dis(p, q)`: the Euclidean distance.
#[inline]
pub fn dis(p: DVec2, q: DVec2) -> f64 {
    p.distance(q)
}

/// Total Euclidean length of a polyline.
pub fn path_length(path: &[DVec2]) -> f64 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// The paper's R: a path's `length` over the straight-line distance |start goal| (1 when start
/// and goal coincide).
///
/// ```
/// use ppide_geometry::{DVec2, ratio};
/// assert_eq!(ratio(15.0, DVec2::ZERO, DVec2::new(10.0, 0.0)), 1.5);
/// assert_eq!(ratio(0.0, DVec2::ONE, DVec2::ONE), 1.0);
/// ```
pub fn ratio(length: f64, start: DVec2, goal: DVec2) -> f64 {
    let straight = start.distance(goal);
    if straight > 0.0 {
        length / straight
    } else {
        1.0
    }
}

/// What is wrong with a path, as found by [`World::path_defect`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defect {
    /// Vertex `i` is outside the workspace or inside an obstacle.
    Vertex(usize),
    /// The leg from vertex `i` to vertex `i + 1` is not reachable.
    Leg(usize),
    /// At vertex `i` the path passes between touching obstacles (arrives and leaves in
    /// different free wedges).
    Turn(usize),
}

/// The answers a path check ([`World::path_defect`]) is made of, for a caller that already
/// holds some of them (a prepared visibility graph tested its legs when it was built), indexed
/// by the path's vertex or leg (leg i runs from vertex i to vertex i + 1). Every answer must be
/// the one the world gives ([`World::point_is_free`], [`World::leg_profile`], and
/// [`Junction::passage`](crate::Junction::passage) of [`World::junction`]);
/// [`World::path_defect_with`] then returns what [`World::path_defect`] returns.
pub trait PathFacts {
    /// [`World::point_is_free`] of vertex `i`, at `x`.
    fn point_is_free(&mut self, i: usize, x: DVec2) -> bool;
    /// [`World::leg_profile`] of leg `i`, from `p` to `q`.
    fn leg_profile(&mut self, i: usize, p: DVec2, q: DVec2) -> Option<LegProfile>;
    /// [`Junction::passage`](crate::Junction::passage) of the junction at vertex `i`, at `x`.
    fn passage(&mut self, i: usize, x: DVec2, from: Option<DVec2>, to: Option<DVec2>) -> Passage;
}

pub(super) struct Direct<'a>(pub(super) &'a World);

impl PathFacts for Direct<'_> {
    fn point_is_free(&mut self, _: usize, x: DVec2) -> bool {
        self.0.point_is_free(x)
    }
    fn leg_profile(&mut self, _: usize, p: DVec2, q: DVec2) -> Option<LegProfile> {
        self.0.leg_profile(p, q)
    }
    fn passage(&mut self, _: usize, x: DVec2, from: Option<DVec2>, to: Option<DVec2>) -> Passage {
        self.0.junction(x).passage(from, to)
    }
}

/// The body of [`World::path_defect`], over any [`PathFacts`].
pub(super) fn defect(w: &mut impl PathFacts, path: &[DVec2]) -> Option<Defect> {
    if let Some(i) = (0..path.len()).find(|&i| !w.point_is_free(i, path[i])) {
        return Some(Defect::Vertex(i));
    }
    let stops = stops(path);
    let mut legs = Vec::with_capacity(stops.len().saturating_sub(1));
    for pair in stops.windows(2) {
        // From the last copy of one stop to the next stop.
        let i = pair[1] - 1;
        match w.leg_profile(i, path[i], path[i + 1]) {
            Some(pr) => legs.push((i, pr)),
            None => return Some(Defect::Leg(i)),
        }
    }
    contact_runs(w, path, &stops, &legs)
}

/// The index of the first copy of every distinct stop of the path. A repeated vertex is no
/// motion, so it must not cut a run of contact or a turn in two: each half alone may look
/// free where the whole passes between touching obstacles.
fn stops(path: &[DVec2]) -> SmallVec<[usize; 16]> {
    (0..path.len())
        .filter(|&i| i == 0 || path[i] != path[i - 1])
        .collect()
}

/// The first stop where a run of contact has no side left to be pushed off to, given the
/// profiles of the legs between the stops (each with its index in the path).
fn contact_runs(
    w: &mut impl PathFacts,
    path: &[DVec2],
    stops: &[usize],
    legs: &[(usize, LegProfile)],
) -> Option<Defect> {
    let last = stops.len().checked_sub(1)?;
    // The sides of the contact run that reaches the stop, if the leg into it slides.
    let mut run: Option<Sides> = None;
    for (k, &i) in stops.iter().enumerate() {
        let from = (k > 0).then(|| path[stops[k - 1]]);
        let to = (k < last).then(|| path[stops[k + 1]]);
        let here = w
            .passage(i, path[i], from, to)
            .carry(run.unwrap_or(Sides::BOTH));
        if here.is_empty() {
            // At an end the run is the leg's own.
            return Some(if k == 0 {
                Defect::Leg(legs.first().map_or(0, |l| l.0))
            } else if k == last {
                Defect::Leg(legs[k - 1].0)
            } else {
                Defect::Turn(i)
            });
        }
        run = None;
        if let Some(&(j, pr)) = legs.get(k) {
            if let Some(head) = pr.head {
                let carried = here & head;
                if carried.is_empty() {
                    return Some(Defect::Leg(j));
                }
                if pr.through {
                    run = Some(carried);
                    continue;
                }
            }
            run = pr.tail;
        }
    }
    None
}
