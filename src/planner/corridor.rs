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
//! least 4x coarser of the same colliders (at most `COARSE_CELLS` cells: a few
//! milliseconds), pulls its path tight with
//! the exact line of sight, and keeps whichever of the two paths is shorter. Theta*'s
//! segments are tested exactly against the colliders whatever the grid, and the pull keeps
//! a path exact-safe, so the guarantee does not depend on the coarse grid: it only guides.
//! A cell-exact grid (a map) pools its own cells into the coarse one ([`Grid::pooled`]:
//! the cells and clearances the rasteriser gives, to its rounding, without measuring a
//! collider): rasterising the coarse grid was most of a single plan's search on a large map.
//! A coarse grid closes gaps narrower than a few of its cells; there the colony's path
//! stands. `--preset paper` turns it off (`--no-corridor-candidate`).
//!
//! On smaller grids that are not the world itself (worlds of shapes, not cell-exact maps),
//! the same mistake showed on the quality suite's cluttered worlds (HACO no longer than
//! Theta* on 85 % of them), so the second opinion there is Lazy Theta* on the grid itself,
//! trusting the grid's cells for its sight ([`baselines::thetastar_guide`]: cheaper than
//! the exact sight), its segments then tested exactly (where one fails, the exact
//! Lazy Theta* between its ends replaces it), pulled tight. It runs only where the colony's path is at most `OPEN_RATIO`
//! times the straight line: where the route winds (the shipped zigzag and U-trap worlds),
//! the corridor is forced by walls and Theta*'s search floods the map, costing more than the
//! whole plan. Not on cell-exact grids: on the
//! Moving AI maps' longest pairs HACO was already no longer than Theta* on every pair, and
//! the guide would cost about a grid search more.

use crate::grid::Grid;
use crate::math::Vec2;
use crate::planner::{Budget, LineOfSight, Problem, baselines, refine};
use crate::world::World;

/// The small grids' guide runs only where the colony's path is at most this many times
/// the straight line from start to goal (see the module's text).
pub(crate) const OPEN_RATIO: f64 = 1.4;

/// The small grids' guide, shortcut, is pulled tight only where it is at most this much
/// longer than the colony's path: a looser gain cost instructions for the same results, a
/// tighter one lost length.
pub(crate) const TAUT_GAIN: f64 = 0.005;

/// The coarse grid has at most this many cells.
pub(crate) const COARSE_CELLS: usize = 1 << 16;

/// The coarse grid is at least this many times coarser along each axis, so that it has at
/// most a sixteenth of the cells and its search costs a small part of the plan: at 2x (a
/// quarter of the cells) it added a quarter to HACO's time on the 512 x 512 Moving AI maps
/// and shortened no path there.
pub(crate) const MIN_FACTOR: usize = 4;

/// How many fine cells a coarse cell spans along each axis: the smallest power of two that
/// brings the grid to `COARSE_CELLS`; `None` where that is under `MIN_FACTOR` (grids of
/// up to 262,144 cells: the shipped worlds, the 512 x 512 Moving AI maps).
pub fn coarse_factor(grid: &Grid) -> Option<usize> {
    let mut k = 1usize;
    while grid.len() / (k * k) > COARSE_CELLS {
        k *= 2;
    }
    (k >= MIN_FACTOR).then_some(k)
}

/// What [`prepare`] finds: the part of the second opinion that needs no more of the
/// colony's path than a bound on its length (`loose`, at least `mine`), so the planner runs
/// it beside the taut refinement, which only shortens the path; [`finish`] completes it.
#[derive(Debug, Clone, PartialEq)]
pub enum Early {
    /// No second opinion applies (a cell-exact grid).
    None,
    /// The guide on the grid, shortcut (`None`: it found no route).
    Guide(Option<Vec<Vec2>>),
    /// The path was too winding for the guide by `loose`; by `mine` it may not be.
    Later,
    /// The coarse grid's corridor, pulled tight, and the factor.
    Coarse(Option<Vec<Vec2>>, usize),
}

/// The early part of the second opinion on the corridor (see the module's text) of a path
/// from `start` to `goal` at most `loose` long, in `problem`'s world and grid.
pub fn prepare(
    problem: &Problem,
    (start, goal): (Vec2, Vec2),
    loose: f64,
    budget: &Budget,
) -> Early {
    let (world, grid, los) = (problem.world, problem.grid, &problem.los);
    if let Some(k) = coarse_factor(grid) {
        return Early::Coarse(coarse_corridor(world, grid, los, start, goal, budget), k);
    }
    if grid.is_cell_exact() {
        return Early::None;
    }
    if loose > OPEN_RATIO * start.distance(goal) {
        return Early::Later;
    }
    let path = guided_path(world, grid, los, start, goal);
    if budget.spent() {
        return Early::Guide(None);
    }
    // Pulled tight (in `finish`) only if it may beat the colony's: the pull after the
    // shortcuts gains a fraction of a percent (the bends' slide onto the corners they wrap).
    Early::Guide(path.map(|p| crate::planner::haco::adjust::shortcut(los, &p)))
}

/// The rest of the second opinion, for the colony's path of length `mine`, from what
/// [`prepare`] found: the corridor pulled tight and exact-safe, and how many times coarser
/// than the grid the grid it was found on was (1: the grid itself); `None` where none
/// applies or it found no route.
pub fn finish(
    early: Early,
    problem: &Problem,
    ends: (Vec2, Vec2),
    mine: f64,
    budget: &Budget,
) -> Option<(Vec<Vec2>, usize)> {
    match early {
        Early::None => None,
        Early::Coarse(path, k) => path.map(|p| (p, k)),
        Early::Later => match prepare(problem, ends, mine, budget) {
            Early::Later => None,
            early => finish(early, problem, ends, mine, budget),
        },
        Early::Guide(path) => {
            let path = path?;
            if crate::path::polyline_length(&path) > mine * (1.0 + TAUT_GAIN) {
                return None;
            }
            Some((
                refine::taut_until(&problem.los, &path, problem.grid.cell, budget).points,
                1,
            ))
        }
    }
}

/// Lazy Theta* trusting the grid's cells for its sight ([`baselines::thetastar_guide`]),
/// made exact-safe: each segment is tested exactly, and one the grid's sight was wrong
/// about (it grazes an obstacle between cells) is replaced by the exact Lazy Theta* between
/// its ends, a short search round the corner (the exact search of the whole route cost a
/// third of the paper world's plan more).
pub(crate) fn guided_path(
    world: &World,
    grid: &Grid,
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
) -> Option<Vec<Vec2>> {
    let problem = Problem::new(world, grid, start, goal).ok()?;
    let guide = baselines::thetastar_guide(&problem)?;
    let mut path = vec![guide[0]];
    for s in guide.windows(2) {
        if los.clear(s[0], s[1]) {
            path.push(s[1]);
        } else {
            let around = Problem::new(world, grid, s[0], s[1]).ok()?;
            path.extend(baselines::thetastar_path(&around)?.into_iter().skip(1));
        }
    }
    Some(path)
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
    budget: &Budget,
) -> Option<Vec<Vec2>> {
    let k = coarse_factor(grid)?;
    // A cell-exact grid pools its own cells: the coarse cells and clearances the
    // rasteriser gives (to its rounding), without measuring a collider.
    let coarse = grid.coarse_with(|| {
        grid.pooled(k)
            .unwrap_or_else(|| grid.resampled(world, grid.cell * k as f64))
    });
    let problem = Problem::new(world, coarse, start, goal).ok()?;
    if budget.spent() {
        return None;
    }
    let pts = baselines::thetastar_path(&problem)?;
    Some(refine::taut_until(los, &pts, grid.cell, budget).points)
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
