//! The line-chart panel: curves y(x) in distinct colours with a legend, dashed vertical
//! reference lines with their labels, and labelled markers, on linear or log axes.
//!
//! The axes span every finite curve point, marker and reference line, with a small margin.

use plotters::prelude::*;

use super::draw::{self, Area, INK, Label, Legend, Pen, Placer, PxBox, backend};
use super::font::Sizes;
use super::layout::{Extent, Margins, open_panel};
use super::{Lines, PlotError};

/// Curve colours: Tableau 10, then black and goldenrod; distinguishable up to twelve.
pub(crate) const PALETTE: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(184, 134, 11),
];

/// Reference lines.
const VLINE: RGBColor = RGBColor(70, 70, 70);

/// Why `l` cannot be drawn, if it cannot.
pub(crate) fn check(l: &Lines) -> Result<(), String> {
    if l.curves.is_empty() {
        return Err("there are no curves to draw".into());
    }
    for c in &l.curves {
        draw::check_curve(c, l.axes.log_x, l.axes.log_y)?;
    }
    for m in &l.markers {
        draw::check_marker("marker", m, l.axes.log_x, Some(l.axes.log_y))?;
    }
    for v in &l.vlines {
        draw::check_marker("vertical line", v, l.axes.log_x, None)?;
    }
    if ranges(l).is_none() {
        return Err("no curve has a point with finite x and y: there is nothing to draw".into());
    }
    Ok(())
}

/// The data extent over finite curve points and markers, x also over the vertical lines;
/// `None` without a finite curve point.
fn ranges(l: &Lines) -> Option<Extent> {
    let mut e = Extent::of(
        l.curves
            .iter()
            .flat_map(|c| c.points.iter().copied())
            .filter(|(x, y)| x.is_finite() && y.is_finite()),
    )?;
    l.markers.iter().for_each(|m| e.take((m.x, m.y)));
    l.vlines.iter().for_each(|v| e.take_x(v.x));
    Some(e)
}

/// Draws a checked line chart on `area`.
pub(crate) fn draw(area: &Area, l: &Lines, sizes: &Sizes) -> Result<(), PlotError> {
    let be = backend(&l.axes.title);
    let extent = ranges(l).expect("a checked chart has a point with finite x and y");
    let margins = Margins { x: 0.03, y: 0.05 };
    let (plot, frame) = open_panel(area, &l.axes, margins, extent, sizes)?;

    let runs: Vec<_> = l
        .curves
        .iter()
        .map(|c| frame.curve_runs(&c.points))
        .collect();
    let pens = draw::curve_pens(&l.curves, &PALETTE, false, sizes);
    let vline_px: Vec<f64> = l.vlines.iter().map(|v| frame.px_x(v.x)).collect();
    let vline_runs: Vec<Vec<(f64, f64)>> = vline_px
        .iter()
        .map(|&x| vec![(x, 0.0), (x, f64::from(frame.h - 1))])
        .filter(|r| frame.contains(r[0]))
        .collect();

    let mut legend = Legend::new(sizes);
    legend.push_curves(&l.curves, &pens);
    let mut placer = Placer::new(frame.bounds());
    let legend_box = if legend.is_empty() {
        None
    } else {
        let mut obstacles: Vec<(f64, f64)> =
            runs.iter().flat_map(|r| draw::samples(r, 4.0)).collect();
        obstacles.extend(draw::samples(&vline_runs, 4.0));
        for m in &l.markers {
            obstacles.extend(std::iter::repeat_n(frame.px((m.x, m.y)), 40));
        }
        let b = legend.place(&frame, &obstacles, sizes.px(8.0));
        placer.reserve(b.grown(2));
        Some(b)
    };

    // Reference-line labels near the top, beside their line, moving down when taken.
    let mut vline_labels = Vec::new();
    for (v, &x) in l.vlines.iter().zip(&vline_px) {
        if v.label.is_empty() || !frame.contains((x, 0.0)) {
            continue;
        }
        let label = Label::new(&v.label, sizes.note);
        let step = label.h() + 3;
        let gap = sizes.px(4.0);
        let candidates: Vec<PxBox> = (0..12)
            .flat_map(|k| {
                let y = gap + k * step;
                [
                    PxBox::at(x.round() as i32 + gap, y, label.w(), label.h()),
                    PxBox::at(x.round() as i32 - gap - label.w(), y, label.w(), label.h()),
                ]
            })
            .collect();
        if let Some(b) = placer.place_best(&candidates) {
            vline_labels.push((label, b));
        }
    }
    let markers = draw::place_markers(&l.markers, &frame, sizes, &mut placer);

    let vline_pen = Pen {
        color: VLINE,
        width: sizes.px(1.5) as u32,
        dashed: true,
        halo: false,
    };
    draw::draw_runs(&plot, &vline_runs, vline_pen, sizes).map_err(&be)?;
    for (r, pen) in runs.iter().zip(&pens) {
        draw::draw_runs(&plot, r, *pen, sizes).map_err(&be)?;
    }
    draw::draw_markers(&plot, &markers, sizes).map_err(&be)?;
    for (label, b) in &vline_labels {
        label
            .draw(&plot, *b, INK, WHITE.mix(0.85), Some(VLINE))
            .map_err(&be)?;
    }
    if let Some(b) = legend_box {
        legend.draw(&plot, b, sizes).map_err(&be)?;
    }
    Ok(())
}
