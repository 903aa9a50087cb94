//! antnav: a headless mobile-robot simulator with a hybrid ant-colony (HACO) global planner.
//!
//! Data flows one way, one module per stage:
//!
//! ```text
//! world file -> World (rapier colliders) -> Grid (inflated) -> Planner (HACO, baselines)
//!            -> Path -> Simulation -> Report
//! ```

pub mod batch;
pub mod bench;
pub mod cli;
pub mod error;
pub mod experiment;
pub mod grid;
pub mod import;
pub mod input;
pub mod job;
pub mod math;
pub mod output;
pub mod path;
pub mod planner;
pub mod render;
pub mod scenario;
pub mod sim;
pub mod synth;
pub mod validate;
pub mod world;

pub use error::{Error, Result};
pub use grid::Grid;
pub use path::Path;
pub use world::World;
