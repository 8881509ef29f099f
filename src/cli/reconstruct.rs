//! `holodesign reconstruct`: what an eye sees focused at a list of depths, one PNG per depth
//! and wavelength and an RGB composite per depth, with `index.json` naming the files and the
//! propagation methods used. The holograms come from `.npy` files (one per wavelength) or are
//! computed from a scene the way `holodesign hologram` computes them.

use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use holodesign::cgh::npy;
use holodesign::cgh::{Hologram, SlmGrid};
use holodesign::display::{Design, Illumination};
use holodesign::pipeline;
use holodesign::reconstruct::{
    self, Eye, ReconstructError, RgbImage, Setup, ToneMap, ViewStack, gray8, rgb_composite,
};
use holodesign::scene::channel_for;
use serde_json::json;

use super::Outcome;
use super::design_args::DesignArgs;
use super::method_args::{MethodArgs, parse_phases};
use super::output::{write_atomic, write_png};
use super::render::load_scene;

/// Arguments of `reconstruct`.
#[derive(Debug, Args)]
pub struct ReconstructArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Holograms to reconstruct: complex .npy files of the SLM's rows × columns (as
    /// `holodesign hologram` writes them), or the SLM sidecars `slm_<nm>nm.json` of
    /// `hologram --slm` (the phase their panel images show), one per design wavelength in the
    /// design's order, comma-separated or repeated; or one `.npz` bundle of them all
    /// (`hologram --npz`). Without it the holograms are computed from --scene.
    #[arg(long, value_name = "FILE.npy|SIDECAR.json|BUNDLE.npz", value_delimiter = ',', conflicts_with_all = ["scene", "fit"])]
    hologram: Vec<PathBuf>,
    /// A built-in scene (points, plane, spring, occluders, bunny) or an OBJ file, turned into
    /// holograms as `holodesign hologram` does.
    #[arg(long, value_name = "NAME|FILE")]
    scene: Option<String>,
    /// Scale and place the scene to fill the design's viewing volume.
    #[arg(long)]
    fit: bool,
    #[command(flatten)]
    method: MethodArgs,
    /// Initial phases: random (seeded by --seed), smooth or zero; a method's own phase:NAME
    /// setting takes precedence.
    #[arg(
        long,
        default_value = "random",
        value_name = "random|smooth|zero",
        conflicts_with = "hologram"
    )]
    phases: String,
    /// Seed of the initial phases.
    #[arg(long, default_value_t = 1, conflicts_with = "hologram")]
    seed: u64,
    /// Focus depths, mm behind the (virtual) SLM, comma-separated; a negative depth focuses
    /// in front of it (but behind the pupil).
    #[arg(long, value_name = "D1,D2,...", value_delimiter = ',', required = true)]
    focus_mm: Vec<f64>,
    /// Pupil diameter, mm.
    #[arg(long, default_value_t = 4.0, value_name = "MM")]
    pupil_mm: f64,
    /// Pupil centre in the pupil plane (the eye box), mm from the axis.
    #[arg(long, value_name = "X,Y", value_delimiter = ',', default_value = "0,0")]
    pupil_at_mm: Vec<f64>,
    /// Image samples per pupil-limited half lobe (1: the Nyquist rate of the intensity).
    #[arg(long, default_value_t = 1, value_name = "N")]
    oversample: usize,
    /// Output folder.
    #[arg(short, long, default_value = "reconstruct", value_name = "DIR")]
    output: PathBuf,
}

/// The command's own numbers, checked and in SI units.
struct Numbers {
    focus_depths_m: Vec<f64>,
    pupil_diameter_m: f64,
    pupil_centre_m: (f64, f64),
    oversample: usize,
}

/// The one place the command's numbers are checked and converted.
fn numbers(args: &ReconstructArgs) -> anyhow::Result<Numbers> {
    if args.focus_mm.is_empty() {
        bail!("focus_mm: give at least one focus depth, mm behind the SLM");
    }
    for (k, d) in args.focus_mm.iter().enumerate() {
        if !d.is_finite() {
            bail!("focus_mm: {d} is not a finite depth");
        }
        if args.focus_mm[..k].contains(d) {
            bail!("focus_mm: {d} is given twice; its images would overwrite each other");
        }
    }
    if !(args.pupil_mm.is_finite() && args.pupil_mm > 0.0) {
        bail!(
            "pupil_mm: {} is not a positive pupil diameter (an eye's is about 4 mm)",
            args.pupil_mm
        );
    }
    let &[x, y] = args.pupil_at_mm.as_slice() else {
        bail!(
            "pupil_at_mm: needs two values X,Y (mm from the axis), got {}",
            args.pupil_at_mm.len()
        );
    };
    if !(x.is_finite() && y.is_finite()) {
        bail!("pupil_at_mm: ({x}, {y}) is not a finite position");
    }
    if args.oversample == 0 {
        bail!("oversample: 0 is not a sampling factor; give 1 or more");
    }
    Ok(Numbers {
        focus_depths_m: args.focus_mm.iter().map(|d| d * 1e-3).collect(),
        pupil_diameter_m: args.pupil_mm * 1e-3,
        pupil_centre_m: (x * 1e-3, y * 1e-3),
        oversample: args.oversample,
    })
}

/// The flags a library error is about, so the message names them too.
fn flags_of(e: &ReconstructError) -> String {
    fn flag(field: &str) -> &str {
        match field {
            "pupil_diameter_m" => "pupil_mm",
            "pupil_centre_m" => "pupil_at_mm",
            "focus_depth_m" => "focus_mm",
            "eye_relief_m" => "eye_relief_mm",
            other => other,
        }
    }
    match e {
        ReconstructError::TooLarge { field, .. } => {
            field.split(", ").map(flag).collect::<Vec<_>>().join(", ")
        }
        ReconstructError::FocusDepth(_) | ReconstructError::FocusBeyondPupil { .. } => {
            flag("focus_depth_m").into()
        }
        ReconstructError::PupilDiameter(_) => flag("pupil_diameter_m").into(),
        ReconstructError::PupilCentre(..) | ReconstructError::PupilOutsideEyeBox { .. } => {
            flag("pupil_centre_m").into()
        }
        ReconstructError::Oversample => "oversample".into(),
        ReconstructError::EyeReliefMissing
        | ReconstructError::EyeRelief(_)
        | ReconstructError::EyeReliefWithSpherical(_) => flag("eye_relief_m").into(),
        ReconstructError::Hologram(_) => "hologram".into(),
        _ => "design".into(),
    }
}

fn nm(wavelength_m: f64) -> u32 {
    (wavelength_m * 1e9).round() as u32
}

/// The holograms of `--hologram`: one per wavelength, each the SLM's size.
fn read_holograms(
    paths: &[PathBuf],
    design: &Design,
    grid: &SlmGrid,
) -> anyhow::Result<Vec<Hologram>> {
    let wavelengths = &design.wavelengths_m;
    if let [path] = paths
        && path.extension().is_some_and(|e| e == "npz")
    {
        return read_bundle(path, design, grid);
    }
    if paths.len() != wavelengths.len() {
        bail!(
            "hologram: {} file(s) for {} wavelength(s) ({} nm); give one per wavelength, in the design's order",
            paths.len(),
            wavelengths.len(),
            wavelengths
                .iter()
                .map(|&l| nm(l).to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let (w, h) = (grid.pixels.x as usize, grid.pixels.y as usize);
    paths
        .iter()
        .zip(wavelengths)
        .map(|(path, &l)| {
            let (field, rows, columns) = if path.extension().is_some_and(|e| e == "json") {
                sidecar_field(path, l, grid)?
            } else {
                let bytes = std::fs::read(path)
                    .with_context(|| format!("hologram: reading {}", path.display()))?;
                npy::read(&bytes).with_context(|| format!("hologram: {}", path.display()))?
            };
            if (rows, columns) != (h, w) {
                bail!(
                    "hologram: {} holds {rows} rows × {columns} columns but the design's SLM is {h} × {w}",
                    path.display()
                );
            }
            Ok(Hologram {
                x0: 0,
                y0: 0,
                width: w as u32,
                height: h as u32,
                wavelength_m: l,
                field,
            })
        })
        .collect()
}

/// The holograms of an `.npz` bundle (`hologram --npz`): each design wavelength's entry, the
/// bundle's pitch checked against the design's.
fn read_bundle(
    path: &std::path::Path,
    design: &Design,
    grid: &SlmGrid,
) -> anyhow::Result<Vec<Hologram>> {
    use holodesign::cgh::npz;
    let file = std::fs::File::open(path)
        .with_context(|| format!("hologram: reading {}", path.display()))?;
    let mut bundle = npz::Bundle::open(std::io::BufReader::new(file))
        .with_context(|| format!("hologram: {}", path.display()))?;
    if let Some(pitch) = bundle
        .vector("pitch_um")
        .with_context(|| format!("hologram: {}", path.display()))?
        && pitch
            .first()
            .is_none_or(|p| (p - grid.pitch_m * 1e6).abs() > 1e-9 * p.abs())
    {
        bail!(
            "hologram: {} is for a {:?} um pitch, but the design's is {} um",
            path.display(),
            pitch,
            holodesign::format::shortest(grid.pitch_m * 1e6)
        );
    }
    let (w, h) = (grid.pixels.x, grid.pixels.y);
    design
        .wavelengths_m
        .iter()
        .map(|&l| {
            let (field, rows, columns) = bundle
                .hologram(l * 1e9)
                .with_context(|| format!("hologram: {}", path.display()))?
                .with_context(|| {
                    format!(
                        "hologram: {} has no {} for the design's {} nm (it holds {})",
                        path.display(),
                        npz::entry_name(l * 1e9),
                        nm(l),
                        bundle.names().join(", ")
                    )
                })?;
            if (rows, columns) != (h as usize, w as usize) {
                bail!(
                    "hologram: {}'s {} nm holds {rows} rows × {columns} columns but the design's SLM is {h} × {w}",
                    path.display(),
                    nm(l)
                );
            }
            Ok(Hologram {
                x0: 0,
                y0: 0,
                width: w,
                height: h,
                wavelength_m: l,
                field,
            })
        })
        .collect()
}

/// The phase field an SLM sidecar's panel image shows, checked against the design: the
/// wavelength it was made for and the pitch.
fn sidecar_field(
    path: &std::path::Path,
    wavelength_m: f64,
    grid: &SlmGrid,
) -> anyhow::Result<(Vec<num_complex::Complex64>, usize, usize)> {
    let (sidecar, field) = super::propagate::read_sidecar(path)?;
    if (sidecar.wavelength_nm - wavelength_m * 1e9).abs() > 1e-6 {
        bail!(
            "hologram: {} is for {} nm, but the design's wavelength in its place is {} nm",
            path.display(),
            sidecar.wavelength_nm,
            nm(wavelength_m)
        );
    }
    if (sidecar.pitch_um - grid.pitch_m * 1e6).abs() > 1e-9 * sidecar.pitch_um {
        bail!(
            "hologram: {} is for a {} um panel, but the design's pitch is {} um",
            path.display(),
            sidecar.pitch_um,
            holodesign::format::shortest(grid.pitch_m * 1e6)
        );
    }
    let (w, h) = sidecar.design_px();
    Ok((field, h as usize, w as usize))
}

/// The holograms of `--scene`, computed as `holodesign hologram` computes them.
fn compute_holograms(
    args: &ReconstructArgs,
    scene_name: &str,
    design: &Design,
) -> anyhow::Result<Vec<Hologram>> {
    let method = args.method.one()?;
    let phases = parse_phases(&args.phases, args.seed)?;
    let scene = load_scene(scene_name, args.fit, design)?;
    Ok(pipeline::holograms(design, &scene, &method, phases, None)?.holograms)
}

/// The display gamma of the PNGs: 8-bit = 255·(I/white)^(1/GAMMA).
const GAMMA: f64 = 2.2;

fn depth_name(depth_mm: f64) -> String {
    format!("{depth_mm}")
}

pub fn run(args: ReconstructArgs) -> anyhow::Result<Outcome> {
    let n = numbers(&args)?;
    let design = args.design.design()?;
    let grid = SlmGrid::of(&design);
    let holograms = match (&args.scene, args.hologram.is_empty()) {
        (None, true) => bail!(
            "hologram, scene: give the holograms (--hologram FILE.npy,...) or a scene to compute them from (--scene NAME)"
        ),
        (Some(_), false) => bail!("hologram, scene: give one of --hologram and --scene, not both"),
        (None, false) if !args.method.methods.is_empty() => bail!(
            "method: the holograms are read from --hologram; --method computes them from --scene"
        ),
        (None, false) => read_holograms(&args.hologram, &design, &grid)?,
        (Some(scene), true) => compute_holograms(&args, scene, &design)?,
    };
    let setup = Setup::of_design(&design, n.oversample);
    let eye_relief_m = setup.eye_relief_m;
    let eye = Eye {
        pupil_diameter_m: n.pupil_diameter_m,
        pupil_centre_m: n.pupil_centre_m,
        focus_depth_m: n.focus_depths_m[0],
    };
    let pupil_plane_m = match setup.illumination() {
        Illumination::Plane => eye_relief_m.unwrap_or_default(),
        Illumination::Spherical { focal_length_m } => focal_length_m,
    };

    // Everything is computed before anything is written, so bad input leaves no files.
    let stacks: Vec<ViewStack> = holograms
        .iter()
        .map(|h| {
            reconstruct::view_stack(h, &setup, &eye, &n.focus_depths_m).map_err(|e| {
                let flags = flags_of(&e);
                anyhow::Error::new(e).context(format!("{flags} (at {} nm)", nm(h.wavelength_m)))
            })
        })
        .collect::<anyhow::Result<_>>()?;
    let mut channels: [Option<&ViewStack>; 3] = [None; 3];
    for s in &stacks {
        let c = channel_for(s.wavelength_m);
        match channels[c] {
            None => channels[c] = Some(s),
            Some(first) => println!(
                "note: {} nm shares the composite's {} channel with {} nm; the composite shows {} nm",
                nm(s.wavelength_m),
                ["red", "green", "blue"][c],
                nm(first.wavelength_m),
                nm(first.wavelength_m)
            ),
        }
    }
    let composites = rgb_composite(channels)?;

    let out = &args.output;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let illumination = match setup.illumination() {
        Illumination::Plane => "plane",
        Illumination::Spherical { .. } => "spherical",
    };
    println!(
        "holodesign reconstruct: {} illumination, pupil {} mm at ({}, {}) mm in the plane {:.3} mm from the SLM",
        illumination,
        args.pupil_mm,
        args.pupil_at_mm[0],
        args.pupil_at_mm[1],
        pupil_plane_m * 1e3
    );
    // Per wavelength, the hologram's power (∑|H|²·Δp²), to tell a blank hologram from a
    // pupil that light does not reach.
    let pitch_m = setup.slm.pitch_m;
    let power: Vec<f64> = holograms
        .iter()
        .map(|h| h.field.iter().map(|v| v.norm_sqr()).sum::<f64>() * pitch_m * pitch_m)
        .collect();
    let (wavelengths, images) = write_wavelengths(out, &stacks, &power, &eye)?;
    let rgb = write_composites(out, &composites, &n.focus_depths_m)?;
    let index = json!({
        "design": design.name,
        "illumination": illumination,
        "pupil_plane_mm": pupil_plane_m * 1e3,
        "pupil_mm": args.pupil_mm,
        "pupil_at_mm": [args.pupil_at_mm[0], args.pupil_at_mm[1]],
        "oversample": n.oversample,
        "tone": format!("8-bit = 255·(I/white)^(1/{GAMMA}); white = the wavelength's maximum over all depths (composites: per channel)"),
        "source": source(&args),
        "wavelengths": wavelengths,
        "images": images,
        "composites": rgb,
    });
    let index_path = out.join("index.json");
    write_atomic(
        &index_path,
        serde_json::to_string_pretty(&index)?.as_bytes(),
    )?;
    println!("  index -> {}", index_path.display());
    Ok(Outcome::Success)
}

fn source(args: &ReconstructArgs) -> serde_json::Value {
    match &args.scene {
        Some(scene) => json!({
            "scene": scene,
            "method": args.method.methods().iter().map(ToString::to_string).collect::<Vec<_>>().join(","),
            "phases": args.phases,
            "seed": args.seed,
        }),
        None => json!({
            "holograms": args
                .hologram
                .iter()
                .map(|p: &PathBuf| p.display().to_string())
                .collect::<Vec<_>>(),
        }),
    }
}

/// Each wavelength's focused images as PNGs in `out`: the index entries of the wavelengths and
/// of the images. `power` is each wavelength's hologram power (∑|H|²·Δp²); `eye` is where
/// the pupil is.
fn write_wavelengths(
    out: &std::path::Path,
    stacks: &[ViewStack],
    power: &[f64],
    eye: &Eye,
) -> anyhow::Result<(Vec<serde_json::Value>, Vec<serde_json::Value>)> {
    let mut images = Vec::new();
    let mut wavelengths = Vec::new();
    for (s, &power) in stacks.iter().zip(power) {
        let white = s.max();
        // The share of the hologram's power that passes the pupil (the propagations conserve
        // power): far below one part in a million, the images show rounding, not light.
        let first = &s.views[0];
        let passed = first.image.data().iter().sum::<f64>() * first.geometry.pitch_m.powi(2);
        let share = if power > 0.0 { passed / power } else { 0.0 };
        wavelengths.push(json!({
            "wavelength_nm": nm(s.wavelength_m),
            "to_pupil": first.to_pupil.key(),
            "pupil_clipped": first.pupil_clipped,
            "white": white,
            "light_share": share,
        }));
        if power == 0.0 {
            println!(
                "note: at {} nm the hologram is all zero (nothing in the scene reached the SLM); its images are black",
                nm(s.wavelength_m)
            );
        } else if share < 1e-6 {
            println!(
                "note: at {} nm only {:.1e} of the hologram's light reaches the pupil at ({}, {}) mm: it sees none of the hologram's diffraction cone (move it toward the axis with --pupil-at-mm); its images show rounding noise, not the scene",
                nm(s.wavelength_m),
                share,
                holodesign::format::shortest(eye.pupil_centre_m.0 * 1e3),
                holodesign::format::shortest(eye.pupil_centre_m.1 * 1e3)
            );
        }
        if first.pupil_clipped {
            println!(
                "note: at {} nm the pupil reaches past the pupil-plane window (one diffraction order) and is clipped to it",
                nm(s.wavelength_m)
            );
        }
        for v in &s.views {
            let depth_mm = v.focus_depth_m * 1e3;
            let file = format!(
                "focus_{}mm_{}nm.png",
                depth_name(depth_mm),
                nm(s.wavelength_m)
            );
            let (w, h) = (v.image.width(), v.image.height());
            let tone = ToneMap {
                white,
                gamma: GAMMA,
            };
            let gray = image::GrayImage::from_raw(w as u32, h as u32, gray8(&v.image, tone))
                .context("a grey image of the right size")?;
            write_png(&out.join(&file), gray)?;
            println!(
                "  {} nm focused at {depth_mm} mm: {} then {}, {w}x{h} px at {:.3} um -> {}",
                nm(s.wavelength_m),
                v.to_pupil,
                v.to_focus,
                v.geometry.pitch_m * 1e6,
                out.join(&file).display()
            );
            images.push(json!({
                "file": file,
                "focus_mm": depth_mm,
                "wavelength_nm": nm(s.wavelength_m),
                "to_pupil": v.to_pupil.key(),
                "to_focus": v.to_focus.key(),
                "pitch_um": v.geometry.pitch_m * 1e6,
                "width_px": w,
                "height_px": h,
                "x0_mm": v.geometry.x0_m * 1e3,
                "y0_mm": v.geometry.y0_m * 1e3,
                "peak": v.image.max(),
            }));
        }
    }
    Ok((wavelengths, images))
}

/// The RGB composites as PNGs in `out`: their index entries.
fn write_composites(
    out: &std::path::Path,
    composites: &[RgbImage],
    depths_m: &[f64],
) -> anyhow::Result<Vec<serde_json::Value>> {
    let mut rgb = Vec::new();
    for (c, d) in composites.iter().zip(depths_m) {
        let depth_mm = d * 1e3;
        let file = format!("focus_{}mm_rgb.png", depth_name(depth_mm));
        let rgb8 = image::RgbImage::from_raw(c.width as u32, c.height as u32, c.rgb8(GAMMA))
            .context("an RGB image of the right size")?;
        write_png(&out.join(&file), rgb8)?;
        rgb.push(json!({
            "file": file,
            "focus_mm": depth_mm,
            "pitch_um": c.geometry.pitch_m * 1e6,
            "width_px": c.width,
            "height_px": c.height,
            "x0_mm": c.geometry.x0_m * 1e3,
            "y0_mm": c.geometry.y0_m * 1e3,
        }));
    }
    Ok(rgb)
}
