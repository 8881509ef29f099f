//! Validation of a candidate design: its scene is rendered, turned into holograms by the
//! methods under test and by the reference kernel, reconstructed through the same eye at focus
//! depths that span the scene, and the candidates' focal stacks are measured against the
//! reference's (PSNR and SSIM per depth), with the time of each stage.
//!
//! **Tiles.** A 4K hologram is not computed to validate a design: the methods run on tiles of
//! hogels at four sites of the SLM: its centre, the middle of its right edge, the middle of its
//! top edge and its top-right corner. The kernels' errors depend on where a pixel is: its
//! cone's tilt toward F under a converging wave, the off-axis angle the Fresnel distance
//! fails at, the elemental image's offset camera; the four sites span those from on axis to
//! the largest offset along each axis and the diagonal, and by the SLM's mirror symmetry the
//! other edges and corners repeat their geometry. The worst site bounds the error.
//!
//! **Reference.** The reference kernel ([`cgh::reference`]) on the same tile, with the same
//! initial phases and the same eye: every pixel its own view, every surface point that view
//! sees inside the pixel's cone, exact distance, f64. The points are the method's own surface
//! samples, each summed at every pixel that sees it, plus the surface only the pixel sees
//! (taken from its own view): a point-sampled surface leaves an interference pattern of its
//! samples in the eye's image, so two kernels that put their samples elsewhere differ by a
//! speckle-like pattern of 15–25 dB whatever either gets right (measured on the bunny through
//! prototype tiles), and a reference of its own samples would measure that pattern instead of
//! the method. What the reference changes is what the hogel methods approximate: visibility
//! per pixel (occlusion, eqs. 11, 15, 16), the surface the hogel camera misses (the centre
//! camera's clipping, eq. 10), the cone and the distance. Methods that sample alike (the same
//! camera layout) share one reference. What the sampling density itself costs (Fig. 15) is
//! a study of its own (`holodesign study fig15`). The phases are the smooth surface-anchored
//! ones ([`PhaseModel::Smooth`]) unless given. Each tile is reconstructed as an SLM of its own
//! size (the tile's aperture sets the reconstruction's resolution, the same for both).
//!
//! **Extrapolation.** The time per RGB frame of the whole SLM: the hologram time per pixel
//! measured on the tiles times the SLM's pixels, summed over its wavelengths, plus the render
//! time per hogel times its hogels.

use std::time::Instant;

use serde::Serialize;

use crate::cgh::encode::{Encoding, encode};
use crate::cgh::{self, Distance, Hologram, KernelOptions, PhaseModel, Precision, SlmGrid};
use crate::display::Design;
use crate::display::design::Grid;
use crate::lightfield::{self, CameraLayout, HogelRect, LightField};
use crate::metrics::{self, CompareOptions, DepthScore};
use crate::reconstruct::{self, Eye, Setup};
use crate::scene::Scene;

/// A hologram method under test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Method {
    /// `light-field` (the paper's), `center-camera` (Zhang et al.), `single-hogel` (Maimone et
    /// al.) or `layer`.
    pub kernel: Kernel,
    /// f32 runs the fast vectorised kernel (light-field with the exact distance), f64 the slow
    /// one.
    #[serde(serialize_with = "precision_name")]
    pub precision: Precision,
    /// Exact or Fresnel distance.
    #[serde(serialize_with = "distance_name")]
    pub distance: Distance,
    /// The sliding window (light-field, single-hogel).
    pub window: bool,
    /// The diffraction-angle test.
    pub angle_test: bool,
    /// How the hologram is encoded for the SLM.
    #[serde(serialize_with = "encoding_name")]
    pub encoding: Encoding,
    /// Depth planes of the layer kernel.
    pub layers: usize,
}

/// The kernels a method can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kernel {
    /// Algorithm 1 with offset cameras.
    LightField,
    /// Zhang et al. 2015: the camera on the SLM, no window.
    CenterCamera,
    /// Maimone et al. 2017: one hogel for the whole SLM.
    SingleHogel,
    /// Depth planes propagated by the angular spectrum method.
    Layer,
}

impl Kernel {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::LightField => "light-field",
            Kernel::CenterCamera => "center-camera",
            Kernel::SingleHogel => "single-hogel",
            Kernel::Layer => "layer",
        }
    }

    /// Parse a name.
    pub fn parse(text: &str) -> Option<Kernel> {
        [
            Kernel::LightField,
            Kernel::CenterCamera,
            Kernel::SingleHogel,
            Kernel::Layer,
        ]
        .into_iter()
        .find(|k| k.name() == text)
    }

    /// Whether the kernel computes a tile of hogels on its own (else the whole SLM, cropped).
    pub fn tiles(self) -> bool {
        matches!(self, Kernel::LightField | Kernel::CenterCamera)
    }

    fn layout(self) -> CameraLayout {
        match self {
            Kernel::LightField => CameraLayout::Offset,
            Kernel::CenterCamera => CameraLayout::CenterCamera,
            Kernel::SingleHogel | Kernel::Layer => CameraLayout::SingleHogel,
        }
    }
}

fn precision_name<S: serde::Serializer>(p: &Precision, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match p {
        Precision::F64 => "f64",
        Precision::F32 => "f32",
        Precision::F32Naive => "f32-naive",
    })
}

fn distance_name<S: serde::Serializer>(d: &Distance, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match d {
        Distance::Exact => "exact",
        Distance::Fresnel => "fresnel",
    })
}

fn encoding_name<S: serde::Serializer>(e: &Encoding, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&encoding_label(*e))
}

/// An encoding's name on the command line.
pub fn encoding_label(e: Encoding) -> String {
    match e {
        Encoding::Complex => "complex".into(),
        Encoding::PhaseOnly => "phase-only".into(),
        Encoding::Quantized { bits } => format!("quantized:{bits}"),
        Encoding::DoublePhase => "double-phase".into(),
    }
}

impl Method {
    /// The paper's method as the tool runs it by default: light-field, fast f32, exact
    /// distance, window and angle test, complex encoding.
    pub fn paper() -> Method {
        Method {
            kernel: Kernel::LightField,
            precision: Precision::F32,
            distance: Distance::Exact,
            window: true,
            angle_test: true,
            encoding: Encoding::Complex,
            layers: 16,
        }
    }

    /// A short label: kernel, precision, distance and encoding where not the default.
    pub fn label(&self) -> String {
        let mut s = self.kernel.name().to_string();
        if self.kernel != Kernel::Layer {
            s += match self.precision {
                Precision::F64 => "/f64",
                Precision::F32 => "/f32",
                Precision::F32Naive => "/f32-naive",
            };
        } else {
            s += &format!("/{}", self.layers);
        }
        if self.distance == Distance::Fresnel {
            s += "/fresnel";
        }
        if !self.window {
            s += "/no-window";
        }
        if !self.angle_test {
            s += "/no-angle-test";
        }
        if self.encoding != Encoding::Complex {
            s += &format!("/{}", encoding_label(self.encoding));
        }
        s
    }

    /// Parse a label: a kernel, then `/`-separated modifiers: `f32`, `f64`, `f32-naive`,
    /// `fresnel`, `no-window`, `no-angle-test`, an encoding (`complex`, `phase-only`,
    /// `quantized:BITS`, `double-phase`), or a number of layers (the layer kernel). Unnamed
    /// settings are the paper method's.
    pub fn parse(label: &str) -> Result<Method, ValidateError> {
        let bad = |reason: String| ValidateError::Plan {
            field: "methods",
            reason,
        };
        let mut parts = label.split('/');
        let name = parts.next().unwrap_or_default();
        let kernel = Kernel::parse(name).ok_or_else(|| {
            bad(format!(
                "'{name}' is not light-field, center-camera, single-hogel or layer"
            ))
        })?;
        let mut m = Method {
            kernel,
            ..Method::paper()
        };
        for part in parts {
            match part {
                "f32" => m.precision = Precision::F32,
                "f64" => m.precision = Precision::F64,
                "f32-naive" => m.precision = Precision::F32Naive,
                "fresnel" => m.distance = Distance::Fresnel,
                "no-window" => m.window = false,
                "no-angle-test" => m.angle_test = false,
                "complex" => m.encoding = Encoding::Complex,
                "phase-only" => m.encoding = Encoding::PhaseOnly,
                "double-phase" => m.encoding = Encoding::DoublePhase,
                other => {
                    if let Some(bits) = other.strip_prefix("quantized:") {
                        match bits.parse::<u8>() {
                            Ok(b) if (1..=8).contains(&b) => {
                                m.encoding = Encoding::Quantized { bits: b }
                            }
                            _ => {
                                return Err(bad(format!("'{other}': quantized takes 1 to 8 bits")));
                            }
                        }
                    } else if let Ok(n) = other.parse::<usize>() {
                        if n == 0 || kernel != Kernel::Layer {
                            return Err(bad(format!(
                                "'{other}': a number of layers (≥ 1) belongs to the layer kernel"
                            )));
                        }
                        m.layers = n;
                    } else {
                        return Err(bad(format!(
                            "'{other}' in '{label}' is not a method setting"
                        )));
                    }
                }
            }
        }
        Ok(m)
    }

    fn options(&self) -> KernelOptions {
        KernelOptions {
            window: self.window && matches!(self.kernel, Kernel::LightField | Kernel::SingleHogel),
            angle_test: self.angle_test,
            distance: self.distance,
            precision: self.precision,
        }
    }
}

/// Where on the SLM a tile sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Site {
    /// The SLM's centre.
    Centre,
    /// The middle of the right edge (the largest offset along x).
    RightEdge,
    /// The middle of the top edge (the largest offset along y).
    TopEdge,
    /// The top-right corner (the largest offset).
    Corner,
}

impl Site {
    /// All four, in order.
    pub const ALL: [Site; 4] = [Site::Centre, Site::RightEdge, Site::TopEdge, Site::Corner];

    /// The tile of `side`×`side` hogels at this site of a `grid` of hogels.
    pub fn rect(self, grid: Grid, side: u32) -> HogelRect {
        let (w, h) = (side.min(grid.x), side.min(grid.y));
        let centre = |n: u32, s: u32| (n - s) / 2;
        let (x0, y0) = match self {
            Site::Centre => (centre(grid.x, w), centre(grid.y, h)),
            Site::RightEdge => (grid.x - w, centre(grid.y, h)),
            Site::TopEdge => (centre(grid.x, w), 0),
            Site::Corner => (grid.x - w, 0),
        };
        HogelRect {
            x0,
            y0,
            width: w,
            height: h,
        }
    }
}

/// A site's name in reports.
pub fn site_name(site: Site) -> &'static str {
    match site {
        Site::Centre => "the centre",
        Site::RightEdge => "the right edge",
        Site::TopEdge => "the top edge",
        Site::Corner => "the corner",
    }
}

/// What a validation runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The methods under test.
    pub methods: Vec<Method>,
    /// A candidate passes when its PSNR against the reference is at least this at every
    /// focus depth and tile (dB).
    pub tolerance_psnr_db: f64,
    /// Tiles are `tile_hogels`×`tile_hogels` hogels.
    pub tile_hogels: u32,
    /// The sites validated.
    pub sites: Vec<Site>,
    /// The eye's pupil diameter (m), centred in the eye box.
    pub pupil_diameter_m: f64,
    /// Focus depths (m behind the SLM); `None`: the nearest, middle and farthest depth of the
    /// scene as the reference sees it on each tile.
    pub focus_depths_m: Option<Vec<f64>>,
    /// Seed of the smooth surface-anchored initial phases.
    pub seed: u64,
    /// The initial phases: [`PhaseModel::Smooth`] with `seed` unless given.
    pub phases: Option<PhaseModel>,
    /// Validate only `n`×`n` pixels of each tile, at its corner farthest from the SLM's
    /// centre (a hogel corner: where the hogel approximation errs most; the reference
    /// kernel's views are the costly part); `None`: the whole tile.
    pub reference_px: Option<u32>,
}

impl Default for Plan {
    fn default() -> Self {
        Plan {
            methods: vec![Method::paper()],
            tolerance_psnr_db: 30.0,
            tile_hogels: 1,
            sites: Site::ALL.to_vec(),
            pupil_diameter_m: reconstruct::DEFAULT_PUPIL_DIAMETER_M,
            focus_depths_m: None,
            seed: 1,
            phases: None,
            reference_px: None,
        }
    }
}

/// Seconds spent per stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Times {
    /// Rendering the light field.
    pub render_s: f64,
    /// Computing (and encoding) the holograms, all wavelengths.
    pub cgh_s: f64,
    /// Reconstructing the focal stacks.
    pub reconstruct_s: f64,
}

/// One method on one tile, all wavelengths.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TileScore {
    /// Where.
    pub site: Site,
    /// The tile, hogels.
    pub rect: [u32; 4],
    /// Per wavelength and depth.
    pub depths: Vec<WavelengthScore>,
    /// The worst PSNR over wavelengths and depths (dB; infinite when identical).
    #[serde(with = "metrics::db_serde")]
    pub worst_psnr_db: f64,
    /// The lowest SSIM.
    pub worst_ssim: f64,
    /// Time per stage.
    pub times: Times,
    /// Point-pixel pairs evaluated (the light-field kernels; 0 for the layer kernel).
    pub pairs: u64,
}

/// One wavelength's scores at its focus depths.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WavelengthScore {
    /// Wavelength, nm.
    pub wavelength_nm: f64,
    /// PSNR and SSIM per depth.
    pub per_depth: Vec<DepthScore>,
}

/// One method over all tiles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodScore {
    /// The method.
    pub method: Method,
    /// Its label.
    pub label: String,
    /// Per tile.
    pub tiles: Vec<TileScore>,
    /// The worst PSNR over tiles (dB).
    #[serde(with = "metrics::db_serde")]
    pub worst_psnr_db: f64,
    /// The lowest SSIM over tiles.
    pub worst_ssim: f64,
    /// Whether the worst PSNR meets the tolerance.
    pub passed: bool,
    /// Hologram pairs per second over the tiles.
    pub pairs_per_s: f64,
    /// Extrapolated seconds per RGB frame of the whole SLM: render plus hologram.
    pub frame_s: f64,
}

/// The validation record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The design's name.
    pub design: String,
    /// The scene's name.
    pub scene: String,
    /// The tolerance (dB).
    pub tolerance_psnr_db: f64,
    /// How the holograms were compared.
    pub comparison: String,
    /// Which tiles and why.
    pub tiles: String,
    /// The reference's own tiles (its times).
    pub reference: Vec<TileScore>,
    /// The methods.
    pub methods: Vec<MethodScore>,
    /// All methods passed.
    pub passed: bool,
}

/// Why a validation could not run.
#[derive(Debug, thiserror::Error)]
pub enum ValidateError {
    /// A renderer refusal (a tile outside the grid).
    #[error(transparent)]
    Render(#[from] lightfield::RenderError),
    /// A reconstruction refusal.
    #[error(transparent)]
    Reconstruct(#[from] reconstruct::ReconstructError),
    /// A metric refusal.
    #[error(transparent)]
    Metrics(#[from] metrics::MetricsError),
    /// A propagation refusal (the layer kernel).
    #[error(transparent)]
    Propagation(#[from] crate::propagation::PropagationError),
    /// Bad plan.
    #[error("{field}: {reason}")]
    Plan {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
}

/// Light-field pixels the reference renders at a time (about 44 bytes each).
const REFERENCE_BAND_PX: usize = 8_000_000;

/// The tile `rect` (hogels) of a whole-SLM hologram.
fn crop(full: &Hologram, px: HogelRect) -> Hologram {
    let mut field = Vec::with_capacity((px.width * px.height) as usize);
    for j in px.y0..px.y0 + px.height {
        let row = ((j - full.y0) * full.width + px.x0 - full.x0) as usize;
        field.extend_from_slice(&full.field[row..row + px.width as usize]);
    }
    Hologram::over(px, full.wavelength_m, field)
}

/// A hologram of `lf` by `method` at one wavelength.
fn hologram(
    method: &Method,
    lf: &LightField,
    grid: &SlmGrid,
    wavelength_m: f64,
    phases: PhaseModel,
) -> Result<Hologram, ValidateError> {
    let options = method.options();
    Ok(match method.kernel {
        Kernel::Layer => cgh::layer::layers(lf, grid, wavelength_m, phases, method.layers)?,
        _ if method.precision == Precision::F32 && method.distance == Distance::Exact => {
            cgh::fast::light_field_fast(lf, grid, wavelength_m, phases, options, cgh::fast::simd())
        }
        _ => cgh::light_field(lf, grid, wavelength_m, phases, options),
    })
}

/// Render `views` of `scene`: the light field and the render time.
fn rendered(scene: &Scene, views: lightfield::Views) -> (LightField, f64) {
    let start = Instant::now();
    let lf = lightfield::render(scene, views);
    (lf, start.elapsed().as_secs_f64())
}

/// `method`'s encoded hologram of `lf` at each of the design's wavelengths: the holograms,
/// the times (render time `render_s` as given), and the pairs evaluated.
fn computed(
    design: &Design,
    lf: &LightField,
    render_s: f64,
    method: &Method,
    grid: &SlmGrid,
    phases: PhaseModel,
) -> Result<(Vec<Hologram>, Times, u64), ValidateError> {
    let start = Instant::now();
    let holograms = design
        .wavelengths_m
        .iter()
        .map(|&l| {
            Ok(encode(
                &hologram(method, lf, grid, l, phases)?,
                method.encoding,
            ))
        })
        .collect::<Result<Vec<_>, ValidateError>>()?;
    let times = Times {
        render_s,
        cgh_s: start.elapsed().as_secs_f64(),
        reconstruct_s: 0.0,
    };
    Ok((
        holograms,
        times,
        pairs(lf, method) * design.wavelengths_m.len() as u64,
    ))
}

/// The point-pixel pairs a light field's kernel evaluates.
fn pairs(lf: &LightField, method: &Method) -> u64 {
    if method.kernel == Kernel::Layer {
        return 0;
    }
    let v = &lf.views;
    let window = if method.options().window {
        v.window_px
    } else {
        v.elemental_px
    };
    let pixels = v.views.len() as u64 * (v.hogel_px.x * v.hogel_px.y) as u64;
    pixels * (window.x.min(v.elemental_px.x) * window.y.min(v.elemental_px.y)) as u64
}

/// A tile's focal stacks (one per wavelength) of holograms, reconstructed and low-passed to the
/// design's angular sampling: a Gaussian of σ = half the angle between neighbouring samples
/// (1/`sampling_per_rad`), at the focus plane's distance from the pupil. Each kernel samples the
/// surface at its own points, a grid the eye resolves (2 arcmin at 30 px/deg, against the 4 mm
/// pupil's 0.5 arcmin), so the images are compared at the resolution the design promises, not
/// at the pattern of its samples.
fn stacks(
    holograms: &[Hologram],
    grid: &SlmGrid,
    eye_relief_m: Option<f64>,
    pupil_diameter_m: f64,
    depths: &[f64],
    sampling_per_rad: f64,
) -> Result<Vec<metrics::FocalStack>, ValidateError> {
    holograms
        .iter()
        .map(|h| {
            let tile = SlmGrid {
                pixels: Grid {
                    x: h.width,
                    y: h.height,
                },
                ..*grid
            };
            let local = Hologram {
                x0: 0,
                y0: 0,
                ..h.clone()
            };
            let eye = Eye {
                pupil_diameter_m,
                pupil_centre_m: (0.0, 0.0),
                focus_depth_m: depths[0],
            };
            let views =
                reconstruct::view_stack(&local, &Setup::new(tile, eye_relief_m), &eye, depths)?;
            let pupil_to_slm = eye_relief_m.or(grid.focal_length_m).unwrap_or(0.0);
            let slices = views
                .views
                .into_iter()
                .map(|v| {
                    let sigma_m = 0.5 * (pupil_to_slm + v.focus_depth_m) / sampling_per_rad;
                    Ok(metrics::FocalSlice {
                        focus_depth_m: v.focus_depth_m,
                        image: blur(&v.image, sigma_m / v.geometry.pitch_m)?,
                    })
                })
                .collect::<Result<Vec<_>, metrics::MetricsError>>()?;
            Ok(metrics::FocalStack::new(slices)?)
        })
        .collect()
}

/// A separable Gaussian blur of σ `sigma_px` pixels (edges clamped).
fn blur(image: &metrics::Image, sigma_px: f64) -> Result<metrics::Image, metrics::MetricsError> {
    if sigma_px.is_nan() || sigma_px <= 0.3 {
        return Ok(image.clone());
    }
    let radius = (3.0 * sigma_px).ceil() as isize;
    let weights: Vec<f64> = (-radius..=radius)
        .map(|k| (-(k as f64).powi(2) / (2.0 * sigma_px * sigma_px)).exp())
        .collect();
    let total: f64 = weights.iter().sum();
    let (w, h) = (image.width(), image.height());
    let pass = |data: &[f64], along_x: bool| -> Vec<f64> {
        let mut out = vec![0.0; w * h];
        for y in 0..h {
            for x in 0..w {
                let mut acc = 0.0;
                for (k, wt) in (-radius..=radius).zip(&weights) {
                    let (sx, sy) = if along_x {
                        ((x as isize + k).clamp(0, w as isize - 1) as usize, y)
                    } else {
                        (x, (y as isize + k).clamp(0, h as isize - 1) as usize)
                    };
                    acc += wt * data[sy * w + sx];
                }
                out[y * w + x] = acc / total;
            }
        }
        out
    };
    let rows = pass(image.data(), true);
    metrics::Image::new(w, h, pass(&rows, false))
}

/// The nearest, middle and farthest depth (m behind the SLM) the light field sees.
fn depth_span(lf: &LightField) -> Option<Vec<f64>> {
    let (near, far) = (0..lf.depth.len())
        .filter(|&s| lf.depth[s].is_finite())
        .map(|s| -lf.position[s].z)
        .fold((f64::MAX, f64::MIN), |(a, b), z| (a.min(z), b.max(z)));
    (near <= far).then(|| {
        if far - near < 1e-9 {
            vec![near]
        } else {
            vec![near, 0.5 * (near + far), far]
        }
    })
}

/// Validate `plan.methods` for `design` on `scene`. `progress` is called with a short note
/// after each step (for a progress bar at the edge).
pub fn validate(
    design: &Design,
    scene: &Scene,
    plan: &Plan,
    mut progress: impl FnMut(&str),
) -> Result<Report, ValidateError> {
    if plan.methods.is_empty() {
        return Err(ValidateError::Plan {
            field: "methods",
            reason: "no method to validate".into(),
        });
    }
    if plan.sites.is_empty() || plan.tile_hogels == 0 {
        return Err(ValidateError::Plan {
            field: "tiles",
            reason: "at least one tile of at least one hogel is needed".into(),
        });
    }
    let grid = SlmGrid::of(design);
    let eye_relief_m = match grid.focal_length_m {
        None => Some(reconstruct::min_eye_relief_m(&grid, &design.wavelengths_m)),
        Some(_) => None,
    };
    let phases = plan
        .phases
        .unwrap_or(PhaseModel::Smooth { seed: plan.seed });
    let layout = lightfield::views(design, CameraLayout::Offset, None)?;
    let hogel_grid = layout.grid;
    let (hw, hh) = (layout.hogel_px.x, layout.hogel_px.y);
    let slm_px = grid.pixels.x as f64 * grid.pixels.y as f64;
    let mut reference = Vec::new();
    let mut per_method: Vec<Vec<TileScore>> = vec![Vec::new(); plan.methods.len()];
    // Methods that sample the surface alike share a reference: the first such method's index.
    let sampling = |m: &Method| {
        (
            m.kernel.layout(),
            m.kernel.tiles(),
            m.kernel == Kernel::Layer,
        )
    };
    let key: Vec<usize> = plan
        .methods
        .iter()
        .map(|m| {
            plan.methods
                .iter()
                .position(|o| sampling(o) == sampling(m))
                .expect("the method itself")
        })
        .collect();
    // Whole-SLM methods are rendered and computed once, and cropped per tile.
    let mut whole: Vec<Option<(LightField, f64)>> = (0..plan.methods.len()).map(|_| None).collect();
    let mut whole_holograms: Vec<Option<(Vec<Hologram>, Times, u64)>> =
        vec![None; plan.methods.len()];
    let mut seen = Vec::new();
    for &site in &plan.sites {
        let rect = site.rect(hogel_grid, plan.tile_hogels);
        // A small grid puts several sites on one tile: validate it once.
        if seen.contains(&rect) {
            continue;
        }
        seen.push(rect);
        let whole_tile = HogelRect {
            x0: rect.x0 * hw,
            y0: rect.y0 * hh,
            width: rect.width * hw,
            height: rect.height * hh,
        };
        let px = match plan.reference_px {
            Some(n) if n < whole_tile.width || n < whole_tile.height => {
                // The tile's corner farthest from the SLM's centre: a hogel's corner, where
                // its pixels' views differ most from its camera's, at the largest cone tilt.
                let (w, h) = (n.min(whole_tile.width), n.min(whole_tile.height));
                let right = 2 * whole_tile.x0 + whole_tile.width >= grid.pixels.x;
                let top = 2 * whole_tile.y0 + whole_tile.height <= grid.pixels.y;
                HogelRect {
                    x0: whole_tile.x0 + if right { whole_tile.width - w } else { 0 },
                    y0: whole_tile.y0 + if top { 0 } else { whole_tile.height - h },
                    width: w,
                    height: h,
                }
            }
            _ => whole_tile,
        };
        // Each method's surface samples on this tile (its light field).
        let mut tile_lf: Vec<Option<(LightField, f64)>> =
            (0..plan.methods.len()).map(|_| None).collect();
        for (m, method) in plan.methods.iter().enumerate() {
            if method.kernel.tiles() {
                let views = lightfield::views(design, method.kernel.layout(), Some(rect))?;
                tile_lf[m] = Some(rendered(scene, views));
            } else if whole[m].is_none() {
                let mut views = lightfield::views(design, method.kernel.layout(), None)?;
                if method.kernel == Kernel::Layer && views.elemental_px.x < grid.pixels.x {
                    // The layer planes are SLM-sized: render the view at least that fine.
                    let mut fine = design.clone();
                    fine.angular_sampling_per_rad *=
                        1.05 * grid.pixels.x as f64 / views.elemental_px.x as f64;
                    views = lightfield::views(&fine, method.kernel.layout(), None)?;
                }
                whole[m] = Some(rendered(scene, views));
            }
        }
        let samples_of = |m: usize| -> &LightField {
            match (&tile_lf[m], &whole[m]) {
                (Some((lf, _)), _) | (None, Some((lf, _))) => lf,
                (None, None) => unreachable!("rendered above"),
            }
        };
        // The references: every pixel of the tile's own view (rendered a band of rows at a
        // time: a tile's views all at once would not fit in memory), deciding which of each
        // sampling's points it sees (`cgh::reference`).
        let per_view = {
            let v = lightfield::views(
                design,
                CameraLayout::PixelHogels,
                Some(HogelRect {
                    height: 1,
                    width: 1,
                    ..px
                }),
            )?;
            (v.elemental_px.x * v.elemental_px.y) as usize
        };
        let band = (REFERENCE_BAND_PX / (per_view * px.width as usize)).max(1) as u32;
        let keys: Vec<usize> = (0..plan.methods.len()).filter(|&m| key[m] == m).collect();
        let mut ref_fields: Vec<Vec<Vec<num_complex::Complex64>>> =
            vec![vec![Vec::new(); design.wavelengths_m.len()]; plan.methods.len()];
        let (mut render_s, mut cgh_s, mut ref_pairs) = (0.0, 0.0, 0u64);
        let mut depth_range = (f64::MAX, f64::MIN);
        let mut y = px.y0;
        while y < px.y0 + px.height {
            let rows = band.min(px.y0 + px.height - y);
            let (lf, band_s) = rendered(
                scene,
                lightfield::views(
                    design,
                    CameraLayout::PixelHogels,
                    Some(HogelRect {
                        y0: y,
                        height: rows,
                        ..px
                    }),
                )?,
            );
            render_s += band_s;
            if let Some(d) = depth_span(&lf) {
                depth_range = (depth_range.0.min(d[0]), depth_range.1.max(d[d.len() - 1]));
            }
            let start = Instant::now();
            for &k in &keys {
                let (fields, pairs) = cgh::reference::reference(
                    samples_of(k),
                    &lf,
                    &grid,
                    &design.wavelengths_m,
                    phases,
                )
                .expect("the tile's pixels lie in the method's hogels");
                for (acc, f) in ref_fields[k].iter_mut().zip(fields) {
                    acc.extend(f);
                }
                ref_pairs += pairs;
            }
            cgh_s += start.elapsed().as_secs_f64();
            y += rows;
        }
        let depths = match &plan.focus_depths_m {
            Some(d) => d.clone(),
            None if depth_range.0 > depth_range.1 => continue, // nothing visible on this tile
            None if depth_range.1 - depth_range.0 < 1e-9 => vec![depth_range.0],
            None => vec![
                depth_range.0,
                0.5 * (depth_range.0 + depth_range.1),
                depth_range.1,
            ],
        };
        // The reference and every candidate are seen by the same eye at the same depths.
        let stack = |holograms: &[Hologram]| {
            stacks(
                holograms,
                &grid,
                eye_relief_m,
                plan.pupil_diameter_m,
                &depths,
                design.angular_sampling_per_rad,
            )
        };
        let start = Instant::now();
        let mut ref_stacks: Vec<Option<Vec<metrics::FocalStack>>> =
            (0..plan.methods.len()).map(|_| None).collect();
        for &k in &keys {
            let holograms: Vec<Hologram> = std::mem::take(&mut ref_fields[k])
                .into_iter()
                .zip(&design.wavelengths_m)
                .map(|(field, &l)| Hologram::over(px, l, field))
                .collect();
            ref_stacks[k] = Some(stack(&holograms)?);
        }
        let reconstruct_s = start.elapsed().as_secs_f64();
        reference.push(TileScore {
            site,
            rect: [rect.x0, rect.y0, rect.width, rect.height],
            depths: Vec::new(),
            worst_psnr_db: f64::INFINITY,
            worst_ssim: 1.0,
            times: Times {
                render_s,
                cgh_s,
                reconstruct_s,
            },
            pairs: ref_pairs,
        });
        progress(&format!("reference, {site:?}"));
        for (m, method) in plan.methods.iter().enumerate() {
            let (holograms, mut times, pair_count) = if let Some((lf, render_s)) = &tile_lf[m] {
                computed(design, lf, *render_s, method, &grid, phases)?
            } else {
                if whole_holograms[m].is_none() {
                    let (lf, render_s) = whole[m].as_ref().expect("rendered above");
                    whole_holograms[m] =
                        Some(computed(design, lf, *render_s, method, &grid, phases)?);
                }
                let (full, times, count) = whole_holograms[m].as_ref().expect("computed above");
                // Per tile, its share of the whole computation.
                let share = px.width as f64 * px.height as f64 / slm_px;
                (
                    full.iter().map(|h| crop(h, px)).collect(),
                    Times {
                        render_s: times.render_s * share,
                        cgh_s: times.cgh_s * share,
                        reconstruct_s: 0.0,
                    },
                    (*count as f64 * share) as u64,
                )
            };
            // Measured on the same pixels as the reference.
            let holograms: Vec<Hologram> = if method.kernel.tiles() && px != whole_tile {
                holograms.iter().map(|h| crop(h, px)).collect()
            } else {
                holograms
            };
            let start = Instant::now();
            let candidate = stack(&holograms)?;
            times.reconstruct_s = start.elapsed().as_secs_f64();
            let mut scores = Vec::new();
            let (mut worst_psnr, mut worst_ssim) = (f64::INFINITY, f64::INFINITY);
            let ref_stack = ref_stacks[key[m]].as_ref().expect("computed above");
            for ((c, r), &l) in candidate.iter().zip(ref_stack).zip(&design.wavelengths_m) {
                // No light of the scene reaches the pupil from these pixels in the reference
                // (their cones miss the scene): there is no image to compare, and the
                // candidate must be dark too; light where the reference has none fails at
                // 0 dB.
                if r.max() <= 0.0 {
                    if c.max() > 0.0 {
                        worst_psnr = worst_psnr.min(0.0);
                        worst_ssim = worst_ssim.min(0.0);
                    }
                    continue;
                }
                // A candidate that shows nothing has no gain to fit: it is compared as it is
                // (and fails unless the reference is dark too).
                let options = CompareOptions {
                    gain: if c.max() > 0.0 {
                        metrics::Gain::LeastSquares
                    } else {
                        metrics::Gain::AsIs
                    },
                    ..CompareOptions::default()
                };
                let cmp = metrics::compare_focal_stacks(c, r, options)?;
                for d in &cmp.per_depth {
                    worst_psnr = worst_psnr.min(d.psnr_db);
                    worst_ssim = worst_ssim.min(d.ssim);
                }
                scores.push(WavelengthScore {
                    wavelength_nm: l * 1e9,
                    per_depth: cmp.per_depth,
                });
            }
            per_method[m].push(TileScore {
                site,
                rect: [rect.x0, rect.y0, rect.width, rect.height],
                depths: scores,
                worst_psnr_db: worst_psnr,
                worst_ssim,
                times,
                pairs: pair_count,
            });
            progress(&format!("{}, {site:?}", method.label()));
        }
    }
    if reference.is_empty() {
        return Err(ValidateError::Plan {
            field: "scene",
            reason: "no tile sees any of the scene; fit it to the viewing volume (--fit)".into(),
        });
    }
    let hogels = hogel_grid.x as f64 * hogel_grid.y as f64;
    let methods: Vec<MethodScore> = plan
        .methods
        .iter()
        .zip(per_method)
        .map(|(method, tiles)| {
            let worst_psnr_db = tiles
                .iter()
                .map(|t| t.worst_psnr_db)
                .fold(f64::INFINITY, f64::min);
            let worst_ssim = tiles.iter().map(|t| t.worst_ssim).fold(1.0, f64::min);
            let (tile_px, tile_hogels, render, cgh_s, pair_count) =
                tiles
                    .iter()
                    .fold((0.0, 0.0, 0.0, 0.0, 0u64), |(p, h, r, c, n), t| {
                        let (w, ht) = (t.rect[2] as f64, t.rect[3] as f64);
                        (
                            p + w * ht * (hw * hh) as f64,
                            h + w * ht,
                            r + t.times.render_s,
                            c + t.times.cgh_s,
                            n + t.pairs,
                        )
                    });
            let frame_s = if method.kernel.tiles() {
                render / tile_hogels * hogels + cgh_s / tile_px * slm_px
            } else {
                // Whole-SLM methods were timed on the whole SLM.
                (render + cgh_s) / tile_px * slm_px
            };
            MethodScore {
                method: *method,
                label: method.label(),
                passed: worst_psnr_db >= plan.tolerance_psnr_db,
                worst_psnr_db,
                worst_ssim,
                pairs_per_s: if cgh_s > 0.0 {
                    pair_count as f64 / cgh_s
                } else {
                    0.0
                },
                // The wavelengths computed are the frame's: RGB when the design has three.
                frame_s: frame_s * 3.0 / design.wavelengths_m.len() as f64,
                tiles,
            }
        })
        .collect();
    let passed = methods.iter().all(|m| m.passed);
    Ok(Report {
        design: design.name.clone(),
        scene: scene.name.clone(),
        tolerance_psnr_db: plan.tolerance_psnr_db,
        comparison: format!(
            "focal stacks through a {:.1} mm pupil at the eye box centre, against the reference \
             kernel on each method's own surface samples (every pixel summing the samples its \
             own view sees in its cone, plus the surface only it sees; exact distance, f64), \
             with the same smooth surface-anchored initial phases (seed {}); one least-squares \
             gain per stack",
            plan.pupil_diameter_m * 1e3,
            plan.seed
        ),
        tiles: format!(
            "{} tiles of {}x{} hogels ({}x{} px) at {} of the SLM; the sites span on-axis to \
             the largest offsets along x, y and the diagonal, where the kernels' \
             position-dependent errors (cone tilt, off-axis angle) are largest, and the SLM's \
             mirror symmetry repeats them at the other edges and corners; sites that fall on \
             the same tile of a small grid are validated once",
            reference.len(),
            plan.tile_hogels.min(hogel_grid.x),
            plan.tile_hogels.min(hogel_grid.y),
            plan.tile_hogels.min(hogel_grid.x) * hw,
            plan.tile_hogels.min(hogel_grid.y) * hh,
            reference
                .iter()
                .map(|t| site_name(t.site))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        reference,
        methods,
        passed,
    })
}
