//! `holodesign explore`: the whole path on the built-in default, the paper's prototype and the
//! bunny: the analytic model, the optimizer (the cheapest hogel grid by the cost model under
//! the default constraints), validation of hogel-size candidates against the reference kernel,
//! the recommendation (the cheapest that meets the tolerance), charts, a summary table, and the
//! validated renderer configuration. Writes `results/explore/`.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use holodesign::display::{Design, DesignSpec, evaluate};
use holodesign::export::{self, Provenance};
use holodesign::format::db as format_db;
use holodesign::optimize::{Objective, Problem, ProblemSpec, solve};
use holodesign::plot::{Curve, Figure, Lines, Marker, Panel, render_png};
use holodesign::validate::{self, Method, Plan, Site};

use super::Outcome;
use super::output::{progress_bar, write_atomic, write_csv};
use super::render::load_scene;
use super::validate::print_report;

/// Arguments of `explore`.
#[derive(Debug, Args)]
pub struct ExploreArgs {
    /// Output folder.
    #[arg(short, long, default_value = "results/explore", value_name = "DIR")]
    output: PathBuf,
    /// The scene validated.
    #[arg(long, default_value = "bunny", value_name = "NAME|FILE")]
    scene: String,
    /// Pass when the PSNR against the reference is at least this at every depth and tile, dB.
    #[arg(long, default_value_t = 30.0, value_name = "DB")]
    tolerance_db: f64,
    /// The N×N pixels of each tile validated, at its corner farthest from the SLM centre (the reference kernel's cost).
    #[arg(long, default_value_t = 48, value_name = "N")]
    reference_px: u32,
    /// No progress bars.
    #[arg(short, long)]
    quiet: bool,
}

/// One hogel-size candidate, predicted and measured.
#[derive(Debug, serde::Serialize)]
struct HogelRow {
    hogels: String,
    hogel_mm: f64,
    error_free_fraction: f64,
    pairs_per_frame: u64,
    worst_psnr_db: f64,
    worst_ssim: f64,
    frame_s: f64,
    passed: bool,
}

/// Run `explore`.
pub fn run(args: ExploreArgs) -> anyhow::Result<Outcome> {
    let out = &args.output;
    std::fs::create_dir_all(out)?;
    let base = DesignSpec::prototype();
    let design = Design::from_spec(&base)?;
    let report = evaluate(&design);
    let mut summary = String::new();
    writeln!(summary, "# holodesign explore: {}\n", design.name)?;
    writeln!(summary, "## 1. The analytic model\n")?;
    writeln!(summary, "```\n{}```\n", super::model::table(&report))?;
    println!("1/4 model: {}", design.name);

    // 2. The optimizer: the cheapest hogel grid (pairs per frame) under the default constraints.
    let mut problem = ProblemSpec::new(base.clone(), Objective::Pairs);
    problem.hogels_range = Some(vec![8, 64]);
    let mut grids: Vec<(u32, u32)> = vec![(16, 9), (32, 18), (64, 36)];
    match solve(&Problem::from_spec(&problem)?) {
        Ok(solution) => {
            let best = &solution.best.report;
            writeln!(
                summary,
                "## 2. The optimizer\n\nThe cost model's cheapest hogel grid for {} (hogels 8 to 64 across, dividing the SLM): {}x{}, {:.3e} pairs per frame ({} evaluations).\n",
                design.name,
                best.hogels_x,
                best.hogels_y,
                best.pairs_per_frame as f64,
                solution.evaluations
            )?;
            println!(
                "2/4 optimize: cheapest hogel grid {}x{} ({:.3e} pairs per frame)",
                best.hogels_x, best.hogels_y, best.pairs_per_frame as f64
            );
            grids.push((best.hogels_x, best.hogels_y));
        }
        Err(infeasible) => {
            // The prototype misses its own 10 mm eye box in blue (8.87 mm): the optimizer says
            // so; the hogel candidates below are validated all the same.
            writeln!(
                summary,
                "## 2. The optimizer\n\nUnder the default constraints: {infeasible}. The hogel sizes below are validated on the design as it is.\n"
            )?;
            println!("2/4 optimize: {infeasible}; validating the design as it is");
        }
    }
    // 3. Hogel sizes: the optimizer's, the default, and finer grids; predicted and measured.
    grids.sort();
    grids.dedup();
    let study = Study {
        scene: args.scene.clone(),
        tolerance_db: args.tolerance_db,
        reference_px: args.reference_px,
        quiet: args.quiet,
    };
    grids.dedup();
    let outcome = hogel_study(&base, &design, &grids, &study, out, &mut summary)?;
    write_atomic(&out.join("summary.md"), summary.as_bytes())?;
    println!("wrote {}/summary.md, hogels.csv, hogels.png", out.display());
    Ok(outcome)
}

/// What a hogel study validates with.
pub struct Study {
    /// Scene name or OBJ path (fitted).
    pub scene: String,
    /// Tolerance, dB.
    pub tolerance_db: f64,
    /// Central pixels per tile.
    pub reference_px: u32,
    /// No progress bar.
    pub quiet: bool,
}

/// Predict (eq. 16, the cost model) and measure (validation) each hogel grid of `grids` on
/// the design `base`, write hogels.csv and hogels.png into `out`, append the table and the
/// recommendation to `summary`, and export renderer.json for the cheapest grid that passes.
pub fn hogel_study(
    base: &DesignSpec,
    design: &Design,
    grids: &[(u32, u32)],
    study: &Study,
    out: &std::path::Path,
    summary: &mut String,
) -> anyhow::Result<Outcome> {
    let scene = load_scene(&study.scene, true, design)?;
    let plan = Plan {
        methods: vec![Method::paper()],
        tolerance_psnr_db: study.tolerance_db,
        sites: vec![Site::Centre, Site::Corner],
        reference_px: Some(study.reference_px),
        ..Plan::default()
    };
    let progress = progress_bar(
        (grids.len() * plan.sites.len() * 2) as u64,
        "steps",
        study.quiet,
    );
    let mut rows = Vec::new();
    let mut records = Vec::new();
    for &(hx, hy) in grids {
        let spec = DesignSpec {
            hogels: Some(format!("{hx}x{hy}")),
            ..base.clone()
        };
        let candidate = Design::from_spec(&spec)?;
        let model = evaluate(&candidate);
        let error_free = model
            .per_wavelength
            .iter()
            .map(|w| w.error_free_fraction)
            .fold(1.0, f64::min);
        let record = validate::validate(&candidate, &scene, &plan, |step| {
            progress.set_message(format!("{hx}x{hy} hogels: {step}"));
            progress.inc(1);
        })?;
        let m = &record.methods[0];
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
        records.push((spec, candidate, record));
    }
    progress.finish_and_clear();
    println!(
        "3/4 validate: {} hogel grids on {} tiles each",
        grids.len(),
        plan.sites.len()
    );
    write_csv(&out.join("hogels.csv"), &rows)?;
    let chart = Figure {
        title: format!(
            "{}: hogel size, predicted and measured ({})",
            design.name, scene.name
        ),
        panels: vec![
            Panel::Lines(Lines {
                title: "measured error against the reference".into(),
                x_label: "hogel size (mm, virtual SLM)".into(),
                y_label: "worst PSNR (dB)".into(),
                log_x: true,
                log_y: false,
                curves: vec![
                    Curve {
                        label: "light-field f32".into(),
                        points: rows
                            .iter()
                            .map(|r| (r.hogel_mm, r.worst_psnr_db.min(99.0)))
                            .collect(),
                        dashed: false,
                    },
                    Curve {
                        label: format!("tolerance {} dB", study.tolerance_db),
                        points: rows
                            .iter()
                            .map(|r| (r.hogel_mm, study.tolerance_db))
                            .collect(),
                        dashed: true,
                    },
                ],
                vlines: Vec::new(),
                markers: rows
                    .iter()
                    .map(|r| Marker {
                        label: r.hogels.clone(),
                        x: r.hogel_mm,
                        y: r.worst_psnr_db.min(99.0),
                    })
                    .collect(),
            }),
            Panel::Lines(Lines {
                title: "predicted: error-free fraction (eq. 16)".into(),
                x_label: "hogel size (mm, virtual SLM)".into(),
                y_label: "error-free fraction w3/w2".into(),
                log_x: true,
                log_y: false,
                curves: vec![Curve {
                    label: "eq. 16, worst wavelength".into(),
                    points: rows
                        .iter()
                        .map(|r| (r.hogel_mm, r.error_free_fraction))
                        .collect(),
                    dashed: false,
                }],
                vlines: Vec::new(),
                markers: Vec::new(),
            }),
            Panel::Lines(Lines {
                title: "cost".into(),
                x_label: "hogel size (mm, virtual SLM)".into(),
                y_label: "seconds per RGB frame (extrapolated)".into(),
                log_x: true,
                log_y: true,
                curves: vec![Curve {
                    label: "render + hologram, this machine".into(),
                    points: rows.iter().map(|r| (r.hogel_mm, r.frame_s)).collect(),
                    dashed: false,
                }],
                vlines: Vec::new(),
                markers: Vec::new(),
            }),
        ],
        panel_width: 560,
        height: 440,
    };
    write_atomic(&out.join("hogels.png"), &render_png(&chart)?)?;
    writeln!(summary, "## 3. Hogel sizes, predicted and measured\n")?;
    writeln!(
        summary,
        "Validated with light-field/f32 on the {} scene: {} tiles (centre and corner), the {}x{} pixels at the corner of each farthest from the SLM centre (a hogel corner, where the hogel approximation errs most) against the reference kernel on the same surface samples, every wavelength of the design, tolerance {} dB. Chart: hogels.png; data: hogels.csv.\n",
        scene.name,
        plan.sites.len(),
        study.reference_px,
        study.reference_px,
        study.tolerance_db
    )?;
    writeln!(
        summary,
        "| hogels | size mm | error-free w3/w2 | pairs/frame | worst PSNR dB | worst SSIM | s/frame | result |\n|---|---|---|---|---|---|---|---|"
    )?;
    for r in &rows {
        writeln!(
            summary,
            "| {} | {:.2} | {:.3} | {:.3e} | {} | {:.3} | {:.1} | {} |",
            r.hogels,
            r.hogel_mm,
            r.error_free_fraction,
            r.pairs_per_frame as f64,
            format_db(r.worst_psnr_db),
            r.worst_ssim,
            r.frame_s,
            if r.passed { "pass" } else { "fail" }
        )?;
    }
    // 4. The recommendation: the cheapest candidate that passes, by the cost model's pairs
    // per frame (measured seconds on a shared machine move by 2× between runs; they are
    // reported, not ranked on).
    let pick = records
        .iter()
        .zip(&rows)
        .filter(|(_, r)| r.passed)
        .min_by_key(|(_, r)| r.pairs_per_frame);
    writeln!(summary, "\n## 4. Recommendation\n")?;
    let outcome = match pick {
        Some(((spec, candidate, record), row)) => {
            print_report(record);
            let config = export::config(
                spec,
                candidate,
                record,
                &plan.methods[0],
                &Provenance {
                    scene: study.scene.clone(),
                    fit: true,
                    tile_hogels: plan.tile_hogels,
                    pupil_mm: plan.pupil_diameter_m * 1e3,
                    seed: plan.seed,
                    phases: "smooth".into(),
                    reference_px: plan.reference_px,
                },
            )?;
            write_atomic(
                &out.join("renderer.json"),
                serde_json::to_string_pretty(&config)?.as_bytes(),
            )?;
            writeln!(
                summary,
                "{} hogels: the cheapest by the cost model (fewest point-pixel pairs per frame) that meets {} dB ({} dB measured, {:.1} s per RGB frame extrapolated on this machine). Written: renderer.json (re-check with `holodesign validate --config {}/renderer.json`).",
                row.hogels,
                study.tolerance_db,
                format_db(row.worst_psnr_db),
                row.frame_s,
                out.display()
            )?;
            println!(
                "4/4 recommend: {} hogels; wrote {}/renderer.json",
                row.hogels,
                out.display()
            );
            Outcome::Success
        }
        None => {
            writeln!(
                summary,
                "No hogel size meets {} dB on this scene: no renderer configuration is written (export refuses a design that did not pass). The best reached {} dB.",
                study.tolerance_db,
                format_db(
                    rows.iter()
                        .map(|r| r.worst_psnr_db)
                        .fold(f64::MIN, f64::max)
                )
            )?;
            println!(
                "4/4 recommend: no hogel size meets {} dB; no renderer.json written (see {}/summary.md)",
                study.tolerance_db,
                out.display()
            );
            Outcome::CheckFailed
        }
    };
    Ok(outcome)
}
