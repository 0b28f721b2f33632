//! Real pedestrians as a benchmark for ppide's obstacle predictors.
//!
//! PPIDE predicts every moving obstacle online, one coordinate at a time, from its recent
//! positions ([`ppide_predict`]). This crate measures those predictors on people: the ETH/UCY
//! recordings (`data/eth-ucy/` in the repository), under the protocol the pedestrian
//! prediction literature uses (Social GAN's loader): windows of 20 consecutive frames sliding
//! one frame at a time, every pedestrian present in all 20, 8 frames observed (3.2 s) and 12
//! predicted (4.8 s), scored by ADE and FDE in metres. docs/pedestrians.md has the results.
//!
//! - [`parse`] reads a recording (lines of frame, pedestrian id, x, y) into a [`Recording`],
//!   or a [`ParseError`] with the line number.
//! - [`windows`] cuts recordings into [`PedestrianWindow`]s under a [`Protocol`] ([`STANDARD`], or
//!   [`SOCIAL_GAN`] with its at-least-two-pedestrians filter).
//! - [`evaluate`] runs a [`Method`] (a predictor, its settings, positions or increments) on
//!   the tracks and returns an [`Evaluation`]: ADE, FDE, windows, fit time.
//! - [`BENCHMARKS`] names the five standard test sets and their files.
//! - [`import`] turns a recording into a scenario: every pedestrian a moving obstacle on its
//!   recorded track, present only while recorded, and a robot crossing the scene.
//!
//! ```
//! use ppide_pedestrians::{Method, STANDARD, evaluate, parse, windows};
//! use ppide_predict::PredictorKind;
//!
//! // Two pedestrians walking straight at 0.5 m and 0.25 m per frame, 20 frames.
//! let mut text = String::new();
//! for f in 0..20 {
//!     text += &format!("{}\t1\t{}\t0\n{}\t2\t0\t{}\n", 10 * f, 0.5 * f as f64, 10 * f, 0.25 * f as f64);
//! }
//! let rec = parse(text.as_bytes()).unwrap();
//! let w = windows(&[rec], &STANDARD).unwrap();
//! assert_eq!((w.scenes, w.tracks.len()), (1, 2));
//! let cv = evaluate(&Method::new(PredictorKind::Cv), &w.tracks, &STANDARD).unwrap();
//! assert!(cv.ade < 1e-12 && cv.fde < 1e-12);
//! ```
//!
//! Bounded work: [`parse`] reads at most [`MAX_BYTES`] and [`MAX_LINES`], [`windows`] pools
//! at most [`MAX_RECORDINGS`] and cuts at most [`MAX_WINDOWS`] tracks in O(lines log lines),
//! and [`evaluate`] fits two predictors per track. Deterministic: the
//! same input gives the same tracks and the same ADE/FDE bits (the predictors are seeded);
//! only [`Evaluation::fit_micros`] is a measured time. No IO: callers hand in bytes.

mod eval;
mod import;
mod parse;
mod window;

pub use eval::{EvalError, Evaluation, Input, Method, UnknownInput, evaluate, predict_track};
pub use import::{ImportError, ImportOptions, PEDESTRIAN_SIDES, SECONDS_PER_FRAME, import};
pub use parse::{LineError, MAX_BYTES, MAX_LINES, Observation, ParseError, Recording, parse};
pub use window::{
    MAX_RECORDINGS, MAX_WINDOWS, PedestrianWindow, Protocol, SOCIAL_GAN, STANDARD, WindowError,
    Windows, windows,
};

/// The five standard test sets of ETH/UCY and their files (in `data/eth-ucy/`); UNIV is two
/// recordings pooled.
pub const BENCHMARKS: [(&str, &[&str]); 5] = [
    ("ETH", &["biwi_eth.txt"]),
    ("HOTEL", &["biwi_hotel.txt"]),
    ("UNIV", &["students001.txt", "students003.txt"]),
    ("ZARA1", &["crowds_zara01.txt"]),
    ("ZARA2", &["crowds_zara02.txt"]),
];
