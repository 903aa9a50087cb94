//! Shortest grid distance from every free cell to the goal (8-connected, no corner cutting).
//!
//! It answers three questions: is there a path at all (so "no path" is reported at once,
//! never after a fruitless colony search), how far is the goal (the all8 ants' heuristic η,
//! and the bound on a walk's length), and it is the grid's own optimum to compare with.
//! Written over flat arrays rather than with `pathfinding::dijkstra_all`, whose hash map
//! would cost more than the search on large grids.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::grid::{CellId, Grid};
use crate::planner::moves::DIRS8;

#[derive(Debug, Clone)]
pub struct DistanceField {
    dist: Vec<f32>,
}

impl DistanceField {
    pub fn compute(grid: &Grid, goal: CellId) -> DistanceField {
        let mut dist = vec![f32::INFINITY; grid.len()];
        let mut heap = BinaryHeap::new();
        if grid.is_free(goal) {
            dist[goal] = 0.0;
            heap.push(Reverse((0u32, goal as u32)));
        }
        let diag = grid.cell * std::f32::consts::SQRT_2;
        while let Some(Reverse((dbits, id))) = heap.pop() {
            let d = f32::from_bits(dbits);
            let id = id as usize;
            if d > dist[id] {
                continue;
            }
            for (dir, (di, dj)) in DIRS8.iter().enumerate() {
                // Steps are symmetric, so stepping from `id` equals stepping into it.
                let Some(n) = grid.step(id, dir) else {
                    continue;
                };
                let nd = d + if *di != 0 && *dj != 0 {
                    diag
                } else {
                    grid.cell
                };
                if nd < dist[n] {
                    dist[n] = nd;
                    // Non-negative floats order like their bit patterns.
                    heap.push(Reverse((nd.to_bits(), n as u32)));
                }
            }
        }
        DistanceField { dist }
    }

    /// Grid distance to the goal; infinite when the goal cannot be reached.
    #[inline]
    pub fn get(&self, id: CellId) -> f32 {
        self.dist[id]
    }

    pub fn reachable(&self, id: CellId) -> bool {
        self.dist[id].is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octile_distances_around_a_wall() {
        // 5 x 3, a wall at column 2 in rows 0 and 1: the way round goes over the top row.
        let mut b = vec![false; 15];
        b[2] = true;
        b[5 + 2] = true;
        let g = Grid::from_blocked(5, 3, 1.0, b);
        let f = DistanceField::compute(&g, g.id(4, 0));
        assert_eq!(f.get(g.id(3, 0)), 1.0);
        assert!(!f.get(g.id(2, 0)).is_finite());
        // Up to (1,2) for 1 + sqrt2, along the top row past the wall for 2, down to the goal
        // for 1 + sqrt2: no diagonal may cut the wall's corner at (2,1).
        let d = f.get(g.id(0, 0));
        let expect = 4.0 + 2.0 * std::f32::consts::SQRT_2;
        assert!((d - expect).abs() < 1e-4, "{d}");
        assert!(f.reachable(g.id(0, 0)));
    }

    #[test]
    fn sealed_goal_is_unreachable() {
        let mut b = vec![false; 25];
        for (i, j) in [
            (1, 1),
            (2, 1),
            (3, 1),
            (1, 2),
            (3, 2),
            (1, 3),
            (2, 3),
            (3, 3),
        ] {
            b[j * 5 + i] = true;
        }
        let g = Grid::from_blocked(5, 5, 1.0, b);
        let f = DistanceField::compute(&g, g.id(2, 2));
        assert!(!f.reachable(g.id(0, 0)));
        assert!(f.reachable(g.id(2, 2)));
    }
}
