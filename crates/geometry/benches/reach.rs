//! reach(p, q) on fixed-seed scenes of 10 obstacles / 50 vertices and 50 / 250.
//! `cargo bench -p ppide-geometry --bench reach`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ppide_geometry::DVec2;
use ppide_scene::{GenParams, generate};
use std::hint::black_box;

/// SplitMix64: a fixed stream of query points without another dependency.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

fn bench_reach(c: &mut Criterion) {
    let mut group = c.benchmark_group("reach");
    for (n, v) in [(10, 50), (50, 250)] {
        let problem = generate(&GenParams::new(n, v, 1))
            .unwrap()
            .validate()
            .unwrap();
        let mut s = 7u64;
        let queries: Vec<(DVec2, DVec2)> = (0..1000)
            .map(|_| {
                let p = DVec2::new(splitmix(&mut s) * 100.0, splitmix(&mut s) * 100.0);
                let q = DVec2::new(splitmix(&mut s) * 100.0, splitmix(&mut s) * 100.0);
                (p, q)
            })
            .collect();
        group.throughput(Throughput::Elements(queries.len() as u64));
        group.bench_function(format!("{n}obs_{v}v_1000_random_segments"), |b| {
            b.iter(|| {
                queries
                    .iter()
                    .filter(|(p, q)| problem.world.reach(black_box(*p), black_box(*q)))
                    .count()
            })
        });
        // Vertex-to-vertex queries: the visibility graph's workload, full of touches.
        let verts: Vec<DVec2> = problem
            .world
            .obstacles()
            .iter()
            .flat_map(|o| o.vertices().to_vec())
            .collect();
        let pairs: Vec<(DVec2, DVec2)> = (0..1000)
            .map(|k| (verts[k % verts.len()], verts[(k * 7 + 3) % verts.len()]))
            .filter(|(a, b)| a != b)
            .collect();
        group.throughput(Throughput::Elements(pairs.len() as u64));
        group.bench_function(format!("{n}obs_{v}v_vertex_pairs"), |b| {
            b.iter(|| {
                pairs
                    .iter()
                    .filter(|(p, q)| problem.world.reach(black_box(*p), black_box(*q)))
                    .count()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_reach);
criterion_main!(benches);
