//! The design flags shared by every subcommand that takes a design, and how they combine with
//! `--design`.

use clap::Args;
use holodesign::display::design::EyepieceSpec;
use holodesign::display::{Design, DesignSpec, InputError};

/// A design: `--design FILE|NAME`, overridden field by field by the flags.
#[derive(Debug, Clone, Default, Args)]
pub struct DesignArgs {
    /// A TOML design file, or a built-in design name (`prototype`). Without it and without
    /// design flags, the built-in `prototype`; with flags only, plain defaults fill the rest.
    #[arg(long, value_name = "FILE|NAME")]
    pub design: Option<String>,
    /// Name shown in tables and files.
    #[arg(long)]
    pub name: Option<String>,
    /// SLM pixel pitch, um.
    #[arg(long, value_name = "UM")]
    pub pitch_um: Option<f64>,
    /// Resolution of one panel, pixels.
    #[arg(long, value_name = "WxH")]
    pub resolution: Option<String>,
    /// Panels tiled side by side (same pitch and resolution each).
    #[arg(long, value_name = "AxB")]
    pub tiles: Option<String>,
    /// Wavelengths, nm, comma-separated; the first is reported at the top level.
    #[arg(long, value_name = "NM,...", value_delimiter = ',')]
    pub wavelength_nm: Option<Vec<f64>>,
    /// Illumination of the SLM.
    #[arg(long, value_name = "plane|spherical")]
    pub illumination: Option<String>,
    /// Focus of the converging wave, mm from the SLM (spherical only; default: the shortest
    /// whose eye box meets --eye-box-mm at every wavelength).
    #[arg(long, value_name = "MM")]
    pub focal_length_mm: Option<f64>,
    /// Thin-lens eyepiece: focal length and distance from the SLM, mm.
    #[arg(
        long,
        value_name = "F,S",
        value_delimiter = ',',
        conflicts_with = "no_eyepiece"
    )]
    pub eyepiece_mm: Option<Vec<f64>>,
    /// Remove the eyepiece of --design.
    #[arg(long)]
    pub no_eyepiece: bool,
    /// Required eye box, mm.
    #[arg(long, value_name = "MM")]
    pub eye_box_mm: Option<f64>,
    /// Lowest f-number the optics reach (f/# ≥ 1 for a plain lens).
    #[arg(long, value_name = "N")]
    pub f_number_min: Option<f64>,
    /// Hogel grid (must divide the SLM resolution).
    #[arg(long, value_name = "MxN")]
    pub hogels: Option<String>,
    /// Scene depth range from the SLM, mm.
    #[arg(long, value_name = "D1,D2", value_delimiter = ',')]
    pub depth_range_mm: Option<Vec<f64>>,
    /// Eye relief at which to report a plane-wave display's eye box (eq. 5), mm.
    #[arg(long, value_name = "MM")]
    pub eye_relief_mm: Option<f64>,
    /// Depth of a point whose resolution to report, mm from the SLM (seen behind it under a
    /// converging wave).
    #[arg(long, value_name = "MM")]
    pub point_depth_mm: Option<f64>,
    /// Lateral offset of that point, mm.
    #[arg(long, value_name = "MM")]
    pub point_x_mm: Option<f64>,
    /// Target elemental-image sampling, px per degree.
    #[arg(long, value_name = "PPD")]
    pub angular_sampling_ppd: Option<f64>,
}

impl DesignArgs {
    fn flags(&self) -> Result<DesignSpec, InputError> {
        let eyepiece = match self.eyepiece_mm.as_deref() {
            None => None,
            Some(&[focal_length_mm, distance_mm]) => Some(EyepieceSpec {
                focal_length_mm,
                distance_mm,
            }),
            Some(v) => {
                return Err(InputError::new(
                    "eyepiece",
                    format!(
                        "needs two values F,S (focal length, distance), got {}",
                        v.len()
                    ),
                ));
            }
        };
        Ok(DesignSpec {
            name: self.name.clone(),
            pitch_um: self.pitch_um,
            resolution: self.resolution.clone(),
            tiles: self.tiles.clone(),
            wavelength_nm: self.wavelength_nm.clone(),
            illumination: self.illumination.clone(),
            focal_length_mm: self.focal_length_mm,
            eyepiece,
            eye_box_mm: self.eye_box_mm,
            f_number_min: self.f_number_min,
            hogels: self.hogels.clone(),
            depth_range_mm: self.depth_range_mm.clone(),
            eye_relief_mm: self.eye_relief_mm,
            point_depth_mm: self.point_depth_mm,
            point_x_mm: self.point_x_mm,
            angular_sampling_ppd: self.angular_sampling_ppd,
        })
    }

    /// The spec these arguments describe, before validation.
    pub fn spec(&self) -> anyhow::Result<DesignSpec> {
        let flags = self.flags()?;
        let any_flag = flags != DesignSpec::default() || self.no_eyepiece;
        let base = match self.design.as_deref() {
            Some(name_or_path) => holodesign::inputs::design_spec(name_or_path)?,
            None if any_flag => DesignSpec::default(),
            None => DesignSpec::prototype(),
        };
        let mut spec = base.overlay(&flags);
        if self.no_eyepiece {
            spec.eyepiece = None;
        }
        Ok(spec)
    }

    /// The validated design.
    pub fn design(&self) -> anyhow::Result<Design> {
        Ok(Design::from_spec(&self.spec()?)?)
    }
}
