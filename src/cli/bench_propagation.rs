//! `holodesign bench propagation`: one 2048×2048 band-limited angular spectrum propagation
//! (no padding, 8 um, 532 nm, 50 mm) timed as the NumPy peer `shared/peers/numpy_asm.py
//! --n 2048` times it: the transfer function built once outside the timing, fft2 → ×H →
//! ifft2 of a random complex field, best of several runs. The peer runs in the same
//! invocation, after the Rust timings, and the ratio is of the two best times.

use std::time::Instant;

use holodesign::propagation::{self, AngularSpectrum, Grid, Padding, Propagation};
use num_complex::Complex64;
use serde::Serialize;

use super::Outcome;
use super::bench::{numpy_peer, one_thread_pool, sorted_seconds};

const N: usize = 2048;
const PITCH_UM: f64 = 8.0;
const WAVELENGTH_NM: f64 = 532.0;
const DISTANCE_MM: f64 = 50.0;

#[derive(Debug, Serialize)]
struct Report {
    what: &'static str,
    method: String,
    n: usize,
    pitch_um: f64,
    wavelength_nm: f64,
    distance_mm: f64,
    padding: &'static str,
    /// The CPU features RustFFT can use here.
    simd: &'static str,
    threads: usize,
    repeats: usize,
    /// Best time on all threads (s).
    seconds: f64,
    median_seconds: f64,
    /// Best time on one thread (s).
    single_thread_seconds: f64,
    /// Building the transfer function and the FFT plans, outside the timing (s).
    plan_seconds: f64,
    /// The NumPy peer's best time in this run (s), when python3 with NumPy is installed.
    numpy_peer_seconds: Option<f64>,
    numpy_peer: Option<String>,
    /// numpy_peer_seconds / seconds.
    ratio: Option<f64>,
}

/// Best and median of `repeats` timed runs of `f`, after one untimed run.
fn timings(repeats: usize, mut f: impl FnMut()) -> (f64, f64) {
    f();
    let times = sorted_seconds(repeats, f);
    (times[0], times[times.len() / 2])
}

fn simd() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx") && is_x86_feature_detected!("fma") {
            return "avx+fma";
        }
        if is_x86_feature_detected!("sse4.1") {
            return "sse4.1";
        }
    }
    "scalar"
}

pub fn run(repeats: usize, json: bool) -> anyhow::Result<Outcome> {
    let setup = Propagation {
        grid: Grid {
            nx: N,
            ny: N,
            pitch_m: PITCH_UM * 1e-6,
        },
        wavelength_m: WAVELENGTH_NM * 1e-9,
        distance_m: DISTANCE_MM * 1e-3,
    };
    let method = propagation::choose_method(&setup)?;
    // The peer's field: uniform amplitude in [0, 1), uniform phase (SplitMix64 here).
    let mut state = 0u64;
    let mut uniform = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut field: Vec<Complex64> = (0..N * N)
        .map(|_| Complex64::from_polar(uniform(), std::f64::consts::TAU * uniform()))
        .collect();
    let t = Instant::now();
    let plan = AngularSpectrum::new(&setup, Padding::None)?;
    let plan_seconds = t.elapsed().as_secs_f64();
    let mut scratch = plan.scratch();
    let (seconds, median_seconds) = timings(repeats, || {
        plan.propagate_with_scratch(&mut field, &mut scratch)
            .expect("the field fits the plan");
    });
    let one = one_thread_pool()?;
    let mut single = plan.scratch_single_thread();
    let (single_thread_seconds, _) = timings(repeats.min(3), || {
        one.install(|| plan.propagate_with_scratch(&mut field, &mut single))
            .expect("the field fits the plan");
    });
    // The peer's printed line and its `seconds=`.
    let peer = numpy_peer("numpy_asm.py", &["--n", &N.to_string()], "seconds=");
    let report = Report {
        what: "propagation",
        method: method.to_string(),
        n: N,
        pitch_um: PITCH_UM,
        wavelength_nm: WAVELENGTH_NM,
        distance_mm: DISTANCE_MM,
        padding: "none",
        simd: simd(),
        threads: rayon::current_num_threads(),
        repeats: repeats.max(1),
        seconds,
        median_seconds,
        single_thread_seconds,
        plan_seconds,
        numpy_peer_seconds: peer.as_ref().map(|p| p.1),
        numpy_peer: peer.as_ref().map(|p| p.0.clone()),
        ratio: peer.as_ref().map(|p| p.1 / seconds),
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(Outcome::Success);
    }
    println!(
        "holodesign bench propagation: {N}x{N}, {PITCH_UM} um, {WAVELENGTH_NM} nm, {DISTANCE_MM} mm, no padding ({}; RustFFT on {})",
        report.method, report.simd
    );
    println!(
        "  {:<34} {:>2} threads  best {:.4} s  median {:.4} s  (of {})",
        "fft2 -> xH -> ifft2 (f64)", report.threads, seconds, median_seconds, report.repeats
    );
    println!(
        "  {:<34} {:>2} thread   best {:.4} s",
        "the same", 1, single_thread_seconds
    );
    println!(
        "  {:<34}            {:.4} s (outside the timing)",
        "plans and transfer function", plan_seconds
    );
    match (&report.numpy_peer, report.ratio) {
        (Some(line), Some(ratio)) => {
            println!("  NumPy peer (same run): {line}; Rust is x{ratio:.2} faster")
        }
        _ => println!("  NumPy peer: not run (python3 with numpy not found; `pip install numpy`)"),
    }
    Ok(Outcome::Success)
}
