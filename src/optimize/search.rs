//! The search: the focal length per SLM (Brent), the SLM over a catalogue (enumerated) or over
//! its pitch and width (Brent or Nelder–Mead on the re-parametrised feasible region), the
//! hogels per SLM (enumerated). See the module documentation of [`super`] for the reasoning.

use std::cell::{Cell, RefCell};
use std::collections::HashMap;

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;

use crate::display::design::Grid;
use crate::display::{Design, DesignSpec, Report, evaluate, optics};
use crate::format;

use super::constraints::{ConstraintStatus, Infeasible, Violation, statuses};
use super::{Focal, Objective, Problem, Sense, Slm, SlmSpace, Span};

/// Cost of a point that violates a constraint (the solvers minimize).
pub(crate) const PENALTY: f64 = 1e100;

/// Scan points inside a focal-length interval before Brent.
const SCAN_FOCAL: usize = 8;
/// Scan points inside the unit interval of one re-parametrised SLM variable before Brent.
const SCAN_UNIT: usize = 15;
/// Grid intervals per side of the unit square before Nelder–Mead.
const GRID_SQUARE: usize = 8;
/// Samples of the pitch when looking for its feasible intervals.
const PITCH_SCAN: usize = 65;
/// How far (pixels) to walk from a rounded width to find one the hogel range divides.
const MAX_WALK: u32 = 2000;

/// A design the model evaluated and every constraint accepts.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The catalogue name of its SLM, if it came from the catalogue.
    pub slm_name: Option<String>,
    /// The design as written: `holodesign model --design` on its TOML reproduces `report`.
    pub spec: DesignSpec,
    /// The validated design.
    pub design: Design,
    /// The model's report.
    pub report: Report,
    /// The objective's value (in [`Objective::unit`]).
    pub value: f64,
    /// Every constraint of the problem at this design.
    pub constraints: Vec<ConstraintStatus>,
}

impl Candidate {
    /// The design file (TOML) that reproduces this candidate.
    pub fn toml(&self) -> String {
        toml::to_string(&self.spec).expect("a design spec serializes to TOML")
    }
}

/// The optimum of the continuous relaxation, before the width is rounded to whole pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousOptimum {
    /// Pitch, metres.
    pub pitch_m: f64,
    /// SLM width, metres (not a whole number of pixels in general).
    pub width_m: f64,
    /// Focal length, metres.
    pub focal_length_m: f64,
    /// The objective there.
    pub value: f64,
}

/// The best design found.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// What was optimized.
    pub objective: Objective,
    /// The best design, with whole pixels.
    pub best: Candidate,
    /// The relaxed optimum, when the width or pitch was searched with a closed-form objective.
    pub continuous: Option<ContinuousOptimum>,
    /// Model evaluations spent.
    pub evaluations: u64,
}

impl Solution {
    /// The constraints active at the optimum.
    pub fn active(&self) -> impl Iterator<Item = &ConstraintStatus> {
        self.best.constraints.iter().filter(|c| c.active)
    }
}

/// Solve a problem: the best design found, or the constraint(s) no design satisfies.
pub fn solve(problem: &Problem) -> Result<Solution, Infeasible> {
    let searcher = Searcher::new(problem);
    let (best, continuous) = match problem.slm_space() {
        SlmSpace::Base => {
            let best = searcher
                .solve_fixed(&problem.base_slm)
                .map_err(|violations| Infeasible {
                    violations,
                    context: String::new(),
                })?;
            (best, None)
        }
        SlmSpace::Catalogue(list) => (searcher.solve_catalogue(list)?, None),
        SlmSpace::Continuous => searcher.solve_continuous()?,
    };
    Ok(Solution {
        objective: problem.objective(),
        best,
        continuous,
        evaluations: searcher.evaluations.get(),
    })
}

type SlmKey = (u64, u32, u32, u32, u32);

fn slm_key(slm: &Slm) -> SlmKey {
    (
        slm.pitch_um.to_bits(),
        slm.panel.x,
        slm.panel.y,
        slm.tiles.x,
        slm.tiles.y,
    )
}

/// One search: the problem, an evaluation counter and the best design per SLM.
pub(crate) struct Searcher<'a> {
    pub(crate) problem: &'a Problem,
    evaluations: Cell<u64>,
    cache: RefCell<HashMap<SlmKey, Result<Candidate, Vec<Violation>>>>,
}

impl<'a> Searcher<'a> {
    pub(crate) fn new(problem: &'a Problem) -> Self {
        Searcher {
            problem,
            evaluations: Cell::new(0),
            cache: RefCell::new(HashMap::new()),
        }
    }

    /// Evaluate one design with the model and check every constraint.
    pub(crate) fn evaluate(
        &self,
        slm: &Slm,
        focal_length_m: Option<f64>,
        hogels: Option<Grid>,
    ) -> Result<Candidate, Vec<Violation>> {
        self.evaluations.set(self.evaluations.get() + 1);
        let mut spec = self.problem.candidate_spec(slm, focal_length_m, hogels);
        let design = Design::from_spec(&spec).map_err(|e| {
            vec![Violation {
                constraint: "design",
                requirement: "a design the model accepts".into(),
                detail: format!("{}: {e}", describe_slm(slm)),
                excess: f64::INFINITY,
            }]
        })?;
        let report = evaluate(&design);
        let constraints = statuses(self.problem, &design, &report);
        let failed: Vec<Violation> = constraints
            .iter()
            .filter(|s| !s.satisfied)
            .map(Violation::from_status)
            .collect();
        if !failed.is_empty() {
            return Err(failed);
        }
        let objective = self.problem.objective();
        let value = objective.value(&report).ok_or_else(|| {
            vec![Violation {
                constraint: "objective",
                requirement: format!("a design with a value of {}", objective.key()),
                detail: format!("{} has no {}", describe_slm(slm), objective.key()),
                excess: f64::INFINITY,
            }]
        })?;
        // Write the grid the model used, so that the file does not depend on its default.
        spec.hogels = Some(format!("{}x{}", design.hogels.x, design.hogels.y));
        Ok(Candidate {
            slm_name: slm.name.clone(),
            spec,
            design,
            report,
            value,
            constraints,
        })
    }

    fn cost(&self, c: &Result<Candidate, Vec<Violation>>) -> f64 {
        match c {
            Ok(c) => self.problem.objective().cost(c.value),
            Err(_) => PENALTY,
        }
    }

    /// The best design on one SLM: hogels enumerated, d_F by Brent. Cached per SLM.
    pub(crate) fn solve_fixed(&self, slm: &Slm) -> Result<Candidate, Vec<Violation>> {
        let key = slm_key(slm);
        if let Some(r) = self.cache.borrow().get(&key) {
            return r.clone();
        }
        let r = self.solve_fixed_uncached(slm);
        self.cache.borrow_mut().insert(key, r.clone());
        r
    }

    fn solve_fixed_uncached(&self, slm: &Slm) -> Result<Candidate, Vec<Violation>> {
        let p = self.problem;
        let mut options = p.hogel_options(slm).map_err(|v| vec![v])?;
        if !p.objective().depends_on_hogels() {
            options.truncate(1);
        }
        // The closed-form bounds say first, and in words, when no focal length works.
        let interval = if p.closed_form() {
            Some(p.focal_interval(slm.pitch_m(), slm.width_m())?)
        } else {
            None
        };
        let mut best = Best::new(p.objective());
        for hogels in options {
            best.consider(match (p.focal, interval) {
                (Focal::Range(_), Some((lo, hi))) => self.solve_focal(slm, hogels, lo, hi),
                _ => self.evaluate(slm, None, hogels),
            });
        }
        best.finish()
    }

    /// d_F in [lo, hi] for one SLM and hogel grid.
    fn solve_focal(
        &self,
        slm: &Slm,
        hogels: Option<Grid>,
        lo: f64,
        hi: f64,
    ) -> Result<Candidate, Vec<Violation>> {
        // At the ends constraints are active; the model's check exactly there can fall on the
        // wrong side by a rounding error in the unit conversions, so step inward if needed.
        let lo = self.feasible_end(slm, hogels, lo, hi)?;
        let hi = if hi > lo {
            self.feasible_end(slm, hogels, hi, lo).unwrap_or(lo)
        } else {
            lo
        };
        let cost = |d: f64| self.cost(&self.evaluate(slm, Some(d), hogels));
        let (d, _) = minimize_1d(&cost, lo, hi, SCAN_FOCAL, Spacing::Log);
        self.evaluate(slm, Some(d), hogels)
    }

    /// `end`, or the nearest point toward `other` that the model accepts (steps of 1e-15 to
    /// 1e-5 relative).
    fn feasible_end(
        &self,
        slm: &Slm,
        hogels: Option<Grid>,
        end: f64,
        other: f64,
    ) -> Result<f64, Vec<Violation>> {
        let mut first = None;
        for k in 0..=10 {
            let step = end.abs() * 1e-15 * 10f64.powi(k);
            let x = if k == 0 {
                end
            } else if other > end {
                (end + step).min(other)
            } else {
                (end - step).max(other)
            };
            match self.evaluate(slm, Some(x), hogels) {
                Ok(_) => return Ok(x),
                Err(v) => {
                    first.get_or_insert(v);
                }
            }
        }
        Err(first.unwrap_or_default())
    }

    fn solve_catalogue(&self, list: &[Slm]) -> Result<Candidate, Infeasible> {
        let p = self.problem;
        let objective = p.objective();
        let mut best: Option<Candidate> = None;
        let mut misses = Vec::new();
        for slm in list {
            let name = slm.name.as_deref().unwrap_or("?");
            if let Some(miss) = self.outside_ranges(slm) {
                misses.push(miss);
                continue;
            }
            match self.solve_fixed(slm) {
                Ok(c) => {
                    if best
                        .as_ref()
                        .is_none_or(|b| objective.cost(c.value) < objective.cost(b.value))
                    {
                        best = Some(c);
                    }
                }
                Err(v) => misses.extend(v.into_iter().map(|mut v| {
                    v.detail = format!("{name}: {}", v.detail);
                    v
                })),
            }
        }
        best.ok_or(Infeasible {
            violations: misses,
            context: "with any SLM of the catalogue".into(),
        })
    }

    /// Whether a catalogue SLM lies outside the pitch or width range.
    fn outside_ranges(&self, slm: &Slm) -> Option<Violation> {
        let p = self.problem;
        let name = slm.name.as_deref().unwrap_or("?");
        if let Some(r) = p.pitch_range
            && !(r.lo_user..=r.hi_user).contains(&slm.pitch_um)
        {
            return Some(Violation {
                constraint: "pitch_range",
                requirement: format!("a pitch within {}-{} um", r.lo_user, r.hi_user),
                detail: format!("{name}: {} um", slm.pitch_um),
                excess: 1.0,
            });
        }
        if let Some(r) = p.width_range {
            let w = slm.width_m();
            if w < r.lo * (1.0 - 1e-9) || w > r.hi * (1.0 + 1e-9) {
                return Some(Violation {
                    constraint: "width_range",
                    requirement: format!("an SLM width within {}-{} mm", r.lo_user, r.hi_user),
                    detail: format!("{name}: {} mm", format::message(w * 1e3)),
                    excess: 1.0,
                });
            }
        }
        None
    }

    /// The pitch span searched (one point when only the width is).
    pub(crate) fn pitch_span(&self) -> Span {
        self.problem.pitch_range.unwrap_or_else(|| {
            let s = &self.problem.base_slm;
            Span {
                lo: s.pitch_m(),
                hi: s.pitch_m(),
                lo_user: s.pitch_um,
                hi_user: s.pitch_um,
                scale: 1e-6,
            }
        })
    }

    /// Whether some width is feasible at this pitch (closed form).
    fn pitch_feasible(&self, pitch: f64) -> Result<(), Vec<Violation>> {
        let width = match self.problem.width_range {
            Some(r) => r.lo,
            None => self.problem.base_slm.pixels().x as f64 * pitch,
        };
        self.problem.focal_interval(pitch, width).map(|_| ())
    }

    /// The intervals of feasible pitches: all of the range without closed-form bounds;
    /// otherwise a log-spaced scan, each run of feasible samples extended to its boundary by
    /// bisection.
    pub(crate) fn pitch_intervals(&self) -> Result<Vec<(f64, f64)>, Infeasible> {
        let r = self.pitch_span();
        let context = if r.lo < r.hi {
            format!("with any pitch in {}-{} um", r.lo_user, r.hi_user)
        } else {
            String::new()
        };
        if !self.problem.closed_form() {
            return Ok(vec![(r.lo, r.hi)]);
        }
        if r.lo == r.hi {
            return self
                .pitch_feasible(r.lo)
                .map(|_| vec![(r.lo, r.lo)])
                .map_err(|violations| Infeasible {
                    violations,
                    context,
                });
        }
        let xs: Vec<f64> = (0..PITCH_SCAN)
            .map(|i| geo(r.lo, r.hi, i as f64 / (PITCH_SCAN - 1) as f64))
            .collect();
        let results: Vec<Result<(), Vec<Violation>>> =
            xs.iter().map(|&p| self.pitch_feasible(p)).collect();
        if results.iter().all(Result::is_err) {
            return Err(Infeasible {
                violations: nearest_misses(results.into_iter().filter_map(Result::err).collect()),
                context,
            });
        }
        let ok: Vec<bool> = results.iter().map(Result::is_ok).collect();
        let edge = |good: f64, bad: f64| -> f64 {
            let (mut good, mut bad) = (good, bad);
            for _ in 0..60 {
                let mid = (good * bad).sqrt();
                if self.pitch_feasible(mid).is_ok() {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
            good
        };
        let mut intervals = Vec::new();
        let mut i = 0;
        while i < xs.len() {
            if !ok[i] {
                i += 1;
                continue;
            }
            let start = i;
            while i + 1 < xs.len() && ok[i + 1] {
                i += 1;
            }
            let a = if start == 0 {
                xs[0]
            } else {
                edge(xs[start], xs[start - 1])
            };
            let b = if i + 1 == xs.len() {
                xs[i]
            } else {
                edge(xs[i], xs[i + 1])
            };
            intervals.push((a, b));
            i += 1;
        }
        Ok(intervals)
    }

    /// The point (pitch, width) of the unit coordinates (u, t) in pitch interval `k`.
    pub(crate) fn point(&self, interval: (f64, f64), u: f64, t: f64) -> (f64, f64) {
        let p = geo(interval.0, interval.1, u);
        let w = match self.problem.width_range {
            Some(r) => {
                let top = if self.problem.closed_form() {
                    self.problem.width_upper(p, &r).max(r.lo)
                } else {
                    r.hi
                };
                geo(r.lo, top, t)
            }
            None => self.problem.base_slm.pixels().x as f64 * p,
        };
        (p, w)
    }

    /// Whether the relaxed objective has a closed form (FoV, eye relief, width).
    fn relaxed_closed_form(&self) -> bool {
        self.problem.closed_form()
            && matches!(
                self.problem.objective(),
                Objective::Fov | Objective::EyeRelief | Objective::Width
            )
    }

    /// The relaxed cost of an SLM (pitch, width) and the d_F that attains it: closed form
    /// with a real-valued width where the model gives one, else the model at the nearest whole
    /// pixel count.
    fn relaxed(&self, pitch: f64, width: f64) -> (f64, Option<f64>) {
        let objective = self.problem.objective();
        if self.relaxed_closed_form() {
            let Ok((lo, hi)) = self.problem.focal_interval(pitch, width) else {
                return (PENALTY, None);
            };
            let value = |d: f64| match objective {
                Objective::Fov => optics::subtended_angle(width, d).to_degrees(),
                Objective::EyeRelief => d * 1e3,
                _ => width * 1e3,
            };
            let cost = |d: f64| objective.cost(value(d));
            let (d, c) = minimize_1d(&cost, lo, hi, SCAN_FOCAL, Spacing::Log);
            return (c, Some(d));
        }
        let slm = self.realisations(pitch, width, true).into_iter().next();
        match slm.map(|s| self.solve_fixed(&s)) {
            Some(r) => (self.cost(&r), None),
            None => (PENALTY, None),
        }
    }

    /// An SLM of this pitch with `nx` pixels across (height by the base aspect ratio).
    fn panel_of(&self, pitch: f64, nx: u32) -> Slm {
        let base = self.problem.base_slm.pixels();
        let ny = ((nx as f64) * base.y as f64 / base.x as f64)
            .round()
            .max(1.0);
        Slm {
            name: None,
            pitch_um: self.pitch_span().user(pitch),
            panel: Grid {
                x: nx,
                y: ny.min(u32::MAX as f64) as u32,
            },
            tiles: Grid { x: 1, y: 1 },
        }
    }

    /// The whole-pixel SLMs nearest (pitch, width): the pixel count rounded down and up, or
    /// only the nearest.
    pub(crate) fn realisations(&self, pitch: f64, width: f64, nearest_only: bool) -> Vec<Slm> {
        if self.problem.width_range.is_none() {
            let base = &self.problem.base_slm;
            return vec![Slm {
                name: None,
                pitch_um: self.pitch_span().user(pitch),
                panel: base.panel,
                tiles: base.tiles,
            }];
        }
        let n = width / pitch;
        let near = n.round();
        let counts: Vec<f64> = if nearest_only || (n - near).abs() <= 1e-9 * n {
            vec![near]
        } else {
            vec![n.floor(), n.ceil()]
        };
        counts
            .into_iter()
            .filter(|&c| c >= 1.0)
            .map(|c| self.panel_of(pitch, c.min(u32::MAX as f64) as u32))
            .collect()
    }

    /// The best whole-pixel design at the relaxed optimum (pitch, width).
    fn realise(&self, pitch: f64, width: f64) -> Result<Candidate, Vec<Violation>> {
        let mut best = Best::new(self.problem.objective());
        for slm in self.realisations(pitch, width, false) {
            best.consider(self.solve_fixed(&slm));
        }
        if !best.found()
            && self.problem.width_range.is_some()
            && self.problem.hogels_range.is_some()
        {
            // The pixel count must have a divisor in the hogel range: walk outward from it.
            let n0 = (width / pitch).floor().max(1.0) as u32;
            'walk: for k in 1..=MAX_WALK {
                for n in [n0.checked_sub(k), n0.checked_add(k)].into_iter().flatten() {
                    if n == 0 {
                        continue;
                    }
                    best.consider(self.solve_fixed(&self.panel_of(pitch, n)));
                    if best.found() {
                        break 'walk;
                    }
                }
            }
        }
        best.finish()
    }

    fn solve_continuous(&self) -> Result<(Candidate, Option<ContinuousOptimum>), Infeasible> {
        let intervals = self.pitch_intervals()?;
        let width_free = self.problem.width_range.is_some();
        let mut best: Option<(f64, f64, f64)> = None; // (cost, pitch, width)
        for &interval in &intervals {
            let pitch_free = interval.1 > interval.0;
            let f = |u: f64, t: f64| {
                let (p, w) = self.point(interval, u, t);
                self.relaxed(p, w).0
            };
            let ((u, t), c) = match (pitch_free, width_free) {
                (true, true) => minimize_square(&f),
                (true, false) => {
                    let (u, c) = minimize_1d(&|u| f(u, 0.0), 0.0, 1.0, SCAN_UNIT, Spacing::Linear);
                    ((u, 0.0), c)
                }
                (false, true) => {
                    let (t, c) = minimize_1d(&|t| f(0.0, t), 0.0, 1.0, SCAN_UNIT, Spacing::Linear);
                    ((0.0, t), c)
                }
                (false, false) => ((0.0, 0.0), f(0.0, 0.0)),
            };
            let (p, w) = self.point(interval, u, t);
            if best.is_none_or(|b| c < b.0) {
                best = Some((c, p, w));
            }
        }
        let Some((cost, pitch, width)) = best.filter(|b| b.0 < PENALTY) else {
            return Err(self.diagnose_region(&intervals));
        };
        let continuous = if self.relaxed_closed_form() {
            let (_, d) = self.relaxed(pitch, width);
            d.map(|d| ContinuousOptimum {
                pitch_m: pitch,
                width_m: width,
                focal_length_m: d,
                value: match self.problem.objective().sense() {
                    Sense::Maximize => -cost,
                    Sense::Minimize => cost,
                },
            })
        } else {
            None
        };
        let best = self
            .realise(pitch, width)
            .map_err(|violations| Infeasible {
                violations,
                context: "with the SLM's width in whole pixels".into(),
            })?;
        Ok((best, continuous))
    }

    /// Why no point of the region was feasible: the nearest misses over a grid of it.
    fn diagnose_region(&self, intervals: &[(f64, f64)]) -> Infeasible {
        let mut misses = Vec::new();
        for &interval in intervals {
            for i in 0..=4 {
                for j in 0..=4 {
                    let (p, w) = self.point(interval, i as f64 / 4.0, j as f64 / 4.0);
                    for slm in self.realisations(p, w, true) {
                        if let Err(v) = self.solve_fixed(&slm) {
                            misses.push(v);
                        }
                    }
                }
            }
        }
        Infeasible {
            violations: nearest_misses(misses),
            context: "within the pitch and width ranges".into(),
        }
    }
}

/// The best feasible candidate seen so far (ties keep the first), and the first miss.
struct Best {
    objective: Objective,
    best: Option<Candidate>,
    first_miss: Option<Vec<Violation>>,
}

impl Best {
    fn new(objective: Objective) -> Self {
        Best {
            objective,
            best: None,
            first_miss: None,
        }
    }

    fn consider(&mut self, r: Result<Candidate, Vec<Violation>>) {
        match r {
            Ok(c) => {
                let o = self.objective;
                if self
                    .best
                    .as_ref()
                    .is_none_or(|b| o.cost(c.value) < o.cost(b.value))
                {
                    self.best = Some(c);
                }
            }
            Err(v) => {
                self.first_miss.get_or_insert(v);
            }
        }
    }

    fn found(&self) -> bool {
        self.best.is_some()
    }

    fn finish(self) -> Result<Candidate, Vec<Violation>> {
        self.best.ok_or_else(|| self.first_miss.unwrap_or_default())
    }
}

/// The constraints missed at every sample (their nearest miss each), or, when none is missed
/// everywhere, the nearest miss of each constraint: no sample satisfies them together.
fn nearest_misses(samples: Vec<Vec<Violation>>) -> Vec<Violation> {
    let n = samples.len();
    let mut keys: Vec<&'static str> = Vec::new();
    let mut count: HashMap<&'static str, usize> = HashMap::new();
    let mut nearest: HashMap<&'static str, Violation> = HashMap::new();
    for sample in samples {
        let mut seen = Vec::new();
        for v in sample {
            if !keys.contains(&v.constraint) {
                keys.push(v.constraint);
            }
            if !seen.contains(&v.constraint) {
                seen.push(v.constraint);
                *count.entry(v.constraint).or_default() += 1;
            }
            match nearest.get(v.constraint) {
                Some(old) if old.excess <= v.excess => {}
                _ => {
                    nearest.insert(v.constraint, v);
                }
            }
        }
    }
    let everywhere: Vec<&'static str> = keys.iter().copied().filter(|k| count[k] == n).collect();
    let chosen = if everywhere.is_empty() {
        keys
    } else {
        everywhere
    };
    chosen
        .into_iter()
        .filter_map(|k| nearest.remove(k))
        .collect()
}

fn tiles_text(t: Grid) -> String {
    if t == (Grid { x: 1, y: 1 }) {
        String::new()
    } else {
        format!(", {}x{} tiles", t.x, t.y)
    }
}

fn describe_slm(slm: &Slm) -> String {
    format!(
        "{}{} um, {}x{} px{}",
        slm.name
            .as_deref()
            .map(|n| format!("{n}: "))
            .unwrap_or_default(),
        format::message(slm.pitch_um),
        slm.panel.x,
        slm.panel.y,
        tiles_text(slm.tiles)
    )
}

/// a·(b/a)^u, exactly a at u ≤ 0 and b at u ≥ 1.
pub(crate) fn geo(a: f64, b: f64, u: f64) -> f64 {
    if u <= 0.0 {
        a
    } else if u >= 1.0 {
        b
    } else {
        a * (b / a).powf(u)
    }
}

/// How scan points are spaced.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Spacing {
    Linear,
    Log,
}

struct Scalar<'f>(&'f dyn Fn(f64) -> f64);

impl CostFunction for Scalar<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, ArgminError> {
        Ok((self.0)(*x))
    }
}

struct Pair<'f>(&'f dyn Fn(f64, f64) -> f64);

impl CostFunction for Pair<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok((self.0)(x[0], x[1]))
    }
}

/// Minimize `f` on [lo, hi]: `scan` interior points and both ends, then Brent (argmin
/// `BrentOpt`) in the bracket around the best of them. Ties keep the earlier point (nearer
/// `lo`); Brent's point replaces the scanned one only if it is better beyond rounding.
pub(crate) fn minimize_1d(
    f: &dyn Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    scan: usize,
    spacing: Spacing,
) -> (f64, f64) {
    if hi <= lo {
        return (lo, f(lo));
    }
    let n = scan + 2;
    let xs: Vec<f64> = (0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            match spacing {
                Spacing::Linear if i + 1 == n => hi,
                Spacing::Linear => lo + (hi - lo) * s,
                Spacing::Log => geo(lo, hi, s),
            }
        })
        .collect();
    let fs: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
    let mut i = 0;
    for k in 1..n {
        if fs[k] < fs[i] {
            i = k;
        }
    }
    let (mut x, mut fx) = (xs[i], fs[i]);
    let (a, b) = (xs[i.saturating_sub(1)], xs[(i + 1).min(n - 1)]);
    if fx < PENALTY
        && let Some((xb, fb)) = brent(f, a, b)
        && fb < fx - 1e-12 * fx.abs()
    {
        x = xb;
        fx = fb;
    }
    (x, fx)
}

fn brent(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> Option<(f64, f64)> {
    if b <= a {
        return None;
    }
    let solver = BrentOpt::new(a, b).set_tolerance(f64::EPSILON.sqrt(), 1e-15 * b.abs());
    let result = Executor::new(Scalar(f), solver)
        .configure(|s| s.max_iters(200))
        .run()
        .ok()?;
    let state = result.state();
    Some((*state.get_best_param()?, state.get_best_cost()))
}

/// Minimize `f` on the unit square: a grid with its corners, then Nelder–Mead (argmin
/// `NelderMead`) from the three best grid points, in coordinates (a, b) with u = sin²a,
/// t = sin²b so that the simplex is unconstrained and still reaches the edges.
pub(crate) fn minimize_square(f: &dyn Fn(f64, f64) -> f64) -> ((f64, f64), f64) {
    let mut grid = Vec::new();
    for i in 0..=GRID_SQUARE {
        for j in 0..=GRID_SQUARE {
            let (u, t) = (i as f64 / GRID_SQUARE as f64, j as f64 / GRID_SQUARE as f64);
            grid.push(((u, t), f(u, t)));
        }
    }
    let mut order: Vec<usize> = (0..grid.len()).collect();
    order.sort_by(|&a, &b| grid[a].1.total_cmp(&grid[b].1));
    let (mut best, mut best_cost) = grid[order[0]];
    if best_cost >= PENALTY {
        return (best, best_cost);
    }
    let g = |a: f64, b: f64| f(a.sin().powi(2), b.sin().powi(2));
    for &k in order.iter().take(3) {
        let ((u, t), c) = grid[k];
        if c >= PENALTY {
            break;
        }
        let start = [u.sqrt().asin(), t.sqrt().asin()];
        if let Some(([a, b], cost)) = nelder_mead(&g, start, 0.25)
            && cost < best_cost - 1e-12 * best_cost.abs()
        {
            best = (a.sin().powi(2), b.sin().powi(2));
            best_cost = cost;
        }
    }
    (best, best_cost)
}

fn nelder_mead(f: &dyn Fn(f64, f64) -> f64, start: [f64; 2], step: f64) -> Option<([f64; 2], f64)> {
    let [a, b] = start;
    let simplex = vec![vec![a, b], vec![a + step, b], vec![a, b + step]];
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-14).ok()?;
    let result = Executor::new(Pair(f), solver)
        .configure(|s| s.max_iters(400))
        .run()
        .ok()?;
    let state = result.state();
    let p = state.get_best_param()?;
    Some(([p[0], p[1]], state.get_best_cost()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_an_interior_minimum_and_the_scan_an_end() {
        let (x, _) = minimize_1d(&|x| (x - 0.3).powi(2), 0.0, 1.0, 8, Spacing::Linear);
        assert!((x - 0.3).abs() < 1e-7, "{x}");
        // A monotone cost: the end, exactly.
        let (x, fx) = minimize_1d(&|x| x.ln(), 2.0, 7.0, 8, Spacing::Log);
        assert_eq!(x, 2.0);
        assert_eq!(fx, 2f64.ln());
        let (x, _) = minimize_1d(&|x| -x, 2.0, 7.0, 8, Spacing::Log);
        assert_eq!(x, 7.0);
    }

    #[test]
    fn nelder_mead_on_the_square_finds_interior_and_corner_minima() {
        let ((u, t), _) = minimize_square(&|u, t| (u - 0.37).powi(2) + 2.0 * (t - 0.61).powi(2));
        assert!(
            (u - 0.37).abs() < 1e-5 && (t - 0.61).abs() < 1e-5,
            "{u} {t}"
        );
        let ((u, t), _) = minimize_square(&|u, t| u - t);
        assert_eq!((u, t), (0.0, 1.0));
    }
}
