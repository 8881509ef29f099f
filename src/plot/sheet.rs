//! A contact sheet: images in a labelled grid, one PNG. Each image is scaled (nearest
//! neighbour, so pixels stay visible) to one tile size; columns carry captions above, rows a
//! label at their left.

use plotters::prelude::*;

use super::PlotError;
use super::canvas::{self, Canvas, style, text_width};

/// Tile side, pixels.
const TILE: u32 = 200;
/// Gap between tiles, pixels.
const GAP: u32 = 8;
/// Caption and label size, pixels.
const TEXT: f64 = 13.0;
/// Title size, pixels.
const TITLE: f64 = 16.0;
/// Width of the row labels' column, pixels.
const LABEL_W: u32 = 110;
/// Most columns or rows a sheet takes (keeps the buffer bounded).
const MAX_CELLS: usize = 24;

/// One row: its label and its images, one per column (`None` leaves the cell empty).
pub type SheetRow = (String, Vec<Option<image::RgbImage>>);

/// The sheet of `rows` under `title`, `captions` above the columns (each caption may hold
/// two lines separated by `\n`), as PNG bytes.
pub fn contact_sheet(
    title: &str,
    captions: &[String],
    rows: &[SheetRow],
) -> Result<Vec<u8>, PlotError> {
    let data = |reason: String| PlotError::Data {
        chart: title.to_string(),
        reason,
    };
    if captions.is_empty() || rows.is_empty() {
        return Err(data("a sheet needs at least one column and one row".into()));
    }
    if captions.len() > MAX_CELLS || rows.len() > MAX_CELLS {
        return Err(data(format!("at most {MAX_CELLS} columns and rows")));
    }
    if let Some((label, _)) = rows.iter().find(|(_, r)| r.len() != captions.len()) {
        return Err(data(format!(
            "row '{label}' has a different number of images than there are captions ({})",
            captions.len()
        )));
    }
    canvas::ensure_font(title)?;
    let line = (TEXT * 1.3).ceil() as u32;
    let top = (TITLE * 1.8).ceil() as u32 + 2 * line + GAP;
    let cols = captions.len() as u32;
    let width =
        (LABEL_W + cols * (TILE + GAP) + GAP).max(text_width(title, TITLE).max(0) as u32 + 2 * GAP);
    let height = top + rows.len() as u32 * (TILE + GAP) + GAP;
    let (buffer, root) = Canvas::area((width, height));
    for (r, (_, images)) in rows.iter().enumerate() {
        for (c, image) in images.iter().enumerate() {
            let Some(image) = image else { continue };
            let x0 = LABEL_W + c as u32 * (TILE + GAP);
            let y0 = top + r as u32 * (TILE + GAP);
            blit(&mut buffer.borrow_mut(), width, image, (x0, y0));
        }
    }
    let be = |e: canvas::DrawError| super::backend(title, e);
    // Ink from 0.16 · size above `at.1`: the line's top (the font's ascent) is another
    // 0.15 · size above that.
    let text = |s: &str, size: f64, (x, y): (i32, i32)| {
        let top = y - (0.31 * size).round() as i32;
        root.draw(&Text::new(s, (x, top), style(size, BLACK)))
            .map_err(be)
    };
    text(title, TITLE, (GAP as i32, (TITLE * 0.4) as i32))?;
    for (c, caption) in captions.iter().enumerate() {
        let x = (LABEL_W + c as u32 * (TILE + GAP)) as i32;
        for (k, part) in caption.split('\n').take(2).enumerate() {
            text(
                part,
                TEXT,
                (x, (TITLE * 1.8) as i32 + (k as u32 * line) as i32),
            )?;
        }
    }
    for (r, (label, _)) in rows.iter().enumerate() {
        text(
            label,
            TEXT,
            (
                GAP as i32,
                (top + r as u32 * (TILE + GAP) + TILE / 2) as i32,
            ),
        )?;
    }
    super::encode(title, width, height, buffer.take())
}

/// `image` scaled to fit a tile (nearest neighbour, aspect kept), drawn with its top-left
/// corner at `at` into the RGB `buffer` of `width` pixels per row.
fn blit(buffer: &mut [u8], width: u32, image: &image::RgbImage, at: (u32, u32)) {
    let (w, h) = image.dimensions();
    if w == 0 || h == 0 {
        return;
    }
    let scale = TILE as f64 / w.max(h) as f64;
    let (tw, th) = (
        ((w as f64 * scale) as u32).max(1),
        ((h as f64 * scale) as u32).max(1),
    );
    for y in 0..th {
        let sy = ((y as f64 / scale) as u32).min(h - 1);
        for x in 0..tw {
            let sx = ((x as f64 / scale) as u32).min(w - 1);
            let p = image.get_pixel(sx, sy).0;
            let k = (((at.1 + y) * width + at.0 + x) * 3) as usize;
            buffer[k..k + 3].copy_from_slice(&p);
        }
    }
}
