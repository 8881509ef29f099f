//! `holodesign study fig17`: Fig. 17: sampling outside the diffraction cone (no window, no
//! angle test) against the sliding window and angle test: the aliased copies' energy over the
//! hogel width, and their spacing against sec. 7.4's Δs = z0·λ/Δp.

use std::path::Path;

use holodesign::plot::{Curve, Figure, Lines, Marker, Panel};
use holodesign::studies::fig17::{Fig17Config, Fig17Row, fig17};

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(out: &Path) -> anyhow::Result<Figure> {
    let cfg = Fig17Config::default();
    let rows = fig17(&cfg)?;
    super::output::write_csv(&out.join("data.csv"), &rows)?;
    Ok(chart(&rows, &cfg))
}

fn chart(rows: &[Fig17Row], cfg: &Fig17Config) -> Figure {
    let short = |m: &str| {
        if m == "light-field" {
            "window + angle test"
        } else {
            "no window, no angle test"
        }
    };
    let mut energy = Vec::new();
    for &z0 in &cfg.depths_m {
        for method in ["no-window/no-angle-test", "light-field"] {
            energy.push(Curve {
                label: format!("{}, z0 = {:.0} mm", short(method), z0 / 1e-3),
                points: rows
                    .iter()
                    .filter(|r| r.method == method && r.depth_m == z0)
                    .map(|r| (r.hogel_um, r.copy_energy_fraction))
                    .collect(),
                dashed: method == "light-field",
            });
        }
    }
    // The same energies against how much of the sum lies outside the cone: the hogel grid's
    // alignment with the cone makes the reach in pixels uneven, this measures it.
    let mut reach = Vec::new();
    for &z0 in &cfg.depths_m {
        let mut points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.method == "no-window/no-angle-test" && r.depth_m == z0)
            .map(|r| (r.outside_cone_fraction, r.copy_energy_fraction))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        reach.push(Curve {
            label: format!("no window, no angle test, z0 = {:.0} mm", z0 / 1e-3),
            points,
            dashed: false,
        });
    }
    // The paper's kernel sums nothing outside the cone: all its rows sit at x = 0.
    let worst = rows
        .iter()
        .filter(|r| r.method == "light-field")
        .map(|r| r.copy_energy_fraction)
        .fold(0.0, f64::max);
    let clean = vec![Marker {
        label: format!("window + angle test, every row: ≤ {worst:.3}"),
        x: 0.0,
        y: worst,
    }];
    // Spacing over depth at the largest hogel, where the copies are strongest.
    let largest = cfg.hogel_px.iter().copied().max().unwrap_or(0);
    let at_largest: Vec<&Fig17Row> = rows
        .iter()
        .filter(|r| r.method == "no-window/no-angle-test" && r.hogel_px == largest)
        .collect();
    let spacing = vec![
        Curve {
            label: format!("measured, no window/no angle test, {largest}-px hogels"),
            points: at_largest
                .iter()
                .filter_map(|r| r.measured_spacing_m.map(|s| (r.depth_m / 1e-3, s / 1e-3)))
                .collect(),
            dashed: false,
        },
        Curve {
            label: "sec. 7.4: Δs = z0·λ/Δp".into(),
            points: at_largest
                .iter()
                .map(|r| (r.depth_m / 1e-3, r.spacing_formula_m / 1e-3))
                .collect(),
            dashed: true,
        },
    ];
    Figure {
        title: format!(
            "Fig. 17: sampling outside the diffraction cone, {}×{} at {} um, plane wave, 532 nm, point at x = {} mm",
            cfg.pixels_x,
            cfg.pixels_y,
            cfg.pitch_m / 1e-6,
            cfg.point_x_m / 1e-3
        ),
        panels: vec![
            Panel::Lines(Lines {
                title: "energy in aliased copies (outside ±Δs/2 of the point)".into(),
                x_label: "hogel width = light field's reach beyond the cone (um)".into(),
                y_label: "fraction of the image's energy".into(),
                log_x: true,
                log_y: false,
                curves: energy,
                vlines: vec![],
                markers: vec![],
            }),
            Panel::Lines(Lines {
                title: "copy energy against the sum's reach outside the cone".into(),
                x_label: "fraction of the pixels summing the point that lie outside its cone"
                    .into(),
                y_label: "fraction of the image's energy".into(),
                log_x: false,
                log_y: false,
                curves: reach,
                vlines: vec![],
                markers: clean,
            }),
            Panel::Lines(Lines {
                title: "spacing of the copies along the point's row".into(),
                x_label: "point depth z0 (mm)".into(),
                y_label: "spacing (mm)".into(),
                log_x: false,
                log_y: false,
                curves: spacing,
                vlines: vec![],
                markers: at_largest
                    .iter()
                    .map(|r| Marker {
                        label: format!("{} copies", r.copies_on_row),
                        x: r.depth_m / 1e-3,
                        y: r.measured_spacing_m.unwrap_or(r.spacing_formula_m) / 1e-3,
                    })
                    .collect(),
            }),
        ],
        panel_width: 620,
        height: 560,
    }
}
