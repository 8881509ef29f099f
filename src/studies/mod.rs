//! The paper's studies as rows and charts: the reconstruction studies of sec. 7.2–7.5 (Fig. 14,
//! a point's spot over depth; Fig. 18, phase bits against PSNR; Fig. 10, complex against
//! phase-only encodings) and the failure studies of issue 7 (Figs. 11, 15, 17, the Fresnel
//! distance, f32 precision, occlusion against hogel size).
//!
//! Every study has one shape, [`Study`]: its configuration type carries the defaults the
//! shipped results use, [`Study::run`] computes the serde rows of its `data.csv` and
//! [`Study::chart`] draws them, [`Study::findings`] says what they measured and [`readme`]
//! makes the page that goes beside them. Nothing here writes files; `holodesign study NAME`
//! does.
//! Every study works at the studies' wavelength, [`WAVELENGTH_M`], under a plane wave.

mod chart;
pub mod fig10;
pub mod fig11;
pub mod fig14;
pub mod fig15;
pub mod fig17;
pub mod fig18;
pub mod fresnel;
pub mod hogel;
pub mod occlusion;
pub mod phase_models;
pub mod precision;
mod readme;
mod scene;
pub mod search;

pub use fig10::{EncodingRow, Fig10Config, low_resolution_amplitude};
pub use fig14::{Fig14Config, SpotRow};
pub use fig18::{BitsRow, Fig18Config};
pub use readme::{parse_rows, readme};
pub use scene::SceneConfig;

use crate::cgh::SlmGrid;
use crate::display::{Design, DesignSpec, Grid};
use crate::lightfield::HogelRect;
use crate::metrics::MetricsError;
use crate::reconstruct::ReconstructError;

/// The studies' wavelength (green, the paper's 532 nm).
pub const WAVELENGTH_M: f64 = 532e-9;

/// A study: its configuration (with the defaults the shipped results use), its rows, its
/// chart and what the rows show.
pub trait Study: Default {
    /// One row of `data.csv`, written and read back.
    type Row: serde::Serialize + serde::de::DeserializeOwned;
    /// The folder under `results/`.
    const NAME: &'static str;
    /// The name on the command line (`holodesign study COMMAND`).
    const COMMAND: &'static str = Self::NAME;
    /// What the study measures and on what set-up, a markdown paragraph without the measured
    /// figures (those are [`Study::findings`]).
    const ABOUT: &'static str;
    /// Compute the rows; `progress` receives a short note after each step.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<Self::Row>, StudyError>;
    /// The chart of `rows`.
    fn chart(&self, rows: &[Self::Row]) -> crate::plot::Figure;
    /// What `rows` measured: one sentence each, every number in it computed from `rows`.
    fn findings(&self, rows: &[Self::Row]) -> Vec<String>;
}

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
    /// A journal could not be kept (the file and the reason).
    #[error("journal: {0}")]
    Journal(String),
    /// A `data.csv` row does not parse (the csv reader's message names its line and field).
    #[error("{0}; run the study again to rewrite it")]
    Rows(String),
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

/// A non-empty list of finite, positive depths.
fn check_depths(field: &'static str, depths_m: &[f64]) -> Result<(), StudyError> {
    if depths_m.is_empty() || depths_m.iter().any(|d| !(d.is_finite() && *d > 0.0)) {
        return Err(config(field, "needs finite, positive depths"));
    }
    Ok(())
}

/// The period of the hogel corners every grid of `grids` shares on `spec`'s SLM (pixels per
/// axis, [`crate::validate::Plan::align_px`]); `None` when the spec is not a design.
pub fn shared_corners(spec: &DesignSpec, grids: &[(u32, u32)]) -> Option<(u32, u32)> {
    let e = Design::from_spec(spec).ok()?.effective().ok()?;
    let (w, h) = (e.pixels.x, e.pixels.y);
    Some(grids.iter().fold((1, 1), |(ax, ay), &(hx, hy)| {
        (
            crate::validate::lcm(ax, w / hx),
            crate::validate::lcm(ay, h / hy),
        )
    }))
}

/// A finite, positive value.
fn check_positive(field: &'static str, value: f64) -> Result<(), StudyError> {
    if !(value.is_finite() && value > 0.0) {
        return Err(config(field, "must be finite and positive"));
    }
    Ok(())
}

/// A depth range [d1, d2] with 0 < d1 < d2, both finite.
fn check_depth_range(field: &'static str, (d1, d2): (f64, f64)) -> Result<(), StudyError> {
    if !(d1.is_finite() && d2.is_finite() && 0.0 < d1 && d1 < d2) {
        return Err(config(field, "needs 0 < d1 < d2, finite (metres)"));
    }
    Ok(())
}

/// A square SLM (or tile) of `pixels` per side, plane wave.
fn square_slm(pitch_m: f64, pixels: u32) -> SlmGrid {
    SlmGrid {
        pitch_m,
        pixels: Grid {
            x: pixels,
            y: pixels,
        },
        focal_length_m: None,
    }
}

/// A square tile of SLM pixels under a plane wave: where the Fresnel and precision studies
/// compare one point's field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tile {
    /// Pixel pitch (m).
    pub pitch_m: f64,
    /// Pixels per side.
    pub side_px: u32,
}

impl Tile {
    /// A pitch above half the wavelength and 2 to 256 pixels a side.
    fn check(&self) -> Result<(), StudyError> {
        check_pitch(self.pitch_m)?;
        if !(2..=256).contains(&self.side_px) {
            return Err(config(
                "side_px",
                format!("is {}; use 2 to 256 pixels", self.side_px),
            ));
        }
        Ok(())
    }

    /// The tile as an SLM.
    fn slm(&self) -> SlmGrid {
        square_slm(self.pitch_m, self.side_px)
    }

    /// Its pixels' indices (i, j), row by row.
    fn pixels(&self) -> impl Iterator<Item = (u32, u32)> + use<> {
        let n = self.side_px;
        (0..n).flat_map(move |j| (0..n).map(move |i| (i, j)))
    }

    /// Its width (m).
    fn width_m(&self) -> f64 {
        self.side_px as f64 * self.pitch_m
    }
}

impl std::fmt::Display for Tile {
    /// "16×16 tile of 8 um pixels".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{0}×{0} tile of {1} um pixels",
            self.side_px,
            self.pitch_m / 1e-6
        )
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

/// `n` values log-spaced from `lo` to `hi`, both included.
pub fn log_space(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![lo];
    }
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}

/// The smallest and the largest of `values` ((f64::MAX, f64::MIN) when there are none).
fn span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

/// How [`crossing`] interpolates along x.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scale {
    /// Linearly in x.
    Linear,
    /// Linearly in log x.
    Log,
}

impl Scale {
    /// x on the scale.
    fn to(self, x: f64) -> f64 {
        match self {
            Scale::Linear => x,
            Scale::Log => x.max(1e-300).ln(),
        }
    }

    /// Back from the scale.
    fn from(self, v: f64) -> f64 {
        match self {
            Scale::Linear => v,
            Scale::Log => v.exp(),
        }
    }
}

/// The first x at which y rises through `tolerance`, interpolated linearly in log y (and in x
/// on `x_scale`) between the samples either side (the samples in increasing x); the first x
/// if it starts above; `None` if it never exceeds it.
fn crossing(points: &[(f64, f64)], tolerance: f64, x_scale: Scale) -> Option<f64> {
    if let Some(&(x, y)) = points.first()
        && y > tolerance
    {
        return Some(x);
    }
    let l = |y: f64| y.max(1e-300).ln();
    let s = |x: f64| x_scale.to(x);
    points.windows(2).find_map(|w| {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        (y0 <= tolerance && y1 > tolerance).then(|| {
            x_scale.from(s(x0) + (s(x1) - s(x0)) * (l(tolerance) - l(y0)) / (l(y1) - l(y0)))
        })
    })
}

/// A cropped plane-wave design at [`WAVELENGTH_M`], the set-up the light-field studies sweep.
struct PlaneWaveCrop {
    /// The design's name, if it has one of its own.
    name: Option<String>,
    /// Pixel pitch (m).
    pitch_m: f64,
    /// SLM pixels.
    pixels: Grid,
    /// Hogels across and down.
    hogels: Grid,
    /// Scene depth range [d1, d2] from the SLM (m).
    depth_range_m: (f64, f64),
    /// Elemental-image sampling, pixels per degree.
    angular_sampling_ppd: f64,
}

impl PlaneWaveCrop {
    /// The validated design; a refusal names the design-file key.
    fn design(self) -> Result<Design, StudyError> {
        Design::from_spec(&DesignSpec {
            name: self.name,
            pitch_um: Some(self.pitch_m / 1e-6),
            resolution: Some(format!("{}x{}", self.pixels.x, self.pixels.y)),
            wavelength_nm: Some(vec![WAVELENGTH_M / 1e-9]),
            illumination: Some("plane".into()),
            hogels: Some(format!("{}x{}", self.hogels.x, self.hogels.y)),
            depth_range_mm: Some(vec![
                self.depth_range_m.0 / 1e-3,
                self.depth_range_m.1 / 1e-3,
            ]),
            angular_sampling_ppd: Some(self.angular_sampling_ppd),
            ..DesignSpec::default()
        })
        .map_err(|e| config(e.field, e.reason))
    }
}

/// A tolerance on a relative field error, which lies in (0, 2).
fn check_field_error(field: &'static str, tolerance: f64) -> Result<(), StudyError> {
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 2.0) {
        return Err(config(
            field,
            format!("is {tolerance}; a relative field error lies in (0, 2)"),
        ));
    }
    Ok(())
}
