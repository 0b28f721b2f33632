//! Static pictures of a world and its planned paths.

use ppide_geometry::{DVec2, Obstacle, World, path_length, ratio};
use std::fmt::Write;

/// Okabe-Ito colours: distinguishable with the common colour-vision deficiencies.
pub const PALETTE: [&str; 7] = [
    "#0072B2", "#E69F00", "#009E73", "#CC79A7", "#D55E00", "#56B4E9", "#000000",
];

/// One planner's path for the legend.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedPath {
    /// The planner's name.
    pub name: String,
    /// The path.
    pub path: Vec<DVec2>,
}

/// Escapes text for XML.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Maps workspace metres to picture pixels, y up: the frame every picture of ppide draws in.
///
/// ```
/// use ppide_viz::Frame;
/// use ppide_geometry::DVec2;
/// let f = Frame::new(DVec2::ZERO, DVec2::splat(10.0), 100.0, 5.0, 5.0);
/// assert_eq!((f.x(10.0), f.y(10.0)), (105.0, 5.0));
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// The lower left corner drawn, m.
    pub min: DVec2,
    /// The upper right corner drawn, m.
    pub max: DVec2,
    /// Pixels per metre.
    pub scale: f64,
    /// The picture's left edge, px.
    pub left: f64,
    /// The picture's top edge, px.
    pub top: f64,
}

impl Frame {
    /// The box from `min` to `max`, `width_px` wide, its top left corner at (`left`, `top`).
    pub fn new(min: DVec2, max: DVec2, width_px: f64, left: f64, top: f64) -> Frame {
        Frame {
            min,
            max,
            scale: width_px / (max.x - min.x),
            left,
            top,
        }
    }
    /// The box round `points` with `margin` metres on every side (the unit square when there
    /// are none), `width_px` wide.
    pub fn fit(
        points: impl IntoIterator<Item = DVec2>,
        margin: f64,
        width_px: f64,
        left: f64,
        top: f64,
    ) -> Frame {
        let (min, max) = points.into_iter().fold(
            (DVec2::splat(f64::MAX), DVec2::splat(f64::MIN)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        );
        let (min, max) = if min.x > max.x {
            (DVec2::ZERO, DVec2::ONE)
        } else {
            (min, max)
        };
        Frame::new(min - margin, max + margin, width_px, left, top)
    }
    /// A workspace x as a pixel column.
    pub fn x(&self, x: f64) -> f64 {
        self.left + (x - self.min.x) * self.scale
    }
    /// A workspace y as a pixel row (y up).
    pub fn y(&self, y: f64) -> f64 {
        self.top + (self.max.y - y) * self.scale
    }
    /// The box's width, px.
    pub fn width(&self) -> f64 {
        (self.max.x - self.min.x) * self.scale
    }
    /// The box's height, px.
    pub fn height(&self) -> f64 {
        (self.max.y - self.min.y) * self.scale
    }
    /// A polyline's SVG `points`, to 0.01 px.
    pub fn pts(&self, pts: &[DVec2]) -> String {
        let mut s = String::new();
        for (k, p) in pts.iter().enumerate() {
            if k > 0 {
                s.push(' ');
            }
            let _ = write!(s, "{:.2},{:.2}", self.x(p.x), self.y(p.y));
        }
        s
    }
}

/// A "nice" tick step for a span (1, 2 or 5 times a power of ten, about 5 ticks).
pub(crate) fn tick_step(span: f64) -> f64 {
    let raw = span / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// Axes with ticks in metres, and a scale bar.
pub(crate) fn axes(out: &mut String, f: &Frame) {
    let step = tick_step(f.max.x - f.min.x);
    let _ = write!(
        out,
        r##"<g class="axes" font-size="11" fill="#333" stroke="#333">"##
    );
    for x in ticks(f.min.x, f.max.x, step) {
        let px = f.x(x);
        let _ = write!(
            out,
            r#"<line x1="{px:.2}" y1="{:.2}" x2="{px:.2}" y2="{:.2}"/><text x="{px:.2}" y="{:.2}" text-anchor="middle" stroke="none">{}</text>"#,
            f.y(f.min.y),
            f.y(f.min.y) + 4.0,
            f.y(f.min.y) + 16.0,
            fmt_tick(x)
        );
    }
    let step_y = tick_step(f.max.y - f.min.y);
    for y in ticks(f.min.y, f.max.y, step_y) {
        let py = f.y(y);
        let _ = write!(
            out,
            r#"<line x1="{:.2}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}"/><text x="{:.2}" y="{:.2}" text-anchor="end" stroke="none">{}</text>"#,
            f.x(f.min.x) - 4.0,
            f.x(f.min.x),
            f.x(f.min.x) - 6.0,
            py + 4.0,
            fmt_tick(y)
        );
    }
    let _ = write!(
        out,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle" stroke="none">x / m</text><text x="{:.2}" y="{:.2}" text-anchor="middle" stroke="none" transform="rotate(-90 {:.2} {:.2})">y / m</text>"#,
        f.x(0.5 * (f.min.x + f.max.x)),
        f.y(f.min.y) + 32.0,
        f.x(f.min.x) - 34.0,
        f.y(0.5 * (f.min.y + f.max.y)),
        f.x(f.min.x) - 34.0,
        f.y(0.5 * (f.min.y + f.max.y))
    );
    // Scale bar: one tick step, bottom right inside the workspace.
    let (bx, by) = (f.x(f.max.x) - step * f.scale - 10.0, f.y(f.min.y) - 12.0);
    let _ = write!(
        out,
        r#"<g class="scale-bar"><line x1="{bx:.2}" y1="{by:.2}" x2="{:.2}" y2="{by:.2}" stroke-width="3"/><text x="{:.2}" y="{:.2}" text-anchor="middle" stroke="none">{} m</text></g></g>"#,
        bx + step * f.scale,
        bx + 0.5 * step * f.scale,
        by - 6.0,
        fmt_tick(step)
    );
}

pub(crate) fn fmt_tick(v: f64) -> String {
    // At most six decimals, trailing zeros dropped.
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// The ticks of [lo, hi] at multiples of `step`, computed as k·step rather than by repeated
/// adding (0.2 added to 1.0 must not print as 1.2000000000000002).
pub(crate) fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let (k0, k1) = (
        (lo / step - 1e-9).ceil() as i64,
        (hi / step + 1e-9).floor() as i64,
    );
    (k0..=k1).map(|k| k as f64 * step).collect()
}

/// An obstacle as an SVG element with class `obstacle` (and `extra` attributes).
pub(crate) fn obstacle_el(out: &mut String, f: &Frame, o: &Obstacle, index: usize, extra: &str) {
    match o {
        Obstacle::Segment(s) => {
            let [a, b] = *s.ends();
            let _ = write!(
                out,
                r##"<line class="obstacle segment" data-index="{index}" x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#444" stroke-width="4" stroke-linecap="round" {extra}/>"##,
                f.x(a.x),
                f.y(a.y),
                f.x(b.x),
                f.y(b.y)
            );
        }
        Obstacle::Polygon(p) => {
            let _ = write!(
                out,
                r##"<polygon class="obstacle polygon" data-index="{index}" points="{}" fill="#9a9a9a" stroke="#444" stroke-width="1" {extra}/>"##,
                f.pts(p.vertices())
            );
        }
    }
}

pub(crate) fn endpoints(out: &mut String, f: &Frame, start: DVec2, goal: DVec2) {
    let _ = write!(
        out,
        r##"<circle class="start" cx="{:.2}" cy="{:.2}" r="6" fill="#009E73" stroke="#000"/><rect class="goal" x="{:.2}" y="{:.2}" width="12" height="12" fill="#D55E00" stroke="#000"/>"##,
        f.x(start.x),
        f.y(start.y),
        f.x(goal.x) - 6.0,
        f.y(goal.y) - 6.0
    );
}

/// A disc robot in a plan picture: its radius, and the obstacles grown by it (the
/// configuration space its centre was planned in).
#[derive(Debug, Clone, Copy)]
pub struct DiscRobot<'a> {
    /// The robot's radius, m.
    pub radius: f64,
    /// The obstacles grown by the radius (`ppide_scene::Problem::configuration_space`).
    pub grown: &'a World,
}

/// The picture of a plan: workspace, obstacles, start (circle), goal (square), and one path per
/// planner in its own colour, with length and R in the legend.
pub fn plan_svg(
    title: &str,
    world: &World,
    start: DVec2,
    goal: DVec2,
    paths: &[PlannedPath],
) -> String {
    plan_picture(title, world, None, start, goal, paths)
}

/// The picture of a disc robot's plan: as [`plan_svg`], with the grown obstacles drawn faintly
/// (where the robot's centre may not go, so the path touches them and not the obstacles) and
/// the robot's disc at the start and the goal.
pub fn disc_plan_svg(
    title: &str,
    world: &World,
    robot: DiscRobot<'_>,
    start: DVec2,
    goal: DVec2,
    paths: &[PlannedPath],
) -> String {
    plan_picture(title, world, Some(robot), start, goal, paths)
}

/// The grown obstacles, faint and dashed, under everything else.
fn grown_obstacles(out: &mut String, f: &Frame, grown: &World) {
    for (i, o) in grown.obstacles().iter().enumerate() {
        let pts: Vec<DVec2> = match o {
            Obstacle::Segment(s) => s.ends().to_vec(),
            Obstacle::Polygon(p) => p.vertices().to_vec(),
        };
        let _ = write!(
            out,
            r##"<polygon class="grown" data-index="{i}" points="{}" fill="#9a9a9a" fill-opacity="0.18" stroke="#888" stroke-dasharray="3 2"/>"##,
            f.pts(&pts)
        );
    }
}

/// The robot's disc at the start and at the goal.
fn robot_discs(out: &mut String, f: &Frame, radius: f64, start: DVec2, goal: DVec2) {
    for p in [start, goal] {
        let _ = write!(
            out,
            r##"<circle class="robot-disc" cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#000" fill-opacity="0.12" stroke="#000"/>"##,
            f.x(p.x),
            f.y(p.y),
            radius * f.scale
        );
    }
}

fn plan_picture(
    title: &str,
    world: &World,
    robot: Option<DiscRobot<'_>>,
    start: DVec2,
    goal: DVec2,
    paths: &[PlannedPath],
) -> String {
    let ws = world.workspace();
    let f = Frame::new(ws.min(), ws.max(), 640.0, 60.0, 40.0);
    let rows = paths.len() + usize::from(robot.is_some());
    let legend_h = 22.0 * rows as f64 + 10.0;
    let (w, h) = (f.width() + 90.0, f.height() + 90.0 + legend_h);
    let mut out = String::new();
    let _ = write!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><title>{}</title><rect width="100%" height="100%" fill="#fff"/>"##,
        esc(title)
    );
    let _ = write!(
        out,
        r#"<text x="{:.2}" y="24" font-size="16" font-weight="bold">{}</text>"#,
        f.left,
        esc(title)
    );
    let _ = write!(
        out,
        r##"<rect class="workspace" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#fafafa" stroke="#000"/>"##,
        f.left,
        f.top,
        f.width(),
        f.height()
    );
    axes(&mut out, &f);
    if let Some(r) = robot {
        grown_obstacles(&mut out, &f, r.grown);
    }
    for (i, o) in world.obstacles().iter().enumerate() {
        obstacle_el(&mut out, &f, o, i, "");
    }
    paths_el(&mut out, &f, paths);
    if let Some(r) = robot {
        robot_discs(&mut out, &f, r.radius, start, goal);
    }
    endpoints(&mut out, &f, start, goal);
    let ly = f.top + f.height() + 48.0;
    for (k, p) in paths.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let len = path_length(&p.path);
        let r = ratio(len, start, goal);
        let y = ly + 22.0 * k as f64;
        let _ = write!(
            out,
            r#"<g class="legend"><line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{colour}" stroke-width="3"/><text x="{:.2}" y="{:.2}" font-size="13">{}: length {len:.2} m, R = {r:.4}</text></g>"#,
            f.left,
            f.left + 30.0,
            f.left + 38.0,
            y + 4.0,
            esc(&p.name)
        );
    }
    if let Some(r) = robot {
        let y = ly + 22.0 * paths.len() as f64;
        let _ = write!(
            out,
            r##"<g class="legend"><circle cx="{:.2}" cy="{y:.2}" r="7" fill="#000" fill-opacity="0.12" stroke="#000"/><rect x="{:.2}" y="{:.2}" width="12" height="10" fill="#9a9a9a" fill-opacity="0.18" stroke="#888" stroke-dasharray="3 2"/><text x="{:.2}" y="{:.2}" font-size="13">robot: a disc of radius {} m, at start and goal; faint: the obstacles grown by it</text></g>"##,
            f.left + 7.0,
            f.left + 18.0,
            y - 5.0,
            f.left + 38.0,
            y + 4.0,
            fmt_tick(r.radius)
        );
    }
    out.push_str("</svg>\n");
    out
}

/// Every planner's path in its own colour, with its nodes.
fn paths_el(out: &mut String, f: &Frame, paths: &[PlannedPath]) {
    for (k, p) in paths.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let dash = if k >= PALETTE.len() {
            r#" stroke-dasharray="6 3""#
        } else {
            ""
        };
        let _ = write!(
            out,
            r#"<polyline class="plan" data-planner="{}" points="{}" fill="none" stroke="{colour}" stroke-width="2.5"{dash}/>"#,
            esc(&p.name),
            f.pts(&p.path)
        );
        for v in &p.path {
            let _ = write!(
                out,
                r#"<circle cx="{:.2}" cy="{:.2}" r="3" fill="{colour}"/>"#,
                f.x(v.x),
                f.y(v.y)
            );
        }
    }
}
