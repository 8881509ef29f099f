//! The heatmap panel: coloured cells (viridis) with a colour bar, contour lines with inline
//! labels, overlaid curves with a legend, and labelled markers.
//!
//! Each grid value fills the cell around its node, bounded halfway (in the axis' scale, so
//! geometrically on log axes) to its neighbours; the outer cells extend as far as the inner
//! ones, which sets the axis range. Contours run between nodes.

use plotters::prelude::*;
use plotters::style::FontTransform;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{Axis, from_scale, short_number, to_scale};
use super::canvas::{Area, DrawError, Sizes, style, text_width};
use super::contour::contour;
use super::overlay::{Label, Overlays, Placer, Swatch};
use super::panel::{self, Frame, INK, Pen};
use super::{Heatmap, check};

/// Cells without a value.
const MISSING: RGBColor = RGBColor(210, 210, 210);
/// Colours of curves drawn over the field: bright, each with a dark halo.
const OVERLAY: [RGBColor; 6] = [
    RGBColor(255, 255, 255),
    RGBColor(255, 60, 60),
    RGBColor(255, 150, 0),
    RGBColor(0, 230, 255),
    RGBColor(255, 80, 255),
    RGBColor(160, 255, 60),
];

/// Why `h` cannot be drawn, if it cannot.
pub(crate) fn check_heatmap(h: &Heatmap) -> Result<(), String> {
    check::grid("x", &h.x, h.axes.log_x)?;
    check::grid("y", &h.y, h.axes.log_y)?;
    if h.z.len() != h.y.len() {
        let (z, y) = (h.z.len(), h.y.len());
        return Err(format!(
            "z has {z} rows but y has {y} values: z[row][column] needs one row per y"
        ));
    }
    if let Some((j, row)) = h.z.iter().enumerate().find(|(_, r)| r.len() != h.x.len()) {
        let (n, x) = (row.len(), h.x.len());
        return Err(format!(
            "z row {j} has {n} values but x has {x}: each row needs one value per x"
        ));
    }
    match z_range(h) {
        None => return Err("z has no finite value: every cell is missing".into()),
        Some((lo, hi)) if lo.abs().max(hi.abs()) > check::MAX_ABS => {
            return Err(format!("z spans {lo} to {hi}, too large to plot"));
        }
        Some(_) => {}
    }
    if let Some(level) = h.contours.iter().find(|l| !l.is_finite()) {
        return Err(format!("contour level {level} is not a finite number"));
    }
    let (lx, ly) = (h.axes.log_x, h.axes.log_y);
    h.curves.iter().try_for_each(|c| check::curve(c, lx, ly))?;
    h.markers
        .iter()
        .try_for_each(|m| check::marker("marker", m, lx, Some(ly)))
}

/// The value of a cell as drawn: finite, and positive on a log colour scale.
fn value(h: &Heatmap, v: Option<f64>) -> Option<f64> {
    v.filter(|v| v.is_finite() && (!h.log_z || *v > 0.0))
}

/// Smallest and largest drawable z.
fn z_range(h: &Heatmap) -> Option<(f64, f64)> {
    let values = h.z.iter().flatten().filter_map(|&v| value(h, v));
    values.fold(None, |range, v| {
        let (lo, hi) = range.unwrap_or((v, v));
        Some((lo.min(v), hi.max(v)))
    })
}

/// Cell boundaries around `nodes`, as values (halfway in the axis' own scale).
fn edges(nodes: &[f64], log: bool) -> Vec<f64> {
    let s: Vec<f64> = nodes.iter().map(|&v| to_scale(v, log)).collect();
    let n = s.len();
    let half = if n > 1 {
        (s[1] - s[0]) / 2.0
    } else if log {
        0.05
    } else {
        (s[0].abs() * 0.05).max(0.5)
    };
    let last = if n > 1 {
        (s[n - 1] - s[n - 2]) / 2.0
    } else {
        half
    };
    let inner = s.windows(2).map(|w| (w[0] + w[1]) / 2.0);
    let all = std::iter::once(s[0] - half)
        .chain(inner)
        .chain([s[n - 1] + last]);
    all.map(|e| from_scale(e, log)).collect()
}

/// The colour bar's axis: z's range, widened when every value is the same.
fn z_axis(h: &Heatmap) -> Axis {
    let (lo, hi) = z_range(h).unwrap_or((0.0, 1.0));
    let (lo, hi) = match (hi > lo, h.log_z) {
        (true, _) => (lo, hi),
        (false, true) => (lo / 1.1, hi * 1.1),
        (false, false) => (
            lo - (lo.abs() * 0.05).max(0.5),
            hi + (lo.abs() * 0.05).max(0.5),
        ),
    };
    Axis::new(lo, hi, h.log_z)
}

fn colour(z_axis: &Axis, z: f64) -> RGBColor {
    ViridisRGB::get_color(z_axis.frac(z).clamp(0.0, 1.0))
}

/// Whether black reads on the colour of `z` (else white).
fn dark_text(z_axis: &Axis, z: f64) -> bool {
    let RGBColor(r, g, b) = colour(z_axis, z);
    0.2126 * f64::from(r) + 0.7152 * f64::from(g) + 0.0722 * f64::from(b) > 0.45 * 255.0
}

/// Contour line colour at `z`: near-black or near-white, opaque so that overlapping
/// segment ends do not show as dots.
fn line(z_axis: &Axis, z: f64) -> RGBColor {
    if dark_text(z_axis, z) {
        RGBColor(25, 25, 25)
    } else {
        RGBColor(235, 235, 235)
    }
}

/// Draws a checked heatmap on `area`.
pub(crate) fn draw(area: &Area, h: &Heatmap, sizes: &Sizes) -> Result<(), DrawError> {
    let (xe, ye) = (edges(&h.x, h.axes.log_x), edges(&h.y, h.axes.log_y));
    let x = Axis::new(xe[0], xe[xe.len() - 1], h.axes.log_x);
    let y = Axis::new(ye[0], ye[ye.len() - 1], h.axes.log_y);
    let z = z_axis(h);
    let z_labels = z
        .major_ticks(8)
        .into_iter()
        .map(|v| text_width(&z.label(v), sizes.tick));
    let z_w = z_labels.max().unwrap_or(0);
    let (gap, bar_w, tick) = (sizes.px(12.0), sizes.px(22.0), sizes.px(5.0));
    let strip = gap + bar_w + 2 * tick + z_w + sizes.px(8.0) + sizes.label.ceil() as i32;
    let (mut chart, frame) = panel::open(area, &h.axes, (x, y), sizes, (strip, false))?;

    // Cells: one rectangle per value, from edge to edge, the outer ones to the frame's end.
    let plot = chart.plotting_area().strip_coord_spec();
    let b = frame.bounds();
    let xs: Vec<i32> = xe
        .iter()
        .map(|&e| frame.px((e, y.lo)).0.round() as i32)
        .collect();
    let ys: Vec<i32> = ye
        .iter()
        .map(|&e| frame.px((x.lo, e)).1.round() as i32)
        .collect();
    for (j, row) in h.z.iter().enumerate() {
        let (top, bottom) = (ys[j + 1], if j == 0 { b[3] } else { ys[j] });
        for (i, &v) in row.iter().enumerate() {
            let fill = value(h, v).map_or(MISSING, |v| colour(&z, v));
            let (left, right) = (xs[i], if i + 1 == row.len() { b[2] } else { xs[i + 1] });
            let corners = [(left, top), (right.max(left + 1), bottom.max(top + 1))];
            plot.draw(&Rectangle::new(corners, fill.filled()))?;
        }
    }

    let width = sizes.px(2.0) as u32;
    let pens = h.curves.iter().zip(OVERLAY.iter().cycle());
    let mut overlays = Overlays {
        curves: pens
            .map(|(c, &color)| {
                (
                    c,
                    Pen {
                        color,
                        width,
                        dashed: c.dashed,
                        halo: true,
                    },
                )
            })
            .collect(),
        markers: &h.markers,
        ..Overlays::default()
    };
    if h.z.iter().flatten().any(|&v| value(h, v).is_none()) {
        overlays.extra.push((Swatch::Fill(MISSING), "no value"));
    }
    overlays.draw(&mut chart, &frame, sizes, |plot, placer| {
        draw_contours(plot, h, &frame, &z, placer, sizes)
    })?;
    draw_colour_bar(area, &chart, h, &z, [gap, bar_w, tick, z_w], sizes)
}

/// Strokes the contour lines, level by level, and labels each level on up to two of its
/// longest lines (lines shorter than three labels get none), each at the first free spot
/// of a few along the line.
fn draw_contours(
    plot: &Area,
    h: &Heatmap,
    frame: &Frame,
    z: &Axis,
    placer: &mut Placer,
    sizes: &Sizes,
) -> Result<(), DrawError> {
    let xs: Vec<f64> = h.x.iter().map(|&x| frame.px((x, frame.y.lo)).0).collect();
    let ys: Vec<f64> = h.y.iter().map(|&y| frame.px((frame.x.lo, y)).1).collect();
    // On a log colour scale the field is contoured in log10, where it varies smoothly.
    let scaled = |row: &Vec<Option<f64>>| {
        row.iter()
            .map(|&v| value(h, v).map(|v| to_scale(v, h.log_z)))
            .collect()
    };
    let field: Vec<Vec<Option<f64>>> = h.z.iter().map(scaled).collect();
    let mut labels = Vec::new();
    for &level in h.contours.iter().filter(|&&l| !h.log_z || l > 0.0) {
        let mut lines = contour(&xs, &ys, &field, to_scale(level, h.log_z));
        let style = line(z, level).stroke_width(sizes.px(1.2) as u32);
        for l in &lines {
            let pts = l.path().map(|(x, y)| (x.round() as i32, y.round() as i32));
            plot.draw(&PathElement::new(pts.collect::<Vec<_>>(), style))?;
        }
        let label = Label::new(&short_number(level), sizes.note * 0.95);
        lines.sort_by(|a, b| b.length().total_cmp(&a.length()));
        let long = lines
            .iter()
            .take_while(|l| l.length() >= 3.0 * f64::from(label.w()));
        for l in long.take(2) {
            let mut spots = [0.5, 0.35, 0.65, 0.2, 0.8]
                .into_iter()
                .filter_map(|f| l.point_at(f));
            if let Some(b) = spots.find_map(|p| placer.place(&[label.centred(p)], true)) {
                labels.push((label.clone(), b, level));
            }
        }
    }
    for (label, b, level) in labels {
        let fg = if dark_text(z, level) { BLACK } else { WHITE };
        label.draw(plot, b, fg, colour(z, level).to_rgba(), None)?;
    }
    Ok(())
}

/// The colour bar right of the plotting area, as tall as it: the gradient, the contour
/// levels, ticks and labels (a plotters chart of its own), and the z label reading upwards.
fn draw_colour_bar(
    area: &Area,
    chart: &panel::Chart,
    h: &Heatmap,
    z: &Axis,
    [gap, bar_w, tick, z_w]: [i32; 4],
    sizes: &Sizes,
) -> Result<(), DrawError> {
    let plot = chart.plotting_area();
    let (base, (pw, ph)) = (plot.get_base_pixel(), plot.dim_in_pixel());
    let (origin, (aw, _)) = (area.get_base_pixel(), area.dim_in_pixel());
    let left = base.0 - origin.0 + pw as i32 + gap;
    let strip = area
        .clone()
        .shrink((left, base.1 - origin.1), (aw - left as u32, ph));
    let mut bar = ChartBuilder::on(&strip)
        .right_y_label_area_size(aw as i32 - left - bar_w)
        .build_cartesian_2d(Axis::new(0.0, 1.0, false), *z)?;
    let inside = bar.plotting_area().strip_coord_spec();
    let (bw, bh) = inside.dim_in_pixel();
    let (bw, bh) = (bw as i32, bh as i32);
    for py in 0..bh {
        let v = z.value_at(1.0 - f64::from(py) / f64::from((bh - 1).max(1)));
        inside.draw(&Rectangle::new(
            [(0, py), (bw, py + 1)],
            colour(z, v).filled(),
        ))?;
    }
    for &level in h
        .contours
        .iter()
        .filter(|&&l| (0.0..=1.0).contains(&z.frac(l)))
    {
        let py = z.px(level, (bh - 1, 0)).round() as i32;
        inside.draw(&PathElement::new(
            [(0, py), (bw - 1, py)],
            line(z, level).stroke_width(1),
        ))?;
    }
    inside.draw(&Rectangle::new(
        [(0, 0), (bw - 1, bh - 1)],
        INK.stroke_width(1),
    ))?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(8)
        .label_style(style(sizes.tick, INK))
        .axis_style(INK.stroke_width(1))
        .set_all_tick_mark_size(tick)
        .draw()?;
    let upwards = style(sizes.label, INK).transform(FontTransform::Rotate270);
    let upwards = upwards.pos(Pos::new(HPos::Center, VPos::Top));
    let x = bar_w + 2 * tick + z_w + sizes.px(8.0);
    strip.draw(&Text::new(h.z_label.clone(), (x, ph as i32 / 2), upwards))
}
