//! Fig. 11 and eq. 10 (sec. 5.1): the centre camera of Zhang et al. 2015 against the paper's
//! offset camera over object depth, measured as geometry: which part of a plane's surface the
//! method's light field actually hands to the SLM pixels.
//!
//! **Setting.** A plane wave, 532 nm, an SLM cropped to a few hogels of the paper's size
//! (8 um pitch, 120-pixel hogels: d_min = 14.4 mm, the number Fig. 11 quotes), and a plane
//! facing the SLM at depths from 0.5·d_min to 3·d_min, d_min taken from the library's hogel
//! layout (its plane-wave camera distance d_cz, which is eq. 10). Each method's light field is
//! rendered by [`crate::lightfield::render_triangles`]; what a pixel receives is decided by the
//! kernel's own rules ([`crate::cgh::KernelOptions`]: the sliding window through the same
//! `Walk` Algorithm 1 uses, and the angle test on the stored surface point).
//!
//! **Measures**, all on surface samples s on a regular grid over the plane:
//! - *clipped*: over the interior hogels (the border hogels have no neighbour on one side),
//!   the fraction of the surface that no pixel receives. Every such point lies in the
//!   diffraction cone of the pixel under it, so the exact (reference) hologram uses all of it.
//!   s is received by a pixel when it projects into a hit pixel of that pixel's hogel view, the
//!   pixel lies in the window, and the stored point passes the angle test. Under a plane wave
//!   every cone's axis is −z, so the laterally nearest pixel of the window's range is the one
//!   most likely to pass; only it is tested. Eq. 10's closed form for the centre camera:
//!   square frusta 2·d·tan θ across on a grid of hogels w_h = 2·d_min·tan θ wide leave
//!   1 − min(1, d/d_min)² of the surface in gaps; the offset camera leaves none.
//! - *pixel coverage*: for every `pixel_stride`-th pixel of the interior hogels, the fraction of
//!   the surface inside its own diffraction cone that it receives (what the reference pixel
//!   sums); its complement is the under-sampling of sec. 5.1 (Fig. 5's yellow parallelogram).
//! - *over-sampled*: the surface a pixel receives from outside its cone, as a fraction of the
//!   surface inside it (Fig. 5's red parallelogram, summed when there is no angle test); sec.
//!   7.4 shows such samples alias.

use nalgebra::{Point3, Vector4};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::chart::{dashed, runs, series, solid, vline};
use super::readme::{max, pct, pcts, sig};
use super::{PlaneWaveCrop, Study, StudyError, check_pitch, check_positive, config, span};
use crate::cgh::{Kernel, KernelOptions, SlmGrid, Walk};
use crate::display::metrics::layout_wavelength;
use crate::display::{Design, Grid, hogel_layout, optics};
use crate::lightfield::{self, CameraLayout, LightField};
use crate::plot::{Curve, Figure, Lines, Panel, PanelAxes};
use crate::scene::Triangle;

/// Fig. 11's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig11Config {
    /// Pixel pitch (m).
    pub pitch_m: f64,
    /// Pixels per hogel side (square hogels).
    pub hogel_px: u32,
    /// Hogels per SLM side (at least 3, so that some hogels are interior).
    pub hogels: u32,
    /// Elemental-image sampling, pixels per degree.
    pub angular_sampling_ppd: f64,
    /// Plane depths as multiples of d_min.
    pub depth_over_d_min: Vec<f64>,
    /// Surface samples per hogel width for the clipped fraction.
    pub surface_samples: u32,
    /// Every n-th pixel (along x and y) of the interior hogels for the per-pixel measures.
    pub pixel_stride: u32,
    /// Surface samples across each pixel's neighbourhood (its hogel's frustum and its cone).
    pub cone_samples: u32,
}

impl Default for Fig11Config {
    /// 8 um, 120-pixel hogels (0.96 mm), 4×4 hogels (480×480), 30 px/deg, depths 0.5 to
    /// 3·d_min in 12 steps (with 0.9, 1 and 1.1·d_min among them), 200 samples per hogel,
    /// every 10th pixel, 160 samples across a pixel's neighbourhood.
    fn default() -> Self {
        Fig11Config {
            pitch_m: 8e-6,
            hogel_px: 120,
            hogels: 4,
            angular_sampling_ppd: 30.0,
            depth_over_d_min: vec![0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 2.5, 3.0],
            surface_samples: 200,
            pixel_stride: 10,
            cone_samples: 160,
        }
    }
}

impl Fig11Config {
    fn check(&self) -> Result<(), StudyError> {
        check_pitch(self.pitch_m)?;
        if self.hogel_px < 2 {
            return Err(config("hogel_px", "use at least 2 pixels per hogel"));
        }
        if self.hogels < 3 {
            return Err(config(
                "hogels",
                format!(
                    "is {}; use at least 3 so that some hogels have neighbours on every side",
                    self.hogels
                ),
            ));
        }
        check_positive("angular_sampling_ppd", self.angular_sampling_ppd)?;
        if self.depth_over_d_min.is_empty()
            || self
                .depth_over_d_min
                .iter()
                .any(|d| !(d.is_finite() && *d > 0.05 && *d <= 20.0))
        {
            return Err(config(
                "depth_over_d_min",
                "needs depths between 0.05 and 20 times d_min",
            ));
        }
        if self.surface_samples < 4 {
            return Err(config("surface_samples", "use at least 4"));
        }
        if self.pixel_stride == 0 || self.pixel_stride > self.hogel_px {
            return Err(config(
                "pixel_stride",
                format!("must be between 1 and hogel_px ({})", self.hogel_px),
            ));
        }
        if self.cone_samples < 8 {
            return Err(config("cone_samples", "use at least 8"));
        }
        Ok(())
    }

    /// The cropped design with a depth range that holds every plane, and its d_min.
    fn design(&self) -> Result<(Design, f64), StudyError> {
        let n = self.hogels * self.hogel_px;
        let crop = |depth_range_m| {
            PlaneWaveCrop {
                name: None,
                pitch_m: self.pitch_m,
                pixels: Grid { x: n, y: n },
                hogels: Grid {
                    x: self.hogels,
                    y: self.hogels,
                },
                depth_range_m,
                angular_sampling_ppd: self.angular_sampling_ppd,
            }
            .design()
        };
        // d_min does not depend on the depth range: take it from a first design.
        let probe = crop((1e-3, 0.1))?;
        let d_min = hogel_layout(&probe, layout_wavelength(&probe)).camera_distance_m;
        let (lo, hi) = span(self.depth_over_d_min.iter().copied());
        Ok((crop((0.8 * lo * d_min, 1.2 * hi * d_min))?, d_min))
    }
}

/// One method at one depth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fig11Row {
    /// `light-field` (offset camera, window, angle test), `center-camera` (no window, angle
    /// test: the tool's centre-camera kernel) or `center-camera/no-angle-test` (Zhang et al.
    /// as published).
    pub method: String,
    /// Plane depth from the SLM (m).
    pub depth_m: f64,
    /// The depth over d_min.
    pub depth_over_d_min: f64,
    /// Eq. 10's d_min (m) from the hogel layout.
    pub d_min_m: f64,
    /// Fraction of the interior surface that no pixel receives.
    pub clipped_fraction: f64,
    /// Eq. 10's gap fraction for this layout: 1 − min(1, d/d_min)² for the centre camera, 0
    /// for the offset camera.
    pub clipped_eq10: f64,
    /// Mean over the sampled pixels of the fraction of the surface in their cone they receive.
    pub pixel_coverage_mean: f64,
    /// The smallest such fraction.
    pub pixel_coverage_min: f64,
    /// Mean over the sampled pixels of the surface received from outside their cone, over
    /// the surface inside it.
    pub oversampled_mean: f64,
    /// Pixels in the per-pixel measures.
    pub pixels_sampled: usize,
}

/// The methods compared: name, layout and kernel options.
fn methods() -> [(&'static str, CameraLayout, KernelOptions); 3] {
    let paper = KernelOptions::default();
    [
        (Kernel::LightField.name(), CameraLayout::Offset, paper),
        (
            "center-camera",
            CameraLayout::CenterCamera,
            KernelOptions {
                window: false,
                ..paper
            },
        ),
        (
            "center-camera/no-angle-test",
            CameraLayout::CenterCamera,
            KernelOptions {
                window: false,
                angle_test: false,
                ..paper
            },
        ),
    ]
}

/// A square at depth `depth_m` facing the SLM, `half_m` from the axis to each side, as two
/// white triangles.
fn plane(depth_m: f64, half_m: f64) -> Vec<Triangle> {
    let z = -depth_m;
    let p = |x: f64, y: f64| Point3::new(x * half_m, y * half_m, z);
    let white = [[1.0f32; 3]; 3];
    vec![
        Triangle {
            positions: [p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0)],
            colours: white,
            id: (0, 0),
        },
        Triangle {
            positions: [p(-1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)],
            colours: white,
            id: (0, 1),
        },
    ]
}

/// Per hogel-local column (or row) of the elemental image, the range of hogel pixels whose
/// window holds it (Algorithm 1, line 4), or `None`.
fn window_ranges(walk: &Walk, along_x: bool) -> Vec<Option<(u32, u32)>> {
    let (e, w, h) = if along_x {
        (walk.ew, walk.ww, walk.hw)
    } else {
        (walk.eh, walk.wh, walk.hh)
    };
    let mut ranges: Vec<Option<(u32, u32)>> = vec![None; e as usize];
    for l in 0..h {
        // window_start is separable: each axis's start depends on that axis's index only.
        let s = if along_x {
            walk.window_start(l, 0).0
        } else {
            walk.window_start(0, l).1
        };
        for k in s..(s + w).min(e) {
            let r = &mut ranges[k as usize];
            *r = Some(r.map_or((l, l), |(a, b)| (a.min(l), b.max(l))));
        }
    }
    ranges
}

/// The light-field pixel (view-local index) that `s` projects into in view `v`, if it holds a
/// surface.
fn hit(lf: &LightField, v: usize, s: &Point3<f64>) -> Option<(u32, u32, usize)> {
    let view = &lf.views.views[v];
    let rel = s - view.camera;
    let clip = view.projection * Vector4::new(rel.x, rel.y, rel.z, 1.0);
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.xyz() / clip.w;
    if !(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0 && ndc.z.abs() <= 1.0) {
        return None;
    }
    let i = (((ndc.x + 1.0) * 0.5 * view.width as f64) as u32).min(view.width - 1);
    let j = (((1.0 - ndc.y) * 0.5 * view.height as f64) as u32).min(view.height - 1);
    let k = v * lf.view_px() + (j * view.width + i) as usize;
    lf.depth[k].is_finite().then_some((i, j, k))
}

/// Whether pixel `p` keeps the stored point `q` under the kernel's angle test (the same
/// inequality as [`crate::cgh::light_field`]).
fn in_cone(grid: &SlmGrid, p: &Point3<f64>, q: &Point3<f64>, cos_max: f64) -> bool {
    let d = q - p;
    d.dot(&grid.central_ray(p)) >= cos_max * d.norm()
}

/// One method's light field of the plane at one depth, and what its measures share.
struct Rendered<'a> {
    cfg: &'a Fig11Config,
    grid: &'a SlmGrid,
    options: KernelOptions,
    lf: LightField,
    walk: Walk,
    /// Per elemental-image column, the hogel pixels whose window holds it.
    cols: Vec<Option<(u32, u32)>>,
    /// Per elemental-image row, the same.
    rows: Vec<Option<(u32, u32)>>,
    /// The plane's depth (m).
    depth: f64,
    /// cos θ of the pixels' cone.
    cos_max: f64,
}

impl Rendered<'_> {
    /// The pixel range whose window holds light-field pixel (i, j).
    fn range(&self, i: u32, j: u32) -> Option<((u32, u32), (u32, u32))> {
        let hw = self.cfg.hogel_px;
        if self.options.window {
            Some((self.cols[i as usize]?, self.rows[j as usize]?))
        } else {
            Some(((0, hw - 1), (0, hw - 1)))
        }
    }

    /// Whether some pixel receives the surface point `s`.
    fn received(&self, s: &Point3<f64>) -> bool {
        let (lf, grid, hw) = (&self.lf, self.grid, self.cfg.hogel_px);
        (0..lf.views.views.len()).any(|v| {
            let Some((i, j, k)) = hit(lf, v, s) else {
                return false;
            };
            let Some(((li0, li1), (lj0, lj1))) = self.range(i, j) else {
                return false;
            };
            if !self.options.angle_test {
                return true;
            }
            let (hi, hj) = lf.views.hogels[v];
            let q = lf.position[k];
            // The laterally nearest pixel of the range (plane wave).
            let gi = ((q.x / grid.pitch_m + grid.pixels.x as f64 / 2.0 - 0.5)
                .round()
                .max(0.0) as u32)
                .clamp(hi * hw + li0, hi * hw + li1);
            let gj = ((grid.pixels.y as f64 / 2.0 - 0.5 - q.y / grid.pitch_m)
                .round()
                .max(0.0) as u32)
                .clamp(hj * hw + lj0, hj * hw + lj1);
            in_cone(grid, &grid.pixel_center(gi, gj), &q, self.cos_max)
        })
    }

    /// The fraction of the interior hogels' surface (hogels 1..n−1 on both axes) that no
    /// pixel receives.
    fn clipped(&self) -> f64 {
        let n = self.cfg.hogels;
        let w_h = self.cfg.hogel_px as f64 * self.grid.pitch_m;
        let half_slm = n as f64 * w_h / 2.0;
        let m = self.cfg.surface_samples * (n - 2);
        let g = (n - 2) as f64 * w_h / m as f64;
        let x0 = -half_slm + w_h;
        let received: usize = (0..m)
            .into_par_iter()
            .map(|b| {
                let y = half_slm - w_h - (b as f64 + 0.5) * g;
                (0..m)
                    .filter(|&a| {
                        self.received(&Point3::new(x0 + (a as f64 + 0.5) * g, y, -self.depth))
                    })
                    .count()
            })
            .sum();
        1.0 - received as f64 / (m as f64 * m as f64)
    }

    /// Per sampled pixel of the interior hogels: the fraction of the surface in its cone
    /// (of radius `radius` on the plane) that it receives, and the surface it receives from
    /// outside its cone over the surface inside it.
    fn per_pixel(&self, radius: f64) -> Vec<(f64, f64)> {
        let (cfg, grid, lf, walk) = (self.cfg, self.grid, &self.lf, &self.walk);
        let (hw, n) = (cfg.hogel_px, cfg.hogels);
        let w_h = hw as f64 * grid.pitch_m;
        let mut pixels = Vec::new();
        for hj in 1..n - 1 {
            for hi in 1..n - 1 {
                for lj in (cfg.pixel_stride / 2..hw).step_by(cfg.pixel_stride as usize) {
                    for li in (cfg.pixel_stride / 2..hw).step_by(cfg.pixel_stride as usize) {
                        pixels.push((hi, hj, li, lj));
                    }
                }
            }
        }
        pixels
            .par_iter()
            .map(|&(hi, hj, li, lj)| {
                let v = (hj * n + hi) as usize;
                let p = grid.pixel_center(hi * hw + li, hj * hw + lj);
                let centre = lf.views.views[v].camera;
                let (sx, sy) = walk.window_start(li, lj);
                let half = w_h / 2.0 + radius;
                let c = cfg.cone_samples;
                let step = 2.0 * half / c as f64;
                let (mut inside, mut got, mut extra) = (0usize, 0usize, 0usize);
                for b in 0..c {
                    for a in 0..c {
                        let s = Point3::new(
                            centre.x - half + (a as f64 + 0.5) * step,
                            centre.y - half + (b as f64 + 0.5) * step,
                            -self.depth,
                        );
                        let cone = in_cone(grid, &p, &s, self.cos_max);
                        let supplied = hit(lf, v, &s).is_some_and(|(i, j, k)| {
                            (!self.options.window
                                || (sx..sx + walk.ww).contains(&i)
                                    && (sy..sy + walk.wh).contains(&j))
                                && (!self.options.angle_test
                                    || in_cone(grid, &p, &lf.position[k], self.cos_max))
                        });
                        inside += cone as usize;
                        got += (cone && supplied) as usize;
                        extra += (!cone && supplied) as usize;
                    }
                }
                let inside = inside.max(1) as f64;
                (got as f64 / inside, extra as f64 / inside)
            })
            .collect()
    }
}

/// A method's name for the legend.
fn label(method: &str) -> &str {
    match method {
        m if m == Kernel::LightField.name() => "offset camera, window + angle test (the paper)",
        "center-camera" => "centre camera + angle test",
        "center-camera/no-angle-test" => "centre camera, no angle test (Zhang et al.)",
        other => other,
    }
}

impl Study for Fig11Config {
    type Row = Fig11Row;
    const NAME: &'static str = "fig11";
    const ABOUT: &'static str = "Eq. 10, Fig. 11 (sec. 5.1): the centre camera of Zhang et al. \
        2015 (with the angle test, as the tool's centre-camera kernel, and without, as \
        published) against the paper's offset camera, with a plane facing the SLM at \
        0.5–3·d_min. The SLM is 480×480 pixels of 8 um in 4×4 hogels of 120 px, plane wave, \
        532 nm, d_min taken from the hogel layout. Measured as geometry, on the interior \
        hogels: the fraction of the surface that no pixel receives (clipping), against eq. \
        10's 1 − (d/d_min)² for the centre camera, and the fraction of the surface in each \
        pixel's own diffraction cone that the pixel receives.";

    /// For each depth and method, the clipped fraction, the per-pixel coverage and the
    /// over-sampling of a plane facing the SLM; a note after each.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<Fig11Row>, StudyError> {
        self.check()?;
        let (design, d_min) = self.design()?;
        let grid = SlmGrid::of(&design);
        let l = layout_wavelength(&design);
        let cos_max = optics::max_deflection_half_angle(l, grid.pitch_m).cos();
        let tan_max = optics::tan_max_deflection(l, grid.pitch_m);
        let w_h = self.hogel_px as f64 * grid.pitch_m;
        let half_slm = self.hogels as f64 * w_h / 2.0;
        let mut rows = Vec::new();
        for &factor in &self.depth_over_d_min {
            let depth = factor * d_min;
            let radius = depth * tan_max;
            // The plane reaches past every frustum and cone of the SLM.
            let triangles = plane(depth, half_slm + 2.0 * radius + w_h);
            for (name, layout, options) in methods() {
                let views = lightfield::views(&design, layout, None)
                    .map_err(|e| config("hogels", e.to_string()))?;
                let lf = lightfield::render_triangles(&triangles, views);
                let walk = Walk::new(&lf, options);
                let rendered = Rendered {
                    cfg: self,
                    grid: &grid,
                    options,
                    cols: window_ranges(&walk, true),
                    rows: window_ranges(&walk, false),
                    lf,
                    walk,
                    depth,
                    cos_max,
                };
                let clipped = rendered.clipped();
                let per_pixel = rendered.per_pixel(radius);
                let count = per_pixel.len();
                let mean =
                    |f: fn(&(f64, f64)) -> f64| per_pixel.iter().map(f).sum::<f64>() / count as f64;
                rows.push(Fig11Row {
                    method: name.into(),
                    depth_m: depth,
                    depth_over_d_min: factor,
                    d_min_m: d_min,
                    clipped_fraction: clipped,
                    clipped_eq10: if layout == CameraLayout::CenterCamera {
                        1.0 - factor.min(1.0).powi(2)
                    } else {
                        0.0
                    },
                    pixel_coverage_mean: mean(|r| r.0),
                    pixel_coverage_min: per_pixel.iter().map(|r| r.0).fold(1.0, f64::min),
                    oversampled_mean: mean(|r| r.1),
                    pixels_sampled: count,
                });
                progress(&format!("{name} at {factor}·d_min"));
            }
        }
        Ok(rows)
    }

    /// Clipping (with eq. 10), per-pixel coverage and over-sampling over depth, per method.
    fn chart(&self, rows: &[Fig11Row]) -> Figure {
        let mut names = runs(rows, |r| r.method.as_str());
        names.sort();
        names.dedup();
        let d_min = rows.first().map_or(0.0, |r| r.d_min_m);
        let curve = |name: &str, value: fn(&Fig11Row) -> f64| {
            series(rows, |r| r.method == name, |r| (r.depth_m / 1e-3, value(r)))
        };
        let panel = |title: &str, y_label: &str, value: fn(&Fig11Row) -> f64, eq10: bool| {
            let mut curves: Vec<Curve> = names
                .iter()
                .map(|n| solid(label(n), curve(n, value)))
                .collect();
            if eq10 {
                curves.push(dashed(
                    "centre camera, eq. 10: 1 − (d/d_min)²",
                    curve("center-camera", |r| r.clipped_eq10),
                ));
            }
            Panel::Lines(Lines {
                axes: PanelAxes::new(title, "plane depth from the SLM (mm)", y_label),
                curves,
                vlines: vec![vline(
                    format!("d_min = {:.1} mm (eq. 10)", d_min / 1e-3),
                    d_min / 1e-3,
                )],
                ..Lines::default()
            })
        };
        let n = self.hogels * self.hogel_px;
        Figure {
            title: format!(
                "Fig. 11: centre camera (Zhang et al. 2015) vs offset camera, plane wave, 532 nm, {n}×{n} at {} um, {}-px hogels",
                self.pitch_m / 1e-6,
                self.hogel_px
            ),
            panels: vec![
                panel(
                    "surface no pixel receives (clipping; both centre cameras lie on eq. 10)",
                    "clipped fraction of the surface",
                    |r| r.clipped_fraction,
                    true,
                ),
                panel(
                    "surface in a pixel's cone that it receives",
                    "mean fraction per pixel",
                    |r| r.pixel_coverage_mean,
                    false,
                ),
                panel(
                    "surface a pixel receives from outside its cone",
                    "mean, relative to the cone's surface",
                    |r| r.oversampled_mean,
                    false,
                ),
            ],
            panel_width: 560,
            height: 520,
        }
    }

    /// The centre camera's clipping against eq. 10 and its pixels' coverage; the offset
    /// camera's.
    fn findings(&self, rows: &[Fig11Row]) -> Vec<String> {
        const CENTRE: &str = "center-camera";
        let offset = Kernel::LightField.name();
        let of = |method: &str| -> Vec<&Fig11Row> {
            rows.iter().filter(|r| r.method == method).collect()
        };
        let (centre, paper) = (of(CENTRE), of(offset));
        let mut out = Vec::new();
        if let Some(r) = rows.first() {
            out.push(format!(
                "d_min (eq. 10, from the hogel layout) is {} mm.",
                sig(r.d_min_m / 1e-3, 3)
            ));
        }
        let below: Vec<&&Fig11Row> = centre.iter().filter(|r| r.depth_over_d_min < 1.0).collect();
        if let (Some(a), Some(b)) = (below.first(), below.last()) {
            let gap = max(rows
                .iter()
                .filter(|r| r.method.starts_with(CENTRE))
                .map(|r| (r.clipped_fraction - r.clipped_eq10).abs()));
            out.push(format!(
                "The centre camera clips {} of the surface at {}·d_min and {} at {}·d_min, where \
                 eq. 10's 1 − (d/d_min)² gives {} and {}; with or without the angle test it \
                 lies within {} of eq. 10 at every depth.",
                sig(a.clipped_fraction, 3),
                a.depth_over_d_min,
                sig(b.clipped_fraction, 3),
                b.depth_over_d_min,
                sig(a.clipped_eq10, 3),
                sig(b.clipped_eq10, 3),
                sig(gap.unwrap_or(0.0), 2),
            ));
        }
        let beyond = centre.iter().filter(|r| r.depth_over_d_min >= 1.0);
        if let Some(clipped) = max(beyond.map(|r| r.clipped_fraction)) {
            out.push(format!(
                "From d_min on it clips {}.",
                if clipped == 0.0 {
                    "nothing".to_string()
                } else {
                    format!("at most {}", sig(clipped, 2))
                }
            ));
        }
        if let (Some(near), Some(far)) = (centre.first(), centre.last()) {
            out.push(format!(
                "Its pixels receive on average {} of the surface in their own cone at {}·d_min \
                 and {} at {}·d_min.",
                pct(near.pixel_coverage_mean, 2),
                near.depth_over_d_min,
                pct(far.pixel_coverage_mean, 2),
                far.depth_over_d_min,
            ));
        }
        if let (Some(clipped), Some(coverage), Some(worst)) = (
            max(paper.iter().map(|r| r.clipped_fraction)),
            pcts(paper.iter().map(|r| r.pixel_coverage_mean), 3),
            paper.iter().map(|r| r.pixel_coverage_min).reduce(f64::min),
        ) {
            out.push(format!(
                "The offset camera clips at most {} of the surface at any depth, and its pixels \
                 receive on average {coverage} of their cone ({} at worst).",
                pct(clipped, 2),
                pct(worst, 3),
            ));
        }
        out
    }
}
