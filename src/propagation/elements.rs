//! Optical elements of a reconstruction: a thin lens, a circular pupil, and the energy of a
//! field.

use std::f64::consts::PI;

use num_complex::Complex64;

use super::{Grid, PropagationError};

/// A thin lens of focal length `focal_length_m` on the optical axis (negative: diverging).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThinLens {
    /// Focal length (m); positive for a converging lens.
    pub focal_length_m: f64,
}

impl ThinLens {
    /// The lens's transmittance on `grid` at `wavelength_m`: Goodman's eq. 5-10,
    /// t(x, y) = exp(−iπ(x² + y²)/(λf)), which turns a plane wave into one converging at z = f
    /// in the module's sign convention.
    pub fn transmittance(
        &self,
        grid: &Grid,
        wavelength_m: f64,
    ) -> Result<Vec<Complex64>, PropagationError> {
        let mut t = vec![Complex64::new(1.0, 0.0); grid.len()];
        self.apply(&mut t, grid, wavelength_m)?;
        Ok(t)
    }

    /// Multiply `field` by the lens's transmittance (eq. 5-10).
    pub fn apply(
        &self,
        field: &mut [Complex64],
        grid: &Grid,
        wavelength_m: f64,
    ) -> Result<(), PropagationError> {
        check(grid, wavelength_m, field)?;
        let f = self.focal_length_m;
        if !(f.is_finite() && f != 0.0) {
            return Err(PropagationError::FocalLength(f));
        }
        // Separable: exp(−iπx²/(λf))·exp(−iπy²/(λf)).
        let a = -PI / (wavelength_m * f);
        let tx: Vec<Complex64> = (0..grid.nx)
            .map(|i| Complex64::from_polar(1.0, a * grid.x_m(i).powi(2)))
            .collect();
        for (j, row) in field.chunks_exact_mut(grid.nx).enumerate() {
            let ty = Complex64::from_polar(1.0, a * grid.y_m(j).powi(2));
            for (v, t) in row.iter_mut().zip(&tx) {
                *v *= t * ty;
            }
        }
        Ok(())
    }
}

/// A circular aperture (a pupil): transmits 1 inside the circle of `diameter_m` centred at
/// (`centre_x_m`, `centre_y_m`), 0 outside. A sample on the rim is inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pupil {
    /// Diameter (m).
    pub diameter_m: f64,
    /// Centre, x (m), in the grid's coordinates ([`Grid::x_m`]).
    pub centre_x_m: f64,
    /// Centre, y (m).
    pub centre_y_m: f64,
}

impl Pupil {
    /// A pupil of `diameter_m` centred on the optical axis.
    pub fn on_axis(diameter_m: f64) -> Self {
        Pupil {
            diameter_m,
            centre_x_m: 0.0,
            centre_y_m: 0.0,
        }
    }

    fn validate(&self) -> Result<(), PropagationError> {
        if !(self.diameter_m.is_finite() && self.diameter_m > 0.0) {
            return Err(PropagationError::PupilDiameter(self.diameter_m));
        }
        if !(self.centre_x_m.is_finite() && self.centre_y_m.is_finite()) {
            return Err(PropagationError::PupilCentre(
                self.centre_x_m,
                self.centre_y_m,
            ));
        }
        Ok(())
    }

    /// Whether the sample at (x, y) is inside the pupil.
    pub fn contains(&self, x_m: f64, y_m: f64) -> bool {
        let r = self.diameter_m / 2.0;
        (x_m - self.centre_x_m).powi(2) + (y_m - self.centre_y_m).powi(2) <= r * r
    }

    /// The pupil's transmittance on `grid`, 1 or 0 per sample, row-major.
    pub fn mask(&self, grid: &Grid) -> Result<Vec<f64>, PropagationError> {
        grid.validate()?;
        self.validate()?;
        Ok((0..grid.ny)
            .flat_map(|j| (0..grid.nx).map(move |i| (i, j)))
            .map(|(i, j)| f64::from(u8::from(self.contains(grid.x_m(i), grid.y_m(j)))))
            .collect())
    }

    /// Zero `field` outside the pupil.
    pub fn apply(&self, field: &mut [Complex64], grid: &Grid) -> Result<(), PropagationError> {
        grid.validate()?;
        grid.check_field(field)?;
        self.validate()?;
        for (j, row) in field.chunks_exact_mut(grid.nx).enumerate() {
            let y = grid.y_m(j);
            for (i, v) in row.iter_mut().enumerate() {
                if !self.contains(grid.x_m(i), y) {
                    *v = Complex64::default();
                }
            }
        }
        Ok(())
    }
}

/// The energy of a field sampled at `pitch_m`: Σ|u|²·Δx² (the integral of the intensity).
pub fn energy(field: &[Complex64], pitch_m: f64) -> f64 {
    field.iter().map(|v| v.norm_sqr()).sum::<f64>() * pitch_m * pitch_m
}

fn check(grid: &Grid, wavelength_m: f64, field: &[Complex64]) -> Result<(), PropagationError> {
    grid.validate()?;
    grid.check_field(field)?;
    if !(wavelength_m.is_finite() && wavelength_m > 0.0) {
        return Err(PropagationError::Wavelength(wavelength_m));
    }
    Ok(())
}
