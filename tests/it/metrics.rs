//! Image-quality metrics against closed forms: PSNR of a constant offset, SSIM's luminance term
//! on constant images, the FWHM of a Gaussian, the first nulls of a square aperture's sinc²
//! (eq. 25), energy outside a known rectangle, the spacing of a comb of aliased copies
//! (Δs = z0·λ/Δp, sec. 7.4); the separable SSIM against its direct twin; bad input.

use crate::util::{Rng, check_twin, rel};
use holodesign::metrics::{
    CompareOptions, FocalSlice, FocalStack, Gain, Image, PeakValue, PixelRect,
    compare_focal_stacks, energy_outside_mask, energy_outside_rect, find_peaks, find_peaks_1d,
    least_squares_gain, lobe_width_1d, mean_spacing, mse, psnr, scale_to_reference, spot_size,
    ssim, ssim_direct,
};
use proptest::prelude::*;

const UM: f64 = 1e-6;
const MM: f64 = 1e-3;
const NM: f64 = 1e-9;

fn random_image(w: usize, h: usize, seed: u64) -> Image {
    let mut r = Rng(seed);
    Image::new(w, h, (0..w * h).map(|_| r.next()).collect()).unwrap()
}

/// A smooth test pattern in [0.1, 0.9].
fn pattern(w: usize, h: usize) -> Image {
    Image::from_fn(w, h, |x, y| {
        0.5 + 0.4 * ((x as f64 * 0.3).sin() * (y as f64 * 0.17).cos())
    })
    .unwrap()
}

fn add(img: &Image, c: f64) -> Image {
    Image::new(
        img.width(),
        img.height(),
        img.data().iter().map(|v| v + c).collect(),
    )
    .unwrap()
}

fn sinc(t: f64) -> f64 {
    if t == 0.0 {
        1.0
    } else {
        (std::f64::consts::PI * t).sin() / (std::f64::consts::PI * t)
    }
}

// --- PSNR ------------------------------------------------------------------------------------

#[test]
fn psnr_of_a_constant_offset_is_the_closed_form() {
    let r = pattern(64, 48);
    let c = 0.013;
    let t = add(&r, c);
    let peak = r.max();
    let expected = 10.0 * (peak * peak / (c * c)).log10();
    let got = psnr(&t, &r, PeakValue::ReferenceMax).unwrap();
    // Only rounding in the mean of c²: 1e-9 dB.
    assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
    let explicit = psnr(&t, &r, PeakValue::Explicit(1.0)).unwrap();
    assert!((explicit - 10.0 * (1.0 / (c * c)).log10()).abs() < 1e-9);
    assert!((mse(&t, &r).unwrap() - c * c).abs() < 1e-15);
}

#[test]
fn identical_images_have_infinite_psnr() {
    let r = pattern(20, 20);
    let p = psnr(&r, &r, PeakValue::ReferenceMax).unwrap();
    assert_eq!(p, f64::INFINITY);
    assert_eq!(holodesign::format::db(p), "inf");
}

#[test]
fn least_squares_gain_removes_a_global_scale() {
    let r = pattern(32, 32);
    let t = r.scaled(3.7).unwrap();
    let g = least_squares_gain(&t, &r).unwrap();
    assert!(rel(g, 1.0 / 3.7) < 1e-12, "{g}");
    let s = scale_to_reference(&t, &r).unwrap();
    // Only rounding is left: far above any real comparison.
    assert!(psnr(&s, &r, PeakValue::ReferenceMax).unwrap() > 200.0);
}

#[test]
fn least_squares_gain_minimises_the_mse() {
    let r = pattern(40, 30);
    let noise = random_image(40, 30, 7);
    let t = Image::new(
        40,
        30,
        r.data()
            .iter()
            .zip(noise.data())
            .map(|(a, n)| 2.0 * a + 0.3 * n)
            .collect(),
    )
    .unwrap();
    let g = least_squares_gain(&t, &r).unwrap();
    let at = |k: f64| mse(&t.scaled(g * k).unwrap(), &r).unwrap();
    assert!(at(1.0) < at(1.001) && at(1.0) < at(0.999));
}

// --- SSIM ------------------------------------------------------------------------------------

#[test]
fn ssim_of_identical_images_is_one() {
    let r = random_image(37, 29, 1);
    let s = ssim(&r, &r, PeakValue::ReferenceMax).unwrap();
    assert!((s - 1.0).abs() < 1e-12, "{s}");
}

#[test]
fn ssim_is_symmetric_for_a_fixed_range() {
    let a = random_image(30, 25, 2);
    let b = random_image(30, 25, 3);
    let p = PeakValue::Explicit(1.0);
    let ab = ssim(&a, &b, p).unwrap();
    let ba = ssim(&b, &a, p).unwrap();
    assert!((ab - ba).abs() < 1e-12, "{ab} vs {ba}");
}

#[test]
fn ssim_of_constant_images_is_the_luminance_term() {
    // σx = σy = σxy = 0, so SSIM = (2μxμy + C1)/(μx² + μy² + C1), with L = the reference's
    // value.
    let (a, b) = (0.3, 0.8);
    let x = Image::new(16, 14, vec![a; 16 * 14]).unwrap();
    let y = Image::new(16, 14, vec![b; 16 * 14]).unwrap();
    let c1 = (0.01 * b).powi(2);
    let expected = (2.0 * a * b + c1) / (a * a + b * b + c1);
    let got = ssim(&x, &y, PeakValue::ReferenceMax).unwrap();
    assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
    let direct = ssim_direct(&x, &y, PeakValue::ReferenceMax).unwrap();
    assert!((direct - expected).abs() < 1e-12);
}

#[test]
fn ssim_of_an_inverted_image_is_negative() {
    let a = Image::from_fn(24, 24, |x, y| ((x + y) % 2) as f64).unwrap();
    let b = Image::from_fn(24, 24, |x, y| ((x + y + 1) % 2) as f64).unwrap();
    let s = ssim(&a, &b, PeakValue::Explicit(1.0)).unwrap();
    assert!((-1.0..-0.9).contains(&s), "{s}");
}

/// The shared checker: the separable, parallel SSIM against the direct 2-D window sums, on
/// seeded images of several shapes (including the smallest, 11×11), with a bright offset so
/// the centring matters, and for both peak conventions.
#[test]
fn separable_ssim_matches_the_direct_twin() {
    let shapes = [(11, 11), (12, 30), (40, 23), (64, 64)];
    let images = |k: usize| {
        let (w, h) = shapes[k];
        let r = random_image(w, h, 100 + k as u64);
        let noise = random_image(w, h, 200 + k as u64);
        let t = Image::new(
            w,
            h,
            r.data()
                .iter()
                .zip(noise.data())
                .map(|(a, n)| 1000.0 + a + 0.2 * n)
                .collect(),
        )
        .unwrap();
        (t, add(&r, 1000.0))
    };
    let cases = (0..shapes.len()).flat_map(|k| {
        [PeakValue::ReferenceMax, PeakValue::Explicit(2.0)].map(|peak| (shapes[k], k, peak))
    });
    // Sums of 121 terms in different orders; seen ≤ 1e-15 with the 1e3 offset. SSIM is one
    // number at most 1, so 1e-12 of it is no looser than 1e-12 absolute.
    check_twin(
        |&(_, k, peak)| {
            let (t, r) = images(k);
            vec![ssim(&t, &r, peak).unwrap()]
        },
        |&(_, k, peak)| {
            let (t, r) = images(k);
            vec![ssim_direct(&t, &r, peak).unwrap()]
        },
        cases,
        1e-12,
    );
}

#[test]
fn ssim_runs_on_a_megapixel_image() {
    // No timing assertion; this only has to finish (separable and parallel).
    let r = random_image(1000, 1000, 5);
    let t = r.scaled(0.9).unwrap();
    let s = ssim(&t, &r, PeakValue::ReferenceMax).unwrap();
    assert!(s > 0.9 && s < 1.0, "{s}");
}

// --- Focal stacks ----------------------------------------------------------------------------

fn stack(images: Vec<Image>) -> FocalStack {
    let depths = [0.05, 0.075, 0.1];
    FocalStack::new(
        images
            .into_iter()
            .zip(depths)
            .map(|(image, focus_depth_m)| FocalSlice {
                focus_depth_m,
                image,
            })
            .collect(),
    )
    .unwrap()
}

#[test]
fn stack_comparison_is_per_depth_and_overall() {
    let refs: Vec<Image> = (0..3)
        .map(|k| pattern(24, 20).scaled(1.0 + k as f64).unwrap())
        .collect();
    let offsets = [0.0, 0.02, 0.05];
    let tests: Vec<Image> = refs.iter().zip(offsets).map(|(r, c)| add(r, c)).collect();
    let reference = stack(refs.clone());
    let test = stack(tests.clone());
    let options = CompareOptions {
        peak: PeakValue::ReferenceMax,
        gain: Gain::AsIs,
    };
    let c = compare_focal_stacks(&test, &reference, options).unwrap();
    let peak = reference.max();
    assert_eq!(c.overall.peak, peak);
    assert_eq!(c.overall.gain, 1.0);
    assert_eq!(c.per_depth[0].psnr_db, f64::INFINITY);
    for (k, d) in c.per_depth.iter().enumerate() {
        assert!((d.mse - offsets[k] * offsets[k]).abs() < 1e-15);
        let s = ssim(&tests[k], &refs[k], PeakValue::Explicit(peak)).unwrap();
        assert_eq!(d.ssim, s);
    }
    let mean_mse = offsets.iter().map(|c| c * c).sum::<f64>() / 3.0;
    assert!((c.overall.psnr_db - 10.0 * (peak * peak / mean_mse).log10()).abs() < 1e-9);
    let mean_ssim = c.per_depth.iter().map(|d| d.ssim).sum::<f64>() / 3.0;
    assert!((c.overall.ssim - mean_ssim).abs() < 1e-15);

    // JSON writes the identical slice's PSNR as "inf" and reads it back.
    let json = serde_json::to_string(&c).unwrap();
    assert!(json.contains("\"psnr_db\":\"inf\""), "{json}");
    let back: holodesign::metrics::StackComparison = serde_json::from_str(&json).unwrap();
    // serde_json (without its `float_roundtrip` feature) may read the last digit back one ulp
    // off, so compare the numbers to 1e-15 relative.
    assert_eq!(back.per_depth[0].psnr_db, f64::INFINITY);
    let close = |a: f64, b: f64| a == b || (a - b).abs() <= 1e-15 * a.abs().max(b.abs());
    for (x, y) in back.per_depth.iter().zip(&c.per_depth) {
        assert!(close(x.focus_depth_m, y.focus_depth_m) && close(x.mse, y.mse));
        assert!(close(x.psnr_db, y.psnr_db) && close(x.ssim, y.ssim));
    }
    assert!(close(back.overall.psnr_db, c.overall.psnr_db));
    assert!(close(back.overall.mean_mse, c.overall.mean_mse));

    // CSV rows, one per depth.
    let mut w = csv::Writer::from_writer(Vec::new());
    for d in &c.per_depth {
        w.serialize(d).unwrap();
    }
    let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("focus_depth_m,mse,psnr_db,ssim"));
    assert!(
        lines.next().unwrap().starts_with("0.05,0.0,inf,1"),
        "{text}"
    );
    assert_eq!(lines.count(), 2);
}

#[test]
fn stack_gain_is_one_least_squares_fit() {
    let refs: Vec<Image> = (0..3)
        .map(|k| pattern(20, 20).scaled(1.0 + k as f64).unwrap())
        .collect();
    let tests: Vec<Image> = refs.iter().map(|r| r.scaled(2.0).unwrap()).collect();
    let c = compare_focal_stacks(&stack(tests), &stack(refs), CompareOptions::default()).unwrap();
    assert!(rel(c.overall.gain, 0.5) < 1e-12);
    assert!(c.overall.psnr_db > 200.0);
}

#[test]
fn stacks_must_match() {
    let r = stack(vec![pattern(12, 12), pattern(12, 12), pattern(12, 12)]);
    let shifted = FocalStack::new(
        r.slices()
            .iter()
            .map(|s| FocalSlice {
                focus_depth_m: s.focus_depth_m * 1.01,
                image: s.image.clone(),
            })
            .collect(),
    )
    .unwrap();
    let e = compare_focal_stacks(&shifted, &r, CompareOptions::default()).unwrap_err();
    assert_eq!(e.field, "focus_depth_m");
    let short = FocalStack::new(r.slices()[..2].to_vec()).unwrap();
    let e = compare_focal_stacks(&short, &r, CompareOptions::default()).unwrap_err();
    assert_eq!(e.field, "test");
}

// --- Main-lobe width -------------------------------------------------------------------------

#[test]
fn fwhm_of_a_sampled_gaussian() {
    let (sigma, x0) = (4.3, 60.37);
    let p: Vec<f64> = (0..128)
        .map(|i| (-(i as f64 - x0).powi(2) / (2.0 * sigma * sigma)).exp())
        .collect();
    let l = lobe_width_1d(&p).unwrap();
    let expected = 2.0 * (2.0 * 2f64.ln()).sqrt() * sigma;
    // Linear interpolation between samples on a lobe 10 px wide: well within 1 %.
    assert!(
        rel(l.fwhm_px, expected) < 0.01,
        "{} vs {expected}",
        l.fwhm_px
    );
    assert_eq!(l.peak_index, 60);
    // A Gaussian falls all the way to the edge: no first null.
    assert_eq!(l.first_null_width_px, None);
}

/// A uniformly lit square aperture of width w seen at z0 (sec. 7.5, eq. 25): intensity
/// sinc²(x/Δx)·sinc²(y/Δx), Δx = z0·λ/w. The 1920-px, 8 um SLM at z0 = 1 m, 532 nm: Δx =
/// 34.6 um (NOTES.md), sampled at 2 um (17.3 px), peak off the pixel grid.
#[test]
fn first_nulls_of_a_square_aperture_match_eq_25() {
    let (lambda, w, z0, pitch) = (532.0 * NM, 1920.0 * 8.0 * UM, 1.0, 2.0 * UM);
    let dx = z0 * lambda / w;
    assert!((dx - 34.6 * UM).abs() < 0.05 * UM);
    let (cx, cy) = (128.4, 120.7);
    let img = Image::from_fn(256, 240, |x, y| {
        let u = (x as f64 - cx) * pitch / dx;
        let v = (y as f64 - cy) * pitch / dx;
        (sinc(u) * sinc(v)).powi(2)
    })
    .unwrap();
    let s = spot_size(&img, pitch).unwrap();
    assert_eq!((s.peak_x, s.peak_y), (128, 121));
    for a in [s.x, s.y] {
        // Parabolic vertices at the nulls, lobe 35 px across: within 1 %.
        let nulls = a.first_null_width_m.unwrap();
        assert!(rel(nulls, 2.0 * dx) < 0.01, "{nulls} vs {}", 2.0 * dx);
        assert!(rel(a.peak_to_null_m.unwrap(), dx) < 0.01);
        // The FWHM of sinc² is 0.886·Δx (half maximum at |t| = 0.4429), not Δx.
        assert!(
            rel(a.fwhm_m, 0.8859 * dx) < 0.01,
            "{} vs {}",
            a.fwhm_m,
            0.886 * dx
        );
        assert!((a.fwhm_px * pitch - a.fwhm_m).abs() < 1e-18);
    }
}

// --- Energy outside --------------------------------------------------------------------------

#[test]
fn energy_outside_a_known_image() {
    let rect = PixelRect {
        x: 3,
        y: 2,
        width: 5,
        height: 4,
    };
    let inside = |x: usize, y: usize| (3..8).contains(&x) && (2..6).contains(&y);
    let img = Image::from_fn(20, 10, |x, y| if inside(x, y) { 1.0 } else { 0.25 }).unwrap();
    // 20 inside, 180·0.25 = 45 outside.
    let expected = 45.0 / 65.0;
    assert!((energy_outside_rect(&img, rect).unwrap() - expected).abs() < 1e-15);
    let mask: Vec<bool> = (0..200).map(|i| inside(i % 20, i / 20)).collect();
    assert!((energy_outside_mask(&img, &mask).unwrap() - expected).abs() < 1e-15);
    let whole = PixelRect {
        x: 0,
        y: 0,
        width: 20,
        height: 10,
    };
    assert_eq!(energy_outside_rect(&img, whole).unwrap(), 0.0);
}

// --- Aliased copies --------------------------------------------------------------------------

/// Aliased copies of a point at z0 = 0.1 m behind an 8 um SLM at 532 nm repeat every
/// Δs = z0·λ/Δp = 6.65 mm (sec. 7.4); on a 0.25 mm grid that is 26.6 px.
#[test]
fn peak_finder_measures_the_spacing_of_a_comb() {
    let (z0, lambda, dp, pitch) = (0.1, 532.0 * NM, 8.0 * UM, 0.25 * MM);
    let ds = z0 * lambda / dp;
    let spacing_px = ds / pitch;
    let sigma = 2.0;
    let centres: Vec<f64> = (0..7).map(|k| 12.3 + k as f64 * spacing_px).collect();
    let amp = |k: usize| 1.0 - 0.1 * k as f64;
    let profile: Vec<f64> = (0..200)
        .map(|i| {
            centres
                .iter()
                .enumerate()
                .map(|(k, c)| amp(k) * (-(i as f64 - c).powi(2) / (2.0 * sigma * sigma)).exp())
                .sum()
        })
        .collect();
    let peaks = find_peaks_1d(&profile, 0.3).unwrap();
    assert_eq!(peaks.len(), 7);
    for (p, c) in peaks.iter().zip(&centres) {
        // A parabola through three samples of a σ = 2 px Gaussian: within 0.05 px.
        assert!((p - c).abs() < 0.05, "{p} vs {c}");
    }
    let measured = mean_spacing(&peaks).unwrap() * pitch;
    assert!(rel(measured, ds) < 0.002, "{measured} vs {ds}");
    // Only the brightest copies above a higher threshold.
    assert_eq!(find_peaks_1d(&profile, 0.75).unwrap().len(), 3);

    // The same comb as a 2-D grid of copies.
    let (sx, sy) = (spacing_px, 19.1);
    let img = Image::from_fn(120, 90, |x, y| {
        let mut v = 0.0;
        for i in 0..4 {
            for j in 0..4 {
                let (cx, cy) = (10.4 + i as f64 * sx, 8.2 + j as f64 * sy);
                let r2 = (x as f64 - cx).powi(2) + (y as f64 - cy).powi(2);
                v += (1.0 - 0.05 * (i + 4 * j) as f64) * (-r2 / (2.0 * sigma * sigma)).exp();
            }
        }
        v
    })
    .unwrap();
    let peaks = find_peaks(&img, 0.1).unwrap();
    assert_eq!(peaks.len(), 16);
    assert!(peaks.windows(2).all(|w| w[0].value >= w[1].value));
    let row: Vec<f64> = peaks
        .iter()
        .filter(|p| p.y_px < 12.0)
        .map(|p| p.x_px)
        .collect();
    assert_eq!(row.len(), 4);
    assert!((mean_spacing(&row).unwrap() - sx).abs() < 0.05);
    let col: Vec<f64> = peaks
        .iter()
        .filter(|p| p.x_px < 14.0)
        .map(|p| p.y_px)
        .collect();
    assert!((mean_spacing(&col).unwrap() - sy).abs() < 0.05);
}

// --- Bad input -------------------------------------------------------------------------------

#[test]
fn bad_input_names_the_field() {
    let field = |e: holodesign::metrics::MetricsError| e.field;
    assert_eq!(field(Image::new(4, 4, vec![0.0; 15]).unwrap_err()), "data");
    assert_eq!(field(Image::new(0, 4, vec![]).unwrap_err()), "width");
    assert_eq!(field(Image::new(4, 0, vec![]).unwrap_err()), "height");
    assert_eq!(
        field(Image::new(2, 1, vec![1.0, f64::NAN]).unwrap_err()),
        "data"
    );
    assert_eq!(
        field(Image::new(2, 1, vec![1.0, -0.1]).unwrap_err()),
        "data"
    );
    let e = Image::new(2, 1, vec![1.0, -0.1]).unwrap_err();
    assert!(
        e.to_string().starts_with("data: pixel (1, 0) is -0.1"),
        "{e}"
    );

    let a = pattern(12, 12);
    let b = pattern(13, 12);
    assert_eq!(
        field(psnr(&a, &b, PeakValue::ReferenceMax).unwrap_err()),
        "test"
    );
    assert_eq!(
        field(ssim(&a, &b, PeakValue::ReferenceMax).unwrap_err()),
        "test"
    );
    assert_eq!(
        field(psnr(&a, &a, PeakValue::Explicit(0.0)).unwrap_err()),
        "peak"
    );
    assert_eq!(
        field(psnr(&a, &a, PeakValue::Explicit(f64::NAN)).unwrap_err()),
        "peak"
    );
    let zero = Image::new(12, 12, vec![0.0; 144]).unwrap();
    assert_eq!(
        field(psnr(&a, &zero, PeakValue::ReferenceMax).unwrap_err()),
        "reference"
    );
    assert_eq!(field(least_squares_gain(&zero, &a).unwrap_err()), "test");
    let small = pattern(10, 20);
    assert_eq!(
        field(ssim(&small, &small, PeakValue::ReferenceMax).unwrap_err()),
        "width"
    );
    let short = pattern(20, 10);
    assert_eq!(
        field(ssim(&short, &short, PeakValue::ReferenceMax).unwrap_err()),
        "height"
    );
    assert_eq!(field(a.scaled(-1.0).unwrap_err()), "gain");

    assert_eq!(field(FocalStack::new(vec![]).unwrap_err()), "slices");
    let slice = |d: f64, image: Image| FocalSlice {
        focus_depth_m: d,
        image,
    };
    assert_eq!(
        field(FocalStack::new(vec![slice(f64::NAN, a.clone())]).unwrap_err()),
        "focus_depth_m"
    );
    assert_eq!(
        field(FocalStack::new(vec![slice(0.1, a.clone()), slice(0.2, b.clone())]).unwrap_err()),
        "image"
    );

    assert_eq!(field(spot_size(&a, -1.0).unwrap_err()), "pitch_m");
    assert_eq!(field(spot_size(&a, 0.0).unwrap_err()), "pitch_m");
    assert_eq!(field(spot_size(&zero, 1.0).unwrap_err()), "image");
    assert_eq!(field(lobe_width_1d(&[1.0, 2.0]).unwrap_err()), "profile");
    assert_eq!(
        field(lobe_width_1d(&[3.0, 2.0, 1.9]).unwrap_err()),
        "profile"
    );
    assert_eq!(
        field(lobe_width_1d(&[0.0, 0.0, 0.0]).unwrap_err()),
        "profile"
    );

    let outside = PixelRect {
        x: 10,
        y: 0,
        width: 5,
        height: 2,
    };
    assert_eq!(field(energy_outside_rect(&a, outside).unwrap_err()), "rect");
    let empty = PixelRect {
        x: 0,
        y: 0,
        width: 0,
        height: 2,
    };
    assert_eq!(field(energy_outside_rect(&a, empty).unwrap_err()), "rect");
    assert_eq!(
        field(energy_outside_mask(&a, &[true; 3]).unwrap_err()),
        "mask"
    );
    assert_eq!(
        field(energy_outside_mask(&zero, &[true; 144]).unwrap_err()),
        "image"
    );

    assert_eq!(field(find_peaks(&a, 0.0).unwrap_err()), "min_fraction");
    assert_eq!(
        field(find_peaks_1d(&[0.0, 1.0, 0.0], 1.5).unwrap_err()),
        "min_fraction"
    );
}

// --- Properties ------------------------------------------------------------------------------

fn image_strategy() -> impl Strategy<Value = (Image, Image)> {
    (11usize..24, 11usize..20).prop_flat_map(|(w, h)| {
        (
            prop::collection::vec(0.0f64..1.0, w * h),
            prop::collection::vec(0.0f64..1.0, w * h),
        )
            .prop_map(move |(a, b)| (Image::new(w, h, a).unwrap(), Image::new(w, h, b).unwrap()))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// SSIM lies in [−1, 1], is symmetric for a fixed L, and the separable filter agrees with
    /// the direct one.
    #[test]
    fn ssim_is_bounded_symmetric_and_matches_direct((a, b) in image_strategy(), range in 0.5f64..2.0) {
        let p = PeakValue::Explicit(range);
        let ab = ssim(&a, &b, p).unwrap();
        let ba = ssim(&b, &a, p).unwrap();
        prop_assert!((-1.0 - 1e-12..=1.0 + 1e-12).contains(&ab), "{}", ab);
        prop_assert!((ab - ba).abs() < 1e-12);
        prop_assert!((ab - ssim_direct(&a, &b, p).unwrap()).abs() < 1e-10);
    }

    /// Adding more of the same noise pattern lowers PSNR.
    #[test]
    fn psnr_decreases_with_noise_amplitude(
        (r, n) in image_strategy(),
        a1 in 0.01f64..0.5,
        step in 0.01f64..0.5,
    ) {
        let r = add(&r, 1.0);
        let noisy = |amp: f64| Image::new(
            r.width(),
            r.height(),
            r.data().iter().zip(n.data()).map(|(v, e)| v + amp * (2.0 * e - 1.0)).collect(),
        ).unwrap();
        let p1 = psnr(&noisy(a1), &r, PeakValue::ReferenceMax).unwrap();
        let p2 = psnr(&noisy(a1 + step), &r, PeakValue::ReferenceMax).unwrap();
        prop_assert!(p2 < p1, "{} !< {}", p2, p1);
    }
}
