//! What is drawn over a panel's data, placed so that its labels stay clear of each other:
//! scatter points, reference lines, markers, highlights, and the legend (plotters' series
//! labels, put where it covers the least data). Boxes are plotting-area pixels.

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::canvas::{Area, DrawError, Sizes, style, text_width};
use super::panel::{Chart, Frame, HALO, INK, PALETTE, Pen, PxBox, at, grown, holds};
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
    pub fn new(bounds: PxBox) -> Placer {
        Placer {
            bounds,
            taken: Vec::new(),
        }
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
    /// `free`, the first that overlaps nothing; taken.
    pub fn place(&mut self, candidates: &[PxBox], free: bool) -> Option<PxBox> {
        let o = self.bounds;
        let mut inside = (candidates.iter().copied())
            .filter(|c| c[0] >= o[0] && c[1] >= o[1] && c[2] <= o[2] && c[3] <= o[3]);
        let best = match free {
            true => inside.find(|c| self.cost(c) == 0),
            false => inside.min_by_key(|c| self.cost(c)),
        };
        best.inspect(|b| self.taken.push(*b))
    }
}

/// A one-line text label on a box, of text `size` pixels.
#[derive(Debug, Clone)]
pub(crate) struct Label {
    pub text: String,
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
    fn h(&self) -> i32 {
        self.size.ceil() as i32 + 2 * self.pad() - (self.size * 0.2) as i32
    }

    /// The box centred on a pixel point.
    pub fn centred(&self, (x, y): (f64, f64)) -> PxBox {
        let (w, h) = (self.w(), self.h());
        let corner = |c: f64, side: i32| (c - f64::from(side) / 2.0).round() as i32;
        at(corner(x, w), corner(y, h), w, h)
    }

    /// Candidate boxes around a point of radius `r`: right, left, above, below, then the
    /// four diagonals.
    fn around(&self, (x, y): (f64, f64), r: f64) -> Vec<PxBox> {
        let (w, h) = (f64::from(self.w()), f64::from(self.h()));
        let (g, d) = (r + 3.0, (r + 3.0) * 0.7);
        let spots = [
            (x + g, y - h / 2.0),
            (x - g - w, y - h / 2.0),
            (x - w / 2.0, y - g - h),
            (x - w / 2.0, y + g),
            (x + d, y - d - h),
            (x + d, y + d),
            (x - d - w, y - d - h),
            (x - d - w, y + d),
        ];
        let spot =
            |(bx, by): (f64, f64)| at(bx.round() as i32, by.round() as i32, w as i32, h as i32);
        spots.into_iter().map(spot).collect()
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
        area.draw(&Text::new(
            self.text.clone(),
            (x0 + self.pad(), top),
            style(self.size, fg),
        ))
    }
}

/// The colour of series `k` and the outline of its shape (circle, square, triangle or
/// diamond) of size `r` at `(x, y)`.
fn series_point(k: usize, (x, y): (f64, f64), r: f64) -> (RGBColor, Vec<(i32, i32)>) {
    // Vertices, the first one's angle (degrees), and the half-width and half-height over r.
    let shapes = [
        (24, 0.0, 1.0, 1.0),
        (4, 45.0, 1.2, 1.2),
        (3, -90.0, 1.15, 1.15),
        (4, 0.0, 1.0, 1.2),
    ];
    let (n, first, sx, sy) = shapes[(k / 2 + k) % shapes.len()];
    let angle = |i: i32| (first + 360.0 * f64::from(i) / f64::from(n)).to_radians();
    let vertex = |a: f64| {
        (
            (x + sx * r * a.cos()).round() as i32,
            (y + sy * r * a.sin()).round() as i32,
        )
    };
    (
        PALETTE[k % PALETTE.len()],
        (0..n).map(angle).map(vertex).collect(),
    )
}

/// Series `k`'s point at `p`, filled, with a white rim so that overlapping points stay apart.
fn point_elements(k: usize, p: (f64, f64), r: f64) -> [Polygon<(i32, i32)>; 2] {
    let (colour, outline) = series_point(k, p, r);
    [
        Polygon::new(series_point(k, p, r + 1.5).1, WHITE.filled()),
        Polygon::new(outline, colour.filled()),
    ]
}

/// A legend row's picture.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    Line(Pen),
    Fill(RGBColor),
    /// The point of series `k`.
    Point(usize),
}

/// Everything drawn over a panel's data.
#[derive(Default)]
pub(crate) struct Overlays<'p> {
    /// Curves and their pens.
    pub curves: Vec<(&'p Curve, Pen)>,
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

impl<'p> Overlays<'p> {
    /// Places the legend (where it covers the fewest curve samples and points, markers
    /// counting heavily), then highlight, reference-line and marker labels, each clear of
    /// what came before; runs `under` (which may place labels of its own), then draws the
    /// overlays over it.
    pub fn draw(
        &self,
        chart: &mut Chart,
        frame: &Frame,
        sizes: &Sizes,
        under: impl FnOnce(&Area, &mut Placer) -> Result<(), DrawError>,
    ) -> Result<(), DrawError> {
        let b = frame.bounds();
        let (top, bottom) = (f64::from(b[1]), f64::from(b[3]));
        let on = |ms: &'p [Marker], vertical: bool| -> Vec<(&'p Marker, (f64, f64))> {
            let px = |m: &Marker| frame.px((m.x, m.y));
            let placed = ms
                .iter()
                .map(|m| (m, if vertical { (px(m).0, top) } else { px(m) }));
            placed.filter(|(_, p)| frame.contains(*p)).collect()
        };
        let (markers, highlights) = (on(self.markers, false), on(self.highlights, false));
        let vlines = on(self.vlines, true);
        let runs: Vec<_> = self
            .curves
            .iter()
            .map(|(c, _)| frame.runs(&c.points))
            .collect();
        let dots: Vec<Vec<_>> = (self.series.iter())
            .map(|s| {
                s.points
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
            })
            .map(|ps| {
                ps.map(|&p| frame.px(p))
                    .filter(|&p| frame.contains(p))
                    .collect()
            })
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
        // A marker's label goes beside it, right first: the legend keeps clear of that too.
        for &(m, (x, y)) in markers.iter().chain(&highlights) {
            let w = f64::from(Label::new(&m.label, sizes.note).w());
            obstacles.extend(samples(&[(x, y), (x + w, y)]).repeat(3));
        }
        let mut placer = Placer::new(b);
        let rows = self.rows();
        let legend = self.place_legend(frame, &rows, &obstacles, &mut placer, sizes);

        let r = 5.0 * sizes.scale;
        let ri = r.ceil() as i32 + 1;
        for &(x, y) in markers.iter().map(|(_, p)| p).chain(dots.iter().flatten()) {
            let (x, y) = (x.round() as i32, y.round() as i32);
            placer.taken.push(at(x - ri, y - ri, 2 * ri, 2 * ri));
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

        let area = chart.plotting_area().strip_coord_spec();
        under(&area, &mut placer)?;
        let h = f64::from(area.dim_in_pixel().1);
        let vline = Pen {
            color: VLINE,
            width: sizes.px(1.2) as u32,
            dashed: true,
            halo: false,
        };
        for &(_, (x, _)) in &vlines {
            vline.stroke(&area, &[vec![(x, 0.0), (x, h - 1.0)]], sizes)?;
        }
        for (runs, (_, pen)) in runs.iter().zip(&self.curves) {
            pen.stroke(&area, runs, sizes)?;
        }
        for (k, dots) in dots.iter().enumerate() {
            for e in dots.iter().flat_map(|&p| point_elements(k, p, r * 0.9)) {
                area.draw(&e)?;
            }
        }
        let centre = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
        // On a scatter panel the series' own point is the marker's dot.
        for &(_, p) in markers.iter().filter(|_| self.series.is_empty()) {
            let inner = (r - 1.5 * sizes.scale).round().max(2.0) as i32;
            area.draw(&Circle::new(centre(p), r.round() as i32, WHITE.filled()))?;
            area.draw(&Circle::new(centre(p), inner, INK.filled()))?;
        }
        let ring = HIGHLIGHT.stroke_width(sizes.px(2.5) as u32);
        for &(_, p) in &highlights {
            area.draw(&Circle::new(centre(p), (2.2 * r).round() as i32, ring))?;
        }
        for (label, b, (fg, bg, border)) in &labels {
            label.draw(&area, *b, *fg, *bg, Some(*border))?;
        }
        let Some((x, y)) = legend else {
            return Ok(());
        };
        let (w, h) = (sizes.px(39.0), (sizes.tick * 0.7) as i32);
        for (swatch, text) in rows {
            // A series with no elements of its own: the legend row is all it draws.
            let row = chart.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?;
            row.label(text)
                .legend(move |at| swatch_element(swatch, at, (w, h)));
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

    /// The legend's rows: the series, the labelled curves, the extra rows.
    fn rows(&self) -> Vec<(Swatch, &'p str)> {
        let series =
            (self.series.iter().enumerate()).map(|(k, s)| (Swatch::Point(k), s.label.as_str()));
        let curves = self.curves.iter().filter(|(c, _)| !c.label.is_empty());
        let curves = curves.map(|(c, pen)| (Swatch::Line(*pen), c.label.as_str()));
        series
            .chain(curves)
            .chain(self.extra.iter().copied())
            .collect()
    }

    /// The legend's top-left corner in the plotting area: the spot with the fewest
    /// obstacles of the four corners (upper right first on ties), then, for scatter
    /// points, which fill corners too, of a 5 x 5 grid over the area. Taken.
    fn place_legend(
        &self,
        frame: &Frame,
        rows: &[(Swatch, &str)],
        obstacles: &[(f64, f64)],
        placer: &mut Placer,
        sizes: &Sizes,
    ) -> Option<(i32, i32)> {
        if rows.is_empty() {
            return None;
        }
        // The size of plotters' series-label box for the rows.
        let font = style(sizes.tick, INK);
        let mut text = MultiLineText::<_, &str>::new((0, 0), &font);
        rows.iter().for_each(|(_, t)| text.push_line(*t));
        let (w, h) = text.estimate_dimension().unwrap_or((0, 0));
        let margin = sizes.px(8.0);
        let (w, h) = (w + sizes.px(45.0) + 2 * margin, h + 2 * margin);
        let [x0, y0, x1, y1] = frame.bounds();
        let inset = sizes.px(8.0);
        let (free_w, free_h) = (
            (x1 - x0 - 2 * inset - w).max(0),
            (y1 - y0 - 2 * inset - h).max(0),
        );
        let mut grid = vec![(4, 0), (0, 0), (4, 4), (0, 4)];
        if !self.series.is_empty() {
            grid.extend((0..25).map(|k| (k % 5, k / 5)));
        }
        let spots = grid.into_iter().map(|(i, j)| {
            at(
                x0 + inset + free_w * i / 4,
                y0 + inset + free_h * j / 4,
                w,
                h,
            )
        });
        let covered = |spot: &PxBox| {
            obstacles
                .iter()
                .filter(|&&p| holds(&grown(*spot, 4), p))
                .count()
        };
        let spot = spots.min_by_key(covered)?;
        placer.taken.push(grown(spot, 2));
        Some((spot[0], spot[1]))
    }
}

/// A legend row's picture, `w` × `h` pixels from the row's left end at `at`.
fn swatch_element<'a, DB: DrawingBackend + 'a>(
    swatch: Swatch,
    (x, y): (i32, i32),
    (w, h): (i32, i32),
) -> DynElement<'a, DB, (i32, i32)> {
    let origin = EmptyElement::at((x, y));
    match swatch {
        Swatch::Line(pen) => {
            // Three dashes of the curves' 9-on, 6-off pattern, or one line.
            let (on, off) = if pen.dashed {
                (w * 9 / 39, w * 6 / 39)
            } else {
                (w + 1, 1)
            };
            let halo = if pen.halo { HALO } else { TRANSPARENT };
            let path = |color: RGBAColor, stroke_width| {
                let style = ShapeStyle {
                    color,
                    filled: false,
                    stroke_width,
                };
                DashedPathElement::new([(0, 0), (w, 0)], on, off, style)
            };
            (origin + path(halo, pen.width + 2) + path(pen.color.to_rgba(), pen.width)).into_dyn()
        }
        Swatch::Fill(color) => {
            let corners = [(w / 4, -h / 2), (3 * w / 4, h / 2)];
            let fill = Rectangle::new(corners, color.filled());
            (origin + fill + Rectangle::new(corners, FRAME.stroke_width(1))).into_dyn()
        }
        Swatch::Point(k) => {
            let [rim, point] = point_elements(k, (f64::from(w / 2), 0.0), f64::from(h) * 0.65);
            (origin + rim + point).into_dyn()
        }
    }
}

/// Pixel samples every few pixels along a run, for choosing where the legend goes.
fn samples(run: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out: Vec<_> = run.first().copied().into_iter().collect();
    for w in run.windows(2) {
        let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
        let n = (dx.hypot(dy) / 4.0).ceil().max(1.0) as usize;
        out.extend(
            (1..=n)
                .map(|k| k as f64 / n as f64)
                .map(|t| (w[0].0 + t * dx, w[0].1 + t * dy)),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placer_avoids_taken_boxes() {
        let mut p = Placer::new(at(0, 0, 100, 100));
        p.taken.push(at(0, 0, 50, 50));
        let (a, b, outside) = (at(10, 10, 10, 10), at(60, 10, 10, 10), at(95, 95, 10, 10));
        assert_eq!(p.place(&[outside, a, b], true), Some(b));
        // b is now taken too: the least-covered candidate wins, the first on ties.
        let c = at(60, 60, 10, 10);
        assert_eq!(p.place(&[a, b, c], false), Some(c));
        assert_eq!(p.place(&[a, b], false), Some(a));
    }
}
