//! `cargo xtask coverage`: the empirical coverage of the calibrated prediction sets
//! (`ppide_predict::conformal`) per lead time, on Table 3's scenes and on the ETH/UCY
//! recordings, for docs/coverage.md.
//!
//! Two tiers, as docs/tables.md has: the fast section (the kinematic predictors: plain
//! arithmetic) is what `cargo test` and `--check` regenerate and compare; the full section
//! between its markers (AR, RBF, BP, the tuning grid, the pooling comparison; minutes in
//! release) only `cargo xtask coverage` rewrites, and the check reads back (`check`). Numbers
//! are compared at their printed precision (`crate::fresh`), as the other generated documents
//! are.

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

mod check;
mod full;

pub use check::{Cheap, cheap, problems as full_problems};
pub use full::{Candidate, Full, PoolRow, Target, Worst, measure as measure_full, pool_rows};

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
                data: scene_label(n),
                kind,
                coverage,
            });
        }
    }
    rows
}

/// The data label of Table 3's scenes of `n` obstacles.
fn scene_label(n: usize) -> String {
    format!("{n} obstacles")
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

/// A table row as printed: the data set, the predictor, per lead its coverage (%) and mean
/// radius (m), the predictions scored at lead 1 and the worst lead's gap (points). `None`:
/// nothing scored, printed "n/a".
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// The data set.
    pub data: String,
    /// The predictor.
    pub kind: PredictorKind,
    /// Per lead: coverage, %, and mean radius, m.
    pub leads: Vec<(Option<f64>, Option<f64>)>,
    /// Predictions scored at lead 1.
    pub scored: u64,
    /// The largest distance of a lead's coverage from 1 − α, points.
    pub gap: Option<f64>,
}

impl Line {
    fn of(r: &Row) -> Line {
        Line {
            data: r.data.clone(),
            kind: r.kind,
            leads: r
                .coverage
                .rows()
                .iter()
                .map(|l| (l.coverage.map(|c| 100.0 * c), l.mean_radius))
                .collect(),
            scored: r.coverage.leads.first().map_or(0, |t| t.scored),
            gap: r.coverage.worst_gap(DEFAULT_ALPHA).map(|g| 100.0 * g),
        }
    }
}

/// A table of coverage per lead: its rows and its lead columns (how many, seconds a round).
#[derive(Debug, Clone, PartialEq)]
pub struct LeadTable {
    /// Seconds per round.
    pub round: f64,
    /// Lead columns.
    pub leads: usize,
    /// The rows.
    pub lines: Vec<Line>,
}

impl LeadTable {
    fn of(rows: &[Row]) -> LeadTable {
        // Without rows there are no lead columns to head, so no round to state.
        let (round, leads) = rows
            .first()
            .map_or((0.0, 0), |r| (r.coverage.round, r.coverage.leads.len()));
        LeadTable {
            round,
            leads,
            lines: rows.iter().map(Line::of).collect(),
        }
    }

    /// The table: one row per data set and predictor, one column per lead ("coverage % /
    /// mean radius m"), then the predictions scored at lead 1 and the worst lead's gap.
    fn render(&self, first: &str) -> String {
        let mut out = format!("| {first} | predictor |");
        for k in 1..=self.leads {
            let _ = write!(out, " {:.1} s |", k as f64 * self.round);
        }
        out.push_str(" scored at lead 1 | worst gap / points |\n|---|---|");
        out.push_str(&"---|".repeat(self.leads + 2));
        out.push('\n');
        for l in &self.lines {
            let _ = write!(out, "| {} | {} |", l.data, l.kind);
            for &(c, r) in &l.leads {
                let _ = write!(out, " {} / {} |", fixed(c, 1), fixed(r, 2));
            }
            let _ = writeln!(out, " {} | {} |", l.scored, fixed(l.gap, 1));
        }
        out
    }
}

/// A figure with `decimals` decimals, or "n/a" when there is none (nothing was scored).
fn fixed(x: Option<f64>, decimals: usize) -> String {
    x.map_or_else(|| "n/a".into(), |x| format!("{x:.decimals$}"))
}

/// The fast section's two tables, measured: the kinematic predictors on Table 3's scenes and
/// on ETH/UCY.
pub struct FastTables {
    /// Table 3's scenes.
    pub scenes: LeadTable,
    /// ETH/UCY.
    pub pedestrians: LeadTable,
}

/// Measures the fast section's tables.
pub fn fast_tables(data: &[(&'static str, Vec<Recording>)]) -> FastTables {
    let cfg = Config::default();
    FastTables {
        scenes: LeadTable::of(&scene_rows(&REPORTED_SEEDS, &FAST, &cfg)),
        pedestrians: LeadTable::of(&pedestrian_rows(data, &FAST, &cfg)),
    }
}

/// The fast section: the protocol and the kinematic predictors' tables.
pub fn fast_text(fast: &FastTables) -> String {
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
    out.push_str(&fast.scenes.render("scenes"));
    out.push_str("\nETH/UCY (every recording in full; UNIV is its two recordings):\n\n");
    out.push_str(&fast.pedestrians.render("benchmark"));
    out
}

/// The fast section, measured now.
pub fn fast_markdown(data: &[(&'static str, Vec<Recording>)]) -> String {
    fast_text(&fast_tables(data))
}

fn intro(cfg: &Config) -> String {
    format!(
        "# Coverage of the prediction sets\n\n\
         Generated by `cargo xtask coverage`; do not edit by hand. `cargo xtask coverage --check` \
         (run by `cargo test`) fails when the fast section is stale; the full section between the \
         markers (AR, RBF, BP and the tuning, minutes in release) is rewritten by `cargo xtask \
         coverage` only, and the check reads it back: its worst gaps, verdicts and chosen setting \
         must follow from its other figures, and cv's rows must be what cv gives now. Numbers are \
         compared at their printed precision.\n\n\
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

/// The full section (minutes in release), measured now.
pub fn full_markdown(data: &[(&'static str, Vec<Recording>)], progress: &dyn Fn(&str)) -> String {
    let full = full::measure(data, progress);
    if let Some(c) = full.grid.get(full.chosen) {
        let picked = (c.gamma, c.window, c.prior_speed);
        let defaults = (DEFAULT_GAMMA, SCORE_WINDOW, PRIOR_SPEED);
        if picked != defaults {
            progress(&format!(
                "coverage: WARNING: the tuning picks γ, window, prior = {picked:?}, the code's defaults are {defaults:?}"
            ));
        }
    }
    full::render(&full)
}

/// The file as the check expects it: a fresh fast section before the file's own full one.
pub fn markdown_keeping_full(data: &[(&'static str, Vec<Recording>)], current: &str) -> String {
    FULL_SECTION.assemble(&fast_markdown(data), &FULL_SECTION.of(current))
}
