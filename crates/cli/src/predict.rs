//! `ppide predict`: try a motion predictor on your own series.

use crate::Failure;
use clap::{Args, ValueEnum};
use ppide_predict::{Framing, PredictorKind, Settings};
use serde::Serialize;

/// The predictors, as named on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum PredictorName {
    /// The paper's BP network (Levenberg-Marquardt).
    Bp,
    /// The paper's RBF network (newrbe, SPREAD = 1).
    Rbf,
    /// Linear autoregression, least squares.
    Ar,
    /// Constant velocity.
    Cv,
    /// Constant acceleration.
    Ca,
    /// The last value (standing still).
    Last,
}

impl PredictorName {
    /// The library's kind.
    pub fn kind(self) -> PredictorKind {
        match self {
            PredictorName::Bp => PredictorKind::Bp,
            PredictorName::Rbf => PredictorKind::Rbf,
            PredictorName::Ar => PredictorKind::Ar,
            PredictorName::Cv => PredictorKind::Cv,
            PredictorName::Ca => PredictorKind::Ca,
            PredictorName::Last => PredictorKind::Last,
        }
    }
}

/// How the networks see the history.
#[derive(Clone, Copy, ValueEnum)]
pub enum FramingName {
    /// Input: the last W values.
    Window,
    /// Input: the round number.
    Time,
}

#[derive(Args)]
pub struct PredictArgs {
    /// The predictor.
    #[arg(long, value_enum)]
    predictor: PredictorName,
    /// The series, oldest first, comma-separated (one sample per round).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    history: Vec<String>,
    /// How many values to predict.
    #[arg(long, default_value_t = 1)]
    steps: usize,
    /// Network framing (bp, rbf); default: time.
    #[arg(long, value_enum)]
    framing: Option<FramingName>,
    /// Window length for --framing window.
    #[arg(long, default_value_t = ppide_predict::DEFAULT_WINDOW)]
    window: usize,
    /// Seed of the BP network's initial weights.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

#[derive(Serialize)]
struct PredictOutput {
    predictor: &'static str,
    predictions: Vec<f64>,
}

pub fn predict(args: &PredictArgs) -> Result<(), Failure> {
    let history: Vec<f64> = args
        .history
        .iter()
        .enumerate()
        .map(|(i, s)| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| Failure::input(format!("history[{i}]: `{s}` is not a number")))
        })
        .collect::<Result<_, _>>()?;
    let settings = Settings {
        framing: match args.framing {
            None => ppide_predict::DEFAULT_FRAMING,
            Some(FramingName::Window) => Framing::Window,
            Some(FramingName::Time) => Framing::Time,
        },
        window: args.window,
        seed: args.seed,
        ..Settings::default()
    };
    let kind = args.predictor.kind();
    let predictions = kind
        .build(&settings)
        .predict(&history, args.steps)
        .map_err(|e| Failure::input(e.to_string()))?;
    let out = PredictOutput {
        predictor: kind.name(),
        predictions,
    };
    println!("{}", serde_json::to_string(&out).unwrap_or_default());
    Ok(())
}
