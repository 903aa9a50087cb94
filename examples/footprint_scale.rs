//! A footprint against the disc on large maps (issue #35): seeded Nav2-like block maps
//! (`antnav::synth::blocks`, 10 % blocks of up to 10 cells, 5 cm cells), corner to corner,
//! (half way into the free corners), A* and HACO, for a disc of radius r and for a 2 : 1.2 rectangle whose corners are at r
//! (the same disc round it), each planned on its own grid (built once, not timed). Prints a
//! Markdown table for BENCHMARKS.md: the plan's wall time (best of three), the footprint's
//! stage and the ratio.
//!
//! `cargo run --release --example footprint_scale [-- 500,1000,2000]`

use antnav::planner::{Algo, HacoConfig};
use antnav::world::{Footprint, RobotSpec};
use antnav::{Grid, Planner, synth};

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "500,1000,2000".into())
        .split(',')
        .map(|s| s.parse().expect("a size"))
        .collect();
    println!(
        "| grid | algo | disc ms | footprint ms | footprint / disc | stage | disc length | footprint length |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let r = 0.1;
    let (a, b) = (r / (1.0f64 + 0.36).sqrt(), 0.6 * r / (1.0f64 + 0.36).sqrt());
    let fp = Footprint::rectangle(2.0 * a, 2.0 * b).expect("a rectangle");
    for n in sizes {
        let map = synth::blocks(n, 0.05, 0.10, 10, 1);
        let world = map.to_world().expect("world");
        // In the corners the map keeps free (n / 20 cells), half way in: the map's own ends
        // are the corner cells, where no robot of some size fits.
        let inset = 0.5 * (n / 20).max(3) as f64 * 0.05;
        let side = n as f64 * 0.05;
        let (s, g) = (
            antnav::math::Vec2::splat(inset),
            antnav::math::Vec2::splat(side - inset),
        );
        let disc = RobotSpec::disc(r, 0.0);
        let boxy = RobotSpec::default().with_footprint(fp.clone());
        let (gd, gf) = (
            Grid::for_robot(&world, &disc),
            Grid::for_robot(&world, &boxy),
        );
        for algo in [Algo::Astar, Algo::Haco] {
            let config = HacoConfig {
                algo,
                ..HacoConfig::default()
            };
            let best = |robot: &RobotSpec, grid: &Grid| {
                (0..3)
                    .map(|_| {
                        Planner::on_grid_for(&world, robot.clone(), grid, config.clone())
                            .unwrap()
                            .run(s, g)
                            .report
                    })
                    .min_by(|a, b| a.search_ms.total_cmp(&b.search_ms))
                    .expect("three runs")
            };
            let (d, f) = (best(&disc, &gd), best(&boxy, &gf));
            println!(
                "| {n}^2 | {algo:?} | {:.1} | {:.1} | {:.2} | {} | {:.2} | {:.2} |",
                d.search_ms,
                f.search_ms,
                f.search_ms / d.search_ms,
                f.footprint.as_ref().and_then(|x| x.stage).unwrap_or("none"),
                d.length.unwrap_or(f64::NAN),
                f.length.unwrap_or(f64::NAN),
            );
        }
    }
}
