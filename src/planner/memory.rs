//! What a colony remembers between plans on the same world (warm replanning, issue #5).

use crate::grid::{CellId, Grid};

use super::{Moves, haco};

/// What a colony remembers between plans on the same world (warm replanning, issue #5).
#[derive(Debug, Clone)]
pub struct ColonyMemory {
    /// The pheromone the last plan left.
    pub pheromone: haco::Pheromone,
    /// The grid's blocked cells when the pheromone was laid.
    pub blocked: Vec<bool>,
    /// The moves it was laid for: its slots per cell are theirs (3 forward, 8 for all8).
    pub moves: Moves,
}

impl ColonyMemory {
    /// Reset the pheromone the change from `self.blocked` to `grid` invalidates. A trail
    /// that ran into a new obstacle now leads ants into a dead angle well before they touch
    /// it, so the reset covers the changed cells and a margin round them as wide as half
    /// the change's extent (at least 4 cells); pheromone further away is kept.
    pub(crate) fn invalidate(&mut self, grid: &Grid) {
        let changed: Vec<CellId> = (0..grid.len())
            .filter(|&c| grid.is_blocked(c) != self.blocked[c])
            .collect();
        if changed.is_empty() {
            return;
        }
        let (mut lo, mut hi) = ((usize::MAX, usize::MAX), (0usize, 0usize));
        for &c in &changed {
            let (i, j) = grid.coords(c);
            lo = (lo.0.min(i), lo.1.min(j));
            hi = (hi.0.max(i), hi.1.max(j));
        }
        let extent = ((hi.0 - lo.0).max(hi.1 - lo.1) + 1) as i32;
        let margin = (extent / 2).max(4);
        let mut reset = vec![false; grid.len()];
        for &c in &changed {
            for dj in -margin..=margin {
                for di in -margin..=margin {
                    if let Some(n) = grid.offset(c, di, dj) {
                        reset[n] = true;
                    }
                }
            }
        }
        self.pheromone
            .reset_cells((0..grid.len()).filter(|&c| reset[c]));
        self.blocked = grid.blocked().to_vec();
    }
}
