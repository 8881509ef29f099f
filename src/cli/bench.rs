//! `holodesign bench`: measured throughput, printed. The analytic model: designs evaluated per
//! second on one thread and on all threads, and sweep rows (design, evaluation, CSV cells) per
//! second, over the points of the shipped `pitch_vs_width` sweep. Figures are medians of
//! repeated runs in this process; compare them as ratios measured in the same run.

use std::time::Instant;

use anyhow::Context;
use clap::Args;
use holodesign::catalogue;
use holodesign::cgh::fast::{self, Simd};
use holodesign::cgh::{self, Hologram, KernelOptions, PhaseModel, SlmGrid};
use holodesign::display::{Design, evaluate};
use holodesign::lightfield::LightField;
use holodesign::sweep::{Plan, SweepSpec, run};
use rayon::prelude::*;
use serde::Serialize;

use super::Outcome;

/// Arguments of `bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// What to measure: `model` (designs and sweep rows per second), `render` (light-field
    /// pixels per second for the paper's case and for one-pixel hogels), `kernel` (hologram
    /// point-pixel pairs per second, beside the NumPy peer), `propagation` (one 2048×2048
    /// band-limited angular spectrum propagation, beside the NumPy peer), `reference` (the
    /// validation's reference for one site of the prototype and the bunny: seconds), `methods`
    /// (per method, the prototype's whole frame on the bunny: measured seconds for the FFT
    /// methods, the extrapolation for the per-pair kernels, and the validation's worst PSNR),
    /// or `all` (model and render).
    #[arg(default_value = "all", value_name = "WHAT")]
    what: String,
    /// The methods of `bench methods`, each LABEL or LABEL@HOGELS (on that hogel grid of the
    /// prototype; default: the paper's kernel, the stereograms and OLAS on 16x9 and 32x18).
    #[arg(long = "method", value_name = "LABEL,...", value_delimiter = ',')]
    methods: Vec<String>,
    /// Repetitions per figure (the median is reported).
    #[arg(long, default_value_t = 5)]
    repeats: usize,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct RenderFigure {
    case: String,
    threads: usize,
    views: usize,
    elemental_px: [u32; 2],
    triangles: usize,
    light_field_px: usize,
    /// Median render time into a light field's buffers reused from the previous render (the
    /// steady state of a caller that renders repeatedly, [`LightField::render_into`]).
    seconds: f64,
    /// Median render time into buffers allocated for the call (a first render, page faults
    /// and all).
    first_call_seconds: f64,
    light_field_px_per_s: f64,
    /// The fraction of light-field pixels that see a surface.
    covered: f64,
}

/// The paper's case (Fig. 9, sec. 6.1): a 1920×1080, 8 um SLM under a converging wave
/// (10 mm eye box at 532 nm), 16×9 hogels with 160×160 elemental images, the bunny fitted to
/// the viewing volume; and one-pixel hogels (the reference kernel's views) on a 24×24-pixel
/// tile at the centre of the same SLM, with the same scene. Also the same renders of an empty
/// scene, which time the buffers alone (allocation and clearing), to say where the time goes.
/// Each figure is the median of `repeats` measurements of at least [`MIN_MEASURE_S`].
fn render_cases(repeats: usize) -> anyhow::Result<Vec<RenderFigure>> {
    use holodesign::display::DesignSpec;
    use holodesign::lightfield::{self, CameraLayout};
    use holodesign::scene::{self, SceneParams};
    let base = DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("1920x1080".into()),
        wavelength_nm: Some(vec![532.0]),
        illumination: Some("spherical".into()),
        hogels: Some("16x9".into()),
        depth_range_mm: Some(vec![50.0, 1000.0]),
        ..DesignSpec::default()
    };
    // The sampling that makes eq. 30 give 160 px for this hogel cone (eq. 29).
    let cone_deg = evaluate(&Design::from_spec(&base)?).hogel_cone_deg;
    let paper = DesignSpec {
        angular_sampling_ppd: Some(160.0 / cone_deg * (1.0 - 1e-9)),
        ..base.clone()
    };
    let tile = lightfield::HogelRect {
        x0: 948,
        y0: 528,
        width: 24,
        height: 24,
    };
    let mut out = Vec::new();
    let cases = [
        (
            "paper: 16x9 hogels, 160x160 elemental images, spherical",
            &paper,
            CameraLayout::Offset,
            None,
            false,
        ),
        (
            "  the same, empty scene (buffers only)",
            &paper,
            CameraLayout::Offset,
            None,
            true,
        ),
        (
            "one-pixel hogels, 24x24 tile at the centre, spherical",
            &base,
            CameraLayout::PixelHogels,
            Some(tile),
            false,
        ),
        (
            "  the same, empty scene (buffers only)",
            &base,
            CameraLayout::PixelHogels,
            Some(tile),
            true,
        ),
    ];
    for (case, spec, layout, rect, empty) in cases {
        let design = Design::from_spec(spec)?;
        let params = SceneParams::for_design(&design);
        let triangles = if empty {
            Vec::new()
        } else {
            scene::fit(&scene::builtin("bunny", &params)?, &params).triangles()
        };
        let views = lightfield::views(&design, layout, rect)?;
        let (n, px) = (views.views.len(), views.elemental_px);
        let first_call_seconds = measured_seconds(repeats, || {
            lightfield::render_triangles(&triangles, views.clone());
        });
        let mut lf = lightfield::render_triangles(&triangles, views.clone());
        let seconds = measured_seconds(repeats, || {
            lf.render_into(&triangles, &[], views.clone());
        });
        let len = lf.len();
        let covered = lf.depth.iter().filter(|d| d.is_finite()).count() as f64 / len as f64;
        out.push(RenderFigure {
            case: case.into(),
            threads: rayon::current_num_threads(),
            views: n,
            elemental_px: [px.x, px.y],
            triangles: triangles.len(),
            light_field_px: len,
            seconds,
            first_call_seconds,
            light_field_px_per_s: len as f64 / seconds,
            covered,
        });
    }
    Ok(out)
}

#[derive(Debug, Serialize)]
struct Figure {
    what: String,
    threads: usize,
    items: usize,
    median_s: f64,
    per_second: f64,
}

/// Seconds of `repeats` (at least one) timed runs of `f`, fastest first.
pub(super) fn sorted_seconds(repeats: usize, mut f: impl FnMut()) -> Vec<f64> {
    let mut times: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times
}

fn median_seconds(repeats: usize, f: impl FnMut()) -> f64 {
    let times = sorted_seconds(repeats, f);
    times[times.len() / 2]
}

/// A pool of one thread, for single-thread figures beside the global pool's.
pub(super) fn one_thread_pool() -> anyhow::Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .context("a one-thread pool")
}

pub fn run(args: BenchArgs) -> anyhow::Result<Outcome> {
    if args.what == "kernel" {
        return kernel(args.repeats, args.json);
    }
    if args.what == "reference" {
        return reference(args.repeats, args.json);
    }
    if args.what == "methods" {
        return super::bench_methods::run(&args.methods, args.json);
    }
    let (model, render) = match args.what.as_str() {
        "all" => (true, true),
        "model" => (true, false),
        "render" => (false, true),
        "propagation" => return super::bench_propagation::run(args.repeats, args.json),
        other => {
            anyhow::bail!(
                "bench: '{other}' is not one of model, render, kernel, propagation, reference, methods, all"
            )
        }
    };
    let figures = if model {
        model_figures(args.repeats)?
    } else {
        Vec::new()
    };
    let renders = if render {
        render_cases(args.repeats)?
    } else {
        Vec::new()
    };
    if args.json {
        let value = match (model, render) {
            (true, false) => serde_json::to_value(&figures)?,
            (false, true) => serde_json::to_value(&renders)?,
            _ => serde_json::json!({ "model": figures, "render": renders }),
        };
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(Outcome::Success);
    }
    println!("holodesign bench (median of {} runs)", args.repeats.max(1));
    if model {
        print_model(&figures);
    }
    for r in &renders {
        println!(
            "  render: {:<56} {:>2} threads  {} views of {}x{} px, {} triangles: {:.4} s into reused buffers ({:.4} s into new ones), {:.3e} light-field px/s ({:.1} % covered)",
            r.case,
            r.threads,
            r.views,
            r.elemental_px[0],
            r.elemental_px[1],
            r.triangles,
            r.seconds,
            r.first_call_seconds,
            r.light_field_px_per_s,
            100.0 * r.covered
        );
    }
    Ok(Outcome::Success)
}

fn model_figures(repeats: usize) -> anyhow::Result<Vec<Figure>> {
    let spec: SweepSpec = toml::from_str(include_str!("../../sweeps/pitch_vs_width.toml"))?;
    let plan = Plan::new(spec, catalogue::builtin())?;
    let designs: Vec<Design> = (0..plan.len())
        .filter_map(|i| plan.design_spec(i).ok())
        .filter_map(|s| Design::from_spec(&s).ok())
        .collect();
    let all = rayon::current_num_threads();
    let one = one_thread_pool()?;
    let mut figures = Vec::new();
    let mut measure = |what: &str, threads: usize, items: usize, f: &mut dyn FnMut()| {
        let median_s = median_seconds(repeats, f);
        figures.push(Figure {
            what: what.into(),
            threads,
            items,
            median_s,
            per_second: items as f64 / median_s,
        });
    };
    let eval_all = || {
        designs
            .par_iter()
            .map(|d| std::hint::black_box(evaluate(d)))
            .count()
    };
    measure("model: designs evaluated", 1, designs.len(), &mut || {
        one.install(eval_all);
    });
    measure("model: designs evaluated", all, designs.len(), &mut || {
        eval_all();
    });
    let rows = || {
        (0..plan.len())
            .into_par_iter()
            .map(|i| run::compute(&plan, i))
            .collect::<Vec<_>>()
    };
    measure("sweep: pitch_vs_width rows", 1, plan.len(), &mut || {
        one.install(rows);
    });
    measure("sweep: pitch_vs_width rows", all, plan.len(), &mut || {
        rows();
    });
    Ok(figures)
}

fn print_model(figures: &[Figure]) {
    let all = rayon::current_num_threads();
    {
        for f in figures {
            println!(
                "  {:<28} {:>2} thread{}  {:>7} items  {:>9.4} s  {:>12.0} /s",
                f.what,
                f.threads,
                if f.threads == 1 { " " } else { "s" },
                f.items,
                f.median_s,
                f.per_second
            );
        }
        let ratio = |what: &str| {
            let get = |t| {
                figures
                    .iter()
                    .find(|f| f.what == what && f.threads == t)
                    .map(|f| f.per_second)
            };
            get(all).zip(get(1)).map(|(a, b)| a / b)
        };
        if let (Some(a), Some(b)) = (
            ratio("model: designs evaluated"),
            ratio("sweep: pitch_vs_width rows"),
        ) {
            println!("  speed-up on {all} threads: model x{a:.2}, sweep rows x{b:.2}");
        }
    }
}

#[derive(Debug, Serialize)]
struct KernelFigure {
    kernel: String,
    threads: usize,
    pairs: u64,
    seconds: f64,
    pairs_per_s: f64,
    ns_per_pair: f64,
}

/// Tiles of the NumPy peer's workload in one job: enough that two threads share them evenly.
const KERNEL_TILES: u64 = 8;

/// The least time one kernel measurement runs (the job repeated until it has).
const MIN_MEASURE_S: f64 = 1.0;

/// The peer's wavelength (515 nm).
const KERNEL_WAVELENGTH_M: f64 = 515e-9;

/// The paper's full case: 1920×1080, RGB, 16×9 hogels with 160×160 elemental images.
const PAPER_CASE_PAIRS: f64 = 1920.0 * 1080.0 * 3.0 * 160.0 * 160.0;

/// The NumPy peer's workload (`cgh::workload::peer`), [`KERNEL_TILES`] tiles of 16×16 px each
/// summing 160×160 points, without the window, as every kernel computes it.
struct KernelJob {
    cases: Vec<(LightField, SlmGrid)>,
    phases: PhaseModel,
    options: KernelOptions,
}

impl KernelJob {
    /// Point-pixel pairs in the job.
    const PAIRS: u64 = KERNEL_TILES * 16 * 16 * 160 * 160;

    fn peer() -> anyhow::Result<KernelJob> {
        let cases = (0..KERNEL_TILES)
            .map(cgh::workload::peer)
            .collect::<Result<_, _>>()
            .map_err(|e| anyhow::anyhow!("bench: {e}"))?;
        Ok(KernelJob {
            cases,
            phases: PhaseModel::Random { seed: 1 },
            options: KernelOptions {
                window: false,
                ..KernelOptions::default()
            },
        })
    }

    fn fast(&self, lf: &LightField, grid: &SlmGrid, simd: Simd) -> Hologram {
        fast::light_field_fast(
            lf,
            grid,
            KERNEL_WAVELENGTH_M,
            self.phases,
            self.options,
            simd,
        )
    }

    fn slow(&self, lf: &LightField, grid: &SlmGrid) -> Hologram {
        cgh::light_field(lf, grid, KERNEL_WAVELENGTH_M, self.phases, self.options)
    }

    /// The tiles in parallel, as a frame's hogels are (each tile's rows are parallel too).
    fn run_fast(&self, simd: Simd) {
        self.cases.par_iter().for_each(|(lf, grid)| {
            std::hint::black_box(self.fast(lf, grid, simd));
        });
    }

    fn run_slow(&self) {
        for (lf, grid) in &self.cases {
            std::hint::black_box(self.slow(lf, grid));
        }
    }

    /// The fast kernel's field error against the f64 twin on the same job: the largest
    /// |E − E_f64| over the pixels of a tile over that tile's rms |E_f64|, worst tile.
    fn rel_error_vs_f64(&self, simd: Simd) -> f64 {
        self.cases
            .iter()
            .map(|(lf, grid)| {
                let exact = self.slow(lf, grid);
                let fast = self.fast(lf, grid, simd);
                let rms = (exact.field.iter().map(|z| z.norm_sqr()).sum::<f64>()
                    / exact.field.len() as f64)
                    .sqrt();
                let worst = fast
                    .field
                    .iter()
                    .zip(&exact.field)
                    .map(|(a, b)| (a - b).norm())
                    .fold(0.0, f64::max);
                worst / rms
            })
            .fold(0.0, f64::max)
    }
}

/// Seconds per run of `f`: the job repeated until [`MIN_MEASURE_S`] has passed, the time over
/// the runs; the median of `repeats` such measurements.
fn measured_seconds(repeats: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut per_run: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            let mut runs = 0u32;
            while runs == 0 || start.elapsed().as_secs_f64() < MIN_MEASURE_S {
                f();
                runs += 1;
            }
            start.elapsed().as_secs_f64() / f64::from(runs)
        })
        .collect();
    per_run.sort_by(f64::total_cmp);
    per_run[per_run.len() / 2]
}

/// The kernels timed on the job: the fast one on the widest SIMD on all threads (first: the
/// figure reported) and on one, on no SIMD, and the slow f64 twin once.
fn kernel_figures(
    job: &KernelJob,
    simd: Simd,
    repeats: usize,
) -> anyhow::Result<Vec<KernelFigure>> {
    let all = rayon::current_num_threads();
    let one = one_thread_pool()?;
    let pairs = KernelJob::PAIRS;
    let figure = |kernel: String, threads: usize, seconds: f64| KernelFigure {
        kernel,
        threads,
        pairs,
        seconds,
        pairs_per_s: pairs as f64 / seconds,
        ns_per_pair: seconds * 1e9 / pairs as f64,
    };
    Ok(vec![
        figure(
            format!("fast f32 ({simd:?})"),
            all,
            measured_seconds(repeats, || job.run_fast(simd)),
        ),
        figure(
            format!("fast f32 ({simd:?})"),
            1,
            measured_seconds(repeats, || one.install(|| job.run_fast(simd))),
        ),
        figure(
            "fast f32 (Baseline)".to_string(),
            all,
            measured_seconds(repeats, || job.run_fast(Simd::Baseline)),
        ),
        figure(
            "slow f64 (scalar twin)".into(),
            all,
            median_seconds(1, || job.run_slow()),
        ),
    ])
}

/// What `bench kernel` measured.
struct KernelReport {
    figures: Vec<KernelFigure>,
    /// Measurements per figure (the median reported).
    repeats: usize,
    rel_error_vs_f64: f64,
    /// The NumPy peer's printed line and pairs per second, when it ran.
    peer: Option<(String, f64)>,
}

impl KernelReport {
    /// The fast kernel's rate on all threads.
    fn best(&self) -> f64 {
        self.figures[0].pairs_per_s
    }

    fn json(&self) -> serde_json::Value {
        let best = self.best();
        let peer_rate = self.peer.as_ref().map(|p| p.1);
        serde_json::json!({
            "kernel": self.figures[0].kernel,
            "pairs": KernelJob::PAIRS,
            "pairs_per_s": best,
            "ns_per_pair": self.figures[0].ns_per_pair,
            "threads": rayon::current_num_threads(),
            "one_thread_pairs_per_s": self.figures[1].pairs_per_s,
            "thread_scaling": best / self.figures[1].pairs_per_s,
            "measure_s_at_least": MIN_MEASURE_S,
            "median_of": self.repeats,
            "rel_error_vs_f64": self.rel_error_vs_f64,
            "speedup_vs_numpy_peer": peer_rate.map(|r| best / r),
            "kernels": self.figures,
            "numpy_peer_pairs_per_s": peer_rate,
            "paper_case_pairs": PAPER_CASE_PAIRS,
            "paper_case_seconds_extrapolated": PAPER_CASE_PAIRS / best,
        })
    }

    fn print(&self) {
        let (pairs, best) = (KernelJob::PAIRS, self.best());
        println!(
            "holodesign bench kernel: the NumPy peer's workload, {KERNEL_TILES} tiles of 16x16 px x 160x160 points ({pairs} pairs); each figure the median of {} measurements of at least {MIN_MEASURE_S} s",
            self.repeats
        );
        for f in &self.figures {
            println!(
                "  {:<26} {} thread{}  {:>8.4} s  {:.3e} pairs/s  {:.2} ns/pair",
                f.kernel,
                f.threads,
                if f.threads == 1 { " " } else { "s" },
                f.seconds,
                f.pairs_per_s,
                f.ns_per_pair
            );
        }
        println!(
            "  {} threads against one: x{:.2}",
            self.figures[0].threads,
            best / self.figures[1].pairs_per_s
        );
        println!(
            "  field error of the fast kernel against f64: {:.2e} (max |E - E_f64| / rms |E_f64|)",
            self.rel_error_vs_f64
        );
        match &self.peer {
            Some((line, rate)) => println!(
                "  NumPy peer (float32, same run): {line}; fast kernel / peer = x{:.1}",
                best / rate
            ),
            None => {
                println!(
                    "  NumPy peer: not run (python3 with numpy not found; `pip install numpy`)"
                )
            }
        }
        println!(
            "  the paper's case (1920x1080, RGB, 160x160 windows, {PAPER_CASE_PAIRS:.3e} pairs) extrapolated: {:.1} s per frame here; the paper: 0.25 s on a Titan X, about an hour for the CPU baseline of Zhang et al.",
            PAPER_CASE_PAIRS / best
        );
    }
}

fn kernel(repeats: usize, json: bool) -> anyhow::Result<Outcome> {
    let job = KernelJob::peer()?;
    let simd = fast::simd();
    let figures = kernel_figures(&job, simd, repeats)?;
    let report = KernelReport {
        figures,
        repeats: repeats.max(1),
        rel_error_vs_f64: job.rel_error_vs_f64(simd),
        // On this machine in this run, when Python and NumPy are there: the median of three
        // runs (each over a second: the job is 5e7 pairs at about 2e7 pairs/s).
        peer: {
            let tiles = KERNEL_TILES.to_string();
            let args = ["--side", "160", "--tiles", &tiles, "--dtype", "float32"];
            let mut runs: Vec<(String, f64)> = (0..3)
                .filter_map(|_| numpy_peer("numpy_pointsum.py", &args, "pairs_per_s="))
                .collect();
            runs.sort_by(|a, b| a.1.total_cmp(&b.1));
            let middle = runs.len() / 2;
            runs.into_iter().nth(middle)
        },
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&report.json())?);
    } else {
        report.print();
    }
    Ok(Outcome::Success)
}

/// A NumPy peer in `shared/peers/` run with `args`: its printed line and the number after
/// `key` in it; `None` when python3 with NumPy is not there or the line has no such number.
pub(super) fn numpy_peer(script: &str, args: &[&str], key: &str) -> Option<(String, f64)> {
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/peers")
        .join(script);
    let out = std::process::Command::new("python3")
        .arg(&script)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())?;
    let line = String::from_utf8_lossy(&out.stdout).trim().to_string();
    let value = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix(key))
        .and_then(|v| v.parse::<f64>().ok())?;
    Some((line, value))
}

#[derive(Debug, Serialize)]
struct ReferenceFigure {
    case: String,
    threads: usize,
    pixels: [u32; 2],
    pupils: usize,
    wavelengths: usize,
    depths: usize,
    pupil_samples: u32,
    /// The median seconds of one site's reference (both samplings).
    seconds: f64,
    converged_db: f64,
    id: String,
}

/// The validation's reference for the prototype and the bunny (fitted), its one compared site,
/// `repeats` times; the median.
fn reference(repeats: usize, json: bool) -> anyhow::Result<Outcome> {
    use holodesign::display::{Design, DesignSpec};
    use holodesign::scene::{self, SceneParams};
    use holodesign::validate::{self, Plan};
    let design = Design::from_spec(&DesignSpec::prototype())?;
    let params = SceneParams::for_design(&design);
    let bunny = scene::fit(&scene::builtin("bunny", &params)?, &params);
    let plan = Plan {
        sites: vec![validate::Site::Centre],
        ..Plan::default()
    };
    let mut seconds = Vec::new();
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let r = validate::reference(&design, &bunny, &plan)?;
        seconds.push(r.record.seconds);
        last = Some(r);
    }
    seconds.sort_by(f64::total_cmp);
    let r = last.expect("at least one run");
    let site = r.site();
    let figure = ReferenceFigure {
        case: "prototype, bunny, the centre site".into(),
        threads: rayon::current_num_threads(),
        pixels: [site.0.width, site.0.height],
        pupils: site.1,
        wavelengths: design.wavelengths_m.len(),
        depths: site.2,
        pupil_samples: plan.pupil_samples,
        seconds: seconds[seconds.len() / 2],
        converged_db: r.record.converged_db,
        id: r.record.id.clone(),
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&figure)?);
    } else {
        println!(
            "reference, {}: {}x{} px, {} pupils x {} wavelengths x {} depths, {} pupil cells across: {:.2} s (median of {}), converged {:.1} dB, id {}",
            figure.case,
            figure.pixels[0],
            figure.pixels[1],
            figure.pupils,
            figure.wavelengths,
            figure.depths,
            figure.pupil_samples,
            figure.seconds,
            seconds.len(),
            figure.converged_db,
            figure.id
        );
    }
    Ok(Outcome::Success)
}
