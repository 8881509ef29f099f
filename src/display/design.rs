//! A display design in two stages: [`DesignSpec`], as the user wrote it (a TOML design file or
//! command-line flags, in mm, um, nm), and [`Design`], validated and in SI units. Unit
//! conversion, defaults and validation happen only in [`Design::from_spec`]; nothing
//! downstream re-checks.
//!
//! Plain defaults, used for every field a spec leaves out (the built-in `prototype` sets them
//! all): one panel, plane illumination, 532 nm, no eyepiece, 10 mm eye box, f/# limit 1,
//! scene depth range 10–1000 mm from the SLM, 30 px per degree, and the hogel grid whose hogels
//! are nearest 1 mm (sec. 7.6). Pitch and resolution have no default.

use serde::{Deserialize, Serialize};

use super::error::InputError;
use super::optics;

/// A design as written: every field optional, units in the field names.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// A name for tables and files.
    pub name: Option<String>,
    /// SLM pixel pitch, micrometres.
    pub pitch_um: Option<f64>,
    /// Resolution of one panel, "WxH" pixels.
    pub resolution: Option<String>,
    /// Panels tiled side by side, "AxB".
    pub tiles: Option<String>,
    /// Wavelengths, nanometres.
    pub wavelength_nm: Option<Vec<f64>>,
    /// "plane" or "spherical".
    pub illumination: Option<String>,
    /// Focal distance of the converging wave from the SLM, millimetres (spherical only;
    /// without it, the shortest one that meets the eye box).
    pub focal_length_mm: Option<f64>,
    /// A thin-lens eyepiece between the SLM and the eye.
    pub eyepiece: Option<EyepieceSpec>,
    /// Required eye box, millimetres.
    pub eye_box_mm: Option<f64>,
    /// Lowest f-number the optics can reach.
    pub f_number_min: Option<f64>,
    /// Hogel grid, "MxN".
    pub hogels: Option<String>,
    /// Scene depth range [d1, d2] from the SLM, millimetres.
    pub depth_range_mm: Option<Vec<f64>>,
    /// Eye relief at which to evaluate a plane-wave display's eye box (eq. 5), millimetres.
    pub eye_relief_mm: Option<f64>,
    /// Depth of a point whose resolution to report, millimetres from the SLM.
    pub point_depth_mm: Option<f64>,
    /// Lateral offset of that point, millimetres.
    pub point_x_mm: Option<f64>,
    /// Target angular sampling of the elemental images, pixels per degree.
    pub angular_sampling_ppd: Option<f64>,
}

/// An eyepiece as written.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EyepieceSpec {
    /// Focal length, millimetres.
    pub focal_length_mm: f64,
    /// Distance from the SLM, millimetres.
    pub distance_mm: f64,
}

impl DesignSpec {
    /// The paper's prototype (sec. 6.2): GAEA phase SLM, 3.74 um, computed at 3840×2160, RGB
    /// 642/515/442 nm, plane illumination into a 75 mm eyepiece 50 mm from the SLM, 10 mm eye
    /// box, 16×9 hogels. The scene depth range (100–1000 mm behind the virtual SLM) is ours: the
    /// paper does not state one.
    pub fn prototype() -> Self {
        DesignSpec {
            name: Some("prototype".into()),
            pitch_um: Some(3.74),
            resolution: Some("3840x2160".into()),
            tiles: Some("1x1".into()),
            wavelength_nm: Some(vec![642.0, 515.0, 442.0]),
            illumination: Some("plane".into()),
            focal_length_mm: None,
            eyepiece: Some(EyepieceSpec {
                focal_length_mm: 75.0,
                distance_mm: 50.0,
            }),
            eye_box_mm: Some(10.0),
            f_number_min: Some(1.0),
            hogels: Some("16x9".into()),
            depth_range_mm: Some(vec![100.0, 1000.0]),
            eye_relief_mm: None,
            point_depth_mm: None,
            point_x_mm: None,
            angular_sampling_ppd: Some(30.0),
        }
    }

    /// A built-in design by name.
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "prototype" => Some(Self::prototype()),
            _ => None,
        }
    }

    /// Names of the built-in designs.
    pub const BUILTINS: &'static [&'static str] = &["prototype"];

    /// Parse a TOML design file's text.
    pub fn from_toml(text: &str) -> Result<Self, toml::de::Error> {
        toml::from_str(text)
    }

    /// This spec with every field that `over` sets replaced by `over`'s value.
    pub fn overlay(mut self, over: &DesignSpec) -> Self {
        macro_rules! take {
            ($($f:ident),*) => { $( if over.$f.is_some() { self.$f = over.$f.clone(); } )* };
        }
        take!(
            name,
            pitch_um,
            resolution,
            tiles,
            wavelength_nm,
            illumination,
            focal_length_mm,
            eyepiece,
            eye_box_mm,
            f_number_min,
            hogels,
            depth_range_mm,
            eye_relief_mm,
            point_depth_mm,
            point_x_mm,
            angular_sampling_ppd
        );
        self
    }
}

/// A grid of whole counts (pixels, panels, hogels) across x and y.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Grid {
    /// Count along x (width).
    pub x: u32,
    /// Count along y (height).
    pub y: u32,
}

/// The illumination of the physical SLM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Illumination {
    /// Collimated.
    Plane,
    /// Converging to a focus `focal_length_m` from the SLM on its axis.
    Spherical {
        /// d_F, metres.
        focal_length_m: f64,
    },
}

/// Where a spherical design's focal length came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FocalLengthSource {
    /// Given by the user.
    Given,
    /// The shortest focal length whose eye box (eq. 9) meets the requirement for every
    /// wavelength; this wavelength binds.
    ShortestForEyeBox {
        /// The binding wavelength, metres.
        wavelength_m: f64,
    },
}

/// A thin-lens eyepiece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eyepiece {
    /// Focal length, metres.
    pub focal_length_m: f64,
    /// Distance from the SLM toward the eye, metres (less than the focal length).
    pub distance_m: f64,
}

/// A scene point whose resolution is reported.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenePoint {
    /// Distance from the (virtual) SLM, metres. Under a converging wave this is where the
    /// point is seen, behind the SLM.
    pub depth_m: f64,
    /// Lateral offset, metres.
    pub x_m: f64,
}

/// A validated design, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Name for tables and files.
    pub name: String,
    /// Pixel pitch of the physical SLM, metres.
    pub pitch_m: f64,
    /// Resolution of one panel.
    pub panel: Grid,
    /// Panels tiled side by side.
    pub tiles: Grid,
    /// Wavelengths in the order given, metres.
    pub wavelengths_m: Vec<f64>,
    /// Illumination of the physical SLM.
    pub illumination: Illumination,
    /// For spherical illumination, where d_F came from.
    pub focal_length_source: Option<FocalLengthSource>,
    /// Optional eyepiece.
    pub eyepiece: Option<Eyepiece>,
    /// Required eye box, metres.
    pub eye_box_m: f64,
    /// Lowest f-number the optics can reach.
    pub f_number_min: f64,
    /// Hogel grid; divides the SLM resolution.
    pub hogels: Grid,
    /// Scene depth range [d1, d2] from the (virtual) SLM, metres.
    pub depth_near_m: f64,
    /// Far end of the depth range, metres.
    pub depth_far_m: f64,
    /// Eye relief for the plane-wave eye box of eq. 5, metres.
    pub eye_relief_m: Option<f64>,
    /// A point whose resolution is reported.
    pub point: Option<ScenePoint>,
    /// Target elemental-image sampling, pixels per radian.
    pub angular_sampling_per_rad: f64,
}

/// The display the eye sees: the SLM itself, or its virtual image through the eyepiece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffectiveSlm {
    /// Pixel pitch, metres.
    pub pitch_m: f64,
    /// Total resolution (all tiles).
    pub pixels: Grid,
    /// Focal distance of the converging wave from this SLM, metres; `None` for a plane wave.
    pub focal_length_m: Option<f64>,
    /// Lateral magnification from the physical SLM (1 without an eyepiece).
    pub magnification: f64,
    /// Distance from the eyepiece back to this (virtual) SLM, metres.
    pub behind_eyepiece_m: Option<f64>,
    /// Distance from the eyepiece to the focus, metres.
    pub eyepiece_to_focus_m: Option<f64>,
}

impl EffectiveSlm {
    /// Width w_s, metres.
    pub fn width_m(&self) -> f64 {
        self.pixels.x as f64 * self.pitch_m
    }
    /// Height, metres.
    pub fn height_m(&self) -> f64 {
        self.pixels.y as f64 * self.pitch_m
    }
    /// Diagonal, metres.
    pub fn diagonal_m(&self) -> f64 {
        self.width_m().hypot(self.height_m())
    }
    /// Pixel count P_ws.
    pub fn pixel_count(&self) -> u64 {
        self.pixels.x as u64 * self.pixels.y as u64
    }
}

/// Said when a required field is missing: the user may have meant to modify a built-in.
const FROM_SCRATCH: &str = "design flags without --design describe a design from scratch \
(add --design prototype to change the built-in one instead)";

const MM: f64 = 1e-3;
const UM: f64 = 1e-6;
const NM: f64 = 1e-9;

impl Design {
    /// Validate a spec, fill the plain defaults, convert to SI. Fields are checked in a fixed
    /// order (SLM, wavelengths, requirements, eyepiece, illumination, hogels, depth range, eye
    /// relief, point, sampling), so that a spec with several faults always reports the same one.
    pub fn from_spec(spec: &DesignSpec) -> Result<Design, InputError> {
        let name = spec.name.clone().unwrap_or_else(|| "custom".into());
        let slm = Slm::from_spec(spec)?;
        let wavelengths_m = wavelengths_m(spec, &slm)?;
        let eye_box_m = positive("eye_box_mm", spec.eye_box_mm.unwrap_or(10.0), "mm")? * MM;
        let f_number_min = positive("f_number_min", spec.f_number_min.unwrap_or(1.0), "")?;
        let eyepiece = spec.eyepiece.map(eyepiece).transpose()?;
        let (illumination, focal_length_source) =
            illumination(spec, &slm, &wavelengths_m, eye_box_m, eyepiece)?;
        let hogels = hogels(spec, &slm)?;
        let [depth_near_m, depth_far_m] = depth_range_m(spec)?;
        let eye_relief_m = eye_relief_m(spec, illumination, eyepiece)?;
        let point = point(spec)?;
        let angular_sampling_per_rad = angular_sampling_per_rad(spec)?;

        let design = Design {
            name,
            pitch_m: slm.pitch_m,
            panel: slm.panel,
            tiles: slm.tiles,
            wavelengths_m,
            illumination,
            focal_length_source,
            eyepiece,
            eye_box_m,
            f_number_min,
            hogels,
            depth_near_m,
            depth_far_m,
            eye_relief_m,
            point,
            angular_sampling_per_rad,
        };
        design.effective()?;
        Ok(design)
    }

    /// [`Design::effective`] of a design [`Design::from_spec`] built, which checked that it
    /// has one.
    pub fn effective_slm(&self) -> EffectiveSlm {
        self.effective()
            .expect("a validated design has an effective SLM")
    }

    /// The display the eye sees. Without an eyepiece, the SLM itself. With one, the SLM's
    /// virtual image: at v = s·f/(f − s) behind the lens, magnified f/(f − s); the wave leaving
    /// the lens converges at b with 1/b = 1/f + 1/a, where a is the distance past the lens at
    /// which the incident wave would have focused (∞ for a plane wave), so the virtual SLM is
    /// lit by a wave converging at d_F = v + b.
    pub fn effective(&self) -> Result<EffectiveSlm, InputError> {
        let pixels = total_pixels(self.panel, self.tiles)?;
        let physical_focus = match self.illumination {
            Illumination::Plane => None,
            Illumination::Spherical { focal_length_m } => Some(focal_length_m),
        };
        let Some(e) = self.eyepiece else {
            return Ok(EffectiveSlm {
                pitch_m: self.pitch_m,
                pixels,
                focal_length_m: physical_focus,
                magnification: 1.0,
                behind_eyepiece_m: None,
                eyepiece_to_focus_m: None,
            });
        };
        let (f, s) = (e.focal_length_m, e.distance_m);
        let v = s * f / (f - s);
        let magnification = f / (f - s);
        let inverse_a = match physical_focus {
            None => 0.0,
            Some(d) if d == s => {
                return Err(InputError::new(
                    "focal_length_mm",
                    "puts the focus on the eyepiece itself; the wave leaving it is undefined",
                ));
            }
            Some(d) => 1.0 / (d - s),
        };
        let inverse_b = 1.0 / f + inverse_a;
        if inverse_b <= 0.0 {
            return Err(InputError::new(
                "focal_length_mm",
                "with this eyepiece the wave leaving it does not converge: no focus, no eye box",
            ));
        }
        let b = 1.0 / inverse_b;
        Ok(EffectiveSlm {
            pitch_m: self.pitch_m * magnification,
            pixels,
            focal_length_m: Some(v + b),
            magnification,
            behind_eyepiece_m: Some(v),
            eyepiece_to_focus_m: Some(b),
        })
    }
}

/// The physical SLM as validated: pitch, panel resolution and tiling.
struct Slm {
    /// Pitch as written, micrometres (quoted back in messages).
    pitch_um: f64,
    pitch_m: f64,
    panel: Grid,
    tiles: Grid,
}

impl Slm {
    /// Pitch and resolution are required (no default); one panel unless tiled.
    fn from_spec(spec: &DesignSpec) -> Result<Slm, InputError> {
        let pitch_um = spec.pitch_um.ok_or_else(|| {
            InputError::new(
                "pitch_um",
                format!("is required (the SLM pixel pitch, um); {FROM_SCRATCH}"),
            )
        })?;
        let pitch_m = positive("pitch_um", pitch_um, "um")? * UM;
        let panel = parse_grid(
            "resolution",
            spec.resolution.as_deref().ok_or_else(|| {
                InputError::new(
                    "resolution",
                    format!("is required (WxH pixels); {FROM_SCRATCH}"),
                )
            })?,
        )?;
        let tiles = parse_grid("tiles", spec.tiles.as_deref().unwrap_or("1x1"))?;
        Ok(Slm {
            pitch_um,
            pitch_m,
            panel,
            tiles,
        })
    }
}

/// The wavelengths in metres (default 532 nm), each one the pitch can diffract (eq. 2).
fn wavelengths_m(spec: &DesignSpec, slm: &Slm) -> Result<Vec<f64>, InputError> {
    let wavelengths_nm = spec.wavelength_nm.clone().unwrap_or_else(|| vec![532.0]);
    if wavelengths_nm.is_empty() {
        return Err(InputError::new(
            "wavelength_nm",
            "needs at least one wavelength",
        ));
    }
    if wavelengths_nm.len() > MAX_WAVELENGTHS {
        return Err(InputError::new(
            "wavelength_nm",
            format!(
                "{} wavelengths are more than {MAX_WAVELENGTHS}: each one is a set of metrics, a hologram and its files",
                wavelengths_nm.len()
            ),
        ));
    }
    let mut wavelengths_m = Vec::with_capacity(wavelengths_nm.len());
    for &nm in &wavelengths_nm {
        let m = positive("wavelength_nm", nm, "nm")? * NM;
        if slm.pitch_m <= m / 2.0 {
            return Err(InputError::new(
                "pitch_um",
                format!(
                    "{} um is not above half the wavelength ({:.4} um at {nm} nm): \
                     no diffraction angle exists (eq. 2 needs λ/2Δp < 1)",
                    slm.pitch_um,
                    m / 2.0 / UM
                ),
            ));
        }
        // Files, CSV columns and report keys name a wavelength in whole nm.
        if let Some(other) = wavelengths_nm
            .iter()
            .take(wavelengths_m.len())
            .find(|&&o| o.round() == nm.round())
        {
            return Err(InputError::new(
                "wavelength_nm",
                format!(
                    "{other} and {nm} nm are both {} nm (files and reports name a wavelength in whole nm); give distinct wavelengths",
                    nm.round()
                ),
            ));
        }
        wavelengths_m.push(m);
    }
    Ok(wavelengths_m)
}

/// The eyepiece in metres; the SLM must sit inside its focal length.
fn eyepiece(e: EyepieceSpec) -> Result<Eyepiece, InputError> {
    let focal_length_m = positive("eyepiece", e.focal_length_mm, "mm (focal length)")? * MM;
    let distance_m = non_negative("eyepiece", e.distance_mm, "mm (distance)")? * MM;
    if distance_m >= focal_length_m {
        return Err(InputError::new(
            "eyepiece",
            format!(
                "the SLM is {} mm from a {} mm eyepiece: it must sit inside the focal \
                 length for the eyepiece to form a magnified virtual SLM",
                e.distance_mm, e.focal_length_mm
            ),
        ));
    }
    Ok(Eyepiece {
        focal_length_m,
        distance_m,
    })
}

/// The illumination (default plane) and, for a converging wave, where its focal length came
/// from: given, or without an eyepiece the shortest that meets the eye box at every wavelength.
fn illumination(
    spec: &DesignSpec,
    slm: &Slm,
    wavelengths_m: &[f64],
    eye_box_m: f64,
    eyepiece: Option<Eyepiece>,
) -> Result<(Illumination, Option<FocalLengthSource>), InputError> {
    match spec.illumination.as_deref().unwrap_or("plane") {
        "plane" => {
            if spec.focal_length_mm.is_some() {
                return Err(InputError::new(
                    "focal_length_mm",
                    "applies only to spherical illumination (set illumination = spherical)",
                ));
            }
            Ok((Illumination::Plane, None))
        }
        "spherical" => match spec.focal_length_mm {
            Some(f) => {
                let focal_length_m = positive("focal_length_mm", f, "mm")? * MM;
                Ok((
                    Illumination::Spherical { focal_length_m },
                    Some(FocalLengthSource::Given),
                ))
            }
            None => {
                if eyepiece.is_some() {
                    return Err(InputError::new(
                        "focal_length_mm",
                        "is required for spherical illumination through an eyepiece",
                    ));
                }
                // The shortest λ has the narrowest cone and so needs the longest d_F.
                let (focal_length_m, wavelength_m) = wavelengths_m
                    .iter()
                    .map(|&l| (optics::cone_crossing_distance(eye_box_m, l, slm.pitch_m), l))
                    .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
                Ok((
                    Illumination::Spherical { focal_length_m },
                    Some(FocalLengthSource::ShortestForEyeBox { wavelength_m }),
                ))
            }
        },
        other => Err(InputError::new(
            "illumination",
            format!("'{other}' is not one of: plane, spherical"),
        )),
    }
}

/// The hogel grid as written, if it divides the whole SLM into whole hogels, or the default
/// grid of hogels nearest 1 mm.
fn hogels(spec: &DesignSpec, slm: &Slm) -> Result<Grid, InputError> {
    let pixels = total_pixels(slm.panel, slm.tiles)?;
    let Some(text) = spec.hogels.as_deref() else {
        return Ok(default_hogels(pixels, slm.pitch_m));
    };
    let h = parse_grid("hogels", text)?;
    if !pixels.x.is_multiple_of(h.x) || !pixels.y.is_multiple_of(h.y) {
        return Err(InputError::new(
            "hogels",
            format!(
                "{}x{} does not divide the {}x{} SLM into whole hogels",
                h.x, h.y, pixels.x, pixels.y
            ),
        ));
    }
    Ok(h)
}

/// The scene depth range [near, far] from the SLM in metres (default 10–1000 mm).
fn depth_range_m(spec: &DesignSpec) -> Result<[f64; 2], InputError> {
    let range = spec
        .depth_range_mm
        .clone()
        .unwrap_or_else(|| vec![10.0, 1000.0]);
    let [d1, d2] = range[..] else {
        return Err(InputError::new(
            "depth_range_mm",
            format!("needs two values D1,D2, got {}", range.len()),
        ));
    };
    positive("depth_range_mm", d1, "mm (near)")?;
    positive("depth_range_mm", d2, "mm (far)")?;
    if d1 >= d2 {
        return Err(InputError::new(
            "depth_range_mm",
            format!("near {d1} mm must be less than far {d2} mm"),
        ));
    }
    Ok([d1 * MM, d2 * MM])
}

/// The eye relief of eq. 5 in metres, which only a plane wave without an eyepiece has.
fn eye_relief_m(
    spec: &DesignSpec,
    illumination: Illumination,
    eyepiece: Option<Eyepiece>,
) -> Result<Option<f64>, InputError> {
    let Some(v) = spec.eye_relief_mm else {
        return Ok(None);
    };
    if !matches!(illumination, Illumination::Plane) || eyepiece.is_some() {
        return Err(InputError::new(
            "eye_relief_mm",
            "applies only to plane illumination without an eyepiece \
             (a converging wave puts the eye at its focus)",
        ));
    }
    Ok(Some(positive("eye_relief_mm", v, "mm")? * MM))
}

/// The point whose resolution is reported: a depth, and a lateral offset (default 0).
fn point(spec: &DesignSpec) -> Result<Option<ScenePoint>, InputError> {
    match (spec.point_depth_mm, spec.point_x_mm) {
        (None, None) => Ok(None),
        (None, Some(_)) => Err(InputError::new(
            "point_x_mm",
            "needs point_depth_mm as well",
        )),
        (Some(z), x) => Ok(Some(ScenePoint {
            depth_m: positive("point_depth_mm", z, "mm")? * MM,
            x_m: finite("point_x_mm", x.unwrap_or(0.0))? * MM,
        })),
    }
}

/// The target elemental-image sampling in pixels per radian (default 30 px/deg, at most
/// [`MAX_PPD`]).
fn angular_sampling_per_rad(spec: &DesignSpec) -> Result<f64, InputError> {
    let ppd = positive(
        "angular_sampling_ppd",
        spec.angular_sampling_ppd.unwrap_or(30.0),
        "px/deg",
    )?;
    if ppd > MAX_PPD {
        return Err(InputError::new(
            "angular_sampling_ppd",
            format!(
                "{ppd} px/deg is beyond {MAX_PPD} (one pixel per arcsecond); the eye resolves about 60"
            ),
        ));
    }
    Ok(ppd * 180.0 / std::f64::consts::PI)
}

/// The hogel grid whose hogels are nearest 1 mm on the physical SLM (sec. 7.6: "w_h ≈ 1 mm ...
/// gives a 16 × 9 hogel partitioning"): square hogels when a common divisor of both pixel
/// counts lies within a factor √2 of 1 mm, otherwise the nearest divisor per axis.
pub fn default_hogels(pixels: Grid, pitch_m: f64) -> Grid {
    let target = 1e-3 / pitch_m;
    let off = |d: u32| (d as f64 / target).ln().abs();
    let nearest = |n: u32| -> u32 {
        divisors(n)
            .into_iter()
            .min_by(|a, b| off(*a).total_cmp(&off(*b)))
            .unwrap_or(1)
    };
    let common = nearest(gcd(pixels.x, pixels.y));
    if off(common) <= std::f64::consts::SQRT_2.ln() {
        return Grid {
            x: pixels.x / common,
            y: pixels.y / common,
        };
    }
    Grid {
        x: pixels.x / nearest(pixels.x),
        y: pixels.y / nearest(pixels.y),
    }
}

/// The divisors of n, in increasing order (O(√n)).
pub fn divisors(n: u32) -> Vec<u32> {
    let (mut small, mut large) = (Vec::new(), Vec::new());
    let mut d = 1u32;
    while (d as u64) * (d as u64) <= n as u64 {
        if n.is_multiple_of(d) {
            small.push(d);
            if d != n / d {
                large.push(n / d);
            }
        }
        d += 1;
    }
    small.extend(large.into_iter().rev());
    small
}

/// The most pixels along one axis of the whole (tiled) SLM: a metre of 1 um pixels.
pub const MAX_PIXELS_PER_AXIS: u32 = 1_000_000;

/// The most wavelengths a design has (a design file of 200,000 took 45 s and 450 MB to
/// evaluate, most of it comparing each with the others).
pub const MAX_WAVELENGTHS: usize = 64;

/// The finest target sampling accepted, px per degree.
pub const MAX_PPD: f64 = 3600.0;

/// Pixels of all tiles together, refusing sizes beyond [`MAX_PIXELS_PER_AXIS`].
fn total_pixels(panel: Grid, tiles: Grid) -> Result<Grid, InputError> {
    let axis = |p: u32, t: u32, name: &str| -> Result<u32, InputError> {
        p.checked_mul(t).filter(|&n| n <= MAX_PIXELS_PER_AXIS).ok_or_else(|| {
            InputError::new(
                if t == 1 { "resolution" } else { "tiles" },
                format!(
                    "{t} tile(s) of {p} px give more than {MAX_PIXELS_PER_AXIS} px along the {name}"
                ),
            )
        })
    };
    Ok(Grid {
        x: axis(panel.x, tiles.x, "width")?,
        y: axis(panel.y, tiles.y, "height")?,
    })
}

/// Greatest common divisor.
pub fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// Parse "WxH" (also "W×H" or "W,H") into a grid of positive counts.
pub fn parse_grid(field: &'static str, text: &str) -> Result<Grid, InputError> {
    let parts: Vec<&str> = text.split(['x', 'X', '×', ',']).map(str::trim).collect();
    let bad = || {
        InputError::new(
            field,
            format!("'{text}' is not of the form WxH with whole numbers"),
        )
    };
    let [a, b] = parts[..] else { return Err(bad()) };
    let x: u32 = a.parse().map_err(|_| bad())?;
    let y: u32 = b.parse().map_err(|_| bad())?;
    if x == 0 || y == 0 {
        return Err(InputError::new(
            field,
            format!("'{text}' has a zero count; both must be at least 1"),
        ));
    }
    Ok(Grid { x, y })
}

/// The largest magnitude of any number in a design, in its own unit (um, nm, mm, deg, px/deg):
/// beyond it the model's products and squares could overflow to infinity.
pub const MAX_INPUT_ABS: f64 = 1e9;

fn finite(field: &'static str, value: f64) -> Result<f64, InputError> {
    if !value.is_finite() {
        Err(InputError::new(
            field,
            format!("{value} is not a finite number"),
        ))
    } else if value.abs() > MAX_INPUT_ABS {
        Err(InputError::new(
            field,
            format!(
                "{value:e} is out of range: a design's numbers are at most {MAX_INPUT_ABS:e} in their unit"
            ),
        ))
    } else {
        Ok(value)
    }
}

/// The smallest positive number a design takes, in its own unit: below it the conversion to SI
/// (×1e-9 for nm) and the model's products and squares could underflow to zero (a 5e-324 nm
/// wavelength became 0 m and an infinite eye relief).
pub const MIN_POSITIVE_INPUT: f64 = 1.0 / MAX_INPUT_ABS;

fn positive(field: &'static str, value: f64, unit: &str) -> Result<f64, InputError> {
    finite(field, value)?;
    if value <= 0.0 {
        Err(InputError::new(
            field,
            format!("{value} {unit} must be greater than zero"),
        ))
    } else if value < MIN_POSITIVE_INPUT {
        Err(InputError::new(
            field,
            format!(
                "{value:e} {unit} is out of range: a design's positive numbers are at least {MIN_POSITIVE_INPUT:e} in their unit"
            ),
        ))
    } else {
        Ok(value)
    }
}

fn non_negative(field: &'static str, value: f64, unit: &str) -> Result<f64, InputError> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(InputError::new(
            field,
            format!("{value} {unit} must not be negative"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_parse_in_every_written_form() {
        for text in [
            "1920x1080",
            "1920X1080",
            "1920×1080",
            "1920,1080",
            " 1920 x 1080 ",
        ] {
            assert_eq!(
                parse_grid("resolution", text).unwrap(),
                Grid { x: 1920, y: 1080 },
                "{text}"
            );
        }
        for text in [
            "1920x",
            "x1080",
            "1920",
            "1920x1080x3",
            "-1x5",
            "1.5x2",
            "0x1080",
            "axb",
        ] {
            let err = parse_grid("resolution", text).unwrap_err();
            assert_eq!(err.field, "resolution", "{text}");
        }
    }

    /// Sec. 7.6 picks w_h ≈ 1 mm. Square hogels when a common divisor is near 1 mm; otherwise,
    /// as for a GAEA (4094 = 2·23·89 px, whose only common divisor with 2464 is 2), the divisor
    /// nearest 1 mm on each axis: 178 px (0.67 mm; the next, 2047 px, is 7.7 mm) and 308 px
    /// (1.15 mm, nearer than 224 px, 0.84 mm, in ratio).
    #[test]
    fn default_hogels_are_nearest_one_millimetre() {
        assert_eq!(
            default_hogels(Grid { x: 1920, y: 1080 }, 8e-6),
            Grid { x: 16, y: 9 }
        );
        assert_eq!(
            default_hogels(Grid { x: 4094, y: 2464 }, 3.74e-6),
            Grid { x: 23, y: 8 }
        );
        // A one-pixel-wide SLM still gets a grid that divides it.
        assert_eq!(
            default_hogels(Grid { x: 1, y: 1 }, 8e-6),
            Grid { x: 1, y: 1 }
        );
    }

    #[test]
    fn divisors_match_trial_division() {
        for n in [1u32, 2, 12, 97, 240, 1080, 4094, 2464, 65536, 999_983] {
            let slow: Vec<u32> = (1..=n).filter(|d| n.is_multiple_of(*d)).collect();
            assert_eq!(divisors(n), slow, "{n}");
        }
    }

    #[test]
    fn eyepiece_forms_the_virtual_slm_of_the_thin_lens_equation() {
        let design = Design::from_spec(&DesignSpec::prototype()).unwrap();
        let eff = design.effective().unwrap();
        // 1/v = 1/s − 1/f with s = 50, f = 75: v = 150 mm, magnification v/s = 3.
        assert!((eff.behind_eyepiece_m.unwrap() - 0.150).abs() < 1e-12);
        assert!((eff.magnification - 3.0).abs() < 1e-12);
        // Plane light focuses at the back focal point: d_F = v + f = 225 mm.
        assert!((eff.focal_length_m.unwrap() - 0.225).abs() < 1e-12);
        // A wave converging 100 mm from the SLM (50 mm past the lens) focuses at
        // 1/b = 1/75 + 1/50, b = 30 mm past the lens: d_F = 150 + 30 mm.
        let converging = DesignSpec {
            illumination: Some("spherical".into()),
            focal_length_mm: Some(100.0),
            ..DesignSpec::prototype()
        };
        let eff = Design::from_spec(&converging).unwrap().effective().unwrap();
        assert!((eff.focal_length_m.unwrap() - 0.180).abs() < 1e-12);
    }
}
