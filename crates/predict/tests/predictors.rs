//! The predictors against the paper's three motions and against their own definitions.

use ppide_predict::{
    Ar, Bp, Framing, PredictError, Predictor, PredictorKind, Rbf, SPREAD, Settings,
};

fn x1() -> Vec<f64> {
    (1..=11).map(|t| 0.3 + 0.6 * (t - 1) as f64).collect()
}
fn x2() -> Vec<f64> {
    (1..=11).map(|t| -0.1 * (t * t) as f64).collect()
}
fn circle(f: fn(f64) -> f64) -> Vec<f64> {
    (1..=11)
        .map(|t| f(std::f64::consts::PI / 5.0 * (t - 1) as f64))
        .collect()
}

#[test]
fn newrbe_reproduces_its_training_targets() {
    for framing in [Framing::Window, Framing::Time] {
        for series in [x1(), x2(), circle(f64::cos)] {
            let rbf = Rbf::new(framing, 2, SPREAD);
            let (outs, targets) = rbf.training_outputs(&series[..8]).unwrap();
            for (o, t) in outs.iter().zip(&targets) {
                assert!((o - t).abs() < 1e-9, "{framing:?}: {o} vs {t}");
            }
        }
    }
}

#[test]
fn ar_predicts_the_three_paper_motions_exactly_from_round_6() {
    for series in [x1(), x2(), circle(f64::cos), circle(f64::sin)] {
        for round in 6..=11 {
            let got = Ar::new(2).predict(&series[..round - 1], 1).unwrap()[0];
            assert!(
                (got - series[round - 1]).abs() < 1e-9,
                "round {round}: {got}"
            );
        }
    }
}

#[test]
fn ar_multi_step_rolls_forward() {
    let s = circle(f64::sin);
    let got = Ar::new(2).predict(&s[..5], 6).unwrap();
    for (k, g) in got.iter().enumerate() {
        assert!((g - s[5 + k]).abs() < 1e-9);
    }
}

/// A network that predicts worse than "the obstacle stands still" is broken: on X1 standing
/// still errs by one step, 0.6, every round. Averaged over ten seeds and rounds 6-11, the BP
/// network must beat that (measured: about 0.42 with the default settings).
#[test]
fn bp_beats_standing_still_on_uniform_motion() {
    let s = x1();
    let mut total = 0.0;
    for seed in 1..=10 {
        let settings = Settings {
            seed,
            ..Settings::default()
        };
        for round in 6..=11 {
            let got = PredictorKind::Bp
                .build(&settings)
                .predict(&s[..round - 1], 1)
                .unwrap()[0];
            total += (got - s[round - 1]).abs();
        }
    }
    let mean = total / 60.0;
    assert!(mean < 0.6, "mean |X1 - X1*| = {mean}");
}

#[test]
fn bp_is_deterministic_for_a_seed() {
    let s = x2();
    let a = Bp::new(Framing::Time, 2, 9).predict(&s[..7], 3).unwrap();
    let b = Bp::new(Framing::Time, 2, 9).predict(&s[..7], 3).unwrap();
    assert_eq!(a, b);
    let c = Bp::new(Framing::Time, 2, 10).predict(&s[..7], 3).unwrap();
    assert_ne!(a, c);
}

#[test]
fn bp_on_a_constant_series_stays_put() {
    let got = Bp::new(Framing::Window, 2, 1)
        .predict(&[2.5; 6], 2)
        .unwrap();
    assert!(got.iter().all(|v| (v - 2.5).abs() < 1e-9), "{got:?}");
}

#[test]
fn bad_histories_are_typed_errors() {
    for kind in PredictorKind::ALL {
        let mut p = kind.build(&Settings::default());
        assert!(
            matches!(p.predict(&[], 1), Err(PredictError::TooShort { .. })),
            "{}",
            kind.name()
        );
        assert_eq!(
            p.predict(&[1.0, f64::NAN, 2.0, 3.0], 1),
            Err(PredictError::NonFinite { index: 1 })
        );
        assert_eq!(
            p.predict(&[1.0, f64::INFINITY, 2.0, 3.0], 1),
            Err(PredictError::NonFinite { index: 1 })
        );
    }
    for kind in [
        PredictorKind::Bp,
        PredictorKind::Rbf,
        PredictorKind::Ar,
        PredictorKind::Cv,
        PredictorKind::LeastSquares,
    ] {
        assert!(matches!(
            kind.build(&Settings::default()).predict(&[1.0], 1),
            Err(PredictError::TooShort { .. })
        ));
    }
    let window = Settings {
        framing: Framing::Window,
        window: 6,
        ..Settings::default()
    };
    for kind in [PredictorKind::Bp, PredictorKind::Rbf] {
        assert_eq!(
            kind.build(&window).predict(&[1.0, 2.0, 3.0], 1),
            Err(PredictError::TooShort { needed: 7, got: 3 })
        );
    }
    assert!(matches!(
        Ar::new(0).predict(&[1.0, 2.0], 1),
        Err(PredictError::BadParameter(_))
    ));
}

#[test]
fn every_kind_is_found_by_its_name_and_builds_a_predictor_of_that_name() {
    for kind in PredictorKind::ALL {
        assert_eq!(kind.to_string().parse::<PredictorKind>(), Ok(kind));
        assert_eq!(kind.build(&Settings::default()).name(), kind.name());
    }
    assert_eq!(
        "linear".parse::<PredictorKind>(),
        Ok(PredictorKind::LeastSquares)
    );
    assert_eq!(
        "lstm".parse::<PredictorKind>().unwrap_err().to_string(),
        "unknown predictor `lstm`; one of bp, rbf, ar, cv, ca, last, linear"
    );
    for framing in Framing::ALL {
        assert_eq!(framing.to_string().parse::<Framing>(), Ok(framing));
    }
    assert!("windowed".parse::<Framing>().is_err());
}

#[test]
fn linear_predicts_uniform_motion_exactly_and_lags_on_acceleration() {
    let mut lin = PredictorKind::LeastSquares.build(&Settings::default());
    let p = lin.predict(&x1()[..8], 3).unwrap();
    for (k, v) in p.iter().enumerate() {
        assert!((v - x1()[8 + k]).abs() < 1e-12);
    }
    // On X2 = -0.1 t² the line through rounds 1..8 has mean -2.55 (at t = 4.5) and slope
    // -0.1 (Σt³ - 4.5 Σt²) / Σ(t - 4.5)² = -0.1 · 378 / 42 = -0.9, so round 9 is predicted as
    // -2.55 - 0.9 · 4.5 = -6.6 (the truth is -8.1).
    let p = lin.predict(&x2()[..8], 1).unwrap();
    assert!((p[0] + 6.6).abs() < 1e-12, "{p:?}");
}

#[test]
fn every_kind_and_increments_refuse_more_than_max_steps() {
    let h = [0.0, 1.0, 2.0, 3.0, 4.0];
    for kind in PredictorKind::ALL {
        let steps = ppide_predict::MAX_STEPS + 1;
        assert!(
            matches!(
                kind.build(&Settings::default()).predict(&h, steps),
                Err(PredictError::BadParameter(_))
            ),
            "{}",
            kind.name()
        );
        let mut inc = ppide_predict::Increments::new(kind.build(&Settings::default()));
        assert!(matches!(
            inc.predict(&h, steps),
            Err(PredictError::BadParameter(_))
        ));
    }
}
