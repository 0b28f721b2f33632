//! Obstacle-motion predictors for ppide, behind one object-safe trait: [`Predictor`].
//!
//! PPIDE predicts each obstacle coordinate (x and y of a reference point, and the heading
//! where it rotates) one round ahead from its history, sampled once per round. A predictor
//! gets the history, oldest first, and returns the next `steps` values (feeding its own
//! predictions back for more than one).
//!
//! - [`Bp`]: the paper's back-propagation network as MATLAB 2012b built it: two hidden tansig
//!   layers of 6, a linear output, mapminmax scaling, Nguyen-Widrow initial weights, trained by
//!   Levenberg-Marquardt (trainlm).
//! - [`Rbf`]: the paper's comparison, MATLAB's newrbe (exact design, SPREAD = 1).
//! - [`Ar`]: least-squares linear autoregression with an intercept, exact for the paper's
//!   three motions: the honest reference for what the networks should reach.
//! - [`Cv`], [`Ca`], [`Last`]: constant velocity, constant acceleration, standing still.
//! - [`LeastSquares`]: a least-squares straight line through the whole history.
//! - [`Increments`]: any of them applied to the steps of the series instead of its values.
//!
//! [`conformal`] turns any predictor's errors into calibrated prediction sets: per lead time,
//! a radius around the predicted position meant to hold the truth with probability 1 − α,
//! computed online by adaptive conformal inference (docs/coverage.md measures it).
//!
//! ```
//! use ppide_predict::{Predictor, PredictorKind, Settings};
//!
//! let history = [0.3, 0.9, 1.5, 2.1, 2.7];
//! let mut ar = PredictorKind::Ar.build(&Settings::default());
//! let next = ar.predict(&history, 2).unwrap();
//! assert!((next[0] - 3.3).abs() < 1e-9 && (next[1] - 3.9).abs() < 1e-9);
//! ```
//!
//! Everything is deterministic for a given seed; each predictor instance owns its weights, so
//! build one per obstacle coordinate. This crate depends on no other ppide crate.

mod ar;
mod bp;
pub mod conformal;
mod frame;
mod increments;
mod linalg;
mod rbf;
mod scale;
mod simple;

pub use ar::Ar;
pub use bp::{Bp, BpTraining, LmConfig, MAX_HISTORY, StopReason};
pub use frame::{Framing, UnknownFraming};
pub use increments::Increments;
pub use rbf::{Rbf, SPREAD};
pub use simple::{Ca, Cv, Last, LeastSquares};

use std::fmt;

/// Why a prediction could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum PredictError {
    /// The history is shorter than this predictor needs.
    TooShort {
        /// Samples needed.
        needed: usize,
        /// Samples given.
        got: usize,
    },
    /// A history value is NaN or infinite.
    NonFinite {
        /// Its index.
        index: usize,
    },
    /// A parameter is out of range (zero window, zero spread, ...).
    BadParameter(&'static str),
}

impl fmt::Display for PredictError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PredictError::TooShort { needed, got } => {
                write!(f, "history: needs at least {needed} samples, got {got}")
            }
            PredictError::NonFinite { index } => {
                write!(f, "history[{index}]: not a finite number")
            }
            PredictError::BadParameter(what) => write!(f, "{what}"),
        }
    }
}

impl std::error::Error for PredictError {}

/// A one-coordinate motion predictor.
pub trait Predictor: Send {
    /// The predictor's short name (`bp`, `rbf`, `ar`, ...).
    fn name(&self) -> &'static str;

    /// The next `steps` values after `history` (oldest first, one sample per round).
    fn predict(&mut self, history: &[f64], steps: usize) -> Result<Vec<f64>, PredictError>;
}

/// The most values one `predict` call may ask for; predictions feed back into the history, so
/// memory and time grow with the steps asked.
pub const MAX_STEPS: usize = 10_000;

/// Refuses more than [`MAX_STEPS`] steps.
pub(crate) fn check_steps(steps: usize) -> Result<(), PredictError> {
    if steps > MAX_STEPS {
        return Err(PredictError::BadParameter("steps: at most 10000"));
    }
    Ok(())
}

/// Checks a history for finiteness and a minimum length.
pub(crate) fn check_history(history: &[f64], needed: usize) -> Result<(), PredictError> {
    if let Some(index) = history.iter().position(|v| !v.is_finite()) {
        return Err(PredictError::NonFinite { index });
    }
    if history.len() < needed {
        return Err(PredictError::TooShort {
            needed,
            got: history.len(),
        });
    }
    Ok(())
}

/// The predictors, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PredictorKind {
    /// [`Bp`].
    Bp,
    /// [`Rbf`].
    Rbf,
    /// [`Ar`].
    Ar,
    /// [`Cv`].
    Cv,
    /// [`Ca`].
    Ca,
    /// [`Last`].
    Last,
    /// [`LeastSquares`].
    LeastSquares,
}

impl PredictorKind {
    /// Every predictor, in a fixed order.
    pub const ALL: [PredictorKind; 7] = [
        PredictorKind::Bp,
        PredictorKind::Rbf,
        PredictorKind::Ar,
        PredictorKind::Cv,
        PredictorKind::Ca,
        PredictorKind::Last,
        PredictorKind::LeastSquares,
    ];

    /// The short name.
    pub fn name(self) -> &'static str {
        match self {
            PredictorKind::Bp => "bp",
            PredictorKind::Rbf => "rbf",
            PredictorKind::Ar => "ar",
            PredictorKind::Cv => "cv",
            PredictorKind::Ca => "ca",
            PredictorKind::Last => "last",
            PredictorKind::LeastSquares => "linear",
        }
    }

    /// A fresh predictor of this kind.
    pub fn build(self, s: &Settings) -> Box<dyn Predictor> {
        match self {
            PredictorKind::Bp => Box::new(Bp::new(s.framing, s.window, s.seed)),
            PredictorKind::Rbf => Box::new(Rbf::new(s.framing, s.window, SPREAD)),
            PredictorKind::Ar => Box::new(Ar::new(s.ar_order)),
            PredictorKind::Cv => Box::new(Cv),
            PredictorKind::Ca => Box::new(Ca),
            PredictorKind::Last => Box::new(Last),
            PredictorKind::LeastSquares => Box::new(LeastSquares),
        }
    }
}

impl fmt::Display for PredictorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a predictor's: the error of [`PredictorKind`]'s `FromStr`, which lists
/// the names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownPredictor(pub String);

impl fmt::Display for UnknownPredictor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = PredictorKind::ALL.iter().map(|k| k.name()).collect();
        write!(
            f,
            "unknown predictor `{}`; one of {}",
            self.0,
            names.join(", ")
        )
    }
}

impl std::error::Error for UnknownPredictor {}

impl std::str::FromStr for PredictorKind {
    type Err = UnknownPredictor;
    fn from_str(s: &str) -> Result<PredictorKind, UnknownPredictor> {
        PredictorKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownPredictor(s.to_string()))
    }
}

/// Settings shared by the learned predictors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// How a history becomes training pairs (BP and RBF).
    pub framing: Framing,
    /// The window length for [`Framing::Window`].
    pub window: usize,
    /// The seed of the BP network's initial weights.
    pub seed: u64,
    /// The order of the AR predictor.
    pub ar_order: usize,
}

/// The default framing of the networks (chosen by the comparison in docs/predictors.md).
pub const DEFAULT_FRAMING: Framing = Framing::Time;
/// The default window length.
pub const DEFAULT_WINDOW: usize = 2;
/// The default AR order (with an intercept: exact for the paper's three motions).
pub const DEFAULT_AR_ORDER: usize = 2;

impl Default for Settings {
    fn default() -> Self {
        Settings {
            framing: DEFAULT_FRAMING,
            window: DEFAULT_WINDOW,
            seed: 1,
            ar_order: DEFAULT_AR_ORDER,
        }
    }
}
