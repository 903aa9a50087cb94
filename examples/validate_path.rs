//! Check a path from another planner against the world's colliders, with the library alone.
//!
//! `cargo run --release --example validate_path [-- WORLD PATH_FILE]`. Without arguments it
//! checks two paths of its own on the paper world: a straight line through the obstacles and
//! antnav's own plan.

use std::path::Path;

use antnav::math::Vec2;
use antnav::path::read::{PathFormat, read_path};
use antnav::validate::{Checks, Validator};
use antnav::{PlanConfig, Planner, World};

fn report(name: &str, v: &antnav::validate::Validation) {
    println!(
        "{name}: {:?}, length {:.2}, min clearance {:.2} (radius {})",
        v.verdict, v.length, v.min_clearance, v.radius
    );
    for p in v.problems.iter().take(3) {
        println!("  {p}");
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if let [_, world, path] = &args[..] {
        let world = antnav::maps::load_world(Path::new(world))?;
        let file = read_path(Path::new(path), PathFormat::Auto)?;
        let v = Validator::new(&world).validate(&file.points, &Checks::default());
        report(path, &v);
        std::process::exit(if v.valid { 0 } else { 1 });
    }
    let world = World::from_file(Path::new("worlds/paper.toml"))?;
    let validator = Validator::new(&world);
    let straight = [world.start(), world.goal()];
    report(
        "straight line",
        &validator.validate(&straight, &Checks::default()),
    );
    let plan = Planner::new(&world, PlanConfig::default())?.plan(world.start(), world.goal())?;
    report(
        "antnav's plan",
        &validator.validate(&plan.path.points, &Checks::default()),
    );
    // A path that starts a little off the start is refused unless the tolerance allows it.
    let mut shifted: Vec<Vec2> = plan.path.points.clone();
    shifted[0] += Vec2::new(0.5, 0.0);
    let loose = Checks {
        start_tolerance: Some(1.0),
        ..Checks::default()
    };
    report(
        "shifted start, 1.0 tolerance",
        &validator.validate(&shifted, &loose),
    );
    Ok(())
}
