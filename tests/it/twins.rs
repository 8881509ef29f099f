//! The twin checkers of `util` can fail: a fast form perturbed beyond the tolerance is caught,
//! one perturbed within it passes, and so are the outputs that cannot be judged (a NaN, a
//! slow form that is zero everywhere, outputs of different lengths), for each sample type.

use crate::util::{Rng, check_twin, check_twin_rms};
use num_complex::{Complex32, Complex64};

/// A seeded complex field of 200 samples with amplitudes in [0.5, 1).
fn field(seed: u64) -> Vec<Complex64> {
    let mut rng = Rng(seed);
    (0..200)
        .map(|_| Complex64::from_polar(0.5 + 0.5 * rng.next(), std::f64::consts::TAU * rng.next()))
        .collect()
}

/// The field with sample `at` moved by `by` times the field's peak.
fn perturbed(seed: u64, at: usize, by: f64) -> Vec<Complex64> {
    let mut f = field(seed);
    let peak = f.iter().map(|z| z.norm()).fold(0.0, f64::max);
    f[at] += Complex64::new(0.0, by * peak);
    f
}

#[test]
fn check_twin_passes_within_its_tolerance_and_returns_the_worst_error() {
    let worst = check_twin(
        |&s| perturbed(s, 17, 0.5e-6),
        |&s| field(s),
        [1u64, 2, 3],
        1e-6,
    );
    assert!((worst - 0.5e-6).abs() < 1e-12, "{worst}");
    assert_eq!(check_twin(|&s| field(s), |&s| field(s), [4u64], 0.0), 0.0);
}

#[test]
#[should_panic(expected = "1 of 200 samples over")]
fn check_twin_fails_beyond_its_tolerance() {
    check_twin(
        |&s| perturbed(s, 17, 2e-6),
        |&s| field(s),
        [1u64, 2, 3],
        1e-6,
    );
}

#[test]
#[should_panic(expected = "3: 1 of 200 samples over")]
fn check_twin_names_the_failing_case() {
    check_twin(
        |&s| perturbed(s, 5, if s == 3 { 2e-6 } else { 0.0 }),
        |&s| field(s),
        [1u64, 2, 3],
        1e-6,
    );
}

#[test]
#[should_panic(expected = "samples over")]
fn check_twin_counts_a_nan_as_over() {
    check_twin(
        |&s| {
            let mut f = field(s);
            f[0] = Complex64::new(f64::NAN, 0.0);
            f
        },
        |&s| field(s),
        [1u64],
        1.0,
    );
}

#[test]
#[should_panic(expected = "zero everywhere")]
fn check_twin_refuses_a_slow_form_that_is_zero_everywhere() {
    check_twin(|_| vec![0.0f64; 4], |_| vec![0.0f64; 4], [()], 1.0);
}

#[test]
#[should_panic(expected = "the fast form gives 3 samples, the slow one 4")]
fn check_twin_refuses_outputs_of_different_lengths() {
    check_twin(|_| vec![1.0f32; 3], |_| vec![1.0f32; 4], [()], 1.0);
}

/// The other sample types: f64 and f32 scalars, complex f32, against a peak of 4.
#[test]
fn check_twin_measures_every_sample_type() {
    let slow = [1.0, -4.0, 2.0];
    let worst = check_twin(|_| vec![1.0, -4.0, 2.002], |_| slow.to_vec(), ["f64"], 1e-3);
    assert!((worst - 5e-4).abs() < 1e-12, "{worst}");
    let worst = check_twin(
        |_| vec![1.0f32, -4.002, 2.0],
        |_| slow.map(|v| v as f32).to_vec(),
        ["f32"],
        1e-3,
    );
    assert!((worst - 5e-4).abs() < 1e-6, "{worst}");
    let worst = check_twin(
        |_| vec![Complex32::new(0.0, 4.0), Complex32::new(0.003, 0.004)],
        |_| vec![Complex32::new(0.0, 4.0), Complex32::new(0.0, 0.0)],
        ["complex f32"],
        2e-3,
    );
    assert!((worst - 1.25e-3).abs() < 1e-9, "{worst}");
}

/// One sample of 200 moved by the field's peak: a relative RMS of about
/// 1/sqrt(200·mean|u|²) ≈ 0.09.
#[test]
fn check_twin_rms_passes_within_its_tolerance() {
    let worst = check_twin_rms(|&s| perturbed(s, 9, 1.0), |&s| field(s), [1u64], 0.2);
    assert!(worst > 0.05 && worst < 0.2, "{worst}");
}

#[test]
#[should_panic(expected = "1: relative RMS")]
fn check_twin_rms_fails_beyond_its_tolerance() {
    check_twin_rms(|&s| perturbed(s, 9, 1.0), |&s| field(s), [1u64], 0.05);
}
