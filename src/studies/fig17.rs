//! Fig. 17 (sec. 7.4): a point sampled outside the pixels' maximum diffraction cone aliases.
//! Without the sliding window and the angle test (`KernelOptions { window: false, angle_test:
//! false, .. }`), every pixel of a hogel sums every point of its elemental image, whose offset
//! camera sees the union of the hogel's pixels' cones: the point reaches pixels up to one hogel
//! width beyond its own cone. There its wavefront's local frequency (x − x0)/(λ·z0) exceeds the
//! SLM's Nyquist limit 1/(2Δp) and folds back by 1/Δp: a copy of the point displaced by
//! Δs = z0·λ/Δp (sec. 7.4). The paper's kernel (window and angle test) sums only the cone.
//!
//! **Setting** (that of `tests/it/reconstruct.rs`'s aliasing test): an 8 um SLM of 240×120
//! pixels (the 1920×1080 panel's width ÷8), plane wave, 532 nm, one point source at
//! (0.2 mm, 0) and depth z0 rendered by the offset cameras at its exact position; the hologram
//! by [`crate::cgh::light_field`] with zero initial phase; the eye on the axis at eq. 3's
//! width eye relief, a 4 mm pupil, focused at z0. The sweep is the hogel width, which is how
//! far beyond the cone the light field reaches, at a few depths.
//!
//! **Measures.** The copies' energy: the fraction of the image's energy outside the square
//! ±Δs/2 about the point (the main lobe and its rings out to half the distance to the first
//! copy); the peaks along the point's row of at least `peak_threshold` of the brightest and
//! their mean spacing, against Δs. And, from the light field and the kernel's rules, how many
//! SLM pixels sum the point and which fraction of them lie outside their own cone.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::chart::{dashed, marker, series, solid};
use super::readme::{depth, depths, max, pct, pcts, range, sig};
use super::{PlaneWaveCrop, Study, StudyError, WAVELENGTH_M, config, span, width_eye_relief_m};
use super::{check_depths, check_pitch, check_positive};
use crate::cgh::{self, Kernel, KernelOptions, PhaseModel, SlmGrid, Walk};
use crate::display::metrics::layout_wavelength;
use crate::display::{Design, Grid, optics};
use crate::lightfield::{self, CameraLayout, LightField};
use crate::metrics::{self, PixelRect};
use crate::plot::{Figure, Lines, Panel, PanelAxes};
use crate::reconstruct::{self, Eye, Setup, View};
use crate::scene::PointSource;

/// Fig. 17's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig17Config {
    /// SLM pixels across.
    pub pixels_x: u32,
    /// SLM pixels down.
    pub pixels_y: u32,
    /// Pixel pitch (m).
    pub pitch_m: f64,
    /// Hogel sides to sweep (pixels; each must divide both SLM sides).
    pub hogel_px: Vec<u32>,
    /// Point depths behind the SLM (m).
    pub depths_m: Vec<f64>,
    /// The point's lateral position along x (m).
    pub point_x_m: f64,
    /// Elemental-image sampling, pixels per degree.
    pub angular_sampling_ppd: f64,
    /// Pupil diameter (m).
    pub pupil_diameter_m: f64,
    /// Image oversampling ([`Setup::oversample`]).
    pub oversample: usize,
    /// Peaks of at least this fraction of the brightest pixel count as copies.
    pub peak_threshold: f64,
}

impl Default for Fig17Config {
    /// 240×120 at 8 um, hogels of 8 to 120 px (64 um to 0.96 mm), depths 6 to 14 mm (inside
    /// eq. 22's DoF, 35 mm, where the cone is smaller than the SLM), the point at 0.2 mm,
    /// 30 px/deg, a 4 mm pupil, oversampling 2, peaks above 10 % (above a square aperture's
    /// sidelobes, 4.7 %).
    fn default() -> Self {
        Fig17Config {
            pixels_x: 240,
            pixels_y: 120,
            pitch_m: 8e-6,
            hogel_px: vec![8, 15, 24, 40, 60, 120],
            depths_m: vec![6e-3, 8e-3, 10e-3, 12e-3, 14e-3],
            point_x_m: 0.2e-3,
            angular_sampling_ppd: 30.0,
            pupil_diameter_m: 4e-3,
            oversample: 2,
            peak_threshold: 0.1,
        }
    }
}

impl Fig17Config {
    fn check(&self) -> Result<(), StudyError> {
        if self.pixels_x < 16 || self.pixels_y < 16 {
            return Err(config("pixels_x", "use at least 16 pixels on each side"));
        }
        check_pitch(self.pitch_m)?;
        if self.hogel_px.is_empty()
            || self.hogel_px.iter().any(|&h| {
                h == 0 || !self.pixels_x.is_multiple_of(h) || !self.pixels_y.is_multiple_of(h)
            })
        {
            return Err(config(
                "hogel_px",
                format!(
                    "{:?}: every hogel side must divide both {} and {}",
                    self.hogel_px, self.pixels_x, self.pixels_y
                ),
            ));
        }
        check_depths("depths_m", &self.depths_m)?;
        let half = self.pixels_x as f64 * self.pitch_m / 2.0;
        if !(self.point_x_m.is_finite() && self.point_x_m.abs() < half) {
            return Err(config(
                "point_x_m",
                format!("must lie over the SLM, within ±{} m", half),
            ));
        }
        check_positive("angular_sampling_ppd", self.angular_sampling_ppd)?;
        check_positive("pupil_diameter_m", self.pupil_diameter_m)?;
        if self.oversample == 0 {
            return Err(config("oversample", "use 1 or more"));
        }
        if !(self.peak_threshold > 0.0 && self.peak_threshold < 1.0) {
            return Err(config("peak_threshold", "must lie between 0 and 1"));
        }
        Ok(())
    }

    fn design(&self, hogel_px: u32) -> Result<Design, StudyError> {
        let (lo, hi) = span(self.depths_m.iter().copied());
        PlaneWaveCrop {
            name: None,
            pitch_m: self.pitch_m,
            pixels: Grid {
                x: self.pixels_x,
                y: self.pixels_y,
            },
            hogels: Grid {
                x: self.pixels_x / hogel_px,
                y: self.pixels_y / hogel_px,
            },
            depth_range_m: (0.5 * lo, 2.0 * hi),
            angular_sampling_ppd: self.angular_sampling_ppd,
        }
        .design()
    }
}

/// One method, hogel size and depth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fig17Row {
    /// `no-window/no-angle-test` or `light-field` (the paper's window and angle test).
    pub method: String,
    /// Hogel side (pixels).
    pub hogel_px: u32,
    /// Hogel width (um).
    pub hogel_um: f64,
    /// Point depth z0 (m).
    pub depth_m: f64,
    /// The radius of the point's cone on the SLM, z0·tan θ (um).
    pub cone_radius_um: f64,
    /// SLM pixels whose sum includes the point.
    pub pixels_summing: usize,
    /// The fraction of those that lie outside the point's diffraction cone.
    pub outside_cone_fraction: f64,
    /// Fraction of the image's energy outside ±Δs/2 of the point: the aliased copies.
    pub copy_energy_fraction: f64,
    /// Peaks along the point's row farther than Δs/2 from it (the copies seen).
    pub copies_on_row: usize,
    /// Mean spacing of the peaks along the row, point included (m; empty with fewer than two).
    pub measured_spacing_m: Option<f64>,
    /// Sec. 7.4's Δs = z0·λ/Δp (m).
    pub spacing_formula_m: f64,
}

/// The SLM pixels whose sum includes the point `q` by the kernel's rules (window and angle
/// test as `options` say), and how many of them lie outside their own diffraction cone.
fn pixels_summing(
    lf: &LightField,
    grid: &SlmGrid,
    q: &Point3<f64>,
    cos_max: f64,
    options: KernelOptions,
) -> (usize, usize) {
    let walk = Walk::new(lf, options);
    let per = lf.view_px();
    let (mut summing, mut outside) = (0usize, 0usize);
    for (v, &(hi, hj)) in lf.views.hogels.iter().enumerate() {
        let Some(k) = (0..per).find(|&k| lf.hit(v, k)) else {
            continue;
        };
        let (x, y) = ((k as u32) % walk.ew, (k as u32) / walk.ew);
        for lj in 0..walk.hh {
            for li in 0..walk.hw {
                let (sx, sy) = walk.window_start(li, lj);
                if !((sx..sx + walk.ww).contains(&x) && (sy..sy + walk.wh).contains(&y)) {
                    continue;
                }
                let p = grid.pixel_center(hi * walk.hw + li, hj * walk.hh + lj);
                let d = q - p;
                let inside = d.dot(&grid.central_ray(&p)) >= cos_max * d.norm();
                if options.angle_test && !inside {
                    continue;
                }
                summing += 1;
                outside += (!inside) as usize;
            }
        }
    }
    (summing, outside)
}

/// The fraction of the image's energy outside ±`spacing`/2 of the point `q`, and the sorted
/// x positions (m) of the peaks of at least `threshold` of the brightest along its row.
fn copies(
    view: &View,
    q: &Point3<f64>,
    spacing: f64,
    threshold: f64,
) -> Result<(f64, Vec<f64>), StudyError> {
    let image = &view.image;
    let g = view.geometry;
    let (px, py) = g.pixel_of(q.x, q.y);
    let half = spacing / 2.0 / g.pitch_m;
    let clamp = |a: f64, n: usize| a.max(0.0).min(n as f64) as usize;
    let (x0, x1) = (
        clamp(px - half, image.width()),
        clamp(px + half, image.width()),
    );
    let (y0, y1) = (
        clamp(py - half, image.height()),
        clamp(py + half, image.height()),
    );
    let copy_energy = metrics::energy_outside_rect(
        image,
        PixelRect {
            x: x0,
            y: y0,
            width: x1 - x0,
            height: y1 - y0,
        },
    )?;
    let mut xs: Vec<f64> = metrics::find_peaks(image, threshold)?
        .iter()
        .filter(|p| (p.y_px - py).abs() < 2.0)
        .map(|p| g.x_m(p.x_px))
        .collect();
    xs.sort_by(f64::total_cmp);
    Ok((copy_energy, xs))
}

/// The kernels compared: without the window and the angle test, and the paper's.
fn methods() -> [(&'static str, KernelOptions); 2] {
    let paper = KernelOptions::default();
    [
        (
            "no-window/no-angle-test",
            KernelOptions {
                window: false,
                angle_test: false,
                ..paper
            },
        ),
        (Kernel::LightField.name(), paper),
    ]
}

/// A short name of a method for the legend.
fn short(method: &str) -> &'static str {
    if method == Kernel::LightField.name() {
        "window + angle test"
    } else {
        "no window, no angle test"
    }
}

impl Study for Fig17Config {
    type Row = Fig17Row;
    const NAME: &'static str = "fig17";
    const ABOUT: &'static str = "Sec. 7.4, Fig. 17: a point sampled outside the pixels' \
        diffraction cone aliases. An SLM of 240×120 pixels of 8 um, plane wave, 532 nm, one \
        point at x = 0.2 mm and depths of 6–14 mm, hogels of 8 to 120 px; its hologram with no \
        sliding window and no angle test (every pixel of a hogel sums every point of its \
        elemental image) against the paper's kernel (window and angle test), reconstructed \
        through a 4 mm pupil focused on the point. Measured: the energy outside ±Δs/2 of the \
        point (the aliased copies), and the spacing of the peaks along its row against sec. \
        7.4's Δs = z0·λ/Δp.";

    /// For each hogel size and depth, the point's hologram without the window and the angle
    /// test and with them, reconstructed and measured for aliased copies; a note after each
    /// hogel size and depth.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<Fig17Row>, StudyError> {
        self.check()?;
        let mut rows = Vec::new();
        for &hogel_px in &self.hogel_px {
            let design = self.design(hogel_px)?;
            let grid = SlmGrid::of(&design);
            let l = layout_wavelength(&design);
            let cos_max = optics::max_deflection_half_angle(l, grid.pitch_m).cos();
            let tan_max = optics::tan_max_deflection(l, grid.pitch_m);
            let setup = Setup {
                slm: grid,
                eye_relief_m: Some(width_eye_relief_m(&grid)),
                oversample: self.oversample,
            };
            for &z0 in &self.depths_m {
                let q = Point3::new(self.point_x_m, 0.0, -z0);
                let views = lightfield::views(&design, CameraLayout::Offset, None)
                    .map_err(|e| config("hogel_px", e.to_string()))?;
                let lf = lightfield::render_primitives(
                    &[],
                    &[PointSource {
                        position: q,
                        colour: [1.0; 3],
                    }],
                    views,
                );
                let spacing = z0 * WAVELENGTH_M / grid.pitch_m;
                for (name, options) in methods() {
                    let (summing, outside) = pixels_summing(&lf, &grid, &q, cos_max, options);
                    let h = cgh::light_field(&lf, &grid, WAVELENGTH_M, PhaseModel::Zero, options);
                    let eye = Eye::focused_at(z0).with_pupil_diameter(self.pupil_diameter_m);
                    let view = reconstruct::reconstruct(&h, &setup, &eye)?;
                    let (copy_energy, xs) = copies(&view, &q, spacing, self.peak_threshold)?;
                    rows.push(Fig17Row {
                        method: name.into(),
                        hogel_px,
                        hogel_um: hogel_px as f64 * grid.pitch_m / 1e-6,
                        depth_m: z0,
                        cone_radius_um: z0 * tan_max / 1e-6,
                        pixels_summing: summing,
                        outside_cone_fraction: if summing > 0 {
                            outside as f64 / summing as f64
                        } else {
                            0.0
                        },
                        copy_energy_fraction: copy_energy,
                        copies_on_row: xs
                            .iter()
                            .filter(|&&x| (x - q.x).abs() > spacing / 2.0)
                            .count(),
                        measured_spacing_m: metrics::mean_spacing(&xs),
                        spacing_formula_m: spacing,
                    });
                }
                progress(&format!("{hogel_px}-px hogels, point at {z0} m"));
            }
        }
        Ok(rows)
    }

    /// The copies' energy over the hogel width and over the sum's reach outside the cone,
    /// and their spacing over depth against sec. 7.4.
    fn chart(&self, rows: &[Fig17Row]) -> Figure {
        const NO_WINDOW: &str = "no-window/no-angle-test";
        let mut energy = Vec::new();
        for &z0 in &self.depths_m {
            for (method, _) in methods() {
                let label = format!("{}, z0 = {:.0} mm", short(method), z0 / 1e-3);
                let points = series(
                    rows,
                    |r| r.method == method && r.depth_m == z0,
                    |r| (r.hogel_um, r.copy_energy_fraction),
                );
                energy.push(if method == Kernel::LightField.name() {
                    dashed(label, points)
                } else {
                    solid(label, points)
                });
            }
        }
        // The same energies against how much of the sum lies outside the cone: the hogel
        // grid's alignment with the cone makes the reach in pixels uneven, this measures it.
        let mut reach = Vec::new();
        for &z0 in &self.depths_m {
            let mut points = series(
                rows,
                |r| r.method == NO_WINDOW && r.depth_m == z0,
                |r| (r.outside_cone_fraction, r.copy_energy_fraction),
            );
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            reach.push(solid(
                format!("no window, no angle test, z0 = {:.0} mm", z0 / 1e-3),
                points,
            ));
        }
        // The paper's kernel sums nothing outside the cone: all its rows sit at x = 0.
        let worst = rows
            .iter()
            .filter(|r| r.method == Kernel::LightField.name())
            .map(|r| r.copy_energy_fraction)
            .fold(0.0, f64::max);
        let clean = vec![marker(
            format!("window + angle test, every row: ≤ {worst:.3}"),
            (0.0, worst),
        )];
        // Spacing over depth at the largest hogel, where the copies are strongest.
        let largest = self.hogel_px.iter().copied().max().unwrap_or(0);
        let at_largest: Vec<&Fig17Row> = rows
            .iter()
            .filter(|r| r.method == NO_WINDOW && r.hogel_px == largest)
            .collect();
        let spacing = vec![
            solid(
                format!("measured, no window/no angle test, {largest}-px hogels"),
                at_largest
                    .iter()
                    .filter_map(|r| r.measured_spacing_m.map(|s| (r.depth_m / 1e-3, s / 1e-3)))
                    .collect(),
            ),
            dashed(
                "sec. 7.4: Δs = z0·λ/Δp",
                at_largest
                    .iter()
                    .map(|r| (r.depth_m / 1e-3, r.spacing_formula_m / 1e-3))
                    .collect(),
            ),
        ];
        let counts = at_largest
            .iter()
            .map(|r| {
                let y = r.measured_spacing_m.unwrap_or(r.spacing_formula_m) / 1e-3;
                marker(format!("{} copies", r.copies_on_row), (r.depth_m / 1e-3, y))
            })
            .collect();
        Figure {
            title: format!(
                "Fig. 17: sampling outside the diffraction cone, {}×{} at {} um, plane wave, 532 nm, point at x = {} mm",
                self.pixels_x,
                self.pixels_y,
                self.pitch_m / 1e-6,
                self.point_x_m / 1e-3
            ),
            panels: vec![
                Panel::Lines(Lines {
                    axes: PanelAxes::new(
                        "energy in aliased copies (outside ±Δs/2 of the point)",
                        "hogel width = light field's reach beyond the cone (um)",
                        "fraction of the image's energy",
                    )
                    .log_x(true),
                    curves: energy,
                    ..Lines::default()
                }),
                Panel::Lines(Lines {
                    axes: PanelAxes::new(
                        "copy energy against the sum's reach outside the cone",
                        "fraction of the pixels summing the point that lie outside its cone",
                        "fraction of the image's energy",
                    ),
                    curves: reach,
                    markers: clean,
                    ..Lines::default()
                }),
                Panel::Lines(Lines {
                    axes: PanelAxes::new(
                        "spacing of the copies along the point's row",
                        "point depth z0 (mm)",
                        "spacing (mm)",
                    ),
                    curves: spacing,
                    markers: counts,
                    ..Lines::default()
                }),
            ],
            panel_width: 620,
            height: 560,
        }
    }

    /// The copies' energy and spacing without the window and the angle test; what is left
    /// with them.
    fn findings(&self, rows: &[Fig17Row]) -> Vec<String> {
        let paper = Kernel::LightField.name();
        let aliased: Vec<&Fig17Row> = rows.iter().filter(|r| r.method != paper).collect();
        let clean: Vec<&Fig17Row> = rows.iter().filter(|r| r.method == paper).collect();
        let mut out = Vec::new();
        if let (Some(energy), Some(hogels), Some(depths)) = (
            pcts(aliased.iter().map(|r| r.copy_energy_fraction), 2),
            range(aliased.iter().map(|r| f64::from(r.hogel_px)), |v| {
                format!("{v}")
            }),
            depths(aliased.iter().map(|r| r.depth_m)),
        ) {
            out.push(format!(
                "Without the window and the angle test the copies hold {energy} of the image's \
                 energy (hogels of {hogels} px, points at {depths})."
            ));
        }
        // Spacing, where two or more peaks were found on the point's row.
        let spaced: Vec<(&Fig17Row, f64)> = aliased
            .iter()
            .filter_map(|r| Some((*r, r.measured_spacing_m?)))
            .collect();
        let error = max(spaced
            .iter()
            .map(|(r, s)| (s - r.spacing_formula_m).abs() / r.spacing_formula_m));
        let largest = spaced.iter().map(|(r, _)| r.hogel_px).max();
        let example = spaced
            .iter()
            .filter(|(r, _)| Some(r.hogel_px) == largest)
            .collect::<Vec<_>>();
        if let (Some(error), Some((r, s))) = (error, example.get(example.len() / 2)) {
            out.push(format!(
                "Where two or more peaks lie on the point's row ({} of {} cases) they are \
                 spaced z0·λ/Δp to within {} ({} mm against {} at {} with {}-px hogels).",
                spaced.len(),
                aliased.len(),
                pct(error, 2),
                sig(s / 1e-3, 4),
                sig(r.spacing_formula_m / 1e-3, 4),
                depth(r.depth_m),
                r.hogel_px
            ));
        }
        if let (Some(energy), Some(copies)) = (
            pcts(clean.iter().map(|r| r.copy_energy_fraction), 2),
            clean.iter().map(|r| r.copies_on_row).max(),
        ) {
            let copies = match copies {
                0 => "there are no copies".to_string(),
                n => format!("up to {n} peaks stand away from the point"),
            };
            out.push(format!(
                "With the window and the angle test {energy} of the energy lies outside \
                 ±Δs/2 of the point, and {copies} on its row."
            ));
        }
        out
    }
}
