//! Subcommands: one file each. They read files and arguments, call the library and print.

mod bench;
mod bench_methods;
mod bench_propagation;
mod design_args;
mod explore;
mod export;
mod hogel;
mod hologram;
mod method_args;
mod model;
mod optimize;
mod output;
mod propagate;
mod reconstruct;
mod render;
mod study;
mod sweep;
mod validate;

use clap::{Parser, Subcommand};

/// Design-space exploration for near-eye holographic displays.
#[derive(Debug, Parser)]
#[command(name = "holodesign", version, about, allow_negative_numbers = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
#[allow(clippy::large_enum_variant)] // parsed once per run
enum Command {
    /// The whole path on the built-in default (the prototype and the bunny): model, optimize,
    /// search for the cheapest configuration that passes (method, hogels, sampling,
    /// precision, encoding, phase model), export results/explore/renderer.json.
    Explore(explore::ExploreArgs),
    /// Evaluate one design with the analytic model (FoV, eye box, DoF, hogel layout, cost).
    #[command(allow_negative_numbers = true)]
    Model(model::ModelArgs),
    /// Search designs with argmin: maximize or minimize an objective under constraints.
    #[command(allow_negative_numbers = true)]
    Optimize(optimize::OptimizeArgs),
    /// Render a scene's holographic light field and write its colour and depth mosaics (PNG).
    #[command(allow_negative_numbers = true)]
    Render(render::RenderArgs),
    /// Compute a hologram (per wavelength) from a scene with a kernel; write .npy and PNGs.
    #[command(allow_negative_numbers = true)]
    Hologram(hologram::HologramArgs),
    /// Propagate a complex field (.npy) by a distance with the band-limited angular spectrum.
    #[command(allow_negative_numbers = true)]
    Propagate(propagate::PropagateArgs),
    /// Reconstruct holograms as an eye sees them focused at depths: PNGs per depth and
    /// wavelength, RGB composites, and an index of the files and methods.
    #[command(allow_negative_numbers = true)]
    Reconstruct(reconstruct::ReconstructArgs),
    /// Validate a design: its methods against the reference kernel on tiles, reconstructed
    /// through the eye (PSNR, SSIM, times); exit 1 when one misses the tolerance.
    #[command(allow_negative_numbers = true)]
    Validate(validate::ValidateArgs),
    /// Validate a design's method and, when it passes, write the renderer configuration.
    #[command(allow_negative_numbers = true)]
    Export(export::ExportArgs),
    /// Pick a hogel size: predict (eq. 16, cost) and measure (validation) the sizes that divide
    /// the SLM; recommend the cheapest that meets the tolerance.
    #[command(allow_negative_numbers = true)]
    Hogel(hogel::HogelArgs),
    /// Run one of the paper's studies (fig14, fig18, fig10; failures: fig11, fig17, fresnel,
    /// precision, fig15, occlusion; hogel, phase-models) into results/<name>/: data.csv and
    /// chart.png.
    Study(study::StudyArgs),
    /// Run sweep specs (sweeps/*.toml) into results/<name>/: CSV and charts; resumable, and
    /// split over machines with --shard K/N or --shard auto (Slurm, Kubernetes).
    Sweep(sweep::SweepArgs),
    /// Join the shards of a sweep run with --shard into the file a single run writes.
    Merge(sweep::MergeArgs),
    /// Measure throughput (designs and sweep rows per second, one and all threads) and print it.
    Bench(bench::BenchArgs),
}

/// How a successful run ended.
pub enum Outcome {
    /// Everything asked for was done and passed.
    Success,
    /// A check the user asked for failed (`--check` with unmet requirements).
    CheckFailed,
}

/// Run the parsed command.
pub fn run(cli: Cli) -> anyhow::Result<Outcome> {
    match cli.command {
        Command::Explore(args) => explore::run(args),
        Command::Model(args) => model::run(args),
        Command::Optimize(args) => optimize::run(args),
        Command::Render(args) => render::run(args),
        Command::Hologram(args) => hologram::run(args),
        Command::Propagate(args) => propagate::run(args),
        Command::Reconstruct(args) => reconstruct::run(args),
        Command::Validate(args) => validate::run(args),
        Command::Export(args) => export::run(args),
        Command::Hogel(args) => hogel::run(args),
        Command::Study(args) => study::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Merge(args) => sweep::merge(args),
        Command::Bench(args) => bench::run(args),
    }
}
