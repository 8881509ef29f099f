//! `holodesign sweep` and `merge` end to end: a sweep killed part-way resumes without losing or
//! duplicating a row and ends byte-identical to an uninterrupted run; shards merge into
//! exactly the file a single run writes; malformed specs are refused naming the part.
//! The specs here are small (a few hundred points) but use the same code path as the shipped
//! ones.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

use assert_cmd::cargo::CommandCargoExt;

use crate::util::{holodesign, holodesign_in_temp};

const SPEC: &str = r#"
title = "test sweep"
record = ["fov_max_deg", "eye_relief_min_mm", "regime", "pitch_bound_width_mm"]

[base]
illumination = "spherical"
wavelength_nm = [532.0]
resolution = "1920x1080"
hogels = "1x1"

[[axes]]
field = "pitch_um"
from = 1.0
to = 10.0
steps = 20

[[axes]]
field = "width_mm"
from = 5.0
to = 100.0
steps = 15

[[figures]]
file = "chart.png"
title = "test"

[[figures.panels]]
kind = "heatmap"
x = "pitch_um"
y = "width_mm"
z = "fov_max_deg"
contours = [20.0, 40.0]
divider = "pitch_bound_width_mm"
catalogue_markers = true
"#;
const POINTS: usize = 300;

fn write_spec(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("t.toml");
    fs::write(&path, text).unwrap();
    path
}

fn sweep(dir: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    let spec = dir.join("t.toml");
    holodesign()
        .current_dir(dir)
        .arg("sweep")
        .arg(&spec)
        .args(["--results", "out", "--no-charts"])
        .args(extra)
        .assert()
}

fn data(dir: &Path) -> Vec<u8> {
    fs::read(dir.join("out/t/data.csv")).unwrap()
}

fn lines(path: &Path) -> usize {
    fs::read(path)
        .map(|b| b.iter().filter(|&&c| c == b'\n').count())
        .unwrap_or(0)
}

/// A reference run, uninterrupted.
fn reference() -> (tempfile::TempDir, Vec<u8>) {
    let dir = tempfile::tempdir().unwrap();
    write_spec(dir.path(), SPEC);
    sweep(dir.path(), &["--quiet"]).success();
    let bytes = data(dir.path());
    (dir, bytes)
}

#[test]
fn a_complete_run_writes_one_row_per_point_in_order() {
    let (_dir, bytes) = reference();
    let text = String::from_utf8(bytes).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), POINTS + 1);
    assert!(rows[0].starts_with("point,pitch_um,width_mm,fov_max_deg,"));
    for (i, row) in rows[1..].iter().enumerate() {
        assert!(row.starts_with(&format!("{i},")), "row {i}: {row}");
    }
}

#[test]
fn a_killed_sweep_resumes_without_losing_or_duplicating_rows() {
    let (_ref_dir, expected) = reference();
    let dir = tempfile::tempdir().unwrap();
    write_spec(dir.path(), SPEC);
    let partial = dir.path().join("out/t/.data.csv.partial");

    // The test hook makes the run stop writing after 120 rows and hang; then it is killed
    // with SIGKILL, as a crashed or killed job would be.
    let mut child = std::process::Command::cargo_bin("holodesign")
        .unwrap()
        .current_dir(dir.path())
        .args([
            "sweep",
            "t.toml",
            "--results",
            "out",
            "--no-charts",
            "--quiet",
        ])
        .env("HOLODESIGN_TEST_HALT_AFTER", "120")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while lines(&partial) < 2 + 120 {
        assert!(Instant::now() < deadline, "the sweep never wrote 120 rows");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it was killed"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(
        lines(&partial),
        2 + 120,
        "spec line, header and 120 whole rows"
    );
    assert!(
        !dir.path().join("out/t/data.csv").exists(),
        "no data file from an unfinished run"
    );

    // A write cut off mid-line by the kill is dropped, not kept or duplicated; a whole row
    // edited by hand (still well-formed: its field of view raised) no longer matches its
    // seal and is computed again rather than carried into data.csv.
    let text = fs::read_to_string(&partial).unwrap();
    let mut rows: Vec<String> = text.lines().map(String::from).collect();
    let mut cells: Vec<String> = rows[7].split(',').map(String::from).collect();
    cells[3] = "99.5".into();
    rows[7] = cells.join(",");
    let mut bytes = (rows.join("\n") + "\n").into_bytes();
    bytes.extend_from_slice(b"999,4.3,12");
    fs::write(&partial, bytes).unwrap();

    let out = sweep(dir.path(), &[]).success();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(stderr.contains("119 finished points kept"), "{stderr}");
    assert!(
        stderr.contains("1 points of the interrupted run do not match their seal"),
        "{stderr}"
    );
    assert!(stderr.contains("181 computed, 119 resumed"), "{stderr}");
    assert_eq!(
        data(dir.path()),
        expected,
        "the resumed run's file equals an uninterrupted one"
    );
    assert!(
        !partial.exists(),
        "the partial file is removed when the sweep completes"
    );
}

#[test]
fn a_partial_file_of_another_spec_is_not_resumed() {
    let (_ref_dir, expected) = reference();
    let dir = tempfile::tempdir().unwrap();
    write_spec(dir.path(), SPEC);
    fs::create_dir_all(dir.path().join("out/t")).unwrap();
    let header = "point,pitch_um,width_mm,fov_max_deg,eye_relief_min_mm,regime,pitch_bound_width_mm,unmet,error,row_sha256\n";
    fs::write(
        dir.path().join("out/t/.data.csv.partial"),
        format!("# spec 0000000000000000\n{header}0,1,5,999,999,lens,1,,,0\n"),
    )
    .unwrap();
    let out = sweep(dir.path(), &[]).success();
    assert!(String::from_utf8_lossy(&out.get_output().stderr).contains("another spec"));
    assert_eq!(data(dir.path()), expected);
}

#[test]
fn shards_merge_into_exactly_the_single_run_file() {
    let (_ref_dir, expected) = reference();
    let dir = tempfile::tempdir().unwrap();
    write_spec(dir.path(), SPEC);
    for k in 0..3 {
        sweep(dir.path(), &["--quiet", "--shard", &format!("{k}/3")]).success();
        assert!(
            dir.path()
                .join(format!("out/t/shard-{k}-of-3.csv"))
                .exists()
        );
    }
    assert!(!dir.path().join("out/t/data.csv").exists());
    holodesign()
        .current_dir(dir.path())
        .args(["merge", "t.toml", "--results", "out", "--no-charts"])
        .assert()
        .success();
    assert_eq!(
        data(dir.path()),
        expected,
        "merged shards equal a single run byte for byte"
    );
}

/// `--shard auto` on a Slurm job array (the variables Slurm sets, here by hand: tasks 0–2 of
/// 3) and `--shard auto/3` on a Kubernetes indexed job: the merged shards equal one run.
#[test]
fn shards_of_a_slurm_array_or_an_indexed_job_merge_into_the_single_run_file() {
    let (_ref_dir, expected) = reference();
    type Vars = fn(usize) -> Vec<(&'static str, String)>;
    let schedulers: [(&str, Vars); 2] = [
        ("auto", |k| {
            vec![
                ("SLURM_ARRAY_TASK_ID", k.to_string()),
                ("SLURM_ARRAY_TASK_COUNT", "3".into()),
            ]
        }),
        ("auto/3", |k| vec![("JOB_COMPLETION_INDEX", k.to_string())]),
    ];
    for (flag, vars) in schedulers {
        let dir = tempfile::tempdir().unwrap();
        write_spec(dir.path(), SPEC);
        for k in 0..3 {
            let mut cmd = holodesign();
            for v in [
                "SLURM_ARRAY_TASK_ID",
                "SLURM_ARRAY_TASK_MIN",
                "SLURM_ARRAY_TASK_STEP",
                "SLURM_ARRAY_TASK_COUNT",
                "JOB_COMPLETION_INDEX",
            ] {
                cmd.env_remove(v);
            }
            cmd.envs(vars(k))
                .current_dir(dir.path())
                .args([
                    "sweep",
                    "t.toml",
                    "--results",
                    "out",
                    "--no-charts",
                    "--quiet",
                ])
                .args(["--shard", flag])
                .assert()
                .success();
            assert!(
                dir.path()
                    .join(format!("out/t/shard-{k}-of-3.csv"))
                    .exists()
            );
        }
        holodesign()
            .current_dir(dir.path())
            .args(["merge", "t.toml", "--results", "out", "--no-charts"])
            .assert()
            .success();
        assert_eq!(data(dir.path()), expected, "--shard {flag}");
    }
    // Without a scheduler's variables, auto is refused by name.
    let (dir, mut cmd) = holodesign_in_temp();
    write_spec(dir.path(), SPEC);
    let out = cmd
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX")
        .args(["sweep", "t.toml", "--results", "out", "--shard", "auto"])
        .assert()
        .code(2);
    assert!(
        String::from_utf8_lossy(&out.get_output().stderr).contains("shard: --shard auto needs"),
        "{:?}",
        out.get_output()
    );
}

#[test]
fn merge_refuses_missing_or_foreign_shards() {
    let dir = tempfile::tempdir().unwrap();
    write_spec(dir.path(), SPEC);
    sweep(dir.path(), &["--quiet", "--shard", "0/2"]).success();
    let merge = || {
        holodesign()
            .current_dir(dir.path())
            .args(["merge", "t.toml", "--results", "out", "--no-charts"])
            .assert()
    };
    let out = merge().code(2);
    assert!(
        String::from_utf8_lossy(&out.get_output().stderr).contains("shards 1 of 2 are missing")
    );
    // A shard from a different spec.
    sweep(dir.path(), &["--quiet", "--shard", "1/2"]).success();
    write_spec(
        dir.path(),
        &SPEC.replace("steps = 15", "steps = 15\nscale = \"linear\""),
    );
    let out = merge().code(2);
    assert!(String::from_utf8_lossy(&out.get_output().stderr).contains("another spec"));
}

#[test]
fn bad_shards_and_specs_are_refused_naming_the_part() {
    let dir = tempfile::tempdir().unwrap();
    write_spec(dir.path(), SPEC);
    for shard in ["3/3", "1", "a/b", "0/0"] {
        let out = sweep(dir.path(), &["--shard", shard]).code(2);
        assert!(
            String::from_utf8_lossy(&out.get_output().stderr).contains("shard"),
            "{shard}"
        );
    }
    let cases = [
        (
            SPEC.replace("field = \"pitch_um\"", "field = \"colour\""),
            "axes[0] (colour)",
        ),
        (SPEC.replace("steps = 20", "steps = 0"), "steps"),
        (
            SPEC.replace("record = [", "recrod = ["),
            "unknown field `recrod`",
        ),
        (
            SPEC.replace("z = \"fov_max_deg\"", "z = \"fov\""),
            "column 'fov'",
        ),
        (
            SPEC.replace("kind = \"heatmap\"", "kind = \"pie\""),
            "kind 'pie'",
        ),
        // A recorded key the report lacks: refused before the sweep (it made every row's
        // metrics empty, with exit 0).
        (
            SPEC.replace("\"regime\", ", "\"regime\", \"nonsense_key\", "),
            "record[3]: 'nonsense_key' is not a key",
        ),
    ];
    for (text, needle) in cases {
        write_spec(dir.path(), &text);
        let out = sweep(dir.path(), &["--quiet"]).code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(stderr.contains(needle), "expected '{needle}' in: {stderr}");
        assert!(!stderr.contains("panicked"));
    }
}

#[test]
fn points_the_model_refuses_are_rows_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    // Pitches below half the wavelength at the start of the axis.
    write_spec(
        dir.path(),
        &SPEC.replace("from = 1.0\nto = 10.0", "from = 0.1\nto = 10.0"),
    );
    sweep(dir.path(), &["--quiet"]).success();
    let text = String::from_utf8(data(dir.path())).unwrap();
    let first = text.lines().nth(1).unwrap();
    assert!(
        first.contains("pitch_um: 0.1 um is not above half the wavelength"),
        "{first}"
    );
    assert_eq!(text.lines().count(), POINTS + 1);
}
