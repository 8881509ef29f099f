//! The paper's three reconstruction studies as rows (sec. 7.2–7.5): Fig. 14 (a point's spot
//! over depth for two SLMs of one width), Fig. 18 (phase bits against PSNR) and Fig. 10
//! (complex, phase-only, and phase-only with a low-resolution amplitude). Each function takes
//! its configuration and returns serde rows; the caller writes and charts them.
//!
//! **Sizes.** Reconstructing the paper's full SLMs takes minutes, so the SLMs are cropped
//! proportionally as in `tests/reconstruct.rs`: pixels and every distance along z divided by
//! the same factor, which keeps z0/z_min (eq. 22), Δp and eq. 25's z0·λ/w_s unchanged. Depths
//! in the rows are the paper's (uncropped) depths; the crop's are beside them.

pub mod fig11;
pub mod fig15;
pub mod fig17;
pub mod fresnel;
pub mod hogel;
pub mod occlusion;
pub mod precision;

use nalgebra::Point3;
use num_complex::Complex64;
use serde::Serialize;

use crate::cgh::encode::{Encoding, encode};
use crate::cgh::{self, Emitter, Hologram, SlmGrid};
use crate::display::Grid;
use crate::lightfield::HogelRect;
use crate::metrics::{self, CompareOptions, FocalStack, MetricsError};
use crate::reconstruct::{self, Eye, ReconstructError, Setup};

/// The studies' wavelength (green, the paper's 532 nm).
pub const WAVELENGTH_M: f64 = 532e-9;

/// A study that could not run.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A configuration value is out of range; the message names the field.
    #[error("{field}: {reason}")]
    Config {
        /// The configuration field.
        field: &'static str,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A reconstruction failed.
    #[error(transparent)]
    Reconstruct(#[from] ReconstructError),
    /// A metric failed.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
    /// A validation failed.
    #[error(transparent)]
    Validate(#[from] crate::validate::ValidateError),
}

fn config(field: &'static str, reason: impl Into<String>) -> StudyError {
    StudyError::Config {
        field,
        reason: reason.into(),
    }
}

/// A pitch the studies accept: finite and above half their wavelength (eq. 2's limit).
fn check_pitch(pitch_m: f64) -> Result<(), StudyError> {
    if pitch_m.is_finite() && pitch_m > WAVELENGTH_M / 2.0 {
        Ok(())
    } else {
        Err(config(
            "pitch_m",
            format!(
                "is {pitch_m} m; it must be finite and above half the wavelength ({} m)",
                WAVELENGTH_M / 2.0
            ),
        ))
    }
}

/// The SLM's whole area as a hogel rectangle.
fn whole(slm: &SlmGrid) -> HogelRect {
    HogelRect {
        x0: 0,
        y0: 0,
        width: slm.pixels.x,
        height: slm.pixels.y,
    }
}

/// Eq. 3 for the width: w_s / (2·tan(asin(λ/2Δp))), the nearest eye relief from which an
/// eye on the axis sees the SLM's whole width.
fn width_eye_relief_m(slm: &SlmGrid) -> f64 {
    let w = slm.pixels.x as f64 * slm.pitch_m;
    w / (2.0 * (WAVELENGTH_M / (2.0 * slm.pitch_m)).asin().tan())
}

// ---------------------------------------------------------------------------------------------
// Fig. 14

/// Fig. 14's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig14Config {
    /// The crop factor c: 1920×1080 at 8 um becomes (1920/c)×(1080/c), 3840×2160 at 4 um
    /// becomes (3840/c)×(2160/c), and every depth is divided by c.
    pub crop: u32,
    /// Point depths behind the SLM at the paper's scale (m), before the crop.
    pub depths_m: Vec<f64>,
    /// Pupil diameter (m); large enough to pass every ray of the point's aperture.
    pub pupil_diameter_m: f64,
    /// Image oversampling ([`Setup::oversample`]) for points nearer than 1.5 DoF, whose
    /// lobe (about one pitch) needs fine sampling.
    pub oversample_near: usize,
    /// Image oversampling for points beyond 1.5 DoF (cheaper; their lobe is wide).
    pub oversample_far: usize,
}

impl Default for Fig14Config {
    /// ÷16, 12 depths log-spaced from 25 mm to 2 m, a 3.5 mm pupil (it passes the 4 um SLM's
    /// widest aperture, 3.3 mm across at its DoF), oversampling 4 nearer than
    /// 1.5 DoF and 2 beyond.
    fn default() -> Self {
        Fig14Config {
            crop: 16,
            depths_m: log_space(25e-3, 2.0, 12),
            pupil_diameter_m: 3.5e-3,
            oversample_near: 4,
            oversample_far: 2,
        }
    }
}

/// `n` values log-spaced from `lo` to `hi`, both included.
pub fn log_space(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![lo];
    }
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}

/// One point of Fig. 14.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpotRow {
    /// The uncropped SLM, e.g. "1920x1080 8um".
    pub slm: String,
    /// Pixels across the cropped SLM.
    pub crop_pixels_x: u32,
    /// Pixels down the cropped SLM.
    pub crop_pixels_y: u32,
    /// Pixel pitch (um).
    pub pitch_um: f64,
    /// The point's depth at the paper's scale (m).
    pub depth_m: f64,
    /// The point's depth on the cropped SLM (m).
    pub crop_depth_m: f64,
    /// The uncropped SLM's depth of field w_s·Δp/λ (eq. 22, m).
    pub dof_m: f64,
    /// Measured main lobe along x, peak to first null (um).
    pub measured_x_um: f64,
    /// Measured main lobe along y, peak to first null (um).
    pub measured_y_um: f64,
    /// Eqs. 25/26: max(Δp, z0·λ/w_s) (um).
    pub formula_um: f64,
    /// Whether the pupil cut the field (the spot is then the eye's, not the display's).
    pub pupil_clipped: bool,
}

/// Fig. 14: a unit point on the axis (on a pixel centre) at each depth for the 1920×1080, 8 um
/// and the 3840×2160, 4 um SLMs (the same 15.36 mm width), plane wave, 532 nm, the eye at the
/// crop's eq. 3 eye relief focused on the point; the measured main lobe against eqs. 25/26.
pub fn fig14(cfg: &Fig14Config) -> Result<Vec<SpotRow>, StudyError> {
    if cfg.crop == 0 || cfg.crop > 1080 {
        return Err(config("crop", "must be between 1 and 1080"));
    }
    if cfg.depths_m.is_empty() || cfg.depths_m.iter().any(|d| !d.is_finite() || *d <= 0.0) {
        return Err(config("depths_m", "needs finite, positive depths"));
    }
    let c = cfg.crop;
    let slms = [
        ("1920x1080 8um", 1920, 1080, 8e-6),
        ("3840x2160 4um", 3840, 2160, 4e-6),
    ];
    let crop_px = |n: u32| n.div_ceil(c).max(1);
    // One eye relief for both (the coarse SLM's, the farther one), so both are seen alike.
    let coarse = SlmGrid {
        pitch_m: 8e-6,
        pixels: Grid {
            x: crop_px(1920),
            y: crop_px(1080),
        },
        focal_length_m: None,
    };
    let eye_relief_m = width_eye_relief_m(&coarse);
    let mut rows = Vec::new();
    for (name, nx, ny, pitch_m) in slms {
        let slm = SlmGrid {
            pitch_m,
            pixels: Grid {
                x: crop_px(nx),
                y: crop_px(ny),
            },
            focal_length_m: None,
        };
        let w_full = nx as f64 * pitch_m;
        let w_crop = slm.pixels.x as f64 * pitch_m;
        let crop_dof_m = w_crop * pitch_m / WAVELENGTH_M;
        let centre = slm.pixel_center(slm.pixels.x / 2, slm.pixels.y / 2);
        for &depth_m in &cfg.depths_m {
            let z0 = depth_m / c as f64;
            let q = Point3::new(centre.x, centre.y, -z0);
            let h = cgh::direct(
                &[Emitter {
                    position: q,
                    amplitude: 1.0,
                    phase: 0.0,
                }],
                &slm,
                whole(&slm),
                WAVELENGTH_M,
                true,
            );
            let eye = Eye {
                pupil_diameter_m: cfg.pupil_diameter_m,
                pupil_centre_m: (0.0, 0.0),
                focus_depth_m: z0,
            };
            let setup = Setup {
                slm,
                eye_relief_m: Some(eye_relief_m),
                oversample: if z0 < 1.5 * crop_dof_m {
                    cfg.oversample_near
                } else {
                    cfg.oversample_far
                },
            };
            let view = reconstruct::reconstruct(&h, &setup, &eye)?;
            let s = metrics::spot_size(&view.image, view.geometry.pitch_m)?;
            let um = |v: Option<f64>| v.map_or(f64::NAN, |v| v / 1e-6);
            rows.push(SpotRow {
                slm: name.into(),
                crop_pixels_x: slm.pixels.x,
                crop_pixels_y: slm.pixels.y,
                pitch_um: pitch_m / 1e-6,
                depth_m,
                crop_depth_m: z0,
                dof_m: w_full * pitch_m / WAVELENGTH_M,
                measured_x_um: um(s.x.peak_to_null_m),
                measured_y_um: um(s.y.peak_to_null_m),
                formula_um: pitch_m.max(z0 * WAVELENGTH_M / w_crop) / 1e-6,
                pupil_clipped: view.pupil_clipped,
            });
        }
    }
    Ok(rows)
}

// ---------------------------------------------------------------------------------------------
// Figs. 18 and 10: a small scene of points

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
        if !(self.pitch_m.is_finite() && self.pitch_m > WAVELENGTH_M / 2.0) {
            return Err(config(
                "pitch_m",
                "must be finite and above half the wavelength",
            ));
        }
        if self.points_per_side == 0 {
            return Err(config("points_per_side", "must be at least 1"));
        }
        if self.depths_m.is_empty() || self.depths_m.iter().any(|d| !d.is_finite() || *d <= 0.0) {
            return Err(config("depths_m", "needs finite, positive depths"));
        }
        Ok(())
    }

    fn slm(&self) -> SlmGrid {
        SlmGrid {
            pitch_m: self.pitch_m,
            pixels: Grid {
                x: self.pixels,
                y: self.pixels,
            },
            focal_length_m: None,
        }
    }

    /// Grids of unit points with random phases, one per depth, offset from one another by
    /// depth so that they do not hide each other.
    fn emitters(&self) -> Vec<Emitter> {
        let mut state = self.seed;
        let mut next = || {
            // SplitMix64.
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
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

    /// The focal stack of `h` at the scene's depths, seen from the eq. 3 eye relief.
    pub fn focal_stack(&self, h: &Hologram) -> Result<FocalStack, StudyError> {
        let slm = self.slm();
        let setup = Setup::new(slm, Some(width_eye_relief_m(&slm)));
        let eye = Eye {
            pupil_diameter_m: self.pupil_diameter_m,
            pupil_centre_m: (0.0, 0.0),
            focus_depth_m: self.depths_m[0],
        };
        Ok(reconstruct::focal_stack(h, &setup, &eye, &self.depths_m)?)
    }
}

/// PSNR (dB, from the mean MSE) and mean SSIM of `test` against `reference` over the stack,
/// with one least-squares gain.
fn score(test: &FocalStack, reference: &FocalStack) -> Result<(f64, f64), StudyError> {
    let c = metrics::compare_focal_stacks(test, reference, CompareOptions::default())?;
    Ok((c.overall.psnr_db, c.overall.ssim))
}

/// One row of Fig. 18.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BitsRow {
    /// Phase bits per pixel.
    pub bits: u8,
    /// PSNR against the unquantized phase-only hologram's reconstruction (dB).
    pub psnr_vs_phase_only_db: f64,
    /// SSIM against the unquantized phase-only hologram's reconstruction.
    pub ssim_vs_phase_only: f64,
    /// PSNR against the complex hologram's reconstruction (dB).
    pub psnr_vs_complex_db: f64,
    /// SSIM against the complex hologram's reconstruction.
    pub ssim_vs_complex: f64,
}

/// Fig. 18: the scene's hologram encoded with 1 to 8 phase bits, each reconstructed at the
/// scene's depths and scored against the phase-only (unquantized) and the complex hologram's
/// reconstructions.
pub fn fig18(cfg: &SceneConfig) -> Result<Vec<BitsRow>, StudyError> {
    let h = cfg.hologram()?;
    let complex = cfg.focal_stack(&h)?;
    let phase_only = cfg.focal_stack(&encode(&h, Encoding::PhaseOnly))?;
    (1..=8u8)
        .map(|bits| {
            let stack = cfg.focal_stack(&encode(&h, Encoding::Quantized { bits }))?;
            let (psnr_p, ssim_p) = score(&stack, &phase_only)?;
            let (psnr_c, ssim_c) = score(&stack, &complex)?;
            Ok(BitsRow {
                bits,
                psnr_vs_phase_only_db: psnr_p,
                ssim_vs_phase_only: ssim_p,
                psnr_vs_complex_db: psnr_c,
                ssim_vs_complex: ssim_c,
            })
        })
        .collect()
}

/// Phase-only with a low-resolution amplitude: |E| averaged over aligned `block`×`block`
/// boxes (clipped at the edges), multiplied back onto exp(i·arg E). `block` = 1 is the
/// complex field itself.
pub fn low_resolution_amplitude(h: &Hologram, block: u32) -> Hologram {
    let block = block.max(1) as usize;
    let (w, hgt) = (h.width as usize, h.height as usize);
    let mut amplitude = vec![0.0; w * hgt];
    for by in (0..hgt).step_by(block) {
        for bx in (0..w).step_by(block) {
            let (xe, ye) = ((bx + block).min(w), (by + block).min(hgt));
            let mut sum = 0.0;
            for y in by..ye {
                for x in bx..xe {
                    sum += h.field[y * w + x].norm();
                }
            }
            let mean = sum / ((xe - bx) * (ye - by)) as f64;
            for y in by..ye {
                for x in bx..xe {
                    amplitude[y * w + x] = mean;
                }
            }
        }
    }
    let field = h
        .field
        .iter()
        .zip(&amplitude)
        .map(|(z, &a)| Complex64::from_polar(a, z.arg()))
        .collect();
    Hologram { field, ..h.clone() }
}

/// One row of Fig. 10.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EncodingRow {
    /// "complex", "phase-only" or "phase + amplitude NxN".
    pub encoding: String,
    /// The amplitude's block side in pixels (1: full resolution; 0: no amplitude).
    pub amplitude_block_px: u32,
    /// PSNR against the complex hologram's reconstruction (dB; inf when identical).
    pub psnr_db: f64,
    /// SSIM against the complex hologram's reconstruction.
    pub ssim: f64,
}

/// Fig. 10: the scene's complex hologram, its phase-only encoding, and phase-only with the
/// amplitude at 2×2, 4×4 and 8×8 blocks, each reconstructed and scored against the complex.
pub fn fig10(cfg: &SceneConfig) -> Result<Vec<EncodingRow>, StudyError> {
    let h = cfg.hologram()?;
    let complex = cfg.focal_stack(&h)?;
    let mut cases = vec![
        ("complex".to_string(), 1, encode(&h, Encoding::Complex)),
        ("phase-only".to_string(), 0, encode(&h, Encoding::PhaseOnly)),
    ];
    for block in [2, 4, 8] {
        cases.push((
            format!("phase + amplitude {block}x{block}"),
            block,
            low_resolution_amplitude(&h, block),
        ));
    }
    cases
        .into_iter()
        .map(|(encoding, amplitude_block_px, test)| {
            let (psnr_db, ssim) = score(&cfg.focal_stack(&test)?, &complex)?;
            Ok(EncodingRow {
                encoding,
                amplitude_block_px,
                psnr_db,
                ssim,
            })
        })
        .collect()
}
