//! Charts as PNG bytes (plotters, bitmap backend, a bundled DejaVu Sans font so that charts
//! render on a machine with no system fonts). The caller decides where the bytes go.
//!
//! A [`Figure`] is one PNG: one or more [`Panel`]s side by side, each a heatmap or a line
//! chart. Values are plain numbers in the units their axis labels state.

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
}

/// A scalar field z(x, y) on a grid, drawn as coloured cells with a colour bar, optional
/// contour lines, overlaid curves and labelled markers.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Panel title.
    pub title: String,
    /// Axis labels, with units.
    pub x_label: String,
    /// Axis labels, with units.
    pub y_label: String,
    /// Colour bar label, with units.
    pub z_label: String,
    /// Grid coordinates along x (increasing), one per column.
    pub x: Vec<f64>,
    /// Grid coordinates along y (increasing), one per row.
    pub y: Vec<f64>,
    /// z[row][column]; `None` where the value does not exist (drawn as a neutral grey and
    /// said so in the legend).
    pub z: Vec<Vec<Option<f64>>>,
    /// Logarithmic axes.
    pub log_x: bool,
    /// Logarithmic axes.
    pub log_y: bool,
    /// Contour levels to draw and label (empty: none).
    pub contours: Vec<f64>,
    /// Curves drawn over the field (for example a boundary between regimes).
    pub curves: Vec<Curve>,
    /// Labelled points (for example products from a catalogue).
    pub markers: Vec<Marker>,
}

/// Curves y(x) with a legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Lines {
    /// Panel title.
    pub title: String,
    /// Axis labels, with units.
    pub x_label: String,
    /// Axis labels, with units.
    pub y_label: String,
    /// Logarithmic axes.
    pub log_x: bool,
    /// Logarithmic axes.
    pub log_y: bool,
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
