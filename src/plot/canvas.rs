//! The drawing surface: an RGB buffer as a plotters backend, with text laid out by ab_glyph.
//!
//! plotters 0.3.7's ab_glyph text moves each glyph by its advance but never applies the
//! outline's `px_bounds().min.x`, so side bearings are lost: narrow glyphs (`i`, `.`, `T`)
//! drift left and words look broken ("pi xel"). [`Canvas`] is an RGB buffer that draws
//! shapes with plotters' own rasterisers and lays text out itself through ab_glyph
//! (advances, kerning, each glyph rasterised inside its own pixel bounds). Every chart text
//! goes through it: plotters' titles, tick labels, axis descriptions and series labels as
//! much as the labels this module family draws.
//!
//! A line of text at size `s` is `s` pixels high (ab_glyph scales ascent − descent to the
//! size); an anchor at its top is the ascent line, at its bottom the descent line.

use std::convert::Infallible;
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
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
/// A drawing area on a canvas.
pub(crate) type Area<'a> = DrawingArea<Canvas<'a>, Shift>;

/// The bundled font, parsed once; `None` if it cannot be (then every chart fails cleanly).
fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| {
        let parsed = FontRef::try_from_slice(DEJAVU_SANS).ok()?;
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).ok()?;
        Some(parsed)
    })
    .as_ref()
}

/// Checks that the bundled font is usable, before anything is drawn.
pub(crate) fn ensure_font(chart: &str) -> Result<(), PlotError> {
    font().map(|_| ()).ok_or_else(|| PlotError::Backend {
        chart: chart.to_string(),
        reason: "the bundled font assets/fonts/DejaVuSans.ttf could not be parsed".into(),
    })
}

/// The text style for chart text of `size` pixels in `color`, anchored top-left.
pub(crate) fn style(size: f64, color: RGBColor) -> TextStyle<'static> {
    TextStyle {
        font: (FAMILY, size).into_font(),
        color: color.to_backend_color(),
        pos: Pos::new(HPos::Left, VPos::Top),
    }
}

/// Width of `text` at `size`, pixels (advances and kerning).
pub(crate) fn text_width(text: &str, size: f64) -> i32 {
    layout(text, size).map_or(0, |l| l.width.ceil() as i32)
}

/// A laid-out line: glyphs with pen positions on a baseline at `ascent`, and its width.
struct Line {
    glyphs: Vec<ab_glyph::Glyph>,
    width: f32,
    ascent: f32,
}

fn layout(text: &str, size: f64) -> Option<Line> {
    let scale = PxScale::from(size as f32);
    let scaled = font()?.as_scaled(scale);
    let (mut pen, mut prev) = (0.0f32, None);
    let mut glyphs = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        glyphs.push(id.with_scale_and_position(scale, point(pen, scaled.ascent())));
        pen += scaled.h_advance(id);
        prev = Some(id);
    }
    Some(Line {
        glyphs,
        width: pen,
        ascent: scaled.ascent(),
    })
}

/// An RGB pixel buffer as a plotters backend: plotters' own rasterisers draw the shapes
/// through [`DrawingBackend::draw_pixel`]; the text is this module's.
pub(crate) struct Canvas<'a> {
    rgb: &'a mut [u8],
    size: (u32, u32),
}

impl<'a> Canvas<'a> {
    /// A drawing area over an RGB `buffer` of `size` pixels.
    pub fn area(rgb: &'a mut [u8], size: (u32, u32)) -> Area<'a> {
        Canvas { rgb, size }.into_drawing_area()
    }
}

type Drawn = Result<(), DrawingErrorKind<Infallible>>;

impl DrawingBackend for Canvas<'_> {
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
        let k = 3 * (y as usize * w as usize + x as usize);
        let a = color.alpha.min(1.0);
        let (r, g, b) = color.rgb;
        for (p, v) in self.rgb[k..k + 3].iter_mut().zip([r, g, b]) {
            *p = (f64::from(*p) * (1.0 - a) + f64::from(v) * a).round() as u8;
        }
        Ok(())
    }

    fn draw_text<T: BackendTextStyle>(&mut self, text: &str, s: &T, at: BackendCoord) -> Drawn {
        let color = s.color();
        let Some(line) = layout(text, s.size()) else {
            return Err(DrawingErrorKind::FontError(
                "the bundled font is unusable".into(),
            ));
        };
        if color.alpha == 0.0 {
            return Ok(());
        }
        let anchor = s.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -line.width / 2.0,
            HPos::Right => -line.width,
        };
        let height = s.size() as f32;
        let dy = match anchor.v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        // Whole-pixel offsets keep a label's strokes where they fall on every chart.
        let (dx, dy) = (dx.round() as i32, (dy + line.ascent).round() - line.ascent);
        let transform = s.transform();
        let font = font().expect("layout succeeded, so the font parsed");
        let mut pixels = Vec::new();
        for mut glyph in line.glyphs {
            glyph.position.y += dy;
            let Some(outline) = font.outline_glyph(glyph) else {
                continue;
            };
            let b = outline.px_bounds();
            outline.draw(|x, y, coverage| {
                pixels.push((
                    b.min.x as i32 + x as i32 + dx,
                    b.min.y as i32 + y as i32,
                    coverage,
                ));
            });
        }
        for (x, y, coverage) in pixels {
            let (x, y) = transform.transform(x, y);
            let alpha = color.alpha * f64::from(coverage.min(1.0));
            if alpha > 0.0 {
                let rgb = color.rgb;
                self.draw_pixel((at.0 + x, at.1 + y), BackendColor { alpha, rgb })?;
            }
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

/// Font sizes for one panel, in pixels, scaled with the panel so that an 800 × 600 panel
/// gets 22 px titles, 18 px axis labels and 14 px ticks.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sizes {
    /// Figure and panel titles.
    pub title: f64,
    /// Axis and colour-bar labels.
    pub label: f64,
    /// Tick labels and the legend.
    pub tick: f64,
    /// Marker and contour labels.
    pub note: f64,
    /// Multiplier against the 800 × 600 reference, for line widths and paddings.
    pub scale: f64,
}

impl Sizes {
    /// Sizes for a panel of `width` × `height` pixels. Text shrinks and grows more slowly
    /// than the panel (as the square root), so that small panels stay legible.
    pub fn for_panel(width: u32, height: u32) -> Sizes {
        let scale = (f64::from(width) / 800.0)
            .min(f64::from(height) / 600.0)
            .clamp(0.5, 2.5);
        let text = scale.sqrt();
        Sizes {
            title: 22.0 * text,
            label: 18.0 * text,
            tick: 14.0 * text,
            note: 13.0 * text,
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

    /// The ink columns of `text` drawn at 40 px: (first, last) column with any ink.
    fn ink(text: &str) -> (usize, usize) {
        let (w, h) = (400u32, 60u32);
        let mut buffer = vec![255u8; (w * h * 3) as usize];
        {
            let area = Canvas::area(&mut buffer, (w, h));
            area.draw(&Text::new(text, (10, 5), style(40.0, BLACK)))
                .unwrap();
        }
        let inked: Vec<usize> = (0..w as usize)
            .filter(|&x| (0..h as usize).any(|y| buffer[(y * w as usize + x) * 3] < 128))
            .collect();
        (inked[0], *inked.last().unwrap())
    }

    #[test]
    fn glyphs_keep_their_side_bearings() {
        // DejaVu's "l" has a left bearing of 193 units of 2048 per em: at 40 px (an em of
        // 40 / 1.164 px) that is 3.2 px, so its ink starts at 13, not at the anchor's 10.
        let (first, last) = ink("l");
        assert_eq!(first, 13, "the bearing was dropped");
        // "ll" is one advance (569 units, 9.5 px) wider than "l": the second glyph sits at
        // its pen position plus its bearing.
        let (_, last2) = ink("ll");
        assert!(
            (last2 as f64 - last as f64 - 9.5).abs() <= 1.0,
            "{last} {last2}"
        );
    }

    #[test]
    fn widths_are_the_sum_of_advances_and_kerning() {
        // "AV" kerns tighter than its glyphs' advances: A and V are 1401 and 1401 units.
        let advances = 2.0 * 1401.0 / 2048.0 * 40.0 / 1.164;
        let w = f64::from(text_width("AV", 40.0));
        assert!(w < advances - 1.0, "no kerning: {w} vs {advances}");
        assert_eq!(text_width("", 40.0), 0);
    }
}
