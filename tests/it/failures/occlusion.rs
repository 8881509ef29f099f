//! Hogel size against occlusion (eq. 16, sec. 5.1; `holodesign::studies::occlusion`): a
//! hogel's camera sees past an occluder's edge where its pixels do not, an error that grows
//! with the hogel as eq. 16 says and is absent with one-pixel hogels (the reference's own
//! views).
//!
//! 240×240 px of 8 um (1.92 mm), the `occluders` scene of the 10–1000 mm range, 30 px/deg,
//! 64 compared pixels and four hogel sizes (1, 4, 24, 120 px) instead of the study's 256
//! pixels and ten sizes. Fewer pixels sample the places inside a hogel more coarsely; the
//! geometry (viewpoints, windows, cone test) is the same.

use holodesign::studies::Study;
use holodesign::studies::occlusion::OcclusionConfig;

fn occlusion_small() -> OcclusionConfig {
    OcclusionConfig {
        hogel_px: vec![1, 4, 24, 120],
        pixels: 64,
        ..OcclusionConfig::default()
    }
}

/// Eq. 16 and sec. 5.1. One-pixel hogels are the reference's own views: no error at all. The
/// error grows with the hogel. Eq. 16's 1 − w3/w2, taken with the scene's own depths (the
/// occluder at z_n, the background at z_f, for [d1, d2]), is ≈ d_cz·(1/z_n − 1/z_f): the
/// parallax between the two depths for a viewpoint moved by d_cz, as a share of the window.
/// The band where the hogel camera and the pixel disagree runs along the occluder's edge and
/// is that parallax wide or less (lateral offset ≤ w_h/2 = d_cz·tan θ, axial d_cz), so
/// - it is a bound: the error, as a share of the directions that see a surface, is below it;
/// - both are linear in w_h for small hogels (d_cz ∝ w_h, eq. 10): the log-log slopes between
///   4 and 24 px agree within 0.35 (64 pixels count only ~50 erroneous directions at 4 px,
///   a 15 % count error, ±0.1 in slope, and the axial term adds a little curvature);
/// - their ratio, the share of the surface along occluding edges, stays within a factor 2
///   from 4 to 120 px (beyond that the band outgrows the background square and saturates).
#[test]
fn occlusion_error_is_zero_for_one_pixel_hogels_and_grows_like_eq16() {
    let rows = occlusion_small().run(&mut |_| {}).unwrap();
    for r in &rows {
        eprintln!("{r:?}");
    }
    assert_eq!(rows[0].hogel_px, 1);
    assert!(rows[0].occlusion_error == 0.0, "{:?}", rows[0]);
    for pair in rows.windows(2) {
        assert!(
            pair[1].occlusion_error > pair[0].occlusion_error,
            "{pair:?}"
        );
    }
    for r in &rows {
        assert!(r.surface_directions > 1000, "{r:?}");
        assert!(
            r.occlusion_error_of_surface <= r.eq16_scene_ambiguous_1d,
            "{r:?}"
        );
        assert!(r.occlusion_error <= r.eq16_ambiguous_2d, "{r:?}");
    }
    let (a, b) = (&rows[1], &rows[2]);
    let size = (b.hogel_mm / a.hogel_mm).ln();
    let measured = (b.occlusion_error_of_surface / a.occlusion_error_of_surface).ln() / size;
    let eq16 = (b.eq16_scene_ambiguous_1d / a.eq16_scene_ambiguous_1d).ln() / size;
    assert!((measured - eq16).abs() < 0.35, "slopes {measured} {eq16}");
    let ratios: Vec<f64> = rows[1..]
        .iter()
        .map(|r| r.occlusion_error_of_surface / r.eq16_scene_ambiguous_1d)
        .collect();
    let (lo, hi) = ratios
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    assert!(hi / lo < 2.0, "{ratios:?}");
}

#[test]
fn occlusion_refuses_a_hogel_that_does_not_divide_the_slm_naming_the_field() {
    let e = OcclusionConfig {
        hogel_px: vec![7],
        ..OcclusionConfig::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("hogel_px"), "{e}");
}
