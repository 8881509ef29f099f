//! `holodesign optimize`: the optimizer against closed forms where the optimum has one (computed
//! here from the formulas, not through the library's optics), against a brute-force twin where
//! it has none, infeasible problems, the design file's round trip through `model --design`, the
//! Pareto CSV, and the command's exit codes (0 found, 1 infeasible, 2 bad input).

use std::path::Path;

use holodesign::catalogue::Slm;
use holodesign::display::metrics::{Regime, ZoneStatus};
use holodesign::display::{Design, DesignSpec, evaluate};
use holodesign::optimize::{Objective, Problem, ProblemSpec, Solution, pareto_front, solve};
use serde_json::Value;

// ---------------------------------------------------------------------------------------------
// The formulas, written out here
// ---------------------------------------------------------------------------------------------

const MM: f64 = 1e-3;
const UM: f64 = 1e-6;
const NM: f64 = 1e-9;

/// tan of the maximum deflection half-angle, tan(asin(λ/2Δp)) (eq. 2).
fn tan_theta(wavelength: f64, pitch: f64) -> f64 {
    (wavelength / (2.0 * pitch)).asin().tan()
}

/// Eq. 38: d_e^pitch = w_e / (2·tan(asin(λ/2Δp))).
fn d_e_pitch(eye_box: f64, wavelength: f64, pitch: f64) -> f64 {
    eye_box / (2.0 * tan_theta(wavelength, pitch))
}

/// Eq. 31, the re-derived form (NOTES.md):
/// w̄_s = (tan(asin(sin(atan(1/(2·f/#))) + λ/2Δp)) / tan(asin(λ/2Δp)) − 1)·w_e.
fn w_bar(eye_box: f64, f_number: f64, wavelength: f64, pitch: f64) -> f64 {
    let arg = (1.0 / (2.0 * f_number)).atan().sin() + wavelength / (2.0 * pitch);
    (arg.asin().tan() / tan_theta(wavelength, pitch) - 1.0) * eye_box
}

/// FoV at the focus, 2·atan(w_s / 2d_F), degrees.
fn fov_deg(width: f64, d_f: f64) -> f64 {
    (2.0 * (width / (2.0 * d_f)).atan()).to_degrees()
}

fn rel_err(actual: f64, expected: f64) -> f64 {
    ((actual - expected) / expected).abs()
}

/// Agreement with a closed form: 1e-6 relative, and say how close it came.
fn assert_rel(actual: f64, expected: f64, what: &str) {
    let e = rel_err(actual, expected);
    println!("{what}: optimizer {actual}, formula {expected}, relative error {e:.2e}");
    assert!(
        e <= 1e-6,
        "{what}: optimizer {actual}, formula {expected}, relative error {e:.2e}"
    );
}

// ---------------------------------------------------------------------------------------------
// Problems
// ---------------------------------------------------------------------------------------------

/// A converging-wave design from scratch at 532 nm.
fn base(pitch_um: f64, resolution: &str, eye_box_mm: f64) -> DesignSpec {
    DesignSpec {
        pitch_um: Some(pitch_um),
        resolution: Some(resolution.into()),
        wavelength_nm: Some(vec![532.0]),
        illumination: Some("spherical".into()),
        eye_box_mm: Some(eye_box_mm),
        f_number_min: Some(1.0),
        ..DesignSpec::default()
    }
}

fn problem(base: DesignSpec, objective: Objective, focal_mm: [f64; 2]) -> ProblemSpec {
    ProblemSpec {
        focal_length_mm_range: Some(focal_mm.to_vec()),
        ..ProblemSpec::new(base, objective)
    }
}

fn solved(spec: &ProblemSpec) -> Solution {
    let problem = Problem::from_spec(spec).expect("a valid problem");
    solve(&problem).unwrap_or_else(|e| panic!("expected a design, got: {e}"))
}

fn active(s: &Solution) -> Vec<&'static str> {
    s.active().map(|c| c.key).collect()
}

/// The design file of a solution, read back and evaluated as `model --design` does.
fn reevaluate(s: &Solution) -> holodesign::display::Report {
    let spec = DesignSpec::from_toml(&s.best.toml()).expect("the design file parses");
    evaluate(&Design::from_spec(&spec).expect("the design file validates"))
}

// ---------------------------------------------------------------------------------------------
// Closed forms
// ---------------------------------------------------------------------------------------------

/// (1) Minimum eye relief for a 10 mm eye box at 532 nm on an 8 um SLM: the eye sits at the
/// focus, and the shortest focal length whose eye box (eq. 9) is 10 mm is
/// d_F = 10 mm / (2·tan(asin(λ/2Δp))).
#[test]
fn min_eye_relief_is_the_eye_box_focal_length() {
    let s = solved(&problem(
        base(8.0, "1920x1080", 10.0),
        Objective::EyeRelief,
        [1.0, 1000.0],
    ));
    let expected = d_e_pitch(10.0 * MM, 532.0 * NM, 8.0 * UM) / MM;
    assert_rel(s.best.value, expected, "min eye relief, mm");
    assert_rel(
        s.best.report.first.focal_length_mm.unwrap(),
        expected,
        "its focal length, mm",
    );
    assert!(active(&s).contains(&"eye_box"), "{:?}", active(&s));
    assert!(!active(&s).contains(&"f_number"), "{:?}", active(&s));
}

/// With three wavelengths the eye box must hold for each: the shortest (narrowest cone) binds.
#[test]
fn min_eye_relief_binds_at_the_shortest_wavelength() {
    let mut b = base(3.74, "3840x2160", 10.0);
    b.wavelength_nm = Some(vec![642.0, 515.0, 442.0]);
    let s = solved(&problem(b, Objective::EyeRelief, [1.0, 1000.0]));
    let expected = d_e_pitch(10.0 * MM, 442.0 * NM, 3.74 * UM) / MM;
    assert_rel(s.best.value, expected, "min eye relief, mm (442 nm binds)");
    let eye_box = s
        .best
        .constraints
        .iter()
        .find(|c| c.key == "eye_box")
        .unwrap();
    assert!(eye_box.active);
    assert_eq!(eye_box.note.as_deref(), Some("smallest at 442 nm"));
}

/// (2) Largest FoV for a fixed SLM and eye box under f/# ≥ 1, pitch-bound SLM (1920×1080 at
/// 8 um, 15.36 mm wide, far below d_e^pitch): d_F = max(d_e^pitch, f/#·w_s) = d_e^pitch.
#[test]
fn max_fov_pitch_bound_slm() {
    let s = solved(&problem(
        base(8.0, "1920x1080", 10.0),
        Objective::Fov,
        [1.0, 1000.0],
    ));
    let w = 1920.0 * 8.0 * UM;
    let d_f = d_e_pitch(10.0 * MM, 532.0 * NM, 8.0 * UM).max(1.0 * w);
    assert_rel(
        s.best.report.first.focal_length_mm.unwrap(),
        d_f / MM,
        "focal length, mm (pitch-bound)",
    );
    assert_rel(s.best.value, fov_deg(w, d_f), "max FoV, deg (pitch-bound)");
    assert_eq!(s.best.report.first.regime, Some(Regime::Pitch));
    assert!(active(&s).contains(&"eye_box"));
}

/// (2) The same for a lens-bound SLM: three GAEA panels side by side (12282 px of 3.74 um,
/// 45.9 mm) with a 5 mm eye box (sec. 7.7): f/#·w_s exceeds d_e^pitch (35 mm), the f-number
/// binds and FoV = 2·atan(1/2) = 53.13°.
#[test]
fn max_fov_lens_bound_slm() {
    let mut b = base(3.74, "4094x2464", 5.0);
    b.tiles = Some("3x1".into());
    let s = solved(&problem(b, Objective::Fov, [1.0, 1000.0]));
    let w = 3.0 * 4094.0 * 3.74 * UM;
    let d_f = d_e_pitch(5.0 * MM, 532.0 * NM, 3.74 * UM).max(1.0 * w);
    assert!(
        w > w_bar(5.0 * MM, 1.0, 532.0 * NM, 3.74 * UM),
        "lens-bound"
    );
    assert_rel(
        s.best.report.first.focal_length_mm.unwrap(),
        d_f / MM,
        "focal length, mm (lens-bound)",
    );
    assert_rel(s.best.value, fov_deg(w, d_f), "max FoV, deg (lens-bound)");
    assert_eq!(s.best.report.first.regime, Some(Regime::Lens));
    assert!(active(&s).contains(&"f_number"), "{:?}", active(&s));
    assert!(!active(&s).contains(&"eye_box"), "{:?}", active(&s));
}

/// (3) Eq. 31: the widest SLM (8 um, 532 nm, 10 mm eye box) that stays pitch-bound is w̄_s,
/// for f/# 1 and for f/# limits where the printed and the re-derived forms of eq. 31 differ.
/// The continuous optimum agrees with w̄_s; the design written has whole pixels, at most one
/// pitch narrower, and the model calls it pitch-bound.
#[test]
fn widest_pitch_bound_slm_is_eq31() {
    for f_number in [1.0, 1.5, 2.0] {
        let mut b = base(8.0, "1920x1080", 10.0);
        b.f_number_min = Some(f_number);
        let spec = ProblemSpec {
            width_mm_range: Some(vec![1.0, 400.0]),
            pitch_bound: true,
            ..problem(b, Objective::Width, [1.0, 2000.0])
        };
        let s = solved(&spec);
        let expected = w_bar(10.0 * MM, f_number, 532.0 * NM, 8.0 * UM);
        let c = s.continuous.expect("a continuous optimum");
        assert_rel(c.width_m, expected, &format!("w̄_s at f/# {f_number}, m"));
        let w = s.best.value * MM;
        assert!(
            w <= expected && w > expected - 8.0 * UM,
            "{w} vs {expected}"
        );
        for m in &s.best.report.per_wavelength {
            assert_eq!(m.regime, Some(Regime::Pitch));
            assert_eq!(m.eye_relief_min_mm, m.eye_relief_pitch_mm.unwrap());
        }
        assert!(active(&s).contains(&"pitch_bound"), "{:?}", active(&s));
    }
}

/// Near λ/2 the viewing zone binds: its near side exists only for
/// d_F ≥ w_s / (2·tan(asin(1 − λ/2Δp))), and the largest FoV is there, 2·asin(1 − λ/2Δp).
/// The model confirms both sides of the zone exist and contain the eye.
#[test]
fn max_fov_where_the_viewing_zone_binds() {
    let s = solved(&problem(
        base(0.3, "3840x2160", 10.0),
        Objective::Fov,
        [0.1, 1000.0],
    ));
    let (l, p) = (532.0 * NM, 0.3 * UM);
    let w = 3840.0 * p;
    let limit = (1.0 - l / (2.0 * p)).asin().tan();
    let d_zone = w / (2.0 * limit);
    assert!(d_zone > d_e_pitch(10.0 * MM, l, p) && d_zone > w);
    assert_rel(
        s.best.report.first.focal_length_mm.unwrap(),
        d_zone / MM,
        "focal length where the near side appears, mm",
    );
    assert_rel(
        s.best.value,
        (2.0 * (1.0 - l / (2.0 * p)).asin()).to_degrees(),
        "max FoV, deg (zone-bound)",
    );
    assert!(
        active(&s).contains(&"viewing_zone_near"),
        "{:?}",
        active(&s)
    );
    let m = &s.best.report.first;
    assert_ne!(m.viewing_zone_near_status, Some(ZoneStatus::Undefined));
    assert_ne!(m.viewing_zone_far_status, Some(ZoneStatus::Undefined));
    let near = m.viewing_zone_near_mm.unwrap();
    assert!(near <= m.focal_length_mm.unwrap());
}

/// Nelder–Mead over pitch and width: the minimum eye relief is at the finest pitch and the
/// narrowest width, d_F = max(d_e^pitch(4 um), f/#·w_min); the largest FoV at the finest pitch
/// and the widest width. Both corners in closed form.
#[test]
fn pitch_and_width_search_finds_the_corners() {
    let spec = |objective| ProblemSpec {
        pitch_um_range: Some(vec![4.0, 8.0]),
        width_mm_range: Some(vec![5.0, 20.0]),
        ..problem(base(8.0, "1920x1080", 10.0), objective, [1.0, 1000.0])
    };
    let d_min = d_e_pitch(10.0 * MM, 532.0 * NM, 4.0 * UM);
    let s = solved(&spec(Objective::EyeRelief));
    assert_rel(s.best.value, d_min.max(5.0 * MM) / MM, "min eye relief, mm");
    assert_rel(s.best.design.pitch_m, 4.0 * UM, "its pitch, m");
    let s = solved(&spec(Objective::Fov));
    assert_rel(
        s.continuous.unwrap().value,
        fov_deg(20.0 * MM, d_min.max(20.0 * MM)),
        "max FoV, deg (continuous)",
    );
    assert_rel(
        s.best.value,
        fov_deg(20.0 * MM, d_min),
        "max FoV, deg (5000 px)",
    );
    assert_eq!(s.best.design.panel.x, 5000);
}

/// A catalogue: the best SLM for FoV is the one whose 2·atan(w_s / 2·max(d_e^pitch, f/#·w_s))
/// is largest.
#[test]
fn catalogue_choice_matches_the_formula() {
    let catalogue = [
        ("PLUTO-2", 8.0, 1920u32),
        ("GAEA-2", 3.74, 4094),
        ("fine", 1.0, 4000),
        ("wide", 6.4, 4160),
    ];
    let spec = ProblemSpec {
        catalogue: catalogue
            .iter()
            .map(|&(name, pitch_um, x)| Slm {
                name: name.into(),
                pitch_um,
                resolution: format!("{x}x2000"),
                ..Slm::default()
            })
            .collect(),
        ..problem(base(8.0, "1920x1080", 10.0), Objective::Fov, [1.0, 1000.0])
    };
    let s = solved(&spec);
    let (name, fov) = catalogue
        .iter()
        .map(|&(name, pitch_um, x)| {
            let w = x as f64 * pitch_um * UM;
            let d_f = d_e_pitch(10.0 * MM, 532.0 * NM, pitch_um * UM).max(w);
            (name, fov_deg(w, d_f))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert_eq!(s.best.slm_name.as_deref(), Some(name));
    assert_rel(s.best.value, fov, "max FoV over the catalogue, deg");
}

// ---------------------------------------------------------------------------------------------
// The slow twin: brute force where there is no closed form
// ---------------------------------------------------------------------------------------------

/// Pairs per frame and the error-free fraction depend on the hogel grid and d_F through
/// ceilings (eq. 30) and eq. 16: no closed form. Brute force: every hogel count in the range
/// that divides the SLM, with the y count the optimizer pairs it with, times 400 focal lengths
/// log-spaced over the feasible interval. The optimizer must do at least as well.
#[test]
fn hogel_objectives_match_brute_force() {
    for objective in [Objective::Pairs, Objective::ErrorFree] {
        let spec = ProblemSpec {
            hogels_range: Some(vec![8, 40]),
            ..problem(base(8.0, "1920x1080", 10.0), objective, [1.0, 400.0])
        };
        let s = solved(&spec);
        let (lo, hi) = (d_e_pitch(10.0 * MM, 532.0 * NM, 8.0 * UM) / MM, 400.0);
        let mut best = match objective {
            Objective::Pairs => f64::INFINITY,
            _ => f64::NEG_INFINITY,
        };
        for hx in (8..=40).filter(|h| 1920 % h == 0) {
            let hogel_px = 1920 / hx;
            let hy = [
                1u32, 2, 3, 4, 5, 6, 8, 9, 10, 12, 15, 18, 20, 24, 27, 30, 36, 40, 45,
            ]
            .into_iter()
            .filter(|d| 1080 % d == 0)
            .min_by(|a, b| {
                let o = |d: u32| ((1080 / d) as f64 / hogel_px as f64).ln().abs();
                o(*a).total_cmp(&o(*b))
            })
            .unwrap();
            for i in 0..400 {
                let d_f = lo * (hi / lo).powf(i as f64 / 399.0);
                let mut b = base(8.0, "1920x1080", 10.0);
                b.focal_length_mm = Some(d_f);
                b.hogels = Some(format!("{hx}x{hy}"));
                let r = evaluate(&Design::from_spec(&b).unwrap());
                if !r.unmet.is_empty() {
                    continue;
                }
                let v = objective.value(&r).unwrap();
                best = match objective {
                    Objective::Pairs => best.min(v),
                    _ => best.max(v),
                };
            }
        }
        println!(
            "{objective}: optimizer {}, brute force {best}",
            s.best.value
        );
        match objective {
            Objective::Pairs => assert!(s.best.value <= best, "{} > {best}", s.best.value),
            _ => assert!(
                s.best.value >= best * (1.0 - 1e-12),
                "{} < {best}",
                s.best.value
            ),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Infeasible problems
// ---------------------------------------------------------------------------------------------

/// A 50 mm eye box from an 8 um SLM needs d_F ≥ 751 mm; with d_F ≤ 20 mm no design exists, and
/// the answer says so and names the eye box, for a fixed pitch and for every pitch down to 1 um.
#[test]
fn infeasible_eye_box_is_named() {
    let spec = problem(base(8.0, "1920x1080", 50.0), Objective::Fov, [1.0, 20.0]);
    let err = solve(&Problem::from_spec(&spec).unwrap()).unwrap_err();
    let message = err.to_string();
    assert!(
        message.starts_with("no design satisfies eye box >= 50 mm"),
        "{message}"
    );
    assert!(message.contains("751.5 mm"), "{message}");
    assert_eq!(err.constraints(), vec!["eye_box"]);

    let spec = ProblemSpec {
        pitch_um_range: Some(vec![1.0, 8.0]),
        ..spec
    };
    let err = solve(&Problem::from_spec(&spec).unwrap()).unwrap_err();
    let message = err.to_string();
    assert!(
        message.starts_with("no design satisfies eye box >= 50 mm"),
        "{message}"
    );
    assert!(message.contains("pitch 1 um"), "{message}");
    assert_eq!(err.constraints(), vec!["eye_box"]);
}

/// An SLM wider than the longest focal length allows under f/# ≥ 1 is refused by name.
#[test]
fn infeasible_f_number_is_named() {
    let spec = problem(base(8.0, "3840x2160", 1.0), Objective::Fov, [1.0, 20.0]);
    let err = solve(&Problem::from_spec(&spec).unwrap()).unwrap_err();
    assert_eq!(err.constraints(), vec!["f_number"], "{err}");
    assert!(err.to_string().contains("f/# >= 1"), "{err}");
}

// ---------------------------------------------------------------------------------------------
// The design file and the Pareto front, through the library
// ---------------------------------------------------------------------------------------------

/// The written design, read back and evaluated, gives the same objective value, bit for bit.
#[test]
fn design_file_round_trips_in_the_library() {
    let mut b = base(3.74, "4094x2464", 5.0);
    b.wavelength_nm = Some(vec![642.0, 515.0, 442.0]);
    for objective in Objective::ALL {
        let spec = ProblemSpec {
            hogels_range: Some(vec![10, 60]),
            ..problem(b.clone(), objective, [1.0, 500.0])
        };
        let s = solved(&spec);
        let r = reevaluate(&s);
        assert_eq!(objective.value(&r), Some(s.best.value), "{objective}");
        assert!(r.unmet.is_empty(), "{objective}: {:?}", r.unmet);
    }
}

/// The front between FoV and pairs: no point dominates another, both single-objective optima
/// are its ends, and the CSV has the header with units.
#[test]
fn pareto_front_is_non_dominated() {
    let spec = ProblemSpec {
        pitch_um_range: Some(vec![3.0, 8.0]),
        ..problem(base(8.0, "1920x1080", 10.0), Objective::Fov, [1.0, 1000.0])
    };
    let problem = Problem::from_spec(&spec).unwrap();
    let front = pareto_front(&problem, [Objective::Fov, Objective::Pairs], 9).unwrap();
    assert!(front.points.len() >= 2, "{}", front.points.len());
    for a in &front.points {
        for b in &front.points {
            let dominates = a.values[0] >= b.values[0]
                && a.values[1] <= b.values[1]
                && (a.values[0] > b.values[0] || a.values[1] < b.values[1]);
            assert!(!dominates, "{:?} dominates {:?}", a.values, b.values);
        }
    }
    let fov = solve(&problem).unwrap().best.value;
    let pairs = solve(&problem.with_objective(Objective::Pairs).unwrap())
        .unwrap()
        .best
        .value;
    assert_eq!(front.points.first().unwrap().values[0], fov);
    assert_eq!(front.points.last().unwrap().values[1], pairs);
    let csv = front.csv();
    assert!(
        csv.starts_with(
            "fov_deg,pairs_per_frame,slm,pitch_um,resolution,tiles,width_mm,focal_length_mm,hogels\n"
        ),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), front.points.len() + 1);
}

/// Bad problems are input errors that name the field.
#[test]
fn bad_problems_name_the_field() {
    let plane = DesignSpec {
        illumination: Some("plane".into()),
        ..base(8.0, "1920x1080", 10.0)
    };
    let cases = [
        (
            ProblemSpec {
                hogels_range: Some(vec![8, 40]),
                ..ProblemSpec::new(plane.clone(), Objective::Fov)
            },
            "objective",
        ),
        (
            problem(plane.clone(), Objective::Pairs, [1.0, 100.0]),
            "focal_length_mm_range",
        ),
        (
            ProblemSpec::new(base(8.0, "1920x1080", 10.0), Objective::Fov),
            "optimize",
        ),
        (
            problem(base(8.0, "1920x1080", 10.0), Objective::Fov, [100.0, 10.0]),
            "focal_length_mm_range",
        ),
        (
            ProblemSpec {
                pitch_um_range: Some(vec![0.2, 8.0]),
                ..ProblemSpec::new(base(8.0, "1920x1080", 10.0), Objective::Fov)
            },
            "pitch_um_range",
        ),
        (
            ProblemSpec {
                pitch_bound: true,
                hogels_range: Some(vec![8, 40]),
                ..ProblemSpec::new(plane, Objective::Pairs)
            },
            "pitch_bound",
        ),
    ];
    for (spec, field) in cases {
        let err = Problem::from_spec(&spec).unwrap_err();
        assert_eq!(err.field, field, "{err}");
    }
}

// ---------------------------------------------------------------------------------------------
// Through the binary
// ---------------------------------------------------------------------------------------------

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn holodesign(args: &[&str]) -> Run {
    let out = crate::util::holodesign()
        .args(args)
        .output()
        .expect("the binary runs");
    let run = Run {
        code: out.status.code().expect("exited"),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    };
    assert!(
        !run.stderr.contains("panicked"),
        "holodesign {}: panicked\n{}",
        args.join(" "),
        run.stderr
    );
    run
}

const BASE: [&str; 10] = [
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
];

/// `holodesign optimize` on [`BASE`], with `extra` flags added or replacing BASE's.
fn optimize(extra: &[&str]) -> Run {
    let mut args = vec!["optimize"];
    for pair in BASE.chunks(2) {
        if !extra.contains(&pair[0]) {
            args.extend_from_slice(pair);
        }
    }
    args.extend_from_slice(extra);
    holodesign(&args)
}

/// The value printed as "Best KEY = VALUE".
fn printed_best(run: &Run, key: &str) -> f64 {
    let prefix = format!("  Best {key} = ");
    let line = run
        .stdout
        .lines()
        .find(|l| l.starts_with(&prefix))
        .unwrap_or_else(|| panic!("no best line in:\n{}", run.stdout));
    line[prefix.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

fn model_json(path: &Path) -> Value {
    let run = holodesign(&["model", "--design", path.to_str().unwrap(), "--json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    serde_json::from_str(&run.stdout).unwrap()
}

/// `optimize -o best.toml` writes a design that `model --design best.toml` accepts and
/// reproduces: the same objective value, no unmet requirement, no temporary file left behind.
#[test]
fn written_design_round_trips_through_model() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("best.toml");
    let run = optimize(&[
        "--objective",
        "fov",
        "--focal-length-mm-range",
        "1,1000",
        "--width-mm-range",
        "5,300",
        "--pitch-bound",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}\n{}", run.stdout, run.stderr);
    let best = printed_best(&run, "fov_deg");
    let json = model_json(&path);
    assert_eq!(json["fov_deg"].as_f64().unwrap(), best);
    assert_eq!(json["unmet"].as_array().unwrap().len(), 0);
    assert_eq!(json["regime"], "pitch");
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, vec!["best.toml".to_string()]);

    let run = optimize(&[
        "--objective",
        "eye-relief",
        "--focal-length-mm-range",
        "1,1000",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let json = model_json(&path);
    assert_eq!(
        json["eye_relief_mm"].as_f64().unwrap(),
        printed_best(&run, "eye_relief_mm")
    );
    assert!(
        run.stdout.contains("active  eye box >= 10 mm"),
        "{}",
        run.stdout
    );
}

/// A catalogue file and `--slm` flags together; the chosen SLM's name is printed.
#[test]
fn catalogue_from_file_and_flags() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("slms.toml");
    std::fs::write(
        &file,
        "[[slm]]\nname = \"GAEA-2\"\npitch_um = 3.74\nresolution = \"4094x2464\"\n\n\
         [[slm]]\nname = \"PLUTO-2\"\npitch_um = 8.0\nresolution = \"1920x1080\"\n",
    )
    .unwrap();
    let run = optimize(&[
        "--objective",
        "fov",
        "--focal-length-mm-range",
        "1,1000",
        "--slm-file",
        file.to_str().unwrap(),
        "--slm",
        "tiny,6.4,640x480",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("SLM: 3 from the catalogue"),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains("GAEA-2: 3.74 um"), "{}", run.stdout);
}

/// No design: exit 1 and a message naming the constraint.
#[test]
fn infeasible_exits_1_naming_the_constraint() {
    let run = optimize(&[
        "--objective",
        "fov",
        "--eye-box-mm",
        "50",
        "--pitch-um-range",
        "2,8",
        "--focal-length-mm-range",
        "1,20",
    ]);
    assert_eq!(run.code, 1, "{}\n{}", run.stdout, run.stderr);
    assert!(
        run.stderr.contains("no design satisfies eye box >= 50 mm"),
        "{}",
        run.stderr
    );
}

/// Bad input: exit 2 with the field or flag named.
#[test]
fn bad_input_exits_2() {
    let cases: [(&[&str], &str); 6] = [
        (
            &[
                "--objective",
                "fov",
                "--illumination",
                "plane",
                "--hogels-range",
                "8,40",
            ],
            "illumination = spherical",
        ),
        (
            &["--objective", "fov", "--focal-length-mm-range", "1"],
            "focal_length_mm_range: needs two values",
        ),
        (
            &[
                "--objective",
                "fov",
                "--slm",
                "nameonly",
                "--focal-length-mm-range",
                "1,9",
            ],
            "slm:",
        ),
        (&["--objective", "fov"], "nothing to optimize"),
        (&["--objective", "speed"], "speed"),
        (
            &[
                "--objective",
                "fov",
                "--focal-length-mm-range",
                "1,9",
                "--pareto",
                "fov,pairs",
            ],
            "--pareto-csv",
        ),
    ];
    for (extra, needle) in cases {
        let run = optimize(extra);
        assert_eq!(run.code, 2, "{extra:?}: {}\n{}", run.stdout, run.stderr);
        assert!(run.stderr.contains(needle), "{extra:?}: {}", run.stderr);
    }
}

/// `--pareto A,B --pareto-csv FILE` writes the front with a header in units.
#[test]
fn pareto_csv_through_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("front.csv");
    let run = optimize(&[
        "--objective",
        "fov",
        "--focal-length-mm-range",
        "1,1000",
        "--pitch-um-range",
        "3,8",
        "--pareto",
        "fov,pairs",
        "--pareto-csv",
        csv.to_str().unwrap(),
        "--pareto-samples",
        "7",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "fov_deg,pairs_per_frame,slm,pitch_um,resolution,tiles,width_mm,focal_length_mm,hogels"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            vec![f[0].parse().unwrap(), f[1].parse().unwrap()]
        })
        .collect();
    assert!(rows.len() >= 2);
    // Sorted by FoV from its best end; pairs fall along the front.
    for pair in rows.windows(2) {
        assert!(
            pair[0][0] > pair[1][0] && pair[0][1] > pair[1][1],
            "{pair:?}"
        );
    }
    // And its chart beside it, a PNG of the stated size.
    let png = image::open(dir.path().join("front.png")).expect("the front's chart is a PNG");
    assert_eq!((png.width(), png.height()), (800, 600));
}

/// An interior optimum for Nelder–Mead: with pitches near λ/2 a finer pitch widens the eye box
/// (eq. 9) but pushes the viewing zone's near side out (eq. 8). At the widest SLM the largest
/// FoV sits on the kink where the two lower bounds on d_F meet,
/// w_e / (2·tan θ) = w_s / (2·tan(asin(1 − sin θ))), with sin θ = λ/2Δp; solved here by
/// bisection on sin θ.
#[test]
fn pitch_and_width_search_finds_the_kink_between_eye_box_and_zone() {
    let (e, w, l) = (40.0 * MM, 12.0 * MM, 532.0 * NM);
    let spec = ProblemSpec {
        pitch_um_range: Some(vec![0.3, 0.5]),
        width_mm_range: Some(vec![10.0, 12.0]),
        ..problem(base(8.0, "1920x1080", 40.0), Objective::Fov, [1.0, 20.0])
    };
    let s = solved(&spec);
    let gap = |sin: f64| e / (2.0 * sin.asin().tan()) - w / (2.0 * (1.0 - sin).asin().tan());
    let (mut lo, mut hi) = (l / (2.0 * 0.5 * UM), l / (2.0 * 0.3 * UM));
    assert!(gap(lo) > 0.0 && gap(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let sin = 0.5 * (lo + hi);
    let d_f = e / (2.0 * sin.asin().tan());
    assert!(
        d_f < 20.0 * MM && d_f > w,
        "the kink is feasible and not f/#-bound"
    );
    let c = s.continuous.expect("a continuous optimum");
    assert_rel(c.value, fov_deg(w, d_f), "max FoV at the kink, deg");
    assert_rel(c.pitch_m, l / (2.0 * sin), "pitch at the kink, m");
    assert_rel(c.width_m, w, "width at the kink, m");
}
