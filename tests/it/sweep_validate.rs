//! `holodesign sweep` with a `[validate]` table, end to end on a tiny plane-wave design: one
//! row per (point, scene, method) with finite figures, the scatter chart written, a re-run
//! that keeps the finished rows instead of validating again, a bad method label refused
//! naming `validate.methods`; and the Pareto front helper on hand-made points.

use std::fs;
use std::path::Path;

use crate::util::holodesign;
use holodesign::optimize::non_dominated;

const SPEC: &str = r#"
title = "tiny speed against accuracy"
record = ["elemental_px"]

[base]
illumination = "plane"
pitch_um = 8.0
resolution = "240x120"
wavelength_nm = [532.0]
angular_sampling_ppd = 10.0

[validate]
scenes = ["plane"]
methods = ["light-field/f32", "light-field/f32/phase-only"]
reference_px = 32
sites = ["centre"]

[[axes]]
field = "hogels"
values = ["2x1", "4x2"]

[[figures]]
file = "chart.png"
title = "tiny"

[[figures.panels]]
kind = "scatter"
x = "frame_s"
y = "worst_psnr_db"
x_label = "time per frame (s)"
y_label = "worst PSNR (dB)"
log_x = true
series = ["method"]
worst_over = ["scene"]
pareto = true
label_columns = ["method", "hogels"]
highlight = { method = "light-field/f32", hogels = "2x1" }
highlight_label = "paper"
"#;

fn sweep(dir: &Path) -> assert_cmd::assert::Assert {
    holodesign()
        .current_dir(dir)
        .args(["sweep", "t.toml", "--results", "out"])
        .assert()
}

#[test]
fn a_validating_sweep_writes_rows_and_a_chart_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("t.toml"), SPEC).unwrap();
    sweep(dir.path()).success();
    let csv = fs::read_to_string(dir.path().join("out/t/data.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2 * 2, "one row per (point, method)");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[col("row")], i.to_string());
        assert_eq!(r[col("error")], "", "{r:?}");
        for c in ["worst_psnr_db", "worst_ssim", "frame_s", "pairs_per_s"] {
            let v: f64 = r[col(c)].parse().unwrap();
            assert!(v.is_finite() && v > 0.0, "{c} = {v} in {r:?}");
        }
    }
    assert_eq!(rows[1][col("method")], "light-field/f32/phase-only");
    assert_eq!(rows[2][col("hogels")], "4x2");
    let png = fs::read(dir.path().join("out/t/chart.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));

    // A re-run keeps every finished row and validates nothing again.
    let out = sweep(dir.path()).success();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(stderr.contains("0 computed, 4 resumed"), "{stderr}");
    assert_eq!(
        fs::read_to_string(dir.path().join("out/t/data.csv")).unwrap(),
        csv
    );
}

#[test]
fn a_bad_method_label_is_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let spec = SPEC.replace("light-field/f32/phase-only", "light-field/f32/bogus");
    fs::write(dir.path().join("t.toml"), spec).unwrap();
    let out = sweep(dir.path()).failure();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        stderr.contains("validate.methods") && stderr.contains("bogus"),
        "{stderr}"
    );
    assert!(!dir.path().join("out/t/data.csv").exists());
}

#[test]
fn an_unknown_validate_key_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let spec = SPEC.replace("reference_px = 32", "reference_px = 32\nrefrence = 3");
    fs::write(dir.path().join("t.toml"), spec).unwrap();
    let out = sweep(dir.path()).failure();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(stderr.contains("refrence"), "{stderr}");
}

#[test]
fn the_pareto_front_keeps_the_undominated_points() {
    // (time, PSNR) as costs: the time, and the PSNR negated (higher is better).
    let points = [
        [1.0, -10.0],           // 0: fastest: on the front
        [2.0, -9.0],            // 1: slower and worse than 0
        [3.0, -20.0],           // 2: on the front
        [3.0, -15.0],           // 3: as slow as 2, worse
        [10.0, -30.0],          // 4: on the front
        [20.0, -30.0],          // 5: slower than 4, as good
        [f64::NAN, -50.0],      // 6: not a point
        [5.0, -25.0],           // 7: on the front
        [100.0, -31.0],         // 8: slowest, best: on the front
        [f64::INFINITY, -60.0], // 9: not a point either
    ];
    assert_eq!(non_dominated(&points), vec![0, 2, 7, 4, 8]);
    assert!(non_dominated(&[]).is_empty());
    // Exact ties keep the first.
    assert_eq!(non_dominated(&[[1.0, 1.0], [1.0, 1.0]]), vec![0]);
}
