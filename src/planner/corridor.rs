//! A second opinion on the corridor (issue #11, section 2): beyond the paper.
//!
//! The colony's best path, pulled tight ([`super::refine`]), is the shortest path of its
//! corridor, but not always of the world: on large cluttered maps (the quality suite's
//! 1200 x 800-cell family) every ant walks the same way round some obstacle, more ants and
//! more iterations change nothing (40 ants instead of 10, or 40 iterations instead of the
//! stagnation stop, left 5 of 20 such worlds 1-5 % long), and Theta* found the shorter
//! corridor. The grid's octile-shortest corridor, pulled tight the same way, is no better
//! guide: octile costs misjudge corridors that differ by a few percent.
//!
//! So on large grids (over 262,144 cells) the planner also runs Lazy Theta* on a grid at
//! least 4x coarser of the same colliders (at most [`COARSE_CELLS`] cells: a few
//! milliseconds), pulls its path tight with
//! the exact line of sight, and keeps whichever of the two paths is shorter. Theta*'s
//! segments are tested exactly against the colliders whatever the grid, and the pull keeps
//! a path exact-safe, so the guarantee does not depend on the coarse grid: it only guides.
//! A coarse grid closes gaps narrower than a few of its cells; there the colony's path
//! stands. `--preset paper` turns it off (`--no-corridor-candidate`).

use std::time::Instant;

use crate::grid::Grid;
use crate::math::Vec2;
use crate::planner::{LineOfSight, Problem, baselines, refine};
use crate::world::World;

/// The coarse grid has at most this many cells.
pub const COARSE_CELLS: usize = 1 << 16;

/// The coarse grid is at least this many times coarser along each axis, so that it has at
/// most a sixteenth of the cells and its search costs a small part of the plan: at 2x (a
/// quarter of the cells) it added a quarter to HACO's time on the 512 x 512 Moving AI maps
/// and shortened no path there.
pub const MIN_FACTOR: usize = 4;

/// How many fine cells a coarse cell spans along each axis: the smallest power of two that
/// brings the grid to [`COARSE_CELLS`]; `None` where that is under [`MIN_FACTOR`] (grids of
/// up to 262,144 cells: the shipped worlds, the 512 x 512 Moving AI maps).
pub fn coarse_factor(grid: &Grid) -> Option<usize> {
    let mut k = 1usize;
    while grid.len() / (k * k) > COARSE_CELLS {
        k *= 2;
    }
    (k >= MIN_FACTOR).then_some(k)
}

/// The shortest path of the corridor Lazy Theta* finds on the coarse grid, pulled tight
/// with `los` (the fine grid's line of sight); `None` where the coarse grid finds no route
/// or the grid is small. Every segment is exact-safe.
pub fn coarse_corridor(
    world: &World,
    grid: &Grid,
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
    deadline: Option<Instant>,
) -> Option<Vec<Vec2>> {
    let k = coarse_factor(grid)?;
    let coarse = grid.coarse_with(|| Grid::with_cell(world, grid.cell * k as f32));
    let problem = Problem::new(world, coarse, start, goal).ok()?;
    if deadline.is_some_and(|d| Instant::now() >= d) {
        return None;
    }
    let pts = baselines::thetastar_path(&problem)?;
    Some(refine::taut_until(los, &pts, grid.cell, deadline).points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_grids_above_the_coarse_size_get_a_factor() {
        let g = |cols: usize, rows: usize| {
            Grid::from_blocked(cols, rows, 1.0, vec![false; cols * rows])
        };
        assert_eq!(coarse_factor(&g(256, 256)), None);
        assert_eq!(coarse_factor(&g(512, 512)), None);
        assert_eq!(coarse_factor(&g(513, 512)), Some(4));
        assert_eq!(coarse_factor(&g(1200, 800)), Some(4));
        assert_eq!(coarse_factor(&g(2000, 2000)), Some(8));
    }
}
