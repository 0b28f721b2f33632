//! Dynamic runs: the four-state strip and the HTML replay, from a trace.

use crate::check::{TraceError, check_trace};
use crate::svg::{Frame, PALETTE, axes, esc};
use ppide_geometry::{DVec2, rigid};
use ppide_trace::{RunReport, Safety, Trace};
use serde::{Serialize, Serializer};
use std::fmt::Write;

fn v2(p: [f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

/// Vertices of obstacle `i` at pose [x, y, heading]: the shape turned about its origin and
/// moved there, as ppide-motion places it (`ppide_geometry::rigid`).
fn placed(trace: &Trace, i: usize, pose: [f64; 3]) -> Vec<DVec2> {
    let o = v2(trace.origins[i]);
    let shift = DVec2::new(pose[0], pose[1]) - o;
    trace.shapes[i]
        .iter()
        .map(|v| rigid(v2(*v), o, pose[2], shift))
        .collect()
}

fn shape_el(out: &mut String, f: &Frame, seg: bool, pts: &[DVec2], style: &str) {
    if seg && pts.len() == 2 {
        let _ = write!(
            out,
            r#"<line class="obstacle" x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" {style}/>"#,
            f.x(pts[0].x),
            f.y(pts[0].y),
            f.x(pts[1].x),
            f.y(pts[1].y)
        );
    } else {
        let _ = write!(
            out,
            r#"<polygon class="obstacle" points="{}" {style}/>"#,
            f.pts(pts)
        );
    }
}

fn title_of(trace: &Trace, name: &str) -> String {
    let setup = &trace.setup;
    let robot = if setup.radius > 0.0 {
        format!(", robot radius {} m", setup.radius)
    } else {
        String::new()
    };
    // What does not apply to the planner (the reference has no predictor and no safety mode)
    // is left out.
    let predictor = setup
        .predictor
        .as_ref()
        .map_or_else(String::new, |p| format!(" with {p} prediction"));
    let safety = setup
        .safety
        .map_or_else(String::new, |s| format!(", {s} safety"));
    format!("{name}: {}{predictor}{safety}{robot}", setup.planner)
}

/// The robot's executed motion up to and including round `k`, as points.
fn executed_until(trace: &Trace, k: usize) -> Vec<DVec2> {
    trace.rounds[..=k]
        .iter()
        .flat_map(|r| r.executed.iter().map(|s| DVec2::new(s[1], s[2])))
        .collect()
}

/// Four representative states of a run side by side (the paper's Fig. 4): obstacles at their
/// true pose (solid) and five rounds earlier (dotted), the robot's trail, and the path planned
/// that round (solid, with nodes).
pub fn strip_svg(name: &str, trace: &Trace) -> Result<String, TraceError> {
    check_trace(trace, None)?;
    let n = trace.rounds.len();
    let picks: Vec<usize> = [0, n / 3, 2 * n / 3, n - 1].into_iter().collect();
    let (min, max) = (v2(trace.workspace[0]), v2(trace.workspace[1]));
    let panel_w = 300.0;
    let f0 = Frame::new(min, max, panel_w, 0.0, 0.0);
    let (w, h) = (4.0 * (panel_w + 70.0) + 20.0, f0.height() + 130.0);
    let mut out = String::new();
    let title = title_of(trace, name);
    let _ = write!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><title>{}</title><rect width="100%" height="100%" fill="#fff"/><text x="60" y="22" font-size="15" font-weight="bold">{}</text>"##,
        esc(&title),
        esc(&title)
    );
    for (panel, &k) in picks.iter().enumerate() {
        let left = 60.0 + panel as f64 * (panel_w + 70.0);
        strip_panel(
            &mut out,
            trace,
            k,
            &Frame::new(min, max, panel_w, left, 60.0),
        );
    }
    out.push_str("</svg>\n");
    Ok(out)
}

/// One state of the strip: round `k` in frame `f`.
fn strip_panel(out: &mut String, trace: &Trace, k: usize, f: &Frame) {
    let r = &trace.rounds[k];
    let _ = write!(
        out,
        r##"<g class="state" data-round="{k}"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#fafafa" stroke="#000"/>"##,
        f.left,
        f.top,
        f.width(),
        f.height()
    );
    axes(out, f);
    strip_obstacles(out, trace, k, f);
    let trail = executed_until(trace, k);
    let _ = write!(
        out,
        r##"<polyline points="{}" fill="none" stroke="#56B4E9" stroke-width="1.5"/>"##,
        f.pts(&trail)
    );
    let path: Vec<DVec2> = r.path.iter().copied().map(v2).collect();
    if path.len() >= 2 {
        let _ = write!(
            out,
            r#"<polyline class="plan" points="{}" fill="none" stroke="{}" stroke-width="2"/>"#,
            f.pts(&path),
            PALETTE[0]
        );
        for p in &path {
            let _ = write!(
                out,
                r#"<circle cx="{:.2}" cy="{:.2}" r="2.5" fill="{}"/>"#,
                f.x(p.x),
                f.y(p.y),
                PALETTE[0]
            );
        }
    }
    let (s, g, rb) = (v2(trace.start), v2(trace.goal), v2(r.robot));
    let _ = write!(
        out,
        r##"<rect x="{:.2}" y="{:.2}" width="8" height="8" fill="#D55E00"/><circle cx="{:.2}" cy="{:.2}" r="4" fill="#009E73"/><circle class="robot" cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#000" fill-opacity="0.8"/><text x="{:.2}" y="{:.2}" font-size="12">round {}, t = {:.1} s{}</text></g>"##,
        f.x(g.x) - 4.0,
        f.y(g.y) - 4.0,
        f.x(s.x),
        f.y(s.y),
        f.x(rb.x),
        f.y(rb.y),
        (trace.setup.radius * f.scale).max(5.0),
        f.left,
        f.top - 8.0,
        k + 1,
        r.t,
        if r.waited { " (waiting)" } else { "" }
    );
}

/// The obstacles present in round `k`: five rounds earlier dotted, now solid.
fn strip_obstacles(out: &mut String, trace: &Trace, k: usize, f: &Frame) {
    let (r, earlier) = (&trace.rounds[k], &trace.rounds[k.saturating_sub(5)]);
    for i in 0..trace.shapes.len() {
        if r.absent.contains(&i) {
            continue;
        }
        let seg = trace.segments[i];
        let dotted = if seg {
            r##"stroke="#777" stroke-width="2" stroke-dasharray="2 3" fill="none""##
        } else {
            r##"stroke="#777" stroke-dasharray="2 3" fill="none""##
        };
        shape_el(out, f, seg, &placed(trace, i, earlier.poses[i]), dotted);
        let solid = if seg {
            r##"stroke="#333" stroke-width="4""##
        } else {
            r##"fill="#9a9a9a" stroke="#333""##
        };
        shape_el(out, f, seg, &placed(trace, i, r.poses[i]), solid);
    }
}

/// The replay page, with `@KEY@` where [`fill`] puts each part (title, frame counts, the key
/// to the swept regions, the drawing and the data).
const TEMPLATE: &str = include_str!("replay.html");

/// `template` with every `@KEY@` of `values` replaced, in one pass: a value is never scanned
/// for keys, so a title holding `@DATA@` stays as it is.
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(i) = rest.find('@') {
        out.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        let key = values
            .iter()
            .find(|(k, _)| after.strip_prefix(k).is_some_and(|r| r.starts_with('@')));
        match key {
            Some((k, v)) => {
                out.push_str(v);
                rest = &after[k.len() + 1..];
            }
            None => {
                out.push('@');
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// A number of the replay's data as JSON: an integral value as an integer (`60`, not `60.0`),
/// any other with the fewest digits that read back the same.
#[derive(Clone, Copy)]
struct Num(f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let v = self.0;
        if v.fract() == 0.0 && v.abs() < 1e15 {
            s.serialize_i64(v as i64)
        } else {
            s.serialize_f64(v)
        }
    }
}

/// Numbers rounded to centimetres (the replay draws nothing finer), as a flat JSON array.
struct Cm(Vec<f64>);

impl Cm {
    fn of(values: impl IntoIterator<Item = f64>) -> Cm {
        Cm(values
            .into_iter()
            .map(|v| (v * 100.0).round() / 100.0)
            .collect())
    }
}

impl Serialize for Cm {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().map(|&v| Num(v)))
    }
}

/// What the replay's script reads (`const D`): the frame, the shapes once, and every round.
#[derive(Serialize)]
struct ReplayData<'a> {
    scale: Num,
    left: Num,
    top: Num,
    minx: Num,
    maxy: Num,
    round: Num,
    seg: &'a [bool],
    /// Reference points at t = 0, flat.
    origins: Cm,
    /// Each obstacle's vertices at t = 0, flat.
    shapes: Vec<Cm>,
    end: Cm,
    #[serde(rename = "endTime")]
    end_time: Num,
    /// The run's outcome, shown when the playback reaches the end.
    outcome: String,
    rounds: Vec<ReplayRound<'a>>,
}

/// One round of the replay's data, in short keys (the data of a long run is large).
#[derive(Serialize)]
struct ReplayRound<'a> {
    /// Start time.
    t: Num,
    /// The robot.
    r: Cm,
    /// True poses, 3 numbers an obstacle.
    p: Cm,
    /// Predicted poses.
    q: Cm,
    /// The regions planned against, if any.
    s: Option<Vec<Cm>>,
    /// The path planned.
    path: Cm,
    /// The receding mode's planned trajectory: its points, then their times.
    pl: Cm,
    plt: Cm,
    /// The prediction sets: per obstacle, x, y and r for each lead.
    ps: Vec<Cm>,
    /// The reachable sets (guarded mode): each its obstacle, its vertices, its centre, its
    /// growth and its turn either way.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    rs: Vec<ReplayReachable>,
    /// The executed motion's points.
    x: Cm,
    /// Their times.
    xt: Cm,
    /// Waited (0 or 1).
    w: u8,
    /// Collisions.
    c: usize,
    /// Absent obstacles.
    a: &'a [usize],
}

/// One reachable set of the replay's data.
#[derive(Serialize)]
struct ReplayReachable {
    o: usize,
    v: Cm,
    c: Cm,
    g: Num,
    w: Num,
}

/// The replay's data for a trace, as JSON.
fn replay_data(trace: &Trace, f: &Frame, outcome: String) -> String {
    let data = ReplayData {
        scale: Num(f.scale),
        left: Num(f.left),
        top: Num(f.top),
        minx: Num(trace.workspace[0][0]),
        maxy: Num(trace.workspace[1][1]),
        round: Num(trace.round),
        seg: &trace.segments,
        origins: Cm::of(trace.origins.iter().flatten().copied()),
        shapes: trace
            .shapes
            .iter()
            .map(|s| Cm::of(s.iter().flatten().copied()))
            .collect(),
        end: Cm::of(trace.end),
        end_time: Num(trace.end_time),
        outcome,
        rounds: trace
            .rounds
            .iter()
            .map(|r| ReplayRound {
                t: Num(r.t),
                r: Cm::of(r.robot),
                p: Cm::of(r.poses.iter().flatten().copied()),
                // An absent obstacle has no prediction; the page hides it (`a`), so its slot
                // holds its true pose only to keep three numbers per obstacle.
                q: Cm::of(
                    r.predicted_poses
                        .iter()
                        .zip(&r.poses)
                        .flat_map(|(q, p)| q.unwrap_or(*p)),
                ),
                s: r.regions.as_ref().map(|rs| {
                    rs.iter()
                        .map(|p| Cm::of(p.iter().flatten().copied()))
                        .collect()
                }),
                path: Cm::of(r.path.iter().flatten().copied()),
                pl: Cm::of(r.planned.iter().flat_map(|s| [s[1], s[2]])),
                plt: Cm::of(r.planned.iter().map(|s| s[0])),
                ps: r
                    .sets
                    .iter()
                    .map(|s| Cm::of(s.iter().flatten().copied()))
                    .collect(),
                rs: r
                    .reachable
                    .iter()
                    .map(|s| ReplayReachable {
                        o: s.obstacle,
                        v: Cm::of(s.vertices.iter().flatten().copied()),
                        c: Cm::of(s.centre),
                        g: Num(s.grow),
                        w: Num(s.turn),
                    })
                    .collect(),
                x: Cm::of(r.executed.iter().flat_map(|s| [s[1], s[2]])),
                xt: Cm::of(r.executed.iter().map(|s| s[0])),
                w: u8::from(r.waited),
                c: r.collisions.len(),
                a: &r.absent,
            })
            .collect(),
    };
    serde_json::to_string(&data).unwrap_or_default()
}

/// The replay's drawing: the workspace and every element the script moves, placed empty.
fn replay_svg(trace: &Trace, f: &Frame) -> String {
    let (w, h) = (f.width() + 90.0, f.height() + 70.0);
    let mut svg = String::new();
    let _ = write!(
        svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#fafafa" stroke="#000"/>"##,
        f.left,
        f.top,
        f.width(),
        f.height()
    );
    axes(&mut svg, f);
    let _ = write!(
        svg,
        r#"<g id="regions"></g><g id="reachable"></g><g id="sets"></g>"#
    );
    for (i, &seg) in trace.segments.iter().enumerate() {
        if seg {
            let _ = write!(
                svg,
                r##"<line id="q{i}" class="predicted" stroke="#0072B2" stroke-width="2" stroke-dasharray="4 3"/><line id="o{i}" class="obstacle" stroke="#333" stroke-width="4" stroke-linecap="round"/>"##
            );
        } else {
            let _ = write!(
                svg,
                r##"<polygon id="q{i}" class="predicted" fill="none" stroke="#0072B2" stroke-dasharray="4 3" points=""/><polygon id="o{i}" class="obstacle" fill="#9a9a9a" stroke="#333" points=""/>"##
            );
        }
    }
    let (s, g) = (v2(trace.start), v2(trace.goal));
    let _ = write!(
        svg,
        r##"<polyline id="trail" fill="none" stroke="#56B4E9" stroke-width="2" points=""/><polyline id="path" fill="none" stroke="#009E73" stroke-width="2.5" points=""/><g id="nodes"></g><polyline id="planned" fill="none" stroke="#CC79A7" stroke-width="2.5" stroke-dasharray="6 3" points=""/><g id="ticks"></g><circle cx="{:.2}" cy="{:.2}" r="6" fill="#009E73" stroke="#000"/><rect x="{:.2}" y="{:.2}" width="12" height="12" fill="#D55E00" stroke="#000"/><circle id="robot" r="{:.2}" fill="#000" fill-opacity="0.8"/></svg>"##,
        f.x(s.x),
        f.y(s.y),
        f.x(g.x) - 6.0,
        f.y(g.y) - 6.0,
        (trace.setup.radius * f.scale).max(6.0)
    );
    svg
}

/// The run's outcome in words, as the replay shows it at the end: reached or not (and when),
/// collisions, minimum clearance and R from `report`; without one, what the trace records
/// (arrival, collisions, time; the clearance is the judge's and only the report has it).
pub fn outcome_text(trace: &Trace, report: Option<&RunReport>) -> String {
    let reached = report.map_or(trace.end == trace.goal, |r| r.result.reached);
    let collisions = report.map_or_else(
        || trace.rounds.iter().map(|r| r.collisions.len()).sum(),
        |r| r.result.collisions,
    );
    let time = report.map_or(trace.end_time, |r| r.result.travel_time);
    let mut text = if reached {
        format!("Outcome: reached the goal at t = {time:.1} s")
    } else {
        format!(
            "Outcome: did not reach the goal (stopped at t = {time:.1} s at ({:.2}, {:.2}))",
            trace.end[0], trace.end[1]
        )
    };
    let _ = write!(
        text,
        "; {collisions} collision{}",
        if collisions == 1 { "" } else { "s" }
    );
    match report {
        Some(r) => {
            match r.result.min_clearance {
                Some(c) => {
                    let _ = write!(text, "; minimum clearance {c:.2} m");
                }
                None => text.push_str("; no obstacle was ever present"),
            }
            if let (true, Some(ratio)) = (reached, r.result.ratio) {
                let _ = write!(
                    text,
                    "; R = {ratio:.4} ({:.1} m travelled)",
                    r.result.length
                );
            }
        }
        None => text.push_str(
            " (the minimum clearance is in the run's report: `ppide simulate --html` shows it)",
        ),
    }
    text.push('.');
    text
}

/// A self-contained HTML replay of a run (the page in `replay.html`, its drawing and its
/// data): real-time playback (1× is one simulated second a second) with the robot moved along
/// its executed motion and the obstacles between their poses at the rounds' starts, and the
/// outcome ([`outcome_text`], from `report` when given) shown at the end.
pub fn replay_html(
    name: &str,
    trace: &Trace,
    report: Option<&RunReport>,
) -> Result<String, TraceError> {
    check_trace(trace, None)?;
    let (min, max) = (v2(trace.workspace[0]), v2(trace.workspace[1]));
    let f = Frame::new(min, max, 720.0, 60.0, 20.0);
    let swept_key = if trace.setup.safety.is_some_and(Safety::plans_ahead) {
        r#"<span style="color:#E69F00">▨ regions the route is planned against (each obstacle where it is predicted at the lookahead's end, grown)</span>"#
    } else if trace.rounds.iter().any(|r| r.regions.is_some()) {
        r#"<span style="color:#E69F00">▨ regions planned against (swept, grown by radius and margin)</span>"#
    } else {
        ""
    };
    let swept_key = if trace.rounds.iter().any(|r| !r.planned.is_empty()) {
        format!(
            "{swept_key}{}",
            r#"<span style="color:#CC79A7">⋯ trajectory planned in space-time (a dot a second)</span><span style="color:#0072B2">◯ prediction sets (fainter further ahead)</span>"#
        )
    } else {
        swept_key.to_string()
    };
    let swept_key = if trace.rounds.iter().any(|r| !r.reachable.is_empty()) {
        format!(
            "{swept_key}{}",
            r#"<span style="color:#D55E00">▩ reachable sets at the round's end, which the committed motion keeps out of (guarded mode; a turning one drawn as turned copies)</span>"#
        )
    } else {
        swept_key
    };
    let robot_key = if trace.setup.radius > 0.0 {
        format!("● robot (a disc of radius {} m)", trace.setup.radius)
    } else {
        "● robot (a point)".to_string()
    };
    let title = esc(&title_of(trace, name));
    let (frames, end) = (
        trace.rounds.len().to_string(),
        format!("{}", trace.end_time),
    );
    Ok(fill(
        TEMPLATE,
        &[
            ("TITLE", &title),
            ("FRAMES", &frames),
            ("END", &end),
            ("ROBOT_KEY", &esc(&robot_key)),
            ("SWEPT_KEY", &swept_key),
            ("SVG", &replay_svg(trace, &f)),
            ("DATA", &replay_data(trace, &f, outcome_text(trace, report))),
        ],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fill_replaces_each_key_once_and_never_inside_a_value() {
        let got = fill(
            "<t>@TITLE@</t> a@b @DATA@ @OTHER@",
            &[("TITLE", "x @DATA@ y"), ("DATA", "{}")],
        );
        assert_eq!(got, "<t>x @DATA@ y</t> a@b {} @OTHER@");
    }

    #[test]
    fn the_template_holds_every_key() {
        let keys = [
            "TITLE",
            "FRAMES",
            "END",
            "ROBOT_KEY",
            "SWEPT_KEY",
            "SVG",
            "DATA",
        ];
        for key in keys {
            assert!(TEMPLATE.contains(&format!("@{key}@")), "{key}");
        }
        let uses: usize = keys
            .iter()
            .map(|k| TEMPLATE.matches(&format!("@{k}@")).count())
            .sum();
        assert_eq!(
            TEMPLATE.matches('@').count(),
            2 * uses,
            "only the keys use @"
        );
    }

    #[test]
    fn replay_numbers_are_integers_when_integral_and_centimetres_otherwise() {
        let json = serde_json::to_string(&Cm::of([60.0, -0.001, 1.2345, -7.5, 0.1 + 0.2])).unwrap();
        assert_eq!(json, "[60,0,1.23,-7.5,0.3]");
        assert_eq!(
            serde_json::to_string(&Num(7.199999999999999)).unwrap(),
            "7.199999999999999"
        );
    }
}
