//! Planners over the inflated grid, with exact line of sight against the world.
//!
//! [`Planner`] is the one door: built once per world and robot, it answers
//! `plan(start, goal)` with a typed [`Plan`] or [`NoPath`]. Behind it every algorithm
//! implements [`GlobalPlanner`] (the colony, A*, Theta*, the exact optimum), and a plan's
//! stages (set-up, search, finish, fallback ladder, exact gate) run in the order
//! `pipeline.rs` lists, each leaving a typed [`Record`] that the [`PlanReport`] is derived
//! from.

pub mod baselines;
mod budget;
pub mod car;
pub mod corridor;
mod distance_field;
mod facade;
mod fallback;
pub mod footprint;
pub(crate) mod gaps;
pub(crate) mod haco;
mod los;
mod memory;
mod moves;
mod pipeline;
mod problem;
mod record;
pub mod refine;
mod report;
mod search;
mod smell;
pub(crate) mod speed;

use crate::grid::Grid;
use crate::math::Vec2;
use crate::world::World;
pub use budget::Budget;
pub use distance_field::DistanceField;
pub use facade::{NoPath, Plan, PlanConfig, Planner};
pub use fallback::Fallback;
pub use haco::{
    Algo, AreaShape, ChoiceRule, Colony, ColonyOutcome, DEFAULT_PATIENCE, HacoConfig, Heuristic,
    IterationStats, NeighbouringArea, Pheromone, Walk, WalkEnd,
};
pub use los::LineOfSight;
pub use memory::ColonyMemory;
pub use moves::Moves;
pub use problem::{Problem, Unsolvable};
pub use record::{ColonyRun, Outcome, Record, Route};
pub use report::{GridReport, PlanReport};
pub use search::{AStar, Found, GlobalPlanner, Haco, Optimal, Searched, ThetaStar};
pub use smell::SmellArea;

/// Everything a plan produced, for reports and pictures.
pub struct PlanResult {
    /// What `antnav plan --json` prints, derived from `records`.
    pub report: PlanReport,
    /// What each stage did, in order.
    pub records: Vec<Record>,
    /// The colony's run (walks, convergence, neighbouring area) on the caller's grid; `None`
    /// for the grid baselines and for a problem found unsolvable at set-up.
    pub colony: Option<ColonyOutcome>,
    /// The smell area's cells (for pictures).
    pub smell: Option<Vec<bool>>,
}

/// The exact gate of every plan (issue #41, `pipeline`'s last stage) on a report made
/// elsewhere: where its path comes closer than radius + safety (less the world's
/// tolerance) to a collider, it is replaced by the exact-edge grid A* path, shortcut
/// (`repaired: true`), or the report says no path. For a checker's tests: hand it a bad
/// path and see it caught.
pub fn exact_gate(world: &World, grid: &Grid, ends: (Vec2, Vec2), report: &mut PlanReport) {
    let route = report.found.then(|| Route {
        points: report.path.points.clone(),
        length: report.length.unwrap_or_default(),
        clearance: report.min_clearance.unwrap_or(f64::NEG_INFINITY),
    });
    let budget = Budget::unlimited();
    let found =
        route.and_then(|r| pipeline::gate_route(world, grid, &report.algo, ends, &budget, &r));
    if let Some(record) = found {
        report.apply(&record);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Obstacle, RobotSpec, Shape, WorldSpec};

    /// A wall across the world at x = 50 with one gap from y = `lo` to `hi`; disc radius +
    /// safety = 2.5, cell 2.
    fn gap_world(lo: f64, hi: f64) -> World {
        let wall = |y0: f64, y1: f64| Obstacle {
            name: None,
            shape: Shape::Rectangle {
                center: Vec2::new(50.0, (y0 + y1) / 2.0),
                size: Vec2::new(4.0, y1 - y0),
                angle_deg: 0.0,
            },
        };
        World::new(WorldSpec {
            name: "gap".into(),
            description: None,
            width: 100.0,
            height: 80.0,
            cell: 2.0,
            start: Vec2::new(10.0, 40.0),
            goal: Vec2::new(90.0, 40.0),
            robot: RobotSpec {
                radius: 2.0,
                safety: 0.5,
                ..Default::default()
            },
            obstacles: vec![wall(-1.0, lo), wall(hi, 81.0)],
            unmapped: Vec::new(),
            movers: Vec::new(),
            units: None,
        })
        .unwrap()
    }

    /// Whether the plan on the world's grid alone found a path, and the whole plan's report.
    fn plan_gap(lo: f64, hi: f64) -> (bool, PlanReport) {
        let w = gap_world(lo, hi);
        let g = Grid::from_world(&w);
        let config = HacoConfig::default();
        let (s, e) = (w.spec.start, w.spec.goal);
        let alone = pipeline::on_grid(&w, &g, (s, e), &config, &Budget::unlimited(), None);
        let full = Planner::on_grid(&w, &g, config).unwrap().run(s, e).report;
        (alone.route.is_some(), full)
    }

    #[test]
    fn merge_collinear_drops_only_points_inside_straight_runs() {
        let v = |x: f64, y: f64| Vec2::new(x, y);
        let pts = [
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0),
            v(2.0, 3.0),
            v(2.0, 2.0),
        ];
        // The run along x and the run up x = 2 lose their inner points; the turn back down
        // (a reversal, not a straight run) is kept.
        assert_eq!(
            report::merge_collinear(&pts),
            vec![v(0.0, 0.0), v(2.0, 0.0), v(2.0, 3.0), v(2.0, 2.0)]
        );
    }

    #[test]
    fn a_gap_the_grid_misses_is_found_on_a_finer_grid() {
        // The gap is 6 wide: disc centres fit in y (43.7, 44.7), where no centre of a
        // 2-cell lies (43, 45), but one of a 1-cell does (44.5).
        let (alone, full) = plan_gap(41.2, 47.2);
        assert!(!alone);
        assert!(full.found, "{:?}", full.reason);
        assert_eq!(full.fallback, Some(Fallback::FinerGrid));
        assert_eq!(full.grid.cell, 1.0);
        let w = gap_world(41.2, 47.2);
        let pts = &full.path.points;
        assert_eq!((pts[0], *pts.last().unwrap()), (w.spec.start, w.spec.goal));
        // Clear by the exact distance, as the validator measures it. (Not by parry's
        // time-of-impact sweep: the taut path runs along the wall's top edge through the
        // gap, 2.5008 from it, and the sweep calls that a hit at 2.5.)
        assert!(
            pts.windows(2)
                .all(|s| w.segment_clearance(s[0], s[1]) >= 2.5),
            "{pts:?}"
        );
        // Through the gap: the path crosses x = 50 between its sides.
        let cross = pts
            .windows(2)
            .find(|s| (s[0].x - 50.0) * (s[1].x - 50.0) <= 0.0)
            .unwrap();
        let t = (50.0 - cross[0].x) / (cross[1].x - cross[0].x);
        let y = cross[0].y + t * (cross[1].y - cross[0].y);
        assert!(y > 43.7 && y < 44.7, "{y}");
    }

    #[test]
    fn no_path_is_proven_where_the_disc_cannot_pass_and_undecided_where_it_only_just_cannot() {
        // A gap of 3 for a disc of 5: the 1-cell grid's outer approximation proves it.
        let (_, r) = plan_gap(38.5, 41.5);
        assert!(!r.found);
        assert!(r.no_path_proven, "{:?}", r.reason);
        assert!(r.reason.as_deref().unwrap().contains("cannot be reached"));
        // A gap of 4.98: no finite grid proves that, so the answer says it is undecided.
        let (_, r) = plan_gap(37.51, 42.49);
        assert!(!r.found && !r.no_path_proven);
        assert!(
            r.reason.as_deref().unwrap().contains("undecided"),
            "{:?}",
            r.reason
        );
        // Neither claim is made where a path exists: the 6-gap above.
        let (_, r) = plan_gap(41.2, 47.2);
        assert!(r.found && !r.no_path_proven);
    }

    #[test]
    fn a_gap_too_tight_for_every_grid_falls_to_the_visibility_graph() {
        // 5.05 for a disc of 5: centres fit in y (39.975, 40.025), between those of every
        // grid tried (cell 2, 1, 0.5); start and goal face the gap.
        let (alone, r) = plan_gap(37.475, 42.525);
        assert!(!alone);
        assert!(r.found, "{:?}", r.reason);
        assert_eq!(r.fallback, Some(Fallback::VisibilityGraph));
        let w = gap_world(37.475, 42.525);
        assert!(w.path_hit(&r.path.points, 2.5).is_none());
        assert!(r.min_clearance.unwrap() >= 2.5 - 1e-4);
    }
}
