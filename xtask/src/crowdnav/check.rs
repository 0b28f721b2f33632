//! The check of docs/crowdnav.md's full table, which `cargo test` cannot afford to rerun
//! (1,000 episodes per configuration; `crate::sections` says how such a section is checked).
//!
//! - Its tables and figures are read back into a [`FullTable`], with the code's
//!   configurations in the code's order; rendered again, they must give the committed text
//!   (the heading and seeds, the header, the published rows, the timing prose).
//! - Every row ran the stated number of episodes, its rates are counts of them (success,
//!   collision and timeout add up to all), its late successes are successes, its mean time is
//!   there exactly when a success is and lies between the straight run at top speed and the
//!   time limit.
//! - Its first episodes are the smoke table's (run now): no configuration can have fewer
//!   successes, collisions, timeouts or late successes than the smoke table shows for it.
//! - The times per 1,000 episodes are the times scaled, and CPU time is measured in both
//!   columns or in neither.

use super::*;
use crate::sections::{self, Problems};

/// What is wrong with `section`, the full table between its markers; `smoke` is the smoke
/// table measured now.
pub fn problems(section: &str, smoke: &[Tally]) -> Problems {
    let full = match parse(section) {
        Ok(f) => f,
        Err(e) => return Problems(vec![e]),
    };
    let mut p = Problems::default();
    let rebuilt = render_full(&full);
    p.check_rendered(section, &rebuilt);
    rows_follow(&full, smoke, &mut p);
    timings_follow(&full, &mut p);
    p
}

/// The number in the heading `## N circle crossings, ...`.
fn episodes_of(section: &str) -> Result<u64, String> {
    let heading = section
        .lines()
        .find_map(|l| l.strip_prefix("## "))
        .ok_or("no `## N circle crossings` heading")?;
    let n = heading.split(' ').next().unwrap_or_default();
    match n.parse() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!(
            "the heading `{heading}` does not start with a number of episodes"
        )),
    }
}

/// The text between `before` and `after` in `text`.
fn between<'t>(text: &'t str, before: &str, after: &str) -> Result<&'t str, String> {
    let start = text
        .find(before)
        .ok_or_else(|| format!("no `{before}` in the text"))?
        + before.len();
    let len = text[start..]
        .find(after)
        .ok_or_else(|| format!("no `{after}` after `{before}`"))?;
    Ok(&text[start..start + len])
}

fn parse(section: &str) -> Result<FullTable, String> {
    let episodes = episodes_of(section)?;
    let t = sections::tables(section);
    let [results, times] = &t[..] else {
        return Err(format!(
            "{} tables, the builder writes 2 (results, times)",
            t.len()
        ));
    };
    let configs: Vec<(String, String, String)> =
        configurations().iter().map(Runner::labels).collect();
    let mut labels: Vec<Vec<String>> = configs
        .iter()
        .map(|(a, b, c)| vec![a.clone(), b.clone(), c.clone()])
        .collect();
    labels.extend(
        PUBLISHED
            .iter()
            .map(|p| vec![format!("{} (published)", p.0)]),
    );
    let rows = sections::labelled(results, "the results", &labels)?;
    let rows = rows
        .iter()
        .zip(&configs)
        .map(|(cells, l)| tally(cells, l))
        .collect::<Result<_, String>>()?;
    let time_labels: Vec<Vec<String>> = configs
        .iter()
        .map(|(a, b, _)| vec![a.clone(), b.clone()])
        .collect();
    let timings = sections::labelled(times, "the times", &time_labels)?
        .iter()
        .zip(&configs)
        .map(|(cells, (a, b, _))| {
            let [wall, cpu, w1000, c1000] = cells else {
                return Err(format!(
                    "the times, {a} {b}: {} cells after the labels",
                    cells.len()
                ));
            };
            Ok(Timing {
                labels: (a.clone(), b.clone()),
                wall: sections::number(wall)?,
                cpu: sections::figure(cpu)?,
                wall_per_1000: sections::number(w1000)?,
                cpu_per_1000: sections::figure(c1000)?,
            })
        })
        .collect::<Result<_, String>>()?;
    let load = (
        between(section, "was ", " when the run began")?.to_string(),
        between(section, "the run began and ", " when it ended")?.to_string(),
    );
    Ok(FullTable {
        episodes,
        rows,
        load,
        timings,
    })
}

/// A results row read back: its rates as counts of its episodes.
fn tally(cells: &[String], labels: &(String, String, String)) -> Result<Tally, String> {
    let [episodes, success, collision, timeout, mean, late] = cells else {
        return Err(format!(
            "the results, {}: {} cells after the labels",
            labels.0,
            cells.len()
        ));
    };
    let episodes = sections::count(episodes)? as usize;
    let count = |rate: &str| -> Result<usize, String> {
        let r = sections::number(rate)?;
        let k = (r * episodes as f64).round();
        // The rate must be a count of the episodes, to its three printed decimals.
        if !(k >= 0.0 && sections::shows(r, k / episodes.max(1) as f64, 0.001)) {
            return Err(format!(
                "the results, {} {}: rate {rate} is no count of {episodes} episodes",
                labels.0, labels.1
            ));
        }
        Ok(k as usize)
    };
    Ok(Tally {
        labels: labels.clone(),
        episodes,
        success: count(success)?,
        collision: count(collision)?,
        timeout: count(timeout)?,
        mean_time: if mean == "-" {
            None
        } else {
            Some(sections::number(mean)?)
        },
        late: sections::count(late)? as usize,
    })
}

fn rows_follow(full: &FullTable, smoke: &[Tally], p: &mut Problems) {
    let quickest = 2.0 * ppide_crowd::CIRCLE_RADIUS / ppide_crowd::ROBOT_SPEED;
    for t in &full.rows {
        let name = format!("{} {}", t.labels.0, t.labels.1);
        p.check(t.episodes as u64 == full.episodes, || {
            format!(
                "{name}: {} episodes, the heading says {}",
                t.episodes, full.episodes
            )
        });
        p.check(t.success + t.collision + t.timeout == t.episodes, || {
            format!(
                "{name}: {} successes, {} collisions and {} timeouts are not its {} episodes",
                t.success, t.collision, t.timeout, t.episodes
            )
        });
        p.check(t.late <= t.success, || {
            format!("{name}: {} late successes of {}", t.late, t.success)
        });
        p.check(
            match t.mean_time {
                None => t.success == 0,
                Some(m) => t.success > 0 && m >= quickest - 0.005 && m <= ppide_crowd::TIME_LIMIT + 0.005,
            },
            || format!("{name}: mean time {:?} s with {} successes (the straight run takes {quickest} s, the limit is {} s)", t.mean_time, t.success, ppide_crowd::TIME_LIMIT),
        );
        if let Some(s) = smoke.iter().find(|s| s.labels == t.labels) {
            let at_least = t.success >= s.success
                && t.collision >= s.collision
                && t.timeout >= s.timeout
                && t.late >= s.late;
            p.check(full.episodes < SMOKE_EPISODES || at_least, || {
                format!("{name}: fewer successes, collisions, timeouts or late ones than its first {SMOKE_EPISODES} episodes, run now, give ({})", s.row())
            });
        }
    }
}

fn timings_follow(full: &FullTable, p: &mut Problems) {
    let scale = 1000.0 / full.episodes as f64;
    // Each side is printed rounded: the time to 0.1 s, the scaled one to 1 s.
    let scaled =
        |per_1000: f64, time: f64| (per_1000 - time * scale).abs() <= 0.5 + 0.05 * scale + 1e-9;
    for t in &full.timings {
        let name = format!("{} {}", t.labels.0, t.labels.1);
        p.check(t.wall >= 0.0 && scaled(t.wall_per_1000, t.wall), || {
            format!(
                "{name}: wall time {} s is not {} s per 1,000 episodes",
                t.wall, t.wall_per_1000
            )
        });
        p.check(
            match (t.cpu, t.cpu_per_1000) {
                (Some(c), Some(k)) => c >= 0.0 && scaled(k, c),
                (None, None) => true,
                _ => false,
            },
            || {
                format!(
                    "{name}: CPU time {:?} s is not {:?} s per 1,000 episodes",
                    t.cpu, t.cpu_per_1000
                )
            },
        );
    }
    for l in [&full.load.0, &full.load.1] {
        let three = l.split(" / ").filter(|x| x.parse::<f64>().is_ok()).count() == 3;
        p.check(
            l == "unknown" || (three && l.split(" / ").count() == 3),
            || format!("load average `{l}` is neither three figures nor unknown"),
        );
    }
}
