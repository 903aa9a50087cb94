#![forbid(unsafe_code)]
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
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let mut world = antnav::World::from_file(std::path::Path::new("worlds/paper.toml"))?;
//!     let planner = antnav::Planner::new(&world, antnav::PlanConfig::default())?; // the grid, once
//!     let plan = planner.plan(world.start(), world.goal())?; // Result<Plan, NoPath>
//!     let run = antnav::Simulation::new(&mut world, &plan.path, antnav::SimConfig::default()).run();
//!     assert!(run.reached_goal() && run.collisions().is_empty());
//!     Ok(())
//! }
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
#[cfg(feature = "render")]
pub mod render;
pub mod runs;
pub mod settings;
pub mod sim;
pub mod synth;
pub mod validate;
pub mod world;

pub use error::{Error, Result};
pub use grid::Grid;
pub use named::Named;
pub use path::Path;
pub use planner::{Budget, Fallback, NoPath, Outcome, Plan, PlanConfig, Planner};
pub use sim::{SimConfig, SimOutcome, Simulation};
pub use world::{RobotSpec, World};

/// What most programs need, in one line: `use antnav::prelude::*;`.
///
/// ```
/// use antnav::prelude::*;
/// let world = World::from_file(std::path::Path::new("worlds/paper.toml"))?;
/// let planner = Planner::new(&world, PlanConfig::default())?;
/// let budget = Budget::seconds(Some(30.0));
/// let plan = planner.plan_within(world.start(), world.goal(), &budget).expect("a path");
/// assert_eq!(plan.report.outcome, Outcome::Found);
/// # Ok::<(), Error>(())
/// ```
pub mod prelude {
    pub use crate::math::Vec2;
    pub use crate::{
        Budget, Error, Fallback, Grid, NoPath, Outcome, Path, Plan, PlanConfig, Planner, Result,
        RobotSpec, SimConfig, SimOutcome, Simulation, World,
    };
}
