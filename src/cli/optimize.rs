//! `holodesign optimize`: search designs under constraints, print the best with its active
//! constraints, write it as a design file, and optionally the Pareto front between two
//! objectives as CSV.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use holodesign::catalogue::{self, Slm};
use holodesign::format;
use holodesign::optimize::{
    ConstraintStatus, Focal, Limit, MAX_PARETO_SAMPLES, Objective, ParetoError, Problem,
    ProblemSpec, Sense, SlmSpace, Solution, pareto_front, solve,
};

use super::Outcome;
use super::design_args::DesignArgs;
use super::output::write_atomic;

/// Arguments of `optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// The base design: fixes everything not optimized (wavelengths, eye box, f/# limit,
    /// illumination, ...).
    #[command(flatten)]
    design: DesignArgs,
    /// What to optimize: fov (max fov_deg), eye-relief (min eye_relief_mm), pairs (min
    /// pairs_per_frame), error-free (max error_free_fraction, worst wavelength), width (max
    /// slm_width_mm).
    #[arg(long, value_name = "OBJECTIVE")]
    objective: Objective,
    /// Search the focal length d_F within these bounds, mm (converging wave, no eyepiece).
    #[arg(long, value_name = "MIN,MAX", value_delimiter = ',')]
    focal_length_mm_range: Option<Vec<f64>>,
    /// Search the SLM pitch within these bounds, um (with a catalogue: keep only SLMs within).
    #[arg(long, value_name = "MIN,MAX", value_delimiter = ',')]
    pitch_um_range: Option<Vec<f64>>,
    /// Search the SLM width within these bounds, mm; the pixel count follows, the height keeps
    /// the base aspect ratio (with a catalogue: keep only SLMs within).
    #[arg(long, value_name = "MIN,MAX", value_delimiter = ',')]
    width_mm_range: Option<Vec<f64>>,
    /// Enumerate hogel counts along x within these bounds that divide the SLM.
    #[arg(long, value_name = "MIN,MAX", value_delimiter = ',')]
    hogels_range: Option<Vec<u32>>,
    /// An off-the-shelf SLM to choose from: a built-in catalogue name, or NAME,PITCH_UM,WxH
    /// (repeat for several; tiled as the base design).
    #[arg(long = "slm", value_name = "NAME|NAME,PITCH_UM,WxH")]
    slm: Vec<String>,
    /// Choose among every SLM of the built-in catalogue (catalogue/slms.toml).
    #[arg(long)]
    catalogue: bool,
    /// A catalogue of SLMs: TOML `[[slm]]` tables with name, pitch_um, resolution = "WxH".
    #[arg(long, value_name = "FILE")]
    slm_file: Option<PathBuf>,
    /// Require the design to stay pitch-bound (w_s <= w̄_s, eq. 31) at every wavelength.
    #[arg(long)]
    pitch_bound: bool,
    /// Write the best design here as a TOML design file (`model --design FILE` reads it).
    #[arg(short = 'o', long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Also compute the Pareto front between two objectives (names as for --objective).
    #[arg(
        long,
        value_name = "A,B",
        value_delimiter = ',',
        requires = "pareto_csv"
    )]
    pareto: Option<Vec<Objective>>,
    /// Where to write the Pareto front (CSV, header with units).
    #[arg(long, value_name = "FILE", requires = "pareto")]
    pareto_csv: Option<PathBuf>,
    /// Samples per continuous variable for the Pareto front.
    #[arg(long, value_name = "N", default_value_t = 17)]
    pareto_samples: usize,
}

pub fn run(args: OptimizeArgs) -> anyhow::Result<Outcome> {
    let builtin = catalogue::builtin();
    let mut slms = Vec::new();
    if args.catalogue {
        slms.extend(builtin.iter().cloned());
    }
    if let Some(path) = &args.slm_file {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("slm_file: reading {}", path.display()))?;
        // The catalogue format (catalogue/slms.toml), of which name, pitch and resolution
        // are enough.
        let listed = catalogue::parse(&text)
            .with_context(|| format!("slm_file: catalogue {}", path.display()))?;
        if listed.is_empty() {
            bail!(
                "slm_file: {} lists no SLM; give [[slm]] tables with name, pitch_um and resolution (as catalogue/slms.toml)",
                path.display()
            );
        }
        slms.extend(listed);
    }
    for text in &args.slm {
        if text.contains(',') {
            slms.push(Slm::from_flag(text)?);
        } else {
            let s = catalogue::find(&builtin, text).ok_or_else(|| {
                let names: Vec<&str> = builtin.iter().map(|s| s.name.as_str()).collect();
                anyhow::anyhow!(
                    "slm: '{text}' is not in the built-in catalogue ({}); give NAME,PITCH_UM,WxH",
                    names.join(", ")
                )
            })?;
            slms.push(s.clone());
        }
    }
    let spec = ProblemSpec {
        base: args.design.spec()?,
        objective: args.objective,
        focal_length_mm_range: args.focal_length_mm_range.clone(),
        pitch_um_range: args.pitch_um_range.clone(),
        width_mm_range: args.width_mm_range.clone(),
        hogels_range: args.hogels_range.clone(),
        catalogue: slms,
        pitch_bound: args.pitch_bound,
    };
    let problem = Problem::from_spec(&spec)?;
    let pareto = match args.pareto.as_deref() {
        None => None,
        Some(&[a, b]) => {
            if a == b {
                bail!(
                    "pareto: needs two different objectives, got {} twice",
                    a.key()
                );
            }
            problem.with_objective(a)?;
            problem.with_objective(b)?;
            if !(2..=MAX_PARETO_SAMPLES).contains(&args.pareto_samples) {
                bail!(
                    "pareto_samples: {} is not from 2 to {MAX_PARETO_SAMPLES} samples per variable (a front samples up to its square per pitch interval)",
                    args.pareto_samples
                );
            }
            Some([a, b])
        }
        Some(v) => bail!("pareto: needs two objectives A,B, got {}", v.len()),
    };

    let solution = match solve(&problem) {
        Ok(s) => s,
        Err(infeasible) => {
            println!("holodesign optimize: {}", goal(args.objective));
            eprintln!("{infeasible}");
            return Ok(Outcome::CheckFailed);
        }
    };
    print!("{}", summary(&problem, &solution));
    if let Some(path) = &args.output {
        write_atomic(path, design_file(&solution).as_bytes())?;
        println!(
            "  Wrote {} (holodesign model --design {} evaluates it).",
            path.display(),
            path.display()
        );
    }
    if let (Some(axes), Some(path)) = (pareto, &args.pareto_csv) {
        match pareto_front(&problem, axes, args.pareto_samples) {
            Ok(front) => {
                write_atomic(path, front.csv().as_bytes())?;
                let chart = path.with_extension("png");
                write_atomic(
                    &chart,
                    &holodesign::plot::render_png(&pareto_figure(&front))?,
                )?;
                println!(
                    "  Pareto front {} vs {}: {} designs (of {} feasible sampled), wrote {} and {}.",
                    axes[0].key(),
                    axes[1].key(),
                    front.points.len(),
                    front.sampled,
                    path.display(),
                    chart.display()
                );
            }
            Err(ParetoError::Input(e)) => return Err(e.into()),
            Err(ParetoError::Infeasible(e)) => {
                eprintln!("pareto: {e}");
                return Ok(Outcome::CheckFailed);
            }
        }
    }
    Ok(Outcome::Success)
}

/// The front as a chart: the non-dominated designs joined in order, each marked.
fn pareto_figure(front: &holodesign::optimize::ParetoFront) -> holodesign::plot::Figure {
    use holodesign::plot::{Curve, Figure, Lines, Marker, Panel, PanelAxes};
    let [a, b] = front.axes;
    let axis = |o: Objective| {
        let sense = goal(o).split(' ').next().unwrap_or("").to_string();
        match o.unit() {
            "" => format!("{} ({sense})", o.key()),
            unit => format!("{} ({sense}, {unit})", o.key()),
        }
    };
    // Label each design when there are few enough to read.
    let markers = if front.points.len() <= 12 {
        front
            .points
            .iter()
            .map(|p| {
                let c = &p.candidate;
                let mut label = c.slm_name.clone().unwrap_or_default();
                if let Some(f) = c.report.focal_length_mm {
                    label = format!("{label} d_F {f:.0} mm").trim().to_string();
                }
                label = format!(
                    "{label}, {}x{} hogels",
                    c.report.hogels_x, c.report.hogels_y
                );
                Marker {
                    label,
                    x: p.values[0],
                    y: p.values[1],
                }
            })
            .collect()
    } else {
        Vec::new()
    };
    let positive = |i: usize| front.points.iter().all(|p| p.values[i] > 0.0);
    let spread = |i: usize| {
        let (lo, hi) = front
            .points
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
                (lo.min(p.values[i]), hi.max(p.values[i]))
            });
        positive(i) && hi / lo > 100.0
    };
    Figure {
        title: String::new(),
        panels: vec![Panel::Lines(Lines {
            axes: PanelAxes::new(
                format!(
                    "Pareto front: {} against {} ({} designs)",
                    a.key(),
                    b.key(),
                    front.points.len()
                ),
                axis(a),
                axis(b),
            )
            .log_x(spread(0))
            .log_y(spread(1)),
            curves: vec![Curve {
                label: "non-dominated designs".into(),
                points: front
                    .points
                    .iter()
                    .map(|p| (p.values[0], p.values[1]))
                    .collect(),
                dashed: false,
            }],
            vlines: Vec::new(),
            markers,
        })],
        panel_width: 800,
        height: 600,
    }
}

fn goal(objective: Objective) -> String {
    let verb = match objective.sense() {
        Sense::Maximize => "maximize",
        Sense::Minimize => "minimize",
    };
    format!("{verb} {}", objective.key())
}

fn with_unit(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        format::summary(v)
    } else {
        format!("{} {unit}", format::summary(v))
    }
}

/// The best design's file, with a comment header saying where it came from.
fn design_file(s: &Solution) -> String {
    let active: Vec<&str> = s.active().map(|c| c.key).collect();
    format!(
        "# Written by holodesign optimize: {} = {}\n\
         # Active constraints: {}\n\
         # Evaluate with: holodesign model --design THIS_FILE\n{}",
        goal(s.objective),
        s.best.value,
        if active.is_empty() {
            "none".to_string()
        } else {
            active.join(", ")
        },
        s.best.toml()
    )
}

/// How each variable of `p` is searched, one line each, then the evaluations spent.
fn search_lines(p: &Problem, s: &Solution) -> Vec<String> {
    let mut out = Vec::new();
    match p.focal() {
        Focal::Range(r) => out.push(format!(
            "focal length {}-{} mm: Brent (argmin BrentOpt) on each SLM's feasible interval, \
             whose lower end is the largest of the closed-form bounds (eye box, eqs. 9/38; \
             f/#; viewing zone, eq. 8); the ends are evaluated exactly",
            r.lo_user, r.hi_user
        )),
        Focal::Fixed(f) => out.push(format!(
            "focal length: fixed by the base design at {} mm",
            format::message(f * 1e3)
        )),
        Focal::Automatic => out.push(
            "focal length: the model's automatic choice, the shortest for the eye box".into(),
        ),
        Focal::ModelOnly => {}
    }
    let (pitch_range, width_range) = (p.pitch_range(), p.width_range());
    match p.slm_space() {
        SlmSpace::Base => {
            let slm = p.base_slm();
            let (pixels, tiles) = (slm.pixels(), slm.tiles);
            out.push(format!(
                "SLM: the base design's ({} um, {}x{} px{})",
                slm.pitch_um,
                pixels.x,
                pixels.y,
                if (tiles.x, tiles.y) == (1, 1) {
                    String::new()
                } else {
                    format!(", {}x{} tiles", tiles.x, tiles.y)
                }
            ))
        }
        SlmSpace::Catalogue(list) => out.push(format!(
            "SLM: {} from the catalogue, enumerated{}",
            list.len(),
            if pitch_range.is_some() || width_range.is_some() {
                " (the pitch and width ranges filter it)"
            } else {
                ""
            }
        )),
        SlmSpace::Continuous => {
            let pitch = pitch_range.map(|r| format!("pitch {}-{} um", r.lo_user, r.hi_user));
            let width = width_range.map(|r| format!("width {}-{} mm", r.lo_user, r.hi_user));
            let (what, how) = match (&pitch, &width) {
                (Some(a), Some(b)) => (
                    format!("{a} and {b}"),
                    "Nelder-Mead (argmin NelderMead) on the unit square mapped by sin², \
                     started from the best points of a 9x9 grid with its corners",
                ),
                (Some(a), None) => (
                    format!("{a} (resolution kept)"),
                    "Brent (argmin BrentOpt) after a scan that includes the ends",
                ),
                (None, Some(b)) => (
                    b.clone(),
                    "Brent (argmin BrentOpt) after a scan that includes the ends",
                ),
                (None, None) => unreachable!("a continuous space has a range"),
            };
            let region = if p.closed_form() {
                "over the feasible region from the closed-form bounds (widths up to W(pitch))"
            } else {
                "over the ranges, the model rejecting infeasible points"
            };
            out.push(format!("SLM {what}: {how}, {region}"));
            if width_range.is_some() {
                out.push(
                    "the width is rounded to whole pixels (down and up) and each is re-solved \
                     with the model; the height keeps the base aspect ratio"
                        .into(),
                );
            }
        }
    }
    match p.hogels_range() {
        Some([a, b]) => out.push(format!(
            "hogels: every count along x in {a}-{b} that divides the SLM{}",
            if p.objective().depends_on_hogels() {
                ", enumerated"
            } else {
                " (the objective does not depend on them: the one nearest 1 mm)"
            }
        )),
        None => out.push(
            "hogels: the base design's grid where it divides the SLM, else the model's \
             default (nearest 1 mm)"
                .into(),
        ),
    }
    out.push(format!("{} model evaluations", s.evaluations));
    out
}

/// The printed result: how it searched, the best design, the constraints.
fn summary(p: &Problem, s: &Solution) -> String {
    let mut out = String::new();
    let o = s.objective;
    let b = &s.best;
    let r = &b.report;
    let d = &b.design;
    let _ = writeln!(out, "holodesign optimize: {}", goal(o));
    let _ = writeln!(out, "  Search");
    for line in search_lines(p, s) {
        let _ = writeln!(out, "    - {line}");
    }
    let unit = if o.unit().is_empty() {
        String::new()
    } else {
        format!(" {}", o.unit())
    };
    let _ = writeln!(out, "  Best {} = {}{unit}", o.key(), b.value);
    let e = &r.effective_slm;
    let _ = writeln!(
        out,
        "    SLM         {}{} um, {}x{} px{}, {} x {} mm",
        b.slm_name
            .as_deref()
            .map(|n| format!("{n}: "))
            .unwrap_or_default(),
        format::summary(r.pitch_um),
        r.resolution[0],
        r.resolution[1],
        if r.tiles == [1, 1] {
            String::new()
        } else {
            format!(" ({}x{} panels)", r.tiles[0], r.tiles[1])
        },
        format::summary(e.width_mm / e.magnification),
        format::summary(e.height_mm / e.magnification)
    );
    match r.first.focal_length_mm {
        Some(f) => {
            let _ = writeln!(
                out,
                "    Focus       d_F = {} mm, f/# {}, FoV {} deg at the focus",
                format::summary(f),
                r.first.f_number.map(format::summary).unwrap_or_default(),
                format::summary(r.first.fov_deg)
            );
        }
        None => {
            let _ = writeln!(out, "    Illumination plane wave");
        }
    }
    let _ = writeln!(
        out,
        "    Hogels      {}x{} of {}x{} px; pairs per frame {}; error-free fraction {} (worst \
         wavelength; eq. 16, see `model`)",
        d.hogels.x,
        d.hogels.y,
        r.hogel_px[0],
        r.hogel_px[1],
        r.pairs_per_frame,
        Objective::ErrorFree
            .value(r)
            .map(format::summary)
            .unwrap_or_default()
    );
    if let Some(c) = &s.continuous {
        let _ = writeln!(
            out,
            "  Continuous optimum (before whole pixels): pitch {} um, width {} mm, d_F {} mm, {} = {}",
            format::summary(c.pitch_m * 1e6),
            format::summary(c.width_m * 1e3),
            format::summary(c.focal_length_m * 1e3),
            o.key(),
            with_unit(c.value, o.unit())
        );
    }
    let _ = writeln!(out, "  Constraints (active first)");
    let mut rows: Vec<&ConstraintStatus> = b.constraints.iter().filter(|c| c.active).collect();
    rows.extend(b.constraints.iter().filter(|c| !c.active));
    let width = rows
        .iter()
        .map(|c| c.requirement.chars().count())
        .max()
        .unwrap_or(0);
    for c in rows {
        let pad = width - c.requirement.chars().count();
        let state = if c.active { "active" } else { "slack " };
        let relation = match c.limit {
            Limit::AtLeast => "above",
            Limit::AtMost => "below",
        };
        let _ = writeln!(
            out,
            "    {state}  {}{:pad$}  value {}, {} {relation} the bound{}",
            c.requirement,
            "",
            with_unit(c.value, c.unit),
            with_unit(c.slack.max(0.0), c.unit),
            c.note
                .as_deref()
                .map(|n| format!(" ({n})"))
                .unwrap_or_default()
        );
    }
    out
}
