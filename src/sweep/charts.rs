//! A sweep's figures, built from its rows: each panel of a spec's figure becomes a
//! [`crate::plot::Panel`] over the rows that pass the panel's filter.

use std::collections::BTreeMap;

use super::spec::{FigureSpec, PanelSpec, Plan};
use super::table::Row;
use crate::plot::{Curve, Figure, Heatmap, Lines, Marker, Panel};

/// The columns of a table, by name.
struct Columns<'a> {
    names: &'a [String],
}

impl Columns<'_> {
    fn index(&self, name: &str) -> usize {
        self.names
            .iter()
            .position(|c| c == name)
            .expect("panel columns are checked by Plan::new")
    }
}

fn number(row: &Row, col: usize) -> Option<f64> {
    row.cells[col].parse::<f64>().ok().filter(|v| v.is_finite())
}

/// A readable legend entry for a series value.
fn series_label(column: &str, value: &str) -> String {
    match column {
        "slm" => value.to_string(),
        c => match c.rsplit_once('_') {
            Some((name, unit)) if ["nm", "mm", "um", "deg"].contains(&unit) => {
                if name == "wavelength" {
                    format!("{value} nm")
                } else {
                    format!("{} {value} {unit}", name.replace('_', " "))
                }
            }
            _ => format!("{c} {value}"),
        },
    }
}

fn label(given: &Option<String>, column: &str) -> String {
    given.clone().unwrap_or_else(|| column.to_string())
}

fn filtered<'a>(panel: &PanelSpec, cols: &Columns, rows: &'a [Row]) -> Vec<&'a Row> {
    let filters: Vec<(usize, &String)> = panel
        .filter
        .iter()
        .map(|(c, v)| (cols.index(c), v))
        .collect();
    rows.iter()
        .filter(|r| r.cells.last().is_some_and(String::is_empty))
        .filter(|r| filters.iter().all(|(c, v)| &r.cells[*c] == *v))
        .collect()
}

fn distinct(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

fn heatmap(plan: &Plan, panel: &PanelSpec, cols: &Columns, rows: &[&Row]) -> Heatmap {
    let (cx, cy) = (cols.index(&panel.x), cols.index(&panel.y));
    let cz = cols.index(panel.z.as_deref().expect("checked by Plan::new"));
    let x = distinct(rows.iter().filter_map(|r| number(r, cx)));
    let y = distinct(rows.iter().filter_map(|r| number(r, cy)));
    let mut z = vec![vec![None; x.len()]; y.len()];
    for r in rows {
        if let (Some(vx), Some(vy)) = (number(r, cx), number(r, cy)) {
            let ix = x.partition_point(|v| *v < vx);
            let iy = y.partition_point(|v| *v < vy);
            z[iy][ix] = number(r, cz);
        }
    }
    let mut curves = Vec::new();
    if let Some(divider) = &panel.divider {
        let cd = cols.index(divider);
        let mut per_x: BTreeMap<usize, f64> = BTreeMap::new();
        for r in rows {
            if let (Some(vx), Some(vd)) = (number(r, cx), number(r, cd)) {
                per_x.entry(x.partition_point(|v| *v < vx)).or_insert(vd);
            }
        }
        curves.push(Curve {
            label: panel
                .divider_label
                .clone()
                .unwrap_or_else(|| divider.clone()),
            points: per_x.into_iter().map(|(i, v)| (x[i], v)).collect(),
            dashed: true,
        });
    }
    let mut markers = Vec::new();
    if panel.catalogue_markers && panel.x == "pitch_um" && panel.y == "width_mm" {
        for s in &plan.catalogue {
            markers.push(Marker {
                label: s.name.clone(),
                x: s.pitch_um,
                y: s.width_mm(),
            });
        }
    }
    Heatmap {
        title: panel.title.clone(),
        x_label: label(&panel.x_label, &panel.x),
        y_label: label(&panel.y_label, &panel.y),
        z_label: label(&panel.z_label, panel.z.as_deref().unwrap_or_default()),
        x,
        y,
        z,
        log_x: panel.log_x,
        log_y: panel.log_y,
        log_z: panel.log_z,
        contours: panel.contours.clone(),
        curves,
        markers,
    }
}

fn lines(panel: &PanelSpec, cols: &Columns, rows: &[&Row]) -> Lines {
    let (cx, cy) = (cols.index(&panel.x), cols.index(&panel.y));
    let series: Vec<usize> = panel.series.iter().map(|c| cols.index(c)).collect();
    // Curves in the order their first row appears, which follows the sweep's axes.
    let mut order: Vec<Vec<String>> = Vec::new();
    let mut groups: BTreeMap<Vec<String>, Vec<&Row>> = BTreeMap::new();
    for r in rows {
        let key: Vec<String> = series.iter().map(|&c| r.cells[c].clone()).collect();
        if !groups.contains_key(&key) {
            order.push(key.clone());
        }
        groups.entry(key).or_default().push(r);
    }
    let mut curves = Vec::new();
    let mut vlines = Vec::new();
    for key in order {
        let members = &groups[&key];
        let text = panel
            .series
            .iter()
            .zip(&key)
            .map(|(c, v)| series_label(c, v))
            .collect::<Vec<_>>()
            .join(", ");
        let mut points: Vec<(f64, f64)> = members
            .iter()
            .filter_map(|r| number(r, cx).map(|x| (x, number(r, cy).unwrap_or(f64::NAN))))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(vline) = &panel.vline {
            let cv = cols.index(vline);
            if let Some(v) = members.iter().find_map(|r| number(r, cv)) {
                let prefix = panel.vline_label.as_deref().unwrap_or(vline);
                vlines.push(Marker {
                    label: format!("{prefix} {text}"),
                    x: v,
                    y: 0.0,
                });
            }
        }
        curves.push(Curve {
            label: if text.is_empty() {
                panel.y.clone()
            } else {
                text
            },
            points,
            dashed: false,
        });
    }
    if let Some(h) = panel.hline {
        let xs = distinct(rows.iter().filter_map(|r| number(r, cx)));
        if let (Some(a), Some(b)) = (xs.first(), xs.last()) {
            curves.push(Curve {
                label: panel
                    .hline_label
                    .clone()
                    .unwrap_or_else(|| format!("{} = {h}", panel.y)),
                points: vec![(*a, h), (*b, h)],
                dashed: true,
            });
        }
    }
    Lines {
        title: panel.title.clone(),
        x_label: label(&panel.x_label, &panel.x),
        y_label: label(&panel.y_label, &panel.y),
        log_x: panel.log_x,
        log_y: panel.log_y,
        curves,
        vlines,
        markers: Vec::new(),
    }
}

/// The figure a spec describes, over `rows` (rows with an `error` are left out).
pub fn figure(plan: &Plan, spec: &FigureSpec, rows: &[Row]) -> Figure {
    let names = plan.columns();
    let cols = Columns { names: &names };
    let panels = spec
        .panels
        .iter()
        .map(|p| {
            let kept = filtered(p, &cols, rows);
            match p.kind.as_str() {
                "heatmap" => Panel::Heatmap(heatmap(plan, p, &cols, &kept)),
                _ => Panel::Lines(lines(p, &cols, &kept)),
            }
        })
        .collect();
    Figure {
        title: spec.title.clone(),
        panels,
        panel_width: spec.panel_width.unwrap_or(800),
        height: spec.height.unwrap_or(650),
    }
}
