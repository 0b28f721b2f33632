//! The default scenario's pictures, shown by README.md.

use ppide_planner::{Forecast, SimConfig, run};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::Scenario;
use ppide_search::{PaperSearch, Planner, Visgraph};

/// docs/images/default-plan.svg, default-strip.svg and default-replay.html.
pub fn default_pictures() -> crate::Files {
    let mut files = Vec::new();
    if let Ok(p) = Scenario::from_json(include_str!("../../crates/cli/src/default_scenario.json"))
        .and_then(|s| s.validate())
    {
        let planners: [&dyn Planner; 3] = [
            &PaperSearch { smooth: false },
            &PaperSearch { smooth: true },
            &Visgraph,
        ];
        let paths: Vec<ppide_viz::PlannedPath> = planners
            .iter()
            .filter_map(|pl| {
                pl.plan(&p.world, p.start, p.goal)
                    .ok()
                    .map(|plan| ppide_viz::PlannedPath {
                        name: pl.name().into(),
                        path: plan.path,
                    })
            })
            .collect();
        let svg = ppide_viz::plan_svg(
            "default scenario: the paper's search and the exact optimum",
            &p.world,
            p.start,
            p.goal,
            &paths,
        );
        files.push(("docs/images/default-plan.svg".to_string(), svg));
    }
    if let Ok(p) = Scenario::from_json(include_str!("../../crates/cli/src/default_dynamic.json"))
        .and_then(|s| s.validate_dynamic())
    {
        let cfg = SimConfig::ppide(Forecast::Predictor(PredictorKind::Bp, Settings::default()));
        if let (report, Some(trace)) = run(&p, &cfg, true) {
            if let Ok(svg) = ppide_viz::strip_svg("default dynamic scenario", &trace) {
                files.push(("docs/images/default-strip.svg".to_string(), svg));
            }
            if let Ok(html) =
                ppide_viz::replay_html("default dynamic scenario", &trace, Some(&report))
            {
                files.push(("docs/images/default-replay.html".to_string(), html));
            }
        }
    }
    files
}
