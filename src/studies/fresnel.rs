//! The Fresnel approximation against the exact distance over off-axis angle: where its error
//! crosses the tolerance (issue 7, a failure study).
//!
//! The light-field kernel with [`Distance::Fresnel`] replaces eq. 1's r = √(z² + ρ²) by the
//! paraxial z + ρ²/(2z); the paper's kernel keeps the exact r (its spherical waves are what
//! lets the display reach wide angles). This study places one unit point at depth z and
//! off-axis angle θ from the centre of a small SLM tile (lateral offset z·tan θ along x),
//! computes the tile's hologram with the light-field kernel (one hogel, the paper's cone test
//! on, no window) with the exact and with the Fresnel distance, and measures each against
//! eq. 1 evaluated here in f64, E = (A/r)·exp(i2πr/λ), pixel by pixel:
//! ε = √(Σ|E_kernel − E|² / Σ|E|²), the relative RMS field error over the tile.
//!
//! **Tolerance.** The field's signal-to-error ratio −20·log₁₀ ε, against the 30 dB that
//! `validate` asks of a reconstruction's PSNR: ε ≤ 10^(−30/20) = 0.0316. Propagation from the
//! SLM to the focal image is unitary, so the same relative RMS error reaches the image; and
//! a hologram sums many points, so a phase error that differs from point to point (it grows
//! with each point's angle) changes their interference, not a global phase the eye ignores.
//! And since δ vanishes on the axis, δ(θ) is also the peak-to-valley wavefront error across
//! one point's aperture reaching from the axis out to θ: the spherical aberration that blurs
//! the point itself once the pupil sees that much of its cone.
//!
//! **Closed form.** With t = ρ/z = tan θ, r_F − r = z·(1 + t²/2 − √(1 + t²)) = z·t⁴/8 −
//! z·t⁶/16 + …, so the phase error is δ = (2π/λ)·z·tan⁴θ/8 = kρ⁴/(8z³) (the amplitude's
//! error, r/r_F − 1 ≈ −t⁴/8, is smaller by kz ~ 10⁴). Per pixel the field error is
//! |e^{iδ} − 1| = 2|sin(δ/2)|, so the tolerance ε is crossed at δ* = 2·asin(ε/2) and
//!
//!   θ* = atan((8·δ*/(k·z))^{1/4}) = atan((4·λ·δ*/(π·z))^{1/4}),
//!
//! 3.9° at 1 mm, 2.2° at 10 mm and 1.2° at 100 mm for 532 nm and ε = 0.0316: far inside the
//! 15.4° cone of a 1 um pitch. The measured crossing differs from θ* by the ρ⁶ term (δ is
//! lower by t²/2, moving θ* up by t²/8 ≈ 0.1 %) and by the spread of ρ across the tile
//! (ρ⁴ averaged over the tile's ±w/2 about z·tan θ): the RMS over the tile weighs the far
//! pixels' larger error (⟨ρ⁸⟩ ≈ ρ⁸·(1 + 32a²/3) with a = w/2ρ, w the span of the pixel
//! centres), so the crossing comes earlier, by about (4/3)·a² of θ*: 1.6 % at 1 mm for the
//! default 16 um tile (ρ ≈ 68 um), under 0.1 % at 10 and 100 mm.
//!
//! The sweep runs from the axis to the largest angle at which every pixel of the tile still
//! sees the point inside its cone (eq. 2), so both kernels sum it everywhere.
//!
//! **Measured**: `results/fresnel/README.md`, written by `holodesign study fresnel` from the
//! rows ([`Study::findings`]). Past the crossing the error oscillates about 1 (a random
//! phase); the exact kernel's error is f64 rounding.

use nalgebra::{Matrix4, Point3};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::chart::{dashed, level, marker, runs, solid, vline};
use super::readme::{and_list, depth, max, num, sig};
use super::{Scale, Study, StudyError, WAVELENGTH_M, config, crossing, whole};
use super::{Tile, check_depths, check_field_error};
use crate::cgh::{self, Distance, Hologram, KernelOptions, PhaseModel, Precision, SlmGrid};
use crate::display::{Grid, optics};
use crate::lightfield::{CameraLayout, HogelRect, LightField, View, Views};
use crate::plot::{Figure, Lines, Panel, PanelAxes};

/// The Fresnel study's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct FresnelConfig {
    /// The tile; of a small pitch, so that the diffraction cone reaches beyond the paraxial
    /// region.
    pub tile: Tile,
    /// Point depths behind the SLM (m).
    pub depths_m: Vec<f64>,
    /// Angles per depth, evenly spaced from 0 to the tile's cone limit, both included.
    pub angles: usize,
    /// The tolerance on the relative RMS field error.
    pub tolerance: f64,
}

impl Default for FresnelConfig {
    /// 1 um pitch (cone half-angle 15.4° at 532 nm), a 16×16 tile, depths 1, 10 and 100 mm,
    /// 121 angles, tolerance 0.0316 (a 30 dB field signal-to-error ratio).
    fn default() -> Self {
        FresnelConfig {
            tile: Tile {
                pitch_m: 1e-6,
                side_px: 16,
            },
            depths_m: vec![1e-3, 10e-3, 100e-3],
            angles: 121,
            tolerance: 10f64.powf(-30.0 / 20.0),
        }
    }
}

impl FresnelConfig {
    fn check(&self) -> Result<(), StudyError> {
        self.tile.check()?;
        check_depths("depths_m", &self.depths_m)?;
        if self.angles < 2 {
            return Err(config(
                "angles",
                format!("is {}; use at least 2", self.angles),
            ));
        }
        check_field_error("tolerance", self.tolerance)?;
        for &z in &self.depths_m {
            if angle_limit_rad(self, z).is_none() {
                return Err(config(
                    "depths_m",
                    format!(
                        "at {z} m the {} um tile is wider than the diffraction cone; use deeper points or a smaller tile",
                        self.tile.width_m() / 1e-6
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The largest off-axis angle at which every pixel of the tile sees a point at depth `z`
/// (offset along x) inside its cone: (x₀ + w/2)² + (w/2)² ≤ z²·tan²θ_max, with w the extent
/// between the outer pixel centres. `None` when not even the axis fits.
fn angle_limit_rad(cfg: &FresnelConfig, z: f64) -> Option<f64> {
    let Tile { pitch_m, side_px } = cfg.tile;
    let half = (side_px - 1) as f64 * pitch_m / 2.0;
    let reach = z * optics::tan_max_deflection(WAVELENGTH_M, pitch_m);
    let x0 = (reach * reach - half * half).sqrt() - half;
    // A hair inside, so that rounding cannot put the farthest pixel on the boundary.
    (x0 > 0.0).then(|| (x0 / z).atan() * (1.0 - 1e-9))
}

/// The closed form's crossing angle (rad): the leading term δ = k·z·tan⁴θ/8 reaching
/// δ* = 2·asin(ε/2).
pub fn closed_form_crossing_rad(z_m: f64, tolerance: f64) -> f64 {
    let delta = 2.0 * (tolerance / 2.0).asin();
    let k = std::f64::consts::TAU / WAVELENGTH_M;
    (8.0 * delta / (k * z_m)).powf(0.25).atan()
}

/// One (depth, angle) of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FresnelRow {
    /// The point's depth behind the SLM (m).
    pub depth_m: f64,
    /// Its off-axis angle from the tile's centre (deg).
    pub angle_deg: f64,
    /// Its lateral offset z·tan θ (um).
    pub offset_um: f64,
    /// The relative RMS field error of the exact-distance kernel.
    pub exact_error: f64,
    /// The relative RMS field error of the Fresnel kernel.
    pub fresnel_error: f64,
    /// The Fresnel kernel's field signal-to-error ratio, −20·log₁₀ ε (dB).
    pub fresnel_snr_db: f64,
    /// The closed form at the tile's centre, 2|sin(δ/2)| with δ = k·z·tan⁴θ/8.
    pub closed_form_error: f64,
    /// The tolerance on the relative RMS field error.
    pub tolerance: f64,
    /// The Fresnel kernel's measured crossing angle at this depth (deg; empty if none).
    pub fresnel_crossing_deg: Option<f64>,
    /// The exact kernel's measured crossing angle at this depth (deg; empty if none).
    pub exact_crossing_deg: Option<f64>,
    /// The closed form's crossing angle θ* (deg).
    pub closed_form_crossing_deg: f64,
    /// The diffraction cone's half-angle asin(λ/2Δp) (deg, eq. 2).
    pub cone_half_angle_deg: f64,
}

/// A light field of one hogel covering the whole `slm`, whose elemental image holds
/// `points` (unit amplitude in every channel, primitive ids 0, 1, …): what a camera that saw
/// exactly these points would have rendered, for the kernels to sum.
pub(super) fn points_light_field(slm: &SlmGrid, points: &[Point3<f64>]) -> LightField {
    let n = points.len() as u32;
    let views = Views {
        layout: CameraLayout::SingleHogel,
        wavelength_m: WAVELENGTH_M,
        grid: Grid { x: 1, y: 1 },
        rect: HogelRect {
            x0: 0,
            y0: 0,
            width: 1,
            height: 1,
        },
        hogel_px: slm.pixels,
        camera_distance_m: 0.0,
        elemental_px: Grid { x: n, y: 1 },
        window_px: Grid { x: n, y: 1 },
        views: vec![View {
            camera: Point3::origin(),
            projection: Matrix4::identity(),
            width: n,
            height: 1,
        }],
        hogels: vec![(0, 0)],
    };
    LightField {
        views,
        depth: vec![0.5; points.len()],
        colour: vec![[1.0; 3]; points.len()],
        position: points.to_vec(),
        triangle: (0..n).collect(),
    }
}

/// Relative RMS difference √(Σ|a − b|² / Σ|b|²) of two fields.
pub(super) fn relative_rms(a: &[Complex64], b: &[Complex64]) -> f64 {
    let err: f64 = a.iter().zip(b).map(|(x, y)| (x - y).norm_sqr()).sum();
    let norm: f64 = b.iter().map(|y| y.norm_sqr()).sum();
    (err / norm).sqrt()
}

impl Study for FresnelConfig {
    type Row = FresnelRow;
    const NAME: &'static str = "fresnel";
    const ABOUT: &'static str = "The Fresnel distance against the exact one, over the off-axis \
        angle (a failure study of issue 7). One unit point at 1, 10 and 100 mm behind a 16×16 \
        tile of 1 um pixels, from the axis to the largest angle at which every pixel still \
        sees it inside its cone, summed by the light-field kernel with the paraxial distance \
        z + ρ²/(2z) and with the exact r, each against eq. 1 in f64: the relative RMS field \
        error over the tile. The tolerance is a 30 dB field signal-to-error ratio; the closed \
        form of the crossing is the phase error δ = k·z·tan⁴θ/8 reaching 2·asin(ε/2).";

    /// Per depth, the angles from the axis to the tile's cone limit; per angle, the exact
    /// and the Fresnel kernel's relative RMS field error against eq. 1, the closed form, and
    /// per depth the crossing angles; a note after each depth.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<FresnelRow>, StudyError> {
        self.check()?;
        let slm = self.tile.slm();
        let rect = whole(&slm);
        let k = std::f64::consts::TAU / WAVELENGTH_M;
        let cone = optics::max_deflection_half_angle(WAVELENGTH_M, self.tile.pitch_m);
        let options = |distance| KernelOptions {
            window: false,
            angle_test: true,
            distance,
            precision: Precision::F64,
        };
        let mut rows = Vec::new();
        for &z in &self.depths_m {
            let limit = angle_limit_rad(self, z).expect("checked");
            let start = rows.len();
            for a in 0..self.angles {
                let theta = limit * a as f64 / (self.angles - 1) as f64;
                let q = Point3::new(z * theta.tan(), 0.0, -z);
                let lf = points_light_field(&slm, &[q]);
                let kernel = |distance| -> Hologram {
                    cgh::light_field(&lf, &slm, WAVELENGTH_M, PhaseModel::Zero, options(distance))
                };
                // Eq. 1 itself, pixel by pixel, in f64.
                let truth: Vec<Complex64> = self
                    .tile
                    .pixels()
                    .map(|(i, j)| {
                        // Written apart from the kernel's `norm()`, so that its error shows
                        // as f64 rounding rather than as zero.
                        let d = q - slm.pixel_center(i, j);
                        let r = d.x.hypot(d.y).hypot(d.z);
                        Complex64::from_polar(1.0 / r, k * r)
                    })
                    .collect();
                let exact = kernel(Distance::Exact);
                let fresnel = kernel(Distance::Fresnel);
                debug_assert_eq!((exact.width, exact.height), (rect.width, rect.height));
                let fresnel_error = relative_rms(&fresnel.field, &truth);
                let delta = k * z * theta.tan().powi(4) / 8.0;
                rows.push(FresnelRow {
                    depth_m: z,
                    angle_deg: theta.to_degrees(),
                    offset_um: z * theta.tan() / 1e-6,
                    exact_error: relative_rms(&exact.field, &truth),
                    fresnel_error,
                    fresnel_snr_db: -20.0 * fresnel_error.max(1e-300).log10(),
                    closed_form_error: 2.0 * (delta / 2.0).sin().abs(),
                    tolerance: self.tolerance,
                    fresnel_crossing_deg: None,
                    exact_crossing_deg: None,
                    closed_form_crossing_deg: closed_form_crossing_rad(z, self.tolerance)
                        .to_degrees(),
                    cone_half_angle_deg: cone.to_degrees(),
                });
            }
            let of = &mut rows[start..];
            let series = |f: fn(&FresnelRow) -> f64| -> Vec<(f64, f64)> {
                of.iter().map(|r| (r.angle_deg, f(r))).collect()
            };
            let fresnel_crossing =
                crossing(&series(|r| r.fresnel_error), self.tolerance, Scale::Linear);
            let exact_crossing =
                crossing(&series(|r| r.exact_error), self.tolerance, Scale::Linear);
            for r in of.iter_mut() {
                r.fresnel_crossing_deg = fresnel_crossing;
                r.exact_crossing_deg = exact_crossing;
            }
            progress(&format!("points at {z} m"));
        }
        Ok(rows)
    }

    /// Per depth, the measured Fresnel error, its closed form and the exact kernel's over
    /// the angle (log y), the crossings marked, the tolerance across.
    fn chart(&self, rows: &[FresnelRow]) -> Figure {
        let (mut curves, mut vlines, mut markers) = (Vec::new(), Vec::new(), Vec::new());
        let x_max = rows.iter().map(|r| r.angle_deg).fold(0.0, f64::max);
        for z in runs(rows, |r| r.depth_m) {
            let of: Vec<&FresnelRow> = rows.iter().filter(|r| r.depth_m == z).collect();
            let mm = z * 1e3;
            let series = |f: fn(&FresnelRow) -> f64| -> Vec<(f64, f64)> {
                // A log axis shows positive errors only (the closed form is 0 on the axis).
                of.iter()
                    .map(|r| (r.angle_deg, f(r)))
                    .filter(|&(_, e)| e > 0.0)
                    .collect()
            };
            curves.push(solid(
                format!("Fresnel, z = {mm:.0} mm, measured"),
                series(|r| r.fresnel_error),
            ));
            curves.push(dashed(
                format!("Fresnel, z = {mm:.0} mm, closed form 2|sin(kz·tan⁴θ/16)|"),
                series(|r| r.closed_form_error),
            ));
            curves.push(solid(
                format!("exact (paper), z = {mm:.0} mm"),
                series(|r| r.exact_error),
            ));
            let theta_star = of[0].closed_form_crossing_deg;
            vlines.push(vline(
                format!("closed form θ* {mm:.0} mm: {theta_star:.2}°"),
                theta_star,
            ));
            if let Some(a) = of[0].fresnel_crossing_deg {
                markers.push(marker(
                    format!("measured {mm:.0} mm: {a:.2}°"),
                    (a, self.tolerance),
                ));
            }
        }
        curves.push(level(
            format!(
                "tolerance {:.4} (30 dB field signal-to-error)",
                self.tolerance
            ),
            self.tolerance,
            (0.0, x_max),
        ));
        let cone = rows.first().map_or(0.0, |r| r.cone_half_angle_deg);
        Figure {
            title: format!(
                "Fresnel vs exact distance: one point, {} (cone ±{cone:.1}°), 532 nm",
                self.tile
            ),
            panels: vec![Panel::Lines(Lines {
                axes: PanelAxes::new("relative RMS field error of the tile against eq. 1 (markers: measured crossing)",
                    "off-axis angle θ of the point (deg)",
                    "relative RMS field error").log_y(true),
                curves,
                vlines,
                markers,
})],
            panel_width: 1100,
            height: 700,
        }
    }

    /// The Fresnel kernel's crossing per depth against the closed form, and the exact
    /// kernel's largest error.
    fn findings(&self, rows: &[FresnelRow]) -> Vec<String> {
        let Some(first) = rows.first() else {
            return Vec::new();
        };
        let depths: Vec<&FresnelRow> = runs(rows, |r| r.depth_m)
            .into_iter()
            .filter_map(|z| rows.iter().find(|r| r.depth_m == z))
            .collect();
        let deg = |a: Option<f64>| a.map_or_else(|| "never".into(), |a| format!("{}°", sig(a, 3)));
        let list = |f: &dyn Fn(&FresnelRow) -> String| {
            and_list(&depths.iter().map(|r| f(r)).collect::<Vec<_>>())
        };
        let snr_db = -20.0 * first.tolerance.log10();
        let mut out = vec![
            format!(
                "The Fresnel field error crosses the tolerance ({}, a {} dB signal-to-error \
                 ratio) at {} for points at {}.",
                sig(first.tolerance, 3),
                num(snr_db, 3),
                list(&|r| deg(r.fresnel_crossing_deg)),
                list(&|r| depth(r.depth_m)),
            ),
            format!(
                "The closed form δ = k·z·tan⁴θ/8 gives {}.",
                list(&|r| deg(Some(r.closed_form_crossing_deg)))
            ),
        ];
        if let Some(widest) = max(rows.iter().filter_map(|r| r.fresnel_crossing_deg)) {
            out.push(format!(
                "The widest crossing is {} of the cone's half-angle ({}°).",
                sig(widest / first.cone_half_angle_deg, 2),
                sig(first.cone_half_angle_deg, 3)
            ));
        }
        if let Some(exact) = max(rows.iter().map(|r| r.exact_error)) {
            out.push(format!(
                "The exact distance's error is at most {} at every angle.",
                sig(exact, 2)
            ));
        }
        out
    }
}
