//! Reconstruction: the intensity image an eye sees when it looks at a hologram through its
//! pupil and focuses at a depth, and focal stacks of such images (the simulations behind the
//! paper's Figs. 10, 14, 15, 17 and 18; the resolution analysis of secs. 7.4–7.5 and
//! appendix A is what they are checked against in `tests/it/reconstruct.rs`).
//!
//! **Frame.** The SLM lies in z = 0, the scene behind it (z < 0), the eye on +z, as in
//! [`crate::cgh`]. A focus depth `focus_depth_m` = z_f is measured from the (virtual) SLM
//! *behind* it: the focus plane is z = −z_f, where a scene point at depth z_f lies. A
//! negative z_f focuses in front of the SLM, and it must stay behind the pupil. Under a
//! converging wave the depths are those of the magnified scene the eye sees, where
//! [`crate::cgh::direct`] places its emitters. Images are intensities |E|² in the focus plane,
//! in object space: pixel (i, j) of a [`View`] is at x = x0 + i·pitch, y = y0 − j·pitch
//! ([`ImageGeometry`]; row 0 at the top, like the hologram's rows), in metres in the world
//! frame, so a point at (x, y, −z_f) images at its own (x, y). The pupil centre is a lateral
//! position in the pupil plane, measured from the optical axis.
//!
//! **Plane illumination** (the object wave is the hologram, O = H):
//! 1. SLM → pupil plane at the eye relief d_e, by the band-limited angular spectrum
//!    (Matsushima and Shimobaba 2009, zero-padded ×2) on a window of pitch Δp that holds the
//!    SLM and the pupil; the pupil-plane pitch is Δu = Δp. This step is exact at any eye
//!    relief, also beyond the critical distance N·Δp²/λ where
//!    [`crate::propagation::choose_method`] would pick the Fresnel transform: the band limit
//!    1/(λ·sqrt((2Δf·d)² + 1)) keeps every plane wave whose lateral displacement over d,
//!    d·tan α, is at most the window's width, and light from the SLM to a pupil inside the
//!    same window is never displaced more; what it drops leaves the window and never reaches
//!    the pupil. (The single-FFT Fresnel transform would instead fold the zeroth order's
//!    footprint w_s + λd_e/Δp into one period λd_e/Δp, putting ghost orders in the pupil.)
//! 2. The circular pupil is applied and the field cropped to the pupil's bounding box (N_p
//!    samples across).
//! 3. Pupil → focus plane, a distance d_e + z_f back toward the SLM, by the method the
//!    sampling rule of [`crate::propagation::choose_method`] picks for the cropped pupil field
//!    (here the output window matters: it must hold the image; and the field's support decides
//!    whether the Fresnel transform's quadratic phase is sampled): the angular spectrum on the pupil box padded ×2
//!    (which holds the whole image there, since the rule guarantees λz/Δu ≤ N_p·Δu), then
//!    upsampled by `oversample` with band-limited (DFT) interpolation, pitch Δu/oversample;
//!    or the single-FFT Fresnel transform of the pupil box zero-padded to
//!    M = 2·oversample·N_p, pitch λ(d_e + z_f)/(M·Δu), which samples the pupil-limited
//!    intensity at its Nyquist rate for `oversample` = 1.
//!
//! **Spherical illumination** (a wave converging to F = (0, 0, d_F); the object wave is
//! O = H·R with R the converging wave): O is not band-limited on the SLM grid (R's local
//! frequency reaches w_s/(2λd_F)), so it is never propagated as such. In the Fresnel
//! approximation R = exp(−iπ(x² + y²)/(λd_F)) (up to a constant) cancels the quadratic phase
//! of the Fresnel integral to the focal plane z = d_F exactly, so the field there is the
//! scaled Fourier transform of H (Goodman's eq. 5-19):
//!
//! U(u) = exp(ikd_F)/(iλd_F) · exp(iπ|u|²/(λd_F)) · Σ H(ξ)·exp(−i2π u·ξ/(λd_F))·Δp²,
//!
//! computed as R_paraxial·H through [`crate::propagation::Fresnel`] (its source-side phase
//! and R_paraxial cancel to rounding error). Pupil-plane sampling Δu = λ·d_F/(N·Δp); one
//! period, N·Δu = λ·d_F/Δp, is the eye box (eq. 9 in its paraxial form) and holds one
//! diffraction order: the pupil centre must lie inside it and the pupil is clipped to it, as
//! the aperture stop at the eye box of the paper's Fig. 8 clips the others. H is zero-padded
//! to N ≥ max(P_x, P_y, 2·max|u|/Δp) so that the pupil field's own curvature
//! exp(iπ|u|²/(λd_F)) is sampled without aliasing at every pupil point u. Then steps 2 and 3
//! as above, over the distance d_F + z_f: for z_f ≥ 0 the rule always picks the single-FFT
//! Fresnel transform there (its critical distance is at most d_F), output pitch
//! λ(d_F + z_f)/(M·Δu) = Δp·(d_F + z_f)·N/(M·d_F), window Δp·N·(d_F + z_f)/d_F (the SLM seen
//! from F, magnified to the focus plane).
//!
//! **Approximations.** Scalar diffraction, monochromatic. The sampled hologram stands for its
//! band-limited field: the pixels' aperture (and with it the envelope of the higher orders)
//! is not modelled. The angular spectrum steps are exact (non-paraxial) for light that stays
//! in their window. The Fresnel steps are paraxial: they drop the quartic term of the path
//! length, a phase error of about k·z·α⁴/8 for light at angle α over a distance z. The
//! converging-wave route adds the linearisation of the focal-plane transform: the exact path
//! difference to pupil point u from SLM point ξ, relative to the ray to F, is
//! −u·ξ/d_F·(1 − |ξ|²/(2d_F²)) + …, so an SLM point at |ξ| from the axis appears displaced by
//! about |ξ|³/(2d_F³) rad (a distortion growing with the cube of the field angle: 4·10⁻⁴ rad,
//! about 9 pixels, at the edge of the prototype's 43 mm virtual SLM with d_F = 225 mm) and
//! picks up field-dependent astigmatism of about k·(|u|·|ξ|)²/(2d_F³) across the pupil. The
//! single-FFT Fresnel output is periodic with its window; scene light that only the pupil's
//! edge sees from outside that window (a point outside the frustum from the pupil centre
//! through the SLM, or its defocus blur) wraps to the opposite edge.
//!
//! The core does no I/O: the functions take values and return images; PNG encoding and files
//! belong to the command line (`holodesign reconstruct`).

use std::f64::consts::PI;

use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::FftPlanner;

use crate::cgh::{Hologram, SlmGrid};
use crate::display::{Illumination, optics};
use crate::metrics::{FocalSlice, FocalStack, Image, MetricsError};
use crate::propagation::{
    self, AngularSpectrum, Fresnel, Grid, Padding, Propagation, PropagationError, Propagator, Pupil,
};

/// The eye's pupil diameter used when none is given: 4 mm (a photopic pupil).
pub const DEFAULT_PUPIL_DIAMETER_M: f64 = 4e-3;

/// The farthest focus depth: 1000 km, optical infinity for any eye.
pub const MAX_FOCUS_DEPTH_M: f64 = 1e6;

/// The largest image side (pixels) a reconstruction will allocate.
pub const MAX_IMAGE_PX: usize = 8192;

/// The eye: a circular pupil in the pupil plane and the depth it focuses at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eye {
    /// Pupil diameter (m); [`DEFAULT_PUPIL_DIAMETER_M`] by default.
    pub pupil_diameter_m: f64,
    /// Pupil centre (x, y) in the pupil plane, from the optical axis (m): where in the eye box
    /// the eye is.
    pub pupil_centre_m: (f64, f64),
    /// Depth z_f of the focus plane behind the SLM (m): the plane z = −z_f is imaged.
    pub focus_depth_m: f64,
}

impl Eye {
    /// An eye with the default 4 mm pupil on the axis, focused at `focus_depth_m`.
    pub fn focused_at(focus_depth_m: f64) -> Eye {
        Eye {
            pupil_diameter_m: DEFAULT_PUPIL_DIAMETER_M,
            pupil_centre_m: (0.0, 0.0),
            focus_depth_m,
        }
    }

    /// The same eye with a pupil `pupil_diameter_m` across.
    pub fn with_pupil_diameter(self, pupil_diameter_m: f64) -> Eye {
        Eye {
            pupil_diameter_m,
            ..self
        }
    }

    /// The same pupil, focused at `focus_depth_m`.
    pub fn refocused(self, focus_depth_m: f64) -> Eye {
        Eye {
            focus_depth_m,
            ..self
        }
    }
}

/// Where the hologram is shown and how its images are sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    /// The (effective) SLM; its `focal_length_m` picks the illumination: `None` a plane wave,
    /// `Some(d_F)` a wave converging to F = (0, 0, d_F).
    pub slm: SlmGrid,
    /// Plane illumination: the eye relief d_e, from the SLM to the pupil plane (m; 0 puts the
    /// pupil on the SLM). Must be `None` under a converging wave, whose pupil plane is the
    /// focal plane z = d_F.
    pub eye_relief_m: Option<f64>,
    /// Image samples per pupil-plane sample and per pupil-limited half lobe (≥ 1). With 1 the
    /// Fresnel-route image samples the pupil-limited intensity at its Nyquist rate
    /// (pitch λz/(2·N_p·Δu)); raise it to measure spot sizes.
    pub oversample: usize,
}

impl Setup {
    /// Where `design` shows its holograms: its effective SLM, and under a plane wave its eye
    /// relief (the design's, or the shortest at which its eye box forms at every wavelength).
    pub fn of_design(design: &crate::display::Design, oversample: usize) -> Setup {
        let slm = SlmGrid::of(design);
        let eye_relief_m = match slm.focal_length_m {
            None => Some(
                design
                    .eye_relief_m
                    .unwrap_or_else(|| min_eye_relief_m(&slm, &design.wavelengths_m)),
            ),
            Some(_) => None,
        };
        Setup {
            slm,
            eye_relief_m,
            oversample,
        }
    }

    /// A setup with `oversample` = 1.
    pub fn new(slm: SlmGrid, eye_relief_m: Option<f64>) -> Setup {
        Setup {
            slm,
            eye_relief_m,
            oversample: 1,
        }
    }

    /// The illumination the SLM grid describes.
    pub fn illumination(&self) -> Illumination {
        match self.slm.focal_length_m {
            None => Illumination::Plane,
            Some(focal_length_m) => Illumination::Spherical { focal_length_m },
        }
    }
}

/// Eq. 3 for the SLM's diagonal at the shortest of `wavelengths_m` (whose cones are
/// narrowest): the nearest eye relief from which an eye on the axis sees the whole SLM under
/// a plane wave, at every wavelength. Its width-only form is the paper's 231 mm for the
/// 1920×1080, 8 um SLM at 532 nm; the diagonal gives 265 mm.
pub fn min_eye_relief_m(slm: &SlmGrid, wavelengths_m: &[f64]) -> f64 {
    let (w, h) = (
        slm.pixels.x as f64 * slm.pitch_m,
        slm.pixels.y as f64 * slm.pitch_m,
    );
    wavelengths_m
        .iter()
        .map(|&l| optics::cone_crossing_distance(w.hypot(h), l, slm.pitch_m))
        .fold(0.0, f64::max)
}

/// Where and how finely an image is sampled, in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageGeometry {
    /// Distance between neighbouring pixels, along x and y (m).
    pub pitch_m: f64,
    /// x of pixel column 0 (m).
    pub x0_m: f64,
    /// y of pixel row 0, the top row (m).
    pub y0_m: f64,
}

impl ImageGeometry {
    /// x of column `i` (m): x0 + i·pitch.
    pub fn x_m(&self, i: f64) -> f64 {
        self.x0_m + i * self.pitch_m
    }

    /// y of row `j` (m): y0 − j·pitch (rows run downward).
    pub fn y_m(&self, j: f64) -> f64 {
        self.y0_m - j * self.pitch_m
    }

    /// The (column, row) of the world position (x, y), in fractional pixels.
    pub fn pixel_of(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        (
            (x_m - self.x0_m) / self.pitch_m,
            (self.y0_m - y_m) / self.pitch_m,
        )
    }
}

/// One reconstructed image: what the eye sees focused at one depth, at one wavelength.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// The focus depth z_f (m), behind the SLM.
    pub focus_depth_m: f64,
    /// The wavelength (m).
    pub wavelength_m: f64,
    /// Intensity |E|² in the focus plane, row 0 at the top.
    pub image: Image,
    /// Where the image's pixels are.
    pub geometry: ImageGeometry,
    /// The method that carried the field from the SLM to the pupil plane.
    pub to_pupil: Propagator,
    /// The method that carried it from the pupil to the focus plane.
    pub to_focus: Propagator,
    /// Whether the pupil reached past the pupil-plane window and was clipped to it.
    pub pupil_clipped: bool,
}

/// The views of one hologram at a list of focus depths.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewStack {
    /// The wavelength (m).
    pub wavelength_m: f64,
    /// The views, in the order of the depths given.
    pub views: Vec<View>,
}

impl ViewStack {
    /// The images as a [`FocalStack`] for [`crate::metrics::compare_focal_stacks`].
    pub fn focal_stack(&self) -> Result<FocalStack, MetricsError> {
        FocalStack::new(
            self.views
                .iter()
                .map(|v| FocalSlice {
                    focus_depth_m: v.focus_depth_m,
                    image: v.image.clone(),
                })
                .collect(),
        )
    }

    /// The brightest pixel over all views.
    pub fn max(&self) -> f64 {
        self.views.iter().map(|v| v.image.max()).fold(0.0, f64::max)
    }
}

/// Input a reconstruction cannot use; the message names the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReconstructError {
    /// A pupil that is not a positive size.
    #[error("pupil_diameter_m: {0} m is not a positive pupil diameter (an eye's is about 4 mm)")]
    PupilDiameter(f64),
    /// A pupil centre that is not finite.
    #[error("pupil_centre_m: ({0}, {1}) m is not a finite position")]
    PupilCentre(f64, f64),
    /// A pupil centre outside the one diffraction order the focal plane holds.
    #[error(
        "pupil_centre_m: ({:.3}, {:.3}) mm is outside the eye box: under a converging wave the focal plane holds one diffraction order, λ·d_F/Δp = {:.3} mm across; keep the centre within ±{:.3} mm",
        x * 1e3, y * 1e3, eye_box_m * 1e3, eye_box_m * 0.5e3
    )]
    PupilOutsideEyeBox { x: f64, y: f64, eye_box_m: f64 },
    /// A focus depth that is not finite, or beyond [`MAX_FOCUS_DEPTH_M`].
    #[error("focus_depth_m: {0:e} m is not a finite depth within 1000 km")]
    FocusDepth(f64),
    /// A focus plane at or beyond the pupil.
    #[error(
        "focus_depth_m: {:.3} mm puts the focus plane at or in front of the pupil, which is {:.3} mm in front of the SLM; focus behind the pupil (depths are measured behind the SLM)",
        depth_m * 1e3, pupil_m * 1e3
    )]
    FocusBeyondPupil { depth_m: f64, pupil_m: f64 },
    /// No eye relief under a plane wave.
    #[error(
        "eye_relief_m: a plane-wave reconstruction needs the distance from the SLM to the pupil"
    )]
    EyeReliefMissing,
    /// An eye relief that is negative or not finite.
    #[error("eye_relief_m: {0} m is not a distance from the SLM (finite, at least 0)")]
    EyeRelief(f64),
    /// An eye relief given with a converging wave.
    #[error(
        "eye_relief_m: under a converging wave the pupil sits at the focus d_F = {0} m; leave the eye relief unset"
    )]
    EyeReliefWithSpherical(f64),
    /// An SLM with a non-positive pitch, no pixels or a bad focal length.
    #[error("slm: {0}")]
    Slm(String),
    /// A wavelength that is not positive.
    #[error("wavelength_m: {0} m is not a positive wavelength")]
    Wavelength(f64),
    /// A hologram that does not fit its SLM or its own rectangle.
    #[error("hologram: {0}")]
    Hologram(String),
    /// Oversampling of zero.
    #[error("oversample: 0 is not a sampling factor; give 1 or more")]
    Oversample,
    /// A grid or image that would be too large.
    #[error(
        "{field}: the {what} would be {n:.0} px across, above the {MAX_IMAGE_PX} px limit; use a smaller pupil, pupil offset or oversampling"
    )]
    TooLarge {
        field: &'static str,
        what: &'static str,
        n: f64,
    },
    /// Views whose depths or wavelengths do not line up for a composite.
    #[error("channels: {0}")]
    Channels(String),
    /// The propagation refused its input.
    #[error(transparent)]
    Propagation(#[from] PropagationError),
    /// An image could not be built.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
}

/// A sampled field in the propagation module's convention (row index increasing with y), and
/// where in the world its grid's axis sample (⌊nx/2⌋, ⌊ny/2⌋) is.
#[derive(Debug, Clone)]
struct Plane {
    grid: Grid,
    origin: (f64, f64),
    field: Vec<Complex64>,
}

impl Plane {
    fn x(&self, i: isize) -> f64 {
        self.origin.0 + (i - (self.grid.nx / 2) as isize) as f64 * self.grid.pitch_m
    }

    fn y(&self, j: isize) -> f64 {
        self.origin.1 + (j - (self.grid.ny / 2) as isize) as f64 * self.grid.pitch_m
    }

    /// The nearest sample index to world position `v` along an axis of `n` samples whose
    /// axis sample is at `origin`.
    fn index_of(v: f64, origin: f64, n: usize, pitch: f64) -> isize {
        ((v - origin) / pitch).round() as isize + (n / 2) as isize
    }

    /// A new nx × ny grid, same pitch, whose axis sample is this plane's sample `centre`
    /// (which may lie outside it): the overlap copied, zero elsewhere.
    fn window(&self, centre: (isize, isize), nx: usize, ny: usize) -> Plane {
        let (ox, oy) = (centre.0 - (nx / 2) as isize, centre.1 - (ny / 2) as isize);
        let mut field = vec![Complex64::default(); nx * ny];
        let (sx, sy) = (self.grid.nx as isize, self.grid.ny as isize);
        let a0 = (-ox).clamp(0, nx as isize);
        let a1 = (sx - ox).clamp(0, nx as isize);
        if a0 < a1 {
            for (b, row) in field.chunks_exact_mut(nx).enumerate() {
                let j = b as isize + oy;
                if j < 0 || j >= sy {
                    continue;
                }
                let src = &self.field[j as usize * self.grid.nx..][..self.grid.nx];
                let (i0, i1) = ((a0 + ox) as usize, (a1 + ox) as usize);
                row[a0 as usize..a1 as usize].copy_from_slice(&src[i0..i1]);
            }
        }
        Plane {
            grid: Grid {
                nx,
                ny,
                pitch_m: self.grid.pitch_m,
            },
            origin: (self.x(centre.0), self.y(centre.1)),
            field,
        }
    }
}

/// Step 2 for one eye: the pupil's bounding box cut from the pupil plane, the pupil applied,
/// and whether the pupil reached past the plane's window.
fn pupil_support(
    pupil_plane: &Plane,
    eye: &Eye,
    oversample: usize,
) -> Result<(Plane, bool), ReconstructError> {
    let radius = eye.pupil_diameter_m / 2.0;
    let (cx, cy) = eye.pupil_centre_m;
    let du = pupil_plane.grid.pitch_m;
    let np = fft_side(
        "pupil_diameter_m",
        "pupil box",
        2.0 * (radius / du).ceil() + 4.0,
    )?;
    too_large_px(
        "oversample",
        "image",
        np.saturating_mul(2).saturating_mul(oversample),
    )?;
    let centre = (
        Plane::index_of(cx, pupil_plane.origin.0, pupil_plane.grid.nx, du),
        Plane::index_of(cy, pupil_plane.origin.1, pupil_plane.grid.ny, du),
    );
    let (gx, gy) = (pupil_plane.grid.nx as isize, pupil_plane.grid.ny as isize);
    let half = du / 2.0;
    let clipped = cx - radius < pupil_plane.x(0) - half
        || cx + radius > pupil_plane.x(gx - 1) + half
        || cy - radius < pupil_plane.y(0) - half
        || cy + radius > pupil_plane.y(gy - 1) + half;
    let mut support = pupil_plane.window(centre, np, np);
    Pupil {
        diameter_m: eye.pupil_diameter_m,
        centre_x_m: cx - support.origin.0,
        centre_y_m: cy - support.origin.1,
    }
    .apply(&mut support.field, &support.grid)?;
    Ok((support, clipped))
}

/// The smallest even n' ≥ n whose only prime factors are 2, 3 and 5 (fast FFT sizes),
/// found among the products 2^a·3^b·5^c without counting up (the loops run at most
/// 64·41·28 times, and no product overflows: each stops before passing `usize::MAX / 5`).
/// `None` when no such size fits in a `usize`.
fn fft_size(n: usize) -> Option<usize> {
    let n = n.max(2);
    let mut best: Option<usize> = None;
    let mut p5 = 1usize;
    loop {
        let mut p35 = p5;
        // The smallest 2^a·p35 ≥ n with a ≥ 1.
        while let Some(mut m) = p35.checked_mul(2) {
            while m < n {
                match m.checked_mul(2) {
                    Some(next) => m = next,
                    None => break,
                }
            }
            if m >= n {
                best = Some(best.map_or(m, |b| b.min(m)));
            }
            match p35.checked_mul(3) {
                Some(next) if next < n.saturating_mul(2) => p35 = next,
                _ => break,
            }
        }
        match p5.checked_mul(5) {
            Some(next) if next < n.saturating_mul(2) => p5 = next,
            _ => break,
        }
    }
    best
}

/// The FFT size for at least `len_px` samples (a length computed in floating point), refused
/// before any counting or allocation when it is not finite or above [`MAX_IMAGE_PX`].
fn fft_side(
    field: &'static str,
    what: &'static str,
    len_px: f64,
) -> Result<usize, ReconstructError> {
    let too_large = || ReconstructError::TooLarge {
        field,
        what,
        n: len_px,
    };
    if !(len_px.is_finite() && len_px <= MAX_IMAGE_PX as f64) {
        return Err(too_large());
    }
    let n = fft_size(len_px.max(0.0) as usize).ok_or_else(too_large)?;
    too_large_px(field, what, n)?;
    Ok(n)
}

fn too_large_px(field: &'static str, what: &'static str, n: usize) -> Result<(), ReconstructError> {
    if n > MAX_IMAGE_PX {
        Err(ReconstructError::TooLarge {
            field,
            what,
            n: n as f64,
        })
    } else {
        Ok(())
    }
}

fn check_eye_pupil(eye: &Eye) -> Result<(), ReconstructError> {
    let d = eye.pupil_diameter_m;
    if !(d.is_finite() && d > 0.0) {
        return Err(ReconstructError::PupilDiameter(d));
    }
    let (x, y) = eye.pupil_centre_m;
    if !(x.is_finite() && y.is_finite()) {
        return Err(ReconstructError::PupilCentre(x, y));
    }
    Ok(())
}

fn check_setup(setup: &Setup, wavelength_m: f64) -> Result<(), ReconstructError> {
    let s = &setup.slm;
    if !(s.pitch_m.is_finite() && s.pitch_m > 0.0) {
        return Err(ReconstructError::Slm(format!(
            "pitch_m {} m is not a positive pitch",
            s.pitch_m
        )));
    }
    if s.pixels.x == 0 || s.pixels.y == 0 {
        return Err(ReconstructError::Slm(format!(
            "a {}x{} SLM has no pixels",
            s.pixels.x, s.pixels.y
        )));
    }
    if !(wavelength_m.is_finite() && wavelength_m > 0.0) {
        return Err(ReconstructError::Wavelength(wavelength_m));
    }
    if setup.oversample == 0 {
        return Err(ReconstructError::Oversample);
    }
    match (s.focal_length_m, setup.eye_relief_m) {
        (None, None) => Err(ReconstructError::EyeReliefMissing),
        (None, Some(d)) if !(d.is_finite() && d >= 0.0) => Err(ReconstructError::EyeRelief(d)),
        (Some(f), _) if !(f.is_finite() && f > 0.0) => Err(ReconstructError::Slm(format!(
            "focal_length_m {f} m is not a positive focal length"
        ))),
        (Some(f), Some(_)) => Err(ReconstructError::EyeReliefWithSpherical(f)),
        _ => Ok(()),
    }
}

/// The hologram on the whole SLM grid (zero outside its rectangle), rows flipped to the
/// propagation convention, with the world position of the axis sample.
fn slm_plane(hologram: &Hologram, slm: &SlmGrid) -> Result<Plane, ReconstructError> {
    let (nx, ny) = (slm.pixels.x as usize, slm.pixels.y as usize);
    let (x0, y0, w, h) = (
        hologram.x0 as usize,
        hologram.y0 as usize,
        hologram.width as usize,
        hologram.height as usize,
    );
    if x0 + w > nx || y0 + h > ny {
        return Err(ReconstructError::Hologram(format!(
            "its {w}x{h} px rectangle at ({x0}, {y0}) does not fit the {nx}x{ny} SLM"
        )));
    }
    if hologram.field.len() != w * h {
        return Err(ReconstructError::Hologram(format!(
            "{} values do not fill its {w}x{h} px rectangle",
            hologram.field.len()
        )));
    }
    let mut field = vec![Complex64::default(); nx * ny];
    for (r, src) in hologram.field.chunks_exact(w.max(1)).enumerate() {
        // SLM row y0 + r from the top is row ny − 1 − (y0 + r) counted upward.
        let j = ny - 1 - (y0 + r);
        field[j * nx + x0..][..w].copy_from_slice(src);
    }
    // Pixel (i, j) of the SLM sits at x = (i + ½ − nx/2)·Δp; counted upward, row j' at
    // y = (j' + ½ − ny/2)·Δp.
    let p = slm.pitch_m;
    let centre = |n: usize| ((n / 2) as f64 + 0.5 - n as f64 / 2.0) * p;
    Ok(Plane {
        grid: Grid { nx, ny, pitch_m: p },
        origin: (centre(nx), centre(ny)),
        field,
    })
}

/// The field in the pupil plane, through the pupil, ready to be focused at any depth: steps 1
/// and 2 of the module's routes, shared by every view of a focal stack.
#[derive(Debug, Clone)]
pub struct PupilField {
    /// The pupil box, pupil applied.
    support: Plane,
    wavelength_m: f64,
    /// Distance from the SLM to the pupil plane: d_e or d_F.
    pupil_distance_m: f64,
    illumination: Illumination,
    to_pupil: Propagator,
    clipped: bool,
    oversample: usize,
}

impl PupilField {
    /// Carry `hologram` (shown on `setup.slm`) to the pupil plane and through the pupil of
    /// `eye` (its focus depth is not used here).
    pub fn new(hologram: &Hologram, setup: &Setup, eye: &Eye) -> Result<Self, ReconstructError> {
        Ok(Self::for_eyes(hologram, setup, std::slice::from_ref(eye))?.remove(0))
    }

    /// [`PupilField::new`] for several eyes at once: the pupil plane is computed once, on a
    /// window that holds every pupil (so its sampling is that of the farthest pupil's), and
    /// each eye's pupil is cut from it.
    pub fn for_eyes(
        hologram: &Hologram,
        setup: &Setup,
        eyes: &[Eye],
    ) -> Result<Vec<Self>, ReconstructError> {
        Self::for_eyes_within(hologram, setup, eyes, 0.0)
    }

    /// [`PupilField::for_eyes`] on a pupil-plane window that reaches at least `min_reach_m`
    /// from the SLM's centre along each axis. Under a converging wave the image window is the
    /// pupil-plane window's width in SLM pixels, magnified to the focus plane: a reach wide
    /// enough keeps light that spreads beyond the pupils' own reach (a defocused or
    /// diffraction-widened spot) from wrapping around the single-FFT output.
    pub fn for_eyes_within(
        hologram: &Hologram,
        setup: &Setup,
        eyes: &[Eye],
        min_reach_m: f64,
    ) -> Result<Vec<Self>, ReconstructError> {
        if !(min_reach_m.is_finite() && min_reach_m >= 0.0) {
            return Err(ReconstructError::PupilCentre(min_reach_m, min_reach_m));
        }
        let wavelength_m = hologram.wavelength_m;
        check_setup(setup, wavelength_m)?;
        for eye in eyes {
            check_eye_pupil(eye)?;
        }
        let slm = slm_plane(hologram, &setup.slm)?;
        let p = setup.slm.pitch_m;
        // The farthest reach of any pupil along an axis, from a point `o`.
        let reach = |axis: usize, o: f64| {
            eyes.iter()
                .map(|e| {
                    let c = if axis == 0 {
                        e.pupil_centre_m.0
                    } else {
                        e.pupil_centre_m.1
                    };
                    (c - o).abs() + e.pupil_diameter_m / 2.0
                })
                .fold(min_reach_m, f64::max)
        };
        let illumination = setup.illumination();
        let (pupil_plane, to_pupil, pupil_distance_m) = match illumination {
            Illumination::Plane => {
                let d = setup
                    .eye_relief_m
                    .ok_or(ReconstructError::EyeReliefMissing)?;
                // A window of pitch Δp holding the SLM and the pupil.
                let side = |n: usize, r: f64| {
                    fft_side(
                        "pupil_diameter_m, pupil_centre_m",
                        "pupil-plane window",
                        (n as f64).max(2.0 * (r / p).ceil() + 4.0),
                    )
                };
                let wx = side(slm.grid.nx, reach(0, slm.origin.0))?;
                let wy = side(slm.grid.ny, reach(1, slm.origin.1))?;
                let centre = ((slm.grid.nx / 2) as isize, (slm.grid.ny / 2) as isize);
                let window = slm.window(centre, wx, wy);
                // The band-limited angular spectrum at any eye relief: its band limit drops only
                // light displaced by more than the window, and light from the SLM to a pupil in
                // the same window never is (see the module's notes on step 1).
                let step = Propagation {
                    grid: window.grid,
                    wavelength_m,
                    distance_m: d,
                };
                let plane = Plane {
                    field: AngularSpectrum::new(&step, Padding::Double)?
                        .propagate(&window.field)?,
                    ..window
                };
                (plane, Propagator::AngularSpectrum, d)
            }
            Illumination::Spherical { focal_length_m: f } => {
                // Sample the pupil field's curvature exp(iπ|u|²/(λd_F)) below Nyquist at every
                // pupil point: N·Δp > 2·max|u|.
                let reach = reach(0, 0.0).max(reach(1, 0.0));
                let n = fft_side(
                    "pupil_diameter_m, pupil_centre_m",
                    "focal-plane grid",
                    (slm.grid.nx.max(slm.grid.ny) as f64).max((2.0 * reach / p).ceil() + 2.0),
                )?;
                let centre = ((slm.grid.nx / 2) as isize, (slm.grid.ny / 2) as isize);
                let mut window = slm.window(centre, n, n);
                // H·R with R the paraxial converging wave exp(−iπ(x² + y²)/(λd_F)), about the
                // true axis (the world frame), row by row.
                let a = -PI / (wavelength_m * f);
                let tx: Vec<Complex64> = (0..n)
                    .map(|i| Complex64::from_polar(1.0, a * window.x(i as isize).powi(2)))
                    .collect();
                let ys: Vec<f64> = (0..n).map(|j| window.y(j as isize)).collect();
                window
                    .field
                    .par_chunks_mut(n)
                    .zip(ys.par_iter())
                    .for_each(|(row, y)| {
                        let ty = Complex64::from_polar(1.0, a * y * y);
                        for (v, t) in row.iter_mut().zip(&tx) {
                            *v *= t * ty;
                        }
                    });
                let step = Propagation {
                    grid: window.grid,
                    wavelength_m,
                    distance_m: f,
                };
                let fresnel = Fresnel::new(&step)?;
                let grid = fresnel.output_grid();
                let eye_box_m = grid.nx as f64 * grid.pitch_m;
                for eye in eyes {
                    let (cx, cy) = eye.pupil_centre_m;
                    if cx.abs() > eye_box_m / 2.0 || cy.abs() > eye_box_m / 2.0 {
                        return Err(ReconstructError::PupilOutsideEyeBox {
                            x: cx,
                            y: cy,
                            eye_box_m,
                        });
                    }
                }
                let plane = Plane {
                    grid,
                    origin: window.origin,
                    field: fresnel.transform(&window.field)?,
                };
                (plane, Propagator::Fresnel, f)
            }
        };

        // Step 2, per eye: the pupil's bounding box, then the pupil.
        eyes.iter()
            .map(|eye| {
                let (support, clipped) = pupil_support(&pupil_plane, eye, setup.oversample)?;
                Ok(PupilField {
                    support,
                    wavelength_m,
                    pupil_distance_m,
                    illumination,
                    to_pupil,
                    clipped,
                    oversample: setup.oversample,
                })
            })
            .collect()
    }

    /// The method that carried the field from the SLM to the pupil plane.
    pub fn to_pupil(&self) -> Propagator {
        self.to_pupil
    }

    /// The pupil-plane sample pitch Δu (m).
    pub fn pitch_m(&self) -> f64 {
        self.support.grid.pitch_m
    }

    /// Samples across the pupil box, N_p.
    pub fn samples(&self) -> usize {
        self.support.grid.nx
    }

    /// The distance from the SLM to the pupil plane (m): d_e or d_F.
    pub fn pupil_distance_m(&self) -> f64 {
        self.pupil_distance_m
    }

    /// The illumination of the reconstruction.
    pub fn illumination(&self) -> Illumination {
        self.illumination
    }

    /// Whether the pupil reached past the pupil-plane window and was clipped to it.
    pub fn pupil_clipped(&self) -> bool {
        self.clipped
    }

    /// Image side M (pixels): 2·oversample·N_p, the same at every depth.
    pub fn image_px(&self) -> usize {
        2 * self.oversample * self.support.grid.nx
    }

    /// The method the sampling rule picks to focus at `focus_depth_m` (step 3).
    pub fn focus_method(&self, focus_depth_m: f64) -> Result<Propagator, ReconstructError> {
        Ok(propagation::choose_method(
            &self.focus_step(focus_depth_m)?,
        )?)
    }

    fn focus_step(&self, focus_depth_m: f64) -> Result<Propagation, ReconstructError> {
        // Beyond 1000 km the propagation's phases lose every digit (and at 1e308 overflow).
        if !(focus_depth_m.is_finite() && focus_depth_m.abs() <= MAX_FOCUS_DEPTH_M) {
            return Err(ReconstructError::FocusDepth(focus_depth_m));
        }
        let z = self.pupil_distance_m + focus_depth_m;
        if z <= 0.0 {
            return Err(ReconstructError::FocusBeyondPupil {
                depth_m: focus_depth_m,
                pupil_m: self.pupil_distance_m,
            });
        }
        Ok(Propagation {
            grid: self.support.grid,
            wavelength_m: self.wavelength_m,
            distance_m: -z,
        })
    }

    /// Step 3: the view focused at `focus_depth_m` (behind the SLM).
    pub fn focus(&self, focus_depth_m: f64) -> Result<View, ReconstructError> {
        let rule = self.focus_step(focus_depth_m)?;
        let method = propagation::choose_method(&rule)?;
        let np = self.support.grid.nx;
        let m = self.image_px();
        let centre = ((np / 2) as isize, (np / 2) as isize);
        let (intensity, pitch_m, origin) = match method {
            Propagator::AngularSpectrum => {
                // Padded ×2: the image there spans at most D + λz/Δu ≤ 2·N_p·Δu.
                let big = self.support.window(centre, 2 * np, 2 * np);
                let step = Propagation {
                    grid: big.grid,
                    ..rule
                };
                let field = AngularSpectrum::new(&step, Padding::Double)?.propagate(&big.field)?;
                (
                    upsample_intensity(&field, 2 * np, self.oversample),
                    big.grid.pitch_m / self.oversample as f64,
                    big.origin,
                )
            }
            Propagator::Fresnel => {
                let padded = self.support.window(centre, m, m);
                let step = Propagation {
                    grid: padded.grid,
                    ..rule
                };
                let f = Fresnel::new(&step)?;
                let field = f.transform(&padded.field)?;
                (
                    field.iter().map(|v| v.norm_sqr()).collect(),
                    f.output_grid().pitch_m,
                    padded.origin,
                )
            }
        };
        // Rows counted upward → image rows from the top.
        let mut data = vec![0.0; m * m];
        for (r, row) in data.chunks_exact_mut(m).enumerate() {
            row.copy_from_slice(&intensity[(m - 1 - r) * m..][..m]);
        }
        let half = (m / 2) as f64;
        Ok(View {
            focus_depth_m,
            wavelength_m: self.wavelength_m,
            image: Image::new(m, m, data)?,
            geometry: ImageGeometry {
                pitch_m,
                x0_m: origin.0 - half * pitch_m,
                y0_m: origin.1 + (half - 1.0) * pitch_m,
            },
            to_pupil: self.to_pupil,
            to_focus: method,
            pupil_clipped: self.clipped,
        })
    }
}

/// |E|² of an n × n field upsampled m = os·n times per side by band-limited (DFT)
/// interpolation: the spectrum zero-padded, the Nyquist bin split between ±n/2, so the
/// original samples are kept (sample k lands on os·k) and the axis sample stays the axis
/// sample (n is even).
fn upsample_intensity(field: &[Complex64], n: usize, os: usize) -> Vec<f64> {
    if os == 1 {
        return field.iter().map(|v| v.norm_sqr()).collect();
    }
    let m = os * n;
    let mut planner = FftPlanner::new();
    let forward = planner.plan_fft_forward(n);
    let inverse = planner.plan_fft_inverse(m);
    let zero = Complex64::default();
    // Forward 2-D FFT: rows, then columns (as rows of the transpose).
    let mut rows = field.to_vec();
    rows.par_chunks_mut(n).for_each(|r| forward.process(r));
    let mut columns = vec![zero; n * n];
    columns.par_chunks_mut(n).enumerate().for_each(|(kx, c)| {
        for (ky, v) in c.iter_mut().enumerate() {
            *v = rows[ky * n + kx];
        }
        forward.process(c);
    });
    let spread = |src: &[Complex64], dst: &mut [Complex64]| {
        let h = n / 2;
        dst.fill(zero);
        dst[..h].copy_from_slice(&src[..h]);
        dst[m - h + 1..].copy_from_slice(&src[h + 1..]);
        dst[h] = src[h] * 0.5;
        dst[m - h] = src[h] * 0.5;
    };
    // Inverse along y on each of the n frequency columns, zero-padded to m.
    let mut tall = vec![zero; n * m];
    tall.par_chunks_mut(m)
        .zip(columns.par_chunks(n))
        .for_each(|(out, c)| {
            spread(c, out);
            inverse.process(out);
        });
    // Inverse along x per output row; the 1/n per axis of the round trip.
    let scale = 1.0 / (n * n) as f64;
    let mut out = vec![0.0; m * m];
    out.par_chunks_mut(m).enumerate().for_each_init(
        || (vec![zero; n], vec![zero; m]),
        |(src, buf), (y, o)| {
            for (kx, s) in src.iter_mut().enumerate() {
                *s = tall[kx * m + y];
            }
            spread(src, buf);
            inverse.process(buf);
            for (v, b) in o.iter_mut().zip(buf.iter()) {
                *v = (b * scale).norm_sqr();
            }
        },
    );
    out
}

/// The view of `hologram` on `setup` that `eye` sees, focused at its `focus_depth_m`.
pub fn reconstruct(
    hologram: &Hologram,
    setup: &Setup,
    eye: &Eye,
) -> Result<View, ReconstructError> {
    PupilField::new(hologram, setup, eye)?.focus(eye.focus_depth_m)
}

/// The views of `hologram` through the pupil of `eye` (its own focus depth is not used),
/// focused at each of `focus_depths_m` in turn; the pupil-plane field is computed once.
pub fn view_stack(
    hologram: &Hologram,
    setup: &Setup,
    eye: &Eye,
    focus_depths_m: &[f64],
) -> Result<ViewStack, ReconstructError> {
    let pupil = PupilField::new(hologram, setup, eye)?;
    let views = focus_depths_m
        .iter()
        .map(|&d| pupil.focus(d))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ViewStack {
        wavelength_m: hologram.wavelength_m,
        views,
    })
}

/// The focal stack of `hologram` at `focus_depths_m` ([`view_stack`]'s images).
pub fn focal_stack(
    hologram: &Hologram,
    setup: &Setup,
    eye: &Eye,
    focus_depths_m: &[f64],
) -> Result<FocalStack, ReconstructError> {
    Ok(view_stack(hologram, setup, eye, focus_depths_m)?.focal_stack()?)
}

/// How intensities become 8-bit levels: round(255·(I/white)^(1/gamma)), clamped to
/// [0, 255]. `gamma` = 1 is linear in intensity; 2.2 (a display's gamma) keeps dim parts of a
/// speckled image visible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToneMap {
    /// The intensity that maps to 255 (a stack's maximum, say); ≤ 0 maps everything to 0.
    pub white: f64,
    /// The exponent's inverse (≥ 1 brightens the dim parts).
    pub gamma: f64,
}

impl ToneMap {
    /// The 8-bit level of a value already divided by the white level.
    fn level_of_fraction(gamma: f64, fraction: f64) -> u8 {
        (255.0 * fraction.clamp(0.0, 1.0).powf(1.0 / gamma)).round() as u8
    }

    /// The 8-bit level of intensity `intensity`.
    pub fn level(&self, intensity: f64) -> u8 {
        if self.white > 0.0 {
            Self::level_of_fraction(self.gamma, intensity / self.white)
        } else {
            0
        }
    }
}

/// 8-bit grey levels of `image` under `tone`, row-major.
pub fn gray8(image: &Image, tone: ToneMap) -> Vec<u8> {
    image.data().iter().map(|&v| tone.level(v)).collect()
}

/// A colour image: linear red, green and blue in [0, 1] per pixel, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbImage {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Where the pixels are.
    pub geometry: ImageGeometry,
    /// (red, green, blue) per pixel.
    pub data: Vec<[f64; 3]>,
}

impl RgbImage {
    /// 8-bit RGB bytes, row-major: round(255·v^(1/gamma)) per channel ([`ToneMap`]).
    pub fn rgb8(&self, gamma: f64) -> Vec<u8> {
        self.data
            .iter()
            .flat_map(|c| c.map(|v| ToneMap::level_of_fraction(gamma, v)))
            .collect()
    }
}

/// The intensity of `view` at world position (x, y), bilinear between pixel centres, 0
/// outside the image.
fn sample(view: &View, x_m: f64, y_m: f64) -> f64 {
    let (u, v) = view.geometry.pixel_of(x_m, y_m);
    let (w, h) = (view.image.width(), view.image.height());
    let (i, j) = (u.floor(), v.floor());
    let (fu, fv) = (u - i, v - j);
    let at = |a: f64, b: f64| {
        if a < 0.0 || b < 0.0 || a >= w as f64 || b >= h as f64 {
            0.0
        } else {
            view.image.get(a as usize, b as usize)
        }
    };
    (1.0 - fu) * (1.0 - fv) * at(i, j)
        + fu * (1.0 - fv) * at(i + 1.0, j)
        + (1.0 - fu) * fv * at(i, j + 1.0)
        + fu * fv * at(i + 1.0, j + 1.0)
}

/// RGB composites of up to three stacks (red, green, blue; a missing one is black), one per
/// focus depth. The stacks must hold the same depths. Each channel is its intensity over one
/// white level, the brightest pixel of all the channels at all depths, so the composite keeps
/// the relative intensities the holograms carry (the scene's colours, for equal illumination
/// of the SLM at every wavelength; intensities are irradiances, comparable across grids).
/// Images at different wavelengths are sampled differently, so the composite is resampled
/// (bilinearly) onto one grid: the finest pitch of the channels over the union of their
/// windows, at most [`MAX_IMAGE_PX`] across.
pub fn rgb_composite(channels: [Option<&ViewStack>; 3]) -> Result<Vec<RgbImage>, ReconstructError> {
    let present: Vec<(usize, &ViewStack)> = channels
        .iter()
        .enumerate()
        .filter_map(|(c, s)| s.map(|s| (c, s)))
        .collect();
    let Some(&(_, first)) = present.first() else {
        return Err(ReconstructError::Channels(
            "none given; pass at least one stack".into(),
        ));
    };
    let depths: Vec<f64> = first.views.iter().map(|v| v.focus_depth_m).collect();
    for &(c, s) in &present {
        let other: Vec<f64> = s.views.iter().map(|v| v.focus_depth_m).collect();
        if other.len() != depths.len()
            || other
                .iter()
                .zip(&depths)
                .any(|(a, b)| (a - b).abs() > 1e-9 * a.abs().max(b.abs()))
        {
            return Err(ReconstructError::Channels(format!(
                "channel {c} is focused at {other:?} m but channel {} at {depths:?} m",
                present[0].0
            )));
        }
    }
    let white = present.iter().map(|(_, s)| s.max()).fold(0.0, f64::max);
    (0..depths.len())
        .map(|k| {
            let views: Vec<&View> = present.iter().map(|(_, s)| &s.views[k]).collect();
            let pitch = views
                .iter()
                .map(|v| v.geometry.pitch_m)
                .fold(f64::INFINITY, f64::min);
            let (mut left, mut right, mut top, mut bottom) = (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
            );
            for v in &views {
                let g = v.geometry;
                left = left.min(g.x0_m);
                right = right.max(g.x_m((v.image.width() - 1) as f64));
                top = top.max(g.y0_m);
                bottom = bottom.min(g.y_m((v.image.height() - 1) as f64));
            }
            let width = ((right - left) / pitch).round() as usize + 1;
            let height = ((top - bottom) / pitch).round() as usize + 1;
            too_large_px("channels", "composite", width.max(height))?;
            let geometry = ImageGeometry {
                pitch_m: pitch,
                x0_m: left,
                y0_m: top,
            };
            let mut data = vec![[0.0; 3]; width * height];
            data.par_chunks_mut(width).enumerate().for_each(|(j, row)| {
                let y = geometry.y_m(j as f64);
                for (i, px) in row.iter_mut().enumerate() {
                    let x = geometry.x_m(i as f64);
                    for (&(c, _), v) in present.iter().zip(&views) {
                        if white > 0.0 {
                            px[c] = (sample(v, x, y) / white).clamp(0.0, 1.0);
                        }
                    }
                }
            });
            Ok(RgbImage {
                width,
                height,
                geometry,
                data,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_sizes_are_even_and_smooth() {
        assert_eq!(fft_size(1), Some(2));
        assert_eq!(fft_size(7), Some(8));
        assert_eq!(fft_size(318), Some(320));
        assert_eq!(fft_size(1004), Some(1024));
        assert_eq!(fft_size(252), Some(256));
        assert_eq!(fft_size(241), Some(250));
        // The slow definition agrees everywhere below 4096.
        let slow = |n: usize| {
            (n.max(2)..)
                .find(|&m| {
                    let mut r = m;
                    for p in [2, 3, 5] {
                        while r % p == 0 {
                            r /= p;
                        }
                    }
                    m % 2 == 0 && r == 1
                })
                .unwrap()
        };
        for n in 0..4096 {
            assert_eq!(fft_size(n), Some(slow(n)), "{n}");
        }
        // No counting and no overflow at the top of the range.
        assert_eq!(fft_size(usize::MAX), None);
        assert!(fft_size(usize::MAX / 4).is_some());
    }

    /// The interpolation keeps the original samples and reproduces a band-limited cosine
    /// between them.
    #[test]
    fn upsampling_interpolates_a_band_limited_field() {
        let n = 16;
        let f = |x: f64, y: f64| {
            Complex64::new((2.0 * PI * 3.0 * x / n as f64).cos(), 0.0)
                + Complex64::from_polar(0.5, 2.0 * PI * 2.0 * y / n as f64)
        };
        let field: Vec<Complex64> = (0..n * n)
            .map(|k| f((k % n) as f64, (k / n) as f64))
            .collect();
        let os = 3;
        let m = os * n;
        let up = upsample_intensity(&field, n, os);
        for j in 0..m {
            for i in 0..m {
                let want = f(i as f64 / os as f64, j as f64 / os as f64).norm_sqr();
                assert!((up[j * m + i] - want).abs() < 1e-9, "{i} {j}");
            }
        }
    }

    #[test]
    fn windows_keep_the_world_position_of_every_sample() {
        let grid = Grid {
            nx: 5,
            ny: 4,
            pitch_m: 1.0,
        };
        let field = (0..20).map(|k| Complex64::new(k as f64, 0.0)).collect();
        let plane = Plane {
            grid,
            origin: (0.5, -0.25),
            field,
        };
        let w = plane.window((4, 0), 6, 3);
        for b in 0..3isize {
            for a in 0..6isize {
                let (x, y) = (w.x(a), w.y(b));
                let i = x - plane.x(0);
                let j = y - plane.y(0);
                let v = w.field[(b * 6 + a) as usize].re;
                if (0.0..5.0).contains(&i) && (0.0..4.0).contains(&j) {
                    assert_eq!(v, j * 5.0 + i, "({a}, {b})");
                } else {
                    assert_eq!(v, 0.0);
                }
            }
        }
    }
}
