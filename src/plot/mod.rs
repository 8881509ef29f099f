//! Charts as PNG bytes, drawn with plotters' chart builder, mesh and series labels on a
//! pixel buffer whose text is laid out by ab_glyph from a bundled DejaVu Sans ([`canvas`]), so
//! that charts render on a machine with no system fonts. The caller decides where the
//! bytes go.
//!
//! A [`Figure`] is one PNG: one or more [`Panel`]s side by side, each a heatmap, a line
//! chart or a scatter chart. Values are plain numbers in the units their axis labels state.
//!
//! [`render_png`] checks every panel before drawing any, so bad data gives
//! [`PlotError::Data`] naming the panel and the fault, never a half-drawn chart. Non-finite
//! heatmap values are drawn as missing; non-finite curve points break the curve.

mod axis;
mod canvas;
mod contour;
mod heatmap;
mod lines;
mod overlay;
mod panel;
mod sheet;

use self::canvas::{Canvas, Sizes, fitted, style};
pub use self::sheet::{SheetRow, contact_sheet};

/// Smallest panel that leaves room for titles, tick labels and axis labels, pixels.
pub const MIN_PANEL: (u32, u32) = (240, 180);
/// Largest figure side, pixels (keeps the RGB buffer below a gigabyte).
pub const MAX_SIDE: u32 = 16_384;

/// Draws `figure` and returns it encoded as PNG.
pub fn render_png(figure: &Figure) -> Result<Vec<u8>, PlotError> {
    let (width, height) = check_figure(figure)?;
    canvas::ensure_font(&figure.title)?;
    let (buffer, root) = Canvas::area((width, height));
    draw_figure(figure, root).map_err(|(chart, e)| backend(&chart, e))?;
    encode(&figure.title, width, height, buffer.take())
}

fn backend(chart: &str, e: impl std::fmt::Display) -> PlotError {
    let (chart, reason) = (chart.to_string(), e.to_string());
    PlotError::Backend { chart, reason }
}

/// The RGB `buffer` of `width` × `height` pixels as PNG bytes.
fn encode(chart: &str, width: u32, height: u32, buffer: Vec<u8>) -> Result<Vec<u8>, PlotError> {
    let image = image::RgbImage::from_raw(width, height, buffer)
        .expect("the buffer holds width x height RGB pixels");
    encode_png(&image.into()).map_err(|e| backend(chart, format!("PNG encoding failed: {e}")))
}

/// An image as PNG bytes (the `image` crate's encoder at its default compression and
/// filter). The one PNG encoder: charts, mosaics, holograms and reconstructions all go
/// through it, so that the same pixels always give the same bytes.
pub fn encode_png(image: &image::DynamicImage) -> Result<Vec<u8>, image::ImageError> {
    let mut png = Vec::new();
    image.write_with_encoder(image::codecs::png::PngEncoder::new(&mut png))?;
    Ok(png)
}

/// The figure's pixel size, after checking every panel.
fn check_figure(figure: &Figure) -> Result<(u32, u32), PlotError> {
    let data = |reason: String| PlotError::Data {
        chart: figure.title.clone(),
        reason,
    };
    let (n, w, h) = (figure.panels.len(), figure.panel_width, figure.height);
    if n == 0 {
        return Err(data("the figure has no panels".into()));
    }
    if w < MIN_PANEL.0 || h < MIN_PANEL.1 {
        let (a, b) = MIN_PANEL;
        return Err(data(format!(
            "panels of {w} x {h} px are too small to label: use at least {a} x {b} px"
        )));
    }
    let width = u32::try_from(n).ok().and_then(|n| n.checked_mul(w));
    let Some(width) = width.filter(|&width| width <= MAX_SIDE && h <= MAX_SIDE) else {
        return Err(data(format!(
            "{n} panels of {w} x {h} px exceed the largest figure, {MAX_SIDE} px a side"
        )));
    };
    for (k, panel) in figure.panels.iter().enumerate() {
        let checked = match panel {
            Panel::Heatmap(h) => heatmap::check_heatmap(h),
            Panel::Lines(l) => lines::check_lines(l),
            Panel::Scatter(s) => lines::check_scatter(s),
        };
        checked.map_err(|reason| PlotError::Data {
            chart: panel.name(figure, k),
            reason,
        })?;
    }
    Ok((width, h))
}

/// Draws the checked `figure` on `root`; a failure names the panel it happened in.
fn draw_figure(figure: &Figure, root: canvas::Area) -> Result<(), (String, canvas::DrawError)> {
    let sizes = Sizes::for_panel(figure.panel_width, figure.height);
    let body = match figure.title.is_empty() {
        true => root,
        false => {
            let size = fitted(
                &figure.title,
                sizes.title * 1.15,
                root.dim_in_pixel().0 as i32 - 16,
            );
            let titled = root.titled(&figure.title, style(size, panel::INK));
            titled.map_err(|e| (figure.title.clone(), e))?
        }
    };
    let areas = body.split_evenly((1, figure.panels.len()));
    for (k, (panel, area)) in figure.panels.iter().zip(&areas).enumerate() {
        let drawn = match panel {
            Panel::Heatmap(h) => heatmap::draw(area, h, &sizes),
            Panel::Lines(l) => lines::draw_lines(area, l, &sizes),
            Panel::Scatter(s) => lines::draw_scatter(area, s, &sizes),
        };
        drawn.map_err(|e| (panel.name(figure, k), e))?;
    }
    Ok(())
}

/// One PNG: panels of `panel_width` × `height` pixels laid out left to right under `title`
/// (which may be empty).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: String,
    pub panels: Vec<Panel>,
    pub panel_width: u32,
    pub height: u32,
}

/// One chart.
#[derive(Debug, Clone, PartialEq)]
pub enum Panel {
    /// A scalar field over a regular (x, y) grid.
    Heatmap(Heatmap),
    /// Curves y(x).
    Lines(Lines),
    /// Points without lines, in series.
    Scatter(Scatter),
}

/// What every panel has: a title (may be empty), axis labels with units, and whether each
/// axis is logarithmic.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PanelAxes {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
}

/// Points in series (each its own colour and shape, in the legend), curves drawn over them
/// (for example a Pareto front; black, in the legend), labelled markers (the text placed
/// clear of other labels) and highlights: points ringed and labelled in bold colour (for
/// example an operating point). A point with a non-finite coordinate is left out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scatter {
    pub axes: PanelAxes,
    pub series: Vec<Series>,
    pub curves: Vec<Curve>,
    pub markers: Vec<Marker>,
    pub highlights: Vec<Marker>,
}

/// One series of points, with its legend label.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// A scalar field `z[row][column]` on the grid `x` (columns) × `y` (rows), both increasing,
/// drawn as coloured cells with a colour bar labelled `z_label` (logarithmic with `log_z`,
/// where cells with z ≤ 0 are missing); `None` cells are drawn as a neutral grey, said so in
/// the legend. Contour `contours` levels are drawn and labelled; `curves` (for example a
/// boundary between regimes) and labelled `markers` (products from a catalogue) go over it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Heatmap {
    pub axes: PanelAxes,
    pub z_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<Vec<Option<f64>>>,
    pub log_z: bool,
    pub contours: Vec<f64>,
    pub curves: Vec<Curve>,
    pub markers: Vec<Marker>,
}

/// Curves y(x), each its own colour with a legend entry; labelled vertical reference lines
/// (`vlines`, at each marker's x: for example a depth of field) and labelled points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Lines {
    pub axes: PanelAxes,
    pub curves: Vec<Curve>,
    pub vlines: Vec<Marker>,
    pub markers: Vec<Marker>,
}

/// A polyline with a legend label, solid or dashed. Points with a non-finite coordinate
/// break the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
}

/// A labelled point (for [`Lines::vlines`], a labelled x position; `y` is ignored).
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    pub label: String,
    pub x: f64,
    pub y: f64,
}

/// A chart that could not be drawn, with the panel or figure title.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The data cannot be drawn as asked (empty, mismatched sizes, non-positive values on a
    /// log axis); the message says which.
    #[error("chart '{chart}': {reason}")]
    Data { chart: String, reason: String },
    /// The drawing backend failed.
    #[error("chart '{chart}': drawing failed: {reason}")]
    Backend { chart: String, reason: String },
}

impl Figure {
    /// A figure of `panels` under `title`, each panel `panel_width` × `height` pixels.
    pub fn new(
        title: impl Into<String>,
        panels: Vec<Panel>,
        (panel_width, height): (u32, u32),
    ) -> Figure {
        Figure {
            title: title.into(),
            panels,
            panel_width,
            height,
        }
    }
}

impl PanelAxes {
    /// A panel titled `title` with linear axes labelled `x_label` and `y_label`.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> PanelAxes {
        let (title, x_label, y_label) = (title.into(), x_label.into(), y_label.into());
        PanelAxes {
            title,
            x_label,
            y_label,
            log_x: false,
            log_y: false,
        }
    }

    /// The same panel with a logarithmic x axis when `log`.
    pub fn log_x(self, log: bool) -> PanelAxes {
        PanelAxes { log_x: log, ..self }
    }

    /// The same panel with a logarithmic y axis when `log`.
    pub fn log_y(self, log: bool) -> PanelAxes {
        PanelAxes { log_y: log, ..self }
    }
}

impl Panel {
    /// The panel's title, or its place in `figure` (panel `k`) when it has none.
    fn name(&self, figure: &Figure, k: usize) -> String {
        let title = match self {
            Panel::Heatmap(h) => &h.axes.title,
            Panel::Lines(l) => &l.axes.title,
            Panel::Scatter(s) => &s.axes.title,
        };
        match (title.is_empty(), figure.title.is_empty()) {
            (false, _) => title.clone(),
            (true, false) => format!("{}, panel {}", figure.title, k + 1),
            (true, true) => format!("panel {}", k + 1),
        }
    }
}

impl Curve {
    /// A solid curve through `points`, labelled `label` in the legend.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            label: label.into(),
            points,
            dashed: false,
        }
    }

    /// The same curve, dashed when `dashed`.
    pub fn dashed(self, dashed: bool) -> Curve {
        Curve { dashed, ..self }
    }
}

impl Marker {
    /// A point at `(x, y)` labelled `label`.
    pub fn new(label: impl Into<String>, x: f64, y: f64) -> Marker {
        Marker {
            label: label.into(),
            x,
            y,
        }
    }
}

impl Series {
    /// A series of `points` labelled `label` in the legend.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
        }
    }
}

/// Checks shared by the panels: every coordinate can go on its axes.
pub(crate) mod check {
    use super::{Curve, Marker};

    /// Largest coordinate magnitude accepted: the axis arithmetic (padding, cell edges)
    /// stays far from overflow.
    pub const MAX_ABS: f64 = 1e150;

    /// Every finite point of `curve` can go on the axes.
    pub fn curve(curve: &Curve, log_x: bool, log_y: bool) -> Result<(), String> {
        for (k, &(x, y)) in curve.points.iter().enumerate() {
            let name = format!("curve '{}' point {k}", curve.label);
            value(&name, "x", x, log_x)?;
            value(&name, "y", y, log_y)?;
        }
        Ok(())
    }

    /// A marker's position is finite and fits the axes (`log_y: None` for a vertical line,
    /// whose y is not used).
    pub fn marker(what: &str, m: &Marker, log_x: bool, log_y: Option<bool>) -> Result<(), String> {
        let name = format!("{what} '{}'", m.label);
        if !m.x.is_finite() || (log_y.is_some() && !m.y.is_finite()) {
            let (x, y) = (m.x, m.y);
            return Err(format!(
                "{name} is at ({x}, {y}): a marker needs a finite position"
            ));
        }
        value(&name, "x", m.x, log_x)?;
        log_y.map_or(Ok(()), |log_y| value(&name, "y", m.y, log_y))
    }

    /// A finite `v` fits the axis and, on a log axis, is positive (non-finite values break
    /// curves and are refused where they may not).
    fn value(name: &str, axis: &str, v: f64, log: bool) -> Result<(), String> {
        if v.is_finite() && v.abs() > MAX_ABS {
            return Err(format!(
                "{name} has {axis} = {v}, too large to plot (at most {MAX_ABS:e} in magnitude)"
            ));
        }
        if log && v.is_finite() && v <= 0.0 {
            return Err(format!(
                "{name} has {axis} = {v}, but the {axis} axis is logarithmic: values must be positive"
            ));
        }
        Ok(())
    }

    /// Grid coordinates: finite, fitting, increasing, positive on a log axis.
    pub fn grid(name: &str, v: &[f64], log: bool) -> Result<(), String> {
        if v.is_empty() {
            return Err(format!(
                "{name} is empty: the grid needs at least one {name} value"
            ));
        }
        for (k, &value) in v.iter().enumerate() {
            if !value.is_finite() {
                return Err(format!("{name}[{k}] = {value} is not a finite number"));
            }
            if value.abs() > MAX_ABS {
                return Err(format!("{name}[{k}] = {value} is too large to plot"));
            }
            if log && value <= 0.0 {
                return Err(format!(
                    "{name}[{k}] = {value}, but the {name} axis is logarithmic: values must be positive"
                ));
            }
            if k > 0 && value <= v[k - 1] {
                let (j, before) = (k - 1, v[k - 1]);
                return Err(format!(
                    "{name} must increase: {name}[{k}] = {value} is not above {name}[{j}] = {before}"
                ));
            }
        }
        Ok(())
    }
}
