//! The world's static colliders sorted into square blocks, for exact segment tests whose
//! cost follows the segment, not its bounding box.
//!
//! rapier's BVH answers a swept-disc query by the query's bounding box. A long diagonal
//! segment across a maze has a box holding thousands of wall colliders, and each gets a GJK
//! test: measured on a 512 x 512 maze, 95 % of a plan's line-of-sight time. Here each
//! collider is listed in every block its bounding box, grown by the disc radius, overlaps;
//! a segment visits only the blocks it crosses (a grid walk), in order from its start, and
//! tests only their colliders: first a ray against the grown box (parry's slab test), then
//! parry's exact test for the few it meets. The verdict is parry's, as before. The lists of
//! a tile of 32 x 32 blocks are built when a segment first visits it, so a plan that asks
//! for a few contacts on a large map pays for a few tiles.

use std::cell::RefCell;
use std::sync::OnceLock;

use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::parry::query::{self, Ray, RayCast, ShapeCastOptions};
use rapier2d::parry::shape::Ball;
use rapier2d::prelude::{Collider, ColliderHandle};

use crate::math::{Pose2, Vec2};
use crate::world::World;

/// The block columns and rows a collider's grown box covers, inclusive.
type Span = ((usize, usize), (usize, usize));

/// Side, in blocks, of the tiles whose block lists are built on first use: a plan that
/// asks for a few first contacts on a 2000 x 2000 map visits a few tiles, where listing
/// every block's colliders cost a large share of the plan (a maze's plan, which visits
/// them all, pays the same as listing them at once).
const TILE: usize = 32;

/// The static colliders by block.
#[derive(Debug, Clone)]
pub struct ColliderBlocks {
    origin: Vec2,
    /// Side of a block, world units.
    side: f64,
    cols: usize,
    rows: usize,
    /// The disc radius the boxes were grown by.
    radius: f64,
    /// The rounding margin the boxes were grown by beyond `radius`.
    margin: f64,
    /// Each collider with its bounding box grown by the radius (and a rounding margin).
    colliders: Vec<(ColliderHandle, Aabb)>,
    /// The blocks each collider's grown box covers (`None`: none of the grid's).
    spans: Vec<Option<Span>>,
    /// Tiles per row of tiles.
    tile_cols: usize,
    /// Tile t's colliders are `tile_items[tile_start[t]..tile_start[t + 1]]`, indices into
    /// `colliders`, ascending.
    tile_start: Vec<u32>,
    tile_items: Vec<u32>,
    /// Each tile's block lists, built on first use.
    tiles: Vec<OnceLock<Tile>>,
}

/// The block lists of one tile: block (i, j) of the tile (`j * TILE + i`) lists
/// `items[start[b]..start[b + 1]]`, indices into the colliders, ascending as the whole
/// grid's lists were.
#[derive(Debug, Clone)]
struct Tile {
    start: Vec<u32>,
    items: Vec<u32>,
}

impl ColliderBlocks {
    /// Sort the world's enabled static colliders into `cols x rows` blocks of `side`, from
    /// `origin`, for a disc of `radius`.
    pub fn build(
        world: &World,
        origin: Vec2,
        side: f64,
        cols: usize,
        rows: usize,
        radius: f64,
    ) -> Self {
        let radius = radius.max(1e-4);
        let margin = Self::margin(world, origin, side);
        let colliders: Vec<(ColliderHandle, Aabb)> = world
            .physics
            .colliders
            .iter()
            .filter(|(_, co)| co.parent().is_none() && co.is_enabled())
            .map(|(h, co)| (h, co.compute_aabb().loosened(radius + margin)))
            .collect();
        let range = |lo: f64, hi: f64, o: f64, n: usize| -> Option<(usize, usize)> {
            let a = ((lo - o) / side).floor();
            let b = ((hi - o) / side).floor();
            // NaN bounds (never from a valid collider) list it nowhere.
            if b.is_nan() || a.is_nan() || b < 0.0 || a >= n as f64 || a > b {
                return None;
            }
            Some((a.max(0.0) as usize, (b as usize).min(n - 1)))
        };
        let spans: Vec<Option<Span>> = colliders
            .iter()
            .map(|(_, bb)| {
                Some((
                    range(bb.mins.x, bb.maxs.x, origin.x, cols)?,
                    range(bb.mins.y, bb.maxs.y, origin.y, rows)?,
                ))
            })
            .collect();
        // Which colliders each tile holds, ascending.
        let tile_cols = cols.div_ceil(TILE);
        let tiles_n = tile_cols * rows.div_ceil(TILE);
        let tile_range =
            |((i0, i1), (j0, j1)): Span| ((i0 / TILE, i1 / TILE), (j0 / TILE, j1 / TILE));
        let (tile_start, tile_items) = lists(
            tiles_n,
            tile_cols,
            spans
                .iter()
                .enumerate()
                .filter_map(|(k, span)| Some((k as u32, tile_range((*span)?)))),
        );
        ColliderBlocks {
            origin,
            side,
            cols,
            rows,
            radius,
            margin,
            colliders,
            spans,
            tile_cols,
            tile_start,
            tile_items,
            tiles: (0..tiles_n).map(|_| OnceLock::new()).collect(),
        }
    }

    /// The block lists of tile `t`: each collider of the tile listed in every block of the
    /// tile its span covers, in ascending order.
    fn build_tile(&self, t: usize) -> Tile {
        let (ti, tj) = (t % self.tile_cols, t / self.tile_cols);
        let (bi0, bj0) = (ti * TILE, tj * TILE);
        let mine = &self.tile_items[self.tile_start[t] as usize..self.tile_start[t + 1] as usize];
        // The span clipped to this tile, in the tile's block coordinates.
        let local = |k: u32| {
            let ((i0, i1), (j0, j1)) = self.spans[k as usize].expect("listed colliders have spans");
            (
                (i0.max(bi0) - bi0, i1.min(bi0 + TILE - 1) - bi0),
                (j0.max(bj0) - bj0, j1.min(bj0 + TILE - 1) - bj0),
            )
        };
        let (start, items) = lists(TILE * TILE, TILE, mine.iter().map(|&k| (k, local(k))));
        Tile { start, items }
    }

    /// How far beyond the disc's reach a collider is listed in a block, for blocks of
    /// `side` from `origin` in `world`: the rounding of the f64 slab test and of the walk
    /// (far below any gap that matters, and only ever listing a collider in more blocks,
    /// never fewer), plus 4e-4, so that a disc 2e-4 wider can be tested through the same
    /// lists (see `spare`): the refinement's margin beyond touching, over parry's 1e-4
    /// point disc.
    pub fn margin(world: &World, origin: Vec2, side: f64) -> f64 {
        let extent = world.spec.width.max(world.spec.height) + origin.abs().max_element();
        1e-3 * side + 16.0 * f64::EPSILON * extent + 4e-4
    }

    /// How much wider than [`ColliderBlocks::radius`] a disc may be for
    /// [`ColliderBlocks::segment_clear_wider`]: half the margin the boxes were grown by.
    pub fn spare(&self) -> f64 {
        0.5 * self.margin
    }

    /// [`ColliderBlocks::segment_clear`] for a disc `extra` wider (at most
    /// [`ColliderBlocks::spare`]): every collider within that of a block is listed in it.
    pub fn segment_clear_wider(&self, world: &World, a: Vec2, b: Vec2, extra: f64) -> bool {
        let r = self.radius + extra.clamp(0.0, self.spare());
        if a.distance_squared(b) < 1e-12 {
            return world.segment_clear(a, b, r);
        }
        let mut clear = true;
        self.candidates(world, a, b, |_, _, co| {
            clear = !crate::world::capsule_meets(co, a, b, r);
            clear
        });
        clear
    }

    /// The disc radius these blocks serve.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Visit the blocks segment ab crosses, in order from a, with the segment parameter at
    /// which it enters each; `f` returns `false` to stop.
    fn walk(&self, a: Vec2, b: Vec2, mut f: impl FnMut(usize, usize, f64) -> bool) {
        let ua = (a - self.origin) / self.side;
        let ub = (b - self.origin) / self.side;
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        let (mut x, mut y) = (clamp(ua.x, self.cols) as i64, clamp(ua.y, self.rows) as i64);
        let (ex, ey) = (clamp(ub.x, self.cols) as i64, clamp(ub.y, self.rows) as i64);
        let d = ub - ua;
        let axis = |u: f64, cell: i64, dir: f64| -> (i64, f64, f64) {
            if dir > 0.0 {
                (1, ((cell + 1) as f64 - u) / dir, 1.0 / dir)
            } else if dir < 0.0 {
                (-1, (u - cell as f64) / -dir, -1.0 / dir)
            } else {
                (0, f64::INFINITY, f64::INFINITY)
            }
        };
        let (sx, mut tx, dx) = axis(ua.x, x, d.x);
        let (sy, mut ty, dy) = axis(ua.y, y, d.y);
        // A 4-connected walk from the first block to the last crosses exactly this many.
        let steps = (ex - x).abs() + (ey - y).abs();
        let mut t = 0.0;
        for k in 0..=steps {
            if !f(x as usize, y as usize, t) || k == steps {
                return;
            }
            // Step along the axis whose border comes first, unless that one is done.
            let along_x = (tx < ty && x != ex) || y == ey;
            if along_x {
                t = tx;
                x += sx;
                tx += dx;
            } else {
                t = ty;
                y += sy;
                ty += dy;
            }
        }
    }

    /// The colliders listed in block (x, y), its tile's lists built if they are not yet.
    #[inline]
    fn block(&self, x: usize, y: usize) -> &[u32] {
        let t = (y / TILE) * self.tile_cols + x / TILE;
        let tile = self.tiles[t].get_or_init(|| self.build_tile(t));
        let b = (y % TILE) * TILE + x % TILE;
        &tile.items[tile.start[b] as usize..tile.start[b + 1] as usize]
    }

    /// Visit, in the order of the blocks segment ab crosses, each collider listed there
    /// whose grown box the segment's ray meets, once, with the segment parameter at which
    /// its block is entered; `f` returns `false` to stop.
    fn candidates(
        &self,
        world: &World,
        a: Vec2,
        b: Vec2,
        mut f: impl FnMut(f64, ColliderHandle, &Collider) -> bool,
    ) {
        let ray = Ray::new(a, b - a);
        STAMPS.with(|s| {
            let mut s = s.borrow_mut();
            let stamp = s.next(self.colliders.len());
            self.walk(a, b, |x, y, t_enter| {
                for &k in self.block(x, y) {
                    let k = k as usize;
                    if s.seen[k] == stamp {
                        continue;
                    }
                    s.seen[k] = stamp;
                    let (h, bb) = &self.colliders[k];
                    if !bb.intersects_local_ray(&ray, 1.0) {
                        continue;
                    }
                    if let Some(co) = world.physics.colliders.get(*h)
                        && !f(t_enter, *h, co)
                    {
                        return false;
                    }
                }
                true
            });
        })
    }

    /// Whether a disc of the blocks' radius moved straight from `a` to `b` touches no
    /// collider: parry's capsule test, as [`World::segment_clear`], on the colliders of the
    /// blocks crossed.
    pub fn segment_clear(&self, world: &World, a: Vec2, b: Vec2) -> bool {
        self.segment_clear_wider(world, a, b, 0.0)
    }

    /// The first contact of the disc moved from `a` to `b`, as [`World::sweep_hit`] finds
    /// it: the collider and the point on it. Blocks are visited in order, so the search
    /// ends once it has passed the block holding the earliest contact found.
    pub fn sweep_hit(&self, world: &World, a: Vec2, b: Vec2) -> Option<(ColliderHandle, Vec2)> {
        let d = b - a;
        if d.length_squared() < 1e-12 {
            return world.sweep_hit(a, b, self.radius);
        }
        let ball = Ball::new(self.radius);
        let pose = Pose2::translation(a.x, a.y);
        let opts = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: 0.0,
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: true,
        };
        let mut best: Option<(f64, ColliderHandle, Vec2)> = None;
        self.candidates(world, a, b, |t_enter, h, co| {
            if best.is_some_and(|(toi, _, _)| t_enter > toi) {
                return false;
            }
            if let Ok(Some(hit)) =
                query::cast_shapes(co.position(), Vec2::ZERO, co.shape(), &pose, d, &ball, opts)
                && best.is_none_or(|(toi, _, _)| hit.time_of_impact < toi)
            {
                best = Some((hit.time_of_impact, h, *co.position() * hit.witness1));
            }
            true
        });
        best.map(|(_, h, p)| (h, p))
    }
}

/// Lists in `bins` bins, `width` to a row: each item `k`, in the order given, in every bin
/// of its inclusive rectangle of columns and rows. Bin b lists
/// `items[start[b]..start[b + 1]]`; returns `(start, items)`.
fn lists(
    bins: usize,
    width: usize,
    rects: impl Iterator<Item = (u32, Span)> + Clone,
) -> (Vec<u32>, Vec<u32>) {
    let cells = |((i0, i1), (j0, j1)): Span| {
        (j0..=j1).flat_map(move |j| (i0..=i1).map(move |i| j * width + i))
    };
    let mut count = vec![0u32; bins + 1];
    for (_, rect) in rects.clone() {
        for b in cells(rect) {
            count[b + 1] += 1;
        }
    }
    for b in 1..count.len() {
        count[b] += count[b - 1];
    }
    let start = count.clone();
    let mut fill = count;
    let mut items = vec![0u32; *start.last().unwrap_or(&0) as usize];
    for (k, rect) in rects {
        for b in cells(rect) {
            items[fill[b] as usize] = k;
            fill[b] += 1;
        }
    }
    (start, items)
}

/// Per thread: which colliders a segment test has looked at, as stamps (nothing to clear
/// between tests).
struct Stamps {
    seen: Vec<u32>,
    stamp: u32,
}

impl Stamps {
    fn next(&mut self, n: usize) -> u32 {
        if self.seen.len() < n {
            self.seen.resize(n, 0);
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.seen.fill(0);
            self.stamp = 1;
        }
        self.stamp
    }
}

thread_local! {
    static STAMPS: RefCell<Stamps> = const { RefCell::new(Stamps { seen: Vec::new(), stamp: 0 }) };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::world::{Shape, WorldSpec};
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};

    /// Rectangles (some turned), circles and a polygon scattered over 120 x 80.
    fn clutter(radius: f64) -> World {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut shapes = Vec::new();
        for k in 0..60 {
            let c = Vec2::new(rng.random_range(5.0..115.0), rng.random_range(5.0..75.0));
            let shape = match k % 3 {
                0 => Shape::Rectangle {
                    center: c,
                    size: Vec2::new(rng.random_range(1.0..12.0), rng.random_range(1.0..12.0)),
                    angle_deg: if k % 2 == 0 { 0.0 } else { 30.0 },
                },
                1 => Shape::Circle {
                    center: c,
                    radius: rng.random_range(0.5..4.0),
                },
                _ => Shape::Polygon {
                    points: vec![c, c + Vec2::new(4.0, 1.0), c + Vec2::new(1.0, 5.0)],
                },
            };
            shapes.push(shape);
        }
        World::new(
            WorldSpec::new("blocks", 120.0, 80.0)
                .with_robot(radius, 0.0)
                .with_shapes(shapes),
        )
        .unwrap()
    }

    #[test]
    fn block_walk_gives_the_bvh_verdict_and_first_contact() {
        for radius in [0.0, 0.7] {
            let w = clutter(radius);
            let g = Grid::from_world(&w);
            let blocks = g.collider_blocks(&w).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let (mut clear, mut blocked) = (0, 0);
            for _ in 0..3000 {
                let p = |rng: &mut ChaCha8Rng| {
                    Vec2::new(rng.random_range(-2.0..122.0), rng.random_range(-2.0..82.0))
                };
                let (a, b) = (p(&mut rng), p(&mut rng));
                // Short segments too: most tests in planning are between near points.
                let b = if rng.random_bool(0.5) {
                    a + (b - a) * 0.05
                } else {
                    b
                };
                let want = w.segment_clear(a, b, radius);
                assert_eq!(
                    blocks.segment_clear(&w, a, b),
                    want,
                    "{a:?} -> {b:?} r {radius}"
                );
                if want {
                    clear += 1;
                    continue;
                }
                blocked += 1;
                // The same first contact as rapier's cast over the BVH, where it finds one
                // (from a start already touching, every touched collider is a first one).
                if w.clearance(a) <= radius.max(1e-4) {
                    continue;
                }
                if let Some((h, q)) = w.sweep_hit(a, b, radius.max(1e-4)) {
                    let (h2, q2) = blocks.sweep_hit(&w, a, b).expect("a contact");
                    assert!(
                        h == h2 || q.distance(q2) < 1e-3,
                        "{a:?} -> {b:?}: {q:?} vs {q2:?}"
                    );
                }
            }
            // Both verdicts were exercised.
            assert!(
                clear > 300 && blocked > 300,
                "{clear} clear, {blocked} blocked"
            );
        }
    }
}
