//! `ppide evaluate`: score a motion predictor on recorded pedestrians (docs/pedestrians.md),
//! or, with `--coverage`, the coverage of its calibrated prediction sets per lead time on
//! recordings or generated scenes (docs/coverage.md).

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

/// At most this many generated scenes in one `--coverage` run (each bounded by the
/// generator's limits and `ppide_coverage::SCENE_ROUNDS` rounds).
const MAX_SCENES: u64 = 10_000;

#[derive(Args)]
pub struct EvaluateArgs {
    /// The predictor: bp, rbf, ar, cv, ca, last or linear.
    #[arg(long, value_parser = parse_predictor)]
    predictor: PredictorKind,
    /// A recording: lines of frame, pedestrian id, x, y (metres), tab-separated. Repeat to pool
    /// several into one benchmark (UNIV is students001.txt and students003.txt).
    #[arg(long = "dataset", required_unless_present = "scenes")]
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
    /// Measure the coverage of the predictor's calibrated prediction sets per lead time
    /// instead (docs/coverage.md): online over whole --dataset recordings, or over --scenes.
    #[arg(long)]
    coverage: bool,
    /// With --coverage: the miscoverage α (0.05: sets meant to hold the truth 95% of the time).
    #[arg(long, default_value_t = ppide_coverage::DEFAULT_ALPHA, requires = "coverage")]
    alpha: f64,
    /// With --coverage: measure leads 1..K rounds ahead (default 6 on scenes, 12 on recordings).
    #[arg(long, value_name = "K", requires = "coverage")]
    leads: Option<usize>,
    /// With --coverage: use this many of Table 3's generated scenes (`ppide gen --dynamic`,
    /// seeds --scene-seed onwards, 40 rounds each) instead of recordings.
    #[arg(
        long,
        value_name = "N",
        requires = "coverage",
        conflicts_with = "datasets"
    )]
    scenes: Option<u64>,
    /// Obstacles per generated scene.
    #[arg(long, default_value_t = 10, requires = "scenes")]
    obstacles: usize,
    /// Vertices per generated scene.
    #[arg(long, default_value_t = 50, requires = "scenes")]
    vertices: usize,
    /// The first generated scene's seed.
    #[arg(long, default_value_t = 1, requires = "scenes")]
    scene_seed: u64,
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

/// The recordings named by `--dataset`, read (bounded) and parsed.
fn read_recordings(args: &EvaluateArgs) -> Result<Vec<Recording>, Failure> {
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
    Ok(recordings)
}

pub fn evaluate(args: &EvaluateArgs) -> Result<(), Failure> {
    if args.coverage {
        return coverage(args);
    }
    let recordings = read_recordings(args)?;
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

#[derive(Serialize)]
struct CoverageOutput {
    predictor: &'static str,
    alpha: f64,
    /// The recordings, or "N scenes of O obstacles / V vertices, seeds S..".
    data: Vec<String>,
    leads: Vec<ppide_coverage::LeadCoverage>,
}

/// `--coverage`: the prediction sets' coverage per lead, as one JSON object.
fn coverage(args: &EvaluateArgs) -> Result<(), Failure> {
    use ppide_coverage::{Config, CoverageError, PEDESTRIAN_LEADS, SCENE_LEADS};
    let cfg = Config {
        alpha: args.alpha,
        ..Config::default()
    };
    let bad = |e: CoverageError| match e {
        CoverageError::Conformal(_) | CoverageError::Scene(_) => Failure::input(format!("--{e}")),
        _ => Failure::input(e.to_string()),
    };
    let (data, c) = if let Some(n) = args.scenes {
        if n == 0 || n > MAX_SCENES {
            return Err(Failure::input(format!(
                "--scenes: must be 1 to {MAX_SCENES}, got {n}"
            )));
        }
        let seeds = args.scene_seed..args.scene_seed.saturating_add(n);
        let leads = args.leads.unwrap_or(SCENE_LEADS);
        let c = ppide_coverage::scenes(
            seeds.clone(),
            args.obstacles,
            args.vertices,
            args.predictor,
            leads,
            &cfg,
        )
        .map_err(bad)?;
        let label = format!(
            "{} scenes of {} obstacles / {} vertices, seeds {}..{}",
            seeds.end - seeds.start,
            args.obstacles,
            args.vertices,
            seeds.start,
            seeds.end - 1
        );
        (vec![label], c)
    } else {
        let recordings = read_recordings(args)?;
        let leads = args.leads.unwrap_or(PEDESTRIAN_LEADS);
        let c =
            ppide_coverage::recordings(&recordings, args.predictor, leads, &cfg).map_err(bad)?;
        let shown = args.datasets.iter().map(|p| p.display().to_string());
        (shown.collect(), c)
    };
    let out = CoverageOutput {
        predictor: args.predictor.name(),
        alpha: args.alpha,
        data,
        leads: c.rows(),
    };
    out!("{}", serde_json::to_string(&out).unwrap_or_default());
    Ok(())
}
