//! The small scene of points and the design that Figs. 18 and 10 reconstruct, and the score
//! both give an encoding: PSNR and SSIM of its focal stack against a reference's.

use nalgebra::Point3;

use super::{StudyError, WAVELENGTH_M, check_depths, check_pitch, config};
use super::{square_slm, whole, width_eye_relief_m};
use crate::cgh::{self, Emitter, Hologram, SlmGrid, splitmix};
use crate::metrics::{self, CompareOptions, FocalStack};
use crate::reconstruct::{self, Eye, Setup};

/// The small scene and design Figs. 18 and 10 reconstruct.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneConfig {
    /// Pixels per side of the square SLM.
    pub pixels: u32,
    /// Pixel pitch (m).
    pub pitch_m: f64,
    /// Points per side of each depth's grid of points.
    pub points_per_side: u32,
    /// The depths of the point grids behind the SLM, which are also the focus depths (m).
    pub depths_m: Vec<f64>,
    /// Pupil diameter (m).
    pub pupil_diameter_m: f64,
    /// Seed of the points' random phases.
    pub seed: u64,
}

impl Default for SceneConfig {
    /// 256×256 at 8 um (2 mm, DoF 31 mm), 20×20 points at 12, 20 and 28 mm, a 4 mm pupil.
    fn default() -> Self {
        SceneConfig {
            pixels: 256,
            pitch_m: 8e-6,
            points_per_side: 20,
            depths_m: vec![12e-3, 20e-3, 28e-3],
            pupil_diameter_m: 4e-3,
            seed: 1,
        }
    }
}

impl SceneConfig {
    fn check(&self) -> Result<(), StudyError> {
        if self.pixels < 16 {
            return Err(config(
                "pixels",
                format!("is {}; use at least 16", self.pixels),
            ));
        }
        check_pitch(self.pitch_m)?;
        if self.points_per_side == 0 {
            return Err(config("points_per_side", "must be at least 1"));
        }
        check_depths("depths_m", &self.depths_m)
    }

    fn slm(&self) -> SlmGrid {
        square_slm(self.pitch_m, self.pixels)
    }

    /// Grids of unit points with random phases, one per depth, offset from one another by
    /// depth so that they do not hide each other.
    fn emitters(&self) -> Vec<Emitter> {
        let mut state = self.seed;
        let mut next = || {
            let z = splitmix(state);
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        let side = self.pixels as f64 * self.pitch_m * 0.7;
        let n = self.points_per_side;
        let step = side / n as f64;
        let mut out = Vec::new();
        for (k, &depth) in self.depths_m.iter().enumerate() {
            let shift = step * k as f64 / self.depths_m.len() as f64;
            for j in 0..n {
                for i in 0..n {
                    out.push(Emitter {
                        position: Point3::new(
                            -side / 2.0 + (i as f64 + 0.5) * step + shift,
                            -side / 2.0 + (j as f64 + 0.5) * step + shift,
                            -depth,
                        ),
                        amplitude: 1.0,
                        phase: std::f64::consts::TAU * next(),
                    });
                }
            }
        }
        out
    }

    /// The complex hologram of the scene (eq. 19 summed directly, with the cone test).
    pub fn hologram(&self) -> Result<Hologram, StudyError> {
        self.check()?;
        let slm = self.slm();
        Ok(cgh::direct(
            &self.emitters(),
            &slm,
            whole(&slm),
            WAVELENGTH_M,
            true,
        ))
    }

    /// The complex hologram and its focal stack: the reference Figs. 18 and 10 score against.
    pub fn reference(&self) -> Result<(Hologram, FocalStack), StudyError> {
        let h = self.hologram()?;
        let stack = self.focal_stack(&h)?;
        Ok((h, stack))
    }

    /// The focal stack of `h` at the scene's depths, seen from the eq. 3 eye relief.
    pub fn focal_stack(&self, h: &Hologram) -> Result<FocalStack, StudyError> {
        let slm = self.slm();
        let setup = Setup::new(slm, Some(width_eye_relief_m(&slm)));
        let eye = Eye::focused_at(self.depths_m[0]).with_pupil_diameter(self.pupil_diameter_m);
        Ok(reconstruct::focal_stack(h, &setup, &eye, &self.depths_m)?)
    }
}

/// PSNR (dB, from the mean MSE) and mean SSIM of `test` against `reference` over the stack,
/// with one least-squares gain.
pub(super) fn score(test: &FocalStack, reference: &FocalStack) -> Result<(f64, f64), StudyError> {
    let c = metrics::compare_focal_stacks(test, reference, CompareOptions::default())?;
    Ok((c.overall.psnr_db, c.overall.ssim))
}
