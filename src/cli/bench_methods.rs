//! `holodesign bench methods`: per method, what a whole frame costs and how good it is, for the
//! prototype on the bunny. The FFT methods (the stereograms, OLAS) compute the whole
//! 3840×2160 RGB frame, streamed by strips ([`pipeline::frame`]), timed end to end in memory
//! (render, hologram, encoding; nothing written): the validation's median of whole frames
//! repeated for 5 s (at least three while under 50 s). The per-pair kernels' frame is the
//! validation's extrapolation from its timed crop, and is marked so. Every method's `worst_psnr_db` is the validation's, on the same sites, against
//! the same reference (the ideal image).

use holodesign::cgh::Method;
use holodesign::display::{Design, DesignSpec};
use holodesign::pipeline;
use holodesign::validate::{self, Plan};
use serde::Serialize;

use super::Outcome;
use super::output::progress_bar;
use super::render::load_scene;

/// The methods measured when none are named: the paper's kernel, the two stereograms, and
/// OLAS at three hops (120, 60 (its default) and 40 px of the prototype's 240-px hogel).
pub const DEFAULT_METHODS: &[&str] = &[
    "light-field/f32",
    "stereogram",
    "stereogram/compensated",
    "olas/hop:120",
    "olas",
    "olas/hop:40",
];

#[derive(Debug, Serialize)]
struct Report {
    design: String,
    scene: String,
    /// The SLM's pixels and the wavelengths of a frame.
    frame_px: [u32; 2],
    wavelengths_nm: Vec<f64>,
    threads: usize,
    /// What the validation compared: its crop and sites.
    compared: String,
    tolerance_psnr_db: f64,
    methods: Vec<MethodFigure>,
}

#[derive(Debug, Serialize)]
struct MethodFigure {
    label: String,
    /// Seconds per RGB frame of the whole SLM: measured (the median of whole frames) or
    /// extrapolated from the validation's timed crop.
    frame_s: f64,
    /// Whether `frame_s` was measured on whole frames (the FFT methods; else the per-pair
    /// kernels' extrapolation).
    frame_measured: bool,
    /// Strips a whole frame is streamed in ([`pipeline::strips`]).
    strips: usize,
    /// The paper kernel's frame over this one's (in this run).
    speedup_vs_paper: f64,
    worst_psnr_db: f64,
    worst_ssim: f64,
    /// The paper kernel's worst PSNR minus this one's (dB; positive: worse).
    psnr_below_paper_db: f64,
    /// The validation's accuracy of this method's expected intensity (dB).
    subsets_agree_db: f64,
}

/// Seconds of whole frames each FFT method's time is the median of (the validation's
/// [`Plan::timing_s`]).
const TIMING_S: f64 = 5.0;

pub fn run(labels: &[String], json: bool) -> anyhow::Result<Outcome> {
    let labels: Vec<&str> = if labels.is_empty() {
        DEFAULT_METHODS.to_vec()
    } else {
        labels.iter().map(String::as_str).collect()
    };
    let methods = labels
        .iter()
        .map(|l| l.parse::<Method>())
        .collect::<Result<Vec<_>, _>>()?;
    let design = Design::from_spec(&DesignSpec::prototype())?;
    let scene = load_scene("bunny", false, &design)?;
    let plan = Plan {
        methods: methods.clone(),
        // Whole frames repeated for 5 s (at least three while under 50 s): the median.
        timing_s: TIMING_S,
        ..Plan::default()
    };
    let bar = progress_bar(1 + methods.len() as u64, "steps", json);
    bar.set_message("validating");
    let report = validate::validate(&design, &scene, &plan, |step| {
        bar.set_message(format!("validated {step}"));
        bar.inc(1);
    })?;
    let mut figures = methods
        .iter()
        .zip(&report.methods)
        .map(|(method, score)| {
            Ok(MethodFigure {
                label: method.label(),
                frame_s: score.frame_s,
                frame_measured: score.frame_measured,
                strips: pipeline::strips(&design, method)?.len(),
                speedup_vs_paper: f64::NAN,
                worst_psnr_db: score.worst_psnr_db,
                worst_ssim: score.worst_ssim,
                psnr_below_paper_db: f64::NAN,
                subsets_agree_db: score.subsets_agree_db,
            })
        })
        .collect::<Result<Vec<_>, pipeline::PipelineError>>()?;
    bar.finish_and_clear();
    if let Some(paper) = figures
        .iter()
        .position(|f| f.label == Method::paper().label())
    {
        let (frame, psnr) = (figures[paper].frame_s, figures[paper].worst_psnr_db);
        for f in &mut figures {
            f.speedup_vs_paper = frame / f.frame_s;
            f.psnr_below_paper_db = psnr - f.worst_psnr_db;
        }
    }
    let slm = holodesign::cgh::SlmGrid::of(&design).pixels;
    let out = Report {
        design: design.name.clone(),
        scene: scene.name.clone(),
        frame_px: [slm.x, slm.y],
        wavelengths_nm: design.wavelengths_m.iter().map(|l| l * 1e9).collect(),
        threads: rayon::current_num_threads(),
        compared: report.tiles.clone(),
        tolerance_psnr_db: report.tolerance_psnr_db,
        methods: figures,
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(Outcome::Success);
    }
    print(&out);
    Ok(Outcome::Success)
}

fn print(r: &Report) {
    println!(
        "holodesign bench methods: design '{}', scene '{}', {}x{} px x {} wavelengths per frame, {} threads",
        r.design,
        r.scene,
        r.frame_px[0],
        r.frame_px[1],
        r.wavelengths_nm.len(),
        r.threads
    );
    println!("  validation: {}", r.compared);
    println!(
        "  {:<26} {:>10} {:>9} {:>9} {:>12}  frame",
        "method", "frame (s)", "x paper", "worst dB", "vs paper dB"
    );
    for f in &r.methods {
        println!(
            "  {:<26} {:>10.3} {:>9.1} {:>9.2} {:>+12.2}  {}",
            f.label,
            f.frame_s,
            f.speedup_vs_paper,
            f.worst_psnr_db,
            -f.psnr_below_paper_db,
            if f.frame_measured {
                format!(
                    "measured: whole frames, the median ({} strip{})",
                    f.strips,
                    if f.strips == 1 { "" } else { "s" }
                )
            } else {
                "extrapolated from the validation's timed tile".into()
            }
        );
    }
}
