//! Fig. 14 (sec. 7.5): a point's spot over depth for two SLMs of one width, 1920×1080 at 8 um
//! and 3840×2160 at 4 um, against eqs. 25/26.
//!
//! **Sizes.** Reconstructing the paper's full SLMs takes minutes, so the SLMs are cropped
//! proportionally as in `tests/it/reconstruct.rs`: pixels and every distance along z divided by
//! the same factor, which keeps z0/z_min (eq. 22), Δp and eq. 25's z0·λ/w_s unchanged. Depths
//! in the rows are the paper's (uncropped) depths; the crop's are beside them.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::chart::{dashed, runs, solid, vline};
use super::readme::{and_list, depth, max, pct, pcts, range, sig};
use super::{Study, StudyError, WAVELENGTH_M, check_depths, config, log_space};
use super::{whole, width_eye_relief_m};
use crate::cgh::{self, Emitter, SlmGrid};
use crate::display::Grid;
use crate::metrics;
use crate::plot::{Figure, Lines, Panel, PanelAxes};
use crate::reconstruct::{self, Eye, Setup};

/// Fig. 14's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig14Config {
    /// The crop factor c: 1920×1080 at 8 um becomes (1920/c)×(1080/c), 3840×2160 at 4 um
    /// becomes (3840/c)×(2160/c), and every depth is divided by c.
    pub crop: u32,
    /// Point depths behind the SLM at the paper's scale (m), before the crop.
    pub depths_m: Vec<f64>,
    /// Pupil diameter (m); large enough to pass every ray of the point's aperture.
    pub pupil_diameter_m: f64,
    /// Image oversampling ([`Setup::oversample`]) for points nearer than 1.5 DoF, whose
    /// lobe (about one pitch) needs fine sampling.
    pub oversample_near: usize,
    /// Image oversampling for points beyond 1.5 DoF (cheaper; their lobe is wide).
    pub oversample_far: usize,
}

impl Default for Fig14Config {
    /// ÷16, 12 depths log-spaced from 25 mm to 2 m, a 3.5 mm pupil (it passes the 4 um SLM's
    /// widest aperture, 3.3 mm across at its DoF), oversampling 4 nearer than
    /// 1.5 DoF and 2 beyond.
    fn default() -> Self {
        Fig14Config {
            crop: 16,
            depths_m: log_space(25e-3, 2.0, 12),
            pupil_diameter_m: 3.5e-3,
            oversample_near: 4,
            oversample_far: 2,
        }
    }
}

/// One point of Fig. 14.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpotRow {
    /// The uncropped SLM, e.g. "1920x1080 8um".
    pub slm: String,
    /// Pixels across the cropped SLM.
    pub crop_pixels_x: u32,
    /// Pixels down the cropped SLM.
    pub crop_pixels_y: u32,
    /// Pixel pitch (um).
    pub pitch_um: f64,
    /// The point's depth at the paper's scale (m).
    pub depth_m: f64,
    /// The point's depth on the cropped SLM (m).
    pub crop_depth_m: f64,
    /// The uncropped SLM's depth of field w_s·Δp/λ (eq. 22, m).
    pub dof_m: f64,
    /// Measured main lobe along x, peak to first null (um).
    pub measured_x_um: f64,
    /// Measured main lobe along y, peak to first null (um).
    pub measured_y_um: f64,
    /// Eqs. 25/26: max(Δp, z0·λ/w_s) (um).
    pub formula_um: f64,
    /// Whether the pupil cut the field (the spot is then the eye's, not the display's).
    pub pupil_clipped: bool,
}

impl Study for Fig14Config {
    type Row = SpotRow;
    const NAME: &'static str = "fig14";
    const ABOUT: &'static str = "Sec. 7.5, Fig. 14: a point's spot over depth. A unit point on \
        the axis at 12 depths log-spaced from 25 mm to 2 m, plane wave, 532 nm, the eye focused \
        on it, for 1920×1080 at 8 um and 3840×2160 at 4 um (the same 15.36 mm width). \
        **Proportional crop ÷16** (120×68 and 240×135, every depth ÷16, as in \
        `tests/it/reconstruct.rs`), which keeps z0/DoF, Δp and z0·λ/w_s; the depths are the \
        paper's. The measured main lobe (peak to first null, along x) is compared with eqs. \
        25/26, max(Δp, z0·λ/w_s), and inside the depth of field (eq. 22, w_s·Δp/λ) with the \
        Airy lobe of the cone's disc, 1.22·Δp·cos θ.";

    /// A unit point on the axis (on a pixel centre) at each depth for the 1920×1080, 8 um and
    /// the 3840×2160, 4 um SLMs (the same 15.36 mm width), plane wave, 532 nm, the eye at the
    /// crop's eq. 3 eye relief focused on the point; the measured main lobe against eqs.
    /// 25/26. A note after each point.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<SpotRow>, StudyError> {
        if self.crop == 0 || self.crop > 1080 {
            return Err(config("crop", "must be between 1 and 1080"));
        }
        check_depths("depths_m", &self.depths_m)?;
        let c = self.crop;
        let slms = [
            ("1920x1080 8um", 1920, 1080, 8e-6),
            ("3840x2160 4um", 3840, 2160, 4e-6),
        ];
        let crop_slm = |nx: u32, ny: u32, pitch_m: f64| SlmGrid {
            pitch_m,
            pixels: Grid {
                x: nx.div_ceil(c).max(1),
                y: ny.div_ceil(c).max(1),
            },
            focal_length_m: None,
        };
        // One eye relief for both (the coarse SLM's, the farther one), so both are seen alike.
        let eye_relief_m = width_eye_relief_m(&crop_slm(1920, 1080, 8e-6));
        let mut rows = Vec::new();
        for (name, nx, ny, pitch_m) in slms {
            let slm = crop_slm(nx, ny, pitch_m);
            let w_full = nx as f64 * pitch_m;
            let w_crop = slm.pixels.x as f64 * pitch_m;
            let crop_dof_m = w_crop * pitch_m / WAVELENGTH_M;
            let centre = slm.pixel_center(slm.pixels.x / 2, slm.pixels.y / 2);
            for &depth_m in &self.depths_m {
                let z0 = depth_m / c as f64;
                let q = Point3::new(centre.x, centre.y, -z0);
                let h = cgh::direct(
                    &[Emitter {
                        position: q,
                        amplitude: 1.0,
                        phase: 0.0,
                    }],
                    &slm,
                    whole(&slm),
                    WAVELENGTH_M,
                    true,
                );
                let eye = Eye::focused_at(z0).with_pupil_diameter(self.pupil_diameter_m);
                let setup = Setup {
                    slm,
                    eye_relief_m: Some(eye_relief_m),
                    oversample: if z0 < 1.5 * crop_dof_m {
                        self.oversample_near
                    } else {
                        self.oversample_far
                    },
                };
                let view = reconstruct::reconstruct(&h, &setup, &eye)?;
                let s = metrics::spot_size(&view.image, view.geometry.pitch_m)?;
                let um = |v: Option<f64>| v.map_or(f64::NAN, |v| v / 1e-6);
                rows.push(SpotRow {
                    slm: name.into(),
                    crop_pixels_x: slm.pixels.x,
                    crop_pixels_y: slm.pixels.y,
                    pitch_um: pitch_m / 1e-6,
                    depth_m,
                    crop_depth_m: z0,
                    dof_m: w_full * pitch_m / WAVELENGTH_M,
                    measured_x_um: um(s.x.peak_to_null_m),
                    measured_y_um: um(s.y.peak_to_null_m),
                    formula_um: pitch_m.max(z0 * WAVELENGTH_M / w_crop) / 1e-6,
                    pupil_clipped: view.pupil_clipped,
                });
                progress(&format!("{name}, point at {depth_m:.3} m"));
            }
        }
        Ok(rows)
    }

    /// Per SLM, the measured lobe and eqs. 25/26 over depth (log-log), its DoF marked.
    fn chart(&self, rows: &[SpotRow]) -> Figure {
        let mut curves = Vec::new();
        let mut vlines = Vec::new();
        for name in runs(rows, |r| r.slm.as_str()) {
            let of: Vec<&SpotRow> = rows.iter().filter(|r| r.slm == name).collect();
            curves.push(solid(
                format!("{name}, measured"),
                of.iter().map(|r| (r.depth_m, r.measured_x_um)).collect(),
            ));
            curves.push(dashed(
                format!("{name}, eqs. 25/26"),
                of.iter().map(|r| (r.depth_m, r.formula_um)).collect(),
            ));
            vlines.push(vline(
                format!("DoF {:.0} mm ({} um)", of[0].dof_m * 1e3, of[0].pitch_um),
                of[0].dof_m,
            ));
        }
        let crop = rows
            .first()
            .map_or(1.0, |r| (r.depth_m / r.crop_depth_m).round());
        Figure {
            title: format!(
                "Fig. 14: a point's spot over depth, 532 nm, plane wave (SLMs and depths cropped ÷{crop:.0})"
            ),
            panels: vec![Panel::Lines(Lines {
                axes: PanelAxes::new(
                    "main lobe, peak to first null, along x",
                    "point depth (m, paper scale)",
                    "spot size (um)",
                )
                .log_x(true)
                .log_y(true),
                curves,
                vlines,
                ..Lines::default()
            })],
            panel_width: 900,
            height: 600,
        }
    }

    /// Per SLM: the lobe against eqs. 25/26 beyond 2.5 DoF and just past the DoF, and the
    /// Airy lobe well inside it.
    fn findings(&self, rows: &[SpotRow]) -> Vec<String> {
        let slms: Vec<Vec<&SpotRow>> = runs(rows, |r| r.slm.as_str())
            .into_iter()
            .map(|name| rows.iter().filter(|r| r.slm == name).collect())
            .collect();
        let off = |r: &SpotRow, to_um: f64| (r.measured_x_um - to_um).abs() / to_um;
        let off_formula = |keep: fn(&SpotRow) -> bool| {
            max(rows
                .iter()
                .filter(|r| keep(r))
                .map(|r| off(r, r.formula_um)))
        };
        let mut out = Vec::new();
        let far = |r: &SpotRow| r.depth_m >= 2.5 * r.dof_m;
        if let Some(error) = off_formula(far) {
            let each = |f: &dyn Fn(&SpotRow) -> String, of: &[&SpotRow]| {
                let mut items: Vec<String> = of.iter().map(|r| f(r)).collect();
                items.dedup();
                and_list(&items)
            };
            let firsts: Vec<&SpotRow> = slms
                .iter()
                .filter_map(|of| of.iter().copied().find(|r| far(r)))
                .collect();
            let deepest: Vec<&SpotRow> = slms
                .iter()
                .filter_map(|of| {
                    let by_depth = |a: &&SpotRow, b: &&SpotRow| a.depth_m.total_cmp(&b.depth_m);
                    of.iter().copied().max_by(by_depth)
                })
                .collect();
            out.push(format!(
                "Beyond 2.5 DoF (DoF {}) the main lobe is within {} of eqs. 25/26's \
                 max(Δp, z0·λ/w_s), from {} on: {} um at {} against {} um.",
                each(&|r| format!("{} on the {}", depth(r.dof_m), r.slm), &firsts),
                pct(error, 2),
                each(&|r| depth(r.depth_m), &firsts),
                each(&|r| sig(r.measured_x_um, 3), &deepest),
                each(&|r| depth(r.depth_m), &deepest),
                each(&|r| sig(r.formula_um, 3), &deepest),
            ));
        }
        if let Some(error) = off_formula(|r| r.depth_m > r.dof_m && r.depth_m < 2.5 * r.dof_m) {
            out.push(format!(
                "Between the DoF and 2.5 DoF it differs from eqs. 25/26 by up to {}.",
                pct(error, 2)
            ));
        }
        // Well inside the DoF the whole cone draws the point: the Airy lobe of its disc.
        let inside: Vec<String> = slms
            .iter()
            .filter_map(|of| {
                let near: Vec<&SpotRow> = of
                    .iter()
                    .copied()
                    .filter(|r| r.depth_m < 0.5 * r.dof_m)
                    .collect();
                let r = near.first()?;
                let theta = (WAVELENGTH_M / (2.0 * r.pitch_um * 1e-6)).asin();
                let airy_um = 1.22 * r.pitch_um * theta.cos();
                Some(format!(
                    "{} um on the {} against {} um (off by {})",
                    range(near.iter().map(|r| r.measured_x_um), |v| sig(v, 3))?,
                    r.slm,
                    sig(airy_um, 3),
                    pcts(near.iter().map(|r| off(r, airy_um)), 2)?
                ))
            })
            .collect();
        if !inside.is_empty() {
            out.push(format!(
                "Nearer than half the DoF the spot is the Airy lobe of the cone's disc, \
                 1.22·Δp·cos θ, not Δp: {}.",
                and_list(&inside)
            ));
        }
        out
    }
}
