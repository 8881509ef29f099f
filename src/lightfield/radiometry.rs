//! What a light-field sample's amplitude is (`shared/VALIDATION.md`, sec. 8).
//!
//! A sample stands for the patch of surface its pixel covers. Seen from its camera at distance
//! r through a pixel of solid angle dΩ, a patch tilted by θ has area dA = r²·dΩ/cos θ, and a
//! Lambertian surface of radiance L sends L·dA·cos θ·Ω into a hogel subtending Ω from it:
//! L·r²·dΩ·Ω. The hologram's spherical wave a·e^{ikr'}/r' sends |a|²·Ω. So |a|² = L·r²·dΩ: the
//! radiance times the projected area the sample covers, and the surface looks equally bright
//! at any depth. On a flat image plane a pixel's solid angle is dΩ₀·cos³α, α its angle off the
//! plane's normal (z), cos α = |Δz|/r, so |a|² = L·dΩ₀·|Δz|³/r; the constant dΩ₀ (one per
//! light field) is dropped, which leaves a in √m.
//!
//! A triangle's colour is its radiance per channel (the ideal image's too); a point source's
//! colour is already its amplitude (its power per solid angle is fixed), so it is kept.
//!
//! Algorithm 1 as printed uses the colour as the amplitude ([`Amplitude::Colour`]): with eq.
//! 19's 1/r a surface then dims as the square of its distance, and a colour's intensity is its
//! square.

use nalgebra::Vector3;

use super::LightField;

/// How a sample's amplitude follows from what the renderer saw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Amplitude {
    /// |a|² = radiance × the projected area the sample covers (the default).
    #[default]
    Radiance,
    /// The colour itself (Algorithm 1 as printed).
    Colour,
}

impl Amplitude {
    /// The names in a method label, `amplitude:NAME`.
    pub const NAMES: [(&'static str, Amplitude); 2] = [
        ("radiance", Amplitude::Radiance),
        ("colour", Amplitude::Colour),
    ];

    /// Its name.
    pub fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, a)| *a == self)
            .map_or("?", |(n, _)| n)
    }
}

impl std::fmt::Display for Amplitude {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Replace `lf`'s colours by its samples' amplitudes under `amplitude`. Samples of a point
/// source (`triangle` at least `points_from`, [`super::render_primitives`]) keep theirs.
pub fn weigh(lf: &mut LightField, amplitude: Amplitude, points_from: u32) {
    if amplitude == Amplitude::Colour {
        return;
    }
    let per = lf.view_px();
    for s in 0..lf.len() {
        if !lf.depth[s].is_finite() || lf.triangle[s] >= points_from {
            continue;
        }
        let k = scale(&(lf.position[s] - lf.views.views[s / per].camera)) as f32;
        for c in lf.colour[s].iter_mut() {
            *c = c.max(0.0).sqrt() * k;
        }
    }
}

/// √(|Δz|³/r) for a sample at `d` from its camera: the amplitude per √radiance.
fn scale(d: &Vector3<f64>) -> f64 {
    let dz = d.z.abs();
    (dz * dz * dz / d.norm()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |a|² = L·|Δz|³/r: L on the axis 1 m away; L·8/√5 at (1, 0, −2) m.
    #[test]
    fn amplitude_squared_is_radiance_times_projected_area() {
        let a2 = |d: Vector3<f64>| scale(&d).powi(2);
        assert!((a2(Vector3::new(0.0, 0.0, -1.0)) - 1.0).abs() < 1e-12);
        assert!((a2(Vector3::new(1.0, 0.0, -2.0)) - 8.0 / 5f64.sqrt()).abs() < 1e-12);
        // Twice as far on the axis: four times the area, so twice the amplitude.
        assert!((scale(&Vector3::new(0.0, 0.0, -2.0)) - 2.0).abs() < 1e-12);
    }
}
