//! `ppide simulate` and `ppide bench`.

use crate::Failure;
use crate::plan::{display_name, load, write_file};
use crate::predict::parse_predictor;
use clap::{Args, ValueEnum};
use ppide_astar::GridAstar;
use ppide_planner::{Forecast, Safety, SimConfig, run};
use ppide_predict::Settings;
use ppide_search::PaperSearch;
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

/// A `--predictor` that is neither a predictor nor `oracle`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownForecast(ppide_predict::UnknownPredictor);

impl std::fmt::Display for UnknownForecast {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}, or oracle", self.0)
    }
}

impl std::error::Error for UnknownForecast {}

/// Parses `oracle` or a predictor name.
fn parse_forecast(name: &str) -> Result<Forecast, UnknownForecast> {
    if name == "oracle" {
        return Ok(Forecast::Oracle);
    }
    parse_predictor(name)
        .map(|k| Forecast::Predictor(k, Settings::default()))
        .map_err(UnknownForecast)
}

/// Options shared by simulate and bench.
#[derive(Args)]
pub struct LoopArgs {
    /// The predictor: bp (the paper's), rbf, ar, cv, ca, last, linear, or oracle (the true future
    /// pose).
    #[arg(long, value_parser = parse_forecast, default_value = "bp")]
    pub(crate) predictor: Forecast,
    /// The safety mode: receding (plan the next --lookahead seconds in space-time among the
    /// predictions, check it, fall back to timed), guarded (receding, its committed motion kept
    /// out of where obstacles within the scenario's obstacle_speed_bound could be), timed
    /// (check every candidate motion over the horizon), swept or snapshot (the paper: plan against the predicted poses and follow the
    /// plan).
    #[arg(long, default_value_t = Safety::Receding)]
    pub(crate) safety: Safety,
    /// Clearance beyond the robot's radius held against predicted obstacles, m (default:
    /// 0.1 in the receding and timed modes, 0 in the paper's modes).
    #[arg(long)]
    pub(crate) margin: Option<f64>,
    /// Standard deviation of Gaussian noise added to the sensed obstacle positions, m.
    #[arg(long, default_value_t = 0.0)]
    pub(crate) sensor_noise: f64,
    /// The seed of the sensing noise.
    #[arg(long, default_value_t = 1)]
    pub(crate) noise_seed: u64,
    /// Rounds the predictions, swept regions and timed check look ahead (2 to 10).
    #[arg(long, default_value_t = ppide_planner::DEFAULT_HORIZON)]
    pub(crate) horizon: usize,
    /// Seconds the receding mode plans ahead in space-time (0.5 to 30).
    #[arg(long, default_value_t = ppide_planner::DEFAULT_LOOKAHEAD)]
    pub(crate) lookahead: f64,
    /// The receding mode's miscoverage: each prediction set holds the true position with
    /// probability at least 1 - alpha (0.001 to 0.5).
    #[arg(long, default_value_t = ppide_predict::conformal::DEFAULT_ALPHA)]
    pub(crate) alpha: f64,
    /// Smooth PPIDE's path every round.
    #[arg(long)]
    pub(crate) smooth: bool,
    /// A* cell size in metres (default: the workspace's longer side / 200).
    #[arg(long)]
    pub(crate) cell: Option<f64>,
    /// The space-time reference's lattice spacing in metres (default: the workspace's longer
    /// side / 400, 0.25 m on 100 m).
    #[arg(long)]
    pub(crate) reference_cell: Option<f64>,
    /// The space-time reference's moves between lattice points: 8 or 16.
    #[arg(long, default_value_t = 16)]
    pub(crate) reference_moves: u8,
    /// What the robot assumes of the obstacles' speed, m/s, in place of the scenario's
    /// `obstacle_speed_bound` (the judge counts the obstacles that break it).
    #[arg(long)]
    pub(crate) obstacle_speed_bound: Option<f64>,
    /// Rounds after the committed one the guarded mode's contingency must stay out of the
    /// reachable sets (1 to 10; default 1).
    #[arg(long)]
    pub(crate) contingency_rounds: Option<usize>,
}

/// A finite number of metres from 0 to `max`, or the field's error naming that range (and why
/// it ends there, if `why` says).
pub(crate) fn metres_within(field: &str, x: f64, max: f64, why: &str) -> Result<f64, Failure> {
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
    pub(crate) fn reference_settings(
        &self,
        ws: &ppide_geometry::Workspace,
        margin: f64,
    ) -> Result<ppide_spacetime::ReferenceSettings, Failure> {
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
        let settings = ppide_spacetime::ReferenceSettings {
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
    pub(crate) fn config(
        &self,
        planner: DynPlanner,
        extent: [f64; 2],
    ) -> Result<SimConfig, Failure> {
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
        if let Some(n) = self.contingency_rounds {
            if !(1..=10).contains(&n) {
                return Err(Failure::input("contingency-rounds: must be from 1 to 10"));
            }
            cfg.contingency_rounds = n;
        }
        Ok(cfg)
    }

    /// The bound to declare in place of the scenario's, checked (`--obstacle-speed-bound`).
    pub(crate) fn bound(&self) -> Result<Option<f64>, Failure> {
        self.obstacle_speed_bound
            .map(|b| {
                if b.is_finite() && (0.0..=ppide_scene::limits::MAX_BOUND).contains(&b) {
                    Ok(b)
                } else {
                    Err(Failure::input(format!(
                        "obstacle-speed-bound: must be a number from 0 to {} m/s",
                        ppide_scene::limits::MAX_BOUND
                    )))
                }
            })
            .transpose()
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
    let mut scenario =
        ppide_scene::Scenario::from_json(text).map_err(|e| Failure::input(e.to_string()))?;
    if let Some(b) = args.common.bound()? {
        scenario.obstacle_speed_bound = Some(b);
    }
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
