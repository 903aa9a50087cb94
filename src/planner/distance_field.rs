//! Shortest grid distance from every free cell to the goal (8-connected, no corner cutting).
//!
//! It answers three questions: is there a path at all (so "no path" is reported at once,
//! never after a fruitless colony search), how far is the goal (the all8 ants' heuristic η,
//! and the bound on a walk's length), and it is the grid's own optimum to compare with.
//! Written over flat arrays rather than with `pathfinding::dijkstra_all`, whose hash map
//! would cost more than the search on large grids.

use std::cmp::Reverse;

use std::collections::BinaryHeap;

use radix_heap::RadixHeapMap;

use crate::grid::{CellId, Grid};
use crate::planner::moves::DIRS8;

/// Shortest 8-connected grid distance from each cell to the goal, world units; infinite where
/// the goal cannot be reached or the cell was not settled.
#[derive(Debug, Clone)]
pub struct DistanceField {
    dist: Vec<f32>,
}

/// How far beyond the shortest start-goal route [`DistanceField::toward`] settles cells:
/// every cell x with d(start, x) + d(x, goal) up to (1 + this) times the optimum, plus
/// [`FIELD_MARGIN_CELLS`] cells. Measured on the Nav2 10 % map, 30 random pairs: 0.25 took
/// 119 ms median per plan and 0 took 49 ms, for the same mean length (57.44 / 57.43 m);
/// the Moving AI maps' and the shipped worlds' lengths were the same or shorter.
pub const FIELD_SLACK: f32 = 0.0;
/// See [`FIELD_SLACK`].
pub const FIELD_MARGIN_CELLS: f32 = 32.0;

/// Grids from this many cells on search with the radix heap.
const RADIX_FROM_CELLS: usize = 1 << 20;

/// A min-queue of (key, cell) whose keys never go below the last one taken.
trait MonotoneQueue: Default {
    fn put(&mut self, key: u32, cell: u32);
    fn take(&mut self) -> Option<(u32, u32)>;
}

impl MonotoneQueue for RadixHeapMap<Reverse<u32>, u32> {
    #[inline]
    fn put(&mut self, key: u32, cell: u32) {
        self.push(Reverse(key), cell);
    }
    #[inline]
    fn take(&mut self) -> Option<(u32, u32)> {
        self.pop().map(|(Reverse(k), c)| (k, c))
    }
}

/// Key and cell packed into one word: one comparison per sift step.
impl MonotoneQueue for BinaryHeap<Reverse<u64>> {
    #[inline]
    fn put(&mut self, key: u32, cell: u32) {
        self.push(Reverse(((key as u64) << 32) | cell as u64));
    }
    #[inline]
    fn take(&mut self) -> Option<(u32, u32)> {
        self.pop().map(|Reverse(e)| ((e >> 32) as u32, e as u32))
    }
}

impl DistanceField {
    /// The field over every cell that can reach the goal.
    pub fn compute(grid: &Grid, goal: CellId) -> DistanceField {
        Self::search(grid, goal, None)
    }

    /// The field where a route from `start` can use it: a backward A* from the goal towards
    /// `start` (octile heuristic, consistent), continued after it settles `start` until every
    /// cell on a route at most `FIELD_MARGIN_CELLS` (32) cells longer than the shortest is
    /// settled (see `FIELD_SLACK`). Those distances are exact; cells beyond are infinite,
    /// as if unreachable: a walk through one is far off every short route. On a 2000 x 2000
    /// map a short pair settles a small fraction of the cells the full field does. When
    /// `start` cannot reach the goal, the search has settled the goal's whole component,
    /// so an infinite start is still a proof.
    pub fn toward(grid: &Grid, goal: CellId, start: CellId) -> DistanceField {
        Self::search(grid, goal, Some(start))
    }

    fn search(grid: &Grid, goal: CellId, start: Option<CellId>) -> DistanceField {
        // A radix heap: Dijkstra's and a consistent A*'s keys only grow, which lets it beat
        // a binary heap on large grids (measured on 2000 x 2000: a pair 30 m apart 67 ms ->
        // 47 ms, corner to corner 80 -> 65 ms); on small ones its 33 buckets cost more than
        // they save (arena, 49 x 49: 0.19 ms with a binary heap, 0.29 ms without).
        if grid.len() >= RADIX_FROM_CELLS {
            Self::search_with::<RadixHeapMap<Reverse<u32>, u32>>(grid, goal, start)
        } else {
            Self::search_with::<BinaryHeap<Reverse<u64>>>(grid, goal, start)
        }
    }

    fn search_with<Q: MonotoneQueue>(
        grid: &Grid,
        goal: CellId,
        start: Option<CellId>,
    ) -> DistanceField {
        let n = grid.len();
        let cols = grid.cols;
        // Where the ellipse of routes within the bound (foci start and goal) covers most of
        // the grid, a plain Dijkstra with the same bound settles the same cells faster than
        // the A* (measured on 2000 x 2000 with a slack of 25 %: 0.28 s against 0.73 s corner
        // to corner). With the slack at 0 the ellipse is thin, so this is the small grids'
        // and near pairs' case.
        let toward = start.filter(|&s| {
            let dx = (s % cols).abs_diff(goal % cols) as f64;
            let dy = (s / cols).abs_diff(goal / cols) as f64;
            let c = dx.hypot(dy);
            let a = ((1.0 + FIELD_SLACK as f64) * c + FIELD_MARGIN_CELLS as f64) / 2.0;
            let b = (a * a - c * c / 4.0).max(0.0).sqrt();
            std::f64::consts::PI * a * b < 0.5 * n as f64
        });
        // A closed cell keeps its distance with the sign bit set (-0.0 for the goal), so one
        // array answers both "closed?" and "shorter?": no positive distance is below it.
        let mut dist = vec![f32::INFINITY; n];
        // Keys are f32 bits (non-negative floats order like their bit patterns), never below
        // the last one popped (rounding of the heuristic could dip a key a few ulps under it).
        let mut heap = Q::default();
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
            heap.put(h(goal % cols, goal / cols).to_bits(), goal as u32);
        }
        let diag = cell * std::f32::consts::SQRT_2;
        let offset: [isize; 8] =
            std::array::from_fn(|k| DIRS8[k].0 as isize + DIRS8[k].1 as isize * cols as isize);
        let mut bound = f32::INFINITY;
        while let Some((key, id)) = heap.take() {
            let id = id as usize;
            let d = dist[id];
            if d.is_sign_negative() {
                continue;
            }
            if f32::from_bits(key) > bound {
                break;
            }
            // An entry pushed before a shorter way to the cell was found has a larger key
            // than the newer one, so the cell is closed by then: `d` is its distance.
            dist[id] = -d;
            if Some(id) == start {
                bound = d * (1.0 + FIELD_SLACK) + FIELD_MARGIN_CELLS * cell;
            }
            let (i, j) = (id % cols, id / cols);
            // Steps are symmetric, so stepping from `id` equals stepping into it.
            let mut mask = grid.step_mask(id);
            while mask != 0 {
                let dir = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let nb = (id as isize + offset[dir]) as usize;
                let nd = d + if dir % 2 == 1 { diag } else { cell };
                if nd < dist[nb] {
                    dist[nb] = nd;
                    let k = if toward.is_some() {
                        let (di, dj) = DIRS8[dir];
                        let (ni, nj) = (
                            (i as i64 + di as i64) as usize,
                            (j as i64 + dj as i64) as usize,
                        );
                        (nd + h(ni, nj)).to_bits().max(key)
                    } else {
                        nd.to_bits()
                    };
                    heap.put(k, nb as u32);
                }
            }
        }
        // Closed cells: their distance. Others are upper bounds at best: unknown.
        for d in dist.iter_mut() {
            *d = if d.is_sign_negative() {
                -*d
            } else {
                f32::INFINITY
            };
        }
        DistanceField { dist }
    }

    /// Grid distance to the goal; infinite when the goal cannot be reached.
    #[inline]
    pub fn get(&self, id: CellId) -> f32 {
        self.dist[id]
    }

    /// Whether the cell has a finite distance: it reaches the goal (within the settled part,
    /// for [`DistanceField::toward`]).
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
    fn both_queues_give_the_same_field() {
        // Scattered walls on 60 x 40; full and bounded fields through either queue.
        let (w, h) = (60, 40);
        let b: Vec<bool> = (0..w * h).map(|k| (k * 7919) % 11 == 0).collect();
        let g = Grid::from_blocked(w, h, 0.5, b);
        let (goal, start) = (g.id(1, 1), g.id(55, 37));
        assert!(g.is_free(goal) && g.is_free(start));
        for toward in [None, Some(start)] {
            let radix =
                DistanceField::search_with::<RadixHeapMap<Reverse<u32>, u32>>(&g, goal, toward);
            let binary = DistanceField::search_with::<BinaryHeap<Reverse<u64>>>(&g, goal, toward);
            assert!(radix.reachable(start));
            for c in 0..g.len() {
                assert_eq!(radix.get(c), binary.get(c), "cell {c}");
            }
        }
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
