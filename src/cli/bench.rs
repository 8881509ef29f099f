//! `holodesign bench`: measured throughput, printed. The analytic model: designs evaluated per
//! second on one thread and on all threads, and sweep rows (design, evaluation, CSV cells) per
//! second, over the points of the shipped `pitch_vs_width` sweep. Figures are medians of
//! repeated runs in this process; compare them as ratios measured in the same run.

use std::time::Instant;

use anyhow::Context;
use clap::Args;
use holodesign::catalogue;
use holodesign::display::{Design, evaluate};
use holodesign::sweep::{Plan, SweepSpec, run};
use rayon::prelude::*;
use serde::Serialize;

use super::Outcome;

/// Arguments of `bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Repetitions per figure (the median is reported).
    #[arg(long, default_value_t = 5)]
    repeats: usize,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct Figure {
    what: String,
    threads: usize,
    items: usize,
    median_s: f64,
    per_second: f64,
}

fn median_seconds(repeats: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

pub fn run(args: BenchArgs) -> anyhow::Result<Outcome> {
    let spec: SweepSpec = toml::from_str(include_str!("../../sweeps/pitch_vs_width.toml"))?;
    let plan = Plan::new(spec, catalogue::builtin())?;
    let designs: Vec<Design> = (0..plan.len())
        .filter_map(|i| plan.design_spec(i).ok())
        .filter_map(|s| Design::from_spec(&s).ok())
        .collect();
    let all = rayon::current_num_threads();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .context("a one-thread pool")?;
    let mut figures = Vec::new();
    let mut measure = |what: &str, threads: usize, items: usize, f: &mut dyn FnMut()| {
        let median_s = median_seconds(args.repeats, f);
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
    if args.json {
        println!("{}", serde_json::to_string_pretty(&figures)?);
    } else {
        println!("holodesign bench (median of {} runs)", args.repeats.max(1));
        for f in &figures {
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
    Ok(Outcome::Success)
}
