//! `ppide predict`: try a motion predictor on your own series.

use crate::Failure;
use clap::Args;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use ppide_predict::{Framing, PredictorKind, Settings};
use serde::Serialize;

/// Parses a predictor name with the library's own list (`bp`, `rbf`, `ar`, `cv`, `ca`, `last`,
/// `linear`).
pub fn parse_predictor(name: &str) -> Result<PredictorKind, ppide_predict::UnknownPredictor> {
    name.parse()
}

/// The `--framing` parser: the library's framing names, listed in `--help` and in errors.
pub fn framing_parser() -> impl TypedValueParser<Value = Framing> {
    PossibleValuesParser::new(Framing::ALL.map(Framing::name)).try_map(|s| s.parse::<Framing>())
}

/// The options of `ppide predict`.
#[derive(Args)]
pub struct PredictArgs {
    /// The predictor: bp, rbf, ar, cv, ca, last or linear.
    #[arg(long, value_parser = parse_predictor)]
    predictor: PredictorKind,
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
    #[command(flatten)]
    network: NetworkArgs,
}

/// The networks' options (bp, rbf), the same for `ppide predict` and `ppide evaluate`.
#[derive(Args)]
pub struct NetworkArgs {
    /// Network framing (bp, rbf): window (input: the last W values) or time (input: the round
    /// number); default: time.
    #[arg(long, value_parser = framing_parser())]
    pub framing: Option<Framing>,
    /// Window length for --framing window.
    #[arg(long, default_value_t = ppide_predict::DEFAULT_WINDOW)]
    pub window: usize,
    /// Seed of the BP network's initial weights.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl NetworkArgs {
    /// The predictor settings they give (the AR order at its default).
    pub fn settings(&self) -> Settings {
        Settings {
            framing: self.framing.unwrap_or(ppide_predict::DEFAULT_FRAMING),
            window: self.window,
            seed: self.seed,
            ..Settings::default()
        }
    }
}

#[derive(Serialize)]
struct PredictOutput {
    predictor: &'static str,
    predictions: Vec<f64>,
}

/// `ppide predict`: prints the predictions as one JSON object.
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
    let settings = args.network.settings();
    let kind = args.predictor;
    let predictions = kind
        .build(&settings)
        .predict(&history, args.steps)
        .map_err(|e| Failure::input(e.to_string()))?;
    let out = PredictOutput {
        predictor: kind.name(),
        predictions,
    };
    out!("{}", serde_json::to_string(&out).unwrap_or_default());
    Ok(())
}
