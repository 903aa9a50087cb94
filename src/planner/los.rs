//! Exact line of sight for a disc robot, sped up by a certificate from the grid.
//!
//! A segment is clear when the robot disc grown by `safety` (radius = the grid's inflation),
//! swept along it, touches no collider. The authority is a parry shape cast against the
//! world. Most segments in open space are proven clear without one: the clearance `c` of a
//! cell centre is exact, the distance to obstacles is 1-Lipschitz, so every point within
//! `c - |p - centre| - inflation` of a point `p` is clear too. Walking the segment in such
//! steps ("sphere tracing") either reaches its end, a proof, or gets stuck near an obstacle,
//! where the shape cast decides. The answer is always the exact one.

use std::sync::atomic::{AtomicU64, Ordering};

use crossbeam_utils::CachePadded;

use crate::grid::Grid;
use crate::math::Vec2;
use crate::world::World;
use crate::world::blocks::ColliderBlocks;

/// Steps of the certificate before handing over to the shape cast.
const MAX_TRACE_STEPS: usize = 24;

pub struct LineOfSight<'a> {
    pub world: &'a World,
    pub grid: &'a Grid,
    radius: f32,
    /// Queries answered, and how many needed a parry query: one pair of counters per
    /// thread, each on its own cache line. Shared counters cost a cache-line transfer
    /// between cores on every query and slowed the colony's parallel ants by about 20 %.
    counters: Vec<CachePadded<Counters>>,
}

#[derive(Default)]
struct Counters {
    queries: AtomicU64,
    casts: AtomicU64,
}

impl<'a> LineOfSight<'a> {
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
            .collider_blocks()
            .filter(|b| b.radius() == self.radius.max(1e-4))
    }

    /// The disc radius tested: robot radius + safety.
    pub fn radius(&self) -> f32 {
        self.radius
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
        let area2 = (a - s).perp_dot(b - s).abs();
        if area2 <= 1e-6 * (a - s).length_squared().max((b - s).length_squared()) {
            // Degenerate: every segment is part of s-a or s-b, both clear.
            return true;
        }
        self.counters().casts.fetch_add(1, Ordering::Relaxed);
        self.world.triangle_clear(s, a, b)
    }

    /// Is the segment clear? Exact.
    pub fn clear(&self, a: Vec2, b: Vec2) -> bool {
        self.hit(a, b).is_none()
    }

    /// `None` if the segment is clear, else the point on the obstacle the disc first touches.
    pub fn hit(&self, a: Vec2, b: Vec2) -> Option<Vec2> {
        self.counters().queries.fetch_add(1, Ordering::Relaxed);
        if self.certified(a, b) {
            return None;
        }
        self.counters().casts.fetch_add(1, Ordering::Relaxed);
        // Most segments are clear: the capsule test settles them; only a blocked one pays
        // for the time-of-impact cast that finds where it is blocked. Through the collider
        // blocks where the grid has them (the cost follows the segment), else rapier's BVH.
        let hit = match self.blocks() {
            Some(blocks) => {
                if blocks.segment_clear(self.world, a, b) {
                    return None;
                }
                blocks.sweep_hit(self.world, a, b)
            }
            None => {
                if self.world.segment_clear(a, b, self.radius) {
                    return None;
                }
                self.world.sweep_hit(a, b, self.radius)
            }
        };
        // Touching within rounding at the very start: the start itself is the contact.
        Some(hit.map(|(_, p)| p).unwrap_or(a))
    }

    /// A proof that the segment is clear, from the clearance field alone; `false` means
    /// "not proven", never "blocked".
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
        for _ in 0..MAX_TRACE_STEPS {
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

    /// A lower bound on how far `p` is from touching: clearance - radius, from the field.
    #[inline]
    fn slack(&self, p: Vec2) -> Option<f32> {
        let (id, centre) = self.grid.locate(p)?;
        Some(self.grid.clearance(id) - p.distance(centre) - self.radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Obstacle, RobotSpec, Shape, WorldSpec};

    fn world() -> World {
        World::new(WorldSpec {
            name: "los".into(),
            description: None,
            width: 100.0,
            height: 60.0,
            cell: 1.0,
            start: Vec2::new(5.0, 30.0),
            goal: Vec2::new(95.0, 30.0),
            robot: RobotSpec {
                radius: 1.0,
                safety: 0.5,
                ..Default::default()
            },
            obstacles: vec![Obstacle {
                name: None,
                shape: Shape::Circle {
                    center: Vec2::new(50.0, 30.0),
                    radius: 10.0,
                },
            }],
        })
        .unwrap()
    }

    #[test]
    fn certificate_and_cast_agree_with_the_exact_sweep() {
        let w = world();
        let g = Grid::from_world(&w);
        let los = LineOfSight::new(&w, &g);
        // A fan of segments from the left, some passing, some hitting the circle.
        for k in 0..60 {
            let a = Vec2::new(10.0, 5.0 + k as f32 * 0.85);
            let b = Vec2::new(90.0, 55.0 - k as f32 * 0.85);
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
