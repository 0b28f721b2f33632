//! Windows and scores on tiny recordings whose answers are computed by hand.

use ppide_pedestrians::{
    EvalError, Input, MAX_RECORDINGS, MAX_WINDOWS, Method, Observation, Protocol, Recording,
    SOCIAL_GAN, STANDARD, WindowError, evaluate, parse, windows,
};
use ppide_predict::{Framing, PredictorKind, Settings};

/// A recording from (frame, id, x, y) rows.
fn rec(rows: &[(i64, i64, f64, f64)]) -> Recording {
    let text: String = rows
        .iter()
        .map(|(f, id, x, y)| format!("{f}\t{id}\t{x}\t{y}\n"))
        .collect();
    parse(text.as_bytes()).unwrap()
}

/// Frames 100, 110, ..., 290 (20 frames) and:
/// - pedestrian 1 walks along x at 1 m a frame (x = t), then sidesteps to y = 1 for the 12
///   predicted frames;
/// - pedestrian 2 zigzags x = 0, 1, 0, 1, ... while observed, then stands at x = 1;
/// - pedestrian 3 is there for 19 frames only (not scored).
fn tiny() -> Recording {
    let mut rows = Vec::new();
    for t in 0..20i64 {
        let f = 100 + 10 * t;
        rows.push((f, 1, t as f64, if t < 8 { 0.0 } else { 1.0 }));
        let zig = if t < 8 { (t % 2) as f64 } else { 1.0 };
        rows.push((f, 2, zig, 5.0));
        if t > 0 {
            rows.push((f, 3, 50.0, 50.0));
        }
    }
    rec(&rows)
}

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn the_tiny_recording_has_one_scene_of_two_tracks() {
    let w = windows(&[tiny()], &STANDARD).unwrap();
    assert_eq!(w.scenes, 1);
    let ids: Vec<i64> = w.tracks.iter().map(|t| t.id).collect();
    assert_eq!(ids, vec![1, 2]);
    assert!(w.tracks.iter().all(|t| t.first_frame == 100));
    assert_eq!(w.tracks[1].points[7], [1.0, 5.0]);
    assert_eq!(w.tracks[1].points[8], [1.0, 5.0]);
}

#[test]
fn cv_and_linear_scores_equal_the_hand_computed_ones() {
    let w = windows(&[tiny()], &STANDARD).unwrap();
    // cv: pedestrian 1 is predicted on x = t, y = 0: off by 1 m in every frame. Pedestrian 2's
    // last step is +1, so frame k after the last observation is predicted at 1 + k: off by k
    // m. ADE = (1 + mean(1..=12)) / 2 = (1 + 6.5) / 2, FDE = (1 + 12) / 2.
    let cv = evaluate(&Method::new(PredictorKind::Cv), &w.tracks, &STANDARD).unwrap();
    assert_eq!(cv.windows, 2);
    assert!(near(cv.ade, 3.75), "{cv:?}");
    assert!(near(cv.fde, 6.5), "{cv:?}");
    // linear: pedestrian 1 as cv (a straight line). Pedestrian 2: the least-squares line
    // through t = 0..7, x = 0, 1, 0, 1, ... has mean 0.5 at t = 3.5 and slope
    // Σ(t - 3.5)(x - 0.5) / Σ(t - 3.5)² = 2 / 42 = 1/21, so frame 7 + k is predicted at
    // 0.5 + (3.5 + k) / 21, off by |k - 7| / 21 from x = 1: ADE 36 / (21 · 12) = 1/7, FDE 5/21.
    let lin = evaluate(
        &Method::new(PredictorKind::LeastSquares),
        &w.tracks,
        &STANDARD,
    )
    .unwrap();
    assert!(near(lin.ade, (1.0 + 1.0 / 7.0) / 2.0), "{lin:?}");
    assert!(near(lin.fde, (1.0 + 5.0 / 21.0) / 2.0), "{lin:?}");
    // The medians of two windows are their means.
    assert!(near(cv.median_ade, cv.ade) && near(lin.median_fde, lin.fde));
    // last: pedestrian 1 stays at (7, 0): off by sqrt(k² + 1); pedestrian 2 at (1, 5): exact.
    let last = evaluate(&Method::new(PredictorKind::Last), &w.tracks, &STANDARD).unwrap();
    let ade1 = (1..=12).map(|k| ((k * k + 1) as f64).sqrt()).sum::<f64>() / 12.0;
    assert!(near(last.ade, ade1 / 2.0), "{last:?}");
    assert!(near(last.fde, 145f64.sqrt() / 2.0), "{last:?}");
}

#[test]
fn a_shorter_history_and_increments_change_what_the_predictor_sees() {
    let w = windows(&[tiny()], &STANDARD).unwrap();
    // linear on the last 2 frames is cv.
    let m = Method {
        history: Some(2),
        ..Method::new(PredictorKind::LeastSquares)
    };
    let e = evaluate(&m, &w.tracks, &STANDARD).unwrap();
    assert!(near(e.ade, 3.75) && near(e.fde, 6.5), "{e:?}");
    assert_eq!(m.label(), "linear (positions, last 2)");
    // last on increments is cv.
    let m = Method {
        input: Input::Increments,
        ..Method::new(PredictorKind::Last)
    };
    let e = evaluate(&m, &w.tracks, &STANDARD).unwrap();
    assert!(near(e.ade, 3.75) && near(e.fde, 6.5), "{e:?}");
    for history in [0, 9] {
        let m = Method {
            history: Some(history),
            ..Method::new(PredictorKind::Cv)
        };
        assert_eq!(
            evaluate(&m, &w.tracks, &STANDARD),
            Err(EvalError::BadHistory {
                history,
                observed: 8
            })
        );
    }
    // cv needs two frames.
    let m = Method {
        history: Some(1),
        ..Method::new(PredictorKind::Cv)
    };
    assert!(matches!(
        evaluate(&m, &w.tracks, &STANDARD),
        Err(EvalError::Predict {
            id: 1,
            first_frame: 100,
            error: Some(_)
        })
    ));
}

#[test]
fn labels_name_predictor_framing_and_input() {
    let bp = Method {
        settings: Settings {
            framing: Framing::Window,
            window: 3,
            ..Settings::default()
        },
        input: Input::Increments,
        ..Method::new(PredictorKind::Bp)
    };
    assert_eq!(bp.label(), "bp (window 3, increments)");
    assert_eq!(
        Method::new(PredictorKind::Rbf).label(),
        "rbf (time, positions)"
    );
    assert_eq!(
        Method::new(PredictorKind::Ar).label(),
        "ar (order 2, positions)"
    );
    assert_eq!(Method::new(PredictorKind::Cv).label(), "cv (positions)");
    for input in Input::ALL {
        assert_eq!(input.to_string().parse::<Input>(), Ok(input));
    }
    assert!("velocities".parse::<Input>().is_err());
}

#[test]
fn the_same_input_gives_the_same_bits() {
    let w = windows(&[tiny()], &STANDARD).unwrap();
    for kind in PredictorKind::ALL {
        let m = Method::new(kind);
        let a = evaluate(&m, &w.tracks, &STANDARD).unwrap();
        let b = evaluate(&m, &w.tracks, &STANDARD).unwrap();
        assert_eq!(a.ade.to_bits(), b.ade.to_bits(), "{}", kind.name());
        assert_eq!(a.fde.to_bits(), b.fde.to_bits(), "{}", kind.name());
    }
}

#[test]
fn windows_slide_one_frame_at_a_time_and_need_every_frame() {
    let mut rows = Vec::new();
    for t in 0..22i64 {
        rows.push((10 * t, 1, t as f64, 0.0));
        // Pedestrian 2 misses frame 50: never 20 frames in a row before it, 16 after.
        if t != 5 {
            rows.push((10 * t, 2, 0.0, t as f64));
        }
    }
    let w = windows(&[rec(&rows)], &STANDARD).unwrap();
    let got: Vec<(i64, i64)> = w.tracks.iter().map(|t| (t.first_frame, t.id)).collect();
    assert_eq!(got, vec![(0, 1), (10, 1), (20, 1)]);
    assert_eq!(w.scenes, 3);
    // Social GAN's loader drops scenes of a lone pedestrian.
    let w = windows(&[rec(&rows)], &SOCIAL_GAN).unwrap();
    assert_eq!((w.scenes, w.tracks.len()), (0, 0));
    assert_eq!(
        evaluate(&Method::new(PredictorKind::Cv), &w.tracks, &SOCIAL_GAN),
        Err(EvalError::NoWindows)
    );
}

#[test]
fn a_window_never_spans_a_gap_in_the_recording() {
    // Pedestrian 1 in frames 0..=190 and again in 250..=440: nobody is annotated in between,
    // so the sorted frame list has 40 entries, and a window of 20 consecutive entries that
    // straddles the gap is skipped (Social GAN's loader would join the two halves).
    let rows: Vec<_> = (0..20i64)
        .chain(25..45)
        .map(|t| (10 * t, 1, t as f64, 0.0))
        .collect();
    let w = windows(&[rec(&rows)], &STANDARD).unwrap();
    let got: Vec<i64> = w.tracks.iter().map(|t| t.first_frame).collect();
    assert_eq!(got, vec![0, 250]);
}

#[test]
fn tracks_come_in_recording_frame_id_order() {
    let a = tiny();
    let b = rec(&(0..20i64)
        .flat_map(|t| [(t, 9, 0.0, 0.0), (t, 4, 1.0, 1.0)])
        .collect::<Vec<_>>());
    let w = windows(&[b, a], &STANDARD).unwrap();
    let got: Vec<(usize, i64)> = w.tracks.iter().map(|t| (t.recording, t.id)).collect();
    assert_eq!(got, vec![(0, 4), (0, 9), (1, 1), (1, 2)]);
    assert_eq!(w.scenes, 2);
}

#[test]
fn the_window_cap_and_a_bad_protocol_are_errors() {
    // 1000 pedestrians present in n frames give (n - 19) · 1000 tracks: 219 frames are exactly
    // the cap of 200 000, 220 one scene past it.
    assert_eq!(MAX_WINDOWS, 200_000);
    let crowd = |frames: i64| Recording {
        observations: (0..frames)
            .flat_map(|t| {
                (0..1000).map(move |id| Observation {
                    frame: t,
                    id,
                    x: 0.0,
                    y: 0.0,
                })
            })
            .collect(),
    };
    assert_eq!(windows(&[crowd(220)], &STANDARD), Err(WindowError::TooMany));
    assert_eq!(
        windows(&[crowd(219)], &STANDARD).unwrap().tracks.len(),
        200_000
    );
    let seventeen = vec![tiny(); MAX_RECORDINGS + 1];
    assert_eq!(
        windows(&seventeen, &STANDARD),
        Err(WindowError::TooManyRecordings)
    );
    assert_eq!(
        windows(&seventeen[1..], &STANDARD).unwrap().tracks.len(),
        2 * MAX_RECORDINGS
    );
    let bad = Protocol {
        observed: 1,
        ..STANDARD
    };
    assert_eq!(windows(&[tiny()], &bad), Err(WindowError::BadProtocol));
}
