//! The validated configuration a real-time renderer loads: the display (SLM, illumination,
//! eyepiece, wavelengths), the hogel layout (each hogel's camera and eq. 14 projection, the
//! elemental resolution and sliding window), the kernel settings and encoding, and the
//! validation record that qualified them. `schema/renderer.schema.json` describes it; the
//! `schema_version` changes when a field changes meaning or goes away.
//!
//! The design spec it was made from travels with it, so that `holodesign validate --config`
//! rebuilds the same design and checks the record again.
//!
//! **Reproducible.** Everything a run measures in seconds (the frame time, pairs per second
//! and the report's timings) sits in one `timing` object; the rest of the file is the same,
//! byte for byte, for every export of the same design, scene and settings, and carries its
//! own SHA-256 (`content_sha256`, over the compact JSON of the file without `timing` and
//! the hash, keys sorted). Every object is closed: an unknown key is refused.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::cgh::{Method, PhaseModel};
use crate::display::metrics::{LayoutReport, layout_report};
use crate::display::{Design, DesignSpec};
use crate::validate::{Plan, Report, Request, Site};

/// The most hogels a configuration lists (each with its camera and matrix: 960×540 of them took 1.1 GB to check).
pub const MAX_HOGELS: u64 = 1 << 16;

/// The schema version this tool writes and reads.
pub const SCHEMA_VERSION: u32 = 2;

/// The renderer configuration.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RendererConfig {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The tool that wrote it.
    pub tool: String,
    /// The design spec, as `model --design` reads it.
    pub design: DesignSpec,
    /// The effective SLM the renderer drives (the virtual SLM behind an eyepiece).
    pub slm: Slm,
    /// Plane or converging illumination.
    pub illumination: IlluminationConfig,
    /// Wavelengths, nm.
    pub wavelengths_nm: Vec<f64>,
    /// The hogel layout: grid, cameras, projections, elemental images and windows.
    pub layout: LayoutReport,
    /// The kernel and its settings.
    pub kernel: KernelConfig,
    /// The validation that qualified this configuration.
    pub validation: ValidationRecord,
    /// What the run measured in seconds: outside [`RendererConfig::content_sha256`].
    pub timing: Timing,
    /// SHA-256 (hex) of everything else ([`RendererConfig::content_hash`]).
    pub content_sha256: String,
}

/// The measured timings of the validation that qualified a configuration: what differs
/// between two runs of the same export.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// Seconds per RGB frame of the whole SLM: measured on whole frames for the FFT methods,
    /// else extrapolated from the validation's crop (the record's `frame_measured` says which).
    pub frame_s: f64,
    /// Hologram pairs per second measured.
    pub pairs_per_s: f64,
    /// The validation report's timings, by their path in `validation.report`
    /// (`methods[0].tiles[0].times`).
    pub report: BTreeMap<String, serde_json::Value>,
}

/// A key of a validation report that holds a timing.
fn is_timing(key: &str) -> bool {
    key.ends_with("_s") || key.contains("per_s") || ["seconds", "times"].contains(&key)
}

/// Take every timing out of `value` (at `path`) into `out`, by path.
fn take_timings(
    value: &mut serde_json::Value,
    path: &str,
    out: &mut BTreeMap<String, serde_json::Value>,
) {
    use serde_json::Value;
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match value {
        Value::Object(map) => {
            let keys: Vec<String> = map.keys().filter(|k| is_timing(k)).cloned().collect();
            for k in keys {
                if let Some(v) = map.remove(&k) {
                    out.insert(join(&k), v);
                }
            }
            for (k, v) in map.iter_mut() {
                take_timings(v, &join(k), out);
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter_mut().enumerate() {
                take_timings(v, &format!("{path}[{i}]"), out);
            }
        }
        _ => {}
    }
}

/// The SLM as the kernel sees it.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Slm {
    /// Pixel pitch, um (of the virtual SLM behind an eyepiece).
    pub pitch_um: f64,
    /// Pixels.
    pub resolution: [u32; 2],
    /// The physical panel's pitch, um, and its eyepiece (focal length, distance), mm.
    pub panel_pitch_um: f64,
    /// Eyepiece (focal length, distance from the SLM), mm, if any.
    pub eyepiece_mm: Option<[f64; 2]>,
}

/// The wave lighting the SLM the kernel sees (`slm`): behind an eyepiece, the virtual SLM's
/// (the panel's own illumination is in `design`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IlluminationConfig {
    /// `plane` or `spherical` (converging).
    pub kind: String,
    /// d_F of the converging wave, mm (spherical).
    pub focal_length_mm: Option<f64>,
}

/// The kernel settings the validation used.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelConfig {
    /// The method's label (`light-field/f32` …), which `validate --methods` reads.
    pub method: String,
    /// `light-field`, `center-camera`, `single-hogel`, `layer`, `stereogram` or `olas`.
    pub kernel: String,
    /// `f32` or `f64`.
    pub precision: String,
    /// `exact` or `fresnel`.
    pub distance: String,
    /// The sliding window.
    pub window: bool,
    /// The diffraction-angle test.
    pub angle_test: bool,
    /// `complex`, `phase-only`, `quantized:BITS` or `double-phase`.
    pub encoding: String,
    /// The run's initial phases: `random` (seeded), `smooth` (seeded, surface-anchored) or
    /// `zero`; a `phase:NAME` setting in `method` takes precedence.
    pub phases: String,
    /// Their seed.
    pub seed: u64,
}

fn default_acuity() -> f64 {
    Plan::default().acuity_arcmin
}

fn default_pupil_samples() -> u32 {
    Plan::default().pupil_samples
}

fn default_sites() -> Vec<String> {
    vec![Site::Centre.name().to_string()]
}

fn default_true() -> bool {
    true
}

/// What the validation found for the exported method.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationRecord {
    /// The scene (a built-in name or an OBJ path) and whether it was fitted.
    pub scene: String,
    /// `--fit` was given.
    pub fit: bool,
    /// The tolerance, dB.
    pub tolerance_psnr_db: f64,
    /// The worst PSNR over tiles, wavelengths and depths, dB.
    #[serde(with = "crate::metrics::db_serde")]
    pub worst_psnr_db: f64,
    /// The lowest SSIM.
    pub worst_ssim: f64,
    /// Focus depths used, mm (the first tile's).
    pub focus_mm: Vec<f64>,
    /// Whether the focus depths were given (re-checked at `focus_mm`) or chosen per site from
    /// the scene (re-chosen; absent in older files: given).
    #[serde(default = "default_true")]
    pub focus_given: bool,
    /// The sites asked for, by name (absent in older files: the centre alone).
    #[serde(default = "default_sites")]
    pub sites: Vec<String>,
    /// The hogel-corner period the crops were aligned to, SLM pixels (`None`: the method's own
    /// grid).
    #[serde(default)]
    pub align_px: Option<[u32; 2]>,
    /// Tiles of this many hogels per side.
    pub tile_hogels: u32,
    /// Pupil diameter, mm.
    pub pupil_mm: f64,
    /// The compared crop's side, pixels (`None`: the pupil's footprint).
    pub reference_px: Option<u32>,
    /// The acuity filter's FWHM, arcmin (absent in older files: 1).
    #[serde(default = "default_acuity")]
    pub acuity_arcmin: f64,
    /// The reference's pupil cells across (absent in older files: the default).
    #[serde(default = "default_pupil_samples")]
    pub pupil_samples: u32,
    /// The whole validation record, as `validate --json` prints it, its timings moved to
    /// [`Timing::report`].
    pub report: serde_json::Value,
}

/// Why a configuration cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The method did not pass.
    #[error(
        "design: '{method}' reached {worst_psnr_db:.2} dB against the {tolerance_db} dB tolerance; export refuses a design that did not pass validation"
    )]
    NotValidated {
        /// The method.
        method: String,
        /// Its worst PSNR.
        worst_psnr_db: f64,
        /// The tolerance.
        tolerance_db: f64,
    },
    /// The report does not hold the method.
    #[error("method: the validation record has no '{0}'")]
    Missing(String),
    /// A field that differs from what the recorded design, kernel or validation give.
    #[error(
        "{field}: the file has {found}, but {source_of_truth} gives {expected}; the configuration was edited (export it again)"
    )]
    Differs {
        /// The field's path in the file (`layout.hogels[3].camera_mm[2]`).
        field: String,
        /// What the file holds.
        found: String,
        /// What it should hold.
        expected: String,
        /// What gave the expected value.
        source_of_truth: &'static str,
    },
    /// A configuration that cannot be validated again.
    #[error("{field}: {reason}")]
    Field {
        /// The field, as the file names it.
        field: &'static str,
        /// Why.
        reason: String,
    },
}

impl RendererConfig {
    /// The validation this configuration records, to run again: its design spec, scene, method,
    /// tiles, eye and tolerance.
    pub fn request(&self) -> Result<Request, ExportError> {
        let bad = |field: &'static str, reason: String| ExportError::Field { field, reason };
        if self.schema_version != SCHEMA_VERSION {
            return Err(bad(
                "schema_version",
                format!(
                    "{} is not {SCHEMA_VERSION}, the version this tool reads",
                    self.schema_version
                ),
            ));
        }
        let v = &self.validation;
        let k = &self.kernel;
        let method: Method = k
            .method
            .parse()
            .map_err(|e: crate::cgh::method::MethodError| bad("kernel.method", e.0))?;
        let phases = match k.phases.as_str() {
            "random" => PhaseModel::Random { seed: k.seed },
            "smooth" => PhaseModel::Smooth { seed: k.seed },
            "zero" => PhaseModel::Zero,
            other => {
                return Err(bad(
                    "kernel.phases",
                    format!("'{other}' is not random, smooth or zero"),
                ));
            }
        };
        if !v.tolerance_psnr_db.is_finite() {
            return Err(bad(
                "validation.tolerance_psnr_db",
                format!("{} is not a number of dB", v.tolerance_psnr_db),
            ));
        }
        if !(v.pupil_mm.is_finite() && v.pupil_mm > 0.0) {
            return Err(bad(
                "validation.pupil_mm",
                format!("{} must be a positive diameter", v.pupil_mm),
            ));
        }
        if let Some(d) = v.focus_mm.iter().find(|z| !(z.is_finite() && **z > 0.0)) {
            return Err(bad(
                "validation.focus_mm",
                format!("{d} must be a depth behind the SLM (> 0)"),
            ));
        }
        let sites = v
            .sites
            .iter()
            .enumerate()
            .map(|(i, name)| {
                name.parse::<Site>()
                    .map_err(|why| bad("validation.sites", format!("item {i}: {why}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if let Some([x, y]) = v.align_px
            && (x == 0 || y == 0)
        {
            return Err(bad(
                "validation.align_px",
                "a corner period is at least one pixel".to_string(),
            ));
        }
        Ok(Request {
            spec: self.design.clone(),
            scene: v.scene.clone(),
            fit: v.fit,
            plan: Plan {
                methods: vec![method],
                sites,
                align_px: v.align_px.map(|[x, y]| (x, y)),
                tolerance_psnr_db: v.tolerance_psnr_db,
                tile_hogels: v.tile_hogels,
                pupil_diameter_m: v.pupil_mm * 1e-3,
                focus_depths_m: (v.focus_given && !v.focus_mm.is_empty())
                    .then(|| v.focus_mm.iter().map(|z| z * 1e-3).collect()),
                seed: k.seed,
                phases: Some(phases),
                reference_px: v.reference_px,
                acuity_arcmin: v.acuity_arcmin,
                pupil_samples: v.pupil_samples,
                ..Plan::default()
            },
        })
    }
}

/// The fields a renderer consumes, as the design, the method and the plan give them.
struct Derived {
    slm: Slm,
    illumination: IlluminationConfig,
    wavelengths_nm: Vec<f64>,
    layout: LayoutReport,
    kernel: KernelConfig,
}

fn derived(design: &Design, method: &Method, plan: &Plan) -> Derived {
    let eff = design.effective_slm();
    let method_json = serde_json::to_value(method).unwrap_or_default();
    let text = |k: &str| method_json[k].as_str().unwrap_or_default().to_string();
    Derived {
        slm: Slm {
            pitch_um: eff.pitch_m * 1e6,
            resolution: [eff.pixels.x, eff.pixels.y],
            panel_pitch_um: design.pitch_m * 1e6,
            eyepiece_mm: design
                .eyepiece
                .map(|e| [e.focal_length_m * 1e3, e.distance_m * 1e3]),
        },
        // The wave on the SLM the kernel computes for (`slm`): behind an eyepiece the virtual
        // SLM's, which converges even when the panel is lit by a plane wave (the prototype's
        // converges 225 mm from it). The panel's own illumination is the design's.
        illumination: match eff.focal_length_m {
            None => IlluminationConfig {
                kind: "plane".into(),
                focal_length_mm: None,
            },
            Some(f) => IlluminationConfig {
                kind: "spherical".into(),
                focal_length_mm: Some(f * 1e3),
            },
        },
        wavelengths_nm: design.wavelengths_m.iter().map(|l| l * 1e9).collect(),
        layout: layout_report(design),
        kernel: KernelConfig {
            method: method.label(),
            kernel: text("kernel"),
            precision: text("precision"),
            distance: text("distance"),
            window: method.window,
            angle_test: method.angle_test,
            encoding: text("encoding"),
            phases: plan.phases().name().into(),
            seed: plan.seed,
        },
    }
}

/// The first place two JSON values differ, as (path, found, expected). Numbers agree within
/// a relative 1e-9 (the same computation on another CPU may round its last bits otherwise);
/// keys for which `skip` holds are not compared.
fn first_difference(
    path: &str,
    found: &serde_json::Value,
    expected: &serde_json::Value,
    skip: &dyn Fn(&str) -> bool,
) -> Option<(String, String, String)> {
    use serde_json::Value;
    let show = |v: Option<&Value>| v.map_or_else(|| "nothing".to_string(), Value::to_string);
    match (found, expected) {
        (Value::Object(a), Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter().filter(|k| !skip(k)).find_map(|k| {
                let sub = format!("{path}.{k}");
                match (a.get(k), b.get(k)) {
                    (Some(x), Some(y)) => first_difference(&sub, x, y, skip),
                    (x, y) => Some((sub, show(x), show(y))),
                }
            })
        }
        (Value::Array(a), Value::Array(b)) if a.len() != b.len() => Some((
            path.to_string(),
            format!("{} items", a.len()),
            format!("{} items", b.len()),
        )),
        (Value::Array(a), Value::Array(b)) => a
            .iter()
            .zip(b)
            .enumerate()
            .find_map(|(i, (x, y))| first_difference(&format!("{path}[{i}]"), x, y, skip)),
        (Value::Number(a), Value::Number(b)) => {
            let (x, y) = (a.as_f64()?, b.as_f64()?);
            let close = (x - y).abs() <= 1e-9 * x.abs().max(y.abs()) || (a == b);
            (!close).then(|| (path.to_string(), a.to_string(), b.to_string()))
        }
        (a, b) if a == b => None,
        (a, b) => Some((path.to_string(), a.to_string(), b.to_string())),
    }
}

impl RendererConfig {
    /// Check the whole file, outside `timing` and its hash, against the configuration the
    /// validation run again gives (`request`, `design`, `report`): an edit that no
    /// derivation or measurement covers (the tool, the design's name) is refused by its path.
    pub fn check_whole(
        &self,
        request: &Request,
        design: &Design,
        report: &Report,
    ) -> Result<(), ExportError> {
        let method = request
            .plan
            .methods
            .first()
            .ok_or_else(|| ExportError::Missing(self.kernel.method.clone()))?;
        let fresh = config(request, design, report, method)?;
        let skip = |k: &str| k == "timing" || k == "content_sha256";
        let (found, expected) = (
            serde_json::to_value(self).unwrap_or_default(),
            serde_json::to_value(&fresh).unwrap_or_default(),
        );
        match first_difference("", &found, &expected, &skip) {
            None => Ok(()),
            Some((field, found, expected)) => Err(ExportError::Differs {
                field: field.trim_start_matches('.').to_string(),
                found,
                expected,
                source_of_truth: "the export run again",
            }),
        }
    }

    /// SHA-256 (hex) of the file without `timing` and `content_sha256`: its compact JSON,
    /// keys sorted, numbers as the shortest text that reads back to the same value.
    pub fn content_hash(&self) -> String {
        let mut v = serde_json::to_value(self).unwrap_or_default();
        if let Some(map) = v.as_object_mut() {
            map.remove("timing");
            map.remove("content_sha256");
        }
        Sha256::digest(v.to_string().as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// Refuse a file whose content is not what its `content_sha256` says: something outside
    /// `timing` was edited.
    pub fn check_content(&self) -> Result<(), ExportError> {
        let hash = self.content_hash();
        if hash == self.content_sha256 {
            return Ok(());
        }
        Err(ExportError::Differs {
            field: "content_sha256".into(),
            found: self.content_sha256.clone(),
            expected: hash,
            source_of_truth: "the hash of the file's content outside `timing`",
        })
    }

    /// Check every field a renderer consumes (SLM, illumination, wavelengths, every hogel's
    /// camera and projection, elemental and window sizes, kernel settings and encoding)
    /// against what the recorded design and method give: the first that differs is refused
    /// by its path.
    pub fn check_derived(&self) -> Result<(), ExportError> {
        let request = self.request()?;
        let design = Design::from_spec(&self.design).map_err(|e| ExportError::Field {
            field: "design",
            reason: e.to_string(),
        })?;
        // The layout is built whole before it is compared: bounded first (960×540 hogels took
        // 1.1 GB).
        let hogels = u64::from(design.hogels.x) * u64::from(design.hogels.y);
        if hogels > MAX_HOGELS {
            return Err(ExportError::Field {
                field: "design.hogels",
                reason: format!(
                    "{}x{} hogels ({hogels}) are more than the {MAX_HOGELS} a configuration lists",
                    design.hogels.x, design.hogels.y
                ),
            });
        }
        let d = derived(&design, &request.plan.methods[0], &request.plan);
        fn value<T: Serialize>(v: &T) -> serde_json::Value {
            serde_json::to_value(v).unwrap_or_default()
        }
        let pairs = [
            ("slm", value(&self.slm), value(&d.slm)),
            (
                "illumination",
                value(&self.illumination),
                value(&d.illumination),
            ),
            (
                "wavelengths_nm",
                value(&self.wavelengths_nm),
                value(&d.wavelengths_nm),
            ),
            ("layout", value(&self.layout), value(&d.layout)),
            ("kernel", value(&self.kernel), value(&d.kernel)),
        ];
        for (name, found, expected) in pairs {
            if let Some((field, found, expected)) =
                first_difference(name, &found, &expected, &|_| false)
            {
                return Err(ExportError::Differs {
                    field,
                    found,
                    expected,
                    source_of_truth: "the recorded design and kernel.method",
                });
            }
        }
        Ok(())
    }

    /// Check the validation record against `report`, the validation run again from this
    /// file: the worst PSNR and SSIM, whether it passed, and the whole recorded report
    /// outside its timings and pictures. The first difference is refused by its path.
    pub fn check_record(&self, report: &Report) -> Result<(), ExportError> {
        let v = &self.validation;
        let label = &self.kernel.method;
        let score = report
            .methods
            .iter()
            .find(|m| &m.label == label)
            .ok_or_else(|| ExportError::Missing(label.clone()))?;
        let differs = |field: &str, found: String, expected: String| ExportError::Differs {
            field: field.to_string(),
            found,
            expected,
            source_of_truth: "the validation run again",
        };
        // Measurements agree to a hundredth of a dB (parallel sums may round differently).
        let db_close = |a: f64, b: f64| a == b || (a - b).abs() <= 0.01;
        if !db_close(v.worst_psnr_db, score.worst_psnr_db) {
            return Err(differs(
                "validation.worst_psnr_db",
                format!("{} dB", v.worst_psnr_db),
                format!("{} dB", score.worst_psnr_db),
            ));
        }
        if !(v.worst_ssim == score.worst_ssim || (v.worst_ssim - score.worst_ssim).abs() <= 1e-4) {
            return Err(differs(
                "validation.worst_ssim",
                v.worst_ssim.to_string(),
                score.worst_ssim.to_string(),
            ));
        }
        let fresh = serde_json::to_value(report).unwrap_or_default();
        // Timings move between runs and machines; everything else is measured again the same
        // way, and agrees within the relative 1e-9 of `first_difference`.
        let timing = |k: &str| is_timing(k) || ["pictures", "site_pictures"].contains(&k);
        if let Some((field, found, expected)) =
            first_difference("validation.report", &v.report, &fresh, &timing)
        {
            return Err(differs(&field, found, expected));
        }
        Ok(())
    }
}

/// The configuration for `method` of a passed `report` of `request` on `design`.
pub fn config(
    request: &Request,
    design: &Design,
    report: &Report,
    method: &Method,
) -> Result<RendererConfig, ExportError> {
    let plan = &request.plan;
    let label = method.label();
    let score = report
        .methods
        .iter()
        .find(|m| m.label == label)
        .ok_or_else(|| ExportError::Missing(label.clone()))?;
    if !score.passed {
        return Err(ExportError::NotValidated {
            method: label,
            worst_psnr_db: score.worst_psnr_db,
            tolerance_db: report.tolerance_psnr_db,
        });
    }
    let d = derived(design, method, plan);
    let mut record = serde_json::to_value(report).unwrap_or_default();
    let mut timings = BTreeMap::new();
    take_timings(&mut record, "", &mut timings);
    let mut config = RendererConfig {
        schema_version: SCHEMA_VERSION,
        tool: format!("holodesign {}", env!("CARGO_PKG_VERSION")),
        design: request.spec.clone(),
        slm: d.slm,
        illumination: d.illumination,
        wavelengths_nm: d.wavelengths_nm,
        layout: d.layout,
        kernel: d.kernel,
        validation: ValidationRecord {
            scene: request.scene.clone(),
            fit: request.fit,
            tolerance_psnr_db: report.tolerance_psnr_db,
            worst_psnr_db: score.worst_psnr_db,
            worst_ssim: score.worst_ssim,
            focus_mm: score
                .tiles
                .first()
                .and_then(|t| t.depths.first())
                .map(|w| w.per_depth.iter().map(|d| d.focus_depth_m * 1e3).collect())
                .unwrap_or_default(),
            focus_given: plan.focus_depths_m.is_some(),
            sites: plan.sites.iter().map(|s| s.name().to_string()).collect(),
            align_px: plan.align_px.map(|(x, y)| [x, y]),
            tile_hogels: plan.tile_hogels,
            pupil_mm: plan.pupil_diameter_m * 1e3,
            reference_px: plan.reference_px,
            acuity_arcmin: plan.acuity_arcmin,
            pupil_samples: plan.pupil_samples,
            report: record,
        },
        timing: Timing {
            frame_s: score.frame_s,
            pairs_per_s: score.pairs_per_s,
            report: timings,
        },
        content_sha256: String::new(),
    };
    config.content_sha256 = config.content_hash();
    Ok(config)
}
