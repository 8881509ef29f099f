//! The layer kernel against eq. 19 summed directly: a point that lies on a layer's plane gives
//! the point's own wave (within the band limit's roll-off and the pixel's obliquity), under a
//! plane and a converging wave; points between planes are moved to their plane's depth, the
//! method's failure, which more layers reduce. Small crops (128×128 pixels of 8 um) keep the
//! FFTs fast; the geometry per pixel is the paper's.

use holodesign::cgh::{self, Emitter, PhaseModel, SlmGrid, layer};
use holodesign::display::{Design, DesignSpec};
use holodesign::lightfield::{self, CameraLayout, HogelRect};
use holodesign::scene::{PointSource, Scene};
use nalgebra::Point3;

fn design(spherical: bool) -> Design {
    Design::from_spec(&DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("128x128".into()),
        wavelength_nm: Some(vec![532.0]),
        illumination: Some(if spherical { "spherical" } else { "plane" }.into()),
        focal_length_mm: spherical.then_some(100.0),
        hogels: Some("1x1".into()),
        depth_range_mm: Some(vec![5.0, 100.0]),
        angular_sampling_ppd: Some(6.0),
        ..DesignSpec::default()
    })
    .unwrap()
}

/// The layer hologram and the direct sum (with the cone test) of `points`, and the largest
/// difference over the pixels within `radius_px` of the SLM centre, relative to the direct
/// field's peak there.
fn compare(spherical: bool, points: &[Point3<f64>], layers: usize, radius_px: f64) -> f64 {
    let d = design(spherical);
    let grid = SlmGrid::of(&d);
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
    let phases = PhaseModel::Random { seed: 5 };
    let layered = layer::layers(&lf, &grid, 532e-9, phases, layers).unwrap();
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
    let direct = cgh::direct(&emitters, &grid, rect, 532e-9, true);
    let inside = |k: usize| {
        let (i, j) = ((k % 128) as f64 - 63.5, (k / 128) as f64 - 63.5);
        (i * i + j * j).sqrt() <= radius_px
    };
    let peak = (0..direct.field.len())
        .filter(|&k| inside(k))
        .map(|k| direct.field[k].norm())
        .fold(0.0, f64::max);
    (0..direct.field.len())
        .filter(|&k| inside(k))
        .map(|k| (layered.field[k] - direct.field[k]).norm() / peak)
        .fold(0.0, f64::max)
}

/// A point at depth `z` whose layer sample falls on the centre of pixel `(i, j)`: under
/// converging light (d_F = 100 mm) the lens law maps x to x·d_F/(z + d_F), so the point sits
/// at the pixel's position scaled back. (Off a pixel centre the deposit moves it by up to half
/// a pixel, the method's lateral quantization.)
fn at_pixel(spherical: bool, i: f64, j: f64, z: f64) -> Point3<f64> {
    let scale = if spherical { (z + 0.1) / 0.1 } else { 1.0 };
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
    for spherical in [false, true] {
        let near = compare(
            spherical,
            &[at_pixel(spherical, 70.0, 60.0, 20e-3)],
            1,
            50.0,
        );
        let far = compare(
            spherical,
            &[at_pixel(spherical, 70.0, 60.0, 60e-3)],
            1,
            50.0,
        );
        println!("spherical {spherical}: 20 mm {near:.2e}, 60 mm {far:.2e}");
        assert!(near < 0.25, "{near}");
        assert!(far < 0.25, "{far}");
    }
}

/// Two points at 20 and 60 mm: with one layer both are moved to its plane at 40 mm and the
/// hologram is wrong (the method's failure: depth is quantized); with two layers each sits on
/// its own plane and the match is as good as for one point.
#[test]
fn points_between_planes_are_moved_to_them() {
    let points = [
        at_pixel(false, 70.0, 60.0, 20e-3),
        at_pixel(false, 50.0, 70.0, 60e-3),
    ];
    let one = compare(false, &points, 1, 50.0);
    let two = compare(false, &points, 2, 50.0);
    println!("one layer {one:.2e}, two layers {two:.2e}");
    assert!(one > 0.5, "{one}");
    assert!(two < 0.25, "{two}");
}
