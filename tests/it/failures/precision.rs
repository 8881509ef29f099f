//! f32 phase (`holodesign::studies::precision`): the naive f32 phase 2π·r/λ loses the field
//! beyond the closed form's distance; the slow kernel's f32 (the phase from r − r_c) stays
//! careful at every distance, and the fast kernel's on the axis.
//!
//! Cropped: an 8×8 tile, two distances per decade instead of four (1 mm to 10 m, both ends
//! kept). The rounding of an f32 phase depends on the phase's size (r/λ, or what a careful
//! path keeps of it), not on how many pixels share it; 64 pixels still sample the rounding of
//! each distance.

use holodesign::studies::Study;
use holodesign::studies::precision::{self, Path, PrecisionConfig, PrecisionRow};
use holodesign::studies::{Tile, log_space};

fn small_precision() -> PrecisionConfig {
    PrecisionConfig {
        tile: Tile {
            side_px: 8,
            ..PrecisionConfig::default().tile
        },
        distances_m: log_space(1e-3, 10.0, 9),
        ..PrecisionConfig::default()
    }
}

fn of(rows: &[PrecisionRow], path: Path) -> impl Iterator<Item = &PrecisionRow> {
    rows.iter().filter(move |r| r.path == path.name())
}

/// The naive f32 path's phase error grows as u·r/λ: between 0.2 and 5.5 times it (the first
/// order bound of its chain of roundings, see `studies::precision`) wherever 5.5·u·T stays
/// below 0.3 turn (no wrap); so it exceeds the 10⁻² field tolerance at every distance from the
/// closed form's r* = τλ/(2πu) = 14 mm on, where one rounding alone reaches it, and at none
/// below r*/5.5, where the bound keeps it under. Its measured crossing lies between the two.
#[test]
fn naive_f32_fails_beyond_the_closed_form_distance() {
    let cfg = small_precision();
    let rows = cfg.run(&mut |_| {}).unwrap();
    let r_star = precision::naive_crossing_m(cfg.fail_tolerance);
    assert!((r_star - 14.2e-3).abs() < 0.1e-3, "{r_star}");
    let (mut beyond, mut below) = (0, 0);
    for r in of(&rows, Path::Naive) {
        if 5.5 * r.closed_form_phase_turns < 0.3 {
            let ratio = r.max_phase_error_turns / r.closed_form_phase_turns;
            assert!((0.2..5.5).contains(&ratio), "{r:?}");
        }
        if r.distance_m >= r_star {
            assert!(r.max_field_error > cfg.fail_tolerance, "{r:?}");
            beyond += 1;
        }
        if r.distance_m <= r_star / 5.5 {
            assert!(r.max_field_error < cfg.fail_tolerance, "{r:?}");
            below += 1;
        }
        let crossing = r.fail_crossing_m.expect("the naive path crosses");
        assert!((r_star / 5.5..=r_star).contains(&crossing), "{r:?}");
    }
    assert!(beyond >= 10 && below >= 2, "{beyond} {below}");
}

/// The slow kernel's f32 (the phase from r − r_c) stays below 10⁻⁴ at every distance and
/// both angles: its error is the f32 sine and amplitude's, independent of r.
#[test]
fn the_slow_kernels_f32_stays_careful_at_all_distances() {
    let cfg = small_precision();
    let rows = cfg.run(&mut |_| {}).unwrap();
    for r in of(&rows, Path::SlowF32) {
        assert!(r.max_field_error < cfg.careful_tolerance, "{r:?}");
        assert!(r.careful_crossing_m.is_none(), "{r:?}");
    }
}

/// The fast kernel's f32 keeps Δz/λ out of f32 but not ρ²/(2λΔz): on the axis it stays below
/// 10⁻⁴ at every distance; off the axis its error follows 2π·u·T with T = ρ²/(2λΔz) (within
/// a factor 1/3 to 6 where T > 100 turns, so that the phase's rounding, not the sine's
/// 10⁻⁶, dominates): at 0.9 of the cone T grows as r·tan²θ/(2λ) and the error with it.
#[test]
fn the_fast_kernels_f32_is_careful_on_the_axis_and_follows_its_closed_form_off_it() {
    let cfg = small_precision();
    let rows = cfg.run(&mut |_| {}).unwrap();
    let mut checked = 0;
    for r in of(&rows, Path::FastF32) {
        if r.cone_fraction == 0.0 {
            assert!(r.max_field_error < cfg.careful_tolerance, "{r:?}");
        } else if r.f32_turns > 100.0 {
            let ratio = r.max_field_error / r.closed_form_field_error;
            assert!((1.0 / 3.0..6.0).contains(&ratio), "{r:?}");
            checked += 1;
        }
    }
    assert!(checked >= 4, "{checked}");
}

#[test]
fn precision_refuses_a_fraction_outside_the_cone_naming_the_field() {
    let e = PrecisionConfig {
        cone_fractions: vec![1.5],
        ..PrecisionConfig::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("cone_fractions"), "{e}");
}
