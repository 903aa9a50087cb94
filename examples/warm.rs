//! Diagnostic: how warm-started ants end their walks after an obstacle appears on the trail.
//! `cargo run --release --example warm`

use antnav::math::Vec2;
use antnav::planner::{Colony, Problem};
use antnav::planner::{HacoConfig, WalkEnd};
use antnav::world::{Obstacle, Shape};
use antnav::{Grid, World};

fn main() {
    let mut world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
    let grid = Grid::from_world(&world);
    let cfg = HacoConfig::default();
    let mut mem = None;
    let r = antnav::Planner::on_grid(&world, &grid, cfg.clone())
        .unwrap()
        .run_with(
            world.spec.start,
            world.spec.goal,
            &antnav::planner::Budget::unlimited(),
            Some(&mut mem),
        );
    println!("first plan {:?}", r.report.length);
    world
        .add_obstacle(Obstacle {
            name: Some("box".into()),
            shape: Shape::Circle {
                center: Vec2::new(232.0, 142.0),
                radius: 12.0,
            },
        })
        .unwrap();
    let grid2 = Grid::from_world(&world);
    let start = Vec2::new(85.0, 191.0);
    let p = Problem::new(&world, &grid2, start, world.spec.goal).unwrap();
    let mut m = mem.unwrap();
    let changed = (0..grid2.len())
        .filter(|&c| grid2.is_blocked(c) != m.blocked[c])
        .count();
    println!("changed cells {changed}");
    let mut c = Colony::new(
        &p,
        HacoConfig {
            iterations: 1,
            ..cfg
        },
    );
    m.pheromone
        .reset_cells((0..grid2.len()).filter(|&c| grid2.is_blocked(c) != m.blocked[c]));
    c.warm_start(m.pheromone.clone(), m.moves);
    let out = c.run();
    for w in &out.last_walks {
        let end = match w.end {
            WalkEnd::Smell(_) => "smell",
            WalkEnd::DeadEnd => "dead",
            WalkEnd::TooLong => "long",
            WalkEnd::Unsafe => "unsafe",
            WalkEnd::TimedOut => "timed-out",
        };
        println!(
            "ant {} random {} steps {} end {} at {:?}",
            w.ant,
            w.random,
            w.cells.len(),
            end,
            grid2.center(*w.cells.last().unwrap())
        );
    }
}
