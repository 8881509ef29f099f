//! `holodesign study fig15`: Fig. 15: elemental-image resolution (6, 18, 30, 45 px/deg): the
//! sampling grid the eye sees on a uniform zero-phase plane.

use std::path::Path;

use holodesign::plot::{Curve, Figure, Lines, Marker, Panel};
use holodesign::studies::fig15::{
    ACUITY_PERIOD_RAD, Fig15Config, Fig15Row, VISIBLE_MODULATION, fig15,
};

/// The paper's threshold (sec. 7.6, Fig. 15), px/deg.
const PAPER_THRESHOLD_PPD: f64 = 30.0;

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(out: &Path) -> anyhow::Result<Figure> {
    let cfg = Fig15Config::default();
    let rows = fig15(&cfg)?;
    super::output::write_csv(&out.join("data.csv"), &rows)?;
    Ok(chart(&cfg, &rows))
}

fn chart(cfg: &Fig15Config, rows: &[Fig15Row]) -> Figure {
    let by = |f: fn(&Fig15Row) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.sampling_ppd, f(r))).collect()
    };
    let by_option = |f: fn(&Fig15Row) -> Option<f64>| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r.sampling_ppd, f(r).unwrap_or(f64::NAN)))
            .collect()
    };
    let threshold = || Marker {
        label: format!("paper's threshold {PAPER_THRESHOLD_PPD:.0} px/deg"),
        x: PAPER_THRESHOLD_PPD,
        y: 0.0,
    };
    let (lo, hi) = rows.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
        (lo.min(r.sampling_ppd), hi.max(r.sampling_ppd))
    });
    let acuity = ACUITY_PERIOD_RAD.to_degrees() * 60.0;
    let n = cfg.hogel_px * cfg.hogels_across;
    let (z_mm, d_cz, d_e) = rows.first().map_or((0.0, 0.0, 0.0), |r| {
        (r.plane_depth_mm, r.camera_distance_mm, r.eye_relief_mm)
    });
    Figure {
        title: format!(
            "Fig. 15: the elemental images' sampling grid on a uniform zero-phase plane at {z_mm:.0} mm \
             ({n}×{n} px of {:.0} um in {1}×{1} hogels of {2} px, 532 nm, plane wave, d_cz {d_cz:.1} mm, \
             eye at {d_e:.0} mm, {3:.0} mm pupil)",
            cfg.pitch_m / 1e-6,
            cfg.hogels_across,
            cfg.hogel_px,
            cfg.pupil_diameter_m / 1e-3
        ),
        panels: vec![
            Panel::Lines(Lines {
                title: "the grid in the reconstruction (central half of the SLM's area)".into(),
                x_label: "angular sampling (px/deg)".into(),
                y_label: "contrast std/mean; modulation 2|F|/F(0)".into(),
                log_x: false,
                log_y: false,
                curves: vec![
                    Curve {
                        label: "contrast std/mean".into(),
                        points: by(|r| r.contrast),
                        dashed: false,
                    },
                    Curve {
                        label: "largest modulation at the predicted grid frequencies".into(),
                        points: by(|r| r.grid_modulation),
                        dashed: false,
                    },
                    Curve {
                        label: format!("visible: modulation {:.0} %", VISIBLE_MODULATION * 100.0),
                        points: vec![(lo, VISIBLE_MODULATION), (hi, VISIBLE_MODULATION)],
                        dashed: true,
                    },
                ],
                vlines: vec![threshold()],
                markers: rows
                    .iter()
                    .map(|r| Marker {
                        label: format!(
                            "s = {:.0} um{}",
                            r.predicted_period_um,
                            if r.within_slm_band { "" } else { " < 2Δp" }
                        ),
                        x: r.sampling_ppd,
                        y: r.contrast,
                    })
                    .collect(),
            }),
            Panel::Lines(Lines {
                title: "coarsest visible period of the grid (modulation ≥ 3 %)".into(),
                x_label: "angular sampling (px/deg)".into(),
                y_label: "period (arcmin)".into(),
                log_x: false,
                log_y: true,
                curves: vec![
                    Curve {
                        label: "seen from the camera (the coarsest any eye at d_e ≥ d_cz sees)"
                            .into(),
                        points: by_option(|r| r.coarsest_visible_from_camera_arcmin),
                        dashed: false,
                    },
                    Curve {
                        label: "seen from the simulated eye".into(),
                        points: by_option(|r| r.coarsest_visible_from_eye_arcmin),
                        dashed: false,
                    },
                    Curve {
                        label: "the camera's sample Δθ = φ/P_w1 (eqs. 29, 30)".into(),
                        points: by(|r| r.angular_sample_arcmin),
                        dashed: true,
                    },
                    Curve {
                        label: format!("20/20 acuity: {acuity:.0} arcmin period (30 cycles/deg)"),
                        points: vec![(lo, acuity), (hi, acuity)],
                        dashed: true,
                    },
                ],
                vlines: vec![threshold()],
                markers: rows
                    .iter()
                    .filter(|r| !r.within_slm_band)
                    .filter_map(|r| {
                        r.coarsest_visible_from_camera_arcmin.map(|y| Marker {
                            label: "s < 2Δp: the alias 1/Δp − 1/s".into(),
                            x: r.sampling_ppd,
                            y,
                        })
                    })
                    .collect(),
            }),
        ],
        panel_width: 760,
        height: 580,
    }
}
