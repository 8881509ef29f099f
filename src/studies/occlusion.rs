//! Hogel size against occlusion error on the `occluders` scene (secs. 5.1, 7.6, eq. 16).
//!
//! The hogel approximation renders one view per hogel, from a camera d_cz in front of the
//! hogel's centre (eq. 10), so an SLM pixel p away from that centre receives the surface points
//! its hogel's camera sees, not the ones p sees itself: where an occluder's silhouette falls
//! differently from the two viewpoints, p gets background it should not see ("leaks") and
//! misses background it should see ("holes"). The difference in viewpoint grows with the
//! hogel: a lateral offset up to w_h/2 and an axial one d_cz ∝ w_h.
//!
//! **Measure (geometric, no waves).** For each of a fixed set of SLM pixels spread over the SLM
//! (the same pixels for every hogel size, at low-discrepancy positions so that they fall at
//! every place in their hogels), p's own view is rendered ([`CameraLayout::PixelHogels`], the
//! reference kernel's view) and compared with what the light-field kernel gives p: its hogel's
//! elemental image inside p's sliding window (`Walk::window_start` in `crate::cgh`, the kernel's own rule)
//! whose points pass p's cone test. Visibility is decided by casting the segment between a
//! camera and a surface point against the scene's triangles (Möller–Trumbore), so neither
//! camera's pixel grid decides it and the sampling of silhouettes is not counted as occlusion.
//! Over p's cone directions (the pixels of p's own view whose direction lies in the cone):
//! - *hole*: the surface point p sees there projects inside p's window but is hidden from the
//!   hogel camera: the kernel has no such point;
//! - *window miss*: the point projects outside p's window (counted apart: the window's
//!   rounding, not occlusion);
//! - *leak*: a kernel point in p's window and cone is hidden from p; its weight is the number
//!   of p's directions it covers, (D_C/D_p)², the ratio of the two cameras' pixel footprints
//!   at its depth (both sample the same angle Δθ, from distances D_C = d_cz + z and D_p).
//!
//! The occlusion error is (holes + leaks) / p's cone directions, and also given per direction
//! that sees a surface (the scene fills about 8 % of the cone). With one-pixel hogels the hogel
//! camera is p's own, so it is exactly zero.
//!
//! **Eq. 16 and what is measured.** w3/w2 = 1 − (D2 − D1)·d_cz/(D1·(D2 − d_cz)) is the
//! fraction of the sliding window (one axis) whose directions from the hogel camera stay
//! inside the pixel's cone at every depth in [d1, d2]; the rest, 1 − w3/w2 ≈ d_cz·(1/d1 −
//! 1/d2), is ambiguous: the parallax between d1 and d2 for a viewpoint moved by d_cz, as a
//! share of the window. There the camera's point and the pixel's may differ. It is a
//! scene-free bound: the design's range [d1, d2] stands for an occluder at d1 in front of a
//! background at d2. The measured error is where visibility does differ for this scene: a band
//! along each occluding edge, as wide as the parallax between the occluder's and the
//! background's depths (lateral offset ≤ w_h/2 = d_cz·tan θ, axial d_cz), i.e. at most eq. 16
//! with the scene's depths for [d1, d2] (`eq16_scene_ambiguous_1d`), times the share of the
//! surface that lies along such edges. Both grow linearly with w_h for small hogels (d_cz ∝
//! w_h, eq. 10) and saturate when the band outgrows the background. The chart draws eq. 16
//! for the design's range (1-D and the 2-D area form 1 − (w3/w2)²) and for the scene's depths.

use std::collections::HashMap;
use std::collections::hash_map::Entry;

use nalgebra::{Point3, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::chart::{dashed, solid};
use super::readme::{and_list, num, pct, range, sig};
use super::{PlaneWaveCrop, Study, StudyError, check_depth_range, check_pitch, check_positive};
use super::{config, span};
use crate::cgh::{KernelOptions, SlmGrid, Walk};
use crate::display::metrics::{hogel_layout, layout_wavelength};
use crate::display::{Design, Grid, optics};
use crate::lightfield::{self, CameraLayout, HogelRect, LightField, View};
use crate::plot::{Figure, Lines, Panel, PanelAxes};
use crate::scene::{Scene, SceneParams, Triangle, occluders};

/// The occlusion study's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct OcclusionConfig {
    /// Pixel pitch (m).
    pub pitch_m: f64,
    /// Pixels per side of the square SLM.
    pub slm_px: u32,
    /// Hogel sizes to sweep (pixels per side); each must divide `slm_px`.
    pub hogel_px: Vec<u32>,
    /// Scene depth range [d1, d2] from the SLM (m).
    pub depth_range_m: (f64, f64),
    /// Angular sampling of the elemental images (px/deg).
    pub sampling_ppd: f64,
    /// SLM pixels compared per hogel size.
    pub pixels: u32,
}

impl Default for OcclusionConfig {
    /// 240×240 at 8 um (1.92 mm), hogels of 1 to 240 px, the design default depth range
    /// 10–1000 mm (occluders at 31.6 and 158 mm), 30 px/deg, 256 pixels.
    fn default() -> Self {
        OcclusionConfig {
            pitch_m: 8e-6,
            slm_px: 240,
            hogel_px: vec![1, 2, 4, 8, 12, 24, 40, 60, 120, 240],
            depth_range_m: (10e-3, 1.0),
            sampling_ppd: 30.0,
            pixels: 256,
        }
    }
}

/// One hogel size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OcclusionRow {
    /// Pixels per hogel side.
    pub hogel_px: u32,
    /// Hogel width w_h (mm).
    pub hogel_mm: f64,
    /// d_cz (eq. 10, mm).
    pub camera_distance_mm: f64,
    /// P_w1 and P_w2 (pixels per side).
    pub elemental_px: u32,
    /// Sliding window pixels per side.
    pub window_px: u32,
    /// SLM pixels compared.
    pub pixels_compared: u32,
    /// Their cone directions (own-view pixels inside the cone), in all.
    pub cone_directions: u64,
    /// Of them, those that see a surface.
    pub surface_directions: u64,
    /// Share of the cone's directions whose surface the kernel lacks (hidden from the hogel
    /// camera).
    pub hole_fraction: f64,
    /// Share of the cone's directions given a surface p cannot see (by solid angle).
    pub leak_fraction: f64,
    /// Holes plus leaks: the measured occlusion error, as a share of the cone.
    pub occlusion_error: f64,
    /// The same error as a share of the directions that see a surface.
    pub occlusion_error_of_surface: f64,
    /// Share of the cone's directions whose point falls outside p's sliding window (the
    /// window's rounding, not occlusion).
    pub window_miss_fraction: f64,
    /// The scene's nearest depth (mm).
    pub scene_near_mm: f64,
    /// The scene's farthest depth (mm).
    pub scene_far_mm: f64,
    /// Eq. 16's 1 − w3/w2 with the scene's own depths for [d1, d2].
    pub eq16_scene_ambiguous_1d: f64,
    /// Eq. 16: w3/w2 along one axis.
    pub eq16_error_free: f64,
    /// 1 − w3/w2: the ambiguous share of the window along one axis.
    pub eq16_ambiguous_1d: f64,
    /// 1 − (w3/w2)²: the ambiguous share of the window's area.
    pub eq16_ambiguous_2d: f64,
}

impl OcclusionConfig {
    fn check(&self) -> Result<(), StudyError> {
        check_pitch(self.pitch_m)?;
        if self.slm_px == 0 || self.slm_px > 4096 {
            return Err(config("slm_px", "must be between 1 and 4096"));
        }
        if self.hogel_px.is_empty() {
            return Err(config("hogel_px", "needs at least one hogel size"));
        }
        if let Some(h) = self
            .hogel_px
            .iter()
            .find(|&&h| h == 0 || !self.slm_px.is_multiple_of(h))
        {
            return Err(config(
                "hogel_px",
                format!("{h} does not divide the {} px SLM", self.slm_px),
            ));
        }
        check_depth_range("depth_range_m", self.depth_range_m)?;
        check_positive("sampling_ppd", self.sampling_ppd)?;
        if self.pixels == 0 {
            return Err(config("pixels", "must be at least 1"));
        }
        Ok(())
    }

    fn design(&self, hogel_px: u32) -> Result<Design, StudyError> {
        let (n, hogels) = (self.slm_px, self.slm_px / hogel_px);
        PlaneWaveCrop {
            name: Some(format!("occlusion {hogel_px} px hogels")),
            pitch_m: self.pitch_m,
            pixels: Grid { x: n, y: n },
            hogels: Grid {
                x: hogels,
                y: hogels,
            },
            depth_range_m: self.depth_range_m,
            angular_sampling_ppd: self.sampling_ppd,
        }
        .design()
    }

    /// The compared SLM pixels: a 2-D golden-ratio (Kronecker) sequence over the SLM, so that
    /// for every hogel size they fall at well-spread places inside their hogels.
    pub fn sample_pixels(&self) -> Vec<(u32, u32)> {
        let n = self.slm_px as f64;
        let (a, b) = (0.754_877_666_246_692_8, 0.569_840_290_998_053_3); // 1/φ₂, 1/φ₂²
        (0..self.pixels)
            .map(|k| {
                let u = (0.5 + a * k as f64).fract();
                let v = (0.5 + b * k as f64).fract();
                (
                    ((u * n) as u32).min(self.slm_px - 1),
                    ((v * n) as u32).min(self.slm_px - 1),
                )
            })
            .collect()
    }
}

/// The pixel of `view` that `q` (world) projects to, if inside its frustum.
fn project(view: &View, q: &Point3<f64>) -> Option<(u32, u32)> {
    let rel = q - view.camera;
    let clip = view.projection * Vector4::new(rel.x, rel.y, rel.z, 1.0);
    if clip.w <= 0.0 {
        return None;
    }
    let (x, y) = (clip.x / clip.w, clip.y / clip.w);
    if !(-1.0..=1.0).contains(&x) || !(-1.0..=1.0).contains(&y) {
        return None;
    }
    let (w, h) = (view.width, view.height);
    let i = (((x + 1.0) / 2.0 * w as f64) as u32).min(w - 1);
    let j = (((1.0 - y) / 2.0 * h as f64) as u32).min(h - 1);
    Some((i, j))
}

/// Whether the segment from `eye` to `q` (a point on mesh `mesh`) crosses a triangle of
/// another mesh (Möller–Trumbore): `q` is hidden from `eye`. A flat mesh cannot hide its own
/// points, so its triangles are skipped, which also keeps `q`'s own triangle out.
fn hidden(eye: &Point3<f64>, q: &Point3<f64>, mesh: u32, triangles: &[Triangle]) -> bool {
    let d = q - eye;
    triangles.iter().filter(|t| t.id.0 != mesh).any(|t| {
        let [a, b, c] = t.positions;
        let (e1, e2) = (b - a, c - a);
        let h = d.cross(&e2);
        let det = e1.dot(&h);
        if det.abs() < 1e-30 {
            return false; // the segment is parallel to the triangle
        }
        let s = eye - a;
        let u = s.dot(&h) / det;
        if !(0.0..=1.0).contains(&u) {
            return false;
        }
        let qv = s.cross(&e1);
        let v = d.dot(&qv) / det;
        if v < 0.0 || u + v > 1.0 {
            return false;
        }
        let t = e2.dot(&qv) / det;
        t > 1e-9 && t < 1.0 - 1e-9
    })
}

/// Counts over the compared pixels.
#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    /// p's cone directions (pixels of its own view inside the cone).
    cone: u64,
    /// Of them, those with a surface.
    surface: u64,
    holes: u64,
    misses: u64,
    leaks: f64,
}

/// What one pixel is compared with.
struct Pixel<'a> {
    /// SLM pixel (column, row).
    at: (u32, u32),
    /// Its place in its hogel.
    local: (u32, u32),
    /// Its own view (the reference kernel's).
    own: &'a LightField,
    /// Its hogel's light field (one view).
    hogel: &'a LightField,
}

/// Compare one pixel's own view with what the kernel gives it from its hogel.
fn compare_pixel(
    grid: &SlmGrid,
    px: &Pixel,
    triangles: &[Triangle],
    cos_max: f64,
    tally: &mut Tally,
) {
    let (own, hogel) = (px.own, px.hogel);
    let p = grid.pixel_center(px.at.0, px.at.1);
    let axis = grid.central_ray(&p);
    let in_cone = |q: &Point3<f64>| (q - p).dot(&axis) >= cos_max * (q - p).norm();
    let mesh = |t: u32| triangles[t as usize].id.0;
    let walk = Walk::new(hogel, KernelOptions::default());
    let (sx, sy) = walk.window_start(px.local.0, px.local.1);
    let in_window = |(x, y): (u32, u32)| x >= sx && x < sx + walk.ww && y >= sy && y < sy + walk.wh;
    let own_view = &own.views.views[0];
    let hogel_view = &hogel.views.views[0];
    let (ow, oh) = (own_view.width, own_view.height);
    // p's cone directions: its own view's pixel centres (from its camera) inside the cone.
    let inverse = own_view
        .projection
        .try_inverse()
        .expect("a perspective projection is invertible");
    for m in 0..own.len() {
        let (i, j) = ((m as u32 % ow) as f64, (m as u32 / ow) as f64);
        let ndc = Vector4::new(
            (2.0 * i + 1.0) / ow as f64 - 1.0,
            1.0 - (2.0 * j + 1.0) / oh as f64,
            1.0,
            1.0,
        );
        // The pixel centre's direction from the camera (camera space, on the far plane).
        let far = inverse * ndc;
        let dir = Vector3::new(far.x, far.y, far.z) / far.w;
        if dir.dot(&axis) < cos_max * dir.norm() {
            continue;
        }
        tally.cone += 1;
        if !own.depth[m].is_finite() {
            continue;
        }
        let q = own.position[m];
        tally.surface += 1;
        match project(hogel_view, &q) {
            Some(k) if in_window(k) => {
                if hidden(&hogel_view.camera, &q, mesh(own.triangle[m]), triangles) {
                    tally.holes += 1;
                }
            }
            _ => tally.misses += 1,
        }
    }
    // Leaks: the kernel's points, in p's window and cone, that p cannot see.
    for y in sy..sy + walk.wh {
        for x in sx..sx + walk.ww {
            let s = (y * hogel_view.width + x) as usize;
            if !hogel.depth[s].is_finite() {
                continue;
            }
            let q = hogel.position[s];
            if !in_cone(&q) {
                continue;
            }
            if hidden(&own_view.camera, &q, mesh(hogel.triangle[s]), triangles) {
                let (d_c, d_p) = (hogel_view.camera.z - q.z, own_view.camera.z - q.z);
                tally.leaks += (d_c / d_p).powi(2);
            }
        }
    }
}

impl Study for OcclusionConfig {
    type Row = OcclusionRow;
    const NAME: &'static str = "occlusion";
    const ABOUT: &'static str = "Eq. 16 (secs. 5.1, 7.6): hogel size against occlusion error. \
        The hogel approximation gives each SLM pixel the surface its hogel's camera sees, not \
        the surface the pixel sees itself. On the occluders scene, 240×240 px of 8 um, \
        30 px/deg, for hogels of 1 to 240 px, 256 pixels spread over the SLM compare their own \
        view with what the light-field kernel gives them (the sliding window and the cone \
        test), geometrically (no waves): the share of their cone's directions whose visible \
        surface differs (holes plus leaks), against eq. 16's ambiguous share of the window, \
        1 − w3/w2, with the scene's own depths for [d1, d2].";

    /// One row per hogel size; a note after each.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<OcclusionRow>, StudyError> {
        self.check()?;
        let samples = self.sample_pixels();
        let render_error = |e: lightfield::RenderError| config("slm_px", e.to_string());
        let mut rows = Vec::new();
        for &hp in &self.hogel_px {
            let design = self.design(hp)?;
            let grid = SlmGrid::of(&design);
            let l = layout_wavelength(&design);
            let layout = hogel_layout(&design, l);
            let scene: Scene = occluders(&SceneParams::for_design(&design));
            let triangles = scene.triangles();
            let depths = span(
                triangles
                    .iter()
                    .flat_map(|t| t.positions.iter().map(|p| -p.z)),
            );
            let cos_max = optics::max_deflection_half_angle(l, grid.pitch_m).cos();
            let mut hogels: HashMap<(u32, u32), LightField> = HashMap::new();
            let mut tally = Tally::default();
            for &(i, j) in &samples {
                let (hi, hj) = (i / hp, j / hp);
                let hogel = match hogels.entry((hi, hj)) {
                    Entry::Occupied(e) => e.into_mut(),
                    Entry::Vacant(e) => {
                        let rect = HogelRect {
                            x0: hi,
                            y0: hj,
                            width: 1,
                            height: 1,
                        };
                        let views = lightfield::views(&design, CameraLayout::Offset, Some(rect))
                            .map_err(render_error)?;
                        e.insert(lightfield::render(&scene, views))
                    }
                };
                let own_rect = HogelRect {
                    x0: i,
                    y0: j,
                    width: 1,
                    height: 1,
                };
                let own = lightfield::render(
                    &scene,
                    lightfield::views(&design, CameraLayout::PixelHogels, Some(own_rect))
                        .map_err(render_error)?,
                );
                let px = Pixel {
                    at: (i, j),
                    local: (i % hp, j % hp),
                    own: &own,
                    hogel,
                };
                compare_pixel(&grid, &px, &triangles, cos_max, &mut tally);
            }
            let n = tally.cone.max(1) as f64;
            let errors = tally.holes as f64 + tally.leaks;
            let w = layout.error_free_fraction;
            let scene_w = optics::error_free_fraction(depths.0, depths.1, layout.camera_distance_m);
            rows.push(OcclusionRow {
                hogel_px: hp,
                hogel_mm: layout.hogel_size_m.x / 1e-3,
                camera_distance_mm: layout.camera_distance_m / 1e-3,
                elemental_px: layout.elemental_px.x,
                window_px: layout.window_px.x,
                pixels_compared: samples.len() as u32,
                cone_directions: tally.cone,
                surface_directions: tally.surface,
                hole_fraction: tally.holes as f64 / n,
                leak_fraction: tally.leaks / n,
                occlusion_error: errors / n,
                occlusion_error_of_surface: errors / tally.surface.max(1) as f64,
                window_miss_fraction: tally.misses as f64 / n,
                scene_near_mm: depths.0 / 1e-3,
                scene_far_mm: depths.1 / 1e-3,
                eq16_scene_ambiguous_1d: 1.0 - scene_w,
                eq16_error_free: w,
                eq16_ambiguous_1d: 1.0 - w,
                eq16_ambiguous_2d: 1.0 - w * w,
            });
            progress(&format!("{hp}-px hogels"));
        }
        Ok(rows)
    }

    /// The measured error (holes, leaks) against eq. 16 over the hogel width, log-log.
    fn chart(&self, rows: &[OcclusionRow]) -> Figure {
        // Log axes: a zero (the one-pixel hogel's exact zero) is left out of the line.
        let by = |f: &dyn Fn(&OcclusionRow) -> f64| -> Vec<(f64, f64)> {
            rows.iter()
                .map(|r| {
                    let v = f(r);
                    (r.hogel_mm, if v > 0.0 { v } else { f64::NAN })
                })
                .collect()
        };
        // Holes and leaks are shares of the cone; as shares of the surface, like the error.
        let of_surface = |fraction: fn(&OcclusionRow) -> f64| {
            by(&|r| fraction(r) * r.cone_directions as f64 / r.surface_directions.max(1) as f64)
        };
        let n = self.slm_px;
        let (near, far) = rows
            .first()
            .map_or((0.0, 0.0), |r| (r.scene_near_mm, r.scene_far_mm));
        let zero = rows
            .iter()
            .filter(|r| r.occlusion_error == 0.0)
            .map(|r| format!("{} px", r.hogel_px))
            .collect::<Vec<_>>()
            .join(", ");
        let title = format!(
            "share of each pixel's surface directions where the visible surface differs \
             (exactly 0 for {zero} hogels, not drawn on the log axis)"
        );
        Figure {
            title: format!(
                "Occlusion error against hogel size, occluders scene at {near:.1} and {far:.0} mm ({n}×{n} px of \
                 {:.0} um, 532 nm, plane wave, depth range {:.0}–{:.0} mm, {:.0} px/deg, {} pixels compared)",
                self.pitch_m / 1e-6,
                self.depth_range_m.0 / 1e-3,
                self.depth_range_m.1 / 1e-3,
                self.sampling_ppd,
                self.pixels
            ),
            panels: vec![Panel::Lines(Lines {
                axes: PanelAxes::new(title, "hogel width w_h (mm)", "fraction")
                    .log_x(true)
                    .log_y(true),
                curves: vec![
                    solid(
                        "measured occlusion error (holes + leaks)",
                        by(&|r| r.occlusion_error_of_surface),
                    ),
                    solid(
                        "holes: seen by the pixel, hidden from the hogel camera",
                        of_surface(|r| r.hole_fraction),
                    ),
                    solid(
                        "leaks: given to the pixel, hidden from it",
                        of_surface(|r| r.leak_fraction),
                    ),
                    dashed(
                        "eq. 16, scene's depths: 1 − w3/w2 (bound on the band's width)",
                        by(&|r| r.eq16_scene_ambiguous_1d),
                    ),
                    dashed(
                        "eq. 16, design's range: 1 − w3/w2",
                        by(&|r| r.eq16_ambiguous_1d),
                    ),
                    dashed(
                        "eq. 16, design's range, 2-D: 1 − (w3/w2)²",
                        by(&|r| r.eq16_ambiguous_2d),
                    ),
                ],
                ..Lines::default()
            })],
            panel_width: 1100,
            height: 680,
        }
    }

    /// The occlusion error per hogel size and its ratio to eq. 16 at the scene's depths.
    fn findings(&self, rows: &[OcclusionRow]) -> Vec<String> {
        let Some(first) = rows.first() else {
            return Vec::new();
        };
        let shares: Vec<String> = rows
            .iter()
            .map(|r| {
                format!(
                    "{} for {} px",
                    pct(r.occlusion_error_of_surface, 2),
                    r.hogel_px
                )
            })
            .collect();
        let mut out = vec![format!(
            "The share of the directions that see a surface where the kernel's surface differs \
             from the pixel's own (holes plus leaks) is {}.",
            and_list(&shares)
        )];
        let ratios: Vec<f64> = rows
            .iter()
            .filter(|r| r.eq16_scene_ambiguous_1d > 0.0 && r.occlusion_error_of_surface > 0.0)
            .map(|r| r.occlusion_error_of_surface / r.eq16_scene_ambiguous_1d)
            .collect();
        if let Some(ratio) = range(ratios.iter().copied(), |v| sig(v, 2)) {
            let mut sorted = ratios.clone();
            sorted.sort_by(f64::total_cmp);
            let grows = rows
                .windows(2)
                .all(|w| w[1].occlusion_error_of_surface >= w[0].occlusion_error_of_surface);
            out.push(format!(
                "It {} with the hogel at {ratio} (median {}) of eq. 16's 1 − w3/w2 for the \
                 scene's depths, {}–{} mm.",
                if grows { "grows" } else { "varies" },
                sig(sorted[sorted.len() / 2], 2),
                num(first.scene_near_mm, 3),
                num(first.scene_far_mm, 3)
            ));
        }
        out
    }
}
