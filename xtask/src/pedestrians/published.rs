//! The published figures the pedestrians section stands beside, with their sources.

use super::*;

/// A published row: name, average ADE/FDE, per-benchmark ADE/FDE where published.
pub(super) struct Published {
    name: &'static str,
    kind: &'static str,
    source: &'static str,
    average: (f64, f64),
    per: Option<[(f64, f64); 5]>,
}

pub(super) const SGAN: &str = "Gupta et al., Social GAN, CVPR 2018, Table 1";
pub(super) const SCHOELLER: &str = "Schöller et al., What the constant velocity model can teach us about pedestrian motion prediction, RA-L 2020";

pub(super) const PUBLISHED: [Published; 6] = [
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

pub(super) fn published_table(out: &mut String) {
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
