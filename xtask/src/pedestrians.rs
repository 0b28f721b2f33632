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

mod check;
mod evaluate;
mod picture;
mod prose;
mod published;

pub use check::problems as kept_problems;
pub use evaluate::{Row, fast_methods, medium_methods, run, slow_methods};
pub use picture::picture;
pub use prose::{Scores, fast_markdown, medium_markdown, medium_text, slow_markdown, slow_text};
pub use published::published_cv;

use crate::{TaskError, at};
use ppide_geometry::DVec2;
use ppide_pedestrians::{
    BENCHMARKS, Evaluation, Input, MAX_BYTES, MAX_LINES, MAX_RECORDINGS, MAX_WINDOWS, Method,
    PedestrianWindow, Protocol, Recording, SOCIAL_GAN, STANDARD, evaluate, parse, predict_track,
    windows,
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
    pub tracks: Vec<PedestrianWindow>,
    /// Scenes (windows of frames) under [`STANDARD`].
    pub scenes: usize,
    /// Windows under [`SOCIAL_GAN`].
    pub sgan_tracks: Vec<PedestrianWindow>,
    /// Scenes under [`SOCIAL_GAN`].
    pub sgan_scenes: usize,
}

/// Reads and cuts the five benchmarks from data/eth-ucy.
pub fn load() -> Result<Vec<Benchmark>, TaskError> {
    let dir = crate::workspace_root().join(DATA_DIR);
    BENCHMARKS
        .iter()
        .map(|&(name, files)| {
            let recs: Vec<Recording> = files
                .iter()
                .map(|f| {
                    let bytes = std::fs::read(dir.join(f)).map_err(at(&f))?;
                    parse(&bytes).map_err(at(&f))
                })
                .collect::<Result<_, _>>()?;
            let w = windows(&recs, &STANDARD).map_err(at(&name))?;
            let s = windows(&recs, &SOCIAL_GAN).map_err(at(&name))?;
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
/// crossings built from their records, and the rest kept from `current`; the picture and the
/// replay of one crossing: what `--quick` writes and `--check` expects (`medium`), and what
/// `cargo test` expects (not `medium`).
pub fn files_keeping(
    data: &[Benchmark],
    current: &str,
    medium: bool,
) -> Result<crate::Files, TaskError> {
    files_keeping_with(data, &fast_markdown(data, &|_| {}).0, current, medium)
}

/// [`files_keeping`] with the fast part already written.
pub fn files_keeping_with(
    data: &[Benchmark],
    fast: &str,
    current: &str,
    medium: bool,
) -> Result<crate::Files, TaskError> {
    let medium = if medium {
        medium_markdown(data, &|_| {}).0
    } else {
        medium_section(current)
    };
    let crossings = crate::crowds::committed_markdown()?;
    // The replay is a run of the current loop: checked and rewritten with the rest, so that it
    // cannot fall behind the code (it did once: it lacked the receding mode's plan).
    let replay = crate::crowds::replay().map(|r| (crate::crowds::REPLAY_PATH.to_string(), r));
    Ok(vec![
        (
            PEDESTRIANS_PATH.to_string(),
            assemble(fast, &medium, &slow_section(current), &crossings),
        ),
        (PICTURE_PATH.to_string(), picture(data)),
    ]
    .into_iter()
    .chain(replay)
    .collect())
}
