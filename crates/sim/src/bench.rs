//! Batches of random dynamic runs, whatever the controller: the scenes of `ppide bench` and
//! Table 3, a batch's runs and their summary.

use crate::{RunReport, RunSetup, median};
use ppide_scene::{DynamicProblem, GenError, GenParams, generate};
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
    /// The obstacle speed bound declared in place of the generator's, m/s (`None`: the
    /// generator's own, `ppide gen --dynamic`'s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacle_speed_bound: Option<f64>,
}

/// The default setup: a 100 m square, obstacles at up to half the robot's 3 m/s, a point
/// robot. Robot speed, round (1 s) and time limit (600 s) are the scenario defaults of
/// `ppide-scene`.
pub const SETUP: Setup = Setup {
    size: ppide_scene::DEFAULT_SIZE,
    max_obstacle_speed: 1.5,
    radius: 0.0,
    obstacle_speed_bound: None,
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
    let mut scenario = generate(&GenParams {
        obstacles,
        vertices,
        seed,
        size: setup.size,
        max_obstacle_speed: Some(setup.max_obstacle_speed),
    })?;
    if let Some(b) = setup.obstacle_speed_bound {
        scenario.obstacle_speed_bound = Some(b);
    }
    let mut problem = scenario.validate_dynamic().map_err(GenError::Invalid)?;
    // The generator keeps 3 m around the start and goal free, so a robot of up to that radius
    // fits there at t = 0.
    problem.radius = setup.radius;
    Ok(problem)
}

/// A batch summarised as in the paper's Table 3 and beyond: the runs' setup (that of the first
/// run), what they achieved and what they cost, one flat JSON object. A figure over no runs (a
/// mean over no arrival, a clearance with no obstacle ever present) is `None`, printed "n/a".
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// What the runs were.
    #[serde(flatten)]
    pub setup: RunSetup,
    /// What they achieved.
    #[serde(flatten)]
    pub outcome: BatchOutcome,
    /// What they cost.
    #[serde(flatten)]
    pub timings: BatchTimings,
}

/// What a batch's runs achieved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchOutcome {
    /// Runs.
    pub runs: usize,
    /// Share of runs that reached the goal.
    pub success_rate: f64,
    /// Share of runs without any collision.
    pub collision_free_rate: f64,
    /// Collisions over all runs.
    pub collisions: usize,
    /// The smallest clearance over all runs, m.
    pub min_clearance: Option<f64>,
    /// Rounds in which no candidate was predicted safe, over all runs.
    pub unsafe_rounds: usize,
    /// Rounds whose static plan failed the planner's own check, over all runs (should be 0).
    pub self_check_failures: usize,
    /// Mean R over the runs that reached the goal.
    pub mean_ratio: Option<f64>,
    /// Mean R* (the exact optimum at t = 0) over the runs that reached the goal and have one.
    pub mean_optimum_ratio: Option<f64>,
    /// Mean travel time over the runs that reached the goal, simulated s.
    pub mean_travel_time: Option<f64>,
}

/// What a batch's runs cost in compute (`None` over no runs; the per-round figures also for a
/// planner that does not plan round by round).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchTimings {
    /// Mean planning compute time per run, µs.
    pub mean_plan_micros: Option<f64>,
    /// Median planning compute time per run, µs.
    pub median_plan_micros: Option<f64>,
    /// Median over runs of the per-round median planning time, µs.
    pub median_round_plan_micros: Option<f64>,
    /// Median over runs of the per-round median of planning plus the safety check, µs.
    pub median_round_micros: Option<f64>,
    /// Mean prediction compute time per run, µs.
    pub mean_predict_micros: Option<f64>,
}

/// The mean of some values (`None` for none).
pub fn mean(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values
        .into_iter()
        .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// Some values, sorted (for [`median`]).
fn sorted(values: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.into_iter().collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Summarises one configuration's runs.
pub fn summarize(runs: &[BatchRun]) -> Summary {
    let all = || runs.iter().map(|r| &r.report.result);
    let ok = || all().filter(|r| r.reached);
    let share = |k: usize| k as f64 / runs.len().max(1) as f64;
    let time = || runs.iter().map(|r| &r.report.timings);
    Summary {
        setup: runs
            .first()
            .map_or_else(RunSetup::default, |r| r.report.setup.clone()),
        outcome: BatchOutcome {
            runs: runs.len(),
            success_rate: share(ok().count()),
            collision_free_rate: share(all().filter(|r| r.collisions == 0).count()),
            collisions: all().map(|r| r.collisions).sum(),
            min_clearance: all().filter_map(|r| r.min_clearance).reduce(f64::min),
            unsafe_rounds: all().map(|r| r.unsafe_rounds).sum(),
            self_check_failures: all().map(|r| r.self_check_failures).sum(),
            mean_ratio: mean(ok().filter_map(|r| r.ratio)),
            mean_optimum_ratio: mean(ok().filter_map(|r| r.optimum_ratio)),
            mean_travel_time: mean(ok().map(|r| r.travel_time)),
        },
        timings: BatchTimings {
            mean_plan_micros: mean(time().map(|r| r.plan_micros)),
            median_plan_micros: median(&sorted(time().map(|r| r.plan_micros))),
            median_round_plan_micros: median(&sorted(time().filter_map(|r| r.plan_micros_median))),
            median_round_micros: median(&sorted(time().filter_map(|r| r.round_micros_median))),
            mean_predict_micros: mean(time().map(|r| r.predict_micros)),
        },
    }
}

/// A figure for a table: `x` to `digits` decimals, or "n/a" when there is none (a mean over no
/// runs, a clearance with no obstacle ever present).
pub fn shown(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "n/a".to_string(), |x| format!("{x:.digits$}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_over_no_runs_are_absent_and_shown_as_n_a() {
        assert_eq!(mean([]), None);
        assert_eq!(mean([1.0, 2.0]), Some(1.5));
        assert_eq!(shown(None, 3), "n/a");
        assert_eq!(shown(Some(1.23456), 2), "1.23");
        let s = summarize(&[]);
        assert_eq!(
            (
                s.outcome.mean_ratio,
                s.outcome.min_clearance,
                s.timings.median_round_micros
            ),
            (None, None, None)
        );
    }
}
