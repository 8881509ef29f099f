//! `holodesign validate`: render, compute, reconstruct and measure a design's candidate methods
//! against the reference kernel on tiles of the SLM; print the record (or JSON) and exit 1 when
//! a method misses the tolerance.

use std::path::PathBuf;

use clap::Args;
use holodesign::export::RendererConfig;
use holodesign::format::db as format_db;
use holodesign::validate::options::Options;
use holodesign::validate::{self, Report, Request};

use super::Outcome;
use super::design_args::DesignArgs;
use super::method_args::MethodArgs;
use super::output::{check_output_file, progress_bar, write_atomic, write_pictures};
use super::render::{SceneArgs, load_scene};

/// Arguments of `validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Re-check an exported renderer configuration (`holodesign export`): its design, scene,
    /// method, tiles, eye and tolerance, as recorded; fails when it no longer passes.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["methods", "tolerance_db"])]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub design: DesignArgs,
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub method: MethodArgs,
    /// Pass when the PSNR against the reference is at least this at every depth and tile, dB.
    #[arg(long, default_value_t = 30.0, value_name = "DB")]
    pub tolerance_db: f64,
    /// Where to compare: centre, discontinuity (where the eye-box centre sees the scene's
    /// largest depth step), right-edge, top-edge, corner, or all. The centre always is; each
    /// more site is one more reference and one more validation of every method.
    #[arg(
        long,
        default_value = "centre,discontinuity",
        value_name = "SITE,...",
        value_delimiter = ','
    )]
    pub sites: Vec<String>,
    /// Tiles of N×N hogels.
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub tile_hogels: u32,
    /// Focus depths, mm behind the SLM (default: the nearest, middle and farthest depth of
    /// the scene on each tile).
    #[arg(long, value_name = "MM,...", value_delimiter = ',')]
    pub focus_mm: Option<Vec<f64>>,
    /// Pupil diameter, mm.
    #[arg(long, default_value_t = 4.0, value_name = "MM")]
    pub pupil_mm: f64,
    /// Seed of the surface-anchored random initial phases.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The compared crop's side, pixels (default: the pupil's footprint on the SLM at the
    /// scene's far depth).
    #[arg(long, value_name = "N")]
    pub reference_px: Option<u32>,
    /// Initial phases: random (independent per surface point, the paper's diffuse surface;
    /// the default), smooth (seeded, surface-anchored, nearly specular) or zero; a method's own
    /// phase:NAME setting (phase:sample, phase:surface, phase:smooth, phase:zero) takes
    /// precedence, and each method's record names the model it ran with.
    #[arg(long, default_value = "random", value_name = "random|smooth|zero")]
    pub phases: String,
    /// The eye's acuity: FWHM of the Gaussian every image is blurred by, arcmin.
    #[arg(long, default_value_t = 1.0, value_name = "ARCMIN")]
    pub acuity_arcmin: f64,
    /// The reference's pupil sampling: cells across the pupil's diameter (its convergence is
    /// checked against half of it).
    #[arg(long, default_value_t = 16, value_name = "N")]
    pub pupil_samples: u32,
    /// Also measure the light-field methods' error budget: each validated again with one
    /// approximation switched off (angular sampling doubled, no window, no angle test, f64,
    /// complex), against the same reference. One full validation per line.
    #[arg(long)]
    pub budget: bool,
    /// Also check each method's expected intensity against the mean of this many single
    /// draws of its random phases (an independent estimate; its own speckle falls as
    /// 1/sqrt(N)). One draw is always made, for the speckle contrast.
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub draws: u32,
    /// Time each method by repeated plain runs on the crop lasting at least this long (and at
    /// least three): the median run is the one reported and extrapolated; 0: one run.
    #[arg(long, default_value_t = 1.0, value_name = "SECONDS")]
    pub timing_s: f64,
    /// Also build the reference hologram (the paper's: every compared pixel sums the emitters
    /// it sees, exact distances) of the scene sampled this many image pixels apart (2 when
    /// given without a value), and report it against the ideal image (`ideal.psnr_db`: the
    /// display's own limit), with its convergence at half the density (√2 times the spacing).
    #[arg(long, value_name = "PX", num_args = 0..=1, default_missing_value = "2")]
    pub reference_hologram: Option<f64>,
    /// Print the record as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write pictures into this folder: per focus depth, what the eye-box centre sees of the
    /// reference and of each method and their difference, and a contact sheet of them all.
    #[arg(long, value_name = "DIR")]
    pub pictures: Option<PathBuf>,
    /// Also write the JSON record to this file.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The validation the arguments describe.
pub fn request(args: &ValidateArgs) -> anyhow::Result<Request> {
    let options = Options {
        methods: args
            .method
            .methods
            .iter()
            .map(ToString::to_string)
            .collect(),
        tolerance_db: args.tolerance_db,
        sites: args.sites.clone(),
        tile_hogels: args.tile_hogels,
        focus_mm: args.focus_mm.clone(),
        pupil_mm: args.pupil_mm,
        seed: args.seed,
        reference_px: args.reference_px,
        phases: args.phases.clone(),
        acuity_arcmin: args.acuity_arcmin,
        pupil_samples: args.pupil_samples,
        budget: args.budget,
        draws: args.draws,
        timing_s: args.timing_s,
        reference_hologram: args.reference_hologram,
    };
    Ok(Request {
        spec: args.design.spec()?,
        scene: args.scene.name.clone(),
        fit: args.scene.fit,
        plan: options.plan()?,
    })
}

/// Print a validation record as a table.
pub fn print_report(report: &Report) {
    println!(
        "holodesign validate: design '{}', scene '{}', tolerance {} dB",
        report.design, report.scene, report.tolerance_psnr_db
    );
    println!("  compared: {}", report.tiles);
    println!("  how: {}", report.comparison);
    let r = &report.reference;
    println!(
        "  reference {}: {} ({} s); converged {} dB (against half its pupil sampling)",
        r.id,
        r.form,
        holodesign::format::summary(r.seconds),
        format_db(r.converged_db)
    );
    if let Some(i) = &report.ideal {
        if i.converged_db < report.tolerance_psnr_db + 10.0 {
            println!(
                "  note: the reference hologram agrees with itself at half its density to only {} dB, under the tolerance + 10 dB: read its figure as a bound, or lower --reference-hologram",
                format_db(i.converged_db)
            );
        }
        println!(
            "  reference hologram against it: {} dB, SSIM {:.3} (the display's own limit); {}; {} emitters in {} classes, converged {} dB (against half the density), {} s",
            format_db(i.psnr_db),
            i.ssim,
            i.form,
            i.emitters,
            i.classes,
            format_db(i.converged_db),
            holodesign::format::summary(i.seconds)
        );
    }
    for s in &report.sites {
        match &s.why_not {
            None => println!(
                "  site {}: pixels {:?}, pupils (mm) {:?}, depths (mm) {:?}, hogel corners {:?}",
                s.site.name(),
                s.pixels,
                s.pupils_mm,
                s.depths_mm,
                s.hogel_corners
            ),
            Some(why) => println!("  site {}: skipped: {why}", s.site.name()),
        }
    }
    println!(
        "  {:<34} {:>9} {:>7} {:>9} {:>9} {:>9} {:>10} {:>11}  result",
        "method", "PSNR dB", "SSIM", "render s", "cgh s", "recon s", "pairs/s", "frame s"
    );
    for m in &report.methods {
        let (render, cgh, recon) = m.tiles.iter().fold((0.0, 0.0, 0.0), |a, t| {
            (
                a.0 + t.times.render_s,
                a.1 + t.times.cgh_s,
                a.2 + t.times.reconstruct_s,
            )
        });
        println!(
            "  {:<34} {:>9} {:>7.4} {:>9.3} {:>9.3} {:>9.3} {:>10.3e} {:>11.2}  {}",
            m.label,
            format_db(m.worst_psnr_db),
            m.worst_ssim,
            render,
            cgh,
            recon,
            m.pairs_per_s,
            m.frame_s,
            if m.passed { "pass" } else { "FAIL" }
        );
        println!(
            "      expected intensity from {} classes of samples; two partitions agree to {} dB{}",
            m.subsets,
            format_db(m.subsets_agree_db),
            if m.subsets_agree_db < report.tolerance_psnr_db + 10.0 {
                " (under the tolerance + 10 dB: not accurate enough to pass)"
            } else {
                ""
            }
        );
        println!(
            "      one draw of the random phases: speckle contrast {:.2}{}",
            m.draws.speckle_contrast,
            m.draws
                .mean_agrees_db
                .map(|db| format!(
                    "; the mean of {} draws agrees with the expected intensity to {} dB",
                    m.draws.count,
                    format_db(db)
                ))
                .unwrap_or_default()
        );
        for t in &m.tiles {
            let per: Vec<String> = t
                .depths
                .iter()
                .map(|w| {
                    let d: Vec<String> = w
                        .per_depth
                        .iter()
                        .map(|d| {
                            format!("{:.0} mm {}", d.focus_depth_m * 1e3, format_db(d.psnr_db))
                        })
                        .collect();
                    format!("{:.0} nm: {}", w.wavelength_nm, d.join(", "))
                })
                .collect();
            println!(
                "      {}, pupil at ({:.2}, {:.2}) mm: worst {} dB; {}",
                t.site.name(),
                t.pupil_mm[0],
                t.pupil_mm[1],
                format_db(t.worst_psnr_db),
                per.join("; ")
            );
        }
        if !m.budget.is_empty() {
            println!("      error budget (worst PSNR with one approximation switched off):");
        }
        for b in &m.budget {
            match (b.worst_psnr_db, b.gain_db, &b.why_not) {
                (Some(db), Some(gain), _) => println!(
                    "        {:<72} {:>7} dB ({:+.1} dB)  {}",
                    b.switched_off,
                    format_db(db),
                    gain,
                    b.label
                ),
                (_, _, why) => println!(
                    "        {:<72} not run: {}",
                    b.switched_off,
                    why.as_deref().unwrap_or("")
                ),
            }
        }
    }
    println!(
        "  frame s: extrapolated to the whole SLM per RGB frame (render + hologram). {}",
        if report.passed {
            "All methods pass."
        } else {
            "A method misses the tolerance."
        }
    );
}

/// Everything a validation used and found.
pub struct Validated {
    /// What was asked.
    pub request: Request,
    /// The design.
    pub design: holodesign::display::Design,
    /// The record.
    pub report: Report,
}

/// Run a validation (a progress bar on stderr unless `quiet`).
pub fn validated(request: Request, quiet: bool) -> anyhow::Result<Validated> {
    let design = holodesign::display::Design::from_spec(&request.spec)?;
    let scene = load_scene(&request.scene, request.fit, &design)?;
    let plan = &request.plan;
    let bar = progress_bar(
        (1 + plan.methods.len() * if plan.budget { 5 } else { 1 }) as u64,
        "steps",
        quiet,
    );
    let report = validate::validate(&design, &scene, plan, |step| {
        bar.set_message(step.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    Ok(Validated {
        request,
        design,
        report,
    })
}

/// An exported configuration and the validation it records.
fn from_config(path: &std::path::Path) -> anyhow::Result<(RendererConfig, Request)> {
    use anyhow::Context;
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("config: reading {}", path.display()))?;
    let config: RendererConfig = serde_json::from_str(&text)
        .with_context(|| format!("config: {} is not a renderer configuration", path.display()))?;
    let request = config
        .request()
        .with_context(|| format!("config: {}", path.display()))?;
    Ok((config, request))
}

/// Run `validate`.
pub fn run(args: ValidateArgs) -> anyhow::Result<Outcome> {
    if let Some(path) = &args.output {
        check_output_file("output", path)?;
    }
    let (config, request) = match &args.config {
        Some(path) => {
            let (config, request) = from_config(path)?;
            // What a renderer consumes is derived from the design: refuse an edited field
            // before the validation runs.
            if let Err(e) = config.check_derived() {
                eprintln!("error: config: {}: {e}", path.display());
                return Ok(Outcome::CheckFailed);
            }
            (Some(config), request)
        }
        None => (None, request(&args)?),
    };
    let Validated {
        report,
        request,
        design,
    } = validated(request, args.quiet)?;
    // The record is measured again, not trusted; then the whole file is compared with the
    // export run again (an edited tool or name); last, its own hash.
    if let (Some(config), Some(path)) = (&config, &args.config)
        && let Err(e) = config
            .check_record(&report)
            .and_then(|()| config.check_whole(&request, &design, &report))
            .and_then(|()| config.check_content())
    {
        eprintln!("error: config: {}: {e}", path.display());
        return Ok(Outcome::CheckFailed);
    }
    let json = serde_json::to_string_pretty(&report)?;
    if let Some(path) = &args.output {
        write_atomic(path, json.as_bytes())?;
    }
    if args.json {
        println!("{json}");
    } else {
        print_report(&report);
    }
    if let Some(dir) = &args.pictures {
        let title = format!("{}, {}", report.design, report.scene);
        let sheet = write_pictures(dir, &report.pictures, &title, &report.columns())?;
        eprintln!(
            "wrote pictures into {} (sheet: {})",
            dir.display(),
            sheet.display()
        );
        // Each further site into a folder of its name.
        for (k, (site, pictures)) in report.site_pictures.iter().enumerate() {
            let title = format!("{title}, the {} site", site.name());
            let sub = dir.join(site.name());
            let sheet = write_pictures(&sub, pictures, &title, &report.site_columns(k))?;
            eprintln!("  and {} (sheet: {})", sub.display(), sheet.display());
        }
    }
    Ok(if report.passed {
        Outcome::Success
    } else {
        Outcome::CheckFailed
    })
}
