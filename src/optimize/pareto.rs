//! The Pareto front between two objectives: the designs no other design beats on both.
//!
//! The front is sampled, not solved: whole-pixel designs spread over the feasible region (the
//! catalogue, or pitches and widths log-spaced over the feasible intervals; every hogel grid
//! when an objective depends on it; focal lengths log-spaced over each SLM's feasible interval),
//! plus the optimum of each objective alone from [`super::solve`], so that the front's two ends
//! are exact. The non-dominated ones are kept, sorted by the first objective from its best end.

use crate::display::InputError;

use super::constraints::Infeasible;
use super::search::{Candidate, Searcher, geo};
use super::{Focal, Objective, Problem, Slm, SlmSpace, solve};

/// One design on the front.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoPoint {
    /// The two objectives' values, in their units.
    pub values: [f64; 2],
    /// The design.
    pub candidate: Candidate,
}

/// The front between two objectives, as data (for a CSV file or a chart).
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoFront {
    /// The two objectives.
    pub axes: [Objective; 2],
    /// The non-dominated designs, best first by `axes[0]`.
    pub points: Vec<ParetoPoint>,
    /// Feasible designs sampled before the dominated ones were dropped.
    pub sampled: usize,
}

/// Why a front could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParetoError {
    /// An axis does not apply to the base design.
    #[error(transparent)]
    Input(#[from] InputError),
    /// No design satisfies the constraints.
    #[error(transparent)]
    Infeasible(#[from] Infeasible),
}

impl ParetoFront {
    /// Column names, with units: the two objectives, then the design.
    pub fn header(&self) -> Vec<String> {
        let mut h: Vec<String> = self.axes.iter().map(|a| a.key().to_string()).collect();
        h.extend(
            [
                "slm",
                "pitch_um",
                "resolution",
                "tiles",
                "width_mm",
                "focal_length_mm",
                "hogels",
            ]
            .map(String::from),
        );
        h
    }

    /// One row per point, as in [`Self::header`]. Numbers at full precision; an empty cell for
    /// a value that does not apply (no catalogue name, a plane wave's focal length).
    pub fn rows(&self) -> Vec<Vec<String>> {
        self.points
            .iter()
            .map(|p| {
                let d = &p.candidate.design;
                let r = &p.candidate.report;
                vec![
                    p.values[0].to_string(),
                    p.values[1].to_string(),
                    p.candidate.slm_name.clone().unwrap_or_default(),
                    p.candidate
                        .spec
                        .pitch_um
                        .unwrap_or(d.pitch_m * 1e6)
                        .to_string(),
                    format!("{}x{}", r.resolution[0], r.resolution[1]),
                    format!("{}x{}", d.tiles.x, d.tiles.y),
                    (r.resolution[0] as f64 * d.pitch_m * 1e3).to_string(),
                    r.first
                        .focal_length_mm
                        .map(|f| f.to_string())
                        .unwrap_or_default(),
                    format!("{}x{}", d.hogels.x, d.hogels.y),
                ]
            })
            .collect()
    }

    /// The front as CSV text.
    pub fn csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(self.header())
            .expect("writing to memory succeeds");
        for row in self.rows() {
            w.write_record(row).expect("writing to memory succeeds");
        }
        String::from_utf8(w.into_inner().expect("writing to memory succeeds"))
            .expect("the fields are UTF-8")
    }
}

/// The most samples per continuous variable of a Pareto front: two variables sample
/// `samples²` designs per pitch interval, so the cap bounds the work before it starts.
pub const MAX_PARETO_SAMPLES: usize = 256;

/// The Pareto front of `problem`'s constraints between two objectives, sampling each
/// continuous variable at `samples` points (2 to [`MAX_PARETO_SAMPLES`]).
pub fn pareto_front(
    problem: &Problem,
    axes: [Objective; 2],
    samples: usize,
) -> Result<ParetoFront, ParetoError> {
    if axes[0] == axes[1] {
        return Err(InputError::new(
            "pareto",
            format!(
                "needs two different objectives, got {} twice",
                axes[0].key()
            ),
        )
        .into());
    }
    if !(2..=MAX_PARETO_SAMPLES).contains(&samples) {
        return Err(InputError::new(
            "pareto_samples",
            format!(
                "{samples} is not from 2 to {MAX_PARETO_SAMPLES} samples per variable (a front samples up to its square per pitch interval)"
            ),
        )
        .into());
    }
    let problems = [
        problem.with_objective(axes[0])?,
        problem.with_objective(axes[1])?,
    ];
    let searcher = Searcher::new(&problems[0]);
    let mut points: Vec<ParetoPoint> = Vec::new();
    let values = |c: &Candidate| -> Option<[f64; 2]> {
        Some([axes[0].value(&c.report)?, axes[1].value(&c.report)?])
    };

    let slms: Vec<Slm> = match problem.slm_space() {
        SlmSpace::Base => vec![problem.base_slm.clone()],
        SlmSpace::Catalogue(list) => list.clone(),
        SlmSpace::Continuous => {
            let mut out: Vec<Slm> = Vec::new();
            // Infeasibility surfaces through `solve` below with its own message.
            for interval in searcher.pitch_intervals().unwrap_or_default() {
                let nu = if interval.1 > interval.0 { samples } else { 1 };
                let nt = if problem.width_range.is_some() {
                    samples
                } else {
                    1
                };
                for i in 0..nu {
                    for j in 0..nt {
                        let u = i as f64 / (nu.max(2) - 1) as f64;
                        let t = j as f64 / (nt.max(2) - 1) as f64;
                        let (p, w) = searcher.point(interval, u, t);
                        for slm in searcher.realisations(p, w, false) {
                            if !out.contains(&slm) {
                                out.push(slm);
                            }
                        }
                    }
                }
            }
            out
        }
    };
    let any_hogels = axes.iter().any(|a| a.depends_on_hogels());
    for slm in &slms {
        let Ok(mut options) = problem.hogel_options(slm) else {
            continue;
        };
        if !any_hogels {
            options.truncate(1);
        }
        let focal: Vec<Option<f64>> = match problem.focal() {
            Focal::Range(_) => match problem.focal_interval(slm.pitch_m(), slm.width_m()) {
                Ok((lo, hi)) => (0..samples)
                    .map(|i| Some(geo(lo, hi, i as f64 / (samples - 1) as f64)))
                    .collect(),
                Err(_) => continue,
            },
            _ => vec![None],
        };
        for hogels in &options {
            for &d in &focal {
                if let Ok(c) = searcher.evaluate(slm, d, *hogels)
                    && let Some(v) = values(&c)
                {
                    points.push(ParetoPoint {
                        values: v,
                        candidate: c,
                    });
                }
            }
        }
    }
    let mut first_error = None;
    for p in &problems {
        match solve(p) {
            Ok(s) => {
                if let Some(v) = values(&s.best) {
                    points.push(ParetoPoint {
                        values: v,
                        candidate: s.best,
                    });
                }
            }
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    if points.is_empty() {
        return Err(first_error
            .unwrap_or_else(|| Infeasible {
                violations: Vec::new(),
                context: "among the sampled designs".into(),
            })
            .into());
    }
    let sampled = points.len();
    Ok(ParetoFront {
        axes,
        points: front_of(points, axes),
        sampled,
    })
}

/// The points no other beats on both objectives, best first by `axes[0]`.
fn front_of(points: Vec<ParetoPoint>, axes: [Objective; 2]) -> Vec<ParetoPoint> {
    let costs: Vec<[f64; 2]> = points
        .iter()
        .map(|p| [axes[0].cost(p.values[0]), axes[1].cost(p.values[1])])
        .collect();
    let mut points: Vec<Option<ParetoPoint>> = points.into_iter().map(Some).collect();
    non_dominated(&costs)
        .into_iter()
        .map(|i| {
            points[i]
                .take()
                .expect("non_dominated names each point once")
        })
        .collect()
}

/// The Pareto filter: the indices of the points that no other point dominates (as low on
/// both costs and lower on one; map a maximized value to its negative), sorted by the first
/// cost, then the second. A point with a non-finite cost is never on the front; of points
/// that tie on both costs, the first is kept.
pub fn non_dominated(costs: &[[f64; 2]]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..costs.len())
        .filter(|&i| costs[i].iter().all(|c| c.is_finite()))
        .collect();
    // A stable sort: ties keep their order, so the first of them comes first.
    order.sort_by(|&a, &b| {
        costs[a][0]
            .total_cmp(&costs[b][0])
            .then(costs[a][1].total_cmp(&costs[b][1]))
    });
    let mut front = Vec::new();
    let mut best_second = f64::INFINITY;
    for i in order {
        if costs[i][1] < best_second {
            best_second = costs[i][1];
            front.push(i);
        }
    }
    front
}
