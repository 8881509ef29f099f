//! The reference kernel (`cgh::reference`): each pixel sums the samples of its hogel that its
//! own view sees, plus what only it sees. Checked against the kernels it must equal where
//! nothing is approximated, and against the errors it must expose where something is:
//! - a plane with nothing in front of it: every sample of the hogel is seen by every pixel,
//!   so the reference is the light-field kernel without the window, to rounding;
//! - the reference's own per-pixel samples: with one-pixel hogels the reference is the
//!   per-pixel kernel (each view sees all its own samples);
//! - the occluders scene: pixels away from the hogel centre see past the near square's edge,
//!   so the reference differs from the hogel's field there, and only there;
//! - the centre camera's clipping (eq. 10): a plane nearer than d_min falls partly outside
//!   the centre cameras' frusta; the reference fills the gaps from the pixels' own views.
//!
//! Designs are a cropped 8 um SLM (a few hogels of 40 px, one wavelength), so that the
//! per-pixel views of a whole tile render in seconds while each hogel keeps the cone and
//! camera geometry of the full panel.

use crate::util::{check_twin, check_twin_rms, rel_rms};
use holodesign::cgh::{self, Hologram, KernelOptions, PhaseModel, Precision, SlmGrid, reference};
use holodesign::display::{Design, DesignSpec};
use holodesign::lightfield::{self, CameraLayout, HogelRect, LightField};
use holodesign::scene::{PlaneSpec, Scene, SceneParams, occluders, plane};
use nalgebra::Vector2;
use num_complex::Complex64;

fn design(spherical: bool, hogels: &str) -> Design {
    design_from(spherical, hogels, 1.0)
}

/// The design with its scene range starting `near_mm` from the SLM.
fn design_from(spherical: bool, hogels: &str, near_mm: f64) -> Design {
    Design::from_spec(&DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("120x120".into()),
        wavelength_nm: Some(vec![532.0]),
        illumination: Some(if spherical { "spherical" } else { "plane" }.into()),
        hogels: Some(hogels.into()),
        depth_range_mm: Some(vec![near_mm, 60.0]),
        ..DesignSpec::default()
    })
    .unwrap()
}

/// The per-pixel views of the pixels of `rect` (SLM pixels).
fn pixel_views(d: &Design, scene: &Scene, rect: HogelRect) -> LightField {
    lightfield::render(
        scene,
        lightfield::views(d, CameraLayout::PixelHogels, Some(rect)).unwrap(),
    )
}

fn exact() -> KernelOptions {
    KernelOptions {
        window: false,
        precision: Precision::F64,
        ..KernelOptions::default()
    }
}

/// A wide plane at `depth_m` (textured, so amplitudes vary).
fn wide_plane(d: &Design, depth_m: f64) -> Scene {
    plane(
        &SceneParams::for_design(d),
        &PlaneSpec {
            depth_m: Some(depth_m),
            size_m: Some(Vector2::new(0.2, 0.2)),
            ..PlaneSpec::default()
        },
    )
}

/// The central 20×20 pixels (50..70 on both axes) of a field over hogel (1, 1) of a 3×3
/// design, pixels 40..80.
fn centre_of(kernel: &Hologram) -> Vec<Complex64> {
    (50..70)
        .flat_map(|j| (50..70).map(move |i| (i, j)))
        .map(|(i, j)| kernel.field[(j - 40) * 40 + (i - 40)])
        .collect()
}

fn unoccluded_plane_equals_the_windowless_kernel(spherical: bool) {
    let d = design(spherical, "3x3");
    let grid = SlmGrid::of(&d);
    let scene = wide_plane(&d, 30e-3);
    let tile = HogelRect {
        x0: 1,
        y0: 1,
        width: 1,
        height: 1,
    };
    let samples = lightfield::render(
        &scene,
        lightfield::views(&d, CameraLayout::Offset, Some(tile)).unwrap(),
    );
    // The hogel's central 20×20 pixels.
    let px = HogelRect {
        x0: 50,
        y0: 50,
        width: 20,
        height: 20,
    };
    let pixels = pixel_views(&d, &scene, px);
    let phases = PhaseModel::Smooth { seed: 2 };
    check_twin(
        |_| {
            let (mut fields, pairs) =
                reference::reference(&samples, &pixels, &grid, &d.wavelengths_m, phases)
                    .expect("the pixels lie in the hogel");
            assert!(pairs > 0);
            fields.remove(0)
        },
        |_| {
            centre_of(&cgh::light_field(
                &samples,
                &grid,
                d.wavelengths_m[0],
                phases,
                exact(),
            ))
        },
        [format!("spherical {spherical}")],
        1e-9,
    );
}

#[test]
fn on_an_unoccluded_plane_the_reference_is_the_windowless_kernel() {
    unoccluded_plane_equals_the_windowless_kernel(false);
    unoccluded_plane_equals_the_windowless_kernel(true);
}

/// With one-pixel hogels the samples are the pixels' own: the reference is the per-pixel
/// kernel, occluders and all.
#[test]
fn with_one_pixel_hogels_the_reference_is_the_per_pixel_kernel() {
    let d = design(false, "3x3");
    let grid = SlmGrid::of(&d);
    let scene = occluders(&SceneParams::for_design(&d));
    let px = HogelRect {
        x0: 50,
        y0: 50,
        width: 12,
        height: 12,
    };
    let pixels = pixel_views(&d, &scene, px);
    let phases = PhaseModel::Smooth { seed: 3 };
    check_twin(
        |_| {
            reference::reference(&pixels, &pixels, &grid, &d.wavelengths_m, phases)
                .expect("the pixels are their own hogels")
                .0
                .remove(0)
        },
        |_| cgh::light_field(&pixels, &grid, d.wavelengths_m[0], phases, exact()).field,
        ["one-pixel hogels, occluders"],
        1e-9,
    );
}

/// On the occluders scene the hogel's samples are right for the pixels at its centre, where
/// the camera's view is nearly theirs, and wrong toward its edges, where pixels see past the
/// near square: the reference differs from the windowless kernel by more at the edges.
#[test]
fn occlusion_errors_grow_from_the_hogel_centre() {
    let d = design_from(false, "1x1", 10.0);
    let grid = SlmGrid::of(&d);
    let scene = occluders(&SceneParams::for_design(&d));
    let samples = lightfield::render(
        &scene,
        lightfield::views(&d, CameraLayout::Offset, None).unwrap(),
    );
    let phases = PhaseModel::Smooth { seed: 4 };
    let kernel = cgh::light_field(&samples, &grid, d.wavelengths_m[0], phases, exact());
    // A row of pixels through the middle of the SLM, from edge to centre.
    let row = HogelRect {
        x0: 0,
        y0: 60,
        width: 120,
        height: 1,
    };
    let pixels = pixel_views(&d, &scene, row);
    let (fields, _) = reference::reference(&samples, &pixels, &grid, &d.wavelengths_m, phases)
        .expect("the row lies in the hogel");
    let kernel_row = &kernel.field[60 * 120..61 * 120];
    let err = |range: std::ops::Range<usize>| {
        let (num, den) = range.fold((0.0, 0.0), |(n, m), i| {
            (
                n + (fields[0][i] - kernel_row[i]).norm_sqr(),
                m + kernel_row[i].norm_sqr(),
            )
        });
        (num / den).sqrt()
    };
    let (edge, centre) = (err(0..10).max(err(110..120)), err(55..65));
    assert!(centre < 0.05, "centre {centre}");
    assert!(
        edge > 2.0 * centre && edge > 0.05,
        "edge {edge}, centre {centre}"
    );
}

/// Eq. 10: the centre cameras' frusta leave gaps nearer than d_min; the reference (its own
/// views fill them) differs from the centre-camera kernel there by a large share of the field,
/// and the offset camera's reference does not differ from its own windowless kernel.
#[test]
fn the_reference_restores_what_the_centre_camera_clips() {
    let d = design(false, "3x3");
    let grid = SlmGrid::of(&d);
    let d_min = lightfield::views(&d, CameraLayout::Offset, None)
        .unwrap()
        .camera_distance_m;
    let scene = wide_plane(&d, 0.5 * d_min);
    let tile = HogelRect {
        x0: 1,
        y0: 1,
        width: 1,
        height: 1,
    };
    // The hogel's central 20×20 pixels.
    let px = HogelRect {
        x0: 50,
        y0: 50,
        width: 20,
        height: 20,
    };
    let pixels = pixel_views(&d, &scene, px);
    let phases = PhaseModel::Smooth { seed: 5 };
    let samples =
        |layout| lightfield::render(&scene, lightfield::views(&d, layout, Some(tile)).unwrap());
    let by_reference = |layout| {
        reference::reference(&samples(layout), &pixels, &grid, &d.wavelengths_m, phases)
            .unwrap()
            .0
            .remove(0)
    };
    let by_kernel = |layout| {
        centre_of(&cgh::light_field(
            &samples(layout),
            &grid,
            d.wavelengths_m[0],
            phases,
            exact(),
        ))
    };
    check_twin_rms(
        |&layout| by_kernel(layout),
        |&layout| by_reference(layout),
        [CameraLayout::Offset],
        1e-9,
    );
    let centre = rel_rms(
        &by_kernel(CameraLayout::CenterCamera),
        &by_reference(CameraLayout::CenterCamera),
    );
    assert!(centre > 0.1, "centre camera {centre}");
}
