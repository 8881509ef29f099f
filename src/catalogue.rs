//! The catalogue of off-the-shelf SLMs (`catalogue/slms.toml`, built in): chart markers and
//! optimizer candidates.

use serde::{Deserialize, Serialize};

use crate::display::design::{Grid, parse_grid};
use crate::display::{DesignSpec, InputError};

/// The catalogue shipped with the tool.
pub const BUILTIN: &str = include_str!("../catalogue/slms.toml");

/// One SLM as listed.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Slm {
    /// Short name for labels.
    pub name: String,
    /// Manufacturer.
    pub maker: String,
    /// Product.
    pub model: String,
    /// Pixel pitch, um.
    pub pitch_um: f64,
    /// "WxH" pixels.
    pub resolution: String,
    /// "phase", "amplitude" or "complex".
    pub modulation: String,
    /// Where the numbers come from.
    pub source: String,
}

impl Slm {
    /// Resolution as a grid.
    pub fn pixels(&self) -> Result<Grid, InputError> {
        parse_grid("resolution", &self.resolution)
    }

    /// Width, mm.
    pub fn width_mm(&self) -> f64 {
        self.pixels()
            .map_or(f64::NAN, |g| g.x as f64 * self.pitch_um * 1e-3)
    }

    /// Set this SLM's pitch and resolution on a spec.
    pub fn apply(&self, spec: &mut DesignSpec) {
        spec.pitch_um = Some(self.pitch_um);
        spec.resolution = Some(self.resolution.clone());
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    slm: Vec<Slm>,
}

/// Parse a catalogue file's text; every entry's resolution must parse and names be unique.
pub fn parse(text: &str) -> Result<Vec<Slm>, String> {
    let file: File = toml::from_str(text).map_err(|e| e.to_string())?;
    for (i, s) in file.slm.iter().enumerate() {
        s.pixels().map_err(|e| format!("slm '{}': {e}", s.name))?;
        if !(s.pitch_um.is_finite() && s.pitch_um > 0.0) {
            return Err(format!("slm '{}': pitch_um must be positive", s.name));
        }
        if file.slm[..i].iter().any(|o| o.name == s.name) {
            return Err(format!("slm '{}' is listed twice", s.name));
        }
    }
    Ok(file.slm)
}

/// The built-in catalogue.
pub fn builtin() -> Vec<Slm> {
    parse(BUILTIN).expect("the built-in catalogue parses")
}

/// Look an SLM up by name (case-insensitive).
pub fn find<'a>(catalogue: &'a [Slm], name: &str) -> Option<&'a Slm> {
    catalogue.iter().find(|s| s.name.eq_ignore_ascii_case(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_catalogue_has_the_paper_slms() {
        let c = builtin();
        for (name, pitch, res) in [
            ("PLUTO", 8.0, "1920x1080"),
            ("LETO", 6.4, "1920x1080"),
            ("GAEA", 3.74, "4094x2464"),
            ("L3C07U", 8.5, "1920x1080"),
            ("Meadowlark", 9.2, "1920x1152"),
        ] {
            let s = find(&c, name).unwrap_or_else(|| panic!("{name} missing"));
            assert_eq!((s.pitch_um, s.resolution.as_str()), (pitch, res));
        }
    }

    #[test]
    fn bad_catalogues_are_refused() {
        assert!(parse("[[slm]]\nname = \"a\"").is_err());
        let one = "[[slm]]\nname=\"a\"\nmaker=\"m\"\nmodel=\"x\"\npitch_um=8.0\nresolution=\"10x10\"\nmodulation=\"phase\"\nsource=\"s\"\n";
        assert!(parse(one).is_ok());
        assert!(parse(&format!("{one}{one}")).unwrap_err().contains("twice"));
        assert!(parse(&one.replace("10x10", "10x")).is_err());
    }
}
