//! `holodesign study fig11`: Fig. 11: the centre camera against the offset camera over
//! object depth (0.5–3·d_min): clipping below d_min (eq. 10) and the over- and under-sampling
//! of each pixel's cone.

use std::path::Path;

use holodesign::plot::{Curve, Figure, Lines, Marker, Panel};
use holodesign::studies::fig11::{Fig11Config, Fig11Row, fig11};

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(out: &Path) -> anyhow::Result<Figure> {
    let cfg = Fig11Config::default();
    let rows = fig11(&cfg)?;
    super::output::write_csv(&out.join("data.csv"), &rows)?;
    Ok(chart(&rows, &cfg))
}

/// A method's name for the legend.
fn label(method: &str) -> &str {
    match method {
        "light-field" => "offset camera, window + angle test (the paper)",
        "center-camera" => "centre camera + angle test",
        "center-camera/no-angle-test" => "centre camera, no angle test (Zhang et al.)",
        other => other,
    }
}

fn chart(rows: &[Fig11Row], cfg: &Fig11Config) -> Figure {
    let mut names: Vec<&str> = rows.iter().map(|r| r.method.as_str()).collect();
    names.dedup();
    names.sort();
    names.dedup();
    let d_min = rows.first().map_or(0.0, |r| r.d_min_m);
    let curve = |name: &str, value: fn(&Fig11Row) -> f64, dashed: bool, label: String| Curve {
        label,
        points: rows
            .iter()
            .filter(|r| r.method == name)
            .map(|r| (r.depth_m / 1e-3, value(r)))
            .collect(),
        dashed,
    };
    let d_min_line = || {
        vec![Marker {
            label: format!("d_min = {:.1} mm (eq. 10)", d_min / 1e-3),
            x: d_min / 1e-3,
            y: 0.0,
        }]
    };
    let panel = |title: &str, y_label: &str, value: fn(&Fig11Row) -> f64, eq10: bool| {
        let mut curves: Vec<Curve> = names
            .iter()
            .map(|n| curve(n, value, false, label(n).to_string()))
            .collect();
        if eq10 {
            curves.push(curve(
                "center-camera",
                |r| r.clipped_eq10,
                true,
                "centre camera, eq. 10: 1 − (d/d_min)²".into(),
            ));
        }
        Panel::Lines(Lines {
            title: title.into(),
            x_label: "plane depth from the SLM (mm)".into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            curves,
            vlines: d_min_line(),
            markers: vec![],
        })
    };
    let n = cfg.hogels * cfg.hogel_px;
    Figure {
        title: format!(
            "Fig. 11: centre camera (Zhang et al. 2015) vs offset camera, plane wave, 532 nm, {n}×{n} at {} um, {}-px hogels",
            cfg.pitch_m / 1e-6,
            cfg.hogel_px
        ),
        panels: vec![
            panel(
                "surface no pixel receives (clipping; both centre cameras lie on eq. 10)",
                "clipped fraction of the surface",
                |r| r.clipped_fraction,
                true,
            ),
            panel(
                "surface in a pixel's cone that it receives",
                "mean fraction per pixel",
                |r| r.pixel_coverage_mean,
                false,
            ),
            panel(
                "surface a pixel receives from outside its cone",
                "mean, relative to the cone's surface",
                |r| r.oversampled_mean,
                false,
            ),
        ],
        panel_width: 560,
        height: 520,
    }
}
