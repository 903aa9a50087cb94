//! The open lists of the grid searches (the distance field, A*): min-queues of (key, cell)
//! whose keys never go below the last one taken, as Dijkstra's and a consistent A*'s do.
//!
//! The distance field's keys are f32 bits: on large grids a radix heap (`radix_heap`), whose
//! buckets by the highest differing key bit make a pop cheaper than a binary heap's sift
//! through 20 levels; on small grids a binary heap, since the radix heap's 33 buckets cost
//! more than they save there. A*'s keys carry a tie-break too (64 bits): a binary heap.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use radix_heap::RadixHeapMap;

/// Grids from this many cells on search with the radix heap (measured on the distance
/// field: 2000 x 2000, a pair 30 m apart 67 -> 47 ms, corner to corner 80 -> 65 ms; the
/// 49 x 49 arena 0.19 ms with a binary heap, 0.29 ms without).
pub(crate) const RADIX_FROM_CELLS: usize = 1 << 20;

/// A min-queue of (key, cell) whose keys never go below the last one taken.
pub(crate) trait MonotoneQueue: Default {
    type Key: Copy + Ord;
    fn put(&mut self, key: Self::Key, cell: u32);
    fn take(&mut self) -> Option<(Self::Key, u32)>;
}

/// The radix heap over 32-bit keys (the distance field's f32 bits), with the last key
/// taken: a key under it is raised to it (rounding of a heuristic can dip a key a few ulps
/// under). Over 64-bit keys its 65 buckets made A* a third slower than a binary heap.
#[derive(Default)]
pub(crate) struct Radix {
    heap: RadixHeapMap<Reverse<u32>, u32>,
    last: u32,
}

impl MonotoneQueue for Radix {
    type Key = u32;
    #[inline]
    fn put(&mut self, key: u32, cell: u32) {
        self.heap.push(Reverse(key.max(self.last)), cell);
    }
    #[inline]
    fn take(&mut self) -> Option<(u32, u32)> {
        let (Reverse(k), c) = self.heap.pop()?;
        self.last = k;
        Some((k, c))
    }
}

/// A binary heap over 32-bit keys, key and cell packed in one word (one comparison per
/// sift step); ties by cell.
#[derive(Default)]
pub(crate) struct Packed {
    heap: BinaryHeap<Reverse<u64>>,
}

impl MonotoneQueue for Packed {
    type Key = u32;
    #[inline]
    fn put(&mut self, key: u32, cell: u32) {
        self.heap.push(Reverse((key as u64) << 32 | cell as u64));
    }
    #[inline]
    fn take(&mut self) -> Option<(u32, u32)> {
        self.heap
            .pop()
            .map(|Reverse(e)| ((e >> 32) as u32, e as u32))
    }
}

/// A binary heap over 64-bit keys ([`key`]: f, then the larger g), ties by cell.
#[derive(Default)]
pub(crate) struct Binary {
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

impl MonotoneQueue for Binary {
    type Key = u64;
    #[inline]
    fn put(&mut self, key: u64, cell: u32) {
        self.heap.push(Reverse((key, cell)));
    }
    #[inline]
    fn take(&mut self) -> Option<(u64, u32)> {
        self.heap.pop().map(|Reverse(e)| e)
    }
}

/// The key of an A* node: its f (non-negative, rounded to f32; non-negative floats order
/// like their bit patterns) in the high half, and of two with equal f the larger g first
/// (deeper first: A* settles a long straight corridor without expanding its ties).
/// Measured against exact f64 keys (f, then g): rounding f merges the ties that float
/// noise splits, and deeper-first then settles them; on the Nav2 maps' random pairs that
/// halved A*'s median (29 -> 14 ms) and cut its p95 from 160 to 35 ms; on 16room_000 it
/// cost 27 % more instructions (masking f's low 24 bits instead of rounding to f32 did
/// the same on both).
#[inline]
pub(crate) fn key(f: f64, g: f64) -> u64 {
    ((f as f32).to_bits() as u64) << 32 | (u32::MAX - (g as f32).to_bits()) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every queue gives keys in order; the radix heap raises a key under the last one
    /// taken to it; A*'s keys order by f first and then the larger g.
    #[test]
    fn queues_take_in_key_order() {
        fn drain<Q: MonotoneQueue>(keys: &[Q::Key], late: Q::Key) -> Vec<(Q::Key, u32)> {
            let mut q = Q::default();
            for (c, &k) in keys.iter().enumerate() {
                q.put(k, c as u32);
            }
            let mut out = vec![q.take().unwrap()];
            q.put(late, 9);
            while let Some(e) = q.take() {
                out.push(e);
            }
            out
        }
        let small = [30u32, 20, 25];
        for out in [drain::<Radix>(&small, 10), drain::<Packed>(&small, 22)] {
            assert_eq!(out.len(), 4);
            assert!(out.windows(2).all(|w| w[0].0 <= w[1].0), "{out:?}");
            assert_eq!(out[0], (20, 1));
        }
        // The radix heap raised the late key 10 to 20.
        assert_eq!(drain::<Radix>(&small, 10)[1], (20, 9));
        let wide = [key(3.0, 1.0), key(2.0, 0.5), key(2.0, 1.5)];
        let out = drain::<Binary>(&wide, key(2.5, 2.0));
        let cells: Vec<u32> = out.iter().map(|e| e.1).collect();
        assert_eq!(cells, [2, 1, 9, 0], "equal f: the deeper node first");
        assert!(key(2.0, 5.0) < key(2.5, 0.0));
    }
}
