//! Baselines beside HACO, with the same output: grid A*, any-angle Theta*, and the exact
//! Euclidean shortest path (issue #6), one file each. Each public search is one function;
//! the per-cell arrays and open lists behind them are in `planner::speed`.

mod astar;
mod thetastar;
mod view;
mod visibility;

pub use astar::{
    astar_cells, astar_cells_with, astar_path, exact_grid_path, exact_grid_path_until,
};
pub use thetastar::{thetastar_guide, thetastar_path};
pub use visibility::{
    MAX_VISIBILITY_VERTICES, optimal_error_bound, optimal_path, optimal_path_until,
    visibility_graph_path, visibility_graph_path_all_corners, visibility_graph_path_within,
};

use crate::grid::DIRS8;
use crate::math::Vec2;
use crate::planner::Problem;

/// The length of a grid step in octant `dir` on cells of side `cell`.
pub(crate) fn step_len(cell: f64, dir: usize) -> f64 {
    let (di, dj) = DIRS8[dir];
    if di != 0 && dj != 0 {
        cell * std::f64::consts::SQRT_2
    } else {
        cell
    }
}

/// `mid` between the problem's start and goal (repeated points dropped).
pub(crate) fn with_ends(p: &Problem, mid: Vec<Vec2>) -> Vec<Vec2> {
    let mut pts = Vec::with_capacity(mid.len() + 2);
    pts.push(p.start);
    pts.extend(mid);
    pts.push(p.goal);
    pts.dedup();
    pts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellId;
    use crate::planner::speed::arrays::SearchArrays;

    /// Searches one after another on a thread's kept arrays find what searches on fresh
    /// arrays find (each on a thread of its own), and leave the arrays all zero: Theta*'s
    /// reopened cells, A*'s, and the exact-edge A*'s included. A search that wrote a cell
    /// without noting it would leave a word behind and fail the last check.
    #[test]
    fn kept_search_arrays_are_cleared_and_change_no_result() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(21);
        let (cols, rows) = (70, 50);
        let occupied = (0..cols * rows).map(|_| rng.random_bool(0.3)).collect();
        let world = crate::maps::GridMap::new("kept", cols, rows, occupied)
            .to_world()
            .unwrap();
        let grid = crate::grid::Grid::from_world(&world);
        let free: Vec<CellId> = (0..grid.len()).filter(|&c| grid.is_free(c)).collect();
        type Search = fn(&Problem) -> Option<Vec<Vec2>>;
        let searches: [Search; 3] = [astar_path, thetastar_path, exact_grid_path];
        let mut found = 0;
        for k in 0..40 {
            let (a, b) = (
                free[rng.random_range(0..free.len())],
                free[rng.random_range(0..free.len())],
            );
            let (s, g) = (grid.center(a), grid.center(b));
            let p = Problem::new(&world, &grid, s, g).unwrap();
            let search = searches[k % 3];
            let here = search(&p);
            let fresh = std::thread::scope(|t| t.spawn(|| search(&p)).join().unwrap());
            assert_eq!(here, fresh, "pair {k}");
            found += here.is_some() as usize;
        }
        assert!(found > 10, "{found} of 40 pairs joined");
        let kept = SearchArrays::take(grid.len());
        assert!(kept.state.iter().all(|&w| w == 0));
        assert!(kept.parent.iter().all(|&w| w == 0));
    }
}
