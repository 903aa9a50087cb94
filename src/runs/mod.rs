//! Runs built on the planner and the simulation: what-if scenarios, one job (plan, drive,
//! report), batches of jobs, planner benchmarks, and the paper's experiment.

pub mod batch;
pub mod bench;
pub mod experiment;
pub mod job;
pub mod manifest;
pub mod resume;
pub mod scenario;
pub mod sensing;
