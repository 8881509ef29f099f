//! Sampling outside the diffraction cone (sec. 7.4, Fig. 17; `holodesign::studies::fig17`):
//! without the window and the angle test a point is summed into pixels outside its cone and
//! aliases into copies spaced z0·λ/Δp; with the paper's window and angle test no pixel sums it
//! there and no copy appears.

use holodesign::studies::Study;
use holodesign::studies::fig17::{Fig17Config, Fig17Row};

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
