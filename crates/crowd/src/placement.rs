//! Where the humans start and where they go: CrowdNav's `circle_crossing` and
//! `square_crossing` rules, by rejection sampling with a bounded number of tries.

use crate::{
    CIRCLE_RADIUS, Crossing, CrowdError, DISCOMFORT_DIST, HUMAN_RADIUS, HUMAN_SPEED,
    MAX_PLACEMENT_TRIES, ROBOT_RADIUS, SQUARE_WIDTH, robot_goal, robot_start,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One human's task: walk from `start` to `goal`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Human {
    /// Where it stands at t = 0, m.
    pub start: [f64; 2],
    /// Where it walks to (and then stays, still avoiding the others), m.
    pub goal: [f64; 2],
}

/// Someone already placed: the robot (radius [`ROBOT_RADIUS`]) or a human.
struct Placed {
    start: [f64; 2],
    goal: [f64; 2],
    radius: f64,
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The humans of one episode: `n` of them by `crossing`'s rule, seeded by `seed`.
pub fn place(crossing: Crossing, n: usize, seed: u64) -> Result<Vec<Human>, CrowdError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut placed = vec![Placed {
        start: robot_start(),
        goal: robot_goal(),
        radius: ROBOT_RADIUS,
    }];
    for index in 0..n {
        let human = match crossing {
            Crossing::Circle => circle_human(&mut rng, &placed),
            Crossing::Square => square_human(&mut rng, &placed),
        }
        .ok_or(CrowdError::Placement { index })?;
        placed.push(Placed {
            start: human.start,
            goal: human.goal,
            radius: HUMAN_RADIUS,
        });
    }
    Ok(placed[1..]
        .iter()
        .map(|p| Human {
            start: p.start,
            goal: p.goal,
        })
        .collect())
}

/// Two discs closer than this (centre to centre) at placement are refused: the radii plus
/// CrowdNav's discomfort distance.
fn min_dist(other: &Placed) -> f64 {
    HUMAN_RADIUS + other.radius + DISCOMFORT_DIST
}

/// CrowdNav's circle crossing: a uniform angle on the circle of [`CIRCLE_RADIUS`], each
/// coordinate moved by uniform noise of width [`HUMAN_SPEED`] (its `v_pref`), the goal the
/// point opposite through the centre; refused when the start comes too close to anyone's
/// start or goal (which, everyone's goal being their start mirrored, also keeps the goals
/// apart).
fn circle_human(rng: &mut ChaCha8Rng, placed: &[Placed]) -> Option<Human> {
    for _ in 0..MAX_PLACEMENT_TRIES {
        let angle = rng.random_range(0.0..1.0) * std::f64::consts::TAU;
        let nx = (rng.random_range(0.0..1.0) - 0.5) * HUMAN_SPEED;
        let ny = (rng.random_range(0.0..1.0) - 0.5) * HUMAN_SPEED;
        let p = [
            CIRCLE_RADIUS * angle.cos() + nx,
            CIRCLE_RADIUS * angle.sin() + ny,
        ];
        let free = placed
            .iter()
            .all(|o| dist(p, o.start) >= min_dist(o) && dist(p, o.goal) >= min_dist(o));
        if free {
            return Some(Human {
                start: p,
                goal: [-p[0], -p[1]],
            });
        }
    }
    None
}

/// CrowdNav's square crossing: a start on a random side (left or right) of the square of
/// [`SQUARE_WIDTH`], a goal anywhere on the other side; the start refused near anyone's
/// start, the goal near anyone's goal. One addition: the start is also refused near the
/// robot's goal, which CrowdNav does not check, because a scenario's goal must be free at
/// t = 0 (docs/scenario.md).
fn square_human(rng: &mut ChaCha8Rng, placed: &[Placed]) -> Option<Human> {
    let sign = if rng.random_range(0.0..1.0) > 0.5 {
        -1.0
    } else {
        1.0
    };
    let half = 0.5 * SQUARE_WIDTH;
    let side = |sign: f64, rng: &mut ChaCha8Rng, free: &dyn Fn([f64; 2]) -> bool| {
        (0..MAX_PLACEMENT_TRIES).find_map(|_| {
            let p = [
                rng.random_range(0.0..1.0) * half * sign,
                (rng.random_range(0.0..1.0) - 0.5) * SQUARE_WIDTH,
            ];
            free(p).then_some(p)
        })
    };
    let robot = &placed[0];
    let start = side(sign, rng, &|p| {
        placed.iter().all(|o| dist(p, o.start) >= min_dist(o))
            && dist(p, robot.goal) >= min_dist(robot)
    })?;
    let goal = side(-sign, rng, &|g| {
        placed.iter().all(|o| dist(g, o.goal) >= min_dist(o))
    })?;
    Some(Human { start, goal })
}
