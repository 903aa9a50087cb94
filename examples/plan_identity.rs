//! Plan identity check (issue #14): 100 plans across the shipped worlds (25 seeds each of
//! paper, clutter, zigzag and u_trap, HACO defaults), their JSON reports without the
//! timings, hashed; the baselines' plans (A*, Theta*, optimal) once per world; and the
//! shipped worlds' and scenarios' runs, driven (outcome and trajectory). A refactor that changes no behaviour prints the same digest before
//! and after.
//!
//! `cargo run --release --example plan_identity [-- --dump DIR]` (DIR gets one file per plan)

use std::path::Path;

use sha2::{Digest, Sha256};

use antnav::planner::haco::Algo;
use antnav::{PlanConfig, Planner, World};

/// Keys that measure time, not behaviour.
const TIMINGS: [&str; 4] = ["plan_ms", "grid_ms", "search_ms", "colony_ms"];

/// The report of one plan of `world` with `config`, as compact JSON without the timings.
fn plan_text(world: &World, config: PlanConfig, what: &str) -> Result<String, antnav::Error> {
    let planner = Planner::new(world, config)?;
    let report = match planner.plan(world.start(), world.goal()) {
        Ok(plan) => plan.report,
        Err(why) => panic!("{what}: {why}"),
    };
    let mut json = serde_json::to_value(&report).expect("a report serialises");
    if let Some(map) = json.as_object_mut() {
        for key in TIMINGS {
            map.remove(key);
        }
    }
    Ok(serde_json::to_string(&json).expect("json"))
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
        let job = antnav::job::run(Path::new(input), &antnav::job::JobOptions::default())?;
        let outcome = job.outcome.expect("every shipped input has a path");
        let mut json = serde_json::to_value(&outcome).expect("an outcome serialises");
        if let Some(map) = json.as_object_mut() {
            map.remove("sim_ms");
        }
        runs.update(serde_json::to_string(&json).expect("json").as_bytes());
    }
    println!("7 runs: {}", hex(&runs.finalize()));
    Ok(())
}
