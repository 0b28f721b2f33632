//! Cutting recordings into the benchmark's windows, as Social GAN's loader does.

use crate::parse::{Observation, Recording};
use std::collections::HashMap;
use std::fmt;

/// The most pedestrian windows one extraction (all the files of one evaluation together) may
/// produce. All six ETH/UCY files give about 30 000 (see docs/pedestrians.md); each window
/// costs 20 points of memory and one fit per coordinate, which bounds what a hostile file can
/// make us do.
pub const MAX_WINDOWS: usize = 200_000;

/// The most recordings one extraction pools (UNIV pools two).
pub const MAX_RECORDINGS: usize = 16;

/// The evaluation protocol: window length and the minimum crowd.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Protocol {
    /// Frames observed (the predictor's input).
    pub observed: usize,
    /// Frames predicted after them.
    pub predicted: usize,
    /// A window of frames is used only if at least this many pedestrians are present in all of
    /// its frames (Social GAN's loader keeps a sequence when `num_peds_considered > min_ped`
    /// with `min_ped = 1`, that is with at least 2).
    pub min_pedestrians: usize,
}

/// The benchmark's protocol: 8 frames observed (3.2 s), 12 predicted (4.8 s), every
/// pedestrian present in all 20 frames scored. This is the set of windows under which the
/// published constant-velocity figures (Schöller et al., RA-L 2020) reproduce
/// (docs/pedestrians.md), and the one a robot faces: a lone walker must be predicted too.
pub const STANDARD: Protocol = Protocol {
    observed: 8,
    predicted: 12,
    min_pedestrians: 1,
};

/// Social GAN's loader to the letter: [`STANDARD`], but a window of frames is dropped unless at
/// least two pedestrians are present throughout (its `num_peds_considered > min_ped`,
/// `min_ped = 1`), which it needs for social pooling.
pub const SOCIAL_GAN: Protocol = Protocol {
    min_pedestrians: 2,
    ..STANDARD
};

impl Default for Protocol {
    fn default() -> Self {
        STANDARD
    }
}

impl Protocol {
    /// Frames in a window (observed + predicted).
    pub fn len(&self) -> usize {
        self.observed + self.predicted
    }

    /// True if a window has no frames.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One pedestrian over one window: `observed + predicted` consecutive positions.
#[derive(Debug, Clone, PartialEq)]
pub struct PedestrianWindow {
    /// Which of the recordings handed to [`windows`] it comes from (its index).
    pub recording: usize,
    /// The pedestrian.
    pub id: i64,
    /// The window's first frame.
    pub first_frame: i64,
    /// Positions (x, y) in metres, one per frame, oldest first.
    pub points: Vec<[f64; 2]>,
}

/// The windows of some recordings.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Windows {
    /// Every pedestrian window, by recording, then first frame, then pedestrian id.
    pub tracks: Vec<PedestrianWindow>,
    /// How many windows of frames were kept (each holds `min_pedestrians` or more tracks).
    pub scenes: usize,
}

/// Why windows could not be cut.
#[derive(Debug, Clone, PartialEq)]
pub enum WindowError {
    /// The protocol observes fewer than 2 frames or predicts none.
    BadProtocol,
    /// More than [`MAX_WINDOWS`] tracks.
    TooMany,
    /// More than [`MAX_RECORDINGS`] recordings.
    TooManyRecordings,
}

impl fmt::Display for WindowError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WindowError::BadProtocol => write!(
                f,
                "the protocol must observe at least 2 frames and predict at least 1"
            ),
            WindowError::TooMany => write!(
                f,
                "more than the {MAX_WINDOWS} pedestrian windows accepted in one evaluation"
            ),
            WindowError::TooManyRecordings => write!(
                f,
                "more than the {MAX_RECORDINGS} recordings accepted in one evaluation"
            ),
        }
    }
}

impl std::error::Error for WindowError {}

/// Cuts recordings into windows, sliding one frame at a time.
///
/// As in Social GAN's loader, a window is `len()` consecutive entries of the sorted list of the
/// recording's distinct frame numbers, and a pedestrian is used if it is present in every one
/// of them; the window is kept if at least `min_pedestrians` are. Unlike the loader, a window
/// whose frame numbers are not evenly spaced (it would span a gap in the recording, frames in
/// which nobody was annotated) is skipped: in ETH/UCY no pedestrian is present on both sides of
/// such a gap, so this changes nothing there, but it keeps a track from jumping across a gap
/// elsewhere. Should a [`Recording`] built by hand hold two positions of a pedestrian in one
/// frame ([`parse`](crate::parse) refuses that), the first is used.
///
/// One pass over the observations (sorted by frame, then id), following each pedestrian's run
/// of consecutive frames: O(lines log lines) time, plus copying the tracks out.
pub fn windows(recordings: &[Recording], protocol: &Protocol) -> Result<Windows, WindowError> {
    if protocol.observed < 2 || protocol.predicted == 0 {
        return Err(WindowError::BadProtocol);
    }
    if recordings.len() > MAX_RECORDINGS {
        return Err(WindowError::TooManyRecordings);
    }
    let len = protocol.len();
    let mut out = Windows::default();
    for (r, rec) in recordings.iter().enumerate() {
        let mut obs: Vec<&Observation> = rec.observations.iter().collect();
        obs.sort_by_key(|o| (o.frame, o.id));
        // Each pedestrian present in the previous listed frame, with its latest positions
        // (consecutive listed frames, oldest first; at most 2 · len kept).
        let mut runs: HashMap<i64, Vec<[f64; 2]>> = HashMap::new();
        // The previous listed frame, the step to it, and how many listed frames end here
        // evenly spaced. i128: frame numbers are any i64, their differences may not be.
        let (mut prev, mut prev_step, mut even) = (None::<i128>, None::<i128>, 0usize);
        for group in obs.chunk_by(|a, b| a.frame == b.frame) {
            let frame = i128::from(group[0].frame);
            let step = prev.map(|p| frame - p);
            even = match (step, prev_step) {
                (None, _) => 1,
                (Some(s), Some(ps)) if s == ps => even + 1,
                (Some(_), _) => 2,
            };
            (prev, prev_step) = (Some(frame), step);
            let mut next = HashMap::with_capacity(group.len());
            for o in group {
                if next.contains_key(&o.id) {
                    continue;
                }
                let mut run = runs.remove(&o.id).unwrap_or_default();
                if run.len() >= 2 * len {
                    run.drain(..run.len() - len);
                }
                run.push([o.x, o.y]);
                next.insert(o.id, run);
            }
            runs = next;
            if even < len {
                continue;
            }
            let mut ids: Vec<i64> = runs
                .iter()
                .filter(|(_, run)| run.len() >= len)
                .map(|(id, _)| *id)
                .collect();
            if ids.len() < protocol.min_pedestrians.max(1) {
                continue;
            }
            ids.sort_unstable();
            if out.tracks.len() + ids.len() > MAX_WINDOWS {
                return Err(WindowError::TooMany);
            }
            // Evenly spaced: the window's first frame is len - 1 steps back (and exists).
            let first = frame - (len as i128 - 1) * step.unwrap_or(0);
            let first_frame = i64::try_from(first).unwrap_or(group[0].frame);
            out.scenes += 1;
            for id in ids {
                let run = &runs[&id];
                out.tracks.push(PedestrianWindow {
                    recording: r,
                    id,
                    first_frame,
                    points: run[run.len() - len..].to_vec(),
                });
            }
        }
    }
    Ok(out)
}
