//! `ppide gen`, `ppide plan`, and the default comparison.

use crate::Failure;
use clap::{Args, ValueEnum};
use ppide_geometry::{DVec2, World, ratio};
use ppide_planner::bench::shown;
use ppide_scene::{GenParams, Problem, Scenario, generate};
use ppide_search::{PaperSearch, Plan, PlanError, Planner, Visgraph};
use serde::Serialize;
use std::io::Read;
use std::time::Instant;

/// The scenario `ppide` plans when run with no arguments.
pub const DEFAULT_SCENARIO: &str = include_str!("default_scenario.json");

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
}

#[derive(Args)]
pub struct PlanArgs {
    /// Scenario file, or `-` for stdin.
    file: String,
    /// The planner; repeat (or comma-separate) to run several: one JSON line each, and all of
    /// them overlaid in --svg.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "paper")]
    planner: Vec<PlannerName>,
    /// Run the shortcut pass after planning (paper planner).
    #[arg(long)]
    smooth: bool,
    /// Also draw the scenario and every path to this SVG file.
    #[arg(long)]
    svg: Option<String>,
    /// Plan many start/goal pairs in the scenario's world instead of its own start and goal:
    /// a JSON file `[[[sx, sy], [gx, gy]], ...]`; one JSON line per pair and planner. The
    /// visgraph planner prepares the world once (`micros` is then the query alone; the
    /// preparation is printed first as `{"prepare_micros": ...}`).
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

/// Reads a scenario file (or stdin for `-`) and validates it.
pub fn load(file: &str) -> Result<(Scenario, Problem), Failure> {
    let text = read_input(file)?;
    let scenario = Scenario::from_json(&text).map_err(|e| Failure::input(e.to_string()))?;
    let problem = scenario
        .validate()
        .map_err(|e| Failure::input(e.to_string()))?;
    Ok((scenario, problem))
}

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
    out!("{}", scenario.to_json());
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

fn planner(name: PlannerName, smooth: bool) -> Box<dyn Planner> {
    match name {
        PlannerName::Paper => Box::new(PaperSearch { smooth }),
        PlannerName::Visgraph => Box::new(Visgraph),
    }
}

/// Runs a planner in `world` (the problem's configuration space), timing it; maps "no path"
/// to exit code 1.
fn run(p: &dyn Planner, world: &World, problem: &Problem) -> Result<(Plan, f64), Failure> {
    let t = Instant::now();
    let plan = p.plan(world, problem.start, problem.goal);
    let micros = t.elapsed().as_secs_f64() * 1e6;
    match plan {
        Ok(plan) => Ok((plan, micros)),
        Err(PlanError::NoPath) => Err(Failure {
            code: 1,
            message: "no path".into(),
        }),
        Err(e) => Err(Failure::input(e.to_string())),
    }
}

pub fn plan(args: &PlanArgs) -> Result<(), Failure> {
    let (_, problem) = load(&args.file)?;
    // A disc robot plans for its centre among the obstacles grown by its radius.
    let cspace = problem.configuration_space(0.0);
    if let Some(file) = &args.queries {
        return plan_queries(args, &cspace, file);
    }
    let mut drawn = Vec::new();
    for &name in &args.planner {
        let smooth = args.smooth && name == PlannerName::Paper;
        let p = planner(name, smooth);
        let (plan, micros) = run(p.as_ref(), &cspace, &problem)?;
        let out = output(name, smooth, &plan, problem.start, problem.goal, micros);
        out!("{}", serde_json::to_string(&out).unwrap_or_default());
        drawn.push(ppide_viz::PlannedPath {
            name: p.name().to_string(),
            path: plan.path,
        });
    }
    if let Some(path) = &args.svg {
        let title = format!(
            "{}: {}",
            display_name(&args.file),
            drawn
                .iter()
                .map(|d| d.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
        let svg = ppide_viz::plan_svg(&title, &problem.world, problem.start, problem.goal, &drawn);
        write_file(path, &svg)?;
    }
    Ok(())
}

/// `ppide plan --queries`: every pair of the file with every planner.
fn plan_queries(args: &PlanArgs, world: &World, file: &str) -> Result<(), Failure> {
    let text = read_input(file)?;
    let pairs: Vec<[[f64; 2]; 2]> = serde_json::from_str(&text)
        .map_err(|e| Failure::input(format!("{}: {e}", display_name(file))))?;
    for &name in &args.planner {
        let smooth = args.smooth && name == PlannerName::Paper;
        let t = Instant::now();
        let prepared = (name == PlannerName::Visgraph).then(|| Visgraph::prepare(world));
        if prepared.is_some() {
            let micros = t.elapsed().as_secs_f64() * 1e6;
            out!("{{\"prepare_micros\":{micros}}}");
        }
        let p = planner(name, smooth);
        for [s, g] in &pairs {
            let (start, goal) = (DVec2::from_array(*s), DVec2::from_array(*g));
            let t = Instant::now();
            let result = match &prepared {
                Some(prep) => prep.query(start, goal),
                None => p.plan(world, start, goal),
            };
            let micros = t.elapsed().as_secs_f64() * 1e6;
            let line = match result {
                Ok(plan) => {
                    serde_json::to_string(&output(name, smooth, &plan, start, goal, micros))
                }
                Err(e) => serde_json::to_string(&serde_json::json!({
                    "planner": p.name(), "start": s, "goal": g, "error": e.to_string()
                })),
            };
            out!("{}", line.unwrap_or_default());
        }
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
        // The name the option takes (clap's, from the variant), so that input and output agree.
        planner: name
            .to_possible_value()
            .map(|v| v.get_name().to_string())
            .unwrap_or_default(),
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

/// Writes an output file; failure is exit code 3.
pub fn write_file(path: &str, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| Failure {
        code: 3,
        message: format!("{path}: {e}"),
    })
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
    std::fs::create_dir_all(out).map_err(|e| Failure {
        code: 3,
        message: format!("{}: {e}", out.display()),
    })?;
    let at = |name: &str| out.join(name).to_string_lossy().into_owned();
    let plan_svg = at("ppide-default-plan.svg");
    let svg = ppide_viz::plan_svg(
        "default scenario: every planner",
        &problem.world,
        problem.start,
        problem.goal,
        &drawn,
    );
    write_file(&plan_svg, &svg)?;
    let (strip, replay) = (
        at("ppide-default-strip.svg"),
        at("ppide-default-replay.html"),
    );
    default_dynamic(&strip, &replay)?;
    out!("wrote {plan_svg}");
    out!("wrote {strip}");
    out!("wrote {replay} (open it in a browser)");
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
        let (plan, micros) = run(p.as_ref(), &problem.world, problem)?;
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

/// The default dynamic scenario run by PPIDE with BP: its strip and replay written, and one
/// line about the run.
fn default_dynamic(strip: &str, replay: &str) -> Result<(), Failure> {
    let dynamic = Scenario::from_json(DEFAULT_DYNAMIC)
        .and_then(|s| s.validate_dynamic())
        .map_err(|e| Failure::input(e.to_string()))?;
    let cfg = ppide_planner::SimConfig::ppide(ppide_planner::Forecast::Predictor(
        ppide_predict::PredictorKind::Bp,
        ppide_predict::Settings::default(),
    ));
    let (report, trace) = ppide_planner::run(&dynamic, &cfg, true);
    let trace = trace.ok_or_else(|| Failure::input("no trace"))?;
    write_file(
        replay,
        &ppide_viz::replay_html("default dynamic scenario", &trace)
            .map_err(|e| Failure::input(e.to_string()))?,
    )?;
    write_file(
        strip,
        &ppide_viz::strip_svg("default dynamic scenario", &trace)
            .map_err(|e| Failure::input(e.to_string()))?,
    )?;
    out!("");
    out!(
        "dynamic default (the same obstacles moving; PPIDE, BP, receding-horizon safety): reached {}, {} rounds, {:.1} s, R = {}, {} collisions, min clearance {} m",
        report.reached,
        report.rounds,
        report.travel_time,
        shown(report.ratio, 4),
        report.collisions,
        shown(report.min_clearance, 2)
    );
    Ok(())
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
