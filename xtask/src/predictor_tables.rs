//! Tables 1 and 2 of the paper (and the same for every baseline), regenerated.

use crate::paper::{PaperRow, TABLE1_BP, TABLE2_RBF};
use ppide_predict::{
    Bp, DEFAULT_AR_ORDER, Framing, LmConfig, MAX_HISTORY, Predictor, PredictorKind, Settings,
};
use std::fmt::Write;

/// Rounds 1..=11 are sampled; predictions are made for these rounds.
pub const PREDICTED_ROUNDS: std::ops::RangeInclusive<usize> = 6..=11;
/// Seeds over which the BP network is summarised.
pub const BP_SEEDS: std::ops::RangeInclusive<u64> = 1..=20;
/// The seed of the single-run BP table (the paper's columns).
pub const TABLE_SEED: u64 = 1;

/// The paper's three motions sampled at rounds 1..=11 (X1, X2, and the circle's X and Y).
///
/// The text says the circle's angular speed is a = π/6, but the published X and Y step by 36°
/// a round (cos 36° = 0.809): that is π/5, and we follow the tables.
pub fn series() -> [Vec<f64>; 4] {
    let t = || (1..=11).map(|t| t as f64);
    let a = std::f64::consts::PI / 5.0;
    [
        t().map(|t| 0.3 + 0.6 * (t - 1.0)).collect(),
        t().map(|t| -0.1 * t * t).collect(),
        t().map(|t| (a * (t - 1.0)).cos()).collect(),
        t().map(|t| (a * (t - 1.0)).sin()).collect(),
    ]
}

/// One predicted row: X1*, X2*, X*, Y* for a round.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// The round.
    pub round: usize,
    /// Predictions of X1, X2, X, Y.
    pub pred: [f64; 4],
}

/// Errors of a row against the truth: |X1 - X1*|, |X2 - X2*|, D.
pub fn errors(row: &Row) -> [f64; 3] {
    let s = series();
    let i = row.round - 1;
    [
        (s[0][i] - row.pred[0]).abs(),
        (s[1][i] - row.pred[1]).abs(),
        ((row.pred[2] - s[2][i]).powi(2) + (row.pred[3] - s[3][i]).powi(2)).sqrt(),
    ]
}

/// Predictions of one predictor for every predicted round, each from the rounds before it.
pub fn rows(kind: PredictorKind, settings: &Settings) -> Vec<Row> {
    let s = series();
    PREDICTED_ROUNDS
        .map(|round| {
            let mut pred = [f64::NAN; 4];
            for (k, values) in s.iter().enumerate() {
                // A fresh predictor per coordinate: weights are never shared.
                let mut p = kind.build(settings);
                if let Ok(v) = p.predict(&values[..round - 1], 1) {
                    pred[k] = v[0];
                }
            }
            Row { round, pred }
        })
        .collect()
}

fn num(x: f64) -> String {
    if x.is_nan() {
        "n/a".into()
    } else {
        format!("{x:.4}")
    }
}

fn table(out: &mut String, rows: &[Row]) {
    let s = series();
    out.push_str(
        "| Round | X1 | X1* | \\|X1 - X1*\\| | X2 | X2* | \\|X2 - X2*\\| | X | Y | X* | Y* | D |\n",
    );
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    // Rounds 1-5 are history only; four parallel series are indexed by round.
    #[allow(clippy::needless_range_loop)]
    for i in 0..5 {
        let _ = writeln!(
            out,
            "| {} | {} | | | {} | | | {} | {} | | | |",
            i + 1,
            num(s[0][i]),
            num(s[1][i]),
            num(s[2][i]),
            num(s[3][i])
        );
    }
    for r in rows {
        let i = r.round - 1;
        let e = errors(r);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.round,
            num(s[0][i]),
            num(r.pred[0]),
            num(e[0]),
            num(s[1][i]),
            num(r.pred[1]),
            num(e[1]),
            num(s[2][i]),
            num(s[3][i]),
            num(r.pred[2]),
            num(r.pred[3]),
            num(e[2])
        );
    }
}

fn paper_table(out: &mut String, rows: &[PaperRow]) {
    out.push_str(
        "| Round | X1* | \\|X1 - X1*\\| | X2* | \\|X2 - X2*\\| | D |\n|---|---|---|---|---|---|\n",
    );
    for &(round, x1, e1, x2, e2, d) in rows {
        let _ = writeln!(
            out,
            "| {round} | {} | {} | {} | {} | {} |",
            num(x1),
            num(e1),
            num(x2),
            num(e2),
            num(d)
        );
    }
}

/// Mean of each error column over rows.
fn mean_errors(rows: &[Row]) -> [f64; 3] {
    let mut m = [0.0; 3];
    for r in rows {
        for (k, e) in errors(r).iter().enumerate() {
            m[k] += e / rows.len() as f64;
        }
    }
    m
}

fn paper_means(rows: &[PaperRow]) -> [f64; 3] {
    let n = rows.len() as f64;
    [
        rows.iter().map(|r| r.2).sum::<f64>() / n,
        rows.iter().map(|r| r.4).sum::<f64>() / n,
        rows.iter().map(|r| r.5).sum::<f64>() / n,
    ]
}

/// Mean and worst of each error column for BP over [`BP_SEEDS`], per round.
fn bp_seed_summary(settings: &Settings) -> Vec<(usize, [f64; 3], [f64; 3])> {
    let per_seed: Vec<Vec<Row>> = BP_SEEDS
        .map(|seed| rows(PredictorKind::Bp, &Settings { seed, ..*settings }))
        .collect();
    PREDICTED_ROUNDS
        .enumerate()
        .map(|(k, round)| {
            let (mut mean, mut worst) = ([0.0; 3], [0.0f64; 3]);
            for seed_rows in &per_seed {
                for (c, e) in errors(&seed_rows[k]).iter().enumerate() {
                    mean[c] += e / per_seed.len() as f64;
                    worst[c] = worst[c].max(*e);
                }
            }
            (round, mean, worst)
        })
        .collect()
}

/// The markdown for Tables 1 and 2, the baselines, the framing comparison and Fig. 6's data.
pub fn markdown() -> String {
    let mut out = String::new();
    let settings = Settings {
        seed: TABLE_SEED,
        ..Settings::default()
    };
    settings_paragraph(&mut out, &settings);
    predictor_tables(&mut out, &settings);
    bp_seeds(&mut out, &settings);
    framings(&mut out, &settings);
    fig6(&mut out);
    out
}

/// The series and every predictor's settings.
fn settings_paragraph(out: &mut String, settings: &Settings) {
    let lm = LmConfig::default();
    let framing = match settings.framing {
        Framing::Time => "time (input: the round number)".to_string(),
        Framing::Window => format!("window of the last {} values", settings.window),
    };
    out.push_str("## Tables 1 and 2: predicting the paper's three motions\n\n");
    let _ = writeln!(
        out,
        "Series: X1 = 0.3 + 0.6 (t - 1); X2 = -0.1 t²; X = cos(π/5 (t - 1)), Y = sin(π/5 (t - 1)) \
         (the text says a = π/6, the tables step by 36° = π/5 a round; we follow the tables). \
         Each prediction for round t uses rounds 1..t-1 only; every coordinate has its own \
         predictor.\n\n\
         Settings: framing {framing}; BP r-{}-{}-1 tansig/tansig/purelin, mapminmax, \
         Nguyen-Widrow initial weights from seed {TABLE_SEED}, trainlm with epochs {}, goal {}, \
         min_grad {:e}, mu {} (×{} / ×{}, max {:e}); RBF newrbe with SPREAD = 1 and MATLAB's basic \
         solution; both networks train on at most the {MAX_HISTORY} most recent samples; AR order {DEFAULT_AR_ORDER} \
         with intercept.\n",
        ppide_predict::Bp::HIDDEN[0],
        ppide_predict::Bp::HIDDEN[1],
        lm.epochs,
        lm.goal,
        lm.min_grad,
        lm.mu,
        lm.mu_dec,
        lm.mu_inc,
        lm.mu_max
    );
}

/// Ours beside the paper's for BP and RBF (Tables 1 and 2), and the baselines.
fn predictor_tables(out: &mut String, settings: &Settings) {
    for (title, kind, paper) in [
        ("Table 1: BP network", PredictorKind::Bp, Some(&TABLE1_BP)),
        (
            "Table 2: RBF network",
            PredictorKind::Rbf,
            Some(&TABLE2_RBF),
        ),
        (
            "AR(2) least squares (beyond the paper)",
            PredictorKind::Ar,
            None,
        ),
        (
            "Constant velocity (beyond the paper)",
            PredictorKind::Cv,
            None,
        ),
        (
            "Constant acceleration (beyond the paper)",
            PredictorKind::Ca,
            None,
        ),
        (
            "Last position (beyond the paper)",
            PredictorKind::Last,
            None,
        ),
    ] {
        let r = rows(kind, settings);
        let _ = writeln!(out, "### {title}\n\nOurs:\n");
        table(out, &r);
        let m = mean_errors(&r);
        let _ = writeln!(
            out,
            "\nMean over rounds 6-11, ours: |X1 - X1*| {}, |X2 - X2*| {}, D {}.",
            num(m[0]),
            num(m[1]),
            num(m[2])
        );
        if let Some(paper) = paper {
            let pm = paper_means(paper);
            let _ = writeln!(
                out,
                "Mean over rounds 6-11, paper: |X1 - X1*| {}, |X2 - X2*| {}, D {}.\n\nThe paper's published values:\n",
                num(pm[0]),
                num(pm[1]),
                num(pm[2])
            );
            paper_table(out, paper);
        }
        out.push('\n');
    }
}

/// BP's mean and worst errors over [`BP_SEEDS`], per round.
fn bp_seeds(out: &mut String, settings: &Settings) {
    let _ = writeln!(
        out,
        "### The BP network over {} seeds\n\nIts result depends on the initial weights, so one seed proves little. \
         Mean and worst error over seeds {}..={}, per round:\n",
        BP_SEEDS.clone().count(),
        BP_SEEDS.start(),
        BP_SEEDS.end()
    );
    out.push_str("| Round | mean \\|X1 - X1*\\| | worst | mean \\|X2 - X2*\\| | worst | mean D | worst |\n|---|---|---|---|---|---|---|\n");
    for (round, mean, worst) in bp_seed_summary(settings) {
        let _ = writeln!(
            out,
            "| {round} | {} | {} | {} | {} | {} | {} |",
            num(mean[0]),
            num(worst[0]),
            num(mean[1]),
            num(worst[1]),
            num(mean[2]),
            num(worst[2])
        );
    }
}

/// Each framing's mean errors, for BP and RBF.
fn framings(out: &mut String, settings: &Settings) {
    out.push_str("\n### Framing: which input the networks see\n\n");
    out.push_str(
        "The paper says R = 6 inputs, but its predictions start at round 6 with only 5 samples \
         known, so its framing cannot be reproduced as stated. Mean error over rounds 6-11 (and, \
         for BP, over the seeds above) for each framing; rows needing more history than a round \
         has are left out of that round. The default is the framing with the lowest sum.\n\n",
    );
    out.push_str("| predictor | framing | mean \\|X1 - X1*\\| | mean \\|X2 - X2*\\| | mean D | sum |\n|---|---|---|---|---|---|\n");
    for kind in [PredictorKind::Bp, PredictorKind::Rbf] {
        let mut options = vec![(Framing::Time, 1usize)];
        options.extend((1..=4).map(|w| (Framing::Window, w)));
        for (framing, window) in options {
            let seeds: Vec<u64> = if kind == PredictorKind::Bp {
                BP_SEEDS.collect()
            } else {
                vec![TABLE_SEED]
            };
            let (mut sum, mut count) = ([0.0; 3], 0usize);
            for seed in seeds {
                let s = Settings {
                    framing,
                    window,
                    seed,
                    ..*settings
                };
                for r in rows(kind, &s) {
                    let e = errors(&r);
                    if e.iter().all(|v| v.is_finite()) {
                        for k in 0..3 {
                            sum[k] += e[k];
                        }
                        count += 1;
                    }
                }
            }
            let m = sum.map(|v| v / count.max(1) as f64);
            let name = match framing {
                Framing::Time => framing.to_string(),
                Framing::Window => format!("{framing} {window}"),
            };
            let _ = writeln!(
                out,
                "| {} | {name} | {} | {} | {} | {} |",
                kind.name(),
                num(m[0]),
                num(m[1]),
                num(m[2]),
                num(m[0] + m[1] + m[2])
            );
        }
    }
}

/// The pictures, and Fig. 6's training curves as a table.
fn fig6(out: &mut String) {
    out.push_str(
        "\nPredicted against true positions: ![Table 1 (BP)](images/table1-bp.svg) \
         ![Table 2 (RBF)](images/table2-rbf.svg)\n",
    );
    out.push_str(
        "\n### Fig. 6: BP training error per epoch\n\n![Fig. 6](images/fig6-bp-training.svg)\n\n",
    );
    out.push_str(
        "MSE (in mapminmax-scaled units) before training (epoch 0) and after each trainlm epoch, \
         for the round-6 prediction (5 samples), seed 1. The paper reports about 1e-20 after 3-4 \
         epochs.\n\n| epoch | X1 | X2 |\n|---|---|---|\n",
    );
    let curves = training_curves();
    let len = curves.iter().map(Vec::len).max().unwrap_or(0);
    for epoch in 0..len {
        let cell = |c: &Vec<f64>| c.get(epoch).map_or(String::new(), |v| format!("{v:.3e}"));
        let _ = writeln!(
            out,
            "| {epoch} | {} | {} |",
            cell(&curves[0]),
            cell(&curves[1])
        );
    }
}

/// The BP training curves of the round-6 predictions of X1 and X2 (seed 1).
fn training_curves() -> Vec<Vec<f64>> {
    let s = series();
    let settings = Settings::default();
    [&s[0], &s[1]]
        .iter()
        .map(|values| {
            let mut bp = Bp::new(settings.framing, settings.window, TABLE_SEED);
            let _ = bp.predict(&values[..5], 1);
            bp.last_training()
                .map(|t| t.mse.clone())
                .unwrap_or_default()
        })
        .collect()
}

/// Plots: Fig. 6 and predicted against true positions for Tables 1 and 2.
pub fn plots() -> crate::Files {
    use ppide_viz::plot::{Series, line_plot};
    let curves = training_curves();
    let curve = |name: &str, c: &[f64]| Series {
        name: name.into(),
        points: c.iter().enumerate().map(|(e, m)| (e as f64, *m)).collect(),
    };
    let fig6 = line_plot(
        "Fig. 6: BP training error (trainlm, round-6 prediction, seed 1)",
        "epoch",
        "MSE (scaled units, log scale)",
        &[
            curve("X1 (uniform motion)", &curves[0]),
            curve("X2 (uniform deceleration)", &curves[1]),
        ],
        true,
    );
    let s = series();
    let settings = Settings {
        seed: TABLE_SEED,
        ..Settings::default()
    };
    let mut files = vec![("docs/images/fig6-bp-training.svg".to_string(), fig6)];
    for (file, title, kind) in [
        (
            "docs/images/table1-bp.svg",
            "Table 1: BP predictions against the truth",
            PredictorKind::Bp,
        ),
        (
            "docs/images/table2-rbf.svg",
            "Table 2: RBF predictions against the truth",
            PredictorKind::Rbf,
        ),
    ] {
        let r = rows(kind, &settings);
        let truth = |k: usize| Series {
            name: format!("{} (true)", ["X1", "X2"][k]),
            points: s[k]
                .iter()
                .enumerate()
                .map(|(i, v)| ((i + 1) as f64, *v))
                .collect(),
        };
        let pred = |k: usize| Series {
            name: format!("{}* ({})", ["X1", "X2"][k], kind.name()),
            points: r
                .iter()
                .map(|row| (row.round as f64, row.pred[k]))
                .collect(),
        };
        let svg = line_plot(
            title,
            "round",
            "position / m",
            &[truth(0), pred(0), truth(1), pred(1)],
            false,
        );
        files.push((file.to_string(), svg));
    }
    files
}
