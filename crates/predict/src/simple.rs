//! The cheap baselines robots actually use.

use crate::{PredictError, Predictor, check_history, check_steps};

/// Constant velocity: the last step repeats.
#[derive(Debug, Clone, Copy, Default)]
pub struct Cv;

/// Constant acceleration: the last change of step repeats.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ca;

/// The obstacle stands still at its last position.
#[derive(Debug, Clone, Copy, Default)]
pub struct Last;

/// A least-squares straight line through the whole history, extended: x_t = a + b t fitted to
/// every sample (t = 0, 1, ...), predicting a + b t for the next rounds. With two samples it is
/// constant velocity; with more it averages the velocity over the whole history (Social GAN's
/// "Linear" baseline).
#[derive(Debug, Clone, Copy, Default)]
pub struct LeastSquares;

impl Predictor for Cv {
    fn name(&self) -> &'static str {
        crate::PredictorKind::Cv.name()
    }
    fn predict(&mut self, h: &[f64], steps: usize) -> Result<Vec<f64>, PredictError> {
        check_steps(steps)?;
        check_history(h, 2)?;
        let n = h.len();
        let v = h[n - 1] - h[n - 2];
        Ok((1..=steps).map(|k| h[n - 1] + k as f64 * v).collect())
    }
}

impl Predictor for Ca {
    fn name(&self) -> &'static str {
        crate::PredictorKind::Ca.name()
    }
    fn predict(&mut self, h: &[f64], steps: usize) -> Result<Vec<f64>, PredictError> {
        check_steps(steps)?;
        check_history(h, 3)?;
        let n = h.len();
        let v = h[n - 1] - h[n - 2];
        let a = h[n - 1] - 2.0 * h[n - 2] + h[n - 3];
        Ok((1..=steps)
            .map(|k| {
                let k = k as f64;
                h[n - 1] + k * v + a * k * (k + 1.0) / 2.0
            })
            .collect())
    }
}

impl Predictor for Last {
    fn name(&self) -> &'static str {
        crate::PredictorKind::Last.name()
    }
    fn predict(&mut self, h: &[f64], steps: usize) -> Result<Vec<f64>, PredictError> {
        check_steps(steps)?;
        check_history(h, 1)?;
        Ok(vec![h[h.len() - 1]; steps])
    }
}

impl Predictor for LeastSquares {
    fn name(&self) -> &'static str {
        crate::PredictorKind::LeastSquares.name()
    }
    fn predict(&mut self, h: &[f64], steps: usize) -> Result<Vec<f64>, PredictError> {
        check_steps(steps)?;
        check_history(h, 2)?;
        // Centred on the means, which keeps the fit accurate far from the origin.
        let n = h.len() as f64;
        let t_mean = (n - 1.0) / 2.0;
        let x_mean = h.iter().sum::<f64>() / n;
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for (t, x) in h.iter().enumerate() {
            let dt = t as f64 - t_mean;
            sxy += dt * (x - x_mean);
            sxx += dt * dt;
        }
        let slope = sxy / sxx;
        Ok((1..=steps)
            .map(|k| x_mean + slope * ((n - 1.0 + k as f64) - t_mean))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ca_is_exact_for_uniform_deceleration() {
        let h: Vec<f64> = (1..=5).map(|t| -0.1 * (t * t) as f64).collect();
        let p = Ca.predict(&h, 3).unwrap();
        for (k, v) in p.iter().enumerate() {
            let t = (6 + k) as f64;
            assert!((v + 0.1 * t * t).abs() < 1e-12);
        }
    }

    #[test]
    fn linear_extends_the_least_squares_line() {
        // Through (0, 0), (1, 1), (2, 3): slope 1.5, line 4/3 + 1.5 (t - 1).
        let p = LeastSquares.predict(&[0.0, 1.0, 3.0], 2).unwrap();
        assert!((p[0] - 13.0 / 3.0).abs() < 1e-12, "{p:?}");
        assert!((p[1] - 35.0 / 6.0).abs() < 1e-12, "{p:?}");
        // Two samples: constant velocity.
        assert_eq!(
            LeastSquares.predict(&[2.0, 2.5], 2).unwrap(),
            vec![3.0, 3.5]
        );
        // Exact for a line, far from the origin.
        let h: Vec<f64> = (0..8).map(|t| 1e6 + 0.4 * t as f64).collect();
        let p = LeastSquares.predict(&h, 12).unwrap();
        for (k, v) in p.iter().enumerate() {
            assert!((v - (1e6 + 0.4 * (8 + k) as f64)).abs() < 1e-6);
        }
    }

    #[test]
    fn cv_and_last_need_enough_history() {
        assert_eq!(
            Cv.predict(&[1.0], 1),
            Err(PredictError::TooShort { needed: 2, got: 1 })
        );
        assert_eq!(
            Last.predict(&[], 1),
            Err(PredictError::TooShort { needed: 1, got: 0 })
        );
        assert_eq!(
            Last.predict(&[1.0, f64::NAN], 1),
            Err(PredictError::NonFinite { index: 1 })
        );
    }
}
