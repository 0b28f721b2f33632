//! Predicting every window and scoring it: ADE and FDE.

use crate::window::{PedestrianWindow, Protocol};
use ppide_predict::{Framing, Increments, PredictError, Predictor, PredictorKind, Settings};
use std::fmt;
use std::time::Instant;

/// What the predictor is given: the positions, or their increments (steps per frame), which it
/// predicts and which are then summed onto the last observed position.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// The coordinates as they are.
    Positions,
    /// First differences ([`Increments`]).
    Increments,
}

impl Input {
    /// Both inputs, in a fixed order.
    pub const ALL: [Input; 2] = [Input::Positions, Input::Increments];

    /// The input's name: `positions` or `increments`.
    pub fn name(self) -> &'static str {
        match self {
            Input::Positions => "positions",
            Input::Increments => "increments",
        }
    }
}

impl fmt::Display for Input {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not an input's: the error of [`Input`]'s `FromStr`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownInput(pub String);

impl fmt::Display for UnknownInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown input `{}`; one of positions, increments",
            self.0
        )
    }
}

impl std::error::Error for UnknownInput {}

impl std::str::FromStr for Input {
    type Err = UnknownInput;
    fn from_str(s: &str) -> Result<Input, UnknownInput> {
        Input::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownInput(s.to_string()))
    }
}

/// A predictor with its settings and input: one row of the benchmark.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Method {
    /// Which predictor.
    pub kind: PredictorKind,
    /// Its settings (framing, window and seed matter for BP and RBF, the order for AR).
    pub settings: Settings,
    /// Positions or increments.
    pub input: Input,
    /// How many of the most recent observed frames the predictor sees (`None`: all of them).
    pub history: Option<usize>,
}

impl Method {
    /// `kind` with the default settings, on positions.
    pub fn new(kind: PredictorKind) -> Method {
        Method {
            kind,
            settings: Settings::default(),
            input: Input::Positions,
            history: None,
        }
    }

    /// A fresh predictor for one coordinate.
    pub fn build(&self) -> Box<dyn Predictor> {
        let inner = self.kind.build(&self.settings);
        match self.input {
            Input::Positions => inner,
            Input::Increments => Box::new(Increments::new(inner)),
        }
    }

    /// The framing as the tables print it: `time` or `window 2` for the networks, empty for
    /// the others (they have none).
    pub fn framing_label(&self) -> String {
        match self.kind {
            PredictorKind::Bp | PredictorKind::Rbf => match self.settings.framing {
                Framing::Time => Framing::Time.to_string(),
                Framing::Window => format!("{} {}", Framing::Window, self.settings.window),
            },
            PredictorKind::Ar => format!("order {}", self.settings.ar_order),
            _ => String::new(),
        }
    }

    /// One line naming the method: `bp (time, increments)`, `cv (positions)`,
    /// `linear (positions, last 3)`.
    pub fn label(&self) -> String {
        let mut parts = vec![self.framing_label(), self.input.to_string()];
        if let Some(k) = self.history {
            parts.push(format!("last {k}"));
        }
        parts.retain(|p| !p.is_empty());
        format!("{} ({})", self.kind.name(), parts.join(", "))
    }
}

/// Predicts `steps` positions after `observed` (oldest first), each coordinate by its own
/// fresh predictor.
pub fn predict_track(
    method: &Method,
    observed: &[[f64; 2]],
    steps: usize,
) -> Result<Vec<[f64; 2]>, PredictError> {
    let xs: Vec<f64> = observed.iter().map(|p| p[0]).collect();
    let ys: Vec<f64> = observed.iter().map(|p| p[1]).collect();
    let px = method.build().predict(&xs, steps)?;
    let py = method.build().predict(&ys, steps)?;
    Ok(px.into_iter().zip(py).map(|(x, y)| [x, y]).collect())
}

/// The score of one method on some tracks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Pedestrian windows scored.
    pub windows: usize,
    /// Average displacement error: the mean over windows and predicted frames of the distance
    /// between predicted and true position, metres.
    pub ade: f64,
    /// Final displacement error: the mean over windows of that distance at the last predicted
    /// frame, metres.
    pub fde: f64,
    /// The median over windows of the mean distance (ADE's median), metres: the typical
    /// window, where a few diverging predictions dominate the mean.
    pub median_ade: f64,
    /// The median over windows of the final distance, metres.
    pub median_fde: f64,
    /// Time spent fitting and predicting (both coordinates of every window), microseconds.
    /// The only field that is not deterministic.
    pub fit_micros: f64,
}

impl Evaluation {
    /// Fit-and-predict time per window, microseconds.
    pub fn micros_per_window(&self) -> f64 {
        self.fit_micros / self.windows.max(1) as f64
    }
}

/// Why an evaluation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalError {
    /// There is nothing to score.
    NoWindows,
    /// A track is not `protocol.len()` points long.
    BadTrack {
        /// Its index.
        index: usize,
    },
    /// The method's history is zero or longer than the protocol observes.
    BadHistory {
        /// The history asked for.
        history: usize,
        /// Frames observed.
        observed: usize,
    },
    /// The predictor refused a window, or predicted a non-finite position.
    Predict {
        /// The pedestrian.
        id: i64,
        /// The window's first frame.
        first_frame: i64,
        /// Why (`None`: a non-finite prediction).
        error: Option<PredictError>,
    },
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::NoWindows => write!(
                f,
                "no window: no frames in which enough pedestrians are present throughout"
            ),
            EvalError::BadTrack { index } => {
                write!(f, "track {index}: not as long as the protocol's window")
            }
            EvalError::BadHistory { history, observed } => write!(
                f,
                "history: {history} frames asked for, must be 1 to the {observed} observed"
            ),
            EvalError::Predict {
                id,
                first_frame,
                error,
            } => {
                write!(f, "pedestrian {id}, window from frame {first_frame}: ")?;
                match error {
                    Some(e) => write!(f, "{e}"),
                    None => write!(f, "predicted a non-finite position"),
                }
            }
        }
    }
}

impl std::error::Error for EvalError {}

/// The median of some finite values (the mean of the middle two for an even count).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// Predicts every track's last `protocol.predicted` positions from its first
/// `protocol.observed` (or the method's most recent `history` of them) and scores them.
/// Deterministic but for `fit_micros`.
pub fn evaluate(
    method: &Method,
    tracks: &[PedestrianWindow],
    protocol: &Protocol,
) -> Result<Evaluation, EvalError> {
    if tracks.is_empty() {
        return Err(EvalError::NoWindows);
    }
    let history = method.history.unwrap_or(protocol.observed);
    if history == 0 || history > protocol.observed {
        return Err(EvalError::BadHistory {
            history,
            observed: protocol.observed,
        });
    }
    let (mut ades, mut fdes, mut micros) = (Vec::new(), Vec::new(), 0.0);
    for (index, t) in tracks.iter().enumerate() {
        if t.points.len() != protocol.len() {
            return Err(EvalError::BadTrack { index });
        }
        let (obs, truth) = t.points.split_at(protocol.observed);
        let obs = &obs[protocol.observed - history..];
        let clock = Instant::now();
        let pred = predict_track(method, obs, protocol.predicted);
        micros += clock.elapsed().as_secs_f64() * 1e6;
        let fail = |error| EvalError::Predict {
            id: t.id,
            first_frame: t.first_frame,
            error,
        };
        let pred = pred.map_err(|e| fail(Some(e)))?;
        let dist: Vec<f64> = pred
            .iter()
            .zip(truth)
            .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt())
            .collect();
        if dist.iter().any(|d| !d.is_finite()) {
            return Err(fail(None));
        }
        ades.push(dist.iter().sum::<f64>() / dist.len() as f64);
        fdes.push(dist[dist.len() - 1]);
    }
    let n = tracks.len() as f64;
    Ok(Evaluation {
        windows: tracks.len(),
        ade: ades.iter().sum::<f64>() / n,
        fde: fdes.iter().sum::<f64>() / n,
        median_ade: median(ades),
        median_fde: median(fdes),
        fit_micros: micros,
    })
}
