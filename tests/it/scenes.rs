//! The scene library: every built-in scene is valid and lies in its design's viewing volume;
//! Fig. 11's spring spans 0.9–2.1·d_min; OBJ files round-trip and malformed ones are refused
//! as `file:line`; `fit` fills the volume without leaving it.

use std::path::Path;

use crate::util::rel;
use holodesign::display::{Design, DesignSpec};
use holodesign::scene::{
    self, BUILTIN_NAMES, Bounds, Colours, DEFAULT_OBJ_COLOUR, FIT_MARGIN, Mesh, PlaneSpec,
    PointQuad, Scene, SceneError, SceneParams, SpringSpec, ViewingVolume,
};
use nalgebra::{Matrix4, Point3, Vector2};
use proptest::prelude::*;

const MM: f64 = 1e-3;

fn design(spec: DesignSpec) -> Design {
    Design::from_spec(&spec).expect("valid design")
}

/// Sec. 7.3's SLM: 1080p, 8 um, 532 nm, plane wave, 16×9 hogels of 0.96 mm, 10–1000 mm.
fn paper_1080p() -> Design {
    design(DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("1920x1080".into()),
        wavelength_nm: Some(vec![532.0]),
        ..DesignSpec::default()
    })
}

/// The same SLM under a converging wave (the shortest d_F for a 10 mm eye box, about 150 mm).
fn spherical_1080p() -> Design {
    design(DesignSpec {
        illumination: Some("spherical".into()),
        ..DesignSpec {
            pitch_um: Some(8.0),
            resolution: Some("1920x1080".into()),
            wavelength_nm: Some(vec![532.0]),
            ..DesignSpec::default()
        }
    })
}

/// The paper's prototype: RGB, an eyepiece (so a virtual SLM lit by a converging wave).
fn prototype() -> Design {
    design(DesignSpec::prototype())
}

fn designs() -> Vec<(&'static str, SceneParams)> {
    vec![
        ("1080p plane", SceneParams::for_design(&paper_1080p())),
        (
            "1080p spherical",
            SceneParams::for_design(&spherical_1080p()),
        ),
        ("prototype", SceneParams::for_design(&prototype())),
    ]
}

fn world_points(scene: &Scene) -> Vec<Point3<f64>> {
    scene.triangles().iter().flat_map(|t| t.positions).collect()
}

/// Sec. 7.3 / Fig. 11 with eq. 10: "a spring that spans between 0.9·d_min (13mm) and
/// 2.1·d_min (30mm)", d_min = 14.4 mm for 8 um, 532 nm and a 0.96 mm hogel (NOTES.md).
/// Tolerance: the paper's rounding (0.05 mm on d_min, 0.5 mm on the whole millimetres).
#[test]
fn fig11_spring_spans_13_to_30_mm_for_the_1080p_slm() {
    let params = SceneParams::for_design(&paper_1080p());
    assert!(
        (params.d_min_m / MM - 14.4).abs() < 0.05,
        "{}",
        params.d_min_m
    );
    let spring = scene::spring(&params, &SpringSpec::default());
    let [near, far] = spring.bounds().unwrap().depth_range();
    assert!((near / MM - 13.0).abs() < 0.5, "near {near}");
    assert!((far / MM - 30.0).abs() < 0.5, "far {far}");
}

#[test]
fn for_design_takes_the_effective_slm_and_the_longest_wavelength() {
    let p = SceneParams::for_design(&paper_1080p());
    assert!(rel(p.slm_width_m, 15.36 * MM) < 1e-12);
    assert!(rel(p.slm_height_m, 8.64 * MM) < 1e-12);
    assert_eq!([p.depth_near_m, p.depth_far_m], [10.0 * MM, 1000.0 * MM]);
    assert_eq!(p.focal_length_m, None);

    // The prototype's virtual SLM is 3× the 3.74 um GAEA: 3840 × 11.22 um; its 240 px hogels
    // at 642 nm give d_min = 2.6928 mm / (2·tan(asin(0.642/22.44))).
    let p = SceneParams::for_design(&prototype());
    assert!(rel(p.slm_width_m, 3840.0 * 11.22e-6) < 1e-9);
    let s: f64 = 0.642 / 22.44;
    let d_min = 240.0 * 11.22e-6 / (2.0 * s.asin().tan());
    assert!(rel(p.d_min_m, d_min) < 1e-9, "{} vs {d_min}", p.d_min_m);
    assert!(rel(p.focal_length_m.unwrap(), 0.225) < 1e-9);
}

#[test]
fn every_builtin_builds_valid_and_lies_in_its_volume() {
    for (label, params) in designs() {
        let volume = params.viewing_volume();
        for &name in BUILTIN_NAMES {
            let scene = scene::builtin(name, &params).unwrap();
            let what = format!("{name} for {label}");
            assert_eq!(scene.name, name);
            assert!(scene.triangle_count() > 0, "{what} is empty");
            scene.check().unwrap_or_else(|e| panic!("{what}: {e}"));
            for t in scene.triangles() {
                for c in t.colours.iter().flatten() {
                    assert!((0.0..=1.0).contains(c), "{what}: colour {c}");
                }
            }
            let points = world_points(&scene);
            if name == "spring" {
                // Fig. 11's depths, whatever the depth range; laterally inside the SLM.
                let [lo, hi] = [0.9 * params.d_min_m, 2.1 * params.d_min_m];
                for p in &points {
                    let d = -p.z;
                    assert!(
                        d >= lo * (1.0 - 1e-9) && d <= hi * (1.0 + 1e-9),
                        "{what}: {d}"
                    );
                    assert!(p.x.abs() <= params.slm_width_m / 2.0, "{what}: {p}");
                    assert!(p.y.abs() <= params.slm_height_m / 2.0, "{what}: {p}");
                }
            } else {
                for p in &points {
                    assert!(volume.contains(p, 1e-9), "{what}: {p} outside {volume:?}");
                }
            }
        }
    }
}

#[test]
fn spring_touches_both_of_its_depths_and_is_a_tube_around_the_axis() {
    for (label, params) in designs() {
        let spring = scene::spring(&params, &SpringSpec::default());
        let [near, far] = spring.bounds().unwrap().depth_range();
        assert!(
            rel(near, 0.9 * params.d_min_m) < 1e-9,
            "{label}: near {near}"
        );
        assert!(rel(far, 2.1 * params.d_min_m) < 1e-9, "{label}: far {far}");
        // Every surface point is within the tube's radius of the helix radius from the axis.
        let short = params.slm_width_m.min(params.slm_height_m);
        for p in world_points(&spring) {
            let r = p.x.hypot(p.y);
            assert!(r <= 0.35 * short * (1.0 + 1e-9), "{label}: {r}");
            assert!(r >= 0.25 * short * (1.0 - 1e-9), "{label}: {r}");
        }
        // The colour changes along the helix.
        let Colours::PerVertex(c) = &spring.meshes[0].colours else {
            panic!("per-vertex colours")
        };
        assert_ne!(c.first(), c.last());
        assert_eq!(spring.triangle_count(), 4632);
    }
}

#[test]
fn points_at_places_two_triangle_squares_facing_the_eye() {
    let quads = [
        (1.0 * MM, -2.0 * MM, 50.0 * MM, 0.02 * MM),
        (0.0, 0.0, 0.3, 1e-5),
    ];
    let from_tuples = scene::points_at(&quads);
    let from_structs = scene::points_at(&quads.map(PointQuad::from));
    assert_eq!(from_tuples, from_structs);
    assert_eq!(from_tuples.meshes.len(), 2);
    for (mesh, &(x, y, depth, size)) in from_tuples.meshes.iter().zip(&quads) {
        let one = Scene::single("one", mesh.clone());
        assert_eq!(one.triangle_count(), 2);
        let b = one.bounds().unwrap();
        assert!((b.centre() - Point3::new(x, y, -depth)).norm() < 1e-15);
        assert!((b.size().x - size).abs() < 1e-15 && (b.size().y - size).abs() < 1e-15);
        assert_eq!(b.size().z, 0.0);
        for t in one.triangles() {
            let [a, b, c] = t.positions;
            assert!(
                (b - a).cross(&(c - a)).z > 0.0,
                "counter-clockwise seen from the eye"
            );
        }
    }
}

#[test]
fn default_points_spread_over_the_depth_range_at_a_thousandth_of_the_width() {
    let params = SceneParams::for_design(&paper_1080p());
    let points = scene::points(&params);
    assert_eq!(points.meshes.len(), 5);
    let mut depths = Vec::new();
    for mesh in &points.meshes {
        let b = Scene::single("p", mesh.clone()).bounds().unwrap();
        assert!(rel(b.size().x, params.slm_width_m / 1000.0) < 1e-9);
        depths.push(-b.centre().z);
    }
    depths.sort_by(f64::total_cmp);
    // 10–1000 mm on a logarithmic scale: 15.8, 39.8, 100, 251, 631 mm.
    for (d, expected) in depths.iter().zip([15.85, 39.81, 100.0, 251.19, 630.96]) {
        assert!((d / MM - expected).abs() < 0.01, "{d}");
    }
}

fn field_at(params: &SceneParams, depth: f64) -> Vector2<f64> {
    params.field_half_extent_m(depth) * 2.0
}

#[test]
fn default_plane_fills_the_field_at_mid_depth() {
    for (label, params) in designs() {
        let plane = scene::plane(&params, &PlaneSpec::default());
        let b = plane.bounds().unwrap();
        let mid = (params.depth_near_m + params.depth_far_m) / 2.0;
        assert!(rel(-b.centre().z, mid) < 1e-12, "{label}");
        let field = field_at(&params, mid);
        assert!(rel(b.size().x, field.x) < 1e-12 && rel(b.size().y, field.y) < 1e-12);
        assert!(plane.triangle_count() >= 1000, "{}", plane.triangle_count());
        let Colours::PerFace(c) = &plane.meshes[0].colours else {
            panic!("a checkerboard has a colour per face")
        };
        assert!(c.contains(&scene::CHECKER_COLOURS[0]));
        assert!(c.contains(&scene::CHECKER_COLOURS[1]));
    }
}

#[test]
fn tilted_plane_turns_about_y_and_stays_in_the_volume() {
    for (label, params) in designs() {
        let volume = params.viewing_volume();
        for tilt_deg in [-60.0f64, -10.0, 5.0, 30.0, 80.0] {
            let spec = PlaneSpec {
                tilt_rad: tilt_deg.to_radians(),
                ..PlaneSpec::default()
            };
            let plane = scene::plane(&params, &spec);
            let b = plane.bounds().unwrap();
            assert!(b.size().z > 0.0);
            for p in world_points(&plane) {
                assert!(volume.contains(&p, 1e-9), "{label} {tilt_deg}°: {p}");
            }
            // The +x edge recedes for a positive tilt.
            let far_x = world_points(&plane)
                .into_iter()
                .min_by(|a, b| a.z.total_cmp(&b.z))
                .unwrap()
                .x;
            assert_eq!(far_x > 0.0, tilt_deg > 0.0, "{label} {tilt_deg}°");
            // Tilting keeps the height where the depth range allows it.
            assert!(b.size().y > 0.0);
        }
    }
}

#[test]
fn smooth_plane_has_vertex_colours_and_a_given_size_and_depth() {
    let params = SceneParams::for_design(&paper_1080p());
    let spec = PlaneSpec {
        depth_m: Some(0.2),
        size_m: Some(Vector2::new(4.0 * MM, 3.0 * MM)),
        pattern: scene::Pattern::Smooth {
            periods_across: 3.0,
        },
        ..PlaneSpec::default()
    };
    let plane = scene::plane(&params, &spec);
    plane.check().unwrap();
    let b = plane.bounds().unwrap();
    assert!(rel(b.size().x, 4.0 * MM) < 1e-12 && rel(b.size().y, 3.0 * MM) < 1e-12);
    assert!(rel(-b.centre().z, 0.2) < 1e-12);
    assert!(matches!(plane.meshes[0].colours, Colours::PerVertex(_)));
}

#[test]
fn occluders_put_a_near_square_over_part_of_a_far_one() {
    for (label, params) in designs() {
        let scene = scene::occluders(&params);
        let bounds: Vec<Bounds> = scene
            .meshes
            .iter()
            .map(|m| Scene::single("m", m.clone()).bounds().unwrap())
            .collect();
        let (far, near) = (bounds[0], bounds[1]);
        assert!(
            -near.centre().z < -far.centre().z,
            "{label}: near is nearer"
        );
        // Seen along the axis the near square covers a quarter of the far one.
        let overlap = |a: f64, b: f64, c: f64, d: f64| (b.min(d) - a.max(c)).max(0.0);
        let ox = overlap(near.min.x, near.max.x, far.min.x, far.max.x);
        let oy = overlap(near.min.y, near.max.y, far.min.y, far.max.y);
        let far_area = far.size().x * far.size().y;
        assert!(rel(ox * oy, far_area / 4.0) < 1e-9, "{label}");
        let colour = |m: &Mesh| match m.colours {
            Colours::Uniform(c) => c,
            _ => panic!("uniform"),
        };
        let (a, b) = (colour(&scene.meshes[0]), colour(&scene.meshes[1]));
        assert!((0..3).all(|k| (a[k] - b[k]).abs() > 0.3), "{a:?} vs {b:?}");
    }
}

#[test]
fn bunny_is_the_bundled_obj_fitted_into_the_volume() {
    for (label, params) in designs() {
        let bunny = scene::bunny(&params);
        assert!((2000..6000).contains(&bunny.triangle_count()), "{label}");
        assert!(matches!(bunny.meshes[0].colours, Colours::PerVertex(_)));
        let b = bunny.bounds().unwrap();
        let inner = params.viewing_volume().shrunk(FIT_MARGIN);
        assert!(slack(&b, &inner).iter().all(|&s| s >= -1e-9), "{label}");
    }
}

#[test]
fn an_unknown_scene_names_the_built_ins() {
    let params = SceneParams::for_design(&paper_1080p());
    let err = scene::builtin("teapot", &params).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("'teapot'"), "{msg}");
    for name in BUILTIN_NAMES {
        assert!(msg.contains(name), "{msg}");
    }
    assert!(msg.contains(".obj"), "{msg}");
}

// ---------------------------------------------------------------------------------------------
// OBJ files

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_triangle_round_trips_through_an_obj_file() {
    let mesh = Mesh {
        name: "tri".into(),
        vertices: vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.5e-3, 0.0, -0.25),
            Point3::new(0.0, 2e-3, -0.125),
        ],
        triangles: vec![[0, 1, 2]],
        colours: Colours::PerVertex(vec![[1.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.25]]),
        transform: Matrix4::new_translation(&nalgebra::Vector3::new(1e-3, 0.0, -0.5)),
    };
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "tri.obj", &scene::write_obj(&mesh, "a test"));
    let loaded = scene::load_obj(&path).unwrap();
    assert_eq!(loaded.name, "tri");
    let (a, b) = (
        Scene::single("a", mesh).triangles(),
        Scene::single("b", loaded).triangles(),
    );
    assert_eq!(a.len(), b.len());
    for (s, t) in a.iter().zip(&b) {
        for k in 0..3 {
            assert!(
                (s.positions[k] - t.positions[k]).norm() < 1e-7,
                "f32 precision"
            );
            assert_eq!(s.colours[k], t.colours[k]);
        }
    }
}

#[test]
fn obj_polygons_are_triangulated_and_objects_merged() {
    let text = "\
# a quad and a pentagon in two objects, no colours
o quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
f 1 2 3 4
o pentagon
v 0 0 -1
v 1 0 -1
v 1.3 0.6 -1
v 0.5 1 -1
v -0.3 0.6 -1
f -5/ -4 -3 -2 -1
l 1 5
";
    let mesh = scene::parse_obj(text, "shapes.obj").unwrap();
    assert_eq!(mesh.triangles.len(), 2 + 3);
    assert_eq!(mesh.colours, Colours::Uniform(DEFAULT_OBJ_COLOUR));
    mesh.check().unwrap();
}

/// Parse `text` as `bad.obj` and return the message, which must start `bad.obj:<line>: `.
fn refused(text: &str, line: usize) -> String {
    let err = scene::parse_obj(text, "bad.obj").unwrap_err();
    assert!(matches!(err, SceneError::Malformed { .. }), "{err:?}");
    let msg = err.to_string();
    let prefix = format!("bad.obj:{line}: ");
    assert!(msg.starts_with(&prefix), "expected {prefix}…, got {msg}");
    msg
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

#[test]
fn malformed_obj_lines_are_refused_with_file_and_line() {
    let cases: &[(&str, usize, &str)] = &[
        ("v 1 2\n", 1, "found 2 numbers"),
        ("v 0 0 0\nv 1 x 3\n", 2, "'x' is not a number"),
        ("v 1 2 3 4 5\n", 1, "found 5 numbers"),
        ("v 1 2 3 nan\n", 1, "not a finite"),
        ("v 1 2 3 0\n", 1, "weight"),
        ("v 1 2 3 # note\n", 1, "comment"),
        ("v 1 2 3 1.5 0 0\n", 1, "outside [0, 1]"),
        ("v 0 0 0 1 1 1\nv 1 0 0\n", 2, "line 1"),
        ("vn 1 2\n", 1, "a normal needs 3"),
        ("vt 1\n", 1, "texture coordinate needs 2 or 3"),
        (&format!("{TRIANGLE}f 1 2\n"), 4, "at least 3"),
        (
            &format!("{TRIANGLE}f 1 2 9\n"),
            4,
            "vertex 9 does not exist: the file defines 3",
        ),
        (&format!("{TRIANGLE}f 0 1 2\n"), 4, "index 0"),
        (
            &format!("{TRIANGLE}f 1 2 -4\n"),
            4,
            "relative vertex index -4",
        ),
        (
            &format!("{TRIANGLE}f 1 a 2\n"),
            4,
            "'a' is not a vertex reference",
        ),
        (
            &format!("{TRIANGLE}f 1/1 2/1 3/1\n"),
            4,
            "texture coordinate 1 does not exist",
        ),
        (
            &format!("{TRIANGLE}f 1//2 2//2 3//2\n"),
            4,
            "normal 2 does not exist",
        ),
        (
            &format!("{TRIANGLE}f 1/2/3/4 2 3\n"),
            4,
            "not a vertex reference",
        ),
        (
            &format!("# ok\n\n{TRIANGLE}f 1 2 3\nf 1 2 3.5\n"),
            7,
            "'3.5'",
        ),
    ];
    for (text, line, says) in cases {
        let msg = refused(text, *line);
        assert!(msg.contains(says), "{text:?}: {msg}");
    }
}

#[test]
fn a_relative_index_counts_from_the_vertices_above_and_a_forward_one_from_the_file() {
    // Relative indices see only the vertices above; absolute ones may point forward.
    scene::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n", "ok.obj").unwrap();
    scene::parse_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "ok.obj").unwrap();
    refused("f -1 -2 -3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", 1);
}

#[test]
fn empty_and_missing_obj_files_are_errors_that_name_them() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("empty.obj", ""),
        ("points.obj", "v 0 0 0\nv 1 1 1\n# only\n"),
    ] {
        let path = write(dir.path(), name, text);
        let err = scene::load_obj(&path).unwrap_err();
        assert!(matches!(err, SceneError::Empty { .. }), "{err:?}");
        let msg = err.to_string();
        assert!(msg.contains(name) && msg.contains("no faces"), "{msg}");
    }
    let missing = dir.path().join("nowhere.obj");
    let err = scene::load_obj(&missing).unwrap_err();
    assert!(matches!(err, SceneError::Read { .. }), "{err:?}");
    assert!(err.to_string().contains("nowhere.obj"), "{err}");
}

// ---------------------------------------------------------------------------------------------
// fit

/// How far inside each side of `volume` the box lies, relative to the volume's far depth:
/// near, far, then x and y at the box's nearest depth (where the frustum is narrowest).
fn slack(b: &Bounds, volume: &ViewingVolume) -> [f64; 4] {
    let [near, far] = b.depth_range();
    let half = volume.half_extent_at(near);
    let x = b.min.x.abs().max(b.max.x.abs());
    let y = b.min.y.abs().max(b.max.y.abs());
    [
        near - volume.near_m,
        volume.far_m - far,
        half.x - x,
        half.y - y,
    ]
    .map(|s| s / volume.far_m)
}

fn cloud(points: &[(f64, f64, f64)]) -> Scene {
    let vertices: Vec<Point3<f64>> = points
        .iter()
        .map(|&(x, y, z)| Point3::new(x, y, z))
        .collect();
    let triangles = (0..vertices.len() as u32 - 2)
        .map(|k| [k, k + 1, k + 2])
        .collect();
    Scene::single(
        "cloud",
        Mesh {
            name: "cloud".into(),
            vertices,
            triangles,
            colours: Colours::Uniform([0.5; 3]),
            transform: Matrix4::identity(),
        },
    )
}

#[test]
fn fit_fills_a_plane_wave_box_along_its_binding_axis() {
    let params = SceneParams::for_design(&paper_1080p());
    let inner = params.viewing_volume().shrunk(FIT_MARGIN);
    // A unit cube: the SLM's height (8.64 mm) binds, so it comes out 8.64·0.98 mm on a side,
    // centred at mid-depth on the axis.
    let cube = cloud(&[
        (0., 0., 0.),
        (1., 0., 0.),
        (1., 1., 0.),
        (0., 1., 1.),
        (1., 1., 1.),
    ]);
    let b = scene::fit(&cube, &params).bounds().unwrap();
    assert!(
        rel(b.size().x, 8.64 * MM * (1.0 - FIT_MARGIN)) < 1e-9,
        "{b:?}"
    );
    assert!(rel(b.size().z, b.size().x) < 1e-9);
    assert!(b.centre().coords.xy().norm() < 1e-15);
    assert!(rel(-b.centre().z, (inner.near_m + inner.far_m) / 2.0) < 1e-12);
    // A long rod along z fills the depth range instead.
    let rod = cloud(&[(0., 0., 0.), (1e-3, 0., -1.), (0., 1e-3, -2.)]);
    let b = scene::fit(&rod, &params).bounds().unwrap();
    let [near, far] = b.depth_range();
    assert!(rel(near, inner.near_m) < 1e-9 && rel(far, inner.far_m) < 1e-9);
}

#[test]
fn fit_leaves_an_empty_scene_alone_and_moves_a_point_to_the_centre() {
    let params = SceneParams::for_design(&paper_1080p());
    let empty = Scene::default();
    assert_eq!(scene::fit(&empty, &params), empty);
    let point = cloud(&[(5., 5., 5.), (5., 5., 5.), (5., 5., 5.)]);
    let b = scene::fit(&point, &params).bounds().unwrap();
    let inner = params.viewing_volume().shrunk(FIT_MARGIN);
    assert!(
        (b.centre() - Point3::new(0.0, 0.0, -(inner.near_m + inner.far_m) / 2.0)).norm() < 1e-12
    );
}

fn params_strategy() -> impl Strategy<Value = SceneParams> {
    (
        1.0f64..200.0,
        1.05f64..100.0,
        1.0f64..60.0,
        0.2f64..1.0,
        prop_oneof![Just(None), (20.0f64..2000.0).prop_map(Some)],
    )
        .prop_map(|(near_mm, ratio, width_mm, aspect, focus_mm)| SceneParams {
            depth_near_m: near_mm * MM,
            depth_far_m: near_mm * ratio * MM,
            slm_width_m: width_mm * MM,
            slm_height_m: width_mm * aspect * MM,
            d_min_m: 10.0 * MM,
            focal_length_m: focus_mm.map(|f: f64| f * MM),
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// A fitted scene's box lies inside the margined volume and touches it on the binding
    /// side; its shape (the ratios of its extents) is kept; fitting again changes nothing.
    #[test]
    fn fit_stays_inside_touches_the_binding_side_and_keeps_the_shape(
        params in params_strategy(),
        points in prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0), 3..12),
    ) {
        let scene = cloud(&points);
        let before = scene.bounds().unwrap();
        prop_assume!(before.size().min() > 1e-3);
        let fitted = scene::fit(&scene, &params);
        let after = fitted.bounds().unwrap();
        let inner = params.viewing_volume().shrunk(FIT_MARGIN);
        let s = slack(&after, &inner);
        prop_assert!(s.iter().all(|&x| x >= -1e-9), "outside: {s:?}");
        prop_assert!(s.iter().any(|&x| x.abs() <= 1e-9), "touches nothing: {s:?}");
        let k = after.size().x / before.size().x;
        prop_assert!(rel(after.size().y, k * before.size().y) < 1e-9);
        prop_assert!(rel(after.size().z, k * before.size().z) < 1e-9);
        prop_assert!(after.centre().x.abs() < 1e-12 && after.centre().y.abs() < 1e-12);
        let again = scene::fit(&fitted, &params).bounds().unwrap();
        prop_assert!((again.min - after.min).norm() <= 1e-12 * inner.far_m);
        prop_assert!((again.max - after.max).norm() <= 1e-12 * inner.far_m);
    }
}
