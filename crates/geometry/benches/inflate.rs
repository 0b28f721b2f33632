//! Three ways to grow every obstacle by a clearance δ, measured (docs/inflation.md):
//!
//! - `ours`: [`ppide_geometry::inflate_all`], the hull of each convex piece (a segment, a convex
//!   polygon, or an ear-clipping triangle) offset by a regular k-gon circumscribed about the
//!   disc;
//! - `capsules`: per edge, the hull of its two ends offset by the same k-gon, plus the original
//!   polygon itself, all as separate overlapping obstacles;
//! - `i_overlay`: the `i_overlay` crate's outline (polygons) and stroke (segments) with round
//!   joins and caps, enlarged so that it covers (see [`io_radius`]), holes filled.
//!
//! `cargo bench -p ppide-geometry --bench inflate` first prints the figures that need no clock
//! (vertex counts, which seeds' endpoints are free, path lengths, the sampling oracle's
//! violations and largest excess, the rounding shortfall of the raw i_overlay offset), then
//! runs criterion: `inflate/…` times growing whole worlds, `plan/…` planning on the grown
//! worlds from start to goal. `INFLATE_REPORT_ONLY=1` stops after the report;
//! `INFLATE_ONCE="inflate 50x250 0.6 ours"` (or `"plan 50x250 0.6 ours visgraph"`) runs one
//! criterion iteration once, inside `measured`, for
//! `valgrind --tool=callgrind --toggle-collect='*measured*'`.

use criterion::Criterion;
use i_overlay::mesh::float::outline::offset::OutlineOffset;
use i_overlay::mesh::float::stroke::offset::StrokeOffset;
use i_overlay::mesh::float::style::{LineCap, LineJoin, OutlineStyle, StrokeStyle};
use ppide_geometry::{
    Aabb, DVec2, INFLATE_SLACK, Location, Obstacle, Polygon, World, distance_segment_segment,
    inflate_all, sides_for,
};
use ppide_scene::{GenParams, Problem, generate, star};
use ppide_search::{PaperSearch, Plan, PlanError, Planner, Visgraph};
use std::f64::consts::{FRAC_PI_4, PI, TAU};
use std::hint::black_box;
use std::time::Duration;

/// Seeds of the generated worlds: 1 to `SEEDS`.
const SEEDS: u64 = 5;
/// The clearances measured, metres.
const DELTAS: [f64; 2] = [0.15, 0.6];

/// A family of worlds measured together (criterion times one pass over all of them).
struct Family {
    name: &'static str,
    problems: Vec<Problem>,
}

fn families() -> Vec<Family> {
    let generated = |n: usize, v: usize| -> Vec<Problem> {
        (1..=SEEDS)
            .map(|seed| {
                generate(&GenParams::new(n, v, seed))
                    .unwrap()
                    .validate()
                    .unwrap()
            })
            .collect()
    };
    vec![
        Family {
            name: "10x50",
            problems: generated(10, 50),
        },
        Family {
            name: "50x250",
            problems: generated(50, 250),
        },
        Family {
            name: "star40",
            problems: vec![star(40, 100.0).unwrap().validate().unwrap()],
        },
    ]
}

#[derive(Clone, Copy, PartialEq)]
enum Means {
    Ours,
    Capsules,
    IOverlay,
}

const MEANS: [Means; 3] = [Means::Ours, Means::Capsules, Means::IOverlay];

impl Means {
    fn name(self) -> &'static str {
        match self {
            Means::Ours => "ours",
            Means::Capsules => "capsules",
            Means::IOverlay => "i_overlay",
        }
    }

    fn grow(self, obstacles: &[Obstacle], delta: f64) -> Vec<Obstacle> {
        match self {
            Means::Ours => inflate_all(obstacles, delta),
            Means::Capsules => capsules(obstacles, delta),
            Means::IOverlay => io_grow(obstacles, delta, true).0,
        }
    }
}

/// The library's circumscribed k-gon (crates/geometry/src/inflate.rs, `disc_offsets`, which is
/// private), rebuilt from its public parts so that the capsules use the very same polygon.
fn circumscribed(delta: f64) -> Vec<DVec2> {
    let sides = sides_for(delta);
    let step = TAU / sides as f64;
    let big = delta / (step / 2.0).cos() * (1.0 + INFLATE_SLACK);
    (0..sides)
        .map(|k| DVec2::from_angle((k as f64 + 0.5) * step) * big)
        .collect()
}

/// Capsules per edge: each edge's two ends offset by the circumscribed k-gon, hulled; for a
/// polygon also the polygon itself (the capsules cover only its rim).
fn capsules(obstacles: &[Obstacle], delta: f64) -> Vec<Obstacle> {
    let offsets = circumscribed(delta);
    let mut out = Vec::new();
    for o in obstacles {
        for (a, b) in o.edges() {
            let pts: Vec<DVec2> = offsets
                .iter()
                .map(|&d| a + d)
                .chain(offsets.iter().map(|&d| b + d))
                .collect();
            out.push(Obstacle::Polygon(
                Polygon::hull_of(pts).expect("a k-gon has area"),
            ));
        }
        if let Obstacle::Polygon(_) = o {
            out.push(o.clone());
        }
    }
    out
}

/// Relative enlargement of the i_overlay offset for its integer arithmetic: its unit
/// directions keep about 14 bits (i_float `UnitIntVector::fast_normalize`, i32), never
/// longer than one, so an offset can fall short by about 2^-14 of itself; 2^-12 covers that
/// four times over.
const IO_REL: f64 = 1.0 / 4096.0;
/// Absolute enlargement for the grid: i_overlay rounds every coordinate to a grid of
/// 2^(ceil(log2 r) - 29) (r the half-extent of the padded input, ≤ 16 m for one generated
/// obstacle: 3e-8 m; ≤ 32 m for the star: 6e-8 m), and its snap rounding starts at one grid
/// unit. 1 µm is 17 to 33 grid units.
const IO_ABS: f64 = 1e-6;

/// i_overlay's largest arc step for round joins and caps (it clamps to 0.01π..=0.25π).
fn io_step(delta: f64) -> f64 {
    (TAU / sides_for(delta) as f64).clamp(0.01 * PI, FRAC_PI_4)
}

/// The radius handed to i_overlay for a clearance δ. Its arcs put their vertices ON the circle
/// (inscribed) with angular gaps of at most the step, so a chord dips to R cos(step / 2):
/// R = δ / cos(step / 2) makes the chords touch the δ-circle, as our circumscribed k-gon's
/// edges do. `slack` adds the rounding allowance ([`IO_REL`], [`IO_ABS`]).
fn io_radius(delta: f64, slack: bool) -> f64 {
    let r = delta / (io_step(delta) / 2.0).cos();
    if slack {
        r * (1.0 + IO_REL) + IO_ABS
    } else {
        r
    }
}

/// The i_overlay grown shapes: per obstacle, the outer contour of every shape of its outline
/// (polygons, counter-clockwise as i_overlay wants outer contours) or round-capped stroke
/// (segments). Also returns how many holes were filled.
fn io_grow(obstacles: &[Obstacle], delta: f64, slack: bool) -> (Vec<Obstacle>, usize) {
    let r = io_radius(delta, slack);
    let step = io_step(delta);
    let mut out = Vec::new();
    let mut holes = 0;
    for o in obstacles {
        let shapes = match o {
            Obstacle::Segment(s) => {
                let path: Vec<[f64; 2]> = s.ends().iter().map(|p| [p.x, p.y]).collect();
                let style = StrokeStyle::new(2.0 * r)
                    .line_join(LineJoin::Round(step))
                    .start_cap(LineCap::Round(step))
                    .end_cap(LineCap::Round(step));
                path.stroke(style, false)
            }
            Obstacle::Polygon(p) => {
                let mut path: Vec<[f64; 2]> = p.vertices().iter().map(|v| [v.x, v.y]).collect();
                if !p.is_ccw() {
                    // i_overlay takes clockwise contours for holes and shrinks them.
                    path.reverse();
                }
                path.outline(&OutlineStyle::new(r).line_join(LineJoin::Round(step)))
            }
        };
        for shape in shapes {
            holes += shape.len() - 1;
            let outer: Vec<DVec2> = shape[0].iter().map(|p| DVec2::new(p[0], p[1])).collect();
            out.push(Obstacle::Polygon(
                Polygon::new(outer).expect("i_overlay's contour is a simple polygon"),
            ));
        }
    }
    (out, holes)
}

/// SplitMix64 in [0, 1): fixed sample streams without another dependency.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Distance from `x` to an obstacle (0 inside a polygon).
fn dist(o: &Obstacle, x: DVec2) -> f64 {
    o.signed_distance(x).max(0.0)
}

/// Distance from `x` to the nearest of the obstacles.
fn dist_all(obstacles: &[Obstacle], boxes: &[Aabb], x: DVec2, near: f64) -> f64 {
    let close = |b: &Aabb| {
        x.x >= b.min.x - near
            && x.x <= b.max.x + near
            && x.y >= b.min.y - near
            && x.y <= b.max.y + near
    };
    let d = obstacles
        .iter()
        .zip(boxes)
        .filter(|(_, b)| close(b))
        .map(|(o, _)| dist(o, x))
        .fold(f64::INFINITY, f64::min);
    if d <= near {
        d
    } else {
        obstacles.iter().map(|o| dist(o, x)).fold(d, f64::min)
    }
}

/// Whether `x` is in the closed region of one of the grown pieces.
fn covered(pieces: &[Obstacle], boxes: &[Aabb], x: DVec2) -> bool {
    pieces.iter().zip(boxes).any(|(p, b)| {
        b.contains(x)
            && match p {
                Obstacle::Polygon(poly) => poly.locate(x) != Location::Outside,
                Obstacle::Segment(_) => false,
            }
    })
}

/// Samples per obstacle edge and kind for the coverage oracle.
const COVER_SAMPLES: usize = 300;
/// Interior samples per grown piece for the excess.
const EXCESS_SAMPLES: usize = 200;
/// Points per grown edge (beyond its ends) for the excess.
const EDGE_SAMPLES: usize = 8;

/// The sampling oracle. Coverage: per obstacle edge, `COVER_SAMPLES` points uniform in the
/// obstacle's δ-neighbourhood, as many on the offset rim (a boundary point plus δ along the edge's
/// normal, either side), as many on the vertex arcs (a vertex plus δ in a random direction);
/// every one whose distance is ≤ δ must lie in a grown piece. Excess: every grown piece's
/// vertices, `EDGE_SAMPLES` points on each edge, `EXCESS_SAMPLES` inside; the largest distance
/// from the original obstacles, less δ. Returns (samples, violations, max excess).
fn oracle(
    obstacles: &[Obstacle],
    pieces: &[Obstacle],
    delta: f64,
    seed: u64,
) -> (usize, usize, f64) {
    let boxes: Vec<Aabb> = obstacles.iter().map(Obstacle::aabb).collect();
    let pboxes: Vec<Aabb> = pieces.iter().map(Obstacle::aabb).collect();
    let mut s = seed;
    let mut samples = 0;
    let mut bad = 0;
    let mut check = |x: DVec2, o: &Obstacle| {
        if dist(o, x) <= delta {
            samples += 1;
            if !covered(pieces, &pboxes, x) {
                bad += 1;
            }
        }
    };
    for (o, b) in obstacles.iter().zip(&boxes) {
        let (lo, hi) = (b.min - DVec2::splat(delta), b.max + DVec2::splat(delta));
        let v = o.vertices();
        for _ in 0..COVER_SAMPLES * o.edge_count() {
            let x = DVec2::new(
                lo.x + (hi.x - lo.x) * splitmix(&mut s),
                lo.y + (hi.y - lo.y) * splitmix(&mut s),
            );
            check(x, o);
            let (a, c) = o.edge((splitmix(&mut s) * o.edge_count() as f64) as usize);
            let side = if splitmix(&mut s) < 0.5 { 1.0 } else { -1.0 };
            let n = (c - a).perp().normalize() * side;
            check(a + (c - a) * splitmix(&mut s) + n * delta, o);
            let at = v[(splitmix(&mut s) * v.len() as f64) as usize];
            check(at + DVec2::from_angle(TAU * splitmix(&mut s)) * delta, o);
        }
    }
    let near = 2.0 * delta + 0.1;
    let mut excess = f64::NEG_INFINITY;
    let mut see = |x: DVec2| excess = excess.max(dist_all(obstacles, &boxes, x, near) - delta);
    for (p, b) in pieces.iter().zip(&pboxes) {
        for (a, c) in p.edges() {
            for k in 0..=EDGE_SAMPLES {
                see(a + (c - a) * (k as f64 / (EDGE_SAMPLES + 1) as f64));
            }
        }
        if let Obstacle::Polygon(poly) = p {
            let mut got = 0;
            for _ in 0..EXCESS_SAMPLES * 20 {
                let x = DVec2::new(
                    b.min.x + (b.max.x - b.min.x) * splitmix(&mut s),
                    b.min.y + (b.max.y - b.min.y) * splitmix(&mut s),
                );
                if poly.locate(x) != Location::Outside {
                    see(x);
                    got += 1;
                    if got == EXCESS_SAMPLES {
                        break;
                    }
                }
            }
        }
    }
    (samples, bad, excess)
}

/// The raw i_overlay offset's rounding shortfall, exactly: with only the 1/cos(step/2)
/// enlargement (no [`IO_REL`], [`IO_ABS`]), the smallest distance from an obstacle to the
/// outer contour grown from it, less δ (negative: the contour dips inside the δ-offset).
fn io_shortfall(obstacles: &[Obstacle], delta: f64) -> f64 {
    let mut worst = f64::INFINITY;
    for o in obstacles {
        let (pieces, _) = io_grow(std::slice::from_ref(o), delta, false);
        for p in &pieces {
            for (a, b) in p.edges() {
                for (c, d) in o.edges() {
                    worst = worst.min(distance_segment_segment(a, b, c, d) - delta);
                }
            }
        }
    }
    worst
}

fn vertex_count(pieces: &[Obstacle]) -> usize {
    pieces.iter().map(|p| p.vertices().len()).sum()
}

/// The length of the plan, if one was returned.
fn outcome(r: &Result<Plan, PlanError>) -> Option<f64> {
    r.as_ref().ok().map(Plan::length)
}

/// The grown worlds of a family whose start and goal are free under every means.
fn grown_worlds(f: &Family, delta: f64) -> (Vec<[World; 3]>, Vec<usize>, Vec<usize>) {
    let mut kept = Vec::new();
    let mut kept_seeds = Vec::new();
    let mut skipped = Vec::new();
    for (i, p) in f.problems.iter().enumerate() {
        let worlds =
            MEANS.map(|m| World::new(*p.world.workspace(), m.grow(p.world.obstacles(), delta)));
        if worlds
            .iter()
            .all(|w| w.point_is_free(p.start) && w.point_is_free(p.goal))
        {
            kept.push(worlds);
            kept_seeds.push(i);
        } else {
            skipped.push(i);
        }
    }
    (kept, kept_seeds, skipped)
}

fn seed_name(f: &Family, i: usize) -> String {
    if f.name == "star40" {
        "star".into()
    } else {
        format!("seed {}", i + 1)
    }
}

/// Prints the report; returns the oracle's violations over every means (each means claims to
/// cover the δ-offset, so any is a bug).
fn report(fams: &[Family]) -> usize {
    let mut violations = 0;
    println!("## sizes, endpoints, paths, oracle (no clock)\n");
    for &delta in &DELTAS {
        println!(
            "δ = {delta} m: k = {} (ours, capsules); i_overlay arc step {:.4} rad, radius {:.9} m \
             (raw {:.9} m)",
            sides_for(delta),
            io_step(delta),
            io_radius(delta, true),
            io_radius(delta, false)
        );
    }
    println!(
        "\n| world | δ m | means | pieces | vertices | holes filled | seeds kept | paper: found, fallbacks, Σ length m | visgraph: found, Σ length m | oracle samples | violations | max excess mm |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for f in fams {
        for &delta in &DELTAS {
            let (kept, kept_seeds, skipped) = grown_worlds(f, delta);
            let skipped_names: Vec<String> = skipped.iter().map(|&i| seed_name(f, i)).collect();
            let seeds = format!(
                "{}/{}{}",
                kept.len(),
                f.problems.len(),
                if skipped.is_empty() {
                    String::new()
                } else {
                    format!(" (skipped: {})", skipped_names.join(", "))
                }
            );
            for (mi, m) in MEANS.iter().enumerate() {
                let g = Grown::measure(f, *m, delta);
                violations += g.bad;
                let worlds: Vec<(&World, &Problem)> = kept
                    .iter()
                    .zip(&kept_seeds)
                    .map(|(worlds, &i)| (&worlds[mi], &f.problems[i]))
                    .collect();
                let (paper, vis) = plan_totals(&worlds);
                println!(
                    "| {} | {delta} | {} | {} | {} | {} | {seeds} | {}, {}, {:.3} | {}, {:.3} | {} | {} | {:.2} |",
                    f.name,
                    m.name(),
                    g.pieces,
                    g.verts,
                    if *m == Means::IOverlay {
                        g.holes.to_string()
                    } else {
                        "–".into()
                    },
                    paper.0,
                    paper.1,
                    paper.2,
                    vis.0,
                    vis.1,
                    g.samples,
                    g.bad,
                    g.excess * 1000.0
                );
            }
        }
    }
    report_rounding(fams);
    violations
}

/// One means' grown obstacles over a family at one δ: sizes, and the oracle's verdict.
struct Grown {
    pieces: usize,
    verts: usize,
    holes: usize,
    samples: usize,
    bad: usize,
    excess: f64,
}

impl Grown {
    fn measure(f: &Family, m: Means, delta: f64) -> Grown {
        let mut g = Grown {
            pieces: 0,
            verts: 0,
            holes: 0,
            samples: 0,
            bad: 0,
            excess: f64::NEG_INFINITY,
        };
        for (i, p) in f.problems.iter().enumerate() {
            let grown = m.grow(p.world.obstacles(), delta);
            g.pieces += grown.len();
            g.verts += vertex_count(&grown);
            if m == Means::IOverlay {
                g.holes += io_grow(p.world.obstacles(), delta, true).1;
            }
            let (n, b, e) = oracle(p.world.obstacles(), &grown, delta, 1000 + i as u64);
            g.samples += n;
            g.bad += b;
            g.excess = g.excess.max(e);
        }
        g
    }
}

/// The paper's search and the optimum on grown worlds: (found, fallbacks, Σ length) and
/// (found, Σ length).
fn plan_totals(worlds: &[(&World, &Problem)]) -> ((usize, usize, f64), (usize, f64)) {
    let mut paper = (0, 0, 0.0);
    let mut vis = (0, 0.0);
    for &(w, p) in worlds {
        if let Ok(plan) = PaperSearch::default().plan(w, p.start, p.goal) {
            paper = (
                paper.0 + 1,
                paper.1 + plan.fallback as usize,
                paper.2 + plan.length(),
            );
        }
        if let Some(l) = outcome(&Visgraph.plan(w, p.start, p.goal)) {
            vis = (vis.0 + 1, vis.1 + l);
        }
    }
    (paper, vis)
}

/// How far short of δ i_overlay's raw rounding falls.
fn report_rounding(fams: &[Family]) {
    println!("\n## raw i_overlay rounding (radius δ/cos(step/2), no allowance)\n");
    for f in fams {
        for &delta in &DELTAS {
            let worst = f
                .problems
                .iter()
                .map(|p| io_shortfall(p.world.obstacles(), delta))
                .fold(f64::INFINITY, f64::min);
            println!(
                "{} δ = {delta}: smallest (distance from obstacle to its contour − δ) = {:.3e} m",
                f.name, worst
            );
        }
    }
    println!();
}

#[derive(Clone, Copy)]
enum PlannerKind {
    Paper,
    Visgraph,
}

impl PlannerKind {
    fn name(self) -> &'static str {
        match self {
            PlannerKind::Paper => "paper",
            PlannerKind::Visgraph => "visgraph",
        }
    }

    fn plan(self, w: &World, p: &Problem) -> Result<Plan, PlanError> {
        match self {
            PlannerKind::Paper => {
                PaperSearch::default().plan(w, black_box(p.start), black_box(p.goal))
            }
            PlannerKind::Visgraph => Visgraph.plan(w, black_box(p.start), black_box(p.goal)),
        }
    }
}

const PLANNERS: [PlannerKind; 2] = [PlannerKind::Paper, PlannerKind::Visgraph];

/// One pass: every world of the family grown.
fn inflate_pass(f: &Family, m: Means, delta: f64) -> usize {
    f.problems
        .iter()
        .map(|p| {
            m.grow(black_box(p.world.obstacles()), black_box(delta))
                .len()
        })
        .sum()
}

/// One pass: a plan on every kept grown world.
fn plan_pass(
    f: &Family,
    kept: &[[World; 3]],
    seeds: &[usize],
    mi: usize,
    pk: PlannerKind,
) -> usize {
    kept.iter()
        .zip(seeds)
        .map(|(w, &i)| {
            pk.plan(&w[mi], &f.problems[i])
                .map_or(0, |pl| pl.path.len())
        })
        .sum()
}

fn benches(c: &mut Criterion, fams: &[Family]) {
    let mut group = c.benchmark_group("inflate");
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(4));
    for f in fams {
        for &delta in &DELTAS {
            for m in MEANS {
                group.bench_function(format!("{}/{delta}/{}", f.name, m.name()), |b| {
                    b.iter(|| inflate_pass(f, m, delta))
                });
            }
        }
    }
    group.finish();
    let mut group = c.benchmark_group("plan");
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(4));
    group.sample_size(40);
    for f in fams {
        for &delta in &DELTAS {
            let (kept, seeds, _) = grown_worlds(f, delta);
            if kept.is_empty() {
                continue;
            }
            for (mi, m) in MEANS.iter().enumerate() {
                for pk in PLANNERS {
                    group.bench_function(
                        format!("{}/{delta}/{}/{}", f.name, m.name(), pk.name()),
                        |b| b.iter(|| plan_pass(f, &kept, &seeds, mi, pk)),
                    );
                }
            }
        }
    }
    group.finish();
}

/// The one function callgrind counts (`--toggle-collect='*measured*'`).
#[inline(never)]
fn measured(run: &dyn Fn() -> usize) -> usize {
    run()
}

fn once(fams: &[Family], spec: &str) {
    let words: Vec<&str> = spec.split_whitespace().collect();
    let fam = fams
        .iter()
        .find(|f| words.get(1) == Some(&f.name))
        .expect("INFLATE_ONCE: family 10x50, 50x250 or star40");
    let delta: f64 = words
        .get(2)
        .and_then(|d| d.parse().ok())
        .expect("INFLATE_ONCE: δ");
    let mi = MEANS
        .iter()
        .position(|m| words.get(3) == Some(&m.name()))
        .expect("INFLATE_ONCE: means ours, capsules or i_overlay");
    let n = match words[0] {
        "inflate" => measured(&|| inflate_pass(fam, MEANS[mi], delta)),
        "plan" => {
            let pk = PLANNERS
                .into_iter()
                .find(|p| words.get(4) == Some(&p.name()))
                .expect("INFLATE_ONCE: planner paper or visgraph");
            let (kept, seeds, _) = grown_worlds(fam, delta);
            measured(&|| plan_pass(fam, &kept, &seeds, mi, pk))
        }
        _ => panic!("INFLATE_ONCE: inflate or plan"),
    };
    println!("{spec}: {n}");
}

fn main() {
    let fams = families();
    if let Ok(spec) = std::env::var("INFLATE_ONCE") {
        once(&fams, &spec);
        return;
    }
    let violations = report(&fams);
    assert_eq!(
        violations, 0,
        "the sampling oracle found {violations} points within δ that no grown shape covers"
    );
    if std::env::var_os("INFLATE_REPORT_ONLY").is_some() {
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c, &fams);
    c.final_summary();
}
