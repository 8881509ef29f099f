//! Holographic stereograms from the rendered light field: each hogel's field is the inverse
//! FFT of its elemental image, every angular sample a plane wave across the hogel (the classic
//! stereogram), or the same with each sample's phase and direction compensated for its depth
//! (the phase-added / compensated stereograms), so that points away from the hogel plane focus.
//! The light field is the stereogram's own ([`crate::lightfield::CameraLayout::Stereogram`]):
//! one camera at each hogel's centre on the SLM, its frustum the hogel's band of spatial
//! frequencies centred on its chief ray.
//!
//! **Direction to spatial frequency.** Light leaving the hogel centre c along the unit vector
//! d (toward the eye) is, across the hogel, the plane wave exp(i2π·f·x) with f = d_xy/λ (the
//! direction cosines over λ: sin θ/λ). Under a plane wave the hologram is the object wave, so
//! its frequency is g = d_xy/λ, and the SLM's band |g| ≤ 1/(2Δp) is the diffraction cone about
//! −z. Under a wave converging to F = (0, 0, d_F) the hologram is the object wave times eq.
//! 19's conjugate reference R* = (d_F/r_F)·exp(ik·r_F), whose local frequency at c is
//! c_xy/(λ·r_F) = −d_chief,xy/λ, d_chief = (F − c)/|F − c| the hogel's chief ray toward the
//! focus. So g = (d_xy − d_chief,xy)/λ: the band is centred on the chief ray, and the hogel's
//! field is H(x) = Σ_s a_s·exp(i(φ_s + 2π·g_s·(x − c))) · exp(i2π·d_chief,xy·(x − c)/λ)·R*(x),
//! the last two factors one slowly varying carrier whose linear phase cancels at c (1 under a
//! plane wave).
//!
//! **The frequency grid.** A hogel of P pixels (per axis) has N ≥ P bins across its band,
//! g_m = (m + ½ − N/2)/(NΔp), m = 0..N, symmetric about the chief ray and covering the band
//! [−1/(2Δp), 1/(2Δp)) exactly; N is the larger of the hogel's pixels and the elemental image's
//! (whose pixel centres sit on the bins at the layout's wavelength), times
//! [`COMPENSATED_OVERSAMPLING`] for the compensated stereogram, whose exact directions are
//! continuous. A sample takes the **nearest bin** (no interpolation); one outside the band is
//! dropped (the stereogram's angle test: a square band, where the per-pair kernels test a
//! circular cone). Evaluating Σ_m C_m·exp(i2π·g_m·(x_n − c)) on the hogel's P pixels is an
//! N-point inverse FFT with a phase before (per bin) and after (per pixel), the first P outputs
//! kept: exact, whatever N.
//!
//! **A sample.** The amplitude is a/r, a the sample's amplitude as the per-pair kernels use it
//! ([`crate::lightfield::radiometry::Amplitude`]: eq. 1's a/r at the hogel) and r its distance
//! from the hogel centre, so that it puts the same power into its hogel as there. Its phase
//! φ is the phase model's for its surface point, as the per-pair kernels draw it.
//! - [`Compensation::Plain`]: the direction of the sample's pixel centre (the view's ray), the
//!   phase φ: a flat wavefront whatever the depth, so a point away from the hogel plane is the
//!   incoherent sum of hogel-wide beams (blur ≈ w_h + λz/w_h).
//! - [`Compensation::Depth`]: the exact direction from the hogel centre to the surface point q
//!   (d = (c − q)/|c − q|, on the oversampled grid), and the phase φ + k·|c − q| that the
//!   point's spherical wave has at c. Neighbouring hogels that see one point with one phase then
//!   add coherently and the point focuses through the whole footprint; the residual within a
//!   hogel is the dropped curvature, k·(w_h/2)²/(2z) at its edge. The camera sits at the hogel
//!   centre, so a sample's position needs no correction: it is the point the centre sees.
//!
//! The direct-sum twins ([`stereogram_direct`]) evaluate the same sum pixel by pixel, with the
//! same bins and phases; `tests/it/stereogram.rs` checks the FFT against them.

use std::sync::Arc;

use nalgebra::{Point3, Vector3};
use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::{Fft, FftPlanner};
use serde::Serialize;

use super::{Hologram, KernelOptions, PhaseModel, SlmGrid, Walk};
use crate::lightfield::LightField;
use crate::scene::channel_for;

/// How a stereogram's samples stand for their depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Compensation {
    /// The classic stereogram: the pixel's direction and the sample's own phase.
    #[default]
    Plain,
    /// The compensated stereogram: the exact direction to the surface point and the phase its
    /// spherical wave has at the hogel centre (label setting `compensated`).
    #[serde(rename = "compensated")]
    Depth,
}

/// Bins of the compensated stereogram's grid per bin of the plain one: the nearest bin's
/// direction error tilts a sample's wavefront across its hogel by at most
/// π·P/(2·N) rad at the hogel's edge (P pixels, N bins), π/8 with 4.
pub const COMPENSATED_OVERSAMPLING: u32 = 4;

/// One hogel's frame: where its centre is, its chief ray, and its frequency grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HogelFrame {
    /// The hogel's centre on the SLM, world frame.
    pub centre: Point3<f64>,
    /// Direction cosines (x, y) of the chief ray from the centre toward the eye: (0, 0) under
    /// a plane wave, toward F under a converging wave.
    pub chief: (f64, f64),
    /// Wavelength, metres.
    pub wavelength_m: f64,
    /// Pixel pitch, metres.
    pub pitch_m: f64,
    /// Bins along x and y.
    pub bins: (u32, u32),
    /// OLAS's depth scaling (`olas/depth-scaled`): each sample's amplitude times
    /// w/√(λr), w this window's width (m) and r the sample's distance; `None`: as rendered.
    pub depth_scale_m: Option<f64>,
}

impl HogelFrame {
    /// The frame of the hogel whose top-left pixel is (i0, j0), `hogel_px` pixels across.
    pub fn new(
        grid: &SlmGrid,
        (i0, j0): (u32, u32),
        hogel_px: (u32, u32),
        bins: (u32, u32),
        wavelength_m: f64,
    ) -> HogelFrame {
        let first = grid.pixel_center(i0, j0);
        let p = grid.pitch_m;
        let centre = Point3::new(
            first.x + (hogel_px.0 as f64 - 1.0) / 2.0 * p,
            first.y - (hogel_px.1 as f64 - 1.0) / 2.0 * p,
            0.0,
        );
        let chief = match grid.focal_length_m {
            None => (0.0, 0.0),
            Some(f) => {
                let d = (Point3::new(0.0, 0.0, f) - centre).normalize();
                (d.x, d.y)
            }
        };
        HogelFrame {
            centre,
            chief,
            wavelength_m,
            pitch_m: p,
            bins,
            depth_scale_m: None,
        }
    }

    /// The hologram's spatial frequency (x, y), cycles per metre, of light leaving the hogel
    /// along the unit vector `emitted` (toward the eye): (d_xy − d_chief,xy)/λ.
    pub fn frequency(&self, emitted: &Vector3<f64>) -> (f64, f64) {
        (
            (emitted.x - self.chief.0) / self.wavelength_m,
            (emitted.y - self.chief.1) / self.wavelength_m,
        )
    }

    /// The frequency of bin `m` of `n`: (m + ½ − n/2)/(nΔp).
    pub fn bin_frequency(&self, m: u32, n: u32) -> f64 {
        (m as f64 + 0.5 - n as f64 / 2.0) / (n as f64 * self.pitch_m)
    }

    /// The nearest of `n` bins to frequency `g`, or `None` outside the band [−1/2Δp, 1/2Δp).
    pub fn nearest_bin(&self, g: f64, n: u32) -> Option<u32> {
        let m = (g * n as f64 * self.pitch_m + n as f64 / 2.0).floor();
        (m >= 0.0 && m < n as f64).then_some(m as u32)
    }

    /// The chief ray's plane wave e^{i2π·d_chief·(x − c)/λ} along each axis, over the `w`
    /// columns from `i0` and the `h` rows from `j0` (which may leave the SLM): the product
    /// of a column's and a row's factor is the wave at that pixel.
    pub fn chief_waves(
        &self,
        grid: &SlmGrid,
        (i0, j0): (i64, i64),
        (w, h): (u32, u32),
    ) -> (Vec<Complex64>, Vec<Complex64>) {
        let p = self.pitch_m;
        let turn = |d: f64, chief: f64| {
            Complex64::from_polar(1.0, std::f64::consts::TAU * chief * d / self.wavelength_m)
        };
        let xs = (0..w as i64)
            .map(|n| {
                let x = ((i0 + n) as f64 + 0.5 - grid.pixels.x as f64 / 2.0) * p;
                turn(x - self.centre.x, self.chief.0)
            })
            .collect();
        let ys = (0..h as i64)
            .map(|n| {
                let y = (grid.pixels.y as f64 / 2.0 - (j0 + n) as f64 - 0.5) * p;
                turn(y - self.centre.y, self.chief.1)
            })
            .collect();
        (xs, ys)
    }

    /// What multiplies the hogel's sum at pixel `p`: the chief ray's plane wave times eq. 19's
    /// conjugate reference (1 under a plane wave).
    pub fn carrier(&self, grid: &SlmGrid, p: &Point3<f64>) -> Complex64 {
        let (dx, dy) = (p.x - self.centre.x, p.y - self.centre.y);
        let chief =
            std::f64::consts::TAU * (self.chief.0 * dx + self.chief.1 * dy) / self.wavelength_m;
        Complex64::from_polar(1.0, chief) * grid.conjugate_reference(p, self.wavelength_m)
    }
}

/// One sample on its hogel's grid: its bins (x, y) and its complex amplitude a/r·e^{iφ}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    /// Bin along x and along y (y counted upward, as the frequency).
    pub bin: (u32, u32),
    /// Amplitude and phase.
    pub value: Complex64,
}

/// The bins per axis of a stereogram over `lf`: the larger of the hogel's pixels and the
/// elemental image's, times the oversampling of `compensation`.
pub fn bins(lf: &LightField, compensation: Compensation) -> (u32, u32) {
    let v = &lf.views;
    let over = match compensation {
        Compensation::Plain => 1,
        Compensation::Depth => COMPENSATED_OVERSAMPLING,
    };
    (
        v.hogel_px.x.max(v.elemental_px.x) * over,
        v.hogel_px.y.max(v.elemental_px.y) * over,
    )
}

/// The samples of view `n` of `lf` placed on `frame`'s grid (the band's outsiders dropped).
pub fn placed(
    lf: &LightField,
    n: usize,
    frame: &HogelFrame,
    phases: PhaseModel,
    compensation: Compensation,
) -> Vec<Placed> {
    let per = lf.view_px();
    let ew = lf.views.elemental_px.x;
    let view = &lf.views.views[n];
    let channel = channel_for(frame.wavelength_m);
    let k = std::f64::consts::TAU / frame.wavelength_m;
    (0..per)
        .filter_map(|px| {
            let s = n * per + px;
            if !lf.depth[s].is_finite() {
                return None;
            }
            let q = lf.position[s];
            let d = frame.centre - q;
            let r = d.norm();
            if r == 0.0 || !r.is_finite() {
                return None;
            }
            let phase = phases.phase(lf.triangle[s], &q);
            let (emitted, phase) = match compensation {
                Compensation::Plain => (-view.pixel_ray(px as u32 % ew, px as u32 / ew), phase),
                Compensation::Depth => (d / r, phase + k * r),
            };
            let (gx, gy) = frame.frequency(&emitted);
            let bin = (
                frame.nearest_bin(gx, frame.bins.0)?,
                frame.nearest_bin(gy, frame.bins.1)?,
            );
            let amplitude = lf.colour[s][channel] as f64 / r
                * frame
                    .depth_scale_m
                    .map_or(1.0, |w| w / (frame.wavelength_m * r).sqrt());
            Some(Placed {
                bin,
                value: Complex64::from_polar(amplitude, phase),
            })
        })
        .collect()
}

/// The geometry both kernels walk: the light field's hogels, their pixels and grid.
pub(crate) fn walk(lf: &LightField) -> Walk {
    Walk::new(
        lf,
        KernelOptions {
            window: false,
            ..KernelOptions::default()
        },
    )
}

fn frame_of(lf: &LightField, grid: &SlmGrid, n: usize, bins: (u32, u32), l: f64) -> HogelFrame {
    let v = &lf.views;
    let (hi, hj) = v.hogels[n];
    let (hw, hh) = (v.hogel_px.x, v.hogel_px.y);
    HogelFrame::new(grid, (hi * hw, hj * hh), (hw, hh), bins, l)
}

/// The stereogram of `lf` at one wavelength by FFT: each hogel's samples placed on its bins
/// and transformed (module doc), over the pixels of `lf`'s hogels.
pub fn stereogram(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    compensation: Compensation,
) -> Hologram {
    let walk = walk(lf);
    let (hw, hh) = (walk.hw, walk.hh);
    let (nx, ny) = bins(lf, compensation);
    let mut planner = FftPlanner::new();
    let fft_x = planner.plan_fft_inverse(nx as usize);
    let fft_y = planner.plan_fft_inverse(ny as usize);
    let axis_x = Axis::new(nx, hw);
    let axis_y = Axis::new(ny, hh);
    let blocks: Vec<Vec<Complex64>> = lf
        .views
        .hogels
        .par_iter()
        .enumerate()
        .map_init(
            || Scratch::new(&axis_x, &axis_y, [&fft_x, &fft_y]),
            |scratch, (n, &(hi, hj))| {
                let frame = frame_of(lf, grid, n, (nx, ny), wavelength_m);
                let samples = placed(lf, n, &frame, phases, compensation);
                let mut sums = transform(scratch, &samples, [&axis_x, &axis_y], [&fft_x, &fft_y]);
                let first = ((hi * hw) as i64, (hj * hh) as i64);
                let (wx, wy) = frame.chief_waves(grid, first, (hw, hh));
                for (row, y) in sums.chunks_exact_mut(hw as usize).zip(&wy) {
                    for (v, x) in row.iter_mut().zip(&wx) {
                        *v *= x * y;
                    }
                }
                sums
            },
        )
        .collect();
    let mut h = assemble(&walk, &lf.views.hogels, &blocks, wavelength_m);
    times_conjugate_reference(grid, &mut h);
    h
}

/// Multiply a hologram by eq. 19's conjugate reference, pixel by pixel (nothing under a plane
/// wave).
pub(crate) fn times_conjugate_reference(grid: &SlmGrid, h: &mut Hologram) {
    if grid.focal_length_m.is_none() {
        return;
    }
    let (x0, y0, l) = (h.x0, h.y0, h.wavelength_m);
    h.field
        .par_chunks_mut(h.width as usize)
        .enumerate()
        .for_each(|(j, row)| {
            for (i, v) in row.iter_mut().enumerate() {
                let p = grid.pixel_center(x0 + i as u32, y0 + j as u32);
                *v *= grid.conjugate_reference(&p, l);
            }
        });
}

/// One axis of a hogel's transform: N bins onto P pixels, Σ_r v_r·e^{i2π(r + ½ − N/2)(n − n_c)/N}
/// for n = 0..P, n_c = (P − 1)/2 the centre, as pre[r]·(inverse FFT)·post[n].
pub(crate) struct Axis {
    pub(crate) pixels: u32,
    pub(crate) pre: Vec<Complex64>,
    pub(crate) post: Vec<Complex64>,
}

impl Axis {
    pub(crate) fn new(bins: u32, pixels: u32) -> Axis {
        let n = bins as f64;
        let centre = (pixels as f64 - 1.0) / 2.0;
        let turn = |t: f64| Complex64::from_polar(1.0, std::f64::consts::TAU * t);
        Axis {
            pixels,
            pre: (0..bins)
                .map(|r| turn(-(r as f64 + 0.5 - n / 2.0) * centre / n))
                .collect(),
            post: (0..pixels)
                .map(|i| turn((0.5 - n / 2.0) * i as f64 / n))
                .collect(),
        }
    }
}

/// One worker's buffers: the bins, one column, and the FFTs' scratch.
pub(crate) struct Scratch {
    bins: Vec<Complex64>,
    column: Vec<Complex64>,
    fft: Vec<Complex64>,
}

impl Scratch {
    pub(crate) fn new(ax: &Axis, ay: &Axis, [fft_x, fft_y]: [&Arc<dyn Fft<f64>>; 2]) -> Scratch {
        let (nx, ny) = (ax.pre.len(), ay.pre.len());
        let len = fft_x
            .get_inplace_scratch_len()
            .max(fft_y.get_inplace_scratch_len());
        Scratch {
            bins: vec![Complex64::default(); nx * ny],
            column: vec![Complex64::default(); ny],
            fft: vec![Complex64::default(); len],
        }
    }
}

/// The hogel's sums Σ_s value_s·e^{i2π·g_s·(x − c)} on its pixels, row-major from the top: the
/// samples deposited on `buffer` (rows from the top, so a y bin m sits at row N_y − 1 − m, which
/// turns y − c_y, counted downward, into the x axis's form), rows then columns transformed.
pub(crate) fn transform(
    scratch: &mut Scratch,
    samples: &[Placed],
    [ax, ay]: [&Axis; 2],
    [fft_x, fft_y]: [&Arc<dyn Fft<f64>>; 2],
) -> Vec<Complex64> {
    let (nx, ny) = (ax.pre.len(), ay.pre.len());
    let Scratch {
        bins: buffer,
        column,
        fft,
    } = scratch;
    buffer.fill(Complex64::default());
    let mut live = vec![false; ny];
    for s in samples {
        let (rx, ry) = (s.bin.0 as usize, ny - 1 - s.bin.1 as usize);
        buffer[ry * nx + rx] += s.value * ax.pre[rx] * ay.pre[ry];
        live[ry] = true;
    }
    for (row, _) in buffer.chunks_exact_mut(nx).zip(&live).filter(|(_, l)| **l) {
        fft_x.process_with_scratch(row, fft);
    }
    let (pw, ph) = (ax.pixels as usize, ay.pixels as usize);
    let mut out = vec![Complex64::default(); pw * ph];
    for i in 0..pw {
        for (r, c) in column.iter_mut().enumerate() {
            *c = buffer[r * nx + i];
        }
        fft_y.process_with_scratch(column, fft);
        for j in 0..ph {
            out[j * pw + i] = column[j] * ax.post[i] * ay.post[j];
        }
    }
    out
}

fn assemble(
    walk: &Walk,
    hogels: &[(u32, u32)],
    blocks: &[Vec<Complex64>],
    wavelength_m: f64,
) -> Hologram {
    let hw = walk.hw as usize;
    let rows = blocks.iter().zip(hogels).flat_map(|(block, &h)| {
        block
            .chunks(hw)
            .enumerate()
            .map(move |(lj, r)| (h, lj as u32, r))
    });
    walk.assemble(rows, wavelength_m)
}

/// The direct-sum twin of [`stereogram`]: per hogel pixel x, the sum over the hogel's placed
/// samples of value·exp(i2π·g·(x − c)) at their bins' frequencies, times the carrier. Slow
/// (samples × pixels), obviously the module's formula.
pub fn stereogram_direct(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    compensation: Compensation,
) -> Hologram {
    let walk = walk(lf);
    let (hw, hh) = (walk.hw, walk.hh);
    let bins = bins(lf, compensation);
    let tau = std::f64::consts::TAU;
    let blocks: Vec<Vec<Complex64>> = lf
        .views
        .hogels
        .par_iter()
        .enumerate()
        .map(|(n, &(hi, hj))| {
            let frame = frame_of(lf, grid, n, bins, wavelength_m);
            let samples = placed(lf, n, &frame, phases, compensation);
            let mut block = Vec::with_capacity((hw * hh) as usize);
            for lj in 0..hh {
                for li in 0..hw {
                    let p = grid.pixel_center(hi * hw + li, hj * hh + lj);
                    let (dx, dy) = (p.x - frame.centre.x, p.y - frame.centre.y);
                    let sum: Complex64 = samples
                        .iter()
                        .map(|s| {
                            let gx = frame.bin_frequency(s.bin.0, bins.0);
                            let gy = frame.bin_frequency(s.bin.1, bins.1);
                            s.value * Complex64::from_polar(1.0, tau * (gx * dx + gy * dy))
                        })
                        .sum();
                    block.push(sum * frame.carrier(grid, &p));
                }
            }
            block
        })
        .collect();
    assemble(&walk, &lf.views.hogels, &blocks, wavelength_m)
}
