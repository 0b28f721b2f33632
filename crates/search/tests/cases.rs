//! Hand-made scenes, each named after what it pins. Every planner must return a valid path
//! (every vertex free, every leg reachable, every turn inside one free wedge); the optimum's
//! length is checked against a value computed by hand.

use ppide_geometry::{DVec2, Obstacle, Polygon, Segment, Workspace, World};
use ppide_search::{PaperSearch, Plan, PlanError, Planner, Visgraph};

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}
fn seg(a: (f64, f64), b: (f64, f64)) -> Obstacle {
    Obstacle::Segment(Segment::new(v(a.0, a.1), v(b.0, b.1)).unwrap())
}
fn poly(pts: &[(f64, f64)]) -> Obstacle {
    Obstacle::Polygon(Polygon::new(pts.iter().map(|&(x, y)| v(x, y)).collect()).unwrap())
}
fn world(obs: Vec<Obstacle>) -> World {
    World::new(Workspace::new(v(0., 0.), v(100., 100.)).unwrap(), obs)
}

fn planners() -> Vec<Box<dyn Planner>> {
    vec![
        Box::new(Visgraph),
        Box::new(PaperSearch { smooth: false }),
        Box::new(PaperSearch { smooth: true }),
    ]
}

/// Plans with every planner, checks validity and optimality; returns the optimum's plan.
fn check_all(w: &World, p: DVec2, q: DVec2) -> Plan {
    let best = Visgraph.plan(w, p, q).expect("optimum finds a path");
    // The optimum before the performance work, on the unindexed world: the same length.
    let old = World::new_unindexed(*w.workspace(), w.obstacles().to_vec());
    let reference = ppide_search::reference::shortest_path(&old, p, q).expect("old optimum");
    close(best.length(), ppide_geometry::path_length(&reference));
    assert_eq!(Visgraph::prepare(w).query(p, q).as_ref(), Ok(&best));
    for planner in planners() {
        let plan = planner
            .plan(w, p, q)
            .unwrap_or_else(|e| panic!("{}: {e}", planner.name()));
        assert_eq!(plan.path.first(), Some(&p), "{}", planner.name());
        assert_eq!(plan.path.last(), Some(&q), "{}", planner.name());
        assert_eq!(
            w.path_defect(&plan.path),
            None,
            "{}: {:?}",
            planner.name(),
            plan.path
        );
        assert!(
            plan.length() >= best.length() - 1e-9,
            "{} shorter than the optimum",
            planner.name()
        );
        assert!(plan.length() >= p.distance(q) - 1e-9);
    }
    best
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-9, "{a} != {b}");
}

#[test]
fn single_wall_goes_round_the_nearer_end() {
    let w = world(vec![seg((40., 20.), (40., 60.))]);
    let (p, q) = (v(5., 50.), v(95., 50.));
    let best = check_all(&w, p, q);
    assert_eq!(best.path, vec![p, v(40., 60.), q]);
    let paper = PaperSearch::default().plan(&w, p, q).unwrap();
    assert_eq!(paper.path, best.path);
    assert_eq!((paper.repairs, paper.fallback), (0, false));
}

#[test]
fn paper_fig1_like_scene_of_mixed_obstacles() {
    let w = world(vec![
        seg((20., 30.), (25., 70.)),
        poly(&[(35., 40.), (50., 35.), (55., 55.), (45., 65.), (38., 58.)]),
        seg((65., 45.), (70., 80.)),
        poly(&[(75., 20.), (90., 30.), (80., 55.)]),
    ]);
    check_all(&w, v(5., 50.), v(95., 45.));
}

#[test]
fn u_shaped_trap_is_left_by_its_mouth() {
    // A U opening to the left around the start; the goal lies behind its base.
    let w = world(vec![poly(&[
        (30., 20.),
        (60., 20.),
        (60., 80.),
        (30., 80.),
        (30., 70.),
        (50., 70.),
        (50., 30.),
        (30., 30.),
    ])]);
    let (p, q) = (v(40., 50.), v(90., 50.));
    let best = check_all(&w, p, q);
    // Out of the mouth over the upper arm: (30, 70), (30, 80), (60, 80).
    let expect = p.distance(v(30., 70.)) + 10.0 + 30.0 + v(60., 80.).distance(q);
    close(best.length(), expect);
}

#[test]
fn path_must_graze_a_vertex() {
    // Two triangles whose tips leave exactly one gap point free of interior.
    let w = world(vec![
        poly(&[(40., 0.), (60., 0.), (50., 50.)]),
        poly(&[(40., 100.), (60., 100.), (50., 50.)]),
    ]);
    // The tips touch at (50, 50): a single barrier, so the gap is closed.
    assert!(matches!(
        Visgraph.plan(&w, v(10., 50.), v(90., 50.)),
        Err(PlanError::NoPath)
    ));
    // Open the gap to a single graze: the upper triangle's tip moves to (50, 60).
    let w = world(vec![
        poly(&[(40., 0.), (60., 0.), (50., 50.)]),
        poly(&[(40., 100.), (60., 100.), (50., 60.)]),
    ]);
    // Straight along y = 50 grazes the lower tip: allowed, no bend needed.
    let (p, q) = (v(10., 50.), v(90., 50.));
    assert_eq!(check_all(&w, p, q).path, vec![p, q]);
    // From lower down the shortest path bends exactly at that tip.
    let (p, q) = (v(10., 40.), v(90., 40.));
    assert_eq!(check_all(&w, p, q).path, vec![p, v(50., 50.), q]);
}

#[test]
fn collinear_edges_are_slid_along() {
    // Two squares with collinear top edges; the straight line along them is free.
    let w = world(vec![
        poly(&[(20., 30.), (40., 30.), (40., 50.), (20., 50.)]),
        poly(&[(60., 30.), (80., 30.), (80., 50.), (70., 50.), (60., 50.)]),
    ]);
    let (p, q) = (v(10., 50.), v(90., 50.));
    let best = check_all(&w, p, q);
    assert_eq!(best.path, vec![p, q]);
    let (p, q) = (v(10., 40.), v(90., 40.));
    let best = check_all(&w, p, q);
    assert!(best.path.len() > 2);
}

#[test]
fn polygon_diagonal_is_not_a_shortcut() {
    let w = world(vec![poly(&[
        (40., 40.),
        (60., 40.),
        (60., 60.),
        (40., 60.),
    ])]);
    let (p, q) = (v(40., 40.), v(60., 60.));
    let best = check_all(&w, p, q);
    close(best.length(), 40.0);
}

#[test]
fn overlapping_obstacles_form_one_block() {
    let w = world(vec![
        poly(&[(30., 30.), (55., 30.), (55., 55.), (30., 55.)]),
        poly(&[(45., 45.), (70., 45.), (70., 70.), (45., 70.)]),
        seg((50., 20.), (50., 80.)),
    ]);
    let (p, q) = (v(10., 60.), v(90., 40.));
    check_all(&w, p, q);
}

#[test]
fn start_on_an_obstacle_boundary() {
    let w = world(vec![poly(&[
        (40., 40.),
        (60., 40.),
        (60., 60.),
        (40., 60.),
    ])]);
    let (p, q) = (v(40., 50.), v(90., 50.));
    let best = check_all(&w, p, q);
    // Up the edge it stands on, along the top, then straight to the goal.
    close(best.length(), 10.0 + 20.0 + 30.0_f64.hypot(10.0));
}

#[test]
fn goal_enclosed_by_obstacles_has_no_path() {
    // A box of four walls joined end to end around the goal.
    let w = world(vec![
        seg((40., 40.), (60., 40.)),
        seg((60., 40.), (60., 60.)),
        seg((60., 60.), (40., 60.)),
        seg((40., 60.), (40., 40.)),
    ]);
    for planner in planners() {
        assert_eq!(
            planner.plan(&w, v(10., 10.), v(50., 50.)),
            Err(PlanError::NoPath),
            "{}",
            planner.name()
        );
    }
}

#[test]
fn goal_inside_an_obstacle_is_a_typed_error() {
    let w = world(vec![poly(&[
        (40., 40.),
        (60., 40.),
        (60., 60.),
        (40., 60.),
    ])]);
    assert_eq!(
        Visgraph.plan(&w, v(10., 10.), v(50., 50.)),
        Err(PlanError::BlockedEndpoint(ppide_search::Endpoint::Goal))
    );
}

#[test]
fn wall_sealed_to_the_workspace_edge_forces_the_other_way() {
    let w = world(vec![seg((50., 0.), (50., 70.))]);
    let (p, q) = (v(10., 5.), v(90., 5.));
    let best = check_all(&w, p, q);
    assert_eq!(best.path, vec![p, v(50., 70.), q]);
}

#[test]
fn shortcut_cannot_join_slides_on_opposite_sides() {
    // Issue #8: the path slides along the walls (6,1)-(1,4) and (8,4)-(6,1). Dropping (8,4)
    // keeps every leg reachable and the turns at the new leg's ends free, but the new leg
    // arrives at (6,1) on the other side of the slide that continues to (1,4), so the path
    // would pass through the walls' joint there. The whole path must be re-checked.
    let w = World::new(
        Workspace::new(v(0., 0.), v(10., 10.)).unwrap(),
        vec![
            seg((6., 1.), (1., 4.)),
            seg((8., 4.), (6., 1.)),
            seg((1., 4.), (7., 8.)),
        ],
    );
    let path = vec![v(8., 5.5), v(8., 4.), v(6., 1.), v(1., 4.), v(1., 9.5)];
    assert_eq!(w.path_defect(&path), None);
    let smoothed = ppide_search::shortcut(&w, path.clone());
    assert_eq!(w.path_defect(&smoothed), None, "{smoothed:?}");
    // The naive removal the old pass accepted is indeed invalid.
    let naive = vec![v(8., 5.5), v(6., 1.), v(1., 4.), v(1., 9.5)];
    assert!(w.reach(naive[0], naive[1]));
    assert!(w.path_defect(&naive).is_some());
    check_all(&w, v(8., 5.5), v(1., 9.5));
}

#[test]
fn junction_on_a_wall_interior_is_not_crossed() {
    // Issue #28 item 3 (proptest, 100,000 cases): the long wall (9,0)-(0,6) runs from the
    // bottom wall to the left one and seals the start's corner; two short walls end at (3,4)
    // on its interior. Both paths the paper's search returned crossed the long wall at (3,4):
    // one slid along it to the workspace wall and came back on its other side, the other
    // turned through (3,4) with the turn hidden behind a repeated vertex.
    let w = World::new(
        Workspace::new(v(0., 0.), v(10., 10.)).unwrap(),
        vec![
            seg((4., 4.), (3., 4.)),
            seg((9., 0.), (0., 6.)),
            seg((3., 4.), (0., 0.)),
        ],
    );
    let (p, q) = (v(1.5, 3.5), v(6.5, 5.));
    let slide_back = [p, v(3., 4.), v(0., 6.), v(3., 4.), q];
    assert!(slide_back.windows(2).all(|l| w.reach(l[0], l[1])));
    assert!(w.path_defect(&slide_back).is_some());
    let repeated = [p, v(3., 4.), v(3., 4.), q];
    assert!(w.path_defect(&repeated).is_some());
    assert_eq!(Visgraph.plan(&w, p, q), Err(PlanError::NoPath));
    for smooth in [false, true] {
        assert_eq!(
            PaperSearch { smooth }.plan(&w, p, q),
            Err(PlanError::NoPath),
            "smooth: {smooth}"
        );
    }
}
