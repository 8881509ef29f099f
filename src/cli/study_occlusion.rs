//! `holodesign study occlusion`: hogel size against occlusion error on the occluders scene,
//! measured geometrically per pixel, against eq. 16's ambiguous fraction of the window.

use std::path::Path;

use holodesign::plot::{Curve, Figure, Lines, Panel};
use holodesign::studies::occlusion::{OcclusionConfig, OcclusionRow, occlusion};

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(out: &Path) -> anyhow::Result<Figure> {
    let cfg = OcclusionConfig::default();
    let rows = occlusion(&cfg)?;
    super::output::write_csv(&out.join("data.csv"), &rows)?;
    Ok(chart(&cfg, &rows))
}

fn chart(cfg: &OcclusionConfig, rows: &[OcclusionRow]) -> Figure {
    // Log axes: a zero (the one-pixel hogel's exact zero) is left out of the line.
    let by = |f: fn(&OcclusionRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| {
                let v = f(r);
                (r.hogel_mm, if v > 0.0 { v } else { f64::NAN })
            })
            .collect()
    };
    let n = cfg.slm_px;
    let (near, far) = rows
        .first()
        .map_or((0.0, 0.0), |r| (r.scene_near_mm, r.scene_far_mm));
    let zero = rows
        .iter()
        .filter(|r| r.occlusion_error == 0.0)
        .map(|r| format!("{} px", r.hogel_px))
        .collect::<Vec<_>>()
        .join(", ");
    Figure {
        title: format!(
            "Occlusion error against hogel size, occluders scene at {near:.1} and {far:.0} mm ({n}×{n} px of \
             {:.0} um, 532 nm, plane wave, depth range {:.0}–{:.0} mm, {:.0} px/deg, {} pixels compared)",
            cfg.pitch_m / 1e-6,
            cfg.depth_range_m.0 / 1e-3,
            cfg.depth_range_m.1 / 1e-3,
            cfg.sampling_ppd,
            cfg.pixels
        ),
        panels: vec![Panel::Lines(Lines {
            title: format!(
                "share of each pixel's surface directions where the visible surface differs \
                 (exactly 0 for {zero} hogels, not drawn on the log axis)"
            ),
            x_label: "hogel width w_h (mm)".into(),
            y_label: "fraction".into(),
            log_x: true,
            log_y: true,
            curves: vec![
                Curve {
                    label: "measured occlusion error (holes + leaks)".into(),
                    points: by(|r| r.occlusion_error_of_surface),
                    dashed: false,
                },
                Curve {
                    label: "holes: seen by the pixel, hidden from the hogel camera".into(),
                    points: by(|r| {
                        r.hole_fraction * r.cone_directions as f64
                            / r.surface_directions.max(1) as f64
                    }),
                    dashed: false,
                },
                Curve {
                    label: "leaks: given to the pixel, hidden from it".into(),
                    points: by(|r| {
                        r.leak_fraction * r.cone_directions as f64
                            / r.surface_directions.max(1) as f64
                    }),
                    dashed: false,
                },
                Curve {
                    label: "eq. 16, scene's depths: 1 − w3/w2 (bound on the band's width)".into(),
                    points: by(|r| r.eq16_scene_ambiguous_1d),
                    dashed: true,
                },
                Curve {
                    label: "eq. 16, design's range: 1 − w3/w2".into(),
                    points: by(|r| r.eq16_ambiguous_1d),
                    dashed: true,
                },
                Curve {
                    label: "eq. 16, design's range, 2-D: 1 − (w3/w2)²".into(),
                    points: by(|r| r.eq16_ambiguous_2d),
                    dashed: true,
                },
            ],
            vlines: vec![],
            markers: vec![],
        })],
        panel_width: 1100,
        height: 680,
    }
}
