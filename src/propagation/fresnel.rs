//! The single-FFT Fresnel transform (Goodman, Introduction to Fourier Optics, eq. 4-17), for
//! distances beyond the critical distance N·Δx²/λ where the angular spectrum's band limit
//! starts to discard the spectrum.

use std::f64::consts::PI;
use std::fmt;
use std::sync::Arc;

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use super::fft2::{self, BLOCK, Part, STRIP};
use super::{Grid, Propagation, PropagationError};

/// The single-FFT Fresnel transform over one distance, planned once.
///
/// Goodman's eq. 4-17, sampled: with ξ, η on the source grid and x, y on the output grid,
///
/// U(x, y) = exp(ikz)/(iλz) · exp(iπ(x² + y²)/(λz)) · Δx² ·
///           Σ u(ξ, η) · exp(iπ(ξ² + η²)/(λz)) · exp(−i2π(xξ + yη)/(λz)),
///
/// evaluated with one N × N FFT, N = max(nx, ny) (a rectangular source is zero-padded to a
/// square around its axis), output pitch λ|z|/(N·Δx) on an N × N grid centred like every grid
/// here. The sign convention is the module's (a point source's wave exp(+ikr)/r, whose
/// paraxial form this is); a negative z propagates back and uses the inverse FFT. The
/// prefactor Δx²/(iλz) makes the sum a Riemann sum of the Fresnel integral, so the energy
/// Σ|U|²·Δx_out² equals Σ|u|²·Δx² (Parseval).
#[derive(Clone)]
pub struct Fresnel {
    setup: Propagation,
    n: usize,
    /// Where the source's first column and row go in the N × N square.
    offset: (usize, usize),
    fft: Arc<dyn Fft<f64>>,
    /// Per axis, the source-side factor exp(iπξ²/(λz)) times the centring phase.
    pre: Vec<Complex64>,
    /// Per axis, the output-side factor exp(iπx²/(λz)) times the centring phase.
    post: Vec<Complex64>,
    /// exp(ikz)/(iλz)·Δx².
    scale: Complex64,
    fft_scratch_len: usize,
}

impl fmt::Debug for Fresnel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Fresnel")
            .field("setup", &self.setup)
            .field("output_grid", &self.output_grid())
            .finish_non_exhaustive()
    }
}

/// Preallocated buffers for [`Fresnel::transform_with_scratch`].
#[derive(Debug, Clone, Default)]
pub struct FresnelScratch {
    square: Vec<Complex64>,
    transposed: Vec<Complex64>,
    parts: Vec<Part>,
}

impl Fresnel {
    /// Plan the transform of fields on `setup.grid` over `setup.distance_m` (non-zero).
    pub fn new(setup: &Propagation) -> Result<Self, PropagationError> {
        setup.validate()?;
        if setup.distance_m == 0.0 {
            return Err(PropagationError::FresnelAtZero);
        }
        let grid = setup.grid;
        let n = grid.nx.max(grid.ny);
        let c = n / 2;
        let (lambda, z, dx) = (setup.wavelength_m, setup.distance_m, grid.pitch_m);
        let s = z.signum();
        let dout = lambda * z.abs() / (n as f64 * dx);
        let mut planner = FftPlanner::new();
        let fft = if s > 0.0 {
            planner.plan_fft_forward(n)
        } else {
            planner.plan_fft_inverse(n)
        };
        // exp(−s·i2π(b−c)(a−c)/N) = exp(−s·i2πc²/N)·exp(s·i2πbc/N)·exp(s·i2πac/N)·exp(−s·i2πab/N):
        // the centred DFT is the FFT between two linear phases (angles reduced modulo N).
        let turn = |k: usize| s * 2.0 * PI * ((k * c) % n) as f64 / n as f64;
        let c2 = s * 2.0 * PI * ((c * c) % n) as f64 / n as f64;
        let pre = (0..n)
            .map(|a| {
                let xi = (a as f64 - c as f64) * dx;
                Complex64::from_polar(1.0, PI * xi * xi / (lambda * z) + turn(a))
            })
            .collect();
        let post = (0..n)
            .map(|b| {
                let x = (b as f64 - c as f64) * dout;
                Complex64::from_polar(1.0, PI * x * x / (lambda * z) + turn(b) - c2)
            })
            .collect();
        // exp(ikz) with kz reduced to a fraction of a turn first, for large z/λ.
        let phase = 2.0 * PI * (z / lambda).rem_euclid(1.0);
        let scale =
            Complex64::from_polar(dx * dx / (lambda * z), phase) * Complex64::new(0.0, -1.0);
        let fft_scratch_len = fft.get_inplace_scratch_len();
        Ok(Fresnel {
            setup: *setup,
            n,
            offset: (c - grid.nx / 2, c - grid.ny / 2),
            fft,
            pre,
            post,
            scale,
            fft_scratch_len,
        })
    }

    /// The output grid: N × N, pitch λ|z|/(N·Δx), N = max(nx, ny).
    pub fn output_grid(&self) -> Grid {
        let g = self.setup.grid;
        Grid {
            nx: self.n,
            ny: self.n,
            pitch_m: self.setup.wavelength_m * self.setup.distance_m.abs()
                / (self.n as f64 * g.pitch_m),
        }
    }

    /// Scratch for transforming on all threads of the current rayon pool.
    pub fn scratch(&self) -> FresnelScratch {
        let mut scratch = FresnelScratch {
            parts: vec![Part::default(); fft2::default_parts()],
            ..FresnelScratch::default()
        };
        self.fit(&mut scratch);
        scratch
    }

    fn fit(&self, scratch: &mut FresnelScratch) {
        let zero = Complex64::default();
        scratch.square.resize(self.n * self.n, zero);
        scratch.transposed.resize(self.n * self.n, zero);
        if scratch.parts.is_empty() {
            scratch.parts.push(Part::default());
        }
        for part in &mut scratch.parts {
            part.fit(self.fft_scratch_len, self.n, self.n);
        }
    }

    /// Transform `field` (row-major on the plan's grid) into a new field on
    /// [`Fresnel::output_grid`].
    pub fn transform(&self, field: &[Complex64]) -> Result<Vec<Complex64>, PropagationError> {
        thread_local! {
            // One scratch per thread, kept between calls: a validation transforms thousands
            // of fields of one size, and zeroing two fresh N² buffers each time cost as much
            // as a third of the transform. Busy (a transform waiting in rayon ran another on
            // this thread): a fresh one.
            static SCRATCH: std::cell::RefCell<FresnelScratch> =
                std::cell::RefCell::new(FresnelScratch::default());
        }
        let mut out = vec![Complex64::default(); self.n * self.n];
        SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut scratch) => {
                if scratch.parts.len() < fft2::default_parts() {
                    scratch.parts = vec![Part::default(); fft2::default_parts()];
                }
                self.transform_with_scratch(field, &mut out, &mut scratch)
            }
            Err(_) => self.transform_with_scratch(field, &mut out, &mut self.scratch()),
        })?;
        Ok(out)
    }

    /// Transform `field` into `out` (N × N), using `scratch` for every other buffer.
    pub fn transform_with_scratch(
        &self,
        field: &[Complex64],
        out: &mut [Complex64],
        scratch: &mut FresnelScratch,
    ) -> Result<(), PropagationError> {
        let grid = self.setup.grid;
        grid.check_field(field)?;
        let n = self.n;
        if out.len() != n * n {
            return Err(PropagationError::OutputLength { len: out.len(), n });
        }
        self.fit(scratch);
        let FresnelScratch {
            square,
            transposed,
            parts,
        } = scratch;
        let (ox, oy) = self.offset;
        let (pre, post) = (&self.pre, &self.post);
        // Source rows times exp(iπ(ξ² + η²)/(λz)), placed in the square, row FFTs, as tiles.
        fft2::for_each_block(square, n, BLOCK, parts, |y0, block, part| {
            let buf = &mut part.rows[..block.len()];
            buf.fill(Complex64::default());
            let mut any = false;
            for (i, row) in buf.chunks_exact_mut(n).enumerate() {
                let y = y0 + i;
                if y < oy || y >= oy + grid.ny {
                    continue;
                }
                let src = &field[(y - oy) * grid.nx..][..grid.nx];
                // A dark row stays dark (a sparse field, one hogel of a window, skips most).
                if src.iter().all(|v| v.re == 0.0 && v.im == 0.0) {
                    continue;
                }
                any = true;
                for ((v, &u), &p) in row[ox..ox + grid.nx].iter_mut().zip(src).zip(&pre[ox..]) {
                    *v = u * p * pre[y];
                }
            }
            if any {
                self.fft.process_with_scratch(buf, &mut part.fft);
            }
            fft2::rows_to_tiles(buf, block, n);
        });
        // Column FFTs per strip.
        let square = &*square;
        fft2::for_each_block(transposed, n, STRIP, parts, |kx0, out, part| {
            let strip = &mut part.strip[..out.len()];
            fft2::tiles_to_strip(square, n, n, kx0, strip, n);
            self.fft.process_with_scratch(strip, &mut part.fft);
            fft2::strip_to_tiles(strip, n, n, out);
        });
        // Rows of the output times exp(iπ(x² + y²)/(λz))·exp(ikz)/(iλz)·Δx².
        let transposed = &*transposed;
        fft2::for_each_block(out, n, BLOCK, parts, |y0, rows, _| {
            fft2::tiles_to_rows(transposed, n, n, y0, rows);
            for (i, row) in rows.chunks_exact_mut(n).enumerate() {
                let py = post[y0 + i] * self.scale;
                for (v, &px) in row.iter_mut().zip(post) {
                    *v *= px * py;
                }
            }
        });
        Ok(())
    }
}
