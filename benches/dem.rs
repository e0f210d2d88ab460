//! Criterion benchmarks of the DEM: the settling benchmark (10 000 and 50 000 particles)
//! from the initial lattice and from a settled bed (contact-dominated force loop).
//! Run with `cargo bench --bench dem`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::time::Duration;

fn settle(c: &mut Criterion) {
    let mut group = c.benchmark_group("dem_settle");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    for (nx, nz) in [(20usize, 25usize), (50, 20)] {
        let n = nx * nx * nz;
        for (label, presettle) in [("falling", 0usize), ("settled", 6000)] {
            if presettle > 0 && n > 20_000 {
                continue; // settling 50 000 particles first takes longer than the bench itself
            }
            let mut sys = dem::settle::build(nx, nz, 0.0021, 1).unwrap();
            for _ in 0..presettle {
                sys.step().unwrap();
            }
            let steps = 20;
            group.throughput(Throughput::Elements((n * steps) as u64));
            group.bench_with_input(BenchmarkId::new(label, n), &n, |b, _| {
                b.iter(|| {
                    for _ in 0..steps {
                        sys.step().unwrap();
                    }
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, settle);
criterion_main!(benches);
