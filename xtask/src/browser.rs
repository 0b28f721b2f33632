//! The replay in a real browser: headless Chromium plays the default run's HTML replay, and
//! the page itself reports (in `data-frame`, `data-time` and `data-robot` on its body) where
//! the playback is. Early in the run the robot must be drawn where its executed motion puts it
//! at that instant (smooth, real-time playback); at the end the page must show the run's
//! outcome and its legend must name the robot, the start and the goal. A screenshot of the
//! end goes to target/browser-test/.

use crate::{TaskError, at};
use ppide_planner::{Forecast, SimConfig, run as simulate};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::Scenario;
use ppide_sim::Trace;
use std::path::Path;
use std::process::Command;

/// Virtual milliseconds of the early look: at 1× (real time) about 3 simulated seconds.
const EARLY_MS: u64 = 3000;

/// How far the drawn robot may be from where the trace puts it at the page's clock, m: the
/// page rounds its data to centimetres and prints positions to centimetres.
const ROBOT_TOLERANCE: f64 = 0.05;

fn chromium() -> String {
    std::env::var("PPIDE_CHROMIUM").unwrap_or_else(|_| "chromium".into())
}

fn headless(user_dir: &Path) -> Vec<String> {
    [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([format!("--user-data-dir={}", user_dir.display())])
    .collect()
}

fn attr(dom: &str, name: &str) -> Option<String> {
    let body = &dom[dom.find("<body")?..];
    let body = &body[..body.find('>')?];
    let key = format!("{name}=\"");
    let at = body.find(&key)? + key.len();
    Some(body[at..at + body[at..].find('"')?].to_string())
}

/// The text of the element with `id` (the first `>` after the id to the next `<`).
fn element_text(dom: &str, id: &str) -> Option<String> {
    let at = dom.find(&format!("id=\"{id}\""))?;
    let rest = &dom[at..];
    let open = rest.find('>')? + 1;
    Some(rest[open..open + rest[open..].find('<')?].to_string())
}

/// Where the trace puts the robot at time `t`: linear between its executed samples.
fn robot_at(trace: &Trace, t: f64) -> Option<[f64; 2]> {
    let samples: Vec<[f64; 3]> = trace
        .rounds
        .iter()
        .flat_map(|r| r.executed.clone())
        .collect();
    let later = samples.iter().position(|s| s[0] >= t)?;
    let b = samples[later];
    let a = samples[later.saturating_sub(1)];
    let f = if b[0] > a[0] {
        ((t - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0)
    } else {
        1.0
    };
    Some([a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])])
}

/// The page's DOM after `budget_ms` of virtual time.
fn dump(user_dir: &Path, url: &str, budget_ms: u64) -> Result<String, TaskError> {
    let _ = std::fs::remove_dir_all(user_dir);
    let out = Command::new(chromium())
        .args(headless(user_dir))
        .arg(format!("--virtual-time-budget={budget_ms}"))
        .args(["--dump-dom", url])
        .output()
        .map_err(|e| {
            format!(
                "cannot start {} ({e}): install Debian's chromium or set PPIDE_CHROMIUM",
                chromium()
            )
        })?;
    let dom = String::from_utf8_lossy(&out.stdout).into_owned();
    if attr(&dom, "data-frame").is_none() {
        return Err(format!(
            "no data-frame on the page's body; chromium said: {}",
            String::from_utf8_lossy(&out.stderr)
        )
        .into());
    }
    Ok(dom)
}

/// Early in the run: the clock has advanced in real time and the robot is drawn on its
/// executed motion at that instant (between samples, not jumping a round at a time).
fn check_early(dom: &str, trace: &Trace) -> Result<String, TaskError> {
    let time: f64 = attr(dom, "data-time")
        .and_then(|t| t.parse().ok())
        .ok_or("no data-time on the page's body")?;
    let expected_secs = EARLY_MS as f64 / 1000.0;
    if !(0.5 * expected_secs..=1.5 * expected_secs).contains(&time) {
        return Err(format!(
            "after {EARLY_MS} ms at 1x the page's clock says {time} s, not about {expected_secs} s (real time)"
        ).into());
    }
    let robot = attr(dom, "data-robot").ok_or("no data-robot on the page's body")?;
    let drawn: Vec<f64> = robot.split(',').filter_map(|v| v.parse().ok()).collect();
    let want = robot_at(trace, time).ok_or("the trace ends before the page's clock")?;
    let off = (drawn.first().unwrap_or(&f64::NAN) - want[0])
        .hypot(drawn.get(1).unwrap_or(&f64::NAN) - want[1]);
    // NaN (no position drawn) fails too.
    if off.is_nan() || off > ROBOT_TOLERANCE {
        return Err(format!(
            "at t = {time} s the robot is drawn at {robot}, its executed motion is at ({:.2}, {:.2})",
            want[0], want[1]
        ).into());
    }
    Ok(format!("at t = {time} s the robot is drawn at {robot}"))
}

/// At the end: the last round, the outcome shown, the legend complete.
fn check_end(dom: &str, trace: &Trace, outcome: &str) -> Result<(), TaskError> {
    let frame: usize = attr(dom, "data-frame")
        .and_then(|f| f.parse().ok())
        .ok_or("no data-frame")?;
    if frame + 1 != trace.rounds.len() {
        return Err(format!(
            "the replay ended at round {} of {}",
            frame + 1,
            trace.rounds.len()
        )
        .into());
    }
    let shown = element_text(dom, "outcome").unwrap_or_default();
    if shown != outcome {
        return Err(format!("the page shows the outcome {shown:?}, expected {outcome:?}").into());
    }
    let key = &dom[dom.find("class=\"key\"").ok_or("no legend (class key)")?..];
    let key = &key[..key.find("</div>").unwrap_or(key.len())];
    for needle in [
        "robot",
        "start",
        "goal",
        "obstacle",
        "predicted",
        "path planned",
    ] {
        if !key.contains(needle) {
            return Err(format!("the legend does not name the {needle}: {key}").into());
        }
    }
    Ok(())
}

/// Runs the test; `Ok` with a summary, or `Err` saying what failed.
pub fn run() -> Result<String, TaskError> {
    let out = crate::workspace_root().join("target/browser-test");
    std::fs::create_dir_all(&out).map_err(at(out.display()))?;
    let scenario = Scenario::from_json(include_str!("../../crates/cli/src/default_dynamic.json"))
        .and_then(|s| s.validate_dynamic())
        .map_err(|e| e.to_string())?;
    let cfg = SimConfig::ppide(Forecast::Predictor(PredictorKind::Ar, Settings::default()));
    let (report, trace) = simulate(&scenario, &cfg, true);
    let trace = trace.ok_or("no trace")?;
    let html =
        ppide_viz::replay_html("browser test", &trace, Some(&report)).map_err(|e| e.to_string())?;
    let outcome = ppide_viz::outcome_text(&trace, Some(&report));
    let page = out.join("replay.html");
    std::fs::write(&page, html).map_err(|e| e.to_string())?;
    let url = format!("file://{}", page.display());
    let user_dir = out.join("chromium-profile");

    let early = check_early(&dump(&user_dir, &url, EARLY_MS)?, &trace)?;
    // Real time: the whole run, and a few seconds more.
    let end_ms = (trace.end_time * 1000.0) as u64 + 5000;
    check_end(&dump(&user_dir, &url, end_ms)?, &trace, &outcome)?;

    let shot = out.join("replay.png");
    let _ = std::fs::remove_file(&shot);
    let _ = std::fs::remove_dir_all(&user_dir);
    let status = Command::new(chromium())
        .args(headless(&user_dir))
        .arg(format!("--virtual-time-budget={end_ms}"))
        .arg("--window-size=900,1100")
        .arg(format!("--screenshot={}", shot.display()))
        .arg(&url)
        .output()
        .map_err(|e| e.to_string())?;
    let size = std::fs::metadata(&shot).map(|m| m.len()).unwrap_or(0);
    if size < 10_000 {
        return Err(format!(
            "screenshot {} missing or empty ({size} bytes): {}",
            shot.display(),
            String::from_utf8_lossy(&status.stderr)
        )
        .into());
    }
    Ok(format!(
        "{early}; at the end (t = {:.1} s) the page shows \"{outcome}\" and the full legend; screenshot {} ({size} bytes)",
        trace.end_time,
        shot.display()
    ))
}
