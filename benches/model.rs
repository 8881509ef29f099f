//! Throughput of the analytic model: designs evaluated per second, for one design and for a
//! sweep's worth of points on one thread and on all threads (rayon).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use holodesign::catalogue;
use holodesign::display::{Design, DesignSpec, evaluate};
use holodesign::sweep::{Plan, SweepSpec, run};
use rayon::prelude::*;

fn plan() -> Plan {
    let text = include_str!("../sweeps/pitch_vs_width.toml");
    let spec: SweepSpec = toml::from_str(text).expect("the shipped spec parses");
    Plan::new(spec, catalogue::builtin()).expect("the shipped spec is valid")
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("model");
    let prototype = Design::from_spec(&DesignSpec::prototype()).unwrap();
    group.throughput(Throughput::Elements(1));
    group.bench_function("evaluate prototype", |b| {
        b.iter(|| evaluate(std::hint::black_box(&prototype)))
    });

    let plan = plan();
    let points: Vec<usize> = (0..plan.len()).step_by(40).collect();
    group.throughput(Throughput::Elements(points.len() as u64));
    group.bench_function("sweep rows, 1 thread", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|&i| run::compute(&plan, i))
                .collect::<Vec<_>>()
        })
    });
    let threads = rayon::current_num_threads();
    group.bench_function(format!("sweep rows, {threads} threads"), |b| {
        b.iter(|| {
            points
                .par_iter()
                .map(|&i| run::compute(&plan, i))
                .collect::<Vec<_>>()
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
