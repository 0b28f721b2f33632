//! A recording becomes a scenario that validates, round-trips through JSON, and keeps every
//! pedestrian only while it was recorded.

use ppide_pedestrians::{ImportError, ImportOptions, import, parse};
use ppide_scene::{MotionSpec, Scenario};

/// Two pedestrians: one crossing for 8 frames from frame 0, one from frame 40 for 4 frames.
const EXCERPT: &str = "0\t1\t2.0\t3.0\n10\t1\t2.5\t3.0\n20\t1\t3.0\t3.1\n30\t1\t3.5\t3.2\n\
40\t1\t4.0\t3.3\n40\t2\t9.0\t8.0\n50\t1\t4.5\t3.4\n50\t2\t8.6\t7.6\n60\t1\t5.0\t3.5\n\
60\t2\t8.2\t7.2\n70\t1\t5.5\t3.6\n70\t2\t7.8\t6.8\n";

#[test]
fn an_excerpt_imports_validates_and_round_trips() {
    let rec = parse(EXCERPT.as_bytes()).unwrap();
    let s = import(&rec, &ImportOptions::default()).unwrap();
    let p = s.validate_dynamic().unwrap();
    assert_eq!(p.obstacles.len(), 2);
    // Frames are 0.4 s apart: pedestrian 1 from 0 to 2.8 s, pedestrian 2 from 1.6 to 2.8 s.
    assert_eq!(s.obstacles[0].present, Some([0.0, 2.8000000000000003]));
    assert_eq!(p.obstacles[1].presence(), Some((1.6, 2.8000000000000003)));
    assert!(!p.obstacles[1].present_at(1.0));
    let Some(MotionSpec::Trajectory(t)) = &s.obstacles[0].motion else {
        panic!("a trajectory")
    };
    assert_eq!(t.samples.len(), 8);
    // The pose follows the samples: at 0.2 s, halfway between the first two.
    let at = p.obstacles[0].pose(0.2).position;
    assert!(
        (at.x - 2.25).abs() < 1e-12 && (at.y - 3.0).abs() < 1e-12,
        "{at}"
    );
    // The 12-gon covers the disc of radius 0.3 about the first sample.
    let base = p.obstacles[0].base();
    for k in 0..360 {
        let a = (k as f64).to_radians();
        let x = ppide_geometry::DVec2::new(2.0 + 0.3 * a.cos(), 3.0 + 0.3 * a.sin());
        assert!(base.signed_distance(x) <= 0.0, "{x} is not covered");
    }
    // The workspace holds every position with room; the robot crosses it.
    assert!(s.workspace.min[0] < 2.0 - 0.3 && s.workspace.max[0] > 9.0 + 0.3);
    assert!(s.start[0] < s.goal[0]);
    let back = Scenario::from_json(&s.to_json()).unwrap();
    assert_eq!(back, s);
}

#[test]
fn a_time_window_keeps_what_falls_in_it() {
    let rec = parse(EXCERPT.as_bytes()).unwrap();
    let opts = ImportOptions {
        from: Some(1.6),
        to: Some(2.0),
        ..ImportOptions::default()
    };
    let s = import(&rec, &opts).unwrap();
    assert_eq!(s.obstacles.len(), 2);
    assert_eq!(s.obstacles[1].present, Some([0.0, 0.3999999999999999]));
    let empty = ImportOptions {
        from: Some(100.0),
        ..ImportOptions::default()
    };
    assert_eq!(import(&rec, &empty), Err(ImportError::Empty));
}
