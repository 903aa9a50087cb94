//! The safety-inflated occupancy grid (paper §3.1), rasterised from the world's colliders.
//!
//! Cell (i, j) covers `[i·cell, (i+1)·cell] x [j·cell, (j+1)·cell]` (column i along x, row j
//! along y, y up). It is blocked when the robot disc grown by `safety`, centred on the cell
//! centre, touches an obstacle or the border: the paper's "barrier stretched according to
//! security and the size of robot".
//!
//! Like Nav2's inflation layer, the grid keeps more than a bit per cell: the exact (parry)
//! clearance of each cell centre up to [`Grid::cap`], and a lower bound beyond (from the
//! distance to the cells within it, so open space costs no collider query). Blocked means clearance <=
//! inflation. The clearance also lets the planner certify many line-of-sight tests without a
//! shape cast (see [`crate::planner::LineOfSight`]).

mod exact;

use rayon::prelude::*;

use std::sync::Arc;

use crate::math::{Pose2 as Pose, Vec2};
use crate::world::blocks::ColliderBlocks;
use crate::world::{RobotSpec, World};
use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::parry::shape::Shape;

/// Side of the square blocks of cells that share one broad-phase query.
const BLOCK: usize = 8;

/// Side, in cells, of the blocks the exact line of sight sorts colliders into.
const COLLIDER_BLOCK: usize = 1;

/// A collider near a block of cells, as the exact pass measures it: boxes (every collider
/// of a grid map) in closed form, anything else through parry's dynamic dispatch.
enum Near<'a> {
    Cuboid { pose: Pose, half: Vec2 },
    Shape { pose: Pose, shape: &'a dyn Shape },
}

impl<'a> Near<'a> {
    fn of(pose: Pose, shape: &'a dyn Shape) -> Self {
        match shape.as_cuboid() {
            Some(c) => Near::Cuboid {
                pose,
                half: c.half_extents,
            },
            None => Near::Shape { pose, shape },
        }
    }

    /// Distance from `p` to the solid shape (0 inside).
    #[inline]
    fn distance(&self, p: Vec2) -> f64 {
        match self {
            Near::Cuboid { pose, half } => {
                let l = pose.inverse_transform_point(p);
                (l.abs() - *half).max(Vec2::ZERO).length()
            }
            Near::Shape { pose, shape } => shape.distance_to_point(pose, p, true),
        }
    }
}

/// Raise the clearance of the cells in `open` blocks ([`BLOCK`] x [`BLOCK`] cells that no
/// collider comes within `cap` of, left at `cap` by the exact pass) to a lower bound of their
/// true clearance. Every obstacle point lies in a block that is not open, or outside the
/// grid, so a centre is at least as far from the obstacles as from those blocks' squares and
/// from the grid's edge. The distance between blocks is the 8-neighbour chamfer distance of
/// two raster passes over the blocks (exact for the 3 x 3 mask, Borgefors 1986), which
/// overestimates the Euclidean distance by at most sqrt(4 - 2 sqrt 2) = 1.0824; divided by
/// that, less the half diagonals of the two blocks, it is a lower bound. Sphere tracing
/// through open space then leaps across it instead of in steps of `cap` (8 cells). The
/// passes run over the blocks, 1/64 of the cells: over the cells they took 40 ms of a
/// 130 ms 2000 x 2000 grid.
fn raise_beyond_cap(
    clearance: &mut [f64],
    open: &[bool],
    cols: usize,
    rows: usize,
    cell: f64,
    cap: f64,
) {
    use std::f64::consts::SQRT_2;
    let (bcols, brows) = (cols.div_ceil(BLOCK), rows.div_ceil(BLOCK));
    debug_assert_eq!(open.len(), bcols * brows);
    if !open.iter().any(|&o| o) {
        return;
    }
    // Chamfer distance, in blocks, from each open block to the nearest block that is not.
    let mut dist: Vec<f64> = open
        .iter()
        .map(|&o| if o { f64::INFINITY } else { 0.0 })
        .collect();
    let forward = [
        (-1i64, 0i64, 1.0f64),
        (-1, -1, SQRT_2),
        (0, -1, 1.0),
        (1, -1, SQRT_2),
    ];
    let pass = |dist: &mut [f64], i: usize, j: usize, sign: i64| {
        let id = j * bcols + i;
        if dist[id] == 0.0 {
            return;
        }
        let mut d = dist[id];
        for &(di, dj, w) in &forward {
            let (ni, nj) = (i as i64 + sign * di, j as i64 + sign * dj);
            if ni >= 0 && nj >= 0 && (ni as usize) < bcols && (nj as usize) < brows {
                d = d.min(dist[nj as usize * bcols + ni as usize] + w);
            }
        }
        dist[id] = d;
    };
    for j in 0..brows {
        for i in 0..bcols {
            pass(&mut dist, i, j, 1);
        }
    }
    for j in (0..brows).rev() {
        for i in (0..bcols).rev() {
            pass(&mut dist, i, j, -1);
        }
    }
    // A cell lies within one block's half diagonal of its block's centre, an obstacle point
    // within one of its own; 0.1 % off for the rounding of the f64 sums and centres.
    let side = BLOCK as f64 * cell;
    let k = (1.0 - 1e-3) / (4.0 - 2.0 * SQRT_2).sqrt();
    for bj in 0..brows {
        for bi in 0..bcols {
            let d = dist[bj * bcols + bi];
            if d == 0.0 {
                continue;
            }
            let to_blocks = (d * k - SQRT_2) * side;
            if to_blocks <= cap {
                continue;
            }
            for j in bj * BLOCK..((bj + 1) * BLOCK).min(rows) {
                let fj = j as f64 + 0.5;
                let edge_j = fj.min(rows as f64 - fj);
                for i in bi * BLOCK..((bi + 1) * BLOCK).min(cols) {
                    let fi = i as f64 + 0.5;
                    let to_edge = fi.min(cols as f64 - fi).min(edge_j) * cell * (1.0 - 1e-3);
                    clearance[j * cols + i] = to_blocks.min(to_edge).max(cap);
                }
            }
        }
    }
}

/// Index of a cell, `j * cols + i`.
pub type CellId = usize;

/// Neighbour offsets by octant: direction k points at k * 45 degrees (0 = +x, 2 = +y).
pub const DIRS8: [(i32, i32); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

/// The inflated occupancy grid of one world (see the module doc): blocked flags, each cell
/// centre's clearance, and the allowed steps, precomputed.
#[derive(Debug, Clone)]
pub struct Grid {
    /// Number of columns (cells along x).
    pub cols: usize,
    /// Number of rows (cells along y).
    pub rows: usize,
    /// Cell side, world units.
    pub cell: f64,
    /// Radius + safety of the robot the grid was inflated for.
    pub inflation: f64,
    /// Clearances are exact up to this distance, and beyond it a lower bound (at least
    /// `cap`) from the distance to the nearest cell within it.
    pub cap: f64,
    /// World position of the grid's lower-left corner.
    pub origin: Vec2,
    clearance: Vec<f64>,
    blocked: Vec<bool>,
    /// Bit k set: the step in octant k (see [`DIRS8`]) leads to a free
    /// cell on the grid without cutting a blocked corner. Precomputed: ants take millions of
    /// steps. Bits 8-15: the same steps where the two cells' clearances already prove the
    /// exact disc clears the step (see [`Grid::sure_step`]).
    steps: Vec<u16>,
    /// The world's colliders by block of [`COLLIDER_BLOCK`] cells, for the exact line of
    /// sight: set up on the first call of [`Grid::collider_blocks`], each tile's lists on
    /// first use (a cell-exact grid answers line of sight itself and seldom asks; on
    /// 2000 x 2000 cells all the lists took 40 ms).
    /// Never built for grids made from flags alone (`from_world` false).
    blocks: std::sync::OnceLock<Arc<ColliderBlocks>>,
    /// Whether this grid was rasterised from a world (so it has collider blocks to build).
    from_world: bool,
    /// The world's obstacles are exactly the blocked cells' squares, so the grid itself
    /// answers exact line-of-sight tests ([`Grid::is_cell_exact`]).
    cell_exact: bool,
    /// On a cell-exact grid, blocked cells before each column of each row (`cols + 1` per
    /// row): the exact tests skip a row's stretch with none in O(1) (a fan across a city
    /// map's open square spans thousands of cells). Empty on other grids.
    row_blocked: Vec<u32>,
    /// How many cells are blocked, counted once: every plan's report gives the share, and
    /// a count over 4 million flags per plan was 1 % of a Nav2 batch's time.
    blocked_count: usize,
    /// On a cell-exact grid, the summed-area table of the blocked cells (see
    /// [`Grid::blocked_in`]): a segment whose box holds none is clear in O(1). (The row
    /// counts above answer a row in two lookups instead of four: the band tests' rows cost
    /// 3 % more in the colony without them.) Empty on other grids.
    summed: Vec<u32>,
    /// A coarser grid of the same world, built once when first asked for
    /// ([`crate::planner::corridor`]): a grid is never changed, so neither is this.
    coarse: std::sync::OnceLock<Arc<Grid>>,
}

impl Grid {
    /// Rasterise the world's colliders. Each block of 8 x 8 cells asks rapier's BVH once for
    /// the colliders near it, then measures each cell centre against those alone; blocks
    /// run in parallel.
    pub fn from_world(world: &World) -> Grid {
        Self::with_cell(world, world.spec.cell)
    }

    /// [`Grid::from_world`] at another cell size: the planner's finer grid when the world's
    /// own finds no route.
    pub fn with_cell(world: &World, cell: f64) -> Grid {
        Self::rasterise(world, cell, world.inflation())
    }

    /// This grid's world again at another cell, grown as this grid is (by its
    /// `inflation`, which is a [`Planner::for_robot`](crate::Planner::for_robot)'s robot's,
    /// not necessarily the world file's): the fallback's finer grids, the corridor's coarse
    /// one.
    pub fn resampled(&self, world: &World, cell: f64) -> Grid {
        Self::rasterise(world, cell, self.inflation)
    }

    /// On a [cell-exact](Grid::is_cell_exact) grid, the grid of cells `k` times the side
    /// (`k` even) that [`Grid::resampled`] would rasterise, from this grid's cells alone,
    /// without measuring a collider (rasterising the corridor's coarse grid of a large map
    /// again is costly).
    ///
    /// A coarse centre is a corner of this grid's cells. It is blocked where it touches an
    /// obstacle: one of the four cells round it is blocked, or it is on the border. Its
    /// clearance is a lower bound from theirs (distance is 1-Lipschitz: the largest of
    /// their clearances less the half diagonal to their centres), within a cell's
    /// diagonal of the truth where their own are exact (up to this grid's cap); the
    /// coarse grid's searches only need clearances that never overstate (they certify
    /// segments and steps clear, the exact test decides the rest). Where the cell's side is
    /// not exact in `f64` (0.05 m), the rasteriser's rounding calls some centres on an
    /// edge, or on the seam of two of a map's rectangles, free, which touch an obstacle
    /// and are blocked here. `None` on other grids or for an odd `k`.
    pub fn pooled(&self, k: usize) -> Option<Grid> {
        if !self.cell_exact || k < 2 || !k.is_multiple_of(2) {
            return None;
        }
        let (fc, fr) = (self.cols, self.rows);
        let (cols, rows) = (fc.div_ceil(k), fr.div_ceil(k));
        // The half diagonal of a fine cell, and a margin for f64's rounding.
        let half_diagonal = self.cell * std::f64::consts::FRAC_1_SQRT_2 * (1.0 + 1e-5);
        let mut clearance = vec![0f64; cols * rows];
        let mut blocked = vec![false; cols * rows];
        clearance
            .par_chunks_mut(cols)
            .zip(blocked.par_chunks_mut(cols))
            .enumerate()
            .for_each(|(cj, (clear, touch))| {
                let y = cj * k + k / 2;
                for (ci, (c, b)) in clear.iter_mut().zip(touch.iter_mut()).enumerate() {
                    let x = ci * k + k / 2;
                    // The four cells round corner (x, y); one off the grid or blocked:
                    // the corner touches an obstacle.
                    let round = [(x - 1, y - 1), (x, y - 1), (x - 1, y), (x, y)];
                    *b = round
                        .iter()
                        .any(|&(i, j)| i >= fc || j >= fr || self.blocked[j * fc + i]);
                    if !*b {
                        let best = round
                            .iter()
                            .map(|&(i, j)| self.clearance[j * fc + i])
                            .fold(0f64, f64::max);
                        *c = (best - half_diagonal).max(0.0);
                    }
                }
            });
        let cell = self.cell * k as f64;
        // As rasterised (the cap): the line of sight's trace is worth its leaps on this grid.
        let grid = Grid::assemble(
            (cols, rows, cell),
            (self.inflation, self.inflation + 8.0 * cell),
            self.origin,
            clearance,
            blocked,
            true,
        );
        Some(grid.with_steps())
    }

    /// [`Grid::from_world`] for a robot of its own rather than the world's `[robot]`: the
    /// colliders grown by `robot`'s radius + safety (issue #14: map and robot apart).
    pub fn for_robot(world: &World, robot: &RobotSpec) -> Grid {
        Self::rasterise(world, world.spec.cell, robot.inflation())
    }

    /// The world's colliders on a grid of `cell`, grown by `inflation`.
    fn rasterise(world: &World, cell: f64, inflation: f64) -> Grid {
        let spec = &world.spec;
        let cols = (spec.width / cell).ceil().max(1.0) as usize;
        let rows = (spec.height / cell).ceil().max(1.0) as usize;
        let cap = inflation + 8.0 * cell;
        let origin = world.origin;
        let bcols = cols.div_ceil(BLOCK);
        let mut clearance = vec![cap; cols * rows];
        // One band of block rows per task: each band owns a disjoint slice of rows. Each
        // says which of its blocks have no collider within `cap` (left at `cap`).
        let open: Vec<bool> = clearance
            .par_chunks_mut(cols * BLOCK)
            .enumerate()
            .flat_map_iter(|(bj, band)| {
                let q = world.query();
                let mut near = Vec::new();
                let mut open = vec![false; bcols];
                let band_rows = band.len() / cols;
                for (bi, open) in open.iter_mut().enumerate() {
                    let (i0, j0) = (bi * BLOCK, bj * BLOCK);
                    let i1 = (i0 + BLOCK).min(cols);
                    let j1 = (j0 + band_rows).min(rows);
                    let lo = origin + Vec2::new((i0 as f64 + 0.5) * cell, (j0 as f64 + 0.5) * cell);
                    let hi = origin + Vec2::new((i1 as f64 - 0.5) * cell, (j1 as f64 - 0.5) * cell);
                    near.clear();
                    near.extend(
                        q.intersect_aabb_conservative(Aabb::new(lo, hi).loosened(cap))
                            .map(|(_, co)| Near::of(*co.position(), co.shape())),
                    );
                    if near.is_empty() {
                        *open = true;
                        continue;
                    }
                    for j in j0..j1 {
                        for i in i0..i1 {
                            let p = origin
                                + Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
                            let mut d = cap;
                            for n in &near {
                                d = d.min(n.distance(p));
                                if d <= 0.0 {
                                    break;
                                }
                            }
                            band[(j - j0) * cols + i] = d.max(0.0);
                        }
                    }
                }
                open
            })
            .collect();
        raise_beyond_cap(&mut clearance, &open, cols, rows, cell, cap);
        let blocked = clearance.iter().map(|&c| c <= inflation).collect();
        let mut grid = Grid::assemble(
            (cols, rows, cell),
            (inflation, cap),
            origin,
            clearance,
            blocked,
            true,
        );
        grid.cell_exact = exact::cell_exact(world, &grid);
        if grid.cell_exact {
            grid.row_blocked = exact::row_prefix(&grid);
            grid.summed = exact::summed_area(&grid);
        }
        grid.with_steps()
    }

    /// The coarser grid of the same world that `build` makes, built on the first call and
    /// kept (many plans on one grid pay for it once). One per grid: only
    /// [`crate::planner::corridor`] asks, always for the factor the grid's size sets.
    pub(crate) fn coarse_with(&self, build: impl FnOnce() -> Grid) -> &Grid {
        self.coarse.get_or_init(|| Arc::new(build()))
    }

    /// How much wider than the grid's disc `ColliderBlocks::spare` lets a test be, without
    /// building the blocks (`None` for a grid not rasterised from a world).
    pub fn collider_blocks_spare(&self, world: &World) -> Option<f64> {
        self.from_world.then(|| {
            0.5 * ColliderBlocks::margin(world, self.origin, self.cell * COLLIDER_BLOCK as f64)
        })
    }

    /// The colliders of `world` (the one this grid was rasterised from) by block, built on
    /// the first call; `None` for a grid not rasterised from a world.
    pub fn collider_blocks(&self, world: &World) -> Option<&ColliderBlocks> {
        if !self.from_world {
            return None;
        }
        let blocks = self.blocks.get_or_init(|| {
            Arc::new(ColliderBlocks::build(
                world,
                self.origin,
                self.cell * COLLIDER_BLOCK as f64,
                self.cols.div_ceil(COLLIDER_BLOCK),
                self.rows.div_ceil(COLLIDER_BLOCK),
                self.inflation,
            ))
        });
        Some(blocks)
    }

    /// Each free cell's allowed steps (bits 0-7) and, of those, the ones that are sure to
    /// keep the inflation's distance (bits 8-15). One pass over rows, in parallel, with flat
    /// indices: through `offset` per neighbour it was 230 ms of a 2000 x 2000 grid.
    fn with_steps(mut self) -> Self {
        let (cols, rows) = (self.cols, self.rows);
        let mut steps = vec![0u16; self.len()];
        let blocked = &self.blocked;
        let clearance = &self.clearance;
        let (cell, inflation) = (self.cell, self.inflation);
        // On a cell-exact grid every allowed step keeps half a cell from the blocked squares
        // (a diagonal passes the corner of four free cells).
        let exact = self.cell_exact && cell > 1e-3;
        let diag = cell * std::f64::consts::SQRT_2;
        // Flat offsets of the eight neighbours, in the order of DIRS8.
        let off: [isize; 8] = DIRS8.map(|(di, dj)| di as isize + dj as isize * cols as isize);
        steps.par_chunks_mut(cols).enumerate().for_each(|(j, row)| {
            let base = j * cols;
            let inner_row = j > 0 && j + 1 < rows;
            for (i, mask) in row.iter_mut().enumerate() {
                let id = base + i;
                if blocked[id] {
                    continue;
                }
                // Bit k: the neighbour in octant k is on the grid and free.
                let mut near = 0u8;
                if inner_row && i > 0 && i + 1 < cols {
                    for (k, &o) in off.iter().enumerate() {
                        near |= (!blocked[(id as isize + o) as usize] as u8) << k;
                    }
                } else {
                    for (k, &(di, dj)) in DIRS8.iter().enumerate() {
                        let (ni, nj) = (i as i64 + di as i64, j as i64 + dj as i64);
                        if ni >= 0 && nj >= 0 && ni < cols as i64 && nj < rows as i64 {
                            near |= (!blocked[nj as usize * cols + ni as usize] as u8) << k;
                        }
                    }
                }
                // Straight steps (even k) into a free cell; diagonals (odd k) also need
                // both cells beside them free, the octants k - 1 and k + 1.
                let allowed =
                    (near & 0x55) | (near & near.rotate_left(1) & near.rotate_right(1) & 0xAA);
                let mut sure = allowed;
                if !exact {
                    sure = 0;
                    let mut bits = allowed;
                    while bits != 0 {
                        let k = bits.trailing_zeros() as usize;
                        bits &= bits - 1;
                        let to = (id as isize + off[k]) as usize;
                        let len = if k % 2 == 1 { diag } else { cell };
                        // Every point of the step is within half its length of an end,
                        // and distance is 1-Lipschitz: it keeps at least
                        // (c_a + c_b - length) / 2 from obstacles.
                        if (clearance[id] + clearance[to] - len) / 2.0 > inflation {
                            sure |= 1 << k;
                        }
                    }
                }
                *mask = allowed as u16 | (sure as u16) << 8;
            }
        });
        self.steps = steps;
        self
    }

    /// The cell one step from `from` in octant `dir`, if that step is allowed: on the grid,
    /// into a free cell, and for a diagonal not past a blocked corner.
    #[inline]
    pub fn step(&self, from: CellId, dir: usize) -> Option<CellId> {
        if self.steps[from] & (1 << dir) == 0 {
            return None;
        }
        let (di, dj) = DIRS8[dir];
        Some((from as isize + di as isize + dj as isize * self.cols as isize) as usize)
    }

    /// The allowed steps from `from` as a bit mask: bit k set iff [`Grid::step`] in octant
    /// k is allowed (for searches that loop over set bits).
    #[inline]
    pub fn step_mask(&self, from: CellId) -> u8 {
        (self.steps[from] & 0xff) as u8
    }

    /// Whether the clearances alone prove that the robot disc, moved straight between the
    /// two cell centres of this (allowed) step, touches nothing.
    #[inline]
    pub fn sure_step(&self, from: CellId, dir: usize) -> bool {
        self.steps[from] & (1 << (8 + dir)) != 0
    }

    /// A grid from explicit blocked flags (row-major, row 0 at the bottom), for tests and
    /// imported maps. Free cells get clearance 0 above the inflation, so that nothing is
    /// certified from it.
    pub fn from_blocked(cols: usize, rows: usize, cell: f64, blocked: Vec<bool>) -> Grid {
        assert_eq!(blocked.len(), cols * rows);
        let clearance = vec![0.0; blocked.len()];
        Grid::assemble(
            (cols, rows, cell),
            (0.0, 0.0),
            Vec2::ZERO,
            clearance,
            blocked,
            false,
        )
        .with_steps()
    }

    /// A grid of `(cols, rows, cell)` with `(inflation, cap)`, its clearances and blocked
    /// flags, not cell-exact, its steps not yet worked out ([`Grid::with_steps`]).
    fn assemble(
        (cols, rows, cell): (usize, usize, f64),
        (inflation, cap): (f64, f64),
        origin: Vec2,
        clearance: Vec<f64>,
        blocked: Vec<bool>,
        from_world: bool,
    ) -> Grid {
        Grid {
            cols,
            rows,
            cell,
            inflation,
            cap,
            origin,
            clearance,
            blocked_count: blocked.iter().filter(|&&b| b).count(),
            blocked,
            steps: Vec::new(),
            blocks: Default::default(),
            from_world,
            cell_exact: false,
            row_blocked: Vec::new(),
            summed: Vec::new(),
            coarse: Default::default(),
        }
    }

    /// Number of cells, `cols * rows`.
    pub fn len(&self) -> usize {
        self.cols * self.rows
    }

    /// Whether the grid has no cells (never for a grid rasterised from a world).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The id of cell (i, j): column i, row j.
    #[inline]
    pub fn id(&self, i: usize, j: usize) -> CellId {
        j * self.cols + i
    }

    /// Column and row (i, j) of a cell.
    #[inline]
    pub fn coords(&self, id: CellId) -> (usize, usize) {
        (id % self.cols, id / self.cols)
    }

    /// The cell (i, j) offset by (di, dj), if it is on the grid.
    #[inline]
    pub fn offset(&self, id: CellId, di: i32, dj: i32) -> Option<CellId> {
        let (i, j) = self.coords(id);
        let (ni, nj) = (i as i64 + di as i64, j as i64 + dj as i64);
        if ni < 0 || nj < 0 || ni >= self.cols as i64 || nj >= self.rows as i64 {
            None
        } else {
            Some(self.id(ni as usize, nj as usize))
        }
    }

    /// The cell containing `p`, if `p` is on the grid.
    pub fn cell_of(&self, p: Vec2) -> Option<CellId> {
        let p = p - self.origin;
        let i = (p.x / self.cell).floor();
        let j = (p.y / self.cell).floor();
        if !(i >= 0.0 && j >= 0.0) {
            return None;
        }
        // A point on the far border belongs to the last cell.
        let i = (i as usize).min(self.cols - 1);
        let j = (j as usize).min(self.rows - 1);
        if p.x > self.cols as f64 * self.cell || p.y > self.rows as f64 * self.cell {
            return None;
        }
        Some(self.id(i, j))
    }

    /// The cell containing `p` and its centre, without a division: the hot path of the
    /// line-of-sight certificate.
    #[inline]
    pub fn locate(&self, p: Vec2) -> Option<(CellId, Vec2)> {
        let q = (p - self.origin) / self.cell;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        // Truncation is floor here (q >= 0) and, unlike `floor`, needs no library call on
        // x86-64 without SSE 4.1.
        let (i, j) = (q.x as usize, q.y as usize);
        if i >= self.cols || j >= self.rows {
            return self.cell_of(p).map(|id| (id, self.center(id)));
        }
        Some((
            j * self.cols + i,
            self.origin + Vec2::new((i as f64 + 0.5) * self.cell, (j as f64 + 0.5) * self.cell),
        ))
    }

    /// Centre of the cell, world coordinates.
    #[inline]
    pub fn center(&self, id: CellId) -> Vec2 {
        let (i, j) = self.coords(id);
        self.origin + Vec2::new((i as f64 + 0.5) * self.cell, (j as f64 + 0.5) * self.cell)
    }

    /// Whether every cell that the segment between the centres of `a` and `b` crosses is
    /// free: an integer walk over the cells (a supercover; where the segment passes exactly
    /// through a cell corner, both cells beside it must be free too). A grid verdict, not the
    /// exact one: planners use it to skip exact tests the grid already refuses.
    pub fn line_free(&self, a: CellId, b: CellId) -> bool {
        // The walk of `line_walk`, one step along the longer axis per turn (with the step
        // across before it where the line crosses a row first), and no budget: Theta*'s
        // sight checks walk every cell of lines tens of cells long.
        let ((x0, y0), (x1, y1)) = (self.coords(a), self.coords(b));
        let (nx, ny) = (x1.abs_diff(x0) as i64, y1.abs_diff(y0) as i64);
        let step_x = if x1 >= x0 { 1 } else { -1 };
        let step_y = if y1 >= y0 {
            self.cols as isize
        } else {
            -(self.cols as isize)
        };
        let (long, short, step_long, step_short) = if nx >= ny {
            (nx, ny, step_x, step_y)
        } else {
            (ny, nx, step_y, step_x)
        };
        let blocked = &self.blocked;
        let free = |at: isize| !blocked[at as usize];
        let mut at = a as isize;
        if !free(at) {
            return false;
        }
        // Which border comes next, as in `line_walk`: the one along when negative, the one
        // across when positive, a corner at zero. One across at most per step along, since
        // the line rises at most one cell per cell along.
        let mut decision = short - long;
        for _ in 0..long {
            if decision > 0 {
                at += step_short;
                if !free(at) {
                    return false;
                }
                decision -= 2 * long;
            } else if decision == 0 {
                // Through a corner: both cells beside it must be free.
                if !free(at + step_long) || !free(at + step_short) {
                    return false;
                }
                at += step_long + step_short;
                if !free(at) {
                    return false;
                }
                decision += 2 * short - 2 * long;
                continue;
            }
            at += step_long;
            if !free(at) {
                return false;
            }
            decision += 2 * short;
        }
        true
    }

    /// [`Grid::line_free`] from `a` for at most `budget` cells: `Some(false)` when a blocked
    /// cell is met, `Some(true)` when `b` is reached, `None` when the budget runs out first.
    pub fn line_walk(&self, a: CellId, b: CellId, budget: usize) -> Option<bool> {
        let ((x0, y0), (x1, y1)) = (self.coords(a), self.coords(b));
        let (x0, y0, x1, y1) = (x0 as i64, y0 as i64, x1 as i64, y1 as i64);
        let (sx, sy) = ((x1 - x0).signum(), (y1 - y0).signum());
        let (nx, ny) = ((x1 - x0).abs(), (y1 - y0).abs());
        // Steps in the flat array: one column, one row, both.
        let (step_x, step_y) = (sx as isize, sy as isize * self.cols as isize);
        let blocked = &self.blocked;
        let mut at = a as isize;
        if blocked[a] {
            return Some(false);
        }
        // Which cell border the segment crosses next: x = (0.5 + ix) / nx of the way,
        // y = (0.5 + iy) / ny; `decision` is (1 + 2 ix) ny - (1 + 2 iy) nx, kept up to date
        // by additions.
        let mut decision = ny - nx;
        let mut steps = nx + ny;
        let mut left = budget;
        while steps > 0 {
            if left == 0 {
                return None;
            }
            left -= 1;
            if decision == 0 {
                // Through a corner: both cells beside it must be free.
                if blocked[(at + step_x) as usize] || blocked[(at + step_y) as usize] {
                    return Some(false);
                }
                at += step_x + step_y;
                decision += 2 * ny - 2 * nx;
                steps -= 2;
            } else if decision < 0 {
                at += step_x;
                decision += 2 * ny;
                steps -= 1;
            } else {
                at += step_y;
                decision -= 2 * nx;
                steps -= 1;
            }
            if blocked[at as usize] {
                return Some(false);
            }
        }
        Some(true)
    }

    /// Whether some point of the cell may be clear for the disc: the outer approximation of
    /// the free space. Distance is 1-Lipschitz, so no point of a cell is farther from the
    /// obstacles than its centre's clearance plus half the cell's diagonal; a cell failing
    /// this holds no clear point at all. Every continuous path of the disc crosses a chain
    /// of such cells, each sharing a side or a corner with the next.
    #[inline]
    pub fn may_be_free(&self, id: CellId) -> bool {
        self.clearance[id] > self.outer_threshold()
    }

    /// The centre clearance above which a cell may hold a clear point: radius + safety less
    /// half the cell diagonal, less a slack for rounding so that the set can only widen
    /// (relative to the cell, and to the size of the coordinates: f64 centres and parry
    /// distances far from 0 carry errors of a few ulps of them).
    fn outer_threshold(&self) -> f64 {
        let half_diagonal = self.cell * std::f64::consts::FRAC_1_SQRT_2;
        let magnitude = self.origin.abs().max_element()
            + self.cols.max(self.rows) as f64 * self.cell
            + self.inflation;
        let slack = half_diagonal * 1e-4 + 16.0 * f64::EPSILON * magnitude + 1e-5;
        self.inflation - half_diagonal - slack
    }

    /// Whether `a` and `b` may be joined by a path of the disc: a flood fill over the cells
    /// that [may be free](Grid::may_be_free), 8-connected. `false` is a proof that no
    /// continuous path exists, at any resolution; `true` proves nothing. (A flat bit-vector
    /// fill: the generic searches of `pathfinding` keep a hash map of visited nodes, too
    /// slow and too large on a 2000 x 2000 grid.)
    pub fn may_connect(&self, a: Vec2, b: Vec2) -> bool {
        let (Some(a), Some(b)) = (self.cell_of(a), self.cell_of(b)) else {
            return false;
        };
        let threshold = self.outer_threshold();
        let may_be_free = |c: CellId| self.clearance[c] > threshold;
        if !may_be_free(a) || !may_be_free(b) {
            return false;
        }
        let mut seen = vec![false; self.len()];
        let mut stack = vec![a];
        seen[a] = true;
        while let Some(c) = stack.pop() {
            if c == b {
                return true;
            }
            for &(di, dj) in &DIRS8 {
                if let Some(n) = self.offset(c, di, dj)
                    && !seen[n]
                    && may_be_free(n)
                {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        false
    }

    /// Whether the robot disc grown by safety, centred on the cell centre, touches an obstacle
    /// or the border (clearance <= inflation).
    #[inline]
    pub fn is_blocked(&self, id: CellId) -> bool {
        self.blocked[id]
    }

    /// Whether the cell is not blocked: the disc fits at its centre.
    #[inline]
    pub fn is_free(&self, id: CellId) -> bool {
        !self.blocked[id]
    }

    /// Clearance of the cell centre: exact up to [`Grid::cap`], a lower bound beyond.
    #[inline]
    pub fn clearance(&self, id: CellId) -> f64 {
        self.clearance[id]
    }

    /// Number of blocked cells.
    pub fn blocked_count(&self) -> usize {
        self.blocked_count
    }

    /// Share of the cells blocked, 0 to 1.
    pub fn blocked_fraction(&self) -> f64 {
        self.blocked_count() as f64 / self.len().max(1) as f64
    }

    /// The blocked flags, row-major.
    pub fn blocked(&self) -> &[bool] {
        &self.blocked
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Obstacle, Shape, WorldSpec};

    fn world(obstacles: Vec<Obstacle>, radius: f64, safety: f64) -> World {
        let mut spec = WorldSpec::new("g", 40.0, 20.0)
            .with_start(Vec2::new(2.0, 10.0))
            .with_goal(Vec2::new(38.0, 10.0))
            .with_robot(radius, safety);
        spec.obstacles = obstacles;
        World::new(spec).unwrap()
    }

    #[test]
    fn clearance_beyond_the_cap_is_a_lower_bound_that_still_grows() {
        let w = World::new(
            WorldSpec::new("open", 80.0, 60.0)
                .with_start(Vec2::new(2.0, 10.0))
                .with_goal(Vec2::new(78.0, 10.0))
                .with_robot(0.3, 0.2)
                .with_shapes([
                    Shape::Circle {
                        center: Vec2::new(22.0, 29.0),
                        radius: 2.5,
                    },
                    Shape::Rectangle {
                        center: Vec2::new(59.0, 32.0),
                        size: Vec2::new(6.0, 1.5),
                        angle_deg: 30.0,
                    },
                ]),
        )
        .unwrap();
        let g = Grid::with_cell(&w, 0.25);
        let mut beyond = 0;
        let mut best = 0.0f64;
        for id in 0..g.len() {
            let exact = w.clearance(g.center(id));
            let c = g.clearance(id);
            // Never above the truth; exact (to rounding) below the cap.
            assert!(c <= exact + 1e-4, "cell {id}: {c} > true {exact}");
            if c < g.cap {
                assert!((c - exact).abs() < 1e-3, "cell {id}: {c} against {exact}");
            } else {
                beyond += 1;
                best = best.max(c);
            }
        }
        // Open space gets more than the cap: the middle of the world is ~15 from everything.
        assert!(beyond > 0);
        assert!(best > 2.0 * g.cap, "{best} against cap {}", g.cap);
    }

    #[test]
    fn line_free_refuses_a_blocked_cell_on_the_line_and_a_cut_corner() {
        // 5 x 5, one blocked cell at (2, 2).
        let mut b = vec![false; 25];
        b[2 * 5 + 2] = true;
        let g = Grid::from_blocked(5, 5, 1.0, b);
        // Straight through it, and diagonally through it: refused.
        assert!(!g.line_free(g.id(0, 2), g.id(4, 2)));
        assert!(!g.line_free(g.id(0, 0), g.id(4, 4)));
        // A row beside it, and a shallow line that passes below it: let through.
        assert!(g.line_free(g.id(0, 1), g.id(4, 1)));
        assert!(g.line_free(g.id(0, 0), g.id(4, 1)));
        // A diagonal step past its corner (the corner of (1, 2), (2, 2), (1, 3), (2, 3)) cuts
        // it; the same step elsewhere does not.
        assert!(!g.line_free(g.id(1, 2), g.id(2, 3)));
        assert!(g.line_free(g.id(0, 0), g.id(1, 1)));
    }

    #[test]
    fn point_robot_blocks_only_cells_whose_centre_touches() {
        // A rectangle covering x in [10, 20], y in [5, 15]; with a point robot exactly the
        // cells with centres inside (or on) it are blocked, plus none at the border (the
        // border slabs start at 0, the first centre is at 0.5).
        let w = world(
            vec![Obstacle {
                name: None,
                shape: Shape::Rectangle {
                    center: Vec2::new(15.0, 10.0),
                    size: Vec2::new(10.0, 10.0),
                    angle_deg: 0.0,
                },
            }],
            0.0,
            0.0,
        );
        let g = Grid::from_world(&w);
        assert_eq!((g.cols, g.rows), (40, 20));
        assert_eq!(g.blocked_count(), 100);
        assert!(g.is_blocked(g.id(10, 5)));
        assert!(g.is_free(g.id(9, 5)));
        assert!(g.is_free(g.id(20, 5)));
    }

    /// Distance from `p` to the segment ab.
    fn seg_dist(p: Vec2, a: Vec2, b: Vec2) -> f64 {
        let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        p.distance(a + (b - a) * t)
    }

    /// Even-odd point-in-polygon.
    fn inside(p: Vec2, poly: &[Vec2]) -> bool {
        let mut c = false;
        for k in 0..poly.len() {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
                c = !c;
            }
        }
        c
    }

    #[test]
    fn inflation_of_a_rotated_rectangle_and_a_non_convex_polygon_matches_geometry() {
        // An L-shaped (non-convex) polygon and a rectangle turned by 30 degrees, robot 1.2 +
        // safety 0.3: every cell is blocked exactly when its centre is within 1.5 of a shape
        // or of the border, by plain geometry independent of parry.
        let l_shape = vec![
            Vec2::new(5.0, 3.0),
            Vec2::new(15.0, 3.0),
            Vec2::new(15.0, 7.0),
            Vec2::new(9.0, 7.0),
            Vec2::new(9.0, 16.0),
            Vec2::new(5.0, 16.0),
        ];
        let (c, half) = (Vec2::new(28.0, 10.0), Vec2::new(5.0, 2.0));
        let rect = crate::world::rectangle_corners(c, half * 2.0, 30.0);
        let w = world(
            vec![
                Obstacle {
                    name: None,
                    shape: Shape::Polygon {
                        points: l_shape.clone(),
                    },
                },
                Obstacle {
                    name: None,
                    shape: Shape::Rectangle {
                        center: c,
                        size: half * 2.0,
                        angle_deg: 30.0,
                    },
                },
            ],
            1.2,
            0.3,
        );
        let g = Grid::from_world(&w);
        let dist = |p: Vec2, poly: &[Vec2]| {
            if inside(p, poly) {
                return 0.0;
            }
            (0..poly.len())
                .map(|k| seg_dist(p, poly[k], poly[(k + 1) % poly.len()]))
                .fold(f64::MAX, f64::min)
        };
        let mut checked = 0;
        for id in 0..g.len() {
            let p = g.center(id);
            let border = p.x.min(p.y).min(40.0 - p.x).min(20.0 - p.y);
            let d = dist(p, &l_shape).min(dist(p, &rect)).min(border);
            if (d - 1.5).abs() < 1e-3 {
                continue; // on the boundary: either answer is rounding
            }
            assert_eq!(
                g.is_blocked(id),
                d < 1.5,
                "cell {:?} at distance {d}",
                g.coords(id)
            );
            checked += 1;
        }
        assert!(checked > 600, "{checked}");
        // The concave corner of the L is filled only as far as the inflation reaches.
        assert!(g.is_free(g.cell_of(Vec2::new(12.5, 11.5)).unwrap()));
        assert!(g.is_blocked(g.cell_of(Vec2::new(9.5, 7.5)).unwrap()));
    }

    #[test]
    fn inflation_grows_a_circle_and_the_border() {
        // Circle of radius 4 at (20, 10), robot radius 1.5 + safety 0.5: blocked where the
        // centre is within 6 of the circle centre, or within 2 of the border.
        let w = world(
            vec![Obstacle {
                name: None,
                shape: Shape::Circle {
                    center: Vec2::new(20.0, 10.0),
                    radius: 4.0,
                },
            }],
            1.5,
            0.5,
        );
        let g = Grid::from_world(&w);
        for id in 0..g.len() {
            let c = g.center(id);
            let near_circle = c.distance(Vec2::new(20.0, 10.0)) <= 6.0 + 1e-4;
            let near_border = c.x <= 2.0 || c.y <= 2.0 || c.x >= 38.0 || c.y >= 18.0;
            assert_eq!(g.is_blocked(id), near_circle || near_border, "cell {c:?}");
        }
        // Exact clearance of a free centre.
        let id = g.id(10, 10);
        assert!((g.clearance(id) - (9.5f64.hypot(0.5) - 4.0)).abs() < 1e-3);
        assert!(g.blocked_fraction() > 0.2 && g.blocked_fraction() < 0.6);
    }

    /// The step masks, computed in one flat pass, against the rule cell by cell: a step
    /// into a free cell on the grid, a diagonal only with both cells beside it free; sure
    /// where the two clearances prove it. On an inflated world with a disc and a turned
    /// box (clearances of every size) and on random blocked grids, edges included.
    #[test]
    fn step_masks_follow_the_rule_cell_by_cell() {
        let w = world(
            vec![
                Obstacle {
                    name: None,
                    shape: Shape::Circle {
                        center: Vec2::new(12.0, 9.0),
                        radius: 3.0,
                    },
                },
                Obstacle {
                    name: None,
                    shape: Shape::Rectangle {
                        center: Vec2::new(28.0, 11.0),
                        size: Vec2::new(7.0, 3.0),
                        angle_deg: 25.0,
                    },
                },
            ],
            0.6,
            0.2,
        );
        let mut grids = vec![Grid::with_cell(&w, 0.5)];
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for (cols, rows) in [(1, 1), (1, 7), (9, 1), (23, 17)] {
            let blocked = (0..cols * rows)
                .map(|_| {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (state >> 33).is_multiple_of(3)
                })
                .collect();
            grids.push(Grid::from_blocked(cols, rows, 1.0, blocked));
        }
        for g in &grids {
            let free =
                |id: CellId, di: i32, dj: i32| g.offset(id, di, dj).filter(|&t| !g.blocked[t]);
            let mut allowed = 0;
            for id in 0..g.len() {
                for (k, &(di, dj)) in DIRS8.iter().enumerate() {
                    let want = !g.blocked[id]
                        && free(id, di, dj).is_some()
                        && (di == 0
                            || dj == 0
                            || (free(id, di, 0).is_some() && free(id, 0, dj).is_some()));
                    assert_eq!(
                        g.step(id, k).is_some(),
                        want,
                        "cell {:?} octant {k}",
                        g.coords(id)
                    );
                    if want {
                        let to = free(id, di, dj).unwrap();
                        assert_eq!(g.step(id, k), Some(to));
                        let len = g.cell * ((di * di + dj * dj) as f64).sqrt();
                        let proven = (g.clearance[id] + g.clearance[to] - len) / 2.0 > g.inflation;
                        assert_eq!(
                            g.sure_step(id, k),
                            proven,
                            "cell {:?} octant {k}",
                            g.coords(id)
                        );
                        allowed += 1;
                    }
                }
            }
            assert!(g.len() < 10 || allowed > 0);
        }
        let g = &grids[0];
        let sure: usize = (0..g.len())
            .map(|id| (g.steps[id] >> 8).count_ones() as usize)
            .sum();
        let all: usize = (0..g.len())
            .map(|id| (g.steps[id] & 0xff).count_ones() as usize)
            .sum();
        assert!(sure > 0 && sure < all, "{sure} sure of {all} steps");
    }

    #[test]
    fn cell_of_and_center_agree() {
        let w = world(vec![], 0.0, 0.0);
        let g = Grid::from_world(&w);
        let id = g.cell_of(Vec2::new(3.7, 12.2)).unwrap();
        assert_eq!(g.coords(id), (3, 12));
        assert_eq!(g.center(id), Vec2::new(3.5, 12.5));
        assert_eq!(g.cell_of(Vec2::new(40.0, 20.0)), Some(g.id(39, 19)));
        assert_eq!(g.cell_of(Vec2::new(-0.1, 3.0)), None);
    }
}
