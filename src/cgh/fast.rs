//! The fast light-field kernel: Algorithm 1 in f32 over structure-of-arrays data, branch-free,
//! vectorised for the widest SIMD the CPU has (AVX-512, else AVX2 with FMA, else one lane),
//! chosen at run time, and parallel over rows of pixels. Checked against the slow kernel in
//! `super::light_field` by the shared checker in `tests/cgh.rs`.
//!
//! **Precision.** Each hogel's points are reduced once in f64 against the hogel's centre pixel
//! C: the offset c = q − C, its length r_c, r_c/λ, and r_c/λ + φ/2π reduced to turns in
//! [0, 1). A pixel at p = C + e then needs only the small relative change of the squared
//! distance, v = (r² − r_c²)/r_c² = (|e|² − 2c·e)/r_c², three f32 operations on precomputed
//! factors. The phase adds (r − r_c)/λ = (r_c/λ)·(√(1+v) − 1) to the reduced turns, and the
//! amplitude is (A/r_c)/√(1+v). Where the hogel is small against the scene's distance (|v| ≤
//! 0.01 and the truncation below 2·10⁻⁷ turns, checked per hogel in f64), both come from
//! series in v: √(1+v) − 1 to v⁴ and (1+v)^−½ to v², with no square root and no division.
//! Otherwise the exact forms run, one square root and two divisions per pair. Either way the
//! f32 phase carries a few hundred turns at most, not r/λ ~ 10⁵ (NOTES.md, "f32 phase").
//! sin and cos of 2π·t come from near-minimax polynomials of degree 11 and 12 on t ∈ [−½, ½]
//! ([`sin_cos_turns`]: 1·10⁻⁷ truncation, about 5·10⁻⁷ with f32 rounding).
//!
//! **The cone test, decided as f64 decides it.** A point within f32's rounding of a pixel's
//! cone boundary would be kept by one precision and dropped by the other, and one term is
//! about 1/√N of the field. So the test is written in well-conditioned small quantities (under
//! a plane wave, v + (ρ_c² − tan²θ·Δz²)/r_c² ≤ 0; under a converging wave, a form in
//! k = 1 − cos∠(d, axis), below), each hogel carries a bound on the f32 rounding of that
//! quantity, and the rare pair whose margin is inside the bound is decided again in f64 off the
//! vector path (a branch taken about once per few hundred pixels). The fast kernel's decisions
//! therefore equal the slow kernel's.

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
/// The fields of a block, in order.
const A2X: usize = 0;
const A2Y: usize = 1;
const IRC2: usize = 2;
const MN: usize = 3;
const CHX: usize = 4;
const CHY: usize = 5;
const CHZ: usize = 6;
const IRC: usize = 7;
const RCL2: usize = 8;
const TURNS2: usize = 9;
const AMP: usize = 10;
const FIELDS: usize = 11;

/// One hogel's points, one per elemental pixel (row-major), reduced for the f32 loop.
struct HogelPoints {
    /// Blocks of [`BLOCK`] points, each field a run of [`BLOCK`] f32 (the blocks' layout):
    /// - A2X, A2Y, IRC2: −2c_x/r_c², −2c_y/r_c², 1/r_c², so v = a2x·e_x + a2y·e_y + irc2·|e|²;
    /// - MN, under a plane wave: (ρ_c² − tan²θ·Δz²)/r_c²; the point is inside the cone when
    ///   v + mn ≤ 0;
    /// - CHX, CHY, CHZ, IRC, under a converging wave: ĉ = c/r_c, and 1/r_c;
    /// - RCL2: 2r_c/λ; TURNS2: 2·(r_c/λ + φ/2π reduced to [0, 1)), both in half turns;
    /// - AMP: A/r_c (0 for an empty elemental pixel).
    ///
    /// One block more than the points need, zero, so that a vector at any point stays inside.
    data: Vec<f32>,
    /// The point in f64 with its amplitude A and phase φ: for the rare pair whose cone test f32
    /// cannot decide.
    exact: Vec<(Point3<f64>, f64, f64)>,
    /// Per elemental row, the columns [first, last + 1) that hold a point (empty: (0, 0)):
    /// the loop skips the empty ends of a row, which add nothing.
    rows: Vec<(u32, u32)>,
    /// [`EXACT`], [`SERIES_SHORT`] or [`SERIES_LONG`].
    series: u8,
    /// Margins of the cone test below this are decided in f64.
    tolerance: f32,
}

/// One point's loop fields, its exact point (position, A, φ), and its share of the hogel's
/// bounds (|v|, the short and long series' truncation, the cone margin's magnitude).
type Reduced = ([f32; FIELDS], (Point3<f64>, f64, f64), [f64; 4]);

/// ε of f32: half an ulp at 1.
const EPS32: f64 = f32::EPSILON as f64 / 2.0;

/// What a hogel's reduction needs to know about the illumination and its pixels.
struct HogelFrame {
    centre: Point3<f64>,
    /// The largest |p − C| over the hogel's pixels.
    e_max: f64,
    /// The largest |a(p) − a(C)| of the cone axes over the hogel's pixels.
    axis_spread: f64,
    axis_centre: Vector3<f64>,
    /// sin² and tan² of the cone's half-angle.
    sin2: f64,
    tan2: f64,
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
    let mut h = HogelPoints {
        data: vec![0.0f32; (per / BLOCK + 2) * BLOCK * FIELDS],
        exact: Vec::with_capacity(per),
        rows: Vec::with_capacity(lf.views.elemental_px.y as usize),
        series: EXACT,
        tolerance: 0.0,
    };
    let centre = frame.centre;
    let (e_max, e2_max) = (frame.e_max, frame.e_max * frame.e_max);
    // Per point, in parallel (a tile may hold a single large hogel): the loop's eleven f32
    // values, the exact point, and its share of the hogel's bounds.
    let reduced: Vec<Reduced> = (0..per)
        .into_par_iter()
        .with_min_len(1024)
        .map(|k| {
            let s = n * per + k;
            let hit = lf.depth[s].is_finite();
            let q = if hit {
                lf.position[s]
            } else {
                centre + Vector3::new(0.0, 0.0, -1.0)
            };
            let c = q - centre;
            let (rho2, dz2) = (c.x * c.x + c.y * c.y, c.z * c.z);
            let rc2 = rho2 + dz2;
            let rc = rc2.sqrt();
            let (amplitude, phase) = if hit {
                (
                    lf.colour[s][channel] as f64,
                    phases.phase(lf.triangle[s], &q),
                )
            } else {
                (0.0, 0.0)
            };
            let mn = (rho2 - frame.tan2 * dz2) / rc2;
            let ch = c / rc;
            let turns = rc / wavelength_m + phase / std::f64::consts::TAU;
            let hot = [
                -2.0 * c.x / rc2,
                -2.0 * c.y / rc2,
                1.0 / rc2,
                mn,
                ch.x,
                ch.y,
                ch.z,
                1.0 / rc,
                2.0 * rc / wavelength_m,
                2.0 * (turns - turns.floor()),
                amplitude / rc,
            ]
            .map(|x| x as f32);
            // |v| ≤ (|e|² + 2ρ_c|e|)/r_c².
            let v = (e2_max + 2.0 * rho2.sqrt() * e_max) / rc2;
            // The first term dropped from √(1+v) − 1 is v³/16 (short) or 7v⁵/256 (long); the
            // rest sum to less than it over (1 − v).
            let turns_per_v = rc / wavelength_m / (1.0 - v);
            let short = turns_per_v / 16.0 * v.powi(3);
            let long = turns_per_v * 7.0 / 256.0 * v.powi(5);
            let magnitude = if frame.tilted {
                let g = (ch - frame.axis_centre).norm() + frame.axis_spread;
                let k = g * g / 2.0 + e_max / rc;
                2.0 * k + k * k + v + frame.sin2 * (1.0 + v) + 4.0 * g
            } else {
                v + mn.abs()
            };
            (hot, (q, amplitude, phase), [v, short, long, magnitude])
        })
        .collect();
    // Bounds over the hogel: the series' reach, and the sum of magnitudes in the cone margin.
    let mut bound = [0.0f64; 4];
    for (k, (hot, exact, bounds)) in reduced.into_iter().enumerate() {
        let base = k / BLOCK * BLOCK * FIELDS + k % BLOCK;
        for (field, x) in hot.into_iter().enumerate() {
            h.data[base + field * BLOCK] = x;
        }
        h.exact.push(exact);
        for (b, x) in bound.iter_mut().zip(bounds) {
            *b = b.max(x);
        }
    }
    let [v_max, short, long, magnitude] = bound;
    // The truncation budget, at the worst pair of the hogel: 3e-6 turns of phase (2e-5 rad) and
    // 1e-5 of the amplitude (3v²/8 short, 5v³/16 long), inside the stated 1e-4 field error.
    h.series = if v_max <= 0.01 && short <= 3e-6 && 3.0 / 8.0 * v_max * v_max <= 1e-5 {
        SERIES_SHORT
    } else if v_max <= 0.01 && long <= 3e-6 {
        SERIES_LONG
    } else {
        EXACT
    };
    // Each f32 operation and input rounds by at most ε of its magnitude; the margin takes under
    // ten of them, and a factor of 4 covers the products of rounded inputs.
    h.tolerance = (40.0 * EPS32 * magnitude) as f32;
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

/// Per-pixel constants of the loop, and the pixel in f64 for the rare exact decision.
struct Pixel {
    /// e = p − C, |e|², the cone axis a and e·a, in f32.
    ex: f32,
    ey: f32,
    e2: f32,
    ax: f32,
    ay: f32,
    az: f32,
    ea: f32,
    p: Point3<f64>,
    axis: Vector3<f64>,
}

/// Constants of one kernel run.
#[derive(Clone, Copy)]
struct Run {
    sin2: f32,
    cos_max: f64,
    wavenumber: f64,
}

/// The cone test: off, about −z (plane wave), or about a tilted axis (converging wave).
const CONE_OFF: u8 = 0;
const CONE_AXIAL: u8 = 1;
const CONE_TILTED: u8 = 2;

/// How the phase and amplitude are evaluated: the exact forms, or series (short: √(1+v) − 1
/// to v² and (1+v)^−½ to v; long: to v⁴ and v²).
const EXACT: u8 = 0;
const SERIES_SHORT: u8 = 1;
const SERIES_LONG: u8 = 2;

/// The loop's constants for one pixel, splatted.
#[derive(Clone, Copy)]
struct Splat<V> {
    ex: V,
    ey: V,
    e2: V,
    ax: V,
    ay: V,
    az: V,
    ea: V,
    tolerance: V,
    one_m_s2: V,
    m_s2: V,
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

/// v = (r² − r_c²)/r_c² of one vector of pairs.
#[inline(always)]
unsafe fn relative_v<L: Lanes>(block: *const f32, k: &Splat<L::V>) -> L::V {
    unsafe {
        L::fma(
            field!(block, A2X),
            k.ex,
            L::fma(field!(block, A2Y), k.ey, L::mul(field!(block, IRC2), k.e2)),
        )
    }
}

/// The cone margin of one vector of pairs: inside when ≤ 0.
#[inline(always)]
unsafe fn margin<L: Lanes, const CONE: u8>(block: *const f32, v: L::V, k: &Splat<L::V>) -> L::V {
    unsafe {
        if CONE == CONE_AXIAL {
            L::add(v, field!(block, MN))
        } else {
            let gx = L::sub(field!(block, CHX), k.ax);
            let gy = L::sub(field!(block, CHY), k.ay);
            let gz = L::sub(field!(block, CHZ), k.az);
            let q = L::fma(gx, gx, L::fma(gy, gy, L::mul(gz, gz)));
            // κ = 1 − cos∠(d, a) = |ĉ − a|²/2 + (e·a)/r_c; inside when
            // 2κ − κ² + v(1 − sin²θ) − sin²θ ≤ 0.
            let kappa = L::fma(q, L::splat(0.5), L::mul(k.ea, field!(block, IRC)));
            L::fma(
                kappa,
                L::sub(L::splat(2.0), kappa),
                L::fma(v, k.one_m_s2, k.m_s2),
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
        let one = L::splat(1.0);
        let v = relative_v::<L>(block, k);
        let (t2, amp) = if SERIES == SERIES_SHORT {
            // √(1+v) − 1 to v² and (1+v)^−½ to v.
            let g = L::fma(L::splat(-1.0 / 8.0), v, L::splat(0.5));
            let a = field!(block, AMP);
            (
                L::fma(L::mul(field!(block, RCL2), v), g, field!(block, TURNS2)),
                L::fma(L::mul(a, v), L::splat(-0.5), a),
            )
        } else if SERIES == SERIES_LONG {
            // √(1+v) − 1 to v⁴ and (1+v)^−½ to v².
            let g = L::fma(L::splat(-5.0 / 128.0), v, L::splat(1.0 / 16.0));
            let g = L::fma(L::fma(g, v, L::splat(-1.0 / 8.0)), v, L::splat(0.5));
            let b = L::fma(L::fma(L::splat(3.0 / 8.0), v, L::splat(-0.5)), v, one);
            (
                L::fma(L::mul(field!(block, RCL2), v), g, field!(block, TURNS2)),
                L::mul(field!(block, AMP), b),
            )
        } else {
            let s = L::sqrt(L::add(one, v));
            (
                L::fma(
                    field!(block, RCL2),
                    L::div(v, L::add(one, s)),
                    field!(block, TURNS2),
                ),
                L::div(field!(block, AMP), s),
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
        let m = margin::<L, CONE>(block, v, k);
        let mut inside = L::le(m, L::splat(0.0));
        let mut unsure = L::lt(L::abs(m), k.tolerance);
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
            e2: L::splat(px.e2),
            ax: L::splat(px.ax),
            ay: L::splat(px.ay),
            az: L::splat(px.az),
            ea: L::splat(px.ea),
            tolerance: L::splat(h.tolerance),
            one_m_s2: L::splat(1.0 - run.sin2),
            m_s2: L::splat(-run.sin2),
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
            let m = margin::<L, CONE>(block, relative_v::<L>(block, k), k);
            let inside = L::bits(L::le(m, L::splat(0.0)));
            let unsure = L::bits(L::lt(L::abs(m), k.tolerance));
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
        let exact = d.dot(&px.axis) >= run.cos_max * r;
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
    let simd = narrowest(simd, self::simd());
    let v = &lf.views;
    let walk = Walk::new(lf, options);
    let Walk {
        hw, hh, ew, ww, wh, ..
    } = walk;
    let cos = cos_max(wavelength_m, grid.pitch_m);
    let sin2 = 1.0 - cos * cos;
    let tilted = grid.focal_length_m.is_some();
    let cone = match (options.angle_test, tilted) {
        (false, _) => CONE_OFF,
        (true, false) => CONE_AXIAL,
        (true, true) => CONE_TILTED,
    };
    let run = Run {
        sin2: sin2 as f32,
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
            let axis_centre = grid.central_ray(&centre);
            let corners = [(0, 0), (hw - 1, 0), (0, hh - 1), (hw - 1, hh - 1)]
                .map(|(li, lj)| grid.pixel_center(hi * hw + li, hj * hh + lj));
            let frame = HogelFrame {
                centre,
                e_max: corners
                    .iter()
                    .map(|p| (p - centre).norm())
                    .fold(0.0, f64::max),
                // The axis turns monotonically across the hogel: its corners bound the spread;
                // 10 % covers the curvature.
                axis_spread: 1.1
                    * corners
                        .iter()
                        .map(|p| (grid.central_ray(p) - axis_centre).norm())
                        .fold(0.0, f64::max),
                axis_centre,
                sin2,
                tan2: sin2 / (cos * cos),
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
                    let p = grid.pixel_center(hi * hw + li, hj * hh + lj);
                    let axis = grid.central_ray(&p);
                    let e = p - centre;
                    let pixel = Pixel {
                        ex: e.x as f32,
                        ey: e.y as f32,
                        e2: e.norm_squared() as f32,
                        ax: axis.x as f32,
                        ay: axis.y as f32,
                        az: axis.z as f32,
                        ea: e.dot(&axis) as f32,
                        p,
                        axis,
                    };
                    // The window's rows, trimmed to their points; whole rows in a row join up.
                    let (sx, sy) = walk.window_start(li, lj);
                    runs.clear();
                    for y in sy..sy + wh {
                        let (first, end) = points.rows[y as usize];
                        let (lo, hi) = (sx.max(first), (sx + ww).min(end));
                        if lo >= hi {
                            continue;
                        }
                        let start = y * ew + lo;
                        match runs.last_mut() {
                            Some((s, len)) if *s + *len == start => *len += hi - lo,
                            _ => runs.push((start, hi - lo)),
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
