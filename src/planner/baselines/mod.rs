//! Baselines beside HACO, with the same output: grid A*, any-angle Theta*, and the exact
//! Euclidean shortest path (issue #6), one file each.

mod astar;
mod thetastar;
mod visibility;

pub use astar::{
    astar_cells, astar_cells_with, astar_path, exact_grid_path, exact_grid_path_until,
};
pub use thetastar::thetastar_path;
pub use visibility::{
    ARC_STEP, MAX_VISIBILITY_VERTICES, optimal_error_bound, optimal_path, visibility_graph_path,
    visibility_graph_path_all_corners,
};

use crate::grid::{CellId, DIRS8};
use crate::math::Vec2;
use crate::planner::Problem;

/// Scale of the integer costs: 1e-9 world units, so ordering is exact to rounding.
pub(crate) const UNIT: f64 = 1e9;

pub(crate) fn step_len(cell: f32, dir: usize) -> f64 {
    let (di, dj) = DIRS8[dir];
    if di != 0 && dj != 0 {
        cell as f64 * std::f64::consts::SQRT_2
    } else {
        cell as f64
    }
}

/// The cells from the search's root (its own parent) to `end`, following `parent`.
pub(crate) fn trace_back(parent: &[u32], end: CellId) -> Vec<CellId> {
    let mut cells = vec![end];
    let mut k = end;
    while parent[k] as usize != k {
        k = parent[k] as usize;
        cells.push(k);
    }
    cells.reverse();
    cells
}

pub(crate) fn with_ends(p: &Problem, mid: Vec<Vec2>) -> Vec<Vec2> {
    let mut pts = Vec::with_capacity(mid.len() + 2);
    pts.push(p.start);
    pts.extend(mid);
    pts.push(p.goal);
    pts.dedup();
    pts
}
