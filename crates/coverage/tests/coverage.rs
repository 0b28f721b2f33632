//! Coverage on fixed data: the default prediction sets of cv and AR must land within
//! [0.93, 0.97] of the 0.95 asked for, at every lead, on a fixed set of Table 3's scenes and
//! on one recorded crowd. ACI's level steps pull any calibrator's long-run share of misses
//! towards α, so the band is checked against what ACI does not give by itself: the same
//! measurement with a wrong calibration must fail it, and split conformal (no level
//! feedback) must pass it by its quantile alone.

use ppide_coverage::{
    Config, Coverage, CoverageError, PEDESTRIAN_LEADS, SCENE_LEADS, measure, recording, scenes,
};
use ppide_predict::PredictorKind;
use ppide_predict::conformal::{ConformalError, ConformalSettings, Pooling};

const BAND: (f64, f64) = (0.93, 0.97);

/// The leads (with their coverage) outside the band; a lead with nothing scored is outside.
fn outside_band(c: &Coverage) -> Vec<(usize, Option<f64>)> {
    c.rows()
        .iter()
        .filter(|r| !r.coverage.is_some_and(|v| v >= BAND.0 && v <= BAND.1))
        .map(|r| (r.lead, r.coverage))
        .collect()
}

fn assert_in_band(what: &str, c: &Coverage) {
    let outside = outside_band(c);
    assert!(
        outside.is_empty(),
        "{what}: (lead, coverage) outside [{}, {}]: {outside:?}",
        BAND.0,
        BAND.1
    );
}

/// The cv measurement of `cv_and_ar_sets_cover_table3_scenes_at_every_lead`, with `cfg`.
fn cv_on_table3_scenes(cfg: &Config) -> Coverage {
    scenes(1..11, 50, 250, PredictorKind::Cv, SCENE_LEADS, cfg).unwrap()
}

fn zara1() -> ppide_pedestrians::Recording {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/eth-ucy/crowds_zara01.txt"
    );
    let bytes = std::fs::read(path).expect("data/eth-ucy is in the repository");
    ppide_pedestrians::parse(&bytes).unwrap()
}

#[test]
fn cv_and_ar_sets_cover_table3_scenes_at_every_lead() {
    for kind in [PredictorKind::Cv, PredictorKind::Ar] {
        let c = scenes(1..11, 50, 250, kind, SCENE_LEADS, &Config::default()).unwrap();
        assert!(c.leads.iter().all(|l| l.scored > 10_000));
        assert_in_band(&format!("{kind}, 10 scenes of 50 obstacles"), &c);
    }
}

#[test]
fn cv_sets_cover_a_recorded_crowd_at_every_lead() {
    let c = recording(
        &zara1(),
        PredictorKind::Cv,
        PEDESTRIAN_LEADS,
        &Config::default(),
    )
    .unwrap();
    assert_eq!(c.round, 0.4);
    assert!(c.leads.iter().all(|l| l.scored > 1_000));
    assert_in_band("cv on ZARA1", &c);
}

#[test]
fn a_wrong_calibration_fails_the_same_band() {
    // The measurement of cv on Table 3's scenes above, each time calibrated wrongly; every one
    // must leave the band at some lead, or the band could not tell them from the default.
    let split = |window| ConformalSettings { gamma: 0.0, window };
    let wrong = [
        // Each obstacle its own calibrator: 40 rounds give it too few scores, and its sets
        // stay near the prior (too wide).
        (
            "per-obstacle calibrators",
            Config {
                pooling: Pooling::PerObstacle,
                ..Config::default()
            },
        ),
        // No adaptation, and a prior that claims exact prediction until the window fills.
        (
            "split conformal with a prior of 0 m/s",
            Config {
                prior_speed: 0.0,
                settings: split(100),
                ..Config::default()
            },
        ),
        // The sets of the 90% quantile, judged against 95%.
        (
            "the 90% quantile",
            Config {
                alpha: 0.10,
                ..Config::default()
            },
        ),
    ];
    for (what, cfg) in wrong {
        let c = cv_on_table3_scenes(&cfg);
        assert!(
            !outside_band(&c).is_empty(),
            "{what}: every lead inside [{}, {}]: the band does not discriminate",
            BAND.0,
            BAND.1
        );
    }
}

#[test]
fn split_conformal_alone_covers_scenes_and_a_recorded_crowd() {
    // γ = 0: ACI's level never moves, so no telescoping pulls the misses to α; the coverage is
    // that of the classes' window quantiles alone.
    let cfg = Config {
        settings: ConformalSettings {
            gamma: 0.0,
            window: 100,
        },
        ..Config::default()
    };
    assert_in_band(
        "split conformal, cv on 10 scenes",
        &cv_on_table3_scenes(&cfg),
    );
    let c = recording(&zara1(), PredictorKind::Cv, PEDESTRIAN_LEADS, &cfg).unwrap();
    assert_in_band("split conformal, cv on ZARA1", &c);
}

#[test]
fn a_lead_with_nothing_scored_has_no_coverage() {
    // Three rounds: predictions 3 rounds ahead or more never meet their truth.
    let p = ppide_sim::bench::scene(1, 10, 50, ppide_sim::bench::SETUP).unwrap();
    let c = measure(
        &p.obstacles,
        1.0,
        3,
        5,
        PredictorKind::Cv,
        &Config::default(),
    )
    .unwrap();
    let rows = c.rows();
    assert!(
        rows[..2]
            .iter()
            .all(|r| r.scored > 0 && r.coverage.is_some() && r.mean_radius.is_some())
    );
    assert!(
        rows[2..]
            .iter()
            .all(|r| r.scored == 0 && r.coverage.is_none() && r.mean_radius.is_none())
    );
    // Nothing known at leads 3 to 5, so nothing known about the worst lead or the mean.
    assert_eq!((c.worst_gap(0.05), c.mean_radius()), (None, None));
    let first_two = Coverage {
        round: c.round,
        leads: c.leads[..2].to_vec(),
    };
    assert!(first_two.worst_gap(0.05).is_some() && first_two.mean_radius().is_some());
}

#[test]
fn the_same_scenes_give_the_same_figures() {
    let run = || scenes(3..6, 10, 50, PredictorKind::Cv, 4, &Config::default()).unwrap();
    let (a, b) = (run(), run());
    assert_eq!(a, b);
    let bits = |c: &ppide_coverage::Coverage| -> Vec<u64> {
        c.leads.iter().map(|l| l.radius_sum.to_bits()).collect()
    };
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn bad_settings_are_typed_errors() {
    let bad_alpha = Config {
        alpha: 0.0,
        ..Config::default()
    };
    assert_eq!(
        scenes(1..2, 10, 50, PredictorKind::Cv, 6, &bad_alpha),
        Err(CoverageError::Conformal(ConformalError::Alpha(0.0)))
    );
    let p = ppide_sim::bench::scene(1, 10, 50, ppide_sim::bench::SETUP).unwrap();
    let bad_prior = Config {
        prior_speed: f64::NAN,
        ..Config::default()
    };
    assert!(matches!(
        measure(&p.obstacles, 1.0, 5, 3, PredictorKind::Cv, &bad_prior),
        Err(CoverageError::PriorSpeed(_))
    ));
    assert_eq!(
        measure(
            &p.obstacles,
            1.0,
            5,
            0,
            PredictorKind::Cv,
            &Config::default()
        ),
        Err(CoverageError::Conformal(ConformalError::Leads(0)))
    );
}
