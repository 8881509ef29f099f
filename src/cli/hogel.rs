//! `holodesign hogel`: go through the hogel sizes that divide the SLM (square-ish hogels from
//! 0.3 to 4 mm, up to five nearest 1 mm), predict each (eq. 16's error-free fraction, the cost
//! model's pairs per frame) and measure it (validation against the reference kernel), and
//! recommend the cheapest that meets the tolerance, with a chart and its renderer
//! configuration.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use holodesign::display::design::divisors;

use super::Outcome;
use super::design_args::DesignArgs;
use super::explore::{Study, hogel_study};
use super::output::write_atomic;

/// Arguments of `hogel`.
#[derive(Debug, Args)]
pub struct HogelArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// A built-in scene (points, plane, spring, occluders, bunny) or an OBJ file (fitted).
    #[arg(long, default_value = "bunny", value_name = "NAME|FILE")]
    scene: String,
    /// Pass when the PSNR against the reference is at least this at every depth and tile, dB.
    #[arg(long, default_value_t = 30.0, value_name = "DB")]
    tolerance_db: f64,
    /// The N×N pixels of each tile validated, at its corner farthest from the SLM centre (the reference kernel's cost).
    #[arg(long, default_value_t = 48, value_name = "N")]
    reference_px: u32,
    /// Output folder.
    #[arg(short, long, default_value = "results/hogel", value_name = "DIR")]
    output: PathBuf,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

/// Run `hogel`.
pub fn run(args: HogelArgs) -> anyhow::Result<Outcome> {
    let spec = args.design.spec()?;
    let design = holodesign::display::Design::from_spec(&spec)?;
    let eff = design
        .effective()
        .expect("a validated design has an effective SLM");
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
    std::fs::create_dir_all(&args.output)?;
    let mut summary = String::new();
    writeln!(summary, "# holodesign hogel: {}\n", design.name)?;
    let outcome = hogel_study(
        &spec,
        &design,
        &grids,
        &Study {
            scene: args.scene.clone(),
            tolerance_db: args.tolerance_db,
            reference_px: args.reference_px,
            quiet: args.quiet,
        },
        &args.output,
        &mut summary,
    )?;
    write_atomic(&args.output.join("summary.md"), summary.as_bytes())?;
    print!("{summary}");
    Ok(outcome)
}
