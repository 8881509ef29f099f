//! `hologram --slm NAME`: each wavelength's phase as a catalogue panel's driver takes it, at
//! the panel's native resolution, with its sidecar. A 160x120 px design at 8 um (PLUTO's
//! pitch: 1920x1080) on the occluders, 2x2 hogels at 5 px/deg (a second to compute).

use std::f64::consts::TAU;

use holodesign::cgh::npy;
use serde_json::Value;

use crate::util::{SMALL_DESIGN, holodesign};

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
