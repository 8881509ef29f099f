//! What a light-field sample's phase does to each method: the paper's kernel, the holographic
//! stereograms and OLAS, each with independent phases per sample (`phase:sample`, the paper's)
//! and with one phase per surface cell shared by every view that sees it (`phase:surface`),
//! over hogel sizes, on the bunny and the occluders, through the validation (one reference per
//! scene, made from the scene alone, on pixels every grid shares).
//!
//! Trimmed like the speed-against-accuracy sweep to fit two cores: the prototype's optics per
//! pixel at one wavelength (515 nm), a 2 mm pupil, the centre site, one timed run.

use serde::Serialize;

use super::{Study, StudyError};
use crate::cgh::Method;
use crate::cgh::method::PhaseSetting;
use crate::display::{Design, DesignSpec, evaluate};
use crate::plot::{Curve, Figure, Lines, Panel, PanelAxes};
use crate::scene::{self, SceneParams};
use crate::validate::{self, Plan, Site};

/// The study: a design, its scenes, the hogel grids, the methods and the phase models.
#[derive(Debug, Clone)]
pub struct PhaseModelsStudy {
    /// The design; each candidate changes only its hogel grid.
    pub spec: DesignSpec,
    /// Built-in scenes, by name.
    pub scenes: Vec<String>,
    /// Hogel grids (columns, rows).
    pub grids: Vec<(u32, u32)>,
    /// Methods without a phase setting; each runs under every phase model.
    pub methods: Vec<Method>,
    /// The phase models.
    pub phases: Vec<PhaseSetting>,
    /// The pupil's diameter, m.
    pub pupil_m: f64,
}

impl Default for PhaseModelsStudy {
    /// The prototype at 515 nm, its 16x9 hogels and two finer grids, the bunny and the
    /// occluders; the paper's kernel, both stereograms and OLAS (its default hop, a quarter of
    /// the hogel); independent and per-surface phases.
    fn default() -> Self {
        let method = |label: &str| label.parse::<Method>().expect("a valid label");
        PhaseModelsStudy {
            spec: DesignSpec {
                wavelength_nm: Some(vec![515.0]),
                ..DesignSpec::prototype()
            },
            scenes: vec!["bunny".into(), "occluders".into()],
            grids: vec![(16, 9), (32, 18), (64, 36)],
            methods: vec![
                method("light-field/f32"),
                method("stereogram"),
                method("stereogram/compensated"),
                method("olas"),
            ],
            phases: vec![PhaseSetting::Sample, PhaseSetting::Surface],
            pupil_m: 2e-3,
        }
    }
}

/// One method under one phase model at one hogel grid on one scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseRow {
    /// The scene.
    pub scene: String,
    /// The grid, `COLUMNSxROWS`.
    pub hogels: String,
    /// Hogel width, mm (of the virtual SLM behind the eyepiece).
    pub hogel_mm: f64,
    /// The method without its phase setting.
    pub method: String,
    /// The phase model (`sample`, `surface`).
    pub phase: String,
    /// The worst PSNR against the reference over pupils and depths, dB.
    pub worst_psnr_db: f64,
    /// The lowest SSIM.
    pub worst_ssim: f64,
    /// Classes of the expected intensity.
    pub subsets: u32,
    /// Their agreement with twice as many (dB): how well the expected intensity is known.
    pub subsets_agree_db: f64,
    /// Seconds per RGB frame: measured whole for the FFT methods, else extrapolated.
    pub frame_s: f64,
    /// Whether `frame_s` was measured on whole frames.
    pub frame_measured: bool,
    /// The reference's id (one per scene).
    pub reference_id: String,
}

impl PhaseModelsStudy {
    /// Every method under every phase model: the methods of the validation plan.
    pub fn labelled(&self) -> Vec<Method> {
        self.methods
            .iter()
            .flat_map(|m| {
                self.phases.iter().map(move |&p| Method {
                    phase: Some(p),
                    ..*m
                })
            })
            .collect()
    }

    /// The plan every candidate runs: the centre site, its crop on a hogel corner every grid
    /// shares, one timed run.
    pub fn plan(&self) -> Result<Plan, StudyError> {
        let design = Design::from_spec(&self.spec).map_err(|e| StudyError::Config {
            field: "spec",
            reason: e.to_string(),
        })?;
        let slm = design.effective().map_err(|e| StudyError::Config {
            field: "spec",
            reason: e.to_string(),
        })?;
        let align = self.grids.iter().fold((1, 1), |(ax, ay), &(hx, hy)| {
            (
                validate::lcm(ax, slm.pixels.x / hx),
                validate::lcm(ay, slm.pixels.y / hy),
            )
        });
        Ok(Plan {
            methods: self.labelled(),
            sites: vec![Site::Centre],
            pupil_diameter_m: self.pupil_m,
            align_px: Some(align),
            timing_s: 0.0,
            ..Plan::default()
        })
    }
}

impl Study for PhaseModelsStudy {
    type Row = PhaseRow;
    const NAME: &'static str = "phase_models";

    /// Validate every grid on every scene against the scene's one reference.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<PhaseRow>, StudyError> {
        let plan = self.plan()?;
        let mut rows = Vec::new();
        for name in &self.scenes {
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
                let params = SceneParams::for_design(&design);
                let scene = scene::builtin(name, &params)
                    .map(|s| scene::fit(&s, &params))
                    .map_err(|e| StudyError::Config {
                        field: "scenes",
                        reason: format!("{name}: {e}"),
                    })?;
                if reference.is_none() {
                    reference = Some(validate::reference(&design, &scene, &plan)?);
                    progress(&format!("{name}: reference"));
                }
                let reference = reference.as_ref().expect("made above");
                let report =
                    validate::validate_against(&design, &scene, &plan, reference, |step| {
                        progress(&format!("{name} {hx}x{hy}: {step}"))
                    })?;
                let hogel_mm = evaluate(&design).hogel_size_mm[0];
                for m in &report.methods {
                    rows.push(PhaseRow {
                        scene: name.clone(),
                        hogels: format!("{hx}x{hy}"),
                        hogel_mm,
                        method: Method {
                            phase: None,
                            ..m.method
                        }
                        .label(),
                        phase: m.phase.to_string(),
                        worst_psnr_db: m.worst_psnr_db,
                        worst_ssim: m.worst_ssim,
                        subsets: m.subsets,
                        subsets_agree_db: m.subsets_agree_db,
                        frame_s: m.frame_s,
                        frame_measured: m.frame_measured,
                        reference_id: report.reference.id.clone(),
                    });
                }
            }
        }
        Ok(rows)
    }

    /// One panel per scene and phase model: worst PSNR against hogel size, a curve per
    /// method (in the same colour in every panel).
    fn chart(&self, rows: &[PhaseRow]) -> Figure {
        let mut panels = Vec::new();
        for scene in &self.scenes {
            for p in &self.phases {
                let curves = self
                    .methods
                    .iter()
                    .map(|m| {
                        let label = m.label();
                        Curve {
                            points: rows
                                .iter()
                                .filter(|r| {
                                    &r.scene == scene && r.method == label && r.phase == p.name()
                                })
                                .map(|r| (r.hogel_mm, r.worst_psnr_db.min(99.0)))
                                .collect(),
                            label,
                            dashed: false,
                        }
                    })
                    .collect();
                panels.push(Panel::Lines(Lines {
                    axes: PanelAxes::new(
                        format!("{scene}, phase:{}", p.name()),
                        "hogel size (mm, virtual SLM)",
                        "worst PSNR against the ideal image (dB)",
                    )
                    .log_x(true),
                    curves,
                    vlines: Vec::new(),
                    markers: Vec::new(),
                }));
            }
        }
        let design = Design::from_spec(&self.spec).map_or_else(|_| "design".into(), |d| d.name);
        Figure {
            title: format!(
                "{design} at 515 nm, {:.0} mm pupil: worst PSNR over hogel size per method, with independent phases per sample and with one per surface cell",
                self.pupil_m * 1e3
            ),
            panels,
            panel_width: 520,
            height: 560,
        }
    }
}
