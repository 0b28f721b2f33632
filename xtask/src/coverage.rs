//! `cargo xtask coverage`: the empirical coverage of the calibrated prediction sets
//! (`ppide_predict::conformal`) per lead time, on Table 3's scenes and on the ETH/UCY
//! recordings, for docs/coverage.md.
//!
//! Two tiers, as docs/tables.md has: the fast section (the kinematic predictors: plain
//! arithmetic) is what `cargo test` and `--check` regenerate and compare; the full section
//! between its markers (AR, RBF, BP, the tuning grid, the pooling comparison; minutes in
//! release) only `cargo xtask coverage` rewrites. Numbers are compared at their printed
//! precision (`crate::fresh`), as the other generated documents are.

use crate::{TaskError, at};
use ppide_coverage::{
    Config, Coverage, DEFAULT_ALPHA, PEDESTRIAN_LEADS, PRIOR_SPEED, SCENE_LEADS, SCENE_ROUNDS,
    recordings, scenes,
};
use ppide_pedestrians::{BENCHMARKS, Recording, parse};
use ppide_predict::PredictorKind;
use ppide_predict::conformal::{ConformalSettings, DEFAULT_GAMMA, Pooling, SCORE_WINDOW};
use std::fmt::Write;
use std::ops::Range;

/// Where the results go, relative to the workspace root.
pub const COVERAGE_PATH: &str = "docs/coverage.md";
/// Marks the start of the full section, which the check keeps as it is.
pub const FULL_BEGIN: &str =
    "<!-- full section: begin (AR, RBF, BP, tuning; rewritten by `cargo xtask coverage` only) -->";
/// Marks its end.
pub const FULL_END: &str = "<!-- full section: end -->";
/// The full section, between the two markers.
pub const FULL_SECTION: crate::FullSection = crate::FullSection {
    begin: FULL_BEGIN,
    end: FULL_END,
};

/// The reported scenes: the first 100 of Table 3's seeds (1..=500).
pub const REPORTED_SEEDS: Range<u64> = 1..101;
/// The held-out scenes that tune the settings: seeds Table 3 never uses.
pub const TUNING_SEEDS: Range<u64> = 100_001..100_101;
/// Table 3's two sizes: (obstacles, vertices).
pub const SIZES: [(usize, usize); 2] = [(10, 50), (50, 250)];
/// The predictors of the fast section.
const FAST: [PredictorKind; 4] = [
    PredictorKind::Cv,
    PredictorKind::Ca,
    PredictorKind::Last,
    PredictorKind::LeastSquares,
];
/// The predictors of the full section.
const FULL: [PredictorKind; 3] = [PredictorKind::Ar, PredictorKind::Rbf, PredictorKind::Bp];
/// The predictors the target names: within 2 points of 1 − α at every lead.
const TARGETS: [PredictorKind; 3] = [PredictorKind::Cv, PredictorKind::Ar, PredictorKind::Bp];
/// The target's tolerance, in coverage (2 points).
const TARGET_GAP: f64 = 0.02;
/// The tuning's tolerance: settings whose worst lead on the held-out scenes is within this
/// of 1 − α compete on radius (half the target's, to leave room on unseen data).
const TUNE_GAP: f64 = 0.01;
/// The tuning grid.
const GAMMAS: [f64; 5] = [0.001, 0.002, 0.005, 0.01, 0.02];
const WINDOWS: [usize; 4] = [100, 300, 1000, 3000];
const PRIOR_SPEEDS: [f64; 4] = [0.5, 1.0, 1.5, 2.0];

/// The ETH/UCY benchmarks' recordings, parsed.
pub fn load() -> Result<Vec<(&'static str, Vec<Recording>)>, TaskError> {
    let dir = crate::workspace_root().join(crate::pedestrians::DATA_DIR);
    BENCHMARKS
        .iter()
        .map(|&(name, files)| {
            let recs = files
                .iter()
                .map(|f| {
                    let bytes = std::fs::read(dir.join(f)).map_err(at(&f))?;
                    parse(&bytes).map_err(at(&f))
                })
                .collect::<Result<Vec<_>, TaskError>>()?;
            Ok((name, recs))
        })
        .collect()
}

/// One measured row: a data set, a predictor, its coverage.
struct Row {
    data: String,
    kind: PredictorKind,
    coverage: Coverage,
}

fn scene_rows(seeds: &Range<u64>, kinds: &[PredictorKind], cfg: &Config) -> Vec<Row> {
    let mut rows = Vec::new();
    for (n, v) in SIZES {
        for &kind in kinds {
            let coverage = scenes(seeds.clone(), n, v, kind, SCENE_LEADS, cfg)
                .expect("Table 3's scenes generate and the defaults are valid");
            rows.push(Row {
                data: format!("{n} obstacles"),
                kind,
                coverage,
            });
        }
    }
    rows
}

fn pedestrian_rows(
    data: &[(&'static str, Vec<Recording>)],
    kinds: &[PredictorKind],
    cfg: &Config,
) -> Vec<Row> {
    let mut rows = Vec::new();
    for (name, recs) in data {
        for &kind in kinds {
            let coverage = recordings(recs, kind, PEDESTRIAN_LEADS, cfg)
                .expect("the recordings import and the defaults are valid");
            rows.push(Row {
                data: name.to_string(),
                kind,
                coverage,
            });
        }
    }
    rows
}

/// A table: one row per data set and predictor, one column per lead ("coverage % / mean
/// radius m"), then the predictions scored per lead and the worst lead's gap.
fn table(first: &str, rows: &[Row]) -> String {
    let leads = rows.first().map_or(0, |r| r.coverage.leads.len());
    let round = rows.first().map_or(1.0, |r| r.coverage.round);
    let mut out = format!("| {first} | predictor |");
    for k in 1..=leads {
        let _ = write!(out, " {:.1} s |", k as f64 * round);
    }
    out.push_str(" scored at lead 1 | worst gap / points |\n|---|---|");
    out.push_str(&"---|".repeat(leads + 2));
    out.push('\n');
    for r in rows {
        let _ = write!(out, "| {} | {} |", r.data, r.kind);
        for l in r.coverage.rows() {
            let _ = write!(out, " {:.1} / {:.2} |", 100.0 * l.coverage, l.mean_radius);
        }
        let scored = r.coverage.leads.first().map_or(0, |t| t.scored);
        let _ = writeln!(
            out,
            " {scored} | {:.1} |",
            100.0 * r.coverage.worst_gap(DEFAULT_ALPHA)
        );
    }
    out
}

/// The fast section: the protocol and the kinematic predictors' tables.
pub fn fast_markdown(data: &[(&'static str, Vec<Recording>)]) -> String {
    let cfg = Config::default();
    let mut out = String::new();
    out.push_str(&intro(&cfg));
    out.push_str(
        "## The kinematic predictors\n\nEach cell: the share of predictions whose true position \
         fell within the radius issued with them, %, and the mean radius, m. Column headings are \
         the lead time.\n\n",
    );
    let _ = writeln!(
        out,
        "Table 3's scenes (seeds {}..={}):\n",
        REPORTED_SEEDS.start,
        REPORTED_SEEDS.end - 1
    );
    out.push_str(&table("scenes", &scene_rows(&REPORTED_SEEDS, &FAST, &cfg)));
    out.push_str("\nETH/UCY (every recording in full; UNIV is its two recordings):\n\n");
    out.push_str(&table("benchmark", &pedestrian_rows(data, &FAST, &cfg)));
    out
}

fn intro(cfg: &Config) -> String {
    format!(
        "# Coverage of the prediction sets\n\n\
         Generated by `cargo xtask coverage`; do not edit by hand. `cargo xtask coverage --check` \
         (run by `cargo test`) fails when the fast section is stale; the full section between the \
         markers (AR, RBF, BP and the tuning, minutes in release) is rewritten by `cargo xtask \
         coverage` only. Numbers are compared at their printed precision.\n\n\
         `ppide_predict::conformal` turns a predictor's past errors into prediction sets: for every \
         lead time k, a radius r_k around the position predicted k rounds ahead that should hold \
         the true position with probability 1 − α. This file measures how often it does, online, \
         as the planner's loop would use the sets:\n\n\
         - Every round, every obstacle present is sensed (exactly), its predictions made 1..K \
           rounds ago are scored against where it is now, and it is predicted K rounds ahead by \
           the loop's own forecaster (`ppide_planner::Forecaster`: one predictor per coordinate \
           on the last 64 sensed poses, falling back to constant velocity and then to the last \
           pose while the history is short, with the timed mode's plausibility screen). Each \
           prediction gets the radius its class's calibrator issues then, and is covered when \
           its truth, k rounds later, lies within that radius.\n\
         - Calibration: adaptive conformal inference (Gibbs and Candès 2021) on the Euclidean \
           error, α = {}, learning rate γ = {}, the last {} scores per lead and class; the scores \
           of all obstacles are pooled in three classes decided when the prediction is made \
           (new: sensed once, no velocity yet; steady: last round's one-round-ahead error at \
           most the recent median; unsteady). Before a class has enough scores at a lead (19 at \
           level 0.05) its radius is the prior, {} m/s times the lead time, or the largest error \
           seen if larger; the mean radii below include those first rounds.\n\
         - Table 3's scenes: `ppide gen --dynamic` (100 m, obstacles up to 1.5 m/s, rounds of \
           1 s), the first {} rounds ({} s, about a Table 3 run), leads 1..{} (the loop's \
           horizon plus lookout).\n\
         - ETH/UCY: each recording imported as the crowd crossings import it (every pedestrian \
           present only while recorded; rounds of 0.4 s, the data's rate), all of it, leads \
           1..{} (4.8 s, the benchmark's 12 frames). A pedestrian who leaves and reappears \
           starts afresh.\n\n\
         What the sets cover: the obstacle's reference point (a pedestrian's position). A \
         rotating obstacle's other points also move by its turn, which the loop must add (as \
         today's error margins add the heading error times the obstacle's reach). Sensing is \
         exact here; with sensing noise the sets are calibrated against the sensed positions, \
         the only truth the robot has.\n\n\
         In the loop: `PredictionSets::new(n, α, K, &Prior::Proportional {{ per_lead: PRIOR_SPEED * \
         round }})` once per run; every round `observe(round, &sensed, &present)` before \
         predicting and `record(round, &predicted, &present)` after; `radius(i, k)` is obstacle \
         i's radius k rounds ahead.\n\n\
         Reproduce a row from the command line: `ppide evaluate --coverage --predictor cv \
         --dataset data/eth-ucy/biwi_eth.txt`, or `ppide evaluate --coverage --predictor ar \
         --scenes 100 --obstacles 50 --vertices 250` (seeds 1..100).\n\n",
        cfg.alpha,
        cfg.settings.gamma,
        cfg.settings.window,
        cfg.prior_speed,
        SCENE_ROUNDS,
        SCENE_ROUNDS,
        SCENE_LEADS,
        PEDESTRIAN_LEADS
    )
}

/// The full section: the learned predictors, the targets, the tuning and the pooling.
pub fn full_markdown(data: &[(&'static str, Vec<Recording>)], progress: &dyn Fn(&str)) -> String {
    let cfg = Config::default();
    let mut out = String::from("## AR and the networks\n\nAs above.\n\n");
    let clock = std::time::Instant::now();
    let scene = scene_rows(&REPORTED_SEEDS, &FULL, &cfg);
    progress(&format!(
        "coverage: full predictors on scenes, {:.0} s",
        clock.elapsed().as_secs_f64()
    ));
    let ped = pedestrian_rows(data, &FULL, &cfg);
    progress(&format!(
        "coverage: full predictors on pedestrians, {:.0} s",
        clock.elapsed().as_secs_f64()
    ));
    out.push_str("Table 3's scenes:\n\n");
    out.push_str(&table("scenes", &scene));
    out.push_str("\nETH/UCY:\n\n");
    out.push_str(&table("benchmark", &ped));
    let cv_scene = scene_rows(&REPORTED_SEEDS, &[PredictorKind::Cv], &cfg);
    let cv_ped = pedestrian_rows(data, &[PredictorKind::Cv], &cfg);
    let all: Vec<&Row> = scene
        .iter()
        .chain(&ped)
        .chain(&cv_scene)
        .chain(&cv_ped)
        .collect();
    out.push_str(&targets(&all));
    out.push_str(&tuning(progress));
    out.push_str(&pooling(data, progress));
    out
}

/// The target's verdict per predictor: every lead of every data set within 2 points.
fn targets(rows: &[&Row]) -> String {
    let mut out = format!(
        "\n## The target\n\nAt α = {DEFAULT_ALPHA}, coverage within {:.0} points of {:.0}% at every \
         lead, for cv, AR and BP, on both data sets:\n\n| predictor | worst lead, Table 3 | worst lead, ETH/UCY | target |\n|---|---|---|---|\n",
        100.0 * TARGET_GAP,
        100.0 * (1.0 - DEFAULT_ALPHA)
    );
    for kind in TARGETS {
        let worst = |pedestrians: bool| {
            rows.iter()
                .filter(|r| r.kind == kind && r.data.ends_with("obstacles") != pedestrians)
                .map(|r| {
                    let g = r.coverage.worst_gap(DEFAULT_ALPHA);
                    (g, r.data.clone())
                })
                .fold((0.0, String::new()), |a, b| if b.0 > a.0 { b } else { a })
        };
        let (s, sd) = worst(false);
        let (p, pd) = worst(true);
        let met = s <= TARGET_GAP && p <= TARGET_GAP;
        let _ = writeln!(
            out,
            "| {kind} | {:.1} points ({sd}) | {:.1} points ({pd}) | {} |",
            100.0 * s,
            100.0 * p,
            if met { "met" } else { "missed" }
        );
    }
    out
}

/// One tuning candidate's result.
struct Candidate {
    settings: ConformalSettings,
    prior_speed: f64,
    gap: f64,
    radius: f64,
}

/// The settings of the tuning grid measured on the held-out scenes, and the chosen one.
fn tune(progress: &dyn Fn(&str)) -> (Vec<Candidate>, usize) {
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
                let gap = rows
                    .iter()
                    .map(|r| r.coverage.worst_gap(DEFAULT_ALPHA))
                    .fold(0.0, f64::max);
                let radius =
                    rows.iter().map(|r| r.coverage.mean_radius()).sum::<f64>() / rows.len() as f64;
                out.push(Candidate {
                    settings: cfg.settings,
                    prior_speed,
                    gap,
                    radius,
                });
            }
        }
        progress(&format!("coverage: tuned γ = {gamma}"));
    }
    let eligible = |c: &Candidate| c.gap <= TUNE_GAP;
    let best = (0..out.len())
        .filter(|&i| eligible(&out[i]))
        .min_by(|&a, &b| out[a].radius.total_cmp(&out[b].radius))
        .or_else(|| (0..out.len()).min_by(|&a, &b| out[a].gap.total_cmp(&out[b].gap)))
        .unwrap_or(0);
    (out, best)
}

fn tuning(progress: &dyn Fn(&str)) -> String {
    let (grid, best) = tune(progress);
    let chosen = &grid[best];
    let defaults = (DEFAULT_GAMMA, SCORE_WINDOW, PRIOR_SPEED);
    let picked = (
        chosen.settings.gamma,
        chosen.settings.window,
        chosen.prior_speed,
    );
    if defaults != picked {
        progress(&format!(
            "coverage: WARNING: the tuning picks γ, window, prior = {picked:?}, the code's defaults are {defaults:?}"
        ));
    }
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
    for row in grid.chunks(PRIOR_SPEEDS.len()) {
        let s = row[0].settings;
        let _ = write!(out, "| {} | {} |", s.gamma, s.window);
        for c in row {
            let mark = if std::ptr::eq(c, chosen) {
                " **(chosen)**"
            } else {
                ""
            };
            let _ = write!(out, " {:.1} / {:.2}{mark} |", 100.0 * c.gap, c.radius);
        }
        out.push('\n');
    }
    out
}

/// Why the scores are pooled by class: the three poolings side by side.
fn pooling(data: &[(&'static str, Vec<Recording>)], progress: &dyn Fn(&str)) -> String {
    let mut out = String::from(
        "\n## Why pooled, and by class\n\nThe same measurement with the obstacles' scores \
         calibrated per obstacle (each obstacle its own calibrator), pooled (one calibrator for \
         all) and pooled by class (the default), cv and AR, on the held-out scenes and on \
         ETH/UCY. Each cell: worst lead's distance from 95%, points / mean radius over the \
         leads, m.\n\n| data | predictor | per obstacle | pooled | by class |\n|---|---|---|---|---|\n",
    );
    for kind in [PredictorKind::Cv, PredictorKind::Ar] {
        let per = [Pooling::PerObstacle, Pooling::Pooled, Pooling::Classes].map(|pooling| {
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
        for i in 0..per[0].len() {
            let _ = write!(out, "| {} | {kind} |", per[0][i].data);
            for p in &per {
                let c = &p[i].coverage;
                let _ = write!(
                    out,
                    " {:.1} / {:.2} |",
                    100.0 * c.worst_gap(DEFAULT_ALPHA),
                    c.mean_radius()
                );
            }
            out.push('\n');
        }
        progress(&format!("coverage: pooling compared for {kind}"));
    }
    out
}

/// The file as the check expects it: a fresh fast section before the file's own full one.
pub fn markdown_keeping_full(data: &[(&'static str, Vec<Recording>)], current: &str) -> String {
    FULL_SECTION.assemble(&fast_markdown(data), &FULL_SECTION.of(current))
}
