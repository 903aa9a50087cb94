//! `batch_paper`: full runs (plan with the default planner + simulation) of the paper world
//! in parallel on all cores (issue #5, target: 1000 runs within 60 s on 2 cores). One
//! sample is 100 runs; multiply by 10 for the 1000-run figure.

use std::hint::black_box;
use std::path::Path;

use antnav::runs::batch;
use antnav::runs::job::JobOptions;
use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;

fn bench(c: &mut Criterion) {
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/paper.toml");
    let opts = JobOptions::default();
    let mut g = c.benchmark_group("batch_paper");
    g.sample_size(10);
    g.bench_function("100_full_runs", |b| {
        b.iter(|| {
            let ok = (1..=100u64)
                .into_par_iter()
                .map(|seed| batch::run_one(&input, seed, &opts))
                .filter(|r| r.reached_goal)
                .count();
            assert_eq!(ok, 100);
            black_box(ok)
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    // Figures are read from the terminal; criterion's plots need system fonts.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
