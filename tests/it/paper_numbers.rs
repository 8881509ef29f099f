//! The numbers the paper states (first table of shared/paper/NOTES.md), one named test per
//! claim. Each tolerance is the rounding of the paper's printed figure unless said otherwise.

use holodesign::display::metrics::Regime;
use holodesign::display::optics::ResolutionCase;
use holodesign::display::{Design, DesignSpec, Report, evaluate};

fn spec(pitch_um: f64, resolution: &str) -> DesignSpec {
    DesignSpec {
        pitch_um: Some(pitch_um),
        resolution: Some(resolution.into()),
        wavelength_nm: Some(vec![532.0]),
        ..DesignSpec::default()
    }
}

fn report(spec: DesignSpec) -> Report {
    evaluate(&Design::from_spec(&spec).expect("valid design"))
}

fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: got {actual}, paper {expected}, tolerance {tol}"
    );
}

/// Sec. 3.1: "A typical 8 um pitch SLM can maximally deflect 532 nm green light by 3.81°".
#[test]
fn sec3_1_max_deflection_8um_532nm() {
    let r = report(spec(8.0, "1920x1080"));
    assert_close(r.max_deflection_deg, 3.81, 0.005, "full deflection angle");
    // Eq. 4: the plane-wave FoV is the same angle.
    assert_close(r.fov_deg, 3.81, 0.005, "plane-wave FoV");
}

/// Sec. 3.1, eq. 3: "a 1080p SLM with 8 um pitch sets a minimum 265 mm eye relief". That is the
/// diagonal (17.62 mm); the width alone (15.36 mm) gives 231 mm (NOTES.md).
#[test]
fn eq3_min_eye_relief_diagonal_265mm_width_231mm() {
    let r = report(spec(8.0, "1920x1080"));
    assert_close(r.eye_relief_min_mm, 265.0, 0.5, "diagonal eye relief");
    assert_close(
        r.eye_relief_min_width_mm.unwrap(),
        231.0,
        0.5,
        "width eye relief",
    );
    assert_close(r.effective_slm.diagonal_mm, 17.62, 0.005, "diagonal");
}

/// Eq. 22: the depth of field of a 1920×1080, 8 um SLM at 532 nm is 231 mm (x0 = 0).
#[test]
fn eq22_depth_of_field_231mm() {
    let r = report(spec(8.0, "1920x1080"));
    assert_close(r.dof_mm.unwrap(), 231.0, 0.5, "DoF");
}

/// Sec. 7.5, Fig. 14 e, f, h: points at 50, 75 and 100 mm lie inside the DoF and the
/// triangular region of eq. 37, so they resolve to one pixel (eq. 26): Δx = Δp exactly.
#[test]
fn eq26_points_inside_dof_resolve_to_one_pixel() {
    for depth in [50.0, 75.0, 100.0] {
        let r = report(DesignSpec {
            point_depth_mm: Some(depth),
            ..spec(8.0, "1920x1080")
        });
        assert_eq!(
            r.point_resolution_case,
            Some(ResolutionCase::FrequencyLimited),
            "{depth} mm"
        );
        assert_close(
            r.point_resolution_um.unwrap(),
            8.0,
            1e-9,
            "resolution inside the DoF",
        );
    }
}

/// Sec. 7.5, eq. 25, Fig. 14 a, b, d: 34.6, 69.3 and 139 um at 1, 2 and 4 m; and a 3840×2160,
/// 4 um SLM at 2 m gives the same 69.3 um (Fig. 14 c).
#[test]
fn eq25_resolution_outside_dof() {
    for (depth_mm, expected_um, tol) in [
        (1000.0, 34.6, 0.05),
        (2000.0, 69.3, 0.05),
        (4000.0, 139.0, 0.5),
    ] {
        let r = report(DesignSpec {
            point_depth_mm: Some(depth_mm),
            ..spec(8.0, "1920x1080")
        });
        assert_eq!(
            r.point_resolution_case,
            Some(ResolutionCase::SpatiallyLimited)
        );
        assert_close(
            r.point_resolution_um.unwrap(),
            expected_um,
            tol,
            "resolution outside the DoF",
        );
    }
    let r = report(DesignSpec {
        point_depth_mm: Some(2000.0),
        ..spec(4.0, "3840x2160")
    });
    assert_close(
        r.point_resolution_um.unwrap(),
        69.3,
        0.05,
        "4 um SLM at 2 m",
    );
}

/// Eq. 10 and Fig. 11: with 1920/16 = 120-pixel hogels (0.96 mm) on an 8 um SLM at 532 nm,
/// d_min = 14.4 mm, and the spring of Fig. 11 spans 0.9·d_min ≈ 13 mm to 2.1·d_min ≈ 30 mm.
#[test]
fn eq10_clipping_depth_14_4mm() {
    let r = report(DesignSpec {
        hogels: Some("16x9".into()),
        ..spec(8.0, "1920x1080")
    });
    assert_eq!(r.hogel_px, [120, 120]);
    let d_min = r.camera_offset_z_mm;
    assert_close(d_min, 14.4, 0.05, "d_min");
    assert_close(0.9 * d_min, 13.0, 0.5, "0.9 d_min");
    assert_close(2.1 * d_min, 30.0, 0.5, "2.1 d_min");
}

/// Sec. 7.6: "Choosing w_h ≈ 1 mm ... gives a 16 × 9 hogel partitioning": the default hogel grid
/// of a 1920×1080 8 um SLM, and of the prototype's 3840×2160 3.74 um computation grid.
#[test]
fn sec7_6_default_hogels_near_1mm_give_16x9() {
    assert_eq!(report(spec(8.0, "1920x1080")).hogels_x, 16);
    let r = report(spec(3.74, "3840x2160"));
    assert_eq!((r.hogels_x, r.hogels_y), (16, 9));
}

/// Sec. 7.7: three GAEAs side by side (3×4094 px, 3.74 um) with a 5 mm eye box at 532 nm give a
/// 35 mm eye relief and, by NOTES.md's check, a 66.5° FoV (the paper prints 66.7°; the 0.25°
/// gap is inside what its rounded inputs allow, so that figure is checked to 0.3°). The f-number
/// is 0.76, below the f/# ≥ 1 lens limit: unmet, which is why the paper needs an HOE here.
#[test]
fn sec7_7_three_tiled_gaeas() {
    let tiled = DesignSpec {
        tiles: Some("3x1".into()),
        illumination: Some("spherical".into()),
        eye_box_mm: Some(5.0),
        ..spec(3.74, "4094x2464")
    };
    let r = report(tiled.clone());
    assert_close(r.eye_relief_mm.unwrap(), 35.0, 0.1, "eye relief");
    assert_close(r.fov_deg, 66.5, 0.1, "FoV (NOTES.md)");
    assert_close(r.fov_deg, 66.7, 0.3, "FoV (paper)");
    assert_close(r.f_number.unwrap(), 0.76, 0.005, "f-number");
    assert_close(
        r.eye_box_mm.unwrap(),
        5.0,
        1e-9,
        "eye box at the shortest focal length",
    );
    let f_unmet: Vec<_> = r
        .unmet
        .iter()
        .filter(|u| u.requirement == "f_number")
        .collect();
    assert_eq!(
        f_unmet.len(),
        1,
        "f/# below 1 must be reported: {:?}",
        r.unmet
    );
    assert_eq!(r.unmet.len(), 1);
    assert_eq!(
        r.regime,
        Some(Regime::Lens),
        "45.9 mm exceeds the f/1 pitch-bound width"
    );

    let hoe = report(DesignSpec {
        f_number_min: Some(0.75),
        ..tiled
    });
    assert!(hoe.unmet.is_empty(), "{:?}", hoe.unmet);
    assert_eq!(hoe.regime, Some(Regime::Pitch));
    assert_close(
        hoe.eye_relief_min_mm,
        hoe.eye_relief_mm.unwrap(),
        1e-9,
        "pitch-bound eye relief",
    );
}

/// Fig. 9 states 128×128 (plane) and 160×160 (spherical) elemental images for about 30 px per
/// degree on a 1920×1080 SLM with 16×9 hogels. Eqs. 29–30 give fewer: plane, the hogel cone is
/// the diffraction cone 2·asin(λ/2Δp) = 3.81°, so 30 px/deg needs 115 px (128 is the next power
/// of two); spherical with a 10 mm eye box at 532 nm (d_F = 150.3 mm), the cone is
/// 2·atan((w_e + w_h)/2d_F) = 4.18°, so 126 px; the paper's 160 is 27 % more, with no stated
/// reason. The test pins the equations' values, computed here from their closed forms.
#[test]
fn fig9_elemental_resolution_versus_paper() {
    let half = (0.532f64 / 16.0).asin();
    let plane = report(DesignSpec {
        hogels: Some("16x9".into()),
        ..spec(8.0, "1920x1080")
    });
    let expected_plane = ((2.0 * half).to_degrees() * 30.0).ceil() as u32;
    assert_eq!(plane.elemental_px, expected_plane);
    assert_eq!(plane.elemental_px, 115);
    assert!(plane.elemental_px <= 128);

    let sph = report(DesignSpec {
        hogels: Some("16x9".into()),
        illumination: Some("spherical".into()),
        ..spec(8.0, "1920x1080")
    });
    let d_f = 10.0 / (2.0 * half.tan());
    assert_close(
        sph.focal_length_mm.unwrap(),
        d_f,
        1e-9,
        "shortest focal length for 10 mm",
    );
    let cone = 2.0 * ((10.0 + 0.96) / (2.0 * d_f)).atan();
    assert_eq!(sph.elemental_px, (cone.to_degrees() * 30.0).ceil() as u32);
    assert_eq!(sph.elemental_px, 126);
    assert!(sph.elemental_px < 160);
}

/// Sec. 6.2's prototype seen as a virtual SLM must agree with a ray trace through the eyepiece:
/// plane light through a 75 mm lens focuses at its back focal point, where the eye sits; the
/// SLM edge (7.18 mm off axis) is seen at atan(7.18 / 75), and the eye box there is the Fourier
/// plane's extent 2·tan(asin(λ/2Δp))·f with the physical 3.74 um pitch. The chief rays agree
/// exactly. The cones agree to third order only: an ideal thin lens maps tan θ linearly (the
/// virtual pixel's cone has tan θ/m), while the virtual SLM of pitch m·Δp has sin θ/m; with
/// s = λ/2Δp the relative difference is s²/2·(1 − 1/m²) + O(s⁴), so the tolerance is s²/2.
/// At 442 nm both give 8.87 mm: the blue channel misses the 10 mm eye box, and the report
/// says so.
#[test]
fn prototype_virtual_slm_matches_eyepiece_ray_trace() {
    let r = report(DesignSpec::prototype());
    let f = 75.0;
    let half_width: f64 = 3840.0 * 3.74e-3 / 2.0;
    assert_close(
        r.fov_deg,
        2.0 * (half_width / f).atan().to_degrees(),
        1e-9,
        "FoV through the eyepiece",
    );
    assert_close(
        r.effective_slm.eyepiece_eye_relief_mm.unwrap(),
        f,
        1e-9,
        "eye at the back focal point",
    );
    for m in &r.per_wavelength {
        let s = m.wavelength_nm * 1e-3 / (2.0 * 3.74);
        let expected = 2.0 * s.asin().tan() * f;
        let third_order = s * s / 2.0 * (1.0 - 1.0 / 9.0);
        let relative = (m.eye_box_mm.unwrap() - expected) / expected;
        assert!(
            relative < 0.0 && -relative <= s * s / 2.0,
            "eye box {relative} vs {third_order}"
        );
        assert_close(
            -relative,
            third_order,
            0.05 * third_order,
            "third-order term",
        );
    }
    let blue: Vec<_> = r
        .unmet
        .iter()
        .filter(|u| u.requirement == "eye_box")
        .collect();
    assert_eq!(blue.len(), 1, "{:?}", r.unmet);
    assert_eq!(blue[0].wavelength_nm, Some(442.0));
    assert_close(blue[0].actual.unwrap(), 8.87, 0.005, "442 nm eye box");
    assert_eq!(r.binding.eye_box_nm, Some(442.0));
}

/// Appendix C, eq. 40: under a converging wave, a point seen z̄ behind the SLM is the virtual
/// image of a plane-wave point at z0 = z̄·d_F/(d_F + z̄); inside the plane-wave DoF it resolves
/// to Δp there, so from the focus (d_F + z̄ from the image) it subtends Δp/d_F whatever its
/// depth: the maximum angular resolution. An 8 um 1080p SLM focused at 150 mm has
/// z_min = 231 mm > d_F, so every depth qualifies (unlimited DoF, eq. 27).
#[test]
fn appendix_c_angular_resolution_is_the_same_at_every_depth() {
    let r = report(DesignSpec {
        illumination: Some("spherical".into()),
        focal_length_mm: Some(150.0),
        ..spec(8.0, "1920x1080")
    });
    assert!(r.dof_unlimited, "z_min 231 mm exceeds d_F 150 mm");
    let expected_arcmin = (8e-3f64 / 150.0).to_degrees() * 60.0;
    assert_close(
        r.angular_resolution_arcmin.unwrap(),
        expected_arcmin,
        1e-12,
        "Δp/d_F",
    );
    for depth_mm in [10.0, 100.0, 1000.0, 10000.0] {
        let p = report(DesignSpec {
            illumination: Some("spherical".into()),
            focal_length_mm: Some(150.0),
            point_depth_mm: Some(depth_mm),
            ..spec(8.0, "1920x1080")
        });
        let z0 = depth_mm * 150.0 / (150.0 + depth_mm);
        assert_close(p.point_plane_equivalent_depth_mm.unwrap(), z0, 1e-9, "z0");
        assert_eq!(
            p.point_resolution_case,
            Some(ResolutionCase::FrequencyLimited)
        );
        let subtended_arcmin =
            (p.point_resolution_um.unwrap() * 1e-3 / (150.0 + depth_mm)).to_degrees() * 60.0;
        assert_close(
            subtended_arcmin,
            expected_arcmin,
            1e-9,
            "angle from the focus",
        );
    }
}
