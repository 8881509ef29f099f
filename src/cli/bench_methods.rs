//! `holodesign bench methods`: per method, what a whole frame costs and how good it is, for the
//! prototype on the bunny. The FFT methods (the stereograms, OLAS) compute the whole
//! 3840×2160 RGB frame, streamed by strips ([`pipeline::frame`]), timed end to end in memory
//! (render, hologram, encoding; nothing written): the validation's median of whole frames
//! repeated for 5 s (at least three while under 50 s). The per-pair kernels' frame is the
//! validation's extrapolation from its timed crop, and is marked so. Every method's `worst_psnr_db` is the validation's, on the same sites, against
//! the same reference (the ideal image).

use anyhow::Context;
use holodesign::cgh::Method;
use holodesign::display::{Design, DesignSpec};
use holodesign::pipeline;
use holodesign::validate::{self, Plan};
use serde::Serialize;

use super::Outcome;
use super::output::progress_bar;
use super::render::load_scene;

/// The methods measured when none are named, `LABEL[@HOGELS]` (default the prototype's 16x9
/// hogels of 240 px): the paper's kernel, the two stereograms, OLAS at hops of 120 and 60 px
/// (its default, a quarter of the hogel); and on 32x18 hogels of 120 px the stereogram and
/// OLAS at hops of 60 and 30 px.
pub const DEFAULT_METHODS: &[&str] = &[
    "light-field/f32",
    "stereogram",
    "stereogram/compensated",
    "olas/hop:120",
    "olas",
    "stereogram@32x18",
    "olas/hop:60@32x18",
    "olas@32x18",
];

#[derive(Debug, Serialize)]
struct Report {
    design: String,
    scene: String,
    /// The SLM's pixels and the wavelengths of a frame.
    frame_px: [u32; 2],
    wavelengths_nm: Vec<f64>,
    threads: usize,
    tolerance_psnr_db: f64,
    methods: Vec<MethodFigure>,
}

#[derive(Debug, Serialize)]
struct MethodFigure {
    label: String,
    /// The hogel grid it ran on, and a hogel's (OLAS: a window's) pixels across.
    hogels: String,
    hogel_px: u32,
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
    /// What the validation compared (its crop and sites; one per hogel grid).
    compared: String,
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
    // LABEL[@HOGELS]: the method, and the hogel grid it runs on (default the prototype's).
    let entries = labels
        .iter()
        .map(|l| {
            let (label, hogels) = match l.split_once('@') {
                Some((m, h)) => (m, Some(h.to_string())),
                None => (*l, None),
            };
            Ok((label.parse::<Method>()?, hogels))
        })
        .collect::<anyhow::Result<Vec<(Method, Option<String>)>>>()?;
    let mut grids: Vec<Option<String>> = Vec::new();
    for (_, h) in &entries {
        if !grids.contains(h) {
            grids.push(h.clone());
        }
    }
    let bar = progress_bar(entries.len() as u64 + grids.len() as u64, "steps", json);
    let mut figures = Vec::new();
    let mut first = None;
    for hogels in &grids {
        let spec = DesignSpec {
            hogels: hogels.clone().or(DesignSpec::prototype().hogels),
            ..DesignSpec::prototype()
        };
        let design = Design::from_spec(&spec)?;
        let scene = load_scene("bunny", false, &design)?;
        let methods: Vec<Method> = entries
            .iter()
            .filter(|(_, h)| h == hogels)
            .map(|(m, _)| *m)
            .collect();
        let plan = Plan {
            methods: methods.clone(),
            // Whole frames repeated for 5 s (at least three while under 50 s): the median.
            timing_s: TIMING_S,
            ..Plan::default()
        };
        let grid = format!("{}x{}", design.hogels.x, design.hogels.y);
        bar.set_message(format!("validating on {grid} hogels"));
        let report = validate::validate(&design, &scene, &plan, |step| {
            bar.set_message(format!("validated {step} on {grid} hogels"));
            bar.inc(1);
        })?;
        for (method, score) in methods.iter().zip(&report.methods) {
            figures.push(MethodFigure {
                label: method.label(),
                hogels: grid.clone(),
                hogel_px: pipeline::hogel_px(&design, method.kernel).x,
                frame_s: score.frame_s,
                frame_measured: score.frame_measured,
                strips: pipeline::strips(&design, method)?.len(),
                speedup_vs_paper: f64::NAN,
                worst_psnr_db: score.worst_psnr_db,
                worst_ssim: score.worst_ssim,
                psnr_below_paper_db: f64::NAN,
                subsets_agree_db: score.subsets_agree_db,
                compared: report.tiles.clone(),
            });
        }
        first.get_or_insert((design, scene.name.clone()));
    }
    bar.finish_and_clear();
    let (design, scene) = first.context("no methods")?;
    let paper = figures.iter().position(|f| {
        f.label == Method::paper().label()
            && f.hogels == format!("{}x{}", design.hogels.x, design.hogels.y)
    });
    if let Some(paper) = paper {
        let (frame, psnr) = (figures[paper].frame_s, figures[paper].worst_psnr_db);
        for f in &mut figures {
            f.speedup_vs_paper = frame / f.frame_s;
            f.psnr_below_paper_db = psnr - f.worst_psnr_db;
        }
    }
    let slm = holodesign::cgh::SlmGrid::of(&design).pixels;
    let out = Report {
        design: design.name.clone(),
        scene,
        frame_px: [slm.x, slm.y],
        wavelengths_nm: design.wavelengths_m.iter().map(|l| l * 1e9).collect(),
        threads: rayon::current_num_threads(),
        tolerance_psnr_db: plan_tolerance(),
        methods: figures,
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(Outcome::Success);
    }
    print(&out);
    Ok(Outcome::Success)
}

fn plan_tolerance() -> f64 {
    Plan::default().tolerance_psnr_db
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
    println!(
        "  {:<26} {:>7} {:>10} {:>9} {:>9} {:>12}  frame",
        "method", "hogels", "frame (s)", "x paper", "worst dB", "vs paper dB"
    );
    for f in &r.methods {
        println!(
            "  {:<26} {:>7} {:>10.3} {:>9.1} {:>9.2} {:>+12.2}  {}",
            f.label,
            f.hogels,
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
    let mut seen = Vec::new();
    for f in &r.methods {
        if !seen.contains(&f.hogels) {
            println!("  validation on {} hogels: {}", f.hogels, f.compared);
            seen.push(f.hogels.clone());
        }
    }
}
