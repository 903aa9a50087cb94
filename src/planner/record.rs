//! What each stage of a plan did, as typed records: the pipeline ([`super::pipeline`])
//! appends one per stage that ran, and the report is derived from them in order
//! ([`super::PlanReport::derive`]). A length or a flag in a report can so be traced to the
//! one stage that set it.

use crate::math::Vec2;

use super::haco::{IterationStats, NeighbouringArea};
use super::{GridReport, Moves};

/// A found path, as the plan reports it: exactly the start and the goal at its ends, its
/// length, and its exact clearance ([`crate::world::World::path_clearance`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// The waypoints, start and goal included.
    pub points: Vec<Vec2>,
    /// The polyline's length, world units.
    pub length: f64,
    /// Exact distance from the path to the nearest collider or border, from the robot's
    /// centre.
    pub clearance: f64,
}

/// What the colony's run did (§3.9), as the report shows it.
#[derive(Debug, Clone)]
pub struct ColonyRun {
    /// One entry per iteration run.
    pub iterations: Vec<IterationStats>,
    /// The moves it ended with (all8 once `auto` fell back).
    pub moves_used: Moves,
    /// Where the ants started (§3.2).
    pub area: NeighbouringArea,
    /// The budget stopped it before its iterations or its patience ran out.
    pub time_limited: bool,
    /// Its best length stopped improving (`patience`).
    pub stagnated: bool,
    /// Wall time of its iterations, ms.
    pub elapsed_ms: f64,
    /// It started from a previous plan's pheromone.
    pub warm_started: bool,
    /// Forward ants found nothing in `probe_iterations`; all8 ants took over.
    pub fell_back_to_all8: bool,
    /// The time limit it ran under, s (for the note).
    pub time_limit: Option<f64>,
    /// What stopped it was the budget's cancel flag, not the clock.
    pub cancelled: bool,
    /// Its probe iterations (for the note).
    pub probe_iterations: usize,
}

/// One stage's record.
#[derive(Debug, Clone)]
pub enum Record {
    /// The query could not be set up on this grid: no free cell in clear sight of start or
    /// goal, or (for the colony) no grid route joins them.
    Unsolvable(String),
    /// The colony's smell area (§3.3) was computed: its size.
    SmellArea {
        /// Cells in it.
        cells: usize,
    },
    /// The colony ran.
    Colony(Box<ColonyRun>),
    /// No ant found a path; the exact-edge grid A* ran (beyond the paper, issue #2).
    ExactFallback {
        /// It found a path (then adjusted, §3.5).
        found: bool,
        /// The budget stopped it.
        timed_out: bool,
    },
    /// The taut refinement ran (issue #11).
    Refined {
        /// What it took off the length, world units.
        gain: f64,
    },
    /// The optimum's error bound: arcs as circumscribed polygons (issue #6).
    OptimalBound {
        /// The obstacles' growth.
        inflation: f64,
        /// At most this share longer than the exact optimum.
        bound: f64,
    },
    /// The corridor's second opinion (issue #11): its length, pulled tight.
    Corridor {
        /// Its length.
        length: f64,
        /// The share it took off the path, where it was shorter (and taken).
        shorter_by: Option<f64>,
        /// 1: found on the grid; k: on a k x coarser one.
        coarser: usize,
    },
    /// The second opinion through a gap the grid closes (issue #11).
    Gap {
        /// Its length.
        length: f64,
        /// The share it took off the path, where it was shorter (and taken).
        shorter_by: Option<f64>,
    },
    /// The grid plan's path.
    Route(Route),
    /// The search found no path on this grid: why.
    NoRoute {
        /// Why, for the report's `reason`.
        why: String,
        /// The budget stopped a search that might have found one.
        timed_out: bool,
    },
    /// The planner refused the problem over a limit (no claim that no path exists).
    Refused {
        /// The limit.
        why: String,
        /// The budget was spent when it refused.
        timed_out: bool,
    },
    /// The ladder's proof (issue #2): no path of the disc exists at any resolution.
    Proven {
        /// The cell of the grid whose outer approximation separates start and goal.
        cell: f64,
        /// The report's reason.
        reason: String,
    },
    /// The ladder's finer grid found a path: that plan's records, which the report is
    /// derived from, instead of those of the grid before (kept in `superseded`).
    FinerGrid {
        /// The cell of the grid that found nothing.
        from_cell: f64,
        /// The finer grid's cell.
        cell: f64,
        /// The finer grid.
        grid: GridReport,
        /// The finer plan's records.
        records: Vec<Record>,
        /// The records of the plan on the grid before.
        superseded: Vec<Record>,
    },
    /// The ladder's last resort: the straight segment or the visibility graph.
    LastResort {
        /// The finest grid tried.
        finest: f64,
        /// Which one, and how.
        how: &'static str,
        /// Its path.
        route: Route,
    },
    /// No grid found a route and none proves there is none.
    Undecided {
        /// The report's reason.
        reason: String,
    },
    /// The exact gate (issue #41) failed the path and replaced it.
    Repaired {
        /// By how much it failed.
        why: String,
        /// The exact-edge grid A* path, shortcut.
        route: Route,
    },
    /// The exact gate failed the path and found no replacement.
    Rejected {
        /// The report's reason.
        reason: String,
        /// The budget stopped the replacement's search.
        timed_out: bool,
    },
    /// Line-of-sight tests, and how many needed a parry query (diagnostics).
    Queries {
        /// Tests.
        los: u64,
        /// Parry queries among them.
        casts: u64,
    },
}

impl Record {
    /// The route this record sets, if any. A later [`Record::Rejected`] clears it, so the
    /// plan's final path is the report's (`PlanReport::path`), not the last record's
    /// route.
    pub fn route(&self) -> Option<&Route> {
        match self {
            Record::Route(r) | Record::LastResort { route: r, .. } => Some(r),
            Record::Repaired { route, .. } => Some(route),
            Record::FinerGrid { records, .. } => records.iter().rev().find_map(Record::route),
            _ => None,
        }
    }
}

/// How a plan ended: the report's `found`, `refused` and `no_path_proven` are its JSON
/// projection, and [`super::NoPath`] its typed one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// A path was found.
    Found,
    /// The planner refused the problem over a limit.
    Refused,
    /// Proven: no path of the disc exists at any resolution.
    Proven,
    /// The budget ran out before any path was found.
    TimedOut,
    /// None found, none proven impossible.
    Undecided,
}
