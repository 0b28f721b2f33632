//! The humans walking: ORCA (dodgy_2d's port of RVO2) with CrowdNav's parameters, every agent
//! stepping at once, the robot not among them (it is invisible to the humans).

use crate::{HUMAN_RADIUS, HUMAN_SPEED, Human, ROUND, TIME_LIMIT};
use dodgy_2d::{Agent, AvoidanceOptions, Vec2};
use std::borrow::Cow;

/// ORCA's settings, as CrowdNav's `ORCA` policy sets them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrcaParams {
    /// Others farther than this (centre to centre, m) are ignored (CrowdNav: 10).
    pub neighbor_dist: f64,
    /// At most this many nearest others are considered (CrowdNav: 10).
    pub max_neighbors: usize,
    /// Velocities are chosen collision-free with the others for this long, s (CrowdNav: 5).
    pub time_horizon: f64,
    /// The same for static obstacles, s (CrowdNav: 5; there are none).
    pub time_horizon_obst: f64,
    /// Added to every radius, m (CrowdNav: 0).
    pub safety_space: f64,
    /// CrowdNav's radius padding: it gives RVO2 every agent's radius plus 0.01 m.
    pub radius_pad: f64,
}

/// CrowdNav's values (crowd_sim/envs/policy/orca.py).
pub const CROWDNAV_ORCA: OrcaParams = OrcaParams {
    neighbor_dist: 10.0,
    max_neighbors: 10,
    time_horizon: 5.0,
    time_horizon_obst: 5.0,
    safety_space: 0.0,
    radius_pad: 0.01,
};

/// The rounds simulated: the time limit in rounds of [`ROUND`] (100).
pub const STEPS: usize = (TIME_LIMIT / ROUND) as usize;

/// Every human's positions `[t, x, y]` at t = 0, [`ROUND`], ..., [`TIME_LIMIT`]: [`STEPS`] + 1
/// samples each, in f64 as dodgy_2d computed them in f32.
///
/// Each round, every human's velocity is ORCA's answer to its preferred velocity (towards its
/// goal at [`HUMAN_SPEED`], slowing within a metre of it, as CrowdNav's humans do) given the
/// others' current positions and velocities; then all move at once for the round. RVO2's
/// simulator does the same in one step for all agents, and CrowdNav's per-human simulators
/// compute each human's velocity from the same data, so the two agree up to the differences
/// between RVO2 and dodgy_2d.
pub fn simulate(humans: &[Human], params: &OrcaParams) -> Vec<Vec<[f64; 3]>> {
    let radius = (HUMAN_RADIUS + params.radius_pad + params.safety_space) as f32;
    let mut agents: Vec<Agent> = humans
        .iter()
        .map(|h| Agent {
            position: Vec2::new(h.start[0] as f32, h.start[1] as f32),
            velocity: Vec2::ZERO,
            radius,
            avoidance_responsibility: 1.0,
        })
        .collect();
    let goals: Vec<Vec2> = humans
        .iter()
        .map(|h| Vec2::new(h.goal[0] as f32, h.goal[1] as f32))
        .collect();
    let mut samples: Vec<Vec<[f64; 3]>> = vec![Vec::with_capacity(STEPS + 1); humans.len()];
    for step in 0..=STEPS {
        let t = step as f64 * ROUND;
        for (s, a) in samples.iter_mut().zip(&agents) {
            s.push([t, f64::from(a.position.x), f64::from(a.position.y)]);
        }
        if step < STEPS {
            let velocities: Vec<Vec2> = (0..agents.len())
                .map(|i| velocity(&agents, i, goals[i], params))
                .collect();
            for (a, v) in agents.iter_mut().zip(velocities) {
                a.velocity = v;
                a.position += v * ROUND as f32;
            }
        }
    }
    samples
}

/// Agent `i`'s new velocity: ORCA among its nearest neighbours.
fn velocity(agents: &[Agent], i: usize, goal: Vec2, params: &OrcaParams) -> Vec2 {
    let me = &agents[i];
    let range = params.neighbor_dist as f32;
    let mut near: Vec<(f32, usize)> = agents
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != i)
        .map(|(j, a)| (a.position.distance_squared(me.position), j))
        .filter(|&(d2, _)| d2 < range * range)
        .collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    near.truncate(params.max_neighbors);
    let neighbours: Vec<Cow<'_, Agent>> = near
        .iter()
        .map(|&(_, j)| Cow::Borrowed(&agents[j]))
        .collect();
    let to_goal = goal - me.position;
    let speed = HUMAN_SPEED as f32;
    let preferred = if to_goal.length() > speed {
        to_goal.normalize() * speed
    } else {
        to_goal
    };
    me.compute_avoiding_velocity(
        &neighbours,
        &[],
        preferred,
        speed,
        ROUND as f32,
        &AvoidanceOptions {
            obstacle_margin: 0.0,
            time_horizon: params.time_horizon as f32,
            obstacle_time_horizon: params.time_horizon_obst as f32,
        },
    )
}
