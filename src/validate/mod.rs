//! Validation of a candidate design against a reference built from the scene alone
//! (`shared/VALIDATION.md`): the eye's ideal image of the diffuse scene, through the same SLM
//! pixels and pupils, against each candidate's expected (speckle-free) intensity computed with
//! its own kernel. [`validate`] reads as the steps: where to look (the crop, the pupils, the
//! depths), the reference, then each method through the pipeline, its classes reconstructed and
//! compared.
//!
//! **Where.** One crop of the SLM per site ([`Site`]: the centre, where the eye-box centre sees
//! the scene's largest depth step, the edges, the corner), square, as wide as the pupil's
//! footprint on the SLM at the scene's farthest depth (D·z/(z_p + z), z_p the pupil plane's
//! distance: light from a point reaches the pupil through that much of the SLM), centred on the
//! four-hogel corner nearest the site that every candidate's hogel grid shares (nested grids
//! share the coarse grid's corners), so seams and eq. 16's occlusion error are inside it. Every
//! candidate is computed on these pixels and reconstructed as an SLM of their own (the crop's
//! frame): under a plane wave the pupils move with the crop, under a converging wave they keep
//! their world position and the image is moved ([`Context::image_shift_m`]), so that, in the
//! world frame, they sit where the report says. Pupils at the eye-box centre and toward its
//! edge along x and along y. A site is skipped, with its reason, when the eye-box centre sees
//! nothing of the scene through it or its crop is another site's.
//!
//! **Reference.** [`ideal`]: incoherent imaging of the scene through the crop and the pupil,
//! nothing of any candidate in it; its convergence is the PSNR between two pupil samplings, and
//! its `id` a hash of its images, equal for every candidate.
//!
//! **Candidates.** [`expected`]: the method renders its light field for the crop, runs its own
//! kernel once per class of samples whose images do not overlap, and the reconstructed
//! intensities are added: the average over the diffuse surface's random phases. The classes'
//! residual cross terms are measured against a second, finer partition, through the eye-box
//! centre at the longest wavelength. Single draws of the random phases give the speckle
//! contrast of one frame and, averaged ([`Plan::draws`]), an independent check of the classes.
//!
//! **Comparison.** Both sides are blurred by one Gaussian of the eye's acuity (FWHM
//! `acuity_arcmin`, the same for every candidate), one least-squares gain per focal stack is
//! fitted, and PSNR and SSIM are taken per depth inside the part of the image the reference
//! lights (above 1% of its peak, grown by a tenth: [`lit`]), the same for every candidate, so
//! that the window's dark margin does not dilute the error; the worst over wavelengths, depths
//! and pupils is the method's score.
//!
//! **Extrapolation.** The time per RGB frame of the whole SLM: plain runs of the method on the
//! crop (not the classes), repeated for at least [`Plan::timing_s`] and three runs, their
//! median hologram time per pixel times the SLM's pixels, summed over its wavelengths, plus
//! the median render time per hogel times its hogels.

pub mod exact;
pub mod expected;
pub mod ideal;
pub mod options;
pub mod pictures;

use std::time::Instant;

use nalgebra::{Point3, Vector2};
use serde::Serialize;

use crate::cgh::encode::Encoding;
use crate::cgh::method::Method;
use crate::cgh::{Hologram, PhaseModel, SlmGrid};
use crate::display::design::Grid;
use crate::display::layout::projection;
use crate::display::{Design, DesignSpec};
use crate::lightfield::raster::{self, Target};
use crate::lightfield::{self, HogelRect};
use crate::metrics::{self, CompareOptions, DepthScore};
use crate::pipeline;
use crate::reconstruct::{self, Eye, ImageGeometry, Setup};
use crate::scene::{Scene, Triangle};
use expected::{Look, Partition, Split};

/// Where on the SLM a compared crop sits. Each is centred on the four-hogel corner every
/// candidate's grid shares nearest its point, and kept on the SLM.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Site {
    /// The SLM's centre.
    Centre,
    /// Where the eye-box centre sees the scene's largest depth step (a near surface's edge
    /// over a far one): occlusion errors show there first.
    Discontinuity,
    /// The middle of the right edge (the largest offset along x).
    RightEdge,
    /// The middle of the top edge (the largest offset along y).
    TopEdge,
    /// The top-right corner (the largest offset).
    Corner,
}

impl Site {
    /// All five, in order.
    pub const ALL: [Site; 5] = [
        Site::Centre,
        Site::Discontinuity,
        Site::RightEdge,
        Site::TopEdge,
        Site::Corner,
    ];

    /// Its name in reports and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Site::Centre => "centre",
            Site::Discontinuity => "discontinuity",
            Site::RightEdge => "right-edge",
            Site::TopEdge => "top-edge",
            Site::Corner => "corner",
        }
    }
}

impl std::str::FromStr for Site {
    type Err = String;

    fn from_str(s: &str) -> Result<Site, String> {
        if s == "center" {
            return Ok(Site::Centre);
        }
        Site::ALL
            .into_iter()
            .find(|x| x.name() == s)
            .ok_or_else(|| {
                format!("'{s}' is not centre, discontinuity, right-edge, top-edge or corner")
            })
    }
}

/// What a validation runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The methods under test.
    pub methods: Vec<Method>,
    /// A candidate passes when its PSNR against the reference is at least this at every
    /// focus depth, wavelength and pupil (dB).
    pub tolerance_psnr_db: f64,
    /// Kept for configurations written before the crop was set by the pupil's footprint; not
    /// used by the validation.
    pub tile_hogels: u32,
    /// The sites to compare (the centre always is): each one reference and one more
    /// validation of every candidate; a site is skipped, with its reason, when the eye-box
    /// centre sees none of the scene through it or it holds the same pixels as one before it.
    pub sites: Vec<Site>,
    /// The eye's pupil diameter (m).
    pub pupil_diameter_m: f64,
    /// Focus depths (m behind the SLM); `None`: the nearest, middle and farthest depth of the
    /// scene the eye-box centre sees through the crop.
    pub focus_depths_m: Option<Vec<f64>>,
    /// Seed of the initial phases.
    pub seed: u64,
    /// The initial phases: independent random phases per surface point with `seed`
    /// ([`PhaseModel::Random`], the paper's diffuse surface) unless given.
    pub phases: Option<PhaseModel>,
    /// The crop's side in pixels; `None`: the pupil's footprint at the scene's far depth.
    pub reference_px: Option<u32>,
    /// The eye's acuity: the FWHM of the Gaussian both sides are blurred by (arcmin).
    pub acuity_arcmin: f64,
    /// The ideal image's pupil sampling: cells across the pupil's diameter.
    pub pupil_samples: u32,
    /// Centre the crop on a multiple of these pixels too (a hogel corner that several designs'
    /// grids share, so that they are compared on the same pixels against one reference);
    /// `None`: the methods' own grids only.
    pub align_px: Option<(u32, u32)>,
    /// Also measure each light-field method's error budget ([`BudgetEntry`]): one full
    /// validation per approximation switched off.
    pub budget: bool,
    /// Also check each candidate's expected intensity against the mean of this many
    /// single-draw intensities (random phases with seeds `seed + 1`, …), an estimate that
    /// shares nothing with the classes but the kernel; 0: only the one draw the speckle
    /// contrast is taken from ([`Draws`]).
    pub draws: u32,
    /// Each method's time is the median of repeated plain runs (render, then hologram) that
    /// last at least this long in all, and at least three of them (s); 0: one run.
    pub timing_s: f64,
    /// Also build the reference hologram ([`exact`]) with emitters this many image pixels
    /// apart, and report it against the ideal image ([`IdealRecord`]); `None`: not built.
    pub hologram_spacing_px: Option<f64>,
}

impl Plan {
    /// The initial phases: [`PhaseModel::Random`] with the seed unless given.
    pub fn phases(&self) -> PhaseModel {
        self.phases
            .unwrap_or(PhaseModel::Random { seed: self.seed })
    }
}

impl Default for Plan {
    fn default() -> Self {
        Plan {
            methods: vec![Method::paper()],
            tolerance_psnr_db: 30.0,
            tile_hogels: 1,
            sites: vec![Site::Centre, Site::Discontinuity],
            pupil_diameter_m: reconstruct::DEFAULT_PUPIL_DIAMETER_M,
            focus_depths_m: None,
            seed: 1,
            phases: None,
            reference_px: None,
            acuity_arcmin: 1.0,
            pupil_samples: 16,
            align_px: None,
            budget: false,
            draws: 0,
            timing_s: 1.0,
            hologram_spacing_px: None,
        }
    }
}

/// A validation as a user asks for it: the design's spec, the scene (a built-in name or an OBJ
/// path, loaded at the edge) and the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// The design spec.
    pub spec: DesignSpec,
    /// The scene's name or path.
    pub scene: String,
    /// Scale and place the scene in the design's viewing volume.
    pub fit: bool,
    /// What to run.
    pub plan: Plan,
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

/// One method through one pupil, all wavelengths.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TileScore {
    /// Where on the SLM.
    pub site: Site,
    /// The pupil's centre, world frame (mm).
    pub pupil_mm: [f64; 2],
    /// The compared pixels [x0, y0, width, height].
    pub rect: [u32; 4],
    /// Per wavelength and depth.
    pub depths: Vec<WavelengthScore>,
    /// The worst PSNR over wavelengths and depths (dB; infinite when identical).
    #[serde(with = "metrics::db_serde")]
    pub worst_psnr_db: f64,
    /// The lowest SSIM.
    pub worst_ssim: f64,
    /// Time per stage (the method's, shared by its pupils).
    pub times: Times,
    /// Point-pixel pairs of one plain run (the light-field kernels; 0 for the layer kernel and
    /// the stereograms).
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

/// One method over all pupils.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodScore {
    /// The method.
    pub method: Method,
    /// Its label.
    pub label: String,
    /// Per pupil.
    pub tiles: Vec<TileScore>,
    /// The worst PSNR over pupils (dB).
    #[serde(with = "metrics::db_serde")]
    pub worst_psnr_db: f64,
    /// The lowest SSIM over pupils.
    pub worst_ssim: f64,
    /// Whether the worst PSNR meets the tolerance, with the expected intensity accurate to
    /// 10 dB beyond it (`subsets_agree_db`).
    pub passed: bool,
    /// Hologram pairs per second of the plain run.
    pub pairs_per_s: f64,
    /// Seconds per RGB frame of the whole SLM, render plus hologram: measured on whole frames
    /// for the FFT methods (`frame_measured`), else extrapolated from the crop's plain runs.
    /// A design with fewer than three wavelengths has its time scaled to three.
    pub frame_s: f64,
    /// Whether `frame_s` was measured on whole frames ([`pipeline::frame`], the median of
    /// frames repeated for [`Plan::timing_s`], at least one): the stereograms and OLAS,
    /// whose frames take seconds.
    pub frame_measured: bool,
    /// Its phase model: `sample` (independent per light-field sample), `surface` (one per
    /// surface cell, shared by the views that see it), `smooth` or `zero`
    /// ([`crate::cgh::method::PhaseSetting`]).
    pub phase: &'static str,
    /// The surface cell's angle from the SLM's centre (`surface` only), arcmin.
    pub phase_cell_arcmin: Option<f64>,
    /// Classes of samples its expected intensity was computed with.
    pub subsets: u32,
    /// PSNR of the scored expected intensity against one from twice the angular classes
    /// (through the eye-box centre, at the longest wavelength, whose spots overlap most): the
    /// accuracy of the expected intensity (dB).
    #[serde(with = "metrics::db_serde")]
    pub subsets_agree_db: f64,
    /// Its images through the first pupil (the eye-box centre), per wavelength, per depth,
    /// acuity-blurred, its fitted gain applied: what [`Report::pictures`] shows.
    #[serde(skip)]
    pub images: Vec<Vec<metrics::Image>>,
    /// The same at each further site ([`Report::site_pictures`]).
    #[serde(skip)]
    pub site_images: Vec<Vec<Vec<metrics::Image>>>,
    /// Its error budget, where asked for ([`Plan::budget`]) and the kernel has one.
    pub budget: Vec<BudgetEntry>,
    /// Single draws of its random phases, through the eye-box centre at the longest
    /// wavelength.
    pub draws: Draws,
}

impl MethodScore {
    /// Add the same method's score at another site: its pupils join the tiles, the worst
    /// scores and the residual are taken over both, and it passes only if both do. Time,
    /// draws, pictures and budget stay this one's (the centre's).
    fn join(&mut self, other: MethodScore) {
        self.worst_psnr_db = self.worst_psnr_db.min(other.worst_psnr_db);
        self.worst_ssim = self.worst_ssim.min(other.worst_ssim);
        self.passed &= other.passed;
        self.subsets = self.subsets.max(other.subsets);
        self.subsets_agree_db = self.subsets_agree_db.min(other.subsets_agree_db);
        self.tiles.extend(other.tiles);
        self.site_images.push(other.images);
    }
}

/// What single draws of the random phases show beside the expected intensity: each draw is
/// the whole light field at once (the hogel classes still added as intensities, as in the
/// expected intensity), with random phases of its own seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Draws {
    /// How many draws were averaged ([`Plan::draws`]; at least the one of the contrast).
    pub count: u32,
    /// The speckle contrast of one draw: the RMS of its acuity-blurred intensity over the
    /// expected one, less 1, where the expected intensity exceeds a tenth of its peak (the
    /// draw scaled to the same mean). What one frame shows the eye; not scored.
    pub speckle_contrast: f64,
    /// PSNR of the mean of the draws against the expected intensity, inside the reference's
    /// lit region; `None` for one draw. The mean's own speckle falls as 1/√count, so this
    /// rises with the count until it reaches the classes' error.
    pub mean_agrees_db: Option<f64>,
}

/// One line of an error budget: the method validated again against the same reference with
/// one of its approximations switched off, so that what each costs can be read off.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BudgetEntry {
    /// What was switched off, in words.
    pub switched_off: String,
    /// The method that ran instead (its label; the angular sampling is the design's).
    pub label: String,
    /// Its worst PSNR against the reference (dB), when it ran.
    pub worst_psnr_db: Option<f64>,
    /// How much better than the method as it is (dB), when it ran.
    pub gain_db: Option<f64>,
    /// Why it did not run.
    pub why_not: Option<String>,
}

/// The reference every candidate is compared with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceRecord {
    /// What it is, in words.
    pub form: String,
    /// A hash of its images (hex): equal for every candidate and every run on the same design,
    /// scene, crop, pupils and depths.
    pub id: String,
    /// PSNR between the reference at its pupil sampling and at half of it (dB).
    #[serde(with = "metrics::db_serde")]
    pub converged_db: f64,
    /// Pupil cells across the diameter.
    pub pupil_samples: u32,
    /// Pupil points per mm² of pupil.
    pub samples_per_mm2: f64,
    /// Seconds it took (both samplings, all pupils, wavelengths and depths).
    pub seconds: f64,
}

/// The reference hologram ([`exact`]) against the ideal image: the display's own limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IdealRecord {
    /// The worst PSNR of the reference hologram's expected image against the ideal image,
    /// over sites, pupils, wavelengths and depths (dB), compared as a candidate is.
    #[serde(with = "metrics::db_serde")]
    pub psnr_db: f64,
    /// The lowest SSIM of the same.
    pub ssim: f64,
    /// What the reference hologram is, in words.
    pub form: String,
    /// PSNR between the reference hologram at its emitter spacing and at half its density (√2 times the spacing; dB).
    #[serde(with = "metrics::db_serde")]
    pub converged_db: f64,
    /// The emitters' spacing, image pixels.
    pub spacing_px: f64,
    /// Emitters (at the spacing, all sites).
    pub emitters: usize,
    /// Classes (holograms reconstructed) at the spacing, all sites.
    pub classes: usize,
    /// Emitter-pixel pairs summed, both spacings, all wavelengths.
    pub pairs: u64,
    /// Seconds, both spacings.
    pub seconds: f64,
}

/// A site asked for: where, what it holds, and whether it was compared.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SiteRecord {
    /// Which.
    pub site: Site,
    /// The compared pixels [x0, y0, width, height] (empty when not compared).
    pub pixels: Vec<u32>,
    /// Per method (by label): the four-hogel corners of its grid inside the pixels.
    pub hogel_corners: Vec<(String, u32)>,
    /// The pupils' centres, world frame (mm).
    pub pupils_mm: Vec<[f64; 2]>,
    /// The focus depths (mm behind the SLM).
    pub depths_mm: Vec<f64>,
    /// Whether it was compared.
    pub compared: bool,
    /// Why not, when not.
    pub why_not: Option<String>,
}

impl SiteRecord {
    /// A site not compared, and why.
    fn skipped(site: Site, why: String) -> SiteRecord {
        SiteRecord {
            site,
            pixels: Vec::new(),
            hogel_corners: Vec::new(),
            pupils_mm: Vec::new(),
            depths_mm: Vec::new(),
            compared: false,
            why_not: Some(why),
        }
    }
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
    /// Where, in words.
    pub tiles: String,
    /// The initial phases' model.
    pub phases: String,
    /// The acuity filter's FWHM (arcmin).
    pub acuity_arcmin: f64,
    /// The reference.
    pub reference: ReferenceRecord,
    /// The reference hologram against the ideal image (the reference), when it was built.
    pub ideal: Option<IdealRecord>,
    /// The sites asked for.
    pub sites: Vec<SiteRecord>,
    /// The methods.
    pub methods: Vec<MethodScore>,
    /// All methods passed.
    pub passed: bool,
    /// What the eye-box centre saw at the first site, for pictures ([`pictures`]).
    #[serde(skip)]
    pub pictures: pictures::Pictures,
    /// The same at each further compared site, with its name.
    #[serde(skip)]
    pub site_pictures: Vec<(Site, pictures::Pictures)>,
}

impl Report {
    /// Its methods as picture columns at the first site, named by their labels.
    pub fn columns(&self) -> Vec<pictures::Column<'_>> {
        self.methods
            .iter()
            .map(|m| pictures::Column {
                name: &m.label,
                psnr_db: m.worst_psnr_db,
                images: &m.images,
            })
            .collect()
    }

    /// The same at further site `k` (of [`Report::site_pictures`]), each with its worst PSNR
    /// there.
    pub fn site_columns(&self, k: usize) -> Vec<pictures::Column<'_>> {
        let site = self.site_pictures[k].0;
        self.methods
            .iter()
            .map(|m| pictures::Column {
                name: &m.label,
                psnr_db: m
                    .tiles
                    .iter()
                    .filter(|t| t.site == site)
                    .map(|t| t.worst_psnr_db)
                    .fold(f64::INFINITY, f64::min),
                images: &m.site_images[k],
            })
            .collect()
    }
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
    /// A refusal of the method's pipeline (render, layer propagation, pixels).
    #[error(transparent)]
    Pipeline(#[from] pipeline::PipelineError),
    /// Bad plan.
    #[error("{field}: {reason}")]
    Plan {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The reference does not agree with itself at half its sampling well enough to rank.
    #[error(
        "pupil_samples: the reference has not converged: {converged_db:.1} dB between {samples} and {half} pupil cells across, and ranking candidates at a {tolerance_db} dB tolerance needs {needed_db} dB; raise --pupil-samples"
    )]
    NotConverged {
        /// The agreement (dB).
        converged_db: f64,
        /// What it must reach.
        needed_db: f64,
        /// The tolerance.
        tolerance_db: f64,
        /// The sampling.
        samples: u32,
        /// Half of it.
        half: u32,
    },
}

/// Where a validation looks: shared by the reference and every candidate.
struct Context<'a> {
    design: &'a Design,
    scene: &'a Scene,
    triangles: Vec<Triangle>,
    plan: &'a Plan,
    grid: SlmGrid,
    /// The pupil plane's z: the eye relief under a plane wave, d_F under a converging wave.
    pupil_z_m: f64,
    /// The eye relief to reconstruct with (`None` under a converging wave).
    eye_relief_m: Option<f64>,
    phases: PhaseModel,
    /// Which site.
    site: Site,
    /// The compared pixels.
    crop: HogelRect,
    /// World position of the crop's frame origin: world = crop frame + offset (m).
    offset_m: (f64, f64),
    /// The eyes' world positions less this are their positions in the crop's frame.
    eye_shift_m: (f64, f64),
    /// The pupils' centres, world frame (m).
    pupils_m: Vec<(f64, f64)>,
    /// The scene's nearest and farthest depth seen through the crop (m).
    depth_range_m: (f64, f64),
    depths_m: Vec<f64>,
    /// The image grids of every pupil, wavelength and depth ([`Context::image_grids`]), made
    /// once: the reference, each candidate and the pictures share them.
    grids: ImageGrids,
}

/// Where a reference was made: the crop, the pupils (world, m), the depths (m), the
/// wavelengths (m).
type Key = (HogelRect, Vec<(f64, f64)>, Vec<f64>, Vec<f64>);

/// The reference hologram's images (per pupil, wavelength and depth), its emitters, classes
/// and emitter-pixel pairs.
type HologramImages = (Vec<Vec<Vec<metrics::Image>>>, usize, usize, u64);

/// Per pupil, per wavelength, per depth: an image's grid (crop frame) and side.
type ImageGrids = Vec<Vec<Vec<(ImageGeometry, usize)>>>;

/// The reference of one design's crop, pupils and depths: per pupil, per wavelength, its
/// acuity-blurred focal stack, and its record. It depends on the scene, the display and the
/// eye, not on any candidate: one serves every candidate whose design shares the crop
/// ([`Plan::align_px`]).
#[derive(Debug, Clone)]
pub struct Reference {
    /// Per compared site, in the order of the report's sites.
    sites: Vec<SiteReference>,
    /// Its record.
    pub record: ReferenceRecord,
}

/// The reference at one site.
#[derive(Debug, Clone)]
struct SiteReference {
    stacks: Vec<Vec<metrics::FocalStack>>,
    /// Where it was made: the crop, the pupils (world, m), the depths (m), the wavelengths (m).
    key: Key,
}

impl Reference {
    /// The first site's compared pixels, and how many pupils and depths.
    pub fn site(&self) -> (HogelRect, usize, usize) {
        let k = &self.sites[0].key;
        (k.0, k.1.len(), k.2.len())
    }
}

impl<'a> Context<'a> {
    /// The centre site.
    fn new(design: &'a Design, scene: &'a Scene, plan: &'a Plan) -> Result<Self, ValidateError> {
        Self::at(design, scene, plan, Site::Centre)
    }

    /// Where `site` looks. A site that cannot be compared fails with a [`ValidateError::Plan`]
    /// on `scene` (the eye-box centre sees none of the scene through it) or `sites` (no depth
    /// step to look at).
    fn at(
        design: &'a Design,
        scene: &'a Scene,
        plan: &'a Plan,
        site: Site,
    ) -> Result<Self, ValidateError> {
        let bad = |field, reason: &str| ValidateError::Plan {
            field,
            reason: reason.into(),
        };
        if plan.methods.is_empty() {
            return Err(bad("methods", "no method to validate"));
        }
        if !(plan.acuity_arcmin.is_finite() && plan.acuity_arcmin >= 0.0) {
            return Err(bad("acuity_arcmin", "must be a non-negative angle"));
        }
        if let Some(px) = plan.hologram_spacing_px
            && !(px.is_finite() && (0.25..=16.0).contains(&px))
        {
            return Err(bad(
                "hologram_spacing_px",
                "must be from 0.25 to 16 image pixels",
            ));
        }
        if !(2..=256).contains(&plan.pupil_samples) {
            return Err(bad("pupil_samples", "must be from 2 to 256 cells across"));
        }
        if plan.reference_px == Some(0) {
            return Err(bad("reference_px", "must be at least 1 pixel"));
        }
        if !(plan.pupil_diameter_m > 0.0 && plan.pupil_diameter_m <= 0.1) {
            return Err(bad(
                "pupil_mm",
                "must be an eye's pupil: above 0 and at most 100 mm",
            ));
        }
        if !plan.tolerance_psnr_db.is_finite() {
            return Err(bad("tolerance_db", "must be a number of dB"));
        }
        if !(plan.timing_s.is_finite() && (0.0..=600.0).contains(&plan.timing_s)) {
            return Err(bad("timing_s", "must be from 0 to 600 s"));
        }
        let grid = SlmGrid::of(design);
        let (pupil_z_m, eye_relief_m) = match grid.focal_length_m {
            None => {
                let d = reconstruct::min_eye_relief_m(&grid, &design.wavelengths_m);
                (d, Some(d))
            }
            Some(f) => (f, None),
        };
        let far_bound = scene
            .bounds()
            .map(|b| b.depth_range()[1])
            .ok_or_else(|| bad("scene", "is empty"))?;
        let d = plan.pupil_diameter_m;
        let footprint_px =
            (d * far_bound.max(0.0) / (pupil_z_m + far_bound.max(0.0)) / grid.pitch_m).ceil();
        let side = plan
            .reference_px
            .unwrap_or((footprint_px as u32).max(8).next_multiple_of(2));
        let triangles = scene.triangles();
        let (nx, ny) = (grid.pixels.x as f64, grid.pixels.y as f64);
        let target = match site {
            Site::Centre => (0.5 * nx, 0.5 * ny),
            Site::RightEdge => (nx, 0.5 * ny),
            Site::TopEdge => (0.5 * nx, 0.0),
            Site::Corner => (nx, 0.0),
            Site::Discontinuity => depth_step_px(scene, &triangles, &grid, pupil_z_m, design)
                .ok_or_else(|| {
                    bad(
                        "sites",
                        "the eye-box centre sees no depth step of the scene on the SLM",
                    )
                })?,
        };
        let crop = crop_near(
            design,
            plan,
            &grid,
            side,
            target,
            site == Site::Discontinuity,
        );
        let slm_centre = grid.pixel_center(crop.x0, crop.y0);
        let local_centre = expected::crop_grid(&grid, crop).pixel_center(0, 0);
        let offset_m = (slm_centre.x - local_centre.x, slm_centre.y - local_centre.y);
        // A plane wave carries the crop and the eye together: in the crop's frame the eye
        // sits at its world position less the crop's. A converging wave's pupil plane is the
        // Fourier plane of the whole SLM: a crop's light reaches the pupil plane where the
        // whole SLM's would (its frequencies are the same wherever it sits), so the eye keeps
        // its world position and only the image moves ([`Context::image_shift_m`]).
        let eye_shift_m = match grid.focal_length_m {
            None => offset_m,
            Some(_) => (0.0, 0.0),
        };
        let pupils_m = pupils(design, &grid, pupil_z_m, d, eye_shift_m);
        let mut cx = Context {
            design,
            scene,
            triangles,
            plan,
            site,
            grid,
            pupil_z_m,
            eye_relief_m,
            phases: plan.phases(),
            crop,
            offset_m,
            eye_shift_m,
            pupils_m,
            depth_range_m: (0.0, 0.0),
            depths_m: Vec::new(),
            grids: Vec::new(),
        };
        cx.depth_range_m = cx
            .seen_depths()
            .ok_or_else(|| bad("scene", "the eye-box centre sees none of the scene through the compared pixels; fit it to the viewing volume (--fit)"))?;
        cx.depths_m = match &plan.focus_depths_m {
            Some(d) => d.clone(),
            None => cx.focus_depths(),
        };
        cx.grids = cx.image_grids()?;
        Ok(cx)
    }

    /// The focus depths: the middle of the scene's depth range when all of it lies within one
    /// depth of field (defocus blur under the acuity from the middle, D·|1/L₁ − 1/L₂| at most
    /// one acuity over the range, L the distances from the pupil), else its nearest, middle
    /// and farthest depth.
    fn focus_depths(&self) -> Vec<f64> {
        let (near, far) = self.depth_range_m;
        let acuity_rad = (self.plan.acuity_arcmin / 60.0).to_radians();
        let z = self.pupil_z_m;
        let blur = self.plan.pupil_diameter_m * (1.0 / (z + near) - 1.0 / (z + far));
        if blur <= acuity_rad {
            vec![0.5 * (near + far)]
        } else {
            vec![near, 0.5 * (near + far), far]
        }
    }

    /// The nearest and farthest depth the eye-box centre sees through the crop.
    fn seen_depths(&self) -> Option<(f64, f64)> {
        let a = ideal::Aperture::of_pixels(
            &self.grid,
            self.crop.x0,
            self.crop.y0,
            self.crop.width,
            self.crop.height,
        );
        let n = 128;
        let (depth, position) = eye_centre_view(
            self.scene,
            &self.triangles,
            &a,
            self.pupil_z_m,
            self.design,
            n,
            n,
        );
        let (near, far) = (0..n * n)
            .filter(|&k| depth[k].is_finite() && position[k].z < 0.0)
            .map(|k| -position[k].z)
            .fold((f64::MAX, f64::MIN), |(a, b), z| (a.min(z), b.max(z)));
        (near <= far).then_some((near, far))
    }

    /// The pupil-plane window's least reach: 1.5× the SLM-plane width of the light the crop
    /// sends to the pupil from the farthest depth (the crop plus the pupil's shadow,
    /// D·z/(z_p + z)), halved: the image window then holds that light with room for its
    /// diffraction spread.
    fn reach_m(&self) -> f64 {
        let far = self.depth_range_m.1;
        let width = self.crop.width.max(self.crop.height) as f64 * self.grid.pitch_m
            + self.plan.pupil_diameter_m * far / (self.pupil_z_m + far);
        0.75 * width
    }

    /// World position less crop-frame position of an image point on the focus plane at
    /// `depth_m`. A plane wave: the crop's offset. A converging wave: in the crop's frame the
    /// crop's light heads for the eye as if the crop sat on the axis, turned by the crop's
    /// offset o over d_F from the direction it really takes (the converging wave about the
    /// true axis is the one about the crop's centre times a tilt exp(−2πi·o·x/(λ·d_F))), so
    /// the image seen at distance d_F + z from the pupil is moved by o·(d_F + z)/d_F.
    fn image_shift_m(&self, depth_m: f64) -> (f64, f64) {
        let (ox, oy) = self.offset_m;
        match self.grid.focal_length_m {
            None => (ox, oy),
            Some(f) => {
                let s = (f + depth_m) / f;
                (ox * s, oy * s)
            }
        }
    }

    /// The crop as an SLM of its own, with the eye relief.
    fn setup(&self) -> Setup {
        Setup::new(
            expected::crop_grid(&self.grid, self.crop),
            self.eye_relief_m,
        )
    }

    /// How every candidate (and the reference hologram) is reconstructed at this site:
    /// through `eyes` (from [`Context::eyes`]), all focused, at every depth and wavelength.
    fn look<'e>(&'e self, eyes: &'e [Eye]) -> Look<'e> {
        Look {
            setup: self.setup(),
            eyes,
            focused: eyes.len(),
            reach_m: self.reach_m(),
            depths: &self.depths_m,
            wavelength: None,
        }
    }

    /// The pupils in the crop's frame.
    fn eyes(&self) -> Vec<Eye> {
        self.pupils_m
            .iter()
            .map(|&(x, y)| Eye {
                pupil_diameter_m: self.plan.pupil_diameter_m,
                pupil_centre_m: (x - self.eye_shift_m.0, y - self.eye_shift_m.1),
                focus_depth_m: self.depths_m[0],
            })
            .collect()
    }

    /// The Gaussian σ (pixels of `pitch_m`) of the acuity filter on the focus plane at `depth_m`.
    fn acuity_sigma_px(&self, depth_m: f64, pitch_m: f64) -> f64 {
        let fwhm_rad = self.plan.acuity_arcmin / 60.0 * std::f64::consts::PI / 180.0;
        fwhm_rad / (8.0 * 2f64.ln()).sqrt() * (self.pupil_z_m + depth_m) / pitch_m
    }

    /// Images per depth as a focal stack, acuity-blurred.
    fn stack(
        &self,
        images: &[metrics::Image],
        pitches: &[f64],
    ) -> Result<metrics::FocalStack, ValidateError> {
        let slices = images
            .iter()
            .zip(&self.depths_m)
            .zip(pitches)
            .map(|((image, &d), &pitch)| {
                Ok(metrics::FocalSlice {
                    focus_depth_m: d,
                    image: blur(image, self.acuity_sigma_px(d, pitch))?,
                })
            })
            .collect::<Result<Vec<_>, metrics::MetricsError>>()?;
        Ok(metrics::FocalStack::new(slices)?)
    }

    /// The image grids (crop frame) of each pupil, wavelength and depth: those of a dark
    /// hologram on the crop, which depend on the setup only.
    fn image_grids(&self) -> Result<ImageGrids, ValidateError> {
        let setup = self.setup();
        let eyes = self.eyes();
        // Per wavelength, per eye: as the candidates' classes are reconstructed.
        let per_l = self
            .design
            .wavelengths_m
            .iter()
            .map(|&l| {
                let blank = Hologram::over(
                    HogelRect {
                        x0: 0,
                        y0: 0,
                        ..self.crop
                    },
                    l,
                    vec![Default::default(); (self.crop.width * self.crop.height) as usize],
                );
                reconstruct::PupilField::for_eyes_within(&blank, &setup, &eyes, self.reach_m())?
                    .iter()
                    .map(|field| {
                        self.depths_m
                            .iter()
                            .map(|&d| {
                                let v = field.focus(d)?;
                                Ok((v.geometry, v.image.width()))
                            })
                            .collect::<Result<Vec<_>, ValidateError>>()
                    })
                    .collect::<Result<Vec<_>, ValidateError>>()
            })
            .collect::<Result<Vec<_>, ValidateError>>()?;
        Ok((0..eyes.len())
            .map(|e| per_l.iter().map(|per_eye| per_eye[e].clone()).collect())
            .collect())
    }

    /// The ideal images at `samples` cells across the pupil: per pupil, per wavelength, per
    /// depth.
    fn ideal_images(
        &self,
        grids: &ImageGrids,
        samples: u32,
    ) -> Result<Vec<Vec<Vec<metrics::Image>>>, ValidateError> {
        let subject = ideal::Subject::new(self.scene, &self.triangles);
        let aperture = ideal::Aperture::of_pixels(
            &self.grid,
            self.crop.x0,
            self.crop.y0,
            self.crop.width,
            self.crop.height,
        );
        let mut out = Vec::new();
        for (&(px, py), per_pupil) in self.pupils_m.iter().zip(grids) {
            let pupil = ideal::Pupil {
                plane_z_m: self.pupil_z_m,
                centre_m: (px, py),
                diameter_m: self.plan.pupil_diameter_m,
            };
            let mut per_l = Vec::new();
            for (&l, per_depth) in self.design.wavelengths_m.iter().zip(per_pupil) {
                let mut images = Vec::new();
                for (&d, &(g, n)) in self.depths_m.iter().zip(per_depth) {
                    let (sx, sy) = self.image_shift_m(d);
                    let world = ImageGeometry {
                        x0_m: g.x0_m + sx,
                        y0_m: g.y0_m + sy,
                        ..g
                    };
                    let grid = ideal::Grid {
                        geometry: world,
                        width: n,
                        height: n,
                    };
                    images.push(ideal::image(
                        &subject, &pupil, &aperture, l, d, grid, samples,
                    )?);
                }
                per_l.push(images);
            }
            out.push(per_l);
        }
        Ok(out)
    }

    fn key(&self) -> Key {
        (
            self.crop,
            self.pupils_m.clone(),
            self.depths_m.clone(),
            self.design.wavelengths_m.clone(),
        )
    }

    /// The reference at this site: the ideal image at the plan's pupil sampling and at half
    /// of it; the PSNR between them; its images added to `hash`.
    fn reference(&self, hash: &mut Fnv) -> Result<(SiteReference, f64), ValidateError> {
        let grids = &self.grids;
        let n = self.plan.pupil_samples;
        let full = self.ideal_images(grids, n)?;
        let half = self.ideal_images(grids, (n / 2).max(1))?;
        let pitches = |p: usize, l: usize| -> Vec<f64> {
            grids[p][l].iter().map(|(g, _)| g.pitch_m).collect()
        };
        let mut stacks = Vec::new();
        let mut converged_db = f64::INFINITY;
        for (p, (f, h)) in full.iter().zip(&half).enumerate() {
            let mut per_l = Vec::new();
            for (l, (fi, hi)) in f.iter().zip(h).enumerate() {
                let a = self.stack(fi, &pitches(p, l))?;
                let b = self.stack(hi, &pitches(p, l))?;
                if a.max() > 0.0 {
                    let cmp = compare_lit(&b, &a, &a, CompareOptions::default())?;
                    for d in &cmp.per_depth {
                        converged_db = converged_db.min(d.psnr_db);
                    }
                }
                for s in a.slices() {
                    hash.add(s.image.data());
                }
                per_l.push(a);
            }
            stacks.push(per_l);
        }
        Ok((
            SiteReference {
                stacks,
                key: self.key(),
            },
            converged_db,
        ))
    }

    /// The reference hologram's expected images at this site with emitters `spacing_px`
    /// image pixels apart: per pupil, per wavelength, per depth; and its emitters, classes
    /// and pairs.
    fn hologram_images(&self, spacing_px: f64) -> Result<HologramImages, ValidateError> {
        let subject = ideal::Subject::new(self.scene, &self.triangles);
        let (g, n) = self.grids[0][0][0];
        let (sx, sy) = self.image_shift_m(self.depths_m[0]);
        let (cx, cy) = self.pupils_m[0];
        let at = exact::Viewpoint {
            centre: nalgebra::Point3::new(cx, cy, self.pupil_z_m),
            focus_depth_m: self.depths_m[0],
            grid: ideal::Grid {
                geometry: ImageGeometry {
                    x0_m: g.x0_m + sx,
                    y0_m: g.y0_m + sy,
                    ..g
                },
                width: n,
                height: n,
            },
        };
        // One emitter per bin and surface: depth slabs of 0.5 mm (a surface's parts within
        // one differ in defocus by under a hundredth of a wave across a 4 mm pupil at 0.5 m).
        let slab_m = 0.5e-3;
        let samples = exact::samples(&subject, &at, spacing_px, slab_m);
        let (cells, samples) = exact::Cells::new(
            &subject,
            &samples,
            &self.pupils_m,
            self.plan.pupil_diameter_m,
            self.plan.pupil_samples,
            &at,
            slab_m,
        )
        .seen_only(samples);
        let longest = self
            .design
            .wavelengths_m
            .iter()
            .copied()
            .fold(0.0, f64::max);
        let (near, far) = samples.iter().fold((f64::INFINITY, 0.0f64), |(a, b), s| {
            (a.min(-s.position.z), b.max(-s.position.z))
        });
        let spot = exact::spot_m(
            near,
            far,
            &self.depths_m,
            self.pupil_z_m,
            self.plan.pupil_diameter_m,
            longest,
        );
        let classes = exact::classes(&samples, &at, spacing_px * g.pitch_m, spot);
        let eyes = self.eyes();
        let look = self.look(&eyes);
        let mut sums: Vec<Vec<Vec<Vec<f64>>>> = Vec::new();
        let mut pairs = 0u64;
        for members in &classes {
            for (l, &wavelength) in self.design.wavelengths_m.iter().enumerate() {
                let h = exact::hologram(
                    &samples,
                    members,
                    &cells,
                    &self.grid,
                    self.crop,
                    wavelength,
                    self.plan.seed.wrapping_add(l as u64),
                );
                pairs += members.len() as u64 * u64::from(self.crop.width * self.crop.height);
                let per_eye = expected::views(&h, &look)?;
                sums.resize_with(per_eye.len(), Vec::new);
                for (e, stack) in per_eye.into_iter().enumerate() {
                    let acc = &mut sums[e];
                    acc.resize_with(self.design.wavelengths_m.len(), Vec::new);
                    let per_depth = &mut acc[l];
                    per_depth.resize_with(stack.len(), Vec::new);
                    for (d, image) in stack.into_iter().enumerate() {
                        let sum = &mut per_depth[d];
                        sum.resize(image.data().len(), 0.0);
                        sum.iter_mut().zip(image.data()).for_each(|(a, b)| *a += b);
                    }
                }
            }
        }
        let images = self
            .grids
            .iter()
            .enumerate()
            .map(|(e, per_l)| {
                per_l
                    .iter()
                    .enumerate()
                    .map(|(l, per_d)| {
                        per_d
                            .iter()
                            .enumerate()
                            .map(|(d, &(_, n))| {
                                let data = sums
                                    .get(e)
                                    .and_then(|x| x.get(l))
                                    .and_then(|x| x.get(d))
                                    .filter(|x| !x.is_empty())
                                    .cloned()
                                    .unwrap_or_else(|| vec![0.0; n * n]);
                                Ok(metrics::Image::new(n, n, data)?)
                            })
                            .collect::<Result<Vec<_>, ValidateError>>()
                    })
                    .collect::<Result<Vec<_>, ValidateError>>()
            })
            .collect::<Result<Vec<_>, ValidateError>>()?;
        Ok((images, samples.len(), classes.len(), pairs))
    }

    /// The reference hologram at `spacing_px` and at half its density (√2 times the spacing), against `ideal` (this site's
    /// reference): the worst PSNR and SSIM against the ideal image, the PSNR between the two
    /// spacings, and the emitters, classes and pairs.
    fn hologram_against(
        &self,
        ideal: &SiteReference,
        spacing_px: f64,
    ) -> Result<(f64, f64, f64, usize, usize, u64), ValidateError> {
        let (full, emitters, classes, pairs) = self.hologram_images(spacing_px)?;
        // Half the density: emitters √2 times as far apart.
        let (half, _, _, half_pairs) =
            self.hologram_images(std::f64::consts::SQRT_2 * spacing_px)?;
        let (mut psnr, mut ssim, mut converged) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        for (p, (f, h)) in full.iter().zip(&half).enumerate() {
            let pitches = |l: usize| -> Vec<f64> {
                self.grids[p][l].iter().map(|(g, _)| g.pitch_m).collect()
            };
            let a: Vec<metrics::FocalStack> = f
                .iter()
                .enumerate()
                .map(|(l, x)| self.stack(x, &pitches(l)))
                .collect::<Result<_, _>>()?;
            let b: Vec<metrics::FocalStack> = h
                .iter()
                .enumerate()
                .map(|(l, x)| self.stack(x, &pitches(l)))
                .collect::<Result<_, _>>()?;
            let (_, worst, low, _, _) = compare(&a, &ideal.stacks[p], &self.design.wavelengths_m)?;
            psnr = psnr.min(worst);
            ssim = ssim.min(low);
            let (_, agree, _, _, _) = compare(&b, &a, &self.design.wavelengths_m)?;
            converged = converged.min(agree);
        }
        Ok((psnr, ssim, converged, emitters, classes, pairs + half_pairs))
    }

    /// The reference's record: what it is, at this context's pupil sampling.
    fn reference_record(&self, id: u64, converged_db: f64, seconds: f64) -> ReferenceRecord {
        let n = self.plan.pupil_samples;
        let r = 0.5e3 * self.plan.pupil_diameter_m;
        let points = ideal::Pupil {
            plane_z_m: 0.0,
            centre_m: (0.0, 0.0),
            diameter_m: self.plan.pupil_diameter_m,
        }
        .samples(n)
        .len();
        ReferenceRecord {
            form: format!(
                "the ideal image: incoherent imaging of the scene through the compared pixels and a {:.1} mm pupil ({} points), each point's view with its own visibility, Airy-blurred; nothing of any candidate in it",
                self.plan.pupil_diameter_m * 1e3,
                points
            ),
            id: format!("{id:016x}"),
            converged_db,
            pupil_samples: n,
            samples_per_mm2: points as f64 / (std::f64::consts::PI * r * r),
            seconds,
        }
    }

    /// Single draws of `method`'s random phases through the eye-box centre at wavelength `l`
    /// ([`Draws`]), against `expected` (its expected intensity).
    fn draws(
        &self,
        rendered: &pipeline::Rendered,
        method: &Method,
        look: &Look,
        expected: &expected::Expected,
        reference: &SiteReference,
        l: usize,
    ) -> Result<Draws, ValidateError> {
        let one = Look {
            focused: 1,
            wavelength: Some(l),
            ..*look
        };
        let whole = Partition {
            angular_x: 1,
            angular_y: 1,
            ..self.partition(method, false)
        };
        let base = self.phases.seed();
        let pitches: Vec<f64> = self.grids[0][l].iter().map(|(g, _)| g.pitch_m).collect();
        let count = self.plan.draws.max(1);
        let mut sum: Vec<Vec<f64>> = Vec::new();
        let mut first = None;
        for i in 0..count {
            let phases = self.phases.with_seed(base.wrapping_add(1 + u64::from(i)));
            let run = expected::expected(
                self.design,
                rendered,
                method,
                phases,
                self.crop,
                whole,
                &one,
            )?;
            let images = &run.images[0][l];
            if sum.is_empty() {
                sum = images.iter().map(|im| vec![0.0; im.data().len()]).collect();
            }
            for (acc, im) in sum.iter_mut().zip(images) {
                acc.iter_mut().zip(im.data()).for_each(|(a, v)| *a += v);
            }
            if first.is_none() {
                first = Some(self.stack(images, &pitches)?);
            }
        }
        let want = self.stack(&expected.images[0][l], &pitches)?;
        let first = first.expect("at least one draw");
        let speckle_contrast = contrast(&first, &want);
        let mean_agrees_db = if count > 1 {
            let mean = sum
                .into_iter()
                .zip(&expected.images[0][l])
                .map(|(d, im)| {
                    let d = d.into_iter().map(|v| v / f64::from(count)).collect();
                    metrics::Image::new(im.width(), im.height(), d)
                })
                .collect::<Result<Vec<_>, _>>()?;
            let mean = self.stack(&mean, &pitches)?;
            let cmp = compare_lit(
                &mean,
                &want,
                &reference.stacks[0][l],
                CompareOptions::default(),
            )?;
            Some(
                cmp.per_depth
                    .iter()
                    .map(|d| d.psnr_db)
                    .fold(f64::INFINITY, f64::min),
            )
        } else {
            None
        };
        Ok(Draws {
            count,
            speckle_contrast,
            mean_agrees_db,
        })
    }

    /// How `method`'s samples are split (see [`expected`]).
    fn partition(&self, method: &Method, fine: bool) -> Partition {
        let l_max = self
            .design
            .wavelengths_m
            .iter()
            .cloned()
            .fold(0.0, f64::max);
        let (near, far) = self.depth_range_m;
        let d = self.plan.pupil_diameter_m;
        let footprint = d * far / (self.pupil_z_m + far);
        let tiled = method.kernel.tiles();
        let hogel_w = pipeline::hogel_px(self.design, method.kernel).x as f64 * self.grid.pitch_m;
        let crop_w = self.crop.width.min(self.crop.height) as f64 * self.grid.pitch_m;
        let aperture = if tiled {
            hogel_w.min(footprint)
        } else {
            footprint
        }
        .min(crop_w);
        let spot = 2.44 * l_max / aperture.max(1e-9);
        // The widest defocus blur (rad) of a scene point at any compared focus depth.
        let vergence = |z: f64| 1.0 / (self.pupil_z_m + z);
        let defocus = self
            .depths_m
            .iter()
            .map(|&f| {
                let e = |z: f64| (vergence(f) - vergence(z)).abs();
                d * e(near).max(e(far))
            })
            .fold(0.0, f64::max);
        let cell = 1.0 / self.design.angular_sampling_per_rad;
        // Samples of one class are k sample angles apart: four of their spots' widths plus
        // the defocus. Measured residuals (`subsets_agree_db`) with 4 widths: 43.0 dB on the
        // 2 mm test crop of the prototype at 30 px/deg (3 widths: 40.4), 42.9 and 47.3 dB on
        // the prototype's 16x9 and 32x18 hogels at 515 nm; each run measures its own.
        let k = (((4.0 * spot + defocus) / cell).ceil() as u32).clamp(2, 16);
        match pipeline::phase_model(self.design, method, self.phases) {
            // One phase per surface cell: classes of cells as far apart (seen from the eye,
            // at the nearest depth, where a cell subtends least) as the samples above, every
            // hogel together.
            PhaseModel::Surface { cell_rad, .. } => {
                let seen = cell_rad * near / (near + self.pupil_z_m);
                let k = (((4.0 * spot + defocus) / seen).ceil() as u32).clamp(2, 16);
                let p = Partition {
                    angular_x: k,
                    angular_y: k,
                    hogel: 1,
                    split: Split::Cells { cell_rad },
                };
                return if fine { p.doubled() } else { p };
            }
            PhaseModel::Zero | PhaseModel::Smooth { .. } => return Partition::whole(),
            PhaseModel::Random { .. } => {}
        }
        // At most 8 along each axis: one-pixel hogels (the reference kernel) would ask for
        // hundreds; what a capped partition leaves of the cross terms is in the residual.
        let hogel = if tiled {
            ((footprint / hogel_w).ceil() as u32 + 1).min(8)
        } else {
            1
        };
        let split = Partition {
            angular_x: k,
            angular_y: k,
            hogel,
            split: Split::Angle,
        };
        // Or no split by hogel, with classes so far apart that two samples of one class in
        // different hogels see one surface region only from hogels more than the pupil's
        // footprint (plus two hogels) apart, so that at most one of them reaches the pupil:
        // the parallax between two hogels Δx apart is about Δx/(z − d_cz) seen from their
        // cameras, and one class's samples differ by a multiple of k sample angles. Taken when
        // it makes less than half the reconstructions (small hogels, many in the crop).
        // Measured on the prototype at 515 nm: 32x18 28.01 dB unsplit (400 classes, residual
        // 46.7 dB) against 27.99 split (784 classes, 47.3 dB); 64x36 34.8 dB unsplit (225
        // classes, 48.9 dB). With one hogel of margin 32x18's residual was 35 dB: too close.
        let d_cz = crate::display::metrics::hogel_layout(self.design, l_max)
            .camera_distance_m
            .abs();
        let k_whole = ((footprint + 2.0 * hogel_w) / (cell * (near - d_cz).max(1e-9))).ceil();
        let pieces = |m: u32| {
            let across = (crop_w / hogel_w).ceil() as u32 + 1;
            f64::from(m.min(across).pow(2))
        };
        let p = if tiled
            && hogel > 1
            && k_whole <= 24.0
            && 2.0 * k_whole.max(f64::from(k)).powi(2) < f64::from(k * k) * pieces(hogel)
        {
            let k = (k_whole as u32).max(k);
            Partition {
                angular_x: k,
                angular_y: k,
                hogel: 1,
                split: Split::Angle,
            }
        } else {
            split
        };
        if fine { p.doubled() } else { p }
    }

    /// The median render and hologram seconds of `method`'s plain runs on the crop
    /// ([`Plan::timing_s`]; only a `primary` run repeats them).
    fn timed(
        &self,
        method: &Method,
        rendered: &pipeline::Rendered,
        plain: &pipeline::Computed,
        primary: bool,
    ) -> Result<(f64, f64), ValidateError> {
        let pixels = method.kernel.tiles().then_some(self.crop);
        let budget_s = if primary { self.plan.timing_s } else { 0.0 };
        let render_s = median_seconds(rendered.render_s, budget_s, || {
            Ok(pipeline::render(self.design, self.scene, method, pixels)?.render_s)
        })?;
        let cgh_s = median_seconds(plain.cgh_s, budget_s, || {
            Ok(pipeline::compute(self.design, rendered, method, self.phases, pixels)?.cgh_s)
        })?;
        Ok((render_s, cgh_s))
    }

    /// `method` on the crop: its expected intensity against the reference, per pupil. Only a
    /// `primary` run is timed (repeated plain runs) and makes single draws.
    fn candidate(
        &self,
        method: &Method,
        reference: &SiteReference,
        primary: bool,
    ) -> Result<MethodScore, ValidateError> {
        let pixels = method.kernel.tiles().then_some(self.crop);
        let rendered = pipeline::render(self.design, self.scene, method, pixels)?;
        // One plain run, repeated for the method's own time.
        let plain = pipeline::compute(self.design, &rendered, method, self.phases, pixels)?;
        let (render_s, cgh_s) = self.timed(method, &rendered, &plain, primary)?;
        let eyes = self.eyes();
        let look = self.look(&eyes);
        // The expected intensity is of the complex field; an encoding's own error is
        // measured beside it (see `encoding_error`).
        let complex = Method {
            encoding: Encoding::Complex,
            ..*method
        };
        let run = |fine, look: &Look| {
            expected::expected(
                self.design,
                &rendered,
                &complex,
                self.phases,
                self.crop,
                self.partition(method, fine),
                look,
            )
        };
        // The scored partition, through every pupil; its residual against one with twice the
        // angular classes, through the first pupil (the eye-box centre) at the longest
        // wavelength (the widest spots, the most overlap).
        let scored_run = run(false, &look)?;
        let longest = (0..self.design.wavelengths_m.len())
            .max_by(|&a, &b| self.design.wavelengths_m[a].total_cmp(&self.design.wavelengths_m[b]))
            .unwrap_or(0);
        let finer = run(
            true,
            &Look {
                focused: 1,
                wavelength: Some(longest),
                ..look
            },
        )?;
        let draws = if primary {
            self.draws(&rendered, &complex, &look, &scored_run, reference, longest)?
        } else {
            Draws {
                count: 0,
                speckle_contrast: 0.0,
                mean_agrees_db: None,
            }
        };
        let grids = &self.grids;
        let encoding = if method.encoding == Encoding::Complex {
            None
        } else {
            Some(self.encoding_error(&rendered, &complex, &plain, &look, grids, reference)?)
        };
        let mut agree = f64::INFINITY;
        let mut tiles = Vec::new();
        let mut images = Vec::new();
        // Per wavelength, the brightest lit reference over the pupils and the gain there; the
        // candidate's light through pupils whose reference is dark.
        let mut lit: Vec<Option<(f64, f64)>> = vec![None; self.design.wavelengths_m.len()];
        let mut dark_at = Vec::new();
        for (p, &(px, py)) in self.pupils_m.iter().enumerate() {
            let mut scored = Vec::new();
            for (l, grid) in grids[p].iter().enumerate() {
                let pitches: Vec<f64> = grid.iter().map(|(g, _)| g.pitch_m).collect();
                let b = self.stack(&scored_run.images[p][l], &pitches)?;
                if p == 0 && l == longest && b.max() > 0.0 {
                    let a = self.stack(&finer.images[p][l], &pitches)?;
                    let cmp =
                        compare_lit(&b, &a, &reference.stacks[p][l], CompareOptions::default())?;
                    for d in &cmp.per_depth {
                        agree = agree.min(d.psnr_db);
                    }
                }
                scored.push(b);
            }
            let (mut depths, mut worst_psnr_db, mut worst_ssim, gains, dark) =
                compare(&scored, &reference.stacks[p], &self.design.wavelengths_m)?;
            for (l, r) in reference.stacks[p].iter().enumerate() {
                if r.max() > lit[l].map_or(0.0, |(peak, _)| peak) {
                    lit[l] = Some((r.max(), gains[l]));
                }
            }
            dark_at.extend(dark.into_iter().map(|(l, peak)| (p, l, peak)));
            if p == 0 {
                images = scored
                    .iter()
                    .zip(&gains)
                    .map(|(stack, &g)| stack.slices().iter().map(|s| s.image.scaled(g)).collect())
                    .collect::<Result<_, _>>()?;
            }
            if let Some(e) = &encoding {
                // Independent errors add: the MSEs, each relative to its own peak. A depth
                // without an encoding comparison (one side dark) keeps the complex field's
                // score; the worst is taken over every depth either way.
                for (w, per_l) in depths.iter_mut().zip(&e[p]) {
                    for (d, enc) in w.per_depth.iter_mut().zip(per_l) {
                        d.psnr_db = -10.0
                            * (10f64.powf(-d.psnr_db / 10.0) + 10f64.powf(-enc.psnr_db / 10.0))
                                .log10();
                        d.ssim = d.ssim.min(enc.ssim);
                    }
                }
                let all = || depths.iter().flat_map(|w| &w.per_depth);
                worst_psnr_db = all().map(|d| d.psnr_db).fold(f64::INFINITY, f64::min);
                worst_ssim = all().map(|d| d.ssim).fold(f64::INFINITY, f64::min);
            }
            tiles.push(TileScore {
                site: self.site,
                pupil_mm: [px * 1e3, py * 1e3],
                rect: self.rect(),
                depths,
                worst_psnr_db,
                worst_ssim,
                times: Times {
                    render_s,
                    cgh_s,
                    reconstruct_s: scored_run.reconstruct_s + finer.reconstruct_s,
                },
                pairs: plain.pairs,
            });
        }
        for (p, l, peak) in dark_at {
            let t = &mut tiles[p];
            t.worst_psnr_db = t.worst_psnr_db.min(dark_score_db(lit[l], peak));
        }
        let mut score = self.method_score(
            method,
            tiles,
            self.partition(method, false).classes(),
            agree,
            draws,
        );
        score.images = images;
        if primary && method.kernel.is_stereogram() {
            score.frame_s = self.measured_frame_s(method)?;
            score.frame_measured = true;
        }
        Ok(score)
    }

    /// A fast method's whole frame, computed and timed (the median over the timing budget),
    /// scaled to three wavelengths like the extrapolated figure of the per-pair kernels.
    fn measured_frame_s(&self, method: &Method) -> Result<f64, ValidateError> {
        let frame = || -> Result<f64, ValidateError> {
            let start = std::time::Instant::now();
            pipeline::frame(self.design, self.scene, method, self.phases, |_, h| {
                std::hint::black_box(h);
                Ok::<(), ValidateError>(())
            })?;
            Ok(start.elapsed().as_secs_f64())
        };
        let seconds = median_seconds(frame()?, self.plan.timing_s, frame)?;
        Ok(seconds * 3.0 / self.design.wavelengths_m.len() as f64)
    }

    /// An encoding's own error, per pupil, wavelength and depth: the encoded hologram of one
    /// draw of the phases against the complex hologram of the same draw, both reconstructed
    /// and acuity-blurred, one gain fitted (the same speckle on both sides, so what differs is
    /// what the encoding did). It is added to the complex field's error against the
    /// reference as an independent error.
    fn encoding_error(
        &self,
        rendered: &pipeline::Rendered,
        complex: &Method,
        encoded: &pipeline::Computed,
        look: &Look,
        grids: &ImageGrids,
        reference: &SiteReference,
    ) -> Result<Vec<Vec<Vec<DepthScore>>>, ValidateError> {
        let pixels = complex.kernel.tiles().then_some(self.crop);
        let plain = pipeline::compute(self.design, rendered, complex, self.phases, pixels)?;
        let mut out: Vec<Vec<Vec<DepthScore>>> = vec![Vec::new(); self.pupils_m.len()];
        for (l, (c, e)) in plain.holograms.iter().zip(&encoded.holograms).enumerate() {
            let vc = expected::views(&pipeline::crop(c, self.crop), look)?;
            let ve = expected::views(&pipeline::crop(e, self.crop), look)?;
            for (p, (ic, ie)) in vc.iter().zip(&ve).enumerate() {
                let pitches: Vec<f64> = grids[p][l].iter().map(|(g, _)| g.pitch_m).collect();
                let (sc, se) = (self.stack(ic, &pitches)?, self.stack(ie, &pitches)?);
                out[p].push(if sc.max() > 0.0 && se.max() > 0.0 {
                    let lit = &reference.stacks[p][l];
                    compare_lit(&se, &sc, lit, CompareOptions::default())?.per_depth
                } else {
                    Vec::new()
                });
            }
        }
        Ok(out)
    }

    /// `method`'s error budget against `reference`: the method again with one approximation
    /// switched off at a time, where that is cheap (see [`BudgetEntry`]); `base` is its own
    /// worst PSNR.
    fn budget(
        &self,
        method: &Method,
        reference: &SiteReference,
        base: f64,
        progress: &mut dyn FnMut(&str),
    ) -> Result<Vec<BudgetEntry>, ValidateError> {
        let ran = |what: String, score: MethodScore| BudgetEntry {
            switched_off: what,
            label: score.label,
            worst_psnr_db: Some(score.worst_psnr_db),
            gain_db: Some(score.worst_psnr_db - base),
            why_not: None,
        };
        let skipped = |what: &str, label: String, why: String| BudgetEntry {
            switched_off: what.into(),
            label,
            worst_psnr_db: None,
            gain_db: None,
            why_not: Some(why),
        };
        let mut out = Vec::new();
        // The angular sampling, doubled: the same crop, pupils and depths, a finer light field.
        let mut finer = self.design.clone();
        finer.angular_sampling_per_rad *= 2.0;
        let per_deg = |d: &Design| d.angular_sampling_per_rad * std::f64::consts::PI / 180.0;
        let what = format!(
            "angular sampling {:.0} px/deg (raised to {:.0})",
            per_deg(self.design),
            per_deg(&finer)
        );
        let cx = Context::at(&finer, self.scene, self.plan, self.site)?;
        out.push(if cx.key() == reference.key {
            let score = cx.candidate(method, reference, false)?;
            ran(what, score)
        } else {
            skipped(
                &what,
                method.label(),
                "the finer light field changes what the eye-box centre sees through the crop (its depths), so it cannot share the reference".into(),
            )
        });
        progress("budget: angular sampling");
        let variants = [
            (
                "the sliding window (every sample of the hogel's view reaches every pixel)",
                method.window,
                Method {
                    window: false,
                    ..*method
                },
            ),
            (
                "the diffraction-angle test",
                method.angle_test,
                Method {
                    angle_test: false,
                    ..*method
                },
            ),
            (
                "f32 rounding (the f64 kernel)",
                method.precision != crate::cgh::Precision::F64,
                Method {
                    precision: crate::cgh::Precision::F64,
                    ..*method
                },
            ),
            (
                "the encoding (the complex field)",
                method.encoding != Encoding::Complex,
                Method {
                    encoding: Encoding::Complex,
                    ..*method
                },
            ),
        ];
        for (what, applies, variant) in variants {
            if applies {
                out.push(ran(
                    what.into(),
                    self.candidate(&variant, reference, false)?,
                ));
                progress(&format!("budget: {}", variant.label()));
            }
        }
        let views = self.crop.width as u64 * self.crop.height as u64;
        out.push(skipped(
            "the hogel's visibility (each pixel's own view: the reference kernel)",
            Method {
                kernel: crate::cgh::method::Kernel::Reference,
                ..*method
            }
            .label(),
            format!("not cheap: one rendered view per pixel, {views} views on the crop"),
        ));
        Ok(out)
    }

    fn rect(&self) -> [u32; 4] {
        let c = self.crop;
        [c.x0, c.y0, c.width, c.height]
    }

    fn slm_px(&self) -> f64 {
        self.grid.pixels.x as f64 * self.grid.pixels.y as f64
    }

    /// A method's record over its pupils, with its time per RGB frame extrapolated to the
    /// whole SLM from its plain run.
    fn method_score(
        &self,
        method: &Method,
        tiles: Vec<TileScore>,
        subsets: u32,
        agree: f64,
        draws: Draws,
    ) -> MethodScore {
        let worst_psnr_db = tiles
            .iter()
            .map(|t| t.worst_psnr_db)
            .fold(f64::INFINITY, f64::min);
        let worst_ssim = tiles.iter().map(|t| t.worst_ssim).fold(1.0, f64::min);
        let (times, pairs) = tiles
            .first()
            .map(|t| (t.times, t.pairs))
            .unwrap_or_default();
        let slm_px = self.slm_px();
        let frame_s = if method.kernel.tiles() {
            let hogel_px = pipeline::hogel_px(self.design, method.kernel);
            let covered = covered_hogels(self.crop, hogel_px);
            let hogels = self.design.hogels.x as f64 * self.design.hogels.y as f64;
            // The fast kernels computed the crop's pixels, the others its covering hogels'.
            let computed_px = if method.runs_fast() {
                self.crop.width as f64 * self.crop.height as f64
            } else {
                covered * (hogel_px.x * hogel_px.y) as f64
            };
            times.render_s / covered * hogels + times.cgh_s / computed_px * slm_px
        } else {
            times.render_s + times.cgh_s
        };
        let model = pipeline::phase_model(self.design, method, self.phases);
        MethodScore {
            method: *method,
            label: method.label(),
            phase: model.setting_name(),
            phase_cell_arcmin: match model {
                PhaseModel::Surface { cell_rad, .. } => Some(cell_rad.to_degrees() * 60.0),
                _ => None,
            },
            // A score is trusted only when its expected intensity is known to 10 dB better
            // than the tolerance, as the reference's convergence must be.
            passed: worst_psnr_db >= self.plan.tolerance_psnr_db
                && agree >= self.plan.tolerance_psnr_db + 10.0,
            worst_psnr_db,
            worst_ssim,
            pairs_per_s: if times.cgh_s > 0.0 {
                pairs as f64 / times.cgh_s
            } else {
                0.0
            },
            frame_s: frame_s * 3.0 / self.design.wavelengths_m.len() as f64,
            frame_measured: false,
            subsets,
            subsets_agree_db: agree,
            tiles,
            images: Vec::new(),
            site_images: Vec::new(),
            budget: Vec::new(),
            draws,
        }
    }

    /// What the eye-box centre sees of the reference here, for pictures.
    fn pictures(&self, reference: &SiteReference) -> pictures::Pictures {
        pictures::Pictures {
            geometries: self.grids[0]
                .iter()
                .map(|per_d| per_d.iter().map(|(g, _)| *g).collect())
                .collect(),
            wavelengths_m: self.design.wavelengths_m.clone(),
            depths_m: self.depths_m.clone(),
            pupil_mm: [self.pupils_m[0].0 * 1e3, self.pupils_m[0].1 * 1e3],
            reference: reference.stacks[0]
                .iter()
                .map(|s| s.slices().iter().map(|s| s.image.clone()).collect())
                .collect(),
        }
    }

    /// This site's record.
    fn record(&self) -> SiteRecord {
        SiteRecord {
            site: self.site,
            pixels: self.rect().to_vec(),
            hogel_corners: self
                .plan
                .methods
                .iter()
                .map(|m| (m.label(), self.corners(m)))
                .collect(),
            pupils_mm: self
                .pupils_m
                .iter()
                .map(|&(x, y)| [x * 1e3, y * 1e3])
                .collect(),
            depths_mm: self.depths_m.iter().map(|d| d * 1e3).collect(),
            compared: true,
            why_not: None,
        }
    }

    /// Four-hogel corners of `method`'s grid strictly inside the crop.
    fn corners(&self, method: &Method) -> u32 {
        if !method.kernel.tiles() {
            return 0;
        }
        let g = pipeline::hogel_px(self.design, method.kernel);
        let inside = |x0: u32, w: u32, step: u32| {
            (x0 / step + 1..)
                .map(|k| k * step)
                .take_while(|&v| v < x0 + w)
                .filter(|&v| v > x0)
                .count() as u32
        };
        inside(self.crop.x0, self.crop.width, g.x) * inside(self.crop.y0, self.crop.height, g.y)
    }

    /// How the holograms were compared, in words.
    fn comparison(&self) -> String {
        format!(
            "expected (speckle-free) intensities through {} pupil{} of {:.1} mm, against the ideal image of the scene through the same pixels; both blurred by the eye's acuity ({} arcmin FWHM); {} phases (seed {}); one least-squares gain per stack",
            self.pupils_m.len(),
            if self.pupils_m.len() == 1 { "" } else { "s" },
            self.plan.pupil_diameter_m * 1e3,
            self.plan.acuity_arcmin,
            self.phases.name(),
            self.plan.seed
        )
    }
}

/// Where, in words.
fn tiles_text(contexts: &[Context]) -> String {
    let c = contexts[0].crop;
    let at: Vec<String> = contexts
        .iter()
        .map(|cx| format!("{} at ({}, {})", cx.site.name(), cx.crop.x0, cx.crop.y0))
        .collect();
    format!(
        "{}x{} px: the pupil's footprint on the SLM at the scene's far depth ({:.0} mm), centred on the four-hogel corner every candidate's grid shares nearest each site: {}",
        c.width,
        c.height,
        contexts[0].depth_range_m.1 * 1e3,
        at.join(", ")
    )
}

/// The crop of `side` pixels centred on the pixel corner nearest `target` (SLM pixels, column
/// and row from the top left) that is a hogel corner of every tiling method's grid, kept on
/// the SLM. With `hold`, the target stays inside the crop, an eighth of the crop from its
/// edge: the crop moves from the corner toward the target as far as that needs (the corner may
/// then fall outside; the site's `hogel_corners` say so).
fn crop_near(
    design: &Design,
    plan: &Plan,
    grid: &SlmGrid,
    side: u32,
    target: (f64, f64),
    hold: bool,
) -> HogelRect {
    let (mut lx, mut ly) = plan.align_px.unwrap_or((1, 1));
    for m in plan.methods.iter().filter(|m| m.kernel.tiles()) {
        let g = pipeline::hogel_px(design, m.kernel);
        lx = lcm(lx, g.x);
        ly = lcm(ly, g.y);
    }
    let (w, h) = (side.min(grid.pixels.x), side.min(grid.pixels.y));
    // The interior multiple of `step` nearest `t` (the middle when the grid has no interior
    // corner along this axis), the crop kept on the SLM.
    let at = |n: u32, step: u32, s: u32, t: f64| {
        let last = (n - 1) / step;
        let mut c = if last >= 1 {
            ((t / step as f64).round().max(0.0) as u32).clamp(1, last) * step
        } else {
            n / 2
        };
        if hold {
            let reach = f64::from(s / 2 - s / 8);
            c = (c as f64).clamp(t - reach, t + reach).round().max(0.0) as u32;
        }
        c.clamp(s / 2, n - (s - s / 2)) - s / 2
    };
    HogelRect {
        x0: at(grid.pixels.x, lx, w, target.0),
        y0: at(grid.pixels.y, ly, h, target.1),
        width: w,
        height: h,
    }
}

/// The SLM pixel (column, row) where the eye-box centre sees the scene's largest depth step:
/// on a 256-px view of the whole SLM, the largest difference in dioptres (as the eye sees
/// depth) between neighbouring pixels that both see the scene; of the steps at least half as
/// large, the one nearest the SLM's centre (a step far off the axis may lie outside what the
/// display shows well). `None` when the scene shows no step.
fn depth_step_px(
    scene: &Scene,
    triangles: &[Triangle],
    grid: &SlmGrid,
    pupil_z_m: f64,
    design: &Design,
) -> Option<(f64, f64)> {
    let a = ideal::Aperture::of_pixels(grid, 0, 0, grid.pixels.x, grid.pixels.y);
    let (w, h) = (a.x_m.1 - a.x_m.0, a.y_m.1 - a.y_m.0);
    let n = 256usize;
    let (vx, vy) = if w >= h {
        (n, ((n as f64 * h / w).round() as usize).max(2))
    } else {
        (((n as f64 * w / h).round() as usize).max(2), n)
    };
    let (depth, position) = eye_centre_view(scene, triangles, &a, pupil_z_m, design, vx, vy);
    let dioptres = |k: usize| {
        (depth[k].is_finite() && position[k].z < 0.0).then(|| 1.0 / (pupil_z_m - position[k].z))
    };
    let mut steps = Vec::new();
    for j in 0..vy {
        for i in 0..vx {
            let Some(here) = dioptres(j * vx + i) else {
                continue;
            };
            let right = (i + 1 < vx).then(|| dioptres(j * vx + i + 1)).flatten();
            let below = (j + 1 < vy).then(|| dioptres((j + 1) * vx + i)).flatten();
            let step = [right, below]
                .into_iter()
                .flatten()
                .map(|d| (d - here).abs())
                .fold(0.0, f64::max);
            if step > 0.0 {
                steps.push((step, i, j));
            }
        }
    }
    let largest = steps.iter().map(|s| s.0).fold(0.0, f64::max);
    // Below a part in a thousand of the nearest depth's dioptres, a step is a slope's
    // sampling, not an edge.
    let nearest = (0..depth.len()).filter_map(dioptres).fold(0.0, f64::max);
    if largest <= 1e-3 * nearest {
        return None;
    }
    let centre = |i: usize, j: usize| {
        let (x, y) = (
            i as f64 + 0.5 - 0.5 * vx as f64,
            j as f64 + 0.5 - 0.5 * vy as f64,
        );
        x * x + y * y
    };
    let (_, i, j) = steps
        .into_iter()
        .filter(|s| s.0 >= 0.5 * largest)
        .min_by(|a, b| centre(a.1, a.2).total_cmp(&centre(b.1, b.2)))?;
    // Between the pixel and its neighbour, in SLM pixels.
    Some((
        (i as f64 + 1.0) / vx as f64 * grid.pixels.x as f64,
        (j as f64 + 1.0) / vy as f64 * grid.pixels.y as f64,
    ))
}

/// What the eye-box centre sees through `aperture` on a `vx`×`vy` view: per pixel, the depth
/// buffer and the surface point met first (world).
fn eye_centre_view(
    scene: &Scene,
    triangles: &[Triangle],
    aperture: &ideal::Aperture,
    pupil_z_m: f64,
    design: &Design,
    vx: usize,
    vy: usize,
) -> (Vec<f64>, Vec<Point3<f64>>) {
    let a = aperture;
    let (w, h) = (a.x_m.1 - a.x_m.0, a.y_m.1 - a.y_m.0);
    let centre = Vector2::new(0.5 * (a.x_m.0 + a.x_m.1), 0.5 * (a.y_m.0 + a.y_m.1));
    let far = pupil_z_m + 2.0 * design.depth_far_m.max(1.0);
    let view = raster::View {
        camera: Point3::new(0.0, 0.0, pupil_z_m),
        projection: projection(Vector2::new(w, h), pupil_z_m, centre, 0.5 * pupil_z_m, far),
        width: vx as u32,
        height: vy as u32,
    };
    let n = vx * vy;
    let (mut depth, mut colour, mut position, mut triangle) = (
        vec![f64::INFINITY; n],
        vec![[0.0f32; 3]; n],
        vec![Point3::origin(); n],
        vec![u32::MAX; n],
    );
    let mut target = Target {
        depth: &mut depth,
        colour: &mut colour,
        position: &mut position,
        triangle: &mut triangle,
    };
    raster::draw(triangles, &view, &mut target);
    for (k, p) in scene.points.iter().enumerate() {
        raster::draw_point(p, k as u32, &view, &mut target);
    }
    (depth, position)
}

/// The median seconds of a run: `first_s` (a run already made) and as many more runs of `run`
/// as last at least `budget_s` in all and make at least three, unless ten budgets have passed
/// (a slow kernel is not run three times over); at most 1000 runs.
pub fn median_seconds(
    first_s: f64,
    budget_s: f64,
    mut run: impl FnMut() -> Result<f64, ValidateError>,
) -> Result<f64, ValidateError> {
    let mut times = vec![first_s];
    if budget_s > 0.0 {
        let mut total = first_s;
        let more = |n: usize, total: f64| {
            n < 1000 && (total < budget_s || (n < 3 && total < 10.0 * budget_s))
        };
        while more(times.len(), total) {
            let t = run()?;
            total += t;
            times.push(t);
        }
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// The least common multiple (at least 1): the period of two hogel grids' shared corners.
pub fn lcm(a: u32, b: u32) -> u32 {
    fn gcd(a: u32, b: u32) -> u32 {
        if b == 0 { a } else { gcd(b, a % b) }
    }
    (a / gcd(a, b)).saturating_mul(b).max(1)
}

/// Hogels of `hogel_px` the crop touches.
fn covered_hogels(crop: HogelRect, hogel_px: Grid) -> f64 {
    let span = |x0: u32, w: u32, g: u32| ((x0 + w).div_ceil(g) - x0 / g) as f64;
    span(crop.x0, crop.width, hogel_px.x) * span(crop.y0, crop.height, hogel_px.y)
}

/// The pupils' centres (world): the eye-box centre, and toward the eye box's edge along x and
/// along y, as far as the pupil stays inside the eye box and inside the one diffraction order
/// of the shortest wavelength of the crop reconstructed as an SLM of its own, whose order is
/// centred at `offset_m` (world) from the eye-box centre.
fn pupils(
    design: &Design,
    grid: &SlmGrid,
    pupil_z_m: f64,
    diameter_m: f64,
    offset_m: (f64, f64),
) -> Vec<(f64, f64)> {
    let l_min = design
        .wavelengths_m
        .iter()
        .cloned()
        .fold(f64::MAX, f64::min);
    let order = l_min * pupil_z_m / grid.pitch_m;
    let shift = offset_m.0.abs().max(offset_m.1.abs());
    let room = (0.5 * (design.eye_box_m - diameter_m)).min(0.5 * (order - diameter_m) - shift);
    if room < 1e-4 {
        return vec![(0.0, 0.0)];
    }
    vec![(0.0, 0.0), (room, 0.0), (0.0, room)]
}

/// FNV-1a over f64 bit patterns: the reference's id.
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn add(&mut self, data: &[f64]) {
        for v in data {
            for b in v.to_bits().to_le_bytes() {
                self.0 ^= b as u64;
                self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }
}

/// The part of a reference stack's images the comparison is taken over: the bounding box
/// (x0, y0, width, height) of the pixels where any depth exceeds 1% of the stack's peak, grown
/// by a tenth of its side and at least 4 pixels; the whole image when nothing is lit. The
/// window around it is dark on both sides and, counted in, would dilute every error by the
/// same factor.
fn lit(reference: &metrics::FocalStack) -> (usize, usize, usize, usize) {
    let Some(first) = reference.slices().first() else {
        return (0, 0, 0, 0);
    };
    let (w, h) = (first.image.width(), first.image.height());
    let threshold = 0.01 * reference.max();
    let (mut x0, mut x1, mut y0, mut y1) = (w, 0, h, 0);
    for s in reference.slices() {
        for y in 0..h {
            for (x, &v) in s.image.row(y).iter().enumerate() {
                if v > threshold {
                    (x0, x1, y0, y1) = (x0.min(x), x1.max(x + 1), y0.min(y), y1.max(y + 1));
                }
            }
        }
    }
    if threshold <= 0.0 || x0 >= x1 {
        return (0, 0, w, h);
    }
    let margin = ((x1 - x0).max(y1 - y0) / 10).max(4);
    let (x0, y0) = (x0.saturating_sub(margin), y0.saturating_sub(margin));
    let (x1, y1) = ((x1 + margin).min(w), (y1 + margin).min(h));
    (x0, y0, x1 - x0, y1 - y0)
}

/// The speckle contrast of `draw` against `expected` ([`Draws::speckle_contrast`]): over the
/// pixels of every depth where `expected` exceeds a tenth of its peak, the RMS of
/// `draw / expected - 1`, `draw` scaled to the same sum there; 0 where nothing is lit.
fn contrast(draw: &metrics::FocalStack, expected: &metrics::FocalStack) -> f64 {
    let threshold = 0.1 * expected.max();
    let mut pairs = Vec::new();
    for (d, e) in draw.slices().iter().zip(expected.slices()) {
        for y in 0..e.image.height() {
            for (x, &v) in e.image.row(y).iter().enumerate() {
                if v > threshold && threshold > 0.0 {
                    pairs.push((d.image.get(x, y), v));
                }
            }
        }
    }
    let (sd, se) = pairs
        .iter()
        .fold((0.0, 0.0), |(a, b), &(d, e)| (a + d, b + e));
    if pairs.is_empty() || sd <= 0.0 {
        return 0.0;
    }
    let g = se / sd;
    let ms = pairs
        .iter()
        .map(|&(d, e)| (g * d / e - 1.0).powi(2))
        .sum::<f64>()
        / pairs.len() as f64;
    ms.sqrt()
}

/// `stack` cut to `rect` (x0, y0, width, height).
fn cut(
    stack: &metrics::FocalStack,
    (x0, y0, w, h): (usize, usize, usize, usize),
) -> Result<metrics::FocalStack, ValidateError> {
    let slices = stack
        .slices()
        .iter()
        .map(|s| {
            Ok(metrics::FocalSlice {
                focus_depth_m: s.focus_depth_m,
                image: metrics::Image::from_fn(w, h, |x, y| s.image.get(x0 + x, y0 + y))?,
            })
        })
        .collect::<Result<Vec<_>, metrics::MetricsError>>()?;
    Ok(metrics::FocalStack::new(slices)?)
}

/// [`metrics::compare_focal_stacks`] inside the part of `reference` that is lit ([`lit`]).
fn compare_lit(
    test: &metrics::FocalStack,
    against: &metrics::FocalStack,
    reference: &metrics::FocalStack,
    options: CompareOptions,
) -> Result<metrics::StackComparison, ValidateError> {
    let rect = lit(reference);
    Ok(metrics::compare_focal_stacks(
        &cut(test, rect)?,
        &cut(against, rect)?,
        options,
    )?)
}

/// What [`compare`] finds: per wavelength compared, the scores; the worst PSNR and the lowest
/// SSIM; the gain fitted per wavelength; and, per wavelength whose reference is dark, the
/// candidate's peak there when it is not dark too.
type Compared = (Vec<WavelengthScore>, f64, f64, Vec<f64>, Vec<(usize, f64)>);

/// A candidate's focal stacks against the reference's, per wavelength.
fn compare(
    candidate: &[metrics::FocalStack],
    reference: &[metrics::FocalStack],
    wavelengths_m: &[f64],
) -> Result<Compared, ValidateError> {
    let mut scores = Vec::new();
    let mut gains = Vec::new();
    let mut dark = Vec::new();
    let (mut worst_psnr, mut worst_ssim) = (f64::INFINITY, f64::INFINITY);
    for (k, ((c, r), &l)) in candidate
        .iter()
        .zip(reference)
        .zip(wavelengths_m)
        .enumerate()
    {
        // No light of the scene reaches the pupil from these pixels in the reference (their
        // cones miss the scene): there is no image to compare, and the candidate must be dark
        // too. Light where the reference has none is scored by the caller, against what the
        // same hologram shows where the reference is lit ([`dark_score_db`]).
        if r.max() <= 0.0 {
            gains.push(1.0);
            if c.max() > 0.0 {
                dark.push((k, c.max()));
            }
            continue;
        }
        // A candidate that shows nothing has no gain to fit: it is compared as it is (and
        // fails unless the reference is dark too).
        let options = CompareOptions {
            gain: if c.max() > 0.0 {
                metrics::Gain::LeastSquares
            } else {
                metrics::Gain::AsIs
            },
            ..CompareOptions::default()
        };
        let cmp = compare_lit(c, r, r, options)?;
        gains.push(cmp.overall.gain);
        for d in &cmp.per_depth {
            worst_psnr = worst_psnr.min(d.psnr_db);
            worst_ssim = worst_ssim.min(d.ssim);
        }
        scores.push(WavelengthScore {
            wavelength_nm: l * 1e9,
            per_depth: cmp.per_depth,
        });
    }
    Ok((scores, worst_psnr, worst_ssim, gains, dark))
}

/// The score of light a candidate shows through a pupil where the reference is dark: the
/// reference's peak where it is lit (`lit`: that peak and the gain fitted there, the same
/// hologram's) over the candidate's peak here, that gain applied, in dB (a peak error, so no
/// better than a PSNR of the same light); 0 dB when the reference is lit nowhere.
fn dark_score_db(lit: Option<(f64, f64)>, peak: f64) -> f64 {
    match lit {
        Some((reference_peak, gain)) if gain * peak > 0.0 => {
            20.0 * (reference_peak / (gain * peak)).log10()
        }
        _ => 0.0,
    }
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

/// The reference `plan` compares `design`'s candidates on `scene` with (see the module
/// notes), refused when it has not converged to 10 dB beyond the tolerance.
pub fn reference(design: &Design, scene: &Scene, plan: &Plan) -> Result<Reference, ValidateError> {
    let start = Instant::now();
    let (contexts, _) = contexts(design, scene, plan)?;
    let mut hash = Fnv::default();
    let mut converged_db = f64::INFINITY;
    let mut sites = Vec::new();
    for cx in &contexts {
        let (site, db) = cx.reference(&mut hash)?;
        converged_db = converged_db.min(db);
        sites.push(site);
    }
    let record = contexts[0].reference_record(hash.0, converged_db, start.elapsed().as_secs_f64());
    let needed_db = plan.tolerance_psnr_db + 10.0;
    if record.converged_db < needed_db {
        return Err(ValidateError::NotConverged {
            converged_db: record.converged_db,
            needed_db,
            tolerance_db: plan.tolerance_psnr_db,
            samples: plan.pupil_samples,
            half: (plan.pupil_samples / 2).max(1),
        });
    }
    Ok(Reference { sites, record })
}

/// The reference hologram at every compared site against the ideal image there.
fn ideal_record(
    contexts: &[Context],
    reference: &Reference,
    spacing_px: f64,
) -> Result<IdealRecord, ValidateError> {
    let start = Instant::now();
    let mut record = IdealRecord {
        psnr_db: f64::INFINITY,
        ssim: f64::INFINITY,
        form: format!(
            "the reference hologram: every compared SLM pixel sums the scene's emitters it sees (visibility per pupil cell, {} across the pupil), exact distances, within its diffraction cone, one random phase per emitter; emitters {spacing_px} image pixels apart; expected intensity by classes of emitters whose spots lie apart, each class's hologram reconstructed as a candidate's is",
            contexts[0].plan.pupil_samples
        ),
        converged_db: f64::INFINITY,
        spacing_px,
        emitters: 0,
        classes: 0,
        pairs: 0,
        seconds: 0.0,
    };
    for (cx, site) in contexts.iter().zip(&reference.sites) {
        let (psnr, ssim, converged, emitters, classes, pairs) =
            cx.hologram_against(site, spacing_px)?;
        record.psnr_db = record.psnr_db.min(psnr);
        record.ssim = record.ssim.min(ssim);
        record.converged_db = record.converged_db.min(converged);
        record.emitters += emitters;
        record.classes += classes;
        record.pairs += pairs;
    }
    record.seconds = start.elapsed().as_secs_f64();
    Ok(record)
}

/// Where a validation looks: the contexts of the sites compared, the centre first, and the
/// record of every site asked for (a site is skipped when the eye-box centre sees nothing of
/// the scene through it, when it has no depth step, or when its pixels are a site's before
/// it).
/// The classes `method`'s expected intensity is computed in at the centre site of `plan`
/// ([`expected::Partition`]): what a validation's cost grows with (each class is one run of
/// the kernel and one reconstruction per part), known before it runs.
pub fn classes(
    design: &Design,
    scene: &Scene,
    plan: &Plan,
    method: &Method,
) -> Result<u32, ValidateError> {
    let centre = Context::new(design, scene, plan)?;
    Ok(centre.partition(method, false).classes())
}

fn contexts<'a>(
    design: &'a Design,
    scene: &'a Scene,
    plan: &'a Plan,
) -> Result<(Vec<Context<'a>>, Vec<SiteRecord>), ValidateError> {
    let centre = Context::new(design, scene, plan)?;
    let mut records = vec![centre.record()];
    let mut out = vec![centre];
    for &site in &plan.sites {
        if records.iter().any(|r| r.site == site) {
            continue;
        }
        match Context::at(design, scene, plan, site) {
            Ok(cx) => match out.iter().find(|o| o.crop == cx.crop) {
                Some(same) => records.push(SiteRecord::skipped(
                    site,
                    format!(
                        "its crop holds the same pixels as the {} site's",
                        same.site.name()
                    ),
                )),
                None => {
                    records.push(cx.record());
                    out.push(cx);
                }
            },
            Err(ValidateError::Plan {
                field: "scene" | "sites",
                reason,
            }) => records.push(SiteRecord::skipped(site, reason)),
            Err(e) => return Err(e),
        }
    }
    Ok((out, records))
}

/// Validate `plan.methods` for `design` on `scene`: where to look, the reference, then each
/// method through the pipeline, its expected intensity compared with the reference.
/// `progress` is called with a short note after each step (for a progress bar at the edge).
pub fn validate(
    design: &Design,
    scene: &Scene,
    plan: &Plan,
    mut progress: impl FnMut(&str),
) -> Result<Report, ValidateError> {
    let reference = reference(design, scene, plan)?;
    progress("reference");
    validate_against(design, scene, plan, &reference, progress)
}

/// [`validate`] against a reference already made ([`reference`]) for the same crop, pupils,
/// depths and wavelengths (refused otherwise).
pub fn validate_against(
    design: &Design,
    scene: &Scene,
    plan: &Plan,
    reference: &Reference,
    mut progress: impl FnMut(&str),
) -> Result<Report, ValidateError> {
    let (contexts, sites) = contexts(design, scene, plan)?;
    if contexts.len() != reference.sites.len()
        || contexts
            .iter()
            .zip(&reference.sites)
            .any(|(cx, r)| cx.key() != r.key)
    {
        return Err(ValidateError::Plan {
            field: "reference",
            reason: "was made for other pixels, pupils, depths or wavelengths than this design's; align the crops (align_px) or make the reference for this design".into(),
        });
    }
    let cx = &contexts[0];
    let mut methods = Vec::new();
    for method in &plan.methods {
        // The centre first: its time, draws, pictures and budget are the method's.
        let mut score = cx.candidate(method, &reference.sites[0], true)?;
        progress(&method.label());
        if plan.budget && method.kernel == crate::cgh::method::Kernel::LightField {
            score.budget = cx.budget(
                method,
                &reference.sites[0],
                score.worst_psnr_db,
                &mut progress,
            )?;
        }
        for (other, r) in contexts[1..].iter().zip(&reference.sites[1..]) {
            let more = other.candidate(method, r, false)?;
            progress(&format!(
                "{} at the {} site",
                method.label(),
                other.site.name()
            ));
            score.join(more);
        }
        methods.push(score);
    }
    Ok(Report {
        design: design.name.clone(),
        scene: scene.name.clone(),
        tolerance_psnr_db: plan.tolerance_psnr_db,
        comparison: cx.comparison(),
        tiles: tiles_text(&contexts),
        phases: cx.phases.name().to_string(),
        acuity_arcmin: plan.acuity_arcmin,
        passed: methods.iter().all(|m| m.passed),
        sites,
        reference: reference.record.clone(),
        ideal: match plan.hologram_spacing_px {
            Some(spacing) => Some(ideal_record(&contexts, reference, spacing)?),
            None => None,
        },
        pictures: cx.pictures(&reference.sites[0]),
        site_pictures: contexts[1..]
            .iter()
            .zip(&reference.sites[1..])
            .map(|(cx, r)| (cx.site, cx.pictures(r)))
            .collect(),
        methods,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Light where the reference is dark scores against the lit reference's peak, with the
    /// gain fitted there; a hundredth of it is 40 dB; without a lit reference, 0 dB.
    #[test]
    fn light_where_the_reference_is_dark_scores_against_the_lit_peak() {
        assert!((dark_score_db(Some((2.0, 0.5)), 0.04) - 40.0).abs() < 1e-9);
        assert_eq!(dark_score_db(None, 1.0), 0.0);
        assert_eq!(dark_score_db(Some((1.0, 0.0)), 1.0), 0.0);
    }

    /// Timing runs: at least the budget and three runs; one slow run is not repeated past ten
    /// budgets; no budget, no repeat; the median, not the mean.
    #[test]
    fn timing_repeats_to_its_budget_and_takes_the_median() {
        let mut n = 0;
        let m = median_seconds(0.1, 1.0, || {
            n += 1;
            Ok(if n == 3 { 5.0 } else { 0.2 })
        })
        .unwrap();
        // 0.1, 0.2, 0.2, 5.0: the budget is met at the fourth run; the median ignores 5 s.
        assert_eq!(n, 3);
        assert_eq!(m, 0.2);
        let mut n = 0;
        median_seconds(20.0, 1.0, || {
            n += 1;
            Ok(20.0)
        })
        .unwrap();
        assert_eq!(n, 0);
        let mut n = 0;
        median_seconds(0.4, 1.0, || {
            n += 1;
            Ok(0.4)
        })
        .unwrap();
        assert_eq!(n, 2);
        assert_eq!(median_seconds(0.3, 0.0, || unreachable!()).unwrap(), 0.3);
    }

    fn stack(w: usize, h: usize, f: impl Fn(usize, usize) -> f64) -> metrics::FocalStack {
        let image = metrics::Image::from_fn(w, h, f).unwrap();
        metrics::FocalStack::new(vec![metrics::FocalSlice {
            focus_depth_m: 0.5,
            image,
        }])
        .unwrap()
    }

    #[test]
    fn the_lit_region_is_the_box_above_one_percent_grown_by_a_tenth() {
        // Lit on x in 40..80, y in 50..70 (a 40-pixel side: margin 4), dim below 1% elsewhere.
        let s = stack(200, 100, |x, y| {
            if (40..80).contains(&x) && (50..70).contains(&y) {
                1.0
            } else {
                0.005
            }
        });
        assert_eq!(lit(&s), (36, 46, 48, 28));
        // Nothing lit: the whole image.
        assert_eq!(lit(&stack(10, 8, |_, _| 0.0)), (0, 0, 10, 8));
    }

    #[test]
    fn speckle_contrast_is_the_rms_of_the_scaled_ratio() {
        let expected = stack(20, 20, |x, _| 1.0 + x as f64);
        // A draw proportional to the expected intensity has no speckle at any scale.
        assert!(contrast(&stack(20, 20, |x, _| 3.0 * (1.0 + x as f64)), &expected) < 1e-12);
        // Alternating 1 ± 0.5 of it: RMS 0.5 (the mean ratio is already 1 over pairs of
        // columns, so the scaling changes nothing).
        let draw = stack(20, 20, |x, y| {
            let r = if (x + y) % 2 == 0 { 1.5 } else { 0.5 };
            r * (1.0 + x as f64)
        });
        let c = contrast(&draw, &expected);
        assert!((c - 0.5).abs() < 0.02, "{c}");
    }
}
