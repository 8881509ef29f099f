//! The one form of a hologram method: which kernel, in what precision, with which distance,
//! window and angle test, how it is encoded for the SLM, and (the layer kernel) how many depth
//! planes. Every command and study names a method by its label, in one grammar:
//!
//! `KERNEL[/SETTING]...`, the kernel one of `reference`, `light-field`, `center-camera`,
//! `single-hogel`, `layer`, `stereogram`, `olas`, each setting one of `f32`, `f64`, `f32-naive`,
//! `fresnel`, `no-window`, `no-angle-test`, an encoding (`complex`, `phase-only`,
//! `quantized:BITS`, `double-phase`), a sample's amplitude (`amplitude:radiance`, the default,
//! or `amplitude:colour`, Algorithm 1 as printed: [`Amplitude`]), a number of depth planes (the
//! layer kernel only), `compensated` (the stereogram only) or a phase model (`phase:sample`,
//! `phase:surface`, `phase:smooth`, `phase:zero`: [`PhaseSetting`]). Settings not named
//! are the paper method's ([`Method::paper`]); the reference kernel is exact f64 unless told.
//! [`Method`]'s `Display` writes the label back with only the settings that differ from those
//! defaults (and always the precision, or the layer count), so `label.parse()` round-trips.
//!
//! The stereograms ([`crate::cgh::stereogram`]): `stereogram` is the classic holographic
//! stereogram, each hogel the inverse FFT of its elemental image (its samples on the nearest
//! bin of the hogel's frequency grid, the band centred on the hogel's chief ray);
//! `stereogram/compensated` gives each sample the phase k·r its surface point has at the hogel
//! centre and the frequency of its exact direction, so that points away from the hogel plane
//! focus. Both are FFTs in f64 with a square band limit: they take an encoding and an
//! amplitude, and refuse a precision, a distance, a window or an angle test (they have none).
//! Their label carries no precision (`stereogram`, `stereogram/compensated`).
//!
//! `olas` is the overlap-add stereogram ([`crate::cgh::olas`]): views rendered at every hop of
//! `hop:N` SLM pixels (default [`default_hop`]: a quarter of the hogel), each the stereogram of
//! a window of one hogel, Hann-weighted and overlap-added. It takes what the stereogram takes
//! except the compensation, a hop (`olas/hop:8`), and `depth-scaled` (each sample's amplitude
//! times w_h/√(λr): under `phase:surface` one point's overlapping windows add coherently and
//! its brightness grows as λr/w_h²).

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use super::encode::Encoding;
use super::stereogram::Compensation;
use super::{Distance, KernelOptions, PhaseModel, Precision};
use crate::lightfield::CameraLayout;
use crate::lightfield::radiometry::Amplitude;

/// The kernels a method can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kernel {
    /// Every SLM pixel its own view (a hogel of one pixel): exact, slow.
    Reference,
    /// Algorithm 1 with offset cameras (the paper).
    LightField,
    /// Zhang et al. 2015: the camera on the SLM, no window.
    CenterCamera,
    /// Maimone et al. 2017: one hogel for the whole SLM.
    SingleHogel,
    /// Depth planes propagated by the angular spectrum method.
    Layer,
    /// The holographic stereogram: each hogel the inverse FFT of its elemental image.
    Stereogram,
    /// The overlap-add stereogram: views at every hop, windows of a hogel overlap-added.
    Olas,
}

impl Kernel {
    /// Every kernel, in the order the help lists them.
    pub const ALL: [Kernel; 7] = [
        Kernel::Reference,
        Kernel::LightField,
        Kernel::CenterCamera,
        Kernel::SingleHogel,
        Kernel::Layer,
        Kernel::Stereogram,
        Kernel::Olas,
    ];

    /// The name in a label.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Reference => "reference",
            Kernel::LightField => "light-field",
            Kernel::CenterCamera => "center-camera",
            Kernel::SingleHogel => "single-hogel",
            Kernel::Layer => "layer",
            Kernel::Stereogram => "stereogram",
            Kernel::Olas => "olas",
        }
    }

    /// Whether the kernel computes a rectangle of hogels on its own (else the whole SLM, which
    /// is cropped).
    pub fn tiles(self) -> bool {
        matches!(
            self,
            Kernel::Reference
                | Kernel::LightField
                | Kernel::CenterCamera
                | Kernel::Stereogram
                | Kernel::Olas
        )
    }

    /// The cameras its light field is rendered with.
    pub fn layout(self) -> CameraLayout {
        match self {
            Kernel::Reference => CameraLayout::PixelHogels,
            Kernel::LightField => CameraLayout::Offset,
            Kernel::CenterCamera => CameraLayout::CenterCamera,
            Kernel::SingleHogel | Kernel::Layer => CameraLayout::SingleHogel,
            Kernel::Stereogram | Kernel::Olas => CameraLayout::Stereogram,
        }
    }

    /// Whether it is one of the FFT stereograms (no per-pair settings).
    pub fn is_stereogram(self) -> bool {
        matches!(self, Kernel::Stereogram | Kernel::Olas)
    }

    /// Whether it slides a window over its elemental images (the others use each view whole).
    fn has_window(self) -> bool {
        matches!(self, Kernel::LightField | Kernel::SingleHogel)
    }
}

impl fmt::Display for Kernel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A hologram method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Method {
    /// The kernel.
    pub kernel: Kernel,
    /// f32 runs the fast vectorised kernel (with the exact distance), f64 the slow one.
    #[serde(serialize_with = "serialize_display")]
    pub precision: Precision,
    /// Exact or Fresnel distance.
    #[serde(serialize_with = "serialize_display")]
    pub distance: Distance,
    /// The sliding window (light-field, single-hogel).
    pub window: bool,
    /// The diffraction-angle test.
    pub angle_test: bool,
    /// How the hologram is encoded for the SLM.
    #[serde(serialize_with = "serialize_display")]
    pub encoding: Encoding,
    /// Depth planes of the layer kernel (1 to [`MAX_LAYERS`]).
    pub layers: usize,
    /// What a sample's amplitude is ([`Amplitude`]).
    #[serde(serialize_with = "serialize_display")]
    pub amplitude: Amplitude,
    /// The stereogram's depth compensation ([`Compensation`]; the stereogram only).
    pub compensation: Compensation,
    /// OLAS's hop ([`Hop`]: SLM pixels or a fraction of the hogel; `None`: [`default_hop`]
    /// of the hogel).
    #[serde(serialize_with = "serialize_hop")]
    pub hop: Option<Hop>,
    /// OLAS's depth scaling (`olas/depth-scaled`): each sample's amplitude times w_h/√(λr),
    /// undoing the coherent overlap of a surface point's windows, which grows as λr/w_h²
    /// under `phase:surface`.
    pub depth_scaled: bool,
    /// What phase a sample carries ([`PhaseSetting`]; `None`: the run's `--phases`).
    #[serde(serialize_with = "serialize_phase")]
    pub phase: Option<PhaseSetting>,
}

/// OLAS's hop as a label gives it: `hop:N`, N SLM pixels, or `hop:w/N`, the hogel's width
/// over N (half the hogel: `hop:w/2`), which a sweep over hogel sizes keeps in proportion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hop {
    /// SLM pixels.
    Px(u32),
    /// The hogel's width over this.
    PerHogel(u32),
}

impl Hop {
    /// The hop in SLM pixels on a hogel `hogel_px` wide (`None`: a fraction that does not
    /// divide it).
    pub fn px(self, hogel_px: u32) -> Option<u32> {
        match self {
            Hop::Px(h) => Some(h),
            Hop::PerHogel(n) => hogel_px.is_multiple_of(n).then(|| hogel_px / n),
        }
    }
}

impl fmt::Display for Hop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Hop::Px(h) => write!(f, "hop:{h}"),
            Hop::PerHogel(n) => write!(f, "hop:w/{n}"),
        }
    }
}

/// A hop in JSON: its pixels as a number, a fraction of the hogel as `"w/N"`.
fn serialize_hop<S: serde::Serializer>(hop: &Option<Hop>, s: S) -> Result<S::Ok, S::Error> {
    match hop {
        Some(Hop::Px(h)) => s.serialize_some(h),
        Some(Hop::PerHogel(n)) => s.serialize_some(&format!("w/{n}")),
        None => s.serialize_none(),
    }
}

/// A method's phase model, `phase:NAME` in its label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseSetting {
    /// Independent per light-field sample (the paper's i.i.d. phases): [`PhaseModel::Random`].
    Sample,
    /// One per surface cell of one light-field sample angle, shared by every view that sees it:
    /// [`PhaseModel::Surface`].
    Surface,
    /// A seeded smooth phase over the surface: [`PhaseModel::Smooth`].
    Smooth,
    /// All zero: [`PhaseModel::Zero`].
    Zero,
}

impl PhaseSetting {
    /// The names in a label, `phase:NAME`.
    pub const NAMES: [(&'static str, PhaseSetting); 4] = [
        ("sample", PhaseSetting::Sample),
        ("surface", PhaseSetting::Surface),
        ("smooth", PhaseSetting::Smooth),
        ("zero", PhaseSetting::Zero),
    ];

    /// Its name.
    pub fn name(self) -> &'static str {
        name_of(&Self::NAMES, &self)
    }

    /// The phase model it names, with `seed`, on a light field of `sample_rad` per sample.
    pub fn model(self, seed: u64, sample_rad: f64) -> PhaseModel {
        match self {
            PhaseSetting::Sample => PhaseModel::Random { seed },
            PhaseSetting::Surface => PhaseModel::Surface {
                seed,
                cell_rad: sample_rad,
            },
            PhaseSetting::Smooth => PhaseModel::Smooth { seed },
            PhaseSetting::Zero => PhaseModel::Zero,
        }
    }
}

fn serialize_phase<S: serde::Serializer>(
    phase: &Option<PhaseSetting>,
    s: S,
) -> Result<S::Ok, S::Error> {
    match phase {
        Some(p) => s.serialize_some(p.name()),
        None => s.serialize_none(),
    }
}

/// OLAS's hop when the label names none, for a hogel of `wx`×`wy` pixels: the largest h
/// dividing both with h ≤ w/4 and w − h even (four windows per pixel and axis where the hogel
/// allows it); else the hogel itself when square (one window: the stereogram), else 1.
pub fn default_hop(wx: u32, wy: u32) -> u32 {
    let fits = |w: u32, h: u32| w.is_multiple_of(h) && (w - h).is_multiple_of(2);
    (1..=wx.min(wy) / 4)
        .rev()
        .find(|&h| fits(wx, h) && fits(wy, h))
        .unwrap_or(if wx == wy { wx } else { 1 })
}

/// The most depth planes the layer kernel takes: each is a full-SLM propagation, so the cap
/// bounds its work before it starts.
pub const MAX_LAYERS: usize = 1024;

fn serialize_display<T: fmt::Display, S: serde::Serializer>(
    value: &T,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_str(value)
}

impl Method {
    /// The paper's method as the tool runs it by default: light-field, fast f32, exact
    /// distance, window and angle test, complex encoding.
    pub fn paper() -> Method {
        Method {
            kernel: Kernel::LightField,
            precision: Precision::F32,
            distance: Distance::Exact,
            window: true,
            angle_test: true,
            encoding: Encoding::Complex,
            layers: 16,
            amplitude: Amplitude::Radiance,
            compensation: Compensation::Plain,
            hop: None,
            depth_scaled: false,
            phase: None,
        }
    }

    /// The phase model this method runs with: its own setting with the run's seed, or the
    /// run's model when it names none. `sample_rad` is the light field's sample angle
    /// (`1 / design.angular_sampling_per_rad`), the surface cell's size.
    pub fn phase_model(&self, run: PhaseModel, sample_rad: f64) -> PhaseModel {
        match self.phase {
            Some(p) => p.model(run.seed(), sample_rad),
            None => run,
        }
    }

    /// The defaults of `kernel`: the paper method's settings, and exact f64 for the reference.
    pub fn of(kernel: Kernel) -> Method {
        Method {
            kernel,
            // The stereogram's FFT runs in f64.
            precision: match kernel {
                Kernel::Reference | Kernel::Stereogram | Kernel::Olas => Precision::F64,
                _ => Precision::F32,
            },
            ..Method::paper()
        }
    }

    /// The label (the `Display` form).
    pub fn label(&self) -> String {
        self.to_string()
    }

    /// The kernel's options for this method.
    pub fn options(&self) -> KernelOptions {
        KernelOptions {
            window: self.window && self.kernel.has_window(),
            angle_test: self.angle_test,
            distance: self.distance,
            precision: self.precision,
        }
    }

    /// Whether the fast vectorised kernel computes it (f32 with the exact distance; checked
    /// against the slow one in the tests), else the slow, obviously-right one.
    pub fn runs_fast(&self) -> bool {
        self.precision == Precision::F32 && self.distance == Distance::Exact
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.kernel)?;
        match self.kernel {
            Kernel::Layer => write!(f, "/{}", self.layers)?,
            Kernel::Stereogram => {
                if self.compensation == Compensation::Depth {
                    f.write_str("/compensated")?;
                }
            }
            Kernel::Olas => {
                if let Some(h) = self.hop {
                    write!(f, "/{h}")?;
                }
                if self.depth_scaled {
                    f.write_str("/depth-scaled")?;
                }
            }
            _ => write!(f, "/{}", self.precision)?,
        }
        if !self.kernel.is_stereogram() {
            if self.distance == Distance::Fresnel {
                f.write_str("/fresnel")?;
            }
            if !self.window {
                f.write_str("/no-window")?;
            }
            if !self.angle_test {
                f.write_str("/no-angle-test")?;
            }
        }
        if self.encoding != Encoding::Complex {
            write!(f, "/{}", self.encoding)?;
        }
        if self.amplitude != Amplitude::Radiance {
            write!(f, "/amplitude:{}", self.amplitude.name())?;
        }
        if let Some(p) = self.phase {
            write!(f, "/phase:{}", p.name())?;
        }
        Ok(())
    }
}

/// Why a label is not a method.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("method: {0}")]
pub struct MethodError(pub String);

impl FromStr for Method {
    type Err = MethodError;

    fn from_str(label: &str) -> Result<Method, MethodError> {
        let mut parts = label.split('/');
        let name = parts.next().unwrap_or_default();
        let kernel = Kernel::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                MethodError(format!(
                    "'{name}' is not {}",
                    or_list(&Kernel::ALL.map(Kernel::name))
                ))
            })?;
        let mut m = Method::of(kernel);
        while let Some(part) = parts.next() {
            if kernel.is_stereogram() && per_pair_setting(part) {
                return Err(MethodError(format!(
                    "'{part}' in '{label}': the {kernel} is an FFT in f64 with its hogel's band as the angle limit; it takes no precision, distance, window or angle-test setting"
                )));
            }
            if let Some(n) = part.strip_prefix("hop:") {
                if kernel != Kernel::Olas {
                    return Err(MethodError(format!(
                        "'{part}' in '{label}': a hop belongs to the olas kernel"
                    )));
                }
                // `hop:w/N`: the label's `/` splits it in two.
                let (text, fraction) = match n {
                    "w" => (format!("{part}/{}", parts.next().unwrap_or_default()), true),
                    _ => (part.to_string(), false),
                };
                let whole = |n: &str| n.parse::<u32>().ok().filter(|&h| h >= 1);
                m.hop = Some(if fraction {
                    Hop::PerHogel(whole(&text["hop:w/".len()..]).ok_or_else(|| {
                        MethodError(format!(
                            "'{text}': a hop as a fraction of the hogel is hop:w/N, N a whole number, at least 1"
                        ))
                    })?)
                } else {
                    Hop::Px(whole(n).ok_or_else(|| {
                        MethodError(format!(
                            "'{part}': the hop is a whole number of SLM pixels (or hop:w/N, the hogel over N), at least 1"
                        ))
                    })?)
                });
                continue;
            }
            match part {
                "compensated" if kernel == Kernel::Stereogram => {
                    m.compensation = Compensation::Depth
                }
                "depth-scaled" if kernel == Kernel::Olas => m.depth_scaled = true,
                "depth-scaled" => {
                    return Err(MethodError(format!(
                        "'{part}' in '{label}': depth scaling belongs to the olas kernel"
                    )));
                }
                "compensated" => {
                    return Err(MethodError(format!(
                        "'{part}' in '{label}': depth compensation belongs to the stereogram kernel"
                    )));
                }
                "fresnel" => m.distance = Distance::Fresnel,
                "no-window" => m.window = false,
                "no-angle-test" => m.angle_test = false,
                other => {
                    if let Ok(p) = other.parse::<Precision>() {
                        m.precision = p;
                    } else if let Ok(e) = other.parse::<Encoding>() {
                        m.encoding = e;
                    } else if let Some(name) = other.strip_prefix("amplitude:") {
                        m.amplitude = value_of(&Amplitude::NAMES, name).ok_or_else(|| {
                            MethodError(format!("'{other}': the amplitude is radiance or colour"))
                        })?;
                    } else if let Some(name) = other.strip_prefix("phase:") {
                        m.phase = Some(value_of(&PhaseSetting::NAMES, name).ok_or_else(|| {
                            MethodError(format!(
                                "'{other}': the phase is sample, surface, smooth or zero"
                            ))
                        })?);
                    } else if other.starts_with("quantized:") {
                        return Err(MethodError(format!(
                            "'{other}': quantized takes 1 to 8 bits"
                        )));
                    } else if let Some(n) = other
                        .parse::<u128>()
                        .ok()
                        .filter(|_| other.bytes().all(|b| b.is_ascii_digit()))
                    {
                        if n > MAX_LAYERS as u128 && kernel == Kernel::Layer {
                            return Err(MethodError(format!(
                                "'{other}': layers must be from 1 to {MAX_LAYERS} (each is a propagation over the whole SLM)"
                            )));
                        }
                        let n = n as usize;
                        if n == 0 || kernel != Kernel::Layer {
                            return Err(MethodError(format!(
                                "'{other}': a number of layers (≥ 1) belongs to the layer kernel"
                            )));
                        }
                        m.layers = n;
                    } else {
                        return Err(MethodError(format!(
                            "'{other}' in '{label}' is not a method setting"
                        )));
                    }
                }
            }
        }
        Ok(m)
    }
}

/// Whether a label part is a per-pair kernel's setting (precision, distance, window, angle
/// test).
fn per_pair_setting(part: &str) -> bool {
    matches!(part, "fresnel" | "no-window" | "no-angle-test") || part.parse::<Precision>().is_ok()
}

/// `a, b or c`.
fn or_list(names: &[&str]) -> String {
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => names.join(""),
    }
}

/// The names of a setting's values, in the order the messages list them.
const PRECISIONS: [(&str, Precision); 3] = [
    ("f64", Precision::F64),
    ("f32", Precision::F32),
    ("f32-naive", Precision::F32Naive),
];
const DISTANCES: [(&str, Distance); 2] =
    [("exact", Distance::Exact), ("fresnel", Distance::Fresnel)];
const ENCODINGS: [(&str, Encoding); 3] = [
    ("complex", Encoding::Complex),
    ("phase-only", Encoding::PhaseOnly),
    ("double-phase", Encoding::DoublePhase),
];

fn name_of<T: PartialEq>(table: &[(&'static str, T)], value: &T) -> &'static str {
    table
        .iter()
        .find(|(_, v)| v == value)
        .map_or("?", |(n, _)| n)
}

fn value_of<T: Copy>(table: &[(&str, T)], name: &str) -> Option<T> {
    table.iter().find(|(n, _)| *n == name).map(|&(_, v)| v)
}

impl fmt::Display for Precision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(name_of(&PRECISIONS, self))
    }
}

impl FromStr for Precision {
    type Err = MethodError;

    fn from_str(text: &str) -> Result<Precision, MethodError> {
        value_of(&PRECISIONS, text)
            .ok_or_else(|| MethodError(format!("precision '{text}' is not f64, f32 or f32-naive")))
    }
}

impl fmt::Display for Distance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(name_of(&DISTANCES, self))
    }
}

impl fmt::Display for Encoding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Encoding::Quantized { bits } => write!(f, "quantized:{bits}"),
            other => f.write_str(name_of(&ENCODINGS, other)),
        }
    }
}

impl FromStr for Encoding {
    type Err = MethodError;

    fn from_str(text: &str) -> Result<Encoding, MethodError> {
        let quantized = match text.strip_prefix("quantized:").map(str::parse::<u8>) {
            Some(Ok(bits)) if (1..=8).contains(&bits) => Some(Encoding::Quantized { bits }),
            _ => None,
        };
        quantized.or_else(|| value_of(&ENCODINGS, text)).ok_or_else(|| {
            MethodError(format!(
                "encoding '{text}' is not complex, phase-only, quantized:BITS (1 to 8) or double-phase"
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every label the grammar can write parses back to the same method, and the method's
    /// `Display` is the label it was parsed from when that label is written in canonical order.
    #[test]
    fn labels_round_trip() {
        let encodings = [
            Encoding::Complex,
            Encoding::PhaseOnly,
            Encoding::Quantized { bits: 1 },
            Encoding::Quantized { bits: 8 },
            Encoding::DoublePhase,
        ];
        let mut n = 0;
        for kernel in Kernel::ALL.into_iter().filter(|k| !k.is_stereogram()) {
            for precision in [Precision::F64, Precision::F32, Precision::F32Naive] {
                for distance in [Distance::Exact, Distance::Fresnel] {
                    for (window, angle_test) in
                        [(true, true), (false, true), (true, false), (false, false)]
                    {
                        for (encoding, amplitude) in encodings
                            .into_iter()
                            .flat_map(|e| [(e, Amplitude::Radiance), (e, Amplitude::Colour)])
                        {
                            let m = Method {
                                kernel,
                                // The layer kernel has no precision in its label.
                                precision: if kernel == Kernel::Layer {
                                    Method::of(kernel).precision
                                } else {
                                    precision
                                },
                                distance,
                                window,
                                angle_test,
                                encoding,
                                layers: if kernel == Kernel::Layer { 7 } else { 16 },
                                amplitude,
                                compensation: Compensation::Plain,
                                hop: None,
                                depth_scaled: false,
                                phase: None,
                            };
                            let label = m.to_string();
                            assert_eq!(label.parse::<Method>(), Ok(m), "{label}");
                            n += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(n, 5 * 3 * 2 * 4 * 5 * 2);
        // The stereogram: a compensation, an encoding and an amplitude.
        for compensation in [Compensation::Plain, Compensation::Depth] {
            for encoding in encodings {
                for amplitude in [Amplitude::Radiance, Amplitude::Colour] {
                    let m = Method {
                        compensation,
                        encoding,
                        amplitude,
                        ..Method::of(Kernel::Stereogram)
                    };
                    let label = m.to_string();
                    assert_eq!(label.parse::<Method>(), Ok(m), "{label}");
                }
            }
        }
        for label in [
            "light-field/f32",
            "reference/f64",
            "layer/16",
            "center-camera/f64/no-angle-test",
            "light-field/f32/fresnel/no-window/quantized:4",
            "light-field/f32/amplitude:colour",
            "stereogram",
            "stereogram/compensated",
            "stereogram/compensated/phase-only/amplitude:colour",
            "olas",
            "olas/hop:8",
            "olas/hop:60/quantized:8",
            "olas/hop:w/2",
            "olas/hop:w/4/depth-scaled/phase:surface",
            "light-field/f32/phase:sample",
            "light-field/f32/amplitude:colour/phase:surface",
            "olas/hop:8/phase:surface",
            "olas/hop:8/depth-scaled/phase:surface",
            "stereogram/phase:zero",
            "reference/f64/phase:smooth",
        ] {
            assert_eq!(label.parse::<Method>().unwrap().to_string(), label);
        }
    }

    #[test]
    fn defaults_are_the_papers_and_the_reference_is_exact() {
        assert_eq!("light-field".parse::<Method>(), Ok(Method::paper()));
        let r: Method = "reference".parse().unwrap();
        assert_eq!(r.precision, Precision::F64);
        assert_eq!(r.to_string(), "reference/f64");
        assert!(!r.options().window, "the reference uses each view whole");
        let c: Method = "center-camera".parse().unwrap();
        assert!(!c.options().window);
        assert!(c.window, "the setting is kept; the kernel has none");
    }

    #[test]
    fn bad_labels_name_the_part_and_the_reason() {
        let err = |label: &str| label.parse::<Method>().unwrap_err().to_string();
        assert_eq!(
            err("magic"),
            "method: 'magic' is not reference, light-field, center-camera, single-hogel, layer, stereogram or olas"
        );
        assert!(
            err("stereogram/f32").contains("'f32' in 'stereogram/f32': the stereogram is an FFT")
        );
        assert!(err("stereogram/no-window").contains("takes no precision, distance, window"));
        assert!(err("stereogram/fresnel").contains("takes no precision"));
        assert_eq!(
            err("light-field/compensated"),
            "method: 'compensated' in 'light-field/compensated': depth compensation belongs to the stereogram kernel"
        );
        assert!(err("stereogram/4").contains("belongs to the layer kernel"));
        assert!(err("olas/f32").contains("'f32' in 'olas/f32': the olas is an FFT"));
        assert!(err("stereogram/hop:8").contains("a hop belongs to the olas kernel"));
        assert!(err("olas/hop:0").contains("the hop is a whole number of SLM pixels"));
        assert!(err("olas/hop:x").contains("the hop is a whole number of SLM pixels"));
        assert_eq!(
            "olas/hop:12".parse::<Method>().unwrap().hop,
            Some(Hop::Px(12))
        );
        assert_eq!(
            "olas/hop:w/2/phase:surface".parse::<Method>().unwrap().hop,
            Some(Hop::PerHogel(2))
        );
        assert!(err("olas/hop:w/0").contains("hop:w/N"));
        assert!(err("olas/hop:w").contains("hop:w/N"));
        assert!(err("olas/hop:w/x").contains("'hop:w/x'"));
        assert_eq!(Hop::PerHogel(4).px(240), Some(60));
        assert_eq!(Hop::PerHogel(7).px(240), None);
        assert_eq!(default_hop(240, 240), 60);
        assert_eq!(default_hop(8, 8), 2);
        assert_eq!(default_hop(3, 3), 3);
        assert_eq!(default_hop(12, 12), 2, "3 divides 12 but leaves 9 odd");
        assert_eq!(default_hop(16, 12), 2);
        let s: Method = "stereogram/compensated".parse().unwrap();
        assert_eq!(s.compensation, Compensation::Depth);
        assert!(!s.options().window && !s.runs_fast());
        assert_eq!(
            err("light-field/quantized:9"),
            "method: 'quantized:9': quantized takes 1 to 8 bits"
        );
        assert!(err("light-field/4").contains("belongs to the layer kernel"));
        assert!(err("layer/0").contains("belongs to the layer kernel"));
        assert!(err("layer/1000000000").contains("layers must be from 1 to 1024"));
        assert!(err("layer/99999999999999999999999").contains("layers must be from 1 to 1024"));
        assert_eq!("layer/1024".parse::<Method>().unwrap().layers, MAX_LAYERS);
        assert_eq!(
            err("light-field/amplitude:flat"),
            "method: 'amplitude:flat': the amplitude is radiance or colour"
        );
        assert_eq!(
            err("olas/phase:random"),
            "method: 'phase:random': the phase is sample, surface, smooth or zero"
        );
        assert_eq!(
            err("light-field/f16"),
            "method: 'f16' in 'light-field/f16' is not a method setting"
        );
    }
}
