//! Grid A* over flat arrays: the Moving AI octile optimum, and the exact-edge variant that
//! is the colony's safety net.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{step_len, trace_back, with_ends};
use crate::grid::CellId;
use crate::math::Vec2;
use crate::planner::Problem;

/// The cells of the shortest 8-connected grid path (no corner cutting) between the start
/// and goal cells: the Moving AI octile optimum.
pub fn astar_cells(p: &Problem) -> Option<Vec<CellId>> {
    astar_cells_with(p, |c, d| p.grid.step(c, d))
}

/// Grid A* over the steps `step(cell, octant)` allows: the grid's own ([`astar_cells`]) or
/// only those the exact disc clears too (the colony's safety net).
///
/// Flat arrays indexed by cell and one binary heap, nothing allocated per node: on a
/// 2000 x 2000 grid the generic `pathfinding::astar` (a hash map of visited nodes and a
/// vector of successors per expansion) took three times as long. Costs in f64; among equal
/// f the deeper node is expanded first, which settles long straight corridors without
/// expanding their ties. The octile heuristic is consistent, so a node is closed once.
pub fn astar_cells_with(
    p: &Problem,
    step: impl Fn(CellId, usize) -> Option<CellId>,
) -> Option<Vec<CellId>> {
    let g = p.grid;
    let n = g.len();
    let (gi, gj) = g.coords(p.goal_cell);
    let (gi, gj) = (gi as i64, gj as i64);
    let cell = g.cell as f64;
    let cols = g.cols;
    // Rounded down a little, so it never overestimates.
    let h = |c: CellId| -> f64 {
        let (i, j) = ((c % cols) as i64, (c / cols) as i64);
        let dx = (i - gi).unsigned_abs() as f64;
        let dy = (j - gj).unsigned_abs() as f64;
        (dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)) * cell * (1.0 - 1e-12)
    };
    let mut cost = vec![f64::INFINITY; n];
    let mut parent = vec![u32::MAX; n];
    let mut closed = vec![false; n];
    // (f, inverted g, cell): non-negative f64s order like their bit patterns.
    let mut heap: BinaryHeap<Reverse<(u64, u64, u32)>> = BinaryHeap::new();
    let s = p.start_cell;
    cost[s] = 0.0;
    parent[s] = s as u32;
    heap.push(Reverse((h(s).to_bits(), u64::MAX, s as u32)));
    while let Some(Reverse((_, _, c))) = heap.pop() {
        let c = c as usize;
        if closed[c] {
            continue;
        }
        closed[c] = true;
        if c == p.goal_cell {
            return Some(trace_back(&parent, c));
        }
        let gc = cost[c];
        for d in 0..8 {
            let Some(nb) = step(c, d) else {
                continue;
            };
            if closed[nb] {
                continue;
            }
            let ng = gc + step_len(g.cell, d);
            if ng < cost[nb] {
                cost[nb] = ng;
                parent[nb] = c as u32;
                heap.push(Reverse((
                    (ng + h(nb)).to_bits(),
                    u64::MAX - ng.to_bits(),
                    nb as u32,
                )));
            }
        }
    }
    None
}

/// Grid A*: start, the cell centres, goal.
pub fn astar_path(p: &Problem) -> Option<Vec<Vec2>> {
    let cells = astar_cells(p)?;
    Some(with_ends(
        p,
        cells.iter().map(|&c| p.grid.center(c)).collect(),
    ))
}

/// The colony's safety net: grid A* whose every edge the exact disc clears, so a user never
/// gets "no path" where the grid has one; start, cell centres, goal.
pub fn exact_grid_path(p: &Problem) -> Option<Vec<Vec2>> {
    exact_grid_path_until(p, None).unwrap_or(None)
}

/// [`exact_grid_path`] that gives up at `deadline` (`Err`): the clock is read every 4,096
/// steps; past it no step is offered, so the search empties its open list and stops.
pub fn exact_grid_path_until(
    p: &Problem,
    deadline: Option<std::time::Instant>,
) -> Result<Option<Vec<Vec2>>, crate::planner::haco::adjust::TimedOut> {
    let calls = std::cell::Cell::new(0usize);
    let late = std::cell::Cell::new(false);
    let found = astar_cells_with(p, |c, d| {
        if let Some(limit) = deadline {
            calls.set(calls.get() + 1);
            if late.get()
                || (calls.get().is_multiple_of(4096) && std::time::Instant::now() >= limit)
            {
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
