//! `holodesign study precision`: f32 against f64 over distance: the naive single-precision
//! phase against the ones computed from a small difference.

use std::path::Path;

use holodesign::plot::{Curve, Figure, Lines, Marker, Panel};
use holodesign::studies::precision::{self, Path as F32Path, PrecisionConfig, PrecisionRow};

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(out: &Path) -> anyhow::Result<Figure> {
    let cfg = PrecisionConfig::default();
    let rows = precision::precision(&cfg)?;
    super::output::write_csv(&out.join("data.csv"), &rows)?;
    Ok(chart(&cfg, &rows))
}

/// A distance for a label: mm below 1 m.
fn distance(m: f64) -> String {
    if m < 1.0 {
        format!("{:.1} mm", m * 1e3)
    } else {
        format!("{m:.2} m")
    }
}

fn chart(cfg: &PrecisionConfig, rows: &[PrecisionRow]) -> Figure {
    let (lo, hi) = rows.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
        (lo.min(r.distance_m), hi.max(r.distance_m))
    });
    let crossing = precision::naive_crossing_m(cfg.fail_tolerance);
    let panels = cfg
        .cone_fractions
        .iter()
        .map(|&fraction| {
            let of: Vec<&PrecisionRow> = rows
                .iter()
                .filter(|r| r.cone_fraction == fraction)
                .collect();
            let angle = of.first().map_or(0.0, |r| r.angle_deg);
            let (mut curves, mut markers) = (Vec::new(), Vec::new());
            for path in F32Path::ALL {
                let by: Vec<&&PrecisionRow> = of.iter().filter(|r| r.path == path.name()).collect();
                let first = by.first();
                let crossings = [
                    (first.and_then(|r| r.fail_crossing_m), cfg.fail_tolerance),
                    (
                        first.and_then(|r| r.careful_crossing_m),
                        cfg.careful_tolerance,
                    ),
                ];
                for (x, t) in crossings {
                    // A crossing at the first distance means "above from the start": no marker.
                    if let Some(x) = x.filter(|&x| x > lo) {
                        markers.push(Marker {
                            label: format!("{} > {t:.0e} from {}", path.name(), distance(x)),
                            x,
                            y: t,
                        });
                    }
                }
                curves.push(Curve {
                    label: format!("{}, measured", path.name()),
                    points: by
                        .iter()
                        .map(|r| (r.distance_m, r.max_field_error))
                        .collect(),
                    dashed: false,
                });
                curves.push(Curve {
                    label: format!("{}, closed form 2π·u·T", path.name()),
                    points: by
                        .iter()
                        .map(|r| (r.distance_m, r.closed_form_field_error))
                        .collect(),
                    dashed: true,
                });
            }
            for (name, t) in [
                ("failure", cfg.fail_tolerance),
                ("careful", cfg.careful_tolerance),
            ] {
                curves.push(Curve {
                    label: format!("{name} tolerance {t:.0e}"),
                    points: vec![(lo, t), (hi, t)],
                    dashed: true,
                });
            }
            Panel::Lines(Lines {
                title: if fraction == 0.0 {
                    "point on the axis".into()
                } else {
                    format!("point {angle:.2}° off axis ({fraction} of the cone)")
                },
                x_label: "distance of the point from the tile (m)".into(),
                y_label: "max |E − E64| / rms |E64|".into(),
                log_x: true,
                log_y: true,
                curves,
                vlines: vec![Marker {
                    label: format!("naive closed form r* = {}", distance(crossing)),
                    x: crossing,
                    y: 0.0,
                }],
                markers,
            })
        })
        .collect();
    Figure {
        title: format!(
            "f32 vs f64 phase over distance: one point, {0}×{0} tile of {1} um pixels, 532 nm; u = 2⁻²⁴, T = turns held in f32",
            cfg.tile_px,
            cfg.pitch_m / 1e-6
        ),
        panels,
        panel_width: 760,
        height: 640,
    }
}
