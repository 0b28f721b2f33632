//! The route plan of the default (`receding`) loop, on the planning worlds the loop itself
//! builds: PPIDE's runs (AR predictor, held-out seeds 9001..9003, not in any table) are traced,
//! every round's planning world is rebuilt from its regions, and each planner plans from where
//! the robot stood to the goal in every one of them. At 10 and 50 obstacles, radius 0 and 0.5.
//!
//! Five planning worlds per round (issue #18, item 3; docs/performance.md):
//! - `as_built`: the loop's own (each obstacle's predicted pose grown, non-convex ones as
//!   overlapping grown triangles);
//! - `merged`: the union of the grown pieces, by `i_overlay`, holes filled (an outline that
//!   holds the robot or the goal is replaced by the pieces in its box);
//! - `hulls`: overlapping pieces replaced by the convex hull of their union, repeatedly, until
//!   none overlap (a merge that would swallow the robot or the goal is not made);
//! - `oracle_triangles` and `oracle_convex`: built here, each obstacle at its true pose at the
//!   lookahead's end grown without prediction sets, as the loop grows it or as one convex piece.
//!
//! Before timing, one line per setting and world kind says what the worlds hold and how the
//! paper's search fared on them (`facts ...`, on stderr).
//! `cargo bench -p ppide-planner --bench loop_plan`

use criterion::{Criterion, criterion_group, criterion_main};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::float::simplify::SimplifyShape;
use ppide_astar::GridAstar;
use ppide_geometry::{Aabb, DVec2, Obstacle, Polygon, World, inflate, orient};
use ppide_planner::{DEFAULT_LOOKAHEAD, DEFAULT_MARGIN, Forecast, PLAN_EXTRA, SimConfig, run};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::DynamicProblem;
use ppide_search::{PaperSearch, Planner};
use ppide_sim::Trace;
use ppide_sim::bench::{SETUP, Setup, scene};
use std::cmp::Ordering;
use std::hint::black_box;
use std::ops::Range;
use std::time::Instant;

/// One round's question: the planning world, the robot's position, the goal.
type Round = (World, DVec2, DVec2);

/// PPIDE's traced runs on `seeds`.
fn traced(n: usize, v: usize, radius: f64, seeds: Range<u64>) -> Vec<(DynamicProblem, Trace)> {
    let setup = Setup { radius, ..SETUP };
    let cfg = SimConfig::ppide(Forecast::Predictor(PredictorKind::Ar, Settings::default()));
    seeds
        .map(|seed| {
            let p = scene(seed, n, v, setup).unwrap();
            let trace = run(&p, &cfg, true).1.unwrap();
            (p, trace)
        })
        .collect()
}

/// Every round's planning world of the traced runs.
fn loop_worlds(runs: &[(DynamicProblem, Trace)]) -> Vec<Round> {
    let mut rounds = Vec::new();
    for (p, trace) in runs {
        for r in &trace.rounds {
            let Some(regions) = &r.regions else { continue };
            let obstacles = regions.iter().map(|vs| polygon(vs)).collect();
            rounds.push((
                World::new(p.workspace, obstacles),
                DVec2::from(r.robot),
                p.goal,
            ));
        }
    }
    rounds
}

/// Every round of the traced runs with a world built here: each obstacle at its true pose at
/// the lookahead's end, grown by radius, default margin and `PLAN_EXTRA` (no prediction set),
/// as the loop grows it (`convex` false: a non-convex polygon as overlapping triangles) or as
/// one convex piece (its hull grown). A grown obstacle that holds the robot or the goal is
/// left ungrown, or out if that holds it too.
fn oracle_worlds(runs: &[(DynamicProblem, Trace)], convex: bool) -> Vec<Round> {
    let mut rounds = Vec::new();
    for (p, trace) in runs {
        let delta = p.radius + DEFAULT_MARGIN + PLAN_EXTRA;
        for r in &trace.rounds {
            let (pos, t) = (DVec2::from(r.robot), r.t + DEFAULT_LOOKAHEAD);
            let free = |pieces: &[Obstacle]| {
                pieces
                    .iter()
                    .all(|o| !o.collides(pos, pos) && !o.collides(p.goal, p.goal))
            };
            let mut obstacles = Vec::new();
            for o in &p.obstacles {
                let shape = o.at(t);
                let grown = match (&shape, convex) {
                    (Obstacle::Polygon(poly), true) => {
                        let hull = Polygon::hull_of(poly.vertices().to_vec()).unwrap();
                        inflate(&Obstacle::Polygon(hull), delta)
                    }
                    _ => inflate(&shape, delta),
                };
                if free(&grown) {
                    obstacles.extend(grown);
                } else if free(std::slice::from_ref(&shape)) {
                    obstacles.push(shape);
                }
            }
            rounds.push((World::new(p.workspace, obstacles), pos, p.goal));
        }
    }
    rounds
}

fn polygon(vs: &[[f64; 2]]) -> Obstacle {
    let vs = vs.iter().map(|&[x, y]| DVec2::new(x, y)).collect();
    Obstacle::Polygon(Polygon::new(vs).unwrap())
}

/// The union of the world's obstacles (outer contours, holes filled). An outline that holds
/// the robot or the goal (which may stand in a filled hole) is replaced by the pieces whose
/// boxes meet its box: its own, and perhaps a neighbour's, which only adds an overlap.
fn merged((w, pos, goal): &Round) -> Round {
    let contours: Vec<Vec<[f64; 2]>> = w
        .obstacles()
        .iter()
        .map(|o| o.vertices().iter().map(|v| [v.x, v.y]).collect())
        .collect();
    let mut obstacles = Vec::new();
    for shape in contours.simplify_shape(FillRule::NonZero) {
        let Some(outer) = shape.first() else { continue };
        let outline = polygon(outer);
        if outline.collides(*pos, *pos) || outline.collides(*goal, *goal) {
            let b = outline.aabb();
            let inside = w.obstacles().iter().filter(|o| b.overlaps(&o.aabb()));
            obstacles.extend(inside.cloned());
        } else {
            obstacles.push(outline);
        }
    }
    (World::new(*w.workspace(), obstacles), *pos, *goal)
}

/// Whether an edge of the ccw convex polygon `a` has every vertex of `b` strictly outside.
fn separates(a: &[DVec2], b: &[DVec2]) -> bool {
    (0..a.len()).any(|i| {
        let (p, q) = (a[i], a[(i + 1) % a.len()]);
        b.iter().all(|&x| orient(p, q, x) == Ordering::Less)
    })
}

/// The convex hull's vertices, counter-clockwise.
fn hull(points: Vec<DVec2>) -> Vec<DVec2> {
    Polygon::hull_of(points).unwrap().vertices().to_vec()
}

/// Overlapping pieces merged into the hull of their union until none overlap, except where the
/// hull would hold the robot or the goal.
fn hulls((w, pos, goal): &Round) -> Round {
    let free = |h: &[DVec2]| {
        let p = Obstacle::Polygon(Polygon::new(h.to_vec()).unwrap());
        !p.collides(*pos, *pos) && !p.collides(*goal, *goal)
    };
    let mut hs: Vec<Vec<DVec2>> = w
        .obstacles()
        .iter()
        .map(|o| hull(o.vertices().to_vec()))
        .collect();
    let mut i = 0;
    while i < hs.len() {
        let mut j = i + 1;
        let mut grew = false;
        while j < hs.len() {
            let meets = Aabb::of(&hs[i]).overlaps(&Aabb::of(&hs[j]))
                && !separates(&hs[i], &hs[j])
                && !separates(&hs[j], &hs[i]);
            let union = meets.then(|| hull([hs[i].clone(), hs[j].clone()].concat()));
            match union {
                Some(u) if free(&u) => {
                    hs[i] = u;
                    hs.swap_remove(j);
                    grew = true;
                }
                _ => j += 1,
            }
        }
        if !grew {
            i += 1;
        }
    }
    let obstacles = hs
        .into_iter()
        .map(|h| Obstacle::Polygon(Polygon::new(h).unwrap()))
        .collect();
    (World::new(*w.workspace(), obstacles), *pos, *goal)
}

/// What the worlds hold, and the paper's search on them: plans that needed the fallback to the
/// optimum, rounds with no plan, and the mean time per round of each outcome (one timing pass).
fn facts(tag: &str, rounds: &[Round], make_micros: f64) {
    let n = rounds.len() as f64;
    let pieces: usize = rounds.iter().map(|r| r.0.obstacles().len()).sum();
    let vertices: usize = rounds
        .iter()
        .map(|r| {
            r.0.obstacles()
                .iter()
                .map(|o| o.vertices().len())
                .sum::<usize>()
        })
        .sum();
    let mut split = [(0usize, 0.0f64); 3];
    let mut astar = 0.0;
    for (w, p, q) in rounds {
        let clock = Instant::now();
        let plan = PaperSearch::default().plan(w, *p, *q).ok();
        let micros = clock.elapsed().as_secs_f64() * 1e6;
        let clock = Instant::now();
        black_box(GridAstar::default().plan(w, *p, *q).ok());
        astar += clock.elapsed().as_secs_f64() * 1e6;
        let k = match &plan {
            Some(pl) if !pl.fallback => 0,
            Some(_) => 1,
            None => 2,
        };
        split[k].0 += 1;
        split[k].1 += micros;
    }
    let mean = |(c, t): (usize, f64)| if c == 0 { 0.0 } else { t / c as f64 };
    eprintln!(
        "facts {tag}: {} rounds, {:.1} obstacles and {:.0} vertices a world, made in {:.0} µs; \
         paper: {} plain ({:.0} µs each), {} fallback ({:.0} µs), {} no path ({:.0} µs); \
         A* {:.0} µs a round",
        rounds.len(),
        pieces as f64 / n,
        vertices as f64 / n,
        make_micros / n,
        split[0].0,
        mean(split[0]),
        split[1].0,
        mean(split[1]),
        split[2].0,
        mean(split[2]),
        astar / n,
    );
}

fn bench_loop_plan(c: &mut Criterion) {
    let mut group = c.benchmark_group("loop_plan");
    group.sample_size(10);
    for (n, v) in [(10, 50), (50, 250)] {
        for radius in [0.0, 0.5] {
            let runs = traced(n, v, radius, 9001..9004);
            let built = loop_worlds(&runs);
            type Make = fn(&Round) -> Round;
            let kinds: [(&str, Option<Make>); 5] = [
                ("as_built", None),
                ("merged", Some(merged)),
                ("hulls", Some(hulls)),
                ("oracle_triangles", None),
                ("oracle_convex", None),
            ];
            for (kind, make) in kinds {
                let tag = format!("{n}obs_r{radius}_{kind}");
                let clock = Instant::now();
                let rounds: Vec<Round> = match (make, kind) {
                    (Some(f), _) => built.iter().map(f).collect(),
                    (None, "oracle_triangles") => oracle_worlds(&runs, false),
                    (None, "oracle_convex") => oracle_worlds(&runs, true),
                    (None, _) => built.iter().map(|(w, p, q)| (w.clone(), *p, *q)).collect(),
                };
                facts(&tag, &rounds, clock.elapsed().as_secs_f64() * 1e6);
                if let Some(f) = make {
                    group.bench_function(format!("make_{tag}"), |b| {
                        b.iter(|| built.iter().map(f).count())
                    });
                }
                group.bench_function(format!("ppide_{tag}"), |b| {
                    b.iter(|| {
                        for (w, p, q) in &rounds {
                            black_box(PaperSearch::default().plan(w, *p, *q).ok());
                        }
                    })
                });
                group.bench_function(format!("astar_{tag}"), |b| {
                    b.iter(|| {
                        for (w, p, q) in &rounds {
                            black_box(GridAstar::default().plan(w, *p, *q).ok());
                        }
                    })
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, bench_loop_plan);
criterion_main!(benches);
