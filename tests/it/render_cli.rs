//! `holodesign render` and `holodesign bench render` end to end.

use crate::util::holodesign;

const SMALL: &[&str] = &[
    "--pitch-um",
    "8",
    "--resolution",
    "480x360",
    "--hogels",
    "4x3",
    "--wavelength-nm",
    "532",
];

#[test]
fn render_writes_colour_and_depth_mosaics() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lf");
    for layout in ["offset", "center-camera", "single-hogel"] {
        holodesign()
            .args(["render", "--scene", "occluders", "--cameras", layout, "-o"])
            .arg(&out)
            .args(SMALL)
            .assert()
            .success();
        let colour = image::open(out.join("colour.png")).unwrap();
        let depth = image::open(out.join("depth.png")).unwrap();
        assert_eq!(
            (colour.width(), colour.height()),
            (depth.width(), depth.height())
        );
        if layout == "offset" {
            // 4×3 hogels of 115×115 px elemental images (eq. 30 at 30 px/deg for 8 um, 532 nm).
            assert_eq!((colour.width(), colour.height()), (4 * 115, 3 * 115));
        }
        assert!(
            colour.to_rgb8().pixels().any(|p| p.0 != [0, 0, 0]),
            "{layout}: an empty mosaic"
        );
    }
    // A tile renders only its hogels.
    holodesign()
        .args(["render", "--scene", "points", "--tile", "1,1,2,2", "-o"])
        .arg(&out)
        .args(SMALL)
        .assert()
        .success();
    assert_eq!(
        image::open(out.join("colour.png")).unwrap().width(),
        2 * 115
    );
}

#[test]
fn render_refuses_bad_scenes_layouts_and_tiles() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("broken.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 one 0\nf 1 2 3\n").unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["--scene".into(), "teapot".into()],
            "neither a built-in scene",
        ),
        (
            vec!["--scene".into(), obj.display().to_string()],
            "broken.obj:3",
        ),
        (vec!["--cameras".into(), "fisheye".into()], "cameras"),
        (vec!["--tile".into(), "3,0,2,1".into()], "tile"),
        (vec!["--tile".into(), "1,2".into()], "tile"),
    ];
    for (args, needle) in cases {
        let out = holodesign()
            .arg("render")
            .args(&args)
            .args(SMALL)
            .arg("-o")
            .arg(dir.path())
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(
            stderr.contains(needle),
            "{args:?}: expected '{needle}' in {stderr}"
        );
        assert!(!stderr.contains("panicked"));
    }
}

#[test]
fn bench_render_reports_seconds_and_pixels_per_second() {
    let out = holodesign()
        .args(["bench", "render", "--json", "--repeats", "1"])
        .assert()
        .success();
    let cases: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let cases = cases.as_array().unwrap();
    assert_eq!(cases.len(), 4);
    let paper = &cases[0];
    assert_eq!(paper["views"], 144);
    assert_eq!(paper["elemental_px"], serde_json::json!([160, 160]));
    for c in cases {
        assert!(c["seconds"].as_f64().unwrap() > 0.0);
        assert!(c["first_call_seconds"].as_f64().unwrap() > 0.0);
        assert!(c["light_field_px_per_s"].as_f64().unwrap() > 0.0);
    }
}

/// `hologram` writes, per wavelength, the complex field as .npy (read back here with the
/// project's reader; the format is NumPy's 1.0) with amplitude and phase PNGs; a tile gives
/// the same values as the same pixels of the whole; bad options exit 2 naming the option.
#[test]
fn hologram_writes_npy_and_pngs_and_a_tile_matches_the_whole() {
    let dir = tempfile::tempdir().unwrap();
    let tiny: &[&str] = &[
        "--pitch-um",
        "8",
        "--resolution",
        "64x48",
        "--hogels",
        "4x3",
        "--wavelength-nm",
        "642,532",
        "--angular-sampling-ppd",
        "6",
    ];
    let run = |out: &str, extra: &[&str]| {
        holodesign()
            .args(["hologram", "--scene", "occluders", "-o"])
            .arg(dir.path().join(out))
            .args(tiny)
            .args(extra)
            .assert()
            .success();
    };
    run("whole", &[]);
    run("tile", &["--tile", "1,1,2,1"]);
    for nm in [642, 532] {
        let bytes = std::fs::read(dir.path().join(format!("whole/hologram_{nm}nm.npy"))).unwrap();
        let (whole, rows, columns) = holodesign::cgh::npy::read(&bytes).unwrap();
        assert_eq!((rows, columns), (48, 64));
        assert!(whole.iter().any(|z| z.norm() > 0.0));
        let (tile, trows, tcols) = holodesign::cgh::npy::read(
            &std::fs::read(dir.path().join(format!("tile/hologram_{nm}nm.npy"))).unwrap(),
        )
        .unwrap();
        assert_eq!((trows, tcols), (16, 32));
        for j in 0..16 {
            for i in 0..32 {
                assert_eq!(tile[j * 32 + i], whole[(j + 16) * 64 + i + 16]);
            }
        }
        for kind in ["amplitude", "phase"] {
            let png = image::open(dir.path().join(format!("whole/{kind}_{nm}nm.png"))).unwrap();
            assert_eq!((png.width(), png.height()), (64, 48));
        }
    }
    for (flag, value) in [
        ("--method", "magic"),
        ("--method", "light-field/f16"),
        ("--method", "light-field/quantized:9"),
        ("--phases", "pink"),
    ] {
        let out = holodesign()
            .args(["hologram", flag, value, "-o"])
            .arg(dir.path())
            .args(tiny)
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(
            stderr.contains(flag.trim_start_matches("--")),
            "{flag}: {stderr}"
        );
    }
}
