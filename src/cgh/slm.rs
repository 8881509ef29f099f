//! SLM-ready phase images: a hologram's phase as the levels a phase panel's driver takes, at
//! the panel's native resolution. A level is floor(φ/2π·L) mod L, L the level that shows 2π
//! (2^bits unless the panel is calibrated to another), so that every level is reachable and
//! two phases 2π/L apart never share one (rounding onto 2^bits − 1 steps, the old preview's
//! mapping, makes two neighbours collide). The design's pixels are flipped, rotated and then
//! centred on the panel, the rest padded with level 0; a design that does not fit the panel,
//! or whose pitch is not the panel's, is refused. Levels above 8 bits are written as 16-bit
//! grey values (the level itself, in the low bits); a panel whose driver packs 10 bits into
//! colour channels needs that packing done by its own tools.

use std::f64::consts::TAU;

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::display::InputError;
use crate::display::design::Grid;

/// How a panel takes its phase image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelEncoding {
    /// Bits per level: 8, 10 or 12.
    pub bits: u8,
    /// The level that shows 2π (at most 2^bits; 2^bits for a panel calibrated to its range).
    pub two_pi_level: u32,
    /// The panel's phase runs the other way: each phase is written as −φ.
    pub invert: bool,
    /// Mirror the image left to right (before the rotation).
    pub flip_x: bool,
    /// Mirror the image top to bottom (before the rotation).
    pub flip_y: bool,
    /// Rotate the image clockwise by this (0, 90, 180 or 270 degrees), after the flips.
    pub rotate_deg: u16,
}

impl PanelEncoding {
    /// The plain encoding at `bits`: 2π at 2^bits, no inversion, flip or rotation.
    pub fn bits(bits: u8) -> PanelEncoding {
        PanelEncoding {
            bits,
            two_pi_level: 1 << bits.min(16),
            invert: false,
            flip_x: false,
            flip_y: false,
            rotate_deg: 0,
        }
    }

    /// Its own checks, each error naming its flag.
    pub fn check(&self) -> Result<(), InputError> {
        if ![8, 10, 12].contains(&self.bits) {
            return Err(InputError::new(
                "slm-bits",
                format!("{} is not 8, 10 or 12", self.bits),
            ));
        }
        let most = 1u32 << self.bits;
        if !(2..=most).contains(&self.two_pi_level) {
            return Err(InputError::new(
                "slm-2pi-level",
                format!(
                    "{} is not between 2 and {most} (the levels of {} bits)",
                    self.two_pi_level, self.bits
                ),
            ));
        }
        if ![0, 90, 180, 270].contains(&self.rotate_deg) {
            return Err(InputError::new(
                "slm-rotate",
                format!("{} is not 0, 90, 180 or 270 degrees", self.rotate_deg),
            ));
        }
        Ok(())
    }

    /// The level of phase `phase` (radians, any value): floor(φ/2π·L) mod L.
    pub fn level(&self, phase: f64) -> u16 {
        let phase = if self.invert { -phase } else { phase };
        let l = self.two_pi_level as f64;
        let turn = phase.rem_euclid(TAU) / TAU;
        ((turn * l).floor() as u32 % self.two_pi_level) as u16
    }

    /// The phase the panel shows at `level`: 2π·level/L (−that when inverted), the lower
    /// edge of the phases [`level`](Self::level) maps to it.
    pub fn phase(&self, level: u16) -> f64 {
        let phase = TAU * level as f64 / self.two_pi_level as f64;
        if self.invert { -phase } else { phase }
    }
}

/// A panel's lookup table: the value written for each level 0..L (L the level that shows
/// 2π), read from text with one entry per line, `LEVEL VALUE` (or the value alone, in level
/// order; commas or spaces between, `#` comments), as drivers' calibration files list them.
/// Every level once; each value below 2^bits; no two levels on one value (a table that merges
/// levels loses phases, and could not be read back).
pub fn parse_lut(text: &str, two_pi_level: u32, bits: u8) -> Result<Vec<u16>, InputError> {
    let bad = |why: String| InputError::new("slm-lut", why);
    let mut table: Vec<Option<u16>> = vec![None; two_pi_level as usize];
    let mut next = 0usize;
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or_default().trim();
        if line.is_empty() {
            continue;
        }
        let numbers: Vec<&str> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|w| !w.is_empty())
            .collect();
        let whole = |w: &str| {
            w.parse::<u32>()
                .map_err(|_| bad(format!("line {}: '{w}' is not a whole number", n + 1)))
        };
        let (level, value) = match numbers[..] {
            [v] => (next, whole(v)?),
            [l, v] => (whole(l)? as usize, whole(v)?),
            _ => return Err(bad(format!("line {}: give LEVEL VALUE or VALUE", n + 1))),
        };
        next = level + 1;
        if level >= table.len() {
            return Err(bad(format!(
                "line {}: level {level} is past the {two_pi_level} levels of 2π",
                n + 1
            )));
        }
        if value >= 1 << bits {
            return Err(bad(format!(
                "line {}: value {value} does not fit {bits} bits",
                n + 1
            )));
        }
        if table[level].replace(value as u16).is_some() {
            return Err(bad(format!("line {}: level {level} is given twice", n + 1)));
        }
    }
    let table: Vec<u16> = match table.iter().position(Option::is_none) {
        Some(k) => {
            return Err(bad(format!(
                "level {k} has no value ({two_pi_level} needed)"
            )));
        }
        None => table.into_iter().flatten().collect(),
    };
    let mut seen = std::collections::HashMap::new();
    for (level, &v) in table.iter().enumerate() {
        if let Some(first) = seen.insert(v, level) {
            return Err(bad(format!("levels {first} and {level} both write {v}")));
        }
    }
    Ok(table)
}

/// Where the design's image sits on the panel, and the panel's image.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelImage {
    /// The panel's pixels (width, height).
    pub panel: Grid,
    /// The design's pixels as placed (after the rotation).
    pub placed: Grid,
    /// The panel pixel of the placed image's top-left corner.
    pub origin: [u32; 2],
    /// Levels, row-major over the panel, 0 outside the placed image.
    pub levels: Vec<u16>,
}

/// Where a design of `width`×`height` pixels sits on a panel of `panel` pixels as `encoding`
/// turns it: its placed size and the panel pixel of its top-left corner. Refused (naming
/// `slm`) when the turned image is larger than the panel along either axis.
pub fn layout(
    width: u32,
    height: u32,
    panel: Grid,
    encoding: &PanelEncoding,
    panel_name: &str,
) -> Result<(Grid, [u32; 2]), InputError> {
    let turned = encoding.rotate_deg % 180 == 90;
    let placed = if turned {
        Grid {
            x: height,
            y: width,
        }
    } else {
        Grid {
            x: width,
            y: height,
        }
    };
    if placed.x > panel.x || placed.y > panel.y {
        return Err(InputError::new(
            "slm",
            format!(
                "the design's {width}x{height} px{} do not fit {panel_name}'s {}x{} px",
                if turned { ", rotated," } else { "" },
                panel.x,
                panel.y
            ),
        ));
    }
    Ok((placed, [(panel.x - placed.x) / 2, (panel.y - placed.y) / 2]))
}

/// Place `levels` (the design's `width`×`height` pixels, row-major from the top) on a panel of
/// `panel` pixels as `encoding` says: flipped, rotated, centred. Refused (naming `slm`) when
/// the rotated image is larger than the panel along either axis.
pub fn place(
    levels: &[u16],
    width: u32,
    height: u32,
    panel: Grid,
    encoding: &PanelEncoding,
    panel_name: &str,
) -> Result<PanelImage, InputError> {
    assert_eq!(levels.len(), width as usize * height as usize);
    let (placed, origin) = layout(width, height, panel, encoding, panel_name)?;
    let mut out = vec![0u16; panel.x as usize * panel.y as usize];
    for_each_pixel(
        width,
        height,
        panel,
        origin,
        encoding,
        |design, on_panel| {
            out[on_panel] = levels[design];
        },
    );
    Ok(PanelImage {
        panel,
        placed,
        origin,
        levels: out,
    })
}

/// Calls `f(design_index, panel_index)` for every design pixel: where the flips (first, in
/// the design's frame), the clockwise rotation and the offset `origin` put it on the panel.
fn for_each_pixel(
    width: u32,
    height: u32,
    panel: Grid,
    origin: [u32; 2],
    encoding: &PanelEncoding,
    mut f: impl FnMut(usize, usize),
) {
    let (w, h) = (width as i64, height as i64);
    for j in 0..h {
        for i in 0..w {
            let x = if encoding.flip_x { w - 1 - i } else { i };
            let y = if encoding.flip_y { h - 1 - j } else { j };
            let (u, v) = match encoding.rotate_deg {
                90 => (h - 1 - y, x),
                180 => (w - 1 - x, h - 1 - y),
                270 => (y, w - 1 - x),
                _ => (x, y),
            };
            let at = (origin[1] as i64 + v) * panel.x as i64 + origin[0] as i64 + u;
            f((j * w + i) as usize, at as usize);
        }
    }
}

/// What the sidecar `slm_<nm>nm.json` beside a panel image records: the panel, the image, the
/// wavelength, where the design's pixels are and how a phase became a level. `propagate` and
/// `reconstruct` read it to turn the image back into the phase the panel shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    /// The catalogue panel, its maker and model.
    pub panel: String,
    pub maker: Option<String>,
    pub model: Option<String>,
    /// The image file beside the sidecar.
    pub image: String,
    /// The panel's pixels (width, height) and pitch.
    pub resolution: [u32; 2],
    pub pitch_um: f64,
    /// The wavelength this image is for.
    pub wavelength_nm: f64,
    /// The method that computed the hologram.
    pub method: String,
    /// The design's pixels as placed (after any rotation), and the panel pixel of their
    /// top-left corner.
    pub placed_px: [u32; 2],
    pub origin_px: [u32; 2],
    /// How a phase became a level.
    pub encoding: PanelEncoding,
    pub mapping: String,
    /// Levels in use: 0 to `levels` − 1 (`two_pi_level`).
    pub levels: u32,
    /// How the PNG holds a level.
    pub png: String,
    /// The panel's lookup table, when one was given: the value written for each level.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lut: Option<Vec<u16>>,
}

impl Sidecar {
    /// The design's pixels (width, height), before the rotation.
    pub fn design_px(&self) -> (u32, u32) {
        let [x, y] = self.placed_px;
        if self.encoding.rotate_deg % 180 == 90 {
            (y, x)
        } else {
            (x, y)
        }
    }

    /// The phase field the panel shows over the design's pixels, row-major from the design's
    /// top row: unit amplitude, the phase of each level ([`PanelEncoding::phase`]), the flips
    /// and rotation undone. `panel_levels` is the image, row-major, `resolution` in size.
    pub fn field(&self, panel_levels: &[u16]) -> Result<Vec<Complex64>, InputError> {
        self.encoding.check()?;
        let panel = Grid {
            x: self.resolution[0],
            y: self.resolution[1],
        };
        if panel_levels.len() != panel.x as usize * panel.y as usize {
            return Err(InputError::new(
                "image",
                format!(
                    "{} holds {} pixels, not the {}x{} the sidecar records",
                    self.image,
                    panel_levels.len(),
                    panel.x,
                    panel.y
                ),
            ));
        }
        let (width, height) = self.design_px();
        let (placed, origin) = layout(width, height, panel, &self.encoding, &self.panel)?;
        if origin != self.origin_px || [placed.x, placed.y] != self.placed_px {
            return Err(InputError::new(
                "origin_px",
                format!(
                    "{:?} is not where {}x{} px are centred on {}x{} ({origin:?})",
                    self.origin_px, width, height, panel.x, panel.y
                ),
            ));
        }
        // The value at each design pixel, in the design's order.
        let mut values = vec![0u16; width as usize * height as usize];
        for_each_pixel(
            width,
            height,
            panel,
            origin,
            &self.encoding,
            |design, on_panel| values[design] = panel_levels[on_panel],
        );
        let levels = match &self.lut {
            // Through the table's inverse, each value back to its level (below L by the
            // table's length).
            Some(lut) => {
                let level_of: std::collections::HashMap<u16, u16> = lut
                    .iter()
                    .enumerate()
                    .map(|(l, &v)| (v, l as u16))
                    .collect();
                values
                    .iter()
                    .enumerate()
                    .map(|(k, v)| {
                        level_of.get(v).copied().ok_or_else(|| {
                            InputError::new(
                                "image",
                                format!(
                                    "{} holds {v} at the design's pixel (row {}, column {}), a value the sidecar's lookup table never writes",
                                    self.image,
                                    k / width as usize,
                                    k % width as usize
                                ),
                            )
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?
            }
            // The values are the levels: none of the image past the encoding.
            None => {
                if let Some(&bad) = panel_levels
                    .iter()
                    .find(|&&l| u32::from(l) >= self.encoding.two_pi_level)
                {
                    return Err(InputError::new(
                        "image",
                        format!(
                            "{} holds level {bad}, past the {} levels of its encoding",
                            self.image, self.encoding.two_pi_level
                        ),
                    ));
                }
                values
            }
        };
        Ok(levels
            .iter()
            .map(|&l| Complex64::from_polar(1.0, self.encoding.phase(l)))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every one of the 256 levels is reached, by the phase at the middle of its step, and two
    /// phases one step (2π/256) apart always land on neighbouring levels, never on one: just
    /// either side of every step's edge and at 9,973 phases spread over the turn (a prime
    /// count, so that none falls within rounding of an edge, where either level is right).
    /// The preview's old mapping, round(φ/2π·255), fails the same check (its steps are 2π/255
    /// wide).
    #[test]
    fn every_level_is_reachable_and_no_two_phases_a_step_apart_collide() {
        let e = PanelEncoding::bits(8);
        let step = TAU / 256.0;
        let mut seen = [false; 256];
        for k in 0..256 {
            let l = e.level((k as f64 + 0.5) * step);
            assert_eq!(l as usize, k);
            seen[l as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
        let mut phases: Vec<f64> = (0..9973).map(|n| n as f64 * TAU / 9973.0).collect();
        for k in 0..256 {
            for d in [1e-9, -1e-9] {
                phases.push(k as f64 * step + d);
            }
        }
        let old = |phase: f64| (phase.rem_euclid(TAU) / TAU * 255.0).round() as u16;
        let mut old_collides = false;
        for &phase in &phases {
            let (a, b) = (e.level(phase), e.level(phase + step));
            assert_eq!(b, (a + 1) % 256, "phase {phase}: levels {a} and {b}");
            old_collides |= old(phase) == old(phase + step);
        }
        assert!(old_collides, "the rounded mapping must show the collision");
        // 10 and 12 bits: every level reached too.
        for bits in [10u8, 12] {
            let e = PanelEncoding::bits(bits);
            let n = 1usize << bits;
            let step = TAU / n as f64;
            assert!((0..n).all(|k| e.level((k as f64 + 0.5) * step) as usize == k));
        }
    }

    /// A panel calibrated to show 2π at level 200 uses levels 0–199; inversion writes −φ.
    #[test]
    fn a_two_pi_level_and_an_inversion_map_the_turn() {
        let e = PanelEncoding {
            two_pi_level: 200,
            ..PanelEncoding::bits(8)
        };
        assert_eq!(e.level(TAU - 1e-9), 199);
        assert_eq!(e.level(TAU), 0);
        assert_eq!(e.level(TAU * 0.25), 50);
        let inverted = PanelEncoding {
            invert: true,
            ..PanelEncoding::bits(8)
        };
        assert_eq!(inverted.level(TAU * 0.25 + 1e-9), 191);
    }

    #[test]
    fn the_encoding_refuses_what_a_panel_cannot_take() {
        let bad = |e: PanelEncoding, field: &str| {
            let err = e.check().unwrap_err().to_string();
            assert!(err.starts_with(field), "{err}");
        };
        bad(PanelEncoding::bits(9), "slm-bits");
        bad(
            PanelEncoding {
                two_pi_level: 257,
                ..PanelEncoding::bits(8)
            },
            "slm-2pi-level",
        );
        bad(
            PanelEncoding {
                rotate_deg: 45,
                ..PanelEncoding::bits(8)
            },
            "slm-rotate",
        );
        assert!(PanelEncoding::bits(12).check().is_ok());
    }

    /// A 3x2 image on a 5x4 panel: centred with the padding at 0; flipped and rotated, each
    /// corner lands where the transform puts it; too large a design is refused by name.
    #[test]
    fn the_image_is_flipped_rotated_and_centred_on_the_panel() {
        let levels = [1u16, 2, 3, 4, 5, 6];
        let panel = Grid { x: 5, y: 4 };
        let plain = place(&levels, 3, 2, panel, &PanelEncoding::bits(8), "P").unwrap();
        assert_eq!(plain.origin, [1, 1]);
        #[rustfmt::skip]
        assert_eq!(plain.levels, vec![
            0, 0, 0, 0, 0,
            0, 1, 2, 3, 0,
            0, 4, 5, 6, 0,
            0, 0, 0, 0, 0,
        ]);
        let placed_by = |e: PanelEncoding| place(&levels, 3, 2, panel, &e, "P").unwrap();
        let turned = placed_by(PanelEncoding {
            rotate_deg: 90,
            ..PanelEncoding::bits(8)
        });
        // Clockwise: the bottom-left pixel (4) comes to the top-left.
        assert_eq!((turned.placed.x, turned.placed.y), (2, 3));
        assert_eq!(turned.origin, [1, 0]);
        #[rustfmt::skip]
        assert_eq!(turned.levels, vec![
            0, 4, 1, 0, 0,
            0, 5, 2, 0, 0,
            0, 6, 3, 0, 0,
            0, 0, 0, 0, 0,
        ]);
        let flipped = placed_by(PanelEncoding {
            flip_x: true,
            flip_y: true,
            ..PanelEncoding::bits(8)
        });
        let rotated = placed_by(PanelEncoding {
            rotate_deg: 180,
            ..PanelEncoding::bits(8)
        });
        assert_eq!(flipped.levels, rotated.levels, "both flips are a half turn");
        let e = place(
            &levels,
            3,
            2,
            Grid { x: 2, y: 4 },
            &PanelEncoding::bits(8),
            "P",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("slm") && e.contains("do not fit P"), "{e}");
    }

    /// The sidecar `hologram --slm` would write for `placed` on the 5x4 panel "P".
    fn test_sidecar(
        placed: &PanelImage,
        encoding: PanelEncoding,
        lut: Option<Vec<u16>>,
    ) -> Sidecar {
        Sidecar {
            panel: "P".into(),
            maker: None,
            model: None,
            image: "slm.png".into(),
            resolution: [placed.panel.x, placed.panel.y],
            pitch_um: 8.0,
            wavelength_nm: 532.0,
            method: "stereogram".into(),
            placed_px: [placed.placed.x, placed.placed.y],
            origin_px: placed.origin,
            encoding,
            mapping: String::new(),
            levels: encoding.two_pi_level,
            png: String::new(),
            lut,
        }
    }

    #[test]
    fn a_sidecar_turns_the_panel_image_back_into_the_design_s_phases() {
        // A 3x2 design, every orientation: placed, read back through the sidecar, each pixel
        // shows the phase of its own level (the lower edge of its bin, so within one step).
        let phases = [0.1, 1.0, 2.0, 3.0, 4.0, 6.2];
        let panel = Grid { x: 5, y: 4 };
        for (flip_x, flip_y, rotate_deg, invert) in [
            (false, false, 0, false),
            (true, false, 90, true),
            (false, true, 270, false),
            (true, true, 180, true),
        ] {
            let encoding = PanelEncoding {
                flip_x,
                flip_y,
                rotate_deg,
                invert,
                ..PanelEncoding::bits(8)
            };
            let levels: Vec<u16> = phases.iter().map(|&p| encoding.level(p)).collect();
            let placed = place(&levels, 3, 2, panel, &encoding, "P").unwrap();
            let sidecar = test_sidecar(&placed, encoding, None);
            assert_eq!(sidecar.design_px(), (3, 2));
            let field = sidecar.field(&placed.levels).unwrap();
            let step = TAU / 256.0;
            for (z, &p) in field.iter().zip(&phases) {
                let shown = z.arg().rem_euclid(TAU);
                let lag = (p - shown).rem_euclid(TAU);
                let lag = if invert { (TAU - lag) % TAU } else { lag };
                assert!(
                    lag < step + 1e-12,
                    "{encoding:?}: phase {p} shown as {shown}"
                );
                assert!((z.norm() - 1.0).abs() < 1e-15);
            }
            // It can fail: a wrong origin, a level past the encoding, a short image.
            let moved = Sidecar {
                origin_px: [0, 0],
                ..sidecar.clone()
            };
            assert_eq!(moved.field(&placed.levels).unwrap_err().field, "origin_px");
            let mut past = placed.levels.clone();
            past[0] = 256;
            let narrow = Sidecar {
                encoding: PanelEncoding {
                    bits: 10,
                    ..encoding
                },
                ..sidecar.clone()
            };
            assert_eq!(narrow.field(&past).unwrap_err().field, "image");
            assert_eq!(sidecar.field(&past[1..]).unwrap_err().field, "image");
        }
    }

    #[test]
    fn a_lookup_table_is_read_whole_and_undone_when_read_back() {
        // 4 levels of 2π on an 8-bit panel, as LEVEL VALUE with comments, or values alone.
        let lut = parse_lut("# level value\n0 10\n1, 60\n2 130  # mid\n3 250\n", 4, 8).unwrap();
        assert_eq!(lut, vec![10, 60, 130, 250]);
        assert_eq!(parse_lut("10\n60\n130\n250", 4, 8).unwrap(), lut);
        let why = |text: &str| parse_lut(text, 4, 8).unwrap_err().to_string();
        assert!(why("0 10\n1 60\n2 130").contains("level 3 has no value"));
        assert!(why("0 10\n0 11\n1 60\n2 130\n3 250").contains("given twice"));
        assert!(why("10\n60\n60\n250").contains("levels 1 and 2 both write 60"));
        assert!(why("10\n60\n130\n256").contains("does not fit 8 bits"));
        assert!(why("0 10\n4 60").contains("past the 4 levels"));
        assert!(why("ten").starts_with("slm-lut: line 1"));
        // Placed through the table, read back through its inverse: the same phases.
        let encoding = PanelEncoding {
            two_pi_level: 4,
            ..PanelEncoding::bits(8)
        };
        let phases = [0.1, 1.7, 3.3, 4.9, 0.2, 6.0];
        let levels: Vec<u16> = phases.iter().map(|&p| encoding.level(p)).collect();
        let written: Vec<u16> = levels.iter().map(|&l| lut[l as usize]).collect();
        let panel = Grid { x: 5, y: 4 };
        let placed = place(&written, 3, 2, panel, &encoding, "P").unwrap();
        let sidecar = test_sidecar(&placed, encoding, Some(lut.clone()));
        let field = sidecar.field(&placed.levels).unwrap();
        for (z, &l) in field.iter().zip(&levels) {
            assert!((z.arg().rem_euclid(TAU) - encoding.phase(l)).abs() < 1e-12);
        }
        // A value the table never writes is refused; without the table, the values are taken
        // as levels and refused as past the encoding.
        let mut stray = placed.levels.clone();
        stray[(placed.origin[1] * 5 + placed.origin[0]) as usize] = 11;
        assert!(
            sidecar
                .field(&stray)
                .unwrap_err()
                .reason
                .contains("never writes")
        );
        let plain = Sidecar {
            lut: None,
            ..sidecar
        };
        assert_eq!(plain.field(&placed.levels).unwrap_err().field, "image");
    }
}
