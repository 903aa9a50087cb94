//! The safety sweep (issue #12): 10,000 seeded random worlds (concave polygons, rotated
//! rectangles, circles, narrow gaps), each planned by every planner and driven; every
//! path and every run checked by an independent f64 geometry (tests/support/sweep.rs), not
//! the planner's own line of sight. CI runs 300 of them (tests/safety_sweep.rs).
//!
//! ```sh
//! cargo run --release --example safety_sweep -- [--worlds 10000] [--first 0] [--json out.json]
//! ```

#[path = "../tests/support/sweep.rs"]
mod sweep;

use rayon::prelude::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str, default: u64| -> u64 {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let (worlds, first) = (arg("--worlds", 10_000), arg("--first", 0));
    let json = args
        .iter()
        .position(|a| a == "--json")
        .and_then(|i| args.get(i + 1).cloned());
    let t0 = std::time::Instant::now();
    let bar = indicatif::ProgressBar::new(worlds);
    let results: Vec<(sweep::Tally, Vec<String>)> = (first..first + worlds)
        .into_par_iter()
        .map(|seed| {
            let mut details = Vec::new();
            let t = sweep::run_case(seed, true, &mut details);
            bar.inc(1);
            (t, details)
        })
        .collect();
    bar.finish_and_clear();
    let mut total = sweep::Tally::default();
    let mut details = Vec::new();
    for (t, d) in results {
        total.add(&t);
        details.extend(d);
    }
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "| worlds | collider mismatches | paths found (6 planners) | no path | unsafe paths | wrong clearance claims | runs | runs with collisions | mover runs | mover contacts (between steps) | missed collisions | grazing validations | false valid | false collision | wrong \"no path\" | crashes | seconds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    println!(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} ({}) | {} | {} | {} | {} | {} | {} | {secs:.0} |",
        total.worlds,
        total.collider_mismatches,
        total.paths,
        total.no_path,
        total.unsafe_paths,
        total.wrong_clearance,
        total.runs,
        total.runs_with_collisions,
        total.mover_runs,
        total.mover_contacts,
        total.between_step_contacts,
        total.missed_collisions,
        total.validations,
        total.false_valid,
        total.false_collision,
        total.wrong_no_path,
        total.crashes
    );
    for d in &details {
        println!("{d}");
    }
    if let Some(path) = json {
        let doc = serde_json::json!({
            "worlds": total.worlds, "paths": total.paths, "no_path": total.no_path,
            "unsafe_paths": total.unsafe_paths, "runs": total.runs,
            "runs_with_collisions": total.runs_with_collisions,
            "missed_collisions": total.missed_collisions, "wrong_no_path": total.wrong_no_path,
            "crashes": total.crashes, "collider_mismatches": total.collider_mismatches,
            "wrong_clearance": total.wrong_clearance, "mover_runs": total.mover_runs,
            "mover_contacts": total.mover_contacts,
            "between_step_contacts": total.between_step_contacts,
            "validations": total.validations, "false_valid": total.false_valid,
            "false_collision": total.false_collision,
            "details": details, "seconds": secs,
        });
        std::fs::write(path, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
    }
    let bad = total.bad();
    std::process::exit(if bad == 0 { 0 } else { 1 });
}
