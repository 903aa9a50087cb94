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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let dump = args
        .iter()
        .position(|a| a == "--dump")
        .and_then(|i| args.get(i + 1));
    let mut all = Sha256::new();
    for name in ["paper", "clutter", "zigzag", "u_trap"] {
        let world = World::from_file(Path::new(&format!("worlds/{name}.toml")))?;
        for seed in 1..=25u64 {
            let planner = Planner::new(
                &world,
                PlanConfig {
                    seed,
                    ..PlanConfig::default()
                },
            )?;
            let report = match planner.plan(world.start(), world.goal()) {
                Ok(plan) => plan.report,
                Err(why) => panic!("{name} seed {seed}: {why}"),
            };
            let mut json = serde_json::to_value(&report).expect("a report serialises");
            if let Some(map) = json.as_object_mut() {
                for key in TIMINGS {
                    map.remove(key);
                }
            }
            let text = serde_json::to_string(&json).expect("json");
            all.update(text.as_bytes());
            if let Some(dir) = dump {
                std::fs::create_dir_all(dir)?;
                std::fs::write(format!("{dir}/{name}-{seed}.json"), &text)?;
            }
        }
    }
    let hex = |d: &[u8]| -> String { d.iter().map(|b| format!("{b:02x}")).collect() };
    println!("100 plans: {}", hex(&all.finalize()));
    // The baselines once per world (they take no seed).
    let mut baselines = Sha256::new();
    for name in ["paper", "clutter", "zigzag", "u_trap"] {
        let world = World::from_file(Path::new(&format!("worlds/{name}.toml")))?;
        for algo in [Algo::Astar, Algo::Thetastar, Algo::Optimal] {
            let planner = Planner::new(
                &world,
                PlanConfig {
                    algo,
                    ..PlanConfig::default()
                },
            )?;
            let report = match planner.plan(world.start(), world.goal()) {
                Ok(plan) => plan.report,
                Err(why) => panic!("{name} {algo:?}: {why}"),
            };
            let mut json = serde_json::to_value(&report).expect("a report serialises");
            if let Some(map) = json.as_object_mut() {
                for key in TIMINGS {
                    map.remove(key);
                }
            }
            baselines.update(serde_json::to_string(&json).expect("json").as_bytes());
        }
    }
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
