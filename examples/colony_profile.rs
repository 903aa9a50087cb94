//! Run the colony on a world many times, for profilers (`perf record`, callgrind), and print
//! the line-of-sight counters.
//!
//! `cargo run --release --example colony_profile -- worlds/paper.toml [paper|defaults] [runs]`
//! (`COLD=1`: a fresh `Problem` per run, so its exact-step cache starts empty; the time then
//! includes setting the problem up.)

use antnav::planner::{Colony, HacoConfig, Problem};
use antnav::{Grid, World};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("worlds/paper.toml");
    let config = match args.get(2).map(String::as_str) {
        Some("defaults") => HacoConfig::default(),
        _ => HacoConfig::paper(),
    };
    let runs: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(200);
    let world = World::from_file(std::path::Path::new(path)).expect("world");
    let grid = Grid::from_world(&world);
    let problem = Problem::new(&world, &grid, world.spec.start, world.spec.goal).expect("problem");
    let t = std::time::Instant::now();
    let mut total = 0.0;
    let cold = std::env::var_os("COLD").is_some();
    let (mut queries, mut casts) = (0, 0);
    for _ in 0..runs {
        // COLD=1: a fresh problem per run, so its exact-step cache starts empty.
        let fresh;
        let problem = if cold {
            fresh =
                Problem::new(&world, &grid, world.spec.start, world.spec.goal).expect("problem");
            &fresh
        } else {
            &problem
        };
        let mut colony = Colony::new(problem, config.clone());
        total += colony.run().best.map(|b| b.1).unwrap_or(0.0);
        if cold {
            queries += problem.los.queries();
            casts += problem.los.casts();
        }
    }
    if !cold {
        (queries, casts) = (problem.los.queries(), problem.los.casts());
    }
    let ms = t.elapsed().as_secs_f64() * 1e3 / runs as f64;
    println!(
        "{runs} runs, {ms:.2} ms each, mean length {:.2}; per run: {} LOS queries, {} parry queries",
        total / runs as f64,
        queries / runs as u64,
        casts / runs as u64
    );
}
