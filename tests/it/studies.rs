//! The studies (`holodesign::studies`) on tiny sizes: Fig. 14's spots against eqs. 25/26,
//! Fig. 18's PSNR rising with the phase bits, Fig. 10's encodings against the complex field.
//! And their committed pages: each `results/<NAME>/README.md` is what the study writes from
//! the `data.csv` beside it, so a page left behind by new rows fails here; `study --redraw`
//! rewrites one from its `data.csv`.

use std::path::{Path, PathBuf};

use holodesign::studies::fig11::Fig11Config;
use holodesign::studies::fig15::Fig15Config;
use holodesign::studies::fig17::Fig17Config;
use holodesign::studies::fresnel::FresnelConfig;
use holodesign::studies::hogel::HogelStudy;
use holodesign::studies::occlusion::OcclusionConfig;
use holodesign::studies::phase_models::PhaseModelsStudy;
use holodesign::studies::precision::PrecisionConfig;
use holodesign::studies::{
    Fig10Config, Fig14Config, Fig18Config, SceneConfig, Study, parse_rows, readme,
};

use crate::util::{holodesign, refusal};

/// A 64×64, 8 um SLM (DoF 7.7 mm) with 4×4 points at 3 and 5 mm.
fn tiny_scene() -> SceneConfig {
    SceneConfig {
        pixels: 64,
        pitch_m: 8e-6,
        points_per_side: 4,
        depths_m: vec![3e-3, 5e-3],
        pupil_diameter_m: 4e-3,
        seed: 7,
    }
}

/// Sec. 7.5, eq. 25: cropped ÷32 (60×34 at 8 um, 120×68 at 4 um), points at the paper's 1 m
/// and 2 m lie beyond both DoFs; the main lobe is z0·λ/w_s for both SLMs. 15 %: the tests in
/// tests/it/reconstruct.rs measure within 10 % on crops twice as large.
#[test]
fn fig14_spots_beyond_the_dof_follow_eq25() {
    let rows = Fig14Config {
        crop: 32,
        depths_m: vec![1.0, 2.0],
        ..Fig14Config::default()
    }
    .run(&mut |_| {})
    .unwrap();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let rel = (r.measured_x_um - r.formula_um).abs() / r.formula_um;
        assert!(rel < 0.15, "{r:?}");
        assert!(r.depth_m > r.dof_m);
    }
}

#[test]
fn fig14_refuses_a_zero_crop_naming_the_field() {
    let e = Fig14Config {
        crop: 0,
        ..Fig14Config::default()
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("crop"), "{e}");
}

/// Sec. 7.2, Fig. 18: more phase bits, closer to the unquantized phase-only hologram.
#[test]
fn fig18_psnr_rises_with_bits_and_8_bits_reach_40_db() {
    let rows = Fig18Config {
        scene: tiny_scene(),
    }
    .run(&mut |_| {})
    .unwrap();
    assert_eq!(rows.len(), 8);
    for pair in rows.windows(2) {
        assert!(
            pair[1].psnr_vs_phase_only_db > pair[0].psnr_vs_phase_only_db,
            "{pair:?}"
        );
    }
    assert!(rows[7].psnr_vs_phase_only_db >= 40.0, "{:?}", rows[7]);
    // Against the complex field, quantization cannot beat discarding the amplitude.
    assert!(rows.iter().all(|r| r.psnr_vs_complex_db.is_finite()));
}

/// Fig. 10: the complex field against itself is exact; phase-only is not; a low-resolution
/// amplitude helps.
#[test]
fn fig10_complex_is_exact_and_phase_only_is_worse() {
    let rows = Fig10Config {
        scene: tiny_scene(),
    }
    .run(&mut |_| {})
    .unwrap();
    let by = |block: u32| rows.iter().find(|r| r.amplitude_block_px == block).unwrap();
    assert_eq!(by(1).psnr_db, f64::INFINITY);
    assert!(by(0).psnr_db < by(1).psnr_db && by(0).ssim < 1.0);
    assert!(by(2).psnr_db > by(0).psnr_db, "{rows:?}");
}

#[test]
fn scene_refuses_a_pitch_below_half_the_wavelength_naming_the_field() {
    let e = Fig18Config {
        scene: SceneConfig {
            pitch_m: 0.2e-6,
            ..tiny_scene()
        },
    }
    .run(&mut |_| {})
    .unwrap_err();
    assert!(e.to_string().contains("pitch_m"), "{e}");
}

/// Study `S`'s committed folder, `results/<NAME>/`, and the rows of its `data.csv`.
fn committed<S: Study>() -> (PathBuf, Vec<S::Row>) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results")
        .join(S::NAME);
    let csv = std::fs::read(dir.join("data.csv"))
        .unwrap_or_else(|e| panic!("results/{}/data.csv: {e}", S::NAME));
    let rows = parse_rows(&csv).unwrap_or_else(|e| panic!("results/{}/data.csv: {e}", S::NAME));
    (dir, rows)
}

/// What is wrong with `page`, study `S`'s committed README.md, for `rows`: `None` when it is
/// the page the study writes from them, byte for byte.
fn stale<S: Study>(rows: &[S::Row], page: &str) -> Option<String> {
    let written = readme(&S::default(), rows);
    if written == page {
        return None;
    }
    let line = written
        .lines()
        .zip(page.lines())
        .position(|(a, b)| a != b)
        .unwrap_or(written.lines().count().min(page.lines().count()));
    Some(format!(
        "results/{}/README.md is not the page its data.csv gives (first difference on line \
         {}); rewrite it with `cargo run --release -- study {} --redraw`",
        S::NAME,
        line + 1,
        S::COMMAND
    ))
}

/// The committed page of study `S` checked against its committed rows.
fn check_committed<S: Study>() -> Option<String> {
    let (dir, rows) = committed::<S>();
    let page = std::fs::read_to_string(dir.join("README.md")).unwrap_or_default();
    stale::<S>(&rows, &page)
}

/// Issue 17: every study with committed results (all but `hogel`, whose results the
/// `hogel` command writes) has its page, and the page says what its rows say.
#[test]
fn every_committed_study_page_is_written_from_its_data() {
    let stale: Vec<String> = [
        check_committed::<Fig10Config>(),
        check_committed::<Fig11Config>(),
        check_committed::<Fig14Config>(),
        check_committed::<Fig15Config>(),
        check_committed::<Fig17Config>(),
        check_committed::<Fig18Config>(),
        check_committed::<FresnelConfig>(),
        check_committed::<OcclusionConfig>(),
        check_committed::<PhaseModelsStudy>(),
        check_committed::<PrecisionConfig>(),
    ]
    .into_iter()
    .flatten()
    .collect();
    assert!(stale.is_empty(), "{}", stale.join("\n"));
}

/// The check can fail: one changed cell changes the page (its findings and its table), and
/// the message names the command that rewrites it.
#[test]
fn a_page_is_stale_once_one_cell_of_its_rows_changes() {
    let (_, mut rows) = committed::<Fig18Config>();
    let page = readme(&Fig18Config::default(), &rows);
    assert_eq!(stale::<Fig18Config>(&rows, &page), None);
    rows[7].psnr_vs_phase_only_db += 1.0;
    let message = stale::<Fig18Config>(&rows, &page).expect("the page differs");
    assert!(message.contains("study fig18 --redraw"), "{message}");
    let (_, mut rows) = committed::<PhaseModelsStudy>();
    let page = readme(&PhaseModelsStudy::default(), &rows);
    rows[0].worst_psnr_db -= 1.0;
    let message = stale::<PhaseModelsStudy>(&rows, &page).expect("the page differs");
    assert!(message.contains("study phase-models --redraw"), "{message}");
}

/// A study without rows still has a page (findings need rows, and none are invented).
#[test]
fn a_page_of_no_rows_says_so() {
    fn empty<S: Study>() -> String {
        readme(&S::default(), &[])
    }
    for page in [
        empty::<Fig10Config>(),
        empty::<Fig11Config>(),
        empty::<Fig14Config>(),
        empty::<Fig15Config>(),
        empty::<Fig17Config>(),
        empty::<Fig18Config>(),
        empty::<FresnelConfig>(),
        empty::<HogelStudy>(),
        empty::<OcclusionConfig>(),
        empty::<PhaseModelsStudy>(),
        empty::<PrecisionConfig>(),
    ] {
        assert!(page.contains("Nothing: the study has no rows."), "{page}");
        assert!(page.contains("## The rows\n\nNone.\n"), "{page}");
    }
}

/// `study fig18 --redraw` rewrites the committed page and a chart from a copy of the
/// committed data.csv, without running the study.
#[test]
fn study_redraw_writes_the_page_and_the_chart_from_data_csv() {
    let (dir, _) = committed::<Fig18Config>();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("fig18");
    std::fs::create_dir(&out).unwrap();
    std::fs::copy(dir.join("data.csv"), out.join("data.csv")).unwrap();
    holodesign()
        .args(["study", "fig18", "--redraw", "-o"])
        .arg(tmp.path())
        .assert()
        .success();
    assert_eq!(
        std::fs::read_to_string(out.join("README.md")).unwrap(),
        std::fs::read_to_string(dir.join("README.md")).unwrap()
    );
    let png = std::fs::read(out.join("chart.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG\r\n\x1a\n"),
        "chart.png is not a PNG"
    );
    assert_eq!(
        std::fs::read(out.join("data.csv")).unwrap(),
        std::fs::read(dir.join("data.csv")).unwrap()
    );
}

/// `--redraw` refuses (exit 2) a data.csv that is missing, or one of whose rows does not
/// parse, naming the file (and the line).
#[test]
fn study_redraw_refuses_a_missing_or_broken_data_csv_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("fig18").join("data.csv");
    let redraw = || {
        let mut cmd = holodesign();
        cmd.args(["study", "fig18", "--redraw", "-o"])
            .arg(tmp.path());
        cmd
    };
    let stderr = refusal(&mut redraw());
    assert!(stderr.contains(&data.display().to_string()), "{stderr}");
    assert!(stderr.contains("study fig18"), "{stderr}");

    std::fs::create_dir(tmp.path().join("fig18")).unwrap();
    std::fs::write(
        &data,
        "bits,psnr_vs_phase_only_db,ssim_vs_phase_only,psnr_vs_complex_db,ssim_vs_complex\n\
         1,45.1,0.97,44.1,0.96\n\
         2,fifty,0.99,47.7,0.99\n",
    )
    .unwrap();
    let stderr = refusal(&mut redraw());
    assert!(stderr.contains(&data.display().to_string()), "{stderr}");
    assert!(stderr.contains("line: 3"), "{stderr}");
    assert!(!tmp.path().join("fig18").join("README.md").exists());
}

/// The hogel study has no committed rows: its findings on two made-up rows, one grid that
/// misses the tolerance and one that meets it, name the one that meets it.
#[test]
fn hogel_findings_recommend_the_cheapest_grid_that_passes() {
    let row = |hogels: &str, psnr: f64, pairs: u64| holodesign::studies::hogel::HogelRow {
        hogels: hogels.into(),
        hogel_mm: 1.0,
        error_free_fraction: 0.9,
        pairs_per_frame: pairs,
        worst_psnr_db: psnr,
        worst_ssim: 0.9,
        frame_s: 1.0,
        passed: psnr >= 30.0,
        subaperture_arcmin: 1.0,
        footprint_arcmin: 2.0,
        hogel_corners: 4,
        reference_id: "id".into(),
        reference_converged_db: 50.0,
    };
    let study = HogelStudy::default();
    let findings = study.findings(&[row("16x9", 25.0, 10), row("32x18", 31.5, 20)]);
    assert_eq!(findings.len(), 3, "{findings:#?}");
    assert!(findings[0].contains("25.0 dB") && findings[0].contains("missing"));
    assert!(findings[1].contains("31.5 dB") && findings[1].contains("meeting"));
    assert!(findings[2].ends_with("is 32x18."), "{}", findings[2]);
}
