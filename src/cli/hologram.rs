//! `holodesign hologram`: render a scene's light field, compute the hologram per wavelength
//! with a method, encode it, and write the complex field as `.npy` with amplitude and phase
//! PNGs; with `--slm NAME`, also the phase as the catalogue panel's driver takes it
//! ([`holodesign::cgh::slm`]) and a sidecar that records how.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use holodesign::cgh::npy::{self, NpyType};
use holodesign::cgh::slm::{self, PanelEncoding};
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
    /// Also bundle every wavelength's hologram with its metadata into `hologram.npz` (NumPy's
    /// `savez`: entries `hologram_<nm>nm`, `wavelength_nm`, `pitch_um`).
    #[arg(long)]
    npz: bool,
    /// Also write each wavelength's phase as a phase panel of the catalogue takes it (PLUTO,
    /// LETO, GAEA, ...): `slm_<nm>nm.png` at the panel's native resolution, the design's
    /// pixels centred (refused when they do not fit or the pitch is not the panel's), and
    /// `slm_<nm>nm.json` recording the panel, pitch, wavelength, origin and levels. The
    /// field's amplitude is discarded, as a phase panel shows it.
    #[arg(long, value_name = "NAME")]
    slm: Option<String>,
    /// Bits per level of --slm: 8, 10 or 12 (above 8, 16-bit grey PNGs holding the level).
    #[arg(long, default_value_t = 8, value_name = "BITS")]
    slm_bits: u8,
    /// The level that shows 2π on the panel, one per wavelength in the design's order, or one
    /// for all [default: 2^bits].
    #[arg(long = "slm-2pi-level", value_delimiter = ',', value_name = "LEVEL")]
    slm_2pi_level: Option<Vec<u32>>,
    /// The panel's lookup tables, one per wavelength in the design's order or one for all: a
    /// text file per table giving the value written for each level (`LEVEL VALUE` per line, or
    /// the values in level order), every level below the 2π level once and no value twice.
    #[arg(long, value_delimiter = ',', value_name = "FILE")]
    slm_lut: Option<Vec<PathBuf>>,
    /// The panel's phase runs the other way: each phase is written as −φ.
    #[arg(long)]
    slm_invert: bool,
    /// Mirror the --slm image: x (left to right), y (top to bottom) or xy, before rotating.
    #[arg(long, value_name = "x|y|xy")]
    slm_flip: Option<String>,
    /// Rotate the --slm image clockwise by 0, 90, 180 or 270 degrees.
    #[arg(long, default_value_t = 0, value_name = "DEG")]
    slm_rotate: u16,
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
    let panel = slm_target(&args, &design)?;
    if panel.is_some() && pixels.is_some() {
        anyhow::bail!("slm: a panel's image is the whole frame; drop --tile");
    }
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
        None => whole(
            &args,
            &design,
            &scene,
            &method,
            phases,
            kind,
            panel.as_ref(),
        ),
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
    let mut npy_paths = Vec::new();
    for h in &computed.holograms {
        let nm = (h.wavelength_m * 1e9).round() as u32;
        let mut out = Output::new(&args.output, nm, h.width, h.height, kind)?;
        out.strip(h)?;
        let npy_path = out.finish()?;
        npy_paths.push(npy_path.clone());
        println!(
            "  {nm} nm: {}x{} px hologram (from pixel {}, {}) in {seconds:.3} s (the mean over wavelengths) -> {}",
            h.width,
            h.height,
            h.x0,
            h.y0,
            npy_path.display()
        );
    }
    if args.npz {
        let bundle = write_bundle(&args.output, design, &npy_paths)?;
        println!(
            "  -> {} (every wavelength, with its metadata)",
            bundle.display()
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
    panel: Option<&SlmTarget>,
) -> anyhow::Result<Outcome> {
    let slm = SlmGrid::of(design).pixels;
    let mut outputs = design
        .wavelengths_m
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let nm = (l * 1e9).round() as u32;
            let mut out = Output::new(&args.output, nm, slm.x, slm.y, kind)?;
            out.panel = panel.map(|p| PanelOut {
                target: p.clone(),
                encoding: p.encodings[i],
                lut: p.luts[i].clone(),
                wavelength_nm: l * 1e9,
            });
            Ok(out)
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
    for path in &paths {
        println!("  -> {}", path.display());
    }
    if args.npz {
        let bundle = write_bundle(&args.output, design, &paths)?;
        println!(
            "  -> {} (every wavelength, with its metadata)",
            bundle.display()
        );
    }
    if let Some(p) = panel {
        println!(
            "  {}: {}x{} px phase images of {} bits, the design's {}x{} px centred (slm_<nm>nm.png and .json)",
            p.slm.name, p.panel.x, p.panel.y, p.encodings[0].bits, slm.x, slm.y
        );
    }
    Ok(Outcome::Success)
}

/// The panel `--slm` names, checked against the design before anything is computed.
#[derive(Debug, Clone)]
struct SlmTarget {
    slm: holodesign::catalogue::Slm,
    panel: holodesign::display::design::Grid,
    /// The method's label, for the sidecar.
    method: String,
    /// One per wavelength.
    encodings: Vec<PanelEncoding>,
    /// The lookup table of each wavelength, with `--slm-lut`.
    luts: Vec<Option<Vec<u16>>>,
}

fn slm_target(args: &HologramArgs, design: &Design) -> anyhow::Result<Option<SlmTarget>> {
    let Some(name) = &args.slm else {
        return Ok(None);
    };
    let catalogue = holodesign::catalogue::builtin();
    let slm = holodesign::catalogue::find(&catalogue, name)
        .ok_or_else(|| {
            let names: Vec<&str> = catalogue.iter().map(|s| s.name.as_str()).collect();
            anyhow::anyhow!(
                "slm: '{name}' is not in the catalogue ({})",
                names.join(", ")
            )
        })?
        .clone();
    if slm.modulation.as_deref().is_some_and(|m| m != "phase") {
        anyhow::bail!(
            "slm: {} modulates {}; --slm writes phase images for a phase panel",
            slm.name,
            slm.modulation.as_deref().unwrap_or_default()
        );
    }
    let pitch_um = design.pitch_m * 1e6;
    if (pitch_um - slm.pitch_um).abs() > 1e-6 * slm.pitch_um {
        anyhow::bail!(
            "slm: the design's pitch is {pitch_um} um, {}'s is {} um: the hologram's pixels are not the panel's",
            slm.name,
            slm.pitch_um
        );
    }
    let (flip_x, flip_y) = match args.slm_flip.as_deref() {
        None => (false, false),
        Some("x") => (true, false),
        Some("y") => (false, true),
        Some("xy") | Some("yx") => (true, true),
        Some(other) => anyhow::bail!("slm-flip: '{other}' is not x, y or xy"),
    };
    let base = PanelEncoding {
        invert: args.slm_invert,
        flip_x,
        flip_y,
        rotate_deg: args.slm_rotate,
        ..PanelEncoding::bits(args.slm_bits)
    };
    base.check()?;
    let n = design.wavelengths_m.len();
    let levels = match &args.slm_2pi_level {
        None => vec![base.two_pi_level; n],
        Some(v) if v.len() == 1 => vec![v[0]; n],
        Some(v) if v.len() == n => v.clone(),
        Some(v) => anyhow::bail!(
            "slm-2pi-level: {} levels for {n} wavelengths (give one for all, or one each)",
            v.len()
        ),
    };
    let encodings = levels
        .into_iter()
        .map(|two_pi_level| {
            let e = PanelEncoding {
                two_pi_level,
                ..base
            };
            e.check().map(|()| e)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let luts = match &args.slm_lut {
        None => vec![None; n],
        Some(files) if files.len() == 1 || files.len() == n => (0..n)
            .map(|i| {
                let file = &files[i.min(files.len() - 1)];
                let text = std::fs::read_to_string(file)
                    .with_context(|| format!("slm-lut: reading {}", file.display()))?;
                let e = encodings[i];
                slm::parse_lut(&text, e.two_pi_level, e.bits)
                    .map(Some)
                    .with_context(|| format!("{}", file.display()))
            })
            .collect::<anyhow::Result<Vec<_>>>()?,
        Some(files) => anyhow::bail!(
            "slm-lut: {} tables for {n} wavelengths (give one for all, or one each)",
            files.len()
        ),
    };
    let panel = slm.check()?;
    // The fit, before any work.
    let px = SlmGrid::of(design).pixels;
    slm::layout(px.x, px.y, panel, &base, &slm.name)?;
    Ok(Some(SlmTarget {
        slm,
        panel,
        method: args.method.one()?.label(),
        encodings,
        luts,
    }))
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
    /// The panel's image of this wavelength, with `--slm`.
    panel: Option<PanelOut>,
    /// The panel's levels of the design's pixels, with `--slm`.
    levels: Vec<u16>,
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
            panel: None,
            levels: Vec::new(),
        })
    }

    /// The next rows, the hologram's (as wide as the file).
    fn strip(&mut self, h: &Hologram) -> anyhow::Result<()> {
        anyhow::ensure!(h.width == self.width, "a strip as wide as the hologram");
        let mut bytes = Vec::with_capacity(h.field.len() * 16);
        npy::append(&h.field, self.kind, &mut bytes);
        self.npy.write(&bytes)?;
        self.amplitude
            .extend(h.field.iter().map(|z| z.norm() as f32));
        // The preview: 256 levels, floor(φ/2π·256), as an 8-bit panel's.
        let preview = PanelEncoding::bits(8);
        self.phase
            .extend(h.field.iter().map(|z| preview.level(z.arg()) as u8));
        if let Some(p) = &self.panel {
            let e = p.encoding;
            self.levels.extend(h.field.iter().map(|z| e.level(z.arg())));
        }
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
        if let Some(p) = &self.panel {
            write_panel(&self.dir, nm, w, h, &self.levels, p)?;
        }
        let path = self.dir.join(format!("hologram_{nm}nm.npy"));
        self.npy.commit()?;
        Ok(path)
    }
}

/// `hologram.npz` in `dir`: the `.npy` files just written (one per wavelength, in the
/// design's order), stored as they are, with the wavelengths and the pitch.
fn write_bundle(dir: &Path, design: &Design, npy_paths: &[PathBuf]) -> anyhow::Result<PathBuf> {
    use holodesign::cgh::npz;
    let holograms = design
        .wavelengths_m
        .iter()
        .zip(npy_paths)
        .map(|(l, path)| {
            let bytes =
                std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
            Ok((holodesign::display::metrics::to_nm(*l), bytes))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let entries = npz::hologram_entries(holograms, (design.pitch_m * 1e15).round() / 1e9);
    let bytes = npz::write(std::io::Cursor::new(Vec::new()), &entries)?.into_inner();
    let path = dir.join("hologram.npz");
    super::output::write_atomic(&path, &bytes)?;
    Ok(path)
}

/// One wavelength's panel: the target, its encoding and lookup table, the wavelength (nm).
struct PanelOut {
    target: SlmTarget,
    encoding: PanelEncoding,
    lut: Option<Vec<u16>>,
    wavelength_nm: f64,
}

/// One wavelength's panel image and its sidecar.
fn write_panel(
    dir: &Path,
    nm: u32,
    width: u32,
    height: u32,
    levels: &[u16],
    p: &PanelOut,
) -> anyhow::Result<()> {
    let (target, encoding) = (&p.target, &p.encoding);
    let written: Vec<u16> = match &p.lut {
        Some(lut) => levels.iter().map(|&l| lut[l as usize]).collect(),
        None => levels.to_vec(),
    };
    let placed = slm::place(
        &written,
        width,
        height,
        target.panel,
        encoding,
        &target.slm.name,
    )?;
    let (pw, ph) = (target.panel.x, target.panel.y);
    let image = format!("slm_{nm}nm.png");
    let png = if encoding.bits == 8 {
        let bytes = placed.levels.iter().map(|&l| l as u8).collect();
        write_png(
            &dir.join(&image),
            image::GrayImage::from_raw(pw, ph, bytes).context("the panel image")?,
        )?;
        "8-bit grey: the level".to_string()
    } else {
        write_png(
            &dir.join(&image),
            image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_raw(pw, ph, placed.levels)
                .context("the panel image")?,
        )?;
        format!("16-bit grey: the level, in the low {} bits", encoding.bits)
    };
    let sidecar = slm::Sidecar {
        panel: target.slm.name.clone(),
        maker: target.slm.maker.clone(),
        model: target.slm.model.clone(),
        image,
        resolution: [pw, ph],
        pitch_um: target.slm.pitch_um,
        wavelength_nm: p.wavelength_nm,
        method: target.method.clone(),
        placed_px: [placed.placed.x, placed.placed.y],
        origin_px: placed.origin,
        encoding: *encoding,
        mapping: format!(
            "level = floor(phase / 2pi * two_pi_level) mod two_pi_level, the phase of the hologram's field (its amplitude discarded), written as -phase when invert{}; the design's pixels flipped, then rotated clockwise, then centred; 0 outside them",
            if p.lut.is_some() {
                ", then as lut[level], the lookup table's value"
            } else {
                ""
            }
        ),
        levels: encoding.two_pi_level,
        png,
        lut: p.lut.clone(),
    };
    let json = serde_json::to_string_pretty(&sidecar)? + "\n";
    super::output::write_atomic(&dir.join(format!("slm_{nm}nm.json")), json.as_bytes())
}
