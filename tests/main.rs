//! The integration tests, one binary: each file under `tests/` is a module of it, so a fresh
//! clone compiles and links the crate's test harness once rather than once per file (issue
//! #40, CI time). Run one file's tests with `cargo test --test integration cli::`.

mod common;
mod support {
    pub mod sweep;
}

mod baselines;
mod browser;
mod cli;
mod cluster;
mod config;
mod drive_plan;
mod drive_sim;
mod exact;
mod footprint_cli;
mod footprint_exact;
mod inputs;
mod layout;
mod property;
mod quality;
mod render;
mod render_footprint;
mod safety_sweep;
mod scale;
mod scenario;
mod simulate;
mod stories;
mod validate;
