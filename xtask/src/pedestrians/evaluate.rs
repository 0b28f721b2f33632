//! The methods compared on the pedestrians, and running them on the benchmark.

use super::*;

pub(super) fn method(kind: PredictorKind, framing: Framing, window: usize, input: Input) -> Method {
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
pub(super) fn network_methods(kind: PredictorKind) -> Vec<Method> {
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
        PredictorKind::LeastSquares,
        PredictorKind::Last,
        PredictorKind::Ca,
    ]
    .into_iter()
    .map(Method::new)
    .collect();
    out.push(Method {
        input: Input::Increments,
        ..Method::new(PredictorKind::LeastSquares)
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
pub(super) fn history_methods() -> Vec<Method> {
    (2..=STANDARD.observed)
        .map(|k| Method {
            history: Some(k),
            ..Method::new(PredictorKind::LeastSquares)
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
    pub(super) fn average(&self, f: impl Fn(&Evaluation) -> f64) -> f64 {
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
    pub(super) fn micros_per_window(&self) -> f64 {
        self.evals.iter().map(|e| e.fit_micros).sum::<f64>() / self.windows().max(1) as f64
    }
}

pub(super) fn run_one(method: &Method, data: &[Benchmark], sgan: bool) -> Row {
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

/// For each benchmark, the history k whose average ADE over the other four is lowest (ties:
/// the shorter), and that k's scores there.
pub(super) fn leave_one_out(rows: &[Row]) -> Vec<(usize, Evaluation)> {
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
