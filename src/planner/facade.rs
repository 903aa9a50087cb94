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
//! The map, the robot and the query are apart: the obstacles are the world's colliders (they
//! do not depend on the robot), a [`RobotSpec`] is a value of its own
//! ([`Planner::for_robot`]; [`Planner::new`] takes the world file's `[robot]`), and each query
//! names its own start and goal. One world serves any number of robots, untouched:
//!
//! ```
//! use antnav::{PlanConfig, Planner, RobotSpec, World};
//! let world = World::from_file(std::path::Path::new("worlds/paper.toml"))?;
//! let wide = Planner::new(&world, PlanConfig::default())?
//!     .plan(world.start(), world.goal())
//!     .expect("a path for the file's robot");
//! let slim = Planner::for_robot(&world, RobotSpec::disc(1.0, 0.2), PlanConfig::default())?
//!     .plan(world.start(), world.goal())
//!     .expect("a path for the smaller robot");
//! assert!(slim.length() <= wide.length());
//! assert_eq!(slim.report.robot_radius, 1.0);
//! # Ok::<(), antnav::Error>(())
//! ```

use std::borrow::Cow;
use std::time::Instant;

use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::math::Vec2;
use crate::path::Path;
use crate::world::{RobotSpec, World};

use super::pipeline::{self, Context};
use super::{Budget, ColonyMemory, Fallback, HacoConfig, Outcome, PlanReport, PlanResult};

/// The planner's settings: the algorithm (HACO, its variants, the baselines) and the colony's
/// parameters. `PlanConfig::default()` is antnav's measured default, `PlanConfig::paper()`
/// the paper's own settings.
pub type PlanConfig = HacoConfig;

/// A planner for one world: the grid rasterised from its colliders once, reused by every
/// query. The one door to every algorithm ([`super::GlobalPlanner`]) and every stage of a
/// plan: the CLI, the runs, the benches and the examples all plan through it.
pub struct Planner<'w> {
    world: &'w World,
    robot: RobotSpec,
    grid: Cow<'w, Grid>,
    /// Wall time of rasterising the grid, ms (0 for a grid handed over): reported by the
    /// first query only, as the grid is reused by the rest.
    grid_ms: f64,
    /// Whether a query has reported `grid_ms` yet.
    grid_reported: std::sync::atomic::AtomicBool,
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
    pub fn length(&self) -> f64 {
        self.path.length()
    }

    /// What found the path where the colony's own search did not (see [`Fallback`]).
    pub fn fallback(&self) -> Option<Fallback> {
        self.report.fallback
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
    /// Rasterise `world`'s colliders into the grid inflated for the world file's own robot
    /// (its `[robot]` table) and keep `config`.
    pub fn new(world: &'w World, config: PlanConfig) -> Result<Self> {
        Self::for_robot(world, world.spec.robot.clone(), config)
    }

    /// [`Planner::new`] for `robot` instead of the world file's: the grid is grown by its
    /// radius + safety, and every query's start and goal must keep that far from the
    /// obstacles. The world is not changed.
    pub fn for_robot(world: &'w World, robot: RobotSpec, config: PlanConfig) -> Result<Self> {
        robot.check()?;
        check(&config)?;
        let t = Instant::now();
        let grid = Grid::for_robot(world, &robot);
        Ok(Planner {
            world,
            grid: Cow::Owned(grid),
            grid_ms: t.elapsed().as_secs_f64() * 1e3,
            grid_reported: Default::default(),
            robot,
            config,
        })
    }

    /// A planner on `grid`, rasterised from `world` before for the world file's robot, and
    /// shared: many plans on one map, in parallel, rasterise it once. Its reports' `grid_ms`
    /// is 0.
    pub fn on_grid(world: &'w World, grid: &'w Grid, config: PlanConfig) -> Result<Self> {
        Self::on_grid_for(world, world.spec.robot.clone(), grid, config)
    }

    /// [`Planner::on_grid`] for `robot`, whose radius + safety `grid` must be grown by
    /// ([`Grid::for_robot`]).
    pub fn on_grid_for(
        world: &'w World,
        robot: RobotSpec,
        grid: &'w Grid,
        config: PlanConfig,
    ) -> Result<Self> {
        robot.check()?;
        check(&config)?;
        if (grid.inflation - robot.inflation()).abs() > 1e-12 * robot.inflation().max(1.0) {
            return Err(Error::input(format!(
                "the grid is grown by {}, the robot's radius + safety is {}: rasterise it \
                 with Grid::for_robot",
                grid.inflation,
                robot.inflation()
            )));
        }
        Ok(Planner {
            world,
            robot,
            grid: Cow::Borrowed(grid),
            grid_ms: 0.0,
            grid_reported: Default::default(),
            config,
        })
    }

    /// The grid, for a caller that keeps it after the plans (pictures, replays).
    pub fn into_grid(self) -> Grid {
        self.grid.into_owned()
    }

    /// The world planned in.
    pub fn world(&self) -> &'w World {
        self.world
    }

    /// Every stage's result for a path from `start` to `goal` within the settings'
    /// `time_limit` (from now): the report (whatever the outcome), the records it is
    /// derived from, the colony's run and the smell area for pictures. Unlike
    /// [`Planner::plan`], the ends are not checked first: a robot replanning from where it
    /// stands may be nearer an obstacle than radius + safety.
    pub fn run(&self, start: Vec2, goal: Vec2) -> PlanResult {
        self.run_with(start, goal, &Budget::seconds(self.config.time_limit), None)
    }

    /// [`Planner::run`] within `budget` (deadline and cancellation), starting the colony
    /// from the pheromone in `memory` where it fits this grid (warm replanning, issue #5)
    /// and leaving this plan's there; `None` keeps none (on a 2000 x 2000 grid a copy is
    /// 48 MB).
    pub fn run_with(
        &self,
        start: Vec2,
        goal: Vec2,
        budget: &Budget,
        memory: Option<&mut Option<ColonyMemory>>,
    ) -> PlanResult {
        use std::sync::atomic::Ordering::Relaxed;
        let first = !self.grid_reported.swap(true, Relaxed);
        let cx = Context {
            world: self.world,
            grid: &self.grid,
            robot_radius: self.robot.radius,
            config: &self.config,
            grid_ms: if first { self.grid_ms } else { 0.0 },
        };
        let mut result = pipeline::plan(&cx, (start, goal), budget, memory);
        if self.robot.footprint.is_some() {
            super::footprint::finish(
                self.world,
                &self.robot,
                &self.config,
                (start, goal),
                budget,
                &mut result,
                self.robot.drive.car().is_none(),
            );
        }
        if let Some(car) = self.robot.drive.car() {
            super::car::finish(
                self.world,
                &self.robot,
                car,
                &self.grid,
                (start, goal),
                budget,
                &mut result,
            );
        }
        result
    }

    /// The robot every query plans for.
    pub fn robot(&self) -> &RobotSpec {
        &self.robot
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
        self.plan_within(start, goal, &Budget::seconds(self.config.time_limit))
    }

    /// [`Planner::plan`] within `budget`: a deadline of its own, or a flag another thread
    /// raises to cancel it.
    pub fn plan_within(
        &self,
        start: Vec2,
        goal: Vec2,
        budget: &Budget,
    ) -> std::result::Result<Plan, NoPath> {
        let text = |e: Error| match e {
            Error::Input { what, .. } => what,
            other => other.to_string(),
        };
        // A footprint robot's ends need room for the disc inside it (the disc round it is
        // stage 1's robot only; see `super::footprint`).
        let inflation = self.robot.end_inflation();
        self.world
            .check_endpoint_for(start, "start", inflation)
            .map_err(|e| NoPath::StartBlocked(text(e)))?;
        self.world
            .check_endpoint_for(goal, "goal", inflation)
            .map_err(|e| NoPath::GoalBlocked(text(e)))?;
        let report = self.run_with(start, goal, budget, None).report;
        let why = report.reason.clone().unwrap_or_default();
        Err(match report.outcome {
            Outcome::Found => {
                return Ok(Plan {
                    path: report.path.clone(),
                    report,
                });
            }
            Outcome::Refused => NoPath::OverLimit(why),
            Outcome::Proven => NoPath::Disconnected(why),
            Outcome::TimedOut => NoPath::TimedOut(why),
            Outcome::Undecided => NoPath::Undecided(why),
        })
    }
}

/// The settings a planner refuses to be built with.
fn check(config: &PlanConfig) -> Result<()> {
    if config.ants == 0 {
        return Err(Error::input("ants: must be at least 1"));
    }
    if let Some(t) = config.time_limit
        && !(t > 0.0 && t.is_finite())
    {
        return Err(Error::input(format!("time_limit: must be > 0, got {t}")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_raised_cancel_flag_stops_the_colony_and_is_reported() {
        use std::sync::Arc;
        use std::sync::atomic::{AtomicBool, Ordering};
        let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
        // Far more iterations than the flag leaves time for, and no stagnation stop.
        let config = PlanConfig {
            iterations: 100_000,
            patience: None,
            ..PlanConfig::default()
        };
        let planner = Planner::new(&world, config).unwrap();
        let (s, g) = (world.start(), world.goal());
        // Raised before the plan: no ant sets out.
        let raised = Budget::unlimited().with_cancel(Arc::new(AtomicBool::new(true)));
        let r = planner.run_with(s, g, &raised, None).report;
        assert!(r.time_limited, "{r:?}");
        // Said as a cancel, not as a time limit of 0 s.
        assert!(
            r.notes
                .iter()
                .chain(&r.reason)
                .any(|n| n.contains("cancelled")),
            "{:?} {:?}",
            r.notes,
            r.reason
        );
        assert!(
            !r.notes
                .iter()
                .chain(&r.reason)
                .any(|n| n.contains("time limit of")),
            "{:?} {:?}",
            r.notes,
            r.reason
        );
        assert!(r.iterations.len() <= 1, "{}", r.iterations.len());
        // Raised by another thread while the colony runs: it stops with the best path so
        // far, which passed the exact gate like any other.
        let flag = Arc::new(AtomicBool::new(false));
        let budget = Budget::unlimited().with_cancel(flag.clone());
        let r = std::thread::scope(|t| {
            t.spawn(|| {
                std::thread::sleep(std::time::Duration::from_millis(100));
                flag.store(true, Ordering::Relaxed);
            });
            planner.run_with(s, g, &budget, None).report
        });
        assert!(r.time_limited && r.iterations.len() < 100_000);
        assert_eq!(r.outcome, Outcome::Found, "{:?}", r.reason);
        assert!(r.min_clearance.unwrap() >= planner.grid().inflation - world.tolerance());
    }

    #[test]
    fn the_report_is_the_records_read_in_order() {
        let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
        let planner = Planner::new(&world, PlanConfig::default()).unwrap();
        let r = planner.run(world.start(), world.goal());
        use super::super::Record;
        let kinds: Vec<&str> = r
            .records
            .iter()
            .map(|rec| match rec {
                Record::SmellArea { .. } => "smell",
                Record::Colony(_) => "colony",
                Record::Refined { .. } => "refined",
                Record::Corridor { .. } => "corridor",
                Record::Gap { .. } => "gap",
                Record::Route(_) => "route",
                Record::Queries { .. } => "queries",
                _ => "other",
            })
            .collect();
        // Set-up and search, then the finishing stages in FINISH's order, then the path.
        let pos = |k: &str| {
            kinds
                .iter()
                .position(|x| *x == k)
                .unwrap_or_else(|| panic!("no {k} record in {kinds:?}"))
        };
        assert!(
            pos("smell") < pos("colony") && pos("colony") < pos("refined"),
            "{kinds:?}"
        );
        assert!(pos("refined") < pos("route"), "{kinds:?}");
        // The report says what the records say.
        let route = r.records.iter().rev().find_map(Record::route).unwrap();
        assert_eq!(r.report.length, Some(route.length));
        assert_eq!(r.report.path.points, route.points);
        let Some(Record::Refined { gain }) = r
            .records
            .iter()
            .find(|x| matches!(x, Record::Refined { .. }))
        else {
            unreachable!()
        };
        assert_eq!(r.report.refined_gain, Some(*gain));
        assert_eq!(r.report.outcome, Outcome::Found);
        // The baselines' records: no colony, no smell area.
        let astar = Planner::new(
            &world,
            PlanConfig {
                algo: super::super::haco::Algo::Astar,
                ..PlanConfig::default()
            },
        )
        .unwrap()
        .run(world.start(), world.goal());
        assert!(
            astar
                .records
                .iter()
                .all(|x| !matches!(x, Record::Colony(_)))
        );
        assert_eq!((astar.report.ants, astar.report.random_ants), (0, 0));
    }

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

    #[test]
    fn a_robot_of_its_own_plans_as_the_same_robot_in_the_world_file_would() {
        let path = std::path::Path::new("worlds/paper.toml");
        let world = World::from_file(path).unwrap();
        let robot = RobotSpec::disc(1.0, 0.25);
        let apart = Planner::for_robot(&world, robot.clone(), PlanConfig::default())
            .unwrap()
            .plan(world.start(), world.goal())
            .unwrap();
        // The world is untouched ...
        assert_eq!(world.spec.robot.radius, 3.0);
        // ... and the plan is the one of a world whose file names that robot.
        let mut edited = World::from_file(path).unwrap();
        edited.override_robot(Some(1.0), Some(0.25), None).unwrap();
        let inside = Planner::new(&edited, PlanConfig::default())
            .unwrap()
            .plan(edited.start(), edited.goal())
            .unwrap();
        assert_eq!(apart.path, inside.path);
        assert_eq!(apart.report.robot_radius, 1.0);
        // A wider robot than the file's does not fit at the file's start: the query says so
        // for that robot, not the world's.
        let start = world.start();
        let wide = RobotSpec::disc(world.clearance(start) + 1.0, 0.0);
        let planner = Planner::for_robot(&world, wide, PlanConfig::default()).unwrap();
        assert!(matches!(
            planner.plan(start, world.goal()),
            Err(NoPath::StartBlocked(_))
        ));
    }

    #[test]
    fn a_robot_built_in_code_is_checked_like_a_robot_table() {
        let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
        for (robot, key) in [
            (RobotSpec::disc(-1.0, 0.0), "robot.radius"),
            (RobotSpec::disc(1.0, f64::NAN), "robot.safety"),
            (
                RobotSpec {
                    wheel_base: Some(0.0),
                    ..RobotSpec::disc(1.0, 0.0)
                },
                "robot.wheel_base",
            ),
            (
                RobotSpec {
                    start_heading_deg: Some(f64::INFINITY),
                    ..RobotSpec::disc(1.0, 0.0)
                },
                "robot.start_heading_deg",
            ),
        ] {
            let e = Planner::for_robot(&world, robot, PlanConfig::default())
                .err()
                .unwrap_or_else(|| panic!("{key} accepted"));
            assert!(e.to_string().contains(key), "{e}");
        }
    }

    #[test]
    fn the_finer_grids_of_the_fallback_are_grown_for_the_planners_robot() {
        use crate::world::{Shape, WorldSpec};
        // A wall at x = 50 with a gap 6 wide; the file's robot is a point, the planner's a
        // disc of 2.5 with its safety, for which the grid of cell 2 closes the gap and only
        // a finer grid finds it. That grid must be grown for the disc, not for the point.
        let wall = |y0: f64, y1: f64| Shape::Rectangle {
            center: Vec2::new(50.0, (y0 + y1) / 2.0),
            size: Vec2::new(4.0, y1 - y0),
            angle_deg: 0.0,
        };
        let world = World::new(
            WorldSpec::new("gap", 100.0, 80.0)
                .with_cell(2.0)
                .with_start(Vec2::new(10.0, 40.0))
                .with_goal(Vec2::new(90.0, 40.0))
                .with_shapes([wall(-1.0, 41.2), wall(47.2, 81.0)]),
        )
        .unwrap();
        let planner =
            Planner::for_robot(&world, RobotSpec::disc(2.0, 0.5), PlanConfig::default()).unwrap();
        let plan = planner.plan(world.start(), world.goal()).unwrap();
        assert_eq!(plan.fallback(), Some(Fallback::FinerGrid));
        let pts = &plan.path.points;
        assert!(
            pts.windows(2)
                .all(|s| world.segment_clearance(s[0], s[1]) >= 2.5 - 1e-4),
            "{pts:?}"
        );
    }
}
