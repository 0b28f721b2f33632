//! The pictures parse as XML, hold what they should, and stay small.

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, Workspace, World};
use ppide_planner::{Forecast, Safety, SimConfig, run};
use ppide_scene::Scenario;
use ppide_search::{PaperSearch, Planner, Visgraph};
use ppide_sim::{RunSetup, Trace, TraceRound};
use ppide_viz::{
    DiscRobot, PlannedPath, TraceError, TraceScenario, check_trace, disc_plan_svg, outcome_text,
    plan_svg, replay_html, strip_svg,
};

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn small_world() -> World {
    World::new(
        Workspace::new(v(0., 0.), v(20., 10.)).unwrap(),
        vec![
            Obstacle::Segment(Segment::new(v(6., 1.), v(6., 7.)).unwrap()),
            Obstacle::Polygon(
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

fn default_run(safety: Safety) -> (ppide_sim::RunReport, Trace) {
    default_run_in(include_str!("../../cli/src/default_dynamic.json"), safety)
}

fn default_run_in(json: &str, safety: Safety) -> (ppide_sim::RunReport, Trace) {
    let s = Scenario::from_json(json).unwrap();
    let p = s.validate_dynamic().unwrap();
    let cfg = SimConfig::ppide(Forecast::Predictor(
        ppide_predict::PredictorKind::Ar,
        Default::default(),
    ))
    .safety(safety);
    let (report, trace) = run(&p, &cfg, true);
    (report, trace.unwrap())
}

fn default_trace(safety: Safety) -> Trace {
    default_run(safety).1
}

#[test]
fn a_disc_robots_plan_shows_the_grown_obstacles_and_its_disc_at_start_and_goal() {
    let w = small_world();
    let grown = World::new(
        *w.workspace(),
        ppide_geometry::inflate_all(w.obstacles(), 0.5),
    );
    let (p, q) = (v(1., 5.), v(19., 5.));
    let path = Visgraph.plan(&grown, p, q).unwrap().path;
    let robot = DiscRobot {
        radius: 0.5,
        grown: &grown,
    };
    let paths = [PlannedPath {
        name: "visgraph".into(),
        path,
    }];
    let svg = disc_plan_svg("disc", &w, robot, p, q, &paths);
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    assert_eq!(count(&doc, "grown"), 2);
    assert_eq!(count(&doc, "obstacle"), 2);
    let discs: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("robot-disc"))
        .collect();
    assert_eq!(discs.len(), 2, "at the start and the goal");
    // 640 px for 20 m: a 0.5 m radius is 16 px.
    assert_eq!(discs[0].attribute("r"), Some("16.00"));
    assert!(svg.contains("robot: a disc of radius 0.5 m"));
    // The grown obstacles are drawn under the originals.
    assert!(svg.find("class=\"grown\"").unwrap() < svg.find("class=\"obstacle").unwrap());
    // A point robot's picture has neither.
    let point = plan_svg("point", &w, p, q, &paths);
    assert!(!point.contains("grown") && !point.contains("robot-disc"));
}

#[test]
fn the_replay_names_robot_start_and_goal_and_holds_the_outcome() {
    let (report, trace) = default_run(Safety::Timed);
    let html = replay_html("default", &trace, Some(&report)).unwrap();
    let key = &html[html.find("class=\"key\"").unwrap()..];
    let key = &key[..key.find("</div>").unwrap()];
    for needle in [
        "● robot (a point)",
        "● start",
        "■ goal",
        "obstacle",
        "predicted",
    ] {
        assert!(key.contains(needle), "{needle}: {key}");
    }
    let outcome = outcome_text(&trace, Some(&report));
    assert!(html.contains(&serde_json::to_string(&outcome).unwrap()));
    assert!(html.contains("id=\"outcome\""));
    assert!(html.contains("1× = real time"));
    assert!(report.result.reached, "the default run arrives");
    assert_eq!(
        outcome,
        format!(
            "Outcome: reached the goal at t = {:.1} s; {} collision{}; minimum clearance {:.2} m; R = {:.4} ({:.1} m travelled).",
            report.result.travel_time,
            report.result.collisions,
            if report.result.collisions == 1 {
                ""
            } else {
                "s"
            },
            report.result.min_clearance.unwrap(),
            report.result.ratio.unwrap(),
            report.result.length
        )
    );
    // From the trace alone: the same arrival, time and collisions; the clearance is not there.
    let bare = outcome_text(&trace, None);
    assert!(
        bare.starts_with(&format!(
            "Outcome: reached the goal at t = {:.1} s; {} collision",
            report.result.travel_time, report.result.collisions
        )),
        "{bare}"
    );
    assert!(
        bare.contains("minimum clearance is in the run's report"),
        "{bare}"
    );
    // The executed motion's sample times are in the data, for the smooth playback.
    assert!(html.contains("\"xt\":["));
}

#[test]
fn a_run_that_does_not_arrive_says_so_at_the_end() {
    let (_, mut trace) = default_run(Safety::Timed);
    trace.end = [50.0, 50.0];
    let text = outcome_text(&trace, None);
    assert!(
        text.starts_with("Outcome: did not reach the goal (stopped at t = "),
        "{text}"
    );
    assert!(text.contains("at (50.00, 50.00))"), "{text}");
}

#[test]
fn strip_and_replay_hold_the_run() {
    let trace = default_trace(Safety::Swept);
    let strip = strip_svg("default", &trace).unwrap();
    let doc = roxmltree::Document::parse(&strip).expect("well-formed XML");
    assert_eq!(count(&doc, "state"), 4);
    let html = replay_html("default", &trace, None).unwrap();
    assert!(html.starts_with("<!doctype html>"));
    for needle in [
        "id=\"play\"",
        "id=\"scrub\"",
        "id=\"speed\"",
        "id=\"robot\"",
        "id=\"regions\"",
        "id=\"outcome\"",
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
    let snapshot = replay_html("default", &default_trace(Safety::Snapshot), None).unwrap();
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
    let e = replay_html("x", &trace, None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "trace: rounds[3].poses has 7 entries, expected 8"
    );
    trace.rounds.clear();
    assert_eq!(strip_svg("x", &trace).unwrap_err(), TraceError::Empty);
}

#[test]
fn a_receding_replay_draws_the_planned_trajectory_and_the_sets_and_refuses_bad_sets() {
    let mut trace = default_trace(Safety::Receding);
    let html = replay_html("x", &trace, None).unwrap();
    assert!(html.contains("trajectory planned in space-time"));
    assert!(html.contains(r#"id="planned""#) && html.contains(r#"id="sets""#));
    let k = trace
        .rounds
        .iter()
        .position(|r| !r.planned.is_empty())
        .expect("a round planned in space-time");
    assert!(html.contains("\"pl\":["));
    trace.rounds[k].sets[0] = vec![[1.0, 2.0, -0.5]];
    assert_eq!(
        check_trace(&trace, None).unwrap_err().to_string(),
        format!("trace: rounds[{k}].sets has a negative or undefined radius")
    );
    trace.rounds[k].sets.pop();
    assert!(check_trace(&trace, None).is_err());
    trace.rounds[k].sets.clear();
    trace.rounds[k].planned[0][1] = f64::NAN;
    assert!(check_trace(&trace, None).is_err());
}

#[test]
fn a_guarded_replay_draws_the_reachable_sets_and_refuses_bad_ones() {
    let receding = replay_html("x", &default_trace(Safety::Receding), None).unwrap();
    assert!(!receding.contains("\"rs\":") && !receding.contains("▩ reachable sets"));
    // The default scene with a declared bound (it declares none: guarded would be receding).
    let mut scene: serde_json::Value =
        serde_json::from_str(include_str!("../../cli/src/default_dynamic.json")).unwrap();
    scene["obstacle_speed_bound"] = 2.0.into();
    let (_, mut trace) = default_run_in(&scene.to_string(), Safety::Guarded);
    let html = replay_html("x", &trace, None).unwrap();
    assert!(
        html.contains("reachable sets at the round's end") && html.contains(r#"id="reachable""#)
    );
    assert!(html.contains("\"rs\":[{\"o\":"));
    let k = trace
        .rounds
        .iter()
        .position(|r| !r.reachable.is_empty())
        .expect("a round with reachable sets");
    trace.rounds[k].reachable[0].grow = -1.0;
    assert_eq!(
        check_trace(&trace, None).unwrap_err().to_string(),
        format!("trace: rounds[{k}].reachable[0] has a negative or undefined growth or turn")
    );
    trace.rounds[k].reachable[0].grow = 1.0;
    trace.rounds[k].reachable[0].obstacle = trace.shapes.len();
    assert!(check_trace(&trace, None).is_err());
    trace.rounds[k].reachable[0].obstacle = 0;
    trace.rounds[k].reachable[0].centre[1] = f64::INFINITY;
    assert!(check_trace(&trace, None).is_err());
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
                planned: Vec::new(),
                sets: Vec::new(),
                reachable: Vec::new(),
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
        setup: RunSetup {
            planner: "ppide".into(),
            predictor: Some("ar".into()),
            safety: Some(Safety::Swept),
            radius: 0.5,
            margin: 0.0,
            sensor_noise: Some(0.0),
        },
        segments: vec![false; n],
        shapes: vec![shape; n],
        origins: vec![[50.0, 50.0]; n],
        round: 1.0,
        rounds,
        end: [95.0, 50.0],
        end_time: 500.0,
    };
    let html = replay_html("long", &trace, None).unwrap();
    assert!(html.len() < 5_000_000, "{} bytes", html.len());
}
