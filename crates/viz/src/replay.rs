//! Dynamic runs: the four-state strip and the HTML replay, from a trace.

use crate::svg::{Frame, PALETTE, axes, esc};
use ppide_geometry::{DVec2, rigid};
use ppide_trace::Trace;
use std::fmt::{self, Write};

/// Why a trace cannot be drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum TraceError {
    /// The trace has no rounds.
    Empty,
    /// A round's data does not match the trace's obstacles.
    Inconsistent(String),
    /// The trace belongs to another scenario.
    OtherScenario(String),
}

impl fmt::Display for TraceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TraceError::Empty => write!(f, "trace: has no rounds"),
            TraceError::Inconsistent(m) => write!(f, "trace: {m}"),
            TraceError::OtherScenario(m) => write!(f, "trace: from another scenario ({m})"),
        }
    }
}

impl std::error::Error for TraceError {}

/// What a trace must agree with to belong to a scenario.
#[derive(Debug, Clone, Copy)]
pub struct TraceScenario<'a> {
    /// Workspace corners.
    pub workspace: [[f64; 2]; 2],
    /// The start.
    pub start: [f64; 2],
    /// The goal.
    pub goal: [f64; 2],
    /// The obstacles' vertices at t = 0.
    pub shapes: &'a [Vec<[f64; 2]>],
}

/// Checks a trace's internal consistency and, given a scenario, that it belongs to it.
pub fn check_trace(trace: &Trace, scenario: Option<TraceScenario<'_>>) -> Result<(), TraceError> {
    if trace.rounds.is_empty() {
        return Err(TraceError::Empty);
    }
    let n = trace.shapes.len();
    if trace.origins.len() != n || trace.segments.len() != n {
        return Err(TraceError::Inconsistent(format!(
            "{n} shapes but {} origins and {} segment flags",
            trace.origins.len(),
            trace.segments.len()
        )));
    }
    for (k, r) in trace.rounds.iter().enumerate() {
        for (field, len) in [
            ("poses", r.poses.len()),
            ("predicted_poses", r.predicted_poses.len()),
            ("obstacles", r.obstacles.len()),
        ] {
            if len != n {
                return Err(TraceError::Inconsistent(format!(
                    "rounds[{k}].{field} has {len} entries, expected {n}"
                )));
            }
        }
        if r.executed.is_empty() {
            return Err(TraceError::Inconsistent(format!(
                "rounds[{k}].executed is empty"
            )));
        }
        let finite = r
            .robot
            .iter()
            .chain(r.poses.iter().flatten())
            .chain(r.executed.iter().flatten())
            .all(|v| v.is_finite());
        if !finite {
            return Err(TraceError::Inconsistent(format!(
                "rounds[{k}] has a non-finite number"
            )));
        }
    }
    if let Some(TraceScenario {
        workspace: ws,
        start,
        goal,
        shapes,
    }) = scenario
    {
        if ws != trace.workspace {
            return Err(TraceError::OtherScenario("its workspace differs".into()));
        }
        if start != trace.start || goal != trace.goal {
            return Err(TraceError::OtherScenario(
                "its start or goal differs".into(),
            ));
        }
        if shapes.len() != n {
            return Err(TraceError::OtherScenario(format!(
                "it has {n} obstacles, the scenario {}",
                shapes.len()
            )));
        }
        if let Some(i) = (0..n).find(|&i| shapes[i] != trace.shapes[i]) {
            return Err(TraceError::OtherScenario(format!(
                "its obstacles[{i}] differs"
            )));
        }
    }
    Ok(())
}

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
    let robot = if trace.radius > 0.0 {
        format!(", robot radius {} m", trace.radius)
    } else {
        String::new()
    };
    format!(
        "{name}: {} with {} prediction, {} safety{robot}",
        trace.planner, trace.predictor, trace.safety
    )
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
        let f = Frame::new(
            min,
            max,
            panel_w,
            60.0 + panel as f64 * (panel_w + 70.0),
            60.0,
        );
        let r = &trace.rounds[k];
        let _ = write!(
            out,
            r##"<g class="state" data-round="{k}"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#fafafa" stroke="#000"/>"##,
            f.left,
            f.top,
            f.width(),
            f.height()
        );
        axes(&mut out, &f);
        let earlier = &trace.rounds[k.saturating_sub(5)];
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
            shape_el(
                &mut out,
                &f,
                seg,
                &placed(trace, i, earlier.poses[i]),
                dotted,
            );
            let solid = if seg {
                r##"stroke="#333" stroke-width="4""##
            } else {
                r##"fill="#9a9a9a" stroke="#333""##
            };
            shape_el(&mut out, &f, seg, &placed(trace, i, r.poses[i]), solid);
        }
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
            (trace.radius * f.scale).max(5.0),
            f.left,
            f.top - 8.0,
            k + 1,
            r.t,
            if r.waited { " (waiting)" } else { "" }
        );
    }
    out.push_str("</svg>\n");
    Ok(out)
}

/// Numbers rounded to centimetres for the replay's data, as a JSON array.
fn nums(values: impl IntoIterator<Item = f64>) -> String {
    let mut s = String::from("[");
    for (k, v) in values.into_iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        let r = (v * 100.0).round() / 100.0;
        let _ = write!(s, "{}", if r == 0.0 { 0.0 } else { r });
    }
    s.push(']');
    s
}

/// A self-contained HTML replay of a run. Frames update element attributes in place.
pub fn replay_html(name: &str, trace: &Trace) -> Result<String, TraceError> {
    check_trace(trace, None)?;
    let (min, max) = (v2(trace.workspace[0]), v2(trace.workspace[1]));
    let f = Frame::new(min, max, 720.0, 60.0, 20.0);
    let (w, h) = (f.width() + 90.0, f.height() + 70.0);
    let n = trace.shapes.len();
    // Data: shapes once, then per round the poses (3 numbers per obstacle).
    let mut data = String::new();
    let _ = write!(
        data,
        r#"{{"scale":{},"left":{},"top":{},"minx":{},"maxy":{},"round":{},"seg":{},"origins":{},"shapes":[{}],"end":{},"endTime":{},"rounds":["#,
        f.scale,
        f.left,
        f.top,
        min.x,
        max.y,
        trace.round,
        serde_json::to_string(&trace.segments).unwrap_or_default(),
        nums(trace.origins.iter().flatten().copied()),
        trace
            .shapes
            .iter()
            .map(|s| nums(s.iter().flatten().copied()))
            .collect::<Vec<_>>()
            .join(","),
        nums(trace.end),
        trace.end_time
    );
    for (k, r) in trace.rounds.iter().enumerate() {
        if k > 0 {
            data.push(',');
        }
        let regions = r.regions.as_ref().map_or("null".to_string(), |s| {
            format!(
                "[{}]",
                s.iter()
                    .map(|p| nums(p.iter().flatten().copied()))
                    .collect::<Vec<_>>()
                    .join(",")
            )
        });
        let _ = write!(
            data,
            r#"{{"t":{},"r":{},"p":{},"q":{},"s":{regions},"path":{},"x":{},"w":{},"c":{},"a":{}}}"#,
            r.t,
            nums(r.robot),
            nums(r.poses.iter().flatten().copied()),
            nums(r.predicted_poses.iter().flatten().copied()),
            nums(r.path.iter().flatten().copied()),
            nums(r.executed.iter().flat_map(|s| [s[1], s[2]])),
            u8::from(r.waited),
            r.collisions.len(),
            serde_json::to_string(&r.absent).unwrap_or_else(|_| "[]".into())
        );
    }
    data.push_str("]}");
    let title = title_of(trace, name);
    let mut svg = String::new();
    let _ = write!(
        svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#fafafa" stroke="#000"/>"##,
        f.left,
        f.top,
        f.width(),
        f.height()
    );
    axes(&mut svg, &f);
    let _ = write!(svg, r#"<g id="regions"></g>"#);
    for i in 0..n {
        if trace.segments[i] {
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
        r##"<polyline id="trail" fill="none" stroke="#56B4E9" stroke-width="2" points=""/><polyline id="path" fill="none" stroke="#009E73" stroke-width="2.5" points=""/><g id="nodes"></g><circle cx="{:.2}" cy="{:.2}" r="6" fill="#009E73" stroke="#000"/><rect x="{:.2}" y="{:.2}" width="12" height="12" fill="#D55E00" stroke="#000"/><circle id="robot" r="{:.2}" fill="#000" fill-opacity="0.8"/></svg>"##,
        f.x(s.x),
        f.y(s.y),
        f.x(g.x) - 6.0,
        f.y(g.y) - 6.0,
        (trace.radius * f.scale).max(6.0)
    );
    let mut html = String::new();
    let _ = write!(
        html,
        r##"<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;margin:16px;color:#222}} .controls{{margin:8px 0;display:flex;gap:12px;align-items:center}} #scrub{{width:360px}} .key span{{margin-right:14px}}</style></head>
<body data-frame="0" data-frames="{frames}">
<h2>{title}</h2>
<div class="controls"><button id="play">Pause</button><input id="scrub" type="range" min="0" max="{last}" value="0"><label>speed <select id="speed"><option value="0.5">0.5×</option><option value="1" selected>1×</option><option value="2">2×</option><option value="4">4×</option><option value="8">8×</option></select></label><span id="clock"></span></div>
<div class="key"><span>■ obstacle (true pose)</span><span style="color:#0072B2">⬚ predicted (end of round)</span>{swept_key}<span style="color:#009E73">— path planned this round</span><span style="color:#56B4E9">— robot's motion as executed</span></div>
{svg}
<script>
"use strict";
const D = {data};
const X = x => D.left + (x - D.minx) * D.scale, Y = y => D.top + (D.maxy - y) * D.scale;
const N = D.rounds.length;
const el = id => document.getElementById(id);
function place(i, p, k) {{
  const s = D.shapes[i], ox = D.origins[2 * i], oy = D.origins[2 * i + 1];
  const x0 = p[3 * k], y0 = p[3 * k + 1], h = p[3 * k + 2], c = Math.cos(h), sn = Math.sin(h);
  const out = [];
  for (let j = 0; j < s.length; j += 2) {{
    const dx = s[j] - ox, dy = s[j + 1] - oy;
    out.push([x0 + c * dx - sn * dy, y0 + sn * dx + c * dy]);
  }}
  return out;
}}
function setShape(node, seg, pts) {{
  if (seg) {{
    node.setAttribute("x1", X(pts[0][0])); node.setAttribute("y1", Y(pts[0][1]));
    node.setAttribute("x2", X(pts[1][0])); node.setAttribute("y2", Y(pts[1][1]));
  }} else {{
    node.setAttribute("points", pts.map(q => X(q[0]).toFixed(1) + "," + Y(q[1]).toFixed(1)).join(" "));
  }}
}}
const flat = a => {{ const o = []; for (let j = 0; j < a.length; j += 2) o.push([a[j], a[j + 1]]); return o; }};
let frame = 0, playing = true, trail = [];
function show(k) {{
  const r = D.rounds[k];
  for (let i = 0; i < D.seg.length; i++) {{
    setShape(el("o" + i), D.seg[i], place(i, r.p, i));
    setShape(el("q" + i), D.seg[i], place(i, r.q, i));
    const shown = r.a.includes(i) ? "hidden" : "visible";
    el("o" + i).setAttribute("visibility", shown); el("q" + i).setAttribute("visibility", shown);
  }}
  const regions = el("regions"), rs = r.s || [];
  while (regions.childNodes.length < rs.length) {{
    const p = document.createElementNS("http://www.w3.org/2000/svg", "polygon");
    p.setAttribute("class", "region"); p.setAttribute("fill", "#E69F00"); p.setAttribute("fill-opacity", "0.15");
    p.setAttribute("stroke", "#E69F00"); p.setAttribute("stroke-dasharray", "3 2");
    regions.appendChild(p);
  }}
  regions.childNodes.forEach((p, j) => p.setAttribute("points", j < rs.length ? flat(rs[j]).map(q => X(q[0]).toFixed(1) + "," + Y(q[1]).toFixed(1)).join(" ") : ""));
  const path = flat(r.path);
  el("path").setAttribute("points", path.map(q => X(q[0]).toFixed(1) + "," + Y(q[1]).toFixed(1)).join(" "));
  const nodes = el("nodes");
  while (nodes.childNodes.length < path.length) nodes.appendChild(document.createElementNS("http://www.w3.org/2000/svg", "circle"));
  nodes.childNodes.forEach((c, j) => {{
    if (j < path.length) {{ c.setAttribute("cx", X(path[j][0])); c.setAttribute("cy", Y(path[j][1])); c.setAttribute("r", 3); c.setAttribute("fill", "#009E73"); }}
    else c.setAttribute("r", 0);
  }});
  trail = [];
  for (let j = 0; j <= k; j++) for (const q of flat(D.rounds[j].x)) trail.push(X(q[0]).toFixed(1) + "," + Y(q[1]).toFixed(1));
  el("trail").setAttribute("points", trail.join(" "));
  el("robot").setAttribute("cx", X(r.r[0])); el("robot").setAttribute("cy", Y(r.r[1]));
  el("clock").textContent = "round " + (k + 1) + " / " + N + ", t = " + r.t.toFixed(1) + " s" + (r.w ? ", waiting" : "") + (r.c ? ", collision" : "");
  el("scrub").value = k;
  document.body.dataset.frame = k;
  document.body.dataset.robot = r.r[0] + "," + r.r[1];
}}
el("play").onclick = () => {{ playing = !playing; el("play").textContent = playing ? "Pause" : "Play"; }};
el("scrub").oninput = e => {{ frame = +e.target.value; show(frame); }};
let acc = 0;
setInterval(() => {{
  if (!playing) return;
  acc += +el("speed").value;
  while (acc >= 1) {{ acc -= 1; frame = (frame + 1) % N; }}
  show(frame);
}}, 250);
show(0);
</script></body></html>
"##,
        title = esc(&title),
        frames = trace.rounds.len(),
        last = trace.rounds.len() - 1,
        swept_key = if trace.rounds.iter().any(|r| r.regions.is_some()) {
            r#"<span style="color:#E69F00">▨ regions planned against (swept, grown by radius and margin)</span>"#
        } else {
            ""
        },
    );
    Ok(html)
}
