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

/// How far beyond the shortest start-goal route [`DistanceField::toward`] settles cells:
/// every cell x with d(start, x) + d(x, goal) up to (1 + this) times the optimum, plus
/// [`FIELD_MARGIN_CELLS`].
pub const FIELD_SLACK: f32 = 0.25;
/// See [`FIELD_SLACK`].
pub const FIELD_MARGIN_CELLS: f32 = 32.0;

impl DistanceField {
    /// The field over every cell that can reach the goal.
    pub fn compute(grid: &Grid, goal: CellId) -> DistanceField {
        Self::search(grid, goal, None)
    }

    /// The field where a route from `start` can use it: a backward A* from the goal towards
    /// `start` (octile heuristic, consistent), continued after it settles `start` until every
    /// cell on a route at most [`FIELD_SLACK`] longer than the shortest (plus a margin) is
    /// settled. Those distances are exact; cells beyond are infinite, as if unreachable: a
    /// walk through one is longer than a quarter above the optimum. On a 2000 x 2000 map
    /// with a pair 57 m apart this settles a tenth of the cells the full field does. When
    /// `start` cannot reach the goal, the search has settled the goal's whole component,
    /// so an infinite start is still a proof.
    pub fn toward(grid: &Grid, goal: CellId, start: CellId) -> DistanceField {
        Self::search(grid, goal, Some(start))
    }

    fn search(grid: &Grid, goal: CellId, start: Option<CellId>) -> DistanceField {
        let n = grid.len();
        let cols = grid.cols;
        // Where the ellipse of routes within the slack (foci start and goal) covers most of
        // the grid, a plain Dijkstra with the same bound settles the same cells faster
        // than the A* (measured on 2000 x 2000: 0.28 s against 0.73 s corner to corner).
        let toward = start.filter(|&s| {
            let dx = (s % cols).abs_diff(goal % cols) as f64;
            let dy = (s / cols).abs_diff(goal / cols) as f64;
            let c = dx.hypot(dy);
            let a = ((1.0 + FIELD_SLACK as f64) * c + FIELD_MARGIN_CELLS as f64) / 2.0;
            let b = (a * a - c * c / 4.0).max(0.0).sqrt();
            std::f64::consts::PI * a * b < 0.5 * n as f64
        });
        let mut dist = vec![f32::INFINITY; n];
        let mut closed = vec![false; n];
        // (key, inverted distance, cell): key = distance + heuristic; non-negative floats
        // order like their bit patterns. Among equal keys the farthest from the goal comes
        // first (depth first along the plateau of equal keys, which open ground is full of:
        // breadth first there made the search three times slower).
        let mut heap: BinaryHeap<Reverse<(u32, u32, u32)>> = BinaryHeap::new();
        let cell = grid.cell;
        let (si, sj) = toward.map_or((0, 0), |s| (s % cols, s / cols));
        let h = |i: usize, j: usize| -> f32 {
            if toward.is_none() {
                return 0.0;
            }
            let dx = i.abs_diff(si) as f32;
            let dy = j.abs_diff(sj) as f32;
            // Rounded down a little: never above the true distance.
            (dx.max(dy) + (std::f32::consts::SQRT_2 - 1.0) * dx.min(dy)) * cell * (1.0 - 1e-6)
        };
        if grid.is_free(goal) {
            dist[goal] = 0.0;
            heap.push(Reverse((
                h(goal % cols, goal / cols).to_bits(),
                !0u32,
                goal as u32,
            )));
        }
        let diag = cell * std::f32::consts::SQRT_2;
        let mut bound = f32::INFINITY;
        while let Some(Reverse((key, inv_d, id))) = heap.pop() {
            let d = f32::from_bits(!inv_d);
            let id = id as usize;
            if closed[id] || d > dist[id] {
                continue;
            }
            if f32::from_bits(key) > bound {
                heap.push(Reverse((key, inv_d, id as u32)));
                break;
            }
            closed[id] = true;
            if Some(id) == start {
                bound = d * (1.0 + FIELD_SLACK) + FIELD_MARGIN_CELLS * cell;
            }
            let (i, j) = ((id % cols) as i64, (id / cols) as i64);
            for (dir, (di, dj)) in DIRS8.iter().enumerate() {
                // Steps are symmetric, so stepping from `id` equals stepping into it.
                let Some(nb) = grid.step(id, dir) else {
                    continue;
                };
                if closed[nb] {
                    continue;
                }
                let nd = d + if *di != 0 && *dj != 0 { diag } else { cell };
                if nd < dist[nb] {
                    dist[nb] = nd;
                    let (ni, nj) = ((i + *di as i64) as usize, (j + *dj as i64) as usize);
                    heap.push(Reverse((
                        (nd + h(ni, nj)).to_bits(),
                        !nd.to_bits(),
                        nb as u32,
                    )));
                }
            }
        }
        // Tentative distances of cells still open are upper bounds only: unknown.
        for Reverse((_, _, id)) in heap {
            if !closed[id as usize] {
                dist[id as usize] = f32::INFINITY;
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
