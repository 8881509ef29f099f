//! `holodesign reconstruct` end to end, on small designs: from a scene, from `.npy` holograms
//! (a point focuses where it is, under both illuminations), and bad input (exit code 2, the
//! field named, nothing written).

use std::path::Path;

use crate::util::holodesign;
use holodesign::cgh::npy::{self, NpyType};
use holodesign::cgh::{self, Emitter, SlmGrid};
use holodesign::display::Grid;
use holodesign::lightfield::HogelRect;
use nalgebra::Point3;
use serde_json::Value;

/// A 240×135, 8 um SLM (the paper's 1920×1080 cropped by 8) at 532 nm.
const POINT_DESIGN: &[&str] = &[
    "--pitch-um",
    "8",
    "--resolution",
    "240x135",
    "--hogels",
    "3x3",
    "--wavelength-nm",
    "532",
];

/// Write the hologram of a unit point at `q` (m) as a complex128 `.npy`.
fn write_point(path: &Path, q: Point3<f64>, focal_length_m: Option<f64>) {
    let grid = SlmGrid {
        pitch_m: 8e-6,
        pixels: Grid { x: 240, y: 135 },
        focal_length_m,
    };
    let h = cgh::direct(
        &[Emitter {
            position: q,
            amplitude: 1.0,
            phase: 0.0,
        }],
        &grid,
        HogelRect {
            x0: 0,
            y0: 0,
            width: 240,
            height: 135,
        },
        532e-9,
        true,
    );
    std::fs::write(path, npy::write(&h.field, 135, 240, NpyType::Complex128)).unwrap();
}

fn index(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("index.json")).unwrap()).unwrap()
}

/// The image entry of `index` focused at `focus_mm`.
fn entry(index: &Value, focus_mm: f64) -> Value {
    index["images"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| (e["focus_mm"].as_f64().unwrap() - focus_mm).abs() < 1e-9)
        .unwrap()
        .clone()
}

/// The world position (mm) of the brightest pixel of the PNG `entry` names.
fn brightest_mm(dir: &Path, entry: &Value) -> (f64, f64) {
    let img = image::open(dir.join(entry["file"].as_str().unwrap()))
        .unwrap()
        .to_luma8();
    let (mut best, mut at) = (0u8, (0, 0));
    for (x, y, p) in img.enumerate_pixels() {
        if p.0[0] > best {
            (best, at) = (p.0[0], (x, y));
        }
    }
    assert_eq!(best, 255, "the brightest pixel is the white level");
    let pitch_mm = entry["pitch_um"].as_f64().unwrap() * 1e-3;
    (
        entry["x0_mm"].as_f64().unwrap() + at.0 as f64 * pitch_mm,
        entry["y0_mm"].as_f64().unwrap() - at.1 as f64 * pitch_mm,
    )
}

#[test]
fn reconstruct_from_a_scene_writes_pngs_composites_and_an_index() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rec");
    holodesign()
        .args([
            "reconstruct",
            "--pitch-um",
            "8",
            "--resolution",
            "240x136",
            "--hogels",
            "2x2",
            "--wavelength-nm",
            "642,515,442",
            "--depth-range-mm",
            "5,60",
            "--scene",
            "occluders",
            "--method",
            "light-field/f32",
            "--pupil-mm",
            "2",
            "--focus-mm",
            "9.3,22",
            "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    let index = index(&out);
    assert_eq!(index["illumination"], "plane");
    assert_eq!(index["source"]["scene"], "occluders");
    let images = index["images"].as_array().unwrap();
    assert_eq!(images.len(), 6, "two depths × three wavelengths");
    for e in images {
        let file = e["file"].as_str().unwrap();
        let img = image::open(out.join(file)).unwrap();
        assert_eq!(
            (img.width() as u64, img.height() as u64),
            (
                e["width_px"].as_u64().unwrap(),
                e["height_px"].as_u64().unwrap()
            ),
            "{file}"
        );
        for key in ["to_pupil", "to_focus"] {
            assert!(
                ["angular-spectrum", "fresnel"].contains(&e[key].as_str().unwrap()),
                "{file}: {key}"
            );
        }
        assert!(e["peak"].as_f64().unwrap() > 0.0, "{file} is black");
    }
    assert!(out.join("focus_9.3mm_515nm.png").exists());
    let composites = index["composites"].as_array().unwrap();
    assert_eq!(composites.len(), 2);
    for c in composites {
        let img = image::open(out.join(c["file"].as_str().unwrap())).unwrap();
        assert_eq!(img.color(), image::ColorType::Rgb8);
        assert_eq!(img.width() as u64, c["width_px"].as_u64().unwrap());
    }
    assert!(out.join("focus_22mm_rgb.png").exists());
}

/// A point's hologram from a file focuses to the point's own position (which pins the image
/// frame through the command: x0/y0/pitch in the index, rows from the top) and blurs away
/// from its depth: plane wave (eye at the design's eq. 3 eye relief) and converging wave.
#[test]
fn a_point_hologram_from_a_file_focuses_where_the_point_is() {
    let dir = tempfile::tempdir().unwrap();
    let q = Point3::new(0.3e-3, -0.2e-3, -12.5e-3);
    let cases: [(Option<f64>, &[&str], &str); 2] = [
        (None, &[], "plane"),
        (
            Some(80e-3),
            &["--illumination", "spherical", "--focal-length-mm", "80"],
            "spherical",
        ),
    ];
    for (focal_length_m, flags, illumination) in cases {
        let npy_path = dir.path().join(format!("point_{illumination}.npy"));
        write_point(&npy_path, q, focal_length_m);
        let out = dir.path().join(illumination);
        holodesign()
            .arg("reconstruct")
            .args(POINT_DESIGN)
            .args(flags)
            .arg("--hologram")
            .arg(&npy_path)
            .args([
                "--pupil-mm",
                "1",
                "--oversample",
                "2",
                "--focus-mm",
                "12.5,40",
                "-o",
            ])
            .arg(&out)
            .assert()
            .success();
        let index = index(&out);
        assert_eq!(index["illumination"], illumination);
        let (focused, blurred) = (entry(&index, 12.5), entry(&index, 40.0));
        if illumination == "spherical" {
            assert_eq!(index["pupil_plane_mm"].as_f64().unwrap(), 80.0);
            assert_eq!(focused["to_pupil"], "fresnel");
            assert_eq!(focused["to_focus"], "fresnel");
        }
        let (x, y) = brightest_mm(&out, &focused);
        let pitch_mm = focused["pitch_um"].as_f64().unwrap() * 1e-3;
        assert!(
            (x - 0.3).abs() <= 1.5 * pitch_mm && (y + 0.2).abs() <= 1.5 * pitch_mm,
            "{illumination}: brightest at ({x}, {y}) mm"
        );
        let (p0, p1) = (
            focused["peak"].as_f64().unwrap(),
            blurred["peak"].as_f64().unwrap(),
        );
        assert!(p1 < 0.2 * p0, "{illumination}: {p1} vs {p0}");
    }
}

/// Exit code 2, a message naming the field, and nothing written.
#[test]
fn bad_input_exits_2_naming_the_field_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("point.npy");
    write_point(&good, Point3::new(0.0, 0.0, -10e-3), None);
    let wrong_shape = dir.path().join("wrong.npy");
    std::fs::write(
        &wrong_shape,
        npy::write(&[Default::default(); 12], 3, 4, NpyType::Complex128),
    )
    .unwrap();
    let good_s = good.display().to_string();
    let with = |extra: &[&str]| -> Vec<String> {
        ["--hologram", good_s.as_str()]
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect()
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["--hologram".into(), good_s.clone()], "--focus-mm"),
        (vec!["--focus-mm".into(), "10".into()], "hologram, scene"),
        (
            with(&["--scene", "occluders", "--focus-mm", "10"]),
            "--scene",
        ),
        (
            with(&["--method", "reference", "--focus-mm", "10"]),
            "method",
        ),
        (with(&["--focus-mm", "10", "--pupil-mm", "0"]), "pupil_mm"),
        (
            with(&["--focus-mm", "10", "--pupil-at-mm", "1"]),
            "pupil_at_mm",
        ),
        (with(&["--focus-mm", "10,10"]), "focus_mm"),
        (
            with(&["--focus-mm", "10", "--oversample", "0"]),
            "oversample",
        ),
        // Behind the pupil, which is 33 mm in front of the SLM (eq. 3 for the diagonal).
        (with(&["--focus-mm", "-100"]), "focus_mm"),
        (
            vec![
                "--hologram".into(),
                wrong_shape.display().to_string(),
                "--focus-mm".into(),
                "10".into(),
            ],
            "hologram",
        ),
        (
            vec![
                "--hologram".into(),
                format!("{good_s},{good_s}"),
                "--focus-mm".into(),
                "10".into(),
            ],
            "hologram",
        ),
        (
            vec![
                "--hologram".into(),
                dir.path().join("missing.npy").display().to_string(),
                "--focus-mm".into(),
                "10".into(),
            ],
            "hologram",
        ),
        // The eye box is λ·d_F/Δp = 5.3 mm: a pupil centred 4 mm off the axis is outside it.
        (
            with(&[
                "--illumination",
                "spherical",
                "--focal-length-mm",
                "80",
                "--focus-mm",
                "10",
                "--pupil-at-mm",
                "4,0",
            ]),
            "pupil_at_mm",
        ),
        (
            vec![
                "--scene".into(),
                "occluders".into(),
                "--method".into(),
                "fisheye".into(),
                "--focus-mm".into(),
                "10".into(),
            ],
            "method",
        ),
    ];
    for (args, needle) in cases {
        let out = dir.path().join("out");
        let result = holodesign()
            .arg("reconstruct")
            .args(POINT_DESIGN)
            .args(&args)
            .arg("-o")
            .arg(&out)
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&result.get_output().stderr).into_owned();
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(
            result.get_output().stdout.is_empty() || !out.exists(),
            "{args:?}"
        );
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}
