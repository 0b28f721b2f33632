//! `ppide simulate` and `ppide bench`.

use crate::Failure;
use crate::plan::{display_name, load, write_file};
use crate::predict::parse_predictor;
use clap::{Args, ValueEnum};
use ppide_astar::GridAstar;
use ppide_planner::bench::{BatchRun, SETUP, Setup, batch};
use ppide_planner::{Forecast, Safety, SimConfig, run};
use ppide_predict::Settings;
use ppide_records::{BenchSetup, Header, Keys, Record, Records, Shard};
use ppide_search::PaperSearch;
use std::io::IsTerminal;
use std::sync::Arc;

/// The round planner.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum DynPlanner {
    /// The paper's search, every round.
    Ppide,
    /// Grid A*, every round.
    Astar,
    /// The space-time reference: plans once with the true future of every obstacle (not a
    /// real-time method; docs/reference.md). Keeps `--margin` (default 0) and uses
    /// `--reference-cell` and `--reference-moves`; the other loop options do not apply.
    Spacetime,
}

/// Parses `oracle` or a predictor name.
fn parse_forecast(name: &str) -> Result<Forecast, String> {
    if name == "oracle" {
        return Ok(Forecast::Oracle);
    }
    parse_predictor(name)
        .map(|k| Forecast::Predictor(k, Settings::default()))
        .map_err(|e| format!("{e}, or oracle"))
}

/// Options shared by simulate and bench.
#[derive(Args)]
pub struct LoopArgs {
    /// The predictor: bp (the paper's), rbf, ar, cv, ca, last, linear, or oracle (the true future
    /// pose).
    #[arg(long, value_parser = parse_forecast, default_value = "bp")]
    predictor: Forecast,
    /// The safety mode: receding (plan the next --lookahead seconds in space-time among the
    /// predictions, check it, fall back to timed), timed (check every candidate motion over the
    /// horizon), swept or snapshot (the paper: plan against the predicted poses and follow the
    /// plan).
    #[arg(long, default_value_t = Safety::Receding)]
    safety: Safety,
    /// Clearance beyond the robot's radius held against predicted obstacles, m (default:
    /// 0.1 in the receding and timed modes, 0 in the paper's modes).
    #[arg(long)]
    margin: Option<f64>,
    /// Standard deviation of Gaussian noise added to the sensed obstacle positions, m.
    #[arg(long, default_value_t = 0.0)]
    sensor_noise: f64,
    /// The seed of the sensing noise.
    #[arg(long, default_value_t = 1)]
    noise_seed: u64,
    /// Rounds the predictions, swept regions and timed check look ahead (2 to 10).
    #[arg(long, default_value_t = ppide_planner::DEFAULT_HORIZON)]
    horizon: usize,
    /// Seconds the receding mode plans ahead in space-time (0.5 to 30).
    #[arg(long, default_value_t = ppide_planner::DEFAULT_LOOKAHEAD)]
    lookahead: f64,
    /// The receding mode's miscoverage: each prediction set holds the true position with
    /// probability at least 1 - alpha (0.001 to 0.5).
    #[arg(long, default_value_t = ppide_predict::conformal::DEFAULT_ALPHA)]
    alpha: f64,
    /// Smooth PPIDE's path every round.
    #[arg(long)]
    smooth: bool,
    /// A* cell size in metres (default: the workspace's longer side / 200).
    #[arg(long)]
    cell: Option<f64>,
    /// The space-time reference's lattice spacing in metres (default: the workspace's longer
    /// side / 400, 0.25 m on 100 m).
    #[arg(long)]
    reference_cell: Option<f64>,
    /// The space-time reference's moves between lattice points: 8 or 16.
    #[arg(long, default_value_t = 16)]
    reference_moves: u8,
}

/// A finite number of metres from 0 to `max`, or the field's error naming that range (and why
/// it ends there, if `why` says).
fn metres_within(field: &str, x: f64, max: f64, why: &str) -> Result<f64, Failure> {
    if x.is_finite() && (0.0..=max).contains(&x) {
        Ok(x)
    } else {
        let shown = if max >= 1e6 {
            format!("{max:e}")
        } else {
            format!("{max}")
        };
        Err(Failure::input(format!(
            "{field}: must be a number from 0 to {shown} m{why}"
        )))
    }
}

/// A non-negative finite number of metres within the scenario limits, or the field's error.
fn metres(field: &str, x: f64) -> Result<f64, Failure> {
    metres_within(field, x, ppide_scene::limits::MAX_MAGNITUDE, "")
}

impl LoopArgs {
    /// The space-time reference's settings with `margin`, checked against workspace `ws`.
    fn reference_settings(
        &self,
        ws: &ppide_geometry::Workspace,
        margin: f64,
    ) -> Result<ppide_spacetime::Settings, Failure> {
        let moves = match self.reference_moves {
            8 => ppide_spacetime::Moves::Eight,
            16 => ppide_spacetime::Moves::Sixteen,
            _ => return Err(Failure::input("reference-moves: must be 8 or 16")),
        };
        if let Some(c) = self.reference_cell {
            if !(c.is_finite() && c > 0.0) {
                return Err(Failure::input("reference-cell: must be a positive number"));
            }
        }
        let settings = ppide_spacetime::Settings {
            margin: metres("margin", margin)?,
            cell: self.reference_cell,
            moves,
        };
        let points = settings.lattice_points(ws);
        if points.is_nan() || points > ppide_spacetime::MAX_LATTICE_POINTS as f64 {
            return Err(Failure::input(format!(
                "reference-cell: a lattice of {} m cells has {points:e} points here, more than \
                 the limit of {}",
                settings.cell_on(ws),
                ppide_spacetime::MAX_LATTICE_POINTS
            )));
        }
        Ok(settings)
    }

    /// The configuration, checked against a workspace of side lengths `extent` (the A* grid
    /// must fit [`ppide_astar::MAX_GRID_CELLS`]).
    fn config(&self, planner: DynPlanner, extent: [f64; 2]) -> Result<SimConfig, Failure> {
        crate::plan::check_cell(self.cell, extent, planner == DynPlanner::Astar)?;
        if !(2..=10).contains(&self.horizon) {
            return Err(Failure::input("horizon: must be from 2 to 10 rounds"));
        }
        if !(0.5..=30.0).contains(&self.lookahead) {
            return Err(Failure::input("lookahead: must be from 0.5 to 30 seconds"));
        }
        if !(0.001..=0.5).contains(&self.alpha) {
            return Err(Failure::input("alpha: must be from 0.001 to 0.5"));
        }
        let mut cfg = match planner {
            // The reference is no round planner: `reference_settings` configures it.
            DynPlanner::Spacetime => {
                return Err(Failure::input("planner: spacetime is not a round planner"));
            }
            DynPlanner::Ppide => SimConfig::with_planner(
                Arc::new(PaperSearch {
                    smooth: self.smooth,
                }),
                "ppide",
                self.predictor,
            ),
            DynPlanner::Astar => SimConfig::with_planner(
                Arc::new(GridAstar {
                    cell: self.cell,
                    shortcut: false,
                }),
                "astar",
                self.predictor,
            ),
        }
        .safety(self.safety);
        if let Some(m) = self.margin {
            cfg.margin = metres("margin", m)?;
        }
        cfg.sensor_noise = metres("sensor-noise", self.sensor_noise)?;
        cfg.noise_seed = self.noise_seed;
        cfg.horizon = self.horizon;
        cfg.lookahead = self.lookahead;
        cfg.alpha = self.alpha;
        Ok(cfg)
    }
}

/// The options of `ppide simulate`.
#[derive(Args)]
pub struct SimulateArgs {
    /// Scenario file, or `-` for stdin.
    file: String,
    /// The round planner.
    #[arg(long, value_enum, default_value_t = DynPlanner::Ppide)]
    planner: DynPlanner,
    #[command(flatten)]
    common: LoopArgs,
    /// Write every round (robot, true and predicted obstacles, the plan) to this JSON file.
    #[arg(long)]
    trace: Option<String>,
    /// Write a self-contained HTML replay of the run.
    #[arg(long)]
    html: Option<String>,
    /// Write four representative states side by side (the paper's Fig. 4) as SVG.
    #[arg(long)]
    svg: Option<String>,
}

/// The options of `ppide replay`.
#[derive(Args)]
pub struct ReplayArgs {
    /// A trace written by `ppide simulate --trace`.
    trace: String,
    /// The scenario the trace should belong to (checked when given).
    #[arg(long)]
    scenario: Option<String>,
    /// Write the HTML replay here.
    #[arg(long)]
    html: Option<String>,
    /// Write the four-state SVG strip here.
    #[arg(long)]
    svg: Option<String>,
}

/// Writes the replay and the strip asked for; the replay shows the run's outcome from
/// `report`, or what the trace itself records of it.
fn draw(
    name: &str,
    trace: &ppide_trace::Trace,
    report: Option<&ppide_trace::RunReport>,
    html: Option<&String>,
    svg: Option<&String>,
) -> Result<(), Failure> {
    if let Some(path) = html {
        write_file(
            path,
            &ppide_viz::replay_html(name, trace, report)
                .map_err(|e| Failure::input(e.to_string()))?,
        )?;
    }
    if let Some(path) = svg {
        write_file(
            path,
            &ppide_viz::strip_svg(name, trace).map_err(|e| Failure::input(e.to_string()))?,
        )?;
    }
    Ok(())
}

/// `ppide replay`: checks a trace and draws it.
pub fn replay(args: &ReplayArgs) -> Result<(), Failure> {
    let text = crate::plan::read_input(&args.trace)?;
    let de = &mut serde_json::Deserializer::from_str(&text);
    let trace: ppide_trace::Trace = serde_path_to_error::deserialize(de)
        .map_err(|e| Failure::input(format!("trace: {}: {}", e.path(), e.inner())))?;
    let shapes;
    let expected = match &args.scenario {
        None => None,
        Some(file) => {
            let (scenario, _) = load(file)?;
            shapes = scenario
                .obstacles
                .iter()
                .map(|o| o.vertices.clone())
                .collect::<Vec<_>>();
            Some(ppide_viz::TraceScenario {
                workspace: [scenario.workspace.min, scenario.workspace.max],
                start: scenario.start,
                goal: scenario.goal,
                shapes: &shapes[..],
            })
        }
    };
    ppide_viz::check_trace(&trace, expected).map_err(|e| Failure::input(e.to_string()))?;
    if args.html.is_none() && args.svg.is_none() {
        return Err(Failure::input("nothing to write: give --html and/or --svg"));
    }
    draw(
        &display_name(&args.trace),
        &trace,
        None,
        args.html.as_ref(),
        args.svg.as_ref(),
    )
}

/// The most obstacle vertex positions a trace may record (rounds × vertices × the three
/// snapshots a round keeps): about 1 GB of JSON. Table 3's scenes record well under 10⁶.
pub const MAX_TRACE_POINTS: f64 = 2e7;

/// Refuses a trace that could outgrow [`MAX_TRACE_POINTS`] before the run starts.
fn check_trace_size(problem: &ppide_scene::DynamicProblem) -> Result<(), Failure> {
    let vertices: usize = problem
        .obstacles
        .iter()
        .map(|o| o.base().vertices().len())
        .sum();
    let rounds = (problem.time_limit / problem.round).ceil();
    let points = rounds * vertices as f64 * 3.0;
    if points > MAX_TRACE_POINTS {
        return Err(Failure::input(format!(
            "trace: up to {rounds} rounds of {vertices} vertices would record {points:e} \
             positions, more than the limit of {MAX_TRACE_POINTS:e}; lower time_limit or drop \
             --trace/--html/--svg"
        )));
    }
    Ok(())
}

/// One run of `ppide simulate`: its report, the JSON line printed, and the trace if asked for.
pub struct Simulation {
    /// The run's report.
    pub report: ppide_trace::RunReport,
    /// The report as `ppide simulate` prints it.
    pub line: String,
    /// Every round, when asked for.
    pub trace: Option<ppide_trace::Trace>,
}

/// Runs `ppide simulate` on a scenario's JSON `text` with `args` (its file is not read, nor
/// are files written); `keep_trace` records every round.
pub fn simulate_run(
    text: &str,
    args: &SimulateArgs,
    keep_trace: bool,
) -> Result<Simulation, Failure> {
    let scenario =
        ppide_scene::Scenario::from_json(text).map_err(|e| Failure::input(e.to_string()))?;
    let problem = scenario
        .validate_dynamic()
        .map_err(|e| Failure::input(e.to_string()))?;
    let extent = problem.workspace.max() - problem.workspace.min();
    let (report, trace) = if args.planner == DynPlanner::Spacetime {
        // The reference keeps no margin unless asked: collision-free by the judge's rules.
        let margin = args.common.margin.unwrap_or(0.0);
        let settings = args.common.reference_settings(&problem.workspace, margin)?;
        if keep_trace {
            check_trace_size(&problem)?;
        }
        let (run, trace) = ppide_spacetime::reference_run_with(&problem, &settings, keep_trace);
        if let Some(why) = &run.failure {
            crate::warn(&format!("note: spacetime: {why}"));
        }
        (run.report, trace)
    } else {
        let cfg = args.common.config(args.planner, extent.to_array())?;
        if keep_trace {
            check_trace_size(&problem)?;
        }
        run(&problem, &cfg, keep_trace)
    };
    Ok(Simulation {
        line: serde_json::to_string(&report).unwrap_or_default(),
        report,
        trace,
    })
}

/// `ppide simulate`: prints the run's report and writes the files asked for.
pub fn simulate(args: &SimulateArgs) -> Result<(), Failure> {
    let text = crate::plan::read_input(&args.file)?;
    let wants_trace = args.trace.is_some() || args.html.is_some() || args.svg.is_some();
    let sim = simulate_run(&text, args, wants_trace)?;
    out!("{}", sim.line);
    if let Some(trace) = &sim.trace {
        if let Some(path) = &args.trace {
            write_file(path, &serde_json::to_string(trace).unwrap_or_default())?;
        }
        draw(
            &display_name(&args.file),
            trace,
            Some(&sim.report),
            args.html.as_ref(),
            args.svg.as_ref(),
        )?;
    }
    Ok(())
}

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

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse()
        .map_err(|e: ppide_records::BadShard| e.to_string())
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
    let header = Header {
        records: ppide_records::FORMAT,
        kind: "bench".to_string(),
        key: "seed".to_string(),
        setup: serde_json::to_value(&bench_setup).unwrap_or_default(),
        planners: bench_setup.planners.clone(),
        commit: COMMIT.to_string(),
        shard,
        keys: Keys::Range { first, count: sims },
    };
    let runs = results
        .iter()
        .flatten()
        .map(|r| record(r, yardstick.as_deref()))
        .collect::<Result<Vec<_>, _>>()?;
    let records = Records { header, runs };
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

/// Writes a record file whole or not at all: to FILE.partial, renamed to FILE when complete
/// (a shard killed halfway leaves no FILE, so rerunning the missing files resumes a batch);
/// its directory is made if need be.
fn write_records(path: &str, text: &str) -> Result<(), Failure> {
    let partial = format!("{path}.partial");
    if let Some(dir) = std::path::Path::new(path).parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| Failure {
                code: 3,
                message: format!("{}: {e}", dir.display()),
            })?;
        }
    }
    write_file(&partial, text)?;
    std::fs::rename(&partial, path).map_err(|e| Failure {
        code: 3,
        message: format!("{path}: {e}"),
    })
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
    planner: Option<ppide_spacetime::Settings>,
    yardstick: Option<ppide_spacetime::Settings>,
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
        let go = |settings: &ppide_spacetime::Settings| {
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
    Record::from_fields(fields, "seed").map_err(Failure::input)
}
