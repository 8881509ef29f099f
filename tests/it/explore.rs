//! The search for the cheapest configuration a scene needs (`explore`, `studies::search`), on
//! the small plane-wave design of `tests/it/validate_cli.rs` (160×120 pixels of 8 um, 5 px/deg)
//! so that each validation takes seconds; the physics per pixel is the full design's.
//!
//! What the search must show, checked from what it writes and independently of how it found
//! it: exactly one configuration recommended, it passed, and every configuration cheaper by
//! the prediction and one step from it along one axis was validated and failed. And that the
//! check can fail: a tolerance nothing meets recommends nothing, and the budget stops it.

use std::collections::HashMap;
use std::path::Path;

use crate::util::{SMALL_DESIGN, holodesign};
use holodesign::display::{Design, DesignSpec};
use holodesign::studies::search::{Axes, Search};

/// The axes searched: two methods, two grids, the design's sampling, one precision (at 10
/// px/deg each validation takes three times as long).
const AXES: [&str; 8] = [
    "--methods",
    "stereogram,light-field",
    "--grids",
    "2x2,4x2",
    "--ppd",
    "5",
    "--precisions",
    "f32",
];

/// One row of configurations.csv, by column name.
fn rows(path: &Path) -> Vec<HashMap<String, String>> {
    let mut csv = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    csv.records()
        .map(|r| {
            let r = r.unwrap();
            header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

/// The axis values of a row, in the order of the flags (an index along each axis).
fn position(row: &HashMap<String, String>) -> [usize; 4] {
    let index = |list: &[&str], v: &str| list.iter().position(|x| *x == v).unwrap();
    [
        index(&["stereogram", "light-field"], &row["method"]),
        index(&["2x2", "4x2"], &row["hogels"]),
        [5.0]
            .iter()
            .position(|&x| x == row["ppd"].parse::<f64>().unwrap())
            .unwrap(),
        index(&["complex"], &row["encoding"]),
    ]
}

#[test]
fn explore_recommends_one_that_passes_and_every_cheaper_neighbour_fails() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("explore");
    let run = holodesign()
        .args([
            "explore",
            "--scene",
            "occluders",
            "-q",
            "--tolerance-db",
            TOLERANCE_PASS,
        ])
        .args(SMALL_DESIGN)
        .args(AXES)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let rows = rows(&out.join("configurations.csv"));
    for column in [
        "method",
        "hogels",
        "ppd",
        "precision",
        "encoding",
        "predicted_frame_s",
        "frame_s",
        "worst_psnr_db",
        "passed",
        "recommended",
    ] {
        assert!(rows[0].contains_key(column), "no column {column}");
    }
    let recommended: Vec<usize> = (0..rows.len())
        .filter(|&i| rows[i]["recommended"] == "true")
        .collect();
    assert_eq!(recommended.len(), 1, "{rows:?}");
    let r = recommended[0];
    assert_eq!(rows[r]["passed"], "true");
    let cost = |i: usize| rows[i]["predicted_frame_s"].parse::<f64>().unwrap();
    let at = position(&rows[r]);
    let mut neighbours = 0;
    for (i, row) in rows.iter().enumerate() {
        let p = position(row);
        let steps: Vec<usize> = (0..4).map(|k| p[k].abs_diff(at[k])).collect();
        let one_step = steps.iter().sum::<usize>() == 1;
        if one_step && cost(i) < cost(r) {
            neighbours += 1;
            assert_eq!(
                row["passed"], "false",
                "cheaper neighbour {row:?} of {:?}",
                rows[r]
            );
        }
    }
    // The answer is not the cheapest configuration: the tolerance sits between them, so the
    // tightness is shown by at least one failed neighbour.
    assert!(neighbours >= 1, "{rows:?}");
    // The summary says why each neighbour failed; the chart and the pictures are there.
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("## 4. Recommendation"), "{summary}");
    assert!(summary.contains("under the tolerance"), "{summary}");
    assert!(summary.contains("tight along every axis"), "{summary}");
    for file in ["search.png", "pictures/contact_sheet.png", "renderer.json"] {
        assert!(out.join(file).is_file(), "no {file}");
    }
    // Run again into the same folder: every validation comes from the journal, the rows
    // are the same, and only what the outputs show is validated again.
    let journal = std::fs::read_to_string(out.join(".journal.jsonl")).unwrap();
    let validated = rows.iter().filter(|r| !r["validated"].is_empty()).count();
    assert_eq!(journal.lines().count(), validated, "{journal}");
    // A line cut off by a killed run is dropped, not an error.
    std::fs::write(
        out.join(".journal.jsonl"),
        format!("{journal}{{\"key\": \"cut"),
    )
    .unwrap();
    let resumed = holodesign()
        .args([
            "explore",
            "--scene",
            "occluders",
            "-q",
            "--tolerance-db",
            TOLERANCE_PASS,
        ])
        .args(SMALL_DESIGN)
        .args(AXES)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(resumed.status.code(), Some(0));
    // The same rows, matched by configuration: their order follows the cost model, which is
    // calibrated on timings, so two configurations predicted nearly alike may swap places.
    let again = self::rows(&out.join("configurations.csv"));
    assert_eq!(again.len(), rows.len());
    let key = |r: &HashMap<String, String>| {
        ["label", "hogels", "ppd", "precision", "encoding", "phase"].map(|c| r[c].clone())
    };
    for a in &rows {
        let b = again
            .iter()
            .find(|b| key(b) == key(a))
            .expect("the row is there again");
        for column in ["worst_psnr_db", "passed", "recommended", "validated"] {
            assert_eq!(a[column], b[column], "{column}: {a:?} then {b:?}");
        }
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains(&format!("Resumed: {validated} of the {validated}")),
        "{summary}"
    );
    // The exported configuration validates again.
    let again = holodesign()
        .args(["validate", "-q", "--config"])
        .arg(out.join("renderer.json"))
        .output()
        .unwrap();
    assert_eq!(
        again.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
}

/// The tolerance the recommendation meets and the cheapest configuration does not: measured
/// here, the stereogram scores 11.94 dB on 2x2 hogels and 12.05 on 4x2, the paper's kernel
/// 12.32 on 2x2 (0.64 mm hogels widen each sample by about λz/w_h = 0.4 mm at 495 mm; see
/// `tests/it/validate_cli.rs`).
const TOLERANCE_PASS: &str = "12.2";

/// A search on the CLI tests' small design with the occluders: the stereogram and the paper's
/// kernel on 2x2 hogels at 5 px/deg, f32.
fn small_search(tolerance_db: f64, budget: u32, max_classes: Option<u32>) -> Search {
    let spec = DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("160x120".into()),
        hogels: Some("2x2".into()),
        angular_sampling_ppd: Some(5.0),
        ..DesignSpec::default()
    };
    let design = Design::from_spec(&spec).unwrap();
    let params = holodesign::scene::SceneParams::for_design(&design);
    let scene = holodesign::scene::fit(
        &holodesign::scene::builtin("occluders", &params).unwrap(),
        &params,
    );
    Search {
        spec,
        scene_name: "occluders".into(),
        scene,
        axes: Axes {
            methods: vec!["stereogram".into(), "light-field".into()],
            grids: vec![(2, 2)],
            ppd: vec![5.0],
            precisions: vec![holodesign::cgh::Precision::F32],
            ..Axes::default()
        },
        tolerance_db,
        budget,
        reference_px: None,
        max_classes,
    }
}

#[test]
fn a_tolerance_nothing_meets_recommends_nothing_within_the_budget() {
    // The reference converges to about 38 dB here: it ranks up to 28 dB.
    let search = small_search(27.0, 1, None);
    let found = search.run(&mut |_| {}, &mut Vec::new()).unwrap();
    assert_eq!(found.recommended, None);
    assert!(found.budget_ran_out);
    let validated: Vec<_> = found
        .rows
        .iter()
        .filter(|r| r.validated.is_some())
        .collect();
    assert_eq!(validated.len(), 1);
    assert_eq!(validated[0].passed, Some(false));
    // The cheapest by the prediction went first: the stereogram, whose FFT is cheaper than the
    // paper kernel's pairs.
    assert_eq!(found.rows[0].method, "stereogram");
    assert!(found.rows[0].predicted_frame_s < found.rows[1].predicted_frame_s);
    assert!(found.rows.iter().all(|r| !r.recommended));
}

/// A bound on the classes below what any configuration needs (each needs at least 2x2
/// angular classes) validates nothing, recommends nothing and says why in every row; it is
/// not the budget that stopped it.
#[test]
fn a_class_bound_nothing_fits_validates_nothing_and_says_why() {
    let search = small_search(12.2, 4, Some(3));
    let found = search.run(&mut |_| {}, &mut Vec::new()).unwrap();
    assert_eq!(found.recommended, None);
    assert!(!found.budget_ran_out);
    assert_eq!(found.too_costly as usize, found.rows.len());
    for row in &found.rows {
        assert_eq!(row.validated, None, "{row:?}");
        assert!(row.note.contains("over the bound of 3"), "{row:?}");
    }
}

/// The phase model is an axis of the search: each setting is a configuration of its own,
/// named in its row and its label, and validated under its own model. A zero phase makes the
/// diffuse bunny a mirror, so the axis ranks: it fails where the paper's independent phases
/// pass. The prototype at 515 nm, its 16x9 hogels at 30 px/deg, the stereogram (the cheapest
/// kernel), a 128-px crop at the centre.
#[test]
fn the_phase_model_is_an_axis_that_ranks() {
    use holodesign::cgh::method::PhaseSetting;
    let spec = DesignSpec {
        wavelength_nm: Some(vec![515.0]),
        ..DesignSpec::prototype()
    };
    let design = Design::from_spec(&spec).unwrap();
    let params = holodesign::scene::SceneParams::for_design(&design);
    let scene = holodesign::scene::fit(
        &holodesign::scene::builtin("bunny", &params).unwrap(),
        &params,
    );
    let search = Search {
        spec,
        scene_name: "bunny".into(),
        scene,
        axes: Axes {
            methods: vec!["stereogram".into()],
            grids: vec![(16, 9)],
            ppd: vec![30.0],
            phases: vec![PhaseSetting::Zero, PhaseSetting::Sample],
            ..Axes::default()
        },
        tolerance_db: 20.0,
        budget: 4,
        reference_px: Some(128),
        max_classes: None,
    };
    // The zero phase alone: validated under its own model, and it fails (measured 17.4 dB).
    let zero = Search {
        axes: Axes {
            phases: vec![PhaseSetting::Zero],
            ..search.axes.clone()
        },
        budget: 1,
        ..search.clone()
    };
    let found = zero.run(&mut |_| {}, &mut Vec::new()).unwrap();
    let row = &found.rows[0];
    assert_eq!(
        (row.label.as_str(), row.phase.as_str()),
        ("stereogram/phase:zero", "zero")
    );
    let score = &found.measured[0].as_ref().unwrap().report.methods[0];
    assert_eq!(score.phase, "zero");
    assert!(score.worst_psnr_db < 20.0, "{}", score.worst_psnr_db);
    assert_eq!(found.recommended, None);
    // Both: two configurations, and the paper's phases are the answer (measured 23.2 dB).
    let found = search.run(&mut |_| {}, &mut Vec::new()).unwrap();
    assert_eq!(found.rows.len(), 2);
    let r = found.recommended.expect("the paper's phases pass");
    assert_eq!(
        (found.rows[r].label.as_str(), found.rows[r].phase.as_str()),
        ("stereogram", "sample")
    );
    let score = &found.measured[r].as_ref().unwrap().report.methods[0];
    assert_eq!(score.phase, "sample");
    assert!(score.worst_psnr_db > 20.0, "{}", score.worst_psnr_db);
    // The zero phase, validated or not, is not the answer: where it was predicted cheaper it
    // was validated first and failed.
    let z = 1 - r;
    assert!(
        !found.rows[z].passed.unwrap_or(false),
        "{:?}",
        found.rows[z]
    );
}
