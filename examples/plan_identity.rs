//! Plan identity check (issue #14): 100 plans across the shipped worlds (25 seeds each of
//! paper, clutter, zigzag and u_trap, HACO defaults), their JSON reports without the
//! timings, hashed. A refactor that changes no behaviour prints the same digest before
//! and after.
//!
//! `cargo run --release --example plan_identity [-- --dump DIR]` (DIR gets one file per plan)

use std::path::Path;

use sha2::{Digest, Sha256};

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
    let digest = all.finalize();
    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
    println!("100 plans: {hex}");
    Ok(())
}
