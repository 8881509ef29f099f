//! The scatter panel: points in series (a colour and a shape each, in the legend), curves
//! over them (a Pareto front), labelled markers and ringed highlights, on linear or log axes.
//!
//! The axes span every finite point, curve point and marker, with a small margin. Labels
//! are placed clear of each other, of the points and of the legend; one with no room is
//! left out rather than drawn over another.

use plotters::prelude::*;

use super::draw::{self, Area, INK, Label, Legend, Pen, Placer, PxBox, Shape, Swatch, backend};
use super::font::Sizes;
use super::layout::{Extent, Margins, open_panel};
use super::lines::PALETTE;
use super::{PlotError, Scatter};

/// Colour of highlight rings and their labels' frames.
const HIGHLIGHT: RGBColor = RGBColor(200, 0, 0);

fn finite(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Why `s` cannot be drawn, if it cannot.
pub(crate) fn check(s: &Scatter) -> Result<(), String> {
    if s.series.is_empty() {
        return Err("there are no series to draw".into());
    }
    for series in &s.series {
        for p in series.points.iter().filter(|p| finite(p)) {
            let m = super::Marker {
                label: series.label.clone(),
                x: p.0,
                y: p.1,
            };
            draw::check_marker(
                &format!("series '{}'", series.label),
                &m,
                s.axes.log_x,
                Some(s.axes.log_y),
            )?;
        }
    }
    for c in &s.curves {
        draw::check_curve(c, s.axes.log_x, s.axes.log_y)?;
    }
    for m in s.markers.iter().chain(&s.highlights) {
        draw::check_marker("marker", m, s.axes.log_x, Some(s.axes.log_y))?;
    }
    if ranges(s).is_none() {
        return Err("no series has a point with finite x and y: there is nothing to draw".into());
    }
    Ok(())
}

/// The data extent over finite series points, curve points and markers; `None` without a
/// finite series point.
fn ranges(s: &Scatter) -> Option<Extent> {
    let mut e = Extent::of(
        s.series
            .iter()
            .flat_map(|c| c.points.iter().copied())
            .filter(finite),
    )?;
    s.curves
        .iter()
        .flat_map(|c| c.points.iter().copied())
        .filter(finite)
        .for_each(|p| e.take(p));
    s.markers
        .iter()
        .chain(&s.highlights)
        .for_each(|m| e.take((m.x, m.y)));
    Some(e)
}

/// Draws a checked scatter panel on `area`.
pub(crate) fn draw(area: &Area, s: &Scatter, sizes: &Sizes) -> Result<(), PlotError> {
    let be = backend(&s.axes.title);
    let extent = ranges(s).expect("a checked chart has a point with finite x and y");
    // Room around the points for their labels.
    let margins = Margins { x: 0.06, y: 0.08 };
    let (plot, frame) = open_panel(area, &s.axes, margins, extent, sizes)?;

    let r = draw::marker_radius(sizes);
    let style = |k: usize| {
        (
            PALETTE[k % PALETTE.len()],
            Shape::ALL[(k / 2 + k) % Shape::ALL.len()],
        )
    };
    let dots: Vec<Vec<(f64, f64)>> = s
        .series
        .iter()
        .map(|c| {
            c.points
                .iter()
                .filter(|p| finite(p))
                .map(|&p| frame.px(p))
                .filter(|&p| frame.contains(p))
                .collect()
        })
        .collect();
    let runs: Vec<_> = s
        .curves
        .iter()
        .map(|c| frame.curve_runs(&c.points))
        .collect();
    let pens: Vec<Pen> = s
        .curves
        .iter()
        .map(|c| Pen {
            color: INK,
            width: sizes.px(1.5) as u32,
            dashed: c.dashed,
            halo: false,
        })
        .collect();

    let mut legend = Legend::new(sizes);
    for (k, c) in s.series.iter().enumerate() {
        let (color, shape) = style(k);
        legend.push(Swatch::Point(color, shape), &c.label);
    }
    legend.push_curves(&s.curves, &pens);
    let mut placer = Placer::new(frame.bounds());
    let mut obstacles: Vec<(f64, f64)> = dots
        .iter()
        .flat_map(|d| d.iter().flat_map(|&p| std::iter::repeat_n(p, 20)))
        .collect();
    obstacles.extend(runs.iter().flat_map(|r| draw::samples(r, 4.0)));
    let legend_box = legend.place_anywhere(&frame, &obstacles, sizes.px(8.0));
    placer.reserve(legend_box.grown(2));
    // Every point is an obstacle to labels.
    let ri = r.ceil() as i32 + 1;
    for &p in dots.iter().flatten() {
        placer.reserve(PxBox::at(
            p.0.round() as i32 - ri,
            p.1.round() as i32 - ri,
            2 * ri,
            2 * ri,
        ));
    }
    // Highlights first: their labels take the best spots.
    let ring = 2.2 * r;
    let mut highlight_labels = Vec::new();
    let highlight_px: Vec<(f64, f64)> = s.highlights.iter().map(|m| frame.px((m.x, m.y))).collect();
    for (m, &p) in s.highlights.iter().zip(&highlight_px) {
        if m.label.is_empty() || !frame.contains(p) {
            continue;
        }
        let label = Label::new(&m.label, sizes.note);
        if let Some(b) = placer.place_best(&label.around(p, ring + 2.0)) {
            highlight_labels.push((label, b));
        }
    }
    let markers = draw::place_markers(&s.markers, &frame, sizes, &mut placer);

    for (r, pen) in runs.iter().zip(&pens) {
        draw::draw_runs(&plot, r, *pen, sizes).map_err(&be)?;
    }
    for (k, d) in dots.iter().enumerate() {
        let (color, shape) = style(k);
        for &p in d {
            draw::draw_point(&plot, p, r * 0.9, color, shape).map_err(&be)?;
        }
    }
    // Marker labels without their dots: the series' own point is the dot.
    for m in &markers {
        if let Some((label, b)) = &m.label {
            label
                .draw(
                    &plot,
                    *b,
                    INK,
                    WHITE.mix(0.85),
                    Some(RGBColor(120, 120, 120)),
                )
                .map_err(&be)?;
        }
    }
    for &p in highlight_px.iter().filter(|&&p| frame.contains(p)) {
        let c = (p.0.round() as i32, p.1.round() as i32);
        plot.draw(&Circle::new(
            c,
            ring.round() as i32,
            HIGHLIGHT.stroke_width(sizes.px(2.5) as u32),
        ))
        .map_err(&be)?;
    }
    for (label, b) in &highlight_labels {
        label
            .draw(&plot, *b, HIGHLIGHT, WHITE.mix(0.9), Some(HIGHLIGHT))
            .map_err(&be)?;
    }
    if !legend.is_empty() {
        legend.draw(&plot, legend_box, sizes).map_err(&be)?;
    }
    Ok(())
}
