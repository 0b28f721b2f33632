//! The check of docs/pedestrians.md's AR and RBF section and its slow section (BP and the fit
//! times), which `cargo test` cannot afford to rebuild in a debug build (`crate::sections`
//! says how such a section is checked).
//!
//! - Their tables are read back into the figures they print, the methods labelled as the code
//!   labels them, in its order; rendered again, they must give the committed text. The
//!   verdict and the note on increments are rendered from those figures and the fast part's
//!   rows, measured now, by the builder's rule (on the figures as printed), so they must
//!   follow from them.
//! - Each row's average is the mean of its five benchmarks, to within the printed precision,
//!   and "n/a" exactly where a benchmark's is.
//! - Fit times are there for every method, in order, and not negative (their figures are
//!   measured, so nothing else can be said of them).
//!
//! Not checked: the medians' averages (each benchmark's median is not printed).

use super::evaluate::history_methods;
use super::prose::{Scores, medium_text, scores, slow_text};
use super::*;
use crate::sections::{self, Problems, Table};

/// What is wrong with the two sections of `current` (docs/pedestrians.md); `fast`: the rows
/// of the fast part measured now (the fast methods, then the history sweep).
pub fn problems(current: &str, fast: &[Row]) -> Problems {
    let (medium, slow) = (medium_section(current), slow_section(current));
    let mut p = Problems::default();
    let medium_rows = match parse_medium(&medium) {
        Ok(rows) => rows,
        Err(e) => return Problems(vec![format!("the AR and RBF section: {e}")]),
    };
    let (bp, micros) = match parse_slow(&slow) {
        Ok(x) => x,
        Err(e) => return Problems(vec![format!("the slow section: {e}")]),
    };
    let rebuilt = medium_text(&medium_rows);
    p.check(medium.trim() == rebuilt.trim(), || {
        format!(
            "the AR and RBF section is not what the builder writes from its figures: {}",
            sections::first_difference(medium.trim(), rebuilt.trim())
        )
    });
    let mut before = scores(fast);
    before.extend(medium_rows.iter().cloned());
    let rebuilt = slow_text(&before, &bp, &micros);
    p.check(slow.trim() == rebuilt.trim(), || {
        format!(
            "the slow section is not what the builder writes from its figures and the fast rows: {}",
            sections::first_difference(slow.trim(), rebuilt.trim())
        )
    });
    for r in medium_rows.iter().chain(&bp) {
        averages_follow(r, &mut p);
    }
    p.check(micros.iter().all(|&us| us >= 0.0), || {
        "a negative fit time".into()
    });
    p
}

fn labels(methods: &[Method]) -> Vec<Vec<String>> {
    methods.iter().map(|m| vec![m.label()]).collect()
}

/// A printed score read back: NaN for "n/a".
fn score(cell: &str) -> Result<f64, String> {
    Ok(sections::figure(cell.trim_matches('*'))?.unwrap_or(f64::NAN))
}

fn score_pair(cell: &str) -> Result<(f64, f64), String> {
    let (a, f) = cell
        .trim_matches('*')
        .split_once(" / ")
        .ok_or_else(|| format!("`{cell}` is not `ADE / FDE`"))?;
    Ok((score(a)?, score(f)?))
}

/// A score table read back, the methods' labels checked.
fn score_rows(t: &Table, what: &str, methods: &[Method]) -> Result<Vec<Scores>, String> {
    let labels = labels(methods);
    sections::labelled(t, what, &labels)?
        .iter()
        .zip(&labels)
        .map(|(cells, l)| {
            let n = BENCHMARKS.len();
            if cells.len() != n + 2 {
                return Err(format!(
                    "{what}, {}: {} cells after the label",
                    l[0],
                    cells.len()
                ));
            }
            Ok(Scores {
                label: l[0].clone(),
                cells: cells[..n]
                    .iter()
                    .map(|c| score_pair(c))
                    .collect::<Result<_, _>>()?,
                average: score_pair(&cells[n])?,
                median: score_pair(&cells[n + 1])?,
            })
        })
        .collect()
}

fn parse_medium(section: &str) -> Result<Vec<Scores>, String> {
    match &sections::tables(section)[..] {
        [t] => score_rows(t, "its table", &medium_methods()),
        t => Err(format!("{} tables, the builder writes 1", t.len())),
    }
}

/// The BP rows and the fit time of every method.
fn parse_slow(section: &str) -> Result<(Vec<Scores>, Vec<f64>), String> {
    let t = sections::tables(section);
    let [bp, fit] = &t[..] else {
        return Err(format!(
            "{} tables, the builder writes 2 (BP, fit times)",
            t.len()
        ));
    };
    let bp = score_rows(bp, "the BP table", &slow_methods())?;
    let all: Vec<Method> = [
        fast_methods(),
        history_methods(),
        medium_methods(),
        slow_methods(),
    ]
    .concat();
    let micros = sections::labelled(fit, "the fit times", &labels(&all))?
        .iter()
        .map(|cells| match cells {
            [us] => sections::number(us),
            _ => Err(format!(
                "the fit times: {} cells after the label",
                cells.len()
            )),
        })
        .collect::<Result<_, _>>()?;
    Ok((bp, micros))
}

/// One unit in the last digit of a score as `prose::num` prints it.
fn unit(x: f64) -> f64 {
    if x.abs() < 1000.0 {
        return 0.001;
    }
    let e = format!("{x:.1e}");
    let exp: i32 = e
        .split_once('e')
        .and_then(|(_, k)| k.parse().ok())
        .unwrap_or(0);
    10f64.powi(exp - 1)
}

/// The average is the mean of the benchmarks, each rounded as printed.
fn averages_follow(r: &Scores, p: &mut Problems) {
    let n = r.cells.len() as f64;
    for (k, avg) in [(0, r.average.0), (1, r.average.1)] {
        let cells: Vec<f64> = r
            .cells
            .iter()
            .map(|c| if k == 0 { c.0 } else { c.1 })
            .collect();
        let what = if k == 0 { "ADE" } else { "FDE" };
        let ok = if cells.iter().any(|c| c.is_nan()) {
            avg.is_nan()
        } else {
            let mean = cells.iter().sum::<f64>() / n;
            let slack = 0.5 * unit(avg) + cells.iter().map(|&c| 0.5 * unit(c)).sum::<f64>() / n;
            (avg - mean).abs() <= slack * (1.0 + 1e-9)
        };
        p.check(ok, || {
            format!(
                "{}: average {what} {avg} is not the mean of its benchmarks {cells:?}",
                r.label
            )
        });
    }
}
