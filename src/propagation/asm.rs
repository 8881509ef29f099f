//! Band-limited angular spectrum propagation (Matsushima and Shimobaba 2009, "Band-limited
//! angular spectrum method for numerical simulation of free-space propagation in far and near
//! fields", Opt. Express 17(22)).

use std::fmt;
use std::sync::Arc;

use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::{Fft, FftPlanner};

use super::fft2::{self, BLOCK, Part, STRIP};
use super::{Grid, MAX_BYTES, Padding, Propagation, PropagationError};

/// Band-limited angular spectrum propagation over one distance, planned once.
///
/// u(z) = IFFT[ FFT[u(0)] · H ], on the grid zero-padded to 2nx × 2ny by default
/// ([`Padding`]), then cropped back to nx × ny. The transfer function is eq. 5 of the paper
/// times its band limit (eqs. 13 and 22):
///
/// H(fx, fy) = exp(i2πz·sqrt(1/λ² − fx² − fy²)) · rect(fx / 2f_x,lim) · rect(fy / 2f_y,lim),
/// f_lim = 1/(λ·sqrt((2Δf·z)² + 1)), Δf = 1/(M·Δx) with M the padded size,
///
/// and H = 0 where 1/λ² − fx² − fy² ≤ 0 (evanescent waves are dropped).
///
/// Sign convention: the FFT is exp(−i2π f x) forward, so a plane wave exp(i(kx·x + ky·y))
/// propagating by +z gains exp(+i·kz·z) with kz = 2π·sqrt(1/λ² − fx² − fy²) (time dependence
/// exp(−iωt)); a negative z propagates back, and forward then back returns the field wherever
/// its spectrum lies inside the band limit. Normalisation: the 1/(M_x·M_y) of the inverse FFT
/// is folded into H, so the result is the physical field (z = 0 returns the input up to the
/// dropped evanescent part) and, for a spectrum inside the band limit without padding, the
/// energy Σ|u|²Δx² is unchanged.
#[derive(Clone)]
pub struct AngularSpectrum {
    setup: Propagation,
    padding: Padding,
    /// The padded width and height.
    mx: usize,
    my: usize,
    row_forward: Arc<dyn Fft<f64>>,
    row_inverse: Arc<dyn Fft<f64>>,
    column_forward: Arc<dyn Fft<f64>>,
    column_inverse: Arc<dyn Fft<f64>>,
    /// H on the quarter of the spectrum with non-negative frequencies, which holds all of it
    /// (H depends on fx² and fy² only): column-major, `h[fold(kx)·hy + fold(ky)]` with
    /// fold(k) = min(k, M − k) and `hy` = my/2 + 1. Read once per call, it is a quarter of
    /// the memory traffic a full H would be.
    h: Vec<Complex64>,
    hy: usize,
    /// Whether H has a non-zero value in folded column fold(kx).
    live: Vec<bool>,
    fft_scratch_len: usize,
}

impl fmt::Debug for AngularSpectrum {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("AngularSpectrum")
            .field("setup", &self.setup)
            .field("padding", &self.padding)
            .field("padded", &(self.mx, self.my))
            .finish_non_exhaustive()
    }
}

/// Preallocated buffers for [`AngularSpectrum::propagate_with_scratch`]: the row FFTs and
/// the spectrum in tiles, and each part's rows, strip and FFT scratch. Make one per worker
/// (rayon's `map_init`) and reuse it.
#[derive(Debug, Clone, Default)]
pub struct AsmScratch {
    /// The ny rows after their FFT, in row-block-major tiles (padded plans only: without
    /// padding the field itself holds them).
    rows: Vec<Complex64>,
    /// The ny rows of the spectrum after the column pass, in strip-major tiles.
    spectrum: Vec<Complex64>,
    parts: Vec<Part>,
}

impl AngularSpectrum {
    /// Plan the propagation of fields on `setup.grid` by `setup.distance_m`: FFT plans (the
    /// fastest RustFFT has for this CPU) and the band-limited transfer function.
    pub fn new(setup: &Propagation, padding: Padding) -> Result<Self, PropagationError> {
        setup.validate()?;
        let grid = setup.grid;
        let bytes = Self::memory_bytes(&grid, padding);
        if bytes > MAX_BYTES as f64 {
            return Err(PropagationError::TooMuchMemory {
                nx: grid.nx,
                ny: grid.ny,
                gib: bytes / (1u64 << 30) as f64,
            });
        }
        let (mx, my) = match padding {
            Padding::Double => (2 * grid.nx, 2 * grid.ny),
            Padding::None => (grid.nx, grid.ny),
        };
        let mut planner = FftPlanner::new();
        let row_forward = planner.plan_fft_forward(mx);
        let row_inverse = planner.plan_fft_inverse(mx);
        let column_forward = planner.plan_fft_forward(my);
        let column_inverse = planner.plan_fft_inverse(my);
        let fft_scratch_len = [&row_forward, &row_inverse, &column_forward, &column_inverse]
            .iter()
            .map(|p| {
                p.get_inplace_scratch_len()
                    .max(p.get_outofplace_scratch_len())
            })
            .max()
            .unwrap_or(0);
        let (hx, hy) = (mx / 2 + 1, my / 2 + 1);
        let (lambda, z, dx) = (setup.wavelength_m, setup.distance_m, grid.pitch_m);
        let (dfx, dfy) = (1.0 / (mx as f64 * dx), 1.0 / (my as f64 * dx));
        // Eq. 13 (and eq. 22 for y): the band limit.
        let limit = |df: f64| 1.0 / (lambda * ((2.0 * df * z).powi(2) + 1.0).sqrt());
        let (fx_lim, fy_lim) = (limit(dfx), limit(dfy));
        let norm = 1.0 / (mx as f64 * my as f64);
        let inv_lambda2 = 1.0 / (lambda * lambda);
        let mut h = vec![Complex64::default(); hx * hy];
        h.par_chunks_mut(hy).enumerate().for_each(|(kx, column)| {
            let fx = kx as f64 * dfx;
            if fx >= fx_lim {
                return;
            }
            for (ky, v) in column.iter_mut().enumerate() {
                let fy = ky as f64 * dfy;
                let arg = inv_lambda2 - fx * fx - fy * fy;
                if fy < fy_lim && arg > 0.0 {
                    // Eq. 5: exp(i·2π·z·sqrt(1/λ² − fx² − fy²)).
                    *v = Complex64::from_polar(norm, 2.0 * std::f64::consts::PI * z * arg.sqrt());
                }
            }
        });
        let live = h
            .chunks_exact(hy)
            .map(|c| c.iter().any(|v| *v != Complex64::default()))
            .collect();
        Ok(AngularSpectrum {
            setup: *setup,
            padding,
            mx,
            my,
            row_forward,
            row_inverse,
            column_forward,
            column_inverse,
            h,
            hy,
            live,
            fft_scratch_len,
        })
    }

    /// The memory (bytes) a plan and one scratch take on `grid`, with the field itself: the
    /// transfer function, the padded rows and the spectrum, 16 bytes a sample. Counted in
    /// `f64` so that no size overflows.
    pub fn memory_bytes(grid: &Grid, padding: Padding) -> f64 {
        let (nx, ny) = (grid.nx as f64, grid.ny as f64);
        let (mx, my) = match padding {
            Padding::Double => (2.0 * nx, 2.0 * ny),
            Padding::None => (nx, ny),
        };
        let rows = if padding == Padding::None {
            0.0
        } else {
            ny * mx
        };
        16.0 * (nx * ny + rows + ny * mx + (mx / 2.0 + 1.0) * (my / 2.0 + 1.0))
    }

    /// The propagation this plan was built for.
    pub fn setup(&self) -> &Propagation {
        &self.setup
    }

    /// The padding this plan was built with.
    pub fn padding(&self) -> Padding {
        self.padding
    }

    /// The band limit f_lim = 1/(λ·sqrt((2Δf·z)² + 1)) along x and y (1/m), eq. 13.
    pub fn band_limit_per_m(&self) -> [f64; 2] {
        let (lambda, z, dx) = (
            self.setup.wavelength_m,
            self.setup.distance_m,
            self.setup.grid.pitch_m,
        );
        let limit = |m: usize| {
            let df = 1.0 / (m as f64 * dx);
            1.0 / (lambda * ((2.0 * df * z).powi(2) + 1.0).sqrt())
        };
        [limit(self.mx), limit(self.my)]
    }

    /// Scratch for propagating on all threads of the current rayon pool.
    pub fn scratch(&self) -> AsmScratch {
        self.scratch_in_parts(fft2::default_parts())
    }

    /// Scratch for propagating on the calling thread only, for callers that run many
    /// propagations in parallel themselves (one scratch per worker with `map_init`).
    pub fn scratch_single_thread(&self) -> AsmScratch {
        self.scratch_in_parts(1)
    }

    fn scratch_in_parts(&self, parts: usize) -> AsmScratch {
        let mut scratch = AsmScratch {
            parts: vec![Part::default(); parts.max(1)],
            ..AsmScratch::default()
        };
        self.fit(&mut scratch);
        scratch
    }

    /// Size `scratch` for this plan; a scratch this plan made is already the right size.
    fn fit(&self, scratch: &mut AsmScratch) {
        let n = self.setup.grid.ny * self.mx;
        let zero = Complex64::default();
        let padded = self.padding != Padding::None;
        scratch.rows.resize(if padded { n } else { 0 }, zero);
        scratch.spectrum.resize(n, zero);
        if scratch.parts.is_empty() {
            scratch.parts.push(Part::default());
        }
        for part in &mut scratch.parts {
            part.fit(self.fft_scratch_len, self.mx, self.my);
        }
    }

    /// Propagate `field` (row-major on the plan's grid) into a new field on the same grid.
    pub fn propagate(&self, field: &[Complex64]) -> Result<Vec<Complex64>, PropagationError> {
        let mut out = field.to_vec();
        let mut scratch = self.scratch();
        self.propagate_with_scratch(&mut out, &mut scratch)?;
        Ok(out)
    }

    /// Propagate `field` in place, using `scratch` (from [`AngularSpectrum::scratch`] or
    /// [`AngularSpectrum::scratch_single_thread`]) for every buffer: no allocation when the
    /// scratch came from this plan. The work is split into the scratch's parts, run in
    /// parallel on the current rayon pool.
    pub fn propagate_with_scratch(
        &self,
        field: &mut [Complex64],
        scratch: &mut AsmScratch,
    ) -> Result<(), PropagationError> {
        let grid = self.setup.grid;
        grid.check_field(field)?;
        self.fit(scratch);
        let (nx, ny, mx, my) = (grid.nx, grid.ny, self.mx, self.my);
        let AsmScratch {
            rows,
            spectrum,
            parts,
        } = scratch;

        // 1. Per block of rows: row FFTs (of the zero-padded rows), written back as tiles.
        let tiles: &[Complex64] = match self.padding {
            Padding::None => {
                // The field's own memory holds the tiles: each block reads only its rows.
                fft2::for_each_block(field, mx, BLOCK, parts, |_, block, part| {
                    let buf = &mut part.rows[..block.len()];
                    // Out of place: the FFT reads the field's rows (and may clobber them).
                    for (row, out) in block.chunks_exact_mut(mx).zip(buf.chunks_exact_mut(mx)) {
                        self.row_forward
                            .process_outofplace_with_scratch(row, out, &mut part.fft);
                    }
                    fft2::rows_to_tiles(buf, block, mx);
                });
                field
            }
            Padding::Double => {
                let input = &*field;
                fft2::for_each_block(rows, mx, BLOCK, parts, |y0, block, part| {
                    let buf = &mut part.rows[..block.len()];
                    for (i, row) in buf.chunks_exact_mut(mx).enumerate() {
                        row[..nx].copy_from_slice(&input[(y0 + i) * nx..][..nx]);
                        row[nx..].fill(Complex64::default());
                    }
                    self.row_forward.process_with_scratch(buf, &mut part.fft);
                    fft2::rows_to_tiles(buf, block, mx);
                });
                rows
            }
        };

        // 2. Per strip of columns: column FFTs, ×H, inverse column FFTs, as tiles.
        let (h, hy) = (&self.h, self.hy);
        fft2::for_each_block(spectrum, ny, STRIP, parts, |kx0, out, part| {
            let b = out.len() / ny;
            if !(kx0..kx0 + b).any(|kx| self.live[kx.min(mx - kx)]) {
                out.fill(Complex64::default());
                return;
            }
            let strip = &mut part.strip[..b * my];
            fft2::tiles_to_strip(tiles, ny, mx, kx0, strip, my);
            self.column_forward
                .process_with_scratch(strip, &mut part.fft);
            for (j, column) in strip.chunks_exact_mut(my).enumerate() {
                let kx = kx0 + j;
                let hc = &h[kx.min(mx - kx) * hy..][..hy];
                let (low, high) = column.split_at_mut(hy);
                for (v, t) in low.iter_mut().zip(hc) {
                    *v *= t;
                }
                // ky > my/2 holds the negative frequencies: fold(ky) = my − ky runs down.
                for (v, t) in high.iter_mut().zip(hc[1..=my - hy].iter().rev()) {
                    *v *= t;
                }
            }
            self.column_inverse
                .process_with_scratch(strip, &mut part.fft);
            fft2::strip_to_tiles(strip, my, ny, out);
        });

        // 3. Per block of output rows: gather from the tiles, inverse row FFTs, crop.
        let spectrum = &*spectrum;
        match self.padding {
            Padding::None => {
                fft2::for_each_block(field, mx, BLOCK, parts, |y0, out, part| {
                    fft2::tiles_to_rows(spectrum, ny, mx, y0, out);
                    self.row_inverse.process_with_scratch(out, &mut part.fft);
                });
            }
            Padding::Double => {
                fft2::for_each_block(field, nx, BLOCK, parts, |y0, out, part| {
                    let rr = out.len() / nx;
                    let buf = &mut part.rows[..rr * mx];
                    fft2::tiles_to_rows(spectrum, ny, mx, y0, buf);
                    self.row_inverse.process_with_scratch(buf, &mut part.fft);
                    for (o, row) in out.chunks_exact_mut(nx).zip(buf.chunks_exact(mx)) {
                        o.copy_from_slice(&row[..nx]);
                    }
                });
            }
        }
        Ok(())
    }
}
