//! The calibrated prediction sets on synthetic series whose errors are known: coverage must
//! land within [0.93, 0.97] of the 0.95 asked for, whatever the noise does, and the runs are
//! deterministic. Fixed seeds (ChaCha8), so `cargo test` gives the same result every run.
//!
//! ACI's level steps telescope: over T scores its share of misses is within about
//! |α_T − α| / (γ T) of α, 0.005 for 20,000 scores at γ = 0.01, whatever radii it issues. So
//! the band alone nearly follows from ACI's update and would pass a broken quantile. What it
//! does not give is checked too: with γ = 0 (no level feedback) the conformal rank alone must
//! cover, the radius must be near the true quantile, and the same measurement with a wrong
//! calibration must fail the band.

use ppide_predict::conformal::{
    Calibrator, Class, ConformalError, ConformalSettings, LeadTally, Pooling, PredictionSets, Prior,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ALPHA: f64 = 0.05;
/// Coverage must land here for α = 0.05 (the tolerance is 2 points; these runs are
/// long enough that a correct calibrator stays well inside).
const BAND: (f64, f64) = (0.93, 0.97);

/// A standard normal sample (Box-Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random_range(f64::EPSILON..1.0);
    let v: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// Feeds a single calibrator of miscoverage `alpha` and `settings` `n` scores `score(t)`,
/// each judged against the radius issued before it; returns the share covered and the mean
/// radius issued after the first twentieth (while the window fills, the prior speaks).
fn run_calibrator(
    alpha: f64,
    settings: ConformalSettings,
    n: usize,
    mut score: impl FnMut(usize) -> f64,
) -> (f64, f64) {
    let prior = Prior::Proportional { per_lead: 1.0 };
    let mut c = Calibrator::with_settings(alpha, 1, &prior, settings).unwrap();
    let (mut covered, mut radius_sum) = (0, 0.0);
    let warm = n / 20;
    for t in 0..n {
        let issued = c.radius(1);
        if t >= warm {
            radius_sum += issued;
        }
        covered += usize::from(c.observe_error(1, score(t), issued).unwrap());
    }
    (covered as f64 / n as f64, radius_sum / (n - warm) as f64)
}

/// The default calibrator at α = 0.05: the share covered.
fn run_single(n: usize, score: impl FnMut(usize) -> f64) -> f64 {
    run_calibrator(ALPHA, ConformalSettings::default(), n, score).0
}

fn within_band(coverage: f64) -> bool {
    coverage >= BAND.0 && coverage <= BAND.1
}

fn in_band(what: &str, coverage: f64) {
    assert!(
        within_band(coverage),
        "{what}: coverage {coverage:.4} outside [{}, {}]",
        BAND.0,
        BAND.1
    );
}

/// Rayleigh errors (the distance of a standard normal point in the plane), seeded.
fn rayleigh(seed: u64) -> impl FnMut(usize) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    move |_| normal(&mut rng).hypot(normal(&mut rng))
}

/// The quantile at `level` of the Rayleigh errors: P(R > r) = exp(−r²/2).
fn rayleigh_quantile(level: f64) -> f64 {
    (-2.0 * (1.0 - level).ln()).sqrt()
}

#[test]
fn exchangeable_errors_are_covered_at_one_minus_alpha() {
    in_band("Rayleigh errors", run_single(20_000, rayleigh(1)));
}

#[test]
fn a_shift_in_the_noise_is_absorbed() {
    // The error's scale jumps tenfold halfway, then drifts back.
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let c = run_single(20_000, |t| {
        let scale = if t < 10_000 {
            0.1
        } else {
            1.0 - 0.9 * (t - 10_000) as f64 / 10_000.0
        };
        scale * normal(&mut rng).abs()
    });
    in_band("shifting scale", c);
}

#[test]
fn heavy_tails_are_covered() {
    // Cauchy-like errors: no variance, and a quantile a Gaussian model would miss.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let c = run_single(20_000, |_| {
        (std::f64::consts::PI * (rng.random_range(0.0..1.0) - 0.5))
            .tan()
            .abs()
    });
    in_band("heavy tails", c);
}

#[test]
fn split_conformal_covers_exchangeable_errors_by_its_rank_alone() {
    // γ = 0: the level never moves, so nothing telescopes and nothing corrects a wrong radius;
    // the coverage is the conformal rank's. At window 19 (the shortest with a set at α =
    // 0.05) the radius is the 19th smallest of the last 19 errors, which a new exchangeable
    // error exceeds 1 time in 20.
    for window in [19, 100] {
        let settings = ConformalSettings { gamma: 0.0, window };
        let (c, _) = run_calibrator(ALPHA, settings, 20_000, rayleigh(4));
        in_band(&format!("split conformal, window {window}"), c);
    }
}

#[test]
fn a_wrong_calibration_fails_the_band() {
    // The same measurement, miscalibrated: each must land outside the band, so the band tells
    // a right calibrator from a wrong one.
    let split19 = ConformalSettings {
        gamma: 0.0,
        window: 19,
    };
    let wrong = [
        // One rank too low (the 18th of 19: what a quantile without conformal's +1 takes,
        // ⌊19 × 0.95⌋), the bug the test above would see.
        ("split conformal one rank low", 0.10, split19),
        // ACI aiming at the 90% quantile, and at the 98% one.
        (
            "ACI at the 90% quantile",
            0.10,
            ConformalSettings::default(),
        ),
        (
            "ACI at the 98% quantile",
            0.02,
            ConformalSettings::default(),
        ),
    ];
    for (what, alpha, settings) in wrong {
        let (c, _) = run_calibrator(alpha, settings, 20_000, rayleigh(4));
        assert!(
            !within_band(c),
            "{what}: coverage {c:.4} inside [{}, {}]: the band does not discriminate",
            BAND.0,
            BAND.1
        );
    }
}

#[test]
fn the_radius_is_near_the_true_quantile() {
    // ACI bounds the share of misses whatever the radii: sets alternating between huge and
    // empty could meet it. On exchangeable errors a right calibrator's radius is near the
    // errors' own 95% quantile (the window's sampling noise makes it a few percent larger on
    // average); one aiming at another quantile is not.
    let truth = rayleigh_quantile(1.0 - ALPHA);
    let near = |r: f64| (r / truth - 1.0).abs() < 0.05;
    let (_, r) = run_calibrator(ALPHA, ConformalSettings::default(), 20_000, rayleigh(1));
    assert!(near(r), "mean radius {r:.3}, true quantile {truth:.3}");
    let (_, wrong) = run_calibrator(0.10, ConformalSettings::default(), 20_000, rayleigh(1));
    assert!(
        !near(wrong),
        "at α = 0.10 the mean radius {wrong:.3} is within 5% of the 95% quantile {truth:.3}"
    );
}

/// Obstacles on straight lines at their own speeds, predicted by a constant-velocity guess
/// with noise of `sigma` per obstacle on the velocity; appear and disappear in turns.
fn synthetic_run(pooling: Pooling, rounds: usize, seed: u64) -> (Vec<LeadTally>, Vec<Vec<f64>>) {
    let n = 12;
    let leads = 5;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let sigma: Vec<f64> = (0..n).map(|i| 0.02 + 0.03 * (i % 4) as f64).collect();
    let speed: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
    let prior = Prior::Proportional { per_lead: 1.5 };
    let mut sets = PredictionSets::with(
        n,
        ALPHA,
        leads,
        &prior,
        ConformalSettings::default(),
        pooling,
    )
    .unwrap();
    let mut total = vec![LeadTally::default(); leads];
    let mut radii = Vec::new();
    for round in 0..rounds {
        // Obstacle i is away for 10 rounds out of every 100, at its own phase.
        let present: Vec<bool> = (0..n).map(|i| (round + 7 * i) % 100 >= 10).collect();
        let at = |i: usize, r: usize| [speed[i] * r as f64, i as f64];
        let sensed: Vec<[f64; 2]> = (0..n).map(|i| at(i, round)).collect();
        let tally = sets.observe(round, &sensed, &present).unwrap();
        for (s, t) in total.iter_mut().zip(&tally) {
            s.scored += t.scored;
            s.covered += t.covered;
            s.radius_sum += t.radius_sum;
        }
        let predicted: Vec<Vec<[f64; 2]>> = (0..n)
            .map(|i| {
                let v = speed[i] + sigma[i] * normal(&mut rng);
                let w = sigma[i] * normal(&mut rng);
                (1..=leads)
                    .map(|k| {
                        let p = at(i, round);
                        [p[0] + v * k as f64, p[1] + w * k as f64]
                    })
                    .collect()
            })
            .collect();
        sets.record(round, &predicted, &present).unwrap();
        radii.push((0..n).flat_map(|i| sets.radii(i)).collect());
    }
    (total, radii)
}

#[test]
fn pooled_by_class_covers_every_lead_of_appearing_and_disappearing_obstacles() {
    let (tally, _) = synthetic_run(Pooling::Classes, 2000, 5);
    for (k, t) in tally.iter().enumerate() {
        assert!(t.scored > 10_000, "lead {}: {} scored", k + 1, t.scored);
        in_band(
            &format!("lead {}", k + 1),
            t.covered as f64 / t.scored as f64,
        );
    }
}

#[test]
fn every_pooling_covers_long_stationary_series() {
    for pooling in [Pooling::PerObstacle, Pooling::Pooled] {
        let (tally, _) = synthetic_run(pooling, 2000, 6);
        for (k, t) in tally.iter().enumerate() {
            in_band(
                &format!("{pooling:?}, lead {}", k + 1),
                t.covered as f64 / t.scored as f64,
            );
        }
    }
}

#[test]
fn the_same_input_gives_the_same_bits() {
    let a = synthetic_run(Pooling::Classes, 300, 7);
    let b = synthetic_run(Pooling::Classes, 300, 7);
    let bits = |r: &(Vec<LeadTally>, Vec<Vec<f64>>)| -> Vec<u64> {
        r.1.iter().flatten().map(|x| x.to_bits()).collect()
    };
    assert_eq!(a.0, b.0);
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn an_absent_obstacle_is_not_scored_and_returns_new() {
    let prior = Prior::Proportional { per_lead: 1.0 };
    let mut sets = PredictionSets::new(1, ALPHA, 2, &prior).unwrap();
    let here = [true];
    assert_eq!(sets.class(0), Some(Class::New));
    sets.observe(0, &[[0.0, 0.0]], &here).unwrap();
    sets.record(0, &[vec![[0.0, 0.0]; 2]], &here).unwrap();
    let t = sets.observe(1, &[[0.0, 0.0]], &here).unwrap();
    assert_eq!((t[0].scored, t[0].covered, t[1].scored), (1, 1, 0));
    // Steady: predicted exactly (with no median of earlier errors yet, only an exact
    // prediction counts as steady).
    assert_eq!(sets.class(0), Some(Class::Steady));
    sets.record(1, &[vec![[0.0, 0.0]; 2]], &here).unwrap();
    // Gone in round 2: nothing scored, its predictions forgotten.
    let t = sets.observe(2, &[[f64::NAN, 0.0]], &[false]).unwrap();
    assert!(t.iter().all(|l| l.scored == 0));
    // Back in round 3 far away: round 1's lead-2 prediction is not scored against it.
    let t = sets.observe(3, &[[50.0, 0.0]], &here).unwrap();
    assert!(t.iter().all(|l| l.scored == 0));
    assert_eq!(sets.class(0), Some(Class::New));
    assert_eq!(sets.radii(0), vec![1.0, 2.0]);
}

#[test]
fn bad_arguments_are_typed_errors() {
    let prior = Prior::Proportional { per_lead: 1.0 };
    assert_eq!(
        PredictionSets::new(2, 1.5, 3, &prior).err(),
        Some(ConformalError::Alpha(1.5))
    );
    let mut sets = PredictionSets::new(2, ALPHA, 3, &prior).unwrap();
    assert_eq!(
        sets.observe(0, &[[0.0, 0.0]], &[true, true]).err(),
        Some(ConformalError::Obstacles {
            what: "sensed",
            expected: 2,
            got: 1
        })
    );
    assert_eq!(
        sets.observe(0, &[[0.0, 0.0], [f64::INFINITY, 0.0]], &[true, true])
            .err(),
        Some(ConformalError::Position { obstacle: 1 })
    );
    let short = vec![vec![[0.0, 0.0]; 3], vec![[0.0, 0.0]; 2]];
    assert_eq!(
        sets.record(0, &short, &[true, true]).err(),
        Some(ConformalError::Predictions {
            obstacle: 1,
            got: 2,
            leads: 3
        })
    );
    // An absent obstacle's predictions are not looked at.
    assert_eq!(sets.record(0, &short, &[true, false]), Ok(()));
    // No set, so no radius: an error naming what is missing, never a radius of 0.
    assert_eq!(
        sets.try_radius(5, 1),
        Err(ConformalError::Obstacle {
            obstacle: 5,
            obstacles: 2
        })
    );
    assert_eq!(
        sets.try_radius(0, 4),
        Err(ConformalError::Lead { lead: 4, leads: 3 })
    );
    assert_eq!(sets.try_radius(0, 3), Ok(sets.radius(0, 3)));
    assert_eq!(
        ConformalError::Obstacle {
            obstacle: 5,
            obstacles: 2
        }
        .to_string(),
        "obstacle: the sets have 2 obstacles, got index 5"
    );
    assert_eq!(
        ConformalError::Position { obstacle: 1 }.to_string(),
        "obstacles[1]: position is not finite"
    );
}

#[test]
#[should_panic(expected = "the sets have 2 obstacles, got index 2")]
fn the_radius_of_an_obstacle_without_sets_panics() {
    let prior = Prior::Proportional { per_lead: 1.0 };
    PredictionSets::new(2, ALPHA, 3, &prior)
        .unwrap()
        .radius(2, 1);
}
