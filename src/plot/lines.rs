//! The line and scatter panels: curves y(x) in distinct colours with a legend, dashed
//! vertical reference lines and labelled markers; or points in series (a colour and a shape
//! each) with black curves over them (a Pareto front), labelled markers and ringed
//! highlights. The axes span every finite point, curve point, marker and reference line,
//! with a margin (wider for scatter points, whose labels need room around them).

use super::axis::Axis;
use super::canvas::{Area, DrawError, Sizes};
use super::overlay::Overlays;
use super::panel::{self, INK, PALETTE, Pen};
use super::{Curve, Lines, Marker, PanelAxes, Scatter, Series, check};

/// What a line or a scatter panel draws.
struct Parts<'p> {
    axes: &'p PanelAxes,
    series: &'p [Series],
    curves: &'p [Curve],
    vlines: &'p [Marker],
    markers: &'p [Marker],
    highlights: &'p [Marker],
}

impl<'p> From<&'p Lines> for Parts<'p> {
    fn from(l: &'p Lines) -> Parts<'p> {
        let (axes, curves, vlines, markers) =
            (&l.axes, &l.curves[..], &l.vlines[..], &l.markers[..]);
        Parts {
            axes,
            series: &[],
            curves,
            vlines,
            markers,
            highlights: &[],
        }
    }
}

impl<'p> From<&'p Scatter> for Parts<'p> {
    fn from(s: &'p Scatter) -> Parts<'p> {
        let (axes, series, curves) = (&s.axes, &s.series[..], &s.curves[..]);
        let (markers, highlights) = (&s.markers[..], &s.highlights[..]);
        Parts {
            axes,
            series,
            curves,
            vlines: &[],
            markers,
            highlights,
        }
    }
}

impl<'p> Parts<'p> {
    /// Why the panel cannot be drawn, if it cannot.
    fn check(&self) -> Result<(), String> {
        let (lx, ly) = (self.axes.log_x, self.axes.log_y);
        for s in self.series {
            let mut finite = s
                .points
                .iter()
                .filter(|(x, y)| x.is_finite() && y.is_finite());
            let what = format!("series '{}'", s.label);
            finite.try_for_each(|&(x, y)| {
                check::marker(&what, &Marker::new(&s.label, x, y), lx, Some(ly))
            })?;
        }
        self.curves
            .iter()
            .try_for_each(|c| check::curve(c, lx, ly))?;
        let markers = self
            .markers
            .iter()
            .chain(self.highlights)
            .map(|m| ("marker", m, Some(ly)));
        let vlines = self.vlines.iter().map(|v| ("vertical line", v, None));
        markers
            .chain(vlines)
            .try_for_each(|(what, m, ly)| check::marker(what, m, lx, ly))?;
        self.extent().map(|_| ())
    }

    /// The padded axes over every finite point, markers and reference lines included.
    fn extent(&self) -> Result<(Axis, Axis), String> {
        let (pad, drawn) = match self.series.is_empty() {
            true => (
                (0.03, 0.05),
                self.curves
                    .iter()
                    .map(|c| &c.points[..])
                    .collect::<Vec<_>>(),
            ),
            false => (
                (0.06, 0.08),
                self.series.iter().map(|s| &s.points[..]).collect(),
            ),
        };
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        // Reference lines at the drawn points' first y: they widen x only.
        let Some(&(_, y)) = drawn.iter().flat_map(|p| p.iter()).find(finite) else {
            let what = if self.series.is_empty() {
                "curve"
            } else {
                "series"
            };
            return Err(format!(
                "no {what} has a point with finite x and y: there is nothing to draw"
            ));
        };
        let curves = self.curves.iter().flat_map(|c| c.points.iter().copied());
        let series = self.series.iter().flat_map(|s| s.points.iter().copied());
        let marks = self
            .markers
            .iter()
            .chain(self.highlights)
            .map(|m| (m.x, m.y));
        let all = curves
            .chain(series)
            .chain(marks)
            .chain(self.vlines.iter().map(|v| (v.x, y)));
        let span = |(lo, hi): (f64, f64), v: f64| (lo.min(v), hi.max(v));
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        let (x, y) = all
            .filter(|p| finite(&p))
            .fold((empty, empty), |(x, y), p| (span(x, p.0), span(y, p.1)));
        let (log_x, log_y) = (self.axes.log_x, self.axes.log_y);
        Ok((
            Axis::padded(x.0, x.1, log_x, pad.0),
            Axis::padded(y.0, y.1, log_y, pad.1),
        ))
    }

    /// Draws the checked panel on `area`: curves in the palette on a line chart, black and
    /// thinner over scatter points.
    fn draw(&self, area: &Area, sizes: &Sizes) -> Result<(), DrawError> {
        let axes = self.extent().expect("a checked chart has a point");
        let (mut chart, frame) = panel::open(area, self.axes, axes, sizes, (0, true))?;
        let scatter = !self.series.is_empty();
        let width = sizes.px(if scatter { 1.5 } else { 2.0 }) as u32;
        let pens = self.curves.iter().zip(PALETTE.iter().cycle());
        let pen = |(c, &colour): (&'p Curve, _)| {
            let color = if scatter { INK } else { colour };
            (
                c,
                Pen {
                    color,
                    width,
                    dashed: c.dashed,
                    halo: false,
                },
            )
        };
        let overlays = Overlays {
            curves: pens.map(pen).collect(),
            series: self.series,
            vlines: self.vlines,
            markers: self.markers,
            highlights: self.highlights,
            extra: Vec::new(),
        };
        overlays.draw(&mut chart, &frame, sizes, |_, _| Ok(()))
    }
}

/// Why `l` cannot be drawn, if it cannot.
pub(crate) fn check_lines(l: &Lines) -> Result<(), String> {
    if l.curves.is_empty() {
        return Err("there are no curves to draw".into());
    }
    Parts::from(l).check()
}

/// Why `s` cannot be drawn, if it cannot.
pub(crate) fn check_scatter(s: &Scatter) -> Result<(), String> {
    if s.series.is_empty() {
        return Err("there are no series to draw".into());
    }
    Parts::from(s).check()
}

/// Draws a checked line chart on `area`.
pub(crate) fn draw_lines(area: &Area, l: &Lines, sizes: &Sizes) -> Result<(), DrawError> {
    Parts::from(l).draw(area, sizes)
}

/// Draws a checked scatter panel on `area`.
pub(crate) fn draw_scatter(area: &Area, s: &Scatter, sizes: &Sizes) -> Result<(), DrawError> {
    Parts::from(s).draw(area, sizes)
}
