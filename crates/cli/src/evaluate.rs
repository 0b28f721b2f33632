//! `ppide evaluate`: score a motion predictor on recorded pedestrians (docs/pedestrians.md),
//! or, with `--coverage`, the coverage of its calibrated prediction sets per lead time on
//! recordings or generated scenes (docs/coverage.md).

use crate::Failure;
use crate::predict::{NetworkArgs, parse_predictor};
use clap::{Args, ValueEnum};
use ppide_pedestrians::{BENCHMARKS, Input, MAX_BYTES, Method, Protocol, Recording, STANDARD};
use ppide_predict::PredictorKind;
use serde::Serialize;
use std::io::Read;
use std::path::PathBuf;

/// At most this many `--dataset` files in one evaluation (each at most `MAX_BYTES`), checked
/// before any is read.
const MAX_DATASETS: usize = ppide_pedestrians::MAX_RECORDINGS;

/// At most this many generated scenes in one `--coverage` run (each bounded by the
/// generator's limits and `ppide_coverage::SCENE_ROUNDS` rounds).
const MAX_SCENES: u64 = 10_000;

/// The options of `ppide evaluate`.
#[derive(Args)]
pub struct EvaluateArgs {
    /// The predictor: bp, rbf, ar, cv, ca, last or linear.
    #[arg(long, value_parser = parse_predictor)]
    predictor: PredictorKind,
    /// A recording: lines of frame, pedestrian id, x, y (metres), tab-separated. Repeat to pool
    /// several into one benchmark (UNIV is students001.txt and students003.txt).
    #[arg(
        long = "dataset",
        required_unless_present_any = ["benchmark", "scenes"],
        conflicts_with = "benchmark"
    )]
    datasets: Vec<PathBuf>,
    /// A standard ETH/UCY benchmark, from the recordings built into ppide (or --data): one
    /// JSON line; `all` prints each of the five, then their average (as the published tables
    /// average over the benchmarks).
    #[arg(long, value_enum)]
    benchmark: Option<Benchmark>,
    /// With --benchmark: read the recordings from this folder (files named as in
    /// data/eth-ucy) instead of the built-in copies.
    #[arg(long, value_name = "DIR", requires = "benchmark")]
    data: Option<PathBuf>,
    #[command(flatten)]
    network: NetworkArgs,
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

/// The standard ETH/UCY test sets (`ppide_pedestrians::BENCHMARKS`, in that order), or all.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
pub enum Benchmark {
    /// ETH: biwi_eth.txt.
    Eth,
    /// HOTEL: biwi_hotel.txt.
    Hotel,
    /// UNIV: students001.txt and students003.txt, pooled.
    Univ,
    /// ZARA1: crowds_zara01.txt.
    Zara1,
    /// ZARA2: crowds_zara02.txt.
    Zara2,
    /// Each of the five, then their average.
    All,
}

/// The ETH/UCY recordings, built into the binary (2.4 MB) so that `--benchmark` works from any
/// folder after `cargo install`; they keep their own terms (data/eth-ucy/README.md).
const BUNDLED: [(&str, &[u8]); 6] = [
    (
        "biwi_eth.txt",
        include_bytes!("../../../data/eth-ucy/biwi_eth.txt"),
    ),
    (
        "biwi_hotel.txt",
        include_bytes!("../../../data/eth-ucy/biwi_hotel.txt"),
    ),
    (
        "crowds_zara01.txt",
        include_bytes!("../../../data/eth-ucy/crowds_zara01.txt"),
    ),
    (
        "crowds_zara02.txt",
        include_bytes!("../../../data/eth-ucy/crowds_zara02.txt"),
    ),
    (
        "students001.txt",
        include_bytes!("../../../data/eth-ucy/students001.txt"),
    ),
    (
        "students003.txt",
        include_bytes!("../../../data/eth-ucy/students003.txt"),
    ),
];

/// A benchmark's name and files.
fn benchmark_files(index: usize) -> (String, &'static [&'static str]) {
    let (name, files) = BENCHMARKS[index];
    (name.to_lowercase(), files)
}

#[derive(Serialize)]
struct EvaluateOutput {
    benchmark: Option<String>,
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

/// The average over the benchmarks of `--benchmark all`.
#[derive(Serialize)]
struct AverageOutput {
    benchmark: &'static str,
    predictor: &'static str,
    framing: Option<String>,
    input: &'static str,
    history: usize,
    benchmarks: Vec<String>,
    windows: usize,
    ade: f64,
    fde: f64,
}

/// Recordings to pool, each with the name shown for it.
type Sources = Vec<(String, Vec<u8>)>;

/// The recordings of benchmark `index`: built in, or read from `data`.
fn benchmark_sources(index: usize, data: Option<&PathBuf>) -> Result<Sources, Failure> {
    let (_, files) = benchmark_files(index);
    files
        .iter()
        .map(|f| match data {
            Some(dir) => {
                let path = dir.join(f);
                Ok((path.display().to_string(), read_capped(&path)?))
            }
            None => BUNDLED
                .iter()
                .find(|(name, _)| name == f)
                .map(|(name, bytes)| (name.to_string(), bytes.to_vec()))
                .ok_or_else(|| Failure::input(format!("benchmark: {f} is not built in"))),
        })
        .collect()
}

/// What `ppide evaluate` prints: one JSON line, or with `--benchmark all` one per benchmark
/// and their average.
pub fn evaluate_lines(args: &EvaluateArgs) -> Result<Vec<String>, Failure> {
    let Some(benchmark) = args.benchmark else {
        let out = evaluate_sources(args, None, &read_datasets(args)?)?;
        return Ok(vec![serde_json::to_string(&out).unwrap_or_default()]);
    };
    let chosen: Vec<usize> = match benchmark {
        Benchmark::All => (0..BENCHMARKS.len()).collect(),
        one => vec![one as usize],
    };
    let mut lines = Vec::new();
    let mut each = Vec::new();
    for &index in &chosen {
        let sources = benchmark_sources(index, args.data.as_ref())?;
        let out = evaluate_sources(args, Some(benchmark_files(index).0), &sources)?;
        lines.push(serde_json::to_string(&out).unwrap_or_default());
        each.push(out);
    }
    if benchmark == Benchmark::All {
        let n = each.len() as f64;
        let first = &each[0];
        let average = AverageOutput {
            benchmark: "average",
            predictor: first.predictor,
            framing: first.framing.clone(),
            input: first.input,
            history: first.history,
            benchmarks: each.iter().filter_map(|e| e.benchmark.clone()).collect(),
            windows: each.iter().map(|e| e.windows).sum(),
            ade: each.iter().map(|e| e.ade).sum::<f64>() / n,
            fde: each.iter().map(|e| e.fde).sum::<f64>() / n,
        };
        lines.push(serde_json::to_string(&average).unwrap_or_default());
    }
    Ok(lines)
}

/// `ppide evaluate`: prints [`evaluate_lines`], or with `--coverage` the coverage.
pub fn evaluate(args: &EvaluateArgs) -> Result<(), Failure> {
    if args.coverage {
        return coverage(args);
    }
    for line in evaluate_lines(args)? {
        out!("{line}");
    }
    Ok(())
}

/// The recordings of `sources`, parsed.
fn parse_sources(sources: &Sources) -> Result<Vec<Recording>, Failure> {
    sources
        .iter()
        .map(|(name, bytes)| {
            ppide_pedestrians::parse(bytes).map_err(|e| Failure::input(format!("{name}: {e}")))
        })
        .collect()
}

/// The files named by `--dataset` (bounded in number and size), read whole.
fn read_datasets(args: &EvaluateArgs) -> Result<Sources, Failure> {
    if args.datasets.len() > MAX_DATASETS {
        return Err(Failure::input(format!(
            "--dataset: {} files, at most {MAX_DATASETS} accepted",
            args.datasets.len()
        )));
    }
    args.datasets
        .iter()
        .map(|p| Ok((p.display().to_string(), read_capped(p)?)))
        .collect()
}

/// The recordings named by `--dataset`, parsed.
fn read_recordings(args: &EvaluateArgs) -> Result<Vec<Recording>, Failure> {
    parse_sources(&read_datasets(args)?)
}

/// One evaluation of the predictor of `args` on pooled recordings.
fn evaluate_sources(
    args: &EvaluateArgs,
    benchmark: Option<String>,
    sources: &Sources,
) -> Result<EvaluateOutput, Failure> {
    let recordings = parse_sources(sources)?;
    let protocol = Protocol {
        min_pedestrians: args.min_pedestrians,
        ..STANDARD
    };
    let shown: Vec<String> = sources.iter().map(|(name, _)| name.clone()).collect();
    let w = ppide_pedestrians::windows(&recordings, &protocol)
        .map_err(|e| Failure::input(format!("{}: {e}", shown.join(", "))))?;
    let method = Method {
        kind: args.predictor,
        settings: args.network.settings(),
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
    Ok(EvaluateOutput {
        benchmark,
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
    })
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
