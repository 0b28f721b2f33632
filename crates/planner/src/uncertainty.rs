//! How wrong the predictions have been: every round, the poses predicted one, two, ...
//! rounds earlier for now are compared with the poses sensed now. The largest recent error of
//! an obstacle is held as extra clearance against it, in the plan and in the timed check, so
//! that a predictor that has been off by a metre is not trusted to the centimetre.
//!
//! With exact prediction (the oracle) every error is 0 and nothing is added; sensing noise
//! shows up as error and is absorbed the same way.
//!
//! That is the `timed` mode's margin, kept as it was. The `receding` mode holds calibrated
//! prediction sets instead ([`Uncertainty::Calibrated`]): around each predicted position, the
//! radius that the conformal calibrator (`ppide_predict::conformal`) says holds the truth with
//! probability 1 − α at that lead, plus, for a turning obstacle, its recent heading error times
//! its reach (the sets cover the reference point only).

use ppide_motion::Pose;
use ppide_predict::conformal::{ConformalError, PredictionSets, Prior};
use std::collections::VecDeque;

/// Rounds of errors remembered per obstacle and lead.
pub const ERROR_WINDOW: usize = 10;

/// The recent prediction errors of every obstacle.
pub struct PredictionErrors {
    horizon: usize,
    /// Count only the heading's part of each error (the calibrated sets cover the position).
    heading_only: bool,
    /// Predictions of recent rounds, newest last: (round, per obstacle the poses 1..=H ahead,
    /// `None` for one that was not there to be predicted).
    made: VecDeque<(usize, Vec<Option<Vec<Pose>>>)>,
    /// Per obstacle and lead (1..=H), the last errors.
    recent: Vec<Vec<VecDeque<f64>>>,
}

/// How far any point of a shape of `reach` is from where `predicted` put it, given it is at
/// `actual`: the reference point's error plus the turn's (a turn by θ moves a point at distance
/// r by at most r θ); with `heading_only`, the turn's alone.
fn error(predicted: &Pose, actual: &Pose, reach: f64, heading_only: bool) -> f64 {
    let turn = (predicted.heading - actual.heading).abs() * reach;
    if heading_only {
        turn
    } else {
        predicted.position.distance(actual.position) + turn
    }
}

impl PredictionErrors {
    /// For `n` obstacles and predictions `horizon` rounds ahead.
    pub fn new(n: usize, horizon: usize) -> PredictionErrors {
        PredictionErrors {
            horizon,
            heading_only: false,
            made: VecDeque::new(),
            recent: vec![vec![VecDeque::new(); horizon]; n],
        }
    }

    /// Compares the poses sensed in `round` with what earlier rounds predicted for it (for the
    /// obstacles present both then and now).
    pub fn observe(&mut self, round: usize, sensed: &[Pose], present: &[bool], reach: &[f64]) {
        for (i, &here) in present.iter().enumerate() {
            if !here {
                // Absent: what it did before says nothing about how it will reappear.
                self.recent[i].iter_mut().for_each(VecDeque::clear);
            }
        }
        for (made_in, predicted) in &self.made {
            let lead = round - made_in;
            if lead == 0 || lead > self.horizon {
                continue;
            }
            for (i, (ahead, now)) in predicted.iter().zip(sensed).enumerate() {
                let Some(ahead) = ahead.as_ref().filter(|_| present[i]) else {
                    continue;
                };
                let e = error(&ahead[lead - 1], now, reach[i], self.heading_only);
                let q = &mut self.recent[i][lead - 1];
                if q.len() == ERROR_WINDOW {
                    q.pop_front();
                }
                q.push_back(e);
            }
        }
    }

    /// Remembers the predictions made in `round` (per obstacle, 1..=H rounds ahead; `None` for
    /// an obstacle that was not there).
    pub fn record(&mut self, round: usize, predicted: &[Option<Vec<Pose>>]) {
        self.made.push_back((round, predicted.to_vec()));
        while self.made.len() > self.horizon {
            self.made.pop_front();
        }
    }

    /// The extra clearance to hold against obstacle `i` at leads 1, 2, ..., `leads` rounds:
    /// its largest recent error at that lead; a lead not yet observed (or beyond the horizon)
    /// counts as the largest per-round error seen, times the lead. Never decreasing with lead.
    pub fn extra(&self, i: usize, leads: usize) -> Vec<f64> {
        let mut per_round: f64 = 0.0;
        let mut out = Vec::with_capacity(leads);
        let mut last: f64 = 0.0;
        for k in 0..leads {
            let seen = self.recent[i]
                .get(k)
                .and_then(|q| q.iter().copied().reduce(f64::max));
            let e = match seen {
                Some(e) => {
                    per_round = per_round.max(e / (k + 1) as f64);
                    e
                }
                None => per_round * (k + 1) as f64,
            };
            last = last.max(e);
            out.push(last);
        }
        out
    }
}

/// Rounds of lead over which the receding mode's prediction sets grow; beyond, each keeps the
/// radius of this lead. Every round replans, so only the first rounds of a plan are ever
/// executed as planned; holding the full set at long leads made the robot timid (on held-out
/// seeds 100001..100100 at 50 obstacles with AR: travel time 1.72× the reference's with sets
/// growing over the whole lookahead, 1.26× at 3 rounds, and 96% collision-free at 1 round
/// against 99% at 3). Tuned there; Table 3's seeds were not used.
pub const SET_GROWTH_ROUNDS: usize = 3;

/// How uncertain the predictions are, per obstacle and lead: the extra clearance the timed
/// check and the receding planner hold against each obstacle.
pub enum Uncertainty {
    /// Exact prediction (the oracle): nothing is added.
    Exact,
    /// The `timed` mode's margins: the largest recent error at each lead.
    Recent(PredictionErrors),
    /// The `receding` mode's calibrated prediction sets for the positions, plus the recent
    /// heading error times the reach.
    Calibrated {
        /// The conformal sets of the reference points.
        sets: PredictionSets,
        /// The heading's part of the errors.
        turns: PredictionErrors,
    },
}

impl Uncertainty {
    /// Calibrated sets for `n` obstacles, miscoverage `alpha`, leads 1..=`leads` rounds of
    /// `round` seconds, with the prior of `PRIOR_SPEED` (ppide_predict::conformal) m/s.
    pub fn calibrated(
        n: usize,
        alpha: f64,
        leads: usize,
        round: f64,
    ) -> Result<Uncertainty, ConformalError> {
        let prior = Prior::Proportional {
            per_lead: ppide_predict::conformal::PRIOR_SPEED * round,
        };
        let mut turns = PredictionErrors::new(n, leads);
        turns.heading_only = true;
        Ok(Uncertainty::Calibrated {
            sets: PredictionSets::new(n, alpha, leads.max(1), &prior)?,
            turns,
        })
    }

    /// Scores earlier predictions against the poses sensed in `round`.
    pub fn observe(&mut self, round: usize, sensed: &[Pose], present: &[bool], reach: &[f64]) {
        match self {
            Uncertainty::Exact => {}
            Uncertainty::Recent(e) => e.observe(round, sensed, present, reach),
            Uncertainty::Calibrated { sets, turns } => {
                let at: Vec<[f64; 2]> = sensed.iter().map(|p| p.position.to_array()).collect();
                // The sensed poses are finite and as many as the obstacles: nothing to refuse.
                let _ = sets.observe(round, &at, present);
                turns.observe(round, sensed, present, reach);
            }
        }
    }

    /// Remembers the predictions made in `round`.
    pub fn record(&mut self, round: usize, predicted: &[Option<Vec<Pose>>]) {
        match self {
            Uncertainty::Exact => {}
            Uncertainty::Recent(e) => e.record(round, predicted),
            Uncertainty::Calibrated { sets, turns } => {
                let present: Vec<bool> = predicted.iter().map(Option::is_some).collect();
                let at: Vec<Vec<[f64; 2]>> = predicted
                    .iter()
                    .map(|a| a.iter().flatten().map(|p| p.position.to_array()).collect())
                    .collect();
                let _ = sets.record(round, &at, &present);
                turns.record(round, predicted);
            }
        }
    }

    /// The extra clearance against obstacle `i` at leads 1..=`leads` rounds, never decreasing
    /// with lead.
    pub fn extra(&self, i: usize, leads: usize) -> Vec<f64> {
        match self {
            Uncertainty::Exact => vec![0.0; leads],
            Uncertainty::Recent(e) => e.extra(i, leads),
            Uncertainty::Calibrated { sets, turns } => {
                let turn = turns.extra(i, leads);
                let mut last: f64 = 0.0;
                (0..leads)
                    .map(|k| {
                        let r = sets.radius(i, (k + 1).min(sets.leads()).min(SET_GROWTH_ROUNDS));
                        last = last.max(r + turn[k]);
                        last
                    })
                    .collect()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_geometry::DVec2;

    fn pose(x: f64) -> Pose {
        Pose {
            position: DVec2::new(x, 0.0),
            heading: 0.0,
        }
    }

    #[test]
    fn errors_of_each_lead_are_measured_when_their_round_comes() {
        let mut e = PredictionErrors::new(1, 2);
        // Round 0 predicts x = 1 and 2; the obstacle is really at 1.5 and 3.
        e.record(0, &[Some(vec![pose(1.0), pose(2.0)])]);
        e.observe(1, &[pose(1.5)], &[true], &[0.0]);
        // One round's error seen; the two-round lead is estimated as twice it.
        assert_eq!(e.extra(0, 2), vec![0.5, 1.0]);
        e.record(1, &[Some(vec![pose(3.0), pose(4.0)])]);
        e.observe(2, &[pose(3.0)], &[true], &[0.0]);
        // Lead 1: errors 0.5 and 0; lead 2: 1.0; beyond: 0.5 a round.
        assert_eq!(e.extra(0, 3), vec![0.5, 1.0, 1.5]);
        let exact = PredictionErrors::new(1, 2);
        assert_eq!(exact.extra(0, 2), vec![0.0, 0.0]);
    }
}
