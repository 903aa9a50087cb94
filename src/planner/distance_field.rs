//! Shortest grid distance from every free cell to the goal (8-connected, no corner cutting).
//!
//! It answers three questions: is there a path at all (so "no path" is reported at once,
//! never after a fruitless colony search), how far is the goal (the all8 ants' heuristic η,
//! and the bound on a walk's length), and it is the grid's own optimum to compare with.
//! Written over flat arrays rather than with `pathfinding::dijkstra_all`, whose hash map
//! would cost more than the search on large grids.

use crate::grid::{CellId, Grid};
use crate::planner::moves::DIRS8;
use crate::planner::speed::queue::{self, MonotoneQueue};
use crate::planner::speed::scratch::{self, Touched};

/// Shortest 8-connected grid distance from each cell to the goal, world units; infinite where
/// the goal cannot be reached or the cell was not settled.
#[derive(Debug, Clone)]
pub struct DistanceField {
    /// Per cell, the bits of its distance XOR those of infinity, so that a zero word (a
    /// zero page never written: the search reaches a small part of a large grid) is
    /// "unknown". A settled cell's distance is stored negated (see `search_with`).
    dist: Vec<u32>,
    /// The cells the search wrote, so that a dropped field's array is cleared where it
    /// was written and kept for the next field of the same size (`speed::scratch::field_array`).
    touched: Touched,
}

impl Drop for DistanceField {
    /// Clear what the search wrote and keep the array as the spare.
    fn drop(&mut self) {
        if self.dist.is_empty() {
            return;
        }
        scratch::keep_field_array(&mut self.dist, &self.touched);
    }
}

/// `f32::INFINITY.to_bits()`.
const INF_BITS: u32 = 0x7f80_0000;

/// How far beyond the shortest start-goal route [`DistanceField::toward`] settles cells:
/// every cell x with d(start, x) + d(x, goal) up to (1 + this) times the optimum, plus
/// [`FIELD_MARGIN_CELLS`] cells. 0: a wider band cost plan time for no shorter paths.
pub(crate) const FIELD_SLACK: f32 = 0.0;
/// See [`FIELD_SLACK`]. 8 cells: a wider band settled many times the cells a grid A* does,
/// for no shorter paths; none at all lost length.
pub(crate) const FIELD_MARGIN_CELLS: f32 = 8.0;

/// Whether [`DistanceField::toward`] searches by A* towards `start` (`Some(start)`) or by
/// Dijkstra's search with the same bound and band (`None`). Where the ellipse of the routes
/// within the bound (foci start and goal, major axis the shortest route plus the margin)
/// covers more than half the grid, the plain search's buckets settle the band faster than
/// the A*'s heap. The shortest route is not known before the search; its lower bound here is
/// the octile distance (the A*'s own first key), not the straight line, which chose the
/// slower A* on winding routes. With the slack at 0 the
/// ellipse is thin, so the A* is the small grids' and near pairs' case.
fn astar_toward(grid: &Grid, goal: CellId, start: Option<CellId>) -> Option<CellId> {
    let (n, cols) = (grid.len(), grid.cols);
    start.filter(|&s| {
        let dx = (s % cols).abs_diff(goal % cols) as f64;
        let dy = (s / cols).abs_diff(goal / cols) as f64;
        let c = dx.hypot(dy);
        let route = crate::planner::moves::octile(dx, dy);
        let a = ((1.0 + FIELD_SLACK as f64) * route + FIELD_MARGIN_CELLS as f64) / 2.0;
        let b = (a * a - c * c / 4.0).max(0.0).sqrt();
        std::f64::consts::PI * a * b < 0.5 * n as f64
    })
}

/// The octile distance from cell (i, j) to `to`, world units, rounded down a little: never
/// above the true distance, so a consistent A* heuristic. In f32, as the field's keys are
/// (not [`crate::planner::moves::octile`], whose f64 would round the keys otherwise).
#[inline]
fn octile(grid: &Grid, (ti, tj): (usize, usize), i: usize, j: usize) -> f32 {
    let dx = i.abs_diff(ti) as f32;
    let dy = j.abs_diff(tj) as f32;
    (dx.max(dy) + (std::f32::consts::SQRT_2 - 1.0) * dx.min(dy)) * grid.cell as f32 * (1.0 - 1e-6)
}

impl DistanceField {
    /// The field over every cell that can reach the goal.
    pub fn compute(grid: &Grid, goal: CellId) -> DistanceField {
        Self::search(grid, goal, None)
    }

    /// The field where a route from `start` can use it: a backward A* from the goal towards
    /// `start` (octile heuristic, consistent), continued after it settles `start` until every
    /// cell on a route at most `FIELD_MARGIN_CELLS` (8) cells longer than the shortest is
    /// settled (see `FIELD_SLACK`). Those distances are exact; cells beyond are infinite,
    /// as if unreachable: a walk through one is far off every short route. On a 2000 x 2000
    /// map a short pair settles a small fraction of the cells the full field does. When
    /// `start` cannot reach the goal, the search has settled the goal's whole component,
    /// so an infinite start is still a proof.
    pub fn toward(grid: &Grid, goal: CellId, start: CellId) -> DistanceField {
        Self::search(grid, goal, Some(start))
    }

    fn search(grid: &Grid, goal: CellId, start: Option<CellId>) -> DistanceField {
        match astar_toward(grid, goal, start) {
            None => {
                // Without a heuristic: Dijkstra's search over buckets, and the A*'s band.
                let (mut field, settled) =
                    Self::search_recording::<queue::Dial>(grid, goal, start, None, start.is_some());
                if let Some(s) = start {
                    field.keep_band(grid, s, &settled);
                }
                field
            }
            Some(s) if grid.len() >= queue::RADIX_FROM_CELLS => {
                Self::search_banded::<queue::Radix>(grid, goal, s)
            }
            Some(s) => Self::search_banded::<queue::Packed>(grid, goal, s),
        }
    }

    /// The field over the band round the shortest routes from `start` ([`FIELD_MARGIN_CELLS`]),
    /// in two phases.
    ///
    /// First an A* from the goal towards `start`, until it settles `start`: its distance
    /// sets the bound. Its keys are f (the distance plus the octile distance to `start`,
    /// the latter in f64) rounded to f32, so that the cells of the octile-shortest routes
    /// tie exactly, and on large grids the radix heap takes the last pushed of equal keys
    /// first: the A* goes straight through the ties, as the grid A* does by its
    /// deeper-first rule. (The field's own heuristic, a little under the octile distance,
    /// made the shallower of two tied cells first: the whole band by heap. On grids under
    /// [`queue::RADIX_FROM_CELLS`] the 4-ary heap breaks ties by cell; their bands are
    /// small.)
    ///
    /// Then Dijkstra's search by distance over buckets a little narrower than a cell
    /// ([`queue::Dial`]'s reasoning: a cell taken from the lowest bucket can only improve
    /// cells in later ones), from the cells the A* left open, each cell pushed only where
    /// its distance plus the octile distance to `start` is within the bound. Every cell
    /// on a shortest route to a cell of the band is in the band (the octile heuristic is
    /// consistent), so the pruning cuts no route a band cell needs: the same cells and
    /// distances as the A* continued to the bound, but for f32 rounding and the cells on
    /// the bound's edge.
    ///
    /// Why: on an open map the band is the whole parallelogram of octile-shortest routes, every
    /// cell of it a tie, and the A* took all of it through the radix heap; a bucket costs a push
    /// and a pop. On a winding route the A* settles most of the band before it reaches `start`,
    /// and the second phase has little left.
    fn search_banded<Q: MonotoneQueue<Key = u32>>(
        grid: &Grid,
        goal: CellId,
        start: CellId,
    ) -> DistanceField {
        let n = grid.len();
        let cell = grid.cell as f32;
        let mut field = DistanceField {
            dist: scratch::field_array(n),
            touched: Touched::default(),
        };
        if !grid.is_free(goal) {
            return field;
        }
        let target = grid.coords(start);
        let h = |(i, j): (usize, usize)| octile(grid, target, i, j);
        let h64 = |(i, j): (usize, usize)| {
            let (dx, dy) = (i.abs_diff(target.0) as f64, j.abs_diff(target.1) as f64);
            crate::planner::moves::octile(dx, dy) * cell as f64
        };
        let key = |d: f32, ij| ((d as f64 + h64(ij)) as f32).to_bits();
        field.dist[goal] = (0.0f32).to_bits() ^ INF_BITS;
        field.touched.note(goal, n);
        // Phase 1.
        let mut heap = Q::default();
        heap.put(key(0.0, grid.coords(goal)), goal as u32);
        let mut bound = None;
        while let Some((_, id)) = heap.take() {
            let id = id as usize;
            let Some(d) = field.close(id) else { continue };
            field.relax(grid, id, d, |nb, nd, ij| heap.put(key(nd, ij), nb as u32));
            if id == start {
                bound = Some(d * (1.0 + FIELD_SLACK) + FIELD_MARGIN_CELLS * cell);
                break;
            }
        }
        // The goal's whole component settled without reaching `start`: the proof that it
        // cannot be reached.
        let Some(bound) = bound else { return field };
        // Phase 2: what the A* left open within the bound, by distance.
        let mut open: Vec<(u32, u32)> = Vec::new();
        while let Some((_, id)) = heap.take() {
            let d = field.read(id as usize);
            if !d.is_sign_negative() && d + h(grid.coords(id as usize)) <= bound {
                open.push((d.to_bits(), id));
            }
        }
        open.sort_unstable();
        let per_width = 1.0 / (cell as f64 * (1.0 - 1e-4));
        let bucket = |d: u32| (f32::from_bits(d) as f64 * per_width) as usize;
        // A step is at most sqrt 2 cells: four buckets in a ring hold every pushed cell.
        let mut ring: [Vec<u32>; 4] = Default::default();
        let (mut pending, mut next) = (0usize, 0usize);
        let mut current = open.first().map_or(0, |&(d, _)| bucket(d));
        loop {
            while next < open.len() && bucket(open[next].0) <= current {
                ring[current % 4].push(open[next].1);
                pending += 1;
                next += 1;
            }
            let Some(id) = ring[current % 4].pop() else {
                if pending > 0 {
                    current += 1;
                } else if next < open.len() {
                    current = bucket(open[next].0);
                } else {
                    break;
                }
                continue;
            };
            pending -= 1;
            let id = id as usize;
            let Some(d) = field.close(id) else { continue };
            field.relax(grid, id, d, |nb, nd, ij| {
                if nd + h(ij) <= bound {
                    ring[bucket(nd.to_bits()).max(current) % 4].push(nb as u32);
                    pending += 1;
                }
            });
        }
        field
    }

    /// The distance of a cell as stored: settled ones negated, unknown ones infinite.
    #[inline]
    fn read(&self, id: CellId) -> f32 {
        f32::from_bits(self.dist[id] ^ INF_BITS)
    }

    /// Settle `id` at its distance, unless it is settled already (its distance with the
    /// sign bit set, as in `search_recording`).
    #[inline]
    fn close(&mut self, id: CellId) -> Option<f32> {
        let d = self.read(id);
        if d.is_sign_negative() {
            return None;
        }
        self.dist[id] = (-d).to_bits() ^ INF_BITS;
        Some(d)
    }

    /// Every allowed step from the settled `id` (at `d`) that shortens its neighbour's
    /// distance: written, and handed to `push` with the neighbour's column and row.
    #[inline]
    fn relax(
        &mut self,
        grid: &Grid,
        id: CellId,
        d: f32,
        mut push: impl FnMut(CellId, f32, (usize, usize)),
    ) {
        let (cols, n) = (grid.cols, grid.len());
        let (i, j) = (id % cols, id / cols);
        let diag = grid.cell as f32 * std::f32::consts::SQRT_2;
        let mut mask = grid.step_mask(id);
        while mask != 0 {
            let dir = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let (di, dj) = DIRS8[dir];
            let (ni, nj) = (
                (i as isize + di as isize) as usize,
                (j as isize + dj as isize) as usize,
            );
            let nb = nj * cols + ni;
            let nd = d + if dir % 2 == 1 { diag } else { grid.cell as f32 };
            if nd < self.read(nb) {
                if self.dist[nb] == 0 {
                    self.touched.note(nb, n);
                }
                self.dist[nb] = nd.to_bits() ^ INF_BITS;
                push(nb, nd, (ni, nj));
            }
        }
    }

    /// The search from `goal`, bounded once it settles `start` (see
    /// [`DistanceField::toward`]): an A* towards `toward` if given (its octile heuristic),
    /// else Dijkstra's. The single A* continued to the bound is the tests' reference for
    /// [`DistanceField::search_banded`].
    #[cfg(test)]
    fn search_with<Q: MonotoneQueue<Key = u32>>(
        grid: &Grid,
        goal: CellId,
        start: Option<CellId>,
        toward: Option<CellId>,
    ) -> DistanceField {
        Self::search_recording::<Q>(grid, goal, start, toward, false).0
    }

    /// Its loop is not written with [`DistanceField::relax`] and `close`, nor the banded
    /// field's second phase with [`queue::Dial`] (which would need seeds beyond its ring):
    /// both were tried, same results, and cost the field more instructions.
    ///
    /// [`DistanceField::search_with`], and the cells it settled in order where `record`
    /// (for [`DistanceField::keep_band`]: a scan of every cell of a large grid costs a good
    /// part of a plan).
    fn search_recording<Q: MonotoneQueue<Key = u32>>(
        grid: &Grid,
        goal: CellId,
        start: Option<CellId>,
        toward: Option<CellId>,
        record: bool,
    ) -> (DistanceField, Vec<u32>) {
        let mut settled = Vec::new();
        let n = grid.len();
        let cols = grid.cols;
        // A closed cell keeps its distance with the sign bit set (-0.0 for the goal), so one
        // array answers both "closed?" and "shorter?": no positive distance is below it.
        let mut dist = scratch::field_array(n);
        let mut touched = Touched::default();
        let read = |w: u32| f32::from_bits(w ^ INF_BITS);
        let write = |d: f32| d.to_bits() ^ INF_BITS;
        // Keys are f32 bits (non-negative floats order like their bit patterns); the queue
        // keeps them from going below the last one taken (rounding of the heuristic could
        // dip a key a few ulps under it).
        let mut heap = Q::for_cell(grid.cell as f32);
        let cell = grid.cell as f32;
        // The target's column and row once, not a division per key.
        let target = toward.map(|s| grid.coords(s));
        let h = |i: usize, j: usize| -> f32 { target.map_or(0.0, |t| octile(grid, t, i, j)) };
        if grid.is_free(goal) {
            dist[goal] = write(0.0);
            touched.note(goal, n);
            heap.put(h(goal % cols, goal / cols).to_bits(), goal as u32);
        }
        let diag = cell * std::f32::consts::SQRT_2;
        let offset: [isize; 8] =
            std::array::from_fn(|k| DIRS8[k].0 as isize + DIRS8[k].1 as isize * cols as isize);
        let mut bound = f32::INFINITY;
        while let Some((key, id)) = heap.take() {
            let id = id as usize;
            let d = read(dist[id]);
            if d.is_sign_negative() {
                continue;
            }
            // Beyond the bound: skipped, and once past it by more than the queue's slack,
            // nothing later can be within it.
            if f32::from_bits(key) > bound {
                if f32::from_bits(key) > bound + Q::SLACK_CELLS * cell {
                    break;
                }
                continue;
            }
            // An entry pushed before a shorter way to the cell was found has a larger key
            // than the newer one, so the cell is closed by then: `d` is its distance.
            dist[id] = write(-d);
            if record {
                settled.push(id as u32);
            }
            if Some(id) == start {
                bound = d * (1.0 + FIELD_SLACK) + FIELD_MARGIN_CELLS * cell;
            }
            let (i, j) = (id % cols, id / cols);
            // Steps are symmetric, so stepping from `id` equals stepping into it.
            let mut mask = grid.step_mask(id);
            while mask != 0 {
                let dir = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let nb = (id as isize + offset[dir]) as usize;
                let nd = d + if dir % 2 == 1 { diag } else { cell };
                if nd < read(dist[nb]) {
                    if dist[nb] == 0 {
                        touched.note(nb, n);
                    }
                    dist[nb] = write(nd);
                    let k = if toward.is_some() {
                        let (di, dj) = DIRS8[dir];
                        let (ni, nj) = (
                            (i as i64 + di as i64) as usize,
                            (j as i64 + dj as i64) as usize,
                        );
                        // Under `key` by rounding only: popped next either way.
                        (nd + h(ni, nj)).to_bits().max(key)
                    } else {
                        nd.to_bits()
                    };
                    heap.put(k, nb as u32);
                }
            }
        }
        (DistanceField { dist, touched }, settled)
    }

    /// Forget the distances of the cells off every route from `start` within the bound:
    /// d(cell) + octile(cell, start) over it. Dijkstra's search settles every cell within the
    /// bound of the goal, behind the goal too; the colony is to see the band an A* would give
    /// (see [`DistanceField::toward`]): the wider one made the colony's walks cost more.
    /// Nothing is forgotten where `start` was not reached:
    /// the search settled the goal's whole component, the proof that it cannot be reached.
    /// `settled` lists every settled cell.
    fn keep_band(&mut self, grid: &Grid, start: CellId, settled: &[u32]) {
        let d = self.get32(start);
        if !d.is_finite() {
            return;
        }
        let bound = d * (1.0 + FIELD_SLACK) + FIELD_MARGIN_CELLS * grid.cell as f32;
        let cols = grid.cols;
        let target = grid.coords(start);
        for &id in settled {
            let id = id as usize;
            let g = self.get32(id);
            if g + octile(grid, target, id % cols, id / cols) > bound {
                self.dist[id] = 0;
            }
        }
    }

    /// Grid distance to the goal; infinite when the goal cannot be reached.
    #[inline]
    pub fn get(&self, id: CellId) -> f64 {
        self.get32(id) as f64
    }

    /// [`DistanceField::get`] as stored, in f32 (the field's own arithmetic).
    #[inline]
    fn get32(&self, id: CellId) -> f32 {
        // Closed cells: their distance. Others are upper bounds at best: unknown.
        let d = self.read(id);
        if d.is_sign_negative() {
            -d
        } else {
            f32::INFINITY
        }
    }

    /// Whether the cell has a finite distance: it reaches the goal (within the settled part,
    /// for [`DistanceField::toward`]).
    pub fn reachable(&self, id: CellId) -> bool {
        self.get(id).is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octile_distances_around_a_wall() {
        // 5 x 3, a wall at column 2 in rows 0 and 1: the way round goes over the top row.
        let mut b = vec![false; 15];
        b[2] = true;
        b[5 + 2] = true;
        let g = Grid::from_blocked(5, 3, 1.0, b);
        let f = DistanceField::compute(&g, g.id(4, 0));
        assert_eq!(f.get(g.id(3, 0)), 1.0);
        assert!(!f.get(g.id(2, 0)).is_finite());
        // Up to (1,2) for 1 + sqrt2, along the top row past the wall for 2, down to the goal
        // for 1 + sqrt2: no diagonal may cut the wall's corner at (2,1).
        let d = f.get(g.id(0, 0));
        let expect = 4.0 + 2.0 * std::f64::consts::SQRT_2;
        assert!((d - expect).abs() < 1e-4, "{d}");
        assert!(f.reachable(g.id(0, 0)));
    }

    /// Where the plain search is chosen (a winding route), its field keeps the A*'s band: the
    /// same cells settled, the same distances, so the colony sees one field whichever search
    /// made it; cells of the band Dijkstra's search settles beyond it are forgotten.
    #[test]
    fn the_plain_search_keeps_the_astars_band() {
        // A serpentine: walls across a 61 x 41 grid, open at alternate ends, start and goal
        // at the two ends; the route is several times the straight line.
        let (w, h) = (61, 41);
        let mut b = vec![false; w * h];
        for (k, x) in (6..w - 3).step_by(6).enumerate() {
            for y in 0..h {
                let gap = if k % 2 == 0 { y >= h - 3 } else { y < 3 };
                b[y * w + x] = !gap;
            }
        }
        let g = Grid::from_blocked(w, h, 1.0, b);
        let (goal, start) = (g.id(1, 20), g.id(w - 2, 20));
        assert!(
            astar_toward(&g, goal, Some(start)).is_none(),
            "the route winds"
        );
        let plain = DistanceField::toward(&g, goal, start);
        let astar = DistanceField::search_with::<queue::Packed>(&g, goal, Some(start), Some(start));
        let unbanded = DistanceField::search_with::<queue::Dial>(&g, goal, Some(start), None);
        let bound = astar.get(start) + FIELD_MARGIN_CELLS as f64;
        let (mut same, mut forgotten) = (0, 0);
        let target = g.coords(start);
        for c in 0..g.len() {
            let (p, a) = (plain.get(c), astar.get(c));
            let u = unbanded.get(c);
            if u.is_finite() && (u + (octile(&g, target, c % w, c / w) as f64) - bound).abs() < 1e-3
            {
                continue; // On the band's edge, where rounding decides.
            }
            assert_eq!(p.is_finite(), a.is_finite(), "cell {c}: {p} vs {a}");
            if a.is_finite() {
                assert!((p - a).abs() <= 1e-4 * a.max(1.0), "cell {c}: {p} vs {a}");
                same += 1;
            } else if u.is_finite() {
                forgotten += 1;
            }
        }
        assert!(plain.reachable(start) && same > 100, "{same}");
        assert!(
            forgotten > 0,
            "the plain search settled nothing beyond the band"
        );
    }

    #[test]
    fn both_queues_give_the_same_field() {
        // Scattered walls on 60 x 40; full and bounded fields through either queue.
        let (w, h) = (60, 40);
        let b: Vec<bool> = (0..w * h).map(|k| (k * 7919) % 11 == 0).collect();
        let g = Grid::from_blocked(w, h, 0.5, b);
        let (goal, start) = (g.id(1, 1), g.id(55, 37));
        assert!(g.is_free(goal) && g.is_free(start));
        for toward in [None, Some(start)] {
            let radix = DistanceField::search_with::<queue::Radix>(
                &g,
                goal,
                toward,
                astar_toward(&g, goal, toward),
            );
            let binary = DistanceField::search_with::<queue::Packed>(
                &g,
                goal,
                toward,
                astar_toward(&g, goal, toward),
            );
            assert!(radix.reachable(start));
            for c in 0..g.len() {
                assert_eq!(radix.get(c), binary.get(c), "cell {c}");
            }
        }
    }

    /// Dial's buckets settle the same cells as the heap's Dijkstra, with the same distances
    /// to f64 rounding, on scattered walls at cells of 1, 0.5 and 0.05, over the whole
    /// component and within a start's bound.
    #[test]
    fn buckets_give_the_heaps_field() {
        for (w, h, cell, stride) in [(60, 40, 1.0, 11), (90, 70, 0.5, 7), (300, 200, 0.05, 5)] {
            let b: Vec<bool> = (0..w * h).map(|k| (k * 7919) % stride == 0).collect();
            let g = Grid::from_blocked(w, h, cell, b);
            let goal = (0..g.len()).find(|&c| g.is_free(c)).unwrap();
            let heap = DistanceField::search_with::<queue::Packed>(&g, goal, None, None);
            // A start far off in the goal's component.
            let far = (0..g.len())
                .filter(|&c| heap.reachable(c))
                .max_by(|&a, &b| heap.get(a).total_cmp(&heap.get(b)))
                .unwrap();
            assert!(heap.get(far) > 40.0 * cell, "{}", heap.get(far));
            // A start halfway out, so that the bound leaves cells beyond it.
            let half = heap.get(far) / 2.0;
            let mid = (0..g.len())
                .filter(|&c| heap.reachable(c))
                .min_by(|&a, &b| {
                    (heap.get(a) - half)
                        .abs()
                        .total_cmp(&(heap.get(b) - half).abs())
                })
                .unwrap();
            for start in [None, Some(mid)] {
                let mut bounded = DistanceField::search_with::<queue::Dial>(&g, goal, start, None);
                let full = DistanceField::search_with::<queue::Dial>(&g, goal, None, None);
                let mut settled = 0;
                for c in 0..g.len() {
                    let (a, f) = (heap.get(c), full.get(c));
                    assert_eq!(a.is_finite(), f.is_finite(), "cell {c}");
                    if a.is_finite() {
                        assert!((a - f).abs() <= 1e-5 * a.max(cell), "cell {c}: {a} vs {f}");
                    }
                    let d = bounded.get(c);
                    if d.is_finite() {
                        assert!((d - a).abs() <= 1e-5 * a.max(cell), "cell {c}: {d} vs {a}");
                        settled += 1;
                    }
                }
                if let Some(s) = start {
                    // Within the bound: every cell no farther than the start plus the margin.
                    let bound = heap.get(s) + FIELD_MARGIN_CELLS as f64 * cell;
                    for c in 0..g.len() {
                        let a = heap.get(c);
                        if a.is_finite() && (a - bound).abs() > 1e-3 * cell {
                            assert_eq!(bounded.get(c).is_finite(), a < bound, "cell {c}");
                        }
                    }
                    let reachable = (0..g.len()).filter(|&c| heap.reachable(c)).count();
                    assert!(settled < reachable, "{settled} of {reachable}");
                } else {
                    bounded = full;
                    assert!(bounded.reachable(far));
                }
            }
        }
    }

    /// The two phases settle the cells the single A* continued to the bound settles, with
    /// the same distances to f64 rounding (cells on the bound's edge aside), through either
    /// queue: on open grids (the band a parallelogram of ties), scattered walls and dense
    /// ones, at cells of 1 and 0.05, over random pairs; and where the start cannot be
    /// reached, the goal's whole component, as the full field has it. A second phase that
    /// did not start from the cells the A* left open, or pruned by less than the bound,
    /// would miss cells or get distances wrong.
    #[test]
    fn the_two_phases_give_the_single_astars_band() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(17);
        let (mut compared, mut ties, mut unreached) = (0usize, 0usize, 0usize);
        for (w, h, cell, density) in [
            (80, 60, 1.0, 0.01),
            (80, 60, 1.0, 0.2),
            (120, 90, 0.05, 0.05),
            (70, 70, 0.5, 0.35),
        ] {
            let blocked: Vec<bool> = (0..w * h).map(|_| rng.random_bool(density)).collect();
            let g = Grid::from_blocked(w, h, cell, blocked);
            let free: Vec<CellId> = (0..g.len()).filter(|&c| g.is_free(c)).collect();
            for _ in 0..12 {
                let goal = free[rng.random_range(0..free.len())];
                let start = free[rng.random_range(0..free.len())];
                let single =
                    DistanceField::search_with::<queue::Packed>(&g, goal, Some(start), Some(start));
                let packed = DistanceField::search_banded::<queue::Packed>(&g, goal, start);
                let radix = DistanceField::search_banded::<queue::Radix>(&g, goal, start);
                let whole = DistanceField::compute(&g, goal);
                let target = g.coords(start);
                let reached = single.reachable(start);
                assert_eq!(packed.reachable(start), reached);
                unreached += !reached as usize;
                let bound = single.get(start) + FIELD_MARGIN_CELLS as f64 * cell;
                for c in 0..g.len() {
                    let a = single.get(c);
                    let u = whole.get(c);
                    let edge = u.is_finite()
                        && (u + (octile(&g, target, c % w, c / w) as f64) - bound).abs()
                            < 1e-3 * cell;
                    for f in [&packed, &radix] {
                        let b = f.get(c);
                        if !reached {
                            // The goal's whole component, exact.
                            assert_eq!(b.is_finite(), u.is_finite(), "cell {c}");
                        } else if !edge {
                            assert_eq!(b.is_finite(), a.is_finite(), "cell {c}: {b} vs {a}");
                        }
                        if b.is_finite() {
                            assert!((b - u).abs() <= 1e-5 * u.max(cell), "cell {c}: {b} vs {u}");
                            compared += 1;
                        }
                    }
                }
                // An open grid's band: more than the cells on one shortest route.
                if reached && density < 0.02 {
                    let settled = (0..g.len()).filter(|&c| packed.reachable(c)).count();
                    let route = (single.get(start) / cell) as usize;
                    ties += (settled > 3 * route) as usize;
                }
            }
        }
        // A wall across the grid: the start beyond it.
        let (w, h) = (40, 30);
        let g = Grid::from_blocked(w, h, 1.0, (0..w * h).map(|k| k % w == 25).collect());
        let (goal, start) = (g.id(3, 4), g.id(35, 20));
        let whole = DistanceField::compute(&g, goal);
        for f in [
            DistanceField::search_banded::<queue::Packed>(&g, goal, start),
            DistanceField::search_banded::<queue::Radix>(&g, goal, start),
        ] {
            unreached += !f.reachable(start) as usize;
            for c in 0..g.len() {
                let (a, b) = (f.get(c), whole.get(c));
                assert_eq!(a.is_finite(), b.is_finite(), "cell {c}");
                if b.is_finite() {
                    assert!((a - b).abs() <= 1e-5 * b.max(1.0), "cell {c}: {a} vs {b}");
                }
            }
        }
        assert!(compared > 10_000, "{compared}");
        assert!(ties > 0, "no open pair had a band of ties");
        assert!(unreached > 0, "every start was reached");
    }

    #[test]
    fn sealed_goal_is_unreachable() {
        let mut b = vec![false; 25];
        for (i, j) in [
            (1, 1),
            (2, 1),
            (3, 1),
            (1, 2),
            (3, 2),
            (1, 3),
            (2, 3),
            (3, 3),
        ] {
            b[j * 5 + i] = true;
        }
        let g = Grid::from_blocked(5, 5, 1.0, b);
        let f = DistanceField::compute(&g, g.id(2, 2));
        assert!(!f.reachable(g.id(0, 0)));
        assert!(f.reachable(g.id(2, 2)));
    }

    /// A field computed on the kept array of a dropped one has the values of one computed
    /// on a fresh array, whether the dropped field noted its cells (a bounded search) or
    /// wrote more than an eighth of the grid (the full field, cleared whole); and what is
    /// kept is all zero. A search that wrote a cell without noting it would leave a value
    /// behind for the next field and fail.
    #[test]
    fn kept_field_arrays_are_cleared_and_change_no_value() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(8);
        let (w, h) = (90, 70);
        let blocked: Vec<bool> = (0..w * h).map(|_| rng.random_bool(0.25)).collect();
        let g = Grid::from_blocked(w, h, 1.0, blocked);
        let free: Vec<CellId> = (0..g.len()).filter(|&c| g.is_free(c)).collect();
        let pick = |rng: &mut rand::rngs::ChaCha8Rng| free[rng.random_range(0..free.len())];
        for round in 0..12 {
            // The one before: bounded (a near pair) or the whole field.
            let before = if round % 2 == 0 {
                DistanceField::toward(&g, pick(&mut rng), pick(&mut rng))
            } else {
                DistanceField::compute(&g, pick(&mut rng))
            };
            drop(before);
            let (goal, start) = (pick(&mut rng), pick(&mut rng));
            let kept = DistanceField::toward(&g, goal, start);
            // A fresh array: the spare taken away first.
            drop(scratch::field_array(0));
            let fresh = DistanceField::toward(&g, goal, start);
            for c in 0..g.len() {
                assert_eq!(
                    kept.get(c).to_bits(),
                    fresh.get(c).to_bits(),
                    "round {round} cell {c}"
                );
            }
        }
        let spare = scratch::field_array(g.len());
        assert!(spare.iter().all(|&w| w == 0));
    }
}
