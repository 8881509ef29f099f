//! End-to-end tests of `holodesign model`: the built binary, its exit codes (0 success, 1 a
//! `--check` failed, 2 usage or input error), its table and its JSON object.

use std::path::{Path, PathBuf};

use serde_json::Value;

// ---------------------------------------------------------------------------------------------
// Running the binary
// ---------------------------------------------------------------------------------------------

/// One finished run of the binary.
struct Run {
    args: Vec<String>,
    code: i32,
    stdout: String,
    stderr: String,
}

impl Run {
    fn describe(&self) -> String {
        format!(
            "holodesign {}\n  exit {}\n  stdout: {}\n  stderr: {}",
            self.args.join(" "),
            self.code,
            self.stdout,
            self.stderr
        )
    }

    fn assert_no_panic(&self) -> &Self {
        assert!(
            !self.stderr.contains("panicked") && self.code != 101,
            "the binary panicked:\n{}",
            self.describe()
        );
        self
    }

    fn assert_code(&self, code: i32) -> &Self {
        self.assert_no_panic();
        assert_eq!(
            self.code,
            code,
            "unexpected exit status:\n{}",
            self.describe()
        );
        self
    }

    fn json(&self) -> Value {
        serde_json::from_str(&self.stdout)
            .unwrap_or_else(|e| panic!("stdout is not one JSON value ({e}):\n{}", self.describe()))
    }
}

fn holodesign(args: &[&str]) -> Run {
    let output = crate::util::holodesign()
        .args(args)
        .output()
        .expect("the binary runs");
    Run {
        args: args.iter().map(|s| s.to_string()).collect(),
        code: output
            .status
            .code()
            .expect("the binary exited (not killed by a signal)"),
        stdout: String::from_utf8(output.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8(output.stderr).expect("stderr is UTF-8"),
    }
}

/// `holodesign model ARGS`.
fn model(args: &[&str]) -> Run {
    let mut all = vec!["model"];
    all.extend_from_slice(args);
    holodesign(&all)
}

/// `holodesign model ARGS --json`, which must succeed; the parsed object.
fn model_json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.push("--json");
    let run = model(&all);
    run.assert_code(0);
    let v = run.json();
    assert!(
        v.is_object(),
        "--json prints one object:\n{}",
        run.describe()
    );
    v
}

/// `holodesign model ARGS`, which must fail with an input error (exit 2) whose message names
/// one of `names`, print nothing on stdout and not panic.
fn assert_input_error(args: &[&str], names: &[&str]) -> Run {
    let run = model(args);
    run.assert_code(2);
    assert!(
        names.iter().any(|n| run.stderr.contains(n)),
        "the message should name one of {names:?}:\n{}",
        run.describe()
    );
    assert!(
        run.stdout.is_empty(),
        "an input error prints no result:\n{}",
        run.describe()
    );
    run
}

// ---------------------------------------------------------------------------------------------
// Reading the JSON
// ---------------------------------------------------------------------------------------------

fn f(v: &Value, key: &str) -> f64 {
    v.get(key)
        .unwrap_or_else(|| panic!("key `{key}` missing in {v}"))
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number: {}", v[key]))
}

fn s<'a>(v: &'a Value, key: &str) -> &'a str {
    v.get(key)
        .unwrap_or_else(|| panic!("key `{key}` missing in {v}"))
        .as_str()
        .unwrap_or_else(|| panic!("`{key}` is not a string: {}", v[key]))
}

fn is_null(v: &Value, key: &str) -> bool {
    v.get(key)
        .unwrap_or_else(|| panic!("key `{key}` missing in {v}"))
        .is_null()
}

fn arr<'a>(v: &'a Value, key: &str) -> &'a Vec<Value> {
    v.get(key)
        .unwrap_or_else(|| panic!("key `{key}` missing in {v}"))
        .as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array: {}", v[key]))
}

fn nums(v: &Value, key: &str) -> Vec<f64> {
    arr(v, key)
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn assert_close(actual: f64, expected: f64, tolerance: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: {actual} is not within {tolerance} of {expected}"
    );
}

fn unmet_requirements(report: &Value) -> Vec<&str> {
    arr(report, "unmet")
        .iter()
        .map(|u| s(u, "requirement"))
        .collect()
}

fn wavelengths(report: &Value) -> Vec<f64> {
    arr(report, "per_wavelength")
        .iter()
        .map(|m| f(m, "wavelength_nm"))
        .collect()
}

/// The metric keys every wavelength carries (and the top level repeats for the first).
const METRIC_KEYS: &[&str] = &[
    "wavelength_nm",
    "max_deflection_deg",
    "fov_deg",
    "fov_diag_deg",
    "eye_relief_min_mm",
    "eye_relief_min_width_mm",
    "eye_box_mm",
    "viewing_zone_near_mm",
    "viewing_zone_far_mm",
    "dof_mm",
    "pitch_bound_width_mm",
    "regime",
    "camera_offset_z_mm",
    "error_free_fraction",
    "elemental_px",
    "pairs_per_hologram",
    "point_resolution_um",
];

/// Metric keys that are always numbers, whatever the illumination: a `null` here would be a
/// NaN or infinity that serde_json turned into `null`.
const ALWAYS_NUMBERS: &[&str] = &[
    "wavelength_nm",
    "max_deflection_deg",
    "fov_deg",
    "fov_vert_deg",
    "fov_diag_deg",
    "eye_relief_min_mm",
    "dof_plane_mm",
    "camera_offset_z_mm",
    "hogel_cone_deg",
    "hogel_cone_y_deg",
    "error_free_fraction",
    "error_free_fraction_2d",
    "window_fraction",
    "elemental_px",
    "elemental_px_y",
    "elemental_px_max",
    "window_px",
    "window_px_y",
    "rendered_views",
    "light_field_px",
    "pairs_per_hologram",
];

/// Metrics only a plane-wave display has.
const PLANE_ONLY: &[&str] = &[
    "eye_relief_min_width_mm",
    "eye_relief_min_height_mm",
    "eye_relief_for_eye_box_mm",
];

/// Metrics only a converging-wave display has, and always has.
const SPHERICAL_ALWAYS: &[&str] = &[
    "eye_relief_mm",
    "eye_box_mm",
    "focal_length_mm",
    "f_number",
    "eye_relief_pitch_mm",
    "focal_length_min_mm",
    "fov_max_deg",
    "angular_resolution_arcmin",
];

/// Metrics only a converging-wave display can have (possibly null there too).
const SPHERICAL_ONLY: &[&str] = &[
    "focal_length_mm",
    "f_number",
    "viewing_zone_near_mm",
    "viewing_zone_far_mm",
    "viewing_zone_near_status",
    "viewing_zone_far_status",
    "eye_relief_pitch_mm",
    "eye_relief_lens_mm",
    "pitch_bound_width_mm",
    "regime",
    "focal_length_min_mm",
    "fov_max_deg",
    "angular_resolution_arcmin",
    "point_plane_equivalent_depth_mm",
    "point_angular_resolution_arcmin",
];

/// Every number in the tree is finite (paths of the ones that are not).
fn non_finite(v: &Value, path: &str, out: &mut Vec<String>) {
    match v {
        Value::Number(n) if !n.as_f64().is_some_and(f64::is_finite) => {
            out.push(format!("{path} = {n}"));
        }
        Value::Array(items) => {
            for (i, x) in items.iter().enumerate() {
                non_finite(x, &format!("{path}[{i}]"), out);
            }
        }
        Value::Object(map) => {
            for (k, x) in map {
                non_finite(x, &format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

/// A token `inf`, `infinity` or `nan` (any case), as Rust prints non-finite floats.
fn non_finite_words(text: &str) -> Vec<String> {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| {
            ["inf", "infinity", "nan"]
                .iter()
                .any(|bad| w.eq_ignore_ascii_case(bad))
        })
        .map(String::from)
        .collect()
}

/// The nulls of one wavelength's metrics are the ones its illumination explains; every
/// other metric is a number. A NaN or infinity becomes `null` in serde_json, so a `null`
/// where a number belongs is how a non-finite value shows in the JSON.
fn check_metrics(m: &Value, spherical: bool, path: &str, problems: &mut Vec<String>) {
    let mut need = |ok: bool, what: String| {
        if !ok {
            problems.push(format!("{path}: {what}"));
        }
    };
    let number = |k: &str| m.get(k).is_some_and(Value::is_number);
    let null = |k: &str| m.get(k).is_some_and(Value::is_null);
    for k in METRIC_KEYS {
        need(m.get(*k).is_some(), format!("key `{k}` missing"));
    }
    for k in ALWAYS_NUMBERS {
        need(
            number(k),
            format!("`{k}` should be a number, is {:?}", m.get(*k)),
        );
    }
    let case = m
        .get("point_resolution_case")
        .filter(|c| !c.is_null())
        .is_some();
    need(
        number("point_resolution_um") == case,
        format!(
            "point_resolution_um ({:?}) is a number exactly when point_resolution_case ({:?}) is set",
            m.get("point_resolution_um"),
            m.get("point_resolution_case")
        ),
    );
    if spherical {
        for k in SPHERICAL_ALWAYS {
            need(
                number(k),
                format!("spherical: `{k}` should be a number, is {:?}", m.get(*k)),
            );
        }
        for k in PLANE_ONLY {
            need(
                null(k),
                format!("spherical: `{k}` should be null, is {:?}", m.get(*k)),
            );
        }
        need(
            m.get("regime")
                .and_then(Value::as_str)
                .is_some_and(|r| r == "pitch" || r == "lens"),
            format!(
                "spherical: regime is pitch or lens, is {:?}",
                m.get("regime")
            ),
        );
        for side in ["near", "far"] {
            let status = m
                .get(format!("viewing_zone_{side}_status"))
                .and_then(Value::as_str);
            need(
                matches!(status, Some("bounded" | "unbounded" | "undefined")),
                format!("viewing_zone_{side}_status is {status:?}"),
            );
            need(
                number(&format!("viewing_zone_{side}_mm")) == (status == Some("bounded")),
                format!("viewing_zone_{side}_mm is a number exactly when its side is bounded"),
            );
        }
        let unlimited = m.get("dof_unlimited").and_then(Value::as_bool);
        need(unlimited.is_some(), "dof_unlimited is a bool".into());
        need(
            number("dof_mm") == (unlimited == Some(false)),
            format!(
                "dof_mm ({:?}) is a number exactly when the DoF is limited",
                m.get("dof_mm")
            ),
        );
        need(
            number("point_plane_equivalent_depth_mm") != null("point_plane_equivalent_depth_mm"),
            "point_plane_equivalent_depth_mm is a number or null".into(),
        );
        need(
            number("point_angular_resolution_arcmin") == case,
            "point_angular_resolution_arcmin is a number exactly when the point is resolved".into(),
        );
    } else {
        for k in [
            "eye_relief_min_width_mm",
            "eye_relief_min_height_mm",
            "eye_relief_for_eye_box_mm",
            "dof_mm",
        ] {
            need(
                number(k),
                format!("plane: `{k}` should be a number, is {:?}", m.get(k)),
            );
        }
        for k in SPHERICAL_ONLY {
            need(
                null(k),
                format!("plane: `{k}` should be null, is {:?}", m.get(k)),
            );
        }
        need(
            number("eye_box_mm") == number("eye_relief_mm"),
            "plane: eye_box_mm is a number exactly when an eye relief is given".into(),
        );
    }
}

/// Run a design as JSON and as a table and check that nothing in either is NaN or infinite
/// (directly, or hidden as a `null` where a number belongs). Returns the JSON.
fn assert_all_finite(args: &[&str]) -> Value {
    let json = model(&[args, &["--json"]].concat());
    json.assert_code(0);
    let report = json.json();
    let json_text = json.stdout;
    let table = model(args);
    table.assert_code(0);

    let mut problems = Vec::new();
    non_finite(&report, "$", &mut problems);
    for (label, text) in [("json", &json_text), ("table", &table.stdout)] {
        if text.contains("NaN") || !non_finite_words(text).is_empty() {
            problems.push(format!(
                "{label} output contains {:?}",
                non_finite_words(text)
            ));
        }
    }
    let spherical = s(&report, "illumination") == "spherical";
    check_metrics(&report, spherical, "$", &mut problems);
    for (i, m) in arr(&report, "per_wavelength").iter().enumerate() {
        check_metrics(
            m,
            spherical,
            &format!("$.per_wavelength[{i}]"),
            &mut problems,
        );
    }
    for key in [
        "pitch_um",
        "eye_box_required_mm",
        "f_number_min",
        "angular_sampling_ppd",
        "pairs_per_frame",
    ] {
        if !report[key].is_number() {
            problems.push(format!("$.{key} should be a number, is {}", report[key]));
        }
    }
    for key in [
        "pitch_um",
        "width_mm",
        "height_mm",
        "diagonal_mm",
        "magnification",
    ] {
        if !report["effective_slm"][key].is_number() {
            problems.push(format!("$.effective_slm.{key} should be a number"));
        }
    }
    assert!(
        problems.is_empty(),
        "model {}:\n  {}",
        args.join(" "),
        problems.join("\n  ")
    );
    report
}

const PLANE_8UM: &[&str] = &["--pitch-um", "8", "--resolution", "1920x1080"];
const TILED_GAEA: &[&str] = &[
    "--pitch-um",
    "3.74",
    "--resolution",
    "4094x2464",
    "--tiles",
    "3x1",
    "--illumination",
    "spherical",
    "--eye-box-mm",
    "5",
    "--wavelength-nm",
    "532",
];

fn with(base: &[&str], more: &[&str]) -> Vec<String> {
    base.iter().chain(more).map(|s| s.to_string()).collect()
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write the design file");
    path
}

// ---------------------------------------------------------------------------------------------
// The default: the prototype
// ---------------------------------------------------------------------------------------------

#[test]
fn no_arguments_prints_the_prototype_table_with_the_442nm_eye_box_unmet() {
    let run = model(&[]);
    run.assert_code(0);
    let out = &run.stdout;
    assert!(
        out.contains("prototype"),
        "the table names the design:\n{out}"
    );
    assert!(
        out.lines().next().unwrap_or("").contains("prototype"),
        "the header names it:\n{out}"
    );
    for nm in ["642 nm", "515 nm", "442 nm"] {
        assert!(out.contains(nm), "a column for {nm}:\n{out}");
    }
    let (_, unmet) = out
        .split_once("Unmet requirements:")
        .unwrap_or_else(|| panic!("the prototype misses a requirement:\n{out}"));
    let lines: Vec<&str> = unmet
        .lines()
        .filter(|l| l.trim_start().starts_with("- "))
        .collect();
    assert!(
        lines
            .iter()
            .any(|l| l.contains("442 nm") && l.contains("eye box")),
        "an unmet line names the 442 nm eye box: {lines:?}"
    );
    assert!(
        !lines
            .iter()
            .any(|l| l.contains("642 nm") || l.contains("515 nm")),
        "642 and 515 nm meet the 10 mm eye box: {lines:?}"
    );
    assert!(!out.contains("All requirements met"));
    assert!(run.stderr.is_empty(), "nothing on stderr: {}", run.stderr);
}

#[test]
fn no_arguments_json_has_every_key_three_wavelengths_and_the_442nm_unmet_entry() {
    let r = model_json(&[]);
    for key in [
        "max_deflection_deg",
        "fov_deg",
        "fov_diag_deg",
        "eye_relief_min_mm",
        "eye_relief_min_width_mm",
        "eye_box_mm",
        "viewing_zone_near_mm",
        "viewing_zone_far_mm",
        "dof_mm",
        "pitch_bound_width_mm",
        "regime",
        "hogels_x",
        "hogels_y",
        "camera_offset_z_mm",
        "error_free_fraction",
        "elemental_px",
        "pairs_per_hologram",
        "per_wavelength",
        "unmet",
    ] {
        assert!(r.get(key).is_some(), "top-level key `{key}` missing");
    }
    assert_eq!(s(&r, "design"), "prototype");
    assert_eq!(r["hogels_x"], 16);
    assert_eq!(r["hogels_y"], 9);

    let per = arr(&r, "per_wavelength");
    assert_eq!(per.len(), 3);
    for (m, nm) in per.iter().zip([642.0, 515.0, 442.0]) {
        assert_close(f(m, "wavelength_nm"), nm, 1e-6, "per_wavelength order");
        for key in METRIC_KEYS {
            assert!(
                m.get(*key).is_some(),
                "per_wavelength {nm} nm lacks `{key}`"
            );
        }
    }
    // Each entry has the same keys, and the top level repeats the first wavelength's.
    let keys = |m: &Value| m.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&per[0]), keys(&per[1]));
    assert_eq!(keys(&per[0]), keys(&per[2]));
    for (key, value) in per[0].as_object().unwrap() {
        assert_eq!(
            &r[key], value,
            "top-level `{key}` repeats the first wavelength's"
        );
    }

    let unmet = arr(&r, "unmet");
    let eye_box: Vec<&Value> = unmet
        .iter()
        .filter(|u| s(u, "requirement") == "eye_box")
        .collect();
    assert_eq!(
        eye_box.len(),
        1,
        "only 442 nm misses the eye box: {unmet:?}"
    );
    let u = eye_box[0];
    assert_close(
        f(u, "wavelength_nm"),
        442.0,
        1e-6,
        "unmet eye box wavelength",
    );
    assert_close(f(u, "required"), 10.0, 1e-9, "required eye box");
    assert!(f(u, "actual") < 10.0);
    assert_close(f(u, "short_by"), 10.0 - f(u, "actual"), 1e-9, "short_by");
    assert_eq!(s(u, "unit"), "mm");
    assert!(s(u, "message").contains("442"));
    // The eye box per wavelength: above 10 mm at 642 and 515 nm, below at 442 nm.
    assert!(f(&per[0], "eye_box_mm") >= 10.0 && f(&per[1], "eye_box_mm") >= 10.0);
    assert!(f(&per[2], "eye_box_mm") < 10.0);
}

#[test]
fn no_arguments_is_the_builtin_prototype() {
    assert_eq!(model_json(&[]), model_json(&["--design", "prototype"]));
    assert_eq!(model(&["--design", "prototype"]).stdout, model(&[]).stdout);
}

#[test]
fn json_is_exactly_one_object_and_the_table_is_not_json() {
    let run = model(&["--json"]);
    run.assert_code(0);
    let mut stream = serde_json::Deserializer::from_str(&run.stdout).into_iter::<Value>();
    assert!(
        stream
            .next()
            .expect("one value")
            .expect("valid JSON")
            .is_object()
    );
    assert!(stream.next().is_none(), "nothing after the object");
    assert!(serde_json::from_str::<Value>(&model(&[]).stdout).is_err());
}

// ---------------------------------------------------------------------------------------------
// Point resolution
// ---------------------------------------------------------------------------------------------

#[test]
fn point_resolution_is_reported_only_with_a_point_depth() {
    let without = model_json(PLANE_8UM);
    assert!(is_null(&without, "point_resolution_um"));
    assert!(is_null(&without, "point_resolution_case"));
    assert!(!model(PLANE_8UM).stdout.contains("Point resolution"));

    // Near the SLM the cone lies inside it: frequency-limited, Δx = Δp.
    let near = model_json(&refs(&with(PLANE_8UM, &["--point-depth-mm", "50"])));
    assert_close(
        f(&near, "point_resolution_um"),
        8.0,
        1e-6,
        "frequency-limited Δx = Δp",
    );
    assert_eq!(s(&near, "point_resolution_case"), "frequency-limited");
    let table = model(&refs(&with(PLANE_8UM, &["--point-depth-mm", "50"])));
    table.assert_code(0);
    assert!(
        table.stdout.contains("Point resolution"),
        "{}",
        table.stdout
    );

    // Far away the cone covers the SLM: spatially limited, Δx = z0·λ/w_s.
    let far = model_json(&refs(&with(PLANE_8UM, &["--point-depth-mm", "10000"])));
    assert_eq!(s(&far, "point_resolution_case"), "spatially-limited");
    let expected_um = 10.0 * 532e-9 / 15.36e-3 * 1e6;
    assert_close(
        f(&far, "point_resolution_um"),
        expected_um,
        1e-6 * expected_um,
        "eq. 25",
    );

    // A lateral offset (given with `=`: see the ignored test on negative numbers).
    let off = model_json(&refs(&with(
        PLANE_8UM,
        &["--point-depth-mm", "50", "--point-x-mm=-3"],
    )));
    assert!(f(&off, "point_resolution_um") > 0.0);

    // Every wavelength of the prototype, through its eyepiece.
    let proto = model_json(&["--design", "prototype", "--point-depth-mm", "100"]);
    for m in arr(&proto, "per_wavelength") {
        assert!(f(m, "point_resolution_um") > 0.0, "{m}");
        assert!(f(m, "point_plane_equivalent_depth_mm") > 0.0, "{m}");
        assert!(f(m, "point_angular_resolution_arcmin") > 0.0, "{m}");
    }
}

#[test]
fn a_point_whose_cone_misses_the_slm_is_null_not_nan() {
    let r = assert_all_finite(&refs(&with(
        PLANE_8UM,
        &["--point-depth-mm", "50", "--point-x-mm", "1000"],
    )));
    assert!(is_null(&r, "point_resolution_um"));
    assert!(is_null(&r, "point_resolution_case"));
}

// ---------------------------------------------------------------------------------------------
// No NaN, no infinity; null where a metric does not apply
// ---------------------------------------------------------------------------------------------

#[test]
fn every_number_is_finite_across_designs() {
    let owned: Vec<Vec<String>> = vec![
        vec![],
        with(&[], &["--design", "prototype", "--point-depth-mm", "100"]),
        with(
            &[],
            &[
                "--design",
                "prototype",
                "--no-eyepiece",
                "--eye-relief-mm",
                "400",
            ],
        ),
        with(PLANE_8UM, &[]),
        with(PLANE_8UM, &["--eye-relief-mm", "100"]),
        with(
            PLANE_8UM,
            &[
                "--eye-relief-mm",
                "1000",
                "--point-depth-mm",
                "500",
                "--point-x-mm",
                "5",
            ],
        ),
        with(
            PLANE_8UM,
            &["--wavelength-nm", "642,515,442", "--hogels", "1x1"],
        ),
        // Extreme short focus: eq. 8's asin argument exceeds 1 at the SLM's edge.
        with(
            &[
                "--pitch-um",
                "2",
                "--resolution",
                "4000x2000",
                "--illumination",
                "spherical",
            ],
            &["--focal-length-mm", "2"],
        ),
        with(
            &[
                "--pitch-um",
                "2",
                "--resolution",
                "4000x2000",
                "--illumination",
                "spherical",
            ],
            &["--focal-length-mm", "2", "--point-depth-mm", "10"],
        ),
        // Weakly converging: the far side of the viewing zone is unbounded.
        with(
            &[
                "--pitch-um",
                "2",
                "--resolution",
                "4000x2000",
                "--illumination",
                "spherical",
            ],
            &["--focal-length-mm", "5000", "--point-depth-mm", "1000"],
        ),
        with(
            PLANE_8UM,
            &["--illumination", "spherical", "--focal-length-mm", "5000"],
        ),
        // The automatic focal length, three wavelengths.
        with(
            &[
                "--pitch-um",
                "3.74",
                "--resolution",
                "3840x2160",
                "--illumination",
                "spherical",
            ],
            &["--wavelength-nm", "642,515,442"],
        ),
        // A converging wave into an eyepiece.
        with(
            PLANE_8UM,
            &[
                "--illumination",
                "spherical",
                "--focal-length-mm",
                "60",
                "--eyepiece-mm",
                "75,50",
            ],
        ),
        with(TILED_GAEA, &[]),
        // A pitch just above half the wavelength: 88.5° deflection, still finite.
        with(
            &[
                "--pitch-um",
                "0.2661",
                "--wavelength-nm",
                "532",
                "--resolution",
                "1920x1080",
            ],
            &[],
        ),
        with(
            &[
                "--pitch-um",
                "0.2661",
                "--wavelength-nm",
                "532",
                "--resolution",
                "1920x1080",
            ],
            &["--illumination", "spherical"],
        ),
        // Tiny and huge scenes.
        with(PLANE_8UM, &["--depth-range-mm", "0.001,0.002"]),
        with(
            PLANE_8UM,
            &["--depth-range-mm", "1,1e9", "--eye-box-mm", "1e6"],
        ),
    ];
    for args in &owned {
        assert_all_finite(&refs(args));
    }
}

#[test]
fn extreme_short_focus_reports_the_near_viewing_zone_undefined() {
    let args = [
        "--pitch-um",
        "2",
        "--resolution",
        "4000x2000",
        "--illumination",
        "spherical",
        "--focal-length-mm",
        "2",
    ];
    let r = assert_all_finite(&args);
    assert_eq!(s(&r, "viewing_zone_near_status"), "undefined");
    assert!(
        is_null(&r, "viewing_zone_near_mm"),
        "an undefined side has no distance"
    );
    assert!(
        is_null(&r, "eye_relief_min_width_mm"),
        "spherical: no plane-wave eye relief"
    );
    assert!(
        unmet_requirements(&r).contains(&"viewing_zone_near"),
        "{:?}",
        unmet_requirements(&r)
    );
    let table = model(&args);
    assert!(
        table.stdout.contains("lengthen the focal length"),
        "{}",
        table.stdout
    );
}

#[test]
fn weak_convergence_reports_the_far_viewing_zone_unbounded() {
    let args = [
        "--pitch-um",
        "2",
        "--resolution",
        "4000x2000",
        "--illumination",
        "spherical",
        "--focal-length-mm",
        "5000",
    ];
    let r = assert_all_finite(&args);
    assert_eq!(s(&r, "viewing_zone_far_status"), "unbounded");
    assert!(is_null(&r, "viewing_zone_far_mm"));
    assert_eq!(s(&r, "viewing_zone_near_status"), "bounded");
    assert!(f(&r, "viewing_zone_near_mm") > 0.0);
    assert!(model(&args).stdout.contains("unbounded"));
}

#[test]
fn inapplicable_metrics_are_null_but_present() {
    let plane = model_json(PLANE_8UM);
    assert_eq!(s(&plane, "illumination"), "plane");
    for key in [
        "eye_box_mm",
        "eye_relief_mm",
        "regime",
        "f_number",
        "focal_length_mm",
        "viewing_zone_near_mm",
        "pitch_bound_width_mm",
    ] {
        assert!(
            is_null(&plane, key),
            "plane: `{key}` is null, got {}",
            plane[key]
        );
    }
    assert!(f(&plane, "eye_relief_min_width_mm") > 0.0);
    assert!(is_null(&plane, "focal_length_source"));

    // With an eye relief, the plane-wave eye box of eq. 5 (negative when nearer than the
    // minimum eye relief, and then unmet).
    let near = model_json(&refs(&with(PLANE_8UM, &["--eye-relief-mm", "100"])));
    assert!(f(&near, "eye_box_mm") < 0.0);
    assert!(unmet_requirements(&near).contains(&"eye_box"));
    let far = model_json(&refs(&with(PLANE_8UM, &["--eye-relief-mm", "2000"])));
    assert!(f(&far, "eye_box_mm") > 10.0);
    assert!(arr(&far, "unmet").is_empty());

    let spherical = model_json(&refs(&with(
        PLANE_8UM,
        &["--illumination", "spherical", "--focal-length-mm", "500"],
    )));
    for key in [
        "eye_relief_min_width_mm",
        "eye_relief_min_height_mm",
        "eye_relief_for_eye_box_mm",
    ] {
        assert!(is_null(&spherical, key), "spherical: `{key}` is null");
    }
    assert!(!is_null(&spherical, "regime"));
    assert_eq!(s(&spherical, "focal_length_source"), "given");
    assert_close(
        f(&spherical, "focal_length_mm"),
        500.0,
        1e-9,
        "given focal length",
    );
}

// ---------------------------------------------------------------------------------------------
// Design flags and --design
// ---------------------------------------------------------------------------------------------

#[test]
fn design_flags_alone_use_plain_defaults_not_the_prototype() {
    let r = model_json(&["--pitch-um", "8", "--resolution", "1920x1080"]);
    assert_eq!(s(&r, "illumination"), "plane");
    assert_eq!(s(&r, "design"), "custom");
    let e = &r["effective_slm"];
    assert_eq!(f(e, "magnification"), 1.0);
    assert!(
        is_null(e, "behind_eyepiece_mm"),
        "no eyepiece leaks in from the prototype"
    );
    assert!(is_null(e, "eyepiece_eye_relief_mm"));
    assert_close(f(e, "pitch_um"), 8.0, 1e-12, "effective pitch");
    assert_eq!(wavelengths(&r).len(), 1);
    assert_close(f(&r, "wavelength_nm"), 532.0, 1e-6, "default wavelength");
    assert_eq!(r["hogels_x"], 16);
    assert_eq!(r["hogels_y"], 9);
    assert_eq!(nums(&r, "resolution"), [1920.0, 1080.0]);
    assert_eq!(nums(&r, "tiles"), [1.0, 1.0]);
    assert_close(f(&r, "eye_box_required_mm"), 10.0, 1e-9, "default eye box");
    assert_close(f(&r, "f_number_min"), 1.0, 0.0, "default f/# limit");
    assert_eq!(nums(&r, "depth_range_mm"), [10.0, 1000.0]);
    assert_close(
        f(&r, "angular_sampling_ppd"),
        30.0,
        1e-9,
        "default sampling",
    );

    let table = model(&["--pitch-um", "8", "--resolution", "1920x1080"]);
    table.assert_code(0);
    assert!(table.stdout.contains("plane wave"), "{}", table.stdout);
    assert!(
        !table.stdout.contains("Seen as"),
        "no virtual SLM: {}",
        table.stdout
    );
}

#[test]
fn design_prototype_no_eyepiece_removes_the_eyepiece() {
    let r = model_json(&["--design", "prototype", "--no-eyepiece"]);
    assert_eq!(s(&r, "design"), "prototype");
    assert_eq!(s(&r, "illumination"), "plane");
    let e = &r["effective_slm"];
    assert_eq!(f(e, "magnification"), 1.0);
    assert!(is_null(e, "behind_eyepiece_mm"));
    assert_close(f(e, "pitch_um"), 3.74, 1e-12, "the physical pitch");
    assert_eq!(wavelengths(&r).len(), 3);
    assert!(
        is_null(&r, "eye_box_mm"),
        "plane without an eye relief: no eye box"
    );
    assert!(arr(&r, "unmet").is_empty());
    assert!(
        !model(&["--design", "prototype", "--no-eyepiece"])
            .stdout
            .contains("Seen as")
    );
}

#[test]
fn design_prototype_with_a_flag_overrides_that_field_only() {
    let proto = model_json(&[]);
    let r = model_json(&["--design", "prototype", "--pitch-um", "8"]);
    assert_close(f(&r, "pitch_um"), 8.0, 1e-12, "overridden pitch");
    assert_eq!(s(&r, "design"), "prototype");
    assert_eq!(r["resolution"], proto["resolution"]);
    assert_eq!(r["tiles"], proto["tiles"]);
    assert_eq!(r["hogels_x"], 16);
    assert_eq!(r["hogels_y"], 9);
    assert_eq!(r["depth_range_mm"], proto["depth_range_mm"]);
    assert_eq!(r["eye_box_required_mm"], proto["eye_box_required_mm"]);
    assert_eq!(s(&r, "focal_length_source"), "eyepiece");
    for (a, b) in wavelengths(&r).iter().zip(wavelengths(&proto)) {
        assert_close(*a, b, 1e-9, "wavelengths kept");
    }
    assert_eq!(wavelengths(&r).len(), 3);
    let e = &r["effective_slm"];
    assert_close(f(e, "magnification"), 3.0, 1e-9, "the eyepiece is kept");
    assert_close(
        f(e, "behind_eyepiece_mm"),
        150.0,
        1e-9,
        "virtual SLM position",
    );
    assert_close(f(e, "pitch_um"), 24.0, 1e-9, "magnified pitch");

    let renamed = model_json(&["--design", "prototype", "--name", "mine"]);
    assert_eq!(s(&renamed, "design"), "mine");
}

#[test]
fn an_unknown_design_name_is_refused() {
    let run = assert_input_error(&["--design", "nosuch"], &["nosuch"]);
    assert!(
        run.stderr.contains("prototype"),
        "lists the built-ins: {}",
        run.stderr
    );
}

#[test]
fn flags_without_pitch_or_resolution_are_refused() {
    assert_input_error(&["--resolution", "1920x1080"], &["pitch_um"]);
    assert_input_error(&["--pitch-um", "8"], &["resolution"]);
}

// ---------------------------------------------------------------------------------------------
// Design files
// ---------------------------------------------------------------------------------------------

#[test]
fn a_toml_design_file_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        dir.path(),
        "converging.toml",
        r#"
pitch_um = 8.0
resolution = "1920x1080"
wavelength_nm = [532.0]
illumination = "spherical"
focal_length_mm = 100.0
eyepiece = { focal_length_mm = 75.0, distance_mm = 50.0 }
hogels = "8x4"
depth_range_mm = [20.0, 500.0]
"#,
    );
    let p = path.to_str().unwrap();
    let r = assert_all_finite(&["--design", p]);
    assert_eq!(s(&r, "design"), "converging", "the file stem names it");
    assert_eq!(s(&r, "illumination"), "spherical");
    assert_eq!(s(&r, "focal_length_source"), "eyepiece");
    assert_close(f(&r, "pitch_um"), 8.0, 1e-12, "pitch from the file");
    assert_eq!(nums(&r, "resolution"), [1920.0, 1080.0]);
    assert_eq!(wavelengths(&r).len(), 1);
    assert_close(
        f(&r, "wavelength_nm"),
        532.0,
        1e-6,
        "wavelength from the file",
    );
    assert_eq!(r["hogels_x"], 8);
    assert_eq!(r["hogels_y"], 4);
    assert_eq!(nums(&r, "depth_range_mm"), [20.0, 500.0]);
    let e = &r["effective_slm"];
    assert_close(f(e, "magnification"), 3.0, 1e-9, "75 mm lens 50 mm away");
    assert_close(f(e, "behind_eyepiece_mm"), 150.0, 1e-9, "virtual SLM");
    assert!(model(&["--design", p]).stdout.contains("converging"));

    // Flags override the file field by field.
    let over = model_json(&["--design", p, "--pitch-um", "4", "--no-eyepiece"]);
    assert_close(f(&over, "pitch_um"), 4.0, 1e-12, "overridden pitch");
    assert_eq!(s(&over, "design"), "converging");
    assert_eq!(f(&over["effective_slm"], "magnification"), 1.0);
    assert_close(
        f(&over, "focal_length_mm"),
        100.0,
        1e-9,
        "the file's focal length, no eyepiece",
    );
    assert_eq!(over["hogels_x"], 8);

    // A name in the file wins over the stem; integers are accepted where floats are expected.
    let named = write(
        dir.path(),
        "other.toml",
        "name = \"Named\"\npitch_um = 8\nresolution = \"1920x1080\"\n",
    );
    let r = model_json(&["--design", named.to_str().unwrap()]);
    assert_eq!(s(&r, "design"), "Named");
    assert_eq!(
        s(&r, "illumination"),
        "plane",
        "plain defaults fill a file's gaps"
    );
    assert!(is_null(&r["effective_slm"], "behind_eyepiece_mm"));
}

#[test]
fn a_design_file_with_an_unknown_key_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let top = write(
        dir.path(),
        "typo.toml",
        "pitch_um = 8.0\nresolution = \"1920x1080\"\npitch_nm = 3.0\n",
    );
    let run = assert_input_error(&["--design", top.to_str().unwrap()], &["pitch_nm"]);
    assert!(run.stderr.contains("unknown"), "{}", run.stderr);

    let nested = write(
        dir.path(),
        "nested.toml",
        "pitch_um = 8.0\nresolution = \"1920x1080\"\neyepiece = { focal_length_mm = 75.0, distance_mm = 50.0, tilt_deg = 1.0 }\n",
    );
    let run = assert_input_error(&["--design", nested.to_str().unwrap()], &["tilt_deg"]);
    assert!(run.stderr.contains("unknown"), "{}", run.stderr);
}

#[test]
fn a_design_file_with_a_malformed_value_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let bad = write(
        dir.path(),
        "bad.toml",
        "pitch_um = \"abc\"\nresolution = \"1920x1080\"\n",
    );
    let run = assert_input_error(&["--design", bad.to_str().unwrap()], &["pitch_um"]);
    assert!(
        run.stderr.contains("bad.toml"),
        "names the file: {}",
        run.stderr
    );

    // Well-typed but invalid values are refused by validation, naming the key.
    for (text, key) in [
        (
            "pitch_um = 8.0\nresolution = \"1920x1080\"\nwavelength_nm = []\n",
            "wavelength_nm",
        ),
        (
            "pitch_um = 8.0\nresolution = \"1920x1080\"\nhogels = \"7x9\"\n",
            "hogels",
        ),
        ("pitch_um = nan\nresolution = \"1920x1080\"\n", "pitch_um"),
        (
            "pitch_um = 8.0\nresolution = \"1920x1080\"\neye_box_mm = inf\n",
            "eye_box_mm",
        ),
        (
            "pitch_um = 8.0\nresolution = \"1920x1080\"\ndepth_range_mm = [10.0, 20.0, 30.0]\n",
            "depth_range_mm",
        ),
        ("pitch_um = 8.0\nresolution = 1920\n", "resolution"),
    ] {
        let path = write(dir.path(), "invalid.toml", text);
        assert_input_error(&["--design", path.to_str().unwrap()], &[key]);
    }

    // Not TOML at all.
    let junk = write(dir.path(), "junk.toml", "pitch_um = 8.0\n[[[\n");
    assert_input_error(&["--design", junk.to_str().unwrap()], &["junk.toml"]);
}

#[test]
fn a_missing_or_unreadable_design_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-design.toml");
    let run = assert_input_error(
        &["--design", missing.to_str().unwrap()],
        &["no-such-design.toml"],
    );
    assert!(
        run.stderr.contains("neither a file nor a built-in design"),
        "{}",
        run.stderr
    );

    let run = assert_input_error(&["--design", dir.path().to_str().unwrap()], &["reading"]);
    assert!(
        run.stderr.contains(dir.path().to_str().unwrap()),
        "{}",
        run.stderr
    );
}

// ---------------------------------------------------------------------------------------------
// Bad input through flags
// ---------------------------------------------------------------------------------------------

#[test]
fn bad_flag_values_exit_2_naming_the_field() {
    let p = |more: &[&str]| with(PLANE_8UM, more);
    let spherical = |more: &[&str]| {
        with(
            PLANE_8UM,
            &[&["--illumination", "spherical"], more].concat(),
        )
    };
    let cases: Vec<(Vec<String>, &[&str])> = vec![
        (
            with(
                &[
                    "--pitch-um",
                    "0.2",
                    "--wavelength-nm",
                    "532",
                    "--resolution",
                    "1920x1080",
                ],
                &[],
            ),
            &["pitch_um"],
        ),
        // Exactly half the wavelength: eq. 2 gives a 90° cone, whose tangent is infinite.
        (
            with(
                &[
                    "--pitch-um",
                    "0.266",
                    "--wavelength-nm",
                    "532",
                    "--resolution",
                    "1920x1080",
                ],
                &[],
            ),
            &["pitch_um", "half the wavelength"],
        ),
        (
            with(
                &[
                    "--pitch-um",
                    "8",
                    "--wavelength-nm",
                    "532,20000",
                    "--resolution",
                    "1920x1080",
                ],
                &[],
            ),
            &["pitch_um"],
        ),
        (
            with(&["--pitch-um", "0", "--resolution", "1920x1080"], &[]),
            &["pitch_um"],
        ),
        // Negative values, given as `--flag=-v` (see the ignored test for `--flag -v`).
        (
            with(&["--pitch-um=-8", "--resolution", "1920x1080"], &[]),
            &["pitch_um"],
        ),
        (
            with(&["--pitch-um", "inf", "--resolution", "1920x1080"], &[]),
            &["pitch_um"],
        ),
        (
            with(&["--pitch-um", "NaN", "--resolution", "1920x1080"], &[]),
            &["pitch_um"],
        ),
        (p(&["--eye-box-mm", "0"]), &["eye_box_mm"]),
        (p(&["--eye-box-mm=-5"]), &["eye_box_mm"]),
        (spherical(&["--eye-box-mm", "0"]), &["eye_box_mm"]),
        (spherical(&["--focal-length-mm", "0"]), &["focal_length_mm"]),
        (spherical(&["--focal-length-mm=-100"]), &["focal_length_mm"]),
        (p(&["--wavelength-nm", "0"]), &["wavelength_nm"]),
        (p(&["--wavelength-nm=-532"]), &["wavelength_nm"]),
        (p(&["--wavelength-nm", "532,NaN"]), &["wavelength_nm"]),
        (p(&["--depth-range-mm", "0,100"]), &["depth_range_mm"]),
        (p(&["--depth-range-mm=-10,100"]), &["depth_range_mm"]),
        (p(&["--depth-range-mm", "10,0"]), &["depth_range_mm"]),
        (p(&["--depth-range-mm", "100,50"]), &["depth_range_mm"]),
        (p(&["--depth-range-mm", "100,100"]), &["depth_range_mm"]),
        (p(&["--depth-range-mm", "100"]), &["depth_range_mm"]),
        (p(&["--depth-range-mm", "10,100,1000"]), &["depth_range_mm"]),
        (p(&["--point-depth-mm", "0"]), &["point_depth_mm"]),
        (p(&["--point-depth-mm=-5"]), &["point_depth_mm"]),
        (p(&["--point-x-mm", "3"]), &["point_x_mm"]),
        (p(&["--eye-relief-mm", "0"]), &["eye_relief_mm"]),
        (spherical(&["--eye-relief-mm", "100"]), &["eye_relief_mm"]),
        (p(&["--f-number-min", "0"]), &["f_number_min"]),
        (
            p(&["--angular-sampling-ppd", "0"]),
            &["angular_sampling_ppd"],
        ),
        (
            with(&["--pitch-um", "8", "--resolution", "1920x"], &[]),
            &["resolution"],
        ),
        (
            with(&["--pitch-um", "8", "--resolution", "0x1080"], &[]),
            &["resolution"],
        ),
        (
            with(&["--pitch-um", "8", "--resolution", "1920"], &[]),
            &["resolution"],
        ),
        (
            with(&["--pitch-um", "8", "--resolution", "axb"], &[]),
            &["resolution"],
        ),
        (
            with(&["--pitch-um", "8", "--resolution", "1920x1080x3"], &[]),
            &["resolution"],
        ),
        (p(&["--tiles", "0x1"]), &["tiles"]),
        (p(&["--tiles", "3"]), &["tiles"]),
        (p(&["--hogels", "7x9"]), &["hogels"]),
        (p(&["--hogels", "16x0"]), &["hogels"]),
        (p(&["--illumination", "foo"]), &["illumination"]),
        (p(&["--focal-length-mm", "100"]), &["focal_length_mm"]),
        (p(&["--eyepiece-mm", "75"]), &["eyepiece"]),
        (p(&["--eyepiece-mm", "75,50,25"]), &["eyepiece"]),
        (p(&["--eyepiece-mm", "50,75"]), &["eyepiece"]),
        (p(&["--eyepiece-mm", "75,75"]), &["eyepiece"]),
        (p(&["--eyepiece-mm", "0,0"]), &["eyepiece"]),
        (p(&["--eyepiece-mm", "75,-1"]), &["eyepiece"]),
        (spherical(&["--eyepiece-mm", "75,50"]), &["focal_length_mm"]),
        (
            spherical(&["--eyepiece-mm", "75,50", "--focal-length-mm", "50"]),
            &["focal_length_mm"],
        ),
        (
            spherical(&["--eyepiece-mm", "75,50", "--focal-length-mm", "10"]),
            &["focal_length_mm"],
        ),
        (
            with(&["--design", "prototype", "--eye-relief-mm", "300"], &[]),
            &["eye_relief_mm"],
        ),
    ];
    let mut failures = Vec::new();
    for (args, names) in &cases {
        let mut all = vec!["model"];
        all.extend(refs(args));
        let run = holodesign(&all);
        let ok = run.code == 2
            && !run.stderr.contains("panicked")
            && run.stdout.is_empty()
            && names.iter().any(|n| run.stderr.contains(n));
        if !ok {
            failures.push(format!(
                "expected exit 2 naming {names:?}:\n{}",
                run.describe()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn input_errors_are_one_line_messages_without_usage_text() {
    let run = assert_input_error(
        &[
            "--pitch-um",
            "0.2",
            "--wavelength-nm",
            "532",
            "--resolution",
            "1920x1080",
        ],
        &["pitch_um"],
    );
    assert!(run.stderr.starts_with("error: pitch_um:"), "{}", run.stderr);
    assert!(
        run.stderr.contains("half the wavelength"),
        "says why: {}",
        run.stderr
    );
    let run = assert_input_error(&refs(&with(PLANE_8UM, &["--hogels", "7x9"])), &["hogels"]);
    assert!(
        run.stderr.contains("7x9") && run.stderr.contains("1920x1080"),
        "{}",
        run.stderr
    );
    let run = assert_input_error(
        &refs(&with(PLANE_8UM, &["--depth-range-mm", "100,50"])),
        &["depth_range_mm"],
    );
    assert!(
        run.stderr.contains("100") && run.stderr.contains("50"),
        "{}",
        run.stderr
    );
}

#[test]
fn clap_usage_errors_exit_2() {
    for (args, names) in [
        (&["model", "--pitch-um", "abc"][..], &["--pitch-um"][..]),
        (&["model", "--eye-box-mm", "ten"], &["--eye-box-mm"]),
        (
            &["model", "--wavelength-nm", "532,green"],
            &["--wavelength-nm"],
        ),
        (&["model", "--pitch-um"], &["--pitch-um"]),
        (&["model", "--bogus"], &["--bogus"]),
        (
            &[
                "model",
                "--design",
                "prototype",
                "--eyepiece-mm",
                "75,50",
                "--no-eyepiece",
            ],
            &["--no-eyepiece"],
        ),
        (
            &["model", "--pitch-um", "8", "--pitch-um", "4"],
            &["--pitch-um"],
        ),
        (&[], &["Usage"]),
        (&["simulate"], &["simulate"]),
    ] {
        let run = holodesign(args);
        run.assert_code(2);
        assert!(
            names.iter().any(|n| run.stderr.contains(n)),
            "names {names:?}:\n{}",
            run.describe()
        );
        assert!(run.stdout.is_empty(), "{}", run.describe());
    }
    // Help and version are not errors.
    holodesign(&["model", "--help"]).assert_code(0);
    holodesign(&["--version"]).assert_code(0);
}

// ---------------------------------------------------------------------------------------------
// --check
// ---------------------------------------------------------------------------------------------

#[test]
fn check_exits_1_when_a_requirement_is_unmet() {
    let run = model(&["--check"]);
    run.assert_code(1);
    assert!(
        run.stdout.contains("Unmet requirements"),
        "the table is still printed:\n{}",
        run.stdout
    );

    let run = model(&["--check", "--json"]);
    run.assert_code(1);
    assert!(
        !arr(&run.json(), "unmet").is_empty(),
        "the JSON is still printed"
    );

    // Without --check, unmet requirements are not a failure.
    model(&[]).assert_code(0);
}

#[test]
fn check_exits_0_when_every_requirement_is_met() {
    let args = [
        "--pitch-um",
        "3.74",
        "--resolution",
        "3840x2160",
        "--illumination",
        "spherical",
        "--wavelength-nm",
        "532",
        "--check",
    ];
    let run = model(&args);
    run.assert_code(0);
    assert!(
        run.stdout.contains("All requirements met"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("the shortest that gives the eye box"),
        "{}",
        run.stdout
    );

    let json = model(&[&args[..], &["--json"]].concat());
    json.assert_code(0);
    let r = json.json();
    assert!(arr(&r, "unmet").is_empty(), "{}", r["unmet"]);
    assert_eq!(s(&r, "focal_length_source"), "shortest-for-eye-box");
    // The automatic focal length is sized exactly to the 10 mm eye box.
    assert_close(
        f(&r, "eye_box_mm"),
        10.0,
        1e-6,
        "eye box at the automatic focal length",
    );
    assert_close(
        f(&r["binding"], "focal_length_nm"),
        532.0,
        1e-6,
        "binding wavelength",
    );
    assert!(f(&r, "f_number") >= 1.0);
}

#[test]
fn the_automatic_focal_length_is_bound_by_the_shortest_wavelength() {
    let args = [
        "--pitch-um",
        "3.74",
        "--resolution",
        "3840x2160",
        "--illumination",
        "spherical",
        "--wavelength-nm",
        "642,515,442",
        "--check",
    ];
    model(&args).assert_code(0);
    let r = model_json(&args[..args.len() - 1]);
    assert_close(
        f(&r["binding"], "focal_length_nm"),
        442.0,
        1e-6,
        "442 nm binds",
    );
    let per = arr(&r, "per_wavelength");
    assert_close(
        f(&per[2], "eye_box_mm"),
        10.0,
        1e-6,
        "exactly met at 442 nm",
    );
    assert!(f(&per[0], "eye_box_mm") > 10.0 && f(&per[1], "eye_box_mm") > 10.0);
    // One focal length for all wavelengths.
    for m in per {
        assert_eq!(m["focal_length_mm"], per[0]["focal_length_mm"]);
    }
}

// ---------------------------------------------------------------------------------------------
// Three tiled GAEAs
// ---------------------------------------------------------------------------------------------

#[test]
fn three_tiled_gaeas_reach_66_degrees_at_f_0_76() {
    let r = assert_all_finite(TILED_GAEA);
    assert_close(f(&r, "fov_deg"), 66.45, 0.1, "horizontal FoV");
    assert_close(
        f(&r, "eye_relief_mm"),
        35.06,
        0.01,
        "eye relief at the focus",
    );
    assert_close(f(&r, "f_number"), 0.763, 0.001, "f-number");
    assert_close(f(&r, "eye_box_mm"), 5.0, 1e-6, "eye box");
    assert_eq!(nums(&r, "resolution"), [3.0 * 4094.0, 2464.0]);
    assert_eq!(nums(&r, "tiles"), [3.0, 1.0]);
    assert_close(
        f(&r["effective_slm"], "width_mm"),
        3.0 * 4094.0 * 3.74e-3,
        1e-9,
        "tiled width",
    );
    assert_eq!(unmet_requirements(&r), ["f_number"]);
    let u = &arr(&r, "unmet")[0];
    assert!(
        is_null(u, "wavelength_nm"),
        "the f-number does not depend on a wavelength"
    );
    assert_close(f(u, "required"), 1.0, 0.0, "required f/#");
    assert_close(f(u, "actual"), 0.763, 0.001, "actual f/#");
    assert!(model(TILED_GAEA).stdout.contains("3x1 panels"));
    model(&refs(&with(TILED_GAEA, &["--check"]))).assert_code(1);

    let relaxed = with(TILED_GAEA, &["--f-number-min", "0.7"]);
    let r = model_json(&refs(&relaxed));
    assert!(arr(&r, "unmet").is_empty(), "{}", r["unmet"]);
    assert_close(
        f(&r, "fov_deg"),
        66.45,
        0.1,
        "the FoV does not depend on the limit",
    );
    model(&refs(&with(&refs(&relaxed), &["--check"]))).assert_code(0);
}

// ---------------------------------------------------------------------------------------------
// Library bugs: these fail today.
// ---------------------------------------------------------------------------------------------

#[test]

fn a_negative_value_after_a_space_is_accepted() {
    let spaced = model(&refs(&with(
        PLANE_8UM,
        &["--point-depth-mm", "50", "--point-x-mm", "-3"],
    )));
    spaced.assert_code(0);
    let joined = model(&refs(&with(
        PLANE_8UM,
        &["--point-depth-mm", "50", "--point-x-mm=-3"],
    )));
    assert_eq!(spaced.stdout, joined.stdout);
}

#[test]

fn a_negative_value_after_a_space_is_refused_naming_the_field() {
    for (flag, field) in [
        ("--pitch-um", "pitch_um"),
        ("--eye-box-mm", "eye_box_mm"),
        ("--wavelength-nm", "wavelength_nm"),
        ("--point-depth-mm", "point_depth_mm"),
    ] {
        let mut args = with(&["--pitch-um", "8", "--resolution", "1920x1080"], &[]);
        if flag == "--pitch-um" {
            args.drain(0..2);
        }
        args.extend([flag.to_string(), "-1".to_string()]);
        let run = assert_input_error(&refs(&args), &[field, flag]);
        assert!(
            !run.stderr.contains("unexpected argument"),
            "{}",
            run.describe()
        );
    }
}

#[test]

fn a_high_angular_sampling_does_not_panic() {
    for ppd in ["1e6", "1e12"] {
        let run = model(&refs(&with(PLANE_8UM, &["--angular-sampling-ppd", ppd])));
        run.assert_no_panic();
        assert!(run.code == 0 || run.code == 2, "{}", run.describe());
        if run.code == 2 {
            assert!(
                run.stderr.contains("angular_sampling_ppd"),
                "{}",
                run.describe()
            );
        }
    }
}

#[test]

fn a_huge_tiled_resolution_does_not_panic() {
    let run = model(&[
        "--pitch-um",
        "8",
        "--resolution",
        "4000000000x1",
        "--tiles",
        "2x1",
        "--hogels",
        "2x1",
    ]);
    run.assert_code(2);
    assert!(
        run.stderr.contains("resolution") || run.stderr.contains("tiles"),
        "{}",
        run.describe()
    );
}

#[test]

fn point_resolution_is_never_infinite() {
    // A pitch just above half the wavelength: the automatic focal length is about 0.1 mm.
    assert_all_finite(&[
        "--pitch-um",
        "0.2661",
        "--wavelength-nm",
        "532",
        "--resolution",
        "1920x1080",
        "--illumination",
        "spherical",
        "--point-depth-mm",
        "10",
    ]);
    // A point very far behind a short focus (1e9 mm: the farthest a design accepts).
    assert_all_finite(&refs(&with(
        PLANE_8UM,
        &[
            "--illumination",
            "spherical",
            "--focal-length-mm",
            "2",
            "--point-depth-mm",
            "1e9",
        ],
    )));
}
