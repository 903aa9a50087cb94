//! Exact line of sight for a disc robot, sped up by a certificate from the grid.
//!
//! A segment is clear when the robot disc grown by `safety` (radius = the grid's inflation),
//! swept along it, touches no collider. The authority is a parry shape cast against the
//! world. Most segments in open space are proven clear without one: the clearance `c` of a
//! cell centre is exact, the distance to obstacles is 1-Lipschitz, so every point within
//! `c - |p - centre| - inflation` of a point `p` is clear too. Walking the segment in such
//! steps ("sphere tracing") proves it clear where it runs through open space; the pieces
//! where it gets stuck, next to an obstacle, go to parry's exact test. The answer is always
//! the exact one.

use std::sync::atomic::{AtomicU64, Ordering};

use crossbeam_utils::CachePadded;

use crate::grid::Grid;
use crate::math::Vec2;
use crate::world::World;
use crate::world::blocks::ColliderBlocks;

/// Exact line of sight for the disc of radius + safety in one world, sped up by the grid's
/// clearances (see the module doc), counting the tests it answers.
pub struct LineOfSight<'a> {
    /// The world whose colliders decide every test.
    pub world: &'a World,
    /// The grid whose clearances certify segments clear; its inflation is the disc's radius.
    pub grid: &'a Grid,
    radius: f64,
    /// Queries answered, and how many needed a parry query: one pair of counters per
    /// thread, each on its own cache line. Shared counters cost a cache-line transfer
    /// between cores on every query and slowed the colony's parallel ants.
    counters: Vec<CachePadded<Counters>>,
}

#[derive(Default)]
struct Counters {
    queries: AtomicU64,
    casts: AtomicU64,
}

impl<'a> LineOfSight<'a> {
    /// Line of sight in `world` for `grid`'s disc (radius = its inflation), counters at zero.
    pub fn new(world: &'a World, grid: &'a Grid) -> Self {
        LineOfSight {
            world,
            grid,
            radius: grid.inflation,
            counters: (0..rayon::current_num_threads() + 1)
                .map(|_| CachePadded::new(Counters::default()))
                .collect(),
        }
    }

    /// This thread's counters (threads outside rayon's pool share slot 0).
    #[inline]
    fn counters(&self) -> &Counters {
        let slot = rayon::current_thread_index().map_or(0, |i| i + 1);
        &self.counters[slot % self.counters.len()]
    }

    /// The grid's collider blocks, when they were built for this disc.
    #[inline]
    fn blocks(&self) -> Option<&ColliderBlocks> {
        self.grid
            .collider_blocks(self.world)
            .filter(|b| b.radius() == self.radius.max(1e-4))
    }

    /// The disc radius tested: robot radius + safety.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Count a test answered by the caller from the grid alone (Theta*'s sight checks
    /// between cell centres), so that [`LineOfSight::queries`] counts every test.
    #[inline]
    pub(crate) fn count_query(&self) {
        self.counters().queries.fetch_add(1, Ordering::Relaxed);
    }

    /// Line-of-sight tests answered so far.
    pub fn queries(&self) -> u64 {
        self.counters
            .iter()
            .map(|c| c.queries.load(Ordering::Relaxed))
            .sum()
    }

    /// How many of them needed a parry query (the certificate could not decide).
    pub fn casts(&self) -> u64 {
        self.counters
            .iter()
            .map(|c| c.casts.load(Ordering::Relaxed))
            .sum()
    }

    /// Whether every segment from `s` to a point of segment `ab` is clear, given that `s`
    /// sees `a` (and, with `ab_known_clear`, that `ab` itself is clear). Exact: those
    /// segments fill the triangle s-a-b; their swept discs lie in the filled triangle plus
    /// the discs swept along its three sides. So the fan is clear when s-b and a-b are
    /// clear and no collider meets the filled triangle.
    pub fn fan_clear(&self, s: Vec2, a: Vec2, b: Vec2, ab_known_clear: bool) -> bool {
        if !self.clear(s, b) || !(ab_known_clear || self.clear(a, b)) {
            return false;
        }
        self.fan_inside_clear(s, a, b)
    }

    /// [`LineOfSight::fan_clear`] for a caller that knows all three sides clear already:
    /// whether the filled triangle s-a-b meets no collider.
    pub fn fan_inside_clear(&self, s: Vec2, a: Vec2, b: Vec2) -> bool {
        let area2 = (a - s).perp_dot(b - s).abs();
        if area2 <= 1e-6 * (a - s).length_squared().max((b - s).length_squared()) {
            // Degenerate: every segment is part of s-a or s-b, both clear.
            return true;
        }
        if let Some(clear) = self.grid.exact_triangle_clear(s, a, b) {
            return clear;
        }
        self.counters().casts.fetch_add(1, Ordering::Relaxed);
        self.world.triangle_clear(s, a, b)
    }

    /// Whether the segment is clear for a disc a little wider than [`LineOfSight::radius`]
    /// (radius at least 1e-4, as parry's tests take it, plus `extra` up to the collider
    /// blocks' spare, a thousandth of a cell or so): a margin against rounding for paths
    /// pulled right onto a corner. One capsule test through the collider blocks.
    pub fn clear_wider(&self, a: Vec2, b: Vec2, extra: f64) -> bool {
        if let Some(clear) = self
            .grid
            .exact_segment_clear(a, b, self.radius.max(1e-4) + extra)
        {
            return clear;
        }
        match self.blocks() {
            Some(blocks) => blocks.segment_clear_wider(self.world, a, b, extra),
            None => self
                .world
                .segment_clear(a, b, self.radius.max(1e-4) + extra),
        }
    }

    /// The extra width [`LineOfSight::clear_wider`] can test exactly.
    pub fn spare(&self) -> f64 {
        // The same figure on a cell-exact grid, which tests any width itself: the blocks
        // are not built for it (costly on a large map).
        if self.grid.is_cell_exact()
            && self.radius.max(1e-4) == 1e-4
            && let Some(spare) = self.grid.collider_blocks_spare(self.world)
        {
            return spare;
        }
        self.blocks().map_or(1e-3 * self.grid.cell, |b| b.spare())
    }

    /// Is the segment clear? Exact.
    pub fn clear(&self, a: Vec2, b: Vec2) -> bool {
        self.counters().queries.fetch_add(1, Ordering::Relaxed);
        if let Some(clear) = self.exact_from_grid(a, b) {
            return clear;
        }
        self.trace(a, b, false).is_none()
    }

    /// [`LineOfSight::clear`], refusing early where a piece next to an obstacle crosses a
    /// blocked grid cell ([`Grid::line_free`] between the cells of its ends, a walk of
    /// bytes), and first where the grid's cells within 16 of either end are not all free:
    /// Theta*'s sight, which keeps to the grid's free cells. In a maze most sight checks
    /// fail, and the walks refuse them before any exact test or lookup of the field; in
    /// open space they cost little against a walk of every cell.
    pub fn clear_in_free_cells(&self, a: Vec2, b: Vec2) -> bool {
        self.counters().queries.fetch_add(1, Ordering::Relaxed);
        // Clear on a cell-exact grid is at 1e-4 from every blocked square: in free cells.
        if let Some(clear) = self.exact_from_grid(a, b) {
            return clear;
        }
        let g = self.grid;
        let (Some(ca), Some(cb)) = (g.cell_of(a), g.cell_of(b)) else {
            return false;
        };
        // What the grid refuses near either end is refused before any lookup of the field.
        const END_CELLS: usize = 16;
        if !self.crosses_open_space(a, b) {
            return g.line_free(ca, cb) && (self.certified(a, b) || self.piece_clear(a, b));
        }
        match g.line_walk(ca, cb, END_CELLS) {
            Some(false) => false,
            // The grid's walk reached the end: only the exact test is left.
            Some(true) => self.trace(a, b, false).is_none(),
            None => {
                g.line_walk(cb, ca, END_CELLS) != Some(false) && self.trace(a, b, true).is_none()
            }
        }
    }

    /// `None` if the segment is clear, else the point on the obstacle the disc first touches.
    pub fn hit(&self, a: Vec2, b: Vec2) -> Option<Vec2> {
        self.counters().queries.fetch_add(1, Ordering::Relaxed);
        let from = match self.exact_from_grid(a, b) {
            Some(true) => return None,
            Some(false) => a,
            None => self.trace(a, b, false)?,
        };
        // Only a blocked segment pays for the time-of-impact cast that finds where; all of
        // it before `from` is proven clear, so the first contact after `from` is the first.
        let hit = match self.blocks() {
            Some(blocks) => blocks.sweep_hit(self.world, from, b),
            None => self.world.sweep_hit(from, b, self.radius),
        };
        // Touching within rounding at the very start: the start itself is the contact.
        Some(hit.map(|(_, p)| p).unwrap_or(from))
    }

    /// The grid's exact verdict where the grid is the world ([`Grid::is_cell_exact`]).
    #[inline]
    fn exact_from_grid(&self, a: Vec2, b: Vec2) -> Option<bool> {
        if !self.grid.is_cell_exact() {
            return None;
        }
        // However long, the grid decides ([`Grid::exact_segment_clear`]): between cell
        // centres (most of Theta*'s and the ants' tests) by the walk of the cells crossed
        // where that is exact, else by pieces halved until each piece's box holds no
        // blocked cell or the band of cells round it decides. Across a 2000 x 2000 map's
        // open halls that beat the field's leaps (`trace`, which other grids use); on a city
        // map's streets the leaps cost more than the walk.
        self.grid.exact_segment_clear(a, b, self.radius.max(1e-4))
    }

    /// The exact capsule test of one piece (through the collider blocks where the grid has
    /// them: the cost follows the piece; else rapier's BVH).
    fn piece_clear(&self, a: Vec2, b: Vec2) -> bool {
        if let Some(clear) = self.grid.exact_segment_clear(a, b, self.radius.max(1e-4)) {
            return clear;
        }
        self.counters().casts.fetch_add(1, Ordering::Relaxed);
        match self.blocks() {
            Some(blocks) => blocks.segment_clear(self.world, a, b),
            None => self.world.segment_clear(a, b, self.radius),
        }
    }

    /// `None` when the segment is clear, else the start of a piece that is not.
    ///
    /// The segment is walked from `a` in steps the clearance field proves clear (sphere
    /// tracing: the field is 1-Lipschitz, so all within `slack(p)` of `p` is clear). Where
    /// the field cannot prove a step (next to an obstacle), a piece from there (to where it
    /// can again, or to the end) goes to parry's exact test. The proven steps and the tested
    /// pieces cover the
    /// segment end to end, so the answer is the exact one; a segment from one obstacle
    /// corner to another across open space costs two short exact tests and a few leaps
    /// (a whole-segment test walks every collider block along it: long walks on large maps).
    fn trace(&self, a: Vec2, b: Vec2, free_cells: bool) -> Option<Vec2> {
        let g = self.grid;
        let len = a.distance(b);
        // Segments that the quick certificate does not settle and that do not cross open
        // space go to the exact test whole: short ones
        // (most of the colony's), and those whose middle is near an obstacle too (there
        // leaping and testing pieces took longer than one test).
        if self.certified(a, b) {
            return None;
        }
        if !self.crosses_open_space(a, b) {
            return (!self.piece_ok(a, b, free_cells)).then_some(a);
        }
        let dir = (b - a) / len;
        // A leap the field proves must gain at least this much, or the exact test of the
        // piece is cheaper (in a maze corridor, leaps of a fraction of a cell between pieces
        // cost more than one test of the whole); half a cell was best.
        let min_step = 0.5 * g.cell;
        let mut t = 0.0f64;
        // Where the field cannot prove a step, look 1 to 4 cells ahead for a point it
        // can leap from; the piece up to there goes to the exact test. Where none is found
        // (a segment hugging walls, as in a maze corridor) the rest goes to one exact test:
        // pieces of a long stuck run would each test the same walls again.
        const PROBES: usize = 4;
        'walk: while t < len {
            let p = a + dir * t;
            if let Some(s) = self.slack(p)
                && s > min_step
            {
                // 1 % short of the bound, so rounding never turns "touching" into clear.
                t += s * 0.99;
                continue;
            }
            for k in 1..=PROBES {
                let u = t + k as f64 * g.cell;
                if u >= len {
                    break;
                }
                let q = a + dir * u;
                if self.slack(q).is_some_and(|s| s > min_step) {
                    if !self.piece_ok(p, q, free_cells) {
                        return Some(p);
                    }
                    t = u;
                    continue 'walk;
                }
            }
            return (!self.piece_ok(p, b, free_cells)).then_some(p);
        }
        None
    }

    /// The exact test of a piece, refused first if `free_cells` and it crosses a blocked cell.
    fn piece_ok(&self, a: Vec2, b: Vec2, free_cells: bool) -> bool {
        (!free_cells || self.cells_free(a, b)) && self.piece_clear(a, b)
    }

    /// Whether the segment is long (16 cells) and its middle clear of obstacles by 2 cells,
    /// so that the trace's leaps pay for themselves.
    fn crosses_open_space(&self, a: Vec2, b: Vec2) -> bool {
        let g = self.grid;
        g.cap > self.radius + 2.0 * g.cell
            && a.distance_squared(b) > (16.0 * g.cell).powi(2)
            && self.slack((a + b) * 0.5).is_some_and(|s| s > 2.0 * g.cell)
    }

    /// A proof that the segment is clear, from the clearance field alone; `false` means
    /// "not proven", never "blocked". Sphere tracing from both ends towards the middle, for
    /// at most 24 steps each way, given up at once where either end is next to an obstacle:
    /// the quick answer for segments of moderate clearance (rooms a few dozen cells wide).
    fn certified(&self, a: Vec2, b: Vec2) -> bool {
        let g = self.grid;
        if g.cap <= self.radius {
            return false;
        }
        // Give up early where the trace would crawl: next to an obstacle the shape cast is
        // cheaper than many tiny steps. Walks hug walls, so check both ends first.
        let min_step = 0.25 * g.cell;
        let (Some(sa), Some(sb)) = (self.slack(a), self.slack(b)) else {
            return false;
        };
        if sa <= min_step || sb <= min_step {
            return false;
        }
        let len = a.distance(b);
        if sa + sb >= len {
            return true;
        }
        let dir = (b - a) / len;
        // Trace from both ends towards the middle; 1% short of each bound, so rounding
        // never turns "clear" into "touching".
        let (mut lo, mut hi) = (sa * 0.99, len - sb * 0.99);
        for _ in 0..24 {
            let Some(s) = self.slack(a + dir * lo) else {
                return false;
            };
            if s <= min_step {
                return false;
            }
            lo += s * 0.99;
            if lo >= hi {
                return true;
            }
            let Some(s) = self.slack(a + dir * hi) else {
                return false;
            };
            if s <= min_step {
                return false;
            }
            hi -= s * 0.99;
            if lo >= hi {
                return true;
            }
        }
        false
    }

    /// Whether the grid's cells on the line between the cells of `a` and `b` are free.
    fn cells_free(&self, a: Vec2, b: Vec2) -> bool {
        match (self.grid.cell_of(a), self.grid.cell_of(b)) {
            (Some(ca), Some(cb)) => self.grid.line_free(ca, cb),
            _ => false,
        }
    }

    /// A lower bound on how far `p` is from touching: clearance - radius, from the field.
    #[inline]
    fn slack(&self, p: Vec2) -> Option<f64> {
        let (id, centre) = self.grid.locate(p)?;
        Some(self.grid.clearance(id) - p.distance(centre) - self.radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Shape, WorldSpec};

    fn world() -> World {
        World::new(
            WorldSpec::new("los", 100.0, 60.0)
                .with_start(Vec2::new(5.0, 30.0))
                .with_goal(Vec2::new(95.0, 30.0))
                .with_robot(1.0, 0.5)
                .with_shapes([Shape::Circle {
                    center: Vec2::new(50.0, 30.0),
                    radius: 10.0,
                }]),
        )
        .unwrap()
    }

    /// Random segments over a world with open space beyond the grid's cap (where the trace
    /// leaps) and obstacles of each kind: the verdict is parry's on every one, and Theta*'s
    /// sight never calls a blocked segment clear.
    #[test]
    fn trace_agrees_with_the_exact_sweep_on_random_segments() {
        use rand::{RngExt, SeedableRng};
        let w = World::new(
            WorldSpec::new("trace", 120.0, 80.0)
                .with_start(Vec2::new(5.0, 40.0))
                .with_goal(Vec2::new(115.0, 40.0))
                .with_robot(0.4, 0.1)
                .with_shapes([
                    Shape::Circle {
                        center: Vec2::new(40.0, 35.0),
                        radius: 6.0,
                    },
                    Shape::Rectangle {
                        center: Vec2::new(80.0, 50.0),
                        size: Vec2::new(20.0, 2.0),
                        angle_deg: 25.0,
                    },
                    Shape::Polygon {
                        points: vec![
                            Vec2::new(60.0, 10.0),
                            Vec2::new(75.0, 12.0),
                            Vec2::new(66.0, 25.0),
                        ],
                    },
                ]),
        )
        .unwrap();
        let g = Grid::with_cell(&w, 0.25);
        let los = LineOfSight::new(&w, &g);
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
        let (mut clear, mut blocked) = (0, 0);
        for _ in 0..3000 {
            let a = Vec2::new(rng.random_range(1.0..119.0), rng.random_range(1.0..79.0));
            let b = Vec2::new(rng.random_range(1.0..119.0), rng.random_range(1.0..79.0));
            // The truth is parry's distance; within 1e-3 of touching, GJK's tolerance on a
            // long capsule may go either way (a capsule 65 long was called touching at
            // 0.5013 from a corner), so only the clear-cut cases are judged.
            let d = w.segment_clearance(a, b);
            if (d - 0.5).abs() < 1e-3 {
                continue;
            }
            let truth = d > 0.5;
            assert_eq!(los.clear(a, b), truth, "{a:?} -> {b:?}: {d}");
            assert_eq!(los.hit(a, b).is_none(), truth, "{a:?} -> {b:?}: {d}");
            if los.clear_in_free_cells(a, b) {
                assert!(truth, "Theta*'s sight let {a:?} -> {b:?} through: {d}");
            }
            if truth {
                clear += 1;
            } else {
                blocked += 1;
            }
        }
        // Both kinds are exercised, and the field settles much without parry.
        assert!(
            clear > 300 && blocked > 300,
            "{clear} clear, {blocked} blocked"
        );
        assert!(
            los.casts() < los.queries(),
            "{} of {}",
            los.casts(),
            los.queries()
        );
    }

    #[test]
    fn certificate_and_cast_agree_with_the_exact_sweep() {
        let w = world();
        let g = Grid::from_world(&w);
        let los = LineOfSight::new(&w, &g);
        // A fan of segments from the left, some passing, some hitting the circle.
        for k in 0..60 {
            let a = Vec2::new(10.0, 5.0 + k as f64 * 0.85);
            let b = Vec2::new(90.0, 55.0 - k as f64 * 0.85);
            assert_eq!(
                los.clear(a, b),
                w.segment_clear(a, b, 1.5),
                "{a:?} -> {b:?}"
            );
        }
        // Most open-space queries need no shape cast.
        let before = los.casts();
        assert!(los.clear(Vec2::new(10.0, 5.0), Vec2::new(90.0, 5.0)));
        assert_eq!(los.casts(), before);
        // A fan whose three sides clear the circle but whose inside holds it is not clear;
        // one that holds nothing is.
        let (s0, a, b) = (
            Vec2::new(20.0, 30.0),
            Vec2::new(80.0, 2.5),
            Vec2::new(80.0, 57.5),
        );
        assert!(los.clear(s0, a) && los.clear(s0, b) && los.clear(a, b));
        assert!(!los.fan_clear(s0, a, b, false));
        assert!(!los.fan_clear(s0, a, b, true));
        assert!(los.fan_clear(
            Vec2::new(10.0, 5.0),
            Vec2::new(30.0, 4.0),
            Vec2::new(30.0, 12.0),
            false
        ));
        // A segment through the circle reports the hit on it.
        let hit = los
            .hit(Vec2::new(10.0, 30.0), Vec2::new(90.0, 30.0))
            .unwrap();
        assert!((hit.x - 40.0).abs() < 0.1);
    }
}
