//! Image-quality metrics for reconstructed focal stacks: PSNR, SSIM, the width of a
//! reconstructed point's main lobe, the energy that lands outside the expected image, and the
//! positions of aliased copies.
//!
//! Conventions, fixed here for every function below:
//! - An [`Image`] is an intensity image (|E|², not amplitude): row-major, `width × height`,
//!   every value finite and non-negative. Pixel (x, y) is `data[y·width + x]`; positions are in
//!   pixels from the centre of pixel (0, 0), lengths in metres where a pitch is given.
//! - **Peak.** PSNR's peak and SSIM's dynamic range L are, unless the caller passes
//!   [`PeakValue::Explicit`], the maximum of the *reference* image (for a focal stack, of the
//!   whole reference stack), never of the test image, so the figure does not move when only the
//!   test changes.
//! - **Infinity.** Identical images have infinite PSNR: the functions return `f64::INFINITY`.
//!   JSON has no infinity, so the serialized comparison writes it as the string `"inf"` (and
//!   reads it back); print it with [`crate::format::db`], or cap it with [`capped_db`] where a finite
//!   number is needed (a chart axis).
//! - **Gain.** Reconstructions differ from their reference by an arbitrary global intensity
//!   scale (laser power, normalisation of the propagation). [`least_squares_gain`] is the g that
//!   minimises Σ(g·t − r)²; compare [`scale_to_reference`]'s output to remove the scale.
//! - **Resolution.** Eq. 25's Δx = z0·λ/w_s (and eq. 26's Δp) is the distance from the peak of
//!   the reconstructed point's sinc² to its first zero (the Rayleigh criterion, see
//!   `paper/NOTES.md`): half of [`LobeWidth::first_null_width_px`], reported directly as
//!   [`AxisWidth::peak_to_null_m`]. The full width at half maximum of the same sinc² is
//!   0.886·Δx; it is *not* the quantity eq. 25 gives.
//! - **Aliasing.** Aliased copies of a point at depth z0 repeat every Δs = z0·λ/Δp (sec. 7.4);
//!   [`find_peaks_1d`] / [`find_peaks`] and [`mean_spacing`] measure that spacing.
//!
//! The core does no I/O: everything takes values and returns values.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Bad input to a metric: the field it came from and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct MetricsError {
    /// The argument or field, e.g. `data`, `pitch_m`, `rect`.
    pub field: &'static str,
    /// What is wrong with it, phrased so the caller knows what to change.
    pub reason: String,
}

impl MetricsError {
    /// An error for `field`.
    pub fn new(field: &'static str, reason: impl Into<String>) -> Self {
        MetricsError {
            field,
            reason: reason.into(),
        }
    }
}

/// A row-major intensity image; every value is finite and non-negative.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    width: usize,
    height: usize,
    data: Vec<f64>,
}

impl Image {
    /// An image of `width × height` pixels from row-major `data`, refused (naming `width`,
    /// `height` or `data`) if a side is zero, the length is wrong, or a value is negative or
    /// not finite.
    pub fn new(width: usize, height: usize, data: Vec<f64>) -> Result<Self, MetricsError> {
        if width == 0 {
            return Err(MetricsError::new("width", "is 0; an image needs pixels"));
        }
        if height == 0 {
            return Err(MetricsError::new("height", "is 0; an image needs pixels"));
        }
        let n = width
            .checked_mul(height)
            .ok_or_else(|| MetricsError::new("width", format!("{width}x{height} overflows")))?;
        if data.len() != n {
            return Err(MetricsError::new(
                "data",
                format!(
                    "holds {} values but a {width}x{height} image needs {n}",
                    data.len()
                ),
            ));
        }
        if let Some(i) = data.iter().position(|v| !v.is_finite() || *v < 0.0) {
            return Err(MetricsError::new(
                "data",
                format!(
                    "pixel ({}, {}) is {}; an intensity must be finite and non-negative",
                    i % width,
                    i / width,
                    data[i]
                ),
            ));
        }
        Ok(Image {
            width,
            height,
            data,
        })
    }

    /// An image whose pixel (x, y) is `f(x, y)`, validated as by [`Image::new`].
    pub fn from_fn(
        width: usize,
        height: usize,
        f: impl Fn(usize, usize) -> f64,
    ) -> Result<Self, MetricsError> {
        let data = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| f(x, y))
            .collect();
        Image::new(width, height, data)
    }

    /// Pixels across.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Pixels down.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The row-major values.
    pub fn data(&self) -> &[f64] {
        &self.data
    }

    /// The row-major values, by value.
    pub fn into_data(self) -> Vec<f64> {
        self.data
    }

    /// Pixel (x, y); panics outside the image.
    pub fn get(&self, x: usize, y: usize) -> f64 {
        assert!(x < self.width && y < self.height, "pixel outside the image");
        self.data[y * self.width + x]
    }

    /// Row `y`.
    pub fn row(&self, y: usize) -> &[f64] {
        &self.data[y * self.width..(y + 1) * self.width]
    }

    /// Column `x`, copied.
    pub fn column(&self, x: usize) -> Vec<f64> {
        (0..self.height).map(|y| self.get(x, y)).collect()
    }

    /// The largest value.
    pub fn max(&self) -> f64 {
        self.data.iter().copied().fold(0.0, f64::max)
    }

    /// Σ of all values (the image's energy, for an intensity image).
    pub fn sum(&self) -> f64 {
        self.data.iter().sum()
    }

    /// This image times `gain` (finite, ≥ 0), refused naming `gain` otherwise.
    pub fn scaled(&self, gain: f64) -> Result<Image, MetricsError> {
        if !gain.is_finite() || gain < 0.0 {
            return Err(MetricsError::new(
                "gain",
                format!("is {gain}; it must be finite and non-negative"),
            ));
        }
        Ok(Image {
            width: self.width,
            height: self.height,
            data: self.data.iter().map(|v| v * gain).collect(),
        })
    }

    fn dims(&self) -> String {
        format!("{}x{}", self.width, self.height)
    }
}

/// Refuse a test image whose size differs from the reference's.
fn same_size(test: &Image, reference: &Image) -> Result<(), MetricsError> {
    if test.width != reference.width || test.height != reference.height {
        return Err(MetricsError::new(
            "test",
            format!(
                "is {} but the reference is {}; compare images of the same size",
                test.dims(),
                reference.dims()
            ),
        ));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// PSNR and gain
// ---------------------------------------------------------------------------------------------

/// Which value PSNR's peak and SSIM's dynamic range L take.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PeakValue {
    /// The maximum of the reference image (of the whole reference stack for a focal stack).
    #[default]
    ReferenceMax,
    /// A fixed value (finite, > 0), e.g. 1.0 for images normalised to [0, 1].
    Explicit(f64),
}

impl PeakValue {
    /// The peak for a reference whose maximum is `reference_max`.
    fn resolve(self, reference_max: f64) -> Result<f64, MetricsError> {
        match self {
            PeakValue::ReferenceMax if reference_max > 0.0 => Ok(reference_max),
            PeakValue::ReferenceMax => Err(MetricsError::new(
                "reference",
                "is all zero, so its peak is 0 and PSNR/SSIM are undefined; pass an explicit peak",
            )),
            PeakValue::Explicit(p) if p.is_finite() && p > 0.0 => Ok(p),
            PeakValue::Explicit(p) => Err(MetricsError::new(
                "peak",
                format!("is {p}; an explicit peak must be finite and positive"),
            )),
        }
    }
}

/// Mean squared error (1/N)·Σ(t − r)² between a test image and a reference of the same size.
pub fn mse(test: &Image, reference: &Image) -> Result<f64, MetricsError> {
    same_size(test, reference)?;
    Ok(sum_sq_diff(&test.data, &reference.data) / test.data.len() as f64)
}

fn sum_sq_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// PSNR in dB from an MSE and a peak: 10·log10(peak² / mse); `f64::INFINITY` when mse = 0.
pub fn psnr_from_mse(mse: f64, peak: f64) -> f64 {
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (peak * peak / mse).log10()
    }
}

/// PSNR in dB of `test` against `reference`: 10·log10(peak² / MSE), the peak by `peak` (by
/// default the reference's maximum). Identical images give `f64::INFINITY`; see [`crate::format::db`].
/// No gain is applied: pass [`scale_to_reference`]'s output to remove a global scale.
pub fn psnr(test: &Image, reference: &Image, peak: PeakValue) -> Result<f64, MetricsError> {
    let m = mse(test, reference)?;
    let p = peak.resolve(reference.max())?;
    Ok(psnr_from_mse(m, p))
}

/// A dB figure capped at `cap_db`, for consumers that need a finite number (chart axes).
pub fn capped_db(db: f64, cap_db: f64) -> f64 {
    db.min(cap_db)
}

/// The least-squares gain g = Σ t·r / Σ t², which minimises Σ(g·t − r)²: the global intensity
/// scale that best maps `test` onto `reference`. Refused (naming `test`) if the test image is
/// all zero.
pub fn least_squares_gain(test: &Image, reference: &Image) -> Result<f64, MetricsError> {
    same_size(test, reference)?;
    gain_of(
        test.data
            .iter()
            .zip(&reference.data)
            .map(|(t, r)| t * r)
            .sum(),
        test.data.iter().map(|t| t * t).sum(),
    )
}

fn gain_of(tr: f64, tt: f64) -> Result<f64, MetricsError> {
    if tt > 0.0 {
        Ok(tr / tt)
    } else {
        Err(MetricsError::new(
            "test",
            "is all zero: no gain maps it onto the reference",
        ))
    }
}

/// `test` times its [`least_squares_gain`] onto `reference`, ready to compare with it.
pub fn scale_to_reference(test: &Image, reference: &Image) -> Result<Image, MetricsError> {
    let g = least_squares_gain(test, reference)?;
    test.scaled(g)
}

// ---------------------------------------------------------------------------------------------
// SSIM
// ---------------------------------------------------------------------------------------------

/// SSIM's window side (pixels).
pub const SSIM_WINDOW: usize = 11;
/// SSIM's Gaussian σ (pixels).
pub const SSIM_SIGMA: f64 = 1.5;
/// SSIM's K1: C1 = (K1·L)².
pub const SSIM_K1: f64 = 0.01;
/// SSIM's K2: C2 = (K2·L)².
pub const SSIM_K2: f64 = 0.03;

/// The 1-D Gaussian taps, σ = 1.5, normalised to sum 1; the 2-D window is their outer product.
fn gaussian_taps() -> [f64; SSIM_WINDOW] {
    let c = (SSIM_WINDOW / 2) as f64;
    let mut w = [0.0; SSIM_WINDOW];
    for (k, v) in w.iter_mut().enumerate() {
        let d = k as f64 - c;
        *v = (-d * d / (2.0 * SSIM_SIGMA * SSIM_SIGMA)).exp();
    }
    let s: f64 = w.iter().sum();
    w.iter_mut().for_each(|v| *v /= s);
    w
}

/// SSIM of one window from its weighted moments (Wang et al. 2004, eq. 13).
fn ssim_of(mx: f64, my: f64, vx: f64, vy: f64, cxy: f64, c1: f64, c2: f64) -> f64 {
    ((2.0 * mx * my + c1) * (2.0 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2))
}

/// Check the sizes and resolve L; returns (L, output width, output height).
fn ssim_setup(
    test: &Image,
    reference: &Image,
    peak: PeakValue,
) -> Result<(f64, usize, usize), MetricsError> {
    same_size(test, reference)?;
    for (field, px) in [("width", reference.width), ("height", reference.height)] {
        if px < SSIM_WINDOW {
            return Err(MetricsError::new(
                field,
                format!("is {px} px; SSIM's window needs at least {SSIM_WINDOW}"),
            ));
        }
    }
    let l = peak.resolve(reference.max())?;
    Ok((
        l,
        reference.width - SSIM_WINDOW + 1,
        reference.height - SSIM_WINDOW + 1,
    ))
}

/// Mean SSIM (Wang et al. 2004) of `test` against `reference`: Gaussian window 11×11 with
/// σ = 1.5 (normalised), K1 = 0.01, K2 = 0.03, dynamic range L by `peak` (by default the
/// reference's maximum), averaged over the valid region (window centres at least 5 px from
/// every edge: (W−10)·(H−10) values). Weighted, not sample, (co)variances; no downsampling.
/// SSIM is symmetric in its two images for a fixed L. Images must be at least 11×11.
///
/// Filters separably (rows, then columns), rows in parallel.
pub fn ssim(test: &Image, reference: &Image, peak: PeakValue) -> Result<f64, MetricsError> {
    let (l, ow, oh) = ssim_setup(test, reference, peak)?;
    Ok(ssim_sum(test, reference, l) / (ow * oh) as f64)
}

/// Σ of the SSIM map over the valid region, with dynamic range `l` (sizes already checked).
fn ssim_sum(x: &Image, y: &Image, l: f64) -> f64 {
    let w = gaussian_taps();
    let (width, height) = (x.width, x.height);
    let ow = width - SSIM_WINDOW + 1;
    let oh = height - SSIM_WINDOW + 1;
    let c1 = (SSIM_K1 * l).powi(2);
    let c2 = (SSIM_K2 * l).powi(2);
    // Centre both images on their global means: (co)variances do not change, and E[x²] − μ²
    // no longer cancels catastrophically on a bright image with little contrast.
    let ax = x.sum() / x.data.len() as f64;
    let ay = y.sum() / y.data.len() as f64;

    // Horizontal pass: per input row, the windowed sums of x', y', x'², y'², x'y'.
    let mut rows = vec![[0.0f64; 5]; height * ow];
    rows.par_chunks_mut(ow).enumerate().for_each(|(r, out)| {
        let xr = x.row(r);
        let yr = y.row(r);
        for (i, o) in out.iter_mut().enumerate() {
            let mut acc = [0.0; 5];
            for (k, wk) in w.iter().enumerate() {
                let a = xr[i + k] - ax;
                let b = yr[i + k] - ay;
                acc[0] += wk * a;
                acc[1] += wk * b;
                acc[2] += wk * a * a;
                acc[3] += wk * b * b;
                acc[4] += wk * a * b;
            }
            *o = acc;
        }
    });

    // Vertical pass and the map, per output row; one accumulator row per worker.
    let row_sums: Vec<f64> = (0..oh)
        .into_par_iter()
        .map_init(
            || vec![[0.0f64; 5]; ow],
            |acc, r| {
                acc.iter_mut().for_each(|a| *a = [0.0; 5]);
                for (k, wk) in w.iter().enumerate() {
                    let src = &rows[(r + k) * ow..(r + k + 1) * ow];
                    for (a, s) in acc.iter_mut().zip(src) {
                        for c in 0..5 {
                            a[c] += wk * s[c];
                        }
                    }
                }
                acc.iter()
                    .map(|m| {
                        let vx = (m[2] - m[0] * m[0]).max(0.0);
                        let vy = (m[3] - m[1] * m[1]).max(0.0);
                        let cxy = m[4] - m[0] * m[1];
                        ssim_of(m[0] + ax, m[1] + ay, vx, vy, cxy, c1, c2)
                    })
                    .sum()
            },
        )
        .collect();
    // Summed in a fixed order so the result does not depend on how rayon split the work.
    row_sums.iter().sum()
}

/// The slow, obviously-right twin of [`ssim`]: for every valid window centre, the 2-D weighted
/// mean, then the weighted (co)variances as sums of products of deviations from it. Same
/// conventions and errors; O(N·121). For tests.
pub fn ssim_direct(test: &Image, reference: &Image, peak: PeakValue) -> Result<f64, MetricsError> {
    let (l, ow, oh) = ssim_setup(test, reference, peak)?;
    let w = gaussian_taps();
    let c1 = (SSIM_K1 * l).powi(2);
    let c2 = (SSIM_K2 * l).powi(2);
    let mut total = 0.0;
    for oy in 0..oh {
        for ox in 0..ow {
            let window = || {
                (0..SSIM_WINDOW).flat_map(move |j| {
                    (0..SSIM_WINDOW).map(move |i| {
                        (
                            w[i] * w[j],
                            test.get(ox + i, oy + j),
                            reference.get(ox + i, oy + j),
                        )
                    })
                })
            };
            let mx: f64 = window().map(|(g, a, _)| g * a).sum();
            let my: f64 = window().map(|(g, _, b)| g * b).sum();
            let vx: f64 = window().map(|(g, a, _)| g * (a - mx) * (a - mx)).sum();
            let vy: f64 = window().map(|(g, _, b)| g * (b - my) * (b - my)).sum();
            let cxy: f64 = window().map(|(g, a, b)| g * (a - mx) * (b - my)).sum();
            total += ssim_of(mx, my, vx, vy, cxy, c1, c2);
        }
    }
    Ok(total / (ow * oh) as f64)
}

// ---------------------------------------------------------------------------------------------
// Focal stacks
// ---------------------------------------------------------------------------------------------

/// One image of a focal stack and the depth it is focused at.
#[derive(Debug, Clone, PartialEq)]
pub struct FocalSlice {
    /// Focus depth (m), in whatever frame the reconstruction uses; both stacks compared must
    /// use the same one.
    pub focus_depth_m: f64,
    /// The intensity seen when focused there.
    pub image: Image,
}

/// Images of one reconstruction focused at a list of depths; all the same size.
#[derive(Debug, Clone, PartialEq)]
pub struct FocalStack {
    slices: Vec<FocalSlice>,
}

impl FocalStack {
    /// A stack from its slices, refused if it is empty (`slices`), a depth is not finite
    /// (`focus_depth_m`), or the images differ in size (`image`).
    pub fn new(slices: Vec<FocalSlice>) -> Result<Self, MetricsError> {
        let Some(first) = slices.first() else {
            return Err(MetricsError::new(
                "slices",
                "is empty; a focal stack needs an image",
            ));
        };
        let (w, h) = (first.image.width, first.image.height);
        for (i, s) in slices.iter().enumerate() {
            if !s.focus_depth_m.is_finite() {
                return Err(MetricsError::new(
                    "focus_depth_m",
                    format!("of slice {i} is {}; it must be finite", s.focus_depth_m),
                ));
            }
            if s.image.width != w || s.image.height != h {
                return Err(MetricsError::new(
                    "image",
                    format!(
                        "of slice {i} is {} but slice 0 is {w}x{h}; a stack's images share a size",
                        s.image.dims()
                    ),
                ));
            }
        }
        Ok(FocalStack { slices })
    }

    /// The slices, in the order given.
    pub fn slices(&self) -> &[FocalSlice] {
        &self.slices
    }

    /// The focus depths (m).
    pub fn depths_m(&self) -> Vec<f64> {
        self.slices.iter().map(|s| s.focus_depth_m).collect()
    }

    /// The largest value over all slices.
    pub fn max(&self) -> f64 {
        self.slices
            .iter()
            .map(|s| s.image.max())
            .fold(0.0, f64::max)
    }
}

/// How the test stack's global intensity scale is treated before comparing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gain {
    /// Compare as given (gain 1).
    AsIs,
    /// One least-squares gain Σt·r/Σt² fitted over the whole stack (not per depth, which would
    /// hide errors in how intensity is distributed between depths).
    #[default]
    LeastSquares,
}

/// Options of [`compare_focal_stacks`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CompareOptions {
    /// PSNR's peak and SSIM's L; by default the maximum over the whole reference stack, the
    /// same for every depth so that the per-depth figures share one scale.
    pub peak: PeakValue,
    /// Whether to fit the test's global scale first; by default one least-squares gain.
    pub gain: Gain,
}

/// The scores at one focus depth. Field names are CSV headers and JSON keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DepthScore {
    /// Focus depth (m).
    pub focus_depth_m: f64,
    /// MSE after the gain.
    pub mse: f64,
    /// PSNR (dB) against the stack's peak; `"inf"` in JSON when the images are identical.
    #[serde(with = "db_serde")]
    pub psnr_db: f64,
    /// Mean SSIM with L = the stack's peak.
    pub ssim: f64,
}

/// The scores over the whole stack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OverallScore {
    /// Number of depths.
    pub depths: usize,
    /// The peak used for PSNR and as SSIM's L.
    pub peak: f64,
    /// The gain applied to the test stack (1 for [`Gain::AsIs`]).
    pub gain: f64,
    /// Mean of the per-depth MSEs.
    pub mean_mse: f64,
    /// 10·log10(peak² / mean MSE): from the mean MSE, not the mean of the per-depth dB.
    #[serde(with = "db_serde")]
    pub psnr_db: f64,
    /// Mean of the per-depth SSIMs.
    pub ssim: f64,
}

/// A test focal stack scored against a reference: per depth and overall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StackComparison {
    /// One row per depth, in the stacks' order (the CSV rows).
    pub per_depth: Vec<DepthScore>,
    /// The whole stack.
    pub overall: OverallScore,
}

/// Score `test` against `reference`: both must have the same depths (to 1e-9 relative) and
/// image size. Applies the gain (by default one least-squares gain over the stack), then per
/// depth the MSE, PSNR and mean SSIM with one peak for the whole stack (by default the
/// reference stack's maximum); overall, PSNR from the mean MSE and the mean SSIM.
pub fn compare_focal_stacks(
    test: &FocalStack,
    reference: &FocalStack,
    options: CompareOptions,
) -> Result<StackComparison, MetricsError> {
    if test.slices.len() != reference.slices.len() {
        return Err(MetricsError::new(
            "test",
            format!(
                "has {} depths but the reference has {}",
                test.slices.len(),
                reference.slices.len()
            ),
        ));
    }
    for (i, (t, r)) in test.slices.iter().zip(&reference.slices).enumerate() {
        let (a, b) = (t.focus_depth_m, r.focus_depth_m);
        if (a - b).abs() > 1e-9 * a.abs().max(b.abs()) {
            return Err(MetricsError::new(
                "focus_depth_m",
                format!("test slice {i} is focused at {a} m but the reference slice at {b} m"),
            ));
        }
        same_size(&t.image, &r.image)?;
    }
    let peak = options.peak.resolve(reference.max())?;
    let gain = match options.gain {
        Gain::AsIs => 1.0,
        Gain::LeastSquares => {
            let (mut tr, mut tt) = (0.0, 0.0);
            for (t, r) in test.slices.iter().zip(&reference.slices) {
                for (a, b) in t.image.data.iter().zip(&r.image.data) {
                    tr += a * b;
                    tt += a * a;
                }
            }
            gain_of(tr, tt)?
        }
    };
    let mut per_depth = Vec::with_capacity(test.slices.len());
    for (t, r) in test.slices.iter().zip(&reference.slices) {
        let scaled = t.image.scaled(gain)?;
        let m = mse(&scaled, &r.image)?;
        per_depth.push(DepthScore {
            focus_depth_m: r.focus_depth_m,
            mse: m,
            psnr_db: psnr_from_mse(m, peak),
            ssim: ssim(&scaled, &r.image, PeakValue::Explicit(peak))?,
        });
    }
    let n = per_depth.len() as f64;
    let mean_mse = per_depth.iter().map(|d| d.mse).sum::<f64>() / n;
    let overall = OverallScore {
        depths: per_depth.len(),
        peak,
        gain,
        mean_mse,
        psnr_db: psnr_from_mse(mean_mse, peak),
        ssim: per_depth.iter().map(|d| d.ssim).sum::<f64>() / n,
    };
    Ok(StackComparison { per_depth, overall })
}

/// Serde for dB figures that may be +∞: a number, or the string `"inf"` (JSON has no infinity;
/// serde_json would write `null`). Reads numbers and `"inf"` / `"+inf"` / `"infinity"`.
pub mod db_serde {
    use serde::de::{self, Visitor};
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if *v == f64::INFINITY {
            s.serialize_str("inf")
        } else {
            s.serialize_f64(*v)
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        struct Db;
        impl Visitor<'_> for Db {
            type Value = f64;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number of dB or \"inf\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
                Ok(v)
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
                Ok(v as f64)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
                Ok(v as f64)
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
                match v.to_ascii_lowercase().as_str() {
                    "inf" | "+inf" | "infinity" | "+infinity" => Ok(f64::INFINITY),
                    _ => v
                        .parse()
                        .map_err(|_| E::invalid_value(de::Unexpected::Str(v), &self)),
                }
            }
        }
        d.deserialize_any(Db)
    }
}

// ---------------------------------------------------------------------------------------------
// Main-lobe width of a reconstructed point
// ---------------------------------------------------------------------------------------------

/// Widths of the main lobe of a 1-D intensity profile through its peak, in samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LobeWidth {
    /// Index of the peak sample (the first maximum).
    pub peak_index: usize,
    /// Full width at half maximum (relative to zero, no background subtracted), the half-max
    /// crossings located by linear interpolation between samples. For sinc², 0.886·Δx (eq. 25).
    pub fwhm_px: f64,
    /// Distance between the first minima on either side of the peak (null to null), each
    /// located by the vertex of the parabola through the minimum sample and its neighbours.
    /// For sinc²((x − x0)/Δx) it is 2·Δx: twice eq. 25's (or 26's) resolution. `None` if the
    /// profile is still falling when it reaches an edge on either side.
    pub first_null_width_px: Option<f64>,
}

fn check_profile(profile: &[f64]) -> Result<(usize, f64), MetricsError> {
    if profile.len() < 3 {
        return Err(MetricsError::new(
            "profile",
            format!("has {} samples; a lobe needs at least 3", profile.len()),
        ));
    }
    if let Some(i) = profile.iter().position(|v| !v.is_finite() || *v < 0.0) {
        return Err(MetricsError::new(
            "profile",
            format!(
                "sample {i} is {}; an intensity must be finite and non-negative",
                profile[i]
            ),
        ));
    }
    let (mut p, mut m) = (0, profile[0]);
    for (i, v) in profile.iter().enumerate() {
        if *v > m {
            (p, m) = (i, *v);
        }
    }
    if m <= 0.0 {
        return Err(MetricsError::new(
            "profile",
            "is all zero: there is no peak",
        ));
    }
    Ok((p, m))
}

/// Sub-pixel offset (in [−0.5, 0.5]) of the vertex of the parabola through (−1, a), (0, b),
/// (1, c); 0 when the three are collinear.
fn parabola_vertex(a: f64, b: f64, c: f64) -> f64 {
    let d = a - 2.0 * b + c;
    if d == 0.0 {
        0.0
    } else {
        (0.5 * (a - c) / d).clamp(-0.5, 0.5)
    }
}

/// The main-lobe widths of a 1-D intensity profile: the FWHM (always; refused naming `profile`
/// if the half maximum is not reached before an edge) and the first-null width (when both
/// first minima lie inside the profile). See [`LobeWidth`] for which matches eq. 25.
pub fn lobe_width_1d(profile: &[f64]) -> Result<LobeWidth, MetricsError> {
    let (p, m) = check_profile(profile)?;
    let half = 0.5 * m;
    let n = profile.len();

    let mut i = p;
    while i > 0 && profile[i - 1] >= half {
        i -= 1;
    }
    if i == 0 {
        return Err(MetricsError::new(
            "profile",
            "does not fall to half its maximum left of the peak: the lobe is clipped by the edge",
        ));
    }
    let left = (i - 1) as f64 + (half - profile[i - 1]) / (profile[i] - profile[i - 1]);
    let mut j = p;
    while j + 1 < n && profile[j + 1] >= half {
        j += 1;
    }
    if j + 1 == n {
        return Err(MetricsError::new(
            "profile",
            "does not fall to half its maximum right of the peak: the lobe is clipped by the edge",
        ));
    }
    let right = j as f64 + (profile[j] - half) / (profile[j] - profile[j + 1]);

    // First minima: walk outward while the profile keeps falling.
    let mut a = p;
    while a > 0 && profile[a - 1] < profile[a] {
        a -= 1;
    }
    let mut b = p;
    while b + 1 < n && profile[b + 1] < profile[b] {
        b += 1;
    }
    let first_null_width_px = if a > 0 && b + 1 < n {
        let la = a as f64 + parabola_vertex(profile[a - 1], profile[a], profile[a + 1]);
        let lb = b as f64 + parabola_vertex(profile[b - 1], profile[b], profile[b + 1]);
        Some(lb - la)
    } else {
        None
    };
    Ok(LobeWidth {
        peak_index: p,
        fwhm_px: right - left,
        first_null_width_px,
    })
}

/// The widths of a reconstructed point along one axis, in pixels and metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxisWidth {
    /// Full width at half maximum (px). For sinc², 0.886·Δx of eq. 25.
    pub fwhm_px: f64,
    /// Full width at half maximum (m).
    pub fwhm_m: f64,
    /// Null-to-null width of the main lobe (px); `None` if a first minimum is off the image.
    pub first_null_width_px: Option<f64>,
    /// Null-to-null width (m): 2·Δx for sinc².
    pub first_null_width_m: Option<f64>,
    /// Half the null-to-null width (m): the peak-to-first-zero distance, the quantity eq. 25
    /// (Δx = z0·λ/w_s) and eq. 26 (Δx = Δp) predict.
    pub peak_to_null_m: Option<f64>,
}

impl AxisWidth {
    fn from_lobe(l: LobeWidth, pitch_m: f64) -> Self {
        AxisWidth {
            fwhm_px: l.fwhm_px,
            fwhm_m: l.fwhm_px * pitch_m,
            first_null_width_px: l.first_null_width_px,
            first_null_width_m: l.first_null_width_px.map(|w| w * pitch_m),
            peak_to_null_m: l.first_null_width_px.map(|w| 0.5 * w * pitch_m),
        }
    }
}

/// The main lobe of a reconstructed point, through its brightest pixel along x and y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpotSize {
    /// Column of the brightest pixel (the first, in raster order).
    pub peak_x: usize,
    /// Row of the brightest pixel.
    pub peak_y: usize,
    /// Widths along x (the row through the peak).
    pub x: AxisWidth,
    /// Widths along y (the column through the peak).
    pub y: AxisWidth,
}

/// The main-lobe widths of the point reconstructed in `image`, whose square pixels are
/// `pitch_m` apart: [`lobe_width_1d`] of the row and of the column through the brightest
/// pixel. For a separable point-spread function (a rectangular aperture) the profiles through
/// the peak pixel have the lobe's widths even when the true peak is between pixels.
pub fn spot_size(image: &Image, pitch_m: f64) -> Result<SpotSize, MetricsError> {
    if !pitch_m.is_finite() || pitch_m <= 0.0 {
        return Err(MetricsError::new(
            "pitch_m",
            format!("is {pitch_m}; the pixel pitch must be finite and positive"),
        ));
    }
    let m = image.max();
    if m <= 0.0 {
        return Err(MetricsError::new("image", "is all zero: there is no point"));
    }
    let i = image
        .data
        .iter()
        .position(|v| *v == m)
        .expect("the maximum is one of the values");
    let (px, py) = (i % image.width, i / image.width);
    let x = lobe_width_1d(image.row(py)).map_err(|e| {
        MetricsError::new("image", format!("row {py} through the peak {}", e.reason))
    })?;
    let y = lobe_width_1d(&image.column(px)).map_err(|e| {
        MetricsError::new(
            "image",
            format!("column {px} through the peak {}", e.reason),
        )
    })?;
    Ok(SpotSize {
        peak_x: px,
        peak_y: py,
        x: AxisWidth::from_lobe(x, pitch_m),
        y: AxisWidth::from_lobe(y, pitch_m),
    })
}

// ---------------------------------------------------------------------------------------------
// Energy outside the expected image
// ---------------------------------------------------------------------------------------------

/// A rectangle of pixels: columns `x .. x + width`, rows `y .. y + height`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct PixelRect {
    /// First column.
    pub x: usize,
    /// First row.
    pub y: usize,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

fn total_energy(image: &Image) -> Result<f64, MetricsError> {
    let e = image.sum();
    if e > 0.0 {
        Ok(e)
    } else {
        Err(MetricsError::new(
            "image",
            "is all zero: the fraction outside is undefined",
        ))
    }
}

/// The fraction of the image's energy (Σ intensity) that falls outside `rect`, where the image
/// should be: energy lost to aliasing, clipping or stray light. Refused naming `rect` if the
/// rectangle is empty or leaves the image, `image` if it holds no energy.
pub fn energy_outside_rect(image: &Image, rect: PixelRect) -> Result<f64, MetricsError> {
    let fits = rect.width > 0
        && rect.height > 0
        && rect
            .x
            .checked_add(rect.width)
            .is_some_and(|e| e <= image.width)
        && rect
            .y
            .checked_add(rect.height)
            .is_some_and(|e| e <= image.height);
    if !fits {
        return Err(MetricsError::new(
            "rect",
            format!(
                "{}x{} at ({}, {}) is empty or leaves the {} image",
                rect.width,
                rect.height,
                rect.x,
                rect.y,
                image.dims()
            ),
        ));
    }
    let total = total_energy(image)?;
    let inside: f64 = (rect.y..rect.y + rect.height)
        .map(|r| {
            image.row(r)[rect.x..rect.x + rect.width]
                .iter()
                .sum::<f64>()
        })
        .sum();
    Ok(((total - inside) / total).clamp(0.0, 1.0))
}

/// The fraction of the image's energy outside `mask` (row-major, `true` where the image should
/// be, one entry per pixel). Refused naming `mask` if its length is wrong, `image` if the image
/// holds no energy.
pub fn energy_outside_mask(image: &Image, mask: &[bool]) -> Result<f64, MetricsError> {
    if mask.len() != image.data.len() {
        return Err(MetricsError::new(
            "mask",
            format!(
                "has {} entries but the {} image has {} pixels",
                mask.len(),
                image.dims(),
                image.data.len()
            ),
        ));
    }
    let total = total_energy(image)?;
    let outside: f64 = image
        .data
        .iter()
        .zip(mask)
        .filter(|(_, m)| !**m)
        .map(|(v, _)| v)
        .sum();
    Ok(outside / total)
}

// ---------------------------------------------------------------------------------------------
// Peaks of aliased copies
// ---------------------------------------------------------------------------------------------

/// A local maximum of an image.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LocalMax {
    /// Sub-pixel column (parabolic vertex along x through the maximum pixel).
    pub x_px: f64,
    /// Sub-pixel row (parabolic vertex along y).
    pub y_px: f64,
    /// The maximum pixel's value.
    pub value: f64,
}

fn check_fraction(min_fraction: f64) -> Result<(), MetricsError> {
    if min_fraction > 0.0 && min_fraction <= 1.0 {
        Ok(())
    } else {
        Err(MetricsError::new(
            "min_fraction",
            format!("is {min_fraction}; it must lie in (0, 1] (a fraction of the peak)"),
        ))
    }
}

/// Sub-pixel positions of the local maxima of a 1-D profile at or above `min_fraction` of its
/// maximum, in increasing order. A maximum is an interior sample greater than the sample before
/// it and not less than the one after (so a two-sample plateau counts once); edge samples are
/// never maxima (their position cannot be located). Positions are parabolic vertices.
pub fn find_peaks_1d(profile: &[f64], min_fraction: f64) -> Result<Vec<f64>, MetricsError> {
    check_fraction(min_fraction)?;
    let (_, m) = check_profile(profile)?;
    let floor = min_fraction * m;
    Ok(profile
        .windows(3)
        .enumerate()
        .filter(|(_, w)| w[1] >= floor && w[1] > w[0] && w[1] >= w[2])
        .map(|(i, w)| (i + 1) as f64 + parabola_vertex(w[0], w[1], w[2]))
        .collect())
}

/// The local maxima of `image` at or above `min_fraction` of its maximum, brightest first
/// (ties in raster order): interior pixels greater than their 8-neighbours that come earlier in
/// raster order and not less than those after (a plateau of two counts once). Positions are
/// parabolic vertices along x and y. Used to find the aliased copies of a point (sec. 7.4),
/// which repeat every Δs = z0·λ/Δp.
pub fn find_peaks(image: &Image, min_fraction: f64) -> Result<Vec<LocalMax>, MetricsError> {
    check_fraction(min_fraction)?;
    let m = image.max();
    if m <= 0.0 {
        return Err(MetricsError::new(
            "image",
            "is all zero: there are no peaks",
        ));
    }
    let floor = min_fraction * m;
    let (w, h) = (image.width, image.height);
    let mut peaks = Vec::new();
    for y in 1..h.saturating_sub(1) {
        for x in 1..w - 1 {
            let v = image.get(x, y);
            if v < floor {
                continue;
            }
            let is_max = (-1isize..=1).all(|dy| {
                (-1isize..=1).all(|dx| {
                    let n = image.get((x as isize + dx) as usize, (y as isize + dy) as usize);
                    match (dy, dx) {
                        (0, 0) => true,
                        _ if dy < 0 || (dy == 0 && dx < 0) => v > n,
                        _ => v >= n,
                    }
                })
            });
            if is_max {
                peaks.push(LocalMax {
                    x_px: x as f64 + parabola_vertex(image.get(x - 1, y), v, image.get(x + 1, y)),
                    y_px: y as f64 + parabola_vertex(image.get(x, y - 1), v, image.get(x, y + 1)),
                    value: v,
                });
            }
        }
    }
    peaks.sort_by(|a, b| b.value.total_cmp(&a.value));
    Ok(peaks)
}

/// The mean spacing of a regular comb of positions: (max − min)/(n − 1), i.e. the mean gap
/// between neighbours after sorting. `None` for fewer than two positions. A missed copy in the
/// middle of the comb doubles one gap, so check the count.
pub fn mean_spacing(positions: &[f64]) -> Option<f64> {
    if positions.len() < 2 {
        return None;
    }
    let lo = positions.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = positions.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((hi - lo) / (positions.len() - 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_taps_sum_to_one_and_are_symmetric() {
        let w = gaussian_taps();
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for k in 0..SSIM_WINDOW {
            assert_eq!(w[k], w[SSIM_WINDOW - 1 - k]);
        }
        // exp(-1/(2·1.5²)) between the centre and its neighbour.
        assert!((w[4] / w[5] - (-1.0f64 / 4.5).exp()).abs() < 1e-15);
    }

    #[test]
    fn parabola_vertex_recovers_a_quadratic_minimum() {
        let f = |x: f64| 3.0 * (x - 0.3) * (x - 0.3) + 0.1;
        assert!((parabola_vertex(f(-1.0), f(0.0), f(1.0)) - 0.3).abs() < 1e-12);
        assert_eq!(parabola_vertex(1.0, 1.0, 1.0), 0.0);
    }

    #[test]
    fn db_serde_round_trips_infinity_through_json() {
        let d = DepthScore {
            focus_depth_m: 0.1,
            mse: 0.0,
            psnr_db: f64::INFINITY,
            ssim: 1.0,
        };
        let s = serde_json::to_string(&d).unwrap();
        assert!(s.contains("\"psnr_db\":\"inf\""), "{s}");
        let back: DepthScore = serde_json::from_str(&s).unwrap();
        assert_eq!(back, d);
        let finite: DepthScore =
            serde_json::from_str(r#"{"focus_depth_m":0.1,"mse":1,"psnr_db":31.5,"ssim":0.9}"#)
                .unwrap();
        assert_eq!(finite.psnr_db, 31.5);
    }

    #[test]
    fn format_and_cap() {
        assert_eq!(crate::format::db(f64::INFINITY), "inf");
        assert_eq!(crate::format::db(31.256), "31.26");
        assert_eq!(capped_db(f64::INFINITY, 100.0), 100.0);
    }

    #[test]
    fn plateau_of_two_is_one_peak() {
        let p = [0.0, 1.0, 3.0, 3.0, 1.0, 0.0];
        let peaks = find_peaks_1d(&p, 0.5).unwrap();
        assert_eq!(peaks.len(), 1);
        let img = Image::new(6, 3, [vec![0.0; 6], p.to_vec(), vec![0.0; 6]].concat()).unwrap();
        assert_eq!(find_peaks(&img, 0.5).unwrap().len(), 1);
    }
}
