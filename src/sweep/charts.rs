//! A sweep's figures, built from its rows: each panel of a spec's figure becomes a
//! [`crate::plot::Panel`] over the rows that pass the panel's filter.

use std::collections::BTreeMap;

use super::spec::{FigureSpec, PanelSpec, Plan};
use super::table::Row;
use crate::format;
use crate::optimize::non_dominated;
use crate::plot::{Curve, Figure, Heatmap, Lines, Marker, Panel, PanelAxes, Scatter, Series};

/// A panel's pixel size (width, height) when the spec gives none.
pub const PANEL_PX: (u32, u32) = (800, 650);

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
        axes: axes(panel),
        z_label: label(&panel.z_label, panel.z.as_deref().unwrap_or_default()),
        x,
        y,
        z,
        log_z: panel.log_z,
        contours: panel.contours.clone(),
        curves,
        markers,
    }
}

/// The panel's title, axis labels (default: the column names) and scales.
fn axes(panel: &PanelSpec) -> PanelAxes {
    PanelAxes::new(
        panel.title.clone(),
        label(&panel.x_label, &panel.x),
        label(&panel.y_label, &panel.y),
    )
    .log_x(panel.log_x)
    .log_y(panel.log_y)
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
        axes: axes(panel),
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
                "scatter" => Panel::Scatter(scatter(p, &cols, &kept)),
                _ => Panel::Lines(lines(p, &cols, &kept)),
            }
        })
        .collect();
    Figure {
        title: spec.title.clone(),
        panels,
        panel_width: spec.panel_width.unwrap_or(PANEL_PX.0),
        height: spec.height.unwrap_or(PANEL_PX.1),
    }
}

/// One candidate of a scatter panel: its rows merged over `worst_over`.
struct Candidate<'a> {
    row: &'a Row,
    x: f64,
    y: f64,
}

/// A short name for a cell in a point label: units where the column has them.
fn label_cell(column: &str, value: &str) -> String {
    match column {
        "angular_sampling_ppd" => format!("{value} px/deg"),
        "hogels" => format!("{value} hogels"),
        "hogel_px" => format!("{value} px hogels"),
        "method" | "scene" | "slm" => value.to_string(),
        c => series_label(c, value),
    }
}

fn scatter(panel: &PanelSpec, cols: &Columns, rows: &[&Row]) -> Scatter {
    let (cx, cy) = (cols.index(&panel.x), cols.index(&panel.y));
    let merged: Vec<usize> = panel.worst_over.iter().map(|c| cols.index(c)).collect();
    let lower_x = !panel.higher_x_better;
    let higher_y = !panel.lower_y_better;
    // Candidates: rows equal but for `worst_over` (and the row's own index and figures),
    // keyed by the axis and series cells, in first-seen order.
    let key_cols: Vec<usize> = (0..cols.names.len())
        .filter(|c| {
            let name = cols.names[*c].as_str();
            !merged.contains(c)
                && *c != cx
                && *c != cy
                && (name == "point"
                    || name == "method"
                    || panel.series.iter().any(|s| s == name)
                    || panel.label_columns.iter().any(|s| s == name)
                    || panel.highlight.contains_key(name))
        })
        .collect();
    let mut order: Vec<Vec<String>> = Vec::new();
    let mut candidates: BTreeMap<Vec<String>, Candidate> = BTreeMap::new();
    for r in rows {
        let (Some(x), Some(y)) = (number(r, cx), number(r, cy)) else {
            continue;
        };
        let key: Vec<String> = key_cols.iter().map(|&c| r.cells[c].clone()).collect();
        match candidates.get_mut(&key) {
            None => {
                order.push(key.clone());
                candidates.insert(key, Candidate { row: r, x, y });
            }
            Some(c) => {
                c.x = if lower_x { c.x.max(x) } else { c.x.min(x) };
                c.y = if higher_y { c.y.min(y) } else { c.y.max(y) };
            }
        }
    }
    let all: Vec<&Candidate> = order.iter().map(|k| &candidates[k]).collect();
    let series_cols: Vec<usize> = panel.series.iter().map(|c| cols.index(c)).collect();
    let mut series_order: Vec<Vec<String>> = Vec::new();
    let mut groups: BTreeMap<Vec<String>, Vec<(f64, f64)>> = BTreeMap::new();
    for c in &all {
        let key: Vec<String> = series_cols
            .iter()
            .map(|&k| c.row.cells[k].clone())
            .collect();
        if !groups.contains_key(&key) {
            series_order.push(key.clone());
        }
        groups.entry(key).or_default().push((c.x, c.y));
    }
    let series = series_order
        .into_iter()
        .map(|key| Series {
            label: if key.is_empty() {
                panel.y.clone()
            } else {
                panel
                    .series
                    .iter()
                    .zip(&key)
                    .map(|(c, v)| label_cell(c, v))
                    .collect::<Vec<_>>()
                    .join(", ")
            },
            points: groups.remove(&key).unwrap_or_default(),
        })
        .collect();
    let label_cols: Vec<(usize, &str)> = if panel.label_columns.is_empty() {
        &panel.series
    } else {
        &panel.label_columns
    }
    .iter()
    .map(|c| (cols.index(c), c.as_str()))
    .collect();
    let name = |c: &Candidate| {
        label_cols
            .iter()
            .map(|&(k, n)| label_cell(n, &c.row.cells[k]))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let highlighted = |c: &Candidate| {
        !panel.highlight.is_empty()
            && panel
                .highlight
                .iter()
                .all(|(col, v)| &c.row.cells[cols.index(col)] == v)
    };
    let highlights: Vec<Marker> = all
        .iter()
        .filter(|c| highlighted(c))
        .map(|c| Marker {
            label: match &panel.highlight_label {
                Some(l) => format!("{l}: {}", fmt_point((c.x, &panel.x), (c.y, &panel.y))),
                None => name(c),
            },
            x: c.x,
            y: c.y,
        })
        .collect();
    let mut curves = Vec::new();
    let mut markers = Vec::new();
    if panel.pareto {
        let points: Vec<(f64, f64)> = all.iter().map(|c| (c.x, c.y)).collect();
        // Both axes as costs, smaller better.
        let costs: Vec<[f64; 2]> = points
            .iter()
            .map(|&(x, y)| [if lower_x { x } else { -x }, if higher_y { -y } else { y }])
            .collect();
        let front = non_dominated(&costs);
        // A staircase: each member is the best y until the next member's x.
        let mut stairs = Vec::new();
        for (k, &i) in front.iter().enumerate() {
            if k > 0 {
                stairs.push((points[i].0, points[front[k - 1]].1));
            }
            stairs.push(points[i]);
        }
        curves.push(Curve {
            label: "Pareto front".into(),
            points: stairs,
            dashed: true,
        });
        for &i in &front {
            if !highlighted(all[i]) {
                markers.push(Marker {
                    label: name(all[i]),
                    x: points[i].0,
                    y: points[i].1,
                });
            }
        }
    }
    Scatter {
        axes: axes(panel),
        series,
        curves,
        markers,
        highlights,
    }
}

/// A point's coordinates for a label, about three digits each, with the unit its column
/// name ends in (`frame_s`: s, `worst_psnr_db`: dB).
fn fmt_point((x, x_col): (f64, &str), (y, y_col): (f64, &str)) -> String {
    let one = |v: f64, col: &str| {
        let text = format::label(v);
        let unit = match col.rsplit_once('_').map(|(_, u)| u) {
            Some("s") => " s",
            Some("db") => " dB",
            Some("mm") => " mm",
            Some("um") => " um",
            Some("deg") => " deg",
            _ => "",
        };
        format!("{text}{unit}")
    };
    format!("{}, {}", one(x, x_col), one(y, y_col))
}
