//! `holodesign study NAME`: run one of the paper's reconstruction studies (fig14, fig18,
//! fig10), one of the failure studies (fig11, fig17, fresnel, precision, fig15, occlusion) or
//! the hogel-size study with its defaults, and write `<DIR>/<NAME>/data.csv`,
//! `<DIR>/<NAME>/chart.png` and `<DIR>/<NAME>/README.md` (what it measured); or, with
//! `--redraw`, the chart and the page again from the `data.csv` already there: a dispatcher
//! over [`holodesign::studies::Study`].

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
use holodesign::studies::{Fig10Config, Fig14Config, Fig18Config, Study, parse_rows, readme};

use std::io::IsTerminal;

use super::Outcome;
use super::output::{write_atomic, write_csv};

/// The studies.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Name {
    /// Fig. 14: a point's spot over depth for 1920×1080 at 8 um and 3840×2160 at 4 um.
    #[value(name = Fig14Config::COMMAND)]
    Fig14,
    /// Fig. 18: phase bits 1–8 against PSNR.
    #[value(name = Fig18Config::COMMAND)]
    Fig18,
    /// Fig. 10: complex, phase-only, and phase-only with a low-resolution amplitude.
    #[value(name = Fig10Config::COMMAND)]
    Fig10,
    /// Fig. 11: the centre camera against the offset camera over object depth (0.5–3·d_min): clipping and aliasing below d_min.
    #[value(name = Fig11Config::COMMAND)]
    Fig11,
    /// Fig. 17: sampling outside the diffraction cone (no window, no angle test) against the sliding window: aliased copies.
    #[value(name = Fig17Config::COMMAND)]
    Fig17,
    /// The Fresnel approximation against the exact distance over off-axis angle: where its error crosses the tolerance.
    #[value(name = FresnelConfig::COMMAND)]
    Fresnel,
    /// f32 against f64 over distance: the naive single-precision phase against the one computed from a small difference.
    #[value(name = PrecisionConfig::COMMAND)]
    Precision,
    /// Fig. 15: elemental-image resolution (6, 18, 30, 45 px/deg): the sampling grid the eye sees.
    #[value(name = Fig15Config::COMMAND)]
    Fig15,
    /// Hogel size against occlusion error on the occluders scene (eq. 16).
    #[value(name = OcclusionConfig::COMMAND)]
    Occlusion,
    /// Hogel size on the prototype and the bunny: the paper's kernel on three grids,
    /// predicted (eq. 16, the cost model) and measured (validation).
    #[value(name = HogelStudy::COMMAND)]
    Hogel,
    /// Each method (the paper's kernel, the stereograms, OLAS) with independent phases per
    /// light-field sample and with one per surface cell, over hogel size, on the bunny and the
    /// occluders, validated: `results/phase_models/` (18 min on two cores).
    #[value(name = PhaseModelsStudy::COMMAND)]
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
    /// Do not run the study: rewrite chart.png and README.md from the rows of the
    /// `<DIR>/<NAME>/data.csv` already there.
    #[arg(long)]
    redraw: bool,
}

/// Run `study`.
pub fn run(args: StudyArgs) -> anyhow::Result<Outcome> {
    let (out, redraw) = (args.output.as_path(), args.redraw);
    match args.name {
        Name::Fig14 => write::<Fig14Config>(out, redraw),
        Name::Fig18 => write::<Fig18Config>(out, redraw),
        Name::Fig10 => write::<Fig10Config>(out, redraw),
        Name::Fig11 => write::<Fig11Config>(out, redraw),
        Name::Fig17 => write::<Fig17Config>(out, redraw),
        Name::Fresnel => write::<FresnelConfig>(out, redraw),
        Name::Precision => write::<PrecisionConfig>(out, redraw),
        Name::Fig15 => write::<Fig15Config>(out, redraw),
        Name::Occlusion => write::<OcclusionConfig>(out, redraw),
        Name::Hogel => write::<HogelStudy>(out, redraw),
        Name::PhaseModels => write::<PhaseModelsStudy>(out, redraw),
    }?;
    Ok(Outcome::Success)
}

/// Run study `S` with its defaults and write `out/<S::NAME>/data.csv`, `chart.png` and
/// `README.md`; with `redraw`, read the rows from that `data.csv` and write the other two.
fn write<S: Study>(out: &Path, redraw: bool) -> anyhow::Result<()> {
    let out = out.join(S::NAME);
    let data = out.join("data.csv");
    let study = S::default();
    let rows = if redraw {
        read_rows::<S>(&data)?
    } else {
        std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
        let rows = run_study(&study)?;
        write_csv(&data, &rows)?;
        rows
    };
    let (chart, page) = (out.join("chart.png"), out.join("README.md"));
    write_atomic(&chart, &render_png(&study.chart(&rows))?)?;
    write_atomic(&page, readme(&study, &rows).as_bytes())?;
    let (data, chart, page) = (data.display(), chart.display(), page.display());
    if redraw {
        println!("wrote {chart} and {page} from {data}");
    } else {
        println!("wrote {data}, {chart} and {page}");
    }
    Ok(())
}

/// Run `study`, the step under way on stderr when it is a terminal.
fn run_study<S: Study>(study: &S) -> anyhow::Result<Vec<S::Row>> {
    let spinner = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new_spinner()
    } else {
        indicatif::ProgressBar::hidden()
    };
    spinner.enable_steady_tick(std::time::Duration::from_millis(250));
    let rows = study.run(&mut |step| spinner.set_message(format!("{}: {step}", S::NAME)))?;
    spinner.finish_and_clear();
    Ok(rows)
}

/// The rows of study `S`'s `data.csv` at `path`, for `--redraw`.
fn read_rows<S: Study>(path: &Path) -> anyhow::Result<Vec<S::Row>> {
    let bytes = std::fs::read(path).with_context(|| {
        format!(
            "--redraw: reading {}; run `holodesign study {}` to write it",
            path.display(),
            S::COMMAND
        )
    })?;
    let rows: Vec<S::Row> =
        parse_rows(&bytes).with_context(|| format!("--redraw: {}", path.display()))?;
    if rows.is_empty() {
        anyhow::bail!(
            "--redraw: {} has no rows; run `holodesign study {}` to write them",
            path.display(),
            S::COMMAND
        );
    }
    Ok(rows)
}
