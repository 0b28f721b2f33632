//! Linear autoregression fitted by least squares (column-pivoted QR on faer).

use crate::linalg::basic_solution;
use crate::{PredictError, Predictor, check_history, check_steps};
use faer::Mat;

/// An AR(p) model with an intercept: x_t = a_1 x_{t-1} + ... + a_p x_{t-p} + c.
///
/// Linear motion, uniformly accelerated motion and uniform circular motion all satisfy such a
/// recurrence with p = 2, so AR(2) predicts the paper's three motions exactly once it has
/// three training rows (five samples). Rank-deficient fits (a straight line gives collinear
/// columns) use MATLAB's basic solution, whose prediction is the same as any other
/// least-squares solution's when the input row lies in the rows' span, as it does there.
#[derive(Debug, Clone, Copy)]
pub struct Ar {
    order: usize,
}

impl Ar {
    /// AR of order `order` (at least 1).
    pub fn new(order: usize) -> Ar {
        Ar { order }
    }

    /// The fitted coefficients [a_1, ..., a_p, c].
    pub fn fit(&self, h: &[f64]) -> Result<Vec<f64>, PredictError> {
        let p = self.order;
        if p == 0 {
            return Err(PredictError::BadParameter("order: must be at least 1"));
        }
        check_history(h, p + 1)?;
        let rows = h.len() - p;
        let a = Mat::from_fn(
            rows,
            p + 1,
            |i, j| if j < p { h[i + p - 1 - j] } else { 1.0 },
        );
        let b: Vec<f64> = h[p..].to_vec();
        Ok(basic_solution(&a, &b))
    }
}

impl Predictor for Ar {
    fn name(&self) -> &'static str {
        crate::PredictorKind::Ar.name()
    }

    fn predict(&mut self, h: &[f64], steps: usize) -> Result<Vec<f64>, PredictError> {
        check_steps(steps)?;
        let coef = self.fit(h)?;
        let p = self.order;
        let mut known = h.to_vec();
        for _ in 0..steps {
            let n = known.len();
            let next = (0..p).map(|j| coef[j] * known[n - 1 - j]).sum::<f64>() + coef[p];
            known.push(next);
        }
        Ok(known[h.len()..].to_vec())
    }
}
