//! What every panel shares: the panel itself (title, axes, ticks, grid, tick and axis labels,
//! all by plotters' `ChartBuilder` and mesh), the data-to-pixel frame, and clipped curves.
//!
//! plotters maps a point outside the chart onto pixels outside it without clipping, which
//! would smear a curve that leaves the chart across the frame; curves are therefore clipped
//! here (Liang–Barsky) in pixels before they are drawn.

use plotters::coord::cartesian::Cartesian2d;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::PanelAxes;
use super::axis::Axis;
use super::canvas::{Area, Canvas, DrawError, Sizes, fitted, style, text_width};

/// A chart on a canvas with [`Axis`] coordinates.
pub(crate) type Chart<'a> = ChartContext<'a, Canvas, Cartesian2d<Axis, Axis>>;

/// Text and outlines.
pub(crate) const INK: RGBColor = RGBColor(20, 20, 20);
/// Curve and series colours: Tableau 10, then black and goldenrod.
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

/// Opens a panel on `area` (its title, then axes spanning `x` and `y` with their ticks,
/// labels and, when `grid`, grid lines), leaving `right` extra pixels free at the right.
pub(crate) fn open<'a>(
    area: &'a Area,
    axes: &PanelAxes,
    (x, y): (Axis, Axis),
    sizes: &Sizes,
    (right, grid): (i32, bool),
) -> Result<(Chart<'a>, Frame), DrawError> {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let (tick, gap, label) = (sizes.px(5.0), sizes.px(5.0), sizes.label.ceil() as i32);
    let (top, left, right) = (sizes.px(10.0), sizes.px(8.0), sizes.px(18.0) + right);
    let title = fitted(&axes.title, sizes.title, w - 2 * left);
    // The title centred over the whole panel (a heatmap's colour bar included).
    let (body, caption) = match axes.title.is_empty() {
        true => (area.clone(), 0),
        false => (
            area.titled(&axes.title, style(title, INK))?,
            title.ceil() as i32 + 10,
        ),
    };
    let x_area = 2 * tick + sizes.tick.ceil() as i32 + gap + label;
    let ny = ((f64::from(h - top - caption - x_area) / (3.2 * sizes.tick)) as usize).clamp(2, 10);
    let widest = |axis: &Axis, n: usize| {
        let ticks = axis.major_ticks(n);
        let w = ticks
            .iter()
            .map(|&v| text_width(&axis.label(v), sizes.tick));
        (w.max().unwrap_or(0), ticks)
    };
    let y_area = 2 * tick + widest(&y, ny).0 + 2 * gap + label;
    let plot_w = f64::from(w - left - y_area - right);
    let mut nx = ((plot_w / (5.0 * sizes.tick)) as usize).clamp(2, 12);
    // Fewer ticks until their labels have room between them.
    while nx > 2 {
        let (widest, ticks) = widest(&x, nx);
        let spacing = match ticks.as_slice() {
            [a, b, ..] => plot_w * (x.frac(*b) - x.frac(*a)).abs(),
            _ => f64::INFINITY,
        };
        if spacing >= f64::from(widest) + 2.0 * sizes.tick {
            break;
        }
        nx -= 1;
    }
    let mut chart = ChartBuilder::on(&body)
        .margin_top(top)
        .margin_left(left)
        .margin_right(right)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x, y)?;
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(nx)
        .y_labels(ny)
        .x_desc(axes.x_label.as_str())
        .y_desc(axes.y_label.as_str())
        .label_style(style(sizes.tick, INK))
        .axis_desc_style(style(sizes.label, INK))
        .axis_style(INK.stroke_width(1))
        .set_all_tick_mark_size(tick)
        .bold_line_style(RGBColor(200, 200, 200).stroke_width(1))
        .light_line_style(RGBColor(236, 236, 236).stroke_width(1))
        .max_light_lines(9);
    if !grid {
        mesh.disable_mesh();
    }
    mesh.draw()?;
    let (base, lo, hi) = (
        chart.plotting_area().get_base_pixel(),
        chart.backend_coord(&(x.lo, y.lo)),
        chart.backend_coord(&(x.hi, y.hi)),
    );
    let (x_px, y_px) = (
        (lo.0 - base.0, hi.0 - base.0),
        (lo.1 - base.1, hi.1 - base.1),
    );
    Ok((chart, Frame { x, y, x_px, y_px }))
}

/// Maps data to pixels from the plotting area's top-left corner, as plotters maps its ticks:
/// `x_px` and `y_px` are the pixels of each axis' low and high ends.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub x: Axis,
    pub y: Axis,
    x_px: (i32, i32),
    y_px: (i32, i32),
}

impl Frame {
    /// Pixel position of a data point.
    pub fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (self.x.px(x, self.x_px), self.y.px(y, self.y_px))
    }

    /// The plotting area, pixels.
    pub fn bounds(&self) -> PxBox {
        [self.x_px.0, self.y_px.1, self.x_px.1 + 1, self.y_px.0 + 1]
    }

    /// Whether a pixel point is inside the plotting area.
    pub fn contains(&self, p: (f64, f64)) -> bool {
        holds(&self.bounds(), p)
    }

    /// A curve in pixels, broken at non-finite points and clipped to the plotting area.
    pub fn runs(&self, points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let [x0, y0, x1, y1] = self.bounds().map(f64::from);
        let parts = points.split(|(x, y)| !(x.is_finite() && y.is_finite()));
        let pixels = parts.map(|run| run.iter().map(|&p| self.px(p)).collect::<Vec<_>>());
        pixels
            .flat_map(|run| clip(&run, (x0, y0, x1 - 1.0, y1 - 1.0)))
            .collect()
    }
}

/// The parts of a polyline inside `(x0, y0, x1, y1)`, in order (Liang–Barsky per segment);
/// a lone point inside stays a one-point run.
fn clip(points: &[(f64, f64)], (x0, y0, x1, y1): (f64, f64, f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let inside = |(x, y): (f64, f64)| x >= x0 && x <= x1 && y >= y0 && y <= y1;
    if let [p] = points {
        return if inside(*p) { vec![vec![*p]] } else { vec![] };
    }
    let (mut out, mut current) = (Vec::new(), Vec::new());
    let mut end = |current: &mut Vec<(f64, f64)>| {
        let run = std::mem::take(current);
        out.extend((run.len() > 1).then_some(run));
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1, mut visible) = (0.0f64, 1.0f64, true);
        for (p, q) in [
            (-dx, a.0 - x0),
            (dx, x1 - a.0),
            (-dy, a.1 - y0),
            (dy, y1 - a.1),
        ] {
            if p == 0.0 {
                visible &= q >= 0.0;
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        // A segment that only grazes a corner (t0 = t1) draws nothing.
        if !visible || t0 >= t1 {
            end(&mut current);
            continue;
        }
        let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
        if current.is_empty() || t0 > 0.0 {
            end(&mut current);
            current.push(at(t0));
        }
        current.push(at(t1));
        if t1 < 1.0 {
            end(&mut current);
        }
    }
    end(&mut current);
    out
}

/// A box in pixels: left, top, right, bottom (the last two exclusive).
pub(crate) type PxBox = [i32; 4];

/// The box at `(x, y)` of `w` × `h`.
pub(crate) fn at(x: i32, y: i32, w: i32, h: i32) -> PxBox {
    [x, y, x + w, y + h]
}

/// The box grown by `d` on every side.
pub(crate) fn grown(b: PxBox, d: i32) -> PxBox {
    [b[0] - d, b[1] - d, b[2] + d, b[3] + d]
}

pub(crate) fn holds(b: &PxBox, (x, y): (f64, f64)) -> bool {
    let [x0, y0, x1, y1] = b.map(f64::from);
    x >= x0 && x < x1 && y >= y0 && y < y1
}

/// How a curve is drawn: its colour, width in pixels, dashed or solid, and whether a dark,
/// wider line goes under it (so that it reads over a coloured field).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pen {
    pub color: RGBColor,
    pub width: u32,
    pub dashed: bool,
    pub halo: bool,
}

/// The dark line under a haloed pen.
pub(crate) const HALO: RGBAColor = RGBAColor(0, 0, 0, 0.55);

impl Pen {
    /// Strokes pixel runs (from [`Frame::runs`]), dashed 9 on, 6 off.
    pub fn stroke(
        &self,
        area: &Area,
        runs: &[Vec<(f64, f64)>],
        sizes: &Sizes,
    ) -> Result<(), DrawError> {
        let layers = [
            (self.halo, HALO, self.width + 2),
            (true, self.color.to_rgba(), self.width),
        ];
        for (_, color, stroke_width) in layers.into_iter().filter(|l| l.0) {
            let style = ShapeStyle {
                color,
                filled: false,
                stroke_width,
            };
            for run in runs.iter().filter(|r| r.len() > 1) {
                let pts = run
                    .iter()
                    .map(|&(x, y)| (x.round() as i32, y.round() as i32));
                if self.dashed {
                    let (on, off) = (sizes.px(9.0), sizes.px(6.0));
                    area.draw(&DashedPathElement::new(pts, on, off, style))?;
                } else {
                    area.draw(&PathElement::new(pts.collect::<Vec<_>>(), style))?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_inside_and_splits_at_exits() {
        let rect = (0.0, 0.0, 10.0, 10.0);
        // In, out through the right edge, back in through the top.
        let runs = clip(&[(5.0, 5.0), (15.0, 5.0), (5.0, -5.0), (5.0, 2.0)], rect);
        assert_eq!(
            runs,
            [vec![(5.0, 5.0), (10.0, 5.0)], vec![(5.0, 0.0), (5.0, 2.0)]]
        );
        // Out through the bottom and back in: two pieces.
        let runs = clip(&[(2.0, 2.0), (2.0, 20.0), (8.0, 20.0), (8.0, 2.0)], rect);
        assert_eq!(
            runs,
            [vec![(2.0, 2.0), (2.0, 10.0)], vec![(8.0, 10.0), (8.0, 2.0)]]
        );
        // A segment crossing the whole box is cut at both ends.
        let across = clip(&[(-5.0, 5.0), (15.0, 5.0)], rect);
        assert_eq!(across, [vec![(0.0, 5.0), (10.0, 5.0)]]);
        assert!(clip(&[(20.0, 20.0), (30.0, 30.0)], rect).is_empty());
        assert_eq!(clip(&[(1.0, 1.0)], rect), [vec![(1.0, 1.0)]]);
    }
}
