//! Picking a hogel size: each candidate hogel grid of one design predicted (eq. 16's
//! error-free fraction; the sub-aperture spot λ/w_h of a light-field sample that radiates only
//! through its own hogel, against the pupil's λ/footprint; the cost model's point-pixel pairs
//! per frame) and measured (validation of the paper's method against one reference, made once
//! from the scene, on pixels every grid shares), and the recommendation: the cheapest grid by
//! the cost model that meets the tolerance. Measured seconds on a shared machine move by 2×
//! between runs, so they are reported, not ranked on.

use serde::{Deserialize, Serialize};

use super::readme::{num, sig};
use super::{Study, StudyError};
use crate::cgh::Method;
use crate::display::{Design, DesignSpec, evaluate};
use crate::plot::{Curve, Figure, Lines, Marker, Panel, PanelAxes};
use crate::scene::{self, Scene, SceneParams};
use crate::validate::{self, Plan, Report, Request, Site};

/// A hogel-size study: a design, a scene, the grids to try and the tolerance.
#[derive(Debug, Clone)]
pub struct HogelStudy {
    /// The design; each candidate changes only its hogel grid.
    pub spec: DesignSpec,
    /// The scene's name or path, as the record keeps it.
    pub scene_name: String,
    /// The scene, fitted to the design's viewing volume.
    pub scene: Scene,
    /// Hogel grids (columns, rows) to try.
    pub grids: Vec<(u32, u32)>,
    /// Pass when the worst PSNR against the reference is at least this, dB.
    pub tolerance_db: f64,
    /// The compared crop's side, pixels (`None`: the pupil's footprint).
    pub reference_px: Option<u32>,
}

impl Default for HogelStudy {
    /// The prototype and the bunny, at its own 16x9 hogels and two finer grids.
    fn default() -> Self {
        let spec = DesignSpec::prototype();
        let design = Design::from_spec(&spec).expect("the prototype is a valid design");
        let params = SceneParams::for_design(&design);
        let bunny = scene::builtin("bunny", &params).expect("the bunny is built in");
        HogelStudy {
            spec,
            scene_name: "bunny".into(),
            scene: scene::fit(&bunny, &params),
            grids: vec![(16, 9), (32, 18), (64, 36)],
            tolerance_db: 30.0,
            reference_px: None,
        }
    }
}

/// One hogel-size candidate, predicted and measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HogelRow {
    /// The grid, `COLUMNSxROWS`.
    pub hogels: String,
    /// Hogel width, mm (of the virtual SLM behind an eyepiece).
    pub hogel_mm: f64,
    /// Eq. 16's error-free fraction w3/w2, the worst wavelength.
    pub error_free_fraction: f64,
    /// The cost model's point-pixel pairs per RGB frame.
    pub pairs_per_frame: u64,
    /// The worst PSNR against the reference, dB.
    pub worst_psnr_db: f64,
    /// The lowest SSIM.
    pub worst_ssim: f64,
    /// Extrapolated seconds per RGB frame, this machine.
    pub frame_s: f64,
    /// Whether it met the tolerance.
    pub passed: bool,
    /// The sub-aperture spot of one light-field sample, λ/w_h at the design's longest
    /// wavelength (arcmin): its spread once the hogel is narrower than the pupil's footprint.
    pub subaperture_arcmin: f64,
    /// The same for the pupil's footprint on the SLM at the scene's far depth (arcmin): what
    /// a sample spreads by when its hogel is wider than that.
    pub footprint_arcmin: f64,
    /// Four-hogel corners of this grid inside the compared pixels.
    pub hogel_corners: u32,
    /// The reference's id: the same for every row.
    pub reference_id: String,
    /// The reference's agreement with itself at half its sampling (dB).
    pub reference_converged_db: f64,
}

/// A candidate's validation: what was asked, the design and the record.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The validation asked for (the candidate's spec, the scene, the plan).
    pub request: Request,
    /// The candidate design.
    pub design: Design,
    /// Its record.
    pub report: Report,
}

impl HogelStudy {
    /// The validation plan every candidate runs: the paper's method at the centre, its crop
    /// on a hogel corner every grid of the study shares.
    pub fn plan(&self) -> Plan {
        let align = super::shared_corners(&self.spec, &self.grids);
        Plan {
            methods: vec![Method::paper()],
            tolerance_psnr_db: self.tolerance_db,
            sites: vec![Site::Centre],
            reference_px: self.reference_px,
            align_px: align,
            ..Plan::default()
        }
    }

    /// Predict and measure every grid against one reference: the rows and each candidate's
    /// validation.
    pub fn measure(
        &self,
        progress: &mut dyn FnMut(&str),
    ) -> Result<(Vec<HogelRow>, Vec<Measured>), StudyError> {
        let plan = self.plan();
        let mut rows = Vec::new();
        let mut measured = Vec::new();
        let mut reference = None;
        for &(hx, hy) in &self.grids {
            let spec = DesignSpec {
                hogels: Some(format!("{hx}x{hy}")),
                ..self.spec.clone()
            };
            let design = Design::from_spec(&spec).map_err(|e| StudyError::Config {
                field: "grids",
                reason: format!("{hx}x{hy}: {e}"),
            })?;
            let model = evaluate(&design);
            let error_free = model
                .per_wavelength
                .iter()
                .map(|w| w.error_free_fraction)
                .fold(1.0, f64::min);
            if reference.is_none() {
                reference = Some(validate::reference(&design, &self.scene, &plan)?);
                progress("reference");
            }
            let reference = reference.as_ref().expect("made above");
            let report =
                validate::validate_against(&design, &self.scene, &plan, reference, |step| {
                    progress(&format!("{hx}x{hy} hogels: {step}"))
                })?;
            let m = &report.methods[0];
            let (sub, foot) = spots(&design, &report);
            rows.push(HogelRow {
                hogels: format!("{hx}x{hy}"),
                hogel_mm: model.hogel_size_mm[0],
                error_free_fraction: error_free,
                pairs_per_frame: model.pairs_per_frame,
                worst_psnr_db: m.worst_psnr_db,
                worst_ssim: m.worst_ssim,
                frame_s: m.frame_s,
                passed: m.passed,
                subaperture_arcmin: sub,
                footprint_arcmin: foot,
                hogel_corners: report.sites[0].hogel_corners.first().map_or(0, |c| c.1),
                reference_id: report.reference.id.clone(),
                reference_converged_db: report.reference.converged_db,
            });
            measured.push(Measured {
                request: Request {
                    spec,
                    scene: self.scene_name.clone(),
                    fit: true,
                    plan: plan.clone(),
                },
                design,
                report,
            });
        }
        Ok((rows, measured))
    }
}

/// A light-field sample's spread in arcmin at the longest wavelength: λ/w_h through its own
/// hogel, and λ/footprint through the pupil's footprint at the scene's far depth.
fn spots(design: &Design, report: &Report) -> (f64, f64) {
    let l = design.wavelengths_m.iter().cloned().fold(0.0, f64::max);
    let eff = design
        .effective()
        .expect("a validated design has an effective SLM");
    let hogel_m = eff.pitch_m * (eff.pixels.x / design.hogels.x) as f64;
    let far_m = report.sites[0]
        .depths_mm
        .iter()
        .cloned()
        .fold(0.0, f64::max)
        * 1e-3;
    let pupil_z = eff.focal_length_m.unwrap_or(0.0);
    let footprint = crate::reconstruct::DEFAULT_PUPIL_DIAMETER_M * far_m / (pupil_z + far_m);
    let arcmin = |rad: f64| rad.to_degrees() * 60.0;
    (arcmin(l / hogel_m), arcmin(l / footprint.max(1e-9)))
}

impl Study for HogelStudy {
    type Row = HogelRow;
    const NAME: &'static str = "hogel";
    const ABOUT: &'static str = "Picking a hogel size: the prototype and the bunny at its own \
        16x9 hogels and two finer grids, each predicted (eq. 16's error-free fraction; the \
        sub-aperture spot λ/w_h of a light-field sample that radiates only through its own \
        hogel, against the pupil's λ/footprint; the cost model's point-pixel pairs per frame) \
        and measured (the paper's method validated against one reference, made once from the \
        scene, on pixels every grid shares). The recommendation is the cheapest grid by the \
        cost model that meets the tolerance. Measured seconds on a shared machine move by 2× \
        between runs, so they are reported, not ranked on.";

    /// Predict and measure every grid.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<HogelRow>, StudyError> {
        Ok(self.measure(progress)?.0)
    }

    /// The chart: measured error, predicted error-free fraction, and cost, over hogel size.
    fn chart(&self, rows: &[HogelRow]) -> Figure {
        let design_name =
            Design::from_spec(&self.spec).map_or_else(|_| "design".into(), |d| d.name);
        let over_size = |value: fn(&HogelRow) -> f64| -> Vec<(f64, f64)> {
            rows.iter().map(|r| (r.hogel_mm, value(r))).collect()
        };
        let panel = |title: &str, y_label: &str, log_y: bool, curves: Vec<Curve>| {
            Panel::Lines(Lines {
                axes: PanelAxes::new(title, "hogel size (mm, virtual SLM)", y_label)
                    .log_x(true)
                    .log_y(log_y),
                curves,
                vlines: Vec::new(),
                markers: Vec::new(),
            })
        };
        let tolerance = self.tolerance_db;
        let mut measured = panel(
            "measured error against the reference",
            "worst PSNR (dB)",
            false,
            vec![
                Curve {
                    label: "light-field f32".into(),
                    points: over_size(|r| r.worst_psnr_db.min(99.0)),
                    dashed: false,
                },
                Curve {
                    label: format!("tolerance {tolerance} dB"),
                    points: rows.iter().map(|r| (r.hogel_mm, tolerance)).collect(),
                    dashed: true,
                },
            ],
        );
        if let Panel::Lines(lines) = &mut measured {
            lines.markers = rows
                .iter()
                .map(|r| Marker {
                    label: r.hogels.clone(),
                    x: r.hogel_mm,
                    y: r.worst_psnr_db.min(99.0),
                })
                .collect();
        }
        Figure {
            title: format!(
                "{design_name}: hogel size, predicted and measured ({})",
                self.scene.name
            ),
            panels: vec![
                measured,
                panel(
                    "predicted: error-free fraction (eq. 16)",
                    "error-free fraction w3/w2",
                    false,
                    vec![Curve {
                        label: "eq. 16, worst wavelength".into(),
                        points: over_size(|r| r.error_free_fraction),
                        dashed: false,
                    }],
                ),
                panel(
                    "cost",
                    "seconds per RGB frame (extrapolated)",
                    true,
                    vec![Curve {
                        label: "render + hologram, this machine".into(),
                        points: over_size(|r| r.frame_s),
                        dashed: false,
                    }],
                ),
            ],
            panel_width: 560,
            height: 440,
        }
    }

    /// Each grid predicted and measured, and the recommendation.
    fn findings(&self, rows: &[HogelRow]) -> Vec<String> {
        let tolerance = num(self.tolerance_db, 3);
        let mut out: Vec<String> = rows
            .iter()
            .map(|r| {
                format!(
                    "{} ({} mm hogels): worst PSNR {} dB (SSIM {}), {} the {tolerance} dB \
                     tolerance; eq. 16's error-free fraction {}, {} point-pixel pairs per frame, \
                     a sample's sub-aperture spot {}′ against the pupil footprint's {}′.",
                    r.hogels,
                    sig(r.hogel_mm, 3),
                    sig(r.worst_psnr_db, 3),
                    sig(r.worst_ssim, 3),
                    if r.passed { "meeting" } else { "missing" },
                    sig(r.error_free_fraction, 3),
                    num(r.pairs_per_frame as f64, 3),
                    sig(r.subaperture_arcmin, 2),
                    sig(r.footprint_arcmin, 2),
                )
            })
            .collect();
        if !rows.is_empty() {
            out.push(match recommend(rows) {
                Some(i) => format!(
                    "The cheapest grid by the cost model that meets the tolerance is {}.",
                    rows[i].hogels
                ),
                None => format!("No grid meets the {tolerance} dB tolerance."),
            });
        }
        out
    }
}

/// The recommendation: the row of the cheapest grid by the cost model that passed.
pub fn recommend(rows: &[HogelRow]) -> Option<usize> {
    (0..rows.len())
        .filter(|&i| rows[i].passed)
        .min_by_key(|&i| rows[i].pairs_per_frame)
}
