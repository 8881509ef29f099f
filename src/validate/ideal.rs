//! The ideal image: what an eye sees of the real, diffuse scene through the SLM pixels a
//! validation compares, focused at a depth — incoherent imaging, built from the scene, the
//! design and the eye alone (`shared/VALIDATION.md`, secs. 1 and 4).
//!
//! **Model.** The pupil (diameter D, centred at a point of the pupil plane z = z_p: the focus
//! d_F under a converging wave, the eye relief under a plane wave) is sampled on a square grid
//! of `samples_across` cells, the centres inside the disc kept. From each pupil point u the
//! scene is rendered by the project's rasterizer ([`crate::lightfield::raster`]) onto the
//! focus plane's own pixel grid (an off-axis frustum through the image's pixels: the views are
//! sheared so the focus plane aligns), so each view has its own visibility. A pixel at X on the
//! focus plane collects the radiance of the surface the ray u → X meets first, when that ray
//! crosses the SLM inside the compared pixels and inside the crossing pixel's diffraction cone
//! (the display cannot send light elsewhere); a point source collects its amplitude squared.
//! The average over the pupil points is the geometric (incoherent, defocus-blurred) image; it
//! is convolved with the pupil's in-focus diffraction spot, the Airy pattern
//! [2·J1(v)/v]², v = π·D·r/(λ·L), first zero at r = 1.22·λ·L/D, L the pupil's distance from
//! the focus plane.
//!
//! **Convergence.** The image changes with the pupil sampling only in its defocused parts;
//! [`converged_db`] compares `samples_across` with half of it, a different set of points.
//!
//! **What it leaves out**: the diffraction of an aperture the SLM's compared pixels or an
//! occluder cut short (a point whose light reaches only part of the pupil is blurred by the
//! full pupil's spot, not its part's), the pixels' own structure, and anything that is not a
//! Lambertian surface or a point.

use nalgebra::{Point3, Vector2, Vector3};
use num_complex::Complex64;
use rayon::prelude::*;
use rustfft::FftPlanner;

use crate::cgh::SlmGrid;
use crate::display::layout::projection;
use crate::display::optics;
use crate::lightfield::raster::{self, Target};
use crate::metrics::{Image, MetricsError};
use crate::reconstruct::ImageGeometry;
use crate::scene::{PointSource, Rgb, Scene, Triangle, channel_for};

/// The compared SLM pixels, in the world frame: where light may cross the SLM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aperture {
    /// The pixels' outer edges along x (m).
    pub x_m: (f64, f64),
    /// Along y (m).
    pub y_m: (f64, f64),
    /// The (virtual) pixel pitch, for the cone (m).
    pub pitch_m: f64,
    /// A converging wave's focus distance d_F (its cones tilt toward F); `None`: plane wave.
    pub focal_length_m: Option<f64>,
}

impl Aperture {
    /// The pixel rectangle `x0, y0, width, height` of `slm`, as an aperture.
    pub fn of_pixels(slm: &SlmGrid, x0: u32, y0: u32, width: u32, height: u32) -> Aperture {
        let a = slm.pixel_center(x0, y0);
        let b = slm.pixel_center(x0 + width - 1, y0 + height - 1);
        let h = 0.5 * slm.pitch_m;
        Aperture {
            x_m: (a.x - h, b.x + h),
            y_m: (b.y - h, a.y + h),
            pitch_m: slm.pitch_m,
            focal_length_m: slm.focal_length_m,
        }
    }

    /// The share of light leaving SLM point `xi` toward `u` that the compared pixels carry:
    /// the overlap with them of the square of half-width `spread_m` around `xi` (the pupil
    /// cell's rays to one image point cross the SLM over that square, so the aperture's edge
    /// is integrated over the cell rather than sampled at its centre), or 0 outside the
    /// crossing pixel's diffraction cone at `cos_max`.
    fn weight(&self, xi: &Point3<f64>, u: &Point3<f64>, cos_max: f64, spread_m: f64) -> f64 {
        let overlap = |v: f64, (lo, hi): (f64, f64)| {
            if spread_m <= 0.0 {
                return if v >= lo && v <= hi { 1.0 } else { 0.0 };
            }
            ((v + spread_m).min(hi) - (v - spread_m).max(lo)).max(0.0) / (2.0 * spread_m)
        };
        let share = overlap(xi.x, self.x_m) * overlap(xi.y, self.y_m);
        if share == 0.0 {
            return 0.0;
        }
        let out = (u - xi).normalize();
        let axis = match self.focal_length_m {
            None => Vector3::z(),
            Some(f) => (Point3::new(0.0, 0.0, f) - xi).normalize(),
        };
        if out.dot(&axis) >= cos_max {
            share
        } else {
            0.0
        }
    }
}

/// The eye the ideal image is seen by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pupil {
    /// The pupil plane's z (m, in front of the SLM).
    pub plane_z_m: f64,
    /// Its centre (x, y), world frame (m).
    pub centre_m: (f64, f64),
    /// Its diameter (m).
    pub diameter_m: f64,
}

impl Pupil {
    /// The centres of the cells of a `n`×`n` grid over the pupil's bounding square that lie in
    /// the disc.
    pub fn samples(&self, n: u32) -> Vec<Point3<f64>> {
        let r = 0.5 * self.diameter_m;
        let cell = self.diameter_m / n as f64;
        let mut out = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (dx, dy) = (-r + (i as f64 + 0.5) * cell, -r + (j as f64 + 0.5) * cell);
                if dx * dx + dy * dy <= r * r {
                    out.push(Point3::new(
                        self.centre_m.0 + dx,
                        self.centre_m.1 + dy,
                        self.plane_z_m,
                    ));
                }
            }
        }
        out
    }
}

/// Where the image is sampled: a `width`×`height` grid of the focus plane, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Pixel positions (world frame).
    pub geometry: ImageGeometry,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

/// What the ideal image is of.
pub struct Subject<'a> {
    /// The scene's triangles ([`Scene::triangles`]).
    pub triangles: &'a [Triangle],
    /// Its point sources.
    pub points: &'a [PointSource],
    /// The farthest depth to render (m behind the SLM).
    pub far_depth_m: f64,
}

impl<'a> Subject<'a> {
    /// A scene's triangles (`triangles`, from [`Scene::triangles`]) and points.
    pub fn new(scene: &'a Scene, triangles: &'a [Triangle]) -> Subject<'a> {
        let far = scene
            .bounds()
            .map(|b| b.depth_range()[1])
            .unwrap_or(1.0)
            .max(1e-3);
        Subject {
            triangles,
            points: &scene.points,
            far_depth_m: far,
        }
    }
}

/// The ideal image of `subject` at `wavelength_m` on the focus plane at `focus_depth_m` behind
/// the SLM, through `pupil` sampled `samples_across` cells across and the compared pixels
/// `aperture`, Airy-blurred (see the module notes).
pub fn image(
    subject: &Subject,
    pupil: &Pupil,
    aperture: &Aperture,
    wavelength_m: f64,
    focus_depth_m: f64,
    grid: Grid,
    samples_across: u32,
) -> Result<Image, MetricsError> {
    let geometric = geometric(
        subject,
        pupil,
        aperture,
        wavelength_m,
        focus_depth_m,
        grid,
        samples_across,
    );
    let distance = pupil.plane_z_m + focus_depth_m;
    let first_zero_px = 1.22 * wavelength_m * distance / (pupil.diameter_m * grid.geometry.pitch_m);
    let data = convolve(
        &geometric,
        grid.width,
        grid.height,
        (8.0 * first_zero_px).ceil() as usize,
        |r_px| airy(3.8317 * r_px / first_zero_px),
    );
    Image::new(grid.width, grid.height, data)
}

/// The pupil-averaged geometric image (no diffraction), row-major.
fn geometric(
    subject: &Subject,
    pupil: &Pupil,
    aperture: &Aperture,
    wavelength_m: f64,
    focus_depth_m: f64,
    grid: Grid,
    samples_across: u32,
) -> Vec<f64> {
    let (w, h) = (grid.width, grid.height);
    let mut out = vec![0.0; w * h];
    let samples = pupil.samples(samples_across);
    let Some(rect) = lit_pixels(pupil, aperture, focus_depth_m, grid) else {
        return out;
    };
    let (i0, j0, rw, rh) = rect;
    let channel = channel_for(wavelength_m);
    let cos_max = optics::max_deflection_half_angle(wavelength_m, aperture.pitch_m).cos();
    let zp = pupil.plane_z_m;
    let g = grid.geometry;
    // A pupil cell's rays to one image point cross the SLM over this half-width.
    let spread_m =
        0.5 * pupil.diameter_m / samples_across as f64 * focus_depth_m / (zp + focus_depth_m);
    let n = rw * rh;
    // Fixed chunks of pupil points, each summed in order and the chunks added in order: the
    // same sum, bit for bit, however the threads share the work.
    let chunks: Vec<Vec<f64>> = samples
        .par_chunks(8)
        .map(|chunk| {
            chunk
                .iter()
                .fold(Buffers::new(n), |mut b, u| {
                    let view = view_through(u, zp + focus_depth_m, subject.far_depth_m, g, rect);
                    b.clear();
                    let mut target = Target {
                        depth: &mut b.depth,
                        colour: &mut b.colour,
                        position: &mut b.position,
                        triangle: &mut b.triangle,
                    };
                    raster::draw(subject.triangles, &view, &mut target);
                    let base = subject.triangles.len() as u32;
                    for (k, p) in subject.points.iter().enumerate() {
                        raster::draw_point(p, base + k as u32, &view, &mut target);
                    }
                    for row in 0..rh {
                        for a in 0..rw {
                            let k = row * rw + a;
                            if !b.depth[k].is_finite() || b.position[k].z >= 0.0 {
                                continue;
                            }
                            let x = Point3::new(
                                g.x_m((i0 + a) as f64),
                                g.y_m((j0 + row) as f64),
                                -focus_depth_m,
                            );
                            let xi = u + (x - u) * (zp / (zp + focus_depth_m));
                            let share = aperture.weight(&xi, u, cos_max, spread_m);
                            if share == 0.0 {
                                continue;
                            }
                            let c = b.colour[k][channel] as f64;
                            b.sum[k] += share * if b.triangle[k] >= base { c * c } else { c };
                        }
                    }
                    b
                })
                .sum
        })
        .collect();
    let mut sum = vec![0.0; n];
    for c in chunks {
        sum.iter_mut().zip(c).for_each(|(x, y)| *x += y);
    }
    let norm = 1.0 / samples.len().max(1) as f64;
    for b in 0..rh {
        for a in 0..rw {
            out[(j0 + b) * w + i0 + a] = sum[b * rw + a] * norm;
        }
    }
    out
}

/// One thread's render buffers and its running sum.
struct Buffers {
    depth: Vec<f64>,
    colour: Vec<Rgb>,
    position: Vec<Point3<f64>>,
    triangle: Vec<u32>,
    sum: Vec<f64>,
}

impl Buffers {
    fn new(n: usize) -> Buffers {
        Buffers {
            depth: vec![f64::INFINITY; n],
            colour: vec![Rgb::default(); n],
            position: vec![Point3::origin(); n],
            triangle: vec![u32::MAX; n],
            sum: vec![0.0; n],
        }
    }

    fn clear(&mut self) {
        self.depth.fill(f64::INFINITY);
        self.triangle.fill(u32::MAX);
    }
}

/// The pixels (column, row, width, height) of `grid` that a ray from the pupil through the
/// aperture can reach, or `None`.
fn lit_pixels(
    pupil: &Pupil,
    aperture: &Aperture,
    focus_depth_m: f64,
    grid: Grid,
) -> Option<(usize, usize, usize, usize)> {
    let zp = pupil.plane_z_m;
    // X = u·(1 − s) + ξ·s with s = (z_p + z_f)/z_p ≥ 1: the extremes pair the aperture's
    // edge with the pupil's opposite edge.
    let s = (zp + focus_depth_m) / zp;
    let r = 0.5 * pupil.diameter_m;
    let span = |(lo, hi): (f64, f64), c: f64| {
        let a = lo * s + (c + r) * (1.0 - s);
        let b = hi * s + (c - r) * (1.0 - s);
        (a.min(b), a.max(b))
    };
    let (xa, xb) = span(aperture.x_m, pupil.centre_m.0);
    let (ya, yb) = span(aperture.y_m, pupil.centre_m.1);
    let g = grid.geometry;
    let (ca, ra) = g.pixel_of(xa, yb);
    let (cb, rb) = g.pixel_of(xb, ya);
    let clamp = |v: f64, n: usize| v.clamp(0.0, n as f64) as usize;
    let (i0, i1) = (
        clamp(ca.floor() - 1.0, grid.width),
        clamp(cb.ceil() + 2.0, grid.width),
    );
    let (j0, j1) = (
        clamp(ra.floor() - 1.0, grid.height),
        clamp(rb.ceil() + 2.0, grid.height),
    );
    (i0 < i1 && j0 < j1).then_some((i0, j0, i1 - i0, j1 - j0))
}

/// A camera at pupil point `u` whose image is the pixel rectangle `rect` of the focus plane
/// `distance_m` away (a sheared, off-axis frustum: eq. 14's projection with the focus plane as
/// its window).
fn view_through(
    u: &Point3<f64>,
    distance_m: f64,
    far_depth_m: f64,
    g: ImageGeometry,
    (i0, j0, w, h): (usize, usize, usize, usize),
) -> raster::View {
    let left = g.x_m(i0 as f64 - 0.5);
    let top = g.y_m(j0 as f64 - 0.5);
    let (width, height) = (w as f64 * g.pitch_m, h as f64 * g.pitch_m);
    let centre = Vector2::new(left + 0.5 * width, top - 0.5 * height);
    let near = 0.5 * u.z;
    let far = u.z + 2.0 * far_depth_m + 0.1;
    raster::View {
        camera: *u,
        projection: projection(
            Vector2::new(width, height),
            distance_m,
            centre - Vector2::new(u.x, u.y),
            near,
            far,
        ),
        width: w as u32,
        height: h as u32,
    }
}

/// The first surface along each pixel's ray of `rect` (column, row, width, height of the
/// focus-plane grid `g`, `distance_m` from pupil point `u`): its world position and its
/// triangle (point sources after the triangles; `u32::MAX` where the ray meets nothing).
pub(crate) fn first_hits(
    subject: &Subject,
    u: &Point3<f64>,
    distance_m: f64,
    g: ImageGeometry,
    rect: (usize, usize, usize, usize),
) -> (Vec<Point3<f64>>, Vec<u32>) {
    let view = view_through(u, distance_m, subject.far_depth_m, g, rect);
    let mut b = Buffers::new(rect.2 * rect.3);
    let mut target = Target {
        depth: &mut b.depth,
        colour: &mut b.colour,
        position: &mut b.position,
        triangle: &mut b.triangle,
    };
    raster::draw(subject.triangles, &view, &mut target);
    let base = subject.triangles.len() as u32;
    for (k, p) in subject.points.iter().enumerate() {
        raster::draw_point(p, base + k as u32, &view, &mut target);
    }
    (b.position, b.triangle)
}

/// The Airy pattern [2·J1(v)/v]² (1 at v = 0).
pub fn airy(v: f64) -> f64 {
    if v.abs() < 1e-8 {
        return 1.0;
    }
    let a = 2.0 * bessel_j1(v) / v;
    a * a
}

/// The Bessel function J1 (rational approximations of Numerical Recipes, sec. 6.5: absolute
/// error below 1e-7).
pub fn bessel_j1(x: f64) -> f64 {
    let ax = x.abs();
    if ax < 8.0 {
        let y = x * x;
        let n = x
            * (72362614232.0
                + y * (-7895059235.0
                    + y * (242396853.1
                        + y * (-2972611.439 + y * (15704.48260 + y * (-30.16036606))))));
        let d = 144725228442.0
            + y * (2300535178.0 + y * (18583304.74 + y * (99447.43394 + y * (376.9991397 + y))));
        n / d
    } else {
        let z = 8.0 / ax;
        let y = z * z;
        let xx = ax - 2.356194491;
        let p = 1.0
            + y * (0.183105e-2
                + y * (-0.3516396496e-4 + y * (0.2457520174e-5 + y * (-0.240337019e-6))));
        let q = 0.04687499995
            + y * (-0.2002690873e-3
                + y * (0.8449199096e-5 + y * (-0.88228987e-6 + y * 0.105787412e-6)));
        let v = (std::f64::consts::FRAC_2_PI / ax).sqrt() * (xx.cos() * p - z * xx.sin() * q);
        if x < 0.0 { -v } else { v }
    }
}

/// `data` (`w`×`h`) convolved with the normalised radial kernel `f(r_px)` of radius
/// `radius_px`, by FFT on a zero-padded grid (no wrap-around).
pub fn convolve(
    data: &[f64],
    w: usize,
    h: usize,
    radius_px: usize,
    f: impl Fn(f64) -> f64,
) -> Vec<f64> {
    let r = radius_px.max(1);
    let (nx, ny) = (smooth(w + 2 * r + 1), smooth(h + 2 * r + 1));
    let mut kernel = vec![Complex64::default(); nx * ny];
    let mut total = 0.0;
    for dy in -(r as isize)..=r as isize {
        for dx in -(r as isize)..=r as isize {
            let d = ((dx * dx + dy * dy) as f64).sqrt();
            if d > r as f64 {
                continue;
            }
            let v = f(d);
            total += v;
            let (x, y) = (dx.rem_euclid(nx as isize), dy.rem_euclid(ny as isize));
            kernel[y as usize * nx + x as usize] = Complex64::new(v, 0.0);
        }
    }
    let mut image = vec![Complex64::default(); nx * ny];
    for y in 0..h {
        for x in 0..w {
            image[y * nx + x] = Complex64::new(data[y * w + x], 0.0);
        }
    }
    let mut planner = FftPlanner::new();
    fft2(&mut kernel, nx, ny, &mut planner, false);
    fft2(&mut image, nx, ny, &mut planner, false);
    image.iter_mut().zip(&kernel).for_each(|(a, b)| *a *= b);
    fft2(&mut image, nx, ny, &mut planner, true);
    let scale = 1.0 / (nx as f64 * ny as f64 * total);
    let mut out = vec![0.0; w * h];
    for y in 0..h {
        for x in 0..w {
            out[y * w + x] = (image[y * nx + x].re * scale).max(0.0);
        }
    }
    out
}

/// The smallest n' ≥ n whose prime factors are 2, 3 and 5.
fn smooth(n: usize) -> usize {
    (n.max(1)..)
        .find(|&m| {
            let mut k = m;
            for p in [2, 3, 5] {
                while k % p == 0 {
                    k /= p;
                }
            }
            k == 1
        })
        .expect("smooth numbers are unbounded")
}

/// A 2-D FFT in place (rows, then columns), unnormalised.
fn fft2(
    data: &mut [Complex64],
    nx: usize,
    ny: usize,
    planner: &mut FftPlanner<f64>,
    inverse: bool,
) {
    let (row, col) = if inverse {
        (planner.plan_fft_inverse(nx), planner.plan_fft_inverse(ny))
    } else {
        (planner.plan_fft_forward(nx), planner.plan_fft_forward(ny))
    };
    data.par_chunks_mut(nx).for_each(|r| row.process(r));
    let mut t = vec![Complex64::default(); nx * ny];
    t.par_chunks_mut(ny).enumerate().for_each(|(x, c)| {
        for (y, v) in c.iter_mut().enumerate() {
            *v = data[y * nx + x];
        }
        col.process(c);
    });
    data.par_chunks_mut(nx).enumerate().for_each(|(y, r)| {
        for (x, v) in r.iter_mut().enumerate() {
            *v = t[x * ny + y];
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// J1 against its integral (1/π)∫₀^π cos(τ − x·sin τ) dτ (Simpson, 2000 intervals).
    #[test]
    fn j1_matches_its_integral() {
        for &x in &[0.1, 1.0, 3.8317, 5.0, 7.9, 8.1, 12.0, 20.0, -2.5] {
            let n = 2000;
            let f = |t: f64| (t - x * t.sin()).cos();
            let hstep = std::f64::consts::PI / n as f64;
            let mut s = f(0.0) + f(std::f64::consts::PI);
            for k in 1..n {
                s += f(k as f64 * hstep) * if k % 2 == 1 { 4.0 } else { 2.0 };
            }
            let integral = s * hstep / 3.0 / std::f64::consts::PI;
            assert!((bessel_j1(x) - integral).abs() < 1e-6, "x {x}");
        }
        // The Airy pattern's first zero.
        assert!(airy(3.8317).abs() < 1e-8);
    }

    /// A point convolved with a kernel gives the kernel, normalised, not wrapped.
    #[test]
    fn convolution_of_a_point_is_the_kernel() {
        let (w, h) = (21, 15);
        let mut d = vec![0.0; w * h];
        d[7 * w + 10] = 1.0;
        let out = convolve(&d, w, h, 3, |r| (-r).exp());
        let total: f64 = out.iter().sum();
        assert!((total - 1.0).abs() < 1e-9);
        assert!((out[7 * w + 11] - out[7 * w + 9]).abs() < 1e-12);
        assert!(out[7 * w + 10] > out[7 * w + 11]);
        assert!(out[0] < 1e-12);
    }
}
