//! The slow, obviously-right twin of the propagators: the Rayleigh–Sommerfeld diffraction
//! integral of the first kind summed directly over every source sample, for every output
//! sample. O((nx·ny)²): for checking on small grids only.

use std::f64::consts::PI;

use num_complex::Complex64;

use super::{Propagation, PropagationError};

/// The first Rayleigh–Sommerfeld solution (Goodman eq. 3-41 with the exact kernel of
/// eq. 3-40) summed as a Riemann sum on the source grid, evaluated on the same grid at
/// distance z ≠ 0:
///
/// U(x, y) = Σ u(ξ, η) · h(x − ξ, y − η) · Δx²,
/// h = (z / (2π r³)) · (1 − ikr) · exp(ikr), r = sqrt((x − ξ)² + (y − η)² + z²),
///
/// the impulse response whose Fourier transform is the angular spectrum's exp(i·kz·z). For a
/// negative z it is the same sum with |z| in r and the complex conjugate kernel's phase
/// (propagation back toward −z), so it mirrors the angular spectrum's sign convention.
pub fn rayleigh_sommerfeld(
    setup: &Propagation,
    field: &[Complex64],
) -> Result<Vec<Complex64>, PropagationError> {
    setup.validate()?;
    let grid = setup.grid;
    grid.check_field(field)?;
    let z = setup.distance_m;
    if z == 0.0 {
        return Ok(field.to_vec());
    }
    let k = 2.0 * PI / setup.wavelength_m;
    let dx2 = grid.pitch_m * grid.pitch_m;
    let (zabs, s) = (z.abs(), z.signum());
    let out = (0..grid.len())
        .map(|o| {
            let (x, y) = (grid.x_m(o % grid.nx), grid.y_m(o / grid.nx));
            field
                .iter()
                .enumerate()
                .filter(|(_, u)| **u != Complex64::default())
                .map(|(q, u)| {
                    let (xi, eta) = (grid.x_m(q % grid.nx), grid.y_m(q / grid.nx));
                    let r = ((x - xi).powi(2) + (y - eta).powi(2) + zabs * zabs).sqrt();
                    let h = Complex64::from_polar(zabs / (2.0 * PI * r.powi(3)), s * k * r)
                        * Complex64::new(1.0, -s * k * r);
                    u * h
                })
                .sum::<Complex64>()
                * dx2
        })
        .collect();
    Ok(out)
}
