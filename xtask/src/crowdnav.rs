//! `cargo xtask crowdnav`: the robot among CrowdNav-style crowds (docs/crowdnav.md).
//!
//! Circle-crossing episodes of five ORCA humans who do not see the robot (crate ppide-crowd),
//! run with every planner and predictor of [`configurations`] and the space-time reference,
//! beside CrowdNav's published figures for its invisible setting. The file has two parts: the
//! setup and a smoke table of [`SMOKE_EPISODES`] episodes, which `--check` (and `cargo test`)
//! regenerate and compare; and the full table between [`FULL_BEGIN`] and [`FULL_END`], with
//! measured wall times, which only the full run rewrites and the check reads back
//! ([`full_problems`]).

use ppide_astar::GridAstar;
use ppide_crowd::{Crossing, CrowdParams};
use ppide_planner::{SimConfig, run};
use ppide_predict::PredictorKind;
use ppide_scene::DynamicProblem;
use ppide_sim::RunReport;
use ppide_spacetime::reference_run;
use rayon::prelude::*;
use std::fmt::Write;
use std::sync::Arc;

mod check;

pub use check::problems as full_problems;

/// Where the results go, relative to the workspace root.
pub const CROWDNAV_PATH: &str = "docs/crowdnav.md";
/// Episodes of the full table (by default).
pub const DEFAULT_EPISODES: u64 = 1000;
/// Episodes of the smoke table that the check regenerates.
pub const SMOKE_EPISODES: u64 = 2;
/// The seed of the first reported episode: episodes `FIRST_SEED..FIRST_SEED + episodes`.
pub const FIRST_SEED: u64 = 1;
/// Seeds from here on are for exploring and tuning, never reported.
pub const EXPLORE_SEED: u64 = 100_001;
/// Humans per episode (CrowdNav's `human_num`).
pub const HUMANS: usize = ppide_crowd::DEFAULT_HUMANS;
/// Marks the start of the full table.
pub const FULL_BEGIN: &str = "<!-- full table: begin (rewritten by `cargo xtask crowdnav` only; wall times are measured) -->";
/// Marks its end.
pub const FULL_END: &str = "<!-- full table: end -->";
/// The full section, between the two markers.
pub const FULL_SECTION: crate::FullSection = crate::FullSection {
    begin: FULL_BEGIN,
    end: FULL_END,
};

/// CrowdNav's published rows for the invisible robot: (method, success, collision, time to
/// goal / s), as published (Chen et al., ICRA 2019), never computed here.
pub const PUBLISHED: [(&str, f64, f64, f64); 2] =
    [("SARL", 1.00, 0.00, 10.55), ("ORCA", 0.43, 0.57, 10.86)];

/// How a configuration moves the robot.
#[derive(Clone)]
pub enum Runner {
    /// The round loop with this planner, predictor and safety mode.
    Loop(SimConfig),
    /// The space-time reference (docs/reference.md): knows the humans' future, margin 0.
    Reference,
}

impl Runner {
    /// (planner, predictor, safety mode) for the table.
    fn labels(&self) -> (String, String, String) {
        match self {
            Runner::Loop(c) => (
                c.method.clone(),
                c.forecast.name().to_string(),
                c.safety.to_string(),
            ),
            // It knows the future and plans once: no predictor, no safety mode.
            Runner::Reference => ("spacetime".into(), "n/a".into(), "n/a".into()),
        }
    }

    fn run(&self, problem: &DynamicProblem) -> RunReport {
        match self {
            Runner::Loop(c) => run(problem, c, false).0,
            Runner::Reference => reference_run(problem, 0.0).report,
        }
    }
}

/// The configurations of the table, in order: PPIDE and grid A* in the default safety mode
/// with exact prediction and each predictor, then the space-time reference. One place: a new
/// loop mode is one more entry here.
pub fn configurations() -> Vec<Runner> {
    let kinds = [
        None,
        Some(PredictorKind::Cv),
        Some(PredictorKind::Ar),
        Some(PredictorKind::Bp),
    ];
    let mut out = Vec::new();
    for kind in kinds {
        out.push(Runner::Loop(SimConfig::ppide(crate::table3::forecast(
            kind,
        ))));
    }
    for kind in kinds {
        let forecast = crate::table3::forecast(kind);
        out.push(Runner::Loop(SimConfig::with_planner(
            Arc::new(GridAstar::default()),
            "astar",
            forecast,
        )));
    }
    out.push(Runner::Reference);
    out
}

/// The smoke table's configurations: the cheap ones (no BP, whose training is slow in the
/// debug build `cargo test` uses).
fn smoke_configurations() -> Vec<Runner> {
    configurations()
        .into_iter()
        .filter(|r| !matches!(r, Runner::Loop(c) if c.forecast.name() == "bp"))
        .collect()
}

/// The episodes `first..first + n`: circle crossings of [`HUMANS`] humans.
pub fn episodes(first: u64, n: u64) -> Vec<DynamicProblem> {
    (first..first + n)
        .map(|seed| {
            let params = CrowdParams {
                crossing: Crossing::Circle,
                humans: HUMANS,
                seed,
            };
            ppide_crowd::generate(&params)
                .expect("five humans always find room")
                .validate_dynamic()
                .expect("crowds validate")
        })
        .collect()
}

/// One configuration's results.
pub struct Outcome {
    /// What the table prints of them.
    pub tally: Tally,
    /// Wall time of the batch, s.
    pub seconds: f64,
    /// CPU time of the batch (all threads), s; `None` where it cannot be read (off Linux).
    pub cpu_seconds: Option<f64>,
}

/// CrowdNav ends an episode at the first round starting at `time_limit - 1` or later.
const CROWDNAV_EFFECTIVE_LIMIT: f64 = ppide_crowd::TIME_LIMIT - 1.0;

impl Outcome {
    fn of(runner: &Runner, problems: &[DynamicProblem]) -> Outcome {
        let (clock, cpu) = (std::time::Instant::now(), cpu_seconds());
        let reports: Vec<RunReport> = problems.par_iter().map(|p| runner.run(p)).collect();
        let seconds = clock.elapsed().as_secs_f64();
        let cpu_seconds = cpu_seconds().zip(cpu).map(|(after, before)| after - before);
        let mut t = Tally {
            labels: runner.labels(),
            episodes: reports.len(),
            success: 0,
            collision: 0,
            timeout: 0,
            mean_time: None,
            late: 0,
        };
        let mut times = Vec::new();
        for r in &reports {
            if r.result.collisions > 0 {
                t.collision += 1;
            } else if r.result.reached {
                t.success += 1;
                times.push(r.result.travel_time);
                t.late += usize::from(r.result.travel_time > CROWDNAV_EFFECTIVE_LIMIT);
            } else {
                t.timeout += 1;
            }
        }
        t.mean_time = (!times.is_empty()).then(|| times.iter().sum::<f64>() / times.len() as f64);
        Outcome {
            tally: t,
            seconds,
            cpu_seconds,
        }
    }
}

/// A configuration's row as the tables print it (the deterministic columns).
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    /// (planner, predictor, safety mode).
    pub labels: (String, String, String),
    /// Episodes run.
    pub episodes: usize,
    /// Of them: reached the goal without a collision.
    pub success: usize,
    /// Collided.
    pub collision: usize,
    /// Neither.
    pub timeout: usize,
    /// The mean time to goal over the successes, s (`None`: no success).
    pub mean_time: Option<f64>,
    /// Successes arriving after CrowdNav's effective limit (its episodes end at 24 s).
    pub late: usize,
}

impl Tally {
    fn rate(&self, k: usize) -> String {
        if self.episodes == 0 {
            return "n/a".into();
        }
        format!("{:.3}", k as f64 / self.episodes as f64)
    }

    /// The table's row.
    pub fn row(&self) -> String {
        let (planner, predictor, safety) = &self.labels;
        format!(
            "| {planner} | {predictor} | {safety} | {} | {} | {} | {} | {} | {} |",
            self.episodes,
            self.rate(self.success),
            self.rate(self.collision),
            self.rate(self.timeout),
            self.mean_time.map_or("-".into(), |t| format!("{t:.2}")),
            self.late
        )
    }
}

const HEADER: &str = "| planner | predictor | safety | episodes | success | collision | timeout | mean time to goal / s | successes after 24 s |\n|---|---|---|---|---|---|---|---|---|\n";

/// The setup: what the episodes are and how they differ from CrowdNav's.
fn setup() -> String {
    use ppide_crowd::*;
    let o = CROWDNAV_ORCA;
    format!(
        "# CrowdNav-style crowds\n\n\
         Generated by `cargo xtask crowdnav`; do not edit by hand. `cargo xtask crowdnav --check` (run by \
         `cargo test`) fails when the setup or the smoke table is stale; the full table between the markers \
         is rewritten only by the full run (`--episodes N`, default {DEFAULT_EPISODES}), and the check \
         reads it back: its rates must be counts of its episodes that add up, its times must scale, and \
         no row may show fewer outcomes of a kind than its first episodes, the smoke table's, give now.\n\n\
         The benchmark of CrowdNav (Chen et al., \"Crowd-Robot Interaction\", ICRA 2019), rebuilt in the \
         project so that crowd-navigation users can compare: `ppide gen --crowd circle --humans {HUMANS} --seed S` \
         writes one episode (crate ppide-crowd, docs/scenario.md).\n\n\
         - **Humans**: {HUMANS}, radius {HUMAN_RADIUS} m, preferred speed {HUMAN_SPEED} m/s, placed by CrowdNav's \
         circle crossing: a uniform angle on the circle of radius {CIRCLE_RADIUS} m, each coordinate moved by \
         uniform noise in ±{} m, the goal the opposite point through the centre; a start closer than \
         {} m (both radii plus CrowdNav's discomfort distance {DISCOMFORT_DIST} m) to anyone's start or goal \
         is drawn again. They walk by ORCA with CrowdNav's parameters (neighbour distance {} m, at most {} \
         neighbours, time horizon {} s, obstacle horizon {} s, safety space {} m, every radius padded by \
         {} m), through the `dodgy_2d` crate, in rounds of {ROUND} s: towards the goal at the preferred \
         speed, slowing within a metre of it, then staying there, still avoiding the others.\n\
         - **The robot** is invisible to them (they never react to it), radius {ROBOT_RADIUS} m, top speed \
         {ROBOT_SPEED} m/s, from (0, −{CIRCLE_RADIUS}) to (0, {CIRCLE_RADIUS}), rounds of {ROUND} s, a {TIME_LIMIT} s \
         limit.\n\
         - **Outcomes**: success is reaching the goal within the limit with no collision; collision is any \
         contact (centre distance below the sum of the radii, judged in continuous time on the motion \
         executed); timeout is the rest. The mean time to goal is over the successes.\n\
         - **Seeds**: the reported episodes are seeds {FIRST_SEED} to N; anything explored or tuned on these \
         crowds used seeds from {EXPLORE_SEED} on. ppide-crowd's separation tolerance was measured there.\n\
         - **Workspace**: the square of half-side {WORKSPACE_HALF_SIDE} m about the origin, grown in whole metres \
         if a human's disc ever comes within {WALL_ROOM} m of it (in 10,000 exploration episodes of circle \
         crossings it never did): it holds every human's whole motion and leaves the robot room to pass any of them, so \
         the walls, which CrowdNav does not have, do not shape the runs.\n\n\
         Where this differs from CrowdNav, and what it does to the figures:\n\n\
         - Each human is a {}-gon circumscribed about its disc (obstacles are polygons), up to {:.1} cm \
         larger at its corners: a pass that CrowdNav's discs would allow within that sliver counts here \
         as a collision, so our collision counts are an upper bound on CrowdNav's for the same motion.\n\
         - CrowdNav counts success when the robot's centre comes within its radius ({ROBOT_RADIUS} m) of the \
         goal; here the robot must reach the goal itself, {:.2} s later at top speed.\n\
         - CrowdNav's episode ends at the first round starting at {CROWDNAV_EFFECTIVE_LIMIT} s or later, so \
         its real limit is {CROWDNAV_EFFECTIVE_LIMIT} s; the last column counts our successes later than that \
         (CrowdNav would have timed them out).\n\
         - dodgy_2d is a port of RVO2, the library CrowdNav drives its humans with, but it departs from it: \
         an agent not yet on a collision course may take the whole avoidance share rather than half, so \
         our humans sometimes overlap one another, by at most {:.1} m (`ppide_crowd::SEPARATION_TOLERANCE`, \
         measured on exploration seeds); their paths are ORCA-like, not CrowdNav's bit for bit. \
         Humans overlapping each other changes nothing for the robot's outcome rules.\n\
         - CrowdNav's published figures are over its 500 test episodes, drawn by its own random stream; \
         ours are over our seeds. The published rows below are quoted, not computed.\n\n",
        0.5 * HUMAN_SPEED,
        2.0 * HUMAN_RADIUS + DISCOMFORT_DIST,
        o.neighbor_dist,
        o.max_neighbors,
        o.time_horizon,
        o.time_horizon_obst,
        o.safety_space,
        o.radius_pad,
        ppide_scene::DISC_SIDES,
        100.0
            * (HUMAN_RADIUS / (std::f64::consts::PI / ppide_scene::DISC_SIDES as f64).cos()
                - HUMAN_RADIUS),
        ROBOT_RADIUS / ROBOT_SPEED,
        SEPARATION_TOLERANCE,
    )
}

/// The smoke table's rows: the first [`SMOKE_EPISODES`] reported episodes, cheap
/// configurations.
pub fn smoke_tallies() -> Vec<Tally> {
    let problems = episodes(FIRST_SEED, SMOKE_EPISODES);
    smoke_configurations()
        .iter()
        .map(|runner| Outcome::of(runner, &problems).tally)
        .collect()
}

/// The setup and the smoke table of these rows.
pub fn fast_text(smoke: &[Tally]) -> String {
    let mut out = format!(
        "{}## Smoke table ({SMOKE_EPISODES} episodes)\n\nThe first {SMOKE_EPISODES} reported episodes with every \
         configuration but BP, regenerated by the check so that a change in the loop shows up as a stale \
         file.\n\n{HEADER}",
        setup()
    );
    for t in smoke {
        let _ = writeln!(out, "{}", t.row());
    }
    out
}

/// The fast part of the file: the setup and the smoke table.
pub fn fast_markdown() -> String {
    fast_text(&smoke_tallies())
}

/// One configuration's time over the full table's episodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    /// (planner, predictor).
    pub labels: (String, String),
    /// Wall time, s.
    pub wall: f64,
    /// CPU time of all threads, s (`None`: not measured, off Linux).
    pub cpu: Option<f64>,
    /// Wall time scaled to 1,000 episodes, s.
    pub wall_per_1000: f64,
    /// CPU time scaled to 1,000 episodes, s.
    pub cpu_per_1000: Option<f64>,
}

/// The full table's figures, as printed.
#[derive(Debug, Clone, PartialEq)]
pub struct FullTable {
    /// Episodes per configuration.
    pub episodes: u64,
    /// One row per configuration of [`configurations`], in order.
    pub rows: Vec<Tally>,
    /// The load averages when the run began and when it ended, as printed.
    pub load: (String, String),
    /// One per configuration, in order.
    pub timings: Vec<Timing>,
}

/// Runs the full table over `n` episodes, timing each configuration.
pub fn measure_full(n: u64, progress: &dyn Fn(&str)) -> FullTable {
    let problems = episodes(FIRST_SEED, n);
    let load_before = load();
    let (mut rows, mut timings) = (Vec::new(), Vec::new());
    for runner in configurations() {
        let o = Outcome::of(&runner, &problems);
        progress(&format!("crowdnav: {:.1} s: {}", o.seconds, o.tally.row()));
        let per_1000 = 1000.0 / n as f64;
        let (planner, predictor, _) = o.tally.labels.clone();
        timings.push(Timing {
            labels: (planner, predictor),
            wall: o.seconds,
            cpu: o.cpu_seconds,
            wall_per_1000: o.seconds * per_1000,
            cpu_per_1000: o.cpu_seconds.map(|c| c * per_1000),
        });
        rows.push(o.tally);
    }
    FullTable {
        episodes: n,
        rows,
        load: (load_before, load()),
        timings,
    }
}

/// A figure with `decimals` decimals, or "n/a".
fn fixed(x: Option<f64>, decimals: usize) -> String {
    x.map_or_else(|| "n/a".into(), |x| format!("{x:.decimals$}"))
}

/// The full table's text.
pub fn render_full(full: &FullTable) -> String {
    let n = full.episodes;
    let mut out = format!(
        "## {n} circle crossings, {HUMANS} humans\n\nSeeds {FIRST_SEED} to {}. The published rows are CrowdNav's for \
         its invisible setting, as published (500 episodes of its own).\n\n{HEADER}",
        FIRST_SEED + n - 1
    );
    for t in &full.rows {
        let _ = writeln!(out, "{}", t.row());
    }
    for (name, success, collision, time) in PUBLISHED {
        let _ = writeln!(
            out,
            "| {name} (published) | - | - | 500 | {success:.2} | {collision:.2} | {:.2} | {time:.2} | - |",
            1.0 - success - collision
        );
    }
    let _ = write!(
        out,
        "\nThe time each configuration's {n} episodes took (release build, rayon over the episodes on \
         the machine's 2 cores), as wall time and as CPU time of all threads, and both scaled to 1,000 \
         episodes. The machine is shared: its load average (1, 5 and 15 minutes) was {} when \
         the run began and {} when it ended, so the wall times are longer than on an idle machine, \
         where 1,000 episodes take about half the CPU time.\n\n\
         | planner | predictor | wall time / s | CPU time / s | wall time per 1,000 / s | CPU time per 1,000 / s |\n\
         |---|---|---|---|---|---|\n",
        full.load.0, full.load.1
    );
    for t in &full.timings {
        let (planner, predictor) = &t.labels;
        let _ = writeln!(
            out,
            "| {planner} | {predictor} | {:.1} | {} | {:.0} | {} |",
            t.wall,
            fixed(t.cpu, 1),
            t.wall_per_1000,
            fixed(t.cpu_per_1000, 0)
        );
    }
    out
}

/// The full table over `n` episodes, with the wall time of each configuration.
pub fn full_markdown(n: u64, progress: &dyn Fn(&str)) -> String {
    render_full(&measure_full(n, progress))
}

/// This process's CPU time so far, all threads, s (Linux's /proc/self/stat: user plus system
/// time in USER_HZ ticks, which Linux fixes at 100 a second); `None` where there is no such
/// file or it does not read as one.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name (which is in parentheses and may hold spaces).
    let (_, rest) = stat.rsplit_once(')')?;
    let field = |k: usize| -> Option<f64> { rest.split_whitespace().nth(k)?.parse().ok() };
    // utime and stime are the 14th and 15th fields; the state (3rd) is the first after ')'.
    Some((field(11)? + field(12)?) / 100.0)
}

/// The load averages (Linux's /proc/loadavg), for the timings' context.
fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" / "))
        .unwrap_or_else(|| "unknown".into())
}
