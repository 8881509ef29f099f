//! What a light-field sample's phase does to each method: the paper's kernel, the holographic
//! stereograms and OLAS, each with independent phases per sample (`phase:sample`, the paper's)
//! and with one phase per surface cell shared by every view that sees it (`phase:surface`),
//! over hogel sizes, on the bunny and the occluders, through the validation (one reference per
//! scene, made from the scene alone, on pixels every grid shares).
//!
//! Trimmed like the speed-against-accuracy sweep to fit two cores: the prototype's optics per
//! pixel at one wavelength (515 nm), a 2 mm pupil, the centre site, one timed run.

use serde::{Deserialize, Serialize};

use super::chart::runs;
use super::readme::{and_list, range, sig};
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    const COMMAND: &'static str = "phase-models";
    const ABOUT: &'static str = "What a light-field sample's phase does to each method (issue \
        19): the paper's kernel (`light-field/f32`), both stereograms and OLAS (its default \
        hop, a quarter of the hogel), each under `phase:sample` (independent phases per \
        light-field sample, the paper's) and `phase:surface` (one phase per surface cell, \
        shared by every view that sees it), at 16x9, 32x18 and 64x36 hogels on the bunny and \
        the occluders. Each is validated against one reference per scene, made from the scene \
        alone, on pixels every grid shares: the prototype at 515 nm, a 2 mm pupil, the centre \
        site. Each method ran once, so `frame_s` is noisy; the FFT methods' frames are measured \
        whole at one wavelength and scaled to RGB. Read with [methods.md, \"Phase \
        models\"](../../docs/methods.md#phase-models-what-a-light-field-samples-phase-is).";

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

    /// Per scene each method's range under independent phases; what shared phases cost the
    /// paper's kernel and OLAS; the stereograms over hogel size; how well the expected
    /// intensities are known.
    fn findings(&self, rows: &[PhaseRow]) -> Vec<String> {
        let (sample, surface) = (PhaseSetting::Sample.name(), PhaseSetting::Surface.name());
        let paper = Method::paper().label();
        let [stereogram, compensated, olas] = ["stereogram", "stereogram/compensated", "olas"];
        let psnr = |scene: &str, hogels: &str, method: &str, phase: &str| {
            rows.iter()
                .find(|r| {
                    r.scene == scene && r.hogels == hogels && r.method == method && r.phase == phase
                })
                .map(|r| r.worst_psnr_db)
        };
        let scenes = runs(rows, |r| r.scene.as_str());
        let by_size = |a: &&PhaseRow, b: &&PhaseRow| a.hogel_mm.total_cmp(&b.hogel_mm);
        let (Some(smallest), Some(largest)) =
            (rows.iter().min_by(by_size), rows.iter().max_by(by_size))
        else {
            return Vec::new();
        };
        let mm = |r: &PhaseRow| format!("{} mm", sig(r.hogel_mm, 3));
        let sizes = format!("{}–{}", sig(smallest.hogel_mm, 3), mm(largest));
        let mut out = Vec::new();
        for scene in &scenes {
            let methods: Vec<String> = self
                .methods
                .iter()
                .filter_map(|m| {
                    let m = m.label();
                    let of = rows
                        .iter()
                        .filter(|r| r.scene == *scene && r.method == m && r.phase == sample);
                    Some(format!("{m} {}", db_range(of.map(|r| r.worst_psnr_db))?))
                })
                .collect();
            out.push(format!(
                "On the {scene} with independent phases (`phase:{sample}`), over hogels of {sizes}: {}.",
                and_list(&methods)
            ));
        }
        let loss = rows
            .iter()
            .filter(|r| r.method == paper && r.phase == sample)
            .filter_map(|r| Some(r.worst_psnr_db - psnr(&r.scene, &r.hogels, &paper, surface)?));
        if let Some(loss) = range(loss, db) {
            out.push(format!(
                "With one phase per surface cell (`phase:{surface}`) the paper's kernel loses {loss} dB."
            ));
        }
        let stereograms = |size: &PhaseRow| {
            db_range(
                rows.iter()
                    .filter(|r| r.hogels == size.hogels && r.phase == sample)
                    .filter(|r| r.method == stereogram || r.method == compensated)
                    .map(|r| r.worst_psnr_db),
            )
        };
        if let (Some(small), Some(large)) = (stereograms(smallest), stereograms(largest)) {
            out.push(format!(
                "With independent phases both stereograms score {small} on the smallest hogels \
                 ({}) and {large} on the largest ({}).",
                mm(smallest),
                mm(largest)
            ));
        }
        let shared = db_range(
            rows.iter()
                .filter(|r| r.method == olas && r.phase == surface && r.hogels != largest.hogels)
                .map(|r| r.worst_psnr_db),
        );
        let at_largest = |phase: &str| {
            let of: Vec<String> = scenes
                .iter()
                .filter_map(|s| psnr(s, &largest.hogels, olas, phase))
                .map(db)
                .collect();
            and_list(&of)
        };
        if let Some(shared) = shared {
            out.push(format!(
                "With shared phases OLAS scores {shared} on the smaller hogels, and {} dB on the \
                 largest ({}) against {} with independent phases ({}).",
                at_largest(surface),
                mm(largest),
                at_largest(sample),
                and_list(&scenes.iter().map(|s| s.to_string()).collect::<Vec<_>>())
            ));
        }
        let gap = rows
            .iter()
            .filter(|r| r.phase == sample)
            .filter_map(|r| {
                Some((
                    (r.worst_psnr_db - psnr(&r.scene, &r.hogels, &r.method, surface)?).abs(),
                    r,
                ))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((gap, r)) = gap {
            out.push(format!(
                "The two phase models differ by up to {} dB for one method, grid and reference \
                 ({} on the {}, {}).",
                db(gap),
                r.method,
                r.scene,
                r.hogels
            ));
        }
        let classes = |phase: &str| {
            range(
                rows.iter()
                    .filter(|r| r.phase == phase)
                    .map(|r| f64::from(r.subsets)),
                |v| format!("{v}"),
            )
        };
        if let (Some(known), Some(independent), Some(cells)) = (
            db_range(rows.iter().map(|r| r.subsets_agree_db)),
            classes(sample),
            classes(surface),
        ) {
            out.push(format!(
                "The expected intensities are known to {known} (`subsets_agree_db`), from \
                 {independent} classes with independent phases and {cells} with shared ones."
            ));
        }
        out
    }
}

/// A PSNR for prose: three significant digits.
fn db(v: f64) -> String {
    sig(v, 3)
}

/// PSNRs as a range, `lo–hi dB`; `None` when there are none.
fn db_range(values: impl IntoIterator<Item = f64>) -> Option<String> {
    range(values, db).map(|r| format!("{r} dB"))
}
