//! The Fresnel approximation off axis (`holodesign::studies::fresnel`): the paraxial
//! distance's phase error k·ρ⁴/(8z³) crosses the tolerance at the closed form's angle and
//! grows beyond it; the exact distance (the paper's) stays at rounding up to the cone's edge.
//!
//! Cropped: an 8×8 tile instead of 16×16, two depths (1 and 10 mm) instead of three, 61
//! angles instead of 121. The phase error depends on the point's angle and depth, not on the
//! tile; a smaller tile only narrows the spread of angles it sums (which is what makes the
//! measured crossing differ from the closed form at all), and 61 angles still put a sample
//! every 0.25°.

use holodesign::studies::Study;
use holodesign::studies::Tile;
use holodesign::studies::fresnel::{self, FresnelConfig, FresnelRow};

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
