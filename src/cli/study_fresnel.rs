//! `holodesign study fresnel`: the Fresnel approximation against the exact distance over
//! off-axis angle: where its error crosses the tolerance.

use std::path::Path;

use holodesign::plot::{Curve, Figure, Lines, Marker, Panel};
use holodesign::studies::fresnel::{self, FresnelConfig, FresnelRow};

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(out: &Path) -> anyhow::Result<Figure> {
    let cfg = FresnelConfig::default();
    let rows = fresnel::fresnel(&cfg)?;
    super::output::write_csv(&out.join("data.csv"), &rows)?;
    Ok(chart(&cfg, &rows))
}

fn chart(cfg: &FresnelConfig, rows: &[FresnelRow]) -> Figure {
    let mut depths: Vec<f64> = rows.iter().map(|r| r.depth_m).collect();
    depths.dedup();
    let (mut curves, mut vlines, mut markers) = (Vec::new(), Vec::new(), Vec::new());
    let x_max = rows.iter().map(|r| r.angle_deg).fold(0.0, f64::max);
    for &z in &depths {
        let of: Vec<&FresnelRow> = rows.iter().filter(|r| r.depth_m == z).collect();
        let mm = z * 1e3;
        let series = |f: fn(&FresnelRow) -> f64| -> Vec<(f64, f64)> {
            // A log axis shows positive errors only (the closed form is 0 on the axis).
            of.iter()
                .map(|r| (r.angle_deg, f(r)))
                .filter(|&(_, e)| e > 0.0)
                .collect()
        };
        curves.push(Curve {
            label: format!("Fresnel, z = {mm:.0} mm, measured"),
            points: series(|r| r.fresnel_error),
            dashed: false,
        });
        curves.push(Curve {
            label: format!("Fresnel, z = {mm:.0} mm, closed form 2|sin(kz·tan⁴θ/16)|"),
            points: series(|r| r.closed_form_error),
            dashed: true,
        });
        curves.push(Curve {
            label: format!("exact (paper), z = {mm:.0} mm"),
            points: series(|r| r.exact_error),
            dashed: false,
        });
        vlines.push(Marker {
            label: format!(
                "closed form θ* {mm:.0} mm: {:.2}°",
                of[0].closed_form_crossing_deg
            ),
            x: of[0].closed_form_crossing_deg,
            y: 0.0,
        });
        if let Some(a) = of[0].fresnel_crossing_deg {
            markers.push(Marker {
                label: format!("measured {mm:.0} mm: {a:.2}°"),
                x: a,
                y: cfg.tolerance,
            });
        }
    }
    curves.push(Curve {
        label: format!(
            "tolerance {:.4} (30 dB field signal-to-error)",
            cfg.tolerance
        ),
        points: vec![(0.0, cfg.tolerance), (x_max, cfg.tolerance)],
        dashed: true,
    });
    let cone = rows.first().map_or(0.0, |r| r.cone_half_angle_deg);
    Figure {
        title: format!(
            "Fresnel vs exact distance: one point, {0}×{0} tile of {1} um pixels (cone ±{cone:.1}°), 532 nm",
            cfg.tile_px,
            cfg.pitch_m / 1e-6
        ),
        panels: vec![Panel::Lines(Lines {
            title:
                "relative RMS field error of the tile against eq. 1 (markers: measured crossing)"
                    .into(),
            x_label: "off-axis angle θ of the point (deg)".into(),
            y_label: "relative RMS field error".into(),
            log_x: false,
            log_y: true,
            curves,
            vlines,
            markers,
        })],
        panel_width: 1100,
        height: 700,
    }
}
