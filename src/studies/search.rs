//! The cheapest configuration a scene needs (`explore`): a search over method, hogel grid,
//! angular sampling, precision, encoding and phase model, each configuration's frame predicted by the cost
//! model calibrated on this machine, validated in order of that prediction against one
//! reference made from the scene alone, until one passes; then its cheaper neighbours along
//! every axis are validated, so that the answer is shown to be tight.
//!
//! **The cost model.** A configuration's frame is its light-field samples (views × elemental
//! pixels) times a render cost per sample, plus its kernel's work times a cost per unit: the
//! point-pixel pairs of the per-pair kernels ([`pipeline::pairs_of`]), N²·log₂N² per window
//! for the FFT stereograms and OLAS (N the window's frequency bins), and for the layer kernel
//! its planes' SLM-sized transforms. Each kernel class (kernel, compensation, precision and
//! phase model) is **calibrated** once, on its cheapest configuration: a whole frame for the
//! FFT and layer kernels ([`pipeline::frame`]), one hogel for the per-pair kernels, each the
//! median of runs lasting at least [`CALIBRATION_S`], and at least three within ten times
//! that ([`validate::median_seconds`]). Every other configuration of the class is predicted
//! from those two costs; the validated ones carry their measured frame beside the prediction.
//!
//! **The order.** Configurations are taken cheapest first. Until one has passed, a
//! configuration is decided by validating, first, the member of its family (same method,
//! grid, precision, encoding, phase model) at the finest angular sampling not yet validated: a coarser
//! sampling is predicted to be no better, so when the finer one fails the coarser ones are
//! **predicted to fail** and skipped; when it passes, the next coarser one is validated.
//! Once one has passed, a configuration cheaper than it is validated itself. The search stops at the first pass once
//! nothing cheaper is undecided, then validates every cheaper neighbour one step away along
//! each axis (a skipped one included): should one pass, it becomes the answer and its own
//! neighbours are checked. The budget bounds the validations; a search that runs out says so.
//!
//! **Resuming.** Each validation's result goes to a [`Journal`] as it finishes, under a key
//! of the tool's version, the reference, the tolerance, the configuration and its design
//! ([`Search::key`]); a search finds there what an earlier run of the same search measured
//! and takes it instead of validating again (it still counts against the budget, so a resumed
//! search makes the same decisions). What the outputs show beyond the scores (the pictures,
//! the export) is not journaled: the recommendation and its validated neighbours are validated
//! again at the end when they came from the journal.

use std::collections::BTreeMap;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::StudyError;
use super::hogel::Measured;
use crate::cgh::encode::Encoding;
use crate::cgh::method::{Hop, Kernel, Method, PhaseSetting};
use crate::cgh::{PhaseModel, Precision};
use crate::display::{Design, DesignSpec};
use crate::lightfield::HogelRect;
use crate::pipeline;
use crate::plot::{Curve, Figure, Marker, Panel, PanelAxes, Scatter, Series};
use crate::scene::Scene;
use crate::validate::{self, MethodScore, Plan, Reference, Request, Site};

/// Seconds each calibration runs for, at least (the median of its runs is taken).
pub const CALIBRATION_S: f64 = 1.0;

/// The axes of the search, in the order a configuration names them.
pub const AXES: [&str; 6] = ["method", "hogels", "ppd", "precision", "encoding", "phase"];

/// The values along each axis. Methods are label templates: a label of the grammar without a
/// precision or an encoding (those are axes of their own), where `hop:w/N` is OLAS's hop as a
/// fraction of the hogel (`olas/hop:w/2`: half the hogel's pixels).
#[derive(Debug, Clone, PartialEq)]
pub struct Axes {
    /// Method templates, cheapest first by their usual cost.
    pub methods: Vec<String>,
    /// Hogel grids (columns, rows), coarsest first.
    pub grids: Vec<(u32, u32)>,
    /// Angular samplings, px/deg, coarsest first.
    pub ppd: Vec<f64>,
    /// Precisions of the per-pair kernels, cheapest first (the FFT and layer kernels have
    /// their own, f64).
    pub precisions: Vec<Precision>,
    /// Encodings, best first (the SLM's own first).
    pub encodings: Vec<Encoding>,
    /// What phase a light-field sample carries ([`PhaseSetting`]); `sample`, the paper's
    /// independent phases, leaves the label as it is.
    pub phases: Vec<PhaseSetting>,
}

impl Default for Axes {
    /// The stereogram, OLAS at half and a quarter of the hogel and the paper's kernel; the
    /// prototype's 16x9 hogels, halved and halved again; 20 and the prototype's 30 px/deg;
    /// f32 and f64; the complex field the prototype's SLMs show; the paper's independent phases.
    fn default() -> Self {
        Axes {
            methods: ["stereogram", "olas/hop:w/2", "olas/hop:w/4", "light-field"]
                .map(String::from)
                .to_vec(),
            grids: vec![(16, 9), (32, 18), (64, 36)],
            ppd: vec![20.0, 30.0],
            precisions: vec![Precision::F32, Precision::F64],
            encodings: vec![Encoding::Complex],
            phases: vec![PhaseSetting::Sample],
        }
    }
}

impl Axes {
    /// The default axes on `design`: its own grid and the multiples of it by 2 and 4 that
    /// divide its SLM (the hogel halved, then halved again); two thirds of its sampling and
    /// its own.
    pub fn for_design(design: &Design) -> Axes {
        let slm = crate::cgh::SlmGrid::of(design).pixels;
        let (hx, hy) = (design.hogels.x, design.hogels.y);
        let grids = [1, 2, 4]
            .map(|k| (hx * k, hy * k))
            .into_iter()
            .filter(|&(x, y)| slm.x.is_multiple_of(x) && slm.y.is_multiple_of(y))
            .collect();
        let ppd = design.angular_sampling_per_rad.to_radians();
        let coarse = (ppd * 2.0 / 3.0 * 100.0).round() / 100.0;
        Axes {
            grids,
            ppd: vec![coarse, (ppd * 100.0).round() / 100.0],
            ..Axes::default()
        }
    }
}

/// Whether a kernel takes a precision (the per-pair kernels) or has its own (f64).
fn takes_precision(kernel: Kernel) -> bool {
    !(kernel.is_stereogram() || kernel == Kernel::Layer)
}

/// Whether a kernel's work depends on the hogel grid and the sampling (the layer kernel
/// computes one view of the whole SLM, refined to its pixels, whatever they are).
fn uses_grid(kernel: Kernel) -> bool {
    kernel != Kernel::Layer && kernel != Kernel::SingleHogel
}

impl Axes {
    /// The axes' own checks: something along each, methods that parse, samplings that are
    /// numbers.
    pub fn check(&self) -> Result<(), StudyError> {
        let empty = |field: &'static str, n: usize| {
            if n == 0 {
                Err(super::config(field, "needs at least one value"))
            } else {
                Ok(())
            }
        };
        empty("methods", self.methods.len())?;
        empty("grids", self.grids.len())?;
        empty("ppd", self.ppd.len())?;
        empty("precisions", self.precisions.len())?;
        empty("encodings", self.encodings.len())?;
        empty("phases", self.phases.len())?;
        for t in &self.methods {
            let m = template_method(t, 240)?;
            if m.encoding != Encoding::Complex
                || m.phase.is_some()
                || t.split('/').any(|s| s == "f32" || s == "f64")
            {
                return Err(super::config(
                    "methods",
                    format!(
                        "{t}: give the precision, the encoding and the phase model as axes of their own"
                    ),
                ));
            }
        }
        if let Some(p) = self.ppd.iter().find(|p| !(p.is_finite() && **p > 0.0)) {
            return Err(super::config(
                "ppd",
                format!("{p} is not a positive sampling"),
            ));
        }
        if let Some(g) = self.grids.iter().find(|g| g.0 == 0 || g.1 == 0) {
            return Err(super::config(
                "grids",
                format!("{}x{} has no hogels", g.0, g.1),
            ));
        }
        Ok(())
    }
}

/// A template's method for a hogel of `hogel_px` pixels, its `hop:w/N` made a hop in pixels
/// (what the recommendation and its export name; one that does not divide the hogel is
/// left for the pipeline to refuse).
fn template_method(template: &str, hogel_px: u32) -> Result<Method, StudyError> {
    let mut m = Method::from_str(template)
        .map_err(|e| super::config("methods", format!("{template}: {e}")))?;
    if let Some(h @ Hop::PerHogel(_)) = m.hop
        && let Some(px) = h.px(hogel_px)
    {
        m.hop = Some(Hop::Px(px));
    }
    Ok(m)
}

/// A configuration the pipeline refuses: its description and why.
pub type Refused = (String, String);

/// One configuration of the search.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// Its index along each of [`AXES`].
    pub at: [usize; 6],
    /// The method.
    pub method: Method,
    /// The design's spec (the base with this grid and sampling).
    pub spec: DesignSpec,
    /// The design.
    pub design: Design,
    /// The cost model's work.
    pub work: Work,
    /// The predicted seconds per RGB frame.
    pub predicted_frame_s: f64,
}

impl Candidate {
    /// The family: everything but the sampling.
    fn family(&self) -> [usize; 5] {
        [self.at[0], self.at[1], self.at[3], self.at[4], self.at[5]]
    }
}

/// What a configuration's frame costs, in the cost model's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Work {
    /// Light-field samples rendered per frame (views × elemental pixels).
    pub samples: f64,
    /// The kernel's units per frame, every wavelength (see the module notes).
    pub units: f64,
}

/// The cost model's work for `method` on `design`: its whole SLM's cameras, counted before
/// anything is rendered.
pub fn work(design: &Design, method: &Method) -> Result<Work, pipeline::PipelineError> {
    let views = pipeline::views(design, method, None)?;
    let e = views.elemental_px;
    let samples = views.views.len() as f64 * e.x as f64 * e.y as f64;
    let wavelengths = design.wavelengths_m.len() as f64;
    let units = match method.kernel {
        Kernel::Stereogram | Kernel::Olas => {
            let over = if method.compensation == crate::cgh::stereogram::Compensation::Depth {
                crate::cgh::stereogram::COMPENSATED_OVERSAMPLING
            } else {
                1
            };
            let w = pipeline::hogel_px(design, method.kernel);
            let n = |hogel: u32, elemental: u32| (hogel.max(elemental) * over) as f64;
            let bins = n(w.x, e.x) * n(w.y, e.y);
            views.views.len() as f64 * bins * bins.log2()
        }
        Kernel::Layer => {
            let slm = crate::cgh::SlmGrid::of(design).pixels;
            let px = 4.0 * slm.x as f64 * slm.y as f64;
            method.layers as f64 * px * px.log2()
        }
        _ => pipeline::pairs_of(&views, method) as f64,
    };
    Ok(Work {
        samples,
        units: units * wavelengths,
    })
}

/// A kernel class's costs on this machine: seconds per light-field sample and per unit of
/// kernel work, from one calibration run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassCost {
    /// The class (the method's label less its grid-dependent settings).
    pub class: String,
    /// The configuration it was measured on.
    pub measured_on: String,
    /// What was timed: `frame` (the whole SLM) or `hogel` (one hogel at the SLM's centre).
    pub timed: &'static str,
    /// Seconds rendering, per light-field sample.
    pub render_s_per_sample: f64,
    /// Seconds computing, per unit of kernel work.
    pub kernel_s_per_unit: f64,
    /// Seconds the timed run took (render + kernel, the median).
    pub seconds: f64,
}

/// The class a method's cost is calibrated in: its kernel, compensation, precision and phase
/// model (an OLAS hop or a layer count changes the work, not the cost of a unit of it; the
/// shared phases of `phase:surface` cost a lookup per sample).
fn class_of(method: &Method) -> String {
    let mut m = *method;
    m.hop = None;
    m.layers = 1;
    m.encoding = Encoding::Complex;
    m.label()
}

/// Whether a kernel is calibrated on whole frames (the FFT and layer kernels, fast enough),
/// else on one hogel (the per-pair kernels).
fn whole_frame(kernel: Kernel) -> bool {
    !takes_precision(kernel) || !kernel.tiles()
}

/// Calibrate `class`'s costs on `c`: a whole frame (the FFT and layer kernels) or one hogel
/// at the SLM's centre (the per-pair kernels), the median of runs over [`CALIBRATION_S`]
/// (at least three within ten times that).
fn calibrate(
    c: &Candidate,
    scene: &Scene,
    phases: PhaseModel,
    label: &str,
) -> Result<ClassCost, StudyError> {
    let whole = whole_frame(c.method.kernel);
    let mut last = (
        0.0,
        0.0,
        Work {
            samples: 0.0,
            units: 0.0,
        },
    );
    let mut run = || -> Result<f64, validate::ValidateError> {
        if whole {
            let cost = pipeline::frame(&c.design, scene, &c.method, phases, |_, h| {
                std::hint::black_box(h);
                Ok::<(), validate::ValidateError>(())
            })?;
            last = (cost.render_s, cost.cgh_s, c.work);
        } else {
            let g = pipeline::hogel_px(&c.design, c.method.kernel);
            let (hx, hy) = (c.design.hogels.x, c.design.hogels.y);
            let tile = HogelRect {
                x0: hx / 2 * g.x,
                y0: hy / 2 * g.y,
                width: g.x,
                height: g.y,
            };
            let h = pipeline::holograms(&c.design, scene, &c.method, phases, Some(tile))?;
            let views = pipeline::views(&c.design, &c.method, Some(tile))?;
            let e = views.elemental_px;
            let samples = views.views.len() as f64 * e.x as f64 * e.y as f64;
            last = (
                h.render_s,
                h.cgh_s,
                Work {
                    samples,
                    units: h.pairs as f64,
                },
            );
        }
        Ok(last.0 + last.1)
    };
    // Runs until they last CALIBRATION_S in all, and at least three within ten times that:
    // the first frame of a class is its slowest (measured: OLAS 4.1 s cold, 2.3 s after).
    let first = run()?;
    let seconds = validate::median_seconds(first, CALIBRATION_S, &mut run)?;
    let (render_s, cgh_s, w) = last;
    // The last run's split, scaled to the median's total.
    let scale = seconds / (render_s + cgh_s).max(1e-12);
    Ok(ClassCost {
        class: class_of(&c.method),
        measured_on: label.to_string(),
        timed: if whole { "frame" } else { "hogel" },
        render_s_per_sample: render_s * scale / w.samples.max(1.0),
        kernel_s_per_unit: cgh_s * scale / w.units.max(1.0),
        seconds,
    })
}

/// One configuration as `configurations.csv` has it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConfigRow {
    /// The method's template (its axis value).
    pub method: String,
    /// The hogel grid, `COLUMNSxROWS`.
    pub hogels: String,
    /// Angular sampling, px/deg.
    pub ppd: f64,
    /// The kernel's precision.
    pub precision: String,
    /// The encoding.
    pub encoding: String,
    /// The phase model ([`PhaseSetting`]'s name).
    pub phase: String,
    /// The method's full label on this grid.
    pub label: String,
    /// The cost model's seconds per RGB frame.
    pub predicted_frame_s: f64,
    /// Measured seconds per RGB frame (whole frames for the FFT kernels, extrapolated from
    /// the validation's crop for the per-pair ones); empty when not validated.
    pub frame_s: Option<f64>,
    /// Whether `frame_s` was measured on whole frames.
    pub frame_measured: Option<bool>,
    /// The worst PSNR against the reference, dB; empty when not validated.
    pub worst_psnr_db: Option<f64>,
    /// The lowest SSIM; empty when not validated.
    pub worst_ssim: Option<f64>,
    /// Whether it met the tolerance (with its expected intensity known well enough); empty
    /// when not validated.
    pub passed: Option<bool>,
    /// The recommendation (exactly one row, when one passed).
    pub recommended: bool,
    /// The order it was validated in (1 first); empty when not validated.
    pub validated: Option<u32>,
    /// Why it was validated or not, and what it showed.
    pub note: String,
}

/// What the search found.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// One row per configuration, cheapest predicted first.
    pub rows: Vec<ConfigRow>,
    /// Each row's candidate (same order).
    pub candidates: Vec<Candidate>,
    /// The validated rows' validations (same order; `None` where not validated).
    pub measured: Vec<Option<Measured>>,
    /// The recommended row.
    pub recommended: Option<usize>,
    /// The cheaper neighbours of the recommendation (rows), each with the axis it steps along.
    pub neighbours: Vec<(usize, &'static str)>,
    /// Whether every cheaper neighbour was validated and failed.
    pub tight: bool,
    /// Whether the budget ran out before the search was done.
    pub budget_ran_out: bool,
    /// How many validations were taken from the journal (an earlier run's).
    pub resumed: u32,
    /// How many configurations were not validated for needing more classes than the bound.
    pub too_costly: u32,
    /// The calibrations.
    pub costs: Vec<ClassCost>,
    /// The configurations refused by the pipeline (label, reason).
    pub refused: Vec<Refused>,
    /// The reference every row was measured against.
    pub reference: validate::ReferenceRecord,
    /// Where the time went.
    pub seconds: Seconds,
}

/// One validation's result as a [`Journal`] keeps it: what the search decides on and what
/// its row shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Journaled {
    /// [`Search::key`] of the configuration.
    pub key: String,
    /// Measured seconds per RGB frame.
    pub frame_s: f64,
    /// Whether `frame_s` was measured on whole frames.
    pub frame_measured: bool,
    /// The worst PSNR against the reference, dB.
    #[serde(with = "crate::metrics::db_serde")]
    pub worst_psnr_db: f64,
    /// The lowest SSIM.
    pub worst_ssim: f64,
    /// Whether it passed.
    pub passed: bool,
}

impl Journaled {
    fn of(key: String, score: &MethodScore) -> Journaled {
        Journaled {
            key,
            frame_s: score.frame_s,
            frame_measured: score.frame_measured,
            worst_psnr_db: score.worst_psnr_db,
            worst_ssim: score.worst_ssim,
            passed: score.passed,
        }
    }
}

/// Where a search keeps its validations as they finish, and finds an earlier run's.
pub trait Journal {
    /// An earlier validation under `key`.
    fn find(&self, key: &str) -> Option<Journaled>;
    /// Keep a validation that just finished.
    fn record(&mut self, entry: &Journaled) -> Result<(), StudyError>;
}

/// A journal in memory (a search that is not resumed: start it empty).
impl Journal for Vec<Journaled> {
    fn find(&self, key: &str) -> Option<Journaled> {
        self.iter().rev().find(|e| e.key == key).cloned()
    }

    fn record(&mut self, entry: &Journaled) -> Result<(), StudyError> {
        self.push(entry.clone());
        Ok(())
    }
}

/// The search: the base design, the scene, the axes, the tolerance and the budget.
#[derive(Debug, Clone)]
pub struct Search {
    /// The base design; a configuration changes its grid and sampling.
    pub spec: DesignSpec,
    /// The scene's name or path, as the record keeps it.
    pub scene_name: String,
    /// The scene, fitted to the design's viewing volume.
    pub scene: Scene,
    /// The axes.
    pub axes: Axes,
    /// Pass when the worst PSNR against the reference is at least this, dB.
    pub tolerance_db: f64,
    /// The most validations.
    pub budget: u32,
    /// The compared crop's side, pixels (`None`: the pupil's footprint).
    pub reference_px: Option<u32>,
    /// The most classes a validation may compute its expected intensity in
    /// ([`validate::classes`]; its cost grows with them): a configuration that needs more is
    /// not validated, and the note says so (`None`: no bound).
    pub max_classes: Option<u32>,
}

/// Whether a configuration was validated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Validated {
    /// Validated (or taken from the journal).
    Yes,
    /// The budget is spent.
    BudgetSpent,
    /// Its validation needs more classes than the bound: skipped (the note says why).
    TooCostly,
}

/// What the search reports as it goes.
pub enum Step<'a> {
    /// Calibrating a kernel class on a configuration.
    Calibrating(&'a str),
    /// The reference is being made.
    Reference,
    /// Validating a configuration (its description).
    Validating(&'a str),
    /// A step of a validation.
    Within(&'a str),
    /// Timing the recommendation's whole frame again.
    Timing(&'a str),
    /// A configuration's validation taken from the journal (its description).
    Resumed(&'a str),
}

/// Where the search's time went, seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Seconds {
    /// Enumerating and calibrating the cost model.
    pub calibration: f64,
    /// Making the reference.
    pub reference: f64,
    /// Validating, and timing the recommendation again.
    pub search: f64,
}

impl Search {
    /// The validation plan every configuration runs: the centre site, its crop on a hogel
    /// corner every grid of the search shares.
    pub fn plan(&self) -> Plan {
        let align = super::shared_corners(&self.spec, &self.axes.grids);
        Plan {
            // Each validation names its own; the reference does not depend on it.
            methods: vec![Method::paper()],
            tolerance_psnr_db: self.tolerance_db,
            sites: vec![Site::Centre],
            reference_px: self.reference_px,
            align_px: align,
            // One frame per validation (at least a second on the prototype); the
            // recommendation's is timed again over several ([`Search::run`]).
            timing_s: 0.0,
            ..Plan::default()
        }
    }

    /// Every configuration the pipeline takes (predicted later), and those it refuses.
    fn candidates(&self) -> Result<(Vec<Candidate>, Vec<Refused>), StudyError> {
        let a = &self.axes;
        let mut out = Vec::new();
        let mut refused = Vec::new();
        for (mi, t) in a.methods.iter().enumerate() {
            for (gi, &(hx, hy)) in a.grids.iter().enumerate() {
                for (si, &ppd) in a.ppd.iter().enumerate() {
                    let spec = DesignSpec {
                        hogels: Some(format!("{hx}x{hy}")),
                        angular_sampling_ppd: Some(ppd),
                        ..self.spec.clone()
                    };
                    let design = Design::from_spec(&spec).map_err(|e| {
                        super::config("grids", format!("{hx}x{hy} at {ppd} px/deg: {e}"))
                    })?;
                    // The kernel and its settings; any hogel that a hop of w/N divides.
                    let base = template_method(t, 720_720)?;
                    if matches!(base.kernel, Kernel::Reference | Kernel::SingleHogel) {
                        return Err(super::config(
                            "methods",
                            format!(
                                "{t}: computes every pixel from the whole light field, no candidate for a frame"
                            ),
                        ));
                    }
                    if !uses_grid(base.kernel) && (gi > 0 || si + 1 < a.ppd.len()) {
                        continue;
                    }
                    let w = pipeline::hogel_px(&design, base.kernel).x;
                    let precisions: Vec<(usize, Option<Precision>)> =
                        if takes_precision(base.kernel) {
                            a.precisions.iter().copied().map(Some).enumerate().collect()
                        } else {
                            vec![(0, None)]
                        };
                    let settings = precisions.iter().flat_map(|&p| {
                        a.encodings
                            .iter()
                            .enumerate()
                            .flat_map(move |e| a.phases.iter().enumerate().map(move |f| (p, e, f)))
                    });
                    for ((pi, precision), (ei, &encoding), (fi, &phase)) in settings {
                        let mut method = template_method(t, w)?;
                        if let Some(p) = precision {
                            method.precision = p;
                        }
                        method.encoding = encoding;
                        // The paper's phases are the run's default: the label stays the same.
                        method.phase = (phase != PhaseSetting::Sample).then_some(phase);
                        let name = format!("{} on {hx}x{hy} at {ppd} px/deg", method.label());
                        match work(&design, &method) {
                            Ok(work) => out.push(Candidate {
                                at: [mi, gi, si, pi, ei, fi],
                                method,
                                spec: spec.clone(),
                                design: design.clone(),
                                work,
                                predicted_frame_s: f64::NAN,
                            }),
                            Err(e) => refused.push((name, e.to_string())),
                        }
                    }
                }
            }
        }
        if out.is_empty() {
            return Err(super::config(
                "methods",
                "no configuration of the axes is one the pipeline takes",
            ));
        }
        Ok((out, refused))
    }

    /// Calibrate every kernel class on its cheapest configuration and predict every
    /// configuration's frame.
    fn predict(
        &self,
        candidates: &mut [Candidate],
        phases: PhaseModel,
        progress: &mut dyn FnMut(Step),
    ) -> Result<Vec<ClassCost>, StudyError> {
        // Each class on one configuration: the per-pair kernels on one hogel of the finest
        // grid (the least work a hogel holds), the others on whole frames of the base
        // design's grid (nearest it), both at the finest sampling; ties to the cheapest.
        let base =
            Design::from_spec(&self.spec).map_err(|e| super::config("design", e.to_string()))?;
        let base_hogels = base.hogels.x as f64 * base.hogels.y as f64;
        let rank = |c: &Candidate| {
            let hogels = c.design.hogels.x as f64 * c.design.hogels.y as f64;
            let grid = if whole_frame(c.method.kernel) {
                (hogels / base_hogels).ln().abs()
            } else {
                -hogels
            };
            (
                grid,
                std::cmp::Reverse(c.at[2]),
                c.work.units + c.work.samples,
            )
        };
        let mut cheapest: BTreeMap<String, usize> = BTreeMap::new();
        for (i, c) in candidates.iter().enumerate() {
            let class = class_of(&c.method);
            match cheapest.get(&class) {
                Some(&j)
                    if rank(&candidates[j]).partial_cmp(&rank(c))
                        != Some(std::cmp::Ordering::Greater) => {}
                _ => {
                    cheapest.insert(class, i);
                }
            }
        }
        let mut costs = Vec::new();
        for &i in cheapest.values() {
            let c = &candidates[i];
            let label = describe(c);
            progress(Step::Calibrating(&label));
            costs.push(calibrate(c, &self.scene, phases, &label)?);
        }
        for c in candidates.iter_mut() {
            let class = class_of(&c.method);
            let cost = costs
                .iter()
                .find(|k| k.class == class)
                .expect("every class calibrated");
            let seconds =
                cost.render_s_per_sample * c.work.samples + cost.kernel_s_per_unit * c.work.units;
            c.predicted_frame_s = seconds * 3.0 / c.design.wavelengths_m.len() as f64;
        }
        Ok(costs)
    }

    /// The key a configuration's validation is journaled under: the tool's version, the
    /// reference's id, the tolerance, the configuration and a hash of its design.
    pub fn key(&self, reference_id: &str, c: &Candidate) -> String {
        let spec = serde_json::to_string(&c.spec).unwrap_or_default();
        format!(
            "{} | reference {reference_id} | {} dB | {} | design {}",
            env!("CARGO_PKG_VERSION"),
            self.tolerance_db,
            describe(c),
            crate::sweep::table::fnv1a_hex(spec.as_bytes())
        )
    }

    /// Run the search, keeping each validation in `journal` as it finishes and taking from it
    /// what an earlier run of the same search measured.
    pub fn run(
        &self,
        progress: &mut dyn FnMut(Step),
        journal: &mut dyn Journal,
    ) -> Result<Outcome, StudyError> {
        self.axes.check()?;
        if self.budget == 0 {
            return Err(super::config(
                "budget",
                "must allow at least one validation",
            ));
        }
        let plan = self.plan();
        let phases = plan.phases();
        let start = std::time::Instant::now();
        let (mut candidates, refused) = self.candidates()?;
        let costs = self.predict(&mut candidates, phases, progress)?;
        candidates.sort_by(|a, b| a.predicted_frame_s.total_cmp(&b.predicted_frame_s));
        let calibration_s = start.elapsed().as_secs_f64();
        progress(Step::Reference);
        let reference = validate::reference(&candidates[0].design, &self.scene, &plan)?;
        let reference_s = start.elapsed().as_secs_f64() - calibration_s;
        let mut state = State {
            search: self,
            plan,
            reference: &reference,
            candidates: &candidates,
            measured: vec![None; candidates.len()],
            journal,
            journaled: vec![None; candidates.len()],
            resumed: 0,
            too_costly: 0,
            notes: vec![String::new(); candidates.len()],
            order: vec![None; candidates.len()],
            done: 0,
            ran_out: false,
        };
        let mut recommended = state.cheapest_pass(progress)?;
        let mut neighbours = Vec::new();
        let mut tight = false;
        while let Some(r) = recommended {
            neighbours = cheaper_neighbours(&candidates, r);
            for &(n, axis) in &neighbours {
                if !state.decided(n) {
                    state.notes[n] = format!("the recommendation's cheaper neighbour along {axis}");
                    state.validate(n, progress)?;
                }
            }
            let better = neighbours
                .iter()
                .map(|&(n, _)| n)
                .filter(|&n| state.passed(n) == Some(true))
                .min_by(|&a, &b| {
                    candidates[a]
                        .predicted_frame_s
                        .total_cmp(&candidates[b].predicted_frame_s)
                });
            match better {
                Some(n) => recommended = Some(n),
                None => {
                    tight = neighbours
                        .iter()
                        .all(|&(n, _)| state.passed(n) == Some(false));
                    break;
                }
            }
        }
        if let Some(r) = recommended {
            // What the outputs show of the journaled rows: their pictures and the export.
            for i in std::iter::once(r).chain(neighbours.iter().map(|&(n, _)| n)) {
                if state.measured[i].is_none() && state.journaled[i].is_some() {
                    state.validate_fresh(i, progress)?;
                }
            }
            progress(Step::Timing(&describe(&candidates[r])));
            state.retime(r, phases)?;
        }
        let mut outcome = state.outcome(recommended, neighbours, tight, costs, refused, &reference);
        outcome.seconds = Seconds {
            calibration: calibration_s,
            reference: reference_s,
            search: start.elapsed().as_secs_f64() - calibration_s - reference_s,
        };
        Ok(outcome)
    }
}

/// A configuration in words.
pub fn describe(c: &Candidate) -> String {
    format!(
        "{} on {} hogels at {} px/deg",
        c.method.label(),
        c.spec.hogels.as_deref().unwrap_or("?"),
        c.spec.angular_sampling_ppd.unwrap_or(f64::NAN)
    )
}

/// The configurations one step from `r` along one axis and cheaper by the prediction, each
/// with its axis. Along the method axis the neighbour keeps the precision where it takes one
/// (else its own).
pub fn cheaper_neighbours(candidates: &[Candidate], r: usize) -> Vec<(usize, &'static str)> {
    let at = candidates[r].at;
    let mut out = Vec::new();
    for (k, axis) in AXES.iter().enumerate() {
        for step in [-1i64, 1] {
            let v = at[k] as i64 + step;
            if v < 0 {
                continue;
            }
            let found = candidates.iter().position(|c| {
                (0..AXES.len()).all(|j| {
                    if j == k {
                        c.at[j] as i64 == v
                    } else if k == 0 && j == 3 {
                        // A kernel without a precision has index 0 along it.
                        c.at[j] == at[j]
                            || !takes_precision(c.method.kernel)
                            || !takes_precision(candidates[r].method.kernel)
                    } else {
                        c.at[j] == at[j]
                    }
                })
            });
            if let Some(n) = found
                && candidates[n].predicted_frame_s < candidates[r].predicted_frame_s
                && !out.iter().any(|&(m, _)| m == n)
            {
                out.push((n, *axis));
            }
        }
    }
    out
}

/// The search as it goes.
struct State<'a> {
    search: &'a Search,
    plan: Plan,
    reference: &'a Reference,
    candidates: &'a [Candidate],
    measured: Vec<Option<Measured>>,
    journal: &'a mut dyn Journal,
    /// Rows taken from the journal (an earlier run's validation).
    journaled: Vec<Option<Journaled>>,
    /// How many.
    resumed: u32,
    /// Configurations not validated for needing more classes than the bound.
    too_costly: u32,
    notes: Vec<String>,
    order: Vec<Option<u32>>,
    done: u32,
    ran_out: bool,
}

impl State<'_> {
    /// Whether row `i` passed (`None`: not validated).
    fn passed(&self, i: usize) -> Option<bool> {
        self.measured[i]
            .as_ref()
            .map(|m| m.report.methods[0].passed)
            .or_else(|| self.journaled[i].as_ref().map(|j| j.passed))
    }

    /// Whether row `i` was validated, in this run or an earlier one.
    fn decided(&self, i: usize) -> bool {
        self.measured[i].is_some() || self.journaled[i].is_some()
    }

    /// Validate row `i` (or take it from the journal), unless the budget is spent or its
    /// validation needs more classes than the bound.
    fn validate(
        &mut self,
        i: usize,
        progress: &mut dyn FnMut(Step),
    ) -> Result<Validated, StudyError> {
        if self.done >= self.search.budget {
            self.ran_out = true;
            return Ok(Validated::BudgetSpent);
        }
        let key = self
            .search
            .key(&self.reference.record.id, &self.candidates[i]);
        let found = self.journal.find(&key);
        if let (None, Some(max)) = (&found, self.search.max_classes) {
            let c = &self.candidates[i];
            let classes = validate::classes(&c.design, &self.search.scene, &self.plan, &c.method)?;
            if classes > max {
                let why = format!(
                    "not validated: its expected intensity needs {classes} classes, over the bound of {max} (--max-classes)"
                );
                self.notes[i] = if self.notes[i].is_empty() {
                    why
                } else {
                    format!("{}; {why}", self.notes[i])
                };
                self.too_costly += 1;
                return Ok(Validated::TooCostly);
            }
        }
        if let Some(entry) = found {
            progress(Step::Resumed(&describe(&self.candidates[i])));
            self.journaled[i] = Some(entry);
            self.resumed += 1;
        } else {
            self.validate_fresh(i, progress)?;
            let score = &self.measured[i]
                .as_ref()
                .expect("just validated")
                .report
                .methods[0];
            self.journal.record(&Journaled::of(key, score))?;
        }
        self.done += 1;
        self.order[i] = Some(self.done);
        Ok(Validated::Yes)
    }

    /// Validate row `i` now, whatever the budget and the journal say.
    fn validate_fresh(
        &mut self,
        i: usize,
        progress: &mut dyn FnMut(Step),
    ) -> Result<(), StudyError> {
        let c = &self.candidates[i];
        progress(Step::Validating(&describe(c)));
        let plan = Plan {
            methods: vec![c.method],
            ..self.plan.clone()
        };
        let report = validate::validate_against(
            &c.design,
            &self.search.scene,
            &plan,
            self.reference,
            |s| progress(Step::Within(s)),
        )?;
        self.measured[i] = Some(Measured {
            request: Request {
                spec: c.spec.clone(),
                scene: self.search.scene_name.clone(),
                fit: true,
                plan,
            },
            design: c.design.clone(),
            report,
        });
        Ok(())
    }

    /// Take the configurations cheapest first, each decided by its family's finest sampling
    /// first (see the module notes), until one passes and nothing cheaper is undecided: the
    /// cheapest that passed.
    fn cheapest_pass(
        &mut self,
        progress: &mut dyn FnMut(Step),
    ) -> Result<Option<usize>, StudyError> {
        let n = self.candidates.len();
        let mut best: Option<usize> = None;
        for i in 0..n {
            if best.is_some_and(|b| b < i) {
                break;
            }
            if self.decided(i) || !self.notes[i].is_empty() {
                continue;
            }
            // The family's samplings, finest first, down to this one.
            let family = self.candidates[i].family();
            // Once something passed, a finer member costlier than it could not be the answer:
            // this one is validated itself.
            let mut members: Vec<usize> = (0..n)
                .filter(|&j| self.candidates[j].family() == family)
                .filter(|&j| self.candidates[j].at[2] >= self.candidates[i].at[2])
                .filter(|&j| j == i || best.is_none_or(|b| j < b))
                .collect();
            members.sort_by_key(|&j| std::cmp::Reverse(self.candidates[j].at[2]));
            for &j in &members {
                if !self.decided(j) {
                    if self.notes[j].is_empty() {
                        self.notes[j] = if j == i {
                            "the cheapest undecided".into()
                        } else {
                            format!(
                                "its family's finest sampling, tried before {} px/deg",
                                self.search.axes.ppd[self.candidates[i].at[2]]
                            )
                        };
                    }
                    match self.validate(j, progress)? {
                        Validated::Yes => {}
                        Validated::BudgetSpent => return Ok(best),
                        // Undecided: the family's coarser samplings are taken on their own.
                        Validated::TooCostly => continue,
                    }
                }
                if self.passed(j) == Some(false) {
                    // Coarser samplings of the family are predicted to fail.
                    for &k in members
                        .iter()
                        .filter(|&&k| self.candidates[k].at[2] < self.candidates[j].at[2])
                    {
                        if !self.decided(k) {
                            self.notes[k] = format!(
                                "predicted to fail: the same at {} px/deg failed",
                                self.search.axes.ppd[self.candidates[j].at[2]]
                            );
                        }
                    }
                    break;
                }
                if self.passed(j) == Some(true) && best.is_none_or(|b| j < b) {
                    best = Some(j);
                }
            }
        }
        Ok(best)
    }

    fn outcome(
        self,
        recommended: Option<usize>,
        neighbours: Vec<(usize, &'static str)>,
        tight: bool,
        costs: Vec<ClassCost>,
        refused: Vec<Refused>,
        reference: &Reference,
    ) -> Outcome {
        let axes = &self.search.axes;
        let rows = self
            .candidates
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let score = self.measured[i]
                    .as_ref()
                    .map(|m| {
                        let s = &m.report.methods[0];
                        (
                            s.frame_s,
                            s.frame_measured,
                            s.worst_psnr_db,
                            s.worst_ssim,
                            s.passed,
                        )
                    })
                    .or_else(|| {
                        self.journaled[i].as_ref().map(|j| {
                            (
                                j.frame_s,
                                j.frame_measured,
                                j.worst_psnr_db,
                                j.worst_ssim,
                                j.passed,
                            )
                        })
                    });
                let note = match (score, &self.notes[i]) {
                    (_, n) if !n.is_empty() => n.clone(),
                    (None, _) => "not reached: a cheaper configuration passed".into(),
                    (Some(_), _) => String::new(),
                };
                ConfigRow {
                    method: axes.methods[c.at[0]].clone(),
                    hogels: c.spec.hogels.clone().unwrap_or_default(),
                    ppd: axes.ppd[c.at[2]],
                    precision: if takes_precision(c.method.kernel) {
                        c.method.precision.to_string()
                    } else {
                        "f64".into()
                    },
                    encoding: c.method.encoding.to_string(),
                    phase: axes.phases[c.at[5]].name().to_string(),
                    label: c.method.label(),
                    predicted_frame_s: c.predicted_frame_s,
                    frame_s: score.map(|s| s.0),
                    frame_measured: score.map(|s| s.1),
                    worst_psnr_db: score.map(|s| s.2),
                    worst_ssim: score.map(|s| s.3),
                    passed: score.map(|s| s.4),
                    recommended: recommended == Some(i),
                    validated: self.order[i],
                    note,
                }
            })
            .collect();
        Outcome {
            rows,
            candidates: self.candidates.to_vec(),
            measured: self.measured,
            recommended,
            neighbours,
            tight,
            budget_ran_out: self.ran_out,
            resumed: self.resumed,
            too_costly: self.too_costly,
            costs,
            refused,
            reference: reference.record.clone(),
            seconds: Seconds::default(),
        }
    }

    /// Time row `r`'s whole frame again, the median of frames over [`CALIBRATION_S`] and at
    /// least three, where it was measured on one (the FFT kernels); the per-pair kernels'
    /// frame stays the validation's extrapolation.
    fn retime(&mut self, r: usize, phases: PhaseModel) -> Result<(), StudyError> {
        let c = &self.candidates[r];
        let Some(m) = self.measured[r].as_mut() else {
            return Ok(());
        };
        let score = &mut m.report.methods[0];
        if !score.frame_measured {
            return Ok(());
        }
        let frame = || -> Result<f64, validate::ValidateError> {
            let start = std::time::Instant::now();
            pipeline::frame(&c.design, &self.search.scene, &c.method, phases, |_, h| {
                std::hint::black_box(h);
                Ok::<(), validate::ValidateError>(())
            })?;
            Ok(start.elapsed().as_secs_f64())
        };
        let seconds = validate::median_seconds(frame()?, CALIBRATION_S, frame)?;
        score.frame_s = seconds * 3.0 / c.design.wavelengths_m.len() as f64;
        Ok(())
    }
}

/// The chart of a search: every validated configuration's measured frame against its worst
/// PSNR, one series per method, the tolerance, the front of the configurations no other beats
/// on both, and the recommendation ringed; beside it, the cost model's prediction against
/// the measured frame.
pub fn chart(outcome: &Outcome, tolerance_db: f64, title: &str) -> Figure {
    let validated: Vec<usize> = (0..outcome.rows.len())
        .filter(|&i| outcome.rows[i].worst_psnr_db.is_some())
        .collect();
    let point = |i: usize| {
        let r = &outcome.rows[i];
        (
            r.frame_s.unwrap_or(f64::NAN),
            r.worst_psnr_db.unwrap_or(f64::NAN).min(99.0),
        )
    };
    // One series per method template and phase model (the paper's phases unnamed).
    let series_of = |r: &ConfigRow| match r.phase.as_str() {
        "sample" => r.method.clone(),
        phase => format!("{}/phase:{phase}", r.method),
    };
    let mut methods: Vec<String> = Vec::new();
    for &i in &validated {
        let m = series_of(&outcome.rows[i]);
        if !methods.contains(&m) {
            methods.push(m);
        }
    }
    let series = methods
        .iter()
        .map(|m| Series {
            label: m.clone(),
            points: validated
                .iter()
                .filter(|&&i| series_of(&outcome.rows[i]) == *m)
                .map(|&i| point(i))
                .collect(),
        })
        .collect();
    let costs: Vec<[f64; 2]> = validated
        .iter()
        .map(|&i| {
            let (s, db) = point(i);
            [s, -db]
        })
        .collect();
    let mut front: Vec<(f64, f64)> = crate::optimize::non_dominated(&costs)
        .into_iter()
        .map(|k| point(validated[k]))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    let xs: Vec<f64> = validated.iter().map(|&i| point(i).0).collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    let short = |i: usize| {
        let r = &outcome.rows[i];
        format!("{} {} {}ppd", r.label, r.hogels, r.ppd)
    };
    let mut markers: Vec<Marker> = outcome
        .neighbours
        .iter()
        .filter(|(n, _)| outcome.rows[*n].worst_psnr_db.is_some())
        .map(|&(n, axis)| {
            let (x, y) = point(n);
            Marker {
                label: format!("{} ({axis})", short(n)),
                x,
                y,
            }
        })
        .collect();
    markers.dedup();
    let highlights = outcome
        .recommended
        .map(|r| {
            let (x, y) = point(r);
            vec![Marker {
                label: format!("recommended: {}", short(r)),
                x,
                y,
            }]
        })
        .unwrap_or_default();
    let errors = Panel::Scatter(Scatter {
        axes: PanelAxes::new(
            "cost against error, every configuration validated",
            "seconds per RGB frame, measured (log)",
            "worst PSNR against the reference (dB)",
        )
        .log_x(true),
        series,
        curves: vec![
            Curve {
                label: format!("tolerance {tolerance_db} dB"),
                points: vec![(lo * 0.8, tolerance_db), (hi * 1.25, tolerance_db)],
                dashed: true,
            },
            Curve {
                label: "front: nothing both cheaper and better".into(),
                points: front,
                dashed: false,
            },
        ],
        markers,
        highlights,
    });
    let predicted = Panel::Scatter(Scatter {
        axes: PanelAxes::new(
            "the cost model against the measured frame",
            "seconds per RGB frame, predicted (log)",
            "seconds per RGB frame, measured (log)",
        )
        .log_x(true)
        .log_y(true),
        series: vec![Series {
            label: "validated configurations".into(),
            points: validated
                .iter()
                .map(|&i| (outcome.rows[i].predicted_frame_s, point(i).0))
                .collect(),
        }],
        curves: vec![Curve {
            label: "measured = predicted".into(),
            points: vec![(lo * 0.8, lo * 0.8), (hi * 1.25, hi * 1.25)],
            dashed: true,
        }],
        markers: Vec::new(),
        highlights: Vec::new(),
    });
    Figure {
        title: title.to_string(),
        panels: vec![errors, predicted],
        panel_width: 640,
        height: 480,
    }
}

/// Where a validated score is worst, and by wavelength and pupil: what dominates its error.
pub fn worst_place(score: &MethodScore) -> String {
    let mut worst = (f64::INFINITY, 0.0, 0.0, [0.0, 0.0]);
    let mut by_wavelength: Vec<(f64, f64)> = Vec::new();
    let mut by_pupil: Vec<([f64; 2], f64)> = Vec::new();
    for t in &score.tiles {
        let mut pupil = f64::INFINITY;
        for w in &t.depths {
            let mut channel = f64::INFINITY;
            for d in &w.per_depth {
                channel = channel.min(d.psnr_db);
                if d.psnr_db < worst.0 {
                    worst = (
                        d.psnr_db,
                        w.wavelength_nm,
                        d.focus_depth_m * 1e3,
                        t.pupil_mm,
                    );
                }
            }
            pupil = pupil.min(channel);
            match by_wavelength
                .iter_mut()
                .find(|(l, _)| *l == w.wavelength_nm)
            {
                Some(e) => e.1 = e.1.min(channel),
                None => by_wavelength.push((w.wavelength_nm, channel)),
            }
        }
        by_pupil.push((t.pupil_mm, pupil));
    }
    if !worst.0.is_finite() {
        return "no depth was compared".into();
    }
    format!(
        "worst {} dB at {:.0} nm, focus {:.0} mm, pupil at ({:.1}, {:.1}) mm; by wavelength {}; by pupil {}",
        crate::format::db(worst.0),
        worst.1,
        worst.2,
        worst.3[0],
        worst.3[1],
        by_wavelength
            .iter()
            .map(|(l, db)| format!("{l:.0} nm {}", crate::format::db(*db)))
            .collect::<Vec<_>>()
            .join(", "),
        by_pupil
            .iter()
            .map(|(p, db)| format!("({:.1}, {:.1}) mm {}", p[0], p[1], crate::format::db(*db)))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Why a validated configuration failed: its score under the tolerance, or its expected
/// intensity not known to 10 dB beyond it.
pub fn why_failed(score: &MethodScore, tolerance_db: f64) -> String {
    if score.worst_psnr_db < tolerance_db {
        format!(
            "{} dB, {} dB under the tolerance ({})",
            crate::format::db(score.worst_psnr_db),
            crate::format::db(tolerance_db - score.worst_psnr_db),
            worst_place(score)
        )
    } else {
        format!(
            "{} dB, but its expected intensity is known only to {} dB (a score is trusted at {} dB)",
            crate::format::db(score.worst_psnr_db),
            crate::format::db(score.subsets_agree_db),
            crate::format::db(tolerance_db + 10.0)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hop_template_is_a_fraction_of_the_hogel() {
        let hop = |t: &str, w: u32| template_method(t, w).unwrap().hop;
        assert_eq!(hop("olas/hop:w/2", 240), Some(Hop::Px(120)));
        assert_eq!(hop("olas/hop:w/4", 60), Some(Hop::Px(15)));
        assert_eq!(hop("olas/hop:8", 60), Some(Hop::Px(8)));
        // Not dividing the hogel: kept as a fraction, for the pipeline to refuse by name.
        assert_eq!(hop("olas/hop:w/7", 60), Some(Hop::PerHogel(7)));
        assert_eq!(
            template_method("light-field", 60).unwrap().label(),
            "light-field/f32"
        );
        // Not a fraction: left as it is, and refused by the grammar by name.
        let e = template_method("olas/hop:w/x", 60).unwrap_err().to_string();
        assert!(e.contains("methods") && e.contains("hop:w/x"), "{e}");
    }

    #[test]
    fn the_axes_refuse_what_belongs_to_another_axis() {
        let bad = |axes: Axes, field: &str| {
            let e = axes.check().unwrap_err().to_string();
            assert!(e.starts_with(field), "{e}");
        };
        let methods = |m: &str| Axes {
            methods: vec![m.into()],
            ..Axes::default()
        };
        bad(methods("light-field/f64"), "methods");
        bad(methods("stereogram/phase-only"), "methods");
        bad(methods("olas/phase:surface"), "methods");
        bad(methods("no-such-kernel"), "methods");
        bad(
            Axes {
                ppd: vec![f64::NAN],
                ..Axes::default()
            },
            "ppd",
        );
        bad(
            Axes {
                grids: vec![(0, 9)],
                ..Axes::default()
            },
            "grids",
        );
        bad(
            Axes {
                encodings: Vec::new(),
                ..Axes::default()
            },
            "encodings",
        );
        bad(
            Axes {
                phases: Vec::new(),
                ..Axes::default()
            },
            "phases",
        );
        assert!(Axes::default().check().is_ok());
    }

    #[test]
    fn the_default_axes_halve_the_prototypes_hogel_twice() {
        let design = Design::from_spec(&DesignSpec::prototype()).unwrap();
        let axes = Axes::for_design(&design);
        assert_eq!(axes.grids, vec![(16, 9), (32, 18), (64, 36)]);
        assert_eq!(axes.ppd, vec![20.0, 30.0]);
    }

    /// On a grid of configurations whose prediction falls toward index 0 along every axis,
    /// the cheaper neighbours of an inner one are the three one step down, and none of the
    /// corner's.
    #[test]
    fn the_cheaper_neighbours_are_one_step_along_one_axis() {
        let spec = DesignSpec {
            pitch_um: Some(8.0),
            resolution: Some("160x120".into()),
            hogels: Some("2x2".into()),
            ..DesignSpec::default()
        };
        let design = Design::from_spec(&spec).unwrap();
        let methods = [Method::from_str("stereogram").unwrap(), Method::paper()];
        let mut candidates = Vec::new();
        for (m, &method) in methods.iter().enumerate() {
            for g in 0..3 {
                for s in 0..2 {
                    candidates.push(Candidate {
                        at: [m, g, s, 0, 0, 0],
                        method,
                        spec: spec.clone(),
                        design: design.clone(),
                        work: Work {
                            samples: 0.0,
                            units: 0.0,
                        },
                        predicted_frame_s: (m * 100 + g * 10 + s) as f64,
                    });
                }
            }
        }
        // Positions depend only on the loop order above.
        let find = |at: [usize; 6]| at[0] * 6 + at[1] * 2 + at[2];
        let mut got: Vec<(usize, &str)> = cheaper_neighbours(&candidates, find([1, 1, 1, 0, 0, 0]));
        got.sort();
        let mut want = vec![
            (find([0, 1, 1, 0, 0, 0]), "method"),
            (find([1, 0, 1, 0, 0, 0]), "hogels"),
            (find([1, 1, 0, 0, 0, 0]), "ppd"),
        ];
        want.sort();
        assert_eq!(got, want);
        assert!(cheaper_neighbours(&candidates, find([0, 0, 0, 0, 0, 0])).is_empty());
        // A costlier step is not a cheaper neighbour, whatever its direction: make the finer
        // grid the cheaper one and it is the neighbour along the grid instead.
        candidates[find([1, 2, 1, 0, 0, 0])].predicted_frame_s = 0.5;
        let along: Vec<usize> = cheaper_neighbours(&candidates, find([1, 1, 1, 0, 0, 0]))
            .into_iter()
            .filter(|n| n.1 == "hogels")
            .map(|n| n.0)
            .collect();
        assert_eq!(
            along,
            vec![find([1, 0, 1, 0, 0, 0]), find([1, 2, 1, 0, 0, 0])]
        );
    }
}
