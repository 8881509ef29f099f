//! `validate`, `export` and `validate --config` end to end, on a small plane-wave design
//! (160×120 pixels of 8 um, 2×2 hogels, a coarse 5 px/deg elemental sampling) so that the
//! reference kernel's one-view-per-pixel tiles render in seconds; the physics per pixel is
//! the full design's.

use crate::util::{SMALL_DESIGN, holodesign, holodesign_in_temp};
use serde_json::Value;

/// The tolerance the tests pass at. Against the reference made from the scene alone, compared
/// where the reference is lit, this design's kernel scores 12.3 dB at its 5 px/deg (14.1 at
/// 10, 16.6 at 30, 17.1 at 45): its 0.64 mm hogels widen each sample's spot by about
/// λz/w_h = 0.4 mm at 495 mm, which no angular sampling removes. Its 16-cell reference
/// converges to 37.9 dB, so it supports tolerances up to about 27 dB: the tests pass at 10 and
/// fail at 25. 5 px/deg keeps the expected intensity to 16 classes (64 at 10 px/deg, three
/// times the run time).
const TOLERANCE: [&str; 2] = ["--tolerance-db", "10"];

/// Every error `value` has against `schema/renderer.schema.json`, after checking the schema
/// itself against the JSON Schema 2020-12 meta-schema (the `jsonschema` crate).
fn schema_errors(value: &Value) -> Vec<String> {
    let schema: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/schema/renderer.schema.json"
        ))
        .unwrap(),
    )
    .unwrap();
    if let Err(e) = jsonschema::draft202012::meta::validate(&schema) {
        panic!("the schema is not a 2020-12 schema: {e}");
    }
    let validator = jsonschema::draft202012::new(&schema).unwrap();
    validator
        .iter_errors(value)
        .map(|e| format!("{}: {e}", e.instance_path()))
        .collect()
}

#[test]
fn validate_passes_and_fails_with_the_tolerance() {
    let out = holodesign()
        .args(["validate", "--scene", "occluders", "--fit", "--json", "-q"])
        .args(SMALL_DESIGN)
        .args(TOLERANCE)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let method = &report["methods"][0];
    assert_eq!(method["label"], "light-field/f32");
    assert_eq!(method["passed"], true);
    assert!(method["worst_psnr_db"].as_f64().unwrap() >= 10.0);
    // The reference converged well beyond the tolerance, and says what it is.
    assert!(report["reference"]["converged_db"].as_f64().unwrap() >= 20.0);
    assert_eq!(report["reference"]["id"].as_str().unwrap().len(), 16);
    // The centre is compared; the depth step's site is named with the reason it was not: on
    // this small SLM the crop (the pupil's footprint) is the whole SLM, the centre's pixels.
    let sites = report["sites"].as_array().unwrap();
    assert_eq!(sites.len(), 2);
    assert_eq!(sites[0]["site"], "centre");
    assert_eq!(sites[0]["compared"], true);
    assert_eq!(sites[1]["site"], "discontinuity");
    assert_eq!(sites[1]["compared"], false);
    assert!(
        sites[1]["why_not"]
            .as_str()
            .unwrap()
            .contains("same pixels as the centre")
    );
    // A site that does not exist is refused by name.
    let out = holodesign()
        .args([
            "validate",
            "--scene",
            "occluders",
            "--sites",
            "centre,nowhere",
            "-q",
        ])
        .args(SMALL_DESIGN)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("sites: 'nowhere' is not centre"));
    // The occluders are deeper than one depth of field: near, middle and far.
    let depths = &method["tiles"][0]["depths"][0]["per_depth"];
    assert_eq!(depths.as_array().unwrap().len(), 3, "near, middle, far");
    // The kernel misses a 25 dB tolerance the reference supports: exit 1, a check that failed.
    holodesign()
        .args(["validate", "--scene", "occluders", "--fit", "-q"])
        .args(["--tolerance-db", "25"])
        .args(SMALL_DESIGN)
        .assert()
        .code(1);
    // A tolerance the reference cannot support is refused, naming the sampling to raise.
    let out = holodesign()
        .args(["validate", "--scene", "occluders", "--fit", "-q"])
        .args(["--tolerance-db", "200"])
        .args(SMALL_DESIGN)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("has not converged"));
}

#[test]
fn export_writes_a_config_that_matches_the_schema_and_revalidates() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("renderer.json");
    holodesign()
        .args(["export", "--scene", "occluders", "--fit", "-q", "-o"])
        .arg(&path)
        .args(SMALL_DESIGN)
        .args(TOLERANCE)
        .assert()
        .success();
    let text = std::fs::read_to_string(&path).unwrap();
    let config: Value = serde_json::from_str(&text).unwrap();
    let errors = schema_errors(&config);
    assert!(errors.is_empty(), "{errors:#?}");
    // The schema can fail: an unknown key and a missing hash are each an error.
    let mut extra = config.clone();
    extra["slm"]["gamma"] = 2.2.into();
    extra.as_object_mut().unwrap().remove("content_sha256");
    let errors = schema_errors(&extra);
    assert_eq!(errors.len(), 2, "{errors:#?}");
    assert_eq!(config["layout"]["hogels"].as_array().unwrap().len(), 4);
    assert_eq!(config["kernel"]["method"], "light-field/f32");
    // What the re-check needs to compare where the export did: the sites asked for, and
    // whether the focus depths were given or chosen per site.
    assert_eq!(
        config["validation"]["sites"],
        serde_json::json!(["centre", "discontinuity"])
    );
    assert_eq!(config["validation"]["focus_given"], false);
    holodesign()
        .args(["validate", "-q", "--config"])
        .arg(&path)
        .assert()
        .success();
    // A config from another schema version is refused, naming the field.
    let mut other = config.clone();
    other["schema_version"] = 1.into();
    let bad = dir.path().join("other.json");
    std::fs::write(&bad, other.to_string()).unwrap();
    let out = holodesign()
        .args(["validate", "-q", "--config"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("schema_version"));
    // A tightened tolerance that the design no longer meets fails the re-check.
    let mut strict = config;
    strict["validation"]["tolerance_psnr_db"] = 25.0.into();
    let strict_path = dir.path().join("strict.json");
    std::fs::write(&strict_path, strict.to_string()).unwrap();
    holodesign()
        .args(["validate", "-q", "--config"])
        .arg(&strict_path)
        .assert()
        .code(1);
}

#[test]
fn export_refuses_a_design_that_did_not_pass() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("renderer.json");
    let out = holodesign()
        .args([
            "export",
            "--scene",
            "occluders",
            "--fit",
            "-q",
            "--tolerance-db",
            "25",
            "-o",
        ])
        .arg(&path)
        .args(SMALL_DESIGN)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("refuses"));
    assert!(!path.exists(), "nothing written");
}

#[test]
fn bad_methods_are_refused_by_name() {
    let out = holodesign()
        .args(["validate", "--methods", "light-field/f16", "-q"])
        .args(SMALL_DESIGN)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("method") && err.contains("f16"), "{err}");
}

#[test]
fn hogel_predicts_measures_and_recommends_the_cheapest_that_passes() {
    let (dir, mut hogel) = holodesign_in_temp();
    hogel
        .args(["hogel", "--scene", "occluders", "-q", "-o", "."])
        .args([
            "--pitch-um",
            "8",
            "--resolution",
            "160x120",
            "--angular-sampling-ppd",
            "10",
        ])
        .args(TOLERANCE)
        .assert()
        .success();
    let csv = std::fs::read_to_string(dir.path().join("hogels.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    // 1.28, 0.64 and 0.32 mm hogels divide the 160 px width.
    assert_eq!(rows.len(), 3, "{csv}");
    assert!(dir.path().join("hogels.png").exists());
    let summary = std::fs::read_to_string(dir.path().join("summary.md")).unwrap();
    assert!(summary.contains("that meets 10 dB"), "{summary}");
    let config: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("renderer.json")).unwrap())
            .unwrap();
    assert_eq!(config["validation"]["tolerance_psnr_db"], 10.0);
}

/// Every command that computes holograms takes the same method labels, in the one grammar of
/// `cgh::method`: one list of labels (every kernel, both precisions, the distance, window and
/// angle-test settings, every encoding and a layer count) runs through `hologram`,
/// `reconstruct` and `validate`, and a bad label is refused by each with the same message.
/// On the small design above (the reference's one view per pixel keeps it to seconds).
#[test]
fn one_label_list_runs_through_hologram_reconstruct_and_validate() {
    let labels = [
        "light-field/f32",
        "light-field/f64/fresnel",
        "light-field/f64/no-window/no-angle-test",
        "reference",
        "center-camera/f32/phase-only",
        "single-hogel/f64/quantized:4",
        "layer/4/double-phase",
    ];
    let dir = tempfile::tempdir().unwrap();
    for label in labels {
        let out = dir.path().join("h");
        holodesign()
            .args([
                "hologram",
                "--scene",
                "occluders",
                "--fit",
                "--method",
                label,
            ])
            .args(SMALL_DESIGN)
            .arg("-o")
            .arg(&out)
            .assert()
            .success();
        holodesign()
            .args([
                "reconstruct",
                "--scene",
                "occluders",
                "--fit",
                "--method",
                label,
            ])
            .args(["--focus-mm", "60", "-o"])
            .arg(dir.path().join("r"))
            .args(SMALL_DESIGN)
            .assert()
            .success();
        let index: Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("r/index.json")).unwrap())
                .unwrap();
        assert_eq!(
            index["source"]["method"].as_str().unwrap(),
            label
                .parse::<holodesign::cgh::Method>()
                .unwrap()
                .to_string()
        );
    }
    // The reference kernel's one-pixel hogels would be split into classes of one pixel's
    // samples each, too many to run here: `validate` takes its label (refused below on the
    // reference's convergence, which comes first, not on the label), the others run.
    let out = holodesign()
        .args([
            "validate",
            "-q",
            "--scene",
            "occluders",
            "--fit",
            "--method",
            "reference",
        ])
        .args(["--tolerance-db", "200"])
        .args(SMALL_DESIGN)
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("has not converged"));
    let labels: Vec<&str> = labels.into_iter().filter(|l| *l != "reference").collect();
    let out = holodesign()
        .args(["validate", "--json", "-q", "--scene", "occluders", "--fit"])
        .args(["--method", &labels.join(",")])
        .args(SMALL_DESIGN)
        .args(TOLERANCE)
        .output()
        .unwrap();
    assert!(out.status.code().unwrap() <= 1, "{:?}", out);
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let validated: Vec<&str> = report["methods"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["label"].as_str().unwrap())
        .collect();
    let canonical: Vec<String> = labels
        .iter()
        .map(|l| l.parse::<holodesign::cgh::Method>().unwrap().to_string())
        .collect();
    assert_eq!(validated, canonical);
    for command in ["hologram", "reconstruct", "validate"] {
        let out = holodesign()
            .args([
                command,
                "--scene",
                "occluders",
                "--method",
                "light-field/f16",
            ])
            .args(SMALL_DESIGN)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{command}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("method: 'f16' in 'light-field/f16' is not a method setting"),
            "{command}: {err}"
        );
    }
}

/// An encoded method whose encoding comparison has nothing to compare (here a 4 px/deg light
/// field that leaves the 32 px crop dark for one draw) keeps its complex field's score: it
/// once passed at +inf dB, the worst taken only over the depths the encoding compared.
#[test]
fn an_encoding_with_nothing_to_compare_keeps_the_complex_score() {
    let out = holodesign()
        .args(["validate", "--scene", "plane", "--json", "-q"])
        .args(["--illumination", "plane", "--pitch-um", "8"])
        .args(["--resolution", "240x120", "--wavelength-nm", "532"])
        .args(["--angular-sampling-ppd", "4", "--hogels", "2x1"])
        .args(["--reference-px", "32"])
        .args(["--method", "light-field/f32,light-field/f32/phase-only"])
        .output()
        .unwrap();
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let methods = report["methods"].as_array().unwrap();
    let complex = methods[0]["worst_psnr_db"].as_f64().unwrap();
    let encoded = methods[1]["worst_psnr_db"].as_f64();
    assert!(
        encoded.is_some_and(|db| db.is_finite() && db <= complex + 1e-9),
        "complex {complex} dB, phase-only {:?}",
        methods[1]["worst_psnr_db"]
    );
    assert_eq!(methods[1]["passed"], methods[0]["passed"]);
}

/// The reference hologram (`--reference-hologram`, `validate::exact`) on this design: built,
/// converged beyond the tolerance + 10 dB against twice its spacing (measured 44.9 dB), and
/// reported against the ideal image. Measured 30.4 dB there: the crop here (1.3 mm) is a third
/// of the 4 mm pupil's footprint, and the coherent diffraction of its edges, which the
/// hologram has and the ideal image's geometric crop leaves out, is what differs. Without the
/// flag there is no `ideal` record.
#[test]
fn the_reference_hologram_is_reported_against_the_ideal_image() {
    let run = |extra: &[&str]| -> Value {
        let out = holodesign()
            .args(["validate", "--scene", "occluders", "--fit", "--json", "-q"])
            .args(SMALL_DESIGN)
            .args(TOLERANCE)
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let report = run(&["--reference-hologram", "2"]);
    let ideal = &report["ideal"];
    // Converged by the issue's rule, the tolerance + 10 dB at the default 30 dB (45.9 dB
    // measured).
    assert!(ideal["converged_db"].as_f64().unwrap() >= 40.0, "{ideal}");
    let psnr = ideal["psnr_db"].as_f64().unwrap();
    assert!((25.0..40.0).contains(&psnr), "{ideal}");
    assert!(ideal["emitters"].as_u64().unwrap() > 100);
    assert!(ideal["classes"].as_u64().unwrap() > 10);
    assert_eq!(ideal["spacing_px"], 2.0);
    // The candidate and the reference are those of a run without it.
    let plain = run(&[]);
    assert_eq!(plain["ideal"], Value::Null);
    assert_eq!(plain["reference"]["id"], report["reference"]["id"]);
    assert_eq!(
        plain["methods"][0]["worst_psnr_db"],
        report["methods"][0]["worst_psnr_db"]
    );
}

/// Issue 19: a method's phase model is a setting of its label, and the record names it with
/// its cost (the classes of its expected intensity). On the small design: the same kernel
/// under each of the four models, one validation; each record carries its model, the surface
/// cell's size (half of the 5 px/deg sample angle: 6 arcmin), and a deterministic model
/// (zero, smooth) its single class. (That the model changes the score is shown on the
/// prototype in `tests/it/validation.rs`; this design's 12.3 dB is set by its 0.64 mm hogels.)
#[test]
fn each_method_carries_its_phase_model_into_the_record() {
    let labels = [
        "light-field/f32/phase:sample",
        "light-field/f32/phase:surface",
        "light-field/f32/phase:smooth",
        "light-field/f32/phase:zero",
    ];
    let out = holodesign()
        .args(["validate", "--json", "-q", "--scene", "occluders", "--fit"])
        .args(["--sites", "centre", "--timing-s", "0"])
        .args(["--method", &labels.join(",")])
        .args(SMALL_DESIGN)
        .args(TOLERANCE)
        .output()
        .unwrap();
    assert!(out.status.code().unwrap() <= 1, "{:?}", out);
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let methods = report["methods"].as_array().unwrap();
    let got: Vec<(&str, &str)> = methods
        .iter()
        .map(|m| (m["label"].as_str().unwrap(), m["phase"].as_str().unwrap()))
        .collect();
    assert_eq!(
        got,
        labels
            .iter()
            .zip(["sample", "surface", "smooth", "zero"])
            .map(|(l, p)| (*l, p))
            .collect::<Vec<_>>()
    );
    let cell = methods[1]["phase_cell_arcmin"].as_f64().unwrap();
    assert!((cell - 6.0).abs() < 1e-9, "{cell}");
    assert!(methods[0]["phase_cell_arcmin"].is_null());
    for m in &methods[2..] {
        assert_eq!(m["subsets"].as_u64(), Some(1), "{}", m["label"]);
    }
    // The random models average over classes.
    assert!(methods[0]["subsets"].as_u64().unwrap() > 1);
    assert!(methods[1]["subsets"].as_u64().unwrap() > 1);
}
