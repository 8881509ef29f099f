//! The lanes the fast kernel computes on: one trait over an f32 vector and its lane mask, with
//! an implementation per instruction set. The kernel is written once against the trait; each
//! implementation's methods are `#[inline(always)]`, so that the kernel, monomorphised and
//! called from a function compiled with that instruction set enabled, becomes one loop of
//! that set's instructions.
//!
//! Safety: the methods of [`Avx2`] and [`Avx512`] execute those instructions; they may only
//! run on a CPU that has them (the caller checks with `is_x86_feature_detected!`).

/// An f32 vector of `N` lanes and its mask.
pub(crate) trait Lanes: Copy {
    /// Lanes per vector.
    const N: usize;
    /// The vector.
    type V: Copy;
    /// A lane mask.
    type M: Copy;
    unsafe fn splat(x: f32) -> Self::V;
    /// `N` values from `p` (unaligned).
    unsafe fn load(p: *const f32) -> Self::V;
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V;
    unsafe fn sub(a: Self::V, b: Self::V) -> Self::V;
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V;
    unsafe fn div(a: Self::V, b: Self::V) -> Self::V;
    unsafe fn sqrt(a: Self::V) -> Self::V;
    /// a·b + c (fused where the instruction set has it).
    unsafe fn fma(a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// Round to the nearest integer (ties to even).
    unsafe fn round(a: Self::V) -> Self::V;
    unsafe fn abs(a: Self::V) -> Self::V;
    /// a ≤ b per lane.
    unsafe fn le(a: Self::V, b: Self::V) -> Self::M;
    /// a < b per lane.
    unsafe fn lt(a: Self::V, b: Self::V) -> Self::M;
    unsafe fn and(a: Self::M, b: Self::M) -> Self::M;
    /// Whether any lane is set.
    unsafe fn any(m: Self::M) -> bool;
    /// The lanes l with lo ≤ l < hi.
    unsafe fn range(lo: usize, hi: usize) -> Self::M;
    /// (sin, cos) of an angle plus q half turns, given (s, c) of the angle and q holding an
    /// integer: both change sign when q is odd.
    unsafe fn add_half_turns(q: Self::V, s: Self::V, c: Self::V) -> (Self::V, Self::V);
    /// `a` where the mask is set, else 0.
    unsafe fn keep(m: Self::M, a: Self::V) -> Self::V;
    /// The mask as bits, lane 0 lowest.
    unsafe fn bits(m: Self::M) -> u32;
    /// The sum of the lanes, in f64.
    unsafe fn sum(a: Self::V) -> f64;
}

/// One lane: plain f32 arithmetic, for CPUs without the vector sets below.
#[derive(Clone, Copy)]
pub(crate) struct Scalar;

impl Lanes for Scalar {
    const N: usize = 1;
    type V = f32;
    type M = bool;
    #[inline(always)]
    unsafe fn splat(x: f32) -> f32 {
        x
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> f32 {
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn add(a: f32, b: f32) -> f32 {
        a + b
    }
    #[inline(always)]
    unsafe fn sub(a: f32, b: f32) -> f32 {
        a - b
    }
    #[inline(always)]
    unsafe fn mul(a: f32, b: f32) -> f32 {
        a * b
    }
    #[inline(always)]
    unsafe fn div(a: f32, b: f32) -> f32 {
        a / b
    }
    #[inline(always)]
    unsafe fn sqrt(a: f32) -> f32 {
        a.sqrt()
    }
    #[inline(always)]
    unsafe fn fma(a: f32, b: f32, c: f32) -> f32 {
        // Unfused: without an FMA unit, mul_add is a slow library call.
        a * b + c
    }
    #[inline(always)]
    unsafe fn round(a: f32) -> f32 {
        a.round_ties_even()
    }
    #[inline(always)]
    unsafe fn abs(a: f32) -> f32 {
        a.abs()
    }
    #[inline(always)]
    unsafe fn le(a: f32, b: f32) -> bool {
        a <= b
    }
    #[inline(always)]
    unsafe fn lt(a: f32, b: f32) -> bool {
        a < b
    }
    #[inline(always)]
    unsafe fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline(always)]
    unsafe fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    unsafe fn range(lo: usize, hi: usize) -> bool {
        lo == 0 && hi > 0
    }
    #[inline(always)]
    unsafe fn add_half_turns(q: f32, s: f32, c: f32) -> (f32, f32) {
        if (q as i32) & 1 == 1 {
            (-s, -c)
        } else {
            (s, c)
        }
    }
    #[inline(always)]
    unsafe fn keep(m: bool, a: f32) -> f32 {
        if m { a } else { 0.0 }
    }
    #[inline(always)]
    unsafe fn bits(m: bool) -> u32 {
        m as u32
    }
    #[inline(always)]
    unsafe fn sum(a: f32) -> f64 {
        a as f64
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::Lanes;
    use std::arch::x86_64::*;

    /// Eight lanes of AVX2 with FMA.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx2;

    impl Lanes for Avx2 {
        const N: usize = 8;
        type V = __m256;
        type M = __m256;
        #[inline(always)]
        unsafe fn splat(x: f32) -> __m256 {
            unsafe { _mm256_set1_ps(x) }
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> __m256 {
            unsafe { _mm256_loadu_ps(p) }
        }
        #[inline(always)]
        unsafe fn add(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_add_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn sub(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_sub_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn mul(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_mul_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn div(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_div_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn sqrt(a: __m256) -> __m256 {
            unsafe { _mm256_sqrt_ps(a) }
        }
        #[inline(always)]
        unsafe fn fma(a: __m256, b: __m256, c: __m256) -> __m256 {
            unsafe { _mm256_fmadd_ps(a, b, c) }
        }
        #[inline(always)]
        unsafe fn round(a: __m256) -> __m256 {
            unsafe { _mm256_round_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(a) }
        }
        #[inline(always)]
        unsafe fn abs(a: __m256) -> __m256 {
            unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), a) }
        }
        #[inline(always)]
        unsafe fn le(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_cmp_ps::<_CMP_LE_OQ>(a, b) }
        }
        #[inline(always)]
        unsafe fn lt(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(a, b) }
        }
        #[inline(always)]
        unsafe fn and(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_and_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn any(m: __m256) -> bool {
            unsafe { _mm256_testz_ps(m, m) == 0 }
        }
        #[inline(always)]
        unsafe fn range(lo: usize, hi: usize) -> __m256 {
            unsafe {
                let lane = _mm256_setr_ps(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0);
                _mm256_and_ps(
                    _mm256_cmp_ps::<_CMP_GE_OQ>(lane, _mm256_set1_ps(lo.min(8) as f32)),
                    _mm256_cmp_ps::<_CMP_LT_OQ>(lane, _mm256_set1_ps(hi.min(8) as f32)),
                )
            }
        }
        #[inline(always)]
        unsafe fn add_half_turns(q: __m256, s: __m256, c: __m256) -> (__m256, __m256) {
            unsafe {
                // Bit 0 of q moved to the sign bit.
                let sign = _mm256_castsi256_ps(_mm256_slli_epi32::<31>(_mm256_cvtps_epi32(q)));
                (_mm256_xor_ps(s, sign), _mm256_xor_ps(c, sign))
            }
        }
        #[inline(always)]
        unsafe fn keep(m: __m256, a: __m256) -> __m256 {
            unsafe { _mm256_and_ps(m, a) }
        }
        #[inline(always)]
        unsafe fn bits(m: __m256) -> u32 {
            unsafe { _mm256_movemask_ps(m) as u32 }
        }
        #[inline(always)]
        unsafe fn sum(a: __m256) -> f64 {
            let mut lanes = [0.0f32; 8];
            unsafe { _mm256_storeu_ps(lanes.as_mut_ptr(), a) };
            lanes.iter().map(|&x| x as f64).sum()
        }
    }

    /// Sixteen lanes of AVX-512 (F and VL).
    #[derive(Clone, Copy)]
    pub(crate) struct Avx512;

    impl Lanes for Avx512 {
        const N: usize = 16;
        type V = __m512;
        type M = __mmask16;
        #[inline(always)]
        unsafe fn splat(x: f32) -> __m512 {
            unsafe { _mm512_set1_ps(x) }
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> __m512 {
            unsafe { _mm512_loadu_ps(p) }
        }
        #[inline(always)]
        unsafe fn add(a: __m512, b: __m512) -> __m512 {
            unsafe { _mm512_add_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn sub(a: __m512, b: __m512) -> __m512 {
            unsafe { _mm512_sub_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn mul(a: __m512, b: __m512) -> __m512 {
            unsafe { _mm512_mul_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn div(a: __m512, b: __m512) -> __m512 {
            unsafe { _mm512_div_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn sqrt(a: __m512) -> __m512 {
            unsafe { _mm512_sqrt_ps(a) }
        }
        #[inline(always)]
        unsafe fn fma(a: __m512, b: __m512, c: __m512) -> __m512 {
            unsafe { _mm512_fmadd_ps(a, b, c) }
        }
        #[inline(always)]
        unsafe fn round(a: __m512) -> __m512 {
            unsafe { _mm512_roundscale_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(a) }
        }
        #[inline(always)]
        unsafe fn abs(a: __m512) -> __m512 {
            unsafe { _mm512_abs_ps(a) }
        }
        #[inline(always)]
        unsafe fn le(a: __m512, b: __m512) -> __mmask16 {
            unsafe { _mm512_cmp_ps_mask::<_CMP_LE_OQ>(a, b) }
        }
        #[inline(always)]
        unsafe fn lt(a: __m512, b: __m512) -> __mmask16 {
            unsafe { _mm512_cmp_ps_mask::<_CMP_LT_OQ>(a, b) }
        }
        #[inline(always)]
        unsafe fn and(a: __mmask16, b: __mmask16) -> __mmask16 {
            a & b
        }
        #[inline(always)]
        unsafe fn any(m: __mmask16) -> bool {
            m != 0
        }
        #[inline(always)]
        unsafe fn range(lo: usize, hi: usize) -> __mmask16 {
            let below = |n: usize| ((1u32 << n.min(16)) - 1) as __mmask16;
            below(hi) & !below(lo)
        }
        #[inline(always)]
        unsafe fn add_half_turns(q: __m512, s: __m512, c: __m512) -> (__m512, __m512) {
            unsafe {
                let sign = _mm512_slli_epi32::<31>(_mm512_cvtps_epi32(q));
                (
                    _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(s), sign)),
                    _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(c), sign)),
                )
            }
        }
        #[inline(always)]
        unsafe fn keep(m: __mmask16, a: __m512) -> __m512 {
            unsafe { _mm512_maskz_mov_ps(m, a) }
        }
        #[inline(always)]
        unsafe fn bits(m: __mmask16) -> u32 {
            m as u32
        }
        #[inline(always)]
        unsafe fn sum(a: __m512) -> f64 {
            let mut lanes = [0.0f32; 16];
            unsafe { _mm512_storeu_ps(lanes.as_mut_ptr(), a) };
            lanes.iter().map(|&x| x as f64).sum()
        }
    }
}

/// Two vectors of `L` as one of twice the lanes. The kernel's chains of dependent operations
/// (the series, then the sin/cos polynomial) are long; doing every operation on two
/// independent vectors in turn gives the CPU twice the independent work per instruction window.
#[derive(Clone, Copy)]
pub(crate) struct Pair<L>(std::marker::PhantomData<L>);

impl<L: Lanes> Lanes for Pair<L> {
    const N: usize = 2 * L::N;
    type V = (L::V, L::V);
    type M = (L::M, L::M);
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self::V {
        unsafe { (L::splat(x), L::splat(x)) }
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self::V {
        unsafe { (L::load(p), L::load(p.add(L::N))) }
    }
    #[inline(always)]
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V {
        unsafe { (L::add(a.0, b.0), L::add(a.1, b.1)) }
    }
    #[inline(always)]
    unsafe fn sub(a: Self::V, b: Self::V) -> Self::V {
        unsafe { (L::sub(a.0, b.0), L::sub(a.1, b.1)) }
    }
    #[inline(always)]
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V {
        unsafe { (L::mul(a.0, b.0), L::mul(a.1, b.1)) }
    }
    #[inline(always)]
    unsafe fn div(a: Self::V, b: Self::V) -> Self::V {
        unsafe { (L::div(a.0, b.0), L::div(a.1, b.1)) }
    }
    #[inline(always)]
    unsafe fn sqrt(a: Self::V) -> Self::V {
        unsafe { (L::sqrt(a.0), L::sqrt(a.1)) }
    }
    #[inline(always)]
    unsafe fn fma(a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        unsafe { (L::fma(a.0, b.0, c.0), L::fma(a.1, b.1, c.1)) }
    }
    #[inline(always)]
    unsafe fn round(a: Self::V) -> Self::V {
        unsafe { (L::round(a.0), L::round(a.1)) }
    }
    #[inline(always)]
    unsafe fn abs(a: Self::V) -> Self::V {
        unsafe { (L::abs(a.0), L::abs(a.1)) }
    }
    #[inline(always)]
    unsafe fn le(a: Self::V, b: Self::V) -> Self::M {
        unsafe { (L::le(a.0, b.0), L::le(a.1, b.1)) }
    }
    #[inline(always)]
    unsafe fn lt(a: Self::V, b: Self::V) -> Self::M {
        unsafe { (L::lt(a.0, b.0), L::lt(a.1, b.1)) }
    }
    #[inline(always)]
    unsafe fn and(a: Self::M, b: Self::M) -> Self::M {
        unsafe { (L::and(a.0, b.0), L::and(a.1, b.1)) }
    }
    #[inline(always)]
    unsafe fn any(m: Self::M) -> bool {
        unsafe { L::any(m.0) | L::any(m.1) }
    }
    #[inline(always)]
    unsafe fn range(lo: usize, hi: usize) -> Self::M {
        unsafe {
            (
                L::range(lo, hi),
                L::range(lo.saturating_sub(L::N), hi.saturating_sub(L::N)),
            )
        }
    }
    #[inline(always)]
    unsafe fn add_half_turns(q: Self::V, s: Self::V, c: Self::V) -> (Self::V, Self::V) {
        unsafe {
            let (s0, c0) = L::add_half_turns(q.0, s.0, c.0);
            let (s1, c1) = L::add_half_turns(q.1, s.1, c.1);
            ((s0, s1), (c0, c1))
        }
    }
    #[inline(always)]
    unsafe fn keep(m: Self::M, a: Self::V) -> Self::V {
        unsafe { (L::keep(m.0, a.0), L::keep(m.1, a.1)) }
    }
    #[inline(always)]
    unsafe fn bits(m: Self::M) -> u32 {
        unsafe { L::bits(m.0) | (L::bits(m.1) << L::N) }
    }
    #[inline(always)]
    unsafe fn sum(a: Self::V) -> f64 {
        unsafe { L::sum(a.0) + L::sum(a.1) }
    }
}
