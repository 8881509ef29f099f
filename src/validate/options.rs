//! A validation's options as a user writes them (the flags of `holodesign validate`, the
//! keyword arguments of the Python package's `validate`), checked once and turned into a
//! [`Plan`].

use serde::Deserialize;

use super::{Plan, Site};
use crate::cgh::Method;
use crate::display::InputError;

/// The most single draws [`Options::draws`] takes: each is one more hologram and
/// reconstruction per method.
pub const MAX_DRAWS: u32 = 4096;

/// The options of one validation, in the user's units, named as the command's flags are
/// (with underscores). Every field has the command's default.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Options {
    /// Method labels (the label grammar of [`crate::cgh::method`]); empty: the paper's.
    pub methods: Vec<String>,
    /// Pass at this PSNR against the reference, dB, at every depth and site.
    pub tolerance_db: f64,
    /// Sites by name (`centre`, `discontinuity`, ..., or `all`).
    pub sites: Vec<String>,
    /// Tiles of N×N hogels.
    pub tile_hogels: u32,
    /// Focus depths, mm behind the SLM (none: the scene's nearest, middle and farthest).
    pub focus_mm: Option<Vec<f64>>,
    /// Pupil diameter, mm.
    pub pupil_mm: f64,
    /// Seed of the initial phases.
    pub seed: u64,
    /// The compared crop's side, pixels.
    pub reference_px: Option<u32>,
    /// Initial phases: random, smooth or zero.
    pub phases: String,
    /// The eye's acuity, arcmin FWHM.
    pub acuity_arcmin: f64,
    /// The reference's pupil cells across the diameter.
    pub pupil_samples: u32,
    /// Also measure the light-field methods' error budget.
    pub budget: bool,
    /// Single draws of the random phases to check the expected intensity against.
    pub draws: u32,
    /// Time each method by runs lasting at least this long, s.
    pub timing_s: f64,
    /// Also build the reference hologram of the scene sampled this many image pixels apart.
    pub reference_hologram: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            methods: Vec::new(),
            tolerance_db: 30.0,
            sites: vec!["centre".into(), "discontinuity".into()],
            tile_hogels: 1,
            focus_mm: None,
            pupil_mm: 4.0,
            seed: 1,
            reference_px: None,
            phases: "random".into(),
            acuity_arcmin: 1.0,
            pupil_samples: 16,
            budget: false,
            draws: 0,
            timing_s: 1.0,
            reference_hologram: None,
        }
    }
}

impl Options {
    /// The plan these options describe, or the first option that is wrong, by name.
    pub fn plan(&self) -> Result<Plan, InputError> {
        if !self.tolerance_db.is_finite() {
            return Err(InputError::new(
                "tolerance_db",
                format!("{} is not a number of dB", self.tolerance_db),
            ));
        }
        if !(self.pupil_mm.is_finite() && self.pupil_mm > 0.0) {
            return Err(InputError::new(
                "pupil_mm",
                format!("{} must be a positive diameter", self.pupil_mm),
            ));
        }
        if let Some(d) = &self.focus_mm
            && let Some(bad) = d.iter().find(|z| !(z.is_finite() && **z > 0.0))
        {
            return Err(InputError::new(
                "focus_mm",
                format!("{bad} must be a depth behind the SLM (> 0)"),
            ));
        }
        if self.draws > MAX_DRAWS {
            return Err(InputError::new(
                "draws",
                format!(
                    "{} is more than {MAX_DRAWS}: each draw is one more hologram and reconstruction per method",
                    self.draws
                ),
            ));
        }
        let mut sites = Vec::new();
        for name in &self.sites {
            if name == "all" {
                sites.extend(Site::ALL);
            } else {
                sites.push(
                    name.parse::<Site>()
                        .map_err(|why| InputError::new("sites", why))?,
                );
            }
        }
        let methods = if self.methods.is_empty() {
            vec![Method::paper()]
        } else {
            self.methods
                .iter()
                .map(|label| {
                    label
                        .parse::<Method>()
                        .map_err(|e| InputError::new("method", e.0))
                })
                .collect::<Result<_, _>>()?
        };
        Ok(Plan {
            methods,
            sites,
            tolerance_psnr_db: self.tolerance_db,
            tile_hogels: self.tile_hogels,
            pupil_diameter_m: self.pupil_mm * 1e-3,
            focus_depths_m: self
                .focus_mm
                .as_ref()
                .map(|d| d.iter().map(|z| z * 1e-3).collect()),
            seed: self.seed,
            phases: Some(crate::inputs::phases(&self.phases, self.seed)?),
            reference_px: self.reference_px,
            acuity_arcmin: self.acuity_arcmin,
            pupil_samples: self.pupil_samples,
            budget: self.budget,
            draws: self.draws,
            timing_s: self.timing_s,
            hologram_spacing_px: self.reference_hologram,
            ..Plan::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_plan_defaults() {
        let plan = Options::default().plan().unwrap();
        let default = Plan::default();
        assert_eq!(plan.methods, default.methods);
        assert_eq!(plan.sites, default.sites);
        assert_eq!(plan.pupil_diameter_m, default.pupil_diameter_m);
        assert_eq!(plan.tolerance_psnr_db, default.tolerance_psnr_db);
        assert_eq!(plan.phases(), default.phases());
    }

    #[test]
    fn a_wrong_option_is_named() {
        let field = |o: Options| o.plan().unwrap_err().field;
        assert_eq!(
            field(Options {
                pupil_mm: -1.0,
                ..Options::default()
            }),
            "pupil_mm"
        );
        assert_eq!(
            field(Options {
                sites: vec!["middle".into()],
                ..Options::default()
            }),
            "sites"
        );
        assert_eq!(
            field(Options {
                methods: vec!["nope".into()],
                ..Options::default()
            }),
            "method"
        );
        assert_eq!(
            field(Options {
                phases: "speckle".into(),
                ..Options::default()
            }),
            "phases"
        );
        assert_eq!(
            field(Options {
                draws: MAX_DRAWS + 1,
                ..Options::default()
            }),
            "draws"
        );
        let json: Result<Options, _> = serde_json::from_str(r#"{"pupil_size": 4}"#);
        assert!(json.unwrap_err().to_string().contains("pupil_size"));
    }
}
