//! Coverage on fixed data: the default prediction sets of cv and AR must land within
//! [0.93, 0.97] of the 0.95 asked for, at every lead, on a fixed set of Table 3's scenes and
//! on one recorded crowd. A broken calibrator (a wrong quantile, a level moving the wrong way,
//! scores paired with the wrong round) fails these.

use ppide_coverage::{
    Config, CoverageError, PEDESTRIAN_LEADS, SCENE_LEADS, measure, recording, scenes,
};
use ppide_predict::PredictorKind;
use ppide_predict::conformal::ConformalError;

const BAND: (f64, f64) = (0.93, 0.97);

fn assert_in_band(what: &str, c: &ppide_coverage::Coverage) {
    for r in c.rows() {
        assert!(
            r.coverage >= BAND.0 && r.coverage <= BAND.1,
            "{what}, lead {}: coverage {:.4} outside [{}, {}]",
            r.lead,
            r.coverage,
            BAND.0,
            BAND.1
        );
    }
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
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/eth-ucy/crowds_zara01.txt"
    );
    let bytes = std::fs::read(path).expect("data/eth-ucy is in the repository");
    let rec = ppide_pedestrians::parse(&bytes).unwrap();
    let c = recording(
        &rec,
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
    let p = ppide_planner::bench::scene(1, 10, 50, ppide_planner::bench::SETUP).unwrap();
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
