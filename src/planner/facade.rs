//! The planner as a library user holds it (issue #14): built once per world (the inflated
//! grid is rasterised once), asked for as many paths as needed, answering with a typed
//! [`Plan`] or a typed [`NoPath`].
//!
//! ```
//! use antnav::{PlanConfig, Planner, World};
//! let world = World::from_file(std::path::Path::new("worlds/paper.toml"))?;
//! let planner = Planner::new(&world, PlanConfig::default())?;
//! let plan = planner.plan(world.start(), world.goal()).expect("the paper world has a path");
//! assert!(plan.length() > 0.0);
//! // A second query on the same grid, from elsewhere.
//! let other = planner.plan(antnav::math::Vec2::new(60.0, 100.0), world.goal());
//! assert!(other.is_ok());
//! # Ok::<(), antnav::Error>(())
//! ```
//!
//! The map, the robot and the query are apart: the obstacles are the world's colliders, the
//! robot's size can be set on a loaded world (the colliders do not depend on it; a planner
//! built after sees it), and each query names its own start and goal.
//!
//! ```
//! use antnav::{PlanConfig, Planner, World};
//! let mut world = World::from_file(std::path::Path::new("worlds/paper.toml"))?;
//! let wide = Planner::new(&world, PlanConfig::default())?
//!     .plan(world.start(), world.goal())
//!     .expect("a path for the file's robot");
//! world.override_robot(Some(1.0), Some(0.2), None)?; // a smaller robot, the same map
//! let slim = Planner::new(&world, PlanConfig::default())?
//!     .plan(world.start(), world.goal())
//!     .expect("a path for the smaller robot");
//! assert!(slim.length() <= wide.length());
//! # Ok::<(), antnav::Error>(())
//! ```

use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::math::Vec2;
use crate::path::Path;
use crate::world::World;

use super::{HacoConfig, PlanReport};

/// The planner's settings: the algorithm (HACO, its variants, the baselines) and the colony's
/// parameters. `PlanConfig::default()` is antnav's measured default, `PlanConfig::paper()`
/// the paper's own settings.
pub type PlanConfig = HacoConfig;

/// A planner for one world: the grid rasterised from its colliders once, reused by every
/// query.
pub struct Planner<'w> {
    world: &'w World,
    grid: Grid,
    config: PlanConfig,
}

/// A found path, with the full report (`plan --json` prints it).
#[derive(Debug, Clone)]
pub struct Plan {
    /// The path, from exactly the start to exactly the goal.
    pub path: Path,
    /// The full report, as `plan --json` prints it.
    pub report: PlanReport,
}

impl Plan {
    /// The path's length.
    pub fn length(&self) -> f32 {
        self.path.length()
    }
}

/// Why a query gave no path.
#[derive(Debug, Clone, PartialEq)]
pub enum NoPath {
    /// The start is outside the world or the disc (grown by safety) does not fit there.
    StartBlocked(String),
    /// The same for the goal.
    GoalBlocked(String),
    /// Proven: no path of the disc joins them at any resolution.
    Disconnected(String),
    /// The search found none, and could not prove there is none (gaps narrower than the
    /// finest cell tried may let one through).
    Undecided(String),
    /// The planner refused the problem over a limit (`optimal`'s visibility graph, say).
    OverLimit(String),
    /// The time limit ran out before any path was found.
    TimedOut(String),
}

impl std::fmt::Display for NoPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (what, why) = match self {
            NoPath::StartBlocked(w) => ("start blocked", w),
            NoPath::GoalBlocked(w) => ("goal blocked", w),
            NoPath::Disconnected(w) => ("no path exists", w),
            NoPath::Undecided(w) => ("no path found", w),
            NoPath::OverLimit(w) => ("refused over a limit", w),
            NoPath::TimedOut(w) => ("time limit reached", w),
        };
        write!(f, "{what}: {why}")
    }
}

impl std::error::Error for NoPath {}

impl<'w> Planner<'w> {
    /// Rasterise `world`'s colliders into the inflated grid and keep `config`.
    pub fn new(world: &'w World, config: PlanConfig) -> Result<Self> {
        if config.ants == 0 {
            return Err(Error::input("ants: must be at least 1"));
        }
        if let Some(t) = config.time_limit
            && !(t > 0.0 && t.is_finite())
        {
            return Err(Error::input(format!("time_limit: must be > 0, got {t}")));
        }
        Ok(Planner {
            world,
            grid: Grid::from_world(world),
            config,
        })
    }

    /// The inflated grid every query plans on.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The settings every query runs with.
    pub fn config(&self) -> &PlanConfig {
        &self.config
    }

    /// A path from `start` to `goal`, or why there is none.
    pub fn plan(&self, start: Vec2, goal: Vec2) -> std::result::Result<Plan, NoPath> {
        let text = |e: Error| match e {
            Error::Input { what, .. } => what,
            other => other.to_string(),
        };
        self.world
            .check_endpoint(start, "start")
            .map_err(|e| NoPath::StartBlocked(text(e)))?;
        self.world
            .check_endpoint(goal, "goal")
            .map_err(|e| NoPath::GoalBlocked(text(e)))?;
        let r = super::plan(self.world, &self.grid, start, goal, &self.config, 0.0);
        let report = r.report;
        if report.found {
            return Ok(Plan {
                path: report.path.clone(),
                report,
            });
        }
        let why = report.reason.clone().unwrap_or_default();
        Err(if report.refused {
            NoPath::OverLimit(why)
        } else if report.no_path_proven {
            NoPath::Disconnected(why)
        } else if report.time_limited {
            NoPath::TimedOut(why)
        } else {
            NoPath::Undecided(why)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_reason_is_typed() {
        let world = World::from_file(std::path::Path::new("worlds/sealed.toml")).unwrap();
        let planner = Planner::new(&world, PlanConfig::default()).unwrap();
        match planner.plan(world.start(), world.goal()) {
            Err(NoPath::Disconnected(why)) => assert!(!why.is_empty()),
            other => panic!("{other:?}"),
        }
        let inside = world
            .spec
            .obstacles
            .first()
            .map(|_| Vec2::new(-5.0, -5.0))
            .unwrap();
        assert!(matches!(
            planner.plan(inside, world.goal()),
            Err(NoPath::StartBlocked(_))
        ));
        assert!(matches!(
            planner.plan(world.start(), inside),
            Err(NoPath::GoalBlocked(_))
        ));
        assert!(
            Planner::new(
                &world,
                PlanConfig {
                    ants: 0,
                    ..PlanConfig::default()
                }
            )
            .is_err()
        );
    }
}
