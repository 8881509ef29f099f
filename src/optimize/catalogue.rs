//! A catalogue of off-the-shelf SLMs, as written: a TOML list
//!
//! ```toml
//! [[slm]]
//! name = "HOLOEYE GAEA-2"
//! pitch_um = 3.74
//! resolution = "4094x2464"
//! ```
//!
//! or one `NAME,PITCH_UM,WxH` per command-line flag. Validation into an [`Slm`] happens in
//! [`SlmSpec::to_slm`], called by [`super::Problem::from_spec`].

use serde::{Deserialize, Serialize};

use super::Slm;
use crate::display::InputError;
use crate::display::design::{Grid, parse_grid};

/// One SLM as written.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SlmSpec {
    /// Product name.
    pub name: String,
    /// Pixel pitch, micrometres.
    pub pitch_um: f64,
    /// Resolution, "WxH" pixels.
    pub resolution: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CatalogueFile {
    #[serde(default)]
    slm: Vec<SlmSpec>,
}

/// Parse a catalogue file's text (`[[slm]]` tables with `name`, `pitch_um`, `resolution`).
pub fn parse_catalogue(text: &str) -> Result<Vec<SlmSpec>, toml::de::Error> {
    Ok(toml::from_str::<CatalogueFile>(text)?.slm)
}

impl SlmSpec {
    /// Parse `NAME,PITCH_UM,WxH` (the name may itself contain commas).
    pub fn from_flag(text: &str) -> Result<SlmSpec, InputError> {
        let mut parts = text.rsplitn(3, ',');
        let (Some(resolution), Some(pitch), Some(name)) =
            (parts.next(), parts.next(), parts.next())
        else {
            return Err(InputError::new(
                "slm",
                format!("'{text}' is not of the form NAME,PITCH_UM,WxH"),
            ));
        };
        let pitch_um = pitch.trim().parse::<f64>().map_err(|_| {
            InputError::new(
                "slm",
                format!("'{text}': pitch '{}' is not a number (um)", pitch.trim()),
            )
        })?;
        Ok(SlmSpec {
            name: name.trim().to_string(),
            pitch_um,
            resolution: resolution.trim().to_string(),
        })
    }

    /// Validate against the design's wavelengths; the panel is tiled as `tiles`.
    pub fn to_slm(&self, tiles: Grid, longest_wavelength_m: f64) -> Result<Slm, InputError> {
        if self.name.is_empty() {
            return Err(InputError::new(
                "slm",
                "a catalogue entry has an empty name",
            ));
        }
        let p = self.pitch_um;
        if !p.is_finite() || p <= 0.0 {
            return Err(InputError::new(
                "slm",
                format!("{}: pitch {p} um must be greater than zero", self.name),
            ));
        }
        if p * 1e-6 <= longest_wavelength_m / 2.0 {
            return Err(InputError::new(
                "slm",
                format!(
                    "{}: pitch {p} um is not above half the longest wavelength ({:.4} um): no \
                     diffraction angle exists (eq. 2)",
                    self.name,
                    longest_wavelength_m / 2.0 * 1e6
                ),
            ));
        }
        let panel = parse_grid("resolution", &self.resolution)
            .map_err(|e| InputError::new("slm", format!("{}: {e}", self.name)))?;
        Ok(Slm {
            name: Some(self.name.clone()),
            pitch_um: p,
            panel,
            tiles,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_and_files_parse() {
        let s = SlmSpec::from_flag("HOLOEYE GAEA-2, 3.74, 4094x2464").unwrap();
        assert_eq!(s.name, "HOLOEYE GAEA-2");
        assert_eq!(s.pitch_um, 3.74);
        assert_eq!(s.resolution, "4094x2464");
        let s = SlmSpec::from_flag("A, B,8,1920x1080").unwrap();
        assert_eq!(s.name, "A, B");
        assert!(SlmSpec::from_flag("8,1920x1080").is_err());
        assert!(SlmSpec::from_flag("x,eight,1920x1080").is_err());

        let list = parse_catalogue(
            "[[slm]]\nname = \"a\"\npitch_um = 8.0\nresolution = \"1920x1080\"\n\
             [[slm]]\nname = \"b\"\npitch_um = 3.74\nresolution = \"4094x2464\"\n",
        )
        .unwrap();
        assert_eq!(list.len(), 2);
        assert_eq!(list[1].name, "b");
        assert!(parse_catalogue("[[slm]]\nname = \"a\"\npitch = 8.0\n").is_err());
    }
}
