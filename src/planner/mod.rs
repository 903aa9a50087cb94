//! Planners over the inflated grid, with exact line of sight against the world.
//!
//! [`Problem`] gathers what every planner needs (the grid cells of start and goal, the smell
//! area, the distance field, the exact line of sight); [`plan`] runs HACO with its fallbacks
//! and returns a [`PlanReport`], the object `antnav plan --json` prints.

pub mod baselines;
pub mod distance_field;
pub mod haco;
pub mod los;
pub mod moves;
pub mod smell;

use std::time::Instant;

use serde::Serialize;

use crate::grid::{CellId, Grid};
use crate::math::Vec2;
use crate::path::Path;
use crate::world::World;
pub use distance_field::DistanceField;
pub use haco::{Colony, ColonyOutcome, HacoConfig};
pub use los::LineOfSight;
pub use moves::Moves;
pub use smell::SmellArea;

/// A planning query on one world and grid.
pub struct Problem<'a> {
    pub world: &'a World,
    pub grid: &'a Grid,
    pub los: LineOfSight<'a>,
    pub start: Vec2,
    pub goal: Vec2,
    /// The free cells standing for start and goal: their own cell if free, else the nearest
    /// free cell in clear sight.
    pub start_cell: CellId,
    pub goal_cell: CellId,
    pub smell: SmellArea,
    pub field: DistanceField,
    /// Per cell: bits 0-7 say which steps were checked exactly, bits 8-15 which passed.
    exact_steps: Vec<std::sync::atomic::AtomicU16>,
}

/// Why there is no path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoPath(pub String);

impl<'a> Problem<'a> {
    /// Set up the query; `Err` when no path can exist on this grid.
    pub fn new(
        world: &'a World,
        grid: &'a Grid,
        start: Vec2,
        goal: Vec2,
    ) -> Result<Problem<'a>, NoPath> {
        let los = LineOfSight::new(world, grid);
        let start_cell = entry_cell(grid, &los, start).ok_or_else(|| {
            NoPath(format!(
                "no free grid cell next to the start is in clear sight of it (cell {})",
                grid.cell
            ))
        })?;
        let goal_cell = entry_cell(grid, &los, goal).ok_or_else(|| {
            NoPath(format!(
                "no free grid cell next to the goal is in clear sight of it (cell {})",
                grid.cell
            ))
        })?;
        let field = DistanceField::compute(grid, goal_cell);
        let smell = SmellArea::compute(grid, goal_cell);
        let p = Problem {
            world,
            grid,
            los,
            start,
            goal,
            start_cell,
            goal_cell,
            smell,
            field,
            exact_steps: (0..grid.len())
                .map(|_| std::sync::atomic::AtomicU16::new(0))
                .collect(),
        };
        if !p.field.reachable(start_cell) && !p.los.clear(start, goal) {
            return Err(NoPath(
                "the goal cannot be reached from the start: no free grid route joins them"
                    .to_string(),
            ));
        }
        Ok(p)
    }
}

impl Problem<'_> {
    /// A grid step ([`Grid::step`]) that the exact disc also clears: two free cell centres
    /// can still have an obstacle corner between them closer than radius + safety. Decided
    /// lazily, once per step, and cheaply where the two clearances prove it: every point of
    /// the step is at least (c_a + c_b - length) / 2 from any obstacle.
    pub fn safe_step(&self, from: CellId, dir: usize) -> Option<CellId> {
        let to = self.grid.step(from, dir)?;
        if self.grid.sure_step(from, dir) {
            return Some(to);
        }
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
    let mut best: Option<(f32, CellId)> = None;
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
    pub cols: usize,
    pub rows: usize,
    pub cell: f32,
    pub blocked_fraction: f64,
    /// Radius + safety the grid was grown by.
    pub inflation: f32,
}

impl GridReport {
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
    pub world: String,
    pub algo: String,
    pub found: bool,
    /// Length of the path; null when none was found.
    pub length: Option<f32>,
    /// First point exactly the start, last exactly the goal.
    pub path: Path,
    /// Wall time of the whole plan (grid + search), ms.
    pub plan_ms: f64,
    pub grid_ms: f64,
    pub search_ms: f64,
    pub seed: u64,
    pub start: [f32; 2],
    pub goal: [f32; 2],
    /// Moves asked for, and used in the end.
    pub moves: Moves,
    pub moves_used: Moves,
    /// `null`, `"all8"` (forward ants found nothing) or `"astar"` (no ant found a path,
    /// the exact-edge grid A* did).
    pub fallback: Option<String>,
    pub notes: Vec<String>,
    /// Why no path was found.
    pub reason: Option<String>,
    pub ants: usize,
    pub random_ants: usize,
    pub iterations: Vec<haco::IterationStats>,
    pub grid: GridReport,
    pub smell_cells: usize,
    pub neighbouring_area: Option<haco::NeighbouringArea>,
    /// Parry distance from the path to the nearest obstacle or border.
    pub min_clearance: Option<f32>,
    /// Line-of-sight tests, and how many needed a parry query. Diagnostics only: with
    /// parallel ants two threads may both fill the same cache entry, so these can differ by a
    /// few between identical runs, and they are not printed in the JSON.
    #[serde(skip)]
    pub los_queries: u64,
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
        self.min_clearance = Some(world.path_clearance(&path.points));
        self.path = path;
    }
}

/// Everything a plan produced, for reports and pictures.
pub struct PlanResult {
    pub report: PlanReport,
    pub colony: Option<ColonyOutcome>,
    /// The smell area's cells (for pictures).
    pub smell: Option<Vec<bool>>,
}

/// What a colony remembers between plans on the same world (warm replanning, issue #5).
#[derive(Debug, Clone)]
pub struct ColonyMemory {
    pub pheromone: haco::Pheromone,
    /// The grid's blocked cells when the pheromone was laid.
    pub blocked: Vec<bool>,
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
    plan_with_memory(world, grid, start, goal, config, grid_ms, &mut None)
}

/// [`plan`], starting from the pheromone in `memory` when it fits this grid (warm) and
/// leaving this plan's pheromone there. Pass `&mut None` for a cold start.
pub fn plan_with_memory(
    world: &World,
    grid: &Grid,
    start: Vec2,
    goal: Vec2,
    config: &HacoConfig,
    grid_ms: f64,
    memory: &mut Option<ColonyMemory>,
) -> PlanResult {
    let t0 = Instant::now();
    let mut report = PlanReport {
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
        ants: config.ants,
        random_ants: config.random_count(),
        iterations: Vec::new(),
        grid: GridReport::of(grid),
        smell_cells: 0,
        neighbouring_area: None,
        min_clearance: None,
        los_queries: 0,
        los_casts: 0,
    };
    let problem = match Problem::new(world, grid, start, goal) {
        Ok(p) => p,
        Err(NoPath(why)) => {
            report.reason = Some(why);
            report.search_ms = t0.elapsed().as_secs_f64() * 1e3;
            report.plan_ms = grid_ms + report.search_ms;
            return PlanResult {
                report,
                colony: None,
                smell: None,
            };
        }
    };
    report.smell_cells = problem.smell.len();
    if !config.algo.is_colony() {
        let path = match config.algo {
            haco::Algo::Astar => Ok(baselines::astar_path(&problem)),
            haco::Algo::Thetastar => Ok(baselines::thetastar_path(&problem)),
            _ => baselines::optimal_path(&problem),
        };
        match path {
            Ok(Some(pts)) => {
                report.set_path(world, start, goal, pts);
                if config.algo == haco::Algo::Optimal {
                    report.notes.push(format!(
                        "visibility graph over obstacles grown by {}; arcs as circumscribed polygons: at most {:.3} % longer than the exact optimum, never shorter",
                        grid.inflation,
                        100.0 * baselines::optimal_error_bound()
                    ));
                }
            }
            Ok(None) => report.reason = Some(format!("{} found no path", report.algo)),
            Err(why) => report.reason = Some(why),
        }
        report.ants = 0;
        report.los_queries = problem.los.queries();
        report.los_casts = problem.los.casts();
        report.search_ms = t0.elapsed().as_secs_f64() * 1e3;
        report.plan_ms = grid_ms + report.search_ms;
        return PlanResult {
            report,
            colony: None,
            smell: None,
        };
    }
    let mut colony = Colony::new(&problem, config.clone());
    if let Some(m) = memory.as_mut()
        && m.blocked.len() == grid.len()
    {
        m.invalidate(grid);
        colony.warm_start(m.pheromone.clone(), m.moves);
    }
    let out = colony.run();
    *memory = Some(ColonyMemory {
        pheromone: colony.pheromone.clone(),
        blocked: grid.blocked().to_vec(),
        moves: out.moves_used,
    });
    report.iterations = out.stats.clone();
    report.moves_used = out.moves_used;
    report.neighbouring_area = Some(out.area.clone());
    if out.fell_back_to_all8 {
        report.fallback = Some("all8".into());
        report.notes.push(format!(
            "forward ants found no valid path in {} iterations; switched to all8",
            config.probe_iterations
        ));
    }
    let mut best = out.best.clone().map(|(p, _)| p);
    if best.is_none() {
        // A user must never get "no path" where one exists: the grid A* with exact edges.
        if let Some(pts) = baselines::exact_grid_path(&problem) {
            // Every edge of it is exactly clear, so it is a valid path even unadjusted.
            best = haco::adjust::adjust(&problem.los, &pts, grid.cell, true).or(Some(pts));
            if best.is_some() {
                report.fallback = Some("astar".into());
                report.notes.push(
                    "no ant found a valid path; the exact-edge grid A* path was adjusted instead"
                        .into(),
                );
            }
        }
    }
    match best.map(|pts| haco::adjust::shortcut(&problem.los, &pts)) {
        Some(pts) => report.set_path(world, start, goal, pts),
        None => {
            // The exact-edge A* searched every grid route: the grid joins start and goal
            // only through gaps the robot disc (grown by safety) touches.
            report.reason = Some(format!(
                "the goal cannot be reached from the start by the robot disc: the grid's only \
                 routes squeeze past obstacles closer than radius + safety = {} (the ants \
                 searched {} iterations); a smaller cell may find a way",
                grid.inflation,
                out.stats.len()
            ));
        }
    }
    report.los_queries = problem.los.queries();
    report.los_casts = problem.los.casts();
    report.search_ms = t0.elapsed().as_secs_f64() * 1e3;
    report.plan_ms = grid_ms + report.search_ms;
    PlanResult {
        report,
        colony: Some(out),
        smell: Some(problem.smell.cells().to_vec()),
    }
}
