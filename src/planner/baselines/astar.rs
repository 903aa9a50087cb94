//! Grid A* over flat arrays: the Moving AI octile optimum, and the exact-edge variant that
//! is the colony's safety net.

use super::{SearchArrays, State, step_len, trace_back, with_ends};
use crate::grid::{CellId, DIRS8};
use crate::math::Vec2;
use crate::planner::queue::{self, MonotoneQueue};
use crate::planner::{Budget, Problem};

/// The cells of the shortest 8-connected grid path (no corner cutting) between the start
/// and goal cells: the Moving AI octile optimum.
pub fn astar_cells(p: &Problem) -> Option<Vec<CellId>> {
    astar_cells_with(p, |c, d| p.grid.step(c, d))
}

/// Grid A* over the steps `step(cell, octant)` allows: the grid's own ([`astar_cells`]) or
/// only those the exact disc clears too (the colony's safety net).
///
/// Flat arrays indexed by cell, nothing allocated per node: on a 2000 x 2000 grid the
/// generic `pathfinding::astar` (a hash map of visited nodes and a vector of successors per
/// expansion) took three times as long. The arrays start as zero pages (a cell's state is
/// stored so that all-zero bits mean "not reached"), so only the cells the search reaches
/// are ever written; the open list is a binary heap of one 64-bit key per node (f, then
/// g, `planner::queue::key`; a radix heap over such keys was a third slower). Costs in
/// f64; the queue orders by f rounded to f32 (optimal to that rounding, a 10^-7 of the
/// length; the path's own length and clearance are f64) and, among equal f, expands the deeper node first, which settles long straight
/// corridors without expanding their ties. The octile heuristic is consistent, so a node
/// is closed once.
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
    // not its id: a division per neighbour pushed cost A* 5-20 % (Berlin_0_256's longest
    // pairs 1.8-2.1 -> 1.6-1.7 ms).
    let h = |(i, j): (i64, i64)| -> f64 {
        let dx = (i - gi).unsigned_abs() as f64;
        let dy = (j - gj).unsigned_abs() as f64;
        crate::planner::moves::octile(dx, dy) * cell * (1.0 - 1e-12)
    };
    // Zero until reached; kept on the thread for the next search ([`SearchArrays`]).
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
/// clears ([`Problem::safe_step`]). Two free cell centres can have an obstacle between them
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
pub fn exact_grid_path(p: &Problem) -> Option<Vec<Vec2>> {
    exact_grid_path_until(p, &Budget::unlimited()).unwrap_or(None)
}

/// [`exact_grid_path`] that gives up when `budget` is spent (`Err`): the clock is read every 4,096
/// steps; past it no step is offered, so the search empties its open list and stops.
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
