//! Plan identity check (issue #14): 100 plans across the shipped worlds (25 seeds each of
//! paper, clutter, zigzag and u_trap, HACO defaults), their JSON reports without the
//! timings, hashed; the baselines' plans (A*, Theta*, optimal) once per world; and the
//! shipped worlds' and scenarios' runs, driven (outcome and trajectory); and the plans that
//! climb the fallback ladder (all8, the grid A*, finer grids, the visibility graph, a
//! proven and an undecided no-path), which no shipped world's defaults reach. A refactor
//! that changes no behaviour prints the same digests before and after.
//!
//! `cargo run --release --example plan_identity [-- --dump DIR]` (DIR gets one file per plan)

use std::path::Path;

use sha2::{Digest, Sha256};

use antnav::planner::Algo;
use antnav::{PlanConfig, Planner, World};

/// Keys that measure time, not behaviour.
const TIMINGS: [&str; 4] = ["plan_ms", "grid_ms", "search_ms", "colony_ms"];

/// The report of one plan of `world` with `config`, as compact JSON without the timings.
fn plan_text(world: &World, config: PlanConfig, what: &str) -> Result<String, antnav::Error> {
    let planner = Planner::new(world, config)?;
    match planner.plan(world.start(), world.goal()) {
        Ok(plan) => Ok(report_text(&plan.report)),
        Err(why) => panic!("{what}: {why}"),
    }
}

/// The report or the reason there is none, as [`plan_text`] writes it.
fn outcome_text(world: &World, config: PlanConfig) -> Result<String, antnav::Error> {
    let planner = Planner::new(world, config)?;
    Ok(match planner.plan(world.start(), world.goal()) {
        Ok(plan) => report_text(&plan.report),
        Err(why) => format!("{why:?}"),
    })
}

/// A wall across a 100 x 80 world at x = 50 with one gap from y = `lo` to `hi`, for a disc
/// of radius 2 with safety 0.5 on a grid of cell 2 (the planner's unit tests' world).
fn gap_world(lo: f64, hi: f64) -> Result<World, antnav::Error> {
    use antnav::math::Vec2;
    use antnav::world::{Shape, WorldSpec};
    let wall = |y0: f64, y1: f64| Shape::Rectangle {
        center: Vec2::new(50.0, (y0 + y1) / 2.0),
        size: Vec2::new(4.0, y1 - y0),
        angle_deg: 0.0,
    };
    World::new(
        WorldSpec::new("gap", 100.0, 80.0)
            .with_cell(2.0)
            .with_start(Vec2::new(10.0, 40.0))
            .with_goal(Vec2::new(90.0, 40.0))
            .with_robot(2.0, 0.5)
            .with_shapes([wall(-1.0, lo), wall(hi, 81.0)]),
    )
}

/// A report as compact JSON without the timings.
fn report_text(report: &antnav::planner::PlanReport) -> String {
    let mut json = serde_json::to_value(report).expect("a report serialises");
    if let Some(map) = json.as_object_mut() {
        for key in TIMINGS {
            map.remove(key);
        }
    }
    serde_json::to_string(&json).expect("json")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let dump = args
        .iter()
        .position(|a| a == "--dump")
        .and_then(|i| args.get(i + 1));
    let hex = |d: &[u8]| -> String { d.iter().map(|b| format!("{b:02x}")).collect() };
    let mut all = Sha256::new();
    let mut baselines = Sha256::new();
    for name in ["paper", "clutter", "zigzag", "u_trap"] {
        let world = World::from_file(Path::new(&format!("worlds/{name}.toml")))?;
        for seed in 1..=25u64 {
            let config = PlanConfig {
                seed,
                ..PlanConfig::default()
            };
            let text = plan_text(&world, config, &format!("{name} seed {seed}"))?;
            all.update(text.as_bytes());
            if let Some(dir) = dump {
                std::fs::create_dir_all(dir)?;
                std::fs::write(format!("{dir}/{name}-{seed}.json"), &text)?;
            }
        }
        // The baselines once per world (they take no seed).
        for algo in [Algo::Astar, Algo::Thetastar, Algo::Optimal] {
            let config = PlanConfig {
                algo,
                ..PlanConfig::default()
            };
            let text = plan_text(&world, config, &format!("{name} {algo:?}"))?;
            baselines.update(text.as_bytes());
            if let Some(dir) = dump {
                std::fs::write(format!("{dir}/base-{name}-{algo:?}.json"), &text)?;
            }
        }
    }
    println!("100 plans: {}", hex(&all.finalize()));
    println!("12 baseline plans: {}", hex(&baselines.finalize()));
    // Runs: every shipped world and scenario planned and driven, seed 1, the outcome and
    // its whole trajectory.
    let mut runs = Sha256::new();
    for input in [
        "worlds/paper.toml",
        "worlds/clutter.toml",
        "worlds/zigzag.toml",
        "worlds/u_trap.toml",
        "worlds/scenarios/paper_blocked.toml",
        "worlds/scenarios/zigzag_blocked.toml",
        "worlds/scenarios/clutter_moves.toml",
    ] {
        let job =
            antnav::runs::job::run(Path::new(input), &antnav::runs::job::JobOptions::default())?;
        let outcome = job.outcome.expect("every shipped input has a path");
        let mut json = serde_json::to_value(&outcome).expect("an outcome serialises");
        if let Some(map) = json.as_object_mut() {
            map.remove("sim_ms");
        }
        runs.update(serde_json::to_string(&json).expect("json").as_bytes());
    }
    println!("7 runs: {}", hex(&runs.finalize()));
    // The fallback ladder: u_trap's all8 switch and (forward ants only, 5 iterations) the
    // grid A*; the gap worlds' finer grid, visibility graph, proof and undecided answer.
    let mut ladder = Sha256::new();
    let mut rung = 0;
    let mut keep = |text: &str| {
        rung += 1;
        if let Some(dir) = dump {
            let _ = std::fs::write(format!("{dir}/ladder-{rung}.txt"), text);
        }
    };
    let u_trap = World::from_file(Path::new("worlds/u_trap.toml"))?;
    let forward = PlanConfig {
        moves: antnav::planner::Moves::Forward3,
        iterations: 5,
        ..PlanConfig::default()
    };
    for config in [PlanConfig::default(), forward] {
        let t = outcome_text(&u_trap, config)?;
        keep(&t);
        ladder.update(t.as_bytes());
    }
    for (lo, hi) in [(41.2, 47.2), (37.475, 42.525), (38.5, 41.5), (37.51, 42.49)] {
        for seed in 1..=3u64 {
            let config = PlanConfig {
                seed,
                ..PlanConfig::default()
            };
            let t = outcome_text(&gap_world(lo, hi)?, config)?;
            keep(&t);
            ladder.update(t.as_bytes());
        }
    }
    let sealed = World::from_file(Path::new("worlds/sealed.toml"))?;
    let t = outcome_text(&sealed, PlanConfig::default())?;
    keep(&t);
    ladder.update(t.as_bytes());
    println!("15 fallback plans: {}", hex(&ladder.finalize()));
    Ok(())
}
