//! Planners over the inflated grid, with exact line of sight against the world.
//!
//! [`Problem`] gathers what every planner needs (the grid cells of start and goal, the smell
//! area, the distance field, the exact line of sight); [`plan`] runs HACO with its fallbacks
//! and returns a [`PlanReport`], the object `antnav plan --json` prints.

pub mod baselines;
pub mod corridor;
mod distance_field;
mod facade;
mod fallback;
pub mod gaps;
pub mod haco;
mod los;
mod moves;
mod queue;
pub mod refine;
mod scratch;
mod smell;

use std::sync::OnceLock;
use std::time::Instant;

use serde::Serialize;

use crate::grid::{CellId, Grid};
use crate::math::Vec2;
use crate::path::Path;
use crate::world::World;
pub use distance_field::DistanceField;
pub use facade::{NoPath, Plan, PlanConfig, Planner};
pub use fallback::Fallback;
use fallback::{Ladder, Rung};
pub use haco::{Colony, ColonyOutcome, HacoConfig, Pheromone};
pub use los::LineOfSight;
pub use moves::Moves;
pub use smell::SmellArea;

/// A planning query on one world and grid.
pub struct Problem<'a> {
    /// The world whose colliders are the exact geometry every line of sight is tested against.
    pub world: &'a World,
    /// The inflated grid the planners search.
    pub grid: &'a Grid,
    /// Exact line of sight for the robot disc (radius + safety), certified by `grid` where it
    /// can.
    pub los: LineOfSight<'a>,
    /// Where the path starts, world coordinates (not necessarily a cell centre).
    pub start: Vec2,
    /// Where the path ends, world coordinates.
    pub goal: Vec2,
    /// The free cells standing for start and goal: their own cell if free, else the nearest
    /// free cell in clear sight.
    pub start_cell: CellId,
    /// The free cell standing for the goal (see [`Problem::start_cell`]).
    pub goal_cell: CellId,
    /// The colony's smell area and distance field, computed when first asked for: the grid
    /// searches need neither, and on a 2000 x 2000 map they cost more than an A*.
    smell: OnceLock<SmellArea>,
    field: OnceLock<DistanceField>,
    /// Per cell: bits 0-7 say which steps were checked exactly, bits 8-15 which passed.
    exact_steps: Vec<std::sync::atomic::AtomicU16>,
}

/// Why there is no path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unsolvable(pub String);

impl<'a> Problem<'a> {
    /// Set up the query; `Err` when no path can exist on this grid.
    pub fn new(
        world: &'a World,
        grid: &'a Grid,
        start: Vec2,
        goal: Vec2,
    ) -> Result<Problem<'a>, Unsolvable> {
        let los = LineOfSight::new(world, grid);
        let start_cell = entry_cell(grid, &los, start).ok_or_else(|| {
            Unsolvable(format!(
                "no free grid cell next to the start is in clear sight of it (cell {})",
                grid.cell
            ))
        })?;
        let goal_cell = entry_cell(grid, &los, goal).ok_or_else(|| {
            Unsolvable(format!(
                "no free grid cell next to the goal is in clear sight of it (cell {})",
                grid.cell
            ))
        })?;
        let p = Problem {
            world,
            grid,
            los,
            start,
            goal,
            start_cell,
            goal_cell,
            smell: OnceLock::new(),
            field: OnceLock::new(),
            // Zero pages, mapped only where a verdict is stored: on a 2000 x 2000 grid
            // writing the 8 MB up front cost more than many a plan's search.
            exact_steps: bytemuck::zeroed_vec(grid.len()),
        };
        Ok(p)
    }

    /// [`Problem::new`], and `Err` at once when the distance field shows that no grid route
    /// joins start and goal (and the straight segment is not clear either): what the colony
    /// needs before its ants set out. The grid searches find that out themselves.
    pub fn with_field(
        world: &'a World,
        grid: &'a Grid,
        start: Vec2,
        goal: Vec2,
    ) -> Result<Problem<'a>, Unsolvable> {
        let p = Self::new(world, grid, start, goal)?;
        // The smell area does not depend on the field: both at once on large grids (on a
        // 2000 x 2000 map the goal's field of view is 46 million instructions, the field
        // 47-193); on small ones handing work to the pool costs more than it saves.
        if grid.len() >= 1 << 18 {
            rayon::join(|| p.field(), || p.smell());
        }
        if !p.field().reachable(p.start_cell) && !p.los.clear(start, goal) {
            return Err(Unsolvable(
                "the goal cannot be reached from the start: no free grid route joins them"
                    .to_string(),
            ));
        }
        Ok(p)
    }
}

impl Problem<'_> {
    /// The smell area (paper §3.3), from the goal cell.
    pub fn smell(&self) -> &SmellArea {
        self.smell
            .get_or_init(|| SmellArea::compute(self.grid, self.goal_cell))
    }

    /// Grid distances to the goal where a route from the start may use them
    /// ([`DistanceField::toward`]).
    pub fn field(&self) -> &DistanceField {
        self.field
            .get_or_init(|| DistanceField::toward(self.grid, self.goal_cell, self.start_cell))
    }

    /// A grid step ([`Grid::step`]) that the exact disc also clears: two free cell centres
    /// can still have an obstacle corner between them closer than radius + safety. Decided
    /// lazily, once per step, and cheaply where the two clearances prove it: every point of
    /// the step is at least (c_a + c_b - length) / 2 from any obstacle.
    ///
    /// Inlined, with the exact test out of line: the ants take millions of these steps, and
    /// a call per direction was a sixth of their walk on den312d.
    #[inline]
    pub fn safe_step(&self, from: CellId, dir: usize) -> Option<CellId> {
        let to = self.grid.step(from, dir)?;
        if self.grid.sure_step(from, dir) {
            return Some(to);
        }
        self.exact_step(from, dir, to)
    }

    /// [`Problem::safe_step`] for an allowed step the clearances do not prove: the exact
    /// verdict, cached per cell and direction.
    fn exact_step(&self, from: CellId, dir: usize, to: CellId) -> Option<CellId> {
        use std::sync::atomic::Ordering::Relaxed;
        let cache = &self.exact_steps[from];
        let bits = cache.load(Relaxed);
        if bits & (1 << dir) != 0 {
            return (bits & (1 << (8 + dir)) != 0).then_some(to);
        }
        let ok = self.los.clear(self.grid.center(from), self.grid.center(to));
        // Racing threads compute the same verdict; OR-ing bits in keeps every verdict.
        cache.fetch_or((1 << dir) | if ok { 1 << (8 + dir) } else { 0 }, Relaxed);
        ok.then_some(to)
    }
}

/// The free cell nearest `p` whose centre `p` sees, searched up to 3 cells away.
fn entry_cell(grid: &Grid, los: &LineOfSight, p: Vec2) -> Option<CellId> {
    let own = grid.cell_of(p)?;
    if grid.is_free(own) && los.clear(p, grid.center(own)) {
        return Some(own);
    }
    let mut best: Option<(f64, CellId)> = None;
    for dj in -3i32..=3 {
        for di in -3i32..=3 {
            if let Some(c) = grid.offset(own, di, dj)
                && grid.is_free(c)
            {
                let d = grid.center(c).distance(p);
                if best.is_none_or(|(bd, _)| d < bd) && los.clear(p, grid.center(c)) {
                    best = Some((d, c));
                }
            }
        }
    }
    best.map(|b| b.1)
}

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
    /// Wall time of the colony's iterations alone (what `--time-limit` bounds), ms; null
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
    /// Whether the taut refinement ([`refine::taut`]) ran on the path (`--refine`).
    pub refined: bool,
    /// The length of the second opinion's corridor, pulled tight ([`corridor`]); null where
    /// it was not compared (cell-exact grids up to 262,144 cells, winding routes on small
    /// grids, `--no-corridor-candidate`) or found none.
    pub corridor_candidate: Option<f64>,
    /// Whether that corridor was shorter, so the path is its (`refined_gain` stays the
    /// colony path's).
    pub corridor_taken: bool,
    /// The length of the best path through a narrow gap the grid closes, pulled tight
    /// ([`gaps`]); null where none was tried (no such gap, none through which a path could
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
    /// Line-of-sight tests, and how many needed a parry query. Diagnostics only: with
    /// parallel ants two threads may both fill the same cache entry, so these can differ by a
    /// few between identical runs, and they are not printed in the JSON.
    #[serde(skip)]
    pub los_queries: u64,
    /// How many of `los_queries` needed a parry query (see there).
    #[serde(skip)]
    pub los_casts: u64,
}

impl PlanReport {
    /// Record a found path: exactly the start and the goal at its ends, whatever the grid
    /// did, with its length and exact clearance.
    fn set_path(&mut self, world: &World, start: Vec2, goal: Vec2, mut pts: Vec<Vec2>) {
        pts[0] = start;
        *pts.last_mut().unwrap() = goal;
        let path = Path::new(pts);
        self.found = true;
        self.length = Some(path.length());
        self.min_clearance = Some(world.path_clearance(&merge_collinear(&path.points)));
        self.path = path;
    }
}

/// The polyline with every interior point dropped that lies on the segment between its
/// neighbours (same direction, within rounding): the same set of points, so the same
/// clearance, from far fewer segment queries (a grid path has one point per cell). The
/// test allows a sine of 1e-12 between the two directions, so a dropped point lies within
/// 1e-12 of a segment's length off the merged one: far under the exactness tolerance
/// ([`World::tolerance`]); a looser 1e-6 once let a merged path's clearance differ from the
/// path's by a few millionths of its length.
fn merge_collinear(pts: &[Vec2]) -> Vec<Vec2> {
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

/// Everything a plan produced, for reports and pictures.
pub struct PlanResult {
    /// What `antnav plan --json` prints.
    pub report: PlanReport,
    /// The colony's run (walks, convergence, neighbouring area) on the caller's grid; `None`
    /// for the grid baselines and for a problem found unsolvable at set-up.
    pub colony: Option<ColonyOutcome>,
    /// The smell area's cells (for pictures).
    pub smell: Option<Vec<bool>>,
}

/// What a colony remembers between plans on the same world (warm replanning, issue #5).
#[derive(Debug, Clone)]
pub struct ColonyMemory {
    /// The pheromone the last plan left.
    pub pheromone: haco::Pheromone,
    /// The grid's blocked cells when the pheromone was laid.
    pub blocked: Vec<bool>,
    /// The moves it was laid for: its slots per cell are theirs (3 forward, 8 for all8).
    pub moves: Moves,
}

impl ColonyMemory {
    /// Reset the pheromone the change from `self.blocked` to `grid` invalidates. A trail
    /// that ran into a new obstacle now leads ants into a dead angle well before they touch
    /// it, so the reset covers the changed cells and a margin round them as wide as half
    /// the change's extent (at least 4 cells); pheromone further away is kept.
    fn invalidate(&mut self, grid: &Grid) {
        let changed: Vec<CellId> = (0..grid.len())
            .filter(|&c| grid.is_blocked(c) != self.blocked[c])
            .collect();
        if changed.is_empty() {
            return;
        }
        let (mut lo, mut hi) = ((usize::MAX, usize::MAX), (0usize, 0usize));
        for &c in &changed {
            let (i, j) = grid.coords(c);
            lo = (lo.0.min(i), lo.1.min(j));
            hi = (hi.0.max(i), hi.1.max(j));
        }
        let extent = ((hi.0 - lo.0).max(hi.1 - lo.1) + 1) as i32;
        let margin = (extent / 2).max(4);
        let mut reset = vec![false; grid.len()];
        for &c in &changed {
            for dj in -margin..=margin {
                for di in -margin..=margin {
                    if let Some(n) = grid.offset(c, di, dj) {
                        reset[n] = true;
                    }
                }
            }
        }
        self.pheromone
            .reset_cells((0..grid.len()).filter(|&c| reset[c]));
        self.blocked = grid.blocked().to_vec();
    }
}

/// Plan with HACO (and its fallbacks) on an already rasterised grid.
pub fn plan(
    world: &World,
    grid: &Grid,
    start: Vec2,
    goal: Vec2,
    config: &HacoConfig,
    grid_ms: f64,
) -> PlanResult {
    plan_keeping(world, grid, start, goal, config, grid_ms, None)
}

/// [`plan`], starting from the pheromone in `memory` when it fits this grid (warm) and
/// leaving this plan's pheromone there. Pass `&mut None` for a cold start.
///
/// Beyond the paper (issue #2: never "no path" where a path exists): a grid can miss a gap
/// the disc fits through, or join start and goal only through gaps it does not. When a
/// colony plan finds nothing, the outer approximation of the free space
/// ([`Grid::may_connect`]) either proves that no path exists at all, or the plan is
/// repeated on finer grids (`fallback: "finer-grid"`). A "no path" is then either proven
/// (`no_path_proven: true`) or said to be undecided down to the finest cell tried.
pub fn plan_with_memory(
    world: &World,
    grid: &Grid,
    start: Vec2,
    goal: Vec2,
    config: &HacoConfig,
    grid_ms: f64,
    memory: &mut Option<ColonyMemory>,
) -> PlanResult {
    plan_keeping(world, grid, start, goal, config, grid_ms, Some(memory))
}

/// [`plan_with_memory`], keeping the pheromone only where a caller asked for it: on a
/// 2000 x 2000 grid a copy of it is 48 MB. Every plan, of every algorithm, ends at the exact
/// gate ([`exact_gate`]).
fn plan_keeping(
    world: &World,
    grid: &Grid,
    start: Vec2,
    goal: Vec2,
    config: &HacoConfig,
    grid_ms: f64,
    memory: Option<&mut Option<ColonyMemory>>,
) -> PlanResult {
    let t0 = Instant::now();
    let mut result = plan_with_fallbacks(world, grid, start, goal, config, grid_ms, memory);
    let deadline = deadline_from(config, t0);
    exact_gate_until(world, grid, (start, goal), &mut result.report, deadline);
    result.report.search_ms = result
        .report
        .search_ms
        .max(t0.elapsed().as_secs_f64() * 1e3);
    result.report.plan_ms = result.report.grid_ms + result.report.search_ms;
    result
}

/// When `--time-limit` runs out for a plan that started at `t0`.
fn deadline_from(config: &HacoConfig, t0: Instant) -> Option<Instant> {
    config
        .time_limit
        .map(|l| t0 + std::time::Duration::from_secs_f64(l.clamp(0.0, 1e9)))
}

/// The last stage of every plan (issue #41): the path's clearance, measured exactly (f64
/// parry distances from every segment to every collider, [`World::path_clearance`]), must
/// be at least radius + safety less the world's tolerance ([`World::tolerance`]); for a
/// point robot without safety, more than 0 (the path must not touch a collider). Every
/// stage before tests its segments exactly, so a path that fails here is a defect of one of
/// them; it is not returned as it is. It is replaced by the exact-edge grid A* path (every
/// step passed the exact test) on the grid the path was planned on (a finer one after a
/// `finer-grid` fallback), shortcut by the exact line of sight and measured again
/// (`repaired: true`, with a note of by how much the first path failed); where that fails
/// too, the plan reports no path and says why.
pub fn exact_gate(world: &World, grid: &Grid, ends: (Vec2, Vec2), report: &mut PlanReport) {
    exact_gate_until(world, grid, ends, report, None)
}

/// Whether a path of clearance `got` keeps what a plan for `inflation` promises.
fn keeps(world: &World, inflation: f64, got: f64) -> bool {
    if inflation > world.tolerance() {
        got >= inflation - world.tolerance()
    } else {
        got > 0.0
    }
}

/// [`exact_gate`] whose repair stops at `deadline` (then: no path, time-limited).
fn exact_gate_until(
    world: &World,
    grid: &Grid,
    (start, goal): (Vec2, Vec2),
    report: &mut PlanReport,
    deadline: Option<Instant>,
) {
    let inflation = grid.inflation;
    let Some(got) = report.min_clearance.filter(|_| report.found) else {
        return;
    };
    if keeps(world, inflation, got) {
        return;
    }
    let algo = report.algo.clone();
    let why = format!(
        "the {algo} path came {got} from an obstacle, under radius + safety = {inflation} \
         (by {:.3e})",
        inflation - got
    );
    // The grid the path came from: a finer one after the finer-grid fallback.
    let finer = (report.fallback == Some(Fallback::FinerGrid))
        .then(|| grid.resampled(world, report.grid.cell));
    let on = finer.as_ref().unwrap_or(grid);
    let mut timed_out = false;
    let repaired = Problem::new(world, on, start, goal).ok().and_then(|p| {
        match baselines::exact_grid_path_until(&p, deadline) {
            Ok(found) => found.map(|pts| haco::adjust::shortcut(&p.los, &pts)),
            Err(_) => {
                timed_out = true;
                None
            }
        }
    });
    match repaired {
        Some(pts)
            if keeps(
                world,
                inflation,
                world.path_clearance(&merge_collinear(&pts)),
            ) =>
        {
            report.set_path(world, start, goal, pts);
            report.repaired = true;
            report.notes.push(format!(
                "{why}: replaced by the exact-edge grid A* path, shortcut"
            ));
        }
        _ => {
            report.found = false;
            report.path = Path::default();
            report.length = None;
            report.min_clearance = None;
            report.time_limited |= timed_out;
            report.reason = Some(if timed_out {
                format!("{why}, and the time limit stopped the exact-edge grid A* that replaces it")
            } else {
                format!("{why}, and the exact-edge grid A* found no path that keeps it")
            });
        }
    }
}

/// The plan on the caller's grid, then, where it found nothing, the ladder of finer grids
/// and the continuous last resorts.
fn plan_with_fallbacks(
    world: &World,
    grid: &Grid,
    start: Vec2,
    goal: Vec2,
    config: &HacoConfig,
    grid_ms: f64,
    memory: Option<&mut Option<ColonyMemory>>,
) -> PlanResult {
    let mut result = plan_on_grid(world, grid, start, goal, config, grid_ms, memory);
    // A refusal over a limit is the answer as it stands: finer grids would not lift it.
    if result.report.found || result.report.refused {
        return result;
    }
    // A start or goal closer to an obstacle than radius + safety (a robot replanning from
    // where it stands) is no valid place for the disc: no finer grid changes that.
    let inflation = grid.inflation;
    if world.clearance(start) <= inflation || world.clearance(goal) <= inflation {
        return result;
    }
    let first_ms = result.report.search_ms;
    let mut ladder = Ladder::new(world, grid, (start, goal), config, first_ms);
    let original = result.report.reason.take().unwrap_or_default();
    match ladder.climb_grids() {
        Rung::Proven { cell } => {
            result.report.no_path_proven = true;
            let claim = if original.contains("cannot be reached") {
                "and no path of the disc exists at all"
            } else {
                "the goal cannot be reached from the start by any path of the disc"
            };
            result.report.reason = Some(format!(
                "{original}; {claim} (radius + safety = {inflation}; proof: on the grid of \
                 cell {cell}, the cells that may hold a clear point do not join start and goal)"
            ));
        }
        Rung::FinerGrid { cell, report } => {
            // The pictures' colony layers stay those of the caller's grid; the finer grid's
            // rasterising counts as search.
            let mut report = *report;
            report.fallback = Some(Fallback::FinerGrid);
            report.notes.insert(
                0,
                format!(
                    "no route on the grid of cell {}; planned on a finer grid of cell {cell} \
                     (iterations are that plan's)",
                    grid.cell
                ),
            );
            report.config = result.report.config.clone();
            report.grid_ms = result.report.grid_ms;
            report.search_ms = result.report.search_ms;
            result.report = report;
        }
        Rung::Undecided(why) => match ladder.last_resort() {
            // Undecided on every grid: the continuous planners have the last word where
            // they are cheap, the straight segment and a small visibility graph.
            Some((pts, how)) => {
                result.report.fallback = Some(Fallback::VisibilityGraph);
                result.report.notes.insert(
                    0,
                    format!("no route on grids down to cell {}; {how}", ladder.finest()),
                );
                result.report.set_path(world, start, goal, pts);
            }
            None => result.report.reason = Some(format!("{original} (undecided: {why})")),
        },
    }
    result.report.search_ms += ladder.elapsed_ms();
    result.report.plan_ms = result.report.grid_ms + result.report.search_ms;
    result
}

/// The taut refinement of a found path, where the settings ask for it (the optimum is taut
/// already), recorded in the report.
fn refine_if(
    report: &mut PlanReport,
    config: &HacoConfig,
    los: &LineOfSight,
    grid: &Grid,
    pts: Vec<Vec2>,
    deadline: Option<Instant>,
) -> Vec<Vec2> {
    if !config.refines() || config.algo == haco::Algo::Optimal {
        return pts;
    }
    let r = refine::taut_until(los, &pts, grid.cell, deadline);
    report.refined = true;
    report.refined_gain = Some(r.gain);
    r.points
}

/// The second opinions on the colony's path (beyond the paper, issue #11), where the settings
/// ask for them: the corridor Lazy Theta* finds ([`corridor`]), then the best path through a
/// gap the grid closes ([`gaps`]); each is kept where it is shorter, and recorded in the
/// report. `early` is the corridor's [`corridor::prepare`], run beside the refinement;
/// `None` where the settings compare no corridors, and then neither opinion is asked.
fn second_opinions(
    report: &mut PlanReport,
    problem: &Problem,
    mut pts: Vec<Vec2>,
    early: Option<corridor::Early>,
    deadline: Option<Instant>,
) -> Vec<Vec2> {
    let Some(early) = early else {
        return pts;
    };
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    // The length to beat, unless time is up or the path is the straight line (within
    // rounding): then no opinion can be shorter.
    let to_beat = |pts: &[Vec2]| {
        let mine = crate::path::polyline_length(pts);
        let open = mine > first.distance(last) * (1.0 + 1e-5);
        (open && deadline.is_none_or(|d| Instant::now() < d)).then_some(mine)
    };
    // The share `theirs` takes off `mine`, where it is shorter.
    let gain = |mine: f64, theirs: f64| (theirs < mine * (1.0 - 1e-6)).then(|| 1.0 - theirs / mine);
    if let Some(mine) = to_beat(&pts)
        && let Some((other, factor)) =
            corridor::finish(early, problem, (first, last), mine, deadline)
    {
        let theirs = crate::path::polyline_length(&other);
        report.corridor_candidate = Some(theirs);
        if let Some(g) = gain(mine, theirs) {
            report.corridor_taken = true;
            let on = if factor == 1 {
                "on the grid".to_string()
            } else {
                format!("on a {factor}x coarser grid")
            };
            report.notes.push(format!(
                "the corridor Lazy Theta* found {on}, pulled tight, was {:.2} % shorter than \
                 the colony's: its path was taken",
                100.0 * g
            ));
            pts = other;
        }
    }
    if let Some(mine) = to_beat(&pts)
        && let Some(other) = gaps::through_gaps(problem, mine, deadline)
    {
        let theirs = crate::path::polyline_length(&other);
        report.gap_candidate = Some(theirs);
        if let Some(g) = gain(mine, theirs) {
            report.gap_taken = true;
            report.notes.push(format!(
                "a path through a gap the grid closes (narrower than the disc plus {} cells), \
                 pulled tight, was {:.2} % shorter: its path was taken",
                gaps::GAP_CELLS,
                100.0 * g
            ));
            pts = other;
        }
    }
    pts
}

/// One plan on one grid, in stages: the report, the problem, then a baseline's search or
/// the colony with its fallback ladder, then the path's finish.
fn plan_on_grid(
    world: &World,
    grid: &Grid,
    start: Vec2,
    goal: Vec2,
    config: &HacoConfig,
    grid_ms: f64,
    memory: Option<&mut Option<ColonyMemory>>,
) -> PlanResult {
    let t0 = Instant::now();
    // `--time-limit` bounds the colony, the fallback's adjusting and the refinement alike.
    let deadline = deadline_from(config, t0);
    let mut report = PlanReport::empty(world, grid, start, goal, config, grid_ms);
    let set_up = if config.algo.is_colony() {
        Problem::with_field
    } else {
        Problem::new
    };
    let finish = |mut report: PlanReport, colony, smell| {
        report.search_ms = t0.elapsed().as_secs_f64() * 1e3;
        report.plan_ms = grid_ms + report.search_ms;
        PlanResult {
            report,
            colony,
            smell,
        }
    };
    let problem = match set_up(world, grid, start, goal) {
        Ok(p) => p,
        Err(Unsolvable(why)) => {
            report.reason = Some(why);
            return finish(report, None, None);
        }
    };
    if !config.algo.is_colony() {
        plan_baseline(&mut report, config, &problem, deadline);
        report.los_queries = problem.los.queries();
        report.los_casts = problem.los.casts();
        return finish(report, None, None);
    }
    report.smell_cells = problem.smell().len();
    let out = run_colony(&mut report, config, &problem, memory);
    let (best, fallback_timed_out) = match out.best.clone() {
        Some((p, _)) => (Some(p), false),
        None => exact_fallback(&mut report, &problem, deadline),
    };
    match best.map(|pts| haco::adjust::shortcut(&problem.los, &pts)) {
        Some(pts) => {
            // The corridor's second opinion needs only a bound on the path's length, which
            // the refinement can only shorten: the two run side by side.
            let loose = crate::path::polyline_length(&pts);
            let ends = (pts[0], pts[pts.len() - 1]);
            let (pts, early) = rayon::join(
                || refine_if(&mut report, config, &problem.los, grid, pts, deadline),
                || {
                    config
                        .compares_corridors()
                        .then(|| corridor::prepare(&problem, ends, loose, deadline))
                },
            );
            let pts = second_opinions(&mut report, &problem, pts, early, deadline);
            report.set_path(world, start, goal, pts)
        }
        None => {
            report.reason = Some(no_path_reason(config, grid, &out, fallback_timed_out));
            report.time_limited |= fallback_timed_out;
        }
    }
    report.los_queries = problem.los.queries();
    report.los_casts = problem.los.casts();
    // The smell area goes to the pictures as it is: on a 2000 x 2000 grid a copy is 4 MB.
    let smell = problem.smell.into_inner().map(SmellArea::into_cells);
    finish(report, Some(out), smell)
}

impl PlanReport {
    /// The report of a path given from outside (`simulate --path`): not planned, so no
    /// settings, and its own clearance.
    pub fn given(world: &World, grid: &Grid, pts: Vec<Vec2>, seed: u64) -> Self {
        let t = Instant::now();
        let path = Path::new(pts);
        let (s, g) = (path.points[0], *path.points.last().unwrap());
        let config = HacoConfig {
            seed,
            ..HacoConfig::default()
        };
        let mut r = PlanReport::empty(world, grid, s, g, &config, 0.0);
        r.algo = "given".into();
        (r.config, r.ants, r.random_ants) = (None, 0, 0);
        r.found = true;
        r.length = Some(path.length());
        r.min_clearance = Some(world.path_clearance(&path.points));
        r.path = path;
        r.notes.push("path read from a file, not planned".into());
        r.plan_ms = t.elapsed().as_secs_f64() * 1e3;
        r
    }

    /// The report of a plan not yet made: the query, the settings and the grid.
    fn empty(
        world: &World,
        grid: &Grid,
        start: Vec2,
        goal: Vec2,
        config: &HacoConfig,
        grid_ms: f64,
    ) -> Self {
        PlanReport {
            world: world.spec.name.clone(),
            algo: format!("{:?}", config.algo).to_lowercase(),
            found: false,
            length: None,
            path: Path::default(),
            plan_ms: 0.0,
            grid_ms,
            search_ms: 0.0,
            seed: config.seed,
            start: [start.x, start.y],
            goal: [goal.x, goal.y],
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
            config: config.algo.is_colony().then(|| config.clone()),
            ants: config.ants,
            random_ants: config.random_count(),
            iterations: Vec::new(),
            grid: GridReport::of(grid),
            smell_cells: 0,
            neighbouring_area: None,
            min_clearance: None,
            robot_radius: world.spec.robot.radius,
            units: world.spec.units.clone(),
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
        }
    }
}

/// A grid baseline's search (A*, Theta*, the exact optimum), refined where asked.
fn plan_baseline(
    report: &mut PlanReport,
    config: &HacoConfig,
    problem: &Problem,
    deadline: Option<Instant>,
) {
    let (world, grid) = (problem.world, problem.grid);
    let path = match config.algo {
        haco::Algo::Astar => Ok(baselines::astar_path(problem)),
        haco::Algo::Thetastar => Ok(baselines::thetastar_path(problem)),
        _ => baselines::optimal_path_until(problem, deadline),
    };
    match path {
        Ok(Some(pts)) => {
            let pts = refine_if(report, config, &problem.los, grid, pts, deadline);
            report.set_path(world, problem.start, problem.goal, pts);
            if config.algo == haco::Algo::Optimal {
                report.notes.push(format!(
                    "visibility graph over obstacles grown by {}; arcs as circumscribed polygons: at most {:.3} % longer than the exact optimum, never shorter",
                    grid.inflation,
                    100.0 * baselines::optimal_error_bound()
                ));
            }
        }
        Ok(None) => report.reason = Some(format!("{} found no path", report.algo)),
        Err(why) => {
            report.reason = Some(format!("refused, not a no-path claim: {why}"));
            report.refused = true;
            report.time_limited = deadline.is_some_and(|d| Instant::now() >= d);
        }
    }
    report.ants = 0;
}

/// The colony's run (warm from `memory` where it fits this grid, and leaving its pheromone
/// there for the next plan), recorded in the report.
fn run_colony(
    report: &mut PlanReport,
    config: &HacoConfig,
    problem: &Problem,
    memory: Option<&mut Option<ColonyMemory>>,
) -> ColonyOutcome {
    let grid = problem.grid;
    let mut colony = Colony::new(problem, config.clone());
    let mut memory = memory;
    if let Some(Some(m)) = memory.as_deref_mut()
        && m.blocked.len() == grid.len()
    {
        m.invalidate(grid);
        report.warm_started = colony.warm_start(m.pheromone.clone(), m.moves);
    }
    let out = colony.run();
    if let Some(memory) = memory {
        *memory = Some(ColonyMemory {
            pheromone: std::mem::replace(&mut colony.pheromone, Pheromone::new(0, 1, 1.0)),
            blocked: grid.blocked().to_vec(),
            moves: out.moves_used,
        });
    }
    report.iterations = out.stats.clone();
    report.moves_used = out.moves_used;
    report.neighbouring_area = Some(out.area.clone());
    report.time_limited = out.time_limited;
    report.colony_ms = Some(out.elapsed_ms);
    report.stagnated = out.stagnated;
    if out.time_limited {
        report.notes.push(format!(
            "time limit of {} s reached after {} iterations; the best path found by then",
            config.time_limit.unwrap_or(0.0),
            out.stats.len()
        ));
    }
    if out.fell_back_to_all8 {
        report.fallback = Some(Fallback::All8);
        report.notes.push(format!(
            "forward ants found no valid path in {} iterations; switched to all8",
            config.probe_iterations
        ));
    }
    out
}

/// No ant found a path: a user must never get "no path" where one exists, so the grid A*
/// with exact edges runs (within the time limit, which it also keeps), adjusted. The path,
/// and whether the limit stopped the A*.
fn exact_fallback(
    report: &mut PlanReport,
    problem: &Problem,
    deadline: Option<Instant>,
) -> (Option<Vec<Vec2>>, bool) {
    let mut timed_out = false;
    let exact = baselines::exact_grid_path_until(problem, deadline).unwrap_or_else(|_| {
        timed_out = true;
        None
    });
    let Some(pts) = exact else {
        return (None, timed_out);
    };
    // Every edge of it is exactly clear, so it is a valid path even unadjusted. Past the
    // time limit the A* path is kept unadjusted.
    let cell = problem.grid.cell;
    let best = match haco::adjust::adjust_until(&problem.los, &pts, cell, true, deadline) {
        Ok(adjusted) => adjusted.or(Some(pts)),
        Err(_) => Some(pts),
    };
    if best.is_some() {
        report.fallback = Some(Fallback::Astar);
        report.notes.push(
            "no ant found a valid path; the exact-edge grid A* path was adjusted instead".into(),
        );
    }
    (best, timed_out)
}

/// Why the colony and its fallback found nothing.
fn no_path_reason(
    config: &HacoConfig,
    grid: &Grid,
    out: &ColonyOutcome,
    fallback_timed_out: bool,
) -> String {
    if fallback_timed_out {
        format!(
            "the time limit of {} s ran out before any path was found (the ants found \
             none in {} iterations, and the exact-edge grid A* was stopped by the limit)",
            config.time_limit.unwrap_or(0.0),
            out.stats.len()
        )
    } else {
        // The exact-edge A* searched every grid route: the grid joins start and goal
        // only through gaps the robot disc (grown by safety) touches.
        format!(
            "the goal cannot be reached from the start by the robot disc: the grid's only \
             routes squeeze past obstacles closer than radius + safety = {} (the ants \
             searched {} iterations); a smaller cell may find a way",
            grid.inflation,
            out.stats.len()
        )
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

    fn plan_gap(lo: f64, hi: f64) -> (PlanReport, PlanReport) {
        let w = gap_world(lo, hi);
        let g = Grid::from_world(&w);
        let config = HacoConfig::default();
        let (s, e) = (w.spec.start, w.spec.goal);
        let alone = plan_on_grid(&w, &g, s, e, &config, 0.0, None).report;
        let full = plan(&w, &g, s, e, &config, 0.0).report;
        (alone, full)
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
            merge_collinear(&pts),
            vec![v(0.0, 0.0), v(2.0, 0.0), v(2.0, 3.0), v(2.0, 2.0)]
        );
    }

    #[test]
    fn a_gap_the_grid_misses_is_found_on_a_finer_grid() {
        // The gap is 6 wide: disc centres fit in y (43.7, 44.7), where no centre of a
        // 2-cell lies (43, 45), but one of a 1-cell does (44.5).
        let (alone, full) = plan_gap(41.2, 47.2);
        assert!(!alone.found);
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
        assert!(!alone.found);
        assert!(r.found, "{:?}", r.reason);
        assert_eq!(r.fallback, Some(Fallback::VisibilityGraph));
        let w = gap_world(37.475, 42.525);
        assert!(w.path_hit(&r.path.points, 2.5).is_none());
        assert!(r.min_clearance.unwrap() >= 2.5 - 1e-4);
    }
}
