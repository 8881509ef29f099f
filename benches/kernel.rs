//! Hologram kernels on the NumPy peer's workload (`shared/peers/numpy_pointsum.py`: a
//! 16×16-pixel tile, 160×160 points in each pixel's cone), in point-pixel pairs per second:
//! the fast f32 kernel on the CPU's widest SIMD and on the baseline, and the slow f64 twin.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use holodesign::cgh::{self, KernelOptions, PhaseModel, fast, workload};

fn bench(c: &mut Criterion) {
    let (lf, grid) = workload::peer(0).expect("the peer workload builds");
    let options = KernelOptions {
        window: false,
        ..KernelOptions::default()
    };
    let phases = PhaseModel::Random { seed: 1 };
    let mut group = c.benchmark_group("kernel");
    group.throughput(Throughput::Elements(16 * 16 * 160 * 160));
    let simd = fast::simd();
    group.bench_function(format!("fast f32 {simd:?}"), |b| {
        b.iter(|| fast::light_field_fast(&lf, &grid, 515e-9, phases, options, simd))
    });
    group.bench_function("fast f32 Baseline", |b| {
        b.iter(|| fast::light_field_fast(&lf, &grid, 515e-9, phases, options, fast::Simd::Baseline))
    });
    group.sample_size(10);
    group.bench_function("slow f64", |b| {
        b.iter(|| cgh::light_field(&lf, &grid, 515e-9, phases, options))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
