//! The fast light-field kernel: Algorithm 1 in f32 over structure-of-arrays data, branch-free,
//! vectorised for the widest SIMD the CPU has (AVX-512, else AVX2 with FMA, else the baseline),
//! chosen at run time, and parallel over hogels. Checked against the slow kernel in
//! `super::light_field` (see `tests/cgh.rs`).
//!
//! Precision. Per hogel, each elemental pixel's point is reduced once in f64: its offsets
//! (c_x, c_y) from the hogel's centre pixel, its depth |Δz|, its distance r_c to that pixel, and
//! r_c/λ in turns reduced to [0, 1). Per SLM pixel at offset (s_x, s_y) from the centre, f32
//! then evaluates r − r_c = (ρ² − ρ_c²)/(r + r_c) with ρ² − ρ_c² = (2c_x + s_x)s_x + (2c_y +
//! s_y)s_y: small differences only, so the phase keeps f32's relative precision on a few
//! turns rather than on 10⁵ (NOTES.md, "f32 phase"). sin and cos come from the odd Taylor
//! polynomial of degree 11 on a quarter turn ([`sin_cos_turns`]; error below 3·10⁻⁷). Empty
//! pixels carry amplitude 0 and points outside the cone are masked to 0, so the loop has no
//! branch.

use nalgebra::Point3;
use num_complex::Complex64;
use rayon::prelude::*;

use super::{Hologram, KernelOptions, PhaseModel, SlmGrid, Walk, cos_max};
use crate::lightfield::LightField;
use crate::scene::channel_for;

/// sin and cos of 2π·t for any finite `t` (in turns), by a polynomial.
#[inline(always)]
pub fn sin_cos_turns(t: f32) -> (f32, f32) {
    #[inline(always)]
    fn sin_half(v: f32) -> f32 {
        // v in [−½, ½]: fold onto a quarter turn, sin(π − x) = sin x.
        let a = v.abs();
        let b = a.min(0.5 - a);
        let x = b * std::f32::consts::TAU;
        let x2 = x * x;
        let s = x
            * (1.0
                - x2 / 6.0
                    * (1.0
                        - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0 * (1.0 - x2 / 110.0)))));
        s.copysign(v)
    }
    let v = t - (t + 0.5).floor();
    let w = v + 0.25;
    let w = w - (w + 0.5).floor();
    (sin_half(v), sin_half(w))
}

/// One hogel's points, one per elemental pixel (row-major), reduced for the f32 loop.
struct HogelPoints {
    cx: Vec<f32>,
    cy: Vec<f32>,
    dz: Vec<f32>,
    rc: Vec<f32>,
    /// r_c/λ + φ/2π, reduced to [0, 1).
    turns: Vec<f32>,
    amp: Vec<f32>,
    /// Per elemental row, the columns [first, last + 1) that hold a point (empty: (0, 0)):
    /// the loop skips the empty ends of a row, which add nothing.
    rows: Vec<(u32, u32)>,
}

fn hogel_points(
    lf: &LightField,
    n: usize,
    centre: &Point3<f64>,
    wavelength_m: f64,
    phases: PhaseModel,
) -> HogelPoints {
    let per = lf.view_px();
    let channel = channel_for(wavelength_m);
    let mut h = HogelPoints {
        cx: Vec::with_capacity(per),
        cy: Vec::with_capacity(per),
        dz: Vec::with_capacity(per),
        rc: Vec::with_capacity(per),
        turns: Vec::with_capacity(per),
        amp: Vec::with_capacity(per),
        rows: Vec::with_capacity(lf.views.elemental_px.y as usize),
    };
    for s in n * per..(n + 1) * per {
        let hit = lf.depth[s].is_finite();
        let q = if hit {
            lf.position[s]
        } else {
            centre + nalgebra::Vector3::new(0.0, 0.0, -1.0)
        };
        let (cx, cy, dz) = (q.x - centre.x, q.y - centre.y, (q.z - centre.z).abs());
        let rc = (cx * cx + cy * cy + dz * dz).sqrt();
        let phase = if hit {
            phases.phase(lf.triangle[s], &q)
        } else {
            0.0
        };
        h.cx.push(cx as f32);
        h.cy.push(cy as f32);
        h.dz.push(dz as f32);
        h.rc.push(rc as f32);
        h.turns
            .push((rc / wavelength_m + phase / std::f64::consts::TAU).rem_euclid(1.0) as f32);
        h.amp.push(if hit { lf.colour[s][channel] } else { 0.0 });
    }
    let ew = lf.views.elemental_px.x as usize;
    for row in lf.depth[n * per..(n + 1) * per].chunks(ew) {
        let first = row.iter().position(|d| d.is_finite());
        let last = row.iter().rposition(|d| d.is_finite());
        h.rows.push(match (first, last) {
            (Some(a), Some(b)) => (a as u32, b as u32 + 1),
            _ => (0, 0),
        });
    }
    h
}

/// Per-pixel constants of the loop.
#[derive(Clone, Copy)]
struct PixelFrame {
    sx: f32,
    sy: f32,
    /// The cone's central ray, back-traced into the scene.
    ax: f32,
    ay: f32,
    az: f32,
    /// cos of the maximum angle; −2 switches the test off.
    cos_max: f32,
    inv_lambda: f32,
}

/// Lanes of the explicit accumulators: a multiple of every SIMD width in use, so that the
/// compiler can keep one vector of partial sums per register (a float sum is not reassociated
/// otherwise, and would not vectorise).
const LANES: usize = 16;

/// One point's term: (re, im).
#[inline(always)]
fn point_term(
    cx: f32,
    cy: f32,
    dz: f32,
    rc: f32,
    turns: f32,
    amp: f32,
    f: &PixelFrame,
) -> (f32, f32) {
    let (dx, dy) = (cx + f.sx, cy + f.sy);
    let r = (dx * dx + dy * dy + dz * dz).sqrt();
    let d_rho2 = (2.0 * cx + f.sx) * f.sx + (2.0 * cy + f.sy) * f.sy;
    let t = turns + d_rho2 / (r + rc) * f.inv_lambda;
    // The point lies at depth −dz from the SLM: (dx, dy, −dz) from the pixel.
    let dot = dx * f.ax + dy * f.ay - dz * f.az;
    let a = if dot >= f.cos_max * r { amp / r } else { 0.0 };
    let (s, c) = sin_cos_turns(t);
    (a * c, a * s)
}

/// The sum over one run of points (a window row): (re, im).
#[inline(always)]
fn row_sum(h: &HogelPoints, start: usize, len: usize, f: PixelFrame) -> (f32, f32) {
    let end = start + len;
    let (cx, cy, dz) = (&h.cx[start..end], &h.cy[start..end], &h.dz[start..end]);
    let (rc, turns, amp) = (&h.rc[start..end], &h.turns[start..end], &h.amp[start..end]);
    let mut acc_re = [0.0f32; LANES];
    let mut acc_im = [0.0f32; LANES];
    let chunks = len / LANES;
    let lanes = |v: &[f32], c: usize| -> [f32; LANES] {
        v[c * LANES..(c + 1) * LANES]
            .try_into()
            .expect("a full chunk")
    };
    for c in 0..chunks {
        let (cx, cy, dz, rc, turns, amp) = (
            lanes(cx, c),
            lanes(cy, c),
            lanes(dz, c),
            lanes(rc, c),
            lanes(turns, c),
            lanes(amp, c),
        );
        for l in 0..LANES {
            let (re, im) = point_term(cx[l], cy[l], dz[l], rc[l], turns[l], amp[l], &f);
            acc_re[l] += re;
            acc_im[l] += im;
        }
    }
    for k in chunks * LANES..len {
        let (re, im) = point_term(cx[k], cy[k], dz[k], rc[k], turns[k], amp[k], &f);
        acc_re[0] += re;
        acc_im[0] += im;
    }
    (acc_re.iter().sum(), acc_im.iter().sum())
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
unsafe fn row_sum_avx512(h: &HogelPoints, start: usize, len: usize, f: PixelFrame) -> (f32, f32) {
    row_sum(h, start, len, f)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn row_sum_avx2(h: &HogelPoints, start: usize, len: usize, f: PixelFrame) -> (f32, f32) {
    row_sum(h, start, len, f)
}

/// Which instruction set the kernel runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simd {
    /// AVX-512.
    Avx512,
    /// AVX2 with FMA.
    Avx2,
    /// The compiler's baseline.
    Baseline,
}

/// The widest SIMD this CPU runs.
pub fn simd() -> Simd {
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512vl")
            && is_x86_feature_detected!("fma")
        {
            return Simd::Avx512;
        }
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            return Simd::Avx2;
        }
    }
    Simd::Baseline
}

fn dispatch(simd: Simd, h: &HogelPoints, start: usize, len: usize, f: PixelFrame) -> (f32, f32) {
    match simd {
        // SAFETY: `simd()` checked that the CPU has these features.
        #[cfg(target_arch = "x86_64")]
        Simd::Avx512 => unsafe { row_sum_avx512(h, start, len, f) },
        #[cfg(target_arch = "x86_64")]
        Simd::Avx2 => unsafe { row_sum_avx2(h, start, len, f) },
        _ => row_sum(h, start, len, f),
    }
}

/// The fast light-field kernel: the same sum as [`super::light_field`] with
/// [`super::Precision::F32`] and the exact distance (the options' `distance` and `precision`
/// are ignored), on `simd` (use [`simd()`]).
pub fn light_field_fast(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    options: KernelOptions,
    simd: Simd,
) -> Hologram {
    let v = &lf.views;
    let walk = Walk::new(lf, options);
    let Walk {
        hw, hh, ew, ww, wh, ..
    } = walk;
    let c = if options.angle_test {
        cos_max(wavelength_m, grid.pitch_m) as f32
    } else {
        -2.0
    };
    // Reduce each hogel's points once, in parallel; then compute rows of pixels in parallel.
    let reduced: Vec<(Point3<f64>, HogelPoints)> = v
        .hogels
        .par_iter()
        .enumerate()
        .map(|(n, &(hi, hj))| {
            let centre = grid.pixel_center(hi * hw + hw / 2, hj * hh + hh / 2);
            let points = hogel_points(lf, n, &centre, wavelength_m, phases);
            (centre, points)
        })
        .collect();
    let rows: Vec<Vec<Complex64>> = (0..v.hogels.len() * hh as usize)
        .into_par_iter()
        .map(|nr| {
            let (n, lj) = (nr / hh as usize, (nr % hh as usize) as u32);
            let (hi, hj) = v.hogels[n];
            let (centre, points) = (&reduced[n].0, &reduced[n].1);
            let mut block = Vec::with_capacity(hw as usize);
            {
                for li in 0..hw {
                    let p = grid.pixel_center(hi * hw + li, hj * hh + lj);
                    let axis = grid.central_ray(&p);
                    let frame = PixelFrame {
                        sx: (centre.x - p.x) as f32,
                        sy: (centre.y - p.y) as f32,
                        ax: axis.x as f32,
                        ay: axis.y as f32,
                        az: axis.z as f32,
                        cos_max: c,
                        inv_lambda: (1.0 / wavelength_m) as f32,
                    };
                    let (sx, sy) = walk.window_start(li, lj);
                    let (mut re, mut im) = (0.0f64, 0.0f64);
                    for y in sy..sy + wh {
                        let (first, end) = points.rows[y as usize];
                        let (lo, hi) = (sx.max(first), (sx + ww).min(end));
                        if lo >= hi {
                            continue;
                        }
                        let (r, i) = dispatch(
                            simd,
                            points,
                            (y * ew + lo) as usize,
                            (hi - lo) as usize,
                            frame,
                        );
                        re += r as f64;
                        im += i as f64;
                    }
                    block.push(Complex64::new(re, im) * grid.conjugate_reference(&p, wavelength_m));
                }
            }
            block
        })
        .collect();
    let rows = rows.iter().enumerate().map(|(nr, block)| {
        (
            v.hogels[nr / hh as usize],
            (nr % hh as usize) as u32,
            block.as_slice(),
        )
    });
    walk.assemble(rows, wavelength_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomial sin and cos against f64 over many turns: within 3e-7 (f32 rounding of
    /// the reduced argument dominates; the series truncation is below 1e-7).
    #[test]
    fn sin_cos_turns_is_accurate() {
        let mut worst: f64 = 0.0;
        for k in 0..200_001 {
            let t = -50.0 + 100.0 * k as f64 / 200_000.0;
            let (s, c) = sin_cos_turns(t as f32);
            let a = std::f64::consts::TAU * (t as f32) as f64;
            worst = worst
                .max((s as f64 - a.sin()).abs())
                .max((c as f64 - a.cos()).abs());
        }
        // f32 turns near ±50 carry a rounding of 2e-6 turns; the test compares at the f32 value.
        assert!(worst < 3e-7, "{worst}");
    }
}
