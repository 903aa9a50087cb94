//! The planning query every search shares: the grid cells standing for start and goal, the
//! exact line of sight, and (for the colony, computed when first asked for) the smell area
//! and the distance field.

use std::sync::OnceLock;

use crate::grid::{CellId, Grid};
use crate::math::Vec2;
use crate::world::World;

use super::{DistanceField, LineOfSight, SmellArea};

/// A planning query on one world and grid.
pub struct Problem<'a> {
    /// The world whose colliders are the exact geometry every line of sight is tested against.
    pub world: &'a World,
    /// The inflated grid the planners search.
    pub grid: &'a Grid,
    /// Exact line of sight for the robot disc (radius + safety), certified by `grid` where it
    /// can.
    pub los: LineOfSight<'a>,
    /// Where the path starts, world coordinates (not necessarily a cell centre).
    pub start: Vec2,
    /// Where the path ends, world coordinates.
    pub goal: Vec2,
    /// The free cells standing for start and goal: their own cell if free, else the nearest
    /// free cell in clear sight.
    pub start_cell: CellId,
    /// The free cell standing for the goal (see [`Problem::start_cell`]).
    pub goal_cell: CellId,
    /// The colony's smell area and distance field, computed when first asked for: the grid
    /// searches need neither, and on a 2000 x 2000 map they cost more than an A*.
    smell: OnceLock<SmellArea>,
    field: OnceLock<DistanceField>,
    /// Per cell: bits 0-7 say which steps were checked exactly, bits 8-15 which passed.
    exact_steps: Vec<std::sync::atomic::AtomicU16>,
}

/// Why there is no path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unsolvable(pub String);

impl<'a> Problem<'a> {
    /// Set up the query; `Err` when no path can exist on this grid.
    pub fn new(
        world: &'a World,
        grid: &'a Grid,
        start: Vec2,
        goal: Vec2,
    ) -> Result<Problem<'a>, Unsolvable> {
        let los = LineOfSight::new(world, grid);
        let start_cell = entry_cell(grid, &los, start).ok_or_else(|| {
            Unsolvable(format!(
                "no free grid cell next to the start is in clear sight of it (cell {})",
                grid.cell
            ))
        })?;
        let goal_cell = entry_cell(grid, &los, goal).ok_or_else(|| {
            Unsolvable(format!(
                "no free grid cell next to the goal is in clear sight of it (cell {})",
                grid.cell
            ))
        })?;
        let p = Problem {
            world,
            grid,
            los,
            start,
            goal,
            start_cell,
            goal_cell,
            smell: OnceLock::new(),
            field: OnceLock::new(),
            // Zero pages, mapped only where a verdict is stored: on a 2000 x 2000 grid
            // writing the 8 MB up front cost more than many a plan's search.
            exact_steps: bytemuck::zeroed_vec(grid.len()),
        };
        Ok(p)
    }

    /// [`Problem::new`], and `Err` at once when the distance field shows that no grid route
    /// joins start and goal (and the straight segment is not clear either): what the colony
    /// needs before its ants set out. The grid searches find that out themselves.
    pub fn with_field(
        world: &'a World,
        grid: &'a Grid,
        start: Vec2,
        goal: Vec2,
    ) -> Result<Problem<'a>, Unsolvable> {
        let p = Self::new(world, grid, start, goal)?;
        // The smell area does not depend on the field: both at once on large grids (each is
        // a large share of the set-up); on small ones handing work to the pool costs more
        // than it saves.
        if grid.len() >= 1 << 18 {
            rayon::join(|| p.field(), || p.smell());
        }
        if !p.field().reachable(p.start_cell) && !p.los.clear(start, goal) {
            return Err(Unsolvable(
                "the goal cannot be reached from the start: no free grid route joins them"
                    .to_string(),
            ));
        }
        Ok(p)
    }
}

impl Problem<'_> {
    /// The smell area (paper §3.3), from the goal cell.
    pub fn smell(&self) -> &SmellArea {
        self.smell
            .get_or_init(|| SmellArea::compute(self.grid, self.goal_cell))
    }

    /// Grid distances to the goal where a route from the start may use them
    /// ([`DistanceField::toward`]).
    pub fn field(&self) -> &DistanceField {
        self.field
            .get_or_init(|| DistanceField::toward(self.grid, self.goal_cell, self.start_cell))
    }

    /// A grid step ([`Grid::step`]) that the exact disc also clears: two free cell centres
    /// can still have an obstacle corner between them closer than radius + safety. Decided
    /// lazily, once per step, and cheaply where the two clearances prove it: every point of
    /// the step is at least (c_a + c_b - length) / 2 from any obstacle.
    ///
    /// Inlined, with the exact test out of line: the ants take millions of these steps.
    #[inline]
    pub fn safe_step(&self, from: CellId, dir: usize) -> Option<CellId> {
        let to = self.grid.step(from, dir)?;
        if self.grid.sure_step(from, dir) {
            return Some(to);
        }
        self.exact_step(from, dir, to)
    }

    /// [`Problem::safe_step`] for an allowed step the clearances do not prove: the exact
    /// verdict, cached per cell and direction.
    fn exact_step(&self, from: CellId, dir: usize, to: CellId) -> Option<CellId> {
        use std::sync::atomic::Ordering::Relaxed;
        let cache = &self.exact_steps[from];
        let bits = cache.load(Relaxed);
        if bits & (1 << dir) != 0 {
            return (bits & (1 << (8 + dir)) != 0).then_some(to);
        }
        let ok = self.los.clear(self.grid.center(from), self.grid.center(to));
        // Racing threads compute the same verdict; OR-ing bits in keeps every verdict.
        cache.fetch_or((1 << dir) | if ok { 1 << (8 + dir) } else { 0 }, Relaxed);
        ok.then_some(to)
    }
}

/// The free cell nearest `p` whose centre `p` sees, searched up to 3 cells away.
fn entry_cell(grid: &Grid, los: &LineOfSight, p: Vec2) -> Option<CellId> {
    let own = grid.cell_of(p)?;
    if grid.is_free(own) && los.clear(p, grid.center(own)) {
        return Some(own);
    }
    let mut best: Option<(f64, CellId)> = None;
    for dj in -3i32..=3 {
        for di in -3i32..=3 {
            if let Some(c) = grid.offset(own, di, dj)
                && grid.is_free(c)
            {
                let d = grid.center(c).distance(p);
                if best.is_none_or(|(bd, _)| d < bd) && los.clear(p, grid.center(c)) {
                    best = Some((d, c));
                }
            }
        }
    }
    best.map(|b| b.1)
}

impl<'a> Problem<'a> {
    /// The smell area, if it was computed, handed over whole (on a 2000 x 2000 grid a copy
    /// is 4 MB).
    pub(crate) fn into_smell(self) -> Option<SmellArea> {
        self.smell.into_inner()
    }
}
