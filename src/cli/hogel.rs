//! `holodesign hogel`: go through the hogel sizes that divide the SLM (square-ish hogels from
//! 0.3 to 4 mm, up to five nearest 1 mm), predict each (eq. 16's error-free fraction, the cost
//! model's pairs per frame) and measure it (validation against the reference kernel), and
//! recommend the cheapest that meets the tolerance, with a chart and its renderer
//! configuration.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use holodesign::display::design::divisors;
use holodesign::display::{Design, DesignSpec};
use holodesign::export;
use holodesign::format::db as format_db;
use holodesign::plot::render_png;
use holodesign::studies::Study;
use holodesign::studies::hogel::{HogelRow, HogelStudy, recommend};
use holodesign::validate::{self, pictures::Column};

use super::Outcome;
use super::design_args::DesignArgs;
use super::output::{progress_bar, write_atomic, write_csv, write_pictures};
use super::render::load_scene;
use super::validate::print_report;

/// Arguments of `hogel`.
#[derive(Debug, Args)]
pub struct HogelArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    study: HogelStudyArgs,
    /// Output folder.
    #[arg(short, long, default_value = "results/hogel", value_name = "DIR")]
    output: PathBuf,
}

/// Run `hogel`.
pub fn run(args: HogelArgs) -> anyhow::Result<Outcome> {
    args.study.check()?;
    let spec = args.design.spec()?;
    let design = holodesign::display::Design::from_spec(&spec)?;
    let eff = design.effective_slm();
    let (px, py) = (eff.pixels.x, eff.pixels.y);
    // Hogels of n px across, the grid's other side the divisor that keeps them most square.
    let mut grids: Vec<(u32, u32, f64)> = divisors(px)
        .into_iter()
        .filter_map(|hx| {
            let side = px / hx;
            let hy = divisors(py)
                .into_iter()
                .min_by_key(|&hy| (py / hy).abs_diff(side))?;
            let mm = side as f64 * eff.pitch_m * 1e3;
            (0.3..=4.0).contains(&mm).then_some((hx, hy, mm))
        })
        .collect();
    grids.sort_by(|a, b| (a.2.ln().abs()).total_cmp(&b.2.ln().abs()));
    grids.truncate(5);
    if grids.is_empty() {
        anyhow::bail!(
            "hogels: no hogel grid dividing the {px}x{py} SLM gives hogels of 0.3 to 4 mm"
        );
    }
    let mut grids: Vec<(u32, u32)> = grids.into_iter().map(|(x, y, _)| (x, y)).collect();
    grids.sort();
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("output: creating {}", args.output.display()))?;
    let mut summary = String::new();
    writeln!(summary, "# holodesign hogel: {}\n", design.name)?;
    let study = args.study.study(spec, &design, grids)?;
    let outcome = hogel_study(&study, args.study.quiet, &args.output, &mut summary)?;
    write_atomic(&args.output.join("summary.md"), summary.as_bytes())?;
    print!("{summary}");
    Ok(outcome)
}

/// The flags of a hogel-size study (`explore`, `hogel`).
#[derive(Debug, Args)]
pub struct HogelStudyArgs {
    /// A built-in scene (points, plane, spring, occluders, bunny) or an OBJ file (fitted).
    #[arg(long, default_value = "bunny", value_name = "NAME|FILE")]
    pub scene: String,
    /// Pass when the PSNR against the reference is at least this at every depth and tile, dB.
    #[arg(long, default_value_t = 30.0, value_name = "DB")]
    pub tolerance_db: f64,
    /// The compared crop's side, pixels (default: the pupil's footprint on the SLM at the
    /// scene's far depth).
    #[arg(long, value_name = "N")]
    pub reference_px: Option<u32>,
    /// No progress bars.
    #[arg(short, long)]
    pub quiet: bool,
}

impl HogelStudyArgs {
    /// The flags' own checks, before any work (the study would otherwise run for half a
    /// minute before its plan refused them).
    pub fn check(&self) -> anyhow::Result<()> {
        if !self.tolerance_db.is_finite() {
            anyhow::bail!("tolerance_db: {} is not a number of dB", self.tolerance_db);
        }
        if self.reference_px == Some(0) {
            anyhow::bail!("reference_px: must be at least 1 pixel");
        }
        Ok(())
    }

    /// The study of `grids` on the design `spec` (made into `design`), the scene fitted to it.
    pub fn study(
        &self,
        spec: DesignSpec,
        design: &Design,
        grids: Vec<(u32, u32)>,
    ) -> anyhow::Result<HogelStudy> {
        Ok(HogelStudy {
            spec,
            scene_name: self.scene.clone(),
            scene: load_scene(&self.scene, true, design)?,
            grids,
            tolerance_db: self.tolerance_db,
            reference_px: self.reference_px,
        })
    }
}

/// Run a hogel study with a progress bar, write hogels.csv and hogels.png into `out`, append
/// the table and the recommendation to `summary`, and export renderer.json for the
/// recommended grid.
pub fn hogel_study(
    study: &HogelStudy,
    quiet: bool,
    out: &std::path::Path,
    summary: &mut String,
) -> anyhow::Result<Outcome> {
    let plan = study.plan();
    let progress = progress_bar(1 + study.grids.len() as u64, "steps", quiet);
    let (rows, measured) = study.measure(&mut |step| {
        progress.set_message(step.to_string());
        progress.inc(1);
    })?;
    progress.finish_and_clear();
    println!(
        "3/4 validate: {} hogel grids against one reference ({})",
        study.grids.len(),
        rows.first().map_or("", |r| r.reference_id.as_str())
    );
    write_csv(&out.join("hogels.csv"), &rows)?;
    write_atomic(&out.join("hogels.png"), &render_png(&study.chart(&rows))?)?;
    hogel_table(study, &rows, summary)?;
    if let Some(first) = measured.first() {
        let names: Vec<String> = rows
            .iter()
            .map(|r| format!("{} hogels", r.hogels))
            .collect();
        let columns: Vec<Column> = measured
            .iter()
            .zip(&names)
            .map(|(m, name)| Column {
                name,
                psnr_db: m.report.methods[0].worst_psnr_db,
                images: &m.report.methods[0].images,
            })
            .collect();
        let title = format!("{}, {}", first.report.design, first.report.scene);
        write_pictures(
            &out.join("pictures"),
            &first.report.pictures,
            &title,
            &columns,
        )?;
        writeln!(
            summary,
            "\nWhat the eye at the eye-box centre sees at each focus depth: the ideal image (the reference), each grid's expected intensity and its difference from the reference, ×{} (a difference at full brightness is {:.0}% of the reference's peak). Each image is also in `pictures/`.\n\n![validation pictures](pictures/contact_sheet.png)",
            validate::pictures::DIFFERENCE_GAIN,
            100.0 / validate::pictures::DIFFERENCE_GAIN
        )?;
    }
    // 4. The recommendation: the cheapest candidate that passes, by the cost model's pairs
    // per frame.
    writeln!(summary, "\n## 4. Recommendation\n")?;
    let Some(pick) = recommend(&rows) else {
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
        return Ok(Outcome::CheckFailed);
    };
    let (row, m) = (&rows[pick], &measured[pick]);
    print_report(&m.report);
    let config = export::config(&m.request, &m.design, &m.report, &plan.methods[0])?;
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
    Ok(Outcome::Success)
}

/// The study's table in the summary.
fn hogel_table(study: &HogelStudy, rows: &[HogelRow], summary: &mut String) -> anyhow::Result<()> {
    writeln!(summary, "## 3. Hogel sizes, predicted and measured\n")?;
    let reference = &measured_reference(rows);
    writeln!(
        summary,
        "Validated with light-field/f32 on the {} scene, every grid on the same pixels (a crop as wide as the pupil's footprint, centred on a hogel corner all the grids share) against one reference made from the scene alone (id {}, converged to {} dB at half its pupil sampling): the ideal image of the diffuse scene through those pixels and the eye's pupil, at the eye-box centre and toward its edge, every wavelength of the design; each grid's expected (speckle-free) intensity from its own kernel, both blurred by the eye's 1 arcmin acuity; tolerance {} dB. Chart: hogels.png; data: hogels.csv.\n",
        study.scene.name,
        reference.0,
        format_db(reference.1),
        study.tolerance_db
    )?;
    writeln!(
        summary,
        "| hogels | size mm | error-free w3/w2 | λ/w_h arcmin | pairs/frame | worst PSNR dB | worst SSIM | s/frame | result |\n|---|---|---|---|---|---|---|---|---|"
    )?;
    for r in rows {
        writeln!(
            summary,
            "| {} | {:.2} | {:.3} | {:.2} | {:.3e} | {} | {:.3} | {:.1} | {} |",
            r.hogels,
            r.hogel_mm,
            r.error_free_fraction,
            r.subaperture_arcmin,
            r.pairs_per_frame as f64,
            format_db(r.worst_psnr_db),
            r.worst_ssim,
            r.frame_s,
            if r.passed { "pass" } else { "fail" }
        )?;
    }
    writeln!(summary, "\n{}", explain(rows))?;
    writeln!(
        summary,
        "\nPSNR and SSIM are taken where the reference is lit (above 1% of its peak, the box grown by a tenth), the same pixels for every grid, so the figures are over what the eye sees, not diluted by the image window's dark margin."
    )?;
    Ok(())
}

/// The reference every row was measured against (its id and convergence).
fn measured_reference(rows: &[HogelRow]) -> (String, f64) {
    rows.first()
        .map(|r| (r.reference_id.clone(), r.reference_converged_db))
        .unwrap_or_default()
}

/// What the measured curve says, against the two effects that pull the hogel size apart:
/// eq. 16's occlusion error, which grows with the hogel, and the sub-aperture spread λ/w_h of a
/// sample that radiates only through its own hogel, which grows as the hogel shrinks below the
/// pupil's footprint.
fn explain(rows: &[HogelRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let best = (0..rows.len())
        .max_by(|&a, &b| rows[a].worst_psnr_db.total_cmp(&rows[b].worst_psnr_db))
        .expect("rows");
    let shape = if best == 0 {
        "best at the largest hogel: the error falls as the hogel grows, so here the sub-aperture spread of small hogels outweighs the occlusion error of large ones"
    } else if best == rows.len() - 1 {
        "best at the smallest hogel: the error grows with the hogel, as eq. 16's occlusion error predicts"
    } else {
        "best in between: the U-shape the two effects predict"
    };
    let foot = rows[0].footprint_arcmin;
    format!(
        "Measured: {shape} ({} hogels, {} dB). The pupil's footprint spreads a sample by λ/footprint = {:.2} arcmin; a hogel narrower than the footprint spreads it by λ/w_h instead ({}), against the 1 arcmin acuity; eq. 16's error-free fraction falls from {:.3} to {:.3} as the hogel grows.",
        rows[best].hogels,
        format_db(rows[best].worst_psnr_db),
        foot,
        rows.iter()
            .map(|r| format!("{}: {:.2}", r.hogels, r.subaperture_arcmin))
            .collect::<Vec<_>>()
            .join(", "),
        rows.iter()
            .map(|r| r.error_free_fraction)
            .fold(0.0, f64::max),
        rows.iter()
            .map(|r| r.error_free_fraction)
            .fold(1.0, f64::min),
    )
}
