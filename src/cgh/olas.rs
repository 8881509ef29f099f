//! The overlap-add stereogram (OLAS; Padmanaban, Peng and Wetzstein, SIGGRAPH Asia 2019):
//! the light field is rendered at every **hop** of h pixels, each view's elemental image is
//! turned into a **window** of w pixels (the design's hogel, w a multiple of h) by the
//! stereogram's inverse FFT ([`crate::cgh::stereogram`]: the same bins, band and samples),
//! weighted by a Hann window and overlap-added: an inverse short-time Fourier transform.
//! The window sets the angular resolution (w bins across the band) and the hop the spatial
//! one, so that, unlike the stereogram, the hogel size does not trade one for the other.
//!
//! **Geometry.** Hop cell (a, b) covers pixels a·h..(a + 1)·h (and rows likewise); its camera
//! sits at the cell's centre c on the SLM with the stereogram's frustum (the band about the
//! chief ray through c), and its window covers the w pixels centred on c, from
//! a·h + (h − w)/2 (so w − h must be even). Each pixel lies in w/h windows per axis; windows
//! that leave the SLM are cut at its edge.
//!
//! **The sum.** With S_c(x) the stereogram sum of view c (its samples a/r·e^{iφ} on its bins,
//! as [`crate::cgh::stereogram::placed`] places them) and t(x) = sin²(π(x − x₀ + ½)/w) the
//! window across its w pixels,
//! H(x) = R*(x) · Σ_c t_c(x)·S_c(x)·e^{i2π·d_chief,c·(x − c)/λ} / √(Σ_c t_c(x)²),
//! R* eq. 19's conjugate reference (1 under a plane wave). The phases of the views are
//! independent (a view's rays meet other surface points than its neighbours'), so the windows
//! add in power and the normalisation is the root of the window's squares: a surface is as
//! bright as under the stereogram whatever the hop. With h = w every pixel has one window,
//! t/√t² = 1, and OLAS is the stereogram exactly (tested). The sum of squares is separable
//! (the cells form a grid over the SLM), so it is the same for a tile as for the whole SLM,
//! and a tile equals the crop of the whole.
//!
//! [`olas_direct`] evaluates the same sum pixel by pixel; `tests/it/olas.rs` checks the FFT form
//! against it.

use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::FftPlanner;

use super::stereogram::{self, Axis, Compensation, HogelFrame, Placed, Scratch};
use super::{Hologram, PhaseModel, SlmGrid};
use crate::lightfield::{HogelRect, LightField};

/// The window of `w` pixels: sin²(π(n + ½)/w) for n = 0..w (positive everywhere, symmetric).
pub fn window(w: u32) -> Vec<f64> {
    (0..w)
        .map(|n| {
            (std::f64::consts::PI * (n as f64 + 0.5) / w as f64)
                .sin()
                .powi(2)
        })
        .collect()
}

/// One axis of the overlap: the window size, the hop, the cells over the whole SLM.
#[derive(Debug, Clone, Copy)]
struct Overlap {
    window: u32,
    hop: u32,
    cells: u32,
}

impl Overlap {
    /// The first pixel (may be negative) of cell `a`'s window.
    fn first(&self, a: u32) -> i64 {
        a as i64 * self.hop as i64 + (self.hop as i64 - self.window as i64) / 2
    }

    /// Σ_c t_c(i)² at pixel `i`, over every cell of the SLM.
    fn squares(&self, t: &[f64], i: u32) -> f64 {
        (0..self.cells)
            .filter_map(|a| {
                let n = i as i64 - self.first(a);
                (0..self.window as i64)
                    .contains(&n)
                    .then(|| t[n as usize].powi(2))
            })
            .sum()
    }
}

/// The geometry both forms share: the output pixels, the two axes' overlaps and windows.
struct Frame {
    out: HogelRect,
    x: Overlap,
    y: Overlap,
    tx: Vec<f64>,
    ty: Vec<f64>,
    /// 1/√(Σ t²) per output column and row.
    norm_x: Vec<f64>,
    norm_y: Vec<f64>,
    /// The window's width (m) when each sample is scaled for its depth.
    depth_scale_m: Option<f64>,
}

impl Frame {
    fn new(
        lf: &LightField,
        grid: &SlmGrid,
        window_px: (u32, u32),
        within: Option<HogelRect>,
        depth_scaled: bool,
    ) -> Frame {
        let v = &lf.views;
        let hop = (v.hogel_px.x, v.hogel_px.y);
        let x = Overlap {
            window: window_px.0,
            hop: hop.0,
            cells: grid.pixels.x / hop.0,
        };
        let y = Overlap {
            window: window_px.1,
            hop: hop.1,
            cells: grid.pixels.y / hop.1,
        };
        let out = within.unwrap_or(HogelRect {
            x0: 0,
            y0: 0,
            width: grid.pixels.x,
            height: grid.pixels.y,
        });
        let (tx, ty) = (window(x.window), window(y.window));
        let norm = |o: &Overlap, t: &[f64], from: u32, n: u32| -> Vec<f64> {
            (from..from + n)
                .map(|i| 1.0 / o.squares(t, i).sqrt())
                .collect()
        };
        Frame {
            depth_scale_m: depth_scaled.then_some(window_px.0 as f64 * grid.pitch_m),
            norm_x: norm(&x, &tx, out.x0, out.width),
            norm_y: norm(&y, &ty, out.y0, out.height),
            out,
            x,
            y,
            tx,
            ty,
        }
    }

    /// The part of a window starting at `first` (`len` pixels) inside output span
    /// `from..from + n`: (offset in the window, output index, count).
    fn span(first: i64, len: u32, from: u32, n: u32) -> Option<(usize, usize, usize)> {
        let lo = first.max(from as i64);
        let hi = (first + len as i64).min(from as i64 + n as i64);
        (lo < hi).then(|| {
            (
                (lo - first) as usize,
                (lo - from as i64) as usize,
                (hi - lo) as usize,
            )
        })
    }

    /// The stereogram frame of view `n` (cell (a, b)): its centre, chief ray and bins.
    fn hogel(
        &self,
        lf: &LightField,
        grid: &SlmGrid,
        n: usize,
        bins: (u32, u32),
        l: f64,
    ) -> HogelFrame {
        let (a, b) = lf.views.hogels[n];
        HogelFrame {
            depth_scale_m: self.depth_scale_m,
            ..HogelFrame::new(
                grid,
                (a * self.x.hop, b * self.y.hop),
                (self.x.hop, self.y.hop),
                bins,
                l,
            )
        }
    }
}

/// OLAS of `lf` (views on the hop grid) at one wavelength, windows of `window_px`, over the
/// pixels `within` (default: the whole SLM); `depth_scaled`: each sample's amplitude times
/// w/√(λr) (`olas/depth-scaled`, [`HogelFrame::depth_scale_m`]).
pub fn olas(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    window_px: (u32, u32),
    within: Option<HogelRect>,
    depth_scaled: bool,
) -> Hologram {
    let f = Frame::new(lf, grid, window_px, within, depth_scaled);
    let (w, h) = window_px;
    let (ew, eh) = (lf.views.elemental_px.x, lf.views.elemental_px.y);
    let bins = (w.max(ew), h.max(eh));
    let mut planner = FftPlanner::new();
    let fft_x = planner.plan_fft_inverse(bins.0 as usize);
    let fft_y = planner.plan_fft_inverse(bins.1 as usize);
    let (axis_x, axis_y) = (Axis::new(bins.0, w), Axis::new(bins.1, h));
    let out = f.out;
    let mut field = vec![Complex64::default(); (out.width * out.height) as usize];
    // Cell rows one after another (their windows overlap), the cells of a row in parallel.
    let rows = lf.views.hogels.chunk_by(|p, q| p.1 == q.1);
    let mut start = 0;
    for row in rows {
        let views = start..start + row.len();
        start += row.len();
        let blocks: Vec<Option<Block>> = views
            .into_par_iter()
            .map_init(
                || Scratch::new(&axis_x, &axis_y, [&fft_x, &fft_y]),
                |scratch, n| {
                    let (a, b) = lf.views.hogels[n];
                    let sx = Frame::span(f.x.first(a), w, out.x0, out.width)?;
                    let sy = Frame::span(f.y.first(b), h, out.y0, out.height)?;
                    let frame = f.hogel(lf, grid, n, bins, wavelength_m);
                    let samples = stereogram::placed(lf, n, &frame, phases, Compensation::Plain);
                    let sums = stereogram::transform(
                        scratch,
                        &samples,
                        [&axis_x, &axis_y],
                        [&fft_x, &fft_y],
                    );
                    Some(weighted(&f, grid, &frame, (a, b), sums, (sx, sy)))
                },
            )
            .collect();
        for block in blocks.into_iter().flatten() {
            block.add_to(&mut field, out.width as usize);
        }
    }
    finish(&f, grid, field, wavelength_m)
}

/// One window's contribution to the output, already weighted.
struct Block {
    /// Output column and row of its first value, its width.
    at: (usize, usize),
    width: usize,
    values: Vec<Complex64>,
}

impl Block {
    fn add_to(&self, field: &mut [Complex64], stride: usize) {
        for (r, row) in self.values.chunks(self.width).enumerate() {
            let o = (self.at.1 + r) * stride + self.at.0;
            for (t, v) in field[o..o + self.width].iter_mut().zip(row) {
                *t += v;
            }
        }
    }
}

/// Window `sums` (w×h, row-major) of cell (a, b), weighted by the window, the chief wave and
/// the normalisation, cut to the output.
fn weighted(
    f: &Frame,
    grid: &SlmGrid,
    frame: &HogelFrame,
    (a, b): (u32, u32),
    sums: Vec<Complex64>,
    ((ox, outx, nx), (oy, outy, ny)): ((usize, usize, usize), (usize, usize, usize)),
) -> Block {
    let (w, h) = (f.x.window, f.y.window);
    let (wave_x, wave_y) = frame.chief_waves(grid, (f.x.first(a), f.y.first(b)), (w, h));
    let col: Vec<Complex64> = (0..nx)
        .map(|i| wave_x[ox + i] * (f.tx[ox + i] * f.norm_x[outx + i]))
        .collect();
    let mut values = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let rw = wave_y[oy + j] * (f.ty[oy + j] * f.norm_y[outy + j]);
        let src = &sums[(oy + j) * w as usize + ox..][..nx];
        values.extend(src.iter().zip(&col).map(|(s, c)| s * c * rw));
    }
    Block {
        at: (outx, outy),
        width: nx,
        values,
    }
}

/// The overlap-added field times eq. 19's conjugate reference, per pixel.
fn finish(f: &Frame, grid: &SlmGrid, field: Vec<Complex64>, l: f64) -> Hologram {
    let mut h = Hologram::over(f.out, l, field);
    stereogram::times_conjugate_reference(grid, &mut h);
    h
}

/// The direct-sum twin of [`olas`]: per output pixel, the sum over the windows that cover it
/// of t·S_c(x)·e^{i2π·d_chief·(x − c)/λ}, S_c summed sample by sample at its bin's frequency,
/// divided by √(Σ t²), times R*. Slow (samples × pixels × windows), obviously the formula.
pub fn olas_direct(
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
    window_px: (u32, u32),
    within: Option<HogelRect>,
    depth_scaled: bool,
) -> Hologram {
    let f = Frame::new(lf, grid, window_px, within, depth_scaled);
    let (w, h) = window_px;
    let (ew, eh) = (lf.views.elemental_px.x, lf.views.elemental_px.y);
    let bins = (w.max(ew), h.max(eh));
    let tau = std::f64::consts::TAU;
    let cells: Vec<(HogelFrame, Vec<Placed>)> = (0..lf.views.views.len())
        .into_par_iter()
        .map(|n| {
            let frame = f.hogel(lf, grid, n, bins, wavelength_m);
            let samples = stereogram::placed(lf, n, &frame, phases, Compensation::Plain);
            (frame, samples)
        })
        .collect();
    let out = f.out;
    let field: Vec<Complex64> = (0..out.width * out.height)
        .into_par_iter()
        .map(|k| {
            let (i, j) = (out.x0 + k % out.width, out.y0 + k / out.width);
            let p = grid.pixel_center(i, j);
            let mut sum = Complex64::default();
            for (n, (frame, samples)) in cells.iter().enumerate() {
                let (a, b) = lf.views.hogels[n];
                let (ni, nj) = (i as i64 - f.x.first(a), j as i64 - f.y.first(b));
                if !(0..w as i64).contains(&ni) || !(0..h as i64).contains(&nj) {
                    continue;
                }
                let (dx, dy) = (p.x - frame.centre.x, p.y - frame.centre.y);
                let s: Complex64 = samples
                    .iter()
                    .map(|s| {
                        let gx = frame.bin_frequency(s.bin.0, bins.0);
                        let gy = frame.bin_frequency(s.bin.1, bins.1);
                        s.value * Complex64::from_polar(1.0, tau * (gx * dx + gy * dy))
                    })
                    .sum();
                let chief = tau * (frame.chief.0 * dx + frame.chief.1 * dy) / wavelength_m;
                sum += s * Complex64::from_polar(f.tx[ni as usize] * f.ty[nj as usize], chief);
            }
            let norm = f.norm_x[(i - out.x0) as usize] * f.norm_y[(j - out.y0) as usize];
            sum * norm * grid.conjugate_reference(&p, wavelength_m)
        })
        .collect();
    Hologram::over(out, wavelength_m, field)
}
