//! `holodesign study NAME`: run one of the paper's reconstruction studies (fig14, fig18,
//! fig10), one of the failure studies (fig11, fig17, fresnel, precision, fig15, occlusion) or
//! the hogel-size study with its defaults, and write `<DIR>/<NAME>/data.csv` and
//! `<DIR>/<NAME>/chart.png`: a dispatcher over [`holodesign::studies::Study`].

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, ValueEnum};
use holodesign::plot::render_png;
use holodesign::studies::fig11::Fig11Config;
use holodesign::studies::fig15::Fig15Config;
use holodesign::studies::fig17::Fig17Config;
use holodesign::studies::fresnel::FresnelConfig;
use holodesign::studies::hogel::HogelStudy;
use holodesign::studies::occlusion::OcclusionConfig;
use holodesign::studies::phase_models::PhaseModelsStudy;
use holodesign::studies::precision::PrecisionConfig;
use holodesign::studies::{Fig10Config, Fig14Config, Fig18Config, Study};

use std::io::IsTerminal;

use super::Outcome;
use super::output::{write_atomic, write_csv};

/// The studies.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Name {
    /// Fig. 14: a point's spot over depth for 1920×1080 at 8 um and 3840×2160 at 4 um.
    #[value(name = Fig14Config::NAME)]
    Fig14,
    /// Fig. 18: phase bits 1–8 against PSNR.
    #[value(name = Fig18Config::NAME)]
    Fig18,
    /// Fig. 10: complex, phase-only, and phase-only with a low-resolution amplitude.
    #[value(name = Fig10Config::NAME)]
    Fig10,
    /// Fig. 11: the centre camera against the offset camera over object depth (0.5–3·d_min): clipping and aliasing below d_min.
    #[value(name = Fig11Config::NAME)]
    Fig11,
    /// Fig. 17: sampling outside the diffraction cone (no window, no angle test) against the sliding window: aliased copies.
    #[value(name = Fig17Config::NAME)]
    Fig17,
    /// The Fresnel approximation against the exact distance over off-axis angle: where its error crosses the tolerance.
    #[value(name = FresnelConfig::NAME)]
    Fresnel,
    /// f32 against f64 over distance: the naive single-precision phase against the one computed from a small difference.
    #[value(name = PrecisionConfig::NAME)]
    Precision,
    /// Fig. 15: elemental-image resolution (6, 18, 30, 45 px/deg): the sampling grid the eye sees.
    #[value(name = Fig15Config::NAME)]
    Fig15,
    /// Hogel size against occlusion error on the occluders scene (eq. 16).
    #[value(name = OcclusionConfig::NAME)]
    Occlusion,
    /// Hogel size on the prototype and the bunny: the paper's kernel on three grids,
    /// predicted (eq. 16, the cost model) and measured (validation).
    #[value(name = HogelStudy::NAME)]
    Hogel,
    /// Each method (the paper's kernel, the stereograms, OLAS) with independent phases per
    /// light-field sample and with one per surface cell, over hogel size, on the bunny and the
    /// occluders, validated: `results/phase_models/` (18 min on two cores).
    #[value(name = "phase-models")]
    PhaseModels,
}

/// Arguments of `study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The study.
    #[arg(value_enum)]
    name: Name,
    /// Output folder; the study writes into its own subfolder.
    #[arg(short, long, default_value = "results", value_name = "DIR")]
    output: PathBuf,
}

/// Run `study`.
pub fn run(args: StudyArgs) -> anyhow::Result<Outcome> {
    let out = &args.output;
    match args.name {
        Name::Fig14 => write::<Fig14Config>(out),
        Name::Fig18 => write::<Fig18Config>(out),
        Name::Fig10 => write::<Fig10Config>(out),
        Name::Fig11 => write::<Fig11Config>(out),
        Name::Fig17 => write::<Fig17Config>(out),
        Name::Fresnel => write::<FresnelConfig>(out),
        Name::Precision => write::<PrecisionConfig>(out),
        Name::Fig15 => write::<Fig15Config>(out),
        Name::Occlusion => write::<OcclusionConfig>(out),
        Name::Hogel => write::<HogelStudy>(out),
        Name::PhaseModels => write::<PhaseModelsStudy>(out),
    }?;
    Ok(Outcome::Success)
}

/// Run study `S` with its defaults and write `out/<S::NAME>/data.csv` and `chart.png`.
fn write<S: Study>(out: &Path) -> anyhow::Result<()> {
    let out = out.join(S::NAME);
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let study = S::default();
    // The step under way, on stderr when it is a terminal.
    let spinner = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new_spinner()
    } else {
        indicatif::ProgressBar::hidden()
    };
    spinner.enable_steady_tick(std::time::Duration::from_millis(250));
    let rows = study.run(&mut |step| spinner.set_message(format!("{}: {step}", S::NAME)))?;
    spinner.finish_and_clear();
    write_csv(&out.join("data.csv"), &rows)?;
    write_atomic(&out.join("chart.png"), &render_png(&study.chart(&rows))?)?;
    println!(
        "wrote {} and {}",
        out.join("data.csv").display(),
        out.join("chart.png").display()
    );
    Ok(())
}
