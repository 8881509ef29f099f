//! The bundled DejaVu Sans, registered once with plotters' ab_glyph text support, and the
//! text metrics the layout needs.
//!
//! plotters' ab_glyph renderer scales a font so that `size` pixels span the font's ascent
//! plus descent, and puts the baseline `size / 2` below the point where a text anchored at
//! its top is drawn. For DejaVu Sans the ink then reaches from [`INK_TOP`] · size above that
//! point (the ascender of `l`, `d`) to [`INK_BOTTOM`] · size below it (the descender of `p`).
//! Every label this module family draws itself is anchored top-left and positioned from
//! those two numbers, so that boxes fit the ink and not plotters' estimate of it.
//!
//! plotters 0.3.7 draws each glyph from the pen position without its left side bearing
//! (it drops the outline's `px_bounds().min.x`), so narrow glyphs such as `i`, `.` and `T`
//! sit too far left and words look broken ("pi xel"). [`draw_text`] therefore lays text out
//! itself from the font's own tables (`hmtx`, `cmap`, `kern`, read here) and hands plotters
//! one glyph at a time, each at its pen position plus its bearing. All chart text, tick
//! labels included, goes through it.

use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, FontTransform};

use super::PlotError;
use super::draw::{Area, DrawError};

/// The family every chart text uses; registered from the bundled file.
pub(crate) const FAMILY: &str = "sans-serif";

/// DejaVu Sans, Bitstream Vera licence (assets/fonts/DejaVu-LICENSE.txt).
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Ink above the top-left anchor, as a fraction of the font size (ascender 0.653 minus the
/// baseline offset 0.5).
pub(crate) const INK_TOP: f64 = 0.16;
/// Ink below the top-left anchor, as a fraction of the font size (baseline 0.5 plus the
/// descender 0.18).
pub(crate) const INK_BOTTOM: f64 = 0.69;

/// Registers the bundled font under [`FAMILY`] the first time it is called.
pub(crate) fn ensure_registered() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Backend {
            chart: String::new(),
            reason: "the bundled font assets/fonts/DejaVuSans.ttf could not be parsed".into(),
        })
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

/// Horizontal metrics of the bundled font, read from its tables.
struct Metrics {
    data: &'static [u8],
    /// Pixels per font unit per pixel of size: ab_glyph scales ascent − descent to `size`.
    unit: f64,
    /// Start of the `hmtx` table and its number of full (advance, bearing) records.
    hmtx: usize,
    long_metrics: usize,
    /// Start of the format-4 `cmap` subtable.
    cmap4: usize,
    /// Start of the format-0 `kern` pairs and their number (0: no kerning).
    kern_pairs: usize,
    kern_count: usize,
}

fn u16_at(d: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_be_bytes([*d.get(at)?, *d.get(at + 1)?]))
}

fn i16_at(d: &[u8], at: usize) -> Option<i16> {
    u16_at(d, at).map(|v| v as i16)
}

fn u32_at(d: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_be_bytes([
        *d.get(at)?,
        *d.get(at + 1)?,
        *d.get(at + 2)?,
        *d.get(at + 3)?,
    ]))
}

impl Metrics {
    fn parse(data: &'static [u8]) -> Option<Metrics> {
        let tables = usize::from(u16_at(data, 4)?);
        let find = |tag: &[u8; 4]| -> Option<usize> {
            (0..tables).find_map(|k| {
                let rec = 12 + 16 * k;
                (data.get(rec..rec + 4)? == tag).then_some(u32_at(data, rec + 8)? as usize)
            })
        };
        let hhea = find(b"hhea")?;
        let ascent = f64::from(i16_at(data, hhea + 4)?);
        let descent = f64::from(i16_at(data, hhea + 6)?);
        let long_metrics = usize::from(u16_at(data, hhea + 34)?);
        let hmtx = find(b"hmtx")?;
        let cmap = find(b"cmap")?;
        let subtables = usize::from(u16_at(data, cmap + 2)?);
        let cmap4 = (0..subtables).find_map(|k| {
            let rec = cmap + 4 + 8 * k;
            let (platform, encoding) = (u16_at(data, rec)?, u16_at(data, rec + 2)?);
            let at = cmap + u32_at(data, rec + 4)? as usize;
            let unicode = platform == 0 || (platform == 3 && encoding == 1);
            (unicode && u16_at(data, at)? == 4).then_some(at)
        })?;
        let (kern_pairs, kern_count) = find(b"kern")
            .and_then(|kern| {
                // Version 0, first subtable, horizontal format 0.
                let sub = kern + 4;
                let coverage = u16_at(data, sub + 4)?;
                (u16_at(data, kern)? == 0 && coverage >> 8 == 0 && coverage & 1 == 1)
                    .then_some((sub + 14, usize::from(u16_at(data, sub + 6)?)))
            })
            .unwrap_or((0, 0));
        Some(Metrics {
            data,
            unit: 1.0 / (ascent - descent),
            hmtx,
            long_metrics,
            cmap4,
            kern_pairs,
            kern_count,
        })
    }

    /// The glyph of `c` (0, the missing glyph, when the font has none).
    fn glyph(&self, c: char) -> u16 {
        let code = u32::from(c);
        if code > 0xFFFF {
            return 0;
        }
        let code = code as u16;
        let d = self.data;
        let t = self.cmap4;
        let lookup = || -> Option<u16> {
            let segments = usize::from(u16_at(d, t + 6)? / 2);
            let ends = t + 14;
            let starts = ends + 2 * segments + 2;
            let deltas = starts + 2 * segments;
            let offsets = deltas + 2 * segments;
            let seg =
                (0..segments).find(|&k| u16_at(d, ends + 2 * k).is_some_and(|e| e >= code))?;
            let start = u16_at(d, starts + 2 * seg)?;
            if code < start {
                return Some(0);
            }
            let delta = u16_at(d, deltas + 2 * seg)?;
            let range_offset = usize::from(u16_at(d, offsets + 2 * seg)?);
            if range_offset == 0 {
                return Some(code.wrapping_add(delta));
            }
            let at = offsets + 2 * seg + range_offset + 2 * usize::from(code - start);
            let g = u16_at(d, at)?;
            Some(if g == 0 { 0 } else { g.wrapping_add(delta) })
        };
        lookup().unwrap_or(0)
    }

    /// Advance width and left side bearing of glyph `g`, font units.
    fn h_metrics(&self, g: u16) -> (f64, f64) {
        let g = usize::from(g);
        let d = self.data;
        let last = self.long_metrics.saturating_sub(1);
        let advance = u16_at(d, self.hmtx + 4 * g.min(last)).unwrap_or(0);
        let bearing = if g < self.long_metrics {
            i16_at(d, self.hmtx + 4 * g + 2)
        } else {
            i16_at(
                d,
                self.hmtx + 4 * self.long_metrics + 2 * (g - self.long_metrics),
            )
        }
        .unwrap_or(0);
        (f64::from(advance), f64::from(bearing))
    }

    /// Kerning between glyphs `a` and `b`, font units.
    fn kern(&self, a: u16, b: u16) -> f64 {
        let key = (u32::from(a) << 16) | u32::from(b);
        let (mut lo, mut hi) = (0, self.kern_count);
        while lo < hi {
            let mid = (lo + hi) / 2;
            let at = self.kern_pairs + 6 * mid;
            let Some(pair) = u32_at(self.data, at) else {
                return 0.0;
            };
            match pair.cmp(&key) {
                std::cmp::Ordering::Less => lo = mid + 1,
                std::cmp::Ordering::Greater => hi = mid,
                std::cmp::Ordering::Equal => {
                    return f64::from(i16_at(self.data, at + 4).unwrap_or(0));
                }
            }
        }
        0.0
    }

    /// Each character with its pen position and its ink's left edge, and the total
    /// advance, in pixels at `size`.
    fn layout(&self, text: &str, size: f64) -> (Vec<(char, f64, f64)>, f64) {
        let scale = size * self.unit;
        let mut pen = 0.0;
        let mut prev = None;
        let mut out = Vec::with_capacity(text.len());
        for c in text.chars() {
            let g = self.glyph(c);
            if let Some(p) = prev {
                pen += self.kern(p, g) * scale;
            }
            let (advance, bearing) = self.h_metrics(g);
            out.push((c, pen, pen + bearing * scale));
            pen += advance * scale;
            prev = Some(g);
        }
        (out, pen)
    }
}

fn metrics() -> Option<&'static Metrics> {
    static METRICS: OnceLock<Option<Metrics>> = OnceLock::new();
    METRICS.get_or_init(|| Metrics::parse(DEJAVU_SANS)).as_ref()
}

/// Width of `text` in pixels at `size`.
pub(crate) fn width(text: &str, size: f64) -> i32 {
    match metrics() {
        Some(m) => m.layout(text, size).1.ceil() as i32,
        None => (0.6 * size * text.chars().count() as f64).ceil() as i32,
    }
}

/// Height of the ink of a line of text at `size`, pixels.
pub(crate) fn ink_height(size: f64) -> i32 {
    ((INK_TOP + INK_BOTTOM) * size).ceil() as i32
}

/// The anchor at which to draw a text whose ink should start at `ink_top`.
pub(crate) fn anchor_y(ink_top: i32, size: f64) -> i32 {
    ink_top + (INK_TOP * size).round() as i32
}

/// Which way a line of text runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Direction {
    /// Left to right.
    Right,
    /// Bottom to top, the letters' tops to the left (a y-axis label).
    Up,
}

/// Draws `text` at `size` in `color`. For [`Direction::Right`], `at` is the left end of
/// the text and its anchor line (ink from `INK_TOP · size` above it); for
/// [`Direction::Up`], `at` is the bottom end, and the anchor line is the column at `at.0`.
pub(crate) fn draw_text(
    area: &Area,
    text: &str,
    size: f64,
    color: RGBColor,
    at: (i32, i32),
    direction: Direction,
) -> Result<(), DrawError> {
    let style: TextStyle = (FAMILY, size)
        .into_font()
        .color(&color.to_rgba())
        .pos(Pos::new(HPos::Left, VPos::Top));
    let Some(m) = metrics() else {
        return area.draw(&Text::new(text.to_string(), at, style));
    };
    let style = match direction {
        Direction::Right => style,
        Direction::Up => style.transform(FontTransform::Rotate270),
    };
    let (glyphs, _) = m.layout(text, size);
    let mut buf = [0u8; 4];
    for (c, pen, ink_left) in glyphs {
        if c.is_whitespace() {
            continue;
        }
        // ab_glyph rasterises each glyph with its origin on a whole pixel and its pixels
        // counted from the floor of its ink's left edge; plotters adds the anchor to that.
        let offset = pen.round() as i32 + (ink_left - pen).floor() as i32;
        let pos = match direction {
            Direction::Right => (at.0 + offset, at.1),
            Direction::Up => (at.0, at.1 - offset),
        };
        area.draw(&Text::new(
            c.encode_utf8(&mut buf).to_string(),
            pos,
            style.clone(),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The font's own tables against plotters' advance sums (its estimate adds the same
    /// advances and kerning): the same widths to within rounding.
    #[test]
    fn widths_agree_with_plotters() {
        ensure_registered().unwrap();
        for text in ["pixel pitch (um)", "LETO 6.4 um", "AVAWAY", "0.001", "iiii"] {
            let ours = width(text, 18.0);
            let theirs = (FAMILY, 18.0).into_font().box_size(text).unwrap().0 as i32;
            assert!((ours - theirs).abs() <= 1, "{text}: {ours} vs {theirs}");
        }
    }

    #[test]
    fn narrow_glyphs_have_their_bearing() {
        let m = metrics().expect("the bundled font parses");
        let (glyphs, _) = m.layout("ii", 20.0);
        // `i` starts its ink well after its pen position.
        assert!(glyphs[0].2 - glyphs[0].1 > 1.0, "{glyphs:?}");
        assert_eq!(m.glyph('\u{10FFFF}'), 0);
    }
}

#[cfg(test)]
mod look {
    use super::*;

    #[test]
    #[ignore = "writes a PNG to /tmp for inspection"]
    fn text_samples() {
        ensure_registered().unwrap();
        let (w, h) = (700u32, 300u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            for (k, size) in [14.0, 40.0].into_iter().enumerate() {
                let y = 10 + 130 * k as i32;
                draw_text(
                    &root,
                    "140 120 0.5 pixel LETO",
                    size,
                    BLACK,
                    (10, y),
                    Direction::Right,
                )
                .unwrap();
                root.draw(&Text::new(
                    "140 120 0.5 pixel LETO",
                    (10, y + 55),
                    (FAMILY, size).into_font().color(&RED),
                ))
                .unwrap();
            }
            root.present().unwrap();
        }
        image::RgbImage::from_raw(w, h, buf)
            .unwrap()
            .save(std::env::temp_dir().join("holodesign_text.png"))
            .unwrap();
    }
}
