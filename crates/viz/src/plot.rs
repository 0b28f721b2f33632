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

/// A line plot with labelled axes (units in the labels); `log_y` plots log10 of y.
pub fn line_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> String {
    let ty = |y: f64| if log_y { y.max(1e-300).log10() } else { y };
    let pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|&(x, y)| (x, ty(y))))
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in &pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        y1 = y0 + 1.0;
    }
    let (left, top, w, h) = (70.0, 40.0, 480.0, 260.0);
    let px = |x: f64| left + (x - x0) / (x1 - x0) * w;
    let py = |y: f64| top + (y1 - y) / (y1 - y0) * h;
    let mut out = String::new();
    let total_h = top + h + 60.0 + 18.0 * series.len() as f64;
    let _ = write!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{total_h:.0}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="#fff"/><text x="{left}" y="24" font-size="14" font-weight="bold">{}</text><rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#000"/>"##,
        left + w + 30.0,
        esc(title)
    );
    let sx = tick_step(x1 - x0);
    for x in ticks(x0, x1, sx) {
        let _ = write!(
            out,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#000"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            px(x),
            top + h,
            px(x),
            top + h + 4.0,
            px(x),
            top + h + 16.0,
            fmt_tick(x)
        );
    }
    let sy = tick_step(y1 - y0);
    for y in ticks(y0, y1, sy) {
        let label = if log_y {
            format!("1e{}", fmt_tick(y))
        } else {
            fmt_tick(y)
        };
        let _ = write!(
            out,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#000"/><text x="{:.1}" y="{:.1}" text-anchor="end">{label}</text>"##,
            left - 4.0,
            py(y),
            left,
            py(y),
            left - 6.0,
            py(y) + 4.0
        );
    }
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
        let c = PALETTE[k % PALETTE.len()];
        let pts: Vec<String> = s
            .points
            .iter()
            .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(ty(y))))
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
                px(p.0),
                py(ty(p.1))
            );
        }
        let ly = top + h + 52.0 + 18.0 * k as f64;
        let _ = write!(
            out,
            r#"<line x1="{left}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{c}" stroke-width="3"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            left + 24.0,
            left + 30.0,
            ly + 4.0,
            esc(&s.name)
        );
    }
    out.push_str("</svg>\n");
    out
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
