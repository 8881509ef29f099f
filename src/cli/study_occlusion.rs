//! `holodesign study occlusion`: hogel size against occlusion error on the occluders scene,
//! measured geometrically per pixel, against eq. 16's ambiguous fraction of the window.

use std::path::Path;

use holodesign::plot::{Curve, Figure, Lines, Panel};
use holodesign::studies::occlusion::{OcclusionConfig, OcclusionRow, occlusion};

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(out: &Path) -> anyhow::Result<Figure> {
    let cfg = OcclusionConfig::default();
    let rows = occlusion(&cfg)?;
    super::study::write_csv(out, &rows)?;
    Ok(chart(&cfg, &rows))
}

fn chart(cfg: &OcclusionConfig, rows: &[OcclusionRow]) -> Figure {
    let by = |f: fn(&OcclusionRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.hogel_mm, f(r))).collect()
    };
    let n = cfg.slm_px;
    Figure {
        title: format!(
            "Occlusion error against hogel size on the occluders scene ({n}×{n} px of {:.0} um, 532 nm, \
             plane wave, depth range {:.0}–{:.0} mm, {:.0} px/deg, {} pixels compared)",
            cfg.pitch_m / 1e-6,
            cfg.depth_range_m.0 / 1e-3,
            cfg.depth_range_m.1 / 1e-3,
            cfg.sampling_ppd,
            cfg.pixels
        ),
        panels: vec![Panel::Lines(Lines {
            title: "share of each pixel's cone where the visible surface differs".into(),
            x_label: "hogel width w_h (mm)".into(),
            y_label: "fraction of the pixel's cone directions".into(),
            log_x: true,
            log_y: false,
            curves: vec![
                Curve {
                    label: "measured occlusion error (holes + leaks)".into(),
                    points: by(|r| r.occlusion_error),
                    dashed: false,
                },
                Curve {
                    label: "  holes: surface hidden from the hogel camera".into(),
                    points: by(|r| r.hole_fraction),
                    dashed: false,
                },
                Curve {
                    label: "  leaks: surface the pixel cannot see".into(),
                    points: by(|r| r.leak_fraction),
                    dashed: false,
                },
                Curve {
                    label: "eq. 16, 2-D: 1 − (w3/w2)²".into(),
                    points: by(|r| r.eq16_ambiguous_2d),
                    dashed: true,
                },
                Curve {
                    label: "eq. 16, 1-D: 1 − w3/w2".into(),
                    points: by(|r| r.eq16_ambiguous_1d),
                    dashed: true,
                },
                Curve {
                    label: "outside the sliding window (not occlusion)".into(),
                    points: by(|r| r.window_miss_fraction),
                    dashed: true,
                },
            ],
            vlines: vec![],
            markers: vec![],
        })],
        panel_width: 1000,
        height: 640,
    }
}
