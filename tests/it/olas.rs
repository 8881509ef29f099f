//! The overlap-add stereogram (`holodesign::cgh::olas`): the FFT form against its direct-sum
//! twin under both illuminations, one window per pixel being the stereogram exactly, a tile
//! being the crop of the whole, the brightness kept whatever the hop, and one point
//! reconstructed where it is. Designs are small crops (64×48 pixels, 16-pixel hogels) with
//! coarse elemental sampling so that each test takes seconds in a debug build.

use crate::util::{CONVERGING, check_twin, crop_design, peak_error, prototype_crop};
use holodesign::cgh::method::Hop;
use holodesign::cgh::olas;
use holodesign::cgh::{Method, PhaseModel, SlmGrid};
use holodesign::display::{Design, Illumination};
use holodesign::lightfield::HogelRect;
use holodesign::metrics::Image;
use holodesign::pipeline;
use holodesign::reconstruct::{Eye, PupilField, Setup};
use holodesign::scene::{Colours, Mesh, PointSource, Scene};
use nalgebra::{Matrix4, Point3};

/// 64×48 pixels of 8 um in 4×3 hogels of 16×16, at 532 nm.
fn small(illumination: Illumination) -> Design {
    crop_design("64x48", "4x3", illumination)
}

/// A tilted plane, a nearer triangle partly covering it, and a point.
fn scene() -> Scene {
    let vertices = [
        [-4e-3, -4e-3, -30e-3],
        [4e-3, -4e-3, -50e-3],
        [0.0, 5e-3, -40e-3],
        [-3e-3, -1e-3, -12e-3],
        [0.1e-3, -1e-3, -12e-3],
        [-1e-3, 2e-3, -12e-3],
    ];
    let mesh = Mesh {
        name: "two".into(),
        vertices: vertices.into_iter().map(Point3::from).collect(),
        triangles: vec![[0, 1, 2], [3, 4, 5]],
        colours: Colours::PerFace(vec![[0.8; 3], [0.5; 3]]),
        transform: Matrix4::identity(),
    };
    Scene {
        name: "olas".into(),
        meshes: vec![mesh],
        points: vec![PointSource {
            position: Point3::new(0.1e-3, 0.05e-3, -20e-3),
            colour: [1.0; 3],
        }],
    }
}

/// The FFT and the direct sum of the same windowed plane waves agree to 1e-10 of the peak
/// (f64 FFTs of at most 64 points: rounding is about 1e-14 per term), at hops of 4 and 8
/// pixels (4 and 2 windows per pixel and axis), over the whole SLM and over a tile that cuts
/// windows, under a plane and a converging wave.
#[test]
fn the_fft_olas_equals_its_direct_sum() {
    let tile = HogelRect {
        x0: 10,
        y0: 7,
        width: 30,
        height: 20,
    };
    for illumination in [Illumination::Plane, CONVERGING] {
        let d = small(illumination);
        let grid = SlmGrid::of(&d);
        for label in ["olas/hop:4", "olas/hop:8"] {
            let method: Method = label.parse().unwrap();
            let rendered = pipeline::render(&d, &scene(), &method, None).unwrap();
            let lf = &rendered.light_field;
            assert_eq!(Some(Hop::Px(lf.views.hogel_px.x)), method.hop);
            let phases = PhaseModel::Random { seed: 11 };
            // (method, illumination, tile, depth-scaled)
            let cases = [(None, false), (Some(tile), false), (Some(tile), true)]
                .map(|(within, scaled)| (label, illumination, within, scaled));
            check_twin(
                |&(_, _, within, scaled)| {
                    olas::olas(lf, &grid, 532e-9, phases, (16, 16), within, scaled).field
                },
                |&(_, _, within, scaled)| {
                    olas::olas_direct(lf, &grid, 532e-9, phases, (16, 16), within, scaled).field
                },
                cases,
                1e-10,
            );
        }
    }
}

/// With the hop equal to the hogel every pixel lies in one window, whose weight the
/// normalisation divides out: OLAS is the stereogram, to rounding.
#[test]
fn olas_with_one_window_per_pixel_is_the_stereogram() {
    let phases = PhaseModel::Random { seed: 2 };
    let run = |illumination: Illumination, label: &str| {
        let m: Method = label.parse().unwrap();
        pipeline::holograms(&small(illumination), &scene(), &m, phases, None)
            .unwrap()
            .holograms
            .remove(0)
    };
    check_twin(
        |&illumination| run(illumination, "olas/hop:16").field,
        |&illumination| run(illumination, "stereogram").field,
        [Illumination::Plane, CONVERGING],
        1e-12,
    );
    for illumination in [Illumination::Plane, CONVERGING] {
        let run = |label: &str| run(illumination, label);
        // And it is not the stereogram with overlapping windows.
        let err = peak_error(&run("olas/hop:4").field, &run("stereogram").field);
        assert!(err > 0.1, "{illumination:?}: {err:e}");
        // A hop as a fraction of the 16-px hogel is that many pixels, bit for bit.
        assert_eq!(run("olas/hop:w/4").field, run("olas/hop:4").field);
        assert_eq!(run("olas/hop:w/1").field, run("olas/hop:16").field);
    }
}

/// Through the pipeline, a tile of pixels is bit-identical to the same pixels of the whole
/// SLM's OLAS: the tile's views are every cell whose window touches it, and the windows'
/// normalisation is the whole SLM's.
#[test]
fn a_tile_of_olas_is_the_same_pixels_of_the_whole() {
    let d = small(CONVERGING);
    let tile = HogelRect {
        x0: 10,
        y0: 20,
        width: 30,
        height: 20,
    };
    for label in ["olas/hop:4", "olas/hop:8/phase-only"] {
        let method: Method = label.parse().unwrap();
        let phases = PhaseModel::Random { seed: 3 };
        let whole = pipeline::holograms(&d, &scene(), &method, phases, None).unwrap();
        let part = pipeline::holograms(&d, &scene(), &method, phases, Some(tile)).unwrap();
        assert_eq!(
            part.holograms[0],
            pipeline::crop(&whole.holograms[0], tile),
            "{label}"
        );
        assert!(part.holograms[0].field.iter().any(|z| z.norm() > 0.0));
    }
}

/// A whole frame streamed in strips of hogel rows ([`pipeline::frame_within`], a budget that
/// takes one hogel row per strip) is, row for row, the frame computed at once: OLAS's strips
/// render the cells whose windows reach into them, the stereogram's only their own hogels.
#[test]
fn a_frame_streamed_in_strips_is_the_frame_computed_whole() {
    let d = small(CONVERGING);
    let phases = PhaseModel::Random { seed: 4 };
    for label in ["olas/hop:4", "stereogram", "light-field/f32"] {
        let m: Method = label.parse().unwrap();
        let whole = pipeline::holograms(&d, &scene(), &m, phases, None).unwrap();
        // A budget below one hogel row's light field: one row per strip.
        let strips = pipeline::strips_within(&d, &m, 1).unwrap();
        assert_eq!(strips.len(), 3, "{label}");
        let mut rows = Vec::new();
        let cost = pipeline::frame_within(&d, &scene(), &m, phases, 1, |strip, holograms| {
            assert_eq!((strip.width, strip.height), (64, 16));
            rows.extend_from_slice(&holograms[0].field);
            Ok::<(), pipeline::PipelineError>(())
        })
        .unwrap();
        assert_eq!(cost.strips, 3);
        assert_eq!(rows, whole.holograms[0].field, "{label}");
        // The whole SLM in one strip when the budget allows.
        assert_eq!(pipeline::strips(&d, &m).unwrap().len(), 1);
    }
}

/// A hop that does not fit the hogel is refused with the hop and the hogel named.
#[test]
fn a_hop_that_does_not_fit_the_hogel_is_refused() {
    let d = small(Illumination::Plane);
    // 5 and 32 do not divide 16; 1 does, but 16 − 1 is odd: a window of 16 pixels cannot be
    // centred on a one-pixel cell.
    for label in ["olas/hop:5", "olas/hop:32", "olas/hop:1"] {
        let m: Method = label.parse().unwrap();
        let err = pipeline::holograms(&d, &scene(), &m, PhaseModel::Zero, None);
        let text = err.unwrap_err().to_string();
        assert!(
            text.contains(&label[5..]) && text.contains("16x16 px hogel"),
            "{text}"
        );
    }
    // As fractions of the hogel: 16/5 is no whole number of pixels; 16/16 is the one pixel.
    for (label, says) in [
        ("olas/hop:w/5", "hop:w/5 (not a whole number of pixels)"),
        ("olas/hop:w/16", "hop:w/16 (1 px)"),
    ] {
        let m: Method = label.parse().unwrap();
        let err = pipeline::holograms(&d, &scene(), &m, PhaseModel::Zero, None);
        let text = err.unwrap_err().to_string();
        assert!(
            text.contains(says) && text.contains("16x16 px hogel"),
            "{text}"
        );
    }
}

/// The mean intensity of a diffuse scene does not depend on the hop: the views' phases are
/// independent (each view's rays meet other surface points), so the windows add in power and
/// their squares are divided out. Within 15 % (the speckle of 3,072 pixels of a few
/// independent patterns each); the un-normalised sum (weights t without the root of Σt²)
/// would be 2.25× brighter at hop 4. Surfaces only: a point source is one point with one
/// phase in every view, so its windows add coherently and it brightens with the overlap
/// (measured 2.3× at hop 2 with the point in the scene).
#[test]
fn olas_is_as_bright_as_the_stereogram_at_every_hop() {
    let d = small(Illumination::Plane);
    let phases = PhaseModel::Random { seed: 9 };
    let surfaces = Scene {
        points: Vec::new(),
        ..scene()
    };
    let power = |label: &str| {
        let m: Method = label.parse().unwrap();
        let h = pipeline::holograms(&d, &surfaces, &m, phases, None).unwrap();
        let f = &h.holograms[0].field;
        f.iter().map(|z| z.norm_sqr()).sum::<f64>() / f.len() as f64
    };
    let reference = power("stereogram");
    for label in ["olas/hop:8", "olas/hop:4", "olas/hop:2"] {
        let ratio = power(label) / reference;
        eprintln!("{label}: mean intensity {ratio:.3} of the stereogram's");
        assert!((ratio - 1.0).abs() < 0.15, "{label}: {ratio}");
    }
}

/// The centroid of an image's light, (column, row), and the radius of gyration about it.
fn centroid(image: &Image) -> ((f64, f64), f64) {
    let w = image.width();
    let total = image.sum();
    let (mut x, mut y, mut xx) = (0.0, 0.0, 0.0);
    for (k, &v) in image.data().iter().enumerate() {
        let (i, j) = ((k % w) as f64, (k / w) as f64);
        x += v * i;
        y += v * j;
        xx += v * (i * i + j * j);
    }
    let (x, y) = (x / total, y / total);
    ((x, y), (xx / total - x * x - y * y).sqrt())
}

/// One point, off the axis, behind a converging wave's SLM (the prototype's optics, cropped
/// to 256×256 pixels of 11.22 um in 16×16 hogels): OLAS's reconstruction, the eye focused at
/// the point, is centred within 2 image pixels of where the point is (measured 0.35 px off,
/// the spot's radius of gyration 24 px); the stereogram's centre, from 16× fewer views, lies
/// 5.7 px off (measured, not asserted). The band about each window's chief ray is what puts it there: without the chief wave
/// each window's light would leave along −z and land 0.15 mm × 300/225 off per 0.15 mm of the
/// window's offset from the axis, spreading the spot over the SLM's width.
#[test]
fn a_point_by_olas_lands_where_it_is() {
    let design = prototype_crop();
    let setup = Setup::new(SlmGrid::of(&design), None);
    let q = Point3::new(150e-6, -100e-6, -0.3);
    let scene = Scene {
        name: "one point".into(),
        meshes: Vec::new(),
        points: vec![PointSource {
            position: q,
            colour: [1.0; 3],
        }],
    };
    let eye = Eye::focused_at(0.3).with_pupil_diameter(4e-3);
    for label in ["olas/hop:4", "olas/hop:8", "stereogram"] {
        let m: Method = label.parse().unwrap();
        let h =
            pipeline::holograms(&design, &scene, &m, PhaseModel::Random { seed: 5 }, None).unwrap();
        let view = PupilField::new(&h.holograms[0], &setup, &eye)
            .unwrap()
            .focus(0.3)
            .unwrap();
        let ((i, j), radius) = centroid(&view.image);
        let (pi, pj) = view.geometry.pixel_of(q.x, q.y);
        let (dx, dy) = (i - pi, j - pj);
        eprintln!("{label}: centred {dx:+.2}, {dy:+.2} px from the point, radius {radius:.1} px");
        if label != "stereogram" {
            assert!(dx.abs() <= 2.0 && dy.abs() <= 2.0, "{label}: ({dx}, {dy})");
        }
    }
}
