//! Picking a hogel size: each candidate hogel grid of one design predicted (eq. 16's
//! error-free fraction, the cost model's point-pixel pairs per frame) and measured (validation
//! of the paper's method against the reference on the centre and corner tiles), and the
//! recommendation: the cheapest grid by the cost model that meets the tolerance. Measured
//! seconds on a shared machine move by 2× between runs, so they are reported, not ranked on.

use serde::Serialize;

use super::{Study, StudyError};
use crate::cgh::Method;
use crate::display::{Design, DesignSpec, evaluate};
use crate::plot::{Curve, Figure, Lines, Marker, Panel};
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
    /// The N×N pixels of each tile validated, at its corner farthest from the SLM centre.
    pub reference_px: u32,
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
            reference_px: 48,
        }
    }
}

/// One hogel-size candidate, predicted and measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// The validation plan every candidate runs: the paper's method on the centre and
    /// corner tiles.
    pub fn plan(&self) -> Plan {
        Plan {
            methods: vec![Method::paper()],
            tolerance_psnr_db: self.tolerance_db,
            sites: vec![Site::Centre, Site::Corner],
            reference_px: Some(self.reference_px),
            ..Plan::default()
        }
    }

    /// Predict and measure every grid: the rows and each candidate's validation.
    pub fn measure(
        &self,
        progress: &mut dyn FnMut(&str),
    ) -> Result<(Vec<HogelRow>, Vec<Measured>), StudyError> {
        let plan = self.plan();
        let mut rows = Vec::new();
        let mut measured = Vec::new();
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
            let report = validate::validate(&design, &self.scene, &plan, |step| {
                progress(&format!("{hx}x{hy} hogels: {step}"))
            })?;
            let m = &report.methods[0];
            rows.push(HogelRow {
                hogels: format!("{hx}x{hy}"),
                hogel_mm: model.hogel_size_mm[0],
                error_free_fraction: error_free,
                pairs_per_frame: model.pairs_per_frame,
                worst_psnr_db: m.worst_psnr_db,
                worst_ssim: m.worst_ssim,
                frame_s: m.frame_s,
                passed: m.passed,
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

impl Study for HogelStudy {
    type Row = HogelRow;
    const NAME: &'static str = "hogel";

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
                title: title.into(),
                x_label: "hogel size (mm, virtual SLM)".into(),
                y_label: y_label.into(),
                log_x: true,
                log_y,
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
}

/// The recommendation: the row of the cheapest grid by the cost model that passed.
pub fn recommend(rows: &[HogelRow]) -> Option<usize> {
    (0..rows.len())
        .filter(|&i| rows[i].passed)
        .min_by_key(|&i| rows[i].pairs_per_frame)
}
