//! Evaluating a design: every metric of the analytic model, per wavelength, the requirements
//! it misses, and which wavelength binds each requirement.
//!
//! Units: the report's fields carry their unit in their name (mm, um, deg, arcmin), because
//! they cross the edge as JSON. A metric that does not apply to the illumination is `None`
//! (JSON `null`); no field is ever NaN or infinite.

use serde::{Deserialize, Serialize};

use super::design::{Design, EffectiveSlm, FocalLengthSource, Grid};
use super::layout::{HogelLayout, LayoutInputs};
use super::optics::{self, ResolutionCase, ZoneSide};

/// Definition of `error_free_fraction`, printed beside it.
pub const ERROR_FREE_DEFINITION: &str = "eq. 16: w3/w2, the fraction of one pixel's sliding \
window (along one axis) that is free of ambiguity between the near and far planes; with camera \
distances D = d + d_cz, 1 - (D2 - D1)·d_cz / (D1·(D2 - d_cz)); the 2-D area fraction is its square";

/// How one side of the viewing zone came out (eq. 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ZoneStatus {
    /// A finite distance.
    Bounded,
    /// Open to infinity.
    Unbounded,
    /// The asin argument exceeds 1: the side does not exist.
    Undefined,
}

/// Pitch- or lens-bound (appendix B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Regime {
    /// w_s ≤ w̄_s: FoV and eye relief set by the diffraction angle alone.
    Pitch,
    /// w_s > w̄_s: set by the f-number limit.
    Lens,
}

/// Every metric at one wavelength. Field names are the JSON keys (stable: add, never rename).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WavelengthMetrics {
    pub wavelength_nm: f64,
    /// Eq. 2: full maximum deflection angle 2·asin(λ/2Δp).
    pub max_deflection_deg: f64,
    /// Horizontal FoV. Plane: eq. 4, the full deflection angle (seen from the width's
    /// minimum eye relief), or with an eye relief given, what the width subtends there, capped
    /// by that angle. Spherical: eq. 9, seen from the focus.
    pub fov_deg: f64,
    /// Vertical FoV.
    pub fov_vert_deg: f64,
    /// Diagonal FoV.
    pub fov_diag_deg: f64,
    /// Plane: eq. 3 for the diagonal (the paper's 265 mm). Spherical: the Fig. 16 minimum eye
    /// relief max(d_e^pitch, d_e^lens) under the f-number limit.
    pub eye_relief_min_mm: f64,
    /// Plane: eq. 3 for the width.
    pub eye_relief_min_width_mm: Option<f64>,
    /// Plane: eq. 3 for the height.
    pub eye_relief_min_height_mm: Option<f64>,
    /// Plane: the eye relief given; spherical: d_F (the eye sits at the focus).
    pub eye_relief_mm: Option<f64>,
    /// Spherical: eq. 9 at the focus. Plane: eq. 5 across the width at the given eye relief.
    pub eye_box_mm: Option<f64>,
    /// Plane: the eye relief at which eq. 5 gives the required eye box across the width.
    pub eye_relief_for_eye_box_mm: Option<f64>,
    /// Spherical: d_F of the effective SLM.
    pub focal_length_mm: Option<f64>,
    /// Spherical: d_F / w_s.
    pub f_number: Option<f64>,
    /// Spherical: eq. 8 near side (null unless bounded).
    pub viewing_zone_near_mm: Option<f64>,
    /// Spherical: eq. 8 far side (null unless bounded).
    pub viewing_zone_far_mm: Option<f64>,
    pub viewing_zone_near_status: Option<ZoneStatus>,
    pub viewing_zone_far_status: Option<ZoneStatus>,
    /// Spherical: eq. 38, d_e^pitch for the required eye box.
    pub eye_relief_pitch_mm: Option<f64>,
    /// Spherical: eq. 39 at the design's d_F (null: no lens bound).
    pub eye_relief_lens_mm: Option<f64>,
    /// Spherical: eq. 31 (re-derived form) for the required eye box and f-number limit
    /// (null: unbounded).
    pub pitch_bound_width_mm: Option<f64>,
    /// Spherical: `pitch` when w_s ≤ w̄_s, else `lens`.
    pub regime: Option<Regime>,
    /// Spherical: the shortest focal length of the Fig. 16 model, max(d_e^pitch, f/#·w_s).
    pub focal_length_min_mm: Option<f64>,
    /// Spherical: the Fig. 16 maximum horizontal FoV, 2·atan(w_s / 2·eye_relief_min).
    pub fov_max_deg: Option<f64>,
    /// Eq. 22 for x0 = 0 on the effective SLM (plane-wave depth of field).
    pub dof_plane_mm: f64,
    /// Plane: eq. 22. Spherical: eq. 27 (null when unlimited).
    pub dof_mm: Option<f64>,
    /// Spherical: z_min ≥ d_F, so the depth of field is unlimited.
    pub dof_unlimited: bool,
    /// Spherical: eq. 40 maximum angular resolution Δp/d_F.
    pub angular_resolution_arcmin: Option<f64>,
    /// With a point: eqs. 25/26/36 (plane) or eq. 28 (spherical) at the point's depth
    /// (null when its cone misses the SLM).
    pub point_resolution_um: Option<f64>,
    pub point_resolution_case: Option<ResolutionCase>,
    /// With a point under a converging wave: the plane-wave equivalent depth z0 (appendix C).
    pub point_plane_equivalent_depth_mm: Option<f64>,
    /// With a point under a converging wave: eq. 40 at the point.
    pub point_angular_resolution_arcmin: Option<f64>,
    /// d_cz: eq. 10 (plane) or eq. 12 (spherical).
    pub camera_offset_z_mm: f64,
    /// Eq. 29 along x.
    pub hogel_cone_deg: f64,
    /// Eq. 29 along y.
    pub hogel_cone_y_deg: f64,
    /// Eq. 16: w3/w2 along one axis (see `ERROR_FREE_DEFINITION`).
    pub error_free_fraction: f64,
    /// Its square: the error-free area of a 2-D window.
    pub error_free_fraction_2d: f64,
    /// w2/w1 along x (eqs. 11, 15).
    pub window_fraction: f64,
    /// P_w1 along x for the target sampling (eq. 30).
    pub elemental_px: u32,
    /// P_w1 along y.
    pub elemental_px_y: u32,
    /// Eq. 30 with β = max(1 arcmin, Δα_max), along x: the most worth rendering.
    pub elemental_px_max: f64,
    /// P_w2 along x.
    pub window_px: u32,
    /// P_w2 along y.
    pub window_px_y: u32,
    /// Rendered views (hogels).
    pub rendered_views: u64,
    /// Light-field pixels: views × P_w1 × P_w1.
    pub light_field_px: u64,
    /// P_ws × P_w2 × P_w2.
    pub pairs_per_hologram: u64,
}

/// A requirement the design misses (not an input error).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unmet {
    /// `eye_box`, `f_number` or `viewing_zone_near`.
    pub requirement: &'static str,
    /// The wavelength it fails at; null when it does not depend on one.
    pub wavelength_nm: Option<f64>,
    /// The required value (null when the requirement is that something exist).
    pub required: Option<f64>,
    /// The design's value (null when it does not exist).
    pub actual: Option<f64>,
    /// How far short, in `unit`.
    pub short_by: Option<f64>,
    /// Unit of the three numbers.
    pub unit: &'static str,
    /// A sentence for people.
    pub message: String,
}

/// Which wavelength binds each requirement that holds for all of them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Binding {
    /// The wavelength with the smallest eye box.
    pub eye_box_nm: Option<f64>,
    /// The wavelength that sets an automatic focal length.
    pub focal_length_nm: Option<f64>,
    /// The wavelength with the narrowest pitch-bound width.
    pub pitch_bound_width_nm: Option<f64>,
    /// The wavelength with the longest minimum eye relief.
    pub eye_relief_min_nm: f64,
    /// The wavelength whose cones are widest: the one the shared light field is laid out for.
    pub layout_nm: f64,
}

/// The effective SLM as reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SlmReport {
    pub pitch_um: f64,
    pub resolution: [u32; 2],
    pub width_mm: f64,
    pub height_mm: f64,
    pub diagonal_mm: f64,
    /// Lateral magnification from the physical SLM.
    pub magnification: f64,
    /// With an eyepiece: how far the virtual SLM lies behind it.
    pub behind_eyepiece_mm: Option<f64>,
    /// With an eyepiece: eye relief measured from the eyepiece (the focus).
    pub eyepiece_eye_relief_mm: Option<f64>,
}

/// One hogel's camera, for renderers (`model --layout`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HogelReport {
    /// Column from −x, row from +y.
    pub index: [u32; 2],
    /// Hogel centre on the SLM, mm (world frame of `layout`).
    pub center_mm: [f64; 3],
    /// Camera position, mm.
    pub camera_mm: [f64; 3],
    /// Eq. 13: (d_cx, d_cy), mm.
    pub offset_mm: [f64; 2],
    /// Eq. 14, row-major, camera space in metres → clip space.
    pub projection: [[f64; 4]; 4],
}

/// The hogel layout of the shared light field (`model --layout`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutReport {
    /// The wavelength it is laid out for (the widest cones).
    pub wavelength_nm: f64,
    pub camera_offset_z_mm: f64,
    pub elemental_px: [u32; 2],
    pub window_px: [u32; 2],
    /// Near and far planes as camera distances D = d + d_cz, mm.
    pub clip_planes_mm: [f64; 2],
    pub hogels: Vec<HogelReport>,
}

/// The layout of the shared light field, as reported.
pub fn layout_report(design: &Design) -> LayoutReport {
    let layout = hogel_layout(design, layout_wavelength(design));
    let mm3 = |p: nalgebra::Point3<f64>| [p.x * MM, p.y * MM, p.z * MM];
    LayoutReport {
        wavelength_nm: to_nm(layout.inputs.wavelength_m),
        camera_offset_z_mm: layout.camera_distance_m * MM,
        elemental_px: [layout.elemental_px.x, layout.elemental_px.y],
        window_px: [layout.window_px.x, layout.window_px.y],
        clip_planes_mm: [
            (layout.inputs.depth_near_m + layout.camera_distance_m) * MM,
            (layout.inputs.depth_far_m + layout.camera_distance_m) * MM,
        ],
        hogels: layout
            .hogels()
            .map(|h| HogelReport {
                index: [h.index.0, h.index.1],
                center_mm: mm3(h.center),
                camera_mm: mm3(h.camera),
                offset_mm: [h.offset.x * MM, h.offset.y * MM],
                projection: std::array::from_fn(|r| std::array::from_fn(|c| h.projection[(r, c)])),
            })
            .collect(),
    }
}

/// The whole evaluation of a design. Top-level metric keys repeat the first wavelength's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub design: String,
    /// `plane` or `spherical`: the illumination of the effective SLM.
    pub illumination: &'static str,
    /// `given`, `shortest-for-eye-box`, `eyepiece` (the eyepiece focuses the light), or null
    /// (plane wave).
    pub focal_length_source: Option<&'static str>,
    pub pitch_um: f64,
    pub resolution: [u32; 2],
    pub tiles: [u32; 2],
    pub eye_box_required_mm: f64,
    pub f_number_min: f64,
    pub depth_range_mm: [f64; 2],
    pub hogels_x: u32,
    pub hogels_y: u32,
    pub hogel_px: [u32; 2],
    pub hogel_size_mm: [f64; 2],
    pub angular_sampling_ppd: f64,
    /// The point whose resolution is reported (`--point-depth-mm`), mm from the SLM.
    pub point_depth_mm: Option<f64>,
    /// Its lateral offset, mm.
    pub point_x_mm: Option<f64>,
    /// The display the eye sees (the virtual SLM when an eyepiece is present).
    pub effective_slm: SlmReport,
    #[serde(flatten)]
    pub first: WavelengthMetrics,
    pub per_wavelength: Vec<WavelengthMetrics>,
    /// Point-pixel pairs per frame: the sum over wavelengths.
    pub pairs_per_frame: u64,
    pub binding: Binding,
    pub unmet: Vec<Unmet>,
    pub error_free_fraction_definition: &'static str,
    /// Every hogel's camera and projection; only when asked for (`model --layout`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hogel_layout: Option<LayoutReport>,
}

const MM: f64 = 1e3;

/// A wavelength in nm as the user wrote it: the round trip through metres leaves digits like
/// 642.0000000000001, so it is rounded to a millionth of a nanometre.
pub fn to_nm(wavelength_m: f64) -> f64 {
    (wavelength_m * 1e15).round() / 1e6
}

/// Whether `actual` misses `required` by more than rounding: a design sized exactly to a
/// requirement (the automatic focal length) meets it.
fn falls_short(actual: f64, required: f64) -> bool {
    actual < required * (1.0 - 1e-9)
}

/// The layout inputs of a design at one wavelength.
pub fn layout_inputs(design: &Design, eff: &EffectiveSlm, wavelength_m: f64) -> LayoutInputs {
    LayoutInputs {
        pitch_m: eff.pitch_m,
        pixels: eff.pixels,
        hogels: design.hogels,
        wavelength_m,
        focal_length_m: eff.focal_length_m,
        depth_near_m: design.depth_near_m,
        depth_far_m: design.depth_far_m,
        angular_sampling_per_rad: design.angular_sampling_per_rad,
    }
}

/// The hogel layout at one wavelength.
pub fn hogel_layout(design: &Design, wavelength_m: f64) -> HogelLayout {
    let eff = design.effective_slm();
    HogelLayout::new(layout_inputs(design, &eff, wavelength_m))
}

/// The wavelength whose hogel cones are widest (the longest): a light field laid out for it
/// covers every wavelength's cones.
pub fn layout_wavelength(design: &Design) -> f64 {
    design.wavelengths_m.iter().copied().fold(0.0, f64::max)
}

fn metrics_at(design: &Design, eff: &EffectiveSlm, l: f64) -> WavelengthMetrics {
    let p = eff.pitch_m;
    let (w, h, diag) = (eff.width_m(), eff.height_m(), eff.diagonal_m());
    let half = optics::max_deflection_half_angle(l, p);
    let layout = HogelLayout::new(layout_inputs(design, eff, l));
    let dof_plane = optics::depth_of_field(w, 0.0, l, p);
    let mm = |v: f64| v * MM;

    let mut m = WavelengthMetrics {
        wavelength_nm: to_nm(l),
        max_deflection_deg: (2.0 * half).to_degrees(),
        fov_deg: 0.0,
        fov_vert_deg: 0.0,
        fov_diag_deg: 0.0,
        eye_relief_min_mm: 0.0,
        eye_relief_min_width_mm: None,
        eye_relief_min_height_mm: None,
        eye_relief_mm: None,
        eye_box_mm: None,
        eye_relief_for_eye_box_mm: None,
        focal_length_mm: None,
        f_number: None,
        viewing_zone_near_mm: None,
        viewing_zone_far_mm: None,
        viewing_zone_near_status: None,
        viewing_zone_far_status: None,
        eye_relief_pitch_mm: None,
        eye_relief_lens_mm: None,
        pitch_bound_width_mm: None,
        regime: None,
        focal_length_min_mm: None,
        fov_max_deg: None,
        dof_plane_mm: mm(dof_plane),
        dof_mm: None,
        dof_unlimited: false,
        angular_resolution_arcmin: None,
        point_resolution_um: None,
        point_resolution_case: None,
        point_plane_equivalent_depth_mm: None,
        point_angular_resolution_arcmin: None,
        camera_offset_z_mm: mm(layout.camera_distance_m),
        hogel_cone_deg: layout.cone_rad.x.to_degrees(),
        hogel_cone_y_deg: layout.cone_rad.y.to_degrees(),
        error_free_fraction: layout.error_free_fraction,
        error_free_fraction_2d: layout.error_free_fraction.powi(2),
        window_fraction: layout.window_fraction.x,
        elemental_px: layout.elemental_px.x,
        elemental_px_y: layout.elemental_px.y,
        elemental_px_max: layout.elemental_px_max.x,
        window_px: layout.window_px.x,
        window_px_y: layout.window_px.y,
        rendered_views: layout.views(),
        light_field_px: layout.light_field_px(),
        pairs_per_hologram: layout.pairs(),
    };

    match eff.focal_length_m {
        None => {
            // Eqs. 3–5.
            // Eq. 4: each extent at its own minimum eye relief subtends the full deflection
            // angle; at a given eye relief, what the eye sees of it, capped by that angle.
            let full = 2.0 * half;
            let seen = |extent: f64| match design.eye_relief_m {
                Some(d_e) => optics::subtended_angle(extent, d_e).min(full).to_degrees(),
                None => full.to_degrees(),
            };
            m.fov_deg = seen(w);
            m.fov_vert_deg = seen(h);
            m.fov_diag_deg = seen(diag);
            let relief_w = optics::cone_crossing_distance(w, l, p);
            m.eye_relief_min_mm = mm(optics::cone_crossing_distance(diag, l, p));
            m.eye_relief_min_width_mm = Some(mm(relief_w));
            m.eye_relief_min_height_mm = Some(mm(optics::cone_crossing_distance(h, l, p)));
            m.eye_relief_for_eye_box_mm = Some(mm(relief_w * (1.0 + design.eye_box_m / w)));
            if let Some(d_e) = design.eye_relief_m {
                m.eye_relief_mm = Some(mm(d_e));
                m.eye_box_mm = Some(mm(optics::plane_eye_box(d_e, relief_w, w)));
            }
            m.dof_mm = Some(mm(dof_plane));
            if let Some(pt) = design.point
                && let Some(r) = optics::point_resolution(pt.x_m, pt.depth_m, w, l, p)
            {
                m.point_resolution_um = Some(r.delta_x * 1e6);
                m.point_resolution_case = Some(r.case);
            }
        }
        Some(f) => {
            // Eqs. 8, 9, 27, 28, 31, 38–40.
            m.fov_deg = optics::subtended_angle(w, f).to_degrees();
            m.fov_vert_deg = optics::subtended_angle(h, f).to_degrees();
            m.fov_diag_deg = optics::subtended_angle(diag, f).to_degrees();
            m.eye_relief_mm = Some(mm(f));
            m.eye_box_mm = Some(mm(optics::spherical_eye_box(f, l, p)));
            m.focal_length_mm = Some(mm(f));
            m.f_number = Some(f / w);
            let zone = optics::viewing_zone(w, f, l, p);
            let status = |s: ZoneSide| match s {
                ZoneSide::At(_) => ZoneStatus::Bounded,
                ZoneSide::Unbounded => ZoneStatus::Unbounded,
                ZoneSide::Undefined { .. } => ZoneStatus::Undefined,
            };
            m.viewing_zone_near_mm = zone.near.distance().map(mm);
            m.viewing_zone_far_mm = zone.far.distance().map(mm);
            m.viewing_zone_near_status = Some(status(zone.near));
            m.viewing_zone_far_status = Some(status(zone.far));
            let bound =
                optics::min_eye_relief_spherical(w, design.eye_box_m, design.f_number_min, l, p);
            m.eye_relief_min_mm = mm(bound.eye_relief);
            m.eye_relief_pitch_mm = Some(mm(bound.pitch_bound));
            m.eye_relief_lens_mm =
                optics::lens_bound_eye_relief(w, design.eye_box_m, f, l, p).map(mm);
            m.focal_length_min_mm = Some(mm(bound.focal_length));
            m.fov_max_deg = Some(optics::subtended_angle(w, bound.eye_relief).to_degrees());
            let w_bar = optics::pitch_bound_width(design.eye_box_m, design.f_number_min, l, p);
            m.pitch_bound_width_mm = w_bar.map(mm);
            m.regime = Some(match w_bar {
                Some(b) if w > b => Regime::Lens,
                _ => Regime::Pitch,
            });
            let dof = optics::depth_of_field_spherical(dof_plane, f);
            m.dof_mm = dof.map(mm);
            m.dof_unlimited = dof.is_none();
            m.angular_resolution_arcmin =
                Some(optics::angular_resolution(p, f).to_degrees() * 60.0);
            if let Some(pt) = design.point {
                let (z0, mag) = optics::spherical_to_plane_equivalent(pt.depth_m, f);
                debug_assert!(mag.is_finite());
                m.point_plane_equivalent_depth_mm = Some(mm(z0));
                if let Some(r) = optics::point_resolution(pt.x_m / mag, z0, w, l, p) {
                    m.point_resolution_um = Some(mag * r.delta_x * 1e6);
                    m.point_resolution_case = Some(r.case);
                    m.point_angular_resolution_arcmin =
                        Some(optics::angular_resolution(r.delta_x, f).to_degrees() * 60.0);
                }
            }
        }
    }
    m
}

/// Evaluate a validated design.
pub fn evaluate(design: &Design) -> Report {
    let eff = design.effective_slm();
    let per: Vec<WavelengthMetrics> = design
        .wavelengths_m
        .iter()
        .map(|&l| metrics_at(design, &eff, l))
        .collect();
    let argmin = |key: &dyn Fn(&WavelengthMetrics) -> Option<f64>| -> Option<f64> {
        per.iter()
            .filter_map(|m| key(m).map(|v| (v, m.wavelength_nm)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, l)| l)
    };

    let mut unmet = Vec::new();
    let required_mm = design.eye_box_m * MM;
    for m in &per {
        if let Some(actual) = m.eye_box_mm
            && falls_short(actual, required_mm)
        {
            unmet.push(Unmet {
                requirement: "eye_box",
                wavelength_nm: Some(m.wavelength_nm),
                required: Some(required_mm),
                actual: Some(actual),
                short_by: Some(required_mm - actual),
                unit: "mm",
                message: format!(
                    "eye box {actual:.2} mm at {} nm is {:.2} mm short of the required {required_mm:.2} mm",
                    m.wavelength_nm,
                    required_mm - actual
                ),
            });
        }
        if m.viewing_zone_near_status == Some(ZoneStatus::Undefined) {
            unmet.push(Unmet {
                requirement: "viewing_zone_near",
                wavelength_nm: Some(m.wavelength_nm),
                required: None,
                actual: None,
                short_by: None,
                unit: "",
                message: format!(
                    "at {} nm the edge pixels' cones reach past grazing incidence (eq. 8 asin \
                     argument above 1): the viewing zone's near side does not exist; \
                     lengthen the focal length",
                    m.wavelength_nm
                ),
            });
        }
    }
    if let Some(f_number) = per[0].f_number
        && falls_short(f_number, design.f_number_min)
    {
        unmet.push(Unmet {
            requirement: "f_number",
            wavelength_nm: None,
            required: Some(design.f_number_min),
            actual: Some(f_number),
            short_by: Some(design.f_number_min - f_number),
            unit: "",
            message: format!(
                "f/{f_number:.3} is below the f/{} limit of the optics (a pupil-forming or HOE \
                 eyepiece can go lower: lower the limit with --f-number-min)",
                design.f_number_min
            ),
        });
    }

    let binding = Binding {
        eye_box_nm: argmin(&|m| m.eye_box_mm),
        focal_length_nm: match design.focal_length_source {
            Some(FocalLengthSource::ShortestForEyeBox { wavelength_m }) => {
                Some(to_nm(wavelength_m))
            }
            _ => None,
        },
        pitch_bound_width_nm: argmin(&|m| m.pitch_bound_width_mm),
        eye_relief_min_nm: argmin(&|m| Some(-m.eye_relief_min_mm))
            .expect("at least one wavelength"),
        layout_nm: to_nm(layout_wavelength(design)),
    };
    let layout0 = HogelLayout::new(layout_inputs(design, &eff, design.wavelengths_m[0]));
    let physical_pixels = Grid {
        x: design.panel.x * design.tiles.x,
        y: design.panel.y * design.tiles.y,
    };
    Report {
        design: design.name.clone(),
        illumination: if eff.focal_length_m.is_some() {
            "spherical"
        } else {
            "plane"
        },
        focal_length_source: match (design.focal_length_source, design.eyepiece) {
            (_, Some(_)) => Some("eyepiece"),
            (Some(FocalLengthSource::Given), None) => Some("given"),
            (Some(FocalLengthSource::ShortestForEyeBox { .. }), None) => {
                Some("shortest-for-eye-box")
            }
            (None, None) => None,
        },
        pitch_um: design.pitch_m * 1e6,
        resolution: [physical_pixels.x, physical_pixels.y],
        tiles: [design.tiles.x, design.tiles.y],
        eye_box_required_mm: required_mm,
        f_number_min: design.f_number_min,
        depth_range_mm: [design.depth_near_m * MM, design.depth_far_m * MM],
        hogels_x: design.hogels.x,
        hogels_y: design.hogels.y,
        hogel_px: [layout0.hogel_px.x, layout0.hogel_px.y],
        hogel_size_mm: [layout0.hogel_size_m.x * MM, layout0.hogel_size_m.y * MM],
        angular_sampling_ppd: design.angular_sampling_per_rad * std::f64::consts::PI / 180.0,
        point_depth_mm: design.point.map(|p| p.depth_m * MM),
        point_x_mm: design.point.map(|p| p.x_m * MM),
        effective_slm: SlmReport {
            pitch_um: eff.pitch_m * 1e6,
            resolution: [eff.pixels.x, eff.pixels.y],
            width_mm: eff.width_m() * MM,
            height_mm: eff.height_m() * MM,
            diagonal_mm: eff.diagonal_m() * MM,
            magnification: eff.magnification,
            behind_eyepiece_mm: eff.behind_eyepiece_m.map(|v| v * MM),
            eyepiece_eye_relief_mm: eff.eyepiece_to_focus_m.map(|v| v * MM),
        },
        first: per[0].clone(),
        pairs_per_frame: per.iter().map(|m| m.pairs_per_hologram).sum(),
        per_wavelength: per,
        binding,
        unmet,
        error_free_fraction_definition: ERROR_FREE_DEFINITION,
        hogel_layout: None,
    }
}

impl Report {
    /// Whether the effective SLM is lit by a plane wave.
    pub fn is_plane(&self) -> bool {
        self.illumination == "plane"
    }
}

/// The top-level metrics are the first wavelength's: `report.fov_deg` reads them.
impl std::ops::Deref for Report {
    type Target = WavelengthMetrics;
    fn deref(&self) -> &WavelengthMetrics {
        &self.first
    }
}
