//! The reference hologram: the paper's own reference (every SLM pixel sums the scene points
//! its own view sees, at their exact distances, within its diffraction cone), of the diffuse
//! scene sampled densely, built from the scene, the display and the eye alone, and seen
//! through the same reconstruction as every candidate (`shared/VALIDATION.md`, secs. 1–3).
//!
//! **Samples.** Each triangle is cut into n² congruent parts, n chosen so that a part seen
//! from the eye-box centre spans at most 1.5·`spacing_px` image pixels at the first focus
//! depth (about `spacing_px`² in area);
//! each part is one emitter at its centroid with |a|² = L·dA·cos θ (the radiant intensity of a
//! Lambertian element of radiance L toward the eye box: its light reaches the pupil plane as
//! |a|²/R², the radiometry of the ideal image), and a point source one with |a|² = c² times
//! one image pixel's area at its depth (the ideal image gives a point source c² in one pixel).
//! Every emitter has its own random phase, shared by every pixel that sees it.
//!
//! **Visibility.** A pixel ξ sees an emitter s when nothing lies on the segment s → ξ. That
//! segment is the start of the ray that leaves ξ toward the pupil plane, which it meets at
//! u = s + (ξ − s)·(z_p + z_s)/z_s; the scene is rendered from the centre of each cell of a
//! square grid over the pupils' bounding box (the ideal image's cell size, `pupil_samples`
//! across one pupil; every cell, so that light leaving the pupils is occluded too),
//! and s is visible along the cells' rays where that view's first surface at s's image is s's
//! own triangle or lies no nearer than s (within a tolerance of four image pixels' footprint,
//! and at least a thousandth of the distance, plus the depth [`merged`] joins over). A pixel's visibility is that of the cell its
//! ray lands in: occlusion is resolved to a cell, as in the ideal image.
//!
//! **Expected intensity.** With independent phases, E[I] = Σ_s |G_s|², G_s the image of one
//! emitter's own hologram. The emitters are split into classes whose images lie apart: by
//! where the eye-box centre sees each one on the first focus plane, binned at the sample
//! spacing, the bin's column and row taken modulo k (and, where one bin holds several, by
//! their order in it), with k bins spanning the largest spot (the defocus blur across the
//! pupil between every emitter depth and every focus depth, plus eight Airy radii), k at
//! most [`MAX_BINS`]. Each
//! class is one hologram, reconstructed by [`super::expected::views`]; the intensities add.
//! The tails of spots one class keeps apart are what is left of the cross terms; the
//! reference at twice the spacing (other emitters, other phases, other classes) measures
//! them together with the sampling (`converged_db`).
//!
//! **What it leaves out**: visibility finer than a pupil cell, surfaces that are not
//! Lambertian, and the pixels' own aperture (as the reconstruction does).

use nalgebra::{Point3, Vector3};
use num_complex::Complex64;
use rayon::prelude::*;

use crate::cgh::{Hologram, SlmGrid, splitmix};
use crate::lightfield::HogelRect;
use crate::scene::channel_for;

use super::ideal::{self, Subject};

/// One emitter of the reference: a part of a triangle, or a point source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Its position, world frame (m).
    pub position: Point3<f64>,
    /// |a|² per colour channel.
    pub power: [f64; 3],
    /// The triangle it lies on (its index in the subject's list; point sources follow).
    pub triangle: u32,
}

/// Where the eye-box centre sees things: its pupil centre, the pupil plane and the first
/// focus plane's image grid (world frame).
#[derive(Debug, Clone, Copy)]
pub struct Viewpoint {
    /// The eye-box centre's pupil centre, at the pupil plane (m).
    pub centre: Point3<f64>,
    /// The first focus depth (m behind the SLM).
    pub focus_depth_m: f64,
    /// Its image grid.
    pub grid: ideal::Grid,
}

impl Viewpoint {
    /// Where the ray from the pupil centre through `p` meets the focus plane (x, y).
    fn image_of(&self, p: &Point3<f64>) -> (f64, f64) {
        let c = self.centre;
        let t = (c.z + self.focus_depth_m) / (c.z - p.z);
        (c.x + (p.x - c.x) * t, c.y + (p.y - c.y) * t)
    }

    /// The area (m²) an image pixel covers at depth `depth_m`, seen from the pupil centre.
    fn pixel_area_at(&self, depth_m: f64) -> f64 {
        let z = self.centre.z;
        let s = (z + depth_m) / (z + self.focus_depth_m);
        (self.grid.geometry.pitch_m * s).powi(2)
    }
}

/// The emitters of `subject` seen from `at` within its image grid, each triangle cut so that
/// a part spans at most `spacing_px` image pixels.
pub fn samples(subject: &Subject, at: &Viewpoint, spacing_px: f64) -> Vec<Sample> {
    let g = at.grid.geometry;
    let (w, h) = (at.grid.width as f64, at.grid.height as f64);
    let inside = |p: &Point3<f64>| {
        let (x, y) = at.image_of(p);
        let (i, j) = g.pixel_of(x, y);
        (-0.5..w - 0.5).contains(&i) && (-0.5..h - 0.5).contains(&j)
    };
    let mut out: Vec<Sample> = subject
        .triangles
        .par_iter()
        .enumerate()
        .flat_map_iter(|(t, tri)| {
            let [a, b, c] = tri.positions;
            let image = |p: &Point3<f64>| at.image_of(p);
            let span = [(a, b), (b, c), (c, a)]
                .iter()
                .map(|(p, q)| {
                    let (pi, qi) = (image(p), image(q));
                    (pi.0 - qi.0).hypot(pi.1 - qi.1) / g.pitch_m
                })
                .fold(0.0, f64::max);
            // Parts of about one bin's area: a part's longest edge is up to 1.5 bins (the
            // triangle's parts are half a square of their edge).
            let n = ((span / (1.5 * spacing_px)).ceil() as usize).clamp(1, 4096);
            let normal = (b - a).cross(&(c - a));
            let area = 0.5 * normal.norm() / (n * n) as f64;
            let unit = normal.normalize();
            let colour = |bary: [f64; 3]| -> [f64; 3] {
                let mut out = [0.0; 3];
                for (k, o) in out.iter_mut().enumerate() {
                    *o = (0..3).map(|v| bary[v] * tri.colours[v][k] as f64).sum();
                }
                out
            };
            // The n² parts: n(n+1)/2 upright and n(n−1)/2 inverted, by their centroids.
            let mut parts = Vec::with_capacity(n * n);
            for i in 0..n {
                for j in 0..n - i {
                    parts.push([(i as f64 + 1.0 / 3.0), (j as f64 + 1.0 / 3.0)]);
                    if i + j + 1 < n {
                        parts.push([(i as f64 + 2.0 / 3.0), (j as f64 + 2.0 / 3.0)]);
                    }
                }
            }
            parts.into_iter().filter_map(move |[u, v]| {
                let (bu, bv) = (u / n as f64, v / n as f64);
                let bary = [1.0 - bu - bv, bu, bv];
                let p = Point3::from(a.coords * bary[0] + b.coords * bary[1] + c.coords * bary[2]);
                if p.z >= 0.0 || !inside(&p) {
                    return None;
                }
                let to_eye: Vector3<f64> = (at.centre - p).normalize();
                let cos = unit.dot(&to_eye).abs();
                let l = colour(bary);
                Some(Sample {
                    position: p,
                    power: l.map(|x| x * area * cos),
                    triangle: t as u32,
                })
            })
        })
        .collect();
    let base = subject.triangles.len() as u32;
    for (k, p) in subject.points.iter().enumerate() {
        if p.position.z < 0.0 && inside(&p.position) {
            let area = at.pixel_area_at(-p.position.z);
            out.push(Sample {
                position: p.position,
                power: [0, 1, 2].map(|c| (p.colour[c] as f64).powi(2) * area),
                triangle: base + k as u32,
            });
        }
    }
    out
}

/// `samples` with those the eye-box centre sees in one bin of `bin_m` on the first focus
/// plane and within `depth_m` of each other in depth merged into one emitter: their powers
/// added, at their power-weighted centroid, on the triangle of the strongest. A bin's parts
/// of one surface then make one emitter (a fine mesh puts many triangles in one bin), and
/// emitters of one class stay one per bin and surface.
pub fn merged(samples: Vec<Sample>, at: &Viewpoint, bin_m: f64, depth_m: f64) -> Vec<Sample> {
    let mut bins: std::collections::BTreeMap<(i64, i64), Vec<Sample>> = Default::default();
    for s in samples {
        let (x, y) = at.image_of(&s.position);
        bins.entry(((x / bin_m).floor() as i64, (y / bin_m).floor() as i64))
            .or_default()
            .push(s);
    }
    let mut out = Vec::new();
    for (_, mut members) in bins {
        members.sort_by(|a, b| b.position.z.total_cmp(&a.position.z));
        let mut start = 0;
        while start < members.len() {
            let z0 = members[start].position.z;
            let end = start
                + members[start..]
                    .iter()
                    .take_while(|m| z0 - m.position.z <= depth_m)
                    .count();
            let group = &members[start..end];
            let total: f64 = group.iter().map(|m| m.power.iter().sum::<f64>()).sum();
            let strongest = group
                .iter()
                .max_by(|a, b| a.power.iter().sum::<f64>().total_cmp(&b.power.iter().sum()))
                .expect("a group holds one");
            let position = if total > 0.0 {
                Point3::from(
                    group
                        .iter()
                        .map(|m| m.position.coords * (m.power.iter().sum::<f64>() / total))
                        .sum::<Vector3<f64>>(),
                )
            } else {
                strongest.position
            };
            let mut power = [0.0; 3];
            for m in group {
                for (p, q) in power.iter_mut().zip(m.power) {
                    *p += q;
                }
            }
            out.push(Sample {
                position,
                power,
                triangle: strongest.triangle,
            });
            start = end;
        }
    }
    out
}

/// A square grid of cells over the pupils, each with its visibility of every sample.
pub struct Cells {
    /// The grid's first cell's lower-left corner (x, y) and the cell side (m).
    origin: (f64, f64),
    side_m: f64,
    /// Cells across and down.
    nx: usize,
    ny: usize,
    /// The pupil plane's z.
    plane_z_m: f64,
    /// Per sample, per cell (row-major), whether the cell sees it.
    seen: Vec<Vec<bool>>,
}

impl Cells {
    /// The cells over `pupils` (centres, world frame) of `diameter_m`, `across` to one pupil's
    /// diameter, each seeing `samples` of `subject` as rendered onto `at`'s image grid; a
    /// sample up to `slack_m` behind the surface a cell sees there still counts as seen (the
    /// depth over which [`merged`] joined it).
    pub fn new(
        subject: &Subject,
        samples: &[Sample],
        pupils: &[(f64, f64)],
        diameter_m: f64,
        across: u32,
        at: &Viewpoint,
        slack_m: f64,
    ) -> Cells {
        let r = 0.5 * diameter_m;
        let side_m = diameter_m / across as f64;
        let lo = pupils.iter().fold((f64::INFINITY, f64::INFINITY), |m, p| {
            (m.0.min(p.0 - r), m.1.min(p.1 - r))
        });
        let hi = pupils
            .iter()
            .fold((f64::NEG_INFINITY, f64::NEG_INFINITY), |m, p| {
                (m.0.max(p.0 + r), m.1.max(p.1 + r))
            });
        let nx = ((hi.0 - lo.0) / side_m).ceil().max(1.0) as usize;
        let ny = ((hi.1 - lo.1) / side_m).ceil().max(1.0) as usize;
        let z = at.centre.z;
        let centre = |i: usize, j: usize| {
            Point3::new(
                lo.0 + (i as f64 + 0.5) * side_m,
                lo.1 + (j as f64 + 0.5) * side_m,
                z,
            )
        };
        let g = at.grid.geometry;
        let distance = z + at.focus_depth_m;
        let per_cell: Vec<Vec<bool>> = (0..nx * ny)
            .into_par_iter()
            .map(|k| {
                let u = centre(k % nx, k / nx);
                let rect = (0, 0, at.grid.width, at.grid.height);
                let (position, triangle) = ideal::first_hits(subject, &u, distance, g, rect);
                samples
                    .iter()
                    .map(|s| {
                        let p = s.position;
                        let t = distance / (z - p.z);
                        let (x, y) = (u.x + (p.x - u.x) * t, u.y + (p.y - u.y) * t);
                        let (i, j) = g.pixel_of(x, y);
                        let (i, j) = (i.round(), j.round());
                        if i < 0.0 || j < 0.0 {
                            return true;
                        }
                        let (i, j) = (i as usize, j as usize);
                        if i >= at.grid.width || j >= at.grid.height {
                            return true;
                        }
                        let k = j * at.grid.width + i;
                        if triangle[k] == s.triangle || triangle[k] == u32::MAX {
                            return true;
                        }
                        let own = (p - u).norm();
                        let footprint = g.pitch_m * own / distance;
                        let tol = (4.0 * footprint).max(1e-3 * own) + slack_m;
                        (position[k] - u).norm() >= own - tol
                    })
                    .collect()
            })
            .collect();
        let seen = (0..samples.len())
            .map(|s| per_cell.iter().map(|c| c[s]).collect())
            .collect();
        Cells {
            origin: lo,
            side_m,
            nx,
            ny,
            plane_z_m: z,
            seen,
        }
    }

    /// Whether pixel `xi` sees sample `s` at `p`: the visibility of the cell its ray to the
    /// pupil plane lands in (the nearest cell where it lands beyond the grid).
    fn sees(&self, s: usize, p: &Point3<f64>, xi: &Point3<f64>) -> bool {
        let t = (self.plane_z_m - p.z) / (xi.z - p.z);
        let (x, y) = (p.x + (xi.x - p.x) * t, p.y + (xi.y - p.y) * t);
        let cell = |v: f64, o: f64, n: usize| {
            (((v - o) / self.side_m).floor().max(0.0) as usize).min(n - 1)
        };
        let (i, j) = (
            cell(x, self.origin.0, self.nx),
            cell(y, self.origin.1, self.ny),
        );
        self.seen[s][j * self.nx + i]
    }

    /// How many cells across and down.
    pub fn count(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// How many cells see sample `s`.
    pub fn seeing(&self, s: usize) -> usize {
        self.seen[s].iter().filter(|&&v| v).count()
    }
}

/// The most bins a class's emitters are apart along each axis: beyond it, spots of one class
/// overlap, and what their cross terms leave is measured with the sampling
/// (`converged_db`), not avoided.
pub const MAX_BINS: i64 = 12;

/// The classes: per class, its samples' indices. `spot_m` is the largest spot on the first
/// focus plane; samples are binned at `bin_m` where the eye-box centre sees them.
pub fn classes(samples: &[Sample], at: &Viewpoint, bin_m: f64, spot_m: f64) -> Vec<Vec<usize>> {
    let k = ((spot_m / bin_m).ceil() as i64 + 1).clamp(1, MAX_BINS);
    let mut bins: std::collections::BTreeMap<(i64, i64), Vec<usize>> = Default::default();
    for (i, s) in samples.iter().enumerate() {
        let (x, y) = at.image_of(&s.position);
        bins.entry(((x / bin_m).floor() as i64, (y / bin_m).floor() as i64))
            .or_default()
            .push(i);
    }
    let mut classes: std::collections::BTreeMap<(i64, i64, usize), Vec<usize>> = Default::default();
    for ((bx, by), members) in bins {
        for (m, i) in members.into_iter().enumerate() {
            classes
                .entry((bx.rem_euclid(k), by.rem_euclid(k), m))
                .or_default()
                .push(i);
        }
    }
    classes.into_values().collect()
}

/// The hologram on `rect` of `grid` of the samples `members`, each seen by the pixels
/// `cells` says, at wavelength `wavelength_m`, with the diffraction-cone test; phases from
/// `seed` and the sample's index.
pub fn hologram(
    samples: &[Sample],
    members: &[usize],
    cells: &Cells,
    grid: &SlmGrid,
    rect: HogelRect,
    wavelength_m: f64,
    seed: u64,
) -> Hologram {
    let k = std::f64::consts::TAU / wavelength_m;
    let channel = channel_for(wavelength_m);
    let cos_max =
        crate::display::optics::max_deflection_half_angle(wavelength_m, grid.pitch_m).cos();
    let emitters: Vec<(usize, Point3<f64>, f64, f64)> = members
        .iter()
        .filter(|&&i| samples[i].power[channel] > 0.0)
        .map(|&i| {
            let phase = (splitmix(seed ^ (i as u64).wrapping_mul(0x9e37_79b9)) >> 11) as f64
                / (1u64 << 53) as f64
                * std::f64::consts::TAU;
            (
                i,
                samples[i].position,
                samples[i].power[channel].sqrt(),
                phase,
            )
        })
        .collect();
    let width = rect.width as usize;
    let mut field = vec![Complex64::default(); width * rect.height as usize];
    field
        .par_chunks_mut(width)
        .enumerate()
        .for_each(|(row, out)| {
            let j = rect.y0 + row as u32;
            for (a, v) in out.iter_mut().enumerate() {
                let p = grid.pixel_center(rect.x0 + a as u32, j);
                let axis = grid.central_ray(&p);
                let mut sum = Complex64::default();
                for &(i, q, amplitude, phase) in &emitters {
                    let d = q - p;
                    let r = d.norm();
                    if d.dot(&axis) < cos_max * r || !cells.sees(i, &q, &p) {
                        continue;
                    }
                    sum += Complex64::from_polar(amplitude / r, k * r + phase);
                }
                *v = sum * grid.conjugate_reference(&p, wavelength_m);
            }
        });
    Hologram::over(rect, wavelength_m, field)
}

/// The largest spot on the focus planes `depths_m` of an emitter between `near_m` and `far_m`
/// deep, through a pupil of `diameter_m` on the plane `plane_z_m` at `wavelength_m` (the
/// longest): its defocus blur plus eight Airy radii (m).
pub fn spot_m(
    near_m: f64,
    far_m: f64,
    depths_m: &[f64],
    plane_z_m: f64,
    diameter_m: f64,
    wavelength_m: f64,
) -> f64 {
    depths_m
        .iter()
        .map(|&f| {
            let lf = plane_z_m + f;
            let blur = [near_m, far_m]
                .iter()
                .map(|&z| diameter_m * ((plane_z_m + z) - lf).abs() / (plane_z_m + z))
                .fold(0.0, f64::max);
            blur + 8.0 * 1.22 * wavelength_m * lf / diameter_m
        })
        .fold(0.0, f64::max)
}
