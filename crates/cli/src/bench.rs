//! `ppide bench`: many random dynamic scenarios, summarised (the paper's Table 3), with their
//! per-run records and the space-time reference beside them.

use crate::Failure;
use crate::dynamic::{DynPlanner, LoopArgs, metres_within};
use crate::plan::write_file;
use clap::Args;
use ppide_planner::bench::batch;
use ppide_records::{BenchSetup, Header, Keys, Record, Records, Shard};
use ppide_sim::bench::{BatchRun, SETUP, Setup};
use std::io::IsTerminal;

/// The options of `ppide bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Number of random scenarios (seeds seed .. seed + sims).
    #[arg(long, default_value_t = 100)]
    sims: u64,
    /// Obstacles per scenario.
    #[arg(long, default_value_t = 10)]
    obstacles: usize,
    /// Vertices per scenario.
    #[arg(long, default_value_t = 50)]
    vertices: usize,
    /// The first seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Planners to run (repeat or comma-separate; default ppide and astar).
    #[arg(long, value_enum, value_delimiter = ',')]
    planner: Vec<DynPlanner>,
    /// Also run the space-time reference (margin 0) on every scene: JSON lines gain
    /// `reference_time` and `avoidable`, the summary the time ratios and the collisions in
    /// avoidable runs (docs/reference.md).
    #[arg(long)]
    reference: bool,
    #[command(flatten)]
    common: LoopArgs,
    /// The fastest an obstacle moves, m/s.
    #[arg(long, default_value_t = SETUP.max_obstacle_speed)]
    max_obstacle_speed: f64,
    /// The robot's radius, m: from 0 (the paper's point robot) to 3 (the room the generator
    /// keeps free around the start and goal).
    #[arg(long, default_value_t = 0.0)]
    radius: f64,
    /// Print the records instead of the summary: a header line naming the whole setup, then
    /// one JSON line per run (`ppide summarize` reads them back).
    #[arg(long)]
    jsonl: bool,
    /// Make only part K of N of the batch (1 <= K <= N): the seeds split into N contiguous
    /// ranges of nearly equal size, in order. The records' header names the whole batch, so
    /// `ppide summarize` merges the parts back (docs/cluster.md).
    #[arg(long, value_parser = parse_shard)]
    shard: Option<Shard>,
    /// Also write the records to this file (written to FILE.partial, renamed when complete:
    /// a file that exists is whole).
    #[arg(long)]
    out: Option<String>,
}

fn parse_shard(s: &str) -> Result<Shard, ppide_records::BadShard> {
    s.parse()
}

/// The setup the records' header names: every option of the bench but where its output goes
/// and which shard it makes (destructured in full, so that a new option cannot be left out).
fn records_setup(args: &BenchArgs, planners: &[DynPlanner]) -> BenchSetup {
    let BenchArgs {
        sims,
        obstacles,
        vertices,
        seed,
        planner: _,
        reference,
        common,
        max_obstacle_speed,
        radius,
        jsonl: _,
        shard: _,
        out: _,
    } = args;
    let LoopArgs {
        predictor,
        safety,
        margin,
        sensor_noise,
        noise_seed,
        horizon,
        lookahead,
        alpha,
        smooth,
        cell,
        reference_cell,
        reference_moves,
        obstacle_speed_bound,
        contingency_rounds,
    } = common;
    BenchSetup {
        obstacles: *obstacles,
        vertices: *vertices,
        seed: *seed,
        sims: *sims,
        planners: planners
            .iter()
            .map(|p| planner_name(*p).to_string())
            .collect(),
        reference: *reference,
        predictor: predictor.name().to_string(),
        safety: *safety,
        margin: *margin,
        sensor_noise: *sensor_noise,
        noise_seed: *noise_seed,
        horizon: *horizon,
        lookahead: *lookahead,
        alpha: *alpha,
        smooth: *smooth,
        cell: *cell,
        reference_cell: *reference_cell,
        reference_moves: *reference_moves,
        max_obstacle_speed: *max_obstacle_speed,
        radius: *radius,
        obstacle_speed_bound: *obstacle_speed_bound,
        contingency_rounds: *contingency_rounds,
    }
}

/// A planner's name in the reports.
fn planner_name(p: DynPlanner) -> &'static str {
    match p {
        DynPlanner::Ppide => "ppide",
        DynPlanner::Astar => "astar",
        DynPlanner::Spacetime => "spacetime",
    }
}

/// The commit this binary was built from (build.rs).
pub const COMMIT: &str = env!("PPIDE_COMMIT");

/// The largest robot radius `ppide bench` accepts, m: the generator keeps 3 m around the
/// start and goal free.
pub const MAX_BENCH_RADIUS: f64 = 3.0;

/// The most runs one `ppide bench` may make (per planner); split bigger batches by seed range.
pub const MAX_SIMS: u64 = 10_000;

/// `ppide bench`: a batch of random dynamic scenes, summarised or one JSON line a run.
pub fn bench(args: &BenchArgs) -> Result<(), Failure> {
    let setup = bench_setup(args)?;
    let planners = planners(args)?;
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    if shard.count > args.sims {
        return Err(Failure::input(format!(
            "shard: {} parts of {} runs: at most one part a run",
            shard.count, args.sims
        )));
    }
    let (first, sims) = shard.range(args.seed, args.sims);
    let configs = planners
        .iter()
        .filter(|p| **p != DynPlanner::Spacetime)
        .map(|p| args.common.config(*p, [SETUP.size; 2]))
        .collect::<Result<Vec<_>, _>>()?;
    let references = References::new(args, &planners)?;
    let bar = progress_bar(sims * (configs.len() + references.jobs()) as u64);
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let round_results = batch(
        sims,
        first,
        args.obstacles,
        args.vertices,
        setup,
        &configs,
        &tick,
    )
    .map_err(|e| Failure::input(e.to_string()))?;
    let (spacetime, yardstick) = references.run(args, (first, sims), setup, &tick)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    // Every planner's runs, in the order asked for.
    let mut round_results = round_results.into_iter();
    let results: Vec<Vec<BatchRun>> = planners
        .iter()
        .map(|p| match p {
            DynPlanner::Spacetime => spacetime.iter().map(|r| r.batch_run()).collect(),
            _ => round_results.next().unwrap_or_default(),
        })
        .collect();
    let bench_setup = records_setup(args, &planners);
    let records = bench_records(
        &bench_setup,
        (shard, first, sims),
        &results,
        yardstick.as_deref(),
    )?;
    if let Some(path) = &args.out {
        write_records(path, &records.text())?;
    }
    if args.jsonl {
        out!("{}", records.header.line());
        for r in &records.runs {
            out!("{}", r.line());
        }
        return Ok(());
    }
    crate::summarize::print_summary(&bench_setup, &records)
}

/// The planners asked for (PPIDE and A* by default), each at most once.
fn planners(args: &BenchArgs) -> Result<Vec<DynPlanner>, Failure> {
    let planners = if args.planner.is_empty() {
        vec![DynPlanner::Ppide, DynPlanner::Astar]
    } else {
        args.planner.clone()
    };
    if let Some(p) = planners
        .iter()
        .enumerate()
        .find_map(|(k, p)| planners[..k].contains(p).then_some(*p))
    {
        return Err(Failure::input(format!(
            "planner: {} given twice",
            planner_name(p)
        )));
    }
    Ok(planners)
}

/// The batch's records: its header and one record per run, every planner's in turn.
fn bench_records(
    bench_setup: &BenchSetup,
    (shard, first, sims): (Shard, u64, u64),
    results: &[Vec<BatchRun>],
    yardstick: Option<&[ppide_spacetime::SeededReference]>,
) -> Result<Records, Failure> {
    let header = Header {
        records: ppide_records::FORMAT,
        kind: "bench".to_string(),
        key: "seed".to_string(),
        setup: serde_json::to_value(bench_setup).unwrap_or_default(),
        planners: bench_setup.planners.clone(),
        commit: COMMIT.to_string(),
        shard,
        keys: Keys::Range { first, count: sims },
    };
    let runs = results
        .iter()
        .flatten()
        .map(|r| record(r, yardstick))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Records { header, runs })
}

/// Writes a record file whole or not at all: to FILE.partial, renamed to FILE when complete
/// (a shard killed halfway leaves no FILE, so rerunning the missing files resumes a batch);
/// its directory is made if need be.
fn write_records(path: &str, text: &str) -> Result<(), Failure> {
    let partial = format!("{path}.partial");
    if let Some(dir) = std::path::Path::new(path).parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .map_err(|e| Failure::output(format!("{}: {e}", dir.display())))?;
        }
    }
    write_file(&partial, text)?;
    std::fs::rename(&partial, path).map_err(|e| Failure::output(format!("{path}: {e}")))
}

/// The batch's scene settings, with the bench's own bounds checked (sims, seed range, radius).
fn bench_setup(args: &BenchArgs) -> Result<Setup, Failure> {
    if !(1..=MAX_SIMS).contains(&args.sims) {
        return Err(Failure::input(format!(
            "sims: must be from 1 to {MAX_SIMS} (split bigger batches by --seed)"
        )));
    }
    if args.seed.checked_add(args.sims).is_none() {
        return Err(Failure::input("seed: seed + sims overflows a 64-bit seed"));
    }
    let radius = metres_within(
        "radius",
        args.radius,
        MAX_BENCH_RADIUS,
        " (the room the generator keeps free around the start and goal)",
    )?;
    Ok(Setup {
        max_obstacle_speed: args.max_obstacle_speed,
        radius,
        obstacle_speed_bound: args.common.bound()?,
        ..SETUP
    })
}

/// A progress bar on stderr for `len` runs, only when stderr is a terminal.
fn progress_bar(len: u64) -> Option<indicatif::ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(len);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    })
}

/// The space-time reference runs a bench needs: as a planner of its own (`--planner
/// spacetime`, with `--margin`), and as the yardstick (`--reference`, margin 0). When both
/// have the same settings they are one batch.
struct References {
    planner: Option<ppide_spacetime::ReferenceSettings>,
    yardstick: Option<ppide_spacetime::ReferenceSettings>,
}

impl References {
    fn new(args: &BenchArgs, planners: &[DynPlanner]) -> Result<References, Failure> {
        let ws = ppide_geometry::Workspace::new(
            ppide_geometry::DVec2::ZERO,
            ppide_geometry::DVec2::splat(SETUP.size),
        )
        .map_err(|e| Failure::input(e.to_string()))?;
        let planner = planners
            .contains(&DynPlanner::Spacetime)
            .then(|| {
                args.common
                    .reference_settings(&ws, args.common.margin.unwrap_or(0.0))
            })
            .transpose()?;
        let yardstick = args
            .reference
            .then(|| args.common.reference_settings(&ws, 0.0))
            .transpose()?;
        Ok(References { planner, yardstick })
    }

    /// Batches of reference runs to make.
    fn jobs(&self) -> usize {
        match (self.planner, self.yardstick) {
            (Some(a), Some(b)) if a == b => 1,
            (a, b) => usize::from(a.is_some()) + usize::from(b.is_some()),
        }
    }

    /// The planner's runs (empty if not asked for) and the yardstick's (if asked for).
    #[allow(clippy::type_complexity)]
    fn run(
        &self,
        args: &BenchArgs,
        (first, sims): (u64, u64),
        setup: Setup,
        tick: &(dyn Fn() + Sync),
    ) -> Result<
        (
            Vec<ppide_spacetime::SeededReference>,
            Option<Vec<ppide_spacetime::SeededReference>>,
        ),
        Failure,
    > {
        let go = |settings: &ppide_spacetime::ReferenceSettings| {
            ppide_spacetime::reference_batch(
                sims,
                first,
                (args.obstacles, args.vertices),
                setup,
                settings,
                tick,
            )
            .map_err(|e| Failure::input(e.to_string()))
        };
        let planner = self.planner.as_ref().map(go).transpose()?;
        let yardstick = match (&self.yardstick, &planner) {
            (Some(y), Some(p)) if Some(*y) == self.planner => Some(p.clone()),
            (Some(y), _) => Some(go(y)?),
            (None, _) => None,
        };
        Ok((planner.unwrap_or_default(), yardstick))
    }
}

/// A run's record: its JSON line, with the yardstick (`--reference`) the reference's verdict
/// on the scene: `reference_time`, `avoidable`, `reference_micros` and `reference_failure`.
fn record(
    r: &BatchRun,
    refs: Option<&[ppide_spacetime::SeededReference]>,
) -> Result<Record, Failure> {
    let mut v = serde_json::to_value(r).unwrap_or_default();
    if let Some(y) = refs.and_then(|refs| refs.iter().find(|x| x.seed == r.seed)) {
        v["reference_time"] = serde_json::json!(y.run.reference_time);
        v["avoidable"] = serde_json::json!(y.run.avoidable());
        v["reference_micros"] = serde_json::json!(y.run.plan_micros);
        v["reference_failure"] = serde_json::json!(y.run.failure);
    }
    let serde_json::Value::Object(fields) = v else {
        return Err(Failure::input("a run report is a JSON object"));
    };
    Record::from_fields(fields, "seed").map_err(|e| Failure::input(e.to_string()))
}
