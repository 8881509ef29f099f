//! The stereograms (`holodesign::cgh::stereogram`): the FFT kernels against their direct-sum
//! twins on a few 16×16-pixel hogels, under both illuminations; and one point source, by the
//! compensated stereogram, reconstructed through the eye where the model puts it, in focus at
//! its depth and not at another, and sharper than the plain stereogram's far from the hogel
//! plane. Designs are small crops with coarse elemental sampling so that each test takes
//! seconds in a debug build.

use crate::util::{CONVERGING, check_twin, crop_design, peak_error, prototype_crop};
use holodesign::cgh::stereogram::{self, Compensation};
use holodesign::cgh::{Method, PhaseModel, SlmGrid};
use holodesign::display::{Design, DesignSpec, Illumination};
use holodesign::lightfield::{self, CameraLayout, radiometry};
use holodesign::metrics::Image;
use holodesign::pipeline;
use holodesign::reconstruct::{Eye, PupilField, Setup, View};
use holodesign::scene::{PointSource, Scene, Triangle};
use nalgebra::Point3;

/// 64×48 pixels of 8 um in 4×3 hogels of 16×16, at 532 nm.
fn small(illumination: Illumination) -> Design {
    crop_design("64x48", "4x3", illumination)
}

fn triangle(corners: [[f64; 3]; 3], colour: f32, id: u32) -> Triangle {
    Triangle {
        positions: corners.map(Point3::from),
        colours: [[colour; 3]; 3],
        id: (0, id),
    }
}

/// The FFT and the direct sum of the same plane waves agree to 1e-10 of the field's peak
/// (f64 FFTs of at most 64 points: rounding is about 1e-14 per term): on a tilted plane, a
/// nearer one partly covering it and a point, every sample with its own phase, for both
/// compensations, under a plane and a converging wave.
#[test]
fn the_fft_stereogram_equals_its_direct_sum() {
    for illumination in [Illumination::Plane, CONVERGING] {
        let d = small(illumination);
        let grid = SlmGrid::of(&d);
        let triangles = [
            triangle(
                [
                    [-4e-3, -4e-3, -30e-3],
                    [4e-3, -4e-3, -50e-3],
                    [0.0, 5e-3, -40e-3],
                ],
                0.8,
                0,
            ),
            triangle(
                [
                    [-3e-3, -1e-3, -12e-3],
                    [0.1e-3, -1e-3, -12e-3],
                    [-1e-3, 2e-3, -12e-3],
                ],
                0.5,
                1,
            ),
        ];
        let points = [PointSource {
            position: Point3::new(0.1e-3, 0.05e-3, -20e-3),
            colour: [1.0; 3],
        }];
        let views = lightfield::views(&d, CameraLayout::Stereogram, None).unwrap();
        let mut lf = lightfield::render_primitives(&triangles, &points, views);
        radiometry::weigh(&mut lf, radiometry::Amplitude::Radiance, 2);
        let hit = lf.depth.iter().filter(|z| z.is_finite()).count();
        assert!(hit > lf.len() / 2, "{hit} of {}", lf.len());
        let phases = PhaseModel::Random { seed: 11 };
        let fft = |compensation| stereogram::stereogram(&lf, &grid, 532e-9, phases, compensation);
        let plain = fft(Compensation::Plain);
        assert_eq!((plain.width, plain.height), (64, 48));
        check_twin(
            |&(_, compensation)| fft(compensation).field,
            |&(_, compensation)| {
                stereogram::stereogram_direct(&lf, &grid, 532e-9, phases, compensation).field
            },
            [Compensation::Plain, Compensation::Depth].map(|c| (illumination, c)),
            1e-10,
        );
        // The compensation changes the field (else the test above could not tell them apart).
        assert!(peak_error(&plain.field, &fft(Compensation::Depth).field) > 0.1);
    }
}

/// Through the pipeline, a tile of pixels (cutting hogels) is bit-identical to the same
/// pixels of the whole SLM's stereogram: each hogel is transformed on its own.
#[test]
fn a_tile_of_the_stereogram_is_the_same_pixels_of_the_whole() {
    let d = small(CONVERGING);
    let scene = Scene {
        name: "points".into(),
        meshes: Vec::new(),
        points: (0..5)
            .map(|k| PointSource {
                position: Point3::new(
                    k as f64 * 40e-6 - 0.1e-3,
                    30e-6,
                    -(10.0 + 7.0 * k as f64) * 1e-3,
                ),
                colour: [1.0; 3],
            })
            .collect(),
    };
    let tile = lightfield::HogelRect {
        x0: 10,
        y0: 20,
        width: 30,
        height: 20,
    };
    for label in ["stereogram", "stereogram/compensated/phase-only"] {
        let method: Method = label.parse().unwrap();
        let phases = PhaseModel::Random { seed: 3 };
        let whole = pipeline::holograms(&d, &scene, &method, phases, None).unwrap();
        let part = pipeline::holograms(&d, &scene, &method, phases, Some(tile)).unwrap();
        assert_eq!(
            part.holograms[0],
            pipeline::crop(&whole.holograms[0], tile),
            "{label}"
        );
        assert!(part.holograms[0].field.iter().any(|z| z.norm() > 0.0));
    }
}

/// The chief ray is the band's centre, and the band's edges are its first and last bins.
#[test]
fn the_chief_ray_is_the_centre_of_the_band() {
    let grid = SlmGrid::of(&small(CONVERGING));
    let l = 532e-9;
    let frame = stereogram::HogelFrame::new(&grid, (48, 0), (16, 16), (16, 16), l);
    // Toward F from the top-right hogel's centre.
    let to_focus = (Point3::new(0.0, 0.0, 0.1) - frame.centre).normalize();
    let (gx, gy) = frame.frequency(&to_focus);
    assert!(gx.abs() < 1e-6 && gy.abs() < 1e-6, "{gx} {gy}");
    assert!(frame.centre.x > 0.0 && frame.centre.y > 0.0);
    let nyquist = 1.0 / (2.0 * grid.pitch_m);
    assert_eq!(frame.nearest_bin(-nyquist, 16), Some(0));
    assert_eq!(frame.nearest_bin(nyquist * (1.0 - 1e-9), 16), Some(15));
    assert_eq!(frame.nearest_bin(nyquist, 16), None);
    assert_eq!(frame.nearest_bin(0.0, 16), Some(8));
    assert!((frame.bin_frequency(8, 16) - nyquist / 16.0).abs() < 1e-9 * nyquist);
}

/// The brightest pixel of an image and the fraction of its light there.
fn peak(image: &Image) -> ((usize, usize), f64) {
    let w = image.width();
    let k = image
        .data()
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    ((k % w, k / w), image.max() / image.sum())
}

/// What a one-point test measures: the spot at the point's depth (its peak pixel against the
/// point's predicted pixel, its peak fraction), at another depth, and the plain stereogram's.
struct PointReport {
    offset_px: (f64, f64),
    focused: f64,
    elsewhere: f64,
    plain: f64,
}

fn one_point(design: &Design, q: Point3<f64>, setup: Setup, other_depth_m: f64) -> PointReport {
    let scene = Scene {
        name: "one point".into(),
        meshes: Vec::new(),
        points: vec![PointSource {
            position: q,
            colour: [1.0; 3],
        }],
    };
    let phases = PhaseModel::Random { seed: 5 };
    let depth = -q.z;
    let eye = Eye::focused_at(depth).with_pupil_diameter(4e-3);
    let field = |label: &str| {
        let method: Method = label.parse().unwrap();
        let computed = pipeline::holograms(design, &scene, &method, phases, None).unwrap();
        PupilField::new(&computed.holograms[0], &setup, &eye).unwrap()
    };
    let compensated = field("stereogram/compensated");
    let focused: View = compensated.focus(depth).unwrap();
    let ((i, j), fraction) = peak(&focused.image);
    let (pi, pj) = focused.geometry.pixel_of(q.x, q.y);
    let elsewhere = peak(&compensated.focus(other_depth_m).unwrap().image).1;
    let plain = peak(&field("stereogram").focus(depth).unwrap().image).1;
    PointReport {
        offset_px: (i as f64 - pi, j as f64 - pj),
        focused: fraction,
        elsewhere,
        plain,
    }
}

fn check(report: &PointReport, what: &str) {
    let PointReport {
        offset_px: (dx, dy),
        focused,
        elsewhere,
        plain,
    } = *report;
    eprintln!(
        "{what}: peak {dx:+.2}, {dy:+.2} px from the prediction; peak fraction {focused:.4} at its depth, {elsewhere:.5} at the other, plain stereogram {plain:.5}"
    );
    assert!(
        dx.abs() <= 2.0 && dy.abs() <= 2.0,
        "{what}: the spot is ({dx:.2}, {dy:.2}) px from where the point is"
    );
    assert!(
        focused > 5.0 * elsewhere,
        "{what}: not in focus at its depth ({focused} against {elsewhere})"
    );
    assert!(
        focused > 3.0 * plain,
        "{what}: the compensated stereogram is no sharper than the plain one ({focused} against {plain})"
    );
}

/// Plane wave: 128×128 pixels of 8 um (1 mm, 8×8 hogels of 16 pixels, 128 um), a point 60 mm
/// behind the SLM, off the axis, a 4 mm pupil 40 mm in front: the pupil sees the point through
/// the whole SLM. Compensated, the hogels add coherently (spot λz/1 mm = 32 um); plain, each
/// hogel is a beam of its own width along its pixel's direction (±2.1 mrad, ±125 um at 60
/// mm). (Not at 31 mm: there the hogel pitch over the depth equals the 4.2 mrad pixel pitch
/// and the plain stereogram's pixel rays from every hogel meet at one point of the hogel grid,
/// the nearest to the point's: measured sharp, 40 um from where the point is.)
#[test]
fn a_point_by_the_compensated_stereogram_focuses_where_it_is_plane_wave() {
    let design = Design::from_spec(&DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("128x128".into()),
        wavelength_nm: Some(vec![532.0]),
        illumination: Some("plane".into()),
        hogels: Some("8x8".into()),
        depth_range_mm: Some(vec![5.0, 100.0]),
        angular_sampling_ppd: Some(4.0),
        ..DesignSpec::default()
    })
    .unwrap();
    let setup = Setup::new(SlmGrid::of(&design), Some(0.04));
    let q = Point3::new(40e-6, -24e-6, -0.06);
    check(&one_point(&design, q, setup, 0.02), "plane wave");
}

/// Converging wave: 256×256 pixels of 11.22 um (2.9 mm, 16×16 hogels of 180 um), d_F = 225 mm
/// with the pupil at the focus, a point 300 mm behind, off the axis: its footprint on the SLM
/// (2.3 mm) lies inside it. Every hogel's band is centred on its chief ray; compensated, the
/// spot is λz/2.3 mm = 67 um; plain, a hogel's beam alone diffracts to λz/w_h = 0.9 mm.
#[test]
fn a_point_by_the_compensated_stereogram_focuses_where_it_is_converging_wave() {
    let design = prototype_crop();
    let setup = Setup::new(SlmGrid::of(&design), None);
    let q = Point3::new(150e-6, -100e-6, -0.3);
    check(&one_point(&design, q, setup, 0.1), "converging wave");
}
