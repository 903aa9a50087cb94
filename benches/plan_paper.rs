//! `plan_paper`: the paper world under the paper's settings and under the defaults, with the
//! world-to-grid stage measured on its own (issue #2, target: colony search <= 10 ms), and a
//! whole plan of the defaults with and without the taut refinement (issue #11).

use std::hint::black_box;
use std::path::Path;

use antnav::planner::{Colony, HacoConfig, Problem};
use antnav::{Grid, World};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/paper.toml");
    let world = World::from_file(&path).unwrap();
    let grid = Grid::from_world(&world);
    let mut g = c.benchmark_group("plan_paper");
    g.sample_size(30);
    g.bench_function("world_to_grid", |b| {
        b.iter(|| {
            let w = World::from_file(&path).unwrap();
            black_box(Grid::from_world(&w).blocked_count())
        })
    });
    g.bench_function("problem_setup", |b| {
        b.iter(|| {
            let p = Problem::with_field(&world, &grid, world.spec.start, world.spec.goal).unwrap();
            black_box(p.smell().len())
        })
    });
    let problem = Problem::with_field(&world, &grid, world.spec.start, world.spec.goal).unwrap();
    for (name, config) in [
        ("colony_paper_preset", HacoConfig::paper()),
        ("colony_defaults", HacoConfig::default()),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut colony = Colony::new(&problem, config.clone());
                black_box(colony.run().best.map(|b| b.1))
            })
        });
    }
    // The same with a fresh problem each time: nothing cached from earlier runs (its
    // exact-step verdicts start empty), as in a single `antnav plan`.
    g.bench_function("problem_and_colony_paper_preset", |b| {
        b.iter(|| {
            let p = Problem::with_field(&world, &grid, world.spec.start, world.spec.goal).unwrap();
            let mut colony = Colony::new(&p, HacoConfig::paper());
            black_box(colony.run().best.map(|b| b.1))
        })
    });
    // A whole plan of the defaults (problem, colony, shortcut and the taut refinement of
    // issue #11), with and without the refinement: what it costs on the paper world.
    for (name, refine) in [
        ("plan_defaults", None),
        ("plan_defaults_unrefined", Some(false)),
    ] {
        let config = HacoConfig {
            refine,
            ..HacoConfig::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let r = antnav::Planner::on_grid(&world, &grid, config.clone())
                    .unwrap()
                    .run(world.spec.start, world.spec.goal);
                black_box(r.report.length)
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // Figures are read from the terminal; criterion's plots need system fonts.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
