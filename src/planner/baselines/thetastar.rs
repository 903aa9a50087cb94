//! Lazy Theta*: any-angle paths with the exact line of sight.

use super::{SearchArrays, State, step_len, trace_back, with_ends};
use crate::grid::{CellId, DIRS8};
use crate::math::Vec2;
use crate::planner::Problem;
use crate::planner::queue::{self, MonotoneQueue};

/// Lazy Theta* (Nash, Koenig and Tovey 2010): A* whose nodes take their grand-parent as
/// parent, assuming it in sight, and check that sight once, when the node is expanded; where
/// it fails, the best closed grid neighbour becomes the parent. Theta* checks sight for
/// every neighbour of every expansion; the lazy form checks once per expansion.
///
/// Sight is the exact line of sight of the colony's adjusting, kept to the grid's free
/// cells ([`LineOfSight::clear_in_free_cells`](crate::planner::LineOfSight::clear_in_free_cells)): the clearance field proves most of a
/// segment clear in a few leaps; each piece next to an obstacle is refused if it crosses a
/// blocked cell, else tested by parry. Where the grid is the world
/// ([`Grid::is_cell_exact`](crate::grid::Grid::is_cell_exact)) the grid decides it from the
/// two cells alone ([`Grid::exact_cells_clear`](crate::grid::Grid::exact_cells_clear)).
/// Every segment of the path is exact-safe. (A walk of
/// all the cells first cost more than it saved on open maps: 98.5 % of the sight checks on a
/// 2000 x 2000 map passed it, 250 cells each on average.) Nodes are
/// opened along the grid's steps; a step a node keeps as its edge must be exact-safe
/// ([`Problem::safe_step`]), checked lazily as sight is, so most of the steps never need an
/// exact test (measured on a 512 x 512 maze: checking every step of every expansion was
/// 40 % of the search).
pub fn thetastar_path(p: &Problem) -> Option<Vec<Vec2>> {
    search(p, Sight::Exact)
}

/// Lazy Theta* with the grid's line of sight alone (no cell the segment's line crosses is
/// blocked; a grid step is allowed): a guide to a corridor, cheaper than the exact sight,
/// but its segments are not tested against the colliders, so a caller tests them
/// ([`crate::planner::corridor`] does).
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

fn search(p: &Problem, sight: Sight) -> Option<Vec<Vec2>> {
    let g = p.grid;
    let n = g.len();
    let cols = g.cols;
    let cell = g.cell;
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
    // Distances between cell centres from the cells' columns and rows: no division per
    // neighbour (a cell id's column and row cost one; they were most of the loop).
    let between = |(ai, aj): (usize, usize), (bi, bj): (usize, usize)| -> f64 {
        let (di, dj) = (ai as f64 - bi as f64, aj as f64 - bj as f64);
        (di * di + dj * dj).sqrt() * cell
    };
    // Rounded down a little, so it never overestimates.
    let h = |c: (usize, usize)| between(c, (gi, gj)) * (1.0 - 1e-12);
    let key = |c: (usize, usize), gc: f64| queue::key(gc + h(c), gc);
    let in_sight = |a: CellId, b: CellId, (ai, aj): (usize, usize), (bi, bj): (usize, usize)| {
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
        // cells' columns and rows alone (Berlin_0_256: 11 % of Theta*'s instructions were
        // turning cells into points and back).
        if let Some(clear) = g.exact_cells_clear(a, b, p.los.radius().max(1e-4)) {
            p.los.count_query();
            return clear;
        }
        p.los.clear_in_free_cells(g.center(a), g.center(b))
    };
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
        if pc != c && !in_sight(pc, c, (pc % cols, pc / cols), cij) {
            // The assumed parent is out of sight: the best closed neighbour joined to c by
            // an exact-safe step instead.
            let mut best = (f64::INFINITY, usize::MAX);
            for d in 0..8 {
                let step = match sight {
                    Sight::Exact => p.safe_step(c, d),
                    Sight::Grid => g.step(c, d),
                };
                if let Some(nb) = step
                    && closed(state, nb)
                {
                    let via = cost(state, nb) + step_len(g.cell, d);
                    if via < best.0 {
                        best = (via, nb);
                    }
                }
            }
            if best.1 == usize::MAX {
                // No safe way in yet: open again if a later node offers one.
                state[c] = 0;
                parent[c] = 0;
                continue;
            }
            state[c] = State::open(best.0).0;
            parent[c] = best.1 as u32 + 1;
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
            let cand = cost(state, pc) + between(pij, nij);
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
