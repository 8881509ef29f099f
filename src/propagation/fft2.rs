//! The parallel, cache- and TLB-friendly pieces the 2-D transforms are built from.
//!
//! A 2-D FFT of an array of `ny` rows by `mx` columns (the columns padded to `my` ≥ ny with
//! zeros) runs in three passes over memory, each touching it in contiguous tiles of
//! `BLOCK` rows × `STRIP` columns (1 KiB), never in single values a row apart:
//! 1. per block of `BLOCK` rows: copy the rows into a buffer, row FFTs there, and write
//!    them back in *row-block-major* tiles, `[block][strip][row][column]`;
//! 2. per strip of `STRIP` columns: gather the strip's tile from every row block into a
//!    column-major buffer (zero-filling rows `ny..my`), column FFTs there while it sits in
//!    L2, and whatever the caller does to the spectrum (×H, inverse column FFTs), then write
//!    it out in *strip-major* tiles, `[strip][block][row][column]`, keeping rows `..ny`;
//! 3. per block of output rows: gather the block's tile from every strip into rows
//!    (`STRIP` contiguous values at a time) and finish them (inverse row FFTs, crop).
//!
//! The spectrum is never transposed back on its own, and each pass writes one contiguous
//! region per task, so the passes are safe Rust over `par_chunks_mut`. Work is split into a
//! fixed number of parts, each with its own preallocated scratch, so a pass allocates
//! nothing; rayon balances the parts over its threads.

use num_complex::Complex64;
use rayon::prelude::*;

/// Columns per strip: 8 columns of 2048 complex f64 values are 256 KiB, which stays in a
/// core's L2 through the forward FFT, the multiply and the inverse FFT of the strip.
pub(crate) const STRIP: usize = 8;
/// Rows per block: a tile of 8 × 8 complex f64 values is 1 KiB of contiguous memory.
pub(crate) const BLOCK: usize = 8;

/// The scratch of one part of a pass.
#[derive(Debug, Clone, Default)]
pub(crate) struct Part {
    /// Scratch of the FFT plans (the longest `get_inplace_scratch_len` of them).
    pub fft: Vec<Complex64>,
    /// `BLOCK` rows of the (padded) width.
    pub rows: Vec<Complex64>,
    /// `STRIP` columns of the (padded) height, column-major.
    pub strip: Vec<Complex64>,
}

impl Part {
    /// Size the buffers for rows of `mx` and columns of `my` values.
    pub fn fit(&mut self, fft: usize, mx: usize, my: usize) {
        let zero = Complex64::default();
        self.fft.resize(fft, zero);
        self.rows.resize(BLOCK * mx, zero);
        self.strip.resize(STRIP * my, zero);
    }
}

/// The number of parts to split a pass into on the current rayon pool: a few per thread,
/// so that a thread slowed by another process does not hold up the pass.
pub(crate) fn default_parts() -> usize {
    4 * rayon::current_num_threads()
}

/// Split `data`, a sequence of units of `unit` values, into blocks of `per_block` units (the
/// last one shorter), the blocks into at most `parts.len()` contiguous parts, and call
/// `f(first_unit, block, part)` on every block, parts in parallel. Every block but the last
/// starts at a multiple of `per_block` units.
pub(crate) fn for_each_block<F>(
    data: &mut [Complex64],
    unit: usize,
    per_block: usize,
    parts: &mut [Part],
    f: F,
) where
    F: Fn(usize, &mut [Complex64], &mut Part) + Sync,
{
    let units = data.len() / unit;
    if units == 0 {
        return;
    }
    let per_block = per_block.clamp(1, units);
    let blocks = units.div_ceil(per_block);
    let per_part = blocks.div_ceil(parts.len().max(1)) * per_block;
    data.par_chunks_mut(per_part * unit)
        .zip(parts.par_iter_mut())
        .enumerate()
        .for_each(|(p, (chunk, part))| {
            for (b, block) in chunk.chunks_mut(per_block * unit).enumerate() {
                f(p * per_part + b * per_block, block, part);
            }
        });
}

/// The columns of strip `kx0 / STRIP` in an array `width` wide.
fn strip_width(kx0: usize, width: usize) -> usize {
    STRIP.min(width - kx0)
}

/// Pass 1's output: `rows` (`rr` rows of `width`, row-major) as the row block's tiles in
/// `block` (`[strip][row][column]`).
pub(crate) fn rows_to_tiles(rows: &[Complex64], block: &mut [Complex64], width: usize) {
    let rr = rows.len() / width;
    for kx0 in (0..width).step_by(STRIP) {
        let bs = strip_width(kx0, width);
        let tile = &mut block[kx0 * rr..][..rr * bs];
        for (t, row) in tile.chunks_exact_mut(bs).zip(rows.chunks_exact(width)) {
            t.copy_from_slice(&row[kx0..kx0 + bs]);
        }
    }
}

/// Pass 2's input: the strip of columns starting at `kx0` of the row-block-major array
/// `tiles` (`rows` rows of `width`), column-major into `strip` (columns of `len` ≥ rows
/// values; rows past `rows` are zero).
pub(crate) fn tiles_to_strip(
    tiles: &[Complex64],
    rows: usize,
    width: usize,
    kx0: usize,
    strip: &mut [Complex64],
    len: usize,
) {
    let bs = strip_width(kx0, width);
    for y0 in (0..rows).step_by(BLOCK) {
        let rr = BLOCK.min(rows - y0);
        let tile = &tiles[y0 * width + kx0 * rr..][..rr * bs];
        for (i, t) in tile.chunks_exact(bs).enumerate() {
            for (j, &v) in t.iter().enumerate() {
                strip[j * len + y0 + i] = v;
            }
        }
    }
    for column in strip.chunks_exact_mut(len).take(bs) {
        column[rows..].fill(Complex64::default());
    }
}

/// Pass 2's output: the first `rows` rows of `strip` (columns of `len` values) as the strip's
/// tiles in `out` (`[block][row][column]`, `rows` × the strip's width).
pub(crate) fn strip_to_tiles(strip: &[Complex64], len: usize, rows: usize, out: &mut [Complex64]) {
    let bs = out.len() / rows;
    for y0 in (0..rows).step_by(BLOCK) {
        let rr = BLOCK.min(rows - y0);
        let tile = &mut out[y0 * bs..][..rr * bs];
        for (i, t) in tile.chunks_exact_mut(bs).enumerate() {
            for (j, v) in t.iter_mut().enumerate() {
                *v = strip[j * len + y0 + i];
            }
        }
    }
}

/// Pass 3's input: rows `y0..` of the strip-major array `tiles` (`rows` rows of `width`)
/// into `out`, row-major (`out.len() / width` rows).
pub(crate) fn tiles_to_rows(
    tiles: &[Complex64],
    rows: usize,
    width: usize,
    y0: usize,
    out: &mut [Complex64],
) {
    let rr = out.len() / width;
    for kx0 in (0..width).step_by(STRIP) {
        let bs = strip_width(kx0, width);
        let tile = &tiles[kx0 * rows + y0 * bs..][..rr * bs];
        for (row, t) in out.chunks_exact_mut(width).zip(tile.chunks_exact(bs)) {
            row[kx0..kx0 + bs].copy_from_slice(t);
        }
    }
}
