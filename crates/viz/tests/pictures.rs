//! The pictures parse as XML, hold what they should, and stay small.

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, Workspace, World};
use ppide_planner::{Forecast, Safety, SimConfig, Trace, TraceRound, run};
use ppide_scene::Scenario;
use ppide_search::{PaperSearch, Planner, Visgraph};
use ppide_viz::{
    PlannedPath, TraceError, TraceScenario, check_trace, plan_svg, replay_html, strip_svg,
};

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn small_world() -> World {
    World::new(
        Workspace::new(v(0., 0.), v(20., 10.)).unwrap(),
        vec![
            Obstacle::Linear(Segment::new(v(6., 1.), v(6., 7.)).unwrap()),
            Obstacle::Planar(
                Polygon::new(vec![v(11., 3.), v(15., 3.), v(14., 8.), v(12., 8.)]).unwrap(),
            ),
        ],
    )
}

fn count(doc: &roxmltree::Document, class: &str) -> usize {
    doc.descendants()
        .filter(|n| {
            n.attribute("class")
                .is_some_and(|c| c.split(' ').any(|w| w == class))
        })
        .count()
}

#[test]
fn plan_svg_has_one_element_per_obstacle_and_one_path_per_planner() {
    let w = small_world();
    let (p, q) = (v(1., 5.), v(19., 5.));
    let paths: Vec<PlannedPath> = [&PaperSearch::default() as &dyn Planner, &Visgraph]
        .iter()
        .map(|pl| PlannedPath {
            name: pl.name().into(),
            path: pl.plan(&w, p, q).unwrap().path,
        })
        .collect();
    let svg = plan_svg("small scene", &w, p, q, &paths);
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    assert_eq!(count(&doc, "obstacle"), 2);
    assert_eq!(count(&doc, "plan"), 2);
    assert_eq!(count(&doc, "legend"), 2);
    assert!(svg.contains("R = "), "legend shows R");
    assert!(svg.contains("x / m") && svg.contains("scale-bar"));
}

/// A golden file, regenerated on purpose with `UPDATE_GOLDEN=1 cargo test -p ppide-viz` and
/// reviewed in the diff.
#[test]
fn plan_svg_of_the_small_scene_matches_the_golden_file() {
    let w = small_world();
    let (p, q) = (v(1., 5.), v(19., 5.));
    let path = Visgraph.plan(&w, p, q).unwrap().path;
    let svg = plan_svg(
        "small scene",
        &w,
        p,
        q,
        &[PlannedPath {
            name: "visgraph".into(),
            path,
        }],
    );
    let golden =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/plan_small.svg");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&golden, &svg).unwrap();
    }
    let want = std::fs::read_to_string(&golden).expect("golden file (UPDATE_GOLDEN=1 writes it)");
    assert_eq!(svg, want, "plan SVG changed: review, then UPDATE_GOLDEN=1");
}

fn default_trace(safety: Safety) -> Trace {
    let s = Scenario::from_json(include_str!("../../cli/src/default_dynamic.json")).unwrap();
    let p = s.validate_dynamic().unwrap();
    let cfg = SimConfig::ppide(Forecast::Predictor(
        ppide_predict::PredictorKind::Ar,
        Default::default(),
    ))
    .safety(safety);
    run(&p, &cfg, true).1.unwrap()
}

#[test]
fn strip_and_replay_hold_the_run() {
    let trace = default_trace(Safety::Swept);
    let strip = strip_svg("default", &trace).unwrap();
    let doc = roxmltree::Document::parse(&strip).expect("well-formed XML");
    assert_eq!(count(&doc, "state"), 4);
    let html = replay_html("default", &trace).unwrap();
    assert!(html.starts_with("<!doctype html>"));
    for needle in [
        "id=\"play\"",
        "id=\"scrub\"",
        "id=\"speed\"",
        "id=\"robot\"",
        "id=\"regions\"",
        "setInterval",
    ] {
        assert!(html.contains(needle), "{needle}");
    }
    assert!(
        !html.contains("src=\"http") && !html.contains("href=\"http"),
        "no external resources"
    );
    assert!(!html.contains("<script src"), "script is inline");
    assert!(
        html.contains("\"s\":[["),
        "regions planned against are in the data"
    );
    let snapshot = replay_html("default", &default_trace(Safety::Snapshot)).unwrap();
    assert!(
        !snapshot.contains("\"s\":[["),
        "the paper's snapshot plans against the poses"
    );
}

#[test]
fn a_broken_or_foreign_trace_is_a_clear_error() {
    let mut trace = default_trace(Safety::Snapshot);
    let ws = trace.workspace;
    let shapes = trace.shapes.clone();
    assert_eq!(
        check_trace(
            &trace,
            Some(TraceScenario {
                workspace: ws,
                start: trace.start,
                goal: trace.goal,
                shapes: &shapes
            })
        ),
        Ok(())
    );
    let other_goal = [1.0, 1.0];
    assert!(matches!(
        check_trace(
            &trace,
            Some(TraceScenario {
                workspace: ws,
                start: trace.start,
                goal: other_goal,
                shapes: &shapes
            })
        ),
        Err(TraceError::OtherScenario(_))
    ));
    trace.rounds[3].poses.pop();
    let e = replay_html("x", &trace).unwrap_err();
    assert_eq!(
        e.to_string(),
        "trace: rounds[3].poses has 7 entries, expected 8"
    );
    trace.rounds.clear();
    assert_eq!(strip_svg("x", &trace).unwrap_err(), TraceError::Empty);
}

/// 500 rounds of 50 moving obstacles, swept regions included, stay under 5 MB.
#[test]
fn a_long_replay_stays_small() {
    let n = 50;
    let shape: Vec<[f64; 2]> = (0..6)
        .map(|k| {
            let a = k as f64;
            [50.0 + 3.0 * a.cos(), 50.0 + 3.0 * a.sin()]
        })
        .collect();
    let rounds = (0..500)
        .map(|k| {
            let t = k as f64;
            let poses: Vec<[f64; 3]> = (0..n)
                .map(|i| [10.0 + i as f64 + 0.37 * t, 20.0 + 0.71 * t, 0.013 * t])
                .collect();
            TraceRound {
                t,
                robot: [5.0 + 0.18 * t, 50.0 + 0.03 * t],
                predicted_poses: poses.iter().copied().map(Some).collect(),
                obstacles: vec![shape.clone(); n],
                predicted: vec![shape.clone(); n],
                regions: Some(vec![shape.iter().chain(&shape).copied().collect(); n]),
                poses,
                path: vec![[1.0, 2.0], [30.0, 40.0], [95.0, 50.0]],
                executed: vec![
                    [t, 5.0 + 0.18 * t, 50.0],
                    [t + 0.4, 5.5 + 0.18 * t, 50.5],
                    [t + 1.0, 6.0 + 0.18 * t, 50.0],
                ],
                waited: false,
                collisions: vec![],
                absent: vec![],
            }
        })
        .collect();
    let trace = Trace {
        workspace: [[0.0, 0.0], [100.0, 100.0]],
        start: [5.0, 50.0],
        goal: [95.0, 50.0],
        radius: 0.5,
        segments: vec![false; n],
        shapes: vec![shape; n],
        origins: vec![[50.0, 50.0]; n],
        safety: Safety::Swept,
        planner: "ppide".into(),
        predictor: "ar".into(),
        round: 1.0,
        rounds,
        end: [95.0, 50.0],
        end_time: 500.0,
    };
    let html = replay_html("long", &trace).unwrap();
    assert!(html.len() < 5_000_000, "{} bytes", html.len());
}
