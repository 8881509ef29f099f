//! The fast light-field kernel: Algorithm 1 in f32 over structure-of-arrays data, branch-free,
//! vectorised for the widest SIMD the CPU has (AVX-512, else AVX2 with FMA, else one lane),
//! chosen at run time, and parallel over rows of pixels. Checked against the slow kernel in
//! `super::light_field` by the shared checker in `tests/it/cgh.rs`.
//!
//! **Precision.** Each hogel's points are reduced once in f64: a point at depth Δz behind the
//! SLM, at (X, Y) from the hogel's centre pixel, keeps Δz/λ + φ/2π reduced to [0, 1) (in half
//! turns, for the sine's range reduction), and the coefficients of its distance's expansion.
//! A pixel at (e_x, e_y) from the centre needs only the lateral distance ρ² = (X − e_x)² +
//! (Y − e_y)², small differences, and u = ρ²/Δz². Then r − Δz = Δz·(√(1+u) − 1) and A/r =
//! (A/Δz)(1+u)^−½: inside a narrow cone (u ≤ tan²θ ≈ 10⁻³ under a plane wave) the series
//! ρ²/(2Δz) − ρ⁴/(8Δz³) and (A/Δz)(1 − ρ²/(2Δz²)) hold them to 3·10⁻⁶ turns and 10⁻⁵, two
//! and one fused multiply-adds with no square root or division; a longer series covers wider
//! cones; otherwise (tilted cones under a converging wave near the SLM's edge) the exact forms
//! run, r − Δz = ρ²/(r + Δz) with one square root and two divisions. The choice is made per
//! hogel in f64 from the largest u its pairs inside the cone can have. Either way the f32
//! phase carries tens of turns, not r/λ ~ 10⁵ (NOTES.md, "f32 phase"). sin and cos of 2π·t
//! come from near-minimax polynomials on a quarter turn either side of the nearest half turn
//! ([`sin_cos_turns`]: 7·10⁻⁷).
//!
//! **The cone test, decided as f64 decides it.** A point within f32's rounding of a pixel's
//! cone boundary would be kept by one precision and dropped by the other, and one term is
//! about 1/√N of the field. So the test is written in well-conditioned quantities (under a
//! plane wave, ρ² − tan²θ·Δz²; under a converging wave, the squared distance from the pixel's
//! tilted axis against tan²θ times the squared distance along it, in the axis's own frame), each
//! point carries a bound on the f32 rounding of that margin, and the rare vector with a margin
//! inside its bound is noted and decided again in f64 after the loop (about one pair in 10⁵).
//! The fast kernel's decisions therefore equal the slow kernel's.

use nalgebra::{Point3, Vector3};
use num_complex::Complex64;
use rayon::prelude::*;

#[cfg(target_arch = "x86_64")]
use super::simd::{Avx2, Avx512};
use super::simd::{Lanes, Pair, Scalar};
use super::{Hologram, KernelOptions, PhaseModel, SlmGrid, Walk, cos_max};
use crate::lightfield::LightField;
use crate::scene::channel_for;

/// sin(πx) = x·P(x²) on x ∈ [−½, ½] (a quarter turn each side), coefficients of P from x⁰:
/// a least-squares fit on Chebyshev nodes (near-minimax; error 5.9·10⁻⁷, 7.2·10⁻⁷ with f32
/// rounding).
const SIN: [f32; 4] = [3.141_582, -5.167_141_4, 2.541_887, -0.554_608_9];
/// cos(πx) = Q(x²) on [−½, ½] (error 4.7·10⁻⁸, 2.1·10⁻⁷ in f32).
const COS: [f32; 5] = [
    0.999_999_94,
    -4.934_793,
    4.058_411,
    -1.331_876_5,
    0.219_689_61,
];

/// sin and cos of 2π·t, with `t2` = 2t in half turns (any magnitude below 2²²): the nearest
/// half turn q is taken out, the polynomials run on the remaining quarter turn either side,
/// and an odd q changes both signs.
#[inline(always)]
unsafe fn sin_cos<L: Lanes>(t2: L::V) -> (L::V, L::V) {
    unsafe {
        let q = L::round(t2);
        let x = L::sub(t2, q);
        let u = L::mul(x, x);
        let s = L::fma(L::splat(SIN[3]), u, L::splat(SIN[2]));
        let s = L::fma(L::fma(s, u, L::splat(SIN[1])), u, L::splat(SIN[0]));
        let c = L::fma(
            L::fma(L::splat(COS[4]), u, L::splat(COS[3])),
            u,
            L::splat(COS[2]),
        );
        let c = L::fma(L::fma(c, u, L::splat(COS[1])), u, L::splat(COS[0]));
        L::add_half_turns(q, L::mul(s, x), c)
    }
}

/// sin and cos of 2π·t for any finite `t` (in turns, |t| < 2²¹), by the kernel's polynomial.
pub fn sin_cos_turns(t: f32) -> (f32, f32) {
    // SAFETY: one-lane arithmetic runs on every CPU.
    unsafe { sin_cos::<Scalar>(2.0 * t) }
}

/// Points per block of the loop's data: each block holds every field of 16 points, field by
/// field, so one pointer reaches all of a vector's inputs (16 = the widest vector in use).
const BLOCK: usize = 16;
/// The fields of a block, in order (see [`HogelPoints::data`]).
const X: usize = 0;
const Y: usize = 1;
const DZ: usize = 2;
const T0: usize = 3;
const P1: usize = 4;
const P2: usize = 5;
const P3: usize = 6;
const A0: usize = 7;
const A1: usize = 8;
const A2: usize = 9;
const AMP: usize = 10;
const LIMIT: usize = 11;
const TOL: usize = 12;
const FIELDS: usize = 13;

/// One hogel's points, one per elemental pixel (row-major), reduced for the f32 loop.
struct HogelPoints {
    /// Blocks of [`BLOCK`] points, each field a run of [`BLOCK`] f32:
    /// - X, Y: the point's offset from the hogel's centre pixel; DZ: its depth Δz;
    /// - T0: 2·(Δz/λ + φ/2π reduced to [0, 1)), half turns;
    /// - P1, P2, P3: (r − Δz)·2/λ = P1·ρ² + P2·ρ⁴ + P3·ρ⁶ + …, i.e. 1/(λΔz), −1/(4λΔz³),
    ///   1/(8λΔz⁵);
    /// - A0, A1, A2: A/r = A0 + A1·ρ² + A2·ρ⁴ + …, i.e. A/Δz, −A/(2Δz³), 3A/(8Δz⁵); AMP: A;
    /// - LIMIT: tan²θ·Δz², the plane wave's cone (inside when ρ² ≤ LIMIT);
    /// - TOL: the bound on the f32 rounding of the cone margin for this point.
    ///
    /// One block more than the points need, zero, so that a vector at any point stays inside.
    data: Vec<f32>,
    /// The point in f64 with its amplitude A and phase φ: for the rare pair whose cone test f32
    /// cannot decide.
    exact: Vec<(Point3<f64>, f64, f64)>,
    /// Only the points that hit the scene are kept, packed row by row: per elemental row, the
    /// range [start, end) of its points, and per point its elemental column. A window's part
    /// of a row is then one contiguous run, and empty pixels (the sparse classes of a
    /// validation keep every k-th column) cost nothing.
    rows: Vec<(u32, u32)>,
    columns: Vec<u32>,
    /// [`EXACT`], [`SERIES_SHORT`] or [`SERIES_LONG`].
    series: u8,
}

/// One point's loop fields, its exact point (position, A, φ), and its phase truncation
/// under the short and long series at the hogel's largest u.
type Reduced = ([f32; FIELDS], (Point3<f64>, f64, f64), [f64; 2]);

/// ε of f32: half an ulp at 1.
const EPS32: f64 = f32::EPSILON as f64 / 2.0;

/// What a hogel's reduction needs to know about the illumination and its pixels.
struct HogelFrame {
    centre: Point3<f64>,
    /// The largest |p − C| over the hogel's pixels.
    e_max: f64,
    /// tan² of the cone's half-angle.
    tan2: f64,
    /// The largest u = ρ²/Δz² of a pair this hogel sums: inside the cone, tan² of the
    /// half-angle plus the largest tilt of its pixels' axes; without the test, `None` (taken
    /// from the points).
    u_max: Option<f64>,
    /// The cone's axes are tilted (converging wave).
    tilted: bool,
}

fn hogel_points(
    lf: &LightField,
    n: usize,
    frame: &HogelFrame,
    wavelength_m: f64,
    phases: PhaseModel,
) -> HogelPoints {
    let per = lf.view_px();
    let channel = channel_for(wavelength_m);
    // Lanes past the last point stay at Δz = 1 m and zero amplitude: finite in every path
    // (at Δz = 0 the exact form's ρ²/(r + Δz) is 0/0 for the pixel at the hogel centre).
    let hit = |s: usize| lf.depth[s].is_finite();
    let ew = lf.views.elemental_px.x as usize;
    let kept: Vec<usize> = (0..per).filter(|&k| hit(n * per + k)).collect();
    let mut data = vec![0.0f32; (kept.len() / BLOCK + 2) * BLOCK * FIELDS];
    for block in data.chunks_exact_mut(BLOCK * FIELDS) {
        block[DZ * BLOCK..(DZ + 1) * BLOCK].fill(1.0);
    }
    let mut h = HogelPoints {
        data,
        exact: Vec::with_capacity(kept.len()),
        rows: Vec::with_capacity(lf.views.elemental_px.y as usize),
        columns: kept.iter().map(|&k| (k % ew) as u32).collect(),
        series: EXACT,
    };
    let mut start = 0;
    for y in 0..lf.views.elemental_px.y as usize {
        let end = start + kept[start..].partition_point(|&k| k < (y + 1) * ew);
        h.rows.push((start as u32, end as u32));
        start = end;
    }
    let centre = frame.centre;
    let e_max = frame.e_max;
    // Without the cone test every pair counts: the largest u is the farthest point's.
    let u_max = frame.u_max.unwrap_or_else(|| {
        (n * per..(n + 1) * per)
            .filter(|&s| hit(s))
            .map(|s| {
                let c = lf.position[s] - centre;
                let rho = (c.x * c.x + c.y * c.y).sqrt() + e_max;
                rho * rho / (c.z * c.z)
            })
            .fold(0.0, f64::max)
    });
    // Per point, in parallel (a tile may hold a single large hogel).
    let reduced: Vec<Reduced> = kept
        .par_iter()
        .with_min_len(1024)
        .map(|&k| {
            let s = n * per + k;
            let q = lf.position[s];
            let (x, y, dz) = (q.x - centre.x, q.y - centre.y, (q.z - centre.z).abs());
            let (amplitude, phase) = (
                lf.colour[s][channel] as f64,
                phases.phase(lf.triangle[s], &q),
            );
            let turns = dz / wavelength_m + phase / std::f64::consts::TAU;
            let (dz2, lambda) = (dz * dz, wavelength_m);
            let limit = frame.tan2 * dz2;
            // The margin's rounding: ρ² carries 2|dx|·ε(|X| + |e_x| + |dx|) per axis with |dx|
            // near √LIMIT at the boundary, and LIMIT its own ε; under a tilted axis the
            // projections round on |d| ≈ Δz, which the cone's tan θ magnifies.
            let root = limit.sqrt();
            let tolerance = if frame.tilted {
                64.0 * EPS32 * frame.tan2.sqrt() * dz2 * (1.0 + u_max)
            } else {
                8.0 * EPS32 * (limit + root * (x.abs() + y.abs() + 2.0 * e_max + 2.0 * root))
            };
            // One division per point; the rest are products.
            let (inv_dz, inv_lambda) = (1.0 / dz, 1.0 / lambda);
            let inv_dz2 = inv_dz * inv_dz;
            let (inv_dz3, inv_dz5) = (inv_dz2 * inv_dz, inv_dz2 * inv_dz2 * inv_dz);
            let hot = [
                x,
                y,
                dz,
                // turns ≥ 0: truncation is the floor, without a library call.
                2.0 * (turns - (turns as u64) as f64),
                inv_lambda * inv_dz,
                -0.25 * inv_lambda * inv_dz3,
                0.125 * inv_lambda * inv_dz5,
                amplitude * inv_dz,
                -0.5 * amplitude * inv_dz3,
                0.375 * amplitude * inv_dz5,
                amplitude,
                limit,
                tolerance,
            ]
            .map(|v| v as f32);
            // The first term each series drops, in turns: Δz/λ·u³/16 (short), 5Δz/λ·u⁴/128
            // (long); the rest sum to less than it over (1 − u).
            let (u, turns_per) = (u_max, dz / lambda / (1.0 - u_max).max(1e-3));
            let truncation = [
                turns_per * u.powi(3) / 16.0,
                turns_per * 5.0 * u.powi(4) / 128.0,
            ];
            (hot, (q, amplitude, phase), truncation)
        })
        .collect();
    let mut worst = [0.0f64; 2];
    for (k, (hot, exact, truncation)) in reduced.into_iter().enumerate() {
        let base = k / BLOCK * BLOCK * FIELDS + k % BLOCK;
        for (field, v) in hot.into_iter().enumerate() {
            h.data[base + field * BLOCK] = v;
        }
        h.exact.push(exact);
        worst[0] = worst[0].max(truncation[0]);
        worst[1] = worst[1].max(truncation[1]);
    }
    // The truncation budget, at the worst pair of the hogel: 3e-6 turns of phase (2e-5 rad) and
    // 1e-5 of the amplitude (3u²/8 short, 5u³/16 long), inside the stated 1e-4 field error.
    h.series = if u_max <= 0.01 && worst[0] <= 3e-6 && 3.0 / 8.0 * u_max * u_max <= 1e-5 {
        SERIES_SHORT
    } else if u_max <= 0.05 && worst[1] <= 3e-6 && 5.0 / 16.0 * u_max.powi(3) <= 1e-5 {
        SERIES_LONG
    } else {
        EXACT
    };
    h
}

impl HogelPoints {
    /// The points of elemental row `y` in columns [lo, hi): a range of packed indices.
    #[inline]
    fn in_row(&self, y: u32, lo: u32, hi: u32) -> (u32, u32) {
        let (start, end) = self.rows[y as usize];
        if start == end {
            return (start, start);
        }
        let columns = &self.columns[start as usize..end as usize];
        let (first, last) = (columns[0], columns[columns.len() - 1]);
        // A row without gaps (most of a whole light field's): its columns are first..=last.
        if last - first + 1 == end - start {
            let at = |c: u32| start + c.clamp(first, last + 1) - first;
            return (at(lo), at(hi));
        }
        let a = columns.partition_point(|&c| c < lo);
        let b = a + columns[a..].partition_point(|&c| c < hi);
        (start + a as u32, start + b as u32)
    }
}

/// Per-pixel constants of the loop, and the pixel in f64 for the rare exact decision.
struct Pixel {
    /// The pixel's offset from the hogel's centre pixel, in f32.
    ex: f32,
    ey: f32,
    /// The cone's axis a (into the scene) and two unit vectors across it, so that a point at d
    /// from the pixel is inside when (d·b₁)² + (d·b₂)² ≤ tan²θ·(d·a)².
    axis: [f32; 3],
    across: [[f32; 3]; 2],
    p: Point3<f64>,
    axis_f64: Vector3<f64>,
}

/// Constants of one kernel run.
#[derive(Clone, Copy)]
struct Run {
    tan2: f32,
    two_over_lambda: f32,
    cos_max: f64,
    wavenumber: f64,
}

/// The cone test: off, about −z (plane wave), or about a tilted axis (converging wave).
const CONE_OFF: u8 = 0;
const CONE_AXIAL: u8 = 1;
const CONE_TILTED: u8 = 2;

/// How the phase and amplitude are evaluated: the exact forms, or series in ρ² (short: r − Δz
/// to ρ⁴ and A/r to ρ²; long: to ρ⁶ and ρ⁴).
const EXACT: u8 = 0;
const SERIES_SHORT: u8 = 1;
const SERIES_LONG: u8 = 2;

/// The loop's constants for one pixel, splatted.
#[derive(Clone, Copy)]
struct Splat<V> {
    ex: V,
    ey: V,
    axis: [V; 3],
    across: [[V; 3]; 2],
    tan2: V,
    two_over_lambda: V,
}

/// The data of the vector of points from `idx` (a multiple of the lane count).
#[inline(always)]
unsafe fn block_of(h: &HogelPoints, idx: usize) -> *const f32 {
    unsafe {
        h.data
            .as_ptr()
            .add(idx / BLOCK * BLOCK * FIELDS + idx % BLOCK)
    }
}

macro_rules! field {
    ($block:expr, $field:expr) => {
        L::load($block.add($field * BLOCK))
    };
}

/// The lateral offsets (point − pixel) of one vector of pairs.
#[inline(always)]
unsafe fn offsets<L: Lanes>(block: *const f32, k: &Splat<L::V>) -> (L::V, L::V) {
    unsafe {
        (
            L::sub(field!(block, X), k.ex),
            L::sub(field!(block, Y), k.ey),
        )
    }
}

/// The cone margin of one vector of pairs (inside when ≤ 0), given its offsets and ρ².
#[inline(always)]
unsafe fn margin<L: Lanes, const CONE: u8>(
    block: *const f32,
    (dx, dy): (L::V, L::V),
    rho2: L::V,
    k: &Splat<L::V>,
) -> L::V {
    unsafe {
        if CONE == CONE_AXIAL {
            L::sub(rho2, field!(block, LIMIT))
        } else {
            // d = (dx, dy, −Δz) in the axis's frame.
            let mdz = L::sub(L::splat(0.0), field!(block, DZ));
            // A macro, not a closure: closures do not inherit the caller's target features.
            macro_rules! dot {
                ($w:expr) => {
                    L::fma(dx, $w[0], L::fma(dy, $w[1], L::mul(mdz, $w[2])))
                };
            }
            let (along, b1, b2) = (dot!(k.axis), dot!(k.across[0]), dot!(k.across[1]));
            L::fma(
                b1,
                b1,
                L::fma(
                    b2,
                    b2,
                    L::mul(L::mul(along, along), L::sub(L::splat(0.0), k.tan2)),
                ),
            )
        }
    }
}

/// One vector of pairs from point `idx`: the amplitude (0 where the cone test or `live` drops
/// the pair), cos and sin of the phase, and whether some lane's margin is within f32's
/// rounding of the cone boundary.
#[inline(always)]
unsafe fn step<L: Lanes, const CONE: u8, const SERIES: u8>(
    h: &HogelPoints,
    idx: usize,
    live: Option<L::M>,
    k: &Splat<L::V>,
) -> (L::V, L::V, L::V, bool) {
    unsafe {
        let block = block_of(h, idx);
        let (dx, dy) = offsets::<L>(block, k);
        let rho2 = L::fma(dx, dx, L::mul(dy, dy));
        let (t2, amp) = if SERIES == SERIES_SHORT {
            (
                L::fma(
                    L::fma(field!(block, P2), rho2, field!(block, P1)),
                    rho2,
                    field!(block, T0),
                ),
                L::fma(field!(block, A1), rho2, field!(block, A0)),
            )
        } else if SERIES == SERIES_LONG {
            let p = L::fma(
                L::fma(field!(block, P3), rho2, field!(block, P2)),
                rho2,
                field!(block, P1),
            );
            let a = L::fma(
                L::fma(field!(block, A2), rho2, field!(block, A1)),
                rho2,
                field!(block, A0),
            );
            (L::fma(p, rho2, field!(block, T0)), a)
        } else {
            let dz = field!(block, DZ);
            let r = L::sqrt(L::fma(dz, dz, rho2));
            (
                L::fma(
                    L::div(rho2, L::add(r, dz)),
                    k.two_over_lambda,
                    field!(block, T0),
                ),
                L::div(field!(block, AMP), r),
            )
        };
        let (s, c) = sin_cos::<L>(t2);
        if CONE == CONE_OFF {
            let a = match live {
                Some(live) => L::keep(live, amp),
                None => amp,
            };
            return (a, c, s, false);
        }
        let m = margin::<L, CONE>(block, (dx, dy), rho2, k);
        let mut inside = L::le(m, L::splat(0.0));
        let mut unsure = L::lt(L::abs(m), field!(block, TOL));
        if let Some(live) = live {
            inside = L::and(inside, live);
            unsure = L::and(unsure, live);
        }
        (L::keep(inside, amp), c, s, L::any(unsure))
    }
}

/// The sum over a pixel's runs of points (start, length) in hogel `h`. The vectors with an
/// unsure lane are noted in `pending` (no call in the loop) and settled after it.
#[inline(always)]
unsafe fn pixel_sum<L: Lanes, const CONE: u8, const SERIES: u8>(
    h: &HogelPoints,
    runs: &[(u32, u32)],
    px: &Pixel,
    run: Run,
    pending: &mut Vec<u32>,
) -> Complex64 {
    unsafe {
        let k = Splat {
            ex: L::splat(px.ex),
            ey: L::splat(px.ey),
            axis: px.axis.map(|v| L::splat(v)),
            across: px.across.map(|w| w.map(|v| L::splat(v))),
            tan2: L::splat(run.tan2),
            two_over_lambda: L::splat(run.two_over_lambda),
        };
        // At most one note per vector.
        let vectors: usize = runs.iter().map(|r| r.1 as usize / L::N + 2).sum();
        if pending.len() < vectors {
            pending.resize(vectors, 0);
        }
        let notes = pending.as_mut_ptr();
        let mut noted = 0usize;
        let mut re = L::splat(0.0);
        let mut im = L::splat(0.0);
        // A macro, not a closure: closures do not inherit the caller's target features.
        macro_rules! add {
            ($idx:expr, $live:expr) => {{
                let (a, c, s, unsure) = step::<L, CONE, SERIES>(h, $idx, $live, &k);
                re = L::fma(a, c, re);
                im = L::fma(a, s, im);
                *notes.add(noted) = $idx as u32;
                noted += unsure as usize;
            }};
        }
        for &(start, len) in runs {
            let (start, end) = (start as usize, (start + len) as usize);
            // Vectors start at multiples of the lane count: the first and last may be partial.
            let mut i = start - start % L::N;
            if i < start || i + L::N > end {
                add!(i, Some(L::range(start - i, end - i)));
                i += L::N;
            }
            while i + L::N <= end {
                add!(i, None);
                i += L::N;
            }
            if i < end {
                add!(i, Some(L::range(0, end - i)));
            }
        }
        let mut sum = Complex64::new(L::sum(re), L::sum(im));
        if noted > 0 {
            sum += settle::<L, CONE>(h, &pending[..noted], runs, &k, px, run);
        }
        sum
    }
}

/// The correction for the noted vectors: their margins are computed again (the same
/// operations on the same inputs, so the same bits); each unsure pair in a run is decided as
/// the slow kernel decides it, and where the two differ its term is added or taken away.
#[inline(always)]
unsafe fn settle<L: Lanes, const CONE: u8>(
    h: &HogelPoints,
    noted: &[u32],
    runs: &[(u32, u32)],
    k: &Splat<L::V>,
    px: &Pixel,
    run: Run,
) -> Complex64 {
    unsafe {
        let mut correction = Complex64::new(0.0, 0.0);
        for &idx in noted {
            let block = block_of(h, idx as usize);
            let (dx, dy) = offsets::<L>(block, k);
            let rho2 = L::fma(dx, dx, L::mul(dy, dy));
            let m = margin::<L, CONE>(block, (dx, dy), rho2, k);
            let inside = L::bits(L::le(m, L::splat(0.0)));
            let unsure = L::bits(L::lt(L::abs(m), field!(block, TOL)));
            correction += decide_in_f64(h, idx as usize, unsure, inside, runs, px, run);
        }
        correction
    }
}

/// The f64 decisions for the unsure lanes (bits) of the vector at `idx` that lie in a run.
#[cold]
#[inline(never)]
fn decide_in_f64(
    h: &HogelPoints,
    idx: usize,
    unsure: u32,
    inside: u32,
    runs: &[(u32, u32)],
    px: &Pixel,
    run: Run,
) -> Complex64 {
    let mut correction = Complex64::new(0.0, 0.0);
    for lane in 0..32 {
        let point = idx + lane;
        let in_run = runs
            .iter()
            .any(|&(s, l)| (s as usize..(s + l) as usize).contains(&point));
        if unsure & (1 << lane) == 0 || !in_run {
            continue;
        }
        let (q, amplitude, phase) = h.exact[point];
        let d = q - px.p;
        let r = d.norm();
        let exact = d.dot(&px.axis_f64) >= run.cos_max * r;
        let f32_kept = inside & (1 << lane) != 0;
        if exact != f32_kept {
            let term = Complex64::from_polar(amplitude / r, run.wavenumber * r + phase);
            correction += if exact { term } else { -term };
        }
    }
    correction
}

/// Which instruction set the kernel runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simd {
    /// AVX-512 (F): 16 lanes.
    Avx512,
    /// AVX2 with FMA: 8 lanes, two vectors at a time.
    Avx2,
    /// One lane, any CPU.
    Baseline,
}

/// The widest SIMD this CPU runs.
pub fn simd() -> Simd {
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("fma") {
            return Simd::Avx512;
        }
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            return Simd::Avx2;
        }
    }
    Simd::Baseline
}

/// What one pixel's sum needs.
struct Job<'a> {
    cone: u8,
    h: &'a HogelPoints,
    runs: &'a [(u32, u32)],
    px: &'a Pixel,
    run: Run,
}

/// The monomorphised loop for a cone mode and route, on lanes `L`.
macro_rules! by_mode {
    ($lanes:ty, $job:expr, $pending:expr) => {{
        let Job {
            cone,
            h,
            runs,
            px,
            run,
        } = $job;
        macro_rules! series {
            ($c:expr) => {
                match h.series {
                    SERIES_SHORT => {
                        pixel_sum::<$lanes, $c, SERIES_SHORT>(h, runs, px, run, $pending)
                    }
                    SERIES_LONG => pixel_sum::<$lanes, $c, SERIES_LONG>(h, runs, px, run, $pending),
                    _ => pixel_sum::<$lanes, $c, EXACT>(h, runs, px, run, $pending),
                }
            };
        }
        match cone {
            CONE_OFF => series!(CONE_OFF),
            CONE_AXIAL => series!(CONE_AXIAL),
            _ => series!(CONE_TILTED),
        }
    }};
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
unsafe fn pixel_avx512(job: Job, pending: &mut Vec<u32>) -> Complex64 {
    unsafe { by_mode!(Avx512, job, pending) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn pixel_avx2(job: Job, pending: &mut Vec<u32>) -> Complex64 {
    unsafe { by_mode!(Pair<Avx2>, job, pending) }
}

fn pixel_baseline(job: Job, pending: &mut Vec<u32>) -> Complex64 {
    // SAFETY: one-lane arithmetic runs on every CPU.
    unsafe { by_mode!(Scalar, job, pending) }
}

fn dispatch(simd: Simd, job: Job, pending: &mut Vec<u32>) -> Complex64 {
    match simd {
        // SAFETY: `simd()` found these features on this CPU; callers pass no wider set.
        #[cfg(target_arch = "x86_64")]
        Simd::Avx512 => unsafe { pixel_avx512(job, pending) },
        #[cfg(target_arch = "x86_64")]
        Simd::Avx2 => unsafe { pixel_avx2(job, pending) },
        _ => pixel_baseline(job, pending),
    }
}

/// The fast light-field kernel: the same sum as [`super::light_field`] with
/// [`super::Precision::F32`] and the exact distance (the options' `distance` and `precision`
/// are ignored), on `simd`: [`simd()`] or a narrower set (a wider one is refused by falling
/// back to [`simd()`]).
pub fn light_field_fast(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    options: KernelOptions,
    simd: Simd,
) -> Hologram {
    light_field_fast_within(lf, grid, wavelength_m, phases, options, simd, None)
}

/// [`light_field_fast`] computing only the SLM pixels inside `within` (the others are left
/// zero): a validation's crop costs its own pixels, not its covering hogels'.
pub fn light_field_fast_within(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    options: KernelOptions,
    simd: Simd,
    within: Option<crate::lightfield::HogelRect>,
) -> Hologram {
    let inside = |i: u32, j: u32| {
        within.is_none_or(|r| i >= r.x0 && i < r.x0 + r.width && j >= r.y0 && j < r.y0 + r.height)
    };
    let simd = narrowest(simd, self::simd());
    let v = &lf.views;
    let walk = Walk::new(lf, options);
    let Walk { hw, hh, ww, wh, .. } = walk;
    let cos = cos_max(wavelength_m, grid.pitch_m);
    let tan2 = (1.0 - cos * cos) / (cos * cos);
    let tilted = grid.focal_length_m.is_some();
    let cone = match (options.angle_test, tilted) {
        (false, _) => CONE_OFF,
        (true, false) => CONE_AXIAL,
        (true, true) => CONE_TILTED,
    };
    let run = Run {
        tan2: tan2 as f32,
        two_over_lambda: (2.0 / wavelength_m) as f32,
        cos_max: cos,
        wavenumber: std::f64::consts::TAU / wavelength_m,
    };
    // Reduce each hogel's points once, in parallel; then compute rows of pixels in parallel.
    let reduced: Vec<(Point3<f64>, HogelPoints)> = v
        .hogels
        .par_iter()
        .enumerate()
        .map(|(n, &(hi, hj))| {
            let centre = grid.pixel_center(hi * hw + hw / 2, hj * hh + hh / 2);
            let corners = [(0, 0), (hw - 1, 0), (0, hh - 1), (hw - 1, hh - 1)]
                .map(|(li, lj)| grid.pixel_center(hi * hw + li, hj * hh + lj));
            // The axes tilt most at the hogel's corners (they turn monotonically across it).
            let tilt = corners
                .iter()
                .map(|p| (-grid.central_ray(p).z).clamp(-1.0, 1.0).acos())
                .fold(0.0, f64::max);
            let half = cos.acos();
            let frame = HogelFrame {
                centre,
                e_max: corners
                    .iter()
                    .map(|p| (p - centre).norm())
                    .fold(0.0, f64::max),
                tan2,
                u_max: options
                    .angle_test
                    .then(|| (tilt + half).min(1.5).tan().powi(2)),
                tilted,
            };
            (centre, hogel_points(lf, n, &frame, wavelength_m, phases))
        })
        .collect();
    let rows: Vec<Vec<Complex64>> = (0..v.hogels.len() * hh as usize)
        .into_par_iter()
        .map_init(
            || (Vec::new(), Vec::new()),
            |(runs, pending), nr| {
                let (n, lj) = (nr / hh as usize, (nr % hh as usize) as u32);
                let (hi, hj) = v.hogels[n];
                let (centre, points) = (&reduced[n].0, &reduced[n].1);
                let mut block = Vec::with_capacity(hw as usize);
                for li in 0..hw {
                    if !inside(hi * hw + li, hj * hh + lj) {
                        block.push(Complex64::default());
                        continue;
                    }
                    let p = grid.pixel_center(hi * hw + li, hj * hh + lj);
                    let axis = grid.central_ray(&p);
                    // Two unit vectors across the axis: b₁ ⟂ a in the plane of a and x, b₂ = a × b₁.
                    let b1 = (Vector3::x() - axis * axis.x).normalize();
                    let b2 = axis.cross(&b1);
                    let f32s = |v: Vector3<f64>| [v.x as f32, v.y as f32, v.z as f32];
                    let e = p - centre;
                    let pixel = Pixel {
                        ex: e.x as f32,
                        ey: e.y as f32,
                        axis: f32s(axis),
                        across: [f32s(b1), f32s(b2)],
                        p,
                        axis_f64: axis,
                    };
                    // The window's rows, as runs of packed points; runs that touch join up.
                    let (sx, sy) = walk.window_start(li, lj);
                    runs.clear();
                    for y in sy..sy + wh {
                        let (lo, hi) = points.in_row(y, sx, sx + ww);
                        if lo >= hi {
                            continue;
                        }
                        match runs.last_mut() {
                            Some((s, len)) if *s + *len == lo => *len += hi - lo,
                            _ => runs.push((lo, hi - lo)),
                        }
                    }
                    let job = Job {
                        cone,
                        h: points,
                        runs,
                        px: &pixel,
                        run,
                    };
                    let sum = dispatch(simd, job, pending);
                    block.push(sum * grid.conjugate_reference(&p, wavelength_m));
                }
                block
            },
        )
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

/// The narrower of two instruction sets.
fn narrowest(a: Simd, b: Simd) -> Simd {
    let rank = |s: Simd| match s {
        Simd::Baseline => 0,
        Simd::Avx2 => 1,
        Simd::Avx512 => 2,
    };
    if rank(a) <= rank(b) { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomial sin and cos against f64 over many turns: within 8e-7 (the fit's error is
    /// 5.9e-7; f32 rounding in the Horner steps makes the rest).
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
        // The comparison is at the f32 value of t, so its rounding does not count.
        assert!(worst < 8e-7, "{worst}");
    }
}
