//! Baselines beside HACO, with the same output: grid A*, any-angle Theta*, and the exact
//! Euclidean shortest path (issue #6), one file each.

mod astar;
mod thetastar;
mod view;
mod visibility;

pub use astar::{
    astar_cells, astar_cells_with, astar_path, exact_grid_path, exact_grid_path_until,
};
pub use thetastar::{thetastar_guide, thetastar_path};
pub use visibility::{
    ARC_STEP, MAX_VISIBILITY_VERTICES, MAX_WAITING_EDGES, optimal_error_bound, optimal_path,
    optimal_path_until, visibility_graph_path, visibility_graph_path_all_corners,
};

use crate::grid::{CellId, DIRS8};
use crate::math::Vec2;
use crate::planner::Problem;

pub(crate) fn step_len(cell: f32, dir: usize) -> f64 {
    let (di, dj) = DIRS8[dir];
    if di != 0 && dj != 0 {
        cell as f64 * std::f64::consts::SQRT_2
    } else {
        cell as f64
    }
}

/// A cell's cost and whether it is closed, in one word whose zero is "not reached":
/// the cost's f64 bits with the sign bit for "closed", XOR the bits of infinity. The
/// searches keep arrays of the words (`vec![0u64; n]`, a zeroed allocation: zero pages),
/// so only the cells a search reaches are ever written.
#[derive(Clone, Copy)]
pub(crate) struct State(pub(crate) u64);

const INF_BITS: u64 = 0x7ff0_0000_0000_0000;
const CLOSED: u64 = 1 << 63;

impl State {
    #[inline]
    pub(crate) fn cost(self) -> f64 {
        f64::from_bits((self.0 ^ INF_BITS) & !CLOSED)
    }
    #[inline]
    pub(crate) fn closed(self) -> bool {
        (self.0 ^ INF_BITS) & CLOSED != 0
    }
    #[inline]
    pub(crate) fn open(cost: f64) -> State {
        State(cost.to_bits() ^ INF_BITS)
    }
    #[inline]
    pub(crate) fn close(self) -> State {
        State(((self.0 ^ INF_BITS) | CLOSED) ^ INF_BITS)
    }
}

/// The cells from the search's root to `end`, following `parent` (each cell's parent + 1,
/// 0 for none; the root is its own parent).
pub(crate) fn trace_back(parent: &[u32], end: CellId) -> Vec<CellId> {
    let mut cells = vec![end];
    let mut k = end;
    while parent[k] as usize != k + 1 {
        k = parent[k] as usize - 1;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The zero word is "not reached" (infinite cost, open); costs and the closed flag
    /// survive the encoding, 0 included; parents + 1 trace back to the root.
    #[test]
    fn search_state_and_parents_round_trip() {
        let none = State(0);
        assert!(none.cost().is_infinite() && !none.closed());
        for c in [0.0, 1e-9, 3.5, 1e6] {
            let open = State::open(c);
            assert_ne!(open.0, 0);
            assert_eq!(open.cost(), c);
            assert!(!open.closed());
            let shut = open.close();
            assert_eq!(shut.cost(), c);
            assert!(shut.closed());
        }
        // Root 2 (its own parent), then 2 -> 0 -> 3.
        let parent = [3, 0, 3, 1];
        assert_eq!(trace_back(&parent, 3), vec![2, 0, 3]);
        assert_eq!(trace_back(&parent, 2), vec![2]);
    }
}
