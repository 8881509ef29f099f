//! `holodesign propagate IN.npy --distance-mm Z --pitch-um P --wavelength-nm L -o OUT.npy`:
//! band-limited angular spectrum propagation of a complex field stored as `.npy`, written
//! atomically in the input's dtype. `IN` may instead be the sidecar `slm_<nm>nm.json` of
//! `hologram --slm`: the field is then the phase its panel image shows over the design's
//! pixels, at the sidecar's pitch and wavelength.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use holodesign::cgh::npy;
use holodesign::propagation::{self, AngularSpectrum, Padding, Propagation, Propagator};

use super::Outcome;
use super::output::write_atomic;

/// Arguments of `propagate`.
#[derive(Debug, Args)]
pub struct PropagateArgs {
    /// The field: a 2-D complex128 or complex64 .npy, rows along y and columns along x (either
    /// byte order, C or Fortran order; a float64 or float32 array is a phase map, exp(iφ)); or
    /// an SLM sidecar (`slm_<nm>nm.json` of `hologram --slm`), whose panel image is read as
    /// the phase it shows over the design's pixels (written as complex128); or an `.npz`
    /// bundle of `hologram --npz`, its field of --wavelength-nm (or its only one) at its pitch.
    #[arg(value_name = "IN.npy|SIDECAR.json|BUNDLE.npz")]
    input: PathBuf,
    /// Distance to propagate (mm); negative propagates back toward −z.
    #[arg(long, value_name = "Z")]
    distance_mm: f64,
    /// Sample pitch of the field (um), the same along x and y (a sidecar records it).
    #[arg(long, value_name = "P")]
    pitch_um: Option<f64>,
    /// Wavelength (nm) (a sidecar records it).
    #[arg(long, value_name = "L")]
    wavelength_nm: Option<f64>,
    /// Zero padding against wrap-around: `double` pads to twice each side, `none` does not.
    #[arg(long, value_enum, default_value_t = PaddingArg::Double)]
    padding: PaddingArg,
    /// Where to write the propagated field (.npy, the input's dtype).
    #[arg(short = 'o', long = "output", value_name = "OUT.npy")]
    output: PathBuf,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum PaddingArg {
    Double,
    None,
}

/// The header of the `.npy` at `path`, read alone (a header is at most 4 GiB by the format,
/// in practice a few hundred bytes: up to 64 KiB is read).
fn read_header(path: &Path) -> anyhow::Result<npy::Header> {
    use std::io::Read;
    let mut head = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(1 << 16).read_to_end(&mut head))
        .with_context(|| format!("IN.npy {}", path.display()))?;
    npy::header(&head).with_context(|| format!("IN.npy {}", path.display()))
}

fn read_field(path: &Path) -> anyhow::Result<(Vec<num_complex::Complex64>, usize, usize)> {
    let bytes = std::fs::read(path).with_context(|| format!("IN.npy {}", path.display()))?;
    let (values, rows, columns) =
        npy::read(&bytes).with_context(|| format!("IN.npy {}", path.display()))?;
    Ok((values, rows, columns))
}

/// A number a sidecar records and a flag may repeat: the flag, if given, must agree.
fn agreed(flag: &str, given: Option<f64>, recorded: f64, path: &Path) -> anyhow::Result<f64> {
    match given {
        Some(v) if (v - recorded).abs() > 1e-9 * recorded.abs() => bail!(
            "{flag}: {v} differs from the {recorded} that {} records; drop the flag",
            path.display()
        ),
        _ => Ok(recorded),
    }
}

/// The field to propagate, its dtype, and the plan (made before an `.npy`'s data is read, so
/// that a field too large is refused from its header).
struct Input {
    field: Vec<num_complex::Complex64>,
    columns: usize,
    kind: npy::NpyType,
    setup: Propagation,
    plan: AngularSpectrum,
    /// The pitch (um) and wavelength (nm) as given, for the message.
    pitch_um: f64,
    wavelength_nm: f64,
}

fn input(args: &PropagateArgs, padding: Padding) -> anyhow::Result<Input> {
    let path = &args.input;
    let planned = |setup: Propagation| {
        AngularSpectrum::new(&setup, padding).with_context(|| format!("IN {}", path.display()))
    };
    if path.extension().is_some_and(|e| e == "json") {
        let (sidecar, field) = read_sidecar(path)?;
        let (w, h) = sidecar.design_px();
        let pitch_um = agreed("pitch_um", args.pitch_um, sidecar.pitch_um, path)?;
        let wavelength_nm = agreed(
            "wavelength_nm",
            args.wavelength_nm,
            sidecar.wavelength_nm,
            path,
        )?;
        let setup = Propagation::in_user_units(
            w as usize,
            h as usize,
            pitch_um,
            wavelength_nm,
            args.distance_mm,
        )?;
        return Ok(Input {
            field,
            columns: w as usize,
            kind: npy::NpyType::Complex128,
            plan: planned(setup)?,
            setup,
            pitch_um,
            wavelength_nm,
        });
    }
    if path.extension().is_some_and(|e| e == "npz") {
        let (field, rows, columns, kind, pitch_um, wavelength_nm) = from_bundle(args, path)?;
        let setup =
            Propagation::in_user_units(columns, rows, pitch_um, wavelength_nm, args.distance_mm)?;
        return Ok(Input {
            field,
            columns,
            kind,
            plan: planned(setup)?,
            setup,
            pitch_um,
            wavelength_nm,
        });
    }
    let (Some(pitch_um), Some(wavelength_nm)) = (args.pitch_um, args.wavelength_nm) else {
        bail!(
            "{}: an .npy field needs --pitch-um and --wavelength-nm (an SLM sidecar .json records them)",
            if args.pitch_um.is_none() {
                "pitch_um"
            } else {
                "wavelength_nm"
            }
        );
    };
    // The numbers first, then the size from the header, before the data is read.
    Propagation::in_user_units(1, 1, pitch_um, wavelength_nm, args.distance_mm)?;
    let header = read_header(path)?;
    let setup = Propagation::in_user_units(
        header.columns,
        header.rows,
        pitch_um,
        wavelength_nm,
        args.distance_mm,
    )?;
    let plan = planned(setup)?;
    let (field, _, columns) = read_field(path)?;
    Ok(Input {
        field,
        columns,
        kind: header.kind,
        setup,
        plan,
        pitch_um,
        wavelength_nm,
    })
}

/// A field of an `.npz` bundle (`hologram --npz`): the wavelength `--wavelength-nm` names, or
/// its only one; the pitch the bundle records. (values, rows, columns, dtype, pitch, nm).
#[allow(clippy::type_complexity)]
fn from_bundle(
    args: &PropagateArgs,
    path: &Path,
) -> anyhow::Result<(
    Vec<num_complex::Complex64>,
    usize,
    usize,
    npy::NpyType,
    f64,
    f64,
)> {
    use holodesign::cgh::npz;
    let context = || format!("IN {}", path.display());
    let file = std::fs::File::open(path).with_context(context)?;
    let mut bundle = npz::Bundle::open(std::io::BufReader::new(file)).with_context(context)?;
    let recorded = bundle
        .vector("wavelength_nm")
        .with_context(context)?
        .unwrap_or_default();
    let wavelength_nm = match (args.wavelength_nm, recorded.as_slice()) {
        (Some(l), _) => l,
        (None, [l]) => *l,
        (None, many) => bail!(
            "wavelength_nm: {} holds {} wavelengths ({many:?} nm); name one with --wavelength-nm",
            path.display(),
            many.len()
        ),
    };
    let pitch = bundle.vector("pitch_um").with_context(context)?;
    let pitch_um = match (args.pitch_um, pitch.as_deref()) {
        (given, Some([p])) => agreed("pitch_um", given, *p, path)?,
        (Some(p), _) => p,
        (None, _) => bail!(
            "pitch_um: {} records no pitch; give --pitch-um",
            path.display()
        ),
    };
    let name = npz::entry_name(wavelength_nm);
    let bytes = bundle
        .bytes(&name)
        .with_context(context)?
        .with_context(|| {
            format!(
                "wavelength_nm: {} has no {name} (it holds {})",
                path.display(),
                bundle.names().join(", ")
            )
        })?;
    let kind = npy::header(&bytes).with_context(context)?.kind;
    let (field, rows, columns) = npy::read(&bytes).with_context(context)?;
    Ok((field, rows, columns, kind, pitch_um, wavelength_nm))
}

/// An SLM sidecar and the phase field its panel image shows over the design's pixels.
pub fn read_sidecar(
    path: &Path,
) -> anyhow::Result<(holodesign::cgh::slm::Sidecar, Vec<num_complex::Complex64>)> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("sidecar {}", path.display()))?;
    let sidecar: holodesign::cgh::slm::Sidecar =
        serde_json::from_str(&text).with_context(|| {
            format!(
                "sidecar {}: not the sidecar of `hologram --slm`",
                path.display()
            )
        })?;
    let image_path = path.with_file_name(&sidecar.image);
    let image = image::ImageReader::open(&image_path)
        .and_then(|r| r.with_guessed_format())
        .with_context(|| format!("image: {}", image_path.display()))?
        .decode()
        .with_context(|| format!("image: {}", image_path.display()))?;
    let levels: Vec<u16> = match image {
        image::DynamicImage::ImageLuma8(g) => g.into_raw().into_iter().map(u16::from).collect(),
        image::DynamicImage::ImageLuma16(g) => g.into_raw(),
        other => bail!(
            "image: {} is {:?}, not the 8- or 16-bit grey image `hologram --slm` writes",
            image_path.display(),
            other.color()
        ),
    };
    let field = sidecar
        .field(&levels)
        .with_context(|| format!("sidecar {}", path.display()))?;
    Ok((sidecar, field))
}

pub fn run(args: PropagateArgs) -> anyhow::Result<Outcome> {
    let padding = match args.padding {
        PaddingArg::Double => Padding::Double,
        PaddingArg::None => Padding::None,
    };
    let Input {
        mut field,
        columns,
        kind,
        setup,
        plan,
        pitch_um,
        wavelength_nm,
    } = input(&args, padding)?;
    let rows = setup.grid.ny;
    plan.propagate_with_scratch(&mut field, &mut plan.scratch())?;
    if let Some(k) = field
        .iter()
        .position(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        bail!(
            "IN.npy {}: the propagated field overflowed at sample {k} (row {}, column {}); scale the field down",
            args.input.display(),
            k / columns,
            k % columns
        );
    }
    write_atomic(&args.output, &npy::write(&field, rows, columns, kind))?;
    let padding = match padding {
        Padding::Double => "zero-padded x2",
        Padding::None => "no padding",
    };
    let [fx, fy] = plan.band_limit_per_m();
    println!(
        "propagated {} ({columns}x{rows}, pitch {} um) by {} mm at {} nm: {} ({padding}; band limit {:.1}/mm in x, {:.1}/mm in y) -> {}",
        args.input.display(),
        pitch_um,
        args.distance_mm,
        wavelength_nm,
        Propagator::AngularSpectrum,
        fx * 1e-3,
        fy * 1e-3,
        args.output.display()
    );
    if propagation::choose_method(&setup)? == Propagator::Fresnel {
        println!(
            "note: |z| is beyond N·Δx²/λ = {:.3} mm, where the band limit discards part of the spectrum; the sampling rule picks the {} transform there",
            setup.critical_distance_m() * 1e3,
            Propagator::Fresnel
        );
    }
    Ok(Outcome::Success)
}
