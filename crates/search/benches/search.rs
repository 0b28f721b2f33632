//! The paper's search and the exact optimum on fixed-seed scenes of 10 obstacles / 50
//! vertices and 50 / 250. `cargo bench -p ppide-search --bench search`

use criterion::{Criterion, criterion_group, criterion_main};
use ppide_scene::{GenParams, generate};
use ppide_search::{PaperSearch, Planner, Visgraph};
use std::hint::black_box;

fn bench_search(c: &mut Criterion) {
    let mut group = c.benchmark_group("search");
    for (n, v) in [(10, 50), (50, 250)] {
        let problem = generate(&GenParams::new(n, v, 1))
            .unwrap()
            .validate()
            .unwrap();
        let planners: [(&str, Box<dyn Planner>); 3] = [
            ("paper", Box::new(PaperSearch { smooth: false })),
            ("paper_smooth", Box::new(PaperSearch { smooth: true })),
            ("visgraph", Box::new(Visgraph)),
        ];
        for (name, planner) in &planners {
            group.bench_function(format!("{name}_{n}obs_{v}v"), |b| {
                b.iter(|| {
                    planner
                        .plan(
                            &problem.world,
                            black_box(problem.start),
                            black_box(problem.goal),
                        )
                        .unwrap()
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_search);
criterion_main!(benches);
