//! The paper's RBF network: MATLAB's newrbe (exact design).

use crate::bp::MAX_HISTORY;
use crate::frame::Framing;
use crate::linalg::basic_solution;
use crate::{PredictError, Predictor, check_history, check_steps};
use faer::Mat;

/// The most samples [`Rbf::training_outputs`] fits exactly: one neuron per sample makes a
/// square system, so memory grows with the square of the history.
pub const MAX_EXACT_DESIGN: usize = 1024;

/// The paper's SPREAD.
pub const SPREAD: f64 = 1.0;

/// newrbe's Gaussian width: a neuron's output is 0.5 at distance SPREAD from its centre,
/// so b1 = sqrt(-ln 0.5) / SPREAD (about 0.8326 / SPREAD).
fn bias(spread: f64) -> f64 {
    (-(0.5f64).ln()).sqrt() / spread
}

/// An exact-design radial basis network, as `newrbe(P, T, SPREAD)` builds it: one Gaussian
/// neuron per training vector, centred on it, and output weights and bias solved from
/// `[W2 b2] [A1; 1] = T`.
///
/// That system has one more unknown than equations. MATLAB's `/` (mrdivide) returns the
/// column-pivoted QR *basic* solution, not the minimum-norm one; the two interpolate the
/// training targets equally but extrapolate differently, so we use the basic solution
/// (`basic_solution` in the crate-private `linalg`) to match MATLAB. newrbe applies no input
/// or output scaling, so neither do we: SPREAD is in the units of the data.
#[derive(Debug, Clone)]
pub struct Rbf {
    framing: Framing,
    window: usize,
    spread: f64,
}

/// A fitted network.
struct Fitted {
    centres: Vec<Vec<f64>>,
    weights: Vec<f64>,
    bias_out: f64,
    b1: f64,
}

impl Fitted {
    fn eval(&self, x: &[f64]) -> f64 {
        let mut y = self.bias_out;
        for (c, w) in self.centres.iter().zip(&self.weights) {
            let d2: f64 = c.iter().zip(x).map(|(a, b)| (a - b) * (a - b)).sum();
            y += w * (-(self.b1 * self.b1) * d2).exp();
        }
        y
    }
}

impl Rbf {
    /// An RBF predictor with this framing, window and spread.
    pub fn new(framing: Framing, window: usize, spread: f64) -> Rbf {
        Rbf {
            framing,
            window,
            spread,
        }
    }

    fn fit(&self, h: &[f64]) -> Result<Fitted, PredictError> {
        if !(self.spread.is_finite() && self.spread > 0.0) {
            return Err(PredictError::BadParameter(
                "spread: must be a positive number",
            ));
        }
        if self.framing == Framing::Window && self.window == 0 {
            return Err(PredictError::BadParameter("window: must be at least 1"));
        }
        check_history(h, self.framing.min_history(self.window).max(2))?;
        if h.len() > MAX_EXACT_DESIGN {
            return Err(PredictError::BadParameter(
                "history: at most 1024 samples for an exact design (one neuron each)",
            ));
        }
        let pairs = self.framing.pairs(h, self.window);
        let q = pairs.inputs.len();
        let b1 = bias(self.spread);
        let a = Mat::from_fn(q, q + 1, |row, col| {
            if col == q {
                1.0
            } else {
                let d2: f64 = pairs.inputs[col]
                    .iter()
                    .zip(&pairs.inputs[row])
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum();
                (-(b1 * b1) * d2).exp()
            }
        });
        let z = basic_solution(&a, &pairs.targets);
        Ok(Fitted {
            centres: pairs.inputs,
            weights: z[..q].to_vec(),
            bias_out: z[q],
            b1,
        })
    }

    /// The network's outputs on its own training inputs (newrbe reproduces the targets).
    pub fn training_outputs(&self, h: &[f64]) -> Result<(Vec<f64>, Vec<f64>), PredictError> {
        let f = self.fit(h)?;
        let pairs = self.framing.pairs(h, self.window);
        let outs = pairs.inputs.iter().map(|x| f.eval(x)).collect();
        Ok((outs, pairs.targets))
    }
}

impl Predictor for Rbf {
    fn name(&self) -> &'static str {
        crate::PredictorKind::Rbf.name()
    }

    /// Fits on the last [`MAX_HISTORY`] samples, as the BP network does, so that the cost
    /// (one neuron per sample, a QR of that size) stays bounded on long runs.
    fn predict(&mut self, h: &[f64], steps: usize) -> Result<Vec<f64>, PredictError> {
        check_steps(steps)?;
        check_history(h, 0)?;
        let recent = &h[h.len().saturating_sub(MAX_HISTORY)..];
        let f = self.fit(recent)?;
        let mut known = recent.to_vec();
        for _ in 0..steps {
            let x = self.framing.next_input(&known, self.window);
            known.push(f.eval(&x));
        }
        Ok(known[recent.len()..].to_vec())
    }
}
