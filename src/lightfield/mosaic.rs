//! A light field as pictures (Fig. 4): the elemental images tiled in their hogels' places, one
//! mosaic of colour and one of depth. Returns image buffers; the caller encodes and writes.

use image::{GrayImage, Luma, Rgb as Pixel, RgbImage};

use super::LightField;

/// Linear amplitude in [0, 1] → an 8-bit sRGB value.
fn srgb(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let s = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

/// The colour mosaic: empty pixels black.
pub fn colour(lf: &LightField) -> RgbImage {
    tile(lf, |k| {
        let c = lf.colour[k];
        if lf.depth[k].is_finite() {
            Pixel([srgb(c[0]), srgb(c[1]), srgb(c[2])])
        } else {
            Pixel([0, 0, 0])
        }
    })
}

/// The depth mosaic: a surface's distance from the SLM, white at the near end of
/// `[near_m, far_m]`, dark grey at the far end; empty pixels black.
pub fn depth(lf: &LightField, near_m: f64, far_m: f64) -> GrayImage {
    tile(lf, |k| {
        if !lf.depth[k].is_finite() {
            return Luma([0]);
        }
        let d = -lf.position[k].z;
        let t = ((d - near_m) / (far_m - near_m)).clamp(0.0, 1.0);
        Luma([(255.0 - 215.0 * t).round() as u8])
    })
}

fn tile<P: image::Pixel>(
    lf: &LightField,
    pixel: impl Fn(usize) -> P,
) -> image::ImageBuffer<P, Vec<P::Subpixel>> {
    let v = &lf.views;
    let (ew, eh) = (v.elemental_px.x, v.elemental_px.y);
    let mut img = image::ImageBuffer::new(v.rect.width * ew, v.rect.height * eh);
    for (n, &(i, j)) in v.hogels.iter().enumerate() {
        let (ox, oy) = ((i - v.rect.x0) * ew, (j - v.rect.y0) * eh);
        for y in 0..eh {
            for x in 0..ew {
                let k = n * (ew * eh) as usize + (y * ew + x) as usize;
                img.put_pixel(ox + x, oy + y, pixel(k));
            }
        }
    }
    img
}
