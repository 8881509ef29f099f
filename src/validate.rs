//! Validation of a candidate design: its scene is rendered, turned into holograms by the
//! methods under test (each through [`crate::pipeline`]) and by the reference kernel,
//! reconstructed through the same eye at focus depths that span the scene, and the
//! candidates' focal stacks are measured against the reference's (PSNR and SSIM per depth),
//! with the time of each stage. [`validate`] reads as the steps: sites, then per tile the
//! reference, then each method through the pipeline, reconstructed and compared.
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

use num_complex::Complex64;
use serde::Serialize;

use crate::cgh::method::{Kernel, Method};
use crate::cgh::{self, Hologram, PhaseModel, SlmGrid};
use crate::display::design::Grid;
use crate::display::{Design, DesignSpec};
use crate::lightfield::{self, CameraLayout, HogelRect, LightField};
use crate::metrics::{self, CompareOptions, DepthScore};
use crate::pipeline::{self, Computed, Rendered};
use crate::reconstruct::{self, Eye, Setup};
use crate::scene::Scene;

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

impl Plan {
    /// The initial phases: [`PhaseModel::Smooth`] with the seed unless given.
    pub fn phases(&self) -> PhaseModel {
        self.phases
            .unwrap_or(PhaseModel::Smooth { seed: self.seed })
    }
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
}

/// Light-field pixels the reference renders at a time (about 44 bytes each).
const REFERENCE_BAND_PX: usize = 8_000_000;

/// What every tile of one validation shares.
struct Context<'a> {
    design: &'a Design,
    scene: &'a Scene,
    plan: &'a Plan,
    grid: SlmGrid,
    /// The pupil plane's distance from the SLM under a plane wave (`None`: at the focus).
    eye_relief_m: Option<f64>,
    phases: PhaseModel,
    /// The design's hogel grid and its hogels' size in pixels.
    hogel_grid: Grid,
    hogel_px: Grid,
    /// For each method, the first method that samples the surface alike: they share a
    /// reference.
    reference_of: Vec<usize>,
}

/// A tile validated: where, its hogels, its pixels, and the pixels compared.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tile {
    site: Site,
    /// The tile, hogels of the design's grid.
    hogels: HogelRect,
    /// The tile, pixels.
    pixels: HogelRect,
    /// The pixels compared (all of the tile's unless `plan.reference_px` says fewer).
    compared: HogelRect,
}

impl Tile {
    fn rect(&self) -> [u32; 4] {
        let h = self.hogels;
        [h.x0, h.y0, h.width, h.height]
    }
}

/// The reference on one tile: its record, the focus depths it chose, and its focal stacks
/// (one per wavelength) for each method that owns a reference.
struct ReferenceTile {
    score: TileScore,
    depths: Vec<f64>,
    stacks: Vec<Option<Vec<metrics::FocalStack>>>,
}

/// Each method's surface samples and holograms: per tile for the kernels that tile, once for
/// the whole SLM for the others (cropped per tile).
struct Candidates {
    tile: Vec<Option<Rendered>>,
    whole: Vec<Option<Rendered>>,
    whole_holograms: Vec<Option<Computed>>,
}

impl Candidates {
    fn new(methods: usize) -> Candidates {
        Candidates {
            tile: vec![None; methods],
            whole: vec![None; methods],
            whole_holograms: vec![None; methods],
        }
    }

    fn samples(&self, m: usize) -> &LightField {
        match (&self.tile[m], &self.whole[m]) {
            (Some(r), _) | (None, Some(r)) => &r.light_field,
            (None, None) => unreachable!("rendered before it is asked for"),
        }
    }
}

impl<'a> Context<'a> {
    fn new(design: &'a Design, scene: &'a Scene, plan: &'a Plan) -> Result<Self, ValidateError> {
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
        let layout = lightfield::views(design, CameraLayout::Offset, None)?;
        // Methods that sample the surface alike share a reference: the same cameras, tiled or
        // not, the layer kernel's finer view apart.
        let sampling = |m: &Method| {
            (
                m.kernel.layout(),
                m.kernel.tiles(),
                m.kernel == Kernel::Layer,
            )
        };
        let reference_of = plan
            .methods
            .iter()
            .map(|m| {
                plan.methods
                    .iter()
                    .position(|o| sampling(o) == sampling(m))
                    .expect("the method itself")
            })
            .collect();
        Ok(Context {
            design,
            scene,
            plan,
            grid,
            eye_relief_m,
            phases: plan.phases(),
            hogel_grid: layout.grid,
            hogel_px: layout.hogel_px,
            reference_of,
        })
    }

    fn slm_px(&self) -> f64 {
        self.grid.pixels.x as f64 * self.grid.pixels.y as f64
    }

    /// The tiles of the plan's sites; a small grid puts several sites on one tile, validated
    /// once.
    fn tiles(&self) -> Vec<Tile> {
        let mut tiles: Vec<Tile> = Vec::new();
        for &site in &self.plan.sites {
            let hogels = site.rect(self.hogel_grid, self.plan.tile_hogels);
            if tiles.iter().any(|t| t.hogels == hogels) {
                continue;
            }
            let pixels = pipeline::hogels_to_pixels(self.design, Kernel::LightField, hogels);
            tiles.push(Tile {
                site,
                hogels,
                pixels,
                compared: self.compared(pixels),
            });
        }
        tiles
    }

    /// The pixels of `tile` compared: `plan.reference_px` square at the tile's corner
    /// farthest from the SLM's centre (a hogel's corner, where its pixels' views differ most
    /// from its camera's, at the largest cone tilt), or the whole tile.
    fn compared(&self, tile: HogelRect) -> HogelRect {
        match self.plan.reference_px {
            Some(n) if n < tile.width || n < tile.height => {
                let (w, h) = (n.min(tile.width), n.min(tile.height));
                let right = 2 * tile.x0 + tile.width >= self.grid.pixels.x;
                let top = 2 * tile.y0 + tile.height <= self.grid.pixels.y;
                HogelRect {
                    x0: tile.x0 + if right { tile.width - w } else { 0 },
                    y0: tile.y0 + if top { 0 } else { tile.height - h },
                    width: w,
                    height: h,
                }
            }
            _ => tile,
        }
    }

    /// Render each method's surface samples for `tile` (the whole-SLM ones only once).
    fn render_samples(&self, tile: &Tile, c: &mut Candidates) -> Result<(), ValidateError> {
        for (m, method) in self.plan.methods.iter().enumerate() {
            c.tile[m] = None;
            if method.kernel.tiles() {
                c.tile[m] = Some(pipeline::render(
                    self.design,
                    self.scene,
                    method,
                    Some(tile.pixels),
                )?);
            } else if c.whole[m].is_none() {
                c.whole[m] = Some(pipeline::render(self.design, self.scene, method, None)?);
            }
        }
        Ok(())
    }

    /// The reference on `tile`: every compared pixel's own view (rendered a band of rows at a
    /// time: a tile's views all at once would not fit in memory) deciding which of each
    /// sampling's points it sees ([`cgh::reference`]), reconstructed at the focus depths.
    /// `None` when no depths are given and no pixel sees any of the scene.
    fn reference(
        &self,
        tile: &Tile,
        c: &Candidates,
    ) -> Result<Option<ReferenceTile>, ValidateError> {
        let (design, px) = (self.design, tile.compared);
        let one_view = HogelRect {
            height: 1,
            width: 1,
            ..px
        };
        let per_view = {
            let v = lightfield::views(design, CameraLayout::PixelHogels, Some(one_view))?;
            (v.elemental_px.x * v.elemental_px.y) as usize
        };
        let band = (REFERENCE_BAND_PX / (per_view * px.width as usize)).max(1) as u32;
        let n = self.plan.methods.len();
        let owners: Vec<usize> = (0..n).filter(|&m| self.reference_of[m] == m).collect();
        let mut fields: Vec<Vec<Vec<Complex64>>> =
            vec![vec![Vec::new(); design.wavelengths_m.len()]; n];
        let (mut render_s, mut cgh_s, mut pairs) = (0.0, 0.0, 0u64);
        let mut depth_range = (f64::MAX, f64::MIN);
        let mut y = px.y0;
        while y < px.y0 + px.height {
            let rows = band.min(px.y0 + px.height - y);
            let views = lightfield::views(
                design,
                CameraLayout::PixelHogels,
                Some(HogelRect {
                    y0: y,
                    height: rows,
                    ..px
                }),
            )?;
            let start = Instant::now();
            let lf = lightfield::render(self.scene, views);
            render_s += start.elapsed().as_secs_f64();
            if let Some(d) = depth_span(&lf) {
                depth_range = (depth_range.0.min(d[0]), depth_range.1.max(d[d.len() - 1]));
            }
            let start = Instant::now();
            for &k in &owners {
                let (band_fields, band_pairs) = cgh::reference::reference(
                    c.samples(k),
                    &lf,
                    &self.grid,
                    &design.wavelengths_m,
                    self.phases,
                )
                .expect("the tile's pixels lie in the method's hogels");
                for (acc, f) in fields[k].iter_mut().zip(band_fields) {
                    acc.extend(f);
                }
                pairs += band_pairs;
            }
            cgh_s += start.elapsed().as_secs_f64();
            y += rows;
        }
        let Some(depths) = self.focus_depths(depth_range) else {
            return Ok(None);
        };
        let start = Instant::now();
        let mut stacks: Vec<Option<Vec<metrics::FocalStack>>> = vec![None; n];
        for &k in &owners {
            let holograms: Vec<Hologram> = std::mem::take(&mut fields[k])
                .into_iter()
                .zip(&design.wavelengths_m)
                .map(|(field, &l)| Hologram::over(px, l, field))
                .collect();
            stacks[k] = Some(self.stacks(&holograms, &depths)?);
        }
        let times = Times {
            render_s,
            cgh_s,
            reconstruct_s: start.elapsed().as_secs_f64(),
        };
        Ok(Some(ReferenceTile {
            score: TileScore {
                site: tile.site,
                rect: tile.rect(),
                depths: Vec::new(),
                worst_psnr_db: f64::INFINITY,
                worst_ssim: 1.0,
                times,
                pairs,
            },
            depths,
            stacks,
        }))
    }

    /// The plan's focus depths, or the nearest, middle and farthest depth the reference saw
    /// (`None` when it saw nothing).
    fn focus_depths(&self, (near, far): (f64, f64)) -> Option<Vec<f64>> {
        match &self.plan.focus_depths_m {
            Some(d) => Some(d.clone()),
            None if near > far => None,
            None if far - near < 1e-9 => Some(vec![near]),
            None => Some(vec![near, 0.5 * (near + far), far]),
        }
    }

    /// The focal stacks of holograms as the validation's eye sees them.
    fn stacks(
        &self,
        holograms: &[Hologram],
        depths: &[f64],
    ) -> Result<Vec<metrics::FocalStack>, ValidateError> {
        stacks(
            holograms,
            &self.grid,
            self.eye_relief_m,
            self.plan.pupil_diameter_m,
            depths,
            self.design.angular_sampling_per_rad,
        )
    }

    /// Method `m`'s holograms on `tile`'s compared pixels: computed on the tile, or its share
    /// of the whole-SLM computation.
    fn candidate_holograms(
        &self,
        tile: &Tile,
        m: usize,
        c: &mut Candidates,
    ) -> Result<(Vec<Hologram>, Times, u64), ValidateError> {
        let method = &self.plan.methods[m];
        let px = tile.compared;
        if let Some(r) = &c.tile[m] {
            let out = pipeline::compute(self.design, r, method, self.phases, Some(px))?;
            let times = Times {
                render_s: out.render_s,
                cgh_s: out.cgh_s,
                reconstruct_s: 0.0,
            };
            return Ok((out.holograms, times, out.pairs));
        }
        if c.whole_holograms[m].is_none() {
            let r = c.whole[m].as_ref().expect("rendered before");
            c.whole_holograms[m] = Some(pipeline::compute(
                self.design,
                r,
                method,
                self.phases,
                None,
            )?);
        }
        let full = c.whole_holograms[m].as_ref().expect("computed above");
        // Per tile, its share of the whole computation.
        let share = px.width as f64 * px.height as f64 / self.slm_px();
        Ok((
            full.holograms
                .iter()
                .map(|h| pipeline::crop(h, px))
                .collect(),
            Times {
                render_s: full.render_s * share,
                cgh_s: full.cgh_s * share,
                reconstruct_s: 0.0,
            },
            (full.pairs as f64 * share) as u64,
        ))
    }

    /// Method `m` on `tile`, reconstructed and compared with the reference.
    fn candidate(
        &self,
        tile: &Tile,
        m: usize,
        c: &mut Candidates,
        reference: &ReferenceTile,
    ) -> Result<TileScore, ValidateError> {
        let (holograms, mut times, pairs) = self.candidate_holograms(tile, m, c)?;
        let start = Instant::now();
        let candidate = self.stacks(&holograms, &reference.depths)?;
        times.reconstruct_s = start.elapsed().as_secs_f64();
        let against = reference.stacks[self.reference_of[m]]
            .as_ref()
            .expect("computed with the reference");
        let (depths, worst_psnr_db, worst_ssim) =
            compare(&candidate, against, &self.design.wavelengths_m)?;
        Ok(TileScore {
            site: tile.site,
            rect: tile.rect(),
            depths,
            worst_psnr_db,
            worst_ssim,
            times,
            pairs,
        })
    }

    /// A method's record over its tiles, with its time per RGB frame extrapolated to the whole
    /// SLM.
    fn method_score(&self, method: &Method, tiles: Vec<TileScore>) -> MethodScore {
        let worst_psnr_db = tiles
            .iter()
            .map(|t| t.worst_psnr_db)
            .fold(f64::INFINITY, f64::min);
        let worst_ssim = tiles.iter().map(|t| t.worst_ssim).fold(1.0, f64::min);
        let hogel_px = (self.hogel_px.x * self.hogel_px.y) as f64;
        let (mut tile_px, mut tile_hogels, mut render, mut cgh_s, mut pairs) =
            (0.0, 0.0, 0.0, 0.0, 0u64);
        for t in &tiles {
            let (w, h) = (t.rect[2] as f64, t.rect[3] as f64);
            tile_px += w * h * hogel_px;
            tile_hogels += w * h;
            render += t.times.render_s;
            cgh_s += t.times.cgh_s;
            pairs += t.pairs;
        }
        let slm_px = self.slm_px();
        let frame_s = if method.kernel.tiles() {
            let hogels = self.hogel_grid.x as f64 * self.hogel_grid.y as f64;
            render / tile_hogels * hogels + cgh_s / tile_px * slm_px
        } else {
            // Whole-SLM methods were timed on the whole SLM.
            (render + cgh_s) / tile_px * slm_px
        };
        MethodScore {
            method: *method,
            label: method.label(),
            passed: worst_psnr_db >= self.plan.tolerance_psnr_db,
            worst_psnr_db,
            worst_ssim,
            pairs_per_s: if cgh_s > 0.0 {
                pairs as f64 / cgh_s
            } else {
                0.0
            },
            // The wavelengths computed are the frame's: RGB when the design has three.
            frame_s: frame_s * 3.0 / self.design.wavelengths_m.len() as f64,
            tiles,
        }
    }

    /// How the holograms were compared, in words.
    fn comparison(&self) -> String {
        format!(
            "focal stacks through a {:.1} mm pupil at the eye box centre, against the reference \
             kernel on each method's own surface samples (every pixel summing the samples its \
             own view sees in its cone, plus the surface only it sees; exact distance, f64), \
             with the same smooth surface-anchored initial phases (seed {}); one least-squares \
             gain per stack",
            self.plan.pupil_diameter_m * 1e3,
            self.plan.seed
        )
    }

    /// Which tiles were validated and why, in words.
    fn tiles_text(&self, reference: &[TileScore]) -> String {
        let (hw, hh) = (self.hogel_px.x, self.hogel_px.y);
        let (tx, ty) = (
            self.plan.tile_hogels.min(self.hogel_grid.x),
            self.plan.tile_hogels.min(self.hogel_grid.y),
        );
        format!(
            "{} tiles of {}x{} hogels ({}x{} px) at {} of the SLM; the sites span on-axis to \
             the largest offsets along x, y and the diagonal, where the kernels' \
             position-dependent errors (cone tilt, off-axis angle) are largest, and the SLM's \
             mirror symmetry repeats them at the other edges and corners; sites that fall on \
             the same tile of a small grid are validated once",
            reference.len(),
            tx,
            ty,
            tx * hw,
            ty * hh,
            reference
                .iter()
                .map(|t| site_name(t.site))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// A candidate's focal stacks against the reference's, per wavelength: the scores, the worst
/// PSNR and the lowest SSIM.
fn compare(
    candidate: &[metrics::FocalStack],
    reference: &[metrics::FocalStack],
    wavelengths_m: &[f64],
) -> Result<(Vec<WavelengthScore>, f64, f64), ValidateError> {
    let mut scores = Vec::new();
    let (mut worst_psnr, mut worst_ssim) = (f64::INFINITY, f64::INFINITY);
    for ((c, r), &l) in candidate.iter().zip(reference).zip(wavelengths_m) {
        // No light of the scene reaches the pupil from these pixels in the reference (their
        // cones miss the scene): there is no image to compare, and the candidate must be dark
        // too; light where the reference has none fails at 0 dB.
        if r.max() <= 0.0 {
            if c.max() > 0.0 {
                worst_psnr = worst_psnr.min(0.0);
                worst_ssim = worst_ssim.min(0.0);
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
    Ok((scores, worst_psnr, worst_ssim))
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

/// Validate `plan.methods` for `design` on `scene`: for each tile, the reference, then each
/// method through the pipeline, reconstructed and compared with it. `progress` is called with
/// a short note after each step (for a progress bar at the edge).
pub fn validate(
    design: &Design,
    scene: &Scene,
    plan: &Plan,
    mut progress: impl FnMut(&str),
) -> Result<Report, ValidateError> {
    let cx = Context::new(design, scene, plan)?;
    let mut candidates = Candidates::new(plan.methods.len());
    let mut reference = Vec::new();
    let mut per_method: Vec<Vec<TileScore>> = vec![Vec::new(); plan.methods.len()];
    for tile in cx.tiles() {
        cx.render_samples(&tile, &mut candidates)?;
        let Some(reference_tile) = cx.reference(&tile, &candidates)? else {
            continue; // nothing visible on this tile
        };
        progress(&format!("reference, {:?}", tile.site));
        for (m, method) in plan.methods.iter().enumerate() {
            per_method[m].push(cx.candidate(&tile, m, &mut candidates, &reference_tile)?);
            progress(&format!("{}, {:?}", method.label(), tile.site));
        }
        reference.push(reference_tile.score);
    }
    if reference.is_empty() {
        return Err(ValidateError::Plan {
            field: "scene",
            reason: "no tile sees any of the scene; fit it to the viewing volume (--fit)".into(),
        });
    }
    let methods: Vec<MethodScore> = plan
        .methods
        .iter()
        .zip(per_method)
        .map(|(method, tiles)| cx.method_score(method, tiles))
        .collect();
    Ok(Report {
        design: design.name.clone(),
        scene: scene.name.clone(),
        tolerance_psnr_db: plan.tolerance_psnr_db,
        comparison: cx.comparison(),
        tiles: cx.tiles_text(&reference),
        passed: methods.iter().all(|m| m.passed),
        reference,
        methods,
    })
}
