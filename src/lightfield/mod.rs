//! The holographic light field renderer (secs. 5.1–5.2, Figs. 4–6, 11): one camera per hogel,
//! laid out as the illumination demands, renders an elemental image holding, per pixel, the
//! colour and the world position of the visible surface.
//!
//! Layouts ([`CameraLayout`]):
//! - `Offset`, the paper's: plane wave, the camera d_cz = d_min (eq. 10) in front of the hogel
//!   centre; spherical, d_cz, d_cx, d_cy of eqs. 12–13. Off-axis projection of eq. 14, near
//!   and far planes at the scene's depth range as camera distances D = d + d_cz.
//! - `CenterCamera` (Zhang et al. 2015): the camera on the SLM at the hogel centre, its frustum
//!   the maximum diffraction cone; the frusta of neighbouring hogels leave gaps nearer than
//!   d_min, where geometry is lost (eq. 10, Fig. 11).
//! - `SingleHogel` (Maimone et al. 2017): the whole SLM as one hogel, with the offset camera.
//! - `PixelHogels`: every SLM pixel its own hogel, with the offset camera: the exact per-pixel
//!   views the reference kernel uses.
//! - `Stereogram`: the holographic stereogram's cameras, one at each hogel's centre on the SLM,
//!   the frustum the hogel's band of spatial frequencies (±asin(λ/2Δp)) centred on its chief
//!   ray: about −z under a plane wave (the centre camera's frustum), about the ray from the
//!   focus F through the centre under a converging wave ([`crate::cgh::stereogram`]).
//!
//! A light field can cover a rectangle of hogels ([`HogelRect`]) rather than the whole SLM, so
//! that a candidate is validated on a tile. Frames as in [`crate::display::layout`].

pub mod mosaic;
pub mod radiometry;
pub mod raster;

use nalgebra::{Point3, Vector2};
use rayon::prelude::*;

use crate::display::design::Grid;
use crate::display::layout::{HogelLayout, projection};
use crate::display::metrics::{layout_inputs, layout_wavelength};
use crate::display::{Design, optics};
use crate::scene::{PointSource, Rgb, Scene, Triangle};
pub use raster::View;

/// How the cameras are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraLayout {
    /// The paper's offset cameras (eqs. 10, 12–14) on the design's hogel grid.
    Offset,
    /// Zhang et al. 2015: cameras on the SLM at the hogel centres.
    CenterCamera,
    /// Maimone et al. 2017: one hogel for the whole SLM.
    SingleHogel,
    /// One hogel per SLM pixel (the reference kernel's views).
    PixelHogels,
    /// Cameras at the hogel centres, each frustum the hogel's band about its chief ray (the
    /// stereograms' views).
    Stereogram,
}

impl CameraLayout {
    /// Names as on the command line.
    pub const NAMES: &'static [&'static str] = &[
        "offset",
        "center-camera",
        "single-hogel",
        "pixel-hogels",
        "stereogram",
    ];

    /// Parse a command-line name.
    pub fn from_name(name: &str) -> Option<CameraLayout> {
        match name {
            "offset" => Some(CameraLayout::Offset),
            "center-camera" => Some(CameraLayout::CenterCamera),
            "single-hogel" => Some(CameraLayout::SingleHogel),
            "pixel-hogels" => Some(CameraLayout::PixelHogels),
            "stereogram" => Some(CameraLayout::Stereogram),
            _ => None,
        }
    }
}

/// A rectangle of hogels: columns `x0..x0 + width`, rows `y0..y0 + height` (row 0 at the top).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HogelRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

/// The cameras of a light field, before rendering.
#[derive(Debug, Clone, PartialEq)]
pub struct Views {
    /// The layout.
    pub layout: CameraLayout,
    /// The wavelength the cones were computed for, metres.
    pub wavelength_m: f64,
    /// The hogel grid of the whole SLM under this layout.
    pub grid: Grid,
    /// The rectangle rendered.
    pub rect: HogelRect,
    /// Pixels per hogel on the SLM.
    pub hogel_px: Grid,
    /// Camera distance in front of the SLM (0 for the centre camera), metres.
    pub camera_distance_m: f64,
    /// Elemental image size, pixels.
    pub elemental_px: Grid,
    /// Sliding window size, pixels (the whole image for the centre camera and pixel hogels).
    pub window_px: Grid,
    /// One view per hogel of `rect`, row by row.
    pub views: Vec<View>,
    /// Hogel (column, row) of each view, in the whole grid.
    pub hogels: Vec<(u32, u32)>,
}

/// A request the renderer cannot honour.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// The rectangle leaves the hogel grid.
    #[error("tile: {rect:?} is outside the {grid_x}x{grid_y} hogel grid")]
    Tile {
        /// The rectangle asked for.
        rect: HogelRect,
        /// Grid columns.
        grid_x: u32,
        /// Grid rows.
        grid_y: u32,
    },
    /// The light field would not fit in memory.
    #[error(
        "the light field would hold {pixels} pixels ({gib:.1} GiB); render a tile (--tile) or a coarser layout"
    )]
    TooLarge {
        /// Light-field pixels.
        pixels: u64,
        /// Their memory.
        gib: f64,
    },
}

/// Bytes per light-field pixel: depth, colour, position, triangle.
pub const BYTES_PER_PX: u64 = 8 + 12 + 24 + 4;

/// The most light-field memory one render may take.
pub const MAX_BYTES: u64 = 8 << 30;

/// The cameras of `layout` for `design`, laid out for the wavelength with the widest cones
/// (every wavelength's cones then fit), over `rect` (default: every hogel).
pub fn views(
    design: &Design,
    layout: CameraLayout,
    rect: Option<HogelRect>,
) -> Result<Views, RenderError> {
    let eff = design.effective_slm();
    let l = layout_wavelength(design);
    let mut inputs = layout_inputs(design, &eff, l);
    match layout {
        CameraLayout::Offset | CameraLayout::CenterCamera | CameraLayout::Stereogram => {}
        CameraLayout::SingleHogel => inputs.hogels = Grid { x: 1, y: 1 },
        CameraLayout::PixelHogels => inputs.hogels = eff.pixels,
    }
    let hl = HogelLayout::new(inputs);
    let grid = inputs.hogels;
    let rect = rect.unwrap_or(HogelRect {
        x0: 0,
        y0: 0,
        width: grid.x,
        height: grid.y,
    });
    if rect.width == 0
        || rect.height == 0
        || rect.x0 as u64 + rect.width as u64 > grid.x as u64
        || rect.y0 as u64 + rect.height as u64 > grid.y as u64
    {
        return Err(RenderError::Tile {
            rect,
            grid_x: grid.x,
            grid_y: grid.y,
        });
    }
    let (d1, d2) = (design.depth_near_m, design.depth_far_m);
    let (camera_distance_m, elemental_px, window_px) = match layout {
        CameraLayout::CenterCamera | CameraLayout::Stereogram => {
            // The frustum is the maximum diffraction cone, 2θ across (eq. 2).
            let half = optics::max_deflection_half_angle(l, eff.pitch_m);
            let px = ((2.0 * half) * design.angular_sampling_per_rad)
                .ceil()
                .max(1.0) as u32;
            (0.0, Grid { x: px, y: px }, Grid { x: px, y: px })
        }
        CameraLayout::PixelHogels => (hl.camera_distance_m, hl.elemental_px, hl.elemental_px),
        _ => (hl.camera_distance_m, hl.elemental_px, hl.window_px),
    };
    let count = rect.width as u64 * rect.height as u64;
    let pixels = count * elemental_px.x as u64 * elemental_px.y as u64;
    if pixels.saturating_mul(BYTES_PER_PX) > MAX_BYTES {
        return Err(RenderError::TooLarge {
            pixels,
            gib: (pixels * BYTES_PER_PX) as f64 / (1u64 << 30) as f64,
        });
    }
    let mut list = Vec::with_capacity(count as usize);
    let mut hogels = Vec::with_capacity(count as usize);
    for j in rect.y0..rect.y0 + rect.height {
        for i in rect.x0..rect.x0 + rect.width {
            let h = hl.hogel(i, j);
            let view = match layout {
                CameraLayout::CenterCamera => {
                    let t = optics::tan_max_deflection(l, eff.pitch_m);
                    View {
                        camera: h.center,
                        projection: projection(
                            Vector2::new(2.0 * t, 2.0 * t),
                            1.0,
                            Vector2::zeros(),
                            d1,
                            d2,
                        ),
                        width: elemental_px.x,
                        height: elemental_px.y,
                    }
                }
                CameraLayout::Stereogram => {
                    // The band about the chief ray: the ray from F through the centre crosses
                    // unit distance behind it at c_xy/d_F.
                    let t = optics::tan_max_deflection(l, eff.pitch_m);
                    let chief = eff.focal_length_m.map_or(Vector2::zeros(), |f| {
                        Vector2::new(h.center.x, h.center.y) / f
                    });
                    View {
                        camera: h.center,
                        projection: projection(Vector2::new(2.0 * t, 2.0 * t), 1.0, chief, d1, d2),
                        width: elemental_px.x,
                        height: elemental_px.y,
                    }
                }
                _ => View {
                    camera: h.camera,
                    projection: h.projection,
                    width: elemental_px.x,
                    height: elemental_px.y,
                },
            };
            list.push(view);
            hogels.push((i, j));
        }
    }
    Ok(Views {
        layout,
        wavelength_m: l,
        grid,
        rect,
        hogel_px: hl.hogel_px,
        camera_distance_m,
        elemental_px,
        window_px,
        views: list,
        hogels,
    })
}

/// A rendered light field: per view, an elemental image of `elemental_px` pixels (row-major,
/// top row first), views in the order of [`Views::views`].
#[derive(Debug, Clone)]
pub struct LightField {
    /// The cameras.
    pub views: Views,
    /// NDC depth per pixel; `f64::INFINITY` where no surface was seen.
    pub depth: Vec<f64>,
    /// Colour per pixel (black where empty).
    pub colour: Vec<Rgb>,
    /// World position of the visible surface per pixel, metres (origin where empty).
    pub position: Vec<Point3<f64>>,
    /// The scene triangle (index in [`Scene::triangles`]) seen per pixel; `u32::MAX` where
    /// empty. A surface point is identified by it and its position, whichever view saw it.
    pub triangle: Vec<u32>,
}

impl LightField {
    /// Pixels per elemental image.
    pub fn view_px(&self) -> usize {
        (self.views.elemental_px.x * self.views.elemental_px.y) as usize
    }

    /// Whether pixel `k` of view `v` saw a surface.
    pub fn hit(&self, v: usize, k: usize) -> bool {
        self.depth[v * self.view_px() + k].is_finite()
    }

    /// Light-field pixels in all.
    pub fn len(&self) -> usize {
        self.depth.len()
    }

    /// Whether it has no pixels.
    pub fn is_empty(&self) -> bool {
        self.depth.is_empty()
    }
}

/// Render `scene` from every view, in parallel, into buffers allocated once.
pub fn render(scene: &Scene, views: Views) -> LightField {
    let triangles: Vec<Triangle> = scene.triangles();
    render_primitives(&triangles, &scene.points, views)
}

/// Render world-frame triangles from every view.
pub fn render_triangles(triangles: &[Triangle], views: Views) -> LightField {
    render_primitives(triangles, &[], views)
}

/// Render world-frame triangles and point sources from every view, into buffers allocated for
/// this call ([`LightField::render_into`] reuses a light field's). A pixel's `triangle` is the
/// triangle's index, or `triangles.len()` + the point's index for a point source.
pub fn render_primitives(
    triangles: &[Triangle],
    points: &[PointSource],
    views: Views,
) -> LightField {
    let mut lf = LightField {
        views: views.clone(),
        depth: Vec::new(),
        colour: Vec::new(),
        position: Vec::new(),
        triangle: Vec::new(),
    };
    lf.render_into(triangles, points, views);
    lf
}

impl LightField {
    /// Render world-frame triangles and point sources from every view of `views` into this
    /// light field's buffers, replacing its views and every pixel, as [`render_primitives`]
    /// would. The buffers are reallocated only when the pixel count changes, so a caller that
    /// renders many sets of views of one size (a stereogram's rows of hops) allocates once.
    pub fn render_into(&mut self, triangles: &[Triangle], points: &[PointSource], views: Views) {
        let per = (views.elemental_px.x * views.elemental_px.y) as usize;
        let n = per * views.views.len();
        // New buffers are filled cleared, in parallel (their pages first touched by the
        // threads); reused ones are cleared view by view just before drawing, while cached.
        let fresh = self.depth.len() != n;
        if fresh {
            refill(&mut self.depth, n, f64::INFINITY);
            refill(&mut self.colour, n, [0.0; 3]);
            refill(&mut self.position, n, Point3::origin());
            refill(&mut self.triangle, n, u32::MAX);
        }
        self.views = views;
        self.depth
            .par_chunks_mut(per)
            .zip(self.colour.par_chunks_mut(per))
            .zip(self.position.par_chunks_mut(per))
            .zip(self.triangle.par_chunks_mut(per))
            .zip(self.views.views.par_iter())
            .for_each(|((((depth, colour), position), triangle), view)| {
                let mut target = raster::Target {
                    depth,
                    colour,
                    position,
                    triangle,
                };
                if !fresh {
                    raster::clear(&mut target);
                }
                raster::draw(triangles, view, &mut target);
                for (k, p) in points.iter().enumerate() {
                    raster::draw_point(p, (triangles.len() + k) as u32, view, &mut target);
                }
            });
    }
}

/// Make `buffer` `n` copies of `value`, written in parallel.
fn refill<T: Copy + Send + Sync>(buffer: &mut Vec<T>, n: usize, value: T) {
    buffer.clear();
    buffer.par_extend(rayon::iter::repeat_n(value, n));
}
