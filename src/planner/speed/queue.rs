//! The open lists of the grid searches (the distance field, A*): min-queues of (key, cell)
//! whose keys never go below the last one taken, as Dijkstra's and a consistent A*'s do.
//!
//! The distance field's keys are f32 bits: without a heuristic Dial's buckets ([`Dial`],
//! also the second phase of the banded field, which goes by distance); with one, on large
//! grids a radix heap (`radix_heap`), whose
//! buckets by the highest differing key bit make a pop cheaper than a binary heap's sift
//! through 20 levels; on small grids a 4-ary heap (`dary_heap`), since the radix heap's 33
//! buckets cost more than they save there. A*'s keys carry a tie-break too (64 bits): a
//! binary heap.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use radix_heap::RadixHeapMap;

/// Grids from this many cells on search with the radix heap: faster on large grids, slower
/// than a heap on small ones.
pub(crate) const RADIX_FROM_CELLS: usize = 1 << 20;

/// A min-queue of (key, cell) whose keys never go below the last one taken.
pub(crate) trait MonotoneQueue: Default {
    type Key: Copy + Ord;
    /// How far a key taken may exceed a later one, in the keys' own terms: 0 for the
    /// exact queues; under a cell for [`Dial`]'s buckets (see [`MonotoneQueue::for_cell`]).
    const SLACK_CELLS: f32 = 0.0;
    /// The queue for a search whose steps are at least `cell` long.
    fn for_cell(_cell: f32) -> Self {
        Self::default()
    }
    fn put(&mut self, key: Self::Key, cell: u32);
    fn take(&mut self) -> Option<(Self::Key, u32)>;
}

/// Dijkstra's queue over buckets of distance a little under one cell wide (Dial 1969),
/// keyed by the f32 bits of a distance. Every step is at least a cell long, so a cell taken
/// from the lowest bucket can only improve cells in later buckets, and the cells of one
/// bucket are settled in any order, each exact: keys come out in order up to a bucket's
/// width. A step is at most sqrt 2 cells, so three buckets in a ring hold every open cell;
/// push and pop are O(1) against a heap's O(log n) (the distance field was 1.3x a grid A*'s
/// whole search on a 256 x 256 city map). Not for A*: its reduced step costs can be 0.
#[derive(Default)]
pub(crate) struct Dial {
    ring: [Vec<(u32, u32)>; 4],
    /// 1 / bucket width.
    per_width: f64,
    /// The bucket being taken from.
    current: usize,
    len: usize,
}

impl Dial {
    #[inline]
    fn bucket(&self, key: u32) -> usize {
        (f32::from_bits(key) as f64 * self.per_width) as usize
    }
}

impl MonotoneQueue for Dial {
    type Key = u32;
    const SLACK_CELLS: f32 = 1.0;
    fn for_cell(cell: f32) -> Self {
        Dial {
            // Narrower than a cell by more than f32's rounding of the sums (10^-7 of them).
            per_width: 1.0 / (cell as f64 * (1.0 - 1e-4)),
            ..Default::default()
        }
    }
    #[inline]
    fn put(&mut self, key: u32, cell: u32) {
        // Never an earlier bucket than the current one; the same one only by rounding,
        // and then taken in this same pass.
        let b = self.bucket(key).max(self.current);
        debug_assert!(b < self.current + self.ring.len());
        let n = self.ring.len();
        self.ring[b % n].push((key, cell));
        self.len += 1;
    }
    #[inline]
    fn take(&mut self) -> Option<(u32, u32)> {
        if self.len == 0 {
            return None;
        }
        let n = self.ring.len();
        loop {
            if let Some(e) = self.ring[self.current % n].pop() {
                self.len -= 1;
                return Some(e);
            }
            self.current += 1;
        }
    }
}

/// The radix heap over 32-bit keys (the distance field's f32 bits), with the last key
/// taken: a key under it is raised to it (rounding of a heuristic can dip a key a few ulps
/// under). Not for 64-bit keys: there its 65 buckets cost more than a binary heap.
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

/// A 4-ary heap over 32-bit keys, key and cell packed in one word (one comparison per
/// sift step); ties by cell, so the order of the pops is that of any exact min-queue.
/// Fewer instructions than `std`'s binary heap for the field (half the levels to sift
/// through); not for A*'s and Theta*'s wider keys ([`Binary`]).
#[derive(Default)]
pub(crate) struct Packed {
    heap: dary_heap::QuaternaryHeap<Reverse<u64>>,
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
/// Against exact f64 keys (f, then g): rounding f merges the ties that float noise splits,
/// and deeper-first then settles them, much faster on open maps.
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
        // Dial's buckets: in order up to a bucket's width (a cell), whatever the pushes.
        let mut q = Dial::for_cell(1.0);
        for (d, c) in [(2.5f32, 1), (0.5, 2), (1.2, 3), (0.7, 4)] {
            q.put(d.to_bits(), c);
        }
        let mut got = Vec::new();
        while let Some((k, c)) = q.take() {
            got.push((f32::from_bits(k), c));
            if c == 2 {
                q.put(1.9f32.to_bits(), 5);
            }
        }
        assert_eq!(got.len(), 5, "{got:?}");
        assert!(got.windows(2).all(|w| w[1].0 > w[0].0 - 1.0), "{got:?}");
        assert_eq!(got.last().unwrap().1, 1, "{got:?}");
    }
}
