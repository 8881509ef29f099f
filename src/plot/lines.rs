//! The line and scatter panels: curves y(x) in distinct colours with a legend, dashed
//! vertical reference lines and labelled markers; or points in series (a colour and a shape
//! each) with curves over them (a Pareto front), labelled markers and ringed highlights.
//!
//! The axes span every finite point, curve point, marker and reference line, with a margin
//! (wider for scatter points, whose labels need room around them).

use super::axis::Axis;
use super::canvas::{Area, DrawError, Sizes};
use super::overlay::{Overlays, Placer};
use super::panel::{self, INK, PALETTE, Pen};
use super::{Lines, PanelAxes, Scatter, check};

/// Why `l` cannot be drawn, if it cannot.
pub(crate) fn check_lines(l: &Lines) -> Result<(), String> {
    if l.curves.is_empty() {
        return Err("there are no curves to draw".into());
    }
    let (lx, ly) = (l.axes.log_x, l.axes.log_y);
    l.curves.iter().try_for_each(|c| check::curve(c, lx, ly))?;
    l.markers
        .iter()
        .try_for_each(|m| check::marker("marker", m, lx, Some(ly)))?;
    l.vlines
        .iter()
        .try_for_each(|v| check::marker("vertical line", v, lx, None))?;
    if lines_extent(l).is_none() {
        return Err("no curve has a point with finite x and y: there is nothing to draw".into());
    }
    Ok(())
}

/// Why `s` cannot be drawn, if it cannot.
pub(crate) fn check_scatter(s: &Scatter) -> Result<(), String> {
    if s.series.is_empty() {
        return Err("there are no series to draw".into());
    }
    let (lx, ly) = (s.axes.log_x, s.axes.log_y);
    for series in &s.series {
        let what = format!("series '{}'", series.label);
        for &(x, y) in series.points.iter().filter(|p| finite(**p)) {
            let m = super::Marker::new(series.label.clone(), x, y);
            check::marker(&what, &m, lx, Some(ly))?;
        }
    }
    s.curves.iter().try_for_each(|c| check::curve(c, lx, ly))?;
    for m in s.markers.iter().chain(&s.highlights) {
        check::marker("marker", m, lx, Some(ly))?;
    }
    if scatter_extent(s).is_none() {
        return Err("no series has a point with finite x and y: there is nothing to draw".into());
    }
    Ok(())
}

fn finite((x, y): (f64, f64)) -> bool {
    x.is_finite() && y.is_finite()
}

/// The extent (x0, x1, y0, y1) of finite `points`, `None` without one.
fn extent(points: impl IntoIterator<Item = (f64, f64)>) -> Option<[f64; 4]> {
    points
        .into_iter()
        .filter(|&p| finite(p))
        .fold(None, |e, (x, y)| {
            let [x0, x1, y0, y1] = e.unwrap_or([x, x, y, y]);
            Some([x0.min(x), x1.max(x), y0.min(y), y1.max(y)])
        })
}

fn lines_extent(l: &Lines) -> Option<[f64; 4]> {
    let [x0, x1, y0, y1] = extent(l.curves.iter().flat_map(|c| c.points.iter().copied()))?;
    let e = extent(
        l.markers
            .iter()
            .map(|m| (m.x, m.y))
            .chain([(x0, y0), (x1, y1)]),
    )?;
    let xs = l.vlines.iter().map(|v| v.x);
    Some([
        xs.clone().fold(e[0], f64::min),
        xs.fold(e[1], f64::max),
        e[2],
        e[3],
    ])
}

fn scatter_extent(s: &Scatter) -> Option<[f64; 4]> {
    extent(s.series.iter().flat_map(|c| c.points.iter().copied()))?;
    let curves = s.curves.iter().flat_map(|c| c.points.iter().copied());
    let marks = s.markers.iter().chain(&s.highlights).map(|m| (m.x, m.y));
    extent(
        s.series
            .iter()
            .flat_map(|c| c.points.iter().copied())
            .chain(curves)
            .chain(marks),
    )
}

/// The padded axes over `[x0, x1, y0, y1]`.
fn axes_over([x0, x1, y0, y1]: [f64; 4], axes: &PanelAxes, (px, py): (f64, f64)) -> (Axis, Axis) {
    (
        Axis::padded(x0, x1, axes.log_x, px),
        Axis::padded(y0, y1, axes.log_y, py),
    )
}

/// Draws a checked line chart on `area`.
pub(crate) fn draw_lines(area: &Area, l: &Lines, sizes: &Sizes) -> Result<(), DrawError> {
    let extent = lines_extent(l).expect("a checked chart has a finite point");
    let (mut chart, frame) = panel::open(
        area,
        &l.axes,
        axes_over(extent, &l.axes, (0.03, 0.05)),
        sizes,
        (0, true),
    )?;
    let colours = PALETTE.iter().cycle();
    let overlays = Overlays {
        curves: l
            .curves
            .iter()
            .zip(colours)
            .map(|(c, &colour)| (c, Pen::of(c, colour, false, sizes)))
            .collect(),
        vlines: &l.vlines,
        markers: &l.markers,
        ..Overlays::default()
    };
    let placed = overlays.place(&frame, &mut Placer::new(frame.bounds()), sizes);
    placed.draw(&mut chart, &overlays, sizes)
}

/// Draws a checked scatter panel on `area`.
pub(crate) fn draw_scatter(area: &Area, s: &Scatter, sizes: &Sizes) -> Result<(), DrawError> {
    let extent = scatter_extent(s).expect("a checked chart has a finite point");
    let (mut chart, frame) = panel::open(
        area,
        &s.axes,
        axes_over(extent, &s.axes, (0.06, 0.08)),
        sizes,
        (0, true),
    )?;
    let pen = |c: &super::Curve| Pen {
        width: sizes.px(1.5) as u32,
        ..Pen::of(c, INK, false, sizes)
    };
    let overlays = Overlays {
        curves: s.curves.iter().map(|c| (c, pen(c))).collect(),
        series: &s.series,
        markers: &s.markers,
        highlights: &s.highlights,
        ..Overlays::default()
    };
    let placed = overlays.place(&frame, &mut Placer::new(frame.bounds()), sizes);
    placed.draw(&mut chart, &overlays, sizes)
}
