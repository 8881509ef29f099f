//! The constraints of a problem, checked on a model report: which hold, by how much, which are
//! active; and the error that says no design satisfies them.

use crate::display::metrics::{Regime, ZoneStatus};
use crate::display::{Design, EffectiveSlm, Report, optics};
use crate::format;

use super::{Focal, Problem, Span};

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

/// A constraint as measured, before its slack and verdict are worked out.
struct Check {
    key: &'static str,
    requirement: String,
    value: f64,
    bound: f64,
    limit: Limit,
    unit: &'static str,
    /// Slack that still counts as active, besides the relative tolerance (a pixel for a width
    /// that moves in whole pixels).
    active_tol: f64,
    /// The model's verdict, where it gives one; otherwise the slack decides.
    verdict: Option<bool>,
    note: Option<String>,
}

impl Check {
    fn status(self) -> ConstraintStatus {
        let Check {
            key,
            requirement,
            value,
            bound,
            limit,
            unit,
            active_tol,
            verdict,
            note,
        } = self;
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
        ConstraintStatus {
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
        }
    }
}

/// Every constraint of the problem at one evaluated design.
pub(crate) fn statuses(
    problem: &Problem,
    design: &Design,
    report: &Report,
) -> Vec<ConstraintStatus> {
    let eff = design.effective_slm();
    let pixel_mm = design.pitch_m * 1e3;
    let width_tol = if problem.width_is_continuous() {
        pixel_mm
    } else {
        0.0
    };
    let mut checks = Vec::new();
    checks.extend(eye_box(report));
    checks.extend(f_number(report));
    if let Some(d_f) = eff.focal_length_m {
        checks.extend(viewing_zone(design, &eff, d_f, report));
    }
    if problem.pitch_bound {
        checks.push(pitch_bound(&eff, report, width_tol));
    }
    checks.extend(
        ranges(problem, design, report, width_tol)
            .into_iter()
            .flat_map(Bounded::checks),
    );
    checks.into_iter().map(Check::status).collect()
}

/// Whether the model lists `requirement` among the unmet ones.
fn unmet(report: &Report, requirement: &str) -> bool {
    report.unmet.iter().any(|u| u.requirement == requirement)
}

/// Eye box at every wavelength: the smallest.
fn eye_box(report: &Report) -> Option<Check> {
    let required = report.eye_box_required_mm;
    let (eye_box, nm) = report
        .per_wavelength
        .iter()
        .filter_map(|m| m.eye_box_mm.map(|e| (e, m.wavelength_nm)))
        .min_by(|a, b| a.0.total_cmp(&b.0))?;
    Some(Check {
        key: "eye_box",
        requirement: format!(
            "eye box >= {} mm at every wavelength",
            format::message(required)
        ),
        value: eye_box,
        bound: required,
        limit: Limit::AtLeast,
        unit: "mm",
        active_tol: 0.0,
        verdict: Some(!unmet(report, "eye_box")),
        note: Some(format!("smallest at {nm} nm")),
    })
}

/// The f-number limit of the optics.
fn f_number(report: &Report) -> Option<Check> {
    Some(Check {
        key: "f_number",
        requirement: format!("f/# >= {}", format::message(report.f_number_min)),
        value: report.first.f_number?,
        bound: report.f_number_min,
        limit: Limit::AtLeast,
        unit: "",
        active_tol: 0.0,
        verdict: Some(!unmet(report, "f_number")),
        note: None,
    })
}

/// Under a wave converging at `d_f` (metres): the viewing zone's near side exists at every
/// wavelength, and then the eye, at the focus, is inside the zone.
fn viewing_zone(design: &Design, eff: &EffectiveSlm, d_f: f64, report: &Report) -> Vec<Check> {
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
    let mut checks = vec![Check {
        key: "viewing_zone_near",
        requirement: "viewing zone's near side exists (eq. 8 asin argument <= 1)".into(),
        value: arg,
        bound: 1.0,
        limit: Limit::AtMost,
        unit: "",
        active_tol: 0.0,
        verdict: Some(!undefined),
        note: Some(format!("largest at {:.0} nm", nm)),
    }];
    if !undefined {
        checks.push(eye_in_viewing_zone(d_f * 1e3, report));
    }
    checks
}

/// The eye at `eye_mm` from the SLM lies between the near and far sides at every wavelength;
/// the value is the distance to the nearer side.
fn eye_in_viewing_zone(eye_mm: f64, report: &Report) -> Check {
    let mut slack = f64::INFINITY;
    let mut inside = true;
    for m in &report.per_wavelength {
        let near = m.viewing_zone_near_mm.unwrap_or(0.0);
        slack = slack.min(eye_mm - near);
        inside &= near <= eye_mm;
        if let Some(far) = m.viewing_zone_far_mm {
            slack = slack.min(far - eye_mm);
            inside &= eye_mm <= far;
        }
    }
    Check {
        key: "eye_in_viewing_zone",
        requirement: "eye (at the focus) inside the viewing zone (eq. 8)".into(),
        value: slack,
        bound: 0.0,
        limit: Limit::AtLeast,
        unit: "mm",
        active_tol: 0.0,
        verdict: Some(inside),
        note: Some("distance to the nearer side".into()),
    }
}

/// w_s ≤ w̄_s (eq. 31) at every wavelength, against the smallest w̄_s.
fn pitch_bound(eff: &EffectiveSlm, report: &Report, width_tol: f64) -> Check {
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
    Check {
        key: "pitch_bound",
        requirement: "pitch-bound: w_s <= w̄_s (eq. 31) at every wavelength".into(),
        value: w,
        bound,
        limit: Limit::AtMost,
        unit: "mm",
        active_tol: width_tol,
        verdict: Some(pitch),
        note: bound
            .is_finite()
            .then(|| format!("w̄_s smallest at {nm} nm")),
    }
}

/// A quantity the problem keeps within a range as written: a constraint at each end.
struct Bounded {
    /// Keys of the lower and upper constraint.
    keys: [&'static str; 2],
    /// The quantity in words.
    what: &'static str,
    value: f64,
    /// Lower and upper end, in `unit`.
    ends: [f64; 2],
    unit: &'static str,
    active_tol: f64,
}

impl Bounded {
    fn checks(self) -> [Check; 2] {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let [lo, hi] = self.ends;
        let check = |key, sign, bound, limit| Check {
            key,
            requirement: format!("{} {sign} {bound}{unit}", self.what),
            value: self.value,
            bound,
            limit,
            unit: self.unit,
            active_tol: self.active_tol,
            verdict: None,
            note: None,
        };
        [
            check(self.keys[0], ">=", lo, Limit::AtLeast),
            check(self.keys[1], "<=", hi, Limit::AtMost),
        ]
    }
}

/// The ranges the problem searches or filters: focal length, pitch, SLM width, hogels along x.
fn ranges(problem: &Problem, design: &Design, report: &Report, width_tol: f64) -> Vec<Bounded> {
    let range = |keys, what, value, ends, unit| Bounded {
        keys,
        what,
        value,
        ends,
        unit,
        active_tol: 0.0,
    };
    let user = |r: Span| [r.lo_user, r.hi_user];
    let focal = match problem.focal {
        Focal::Range(r) => report.first.focal_length_mm.map(|f| {
            let keys = ["focal_length_min", "focal_length_max"];
            range(keys, "focal length", f, user(r), "mm")
        }),
        _ => None,
    };
    let pitch = problem.pitch_range.map(|r| {
        let keys = ["pitch_min", "pitch_max"];
        range(keys, "pitch", design.pitch_m * 1e6, user(r), "um")
    });
    let width = problem.width_range.map(|r| {
        let width_mm = (design.panel.x as f64 * design.tiles.x as f64) * design.pitch_m * 1e3;
        Bounded {
            active_tol: width_tol,
            ..range(
                ["width_min", "width_max"],
                "SLM width",
                width_mm,
                user(r),
                "mm",
            )
        }
    });
    let hogels = problem.hogels_range.map(|[lo, hi]| {
        let keys = ["hogels_min", "hogels_max"];
        let ends = [f64::from(lo), f64::from(hi)];
        range(keys, "hogels along x", design.hogels.x as f64, ends, "")
    });
    [focal, pitch, width, hogels]
        .into_iter()
        .flatten()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_with_four_significant_digits() {
        assert_eq!(format::message(751.4567), "751.5");
        assert_eq!(format::message(0.0123456), "0.01235");
        assert_eq!(format::message(20.0), "20");
        assert_eq!(format::message(1234.0), "1234");
        assert_eq!(format::message(1.5e9), "1.500e9");
        assert_eq!(format::message(f64::INFINITY), "unbounded");
    }
}
