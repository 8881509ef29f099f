//! The validation's reference and what it can rank (`shared/VALIDATION.md`).
//!
//! - One point: the ideal image's model (rays through the compared pixels and the pupil, the
//!   Airy spot) against the exact spherical wave of the point summed on the pixels and
//!   reconstructed through the same pupil: the closed form of the expected image; and the sign
//!   of depth (a point behind the SLM is in focus behind it and blurred in front of it).
//! - The prototype cut to one crop with a 2 mm pupil (a 128-pixel crop, one wavelength: the
//!   optics per pixel are the prototype's, the crop is what keeps it fast): the same reference
//!   for two samplings of the light field, and the coarser one scores lower against it.
//! - A reference sampled too coarsely for the tolerance is refused, not used to rank.

use holodesign::cgh::{self, Emitter, SlmGrid};
use holodesign::display::design::Grid;
use holodesign::display::{Design, DesignSpec};
use holodesign::lightfield::HogelRect;
use holodesign::metrics::{self, PeakValue};
use holodesign::reconstruct::{Eye, PupilField, Setup};
use holodesign::scene::{self, PointSource, SceneParams};
use holodesign::validate::{self, Plan, Site, ValidateError, ideal};
use nalgebra::Point3;

/// A 256² crop of the prototype's virtual SLM (11.22 um, d_F = 225 mm), a point 300 mm behind
/// it on the axis, a 4 mm pupil at the focus: the point's footprint on the SLM (2.3 mm) lies
/// inside the crop (2.9 mm), so its light fills the pupil.
fn point_setup() -> (SlmGrid, Point3<f64>, f64) {
    let grid = SlmGrid {
        pitch_m: 11.22e-6,
        pixels: Grid { x: 256, y: 256 },
        focal_length_m: Some(0.225),
    };
    (grid, Point3::new(0.0, 0.0, -0.3), 515e-9)
}

#[test]
fn a_point_reconstructs_as_the_ideal_image_says_and_in_focus_where_it_is() {
    let (grid, point, l) = point_setup();
    let all = HogelRect {
        x0: 0,
        y0: 0,
        width: 256,
        height: 256,
    };
    let emitter = Emitter {
        position: point,
        amplitude: 1.0,
        phase: 0.0,
    };
    let hologram = cgh::direct(&[emitter], &grid, all, l, true);
    let eye = Eye::focused_at(0.3).with_pupil_diameter(4e-3);
    let setup = Setup::new(grid, None);
    let field = PupilField::new(&hologram, &setup, &eye).unwrap();
    let focused = field.focus(0.3).unwrap();
    // The ideal image on the same grid: the point through the crop and the pupil, Airy.
    let scene_points = [PointSource {
        position: point,
        colour: [1.0; 3],
    }];
    let subject = ideal::Subject {
        triangles: &[],
        points: &scene_points,
        far_depth_m: 0.3,
    };
    let pupil = ideal::Pupil {
        plane_z_m: 0.225,
        centre_m: (0.0, 0.0),
        diameter_m: 4e-3,
    };
    let aperture = ideal::Aperture::of_pixels(&grid, 0, 0, 256, 256);
    let n = focused.image.width();
    let image_grid = ideal::Grid {
        geometry: focused.geometry,
        width: n,
        height: n,
    };
    let expected = ideal::image(&subject, &pupil, &aperture, l, 0.3, image_grid, 16).unwrap();
    // Same place: the brightest pixel of each within one pixel.
    let argmax = |i: &metrics::Image| {
        let k = i
            .data()
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0;
        ((k % n) as i64, (k / n) as i64)
    };
    let (a, b) = (argmax(&focused.image), argmax(&expected));
    assert!(
        (a.0 - b.0).abs() <= 1 && (a.1 - b.1).abs() <= 1,
        "{a:?} {b:?}"
    );
    // Same spot: the pupil-limited Airy pattern, to the pixelated hologram's accuracy.
    let scaled = metrics::scale_to_reference(&focused.image, &expected).unwrap();
    let psnr = metrics::psnr(&scaled, &expected, PeakValue::default()).unwrap();
    assert!(psnr > 30.0, "point against its closed form: {psnr:.1} dB");
    // Its energy sits where the point is: focused in front of the SLM it is blurred.
    let blurred = field.focus(-0.1).unwrap();
    let peak = |i: &metrics::Image| i.max() / i.sum();
    assert!(
        peak(&focused.image) > 20.0 * peak(&blurred.image),
        "{} {}",
        peak(&focused.image),
        peak(&blurred.image)
    );
    // A wrong sign would put the sharp image at −z: focusing at the mirror depth in front of
    // the SLM (which the pupil allows: it is 225 mm away) must be blurred too.
    let mirror = field.focus(-0.2).unwrap();
    assert!(peak(&focused.image) > 20.0 * peak(&mirror.image));
}

/// An unoccluded uniform plane 300 mm behind the 256² crop of `point_setup`, seen through a
/// 4 mm pupil at the focus: a ray from pupil point u to the plane's point x crosses the SLM at
/// s = (u·z + x·f)/(f + z), so x is lit by the pupil points whose s falls inside the crop. On
/// the row y = 0 that region is the disk cut by a vertical strip (the crop's y extent, mapped
/// to the pupil, is wider than the disk), whose area is a difference of circular segments:
/// the closed form the ideal image's crop-edge integration must reproduce. The Airy blur
/// (68 um at the image) is small against the 5.3 mm edge ramp; 2% of the plateau allows it.
#[test]
fn an_unoccluded_plane_images_as_the_pupil_area_that_sees_it_through_the_crop() {
    let (grid, _, l) = point_setup();
    let (f, z, r) = (0.225, 0.3, 2e-3);
    // Shifted 20 um along x so that the two triangles' shared diagonal misses the image's
    // pixel centres: with it through them, every view loses those pixels to rounding on both
    // sides of the edge, a 17% crack after the Airy blur (the tie is measure-zero on a real
    // mesh, systematic on this symmetric one).
    let plane = |x: f64, y: f64| Point3::new(x + 20e-6, y, -z);
    let corners = [
        plane(-0.02, -0.02),
        plane(0.02, -0.02),
        plane(0.02, 0.02),
        plane(-0.02, 0.02),
    ];
    let triangles = [
        scene::Triangle {
            positions: [corners[0], corners[1], corners[2]],
            colours: [[1.0; 3]; 3],
            id: (0, 0),
        },
        scene::Triangle {
            positions: [corners[0], corners[2], corners[3]],
            colours: [[1.0; 3]; 3],
            id: (0, 1),
        },
    ];
    let subject = ideal::Subject {
        triangles: &triangles,
        points: &[],
        far_depth_m: z,
    };
    let pupil = ideal::Pupil {
        plane_z_m: f,
        centre_m: (0.0, 0.0),
        diameter_m: 2.0 * r,
    };
    let aperture = ideal::Aperture::of_pixels(&grid, 0, 0, 256, 256);
    let (n, pitch) = (256usize, 62.5e-6);
    let geometry = holodesign::reconstruct::ImageGeometry {
        pitch_m: pitch,
        x0_m: -(n as f64 / 2.0) * pitch,
        y0_m: (n as f64 / 2.0) * pitch,
    };
    let image_grid = ideal::Grid {
        geometry,
        width: n,
        height: n,
    };
    let image = ideal::image(&subject, &pupil, &aperture, l, z, image_grid, 16).unwrap();
    // The disk's area with u_x in [a, b], over its whole area.
    let segment = |t: f64| {
        let t = t.clamp(-r, r);
        r * r * (t / r).asin() + t * (r * r - t * t).sqrt()
    };
    let half_w = 0.5 * (aperture.x_m.1 - aperture.x_m.0);
    let centre_x = 0.5 * (aperture.x_m.0 + aperture.x_m.1);
    let fraction = |x: f64| {
        let a = ((centre_x - half_w) * (f + z) - x * f) / z;
        let b = ((centre_x + half_w) * (f + z) - x * f) / z;
        (segment(b) - segment(a)).max(0.0) / (std::f64::consts::PI * r * r)
    };
    let row = n / 2;
    let plateau = image.get(n / 2, row);
    assert!(plateau > 0.0);
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let x = geometry.x_m(i as f64);
        let got = image.get(i, row) / plateau;
        worst = worst.max((got - fraction(x) / fraction(centre_x)).abs());
    }
    assert!(
        worst < 0.02,
        "plane against the pupil-area closed form: {worst:.4} of the plateau"
    );
    // The ramp is real: a quarter of the way out it is neither dark nor full.
    let mid = fraction(centre_x + 4.5e-3) / fraction(centre_x);
    assert!(mid > 0.05 && mid < 0.95, "{mid}");
}

/// The prototype at one wavelength, a 2 mm pupil (a 128-pixel crop), the bunny.
fn small_prototype(ppd: f64) -> (Design, scene::Scene, Plan) {
    let spec = DesignSpec {
        wavelength_nm: Some(vec![515.0]),
        angular_sampling_ppd: Some(ppd),
        ..DesignSpec::prototype()
    };
    let design = Design::from_spec(&spec).unwrap();
    let params = SceneParams::for_design(&design);
    let bunny = scene::fit(&scene::builtin("bunny", &params).unwrap(), &params);
    let plan = Plan {
        pupil_diameter_m: 2e-3,
        sites: vec![Site::Centre],
        ..Plan::default()
    };
    (design, bunny, plan)
}

/// An off-axis site is compared where it is. The prototype at 515 nm with a 2 mm pupil, and
/// two points 300 mm behind the SLM where the eye-box centre sees them through the centre
/// site's hogel corner and through the last interior one toward the right edge, 18.9 mm off
/// the axis. Under the converging wave the crop there is reconstructed as an SLM of its
/// own with the eye kept at its world position, and its image moved by the crop's offset
/// times (d_F + z)/d_F (25 mm more than the offset alone): a wrong move would put the spot
/// millimetres away from the ideal image's (its Airy spot and the acuity blur are 0.2 mm), and
/// the site would score near 0 dB. It must score as the centre does, within 3 dB.
#[test]
fn an_off_axis_site_is_compared_where_the_eye_sees_it() {
    let spec = DesignSpec {
        wavelength_nm: Some(vec![515.0]),
        ..DesignSpec::prototype()
    };
    let design = Design::from_spec(&spec).unwrap();
    let grid = SlmGrid::of(&design);
    let f = grid.focal_length_m.unwrap();
    let z = 0.3;
    // The hogel corners the crops are centred on: the one nearest the SLM centre (its row is
    // 120 px below the middle: 9 hogels high) and the last one toward the right edge.
    let (hx, hy) = (
        grid.pixels.x / design.hogels.x,
        grid.pixels.y / design.hogels.y,
    );
    let corner = (design.hogels.x - 1) * hx;
    let row = (design.hogels.y as f64 / 2.0).round() as u32 * hy;
    let offset = (corner as f64 - grid.pixels.x as f64 / 2.0) * grid.pitch_m;
    let y = (grid.pixels.y as f64 / 2.0 - row as f64) * grid.pitch_m;
    // Where the eye-box centre sees a crop's centre at depth z.
    let point = |x: f64| PointSource {
        position: Point3::new(x * (f + z) / f, y * (f + z) / f, -z),
        colour: [1.0; 3],
    };
    let scene = scene::Scene {
        name: "two points".into(),
        meshes: Vec::new(),
        points: vec![point(0.0), point(offset)],
    };
    let plan = Plan {
        pupil_diameter_m: 2e-3,
        sites: vec![Site::Centre, Site::RightEdge, Site::Discontinuity],
        ..Plan::default()
    };
    let report = validate::validate(&design, &scene, &plan, |_| {}).unwrap();
    let right = report
        .sites
        .iter()
        .find(|s| s.site == Site::RightEdge)
        .unwrap();
    assert!(right.compared, "{:?}", right.why_not);
    // Centred on the corner it was aimed at.
    assert_eq!(right.pixels[0] + right.pixels[2] / 2, corner);
    // Points have no depth step: that site is skipped, with its reason.
    let step = report
        .sites
        .iter()
        .find(|s| s.site == Site::Discontinuity)
        .unwrap();
    assert!(!step.compared && step.why_not.as_ref().unwrap().contains("depth step"));
    let worst = |site: Site| {
        report.methods[0]
            .tiles
            .iter()
            .filter(|t| t.site == site)
            .map(|t| t.worst_psnr_db)
            .fold(f64::INFINITY, f64::min)
    };
    let (centre, edge) = (worst(Site::Centre), worst(Site::RightEdge));
    assert!(centre > 20.0, "centre {centre:.1} dB");
    assert!(
        (edge - centre).abs() < 3.0,
        "centre {centre:.1} dB, right edge {edge:.1} dB"
    );
    // The method's score is the worst over both sites.
    assert_eq!(report.methods[0].worst_psnr_db, centre.min(edge));
}

#[test]
fn one_reference_ranks_the_angular_sampling() {
    let (coarse, bunny, plan) = small_prototype(12.0);
    let (fine, _, _) = small_prototype(30.0);
    let a = validate::validate(&coarse, &bunny, &plan, |_| {}).unwrap();
    // The finer sampling's expected intensity is also checked against the mean of 64 single
    // draws of its random phases, an estimate that shares only the kernel with the classes.
    let checked = Plan {
        draws: 64,
        ..plan.clone()
    };
    let b = validate::validate(&fine, &bunny, &checked, |_| {}).unwrap();
    // The reference is the scene's, not the candidate's: one id for both samplings.
    assert_eq!(a.reference.id, b.reference.id);
    assert!(a.reference.converged_db >= plan.tolerance_psnr_db + 10.0);
    assert_eq!(a.sites[0].pixels, vec![1856, 1136, 128, 128]);
    // Both candidates saw the same pixels, with a four-hogel corner inside.
    assert_eq!(a.sites[0].pixels, b.sites[0].pixels);
    assert_eq!(a.sites[0].hogel_corners[0].1, 1);
    let (pa, pb) = (a.methods[0].worst_psnr_db, b.methods[0].worst_psnr_db);
    // Measured 14.6 and 35.5 dB; the sampling must show by at least 3 dB, and neither may sit
    // at the f32 floor the old self-reference gave (> 70 dB).
    assert!(pb > pa + 3.0, "12 px/deg {pa:.1} dB, 30 px/deg {pb:.1} dB");
    assert!(pa < 70.0 && pb < 70.0);
    // The expected intensities are accurate beyond the tolerance (measured 43.5 and 43.0 dB).
    for m in [&a.methods[0], &b.methods[0]] {
        assert!(m.subsets_agree_db > 40.0, "{}", m.subsets_agree_db);
    }
    // The mean of 64 draws is still speckled (contrast about 1/8 of one draw's), so it agrees
    // only to 33.9 dB (measured); classes that grouped samples by where the eye-box centre
    // sees them, which put neighbouring samples of one hogel together, agreed with it to
    // 26.6 dB and scored this sampling at 25.5 dB, where the mean of 128 draws alone scores
    // 37.3 dB against the reference.
    let draws = &b.methods[0].draws;
    assert_eq!(draws.count, 64);
    let agree = draws.mean_agrees_db.unwrap();
    assert!(agree > 31.0, "the mean of 64 draws agrees to {agree:.1} dB");
    // One draw is fully developed speckle, blurred by the acuity: its contrast is well above
    // the mean's and at most that of unblurred speckle (1).
    assert!(
        draws.speckle_contrast > 0.2 && draws.speckle_contrast <= 1.2,
        "{}",
        draws.speckle_contrast
    );
}

/// Issue 19: with one phase per surface cell (`phase:surface`) the samples of a cell add
/// coherently through every hogel that carries them, and the expected intensity is computed
/// by classes of cells instead of classes of sample angles. Checked against the estimate that
/// shares only the kernel with it: the mean of 16 single draws of the surface phases (each the
/// coherent image of the whole light field, no classes). Measured on the small prototype at
/// 30 px/deg: 30.2 dB, where the independent model's classes agree with their own 16 draws to
/// 29.1 dB (the mean of 16 draws keeps a quarter of one draw's speckle, which bounds both); the
/// two models score 23.8 and 34.6 dB: the phase model is a choice the validation sees.
#[test]
fn the_surface_phases_expected_intensity_agrees_with_the_mean_of_draws() {
    let (design, bunny, plan) = small_prototype(30.0);
    let plan = Plan {
        methods: vec![
            "light-field/f32/phase:sample".parse().unwrap(),
            "light-field/f32/phase:surface".parse().unwrap(),
        ],
        draws: 16,
        timing_s: 0.0,
        ..plan
    };
    let report = validate::validate(&design, &bunny, &plan, |_| {}).unwrap();
    let (sample, surface) = (&report.methods[0], &report.methods[1]);
    assert_eq!((sample.phase, surface.phase), ("sample", "surface"));
    for m in [sample, surface] {
        let agree = m.draws.mean_agrees_db.unwrap();
        assert!(
            agree > 27.0,
            "{}: the mean of 16 draws agrees to {agree:.1} dB",
            m.label
        );
        assert!(
            m.subsets_agree_db > 40.0,
            "{}: {}",
            m.label,
            m.subsets_agree_db
        );
    }
    assert!(
        (sample.worst_psnr_db - surface.worst_psnr_db).abs() > 3.0,
        "sample {:.1} dB, surface {:.1} dB",
        sample.worst_psnr_db,
        surface.worst_psnr_db
    );
}

#[test]
fn a_reference_too_coarse_for_the_tolerance_is_refused() {
    let (design, bunny, plan) = small_prototype(12.0);
    let strict = Plan {
        tolerance_psnr_db: 70.0,
        ..plan.clone()
    };
    match validate::reference(&design, &bunny, &strict) {
        Err(ValidateError::NotConverged {
            converged_db,
            needed_db,
            ..
        }) => assert!(converged_db < needed_db),
        other => panic!("expected a refusal, got {:?}", other.map(|r| r.record)),
    }
    // The same sampling is enough for the default 30 dB tolerance.
    assert!(validate::reference(&design, &bunny, &plan).is_ok());
}

/// The discontinuity site finds the occluders' depth step and holds it in its crop. Fitted to
/// the prototype, the near square's corner sits on the axis over the far square, so the eye-box
/// centre sees the step through SLM pixel (1920, 1080), 120 px above the nearest 16x9 corner:
/// the crop must hold that pixel and see both depths (near, middle and far focus), where the
/// centre's crop sees the far square alone (one depth). The prototype at 515 nm, a 2 mm pupil
/// (a 140-px crop), one pupil sampling of the default.
#[test]
fn the_discontinuity_site_holds_the_occluders_depth_step() {
    let spec = DesignSpec {
        wavelength_nm: Some(vec![515.0]),
        ..DesignSpec::prototype()
    };
    let design = Design::from_spec(&spec).unwrap();
    let params = SceneParams::for_design(&design);
    let occluders = scene::fit(&scene::builtin("occluders", &params).unwrap(), &params);
    let plan = Plan {
        pupil_diameter_m: 2e-3,
        timing_s: 0.0,
        ..Plan::default()
    };
    let report = validate::validate(&design, &occluders, &plan, |_| {}).unwrap();
    let (centre, step) = (&report.sites[0], &report.sites[1]);
    assert_eq!(step.site, Site::Discontinuity);
    assert!(step.compared, "{:?}", step.why_not);
    let p = &step.pixels;
    assert!(
        (p[0]..p[0] + p[2]).contains(&1920) && (p[1]..p[1] + p[3]).contains(&1080),
        "{p:?}"
    );
    assert_eq!(centre.depths_mm.len(), 1);
    assert_eq!(step.depths_mm.len(), 3);
    // The step's three focus depths are fitted with one gain, so the candidate's images must
    // keep their brightness from depth to depth as the ideal image does: measured 29.3 dB
    // there (33.7 at the centre). Compared as focused irradiance, which falls as the focus
    // distance squared while the ideal image's radiance does not, it scored 13.4 dB, and the
    // far plane alone, focused at the same three depths at the centre, 13.4 against 33.7.
    let worst = report.methods[0]
        .tiles
        .iter()
        .filter(|t| t.site == Site::Discontinuity)
        .map(|t| t.worst_psnr_db)
        .fold(f64::INFINITY, f64::min);
    assert!(worst > 25.0, "the depth step scores {worst:.1} dB");
}

/// Radiometry (`shared/VALIDATION.md`, sec. 8): two planes of equal radiance, 300 and 600 mm
/// behind the SLM, side by side as the eye-box centre sees them through the centre crop (the
/// near one left of the crop's centre, the far one right of it). The ideal image shows them
/// equally bright; so must the paper's kernel with each sample's |a|² the radiance times the
/// projected area it covers, within 5 %. With the colour as the amplitude (Algorithm 1 as
/// printed) the far plane is dimmer by about (r_near/r_far)², a quarter. Brightness is the
/// mean over a sixth of the lit box's width on each side, a sixth in from its edges and from
/// its centre (away from the crop's vignetted rim and the planes' common edge), focused between
/// them at 450 mm (measured there: ideal 1.013, radiance 1.014, colour 0.305; focused at 300
/// and 600 mm the same within 0.002). The prototype at 515 nm, a 2 mm pupil (a 128-px crop).
#[test]
fn two_planes_of_equal_radiance_look_equally_bright_at_any_depth() {
    use holodesign::cgh::method::Method;
    use holodesign::scene::{Colours, Mesh, Scene};
    use nalgebra::{Matrix4, Vector3};
    let spec = DesignSpec {
        wavelength_nm: Some(vec![515.0]),
        ..DesignSpec::prototype()
    };
    let design = Design::from_spec(&spec).unwrap();
    let f = SlmGrid::of(&design).focal_length_m.unwrap();
    // A rectangle x0..x1 × −20..20 mm at depth z, x given as seen from the eye-box centre at
    // the SLM (scaled by (f + z)/f to depth z).
    let plane = |name: &str, z: f64, x0: f64, x1: f64| {
        let s = (f + z) / f;
        let (a, b) = (x0 * s, x1 * s);
        Mesh {
            name: name.into(),
            vertices: vec![
                Point3::new(a, -0.02, 0.0),
                Point3::new(b, -0.02, 0.0),
                Point3::new(b, 0.02, 0.0),
                Point3::new(a, 0.02, 0.0),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            colours: Colours::Uniform([0.5; 3]),
            transform: Matrix4::new_translation(&Vector3::new(0.0, 0.0, -z)),
        }
    };
    let scene = Scene {
        name: "two planes".into(),
        meshes: vec![
            plane("near", 0.3, -0.01, -0.00002),
            plane("far", 0.6, 0.00002, 0.01),
        ],
        points: Vec::new(),
    };
    let plan = Plan {
        methods: vec![
            Method::paper(),
            "light-field/f32/amplitude:colour".parse().unwrap(),
        ],
        pupil_diameter_m: 2e-3,
        sites: vec![Site::Centre],
        // One focus depth between them: both planes defocused, which keeps their brightness.
        focus_depths_m: Some(vec![0.45]),
        timing_s: 0.0,
        ..Plan::default()
    };
    let report = validate::validate(&design, &scene, &plan, |_| {}).unwrap();
    let ideal = &report.pictures.reference[0];
    // Far over near brightness of one image, in the columns the ideal image lights.
    let ratio = |image: &metrics::Image, lit: &metrics::Image| {
        let (w, h) = (lit.width(), lit.height());
        let peak = lit.data().iter().cloned().fold(0.0, f64::max);
        let on = |i: usize, j: usize| lit.data()[j * w + i] > 0.3 * peak;
        let cols: Vec<usize> = (0..w).filter(|&i| (0..h).any(|j| on(i, j))).collect();
        let rows: Vec<usize> = (0..h).filter(|&j| (0..w).any(|i| on(i, j))).collect();
        let (c0, cw) = (cols[0], cols[cols.len() - 1] + 1 - cols[0]);
        let (r0, rh) = (rows[0], rows[rows.len() - 1] + 1 - rows[0]);
        let mean = |a: usize, b: usize| {
            let mut sum = 0.0;
            let mut n = 0;
            for j in r0 + rh / 3..r0 + 2 * rh / 3 {
                for i in c0 + a * cw / 6..c0 + b * cw / 6 {
                    sum += image.data()[j * image.width() + i];
                    n += 1;
                }
            }
            sum / n as f64
        };
        mean(4, 5) / mean(1, 2)
    };
    for (d, lit) in ideal.iter().enumerate() {
        let depth = report.pictures.depths_m[d] * 1e3;
        let want = ratio(lit, lit);
        assert!(
            (want - 1.0).abs() < 0.05,
            "ideal at {depth:.0} mm: {want:.3}"
        );
        let radiance = ratio(&report.methods[0].images[0][d], lit);
        assert!(
            (radiance / want - 1.0).abs() < 0.05,
            "radiance amplitudes at {depth:.0} mm: far/near {radiance:.3}, ideal {want:.3}"
        );
        let colour = ratio(&report.methods[1].images[0][d], lit);
        eprintln!(
            "{depth:.0} mm: far/near ideal {want:.3}, radiance {radiance:.3}, colour {colour:.3}"
        );
        assert!(
            colour / want < 0.5,
            "colour amplitudes at {depth:.0} mm: far/near {colour:.3}, ideal {want:.3}"
        );
    }
}

/// The reference hologram's parts (`validate::exact`) on one point: its emitter is the
/// point's, its hologram the direct sum of eq. 1 with the cone test up to one complex factor
/// (its amplitude and random phase) at every pixel; and the same point behind an opaque
/// triangle that covers the whole crop's view is seen by no pixel, so its hologram is zero.
#[test]
fn the_reference_hologram_of_a_point_is_the_direct_sum_and_an_occluder_hides_it() {
    use holodesign::scene::Triangle;
    use holodesign::validate::exact;
    let (grid, point, l) = point_setup();
    let all = HogelRect {
        x0: 0,
        y0: 0,
        width: 256,
        height: 256,
    };
    let blank = cgh::Hologram::over(all, l, vec![Default::default(); 256 * 256]);
    let focused = PupilField::new(
        &blank,
        &Setup::new(grid, None),
        &Eye::focused_at(0.3).with_pupil_diameter(4e-3),
    )
    .unwrap()
    .focus(0.3)
    .unwrap();
    let n = focused.image.width();
    let at = exact::Viewpoint {
        centre: Point3::new(0.0, 0.0, 0.225),
        focus_depth_m: 0.3,
        grid: ideal::Grid {
            geometry: focused.geometry,
            width: n,
            height: n,
        },
    };
    let points = [PointSource {
        position: point,
        colour: [1.0; 3],
    }];
    let hologram_of = |triangles: &[Triangle]| {
        let subject = ideal::Subject {
            triangles,
            points: &points,
            far_depth_m: 0.3,
        };
        let samples = exact::samples(&subject, &at, 2.0, 0.5e-3);
        let cells = exact::Cells::new(&subject, &samples, &[(0.0, 0.0)], 4e-3, 16, &at, 0.0);
        let k = samples.len() - 1;
        assert_eq!(
            samples[k].position, point,
            "the point source is the last emitter"
        );
        (
            exact::hologram(&samples, &[k], &cells, &grid, all, l, 7),
            samples[k].power[1],
        )
    };
    let (h, power) = hologram_of(&[]);
    // |a|² of a point source: its amplitude squared times one image pixel's area at its depth
    // (the focus depth here).
    assert!((power - focused.geometry.pitch_m.powi(2)).abs() < 1e-12 * power.max(1e-30));
    let direct = cgh::direct(
        &[Emitter {
            position: point,
            amplitude: 1.0,
            phase: 0.0,
        }],
        &grid,
        all,
        l,
        true,
    );
    let factor = h.field[128 * 256 + 128] / direct.field[128 * 256 + 128];
    assert!((factor.norm() - power.sqrt()).abs() < 1e-9 * power.sqrt());
    let worst = h
        .field
        .iter()
        .zip(&direct.field)
        .map(|(a, b)| (a - b * factor).norm())
        .fold(0.0, f64::max);
    let peak = direct.field.iter().map(|v| v.norm()).fold(0.0, f64::max) * factor.norm();
    assert!(worst < 1e-9 * peak, "{worst} against {peak}");
    // An opaque triangle 100 mm in front of the point, far wider than every cell's view.
    let wall = Triangle {
        positions: [
            Point3::new(-1.0, -1.0, -0.2),
            Point3::new(1.0, -1.0, -0.2),
            Point3::new(0.0, 1.0, -0.2),
        ],
        colours: [[0.0; 3]; 3],
        id: (0, 0),
    };
    let (hidden, _) = hologram_of(&[wall]);
    assert!(hidden.field.iter().all(|v| v.norm() == 0.0));
}
