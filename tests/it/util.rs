//! What the test modules share: the built binary, a seeded generator, and the comparisons a
//! fast form is checked against its slow twin with.

use assert_cmd::Command;
use holodesign::cgh::Hologram;
use num_complex::Complex64;

/// The built `holodesign` binary, ready for arguments.
pub fn holodesign() -> Command {
    Command::cargo_bin("holodesign").expect("the holodesign binary is built")
}

/// Run `cmd`, which must refuse its input (exit status 2): its standard error.
pub fn refusal(cmd: &mut Command) -> String {
    let run = cmd.output().expect("the command runs");
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    stderr
}

/// The small plane-wave design the command tests run on: 160×120 px of 8 um, 2×2 hogels,
/// 5 px/deg (a validation of the occluders in seconds: 16 expected-intensity classes).
pub const SMALL_DESIGN: [&str; 8] = [
    "--pitch-um",
    "8",
    "--resolution",
    "160x120",
    "--hogels",
    "2x2",
    "--angular-sampling-ppd",
    "5",
];

/// SplitMix64: seeded, repeatable uniform numbers in [0, 1).
pub struct Rng(pub u64);

impl Rng {
    /// The next number in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// |a − b| / |b| (b = 0 counts as the smallest positive number).
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The RMS of a − b over the RMS of b.
pub fn rel_rms(a: &[Complex64], b: &[Complex64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).norm_sqr()).sum();
    let den: f64 = b.iter().map(|y| y.norm_sqr()).sum();
    (num / den).sqrt()
}

/// The largest |a − b| over the peak of |b|: the error of a fast form against its twin, as a
/// fraction of the field's peak.
pub fn max_rel_peak(a: &[Complex64], b: &[Complex64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let peak = b.iter().map(|v| v.norm()).fold(0.0, f64::max);
    assert!(peak > 0.0, "the twin is zero everywhere");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max)
        / peak
}

/// [`max_rel_peak`] of two holograms over the same pixels.
pub fn max_relative_difference(a: &Hologram, b: &Hologram) -> f64 {
    assert_eq!(
        (a.x0, a.y0, a.width, a.height),
        (b.x0, b.y0, b.width, b.height)
    );
    max_rel_peak(&a.field, &b.field)
}
