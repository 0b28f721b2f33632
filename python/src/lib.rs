//! `ppide._ppide`, the extension module of the `ppide` Python package (`python/ppide` is the
//! Python layer over it). Each function hands its work to the library of the `ppide` command
//! line (`ppide_cli`), so that `ppide.plan`, `ppide.simulate` and `ppide.evaluate` return the
//! JSON lines `ppide plan`, `ppide simulate` and `ppide evaluate` print, and fail with the
//! message they print: [`NoPathError`] where the command exits 1, `ValueError` where it exits
//! 2. `shortest_path` is the exact optimum among obstacles given as arrays, validated as a
//! scenario file is.
//!
//! Options are passed as the command line's (`["--planner", "astar"]`) and parsed by the same
//! clap definitions, so every option of the command is there, with its defaults and checks.
//! The heavy work runs with the interpreter detached (other Python threads go on).

use ppide_cli::Failure;
use ppide_cli::dynamic::{SimulateArgs, simulate_run};
use ppide_cli::evaluate::{EvaluateArgs, evaluate_lines};
use ppide_cli::plan::{PlanArgs, plan_lines};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    ppide,
    NoPathError,
    PyValueError,
    "No collision-free path exists (where the command line exits with code 1)."
);

/// The Python exception for a failure: the command line's message, without `error: `.
fn raise(f: Failure) -> PyErr {
    if f.kind == ppide_cli::FailureKind::NoPath {
        NoPathError::new_err(f.to_string())
    } else {
        PyValueError::new_err(f.to_string())
    }
}

/// A command's options, parsed as the command line parses them.
fn options<T: clap::Args + clap::FromArgMatches>(args: &[String]) -> PyResult<T> {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    ppide_cli::parse_options(&args).map_err(raise)
}

/// `ppide plan -` on `scenario` (JSON text) with the command's `args` (`-` first): its JSON
/// lines, one per planner.
#[pyfunction]
fn plan(py: Python<'_>, scenario: String, args: Vec<String>) -> PyResult<Vec<String>> {
    let args: PlanArgs = options(&args)?;
    py.detach(|| plan_lines(&scenario, &args))
        .map(|lines| lines.into_iter().map(|l| l.line).collect())
        .map_err(raise)
}

/// `ppide simulate -` on `scenario` with `args` (`-` first): the report's JSON line, and the
/// trace's JSON (what `--trace` writes) when `trace` is true.
#[pyfunction]
fn simulate(
    py: Python<'_>,
    scenario: String,
    args: Vec<String>,
    trace: bool,
) -> PyResult<(String, Option<String>)> {
    let args: SimulateArgs = options(&args)?;
    let sim = py
        .detach(|| simulate_run(&scenario, &args, trace))
        .map_err(raise)?;
    let trace = sim
        .trace
        .map(|t| serde_json::to_string(&t).unwrap_or_default());
    Ok((sim.line, trace))
}

/// `ppide evaluate` with `args`: its JSON lines (one, or with `--benchmark all` one per
/// benchmark and their average).
#[pyfunction]
fn evaluate(py: Python<'_>, args: Vec<String>) -> PyResult<Vec<String>> {
    let args: EvaluateArgs = options(&args)?;
    py.detach(|| evaluate_lines(&args)).map_err(raise)
}

/// The first non-finite number of the inputs, named as a scenario file's field.
fn non_finite(
    obstacles: &[Vec<[f64; 2]>],
    start: [f64; 2],
    goal: [f64; 2],
    workspace: [[f64; 2]; 2],
) -> Option<String> {
    let bad = |p: &[f64; 2]| !p.iter().all(|v| v.is_finite());
    if bad(&workspace[0]) || bad(&workspace[1]) {
        return Some("workspace".into());
    }
    if bad(&start) {
        return Some("start".into());
    }
    if bad(&goal) {
        return Some("goal".into());
    }
    obstacles.iter().enumerate().find_map(|(i, o)| {
        o.iter()
            .position(bad)
            .map(|j| format!("obstacles[{i}].vertices[{j}]"))
    })
}

/// The exact shortest path from `start` to `goal` among `obstacles` (each a list of vertices:
/// two make a segment, more a polygon) in `workspace` ((min, max) corners), for a robot of
/// `radius` (its centre among the obstacles grown by it): the path's vertices and its length.
/// The inputs are checked as a scenario file is (the same messages).
#[pyfunction]
#[pyo3(signature = (obstacles, start, goal, workspace, radius = 0.0))]
fn shortest_path(
    py: Python<'_>,
    obstacles: Vec<Vec<[f64; 2]>>,
    start: [f64; 2],
    goal: [f64; 2],
    workspace: [[f64; 2]; 2],
    radius: f64,
) -> PyResult<(Vec<[f64; 2]>, f64)> {
    if let Some(field) = non_finite(&obstacles, start, goal, workspace) {
        return Err(PyValueError::new_err(format!(
            "{field}: not a finite number"
        )));
    }
    if !radius.is_finite() {
        return Err(PyValueError::new_err("robot.radius: not a finite number"));
    }
    py.detach(|| optimum(&obstacles, start, goal, workspace, radius))
        .map_err(raise)
}

/// [`shortest_path`]'s work: the inputs as a scenario, validated, and the visibility graph.
fn optimum(
    obstacles: &[Vec<[f64; 2]>],
    start: [f64; 2],
    goal: [f64; 2],
    workspace: [[f64; 2]; 2],
    radius: f64,
) -> Result<(Vec<[f64; 2]>, f64), Failure> {
    use ppide_search::Planner;
    let obstacles: Vec<serde_json::Value> = obstacles
        .iter()
        .map(|v| {
            let kind = if v.len() == 2 { "segment" } else { "polygon" };
            serde_json::json!({"kind": kind, "vertices": v})
        })
        .collect();
    let mut scene = serde_json::json!({
        "workspace": {"min": workspace[0], "max": workspace[1]},
        "start": start,
        "goal": goal,
        "obstacles": obstacles,
    });
    if radius != 0.0 {
        scene["robot"] = serde_json::json!({ "radius": radius });
    }
    let (_, problem) = ppide_cli::plan::parse_scenario(&scene.to_string())?;
    let world = problem.configuration_space(0.0);
    let plan = ppide_search::Visgraph
        .plan(&world, problem.start, problem.goal)
        .map_err(|e| match e {
            ppide_search::PlanError::NoPath => Failure::no_path("no path"),
            e => Failure::input(e.to_string()),
        })?;
    let length = plan.length();
    Ok((plan.path.iter().map(|p| [p.x, p.y]).collect(), length))
}

/// The extension module.
#[pymodule]
fn _ppide(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("NoPathError", m.py().get_type::<NoPathError>())?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(shortest_path, m)?)?;
    Ok(())
}
