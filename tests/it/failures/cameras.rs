//! The centre camera's clipping nearer than d_min (eq. 10, Fig. 11;
//! `holodesign::studies::fig11`): the centre camera's square frusta leave part of a near
//! surface in gaps that no pixel receives, where eq. 10 puts them; the offset camera (the
//! paper's) loses nothing at any depth.

use holodesign::studies::Study;
use holodesign::studies::fig11::{Fig11Config, Fig11Row};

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
