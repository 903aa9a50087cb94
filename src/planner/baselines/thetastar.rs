//! Lazy Theta*: any-angle paths with the exact line of sight.

use super::{step_len, with_ends};
use crate::grid::{CellId, DIRS8};
use crate::math::Vec2;
use crate::planner::Problem;
use crate::planner::speed::arrays::{SearchArrays, State, trace_back};
use crate::planner::speed::queue::{self, MonotoneQueue};

/// Lazy Theta* (Nash, Koenig and Tovey 2010): A* whose nodes take their grand-parent as
/// parent, assuming it in sight, and check that sight once, when the node is expanded; where
/// it fails, the best closed grid neighbour becomes the parent. Theta* checks sight for
/// every neighbour of every expansion; the lazy form checks once per expansion.
///
/// - `p` is the query: the world, its grid, the start and goal points and their cells.
///
/// Returns the any-angle path as points (start, the corners' cell centres, goal), every
/// segment exact-safe, or `None` where the search finds no way.
///
/// Sight is the exact line of sight of the colony's adjusting, kept to the grid's free
/// cells ([`LineOfSight::clear_in_free_cells`](crate::planner::LineOfSight::clear_in_free_cells)):
/// the clearance field proves most of a segment clear in a few leaps; each piece next to an
/// obstacle is refused if it crosses a blocked cell, else tested by parry (a walk of all the
/// cells first cost more than it saved on open maps). Where the grid is the world
/// ([`Grid::is_cell_exact`](crate::grid::Grid::is_cell_exact)) the grid decides it from the
/// two cells alone ([`Grid::exact_cells_clear`](crate::grid::Grid::exact_cells_clear)).
/// Nodes are opened along the grid's steps; a step a node keeps as its edge must be
/// exact-safe ([`Problem::safe_step`]), checked lazily as sight is, so most of the steps
/// never need an exact test.
///
/// # Example
///
/// ```
/// use antnav::planner::Problem;
/// use antnav::{Grid, World};
///
/// let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
/// let grid = Grid::from_world(&world);
/// let (start, goal) = (world.spec.start, world.spec.goal);
/// let problem = Problem::new(&world, &grid, start, goal).unwrap();
/// let path = antnav::planner::baselines::thetastar_path(&problem).unwrap();
/// assert_eq!((path[0], *path.last().unwrap()), (start, goal));
/// assert!(world.path_hit(&path, world.spec.robot.radius).is_none());
/// // Any-angle: no longer than the grid's 8-connected path.
/// let grid_path = antnav::planner::baselines::astar_path(&problem).unwrap();
/// use antnav::path::polyline_length;
/// assert!(polyline_length(&path) <= polyline_length(&grid_path));
/// ```
pub fn thetastar_path(p: &Problem) -> Option<Vec<Vec2>> {
    search(p, Sight::Exact)
}

/// Lazy Theta* with the grid's line of sight alone (no cell the segment's line crosses is
/// blocked; a grid step is allowed): a guide to a corridor, cheaper than the exact sight.
///
/// - `p` is the query: its grid, and its start and goal points and cells.
///
/// Returns the path as points (start, corners' cell centres, goal), or `None`. Its
/// segments are not tested against the colliders, so a caller tests them
/// ([`crate::planner::corridor`] does).
///
/// # Example
///
/// ```
/// use antnav::planner::Problem;
/// use antnav::{Grid, World};
///
/// let world = World::from_file(std::path::Path::new("worlds/paper.toml")).unwrap();
/// let grid = Grid::from_world(&world);
/// let (start, goal) = (world.spec.start, world.spec.goal);
/// let problem = Problem::new(&world, &grid, start, goal).unwrap();
/// let guide = antnav::planner::baselines::thetastar_guide(&problem).unwrap();
/// assert_eq!((guide[0], *guide.last().unwrap()), (start, goal));
/// ```
pub fn thetastar_guide(p: &Problem) -> Option<Vec<Vec2>> {
    search(p, Sight::Grid)
}

/// Which line of sight the search trusts.
#[derive(Clone, Copy, PartialEq)]
enum Sight {
    /// The exact test (exact-safe paths).
    Exact,
    /// The grid's cells alone.
    Grid,
}

/// Lazy Theta* from the problem's start cell to its goal cell, trusting `sight`: start, the
/// path's corner cells' centres, goal.
fn search(p: &Problem, sight: Sight) -> Option<Vec<Vec2>> {
    let g = p.grid;
    let n = g.len();
    let cols = g.cols;
    let (gi, gj) = g.coords(p.goal_cell);
    // Cost and closed flag per cell, and parent + 1 (0: none): zero until reached, as in
    // the grid A* ([`State`], [`SearchArrays`]).
    let mut arrays = SearchArrays::take(n);
    arrays.reach(p.start_cell);
    let SearchArrays {
        state,
        parent,
        touched,
    } = &mut arrays;
    let cost = |state: &[u64], c: CellId| State(state[c]).cost();
    let closed = |state: &[u64], c: CellId| State(state[c]).closed();
    // f, then among equal f the deeper node first, as in the grid A*.
    let mut heap = queue::Binary::default();
    let s = p.start_cell;
    state[s] = State::open(0.0).0;
    parent[s] = s as u32 + 1;
    // Rounded down a little, so it never overestimates.
    let h = |c: (usize, usize)| between(g.cell, c, (gi, gj)) * (1.0 - 1e-12);
    let key = |c: (usize, usize), gc: f64| queue::key(gc + h(c), gc);
    heap.put(key(g.coords(s), 0.0), s as u32);
    while let Some((_, c)) = heap.take() {
        let c = c as usize;
        if closed(state, c) {
            continue;
        }
        if parent[c] == 0 {
            // Reset below ("no safe way in yet") after this entry was queued: it waits for
            // a new offer, which queues it again.
            continue;
        }
        let cij = (c % cols, c / cols);
        let pc = parent[c] as usize - 1;
        if pc != c && !in_sight(p, sight, pc, c, (pc % cols, pc / cols), cij) {
            // The assumed parent is out of sight: the best closed neighbour joined to c by
            // an exact-safe step instead.
            let Some((via, nb)) = best_closed_neighbour(p, sight, state, c) else {
                // No safe way in yet: open again if a later node offers one.
                state[c] = 0;
                parent[c] = 0;
                continue;
            };
            state[c] = State::open(via).0;
            parent[c] = nb as u32 + 1;
        }
        state[c] = State(state[c]).close().0;
        if c == p.goal_cell {
            let cells = trace_back(parent, c);
            return Some(with_ends(p, cells.iter().map(|&c| g.center(c)).collect()));
        }
        let pc = parent[c] as usize - 1;
        let pij = (pc % cols, pc / cols);
        for (d, &(di, dj)) in DIRS8.iter().enumerate() {
            // The grid's steps; whether the exact disc clears the one a node keeps is
            // checked when it is expanded (`in_sight`, or the safe step to its new parent).
            let Some(nb) = g.step(c, d) else {
                continue;
            };
            if closed(state, nb) {
                continue;
            }
            let nij = (
                (cij.0 as i64 + di as i64) as usize,
                (cij.1 as i64 + dj as i64) as usize,
            );
            let cand = cost(state, pc) + between(g.cell, pij, nij);
            if cand < cost(state, nb) {
                if state[nb] == 0 {
                    touched.note(nb, n);
                }
                state[nb] = State::open(cand).0;
                parent[nb] = pc as u32 + 1;
                heap.put(key(nij, cand), nb as u32);
            }
        }
    }
    None
}

/// The distance between the centres of the cells at columns and rows `a` and `b`, on cells
/// of side `cell`: from the columns and rows, so no division per neighbour.
#[inline]
fn between(cell: f64, (ai, aj): (usize, usize), (bi, bj): (usize, usize)) -> f64 {
    let (di, dj) = (ai as f64 - bi as f64, aj as f64 - bj as f64);
    (di * di + dj * dj).sqrt() * cell
}

/// Whether cell `b` (at column and row `bij`) is in `sight` of cell `a` (at `aij`): for a
/// grid step, whether the step is allowed (exact-safe under [`Sight::Exact`]); else the line
/// of sight between their centres.
#[inline]
fn in_sight(
    p: &Problem,
    sight: Sight,
    a: CellId,
    b: CellId,
    (ai, aj): (usize, usize),
    (bi, bj): (usize, usize),
) -> bool {
    let g = p.grid;
    let (di, dj) = (bi as i64 - ai as i64, bj as i64 - aj as i64);
    if sight == Sight::Grid {
        let dir = DIRS8.iter().position(|&d| d == (di as i32, dj as i32));
        return match dir {
            Some(d) => g.step(a, d).is_some(),
            None => g.line_free(a, b),
        };
    }
    if di.abs() <= 1 && dj.abs() <= 1 {
        // A grid step: its exact verdict is cached.
        let dir = DIRS8.iter().position(|&d| d == (di as i32, dj as i32));
        return dir.is_some_and(|d| p.safe_step(a, d).is_some());
    }
    // Between cell centres on a cell-exact grid the cells crossed decide it, from the
    // cells' columns and rows alone (cheaper than turning cells into points and back).
    if let Some(clear) = g.exact_cells_clear(a, b, p.los.radius().max(1e-4)) {
        p.los.count_query();
        return clear;
    }
    p.los.clear_in_free_cells(g.center(a), g.center(b))
}

/// The closed neighbour of `c` through which `c` is cheapest to reach by a step `sight`
/// allows, with that cost; `None` where no closed neighbour has such a step.
#[inline]
fn best_closed_neighbour(
    p: &Problem,
    sight: Sight,
    state: &[u64],
    c: CellId,
) -> Option<(f64, CellId)> {
    let mut best = (f64::INFINITY, usize::MAX);
    for d in 0..8 {
        let step = match sight {
            Sight::Exact => p.safe_step(c, d),
            Sight::Grid => p.grid.step(c, d),
        };
        if let Some(nb) = step
            && State(state[nb]).closed()
        {
            let via = State(state[nb]).cost() + step_len(p.grid.cell, d);
            if via < best.0 {
                best = (via, nb);
            }
        }
    }
    (best.1 != usize::MAX).then_some(best)
}
