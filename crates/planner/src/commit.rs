//! The guarded mode's choice of the round's committed motion: the receding choice when the
//! guard admits it, else the best admitted alternative (`Guard` says what is admitted).

use crate::choose::{Budget, Needs, Reach, evaluate};
use crate::guard::Guard;
use crate::receding::RouteGuide;
use ppide_geometry::DVec2;
use ppide_motion::MovingObstacle;
use ppide_sim::{Mission, TimedPath};
use ppide_sipp::Guide;

/// The speeds, as shares of the plan's, at which the plan's path is offered when the plan
/// itself is not admitted.
const SLOWER: [f64; 3] = [0.75, 0.5, 0.25];

/// What the prediction check ranks the alternatives with: the predicted trajectories, their
/// bounding discs, their needs and what is left of the round's check budget.
pub type Checks<'a> = (&'a [MovingObstacle], &'a [Reach], &'a Needs, &'a mut Budget);

/// What the round offers the guard.
pub struct Offer {
    /// This round's choice (its first round).
    pub chosen: TimedPath,
    /// The whole motion it was cut from, if it starts where the choice does.
    pub whole: Option<TimedPath>,
    /// Last round's contingency, if the robot is on it.
    pub kept: Option<TimedPath>,
}

/// The committed motion and its contingency.
pub struct Committed {
    /// This round's motion.
    pub first: TimedPath,
    /// The contingency from its end.
    pub way_out: TimedPath,
    /// Whether an alternative replaced the round's choice.
    pub replaced: bool,
}

/// The round's committed motion: the choice when it keeps out of the reachable sets and a
/// contingency from its end does; else last round's contingency, the plan's path slowed, or
/// standing still or a straight move, admitted likewise, the one predicted clear longest (then
/// nearest the goal along the route). `None` when none is admitted.
pub fn commit(
    p: &Mission,
    guard: &Guard,
    offer: Offer,
    (futures, reach, needs, budget): Checks,
    guide: &RouteGuide,
    (t, pos): (f64, DVec2),
) -> Option<Committed> {
    let end = t + p.round;
    let Offer {
        chosen,
        whole,
        kept,
    } = offer;
    let rest = whole.as_ref().map(|w| w.between(chosen.end().0, w.end().0));
    if let Some(way_out) = guard.admit(&chosen, rest.as_ref()) {
        return Some(Committed {
            first: chosen,
            way_out,
            replaced: false,
        });
    }
    let mut offers: Vec<(TimedPath, Option<TimedPath>)> = Vec::new();
    if let Some(c) = kept {
        let first = c.between(t, end.min(c.end().0)).hold_until(end);
        let then = (c.end().0 > end).then(|| c.between(end, c.end().0));
        offers.push((first, then));
    }
    if let Some(w) = &whole {
        // The plan's way at a lower speed: the same path, later.
        offers.extend(SLOWER.iter().map(|&f| slowed(w, t, f, p.round)));
    }
    offers.extend(guard.moves_from(pos).into_iter().map(|m| (m, None)));
    let mut best: Option<((f64, f64), TimedPath, TimedPath)> = None;
    for (first, then) in offers {
        let first = first.clamped(&p.workspace);
        let Some(way_out) = guard.admit(&first, then.as_ref()) else {
            continue;
        };
        let lasting = evaluate(&join(&first, &way_out), futures, reach, needs, budget).safe_until;
        let score = (lasting, -guide.estimate(first.end().1));
        if best.as_ref().is_none_or(|(b, _, _)| score > *b) {
            best = Some((score, first, way_out));
        }
    }
    let (_, first, way_out) = best?;
    Some(Committed {
        first,
        way_out,
        replaced: true,
    })
}

/// `m` (from `t`) slowed to `f` of its speed: its first round and the rest after it, each
/// sample's time stretched by 1/f from `t`.
fn slowed(m: &TimedPath, t: f64, f: f64, round: f64) -> (TimedPath, Option<TimedPath>) {
    let stretched: Vec<(f64, DVec2)> = m
        .samples()
        .iter()
        .map(|&(s, p)| (t + (s - t) / f, p))
        .collect();
    let whole = TimedPath::from_samples(stretched);
    let end = t + round;
    let first = whole.between(t, end.min(whole.end().0)).hold_until(end);
    let then = (whole.end().0 > end).then(|| whole.between(end, whole.end().0));
    (first, then)
}

/// `first` followed by `then` (which starts where and when `first` ends).
pub fn join(first: &TimedPath, then: &TimedPath) -> TimedPath {
    let mut samples = first.samples().to_vec();
    samples.extend(then.samples().iter().skip(1).copied());
    TimedPath::from_samples(samples)
}
