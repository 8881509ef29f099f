//! The elemental images' angular sampling grid (sec. 7.6, Fig. 15;
//! `holodesign::studies::fig15`): sampled coarsely, each hogel lays a visible grid of spots
//! on a plane; from 30 px/deg up the grid fades below what the eye resolves.
//!
//! Cropped to 2×2 of the paper's 120-pixel hogels (1080p in 16×9 hogels: w_h = 0.96 mm,
//! d_cz = 14.4 mm, the hogel cone φ = 3.81° and so the elemental image sizes 23, 69, 115,
//! 172 px at 6, 18, 30, 45 px/deg are the paper's). Only the number of hogels is cut; the grid
//! each hogel lays on the plane, s = (z + d_cz)·w_h/(d_cz·P_w1), depends on the hogel alone,
//! so the pattern the eye sees in the interior is the full panel's. The eye sits at the crop's
//! eq. 3 eye relief (29 mm) rather than the panel's: the simulated pupil then sees the whole
//! crop, and the test judges the grid from the camera distance, the coarsest any eye at
//! d_e ≥ d_cz sees it.

use holodesign::studies::Study;
use holodesign::studies::fig15::Fig15Config;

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
