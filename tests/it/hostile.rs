//! Hostile inputs (issue 15), through the built binary: each input a user or a script might
//! send, with the exit code it must get and the field its message must name. Every case is
//! cheap because the preflight refuses it before the work; none relies on a timeout to pass
//! (the guard in [`run`] only turns a hang into a failure instead of a stuck test run).
//!
//! `HOLODESIGN_BIN` runs the table against another build of the tool (the one before a fix,
//! to see each case fail there).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::SMALL_DESIGN;
use holodesign::cgh::npy::{self, NpyType};
use num_complex::Complex64;

/// A run of the binary.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

/// Longest a case may take before it counts as a hang (each takes well under a second when
/// refused as it should be).
const HANG: Duration = Duration::from_secs(60);

/// Longest a case that does real work may take (an export, a validation of an exported
/// file: beyond 60 s in a debug build while the machine built beside the tests).
const WORK: Duration = Duration::from_secs(600);

fn bin() -> PathBuf {
    std::env::var_os("HOLODESIGN_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_holodesign")))
}

/// Run the binary in `dir` with `args`, killing it (and failing) if it hangs.
fn run(dir: &Path, args: &[&str]) -> Run {
    run_within(dir, args, HANG)
}

/// [`run`] for a case that does real work, within [`WORK`].
fn run_work(dir: &Path, args: &[&str]) -> Run {
    run_within(dir, args, WORK)
}

/// Run the binary in `dir` with `args`, killing it (and failing) after `limit`.
fn run_within(dir: &Path, args: &[&str], limit: Duration) -> Run {
    // Temporary files would land in the case's own folder, where a test can see them.
    let mut child = Command::new(bin())
        .args(args)
        .current_dir(dir)
        .env("TMPDIR", dir.join("tmp"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let drain = |mut r: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut s = String::new();
            let _ = r.read_to_string(&mut s);
            s
        })
    };
    let out = drain(Box::new(child.stdout.take().unwrap()));
    let err = drain(Box::new(child.stderr.take().unwrap()));
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{args:?}: still running after {limit:?}: a hang the preflight should refuse");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Run {
        code: status.code(),
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
    }
}

/// Assert that `args` exit with `code` and a message naming every one of `names`, with no
/// panic, no NaN and no abort.
fn refused(dir: &Path, args: &[&str], code: i32, names: &[&str]) -> Run {
    checked(run(dir, args), args, code, names)
}

/// [`refused`] for a case that does real work before it refuses.
fn refused_work(dir: &Path, args: &[&str], code: i32, names: &[&str]) -> Run {
    checked(run_work(dir, args), args, code, names)
}

/// `r` (the run of `args`) exited with `code` and a message naming every one of `names`, with
/// no panic, no NaN and no abort.
fn checked(r: Run, args: &[&str], code: i32, names: &[&str]) -> Run {
    assert_eq!(
        r.code,
        Some(code),
        "{args:?}: exit {:?}\nstdout: {}\nstderr: {}",
        r.code,
        r.stdout,
        r.stderr
    );
    assert!(!r.stderr.contains("panicked"), "{args:?}: {}", r.stderr);
    for name in names {
        assert!(
            r.stderr.contains(name),
            "{args:?}: the message does not name '{name}':\n{}",
            r.stderr
        );
    }
    r
}

/// A 240×135, 8 um SLM (the paper's 1920×1080 cropped by 8) at 532 nm, 3×3 hogels.
const SMALL: [&str; 8] = [
    "--pitch-um",
    "8",
    "--resolution",
    "240x135",
    "--hogels",
    "3x3",
    "--wavelength-nm",
    "532",
];

fn with<'a>(head: &[&'a str], tail: &[&'a str]) -> Vec<&'a str> {
    let mut v = head.to_vec();
    v.extend_from_slice(&SMALL);
    v.extend_from_slice(tail);
    v
}

/// Item 3: a pupil so large, or so far off the axis, that the window around it would be
/// beyond any FFT size: refused at once naming the flag (it counted up to a smooth size for
/// hours, and past 1e19 the size wrapped and a 4×4 image came out with exit 0).
#[test]
fn huge_pupils_are_refused_before_any_fft() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["--pupil-mm", "1e15"], "pupil_mm"),
        (&["--pupil-mm", "1e19"], "pupil_mm"),
        (&["--pupil-mm", "1e300"], "pupil_mm"),
        (&["--pupil-at-mm", "1e12,0"], "pupil_at_mm"),
        (
            &["--illumination", "spherical", "--pupil-mm", "1e13"],
            "pupil_mm",
        ),
        (
            &["--illumination", "spherical", "--pupil-at-mm", "0,1e18"],
            "pupil_at_mm",
        ),
    ];
    for (extra, name) in cases {
        let mut args = with(
            &["reconstruct", "--scene", "plane", "--focus-mm", "60"],
            extra,
        );
        args.extend(["-o", "out"]);
        refused(dir.path(), &args, 2, &[name, "8192 px limit"]);
        assert!(!dir.path().join("out").join("index.json").exists());
    }
    // validate compares a crop of the pupil's footprint: an eye's pupil, stated.
    refused(
        dir.path(),
        &with(
            &["validate", "--scene", "plane", "-q"],
            &["--pupil-mm", "1e15"],
        ),
        2,
        &["pupil_mm", "at most 100 mm"],
    );
}

/// Item 3: `layer/N` with N beyond the cap is refused by the method parser.
#[test]
fn a_billion_layers_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let args = with(
        &[
            "hologram",
            "--scene",
            "plane",
            "--method",
            "layer/1000000000",
        ],
        &["-o", "out"],
    );
    refused(
        dir.path(),
        &args,
        2,
        &["method", "layers must be from 1 to 1024"],
    );
    assert!(!dir.path().join("out").exists());
}

const SWEEP_HEAD: &str = r#"
title = "hostile sweep"
record = ["fov_max_deg"]

[base]
illumination = "spherical"
wavelength_nm = [532.0]
resolution = "1920x1080"
hogels = "1x1"
"#;

fn sweep_spec(dir: &Path, axes: &str) -> String {
    std::fs::write(dir.join("t.toml"), format!("{SWEEP_HEAD}{axes}")).unwrap();
    "t.toml".into()
}

/// Item 4: a range of 10^9 steps was expanded up front (24 GB, abort), even for one shard;
/// now the axis is refused by name, and a sweep of 10^9 points made of two small axes runs
/// a one-row shard at the cost of that row alone.
#[test]
fn a_billion_point_sweep_is_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let spec = sweep_spec(
        dir.path(),
        "[[axes]]\nfield = \"pitch_um\"\nfrom = 1.0\nto = 10.0\nsteps = 1000000000\n",
    );
    for shard in [None, Some("0/1000000000")] {
        let mut args = vec!["sweep", &spec, "--results", "out", "--no-charts", "-q"];
        args.extend(shard.iter().flat_map(|s| ["--shard", s]));
        refused(
            dir.path(),
            &args,
            2,
            &["axes[0] (pitch_um)", "steps 1000000000", "1000000 values"],
        );
    }
    let spec = sweep_spec(
        dir.path(),
        "[[axes]]\nfield = \"pitch_um\"\nfrom = 1.0\nto = 10.0\nsteps = 100000\n\n\
         [[axes]]\nfield = \"width_mm\"\nfrom = 5.0\nto = 100.0\nsteps = 10000\n",
    );
    let base = [
        "sweep",
        spec.as_str(),
        "--results",
        "out",
        "--no-charts",
        "-q",
    ];
    refused(dir.path(), &base, 2, &["shard", "10000000 rows per run"]);
    let mut args = base.to_vec();
    args.extend(["--shard", "999999999/1000000000"]);
    let r = run(dir.path(), &args);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let csv = std::fs::read_to_string(dir.path().join("out/t/shard-999999999-of-1000000000.csv"))
        .unwrap();
    assert_eq!(
        csv.lines().filter(|l| l.starts_with("999999999,")).count(),
        1
    );
}

/// Writes a `.npy` header announcing `rows`×`columns` complex128 samples and no data.
fn header_only(path: &Path, rows: usize, columns: usize) {
    let mut bytes = npy::write(&[], 0, 0, NpyType::Complex128);
    let text = String::from_utf8_lossy(&bytes[10..])
        .replace("'shape': (0, 0)", &format!("'shape': ({rows}, {columns})"));
    // Keep the header 64-byte aligned and newline-terminated, as the format asks.
    let body = text.trim_end().to_string();
    let len = (10 + body.len() + 1).div_ceil(64) * 64 - 10;
    let header = format!("{body:<width$}\n", width = len - 1);
    bytes.truncate(8);
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    std::fs::write(path, bytes).unwrap();
}

/// Item 4: `propagate` on a 12000² field needed some 16 GB and aborted; its size is now
/// checked from the header, before the data is read.
#[test]
fn a_field_too_large_to_propagate_is_refused_from_its_header() {
    let dir = tempfile::tempdir().unwrap();
    header_only(&dir.path().join("in.npy"), 12000, 12000);
    let args = [
        "propagate",
        "in.npy",
        "--distance-mm",
        "10",
        "--pitch-um",
        "8",
        "--wavelength-nm",
        "532",
        "-o",
        "out.npy",
    ];
    refused(
        dir.path(),
        &args,
        2,
        &["nx, ny", "12000x12000", "8 GiB limit"],
    );
    assert!(!dir.path().join("out.npy").exists());
}

/// Item 4: `optimize --pareto-samples 100000000` allocated 7 GB over 35 s before aborting.
#[test]
fn pareto_samples_beyond_the_cap_are_refused_before_the_search() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "optimize",
        "--pitch-um",
        "8",
        "--resolution",
        "1920x1080",
        "--wavelength-nm",
        "532",
        "--illumination",
        "spherical",
        "--eye-box-mm",
        "10",
        "--objective",
        "fov",
        "--focal-length-mm-range",
        "1,1000",
        "--pitch-um-range",
        "3,8",
        "--pareto",
        "fov,pairs",
        "--pareto-csv",
        "front.csv",
        "--pareto-samples",
        "100000000",
    ];
    let r = refused(dir.path(), &args, 2, &["pareto_samples", "2 to 256"]);
    assert!(
        r.stdout.is_empty(),
        "refused before the search: {}",
        r.stdout
    );
    assert!(!dir.path().join("front.csv").exists());
}

/// Item 5: a field holding one NaN (or values of 1e308, whose FFT overflows) propagated to
/// an all-NaN field with exit 0; the sample is now refused by index.
#[test]
fn non_finite_samples_are_refused_by_index() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            Complex64::new(f64::NAN, 0.0),
            "sample 5 (row 1, column 1) is NaN",
        ),
        (
            Complex64::new(0.0, f64::INFINITY),
            "sample 5 (row 1, column 1) is infinite",
        ),
        (
            Complex64::new(1e308, 1e308),
            "sample 5 (row 1, column 1) holds",
        ),
    ];
    for (bad, message) in cases {
        let mut field = vec![Complex64::new(1.0, 0.0); 16];
        field[5] = bad;
        std::fs::write(
            dir.path().join("in.npy"),
            npy::write(&field, 4, 4, NpyType::Complex128),
        )
        .unwrap();
        let args = [
            "propagate",
            "in.npy",
            "--distance-mm",
            "1",
            "--pitch-um",
            "8",
            "--wavelength-nm",
            "532",
            "-o",
            "out.npy",
        ];
        refused(dir.path(), &args, 2, &["IN.npy", message]);
        assert!(!dir.path().join("out.npy").exists());
    }
}

/// Item 5: `model` with a pitch of 1e308 printed inf and NaN and exited 0; an eye box of
/// 1e308 mm reported `unmet` empty. Numbers beyond the stated range are refused by name.
#[test]
fn numbers_that_overflow_the_model_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (
            &["--pitch-um", "1e308", "--resolution", "1920x1080"],
            "pitch_um",
        ),
        (
            &[
                "--pitch-um",
                "8",
                "--resolution",
                "1920x1080",
                "--eye-box-mm",
                "1e308",
                "--illumination",
                "spherical",
            ],
            "eye_box_mm",
        ),
        (
            &[
                "--pitch-um",
                "8",
                "--resolution",
                "1920x1080",
                "--wavelength-nm",
                "-1e300",
            ],
            "wavelength_nm",
        ),
    ];
    for (extra, name) in cases {
        let mut args = vec!["model", "--check", "--json"];
        args.extend_from_slice(extra);
        let r = refused(dir.path(), &args, 2, &[name]);
        assert!(!r.stdout.contains("NaN") && !r.stdout.contains("inf"));
    }
}

/// Item 7: two wavelengths of the same whole nm wrote `hologram_532nm.npy` twice.
#[test]
fn wavelengths_that_share_a_file_name_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for list in ["532,532.4", "532,532"] {
        let args = [
            "hologram",
            "--scene",
            "plane",
            "--pitch-um",
            "8",
            "--resolution",
            "240x135",
            "--hogels",
            "3x3",
            "--wavelength-nm",
            list,
            "-o",
            "out",
        ];
        refused(dir.path(), &args, 2, &["wavelength_nm", "532 nm"]);
        assert!(!dir.path().join("out").exists());
    }
}

/// Item 8: `--tolerance-db NaN` in `hogel` and `explore` ran for half a minute and
/// reported "meets NaN dB"; now refused before any work (and before the output folder).
#[test]
fn a_nan_tolerance_is_refused_before_the_study() {
    let dir = tempfile::tempdir().unwrap();
    for command in ["hogel", "explore"] {
        let args = [command, "--tolerance-db", "NaN", "-q", "-o", "out"];
        refused(dir.path(), &args, 2, &["tolerance_db", "NaN"]);
        assert!(!dir.path().join("out").exists());
    }
}

/// The small design of the command tests, validated against a 10 dB tolerance (about half a
/// minute).
const EXPORTED_TOLERANCE: [&str; 2] = ["--tolerance-db", "10"];

/// Item 1: an edited renderer.json passed `validate --config` with "All methods pass". Every
/// field a renderer consumes is now derived again from the recorded design and kernel, and
/// the validation record is measured again: each edit below exits 1 naming its field.
#[test]
fn an_edited_renderer_config_is_refused_by_field() {
    use serde_json::{Value, json};
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![
        "export",
        "--scene",
        "occluders",
        "--fit",
        "-q",
        "-o",
        "a.json",
    ];
    args.extend(SMALL_DESIGN);
    args.extend(EXPORTED_TOLERANCE);
    let r = run_work(dir.path(), &args);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let config: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("a.json")).unwrap()).unwrap();
    type Edit = fn(&mut Value);
    // Fields derived from the design: refused before the validation runs again.
    let derived: [(&str, Edit); 9] = [
        ("slm.pitch_um", |c| c["slm"]["pitch_um"] = json!(9.0)),
        ("wavelengths_nm[0]", |c| c["wavelengths_nm"] = json!([0])),
        ("illumination.kind", |c| {
            c["illumination"]["kind"] = json!("spherical")
        }),
        ("layout.hogels[1].projection[0][0]", |c| {
            let p = &mut c["layout"]["hogels"][1]["projection"][0][0];
            *p = json!(p.as_f64().unwrap() * 1.01);
        }),
        ("layout.camera_offset_z_mm", |c| {
            c["layout"]["camera_offset_z_mm"] = json!(1.0)
        }),
        ("layout.elemental_px[0]", |c| {
            c["layout"]["elemental_px"] = json!([100000, 100000])
        }),
        ("layout.hogels", |c| {
            c["layout"]["hogels"].as_array_mut().unwrap().truncate(1)
        }),
        ("kernel.precision", |c| {
            c["kernel"]["precision"] = json!("f64")
        }),
        ("kernel.encoding", |c| {
            c["kernel"]["encoding"] = json!("phase-only")
        }),
    ];
    // The record: refused once the validation has run again.
    let record: [(&str, Edit); 2] = [
        ("validation.worst_psnr_db", |c| {
            c["validation"]["worst_psnr_db"] = json!(999.0)
        }),
        ("validation.report.passed", |c| {
            c["validation"]["report"]["passed"] = json!(false)
        }),
    ];
    for (field, edit) in derived.iter().chain(&record) {
        let mut edited = config.clone();
        edit(&mut edited);
        std::fs::write(dir.path().join("b.json"), edited.to_string()).unwrap();
        let r = refused_work(
            dir.path(),
            &["validate", "-q", "--config", "b.json"],
            1,
            &[&format!("{field}: the file has"), "was edited"],
        );
        assert!(!r.stdout.contains("pass"), "{field}: {}", r.stdout);
    }
}

/// Items 10 and 6: ten timing keys differed between two runs of the same export. They now sit in
/// `timing`; the rest of the file is byte-identical between runs, and its `content_sha256`
/// catches an edit no other check names (here the `tool`), while an unknown key is refused
/// as the file is read.
#[test]
fn two_exports_differ_only_in_timing_and_carry_their_hash() {
    use serde_json::{Value, json};
    let dir = tempfile::tempdir().unwrap();
    let read = |name: &str| -> Value {
        serde_json::from_str(&std::fs::read_to_string(dir.path().join(name)).unwrap()).unwrap()
    };
    for out in ["a.json", "b.json"] {
        let mut args = vec!["export", "--scene", "occluders", "--fit", "-q", "-o", out];
        args.extend(SMALL_DESIGN);
        args.extend(EXPORTED_TOLERANCE);
        let r = run_work(dir.path(), &args);
        assert_eq!(r.code, Some(0), "{}", r.stderr);
    }
    let (mut a, mut b) = (read("a.json"), read("b.json"));
    assert_ne!(a["timing"], Value::Null);
    let timings = a["timing"]["report"].as_object().unwrap();
    for key in [
        "reference.seconds",
        "methods[0].frame_s",
        "methods[0].tiles[0].times",
    ] {
        assert!(timings.contains_key(key), "{key} in {timings:?}");
    }
    assert!(
        !a["validation"]["report"].to_string().contains("_s\""),
        "no timing left in the record"
    );
    assert_eq!(a["content_sha256"], b["content_sha256"]);
    for v in [&mut a, &mut b] {
        v.as_object_mut().unwrap().remove("timing");
    }
    assert_eq!(a.to_string(), b.to_string(), "equal outside timing");
    // An unknown key: refused as the file is read, naming it.
    let mut unknown = read("a.json");
    unknown["kernel"]["gamma"] = json!(2.2);
    std::fs::write(dir.path().join("c.json"), unknown.to_string()).unwrap();
    refused(
        dir.path(),
        &["validate", "-q", "--config", "c.json"],
        2,
        &["unknown field `gamma`"],
    );
    // A field no derivation or measurement covers: the export run again names it; an edited
    // hash alone is refused by the hash. Item 6: the re-check wrote a config under a
    // predictable name in the temporary folder; it writes none now (the run's TMPDIR is
    // `tmp/` here).
    std::fs::create_dir(dir.path().join("tmp")).unwrap();
    type Edit = fn(&mut Value);
    let edits: [(&str, Edit); 2] = [
        ("tool: the file has", |c| {
            c["tool"] = json!("holodesign 9.9.9")
        }),
        ("content_sha256: the file has", |c| {
            c["content_sha256"] = json!("0".repeat(64))
        }),
    ];
    for (message, edit) in edits {
        let mut edited = read("a.json");
        edit(&mut edited);
        std::fs::write(dir.path().join("d.json"), edited.to_string()).unwrap();
        refused_work(
            dir.path(),
            &["validate", "-q", "--config", "d.json"],
            1,
            &[message, "was edited"],
        );
    }
    let left: Vec<_> = std::fs::read_dir(dir.path().join("tmp")).unwrap().collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

/// Item 9: `--focus-mm 1e308` reported "pixel (0, 0) is NaN"; the depth is now refused by
/// its flag, with the range.
#[test]
fn a_focus_beyond_any_eye_is_refused_by_its_flag() {
    let dir = tempfile::tempdir().unwrap();
    let args = with(
        &["reconstruct", "--scene", "plane", "--focus-mm", "1e308"],
        &["-o", "out"],
    );
    let r = refused(dir.path(), &args, 2, &["focus_mm", "within 1000 km"]);
    assert!(!r.stderr.contains("NaN"), "{}", r.stderr);
}

/// Item 9: "the hologram is all zero" was printed when it was the pupil, off the axis, that
/// no light reached. The share of the hologram's power through the pupil now tells them
/// apart (this SLM of 8 um pixels sends 532 nm light within ±1.9°: at its 33 mm eye relief,
/// the nearest from which its 2.2 mm diagonal is seen whole, the light spans about ±2.2 mm,
/// so a pupil at 10 mm sees only rounding).
#[test]
fn a_pupil_no_light_reaches_is_named_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let share = |out: &str| -> f64 {
        let index: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(out).join("index.json")).unwrap(),
        )
        .unwrap();
        index["wavelengths"][0]["light_share"].as_f64().unwrap()
    };
    for (at, out) in [("0,0", "on"), ("10,0", "off")] {
        let args = with(
            &["reconstruct", "--scene", "plane", "--focus-mm", "500"],
            &["--pupil-at-mm", at, "-o", out],
        );
        let r = run(dir.path(), &args);
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        assert!(!r.stdout.contains("all zero"), "{}", r.stdout);
        assert_eq!(
            r.stdout
                .contains("of the hologram's light reaches the pupil"),
            out == "off",
            "{}",
            r.stdout
        );
    }
    assert!(
        (0.01..=1.0 + 1e-9).contains(&share("on")),
        "{}",
        share("on")
    );
    assert!(share("off") < 1e-6, "{}", share("off"));
}

/// Item 9: an empty design file suggested adding `--design`, which was given.
#[test]
fn an_empty_design_file_is_named_as_empty() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("empty.toml"), "\n").unwrap();
    let r = refused(
        dir.path(),
        &["model", "--design", "empty.toml"],
        2,
        &["design", "empty.toml is empty"],
    );
    assert!(!r.stderr.contains("add --design"), "{}", r.stderr);
}

/// Item 8: an empty `--slm-file` was ignored (the search ran on the other SLMs, or none).
#[test]
fn an_empty_slm_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("slms.toml"), "").unwrap();
    let args = [
        "optimize",
        "--pitch-um",
        "8",
        "--resolution",
        "1920x1080",
        "--objective",
        "pairs",
        "--slm-file",
        "slms.toml",
    ];
    refused(dir.path(), &args, 2, &["slm_file", "lists no SLM"]);
}

/// Item 8: export and validate checked `-o` only after some 10 s of work; a folder that does
/// not exist is refused first now.
#[test]
fn an_unwritable_output_is_refused_before_the_validation() {
    let dir = tempfile::tempdir().unwrap();
    for command in ["export", "validate"] {
        let args = with(
            &[command, "--scene", "occluders", "--fit", "-q"],
            &["-o", "missing/a.json"],
        );
        let r = refused(
            dir.path(),
            &args,
            2,
            &["output", "missing", "does not exist"],
        );
        assert!(r.stdout.is_empty(), "{command}: {}", r.stdout);
    }
}

/// Item 8: an unknown `record` path ran the sweep with exit 0 and every metric empty.
#[test]
fn an_unknown_record_path_is_refused_before_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{}[[axes]]\nfield = \"pitch_um\"\nfrom = 1.0\nto = 10.0\nsteps = 3\n",
        SWEEP_HEAD.replace("\"fov_max_deg\"", "\"fov_max_deg\", \"no_such_metric\"")
    );
    std::fs::write(dir.path().join("t.toml"), text).unwrap();
    let args = ["sweep", "t.toml", "--results", "out", "--no-charts", "-q"];
    refused(dir.path(), &args, 2, &["record[1]", "no_such_metric"]);
    assert!(!dir.path().join("out/t/data.csv").exists());
}

/// Item 8: a figure too large to draw failed after the sweep had run and written
/// `data.csv`, leaving a stale `.data.csv.partial`; its size is now refused with the spec.
#[test]
fn a_figure_too_large_is_refused_before_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{SWEEP_HEAD}[[axes]]\nfield = \"pitch_um\"\nfrom = 1.0\nto = 10.0\nsteps = 3\n\n\
         [[figures]]\nfile = \"big.png\"\npanel_width = 9000\n\n\
         [[figures.panels]]\nkind = \"lines\"\nx = \"pitch_um\"\ny = \"fov_max_deg\"\n\n\
         [[figures.panels]]\nkind = \"lines\"\nx = \"pitch_um\"\ny = \"fov_max_deg\"\n"
    );
    std::fs::write(dir.path().join("t.toml"), text).unwrap();
    let args = ["sweep", "t.toml", "--results", "out", "-q"];
    refused(
        dir.path(),
        &args,
        2,
        &["figures[0]", "2 panels of 9000 x 650 px exceed"],
    );
    assert!(!dir.path().join("out/t").exists(), "nothing written");
}

/// Item 8 (every check before the work): a reference-hologram spacing out of range was
/// refused only after every candidate had been validated; now before anything runs.
#[test]
fn a_reference_hologram_spacing_out_of_range_is_refused_first() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "validate",
        "--scene",
        "plane",
        "-q",
        "--reference-hologram",
        "100",
    ];
    let r = refused(dir.path(), &args, 2, &["hologram_spacing_px", "0.25 to 16"]);
    assert!(
        r.stdout.is_empty(),
        "refused before any method ran: {}",
        r.stdout
    );
}

/// Item 2: `--reference-px 0` divided by zero (exit 101) in validate, export, hogel and
/// explore; it is refused by name in all four, before any work or output folder.
#[test]
fn a_zero_pixel_crop_is_refused_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    for command in ["validate", "export", "hogel", "explore"] {
        let mut args = vec![command, "--reference-px", "0", "-q"];
        args.extend(match command {
            "export" => ["-o", "out.json"],
            "validate" => ["--scene", "plane"],
            _ => ["-o", "out"],
        });
        refused(dir.path(), &args, 2, &["reference_px", "at least 1 pixel"]);
        assert!(!dir.path().join("out").exists() && !dir.path().join("out.json").exists());
    }
}
