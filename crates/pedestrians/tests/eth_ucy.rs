//! The constant-velocity row on the real recordings in data/eth-ucy, pinned.
//!
//! Schöller et al., "What the constant velocity model can teach us about pedestrian motion
//! prediction" (RA-L 2020), publish ADE/FDE for the constant velocity model (the last observed
//! step repeated, our `cv`) under the 8 + 12 frame protocol. Our figures are pinned to the
//! three decimals docs/pedestrians.md prints, and rounded to the published two decimals they
//! must equal the published ones (a tolerance of half a unit in the last published digit,
//! 0.005 m).

use ppide_pedestrians::{
    BENCHMARKS, Method, PedestrianWindow, Recording, SOCIAL_GAN, STANDARD, evaluate, parse, windows,
};
use ppide_predict::PredictorKind;

fn benchmark(
    files: &[&str],
    protocol: &ppide_pedestrians::Protocol,
) -> (Vec<PedestrianWindow>, usize) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/eth-ucy");
    let recs: Vec<Recording> = files
        .iter()
        .map(|f| {
            let bytes = std::fs::read(dir.join(f)).expect("data/eth-ucy is in the repository");
            parse(&bytes).unwrap_or_else(|e| panic!("{f}: {e}"))
        })
        .collect();
    let w = windows(&recs, protocol).unwrap();
    (w.tracks, w.scenes)
}

/// (benchmark, windows, scenes, our ADE, our FDE, published ADE, published FDE).
const CV_ROW: [(&str, usize, usize, &str, &str, &str, &str); 5] = [
    ("ETH", 364, 253, "1.075", "2.282", "1.08", "2.28"),
    ("HOTEL", 1197, 445, "0.319", "0.614", "0.32", "0.61"),
    ("UNIV", 24334, 947, "0.524", "1.165", "0.52", "1.17"),
    ("ZARA1", 2356, 705, "0.427", "0.952", "0.43", "0.95"),
    ("ZARA2", 5910, 998, "0.324", "0.724", "0.32", "0.72"),
];

#[test]
fn constant_velocity_reproduces_schoeller_et_al() {
    let cv = Method::new(PredictorKind::Cv);
    let (mut ade, mut fde) = (0.0, 0.0);
    for ((name, files), row) in BENCHMARKS.iter().zip(CV_ROW) {
        assert_eq!(*name, row.0);
        let (tracks, scenes) = benchmark(files, &STANDARD);
        let e = evaluate(&cv, &tracks, &STANDARD).unwrap();
        assert_eq!((e.windows, scenes), (row.1, row.2), "{name}: window counts");
        assert_eq!(format!("{:.3}", e.ade), row.3, "{name}: ADE {}", e.ade);
        assert_eq!(format!("{:.3}", e.fde), row.4, "{name}: FDE {}", e.fde);
        assert_eq!(format!("{:.2}", e.ade), row.5, "{name}: published ADE");
        assert_eq!(format!("{:.2}", e.fde), row.6, "{name}: published FDE");
        ade += e.ade / 5.0;
        fde += e.fde / 5.0;
    }
    assert_eq!(format!("{ade:.3}/{fde:.3}"), "0.534/1.148");
    assert_eq!(
        format!("{ade:.2}/{fde:.2}"),
        "0.53/1.15",
        "published average"
    );
}

#[test]
fn social_gan_s_two_pedestrian_filter_changes_eth_and_the_cv_row_then_does_not_reproduce() {
    // Why the benchmark keeps lone pedestrians: with Social GAN's filter, ETH keeps 181 of its
    // 364 windows (70 scenes) and cv's ETH ADE is 0.995, not the published 1.08.
    let (tracks, scenes) = benchmark(&["biwi_eth.txt"], &SOCIAL_GAN);
    assert_eq!((tracks.len(), scenes), (181, 70));
    let e = evaluate(&Method::new(PredictorKind::Cv), &tracks, &SOCIAL_GAN).unwrap();
    assert_eq!(format!("{:.3}/{:.3}", e.ade, e.fde), "0.995/2.234");
}
