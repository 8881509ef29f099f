//! Two failure studies of issue 7 on small grids.
//!
//! **Fig. 15** (`holodesign::studies::fig15`): cropped to 2×2 of the paper's 120-pixel hogels
//! (1080p in 16×9 hogels: w_h = 0.96 mm, d_cz = 14.4 mm, the hogel cone φ = 3.81° and so the
//! elemental image sizes 23, 69, 115, 172 px at 6, 18, 30, 45 px/deg are the paper's). Only the
//! number of hogels is cut; the grid each hogel lays on the plane, s = (z + d_cz)·w_h/(d_cz·P_w1),
//! depends on the hogel alone, so the pattern the eye sees in the interior is the full panel's.
//! The eye sits at the crop's eq. 3 eye relief (29 mm) rather than the panel's: the simulated
//! pupil then sees the whole crop, and the test judges the grid from the camera distance, the
//! coarsest any eye at d_e ≥ d_cz sees it.
//!
//! **Occlusion** (`holodesign::studies::occlusion`): 240×240 px of 8 um (1.92 mm), the
//! `occluders` scene of the 10–1000 mm range, 30 px/deg, 64 compared pixels and four hogel sizes
//! (1, 4, 24, 120 px) instead of the study's 256 pixels and ten sizes. Fewer pixels sample the
//! places inside a hogel more coarsely; the geometry (viewpoints, windows, cone test) is the
//! same.

use holodesign::studies::Study;
use holodesign::studies::fig15::Fig15Config;
use holodesign::studies::occlusion::OcclusionConfig;

fn fig15_small() -> Fig15Config {
    Fig15Config {
        hogels_across: 2,
        oversample: 2,
        ..Fig15Config::default()
    }
}

/// Sec. 7.6, Fig. 15. At 6 px/deg the grid (s ≈ 100 um, twelve pitches) is a lattice of
/// separate spots about Δp wide: its modulation at the grid frequencies is near a spike
/// train's 2 (the floor 0.3 is ten times the 3 % this study counts as visible, and a 30 %
/// modulation at 10 cycles/mm is plain to see). The contrast std/mean falls as the sampling
/// rises and the spots merge. The strongest frequency in the image lies on the predicted grid
/// (m/s, n/s), folded by the SLM's sampling 1/Δp (at 45 px/deg s ≈ 13 um < 2Δp: the first
/// order lies outside the diffraction cone and what is left shows at its alias 1/Δp − 1/s),
/// within 1/L + 2 % of 1/s: the measured square L = 0.96 mm holds the lattices of two hogels
/// (offset from each other by w_h mod s), which a window of that size locates to its
/// resolution 1/L. Below 30 px/deg the coarsest visible period
/// (modulation ≥ 3 %) seen from the camera (the coarsest any eye at d_e ≥ d_cz sees) is
/// beyond the 20/20 eye's 2 arcmin (1 arcmin per bar); from 30 px/deg up it is within it
/// (2 % for the acuity limit's own sharpness; at 45 px/deg the alias lies at 2.00 arcmin).
#[test]
fn fig15_the_sampling_grid_is_seen_at_6_ppd_and_fades_above_30() {
    let cfg = fig15_small();
    let rows = cfg.run(&mut |_| {}).unwrap();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        eprintln!("{r:?}");
    }
    assert!(rows[0].grid_modulation > 0.3, "{:?}", rows[0]);
    for pair in rows.windows(2) {
        assert!(pair[1].contrast < pair[0].contrast, "{pair:?}");
    }
    for r in &rows {
        let length_mm = r.measured_side_mm;
        let tolerance = 1.0 / length_mm + 0.02 * 1e3 / r.predicted_period_um;
        assert!(r.peak_offset_from_grid_per_mm <= tolerance, "{r:?}");
        assert!(r.peak_modulation >= r.grid_modulation * 0.8, "{r:?}");
    }
    assert!(
        rows.iter()
            .all(|r| r.within_slm_band == (r.sampling_ppd < 45.0))
    );
    for r in &rows {
        let coarsest = r.coarsest_visible_from_camera_arcmin;
        if r.sampling_ppd < 30.0 {
            assert!(coarsest.is_some_and(|a| a > 2.0), "{r:?}");
        } else {
            assert!(coarsest.is_none_or(|a| a <= 2.0 * 1.02), "{r:?}");
        }
    }
}

#[test]
fn fig15_refuses_a_plane_outside_the_depth_range_naming_the_field() {
    let e = Fig15Config {
        plane_depth_m: 0.5,
        ..Fig15Config::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("plane_depth_m"), "{e}");
}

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
