//! The drawing surface: an RGB buffer as a plotters backend, with text laid out by ab_glyph.
//!
//! plotters 0.3.7's ab_glyph text moves each glyph by its advance but never applies the
//! outline's `px_bounds().min.x`, so side bearings are lost: narrow glyphs (`i`, `.`, `T`)
//! drift left and words look broken ("pi xel"). [`Canvas`] draws shapes with plotters' own
//! rasterisers and lays text out itself (advances, kerning, each glyph inside its own pixel
//! bounds); every chart text goes through it, plotters' titles, ticks and legends included.
//! A line of text at size `s` is `s` pixels high, from the ascent line to the descent line.

use std::cell::RefCell;
use std::convert::Infallible;
use std::rc::Rc;
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, Glyph, PxScale, ScaleFont, point};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingErrorKind};

use super::PlotError;

/// DejaVu Sans, Bitstream Vera licence (assets/fonts/DejaVu-LICENSE.txt).
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
/// The family every chart text names (registered with plotters for its own measurements).
const FAMILY: &str = "sans-serif";

/// What drawing on a canvas can fail with (only a font that will not parse).
pub(crate) type DrawError = DrawingAreaErrorKind<Infallible>;
pub(crate) type Area = DrawingArea<Canvas, Shift>;
type Drawn = Result<(), DrawingErrorKind<Infallible>>;

/// The bundled font, parsed once; `None` if it cannot be (then every chart fails cleanly).
fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    let parse = || {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).ok()?;
        FontRef::try_from_slice(DEJAVU_SANS).ok()
    };
    FONT.get_or_init(parse).as_ref()
}

/// Checks that the bundled font is usable, before anything is drawn.
pub(crate) fn ensure_font(chart: &str) -> Result<(), PlotError> {
    font().map(|_| ()).ok_or_else(|| PlotError::Backend {
        chart: chart.to_string(),
        reason: "the bundled font assets/fonts/DejaVuSans.ttf could not be parsed".into(),
    })
}

/// Chart text of `size` pixels in `color`, anchored top-left.
pub(crate) fn style(size: f64, color: RGBColor) -> TextStyle<'static> {
    TextStyle {
        font: (FAMILY, size).into_font(),
        color: color.to_backend_color(),
        pos: Pos::new(HPos::Left, VPos::Top),
    }
}

/// Width of `text` at `size`, pixels (advances and kerning).
pub(crate) fn text_width(text: &str, size: f64) -> i32 {
    layout(text, size).map_or(0, |(_, width, _)| width.ceil() as i32)
}

/// `text` at `size` on a baseline at the font's ascent: its glyphs, width and ascent.
fn layout(text: &str, size: f64) -> Option<(Vec<Glyph>, f32, f32)> {
    let scale = PxScale::from(size as f32);
    let font = font()?.as_scaled(scale);
    let (mut pen, mut prev, mut glyphs) = (0.0, None, Vec::new());
    for c in text.chars() {
        let id = font.glyph_id(c);
        pen += prev.map_or(0.0, |p| font.kern(p, id));
        glyphs.push(id.with_scale_and_position(scale, point(pen, font.ascent())));
        pen += font.h_advance(id);
        prev = Some(id);
    }
    Some((glyphs, pen, font.ascent()))
}

/// An RGB pixel buffer as a plotters backend. The buffer is shared so that the canvas owns
/// no borrow: plotters' composed elements (the legend's swatches) need a `'static` backend.
pub(crate) struct Canvas {
    rgb: Rc<RefCell<Vec<u8>>>,
    size: (u32, u32),
}

impl Canvas {
    /// A white RGB buffer of `size` pixels and a drawing area over it.
    pub fn area(size: (u32, u32)) -> (Rc<RefCell<Vec<u8>>>, Area) {
        let rgb = Rc::new(RefCell::new(vec![
            255u8;
            size.0 as usize * size.1 as usize * 3
        ]));
        (rgb.clone(), Canvas { rgb, size }.into_drawing_area())
    }
}

impl DrawingBackend for Canvas {
    type ErrorType = Infallible;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }
    fn ensure_prepared(&mut self) -> Drawn {
        Ok(())
    }
    fn present(&mut self) -> Drawn {
        Ok(())
    }

    /// Blends `color` over the pixel by its alpha.
    fn draw_pixel(&mut self, (x, y): BackendCoord, color: BackendColor) -> Drawn {
        let (w, h) = self.size;
        if x < 0 || y < 0 || x as u32 >= w || y as u32 >= h || color.alpha <= 0.0 {
            return Ok(());
        }
        let (k, a) = (
            3 * (y as usize * w as usize + x as usize),
            color.alpha.min(1.0),
        );
        let (r, g, b) = color.rgb;
        for (p, v) in self.rgb.borrow_mut()[k..k + 3].iter_mut().zip([r, g, b]) {
            *p = (f64::from(*p) * (1.0 - a) + f64::from(v) * a).round() as u8;
        }
        Ok(())
    }

    fn draw_text<T: BackendTextStyle>(&mut self, text: &str, s: &T, at: BackendCoord) -> Drawn {
        let (Some((glyphs, width, ascent)), Some(font)) = (layout(text, s.size()), font()) else {
            return Err(DrawingErrorKind::FontError(
                "the bundled font is unusable".into(),
            ));
        };
        let (anchor, height) = (s.anchor(), s.size() as f32);
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        // Whole-pixel offsets keep a label's strokes where they fall on every chart.
        let (dx, dy) = (dx.round() as i32, (dy + ascent).round() - ascent);
        let (color, mut pixels) = (s.color(), Vec::new());
        for mut glyph in glyphs {
            glyph.position.y += dy;
            let Some(outline) = font.outline_glyph(glyph) else {
                continue;
            };
            let b = outline.px_bounds();
            let (x0, y0) = (b.min.x as i32 + dx, b.min.y as i32);
            outline.draw(|x, y, c| pixels.push((x0 + x as i32, y0 + y as i32, c.min(1.0))));
        }
        for (x, y, coverage) in pixels {
            let (x, y) = s.transform().transform(x, y);
            let alpha = color.alpha * f64::from(coverage);
            self.draw_pixel((at.0 + x, at.1 + y), BackendColor { alpha, ..color })?;
        }
        Ok(())
    }

    fn estimate_text_size<T: BackendTextStyle>(
        &self,
        text: &str,
        s: &T,
    ) -> Result<(u32, u32), DrawingErrorKind<Infallible>> {
        Ok((
            text_width(text, s.size()).max(0) as u32,
            s.size().ceil() as u32,
        ))
    }
}

/// Font sizes for one panel, pixels: 22 px titles, 18 px axis labels, 14 px ticks and 13 px
/// notes on an 800 × 600 panel, growing as the square root of the panel (small panels stay
/// legible); `scale` is the panel against 800 × 600, for line widths and paddings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sizes {
    pub title: f64,
    pub label: f64,
    pub tick: f64,
    pub note: f64,
    pub scale: f64,
}

impl Sizes {
    pub fn for_panel(width: u32, height: u32) -> Sizes {
        let scale = (f64::from(width) / 800.0)
            .min(f64::from(height) / 600.0)
            .clamp(0.5, 2.5);
        let text = scale.sqrt();
        let [title, label, tick, note] = [22.0, 18.0, 14.0, 13.0].map(|s| s * text);
        Sizes {
            title,
            label,
            tick,
            note,
            scale,
        }
    }

    /// `value` pixels at the reference size, scaled, at least 1.
    pub fn px(&self, value: f64) -> i32 {
        (value * self.scale).round().max(1.0) as i32
    }
}

/// `size`, shrunk so that `text` fits in `room` pixels (not below 8 px).
pub(crate) fn fitted(text: &str, size: f64, room: i32) -> f64 {
    let natural = f64::from(text_width(text, size));
    if natural > f64::from(room) && natural > 0.0 {
        (size * f64::from(room) / natural).max(8.0)
    } else {
        size
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first and last column with ink of `text` drawn at 40 px from x = 10.
    fn ink(text: &str) -> (usize, usize) {
        let (w, h) = (400, 60);
        let (buffer, area) = Canvas::area((w as u32, h as u32));
        area.draw(&Text::new(text, (10, 5), style(40.0, BLACK)))
            .unwrap();
        let buffer = buffer.borrow();
        let inked = (0..w).filter(|&x| (0..h).any(|y| buffer[(y * w + x) * 3] < 128));
        let inked: Vec<usize> = inked.collect();
        (inked[0], inked[inked.len() - 1])
    }

    #[test]
    fn glyphs_keep_their_side_bearings() {
        // DejaVu's "l" has a left bearing of 193 units of 2048 per em: at 40 px (an em of
        // 40 / 1.164 px) that is 3.2 px, so its ink starts at 13, not at the anchor's 10.
        let (first, last) = ink("l");
        assert_eq!(first, 13, "the bearing was dropped");
        // "ll" is one advance (569 units, 9.5 px) wider than "l".
        let (_, last2) = ink("ll");
        assert!(
            (last2 as f64 - last as f64 - 9.5).abs() <= 1.0,
            "{last} {last2}"
        );
    }

    #[test]
    fn widths_are_the_sum_of_advances_and_kerning() {
        // "AV" kerns tighter than its glyphs' advances, 1401 units each.
        let advances = 2.0 * 1401.0 / 2048.0 * 40.0 / 1.164;
        let w = f64::from(text_width("AV", 40.0));
        assert!(w < advances - 1.0, "no kerning: {w} vs {advances}");
        assert_eq!(text_width("", 40.0), 0);
    }
}
