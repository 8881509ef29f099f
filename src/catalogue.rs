//! The catalogue of off-the-shelf SLMs (`catalogue/slms.toml`, built in): chart markers and
//! optimizer candidates. One entry type, [`Slm`], and one parser, [`parse`], for the built-in
//! file and the user's (`optimize --slm-file`, where only `name`, `pitch_um` and `resolution`
//! are required); [`Slm::from_flag`] reads the `NAME,PITCH_UM,WxH` of `optimize --slm`.

use serde::{Deserialize, Serialize};

use crate::display::design::{Grid, parse_grid};
use crate::display::{DesignSpec, InputError};

/// The catalogue shipped with the tool.
pub const BUILTIN: &str = include_str!("../catalogue/slms.toml");

/// One SLM as listed (or as given on the command line).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Slm {
    /// Short name for labels.
    pub name: String,
    /// Manufacturer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maker: Option<String>,
    /// Product.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Pixel pitch, um.
    pub pitch_um: f64,
    /// "WxH" pixels.
    pub resolution: String,
    /// "phase", "amplitude" or "complex".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modulation: Option<String>,
    /// Where the numbers come from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

impl Slm {
    /// Parse `NAME,PITCH_UM,WxH` (the name may itself contain commas); checked by
    /// [`Slm::check`] where it is used.
    pub fn from_flag(text: &str) -> Result<Slm, InputError> {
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
        Ok(Slm {
            name: name.trim().to_string(),
            pitch_um,
            resolution: resolution.trim().to_string(),
            ..Slm::default()
        })
    }

    /// Check the entry (a name, a positive pitch, a resolution that parses) and return its
    /// resolution as a grid.
    pub fn check(&self) -> Result<Grid, InputError> {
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
        self.pixels()
            .map_err(|e| InputError::new("slm", format!("{}: {e}", self.name)))
    }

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
    #[serde(default)]
    slm: Vec<Slm>,
}

/// Parse a catalogue file's text (`[[slm]]` tables); every entry must pass [`Slm::check`]
/// and names be unique.
pub fn parse(text: &str) -> Result<Vec<Slm>, InputError> {
    let file: File = toml::from_str(text).map_err(|e| InputError::new("slm", e.to_string()))?;
    for (i, s) in file.slm.iter().enumerate() {
        s.check()?;
        if file.slm[..i].iter().any(|o| o.name == s.name) {
            return Err(InputError::new(
                "slm",
                format!("{} is listed twice", s.name),
            ));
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
        assert!(
            parse(&format!("{one}{one}"))
                .unwrap_err()
                .to_string()
                .contains("twice")
        );
        assert!(parse(&one.replace("10x10", "10x")).is_err());
        assert!(parse(&one.replace("8.0", "0.0")).is_err());
        assert!(parse("[[slm]]\nname = \"a\"\npitch = 8.0\n").is_err());
    }

    #[test]
    fn flags_and_short_entries_parse() {
        let s = Slm::from_flag("HOLOEYE GAEA-2, 3.74, 4094x2464").unwrap();
        assert_eq!(s.name, "HOLOEYE GAEA-2");
        assert_eq!(s.pitch_um, 3.74);
        assert_eq!(s.resolution, "4094x2464");
        let s = Slm::from_flag("A, B,8,1920x1080").unwrap();
        assert_eq!(s.name, "A, B");
        assert!(Slm::from_flag("8,1920x1080").is_err());
        assert!(Slm::from_flag("x,eight,1920x1080").is_err());

        // Name, pitch and resolution are enough.
        let list = parse(
            "[[slm]]\nname = \"a\"\npitch_um = 8.0\nresolution = \"1920x1080\"\n\
             [[slm]]\nname = \"b\"\npitch_um = 3.74\nresolution = \"4094x2464\"\n",
        )
        .unwrap();
        assert_eq!(list.len(), 2);
        assert_eq!(list[1].name, "b");
        assert_eq!(list[1].maker, None);
    }
}
