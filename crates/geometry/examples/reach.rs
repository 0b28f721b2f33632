//! Exact reach among a wall and a square, a robot's configuration space, and distances.
//!
//! `cargo run -p ppide-geometry --example reach`

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, Workspace, World, dis, inflate};

fn main() {
    let ws = Workspace::new(DVec2::ZERO, DVec2::splat(10.0)).expect("a valid rectangle");
    let wall = Segment::new(DVec2::new(5.0, 2.0), DVec2::new(5.0, 8.0)).expect("two points");
    let square = Polygon::new(vec![
        DVec2::new(1.0, 1.0),
        DVec2::new(2.0, 1.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(1.0, 2.0),
    ])
    .expect("a simple polygon");
    let world = World::new(ws, vec![Obstacle::Segment(wall), Obstacle::Polygon(square)]);

    let p = DVec2::new(3.0, 5.0);
    for (q, what) in [
        (DVec2::new(7.0, 5.0), "through the wall"),
        (
            DVec2::new(5.0, 8.0),
            "to the wall's end (grazing is allowed)",
        ),
        (DVec2::new(3.0, 9.0), "straight up, clear of everything"),
    ] {
        println!(
            "reach({p}, {q}) = {:5}  dis = {:.3} m  {what}",
            world.reach(p, q),
            dis(p, q)
        );
    }
    assert!(!world.reach(p, DVec2::new(7.0, 5.0)));
    assert!(world.reach(p, DVec2::new(5.0, 8.0)));

    // A disc robot of radius 0.5 plans its centre among the obstacles grown by 0.5 m.
    let grown = inflate(&world.obstacles()[0], 0.5);
    let around = World::new(ws, grown);
    let beside = DVec2::new(4.7, 5.0);
    println!(
        "0.3 m from the wall is free for a point ({}), not for a disc of radius 0.5 ({})",
        world.reach(p, beside),
        around.reach(p, beside)
    );
    assert!(world.reach(p, beside) && !around.reach(p, beside));
}
