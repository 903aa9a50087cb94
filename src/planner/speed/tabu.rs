//! An ant's tabu list (Definition 1: no cell twice), kept per thread as stamps: cell c is tabu
//! for the current ant iff `tabu[c] == stamp`, so starting a new ant costs nothing and no
//! array is allocated per ant.

use std::cell::RefCell;

/// A thread's tabu list and the current ant's stamp.
struct Scratch {
    tabu: Vec<u32>,
    stamp: u32,
}

impl Scratch {
    fn next_stamp(&mut self, cells: usize) -> u32 {
        if self.tabu.len() != cells {
            self.tabu = vec![0; cells];
            self.stamp = 0;
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.tabu.fill(0);
            self.stamp = 1;
        }
        self.stamp
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = const { RefCell::new(Scratch { tabu: Vec::new(), stamp: 0 }) };
}

/// One ant's tabu list: the thread's stamps and the ant's own stamp.
pub(crate) struct TabuList<'s> {
    cells: &'s mut [u32],
    stamp: u32,
}

impl TabuList<'_> {
    /// Whether the ant has been at cell `c`.
    #[inline]
    pub(crate) fn contains(&self, c: usize) -> bool {
        self.cells[c] == self.stamp
    }

    /// The ant is at cell `c`.
    #[inline]
    pub(crate) fn insert(&mut self, c: usize) {
        self.cells[c] = self.stamp;
    }
}

/// Run `walk` with an empty tabu list for a grid of `cells` cells.
#[inline]
pub(crate) fn with_tabu<R>(cells: usize, walk: impl FnOnce(&mut TabuList) -> R) -> R {
    SCRATCH.with(|scratch| {
        let mut scratch = scratch.borrow_mut();
        let stamp = scratch.next_stamp(cells);
        walk(&mut TabuList {
            cells: &mut scratch.tabu,
            stamp,
        })
    })
}
