//! The studies (`holodesign::studies`) on tiny sizes: Fig. 14's spots against eqs. 25/26,
//! Fig. 18's PSNR rising with the phase bits, Fig. 10's encodings against the complex field.

use holodesign::studies::{Fig10Config, Fig14Config, Fig18Config, SceneConfig, Study};

/// A 64×64, 8 um SLM (DoF 7.7 mm) with 4×4 points at 3 and 5 mm.
fn tiny_scene() -> SceneConfig {
    SceneConfig {
        pixels: 64,
        pitch_m: 8e-6,
        points_per_side: 4,
        depths_m: vec![3e-3, 5e-3],
        pupil_diameter_m: 4e-3,
        seed: 7,
    }
}

/// Sec. 7.5, eq. 25: cropped ÷32 (60×34 at 8 um, 120×68 at 4 um), points at the paper's 1 m
/// and 2 m lie beyond both DoFs; the main lobe is z0·λ/w_s for both SLMs. 15 %: the tests in
/// tests/it/reconstruct.rs measure within 10 % on crops twice as large.
#[test]
fn fig14_spots_beyond_the_dof_follow_eq25() {
    let rows = Fig14Config {
        crop: 32,
        depths_m: vec![1.0, 2.0],
        ..Fig14Config::default()
    }
    .run(&mut |_| {})
    .unwrap();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let rel = (r.measured_x_um - r.formula_um).abs() / r.formula_um;
        assert!(rel < 0.15, "{r:?}");
        assert!(r.depth_m > r.dof_m);
    }
}

#[test]
fn fig14_refuses_a_zero_crop_naming_the_field() {
    let e = Fig14Config {
        crop: 0,
        ..Fig14Config::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("crop"), "{e}");
}

/// Sec. 7.2, Fig. 18: more phase bits, closer to the unquantized phase-only hologram.
#[test]
fn fig18_psnr_rises_with_bits_and_8_bits_reach_40_db() {
    let rows = Fig18Config {
        scene: tiny_scene(),
    }
    .run(&mut |_| {})
    .unwrap();
    assert_eq!(rows.len(), 8);
    for pair in rows.windows(2) {
        assert!(
            pair[1].psnr_vs_phase_only_db > pair[0].psnr_vs_phase_only_db,
            "{pair:?}"
        );
    }
    assert!(rows[7].psnr_vs_phase_only_db >= 40.0, "{:?}", rows[7]);
    // Against the complex field, quantization cannot beat discarding the amplitude.
    assert!(rows.iter().all(|r| r.psnr_vs_complex_db.is_finite()));
}

/// Fig. 10: the complex field against itself is exact; phase-only is not; a low-resolution
/// amplitude helps.
#[test]
fn fig10_complex_is_exact_and_phase_only_is_worse() {
    let rows = Fig10Config {
        scene: tiny_scene(),
    }
    .run(&mut |_| {})
    .unwrap();
    let by = |block: u32| rows.iter().find(|r| r.amplitude_block_px == block).unwrap();
    assert_eq!(by(1).psnr_db, f64::INFINITY);
    assert!(by(0).psnr_db < by(1).psnr_db && by(0).ssim < 1.0);
    assert!(by(2).psnr_db > by(0).psnr_db, "{rows:?}");
}

#[test]
fn scene_refuses_a_pitch_below_half_the_wavelength_naming_the_field() {
    let e = Fig18Config {
        scene: SceneConfig {
            pitch_m: 0.2e-6,
            ..tiny_scene()
        },
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("pitch_m"), "{e}");
}
