//! `docs/json.md` lists every key the JSON outputs write: `model --json --layout`,
//! `validate --json`, `renderer.json` (`export`) and the SLM sidecar (`hologram --slm`). Each
//! key of each output must be named in the first column of one of its tables, so that a key
//! added without its line fails here.
//! The validation runs on a small SLM (160x120, 2x2 hogels, 5 px/deg: seconds); the two
//! records it leaves empty unless asked for (the reference hologram's, minutes, and the error
//! budget's, one more validation per line) are checked as their types serialise.

use std::collections::BTreeSet;

use crate::util::{SMALL_DESIGN, holodesign};
use assert_cmd::Command;
use serde_json::Value;

/// The key names `docs/json.md` documents: every backticked name in the first column of a
/// table row, its last path component (`hogels[].projection` documents `projection`).
fn documented() -> BTreeSet<String> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/json.md"))
        .expect("docs/json.md");
    let mut out = BTreeSet::new();
    for line in text.lines().filter(|l| l.starts_with("| `")) {
        let first = line.split('|').nth(1).unwrap_or_default();
        for (i, token) in first.split('`').enumerate() {
            if i % 2 == 1 {
                let name = token.rsplit(['.', ']']).next().unwrap_or(token);
                out.insert(name.trim_start_matches('[').to_string());
            }
        }
    }
    out
}

/// Every object key in `value` at `path`, with its path, except below `skip` (objects whose
/// keys are data or documented elsewhere).
fn keys(value: &Value, path: &str, skip: &[&str], out: &mut Vec<(String, String)>) {
    if skip.contains(&path) {
        return;
    }
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                let at = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                out.push((k.clone(), at.clone()));
                keys(v, &at, skip, out);
            }
        }
        Value::Array(items) => {
            for v in items {
                keys(v, &format!("{path}[]"), skip, out);
            }
        }
        _ => {}
    }
}

/// The keys of `value` that `docs/json.md` does not name, by path.
fn undocumented(value: &Value, skip: &[&str]) -> Vec<String> {
    let names = documented();
    let mut all = Vec::new();
    keys(value, "", skip, &mut all);
    assert!(!all.is_empty());
    let mut missing: Vec<String> = all
        .into_iter()
        .filter(|(k, _)| !names.contains(k))
        .map(|(_, at)| at)
        .collect();
    missing.dedup();
    missing
}

fn json(cmd: &mut Command) -> Value {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn every_key_of_model_json_is_documented() {
    let report = json(holodesign().args(["model", "--json", "--layout"]));
    let missing = undocumented(&report, &[]);
    assert!(missing.is_empty(), "not in docs/json.md: {missing:#?}");
    // The check can fail: a key the docs do not name is reported with its path.
    let mut extra = report.clone();
    extra["effective_slm"]["no_such_key"] = 1.into();
    assert_eq!(
        undocumented(&extra, &[]),
        vec!["effective_slm.no_such_key".to_string()]
    );
}

#[test]
fn every_key_of_validate_json_and_renderer_json_is_documented() {
    let record = json(
        holodesign()
            .args(["validate", "--scene", "occluders", "--fit", "--json", "-q"])
            .args(SMALL_DESIGN)
            .args(["--tolerance-db", "10", "--timing-s", "0", "--draws", "2"]),
    );
    let missing = undocumented(&record, &[]);
    assert!(missing.is_empty(), "not in docs/json.md: {missing:#?}");
    let ideal = holodesign::validate::IdealRecord {
        psnr_db: 40.0,
        ssim: 0.9,
        form: String::new(),
        converged_db: 50.0,
        spacing_px: 2.0,
        emitters: 1,
        classes: 1,
        pairs: 1,
        seconds: 1.0,
    };
    let line = holodesign::validate::BudgetEntry {
        switched_off: String::new(),
        label: String::new(),
        worst_psnr_db: None,
        gain_db: None,
        why_not: None,
    };
    for part in [
        serde_json::to_value(ideal).unwrap(),
        serde_json::to_value(line).unwrap(),
    ] {
        let missing = undocumented(&part, &[]);
        assert!(missing.is_empty(), "not in docs/json.md: {missing:#?}");
    }

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("renderer.json");
    holodesign()
        .args(["export", "--scene", "occluders", "--fit", "-q", "-o"])
        .arg(&path)
        .args(SMALL_DESIGN)
        .args(["--tolerance-db", "10"])
        .assert()
        .success();
    let config: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    // The design spec's keys are the design file's (docs/commands.md); the timings are keyed
    // by their path in the record.
    let missing = undocumented(&config, &["design", "timing.report"]);
    assert!(missing.is_empty(), "not in docs/json.md: {missing:#?}");
}

/// The SLM sidecar's keys too, with the lookup table that adds `lut`.
#[test]
fn every_key_of_the_slm_sidecar_is_documented() {
    let dir = tempfile::tempdir().unwrap();
    let lut = dir.path().join("lut.txt");
    std::fs::write(&lut, (0..256).map(|l| format!("{l}\n")).collect::<String>()).unwrap();
    holodesign()
        .args([
            "hologram",
            "--scene",
            "occluders",
            "--fit",
            "--method",
            "stereogram",
        ])
        .args(SMALL_DESIGN)
        .args(["--slm", "PLUTO", "--slm-lut"])
        .arg(&lut)
        .arg("-o")
        .arg(dir.path())
        .assert()
        .success();
    let text = std::fs::read_to_string(dir.path().join("slm_532nm.json")).unwrap();
    let sidecar: Value = serde_json::from_str(&text).unwrap();
    assert!(sidecar["lut"].is_array(), "the table is recorded");
    let missing = undocumented(&sidecar, &[]);
    assert!(missing.is_empty(), "not in docs/json.md: {missing:#?}");
}
