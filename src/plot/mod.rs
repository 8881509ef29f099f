//! Charts as PNG bytes (plotters, bitmap backend, a bundled DejaVu Sans font so that charts
//! render on a machine with no system fonts). The caller decides where the bytes go.
//!
//! A [`Figure`] is one PNG: one or more [`Panel`]s side by side, each a heatmap or a line
//! chart. Values are plain numbers in the units their axis labels state.
//!
//! [`render_png`] checks every panel before drawing any, so bad data gives
//! [`PlotError::Data`] naming the panel and the fault, never a half-drawn chart. Non-finite
//! heatmap values are drawn as missing; non-finite curve points break the curve.

mod axis;
mod contour;
mod draw;
mod font;
mod heatmap;
mod layout;
mod lines;
mod scatter;
mod sheet;

use plotters::prelude::*;

use self::draw::backend;
use self::font::Sizes;
pub use self::sheet::{SheetRow, contact_sheet};

/// Smallest panel that leaves room for titles, tick labels and axis labels, pixels.
pub const MIN_PANEL: (u32, u32) = (240, 180);
/// Largest figure side, pixels (keeps the RGB buffer below a gigabyte).
pub const MAX_SIDE: u32 = 16_384;

/// Draws `figure` and returns it encoded as PNG.
pub fn render_png(figure: &Figure) -> Result<Vec<u8>, PlotError> {
    let (width, height) = check_figure(figure)?;
    font::ensure_registered().map_err(|e| match e {
        PlotError::Backend { reason, .. } => PlotError::Backend {
            chart: figure.title.clone(),
            reason,
        },
        other => other,
    })?;
    let mut buffer = vec![0u8; width as usize * height as usize * 3];
    draw_figure(figure, &mut buffer, (width, height))?;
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
        let (title, result) = match panel {
            Panel::Heatmap(h) => (&h.axes.title, heatmap::check(h)),
            Panel::Lines(l) => (&l.axes.title, lines::check(l)),
            Panel::Scatter(s) => (&s.axes.title, scatter::check(s)),
        };
        result.map_err(|reason| PlotError::Data {
            chart: match (title.is_empty(), figure.title.is_empty()) {
                (false, _) => title.clone(),
                (true, false) => format!("{}, panel {}", figure.title, k + 1),
                (true, true) => format!("panel {}", k + 1),
            },
            reason,
        })?;
    }
    Ok((width, figure.height))
}

/// Draws the checked `figure` into an RGB buffer of `size` pixels.
fn draw_figure(figure: &Figure, buffer: &mut [u8], size: (u32, u32)) -> Result<(), PlotError> {
    let be = backend(&figure.title);
    let root = BitMapBackend::with_buffer(buffer, size).into_drawing_area();
    root.fill(&WHITE).map_err(&be)?;
    let sizes = Sizes::for_panel(figure.panel_width, figure.height);
    let body = layout::titled(&root, &figure.title, sizes.title * 1.15, &sizes).map_err(&be)?;
    let areas = body.split_evenly((1, figure.panels.len()));
    for (panel, area) in figure.panels.iter().zip(&areas) {
        match panel {
            Panel::Heatmap(h) => heatmap::draw(area, h, &sizes)?,
            Panel::Lines(l) => lines::draw(area, l, &sizes)?,
            Panel::Scatter(s) => scatter::draw(area, s, &sizes)?,
        }
    }
    root.present().map_err(&be)?;
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. of the paper's Fig. 16 setting: the SLM at the distance `d` where a hologram of
    /// pitch `p` diffracts 532 nm light over a 10 mm eye box, and the field of view an SLM
    /// of width `w` subtends from there.
    fn fov_deg(pitch_um: f64, width_mm: f64) -> Option<f64> {
        let sin = 0.532 / (2.0 * pitch_um);
        if sin >= 1.0 {
            return None;
        }
        let d_mm = 10.0 / (2.0 * sin.asin().tan());
        Some((2.0 * (width_mm / (2.0 * d_mm)).atan()).to_degrees())
    }

    fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
            .collect()
    }

    fn fig16(n: usize, log_x: bool) -> Heatmap {
        let x = if log_x {
            linspace(0.0, 1.0, n)
                .into_iter()
                .map(|t| 10f64.powf(t))
                .collect()
        } else {
            linspace(1.0, 10.0, n)
        };
        let y = linspace(5.0, 100.0, n);
        let z = y
            .iter()
            .map(|&w| x.iter().map(|&p| fov_deg(p, w)).collect())
            .collect();
        // A divider: where the SLM is as wide as it is far from the eye box.
        let divider = Curve {
            label: "SLM width = distance".into(),
            points: linspace(1.0, 10.0, 60)
                .into_iter()
                .map(|p| {
                    let sin: f64 = 0.532 / (2.0 * p);
                    (p, 10.0 / (2.0 * sin.asin().tan()))
                })
                .collect(),
            dashed: true,
        };
        let marker = |label: &str, x: f64, y: f64| Marker {
            label: label.into(),
            x,
            y,
        };
        Heatmap {
            axes: PanelAxes::new(
                "Field of view of an SLM at its eye-box distance",
                "pixel pitch (um)",
                "SLM width (mm)",
            )
            .log_x(log_x),
            z_label: "field of view (deg)".into(),
            x,
            y,
            z,
            log_z: false,
            contours: (1..=14).map(|k| 10.0 * f64::from(k)).collect(),
            curves: vec![divider],
            markers: vec![
                marker("PLUTO 8 um", 8.0, 15.36),
                marker("GAEA 3.74 um", 3.74, 15.36),
                marker("LETO 6.4 um", 6.4, 12.29),
                marker("Meadowlark 9.2 um", 9.2, 17.6),
                marker("4K LCoS 3.74 um", 3.74, 14.3),
            ],
        }
    }

    fn loglog() -> Lines {
        let depths = linspace(-1.0, 1.3, 80)
            .into_iter()
            .map(|t| 10f64.powf(t))
            .collect::<Vec<_>>();
        let curves = [1.0, 2.0, 3.74, 4.5, 6.4, 8.0]
            .iter()
            .enumerate()
            .map(|(k, &pitch)| Curve {
                label: format!("pitch {pitch} um"),
                points: depths
                    .iter()
                    .map(|&d| {
                        // A gap in one curve: points with a non-finite value break it.
                        if k == 2 && (1.0..1.6).contains(&d) {
                            (d, f64::NAN)
                        } else {
                            (
                                d,
                                pitch * 0.02 * d.powf(1.0 + 0.1 * k as f64) + 1e-3 * pitch,
                            )
                        }
                    })
                    .collect(),
                dashed: k == 5,
            })
            .collect();
        Lines {
            axes: PanelAxes::new(
                "Spot size against focus depth",
                "focus depth (m)",
                "spot size (mm)",
            )
            .log_x(true)
            .log_y(true),
            curves,
            vlines: vec![
                Marker {
                    label: "depth of field".into(),
                    x: 0.5,
                    y: 0.0,
                },
                Marker {
                    label: "hyperfocal".into(),
                    x: 6.0,
                    y: 0.0,
                },
            ],
            markers: vec![Marker {
                label: "design point".into(),
                x: 2.0,
                y: 0.2,
            }],
        }
    }

    /// Fig. 16 down to pitches below half the wavelength, where no angle exists.
    fn missing() -> Heatmap {
        let x: Vec<f64> = linspace(-0.8, 1.0, 90)
            .into_iter()
            .map(|t| 10f64.powf(t))
            .collect();
        let y = linspace(5.0, 100.0, 60);
        let z = y
            .iter()
            .map(|&w| x.iter().map(|&p| fov_deg(p, w)).collect())
            .collect();
        let base = fig16(2, false);
        Heatmap {
            axes: PanelAxes {
                title: "Field of view, pitch below λ/2 has none".into(),
                log_x: true,
                ..base.axes
            },
            x,
            y,
            z,
            markers: vec![Marker {
                label: "edge marker 9.9 um".into(),
                x: 9.9,
                y: 60.0,
            }],
            curves: vec![],
            ..base
        }
    }

    /// Twelve curves on linear axes, one with a gap, a vline at the right edge.
    fn twelve() -> Lines {
        let x = linspace(0.0, 10.0, 50);
        Lines {
            axes: PanelAxes::new("Twelve curves", "eye relief (mm)", "eye box (mm)"),
            curves: (0..12)
                .map(|k| Curve {
                    label: format!("design {k}"),
                    points: x
                        .iter()
                        .map(|&x| (x, (x * 0.4 + k as f64 * 0.3).sin() + 0.25 * k as f64))
                        .collect(),
                    dashed: false,
                })
                .collect(),
            vlines: vec![Marker {
                label: "limit".into(),
                x: 9.8,
                y: 0.0,
            }],
            markers: vec![Marker {
                label: "right edge".into(),
                x: 10.0,
                y: 1.0,
            }],
        }
    }

    fn figure(panels: Vec<Panel>) -> Figure {
        Figure {
            title: String::new(),
            panels,
            panel_width: 800,
            height: 600,
        }
    }

    /// Decodes `png` and returns its size and the number of distinct colours.
    fn decode(png: &[u8]) -> (u32, u32, usize) {
        let img = image::load_from_memory_with_format(png, image::ImageFormat::Png)
            .expect("render_png returns a valid PNG")
            .to_rgb8();
        let colours: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
        (img.width(), img.height(), colours.len())
    }

    #[test]
    fn heatmap_renders_to_a_png_of_the_right_size() {
        let png = render_png(&figure(vec![Panel::Heatmap(fig16(40, false))])).unwrap();
        let (w, h, colours) = decode(&png);
        assert_eq!((w, h), (800, 600));
        assert!(
            colours > 200,
            "only {colours} colours: the heatmap looks blank"
        );
    }

    #[test]
    fn line_chart_renders_to_a_png_of_the_right_size() {
        let png = render_png(&figure(vec![Panel::Lines(loglog())])).unwrap();
        let (w, h, colours) = decode(&png);
        assert_eq!((w, h), (800, 600));
        assert!(
            colours > 50,
            "only {colours} colours: the chart looks blank"
        );
    }

    #[test]
    fn panels_sit_side_by_side_under_the_figure_title() {
        let mut fig = figure(vec![
            Panel::Heatmap(fig16(20, true)),
            Panel::Lines(loglog()),
        ]);
        fig.title = "Two panels".into();
        fig.panel_width = 500;
        fig.height = 400;
        let (w, h, colours) = decode(&render_png(&fig).unwrap());
        assert_eq!((w, h), (1000, 400));
        assert!(colours > 100);
    }

    fn data_error(fig: &Figure) -> String {
        match render_png(fig) {
            Err(PlotError::Data { reason, .. }) => reason,
            other => panic!("expected a data error, got {other:?}"),
        }
    }

    #[test]
    fn bad_data_is_a_data_error_not_a_panic() {
        assert!(data_error(&figure(vec![])).contains("no panels"));

        let mut h = fig16(10, false);
        h.z.pop();
        assert!(data_error(&figure(vec![Panel::Heatmap(h)])).contains("rows"));

        let mut h = fig16(10, false);
        h.z[3].pop();
        assert!(data_error(&figure(vec![Panel::Heatmap(h)])).contains("z row 3"));

        let mut h = fig16(10, false);
        h.x.clear();
        assert!(data_error(&figure(vec![Panel::Heatmap(h)])).contains("x is empty"));

        let mut h = fig16(10, false);
        h.z = vec![vec![None; 10]; 10];
        assert!(data_error(&figure(vec![Panel::Heatmap(h)])).contains("no finite value"));

        let mut h = fig16(10, false);
        h.axes.log_y = true;
        h.y[0] = 0.0;
        assert!(data_error(&figure(vec![Panel::Heatmap(h)])).contains("logarithmic"));

        let mut l = loglog();
        l.curves[1].points[4].1 = -2.0;
        let reason = data_error(&figure(vec![Panel::Lines(l)]));
        assert!(
            reason.contains("pitch 2 um") && reason.contains("logarithmic"),
            "{reason}"
        );

        let mut l = loglog();
        l.vlines[0].x = 0.0;
        assert!(data_error(&figure(vec![Panel::Lines(l)])).contains("vertical line"));

        let mut l = loglog();
        l.curves.clear();
        assert!(data_error(&figure(vec![Panel::Lines(l)])).contains("no curves"));

        let mut l = loglog();
        for c in &mut l.curves {
            c.points = vec![(f64::NAN, 1.0)];
        }
        assert!(data_error(&figure(vec![Panel::Lines(l)])).contains("nothing to draw"));

        let mut l = loglog();
        l.markers[0].x = 1e200;
        assert!(data_error(&figure(vec![Panel::Lines(l)])).contains("too large"));

        let mut h = fig16(10, false);
        h.axes.title.clear();
        h.x.reverse();
        match render_png(&figure(vec![Panel::Lines(loglog()), Panel::Heatmap(h)])) {
            Err(PlotError::Data { chart, reason }) => {
                assert_eq!(chart, "panel 2");
                assert!(reason.contains("x must increase"), "{reason}");
            }
            other => panic!("expected a data error, got {other:?}"),
        }

        let mut fig = figure(vec![Panel::Lines(loglog())]);
        fig.panel_width = 10;
        assert!(data_error(&fig).contains("too small"));
    }

    #[test]
    fn degenerate_but_valid_data_renders() {
        // One cell, a constant field, one point per curve.
        let h = Heatmap {
            axes: PanelAxes::new("", "x", "y").log_x(true),
            z_label: "z".into(),
            x: vec![1.0],
            y: vec![2.0],
            z: vec![vec![Some(3.0)]],
            log_z: false,
            contours: vec![3.0],
            curves: vec![],
            markers: vec![],
        };
        let l = Lines {
            axes: PanelAxes::new("flat", "x", "y"),
            curves: vec![Curve {
                label: "one point".into(),
                points: vec![(1.0, 1.0)],
                dashed: false,
            }],
            vlines: vec![],
            markers: vec![],
        };
        let mut fig = figure(vec![Panel::Heatmap(h), Panel::Lines(l)]);
        fig.panel_width = 300;
        fig.height = 200;
        let (w, h, _) = decode(&render_png(&fig).unwrap());
        assert_eq!((w, h), (600, 200));
    }

    /// Writes the sample charts to /tmp for looking at them:
    /// `cargo test --release --lib plot::tests::write_samples -- --ignored --nocapture`.
    #[test]
    #[ignore = "writes PNGs to /tmp for inspection"]
    fn write_samples() {
        let samples = [
            ("fig16", figure(vec![Panel::Heatmap(fig16(200, false))])),
            ("fig16_logx", figure(vec![Panel::Heatmap(fig16(60, true))])),
            ("loglog", figure(vec![Panel::Lines(loglog())])),
            ("missing", figure(vec![Panel::Heatmap(missing())])),
            ("twelve", figure(vec![Panel::Lines(twelve())])),
            (
                "large_logy",
                Figure {
                    title: String::new(),
                    panels: vec![Panel::Heatmap({
                        let mut h = fig16(120, true);
                        h.axes.log_y = true;
                        h
                    })],
                    panel_width: 1600,
                    height: 1200,
                },
            ),
            (
                "two_panels",
                Figure {
                    title: "Design space at 532 nm".into(),
                    panels: vec![Panel::Heatmap(fig16(80, false)), Panel::Lines(loglog())],
                    panel_width: 640,
                    height: 480,
                },
            ),
        ];
        for (name, fig) in samples {
            let start = std::time::Instant::now();
            let png = render_png(&fig).unwrap();
            println!("{name}: {:?}", start.elapsed());
            std::fs::write(
                std::env::temp_dir().join(format!("holodesign_{name}.png")),
                &png,
            )
            .unwrap();
            if name == "fig16" {
                // Text rendering up close: marker labels, ticks.
                let img = image::load_from_memory(&png).unwrap().to_rgb8();
                for (k, (x, y)) in [(130, 440), (0, 30), (640, 30), (480, 440)]
                    .into_iter()
                    .enumerate()
                {
                    let crop = image::imageops::crop_imm(&img, x, y, 320, 160).to_image();
                    let zoom = image::imageops::resize(
                        &crop,
                        960,
                        480,
                        image::imageops::FilterType::Nearest,
                    );
                    zoom.save(std::env::temp_dir().join(format!("holodesign_fig16_zoom{k}.png")))
                        .unwrap();
                }
            }
        }
    }
}
