//! `ppide gen`, `ppide plan`, and the default comparison.

use crate::Failure;
use clap::{Args, ValueEnum};
use ppide_astar::GridAstar;
use ppide_geometry::{DVec2, World, ratio};
use ppide_scene::{GenParams, Problem, Scenario, generate};
use ppide_search::{PaperSearch, Plan, PlanError, Planner, Visgraph};
use ppide_sim::bench::shown;
use serde::Serialize;
use std::io::Read;
use std::time::Instant;

/// The scenario `ppide` plans when run with no arguments.
pub const DEFAULT_SCENARIO: &str = include_str!("default_scenario.json");

/// The options of `ppide gen`.
#[derive(Args)]
pub struct GenArgs {
    /// Number of obstacles.
    #[arg(long, required_unless_present = "crowd")]
    obstacles: Option<usize>,
    /// Total number of vertices (segments have 2, polygons at least 3).
    #[arg(long, required_unless_present = "crowd")]
    vertices: Option<usize>,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A CrowdNav-style crowd instead: `circle` or `square` crossing, humans driven by ORCA
    /// (docs/scenario.md).
    // Read as text (and --humans too) so that a bad value is one error line.
    #[arg(long, value_name = "circle|square", conflicts_with_all = ["obstacles", "vertices", "dynamic", "size", "shape", "max_obstacle_speed"])]
    crowd: Option<String>,
    /// With --crowd: the number of humans (default 5, CrowdNav's).
    #[arg(long, value_name = "N")]
    humans: Option<String>,
    /// Side of the square workspace, in metres.
    #[arg(long, default_value_t = ppide_scene::DEFAULT_SIZE)]
    size: f64,
    /// Give the obstacles random motions (and add robot, round and time-limit fields).
    #[arg(long)]
    dynamic: bool,
    /// With --dynamic: the fastest an obstacle moves, m/s.
    #[arg(long, default_value_t = ppide_scene::DEFAULT_MAX_OBSTACLE_SPEED)]
    max_obstacle_speed: f64,
    /// Obstacle shapes: a mix of segments and polygons, polygons only (the peer benchmark's
    /// scenes), or one star polygon of --vertices vertices (needs --obstacles 1, static).
    #[arg(long, value_enum, default_value = "mixed")]
    shape: Shape,
}

/// What `ppide gen` makes.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
pub enum Shape {
    /// Segments and polygons.
    Mixed,
    /// Polygons only.
    Polygons,
    /// One large star-shaped polygon.
    Star,
}

/// Which static planner to run.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
pub enum PlannerName {
    /// The paper's Algorithm 1, with reach-checked repair.
    Paper,
    /// The exact shortest path (visibility graph).
    Visgraph,
    /// Grid A* (the paper's baseline): 8-connected cells, octile heuristic.
    Astar,
}

impl PlannerName {
    /// The name the option takes (clap's, from the variant), so that input and output agree.
    pub fn name(self) -> String {
        self.to_possible_value()
            .map(|v| v.get_name().to_string())
            .unwrap_or_default()
    }
}

/// The options of `ppide plan`.
#[derive(Args)]
pub struct PlanArgs {
    /// Scenario file, or `-` for stdin.
    file: String,
    /// The planner; repeat (or comma-separate) to run several: one JSON line each, and all of
    /// them overlaid in --svg.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "paper")]
    planner: Vec<PlannerName>,
    /// Run the shortcut pass after planning (paper and astar).
    #[arg(long)]
    smooth: bool,
    /// A* cell size in metres (default: the workspace's longer side / 200).
    #[arg(long)]
    cell: Option<f64>,
    /// Also draw the scenario and every path to this SVG file.
    #[arg(long)]
    svg: Option<String>,
    /// Plan many start/goal pairs in the scenario's world instead of its own start and goal:
    /// a JSON file `[[[sx, sy], [gx, gy]], ...]`; one JSON line per pair and planner, each with
    /// the pair's `index`, `start` and `goal` (and `error` if it failed). The visgraph planner
    /// prepares the world once (`micros` is then the query alone; the preparation is printed
    /// first as `{"planner": "visgraph", "prepare_micros": ...}`). Exit code 0 when every
    /// query was planned, 1 when some had no path, 2 when some were bad input (an endpoint
    /// outside the workspace or inside an obstacle).
    #[arg(long, conflicts_with = "svg")]
    queries: Option<String>,
}

/// The largest input file read, bytes. A scenario at the vertex limit is under 1 MB and a
/// trace of the longest run a few hundred MB at most; past this the input is refused unread.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Reads a whole input file (or stdin for `-`), refusing more than [`MAX_INPUT_BYTES`].
pub fn read_input(file: &str) -> Result<String, Failure> {
    let name = if file == "-" { "stdin" } else { file };
    let reader: Box<dyn Read> = if file == "-" {
        Box::new(std::io::stdin())
    } else {
        Box::new(std::fs::File::open(file).map_err(|e| Failure::input(format!("{name}: {e}")))?)
    };
    let mut text = String::new();
    reader
        .take(MAX_INPUT_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| Failure::input(format!("{name}: {e}")))?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(Failure::input(format!(
            "{name}: larger than the limit of {MAX_INPUT_BYTES} bytes"
        )));
    }
    Ok(text)
}

/// Parses and validates a scenario's JSON text.
pub fn parse_scenario(text: &str) -> Result<(Scenario, Problem), Failure> {
    let scenario = Scenario::from_json(text).map_err(|e| Failure::input(e.to_string()))?;
    let problem = scenario
        .validate()
        .map_err(|e| Failure::input(e.to_string()))?;
    Ok((scenario, problem))
}

/// Reads a scenario file (or stdin for `-`) and validates it.
pub fn load(file: &str) -> Result<(Scenario, Problem), Failure> {
    parse_scenario(&read_input(file)?)
}

/// A scenario as JSON with one obstacle a line: compact, yet a diff or a reader sees each
/// obstacle (serde_json's compact text, with a line break after `"obstacles":[` and after
/// every top-level obstacle).
pub fn scenario_json(scenario: &Scenario) -> String {
    let compact = serde_json::to_string(scenario).unwrap_or_default();
    let mut out = String::with_capacity(compact.len() + 16 * scenario.obstacles.len());
    let (mut depth, mut in_string, mut escaped) = (0usize, false, false);
    // The depth of the obstacles array's elements, while inside it.
    let mut obstacles_at = None;
    for (i, c) in compact.char_indices() {
        if in_string {
            out.push(c);
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '[' | '{' => depth += 1,
            ']' | '}' => {
                if obstacles_at == Some(depth) && c == ']' {
                    out.push('\n');
                    obstacles_at = None;
                }
                depth -= 1;
            }
            _ => {}
        }
        out.push(c);
        if c == '[' && depth == 2 && compact[..i].ends_with("\"obstacles\":") {
            out.push('\n');
            obstacles_at = Some(2);
        } else if c == ',' && obstacles_at == Some(depth) {
            out.push('\n');
        }
    }
    out
}

/// `ppide gen`: prints a generated scenario, one obstacle a line.
pub fn generate_cmd(args: &GenArgs) -> Result<(), Failure> {
    match (&args.crowd, &args.humans) {
        (Some(crowd), humans) => return generate_crowd(crowd, humans.as_deref(), args.seed),
        (None, Some(_)) => return Err(Failure::input("humans: needs --crowd")),
        (None, None) => {}
    }
    // clap makes both present without --crowd.
    let (obstacles, vertices) = (
        args.obstacles.unwrap_or_default(),
        args.vertices.unwrap_or_default(),
    );
    let params = GenParams {
        obstacles,
        vertices,
        seed: args.seed,
        size: args.size,
        max_obstacle_speed: args.dynamic.then_some(args.max_obstacle_speed),
    };
    let scenario = match args.shape {
        Shape::Mixed => generate(&params),
        Shape::Polygons => ppide_scene::generate_polygons(&params),
        Shape::Star if obstacles != 1 || args.dynamic => {
            return Err(Failure::input(
                "shape: a star is one static obstacle (--obstacles 1, no --dynamic)",
            ));
        }
        Shape::Star => ppide_scene::star(vertices, args.size),
    }
    .map_err(|e| Failure::input(e.to_string()))?;
    out!("{}", scenario_json(&scenario));
    Ok(())
}

/// `ppide gen --crowd circle|square [--humans N]`: one CrowdNav-style episode.
fn generate_crowd(crowd: &str, humans: Option<&str>, seed: u64) -> Result<(), Failure> {
    let crossing: ppide_crowd::Crossing = crowd
        .parse()
        .map_err(|e: ppide_crowd::CrowdError| Failure::input(e.to_string()))?;
    let humans = match humans {
        None => ppide_crowd::DEFAULT_HUMANS,
        Some(text) => text.parse().map_err(|_| {
            Failure::input(format!(
                "humans: `{text}` is not a whole number from 0 to {}",
                ppide_crowd::MAX_HUMANS
            ))
        })?,
    };
    let params = ppide_crowd::CrowdParams {
        crossing,
        humans,
        seed,
    };
    let scenario = ppide_crowd::generate(&params).map_err(|e| Failure::input(e.to_string()))?;
    out!("{}", scenario.to_json());
    Ok(())
}

/// The JSON object `ppide plan` prints.
#[derive(Serialize)]
struct PlanOutput {
    planner: String,
    smooth: bool,
    length: f64,
    straight: f64,
    ratio: f64,
    path: Vec<[f64; 2]>,
    repairs: u32,
    fallback: bool,
    self_check_failed: bool,
    micros: f64,
}

/// A planner's result line in `--queries`: the query, then the plan's fields.
#[derive(Serialize)]
struct QueryOutput {
    index: usize,
    start: [f64; 2],
    goal: [f64; 2],
    #[serde(flatten)]
    plan: PlanOutput,
}

/// A query that failed.
#[derive(Serialize)]
struct QueryFailure {
    index: usize,
    start: [f64; 2],
    goal: [f64; 2],
    planner: String,
    error: String,
}

/// The planners' options, checked against workspace sides `extent`.
fn planner(
    name: PlannerName,
    args: &PlanArgs,
    extent: [f64; 2],
) -> Result<Box<dyn Planner>, Failure> {
    Ok(match name {
        PlannerName::Paper => Box::new(PaperSearch {
            smooth: args.smooth,
        }),
        PlannerName::Visgraph => Box::new(Visgraph),
        PlannerName::Astar => {
            check_cell(args.cell, extent, true)?;
            Box::new(GridAstar {
                cell: args.cell,
                shortcut: args.smooth,
            })
        }
    })
}

/// Whether the shortcut pass runs for this planner (the exact optimum needs none).
fn smooths(name: PlannerName, args: &PlanArgs) -> bool {
    args.smooth && name != PlannerName::Visgraph
}

/// Checks an A* cell size: positive, and (for a grid that will be built) a grid of at most
/// [`ppide_astar::MAX_GRID_CELLS`] cells over workspace sides `extent`.
pub fn check_cell(cell: Option<f64>, extent: [f64; 2], builds_grid: bool) -> Result<(), Failure> {
    let Some(c) = cell else { return Ok(()) };
    if !(c.is_finite() && c > 0.0) {
        return Err(Failure::input("cell: must be a positive number"));
    }
    let cells = (extent[0] / c).ceil() * (extent[1] / c).ceil();
    if builds_grid && (cells.is_nan() || cells > ppide_astar::MAX_GRID_CELLS as f64) {
        return Err(Failure::input(format!(
            "cell: a grid of {c} m cells has {cells:e} cells here, more than the limit of {}",
            ppide_astar::MAX_GRID_CELLS
        )));
    }
    Ok(())
}

/// Maps a planner's error to the user's: "no path" is exit code 1, the rest bad input.
fn plan_failure(e: PlanError) -> Failure {
    match e {
        PlanError::NoPath => Failure::no_path("no path"),
        e => Failure::input(e.to_string()),
    }
}

/// Runs a planner in `world` (the problem's configuration space), timing it.
fn run(
    p: &dyn Planner,
    world: &World,
    start: DVec2,
    goal: DVec2,
) -> (Result<Plan, PlanError>, f64) {
    let t = Instant::now();
    let plan = p.plan(world, start, goal);
    (plan, t.elapsed().as_secs_f64() * 1e6)
}

/// One planner's result: the JSON line `ppide plan` prints, and the path for the picture.
pub struct PlanLine {
    /// The JSON object, as printed.
    pub line: String,
    /// The planner's name and path.
    pub planned: ppide_viz::PlannedPath,
}

/// What `ppide plan` prints for a scenario's JSON `text`: one line per planner of `args`
/// (its `file` is not read). The first planner that finds no path ends it (exit code 1).
pub fn plan_lines(text: &str, args: &PlanArgs) -> Result<Vec<PlanLine>, Failure> {
    let (_, problem) = parse_scenario(text)?;
    // A disc robot plans for its centre among the obstacles grown by its radius.
    let cspace = problem.configuration_space(0.0);
    let extent = (problem.world.workspace().max() - problem.world.workspace().min()).to_array();
    let mut lines = Vec::new();
    for &name in &args.planner {
        let p = planner(name, args, extent)?;
        let (plan, micros) = run(p.as_ref(), &cspace, problem.start, problem.goal);
        let plan = plan.map_err(plan_failure)?;
        let out = output(
            name,
            smooths(name, args),
            &plan,
            problem.start,
            problem.goal,
            micros,
        );
        lines.push(PlanLine {
            line: serde_json::to_string(&out).unwrap_or_default(),
            planned: ppide_viz::PlannedPath {
                name: p.name().to_string(),
                path: plan.path,
            },
        });
    }
    Ok(lines)
}

/// `ppide plan`: prints [`plan_lines`] (or the `--queries` lines) and writes the picture.
pub fn plan(args: &PlanArgs) -> Result<(), Failure> {
    let text = read_input(&args.file)?;
    if let Some(file) = &args.queries {
        return plan_queries(args, &text, file);
    }
    let lines = plan_lines(&text, args)?;
    for l in &lines {
        out!("{}", l.line);
    }
    if let Some(path) = &args.svg {
        let (_, problem) = parse_scenario(&text)?;
        let drawn: Vec<_> = lines.into_iter().map(|l| l.planned).collect();
        let names: Vec<&str> = drawn.iter().map(|d| d.name.as_str()).collect();
        let title = format!("{}: {}", display_name(&args.file), names.join(", "));
        write_file(path, &plan_picture(&title, &problem, &drawn))?;
    }
    Ok(())
}

/// The plan picture; a disc robot's with its grown obstacles and its disc at start and goal.
fn plan_picture(title: &str, problem: &Problem, drawn: &[ppide_viz::PlannedPath]) -> String {
    if problem.radius > 0.0 {
        let grown = problem.configuration_space(0.0);
        let robot = ppide_viz::DiscRobot {
            radius: problem.radius,
            grown: &grown,
        };
        ppide_viz::disc_plan_svg(
            title,
            &problem.world,
            robot,
            problem.start,
            problem.goal,
            drawn,
        )
    } else {
        ppide_viz::plan_svg(title, &problem.world, problem.start, problem.goal, drawn)
    }
}

/// `ppide plan --queries`: every pair of the file with every planner. Every pair gets its
/// line; afterwards a failed query is exit code 1 (no path) or 2 (bad input), as documented
/// on the option.
fn plan_queries(args: &PlanArgs, text: &str, file: &str) -> Result<(), Failure> {
    let (_, problem) = parse_scenario(text)?;
    let world = problem.configuration_space(0.0);
    let extent = (world.workspace().max() - world.workspace().min()).to_array();
    let pairs: Vec<[[f64; 2]; 2]> = serde_json::from_str(&read_input(file)?)
        .map_err(|e| Failure::input(format!("{}: {e}", display_name(file))))?;
    let (mut no_path, mut bad) = (Vec::new(), Vec::new());
    for &name in &args.planner {
        let t = Instant::now();
        let prepared = (name == PlannerName::Visgraph).then(|| Visgraph::prepare(&world));
        if prepared.is_some() {
            let micros = t.elapsed().as_secs_f64() * 1e6;
            out!("{{\"planner\":\"visgraph\",\"prepare_micros\":{micros}}}");
        }
        let p = planner(name, args, extent)?;
        for (index, &[s, g]) in pairs.iter().enumerate() {
            let (start, goal) = (DVec2::from_array(s), DVec2::from_array(g));
            let (result, micros) = match &prepared {
                Some(prep) => {
                    let t = Instant::now();
                    let r = prep.query(start, goal);
                    (r, t.elapsed().as_secs_f64() * 1e6)
                }
                None => run(p.as_ref(), &world, start, goal),
            };
            let line = match result {
                Ok(plan) => serde_json::to_string(&QueryOutput {
                    index,
                    start: s,
                    goal: g,
                    plan: output(name, smooths(name, args), &plan, start, goal, micros),
                }),
                Err(e) => {
                    let failed = if matches!(e, PlanError::NoPath) {
                        &mut no_path
                    } else {
                        &mut bad
                    };
                    failed.push(index);
                    serde_json::to_string(&QueryFailure {
                        index,
                        start: s,
                        goal: g,
                        planner: name.name(),
                        error: e.to_string(),
                    })
                }
            };
            out!("{}", line.unwrap_or_default());
        }
    }
    queries_outcome(&no_path, &bad, pairs.len() * args.planner.len())
}

/// The failure that ends a `--queries` run with failed queries: bad input before no path.
fn queries_outcome(no_path: &[usize], bad: &[usize], total: usize) -> Result<(), Failure> {
    let list = |v: &[usize]| {
        let mut v = v.to_vec();
        v.sort_unstable();
        v.dedup();
        v.iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let failed = no_path.len() + bad.len();
    if !bad.is_empty() {
        return Err(Failure::input(format!(
            "queries: {failed} of {total} failed; bad input at index {}",
            list(bad)
        )));
    }
    if !no_path.is_empty() {
        return Err(Failure::no_path(format!(
            "queries: {failed} of {total} failed; no path at index {}",
            list(no_path)
        )));
    }
    Ok(())
}

fn output(
    name: PlannerName,
    smooth: bool,
    plan: &Plan,
    start: DVec2,
    goal: DVec2,
    micros: f64,
) -> PlanOutput {
    let length = plan.length();
    PlanOutput {
        planner: name.name(),
        smooth,
        length,
        straight: start.distance(goal),
        ratio: ratio(length, start, goal),
        path: plan.path.iter().map(|v| [v.x, v.y]).collect(),
        repairs: plan.repairs,
        fallback: plan.fallback,
        self_check_failed: plan.self_check_failed,
        micros,
    }
}

/// A file name for titles (`-` reads as stdin).
pub fn display_name(file: &str) -> String {
    if file == "-" {
        return "stdin".into();
    }
    std::path::Path::new(file)
        .file_name()
        .map_or(file.to_string(), |n| n.to_string_lossy().into_owned())
}

/// Writes an output file and says so on stderr (`wrote FILE`); failure is exit code 3.
pub fn write_file(path: &str, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| Failure::output(format!("{path}: {e}")))?;
    let hint = if path.ends_with(".html") {
        " (open it in a browser)"
    } else {
        ""
    };
    crate::warn(&format!("wrote {path}{hint}"));
    Ok(())
}

/// The dynamic scenario whose replay `ppide` writes when run with no arguments.
pub const DEFAULT_DYNAMIC: &str = include_str!("default_dynamic.json");

/// `ppide` with no arguments: every planner on the embedded default scenario, and its pictures
/// written to `out`.
pub fn compare_default(out: &std::path::Path) -> Result<(), Failure> {
    let scenario =
        Scenario::from_json(DEFAULT_SCENARIO).map_err(|e| Failure::input(e.to_string()))?;
    let problem = scenario
        .validate()
        .map_err(|e| Failure::input(e.to_string()))?;
    out!(
        "ppide: default scenario ({} obstacles, {} vertices), p = ({}, {}), q = ({}, {}), |pq| = {:.3} m",
        scenario.obstacles.len(),
        scenario
            .obstacles
            .iter()
            .map(|o| o.vertices.len())
            .sum::<usize>(),
        problem.start.x,
        problem.start.y,
        problem.goal.x,
        problem.goal.y,
        problem.start.distance(problem.goal)
    );
    out!("");
    let drawn = compare_planners(&problem)?;
    out!("");
    out!("R = length / |pq| (the paper's R); visgraph is the exact optimum.");
    let (report, trace) = default_dynamic()?;
    out!("");
    out!(
        "dynamic default (the same obstacles moving; PPIDE, BP, receding-horizon safety): reached {}, {} rounds, {:.1} s, R = {}, {} collisions, min clearance {} m",
        report.result.reached,
        report.result.rounds,
        report.result.travel_time,
        shown(report.result.ratio, 4),
        report.result.collisions,
        shown(report.result.min_clearance, 2)
    );
    std::fs::create_dir_all(out).map_err(|e| Failure::output(format!("{}: {e}", out.display())))?;
    let at = |name: &str| out.join(name).to_string_lossy().into_owned();
    let svg = ppide_viz::plan_svg(
        "default scenario: every planner",
        &problem.world,
        problem.start,
        problem.goal,
        &drawn,
    );
    write_file(&at("ppide-default-plan.svg"), &svg)?;
    let name = "default dynamic scenario";
    write_file(
        &at("ppide-default-strip.svg"),
        &ppide_viz::strip_svg(name, &trace).map_err(|e| Failure::input(e.to_string()))?,
    )?;
    write_file(
        &at("ppide-default-replay.html"),
        &ppide_viz::replay_html(name, &trace, Some(&report))
            .map_err(|e| Failure::input(e.to_string()))?,
    )?;
    out!(
        "Plan your own: ppide gen --obstacles 10 --vertices 50 --seed 1 > s.json && ppide plan s.json"
    );
    Ok(())
}

/// The comparison table of every static planner on `problem`; the paths, for the picture.
fn compare_planners(problem: &Problem) -> Result<Vec<ppide_viz::PlannedPath>, Failure> {
    out!(
        "{:<14} {:>10} {:>7} {:>5} {:>8} {:>9} {:>10}",
        "planner",
        "length/m",
        "R",
        "legs",
        "repairs",
        "fallback",
        "time/us"
    );
    let planners: [Box<dyn Planner>; 3] = [
        Box::new(PaperSearch { smooth: false }),
        Box::new(PaperSearch { smooth: true }),
        Box::new(Visgraph),
    ];
    let mut drawn = Vec::new();
    for p in &planners {
        let (plan, micros) = run(p.as_ref(), &problem.world, problem.start, problem.goal);
        let plan = plan.map_err(plan_failure)?;
        drawn.push(ppide_viz::PlannedPath {
            name: p.name().to_string(),
            path: plan.path.clone(),
        });
        out!(
            "{:<14} {:>10.3} {:>7.4} {:>5} {:>8} {:>9} {:>10.1}",
            p.name(),
            plan.length(),
            ratio(plan.length(), problem.start, problem.goal),
            plan.path.len() - 1,
            plan.repairs,
            plan.fallback,
            micros
        );
    }
    Ok(drawn)
}

/// The default dynamic scenario run by PPIDE with BP: its report and trace.
fn default_dynamic() -> Result<(ppide_trace::RunReport, ppide_trace::Trace), Failure> {
    let dynamic = Scenario::from_json(DEFAULT_DYNAMIC)
        .and_then(|s| s.validate_dynamic())
        .map_err(|e| Failure::input(e.to_string()))?;
    let cfg = ppide_planner::SimConfig::ppide(ppide_planner::Forecast::Predictor(
        ppide_predict::PredictorKind::Bp,
        ppide_predict::Settings::default(),
    ));
    let (report, trace) = ppide_planner::run(&dynamic, &cfg, true);
    Ok((report, trace.ok_or_else(|| Failure::input("no trace"))?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scenario_is_valid_and_solvable() {
        let s = Scenario::from_json(DEFAULT_SCENARIO).unwrap();
        let p = s.validate().unwrap();
        let best = Visgraph.plan(&p.world, p.start, p.goal).unwrap();
        assert!(
            best.path.len() > 2,
            "the default scene should need a detour"
        );
    }
}
