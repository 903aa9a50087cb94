#![warn(missing_docs)]
//! antnav: a headless mobile-robot simulator with a hybrid ant-colony (HACO) global planner.
//!
//! Data flows one way, one module per stage:
//!
//! ```text
//! world file -> World (rapier colliders) -> Grid (inflated) -> Planner (HACO, baselines)
//!            -> Path -> Simulation -> Report
//! ```
//!
//! From a file to a driven path:
//!
//! ```
//! let mut world = antnav::World::from_file(std::path::Path::new("worlds/paper.toml"))?;
//! let planner = antnav::Planner::new(&world, antnav::PlanConfig::default())?;
//! let plan = planner.plan(world.start(), world.goal()).expect("a path"); // Result<Plan, NoPath>
//! let run = antnav::Simulation::new(&mut world, &plan.path, antnav::SimConfig::default()).run();
//! assert!(run.reached_goal() && run.collisions().is_empty());
//! # Ok::<(), antnav::Error>(())
//! ```

pub mod error;
pub mod grid;
pub mod input;
pub mod maps;
pub mod math;
pub mod named;
pub mod output;
pub mod path;
pub mod planner;
pub mod render;
pub mod runs;
pub mod sim;
pub mod synth;
pub mod validate;
pub mod world;

/// The map importers under their earlier name ([`maps`]).
pub use maps as import;
pub use runs::{batch, bench, experiment, job, scenario};

pub use error::{Error, Result};
pub use grid::Grid;
pub use named::Named;
pub use path::Path;
pub use planner::{Fallback, NoPath, Plan, PlanConfig, Planner};
pub use sim::{SimConfig, SimOutcome, Simulation};
pub use world::{RobotSpec, World};
