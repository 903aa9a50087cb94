//! Where HACO's gap to the optimum comes from, world by world (issue #11): the corridor or
//! the tautness. For the first worlds of a quality-suite family it prints, as ratios to the
//! exact optimum: HACO defaults, HACO with `--no-corridor-candidate`, that path pulled tight
//! once more (what is left of the refinement), Theta*, Theta* refined, and the coarse
//! corridor alone at 2x, 4x and 8x coarser grids with its time.
//!
//! `cargo run --release --example corridor_probe -- [large|clutter|u-trap|...] [WORLDS]`

use std::time::Instant;

use antnav::path::polyline_length;
use antnav::planner::Algo;
use antnav::planner::{HacoConfig, LineOfSight, Problem, baselines, refine};
use antnav::synth::suite::{self, Family};
use antnav::{Grid, World};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("large", String::as_str);
    let family = Family::ALL
        .into_iter()
        .find(|f| f.name() == name)
        .unwrap_or(Family::Large);
    let worlds: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20);
    println!("family {}: ratios to the exact optimum", family.name());
    for k in 1..=worlds {
        let Some(spec) = suite::world(family, k) else {
            continue;
        };
        let world = World::new(spec).expect("suite worlds are valid");
        let grid = Grid::from_world(&world);
        let (s, g) = (world.spec.start, world.spec.goal);
        let plan = |c: &HacoConfig| {
            antnav::Planner::on_grid(&world, &grid, c.clone())
                .unwrap()
                .run(s, g)
                .report
        };
        let Some(opt) = plan(&HacoConfig {
            algo: Algo::Optimal,
            ..Default::default()
        })
        .length
        else {
            continue;
        };
        let r = |l: Option<f64>| l.map_or(f64::NAN, |l| l / opt);
        let haco = plan(&HacoConfig::default());
        let colony = plan(&HacoConfig {
            corridor_candidate: Some(false),
            ..Default::default()
        });
        let los = LineOfSight::new(&world, &grid);
        let again = refine::taut(&los, &colony.path.points, grid.cell);
        let theta = plan(&HacoConfig {
            algo: Algo::Thetastar,
            ..Default::default()
        });
        let theta_refined = plan(&HacoConfig {
            algo: Algo::Thetastar,
            refine: Some(true),
            ..Default::default()
        });
        print!(
            "{k:3} haco {:.5} colony {:.5} pulled again {:.5} theta {:.5} theta refined {:.5} |",
            r(haco.length),
            r(colony.length),
            r(Some(polyline_length(&again.points))),
            r(theta.length),
            r(theta_refined.length),
        );
        for f in [2.0f64, 4.0, 8.0] {
            let t = Instant::now();
            let coarse = Grid::with_cell(&world, grid.cell * f);
            let th = Problem::new(&world, &coarse, s, g)
                .ok()
                .and_then(|p| baselines::thetastar_path(&p))
                .map(|p| polyline_length(&refine::taut(&los, &p, grid.cell).points));
            print!(
                " x{f}: {:.5} {:.1} ms",
                r(th),
                t.elapsed().as_secs_f64() * 1e3
            );
        }
        println!();
    }
}
