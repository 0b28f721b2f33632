//! The world the planner sees each round: every obstacle replaced by the region it is predicted
//! to occupy (its predicted pose, or what it sweeps over the horizon), grown by the robot's
//! radius plus the margin (configuration space: the robot's centre is then a point).

use crate::swept;
use ppide_geometry::{DVec2, INFLATE_TOLERANCE, Obstacle, World, inflate};
use ppide_motion::Pose;
use ppide_sim::{Mission, Outline};
use ppide_trace::Safety;

/// Extra growth of the regions the timed mode plans against, beyond the clearance its safety
/// check demands, so that a taut path (which touches the grown regions) is not refused by the
/// check for lack of a few millimetres. It exceeds the check's sub-step (2 cm) and the swept
/// hull's rotation sampling error on obstacles up to a few metres across.
pub const PLAN_EXTRA: f64 = 0.05;

/// The planning world and how many obstacles fell back to a smaller region.
pub struct PlanningWorld {
    /// Workspace and regions.
    pub world: World,
    /// Obstacles planned against a smaller region than the mode's full one, because that
    /// region held the robot or the goal.
    pub fallbacks: usize,
}

/// Whether a region (its pieces) leaves `x` free: a point robot could stand there.
fn leaves_free(pieces: &[Obstacle], x: DVec2) -> bool {
    pieces.iter().all(|p| !p.collides(x, x))
}

/// The kinds of region tried for one obstacle, largest first.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Region {
    /// What it sweeps over the whole horizon.
    Horizon,
    /// What it sweeps over the first round.
    OneRound,
    /// Its predicted pose at the end of the round.
    Predicted,
    /// Its predicted pose at the end of the predictions given (the receding mode's route looks
    /// beyond its lookahead, where the obstacle will be then).
    Last,
    /// Its sensed pose now.
    Sensed,
    /// Its sensed pose now, grown by less: by as much as leaves the robot and the goal free
    /// (the robot may stand closer than the full growth, after an evasive move or a wait).
    Shrunk,
    /// Nothing: left to the timed check.
    Dropped,
}

/// The kinds of region a mode tries, largest first, and whether each is grown.
fn region_kinds(safety: Safety, delta: f64, horizon: usize) -> Vec<(Region, bool)> {
    match safety {
        // The paper: the predicted pose, grown if the robot has a size (and not grown if that
        // would swallow the robot or the goal).
        Safety::Snapshot if delta > 0.0 => {
            vec![(Region::Predicted, true), (Region::Predicted, false)]
        }
        Safety::Snapshot => vec![(Region::Predicted, false)],
        Safety::Receding | Safety::Guarded => vec![
            (Region::Last, true),
            (Region::Sensed, true),
            (Region::Shrunk, true),
            (Region::Dropped, false),
        ],
        Safety::Swept | Safety::Timed => {
            let mut kinds = vec![(Region::Horizon, true)];
            if horizon > 1 {
                kinds.push((Region::OneRound, true));
            }
            kinds.push((Region::Predicted, true));
            if safety.checks_in_time() {
                kinds.push((Region::Sensed, true));
                kinds.push((Region::Shrunk, true));
                kinds.push((Region::Dropped, false));
            }
            kinds
        }
    }
}

/// How much less than the distance to the nearest of `free` a shrunk region is grown, m: the
/// grown polygon sticks out up to [`INFLATE_TOLERANCE`] beyond the true offset, and the point
/// must stay strictly outside it.
const SHRUNK_GAP: f64 = 2.0 * INFLATE_TOLERANCE;

/// The sensed shape grown by the most (up to `delta`) that leaves every point of `free` outside:
/// the distance to the nearest, less [`SHRUNK_GAP`]; ungrown when that leaves nothing.
fn shrunk(shape: Obstacle, delta: f64, free: [DVec2; 2]) -> Vec<Obstacle> {
    let room = free
        .iter()
        .map(|&x| shape.signed_distance(x))
        .fold(f64::INFINITY, f64::min);
    let grow = delta.min(room - SHRUNK_GAP);
    if grow > 0.0 {
        inflate(&shape, grow)
    } else {
        vec![shape]
    }
}

/// One region, built only when it is tried.
fn region(
    o: &Outline,
    kind: Region,
    grow: bool,
    now: Pose,
    ahead: &[Pose],
    delta: f64,
    free: [DVec2; 2],
) -> Vec<Obstacle> {
    let shape = match kind {
        Region::Shrunk => return shrunk(o.at_pose(now), delta, free),
        Region::Horizon => {
            let mut through = vec![now];
            through.extend_from_slice(ahead);
            swept::swept_through(o, &through)
        }
        Region::OneRound => swept::swept(o, now, ahead[0]),
        Region::Predicted => o.at_pose(ahead[0]),
        Region::Last => o.at_pose(ahead[ahead.len() - 1]),
        Region::Sensed => o.at_pose(now),
        Region::Dropped => return Vec::new(),
    };
    if grow {
        inflate(&shape, delta)
    } else {
        vec![shape]
    }
}

/// Builds the planning world from the obstacles there now (those with a prediction), obstacle
/// `i` grown by `delta[i]`: for each obstacle the largest
/// region option that leaves the
/// robot's position and the goal free. In swept and timed modes an obstacle whose every region
/// holds the robot is left out: the safety check, not the plan, keeps the robot clear of it.
/// In snapshot mode (the paper) the predicted pose is kept whatever it holds.
pub fn planning_world(
    problem: &Mission,
    safety: Safety,
    sensed: &[Pose],
    predicted: &[Option<Vec<Pose>>],
    pos: DVec2,
    delta: &[f64],
) -> PlanningWorld {
    let mut fallbacks = 0;
    let mut regions = Vec::with_capacity(problem.outlines.len());
    for (i, (o, (now, ahead))) in problem
        .outlines
        .iter()
        .zip(sensed.iter().zip(predicted))
        .enumerate()
    {
        let Some(ahead) = ahead else {
            continue;
        };
        let kinds = region_kinds(safety, delta[i], ahead.len());
        let mut chosen = Vec::new();
        for (k, &(kind, grow)) in kinds.iter().enumerate() {
            chosen = region(o, kind, grow, *now, ahead, delta[i], [pos, problem.goal]);
            let last = k + 1 == kinds.len();
            if last || (leaves_free(&chosen, pos) && leaves_free(&chosen, problem.goal)) {
                fallbacks += usize::from(k > 0);
                break;
            }
        }
        regions.extend(chosen);
    }
    PlanningWorld {
        world: World::new(problem.workspace, regions),
        fallbacks,
    }
}
