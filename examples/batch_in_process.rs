//! A batch in-process: every (input, seed) pair run on all cores, summarised as
//! `antnav batch` does, without the binary.
//!
//! `cargo run --release --example batch_in_process [-- SEEDS]` (default 20; the shipped
//! worlds and one scenario).

use std::path::PathBuf;

use rayon::prelude::*;

use antnav::runs::batch::{self, RunRecord};
use antnav::runs::job::JobOptions;

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let inputs: Vec<PathBuf> = [
        "worlds/paper.toml",
        "worlds/clutter.toml",
        "worlds/scenarios/paper_blocked.toml",
    ]
    .into_iter()
    .map(PathBuf::from)
    .collect();
    let opts = JobOptions::default();
    let pairs: Vec<(PathBuf, u64)> = inputs
        .iter()
        .flat_map(|i| (1..=seeds).map(move |s| (i.clone(), s)))
        .collect();
    let records: Vec<RunRecord> = pairs
        .par_iter()
        .map(|(input, seed)| batch::run_one(input, *seed, &opts))
        .collect();
    print!("{}", batch::summary_table(&batch::summarise(&records)));
}
