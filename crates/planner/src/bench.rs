//! Batches of random dynamic runs: `ppide bench` and Table 3.

use crate::{RunReport, SimConfig, median, run};
use ppide_scene::{DynamicProblem, GenError, GenParams, generate};
use rayon::prelude::*;
use serde::Serialize;

/// The experimental setup of our Table 3, in one place. The paper gives only the robot speed
/// (3 m/s) and the obstacle counts; everything else here is our choice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Setup {
    /// Side of the square workspace, m.
    pub size: f64,
    /// The fastest an obstacle moves, m/s.
    pub max_obstacle_speed: f64,
    /// The robot's radius, m (0: the paper's point robot).
    pub radius: f64,
}

/// The default setup: a 100 m square, obstacles at up to half the robot's 3 m/s, a point
/// robot. Robot speed, round (1 s) and time limit (600 s) are the scenario defaults of
/// `ppide-scene`.
pub const SETUP: Setup = Setup {
    size: ppide_scene::DEFAULT_SIZE,
    max_obstacle_speed: 1.5,
    radius: 0.0,
};

/// One run of a batch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchRun {
    /// The scenario seed.
    pub seed: u64,
    /// What happened.
    #[serde(flatten)]
    pub report: RunReport,
}

/// The scene of one batch run: `ppide gen --dynamic` with this seed and these counts, with
/// the setup's robot radius.
pub fn scene(
    seed: u64,
    obstacles: usize,
    vertices: usize,
    setup: Setup,
) -> Result<DynamicProblem, GenError> {
    let scenario = generate(&GenParams {
        obstacles,
        vertices,
        seed,
        size: setup.size,
        max_obstacle_speed: Some(setup.max_obstacle_speed),
    })?;
    let mut problem = scenario.validate_dynamic().map_err(GenError::Invalid)?;
    // The generator keeps 3 m around the start and goal free, so a robot of up to that radius
    // fits there at t = 0.
    problem.radius = setup.radius;
    Ok(problem)
}

/// Runs `sims` scenarios (seeds `seed..seed + sims`) of `obstacles` obstacles and `vertices`
/// vertices with every configuration, in parallel; `tick` is called after each run.
pub fn batch(
    sims: u64,
    seed: u64,
    obstacles: usize,
    vertices: usize,
    setup: Setup,
    configs: &[SimConfig],
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<BatchRun>>, GenError> {
    let problems = (seed..seed + sims)
        .into_par_iter()
        .map(|s| Ok((s, scene(s, obstacles, vertices, setup)?)))
        .collect::<Result<Vec<_>, GenError>>()?;
    Ok(configs
        .iter()
        .map(|cfg| {
            problems
                .par_iter()
                .map(|(s, p)| {
                    let (report, _) = run(p, cfg, false);
                    tick();
                    BatchRun { seed: *s, report }
                })
                .collect()
        })
        .collect())
}

/// A batch summarised as in the paper's Table 3 and beyond.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The planner's name.
    pub planner: String,
    /// The predictor.
    pub predictor: String,
    /// The safety mode.
    pub safety: crate::Safety,
    /// The robot's radius, m.
    pub radius: f64,
    /// The margin, m.
    pub margin: f64,
    /// The sensing noise, m.
    pub sensor_noise: f64,
    /// Runs.
    pub runs: usize,
    /// Share of runs that reached the goal.
    pub success_rate: f64,
    /// Share of runs without any collision.
    pub collision_free_rate: f64,
    /// Collisions over all runs.
    pub collisions: usize,
    /// The smallest clearance over all runs, m.
    pub min_clearance: f64,
    /// Rounds in which no candidate was predicted safe, over all runs.
    pub unsafe_rounds: usize,
    /// Mean R over the runs that reached the goal.
    pub mean_ratio: f64,
    /// Mean R* (the exact optimum at t = 0) over the same runs.
    pub mean_optimum_ratio: f64,
    /// Mean travel time over the runs that reached the goal, simulated s.
    pub mean_travel_time: f64,
    /// Mean planning compute time per run, µs.
    pub mean_plan_micros: f64,
    /// Median planning compute time per run, µs.
    pub median_plan_micros: f64,
    /// Median over runs of the per-round median planning time, µs.
    pub median_round_plan_micros: f64,
    /// Median over runs of the per-round median of planning plus the safety check, µs.
    pub median_round_micros: f64,
    /// Mean prediction compute time per run, µs.
    pub mean_predict_micros: f64,
}

/// Summarises one configuration's runs.
pub fn summarize(runs: &[BatchRun]) -> Summary {
    let n = runs.len().max(1) as f64;
    let ok: Vec<&RunReport> = runs
        .iter()
        .map(|r| &r.report)
        .filter(|r| r.reached)
        .collect();
    let m = ok.len().max(1) as f64;
    let sorted = |f: fn(&RunReport) -> f64| {
        let mut v: Vec<f64> = runs.iter().map(|r| f(&r.report)).collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let plan = sorted(|r| r.plan_micros);
    let first = runs.first().map(|r| &r.report);
    Summary {
        planner: first.map_or(String::new(), |r| r.planner.clone()),
        predictor: first.map_or(String::new(), |r| r.predictor.clone()),
        safety: first.map_or(crate::Safety::Snapshot, |r| r.safety),
        radius: first.map_or(0.0, |r| r.radius),
        margin: first.map_or(0.0, |r| r.margin),
        sensor_noise: first.map_or(0.0, |r| r.sensor_noise),
        runs: runs.len(),
        success_rate: ok.len() as f64 / n,
        collision_free_rate: runs.iter().filter(|r| r.report.collisions == 0).count() as f64 / n,
        collisions: runs.iter().map(|r| r.report.collisions).sum(),
        min_clearance: runs
            .iter()
            .filter_map(|r| r.report.min_clearance)
            .fold(f64::INFINITY, f64::min),
        unsafe_rounds: runs.iter().map(|r| r.report.unsafe_rounds).sum(),
        mean_ratio: ok.iter().map(|r| r.ratio).sum::<f64>() / m,
        mean_optimum_ratio: ok.iter().filter_map(|r| r.optimum_ratio).sum::<f64>() / m,
        mean_travel_time: ok.iter().map(|r| r.travel_time).sum::<f64>() / m,
        mean_plan_micros: plan.iter().sum::<f64>() / n,
        median_plan_micros: median(&plan),
        median_round_plan_micros: median(&sorted(|r| r.plan_micros_median)),
        median_round_micros: median(&sorted(|r| r.round_micros_median)),
        mean_predict_micros: runs.iter().map(|r| r.report.predict_micros).sum::<f64>() / n,
    }
}
