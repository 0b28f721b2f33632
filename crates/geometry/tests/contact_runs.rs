//! Hand-made paths through junctions, the points where obstacles meet (issue #28 item 3). Each
//! test is named after what it pins; most pair a path that crosses a wall with the nearest one
//! that does not.

use ppide_geometry::{DVec2, Defect, Obstacle, Polygon, Segment, Workspace, World};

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
    World::new(Workspace::new(v(0., 0.), v(10., 10.)).unwrap(), obs)
}
fn path(pts: &[(f64, f64)]) -> Vec<DVec2> {
    pts.iter().map(|&(x, y)| v(x, y)).collect()
}
/// The path's defect, which must not depend on the direction it is followed in (as a defect,
/// not its index) nor on the spatial index.
fn defect(w: &World, pts: &[(f64, f64)]) -> Option<Defect> {
    let p = path(pts);
    let mut back = p.clone();
    back.reverse();
    let d = w.path_defect(&p);
    assert_eq!(
        d.is_some(),
        w.path_defect(&back).is_some(),
        "{pts:?} reversed"
    );
    let indexed = World::new_indexed(*w.workspace(), w.obstacles().to_vec());
    assert_eq!(indexed.path_defect(&p), d, "{pts:?} indexed");
    d
}
fn legs_reach(w: &World, pts: &[(f64, f64)]) -> bool {
    path(pts).windows(2).all(|l| w.reach(l[0], l[1]))
}

/// Issue #28's world: the long wall runs from the bottom wall to the left one and two short
/// walls end at (3, 4) on its interior.
fn sealed_corner() -> World {
    world(vec![
        seg((4., 4.), (3., 4.)),
        seg((9., 0.), (0., 6.)),
        seg((3., 4.), (0., 0.)),
    ])
}

#[test]
fn junction_on_a_wall_interior_is_not_crossed() {
    let w = sealed_corner();
    // Straight through (3, 4), where four rays leave.
    assert_eq!(
        defect(&w, &[(1.5, 3.5), (3., 4.), (6.5, 5.)]),
        Some(Defect::Turn(1))
    );
    // Into (3, 4) and back out on the same side: a touch.
    assert_eq!(defect(&w, &[(1.5, 3.5), (3., 4.), (1., 4.5)]), None);
    // Slid along the long wall to the workspace wall and back, to its other side.
    let back = [(1.5, 3.5), (3., 4.), (0., 6.), (3., 4.), (6.5, 5.)];
    assert!(legs_reach(&w, &back));
    assert!(defect(&w, &back).is_some());
    // The same slide, back to the side it started on.
    assert_eq!(
        defect(&w, &[(1.5, 3.5), (3., 4.), (0., 6.), (3., 4.), (1., 4.5)]),
        None
    );
}

#[test]
fn turning_back_at_a_lone_wall_end_may_wind_round_it() {
    let w = world(vec![seg((2., 5.), (6., 5.))]);
    // Along the underside to the free end (6, 5), round it, back along the top.
    let round = [(3., 4.), (4., 5.), (6., 5.), (4., 5.), (3., 6.)];
    assert_eq!(defect(&w, &round), None);
    // And back along the underside.
    assert_eq!(
        defect(&w, &[(3., 4.), (4., 5.), (6., 5.), (4., 5.), (3., 4.)]),
        None
    );
}

#[test]
fn turning_back_at_a_sealed_wall_end_keeps_to_its_side() {
    // The same wall, its end on the workspace wall, or on another wall's interior (a T).
    for w in [
        world(vec![seg((2., 5.), (10., 5.))]),
        world(vec![seg((2., 5.), (6., 5.)), seg((6., 2.), (6., 8.))]),
    ] {
        let end = w.obstacles()[0].vertices()[1];
        let (ex, ey) = (end.x, end.y);
        let across = [(3., 4.), (4., 5.), (ex, ey), (4., 5.), (3., 6.)];
        assert!(legs_reach(&w, &across));
        assert!(defect(&w, &across).is_some(), "{:?}", w.obstacles());
        let same = [(3., 4.), (4., 5.), (ex, ey), (4., 5.), (3., 4.)];
        assert_eq!(defect(&w, &same), None, "{:?}", w.obstacles());
        // Turning back mid-wall never winds round anything.
        let mid = [(3., 4.), (4., 5.), (5., 5.), (4., 5.), (3., 6.)];
        assert!(defect(&w, &mid).is_some());
    }
}

#[test]
fn turning_back_along_a_polygon_edge_stays_outside() {
    // Out along the square's bottom edge and back: the outside is free all along the hairpin
    // (the paper's search builds such paths; the check once refused them).
    let w = world(vec![poly(&[(4., 4.), (6., 4.), (6., 6.), (4., 6.)])]);
    let hairpin = [(3., 3.), (4., 4.), (6., 4.), (5., 4.), (4., 4.), (3., 5.)];
    assert_eq!(defect(&w, &hairpin), None);
    // Turning back at a corner onto the next edge is a turn, not a reversal: into the square.
    assert!(defect(&w, &[(3., 3.), (4., 4.), (6., 4.), (6., 6.), (4., 4.)]).is_some());
}

#[test]
fn a_repeated_vertex_does_not_hide_a_turn() {
    // Two walls joined at (5, 5): the turn through the joint, split by a repeated vertex.
    let w = world(vec![seg((2., 5.), (5., 5.)), seg((5., 5.), (5., 8.))]);
    assert_eq!(
        defect(&w, &[(4., 7.), (5., 5.), (5., 5.), (6., 4.)]),
        Some(Defect::Turn(1))
    );
    assert_eq!(
        defect(&w, &[(4., 7.), (5., 5.), (5., 5.), (5., 5.), (4., 6.)]),
        None
    );
    assert_eq!(defect(&w, &[(6., 4.), (6., 4.), (5., 5.), (6., 7.)]), None);
    assert_eq!(defect(&w, &[(5., 5.), (5., 5.)]), None);
}

#[test]
fn a_repeated_vertex_does_not_cut_a_slide() {
    // One wall, a stem above it at x = 4 and one below at x = 6: sliding from end to end must
    // switch sides, with or without a pause at (5, 5) between the stems.
    let w = world(vec![
        seg((2., 5.), (8., 5.)),
        seg((4., 5.), (4., 8.)),
        seg((6., 5.), (6., 2.)),
    ]);
    assert!(!w.reach(v(1., 5.), v(9., 5.)));
    assert_eq!(
        defect(&w, &[(1., 5.), (5., 5.), (9., 5.)]),
        Some(Defect::Leg(1))
    );
    assert_eq!(
        defect(&w, &[(1., 5.), (5., 5.), (5., 5.), (9., 5.)]),
        Some(Defect::Leg(2))
    );
}

#[test]
fn several_walls_meeting_at_a_point_split_it_into_wedges() {
    // Three walls from (5, 5): up, down-left, down-right.
    let w = world(vec![
        seg((5., 5.), (5., 9.)),
        seg((5., 5.), (1., 3.)),
        seg((9., 3.), (5., 5.)),
    ]);
    assert!(defect(&w, &[(3., 6.), (5., 5.), (7., 6.)]).is_some());
    assert!(defect(&w, &[(3., 6.), (5., 5.), (5., 2.)]).is_some());
    assert_eq!(defect(&w, &[(3., 6.), (5., 5.), (2., 4.)]), None);
    // Sliding in along one wall and out along the next, inside their wedge.
    assert_eq!(defect(&w, &[(5., 8.), (5., 5.), (3., 4.), (2., 5.)]), None);
    assert!(defect(&w, &[(5., 8.), (5., 5.), (3., 4.), (3., 3.)]).is_some());
}

#[test]
fn a_path_vertex_on_a_wall_interior_stays_on_its_side() {
    let w = world(vec![seg((2., 5.), (8., 5.))]);
    assert_eq!(defect(&w, &[(4., 3.), (5., 5.), (6., 3.)]), None);
    assert_eq!(
        defect(&w, &[(4., 3.), (5., 5.), (6., 7.)]),
        Some(Defect::Turn(1))
    );
    // Onto the wall, along it, and off on the other side.
    assert!(defect(&w, &[(4., 3.), (5., 5.), (6., 5.), (7., 7.)]).is_some());
    assert_eq!(defect(&w, &[(4., 3.), (5., 5.), (6., 5.), (7., 3.)]), None);
}

#[test]
fn collinear_overlapping_walls_are_one_wall() {
    // Two overlapping pieces of y = 5, a stem above from the overlap, one below farther on.
    let w = world(vec![
        seg((2., 5.), (6., 5.)),
        seg((4., 5.), (8., 5.)),
        seg((5., 5.), (5., 8.)),
        seg((7., 5.), (7., 2.)),
    ]);
    assert!(!w.reach(v(1., 5.), v(9., 5.)));
    assert!(defect(&w, &[(1., 5.), (5., 5.), (9., 5.)]).is_some());
    assert!(defect(&w, &[(1., 5.), (4.5, 5.), (6.5, 5.), (9., 5.)]).is_some());
    // Across the overlap, not at either piece's end.
    assert!(defect(&w, &[(4.5, 3.), (4.5, 5.), (4.5, 7.)]).is_some());
    assert_eq!(defect(&w, &[(1., 5.), (6.5, 5.), (6.5, 3.)]), None);
    // A polygon edge along a wall: the two are one barrier too.
    let w = world(vec![
        seg((2., 5.), (8., 5.)),
        poly(&[(3., 5.), (6., 5.), (6., 7.), (3., 7.)]),
    ]);
    assert!(defect(&w, &[(4., 3.), (4., 5.), (7., 5.), (7., 6.)]).is_some());
    assert_eq!(defect(&w, &[(4., 3.), (4., 5.), (7., 5.), (7., 4.)]), None);
}

#[test]
fn a_polygon_corner_on_a_wall_interior_seals_it() {
    // A triangle standing on the wall y = 5 at (5, 5).
    let w = world(vec![
        seg((2., 5.), (8., 5.)),
        poly(&[(4., 7.), (5., 5.), (6., 7.)]),
    ]);
    assert!(defect(&w, &[(4., 3.), (5., 5.), (5., 8.)]).is_some());
    assert!(defect(&w, &[(3., 6.), (5., 5.), (7., 6.)]).is_some());
    assert_eq!(defect(&w, &[(4., 3.), (5., 5.), (6., 3.)]), None);
    // Sliding along the top of the wall past the corner: only the underside is free there.
    assert!(w.reach(v(3., 5.), v(7., 5.)));
    assert_eq!(
        defect(&w, &[(3., 6.), (3., 5.), (7., 5.), (7., 6.)]),
        Some(Defect::Leg(1))
    );
    assert_eq!(defect(&w, &[(3., 4.), (3., 5.), (7., 5.), (7., 4.)]), None);
}
