//! What every panel shares: the panel itself (title, axis lines, ticks, grid, tick labels
//! and axis labels, all by plotters' `ChartBuilder` and mesh), the data-to-pixel frame,
//! clipped curves (solid or dashed), scatter points, and the overlays placed so that their
//! labels stay clear of each other: reference lines, markers, highlights and the legend
//! (plotters' series labels, at the spot that covers the least data).
//!
//! plotters maps a point outside the chart onto pixels outside it without clipping, which
//! would smear a curve that leaves the chart across the frame; curves are therefore clipped
//! here (Liang–Barsky) in pixels before they are drawn.

use plotters::coord::cartesian::Cartesian2d;
use plotters::element::{DashedPathElement, Drawable, PointCollection};
use plotters::prelude::*;

use super::axis::Axis;
use super::canvas::{Area, Canvas, DrawError, Sizes, fitted, style, text_width};
use super::{Curve, Marker, PanelAxes, Series};

/// A chart on a canvas with [`Axis`] coordinates.
pub(crate) type Chart<'a, 'b> = ChartContext<'a, Canvas<'b>, Cartesian2d<Axis, Axis>>;

/// Text and outlines.
pub(crate) const INK: RGBColor = RGBColor(20, 20, 20);
/// Cells without a value.
pub(crate) const MISSING: RGBColor = RGBColor(210, 210, 210);
/// Label frames.
const FRAME: RGBColor = RGBColor(120, 120, 120);
/// Reference lines.
const VLINE: RGBColor = RGBColor(70, 70, 70);
/// Highlight rings and their labels.
const HIGHLIGHT: RGBColor = RGBColor(200, 0, 0);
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
pub(crate) fn open<'a, 'b>(
    area: &'a Area<'b>,
    axes: &PanelAxes,
    (x, y): (Axis, Axis),
    sizes: &Sizes,
    (right, grid): (i32, bool),
) -> Result<(Chart<'a, 'b>, Frame), DrawError> {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let (tick, gap) = (sizes.px(5.0), sizes.px(5.0));
    let (top, left, right) = (sizes.px(10.0), sizes.px(8.0), sizes.px(18.0) + right);
    let title = fitted(&axes.title, sizes.title, w - 2 * left);
    let caption = if axes.title.is_empty() {
        0
    } else {
        title.ceil() as i32 + 10
    };
    // The title centred over the whole panel (a heatmap's colour bar included).
    let body = match axes.title.is_empty() {
        true => area.clone(),
        false => area.titled(&axes.title, style(title, INK))?,
    };
    let x_area = 2 * tick + sizes.tick.ceil() as i32 + gap + sizes.label.ceil() as i32;
    let plot_h = h - top - caption - x_area;
    let ny = ((f64::from(plot_h) / (3.2 * sizes.tick)) as usize).clamp(2, 10);
    let widest = |axis: &Axis, n: usize| {
        let ticks = axis.major_ticks(n);
        let w = ticks
            .iter()
            .map(|&v| text_width(&axis.label(v), sizes.tick))
            .max();
        (ticks, w.unwrap_or(0))
    };
    let y_area = 2 * tick + widest(&y, ny).1 + 2 * gap + sizes.label.ceil() as i32;
    let plot_w = w - left - y_area - right;
    let mut nx = ((f64::from(plot_w) / (5.0 * sizes.tick)) as usize).clamp(2, 12);
    // Fewer ticks until their labels have room between them.
    while nx > 2 {
        let (ticks, widest) = widest(&x, nx);
        let spacing = match ticks.as_slice() {
            [a, b, ..] => f64::from(plot_w) * (x.frac(*b) - x.frac(*a)).abs(),
            _ => f64::INFINITY,
        };
        if spacing >= f64::from(widest) + 2.0 * sizes.tick {
            break;
        }
        nx -= 1;
    }
    let mut builder = ChartBuilder::on(&body);
    builder
        .margin_top(top)
        .margin_left(left)
        .margin_right(right)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area);
    let mut chart = builder.build_cartesian_2d(x, y)?;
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
    let frame = Frame::of(&chart, x, y);
    Ok((chart, frame))
}

/// Maps data to canvas pixels as plotters maps its ticks.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Pixel x of the axis' low and high ends.
    x_px: (i32, i32),
    /// Pixel y of the axis' low and high ends.
    y_px: (i32, i32),
}

impl Frame {
    /// The frame of `chart`, in pixels from its plotting area's top-left corner.
    fn of(chart: &Chart, x: Axis, y: Axis) -> Frame {
        let (bx, by) = chart.plotting_area().get_base_pixel();
        let lo = chart.backend_coord(&(x.lo(), y.lo()));
        let hi = chart.backend_coord(&(x.hi(), y.hi()));
        Frame {
            x,
            y,
            x_px: (lo.0 - bx, hi.0 - bx),
            y_px: (lo.1 - by, hi.1 - by),
        }
    }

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
        let rect = (x0, y0, x1 - 1.0, y1 - 1.0);
        points
            .split(|(x, y)| !(x.is_finite() && y.is_finite()))
            .filter(|run| !run.is_empty())
            .flat_map(|run| clip(&run.iter().map(|&p| self.px(p)).collect::<Vec<_>>(), rect))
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
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut visible = true;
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
            out.extend((current.len() > 1).then(|| std::mem::take(&mut current)));
            current.clear();
            continue;
        }
        let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
        if current.is_empty() || t0 > 0.0 {
            out.extend((current.len() > 1).then(|| std::mem::take(&mut current)));
            current = vec![at(t0)];
        }
        current.push(at(t1));
        if t1 < 1.0 {
            out.push(std::mem::take(&mut current));
        }
    }
    out.extend((current.len() > 1).then_some(current));
    out
}

/// How a curve is drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pen {
    /// Line colour.
    pub color: RGBColor,
    /// Width, pixels.
    pub width: u32,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// A dark, wider line under it, so that it reads over a coloured field.
    pub halo: bool,
}

impl Pen {
    /// A 2 px pen in `color`, dashed when the curve is.
    pub fn of(curve: &Curve, color: RGBColor, halo: bool, sizes: &Sizes) -> Pen {
        Pen {
            color,
            width: sizes.px(2.0) as u32,
            dashed: curve.dashed,
            halo,
        }
    }

    /// Strokes pixel runs (from [`Frame::runs`]).
    pub fn stroke(
        &self,
        area: &Area,
        runs: &[Vec<(f64, f64)>],
        sizes: &Sizes,
    ) -> Result<(), DrawError> {
        let layers = [
            (self.halo, RGBColor(0, 0, 0).mix(0.55), self.width + 2),
            (true, self.color.to_rgba(), self.width),
        ];
        for (_, color, width) in layers.into_iter().filter(|l| l.0) {
            let style = ShapeStyle {
                color,
                filled: false,
                stroke_width: width,
            };
            for run in runs.iter().filter(|r| r.len() > 1) {
                let pts = run
                    .iter()
                    .map(|&(x, y)| (x.round() as i32, y.round() as i32));
                if self.dashed {
                    let (on_px, off_px) = (sizes.px(9.0), sizes.px(6.0));
                    area.draw(&DashedPathElement::new(pts, on_px, off_px, style))?;
                } else {
                    area.draw(&PathElement::new(pts.collect::<Vec<_>>(), style))?;
                }
            }
        }
        Ok(())
    }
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

fn holds(b: &PxBox, (x, y): (f64, f64)) -> bool {
    let [x0, y0, x1, y1] = b.map(f64::from);
    x >= x0 && x < x1 && y >= y0 && y < y1
}

/// Label boxes inside a plotting area, kept from covering each other.
#[derive(Debug, Clone)]
pub(crate) struct Placer {
    bounds: PxBox,
    taken: Vec<PxBox>,
}

impl Placer {
    /// An empty placer for the area `bounds`.
    pub fn new(bounds: PxBox) -> Placer {
        Placer {
            bounds,
            taken: Vec::new(),
        }
    }

    /// Marks a box as taken.
    pub fn reserve(&mut self, b: PxBox) {
        self.taken.push(b);
    }

    /// The pixels `b` shares with the boxes taken.
    fn cost(&self, b: &PxBox) -> i64 {
        let overlap = |t: &PxBox| {
            let w = (b[2].min(t[2]) - b[0].max(t[0])).max(0);
            i64::from(w) * i64::from((b[3].min(t[3]) - b[1].max(t[1])).max(0))
        };
        self.taken.iter().map(overlap).sum()
    }

    /// The candidate inside the area that overlaps least (the first on ties), or with
    /// `free`, the first that overlaps nothing; reserved.
    pub fn place(&mut self, candidates: &[PxBox], free: bool) -> Option<PxBox> {
        let o = self.bounds;
        let inside = candidates
            .iter()
            .filter(|c| c[0] >= o[0] && c[1] >= o[1] && c[2] <= o[2] && c[3] <= o[3]);
        let best = if free {
            inside.clone().find(|c| self.cost(c) == 0)
        } else {
            inside.min_by_key(|c| self.cost(c))
        }
        .copied();
        best.inspect(|b| self.reserve(*b))
    }
}

/// A one-line text label on a box.
#[derive(Debug, Clone)]
pub(crate) struct Label {
    /// The text.
    pub text: String,
    /// Font size, pixels.
    pub size: f64,
}

impl Label {
    pub fn new(text: &str, size: f64) -> Label {
        Label {
            text: text.to_string(),
            size,
        }
    }

    fn pad(&self) -> i32 {
        (self.size * 0.2).round().max(2.0) as i32
    }

    /// Box width, pixels.
    pub fn w(&self) -> i32 {
        text_width(&self.text, self.size) + 2 * self.pad()
    }

    /// Box height, pixels.
    pub fn h(&self) -> i32 {
        self.size.ceil() as i32 + 2 * self.pad() - (self.size * 0.2) as i32
    }

    /// The box centred on a pixel point.
    pub fn centred(&self, (x, y): (f64, f64)) -> PxBox {
        let (w, h) = (self.w(), self.h());
        at(
            (x - f64::from(w) / 2.0).round() as i32,
            (y - f64::from(h) / 2.0).round() as i32,
            w,
            h,
        )
    }

    /// Candidate boxes around a point of radius `r`: right, left, above, below, then the
    /// four diagonals.
    pub fn around(&self, (x, y): (f64, f64), r: f64) -> Vec<PxBox> {
        let (w, h) = (f64::from(self.w()), f64::from(self.h()));
        let (g, d) = (r + 3.0, (r + 3.0) * 0.7);
        [
            (x + g, y - h / 2.0),
            (x - g - w, y - h / 2.0),
            (x - w / 2.0, y - g - h),
            (x - w / 2.0, y + g),
            (x + d, y - d - h),
            (x + d, y + d),
            (x - d - w, y - d - h),
            (x - d - w, y + d),
        ]
        .iter()
        .map(|&(bx, by)| at(bx.round() as i32, by.round() as i32, self.w(), self.h()))
        .collect()
    }

    /// Draws the label in `b`: `fg` text on a `bg` box, framed in `border` if given.
    pub fn draw(
        &self,
        area: &Area,
        b: PxBox,
        fg: RGBColor,
        bg: RGBAColor,
        border: Option<RGBColor>,
    ) -> Result<(), DrawError> {
        let [x0, y0, x1, y1] = b;
        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], bg.filled()))?;
        if let Some(c) = border {
            area.draw(&Rectangle::new(
                [(x0, y0), (x1 - 1, y1 - 1)],
                c.stroke_width(1),
            ))?;
        }
        let top = y0 + self.pad() - (self.size * 0.1) as i32;
        let text = Text::new(
            self.text.clone(),
            (x0 + self.pad(), top),
            style(self.size, fg),
        );
        area.draw(&text)
    }
}

/// The shape of a scatter point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    Circle,
    Square,
    Triangle,
    Diamond,
}

impl Shape {
    /// The colour and shape of series `k`.
    pub fn of_series(k: usize) -> (RGBColor, Shape) {
        const ALL: [Shape; 4] = [
            Shape::Circle,
            Shape::Square,
            Shape::Triangle,
            Shape::Diamond,
        ];
        (PALETTE[k % PALETTE.len()], ALL[(k / 2 + k) % ALL.len()])
    }

    /// The shape's outline of size `r` at `(x, y)`.
    fn outline(self, (x, y): (f64, f64), r: f64) -> Vec<(i32, i32)> {
        let pts: Vec<(f64, f64)> = match self {
            Shape::Circle => (0..24)
                .map(|k| f64::from(k) * std::f64::consts::TAU / 24.0)
                .map(|a| (x + r * a.cos(), y + r * a.sin()))
                .collect(),
            Shape::Square => {
                let h = r * 0.85;
                vec![
                    (x - h, y - h),
                    (x + h, y - h),
                    (x + h, y + h),
                    (x - h, y + h),
                ]
            }
            Shape::Triangle => vec![
                (x, y - 1.15 * r),
                (x + r, y + 0.75 * r),
                (x - r, y + 0.75 * r),
            ],
            Shape::Diamond => vec![(x, y - 1.2 * r), (x + r, y), (x, y + 1.2 * r), (x - r, y)],
        };
        pts.into_iter()
            .map(|(a, b)| (a.round() as i32, b.round() as i32))
            .collect()
    }

    /// The point filled in `color` with a white rim, so that overlapping points stay apart.
    fn element(self, at: (f64, f64), r: f64, color: RGBColor) -> [Polygon<(i32, i32)>; 2] {
        [
            Polygon::new(self.outline(at, r + 1.5), WHITE.filled()),
            Polygon::new(self.outline(at, r), color.filled()),
        ]
    }
}

/// A legend row's picture.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    Line(Pen),
    Fill(RGBColor),
    Point(RGBColor, Shape),
}

/// A legend row's picture, `w` × `h` pixels from the row's left end at `at`, as a plotters
/// element (plotters' composed elements cannot be boxed over a borrowed canvas).
struct SwatchMark {
    at: (i32, i32),
    swatch: Swatch,
    w: i32,
    h: i32,
}

impl<'a> PointCollection<'a, (i32, i32)> for &'a SwatchMark {
    type Point = &'a (i32, i32);
    type IntoIter = std::iter::Once<&'a (i32, i32)>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for SwatchMark {
    fn draw<I: Iterator<Item = (i32, i32)>>(
        &self,
        mut at: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), plotters_backend::DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = at.next() else {
            return Ok(());
        };
        let (w, h) = (self.w, self.h);
        match self.swatch {
            Swatch::Line(pen) => {
                // Three dashes of the curves' 9-on, 6-off pattern, or one line.
                let dashes: Vec<(i32, i32)> = if pen.dashed {
                    (0..3)
                        .map(|k| (x + k * w * 15 / 39, x + (k * 15 + 9) * w / 39))
                        .collect()
                } else {
                    vec![(x, x + w)]
                };
                let halo = RGBColor(0, 0, 0).mix(0.55).stroke_width(pen.width + 2);
                let line = pen.color.stroke_width(pen.width);
                for style in [pen.halo.then_some(halo), Some(line)].into_iter().flatten() {
                    for &(a, b) in &dashes {
                        backend.draw_path([(a, y), (b, y)], &style)?;
                    }
                }
                Ok(())
            }
            Swatch::Fill(color) => {
                let (a, b) = ((x + w / 4, y - h / 2), (x + 3 * w / 4, y + h / 2));
                backend.draw_rect(a, b, &color.filled(), true)?;
                backend.draw_rect(a, b, &FRAME.stroke_width(1), false)
            }
            Swatch::Point(color, shape) => {
                let at = (f64::from(x + w / 2), f64::from(y));
                for (r, c) in [(1.5, WHITE), (0.0, color)] {
                    let outline = shape.outline(at, f64::from(h) * 0.65 + r);
                    backend.fill_polygon(outline, &c.filled())?;
                }
                Ok(())
            }
        }
    }
}

/// Everything drawn over a panel's data, placed before any of it is drawn.
#[derive(Default)]
pub(crate) struct Overlays<'p> {
    /// Curves and their pens.
    pub curves: Vec<(&'p Curve, Pen)>,
    /// Scatter series.
    pub series: &'p [Series],
    /// Labelled vertical reference lines.
    pub vlines: &'p [Marker],
    /// Labelled points (without a dot of their own when `series` is not empty: the series'
    /// point is the dot).
    pub markers: &'p [Marker],
    /// Ringed, labelled points.
    pub highlights: &'p [Marker],
    /// Extra legend rows (the heatmap's missing-value swatch).
    pub extra: Vec<(Swatch, &'p str)>,
}

/// Overlays with every position in pixels and every label's box chosen.
pub(crate) struct Placed {
    runs: Vec<Vec<Vec<(f64, f64)>>>,
    dots: Vec<Vec<(f64, f64)>>,
    vlines: Vec<f64>,
    markers: Vec<(f64, f64)>,
    highlights: Vec<(f64, f64)>,
    labels: Vec<(Label, PxBox, (RGBColor, RGBAColor, RGBColor))>,
    legend: Option<(i32, i32)>,
}

fn marker_radius(sizes: &Sizes) -> f64 {
    5.0 * sizes.scale
}

impl<'p> Overlays<'p> {
    fn rows(&self) -> Vec<(Swatch, &str)> {
        let series = self.series.iter().enumerate().map(|(k, s)| {
            let (color, shape) = Shape::of_series(k);
            (Swatch::Point(color, shape), s.label.as_str())
        });
        let curves = self.curves.iter().filter(|(c, _)| !c.label.is_empty());
        let curves = curves.map(|(c, pen)| (Swatch::Line(*pen), c.label.as_str()));
        series
            .chain(curves)
            .chain(self.extra.iter().copied())
            .collect()
    }

    /// Places the legend (where it covers the fewest curve samples and points, markers
    /// counting heavily), then highlight, reference-line and marker labels, each clear of
    /// what came before.
    pub fn place(&self, frame: &Frame, placer: &mut Placer, sizes: &Sizes) -> Placed {
        let b = frame.bounds();
        let (top, bottom) = (f64::from(b[1]), f64::from(b[3]));
        let inside = |ms: &'p [Marker], p: &dyn Fn(&Marker) -> (f64, f64)| -> Vec<_> {
            let placed = ms.iter().map(|m| (m, p(m)));
            placed.filter(|(_, p)| frame.contains(*p)).collect()
        };
        let markers = inside(self.markers, &|m| frame.px((m.x, m.y)));
        let highlights = inside(self.highlights, &|m| frame.px((m.x, m.y)));
        let vlines = inside(self.vlines, &|m| (frame.px((m.x, 0.0)).0, top));
        let runs: Vec<_> = self
            .curves
            .iter()
            .map(|(c, _)| frame.runs(&c.points))
            .collect();
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let dots: Vec<Vec<_>> = (self.series.iter())
            .map(|s| s.points.iter().filter(finite).map(|&p| frame.px(p)))
            .map(|ps| ps.filter(|&p| frame.contains(p)).collect())
            .collect();

        let mut obstacles: Vec<_> = runs.iter().flatten().flat_map(|r| samples(r)).collect();
        for &(_, (x, _)) in &vlines {
            obstacles.extend(samples(&[(x, top), (x, bottom)]));
        }
        let points = dots.iter().flatten().map(|&p| (p, 20));
        let marks = markers.iter().chain(&highlights).map(|&(_, p)| (p, 40));
        points
            .chain(marks)
            .for_each(|(p, n)| obstacles.extend(std::iter::repeat_n(p, n)));
        let legend = self.place_legend(frame, &obstacles, placer, sizes);

        let r = marker_radius(sizes);
        let ri = r.ceil() as i32 + 1;
        for &(x, y) in markers.iter().map(|(_, p)| p).chain(dots.iter().flatten()) {
            placer.reserve(at(
                x.round() as i32 - ri,
                y.round() as i32 - ri,
                2 * ri,
                2 * ri,
            ));
        }
        let mut labels = Vec::new();
        let mut label = |m: &Marker, spots: &dyn Fn(&Label) -> Vec<PxBox>, colours| {
            let l = Label::new(&m.label, sizes.note);
            if let (false, Some(b)) = (m.label.is_empty(), placer.place(&spots(&l), false)) {
                labels.push((l, b, colours));
            }
        };
        for &(m, p) in &highlights {
            let colours = (HIGHLIGHT, WHITE.mix(0.9), HIGHLIGHT);
            label(m, &|l| l.around(p, 2.2 * r + 2.0), colours);
        }
        // Reference-line labels near the top, beside their line, moving down when taken.
        let gap = sizes.px(4.0);
        for &(m, (x, _)) in &vlines {
            let spots = |l: &Label| -> Vec<PxBox> {
                let (x, (w, h)) = (x.round() as i32, (l.w(), l.h()));
                let rows = (0..12).map(|k| b[1] + gap + k * (h + 3));
                rows.flat_map(|y| [at(x + gap, y, w, h), at(x - gap - w, y, w, h)])
                    .collect()
            };
            label(m, &spots, (INK, WHITE.mix(0.85), VLINE));
        }
        for &(m, p) in &markers {
            label(m, &|l| l.around(p, r), (INK, WHITE.mix(0.85), FRAME));
        }
        let at_px = |ms: Vec<(&Marker, (f64, f64))>| ms.into_iter().map(|(_, p)| p).collect();
        Placed {
            runs,
            dots,
            vlines: vlines.iter().map(|(_, p)| p.0).collect(),
            // On a scatter panel the series' own point is the marker's dot.
            markers: if self.series.is_empty() {
                at_px(markers)
            } else {
                Vec::new()
            },
            highlights: at_px(highlights),
            labels,
            legend,
        }
    }

    /// The legend's top-left corner in the plotting area: the spot with the fewest
    /// obstacles of the four corners (upper right first on ties), then, for scatter
    /// points, which fill corners too, of a 5 x 5 grid over the area. Reserved.
    fn place_legend(
        &self,
        frame: &Frame,
        obstacles: &[(f64, f64)],
        placer: &mut Placer,
        sizes: &Sizes,
    ) -> Option<(i32, i32)> {
        let rows = self.rows();
        if rows.is_empty() {
            return None;
        }
        let (w, h) = legend_size(&rows, sizes);
        let [x0, y0, x1, y1] = frame.bounds();
        let inset = sizes.px(8.0);
        let free_w = (x1 - x0 - 2 * inset - w).max(0);
        let free_h = (y1 - y0 - 2 * inset - h).max(0);
        let mut grid = vec![(4, 0), (0, 0), (4, 4), (0, 4)];
        if !self.series.is_empty() {
            grid.extend((0..25).map(|k| (k % 5, k / 5)));
        }
        let spot = grid
            .into_iter()
            .map(|(i, j)| {
                at(
                    x0 + inset + free_w * i / 4,
                    y0 + inset + free_h * j / 4,
                    w,
                    h,
                )
            })
            .min_by_key(|spot| {
                obstacles
                    .iter()
                    .filter(|&&p| holds(&grown(*spot, 4), p))
                    .count()
            })?;
        placer.reserve(grown(spot, 2));
        Some((spot[0], spot[1]))
    }
}

/// Width and height of plotters' series-label box for `rows`.
fn legend_size(rows: &[(Swatch, &str)], sizes: &Sizes) -> (i32, i32) {
    let font = style(sizes.tick, INK);
    let mut text = MultiLineText::<_, &str>::new((0, 0), &font);
    rows.iter().for_each(|(_, t)| text.push_line(*t));
    let (w, h) = text.estimate_dimension().unwrap_or((0, 0));
    let margin = sizes.px(8.0);
    (w + sizes.px(45.0) + 2 * margin, h + 2 * margin)
}

impl Placed {
    /// Draws the overlays placed by [`Overlays::place`] on the chart's plotting area.
    pub fn draw<'a, 'b: 'a>(
        &self,
        chart: &mut Chart<'a, 'b>,
        o: &Overlays,
        sizes: &Sizes,
    ) -> Result<(), DrawError> {
        let area = chart.plotting_area().strip_coord_spec();
        let h = f64::from(area.dim_in_pixel().1);
        let vline = Pen {
            color: VLINE,
            width: sizes.px(1.2) as u32,
            dashed: true,
            halo: false,
        };
        for &x in &self.vlines {
            vline.stroke(&area, &[vec![(x, 0.0), (x, h - 1.0)]], sizes)?;
        }
        for (runs, (_, pen)) in self.runs.iter().zip(&o.curves) {
            pen.stroke(&area, runs, sizes)?;
        }
        let r = marker_radius(sizes);
        for (k, dots) in self.dots.iter().enumerate() {
            let (color, shape) = Shape::of_series(k);
            for &p in dots {
                for e in shape.element(p, r * 0.9, color) {
                    area.draw(&e)?;
                }
            }
        }
        let centre = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
        for &p in &self.markers {
            let inner = (r - 1.5 * sizes.scale).round().max(2.0) as i32;
            area.draw(&Circle::new(centre(p), r.round() as i32, WHITE.filled()))?;
            area.draw(&Circle::new(centre(p), inner, INK.filled()))?;
        }
        let ring = HIGHLIGHT.stroke_width(sizes.px(2.5) as u32);
        for &p in &self.highlights {
            area.draw(&Circle::new(centre(p), (2.2 * r).round() as i32, ring))?;
        }
        for (label, b, (fg, bg, border)) in &self.labels {
            label.draw(&area, *b, *fg, *bg, Some(*border))?;
        }
        let Some((x, y)) = self.legend else {
            return Ok(());
        };
        let (w, h) = (sizes.px(39.0), (sizes.tick * 0.7) as i32);
        for (swatch, text) in o.rows() {
            // A series with no elements of its own: the legend row is all it draws.
            let empty = std::iter::empty::<Circle<(f64, f64), i32>>();
            let row = chart.draw_series(empty)?;
            row.label(text)
                .legend(move |at| SwatchMark { at, swatch, w, h });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::Coordinate(x, y))
            .label_font(style(sizes.tick, INK))
            .legend_area_size(w + sizes.px(6.0))
            .margin(sizes.px(8.0))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(150, 150, 150))
            .draw()
    }
}

/// Pixel samples every few pixels along a run, for choosing where the legend goes.
fn samples(run: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = run.first().copied().into_iter().collect::<Vec<_>>();
    for w in run.windows(2) {
        let n = ((w[1].0 - w[0].0).hypot(w[1].1 - w[0].1) / 4.0)
            .ceil()
            .max(1.0) as usize;
        out.extend((1..=n).map(|k| {
            let t = k as f64 / n as f64;
            (
                w[0].0 + t * (w[1].0 - w[0].0),
                w[0].1 + t * (w[1].1 - w[0].1),
            )
        }));
    }
    out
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
            vec![vec![(5.0, 5.0), (10.0, 5.0)], vec![(5.0, 0.0), (5.0, 2.0)]]
        );
        // Out through the top and back in: two pieces.
        let runs = clip(&[(2.0, 2.0), (2.0, 20.0), (8.0, 20.0), (8.0, 2.0)], rect);
        assert_eq!(
            runs,
            vec![vec![(2.0, 2.0), (2.0, 10.0)], vec![(8.0, 10.0), (8.0, 2.0)]]
        );
        // A segment crossing the whole box is cut at both ends.
        assert_eq!(
            clip(&[(-5.0, 5.0), (15.0, 5.0)], rect),
            vec![vec![(0.0, 5.0), (10.0, 5.0)]]
        );
        assert!(clip(&[(20.0, 20.0), (30.0, 30.0)], rect).is_empty());
        assert_eq!(clip(&[(1.0, 1.0)], rect), vec![vec![(1.0, 1.0)]]);
    }

    #[test]
    fn placer_avoids_taken_boxes() {
        let mut p = Placer::new(at(0, 0, 100, 100));
        p.reserve(at(0, 0, 50, 50));
        let a = at(10, 10, 10, 10);
        let b = at(60, 10, 10, 10);
        let outside = at(95, 95, 10, 10);
        assert_eq!(p.place(&[outside, a, b], true), Some(b));
        // b is now taken too: the least-covered candidate wins, the first on ties.
        let c = at(60, 60, 10, 10);
        assert_eq!(p.place(&[a, b, c], false), Some(c));
        assert_eq!(p.place(&[a, b], false), Some(a));
    }
}
