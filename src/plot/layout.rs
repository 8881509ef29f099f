//! Panel layout shared by both chart kinds: the title strip, label areas sized from the
//! tick labels they will hold, tick counts that keep labels apart, and the axes: plotters
//! draws the axis lines, tick marks and grid, and this module the text (see [`font`]).

use plotters::coord::cartesian::Cartesian2d;
use plotters::prelude::*;

use super::axis::Axis;
use super::draw::{Area, DrawError, Frame, INK, backend};
use super::font::{self, Direction, Sizes};
use super::{PanelAxes, PlotError};

/// A chart on the bitmap with [`Axis`] coordinates.
pub(crate) type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<Axis, Axis>>;

/// Draws `title` centred at the top of `area` (shrunk to fit its width) and returns the
/// area below it; an empty title takes no room.
pub(crate) fn titled<'b>(
    area: &Area<'b>,
    title: &str,
    size: f64,
    sizes: &Sizes,
) -> Result<Area<'b>, DrawError> {
    if title.is_empty() {
        return Ok(area.clone());
    }
    let (w, _) = area.dim_in_pixel();
    let room = f64::from(w) - 2.0 * f64::from(sizes.px(8.0));
    let natural = f64::from(font::width(title, size));
    let size = if natural > room && natural > 0.0 {
        (size * room / natural).max(8.0)
    } else {
        size
    };
    let top = sizes.px(8.0);
    let tw = font::width(title, size);
    font::draw_text(
        area,
        title,
        size,
        INK,
        ((w as i32 - tw) / 2, font::anchor_y(top, size)),
        Direction::Right,
    )?;
    let strip = top + font::ink_height(size) + sizes.px(4.0);
    Ok(area.split_vertically(strip).1)
}

/// The data extent of a panel: x and y, least and greatest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Extent {
    /// Least x.
    pub x0: f64,
    /// Greatest x.
    pub x1: f64,
    /// Least y.
    pub y0: f64,
    /// Greatest y.
    pub y1: f64,
}

impl Extent {
    /// The extent of `points`, taken in order; `None` if there are none.
    pub fn of(points: impl IntoIterator<Item = (f64, f64)>) -> Option<Extent> {
        let mut points = points.into_iter().peekable();
        points.peek()?;
        let mut e = Extent {
            x0: f64::MAX,
            x1: f64::MIN,
            y0: f64::MAX,
            y1: f64::MIN,
        };
        points.for_each(|p| e.take(p));
        Some(e)
    }

    /// Widen to take in the point `(x, y)`.
    pub fn take(&mut self, (x, y): (f64, f64)) {
        self.take_x(x);
        self.y0 = self.y0.min(y);
        self.y1 = self.y1.max(y);
    }

    /// Widen to take in `x` (a vertical line).
    pub fn take_x(&mut self, x: f64) {
        self.x0 = self.x0.min(x);
        self.x1 = self.x1.max(x);
    }
}

/// The margins [`open_panel`] leaves around the data, as fractions of the extent along each
/// axis.
pub(crate) struct Margins {
    /// Along x.
    pub x: f64,
    /// Along y.
    pub y: f64,
}

/// Draws a panel's title, then its axes (lines, ticks, grid and labels) around `extent` on
/// `area`; returns the plotting area inside the axes and its frame, for the data.
pub(crate) fn open_panel<'b>(
    area: &Area<'b>,
    axes: &PanelAxes,
    margins: Margins,
    extent: Extent,
    sizes: &Sizes,
) -> Result<(Area<'b>, Frame), PlotError> {
    let be = backend(&axes.title);
    let body = titled(area, &axes.title, sizes.title, sizes).map_err(&be)?;
    let x_axis = Axis::padded(extent.x0, extent.x1, axes.log_x, margins.x);
    let y_axis = Axis::padded(extent.y0, extent.y1, axes.log_y, margins.y);
    let layout = Layout::new(&x_axis, &y_axis, body.dim_in_pixel(), sizes);
    let mut chart = layout.build(&body, x_axis, y_axis).map_err(&be)?;
    let plot = chart.plotting_area().strip_coord_spec();
    let frame = Frame::on(x_axis, y_axis, &plot, &body);
    layout
        .draw_axes(
            &mut chart,
            &body,
            &frame,
            &axes.x_label,
            &axes.y_label,
            true,
            sizes,
        )
        .map_err(&be)?;
    Ok((plot, frame))
}

/// How many major ticks a vertical axis `plot_h` pixels long has room for.
pub(crate) fn vertical_ticks(plot_h: i32, sizes: &Sizes) -> usize {
    ((f64::from(plot_h) / (3.2 * sizes.tick)) as usize).clamp(2, 10)
}

/// The width of the widest of `axis`'s labels for `ticks`, pixels (0 without ticks).
pub(crate) fn widest_label(axis: &Axis, ticks: &[f64], sizes: &Sizes) -> i32 {
    ticks
        .iter()
        .map(|&v| font::width(&axis.label(v), sizes.tick))
        .max()
        .unwrap_or(0)
}

/// Label-area sizes, margins and tick counts for a chart on an area.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    /// Labelled ticks wanted along x.
    pub nx: usize,
    /// Labelled ticks wanted along y.
    pub ny: usize,
    /// Height of the label area under the chart.
    pub x_area: i32,
    /// Width of the label area left of the chart.
    pub y_area: i32,
    /// Margin above the chart.
    pub top: i32,
    /// Margin left of the y label area.
    pub left: i32,
    /// Margin right of the chart.
    pub right: i32,
    /// Tick mark length.
    pub tick: i32,
    /// Space between a tick mark and its label, and between tick labels and axis label.
    pub gap: i32,
}

impl Layout {
    /// The layout for axes `x`, `y` drawn on an area of `w` × `h` pixels.
    pub fn new(x: &Axis, y: &Axis, (w, h): (u32, u32), sizes: &Sizes) -> Layout {
        let tick = sizes.px(5.0);
        let gap = sizes.px(5.0);
        let top = sizes.px(10.0);
        let left = sizes.px(8.0);
        let right = sizes.px(18.0);
        let x_area = tick
            + gap
            + font::ink_height(sizes.tick)
            + gap
            + font::ink_height(sizes.label)
            + sizes.px(3.0);
        let plot_h = h as i32 - top - x_area;
        let ny = vertical_ticks(plot_h, sizes);
        let y_labels_w = widest_label(y, &y.major_ticks(ny), sizes);
        let y_area = tick + gap + y_labels_w + 2 * gap + font::ink_height(sizes.label);
        let plot_w = w as i32 - left - y_area - right;
        let mut nx = ((f64::from(plot_w) / (5.0 * sizes.tick)) as usize).clamp(2, 12);
        // Fewer ticks until their labels have room between them.
        while nx > 2 {
            let ticks = x.major_ticks(nx);
            let widest = widest_label(x, &ticks, sizes);
            let spacing = if ticks.len() > 1 {
                f64::from(plot_w) * (x.frac(ticks[1]) - x.frac(ticks[0])).abs()
            } else {
                f64::INFINITY
            };
            if spacing >= f64::from(widest) + 2.0 * sizes.tick {
                break;
            }
            nx -= 1;
        }
        Layout {
            nx,
            ny,
            x_area,
            y_area,
            top,
            left,
            right,
            tick,
            gap,
        }
    }

    /// Builds the chart on `area`.
    pub fn build<'a, 'b>(
        &self,
        area: &'a Area<'b>,
        x: Axis,
        y: Axis,
    ) -> Result<Chart<'a, 'b>, DrawError> {
        ChartBuilder::on(area)
            .margin_top(self.top)
            .margin_left(self.left)
            .margin_right(self.right)
            .x_label_area_size(self.x_area)
            .y_label_area_size(self.y_area)
            .build_cartesian_2d(x, y)
    }

    /// Draws axis lines, tick marks and (when `grid`) grid lines with plotters, then the
    /// tick labels and axis labels on `area`, the area the chart was built on.
    #[allow(clippy::too_many_arguments)]
    pub fn draw_axes(
        &self,
        chart: &mut Chart,
        area: &Area,
        frame: &Frame,
        x_label: &str,
        y_label: &str,
        grid: bool,
        sizes: &Sizes,
    ) -> Result<(), DrawError> {
        let blank = |_: &f64| String::new();
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(self.nx)
            .y_labels(self.ny)
            .x_label_formatter(&blank)
            .y_label_formatter(&blank)
            .axis_style(INK.stroke_width(1))
            .set_all_tick_mark_size(self.tick)
            .bold_line_style(RGBColor(200, 200, 200).stroke_width(1))
            .light_line_style(RGBColor(236, 236, 236).stroke_width(1))
            .max_light_lines(9);
        if !grid {
            mesh.disable_mesh();
        }
        mesh.draw()?;

        let (ox, oy) = frame.origin;
        let tick_ink = font::ink_height(sizes.tick);
        let x_ink_top = oy + frame.h + self.tick + self.gap;
        for v in frame.x.major_ticks(self.nx) {
            let text = frame.x.label(v);
            let cx = ox + frame.px_x(v).round() as i32;
            let w = font::width(&text, sizes.tick);
            font::draw_text(
                area,
                &text,
                sizes.tick,
                INK,
                (cx - w / 2, font::anchor_y(x_ink_top, sizes.tick)),
                Direction::Right,
            )?;
        }
        let desc_w = font::width(x_label, sizes.label);
        font::draw_text(
            area,
            x_label,
            sizes.label,
            INK,
            (
                ox + (frame.w - desc_w) / 2,
                font::anchor_y(x_ink_top + tick_ink + self.gap, sizes.label),
            ),
            Direction::Right,
        )?;
        let right_edge = ox - self.tick - self.gap;
        for v in frame.y.major_ticks(self.ny) {
            let text = frame.y.label(v);
            let cy = oy + frame.px_y(v).round() as i32;
            tick_label_y(
                area,
                &text,
                sizes.tick,
                right_edge - font::width(&text, sizes.tick),
                cy,
            )?;
        }
        let desc_w = font::width(y_label, sizes.label);
        vertical_text(
            area,
            y_label,
            sizes.label,
            self.left,
            oy + (frame.h + desc_w) / 2,
        )
    }
}

/// Draws a tick label with its left end at `x`, its digits centred on `centre_y`.
pub(crate) fn tick_label_y(
    area: &Area,
    text: &str,
    size: f64,
    x: i32,
    centre_y: i32,
) -> Result<(), DrawError> {
    // Digits span from 0.126 · size above the anchor to 0.5 · size below it.
    let anchor = centre_y - (0.187 * size).round() as i32;
    font::draw_text(area, text, size, INK, (x, anchor), Direction::Right)
}

/// Draws `text` reading upwards with its ink's left edge at `ink_left` and its start
/// (bottom end) at `bottom`.
pub(crate) fn vertical_text(
    area: &Area,
    text: &str,
    size: f64,
    ink_left: i32,
    bottom: i32,
) -> Result<(), DrawError> {
    font::draw_text(
        area,
        text,
        size,
        INK,
        (ink_left + (font::INK_TOP * size).round() as i32, bottom),
        Direction::Up,
    )
}
