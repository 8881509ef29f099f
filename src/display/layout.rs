//! The hogel layout (secs. 5.1–5.2, 7.6): the hogel grid, one offset camera per hogel with its
//! off-axis projection (eq. 14), the sliding windows (eqs. 11, 15, 16) and the elemental image
//! resolution (eqs. 29, 30).
//!
//! Frames: world coordinates have the (virtual) SLM in the plane z = 0, centred on the origin,
//! x along its width, y along its height, and the eye on the +z side; the scene lies at z < 0,
//! a scene depth d from the SLM being z = −d. Hogel (i, j) has i = 0 at −x and j = 0 at +y
//! (the top row, as in an image). A camera sits d_cz in front of the SLM (z = +d_cz) and looks
//! down −z without rotation; camera space is world space translated to the camera, so an SLM
//! pixel has camera-space z = −d_cz (eq. 17). Near and far planes are the scene's depth range
//! converted to camera distances, D = d + d_cz (NOTES.md).
//!
//! Rectangular hogels: the camera distance is taken from the narrower side, so the frustum
//! covers every pixel's cone on both axes (on the wider axis it is wider than needed).

use nalgebra::{Matrix4, Point3, Vector2};

use super::design::Grid;
use super::optics;

/// Inputs of one layout: the effective SLM's geometry at one wavelength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayoutInputs {
    /// Effective pixel pitch, metres.
    pub pitch_m: f64,
    /// Effective SLM resolution.
    pub pixels: Grid,
    /// Hogel grid (divides `pixels`).
    pub hogels: Grid,
    /// Wavelength, metres.
    pub wavelength_m: f64,
    /// d_F of the converging wave; `None` for a plane wave.
    pub focal_length_m: Option<f64>,
    /// Scene depth range [d1, d2] from the SLM, metres.
    pub depth_near_m: f64,
    /// Far end of the depth range.
    pub depth_far_m: f64,
    /// Target sampling, pixels per radian.
    pub angular_sampling_per_rad: f64,
}

/// One hogel and its camera.
#[derive(Debug, Clone, PartialEq)]
pub struct Hogel {
    /// Column (from −x) and row (from +y).
    pub index: (u32, u32),
    /// Hogel centre on the SLM, world coordinates.
    pub center: Point3<f64>,
    /// Camera position, world coordinates.
    pub camera: Point3<f64>,
    /// Eq. 13: (d_cx, d_cy), the hogel centre relative to its camera, laterally.
    pub offset: Vector2<f64>,
    /// Eq. 14: camera space → clip space, OpenGL conventions (NDC z from −1 at D1 to +1 at D2).
    pub projection: Matrix4<f64>,
}

impl Hogel {
    /// World → camera space (a translation).
    pub fn view(&self) -> Matrix4<f64> {
        Matrix4::new_translation(&(-self.camera.coords))
    }
}

/// The hogel layout at one wavelength.
#[derive(Debug, Clone, PartialEq)]
pub struct HogelLayout {
    /// The inputs it was built from.
    pub inputs: LayoutInputs,
    /// Pixels per hogel.
    pub hogel_px: Grid,
    /// Hogel width w_h and height, metres.
    pub hogel_size_m: Vector2<f64>,
    /// d_cz: eq. 10 (plane) or eq. 12 (spherical), for the narrower hogel side.
    pub camera_distance_m: f64,
    /// Eq. 29: the hogel viewing cone along x and y, radians.
    pub cone_rad: Vector2<f64>,
    /// P_w1: elemental image pixels for the target sampling (eq. 30 with β = 1/target).
    pub elemental_px: Grid,
    /// Eq. 30 with β = max(1 arcmin, Δα_max): the most pixels worth rendering.
    pub elemental_px_max: Vector2<f64>,
    /// w2/w1 along x and y (eqs. 11, 15): the sliding window as a fraction of the elemental image.
    pub window_fraction: Vector2<f64>,
    /// P_w2: sliding window pixels.
    pub window_px: Grid,
    /// Eq. 16: w3/w2, the error-free part of the window along one axis.
    pub error_free_fraction: f64,
}

impl HogelLayout {
    /// Build the layout.
    pub fn new(inputs: LayoutInputs) -> HogelLayout {
        let LayoutInputs {
            pitch_m,
            pixels,
            hogels,
            wavelength_m: l,
            focal_length_m,
            ..
        } = inputs;
        let hogel_px = Grid {
            x: pixels.x / hogels.x,
            y: pixels.y / hogels.y,
        };
        let size = Vector2::new(hogel_px.x as f64 * pitch_m, hogel_px.y as f64 * pitch_m);
        let narrow = size.x.min(size.y);
        let d_cz = match focal_length_m {
            None => optics::cone_crossing_distance(narrow, l, pitch_m),
            Some(f) => optics::spherical_camera_distance(
                f,
                optics::spherical_eye_box(f, l, pitch_m),
                narrow,
            ),
        };
        let (d1, d2) = (inputs.depth_near_m, inputs.depth_far_m);
        let cone = size.map(|w| optics::hogel_cone(w, d_cz));
        let window_fraction = size.map(|w| optics::window_fraction(d2, d_cz, w, l, pitch_m));
        let beta = match focal_length_m {
            Some(f) => (1.0f64 / 60.0).to_radians().max(pitch_m / f),
            None => (1.0f64 / 60.0).to_radians(),
        };
        let elemental = cone.map(|c| (c * inputs.angular_sampling_per_rad).ceil().max(1.0));
        let elemental_px = Grid {
            x: elemental.x as u32,
            y: elemental.y as u32,
        };
        let window = elemental
            .component_mul(&window_fraction)
            .map(|p| p.ceil().max(1.0));
        let window_px = Grid {
            x: window.x as u32,
            y: window.y as u32,
        };

        HogelLayout {
            inputs,
            hogel_px,
            hogel_size_m: size,
            camera_distance_m: d_cz,
            cone_rad: cone,
            elemental_px,
            elemental_px_max: cone / beta,
            window_fraction,
            window_px,
            error_free_fraction: optics::error_free_fraction(d1, d2, d_cz),
        }
    }

    /// Hogel (i, j): its centre, its camera (eqs. 10, 12, 13) and its projection (eq. 14).
    pub fn hogel(&self, i: u32, j: u32) -> Hogel {
        let (grid, size, d_cz) = (
            self.inputs.hogels,
            self.hogel_size_m,
            self.camera_distance_m,
        );
        let cx = (i as f64 - (grid.x as f64 - 1.0) / 2.0) * size.x;
        let cy = ((grid.y as f64 - 1.0) / 2.0 - j as f64) * size.y;
        let offset = match self.inputs.focal_length_m {
            None => Vector2::zeros(),
            Some(f) => Vector2::new(
                optics::camera_displacement(cx, d_cz, f),
                optics::camera_displacement(cy, d_cz, f),
            ),
        };
        let (near, far) = (
            self.inputs.depth_near_m + d_cz,
            self.inputs.depth_far_m + d_cz,
        );
        Hogel {
            index: (i, j),
            center: Point3::new(cx, cy, 0.0),
            camera: Point3::new(cx - offset.x, cy - offset.y, d_cz),
            offset,
            projection: projection(size, d_cz, offset, near, far),
        }
    }

    /// Every hogel, row by row from the top. Built on demand: a layout of one-pixel hogels
    /// (the reference kernel's) has as many as the SLM has pixels.
    pub fn hogels(&self) -> impl Iterator<Item = Hogel> + '_ {
        let grid = self.inputs.hogels;
        (0..grid.y).flat_map(move |j| (0..grid.x).map(move |i| self.hogel(i, j)))
    }

    /// Rendered views: one per hogel.
    pub fn views(&self) -> u64 {
        self.inputs.hogels.x as u64 * self.inputs.hogels.y as u64
    }

    /// Light-field pixels: views × P_w1 × P_w1.
    pub fn light_field_px(&self) -> u64 {
        self.views()
            .saturating_mul(self.elemental_px.x as u64 * self.elemental_px.y as u64)
    }

    /// Point-pixel pairs per hologram at this wavelength: P_ws × P_w2 × P_w2.
    pub fn pairs(&self) -> u64 {
        (self.inputs.pixels.x as u64 * self.inputs.pixels.y as u64)
            .saturating_mul(self.window_px.x as u64 * self.window_px.y as u64)
    }
}

#[rustfmt::skip]
/// Eq. 14: the off-axis perspective projection of a camera d_cz in front of a hogel of size
/// (w_h, h_h) whose centre is (d_cx, d_cy) from the camera, with near and far planes at camera
/// distances `near` and `far`.
pub fn projection(size: Vector2<f64>, d_cz: f64, offset: Vector2<f64>, near: f64, far: f64) -> Matrix4<f64> {
    Matrix4::new(
        2.0 * d_cz / size.x, 0.0, 2.0 * offset.x / size.x, 0.0,
        0.0, 2.0 * d_cz / size.y, 2.0 * offset.y / size.y, 0.0,
        0.0, 0.0, -(far + near) / (far - near), -2.0 * far * near / (far - near),
        0.0, 0.0, -1.0, 0.0,
    )
}
