//! Hologram computation (sec. 5.3, eqs. 1, 17–19, Algorithm 1): the slow, obviously-right f64
//! kernels that the fast ones will be measured against.
//!
//! Conventions. The hologram is the complex field on the effective SLM's pixel grid, row-major
//! from the top row; pixel (i, j) of a W×H SLM has its centre at
//! x = (i + ½ − W/2)·Δp, y = (H/2 − j − ½)·Δp, z = 0 (the frame of `crate::display::layout`).
//! A scene point q with amplitude A and initial phase φ contributes eq. 1's
//! A/r·exp(i(2πr/λ + φ)) with r = |q − p| (eq. 17 is this distance written in the hogel
//! camera's frame). Under a converging wave the sum is multiplied by eq. 19's conjugate
//! reference (A_F/r_F)·exp(i·2π·r_F/λ), r_F the distance to the focus F = (0, 0, d_F), with
//! A_F = d_F so that it has unit amplitude on the axis. The cone test keeps a point when the
//! angle between q − p and the cone's central ray is at most asin(λ/2Δp): the central ray is
//! −z under a plane wave and the direction from F through p under a converging one.
//! (Which sign focuses where is pinned by the reconstruction tests of the propagation work.)

pub mod encode;
pub mod fast;
pub mod layer;
pub mod method;
pub mod npy;
pub mod npz;
pub mod olas;
pub mod reference;
mod simd;
pub mod slm;
pub mod stereogram;
pub mod workload;

pub use method::{Kernel, Method};

use nalgebra::{Point3, Vector3};
use num_complex::Complex64;
use rayon::prelude::*;

use crate::display::design::Grid;
use crate::display::{Design, optics};
use crate::lightfield::{HogelRect, LightField};
use crate::scene::channel_for;

/// The effective SLM's pixel grid and illumination, as the kernels need them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlmGrid {
    /// Pixel pitch, metres.
    pub pitch_m: f64,
    /// Resolution.
    pub pixels: Grid,
    /// d_F of the converging wave, or `None` for a plane wave.
    pub focal_length_m: Option<f64>,
}

impl SlmGrid {
    /// The grid of a design's effective SLM.
    pub fn of(design: &Design) -> SlmGrid {
        let eff = design.effective_slm();
        SlmGrid {
            pitch_m: eff.pitch_m,
            pixels: eff.pixels,
            focal_length_m: eff.focal_length_m,
        }
    }

    /// Centre of pixel (i, j), world frame.
    pub fn pixel_center(&self, i: u32, j: u32) -> Point3<f64> {
        let p = self.pitch_m;
        Point3::new(
            (i as f64 + 0.5 - self.pixels.x as f64 / 2.0) * p,
            (self.pixels.y as f64 / 2.0 - j as f64 - 0.5) * p,
            0.0,
        )
    }

    /// The central ray of pixel `p`'s diffraction cone, back-traced into the scene (unit).
    pub fn central_ray(&self, p: &Point3<f64>) -> Vector3<f64> {
        match self.focal_length_m {
            None => -Vector3::z(),
            Some(f) => (p - Point3::new(0.0, 0.0, f)).normalize(),
        }
    }

    /// Eq. 19's conjugate reference wave at `p` (1 under a plane wave), its phase by
    /// [`sin_cos_quarters`] (the library's sine and cosine to a few roundings of k·r_F,
    /// `validate::exact`'s test; three times cheaper, and it is evaluated once per pixel of
    /// every FFT method's frame).
    pub fn conjugate_reference(&self, p: &Point3<f64>, wavelength_m: f64) -> Complex64 {
        match self.focal_length_m {
            None => Complex64::new(1.0, 0.0),
            Some(f) => {
                let r = (Point3::new(0.0, 0.0, f) - p).norm();
                let (sin, cos) = sin_cos_quarters(4.0 * r / wavelength_m);
                Complex64::new(cos, sin) * (f / r)
            }
        }
    }
}

/// A complex hologram over a rectangle of SLM pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Hologram {
    /// First column of the rectangle on the SLM.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Wavelength, metres.
    pub wavelength_m: f64,
    /// The field, row-major from the rectangle's top row.
    pub field: Vec<Complex64>,
}

impl Hologram {
    /// A hologram over the pixel rectangle `rect`.
    pub fn over(rect: HogelRect, wavelength_m: f64, field: Vec<Complex64>) -> Hologram {
        Hologram {
            x0: rect.x0,
            y0: rect.y0,
            width: rect.width,
            height: rect.height,
            wavelength_m,
            field,
        }
    }
}

/// How scene points get their initial phase φ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PhaseModel {
    /// All zero.
    Zero,
    /// Uniform in [0, 2π) from a hash of the seed, the primitive and the surface point's
    /// position on a 1 um grid: the same surface point gets the same phase whichever view saw
    /// it (up to the grid), and runs repeat exactly.
    Random {
        /// Seed.
        seed: u64,
    },
    /// One random phase per surface cell, shared by every view and hogel whose ray hits the
    /// cell: the cells are a lattice anchored to the world in (x/d, y/d, ln d), d the depth
    /// from the SLM plane, of `cell_rad` along each (a box of d·cell_rad on a side at depth d,
    /// the angle it subtends from the SLM's centre). With `cell_rad` half the light field's
    /// sample angle (the pipeline's, [`crate::pipeline::SURFACE_CELLS_PER_SAMPLE`]), one
    /// view's samples never share a cell, and the samples of different hogels that land on one
    /// patch carry its phase: the patch radiates coherently through all of them. The primitive is not part of the hash (a cell spanning two triangles of a
    /// finely tessellated mesh has one phase).
    Surface {
        /// Seed.
        seed: u64,
        /// The cell's angle from the SLM's centre, radians.
        cell_rad: f64,
    },
    /// A smooth random phase: a sum of four plane waves over the surface position, with
    /// seeded directions and offsets and periods of 2 to 4 mm, so that neighbouring surface
    /// points have nearly the same phase (little speckle, energy kept near the geometric
    /// image). Like `Random`, it depends on the surface point only.
    Smooth {
        /// Seed.
        seed: u64,
    },
}

impl PhaseModel {
    /// The model's name on the command line and in files: `zero`, `random`, `surface` or
    /// `smooth`.
    pub fn name(&self) -> &'static str {
        match self {
            PhaseModel::Zero => "zero",
            PhaseModel::Random { .. } => "random",
            PhaseModel::Surface { .. } => "surface",
            PhaseModel::Smooth { .. } => "smooth",
        }
    }

    /// Its name as a method's phase setting (`phase:NAME`): `sample` for the independent
    /// random phases, else [`PhaseModel::name`].
    pub fn setting_name(&self) -> &'static str {
        match self {
            PhaseModel::Random { .. } => "sample",
            other => other.name(),
        }
    }

    /// Its seed (0 for the zero phase).
    pub fn seed(&self) -> u64 {
        match *self {
            PhaseModel::Zero => 0,
            PhaseModel::Random { seed }
            | PhaseModel::Surface { seed, .. }
            | PhaseModel::Smooth { seed } => seed,
        }
    }

    /// The same model with another seed (a new draw of its phases).
    pub fn with_seed(self, seed: u64) -> PhaseModel {
        match self {
            PhaseModel::Zero => PhaseModel::Zero,
            PhaseModel::Random { .. } => PhaseModel::Random { seed },
            PhaseModel::Surface { cell_rad, .. } => PhaseModel::Surface { seed, cell_rad },
            PhaseModel::Smooth { .. } => PhaseModel::Smooth { seed },
        }
    }

    /// Whether the expected intensity over draws differs from one draw's image: the random
    /// models (independent or per surface cell); the zero and smooth phases are scored on
    /// their image (the smooth one has almost no speckle to average).
    pub fn averages(&self) -> bool {
        matches!(self, PhaseModel::Random { .. } | PhaseModel::Surface { .. })
    }

    /// The surface cell of a point at `q` ([`PhaseModel::Surface`]): its indices along x/d,
    /// y/d and ln d, d the depth from the SLM plane (at least 0.1 mm).
    pub fn surface_cell(cell_rad: f64, q: &Point3<f64>) -> [i64; 3] {
        let d = q.z.abs().max(1e-4);
        let index = |v: f64| (v / cell_rad).floor() as i64;
        [index(q.x / d), index(q.y / d), index(d.ln())]
    }

    /// The phase of a point of primitive `id` at `q`.
    pub fn phase(&self, id: u32, q: &Point3<f64>) -> f64 {
        match *self {
            PhaseModel::Zero => 0.0,
            PhaseModel::Random { seed } => {
                // Round to the nearest micrometre (half away from zero), without the library
                // call `f64::round` becomes on the baseline instruction set.
                let cell = |v: f64| {
                    let t = v * 1e6;
                    (t + 0.5f64.copysign(t)) as i64 as u64
                };
                let mut h = seed ^ 0x9e37_79b9_7f4a_7c15;
                for v in [id as u64, cell(q.x), cell(q.y), cell(q.z)] {
                    h = splitmix(h ^ v);
                }
                (h >> 11) as f64 / (1u64 << 53) as f64 * std::f64::consts::TAU
            }
            PhaseModel::Surface { seed, cell_rad } => {
                let mut h = seed ^ 0x2545_f491_4f6c_dd1d;
                for v in Self::surface_cell(cell_rad, q) {
                    h = splitmix(h ^ v as u64);
                }
                (h >> 11) as f64 / (1u64 << 53) as f64 * std::f64::consts::TAU
            }
            PhaseModel::Smooth { seed } => {
                let tau = std::f64::consts::TAU;
                let mut h = seed ^ 0x51_7cc1_b727_220a;
                let mut uniform = || {
                    h = splitmix(h);
                    (h >> 11) as f64 / (1u64 << 53) as f64
                };
                (0..4)
                    .map(|_| {
                        // A direction on the sphere, a period of 2–4 mm and an offset.
                        let (cz, az) = (2.0 * uniform() - 1.0, tau * uniform());
                        let sz = (1.0 - cz * cz).sqrt();
                        let k = tau / (2e-3 + 2e-3 * uniform());
                        let phase = tau * uniform();
                        let along = sz * az.cos() * q.x + sz * az.sin() * q.y + cz * q.z;
                        std::f64::consts::FRAC_PI_2 * (k * along + phase).sin()
                    })
                    .sum::<f64>()
                    .rem_euclid(tau)
            }
        }
    }
}

/// SplitMix64's output for the state before `z`'s step: the state advanced by the golden
/// gamma and mixed.
pub(crate) fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A scene point for the direct sum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Emitter {
    /// Position, world frame, metres.
    pub position: Point3<f64>,
    /// Amplitude A.
    pub amplitude: f64,
    /// Initial phase φ, radians.
    pub phase: f64,
}

/// Options of the light-field kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KernelOptions {
    /// Sum only each pixel's sliding window (eqs. 11, 15; Algorithm 1 line 4); off: the whole
    /// elemental image.
    pub window: bool,
    /// Apply the diffraction-angle test (Algorithm 1 line 10).
    pub angle_test: bool,
    /// Exact or Fresnel distance.
    pub distance: Distance,
    /// f64, f32 (phase from a small difference to the hogel's centre pixel) or naive f32.
    pub precision: Precision,
}

impl Default for KernelOptions {
    /// The paper's kernel: sliding window, angle test, exact distance, f64.
    fn default() -> Self {
        KernelOptions {
            window: true,
            angle_test: true,
            distance: Distance::Exact,
            precision: Precision::F64,
        }
    }
}

/// cos of the maximum deflection half-angle.
fn cos_max(wavelength_m: f64, pitch_m: f64) -> f64 {
    optics::max_deflection_half_angle(wavelength_m, pitch_m).cos()
}

/// Eq. 1's term of one point at pixel `p`, if it passes the cone test.
#[inline]
fn term(
    p: &Point3<f64>,
    q: &Point3<f64>,
    amplitude: f64,
    phase: f64,
    k: f64,
    cone: Option<(Vector3<f64>, f64)>,
) -> Complex64 {
    let d = q - p;
    let r = d.norm();
    if let Some((axis, cos_max)) = cone
        && d.dot(&axis) < cos_max * r
    {
        return Complex64::new(0.0, 0.0);
    }
    Complex64::from_polar(amplitude / r, k * r + phase)
}

/// The naive twin: eq. 19 summed directly over every emitter for every pixel of `rect` (in SLM
/// pixels), optionally with the cone test.
pub fn direct(
    emitters: &[Emitter],
    grid: &SlmGrid,
    rect: HogelRect,
    wavelength_m: f64,
    angle_test: bool,
) -> Hologram {
    let k = std::f64::consts::TAU / wavelength_m;
    let c = cos_max(wavelength_m, grid.pitch_m);
    let mut field = Vec::with_capacity((rect.width * rect.height) as usize);
    for j in rect.y0..rect.y0 + rect.height {
        for i in rect.x0..rect.x0 + rect.width {
            let p = grid.pixel_center(i, j);
            let cone = angle_test.then(|| (grid.central_ray(&p), c));
            let sum: Complex64 = emitters
                .iter()
                .map(|e| term(&p, &e.position, e.amplitude, e.phase, k, cone))
                .sum();
            field.push(sum * grid.conjugate_reference(&p, wavelength_m));
        }
    }
    Hologram::over(rect, wavelength_m, field)
}

/// The geometry Algorithm 1 walks, shared by the slow and the fast kernel so that both slide
/// the same windows over the same pixels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Walk {
    /// Pixels per hogel.
    pub hw: u32,
    pub hh: u32,
    /// Elemental image size.
    pub ew: u32,
    pub eh: u32,
    /// Window size (the whole image without the window).
    pub ww: u32,
    pub wh: u32,
    /// The SLM pixels the light field's hogels cover.
    pub rect: HogelRect,
}

impl Walk {
    pub(crate) fn new(lf: &LightField, options: KernelOptions) -> Walk {
        let v = &lf.views;
        let (hw, hh) = (v.hogel_px.x, v.hogel_px.y);
        let (ew, eh) = (v.elemental_px.x, v.elemental_px.y);
        let (ww, wh) = if options.window {
            (v.window_px.x.min(ew), v.window_px.y.min(eh))
        } else {
            (ew, eh)
        };
        let rect = HogelRect {
            x0: v.rect.x0 * hw,
            y0: v.rect.y0 * hh,
            width: v.rect.width * hw,
            height: v.rect.height * hh,
        };
        Walk {
            hw,
            hh,
            ew,
            eh,
            ww,
            wh,
            rect,
        }
    }

    /// Algorithm 1, line 4: the window's first column and row for the pixel at (li, lj) in its
    /// hogel; the window slides across the elemental image as the pixel crosses the hogel.
    pub(crate) fn window_start(&self, li: u32, lj: u32) -> (u32, u32) {
        let sx = (li as u64 * (self.ew - self.ww) as u64 / self.hw as u64) as u32;
        let sy = (lj as u64 * (self.eh - self.wh) as u64 / self.hh as u64) as u32;
        (sx, sy)
    }

    /// The hologram from rows of pixels: (hogel column, hogel row, row in the hogel, values).
    pub(crate) fn assemble<'a>(
        &self,
        rows: impl Iterator<Item = ((u32, u32), u32, &'a [Complex64])>,
        wavelength_m: f64,
    ) -> Hologram {
        let (rect, hw, hh) = (self.rect, self.hw, self.hh);
        let mut field = vec![Complex64::new(0.0, 0.0); (rect.width * rect.height) as usize];
        for ((hi, hj), lj, values) in rows {
            let row = (hj * hh + lj - rect.y0) * rect.width + hi * hw - rect.x0;
            field[row as usize..(row + hw) as usize].copy_from_slice(values);
        }
        Hologram::over(rect, wavelength_m, field)
    }
}

/// The light-field kernel (Algorithm 1), scalar f64: each SLM pixel of each rendered hogel sums
/// the points of its hogel's elemental image inside its sliding window, with the cone test,
/// amplitude A/r from the colour channel of `wavelength_m`, and the phase model's φ. Works on
/// any camera layout: with one-pixel hogels and no window it is the reference kernel.
pub fn light_field(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    options: KernelOptions,
) -> Hologram {
    let v = &lf.views;
    let k = std::f64::consts::TAU / wavelength_m;
    let c = cos_max(wavelength_m, grid.pitch_m);
    let channel = channel_for(wavelength_m);
    let walk = Walk::new(lf, options);
    let Walk {
        hw, hh, ew, ww, wh, ..
    } = walk;
    let per = lf.view_px();
    // Hogels in parallel, each into its own block of the hologram.
    let blocks: Vec<Vec<Complex64>> = v
        .hogels
        .par_iter()
        .enumerate()
        .map(|(n, &(hi, hj))| {
            let mut block = Vec::with_capacity((hw * hh) as usize);
            let centre = grid.pixel_center(hi * hw + hw / 2, hj * hh + hh / 2);
            for lj in 0..hh {
                for li in 0..hw {
                    let (i, j) = (hi * hw + li, hj * hh + lj);
                    let p = grid.pixel_center(i, j);
                    let cone = options.angle_test.then(|| (grid.central_ray(&p), c));
                    // Algorithm 1, line 4: the window slides across the elemental image as the
                    // pixel moves across its hogel.
                    let (sx, sy) = walk.window_start(li, lj);
                    let mut sum = Complex64::new(0.0, 0.0);
                    for y in sy..sy + wh {
                        for x in sx..sx + ww {
                            let s = n * per + (y * ew + x) as usize;
                            if !lf.depth[s].is_finite() {
                                continue;
                            }
                            let q = &lf.position[s];
                            let amplitude = lf.colour[s][channel] as f64;
                            let phase = phases.phase(lf.triangle[s], q);
                            sum += match (options.distance, options.precision) {
                                (Distance::Exact, Precision::F64) => {
                                    term(&p, q, amplitude, phase, k, cone)
                                }
                                (distance, precision) => {
                                    if let Some((axis, c)) = cone
                                        && (q - p).dot(&axis) < c * (q - p).norm()
                                    {
                                        continue;
                                    }
                                    let e = Emitter {
                                        position: *q,
                                        amplitude,
                                        phase,
                                    };
                                    term_with(&p, &centre, &e, wavelength_m, distance, precision)
                                }
                            };
                        }
                    }
                    block.push(sum * grid.conjugate_reference(&p, wavelength_m));
                }
            }
            block
        })
        .collect();
    let rows = blocks.iter().zip(&v.hogels).flat_map(|(block, &h)| {
        block
            .chunks(hw as usize)
            .enumerate()
            .map(move |(lj, r)| (h, lj as u32, r))
    });
    walk.assemble(rows, wavelength_m)
}

/// How the distance r in eq. 1 is evaluated, and in what precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// f64 throughout, exact r (the default).
    F64,
    /// f32 arithmetic with the phase kept from losing precision: the distance r_c from the
    /// point to a reference pixel (the centre of the tile being computed) is taken once per
    /// point in f64 and reduced to turns in [0, 1); each pixel then adds, in f32, the small
    /// difference r − r_c = (ρ² − ρ_c²)/(r + r_c), whose factors are differences of nearby
    /// coordinates, so f32 keeps its relative precision on a quantity of a few turns.
    F32,
    /// f32 computed the naive way, 2π·r/λ in f32: at r = 100 mm and λ = 0.5 um the phase is
    /// about 1.3·10⁶ rad, where one f32 ulp is 0.125 rad, so the image is lost (NOTES.md).
    /// Kept to show that failure.
    F32Naive,
}

/// Eq. 1's distance: exact, or the Fresnel (paraxial) approximation
/// r ≈ |Δz| + ρ²/(2|Δz|), which drops the square root and fails off axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Distance {
    /// The exact Euclidean distance.
    Exact,
    /// The paraxial expansion.
    Fresnel,
}

/// One point's contribution at one pixel `p` with a chosen distance and precision, no cone
/// test. The slow model of every variant: the fast kernels are checked against it. In
/// [`Precision::F32`] the distance to `reference` (a pixel near `p`: its hogel's or its
/// rectangle's centre) is taken in f64 ([`term_f32`]); the other precisions ignore it.
pub fn term_with(
    p: &Point3<f64>,
    reference: &Point3<f64>,
    e: &Emitter,
    wavelength_m: f64,
    distance: Distance,
    precision: Precision,
) -> Complex64 {
    let tau = std::f64::consts::TAU;
    let Emitter {
        position: q,
        amplitude,
        phase,
    } = *e;
    let dz = (q.z - p.z).abs();
    match precision {
        Precision::F64 => {
            let rho2 = (q.x - p.x).powi(2) + (q.y - p.y).powi(2);
            let r = match distance {
                Distance::Exact => (rho2 + dz * dz).sqrt(),
                Distance::Fresnel => dz + rho2 / (2.0 * dz),
            };
            Complex64::from_polar(amplitude / r, tau * r / wavelength_m + phase)
        }
        Precision::F32 => term_f32(p, reference, e, wavelength_m, distance),
        Precision::F32Naive => {
            let (dx, dy, dzf) = ((q.x - p.x) as f32, (q.y - p.y) as f32, dz as f32);
            let rho2 = dx * dx + dy * dy;
            let r = match distance {
                Distance::Exact => (rho2 + dzf * dzf).sqrt(),
                Distance::Fresnel => dzf + rho2 / (2.0 * dzf),
            };
            let angle = std::f32::consts::TAU * r / wavelength_m as f32 + phase as f32;
            let a = amplitude as f32 / r;
            Complex64::new((a * angle.cos()) as f64, (a * angle.sin()) as f64)
        }
    }
}

/// The f32 term of [`Precision::F32`], with `reference` the pixel whose distance to `q` is
/// taken in f64.
pub fn term_f32(
    p: &Point3<f64>,
    reference: &Point3<f64>,
    e: &Emitter,
    wavelength_m: f64,
    distance: Distance,
) -> Complex64 {
    let Emitter {
        position: q,
        amplitude,
        phase,
    } = *e;
    // Once per point and reference, in f64: the reference distance in turns, reduced.
    let (cx, cy, dz) = (
        q.x - reference.x,
        q.y - reference.y,
        (q.z - reference.z).abs(),
    );
    let rho2_c = cx * cx + cy * cy;
    let r_c = match distance {
        Distance::Exact => (rho2_c + dz * dz).sqrt(),
        Distance::Fresnel => dz + rho2_c / (2.0 * dz),
    };
    let turns_c = (r_c / wavelength_m).fract() as f32;
    // Per pixel, in f32: small differences only.
    let (sx, sy) = ((reference.x - p.x) as f32, (reference.y - p.y) as f32); // p − reference, negated
    let (cxf, cyf, dzf, r_cf) = (cx as f32, cy as f32, dz as f32, r_c as f32);
    // ρ² − ρ_c² with dx = cx + sx: (2·cx + sx)·sx + (2·cy + sy)·sy.
    let d_rho2 = (2.0 * cxf + sx) * sx + (2.0 * cyf + sy) * sy;
    let (dr, r) = match distance {
        Distance::Exact => {
            let r = ((cxf + sx) * (cxf + sx) + (cyf + sy) * (cyf + sy) + dzf * dzf).sqrt();
            (d_rho2 / (r + r_cf), r)
        }
        Distance::Fresnel => (d_rho2 / (2.0 * dzf), r_cf + d_rho2 / (2.0 * dzf)),
    };
    let turns = turns_c + dr / wavelength_m as f32;
    let angle = (turns - turns.floor()) * std::f32::consts::TAU + phase as f32;
    let a = amplitude as f32 / r;
    Complex64::new((a * angle.cos()) as f64, (a * angle.sin()) as f64)
}

/// Eq. 19 summed directly with a chosen distance and precision (no cone test), over `rect`;
/// in f32 the reference pixel is the rectangle's centre.
pub fn direct_with(
    emitters: &[Emitter],
    grid: &SlmGrid,
    rect: HogelRect,
    wavelength_m: f64,
    distance: Distance,
    precision: Precision,
) -> Hologram {
    let mut field = Vec::with_capacity((rect.width * rect.height) as usize);
    let centre = grid.pixel_center(rect.x0 + rect.width / 2, rect.y0 + rect.height / 2);
    for j in rect.y0..rect.y0 + rect.height {
        for i in rect.x0..rect.x0 + rect.width {
            let p = grid.pixel_center(i, j);
            let sum: Complex64 = emitters
                .iter()
                .map(|e| term_with(&p, &centre, e, wavelength_m, distance, precision))
                .sum();
            field.push(sum * grid.conjugate_reference(&p, wavelength_m));
        }
    }
    Hologram::over(rect, wavelength_m, field)
}

/// (sin, cos) of `t` quarter turns (t·π/2 rad): t's nearest whole quarter n, the rest's
/// sine and cosine by their Taylor series to the 15th and 16th power on ±π/4, then turned by
/// n mod 4 quarters.
#[inline(always)]
pub(crate) fn sin_cos_quarters(t: f64) -> (f64, f64) {
    let n = (t + 0.5).floor();
    let y = (t - n) * std::f64::consts::FRAC_PI_2;
    let y2 = y * y;
    let s = y
        * (1.0
            + y2 * (-1.0 / 6.0
                + y2 * (1.0 / 120.0
                    + y2 * (-1.0 / 5040.0
                        + y2 * (1.0 / 362_880.0
                            + y2 * (-1.0 / 39_916_800.0
                                + y2 * (1.0 / 6_227_020_800.0
                                    + y2 * (-1.0 / 1_307_674_368_000.0))))))));
    let c = 1.0
        + y2 * (-0.5
            + y2 * (1.0 / 24.0
                + y2 * (-1.0 / 720.0
                    + y2 * (1.0 / 40_320.0
                        + y2 * (-1.0 / 3_628_800.0
                            + y2 * (1.0 / 479_001_600.0
                                + y2 * (-1.0 / 87_178_291_200.0
                                    + y2 * (1.0 / 20_922_789_888_000.0))))))));
    // n mod 4 as 2·b1 + b0: a quarter swaps sine and cosine, a half turn negates both.
    let m = n - 4.0 * (n * 0.25).floor();
    let b1 = if m >= 2.0 { 1.0 } else { 0.0 };
    let b0 = m - 2.0 * b1;
    let (s, c) = if b0 > 0.5 { (c, -s) } else { (s, c) };
    let sign = 1.0 - 2.0 * b1;
    (sign * s, sign * c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The smooth phase is smooth (its gradient is bounded by four waves of amplitude π/2 and
    /// period ≥ 2 mm: |∇φ| ≤ 4·(π/2)·2π/2 mm ≈ 2·10⁴ rad/m, so 1 um moves it by at most
    /// 0.02 rad, mod 2π), varies over millimetres, and depends on the point and seed only.
    #[test]
    fn the_smooth_phase_is_smooth_and_anchored_to_the_surface() {
        let model = PhaseModel::Smooth { seed: 3 };
        let tau = std::f64::consts::TAU;
        let wrap = |d: f64| (d + tau / 2.0).rem_euclid(tau) - tau / 2.0;
        let (mut spread_min, mut spread_max) = (f64::MAX, f64::MIN);
        for k in 0..200 {
            let q = Point3::new(k as f64 * 0.1e-3, 0.3e-3 * k as f64 % 1e-3, -0.05);
            let a = model.phase(k, &q);
            assert!((0.0..tau).contains(&a));
            let b = model.phase(k + 7, &(q + Vector3::new(1e-6, 0.0, 0.0)));
            assert!(wrap(a - b).abs() < 0.02, "{a} {b}");
            assert_eq!(a, PhaseModel::Smooth { seed: 3 }.phase(0, &q));
            spread_min = spread_min.min(a);
            spread_max = spread_max.max(a);
        }
        assert!(spread_max - spread_min > 1.0, "varies over 20 mm");
        let q = Point3::new(1e-3, 2e-3, -0.1);
        assert_ne!(
            model.phase(0, &q),
            PhaseModel::Smooth { seed: 4 }.phase(0, &q)
        );
    }

    /// The surface phase is one value per cell and independent between cells: along a line at
    /// 500 mm, points closer than a cell (0.29 mm at 1/30°) mostly share it, whatever the
    /// primitive, and points three or more cells apart are uncorrelated (|mean e^{iΔφ}| near 0,
    /// where the independent model's neighbours 10 um apart are already uncorrelated).
    #[test]
    fn the_surface_phase_is_shared_within_a_cell_and_independent_across() {
        let cell_rad = (1.0f64 / 30.0).to_radians();
        let surface = PhaseModel::Surface { seed: 5, cell_rad };
        let random = PhaseModel::Random { seed: 5 };
        let correlation = |model: &PhaseModel, step_m: f64| {
            let n = 40_000;
            let sum: Complex64 = (0..n)
                .map(|k| {
                    let q = Point3::new(k as f64 * 37e-6, 1e-3, -0.5);
                    let r = Point3::new(q.x + step_m, q.y, q.z);
                    Complex64::from_polar(1.0, model.phase(k, &q) - model.phase(k + 1, &r))
                })
                .sum();
            sum.norm() / n as f64
        };
        let cell_m = 0.5 * cell_rad;
        // A shift of a tenth of a cell stays in the cell nine times in ten.
        let near = correlation(&surface, 0.1 * cell_m);
        assert!((0.85..0.95).contains(&near), "{near}");
        // 40,000 pairs over about 5,000 distinct cells: an estimate of zero is about 0.014.
        for far in [3.0, 10.0] {
            let c = correlation(&surface, far * cell_m);
            assert!(c < 0.06, "{far} cells: {c}");
        }
        let c = correlation(&random, 10e-6);
        assert!(c < 0.06, "independent: {c}");
        // Anchored to the world: the same point gives the same phase with any primitive,
        // another seed another phase.
        let q = Point3::new(2e-3, -1e-3, -0.4);
        assert_eq!(surface.phase(0, &q), surface.phase(9, &q));
        assert_ne!(surface.phase(0, &q), surface.with_seed(6).phase(0, &q));
    }
}
