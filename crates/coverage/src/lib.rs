//! How often ppide's calibrated prediction sets hold the truth: the predictors run online as
//! the planner's loop runs them, and every prediction is scored per lead time.
//!
//! Every round of a scene (or of a recording), as the loop does: sense every obstacle
//! present; score the positions predicted 1..=K rounds ago against where it is now
//! ([`ppide_predict::conformal::PredictionSets::observe`], which also updates the
//! calibrators); predict every obstacle K rounds ahead with the loop's own
//! [`ppide_planner::Forecaster`] (its histories, fallbacks and plausibility screen); issue a
//! radius per lead and keep the predictions until their truth arrives. A prediction is
//! covered when its truth lies within the radius issued with it. docs/coverage.md has the
//! results.
//!
//! - [`measure`]: any obstacles, round and number of rounds.
//! - [`scenes`]: Table 3's scenes (`ppide gen --dynamic`, [`ppide_sim::bench::scene`]),
//!   [`SCENE_ROUNDS`] rounds each.
//! - [`recording`]: an ETH/UCY recording imported as the crowd crossings import it
//!   (`ppide_pedestrians::import`: every pedestrian present only while recorded), all of it.
//!
//! ```
//! use ppide_coverage::{Config, SCENE_LEADS, scenes};
//! use ppide_predict::PredictorKind;
//!
//! let c = scenes(1..3, 10, 50, PredictorKind::Cv, SCENE_LEADS, &Config::default()).unwrap();
//! assert_eq!(c.leads.len(), SCENE_LEADS);
//! assert!(c.leads.iter().all(|l| l.scored > 0 && l.covered <= l.scored));
//! ```
//!
//! Deterministic: scenes and recordings run in parallel and are merged in a fixed order.
//! Bounded: the work is the rounds times the obstacles times the predictor's cost.

use ppide_motion::MovingObstacle;
use ppide_pedestrians::{ImportError, ImportOptions, Recording, import};
use ppide_planner::{Forecast, Forecaster};
use ppide_predict::PredictorKind;
use ppide_predict::conformal::{
    ConformalError, ConformalSettings, LeadTally, Pooling, PredictionSets, Prior,
};
use ppide_scene::{GenError, ScenarioError};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt;
use std::ops::Range;

pub use ppide_predict::conformal::{DEFAULT_ALPHA, PRIOR_SPEED};

/// Rounds measured per generated scene: 40 s, about the mean travel time of Table 3's timed
/// rows (33 to 43 s). Longer runs only make calibration easier.
pub const SCENE_ROUNDS: usize = 40;

/// Leads measured on Table 3's scenes: the loop's horizon (2 rounds) plus its lookout (4
/// rounds of 1 s).
pub const SCENE_LEADS: usize = 6;

/// Leads measured on the pedestrians: the loop's horizon plus its 4 s lookout at 0.4 s a
/// round, and the 12 frames (4.8 s) the pedestrian benchmark predicts.
pub const PEDESTRIAN_LEADS: usize = 12;

/// How the sets are calibrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// The miscoverage α.
    pub alpha: f64,
    /// The prior's speed, m/s ([`PRIOR_SPEED`]).
    pub prior_speed: f64,
    /// The calibrator's learning rate and window.
    pub settings: ConformalSettings,
    /// How the obstacles' scores are pooled.
    pub pooling: Pooling,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            alpha: DEFAULT_ALPHA,
            prior_speed: PRIOR_SPEED,
            settings: ConformalSettings::default(),
            pooling: Pooling::default(),
        }
    }
}

/// Why coverage could not be measured.
#[derive(Debug, Clone, PartialEq)]
pub enum CoverageError {
    /// A calibrator setting is out of range (α, leads, window, ...).
    Conformal(ConformalError),
    /// The prior's speed is negative or not finite.
    PriorSpeed(f64),
    /// A scene could not be generated.
    Scene(GenError),
    /// A recording could not be imported.
    Import(ImportError),
    /// An imported recording is not a valid scenario.
    Invalid(ScenarioError),
}

impl fmt::Display for CoverageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoverageError::Conformal(e) => write!(f, "{e}"),
            CoverageError::PriorSpeed(v) => {
                write!(
                    f,
                    "prior speed: must be a finite speed of 0 or more, got {v}"
                )
            }
            CoverageError::Scene(e) => write!(f, "{e}"),
            CoverageError::Import(e) => write!(f, "{e}"),
            CoverageError::Invalid(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CoverageError {}

impl From<ConformalError> for CoverageError {
    fn from(e: ConformalError) -> CoverageError {
        CoverageError::Conformal(e)
    }
}

/// Predictions scored and covered per lead, summed over scenes or recordings.
#[derive(Debug, Clone, PartialEq)]
pub struct Coverage {
    /// Seconds per round.
    pub round: f64,
    /// Per lead, 1 first.
    pub leads: Vec<LeadTally>,
}

/// One lead's figures, as reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeadCoverage {
    /// Rounds ahead.
    pub lead: usize,
    /// Seconds ahead.
    pub seconds: f64,
    /// Predictions scored.
    pub scored: u64,
    /// Share of them within their radius (`None` when none was scored: no rate to report).
    pub coverage: Option<f64>,
    /// Mean radius issued, m (`None` when none was scored).
    pub mean_radius: Option<f64>,
}

impl Coverage {
    fn empty(round: f64, leads: usize) -> Coverage {
        Coverage {
            round,
            leads: vec![LeadTally::default(); leads],
        }
    }

    fn add(&mut self, tally: &[LeadTally]) {
        for (sum, t) in self.leads.iter_mut().zip(tally) {
            sum.scored += t.scored;
            sum.covered += t.covered;
            sum.radius_sum += t.radius_sum;
        }
    }

    /// Sums several measurements (same round and leads), in order.
    pub fn merge(parts: &[Coverage]) -> Option<Coverage> {
        let first = parts.first()?;
        let mut sum = Coverage::empty(first.round, first.leads.len());
        for p in parts {
            sum.add(&p.leads);
        }
        Some(sum)
    }

    /// The figures per lead.
    pub fn rows(&self) -> Vec<LeadCoverage> {
        self.leads
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let n = (t.scored > 0).then_some(t.scored as f64);
                LeadCoverage {
                    lead: k + 1,
                    // Rounded to the nanosecond so that 3 × 0.4 prints as 1.2.
                    seconds: ((k + 1) as f64 * self.round * 1e9).round() / 1e9,
                    scored: t.scored,
                    coverage: n.map(|n| t.covered as f64 / n),
                    mean_radius: n.map(|n| t.radius_sum / n),
                }
            })
            .collect()
    }

    /// The largest distance of any lead's coverage from 1 − α; `None` when a lead has
    /// nothing scored (or there are no leads), as its gap could be anything.
    pub fn worst_gap(&self, alpha: f64) -> Option<f64> {
        let gaps = self
            .rows()
            .iter()
            .map(|r| r.coverage.map(|c| (c - (1.0 - alpha)).abs()))
            .collect::<Option<Vec<f64>>>()?;
        gaps.into_iter().reduce(f64::max)
    }

    /// The mean over leads of the mean radius, m; `None` when a lead has nothing scored (or
    /// there are no leads).
    pub fn mean_radius(&self) -> Option<f64> {
        let radii = self
            .rows()
            .iter()
            .map(|r| r.mean_radius)
            .collect::<Option<Vec<f64>>>()?;
        (!radii.is_empty()).then(|| radii.iter().sum::<f64>() / radii.len() as f64)
    }
}

/// The coverage of `kind`'s sets over `rounds` rounds of `obstacles` (rounds of `round` s,
/// from t = 0), `leads` rounds ahead.
pub fn measure(
    obstacles: &[MovingObstacle],
    round: f64,
    rounds: usize,
    leads: usize,
    kind: PredictorKind,
    cfg: &Config,
) -> Result<Coverage, CoverageError> {
    if !(cfg.prior_speed.is_finite() && cfg.prior_speed >= 0.0) {
        return Err(CoverageError::PriorSpeed(cfg.prior_speed));
    }
    let n = obstacles.len();
    let prior = Prior::Proportional {
        per_lead: cfg.prior_speed * round,
    };
    let mut sets = PredictionSets::with(n, cfg.alpha, leads, &prior, cfg.settings, cfg.pooling)?;
    let forecast = Forecast::Predictor(kind, ppide_predict::Settings::default());
    let mut forecaster = Forecaster::new(forecast, n);
    let reach: Vec<f64> = obstacles.iter().map(MovingObstacle::reach).collect();
    let mut coverage = Coverage::empty(round, leads);
    for j in 0..rounds {
        let t = j as f64 * round;
        let present: Vec<bool> = obstacles.iter().map(|o| o.present_at(t)).collect();
        let poses: Vec<_> = obstacles.iter().map(|o| o.pose(t)).collect();
        let sensed: Vec<[f64; 2]> = poses.iter().map(|p| p.position.to_array()).collect();
        coverage.add(&sets.observe(j, &sensed, &present)?);
        forecaster.sense_present(&poses, &present);
        let mut ahead = forecaster.predict(None, &present, t, round, leads);
        forecaster.screen(&mut ahead, &reach, round);
        // An absent obstacle has no prediction (and no set).
        let predicted: Vec<Vec<[f64; 2]>> = ahead
            .iter()
            .map(|a| a.iter().flatten().map(|p| p.position.to_array()).collect())
            .collect();
        sets.record(j, &predicted, &present)?;
    }
    Ok(coverage)
}

/// The coverage over Table 3's scenes of seeds `seeds` (`obstacles` obstacles, `vertices`
/// vertices, [`ppide_sim::bench::SETUP`]), [`SCENE_ROUNDS`] rounds each.
pub fn scenes(
    seeds: Range<u64>,
    obstacles: usize,
    vertices: usize,
    kind: PredictorKind,
    leads: usize,
    cfg: &Config,
) -> Result<Coverage, CoverageError> {
    let setup = ppide_sim::bench::SETUP;
    let parts = seeds
        .into_par_iter()
        .map(|seed| {
            let p = ppide_sim::bench::scene(seed, obstacles, vertices, setup)
                .map_err(CoverageError::Scene)?;
            measure(&p.obstacles, p.round, SCENE_ROUNDS, leads, kind, cfg)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Coverage::merge(&parts).unwrap_or_else(|| Coverage::empty(1.0, leads)))
}

/// The coverage over a whole recording, imported as the crowd crossings import one (rounds
/// of 0.4 s, the data's rate; every pedestrian present only while recorded).
pub fn recording(
    rec: &Recording,
    kind: PredictorKind,
    leads: usize,
    cfg: &Config,
) -> Result<Coverage, CoverageError> {
    let scenario = import(rec, &ImportOptions::default()).map_err(CoverageError::Import)?;
    let p = scenario
        .validate_dynamic()
        .map_err(CoverageError::Invalid)?;
    // Every round from the first frame to the last.
    let rounds = (p.time_limit / p.round).floor() as usize + 1;
    measure(&p.obstacles, p.round, rounds, leads, kind, cfg)
}

/// The coverage over several recordings (one benchmark), summed in order.
pub fn recordings(
    recs: &[Recording],
    kind: PredictorKind,
    leads: usize,
    cfg: &Config,
) -> Result<Coverage, CoverageError> {
    let parts = recs
        .par_iter()
        .map(|r| recording(r, kind, leads, cfg))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Coverage::merge(&parts)
        .unwrap_or_else(|| Coverage::empty(ppide_pedestrians::SECONDS_PER_FRAME * 10.0, leads)))
}
