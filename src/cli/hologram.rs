//! `holodesign hologram`: render a scene's light field, compute the hologram per wavelength
//! with a method, encode it, and write the complex field as `.npy` with amplitude and phase
//! PNGs.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use holodesign::cgh::Kernel;
use holodesign::cgh::npy::{self, NpyType};
use holodesign::pipeline;

use super::Outcome;
use super::design_args::DesignArgs;
use super::method_args::{MethodArgs, parse_phases};
use super::output::{write_atomic, write_png};
use super::render::{SceneArgs, parse_tile};

/// Arguments of `hologram`.
#[derive(Debug, Args)]
pub struct HologramArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    scene: SceneArgs,
    #[command(flatten)]
    method: MethodArgs,
    /// Initial phases: random (seeded by --seed), smooth (a seeded slowly varying phase over
    /// the surface) or zero.
    #[arg(long, default_value = "random", value_name = "random|smooth|zero")]
    phases: String,
    /// Seed of the random initial phases.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Compute only this rectangle of the design's hogels: first column, first row, columns,
    /// rows (whole-SLM kernels compute the whole SLM and keep these pixels).
    #[arg(long, value_name = "X0,Y0,W,H", value_delimiter = ',')]
    tile: Option<Vec<u32>>,
    /// Write complex64 instead of complex128.
    #[arg(long)]
    complex64: bool,
    /// Output folder.
    #[arg(short, long, default_value = "hologram", value_name = "DIR")]
    output: PathBuf,
}

pub fn run(args: HologramArgs) -> anyhow::Result<Outcome> {
    let design = args.design.design()?;
    let method = args.method.one()?;
    let phases = parse_phases(&args.phases, args.seed)?;
    let pixels = parse_tile(args.tile.as_deref())?
        .map(|hogels| pipeline::hogels_to_pixels(&design, Kernel::LightField, hogels));
    let scene = args.scene.load(&design)?;
    let rendered = pipeline::render(&design, &scene, &method, pixels)?;
    let lf = &rendered.light_field;
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    println!(
        "holodesign hologram: scene '{}', {method}, {} views of {}x{} px rendered in {:.3} s",
        scene.name,
        lf.views.views.len(),
        lf.views.elemental_px.x,
        lf.views.elemental_px.y,
        rendered.render_s
    );
    let computed = pipeline::compute(&design, &rendered, &method, phases, pixels)?;
    let seconds = computed.cgh_s / design.wavelengths_m.len() as f64;
    for h in &computed.holograms {
        let nm = (h.wavelength_m * 1e9).round() as u32;
        let (w, ht) = (h.width as usize, h.height as usize);
        let kind = if args.complex64 {
            NpyType::Complex64
        } else {
            NpyType::Complex128
        };
        let npy_path = args.output.join(format!("hologram_{nm}nm.npy"));
        write_atomic(&npy_path, &npy::write(&h.field, ht, w, kind))?;
        let peak = h
            .field
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let amplitude = image::GrayImage::from_fn(h.width, h.height, |i, j| {
            image::Luma([(h.field[(j * h.width + i) as usize].norm() / peak * 255.0).round() as u8])
        });
        let phase = image::GrayImage::from_fn(h.width, h.height, |i, j| {
            let a = h.field[(j * h.width + i) as usize]
                .arg()
                .rem_euclid(std::f64::consts::TAU);
            image::Luma([(a / std::f64::consts::TAU * 255.0).round() as u8])
        });
        write_png(
            &args.output.join(format!("amplitude_{nm}nm.png")),
            amplitude,
        )?;
        write_png(&args.output.join(format!("phase_{nm}nm.png")), phase)?;
        println!(
            "  {nm} nm: {}x{} px hologram (from pixel {}, {}) in {seconds:.3} s (the mean over wavelengths) -> {}",
            h.width,
            h.height,
            h.x0,
            h.y0,
            npy_path.display()
        );
    }
    Ok(Outcome::Success)
}
