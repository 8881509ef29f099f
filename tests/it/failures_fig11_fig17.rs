//! Two failure studies of issue 7, each showing where a method breaks where the paper says it
//! does, and that the paper's method does not: the centre camera's clipping nearer than
//! d_min (eq. 10, Fig. 11) and the aliased copies of a point summed outside its diffraction
//! cone (sec. 7.4, Fig. 17).

use holodesign::studies::Study;
use holodesign::studies::fig11::{Fig11Config, Fig11Row};
use holodesign::studies::fig17::{Fig17Config, Fig17Row};

fn fig11_rows() -> Vec<Fig11Row> {
    Fig11Config {
        depth_over_d_min: vec![0.5, 0.9, 1.25, 2.5],
        surface_samples: 60,
        pixel_stride: 30,
        cone_samples: 60,
        ..Fig11Config::default()
    }
    .run(&mut |_| {})
    .unwrap()
}

/// Eq. 10 and Fig. 11. The paper's hogel (8 um, 120 px: d_min = 14.4 mm) on a 4×4 crop
/// (480×480): cropping the SLM keeps every hogel's geometry, and the measure is taken over the
/// 2×2 interior hogels, which have neighbours on every side as on a full panel. Cropped: the
/// surface is sampled 60 times per hogel width (not 200) and every 30th pixel is measured (not
/// every 10th), which coarsens the fractions to about 2 %, not the geometry.
///
/// The centre camera's square frusta, 2·d·tan θ across on a w_h grid, leave 1 − (d/d_min)²
/// of the surface in gaps: 75 % at 0.5·d_min and 19 % at 0.9·d_min. Measured within 3 %
/// (the 1/60 sampling of the four frustum edges), and 0 beyond d_min. The offset camera loses
/// nothing at any depth, and each of its pixels receives nearly all of the surface in its own
/// cone (the 3 % margin: the angle test works on the stored point of a light-field pixel,
/// about 1/115 of the frustum across, so at the cone's rim part of a pixel's footprint falls
/// to either side: the pixel receives 1–3 % less than its cone and up to 2 % from just
/// outside it, the width of one footprint at the rim).
#[test]
fn the_centre_camera_clips_nearer_than_d_min_and_the_offset_camera_does_not() {
    let rows = fig11_rows();
    let d_min = rows[0].d_min_m;
    // Fig. 11's number, from the library's layout.
    assert!((d_min - 14.4e-3).abs() < 0.05e-3, "d_min {d_min}");
    for r in &rows {
        eprintln!(
            "{:28} d/d_min {:.2}: clipped {:.4} (eq. 10 {:.4}), coverage {:.4} (min {:.4}), over {:.4}",
            r.method,
            r.depth_over_d_min,
            r.clipped_fraction,
            r.clipped_eq10,
            r.pixel_coverage_mean,
            r.pixel_coverage_min,
            r.oversampled_mean
        );
    }
    for r in &rows {
        assert!(
            (r.clipped_fraction - r.clipped_eq10).abs() < 0.03,
            "{r:?}: clipped against eq. 10"
        );
        match r.method.as_str() {
            "light-field" => {
                assert!(r.clipped_fraction < 0.005, "{r:?}");
                assert!(r.pixel_coverage_mean > 0.97, "{r:?}");
                assert!(r.oversampled_mean < 0.02, "{r:?}");
            }
            _ if r.depth_over_d_min < 1.0 => {
                // A clear loss: at 0.9·d_min eq. 10 leaves a tenth of each hogel uncovered on
                // each axis, 19 % of the area; require 15 %.
                assert!(r.clipped_fraction > 0.15, "{r:?}");
            }
            _ => assert!(r.clipped_fraction < 0.005, "{r:?}"),
        }
    }
    // The centre camera also under-samples each pixel's cone at every depth (its camera sits
    // at the hogel centre, not at the pixel), and without the angle test it over-samples.
    for r in rows.iter().filter(|r| r.method != "light-field") {
        assert!(r.pixel_coverage_mean < 0.95, "{r:?}");
        if r.method == "center-camera/no-angle-test" {
            assert!(r.oversampled_mean > 0.05, "{r:?}");
        } else {
            assert!(r.oversampled_mean < 0.02, "{r:?}");
        }
    }
}

#[test]
fn fig11_refuses_too_few_hogels_naming_the_field() {
    let e = Fig11Config {
        hogels: 2,
        ..Fig11Config::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("hogels"), "{e}");
}

fn fig17_rows() -> Vec<Fig17Row> {
    Fig17Config {
        hogel_px: vec![15, 120],
        depths_m: vec![10e-3],
        angular_sampling_ppd: 10.0,
        ..Fig17Config::default()
    }
    .run(&mut |_| {})
    .unwrap()
}

/// Sec. 7.4 and Fig. 17, in `tests/it/reconstruct.rs`'s aliasing geometry: 8 um, the point at
/// (0.2 mm, 0) and z0 = 10 mm, Δs = z0·λ/Δp = 0.665 mm, on 240×120 pixels (the 1080p panel's
/// width ÷8; its cone, 0.67 mm across, is far smaller than the SLM). Cropped: 2 hogel sizes
/// (15 and 120 px) and one depth, and 10 px/deg instead of 30: the point source is stored at
/// its exact position whatever the sampling, so the sampling changes only how finely the
/// window is quantized, which the angle test corrects.
///
/// Without the window and the angle test, 120-px hogels put the point into every pixel of
/// both hogels its cone touches (the whole SLM): the copies along its row sit Δs apart within
/// 1 % (peaks located to a fraction of the 4 um image pixel, 0.6 % of Δs; the non-paraxial
/// fold moves them by about θ²/2 ≈ 0.1 %), and they hold well over 20 % of the energy (their
/// folds cover most of the SLM). With 15-px hogels the light field reaches only up to
/// 120 um beyond the cone and the copies are weaker. With the paper's window and angle test
/// no pixel sums the point outside its cone, no copy is found and the energy beyond ±Δs/2 is
/// that of the cone aperture's rings and its rim drawn on the 8 um pixel grid (measured
/// 2.5 %; an ideal disc's Airy rings leave 0.5 % beyond 34 first-null radii): below 5 %, and
/// the aliased case holds more than ten times as much.
#[test]
fn summing_outside_the_cone_aliases_into_copies_spaced_z0_lambda_over_pitch() {
    let rows = fig17_rows();
    for r in &rows {
        eprintln!(
            "{:24} hogel {:4} um: {} px sum the point, {:.3} outside the cone; copy energy {:.4}, {} copies, spacing {:?} (Δs {:.4} mm)",
            r.method,
            r.hogel_um,
            r.pixels_summing,
            r.outside_cone_fraction,
            r.copy_energy_fraction,
            r.copies_on_row,
            r.measured_spacing_m.map(|s| s / 1e-3),
            r.spacing_formula_m / 1e-3
        );
    }
    let find = |method: &str, hogel_px: u32| {
        rows.iter()
            .find(|r| r.method == method && r.hogel_px == hogel_px)
            .unwrap()
    };
    let aliased = find("no-window/no-angle-test", 120);
    assert!((aliased.spacing_formula_m - 0.665e-3).abs() < 1e-6);
    assert!(aliased.copies_on_row >= 2, "{aliased:?}");
    let spacing = aliased.measured_spacing_m.unwrap();
    assert!(
        (spacing - aliased.spacing_formula_m).abs() / aliased.spacing_formula_m < 0.01,
        "{aliased:?}"
    );
    assert!(aliased.copy_energy_fraction > 0.2, "{aliased:?}");
    assert!(aliased.outside_cone_fraction > 0.5, "{aliased:?}");
    let small = find("no-window/no-angle-test", 15);
    assert!(
        small.outside_cone_fraction < aliased.outside_cone_fraction
            && small.copy_energy_fraction < aliased.copy_energy_fraction,
        "{small:?}"
    );
    for hogel_px in [15, 120] {
        let clean = find("light-field", hogel_px);
        assert_eq!(clean.outside_cone_fraction, 0.0, "{clean:?}");
        assert_eq!(clean.copies_on_row, 0, "{clean:?}");
        assert!(clean.copy_energy_fraction < 0.05, "{clean:?}");
        assert!(aliased.copy_energy_fraction > 10.0 * clean.copy_energy_fraction);
    }
}

#[test]
fn fig17_refuses_a_hogel_that_does_not_divide_the_slm_naming_the_field() {
    let e = Fig17Config {
        hogel_px: vec![7],
        ..Fig17Config::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("hogel_px"), "{e}");
}
