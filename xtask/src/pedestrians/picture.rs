//! The picture of one scene (docs/images/pedestrians-scene.svg).

use super::*;

/// The methods the picture shows, in its colours' order.
pub(super) fn picture_methods() -> [Method; 3] {
    [
        Method::new(PredictorKind::Cv),
        Method::new(PredictorKind::LeastSquares),
        Method {
            input: Input::Increments,
            ..Method::new(PredictorKind::Bp)
        },
    ]
}

/// How many pedestrians the pictured scene has at least.
pub(super) const SCENE_PEDESTRIANS: usize = 5;

/// Line styles of the picture's predictions (dash patterns, so that overlapping lines stay
/// apart), in [`picture_methods`] order.
pub(super) const DASHES: [&str; 3] = [
    "",
    r#" stroke-dasharray="7 4""#,
    r#" stroke-dasharray="2 3""#,
];

/// The pictured scene: ZARA1's first scene with at least [`SCENE_PEDESTRIANS`] pedestrians
/// (chosen by its crowd, not by how well anything predicts it).
pub(super) fn scene(data: &[Benchmark]) -> Vec<&PedestrianWindow> {
    let tracks = &data[3].tracks;
    tracks
        .chunk_by(|a, b| a.first_frame == b.first_frame)
        .find(|group| group.len() >= SCENE_PEDESTRIANS)
        .map(|group| group.iter().collect())
        .unwrap_or_default()
}

pub(super) fn scene_caption(data: &[Benchmark]) -> String {
    let s = scene(data);
    let first = s.first().map_or(0, |t| t.first_frame);
    let labels: Vec<String> = picture_methods().iter().map(Method::label).collect();
    format!(
        "ZARA1, frames {first} to {} (its first scene with at least {SCENE_PEDESTRIANS} \
         pedestrians; {} of them): each pedestrian's 8 observed positions (grey dots), the 12 \
         true ones (black) and the predictions of {} (blue, orange dashed, green dotted).",
        first + 10 * (STANDARD.len() as i64 - 1),
        s.len(),
        labels.join(", ")
    )
}

/// docs/images/pedestrians-scene.svg: a scene with the observed tracks, the truth and our
/// predictions, metres to scale (y up).
pub fn picture(data: &[Benchmark]) -> String {
    let protocol: Protocol = STANDARD;
    let tracks = scene(data);
    let methods = picture_methods();
    let preds: Vec<Vec<Vec<[f64; 2]>>> = tracks
        .iter()
        .map(|t| {
            methods
                .iter()
                .map(|m| {
                    predict_track(m, &t.points[..protocol.observed], protocol.predicted)
                        .unwrap_or_default()
                })
                .collect()
        })
        .collect();
    // The data's box with half a metre round it, 720 pixels wide.
    let v = Frame::fit(
        tracks
            .iter()
            .flat_map(|t| t.points.iter())
            .chain(preds.iter().flatten().flatten())
            .map(at),
        0.5,
        720.0,
        10.0,
        40.0,
    );
    let (left, top, width, height) = (v.left, v.top, v.width(), v.height());
    let legend_h = 20.0 * (methods.len() + 2) as f64;
    let total_h = top + height + 30.0 + legend_h;
    let mut out = String::new();
    let first = tracks.first().map_or(0, |t| t.first_frame);
    let _ = write!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{total_h:.0}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="#fff"/><text x="{left}" y="24" font-size="14" font-weight="bold">ZARA1, frames {first}-{}: 8 frames observed, 12 predicted</text><rect x="{left}" y="{top}" width="{width:.1}" height="{height:.1}" fill="none" stroke="#999"/>"##,
        width + 2.0 * left,
        first + 10 * (protocol.len() as i64 - 1),
    );
    for (t, p) in tracks.iter().zip(&preds) {
        draw_track(&mut out, &v, &t.points, p, protocol.observed);
    }
    // A 1 m scale bar in the bottom left corner.
    let (bx, by) = (left + 10.0, top + height - 10.0);
    let _ = write!(
        out,
        r##"<line x1="{bx:.1}" y1="{by:.1}" x2="{:.1}" y2="{by:.1}" stroke="#000" stroke-width="2"/><text x="{bx:.1}" y="{:.1}">1 m</text>"##,
        bx + v.scale,
        by - 5.0
    );
    legend(&mut out, &v, &methods);
    out.push_str("</svg>\n");
    out
}

/// A recorded point as the picture's.
pub(super) fn at(p: &[f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

/// SVG points of a polyline of recorded points.
pub(super) fn poly(v: &Frame, pts: &[[f64; 2]]) -> String {
    v.pts(&pts.iter().map(at).collect::<Vec<_>>())
}

/// One pedestrian: the truth, every method's prediction, then the observed frames on top.
pub(super) fn draw_track(
    out: &mut String,
    v: &Frame,
    points: &[[f64; 2]],
    preds: &[Vec<[f64; 2]>],
    observed: usize,
) {
    let (obs, truth) = points.split_at(observed);
    let mut truth_line = vec![obs[obs.len() - 1]];
    truth_line.extend_from_slice(truth);
    let _ = write!(
        out,
        r##"<polyline points="{}" fill="none" stroke="#000" stroke-width="1.4"/>"##,
        poly(v, &truth_line)
    );
    for (k, pred) in preds.iter().enumerate() {
        let mut line = vec![obs[obs.len() - 1]];
        line.extend_from_slice(pred);
        let _ = write!(
            out,
            r##"<polyline points="{}" fill="none" stroke="{}" stroke-width="2"{}/>"##,
            poly(v, &line),
            ppide_viz::PALETTE[k],
            DASHES[k]
        );
    }
    let _ = write!(
        out,
        r##"<polyline points="{}" fill="none" stroke="#777" stroke-width="1.5"/>"##,
        poly(v, obs)
    );
    for q in obs {
        let _ = write!(
            out,
            r##"<circle cx="{:.1}" cy="{:.1}" r="2.2" fill="#777"/>"##,
            v.x(q[0]),
            v.y(q[1])
        );
    }
}

/// The legend below the picture: observed, truth, and each method.
pub(super) fn legend(out: &mut String, v: &Frame, methods: &[Method]) {
    let left = v.left;
    let mut ly = v.top + v.height() + 24.0;
    let mut entry = |out: &mut String, colour: &str, dash: &str, name: &str| {
        let _ = write!(
            out,
            r##"<line x1="{left}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{name}</text>"##,
            left + 30.0,
            left + 38.0,
            ly + 4.0
        );
        ly += 20.0;
    };
    entry(out, "#777", "", "observed (8 frames, 3.2 s)");
    entry(out, "#000", "", "truth (12 frames, 4.8 s)");
    for (k, m) in methods.iter().enumerate() {
        entry(out, ppide_viz::PALETTE[k], DASHES[k], &m.label());
    }
}
