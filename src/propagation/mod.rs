//! Scalar diffraction between parallel planes: band-limited angular spectrum propagation
//! (Matsushima and Shimobaba 2009) for short and moderate distances, the single-FFT Fresnel
//! transform for long ones, the sampling rule that picks between them, and the optical
//! elements a reconstruction needs (thin lens, circular pupil, energy).
//!
//! Conventions, shared by every function here:
//! - A complex field is row-major `Vec<Complex64>`: `nx` columns, `ny` rows, sample
//!   `(i, j)` at index `j·nx + i`, square pitch `pitch_m`.
//! - Sample `(i, j)` sits at x = (i − ⌊nx/2⌋)·Δx, y = (j − ⌊ny/2⌋)·Δx ([`Grid::x_m`],
//!   [`Grid::y_m`]): the optical axis goes through sample (⌊nx/2⌋, ⌊ny/2⌋), the centre of an
//!   odd grid and the sample just past the centre of an even one (the FFT's convention).
//! - Time dependence exp(−iωt): a plane wave exp(i(kx·x + ky·y)) travelling toward +z gains
//!   exp(+i·kz·z), kz = sqrt(k² − kx² − ky²). A point source's wave is exp(+ikr)/r. A negative
//!   distance propagates back toward −z.
//! - SI units throughout (metres); nothing here reads or writes files.

mod asm;
pub mod direct;
mod elements;
mod fft2;
mod fresnel;

use std::fmt;

use num_complex::Complex64;

pub use asm::{AngularSpectrum, AsmScratch};
pub use elements::{Pupil, ThinLens, energy};
pub use fresnel::{Fresnel, FresnelScratch};

/// A sampling grid: `nx` columns, `ny` rows, square pitch `pitch_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Samples along x (columns).
    pub nx: usize,
    /// Samples along y (rows).
    pub ny: usize,
    /// Distance between neighbouring samples, along x and y (m).
    pub pitch_m: f64,
}

impl Grid {
    /// The x coordinate of column `i` (m): (i − ⌊nx/2⌋)·Δx.
    pub fn x_m(&self, i: usize) -> f64 {
        (i as f64 - (self.nx / 2) as f64) * self.pitch_m
    }

    /// The y coordinate of row `j` (m): (j − ⌊ny/2⌋)·Δx.
    pub fn y_m(&self, j: usize) -> f64 {
        (j as f64 - (self.ny / 2) as f64) * self.pitch_m
    }

    /// The number of samples, nx·ny.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Whether the grid has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Refuse a grid without samples, a non-positive pitch, or one too large to pad.
    pub fn validate(&self) -> Result<(), PropagationError> {
        if self.nx == 0 || self.ny == 0 {
            return Err(PropagationError::EmptyGrid {
                nx: self.nx,
                ny: self.ny,
            });
        }
        if !(self.pitch_m.is_finite() && self.pitch_m > 0.0) {
            return Err(PropagationError::Pitch(self.pitch_m));
        }
        // Padding doubles both sides: 4·nx·ny samples must be addressable.
        if self
            .nx
            .checked_mul(self.ny)
            .and_then(|n| n.checked_mul(4))
            .is_none()
        {
            return Err(PropagationError::GridTooLarge {
                nx: self.nx,
                ny: self.ny,
            });
        }
        Ok(())
    }

    /// Refuse a field that does not fill this grid.
    pub fn check_field(&self, field: &[Complex64]) -> Result<(), PropagationError> {
        if field.len() != self.len() {
            return Err(PropagationError::FieldLength {
                len: field.len(),
                nx: self.nx,
                ny: self.ny,
            });
        }
        Ok(())
    }
}

/// One propagation: a field on `grid`, light of `wavelength_m`, from its plane to the plane
/// `distance_m` further along +z (negative: back toward −z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propagation {
    /// The sampling of the source plane (and, for the angular spectrum, of the output).
    pub grid: Grid,
    /// Wavelength in the medium (m).
    pub wavelength_m: f64,
    /// Signed distance from the source plane to the output plane (m).
    pub distance_m: f64,
}

impl Propagation {
    /// A propagation of an `nx`×`ny` field as a user gives it (um, nm, mm), each number
    /// checked under the name the user gave it.
    pub fn in_user_units(
        nx: usize,
        ny: usize,
        pitch_um: f64,
        wavelength_nm: f64,
        distance_mm: f64,
    ) -> Result<Propagation, crate::display::InputError> {
        use crate::display::InputError;
        if !(pitch_um.is_finite() && pitch_um > 0.0) {
            return Err(InputError::new(
                "pitch_um",
                format!("{pitch_um} is not a positive pitch; give the sample spacing in um"),
            ));
        }
        if !(wavelength_nm.is_finite() && wavelength_nm > 0.0) {
            return Err(InputError::new(
                "wavelength_nm",
                format!("{wavelength_nm} is not a positive wavelength; give it in nm"),
            ));
        }
        if !distance_mm.is_finite() {
            return Err(InputError::new(
                "distance_mm",
                format!("{distance_mm} is not a finite distance"),
            ));
        }
        Ok(Propagation {
            grid: Grid {
                nx,
                ny,
                pitch_m: pitch_um * 1e-6,
            },
            wavelength_m: wavelength_nm * 1e-9,
            distance_m: distance_mm * 1e-3,
        })
    }

    /// The one check of a propagation's numbers; every constructor here calls it.
    pub fn validate(&self) -> Result<(), PropagationError> {
        self.grid.validate()?;
        if !(self.wavelength_m.is_finite() && self.wavelength_m > 0.0) {
            return Err(PropagationError::Wavelength(self.wavelength_m));
        }
        if !self.distance_m.is_finite() {
            return Err(PropagationError::Distance(self.distance_m));
        }
        Ok(())
    }

    /// The distance N·Δx²/λ (N the longer side) below which the band-limited angular spectrum
    /// is the valid method and beyond which the single-FFT Fresnel transform is
    /// ([`critical_distance_m`]).
    pub fn critical_distance_m(&self) -> f64 {
        critical_distance_m(&self.grid, self.wavelength_m)
    }
}

/// The most memory one angular-spectrum plan, its scratch and its field may take: 8 GiB,
/// checked before anything is allocated.
pub const MAX_BYTES: u64 = 8 << 30;

/// How the padding of the angular spectrum method is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Padding {
    /// Zero-pad to 2nx × 2ny, so that the FFT's circular convolution does not wrap light
    /// leaving one side of the window back in at the other (the default).
    #[default]
    Double,
    /// No padding: the convolution is circular on the nx × ny window.
    None,
}

/// A propagator: how a field is carried from one plane to another.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Propagator {
    /// Band-limited angular spectrum (Matsushima and Shimobaba 2009): output on the input grid.
    AngularSpectrum,
    /// Single-FFT Fresnel transform: output pitch λ|z|/(N·Δx).
    Fresnel,
}

impl Propagator {
    /// The propagator's name in files (`index.json`, the Python package): `angular-spectrum`
    /// or `fresnel`.
    pub fn key(self) -> &'static str {
        match self {
            Propagator::AngularSpectrum => "angular-spectrum",
            Propagator::Fresnel => "fresnel",
        }
    }
}

impl fmt::Display for Propagator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Propagator::AngularSpectrum => "band-limited angular spectrum",
            Propagator::Fresnel => "single-FFT Fresnel",
        })
    }
}

/// The critical distance z_c = N·Δx²/λ with N = max(nx, ny).
///
/// The sampling rule: the band-limited angular spectrum on an N·Δx aperture (zero-padded
/// ×2) is accurate for |z| ≤ z_c; beyond it the band limit 1/(λ·sqrt((2Δf·z)² + 1)) falls
/// below the grid's Nyquist frequency and discards more and more of the spectrum. The
/// single-FFT Fresnel transform samples its quadratic phase exp(iπξ²/(λz)) without aliasing
/// across the aperture (its local frequency N·Δx/(2λ|z|) stays below 1/(2Δx)) exactly when
/// |z| ≥ z_c, where its output pitch λ|z|/(N·Δx) is at least Δx. The longer side is used
/// because the quadratic phase must be sampled along it.
pub fn critical_distance_m(grid: &Grid, wavelength_m: f64) -> f64 {
    grid.nx.max(grid.ny) as f64 * grid.pitch_m * grid.pitch_m / wavelength_m
}

/// The valid method for this propagation by the sampling rule of [`critical_distance_m`]:
/// the angular spectrum for |z| ≤ N·Δx²/λ, the Fresnel transform beyond.
pub fn choose_method(setup: &Propagation) -> Result<Propagator, PropagationError> {
    setup.validate()?;
    Ok(if setup.distance_m.abs() <= setup.critical_distance_m() {
        Propagator::AngularSpectrum
    } else {
        Propagator::Fresnel
    })
}

/// A propagated field, the grid it is sampled on, and the method that computed it.
#[derive(Debug, Clone, PartialEq)]
pub struct Propagated {
    /// The method [`choose_method`] picked.
    pub method: Propagator,
    /// The output grid: the input grid for the angular spectrum, N × N with pitch
    /// λ|z|/(N·Δx) for the Fresnel transform.
    pub grid: Grid,
    /// The output field, row-major on `grid`.
    pub field: Vec<Complex64>,
}

/// Propagate `field` with the method the sampling rule picks ([`choose_method`]); the angular
/// spectrum is zero-padded ×2. Plans are built for this one call: to propagate many fields,
/// build an [`AngularSpectrum`] or a [`Fresnel`] once and reuse it.
pub fn propagate(setup: &Propagation, field: &[Complex64]) -> Result<Propagated, PropagationError> {
    let method = choose_method(setup)?;
    setup.grid.check_field(field)?;
    Ok(match method {
        Propagator::AngularSpectrum => Propagated {
            method,
            grid: setup.grid,
            field: AngularSpectrum::new(setup, Padding::Double)?.propagate(field)?,
        },
        Propagator::Fresnel => {
            let fresnel = Fresnel::new(setup)?;
            Propagated {
                method,
                grid: fresnel.output_grid(),
                field: fresnel.transform(field)?,
            }
        }
    })
}

/// Input that cannot be propagated; the message names the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PropagationError {
    /// A grid with no samples.
    #[error("nx, ny: a {nx}x{ny} grid has no samples; give at least one column and one row")]
    EmptyGrid { nx: usize, ny: usize },
    /// A grid too large to pad.
    #[error("nx, ny: a {nx}x{ny} grid is too large to zero-pad to twice its size")]
    GridTooLarge { nx: usize, ny: usize },
    /// A propagation whose buffers would take more than [`MAX_BYTES`].
    #[error(
        "nx, ny: propagating a {nx}x{ny} field would take {gib:.1} GiB, above the 8 GiB limit; crop or downsample the field (or propagate without padding)"
    )]
    TooMuchMemory { nx: usize, ny: usize, gib: f64 },
    /// A pitch that is zero, negative or not finite.
    #[error("pitch_m: {0} m is not a positive pitch; give the sample spacing in metres")]
    Pitch(f64),
    /// A wavelength that is zero, negative or not finite.
    #[error("wavelength_m: {0} m is not a positive wavelength; give it in metres")]
    Wavelength(f64),
    /// A distance that is not finite.
    #[error("distance_m: {0} is not a finite distance")]
    Distance(f64),
    /// The Fresnel transform at z = 0, where its output pitch λz/(N·Δx) vanishes.
    #[error(
        "distance_m: the single-FFT Fresnel transform needs a non-zero distance (its output pitch is λ|z|/(N·Δx)); use the angular spectrum near the source plane"
    )]
    FresnelAtZero,
    /// A field whose length does not match its grid.
    #[error("field: {len} samples do not fill the {nx}x{ny} grid ({} expected)", nx * ny)]
    FieldLength { len: usize, nx: usize, ny: usize },
    /// An output buffer whose length does not match the output grid.
    #[error("out: {len} samples do not fill the {n}x{n} output grid ({} expected)", n * n)]
    OutputLength { len: usize, n: usize },
    /// A lens with a zero or non-finite focal length.
    #[error(
        "focal_length_m: {0} m is not a usable focal length; give a non-zero finite value (negative for a diverging lens)"
    )]
    FocalLength(f64),
    /// A pupil with a non-positive or non-finite diameter.
    #[error("diameter_m: {0} m is not a positive pupil diameter")]
    PupilDiameter(f64),
    /// A pupil centre that is not finite.
    #[error("centre_x_m, centre_y_m: ({0}, {1}) m is not a finite pupil centre")]
    PupilCentre(f64, f64),
}
