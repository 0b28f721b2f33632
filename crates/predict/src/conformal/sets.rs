//! Prediction sets for n obstacles predicted every round, as the planner's loop makes them:
//! each round, [`PredictionSets::observe`] scores the predictions made 1..=K rounds ago
//! against the positions sensed now, then [`PredictionSets::record`] keeps this round's
//! predictions with the radii issued for them ([`PredictionSets::radius`]).
//!
//! The scores are pooled over obstacles ([`Pooling`]): by default one [`Calibrator`] per
//! [`Class`], a Mondrian taxonomy (V. Vovk, A. Gammerman, G. Shafer, "Algorithmic Learning in
//! a Random World", 2005, section 4.5): each prediction is put in a class when it is made,
//! from what is known then, and scored only by its class's calibrator, so coverage holds
//! within each class. The classes separate what predicts differently: an obstacle sensed
//! once has no velocity (every predictor falls back to standing still), and one whose last
//! round was predicted well tends to be predicted well again.

use super::{Calibrator, ConformalError, ConformalSettings, Prior, Window};
use std::collections::VecDeque;

/// How the scores of different obstacles are pooled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Pooling {
    /// One calibrator per obstacle, fed its own errors only.
    PerObstacle,
    /// One calibrator for every obstacle.
    Pooled,
    /// One calibrator per [`Class`], shared by every obstacle (the default).
    #[default]
    Classes,
}

/// The class of a prediction, decided when it is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// The obstacle is sensed for the first time (or again after an absence): no velocity.
    New,
    /// Its last one-round-ahead error was at most the median of the recent one-round-ahead
    /// errors of all obstacles (the [`Class::New`] ones aside); before there are any, only an
    /// exact prediction (error 0) is steady.
    Steady,
    /// Otherwise.
    Unsteady,
}

impl Class {
    fn index(self) -> usize {
        match self {
            Class::New => 0,
            Class::Steady => 1,
            Class::Unsteady => 2,
        }
    }
}

/// What one round's scoring found at one lead.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LeadTally {
    /// Predictions scored.
    pub scored: u64,
    /// Of those, the ones whose truth fell within the radius issued.
    pub covered: u64,
    /// The sum of the radii issued for them, m.
    pub radius_sum: f64,
}

/// A prediction waiting for its truth.
#[derive(Debug, Clone)]
struct Pending {
    round: usize,
    class: Class,
    predicted: Vec<[f64; 2]>,
    issued: Vec<f64>,
}

/// One obstacle's state.
#[derive(Debug, Clone)]
struct Track {
    /// Rounds sensed in a row, the current one included (0: absent).
    age: usize,
    /// The error of its last one-round-ahead prediction.
    last_error: Option<f64>,
    pending: VecDeque<Pending>,
    /// Its own calibrator ([`Pooling::PerObstacle`] only).
    own: Option<Calibrator>,
}

/// Calibrated prediction sets for n obstacles (see the module's docs).
///
/// ```
/// use ppide_predict::conformal::{Prior, PredictionSets};
///
/// // Two obstacles, α = 0.05, leads 1..=3, a prior of 1 m per round of lead.
/// let mut sets = PredictionSets::new(2, 0.05, 3, &Prior::Proportional { per_lead: 1.0 }).unwrap();
/// for round in 0..60 {
///     let x = round as f64;
///     // Obstacle 0 walks 1 m a round; obstacle 1 stands; both are sensed exactly.
///     let sensed = [[x, 0.0], [5.0, 5.0]];
///     sets.observe(round, &sensed, &[true, true]).unwrap();
///     // A predictor that expects both to stand still.
///     let predicted = vec![vec![[x, 0.0]; 3], vec![[5.0, 5.0]; 3]];
///     sets.record(round, &predicted, &[true, true]).unwrap();
/// }
/// // The walker is off by k metres at lead k, and its class's radii say so; the one standing
/// // still is predicted exactly.
/// assert_eq!(sets.radii(0), vec![1.0, 2.0, 3.0]);
/// assert_eq!(sets.radii(1), vec![0.0, 0.0, 0.0]);
/// ```
#[derive(Debug, Clone)]
pub struct PredictionSets {
    pooling: Pooling,
    leads: usize,
    /// Per class ([`Pooling::Classes`]) or one ([`Pooling::Pooled`]).
    shared: Vec<Calibrator>,
    /// Recent one-round-ahead errors of predictions made with a velocity: the steadiness
    /// threshold is their median.
    lead_one: Window,
    tracks: Vec<Track>,
}

impl PredictionSets {
    /// Sets for `obstacles` obstacles, miscoverage `alpha`, leads 1..=`leads`, pooled by
    /// class, with the default [`ConformalSettings`].
    pub fn new(
        obstacles: usize,
        alpha: f64,
        leads: usize,
        prior: &Prior,
    ) -> Result<PredictionSets, ConformalError> {
        PredictionSets::with(
            obstacles,
            alpha,
            leads,
            prior,
            ConformalSettings::default(),
            Pooling::default(),
        )
    }

    /// The same with other settings and pooling.
    pub fn with(
        obstacles: usize,
        alpha: f64,
        leads: usize,
        prior: &Prior,
        settings: ConformalSettings,
        pooling: Pooling,
    ) -> Result<PredictionSets, ConformalError> {
        let calibrator = Calibrator::with_settings(alpha, leads, prior, settings)?;
        let shared = match pooling {
            Pooling::PerObstacle => 0,
            Pooling::Pooled => 1,
            Pooling::Classes => 3,
        };
        let own = (pooling == Pooling::PerObstacle).then(|| calibrator.clone());
        Ok(PredictionSets {
            pooling,
            leads,
            shared: vec![calibrator; shared],
            lead_one: Window::new(settings.window),
            tracks: vec![
                Track {
                    age: 0,
                    last_error: None,
                    pending: VecDeque::new(),
                    own,
                };
                obstacles
            ],
        })
    }

    /// The number of leads.
    pub fn leads(&self) -> usize {
        self.leads
    }

    /// The class obstacle `i`'s predictions made now fall in (`None` for no such obstacle).
    pub fn class(&self, i: usize) -> Option<Class> {
        let t = self.tracks.get(i)?;
        if t.age <= 1 {
            return Some(Class::New);
        }
        // With no recent errors to take a median of, nothing says what "well predicted" is
        // yet, but an exact prediction is well predicted by any measure.
        let steady = match (t.last_error, self.lead_one.median()) {
            (Some(e), Some(median)) => e <= median,
            (Some(e), None) => e == 0.0,
            (None, _) => false,
        };
        Some(if steady {
            Class::Steady
        } else {
            Class::Unsteady
        })
    }

    /// The calibrator that scores obstacle `i`'s predictions of class `class`.
    fn calibrator(&self, i: usize, class: Class) -> Option<&Calibrator> {
        match self.pooling {
            Pooling::PerObstacle => self.tracks.get(i)?.own.as_ref(),
            Pooling::Pooled => self.shared.first(),
            Pooling::Classes => self.shared.get(class.index()),
        }
    }

    /// The radius around obstacle `i`'s position predicted now `lead` rounds ahead.
    ///
    /// # Panics
    ///
    /// If `i` is not one of the obstacles or `lead` is outside 1..=leads: there is no set, and
    /// no radius would be an honest stand-in ([`PredictionSets::try_radius`] returns the error
    /// instead).
    pub fn radius(&self, i: usize, lead: usize) -> f64 {
        match self.try_radius(i, lead) {
            Ok(r) => r,
            Err(e) => panic!("PredictionSets::radius: {e}"),
        }
    }

    /// The radius around obstacle `i`'s position predicted now `lead` rounds ahead, or why
    /// there is none.
    pub fn try_radius(&self, i: usize, lead: usize) -> Result<f64, ConformalError> {
        let calibrator = self.class(i).and_then(|c| self.calibrator(i, c));
        calibrator
            .ok_or(ConformalError::Obstacle {
                obstacle: i,
                obstacles: self.tracks.len(),
            })?
            .try_radius(lead)
    }

    /// The radii of obstacle `i` at leads 1..=leads.
    ///
    /// # Panics
    ///
    /// If `i` is not one of the obstacles, as [`PredictionSets::radius`].
    pub fn radii(&self, i: usize) -> Vec<f64> {
        (1..=self.leads).map(|k| self.radius(i, k)).collect()
    }

    fn check_len(&self, what: &'static str, got: usize) -> Result<(), ConformalError> {
        let expected = self.tracks.len();
        if got == expected {
            Ok(())
        } else {
            Err(ConformalError::Obstacles {
                what,
                expected,
                got,
            })
        }
    }

    /// Round `round` (rounds are numbered 0, 1, ... and observed in order): scores the
    /// predictions made 1..=leads rounds ago of the obstacles present then and now against
    /// the positions sensed now, and returns what it found per lead. An obstacle absent now
    /// loses its waiting predictions and its history (it comes back [`Class::New`]).
    pub fn observe(
        &mut self,
        round: usize,
        sensed: &[[f64; 2]],
        present: &[bool],
    ) -> Result<Vec<LeadTally>, ConformalError> {
        self.check_len("sensed", sensed.len())?;
        self.check_len("present", present.len())?;
        if let Some(i) =
            (0..sensed.len()).find(|&i| present[i] && !sensed[i].iter().all(|v| v.is_finite()))
        {
            return Err(ConformalError::Position { obstacle: i });
        }
        let mut tally = vec![LeadTally::default(); self.leads];
        for i in 0..self.tracks.len() {
            if !present[i] {
                let t = &mut self.tracks[i];
                t.age = 0;
                t.last_error = None;
                t.pending.clear();
                if let Some(own) = &mut t.own {
                    own.reset();
                }
                continue;
            }
            self.score(i, round, sensed[i], &mut tally);
            self.tracks[i].age += 1;
        }
        Ok(tally)
    }

    /// Scores obstacle `i`'s waiting predictions whose truth is `actual` at `round`.
    fn score(&mut self, i: usize, round: usize, actual: [f64; 2], tally: &mut [LeadTally]) {
        let leads = self.leads;
        let mut pending = std::mem::take(&mut self.tracks[i].pending);
        pending.retain(|p| p.round < round && round - p.round <= leads);
        for p in &pending {
            let k = round - p.round;
            let [x, y] = p.predicted[k - 1];
            let err = (x - actual[0]).hypot(y - actual[1]);
            let issued = p.issued[k - 1];
            let calibrator = match self.pooling {
                Pooling::PerObstacle => self.tracks[i].own.as_mut(),
                Pooling::Pooled => self.shared.first_mut(),
                Pooling::Classes => self.shared.get_mut(p.class.index()),
            };
            // Positions were checked finite, so the error is a valid score.
            let covered = calibrator.is_some_and(|c| c.observe_error(k, err, issued) == Ok(true));
            let t = &mut tally[k - 1];
            t.scored += 1;
            t.covered += u64::from(covered);
            t.radius_sum += issued;
            if k == 1 {
                self.tracks[i].last_error = Some(err);
                if p.class != Class::New {
                    self.lead_one.push(err);
                }
            }
        }
        self.tracks[i].pending = pending;
    }

    /// Keeps the predictions made in `round` (per obstacle, its positions 1..=leads rounds
    /// ahead; absent obstacles' are ignored) with the radii issued for them now.
    pub fn record(
        &mut self,
        round: usize,
        predicted: &[Vec<[f64; 2]>],
        present: &[bool],
    ) -> Result<(), ConformalError> {
        self.check_len("predicted", predicted.len())?;
        self.check_len("present", present.len())?;
        for (i, ahead) in predicted.iter().enumerate() {
            if !present[i] {
                continue;
            }
            if ahead.len() < self.leads {
                return Err(ConformalError::Predictions {
                    obstacle: i,
                    got: ahead.len(),
                    leads: self.leads,
                });
            }
            if !ahead[..self.leads].iter().flatten().all(|v| v.is_finite()) {
                return Err(ConformalError::Position { obstacle: i });
            }
        }
        for (i, ahead) in predicted.iter().enumerate() {
            if !present[i] {
                continue;
            }
            let class = self.class(i).unwrap_or(Class::New);
            let issued = self.radii(i);
            let t = &mut self.tracks[i];
            // At most `leads` earlier rounds can still be scored.
            while t.pending.len() > self.leads {
                t.pending.pop_front();
            }
            t.pending.push_back(Pending {
                round,
                class,
                predicted: ahead[..self.leads].to_vec(),
                issued,
            });
        }
        Ok(())
    }
}
