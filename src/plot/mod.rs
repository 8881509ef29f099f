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
    let mut buffer = vec![255u8; width as usize * height as usize * 3];
    draw_figure(figure, &mut buffer, (width, height)).map_err(|(chart, e)| PlotError::Backend {
        chart,
        reason: e.to_string(),
    })?;
    let image = image::RgbImage::from_raw(width, height, buffer)
        .expect("the buffer holds width x height RGB pixels");
    encode_png(&image.into()).map_err(|e| PlotError::Backend {
        chart: figure.title.clone(),
        reason: format!("PNG encoding failed: {e}"),
    })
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
    if figure.panels.is_empty() {
        return Err(data("the figure has no panels".into()));
    }
    if figure.panel_width < MIN_PANEL.0 || figure.height < MIN_PANEL.1 {
        return Err(data(format!(
            "panels of {} x {} px are too small to label: use at least {} x {} px",
            figure.panel_width, figure.height, MIN_PANEL.0, MIN_PANEL.1
        )));
    }
    let width = u32::try_from(figure.panels.len())
        .ok()
        .and_then(|n| n.checked_mul(figure.panel_width))
        .filter(|&w| w <= MAX_SIDE && figure.height <= MAX_SIDE)
        .ok_or_else(|| {
            data(format!(
                "{} panels of {} x {} px exceed the largest figure, {MAX_SIDE} px a side",
                figure.panels.len(),
                figure.panel_width,
                figure.height
            ))
        })?;
    for (k, panel) in figure.panels.iter().enumerate() {
        panel.check().map_err(|reason| PlotError::Data {
            chart: panel.name(figure, k),
            reason,
        })?;
    }
    Ok((width, figure.height))
}

/// Draws the checked `figure` into an RGB buffer of `size` pixels; a failure names the
/// panel it happened in.
fn draw_figure(
    figure: &Figure,
    buffer: &mut [u8],
    size: (u32, u32),
) -> Result<(), (String, canvas::DrawError)> {
    let root = Canvas::area(buffer, size);
    let at_figure = |e| (figure.title.clone(), e);
    let sizes = Sizes::for_panel(figure.panel_width, figure.height);
    let body = if figure.title.is_empty() {
        root.clone()
    } else {
        let size = fitted(&figure.title, sizes.title * 1.15, size.0 as i32 - 16);
        root.titled(&figure.title, style(size, panel::INK))
            .map_err(at_figure)?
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
    root.present().map_err(at_figure)
}

/// One PNG: panels laid out left to right.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Printed above the panels (may be empty).
    pub title: String,
    /// The panels, left to right.
    pub panels: Vec<Panel>,
    /// Width of one panel, pixels.
    pub panel_width: u32,
    /// Height, pixels.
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

/// What every panel has: a title, axis labels and the scale of each axis.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PanelAxes {
    /// Panel title (may be empty).
    pub title: String,
    /// Axis label along x, with units.
    pub x_label: String,
    /// Axis label along y, with units.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
}

impl PanelAxes {
    /// A panel titled `title` with linear axes labelled `x_label` and `y_label`.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> PanelAxes {
        PanelAxes {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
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

/// Points in series (each its own colour and shape, in the legend), curves drawn over them
/// (for example a Pareto front) and labelled, highlighted points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scatter {
    /// Title, axis labels and axis scales.
    pub axes: PanelAxes,
    /// The series of points; a point with a non-finite coordinate is left out.
    pub series: Vec<Series>,
    /// Curves over the points, in the legend (black, dashed or solid).
    pub curves: Vec<Curve>,
    /// Labelled points drawn over the series (the text placed clear of other labels).
    pub markers: Vec<Marker>,
    /// Points ringed and labelled in bold colour (for example an operating point), in the
    /// legend by their label.
    pub highlights: Vec<Marker>,
}

/// One series of points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
}

/// A scalar field z(x, y) on a grid, drawn as coloured cells with a colour bar, optional
/// contour lines, overlaid curves and labelled markers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Heatmap {
    /// Title, axis labels and axis scales.
    pub axes: PanelAxes,
    /// Colour bar label, with units.
    pub z_label: String,
    /// Grid coordinates along x (increasing), one per column.
    pub x: Vec<f64>,
    /// Grid coordinates along y (increasing), one per row.
    pub y: Vec<f64>,
    /// z[row][column]; `None` where the value does not exist (drawn as a neutral grey and
    /// said so in the legend).
    pub z: Vec<Vec<Option<f64>>>,
    /// Logarithmic colour scale (cells with z ≤ 0 are then drawn as missing).
    pub log_z: bool,
    /// Contour levels to draw and label (empty: none).
    pub contours: Vec<f64>,
    /// Curves drawn over the field (for example a boundary between regimes).
    pub curves: Vec<Curve>,
    /// Labelled points (for example products from a catalogue).
    pub markers: Vec<Marker>,
}

/// Curves y(x) with a legend.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Lines {
    /// Title, axis labels and axis scales.
    pub axes: PanelAxes,
    /// The curves; each gets its own colour and a legend entry.
    pub curves: Vec<Curve>,
    /// Vertical reference lines at x, labelled (for example a depth of field).
    pub vlines: Vec<Marker>,
    /// Labelled points.
    pub markers: Vec<Marker>,
}

/// A polyline with a legend label. Points with a non-finite coordinate break the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Dashed instead of solid.
    pub dashed: bool,
}

/// A labelled point (or, for `Lines::vlines`, a labelled x position; `y` is ignored).
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Text beside it.
    pub label: String,
    /// Position.
    pub x: f64,
    /// Position.
    pub y: f64,
}

/// A chart that could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The data cannot be drawn as asked (empty, mismatched sizes, non-positive values on a
    /// log axis); the message says which.
    #[error("chart '{chart}': {reason}")]
    Data {
        /// The panel or figure title.
        chart: String,
        /// What is wrong.
        reason: String,
    },
    /// The drawing backend failed.
    #[error("chart '{chart}': drawing failed: {reason}")]
    Backend {
        /// The panel or figure title.
        chart: String,
        /// The backend's message.
        reason: String,
    },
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

impl Panel {
    fn axes(&self) -> &PanelAxes {
        match self {
            Panel::Heatmap(h) => &h.axes,
            Panel::Lines(l) => &l.axes,
            Panel::Scatter(s) => &s.axes,
        }
    }

    /// Why the panel cannot be drawn, if it cannot.
    fn check(&self) -> Result<(), String> {
        match self {
            Panel::Heatmap(h) => heatmap::check_heatmap(h),
            Panel::Lines(l) => lines::check_lines(l),
            Panel::Scatter(s) => lines::check_scatter(s),
        }
    }

    /// The panel's title, or its place in `figure` (panel `k`) when it has none.
    fn name(&self, figure: &Figure, k: usize) -> String {
        match (self.axes().title.is_empty(), figure.title.is_empty()) {
            (false, _) => self.axes().title.clone(),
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
            point(&name, (x, y), log_x, Some(log_y))?;
        }
        Ok(())
    }

    /// A marker's position is finite and fits the axes (`log_y: None` for a vertical line,
    /// whose y is not used).
    pub fn marker(what: &str, m: &Marker, log_x: bool, log_y: Option<bool>) -> Result<(), String> {
        let name = format!("{what} '{}'", m.label);
        if !m.x.is_finite() || (log_y.is_some() && !m.y.is_finite()) {
            return Err(format!(
                "{name} is at ({}, {}): a marker needs a finite position",
                m.x, m.y
            ));
        }
        point(&name, (m.x, m.y), log_x, log_y)
    }

    fn point(
        name: &str,
        (x, y): (f64, f64),
        log_x: bool,
        log_y: Option<bool>,
    ) -> Result<(), String> {
        let values = [("x", x, Some(log_x)), ("y", y, log_y)];
        for (axis, v, log) in values.into_iter().filter(|v| v.2.is_some()) {
            if v.is_finite() && v.abs() > MAX_ABS {
                return Err(format!(
                    "{name} has {axis} = {v}, too large to plot (at most {MAX_ABS:e} in magnitude)"
                ));
            }
            if log == Some(true) && v.is_finite() && v <= 0.0 {
                return Err(format!(
                    "{name} has {axis} = {v}, but the {axis} axis is logarithmic: values must be positive"
                ));
            }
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
                return Err(format!(
                    "{name} must increase: {name}[{k}] = {value} is not above {name}[{}] = {}",
                    k - 1,
                    v[k - 1]
                ));
            }
        }
        Ok(())
    }
}
