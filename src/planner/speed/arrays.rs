//! A grid search's per-cell arrays (cost, closed flag, parent), kept on the thread between
//! searches and cleared only where the last one wrote: [`SearchArrays`], [`State`],
//! [`trace_back`]. Used by the grid A* and Lazy Theta* (`baselines`).

use super::scratch::Touched;
use crate::grid::CellId;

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

/// A grid search's per-cell words ([`State`]) and parents + 1, all zero when taken.
///
/// Kept on the thread between searches of grids of one size and cleared only where the
/// last search wrote: fresh arrays per search were cleared or faulted in page by page each
/// time, a large share of a search on a large map. The first search on a thread gets zero
/// pages, as before; each thread keeps at most one pair (the last size it searched).
pub(crate) struct SearchArrays {
    /// Per cell, its [`State`] word (0: not reached).
    pub(crate) state: Vec<u64>,
    /// Per cell, its parent + 1 (0: none).
    pub(crate) parent: Vec<u32>,
    /// The cells the search wrote (whose word was 0 when it first wrote them).
    pub(crate) touched: Touched,
}

/// The arrays a [`SearchArrays`] hands back: state, parents, the touched list (empty).
type Spare = (Vec<u64>, Vec<u32>, Touched);

thread_local! {
    static SPARE: std::cell::RefCell<Option<Spare>> = const { std::cell::RefCell::new(None) };
}

impl SearchArrays {
    /// Arrays for a grid of `n` cells: the thread's spare ones if they are that size, else
    /// new zeroed ones.
    pub(crate) fn take(n: usize) -> SearchArrays {
        let spare = SPARE.with(|s| s.borrow_mut().take());
        match spare {
            Some((state, parent, touched)) if state.len() == n => SearchArrays {
                state,
                parent,
                touched,
            },
            _ => SearchArrays {
                state: vec![0; n],
                parent: vec![0; n],
                touched: Touched::default(),
            },
        }
    }

    /// Note that the search is about to write cell `c`'s word or parent: called before
    /// every write to a cell that may not have been reached yet.
    #[inline]
    pub(crate) fn reach(&mut self, c: CellId) {
        if self.state[c] == 0 {
            self.touched.note(c, self.state.len());
        }
    }
}

impl Drop for SearchArrays {
    /// Clear what the search wrote and keep the arrays as the thread's spare.
    fn drop(&mut self) {
        self.touched.clear(&mut self.state);
        self.touched.clear(&mut self.parent);
        self.touched.forget();
        let arrays = (
            std::mem::take(&mut self.state),
            std::mem::take(&mut self.parent),
            std::mem::take(&mut self.touched),
        );
        // During a thread's teardown the slot may be gone: the arrays are then freed.
        let _ = SPARE.try_with(|s| {
            if let Ok(mut slot) = s.try_borrow_mut() {
                *slot = Some(arrays);
            }
        });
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
