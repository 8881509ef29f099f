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

use super::Outcome;
use super::design_args::DesignArgs;
use super::explore::{HogelStudyArgs, hogel_study};
use super::output::write_atomic;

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
