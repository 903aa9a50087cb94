//! Grid A* whose every edge passes the exact line-of-sight test.
//!
//! The colony's safety net: when no ant finds a valid path, this finds one if the grid has
//! one, so a user never gets "no path" where a path exists. Built on the `pathfinding`
//! crate's A*, with integer octile costs (10 straight, 14 diagonal) and the octile distance
//! as heuristic. An edge is expanded only if the robot disc swept between the two cell
//! centres touches nothing, so the result is safe as it stands.

use pathfinding::prelude::astar;

use crate::grid::CellId;
use crate::math::Vec2;
use crate::planner::Problem;
use crate::planner::moves::DIRS8;

/// Start, cell centres from the start cell to the goal cell, goal; `None` if the grid has
/// no route.
pub fn exact_grid_path(p: &Problem) -> Option<Vec<Vec2>> {
    let g = p.grid;
    let (gi, gj) = g.coords(p.goal_cell);
    let octile = |c: CellId| -> u64 {
        let (i, j) = g.coords(c);
        let dx = (i as i64 - gi as i64).unsigned_abs();
        let dy = (j as i64 - gj as i64).unsigned_abs();
        10 * dx.max(dy) + 4 * dx.min(dy)
    };
    let (cells, _) = astar(
        &p.start_cell,
        |&c| {
            DIRS8
                .iter()
                .enumerate()
                .filter_map(|(dir, (di, dj))| {
                    let n = p.safe_step(c, dir)?;
                    if !p.field.reachable(n) {
                        return None;
                    }
                    Some((n, if *di != 0 && *dj != 0 { 14u64 } else { 10 }))
                })
                .collect::<Vec<_>>()
        },
        |&c| octile(c),
        |&c| c == p.goal_cell,
    )?;
    let mut pts = vec![p.start];
    pts.extend(cells.iter().map(|&c| g.center(c)));
    pts.push(p.goal);
    pts.dedup();
    Some(pts)
}
