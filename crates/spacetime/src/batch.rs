//! The reference on a batch of Table 3's scenes, and the yardstick figures: how much slower a
//! planner's runs are than the reference's, and how many of its collisions could have been
//! avoided.

use crate::{ReferenceRun, ReferenceSettings, reference_run_with};
use ppide_scene::GenError;
use ppide_sim::bench::{BatchRun, Setup, scene};
use ppide_sim::median;
use rayon::prelude::*;
use serde::Serialize;

/// A reference run and its scene's seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeededReference {
    /// The scenario seed.
    pub seed: u64,
    /// What the reference did.
    pub run: ReferenceRun,
}

impl SeededReference {
    /// The run as a batch run (seed and report), like the other planners'.
    pub fn batch_run(&self) -> BatchRun {
        BatchRun {
            seed: self.seed,
            report: self.run.report.clone(),
        }
    }

    /// What a planner's run on the same scene is measured against.
    pub fn yardstick(&self) -> Yardstick {
        Yardstick {
            reference_time: self.run.reference_time,
            avoidable: self.run.avoidable(),
        }
    }
}

/// The reference's verdict on a scene, added to a planner's JSON line by `ppide bench
/// --reference`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Yardstick {
    /// The reference's travel time, s (`null` when it found no trajectory).
    pub reference_time: Option<f64>,
    /// Whether the reference found a collision-free trajectory.
    pub avoidable: bool,
}

/// The reference on the scenes of `ppide_sim::bench::batch` (seeds `seed..seed + sims`),
/// in parallel; `tick` is called after each run.
pub fn reference_batch(
    sims: u64,
    seed: u64,
    (obstacles, vertices): (usize, usize),
    setup: Setup,
    settings: &ReferenceSettings,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<SeededReference>, GenError> {
    (seed..seed + sims)
        .into_par_iter()
        .map(|s| {
            let problem = scene(s, obstacles, vertices, setup)?;
            let (run, _) = reference_run_with(&problem, settings, false);
            tick();
            Ok(SeededReference { seed: s, run })
        })
        .collect()
}

/// A planner's runs against the reference's on the same scenes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The planner's runs that have a reference run (matched by seed).
    pub runs: usize,
    /// Those whose scene the reference solved.
    pub avoidable: usize,
    /// Those in which both reached the goal: the runs the time ratios are over.
    pub compared: usize,
    /// Mean of the planner's travel time / the reference's.
    pub mean_time_ratio: Option<f64>,
    /// Median of the same.
    pub median_time_ratio: Option<f64>,
    /// The planner's collisions in runs the reference solved: avoidable ones.
    pub collisions_avoidable: usize,
    /// Its collisions in the other runs.
    pub collisions_other: usize,
    /// Runs the reference solved in which the planner collided at least once.
    pub colliding_avoidable_runs: usize,
}

/// Compares a planner's runs with the reference's, scene by scene (by seed).
pub fn compare(runs: &[BatchRun], references: &[SeededReference]) -> Comparison {
    compare_with(runs, |seed| {
        references
            .iter()
            .find(|x| x.seed == seed)
            .map(SeededReference::yardstick)
    })
}

/// Compares a planner's runs with the reference's verdict on each scene, looked up by seed
/// (`None`: no reference run for that scene): how records that carry the yardstick are
/// compared without the reference's runs.
pub fn compare_with(runs: &[BatchRun], yardstick: impl Fn(u64) -> Option<Yardstick>) -> Comparison {
    let mut ratios = Vec::new();
    let mut c = Comparison {
        runs: 0,
        avoidable: 0,
        compared: 0,
        mean_time_ratio: None,
        median_time_ratio: None,
        collisions_avoidable: 0,
        collisions_other: 0,
        colliding_avoidable_runs: 0,
    };
    for r in runs {
        let Some(y) = yardstick(r.seed) else {
            continue;
        };
        c.runs += 1;
        if !y.avoidable {
            c.collisions_other += r.report.result.collisions;
            continue;
        }
        c.avoidable += 1;
        c.collisions_avoidable += r.report.result.collisions;
        c.colliding_avoidable_runs += usize::from(r.report.result.collisions > 0);
        if let (true, Some(t)) = (r.report.result.reached, y.reference_time) {
            if t > 0.0 {
                ratios.push(r.report.result.travel_time / t);
            }
        }
    }
    ratios.sort_by(f64::total_cmp);
    c.compared = ratios.len();
    c.mean_time_ratio = ppide_sim::bench::mean(ratios.iter().copied());
    c.median_time_ratio = median(&ratios);
    c
}
