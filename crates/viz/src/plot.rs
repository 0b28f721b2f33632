//! Small SVG plots for the tables: lines (optionally log y) and histograms.

use crate::svg::{PALETTE, esc, fmt_tick, tick_step, ticks};
use std::fmt::Write;

/// One named series of (x, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its legend entry.
    pub name: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
}

/// Where a plot's data goes: the data ranges and the plot rectangle.
struct Axes {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    left: f64,
    top: f64,
    w: f64,
    h: f64,
    log_y: bool,
}

impl Axes {
    /// The ranges of every series (y as plotted), in the standard rectangle.
    fn new(series: &[Series], log_y: bool) -> Axes {
        let mut a = Axes {
            x0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y0: f64::INFINITY,
            y1: f64::NEG_INFINITY,
            left: 70.0,
            top: 40.0,
            w: 480.0,
            h: 260.0,
            log_y,
        };
        for s in series {
            for &(x, y) in &s.points {
                let y = a.ty(y);
                a.x0 = a.x0.min(x);
                a.x1 = a.x1.max(x);
                a.y0 = a.y0.min(y);
                a.y1 = a.y1.max(y);
            }
        }
        if !(a.x0.is_finite() && a.y0.is_finite()) {
            (a.x0, a.x1, a.y0, a.y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if a.x1 <= a.x0 {
            a.x1 = a.x0 + 1.0;
        }
        if a.y1 <= a.y0 {
            a.y1 = a.y0 + 1.0;
        }
        a
    }

    /// y as plotted (log10 on a log axis).
    fn ty(&self, y: f64) -> f64 {
        if self.log_y { y.max(1e-300).log10() } else { y }
    }

    fn px(&self, x: f64) -> f64 {
        self.left + (x - self.x0) / (self.x1 - self.x0) * self.w
    }

    fn py(&self, y: f64) -> f64 {
        self.top + (self.y1 - y) / (self.y1 - self.y0) * self.h
    }
}

/// A line plot with labelled axes (units in the labels); `log_y` plots log10 of y.
pub fn line_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> String {
    let a = Axes::new(series, log_y);
    let (left, top, w, h) = (a.left, a.top, a.w, a.h);
    let mut out = String::new();
    let total_h = top + h + 60.0 + 18.0 * series.len() as f64;
    let _ = write!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{total_h:.0}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="#fff"/><text x="{left}" y="24" font-size="14" font-weight="bold">{}</text><rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#000"/>"##,
        left + w + 30.0,
        esc(title)
    );
    axis_ticks(&mut out, &a);
    let _ = write!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text><text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
        left + w / 2.0,
        top + h + 34.0,
        esc(x_label),
        top + h / 2.0,
        top + h / 2.0,
        esc(y_label)
    );
    for (k, s) in series.iter().enumerate() {
        series_line(&mut out, &a, k, s);
    }
    out.push_str("</svg>\n");
    out
}

/// The ticks and tick labels of both axes.
fn axis_ticks(out: &mut String, a: &Axes) {
    let (left, top, h) = (a.left, a.top, a.h);
    for x in ticks(a.x0, a.x1, tick_step(a.x1 - a.x0)) {
        let _ = write!(
            out,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#000"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            a.px(x),
            top + h,
            a.px(x),
            top + h + 4.0,
            a.px(x),
            top + h + 16.0,
            fmt_tick(x)
        );
    }
    for y in ticks(a.y0, a.y1, tick_step(a.y1 - a.y0)) {
        let label = if a.log_y {
            format!("1e{}", fmt_tick(y))
        } else {
            fmt_tick(y)
        };
        let _ = write!(
            out,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#000"/><text x="{:.1}" y="{:.1}" text-anchor="end">{label}</text>"##,
            left - 4.0,
            a.py(y),
            left,
            a.py(y),
            left - 6.0,
            a.py(y) + 4.0
        );
    }
}

/// Series `k`: its line, its points and its legend entry.
fn series_line(out: &mut String, a: &Axes, k: usize, s: &Series) {
    let c = PALETTE[k % PALETTE.len()];
    let pts: Vec<String> = s
        .points
        .iter()
        .map(|&(x, y)| format!("{:.1},{:.1}", a.px(x), a.py(a.ty(y))))
        .collect();
    let _ = write!(
        out,
        r#"<polyline class="series" points="{}" fill="none" stroke="{c}" stroke-width="2"/>"#,
        pts.join(" ")
    );
    for p in &s.points {
        let _ = write!(
            out,
            r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{c}"/>"#,
            a.px(p.0),
            a.py(a.ty(p.1))
        );
    }
    let (left, ly) = (a.left, a.top + a.h + 52.0 + 18.0 * k as f64);
    let _ = write!(
        out,
        r#"<line x1="{left}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{c}" stroke-width="3"/><text x="{:.1}" y="{:.1}">{}</text>"#,
        left + 24.0,
        left + 30.0,
        ly + 4.0,
        esc(&s.name)
    );
}

/// A histogram of several samples on shared bins over [lo, hi].
pub fn histogram(
    title: &str,
    x_label: &str,
    samples: &[(String, Vec<f64>)],
    lo: f64,
    hi: f64,
    bins: usize,
) -> String {
    let width = (hi - lo) / bins as f64;
    let series: Vec<Series> = samples
        .iter()
        .map(|(name, xs)| {
            let mut counts = vec![0usize; bins];
            for &x in xs {
                if x.is_finite() {
                    let b = (((x - lo) / width).floor().max(0.0) as usize).min(bins - 1);
                    counts[b] += 1;
                }
            }
            let n = xs.len().max(1) as f64;
            Series {
                name: format!("{name} ({} runs)", xs.len()),
                points: counts
                    .iter()
                    .enumerate()
                    .map(|(b, c)| (lo + (b as f64 + 0.5) * width, *c as f64 / n))
                    .collect(),
            }
        })
        .collect();
    line_plot(title, x_label, "share of runs", &series, false)
}
