//! The grid A*'s rasterisation against the geometry, and the planner on small worlds (its
//! optimality against plain Dijkstra is tested inside the crate: src/tests.rs).

use ppide_astar::{Grid, GridAstar};
use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, Workspace, World};
use ppide_search::{PlanError, Planner};

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

#[test]
fn rasterisation_blocks_every_touched_cell() {
    let tri = Polygon::new(vec![v(2.3, 1.1), v(7.9, 2.2), v(4.4, 8.6)]).unwrap();
    let seg = Segment::new(v(0.5, 9.5), v(9.2, 6.1)).unwrap();
    let world = World::new(
        Workspace::new(v(0., 0.), v(10., 10.)).unwrap(),
        vec![Obstacle::Polygon(tri), Obstacle::Segment(seg)],
    );
    let g = Grid::rasterize(&world, 0.5).unwrap();
    // Sample densely: any sample point on or inside an obstacle lies in a blocked cell.
    for k in 0..400 {
        for m in 0..400 {
            let p = v(k as f64 * 0.025 + 0.0125, m as f64 * 0.025 + 0.0125);
            let inside = world.obstacles().iter().any(|o| o.collides(p, p));
            if inside {
                let (i, j) = g.cell_of(p);
                assert!(g.is_blocked(i, j), "{p} inside but cell free");
            }
        }
    }
    for o in world.obstacles() {
        for (a, b) in o.edges() {
            for k in 0..=1000 {
                let p = a.lerp(b, k as f64 / 1000.0);
                let (i, j) = g.cell_of(p);
                assert!(g.is_blocked(i, j), "edge point {p} in a free cell");
            }
        }
    }
}

#[test]
fn astar_plans_round_a_wall_and_reports_no_path() {
    let ws = Workspace::new(v(0., 0.), v(100., 100.)).unwrap();
    let wall = Obstacle::Segment(Segment::new(v(40., 20.), v(40., 60.)).unwrap());
    let world = World::new(ws, vec![wall]);
    let (p, q) = (v(5., 50.), v(95., 50.));
    let plan = GridAstar::default().plan(&world, p, q).unwrap();
    assert_eq!(world.path_defect(&plan.path), None);
    assert!(plan.length() > p.distance(q));
    let smooth = GridAstar {
        shortcut: true,
        ..GridAstar::default()
    }
    .plan(&world, p, q)
    .unwrap();
    assert!(smooth.length() <= plan.length());
    let boxed = World::new(
        ws,
        vec![Obstacle::Polygon(
            Polygon::new(vec![v(80., 40.), v(100., 40.), v(100., 60.), v(80., 60.)]).unwrap(),
        )],
    );
    assert_eq!(
        GridAstar::default()
            .plan(&boxed, p, v(99., 99.))
            .map(|_| ()),
        Ok(())
    );
    let sealed = World::new(
        ws,
        vec![Obstacle::Segment(
            Segment::new(v(80., 0.), v(80., 100.)).unwrap(),
        )],
    );
    assert_eq!(
        GridAstar::default().plan(&sealed, p, q),
        Err(PlanError::NoPath)
    );
}

#[test]
fn start_and_goal_in_the_same_cell() {
    let ws = Workspace::new(v(0., 0.), v(100., 100.)).unwrap();
    let world = World::new(ws, vec![]);
    let plan = GridAstar::default()
        .plan(&world, v(10.1, 10.1), v(10.3, 10.2))
        .unwrap();
    assert_eq!(plan.path, vec![v(10.1, 10.1), v(10.3, 10.2)]);
    let same = GridAstar::default()
        .plan(&world, v(10.1, 10.1), v(10.1, 10.1))
        .unwrap();
    assert_eq!(same.path, vec![v(10.1, 10.1)]);
}
