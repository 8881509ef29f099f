//! Reconstructions against the paper's resolution analysis (secs. 7.4, 7.5, appendix A): a
//! point's spot inside the depth of field (eq. 26), outside it (eq. 25, Fig. 14 a–d), the
//! aliased copies of a point sampled outside the diffraction cone (sec. 7.4, Fig. 17), a point
//! under a converging wave, and the bookkeeping (identical inputs, errors, composites).
//!
//! **Sizes.** Every test runs in seconds in the dev profile (opt-level 1), so the paper's
//! 1920×1080, 8 um SLM is cropped proportionally, by 8 (240×135) or 16 (120×68; 67.5 rounded
//! up), and every distance along z is scaled by the same factor: 50, 75, 100 mm become 6.25,
//! 9.4, 12.5 mm (÷8) or 3.1, 4.7, 6.25 mm (÷16); 1 m and 2 m become 125 and 250 mm (÷8) or
//! 62.5 and 125 mm (÷16). The crop keeps the physics the paper's claims are about: the
//! depth of field z_min = w_s·Δp/λ (eq. 22) scales with w_s, so every point keeps its z0/z_min
//! and stays inside or outside the DoF as in the paper; the pitch, the wavelength and so the
//! diffraction angle are unchanged, so eq. 26's Δx = Δp is the same 8 um; and eq. 25's
//! Δx = z0·λ/w_s is unchanged because z0 and w_s shrink together (34.6 um at "1 m", 69.3 um
//! at "2 m", the paper's numbers). What shrinks is only the number of pixels across a
//! point's aperture (≥ 26 here), which sets how finely the aperture's edge is drawn.
//!
//! **The eye.** The pupil sits at the crop's eq. 3 eye relief (the width's, where the whole
//! SLM is just visible from the axis). Eqs. 25 and 26 describe the display, so where they are
//! tested the pupil is chosen to pass every ray of the point's aperture (its projection onto
//! the SLM contains the aperture with a margin of a few Fresnel zones); a 4 mm pupil at the
//! paper's 231 mm eye relief would instead limit the spot to the eye's own diffraction,
//! 1.22·λ(d_e + z0)/D, which one test checks on its own.
//!
//! **Spot widths** are eq. 25's Δx, the distance from the peak to the first null
//! ([`metrics::spot_size`]'s `peak_to_null_m`), measured on images oversampled enough that the
//! lobe spans at least 3 pixels.

use crate::util::rel;
use holodesign::cgh::{self, Emitter, Hologram, SlmGrid};
use holodesign::display::Grid;
use holodesign::lightfield::HogelRect;
use holodesign::metrics::{self, CompareOptions};
use holodesign::propagation::Propagator;
use holodesign::reconstruct::{
    self, Eye, PupilField, ReconstructError, Setup, View, ViewStack, rgb_composite, view_stack,
};
use nalgebra::Point3;

const LAMBDA: f64 = 532e-9;
const UM: f64 = 1e-6;
const MM: f64 = 1e-3;
/// The Airy pattern's first zero, 1.2197·λ/D: a circular aperture's Δx.
const AIRY: f64 = 1.219_67;

fn slm(x: u32, y: u32, pitch_m: f64, focal_length_m: Option<f64>) -> SlmGrid {
    SlmGrid {
        pitch_m,
        pixels: Grid { x, y },
        focal_length_m,
    }
}

/// A unit point at `q` by eq. 19 summed directly over the whole SLM.
fn point(slm: &SlmGrid, q: Point3<f64>, wavelength_m: f64, angle_test: bool) -> Hologram {
    cgh::direct(
        &[Emitter {
            position: q,
            amplitude: 1.0,
            phase: 0.0,
        }],
        slm,
        HogelRect {
            x0: 0,
            y0: 0,
            width: slm.pixels.x,
            height: slm.pixels.y,
        },
        wavelength_m,
        angle_test,
    )
}

/// Eq. 3 for the width: w_s / (2·tan(asin(λ/2Δp))).
fn width_eye_relief(slm: &SlmGrid) -> f64 {
    let w = slm.pixels.x as f64 * slm.pitch_m;
    w / (2.0 * (LAMBDA / (2.0 * slm.pitch_m)).asin().tan())
}

fn eye(pupil_diameter_m: f64, focus_depth_m: f64) -> Eye {
    Eye {
        pupil_diameter_m,
        pupil_centre_m: (0.0, 0.0),
        focus_depth_m,
    }
}

fn setup(slm: SlmGrid, eye_relief_m: Option<f64>, oversample: usize) -> Setup {
    Setup {
        slm,
        eye_relief_m,
        oversample,
    }
}

/// Peak-to-first-null along x and y (m).
fn spot(view: &View) -> (f64, f64) {
    let s = metrics::spot_size(&view.image, view.geometry.pitch_m).unwrap();
    (s.x.peak_to_null_m.unwrap(), s.y.peak_to_null_m.unwrap())
}

/// The world position of the brightest pixel.
fn peak_at(view: &View) -> (f64, f64) {
    let s = metrics::spot_size(&view.image, view.geometry.pitch_m).unwrap();
    (
        view.geometry.x_m(s.peak_x as f64),
        view.geometry.y_m(s.peak_y as f64),
    )
}

/// Sec. 7.5, eq. 26 and Fig. 14 e, f, h: points at 50, 75 and 100 mm from the 1920×1080, 8 um
/// SLM (÷16: 3.1, 4.7, 6.25 mm from 120×68) lie inside the DoF (231 mm; ÷16: 14.4 mm) and in
/// the triangle of eq. 37 (also along y: 6.25 mm < h_s·Δp/λ = 8.2 mm), so each is drawn by its
/// whole diffraction cone and reconstructs to the same spot of one pixel. The cone's footprint
/// on the SLM is a disc of diameter 2·z0·tan θ, not the paper's 1-D slit, so the spot is its
/// Airy pattern: first null at 1.22·λ·z0/(2·z0·tan θ) = 1.22·Δp·cos θ = 9.75 um (eq. 26's Δp
/// times the Airy factor), with the neighbouring pixels near its zeros.
#[test]
fn points_inside_the_depth_of_field_reconstruct_to_one_pixel_eq26() {
    let slm = slm(120, 68, 8.0 * UM, None);
    let d_e = width_eye_relief(&slm); // 14.4 mm
    // The cone reaches the pupil plane (d_e + z0)·λ/Δp ≤ 1.37 mm wide; a 2.5 mm pupil's
    // projection onto the SLM exceeds the cone's footprint by ≥ 0.12 mm (≥ 2.5 Fresnel zones
    // sqrt(λ·z0·d_e/(z0 + d_e))) on each side, so it passes the whole cone.
    let setup = setup(slm, Some(d_e), 4);
    let p = slm.pitch_m;
    let theta = (LAMBDA / (2.0 * p)).asin();
    let expected = AIRY * p * theta.cos();
    let mut widths = Vec::new();
    for z0 in [50.0 * MM / 16.0, 75.0 * MM / 16.0, 100.0 * MM / 16.0] {
        // At the centre of pixel (60, 34), so the image has a sample on the point.
        let q = Point3::new(0.5 * p, -0.5 * p, -z0);
        let h = point(&slm, q, LAMBDA, true);
        let view = reconstruct::reconstruct(&h, &setup, &eye(2.5 * MM, z0)).unwrap();
        let (dx, _) = spot(&view);
        println!(
            "z0 {:.3} mm: peak-to-null {:.3} um (Airy 1.22·Δp·cos θ = {:.3} um; Δp = 8 um), {} then {}",
            z0 / MM,
            dx / UM,
            expected / UM,
            view.to_pupil,
            view.to_focus
        );
        // 10 %: the null is located by a parabola through samples 2 um apart, which reads an
        // exact Airy pattern sampled that way 6.6 % wide (the ring rises more slowly than the
        // lobe falls); the disc is drawn with 26 to 52 pixels across (edge within 4 %).
        assert!(rel(dx, expected) < 0.10, "z0 {z0}: {dx} vs {expected}");
        let (x, y) = peak_at(&view);
        assert!(
            (x - q.x).abs() < 1e-9 && (y - q.y).abs() < 1e-9,
            "at ({x}, {y})"
        );
        // "One pixel" (NOTES.md): the neighbouring SLM-pixel positions, `oversample` samples
        // away, sit near the zeros. The Airy pattern with its null at 1.22·Δp holds 3.3 % of
        // its peak one pitch out, a value that moves fast with the null (7 % for a null 10 %
        // further out, 0 % for a slit's null at Δp): a check of the width free of the
        // estimator's bias.
        let s = metrics::spot_size(&view.image, view.geometry.pitch_m).unwrap();
        let peak = view.image.get(s.peak_x, s.peak_y);
        for (i, j) in [(4, 0), (-4, 0), (0, 4), (0, -4)] {
            let n = view.image.get(
                (s.peak_x as i64 + i) as usize,
                (s.peak_y as i64 + j) as usize,
            ) / peak;
            println!("  neighbour ({i}, {j}): {n:.4} of the peak (Airy: 0.0329)");
            assert!((0.025..0.045).contains(&n), "neighbour ({i}, {j}) at {n}");
        }
        widths.push(dx);
    }
    // The same spot at every depth inside the DoF: 3 % covers the disc's drawing above.
    let (lo, hi) = widths
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &w| (a.min(w), b.max(w)));
    assert!(hi / lo < 1.05, "{widths:?}");
}

/// Sec. 7.5, eq. 25 and Fig. 14 a, b: points 1 m and 2 m from the 1920×1080, 8 um SLM (÷8:
/// 125 and 250 mm from 240×135) lie beyond the DoF (231 mm; ÷8: 28.9 mm): every pixel
/// samples them, the aperture is the whole SLM, and the spot's main lobe is z0·λ/w_s along x
/// (34.6 and 69.3 um, the paper's numbers) and z0·λ/h_s along y.
#[test]
fn points_beyond_the_depth_of_field_spread_as_eq25() {
    let slm = slm(240, 135, 8.0 * UM, None);
    let d_e = width_eye_relief(&slm); // 28.9 mm
    // The 4 mm pupil's projection onto the SLM (≥ 3.25 mm) contains its 2.2 mm diagonal.
    let setup = setup(slm, Some(d_e), 2);
    let (w, h) = (240.0 * 8.0 * UM, 135.0 * 8.0 * UM);
    for (z0, paper_um) in [(125.0 * MM, 34.6), (250.0 * MM, 69.3)] {
        let q = Point3::new(0.0, 0.0, -z0);
        let view =
            reconstruct::reconstruct(&point(&slm, q, LAMBDA, true), &setup, &eye(4.0 * MM, z0))
                .unwrap();
        let (dx, dy) = spot(&view);
        let (ex, ey) = (z0 * LAMBDA / w, z0 * LAMBDA / h);
        println!(
            "z0 {:.0} mm: x {:.2} um (eq. 25: {:.2}, paper {paper_um}), y {:.2} um (z0·λ/h_s: {:.2}); pitch {:.2} um, {} then {}",
            z0 / MM,
            dx / UM,
            ex / UM,
            dy / UM,
            ey / UM,
            view.geometry.pitch_m / UM,
            view.to_pupil,
            view.to_focus
        );
        assert!((ex / UM - paper_um).abs() < 0.1);
        // 10 % (the brief's): a sinc² sampled ≥ 6.9 times per Δx, on which the parabolas that
        // locate its nulls read about 2 % wide; the pupil does not cut the aperture.
        assert!(rel(dx, ex) < 0.10, "x: {dx} vs {ex}");
        assert!(rel(dy, ey) < 0.10, "y: {dy} vs {ey}");
    }
}

/// Sec. 7.5, Fig. 14 b, c: doubling the resolution while halving the pitch keeps w_s and so
/// the spot of a point beyond both DoFs: a 3840×2160, 4 um SLM at 2 m spreads like the
/// 1920×1080, 8 um one (69.3 um). Here ÷16: 120×68 at 8 um and 240×136 at 4 um, both
/// 0.96 mm wide, the point at 125 mm (DoF 14.4 and 7.2 mm), seen from the same eye.
#[test]
fn halving_the_pitch_at_the_same_width_keeps_the_spot_fig14bc() {
    let coarse = slm(120, 68, 8.0 * UM, None);
    let fine = slm(240, 136, 4.0 * UM, None);
    let d_e = width_eye_relief(&coarse); // 14.4 mm, for both
    let z0 = 125.0 * MM;
    let expected = z0 * LAMBDA / (120.0 * 8.0 * UM); // 69.3 um
    let mut widths = Vec::new();
    for s in [coarse, fine] {
        // A 2 mm pupil's projection (1.8 mm) contains the 1.1 mm diagonal; with the same
        // oversampling both images have the same pitch λz/(2·2·D).
        let setup = setup(s, Some(d_e), 2);
        let q = Point3::new(0.0, 0.0, -z0);
        let view =
            reconstruct::reconstruct(&point(&s, q, LAMBDA, true), &setup, &eye(2.0 * MM, z0))
                .unwrap();
        let (dx, _) = spot(&view);
        println!(
            "{}x{} at {} um: {:.2} um (eq. 25: {:.2}), pitch {:.2} um",
            s.pixels.x,
            s.pixels.y,
            s.pitch_m / UM,
            dx / UM,
            expected / UM,
            view.geometry.pitch_m / UM
        );
        // 10 % (the brief's): 7.7 samples per Δx, read about 1.5 % wide by the parabolas.
        assert!(rel(dx, expected) < 0.10, "{dx} vs {expected}");
        widths.push(dx);
    }
    // Both are the same sinc² sampled at the same pitch, so the estimator's bias is the same:
    // they agree far better than either matches the formula.
    assert!(rel(widths[1], widths[0]) < 0.03, "{widths:?}");
}

/// The eye's own limit: when the pupil is smaller than the point's cone where it meets the
/// pupil plane, the pupil is the aperture and the spot is its Airy pattern,
/// 1.22·λ·(d_e + z0)/D, at the point's position (which pins the frame: x to the right, y up,
/// rows from the top). 240×135, 8 um; the point at 12.5 mm (100 mm ÷ 8), a 1 mm pupil.
#[test]
fn a_small_pupil_limits_the_spot_to_the_eyes_diffraction() {
    let slm = slm(240, 135, 8.0 * UM, None);
    let d_e = width_eye_relief(&slm);
    let z0 = 12.5 * MM;
    let d = 1.0 * MM;
    let q = Point3::new(0.3 * MM, -0.2 * MM, -z0);
    let view = reconstruct::reconstruct(
        &point(&slm, q, LAMBDA, true),
        &setup(slm, Some(d_e), 4),
        &eye(d, z0),
    )
    .unwrap();
    let (dx, dy) = spot(&view);
    let expected = AIRY * LAMBDA * (d_e + z0) / d;
    println!(
        "pupil-limited: x {:.2} um, y {:.2} um (1.22·λ(d_e + z0)/D = {:.2} um), pitch {:.2} um, {} then {}",
        dx / UM,
        dy / UM,
        expected / UM,
        view.geometry.pitch_m / UM,
        view.to_pupil,
        view.to_focus
    );
    // 5 %: a disc drawn with 125 samples across (edge within 1 %), nulls ≥ 10 samples out.
    assert!(rel(dx, expected) < 0.05 && rel(dy, expected) < 0.05);
    let (x, y) = peak_at(&view);
    assert!(
        (x - q.x).abs() <= view.geometry.pitch_m && (y - q.y).abs() <= view.geometry.pitch_m,
        "peak at ({x}, {y}), point at ({}, {})",
        q.x,
        q.y
    );
}

/// Sec. 7.4 and Fig. 17: a point whose wavefront is sampled outside the diffraction cone
/// (no angle test) aliases: the hologram's frequencies beyond ±1/(2Δp) fold back by 1/Δp,
/// each fold a copy of the point displaced by Δs = z0·λ/Δp. 240×135, 8 um; the point at
/// (0.2 mm, 0) and 10 mm (eq. 22's DoF is 28.9 mm, but its cone, 0.67 mm across, is far
/// smaller than the SLM, so most pixels see it beyond the diffraction angle). Along its row
/// the copies at x0 − Δs and x0 + Δs are strong (their folds are 100 % and 65 % on the SLM);
/// the next, at x0 − 2Δs, has 24 % and stays under the 10 % threshold. With the angle test
/// the same point has no copies.
#[test]
fn sampling_outside_the_cone_aliases_with_spacing_z0_lambda_over_pitch() {
    let slm = slm(240, 135, 8.0 * UM, None);
    let d_e = width_eye_relief(&slm);
    let z0 = 10.0 * MM;
    let q = Point3::new(0.2 * MM, 0.0, -z0);
    // The copies' light reaches the pupil plane within 1.7 mm of the axis: a 4 mm pupil.
    let setup = setup(slm, Some(d_e), 2);
    let spacing = z0 * LAMBDA / slm.pitch_m; // 0.665 mm
    let row_peaks = |angle_test: bool| {
        let view = reconstruct::reconstruct(
            &point(&slm, q, LAMBDA, angle_test),
            &setup,
            &eye(4.0 * MM, z0),
        )
        .unwrap();
        let (_, y_row) = view.geometry.pixel_of(q.x, q.y);
        // Peaks of at least 10 % of the brightest: above every sidelobe of a square
        // aperture's sinc² (4.7 %), below the weakest copy counted (42 %).
        let mut xs: Vec<f64> = metrics::find_peaks(&view.image, 0.1)
            .unwrap()
            .iter()
            .filter(|p| (p.y_px - y_row).abs() < 2.0)
            .map(|p| view.geometry.x_m(p.x_px))
            .collect();
        xs.sort_by(f64::total_cmp);
        xs
    };
    let aliased = row_peaks(false);
    println!(
        "aliased copies along the row at {:?} mm; Δs = z0·λ/Δp = {:.4} mm",
        aliased.iter().map(|x| x / MM).collect::<Vec<_>>(),
        spacing / MM
    );
    assert_eq!(aliased.len(), 3, "{aliased:?}");
    let mean = metrics::mean_spacing(&aliased).unwrap();
    println!("mean spacing {:.4} mm", mean / MM);
    // 1 %: peaks located to a fraction of the 4 um pixel (0.6 % of Δs), and the folded
    // copies' positions differ from the paraxial Δs by about (θ²)/2 ≈ 0.1 %.
    assert!(rel(mean, spacing) < 0.01, "{mean} vs {spacing}");
    // The main point sits where it was put, a copy Δs either side.
    assert!((aliased[1] - q.x).abs() < 10.0 * UM, "{aliased:?}");
    let clean = row_peaks(true);
    assert_eq!(clean.len(), 1, "with the angle test: {clean:?}");
}

/// Sec. 6.2 and 7.5: under a converging wave (F 80 mm in front of a 240×135, 8 um SLM, eye
/// box λ·d_F/Δp = 5.3 mm) a point seen 40 mm behind the SLM is in focus there: a spot at its
/// position, the Airy pattern of the 2 mm pupil at the focus (the point's light fills it:
/// its footprint there is 5.3 × 3.2 mm), 1.22·λ(d_F + z0)/D = 38.9 um, well above the
/// display's own limit (eq. 28 times the Airy factor: 14.6 um). Focused 15 mm nearer or
/// 20 mm farther, it blurs into the pupil's defocused disc.
#[test]
fn a_point_under_a_converging_wave_reconstructs_in_focus_at_its_depth() {
    let d_f = 80.0 * MM;
    let slm = slm(240, 135, 8.0 * UM, Some(d_f));
    let z0 = 40.0 * MM;
    let d = 2.0 * MM;
    let q = Point3::new(0.1 * MM, -0.06 * MM, -z0);
    let h = point(&slm, q, LAMBDA, true);
    let stack = view_stack(
        &h,
        &setup(slm, None, 4),
        &eye(d, z0),
        &[25.0 * MM, z0, 60.0 * MM],
    )
    .unwrap();
    let focused = &stack.views[1];
    assert_eq!(
        (focused.to_pupil, focused.to_focus),
        (Propagator::Fresnel, Propagator::Fresnel)
    );
    let (dx, dy) = spot(focused);
    let expected = AIRY * LAMBDA * (d_f + z0) / d;
    println!(
        "converging wave, in focus: x {:.2} um, y {:.2} um (1.22·λ(d_F + z0)/D = {:.2} um), pitch {:.2} um",
        dx / UM,
        dy / UM,
        expected / UM,
        focused.geometry.pitch_m / UM
    );
    // 5 %: the pupil is drawn with 96 samples across (edge within 1 %), its nulls found
    // 11 samples out; the Fourier route's dropped terms are about 10⁻² rad over this SLM.
    assert!(rel(dx, expected) < 0.05 && rel(dy, expected) < 0.05);
    let (x, y) = peak_at(focused);
    let px = focused.geometry.pitch_m;
    assert!((x - q.x).abs() <= px && (y - q.y).abs() <= px, "({x}, {y})");
    let fwhm = |v: &View| {
        metrics::spot_size(&v.image, v.geometry.pitch_m)
            .unwrap()
            .x
            .fwhm_m
    };
    for blurred in [&stack.views[0], &stack.views[2]] {
        let ratio = blurred.image.max() / focused.image.max();
        println!(
            "focused at {:.0} mm: peak {:.4} of the focused one, FWHM {:.1} um",
            blurred.focus_depth_m / MM,
            ratio,
            fwhm(blurred) / UM
        );
        // Geometric blur D·|Δz|/(d_F + z_f) ≥ 160 um, over four times the focused spot:
        // the energy spreads over ≥ 16 times the area.
        assert!(ratio < 0.2, "{ratio}");
        assert!(fwhm(blurred) > 3.0 * fwhm(focused));
    }
}

/// Identical inputs give identical stacks: the comparison of a stack with a recomputation
/// of itself has zero error (PSNR ∞), which also pins that the reconstruction is
/// deterministic under rayon.
#[test]
fn identical_inputs_give_zero_error() {
    let slm = slm(120, 68, 8.0 * UM, None);
    let q = Point3::new(0.05 * MM, 0.02 * MM, -5.0 * MM);
    let h = point(&slm, q, LAMBDA, true);
    let s = setup(slm, Some(width_eye_relief(&slm)), 1);
    let depths = [3.0 * MM, 5.0 * MM, 8.0 * MM];
    let a = reconstruct::focal_stack(&h, &s, &eye(2.0 * MM, 0.0), &depths).unwrap();
    let b = reconstruct::focal_stack(&h, &s, &eye(2.0 * MM, 0.0), &depths).unwrap();
    assert_eq!(a.depths_m(), depths.to_vec());
    let c = metrics::compare_focal_stacks(&a, &b, CompareOptions::default()).unwrap();
    assert_eq!(c.overall.psnr_db, f64::INFINITY);
    assert!(c.per_depth.iter().all(|d| d.mse == 0.0 && d.ssim == 1.0));
}

/// The composite registers the three wavelengths (sampled differently) on one grid: a point
/// shows in every channel at its own position, each channel at full scale.
#[test]
fn the_rgb_composite_registers_the_channels() {
    let slm = slm(120, 68, 8.0 * UM, None);
    let wavelengths = [642e-9, 515e-9, 442e-9];
    let d_e = reconstruct::min_eye_relief_m(&slm, &wavelengths);
    let q = Point3::new(0.1 * MM, -0.05 * MM, -5.0 * MM);
    let stacks: Vec<ViewStack> = wavelengths
        .iter()
        .map(|&l| {
            view_stack(
                &point(&slm, q, l, true),
                &setup(slm, Some(d_e), 1),
                &eye(2.0 * MM, 0.0),
                &[5.0 * MM],
            )
            .unwrap()
        })
        .collect();
    let pitches: Vec<f64> = stacks.iter().map(|s| s.views[0].geometry.pitch_m).collect();
    let rgb = rgb_composite([Some(&stacks[0]), Some(&stacks[1]), Some(&stacks[2])]).unwrap();
    assert_eq!(rgb.len(), 1);
    let img = &rgb[0];
    let finest = pitches.iter().copied().fold(f64::MAX, f64::min);
    assert_eq!(img.geometry.pitch_m, finest);
    for c in 0..3 {
        let (k, best) = img
            .data
            .iter()
            .enumerate()
            .max_by(|a, b| a.1[c].total_cmp(&b.1[c]))
            .map(|(k, v)| (k, v[c]))
            .unwrap();
        let (x, y) = (
            img.geometry.x_m((k % img.width) as f64),
            img.geometry.y_m((k / img.width) as f64),
        );
        // Within a pixel of the channel's own (coarser) grid, plus the composite's.
        let tol = pitches[c] + finest;
        assert!(
            (x - q.x).abs() <= tol && (y - q.y).abs() <= tol,
            "channel {c} at ({x}, {y})"
        );
        assert!(best > 0.5, "channel {c} peaks at {best}");
    }
    assert_eq!(img.rgb8(2.2).len(), img.width * img.height * 3);
    // A missing channel stays black; mismatched depths are refused naming the channels.
    let only_red = rgb_composite([Some(&stacks[0]), None, None]).unwrap();
    assert!(only_red[0].data.iter().all(|v| v[1] == 0.0 && v[2] == 0.0));
    let mut other = stacks[1].clone();
    other.views[0].focus_depth_m = 6.0 * MM;
    let e = rgb_composite([Some(&stacks[0]), Some(&other), None]).unwrap_err();
    assert!(e.to_string().starts_with("channels:"), "{e}");
}

fn message(e: ReconstructError) -> String {
    e.to_string()
}

/// Bad input is refused with the field's name.
#[test]
fn bad_input_names_the_field() {
    let plane = slm(64, 36, 8.0 * UM, None);
    let sph = slm(64, 36, 8.0 * UM, Some(50.0 * MM));
    let h = point(&plane, Point3::new(0.0, 0.0, -5.0 * MM), LAMBDA, true);
    let hs = point(&sph, Point3::new(0.0, 0.0, -5.0 * MM), LAMBDA, true);
    let ok = setup(plane, Some(10.0 * MM), 1);
    let err = |h: &Hologram, s: &Setup, e: &Eye| message(PupilField::new(h, s, e).unwrap_err());
    assert!(err(&h, &ok, &eye(0.0, 1.0)).starts_with("pupil_diameter_m:"));
    let mut off = eye(1.0 * MM, 1.0);
    off.pupil_centre_m = (f64::NAN, 0.0);
    assert!(err(&h, &ok, &off).starts_with("pupil_centre_m:"));
    assert!(err(&h, &setup(plane, None, 1), &eye(1.0 * MM, 0.0)).starts_with("eye_relief_m:"));
    assert!(
        err(&h, &setup(plane, Some(-1.0), 1), &eye(1.0 * MM, 0.0)).starts_with("eye_relief_m:")
    );
    assert!(
        err(&hs, &setup(sph, Some(10.0 * MM), 1), &eye(1.0 * MM, 0.0)).starts_with("eye_relief_m:")
    );
    assert!(
        err(&h, &setup(plane, Some(10.0 * MM), 0), &eye(1.0 * MM, 0.0)).starts_with("oversample:")
    );
    // Under a converging wave the pupil must sit in the eye box, λ·d_F/Δp = 3.3 mm here.
    let mut outside = eye(1.0 * MM, 0.0);
    outside.pupil_centre_m = (2.0 * MM, 0.0);
    assert!(err(&hs, &setup(sph, None, 1), &outside).starts_with("pupil_centre_m:"));
    // A hologram larger than its SLM.
    let big = point(
        &slm(65, 36, 8.0 * UM, None),
        Point3::new(0.0, 0.0, -5.0 * MM),
        LAMBDA,
        true,
    );
    assert!(err(&big, &ok, &eye(1.0 * MM, 0.0)).starts_with("hologram:"));
    // A focus plane at or in front of the pupil.
    let pupil = PupilField::new(&h, &ok, &eye(1.0 * MM, 0.0)).unwrap();
    for d in [-10.0 * MM, -20.0 * MM, f64::INFINITY] {
        assert!(message(pupil.focus(d).unwrap_err()).starts_with("focus_depth_m:"));
    }
    assert!(pupil.focus(-9.0 * MM).is_ok());
}
