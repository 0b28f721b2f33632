//! Every predictor on one obstacle coordinate: a constant-speed walk and a turn.
//!
//! `cargo run -p ppide-predict --example predict`

use ppide_predict::{PredictorKind, Settings};

fn main() {
    // x of an obstacle sampled once per round: 0.6 m a round, then a sine (a circular motion).
    let straight: Vec<f64> = (0..8).map(|k| 0.3 + 0.6 * k as f64).collect();
    let turning: Vec<f64> = (0..8).map(|k| 10.0 * (0.3 * k as f64).sin()).collect();
    let settings = Settings::default();
    for (name, history, next) in [
        ("straight", &straight, 0.3 + 0.6 * 8.0),
        ("turning", &turning, 10.0 * (0.3 * 8.0f64).sin()),
    ] {
        println!("{name}: the next value is {next:.4}");
        for kind in PredictorKind::ALL {
            let mut predictor = kind.build(&settings);
            let predicted = predictor.predict(history, 3).expect("history long enough");
            println!(
                "  {:<6} {:>9.4} {:>9.4} {:>9.4}  (error {:.2e})",
                kind.name(),
                predicted[0],
                predicted[1],
                predicted[2],
                (predicted[0] - next).abs()
            );
        }
    }
    // AR(2) is exact on a constant-speed walk, and on a sine (x[k+1] = 2 cos(w) x[k] - x[k-1]).
    let mut ar = PredictorKind::Ar.build(&settings);
    assert!((ar.predict(&straight, 1).expect("enough samples")[0] - (0.3 + 4.8)).abs() < 1e-9);
    let sine = ar.predict(&turning, 1).expect("enough samples")[0];
    assert!((sine - 10.0 * 2.4f64.sin()).abs() < 1e-9, "{sine}");
}
