//! Turning a history into training pairs.

use std::fmt;
use std::str::FromStr;

/// How a history becomes (input, target) pairs for a network.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Framing {
    /// Input: the last `w` values; target: the next one.
    Window,
    /// Input: the round number (1 for the oldest sample); target: the value.
    Time,
}

impl Framing {
    /// Both framings, in a fixed order.
    pub const ALL: [Framing; 2] = [Framing::Window, Framing::Time];

    /// The framing's name: `window` or `time`.
    pub fn name(self) -> &'static str {
        match self {
            Framing::Window => "window",
            Framing::Time => "time",
        }
    }
}

impl fmt::Display for Framing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a framing's: the error of [`Framing`]'s `FromStr`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownFraming(pub String);

impl fmt::Display for UnknownFraming {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown framing `{}`; one of window, time", self.0)
    }
}

impl std::error::Error for UnknownFraming {}

impl FromStr for Framing {
    type Err = UnknownFraming;
    fn from_str(s: &str) -> Result<Framing, UnknownFraming> {
        Framing::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownFraming(s.to_string()))
    }
}

/// Training pairs: inputs (each of length `dim`) and targets.
pub(crate) struct Pairs {
    pub dim: usize,
    pub inputs: Vec<Vec<f64>>,
    pub targets: Vec<f64>,
}

impl Framing {
    /// The fewest samples this framing needs for one training pair.
    pub(crate) fn min_history(self, window: usize) -> usize {
        match self {
            Framing::Window => window.saturating_add(1),
            Framing::Time => 1,
        }
    }

    /// The training pairs of a history.
    pub(crate) fn pairs(self, history: &[f64], window: usize) -> Pairs {
        match self {
            Framing::Window => Pairs {
                dim: window,
                inputs: (window..history.len())
                    .map(|i| history[i - window..i].to_vec())
                    .collect(),
                targets: history[window..].to_vec(),
            },
            Framing::Time => Pairs {
                dim: 1,
                inputs: (0..history.len()).map(|i| vec![(i + 1) as f64]).collect(),
                targets: history.to_vec(),
            },
        }
    }

    /// The input that predicts the value after `known` (the history so far, predictions
    /// appended).
    pub(crate) fn next_input(self, known: &[f64], window: usize) -> Vec<f64> {
        match self {
            Framing::Window => known[known.len() - window..].to_vec(),
            Framing::Time => vec![(known.len() + 1) as f64],
        }
    }
}
