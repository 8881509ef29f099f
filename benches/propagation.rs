//! Band-limited angular spectrum propagation, grouped by size, in pixels per second: 256×256
//! with and without padding, and the NumPy peer's case (`shared/peers/numpy_asm.py --n 2048`:
//! 2048×2048, no padding, 8 um, 532 nm, 50 mm; the plan is built outside the timing). Also the
//! row FFTs of a 2048×2048 array alone, the floor a 2-D FFT pass cannot go below.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use holodesign::propagation::{AngularSpectrum, Grid, Padding, Propagation};
use num_complex::Complex64;
use rayon::prelude::*;

fn field(n: usize) -> Vec<Complex64> {
    (0..n * n)
        .map(|k| Complex64::from_polar(((k * 7919) % 1000) as f64 / 1000.0, k as f64 * 0.618))
        .collect()
}

fn setup(n: usize) -> Propagation {
    Propagation {
        grid: Grid {
            nx: n,
            ny: n,
            pitch_m: 8e-6,
        },
        wavelength_m: 532e-9,
        distance_m: 50e-3,
    }
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("propagation");
    for (n, padding) in [
        (256, Padding::None),
        (256, Padding::Double),
        (2048, Padding::None),
    ] {
        if n >= 1024 {
            group.sample_size(10);
        }
        group.throughput(Throughput::Elements((n * n) as u64));
        let plan = AngularSpectrum::new(&setup(n), padding).expect("a valid setup");
        let mut scratch = plan.scratch();
        let mut u = field(n);
        group.bench_function(BenchmarkId::new(format!("asm {padding:?}"), n), |b| {
            b.iter(|| plan.propagate_with_scratch(&mut u, &mut scratch))
        });
    }
    // The floor: 2048 row FFTs of length 2048, in place, rows in parallel.
    let n = 2048;
    let fft = rustfft::FftPlanner::<f64>::new().plan_fft_forward(n);
    let mut u = field(n);
    let len = fft.get_inplace_scratch_len();
    group.bench_function(BenchmarkId::new("row ffts only", n), |b| {
        b.iter(|| {
            u.par_chunks_mut(n * 64).for_each_init(
                || vec![Complex64::default(); len],
                |s, rows| fft.process_with_scratch(rows, s),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
