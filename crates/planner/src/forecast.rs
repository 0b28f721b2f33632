//! Predicting every obstacle's pose one round ahead from the poses sensed so far.

use ppide_geometry::DVec2;
use ppide_motion::{Motion, MovingObstacle, Pose, Track, Trajectory};
use ppide_predict::{Cv, Last, PredictError, Predictor, PredictorKind, Settings};
use ppide_sim::{Oracle, Outline};

/// Where predictions come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Forecast {
    /// The true future pose (for experiments: an upper bound on what prediction can give).
    Oracle,
    /// A learned or fitted predictor, one instance per obstacle coordinate.
    Predictor(PredictorKind, Settings),
}

impl Forecast {
    /// The name in reports (`oracle`, `bp`, `ar`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            Forecast::Oracle => "oracle",
            Forecast::Predictor(k, _) => k.name(),
        }
    }
}

/// The most sensed samples per coordinate a predictor sees (64 rounds). The networks train on
/// their last 12 anyway (`ppide_predict::MAX_HISTORY`); AR's least-squares fit grows with its
/// history, and without a bound a long wait made each round slower than the last.
pub const MAX_SENSED: usize = 64;

/// A predicted step may move an obstacle's points at most this many times as far as the
/// farthest step seen so far ([`Forecaster::screen`]): room for acceleration, none for a fit
/// that has diverged.
pub const PLAUSIBLE_FACTOR: f64 = 2.0;
/// ... plus this much per second, m/s (an obstacle seen standing still may start moving).
pub const PLAUSIBLE_SLACK: f64 = 0.5;

/// Sensed histories and predictors for all obstacles.
pub struct Forecaster {
    forecast: Forecast,
    /// Per obstacle: x, y and heading histories, one sample per round.
    history: Vec<[Vec<f64>; 3]>,
    predictors: Vec<[Box<dyn Predictor>; 3]>,
}

/// One coordinate, `steps` values ahead: the predictor if it has enough history, else constant
/// velocity, else the last value. A constant history is predicted constant without running the
/// predictor (every predictor here returns the constant for it; this only saves time).
fn predict_one(p: &mut dyn Predictor, h: &[f64], steps: usize) -> Vec<f64> {
    let last = h[h.len() - 1];
    if h.iter().all(|&v| v == last) {
        return vec![last; steps];
    }
    let ok = |r: Result<Vec<f64>, PredictError>| {
        r.ok()
            .filter(|v| v.len() == steps && v.iter().all(|x| x.is_finite()))
    };
    ok(p.predict(h, steps))
        .or_else(|| ok(Cv.predict(h, steps)))
        .or_else(|| ok(Last.predict(h, steps)))
        .unwrap_or_else(|| vec![last; steps])
}

impl Forecaster {
    /// A forecaster for `n` obstacles.
    pub fn new(forecast: Forecast, n: usize) -> Forecaster {
        let predictors = match forecast {
            Forecast::Oracle => Vec::new(),
            Forecast::Predictor(kind, settings) => (0..n)
                .map(|_| {
                    [
                        kind.build(&settings),
                        kind.build(&settings),
                        kind.build(&settings),
                    ]
                })
                .collect(),
        };
        Forecaster {
            forecast,
            history: vec![[Vec::new(), Vec::new(), Vec::new()]; n],
            predictors,
        }
    }

    /// Records the poses sensed at the start of a round. Only the last [`MAX_SENSED`] are
    /// kept, so a predictor's cost per round stays bounded however long the run.
    pub fn sense(&mut self, poses: &[Pose]) {
        self.sense_present(poses, &vec![true; poses.len()]);
    }

    /// As [`Forecaster::sense`], for obstacles that may be absent: an absent obstacle's
    /// history is forgotten, so that when it appears its predictions start afresh.
    pub fn sense_present(&mut self, poses: &[Pose], present: &[bool]) {
        for ((h, p), &here) in self.history.iter_mut().zip(poses).zip(present) {
            if !here {
                h.iter_mut().for_each(Vec::clear);
                continue;
            }
            for (series, value) in h.iter_mut().zip([p.position.x, p.position.y, p.heading]) {
                if series.len() >= 2 * MAX_SENSED {
                    series.drain(..series.len() - MAX_SENSED + 1);
                }
                series.push(value);
            }
        }
    }

    /// The history a predictor sees: the last [`MAX_SENSED`] samples.
    fn recent(series: &[f64]) -> &[f64] {
        &series[series.len().saturating_sub(MAX_SENSED)..]
    }

    /// The predicted poses 1, 2, ..., `steps` rounds ahead (at `t + k round`), per obstacle;
    /// `None` for an obstacle that is not there now (`present`, as sensed: the robot cannot
    /// know when it will be). The oracle's predictions are the true poses, read from the
    /// [`Oracle`] that only the harness makes and only the oracle's loop is given; without it
    /// the oracle predicts nothing.
    pub fn predict(
        &mut self,
        truth: Option<Oracle<'_>>,
        present: &[bool],
        t: f64,
        round: f64,
        steps: usize,
    ) -> Vec<Option<Vec<Pose>>> {
        match self.forecast {
            Forecast::Oracle => present
                .iter()
                .enumerate()
                .map(|(i, &here)| {
                    let o = truth?.obstacles().get(i).filter(|_| here)?;
                    Some((1..=steps).map(|k| o.pose(t + k as f64 * round)).collect())
                })
                .collect(),
            Forecast::Predictor(..) => self
                .history
                .iter()
                .zip(self.predictors.iter_mut())
                .map(|(h, ps)| {
                    if h[0].is_empty() {
                        return None;
                    }
                    let [px, py, ph] = ps;
                    let x = predict_one(px.as_mut(), Self::recent(&h[0]), steps);
                    let y = predict_one(py.as_mut(), Self::recent(&h[1]), steps);
                    let a = predict_one(ph.as_mut(), Self::recent(&h[2]), steps);
                    Some(
                        (0..steps)
                            .map(|k| Pose {
                                position: DVec2::new(x[k], y[k]),
                                heading: a[k],
                            })
                            .collect(),
                    )
                })
                .collect(),
        }
    }

    /// Replaces predictions that no obstacle could follow: when a predicted step (from the
    /// sensed pose, then round to round) moves some point of the obstacle faster than
    /// [`PLAUSIBLE_FACTOR`] times the fastest it has been seen to move, plus
    /// [`PLAUSIBLE_SLACK`], the obstacle gets the constant-velocity prediction instead. A
    /// diverging fit (AR on a nearly singular history can predict 10⁸ m) would otherwise tell the
    /// safety check that the obstacle has left. Returns how many obstacles were replaced.
    pub fn screen(&self, predicted: &mut [Option<Vec<Pose>>], reach: &[f64], round: f64) -> usize {
        let mut replaced = 0;
        for (i, slot) in predicted.iter_mut().enumerate() {
            let Some(ahead) = slot else {
                continue;
            };
            let h = &self.history[i];
            let n = h[0].len();
            if n < 2 {
                // Absent, or just appeared: nothing to judge plausibility by.
                continue;
            }
            let step = |a: (f64, f64, f64), b: (f64, f64, f64)| {
                (b.0 - a.0).hypot(b.1 - a.1) + (b.2 - a.2).abs() * reach[i]
            };
            let at = |k: usize| (h[0][k], h[1][k], h[2][k]);
            let seen = (1..n).map(|k| step(at(k - 1), at(k))).fold(0.0, f64::max);
            let limit = PLAUSIBLE_FACTOR * seen + PLAUSIBLE_SLACK * round;
            let mut prev = at(n - 1);
            let plausible = ahead.iter().all(|p| {
                let next = (p.position.x, p.position.y, p.heading);
                let ok = step(prev, next) <= limit;
                prev = next;
                ok
            });
            if !plausible {
                replaced += 1;
                let cv = |series: &[f64]| {
                    Cv.predict(Self::recent(series), ahead.len())
                        .unwrap_or_else(|_| vec![series[series.len() - 1]; ahead.len()])
                };
                let (x, y, a) = (cv(&h[0]), cv(&h[1]), cv(&h[2]));
                for (k, p) in ahead.iter_mut().enumerate() {
                    *p = Pose {
                        position: DVec2::new(x[k], y[k]),
                        heading: a[k],
                    };
                }
            }
        }
        replaced
    }

    /// Each obstacle's predicted motion over the horizon, as an obstacle the safety check can
    /// measure against: the true motion for the oracle (`truth`, given to the oracle's loop
    /// only); otherwise the sensed pose at `t`, then the predicted ones a round apart, linear
    /// between (a [`Track`] with headings).
    pub fn futures(
        &self,
        outlines: &[Outline],
        truth: Option<Oracle<'_>>,
        sensed: &[Pose],
        predicted: &[Option<Vec<Pose>>],
        t: f64,
        round: f64,
    ) -> Vec<MovingObstacle> {
        if let (Forecast::Oracle, Some(truth)) = (self.forecast, truth) {
            return truth.obstacles().to_vec();
        }
        outlines
            .iter()
            .zip(sensed.iter().zip(predicted))
            .map(|(o, (now, ahead))| {
                let Some(ahead) = ahead else {
                    // Not there now, and the robot cannot know when it will be.
                    return o
                        .moving(Motion::new(Trajectory::Static))
                        .present_only(f64::NEG_INFINITY, f64::NEG_INFINITY);
                };
                let mut samples = vec![(t, now.position, now.heading)];
                samples.extend(
                    ahead
                        .iter()
                        .enumerate()
                        .map(|(k, p)| (t + (k + 1) as f64 * round, p.position, p.heading)),
                );
                let motion = match Track::with_headings(&samples) {
                    Ok(track) => Motion::new(Trajectory::Sampled(track)),
                    // Not finite (a predictor gone wild): hold the sensed pose.
                    Err(_) => Motion::new(Trajectory::Sampled(
                        Track::with_headings(&[
                            (t, now.position, now.heading),
                            (t + round, now.position, now.heading),
                        ])
                        .expect("a finite sensed pose"),
                    )),
                };
                o.moving(motion)
            })
            .collect()
    }
}
