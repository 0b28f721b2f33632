//! `cargo xtask pedestrians`: our predictors on the ETH/UCY pedestrians (docs/pedestrians.md)
//! and one picture of a scene (docs/images/pedestrians-scene.svg).
//!
//! The file has three tiers. The fast part (protocol, published figures, the kinematic
//! baselines, the constant-velocity comparison, the history sweep, the picture's caption) is
//! plain arithmetic: `cargo test` regenerates and compares it. The AR and RBF section between
//! its markers needs least squares on every window (seconds in release, minutes in a debug
//! build): `--check` and `--quick` regenerate it, `cargo test` keeps it. The slow section (the
//! BP rows, which take minutes, and every fit time, which is measured and so differs from run
//! to run) only the full run rewrites. The checks compare numbers to within one unit in their
//! last printed digit (`crate::fresh`), as `tables --check` does: AR, RBF and BP go through
//! faer, whose SIMD path depends on the CPU. A diverging AR or RBF figure (1e100 m) may still
//! differ by more on another CPU; then `--check` fails there and `--quick` rewrites it.

use ppide_geometry::DVec2;
use ppide_pedestrians::{
    BENCHMARKS, Evaluation, Input, MAX_BYTES, MAX_LINES, MAX_RECORDINGS, MAX_WINDOWS, Method,
    Protocol, Recording, SOCIAL_GAN, STANDARD, Track, evaluate, parse, predict_track, windows,
};
use ppide_predict::{Framing, PredictorKind, Settings};
use ppide_viz::Frame;
use std::fmt::Write;

/// Where the results go, relative to the workspace root.
pub const PEDESTRIANS_PATH: &str = "docs/pedestrians.md";
/// The picture.
pub const PICTURE_PATH: &str = "docs/images/pedestrians-scene.svg";
/// Where the recordings are.
pub const DATA_DIR: &str = "data/eth-ucy";
/// Marks the start of the AR and RBF section, which `cargo test` keeps as it is.
pub const MEDIUM_BEGIN: &str = "<!-- AR and RBF: begin (checked by `cargo xtask pedestrians --check`, not by `cargo test`) -->";
/// Marks its end.
pub const MEDIUM_END: &str = "<!-- AR and RBF: end -->";
/// Marks the start of the slow section, which `--check` and `--quick` keep as it is.
pub const SLOW_BEGIN: &str = "<!-- slow section: begin (BP rows and fit times; rewritten by `cargo xtask pedestrians` only) -->";
/// Marks its end.
pub const SLOW_END: &str = "<!-- slow section: end -->";

/// One benchmark: its recordings cut into windows under both protocols.
pub struct Benchmark {
    /// ETH, HOTEL, UNIV, ZARA1 or ZARA2.
    pub name: &'static str,
    /// Its files in data/eth-ucy.
    pub files: &'static [&'static str],
    /// Windows under [`STANDARD`].
    pub tracks: Vec<Track>,
    /// Scenes (windows of frames) under [`STANDARD`].
    pub scenes: usize,
    /// Windows under [`SOCIAL_GAN`].
    pub sgan_tracks: Vec<Track>,
    /// Scenes under [`SOCIAL_GAN`].
    pub sgan_scenes: usize,
}

/// Reads and cuts the five benchmarks from data/eth-ucy.
pub fn load() -> Result<Vec<Benchmark>, String> {
    let dir = crate::workspace_root().join(DATA_DIR);
    BENCHMARKS
        .iter()
        .map(|&(name, files)| {
            let recs: Vec<Recording> = files
                .iter()
                .map(|f| {
                    let bytes = std::fs::read(dir.join(f)).map_err(|e| format!("{f}: {e}"))?;
                    parse(&bytes).map_err(|e| format!("{f}: {e}"))
                })
                .collect::<Result<_, _>>()?;
            let w = windows(&recs, &STANDARD).map_err(|e| format!("{name}: {e}"))?;
            let s = windows(&recs, &SOCIAL_GAN).map_err(|e| format!("{name}: {e}"))?;
            Ok(Benchmark {
                name,
                files,
                tracks: w.tracks,
                scenes: w.scenes,
                sgan_tracks: s.tracks,
                sgan_scenes: s.scenes,
            })
        })
        .collect()
}

fn method(kind: PredictorKind, framing: Framing, window: usize, input: Input) -> Method {
    Method {
        settings: Settings {
            framing,
            window,
            ..Settings::default()
        },
        input,
        ..Method::new(kind)
    }
}

/// The networks' framings: time, and windows of 1 to 3 values, on positions and increments.
fn network_methods(kind: PredictorKind) -> Vec<Method> {
    let mut out = Vec::new();
    for input in [Input::Positions, Input::Increments] {
        out.push(method(
            kind,
            Framing::Time,
            ppide_predict::DEFAULT_WINDOW,
            input,
        ));
        for w in 1..=3 {
            out.push(method(kind, Framing::Window, w, input));
        }
    }
    out
}

/// The kinematic baselines: arithmetic only, cheap even in a debug build. `cv` comes first.
pub fn fast_methods() -> Vec<Method> {
    let mut out: Vec<Method> = [
        PredictorKind::Cv,
        PredictorKind::Linear,
        PredictorKind::Last,
        PredictorKind::Ca,
    ]
    .into_iter()
    .map(Method::new)
    .collect();
    out.push(Method {
        input: Input::Increments,
        ..Method::new(PredictorKind::Linear)
    });
    out
}

/// AR and the RBF network: a least-squares solve per coordinate and window.
pub fn medium_methods() -> Vec<Method> {
    let mut out: Vec<Method> = [Input::Positions, Input::Increments]
        .into_iter()
        .map(|input| Method {
            input,
            ..Method::new(PredictorKind::Ar)
        })
        .collect();
    out.extend(network_methods(PredictorKind::Rbf));
    out
}

/// The BP network's rows (minutes: trainlm on every window).
pub fn slow_methods() -> Vec<Method> {
    network_methods(PredictorKind::Bp)
}

/// The least-squares line on the last k observed frames, k = 2 (cv) to 8 (`linear`).
fn history_methods() -> Vec<Method> {
    (2..=STANDARD.observed)
        .map(|k| Method {
            history: Some(k),
            ..Method::new(PredictorKind::Linear)
        })
        .collect()
}

/// A method's scores on the five benchmarks.
pub struct Row {
    /// The method.
    pub method: Method,
    /// One evaluation per benchmark, in [`BENCHMARKS`] order.
    pub evals: Vec<Evaluation>,
}

impl Row {
    fn average(&self, f: impl Fn(&Evaluation) -> f64) -> f64 {
        self.evals.iter().map(f).sum::<f64>() / self.evals.len() as f64
    }
    /// The average ADE over the five benchmarks.
    pub fn ade(&self) -> f64 {
        self.average(|e| e.ade)
    }
    /// The average FDE.
    pub fn fde(&self) -> f64 {
        self.average(|e| e.fde)
    }
    fn windows(&self) -> usize {
        self.evals.iter().map(|e| e.windows).sum()
    }
    fn micros_per_window(&self) -> f64 {
        self.evals.iter().map(|e| e.fit_micros).sum::<f64>() / self.windows().max(1) as f64
    }
}

fn run_one(method: &Method, data: &[Benchmark], sgan: bool) -> Row {
    let protocol = if sgan { SOCIAL_GAN } else { STANDARD };
    let evals = data
        .iter()
        .map(|b| {
            let tracks = if sgan { &b.sgan_tracks } else { &b.tracks };
            // Every window of these files has 8 finite observations, which every predictor
            // accepts; a failure would be a bug, and is shown as NaN rather than hidden.
            evaluate(method, tracks, &protocol).unwrap_or(Evaluation {
                windows: 0,
                ade: f64::NAN,
                fde: f64::NAN,
                median_ade: f64::NAN,
                median_fde: f64::NAN,
                fit_micros: 0.0,
            })
        })
        .collect();
    Row {
        method: *method,
        evals,
    }
}

/// Runs methods on the standard windows, reporting progress.
pub fn run(methods: &[Method], data: &[Benchmark], progress: &dyn Fn(&str)) -> Vec<Row> {
    methods
        .iter()
        .map(|m| {
            let row = run_one(m, data, false);
            progress(&format!(
                "{}: {:.3} / {:.3}, {:.1} us per window",
                m.label(),
                row.ade(),
                row.fde(),
                row.micros_per_window()
            ));
            row
        })
        .collect()
}

/// A score as the tables print it: 3 decimals, or 2 significant digits past 1000 m (diverged
/// predictions).
fn num(x: f64) -> String {
    if x.is_nan() {
        "n/a".into()
    } else if x.abs() < 1000.0 {
        format!("{x:.3}")
    } else {
        format!("{x:.1e}")
    }
}

fn pair(ade: f64, fde: f64) -> String {
    format!("{} / {}", num(ade), num(fde))
}

fn header(out: &mut String, first: &str, extra: &[&str]) {
    let names: Vec<&str> = BENCHMARKS.iter().map(|b| b.0).collect();
    let mut cells = vec![first];
    cells.extend(&names);
    cells.push("average");
    cells.extend(extra);
    let _ = writeln!(out, "| {} |", cells.join(" | "));
    let cols = cells.len();
    let _ = writeln!(out, "|{}", "---|".repeat(cols));
}

/// The ADE / FDE table of some rows (per benchmark, the average, the average of the medians).
fn score_table(out: &mut String, rows: &[Row]) {
    header(out, "method", &["median (average)"]);
    for r in rows {
        let cells: Vec<String> = r.evals.iter().map(|e| pair(e.ade, e.fde)).collect();
        let _ = writeln!(
            out,
            "| {} | {} | **{}** | {} |",
            r.method.label(),
            cells.join(" | "),
            pair(r.ade(), r.fde()),
            pair(r.average(|e| e.median_ade), r.average(|e| e.median_fde))
        );
    }
}

/// A published row: name, average ADE/FDE, per-benchmark ADE/FDE where published.
struct Published {
    name: &'static str,
    kind: &'static str,
    source: &'static str,
    average: (f64, f64),
    per: Option<[(f64, f64); 5]>,
}

const SGAN: &str = "Gupta et al., Social GAN, CVPR 2018, Table 1";
const SCHOELLER: &str = "Schöller et al., What the constant velocity model can teach us about pedestrian motion prediction, RA-L 2020";

const PUBLISHED: [Published; 6] = [
    Published {
        name: "Linear",
        kind: "single",
        source: SGAN,
        average: (0.79, 1.59),
        per: Some([
            (1.33, 2.94),
            (0.39, 0.72),
            (0.82, 1.59),
            (0.62, 1.21),
            (0.77, 1.48),
        ]),
    },
    Published {
        name: "LSTM",
        kind: "single",
        source: SGAN,
        average: (0.70, 1.52),
        per: None,
    },
    Published {
        name: "S-LSTM",
        kind: "single",
        source: SGAN,
        average: (0.72, 1.54),
        per: None,
    },
    Published {
        name: "SGAN-20V-20",
        kind: "best of 20",
        source: SGAN,
        average: (0.58, 1.18),
        per: None,
    },
    Published {
        name: "Constant velocity (CVM)",
        kind: "single",
        source: SCHOELLER,
        average: (0.53, 1.15),
        per: Some([
            (1.08, 2.28),
            (0.32, 0.61),
            (0.52, 1.17),
            (0.43, 0.95),
            (0.32, 0.72),
        ]),
    },
    Published {
        name: "Trajectron++ (most likely)",
        kind: "single",
        source: "Salzmann et al., Trajectron++, ECCV 2020 (about)",
        average: (0.37, 0.91),
        per: None,
    },
];

/// The published CVM row (ETH, HOTEL, UNIV, ZARA1, ZARA2, then the average).
pub fn published_cv() -> ([(f64, f64); 5], (f64, f64)) {
    let p = &PUBLISHED[4];
    (p.per.unwrap_or_default(), p.average)
}

fn published_table(out: &mut String) {
    out.push_str("| method | prediction | average | ");
    let names: Vec<&str> = BENCHMARKS.iter().map(|b| b.0).collect();
    let _ = writeln!(out, "{} | source |", names.join(" | "));
    let _ = writeln!(out, "|{}", "---|".repeat(4 + names.len()));
    for p in &PUBLISHED {
        let per: Vec<String> = match p.per {
            Some(v) => v.iter().map(|(a, f)| format!("{a:.2} / {f:.2}")).collect(),
            None => vec!["".into(); names.len()],
        };
        let _ = writeln!(
            out,
            "| {} | {} | {:.2} / {:.2} | {} | {} |",
            p.name,
            p.kind,
            p.average.0,
            p.average.1,
            per.join(" | "),
            p.source
        );
    }
}

/// For each benchmark, the history k whose average ADE over the other four is lowest (ties:
/// the shorter), and that k's scores there.
fn leave_one_out(rows: &[Row]) -> Vec<(usize, Evaluation)> {
    (0..BENCHMARKS.len())
        .map(|test| {
            let others = |r: &Row| -> f64 {
                r.evals
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != test)
                    .map(|(_, e)| e.ade)
                    .sum()
            };
            let best = rows
                .iter()
                .min_by(|a, b| others(a).total_cmp(&others(b)))
                .expect("seven histories");
            (best.method.history.unwrap_or(0), best.evals[test])
        })
        .collect()
}

/// The fast part: everything but AR, RBF, BP and the fit times. Returns the markdown and the
/// rows (the fast methods, then the history sweep), whose fit times the slow section reports.
pub fn fast_markdown(data: &[Benchmark], progress: &dyn Fn(&str)) -> (String, Vec<Row>) {
    let rows = run(&fast_methods(), data, progress);
    let histories = run(&history_methods(), data, progress);
    let mut out = String::new();
    intro_and_protocol(&mut out, data);
    published_results(&mut out);
    kinematic_baselines(&mut out, &rows);
    cv_against_published(&mut out, data, &rows);
    history_sweep(&mut out, &histories, &rows[0]);
    let _ = writeln!(
        out,
        "\n## A scene\n\n![ZARA1: observed tracks, the truth and our predictions](images/pedestrians-scene.svg)\n\n{}\n",
        scene_caption(data)
    );
    let mut rows = rows;
    rows.extend(histories);
    (out, rows)
}

/// The file's introduction and the protocol: recordings, windows, scores, window counts.
fn intro_and_protocol(out: &mut String, data: &[Benchmark]) {
    out.push_str("# Real pedestrians: our predictors on ETH/UCY\n\n");
    out.push_str(
        "Generated by `cargo xtask pedestrians` (about six minutes, for the BP rows); do not \
         edit by hand. `cargo xtask pedestrians --check` (seconds) fails when anything but the \
         slow section at the end, or the picture, is stale; `cargo test` checks the same but \
         for the AR and RBF section (slow in a debug build). The slow section holds the BP rows \
         and every fit time: BP takes minutes, and times differ from run to run, so only the \
         full run rewrites it. Our numbers are what the code computes; the published ones stand \
         beside them, unchanged.\n\n",
    );
    out.push_str("## Protocol\n\n");
    let _ = writeln!(
        out,
        "The six recordings in `{DATA_DIR}/` (BIWI Walking Pedestrians: ETH and HOTEL; UCY \
         Crowds-by-Example: UNIV, ZARA1, ZARA2; Social GAN's preprocessing, world coordinates \
         in metres at 2.5 Hz; provenance in `{DATA_DIR}/README.md`). Windows of {} consecutive \
         frames slide one frame at a time; every pedestrian present in all of a window's frames \
         gives one window (a track): {} frames observed ({:.1} s), {} predicted ({:.1} s). Each \
         coordinate is predicted by its own fresh predictor from those {} observations alone \
         (no training data, no neighbours, no map: the online predictors PPIDE uses for \
         obstacles). ADE is the mean distance between predicted and true position over the \
         predicted frames, FDE the distance at the last one, both in metres and averaged over \
         windows; a benchmark's windows are pooled (UNIV: students001 and students003), and the \
         average is the mean of the five benchmarks. Run one yourself with \
         `ppide evaluate --predictor cv --dataset {DATA_DIR}/biwi_eth.txt`.\n",
        STANDARD.len(),
        STANDARD.observed,
        STANDARD.observed as f64 * 0.4,
        STANDARD.predicted,
        STANDARD.predicted as f64 * 0.4,
        STANDARD.observed
    );
    out.push_str(
        "Social GAN's loader also drops every window of frames in which fewer than two \
         pedestrians are present throughout (`num_peds_considered > min_ped`, `min_ped = 1`); \
         we score every pedestrian, which is what a robot faces and the windows under which the \
         published constant-velocity figures reproduce (below). Both counts:\n\n",
    );
    out.push_str("| benchmark | files | scenes | windows | with Social GAN's filter: scenes | windows |\n|---|---|---|---|---|---|\n");
    for b in data {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            b.name,
            b.files.join(", "),
            b.scenes,
            b.tracks.len(),
            b.sgan_scenes,
            b.sgan_tracks.len()
        );
    }
    let _ = writeln!(
        out,
        "\nA scene is a window of frames; a window is one pedestrian over one scene. Bounded \
         work: a recording is at most {} MiB and {MAX_LINES} lines, one evaluation at most \
         {MAX_WINDOWS} windows (all six files give {}) from at most {MAX_RECORDINGS} \
         recordings.\n",
        MAX_BYTES >> 20,
        data.iter().map(|b| b.tracks.len()).sum::<usize>()
    );
}

/// The published results, quoted.
fn published_results(out: &mut String) {
    out.push_str("## Published results\n\n");
    out.push_str(
        "ADE / FDE in metres, quoted as published. \"single\": one prediction per window; \
         \"best of 20\": the best of 20 samples, which is not comparable with single \
         predictions. The learned models (LSTM, S-LSTM, SGAN, Trajectron++) are trained on the \
         other four benchmarks for each test benchmark (leave one out); Linear and the constant \
         velocity model, like all of ours, use only the window's own observations.\n\n",
    );
    published_table(out);
}

/// Our kinematic baselines (the fast methods).
fn kinematic_baselines(out: &mut String, rows: &[Row]) {
    out.push_str("\n## Ours: the kinematic baselines\n\n");
    out.push_str(
        "ADE / FDE in metres per benchmark, then their average; the last column is the average \
         over the benchmarks of the median window's ADE / FDE, which shows the typical window \
         where a few diverging predictions dominate the mean. *increments*: the predictor sees \
         the steps between frames, and its predicted steps are summed onto the last position. \
         AR and the RBF network follow below, the BP network in the slow section at the \
         end.\n\n",
    );
    score_table(out, rows);
    out.push_str(
        "\nNot listed because they are identities: `last` on increments is `cv`, `cv` on \
         increments is `ca`.\n",
    );
}

/// Our constant velocity beside Schöller et al.'s, with and without Social GAN's filter.
fn cv_against_published(out: &mut String, data: &[Benchmark], rows: &[Row]) {
    let cv = &rows[0];
    let (pub_per, pub_avg) = published_cv();
    out.push_str("\n## Constant velocity against the published figures\n\n");
    let _ = writeln!(
        out,
        "`cv` repeats the last observed step, the velocity estimate of Schöller et al.'s \
         constant velocity model (their released code takes `observed[-1] - observed[-2]`). \
         Rounded to the published two decimals, ours equal theirs on every benchmark and the \
         average (`crates/pedestrians/tests/eth_ucy.rs` pins both: our three decimals, and the \
         rounding, a tolerance of 0.005 m). Their released code (github.com/cschoeller/\
         constant_velocity_pedestrian_motion) also scores shorter, masked windows at the end of \
         each track; we score full 20-frame windows only, and the published figures reproduce \
         with those.\n"
    );
    header(out, "", &[]);
    let ours: Vec<String> = cv.evals.iter().map(|e| pair(e.ade, e.fde)).collect();
    let _ = writeln!(
        out,
        "| ours (`cv`) | {} | {} |",
        ours.join(" | "),
        pair(cv.ade(), cv.fde())
    );
    let theirs: Vec<String> = pub_per
        .iter()
        .map(|(a, f)| format!("{a:.2} / {f:.2}"))
        .collect();
    let _ = writeln!(
        out,
        "| Schöller et al. | {} | {:.2} / {:.2} |",
        theirs.join(" | "),
        pub_avg.0,
        pub_avg.1
    );
    let sgan_cv = run_one(&Method::new(PredictorKind::Cv), data, true);
    let sgan_lin = run_one(&Method::new(PredictorKind::Linear), data, true);
    let _ = writeln!(
        out,
        "\nThey reproduce only without Social GAN's two-pedestrian filter: with it, `cv` scores \
         {} on ETH ({} windows instead of {}) and {} on average. Social GAN's Linear row \
         does not reproduce under either set of windows: our least-squares line (`linear`) \
         scores {} on ETH and {} on average ({} with the filter), against the published 1.33 / \
         2.94 and 0.79 / 1.59; their regressor's details are not published with the table.",
        pair(sgan_cv.evals[0].ade, sgan_cv.evals[0].fde),
        data[0].sgan_tracks.len(),
        data[0].tracks.len(),
        pair(sgan_cv.ade(), sgan_cv.fde()),
        pair(rows[1].evals[0].ade, rows[1].evals[0].fde),
        pair(rows[1].ade(), rows[1].fde()),
        pair(sgan_lin.ade(), sgan_lin.fde()),
    );
}

/// The line through the last k frames for every k, and k chosen by leave one out.
fn history_sweep(out: &mut String, histories: &[Row], cv: &Row) {
    out.push_str("\n## How much history: the line through the last k frames\n\n");
    out.push_str(
        "`linear` on the last k observed frames: k = 2 is `cv`, k = 8 is `linear`. A longer \
         fit averages the annotation noise out of the velocity but lags behind turns.\n\n",
    );
    score_table(out, histories);
    let loo = leave_one_out(histories);
    let ks: Vec<String> = loo
        .iter()
        .zip(BENCHMARKS)
        .map(|((k, _), (name, _))| format!("{name} {k}"))
        .collect();
    let n = loo.len() as f64;
    let loo_ade = loo.iter().map(|(_, e)| e.ade).sum::<f64>() / n;
    let loo_fde = loo.iter().map(|(_, e)| e.fde).sum::<f64>() / n;
    let _ = writeln!(
        out,
        "\nPicking the best k on these results would be choosing on the test data. Chosen \
         honestly, on the other four benchmarks by their average ADE (leave one out, as the \
         learned models are trained), k is {} and the average is {}, against `cv`'s {}.",
        ks.join(", "),
        pair(loo_ade, loo_fde),
        pair(cv.ade(), cv.fde())
    );
}

/// The AR and RBF section. Returns the markdown and the rows.
pub fn medium_markdown(data: &[Benchmark], progress: &dyn Fn(&str)) -> (String, Vec<Row>) {
    let rows = run(&medium_methods(), data, progress);
    let mut out = String::new();
    out.push_str(
        "## AR and the RBF network

",
    );
    out.push_str(
        "AR(2) with an intercept (least squares) and the paper's RBF network (newrbe, SPREAD = \
         1) in both framings: *time* (input: the frame number, target: the value) or *window w* \
         (input: the last w values), on positions or increments.\n\n",
    );
    score_table(&mut out, &rows);
    out.push_str(
        "\nAR and the RBF network on windows diverge on part of the windows, and those dominate \
         their means (the medians show the typical window). The UCY tracks are interpolated \
         between annotated key frames, so over 8 frames a coordinate is often an exact straight \
         line with one kink: AR(2)'s regressors (the two previous values and 1) are then \
         collinear but for one row, least squares fits that row with coefficients of 1e2 to \
         1e9, and 12 steps of the recurrence explode. newrbe (SPREAD = 1 m, no input scaling) \
         centres its Gaussians on training windows centimetres apart: its interpolation matrix \
         is nearly singular, its weights are huge, and one step outside the training windows \
         its output is kilometres off. AR(2) is exact on the paper's noise-free motions \
         (docs/tables.md); on real walkers neither is usable as it stands.\n",
    );
    (out, rows)
}

/// The slow section: the BP rows, the verdict, and every method's fit time.
pub fn slow_markdown(fast: &[Row], slow: &[Row]) -> String {
    let mut out = String::new();
    out.push_str("## The BP network\n\n");
    out.push_str(
        "The paper's network (r-6-6-1, trainlm, seed 1), trained on each window's 8 \
         observations of each coordinate:\n\n",
    );
    score_table(&mut out, slow);
    let all: Vec<&Row> = fast.iter().chain(slow).collect();
    verdict(&mut out, &all, &fast[0]);
    increments_note(&mut out, &all);
    fit_times(&mut out, &all);
    out
}

/// The best methods, and which beat constant velocity (`cv`).
fn verdict(out: &mut String, all: &[&Row], cv: &Row) {
    let best_ade = all
        .iter()
        .min_by(|a, b| a.ade().total_cmp(&b.ade()))
        .expect("rows");
    let best_fde = all
        .iter()
        .min_by(|a, b| a.fde().total_cmp(&b.fde()))
        .expect("rows");
    let listed = |keep: &dyn Fn(&Row) -> bool| -> Vec<String> {
        all.iter()
            .filter(|r| keep(r))
            .map(|r| format!("{} ({})", r.method.label(), pair(r.ade(), r.fde())))
            .collect()
    };
    let (a, f) = (cv.ade(), cv.fde());
    let beating = listed(&|r| r.ade() < a && r.fde() < f);
    let one = listed(&|r| (r.ade() < a) != (r.fde() < f));
    out.push_str("\n## Verdict\n\n");
    let _ = writeln!(
        out,
        "Averages over the five benchmarks, ADE / FDE in metres. Lowest ADE: {} ({}); lowest \
         FDE: {} ({}). {} {}",
        best_ade.method.label(),
        pair(best_ade.ade(), best_ade.fde()),
        best_fde.method.label(),
        pair(best_fde.ade(), best_fde.fde()),
        if beating.is_empty() {
            format!(
                "No online predictor of ours beats constant velocity ({}) on both.",
                pair(a, f)
            )
        } else {
            format!(
                "Beating constant velocity ({}) on both: {}.",
                pair(a, f),
                beating.join("; ")
            )
        },
        if one.is_empty() {
            String::new()
        } else {
            format!("Better on one of the two only: {}.", one.join("; "))
        }
    );
}

/// What increments do for the networks.
fn increments_note(out: &mut String, all: &[&Row]) {
    let by_label = |label: &str| all.iter().find(|r| r.method.label() == label);
    for kind in ["bp", "rbf"] {
        if let (Some(p), Some(i)) = (
            by_label(&format!("{kind} (time, positions)")),
            by_label(&format!("{kind} (time, increments)")),
        ) {
            let _ = write!(
                out,
                "{}{kind} (time framing) on increments instead of positions: {} instead of {}.",
                if kind == "bp" {
                    "\nIncrements are what the networks need: "
                } else {
                    " "
                },
                pair(i.ade(), i.fde()),
                pair(p.ade(), p.fde())
            );
        }
    }
}

/// Every method's fit time (measured, not checked).
fn fit_times(out: &mut String, all: &[&Row]) {
    out.push_str("\n\n");
    out.push_str("## Fit time\n\n");
    out.push_str(
        "Microseconds to fit and predict both coordinates of one window, averaged over all \
         windows of the five benchmarks, one thread, release build, measured by the run that \
         wrote this section (machine-dependent and not checked).\n\n| method | µs per window |\n|---|---|\n",
    );
    for r in all {
        let _ = writeln!(
            out,
            "| {} | {:.1} |",
            r.method.label(),
            r.micros_per_window()
        );
    }
}

/// The whole file, given its four parts.
pub fn assemble(fast: &str, medium: &str, slow: &str, crossings: &str) -> String {
    use crate::crowds::{CROSSINGS_BEGIN, CROSSINGS_END};
    format!(
        "{}\n\n{MEDIUM_BEGIN}\n\n{}\n{MEDIUM_END}\n\n{SLOW_BEGIN}\n\n{}\n{SLOW_END}\n\n{CROSSINGS_BEGIN}\n\n{}\n{CROSSINGS_END}\n",
        fast.trim_end(),
        medium.trim_end(),
        slow.trim_end(),
        crossings.trim_end()
    )
}

/// The text between two markers of an existing file (empty if it has none).
pub(crate) fn between(file: &str, begin: &str, end: &str) -> String {
    match (file.find(begin), file.find(end)) {
        (Some(a), Some(b)) if a < b => file[a + begin.len()..b].trim().to_string() + "\n",
        _ => String::new(),
    }
}

/// The AR and RBF section of an existing file (empty if it has none).
pub fn medium_section(file: &str) -> String {
    between(file, MEDIUM_BEGIN, MEDIUM_END)
}

/// The slow section of an existing file (empty if it has none).
pub fn slow_section(file: &str) -> String {
    between(file, SLOW_BEGIN, SLOW_END)
}

/// The files with the fast part (and, with `medium`, the AR and RBF section) regenerated, the
/// crossings built from their records, and the rest kept from `current`, and the picture: what `--quick` writes and `--check` expects
/// (`medium`), and what `cargo test` expects (not `medium`).
pub fn files_keeping(
    data: &[Benchmark],
    current: &str,
    medium: bool,
) -> Result<crate::Files, String> {
    let (fast, _) = fast_markdown(data, &|_| {});
    let medium = if medium {
        medium_markdown(data, &|_| {}).0
    } else {
        medium_section(current)
    };
    let crossings = crate::crowds::committed_markdown()?;
    Ok(vec![
        (
            PEDESTRIANS_PATH.to_string(),
            assemble(&fast, &medium, &slow_section(current), &crossings),
        ),
        (PICTURE_PATH.to_string(), picture(data)),
    ])
}

/// The methods the picture shows, in its colours' order.
fn picture_methods() -> [Method; 3] {
    [
        Method::new(PredictorKind::Cv),
        Method::new(PredictorKind::Linear),
        Method {
            input: Input::Increments,
            ..Method::new(PredictorKind::Bp)
        },
    ]
}

/// How many pedestrians the pictured scene has at least.
const SCENE_PEDESTRIANS: usize = 5;

/// Line styles of the picture's predictions (dash patterns, so that overlapping lines stay
/// apart), in [`picture_methods`] order.
const DASHES: [&str; 3] = [
    "",
    r#" stroke-dasharray="7 4""#,
    r#" stroke-dasharray="2 3""#,
];

/// The pictured scene: ZARA1's first scene with at least [`SCENE_PEDESTRIANS`] pedestrians
/// (chosen by its crowd, not by how well anything predicts it).
fn scene(data: &[Benchmark]) -> Vec<&Track> {
    let tracks = &data[3].tracks;
    tracks
        .chunk_by(|a, b| a.first_frame == b.first_frame)
        .find(|group| group.len() >= SCENE_PEDESTRIANS)
        .map(|group| group.iter().collect())
        .unwrap_or_default()
}

fn scene_caption(data: &[Benchmark]) -> String {
    let s = scene(data);
    let first = s.first().map_or(0, |t| t.first_frame);
    let labels: Vec<String> = picture_methods().iter().map(Method::label).collect();
    format!(
        "ZARA1, frames {first} to {} (its first scene with at least {SCENE_PEDESTRIANS} \
         pedestrians; {} of them): each pedestrian's 8 observed positions (grey dots), the 12 \
         true ones (black) and the predictions of {} (blue, orange dashed, green dotted).",
        first + 10 * (STANDARD.len() as i64 - 1),
        s.len(),
        labels.join(", ")
    )
}

/// docs/images/pedestrians-scene.svg: a scene with the observed tracks, the truth and our
/// predictions, metres to scale (y up).
pub fn picture(data: &[Benchmark]) -> String {
    let protocol: Protocol = STANDARD;
    let tracks = scene(data);
    let methods = picture_methods();
    let preds: Vec<Vec<Vec<[f64; 2]>>> = tracks
        .iter()
        .map(|t| {
            methods
                .iter()
                .map(|m| {
                    predict_track(m, &t.points[..protocol.observed], protocol.predicted)
                        .unwrap_or_default()
                })
                .collect()
        })
        .collect();
    // The data's box with half a metre round it, 720 pixels wide.
    let v = Frame::fit(
        tracks
            .iter()
            .flat_map(|t| t.points.iter())
            .chain(preds.iter().flatten().flatten())
            .map(at),
        0.5,
        720.0,
        10.0,
        40.0,
    );
    let (left, top, width, height) = (v.left, v.top, v.width(), v.height());
    let legend_h = 20.0 * (methods.len() + 2) as f64;
    let total_h = top + height + 30.0 + legend_h;
    let mut out = String::new();
    let first = tracks.first().map_or(0, |t| t.first_frame);
    let _ = write!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{total_h:.0}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="#fff"/><text x="{left}" y="24" font-size="14" font-weight="bold">ZARA1, frames {first}-{}: 8 frames observed, 12 predicted</text><rect x="{left}" y="{top}" width="{width:.1}" height="{height:.1}" fill="none" stroke="#999"/>"##,
        width + 2.0 * left,
        first + 10 * (protocol.len() as i64 - 1),
    );
    for (t, p) in tracks.iter().zip(&preds) {
        draw_track(&mut out, &v, &t.points, p, protocol.observed);
    }
    // A 1 m scale bar in the bottom left corner.
    let (bx, by) = (left + 10.0, top + height - 10.0);
    let _ = write!(
        out,
        r##"<line x1="{bx:.1}" y1="{by:.1}" x2="{:.1}" y2="{by:.1}" stroke="#000" stroke-width="2"/><text x="{bx:.1}" y="{:.1}">1 m</text>"##,
        bx + v.scale,
        by - 5.0
    );
    legend(&mut out, &v, &methods);
    out.push_str("</svg>\n");
    out
}

/// A recorded point as the picture's.
fn at(p: &[f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

/// SVG points of a polyline of recorded points.
fn poly(v: &Frame, pts: &[[f64; 2]]) -> String {
    v.pts(&pts.iter().map(at).collect::<Vec<_>>())
}

/// One pedestrian: the truth, every method's prediction, then the observed frames on top.
fn draw_track(
    out: &mut String,
    v: &Frame,
    points: &[[f64; 2]],
    preds: &[Vec<[f64; 2]>],
    observed: usize,
) {
    let (obs, truth) = points.split_at(observed);
    let mut truth_line = vec![obs[obs.len() - 1]];
    truth_line.extend_from_slice(truth);
    let _ = write!(
        out,
        r##"<polyline points="{}" fill="none" stroke="#000" stroke-width="1.4"/>"##,
        poly(v, &truth_line)
    );
    for (k, pred) in preds.iter().enumerate() {
        let mut line = vec![obs[obs.len() - 1]];
        line.extend_from_slice(pred);
        let _ = write!(
            out,
            r##"<polyline points="{}" fill="none" stroke="{}" stroke-width="2"{}/>"##,
            poly(v, &line),
            ppide_viz::PALETTE[k],
            DASHES[k]
        );
    }
    let _ = write!(
        out,
        r##"<polyline points="{}" fill="none" stroke="#777" stroke-width="1.5"/>"##,
        poly(v, obs)
    );
    for q in obs {
        let _ = write!(
            out,
            r##"<circle cx="{:.1}" cy="{:.1}" r="2.2" fill="#777"/>"##,
            v.x(q[0]),
            v.y(q[1])
        );
    }
}

/// The legend below the picture: observed, truth, and each method.
fn legend(out: &mut String, v: &Frame, methods: &[Method]) {
    let left = v.left;
    let mut ly = v.top + v.height() + 24.0;
    let mut entry = |out: &mut String, colour: &str, dash: &str, name: &str| {
        let _ = write!(
            out,
            r##"<line x1="{left}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{name}</text>"##,
            left + 30.0,
            left + 38.0,
            ly + 4.0
        );
        ly += 20.0;
    };
    entry(out, "#777", "", "observed (8 frames, 3.2 s)");
    entry(out, "#000", "", "truth (12 frames, 4.8 s)");
    for (k, m) in methods.iter().enumerate() {
        entry(out, ppide_viz::PALETTE[k], DASHES[k], &m.label());
    }
}
