//! Encodings of a complex hologram for SLMs that cannot show it as it is (sec. 7.2, Fig. 18):
//! phase-only (the amplitude discarded), N-bit quantized phase, and double-phase (the complex
//! value as the mean of two unit phasors, interleaved on a checkerboard). Every encoding
//! returns the complex field the SLM then shows (unit amplitude for the phase-only ones), so
//! that it can be propagated and compared like any hologram.

use num_complex::Complex64;

use super::Hologram;

/// An encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// The complex field itself (amplitude and phase SLMs, as in the paper's prototype).
    Complex,
    /// exp(i·arg E): the amplitude discarded.
    PhaseOnly,
    /// The phase rounded to one of 2^bits levels over [0, 2π) (1 to 8 bits).
    Quantized {
        /// Bits per pixel.
        bits: u8,
    },
    /// Double-phase: E/max|E| = a·exp(iφ) = ½(exp(i(φ + acos a)) + exp(i(φ − acos a))); pixels
    /// with i + j even show the first phase, odd ones the second.
    DoublePhase,
}

/// Apply an encoding to a hologram given up: the complex encoding returns it as it is (no
/// copy of the field), the others as [`encode`].
pub fn encode_owned(h: Hologram, encoding: Encoding) -> Hologram {
    match encoding {
        Encoding::Complex => h,
        other => encode(&h, other),
    }
}

/// Apply an encoding.
pub fn encode(h: &Hologram, encoding: Encoding) -> Hologram {
    let unit = |z: &Complex64| Complex64::from_polar(1.0, z.arg());
    let field: Vec<Complex64> = match encoding {
        Encoding::Complex => h.field.clone(),
        Encoding::PhaseOnly => h.field.iter().map(unit).collect(),
        Encoding::Quantized { bits } => {
            let levels = (1u32 << bits.clamp(1, 16)) as f64;
            let step = std::f64::consts::TAU / levels;
            h.field
                .iter()
                .map(|z| {
                    let phase = z.arg().rem_euclid(std::f64::consts::TAU);
                    let level = (phase / step).round() % levels;
                    Complex64::from_polar(1.0, level * step)
                })
                .collect()
        }
        Encoding::DoublePhase => {
            let peak = h.field.iter().map(|z| z.norm()).fold(0.0, f64::max);
            let scale = if peak > 0.0 { 1.0 / peak } else { 0.0 };
            h.field
                .iter()
                .enumerate()
                .map(|(k, z)| {
                    let (i, j) = (k as u32 % h.width + h.x0, k as u32 / h.width + h.y0);
                    let a = (z.norm() * scale).min(1.0);
                    let spread = a.acos();
                    let phase = z.arg() + if (i + j) % 2 == 0 { spread } else { -spread };
                    Complex64::from_polar(1.0, phase)
                })
                .collect()
        }
    };
    Hologram { field, ..h.clone() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn smooth(width: u32, height: u32) -> Hologram {
        // A smooth field: a Gaussian amplitude and a slowly varying phase, features of tens of
        // pixels.
        let field = (0..width * height)
            .map(|k| {
                let (x, y) = (
                    (k % width) as f64 - width as f64 / 2.0,
                    (k / width) as f64 - height as f64 / 2.0,
                );
                let a = (-(x * x + y * y) / (2.0 * 12.0f64.powi(2))).exp();
                Complex64::from_polar(a, 0.02 * x * x / 10.0 + 0.15 * y)
            })
            .collect();
        Hologram {
            x0: 0,
            y0: 0,
            width,
            height,
            wavelength_m: 532e-9,
            field,
        }
    }

    /// Eight-bit quantization moves no phase by more than half a level, π/256.
    #[test]
    fn eight_bit_quantization_error_is_at_most_pi_over_256() {
        let h = smooth(64, 64);
        let q = encode(&h, Encoding::Quantized { bits: 8 });
        let worst = h
            .field
            .iter()
            .zip(&q.field)
            .map(|(a, b)| (b / a).arg().abs())
            .fold(0.0, f64::max);
        assert!(worst <= std::f64::consts::PI / 256.0 + 1e-12, "{worst}");
        assert!(
            worst > 0.9 * std::f64::consts::PI / 256.0,
            "the bound is reached, so the test can fail"
        );
        assert!(q.field.iter().all(|z| (z.norm() - 1.0).abs() < 1e-12));
    }

    /// Double-phase: the checkerboard, low-passed by a 2×2 box (which removes its
    /// Nyquist-frequency carrier), gives back the equally low-passed normalized field to within
    /// 2 % of its peak for a field whose features span tens of pixels. The residue is there
    /// because the two phasors of a cell encode neighbouring pixels' values: it is first order
    /// in the field's change across one pixel.
    #[test]
    fn double_phase_reproduces_the_field_after_a_low_pass() {
        let h = smooth(64, 64);
        let d = encode(&h, Encoding::DoublePhase);
        let peak = h.field.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let w = h.width as usize;
        let mut worst: f64 = 0.0;
        for j in 1..63usize {
            for i in 1..63usize {
                let box_mean = (d.field[j * w + i]
                    + d.field[j * w + i + 1]
                    + d.field[(j + 1) * w + i]
                    + d.field[(j + 1) * w + i + 1])
                    / 4.0;
                let target = (h.field[j * w + i]
                    + h.field[j * w + i + 1]
                    + h.field[(j + 1) * w + i]
                    + h.field[(j + 1) * w + i + 1])
                    / 4.0
                    / peak;
                worst = worst.max((box_mean - target).norm());
            }
        }
        assert!(worst < 0.02, "{worst}");
        assert!(
            worst > 1e-4,
            "the residue exists, so the tolerance is not vacuous: {worst}"
        );
        // And the encoding is not the field itself: each pixel has unit amplitude.
        assert!(d.field.iter().all(|z| (z.norm() - 1.0).abs() < 1e-12));
    }
}
