//! The layer-based kernel: the scene's visible surface, seen from one view, is sliced into N
//! depth planes; each plane's samples are deposited at their nearest SLM pixel with the point's
//! amplitude and initial phase, and the plane is propagated to the SLM by the band-limited
//! angular spectrum method (`crate::propagation`). The sum of the planes is the hologram.
//!
//! What it gives up, by design: depth is quantized to the planes (a point sits at its plane's
//! depth, not its own), occlusion is that of the one view (no parallax inside the pupil), and
//! the SLM grid's own Nyquist limit replaces the per-pixel diffraction-angle test.
//!
//! **Normalisation.** A pixel of value u and area p² radiates, in the Rayleigh–Sommerfeld
//! far zone, u·p²/(iλr)·e^{ikr}; a sample of amplitude A and phase φ is deposited as
//! u = iλ/p²·A·e^{iφ}, so that it matches the point-source term (A/r)·e^{i(kr + φ)} of eq. 1.
//!
//! **Converging illumination.** The hologram is the object wave times the conjugate reference
//! (eqs. 18–19), which paraxially is a diverging lens of focal length d_F. A point at depth z
//! and lateral offset x behind the SLM then gives, in the hologram, the wave of an image point
//! at z' = z·d_F/(z + d_F), x' = x·d_F/(z + d_F), of amplitude A·z'/z and extra phase
//! k·(z + d_F − z' + |x|²/(2(z + d_F))): the lens law. The layers hold these image points, so
//! the band-limited propagation on the SLM grid applies; the approximation is paraxial.

use num_complex::Complex64;
use rayon::prelude::*;

use super::{Hologram, PhaseModel, SlmGrid};
use crate::lightfield::{HogelRect, LightField};
use crate::propagation::{AngularSpectrum, Grid, Padding, Propagation, PropagationError};
use crate::scene::channel_for;

/// One surface sample in the hologram's frame (the image point under converging light).
#[derive(Debug, Clone, Copy)]
struct Sample {
    x: f64,
    y: f64,
    /// Depth behind the SLM (> 0).
    z: f64,
    /// Complex amplitude A·e^{iφ}, with the lens law's factors under converging light.
    u: Complex64,
}

/// The layer kernel over the whole SLM of `grid`: the visible samples of `lf` (any layout; a
/// single view, [`crate::lightfield::CameraLayout::SingleHogel`], is the method's own) sliced
/// into `layers` bins uniform in depth between the nearest and farthest sample; each bin's
/// plane sits at the mean depth of its samples.
pub fn layers(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    layers: usize,
) -> Result<Hologram, PropagationError> {
    let (nx, ny) = (grid.pixels.x as usize, grid.pixels.y as usize);
    let p = grid.pitch_m;
    let k = std::f64::consts::TAU / wavelength_m;
    let channel = channel_for(wavelength_m);
    let samples: Vec<Sample> = (0..lf.depth.len())
        .filter(|&s| lf.depth[s].is_finite())
        .map(|s| {
            let q = lf.position[s];
            let (x, y, z) = (q.x, q.y, -q.z);
            let a = lf.colour[s][channel] as f64;
            let phase = phases.phase(lf.triangle[s], &q);
            match grid.focal_length_m {
                None => Sample {
                    x,
                    y,
                    z,
                    u: Complex64::from_polar(a, phase),
                },
                Some(f) => {
                    let m = f / (z + f);
                    let z_image = z * m;
                    let extra = k * (z + f - z_image + (x * x + y * y) / (2.0 * (z + f)));
                    Sample {
                        x: x * m,
                        y: y * m,
                        z: z_image,
                        u: Complex64::from_polar(a * m, phase + extra),
                    }
                }
            }
        })
        .collect();
    let field_grid = Grid { nx, ny, pitch_m: p };
    let mut field = vec![Complex64::new(0.0, 0.0); nx * ny];
    let rect = HogelRect {
        x0: 0,
        y0: 0,
        width: grid.pixels.x,
        height: grid.pixels.y,
    };
    if samples.is_empty() {
        return Ok(Hologram::over(rect, wavelength_m, field));
    }
    let n = layers.max(1);
    let (near, far) = samples
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), s| (a.min(s.z), b.max(s.z)));
    let step = (far - near) / n as f64;
    let layer_of = |z: f64| {
        if step > 0.0 {
            (((z - near) / step) as usize).min(n - 1)
        } else {
            0
        }
    };
    let deposit = Complex64::new(0.0, wavelength_m / (p * p));
    // Each layer's plane: the nearest sample per pixel (the view's own occlusion within it).
    let planes: Vec<(f64, Vec<Complex64>)> = (0..n)
        .into_par_iter()
        .filter_map(|l| {
            let mut plane = vec![Complex64::new(0.0, 0.0); nx * ny];
            let mut nearest = vec![f64::INFINITY; nx * ny];
            let (mut depth_sum, mut count) = (0.0, 0usize);
            for s in samples.iter().filter(|s| layer_of(s.z) == l) {
                let i = (s.x / p + nx as f64 / 2.0).floor();
                let j = (ny as f64 / 2.0 - s.y / p).floor();
                if i < 0.0 || j < 0.0 || i >= nx as f64 || j >= ny as f64 {
                    continue;
                }
                let idx = j as usize * nx + i as usize;
                if s.z < nearest[idx] {
                    nearest[idx] = s.z;
                    plane[idx] = deposit * s.u;
                }
                depth_sum += s.z;
                count += 1;
            }
            // The plane sits at the mean depth of what it holds.
            (count > 0).then(|| (depth_sum / count as f64, plane))
        })
        .collect();
    for (depth, plane) in planes {
        let asm = AngularSpectrum::new(
            &Propagation {
                grid: field_grid,
                wavelength_m,
                distance_m: depth,
            },
            Padding::Double,
        )?;
        for (f, v) in field.iter_mut().zip(asm.propagate(&plane)?) {
            *f += v;
        }
    }
    // The object wave's hologram: under converging light the lens law above already holds
    // the conjugate reference, so nothing more is multiplied.
    Ok(Hologram::over(rect, wavelength_m, field))
}
