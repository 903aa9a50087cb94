//! Pheromone per cell and direction (paper §3.8, eqs. 3-5).
//!
//! "An ant moves along one of the three directions to the next grid, so there are three
//! pheromones in each grid": one value per (cell, slot), three slots for the forward moves,
//! eight for all8. Evaporation, τ ← ρτ, touches every value each iteration; it is applied
//! lazily through a common scale factor, so an iteration costs only its deposits however
//! large the grid is. The arithmetic is the paper's to rounding.

use crate::grid::CellId;

/// τ per (cell, slot) (§3.8), evaporated lazily through a common scale factor.
#[derive(Debug, Clone)]
pub struct Pheromone {
    slots: usize,
    tau0: f32,
    /// τ = scale · (base + stored): every value starts at stored = 0, so the array is
    /// allocated as zero pages that the system maps only when an ant's deposit touches them
    /// (τ0 written up front was a large share of a plan on a large grid).
    stored: Vec<f32>,
    base: f64,
    scale: f64,
}

impl Pheromone {
    /// Every value starts at `tau0`.
    pub fn new(cells: usize, slots: usize, tau0: f32) -> Self {
        Pheromone {
            slots,
            tau0,
            stored: vec![0.0; cells * slots],
            base: tau0 as f64,
            scale: 1.0,
        }
    }

    /// Values per cell: 3 for the forward moves, 8 for all8
    /// ([`Moves::slots`](crate::planner::Moves::slots)).
    pub fn slots(&self) -> usize {
        self.slots
    }

    /// τ of leaving `cell` by `slot`.
    #[inline]
    pub fn get(&self, cell: CellId, slot: usize) -> f64 {
        (self.base + self.stored[cell * self.slots + slot] as f64) * self.scale
    }

    /// Eq. (3)'s first term: τ ← ρτ on every value.
    pub fn evaporate(&mut self, rho: f32) {
        self.scale *= rho as f64;
        if self.scale < 1e-20 {
            // Fold the scale in (rarely: after hundreds of iterations).
            for v in &mut self.stored {
                *v = (*v as f64 * self.scale) as f32;
            }
            self.base *= self.scale;
            self.scale = 1.0;
        }
    }

    /// Eqs. (4)-(5): add Δτ (for one ant, P / L_k) to one (cell, slot).
    #[inline]
    pub fn deposit(&mut self, cell: CellId, slot: usize, amount: f64) {
        let v = &mut self.stored[cell * self.slots + slot];
        *v = (*v as f64 + amount / self.scale) as f32;
    }

    /// Back to `tau0` on the given cells (used when the world changes under them).
    pub fn reset_cells(&mut self, cells: impl IntoIterator<Item = CellId>) {
        let init = (self.tau0 as f64 / self.scale - self.base) as f32;
        for c in cells {
            for s in 0..self.slots {
                self.stored[c * self.slots + s] = init;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq3_to_5_one_iteration_by_hand() {
        // τ(t+n) = ρ τ(t) + Σ_k P / L_k, with τ0 = 1, ρ = 0.9, two ants through (cell 3,
        // slot 1) with adjusted lengths 100 and 200, P = 10.
        let mut p = Pheromone::new(10, 3, 1.0);
        p.evaporate(0.9);
        p.deposit(3, 1, 10.0 / 100.0);
        p.deposit(3, 1, 10.0 / 200.0);
        assert!((p.get(3, 1) - (0.9 + 0.1 + 0.05)).abs() < 1e-6);
        assert!((p.get(3, 0) - 0.9).abs() < 1e-6);
        assert!((p.get(9, 2) - 0.9).abs() < 1e-6);
        // A second iteration with no deposit evaporates everything again.
        p.evaporate(0.9);
        assert!((p.get(3, 1) - 0.9 * 1.05).abs() < 1e-6);
        assert!((p.get(0, 0) - 0.81).abs() < 1e-6);
    }

    #[test]
    fn lazy_scale_survives_many_iterations() {
        let mut p = Pheromone::new(2, 3, 1.0);
        for _ in 0..2000 {
            p.evaporate(0.9);
            p.deposit(0, 0, 0.1);
        }
        // Fixed point of τ = 0.9 τ + 0.1 is 1.0.
        assert!((p.get(0, 0) - 1.0).abs() < 1e-4, "{}", p.get(0, 0));
        assert!(p.get(1, 0) < 1e-30);
        p.reset_cells([1]);
        assert!((p.get(1, 2) - 1.0).abs() < 1e-6);
    }
}
