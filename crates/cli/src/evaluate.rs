//! `ppide evaluate`: score a motion predictor on recorded pedestrians (docs/pedestrians.md).

use crate::Failure;
use crate::predict::{framing_parser, parse_predictor};
use clap::Args;
use ppide_pedestrians::{Input, MAX_BYTES, Method, Protocol, Recording, STANDARD};
use ppide_predict::{Framing, PredictorKind, Settings};
use serde::Serialize;
use std::io::Read;
use std::path::PathBuf;

/// At most this many `--dataset` files in one evaluation (each at most `MAX_BYTES`), checked
/// before any is read.
const MAX_DATASETS: usize = ppide_pedestrians::MAX_RECORDINGS;

#[derive(Args)]
pub struct EvaluateArgs {
    /// The predictor: bp, rbf, ar, cv, ca, last or linear.
    #[arg(long, value_parser = parse_predictor)]
    predictor: PredictorKind,
    /// A recording: lines of frame, pedestrian id, x, y (metres), tab-separated. Repeat to pool
    /// several into one benchmark (UNIV is students001.txt and students003.txt).
    #[arg(long = "dataset", required = true)]
    datasets: Vec<PathBuf>,
    /// Network framing (bp, rbf): window (input: the last W values) or time (input: the round
    /// number); default: time.
    #[arg(long, value_parser = framing_parser())]
    framing: Option<Framing>,
    /// Window length for --framing window.
    #[arg(long, default_value_t = ppide_predict::DEFAULT_WINDOW)]
    window: usize,
    /// Seed of the BP network's initial weights.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Predict the steps between frames instead of the positions, and sum them.
    #[arg(long)]
    increments: bool,
    /// Give the predictor only the last K of the 8 observed frames.
    #[arg(long, value_name = "K")]
    history: Option<usize>,
    /// Skip windows of frames with fewer pedestrians present throughout (2 is Social GAN's
    /// loader; the benchmark scores every pedestrian).
    #[arg(long, default_value_t = STANDARD.min_pedestrians)]
    min_pedestrians: usize,
}

#[derive(Serialize)]
struct EvaluateOutput {
    predictor: &'static str,
    framing: Option<String>,
    input: &'static str,
    history: usize,
    datasets: Vec<String>,
    observed: usize,
    predicted: usize,
    min_pedestrians: usize,
    scenes: usize,
    windows: usize,
    ade: f64,
    fde: f64,
    median_ade: f64,
    median_fde: f64,
    micros_per_window: f64,
}

/// Reads at most `MAX_BYTES` (plus one, to notice a larger file) of a dataset. Bytes, not
/// `plan::read_input`'s string: the parser names the line of any invalid UTF-8.
pub fn read_capped(path: &PathBuf) -> Result<Vec<u8>, Failure> {
    let shown = path.display();
    let file = std::fs::File::open(path).map_err(|e| Failure::input(format!("{shown}: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Failure::input(format!("{shown}: {e}")))?;
    if bytes.len() > MAX_BYTES {
        return Err(Failure::input(format!(
            "{shown}: larger than the limit of {MAX_BYTES} bytes"
        )));
    }
    Ok(bytes)
}

pub fn evaluate(args: &EvaluateArgs) -> Result<(), Failure> {
    if args.datasets.len() > MAX_DATASETS {
        return Err(Failure::input(format!(
            "--dataset: {} files, at most {MAX_DATASETS} accepted",
            args.datasets.len()
        )));
    }
    let mut recordings: Vec<Recording> = Vec::with_capacity(args.datasets.len());
    for path in &args.datasets {
        let bytes = read_capped(path)?;
        let rec = ppide_pedestrians::parse(&bytes)
            .map_err(|e| Failure::input(format!("{}: {e}", path.display())))?;
        recordings.push(rec);
    }
    let protocol = Protocol {
        min_pedestrians: args.min_pedestrians,
        ..STANDARD
    };
    let shown: Vec<String> = args
        .datasets
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    let w = ppide_pedestrians::windows(&recordings, &protocol)
        .map_err(|e| Failure::input(format!("{}: {e}", shown.join(", "))))?;
    let method = Method {
        kind: args.predictor,
        settings: Settings {
            framing: args.framing.unwrap_or(ppide_predict::DEFAULT_FRAMING),
            window: args.window,
            seed: args.seed,
            ..Settings::default()
        },
        input: if args.increments {
            Input::Increments
        } else {
            Input::Positions
        },
        history: args.history,
    };
    let e = ppide_pedestrians::evaluate(&method, &w.tracks, &protocol)
        .map_err(|e| Failure::input(format!("{}: {e}", shown.join(", "))))?;
    let framing = method.framing_label();
    let out = EvaluateOutput {
        predictor: method.kind.name(),
        framing: (!framing.is_empty()).then_some(framing),
        input: method.input.name(),
        history: args.history.unwrap_or(protocol.observed),
        datasets: shown,
        observed: protocol.observed,
        predicted: protocol.predicted,
        min_pedestrians: protocol.min_pedestrians,
        scenes: w.scenes,
        windows: e.windows,
        ade: e.ade,
        fde: e.fde,
        median_ade: e.median_ade,
        median_fde: e.median_fde,
        micros_per_window: e.micros_per_window(),
    };
    out!("{}", serde_json::to_string(&out).unwrap_or_default());
    Ok(())
}
