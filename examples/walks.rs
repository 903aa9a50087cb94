//! Print how the ants' walks end on a world, iteration by iteration: a diagnostic for
//! choosing colony settings.
//!
//! `cargo run --release --example walks -- worlds/paper.toml [forward3|all8]`

use antnav::planner::{Colony, Moves, Problem};
use antnav::planner::{HacoConfig, WalkEnd};
use antnav::{Grid, World};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("worlds/paper.toml");
    let moves = match args.get(2).map(String::as_str) {
        Some("all8") => Moves::All8,
        Some("forward3-diagonal") => Moves::Forward3Diagonal,
        _ => Moves::Forward3,
    };
    let world = World::from_file(std::path::Path::new(path)).expect("world");
    let grid = Grid::from_world(&world);
    let problem = Problem::new(&world, &grid, world.spec.start, world.spec.goal).expect("problem");
    println!("smell cells: {}", problem.smell().len());
    let config = HacoConfig {
        moves,
        iterations: 5,
        ..HacoConfig::paper()
    };
    let mut colony = Colony::new(&problem, config);
    let out = colony.run();
    println!(
        "area radius {:.2}, positions {:?}",
        out.area.radius, out.area.positions
    );
    for w in &out.last_walks {
        let last = *w.cells.last().unwrap();
        let end = match w.end {
            WalkEnd::Smell(_) => "smell",
            WalkEnd::DeadEnd => "dead-end",
            WalkEnd::TooLong => "too-long",
            WalkEnd::Unsafe => "unsafe",
            WalkEnd::TimedOut => "timed-out",
        };
        println!(
            "ant {:2} random {:5} steps {:4} end {:8} at {:?}",
            w.ant,
            w.random,
            w.cells.len(),
            end,
            grid.center(last)
        );
    }
}
