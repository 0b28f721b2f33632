//! Batches of PPIDE runs on Table 3's scenes (`ppide bench`, the tables): the scenes, runs and
//! summaries themselves are the simulator's ([`ppide_sim::bench`]).

use crate::{SimConfig, run};
use ppide_scene::GenError;
use ppide_sim::bench::{BatchRun, Setup, scene};
use rayon::prelude::*;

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
