//! A what-if scenario run in-process: an obstacle lands on the path, the robot replans.
//!
//! `cargo run --release --example what_if [-- SCENARIO]` (default
//! `worlds/scenarios/paper_blocked.toml`).

use std::path::Path;

use antnav::runs::job::{self, JobOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let input = std::env::args()
        .nth(1)
        .unwrap_or("worlds/scenarios/paper_blocked.toml".into());
    let result = job::run(Path::new(&input), &JobOptions::default())?;
    println!("first plan: length {:?}", result.plan.length);
    for e in &result.events {
        println!(
            "t = {:5.1} s  {} {}{}",
            e.t,
            e.kind,
            e.obstacle,
            if e.blocked_path {
                " (blocked the path)"
            } else {
                ""
            }
        );
    }
    for r in &result.replans {
        println!(
            "t = {:5.1} s  replan ({}): length {:?}, {:.1} ms",
            r.t, r.trigger, r.length, r.plan_ms
        );
    }
    if let Some(run) = &result.outcome {
        println!(
            "end: {:?}, {} collisions",
            run.end_reason,
            run.collisions().len()
        );
    }
    Ok(())
}
