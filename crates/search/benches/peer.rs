//! The exact optimum against its peer, the `polyanya` crate (Polyanya: optimal any-angle search
//! on a navigation mesh, f32), on the same polygonal scenes: build + query (ours: the world's
//! index and the graph's nodes; polyanya: triangulation, merge and bake), and query only (ours:
//! [`Visgraph::prepare`] once, then [`Prepared::query`]).
//! `cargo bench -p ppide-search --bench peer`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use glam033::Vec2;
use polyanya::{Mesh, Triangulation};
use ppide_geometry::path_length;
use ppide_geometry::{DVec2, World};
use ppide_scene::{GenParams, Problem, generate_polygons, star};
use ppide_search::{Planner, Visgraph};
use std::hint::black_box;
use std::time::Duration;

/// The benchmark scenes: polygon-only scenes of 10 to 1000 obstacles (5 vertices each on
/// average; seed 2 at 50 obstacles needs a detour, seed 1 nearly none) and one 5000-vertex star.
pub fn scenes() -> Vec<(&'static str, Problem)> {
    let gen_p = |n, seed| {
        generate_polygons(&GenParams::new(n, 5 * n, seed))
            .unwrap()
            .validate()
            .unwrap()
    };
    vec![
        ("10obs", gen_p(10, 1)),
        ("50obs_easy", gen_p(50, 1)),
        ("50obs_hard", gen_p(50, 2)),
        ("200obs", gen_p(200, 1)),
        ("1000obs", gen_p(1000, 1)),
        ("star5000", star(5000, 100.0).unwrap().validate().unwrap()),
    ]
}

fn v(x: DVec2) -> Vec2 {
    Vec2::new(x.x as f32, x.y as f32)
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
    t.add_obstacles(
        w.obstacles()
            .iter()
            .map(|o| o.vertices().iter().map(|&x| v(x)).collect::<Vec<_>>()),
    );
    let mut m = t.as_navmesh();
    m.merge_polygons();
    m.bake();
    m
}

fn bench_peer(c: &mut Criterion) {
    let mut group = c.benchmark_group("peer");
    group.warm_up_time(Duration::from_secs(1));
    for (name, p) in scenes() {
        let (ws, obstacles) = (*p.world.workspace(), p.world.obstacles().to_vec());
        let ours = Visgraph.plan(&p.world, p.start, p.goal).unwrap();
        let m = mesh(&p.world);
        let theirs = m
            .path(v(p.start), v(p.goal))
            .expect("polyanya finds a path");
        eprintln!(
            "{name}: ours {:.4} m ({} legs), polyanya {:.4} m ({} legs)",
            path_length(&ours.path),
            ours.path.len() - 1,
            theirs.length,
            theirs.path.len()
        );
        group.bench_function(BenchmarkId::new("ours_build_query", name), |b| {
            b.iter(|| {
                let w = World::new(ws, obstacles.clone());
                Visgraph.plan(&w, black_box(p.start), p.goal).unwrap()
            })
        });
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
        group.bench_function(BenchmarkId::new("polyanya_query", name), |b| {
            b.iter(|| m.path(black_box(v(p.start)), v(p.goal)).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench_peer);
criterion_main!(benches);
