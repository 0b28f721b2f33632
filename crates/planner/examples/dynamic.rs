//! PPIDE among moving obstacles, then the same loop with another static planner.
//!
//! `cargo run -p ppide-planner --example dynamic`

use ppide_planner::{Forecast, SimConfig, run};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::Scenario;
use ppide_search::Visgraph;
use std::sync::Arc;

/// A wall sliding up and a square crossing the robot's way, for a disc robot of radius 0.5 m.
const SCENE: &str = r#"{
  "workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
  "robot": {"radius": 0.5, "speed": 3},
  "obstacles": [
    {"kind": "segment", "vertices": [[40, 30], [40, 60]], "motion": {"type": "linear", "velocity": [0, 0.8]}},
    {"kind": "polygon", "vertices": [[60, 20], [66, 20], [66, 26], [60, 26]],
     "motion": {"type": "linear", "velocity": [0, 1.5]}}
  ]
}"#;

fn main() {
    let problem = Scenario::from_json(SCENE)
        .and_then(|s| s.validate_dynamic())
        .expect("a valid dynamic scenario");
    let ar = Forecast::Predictor(PredictorKind::Ar, Settings::default());
    let configs = [
        (
            "PPIDE (the paper's search), AR prediction",
            SimConfig::ppide(ar),
        ),
        (
            "PPIDE, exact prediction (oracle)",
            SimConfig::ppide(Forecast::Oracle),
        ),
        (
            "the exact optimum every round, AR",
            SimConfig::with_planner(Arc::new(Visgraph), "visgraph", ar),
        ),
    ];
    for (name, config) in configs {
        let (report, trace) = run(&problem, &config, true);
        let trace = trace.expect("asked for");
        println!(
            "{name}: reached {}, {} rounds, {:.1} s, R = {}, {} collisions, min clearance {} m",
            report.result.reached,
            report.result.rounds,
            report.result.travel_time,
            ppide_sim::bench::shown(report.result.ratio, 4),
            report.result.collisions,
            ppide_sim::bench::shown(report.result.min_clearance, 2)
        );
        assert_eq!(trace.rounds.len(), report.result.rounds);
        assert!(report.result.reached, "{name}: the goal is reachable");
    }
}
