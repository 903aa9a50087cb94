//! Plan a path and drive it, with the library alone.
//!
//! `cargo run --release --example plan_path [-- WORLD]` (default `worlds/paper.toml`; any
//! input `antnav plan` takes: a world file, a Moving AI map, a ROS map YAML).

use std::path::Path;

use antnav::{PlanConfig, Planner, SimConfig, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let input = std::env::args()
        .nth(1)
        .unwrap_or("worlds/paper.toml".into());
    let mut world = antnav::maps::load_world(Path::new(&input))?;
    // The planner rasterises the colliders once; it can answer many queries.
    let planner = Planner::new(&world, PlanConfig::default())?;
    let plan = planner.plan(world.start(), world.goal())?;
    println!(
        "{}: {} waypoints, length {:.2}, planned in {:.1} ms",
        world.spec.name,
        plan.path.points.len(),
        plan.length(),
        plan.report.plan_ms
    );
    let run = Simulation::new(&mut world, &plan.path, SimConfig::default()).run();
    println!(
        "driven: reached the goal {}, {} collisions, {:.1} s",
        run.reached_goal(),
        run.collisions().len(),
        run.time_s
    );
    Ok(())
}
