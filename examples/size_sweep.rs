//! Plan time against grid size at a fixed obstacle density (issue #10): seeded Nav2-like
//! block maps (`antnav::synth::blocks`, 10 % blocks of up to 10 cells, 5 cm cells) from
//! 250^2 to 4000^2 cells, corner to corner, HACO (defaults) and A*, each planned alone on
//! a grid built once. Prints a Markdown table for BENCHMARKS.md.
//!
//! `cargo run --release --example size_sweep [-- 250,500,1000,2000,4000]`

use std::time::Instant;

use antnav::planner::Algo;
use antnav::planner::HacoConfig;
use antnav::{Grid, synth};

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "250,500,1000,2000,4000".into())
        .split(',')
        .map(|s| s.parse().expect("a size"))
        .collect();
    println!(
        "| grid | cells | grid ms | A* ms | A* ns / cell | HACO ms | HACO ns / cell | HACO / A* | A* length | HACO length |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for n in sizes {
        let map = synth::blocks(n, 0.05, 0.10, 10, 1);
        let world = map.to_world().expect("world");
        let t = Instant::now();
        let grid = Grid::from_world(&world);
        let grid_ms = t.elapsed().as_secs_f64() * 1e3;
        let (s, g) = (world.spec.start, world.spec.goal);
        let run = |algo| {
            let config = HacoConfig {
                algo,
                ..HacoConfig::default()
            };
            // Best of three: the figure of a quiet machine.
            (0..3)
                .map(|_| {
                    antnav::Planner::on_grid(&world, &grid, config.clone())
                        .unwrap()
                        .run(s, g)
                        .report
                })
                .min_by(|a, b| a.search_ms.total_cmp(&b.search_ms))
                .expect("three runs")
        };
        let (a, h) = (run(Algo::Astar), run(Algo::Haco));
        let cells = (n * n) as f64;
        println!(
            "| {n}^2 | {:.1} M | {grid_ms:.0} | {:.1} | {:.1} | {:.1} | {:.1} | {:.2} | {:.2} | {:.2} |",
            cells / 1e6,
            a.search_ms,
            a.search_ms * 1e6 / cells,
            h.search_ms,
            h.search_ms * 1e6 / cells,
            h.search_ms / a.search_ms,
            a.length.unwrap_or(f64::NAN),
            h.length.unwrap_or(f64::NAN),
        );
    }
}
