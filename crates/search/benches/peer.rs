//! The exact optimum against its peer, the `polyanya` crate (Polyanya: optimal any-angle search
//! on a navigation mesh, f32), side by side on the same scenes, in one run:
//! - build + query: ours, the world's index and a one-shot plan; polyanya, triangulation,
//!   merge and bake, then its query;
//! - query only: ours, [`Visgraph::prepare`] once, then [`Prepared::query`]; polyanya, its
//!   query on the baked mesh;
//! - ours, the preparation alone.
//!
//! Before the timings it prints one `facts` line per scene (tab-separated: name, obstacles,
//! vertices, nodes, edges, the bytes our prepared graph holds, the bytes of our world, the
//! bytes of polyanya's mesh, both path lengths), which `cargo xtask perf` puts beside the
//! criterion medians in docs/performance.md, and a `load` line (the load average) before and
//! after. Bytes are the heap bytes a structure holds once
//! built, counted by the allocator (`cap`), plus its own size. With `PEER_FACTS_ONLY=1` it
//! prints the facts and stops; `PEER_SCENES=star,corridor` keeps only the scenes whose names
//! contain one of the words; `PEER_PROFILE=ours_query:100` runs one routine (`ours_query`,
//! `ours_build_query`, `ours_prepare`, `polyanya_query`, `polyanya_build_query`) 100 times on
//! every scene without criterion, for callgrind.
//!
//! `cargo bench -p ppide-search --bench peer` (or `cargo xtask perf`)

use cap::Cap;
use criterion::{BenchmarkId, Criterion};
use glam033::Vec2;
use polyanya::{Mesh, Triangulation};
use ppide_geometry::{DVec2, Obstacle, World, path_length};
use ppide_scene::{
    GenParams, Problem, Scenario, convex_field, corridor, generate, generate_polygons, star,
};
use ppide_search::{Planner, Visgraph};
use std::alloc::System;
use std::hint::black_box;
use std::time::Duration;

#[global_allocator]
static HEAP: Cap<System> = Cap::new(System, usize::MAX);

/// The benchmark scenes, by family:
/// - `polygons_N`: `ppide gen --shape polygons` (N polygons of 5 vertices on average in a
///   100 m square; seed 2 at 50 needs a detour, seed 1 nearly none);
/// - `mixed_N`: `ppide gen` (30% of the obstacles segments, which polyanya gets as 1 mm thick
///   rectangles);
/// - `convex_N_200m`: N disjoint convex 3–7-gons in a 200 m square ([`convex_field`]);
/// - `corridor_40`: a serpentine of 40 walls ([`corridor`]);
/// - `star_N`: one star polygon of N vertices ([`star`]).
pub fn scenes() -> Vec<(&'static str, Problem)> {
    type Make = Box<dyn Fn() -> Scenario>;
    let polygons = |n, seed| -> Make {
        Box::new(move || generate_polygons(&GenParams::new(n, 5 * n, seed)).unwrap())
    };
    let mixed =
        |n, seed| -> Make { Box::new(move || generate(&GenParams::new(n, 5 * n, seed)).unwrap()) };
    let convex = |n, seed| -> Make { Box::new(move || convex_field(n, 200.0, seed).unwrap()) };
    let scenes: Vec<(&str, Make)> = vec![
        ("polygons_10", polygons(10, 1)),
        ("polygons_50_easy", polygons(50, 1)),
        ("polygons_50_hard", polygons(50, 2)),
        ("polygons_200", polygons(200, 1)),
        ("polygons_1000", polygons(1000, 1)),
        ("mixed_200", mixed(200, 1)),
        ("mixed_1000", mixed(1000, 1)),
        ("convex_50_200m", convex(50, 1)),
        ("convex_200_200m", convex(200, 1)),
        ("convex_1000_200m", convex(1000, 1)),
        ("corridor_40", Box::new(|| corridor(40, 100.0).unwrap())),
        ("star_2000", Box::new(|| star(2000, 100.0).unwrap())),
        ("star_5000", Box::new(|| star(5000, 100.0).unwrap())),
    ];
    let only = std::env::var("PEER_SCENES").unwrap_or_default();
    scenes
        .into_iter()
        .filter(|(name, _)| only.is_empty() || only.split(',').any(|w| name.contains(w)))
        .map(|(name, make)| (name, make().validate().unwrap()))
        .collect()
}

fn v(x: DVec2) -> Vec2 {
    Vec2::new(x.x as f32, x.y as f32)
}

/// Half the thickness polyanya's stand-in for a segment gets: navigation meshes have no walls
/// of zero thickness.
const SEGMENT_HALF_WIDTH: f64 = 0.0005;

/// An obstacle's outline for polyanya: a polygon as it is, a segment as a thin rectangle.
fn outline(o: &Obstacle) -> Vec<Vec2> {
    match o {
        Obstacle::Polygon(p) => p.vertices().iter().map(|&x| v(x)).collect(),
        Obstacle::Segment(s) => {
            let [a, b] = *s.ends();
            let n = (b - a).normalize().perp() * SEGMENT_HALF_WIDTH;
            [a + n, b + n, b - n, a - n].into_iter().map(v).collect()
        }
    }
}

/// Polyanya's mesh of a scene, built as its documentation recommends: a constrained Delaunay
/// triangulation of the workspace with the obstacles as holes, merged into convex polygons,
/// then baked.
fn mesh(w: &World) -> Mesh {
    let (lo, hi) = (w.workspace().min(), w.workspace().max());
    let mut t = Triangulation::from_outer_edges(&[
        v(lo),
        v(DVec2::new(hi.x, lo.y)),
        v(hi),
        v(DVec2::new(lo.x, hi.y)),
    ]);
    t.add_obstacles(w.obstacles().iter().map(outline));
    let mut m = t.as_navmesh();
    m.merge_polygons();
    m.bake();
    m
}

/// What `build` returns, and the bytes it holds: the heap bytes still allocated once it
/// returned, plus its own size.
fn held<T>(build: impl FnOnce() -> T) -> (T, usize) {
    let before = HEAP.allocated();
    let t = build();
    let heap = HEAP.allocated().saturating_sub(before);
    (t, heap + std::mem::size_of::<T>())
}

/// The facts line of one scene (see the module docs).
fn facts(name: &str, p: &Problem) -> String {
    let (ws, obstacles) = (*p.world.workspace(), p.world.obstacles().to_vec());
    let vertices: usize = obstacles.iter().map(|o| o.vertices().len()).sum();
    let (world, world_bytes) = held(|| World::new(ws, obstacles.clone()));
    let (prepared, prepared_bytes) = held(|| Visgraph::prepare(&world));
    let (m, mesh_bytes) = held(|| mesh(&world));
    let ours = prepared.query(p.start, p.goal).expect("a path exists");
    assert_eq!(Ok(&ours), Visgraph.plan(&world, p.start, p.goal).as_ref());
    let theirs = m
        .path(v(p.start), v(p.goal))
        .expect("polyanya finds a path");
    format!(
        "facts\t{name}\t{}\t{vertices}\t{}\t{}\t{prepared_bytes}\t{world_bytes}\t{mesh_bytes}\t{:.4}\t{:.4}",
        obstacles.len(),
        prepared.node_count(),
        prepared
            .edge_count()
            .map_or("-".to_string(), |e| e.to_string()),
        path_length(&ours.path),
        theirs.length,
    )
}

fn bench_peer(c: &mut Criterion, scenes: &[(&'static str, Problem)]) {
    let mut group = c.benchmark_group("peer");
    group.warm_up_time(Duration::from_secs(1));
    for (name, p) in scenes {
        let (ws, obstacles) = (*p.world.workspace(), p.world.obstacles().to_vec());
        // Criterion's fewest samples where one sample takes a second or more (the large scenes'
        // preparation, polyanya on the stars), so that a run stays within about 15 minutes.
        let slow = name.contains("1000") || name.contains("star");
        group.sample_size(if slow { 10 } else { 100 });
        group.bench_function(BenchmarkId::new("ours_build_query", name), |b| {
            b.iter(|| {
                let w = World::new(ws, obstacles.clone());
                Visgraph.plan(&w, black_box(p.start), p.goal).unwrap()
            })
        });
        group.sample_size(10);
        group.bench_function(BenchmarkId::new("ours_prepare", name), |b| {
            b.iter(|| Visgraph::prepare(black_box(&p.world)))
        });
        group.sample_size(if slow { 10 } else { 100 });
        let prepared = Visgraph::prepare(&p.world);
        group.bench_function(BenchmarkId::new("ours_query", name), |b| {
            b.iter(|| prepared.query(black_box(p.start), p.goal).unwrap())
        });
        group.bench_function(BenchmarkId::new("polyanya_build_query", name), |b| {
            b.iter(|| {
                mesh(&p.world)
                    .path(black_box(v(p.start)), v(p.goal))
                    .unwrap()
            })
        });
        let m = mesh(&p.world);
        group.bench_function(BenchmarkId::new("polyanya_query", name), |b| {
            b.iter(|| m.path(black_box(v(p.start)), v(p.goal)).unwrap())
        });
    }
    group.finish();
}

/// Runs one routine `times` times on every scene (`PEER_PROFILE`, see the module docs).
fn profile(spec: &str, scenes: &[(&'static str, Problem)]) {
    let (routine, times) = spec.split_once(':').unwrap_or((spec, "1"));
    let times: usize = times.parse().expect("PEER_PROFILE=routine:count");
    for (_, p) in scenes {
        let (ws, obstacles) = (*p.world.workspace(), p.world.obstacles().to_vec());
        let prepared = Visgraph::prepare(&p.world);
        let m = mesh(&p.world);
        for _ in 0..times {
            match routine {
                "ours_query" => drop(black_box(prepared.query(p.start, p.goal))),
                "ours_prepare" => drop(black_box(Visgraph::prepare(&p.world))),
                "ours_build_query" => {
                    let w = World::new(ws, obstacles.clone());
                    drop(black_box(Visgraph.plan(&w, p.start, p.goal)));
                }
                "polyanya_query" => drop(black_box(m.path(v(p.start), v(p.goal)))),
                "polyanya_build_query" => {
                    drop(black_box(mesh(&p.world).path(v(p.start), v(p.goal))))
                }
                _ => panic!("PEER_PROFILE: unknown routine {routine}"),
            }
        }
    }
}

/// The one-minute load average (Linux), for the record of a run.
fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "unknown".into())
}

fn main() {
    println!("load\t{}", load());
    let scenes = scenes();
    if let Ok(spec) = std::env::var("PEER_PROFILE") {
        return profile(&spec, &scenes);
    }
    for (name, p) in &scenes {
        println!("{}", facts(name, p));
    }
    if std::env::var_os("PEER_FACTS_ONLY").is_some() {
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    bench_peer(&mut c, &scenes);
    c.final_summary();
    println!("load\t{}", load());
}
