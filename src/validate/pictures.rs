//! Pictures of a validation: what the eye at the eye-box centre saw, per focus depth, of the
//! reference and of each candidate, and their difference, as PNG bytes, and one contact sheet
//! of them all. The wavelengths are the colour channels (red from 580 nm, green from 490 nm,
//! blue below; one wavelength is grey). Each channel is divided by the reference's peak over
//! its depths (the peak the PSNR is taken against) and shown with a display gamma of 2.2; the
//! differences are |candidate − reference| / peak, ×[`DIFFERENCE_GAIN`], linear, so a
//! difference at full brightness is 10% of the peak.

use crate::metrics::Image;
use crate::plot::{self, PlotError, SheetRow};
use crate::reconstruct::ImageGeometry;

/// How much the difference pictures are amplified.
pub const DIFFERENCE_GAIN: f64 = 4.0;

/// What the eye-box centre saw of the reference.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Pictures {
    /// The wavelengths (m), in the images' order.
    pub wavelengths_m: Vec<f64>,
    /// The focus depths (m), in the images' order.
    pub depths_m: Vec<f64>,
    /// The pupil's centre, world frame (mm).
    pub pupil_mm: [f64; 2],
    /// The reference's images, per wavelength, per depth (acuity-blurred).
    pub reference: Vec<Vec<Image>>,
    /// Where their pixels are (the candidates' are the same), per wavelength, per depth.
    pub geometries: Vec<Vec<ImageGeometry>>,
}

/// One candidate's column: a name for files and captions, its worst PSNR, its images per
/// wavelength, per depth, as the reference's (its gain applied).
#[derive(Debug, Clone, Copy)]
pub struct Column<'a> {
    /// Its name (a method's label, or a hogel grid).
    pub name: &'a str,
    /// Its worst PSNR (dB).
    pub psnr_db: f64,
    /// Its images.
    pub images: &'a [Vec<Image>],
}

/// The colour channels wavelength `l` of `all` lights.
fn channels(l: f64, all: &[f64]) -> Vec<usize> {
    if all.len() == 1 {
        return vec![0, 1, 2];
    }
    let nm = l * 1e9;
    vec![if nm >= 580.0 {
        0
    } else if nm >= 490.0 {
        1
    } else {
        2
    }]
}

/// A name safe in a file name.
fn slug(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect()
}

/// The focus depth as a file-name part, mm.
fn depth_name(d_m: f64) -> String {
    format!("{:.0}mm", d_m * 1e3)
}

/// Where a picture is drawn: a grid of one wavelength's image at one depth (the finest), cut
/// to the part the reference lights.
struct Canvas {
    geometry: ImageGeometry,
    /// The reference's peak per wavelength, over its depths.
    peaks: Vec<f64>,
    /// Columns and rows of the cut.
    cols: std::ops::Range<usize>,
    rows: std::ops::Range<usize>,
}

/// `image` (on `g`) at the world point (x, y): bilinear between pixel centres, 0 outside.
fn sample(image: &Image, g: &ImageGeometry, x_m: f64, y_m: f64) -> f64 {
    let (u, v) = g.pixel_of(x_m, y_m);
    let (w, h) = (image.width() as f64, image.height() as f64);
    if !(u >= 0.0 && v >= 0.0 && u <= w - 1.0 && v <= h - 1.0) {
        return 0.0;
    }
    let (i, j) = (u.floor() as usize, v.floor() as usize);
    let (i1, j1) = (
        (i + 1).min(image.width() - 1),
        (j + 1).min(image.height() - 1),
    );
    let (fu, fv) = (u - i as f64, v - j as f64);
    let top = image.get(i, j) * (1.0 - fu) + image.get(i1, j) * fu;
    let bottom = image.get(i, j1) * (1.0 - fu) + image.get(i1, j1) * fu;
    top * (1.0 - fv) + bottom * fv
}

impl Pictures {
    /// The reference's peak per wavelength, over its depths.
    fn peaks(&self) -> Vec<f64> {
        self.reference
            .iter()
            .map(|per_d| per_d.iter().map(Image::max).fold(0.0, f64::max))
            .collect()
    }

    /// The canvas at depth `d`: the finest wavelength's grid, cut to where any wavelength of
    /// the reference exceeds 1% of its peak, with a margin of a tenth of the cut's side.
    fn canvas(&self, d: usize) -> Option<Canvas> {
        let finest = (0..self.reference.len())
            .filter(|&l| self.geometries.get(l).and_then(|g| g.get(d)).is_some())
            .min_by(|&a, &b| {
                self.geometries[a][d]
                    .pitch_m
                    .total_cmp(&self.geometries[b][d].pitch_m)
            })?;
        let geometry = self.geometries[finest][d];
        let base = self.reference[finest].get(d)?;
        let (w, h) = (base.width(), base.height());
        let peaks = self.peaks();
        let (mut c0, mut c1, mut r0, mut r1) = (w, 0, h, 0);
        for j in 0..h {
            for i in 0..w {
                let (x, y) = (geometry.x_m(i as f64), geometry.y_m(j as f64));
                let lit = self.reference.iter().enumerate().any(|(l, per_d)| {
                    let (Some(image), Some(g)) = (per_d.get(d), self.geometries[l].get(d)) else {
                        return false;
                    };
                    peaks[l] > 0.0 && sample(image, g, x, y) > 0.01 * peaks[l]
                });
                if lit {
                    (c0, c1, r0, r1) = (c0.min(i), c1.max(i + 1), r0.min(j), r1.max(j + 1));
                }
            }
        }
        if c0 >= c1 {
            return Some(Canvas {
                geometry,
                peaks,
                cols: 0..w,
                rows: 0..h,
            });
        }
        let margin = (c1 - c0).max(r1 - r0) / 10 + 1;
        Some(Canvas {
            geometry,
            peaks,
            cols: c0.saturating_sub(margin)..(c1 + margin).min(w),
            rows: r0.saturating_sub(margin)..(r1 + margin).min(h),
        })
    }

    /// A colour picture at depth `d` on the canvas: per pixel, `f(value / peak)` of each
    /// wavelength (resampled onto the canvas) into its channel, clamped to [0, 1]; `None`
    /// when the images are missing.
    fn colour(
        &self,
        images: &[Vec<Image>],
        d: usize,
        canvas: &Canvas,
        f: impl Fn(f64, f64) -> f64,
    ) -> Option<image::RgbImage> {
        let peaks = &canvas.peaks;
        let (w, h) = (canvas.cols.len(), canvas.rows.len());
        let mut rgb = vec![[0.0f64; 3]; w * h];
        for (l, per_d) in images.iter().enumerate() {
            let image = per_d.get(d)?;
            let reference = self.reference.get(l)?.get(d)?;
            let g = self.geometries.get(l)?.get(d)?;
            let peak = peaks.get(l).copied().filter(|p| *p > 0.0).unwrap_or(1.0);
            let chans = channels(self.wavelengths_m[l], &self.wavelengths_m);
            for (k, (i, j)) in canvas
                .rows
                .clone()
                .flat_map(|j| canvas.cols.clone().map(move |i| (i, j)))
                .enumerate()
            {
                let (x, y) = (canvas.geometry.x_m(i as f64), canvas.geometry.y_m(j as f64));
                let (v, r) = (sample(image, g, x, y), sample(reference, g, x, y));
                for &c in &chans {
                    rgb[k][c] += f(v / peak, r / peak);
                }
            }
        }
        let bytes = rgb
            .iter()
            .flat_map(|c| c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8))
            .collect();
        image::RgbImage::from_raw(w as u32, h as u32, bytes)
    }

    /// The reference's or a candidate's picture at depth `d`.
    fn seen(&self, images: &[Vec<Image>], d: usize, canvas: &Canvas) -> Option<image::RgbImage> {
        self.colour(images, d, canvas, |v, _| v.max(0.0).powf(1.0 / 2.2))
    }

    /// |candidate − reference| at depth `d`, ×[`DIFFERENCE_GAIN`].
    fn difference(
        &self,
        images: &[Vec<Image>],
        d: usize,
        canvas: &Canvas,
    ) -> Option<image::RgbImage> {
        self.colour(images, d, canvas, |v, r| (v - r).abs() * DIFFERENCE_GAIN)
    }

    /// The pictures as (file name, PNG bytes): per depth the reference (`ideal_<d>mm.png`),
    /// each column (`<name>_<d>mm.png`) and its difference (`<name>_<d>mm_difference.png`),
    /// and `contact_sheet.png` with all of them, titled `title`.
    pub fn files(
        &self,
        title: &str,
        columns: &[Column],
    ) -> Result<Vec<(String, Vec<u8>)>, PlotError> {
        let encode = |image: &image::RgbImage| {
            plot::encode_png(&image.clone().into()).map_err(|e| PlotError::Backend {
                chart: title.to_string(),
                reason: format!("PNG encoding failed: {e}"),
            })
        };
        let mut files = Vec::new();
        let mut rows: Vec<SheetRow> = Vec::new();
        for (d, &depth) in self.depths_m.iter().enumerate() {
            let mut cells = Vec::new();
            // One canvas per depth, shared by every picture of it.
            let Some(canvas) = self.canvas(d) else {
                rows.push((
                    format!("focus {:.0} mm", depth * 1e3),
                    vec![None; 1 + 2 * columns.len()],
                ));
                continue;
            };
            let reference = self.seen(&self.reference, d, &canvas);
            if let Some(image) = &reference {
                files.push((format!("ideal_{}.png", depth_name(depth)), encode(image)?));
            }
            cells.push(reference);
            for c in columns {
                let (seen, diff) = (
                    self.seen(c.images, d, &canvas),
                    self.difference(c.images, d, &canvas),
                );
                let name = format!("{}_{}", slug(c.name), depth_name(depth));
                if let Some(image) = &seen {
                    files.push((format!("{name}.png"), encode(image)?));
                }
                if let Some(image) = &diff {
                    files.push((format!("{name}_difference.png"), encode(image)?));
                }
                cells.push(seen);
                cells.push(diff);
            }
            rows.push((format!("focus {:.0} mm", depth * 1e3), cells));
        }
        let mut captions = vec!["ideal image\n(the reference)".to_string()];
        for c in columns {
            // The label on its own line, so that a long one stays within its column; the
            // difference beside it needs no name.
            let caption = match c.name.split_once(' ') {
                Some((label, rest)) => format!("{label}\n{rest}, worst {:.1} dB", c.psnr_db),
                None => format!("{}\nworst {:.1} dB", c.name, c.psnr_db),
            };
            captions.push(caption);
            captions.push(format!(
                "its difference x{DIFFERENCE_GAIN}\nfrom the reference"
            ));
        }
        files.push((
            "contact_sheet.png".into(),
            plot::contact_sheet(title, &captions, &rows)?,
        ));
        Ok(files)
    }

    /// The sheet's title: where the eye was, and how to read the colours.
    pub fn title(&self, what: &str) -> String {
        let nm: Vec<String> = self
            .wavelengths_m
            .iter()
            .map(|l| format!("{:.0}", l * 1e9))
            .collect();
        format!(
            "{what}: eye-box centre pupil at ({:.1}, {:.1}) mm, {} nm; expected intensity, acuity-blurred, gamma 2.2",
            self.pupil_mm[0],
            self.pupil_mm[1],
            nm.join("/")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(v: f64) -> Image {
        Image::new(2, 2, vec![v; 4]).unwrap()
    }

    #[test]
    fn colours_follow_the_wavelengths_and_differences_are_amplified() {
        let g = ImageGeometry {
            pitch_m: 1e-4,
            x0_m: 0.0,
            y0_m: 0.0,
        };
        let p = Pictures {
            wavelengths_m: vec![638e-9, 515e-9, 442e-9],
            depths_m: vec![0.5],
            pupil_mm: [0.0, 0.0],
            reference: vec![vec![flat(1.0)], vec![flat(2.0)], vec![flat(0.0)]],
            geometries: vec![vec![g]; 3],
        };
        // Red and green at their peaks, blue dark.
        let canvas = p.canvas(0).unwrap();
        assert_eq!(
            p.seen(&p.reference, 0, &canvas).unwrap().get_pixel(0, 0).0,
            [255, 255, 0]
        );
        // A candidate 12.5% under the reference in red: a difference of half brightness.
        let c = vec![vec![flat(0.875)], vec![flat(2.0)], vec![flat(0.0)]];
        assert_eq!(
            p.difference(&c, 0, &canvas).unwrap().get_pixel(1, 1).0,
            [128, 0, 0]
        );
        let files = p
            .files(
                "t",
                &[Column {
                    name: "light-field/f32",
                    psnr_db: 30.0,
                    images: &c,
                }],
            )
            .unwrap();
        let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "ideal_500mm.png",
                "light-field-f32_500mm.png",
                "light-field-f32_500mm_difference.png",
                "contact_sheet.png"
            ]
        );
    }
}
