//! The heatmap panel: coloured cells (viridis) with a colour bar, contour lines with inline
//! labels, overlaid curves with a legend, and labelled markers.
//!
//! Each grid value fills the cell around its node, bounded halfway (in the axis' scale, so
//! geometrically on log axes) to its neighbours; the outer cells extend as far as the inner
//! ones, which sets the axis range. Contours run between nodes.

use plotters::prelude::*;

use super::axis::{Axis, short_number};
use super::contour::{Polyline, contour};
use super::draw::{
    self, Area, DrawError, Frame, INK, Label, Legend, MISSING, Pen, Placer, PxBox, Swatch, backend,
};
use super::font::{self, Sizes};
use super::layout::{Layout, tick_label_y, titled, vertical_text, vertical_ticks, widest_label};
use super::{Heatmap, PlotError};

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
pub(crate) fn check(h: &Heatmap) -> Result<(), String> {
    check_grid("x", &h.x, h.axes.log_x)?;
    check_grid("y", &h.y, h.axes.log_y)?;
    if h.z.len() != h.y.len() {
        return Err(format!(
            "z has {} rows but y has {} values: z[row][column] needs one row per y",
            h.z.len(),
            h.y.len()
        ));
    }
    for (j, row) in h.z.iter().enumerate() {
        if row.len() != h.x.len() {
            return Err(format!(
                "z row {j} has {} values but x has {}: each row needs one value per x",
                row.len(),
                h.x.len()
            ));
        }
    }
    match z_range(h) {
        None => return Err("z has no finite value: every cell is missing".into()),
        Some((lo, hi)) if lo.abs().max(hi.abs()) > draw::MAX_ABS => {
            return Err(format!("z spans {lo} to {hi}, too large to plot"));
        }
        Some(_) => {}
    }
    if let Some(level) = h.contours.iter().find(|l| !l.is_finite()) {
        return Err(format!("contour level {level} is not a finite number"));
    }
    for c in &h.curves {
        draw::check_curve(c, h.axes.log_x, h.axes.log_y)?;
    }
    for m in &h.markers {
        draw::check_marker("marker", m, h.axes.log_x, Some(h.axes.log_y))?;
    }
    Ok(())
}

fn check_grid(name: &str, v: &[f64], log: bool) -> Result<(), String> {
    if v.is_empty() {
        return Err(format!(
            "{name} is empty: the grid needs at least one {name} value"
        ));
    }
    for (k, &value) in v.iter().enumerate() {
        if !value.is_finite() {
            return Err(format!("{name}[{k}] = {value} is not a finite number"));
        }
        if value.abs() > draw::MAX_ABS {
            return Err(format!("{name}[{k}] = {value} is too large to plot"));
        }
        if log && value <= 0.0 {
            return Err(format!(
                "{name}[{k}] = {value}, but the {name} axis is logarithmic: values must be positive"
            ));
        }
        if k > 0 && value <= v[k - 1] {
            return Err(format!(
                "{name} must increase: {name}[{k}] = {value} is not above {name}[{}] = {}",
                k - 1,
                v[k - 1]
            ));
        }
    }
    Ok(())
}

/// Smallest and largest finite z.
fn z_range(h: &Heatmap) -> Option<(f64, f64)> {
    h.z.iter()
        .flatten()
        .filter_map(|v| v.filter(|v| v.is_finite() && (!h.log_z || *v > 0.0)))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((f64::min(lo, v), f64::max(hi, v))),
        })
}

/// Cell boundaries around `nodes`, in the axis' own scale (`log`: log10).
fn edges(nodes: &[f64], log: bool) -> Vec<f64> {
    let s: Vec<f64> = nodes
        .iter()
        .map(|&v| if log { v.log10() } else { v })
        .collect();
    let n = s.len();
    if n == 1 {
        let half = if log {
            0.05
        } else {
            (s[0].abs() * 0.05).max(0.5)
        };
        return vec![s[0] - half, s[0] + half];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(s[0] - (s[1] - s[0]) / 2.0);
    for k in 1..n {
        e.push((s[k - 1] + s[k]) / 2.0);
    }
    e.push(s[n - 1] + (s[n - 1] - s[n - 2]) / 2.0);
    e
}

/// Maps a z value to the colour bar.
#[derive(Debug, Clone, Copy)]
struct Scale {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Scale {
    /// z in the scale's own units (log10 on a log scale).
    fn scaled(&self, z: f64) -> f64 {
        if self.log { z.log10() } else { z }
    }

    /// The z at fraction `t` of the bar, from the bottom.
    fn at(&self, t: f64) -> f64 {
        let v = self.scaled(self.lo) + t * (self.scaled(self.hi) - self.scaled(self.lo));
        if self.log { 10f64.powf(v) } else { v }
    }

    fn color(&self, z: f64) -> RGBColor {
        let (lo, hi) = (self.scaled(self.lo), self.scaled(self.hi));
        let t = ((self.scaled(z) - lo) / (hi - lo)).clamp(0.0, 1.0);
        ViridisRGB::get_color(t)
    }

    /// Contour line colour at `z`: near-black or near-white, opaque so that overlapping
    /// segment ends do not show as dots.
    fn line(&self, z: f64) -> RGBColor {
        if self.contrast(z) == RGBColor(0, 0, 0) {
            RGBColor(25, 25, 25)
        } else {
            RGBColor(235, 235, 235)
        }
    }

    /// Black or white, whichever reads on the colour of `z`.
    fn contrast(&self, z: f64) -> RGBColor {
        let RGBColor(r, g, b) = self.color(z);
        let luminance =
            (0.2126 * f64::from(r) + 0.7152 * f64::from(g) + 0.0722 * f64::from(b)) / 255.0;
        if luminance > 0.45 {
            RGBColor(0, 0, 0)
        } else {
            RGBColor(255, 255, 255)
        }
    }
}

/// `s` back from the axis' own scale (`log`: log10).
fn unscale(s: f64, log: bool) -> f64 {
    if log { 10f64.powf(s) } else { s }
}

/// The axis spanning the outer cell edges `e` (in the axis' own scale).
fn edge_axis(e: &[f64], log: bool) -> Axis {
    Axis::new(unscale(e[0], log), unscale(e[e.len() - 1], log), log)
}

/// The colour scale over z's finite range, widened when every value is the same.
fn z_scale(h: &Heatmap) -> Scale {
    let (z_lo, z_hi) = z_range(h).unwrap_or((0.0, 1.0));
    let (lo, hi) = if z_hi > z_lo {
        (z_lo, z_hi)
    } else if h.log_z {
        (z_lo / 1.1, z_hi * 1.1)
    } else {
        let half = (z_lo.abs() * 0.05).max(0.5);
        (z_lo - half, z_hi + half)
    };
    Scale {
        lo,
        hi,
        log: h.log_z,
    }
}

/// The colour bar's strip right of the plot: gap, bar, ticks and labels, the rotated z label.
struct ColourBar {
    z_axis: Axis,
    /// Labelled ticks wanted along the bar.
    ticks: usize,
    /// Space between the plot and the bar, pixels.
    gap: i32,
    /// Width of the bar, pixels.
    bar_w: i32,
    /// Width of the whole strip, pixels.
    strip: i32,
}

impl ColourBar {
    /// The strip for a body of `body` pixels whose plot has axes `x_axis`, `y_axis`.
    fn fit(x_axis: &Axis, y_axis: &Axis, z_axis: Axis, body: (u32, u32), sizes: &Sizes) -> Self {
        let probe = Layout::new(x_axis, y_axis, body, sizes);
        let plot_h = body.1 as i32 - probe.top - probe.x_area;
        let ticks = vertical_ticks(plot_h, sizes);
        let z_labels_w = widest_label(&z_axis, &z_axis.major_ticks(ticks), sizes);
        let gap = sizes.px(12.0);
        let bar_w = sizes.px(22.0);
        let z_tick_area = probe.tick + probe.gap + z_labels_w + sizes.px(8.0);
        // The label, then a margin that keeps it off a panel to the right.
        let z_desc = font::ink_height(sizes.label) + sizes.px(8.0) + sizes.px(14.0);
        ColourBar {
            z_axis,
            ticks,
            gap,
            bar_w,
            strip: gap + bar_w + z_tick_area + z_desc,
        }
    }
}

/// Draws a checked heatmap on `area`.
pub(crate) fn draw(area: &Area, h: &Heatmap, sizes: &Sizes) -> Result<(), PlotError> {
    let be = backend(&h.axes.title);
    let body = titled(area, &h.axes.title, sizes.title, sizes).map_err(&be)?;

    let xe = edges(&h.x, h.axes.log_x);
    let ye = edges(&h.y, h.axes.log_y);
    let x_axis = edge_axis(&xe, h.axes.log_x);
    let y_axis = edge_axis(&ye, h.axes.log_y);
    let scale = z_scale(h);
    let z_axis = Axis::new(scale.lo, scale.hi, h.log_z);

    let (w, body_h) = body.dim_in_pixel();
    let colour_bar = ColourBar::fit(&x_axis, &y_axis, z_axis, (w, body_h), sizes);
    let (main, bar) = body.split_horizontally(w as i32 - colour_bar.strip);

    let layout = Layout::new(&x_axis, &y_axis, main.dim_in_pixel(), sizes);
    let mut chart = layout.build(&main, x_axis, y_axis).map_err(&be)?;
    let plot = chart.plotting_area().strip_coord_spec();
    let frame = Frame::on(x_axis, y_axis, &plot, &main);

    draw_cells(&plot, h, &frame, &xe, &ye, &scale).map_err(&be)?;
    layout
        .draw_axes(
            &mut chart,
            &main,
            &frame,
            &h.axes.x_label,
            &h.axes.y_label,
            false,
            sizes,
        )
        .map_err(&be)?;
    draw_overlays(&plot, h, &frame, &scale, sizes).map_err(&be)?;
    draw_colour_bar(&bar, h, &layout, &scale, &colour_bar, sizes).map_err(&be)
}

/// Curves, contour lines and their labels, markers and the legend over the cells. All are
/// placed before any is drawn, in order of precedence: legend, markers, then contour labels.
fn draw_overlays(
    plot: &Area,
    h: &Heatmap,
    frame: &Frame,
    scale: &Scale,
    sizes: &Sizes,
) -> Result<(), DrawError> {
    let curve_runs: Vec<_> = h
        .curves
        .iter()
        .map(|c| frame.curve_runs(&c.points))
        .collect();
    let pens = draw::curve_pens(&h.curves, &OVERLAY, true, sizes);
    let legend = legend(h, &pens, sizes);
    let mut placer = Placer::new(frame.bounds());
    let legend_box = (!legend.is_empty())
        .then(|| place_legend(&legend, h, frame, &curve_runs, &mut placer, sizes));
    let markers = draw::place_markers(&h.markers, frame, sizes, &mut placer);
    let contour_labels = draw_contours(plot, h, frame, scale, &mut placer, sizes)?;

    for (runs, pen) in curve_runs.iter().zip(&pens) {
        draw::draw_runs(plot, runs, *pen, sizes)?;
    }
    for (label, b, level) in &contour_labels {
        label.draw(
            plot,
            *b,
            scale.contrast(*level),
            scale.color(*level).to_rgba(),
            None,
        )?;
    }
    draw::draw_markers(plot, &markers, sizes)?;
    if let Some(b) = legend_box {
        legend.draw(plot, b, sizes)?;
    }
    Ok(())
}

/// The labelled curves, and the missing-value swatch when a cell has no value.
fn legend(h: &Heatmap, pens: &[Pen], sizes: &Sizes) -> Legend {
    let mut legend = Legend::new(sizes);
    legend.push_curves(&h.curves, pens);
    if h.z.iter().flatten().any(|v| !v.is_some_and(f64::is_finite)) {
        legend.push(Swatch::Fill(MISSING), "no value");
    }
    legend
}

/// The legend's box, away from the curves and (weighted heavily) the markers, reserved.
fn place_legend(
    legend: &Legend,
    h: &Heatmap,
    frame: &Frame,
    curve_runs: &[Vec<Vec<(f64, f64)>>],
    placer: &mut Placer,
    sizes: &Sizes,
) -> PxBox {
    let mut obstacles: Vec<(f64, f64)> = curve_runs
        .iter()
        .flat_map(|r| draw::samples(r, 4.0))
        .collect();
    for m in &h.markers {
        let p = frame.px((m.x, m.y));
        obstacles.extend(std::iter::repeat_n(p, 40));
    }
    let b = legend.place(frame, &obstacles, sizes.px(8.0));
    placer.reserve(b.grown(2));
    b
}

/// Strokes the contour lines, level by level, and places up to two labels on each level's
/// longest lines; returns the labels, their boxes and levels, to be drawn over the curves.
fn draw_contours(
    plot: &Area,
    h: &Heatmap,
    frame: &Frame,
    scale: &Scale,
    placer: &mut Placer,
    sizes: &Sizes,
) -> Result<Vec<(Label, PxBox, f64)>, DrawError> {
    let xs: Vec<f64> = h.x.iter().map(|&x| frame.px_x(x)).collect();
    let ys: Vec<f64> = h.y.iter().map(|&y| frame.px_y(y)).collect();
    let line_w = sizes.px(1.2) as u32;
    let field = contour_field(h);
    let mut labels = Vec::new();
    for &level in &h.contours {
        if h.log_z && level <= 0.0 {
            continue;
        }
        let lines = contour(&xs, &ys, &field, scale.scaled(level));
        let color = scale.line(level).to_rgba();
        for l in &lines {
            let mut pts = l.points.clone();
            if l.closed {
                pts.push(pts[0]);
            }
            draw::stroke(plot, &pts, color, line_w)?;
        }
        let label = Label::new(&short_number(level), sizes.note * 0.95);
        for b in place_contour_labels(&lines, &label, placer) {
            labels.push((label.clone(), b, level));
        }
    }
    Ok(labels)
}

/// The field as contoured: on a log colour scale in log10, where it varies smoothly.
fn contour_field(h: &Heatmap) -> Vec<Vec<Option<f64>>> {
    if h.log_z {
        h.z.iter()
            .map(|row| {
                row.iter()
                    .map(|v| v.filter(|z| *z > 0.0).map(f64::log10))
                    .collect()
            })
            .collect()
    } else {
        h.z.clone()
    }
}

/// Boxes for `label` on at most two of `lines`, longest first, each at the first free spot
/// of a few along the line; lines shorter than three labels get none.
fn place_contour_labels(lines: &[Polyline], label: &Label, placer: &mut Placer) -> Vec<PxBox> {
    let mut by_length: Vec<_> = lines.iter().map(|l| (l.length(), l)).collect();
    by_length.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut boxes = Vec::new();
    for (length, l) in by_length {
        if boxes.len() == 2 || length < 3.0 * f64::from(label.w()) {
            break;
        }
        for fraction in [0.5, 0.35, 0.65, 0.2, 0.8] {
            let Some((p, _)) = l.point_at(fraction) else {
                continue;
            };
            if let Some(b) = placer.place_free(&[label.centred(p)]) {
                boxes.push(b);
                break;
            }
        }
    }
    boxes
}

/// Fills one rectangle per grid value.
fn draw_cells(
    plot: &Area,
    h: &Heatmap,
    frame: &Frame,
    xe: &[f64],
    ye: &[f64],
    scale: &Scale,
) -> Result<(), DrawError> {
    let mut x_px: Vec<i32> = xe
        .iter()
        .map(|&e| frame.px_x(unscale(e, h.axes.log_x)).round() as i32)
        .collect();
    let mut y_px: Vec<i32> = ye
        .iter()
        .map(|&e| frame.px_y(unscale(e, h.axes.log_y)).round() as i32)
        .collect();
    // The outer edges map to the last pixel row and column, which a fill (exclusive of its
    // bottom-right corner) would leave out.
    if let Some(last) = x_px.last_mut() {
        *last = frame.w;
    }
    y_px[0] = frame.h;
    for (j, row) in h.z.iter().enumerate() {
        // Row j spans from its upper edge (smaller pixel y) down to its lower one.
        let (top, bottom) = (y_px[j + 1], y_px[j]);
        for (i, v) in row.iter().enumerate() {
            let color = match v {
                Some(z) if z.is_finite() && (!h.log_z || *z > 0.0) => scale.color(*z),
                _ => MISSING,
            };
            let (left, right) = (x_px[i], x_px[i + 1]);
            plot.draw(&Rectangle::new(
                [(left, top), (right.max(left + 1), bottom.max(top + 1))],
                color.filled(),
            ))?;
        }
    }
    Ok(())
}

/// The colour bar at the right of the heatmap, aligned with its plotting area.
fn draw_colour_bar(
    bar: &Area,
    h: &Heatmap,
    layout: &Layout,
    scale: &Scale,
    colour_bar: &ColourBar,
    sizes: &Sizes,
) -> Result<(), DrawError> {
    let &ColourBar {
        z_axis,
        ticks: nz,
        gap,
        bar_w,
        ..
    } = colour_bar;
    let (w, _) = bar.dim_in_pixel();
    let right = w as i32 - gap - bar_w;
    let mut chart = ChartBuilder::on(bar)
        .margin_top(layout.top)
        .margin_left(gap)
        .x_label_area_size(layout.x_area)
        .right_y_label_area_size(right)
        .build_cartesian_2d(Axis::new(0.0, 1.0, false), z_axis)?;
    let plot = chart.plotting_area().strip_coord_spec();
    let (pw, ph) = plot.dim_in_pixel();
    let (pw, ph) = (pw as i32, ph as i32);
    for py in 0..ph {
        let t = 1.0 - f64::from(py) / f64::from((ph - 1).max(1));
        let z = scale.at(t);
        plot.draw(&Rectangle::new(
            [(0, py), (pw, py + 1)],
            scale.color(z).filled(),
        ))?;
    }
    for &level in &h.contours {
        if level >= scale.lo && level <= scale.hi {
            let py = z_axis.px(level, (ph - 1, 0)).round() as i32;
            plot.draw(&PathElement::new(
                vec![(0, py), (pw - 1, py)],
                scale.line(level).stroke_width(1),
            ))?;
        }
    }
    plot.draw(&Rectangle::new(
        [(0, 0), (pw - 1, ph - 1)],
        INK.stroke_width(1),
    ))?;
    let blank = |_: &f64| String::new();
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(nz)
        .y_label_formatter(&blank)
        .axis_style(INK.stroke_width(1))
        .set_all_tick_mark_size(layout.tick)
        .draw()?;
    let (px, py) = plot.get_pixel_range();
    let (bx, by) = bar.get_pixel_range();
    let (ox, oy) = (px.start - bx.start, py.start - by.start);
    let labels_left = ox + pw + layout.tick + layout.gap;
    for v in z_axis.major_ticks(nz) {
        let cy = oy + z_axis.px(v, (ph - 1, 0)).round() as i32;
        tick_label_y(bar, &z_axis.label(v), sizes.tick, labels_left, cy)?;
    }
    // The z label reads upwards along the bar, right of the tick labels.
    let label_left = w as i32 - font::ink_height(sizes.label) - sizes.px(14.0);
    let desc_w = font::width(&h.z_label, sizes.label);
    vertical_text(
        bar,
        &h.z_label,
        sizes.label,
        label_left,
        oy + (ph + desc_w) / 2,
    )?;
    Ok(())
}
