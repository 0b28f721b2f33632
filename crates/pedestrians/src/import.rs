//! A recording as a scenario: every pedestrian a disc-covering 12-gon on a `trajectory` of its
//! recorded positions, present only while recorded, and a robot crossing the scene.

use crate::parse::Recording;
use ppide_scene::{
    MotionSpec, ObstacleSpec, RobotSpec, Scenario, ShapeKind, TrajectorySpec, WorkspaceSpec,
    disc_polygon,
};
use std::collections::BTreeMap;
use std::fmt;

/// Seconds per frame number in ETH/UCY (frames are 10 numbers apart, 0.4 s).
pub const SECONDS_PER_FRAME: f64 = 0.04;

/// Sides of the polygon that stands for a pedestrian's disc (circumscribed, so it covers it).
pub const PEDESTRIAN_SIDES: usize = ppide_scene::DISC_SIDES;

/// How a recording becomes a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// A pedestrian's radius, m.
    pub radius: f64,
    /// The robot's radius, m.
    pub robot_radius: f64,
    /// The robot's top speed, m/s.
    pub robot_speed: f64,
    /// The round length, s (the data's rate, 0.4 s, by default).
    pub round: f64,
    /// The robot's start (default: the middle of the workspace's left side, or the nearest
    /// free point along it).
    pub start: Option<[f64; 2]>,
    /// The goal (default: the middle of the right side, likewise).
    pub goal: Option<[f64; 2]>,
    /// The time window, s from the recording's first frame: `from` becomes t = 0.
    pub from: Option<f64>,
    /// Its end.
    pub to: Option<f64>,
    /// Room around the recording's bounds, m.
    pub margin: f64,
}

impl Default for ImportOptions {
    fn default() -> ImportOptions {
        ImportOptions {
            radius: 0.3,
            robot_radius: 0.3,
            robot_speed: 1.2,
            round: 0.4,
            start: None,
            goal: None,
            from: None,
            to: None,
            margin: 1.0,
        }
    }
}

/// Why a recording cannot become a scenario.
#[derive(Debug, Clone, PartialEq)]
pub enum ImportError {
    /// No observation falls in the time window.
    Empty,
    /// An option is out of range (named).
    Option(&'static str),
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ImportError::Empty => write!(f, "no observation in the time window"),
            ImportError::Option(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for ImportError {}

/// Each pedestrian's samples `[t, x, y]` within the window, t from the window's start.
fn tracks(rec: &Recording, from: f64, to: f64) -> BTreeMap<i64, Vec<[f64; 3]>> {
    let first = rec.observations.iter().map(|o| o.frame).min().unwrap_or(0);
    let mut out: BTreeMap<i64, Vec<[f64; 3]>> = BTreeMap::new();
    for o in &rec.observations {
        let t = (o.frame - first) as f64 * SECONDS_PER_FRAME;
        if t >= from && t <= to {
            out.entry(o.id).or_default().push([t - from, o.x, o.y]);
        }
    }
    for samples in out.values_mut() {
        samples.sort_by(|a, b| a[0].total_cmp(&b[0]));
        samples.dedup_by(|b, a| a[0] == b[0]);
        if samples.len() == 1 {
            // Seen once: present for one frame interval, standing still.
            let s = samples[0];
            samples.push([s[0] + 10.0 * SECONDS_PER_FRAME, s[1], s[2]]);
        }
    }
    out
}

/// The scenario of a recording (see [`ImportOptions`] for the choices).
///
/// A pedestrian exists only from its first to its last sample in the window (`present`), so
/// it blocks nothing before it enters the recording or after it leaves. The workspace is the
/// bounds of every position in the window, plus `margin` and the pedestrian's radius.
pub fn import(rec: &Recording, opts: &ImportOptions) -> Result<Scenario, ImportError> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !(positive(opts.radius) && positive(opts.robot_speed) && positive(opts.round)) {
        return Err(ImportError::Option(
            "radius, speed and round: must be positive numbers",
        ));
    }
    if !(opts.robot_radius >= 0.0 && opts.margin >= 0.0) {
        return Err(ImportError::Option(
            "robot-radius and margin: must be 0 or more",
        ));
    }
    let (from, to) = (opts.from.unwrap_or(0.0), opts.to.unwrap_or(f64::MAX));
    if from.is_nan() || to.is_nan() || from > to {
        return Err(ImportError::Option("from, to: from must not be after to"));
    }
    let tracks = tracks(rec, from, to);
    let all = tracks.values().flatten();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut end: f64 = 0.0;
    for s in all {
        lo = [lo[0].min(s[1]), lo[1].min(s[2])];
        hi = [hi[0].max(s[1]), hi[1].max(s[2])];
        end = end.max(s[0]);
    }
    if tracks.is_empty() {
        return Err(ImportError::Empty);
    }
    let pad = opts.margin + opts.radius;
    let (lo, hi) = ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad]);
    let obstacles: Vec<ObstacleSpec> = tracks
        .values()
        .map(|samples| ObstacleSpec {
            kind: ShapeKind::Polygon,
            vertices: disc_polygon([samples[0][1], samples[0][2]], opts.radius),
            motion: Some(MotionSpec::Trajectory(TrajectorySpec {
                samples: samples.clone(),
                spin: None,
                bounce: None,
            })),
            present: Some([samples[0][0], samples[samples.len() - 1][0]]),
            spin_bound: None,
        })
        .collect();
    let mid = 0.5 * (lo[1] + hi[1]);
    let inset = opts.robot_radius + 0.5;
    let mut scenario = Scenario {
        workspace: WorkspaceSpec { min: lo, max: hi },
        start: opts.start.unwrap_or([lo[0] + inset, mid]),
        goal: opts.goal.unwrap_or([hi[0] - inset, mid]),
        obstacles,
        robot: Some(RobotSpec {
            speed: Some(opts.robot_speed),
            radius: Some(opts.robot_radius),
        }),
        round: Some(opts.round),
        time_limit: Some(end.max(opts.round)),
        obstacle_speed_bound: None,
        obstacle_spin_bound: None,
    };
    free_ends(&mut scenario, opts);
    Ok(scenario)
}

/// Moves a default start or goal along its side until the robot fits there at t = 0.
fn free_ends(s: &mut Scenario, opts: &ImportOptions) {
    let (lo, hi) = (s.workspace.min, s.workspace.max);
    let here: Vec<[f64; 2]> = s
        .obstacles
        .iter()
        .filter(|o| o.present.is_some_and(|[a, _]| a <= 0.0))
        .filter_map(|o| match &o.motion {
            Some(MotionSpec::Trajectory(t)) => Some([t.samples[0][1], t.samples[0][2]]),
            _ => None,
        })
        .collect();
    let clear = opts.robot_radius + opts.radius * 1.1 + 0.05;
    let fits = |p: [f64; 2]| {
        here.iter()
            .all(|c| (c[0] - p[0]).hypot(c[1] - p[1]) > clear)
    };
    for (default, end) in [(opts.start.is_none(), 0), (opts.goal.is_none(), 1)] {
        if !default {
            continue;
        }
        let p = if end == 0 { s.start } else { s.goal };
        let mid = p[1];
        let found = (0..200)
            .flat_map(|k| [k as f64 * 0.25, -(k as f64) * 0.25])
            .map(|dy| [p[0], mid + dy])
            .find(|q| q[1] > lo[1] && q[1] < hi[1] && fits(*q));
        if let Some(q) = found {
            if end == 0 {
                s.start = q;
            } else {
                s.goal = q;
            }
        }
    }
}
