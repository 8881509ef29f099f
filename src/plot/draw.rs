//! Drawing helpers shared by both chart kinds, in pixels of a chart's plotting area: the
//! data-to-pixel frame, polyline clipping and dashing, label boxes that avoid each other,
//! markers and the legend.
//!
//! plotters clamps points outside a drawing area onto its border, which would smear a curve
//! that leaves the chart along the frame; so curves are clipped here (Liang–Barsky) before
//! they are drawn. Pixel coordinates are relative to the plotting area's top-left corner,
//! y down.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::Axis;
use super::font::{self, Sizes};
use super::{Curve, Marker, PlotError};

/// A drawing area on the in-memory RGB bitmap.
pub(crate) type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// What drawing on the bitmap can fail with.
pub(crate) type DrawError =
    DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

/// Turns a plotters error into [`PlotError::Backend`] for the chart named `chart`.
pub(crate) fn backend<E: std::fmt::Display>(chart: &str) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::Backend {
        chart: chart.to_string(),
        reason: e.to_string(),
    }
}

/// Largest coordinate magnitude accepted: the axis arithmetic (padding, cell edges) stays
/// far from overflow.
pub(crate) const MAX_ABS: f64 = 1e150;

/// Light grey of cells without a value.
pub(crate) const MISSING: RGBColor = RGBColor(210, 210, 210);
/// Text and outlines.
pub(crate) const INK: RGBColor = RGBColor(20, 20, 20);

/// Maps data to pixels of a plotting area `w` × `h` pixels, as plotters maps its ticks.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Plotting area width, pixels.
    pub w: i32,
    /// Plotting area height, pixels.
    pub h: i32,
    /// The plotting area's top-left corner in the area the chart was built on.
    pub origin: (i32, i32),
}

impl Frame {
    /// The frame of a plotting area of `(w, h)` pixels.
    pub fn new(x: Axis, y: Axis, (w, h): (u32, u32)) -> Frame {
        Frame {
            x,
            y,
            w: w as i32,
            h: h as i32,
            origin: (0, 0),
        }
    }

    /// The frame of `plot`, a plotting area inside `parent`.
    pub fn on(x: Axis, y: Axis, plot: &Area, parent: &Area) -> Frame {
        let (px, py) = plot.get_pixel_range();
        let (ax, ay) = parent.get_pixel_range();
        Frame {
            origin: (px.start - ax.start, py.start - ay.start),
            ..Frame::new(x, y, plot.dim_in_pixel())
        }
    }

    /// Pixel position of a data point.
    pub fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (self.x.px(x, (0, self.w - 1)), self.y.px(y, (self.h - 1, 0)))
    }

    /// Pixel x of a data x.
    pub fn px_x(&self, x: f64) -> f64 {
        self.x.px(x, (0, self.w - 1))
    }

    /// Pixel y of a data y.
    pub fn px_y(&self, y: f64) -> f64 {
        self.y.px(y, (self.h - 1, 0))
    }

    /// The whole plotting area as a box.
    pub fn bounds(&self) -> PxBox {
        PxBox {
            x0: 0,
            y0: 0,
            x1: self.w,
            y1: self.h,
        }
    }

    /// Whether a pixel point is inside the plotting area.
    pub fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= 0.0 && y >= 0.0 && x <= f64::from(self.w - 1) && y <= f64::from(self.h - 1)
    }

    /// A curve in pixels, broken at non-finite points and clipped to the area.
    pub fn curve_runs(&self, points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let mut runs = Vec::new();
        let mut run: Vec<(f64, f64)> = Vec::new();
        for &(x, y) in points {
            if x.is_finite() && y.is_finite() {
                run.push(self.px((x, y)));
            } else if !run.is_empty() {
                runs.push(std::mem::take(&mut run));
            }
        }
        if !run.is_empty() {
            runs.push(run);
        }
        runs.iter()
            .flat_map(|r| clip_polyline(r, self.bounds_f()))
            .collect()
    }

    fn bounds_f(&self) -> (f64, f64, f64, f64) {
        (0.0, 0.0, f64::from(self.w - 1), f64::from(self.h - 1))
    }
}

/// Clips a polyline to the rectangle `(x0, y0, x1, y1)`; the parts inside, in order. A
/// single point inside is kept as a one-point run (drawn by nothing but counted by the
/// legend placement).
pub(crate) fn clip_polyline(
    points: &[(f64, f64)],
    rect: (f64, f64, f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    if points.len() == 1 {
        let (x, y) = points[0];
        if x >= rect.0 && x <= rect.2 && y >= rect.1 && y <= rect.3 {
            out.push(vec![points[0]]);
        }
        return out;
    }
    let mut current: Vec<(f64, f64)> = Vec::new();
    for w in points.windows(2) {
        match clip_segment(w[0], w[1], rect) {
            Some(Clipped { a, b, a_cut, b_cut }) => {
                if current.is_empty() || a_cut {
                    if current.len() > 1 {
                        out.push(std::mem::take(&mut current));
                    }
                    current = vec![a];
                }
                current.push(b);
                if b_cut {
                    out.push(std::mem::take(&mut current));
                }
            }
            None => {
                if current.len() > 1 {
                    out.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        out.push(current);
    }
    out
}

/// The part of a segment inside a rectangle.
struct Clipped {
    a: (f64, f64),
    b: (f64, f64),
    /// Whether the start was moved onto the rectangle's border.
    a_cut: bool,
    /// Whether the end was.
    b_cut: bool,
}

/// Liang–Barsky: the part of segment `a`–`b` inside `rect`.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, y0, x1, y1): (f64, f64, f64, f64),
) -> Option<Clipped> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some(Clipped {
        a: at(t0),
        b: at(t1),
        a_cut: t0 > 0.0,
        b_cut: t1 < 1.0,
    })
}

/// Cuts runs into dashes `on` pixels long with `off`-pixel gaps, the pattern running on
/// through the vertices of each run.
pub(crate) fn dashes(runs: &[Vec<(f64, f64)>], on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    for run in runs {
        let mut drawing = true;
        let mut left = on;
        let mut dash: Vec<(f64, f64)> = vec![run[0]];
        for w in run.windows(2) {
            let (mut p, q) = (w[0], w[1]);
            let mut len = (q.0 - p.0).hypot(q.1 - p.1);
            while len > left {
                let t = left / len;
                let cut = (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
                if drawing {
                    dash.push(cut);
                    out.push(std::mem::take(&mut dash));
                } else {
                    dash = vec![cut];
                }
                len -= left;
                p = cut;
                drawing = !drawing;
                left = if drawing { on } else { off };
            }
            left -= len;
            if drawing {
                dash.push(q);
            }
        }
        if drawing && dash.len() > 1 {
            out.push(dash);
        }
    }
    out
}

/// Strokes a pixel polyline.
pub(crate) fn stroke(
    area: &Area,
    run: &[(f64, f64)],
    color: RGBAColor,
    width: u32,
) -> Result<(), DrawError> {
    if run.len() < 2 {
        return Ok(());
    }
    let pts: Vec<(i32, i32)> = run
        .iter()
        .map(|&(x, y)| (x.round() as i32, y.round() as i32))
        .collect();
    area.draw(&PathElement::new(
        pts,
        ShapeStyle {
            color,
            filled: false,
            stroke_width: width,
        },
    ))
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
    /// A darker, wider line under it, so that it reads over a coloured field.
    pub halo: bool,
}

/// One 2 px pen per curve, dashed where the curve is, coloured in turn from `palette`; with a
/// white halo when `halo` (curves over a heatmap's cells).
pub(crate) fn curve_pens(
    curves: &[Curve],
    palette: &[RGBColor],
    halo: bool,
    sizes: &Sizes,
) -> Vec<Pen> {
    curves
        .iter()
        .enumerate()
        .map(|(k, c)| Pen {
            color: palette[k % palette.len()],
            width: sizes.px(2.0) as u32,
            dashed: c.dashed,
            halo,
        })
        .collect()
}

/// Draws pixel runs with `pen`.
pub(crate) fn draw_runs(
    area: &Area,
    runs: &[Vec<(f64, f64)>],
    pen: Pen,
    sizes: &Sizes,
) -> Result<(), DrawError> {
    let pieces = if pen.dashed {
        dashes(runs, 9.0 * sizes.scale, 6.0 * sizes.scale)
    } else {
        runs.to_vec()
    };
    if pen.halo {
        for p in &pieces {
            stroke(area, p, BLACK.mix(0.55), pen.width + 3)?;
        }
    }
    for p in &pieces {
        stroke(area, p, pen.color.to_rgba(), pen.width)?;
    }
    Ok(())
}

/// An axis-aligned pixel box, `x1` and `y1` exclusive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct PxBox {
    /// Left.
    pub x0: i32,
    /// Top.
    pub y0: i32,
    /// Right (exclusive).
    pub x1: i32,
    /// Bottom (exclusive).
    pub y1: i32,
}

impl PxBox {
    /// The box of width `w`, height `h` with its top-left corner at (`x`, `y`).
    pub fn at(x: i32, y: i32, w: i32, h: i32) -> PxBox {
        PxBox {
            x0: x,
            y0: y,
            x1: x + w,
            y1: y + h,
        }
    }

    /// Overlapping area with `other`, pixels².
    pub fn overlap(&self, other: &PxBox) -> i64 {
        let w = (self.x1.min(other.x1) - self.x0.max(other.x0)).max(0);
        let h = (self.y1.min(other.y1) - self.y0.max(other.y0)).max(0);
        i64::from(w) * i64::from(h)
    }

    /// Whether it lies inside `outer`.
    pub fn inside(&self, outer: &PxBox) -> bool {
        self.x0 >= outer.x0 && self.y0 >= outer.y0 && self.x1 <= outer.x1 && self.y1 <= outer.y1
    }

    /// Whether the pixel point is inside.
    pub fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= f64::from(self.x0)
            && x < f64::from(self.x1)
            && y >= f64::from(self.y0)
            && y < f64::from(self.y1)
    }

    /// Grown by `d` on every side.
    pub fn grown(&self, d: i32) -> PxBox {
        PxBox {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }
}

/// Places label boxes inside a plotting area so that they do not cover each other.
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

    fn cost(&self, b: &PxBox) -> i64 {
        self.taken.iter().map(|t| t.overlap(b)).sum()
    }

    /// The first candidate inside the area that overlaps nothing taken, reserved.
    pub fn place_free(&mut self, candidates: &[PxBox]) -> Option<PxBox> {
        let found = candidates
            .iter()
            .find(|c| c.inside(&self.bounds) && self.cost(c) == 0)
            .copied();
        if let Some(b) = found {
            self.reserve(b);
        }
        found
    }

    /// The candidate inside the area that overlaps the least (the first on ties), reserved;
    /// `None` only when no candidate fits the area.
    pub fn place_best(&mut self, candidates: &[PxBox]) -> Option<PxBox> {
        let best = candidates
            .iter()
            .filter(|c| c.inside(&self.bounds))
            .min_by_key(|c| self.cost(c))
            .copied();
        if let Some(b) = best {
            self.reserve(b);
        }
        best
    }
}

/// A one-line text label and the box around its ink.
#[derive(Debug, Clone)]
pub(crate) struct Label {
    /// The text.
    pub text: String,
    /// Font size, pixels.
    pub size: f64,
    /// Padding between ink and box edge, pixels.
    pub pad: i32,
}

impl Label {
    /// A label of `text` at `size` pixels.
    pub fn new(text: &str, size: f64) -> Label {
        Label {
            text: text.to_string(),
            size,
            pad: (size * 0.22).round().max(2.0) as i32,
        }
    }

    /// Box width, pixels.
    pub fn w(&self) -> i32 {
        font::width(&self.text, self.size) + 2 * self.pad
    }

    /// Box height, pixels.
    pub fn h(&self) -> i32 {
        font::ink_height(self.size) + 2 * self.pad
    }

    /// The box centred on a pixel point.
    pub fn centred(&self, (x, y): (f64, f64)) -> PxBox {
        PxBox::at(
            (x - f64::from(self.w()) / 2.0).round() as i32,
            (y - f64::from(self.h()) / 2.0).round() as i32,
            self.w(),
            self.h(),
        )
    }

    /// Candidate boxes around a point marker of radius `r`: right, left, above, below,
    /// then the four diagonals.
    pub fn around(&self, (x, y): (f64, f64), r: f64) -> Vec<PxBox> {
        let (w, h) = (f64::from(self.w()), f64::from(self.h()));
        let gap = r + 3.0;
        let spots = [
            (x + gap, y - h / 2.0),
            (x - gap - w, y - h / 2.0),
            (x - w / 2.0, y - gap - h),
            (x - w / 2.0, y + gap),
            (x + gap * 0.7, y - gap * 0.7 - h),
            (x + gap * 0.7, y + gap * 0.7),
            (x - gap * 0.7 - w, y - gap * 0.7 - h),
            (x - gap * 0.7 - w, y + gap * 0.7),
        ];
        spots
            .iter()
            .map(|&(bx, by)| PxBox::at(bx.round() as i32, by.round() as i32, self.w(), self.h()))
            .collect()
    }

    /// Draws the label in `b`: text `fg` on a filled `bg` box with an optional border.
    pub fn draw(
        &self,
        area: &Area,
        b: PxBox,
        fg: RGBColor,
        bg: RGBAColor,
        border: Option<RGBColor>,
    ) -> Result<(), DrawError> {
        // Filled rectangles exclude their bottom-right corner, outlines include it.
        area.draw(&Rectangle::new([(b.x0, b.y0), (b.x1, b.y1)], bg.filled()))?;
        if let Some(c) = border {
            area.draw(&Rectangle::new(
                [(b.x0, b.y0), (b.x1 - 1, b.y1 - 1)],
                c.stroke_width(1),
            ))?;
        }
        font::draw_text(
            area,
            &self.text,
            self.size,
            fg,
            (b.x0 + self.pad, font::anchor_y(b.y0 + self.pad, self.size)),
            font::Direction::Right,
        )
    }
}

/// Radius of a marker dot, pixels.
pub(crate) fn marker_radius(sizes: &Sizes) -> f64 {
    5.0 * sizes.scale
}

/// A marker inside the plotting area: its pixel position and, unless it has no text or no
/// room, its label and the label's box.
#[derive(Debug, Clone)]
pub(crate) struct PlacedMarker {
    /// Pixel position.
    pub at: (f64, f64),
    /// The label and where it goes.
    pub label: Option<(Label, PxBox)>,
}

/// Labelled markers: positions in pixels (those inside the area) and their label boxes,
/// placed around each dot so that labels avoid each other and everything reserved before.
pub(crate) fn place_markers(
    markers: &[Marker],
    frame: &Frame,
    sizes: &Sizes,
    placer: &mut Placer,
) -> Vec<PlacedMarker> {
    let r = marker_radius(sizes);
    let dots: Vec<_> = markers
        .iter()
        .map(|m| (m, frame.px((m.x, m.y))))
        .filter(|(_, p)| frame.contains(*p))
        .collect();
    // Dots first, so that no label covers another marker.
    for (_, p) in &dots {
        let ri = r.ceil() as i32 + 1;
        placer.reserve(PxBox::at(
            p.0.round() as i32 - ri,
            p.1.round() as i32 - ri,
            2 * ri,
            2 * ri,
        ));
    }
    dots.into_iter()
        .map(|(m, p)| {
            if m.label.is_empty() {
                return PlacedMarker { at: p, label: None };
            }
            let label = Label::new(&m.label, sizes.note);
            let spot = placer.place_best(&label.around(p, r));
            PlacedMarker {
                at: p,
                label: spot.map(|b| (label, b)),
            }
        })
        .collect()
}

/// Draws placed markers: a dark dot with a white ring, and its label on a light box.
pub(crate) fn draw_markers(
    area: &Area,
    placed: &[PlacedMarker],
    sizes: &Sizes,
) -> Result<(), DrawError> {
    let r = marker_radius(sizes);
    for m in placed {
        let c = (m.at.0.round() as i32, m.at.1.round() as i32);
        area.draw(&Circle::new(c, r.round() as i32, WHITE.filled()))?;
        area.draw(&Circle::new(
            c,
            (r - 1.5 * sizes.scale).round().max(2.0) as i32,
            INK.filled(),
        ))?;
    }
    for m in placed {
        if let Some((label, b)) = &m.label {
            label.draw(
                area,
                *b,
                INK,
                WHITE.mix(0.85),
                Some(RGBColor(120, 120, 120)),
            )?;
        }
    }
    Ok(())
}

/// What a legend row shows beside its text.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A line drawn with this pen.
    Line(Pen),
    /// A filled square.
    Fill(RGBColor),
    /// A scatter point of this colour and shape.
    Point(RGBColor, Shape),
}

/// The shape of a scatter point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    /// A disc.
    Circle,
    /// A square.
    Square,
    /// An upward triangle.
    Triangle,
    /// A diamond.
    Diamond,
}

impl Shape {
    /// The shapes in the order series take them.
    pub const ALL: [Shape; 4] = [
        Shape::Circle,
        Shape::Square,
        Shape::Triangle,
        Shape::Diamond,
    ];
}

/// Draws a scatter point of radius `r` at pixel `at`: the shape filled, with a white rim so
/// that overlapping points stay apart.
pub(crate) fn draw_point(
    area: &Area,
    at: (f64, f64),
    r: f64,
    color: RGBColor,
    shape: Shape,
) -> Result<(), DrawError> {
    let (x, y) = (at.0, at.1);
    let outline = |r: f64| -> Vec<(i32, i32)> {
        let pts: Vec<(f64, f64)> = match shape {
            Shape::Circle => (0..24)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 24.0;
                    (x + r * a.cos(), y + r * a.sin())
                })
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
    };
    area.draw(&Polygon::new(outline(r + 1.5), WHITE.filled()))?;
    area.draw(&Polygon::new(outline(r), color.filled()))?;
    Ok(())
}

/// A legend: rows of swatch and text in a white, slightly transparent box, put in the
/// corner of the plotting area where it covers the fewest curve pixels and markers.
#[derive(Debug, Clone)]
pub(crate) struct Legend {
    rows: Vec<(Swatch, String)>,
    size: f64,
    pad: i32,
    swatch_w: i32,
    row_h: i32,
}

impl Legend {
    /// An empty legend with text at `size` pixels.
    pub fn new(sizes: &Sizes) -> Legend {
        let size = sizes.tick;
        Legend {
            rows: Vec::new(),
            size,
            pad: sizes.px(8.0),
            // Three dashes of the dash pattern (9 on, 6 off).
            swatch_w: sizes.px(39.0),
            row_h: (size * 1.3).round() as i32,
        }
    }

    /// Adds a row.
    pub fn push(&mut self, swatch: Swatch, text: &str) {
        self.rows.push((swatch, text.to_string()));
    }

    /// Adds a row for each labelled curve, drawn with its pen (`pens[k]` for `curves[k]`).
    pub fn push_curves(&mut self, curves: &[Curve], pens: &[Pen]) {
        for (c, pen) in curves.iter().zip(pens) {
            if !c.label.is_empty() {
                self.push(Swatch::Line(*pen), &c.label);
            }
        }
    }

    /// Whether there is nothing to show.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    fn size_px(&self) -> (i32, i32) {
        let text_w = self
            .rows
            .iter()
            .map(|(_, t)| font::width(t, self.size))
            .max()
            .unwrap_or(0);
        let w = 2 * self.pad + self.swatch_w + self.pad + text_w;
        let h = 2 * self.pad + self.row_h * self.rows.len() as i32
            - (self.row_h - font::ink_height(self.size));
        (w, h)
    }

    /// Chooses the corner: the fewest `obstacles` (pixel points: curve samples, markers;
    /// a marker may count several times) inside; upper right, upper left, lower right,
    /// lower left on ties.
    pub fn place(&self, frame: &Frame, obstacles: &[(f64, f64)], inset: i32) -> PxBox {
        let (w, h) = self.size_px();
        let corners = [
            PxBox::at(frame.w - inset - w, inset, w, h),
            PxBox::at(inset, inset, w, h),
            PxBox::at(frame.w - inset - w, frame.h - inset - h, w, h),
            PxBox::at(inset, frame.h - inset - h, w, h),
        ];
        corners
            .iter()
            .min_by_key(|b| obstacles.iter().filter(|&&p| b.contains(p)).count())
            .copied()
            .unwrap_or(corners[0])
    }

    /// Like [`Legend::place`], but also along the edges and inside the area on a 5 x 5 grid
    /// of positions (corners first on ties): for scatter points, which fill corners too.
    pub fn place_anywhere(&self, frame: &Frame, obstacles: &[(f64, f64)], inset: i32) -> PxBox {
        let (w, h) = self.size_px();
        let (free_w, free_h) = (
            (frame.w - 2 * inset - w).max(0),
            (frame.h - 2 * inset - h).max(0),
        );
        let mut spots: Vec<PxBox> = Vec::new();
        for (i, j) in [(4, 0), (0, 0), (4, 4), (0, 4)] {
            spots.push(PxBox::at(
                inset + free_w * i / 4,
                inset + free_h * j / 4,
                w,
                h,
            ));
        }
        for j in 0..5 {
            for i in 0..5 {
                spots.push(PxBox::at(
                    inset + free_w * i / 4,
                    inset + free_h * j / 4,
                    w,
                    h,
                ));
            }
        }
        spots
            .iter()
            .min_by_key(|b| {
                obstacles
                    .iter()
                    .filter(|&&p| b.grown(4).contains(p))
                    .count()
            })
            .copied()
            .unwrap_or(spots[0])
    }

    /// Draws the legend in `b` (from [`Legend::place`]).
    pub fn draw(&self, area: &Area, b: PxBox, sizes: &Sizes) -> Result<(), DrawError> {
        area.draw(&Rectangle::new(
            [(b.x0, b.y0), (b.x1, b.y1)],
            WHITE.mix(0.85).filled(),
        ))?;
        area.draw(&Rectangle::new(
            [(b.x0, b.y0), (b.x1 - 1, b.y1 - 1)],
            RGBColor(150, 150, 150).stroke_width(1),
        ))?;
        let ink_h = font::ink_height(self.size);
        for (k, (swatch, text)) in self.rows.iter().enumerate() {
            let top = b.y0 + self.pad + k as i32 * self.row_h;
            let mid = f64::from(top) + f64::from(ink_h) / 2.0;
            let x0 = f64::from(b.x0 + self.pad);
            let x1 = x0 + f64::from(self.swatch_w);
            match swatch {
                Swatch::Line(pen) => {
                    let run = vec![vec![(x0, mid), (x1, mid)]];
                    draw_runs(area, &run, *pen, sizes)?;
                }
                Swatch::Fill(color) => {
                    let half = ink_h / 2;
                    area.draw(&Rectangle::new(
                        [
                            (x0 as i32 + self.swatch_w / 4, mid as i32 - half),
                            (x1 as i32 - self.swatch_w / 4, mid as i32 + half),
                        ],
                        color.filled(),
                    ))?;
                    area.draw(&Rectangle::new(
                        [
                            (x0 as i32 + self.swatch_w / 4, mid as i32 - half),
                            (x1 as i32 - self.swatch_w / 4, mid as i32 + half),
                        ],
                        RGBColor(120, 120, 120).stroke_width(1),
                    ))?;
                }
                Swatch::Point(color, shape) => {
                    let r = f64::from(ink_h) * 0.45;
                    draw_point(area, ((x0 + x1) / 2.0, mid), r, *color, *shape)?;
                }
            }
            font::draw_text(
                area,
                text,
                self.size,
                INK,
                (x1 as i32 + self.pad, font::anchor_y(top, self.size)),
                font::Direction::Right,
            )?;
        }
        Ok(())
    }
}

/// Pixel samples along curves every few pixels, for choosing where the legend goes.
pub(crate) fn samples(runs: &[Vec<(f64, f64)>], spacing: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for run in runs {
        out.push(run[0]);
        for w in run.windows(2) {
            let d = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
            let n = (d / spacing).ceil().max(1.0) as usize;
            for k in 1..=n {
                let t = k as f64 / n as f64;
                out.push((
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                ));
            }
        }
    }
    out
}

/// Checks that every finite coordinate of `curve` can go on the axes.
pub(crate) fn check_curve(curve: &Curve, log_x: bool, log_y: bool) -> Result<(), String> {
    for (k, &(x, y)) in curve.points.iter().enumerate() {
        check_point(
            &format!("curve '{}' point {k}", curve.label),
            x,
            y,
            log_x,
            log_y,
            false,
        )?;
    }
    Ok(())
}

/// Checks a marker position: finite, and positive on log axes (`y` unchecked for vlines).
pub(crate) fn check_marker(
    what: &str,
    m: &Marker,
    log_x: bool,
    log_y: Option<bool>,
) -> Result<(), String> {
    let name = format!("{what} '{}'", m.label);
    if !m.x.is_finite() || (log_y.is_some() && !m.y.is_finite()) {
        return Err(format!(
            "{name} is at ({}, {}): a marker needs a finite position",
            m.x, m.y
        ));
    }
    check_point(
        &name,
        m.x,
        m.y,
        log_x,
        log_y.unwrap_or(false),
        log_y.is_none(),
    )
}

fn check_point(
    name: &str,
    x: f64,
    y: f64,
    log_x: bool,
    log_y: bool,
    skip_y: bool,
) -> Result<(), String> {
    for (axis, v) in [("x", x), ("y", y)] {
        if v.is_finite() && v.abs() > MAX_ABS && !(skip_y && axis == "y") {
            return Err(format!(
                "{name} has {axis} = {v}, too large to plot (at most {MAX_ABS:e} in magnitude)"
            ));
        }
    }
    if log_x && x.is_finite() && x <= 0.0 {
        return Err(format!(
            "{name} has x = {x}, but the x axis is logarithmic: values must be positive"
        ));
    }
    if !skip_y && log_y && y.is_finite() && y <= 0.0 {
        return Err(format!(
            "{name} has y = {y}, but the y axis is logarithmic: values must be positive"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_inside_and_splits_at_exits() {
        let rect = (0.0, 0.0, 10.0, 10.0);
        let runs = clip_polyline(&[(-5.0, 5.0), (5.0, 5.0), (15.0, 5.0)], rect);
        assert_eq!(runs, vec![vec![(0.0, 5.0), (5.0, 5.0), (10.0, 5.0)]]);
        // Out and back in: two pieces.
        let runs = clip_polyline(&[(2.0, 2.0), (2.0, 20.0), (8.0, 20.0), (8.0, 2.0)], rect);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![(2.0, 2.0), (2.0, 10.0)]);
        assert_eq!(runs[1], vec![(8.0, 10.0), (8.0, 2.0)]);
        assert!(clip_polyline(&[(20.0, 0.0), (30.0, 5.0)], rect).is_empty());
    }

    #[test]
    fn dashes_alternate_along_the_length() {
        let run = vec![vec![(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]];
        let d = dashes(&run, 4.0, 2.0);
        // 20 px: dashes at 0-4, 6-10 (the corner), 12-16, 18-20.
        assert_eq!(d.len(), 4);
        assert_eq!(d[0], vec![(0.0, 0.0), (4.0, 0.0)]);
        assert_eq!(d[1], vec![(6.0, 0.0), (10.0, 0.0), (10.0, 0.0)]);
        assert_eq!(d[3], vec![(10.0, 8.0), (10.0, 10.0)]);
    }

    #[test]
    fn curves_break_at_non_finite_points() {
        let frame = Frame::new(
            Axis::new(0.0, 10.0, false),
            Axis::new(0.0, 10.0, false),
            (101, 101),
        );
        let pts = [
            (1.0, 1.0),
            (2.0, 2.0),
            (f64::NAN, 3.0),
            (4.0, 4.0),
            (5.0, 5.0),
        ];
        let runs = frame.curve_runs(&pts);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![(10.0, 90.0), (20.0, 80.0)]);
    }

    #[test]
    fn placer_avoids_taken_boxes() {
        let mut placer = Placer::new(PxBox::at(0, 0, 100, 100));
        placer.reserve(PxBox::at(0, 0, 50, 50));
        let a = PxBox::at(10, 10, 20, 20);
        let b = PxBox::at(60, 10, 20, 20);
        assert_eq!(placer.place_free(&[a, b]), Some(b));
        assert_eq!(placer.place_free(&[a, b]), None);
        assert_eq!(placer.place_best(&[PxBox::at(90, 90, 20, 20), a]), Some(a));
    }
}
