//! The reference kernel: the hologram a method's surface samples would give if every SLM pixel
//! summed exactly the samples it sees, in its own diffraction cone, at the exact distance, in
//! f64.
//!
//! A point-sampled surface is not a continuous one: seen through the eye, each sample set
//! leaves its own interference pattern between neighbouring samples, as fine as the eye's
//! resolution. Two kernels that sample the surface at different points therefore give images
//! that differ by a speckle-like pattern, whatever either gets right (on the bunny through a
//! prototype tile, 14–24 dB PSNR); a comparison of such images measures where the samples
//! fell, not the method. The reference therefore takes the method's own samples, and what it
//! changes is what the method approximates:
//! - **visibility per pixel**: a sample of the pixel's hogel counts at a pixel when the
//!   pixel's own view (`CameraLayout::PixelHogels`) sees it, not when the hogel's camera
//!   does and the sliding window holds it (eqs. 11, 15, 16);
//! - **what only the pixel sees**: surface the pixel's own view sees but the hogel's camera
//!   does not (hidden from it, or outside its frustum: the centre camera's clipping, eq. 10)
//!   is added from the pixel's own view, each sample weighted by D_pixel/D_hogel (its
//!   distances from the two cameras), which keeps the surface's brightness per area that of
//!   the hogel's sampling;
//! - **the cone**: every sample inside the pixel's maximum diffraction cone at its wavelength,
//!   the whole elemental image considered (no window);
//! - **exact distance and f64**.
//!
//! A sample is visible from a view when its distance from the view's camera is at most the
//! farthest surface among the 3×3 view pixels around its projection (an empty pixel counting
//! as infinitely far), with a relative margin of [`DEPTH_MARGIN`]: a sample on a silhouette
//! counts as seen, one behind an occluder does not.

use nalgebra::{Point3, Vector4};
use num_complex::Complex64;
use rayon::prelude::*;

use super::{PhaseModel, SlmGrid, cos_max, term};
use crate::lightfield::{LightField, View};
use crate::scene::channel_for;

/// Relative depth margin of the visibility test: a sample at most this fraction farther than
/// the surface a view sees there is that surface.
pub const DEPTH_MARGIN: f64 = 1e-3;

/// The view pixel (column, row) `q` projects to, or `None` outside the frustum.
fn project(view: &View, q: &Point3<f64>) -> Option<(u32, u32)> {
    let rel = q - view.camera;
    let clip = view.projection * Vector4::new(rel.x, rel.y, rel.z, 1.0);
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.xyz() / clip.w;
    if !(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0) {
        return None;
    }
    let i = (((ndc.x + 1.0) * 0.5 * view.width as f64) as u32).min(view.width - 1);
    let j = (((1.0 - ndc.y) * 0.5 * view.height as f64) as u32).min(view.height - 1);
    Some((i, j))
}

/// The nearest and farthest surface (distance from the camera) among the 3×3 pixels of view
/// `n` of `lf` around `q`'s projection, an empty pixel counting as infinitely far; `None`
/// outside the view's frustum.
fn surfaces_around(lf: &LightField, n: usize, q: &Point3<f64>) -> Option<(f64, f64)> {
    let view = &lf.views.views[n];
    let (i, j) = project(view, q)?;
    let per = lf.view_px();
    let (w, h) = (view.width as i64, view.height as i64);
    let (mut nearest, mut farthest) = (f64::INFINITY, 0.0f64);
    for dj in -1..=1 {
        for di in -1..=1 {
            let (x, y) = (i as i64 + di, j as i64 + dj);
            if x < 0 || y < 0 || x >= w || y >= h {
                continue;
            }
            let s = n * per + (y * w + x) as usize;
            let d = if lf.depth[s].is_finite() {
                (lf.position[s] - view.camera).norm()
            } else {
                f64::INFINITY
            };
            nearest = nearest.min(d);
            farthest = farthest.max(d);
        }
    }
    Some((nearest, farthest))
}

/// Whether view `n` of `lf` sees `q`: inside its frustum and not behind every surface around
/// its projection.
fn visible(lf: &LightField, n: usize, q: &Point3<f64>) -> bool {
    let camera = lf.views.views[n].camera;
    surfaces_around(lf, n, q)
        .is_some_and(|(_, farthest)| (q - camera).norm() <= farthest * (1.0 + DEPTH_MARGIN))
}

/// Whether view `n` of `lf` holds samples of `q`'s surface: a surface around its projection
/// at `q`'s distance (between the nearest and the farthest there, within the margin). An
/// empty view there, or only nearer surfaces (`q` hidden) or farther ones (`q` missed), do
/// not.
fn represented(lf: &LightField, n: usize, q: &Point3<f64>) -> bool {
    let camera = lf.views.views[n].camera;
    let d = (q - camera).norm();
    surfaces_around(lf, n, q).is_some_and(|(nearest, farthest)| {
        nearest.is_finite()
            && d >= nearest * (1.0 - DEPTH_MARGIN)
            && d <= farthest.min(f64::MAX) * (1.0 + DEPTH_MARGIN)
    })
}

/// One sample a reference pixel sums: which light field and pixel, and its amplitude weight.
#[derive(Debug, Clone, Copy)]
struct Pick {
    /// From the pixel's own view (else from its hogel's elemental image).
    own: bool,
    /// Light-field pixel index.
    s: usize,
    /// Amplitude weight.
    weight: f32,
}

/// The reference holograms of `pixels` (a `CameraLayout::PixelHogels` light field: one view
/// per SLM pixel) for the surface samples of `samples` (a method's light field, whose hogels
/// hold every pixel of `pixels`), at each of `wavelengths_m`: one field per wavelength, in the
/// order of `pixels`' views, and the point-pixel pairs summed (over all wavelengths). `None`
/// when a pixel lies outside `samples`' hogels.
pub fn reference(
    samples: &LightField,
    pixels: &LightField,
    grid: &SlmGrid,
    wavelengths_m: &[f64],
    phases: PhaseModel,
) -> Option<(Vec<Vec<Complex64>>, u64)> {
    let sv = &samples.views;
    let (hw, hh) = (sv.hogel_px.x, sv.hogel_px.y);
    let (px0, py0) = (sv.rect.x0 * hw, sv.rect.y0 * hh);
    let (pw, ph) = (sv.rect.width * hw, sv.rect.height * hh);
    if pixels
        .views
        .hogels
        .iter()
        .any(|&(i, j)| i < px0 || j < py0 || i >= px0 + pw || j >= py0 + ph)
    {
        return None;
    }
    let widest = wavelengths_m.iter().cloned().fold(0.0, f64::max);
    let c_widest = cos_max(widest, grid.pitch_m);
    let (s_per, p_per) = (samples.view_px(), pixels.view_px());
    let cones: Vec<(f64, f64, usize)> = wavelengths_m
        .iter()
        .map(|&l| {
            (
                std::f64::consts::TAU / l,
                cos_max(l, grid.pitch_m),
                channel_for(l),
            )
        })
        .collect();
    let fields: Vec<(Vec<Complex64>, usize)> = pixels
        .views
        .hogels
        .par_iter()
        .enumerate()
        .map(|(m, &(i, j))| {
            let p = grid.pixel_center(i, j);
            let axis = grid.central_ray(&p);
            let in_cone = |q: &Point3<f64>, c: f64| {
                let d = q - p;
                d.dot(&axis) >= c * d.norm()
            };
            let n = ((j / hh - sv.rect.y0) * sv.rect.width + (i / hw - sv.rect.x0)) as usize;
            let hogel_camera = sv.views[n].camera;
            let own_camera = pixels.views.views[m].camera;
            let mut picks = Vec::new();
            for s in n * s_per..(n + 1) * s_per {
                let q = &samples.position[s];
                if samples.depth[s].is_finite() && in_cone(q, c_widest) && visible(pixels, m, q) {
                    picks.push(Pick {
                        own: false,
                        s,
                        weight: 1.0,
                    });
                }
            }
            for s in m * p_per..(m + 1) * p_per {
                let q = &pixels.position[s];
                if pixels.depth[s].is_finite()
                    && in_cone(q, c_widest)
                    && !represented(samples, n, q)
                {
                    picks.push(Pick {
                        own: true,
                        s,
                        weight: ((q - own_camera).norm() / (q - hogel_camera).norm()) as f32,
                    });
                }
            }
            let values = cones
                .iter()
                .zip(wavelengths_m)
                .map(|(&(k, c, channel), &l)| {
                    let sum: Complex64 = picks
                        .iter()
                        .map(|pick| {
                            let lf = if pick.own { pixels } else { samples };
                            let q = &lf.position[pick.s];
                            let amplitude = (lf.colour[pick.s][channel] * pick.weight) as f64;
                            let phase = phases.phase(lf.triangle[pick.s], q);
                            term(&p, q, amplitude, phase, k, Some((axis, c)))
                        })
                        .sum();
                    sum * grid.conjugate_reference(&p, l)
                })
                .collect::<Vec<_>>();
            (values, picks.len())
        })
        .collect();
    let pairs = fields.iter().map(|f| f.1 as u64).sum::<u64>() * wavelengths_m.len() as u64;
    // Per pixel → per wavelength.
    Some((
        (0..wavelengths_m.len())
            .map(|w| fields.iter().map(|f| f.0[w]).collect())
            .collect(),
        pairs,
    ))
}
