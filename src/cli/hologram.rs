//! `holodesign hologram`: render a scene's light field, compute the hologram per wavelength
//! with a kernel, encode it, and write the complex field as `.npy` with amplitude and phase
//! PNGs.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use holodesign::cgh::encode::{Encoding, encode};
use holodesign::cgh::npy::{self, NpyType};
use holodesign::cgh::{self, Distance, KernelOptions, PhaseModel, Precision, SlmGrid};
use holodesign::lightfield::{self, CameraLayout};

use super::Outcome;
use super::design_args::DesignArgs;
use super::output::{write_atomic, write_png};
use super::render::{SceneArgs, parse_tile};

/// Arguments of `hologram`.
#[derive(Debug, Args)]
pub struct HologramArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    scene: SceneArgs,
    /// Kernel: light-field (the paper's, offset cameras), reference (one camera per pixel,
    /// exact), center-camera (Zhang et al. 2015), single-hogel (Maimone et al. 2017), layer
    /// (the single view sliced into --layers depth planes, each propagated by the angular
    /// spectrum method).
    #[arg(long, default_value = "light-field", value_name = "KERNEL")]
    kernel: String,
    /// f64 (the slow exact kernel), f32 (the fast vectorised kernel; phase from a small
    /// difference) or f32-naive (shows the failure).
    #[arg(long, default_value = "f64", value_name = "PRECISION")]
    precision: String,
    /// Depth planes of the layer kernel.
    #[arg(long, default_value_t = 16, value_name = "N")]
    layers: usize,
    /// Use the Fresnel (paraxial) distance instead of the exact one.
    #[arg(long)]
    fresnel: bool,
    /// Sum the whole elemental image instead of each pixel's sliding window.
    #[arg(long)]
    no_window: bool,
    /// Skip the diffraction-angle test.
    #[arg(long)]
    no_angle_test: bool,
    /// Initial phases: random (seeded by --seed), smooth (a seeded slowly varying phase over
    /// the surface) or zero.
    #[arg(long, default_value = "random", value_name = "random|smooth|zero")]
    phases: String,
    /// Seed of the random initial phases.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// complex, phase-only, quantized:BITS (1 to 8) or double-phase.
    #[arg(long, default_value = "complex", value_name = "ENCODING")]
    encoding: String,
    /// Compute only this rectangle of hogels: first column, first row, columns, rows.
    #[arg(long, value_name = "X0,Y0,W,H", value_delimiter = ',')]
    tile: Option<Vec<u32>>,
    /// Write complex64 instead of complex128.
    #[arg(long)]
    complex64: bool,
    /// Output folder.
    #[arg(short, long, default_value = "hologram", value_name = "DIR")]
    output: PathBuf,
}

/// `--precision`.
pub fn parse_precision(text: &str) -> anyhow::Result<Precision> {
    Ok(match text {
        "f64" => Precision::F64,
        "f32" => Precision::F32,
        "f32-naive" => Precision::F32Naive,
        other => bail!("precision: '{other}' is not f64, f32 or f32-naive"),
    })
}

/// `--phases` with `--seed`.
pub fn parse_phases(text: &str, seed: u64) -> anyhow::Result<PhaseModel> {
    Ok(match text {
        "random" => PhaseModel::Random { seed },
        "zero" => PhaseModel::Zero,
        "smooth" => PhaseModel::Smooth { seed },
        other => bail!("phases: '{other}' is not random, smooth or zero"),
    })
}

/// `--encoding`.
pub fn parse_encoding(text: &str) -> anyhow::Result<Encoding> {
    Ok(match text {
        "complex" => Encoding::Complex,
        "phase-only" => Encoding::PhaseOnly,
        "double-phase" => Encoding::DoublePhase,
        t => match t.strip_prefix("quantized:").map(str::parse::<u8>) {
            Some(Ok(bits)) if (1..=8).contains(&bits) => Encoding::Quantized { bits },
            _ => bail!(
                "encoding: '{t}' is not complex, phase-only, quantized:BITS (1 to 8) or double-phase"
            ),
        },
    })
}

pub fn run(args: HologramArgs) -> anyhow::Result<Outcome> {
    let design = args.design.design()?;
    let layout = match args.kernel.as_str() {
        "light-field" => CameraLayout::Offset,
        "reference" => CameraLayout::PixelHogels,
        "center-camera" => CameraLayout::CenterCamera,
        "single-hogel" | "layer" => CameraLayout::SingleHogel,
        other => {
            bail!(
                "kernel: '{other}' is not light-field, reference, center-camera, single-hogel or layer"
            )
        }
    };
    let layered = args.kernel == "layer";
    if layered && args.layers == 0 {
        bail!("layers: the layer kernel needs at least one depth plane");
    }
    if layered && args.tile.is_some() {
        bail!(
            "tile: the layer kernel propagates whole planes, so it computes the whole SLM; drop --tile"
        );
    }
    let precision = parse_precision(&args.precision)?;
    let phases = parse_phases(&args.phases, args.seed)?;
    let encoding = parse_encoding(&args.encoding)?;
    let rect = parse_tile(args.tile.as_deref())?;
    // The reference kernel has one view per pixel: tiles are in pixels there.
    let options = KernelOptions {
        // The reference and centre-camera kernels use each view whole.
        window: !args.no_window
            && matches!(layout, CameraLayout::Offset | CameraLayout::SingleHogel),
        angle_test: !args.no_angle_test,
        distance: if args.fresnel {
            Distance::Fresnel
        } else {
            Distance::Exact
        },
        precision,
    };
    let scene = args.scene.load(&design)?;
    let grid = SlmGrid::of(&design);
    let start = Instant::now();
    let mut views = lightfield::views(&design, layout, rect)?;
    if layered && views.elemental_px.x < grid.pixels.x {
        // The layer planes are SLM-sized: render the one view at least that fine, so that
        // every pixel of a plane can receive a sample.
        let finer = grid.pixels.x as f64 / views.elemental_px.x as f64;
        let mut fine = design.clone();
        fine.angular_sampling_per_rad *= finer * 1.05;
        views = lightfield::views(&fine, layout, rect)?;
    }
    let lf = lightfield::render(&scene, views);
    let render_s = start.elapsed().as_secs_f64();
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    println!(
        "holodesign hologram: scene '{}', {} kernel, {} views of {}x{} px rendered in {:.3} s",
        scene.name,
        args.kernel,
        lf.views.views.len(),
        lf.views.elemental_px.x,
        lf.views.elemental_px.y,
        render_s
    );
    for &l in &design.wavelengths_m {
        let start = Instant::now();
        // f32 with the exact distance runs the fast kernel (checked against the slow one in
        // tests/cgh.rs); every other choice runs the slow, obviously-right one.
        let field = if layered {
            cgh::layer::layers(&lf, &grid, l, phases, args.layers)?
        } else if precision == Precision::F32 && options.distance == Distance::Exact {
            cgh::fast::light_field_fast(&lf, &grid, l, phases, options, cgh::fast::simd())
        } else {
            cgh::light_field(&lf, &grid, l, phases, options)
        };
        let h = encode(&field, encoding);
        let seconds = start.elapsed().as_secs_f64();
        let nm = (l * 1e9).round() as u32;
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
            "  {nm} nm: {}x{} px hologram (from pixel {}, {}) in {seconds:.3} s -> {}",
            h.width,
            h.height,
            h.x0,
            h.y0,
            npy_path.display()
        );
    }
    Ok(Outcome::Success)
}
