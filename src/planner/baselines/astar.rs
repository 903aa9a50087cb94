//! Grid A* over flat arrays: the Moving AI octile optimum, and the exact-edge variant that
//! is the colony's safety net.

use super::{step_len, with_ends};
use crate::grid::{CellId, DIRS8};
use crate::math::Vec2;
use crate::planner::speed::arrays::{SearchArrays, State, trace_back};
use crate::planner::speed::queue::{self, MonotoneQueue};
use crate::planner::{Budget, Problem};

/// The cells of the shortest 8-connected grid path (no corner cutting) between the start
/// and goal cells: the Moving AI octile optimum.
///
/// - `p` is the query: its grid, and its start and goal cells ([`Problem::start_cell`],
///   [`Problem::goal_cell`]).
///
/// Returns the cells from the start cell to the goal cell, or `None` where the grid joins
/// them by no path. The grid's own steps ([`Grid::step`](crate::grid::Grid::step)): a
/// step between free cells can still graze a collider the cells do not show; for steps the
/// exact disc clears, see [`astar_path`].
///
/// # Example
///
/// ```
/// use antnav::planner::Problem;
/// use antnav::{Grid, World};
///
/// let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
/// let grid = Grid::from_world(&world);
/// let (start, goal) = (world.spec.start, world.spec.goal);
/// let problem = Problem::new(&world, &grid, start, goal).unwrap();
/// let cells = antnav::planner::baselines::astar_cells(&problem).unwrap();
/// assert_eq!(cells[0], problem.start_cell);
/// assert_eq!(*cells.last().unwrap(), problem.goal_cell);
/// let ((ai, aj), (bi, bj)) = (grid.coords(cells[0]), grid.coords(cells[1]));
/// assert!(ai.abs_diff(bi) <= 1 && aj.abs_diff(bj) <= 1);
/// ```
pub fn astar_cells(p: &Problem) -> Option<Vec<CellId>> {
    astar_cells_with(p, |c, d| p.grid.step(c, d))
}

/// Grid A* over the steps `step` allows: the grid's own ([`astar_cells`]) or only those the
/// exact disc clears too (the colony's safety net).
///
/// - `p` is the query: its grid, and its start and goal cells.
/// - `step(cell, octant)` is the cell one step from `cell` in direction `octant` (an index
///   of [`DIRS8`]), or `None` where that step is not allowed. A step's cost is its length:
///   the cell, or the cell times √2 on a diagonal.
///
/// Returns the cells from the start cell to the goal cell of a shortest path over the
/// allowed steps, or `None` where they join none.
///
/// # Example
///
/// ```
/// use antnav::planner::Problem;
/// use antnav::{Grid, World};
///
/// let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
/// let grid = Grid::from_world(&world);
/// let (start, goal) = (world.spec.start, world.spec.goal);
/// let problem = Problem::new(&world, &grid, start, goal).unwrap();
/// use antnav::planner::baselines::astar_cells_with;
///
/// // Only the steps the exact disc clears.
/// let safe = astar_cells_with(&problem, |c, d| problem.safe_step(c, d)).unwrap();
/// let grid_only = astar_cells_with(&problem, |c, d| grid.step(c, d)).unwrap();
/// for cells in [&safe, &grid_only] {
///     assert_eq!((cells[0], *cells.last().unwrap()), (problem.start_cell, problem.goal_cell));
/// }
/// ```
///
/// Flat arrays indexed by cell, nothing allocated per node (the generic
/// `pathfinding::astar`'s hash map of visited nodes was much slower on large grids): the
/// per-cell words and parents of `SearchArrays`, kept on the thread; the open list is a
/// binary heap of one 64-bit key per node (f, then g: `queue::key`). Costs in f64; the
/// queue orders by f rounded to f32 (optimal to that rounding, a 10^-7 of the length; the
/// path's own length and clearance are f64) and, among equal f, expands the deeper node
/// first, which settles long straight corridors without expanding their ties. The octile
/// heuristic is consistent, so a node is closed once.
pub fn astar_cells_with(
    p: &Problem,
    step: impl Fn(CellId, usize) -> Option<CellId>,
) -> Option<Vec<CellId>> {
    search::<queue::Binary>(p, step)
}

fn search<Q: MonotoneQueue<Key = u64>>(
    p: &Problem,
    step: impl Fn(CellId, usize) -> Option<CellId>,
) -> Option<Vec<CellId>> {
    let g = p.grid;
    let n = g.len();
    let (gi, gj) = g.coords(p.goal_cell);
    let (gi, gj) = (gi as i64, gj as i64);
    let cell = g.cell;
    let cols = g.cols;
    // Rounded down a little, so it never overestimates. From the cell's column and row,
    // not its id: a division per neighbour pushed was a cost.
    let h = |(i, j): (i64, i64)| -> f64 {
        let dx = (i - gi).unsigned_abs() as f64;
        let dy = (j - gj).unsigned_abs() as f64;
        crate::planner::moves::octile(dx, dy) * cell * (1.0 - 1e-12)
    };
    // Zero until reached; kept on the thread for the next search (`SearchArrays`).
    let mut arrays = SearchArrays::take(n);
    let mut open = Q::default();
    let s = p.start_cell;
    arrays.reach(s);
    let SearchArrays {
        state,
        parent,
        touched,
    } = &mut arrays;
    state[s] = State::open(0.0).0;
    parent[s] = s as u32 + 1;
    let coords = |c: CellId| ((c % cols) as i64, (c / cols) as i64);
    open.put(queue::key(h(coords(s)), 0.0), s as u32);
    while let Some((_, c)) = open.take() {
        let c = c as usize;
        let sc = State(state[c]);
        if sc.closed() {
            continue;
        }
        state[c] = sc.close().0;
        if c == p.goal_cell {
            return Some(trace_back(parent, c));
        }
        let gc = sc.cost();
        let (ci, cj) = coords(c);
        for (d, &(di, dj)) in DIRS8.iter().enumerate() {
            let Some(nb) = step(c, d) else {
                continue;
            };
            let sn = State(state[nb]);
            if sn.closed() {
                continue;
            }
            let ng = gc + step_len(g.cell, d);
            if ng < sn.cost() {
                if sn.0 == 0 {
                    touched.note(nb, n);
                }
                state[nb] = State::open(ng).0;
                parent[nb] = c as u32 + 1;
                let nij = (ci + di as i64, cj + dj as i64);
                open.put(queue::key(ng + h(nij), ng), nb as u32);
            }
        }
    }
    None
}

/// Grid A* for `--algo astar`: start, the cell centres, goal; every step one the exact disc
/// clears ([`Problem::safe_step`]).
///
/// - `p` is the query: the world, its grid, the start and goal points and their cells.
///
/// Returns the path as points, or `None` where no path of exact-safe grid steps exists.
///
/// # Example
///
/// ```
/// use antnav::planner::Problem;
/// use antnav::{Grid, World};
///
/// let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
/// let grid = Grid::from_world(&world);
/// let (start, goal) = (world.spec.start, world.spec.goal);
/// let problem = Problem::new(&world, &grid, start, goal).unwrap();
/// let path = antnav::planner::baselines::astar_path(&problem).unwrap();
/// assert_eq!((path[0], *path.last().unwrap()), (start, goal));
/// assert!(world.path_hit(&path, world.spec.robot.radius).is_none());
/// ```
///
/// Two free cell centres can have an obstacle between them
/// that covers neither (a wall thinner than the cell less the disc, issue #41): the grid's
/// own steps would cross it. Where the clearances prove a step (most of them) or the grid
/// is the world (a cell-exact map), this is [`astar_cells`]'s search, the octile optimum.
pub fn astar_path(p: &Problem) -> Option<Vec<Vec2>> {
    let cells = astar_cells_with(p, |c, d| p.safe_step(c, d))?;
    Some(with_ends(
        p,
        cells.iter().map(|&c| p.grid.center(c)).collect(),
    ))
}

/// The colony's safety net: grid A* whose every edge the exact disc clears, so a user never
/// gets "no path" where the grid has one; start, cell centres, goal.
///
/// - `p` is the query: the world, its grid, the start and goal points and their cells.
///
/// Returns the path as points, or `None` where no path of exact-safe grid steps exists.
///
/// # Example
///
/// ```
/// use antnav::planner::Problem;
/// use antnav::{Grid, World};
///
/// let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
/// let grid = Grid::from_world(&world);
/// let (start, goal) = (world.spec.start, world.spec.goal);
/// let problem = Problem::new(&world, &grid, start, goal).unwrap();
/// let path = antnav::planner::baselines::exact_grid_path(&problem).unwrap();
/// assert_eq!((path[0], *path.last().unwrap()), (start, goal));
/// ```
pub fn exact_grid_path(p: &Problem) -> Option<Vec<Vec2>> {
    exact_grid_path_until(p, &Budget::unlimited()).unwrap_or(None)
}

/// [`exact_grid_path`] that gives up when `budget` is spent.
///
/// - `p` is the query: the world, its grid, the start and goal points and their cells.
/// - `budget` is when to give up: the clock is read every 4,096 steps; past it no step is
///   offered, so the search empties its open list and stops.
///
/// Returns `Err` where the budget ran out, else what [`exact_grid_path`] returns.
///
/// # Example
///
/// ```
/// use antnav::planner::Problem;
/// use antnav::{Grid, World};
///
/// let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
/// let grid = Grid::from_world(&world);
/// let (start, goal) = (world.spec.start, world.spec.goal);
/// let problem = Problem::new(&world, &grid, start, goal).unwrap();
/// use antnav::planner::Budget;
/// use antnav::planner::baselines::exact_grid_path_until;
///
/// let path = exact_grid_path_until(&problem, &Budget::seconds(Some(60.0))).unwrap();
/// assert_eq!(path, antnav::planner::baselines::exact_grid_path(&problem));
/// ```
pub fn exact_grid_path_until(
    p: &Problem,
    budget: &Budget,
) -> Result<Option<Vec<Vec2>>, crate::planner::haco::adjust::TimedOut> {
    let calls = std::cell::Cell::new(0usize);
    let late = std::cell::Cell::new(false);
    let found = astar_cells_with(p, |c, d| {
        if budget.is_limited() {
            calls.set(calls.get() + 1);
            if late.get() || (calls.get().is_multiple_of(4096) && budget.spent()) {
                late.set(true);
                return None;
            }
        }
        p.safe_step(c, d)
    });
    if late.get() {
        return Err(crate::planner::haco::adjust::TimedOut);
    }
    let Some(cells) = found else {
        return Ok(None);
    };
    Ok(Some(with_ends(
        p,
        cells.iter().map(|&c| p.grid.center(c)).collect(),
    )))
}
