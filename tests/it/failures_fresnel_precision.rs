//! The failure studies of issue 7 on small grids: the Fresnel distance against the exact one
//! over off-axis angle (`studies::fresnel`), and f32 against f64 over distance
//! (`studies::precision`).
//!
//! **What is cropped, and why the physics is kept.** Fresnel: an 8×8 tile instead of 16×16,
//! two depths (1 and 10 mm) instead of three, 61 angles instead of 121. The phase error
//! k·ρ⁴/(8z³) depends on the point's angle and depth, not on the tile; a smaller tile only
//! narrows the spread of angles it sums (which is what makes the measured crossing differ from
//! the closed form at all), and 61 angles still put a sample every 0.25°. Precision: an 8×8
//! tile, two distances per decade instead of four (1 mm to 10 m, both ends kept). The rounding
//! of an f32 phase depends on the phase's size (r/λ, or what a careful path keeps of it), not
//! on how many pixels share it; 64 pixels still sample the rounding of each distance.

use holodesign::studies::Study;
use holodesign::studies::fresnel::{self, FresnelConfig, FresnelRow};
use holodesign::studies::precision::{self, Path, PrecisionConfig, PrecisionRow};
use holodesign::studies::{Tile, log_space};

fn small_fresnel() -> FresnelConfig {
    FresnelConfig {
        tile: Tile {
            side_px: 8,
            ..FresnelConfig::default().tile
        },
        depths_m: vec![1e-3, 10e-3],
        angles: 61,
        ..FresnelConfig::default()
    }
}

/// The Fresnel kernel's measured crossing lies within 2 % of θ* = atan((8δ*/kz)^¼) at each
/// depth (the ρ⁶ term moves it by t²/8 ≈ 0.1 %, the tile's ±3.5 um spread of ρ about
/// z·tan θ by under 0.5 %, the log-linear interpolation between 0.25° samples by less), the
/// error is below the tolerance before it and above it over most of the cone after it; the
/// exact kernel stays at f64 rounding (below 10⁻⁹, 7 orders under the tolerance) at every
/// angle up to the cone's edge.
#[test]
fn fresnel_crosses_near_the_closed_form_angle_and_the_exact_kernel_never_does() {
    let cfg = small_fresnel();
    let rows = cfg.run(&mut |_| {}).unwrap();
    assert_eq!(rows.len(), 2 * 61);
    for &z in &cfg.depths_m {
        let of: Vec<&FresnelRow> = rows.iter().filter(|r| r.depth_m == z).collect();
        let theta_star = fresnel::closed_form_crossing_rad(z, cfg.tolerance).to_degrees();
        let measured = of[0]
            .fresnel_crossing_deg
            .expect("the Fresnel kernel crosses");
        assert!(
            (measured / theta_star - 1.0).abs() < 0.02,
            "z = {z}: measured {measured}°, closed form {theta_star}°"
        );
        assert!((of[0].closed_form_crossing_deg - theta_star).abs() < 1e-12);
        // The sweep reaches far past the crossing, to within a few tenths of a degree of the
        // 15.4° cone.
        let last = of.last().unwrap();
        assert!(last.angle_deg > 0.97 * last.cone_half_angle_deg, "{last:?}");
        for r in &of {
            if r.angle_deg < 0.9 * theta_star {
                assert!(r.fresnel_error < cfg.tolerance, "{r:?}");
            }
            if r.angle_deg > 1.1 * theta_star && r.angle_deg < 2.0 * theta_star {
                assert!(r.fresnel_error > cfg.tolerance, "{r:?}");
            }
            assert!(r.exact_error < 1e-9, "{r:?}");
            assert!(r.exact_crossing_deg.is_none(), "{r:?}");
        }
    }
}

/// Up to 1.5·θ*, where 2|sin(δ/2)| ≈ δ, the measured error follows the closed form's
/// tan⁴θ within 5 % (the tile's angle spread, at angles where the point is many tile widths
/// off axis), so the agreement of the crossing is not a coincidence of one angle.
#[test]
fn fresnel_error_follows_the_fourth_power_of_tan_theta() {
    let cfg = small_fresnel();
    let rows = cfg.run(&mut |_| {}).unwrap();
    let mut checked = 0;
    for r in &rows {
        let far_off_axis = r.offset_um > 10.0 * 8.0 * cfg.tile.pitch_m / 1e-6;
        // Below 1.5·θ*, δ ≤ 1.5⁴·δ* ≈ 0.16 rad: no wrap.
        if far_off_axis && r.angle_deg < 1.5 * r.closed_form_crossing_deg {
            let ratio = r.fresnel_error / r.closed_form_error;
            assert!((ratio - 1.0).abs() < 0.05, "{r:?}");
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked}");
}

#[test]
fn fresnel_refuses_a_tile_wider_than_the_cone_naming_the_field() {
    let e = FresnelConfig {
        depths_m: vec![10e-6],
        ..FresnelConfig::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("depths_m"), "{e}");
    let e = FresnelConfig {
        tile: Tile {
            pitch_m: 0.2e-6,
            side_px: 16,
        },
        ..FresnelConfig::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("pitch_m"), "{e}");
}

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
