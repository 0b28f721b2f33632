//! Calibrated prediction sets: online adaptive conformal inference (ACI; I. Gibbs and
//! E. Candès, "Adaptive Conformal Inference Under Distribution Shift", NeurIPS 2021).
//!
//! For every lead time k = 1..K (rounds ahead), a radius r_k such that the true position falls
//! within r_k of the predicted one with probability at least 1 − α. The nonconformity score
//! is the Euclidean error of the position predicted k rounds ahead, observed when the truth is
//! sensed k rounds later.
//!
//! - [`Calibrator`]: ACI on one stream of scores, per lead. It keeps the last
//!   [`SCORE_WINDOW`] scores and a running level α_t (starting at α); the radius is the
//!   conformal quantile of the window at level 1 − α_t, the ⌈(n + 1)(1 − α_t)⌉-th smallest of
//!   the n scores. Each score moves the level by the miss it reveals: α_t ← α_t + γ (α − miss),
//!   miss = 1 if the score exceeded the radius issued with that prediction, else 0. Summed,
//!   the steps telescope: over T scores the share of misses is α − (α_T − α) / (γ T), so it
//!   tends to α whatever the errors do, as long as the level stays bounded (Gibbs and Candès,
//!   Proposition 4.1; the level is capped at 1 + γ, which can only add coverage); on
//!   exchangeable errors the window alone gives split conformal's 1 − α.
//! - [`PredictionSets`]: the calibrators for n obstacles predicted every round, the way the
//!   planner's loop uses them: it keeps each prediction until its truth arrives, scores it
//!   against the radius it was issued with, and pools the scores over obstacles, split into
//!   three [`Class`]es (Mondrian conformal prediction): an obstacle just seen (no velocity
//!   yet), one predicted well last round, one predicted badly. Measured in docs/coverage.md:
//!   one calibrator per obstacle sees too few errors in a run (a pedestrian is recorded for 15
//!   to 50 frames) and misses 1 − α by several points, by far more at the long leads of short
//!   tracks; pooled, every predictor is within two points of it.
//!
//! While a window is too short for its level (n + 1 < 1/α_t: fewer than 19 scores at
//! α = 0.05) the conformal set is the whole plane, which a planner cannot use: the radius is
//! then the [`Prior`]'s for that lead, or the largest score seen if that is larger.
//!
//! ```
//! use ppide_predict::conformal::{Calibrator, Prior};
//!
//! // α = 0.05, leads 1 and 2, a prior of 0.5 m per round of lead.
//! let mut c = Calibrator::new(0.05, 2, &Prior::Proportional { per_lead: 0.5 }).unwrap();
//! assert_eq!((c.radius(1), c.radius(2)), (0.5, 1.0));
//! for _ in 0..40 {
//!     // A predictor off by 0.1 m at lead 1, every round.
//!     let issued = c.radius(1);
//!     c.observe(1, [0.0, 0.0], [0.1, 0.0], issued).unwrap();
//! }
//! assert!((c.radius(1) - 0.1).abs() < 1e-12);
//! assert_eq!(c.radius(2), 1.0); // nothing seen at lead 2 yet: the prior
//! ```
//!
//! Deterministic (plain arithmetic, no randomness) and bounded: at most [`MAX_LEADS`] leads
//! and [`MAX_WINDOW`] scores per lead, O(window) work per score, O(1) per radius.

mod sets;

pub use sets::{Class, LeadTally, Pooling, PredictionSets};

use std::collections::VecDeque;
use std::fmt;

/// The default number of scores kept per lead (chosen on held-out scenes: docs/coverage.md).
pub const SCORE_WINDOW: usize = 100;

/// The default ACI learning rate γ (chosen on held-out scenes: docs/coverage.md).
pub const DEFAULT_GAMMA: f64 = 0.01;

/// The miscoverage of docs/coverage.md's tables: sets meant to hold the truth 95% of the time.
pub const DEFAULT_ALPHA: f64 = 0.05;

/// The default prior's speed, m/s: before a lead has seen enough errors, its radius is the
/// lead time at this speed (`Prior::Proportional { per_lead: PRIOR_SPEED * round }`; chosen on
/// held-out scenes: docs/coverage.md).
pub const PRIOR_SPEED: f64 = 1.5;

/// The most leads one calibrator accepts.
pub const MAX_LEADS: usize = 256;

/// The longest score window accepted: with [`MAX_LEADS`], at most 16 MiB of scores (twice:
/// in arrival order and sorted) per calibrator, allocated only as scores arrive.
pub const MAX_WINDOW: usize = 4096;

/// Why a calibrator cannot be built or fed.
#[derive(Debug, Clone, PartialEq)]
pub enum ConformalError {
    /// α is not strictly between 0 and 1.
    Alpha(f64),
    /// γ is not a number in [0, 1).
    Gamma(f64),
    /// The window is 0 or above [`MAX_WINDOW`].
    Window(usize),
    /// The number of leads is 0 or above [`MAX_LEADS`].
    Leads(usize),
    /// A prior radius (for this lead, from 1) is negative or not finite, or the prior gives
    /// no radius for it.
    Prior(usize),
    /// An obstacle index the sets were not built for.
    Obstacle {
        /// The index asked for.
        obstacle: usize,
        /// The number of obstacles.
        obstacles: usize,
    },
    /// A lead outside 1..=leads.
    Lead {
        /// The lead asked for.
        lead: usize,
        /// The calibrator's number of leads.
        leads: usize,
    },
    /// A score (error) that is negative or not finite, or a position that is not finite.
    Score(f64),
    /// A per-obstacle slice of the wrong length.
    Obstacles {
        /// Which argument.
        what: &'static str,
        /// The number of obstacles.
        expected: usize,
        /// Its length.
        got: usize,
    },
    /// A present obstacle's sensed or predicted position is not finite.
    Position {
        /// The obstacle's index.
        obstacle: usize,
    },
    /// A present obstacle has fewer predicted positions than leads.
    Predictions {
        /// The obstacle's index.
        obstacle: usize,
        /// Positions given.
        got: usize,
        /// Leads.
        leads: usize,
    },
}

impl fmt::Display for ConformalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConformalError::Alpha(a) => write!(f, "alpha: must be between 0 and 1, got {a}"),
            ConformalError::Gamma(g) => write!(f, "gamma: must be in [0, 1), got {g}"),
            ConformalError::Window(w) => {
                write!(f, "window: must be 1 to {MAX_WINDOW} scores, got {w}")
            }
            ConformalError::Leads(k) => write!(f, "leads: must be 1 to {MAX_LEADS}, got {k}"),
            ConformalError::Prior(k) => {
                write!(f, "prior[{k}]: must be a finite radius of 0 or more")
            }
            ConformalError::Obstacle {
                obstacle,
                obstacles,
            } => write!(
                f,
                "obstacle: the sets have {obstacles} obstacles, got index {obstacle}"
            ),
            ConformalError::Lead { lead, leads } => {
                write!(f, "lead: must be 1 to {leads}, got {lead}")
            }
            ConformalError::Score(s) => {
                write!(f, "score: must be a finite error of 0 or more, got {s}")
            }
            ConformalError::Obstacles {
                what,
                expected,
                got,
            } => write!(f, "{what}: {got} obstacles, expected {expected}"),
            ConformalError::Position { obstacle } => {
                write!(f, "obstacles[{obstacle}]: position is not finite")
            }
            ConformalError::Predictions {
                obstacle,
                got,
                leads,
            } => write!(
                f,
                "predicted[{obstacle}]: {got} positions, at least {leads} needed (one per lead)"
            ),
        }
    }
}

impl std::error::Error for ConformalError {}

/// The radii used before a lead has seen enough errors.
#[derive(Debug, Clone, PartialEq)]
pub enum Prior {
    /// r_k = k · `per_lead` (m): error growing linearly with the lead, as it does for an
    /// obstacle whose velocity is misjudged by `per_lead` per round.
    Proportional {
        /// Metres per round of lead.
        per_lead: f64,
    },
    /// One radius per lead, lead 1 first.
    Radii(Vec<f64>),
}

impl Prior {
    /// The prior's radius at `lead` (from 1), if it has one.
    fn radius(&self, lead: usize) -> Option<f64> {
        match self {
            Prior::Proportional { per_lead } => Some(lead as f64 * per_lead),
            Prior::Radii(r) => r.get(lead - 1).copied(),
        }
    }
}

/// The tunable settings of a [`Calibrator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConformalSettings {
    /// The ACI learning rate γ (0: split conformal on the window, no adaptation).
    pub gamma: f64,
    /// Scores kept per lead.
    pub window: usize,
}

impl Default for ConformalSettings {
    fn default() -> ConformalSettings {
        ConformalSettings {
            gamma: DEFAULT_GAMMA,
            window: SCORE_WINDOW,
        }
    }
}

/// One lead's state.
#[derive(Debug, Clone)]
struct Lead {
    prior: f64,
    /// ACI's running miscoverage level α_t.
    level: f64,
    scores: Window,
}

/// The last `cap` scores, in arrival order and sorted.
#[derive(Debug, Clone)]
struct Window {
    cap: usize,
    recent: VecDeque<f64>,
    sorted: Vec<f64>,
}

impl Window {
    fn new(cap: usize) -> Window {
        Window {
            cap,
            recent: VecDeque::new(),
            sorted: Vec::new(),
        }
    }

    /// Adds a score, dropping the oldest beyond the cap.
    fn push(&mut self, score: f64) {
        if self.recent.len() == self.cap
            && let Some(old) = self.recent.pop_front()
        {
            let i = self.sorted.partition_point(|&s| s < old);
            self.sorted.remove(i);
        }
        self.recent.push_back(score);
        let i = self.sorted.partition_point(|&s| s <= score);
        self.sorted.insert(i, score);
    }

    fn len(&self) -> usize {
        self.sorted.len()
    }

    /// The `rank`-th smallest (from 1), if there are that many.
    fn nth(&self, rank: usize) -> Option<f64> {
        rank.checked_sub(1)
            .and_then(|i| self.sorted.get(i))
            .copied()
    }

    /// The median (the lower one of an even count), if any.
    fn median(&self) -> Option<f64> {
        self.nth(self.sorted.len().div_ceil(2))
    }

    fn largest(&self) -> Option<f64> {
        self.sorted.last().copied()
    }

    fn clear(&mut self) {
        self.recent.clear();
        self.sorted.clear();
    }
}

/// Prediction-set radii for leads 1..=K, calibrated online by ACI (see the module's docs).
#[derive(Debug, Clone)]
pub struct Calibrator {
    alpha: f64,
    settings: ConformalSettings,
    leads: Vec<Lead>,
}

impl Calibrator {
    /// A calibrator for miscoverage `alpha`, leads 1..=`leads`, with the default [`ConformalSettings`].
    pub fn new(alpha: f64, leads: usize, prior: &Prior) -> Result<Calibrator, ConformalError> {
        Calibrator::with_settings(alpha, leads, prior, ConformalSettings::default())
    }

    /// The same with other settings.
    pub fn with_settings(
        alpha: f64,
        leads: usize,
        prior: &Prior,
        settings: ConformalSettings,
    ) -> Result<Calibrator, ConformalError> {
        if !(alpha > 0.0 && alpha < 1.0) {
            return Err(ConformalError::Alpha(alpha));
        }
        if !(settings.gamma >= 0.0 && settings.gamma < 1.0) {
            return Err(ConformalError::Gamma(settings.gamma));
        }
        if settings.window == 0 || settings.window > MAX_WINDOW {
            return Err(ConformalError::Window(settings.window));
        }
        if leads == 0 || leads > MAX_LEADS {
            return Err(ConformalError::Leads(leads));
        }
        let leads = (1..=leads)
            .map(|k| match prior.radius(k) {
                Some(r) if r.is_finite() && r >= 0.0 => Ok(Lead {
                    prior: r,
                    level: alpha,
                    scores: Window::new(settings.window),
                }),
                _ => Err(ConformalError::Prior(k)),
            })
            .collect::<Result<_, _>>()?;
        Ok(Calibrator {
            alpha,
            settings,
            leads,
        })
    }

    /// The target miscoverage α.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The number of leads.
    pub fn leads(&self) -> usize {
        self.leads.len()
    }

    fn lead(&self, lead: usize) -> Result<&Lead, ConformalError> {
        let leads = self.leads.len();
        lead.checked_sub(1)
            .and_then(|i| self.leads.get(i))
            .ok_or(ConformalError::Lead { lead, leads })
    }

    /// The radius of the prediction set `lead` rounds ahead.
    ///
    /// # Panics
    ///
    /// If `lead` is outside 1..=leads: no set exists there, and no radius would be an honest
    /// stand-in ([`Calibrator::try_radius`] returns the error instead).
    pub fn radius(&self, lead: usize) -> f64 {
        match self.try_radius(lead) {
            Ok(r) => r,
            Err(e) => panic!("Calibrator::radius: {e}"),
        }
    }

    /// The radius of the prediction set `lead` rounds ahead, or why there is none.
    pub fn try_radius(&self, lead: usize) -> Result<f64, ConformalError> {
        self.lead(lead).map(Lead::radius)
    }

    /// The conformal radius at `lead`: `None` while the window holds too few scores for the
    /// level ([`Calibrator::radius`] then falls back on the prior).
    pub fn quantile(&self, lead: usize) -> Result<Option<f64>, ConformalError> {
        self.lead(lead).map(Lead::quantile)
    }

    /// The largest score in the window at `lead` (`None` while it holds none).
    pub fn largest(&self, lead: usize) -> Result<Option<f64>, ConformalError> {
        self.lead(lead).map(|l| l.scores.largest())
    }

    /// The radii of leads 1..=leads.
    pub fn radii(&self) -> Vec<f64> {
        self.leads.iter().map(Lead::radius).collect()
    }

    /// ACI's current level α_t at `lead` (for reports and tests).
    pub fn level(&self, lead: usize) -> Result<f64, ConformalError> {
        self.lead(lead).map(|l| l.level)
    }

    /// Scores seen at `lead` and still in the window.
    pub fn seen(&self, lead: usize) -> Result<usize, ConformalError> {
        self.lead(lead).map(|l| l.scores.len())
    }

    /// Scores the position predicted `lead` rounds ago against the one sensed now: the
    /// Euclidean error, judged against `issued`, the radius given for that prediction when it
    /// was made (what [`Calibrator::radius`] returned then). Returns whether it was covered.
    pub fn observe(
        &mut self,
        lead: usize,
        predicted: [f64; 2],
        actual: [f64; 2],
        issued: f64,
    ) -> Result<bool, ConformalError> {
        let err = (predicted[0] - actual[0]).hypot(predicted[1] - actual[1]);
        self.observe_error(lead, err, issued)
    }

    /// The same with the error already measured.
    pub fn observe_error(
        &mut self,
        lead: usize,
        err: f64,
        issued: f64,
    ) -> Result<bool, ConformalError> {
        if !(err.is_finite() && err >= 0.0) {
            return Err(ConformalError::Score(err));
        }
        self.lead(lead)?;
        let (alpha, settings) = (self.alpha, self.settings);
        let l = &mut self.leads[lead - 1];
        let covered = err <= issued;
        let miss = if covered { 0.0 } else { 1.0 };
        // Capped at 1 + γ, where the set is already empty: errors of exactly 0 are covered
        // even by an empty set, and a long run of them would otherwise bank a surplus that
        // lets later errors through for as long. Not bounded below: forgiving misses would
        // under-cover (many scores arrive in one round, so the level can dip well below 0 for
        // a while and must climb back by as many covers); the long-run share of misses is the
        // telescoping sum of these steps.
        l.level = (l.level + settings.gamma * (alpha - miss)).min(1.0 + settings.gamma);
        l.scores.push(err);
        Ok(covered)
    }

    /// Forgets every score and level, back to the prior (an obstacle that left and came back:
    /// how it was predicted before says little about how it will be).
    pub fn reset(&mut self) {
        for l in &mut self.leads {
            l.level = self.alpha;
            l.scores.clear();
        }
    }
}

impl Lead {
    /// The conformal quantile of the window at level 1 − α_t, or the fallback.
    fn radius(&self) -> f64 {
        self.quantile().unwrap_or_else(|| {
            self.scores
                .largest()
                .map_or(self.prior, |largest| self.prior.max(largest))
        })
    }

    /// The ⌈(n + 1)(1 − α_t)⌉-th smallest score, if the window has that many.
    fn quantile(&self) -> Option<f64> {
        let level = 1.0 - self.level;
        if level <= 0.0 {
            // ACI's empty set: every recent prediction was covered with room to spare.
            return Some(0.0);
        }
        let n = self.scores.len();
        let rank = ((n + 1) as f64 * level).ceil();
        if rank > n as f64 {
            return None;
        }
        self.scores.nth((rank as usize).max(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed(alpha: f64, leads: usize, prior: f64, gamma: f64, window: usize) -> Calibrator {
        Calibrator::with_settings(
            alpha,
            leads,
            &Prior::Radii(vec![prior; leads]),
            ConformalSettings { gamma, window },
        )
        .unwrap()
    }

    #[test]
    fn aci_moves_the_level_by_gamma_times_alpha_minus_the_miss() {
        let mut c = fixed(0.1, 1, 1.0, 0.01, 10);
        assert_eq!(c.level(1), Ok(0.1));
        // Covered (0.5 <= 1): up by γα.
        assert_eq!(c.observe_error(1, 0.5, 1.0), Ok(true));
        assert!((c.level(1).unwrap() - (0.1 + 0.01 * 0.1)).abs() < 1e-15);
        // Missed (2 > 1): down by γ(1 − α).
        assert_eq!(c.observe_error(1, 2.0, 1.0), Ok(false));
        let expected = 0.1 + 0.01 * 0.1 - 0.01 * 0.9;
        assert!((c.level(1).unwrap() - expected).abs() < 1e-15);
    }

    #[test]
    fn aci_level_is_capped_above_not_below_and_its_extremes_give_fallback_and_empty_set() {
        let mut c = fixed(0.05, 1, 2.0, 0.5, 10);
        for _ in 0..4 {
            c.observe_error(1, 1.0, 0.0).unwrap();
        }
        // Four misses: 0.05 − 4 × 0.5 × 0.95.
        assert!((c.level(1).unwrap() + 1.85).abs() < 1e-12);
        // Level below 0: the whole plane, so the fallback (the prior, above every score).
        assert_eq!((c.quantile(1), c.radius(1)), (Ok(None), 2.0));
        for _ in 0..200 {
            c.observe_error(1, 0.0, 1.0).unwrap();
        }
        // Every debt repaid by covers, and the level capped at 1 + γ: the empty set.
        assert_eq!(c.level(1), Ok(1.5));
        assert_eq!(c.radius(1), 0.0);
        // Misses after the cap: the level comes down from 1.5, not from wherever 200 covers
        // would have taken it.
        c.observe_error(1, 1.0, 0.0).unwrap();
        assert!((c.level(1).unwrap() - (1.5 - 0.5 * 0.95)).abs() < 1e-12);
    }

    #[test]
    fn radius_is_the_conformal_quantile_once_the_window_is_long_enough() {
        // γ = 0: split conformal. At α = 0.05 the 19th of 19 scores is the quantile.
        let mut c = fixed(0.05, 1, 100.0, 0.0, 100);
        for s in 1..=18 {
            c.observe_error(1, s as f64, 0.0).unwrap();
        }
        // 18 scores: too few, the prior (larger than every score).
        assert_eq!((c.quantile(1), c.radius(1)), (Ok(None), 100.0));
        c.observe_error(1, 19.0, 0.0).unwrap();
        assert_eq!((c.quantile(1), c.radius(1)), (Ok(Some(19.0)), 19.0));
        for s in 20..=39 {
            c.observe_error(1, s as f64, 0.0).unwrap();
        }
        // 39 scores 1..39: rank ⌈40 × 0.95⌉ = 38.
        assert_eq!(c.radius(1), 38.0);
    }

    #[test]
    fn fallback_is_the_prior_or_the_largest_score_seen() {
        let mut c = fixed(0.05, 2, 0.5, 0.0, 100);
        assert_eq!(c.radii(), vec![0.5, 0.5]);
        assert_eq!(c.largest(2), Ok(None));
        c.observe_error(2, 3.0, 0.5).unwrap();
        assert_eq!(c.radii(), vec![0.5, 3.0]);
        assert_eq!(c.largest(2), Ok(Some(3.0)));
    }

    #[test]
    fn window_keeps_the_newest_scores() {
        let mut c = fixed(0.5, 1, 0.0, 0.0, 3);
        for s in [5.0, 1.0, 3.0, 2.0] {
            c.observe_error(1, s, 0.0).unwrap();
        }
        // 5 has left: scores 1, 2, 3; rank ⌈4 × 0.5⌉ = 2.
        assert_eq!(c.seen(1), Ok(3));
        assert_eq!(c.radius(1), 2.0);
        assert_eq!(c.largest(1), Ok(Some(3.0)));
    }

    #[test]
    fn observe_scores_the_euclidean_error() {
        let mut c = fixed(0.05, 1, 0.0, 0.0, 10);
        assert_eq!(c.observe(1, [0.0, 0.0], [3.0, 4.0], 5.0), Ok(true));
        assert_eq!(c.observe(1, [0.0, 0.0], [3.0, 4.0], 4.999), Ok(false));
        assert_eq!(c.largest(1), Ok(Some(5.0)));
    }

    #[test]
    #[should_panic(expected = "lead: must be 1 to 2, got 3")]
    fn radius_at_a_lead_without_a_set_panics() {
        Calibrator::new(0.1, 2, &Prior::Proportional { per_lead: 1.0 })
            .unwrap()
            .radius(3);
    }

    #[test]
    fn reset_returns_to_the_prior() {
        let mut c = Calibrator::new(0.05, 3, &Prior::Proportional { per_lead: 0.25 }).unwrap();
        for _ in 0..50 {
            let issued = c.radius(1);
            c.observe_error(1, 0.01, issued).unwrap();
        }
        assert!(c.radius(1) < 0.25);
        c.reset();
        assert_eq!(c.radii(), vec![0.25, 0.5, 0.75]);
        assert_eq!((c.seen(1), c.level(1)), (Ok(0), Ok(0.05)));
    }

    #[test]
    fn bad_parameters_are_typed_errors() {
        let p = Prior::Proportional { per_lead: 1.0 };
        let s = ConformalSettings::default();
        let build = |a, k, p: &Prior, s| Calibrator::with_settings(a, k, p, s).err();
        assert_eq!(build(0.0, 1, &p, s), Some(ConformalError::Alpha(0.0)));
        assert_eq!(build(1.0, 1, &p, s), Some(ConformalError::Alpha(1.0)));
        assert!(matches!(
            build(f64::NAN, 1, &p, s),
            Some(ConformalError::Alpha(_))
        ));
        let g = |gamma| ConformalSettings { gamma, ..s };
        assert_eq!(build(0.1, 1, &p, g(1.0)), Some(ConformalError::Gamma(1.0)));
        assert_eq!(
            build(0.1, 1, &p, g(-0.1)),
            Some(ConformalError::Gamma(-0.1))
        );
        let w = |window| ConformalSettings { window, ..s };
        assert_eq!(build(0.1, 1, &p, w(0)), Some(ConformalError::Window(0)));
        let big = MAX_WINDOW + 1;
        assert_eq!(build(0.1, 1, &p, w(big)), Some(ConformalError::Window(big)));
        assert_eq!(build(0.1, 0, &p, s), Some(ConformalError::Leads(0)));
        let many = MAX_LEADS + 1;
        assert_eq!(build(0.1, many, &p, s), Some(ConformalError::Leads(many)));
        let short = Prior::Radii(vec![1.0]);
        assert_eq!(build(0.1, 2, &short, s), Some(ConformalError::Prior(2)));
        let negative = Prior::Proportional { per_lead: -1.0 };
        assert_eq!(build(0.1, 2, &negative, s), Some(ConformalError::Prior(1)));
        let mut c = Calibrator::new(0.1, 2, &p).unwrap();
        let lead = |lead| ConformalError::Lead { lead, leads: 2 };
        assert_eq!(c.observe_error(0, 1.0, 1.0), Err(lead(0)));
        assert_eq!(c.observe_error(3, 1.0, 1.0), Err(lead(3)));
        assert_eq!(
            c.observe_error(1, -1.0, 1.0),
            Err(ConformalError::Score(-1.0))
        );
        assert!(matches!(
            c.observe(1, [f64::NAN, 0.0], [0.0, 0.0], 1.0),
            Err(ConformalError::Score(_))
        ));
        // No set, so no radius: an error, never a number that looks measured.
        assert_eq!(c.try_radius(3), Err(lead(3)));
        assert_eq!(c.try_radius(0), Err(lead(0)));
        assert_eq!((c.quantile(3), c.largest(0)), (Err(lead(3)), Err(lead(0))));
        assert_eq!(c.try_radius(1), Ok(1.0));
        assert_eq!(c.seen(1), Ok(0));
        assert_eq!(
            ConformalError::Alpha(2.0).to_string(),
            "alpha: must be between 0 and 1, got 2"
        );
    }
}
