//! Fig. 10 (sec. 7.3): encodings. The scene's complex hologram ([`SceneConfig`]), its
//! phase-only encoding, and phase-only with the amplitude averaged over 2×2, 4×4 and 8×8
//! blocks, each reconstructed and scored against the complex hologram's reconstruction.

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::chart::{level, marker, solid};
use super::scene::{SceneConfig, score};
use super::{Study, StudyError};
use crate::cgh::Hologram;
use crate::cgh::encode::{Encoding, encode};
use crate::metrics::capped_db;
use crate::plot::{Figure, Lines, Panel, PanelAxes};

/// Fig. 10's configuration: the scene it encodes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fig10Config {
    /// The scene and design.
    pub scene: SceneConfig,
}

/// Phase-only with a low-resolution amplitude: |E| averaged over aligned `block`×`block`
/// boxes (clipped at the edges), multiplied back onto exp(i·arg E). `block` = 1 is the
/// complex field itself.
pub fn low_resolution_amplitude(h: &Hologram, block: u32) -> Hologram {
    let block = block.max(1) as usize;
    let (w, hgt) = (h.width as usize, h.height as usize);
    let mut amplitude = vec![0.0; w * hgt];
    for by in (0..hgt).step_by(block) {
        for bx in (0..w).step_by(block) {
            let (xe, ye) = ((bx + block).min(w), (by + block).min(hgt));
            let mut sum = 0.0;
            for y in by..ye {
                for x in bx..xe {
                    sum += h.field[y * w + x].norm();
                }
            }
            let mean = sum / ((xe - bx) * (ye - by)) as f64;
            for y in by..ye {
                for x in bx..xe {
                    amplitude[y * w + x] = mean;
                }
            }
        }
    }
    let field = h
        .field
        .iter()
        .zip(&amplitude)
        .map(|(z, &a)| Complex64::from_polar(a, z.arg()))
        .collect();
    Hologram { field, ..h.clone() }
}

/// One row of Fig. 10.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EncodingRow {
    /// "complex", "phase-only" or "phase + amplitude NxN".
    pub encoding: String,
    /// The amplitude's block side in pixels (1: full resolution; 0: no amplitude).
    pub amplitude_block_px: u32,
    /// PSNR against the complex hologram's reconstruction (dB; inf when identical).
    pub psnr_db: f64,
    /// SSIM against the complex hologram's reconstruction.
    pub ssim: f64,
}

impl Study for Fig10Config {
    type Row = EncodingRow;
    const NAME: &'static str = "fig10";
    const ABOUT: &'static str = "Fig. 10 (sec. 7.3): encodings. The scene of `fig18` (256×256 \
        pixels of 8 um, three grids of 20×20 points with random phases at 12, 20 and 28 mm, \
        532 nm) as the complex hologram, its phase-only encoding, and phase-only times the \
        amplitude box-averaged over 2×2, 4×4 and 8×8 pixels, each reconstructed as a focal \
        stack at the three depths and scored (PSNR and SSIM, one least-squares gain) against \
        the complex hologram's. PSNR uses the stack's peak, so sparse point scenes give high \
        absolute figures: compare them with one another, not with the paper's image-based \
        numbers.";

    /// One row per encoding; a note after each.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<EncodingRow>, StudyError> {
        let cfg = &self.scene;
        let (h, complex) = cfg.reference()?;
        let mut cases = vec![
            ("complex".to_string(), 1, encode(&h, Encoding::Complex)),
            ("phase-only".to_string(), 0, encode(&h, Encoding::PhaseOnly)),
        ];
        for block in [2, 4, 8] {
            cases.push((
                format!("phase + amplitude {block}x{block}"),
                block,
                low_resolution_amplitude(&h, block),
            ));
        }
        let mut rows = Vec::new();
        for (encoding, amplitude_block_px, test) in cases {
            let (psnr_db, ssim) = score(&cfg.focal_stack(&test)?, &complex)?;
            progress(&encoding);
            rows.push(EncodingRow {
                encoding,
                amplitude_block_px,
                psnr_db,
                ssim,
            });
        }
        Ok(rows)
    }

    /// PSNR and SSIM over the amplitude's block side, phase-only as a level across.
    fn chart(&self, rows: &[EncodingRow]) -> Figure {
        // x: the amplitude's block side; the complex field is block 1 (PSNR inf, drawn
        // capped), phase-only has no amplitude and is drawn as a dashed level across.
        const CAP_DB: f64 = 60.0;
        let blocks: Vec<&EncodingRow> = rows.iter().filter(|r| r.amplitude_block_px > 0).collect();
        let phase_only = rows.iter().find(|r| r.amplitude_block_px == 0);
        let panel = |title: &str, y_label: &str, value: fn(&EncodingRow) -> f64| {
            let point = |r: &&EncodingRow| (f64::from(r.amplitude_block_px), value(r));
            let mut curves = vec![solid(
                "phase × block-averaged amplitude",
                blocks.iter().map(point).collect(),
            )];
            if let Some(p) = phase_only {
                curves.push(level("phase-only", value(p), (1.0, 8.0)));
            }
            Panel::Lines(Lines {
                axes: PanelAxes::new(title, "amplitude block (px; 1 = complex)", y_label)
                    .log_x(true),
                curves,
                markers: blocks
                    .iter()
                    .map(|r| {
                        let label = if r.amplitude_block_px == 1 {
                            "complex".into()
                        } else {
                            format!("{0}×{0}", r.amplitude_block_px)
                        };
                        marker(label, point(r))
                    })
                    .collect(),
                ..Lines::default()
            })
        };
        Figure {
            title: format!(
                "Fig. 10: encodings against the complex hologram (256×256, 8 um; PSNR capped at {CAP_DB:.0} dB)"
            ),
            panels: vec![
                panel("PSNR of the focal stack", "PSNR (dB)", |r| {
                    capped_db(r.psnr_db, CAP_DB)
                }),
                panel("SSIM of the focal stack", "SSIM", |r| r.ssim),
            ],
            panel_width: 640,
            height: 520,
        }
    }

    /// Each encoding's PSNR and SSIM.
    fn findings(&self, rows: &[EncodingRow]) -> Vec<String> {
        rows.iter()
            .map(|r| {
                let psnr = if r.psnr_db == f64::INFINITY {
                    "inf (identical)".to_string()
                } else {
                    format!("{} dB", crate::format::db(r.psnr_db))
                };
                format!(
                    "{}: PSNR {psnr}, SSIM {} against the complex hologram's reconstruction.",
                    r.encoding,
                    crate::format::fixed(r.ssim, 4)
                )
            })
            .collect()
    }
}
