//! The layer kernel against eq. 19 summed directly: a point that lies on a layer's plane gives
//! the point's own wave (within the band limit's roll-off and the pixel's obliquity), under a
//! plane and a converging wave; points between planes are moved to their plane's depth, the
//! method's failure, which more layers reduce. Small crops (128×128 pixels of 8 um) keep the
//! FFTs fast; the geometry per pixel is the paper's.

use crate::util::{CONVERGING, check_twin, crop_design, peak_error};
use holodesign::cgh::{self, Emitter, PhaseModel, SlmGrid, layer};
use holodesign::display::{Design, Illumination};
use holodesign::lightfield::{self, CameraLayout, HogelRect};
use holodesign::scene::{PointSource, Scene};
use nalgebra::Point3;
use num_complex::Complex64;

/// The crop every test here runs on: 128×128 pixels, one hogel.
fn design(illumination: Illumination) -> Design {
    crop_design("128x128", "1x1", illumination)
}

/// Which hologram of `points`: the layer method's with this many layers, or the direct sum.
#[derive(Debug, Clone, Copy)]
enum Form {
    Layers(usize),
    Direct,
}

/// The hologram of `points` by `form` (the direct sum with the cone test), over the pixels
/// within 50 pixels of the SLM centre: the cone's footprint, where the layer method's band
/// limit holds.
fn field(illumination: Illumination, points: &[Point3<f64>], form: Form) -> Vec<Complex64> {
    let d = design(illumination);
    let grid = SlmGrid::of(&d);
    let phases = PhaseModel::Random { seed: 5 };
    let hologram = match form {
        Form::Layers(layers) => {
            let scene = Scene {
                name: "points".into(),
                meshes: Vec::new(),
                points: points
                    .iter()
                    .map(|&position| PointSource {
                        position,
                        colour: [0.8; 3],
                    })
                    .collect(),
            };
            let lf = lightfield::render(
                &scene,
                lightfield::views(&d, CameraLayout::SingleHogel, None).unwrap(),
            );
            layer::layers(&lf, &grid, 532e-9, phases, layers).unwrap()
        }
        Form::Direct => {
            let emitters: Vec<Emitter> = points
                .iter()
                .enumerate()
                .map(|(k, q)| Emitter {
                    position: *q,
                    amplitude: 0.8,
                    // The rendered point's id is its index (no triangles).
                    phase: phases.phase(k as u32, q),
                })
                .collect();
            let rect = HogelRect {
                x0: 0,
                y0: 0,
                width: 128,
                height: 128,
            };
            cgh::direct(&emitters, &grid, rect, 532e-9, true)
        }
    };
    let inside = |k: usize| {
        let (i, j) = ((k % 128) as f64 - 63.5, (k / 128) as f64 - 63.5);
        (i * i + j * j).sqrt() <= 50.0
    };
    (0..hologram.field.len())
        .filter(|&k| inside(k))
        .map(|k| hologram.field[k])
        .collect()
}

/// A point at depth `z` whose layer sample falls on the centre of pixel `(i, j)`: under
/// converging light (d_F = 100 mm) the lens law maps x to x·d_F/(z + d_F), so the point sits
/// at the pixel's position scaled back. (Off a pixel centre the deposit moves it by up to half
/// a pixel, the method's lateral quantization.)
fn at_pixel(illumination: Illumination, i: f64, j: f64, z: f64) -> Point3<f64> {
    let scale = match illumination {
        Illumination::Plane => 1.0,
        Illumination::Spherical { focal_length_m } => (z + focal_length_m) / focal_length_m,
    };
    Point3::new(
        (i + 0.5 - 64.0) * 8e-6 * scale,
        (64.0 - j - 0.5) * 8e-6 * scale,
        -z,
    )
}

/// A layer pixel propagated by the band-limited angular spectrum is a point's wave cut at the
/// band's sharp edge: the grid's Nyquist square |f| < 1/(2p) at 20 mm, and beyond about 31 mm
/// Matsushima's limit 1/(λ·sqrt((2Δf·z)² + 1)) (32 mm⁻¹ at 60 mm on this padded 256 grid).
/// The edge's Fresnel zone, 1/sqrt(λz) wide in frequency, against its distance from the
/// pixel's local frequency sets a ripple of order 10 %: measured 9 % at 20 mm and up to 17 %
/// in amplitude at 60 mm (and 18 % at 20 mm under the converging wave, whose footprint, θ·z',
/// is narrower). So within the cone's footprint a point on its plane matches the direct sum to
/// 25 %, under a plane and a converging wave (whose lens law is paraxial: its fourth-order
/// phase error is below 2e-3 rad here). The bound is the layer method's own error, part of
/// what the speed–accuracy chart shows; a point off its plane is wrong by the whole field.
#[test]
fn a_point_on_a_layer_plane_gives_its_own_wave() {
    let cases = [Illumination::Plane, CONVERGING]
        .into_iter()
        .flat_map(|illumination| [20e-3, 60e-3].map(|z| (illumination, z)));
    let point = |&(illumination, z): &(Illumination, f64)| [at_pixel(illumination, 70.0, 60.0, z)];
    check_twin(
        |case| field(case.0, &point(case), Form::Layers(1)),
        |case| field(case.0, &point(case), Form::Direct),
        cases,
        0.25,
    );
}

/// Two points at 20 and 60 mm: with one layer both are moved to its plane at 40 mm and the
/// hologram is wrong (the method's failure: depth is quantized); with two layers each sits on
/// its own plane and the match is as good as for one point.
#[test]
fn points_between_planes_are_moved_to_them() {
    let plane = Illumination::Plane;
    let points = [
        at_pixel(plane, 70.0, 60.0, 20e-3),
        at_pixel(plane, 50.0, 70.0, 60e-3),
    ];
    let direct = field(plane, &points, Form::Direct);
    let one = peak_error(&field(plane, &points, Form::Layers(1)), &direct);
    println!("one layer {one:.2e}");
    assert!(one > 0.5, "{one}");
    check_twin(
        |&form| field(plane, &points, form),
        |_| direct.clone(),
        [Form::Layers(2)],
        0.25,
    );
}
