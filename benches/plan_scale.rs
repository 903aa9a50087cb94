//! `plan_scale`: HACO (defaults), A* and Theta* on one fixed pair per map family of issue
//! #10, the whole plan (`planner::plan`: problem set-up, search, report) timed, the grid
//! built once outside. The Moving AI maps (maze, rooms, random) take the longest pair of
//! their `.scen` and the Nav2 map goes corner to corner, read from `../shared/data`; without
//! it, seeded synthetic maps of the same families stand in (`antnav::synth`).
//!
//! `cargo bench --bench plan_scale` (`-- maze` for one family).

use std::hint::black_box;
use std::path::{Path, PathBuf};

use antnav::maps::{self, GridMap};
use antnav::math::Vec2;
use antnav::planner::Algo;
use antnav::planner::HacoConfig;
use antnav::{Grid, World, synth};
use criterion::{Criterion, criterion_group, criterion_main};

fn shared(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(rel)
}

/// A Moving AI map and its longest `.scen` pair, or `fallback` with its corner rooms.
fn movingai(name: &str, fallback: impl FnOnce() -> GridMap) -> (String, World, Vec2, Vec2) {
    let path = shared(&format!("movingai/{name}.map"));
    if let (Ok(map), Ok(scen)) = (
        maps::read_movingai(&path),
        maps::read_scen(&path.with_extension("map.scen")),
    ) {
        let world = map.to_world().unwrap();
        let p = scen
            .iter()
            .max_by(|a, b| a.optimal.total_cmp(&b.optimal))
            .unwrap();
        let (s, g) = (
            map.centre_top(p.start.0, p.start.1),
            map.centre_top(p.goal.0, p.goal.1),
        );
        return (name.to_string(), world, s, g);
    }
    let map = fallback();
    let world = map.to_world().unwrap();
    let (s, g) = (world.spec.start, world.spec.goal);
    (format!("{} (synthetic)", map.name), world, s, g)
}

fn nav2() -> (String, World, Vec2, Vec2) {
    // The Nav2 PGMs are gzipped in ../shared/data; benches/unpack_nav2.sh unpacks them
    // into target/nav2 (the bench does not decompress).
    let yaml = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/nav2/100by100_10.yaml");
    if let Ok(map) = maps::read_ros(&yaml) {
        let world = map.to_world().unwrap();
        return (
            "nav2 100by100_10".into(),
            world,
            Vec2::new(2.0, 2.0),
            Vec2::new(98.0, 98.0),
        );
    }
    let map = synth::blocks(2000, 0.05, 0.10, 10, 1);
    let world = map.to_world().unwrap();
    let (s, g) = (world.spec.start, world.spec.goal);
    (format!("{} (synthetic)", map.name), world, s, g)
}

fn bench(c: &mut Criterion) {
    let maps = [
        movingai("maze512-2-0", || synth::maze(512, 2, 1)),
        movingai("16room_000", || synth::blocks(512, 1.0, 0.25, 1, 1)),
        movingai("random512-25-0", || synth::blocks(512, 1.0, 0.25, 1, 2)),
        nav2(),
    ];
    let families = ["maze", "rooms", "random", "nav2"];
    for ((name, world, s, g), family) in maps.iter().zip(families) {
        let grid = Grid::from_world(world);
        let mut group = c.benchmark_group(format!("plan_scale/{family}"));
        group.sample_size(10);
        eprintln!("{family}: {name}, {:?} -> {:?}", s, g);
        for algo in [Algo::Haco, Algo::Astar, Algo::Thetastar] {
            let config = HacoConfig {
                algo,
                ..HacoConfig::default()
            };
            group.bench_function(format!("{algo:?}").to_lowercase(), |b| {
                b.iter(|| {
                    let r = antnav::Planner::on_grid(world, &grid, config.clone())
                        .unwrap()
                        .run(*s, *g)
                        .report;
                    assert!(r.found);
                    black_box(r.length)
                })
            });
        }
        group.finish();
    }
}

criterion_group! {
    name = benches;
    // Figures are read from the terminal; criterion's plots need system fonts.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
