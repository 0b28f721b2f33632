//! The predictors on recorded pedestrians: ADE and FDE on one ETH/UCY recording.
//!
//! `cargo run -p ppide-pedestrians --example benchmark [RECORDING]` (default: the repository's
//! data/eth-ucy/biwi_hotel.txt, the HOTEL benchmark).

use ppide_pedestrians::{Input, Method, STANDARD, evaluate, parse, windows};
use ppide_predict::PredictorKind;

fn main() {
    let file = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/eth-ucy/biwi_hotel.txt"
        )
        .to_string()
    });
    // The crate does no IO: reading the file is the caller's business.
    let bytes = std::fs::read(&file).unwrap_or_else(|e| panic!("{file}: {e}"));
    let recording = parse(&bytes).unwrap_or_else(|e| panic!("{file}: {e}"));
    let w = windows(&[recording], &STANDARD).expect("the recording has windows");
    println!(
        "{file}: {} tracks (8 frames observed, 12 predicted)",
        w.tracks.len()
    );
    // Constant velocity, standing still, a line through the last 3 positions, and a line
    // through the steps between frames (docs/pedestrians.md has every predictor).
    for (kind, input, history) in [
        (PredictorKind::Cv, Input::Positions, None),
        (PredictorKind::Last, Input::Positions, None),
        (PredictorKind::LeastSquares, Input::Positions, Some(3)),
        (PredictorKind::LeastSquares, Input::Increments, None),
    ] {
        let method = Method {
            input,
            history,
            ..Method::new(kind)
        };
        let e = evaluate(&method, &w.tracks, &STANDARD).expect("every track is long enough");
        println!(
            "  {:<6} on {:<10} (last {} frames) ADE {:.3} m  FDE {:.3} m",
            kind.name(),
            input.name(),
            history.unwrap_or(STANDARD.observed),
            e.ade,
            e.fde
        );
        assert!(e.ade.is_finite() && e.fde.is_finite() && e.windows == w.tracks.len());
    }
}
