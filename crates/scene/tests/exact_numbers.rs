//! Numbers come back exactly: what serde_json, Python or JavaScript write (the shortest
//! round-trip form, up to 17 digits) parses to the same double, bit for bit.

use ppide_scene::{ObstacleSpec, Scenario, ShapeKind, WorkspaceSpec};
use proptest::prelude::*;

fn any_finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |x| x.is_finite())
}

fn point() -> impl Strategy<Value = [f64; 2]> {
    (any_finite(), any_finite()).prop_map(|(x, y)| [x, y])
}

proptest! {
    #[test]
    fn scenario_json_round_trips_every_finite_double_bit_for_bit(
        start in point(),
        goal in point(),
        vertices in proptest::collection::vec(point(), 2..8),
        round in any_finite(),
    ) {
        let s = Scenario {
            workspace: WorkspaceSpec { min: start, max: goal },
            start,
            goal,
            obstacles: vec![ObstacleSpec { kind: ShapeKind::Polygon, vertices, motion: None, present: None, spin_bound: None }],
            robot: None,
            round: Some(round),
            time_limit: None,
            obstacle_speed_bound: None,
            obstacle_spin_bound: None,
        };
        let back = Scenario::from_json(&s.to_json()).unwrap();
        let bits = |s: &Scenario| -> Vec<u64> {
            let mut out: Vec<u64> = [s.start, s.goal, s.workspace.min, s.workspace.max]
                .iter()
                .flatten()
                .map(|x| x.to_bits())
                .collect();
            out.extend(s.obstacles[0].vertices.iter().flatten().map(|x| x.to_bits()));
            out.push(s.round.unwrap().to_bits());
            out
        };
        prop_assert_eq!(bits(&back), bits(&s));
    }
}
