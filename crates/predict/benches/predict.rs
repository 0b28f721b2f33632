//! Fit plus one prediction, per coordinate, at the history lengths PPIDE uses.
//! `cargo bench -p ppide-predict --bench predict`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ppide_predict::{PredictorKind, Settings};
use std::hint::black_box;

fn bench_predict(c: &mut Criterion) {
    let mut group = c.benchmark_group("predict");
    for len in [5usize, 12, 24] {
        let history: Vec<f64> = (0..len)
            .map(|t| (0.3 * t as f64).sin() * 10.0 + 0.2 * t as f64)
            .collect();
        for kind in [
            PredictorKind::Ar,
            PredictorKind::Rbf,
            PredictorKind::Bp,
            PredictorKind::Cv,
        ] {
            group.bench_with_input(BenchmarkId::new(kind.name(), len), &history, |b, h| {
                b.iter(|| {
                    kind.build(&Settings::default())
                        .predict(black_box(h), 1)
                        .unwrap()
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_predict);
criterion_main!(benches);
