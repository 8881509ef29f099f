//! Fig. 18 (sec. 7.2): phase quantization. The scene's hologram ([`SceneConfig`]) encoded with 1
//! to 8 phase bits, each reconstructed at the scene's depths and scored against the
//! unquantized phase-only and the complex hologram's reconstructions.

use serde::{Deserialize, Serialize};

use super::chart::{dashed, solid};
use super::readme::{and_list, sig};
use super::scene::{SceneConfig, score};
use super::{Study, StudyError};
use crate::cgh::encode::{Encoding, encode};
use crate::plot::{Figure, Lines, Panel, PanelAxes};

/// Fig. 18's configuration: the scene it encodes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fig18Config {
    /// The scene and design.
    pub scene: SceneConfig,
}

/// One row of Fig. 18.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BitsRow {
    /// Phase bits per pixel.
    pub bits: u8,
    /// PSNR against the unquantized phase-only hologram's reconstruction (dB).
    pub psnr_vs_phase_only_db: f64,
    /// SSIM against the unquantized phase-only hologram's reconstruction.
    pub ssim_vs_phase_only: f64,
    /// PSNR against the complex hologram's reconstruction (dB).
    pub psnr_vs_complex_db: f64,
    /// SSIM against the complex hologram's reconstruction.
    pub ssim_vs_complex: f64,
}

impl Study for Fig18Config {
    type Row = BitsRow;
    const NAME: &'static str = "fig18";
    const ABOUT: &'static str = "Sec. 7.2, Fig. 18: phase quantization. 256×256 pixels of \
        8 um, plane wave, 532 nm, three grids of 20×20 points with random phases at 12, 20 and \
        28 mm (eq. 19 summed directly); the phase-only hologram's phase quantized to 1–8 bits. \
        The focal stacks at the three depths are scored (PSNR and SSIM, one least-squares gain) \
        against the unquantized phase-only and the complex holograms' reconstructions. PSNR \
        uses the stack's peak, so sparse point scenes give high absolute figures: compare them \
        with one another, not with the paper's image-based numbers.";

    /// One row per bit depth, 1 to 8; a note after each.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<BitsRow>, StudyError> {
        let cfg = &self.scene;
        let (h, complex) = cfg.reference()?;
        let phase_only = cfg.focal_stack(&encode(&h, Encoding::PhaseOnly))?;
        let mut rows = Vec::new();
        for bits in 1..=8u8 {
            let stack = cfg.focal_stack(&encode(&h, Encoding::Quantized { bits }))?;
            let (psnr_vs_phase_only_db, ssim_vs_phase_only) = score(&stack, &phase_only)?;
            let (psnr_vs_complex_db, ssim_vs_complex) = score(&stack, &complex)?;
            rows.push(BitsRow {
                bits,
                psnr_vs_phase_only_db,
                ssim_vs_phase_only,
                psnr_vs_complex_db,
                ssim_vs_complex,
            });
            progress(&format!("{bits} phase bits"));
        }
        Ok(rows)
    }

    /// PSNR and SSIM over the bits, against the phase-only and the complex reconstructions.
    fn chart(&self, rows: &[BitsRow]) -> Figure {
        let bits = |f: fn(&BitsRow) -> f64| -> Vec<(f64, f64)> {
            rows.iter().map(|r| (f64::from(r.bits), f(r))).collect()
        };
        let panel = |title: &str, y_label: &str, vs: [fn(&BitsRow) -> f64; 2]| {
            Panel::Lines(Lines {
                axes: PanelAxes::new(title, "phase bits", y_label),
                curves: vec![
                    solid("vs unquantized phase-only", bits(vs[0])),
                    dashed("vs complex", bits(vs[1])),
                ],
                ..Lines::default()
            })
        };
        Figure {
            title:
                "Fig. 18: phase quantization (256×256, 8 um, 20×20 points at 12/20/28 mm, 532 nm)"
                    .into(),
            panels: vec![
                panel(
                    "PSNR of the focal stack",
                    "PSNR (dB)",
                    [|r| r.psnr_vs_phase_only_db, |r| r.psnr_vs_complex_db],
                ),
                panel(
                    "SSIM of the focal stack",
                    "SSIM",
                    [|r| r.ssim_vs_phase_only, |r| r.ssim_vs_complex],
                ),
            ],
            panel_width: 640,
            height: 520,
        }
    }

    /// The PSNR per bit against phase-only, its rise per bit, and where it saturates against
    /// the complex field.
    fn findings(&self, rows: &[BitsRow]) -> Vec<String> {
        let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
            return Vec::new();
        };
        let db = |v: f64| sig(v, 3);
        let per_bit = rows
            .iter()
            .map(|r| db(r.psnr_vs_phase_only_db))
            .collect::<Vec<_>>();
        let slope = (last.psnr_vs_phase_only_db - first.psnr_vs_phase_only_db)
            / f64::from(last.bits.saturating_sub(first.bits).max(1));
        let mut out = vec![format!(
            "Against the unquantized phase-only hologram the PSNR is {} dB for {} to {} bits: \
             {} dB more per bit on average.",
            and_list(&per_bit),
            first.bits,
            last.bits,
            sig(slope, 2)
        )];
        // Saturation: the bits from which every row lies within 0.1 dB of the best.
        const WITHIN_DB: f64 = 0.1;
        let best = rows
            .iter()
            .map(|r| r.psnr_vs_complex_db)
            .fold(f64::MIN, f64::max);
        let from = rows
            .iter()
            .rposition(|r| best - r.psnr_vs_complex_db > WITHIN_DB)
            .map_or(0, |i| i + 1);
        if let Some(r) = rows.get(from) {
            let bits = |n: u8| format!("{n} bit{}", if n == 1 { "" } else { "s" });
            out.push(format!(
                "Against the complex hologram it rises from {} dB at {} and saturates at {} dB, \
                 within {WITHIN_DB} dB of it from {}: the phase-only limit.",
                sig(first.psnr_vs_complex_db, 3),
                bits(first.bits),
                sig(best, 3),
                bits(r.bits)
            ));
        }
        out
    }
}
