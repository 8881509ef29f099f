//! The paper's closed-form display equations, one function each (sections 3.1, 4, 5.1–5.2,
//! 7.4–7.7 and appendices A–C).
//!
//! Conventions: lengths in metres, angles in radians, all `f64`. The SLM lies in the plane
//! z = 0 and the eye on the +z side; depths of scene points are distances from the SLM.
//! `pitch` is the SLM pixel pitch Δp, `wavelength` is λ. Every function here is total on the
//! inputs the validated [`crate::display::Design`] can hold (pitch ≥ λ/2, positive sizes); a
//! result that the physics does not define (an `asin` argument outside [−1, 1], an unbounded
//! distance) is an `Option` or a [`ZoneSide`], never NaN.

/// Eq. 2: sine of the maximum deflection half-angle, λ / (2Δp).
pub fn sin_max_deflection(wavelength: f64, pitch: f64) -> f64 {
    wavelength / (2.0 * pitch)
}

/// Eq. 2: the maximum deflection half-angle θ = asin(λ / 2Δp). Requires Δp ≥ λ/2.
pub fn max_deflection_half_angle(wavelength: f64, pitch: f64) -> f64 {
    sin_max_deflection(wavelength, pitch).asin()
}

/// tan θ of the maximum deflection half-angle; the lateral spread of a pixel's diffraction
/// cone per unit distance is twice this.
pub fn tan_max_deflection(wavelength: f64, pitch: f64) -> f64 {
    max_deflection_half_angle(wavelength, pitch).tan()
}

/// Eq. 3: minimum eye relief under plane-wave illumination for an SLM extent `extent`
/// (width, height or diagonal): where the two marginal cones from its edges cross.
/// Eq. 10 (the centre camera's clipping depth d_min) and eq. 38 (d_e^pitch) are the same
/// expression with the hogel width or the eye box in place of the extent.
pub fn cone_crossing_distance(extent: f64, wavelength: f64, pitch: f64) -> f64 {
    extent / (2.0 * tan_max_deflection(wavelength, pitch))
}

/// Eq. 4 and eq. 9: the angle an extent subtends from a distance on its axis,
/// 2·atan(extent / 2d).
pub fn subtended_angle(extent: f64, distance: f64) -> f64 {
    2.0 * (extent / (2.0 * distance)).atan()
}

/// Eq. 5: the eye box of a plane-wave display at eye relief `eye_relief`, given the minimum
/// eye relief `min_eye_relief` of the same extent. Negative when the eye is nearer than the
/// minimum: the eye cannot see the whole SLM there.
pub fn plane_eye_box(eye_relief: f64, min_eye_relief: f64, extent: f64) -> f64 {
    (eye_relief - min_eye_relief) / min_eye_relief * extent
}

/// Eq. 9: the eye box at the focus of a converging wave, 2·tan(asin(λ/2Δp))·d_F: the
/// footprint there of the central pixel's cone.
pub fn spherical_eye_box(focal_length: f64, wavelength: f64, pitch: f64) -> f64 {
    2.0 * tan_max_deflection(wavelength, pitch) * focal_length
}

/// One side of the viewing zone of eq. 8.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ZoneSide {
    /// The side lies this far from the SLM.
    At(f64),
    /// The edge pixels' cones contain rays parallel to the axis, so the zone extends to
    /// infinity on this side (the far side of a weakly converging wave).
    Unbounded,
    /// `sin θ_in + λ/2Δp > 1`: part of the edge pixels' cone would be evanescent, and the
    /// near side of eq. 8 does not exist.
    Undefined {
        /// The argument of the `asin` in eq. 8.
        asin_argument: f64,
    },
}

impl ZoneSide {
    /// The distance, when the side is bounded.
    pub fn distance(self) -> Option<f64> {
        match self {
            ZoneSide::At(d) => Some(d),
            _ => None,
        }
    }
}

/// The near and far sides of a viewing zone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewingZone {
    /// The nearest point on the axis from which the whole SLM is seen.
    pub near: ZoneSide,
    /// The farthest such point.
    pub far: ZoneSide,
}

/// Eq. 8: the on-axis viewing zone of an SLM of extent `extent` under a wave converging at
/// `focal_length`. The edge pixel at x = extent/2 is lit at θ_in = atan(extent / 2d_F) toward
/// the axis; its cone spans sin θ_in ± λ/2Δp; the innermost ray crosses the axis at the near
/// side, the outermost at the far side. (The paper prints the ± inside `sin(...)`; NOTES.md and
/// the grating equation put it outside.)
pub fn viewing_zone(extent: f64, focal_length: f64, wavelength: f64, pitch: f64) -> ViewingZone {
    let sin_in = (extent / (2.0 * focal_length)).atan().sin();
    let s = sin_max_deflection(wavelength, pitch);
    let side = |arg: f64| -> ZoneSide {
        if arg > 1.0 {
            ZoneSide::Undefined { asin_argument: arg }
        } else if arg <= 0.0 {
            ZoneSide::Unbounded
        } else if arg == 1.0 {
            ZoneSide::At(0.0)
        } else {
            ZoneSide::At(extent / (2.0 * arg.asin().tan()))
        }
    };
    ViewingZone {
        near: side(sin_in + s),
        far: side(sin_in - s),
    }
}

/// Eq. 39: the lens-bound minimum eye relief, where the innermost ray of the SLM edge's cone
/// reaches the far edge of an eye box `eye_box` wide. `None` when the cone reaches grazing
/// incidence (`asin` argument ≥ 1): the peripheral cones then set no bound.
pub fn lens_bound_eye_relief(
    slm_width: f64,
    eye_box: f64,
    focal_length: f64,
    wavelength: f64,
    pitch: f64,
) -> Option<f64> {
    let arg =
        (slm_width / (2.0 * focal_length)).atan().sin() + sin_max_deflection(wavelength, pitch);
    (arg < 1.0).then(|| (slm_width + eye_box) / (2.0 * arg.asin().tan()))
}

/// Eq. 31, in the form re-derived from eqs. 38 and 39 with d_F = f/#·w_s (NOTES.md):
/// w̄_s = (tan(asin(sin(atan(1/(2·f/#))) + λ/2Δp)) / tan(asin(λ/2Δp)) − 1)·w_e.
/// Below it the design is pitch-bound, above it lens-bound. `None` when the `asin` argument
/// reaches 1: no width is lens-bound.
pub fn pitch_bound_width(eye_box: f64, f_number: f64, wavelength: f64, pitch: f64) -> Option<f64> {
    let arg = (1.0 / (2.0 * f_number)).atan().sin() + sin_max_deflection(wavelength, pitch);
    (arg < 1.0).then(|| (arg.asin().tan() / tan_max_deflection(wavelength, pitch) - 1.0) * eye_box)
}

/// The Fig. 16 model (appendix B): the shortest focal length allowed by the f-number limit
/// and the eye box, and the minimum eye relief it gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EyeReliefBound {
    /// Eq. 38: d_e^pitch, set by the central pixel's cone alone.
    pub pitch_bound: f64,
    /// The shortest focal length, max(d_e^pitch, f/#·w_s).
    pub focal_length: f64,
    /// Eq. 39 at that focal length (`None`: no lens bound).
    pub lens_bound: Option<f64>,
    /// max(d_e^pitch, d_e^lens): the minimum eye relief.
    pub eye_relief: f64,
}

/// Appendix B: minimum eye relief of a spherical-wave display of width `slm_width` for an
/// eye box `eye_box` under an f-number limit.
pub fn min_eye_relief_spherical(
    slm_width: f64,
    eye_box: f64,
    f_number_min: f64,
    wavelength: f64,
    pitch: f64,
) -> EyeReliefBound {
    let pitch_bound = cone_crossing_distance(eye_box, wavelength, pitch);
    let focal_length = pitch_bound.max(f_number_min * slm_width);
    let lens_bound = lens_bound_eye_relief(slm_width, eye_box, focal_length, wavelength, pitch);
    EyeReliefBound {
        pitch_bound,
        focal_length,
        lens_bound,
        eye_relief: pitch_bound.max(lens_bound.unwrap_or(0.0)),
    }
}

/// Eq. 22: the depth of field z_min = (w_s + |2x0|)·Δp/λ, beyond which the projected
/// diffraction cone of a point at lateral offset x0 covers the whole SLM.
pub fn depth_of_field(slm_width: f64, x0: f64, wavelength: f64, pitch: f64) -> f64 {
    (slm_width + 2.0 * x0.abs()) * pitch / wavelength
}

/// Eq. 27: the depth of field under a wave converging at d_F, d_F·z_min / (d_F − z_min).
/// `None` when z_min ≥ d_F: the depth of field is unlimited.
pub fn depth_of_field_spherical(dof_plane: f64, focal_length: f64) -> Option<f64> {
    (dof_plane < focal_length).then(|| focal_length * dof_plane / (focal_length - dof_plane))
}

/// Which case of the resolution analysis (sec. 7.5, appendix A) a point falls in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResolutionCase {
    /// Eq. 26: the projected diffraction cone lies inside the SLM (eq. 37); Δx = Δp.
    FrequencyLimited,
    /// Eq. 36: the SLM edge crops the cone on one side.
    Cropped,
    /// Eq. 25: the cone covers the whole SLM (beyond eq. 22); Δx = z0·λ/w_s.
    SpatiallyLimited,
}

/// A point's resolution: distance from the sinc² peak to its first zero (NOTES.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointResolution {
    /// Δx, metres.
    pub delta_x: f64,
    /// The active sampling width w'_s on the SLM (eq. 32).
    pub active_width: f64,
    /// Which case applies.
    pub case: ResolutionCase,
}

/// Eqs. 32–36 (with eqs. 25 and 26 as their limits): the resolution of a point at lateral
/// offset x0 and distance z0 > 0 from a plane-wave-lit SLM of width `slm_width`. The
/// paraxial cone half-width z0·λ/2Δp of eq. 32 is used, as in the paper. `None` when the
/// point's cone misses the SLM entirely (no pixel can reproduce it).
pub fn point_resolution(
    x0: f64,
    z0: f64,
    slm_width: f64,
    wavelength: f64,
    pitch: f64,
) -> Option<PointResolution> {
    let half_cone = z0 * sin_max_deflection(wavelength, pitch);
    let x_l = (x0 - half_cone).max(-slm_width / 2.0);
    let x_r = (x0 + half_cone).min(slm_width / 2.0);
    let active_width = x_r - x_l;
    if active_width <= 0.0 {
        return None;
    }
    let cropped_left = x0 - half_cone < -slm_width / 2.0;
    let cropped_right = x0 + half_cone > slm_width / 2.0;
    let case = match (cropped_left, cropped_right) {
        (false, false) => ResolutionCase::FrequencyLimited,
        (true, true) => ResolutionCase::SpatiallyLimited,
        _ => ResolutionCase::Cropped,
    };
    Some(PointResolution {
        delta_x: z0 * wavelength / active_width,
        active_width,
        case,
    })
}

/// Eq. 25: the spatially-limited resolution z0·λ/w_s.
pub fn spatially_limited_resolution(z0: f64, slm_width: f64, wavelength: f64) -> f64 {
    z0 * wavelength / slm_width
}

/// Appendix C: a point perceived at depth `perceived_depth` behind an SLM lit by a wave
/// converging at d_F is the virtual image of a point at z0 = z̄·d_F / (d_F + z̄) under plane
/// illumination, magnified by d_F / (d_F − z0) = (d_F + z̄) / d_F (written so, since z0 rounds
/// to d_F for a distant point). Returns (z0, magnification).
pub fn spherical_to_plane_equivalent(perceived_depth: f64, focal_length: f64) -> (f64, f64) {
    let z0 = perceived_depth * focal_length / (focal_length + perceived_depth);
    (z0, (focal_length + perceived_depth) / focal_length)
}

/// Eq. 40: the angular resolution Δx_min / d_F seen from the focus.
pub fn angular_resolution(delta_x_plane: f64, focal_length: f64) -> f64 {
    delta_x_plane / focal_length
}

/// Eq. 12: the distance d_cz from the SLM (on the eye's side) of the spherical-case camera:
/// the crossing point of the rays that join each edge of the eye box to the opposite edge of
/// a hogel of width `hogel_width`.
pub fn spherical_camera_distance(
    focal_length: f64,
    eye_box_at_focus: f64,
    hogel_width: f64,
) -> f64 {
    focal_length * hogel_width / (eye_box_at_focus + hogel_width)
}

/// Eq. 13: the displacement from a hogel centre to its camera, m·w_h·d_cz / d_F, where
/// `hogel_center` = m·w_h. The camera is displaced toward the optical axis.
pub fn camera_displacement(hogel_center: f64, camera_distance: f64, focal_length: f64) -> f64 {
    hogel_center * camera_distance / focal_length
}

/// The fraction of a hogel's frustum, across one axis, that one SLM pixel sees at scene depth
/// `depth` (from the SLM): the pixel's cone is κ·depth wide there with κ = 2·tan(asin(λ/2Δp))
/// (plane wave: its diffraction cone; spherical: the rays through the eye box of eq. 9, since
/// w_e(d_F)/d_F = κ), and the frustum is w_h·(depth + d_cz)/d_cz wide.
/// Eqs. 11 and 15 are this at the far plane, eq. 16's w3 at the near plane.
pub fn window_fraction(
    depth: f64,
    camera_distance: f64,
    hogel_width: f64,
    wavelength: f64,
    pitch: f64,
) -> f64 {
    2.0 * tan_max_deflection(wavelength, pitch) * depth * camera_distance
        / (hogel_width * (depth + camera_distance))
}

/// Eq. 11 as printed (plane wave): w2/w1 = 1 − d_cz / (d2 + d_cz), with d2 from the SLM.
pub fn eq11_window_ratio(far: f64, camera_distance: f64) -> f64 {
    1.0 - camera_distance / (far + camera_distance)
}

/// Eq. 15 as printed (spherical): w2/w1 = 1 − d_cz(D2 + d_F − d_cz) / (D2·d_F), where D2 is
/// the far plane's distance from the camera (NOTES.md).
pub fn eq15_window_ratio(far_from_camera: f64, camera_distance: f64, focal_length: f64) -> f64 {
    1.0 - camera_distance * (far_from_camera + focal_length - camera_distance)
        / (far_from_camera * focal_length)
}

/// Eq. 16: the error-free fraction w3/w2 of the sliding window, in camera distances
/// D1 = d1 + d_cz, D2 = d2 + d_cz: 1 − (D2 − D1)·d_cz / (D1·(D2 − d_cz)).
pub fn error_free_fraction(near: f64, far: f64, camera_distance: f64) -> f64 {
    let d1 = near + camera_distance;
    let d2 = far + camera_distance;
    1.0 - (d2 - d1) * camera_distance / (d1 * (d2 - camera_distance))
}

/// Eq. 29: the hogel viewing cone 2·atan(w_h / 2d_cz).
pub fn hogel_cone(hogel_width: f64, camera_distance: f64) -> f64 {
    subtended_angle(hogel_width, camera_distance)
}
