//! Fig. 15 (sec. 7.6): the elemental-image resolution. Each hogel's camera samples the scene
//! at the design's angular sampling Δθ (P_w1 = ⌈φ·ppd⌉ pixels over the hogel cone φ, eqs. 29,
//! 30), so each hogel's points form a grid on a surface with spacing s = (z + d_cz)·Δθ at depth
//! z (d_cz of eq. 10). The eye, focused on the surface, sees that grid when it is coarse; the
//! paper finds it smoothed out above 30 px/deg.
//!
//! **Set-up.** A plane-wave, 8 um, 532 nm SLM cropped to a few of the paper's 120-pixel hogels
//! (1080p in 16×9 hogels: w_h = 0.96 mm, d_cz = 14.4 mm), so every hogel keeps the paper's
//! geometry. The scene is one uniformly coloured plane at zero initial phase
//! ([`PhaseModel::Zero`]), larger than every pixel's cone, so no edge is seen: any structure in
//! its image is the sampling grid. (Random or smooth phases would add speckle, and comparing
//! two samplings pixel by pixel would measure the interference of different point sets.) The
//! hologram is Algorithm 1 (the fast kernel, f32, whose sums equal the f64 kernel's, see
//! `tests/it/cgh.rs`), reconstructed through a 4 mm pupil on the axis at the crop's eq. 3 eye
//! relief, focused on the plane.
//!
//! **Measure.** Over the central half of the image of the SLM's area (Hann-windowed): the
//! contrast std/mean; the modulation 2|F(f)|/F(0) at the grid's predicted frequencies (m/s,
//! n/s), |m|, |n| ≤ 2, folded by the SLM's sampling k/Δp (a cosine of modulation m gives m);
//! and the strongest frequency of the image's 2-D spectrum, which must lie on that predicted
//! lattice. Row- or column-averaged profiles do not do: the zero order and the first orders
//! can arrive in quadrature, and then the pattern's fundamental is along the diagonal
//! (1/s, 1/s) and averages out of a profile.
//!
//! **Thresholds.** The grid's fundamental is a plane wave at sin α = λ/s; the SLM emits only
//! inside sin θ = λ/2Δp (eq. 2, the kernel's cone test), so a grid finer than 2Δp cannot be
//! shown as such (`within_slm_band`): what the cone's edge leaves of it is sampled by the
//! pixels at Δp and shows at its alias 1/Δp − 1/s (at 45 px/deg and 20 mm: 20 um, the same
//! 2 arcmin as the 30 px/deg grid). Seen from the camera the grid's period is Δθ, and from any
//! eye at or beyond the camera distance (d_e ≥ d_cz) it is at most Δθ; the 20/20 eye resolves
//! 1 arcmin per bar, a period of 2 arcmin (30 cycles/deg), which Δθ reaches at 30 px/deg. A
//! diffraction-limited 4 mm pupil in coherent light resolves periods down to λ/r ≈ 0.9
//! arcmin, so the simulated image still shows the 30 px/deg grid (its contrast stays well
//! above a few %); the 30 px/deg threshold is the human eye's acuity, as the paper says
//! ("without strong perceivable aliasing"). The study reports, for each sampling, the coarsest
//! period whose modulation reaches [`VISIBLE_MODULATION`], as an angle from the camera and
//! from the simulated eye.

use serde::{Deserialize, Serialize};

use super::chart::{dashed, level, marker, solid, vline};
use super::readme::{and_list, max, num, sig};
use super::{PlaneWaveCrop, Study, StudyError, WAVELENGTH_M, config, span, width_eye_relief_m};
use super::{check_depth_range, check_pitch, check_positive};
use crate::cgh::{Method, PhaseModel, SlmGrid};
use crate::display::metrics::{hogel_layout, layout_wavelength};
use crate::display::{Design, Grid, optics};
use crate::metrics::Image;
use crate::pipeline;
use crate::plot::{Figure, Lines, Panel, PanelAxes};
use crate::reconstruct::{self, Eye, ImageGeometry, Setup};
use crate::scene::{Colours, Mesh, Scene};
use nalgebra::{Matrix4, Point3};
use num_complex::Complex64;
use rustfft::FftPlanner;

/// One arcminute, radians.
const ARCMIN: f64 = std::f64::consts::PI / (180.0 * 60.0);

/// The 20/20 eye's finest resolved period: 1 arcmin per bar, 2 arcmin per cycle (30
/// cycles/deg), radians.
pub const ACUITY_PERIOD_RAD: f64 = 2.0 * ARCMIN;

/// Fig. 15's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig15Config {
    /// Pixel pitch (m).
    pub pitch_m: f64,
    /// Pixels per hogel side (the paper's 1080p in 16×9 hogels: 120).
    pub hogel_px: u32,
    /// Hogels per side of the square crop.
    pub hogels_across: u32,
    /// Angular samplings to compare (px/deg).
    pub sampling_ppd: Vec<f64>,
    /// Depth of the uniform plane behind the SLM (m).
    pub plane_depth_m: f64,
    /// The design's scene depth range [d1, d2] from the SLM (m); the plane lies inside it.
    pub depth_range_m: (f64, f64),
    /// Pupil diameter (m).
    pub pupil_diameter_m: f64,
    /// Image oversampling ([`Setup::oversample`]): the grid at 45 px/deg has a 13 um period,
    /// which needs image pixels well below the 8 um pupil-plane pitch.
    pub oversample: usize,
}

impl Default for Fig15Config {
    /// 8 um, 3×3 hogels of 120 px (2.88 mm), 6/18/30/45 px/deg, a plane at 20 mm in a
    /// 10–40 mm range, a 4 mm pupil, oversampling 3.
    fn default() -> Self {
        Fig15Config {
            pitch_m: 8e-6,
            hogel_px: 120,
            hogels_across: 3,
            sampling_ppd: vec![6.0, 18.0, 30.0, 45.0],
            plane_depth_m: 20e-3,
            depth_range_m: (10e-3, 40e-3),
            pupil_diameter_m: 4e-3,
            oversample: 3,
        }
    }
}

/// One angular sampling of Fig. 15.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fig15Row {
    /// Target angular sampling (px/deg).
    pub sampling_ppd: f64,
    /// P_w1: elemental image pixels per side (eq. 30).
    pub elemental_px: u32,
    /// P_w2: sliding window pixels per side.
    pub window_px: u32,
    /// The camera's angular sample Δθ = φ/P_w1 (arcmin).
    pub angular_sample_arcmin: f64,
    /// The plane's depth (mm).
    pub plane_depth_mm: f64,
    /// d_cz (eq. 10, mm).
    pub camera_distance_mm: f64,
    /// The eye relief of the reconstruction (mm).
    pub eye_relief_mm: f64,
    /// Side of the measured square, the central half of the SLM's width (mm).
    pub measured_side_mm: f64,
    /// Predicted grid period on the plane, s = (z + d_cz)·w_h/(d_cz·P_w1) (um).
    pub predicted_period_um: f64,
    /// Whether s ≥ 2Δp: the grid's first order lies inside the SLM's diffraction cone.
    pub within_slm_band: bool,
    /// std/mean of the intensity over the measured square.
    pub contrast: f64,
    /// The largest modulation 2|F|/F(0) at the grid's predicted frequencies (m/s, n/s),
    /// |m|, |n| ≤ 2, folded by the SLM's sampling 1/Δp.
    pub grid_modulation: f64,
    /// The strongest frequency in the image's band, x (cycles/mm).
    pub peak_fx_per_mm: f64,
    /// Its y component (cycles/mm).
    pub peak_fy_per_mm: f64,
    /// Its modulation.
    pub peak_modulation: f64,
    /// Its distance to the nearest predicted grid frequency (cycles/mm).
    pub peak_offset_from_grid_per_mm: f64,
    /// The coarsest period among the predicted frequencies whose modulation reaches
    /// [`VISIBLE_MODULATION`] (um); empty when none does.
    pub coarsest_visible_period_um: Option<f64>,
    /// That period seen from the camera, p/(z + d_cz) (arcmin): the coarsest any eye at
    /// d_e ≥ d_cz sees it.
    pub coarsest_visible_from_camera_arcmin: Option<f64>,
    /// That period seen from the simulated pupil, p/(z + d_e) (arcmin).
    pub coarsest_visible_from_eye_arcmin: Option<f64>,
}

impl Fig15Config {
    fn check(&self) -> Result<(), StudyError> {
        check_pitch(self.pitch_m)?;
        if self.hogel_px == 0 || self.hogels_across == 0 {
            return Err(config(
                "hogel_px, hogels_across",
                "need at least one pixel per hogel and one hogel",
            ));
        }
        if self.hogel_px as u64 * self.hogels_across as u64 > 2048 {
            return Err(config(
                "hogels_across",
                "the crop is over 2048 px across; use fewer hogels",
            ));
        }
        if self.sampling_ppd.is_empty()
            || self
                .sampling_ppd
                .iter()
                .any(|p| !p.is_finite() || *p <= 0.0)
        {
            return Err(config(
                "sampling_ppd",
                "needs finite, positive samplings (px/deg)",
            ));
        }
        check_depth_range("depth_range_m", self.depth_range_m)?;
        let (d1, d2) = self.depth_range_m;
        if !(self.plane_depth_m >= d1 && self.plane_depth_m <= d2) {
            return Err(config(
                "plane_depth_m",
                format!(
                    "{} m lies outside the depth range [{d1}, {d2}] m",
                    self.plane_depth_m
                ),
            ));
        }
        check_positive("pupil_diameter_m", self.pupil_diameter_m)?;
        if self.oversample == 0 {
            return Err(config("oversample", "must be at least 1"));
        }
        Ok(())
    }

    fn design(&self, ppd: f64) -> Result<Design, StudyError> {
        let n = self.hogel_px * self.hogels_across;
        PlaneWaveCrop {
            name: Some(format!("fig15 {ppd} px/deg")),
            pitch_m: self.pitch_m,
            pixels: Grid { x: n, y: n },
            hogels: Grid {
                x: self.hogels_across,
                y: self.hogels_across,
            },
            depth_range_m: self.depth_range_m,
            angular_sampling_ppd: ppd,
        }
        .design()
    }
}

/// A uniformly coloured square at depth `depth_m`, side `side_m`, facing the eye.
fn uniform_plane(depth_m: f64, side_m: f64) -> Scene {
    let h = side_m / 2.0;
    Scene::single(
        "uniform plane",
        Mesh {
            name: "uniform plane".into(),
            vertices: vec![
                Point3::new(-h, -h, -depth_m),
                Point3::new(h, -h, -depth_m),
                Point3::new(h, h, -depth_m),
                Point3::new(-h, h, -depth_m),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            colours: Colours::Uniform([0.8, 0.8, 0.8]),
            transform: Matrix4::identity(),
        },
    )
}

/// The intensity over the square |x|, |y| ≤ half (m) of the image, Hann-windowed, with its
/// sample positions (m), its windowed sum, and its std/mean.
struct Region {
    /// w·I, row-major, `nx` × `ny`.
    windowed: Vec<f64>,
    nx: usize,
    ny: usize,
    xs: Vec<f64>,
    ys: Vec<f64>,
    dc: f64,
    contrast: f64,
}

fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| 0.5 - 0.5 * (std::f64::consts::TAU * (k as f64 + 0.5) / n as f64).cos())
        .collect()
}

fn region(image: &Image, g: &ImageGeometry, half: f64) -> Region {
    let (i0, j0) = g.pixel_of(-half, half);
    let (i1, j1) = g.pixel_of(half, -half);
    let clamp = |v: f64, n: usize| (v.round().max(0.0) as usize).min(n - 1);
    let (i0, i1) = (clamp(i0, image.width()), clamp(i1, image.width()));
    let (j0, j1) = (clamp(j0, image.height()), clamp(j1, image.height()));
    let (nx, ny) = (i1 - i0 + 1, j1 - j0 + 1);
    let (wx, wy) = (hann(nx), hann(ny));
    let mut windowed = Vec::with_capacity(nx * ny);
    let (mut sum, mut sum2) = (0.0, 0.0);
    for j in j0..=j1 {
        for i in i0..=i1 {
            let v = image.get(i, j);
            windowed.push(v * wx[i - i0] * wy[j - j0]);
            sum += v;
            sum2 += v * v;
        }
    }
    let n = (nx * ny) as f64;
    let mean = sum / n;
    let var = (sum2 / n - mean * mean).max(0.0);
    Region {
        dc: windowed.iter().sum(),
        windowed,
        nx,
        ny,
        xs: (i0..=i1).map(|i| g.x_m(i as f64)).collect(),
        ys: (j0..=j1).map(|j| g.y_m(j as f64)).collect(),
        contrast: if mean > 0.0 { var.sqrt() / mean } else { 0.0 },
    }
}

impl Region {
    /// Modulation 2|F(fx, fy)|/F(0) of the windowed intensity at (fx, fy) (cycles/m): an
    /// image Ī·(1 + m·cos(2π(fx·x + fy·y) + φ)) gives m, away from f ≈ 0.
    fn modulation(&self, fx: f64, fy: f64) -> f64 {
        if self.dc <= 0.0 {
            return 0.0;
        }
        let tau = std::f64::consts::TAU;
        let ex: Vec<Complex64> = self
            .xs
            .iter()
            .map(|x| Complex64::from_polar(1.0, -tau * fx * x))
            .collect();
        let mut total = Complex64::new(0.0, 0.0);
        for (j, y) in self.ys.iter().enumerate() {
            let row = &self.windowed[j * self.nx..(j + 1) * self.nx];
            let sum: Complex64 = row.iter().zip(&ex).map(|(v, e)| e * v).sum();
            total += sum * Complex64::from_polar(1.0, -tau * fy * y);
        }
        2.0 * total.norm() / self.dc
    }

    /// The strongest frequency (fx, fy) with `lo` ≤ |f| ≤ `hi` (cycles/m), from the windowed
    /// image's 2-D FFT zero-padded four times, and its modulation.
    fn peak(&self, lo: f64, hi: f64) -> ((f64, f64), f64) {
        let (px, py) = (4 * self.nx, 4 * self.ny);
        let mut data = vec![Complex64::new(0.0, 0.0); px * py];
        for j in 0..self.ny {
            for i in 0..self.nx {
                data[j * px + i] = Complex64::new(self.windowed[j * self.nx + i], 0.0);
            }
        }
        let mut planner = FftPlanner::new();
        let fft_x = planner.plan_fft_forward(px);
        for row in data.chunks_exact_mut(px) {
            fft_x.process(row);
        }
        let fft_y = planner.plan_fft_forward(py);
        let mut column = vec![Complex64::new(0.0, 0.0); py];
        for i in 0..px {
            for j in 0..py {
                column[j] = data[j * px + i];
            }
            fft_y.process(&mut column);
            for j in 0..py {
                data[j * px + i] = column[j];
            }
        }
        let dx = (self.xs[self.nx - 1] - self.xs[0]) / (self.nx - 1).max(1) as f64;
        let dy = (self.ys[0] - self.ys[self.ny - 1]).abs() / (self.ny - 1).max(1) as f64;
        let freq = |k: usize, n: usize, d: f64| {
            let k = if k > n / 2 {
                k as f64 - n as f64
            } else {
                k as f64
            };
            k / (n as f64 * d)
        };
        let (mut best, mut at) = (0.0, (0.0, 0.0));
        for j in 0..py {
            let fy = freq(j, py, dy);
            for i in 0..px {
                let fx = freq(i, px, dx);
                let f = fx.hypot(fy);
                if f < lo || f > hi {
                    continue;
                }
                let v = data[j * px + i].norm();
                if v > best {
                    (best, at) = (v, (fx.abs(), fy.abs()));
                }
            }
        }
        (at, 2.0 * best / self.dc)
    }
}

/// The modulation a pattern needs to be counted as visible in the image: 3 %, about the
/// contrast threshold of the eye at a few cycles/deg (and far above it at the acuity limit).
pub const VISIBLE_MODULATION: f64 = 0.03;

/// The paper's threshold (sec. 7.6, Fig. 15), px/deg.
const PAPER_THRESHOLD_PPD: f64 = 30.0;

impl Study for Fig15Config {
    type Row = Fig15Row;
    const NAME: &'static str = "fig15";
    const ABOUT: &'static str = "Fig. 15 (sec. 7.6): the elemental images' sampling grid at 6, \
        18, 30 and 45 px/deg. Each hogel's camera samples the scene at the design's angular \
        sampling, so its points form a grid of period s = (z + d_cz)·w_h/(d_cz·P_w1) on a \
        surface at depth z. The scene is a uniform zero-phase plane at 20 mm behind 360×360 px \
        of 8 um in 3×3 hogels of 120 px (the paper's 1080p hogels), plane wave, 532 nm, the \
        paper's method, seen through a 4 mm pupil focused on the plane. Measured over the \
        central half of the image: the contrast std/mean, the modulation at the grid's \
        predicted frequencies, the image's strongest frequency, and the coarsest period whose \
        modulation reaches 3 %, seen from the camera (the coarsest any eye at or beyond the \
        camera distance sees it).";

    /// One row per angular sampling; a note after each.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<Fig15Row>, StudyError> {
        self.check()?;
        let z = self.plane_depth_m;
        let mut rows = Vec::new();
        for &ppd in &self.sampling_ppd {
            let design = self.design(ppd)?;
            let layout = hogel_layout(&design, layout_wavelength(&design));
            let grid = SlmGrid::of(&design);
            let w_s = grid.pixels.x as f64 * grid.pitch_m;
            let d_cz = layout.camera_distance_m;
            let p_w1 = layout.elemental_px.x;
            // Larger than every pixel's cone (±z·tan θ about the pixel) with a margin: no edge.
            let tan = optics::tan_max_deflection(WAVELENGTH_M, grid.pitch_m);
            let scene = uniform_plane(z, w_s + 4.0 * z * tan);
            // The paper's method through the one pipeline (the design has the one wavelength).
            let h = pipeline::holograms(&design, &scene, &Method::paper(), PhaseModel::Zero, None)
                .map_err(|e| config("hogels_across", e.to_string()))?
                .holograms
                .remove(0);
            let eye_relief_m = width_eye_relief_m(&grid);
            let setup = Setup {
                slm: grid,
                eye_relief_m: Some(eye_relief_m),
                oversample: self.oversample,
            };
            let eye = Eye::focused_at(z).with_pupil_diameter(self.pupil_diameter_m);
            let view = reconstruct::reconstruct(&h, &setup, &eye)?;
            let r = region(&view.image, &view.geometry, w_s / 4.0);
            // The grid: the frustum's width at camera distance z + d_cz over P_w1 samples.
            let period = layout.hogel_size_m.x * (z + d_cz) / (d_cz * p_w1 as f64);
            // The image's band: the intensity of a field band-limited to ±1/2Δp per axis reaches
            // ±1/Δp; from 3/L up, above the window's leakage of the mean and hogel-scale shading.
            let length = w_s / 2.0;
            let lo = 3.0 / length;
            let hi = (1.0 / grid.pitch_m).min(0.5 / view.geometry.pitch_m);
            // The grid's reciprocal lattice (m/s, n/s), folded by the SLM's sampling (k/Δp): the
            // hologram is sampled at Δp, so an order beyond ±1/2Δp appears at its alias.
            let f_s = 1.0 / period;
            let f_p = 1.0 / grid.pitch_m;
            let mut lattice: Vec<(f64, f64)> = Vec::new();
            for m in -2i32..=2 {
                for k in -1i32..=1 {
                    let fx = (m as f64 * f_s + k as f64 * f_p).abs();
                    for n in -2i32..=2 {
                        for l in -1i32..=1 {
                            let fy = (n as f64 * f_s + l as f64 * f_p).abs();
                            let f = fx.hypot(fy);
                            let known = lattice.iter().any(|&(a, b)| {
                                (a - fx).abs() < 1e-6 * f_s && (b - fy).abs() < 1e-6 * f_s
                            });
                            if f >= lo && fx <= hi && fy <= hi && !known {
                                lattice.push((fx, fy));
                            }
                        }
                    }
                }
            }
            let lattice_modulation: Vec<((f64, f64), f64)> = lattice
                .iter()
                .map(|&(fx, fy)| ((fx, fy), r.modulation(fx, fy).max(r.modulation(fx, -fy))))
                .collect();
            let grid_modulation = lattice_modulation.iter().map(|l| l.1).fold(0.0, f64::max);
            let coarsest = lattice_modulation
                .iter()
                .filter(|l| l.1 >= VISIBLE_MODULATION)
                .map(|l| 1.0 / l.0.0.hypot(l.0.1))
                .fold(None, |acc: Option<f64>, p| {
                    Some(acc.map_or(p, |a| a.max(p)))
                });
            let ((peak_fx, peak_fy), peak_modulation) = r.peak(lo, hi);
            let offset = lattice
                .iter()
                .map(|&(fx, fy)| (fx - peak_fx).hypot(fy - peak_fy))
                .fold(f64::INFINITY, f64::min);
            rows.push(Fig15Row {
                sampling_ppd: ppd,
                elemental_px: p_w1,
                window_px: layout.window_px.x,
                angular_sample_arcmin: layout.cone_rad.x / p_w1 as f64 / ARCMIN,
                plane_depth_mm: z / 1e-3,
                camera_distance_mm: d_cz / 1e-3,
                eye_relief_mm: eye_relief_m / 1e-3,
                measured_side_mm: length / 1e-3,
                predicted_period_um: period / 1e-6,
                within_slm_band: period >= 2.0 * grid.pitch_m,
                contrast: r.contrast,
                grid_modulation,
                peak_fx_per_mm: peak_fx * 1e-3,
                peak_fy_per_mm: peak_fy * 1e-3,
                peak_modulation,
                peak_offset_from_grid_per_mm: offset * 1e-3,
                coarsest_visible_period_um: coarsest.map(|p| p / 1e-6),
                coarsest_visible_from_camera_arcmin: coarsest.map(|p| p / (z + d_cz) / ARCMIN),
                coarsest_visible_from_eye_arcmin: coarsest.map(|p| p / (z + eye_relief_m) / ARCMIN),
            });
            progress(&format!("{ppd} px/deg"));
        }
        Ok(rows)
    }

    /// The grid's contrast and modulation, and its coarsest visible period against acuity,
    /// over the angular sampling.
    fn chart(&self, rows: &[Fig15Row]) -> Figure {
        let by = |f: fn(&Fig15Row) -> f64| -> Vec<(f64, f64)> {
            rows.iter().map(|r| (r.sampling_ppd, f(r))).collect()
        };
        let by_option = |f: fn(&Fig15Row) -> Option<f64>| -> Vec<(f64, f64)> {
            rows.iter()
                .map(|r| (r.sampling_ppd, f(r).unwrap_or(f64::NAN)))
                .collect()
        };
        let threshold = || {
            vec![vline(
                format!("paper's threshold {PAPER_THRESHOLD_PPD:.0} px/deg"),
                PAPER_THRESHOLD_PPD,
            )]
        };
        let ppd = span(rows.iter().map(|r| r.sampling_ppd));
        let acuity = ACUITY_PERIOD_RAD.to_degrees() * 60.0;
        let n = self.hogel_px * self.hogels_across;
        let (z_mm, d_cz, d_e) = rows.first().map_or((0.0, 0.0, 0.0), |r| {
            (r.plane_depth_mm, r.camera_distance_mm, r.eye_relief_mm)
        });
        let grid = Lines {
            axes: PanelAxes::new(
                "the grid in the reconstruction (central half of the SLM's area)",
                "angular sampling (px/deg)",
                "contrast std/mean; modulation 2|F|/F(0)",
            ),
            curves: vec![
                solid("contrast std/mean", by(|r| r.contrast)),
                solid(
                    "largest modulation at the predicted grid frequencies",
                    by(|r| r.grid_modulation),
                ),
                level(
                    format!("visible: modulation {:.0} %", VISIBLE_MODULATION * 100.0),
                    VISIBLE_MODULATION,
                    ppd,
                ),
            ],
            vlines: threshold(),
            markers: rows
                .iter()
                .map(|r| {
                    let band = if r.within_slm_band { "" } else { " < 2Δp" };
                    let label = format!("s = {:.0} um{band}", r.predicted_period_um);
                    marker(label, (r.sampling_ppd, r.contrast))
                })
                .collect(),
        };
        let period = Lines {
            axes: PanelAxes::new(
                "coarsest visible period of the grid (modulation ≥ 3 %)",
                "angular sampling (px/deg)",
                "period (arcmin)",
            )
            .log_y(true),
            curves: vec![
                solid(
                    "seen from the camera (the coarsest any eye at d_e ≥ d_cz sees)",
                    by_option(|r| r.coarsest_visible_from_camera_arcmin),
                ),
                solid(
                    "seen from the simulated eye",
                    by_option(|r| r.coarsest_visible_from_eye_arcmin),
                ),
                dashed(
                    "the camera's sample Δθ = φ/P_w1 (eqs. 29, 30)",
                    by(|r| r.angular_sample_arcmin),
                ),
                level(
                    format!("20/20 acuity: {acuity:.0} arcmin period (30 cycles/deg)"),
                    acuity,
                    ppd,
                ),
            ],
            vlines: threshold(),
            markers: rows
                .iter()
                .filter(|r| !r.within_slm_band)
                .filter_map(|r| {
                    r.coarsest_visible_from_camera_arcmin
                        .map(|y| marker("s < 2Δp: the alias 1/Δp − 1/s", (r.sampling_ppd, y)))
                })
                .collect(),
        };
        Figure {
            title: format!(
                "Fig. 15: the elemental images' sampling grid on a uniform zero-phase plane at {z_mm:.0} mm \
                 ({n}×{n} px of {:.0} um in {1}×{1} hogels of {2} px, 532 nm, plane wave, d_cz {d_cz:.1} mm, \
                 eye at {d_e:.0} mm, {3:.0} mm pupil)",
                self.pitch_m / 1e-6,
                self.hogels_across,
                self.hogel_px,
                self.pupil_diameter_m / 1e-3
            ),
            panels: vec![Panel::Lines(grid), Panel::Lines(period)],
            panel_width: 760,
            height: 580,
        }
    }

    /// The grid's contrast per sampling, its period against the prediction, and its coarsest
    /// visible period against 20/20 acuity.
    fn findings(&self, rows: &[Fig15Row]) -> Vec<String> {
        if rows.is_empty() {
            return Vec::new();
        }
        let each =
            |f: &dyn Fn(&Fig15Row) -> String| and_list(&rows.iter().map(f).collect::<Vec<_>>());
        let samplings = each(&|r| num(r.sampling_ppd, 3));
        let mut out = vec![format!(
            "The grid's contrast (std/mean) is {} at {samplings} px/deg.",
            each(&|r| sig(r.contrast, 3))
        )];
        if let Some(offset) = max(rows.iter().map(|r| r.peak_offset_from_grid_per_mm)) {
            let resolution = max(rows.iter().map(|r| 1.0 / r.measured_side_mm)).unwrap_or(0.0);
            out.push(format!(
                "The image's strongest frequency lies on the predicted grid (m/s, n/s), \
                 s = {} um, at most {} cycles/mm from it, against the measured square's \
                 resolution 1/L = {} cycles/mm.",
                each(&|r| sig(r.predicted_period_um, 3)),
                sig(offset, 2),
                sig(resolution, 2)
            ));
        }
        let acuity = ACUITY_PERIOD_RAD / ARCMIN;
        let arcmin = |a: f64| format!("{}′", sig(a, 3));
        out.push(format!(
            "The coarsest visible period (modulation ≥ {} %) seen from the camera is {} at \
             {samplings} px/deg.",
            num(VISIBLE_MODULATION * 100.0, 2),
            each(&|r| r
                .coarsest_visible_from_camera_arcmin
                .map_or_else(|| "none".into(), arcmin)),
        ));
        let finer: Vec<String> = rows
            .iter()
            .filter_map(|r| {
                let a = r
                    .coarsest_visible_from_camera_arcmin
                    .filter(|&a| a < acuity)?;
                Some(format!(
                    "{} px/deg (a {} period)",
                    num(r.sampling_ppd, 3),
                    arcmin(a)
                ))
            })
            .collect();
        if !finer.is_empty() {
            out.push(format!(
                "The simulated diffraction-limited eye still resolves the grid at {}, finer than \
                 20/20 acuity's {} period: the human eye's acuity, not the optics, is where the \
                 paper's threshold of {} px/deg comes from.",
                and_list(&finer),
                arcmin(acuity),
                num(PAPER_THRESHOLD_PPD, 2)
            ));
        }
        let outside: Vec<String> = rows
            .iter()
            .filter(|r| !r.within_slm_band)
            .map(|r| {
                format!(
                    "{} px/deg ({} um)",
                    num(r.sampling_ppd, 3),
                    sig(r.predicted_period_um, 3)
                )
            })
            .collect();
        if !outside.is_empty() {
            out.push(format!(
                "At {} the grid is finer than 2Δp: its first order lies outside the SLM's \
                 diffraction cone, and what the cone leaves of it shows at its alias 1/Δp − 1/s.",
                and_list(&outside)
            ));
        }
        out
    }
}
