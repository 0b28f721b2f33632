//! The check of docs/coverage.md's full section, which `cargo test` cannot afford to rebuild
//! (`crate::sections` says how such a section is checked).
//!
//! - Its tables are read back into the figures of [`Full`], with the labels the code writes,
//!   in its order; rendered again by the builder, they must give the committed text.
//! - Each row's worst gap is its largest lead's distance from 95%, and its count scored at
//!   lead 1 is the fast section's for that data set (the predictor does not change which
//!   predictions are scored).
//! - The target's figures are the worst rows' of the tables above (cv's: the fast section's,
//!   measured now), and each verdict follows from its figures by the target's rule.
//! - The chosen tuning cell follows from the grid by the tuning's rule, holds the code's
//!   defaults, and is the by-class measurement of the pooling comparison.
//! - cv's rows of the pooling comparison are measured now and must be the committed ones; the
//!   by-class column on ETH/UCY is the tables' measurement.

use super::full::*;
use super::*;
use crate::sections::{self, Problems, Table};

/// What the check measures (cheap: cv and the kinematic predictors, seconds in release).
pub struct Cheap {
    /// The fast section's tables.
    pub fast: FastTables,
    /// cv's rows of the pooling comparison.
    pub cv_pooling: Vec<PoolRow>,
}

/// Measures what the check needs.
pub fn cheap(data: &[(&'static str, Vec<Recording>)]) -> Cheap {
    Cheap {
        fast: fast_tables(data),
        cv_pooling: pool_rows(data, PredictorKind::Cv),
    }
}

/// 1 − α, in points.
const TARGET_POINTS: f64 = 100.0 * (1.0 - DEFAULT_ALPHA);
/// One unit in the last printed digit: gaps and coverage (points, 1 decimal), radii (m, 2).
const POINT: f64 = 0.1;
const METRE: f64 = 0.01;

/// What is wrong with `section`, docs/coverage.md's full section (between its markers).
pub fn problems(section: &str, cheap: &Cheap) -> Problems {
    let full = match parse(section, &cheap.fast) {
        Ok(full) => full,
        Err(e) => return Problems(vec![e]),
    };
    let mut p = Problems::default();
    let rebuilt = render(&full);
    p.check_rendered(section, &rebuilt);
    rows_follow(&full, &cheap.fast, &mut p);
    targets_follow(&full, &cheap.fast, &mut p);
    tuning_follows(&full, &mut p);
    pooling_follows(&full, cheap, &mut p);
    p
}

fn parse(section: &str, fast: &FastTables) -> Result<Full, String> {
    let t = sections::tables(section);
    if t.len() != 5 {
        return Err(format!(
            "{} tables, the builder writes 5 (AR and the networks on the scenes and on ETH/UCY, the target, the tuning, the pooling)",
            t.len()
        ));
    }
    let scene_data: Vec<String> = SIZES.iter().map(|&(n, _)| scene_label(n)).collect();
    let ped_data: Vec<String> = BENCHMARKS.iter().map(|b| b.0.to_string()).collect();
    let labels = |data: &[String], kinds: &[PredictorKind]| -> Vec<Vec<String>> {
        data.iter()
            .flat_map(|d| kinds.iter().map(move |k| vec![d.clone(), k.to_string()]))
            .collect()
    };
    let scenes = lead_table(
        &t[0],
        "the scenes' table",
        &labels(&scene_data, &FULL),
        &fast.scenes,
    )?;
    let pedestrians = lead_table(
        &t[1],
        "ETH/UCY's table",
        &labels(&ped_data, &FULL),
        &fast.pedestrians,
    )?;
    let targets = parse_targets(&t[2])?;
    let (grid, chosen) = parse_grid(&t[3])?;
    let mut pool_labels = Vec::new();
    for kind in POOLED_KINDS {
        let held: Vec<String> = scene_data
            .iter()
            .map(|d| format!("{d}, held-out seeds"))
            .collect();
        pool_labels.extend(labels(&held, &[kind]));
        pool_labels.extend(labels(&ped_data, &[kind]));
    }
    let pooling = sections::labelled(&t[4], "the pooling table", &pool_labels)?
        .iter()
        .zip(&pool_labels)
        .map(|(cells, l)| {
            Ok(PoolRow {
                data: l[0].clone(),
                kind: kind_of(&l[1]),
                cells: cells
                    .iter()
                    .map(|c| sections::pair(c))
                    .collect::<Result<_, _>>()?,
            })
        })
        .collect::<Result<_, String>>()?;
    Ok(Full {
        scenes,
        pedestrians,
        targets,
        grid,
        chosen,
        pooling,
    })
}

/// The predictor a label names (labels come from the code, so it is one of these).
fn kind_of(label: &str) -> PredictorKind {
    FAST.iter()
        .chain(&FULL)
        .copied()
        .find(|k| k.to_string() == label)
        .unwrap_or(PredictorKind::Cv)
}

/// A coverage table read back, its lead columns those of the fast table on the same data.
fn lead_table(
    t: &Table,
    what: &str,
    labels: &[Vec<String>],
    like: &LeadTable,
) -> Result<LeadTable, String> {
    let rows = sections::labelled(t, what, labels)?;
    let lines = rows
        .iter()
        .zip(labels)
        .map(|(cells, l)| {
            if cells.len() != like.leads + 2 {
                return Err(format!(
                    "{what}, {} {}: {} cells after the labels, the builder writes {} leads and 2 more",
                    l[0],
                    l[1],
                    cells.len(),
                    like.leads
                ));
            }
            Ok(Line {
                data: l[0].clone(),
                kind: kind_of(&l[1]),
                leads: cells[..like.leads]
                    .iter()
                    .map(|c| sections::pair(c))
                    .collect::<Result<_, _>>()?,
                scored: sections::count(&cells[like.leads])?,
                gap: sections::figure(&cells[like.leads + 1])?,
            })
        })
        .collect::<Result<_, String>>()?;
    Ok(LeadTable {
        round: like.round,
        leads: like.leads,
        lines,
    })
}

fn parse_worst(cell: &str) -> Result<Worst, String> {
    if cell == "n/a" {
        return Ok(Worst {
            gap: None,
            data: String::new(),
        });
    }
    let (g, data) = cell
        .strip_suffix(')')
        .and_then(|c| c.split_once(" points ("))
        .ok_or_else(|| format!("`{cell}` is not `G points (DATA)`"))?;
    Ok(Worst {
        gap: Some(sections::number(g)?),
        data: data.to_string(),
    })
}

fn parse_targets(t: &Table) -> Result<Vec<Target>, String> {
    let labels: Vec<Vec<String>> = TARGETS.iter().map(|k| vec![k.to_string()]).collect();
    sections::labelled(t, "the target's table", &labels)?
        .iter()
        .zip(TARGETS)
        .map(|(cells, kind)| {
            let [s, p, v] = cells else {
                return Err(format!(
                    "the target's table, {kind}: {} cells",
                    cells.len() + 1
                ));
            };
            let met = match v.as_str() {
                "met" => Some(true),
                "missed" => Some(false),
                "n/a" => None,
                other => return Err(format!("the target's table, {kind}: verdict `{other}`")),
            };
            Ok(Target {
                kind,
                scenes: parse_worst(s)?,
                pedestrians: parse_worst(p)?,
                met,
            })
        })
        .collect()
}

fn parse_grid(t: &Table) -> Result<(Vec<Candidate>, usize), String> {
    let labels: Vec<Vec<String>> = GAMMAS
        .iter()
        .flat_map(|g| {
            WINDOWS
                .iter()
                .map(move |w| vec![g.to_string(), w.to_string()])
        })
        .collect();
    let rows = sections::labelled(t, "the tuning grid", &labels)?;
    let (mut grid, mut chosen) = (Vec::new(), Vec::new());
    for (cells, l) in rows.iter().zip(&labels) {
        if cells.len() != PRIOR_SPEEDS.len() {
            return Err(format!(
                "the tuning grid, γ {} window {}: {} cells",
                l[0],
                l[1],
                cells.len()
            ));
        }
        for (cell, &prior_speed) in cells.iter().zip(&PRIOR_SPEEDS) {
            let plain = cell.strip_suffix(" **(chosen)**");
            if plain.is_some() {
                chosen.push(grid.len());
            }
            let (gap, radius) = sections::pair(plain.unwrap_or(cell))?;
            grid.push(Candidate {
                gamma: l[0].parse().map_err(|_| "γ".to_string())?,
                window: l[1].parse().map_err(|_| "window".to_string())?,
                prior_speed,
                gap,
                radius,
            });
        }
    }
    match chosen[..] {
        [one] => Ok((grid, one)),
        _ => Err(format!(
            "the tuning grid marks {} cells chosen, not one",
            chosen.len()
        )),
    }
}

/// Each row's gap is its worst lead's; its count scored is the fast section's.
fn rows_follow(full: &Full, fast: &FastTables, p: &mut Problems) {
    let pairs = [
        (&full.scenes, &fast.scenes),
        (&full.pedestrians, &fast.pedestrians),
    ];
    for (table, fast) in pairs {
        for l in &table.lines {
            let name = format!("{} {}", l.data, l.kind);
            let derived: Option<Vec<f64>> = l
                .leads
                .iter()
                .map(|&(c, _)| c.map(|c| (c - TARGET_POINTS).abs()))
                .collect();
            let derived = derived.and_then(|d| d.into_iter().reduce(f64::max));
            p.check(
                match (l.gap, derived) {
                    (Some(g), Some(d)) => sections::shows(g, d, POINT),
                    (None, None) => true,
                    _ => false,
                },
                || {
                    format!(
                        "{name}: worst gap {:?} points, its leads give {derived:?}",
                        l.gap
                    )
                },
            );
            let in_range = l.leads.iter().all(|&(c, r)| {
                c.is_none_or(|c| (0.0..=100.0).contains(&c)) && r.is_none_or(|r| r >= 0.0)
            });
            p.check(in_range, || {
                format!("{name}: a coverage outside 0..100% or a negative radius")
            });
            let scored = fast
                .lines
                .iter()
                .find(|f| f.data == l.data)
                .map(|f| f.scored);
            p.check(scored == Some(l.scored), || {
                format!(
                    "{name}: {} scored at lead 1, the fast section's {scored:?}",
                    l.scored
                )
            });
        }
    }
}

/// The target's figures are the tables' worst rows, and its verdicts follow from them.
fn targets_follow(full: &Full, fast: &FastTables, p: &mut Problems) {
    let lines: Vec<&Line> = [
        &full.scenes,
        &full.pedestrians,
        &fast.scenes,
        &fast.pedestrians,
    ]
    .iter()
    .flat_map(|t| &t.lines)
    .collect();
    let derived = targets(&lines);
    for (t, d) in full.targets.iter().zip(&derived) {
        for (w, dw, side) in [
            (&t.scenes, &d.scenes, "Table 3"),
            (&t.pedestrians, &d.pedestrians, "ETH/UCY"),
        ] {
            // The named data set's own row must show the figure, and no row may show more.
            let named = lines
                .iter()
                .find(|l| l.kind == t.kind && l.data == w.data)
                .and_then(|l| l.gap);
            let ok = match (w.gap, dw.gap, named) {
                (Some(g), Some(worst), Some(n)) => {
                    sections::shows(g, worst, POINT) && sections::shows(g, n, POINT)
                }
                (None, None, _) => true,
                _ => false,
            };
            p.check(ok, || {
                format!(
                    "the target, {} on {side}: `{}`, the tables give `{}`",
                    t.kind,
                    worst_cell(w),
                    worst_cell(dw)
                )
            });
        }
        // The rule on the printed figures; a figure printed at the limit may be either side.
        let at_limit = |w: &Worst| w.gap.is_some_and(|g| (g - 100.0 * TARGET_GAP).abs() < 1e-9);
        let rule = verdict(&t.scenes, &t.pedestrians);
        p.check(
            t.met == rule || at_limit(&t.scenes) || at_limit(&t.pedestrians),
            || {
                format!(
                    "the target, {}: `{}`, but its figures make it `{}`",
                    t.kind,
                    verdict_cell(t.met),
                    verdict_cell(rule)
                )
            },
        );
    }
}

/// The chosen cell follows from the grid by the tuning's rule and holds the defaults, which
/// the pooling comparison measured by class.
fn tuning_follows(full: &Full, p: &mut Problems) {
    let grid = &full.grid;
    let c = &grid[full.chosen];
    let limit = 100.0 * TUNE_GAP;
    // Printed below the limit: surely within it; printed at it: either.
    let surely = |x: &Candidate| x.gap.is_some_and(|g| g < limit - 1e-9) && x.radius.is_some();
    let maybe = |x: &Candidate| x.gap.is_some_and(|g| g <= limit + 1e-9) && x.radius.is_some();
    let radius = |x: &Candidate| x.radius.unwrap_or(f64::INFINITY);
    let gap = |x: &Candidate| x.gap.unwrap_or(f64::INFINITY);
    let follows = if maybe(c) {
        !grid.iter().any(|x| surely(x) && radius(x) < radius(c))
    } else {
        !grid.iter().any(surely) && !grid.iter().any(|x| gap(x) < gap(c))
    };
    p.check(follows, || {
        format!(
            "the tuning chose γ {}, window {}, prior {} m/s, which the rule (within {limit} point, then the smallest radius) does not pick from the grid's figures",
            c.gamma, c.window, c.prior_speed
        )
    });
    let defaults = (DEFAULT_GAMMA, SCORE_WINDOW, PRIOR_SPEED);
    p.check((c.gamma, c.window, c.prior_speed) == defaults, || {
        "the chosen cell is not the code's defaults, which the text says it is".into()
    });
    let Some(d) = grid
        .iter()
        .find(|x| (x.gamma, x.window, x.prior_speed) == defaults)
    else {
        p.push("the tuning grid has no cell with the code's defaults".into());
        return;
    };
    let by_class: Vec<(Option<f64>, Option<f64>)> = full
        .pooling
        .iter()
        .filter(|r| r.data.ends_with("held-out seeds"))
        .filter_map(|r| r.cells.last().copied())
        .collect();
    let gap = by_class.iter().map(|c| c.0).collect::<Option<Vec<f64>>>();
    let gap = gap.and_then(|g| g.into_iter().reduce(f64::max));
    let radii = by_class.iter().map(|c| c.1).collect::<Option<Vec<f64>>>();
    let mean = radii.map(|r| r.iter().sum::<f64>() / r.len() as f64);
    let ok = match (d.gap, gap, d.radius, mean) {
        (Some(g), Some(bg), Some(r), Some(m)) => {
            sections::shows(g, bg, POINT) && (r - m).abs() <= METRE + 1e-9
        }
        _ => false,
    };
    p.check(ok, || {
        format!(
            "the defaults' cell ({:?} / {:?}) is not the by-class measurement on the held-out scenes (worst {gap:?} points, mean radius {mean:?} m)",
            d.gap, d.radius
        )
    });
}

/// cv's rows are what cv gives now; the by-class column on ETH/UCY is the tables'.
fn pooling_follows(full: &Full, cheap: &Cheap, p: &mut Problems) {
    let cv = full.pooling.iter().filter(|r| r.kind == PredictorKind::Cv);
    for (committed, now) in cv.zip(&cheap.cv_pooling) {
        let (a, b) = (pool_line(committed), pool_line(now));
        p.check(crate::fresh::same_at_printed_precision(&a, &b), || {
            format!(
                "pooling, {} cv: committed `{}`, measured now `{}`",
                committed.data,
                a.trim(),
                b.trim()
            )
        });
    }
    let tables = [&full.pedestrians, &cheap.fast.pedestrians];
    for r in full
        .pooling
        .iter()
        .filter(|r| !r.data.ends_with("held-out seeds"))
    {
        let Some(line) = tables
            .iter()
            .flat_map(|t| &t.lines)
            .find(|l| l.kind == r.kind && l.data == r.data)
        else {
            p.push(format!(
                "pooling, {} {}: no such row in the tables",
                r.data, r.kind
            ));
            continue;
        };
        let radii: Option<Vec<f64>> = line.leads.iter().map(|l| l.1).collect();
        let mean = radii.map(|r| r.iter().sum::<f64>() / r.len() as f64);
        let ok = match (r.cells.last(), line.gap, mean) {
            (Some(&(Some(g), Some(m))), Some(lg), Some(lm)) => {
                sections::shows(g, lg, POINT) && (m - lm).abs() <= METRE + 1e-9
            }
            _ => false,
        };
        p.check(ok, || {
            format!(
                "pooling, {} {}: by class {:?}, the table's row gives worst {:?} points, mean radius {mean:?} m",
                r.data, r.kind, r.cells.last(), line.gap
            )
        });
    }
}
