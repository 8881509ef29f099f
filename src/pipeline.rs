//! The one path from a design, a scene and a [`Method`] to holograms: the views the method
//! needs, the rendered light field, the kernel per wavelength, the encoding, and the crop to the
//! pixels asked for. `hologram`, `reconstruct`, `validate` and the studies that compute a
//! hologram from a scene all come through here, so a method means the same thing everywhere.
//!
//! **Pixels.** A region is a rectangle of SLM pixels (a [`HogelRect`] counted in pixels, row 0
//! at the top). Kernels that tile ([`Kernel::tiles`]) render only the hogels the rectangle
//! touches; the others compute the whole SLM. Either way the holograms returned cover exactly
//! the rectangle. A pixel's value depends only on its own hogel's elemental image, so a crop
//! of a larger computation equals the computation of the crop.
//!
//! **Layers.** The layer kernel's planes are SLM-sized: its one view is rendered at least as
//! finely as the SLM's columns (5 % finer), so that every pixel of a plane can receive a
//! sample.

use std::time::Instant;

use crate::cgh::encode::encode_owned;
use crate::cgh::method::{Hop, Kernel, Method, default_hop};
use crate::cgh::{self, Hologram, PhaseModel, SlmGrid};
use crate::display::Design;
use crate::display::design::Grid;
use crate::lightfield::{self, CameraLayout, HogelRect, LightField, Views, radiometry};
use crate::propagation::PropagationError;
use crate::scene::Scene;

/// Why a method cannot be computed as asked.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// A renderer refusal (a tile outside the grid, too large a light field).
    #[error(transparent)]
    Render(#[from] lightfield::RenderError),
    /// A propagation refusal (the layer kernel).
    #[error(transparent)]
    Propagation(#[from] PropagationError),
    /// OLAS's hop does not fit the hogel.
    #[error(
        "method: {hop} must divide the {}x{} px hogel and leave an even remainder (each window is centred on its cell)",
        hogel.x, hogel.y
    )]
    Hop {
        /// The hop asked for, as the label gives it (`hop:N`, `hop:w/N`).
        hop: String,
        /// The hogel, pixels.
        hogel: Grid,
    },
    /// The pixel rectangle leaves the SLM.
    #[error("tile: pixels {rect:?} are outside the {width}x{height} SLM")]
    Pixels {
        /// The rectangle asked for.
        rect: HogelRect,
        /// SLM columns.
        width: u32,
        /// SLM rows.
        height: u32,
    },
}

/// A method's light field and the time it took.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The light field (the method's surface samples), its colours replaced by the samples'
    /// amplitudes ([`radiometry::weigh`]).
    pub light_field: LightField,
    /// Seconds spent rendering it.
    pub render_s: f64,
}

/// A method's holograms, one per wavelength of the design, with what they cost.
#[derive(Debug, Clone)]
pub struct Computed {
    /// The encoded holograms over the pixels asked for, in the design's wavelength order.
    pub holograms: Vec<Hologram>,
    /// Seconds spent rendering.
    pub render_s: f64,
    /// Seconds spent computing and encoding, all wavelengths.
    pub cgh_s: f64,
    /// Point-pixel pairs evaluated, all wavelengths (0 for the layer kernel and the
    /// stereograms).
    pub pairs: u64,
}

/// SLM pixels per hogel of `kernel`'s cameras on `design` (one for the reference).
pub fn hogel_px(design: &Design, kernel: Kernel) -> Grid {
    let slm = SlmGrid::of(design).pixels;
    match kernel {
        Kernel::Reference => Grid { x: 1, y: 1 },
        Kernel::SingleHogel | Kernel::Layer => slm,
        Kernel::LightField | Kernel::CenterCamera | Kernel::Stereogram | Kernel::Olas => Grid {
            x: slm.x / design.hogels.x,
            y: slm.y / design.hogels.y,
        },
    }
}

/// The pixels of a rectangle of `kernel`'s hogels.
pub fn hogels_to_pixels(design: &Design, kernel: Kernel, hogels: HogelRect) -> HogelRect {
    let g = hogel_px(design, kernel);
    HogelRect {
        x0: hogels.x0 * g.x,
        y0: hogels.y0 * g.y,
        width: hogels.width * g.x,
        height: hogels.height * g.y,
    }
}

/// The views `method` renders for `pixels` (`None`: the whole SLM).
pub fn views(
    design: &Design,
    method: &Method,
    pixels: Option<HogelRect>,
) -> Result<Views, PipelineError> {
    if method.kernel == Kernel::Olas {
        return olas_views(design, method, pixels);
    }
    let layout = method.kernel.layout();
    let hogels = match pixels {
        Some(px) if method.kernel.tiles() => Some(covering_hogels(design, method.kernel, px)?),
        Some(px) => {
            check_pixels(design, px)?;
            None
        }
        None => None,
    };
    let views = lightfield::views(design, layout, hogels)?;
    let slm = SlmGrid::of(design).pixels;
    if method.kernel == Kernel::Layer && views.elemental_px.x < slm.x {
        let mut fine = design.clone();
        fine.angular_sampling_per_rad *= 1.05 * slm.x as f64 / views.elemental_px.x as f64;
        return Ok(lightfield::views(&fine, layout, hogels)?);
    }
    Ok(views)
}

/// OLAS's hop on `design`: the method's, or [`default_hop`] of the hogel; it must divide the
/// hogel and leave an even remainder, so that each window is centred on its cell.
pub fn olas_hop(design: &Design, method: &Method) -> Result<u32, PipelineError> {
    let w = hogel_px(design, Kernel::Olas);
    let hop = match method.hop {
        // A fraction that does not divide the hogel: refused below as no hop fits.
        Some(h) => h.px(w.x).unwrap_or(0),
        None => default_hop(w.x, w.y),
    };
    let fits = |w: u32| w.is_multiple_of(hop) && (w - hop).is_multiple_of(2);
    if hop == 0 || !fits(w.x) || !fits(w.y) {
        let asked = method.hop.map_or(format!("hop:{hop}"), |h| match h {
            Hop::Px(_) => h.to_string(),
            Hop::PerHogel(_) if hop > 0 => format!("{h} ({hop} px)"),
            Hop::PerHogel(_) => format!("{h} (not a whole number of pixels)"),
        });
        return Err(PipelineError::Hop {
            hop: asked,
            hogel: w,
        });
    }
    Ok(hop)
}

/// OLAS's views: the stereogram's cameras on the grid of hop cells, every cell whose window
/// touches `pixels` (a window is the hogel's size, centred on its cell).
fn olas_views(
    design: &Design,
    method: &Method,
    pixels: Option<HogelRect>,
) -> Result<Views, PipelineError> {
    let hop = olas_hop(design, method)?;
    let w = hogel_px(design, Kernel::Olas);
    let slm = SlmGrid::of(design).pixels;
    let mut cells = design.clone();
    cells.hogels = Grid {
        x: slm.x / hop,
        y: slm.y / hop,
    };
    let rect = match pixels {
        None => None,
        Some(px) => {
            check_pixels(design, px)?;
            // Cell a's window covers a·h + (h − w)/2 .. + w.
            let span = |x0: u32, n: u32, w: u32, cells: u32| {
                let margin = (w - hop) as i64 / 2;
                let first =
                    ((x0 as i64 + margin - w as i64 + 1).max(0) as u64).div_ceil(hop as u64) as u32;
                let last = (((x0 + n - 1) as i64 + margin) / hop as i64).min(cells as i64 - 1);
                (first, last as u32 + 1 - first)
            };
            let (x0, width) = span(px.x0, px.width, w.x, cells.hogels.x);
            let (y0, height) = span(px.y0, px.height, w.y, cells.hogels.y);
            Some(HogelRect {
                x0,
                y0,
                width,
                height,
            })
        }
    };
    Ok(lightfield::views(&cells, CameraLayout::Stereogram, rect)?)
}

/// The rectangle of `kernel`'s hogels that the pixel rectangle `px` touches.
fn covering_hogels(
    design: &Design,
    kernel: Kernel,
    px: HogelRect,
) -> Result<HogelRect, PipelineError> {
    check_pixels(design, px)?;
    let g = hogel_px(design, kernel);
    let (x0, y0) = (px.x0 / g.x, px.y0 / g.y);
    Ok(HogelRect {
        x0,
        y0,
        width: (px.x0 + px.width).div_ceil(g.x) - x0,
        height: (px.y0 + px.height).div_ceil(g.y) - y0,
    })
}

fn check_pixels(design: &Design, px: HogelRect) -> Result<(), PipelineError> {
    let slm = SlmGrid::of(design).pixels;
    if px.width == 0
        || px.height == 0
        || px.x0 as u64 + px.width as u64 > slm.x as u64
        || px.y0 as u64 + px.height as u64 > slm.y as u64
    {
        return Err(PipelineError::Pixels {
            rect: px,
            width: slm.x,
            height: slm.y,
        });
    }
    Ok(())
}

/// Render `method`'s light field of `scene` for `pixels` (`None`: the whole SLM), each sample's
/// amplitude as the method's [`radiometry::Amplitude`] says.
pub fn render(
    design: &Design,
    scene: &Scene,
    method: &Method,
    pixels: Option<HogelRect>,
) -> Result<Rendered, PipelineError> {
    let views = views(design, method, pixels)?;
    let start = Instant::now();
    let triangles = scene.triangles();
    let mut light_field = lightfield::render_primitives(&triangles, &scene.points, views);
    radiometry::weigh(&mut light_field, method.amplitude, triangles.len() as u32);
    Ok(Rendered {
        light_field,
        render_s: start.elapsed().as_secs_f64(),
    })
}

/// Surface cells per light-field sample angle, along each axis, under `phase:surface`. With
/// two, the samples of one view (one sample angle apart) never share a cell, so a hogel's own
/// samples stay independent as under `phase:sample`, and only samples of different views that
/// land on one patch share its phase. Measured on the prototype at 515 nm (2 mm pupil, 16x9
/// hogels, the bunny): cells of a whole sample angle, where the cameras' grids beat against
/// the lattice and put two neighbouring samples of one hogel in one cell here and there, gave
/// the paper's kernel 22.7 dB; half-angle cells 23.8 dB; the same with each sample moved to its
/// cell's centre (a fixed point set every view samples, each hogel then reaching only a
/// quarter of the points) 22.8 dB; independent phases 34.6 dB.
pub const SURFACE_CELLS_PER_SAMPLE: f64 = 2.0;

/// The surface cell's angle on `design` ([`PhaseModel::Surface`]).
pub fn surface_cell_rad(design: &Design) -> f64 {
    1.0 / (design.angular_sampling_per_rad * SURFACE_CELLS_PER_SAMPLE)
}

/// The phase model `method` runs with on `design` when the run's is `run`
/// ([`Method::phase_model`], with [`surface_cell_rad`]).
pub fn phase_model(design: &Design, method: &Method, run: PhaseModel) -> PhaseModel {
    method.phase_model(run, surface_cell_rad(design))
}

/// `method`'s unencoded hologram of `lf` at one wavelength on `design`'s SLM, the fast
/// kernels and OLAS computing only the pixels inside `within` (zero elsewhere; the others
/// compute every pixel `lf` covers).
pub fn kernel_within(
    design: &Design,
    method: &Method,
    lf: &LightField,
    wavelength_m: f64,
    phases: PhaseModel,
    within: Option<HogelRect>,
) -> Result<Hologram, PipelineError> {
    let options = method.options();
    let grid = &SlmGrid::of(design);
    let phases = phase_model(design, method, phases);
    Ok(match method.kernel {
        Kernel::Olas => {
            let w = hogel_px(design, Kernel::Olas);
            cgh::olas::olas(
                lf,
                grid,
                wavelength_m,
                phases,
                (w.x, w.y),
                within,
                method.depth_scaled,
            )
        }
        Kernel::Layer => cgh::layer::layers(lf, grid, wavelength_m, phases, method.layers)?,
        // Whole hogels: a pixel's value depends on its hogel's whole transform.
        Kernel::Stereogram => {
            cgh::stereogram::stereogram(lf, grid, wavelength_m, phases, method.compensation)
        }
        _ if method.runs_fast() => cgh::fast::light_field_fast_within(
            lf,
            grid,
            wavelength_m,
            phases,
            options,
            cgh::fast::simd(),
            within,
        ),
        _ => cgh::light_field(lf, grid, wavelength_m, phases, options),
    })
}

/// `method`'s encoded holograms of a rendered light field at each of the design's
/// wavelengths, cropped to `pixels` (`None`: all the light field covers).
pub fn compute(
    design: &Design,
    rendered: &Rendered,
    method: &Method,
    phases: PhaseModel,
    pixels: Option<HogelRect>,
) -> Result<Computed, PipelineError> {
    let start = Instant::now();
    let holograms = (0..design.wavelengths_m.len())
        .map(|l| compute_one(design, rendered, method, phases, pixels, l))
        .collect::<Result<Vec<_>, PipelineError>>()?;
    Ok(Computed {
        holograms,
        render_s: rendered.render_s,
        cgh_s: start.elapsed().as_secs_f64(),
        pairs: computed_pairs(&rendered.light_field, method, pixels)
            * design.wavelengths_m.len() as u64,
    })
}

/// [`compute`] at one wavelength (`design.wavelengths_m[l]`) only: its hologram, over
/// `pixels` (`None`: the whole SLM). Its pairs are [`compute`]'s divided by the wavelengths.
pub fn compute_one(
    design: &Design,
    rendered: &Rendered,
    method: &Method,
    phases: PhaseModel,
    pixels: Option<HogelRect>,
    l: usize,
) -> Result<Hologram, PipelineError> {
    let lf = &rendered.light_field;
    let h = encode_owned(
        kernel_within(design, method, lf, design.wavelengths_m[l], phases, pixels)?,
        method.encoding,
    );
    Ok(match pixels {
        Some(px) if !covers_exactly(&h, px) => crop(&h, px),
        _ => h,
    })
}

/// `method`'s holograms of `scene` over `pixels` (`None`: the whole SLM): render, kernel,
/// encoding, crop.
pub fn holograms(
    design: &Design,
    scene: &Scene,
    method: &Method,
    phases: PhaseModel,
    pixels: Option<HogelRect>,
) -> Result<Computed, PipelineError> {
    let rendered = render(design, scene, method, pixels)?;
    compute(design, &rendered, method, phases, pixels)
}

fn covers_exactly(h: &Hologram, px: HogelRect) -> bool {
    (h.x0, h.y0, h.width, h.height) == (px.x0, px.y0, px.width, px.height)
}

/// The pixels `px` of a hologram that covers them.
pub fn crop(full: &Hologram, px: HogelRect) -> Hologram {
    let mut field = Vec::with_capacity((px.width * px.height) as usize);
    for j in px.y0..px.y0 + px.height {
        let row = ((j - full.y0) * full.width + px.x0 - full.x0) as usize;
        field.extend_from_slice(&full.field[row..row + px.width as usize]);
    }
    Hologram::over(px, full.wavelength_m, field)
}

/// The pairs a run over `pixels` evaluates: the fast kernels compute only those pixels.
pub(crate) fn computed_pairs(lf: &LightField, method: &Method, pixels: Option<HogelRect>) -> u64 {
    let all = pairs(lf, method);
    match pixels {
        Some(px) if method.runs_fast() && method.kernel.tiles() => {
            let v = &lf.views;
            let covered = v.views.len() as u64 * (v.hogel_px.x * v.hogel_px.y) as u64;
            (all as f64 * (px.width as f64 * px.height as f64) / covered.max(1) as f64) as u64
        }
        _ => all,
    }
}

/// The point-pixel pairs `method`'s kernel evaluates on a light field, per wavelength (none
/// for the FFT kernels).
pub fn pairs(lf: &LightField, method: &Method) -> u64 {
    pairs_of(&lf.views, method)
}

/// [`pairs`] from the cameras alone, before rendering (the search's cost model).
pub fn pairs_of(v: &Views, method: &Method) -> u64 {
    if matches!(method.kernel, Kernel::Layer) || method.kernel.is_stereogram() {
        return 0;
    }
    let window = if method.options().window {
        v.window_px
    } else {
        v.elemental_px
    };
    let pixels = v.views.len() as u64 * (v.hogel_px.x * v.hogel_px.y) as u64;
    pixels * (window.x.min(v.elemental_px.x) * window.y.min(v.elemental_px.y)) as u64
}

/// The most light-field memory one strip of a streamed frame ([`frame`]) renders.
pub const STRIP_BYTES: u64 = 1 << 30;

/// The strips of SLM pixels a whole frame of `method` is computed in, top to bottom: rows of
/// whole hogels, as many per strip as keep the strip's light field within [`STRIP_BYTES`]
/// (halving from the whole SLM), and one strip, the whole SLM, for kernels that do not tile.
pub fn strips(design: &Design, method: &Method) -> Result<Vec<HogelRect>, PipelineError> {
    strips_within(design, method, STRIP_BYTES)
}

/// [`strips`] with a light-field budget of `budget` bytes per strip.
pub fn strips_within(
    design: &Design,
    method: &Method,
    budget: u64,
) -> Result<Vec<HogelRect>, PipelineError> {
    let slm = SlmGrid::of(design).pixels;
    let whole = HogelRect {
        x0: 0,
        y0: 0,
        width: slm.x,
        height: slm.y,
    };
    if !method.kernel.tiles() {
        return Ok(vec![whole]);
    }
    let hogel_rows = hogel_px(design, method.kernel).y;
    let rows = slm.y / hogel_rows;
    let bytes = |k: u32| -> Result<u64, PipelineError> {
        let strip = HogelRect {
            height: k * hogel_rows,
            ..whole
        };
        let v = match views(design, method, Some(strip)) {
            Err(PipelineError::Render(lightfield::RenderError::TooLarge { .. })) => {
                return Ok(u64::MAX);
            }
            other => other?,
        };
        let px = v.views.len() as u64 * (v.elemental_px.x * v.elemental_px.y) as u64;
        Ok(px.saturating_mul(lightfield::BYTES_PER_PX))
    };
    let mut k = rows;
    while k > 1 && bytes(k)? > budget {
        k = k.div_ceil(2);
    }
    Ok((0..rows)
        .step_by(k as usize)
        .map(|r| HogelRect {
            y0: r * hogel_rows,
            height: (rows - r).min(k) * hogel_rows,
            ..whole
        })
        .collect())
}

/// What a streamed frame cost.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameCost {
    /// Seconds rendering, all strips.
    pub render_s: f64,
    /// Seconds computing and encoding, all strips and wavelengths.
    pub cgh_s: f64,
    /// Strips.
    pub strips: usize,
}

/// `method`'s whole frame of `scene`, every wavelength, computed strip by strip ([`strips`])
/// so that memory stays within one strip's light field and holograms: each strip's holograms
/// (in the design's wavelength order) go to `each` as they are made, top to bottom.
pub fn frame<E: From<PipelineError>>(
    design: &Design,
    scene: &Scene,
    method: &Method,
    phases: PhaseModel,
    each: impl FnMut(HogelRect, Vec<Hologram>) -> Result<(), E>,
) -> Result<FrameCost, E> {
    frame_within(design, scene, method, phases, STRIP_BYTES, each)
}

/// [`frame`] with a light-field budget of `budget` bytes per strip ([`strips_within`]).
pub fn frame_within<E: From<PipelineError>>(
    design: &Design,
    scene: &Scene,
    method: &Method,
    phases: PhaseModel,
    budget: u64,
    mut each: impl FnMut(HogelRect, Vec<Hologram>) -> Result<(), E>,
) -> Result<FrameCost, E> {
    let strips = strips_within(design, method, budget)?;
    let mut cost = FrameCost {
        strips: strips.len(),
        ..FrameCost::default()
    };
    for strip in strips {
        let computed = holograms(design, scene, method, phases, Some(strip))?;
        cost.render_s += computed.render_s;
        cost.cgh_s += computed.cgh_s;
        each(strip, computed.holograms)?;
    }
    Ok(cost)
}
