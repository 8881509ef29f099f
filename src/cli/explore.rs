//! `holodesign explore`: the whole path on the built-in default, the paper's prototype and the
//! bunny: the analytic model, the optimizer, and the search for the cheapest configuration the
//! scene needs (method, hogel grid, angular sampling, precision, encoding, phase model;
//! predicted by the
//! cost model calibrated on this machine, validated in that order against one reference made
//! from the scene alone, its cheaper neighbours validated), with the chart, the pictures, the
//! summary and the validated renderer configuration. Writes `results/explore/`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::Context;
use clap::Args;
use holodesign::cgh::Precision;
use holodesign::cgh::encode::Encoding;
use holodesign::cgh::method::PhaseSetting;
use holodesign::display::design::parse_grid;
use holodesign::display::{Design, DesignSpec, evaluate};
use holodesign::export;
use holodesign::format::db as format_db;
use holodesign::optimize::{Objective, Problem, ProblemSpec, solve};
use holodesign::plot::render_png;
use holodesign::studies::StudyError;
use holodesign::studies::search::{self, Axes, Journal, Journaled, Outcome as Found, Search, Step};
use holodesign::validate::{self, pictures::Column};

use super::Outcome;
use super::design_args::DesignArgs;
use super::hogel::HogelStudyArgs;
use super::output::{progress_bar, write_atomic, write_csv, write_pictures};
use super::render::load_scene;
use super::validate::print_report;

/// Arguments of `explore`.
#[derive(Debug, Args)]
pub struct ExploreArgs {
    /// Output folder.
    #[arg(short, long, default_value = "results/explore", value_name = "DIR")]
    output: PathBuf,
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    study: HogelStudyArgs,
    /// Method templates to search, cheapest first, comma-separated: labels without a
    /// precision or an encoding, `hop:w/N` for OLAS's hop as a fraction of the hogel
    /// [default: stereogram,olas/hop:w/2,olas/hop:w/4,light-field].
    #[arg(long, value_delimiter = ',', value_name = "TEMPLATE")]
    methods: Option<Vec<String>>,
    /// Hogel grids to search, coarsest first [default: the design's and its multiples by 2 and 4
    /// that divide the SLM (16x9,32x18,64x36 on the prototype), and the optimizer's].
    #[arg(long, value_delimiter = ',', value_name = "COLSxROWS")]
    grids: Option<Vec<String>>,
    /// Angular samplings to search, px/deg, coarsest first [default: two thirds of the
    /// design's and its own: 20,30 on the prototype].
    #[arg(long, value_delimiter = ',', value_name = "PPD")]
    ppd: Option<Vec<f64>>,
    /// Precisions of the per-pair kernels, cheapest first [default: f32,f64].
    #[arg(long, value_delimiter = ',', value_name = "PRECISION")]
    precisions: Option<Vec<String>>,
    /// Encodings, the SLM's best first [default: complex].
    #[arg(long, value_delimiter = ',', value_name = "ENCODING")]
    encodings: Option<Vec<String>>,
    /// Phase models a light-field sample may carry: sample (the paper's independent phases),
    /// surface (one per surface cell, shared by the views that see it), smooth, zero
    /// [default: sample].
    #[arg(long, value_delimiter = ',', value_name = "PHASE")]
    phases: Option<Vec<String>>,
    /// The most validations the search runs (each 0.5 to 3 minutes on the prototype here, with
    /// the default --max-classes).
    #[arg(long, default_value_t = 14, value_name = "N")]
    budget: u32,
    /// The most classes a validation may compute its expected intensity in: its cost grows
    /// with them (about 0.1 to 0.4 s a class on the prototype here), and a configuration that
    /// needs more is not validated (its note says so). 0: no bound.
    #[arg(long, default_value_t = 1000, value_name = "N")]
    max_classes: u32,
    /// Validate every configuration again instead of taking an earlier run's results from the
    /// output folder's journal (`.journal.jsonl`).
    #[arg(long)]
    fresh: bool,
}

/// The search's journal in the output folder: one JSON line per validation, appended as it
/// finishes, so that an interrupted `explore` resumes where it stopped. A cut-off last line
/// (the run killed while writing it) is dropped on reading.
struct FileJournal {
    path: PathBuf,
    entries: Vec<Journaled>,
}

impl FileJournal {
    fn open(out: &Path, fresh: bool) -> anyhow::Result<FileJournal> {
        let path = out.join(".journal.jsonl");
        let entries = if fresh {
            Vec::new()
        } else {
            match std::fs::read_to_string(&path) {
                Ok(text) => text
                    .lines()
                    .filter_map(|l| serde_json::from_str(l).ok())
                    .collect(),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
                Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
            }
        };
        // Start the file afresh with the lines kept, so that a cut-off line never sits in
        // the middle.
        let mut text = String::new();
        for e in &entries {
            text.push_str(&serde_json::to_string(e)?);
            text.push('\n');
        }
        write_atomic(&path, text.as_bytes())?;
        Ok(FileJournal { path, entries })
    }
}

impl Journal for FileJournal {
    fn find(&self, key: &str) -> Option<Journaled> {
        self.entries.find(key)
    }

    fn record(&mut self, entry: &Journaled) -> Result<(), StudyError> {
        use std::io::Write;
        let line =
            serde_json::to_string(entry).map_err(|e| StudyError::Journal(e.to_string()))? + "\n";
        std::fs::OpenOptions::new()
            .append(true)
            .open(&self.path)
            .and_then(|mut f| f.write_all(line.as_bytes()))
            .map_err(|e| StudyError::Journal(format!("{}: {e}", self.path.display())))?;
        self.entries.record(entry)
    }
}

impl ExploreArgs {
    /// The axes the flags give, the defaults where they are silent.
    fn axes(&self, design: &Design, optimizer: Option<(u32, u32)>) -> anyhow::Result<Axes> {
        let mut axes = Axes::for_design(design);
        if let Some(m) = &self.methods {
            axes.methods = m.clone();
        }
        match &self.grids {
            Some(g) => {
                axes.grids = g
                    .iter()
                    .map(|s| {
                        parse_grid("grids", s)
                            .map(|g| (g.x, g.y))
                            .map_err(anyhow::Error::from)
                    })
                    .collect::<anyhow::Result<_>>()?
            }
            None => {
                axes.grids.extend(optimizer);
                axes.grids.sort_by_key(|&(x, y)| x as u64 * y as u64);
                axes.grids.dedup();
            }
        }
        if let Some(p) = &self.ppd {
            axes.ppd = p.clone();
        }
        if let Some(p) = &self.precisions {
            axes.precisions = p
                .iter()
                .map(|s| Precision::from_str(s).map_err(|e| anyhow::anyhow!("precisions: {e}")))
                .collect::<anyhow::Result<_>>()?;
        }
        if let Some(e) = &self.encodings {
            axes.encodings = e
                .iter()
                .map(|s| Encoding::from_str(s).map_err(|e| anyhow::anyhow!("encodings: {e}")))
                .collect::<anyhow::Result<_>>()?;
        }
        if let Some(p) = &self.phases {
            axes.phases = p
                .iter()
                .map(|s| {
                    PhaseSetting::NAMES
                        .iter()
                        .find(|(name, _)| name == s)
                        .map(|&(_, p)| p)
                        .ok_or_else(|| {
                            anyhow::anyhow!("phases: '{s}' is not sample, surface, smooth or zero")
                        })
                })
                .collect::<anyhow::Result<_>>()?;
        }
        axes.check()?;
        Ok(axes)
    }
}

/// Run `explore`.
pub fn run(args: ExploreArgs) -> anyhow::Result<Outcome> {
    let out = &args.output;
    args.study.check()?;
    if args.budget == 0 {
        anyhow::bail!("budget: must allow at least one validation");
    }
    let base = args.design.spec()?;
    let design = Design::from_spec(&base)?;
    args.axes(&design, None)?;
    std::fs::create_dir_all(out).with_context(|| format!("output: creating {}", out.display()))?;
    let report = evaluate(&design);
    let mut summary = String::new();
    writeln!(
        summary,
        "# holodesign explore: {}, {}\n",
        design.name, args.study.scene
    )?;
    writeln!(summary, "## 1. The analytic model\n")?;
    writeln!(summary, "```\n{}```\n", super::model::table(&report))?;
    println!("1/4 model: {}", design.name);
    let optimizer = optimize(&base, &design, &mut summary)?;
    let axes = args.axes(&design, optimizer)?;
    let search = Search {
        scene_name: args.study.scene.clone(),
        scene: load_scene(&args.study.scene, true, &design)?,
        spec: base,
        axes,
        tolerance_db: args.study.tolerance_db,
        budget: args.budget,
        reference_px: args.study.reference_px,
        max_classes: (args.max_classes > 0).then_some(args.max_classes),
    };
    let mut journal = FileJournal::open(out, args.fresh)?;
    if !journal.entries.is_empty() && !args.study.quiet {
        eprintln!(
            "explore: {} earlier validations in {} (--fresh validates them again)",
            journal.entries.len(),
            journal.path.display()
        );
    }
    let progress = progress_bar(1 + args.budget as u64, "validations", args.study.quiet);
    let found = search.run(
        &mut |step| match step {
            Step::Calibrating(c) => {
                progress.set_message(format!("calibrating the cost model on {c}"))
            }
            Step::Reference => progress.set_message("making the reference from the scene"),
            Step::Validating(c) => {
                progress.inc(1);
                progress.set_message(format!("validating {c}"));
            }
            Step::Within(_) => progress.tick(),
            Step::Timing(c) => progress.set_message(format!("timing the frame of {c} again")),
            Step::Resumed(c) => {
                progress.inc(1);
                progress.set_message(format!("{c}: taken from the journal"));
            }
        },
        &mut journal,
    )?;
    progress.finish_and_clear();
    let validated = found.rows.iter().filter(|r| r.validated.is_some()).count();
    println!(
        "3/4 search: {} configurations, {validated} validated against one reference ({})",
        found.rows.len(),
        found.reference.id
    );
    write_csv(&out.join("configurations.csv"), &found.rows)?;
    let title = format!(
        "{}, {}: the cheapest configuration that meets {} dB",
        design.name, search.scene.name, search.tolerance_db
    );
    write_atomic(
        &out.join("search.png"),
        &render_png(&search::chart(&found, search.tolerance_db, &title))?,
    )?;
    search_section(&search, &found, &mut summary)?;
    writeln!(
        summary,
        "The search took {:.0} s on this machine: {:.0} s calibrating the cost model, {:.0} s making the reference, {:.0} s validating {validated} configurations and timing the recommendation's frame again.{}{}\n",
        found.seconds.calibration + found.seconds.reference + found.seconds.search,
        found.seconds.calibration,
        found.seconds.reference,
        found.seconds.search,
        if found.too_costly > 0 {
            format!(
                " {} configurations were not validated: their expected intensity needs more than {} classes (`--max-classes`; the note column says how many each needs).",
                found.too_costly,
                search.max_classes.unwrap_or(0)
            )
        } else {
            String::new()
        },
        if found.resumed > 0 {
            format!(
                " Resumed: {} of the {validated} were taken from an earlier run's journal (`.journal.jsonl`; `--fresh` validates them again), and the recommendation and its validated neighbours among them validated again for their pictures and the export.",
                found.resumed
            )
        } else {
            String::new()
        }
    )?;
    let outcome = recommendation(&search, &found, out, &mut summary)?;
    write_atomic(&out.join("summary.md"), summary.as_bytes())?;
    println!(
        "wrote {}/summary.md, configurations.csv, search.png, pictures/",
        out.display()
    );
    Ok(outcome)
}

/// Seconds as the summary writes them: three significant digits.
fn secs(s: f64) -> String {
    holodesign::format::significant(s, 3, 1e5, false)
}

/// The optimizer's section: the cost model's cheapest hogel grid under the default
/// constraints (searched beside the default grids), or why there is none.
fn optimize(
    base: &DesignSpec,
    design: &Design,
    summary: &mut String,
) -> anyhow::Result<Option<(u32, u32)>> {
    let mut problem = ProblemSpec::new(base.clone(), Objective::Pairs);
    problem.hogels_range = Some(vec![8, 64]);
    Ok(match solve(&Problem::from_spec(&problem)?) {
        Ok(solution) => {
            let best = &solution.best.report;
            writeln!(
                summary,
                "## 2. The optimizer\n\nThe cost model's cheapest hogel grid for {} (hogels 8 to 64 across, dividing the SLM): {}x{}, {:.3e} pairs per frame ({} evaluations); it is searched beside the default grids.\n",
                design.name,
                best.hogels_x,
                best.hogels_y,
                best.pairs_per_frame as f64,
                solution.evaluations
            )?;
            println!(
                "2/4 optimize: cheapest hogel grid {}x{} ({:.3e} pairs per frame)",
                best.hogels_x, best.hogels_y, best.pairs_per_frame as f64
            );
            Some((best.hogels_x, best.hogels_y))
        }
        Err(infeasible) => {
            // The prototype misses its own 10 mm eye box in blue (8.87 mm): the optimizer says
            // so; the configurations below are searched on the design as it is.
            writeln!(
                summary,
                "## 2. The optimizer\n\nUnder the default constraints: {infeasible}. The configurations below are searched on the design as it is.\n"
            )?;
            println!("2/4 optimize: {infeasible}; searching the design as it is");
            None
        }
    })
}

/// The search's section: the axes, the calibrations, the reference and every configuration.
fn search_section(search: &Search, found: &Found, summary: &mut String) -> anyhow::Result<()> {
    let a = &search.axes;
    let list = |v: Vec<String>| v.join(", ");
    writeln!(summary, "## 3. The search\n")?;
    writeln!(
        summary,
        "Axes: method {}; hogels {}; {} px/deg; precision {} (the per-pair kernels; the FFT and layer kernels compute in f64); encoding {}; phase model {}. {} configurations, at most {} validations.\n",
        list(a.methods.clone()),
        list(a.grids.iter().map(|g| format!("{}x{}", g.0, g.1)).collect()),
        list(a.ppd.iter().map(|p| p.to_string()).collect()),
        list(a.precisions.iter().map(|p| p.to_string()).collect()),
        list(a.encodings.iter().map(|e| e.to_string()).collect()),
        list(a.phases.iter().map(|p| p.name().to_string()).collect()),
        found.rows.len(),
        search.budget
    )?;
    for (label, why) in &found.refused {
        writeln!(summary, "- Not a configuration: {label}: {why}")?;
    }
    writeln!(
        summary,
        "\n**The cost model**, calibrated on this machine: each kernel class timed once (the median of runs over {} s) on its cheapest configuration, every other configuration predicted from its light-field samples and its kernel's work (pairs for the per-pair kernels, N²·log₂N² per window for the FFT ones):\n",
        search::CALIBRATION_S
    )?;
    writeln!(
        summary,
        "| class | timed on | what | s | render ns/sample | kernel ns/unit |\n|---|---|---|---|---|---|"
    )?;
    for c in &found.costs {
        writeln!(
            summary,
            "| `{}` | {} | {} | {} | {:.2} | {:.4} |",
            c.class,
            c.measured_on,
            c.timed,
            secs(c.seconds),
            c.render_s_per_sample * 1e9,
            c.kernel_s_per_unit * 1e9
        )?;
    }
    writeln!(
        summary,
        "\n**Validation**: every configuration against one reference made from the scene alone (id {}, converged to {} dB at half its pupil sampling): the ideal image of the diffuse scene through the compared pixels (a crop as wide as the pupil's footprint, on a hogel corner every grid shares) and the eye's pupil, at the eye-box centre and toward its edge, every wavelength, the focus depths where the eye sees the scene; tolerance {} dB, a score trusted when its expected intensity is known to 10 dB beyond it. Configurations are taken cheapest first by the prediction; a family (method, grid, precision, encoding, phase model) is tried at its finest sampling first, and a coarser sampling of a family that failed is predicted to fail.\n",
        found.reference.id,
        format_db(found.reference.converged_db),
        search.tolerance_db
    )?;
    writeln!(
        summary,
        "| # | method | hogels | px/deg | precision | encoding | phase | predicted s/frame | measured s/frame | worst PSNR dB | result | note |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
    )?;
    for r in &found.rows {
        let result = match (r.passed, r.recommended) {
            (Some(true), true) => "**recommended**",
            (Some(true), false) => "pass",
            (Some(false), _) => "fail",
            (None, _) => "not validated",
        };
        writeln!(
            summary,
            "| {} | `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.validated.map_or(String::new(), |v| v.to_string()),
            r.label,
            r.hogels,
            r.ppd,
            r.precision,
            r.encoding,
            r.phase,
            secs(r.predicted_frame_s),
            r.frame_s.map_or(String::new(), |s| format!(
                "{}{}",
                secs(s),
                if r.frame_measured == Some(true) {
                    " (frame)"
                } else {
                    " (crop)"
                }
            )),
            r.worst_psnr_db.map_or(String::new(), format_db),
            result,
            r.note
        )?;
    }
    writeln!(
        summary,
        "\nChart: search.png (left: measured cost against error, the front and the recommendation; right: the cost model against the measured frame). Data: configurations.csv. \"(frame)\": measured on whole frames; \"(crop)\": extrapolated from the validation's crop.\n"
    )?;
    Ok(())
}

/// The recommendation's section, its pictures beside its failed neighbours', and its renderer
/// configuration.
fn recommendation(
    search: &Search,
    found: &Found,
    out: &Path,
    summary: &mut String,
) -> anyhow::Result<Outcome> {
    writeln!(summary, "## 4. Recommendation\n")?;
    let Some(r) = found.recommended else {
        let best = found
            .rows
            .iter()
            .filter_map(|r| r.worst_psnr_db)
            .fold(f64::MIN, f64::max);
        writeln!(
            summary,
            "No configuration validated meets {} dB on this scene{}: no renderer configuration is written. The best reached {} dB.",
            search.tolerance_db,
            if found.budget_ran_out {
                format!(
                    " within the budget of {} validations (raise --budget)",
                    search.budget
                )
            } else {
                String::new()
            },
            format_db(best)
        )?;
        println!(
            "4/4 recommend: nothing meets {} dB; no renderer.json written (see {}/summary.md)",
            search.tolerance_db,
            out.display()
        );
        return Ok(Outcome::CheckFailed);
    };
    let row = &found.rows[r];
    let m = found.measured[r]
        .as_ref()
        .expect("the recommendation was validated");
    let score = &m.report.methods[0];
    writeln!(
        summary,
        "**`{}` on {} hogels at {} px/deg** ({} precision, {} encoding): {} dB worst against the reference, {} s per RGB frame {} on this machine (predicted {} s).\n",
        row.label,
        row.hogels,
        row.ppd,
        row.precision,
        row.encoding,
        format_db(score.worst_psnr_db),
        secs(score.frame_s),
        if score.frame_measured {
            "measured on whole frames"
        } else {
            "extrapolated from the crop"
        },
        secs(row.predicted_frame_s)
    )?;
    writeln!(
        summary,
        "What dominates its error: {}.\n",
        search::worst_place(score)
    )?;
    let skipped: Vec<String> = found
        .rows
        .iter()
        .filter(|x| x.predicted_frame_s < row.predicted_frame_s && x.note.contains("--max-classes"))
        .map(|x| {
            format!(
                "`{}` on {} at {} px/deg ({} s predicted)",
                x.label,
                x.hogels,
                x.ppd,
                secs(x.predicted_frame_s)
            )
        })
        .collect();
    if !skipped.is_empty() {
        writeln!(
            summary,
            "**Not shown to be the cheapest:** {} cheaper by the prediction {} not validated, {} expected intensity needing more classes than `--max-classes` {}: {}. Raise the bound to decide {} (each such validation takes about a class count times 0.1 to 0.4 s here).\n",
            skipped.len(),
            if skipped.len() == 1 { "was" } else { "were" },
            if skipped.len() == 1 { "its" } else { "their" },
            search.max_classes.unwrap_or(0),
            skipped.join(", "),
            if skipped.len() == 1 { "it" } else { "them" }
        )?;
    }
    writeln!(
        summary,
        "Its cheaper neighbours, one step along each axis:\n"
    )?;
    if found.neighbours.is_empty() {
        writeln!(
            summary,
            "- none: nothing one step away along any axis is cheaper by the prediction."
        )?;
    }
    for &(n, axis) in &found.neighbours {
        let nr = &found.rows[n];
        let why = match &found.measured[n] {
            Some(nm) => search::why_failed(&nm.report.methods[0], search.tolerance_db),
            None if nr.note.contains("--max-classes") => nr.note.clone(),
            None => "not validated: the budget ran out".into(),
        };
        writeln!(
            summary,
            "- along {axis}: `{}` on {} at {} px/deg ({} s predicted): {why}",
            nr.label,
            nr.hogels,
            nr.ppd,
            secs(nr.predicted_frame_s)
        )?;
    }
    writeln!(
        summary,
        "\n{}\n",
        if found.tight {
            "Every cheaper neighbour was validated and fails: the answer is tight along every axis."
        } else {
            "Not every cheaper neighbour was validated (the budget ran out, or its validation needs more classes than --max-classes): the answer is not shown to be tight."
        }
    )?;
    pictures(found, r, &m.report, out, summary)?;
    print_report(&m.report);
    let config = export::config(
        &m.request,
        &m.design,
        &m.report,
        &found.candidates[r].method,
    )?;
    write_atomic(
        &out.join("renderer.json"),
        serde_json::to_string_pretty(&config)?.as_bytes(),
    )?;
    writeln!(
        summary,
        "\nWritten: renderer.json (re-check with `holodesign validate --config {}/renderer.json`).",
        out.display()
    )?;
    println!(
        "4/4 recommend: {} on {} hogels at {} px/deg; wrote {}/renderer.json",
        row.label,
        row.hogels,
        row.ppd,
        out.display()
    );
    Ok(Outcome::Success)
}

/// What the eye sees for the recommendation and each validated cheaper neighbour.
fn pictures(
    found: &Found,
    r: usize,
    report: &validate::Report,
    out: &Path,
    summary: &mut String,
) -> anyhow::Result<()> {
    let mut shown = vec![r];
    shown.extend(
        found
            .neighbours
            .iter()
            .map(|&(n, _)| n)
            .filter(|&n| found.measured[n].is_some()),
    );
    let names: Vec<String> = shown
        .iter()
        .map(|&i| {
            let row = &found.rows[i];
            format!("{} {} {}ppd", row.label, row.hogels, row.ppd)
        })
        .collect();
    let columns: Vec<Column> = shown
        .iter()
        .zip(&names)
        .map(|(&i, name)| {
            let s = &found.measured[i]
                .as_ref()
                .expect("validated")
                .report
                .methods[0];
            Column {
                name,
                psnr_db: s.worst_psnr_db,
                images: &s.images,
            }
        })
        .collect();
    let title = format!(
        "{}, {}, recommended {} then its cheaper neighbours",
        report.design, report.scene, names[0]
    );
    write_pictures(&out.join("pictures"), &report.pictures, &title, &columns)?;
    writeln!(
        summary,
        "What the eye at the eye-box centre sees at each focus depth: the ideal image (the reference), the recommendation's expected intensity and each cheaper neighbour's, and their differences from the reference, ×{} (a difference at full brightness is {:.0}% of the reference's peak). Each image is also in `pictures/`.\n\n![validation pictures](pictures/contact_sheet.png)",
        validate::pictures::DIFFERENCE_GAIN,
        100.0 / validate::pictures::DIFFERENCE_GAIN
    )?;
    Ok(())
}
