//! The reference hologram: the paper's own reference (every SLM pixel sums the scene points
//! its own view sees, at their exact distances, within its diffraction cone), of the diffuse
//! scene sampled densely, built from the scene, the display and the eye alone, and seen
//! through the same reconstruction as every candidate (`shared/VALIDATION.md`, secs. 1–3).
//!
//! **Samples.** The surfaces are integrated over bins `spacing_px` image pixels square,
//! where the eye-box centre sees them on the first focus plane, and over depth slabs: each
//! triangle is cut into parts a sixth of a bin long, and a bin and slab's parts make one
//! emitter at their power-weighted centroid, with |a|² the sum of the parts' L·dA·cos θ (the
//! radiant intensity of a Lambertian element of radiance L toward the eye box: its light
//! reaches the pupil plane as |a|²/R², the radiometry of the ideal image). On a surface the
//! emitters then lie on the bins' lattice with the surface's own power, and a lattice finer
//! than the diffraction-limited spot (the image pixel is half of it) images as an even
//! surface: the intensity's band stops short of the lattice's frequency. A point source is
//! one emitter with |a|² = c² times one image pixel's area at its depth (the ideal image gives
//! a point source c² in one pixel). Every emitter has its own random phase, shared by every
//! pixel that sees it; an emitter no pupil cell sees is dropped.
//!
//! **Visibility.** A pixel ξ sees an emitter s when nothing lies on the segment s → ξ. That
//! segment is the start of the ray that leaves ξ toward the pupil plane, which it meets at
//! u = s + (ξ − s)·(z_p + z_s)/z_s; the scene is rendered from the centre of each cell of a
//! square grid over the pupils' bounding box (the ideal image's cell size, `pupil_samples`
//! across one pupil; every cell, so that light leaving the pupils is occluded too),
//! and s is visible along the cells' rays where that view's first surface at s's image is s's
//! own triangle or lies no nearer than s (within a tolerance of four image pixels' footprint,
//! and at least a thousandth of the distance, plus the depth slab [`samples`] gathers over).
//! A pixel's visibility is that of the cell its ray lands in: occlusion is resolved to a
//! cell, as in the ideal image.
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
//! reference at half the density (√2 times the spacing: other emitters, other phases, other
//! classes) measures them together with the sampling (`converged_db`). On the prototype
//! (bunny, centre, 515 nm) two seeds at 4 px agree to 42.8 dB, so the cross terms alone
//! leave about 45 dB.
//!
//! **The sum** runs four emitters at a time in f64 for those every cell sees, with the phase
//! reduced in quarter turns and its sine and cosine as polynomials (no visibility test per
//! pixel); the rest one at a time with theirs.
//!
//! **What it leaves out**: visibility finer than a pupil cell, surfaces that are not
//! Lambertian, and the pixels' own aperture (as the reconstruction does).

use crate::cgh::sin_cos_quarters;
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

/// Parts per bin along each side of a triangle: a triangle is cut into parts at most a
/// sixth of a bin long, so that a bin's power (the parts it gathers) is its surface's
/// integral to about a part's area at its edges, not a whole part's lottery. Cut at the bin
/// itself, a bin gathered one part or two depending on where the parts' centroids fell, and
/// that noise at every scale is what the acuity blur cannot smooth: the same surface at 4 and
/// 8 px agreed to 19.9 dB, at 4 and 5.7 px to 27.9 dB (prototype, bunny, 515 nm).
const PARTS_PER_BIN: f64 = 6.0;

/// The emitters of `subject` seen from `at` within its image grid: its surfaces integrated
/// over bins `spacing_px` image pixels square (where the eye-box centre sees them on the
/// first focus plane) and depth slabs `slab_m` thick. Each bin and slab's parts make one
/// emitter: their powers added, at their power-weighted centroid, on the triangle of the
/// strongest part. A fine mesh's many triangles in one bin then make one emitter, and a bin
/// holds one emitter per surface (two where a surface crosses a slab's boundary). Emitters
/// with no power in any channel are left out; point sources follow, one emitter each.
pub fn samples(subject: &Subject, at: &Viewpoint, spacing_px: f64, slab_m: f64) -> Vec<Sample> {
    gathered(subject, at, spacing_px, slab_m, PARTS_PER_BIN)
}

/// [`samples`] with triangles cut into parts `1/parts_per_bin` of a bin long.
fn gathered(
    subject: &Subject,
    at: &Viewpoint,
    spacing_px: f64,
    slab_m: f64,
    parts_per_bin: f64,
) -> Vec<Sample> {
    let g = at.grid.geometry;
    let (w, h) = (at.grid.width as f64, at.grid.height as f64);
    let bin_m = spacing_px * g.pitch_m;
    let inside = |p: &Point3<f64>| {
        let (x, y) = at.image_of(p);
        let (i, j) = g.pixel_of(x, y);
        (-0.5..w - 0.5).contains(&i) && (-0.5..h - 0.5).contains(&j)
    };
    let key = |p: &Point3<f64>| {
        let (x, y) = at.image_of(p);
        (
            (x / bin_m).floor() as i64,
            (y / bin_m).floor() as i64,
            (-p.z / slab_m).floor() as i64,
        )
    };
    // Per triangle, its parts gathered by bin and slab, in the triangles' order; then every
    // triangle's gathered in that order, so that the emitters do not depend on the threads.
    let per_triangle: Vec<Vec<(Key, Gathered)>> = subject
        .triangles
        .par_iter()
        .enumerate()
        .map(|(t, tri)| {
            let [a, b, c] = tri.positions;
            let image = |p: &Point3<f64>| at.image_of(p);
            let span = [(a, b), (b, c), (c, a)]
                .iter()
                .map(|(p, q)| {
                    let (pi, qi) = (image(p), image(q));
                    (pi.0 - qi.0).hypot(pi.1 - qi.1) / g.pitch_m
                })
                .fold(0.0, f64::max);
            let n = ((span * parts_per_bin / spacing_px).ceil() as usize).clamp(1, 8192);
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
            let mut gathered: std::collections::BTreeMap<Key, Gathered> = Default::default();
            let mut part = |u: f64, v: f64| {
                let (bu, bv) = (u / n as f64, v / n as f64);
                let bary = [1.0 - bu - bv, bu, bv];
                let p = Point3::from(a.coords * bary[0] + b.coords * bary[1] + c.coords * bary[2]);
                if p.z >= 0.0 || !inside(&p) {
                    return;
                }
                let cos = unit.dot(&(at.centre - p).normalize()).abs();
                let power = colour(bary).map(|x| x * area * cos);
                gathered
                    .entry(key(&p))
                    .or_default()
                    .add(&p, power, t as u32);
            };
            // The n² parts: n(n+1)/2 upright and n(n−1)/2 inverted, by their centroids.
            for i in 0..n {
                for j in 0..n - i {
                    part(i as f64 + 1.0 / 3.0, j as f64 + 1.0 / 3.0);
                    if i + j + 1 < n {
                        part(i as f64 + 2.0 / 3.0, j as f64 + 2.0 / 3.0);
                    }
                }
            }
            gathered.into_iter().collect()
        })
        .collect();
    let mut all: std::collections::BTreeMap<Key, Gathered> = Default::default();
    for (k, g) in per_triangle.into_iter().flatten() {
        all.entry(k).or_default().join(g);
    }
    let mut out: Vec<Sample> = all.into_values().filter_map(Gathered::emitter).collect();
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

/// A bin's column and row and a depth slab's index.
type Key = (i64, i64, i64);

/// The parts one bin and slab gathered: their power per channel, their power-weighted
/// position sum, and the strongest part's power and triangle.
#[derive(Debug, Clone, Copy, Default)]
struct Gathered {
    power: [f64; 3],
    weighted: Vector3<f64>,
    strongest: (f64, u32),
}

impl Gathered {
    fn add(&mut self, p: &Point3<f64>, power: [f64; 3], triangle: u32) {
        let total: f64 = power.iter().sum();
        for (a, b) in self.power.iter_mut().zip(power) {
            *a += b;
        }
        self.weighted += p.coords * total;
        if total > self.strongest.0 {
            self.strongest = (total, triangle);
        }
    }

    fn join(&mut self, other: Gathered) {
        for (a, b) in self.power.iter_mut().zip(other.power) {
            *a += b;
        }
        self.weighted += other.weighted;
        if other.strongest.0 > self.strongest.0 {
            self.strongest = other.strongest;
        }
    }

    /// The emitter, unless the parts carry no light.
    fn emitter(self) -> Option<Sample> {
        let total: f64 = self.power.iter().sum();
        (total > 0.0).then(|| Sample {
            position: Point3::from(self.weighted / total),
            power: self.power,
            triangle: self.strongest.1,
        })
    }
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
    /// depth slab over which [`samples`] gathered it).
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

    /// The samples some cell sees, and these cells' visibility of them alone: a sample no
    /// cell sees (the back of a surface, a surface behind another) reaches no pupil and would
    /// only cost its classes.
    pub fn seen_only(self, samples: Vec<Sample>) -> (Cells, Vec<Sample>) {
        let (seen, kept): (Vec<Vec<bool>>, Vec<Sample>) = self
            .seen
            .into_iter()
            .zip(samples)
            .filter(|(v, _)| v.iter().any(|&x| x))
            .unzip();
        (Cells { seen, ..self }, kept)
    }

    /// How many cells across and down.
    pub fn count(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Whether every cell sees sample `s`.
    fn everywhere(&self, s: usize) -> bool {
        self.seen[s].iter().all(|&v| v)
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
    let emitters: Vec<Emitter> = members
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
    // Emitters every cell sees go to the lanes (no visibility test per pixel); the others are
    // summed one by one with theirs.
    let (open, hidden): (Vec<_>, Vec<_>) =
        emitters.into_iter().partition(|e| cells.everywhere(e.0));
    let lanes = Lanes::new(&open, k);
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
                let mut sum = lanes.sum(&p, &axis, cos_max);
                for &(i, q, amplitude, phase) in &hidden {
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

/// An emitter of one hologram: its sample's index, position, amplitude and phase.
type Emitter = (usize, Point3<f64>, f64, f64);

/// Lanes of f64 the direct sum runs over, four at a time.
const LANE: usize = 4;

/// Emitters as columns for the direct sum: position, amplitude, and phase in quarter turns
/// (with k in quarter turns per metre), padded with silent emitters to whole lanes.
struct Lanes {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    amplitude: Vec<f64>,
    quarters: Vec<f64>,
    k_quarters: f64,
    /// Whether the CPU has AVX2 and FMA (asked once, not per pixel).
    avx2: bool,
}

impl Lanes {
    fn new(emitters: &[Emitter], k: f64) -> Lanes {
        let to_quarters = 2.0 / std::f64::consts::PI;
        let n = emitters.len().div_ceil(LANE) * LANE;
        let column = |f: &dyn Fn(&Emitter) -> f64, pad: f64| {
            let mut v: Vec<f64> = emitters.iter().map(f).collect();
            v.resize(n, pad);
            v
        };
        Lanes {
            x: column(&|e| e.1.x, 0.0),
            y: column(&|e| e.1.y, 0.0),
            // Silent emitters sit a metre behind the SLM, so that 1/r stays finite.
            z: column(&|e| e.1.z, -1.0),
            amplitude: column(&|e| e.2, 0.0),
            quarters: column(&|e| e.3 * to_quarters, 0.0),
            k_quarters: k * to_quarters,
            #[cfg(target_arch = "x86_64")]
            avx2: std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma"),
            #[cfg(not(target_arch = "x86_64"))]
            avx2: false,
        }
    }

    /// Σ a/r·exp(i(kr + φ)) at `p` over the emitters inside the cone of half-angle
    /// acos(`cos_max`) about `axis`. The phase is reduced in quarter turns (its error is that
    /// of kr itself, about 1e-9 rad at a metre) and its sine and cosine are polynomials on
    /// ±π/4 (error below 1e-16), so that the loop runs on whole vectors.
    fn sum(&self, p: &Point3<f64>, axis: &Vector3<f64>, cos_max: f64) -> Complex64 {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // Safety: the CPU has AVX2 and FMA, checked in `new`.
            return unsafe { self.sum_avx2(p, axis, cos_max) };
        }
        self.sum_lanes(p, axis, cos_max)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn sum_avx2(&self, p: &Point3<f64>, axis: &Vector3<f64>, cos_max: f64) -> Complex64 {
        self.sum_lanes(p, axis, cos_max)
    }

    #[inline(always)]
    fn sum_lanes(&self, p: &Point3<f64>, axis: &Vector3<f64>, cos_max: f64) -> Complex64 {
        let (mut re, mut im) = ([0.0f64; LANE], [0.0f64; LANE]);
        let chunks = self
            .x
            .chunks_exact(LANE)
            .zip(self.y.chunks_exact(LANE))
            .zip(self.z.chunks_exact(LANE))
            .zip(self.amplitude.chunks_exact(LANE))
            .zip(self.quarters.chunks_exact(LANE));
        for ((((x, y), z), a), q) in chunks {
            for l in 0..LANE {
                let (dx, dy, dz) = (x[l] - p.x, y[l] - p.y, z[l] - p.z);
                let r = (dx * dx + dy * dy + dz * dz).sqrt();
                let inside = dx * axis.x + dy * axis.y + dz * axis.z >= cos_max * r;
                let w = if inside { a[l] / r } else { 0.0 };
                let (sin, cos) = sin_cos_quarters(r * self.k_quarters + q[l]);
                re[l] += w * cos;
                im[l] += w * sin;
            }
        }
        Complex64::new(re.iter().sum(), im.iter().sum())
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reconstruct::ImageGeometry;
    use crate::scene::Triangle;

    /// The relative spread (max − min over mean) of a white square's emitters on the focus
    /// plane, each spread as a Gaussian of σ one bin, over the grid's inner half: what a
    /// lattice of emitters leaves in an image after the pupil's and the eye's blur.
    fn ripple(parts_per_bin: f64) -> f64 {
        // 200 px of 10 um at 500 mm, the square there (so that image = world), turned 17°
        // against the bins so that the triangles' parts and the bins do not line up.
        let pitch = 10e-6;
        let at = Viewpoint {
            centre: Point3::new(0.0, 0.0, 0.2),
            focus_depth_m: 0.5,
            grid: ideal::Grid {
                geometry: ImageGeometry {
                    pitch_m: pitch,
                    x0_m: -100.0 * pitch,
                    y0_m: 100.0 * pitch,
                },
                width: 200,
                height: 200,
            },
        };
        let (c, s) = (17f64.to_radians().cos(), 17f64.to_radians().sin());
        let corner = |x: f64, y: f64| Point3::new(c * x - s * y, s * x + c * y, -0.5);
        let h = 3e-3;
        let white = [[1.0; 3]; 3];
        let triangles = [
            Triangle {
                positions: [corner(-h, -h), corner(h, -h), corner(h, h)],
                colours: white,
                id: (0, 0),
            },
            Triangle {
                positions: [corner(-h, -h), corner(h, h), corner(-h, h)],
                colours: white,
                id: (0, 1),
            },
        ];
        let subject = Subject {
            triangles: &triangles,
            points: &[],
            far_depth_m: 1.0,
        };
        let spacing = 2.0;
        let emitters = gathered(&subject, &at, spacing, 0.5e-3, parts_per_bin);
        let sigma = spacing * pitch;
        let density = |x: f64, y: f64| -> f64 {
            emitters
                .iter()
                .map(|e| {
                    let d2 = (e.position.x - x).powi(2) + (e.position.y - y).powi(2);
                    e.power[1] * (-d2 / (2.0 * sigma * sigma)).exp()
                })
                .sum()
        };
        let values: Vec<f64> = (0..40)
            .flat_map(|j| (0..40).map(move |i| (i, j)))
            .map(|(i, j)| {
                density(
                    (i as f64 - 20.0) * 2.5 * pitch,
                    (j as f64 - 20.0) * 2.5 * pitch,
                )
            })
            .collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        (hi - lo) / mean
    }

    #[test]
    fn a_white_square_gathered_into_bins_images_evenly_and_one_cut_at_the_bin_does_not() {
        let fine = ripple(PARTS_PER_BIN);
        let coarse = ripple(1.0 / 1.5);
        // Measured: 0.23 % at 6 parts per bin, 0.73 % at 3, 3.8 % at 1, 6.9 % at 2/3 (a part
        // up to 1.5 bins long, as the emitters were cut before).
        assert!(
            fine < 0.004,
            "ripple {fine} at {PARTS_PER_BIN} parts per bin"
        );
        assert!(coarse > 10.0 * fine, "{coarse} at 2/3 against {fine}");
    }

    #[test]
    fn the_quarter_turn_sine_and_cosine_match_the_library_at_every_phase_a_metre_reaches() {
        // Phases of kr at 400 nm out to 1.2 m are up to 1.9e7 rad (1.2e7 quarter turns): the
        // reduction keeps the error at the rounding of t itself, |t|·2⁻⁵³·π/2.
        let mut worst: f64 = 0.0;
        for k in 0..200_000u64 {
            let t = (splitmix(k) >> 11) as f64 / (1u64 << 53) as f64 * 2.4e7 - 1.2e7;
            let (s, c) = sin_cos_quarters(t);
            let x = t * std::f64::consts::FRAC_PI_2;
            let allowed = 4.0 * t.abs() * f64::EPSILON * std::f64::consts::FRAC_PI_2 + 1e-15;
            let e = (s - x.sin()).abs().max((c - x.cos()).abs());
            worst = worst.max(e / allowed);
        }
        assert!(worst <= 1.0, "error {worst} of the allowed");
        // Near zero, where the rounding of t is small: the polynomials themselves (and the
        // library's own rounding of t·π/2, up to 4 × 2⁻⁵³·2π).
        for k in -4000..4000 {
            let t = k as f64 / 1000.0 + 1e-4;
            let (s, c) = sin_cos_quarters(t);
            let x = t * std::f64::consts::FRAC_PI_2;
            assert!(
                (s - x.sin()).abs() < 2e-15 && (c - x.cos()).abs() < 2e-15,
                "{t}"
            );
        }
    }
}
