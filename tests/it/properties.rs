//! Property tests of the identities that define the analytic model, each against an
//! independent derivation: brute-force geometry of every pixel's cone, the closed forms the
//! general formulas reduce to, and world-space hogel corners through eq. 14.

use crate::util::rel;
use holodesign::display::layout::{HogelLayout, LayoutInputs};
use holodesign::display::optics::{self, ResolutionCase, ZoneSide};
use holodesign::display::{Design, DesignSpec, Grid, evaluate};
use nalgebra::{Point3, Vector4};
use proptest::prelude::*;

const UM: f64 = 1e-6;
const MM: f64 = 1e-3;
const NM: f64 = 1e-9;

/// The lateral footprint, at distance `z` toward the eye, of the cone of the pixel at `x` lit
/// by a wave converging at `d_f`: [lo, hi]. Its central ray points at the focus; in sine space
/// it spans ± λ/2Δp (eq. 2). `None` if part of it is evanescent.
fn footprint(x: f64, z: f64, d_f: f64, s: f64) -> Option<(f64, f64)> {
    let sin_in = (x / d_f.hypot(x)).clamp(-1.0, 1.0);
    let (a, b) = (sin_in - s, sin_in + s);
    if a <= -1.0 || b >= 1.0 {
        return None;
    }
    let lateral = |sin_t: f64| x - z * sin_t.asin().tan();
    Some((lateral(b), lateral(a)))
}

/// Whether a point on the axis at distance z sees every sampled pixel of the SLM.
fn sees_whole_slm(z: f64, width: f64, d_f: f64, s: f64) -> bool {
    (0..=400).all(|k| {
        let x = -width / 2.0 + width * k as f64 / 400.0;
        footprint(x, z, d_f, s).is_some_and(|(lo, hi)| lo <= 0.0 && 0.0 <= hi)
    })
}

/// Bisection for the boundary of `inside` between `a` (inside) and `b` (outside).
fn boundary(mut a: f64, mut b: f64, inside: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if inside(m) { a = m } else { b = m }
    }
    0.5 * (a + b)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Eq. 31 (re-derived) meets eqs. 38 and 39: at w_s = w̄_s with d_F = f/#·w_s the lens- and
    /// pitch-bound eye reliefs are equal, for any f/# ≥ 1.
    #[test]
    fn eq31_width_equates_eqs_38_and_39(
        pitch_um in 1.0f64..12.0, wavelength_nm in 400.0f64..700.0,
        eye_box_mm in 2.0f64..20.0, f_number in 1.0f64..6.0,
    ) {
        let (p, l, w_e) = (pitch_um * UM, wavelength_nm * NM, eye_box_mm * MM);
        let w_bar = optics::pitch_bound_width(w_e, f_number, l, p).expect("bounded for f/# >= 1");
        let lens = optics::lens_bound_eye_relief(w_bar, w_e, f_number * w_bar, l, p).unwrap();
        let pitch = optics::cone_crossing_distance(w_e, l, p);
        prop_assert!(rel(lens, pitch) < 1e-9, "lens {lens} pitch {pitch}");
    }

    /// Appendix B: below w̄_s the Fig. 16 model is pitch-bound (the eye relief is d_e^pitch),
    /// above it lens-bound (longer), and the two branches meet at w̄_s.
    #[test]
    fn fig16_branches_meet_at_pitch_bound_width(
        pitch_um in 1.0f64..12.0, wavelength_nm in 400.0f64..700.0,
        eye_box_mm in 2.0f64..20.0, f_number in 1.0f64..4.0, below in 0.05f64..0.999,
    ) {
        let (p, l, w_e) = (pitch_um * UM, wavelength_nm * NM, eye_box_mm * MM);
        let w_bar = optics::pitch_bound_width(w_e, f_number, l, p).unwrap();
        let pitch = optics::cone_crossing_distance(w_e, l, p);
        let under = optics::min_eye_relief_spherical(below * w_bar, w_e, f_number, l, p);
        prop_assert!(rel(under.eye_relief, pitch) < 1e-12);
        let over = optics::min_eye_relief_spherical(w_bar / below, w_e, f_number, l, p);
        prop_assert!(over.eye_relief > pitch * (1.0 + 1e-12));
        let at = optics::min_eye_relief_spherical(w_bar * (1.0 + 1e-9), w_e, f_number, l, p);
        prop_assert!(rel(at.eye_relief, pitch) < 1e-6, "not continuous at w̄: {}", at.eye_relief);
    }

    /// Eq. 9's eye box is the width of the viewing zone at the focus, to third order in the
    /// deflection angle. Intersecting the footprints at z = d_F of every pixel's cone (brute
    /// force) gives the exact width. With f(u) = tan(asin u), s = λ/2Δp and a = sin θ_in of a
    /// pixel, the footprint's inner half-width is d_F·(f(a) − f(a − s)); f is convex, so its
    /// minimum is at a = s/2 when the edge pixel reaches that incidence, giving 4·d_F·f(s/2),
    /// and otherwise at the edge, d_F·(f(a_e) + f(s − a_e)) per side. Eq. 9, 2·d_F·f(s), is the
    /// central pixel's footprint: larger by 3s²/8 + O(s⁴), relative.
    #[test]
    fn eq9_eye_box_is_viewing_zone_width_at_focus(
        pitch_um in 2.0f64..12.0, wavelength_nm in 400.0f64..700.0,
        width_mm in 2.0f64..60.0, f_over_w in 0.8f64..20.0,
    ) {
        let (p, l, w) = (pitch_um * UM, wavelength_nm * NM, width_mm * MM);
        let d_f = f_over_w * w;
        let s = optics::sin_max_deflection(l, p);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for k in 0..=4000 {
            let x = -w / 2.0 + w * k as f64 / 4000.0;
            let (a, b) = footprint(x, d_f, d_f, s).expect("no evanescent cone in this range");
            lo = lo.max(a);
            hi = hi.min(b);
        }
        let f = |u: f64| u.asin().tan();
        let a_edge = (w / 2.0) / (w / 2.0).hypot(d_f);
        let exact = if a_edge >= s / 2.0 { 4.0 * d_f * f(s / 2.0) } else { 2.0 * d_f * (f(a_edge) + f(s - a_edge)) };
        // The sampled pixels may miss the exact minimiser by half a step: second order in it.
        prop_assert!(rel(hi - lo, exact) < 1e-6, "brute force {} closed form {exact}", hi - lo);
        let eye_box = optics::spherical_eye_box(d_f, l, p);
        let excess = (eye_box - exact) / exact;
        prop_assert!(excess >= -1e-12 && excess <= 3.0 * s * s / 8.0 * (1.0 + s), "excess {excess} for s = {s}");
    }

    /// Eq. 8's near and far sides are where an on-axis eye stops seeing the whole SLM, found by
    /// bisection over every pixel's cone. Eq. 8 assumes the edge pixels bind; for f/# ≥ 1 (the
    /// lens limit) they do, to the bisection's precision.
    #[test]
    fn eq8_viewing_zone_matches_brute_force(
        pitch_um in 2.0f64..12.0, wavelength_nm in 400.0f64..700.0,
        width_mm in 2.0f64..60.0, f_over_w in 1.0f64..6.0,
    ) {
        let (p, l, w) = (pitch_um * UM, wavelength_nm * NM, width_mm * MM);
        let d_f = f_over_w * w;
        let s = optics::sin_max_deflection(l, p);
        let zone = optics::viewing_zone(w, d_f, l, p);
        prop_assert!(sees_whole_slm(d_f, w, d_f, s), "the focus lies in the viewing zone");
        let near = boundary(d_f, 1e-9, |z| sees_whole_slm(z, w, d_f, s));
        match zone.near {
            ZoneSide::At(d) => prop_assert!(rel(near, d) < 1e-6, "near {near} vs eq. 8 {d}"),
            other => prop_assert!(false, "unexpected near side {other:?}"),
        }
        match zone.far {
            ZoneSide::At(d) => {
                let far = boundary(d_f, 1e3 * d, |z| sees_whole_slm(z, w, d_f, s));
                prop_assert!(rel(far, d) < 1e-6, "far {far} vs eq. 8 {d}");
            }
            ZoneSide::Unbounded => prop_assert!(sees_whole_slm(1e6, w, d_f, s)),
            ZoneSide::Undefined { .. } => prop_assert!(false, "far side cannot be undefined"),
        }
    }

    /// Eq. 36 meets eq. 26 at the eq. 37 boundary and eq. 25 at the eq. 22 boundary, from both
    /// sides, and never exceeds the spatially-limited value.
    #[test]
    fn eq36_is_continuous_with_eqs_25_and_26(
        pitch_um in 1.0f64..12.0, wavelength_nm in 400.0f64..700.0,
        width_mm in 2.0f64..60.0, offset in 0.0f64..0.45, side in prop::sample::select(vec![-1.0, 1.0]),
    ) {
        let (p, l, w) = (pitch_um * UM, wavelength_nm * NM, width_mm * MM);
        let x0 = side * offset * w;
        let z_inner = (w - 2.0 * x0.abs()) * p / l; // eq. 37
        let z_outer = optics::depth_of_field(w, x0, l, p); // eq. 22
        let res = |z: f64| optics::point_resolution(x0, z, w, l, p).unwrap();
        for z in [z_inner * (1.0 - 1e-9), z_inner * (1.0 + 1e-9)] {
            prop_assert!(rel(res(z).delta_x, p) < 1e-6);
        }
        prop_assert_eq!(res(z_inner * 0.99).case, ResolutionCase::FrequencyLimited);
        prop_assert_eq!(res(z_outer * 1.01).case, ResolutionCase::SpatiallyLimited);
        for z in [z_outer * (1.0 - 1e-9), z_outer * (1.0 + 1e-9)] {
            prop_assert!(rel(res(z).delta_x, optics::spatially_limited_resolution(z, w, l)) < 1e-6);
        }
        // Cropping narrows the active width below both w_s and z0·λ/Δp: worse than either limit.
        let z_mid = 0.5 * (z_inner + z_outer);
        prop_assert!(res(z_mid).delta_x >= optics::spatially_limited_resolution(z_mid, w, l) * (1.0 - 1e-12));
        prop_assert!(res(z_mid).delta_x >= p * (1.0 - 1e-12));
    }

    /// Eq. 14: every hogel's projection maps the rays through its corners to the NDC corners,
    /// the near plane to z = −1 and the far plane to z = +1. Corners come from world space
    /// (hogel centre ± half size on the SLM) seen from the camera position.
    #[test]
    fn eq14_maps_hogel_corners_to_ndc_corners(
        pitch_um in 2.0f64..12.0, wavelength_nm in 400.0f64..700.0,
        hx in 1u32..8, hy in 1u32..6, px in 20u32..200, py in 20u32..200,
        spherical in any::<bool>(), f_over_w in 1.0f64..10.0,
        near_mm in 1.0f64..200.0, span in 1.1f64..50.0,
    ) {
        let pixels = Grid { x: hx * px, y: hy * py };
        let p = pitch_um * UM;
        let inputs = LayoutInputs {
            pitch_m: p,
            pixels,
            hogels: Grid { x: hx, y: hy },
            wavelength_m: wavelength_nm * NM,
            focal_length_m: spherical.then_some(f_over_w * pixels.x as f64 * p),
            depth_near_m: near_mm * MM,
            depth_far_m: near_mm * span * MM,
            angular_sampling_per_rad: 30.0f64.to_degrees(),
        };
        let layout = HogelLayout::new(inputs);
        let (w, h) = (px as f64 * p, py as f64 * p);
        for hogel in layout.hogels() {
            let (i, j) = (hogel.index.0 as f64, hogel.index.1 as f64);
            let cx = -(pixels.x as f64 * p) / 2.0 + (i + 0.5) * w;
            let cy = (pixels.y as f64 * p) / 2.0 - (j + 0.5) * h;
            prop_assert!((hogel.center - Point3::new(cx, cy, 0.0)).norm() < 1e-12);
            for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let corner = Point3::new(cx + sx * w / 2.0, cy + sy * h / 2.0, 0.0);
                let ray = corner - hogel.camera;
                for (depth, ndc_z) in [(inputs.depth_near_m, -1.0), (inputs.depth_far_m, 1.0)] {
                    let d = depth + layout.camera_distance_m;
                    let q = hogel.camera + ray * (d / -ray.z);
                    let clip = hogel.projection * hogel.view() * Vector4::new(q.x, q.y, q.z, 1.0);
                    let ndc = clip.xyz() / clip.w;
                    prop_assert!((ndc.x - sx).abs() < 1e-9 && (ndc.y - sy).abs() < 1e-9, "{ndc:?}");
                    prop_assert!((ndc.z - ndc_z).abs() < 1e-9, "{ndc:?}");
                }
            }
        }
    }

    /// The general window fraction reduces to eq. 11 as printed (plane wave, d2 from the SLM)
    /// and to eq. 15 as printed (spherical, D2 from the camera) on square hogels; and the
    /// error-free fraction of eq. 16 is the ratio of the windows at the near and far planes,
    /// d1(d2 + d_cz) / (d2(d1 + d_cz)) (NOTES.md).
    #[test]
    fn windows_match_eqs_11_15_16(
        pitch_um in 2.0f64..12.0, wavelength_nm in 400.0f64..700.0,
        hogel_px in 10u32..400, f_over_w in 1.0f64..10.0, near_mm in 1.0f64..200.0, span in 1.1f64..50.0,
    ) {
        let (p, l) = (pitch_um * UM, wavelength_nm * NM);
        let w_h = hogel_px as f64 * p;
        let (d1, d2) = (near_mm * MM, near_mm * span * MM);
        let d_min = optics::cone_crossing_distance(w_h, l, p);
        prop_assert!(rel(optics::window_fraction(d2, d_min, w_h, l, p), optics::eq11_window_ratio(d2, d_min)) < 1e-12);
        let d_f = f_over_w * 16.0 * w_h;
        let d_cz = optics::spherical_camera_distance(d_f, optics::spherical_eye_box(d_f, l, p), w_h);
        let general = optics::window_fraction(d2, d_cz, w_h, l, p);
        prop_assert!(rel(general, optics::eq15_window_ratio(d2 + d_cz, d_cz, d_f)) < 1e-12);
        for cam in [d_min, d_cz] {
            let ratio = optics::window_fraction(d1, cam, w_h, l, p) / optics::window_fraction(d2, cam, w_h, l, p);
            let notes = d1 * (d2 + cam) / (d2 * (d1 + cam));
            prop_assert!(rel(optics::error_free_fraction(d1, d2, cam), ratio) < 1e-12);
            prop_assert!(rel(notes, ratio) < 1e-12);
        }
    }

    /// Eq. 12's camera sits where the rays joining each eye box edge to the opposite hogel
    /// edge cross, and eq. 13 puts it on the line from the eye box centre to the hogel centre:
    /// intersect those two lines directly.
    #[test]
    fn eqs12_13_camera_is_the_crossing_of_the_marginal_rays(
        f_mm in 20.0f64..500.0, eye_box_mm in 1.0f64..20.0, hogel_mm in 0.1f64..5.0, m in -8.0f64..8.0,
    ) {
        let (d_f, w_e, w_h) = (f_mm * MM, eye_box_mm * MM, hogel_mm * MM);
        let c = m * w_h;
        // Line A from eye box top (w_e/2, d_F) to hogel bottom (c − w_h/2, 0); line B from eye
        // box bottom (−w_e/2, d_F) to hogel top (c + w_h/2, 0). x(z) = x0 + (x1 − x0)·(1 − z/d_F).
        // Solve x_A(z) = x_B(z): w_e·(z/d_F) ... written out as t = 1 − z/d_F.
        let (ax0, ax1, bx0, bx1) = (w_e / 2.0, c - w_h / 2.0, -w_e / 2.0, c + w_h / 2.0);
        let t = (bx0 - ax0) / ((ax1 - ax0) - (bx1 - bx0));
        let z = d_f * (1.0 - t);
        let x = ax0 + (ax1 - ax0) * t;
        let d_cz = optics::spherical_camera_distance(d_f, w_e, w_h);
        prop_assert!(rel(z, d_cz) < 1e-9, "crossing at {z}, eq. 12 {d_cz}");
        let camera_x = c - optics::camera_displacement(c, d_cz, d_f);
        prop_assert!((x - camera_x).abs() < 1e-12, "crossing x {x}, eq. 13 {camera_x}");
    }

    /// Every design the validator accepts evaluates to finite numbers only: no NaN, no
    /// infinity, anywhere in the JSON.
    #[test]
    fn accepted_designs_give_finite_metrics(
        pitch_um in 0.3f64..20.0, cols in 1u32..5000, rows in 1u32..3000,
        wavelength_nm in 400.0f64..700.0, spherical in any::<bool>(),
        focal_mm in prop::option::of(0.5f64..5000.0), eye_box_mm in 0.1f64..30.0,
        point in prop::option::of((1.0f64..5000.0, -50.0f64..50.0)),
    ) {
        let spec = DesignSpec {
            pitch_um: Some(pitch_um),
            resolution: Some(format!("{cols}x{rows}")),
            wavelength_nm: Some(vec![wavelength_nm, 0.9 * wavelength_nm]),
            illumination: Some(if spherical { "spherical" } else { "plane" }.into()),
            focal_length_mm: if spherical { focal_mm } else { None },
            eye_box_mm: Some(eye_box_mm),
            hogels: Some("1x1".into()),
            point_depth_mm: point.map(|p| p.0),
            point_x_mm: point.map(|p| p.1),
            ..DesignSpec::default()
        };
        if let Ok(design) = Design::from_spec(&spec) {
            let value = serde_json::to_value(evaluate(&design)).unwrap();
            fn walk(v: &serde_json::Value) -> bool {
                match v {
                    serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
                    serde_json::Value::Array(a) => a.iter().all(walk),
                    serde_json::Value::Object(o) => o.values().all(walk),
                    _ => true,
                }
            }
            prop_assert!(walk(&value));
            let raw = format!("{:?}", evaluate(&design));
            prop_assert!(!raw.contains("NaN") && !raw.contains("inf"), "{raw}");
        }
    }
}
