//! docs/coverage.md's full section: measured (minutes in release), held as the figures it
//! prints ([`Full`]) and rendered from them, so that the check (`super::check`) can read the
//! committed section back into the same figures and render it again.

use super::*;

/// A predictor's worst lead on one data set: its gap (points; `None`: some lead had nothing
/// scored) and where.
#[derive(Debug, Clone, PartialEq)]
pub struct Worst {
    /// The gap, points.
    pub gap: Option<f64>,
    /// The data set it is on.
    pub data: String,
}

/// The target's verdict for one predictor.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// The predictor.
    pub kind: PredictorKind,
    /// Its worst lead over Table 3's scenes.
    pub scenes: Worst,
    /// Its worst lead over ETH/UCY.
    pub pedestrians: Worst,
    /// Whether both are within the target (`None`: a gap is unknown).
    pub met: Option<bool>,
}

/// One setting of the tuning grid and what it gave on the held-out scenes.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// ACI's learning rate.
    pub gamma: f64,
    /// Scores kept per lead.
    pub window: usize,
    /// The prior's speed, m/s.
    pub prior_speed: f64,
    /// The worst lead's gap over both sizes and both predictors, points.
    pub gap: Option<f64>,
    /// The mean radius over leads, sizes and predictors, m.
    pub radius: Option<f64>,
}

/// One row of the pooling comparison: per pooling (per obstacle, pooled, by class) the
/// worst lead's gap (points) and the mean radius over the leads (m).
#[derive(Debug, Clone, PartialEq)]
pub struct PoolRow {
    /// The data set.
    pub data: String,
    /// The predictor.
    pub kind: PredictorKind,
    /// Per pooling, in `POOLINGS` order.
    pub cells: Vec<(Option<f64>, Option<f64>)>,
}

/// The poolings compared, in their columns' order.
pub const POOLINGS: [Pooling; 3] = [Pooling::PerObstacle, Pooling::Pooled, Pooling::Classes];
/// The predictors of the pooling comparison.
pub const POOLED_KINDS: [PredictorKind; 2] = [PredictorKind::Cv, PredictorKind::Ar];

/// The full section's figures, as printed.
#[derive(Debug, Clone, PartialEq)]
pub struct Full {
    /// AR, RBF and BP on Table 3's scenes.
    pub scenes: LeadTable,
    /// On ETH/UCY.
    pub pedestrians: LeadTable,
    /// The target per predictor of `TARGETS`.
    pub targets: Vec<Target>,
    /// The tuning grid: γ, then window, then prior speed, in the constants' order.
    pub grid: Vec<Candidate>,
    /// The chosen setting's index in `grid`.
    pub chosen: usize,
    /// The pooling comparison, `POOLED_KINDS` in turn.
    pub pooling: Vec<PoolRow>,
}

/// Measures the full section (minutes in release).
pub fn measure(data: &[(&'static str, Vec<Recording>)], progress: &dyn Fn(&str)) -> Full {
    let cfg = Config::default();
    let clock = std::time::Instant::now();
    let scenes = LeadTable::of(&scene_rows(&REPORTED_SEEDS, &FULL, &cfg));
    progress(&format!(
        "coverage: full predictors on scenes, {:.0} s",
        clock.elapsed().as_secs_f64()
    ));
    let pedestrians = LeadTable::of(&pedestrian_rows(data, &FULL, &cfg));
    progress(&format!(
        "coverage: full predictors on pedestrians, {:.0} s",
        clock.elapsed().as_secs_f64()
    ));
    let cv_scene = LeadTable::of(&scene_rows(&REPORTED_SEEDS, &[PredictorKind::Cv], &cfg));
    let cv_ped = LeadTable::of(&pedestrian_rows(data, &[PredictorKind::Cv], &cfg));
    let all: Vec<&Line> = [&scenes, &pedestrians, &cv_scene, &cv_ped]
        .iter()
        .flat_map(|t| &t.lines)
        .collect();
    let targets = targets(&all);
    let grid = tune(progress);
    let chosen = choose(&grid);
    let pooling = POOLED_KINDS
        .iter()
        .flat_map(|&kind| {
            let rows = pool_rows(data, kind);
            progress(&format!("coverage: pooling compared for {kind}"));
            rows
        })
        .collect();
    Full {
        scenes,
        pedestrians,
        targets,
        grid,
        chosen,
        pooling,
    }
}

/// Whether a table row is on Table 3's scenes (else on ETH/UCY).
pub(super) fn on_scenes(line: &Line) -> bool {
    line.data.ends_with("obstacles")
}

/// The largest gap among `lines` and the first row with it; unknown if any row's is.
pub(super) fn worst<'a>(lines: impl Iterator<Item = &'a Line>) -> Worst {
    let mut out: Option<(f64, &str)> = None;
    for l in lines {
        let Some(g) = l.gap else {
            return Worst {
                gap: None,
                data: l.data.clone(),
            };
        };
        if out.is_none_or(|(best, _)| g > best) {
            out = Some((g, &l.data));
        }
    }
    Worst {
        gap: out.map(|(g, _)| g),
        data: out.map_or(String::new(), |(_, d)| d.to_string()),
    }
}

/// The target's rule: met when both worst leads are within [`TARGET_GAP`].
pub(super) fn verdict(scenes: &Worst, pedestrians: &Worst) -> Option<bool> {
    let within = |w: &Worst| w.gap.map(|g| g <= 100.0 * TARGET_GAP);
    Some(within(scenes)? && within(pedestrians)?)
}

/// The target's verdict per predictor of `TARGETS`: every lead of every data set.
pub(super) fn targets(all: &[&Line]) -> Vec<Target> {
    TARGETS
        .iter()
        .map(|&kind| {
            let of = |scenes: bool| {
                worst(
                    all.iter()
                        .copied()
                        .filter(|l| l.kind == kind && on_scenes(l) == scenes),
                )
            };
            let (scenes, pedestrians) = (of(true), of(false));
            Target {
                kind,
                met: verdict(&scenes, &pedestrians),
                scenes,
                pedestrians,
            }
        })
        .collect()
}

/// The tuning grid measured on the held-out scenes, cv and AR at both sizes.
fn tune(progress: &dyn Fn(&str)) -> Vec<Candidate> {
    let mut out = Vec::new();
    for &gamma in &GAMMAS {
        for &window in &WINDOWS {
            for &prior_speed in &PRIOR_SPEEDS {
                let cfg = Config {
                    settings: ConformalSettings { gamma, window },
                    prior_speed,
                    ..Config::default()
                };
                let rows = scene_rows(&TUNING_SEEDS, &[PredictorKind::Cv, PredictorKind::Ar], &cfg);
                let lines: Vec<Line> = rows.iter().map(Line::of).collect();
                let radii: Option<Vec<f64>> =
                    rows.iter().map(|r| r.coverage.mean_radius()).collect();
                out.push(Candidate {
                    gamma,
                    window,
                    prior_speed,
                    gap: worst(lines.iter()).gap,
                    radius: radii.map(|r| r.iter().sum::<f64>() / r.len() as f64),
                });
            }
        }
        progress(&format!("coverage: tuned γ = {gamma}"));
    }
    out
}

/// The tuning's rule: among the settings within [`TUNE_GAP`], the smallest mean radius;
/// if none is within it, the smallest gap.
pub(super) fn choose(grid: &[Candidate]) -> usize {
    let eligible =
        |c: &Candidate| c.gap.is_some_and(|g| g <= 100.0 * TUNE_GAP) && c.radius.is_some();
    let key = |x: Option<f64>| x.unwrap_or(f64::INFINITY);
    (0..grid.len())
        .filter(|&i| eligible(&grid[i]))
        .min_by(|&a, &b| key(grid[a].radius).total_cmp(&key(grid[b].radius)))
        .or_else(|| (0..grid.len()).min_by(|&a, &b| key(grid[a].gap).total_cmp(&key(grid[b].gap))))
        .unwrap_or(0)
}

/// The pooling comparison's rows for `kind`: the held-out scenes at both sizes, then ETH/UCY.
pub fn pool_rows(data: &[(&'static str, Vec<Recording>)], kind: PredictorKind) -> Vec<PoolRow> {
    let per = POOLINGS.map(|pooling| {
        let cfg = Config {
            pooling,
            ..Config::default()
        };
        let mut rows = scene_rows(&TUNING_SEEDS, &[kind], &cfg);
        for r in &mut rows {
            r.data = format!("{}, held-out seeds", r.data);
        }
        rows.extend(pedestrian_rows(data, &[kind], &cfg));
        rows
    });
    (0..per[0].len())
        .map(|i| PoolRow {
            data: per[0][i].data.clone(),
            kind,
            cells: per
                .iter()
                .map(|p| {
                    let c = &p[i].coverage;
                    (
                        c.worst_gap(DEFAULT_ALPHA).map(|g| 100.0 * g),
                        c.mean_radius(),
                    )
                })
                .collect(),
        })
        .collect()
}

/// The full section's text.
pub fn render(full: &Full) -> String {
    let mut out = String::from("## AR and the networks\n\nAs above.\n\n");
    out.push_str("Table 3's scenes:\n\n");
    out.push_str(&full.scenes.render("scenes"));
    out.push_str("\nETH/UCY:\n\n");
    out.push_str(&full.pedestrians.render("benchmark"));
    out.push_str(&render_targets(&full.targets));
    out.push_str(&render_tuning(&full.grid, full.chosen));
    out.push_str(&render_pooling(&full.pooling));
    out
}

/// A worst lead as its cell shows it.
pub(super) fn worst_cell(w: &Worst) -> String {
    match w.gap {
        Some(g) => format!("{g:.1} points ({})", w.data),
        None => "n/a".into(),
    }
}

/// A verdict as its cell shows it.
pub(super) fn verdict_cell(met: Option<bool>) -> &'static str {
    match met {
        Some(true) => "met",
        Some(false) => "missed",
        None => "n/a",
    }
}

fn render_targets(targets: &[Target]) -> String {
    let mut out = format!(
        "\n## The target\n\nAt α = {DEFAULT_ALPHA}, coverage within {:.0} points of {:.0}% at every \
         lead, for cv, AR and BP, on both data sets:\n\n| predictor | worst lead, Table 3 | worst lead, ETH/UCY | target |\n|---|---|---|---|\n",
        100.0 * TARGET_GAP,
        100.0 * (1.0 - DEFAULT_ALPHA)
    );
    for t in targets {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} |",
            t.kind,
            worst_cell(&t.scenes),
            worst_cell(&t.pedestrians),
            verdict_cell(t.met)
        );
    }
    out
}

fn render_tuning(grid: &[Candidate], chosen: usize) -> String {
    let defaults = (DEFAULT_GAMMA, SCORE_WINDOW, PRIOR_SPEED);
    let picked = grid
        .get(chosen)
        .map_or(defaults, |c| (c.gamma, c.window, c.prior_speed));
    let mut out = format!(
        "\n## Tuning: which data chose what\n\n\
         γ, the window and the prior's speed were chosen on held-out scenes only: Table 3's \
         generator at seeds {}..={} (Table 3 reports seeds 1..500; this file seeds {}..={}), \
         10 and 50 obstacles, cv and AR, {} rounds each. Among the settings whose worst lead \
         (over both sizes and both predictors) is within {:.0} point of 95%, the one with the \
         smallest mean radius (over leads, sizes and predictors) is the default: γ = {}, window \
         {}, prior {} m/s (the code's defaults: γ = {}, window {}, prior {} m/s). The ETH/UCY \
         recordings tuned nothing: every figure on them is on data the settings never saw. The \
         design (pooling by class, below) was chosen while looking at both.\n\n\
         Each cell: worst lead's distance from 95%, points / mean radius, m.\n\n| γ | window |",
        TUNING_SEEDS.start,
        TUNING_SEEDS.end - 1,
        REPORTED_SEEDS.start,
        REPORTED_SEEDS.end - 1,
        SCENE_ROUNDS,
        100.0 * TUNE_GAP,
        picked.0,
        picked.1,
        picked.2,
        defaults.0,
        defaults.1,
        defaults.2,
    );
    for s in PRIOR_SPEEDS {
        let _ = write!(out, " prior {s} m/s |");
    }
    out.push_str("\n|---|---|");
    out.push_str(&"---|".repeat(PRIOR_SPEEDS.len()));
    out.push('\n');
    for (r, row) in grid.chunks(PRIOR_SPEEDS.len()).enumerate() {
        let _ = write!(out, "| {} | {} |", row[0].gamma, row[0].window);
        for (k, c) in row.iter().enumerate() {
            let mark = if r * PRIOR_SPEEDS.len() + k == chosen {
                " **(chosen)**"
            } else {
                ""
            };
            let _ = write!(out, " {} / {}{mark} |", fixed(c.gap, 1), fixed(c.radius, 2));
        }
        out.push('\n');
    }
    out
}

fn render_pooling(rows: &[PoolRow]) -> String {
    let mut out = String::from(
        "\n## Why pooled, and by class\n\nThe same measurement with the obstacles' scores \
         calibrated per obstacle (each obstacle its own calibrator), pooled (one calibrator for \
         all) and pooled by class (the default), cv and AR, on the held-out scenes and on \
         ETH/UCY. Each cell: worst lead's distance from 95%, points / mean radius over the \
         leads, m.\n\n| data | predictor | per obstacle | pooled | by class |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        out.push_str(&pool_line(r));
    }
    out
}

/// One row of the pooling comparison as printed.
pub(super) fn pool_line(r: &PoolRow) -> String {
    let mut out = format!("| {} | {} |", r.data, r.kind);
    for &(g, m) in &r.cells {
        let _ = write!(out, " {} / {} |", fixed(g, 1), fixed(m, 2));
    }
    out.push('\n');
    out
}
