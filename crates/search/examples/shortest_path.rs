//! The paper's search against the exact optimum, and many queries in one prepared world.
//!
//! `cargo run -p ppide-search --example shortest_path`

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, Workspace, World, ratio};
use ppide_search::{PaperSearch, Planner, Visgraph};

fn main() {
    let ws = Workspace::new(DVec2::ZERO, DVec2::splat(100.0)).expect("a valid rectangle");
    let wall = Segment::new(DVec2::new(40.0, 20.0), DVec2::new(40.0, 60.0)).expect("a segment");
    let block = Polygon::new(vec![
        DVec2::new(60.0, 40.0),
        DVec2::new(70.0, 40.0),
        DVec2::new(70.0, 60.0),
        DVec2::new(60.0, 60.0),
    ])
    .expect("a simple polygon");
    let world = World::new(ws, vec![Obstacle::Segment(wall), Obstacle::Polygon(block)]);
    let (p, q) = (DVec2::new(5.0, 50.0), DVec2::new(95.0, 50.0));

    let planners: [&dyn Planner; 3] = [
        &PaperSearch { smooth: false },
        &PaperSearch { smooth: true },
        &Visgraph,
    ];
    let best = Visgraph.plan(&world, p, q).expect("a path exists");
    for planner in planners {
        let plan = planner.plan(&world, p, q).expect("a path exists");
        // Every planner checks the path it returns; the optimum is never longer.
        assert_eq!(world.path_defect(&plan.path), None);
        assert!(plan.length() >= best.length());
        println!(
            "{:<13} length {:8.3} m  R = {:.4}  {} legs",
            planner.name(),
            plan.length(),
            ratio(plan.length(), p, q),
            plan.path.len() - 1
        );
    }

    // One world, many start/goal pairs: prepare once, then query.
    let prepared = Visgraph::prepare(&world);
    for (s, g) in [((5.0, 10.0), (95.0, 90.0)), ((50.0, 95.0), (50.0, 5.0))] {
        let (s, g) = (DVec2::new(s.0, s.1), DVec2::new(g.0, g.1));
        let plan = prepared.query(s, g).expect("a path exists");
        assert_eq!(plan, Visgraph.plan(&world, s, g).expect("a path exists"));
        println!("prepared query {s} -> {g}: {:.3} m", plan.length());
    }
}
