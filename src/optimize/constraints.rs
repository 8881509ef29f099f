//! The constraints of a problem, checked on a model report: which hold, by how much, which are
//! active; and the error that says no design satisfies them.

use crate::display::metrics::{Regime, ZoneStatus};
use crate::display::{Design, Report, optics};
use crate::format;

use super::{Focal, Problem};

/// Which side of its bound a constraint keeps a value on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// value ≥ bound.
    AtLeast,
    /// value ≤ bound.
    AtMost,
}

/// One constraint at one design.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintStatus {
    /// A stable key: `eye_box`, `f_number`, `viewing_zone_near`, `eye_in_viewing_zone`,
    /// `pitch_bound`, `focal_length_min`, `focal_length_max`, `pitch_min`, `pitch_max`,
    /// `width_min`, `width_max`, `hogels_min`, `hogels_max`.
    pub key: &'static str,
    /// The requirement in words, with its bound.
    pub requirement: String,
    /// The design's value, in `unit`.
    pub value: f64,
    /// The bound, in `unit` (infinite when the model sets none, e.g. an unbounded w̄_s).
    pub bound: f64,
    /// Which side.
    pub limit: Limit,
    /// Unit of value, bound and slack.
    pub unit: &'static str,
    /// How far inside the bound the value is (negative: violated).
    pub slack: f64,
    /// Whether the constraint holds (the model's verdict where it gives one).
    pub satisfied: bool,
    /// Whether it holds with no slack to speak of: relative 1e-9, or one pixel for constraints
    /// on a width that moves in whole pixels.
    pub active: bool,
    /// Where it binds (the wavelength), when that is not obvious.
    pub note: Option<String>,
}

/// A constraint a candidate misses, in words.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Key of the constraint (as in [`ConstraintStatus::key`], or `design` for a candidate the
    /// model refuses, `hogels` for hogel counts that do not divide the SLM).
    pub constraint: &'static str,
    /// The requirement, e.g. "eye box >= 50 mm at every wavelength".
    pub requirement: String,
    /// Why this candidate misses it, with numbers.
    pub detail: String,
    /// How far it misses, relative (used to pick the nearest miss to report).
    pub excess: f64,
}

/// No design satisfies the constraints.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.message())]
pub struct Infeasible {
    /// The constraints missed, with the nearest miss of each.
    pub violations: Vec<Violation>,
    /// What was searched, e.g. "with any SLM of the catalogue".
    pub context: String,
}

impl Infeasible {
    /// The keys of the constraints no design satisfies.
    pub fn constraints(&self) -> Vec<&'static str> {
        let mut keys: Vec<&'static str> = self.violations.iter().map(|v| v.constraint).collect();
        keys.dedup();
        keys
    }

    /// "no design satisfies R1 and R2 (context): detail1; detail2".
    pub fn message(&self) -> String {
        let mut requirements: Vec<&str> = Vec::new();
        for v in &self.violations {
            if !requirements.contains(&v.requirement.as_str()) {
                requirements.push(&v.requirement);
            }
        }
        let together = if requirements.len() > 1 {
            " together"
        } else {
            ""
        };
        let details: Vec<&str> = self.violations.iter().map(|v| v.detail.as_str()).collect();
        format!(
            "no design satisfies {}{together}{}{}: {}",
            requirements.join(" and "),
            if self.context.is_empty() { "" } else { " " },
            self.context,
            details.join("; ")
        )
    }
}

impl Violation {
    /// The violation a failed status stands for.
    pub(crate) fn from_status(s: &ConstraintStatus) -> Violation {
        let scale = if s.bound.is_finite() && s.bound != 0.0 {
            s.bound.abs()
        } else {
            1.0
        };
        let unit = if s.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", s.unit)
        };
        Violation {
            constraint: s.key,
            requirement: s.requirement.clone(),
            detail: format!(
                "{} is {}{unit}, short by {}{unit}{}",
                s.key,
                format::message(s.value),
                format::message(-s.slack),
                s.note
                    .as_deref()
                    .map(|n| format!(" ({n})"))
                    .unwrap_or_default()
            ),
            excess: -s.slack / scale,
        }
    }
}

/// Relative tolerance for "satisfied" (rounding in unit conversions) and "active".
const REL_TOL: f64 = 1e-9;

struct Push<'a> {
    out: &'a mut Vec<ConstraintStatus>,
}

impl Push<'_> {
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        key: &'static str,
        requirement: String,
        value: f64,
        bound: f64,
        limit: Limit,
        unit: &'static str,
        active_tol: f64,
        verdict: Option<bool>,
        note: Option<String>,
    ) {
        let slack = match limit {
            Limit::AtLeast => value - bound,
            Limit::AtMost => bound - value,
        };
        let scale = if bound.is_finite() {
            bound.abs().max(value.abs())
        } else {
            value.abs()
        };
        let tol = REL_TOL * scale;
        let satisfied = verdict.unwrap_or(slack >= -tol);
        self.out.push(ConstraintStatus {
            key,
            requirement,
            value,
            bound,
            limit,
            unit,
            slack,
            satisfied,
            active: satisfied && slack <= tol.max(active_tol),
            note,
        });
    }
}

/// Every constraint of the problem at one evaluated design.
pub(crate) fn statuses(
    problem: &Problem,
    design: &Design,
    report: &Report,
) -> Vec<ConstraintStatus> {
    let mut out = Vec::new();
    let mut push = Push { out: &mut out };
    let eff = design
        .effective()
        .expect("a validated design has an effective SLM");
    let pixel_mm = design.pitch_m * 1e3;
    let width_tol = if problem.width_is_continuous() {
        pixel_mm
    } else {
        0.0
    };
    let required = report.eye_box_required_mm;

    // Eye box at every wavelength: the smallest.
    if let Some((eye_box, nm)) = report
        .per_wavelength
        .iter()
        .filter_map(|m| m.eye_box_mm.map(|e| (e, m.wavelength_nm)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
    {
        push.add(
            "eye_box",
            format!(
                "eye box >= {} mm at every wavelength",
                format::message(required)
            ),
            eye_box,
            required,
            Limit::AtLeast,
            "mm",
            0.0,
            Some(!report.unmet.iter().any(|u| u.requirement == "eye_box")),
            Some(format!("smallest at {nm} nm")),
        );
    }
    if let Some(f_number) = report.first.f_number {
        push.add(
            "f_number",
            format!("f/# >= {}", format::message(report.f_number_min)),
            f_number,
            report.f_number_min,
            Limit::AtLeast,
            "",
            0.0,
            Some(!report.unmet.iter().any(|u| u.requirement == "f_number")),
            None,
        );
    }
    if let Some(d_f) = eff.focal_length_m {
        // Eq. 8: the near side exists while sin(atan(w_s/2d_F)) + λ/2Δp ≤ 1.
        let w = eff.width_m();
        let sin_in = (w / (2.0 * d_f)).atan().sin();
        let (arg, nm) = design
            .wavelengths_m
            .iter()
            .map(|&l| (sin_in + optics::sin_max_deflection(l, eff.pitch_m), l * 1e9))
            .fold((f64::MIN, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        let undefined = report.per_wavelength.iter().any(|m| {
            m.viewing_zone_near_status == Some(ZoneStatus::Undefined)
                || m.viewing_zone_far_status == Some(ZoneStatus::Undefined)
        });
        push.add(
            "viewing_zone_near",
            "viewing zone's near side exists (eq. 8 asin argument <= 1)".into(),
            arg,
            1.0,
            Limit::AtMost,
            "",
            0.0,
            Some(!undefined),
            Some(format!("largest at {:.0} nm", nm)),
        );
        if !undefined {
            let eye = d_f * 1e3;
            let mut slack = f64::INFINITY;
            let mut inside = true;
            for m in &report.per_wavelength {
                let near = m.viewing_zone_near_mm.unwrap_or(0.0);
                slack = slack.min(eye - near);
                inside &= near <= eye;
                if let Some(far) = m.viewing_zone_far_mm {
                    slack = slack.min(far - eye);
                    inside &= eye <= far;
                }
            }
            push.add(
                "eye_in_viewing_zone",
                "eye (at the focus) inside the viewing zone (eq. 8)".into(),
                slack,
                0.0,
                Limit::AtLeast,
                "mm",
                0.0,
                Some(inside),
                Some("distance to the nearer side".into()),
            );
        }
    }
    if problem.pitch_bound {
        let w = eff.width_m() * 1e3;
        let (bound, nm) = report
            .per_wavelength
            .iter()
            .map(|m| {
                (
                    m.pitch_bound_width_mm.unwrap_or(f64::INFINITY),
                    m.wavelength_nm,
                )
            })
            .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
        let pitch = report
            .per_wavelength
            .iter()
            .all(|m| m.regime == Some(Regime::Pitch));
        push.add(
            "pitch_bound",
            "pitch-bound: w_s <= w̄_s (eq. 31) at every wavelength".into(),
            w,
            bound,
            Limit::AtMost,
            "mm",
            width_tol,
            Some(pitch),
            bound
                .is_finite()
                .then(|| format!("w̄_s smallest at {nm} nm")),
        );
    }
    if let Focal::Range(r) = problem.focal
        && let Some(f) = report.first.focal_length_mm
    {
        push.add(
            "focal_length_min",
            format!("focal length >= {} mm", r.lo_user),
            f,
            r.lo_user,
            Limit::AtLeast,
            "mm",
            0.0,
            None,
            None,
        );
        push.add(
            "focal_length_max",
            format!("focal length <= {} mm", r.hi_user),
            f,
            r.hi_user,
            Limit::AtMost,
            "mm",
            0.0,
            None,
            None,
        );
    }
    if let Some(r) = problem.pitch_range {
        let p = design.pitch_m * 1e6;
        push.add(
            "pitch_min",
            format!("pitch >= {} um", r.lo_user),
            p,
            r.lo_user,
            Limit::AtLeast,
            "um",
            0.0,
            None,
            None,
        );
        push.add(
            "pitch_max",
            format!("pitch <= {} um", r.hi_user),
            p,
            r.hi_user,
            Limit::AtMost,
            "um",
            0.0,
            None,
            None,
        );
    }
    if let Some(r) = problem.width_range {
        let w = (design.panel.x as f64 * design.tiles.x as f64) * design.pitch_m * 1e3;
        push.add(
            "width_min",
            format!("SLM width >= {} mm", r.lo_user),
            w,
            r.lo_user,
            Limit::AtLeast,
            "mm",
            width_tol,
            None,
            None,
        );
        push.add(
            "width_max",
            format!("SLM width <= {} mm", r.hi_user),
            w,
            r.hi_user,
            Limit::AtMost,
            "mm",
            width_tol,
            None,
            None,
        );
    }
    if let Some([lo, hi]) = problem.hogels_range {
        let h = design.hogels.x as f64;
        push.add(
            "hogels_min",
            format!("hogels along x >= {lo}"),
            h,
            lo as f64,
            Limit::AtLeast,
            "",
            0.0,
            None,
            None,
        );
        push.add(
            "hogels_max",
            format!("hogels along x <= {hi}"),
            h,
            hi as f64,
            Limit::AtMost,
            "",
            0.0,
            None,
            None,
        );
    }
    out
}
