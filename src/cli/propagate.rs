//! `holodesign propagate IN.npy --distance-mm Z --pitch-um P --wavelength-nm L -o OUT.npy`:
//! band-limited angular spectrum propagation of a complex field stored as `.npy`, written
//! atomically in the input's dtype.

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
    /// The field: a 2-D complex128 or complex64 .npy, rows along y and columns along x.
    #[arg(value_name = "IN.npy")]
    input: PathBuf,
    /// Distance to propagate (mm); negative propagates back toward −z.
    #[arg(long, value_name = "Z")]
    distance_mm: f64,
    /// Sample pitch of the field (um), the same along x and y.
    #[arg(long, value_name = "P")]
    pitch_um: f64,
    /// Wavelength (nm).
    #[arg(long, value_name = "L")]
    wavelength_nm: f64,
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

pub fn run(args: PropagateArgs) -> anyhow::Result<Outcome> {
    // The numbers first, then the size from the header, before the data is read.
    Propagation::in_user_units(1, 1, args.pitch_um, args.wavelength_nm, args.distance_mm)?;
    let header = read_header(&args.input)?;
    let kind = header.kind;
    let setup = Propagation::in_user_units(
        header.columns,
        header.rows,
        args.pitch_um,
        args.wavelength_nm,
        args.distance_mm,
    )?;
    let padding = match args.padding {
        PaddingArg::Double => Padding::Double,
        PaddingArg::None => Padding::None,
    };
    let plan = AngularSpectrum::new(&setup, padding)
        .with_context(|| format!("IN.npy {}", args.input.display()))?;
    let (mut field, rows, columns) = read_field(&args.input)?;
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
        args.pitch_um,
        args.distance_mm,
        args.wavelength_nm,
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
