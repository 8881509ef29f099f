//! Closed-form feasibility bounds of a converging-wave design without an eyepiece (eqs. 8, 9,
//! 31, 38): for an SLM of pitch Δp and width w_s, the focal lengths that satisfy every
//! constraint form one interval; for a pitch, the widths form one interval [w_min, W(Δp)].
//! Lengths in metres.

use crate::display::optics;
use crate::format;

use super::constraints::Violation;
use super::{Focal, Problem, Span};

/// Tolerance on comparing a bound with a limit: the bounds and the limits are computed along
/// different paths (w = f/#·d versus d = w / f/#), which differ in the last bits.
const ROUNDING: f64 = 1e-12;

impl Problem {
    /// Eq. 38 over the wavelengths: the shortest d_F whose eye box (eq. 9) meets the
    /// requirement at every wavelength, and the wavelength that binds.
    pub(crate) fn eye_box_focal(&self, pitch: f64) -> (f64, f64) {
        let e = self.base_design.eye_box_m;
        self.base_design
            .wavelengths_m
            .iter()
            .map(|&l| (optics::cone_crossing_distance(e, l, pitch), l))
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
    }

    /// Eq. 8: the shortest d_F at which the viewing zone's near side exists at every
    /// wavelength, w_s / (2·tan(asin(1 − λ/2Δp))), and the wavelength that binds.
    pub(crate) fn zone_focal(&self, pitch: f64, width: f64) -> (f64, f64) {
        self.base_design
            .wavelengths_m
            .iter()
            .map(|&l| {
                let limit = (1.0 - optics::sin_max_deflection(l, pitch)).asin().tan();
                (width / (2.0 * limit), l)
            })
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
    }

    /// Eq. 31 over the wavelengths: the narrowest pitch-bound width and its wavelength
    /// (`None`: unbounded at every wavelength).
    pub(crate) fn pitch_bound_width(&self, pitch: f64) -> Option<(f64, f64)> {
        let d = &self.base_design;
        d.wavelengths_m
            .iter()
            .filter_map(|&l| {
                optics::pitch_bound_width(d.eye_box_m, d.f_number_min, l, pitch).map(|w| (w, l))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The longest focal length the problem allows for this pitch (`None`: model only).
    fn focal_limit(&self, pitch: f64) -> Option<(f64, String)> {
        match self.focal {
            Focal::Range(r) => Some((r.hi, format!("the focal-length bound {} mm", r.hi_user))),
            Focal::Fixed(f) => Some((
                f,
                format!(
                    "the base design's focal length {} mm",
                    format::message(f * 1e3)
                ),
            )),
            Focal::Automatic => Some((
                self.eye_box_focal(pitch).0,
                "the automatic focal length (the shortest for the eye box; search it with \
                 focal_length_mm_range)"
                    .to_string(),
            )),
            Focal::ModelOnly => None,
        }
    }

    /// The feasible focal lengths [d_min, d_max] of an SLM (pitch, width), or the constraints
    /// that leave none. For a fixed or automatic focal length the interval is one point.
    pub(crate) fn focal_interval(
        &self,
        pitch: f64,
        width: f64,
    ) -> Result<(f64, f64), Vec<Violation>> {
        let Some((limit, limit_text)) = self.focal_limit(pitch) else {
            return Ok((f64::NAN, f64::NAN));
        };
        let d = &self.base_design;
        let lo = match self.focal {
            Focal::Range(r) => r.lo,
            _ => limit,
        };
        let (eye_box, eye_box_l) = self.eye_box_focal(pitch);
        let f_number = d.f_number_min * width;
        let (zone, zone_l) = self.zone_focal(pitch, width);
        let pitch_um = pitch * 1e6;
        let mut misses = Vec::new();
        let over = |need: f64| need > limit * (1.0 + ROUNDING);
        if over(eye_box) && !matches!(self.focal, Focal::Automatic) {
            misses.push(Violation {
                constraint: "eye_box",
                requirement: format!(
                    "eye box >= {} mm at every wavelength",
                    format::message(d.eye_box_m * 1e3)
                ),
                detail: format!(
                    "at {:.0} nm, pitch {} um needs d_F >= {} mm (eqs. 9, 38), beyond {limit_text}",
                    eye_box_l * 1e9,
                    format::message(pitch_um),
                    format::message(eye_box * 1e3)
                ),
                excess: eye_box / limit - 1.0,
            });
        }
        if over(f_number) {
            misses.push(Violation {
                constraint: "f_number",
                requirement: format!("f/# >= {}", format::message(d.f_number_min)),
                detail: format!(
                    "a {} mm wide SLM needs d_F >= {} mm, beyond {limit_text}",
                    format::message(width * 1e3),
                    format::message(f_number * 1e3)
                ),
                excess: f_number / limit - 1.0,
            });
        }
        if over(zone) {
            misses.push(Violation {
                constraint: "viewing_zone_near",
                requirement: "a viewing zone containing the eye (eq. 8)".into(),
                detail: format!(
                    "at {:.0} nm the near side for a {} mm wide SLM of {} um pitch exists only \
                     for d_F >= {} mm, beyond {limit_text}",
                    zone_l * 1e9,
                    format::message(width * 1e3),
                    format::message(pitch_um),
                    format::message(zone * 1e3)
                ),
                excess: zone / limit - 1.0,
            });
        }
        if self.pitch_bound
            && let Some((w_bar, l)) = self.pitch_bound_width(pitch)
            && width > w_bar
        {
            misses.push(Violation {
                constraint: "pitch_bound",
                requirement: "a pitch-bound design (w_s <= w̄_s, eq. 31)".into(),
                detail: format!(
                    "a {} mm wide SLM exceeds w̄_s = {} mm at {:.0} nm for a {} um pitch",
                    format::message(width * 1e3),
                    format::message(w_bar * 1e3),
                    l * 1e9,
                    format::message(pitch_um)
                ),
                excess: width / w_bar - 1.0,
            });
        }
        if !misses.is_empty() {
            return Err(misses);
        }
        let d_min = lo.max(eye_box).max(f_number).max(zone).min(limit);
        Ok((d_min, limit))
    }

    /// W(Δp): the widest SLM of this pitch that the focal-length limit, the f-number, the
    /// viewing zone and (if required) the pitch-bound regime allow, capped by `range`.
    /// Nondecreasing in the pitch.
    pub(crate) fn width_upper(&self, pitch: f64, range: &Span) -> f64 {
        let Some((limit, _)) = self.focal_limit(pitch) else {
            return range.hi;
        };
        let d = &self.base_design;
        let mut w = range.hi.min(limit / d.f_number_min);
        for &l in &d.wavelengths_m {
            let zone = 2.0 * limit * (1.0 - optics::sin_max_deflection(l, pitch)).asin().tan();
            w = w.min(zone);
        }
        if self.pitch_bound
            && let Some((w_bar, _)) = self.pitch_bound_width(pitch)
        {
            w = w.min(w_bar);
        }
        w
    }
}
