//! What is drawn over a panel's data, placed so that its labels stay clear of each other:
//! scatter points, reference lines, markers, highlights, and the legend (plotters' series
//! labels, put where it covers the least data). Boxes are plotting-area pixels.

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;

use super::canvas::{Area, DrawError, Sizes, style, text_width};
use super::panel::{Chart, Frame, INK, PALETTE, Pen, PxBox, at, grown, holds};
use super::{Curve, Marker, Series};

/// Label frames.
const FRAME: RGBColor = RGBColor(120, 120, 120);
/// Reference lines.
const VLINE: RGBColor = RGBColor(70, 70, 70);
/// Highlight rings and their labels.
const HIGHLIGHT: RGBColor = RGBColor(200, 0, 0);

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
