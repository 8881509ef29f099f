//! `holodesign hologram`: render a scene's light field, compute the hologram per wavelength
//! with a method, encode it, and write the complex field as `.npy` with amplitude and phase
//! PNGs.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use holodesign::cgh::npy::{self, NpyType};
use holodesign::cgh::{Hologram, Kernel, Method, PhaseModel, SlmGrid};
use holodesign::display::Design;
use holodesign::lightfield::HogelRect;
use holodesign::pipeline;
use holodesign::scene::Scene;

use super::Outcome;
use super::design_args::DesignArgs;
use super::method_args::{MethodArgs, parse_phases};
use super::output::{AtomicFile, write_png};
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
    /// the surface) or zero; a method's own phase:NAME setting takes precedence (phase:surface
    /// is only a setting: its cell follows the design's angular sampling).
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
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    let kind = if args.complex64 {
        NpyType::Complex64
    } else {
        NpyType::Complex128
    };
    match pixels {
        Some(px) => tile(&args, &design, &scene, &method, phases, px, kind),
        None => whole(&args, &design, &scene, &method, phases, kind),
    }
}

/// A tile: rendered and computed at once, written whole.
fn tile(
    args: &HologramArgs,
    design: &Design,
    scene: &Scene,
    method: &Method,
    phases: PhaseModel,
    px: HogelRect,
    kind: NpyType,
) -> anyhow::Result<Outcome> {
    let rendered = pipeline::render(design, scene, method, Some(px))?;
    let lf = &rendered.light_field;
    println!(
        "holodesign hologram: scene '{}', {method}, {} views of {}x{} px rendered in {:.3} s",
        scene.name,
        lf.views.views.len(),
        lf.views.elemental_px.x,
        lf.views.elemental_px.y,
        rendered.render_s
    );
    let computed = pipeline::compute(design, &rendered, method, phases, Some(px))?;
    let seconds = computed.cgh_s / design.wavelengths_m.len() as f64;
    for h in &computed.holograms {
        let nm = (h.wavelength_m * 1e9).round() as u32;
        let mut out = Output::new(&args.output, nm, h.width, h.height, kind)?;
        out.strip(h)?;
        let npy_path = out.finish()?;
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

/// The whole SLM, streamed strip by strip ([`pipeline::frame`]): each strip's rows are
/// appended to the `.npy` files as they are made, and the frame's measured time printed.
fn whole(
    args: &HologramArgs,
    design: &Design,
    scene: &Scene,
    method: &Method,
    phases: PhaseModel,
    kind: NpyType,
) -> anyhow::Result<Outcome> {
    let slm = SlmGrid::of(design).pixels;
    let mut outputs = design
        .wavelengths_m
        .iter()
        .map(|l| {
            let nm = (l * 1e9).round() as u32;
            Output::new(&args.output, nm, slm.x, slm.y, kind)
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let start = Instant::now();
    let mut writing = Duration::ZERO;
    let cost = pipeline::frame(design, scene, method, phases, |_, holograms| {
        let t = Instant::now();
        for (out, h) in outputs.iter_mut().zip(&holograms) {
            out.strip(h)?;
        }
        writing += t.elapsed();
        anyhow::Ok(())
    })?;
    let computed_s = start.elapsed().saturating_sub(writing).as_secs_f64();
    let t = Instant::now();
    let paths = outputs
        .into_iter()
        .map(Output::finish)
        .collect::<anyhow::Result<Vec<_>>>()?;
    let written_s = (writing + t.elapsed()).as_secs_f64();
    println!(
        "holodesign hologram: scene '{}', {method}, the whole {}x{} px frame, {} wavelengths, in {} strip{}",
        scene.name,
        slm.x,
        slm.y,
        design.wavelengths_m.len(),
        cost.strips,
        if cost.strips == 1 { "" } else { "s" }
    );
    println!(
        "  measured: {computed_s:.3} s per frame (render {:.3} s, hologram and encoding {:.3} s); writing {written_s:.3} s",
        cost.render_s, cost.cgh_s
    );
    for path in paths {
        println!("  -> {}", path.display());
    }
    Ok(Outcome::Success)
}

/// One wavelength's files: the `.npy` written a strip at a time, the amplitude and phase kept
/// (4 and 1 bytes per pixel) for the PNGs, which need the whole frame's peak.
struct Output {
    dir: PathBuf,
    nm: u32,
    width: u32,
    kind: NpyType,
    npy: AtomicFile,
    amplitude: Vec<f32>,
    phase: Vec<u8>,
}

impl Output {
    fn new(dir: &Path, nm: u32, width: u32, height: u32, kind: NpyType) -> anyhow::Result<Output> {
        let mut npy = AtomicFile::create(&dir.join(format!("hologram_{nm}nm.npy")))?;
        npy.write(&npy::header_bytes(height as usize, width as usize, kind))?;
        let n = width as usize * height as usize;
        Ok(Output {
            dir: dir.to_path_buf(),
            nm,
            width,
            kind,
            npy,
            amplitude: Vec::with_capacity(n),
            phase: Vec::with_capacity(n),
        })
    }

    /// The next rows, the hologram's (as wide as the file).
    fn strip(&mut self, h: &Hologram) -> anyhow::Result<()> {
        anyhow::ensure!(h.width == self.width, "a strip as wide as the hologram");
        let mut bytes = Vec::with_capacity(h.field.len() * 16);
        npy::append(&h.field, self.kind, &mut bytes);
        self.npy.write(&bytes)?;
        let tau = std::f64::consts::TAU;
        self.amplitude
            .extend(h.field.iter().map(|z| z.norm() as f32));
        self.phase.extend(
            h.field
                .iter()
                .map(|z| (z.arg().rem_euclid(tau) / tau * 255.0).round() as u8),
        );
        Ok(())
    }

    /// The PNGs, and the `.npy` put in place; its path.
    fn finish(self) -> anyhow::Result<PathBuf> {
        let (w, h) = (self.width, (self.phase.len() / self.width as usize) as u32);
        let peak = self
            .amplitude
            .iter()
            .fold(0.0f32, |m, &a| m.max(a))
            .max(f32::MIN_POSITIVE);
        let amplitude = image::GrayImage::from_fn(w, h, |i, j| {
            let a = self.amplitude[(j * w + i) as usize];
            image::Luma([(a / peak * 255.0).round() as u8])
        });
        let phase = image::GrayImage::from_raw(w, h, self.phase).context("the phase image")?;
        let nm = self.nm;
        write_png(&self.dir.join(format!("amplitude_{nm}nm.png")), amplitude)?;
        write_png(&self.dir.join(format!("phase_{nm}nm.png")), phase)?;
        let path = self.dir.join(format!("hologram_{nm}nm.npy"));
        self.npy.commit()?;
        Ok(path)
    }
}
