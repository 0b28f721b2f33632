//! The paper's BP network, as MATLAB 2012b's Neural Network Toolbox builds and trains it.

use crate::frame::Framing;
use crate::linalg::spd_solve;
use crate::scale::MapMinMax;
use crate::{PredictError, Predictor, check_history, check_steps};
use faer::Mat;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Neurons in the first hidden layer (the paper's S1).
pub(crate) const S1: usize = 6;
/// Neurons in the second hidden layer (the paper's S2).
pub(crate) const S2: usize = 6;
/// tansig's active input range, to which Nguyen-Widrow maps the inputs' range.
const ACTIVE_RANGE: (f64, f64) = (-2.0, 2.0);
/// At most this many of the most recent samples are used for training each round, so that the
/// cost per round stays bounded on long runs. Measured on a smooth test series: trainlm stops
/// (min_grad) after 5 epochs with 5-8 samples, 10 with 12, 24 with 16 and 583 with 24, so 12
/// keeps one fit-and-predict near 0.13 ms (docs/performance.md).
pub const MAX_HISTORY: usize = 12;

/// trainlm's parameters (MATLAB's defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmConfig {
    /// Maximum epochs.
    pub epochs: usize,
    /// Stop when the MSE is at or below this. MATLAB's default 0 is kept: with fewer samples
    /// than weights the network interpolates, and `min_grad` ends the training.
    pub goal: f64,
    /// Stop when the gradient norm falls below this.
    pub min_grad: f64,
    /// Initial damping.
    pub mu: f64,
    /// Damping factor after an accepted step.
    pub mu_dec: f64,
    /// Damping factor after a rejected step.
    pub mu_inc: f64,
    /// Stop when the damping exceeds this.
    pub mu_max: f64,
}

impl Default for LmConfig {
    fn default() -> Self {
        LmConfig {
            epochs: 1000,
            goal: 0.0,
            min_grad: 1e-7,
            mu: 1e-3,
            mu_dec: 0.1,
            mu_inc: 10.0,
            mu_max: 1e10,
        }
    }
}

/// Why training stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The epoch limit.
    Epochs,
    /// The MSE reached the goal.
    Goal,
    /// The gradient fell below `min_grad`.
    MinGrad,
    /// The damping exceeded `mu_max`: no step lowers the error any more.
    MuMax,
}

/// The record of one training run (the data of the paper's Fig. 6).
#[derive(Debug, Clone, PartialEq)]
pub struct BpTraining {
    /// MSE (in the scaled target units) before training and after every epoch.
    pub mse: Vec<f64>,
    /// Why training stopped.
    pub stop: StopReason,
}

/// An r-S1-S2-1 network's weights, flattened: W1 (S1×r, row-major), b1, W2
/// (S2×S1), b2, W3 (1×S2), b3.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Net {
    r: usize,
    w: Vec<f64>,
}

impl Net {
    fn n_params(r: usize) -> usize {
        S1 * r + S1 + S2 * S1 + S2 + S2 + 1
    }

    /// Nguyen-Widrow initial weights (MATLAB's initnw) for the hidden layers, uniform [-1, 1]
    /// for the linear output layer.
    pub fn nguyen_widrow(r: usize, rng: &mut ChaCha8Rng) -> Net {
        let mut w = Vec::with_capacity(Net::n_params(r));
        for (s, inputs) in [(S1, r), (S2, S1)] {
            let w_mag = 0.7 * (s as f64).powf(1.0 / inputs as f64);
            let mut rows = Vec::with_capacity(s);
            for _ in 0..s {
                let row = loop {
                    let row: Vec<f64> = (0..inputs).map(|_| rng.random_range(-1.0..=1.0)).collect();
                    let norm = row.iter().map(|v| v * v).sum::<f64>().sqrt();
                    if norm > 0.0 {
                        break row
                            .into_iter()
                            .map(|v| v / norm * w_mag)
                            .collect::<Vec<_>>();
                    }
                };
                rows.push(row);
            }
            let biases: Vec<f64> = (0..s)
                .map(|k| {
                    let lin = if s == 1 {
                        0.0
                    } else {
                        -1.0 + 2.0 * k as f64 / (s - 1) as f64
                    };
                    w_mag * lin * rows[k][0].signum()
                })
                .collect();
            // Net inputs of [-1, 1] are mapped to the active range; the layer's inputs are
            // already in [-1, 1] (mapminmax, or tansig outputs), so no input-range scaling.
            let x = 0.5 * (ACTIVE_RANGE.1 - ACTIVE_RANGE.0);
            let y = 0.5 * (ACTIVE_RANGE.1 + ACTIVE_RANGE.0);
            for row in &rows {
                w.extend(row.iter().map(|v| v * x));
            }
            w.extend(biases.iter().map(|b| b * x + y));
        }
        w.extend((0..=S2).map(|_| rng.random_range(-1.0..=1.0)));
        Net { r, w }
    }

    /// The output for input `x`; with `jac`, also dy/dw for every weight (back-propagation).
    pub fn eval(&self, x: &[f64], jac: Option<&mut [f64]>) -> f64 {
        let r = self.r;
        let w = &self.w;
        let (o_b1, o_w2) = (S1 * r, S1 * r + S1);
        let (o_b2, o_w3) = (o_w2 + S2 * S1, o_w2 + S2 * S1 + S2);
        let o_b3 = o_w3 + S2;
        let mut a1 = [0.0; S1];
        for k in 0..S1 {
            let z: f64 = (0..r).map(|i| w[k * r + i] * x[i]).sum::<f64>() + w[o_b1 + k];
            a1[k] = z.tanh();
        }
        let mut a2 = [0.0; S2];
        for j in 0..S2 {
            let z: f64 = (0..S1).map(|k| w[o_w2 + j * S1 + k] * a1[k]).sum::<f64>() + w[o_b2 + j];
            a2[j] = z.tanh();
        }
        let y = (0..S2).map(|j| w[o_w3 + j] * a2[j]).sum::<f64>() + w[o_b3];
        if let Some(g) = jac {
            g[o_b3] = 1.0;
            let mut d2 = [0.0; S2];
            for j in 0..S2 {
                g[o_w3 + j] = a2[j];
                d2[j] = w[o_w3 + j] * (1.0 - a2[j] * a2[j]);
                g[o_b2 + j] = d2[j];
                for k in 0..S1 {
                    g[o_w2 + j * S1 + k] = d2[j] * a1[k];
                }
            }
            for k in 0..S1 {
                let d1 = (0..S2).map(|j| d2[j] * w[o_w2 + j * S1 + k]).sum::<f64>()
                    * (1.0 - a1[k] * a1[k]);
                g[o_b1 + k] = d1;
                for i in 0..r {
                    g[k * r + i] = d1 * x[i];
                }
            }
        }
        y
    }

    fn mse(&self, xs: &[Vec<f64>], ts: &[f64]) -> f64 {
        xs.iter()
            .zip(ts)
            .map(|(x, t)| (t - self.eval(x, None)).powi(2))
            .sum::<f64>()
            / ts.len() as f64
    }

    /// Levenberg-Marquardt training (MATLAB's trainlm). Every accepted step strictly lowers
    /// the MSE.
    pub fn train_lm(&mut self, xs: &[Vec<f64>], ts: &[f64], cfg: &LmConfig) -> BpTraining {
        let (n, p) = (ts.len(), self.w.len());
        let mut mse = self.mse(xs, ts);
        let mut curve = vec![mse];
        let mut mu = cfg.mu;
        let mut jac = Mat::<f64>::zeros(n, p);
        let mut row = vec![0.0; p];
        let mut e = vec![0.0; n];
        let stop = |curve: Vec<f64>, stop: StopReason| BpTraining { mse: curve, stop };
        for _ in 0..cfg.epochs {
            if mse <= cfg.goal {
                return stop(curve, StopReason::Goal);
            }
            self.jacobian(xs, ts, &mut jac, &mut row, &mut e);
            let jte = transpose_times(&jac, &e);
            // Gradient of the sum of squared errors: 2 J^T e.
            let grad = 2.0 * jte.iter().map(|g| g.powi(2)).sum::<f64>().sqrt();
            if grad < cfg.min_grad {
                return stop(curve, StopReason::MinGrad);
            }
            let normal = Normal::new(&jac, jte);
            // Raise the damping until a step lowers the MSE.
            loop {
                if let Some(dx) = normal.step(&jac, &e, mu) {
                    let old = self.w.clone();
                    for (w, d) in self.w.iter_mut().zip(&dx) {
                        *w += d;
                    }
                    let new_mse = self.mse(xs, ts);
                    if new_mse < mse {
                        mse = new_mse;
                        mu = (mu * cfg.mu_dec).max(1e-20);
                        break;
                    }
                    self.w = old;
                }
                mu *= cfg.mu_inc;
                if mu > cfg.mu_max {
                    return stop(curve, StopReason::MuMax);
                }
            }
            curve.push(mse);
        }
        stop(curve, StopReason::Epochs)
    }

    /// The Jacobian of the outputs by the weights (a row per sample) into `jac`, and the
    /// errors into `e`.
    fn jacobian(
        &self,
        xs: &[Vec<f64>],
        ts: &[f64],
        jac: &mut Mat<f64>,
        row: &mut [f64],
        e: &mut [f64],
    ) {
        for (i, (x, t)) in xs.iter().zip(ts).enumerate() {
            e[i] = t - self.eval(x, Some(row));
            for (j, v) in row.iter().enumerate() {
                jac[(i, j)] = *v;
            }
        }
    }
}

/// J^T v.
fn transpose_times(jac: &Mat<f64>, v: &[f64]) -> Vec<f64> {
    (0..jac.ncols())
        .map(|j| (0..jac.nrows()).map(|i| jac[(i, j)] * v[i]).sum())
        .collect()
}

/// One epoch's normal equations, for every damping tried in it.
struct Normal {
    /// J J^T (n × n).
    jjt: Mat<f64>,
    /// J^T J (p × p), when there are at least as many samples as weights.
    jtj: Option<Mat<f64>>,
    /// J^T e.
    jte: Vec<f64>,
}

impl Normal {
    fn new(jac: &Mat<f64>, jte: Vec<f64>) -> Normal {
        let (n, p) = (jac.nrows(), jac.ncols());
        Normal {
            jjt: jac * jac.transpose(),
            jtj: (n >= p).then(|| jac.transpose() * jac),
            jte,
        }
    }

    /// The step (J^T J + mu I)^-1 J^T e; `None` when the system is singular. With fewer samples
    /// than weights it solves the n×n system of the identity
    /// (J^T J + mu I)^-1 J^T = J^T (J J^T + mu I)^-1.
    fn step(&self, jac: &Mat<f64>, e: &[f64], mu: f64) -> Option<Vec<f64>> {
        let damped = |m: &Mat<f64>| {
            Mat::from_fn(m.nrows(), m.ncols(), |i, j| {
                m[(i, j)] + if i == j { mu } else { 0.0 }
            })
        };
        match &self.jtj {
            None => spd_solve(&damped(&self.jjt), e).map(|s| transpose_times(jac, &s)),
            Some(jtj) => spd_solve(&damped(jtj), &self.jte),
        }
    }
}

/// The paper's BP predictor: an r-6-6-1 tansig/tansig/purelin network, mapminmax scaling,
/// Nguyen-Widrow initial weights from the seed, Levenberg-Marquardt training, retrained every
/// call on the last [`MAX_HISTORY`] samples.
///
/// No warm start: every call trains from the seed's initial weights, so a round's prediction
/// depends only on the history and the seed (reproducible, and one bad round does not poison
/// the next).
#[derive(Debug, Clone)]
pub struct Bp {
    framing: Framing,
    window: usize,
    seed: u64,
    /// Training parameters.
    pub config: LmConfig,
    last: Option<BpTraining>,
}

impl Bp {
    /// Neurons in the two hidden layers (the paper's S1 and S2).
    pub const HIDDEN: [usize; 2] = [S1, S2];

    /// A BP predictor.
    pub fn new(framing: Framing, window: usize, seed: u64) -> Bp {
        Bp {
            framing,
            window,
            seed,
            config: LmConfig::default(),
            last: None,
        }
    }

    /// The training record of the last prediction.
    pub fn last_training(&self) -> Option<&BpTraining> {
        self.last.as_ref()
    }
}

impl Predictor for Bp {
    fn name(&self) -> &'static str {
        crate::PredictorKind::Bp.name()
    }

    fn predict(&mut self, h: &[f64], steps: usize) -> Result<Vec<f64>, PredictError> {
        check_steps(steps)?;
        if self.framing == Framing::Window && self.window == 0 {
            return Err(PredictError::BadParameter("window: must be at least 1"));
        }
        if self.framing.min_history(self.window) > MAX_HISTORY {
            return Err(PredictError::BadParameter(
                "window: at most 11 (it trains on the last 12 samples)",
            ));
        }
        check_history(h, self.framing.min_history(self.window).max(2))?;
        let recent = &h[h.len().saturating_sub(MAX_HISTORY)..];
        let pairs = self.framing.pairs(recent, self.window);
        let in_scale: Vec<MapMinMax> = (0..pairs.dim)
            .map(|d| MapMinMax::fit(pairs.inputs.iter().map(|x| x[d])))
            .collect();
        let out_scale = MapMinMax::fit(pairs.targets.iter().copied());
        let scale_in =
            |x: &[f64]| -> Vec<f64> { x.iter().zip(&in_scale).map(|(v, s)| s.apply(*v)).collect() };
        let xs: Vec<Vec<f64>> = pairs.inputs.iter().map(|x| scale_in(x)).collect();
        let ts: Vec<f64> = pairs.targets.iter().map(|t| out_scale.apply(*t)).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut net = Net::nguyen_widrow(pairs.dim, &mut rng);
        self.last = Some(net.train_lm(&xs, &ts, &self.config));
        let mut known = recent.to_vec();
        for _ in 0..steps {
            let x = scale_in(&self.framing.next_input(&known, self.window));
            known.push(out_scale.reverse(net.eval(&x, None)));
        }
        Ok(known[recent.len()..].to_vec())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bp_jacobian_equals_finite_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for r in [1, 2, 4] {
            let net = Net::nguyen_widrow(r, &mut rng);
            let x: Vec<f64> = (0..r).map(|i| 0.3 - 0.4 * i as f64).collect();
            let mut jac = vec![0.0; net.w.len()];
            net.eval(&x, Some(&mut jac));
            for k in 0..jac.len() {
                let h = 1e-6;
                let mut plus = net.clone();
                let mut w = net.w.clone();
                w[k] += h;
                plus.w.copy_from_slice(&w);
                let mut minus = net.clone();
                w[k] -= 2.0 * h;
                minus.w.copy_from_slice(&w);
                let fd = (plus.eval(&x, None) - minus.eval(&x, None)) / (2.0 * h);
                let scale = jac[k].abs().max(1e-3);
                assert!(
                    (fd - jac[k]).abs() / scale < 1e-6,
                    "r={r} weight {k}: analytic {} vs finite difference {fd}",
                    jac[k]
                );
            }
        }
    }

    #[test]
    fn every_accepted_lm_step_lowers_the_mse_and_training_stops_for_a_reason() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let xs: Vec<Vec<f64>> = (0..5).map(|i| vec![-1.0 + 0.5 * i as f64]).collect();
        let ts: Vec<f64> = xs.iter().map(|x| (2.0 * x[0]).sin()).collect();
        let mut net = Net::nguyen_widrow(1, &mut rng);
        let tr = net.train_lm(&xs, &ts, &LmConfig::default());
        assert!(tr.mse.windows(2).all(|w| w[1] < w[0]), "{:?}", tr.mse);
        assert!(
            tr.mse.len() - 1 < 1000,
            "interpolating 5 points takes far fewer than 1000 epochs"
        );
        assert!(matches!(
            tr.stop,
            StopReason::MinGrad | StopReason::Goal | StopReason::MuMax
        ));
        assert!(*tr.mse.last().unwrap() < 1e-12, "{:?}", tr.mse);
        // With an epoch limit of 2 the reason is the limit.
        let mut net = Net::nguyen_widrow(1, &mut ChaCha8Rng::seed_from_u64(5));
        let cfg = LmConfig {
            epochs: 2,
            ..LmConfig::default()
        };
        assert_eq!(net.train_lm(&xs, &ts, &cfg).stop, StopReason::Epochs);
    }
}
