//! Optimizing a display design under constraints (the `optimize` command's core; paper
//! secs. 3.1, 4, 7.4–7.7 and appendix B give the model it searches).
//!
//! A [`ProblemSpec`], as the user wrote it (an objective, ranges in mm and um, a catalogue of
//! SLMs, a base design), is validated once by [`Problem::from_spec`] into SI units. [`solve`]
//! returns the best design found as a [`Solution`], or an [`Infeasible`] that names the
//! constraint no design satisfies; [`pareto_front`] returns the designs that are not dominated
//! between two objectives, as data ([`ParetoFront`]; its CSV comes back as a string). No I/O
//! happens here: the design file and the CSV are returned as text for the caller to write.
//!
//! # Variables
//! Everything the problem does not vary comes from the base design. The continuous variables
//! are the focal length d_F (`focal_length_mm_range`; a converging wave without an eyepiece), the
//! SLM pitch (`pitch_um_range`) and the SLM width (`width_mm_range`; the height keeps the base
//! design's aspect ratio). With only the pitch varied the base resolution is kept; with the width
//! varied the pixel count follows it. The discrete ones are enumerated: SLMs from a catalogue
//! (tiled as the base design is), and hogel counts along x that divide the SLM
//! (`hogels_range`), each with the count along y that makes the hogels as square as the SLM
//! allows.
//!
//! # Constraints, and how each is handled
//! - Eye box ≥ w_e at every wavelength (eq. 9): d_F ≥ max over λ of w_e / (2·tan(asin(λ/2Δp)))
//!   (eq. 38; the shortest wavelength binds). A closed-form lower bound on d_F.
//! - f/# ≥ limit: d_F ≥ f/#·w_s. A closed-form lower bound on d_F.
//! - A viewing zone that contains the eye (eq. 8): the near side exists iff
//!   sin(atan(w_s/2d_F)) + λ/2Δp ≤ 1, i.e. d_F ≥ w_s / (2·tan(asin(1 − λ/2Δp))), a closed-form
//!   lower bound on d_F (the longest wavelength binds). Whenever the near side exists, the
//!   focus lies strictly between the near and the far side (the innermost ray of the edge
//!   pixel's cone is steeper than the ray to the focus, the outermost shallower), and the far
//!   side is never undefined; the model's verdict on both is still checked for every design.
//! - Optionally, a pitch-bound design (`pitch_bound`, w_s ≤ w̄_s of eq. 31 at every wavelength):
//!   a closed-form upper bound on the width.
//! - Pitch and width within their ranges, or an SLM from the catalogue (the ranges, if given,
//!   filter the catalogue); the hogel count within its range and dividing the SLM.
//!
//! Because every constraint is such a bound, they are imposed by re-parametrisation rather than
//! penalties: for an SLM the feasible focal lengths are one interval
//! [max(lower bounds), d_F,max]; for a pitch the feasible widths are [w_min, W(Δp)] with W the
//! least of the upper bounds (it grows with the pitch, so the feasible pitches are found by a
//! scan refined by bisection). The solvers see only feasible points. Where the model offers no
//! closed form (a plane wave, an eyepiece) the search is over the boxes of the ranges and the
//! model's own verdict rejects infeasible points (a penalty cost).
//!
//! # Solvers (argmin)
//! - One continuous variable: Brent's method (`BrentOpt`), because it needs no derivatives,
//!   keeps to its bracket and converges superlinearly on smooth functions. It runs in the bracket
//!   around the best of a short scan, and the interval's ends are among the scanned points: the
//!   optimum of these objectives usually sits on an active constraint, that is on an end of the
//!   re-parametrised interval, which Brent would approach only to its tolerance while the scan
//!   hits it exactly.
//! - Two (pitch and width): Nelder–Mead (`NelderMead`), derivative-free and robust to the kinks
//!   the max/min of the bounds put into the cost, on the unit square mapped by u = sin²(a), so
//!   that the simplex moves freely and still reaches an edge; started from the best points of a
//!   grid that includes the corners.
//! - The focal length is solved inside, for each SLM, by Brent on its feasible interval.
//!
//! A design has whole pixels: the width search runs on the continuous relaxation (for the
//! objectives the closed forms give, FoV, eye relief and width) and its optimum is realised by
//! rounding the pixel count down and up and re-solving d_F and the hogels for each with the full
//! model. Pairs per frame and the error-free fraction depend on the hogel layout and are always
//! evaluated with the model at the nearest whole pixel count. The relaxed optimum is reported
//! beside the realised one ([`ContinuousOptimum`]).
//!
//! Ties (the objective flat along a variable, e.g. the width does not depend on d_F) resolve to
//! the first point evaluated: the shortest feasible focal length, the hogel size nearest 1 mm.

mod bounds;
mod constraints;
mod pareto;
mod search;

use crate::catalogue;
use crate::display::design::{Grid, divisors, parse_grid};
use crate::display::{Design, DesignSpec, Illumination, InputError, Report};

pub use constraints::{ConstraintStatus, Infeasible, Limit, Violation};
pub use pareto::{
    MAX_PARETO_SAMPLES, ParetoError, ParetoFront, ParetoPoint, non_dominated, pareto_front,
};
pub use search::{Candidate, ContinuousOptimum, Solution, solve};

/// What to optimize.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Objective {
    /// Maximize the horizontal FoV (`fov_deg`; at the focus for a converging wave, eq. 9).
    Fov,
    /// Minimize the eye relief (`eye_relief_mm`; the eye at the focus, d_F).
    EyeRelief,
    /// Minimize the point-pixel pairs per frame (`pairs_per_frame`, all wavelengths).
    Pairs,
    /// Maximize the error-free fraction of the sliding window (`error_free_fraction`, eq. 16),
    /// at the worst wavelength.
    ErrorFree,
    /// Maximize the physical SLM width (`slm_width_mm`).
    Width,
}

/// Whether an objective is maximized or minimized.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// Larger is better.
    Maximize,
    /// Smaller is better.
    Minimize,
}

impl Objective {
    /// Every objective.
    pub const ALL: [Objective; 5] = [
        Objective::Fov,
        Objective::EyeRelief,
        Objective::Pairs,
        Objective::ErrorFree,
        Objective::Width,
    ];

    /// The key of its value (as in `model --json`, or `slm_width_mm`), with its unit.
    pub fn key(self) -> &'static str {
        match self {
            Objective::Fov => "fov_deg",
            Objective::EyeRelief => "eye_relief_mm",
            Objective::Pairs => "pairs_per_frame",
            Objective::ErrorFree => "error_free_fraction",
            Objective::Width => "slm_width_mm",
        }
    }

    /// Its short name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Fov => "fov",
            Objective::EyeRelief => "eye-relief",
            Objective::Pairs => "pairs",
            Objective::ErrorFree => "error-free",
            Objective::Width => "width",
        }
    }

    /// Unit of its value ("" for counts and fractions).
    pub fn unit(self) -> &'static str {
        match self {
            Objective::Fov => "deg",
            Objective::EyeRelief | Objective::Width => "mm",
            Objective::Pairs | Objective::ErrorFree => "",
        }
    }

    /// Maximized or minimized.
    pub fn sense(self) -> Sense {
        match self {
            Objective::Fov | Objective::ErrorFree | Objective::Width => Sense::Maximize,
            Objective::EyeRelief | Objective::Pairs => Sense::Minimize,
        }
    }

    /// Its value in a model report (`None` when the report has none, e.g. the eye relief of a
    /// plane-wave design without one). `error_free_fraction` is the smallest over the
    /// wavelengths; `slm_width_mm` is `effective_slm.width_mm / effective_slm.magnification`.
    pub fn value(self, report: &Report) -> Option<f64> {
        match self {
            Objective::Fov => Some(report.first.fov_deg),
            Objective::EyeRelief => report.first.eye_relief_mm,
            Objective::Pairs => Some(report.pairs_per_frame as f64),
            Objective::ErrorFree => report
                .per_wavelength
                .iter()
                .map(|m| m.error_free_fraction)
                .reduce(f64::min),
            Objective::Width => {
                Some(report.effective_slm.width_mm / report.effective_slm.magnification)
            }
        }
    }

    /// Whether it needs the eye at a focus (a converging wave on the effective SLM).
    pub fn needs_focus(self) -> bool {
        matches!(self, Objective::Fov | Objective::EyeRelief)
    }

    /// Whether its value depends on the hogel grid (otherwise only the preferred grid is tried).
    pub fn depends_on_hogels(self) -> bool {
        matches!(self, Objective::Pairs | Objective::ErrorFree)
    }

    /// The value as a cost to minimize.
    pub(crate) fn cost(self, value: f64) -> f64 {
        match self.sense() {
            Sense::Maximize => -value,
            Sense::Minimize => value,
        }
    }

    /// Parse a name (`fov`) or a key (`fov_deg`).
    pub fn parse(text: &str) -> Result<Objective, InputError> {
        let t = text.trim();
        Objective::ALL
            .into_iter()
            .find(|o| o.name() == t || o.key() == t)
            .ok_or_else(|| {
                InputError::new(
                    "objective",
                    format!(
                        "'{t}' is not one of: {}",
                        Objective::ALL
                            .iter()
                            .map(|o| format!("{} ({})", o.name(), o.key()))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })
    }
}

impl std::str::FromStr for Objective {
    type Err = InputError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Objective::parse(s)
    }
}

impl std::fmt::Display for Objective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// An optimization problem as written: units in the field names, ranges as `[min, max]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemSpec {
    /// The base design: fixes everything the problem does not vary.
    pub base: DesignSpec,
    /// What to optimize.
    pub objective: Objective,
    /// Search d_F in [min, max] mm (converging wave, no eyepiece).
    pub focal_length_mm_range: Option<Vec<f64>>,
    /// Search the SLM pitch in [min, max] um (or filter the catalogue by it).
    pub pitch_um_range: Option<Vec<f64>>,
    /// Search the SLM width in [min, max] mm (or filter the catalogue by it).
    pub width_mm_range: Option<Vec<f64>>,
    /// Enumerate hogel counts along x in [min, max] that divide the SLM.
    pub hogels_range: Option<Vec<u32>>,
    /// Off-the-shelf SLMs to choose from (empty: none).
    pub catalogue: Vec<catalogue::Slm>,
    /// Require the design to stay pitch-bound (w_s ≤ w̄_s, eq. 31) at every wavelength.
    pub pitch_bound: bool,
}

impl ProblemSpec {
    /// A problem on `base` with nothing varied yet.
    pub fn new(base: DesignSpec, objective: Objective) -> Self {
        ProblemSpec {
            base,
            objective,
            focal_length_mm_range: None,
            pitch_um_range: None,
            width_mm_range: None,
            hogels_range: None,
            catalogue: Vec::new(),
            pitch_bound: false,
        }
    }
}

/// One SLM as the search sees it, validated: a panel, tiled as the base design is (from a
/// [`catalogue::Slm`] entry, the base design, or a searched pitch and width).
#[derive(Debug, Clone, PartialEq)]
pub struct Slm {
    /// Catalogue name (`None` for the base design's SLM or a searched one).
    pub name: Option<String>,
    /// Pitch, micrometres, as it goes into the design file.
    pub pitch_um: f64,
    /// Resolution of one panel.
    pub panel: Grid,
    /// Panels side by side.
    pub tiles: Grid,
}

impl Slm {
    /// A catalogue entry, checked against the design's wavelengths; the panel is tiled as
    /// `tiles`.
    pub fn from_entry(
        entry: &catalogue::Slm,
        tiles: Grid,
        longest_wavelength_m: f64,
    ) -> Result<Slm, InputError> {
        let panel = entry.check()?;
        let p = entry.pitch_um;
        if p * 1e-6 <= longest_wavelength_m / 2.0 {
            return Err(InputError::new(
                "slm",
                format!(
                    "{}: pitch {p} um is not above half the longest wavelength ({:.4} um): no \
                     diffraction angle exists (eq. 2)",
                    entry.name,
                    longest_wavelength_m / 2.0 * 1e6
                ),
            ));
        }
        Ok(Slm {
            name: Some(entry.name.clone()),
            pitch_um: p,
            panel,
            tiles,
        })
    }

    /// Pitch, metres (converted as [`Design::from_spec`] does).
    pub fn pitch_m(&self) -> f64 {
        self.pitch_um * 1e-6
    }
    /// Pixels of all tiles.
    pub fn pixels(&self) -> Grid {
        Grid {
            x: self.panel.x.saturating_mul(self.tiles.x),
            y: self.panel.y.saturating_mul(self.tiles.y),
        }
    }
    /// Width w_s, metres.
    pub fn width_m(&self) -> f64 {
        self.pixels().x as f64 * self.pitch_m()
    }
}

/// A searched interval, in metres and in the user's unit (so that a bound reached exactly goes
/// into the design file as the user wrote it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Lower end, metres.
    pub lo: f64,
    /// Upper end, metres.
    pub hi: f64,
    /// Lower end as written.
    pub lo_user: f64,
    /// Upper end as written.
    pub hi_user: f64,
    /// Metres per user unit.
    pub scale: f64,
}

impl Span {
    /// `x` metres in the user's unit; the ends map to the values as written.
    pub fn user(&self, x: f64) -> f64 {
        if x == self.lo {
            self.lo_user
        } else if x == self.hi {
            self.hi_user
        } else {
            x / self.scale
        }
    }
}

/// How the focal length enters the problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Focal {
    /// Searched in [lo, hi], metres.
    Range(Span),
    /// Fixed by the base design, metres.
    Fixed(f64),
    /// The model's automatic choice: the shortest that meets the eye box.
    Automatic,
    /// Plane wave, or an eyepiece: the model alone judges each design (no closed-form bounds).
    ModelOnly,
}

/// Where the SLM comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum SlmSpace {
    /// The base design's.
    Base,
    /// One of these.
    Catalogue(Vec<Slm>),
    /// Searched: the pitch and/or the width within their ranges.
    Continuous,
}

/// A validated problem, SI units.
#[derive(Debug, Clone)]
pub struct Problem {
    base: DesignSpec,
    base_design: Design,
    base_slm: Slm,
    objective: Objective,
    focal: Focal,
    space: SlmSpace,
    pitch_range: Option<Span>,
    width_range: Option<Span>,
    hogels_range: Option<[u32; 2]>,
    pitch_bound: bool,
}

const MM: f64 = 1e-3;
const UM: f64 = 1e-6;

fn span(
    field: &'static str,
    values: Option<&[f64]>,
    unit: &str,
    scale: f64,
) -> Result<Option<Span>, InputError> {
    let Some(values) = values else {
        return Ok(None);
    };
    let [lo, hi] = values[..] else {
        return Err(InputError::new(
            field,
            format!("needs two values MIN,MAX, got {}", values.len()),
        ));
    };
    for v in [lo, hi] {
        if !v.is_finite() || v <= 0.0 {
            return Err(InputError::new(
                field,
                format!("{v} {unit} must be a finite number greater than zero"),
            ));
        }
    }
    if lo > hi {
        return Err(InputError::new(
            field,
            format!("min {lo} {unit} is above max {hi} {unit}"),
        ));
    }
    Ok(Some(Span {
        lo: lo * scale,
        hi: hi * scale,
        lo_user: lo,
        hi_user: hi,
        scale,
    }))
}

impl Problem {
    /// Validate a problem: the base design, the ranges, the catalogue, and whether the
    /// objective and the variables make sense for the base design's illumination.
    pub fn from_spec(spec: &ProblemSpec) -> Result<Problem, InputError> {
        let base_design = Design::from_spec(&spec.base)?;
        let base_eff = base_design.effective()?;
        let longest = base_design
            .wavelengths_m
            .iter()
            .copied()
            .fold(0.0, f64::max);
        let base_slm = Slm {
            name: None,
            pitch_um: spec.base.pitch_um.expect("a validated design has a pitch"),
            panel: base_design.panel,
            tiles: base_design.tiles,
        };

        let focal_range = span(
            "focal_length_mm_range",
            spec.focal_length_mm_range.as_deref(),
            "mm",
            MM,
        )?;
        let pitch_range = span("pitch_um_range", spec.pitch_um_range.as_deref(), "um", UM)?;
        let width_range = span("width_mm_range", spec.width_mm_range.as_deref(), "mm", MM)?;
        if let Some(p) = pitch_range
            && p.lo <= longest / 2.0
        {
            return Err(InputError::new(
                "pitch_um_range",
                format!(
                    "min {} um is not above half the longest wavelength ({:.4} um): no \
                     diffraction angle exists (eq. 2 needs λ/2Δp < 1)",
                    p.lo_user,
                    longest / 2.0 / UM
                ),
            ));
        }
        let hogels_range = match spec.hogels_range.as_deref() {
            None => None,
            Some(&[a, b]) => {
                if a == 0 || a > b {
                    return Err(InputError::new(
                        "hogels_range",
                        format!("{a},{b} must be whole counts with 1 <= min <= max"),
                    ));
                }
                Some([a, b])
            }
            Some(v) => {
                return Err(InputError::new(
                    "hogels_range",
                    format!("needs two values MIN,MAX, got {}", v.len()),
                ));
            }
        };

        let spherical = base_eff.focal_length_m.is_some();
        let closed_form = matches!(base_design.illumination, Illumination::Spherical { .. })
            && base_design.eyepiece.is_none();
        if spec.objective.needs_focus() && !spherical {
            return Err(InputError::new(
                "objective",
                format!(
                    "{} puts the eye at the focus of a converging wave, but the base design is \
                     lit by a plane wave: set illumination = spherical (--illumination spherical)",
                    spec.objective.key()
                ),
            ));
        }
        let focal = match focal_range {
            Some(r) => {
                if !matches!(base_design.illumination, Illumination::Spherical { .. }) {
                    return Err(InputError::new(
                        "focal_length_mm_range",
                        "needs a converging wave: set illumination = spherical \
                         (--illumination spherical); a plane wave has no focal length",
                    ));
                }
                if base_design.eyepiece.is_some() {
                    return Err(InputError::new(
                        "focal_length_mm_range",
                        "is not supported through an eyepiece (remove it with --no-eyepiece)",
                    ));
                }
                Focal::Range(r)
            }
            None if closed_form => match spec.base.focal_length_mm {
                Some(_) => match base_design.illumination {
                    Illumination::Spherical { focal_length_m } => Focal::Fixed(focal_length_m),
                    Illumination::Plane => unreachable!("closed_form implies spherical"),
                },
                None => Focal::Automatic,
            },
            None => Focal::ModelOnly,
        };
        if spec.pitch_bound && !spherical {
            return Err(InputError::new(
                "pitch_bound",
                "applies only to a converging wave (the pitch- and lens-bound regimes of \
                 appendix B)",
            ));
        }
        if width_range.is_some()
            && spec.catalogue.is_empty()
            && base_design.tiles != (Grid { x: 1, y: 1 })
        {
            return Err(InputError::new(
                "width_mm_range",
                format!(
                    "searches the width of one panel, but the base design tiles {}x{} panels \
                     (set tiles = \"1x1\", --tiles 1x1)",
                    base_design.tiles.x, base_design.tiles.y
                ),
            ));
        }

        let space = if !spec.catalogue.is_empty() {
            let mut list = Vec::with_capacity(spec.catalogue.len());
            for s in &spec.catalogue {
                list.push(Slm::from_entry(s, base_design.tiles, longest)?);
            }
            SlmSpace::Catalogue(list)
        } else if pitch_range.is_some() || width_range.is_some() {
            SlmSpace::Continuous
        } else {
            SlmSpace::Base
        };
        if space == SlmSpace::Base && focal_range.is_none() && hogels_range.is_none() {
            return Err(InputError::new(
                "optimize",
                "nothing to optimize: give at least one of focal_length_mm_range, \
                 pitch_um_range, width_mm_range, hogels_range or a catalogue of SLMs \
                 (--focal-length-mm-range, --pitch-um-range, --width-mm-range, \
                 --hogels-range, --slm, --slm-file)",
            ));
        }

        Ok(Problem {
            base: spec.base.clone(),
            base_design,
            base_slm,
            objective: spec.objective,
            focal,
            space,
            pitch_range,
            width_range,
            hogels_range,
            pitch_bound: spec.pitch_bound,
        })
    }

    /// The objective.
    pub fn objective(&self) -> Objective {
        self.objective
    }

    /// The same problem with another objective (checked against the base design).
    pub fn with_objective(&self, objective: Objective) -> Result<Problem, InputError> {
        if objective.needs_focus() && self.base_design.effective()?.focal_length_m.is_none() {
            return Err(InputError::new(
                "objective",
                format!(
                    "{} puts the eye at the focus of a converging wave, but the base design is \
                     lit by a plane wave: set illumination = spherical",
                    objective.key()
                ),
            ));
        }
        Ok(Problem {
            objective,
            ..self.clone()
        })
    }

    /// The validated base design.
    pub fn base_design(&self) -> &Design {
        &self.base_design
    }

    /// How the focal length enters.
    pub fn focal(&self) -> Focal {
        self.focal
    }

    /// Where the SLM comes from.
    pub fn slm_space(&self) -> &SlmSpace {
        &self.space
    }

    /// The base design's SLM.
    pub fn base_slm(&self) -> &Slm {
        &self.base_slm
    }

    /// The searched pitch range, if any.
    pub fn pitch_range(&self) -> Option<Span> {
        self.pitch_range
    }

    /// The searched width range, if any.
    pub fn width_range(&self) -> Option<Span> {
        self.width_range
    }

    /// The range of hogel counts along x, if any.
    pub fn hogels_range(&self) -> Option<[u32; 2]> {
        self.hogels_range
    }

    /// Whether the closed-form bounds apply (a converging wave, no eyepiece).
    pub fn closed_form(&self) -> bool {
        !matches!(self.focal, Focal::ModelOnly)
    }

    /// Whether the width is searched continuously (and so realised in whole pixels).
    pub(crate) fn width_is_continuous(&self) -> bool {
        self.space == SlmSpace::Continuous && self.width_range.is_some()
    }

    /// The design spec of a candidate: the base with the SLM, d_F and hogels replaced.
    pub(crate) fn candidate_spec(
        &self,
        slm: &Slm,
        focal_length_m: Option<f64>,
        hogels: Option<Grid>,
    ) -> DesignSpec {
        let mut spec = self.base.clone();
        spec.pitch_um = Some(slm.pitch_um);
        spec.resolution = Some(format!("{}x{}", slm.panel.x, slm.panel.y));
        spec.tiles = Some(format!("{}x{}", slm.tiles.x, slm.tiles.y));
        if let Some(f) = focal_length_m {
            spec.focal_length_mm = Some(match self.focal {
                Focal::Range(r) => r.user(f),
                _ => f / MM,
            });
        }
        spec.hogels = hogels.map(|g| format!("{}x{}", g.x, g.y));
        let base_name = self.base.name.as_deref().unwrap_or("custom");
        spec.name = Some(match &slm.name {
            Some(n) => format!("{base_name}, {n}, optimized for {}", self.objective.key()),
            None => format!("{base_name} optimized for {}", self.objective.key()),
        });
        spec
    }

    /// The hogel grids to try on an SLM, preferred first (hogels nearest 1 mm, sec. 7.6).
    /// With a hogel range: every count along x in it that divides the SLM, each with the count
    /// along y that makes the hogels most nearly square. Without: the base design's grid if it
    /// divides the SLM, else the model's default (`None`).
    pub(crate) fn hogel_options(&self, slm: &Slm) -> Result<Vec<Option<Grid>>, Violation> {
        let pixels = slm.pixels();
        let Some([lo, hi]) = self.hogels_range else {
            let kept = self
                .base
                .hogels
                .as_deref()
                .and_then(|t| parse_grid("hogels", t).ok())
                .filter(|h| pixels.x.is_multiple_of(h.x) && pixels.y.is_multiple_of(h.y));
            return Ok(vec![kept]);
        };
        let mut counts: Vec<u32> = divisors(pixels.x)
            .into_iter()
            .filter(|d| (lo..=hi).contains(d))
            .collect();
        if counts.is_empty() {
            return Err(Violation {
                constraint: "hogels",
                requirement: format!("hogels along x within {lo}-{hi}, dividing the SLM"),
                detail: format!(
                    "no count in {lo}-{hi} divides the {} px width{}",
                    pixels.x,
                    slm.name
                        .as_deref()
                        .map(|n| format!(" of {n}"))
                        .unwrap_or_default()
                ),
                excess: 1.0,
            });
        }
        let pitch = slm.pitch_m();
        let off = |hx: u32| ((pixels.x / hx) as f64 * pitch / 1e-3).ln().abs();
        counts.sort_by(|a, b| off(*a).total_cmp(&off(*b)));
        let rows = divisors(pixels.y);
        Ok(counts
            .into_iter()
            .map(|hx| {
                let px = (pixels.x / hx) as f64;
                let hy = rows
                    .iter()
                    .copied()
                    .min_by(|a, b| {
                        let o = |d: u32| ((pixels.y / d) as f64 / px).ln().abs();
                        o(*a).total_cmp(&o(*b))
                    })
                    .unwrap_or(1);
                Some(Grid { x: hx, y: hy })
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objectives_parse_by_name_and_key() {
        for o in Objective::ALL {
            assert_eq!(Objective::parse(o.name()).unwrap(), o);
            assert_eq!(Objective::parse(o.key()).unwrap(), o);
        }
        let err = Objective::parse("speed").unwrap_err();
        assert_eq!(err.field, "objective");
        assert!(err.reason.contains("eye-relief"), "{err}");
    }
}
