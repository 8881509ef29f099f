//! `hologram --slm NAME`: each wavelength's phase as a catalogue panel's driver takes it, at
//! the panel's native resolution, with its sidecar. A 160x120 px design at 8 um (PLUTO's
//! pitch: 1920x1080) on the occluders, 2x2 hogels at 5 px/deg (a second to compute).

use std::f64::consts::TAU;

use holodesign::cgh::npy;
use serde_json::Value;

use crate::util::{SMALL_DESIGN, holodesign, refusal};

fn hologram(dir: &std::path::Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    holodesign()
        .args(["hologram", "--scene", "occluders", "--fit"])
        .args(SMALL_DESIGN)
        .args(["--wavelength-nm", "532"])
        .args(extra)
        .arg("-o")
        .arg(dir)
        .assert()
}

/// The level of phase φ at L levels, written out here: floor(φ mod 2π / 2π · L).
fn level(phase: f64, levels: u32) -> u32 {
    ((phase.rem_euclid(TAU) / TAU * levels as f64).floor() as u32) % levels
}

#[test]
fn the_panel_image_holds_the_holograms_phase_levels_centred_and_its_sidecar_says_how() {
    let dir = tempfile::tempdir().unwrap();
    hologram(dir.path(), &["--slm", "PLUTO"]).success();
    let (field, rows, cols) =
        npy::read(&std::fs::read(dir.path().join("hologram_532nm.npy")).unwrap()).unwrap();
    assert_eq!((cols, rows), (160, 120));
    let png = image::open(dir.path().join("slm_532nm.png"))
        .unwrap()
        .to_luma8();
    assert_eq!(png.dimensions(), (1920, 1080));
    let sidecar: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("slm_532nm.json")).unwrap())
            .unwrap();
    assert_eq!(sidecar["panel"], "PLUTO");
    assert_eq!(sidecar["origin_px"], serde_json::json!([880, 480]));
    assert_eq!(sidecar["placed_px"], serde_json::json!([160, 120]));
    assert_eq!(sidecar["levels"], 256);
    assert_eq!(sidecar["wavelength_nm"], 532.0);
    assert_eq!(sidecar["pitch_um"], 8.0);
    let mut used = std::collections::BTreeSet::new();
    for j in 0..rows {
        for i in 0..cols {
            let want = level(field[j * cols + i].arg(), 256);
            let got = png.get_pixel(880 + i as u32, 480 + j as u32).0[0] as u32;
            assert_eq!(got, want, "pixel ({i}, {j})");
            used.insert(got);
        }
    }
    // A diffuse scene's phases spread over the turn: most levels are in use.
    assert!(used.len() > 200, "{} levels in use", used.len());
    // Outside the design's pixels: level 0.
    assert_eq!(png.get_pixel(0, 0).0[0], 0);
    assert_eq!(png.get_pixel(1919, 1079).0[0], 0);

    // 10 bits, turned a quarter clockwise: a 16-bit image, the design 120 wide and 160 high,
    // its bottom-left pixel at the placed image's top-left.
    let turned = tempfile::tempdir().unwrap();
    hologram(
        turned.path(),
        &["--slm", "PLUTO", "--slm-bits", "10", "--slm-rotate", "90"],
    )
    .success();
    let png = image::open(turned.path().join("slm_532nm.png"))
        .unwrap()
        .to_luma16();
    let sidecar: Value = serde_json::from_str(
        &std::fs::read_to_string(turned.path().join("slm_532nm.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(sidecar["origin_px"], serde_json::json!([900, 460]));
    assert_eq!(sidecar["levels"], 1024);
    let bottom_left = field[(rows - 1) * cols].arg();
    assert_eq!(
        png.get_pixel(900, 460).0[0] as u32,
        level(bottom_left, 1024)
    );
    let top_right = field[cols - 1].arg();
    assert_eq!(
        png.get_pixel(900 + 119, 460 + 159).0[0] as u32,
        level(top_right, 1024)
    );
}

/// Refused before any work, the field named: a panel of another pitch, an amplitude panel,
/// one the design does not fit, a name not in the catalogue, a tile, and bad settings.
#[test]
fn a_panel_the_design_cannot_use_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let refused = |extra: &[&str], says: &str| {
        let out = hologram(dir.path(), extra).code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(stderr.contains(says), "{extra:?}: {stderr}");
    };
    refused(
        &["--slm", "GAEA"],
        "slm: the design's pitch is 8 um, GAEA's is 3.74 um",
    );
    refused(&["--slm", "L3C07U"], "slm: L3C07U modulates amplitude");
    refused(
        &["--slm", "NoSuchPanel"],
        "slm: 'NoSuchPanel' is not in the catalogue",
    );
    refused(
        &["--slm", "PLUTO", "--tile", "0,0,1,1"],
        "slm: a panel's image is the whole frame",
    );
    refused(
        &["--slm", "PLUTO", "--slm-bits", "9"],
        "slm-bits: 9 is not 8, 10 or 12",
    );
    refused(&["--slm", "PLUTO", "--slm-rotate", "45"], "slm-rotate");
    refused(&["--slm", "PLUTO", "--slm-flip", "z"], "slm-flip: 'z'");
    refused(
        &["--slm", "PLUTO", "--slm-2pi-level", "300"],
        "slm-2pi-level: 300",
    );
    // Larger than the panel: 1920x1088 px at 8 um on PLUTO's 1920x1080.
    let out = holodesign()
        .args([
            "hologram",
            "--scene",
            "occluders",
            "--fit",
            "--slm",
            "PLUTO",
        ])
        .args([
            "--pitch-um",
            "8",
            "--resolution",
            "1920x1088",
            "--hogels",
            "2x2",
        ])
        .args([
            "--angular-sampling-ppd",
            "5",
            "--wavelength-nm",
            "532",
            "-o",
        ])
        .arg(dir.path())
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        stderr.contains("slm: the design's 1920x1088 px do not fit PLUTO's 1920x1080 px"),
        "{stderr}"
    );
    assert!(!dir.path().join("slm_532nm.png").exists());
}

/// `propagate` and `reconstruct` read the sidecar instead of asking for its numbers: the field
/// they take is the phase the panel shows, exp(i·2π·level/256) over the design's pixels, here
/// written out from the `.npy` and the level rule, and propagated through the `.npy` route
/// with the numbers given by hand: the two outputs agree bit for bit. Rotated 90° and inverted
/// too, which the reading must undo.
#[test]
fn propagate_and_reconstruct_read_the_sidecar() {
    for extra in [&[][..], &["--slm-rotate", "90", "--slm-invert"][..]] {
        let dir = tempfile::tempdir().unwrap();
        let mut args = vec!["--slm", "PLUTO"];
        args.extend_from_slice(extra);
        hologram(dir.path(), &args).success();
        let (field, rows, cols) =
            npy::read(&std::fs::read(dir.path().join("hologram_532nm.npy")).unwrap()).unwrap();
        let invert = !extra.is_empty();
        let shown: Vec<num_complex::Complex64> = field
            .iter()
            .map(|z| {
                let phase = if invert { -z.arg() } else { z.arg() };
                let l = level(phase, 256) as f64;
                let back = TAU * l / 256.0;
                num_complex::Complex64::from_polar(1.0, if invert { -back } else { back })
            })
            .collect();
        let by_hand = dir.path().join("shown.npy");
        std::fs::write(
            &by_hand,
            npy::write(&shown, rows, cols, npy::NpyType::Complex128),
        )
        .unwrap();
        let sidecar = dir.path().join("slm_532nm.json");
        let out_sidecar = dir.path().join("from_sidecar.npy");
        let out_hand = dir.path().join("from_hand.npy");
        holodesign()
            .arg("propagate")
            .arg(&sidecar)
            .args(["--distance-mm", "20", "-o"])
            .arg(&out_sidecar)
            .assert()
            .success();
        holodesign()
            .arg("propagate")
            .arg(&by_hand)
            .args([
                "--distance-mm",
                "20",
                "--pitch-um",
                "8",
                "--wavelength-nm",
                "532",
                "-o",
            ])
            .arg(&out_hand)
            .assert()
            .success();
        assert_eq!(
            std::fs::read(&out_sidecar).unwrap(),
            std::fs::read(&out_hand).unwrap(),
            "{extra:?}"
        );
        // A flag that disagrees with the sidecar is refused by name.
        let stderr = refusal(
            holodesign()
                .arg("propagate")
                .arg(&sidecar)
                .args(["--distance-mm", "20", "--wavelength-nm", "515", "-o"])
                .arg(dir.path().join("x.npy")),
        );
        assert!(stderr.contains("wavelength_nm: 515 differs"), "{stderr}");
        // reconstruct: the sidecar and the hand-made field give the same index.
        let recon = |input: &std::path::Path, out: &str| {
            holodesign()
                .arg("reconstruct")
                .args(SMALL_DESIGN)
                .args(["--wavelength-nm", "532", "--focus-mm", "300", "--hologram"])
                .arg(input)
                .arg("-o")
                .arg(dir.path().join(out))
                .assert()
                .success();
            let index: Value = serde_json::from_str(
                &std::fs::read_to_string(dir.path().join(out).join("index.json")).unwrap(),
            )
            .unwrap();
            index["images"].clone()
        };
        assert_eq!(recon(&sidecar, "r1"), recon(&by_hand, "r2"));
    }
    // A sidecar for another wavelength than the design's is refused.
    let dir = tempfile::tempdir().unwrap();
    hologram(dir.path(), &["--slm", "PLUTO"]).success();
    let stderr = refusal(
        holodesign()
            .arg("reconstruct")
            .args(SMALL_DESIGN)
            .args(["--wavelength-nm", "515", "--focus-mm", "300", "--hologram"])
            .arg(dir.path().join("slm_532nm.json"))
            .arg("-o")
            .arg(dir.path().join("r")),
    );
    assert!(stderr.contains("is for 532 nm"), "{stderr}");
}

/// `--slm-lut`: each level written as its table's value (here a reversed table, 255 − level),
/// recorded in the sidecar, and undone when the sidecar is read: the propagated field is the
/// one without a table, bit for bit. A table that merges two levels is refused by name.
#[test]
fn a_lookup_table_writes_its_values_and_is_undone_when_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let lut_file = dir.path().join("lut.txt");
    let table: String = (0..256).map(|l| format!("{l} {}\n", 255 - l)).collect();
    std::fs::write(&lut_file, format!("# reversed\n{table}")).unwrap();
    let plain = dir.path().join("plain");
    let tabled = dir.path().join("tabled");
    hologram(&plain, &["--slm", "PLUTO"]).success();
    hologram(
        &tabled,
        &["--slm", "PLUTO", "--slm-lut", lut_file.to_str().unwrap()],
    )
    .success();
    let a = image::open(plain.join("slm_532nm.png")).unwrap().to_luma8();
    let b = image::open(tabled.join("slm_532nm.png"))
        .unwrap()
        .to_luma8();
    for (i, j) in [(880, 480), (900, 500), (1039, 599)] {
        assert_eq!(
            b.get_pixel(i, j).0[0],
            255 - a.get_pixel(i, j).0[0],
            "({i}, {j})"
        );
    }
    let sidecar: Value =
        serde_json::from_str(&std::fs::read_to_string(tabled.join("slm_532nm.json")).unwrap())
            .unwrap();
    assert_eq!(sidecar["lut"][0], 255);
    assert_eq!(sidecar["lut"][255], 0);
    let propagated = |from: &std::path::Path| {
        let out = from.join("out.npy");
        holodesign()
            .arg("propagate")
            .arg(from.join("slm_532nm.json"))
            .args(["--distance-mm", "20", "-o"])
            .arg(&out)
            .assert()
            .success();
        std::fs::read(out).unwrap()
    };
    assert_eq!(propagated(&plain), propagated(&tabled));
    // Two levels on one value.
    std::fs::write(&lut_file, "0 0\n1 0\n").unwrap();
    let stderr = refusal(
        holodesign()
            .args(["hologram", "--scene", "occluders", "--fit"])
            .args(SMALL_DESIGN)
            .args([
                "--wavelength-nm",
                "532",
                "--slm",
                "PLUTO",
                "--slm-2pi-level",
                "2",
                "--slm-lut",
            ])
            .arg(&lut_file)
            .arg("-o")
            .arg(dir.path().join("merged")),
    );
    assert!(
        stderr.contains("slm-lut: levels 0 and 1 both write 0"),
        "{stderr}"
    );
}
