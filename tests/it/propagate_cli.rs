//! `holodesign propagate` end to end through the built binary, a temporary folder per test:
//! the round trip +Z then −Z, the dtype kept, and errors (exit 2, the field or file named,
//! nothing written). Fields are 64×48, so each run takes milliseconds.

use std::f64::consts::PI;
use std::path::Path;

use crate::util::{holodesign, refusal, rel_rms};
use holodesign::cgh::npy::{self, NpyType};
use num_complex::Complex64;

/// A 64-column, 48-row field: an off-axis Gaussian (1/e² radius 40 um at 8 um pitch) with a
/// tilt, well inside the window, so that padding keeps everything and the round trip is exact
/// up to rounding.
fn field() -> Vec<Complex64> {
    (0..48 * 64)
        .map(|o| {
            let (x, y) = ((o % 64) as f64 - 30.0, (o / 64) as f64 - 25.0);
            let r2 = (x * x + y * y) * 64e-12;
            Complex64::from_polar((-r2 / 1.6e-9).exp(), 2.0 * PI * 0.05 * x)
        })
        .collect()
}

fn propagate(input: &Path, output: &Path, distance_mm: &str) -> assert_cmd::assert::Assert {
    holodesign()
        .arg("propagate")
        .arg(input)
        .args(["--distance-mm", distance_mm, "--pitch-um", "8"])
        .args(["--wavelength-nm", "532", "-o"])
        .arg(output)
        .assert()
}

#[test]
fn forward_then_back_returns_the_input_in_its_dtype() {
    let dir = tempfile::tempdir().unwrap();
    let u = field();
    // Within 1e-6 relative rms: the window crops the spread beam's tail (amplitude ~1e-7 of
    // the peak at the nearest edge after 5 mm; measured 2e-8), and complex64 stores each
    // value with a 24-bit mantissa (~6e-8), twice.
    for kind in [NpyType::Complex128, NpyType::Complex64] {
        let input = dir.path().join("in.npy");
        let (there, back) = (dir.path().join("there.npy"), dir.path().join("back.npy"));
        std::fs::write(&input, npy::write(&u, 48, 64, kind)).unwrap();
        let out = propagate(&input, &there, "5").success();
        let stdout = String::from_utf8_lossy(&out.get_output().stdout).to_string();
        assert!(
            stdout.contains("band-limited angular spectrum"),
            "the method is printed: {stdout}"
        );
        propagate(&there, &back, "-5").success();
        let there_bytes = std::fs::read(&there).unwrap();
        let descr = if kind == NpyType::Complex64 {
            "'<c8'"
        } else {
            "'<c16'"
        };
        assert!(
            String::from_utf8_lossy(&there_bytes[..128]).contains(descr),
            "{kind:?}: the output keeps the input's dtype"
        );
        let (mid, rows, columns) = npy::read(&there_bytes).unwrap();
        assert_eq!((rows, columns), (48, 64));
        assert!(rel_rms(&mid, &u) > 0.1, "{kind:?}: 5 mm changes the field");
        let (v, rows, columns) = npy::read(&std::fs::read(&back).unwrap()).unwrap();
        assert_eq!((rows, columns), (48, 64));
        let err = rel_rms(&v, &u);
        assert!(err < 1e-6, "{kind:?}: round trip off by {err:e}");
    }
}

#[test]
fn far_distances_note_the_sampling_rule() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.npy");
    std::fs::write(&input, npy::write(&field(), 48, 64, NpyType::Complex128)).unwrap();
    // N·Δx²/λ = 64·(8 um)²/532 nm = 7.7 mm.
    let out = propagate(&input, &dir.path().join("out.npy"), "-50").success();
    let stdout = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(
        stdout.contains("7.699 mm") && stdout.contains("single-FFT Fresnel"),
        "{stdout}"
    );
}

#[test]
fn bad_input_exits_2_naming_the_field_or_file() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.npy");
    std::fs::write(&good, npy::write(&field(), 48, 64, NpyType::Complex128)).unwrap();
    let real = dir.path().join("real.npy");
    let mut bytes = npy::write(&field(), 48, 64, NpyType::Complex128);
    let at = bytes.windows(5).position(|w| w == b"'<c16").unwrap();
    bytes[at..at + 5].copy_from_slice(b"'<f16");
    std::fs::write(&real, bytes).unwrap();
    let cube = dir.path().join("cube.npy");
    // The same bytes as three 16×64 slices: the shape grows into the header's padding.
    let mut bytes = npy::write(&field(), 48, 64, NpyType::Complex128);
    let at = bytes
        .windows(14)
        .position(|w| w == b"(48, 64), }   ")
        .unwrap();
    bytes[at..at + 14].copy_from_slice(b"(3, 16, 64), }");
    std::fs::write(&cube, bytes).unwrap();
    let empty = dir.path().join("empty.npy");
    std::fs::write(&empty, npy::write(&[], 0, 5, NpyType::Complex128)).unwrap();
    let missing = dir.path().join("missing.npy");
    let out = dir.path().join("out.npy");
    let path = |p: &Path| p.display().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![path(&missing), "--pitch-um".into(), "8".into()],
            "missing.npy",
        ),
        (
            vec![path(&real), "--pitch-um".into(), "8".into()],
            "real.npy: not a complex .npy matrix",
        ),
        (
            vec![path(&cube), "--pitch-um".into(), "8".into()],
            "not two-dimensional",
        ),
        (
            vec![path(&empty), "--pitch-um".into(), "8".into()],
            "empty.npy: nx, ny: a 5x0 grid has no samples",
        ),
        (
            vec![path(&good), "--pitch-um".into(), "0".into()],
            "pitch_um: 0 is not a positive pitch",
        ),
        (
            vec![path(&good), "--pitch-um".into(), "-8".into()],
            "pitch_um",
        ),
        (
            vec![path(&good), "--pitch-um".into(), "eight".into()],
            "--pitch-um",
        ),
    ];
    for (args, needle) in cases {
        let assert = holodesign()
            .arg("propagate")
            .args(&args)
            .args(["--distance-mm", "5", "--wavelength-nm", "532", "-o"])
            .arg(&out)
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        assert!(
            stderr.contains(needle),
            "{args:?}: {stderr:?} lacks {needle:?}"
        );
        assert!(!out.exists(), "{args:?}: nothing is written");
    }
    for (flag, value, needle) in [
        ("--wavelength-nm", "-532", "wavelength_nm"),
        ("--wavelength-nm", "0", "wavelength_nm"),
        ("--distance-mm", "inf", "distance_mm"),
        ("--distance-mm", "5mm", "--distance-mm"),
    ] {
        let mut cmd = holodesign();
        cmd.arg("propagate").arg(&good).args(["--pitch-um", "8"]);
        if flag == "--wavelength-nm" {
            cmd.args(["--distance-mm", "5"]);
        } else {
            cmd.args(["--wavelength-nm", "532"]);
        }
        let assert = cmd.args([flag, value, "-o"]).arg(&out).assert().code(2);
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        assert!(stderr.contains(needle), "{flag} {value}: {stderr:?}");
        assert!(!out.exists());
    }
    // A missing required flag is a usage error too.
    holodesign()
        .arg("propagate")
        .arg(&good)
        .args(["--pitch-um", "8", "--wavelength-nm", "532", "-o"])
        .arg(&out)
        .assert()
        .code(2);
}

/// `hologram --npz` bundles every wavelength's `.npy` (byte for byte) with `wavelength_nm` and
/// `pitch_um`; `reconstruct --hologram BUNDLE.npz` sees what the three `.npy` files give, and
/// `propagate BUNDLE.npz --wavelength-nm 515` propagates that wavelength at the bundle's pitch
/// as the `.npy` with the numbers given. The 160x120 design the command tests share, three
/// wavelengths, the stereogram (a second).
#[test]
fn a_bundle_holds_every_wavelength_and_reads_as_its_files() {
    use crate::util::SMALL_DESIGN;
    use holodesign::cgh::npz;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    holodesign()
        .args([
            "hologram",
            "--scene",
            "bunny",
            "--method",
            "stereogram",
            "--npz",
        ])
        .args(SMALL_DESIGN)
        .args(["--wavelength-nm", "642,515,442", "-o"])
        .arg(d)
        .assert()
        .success();
    let file = std::fs::File::open(d.join("hologram.npz")).unwrap();
    let mut bundle = npz::Bundle::open(file).unwrap();
    for nm in [642, 515, 442] {
        let name = format!("hologram_{nm}nm");
        assert_eq!(
            bundle.bytes(&name).unwrap().unwrap(),
            std::fs::read(d.join(format!("{name}.npy"))).unwrap(),
            "{name}"
        );
    }
    assert_eq!(
        bundle.vector("wavelength_nm").unwrap(),
        Some(vec![642.0, 515.0, 442.0])
    );
    assert_eq!(bundle.vector("pitch_um").unwrap(), Some(vec![8.0]));
    let recon = |holograms: &str, out: &str| {
        holodesign()
            .arg("reconstruct")
            .args(SMALL_DESIGN)
            .args([
                "--wavelength-nm",
                "642,515,442",
                "--focus-mm",
                "300",
                "--hologram",
            ])
            .arg(holograms)
            .arg("-o")
            .arg(d.join(out))
            .assert()
            .success();
        let index: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join(out).join("index.json")).unwrap())
                .unwrap();
        index["images"].clone()
    };
    let files: Vec<String> = [642, 515, 442]
        .iter()
        .map(|nm| d.join(format!("hologram_{nm}nm.npy")).display().to_string())
        .collect();
    assert_eq!(
        recon(d.join("hologram.npz").to_str().unwrap(), "a"),
        recon(&files.join(","), "b")
    );
    holodesign()
        .arg("propagate")
        .arg(d.join("hologram.npz"))
        .args(["--distance-mm", "20", "--wavelength-nm", "515", "-o"])
        .arg(d.join("p1.npy"))
        .assert()
        .success();
    propagate(&d.join("hologram_515nm.npy"), &d.join("p2.npy"), "20").success();
    // propagate() above uses 532 nm; the same at 515 nm by hand:
    holodesign()
        .arg("propagate")
        .arg(d.join("hologram_515nm.npy"))
        .args([
            "--distance-mm",
            "20",
            "--pitch-um",
            "8",
            "--wavelength-nm",
            "515",
            "-o",
        ])
        .arg(d.join("p3.npy"))
        .assert()
        .success();
    assert_eq!(
        std::fs::read(d.join("p1.npy")).unwrap(),
        std::fs::read(d.join("p3.npy")).unwrap()
    );
    assert_ne!(
        std::fs::read(d.join("p1.npy")).unwrap(),
        std::fs::read(d.join("p2.npy")).unwrap(),
        "another wavelength differs: the comparison can fail"
    );
    // A bundle without the design's wavelength, or without naming one of three, is refused.
    let stderr = refusal(
        holodesign()
            .arg("propagate")
            .arg(d.join("hologram.npz"))
            .args(["--distance-mm", "20", "-o"])
            .arg(d.join("p4.npy")),
    );
    assert!(stderr.contains("holds 3 wavelengths"), "{stderr}");
    let stderr = refusal(
        holodesign()
            .arg("reconstruct")
            .args(SMALL_DESIGN)
            .args(["--wavelength-nm", "532", "--focus-mm", "300", "--hologram"])
            .arg(d.join("hologram.npz"))
            .arg("-o")
            .arg(d.join("c")),
    );
    assert!(stderr.contains("has no hologram_532nm"), "{stderr}");
}
