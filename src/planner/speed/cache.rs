//! The colony's shared caches, filled by the ants of every thread: results that are pure
//! functions of their key, so which thread computes one first does not change it.
//!
//! [`WalkCache`]: an adjusted path per distinct walk (pheromone ants repeat walks once they
//! converge, and a long maze walk costs tens of thousands of exact tests to adjust).
//! [`Verdicts`]: a yes/no per cell (the exact test of a smell cell's straight path2).

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Mutex, MutexGuard};

use crate::grid::CellId;

/// Results by walk, shared by every ant of every thread; keyed by a hash of the walk's
/// cells ([`WalkCache::key`]).
pub(crate) struct WalkCache<V> {
    map: Mutex<HashMap<u64, V>>,
}

impl<V: Clone> WalkCache<V> {
    pub(crate) fn new() -> Self {
        WalkCache {
            map: Mutex::new(HashMap::new()),
        }
    }

    /// The key of the walk through `cells`.
    pub(crate) fn key(cells: &[CellId]) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        cells.hash(&mut h);
        h.finish()
    }

    /// The result stored under `key`, if any.
    pub(crate) fn get(&self, key: u64) -> Option<V> {
        self.lock().get(&key).cloned()
    }

    /// Store `value` under `key`.
    pub(crate) fn insert(&self, key: u64, value: V) {
        self.lock().insert(key, value);
    }

    /// Whether a result is stored for the walk through `cells`.
    #[cfg(test)]
    pub(crate) fn contains(&self, cells: &[CellId]) -> bool {
        self.lock().contains_key(&Self::key(cells))
    }

    /// The map, even if a thread panicked holding it (its entries are still valid).
    fn lock(&self) -> MutexGuard<'_, HashMap<u64, V>> {
        self.map.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// A yes/no verdict per cell, computed once: 0 unknown, 1 yes, 2 no. Shared by the ants of
/// all threads; a verdict is a pure function of the cell, so races are benign.
pub(crate) struct Verdicts(Vec<AtomicU8>);

impl Verdicts {
    /// No verdict yet on any of `n` cells (zero pages, mapped only where one is stored).
    pub(crate) fn new(n: usize) -> Self {
        Verdicts(bytemuck::zeroed_vec(n))
    }

    /// The verdict on `cell`, from `decide` the first time it is asked for.
    #[inline]
    pub(crate) fn get_or(&self, cell: CellId, decide: impl FnOnce() -> bool) -> bool {
        match self.0[cell].load(Ordering::Relaxed) {
            1 => true,
            2 => false,
            _ => {
                let yes = decide();
                self.0[cell].store(if yes { 1 } else { 2 }, Ordering::Relaxed);
                yes
            }
        }
    }
}
