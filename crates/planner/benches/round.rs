//! Per-round compute of the dynamic loop at 10 and 50 obstacles: planning (PPIDE's search and
//! grid A* on the same world) and prediction (every obstacle, AR and BP, after 10 rounds).
//! `cargo bench -p ppide-planner --bench round`

use criterion::{Criterion, criterion_group, criterion_main};
use ppide_astar::GridAstar;
use ppide_planner::{Forecast, Forecaster};
use ppide_predict::{PredictorKind, Settings};
use ppide_scene::{GenParams, generate};
use ppide_search::{PaperSearch, Planner};
use std::hint::black_box;

fn bench_round(c: &mut Criterion) {
    let mut group = c.benchmark_group("round");
    for (n, v) in [(10, 50), (50, 250)] {
        let p = generate(&GenParams::new(n, v, 1).moving(1.5))
            .unwrap()
            .validate_dynamic()
            .unwrap();
        let world = p.world_at(1.0);
        group.bench_function(format!("plan_ppide_{n}obs"), |b| {
            b.iter(|| {
                PaperSearch::default()
                    .plan(&world, black_box(p.start), p.goal)
                    .unwrap()
            })
        });
        group.bench_function(format!("plan_astar_{n}obs"), |b| {
            b.iter(|| {
                GridAstar::default()
                    .plan(&world, black_box(p.start), p.goal)
                    .unwrap()
            })
        });
        for kind in [PredictorKind::Ar, PredictorKind::Bp] {
            let mut f = Forecaster::new(Forecast::Predictor(kind, Settings::default()), n);
            for k in 0..10 {
                let poses: Vec<_> = p.obstacles.iter().map(|o| o.pose(k as f64)).collect();
                f.sense(&poses);
            }
            let present = vec![true; n];
            group.bench_function(format!("predict_{}_{n}obs", kind.name()), |b| {
                b.iter(|| f.predict(None, black_box(&present), 10.0, 1.0, 2))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_round);
criterion_main!(benches);
