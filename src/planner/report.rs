//! What a plan says: the [`PlanReport`] `antnav plan --json` prints, derived from the
//! typed [`Record`]s the pipeline's stages leave, in order ([`PlanReport::derive`]).

use serde::Serialize;

use crate::grid::Grid;
use crate::math::Vec2;
use crate::path::Path;
use crate::world::World;

use super::haco::{self, HacoConfig};
use super::record::{Outcome, Record, Route};
use super::{Fallback, Moves, gaps};

/// `grid` in the JSON report.
#[derive(Debug, Clone, Serialize)]
pub struct GridReport {
    /// Number of columns (cells along x).
    pub cols: usize,
    /// Number of rows (cells along y).
    pub rows: usize,
    /// Cell side, world units.
    pub cell: f64,
    /// Share of the cells blocked by the inflated obstacles or the border, 0 to 1.
    pub blocked_fraction: f64,
    /// Radius + safety the grid was grown by.
    pub inflation: f64,
}

impl GridReport {
    /// The report's summary of `grid`.
    pub fn of(grid: &Grid) -> Self {
        GridReport {
            cols: grid.cols,
            rows: grid.rows,
            cell: grid.cell,
            blocked_fraction: grid.blocked_fraction(),
            inflation: grid.inflation,
        }
    }
}

/// What `antnav plan --json` prints. The keys named in issue #2 are a contract.
#[derive(Debug, Clone, Serialize)]
pub struct PlanReport {
    /// Name of the world planned on (its `name`).
    pub world: String,
    /// The algorithm in lowercase (`haco`, `ppaco`, `mppaco`, `astar`, `thetastar`,
    /// `optimal`), or `given` for a path read from a file ([`PlanReport::given`]).
    pub algo: String,
    /// Whether a path was found, by the algorithm or one of its fallbacks.
    pub found: bool,
    /// How the plan ended: `found`, `refused`, `proven` (no path exists), `timed-out` or
    /// `undecided`; `found`, `refused` and `no_path_proven` are its older spellings.
    pub outcome: Outcome,
    /// Length of the path; null when none was found.
    pub length: Option<f64>,
    /// First point exactly the start, last exactly the goal.
    pub path: Path,
    /// Wall time of the whole plan (grid + search), ms.
    pub plan_ms: f64,
    /// Wall time of rasterising the grid as the caller measured it, ms; 0 where the grid was
    /// built beforehand and reused.
    pub grid_ms: f64,
    /// Wall time of everything after the grid (set-up, search, fallbacks, refinement), ms.
    pub search_ms: f64,
    /// Seed of the colony's random source (`--seed`); the grid baselines do not use it.
    pub seed: u64,
    /// Start as `[x, y]`, world units.
    pub start: [f64; 2],
    /// Goal as `[x, y]`, world units.
    pub goal: [f64; 2],
    /// Moves asked for, and used in the end.
    pub moves: Moves,
    /// Moves of the last iteration: `all8` where `auto` fell back to it, else as asked.
    pub moves_used: Moves,
    /// `null`, `"all8"` (forward ants found nothing), `"astar"` (no ant found a path,
    /// the exact-edge grid A* did), `"finer-grid"` (nothing on the world's grid; the
    /// plan on a finer one found a path) or `"visibility-graph"` (nothing on any grid; the
    /// straight segment or the visibility graph over the grown obstacles found one).
    pub fallback: Option<Fallback>,
    /// Remarks for a human reader: fallbacks taken, the time limit reached, the corridor
    /// taken, `optimal`'s error bound.
    pub notes: Vec<String>,
    /// Why no path was found.
    pub reason: Option<String>,
    /// The colony was stopped by `--time-limit`; the path is the best valid one found by
    /// then (or a fallback's, if the colony had none).
    pub time_limited: bool,
    /// The colony stopped early because its best length stopped improving (`--patience`).
    pub stagnated: bool,
    /// Wall time of the colony's iterations alone (a part of what `--time-limit` bounds), ms; null
    /// for the grid searches.
    pub colony_ms: Option<f64>,
    /// With no path: whether it is proven that none exists at any resolution (see
    /// [`Grid::may_connect`]); `false` means undecided below the finest cell tried.
    pub no_path_proven: bool,
    /// With no path: the planner refused the problem (over a limit, such as the visibility
    /// graph's size for `optimal`), which says nothing about whether a path exists. The CLI
    /// exits 8 for it, not 3.
    pub refused: bool,
    /// Ants per iteration (N_ant); 0 for the grid baselines.
    pub ants: usize,
    /// How many of them choose at random (MPPACO ants, K of N); 0 for the grid baselines.
    pub random_ants: usize,
    /// The convergence record, one entry per colony iteration run; empty for the grid
    /// baselines.
    pub iterations: Vec<haco::IterationStats>,
    /// The grid the path was planned on (the finer one after a `finer-grid` fallback).
    pub grid: GridReport,
    /// Cells in the smell area (§3.3); 0 for the grid baselines.
    pub smell_cells: usize,
    /// Where the ants started (§3.2); null for the grid baselines.
    pub neighbouring_area: Option<haco::NeighbouringArea>,
    /// Parry distance from the path to the nearest obstacle or border, measured from the
    /// robot's centre (the edge clearance is this minus `robot_radius`).
    pub min_clearance: Option<f64>,
    /// The robot's radius, world units.
    pub robot_radius: f64,
    /// The unit of the world's lengths (`units` in the world file, `m` for a ROS map); null
    /// when the file names none.
    pub units: Option<String>,
    /// Whether the taut refinement ([`super::refine::taut`]) ran on the path (`--refine`).
    pub refined: bool,
    /// The length of the second opinion's corridor, pulled tight ([`super::corridor`]); null where
    /// it was not compared (cell-exact grids up to 262,144 cells, winding routes on small
    /// grids, `--no-corridor-candidate`) or found none.
    pub corridor_candidate: Option<f64>,
    /// Whether that corridor was shorter, so the path is its (`refined_gain` stays the
    /// colony path's).
    pub corridor_taken: bool,
    /// The length of the best path through a narrow gap the grid closes, pulled tight
    /// (`planner::gaps`); null where none was tried (no such gap, none through which a path could
    /// be shorter, cell-exact grids, `--no-corridor-candidate`).
    pub gap_candidate: Option<f64>,
    /// Whether that path was shorter than the colony's (and the corridor's), so the path
    /// is its.
    pub gap_taken: bool,
    /// Whether the colony started from a previous plan's pheromone (a warm replan), not τ0.
    pub warm_started: bool,
    /// Whether the path the algorithm found failed the final exact check (it came closer
    /// than radius + safety, less the world's tolerance, to a collider: issue #41) and was
    /// replaced by the exact-edge grid A* path, shortcut; a note says by how much it failed.
    pub repaired: bool,
    /// What it took off the path's length, world units (0 when it could not shorten it);
    /// null when it did not run.
    pub refined_gain: Option<f64>,
    /// Every colony setting the plan ran with (defaults, preset and flags applied), so a
    /// run can be repeated and a preset checked.
    pub config: Option<HacoConfig>,
    /// `[x, y, yaw]` for every point of `path` (yaw in radians): the heading the robot has
    /// there, facing along each segment; where it turns in place, the point appears once per
    /// heading (issue #35).
    pub poses: Vec<[f64; 3]>,
    /// A footprint robot's plan: the footprint, the stage that gave the path and the
    /// footprint's clearance ([`super::footprint`]); null for a round robot.
    pub footprint: Option<super::footprint::FootprintReport>,
    /// A car-like robot's plan (issue #36): the turning radius, the stage that gave the
    /// drivable path, its largest curvature and its reversals ([`super::car`]); null for a
    /// robot that turns in place.
    pub drive: Option<super::car::DriveReport>,
    /// Line-of-sight tests, and how many needed a parry query. Diagnostics only: with
    /// parallel ants two threads may both fill the same cache entry, so these can differ by a
    /// few between identical runs, and they are not printed in the JSON.
    #[serde(skip)]
    pub los_queries: u64,
    /// How many of `los_queries` needed a parry query (see there).
    #[serde(skip)]
    pub los_casts: u64,
}

/// The polyline with every interior point dropped that lies on the segment between its
/// neighbours (same direction, within rounding): the same set of points, so the same
/// clearance, from far fewer segment queries (a grid path has one point per cell). The
/// test allows a sine of 1e-12 between the two directions, so a dropped point lies within
/// 1e-12 of a segment's length off the merged one: far under the exactness tolerance
/// ([`World::tolerance`]); a looser 1e-6 once let a merged path's clearance differ from the
/// path's by a few millionths of its length.
pub(crate) fn merge_collinear(pts: &[Vec2]) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = Vec::with_capacity(pts.len());
    for &p in pts {
        if out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            let (u, v) = (b - a, p - b);
            if u.perp_dot(v).abs() <= 1e-12 * u.length() * v.length() && u.dot(v) > 0.0 {
                *out.last_mut().unwrap() = p;
                continue;
            }
        }
        out.push(p);
    }
    out
}

/// The query a report answers, before any stage ran: the world, the grid, the ends, the
/// settings and the robot.
pub(crate) struct Query<'a> {
    pub world: &'a World,
    pub grid: &'a Grid,
    pub start: Vec2,
    pub goal: Vec2,
    pub config: &'a HacoConfig,
    pub robot_radius: f64,
    pub grid_ms: f64,
}

impl PlanReport {
    /// The report of `query` derived from the stages' `records`, in order; `search_ms` is
    /// the wall time after the grid.
    pub(crate) fn derive(query: &Query, records: &[Record], search_ms: f64) -> Self {
        let mut report = PlanReport::empty(query);
        for r in records {
            report.apply(r);
        }
        report.search_ms = search_ms;
        report.plan_ms = query.grid_ms + search_ms;
        report
    }

    /// What one record says, written into the report.
    pub(crate) fn apply(&mut self, record: &Record) {
        match record {
            Record::Unsolvable(why) => self.reason = Some(why.clone()),
            Record::SmellArea { cells } => self.smell_cells = *cells,
            Record::Colony(run) => self.apply_colony(run),
            Record::ExactFallback { found, timed_out } => {
                if *found {
                    self.fallback = Some(Fallback::Astar);
                    self.notes.push(
                        "no ant found a valid path; the exact-edge grid A* path was adjusted \
                         instead"
                            .into(),
                    );
                }
                self.time_limited |= timed_out;
            }
            Record::Refined { gain } => {
                self.refined = true;
                self.refined_gain = Some(*gain);
            }
            Record::OptimalBound { inflation, bound } => self.notes.push(format!(
                "visibility graph over obstacles grown by {inflation}; arcs as circumscribed \
                 polygons: at most {:.3} % longer than the exact optimum, never shorter",
                100.0 * bound
            )),
            Record::Corridor { .. } | Record::Gap { .. } => self.apply_opinion(record),
            Record::Route(route) => self.set_route(route),
            Record::NoRoute { why, timed_out } => {
                self.reason = Some(why.clone());
                self.time_limited |= timed_out;
            }
            Record::Refused { why, timed_out } => {
                self.reason = Some(format!("refused, not a no-path claim: {why}"));
                self.outcome = Outcome::Refused;
                self.time_limited = *timed_out;
            }
            Record::Proven { reason, .. } => {
                self.reason = Some(reason.clone());
                self.outcome = Outcome::Proven;
            }
            Record::FinerGrid {
                from_cell,
                cell,
                grid,
                records,
                ..
            } => self.apply_finer(*from_cell, *cell, grid, records),
            Record::LastResort { finest, how, route } => {
                self.reason = None;
                self.fallback = Some(Fallback::VisibilityGraph);
                self.notes
                    .insert(0, format!("no route on grids down to cell {finest}; {how}"));
                self.set_route(route);
            }
            Record::Undecided { reason } => self.reason = Some(reason.clone()),
            Record::Repaired { .. } | Record::Rejected { .. } => self.apply_gate(record),
            Record::Queries { los, casts } => (self.los_queries, self.los_casts) = (*los, *casts),
        }
        self.settle();
    }

    /// A second opinion (issue #11): its length, and where it was shorter, the note.
    fn apply_opinion(&mut self, record: &Record) {
        match record {
            Record::Corridor {
                length,
                shorter_by,
                coarser,
            } => {
                self.corridor_candidate = Some(*length);
                if let Some(g) = shorter_by {
                    self.corridor_taken = true;
                    let on = if *coarser == 1 {
                        "on the grid".to_string()
                    } else {
                        format!("on a {coarser}x coarser grid")
                    };
                    self.notes.push(format!(
                        "the corridor Lazy Theta* found {on}, pulled tight, was {:.2} % \
                     shorter than the colony's: its path was taken",
                        100.0 * g
                    ));
                }
            }
            Record::Gap { length, shorter_by } => {
                self.gap_candidate = Some(*length);
                if let Some(g) = shorter_by {
                    self.gap_taken = true;
                    self.notes.push(format!(
                        "a path through a gap the grid closes (narrower than the disc plus {} \
                     cells), pulled tight, was {:.2} % shorter: its path was taken",
                        gaps::GAP_CELLS,
                        100.0 * g
                    ));
                }
            }
            _ => {}
        }
    }

    /// The exact gate's verdict on a path that failed it (issue #41).
    fn apply_gate(&mut self, record: &Record) {
        match record {
            Record::Repaired { why, route } => {
                self.set_route(route);
                self.repaired = true;
                self.notes.push(format!(
                    "{why}: replaced by the exact-edge grid A* path, shortcut"
                ));
            }
            Record::Rejected { reason, timed_out } => {
                self.found = false;
                self.outcome = Outcome::Undecided;
                self.path = Path::default();
                self.length = None;
                self.min_clearance = None;
                self.time_limited |= timed_out;
                self.reason = Some(reason.clone());
            }
            _ => {}
        }
    }

    /// The colony's run, as the report shows it.
    fn apply_colony(&mut self, run: &super::record::ColonyRun) {
        self.warm_started = run.warm_started;
        self.iterations = run.iterations.clone();
        self.moves_used = run.moves_used;
        self.neighbouring_area = Some(run.area.clone());
        self.time_limited = run.time_limited;
        self.colony_ms = Some(run.elapsed_ms);
        self.stagnated = run.stagnated;
        if run.cancelled {
            self.notes.push(format!(
                "cancelled after {} iterations; the best path found by then",
                run.iterations.len()
            ));
        } else if run.time_limited {
            self.notes.push(format!(
                "time limit of {} s reached after {} iterations; the best path found by then",
                run.time_limit.unwrap_or(0.0),
                run.iterations.len()
            ));
        }
        if run.fell_back_to_all8 {
            self.fallback = Some(Fallback::All8);
            self.notes.push(format!(
                "forward ants found no valid path in {} iterations; switched to all8",
                run.probe_iterations
            ));
        }
    }

    /// The finer grid's plan replaces what the grid before found (nothing): the report is
    /// that plan's, but for the settings and the timings, which stay the whole plan's.
    fn apply_finer(&mut self, from_cell: f64, cell: f64, grid: &GridReport, records: &[Record]) {
        let mut finer = self.fresh();
        finer.grid = grid.clone();
        for r in records {
            finer.apply(r);
        }
        finer.fallback = Some(Fallback::FinerGrid);
        finer.notes.insert(
            0,
            format!(
                "no route on the grid of cell {from_cell}; planned on a finer grid of cell \
                 {cell} (iterations are that plan's)"
            ),
        );
        finer.grid_ms = self.grid_ms;
        *self = finer;
    }

    /// This report with every stage's mark wiped: the query and the settings only.
    fn fresh(&self) -> Self {
        PlanReport {
            fallback: None,
            notes: Vec::new(),
            reason: None,
            time_limited: false,
            stagnated: false,
            colony_ms: None,
            iterations: Vec::new(),
            smell_cells: 0,
            neighbouring_area: None,
            moves_used: self.moves,
            refined: false,
            refined_gain: None,
            corridor_candidate: None,
            corridor_taken: false,
            gap_candidate: None,
            gap_taken: false,
            warm_started: false,
            repaired: false,
            los_queries: 0,
            los_casts: 0,
            outcome: Outcome::Undecided,
            found: false,
            length: None,
            path: Path::default(),
            min_clearance: None,
            ..self.clone()
        }
    }

    /// Record a found path.
    fn set_route(&mut self, route: &Route) {
        self.found = true;
        self.outcome = Outcome::Found;
        self.length = Some(route.length);
        self.min_clearance = Some(route.clearance);
        self.path = Path::new(route.points.clone());
        self.set_poses();
    }

    /// `poses` from `path` (the heading rule of [`crate::world::motion::poses_of`]); a
    /// caller that changes `path` calls it again.
    pub fn set_poses(&mut self) {
        self.poses = crate::world::motion::poses_of(&self.path.points, None)
            .into_iter()
            .map(|p| p.to_triple())
            .collect();
    }

    /// The JSON's flags from the outcome: one source of truth.
    fn settle(&mut self) {
        if self.found {
            self.outcome = Outcome::Found;
        } else if self.outcome == Outcome::Found {
            self.outcome = Outcome::Undecided;
        }
        if self.outcome == Outcome::Undecided && self.time_limited {
            self.outcome = Outcome::TimedOut;
        } else if self.outcome == Outcome::TimedOut && !self.time_limited {
            self.outcome = Outcome::Undecided;
        }
        self.found = self.outcome == Outcome::Found;
        self.refused = self.outcome == Outcome::Refused;
        self.no_path_proven = self.outcome == Outcome::Proven;
    }

    /// The report of a path given from outside (`simulate --path`) for `robot`: not
    /// planned, so no settings, and its own clearance.
    pub fn given(
        world: &World,
        robot: &crate::world::RobotSpec,
        grid: &Grid,
        pts: Vec<Vec2>,
        seed: u64,
    ) -> Self {
        let t = std::time::Instant::now();
        let path = Path::new(pts);
        let (s, g) = (path.points[0], *path.points.last().unwrap());
        let config = HacoConfig {
            seed,
            ..HacoConfig::default()
        };
        let query = Query {
            world,
            grid,
            start: s,
            goal: g,
            config: &config,
            robot_radius: robot.radius,
            grid_ms: 0.0,
        };
        let mut r = PlanReport::empty(&query);
        r.algo = "given".into();
        (r.config, r.ants, r.random_ants) = (None, 0, 0);
        r.set_route(&Route {
            length: path.length(),
            clearance: world.path_clearance(&path.points),
            points: path.points,
        });
        r.notes.push("path read from a file, not planned".into());
        if let Some(fp) = &robot.footprint {
            r.footprint = Some(super::footprint::FootprintReport::of(
                world,
                fp,
                None,
                &r.path.points,
            ));
        }
        r.plan_ms = t.elapsed().as_secs_f64() * 1e3;
        r
    }

    /// The report of a plan not yet made: the query, the settings and the grid.
    fn empty(q: &Query) -> Self {
        let config = q.config;
        let colony = config.algo.is_colony();
        PlanReport {
            world: q.world.spec.name.clone(),
            algo: format!("{:?}", config.algo).to_lowercase(),
            found: false,
            length: None,
            path: Path::default(),
            plan_ms: 0.0,
            grid_ms: q.grid_ms,
            search_ms: 0.0,
            seed: config.seed,
            start: [q.start.x, q.start.y],
            goal: [q.goal.x, q.goal.y],
            moves: config.moves,
            moves_used: config.moves,
            fallback: None,
            notes: Vec::new(),
            reason: None,
            time_limited: false,
            stagnated: false,
            colony_ms: None,
            no_path_proven: false,
            refused: false,
            config: colony.then(|| config.clone()),
            poses: Vec::new(),
            drive: None,
            footprint: None,
            ants: if colony { config.ants } else { 0 },
            random_ants: if colony { config.random_count() } else { 0 },
            iterations: Vec::new(),
            grid: GridReport::of(q.grid),
            smell_cells: 0,
            neighbouring_area: None,
            min_clearance: None,
            robot_radius: q.robot_radius,
            units: q.world.spec.units.clone(),
            refined: false,
            refined_gain: None,
            corridor_candidate: None,
            corridor_taken: false,
            gap_candidate: None,
            gap_taken: false,
            warm_started: false,
            repaired: false,
            outcome: Outcome::Undecided,
            los_queries: 0,
            los_casts: 0,
        }
    }
}

/// A found path as the report records it: exactly `start` and `goal` at its ends, whatever
/// the grid did, with its length and exact clearance.
pub(crate) fn route(world: &World, start: Vec2, goal: Vec2, mut pts: Vec<Vec2>) -> Route {
    pts[0] = start;
    *pts.last_mut().unwrap() = goal;
    Route {
        length: crate::path::polyline_length(&pts),
        clearance: world.path_clearance(&merge_collinear(&pts)),
        points: pts,
    }
}
