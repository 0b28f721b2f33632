//! A disc as a polygon: the stand-in for a walking person (a recorded pedestrian, a simulated
//! crowd member), since obstacles are segments and polygons.

/// Sides of the polygon that stands for a disc.
pub const DISC_SIDES: usize = 12;

/// The vertices of a regular [`DISC_SIDES`]-gon circumscribed about the disc (c, r),
/// counter-clockwise from angle 0, rounded outward to the micrometre so that a file stays
/// readable and the polygon still covers the disc. Its vertices lie at most
/// `r / cos(π / DISC_SIDES) − r + 2 µm` (1.1 cm for r = 0.3 m) outside the disc.
///
/// ```
/// let poly = ppide_scene::disc_polygon([1.0, 2.0], 0.3);
/// assert_eq!(poly.len(), ppide_scene::DISC_SIDES);
/// assert!(poly.iter().all(|v| (v[0] - 1.0).hypot(v[1] - 2.0) > 0.3));
/// ```
pub fn disc_polygon(c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let step = std::f64::consts::TAU / DISC_SIDES as f64;
    let big = r / (step / 2.0).cos() + 1e-6;
    (0..DISC_SIDES)
        .map(|k| {
            let a = k as f64 * step;
            let out = |x: f64, d: f64| {
                let v = (x + big * d) * 1e6;
                (if d >= 0.0 { v.ceil() } else { v.floor() }) / 1e6
            };
            [out(c[0], a.cos()), out(c[1], a.sin())]
        })
        .collect()
}
