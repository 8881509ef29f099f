//! `holodesign sweep` and `holodesign merge`: run sweep specs into `results/<name>/`, resume
//! interrupted runs, split them into shards and join the shards.
//!
//! Files of a sweep `NAME` in `results/NAME/`:
//! - `data.csv`: header and one row per point, in point order; written when the sweep is
//!   complete, atomically (a temporary file, then a rename), as are the charts (`*.png`);
//! - `.data.csv.partial`: while running, a `# spec <hash>` line, the header and each finished
//!   row as one appended line. A killed run leaves whole rows (and at most one cut-off line,
//!   dropped on resume); the next run computes only the points it lacks.
//! - `.data.csv.spec`: for a sweep with `[validate]`, the spec hash of `data.csv`: a re-run
//!   of the same spec and version keeps its rows instead of validating them again (`--fresh`
//!   starts over). Analytic sweeps are cheap and always recompute.
//! - `shard-K-of-N.csv` (and `.shard-K-of-N.csv.partial` while running): with `--shard K/N`,
//!   the points whose index is K modulo N, with the spec line. `merge` checks that all N
//!   shards of the same spec are there and writes exactly the `data.csv` a single run writes.

use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use holodesign::catalogue;
use holodesign::sweep::table::{self, Row};
use holodesign::sweep::{Plan, SweepSpec, charts, run};
use indicatif::ProgressBar;
use rayon::prelude::*;

use super::Outcome;
use super::output::{progress_bar, write_atomic};

/// Arguments of `sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep specs (TOML), e.g. `sweeps/*.toml`.
    #[arg(required = true, value_name = "SPEC")]
    specs: Vec<PathBuf>,
    /// Folder that receives `<name>/`.
    #[arg(long, default_value = "results", value_name = "DIR")]
    results: PathBuf,
    /// Compute only the points whose index is K modulo N (K from 0 to N−1), into
    /// `shard-K-of-N.csv`; join the shards with `merge`. `auto` takes K and N from a Slurm job
    /// array (SLURM_ARRAY_TASK_ID, _MIN, _STEP, _COUNT); `auto/N` takes K from a Kubernetes
    /// indexed job's JOB_COMPLETION_INDEX (or Slurm's) with N given.
    #[arg(long, value_name = "K/N|auto|auto/N")]
    shard: Option<String>,
    /// Ignore an interrupted run's rows and start over.
    #[arg(long)]
    fresh: bool,
    /// No progress bar (it is also hidden when stderr is not a terminal).
    #[arg(long, short)]
    quiet: bool,
    /// Write the CSV only, no charts.
    #[arg(long)]
    no_charts: bool,
}

/// Arguments of `merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The sweep spec the shards were computed from.
    #[arg(value_name = "SPEC")]
    spec: PathBuf,
    /// Folder holding `<name>/`.
    #[arg(long, default_value = "results", value_name = "DIR")]
    results: PathBuf,
    /// Write the CSV only, no charts.
    #[arg(long)]
    no_charts: bool,
}

/// A spec loaded and expanded, with where its files go.
struct Loaded {
    plan: Plan,
    name: String,
    dir: PathBuf,
    hash: String,
    columns: Vec<String>,
}

fn load(path: &Path, results: &Path) -> anyhow::Result<Loaded> {
    let text =
        fs::read_to_string(path).with_context(|| format!("sweep spec {}", path.display()))?;
    let spec: SweepSpec =
        toml::from_str(&text).with_context(|| format!("sweep spec {}", path.display()))?;
    let name = match &spec.name {
        Some(n) => n.clone(),
        None => path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .context("sweep spec: the file has no name")?,
    };
    if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
        bail!(
            "sweep spec {}: name '{name}' is not a plain folder name",
            path.display()
        );
    }
    // The hash covers the spec as parsed and the tool's version: rows from another spec or
    // another model are not resumed.
    let canonical = toml::to_string(&spec).context("sweep spec: re-serializing")?;
    let hash = table::fnv1a_hex(format!("{}\n{canonical}", env!("CARGO_PKG_VERSION")).as_bytes());
    let plan = Plan::new(spec, catalogue::builtin())
        .with_context(|| format!("sweep spec {}", path.display()))?;
    let columns = plan.columns();
    Ok(Loaded {
        plan,
        dir: results.join(&name),
        name,
        hash,
        columns,
    })
}

/// Refuse a recorded path whose first key the model's report does not have (it made every
/// row's metrics empty, with exit 0). The report's top-level keys are the same for every
/// design, so the prototype's stand for all.
fn check_record_keys(plan: &Plan) -> anyhow::Result<()> {
    use holodesign::display::{Design, DesignSpec, evaluate};
    let design = Design::from_spec(&DesignSpec::prototype())?;
    let report = serde_json::to_value(evaluate(&design))?;
    for (i, r) in plan.spec.record.iter().enumerate() {
        let first = r.path().split('.').next().unwrap_or_default();
        if report.get(first).is_none() {
            bail!(
                "record[{i}]: '{}' is not a key of the model's report (the README's JSON keys list them)",
                r.path()
            );
        }
    }
    Ok(())
}

/// The most rows one run (or shard) computes: its rows are held until `data.csv` is written.
const MAX_RUN_ROWS: usize = 10_000_000;

fn parse_shard(text: &str) -> anyhow::Result<(usize, usize)> {
    if text.starts_with("auto") {
        return shard_from_env(text, |name| std::env::var(name).ok());
    }
    let bad = || anyhow::anyhow!("shard: '{text}' is not K/N with 0 <= K < N");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Test hook: after this many rows a run stops writing and hangs, so that a test can kill it
/// at a known point (`HOLODESIGN_TEST_HALT_AFTER`). Compiled only with the `test-hooks`
/// feature, which `cargo test` turns on and a build for use never has.
#[cfg(feature = "test-hooks")]
fn halt_after() -> Option<usize> {
    std::env::var("HOLODESIGN_TEST_HALT_AFTER")
        .ok()?
        .parse()
        .ok()
}

/// Without the `test-hooks` feature a run never halts.
#[cfg(not(feature = "test-hooks"))]
fn halt_after() -> Option<usize> {
    None
}

/// Beside a validating sweep's `data.csv`: the spec hash and the SHA-256 of the `data.csv`
/// written, so that an edited `data.csv` is not resumed from.
fn data_spec_path(dir: &Path) -> PathBuf {
    dir.join(".data.csv.spec")
}

/// Rows of a finished validating run of the same spec and version (its `data.csv`, as it was
/// written), or none.
fn finished_rows(loaded: &Loaded) -> BTreeMap<usize, Row> {
    if loaded.plan.validation.is_none() {
        return BTreeMap::new();
    }
    let recorded = fs::read_to_string(data_spec_path(&loaded.dir)).unwrap_or_default();
    let Ok(bytes) = fs::read(loaded.dir.join("data.csv")) else {
        return BTreeMap::new();
    };
    if recorded.trim() != format!("{} {}", loaded.hash, table::sha256_hex(&bytes)) {
        return BTreeMap::new();
    }
    table::read_rows(&bytes, &loaded.columns)
        .map(|back| back.rows)
        .unwrap_or_default()
}

/// Rows of an interrupted run that can be kept, or none (with the reason on stderr).
fn resume(partial: &Path, loaded: &Loaded, quiet: bool) -> anyhow::Result<BTreeMap<usize, Row>> {
    let Ok(bytes) = fs::read(partial) else {
        let rows = finished_rows(loaded);
        if !rows.is_empty() && !quiet {
            eprintln!(
                "{}: resuming: {} rows of the finished run kept (--fresh recomputes them)",
                loaded.name,
                rows.len()
            );
        }
        return Ok(rows);
    };
    let say = |m: String| {
        if !quiet {
            eprintln!("{m}");
        }
    };
    match table::read_rows(&bytes, &loaded.columns) {
        Ok(back) if back.spec_hash.as_deref() == Some(&loaded.hash) => {
            if !back.rows.is_empty() {
                say(format!(
                    "{}: resuming: {} finished {} kept{}",
                    loaded.name,
                    back.rows.len(),
                    unit(loaded),
                    if back.dropped > 0 {
                        format!(", {} cut-off line dropped", back.dropped)
                    } else {
                        String::new()
                    }
                ));
            }
            if back.edited > 0 {
                say(format!(
                    "{}: {} {} of the interrupted run do not match their seal (edited); computing them again",
                    loaded.name,
                    back.edited,
                    unit(loaded)
                ));
            }
            Ok(back.rows)
        }
        Ok(_) => {
            say(format!(
                "{}: the interrupted run was for another spec or version; starting over",
                loaded.name
            ));
            Ok(BTreeMap::new())
        }
        Err(e) => {
            say(format!(
                "{}: the interrupted run's file is unusable ({e}); starting over",
                loaded.name
            ));
            Ok(BTreeMap::new())
        }
    }
}

/// What a row is, in messages.
fn unit(loaded: &Loaded) -> &'static str {
    if loaded.plan.validation.is_some() {
        "rows"
    } else {
        "points"
    }
}

/// Compute every job of `todo`, appending each finished row to `partial`. Analytic points
/// run in parallel; validations run one at a time (each is parallel inside), so that the
/// times they measure are not shared with another validation.
fn compute(
    loaded: &Loaded,
    todo: &[usize],
    partial: &mut File,
    bar: &ProgressBar,
) -> anyhow::Result<Vec<Row>> {
    let halt = halt_after();
    let sink = Mutex::new((partial, 0usize, None::<std::io::Error>));
    let one = |job: usize| {
        let rows = run::compute_job(&loaded.plan, job, &mut |note: &str| {
            bar.set_message(note.to_string())
        });
        let mut lines = Vec::new();
        for r in &rows {
            lines.extend(table::sealed_row_line(r, &loaded.hash));
        }
        let mut guard = sink.lock().expect("no writer panics");
        let (file, written, error) = &mut *guard;
        if error.is_none() {
            // One write of the job's whole lines: a kill leaves whole rows and at most one
            // cut line.
            if let Err(e) = file.write_all(&lines) {
                *error = Some(e);
            }
            *written += rows.len();
            if halt.is_some_and(|h| *written >= h) {
                let _ = file.sync_all();
                loop {
                    std::thread::park();
                }
            }
        }
        drop(guard);
        bar.inc(rows.len() as u64);
        rows
    };
    let rows: Vec<Row> = if loaded.plan.validation.is_some() {
        todo.iter().flat_map(|&j| one(j)).collect()
    } else {
        todo.par_iter().flat_map_iter(|&j| one(j)).collect()
    };
    let (_, _, error) = sink.into_inner().expect("no writer panics");
    if let Some(e) = error {
        return Err(e).context("appending to the sweep's partial file");
    }
    Ok(rows)
}

fn write_outputs(
    loaded: &Loaded,
    rows: &BTreeMap<usize, Row>,
    charts: bool,
) -> anyhow::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let data = loaded.dir.join("data.csv");
    let bytes = table::data_file(&loaded.columns, rows.values());
    write_atomic(&data, &bytes)?;
    written.push(data);
    if loaded.plan.validation.is_some() {
        write_atomic(
            &data_spec_path(&loaded.dir),
            format!("{} {}\n", loaded.hash, table::sha256_hex(&bytes)).as_bytes(),
        )?;
    }
    if charts {
        let rows: Vec<Row> = rows.values().cloned().collect();
        for spec in &loaded.plan.spec.figures {
            let figure = charts::figure(&loaded.plan, spec, &rows);
            let png = holodesign::plot::render_png(&figure)
                .with_context(|| format!("figure {}", spec.file))?;
            let path = loaded.dir.join(&spec.file);
            write_atomic(&path, &png)?;
            written.push(path);
        }
    }
    Ok(written)
}

fn run_one(path: &Path, args: &SweepArgs, shard: Option<(usize, usize)>) -> anyhow::Result<()> {
    let start = Instant::now();
    let loaded = load(path, &args.results)?;
    let plan = &loaded.plan;
    let (k, n) = shard.unwrap_or((0, 1));
    // This run's share, counted before anything is allocated for it.
    let share = plan.job_count().saturating_sub(k).div_ceil(n);
    if share.saturating_mul(plan.rows_per_job()) > MAX_RUN_ROWS {
        bail!(
            "shard: this run would compute {} rows of {}, above the limit of {MAX_RUN_ROWS} rows per run; split the sweep with --shard K/N, N at least {}",
            share.saturating_mul(plan.rows_per_job()),
            plan.row_count(),
            plan.row_count().div_ceil(MAX_RUN_ROWS)
        );
    }
    check_record_keys(plan)?;
    fs::create_dir_all(&loaded.dir)
        .with_context(|| format!("creating {}", loaded.dir.display()))?;
    let (partial, target) = match shard {
        None => (
            loaded.dir.join(".data.csv.partial"),
            loaded.dir.join("data.csv"),
        ),
        Some((k, n)) => (
            loaded.dir.join(format!(".shard-{k}-of-{n}.csv.partial")),
            loaded.dir.join(format!("shard-{k}-of-{n}.csv")),
        ),
    };
    let mut rows = if args.fresh {
        BTreeMap::new()
    } else {
        resume(&partial, &loaded, args.quiet)?
    };
    let mine: Vec<usize> = (k..plan.job_count()).step_by(n).collect();
    let todo: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|&j| plan.job_rows(j).any(|r| !rows.contains_key(&r)))
        .collect();
    // A job is kept whole or computed again.
    rows.retain(|&r, _| {
        let j = plan.job_of_row(r);
        r < plan.row_count()
            && shard.is_none_or(|(k, n)| j % n == k)
            && todo.binary_search(&j).is_err()
    });
    let mine_rows = mine.len() * plan.rows_per_job();

    // Start the partial file afresh with the rows kept, so that a cut-off line never sits in
    // the middle of it.
    write_atomic(
        &partial,
        &table::sealed_file(&loaded.hash, &loaded.columns, rows.values()),
    )?;
    let mut file = OpenOptions::new()
        .append(true)
        .open(&partial)
        .with_context(|| format!("opening {}", partial.display()))?;

    let bar = progress_bar(mine_rows as u64, unit(&loaded), args.quiet);
    bar.set_prefix(loaded.name.clone());
    bar.set_position((mine_rows - todo.len() * plan.rows_per_job()) as u64);
    let computed = compute(&loaded, &todo, &mut file, &bar)?;
    bar.finish_and_clear();
    drop(file);
    let fresh = computed.len();
    for r in computed {
        rows.insert(r.index, r);
    }

    let written = match shard {
        None => write_outputs(&loaded, &rows, !args.no_charts)?,
        Some(_) => {
            let bytes = table::sealed_file(&loaded.hash, &loaded.columns, rows.values());
            write_atomic(&target, &bytes)?;
            vec![target]
        }
    };
    fs::remove_file(&partial).with_context(|| format!("removing {}", partial.display()))?;
    let errors = rows
        .values()
        .filter(|r| r.cells.last().is_some_and(|e| !e.is_empty()))
        .count();
    if !args.quiet {
        eprintln!(
            "{}: {} {} ({} computed, {} resumed{}) in {:.2} s -> {}",
            loaded.name,
            rows.len(),
            unit(&loaded),
            fresh,
            rows.len() - fresh,
            if errors > 0 {
                format!(", {errors} refused by the model: see the error column")
            } else {
                String::new()
            },
            start.elapsed().as_secs_f64(),
            written
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}

/// `--shard auto` or `auto/N`: this task's K and N from the scheduler's environment (`var`
/// reads it). A Slurm job array gives K as (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) /
/// SLURM_ARRAY_TASK_STEP (a minimum of 0 and a step of 1 when unset) and N as
/// SLURM_ARRAY_TASK_COUNT; a Kubernetes indexed job gives K as JOB_COMPLETION_INDEX, and N
/// must be given (`auto/N`). Refused when neither is set, or when a given N disagrees with
/// Slurm's count.
fn shard_from_env(
    text: &str,
    var: impl Fn(&str) -> Option<String>,
) -> anyhow::Result<(usize, usize)> {
    let given = match text.strip_prefix("auto").unwrap_or(text) {
        "" => None,
        rest => Some(
            rest.strip_prefix('/')
                .and_then(|n| n.trim().parse::<usize>().ok())
                .filter(|&n| n > 0)
                .ok_or_else(|| {
                    anyhow::anyhow!("shard: '{text}' is not auto or auto/N with N at least 1")
                })?,
        ),
    };
    let number = |name: &str| -> anyhow::Result<Option<usize>> {
        var(name)
            .map(|v| {
                v.trim().parse::<usize>().map_err(|_| {
                    anyhow::anyhow!("shard: {name}='{v}' is not a whole number (--shard {text})")
                })
            })
            .transpose()
    };
    let (k, n) = if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        let count = number("SLURM_ARRAY_TASK_COUNT")?;
        let n = match (count, given) {
            (Some(c), Some(g)) if c != g => bail!(
                "shard: --shard {text} gives {g} shards, but the Slurm array has SLURM_ARRAY_TASK_COUNT={c}"
            ),
            (Some(c), _) => c,
            (None, Some(g)) => g,
            (None, None) => bail!(
                "shard: SLURM_ARRAY_TASK_ID is set but not SLURM_ARRAY_TASK_COUNT; give the count with --shard auto/N"
            ),
        };
        let offset = id.checked_sub(min).ok_or_else(|| {
            anyhow::anyhow!("shard: SLURM_ARRAY_TASK_ID={id} is below SLURM_ARRAY_TASK_MIN={min}")
        })?;
        (offset / step, n)
    } else if let Some(index) = number("JOB_COMPLETION_INDEX")? {
        let n = given.ok_or_else(|| {
            anyhow::anyhow!(
                "shard: JOB_COMPLETION_INDEX={index} gives this task's index but not the count: use --shard auto/N (N the job's completions)"
            )
        })?;
        (index, n)
    } else {
        bail!(
            "shard: --shard {text} needs a scheduler's task index, and neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor JOB_COMPLETION_INDEX (a Kubernetes indexed job) is set; give --shard K/N"
        )
    };
    if n == 0 || k >= n {
        bail!("shard: the scheduler gives shard {k} of {n} (--shard {text}): K must be below N");
    }
    Ok((k, n))
}

pub fn run(args: SweepArgs) -> anyhow::Result<Outcome> {
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    for spec in &args.specs {
        run_one(spec, &args, shard)?;
    }
    Ok(Outcome::Success)
}

pub fn merge(args: MergeArgs) -> anyhow::Result<Outcome> {
    let loaded = load(&args.spec, &args.results)?;
    let entries =
        fs::read_dir(&loaded.dir).with_context(|| format!("reading {}", loaded.dir.display()))?;
    let mut shards: BTreeMap<usize, BTreeMap<usize, PathBuf>> = BTreeMap::new();
    for entry in entries {
        let path = entry?.path();
        let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
            continue;
        };
        let Some(kn) = name
            .strip_prefix("shard-")
            .and_then(|s| s.strip_suffix(".csv"))
        else {
            continue;
        };
        if let Some((k, n)) = kn.split_once("-of-")
            && let (Ok(k), Ok(n)) = (k.parse::<usize>(), n.parse::<usize>())
        {
            shards.entry(n).or_default().insert(k, path);
        }
    }
    let (n, files) = match shards.len() {
        0 => bail!(
            "merge: no shard-K-of-N.csv files in {}",
            loaded.dir.display()
        ),
        1 => shards.pop_first().expect("one entry"),
        _ => bail!(
            "merge: {} holds shards of several splits ({}); remove the stale ones",
            loaded.dir.display(),
            shards
                .keys()
                .map(|n| format!("of-{n}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let missing: Vec<String> = (0..n)
        .filter(|k| !files.contains_key(k))
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        bail!("merge: shards {} of {n} are missing", missing.join(", "));
    }
    let mut rows = BTreeMap::new();
    for (k, path) in &files {
        let bytes = fs::read(path).with_context(|| format!("reading {}", path.display()))?;
        let back = table::read_rows(&bytes, &loaded.columns)
            .with_context(|| format!("merge: {}", path.display()))?;
        if back.spec_hash.as_deref() != Some(&loaded.hash) {
            bail!(
                "merge: {} was computed from another spec or version",
                path.display()
            );
        }
        if back.dropped > 0
            || back.edited > 0
            || back
                .rows
                .keys()
                .any(|&i| loaded.plan.job_of_row(i) % n != *k)
        {
            bail!(
                "merge: {} is damaged or not shard {k} of {n}",
                path.display()
            );
        }
        rows.extend(back.rows);
    }
    if rows.len() != loaded.plan.row_count() {
        bail!(
            "merge: the shards hold {} of the sweep's {} {}",
            rows.len(),
            loaded.plan.row_count(),
            unit(&loaded)
        );
    }
    let written = write_outputs(&loaded, &rows, !args.no_charts)?;
    eprintln!(
        "{}: merged {n} shards, {} points -> {}",
        loaded.name,
        rows.len(),
        written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(Outcome::Success)
}

#[cfg(test)]
mod tests {
    use super::shard_from_env;

    fn with(vars: &[(&str, &str)], text: &str) -> Result<(usize, usize), String> {
        let vars: Vec<(String, String)> = vars
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        shard_from_env(text, |name| {
            vars.iter().find(|(k, _)| k == name).map(|(_, v)| v.clone())
        })
        .map_err(|e| e.to_string())
    }

    #[test]
    fn auto_takes_the_shard_from_slurm_or_a_kubernetes_indexed_job() {
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        assert_eq!(with(&slurm, "auto"), Ok((1, 3)));
        assert_eq!(with(&slurm, "auto/3"), Ok((1, 3)));
        // `--array=1-5:2` (tasks 1, 3, 5): task 5 is the third.
        let stepped = [
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        assert_eq!(with(&stepped, "auto"), Ok((2, 3)));
        assert_eq!(with(&[("JOB_COMPLETION_INDEX", "7")], "auto/8"), Ok((7, 8)));
    }

    #[test]
    fn auto_refuses_what_the_environment_does_not_give() {
        let refused = |vars: &[(&str, &str)], text: &str, says: &str| {
            let e = with(vars, text).unwrap_err();
            assert!(e.starts_with("shard: ") && e.contains(says), "{e}");
        };
        refused(&[], "auto", "neither SLURM_ARRAY_TASK_ID");
        refused(&[("JOB_COMPLETION_INDEX", "2")], "auto", "--shard auto/N");
        refused(
            &[("JOB_COMPLETION_INDEX", "8")],
            "auto/8",
            "K must be below N",
        );
        refused(
            &[("JOB_COMPLETION_INDEX", "x")],
            "auto/8",
            "JOB_COMPLETION_INDEX='x'",
        );
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        refused(&slurm, "auto/4", "SLURM_ARRAY_TASK_COUNT=3");
        refused(&slurm, "auto/0", "N at least 1");
        refused(&slurm, "automatic", "is not auto or auto/N");
        refused(
            &[("SLURM_ARRAY_TASK_ID", "2")],
            "auto",
            "SLURM_ARRAY_TASK_COUNT",
        );
        refused(
            &[
                ("SLURM_ARRAY_TASK_ID", "0"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ],
            "auto",
            "below SLURM_ARRAY_TASK_MIN",
        );
    }
}
