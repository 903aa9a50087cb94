//! Exact line of sight from the grid alone, where the grid *is* the world.
//!
//! On a grid map planned for a point robot (every Moving AI map, a ROS map with radius and
//! safety 0) the obstacles are axis-aligned boxes on the grid's lines and nothing is
//! inflated: the union of the colliders is exactly the union of the blocked cells' squares.
//! There the exact verdict on a segment needs no shape cast. The segment is clear for a
//! disc of radius `r` iff every blocked square is farther than `r` from it, and only the
//! squares within `r` of it can be nearer: a walk over the thin band of cells round the
//! segment, a byte per cell, and a closed-form distance in `f64` for the few blocked
//! squares in the band. That is the verdict parry gives (it is the same geometry, measured
//! in closed form in `f64` instead of by GJK); on the 512 x 512 maze parry's capsule tests were
//! most of Theta*'s time and half of HACO's.
//!
//! [`cell_exact`] decides once, when the grid is built, whether a world is such a world;
//! the tests are [`Grid::exact_segment_clear`] and [`Grid::exact_triangle_clear`].

use crate::grid::{CellId, Grid};
use crate::math::Vec2;
use crate::world::{ColliderTag, World};

/// Whether the world's static obstacles are exactly the grid's blocked cells and the grid
/// covers exactly the world's box: no inflation, every collider an axis-aligned box with its
/// sides on the grid's lines, and the cells those boxes cover are the blocked ones.
pub(super) fn cell_exact(world: &World, grid: &Grid) -> bool {
    why_not_cell_exact(world, grid).is_none()
}

/// What keeps the world from being its grid, `None` when nothing does.
fn why_not_cell_exact(world: &World, grid: &Grid) -> Option<&'static str> {
    if grid.inflation > 0.0 {
        return Some("inflated");
    }
    let (cell, origin) = (grid.cell, grid.origin);
    let (w, h) = (world.spec.width, world.spec.height);
    // Agreement to the rounding of f64 coordinates of this size.
    let magnitude = origin.abs().max_element() + w.max(h);
    let tol = 1e-6 * cell + 16.0 * f64::EPSILON * magnitude;
    if (grid.cols as f64 * cell - w).abs() > tol
        || (grid.rows as f64 * cell - h).abs() > tol
        || origin != world.origin
    {
        return Some("the grid's box is not the world's");
    }
    let mut covered = vec![false; grid.len()];
    for (handle, co) in world.physics.colliders.iter() {
        if co.parent().is_some() || !co.is_enabled() {
            continue;
        }
        match world.tag(handle) {
            Some(ColliderTag::Obstacle(_)) => {}
            Some(ColliderTag::Border) => continue,
            _ => return Some("a collider that is neither obstacle nor border"),
        }
        let Some(cuboid) = co.shape().as_cuboid() else {
            return Some("an obstacle that is not a box");
        };
        let bb = co.compute_aabb();
        // A turned box has a bounding box larger than itself.
        let (hx, hy) = (cuboid.half_extents.x, cuboid.half_extents.y);
        let (bw, bh) = ((bb.maxs.x - bb.mins.x), (bb.maxs.y - bb.mins.y));
        if (bw - 2.0 * hx).abs() > tol || (bh - 2.0 * hy).abs() > tol {
            return Some("a turned box");
        }
        // Its sides on grid lines, in cells from the origin.
        let on_line = |v: f64, o: f64| -> Option<i64> {
            let u = (v - o) / cell;
            let k = u.round();
            ((u - k).abs() * cell <= tol).then_some(k as i64)
        };
        let (Some(i0), Some(i1), Some(j0), Some(j1)) = (
            on_line(bb.mins.x, origin.x),
            on_line(bb.maxs.x, origin.x),
            on_line(bb.mins.y, origin.y),
            on_line(bb.maxs.y, origin.y),
        ) else {
            return Some("a box off the grid's lines");
        };
        let clamp = |k: i64, n: usize| k.clamp(0, n as i64) as usize;
        let (i0, i1) = (clamp(i0, grid.cols), clamp(i1, grid.cols));
        let (j0, j1) = (clamp(j0, grid.rows), clamp(j1, grid.rows));
        for j in j0..j1 {
            covered[j * grid.cols + i0..j * grid.cols + i1].fill(true);
        }
    }
    (covered != grid.blocked).then_some("blocked cells that are not the boxes")
}

/// Blocked cells before each column of each row, `cols + 1` entries per row.
pub(super) fn row_prefix(grid: &Grid) -> Vec<u32> {
    let mut out = vec![0u32; grid.rows * (grid.cols + 1)];
    for (o, row) in out
        .chunks_mut(grid.cols + 1)
        .zip(grid.blocked.chunks(grid.cols))
    {
        let mut n = 0u32;
        for (o, &b) in o[1..].iter_mut().zip(row) {
            n += b as u32;
            *o = n;
        }
    }
    out
}

/// The summed-area table of the blocked cells: entry `j * (cols + 1) + i` counts the blocked
/// cells in columns below `i` and rows below `j`, so any box's count is four lookups
/// ([`Grid::blocked_in`]).
pub(super) fn summed_area(grid: &Grid) -> Vec<u32> {
    let w = grid.cols + 1;
    let mut out = vec![0u32; w * (grid.rows + 1)];
    // Row by row as slices, so that no index is checked per cell.
    for (j, row) in grid.blocked.chunks(grid.cols).enumerate() {
        let (done, rest) = out.split_at_mut((j + 1) * w);
        let (above, here) = (&done[j * w + 1..], &mut rest[1..w]);
        let mut n = 0u32;
        for ((o, &a), &b) in here.iter_mut().zip(above).zip(row) {
            n += b as u32;
            *o = a + n;
        }
    }
    out
}

/// A box of cells, columns `i0..=i1` and rows `j0..=j1`.
#[derive(Clone, Copy)]
struct CellBox {
    i0: usize,
    i1: usize,
    j0: usize,
    j1: usize,
}

impl CellBox {
    fn area(self) -> usize {
        (self.i1 - self.i0 + 1) * (self.j1 - self.j0 + 1)
    }
}

/// A point in grid units: cells from the grid's origin.
#[derive(Clone, Copy)]
struct P {
    x: f64,
    y: f64,
}

impl Grid {
    fn to_units(&self, p: Vec2) -> P {
        let cell = self.cell;
        P {
            x: (p.x - self.origin.x) / cell,
            y: (p.y - self.origin.y) / cell,
        }
    }

    /// Blocked cells in the box of columns `i0..=i1` and rows `j0..=j1` (inside the grid), in
    /// four lookups; only on a [cell-exact](Grid::is_cell_exact) grid, which keeps the table.
    #[inline]
    pub(crate) fn blocked_in(&self, i0: usize, j0: usize, i1: usize, j1: usize) -> u32 {
        let w = self.cols + 1;
        let s = &self.summed;
        let (lo, hi) = (j0 * w, (j1 + 1) * w);
        s[hi + i1 + 1]
            .wrapping_sub(s[lo + i1 + 1])
            .wrapping_sub(s[hi + i0])
            .wrapping_add(s[lo + i0])
    }

    /// Whether the world's obstacles are exactly the blocked cells (see the module doc), so
    /// that [`Grid::exact_segment_clear`] and [`Grid::exact_triangle_clear`] answer.
    pub fn is_cell_exact(&self) -> bool {
        self.cell_exact
    }

    /// On a [cell-exact](Grid::is_cell_exact) grid, whether a disc of radius `r` moved
    /// straight from `a` to `b` touches no obstacle and not the world's border; `None` on
    /// other grids. The same verdict as the capsule test against the colliders.
    pub fn exact_segment_clear(&self, a: Vec2, b: Vec2, r: f64) -> Option<bool> {
        if !self.cell_exact {
            return None;
        }
        let (p, q) = (self.to_units(a), self.to_units(b));
        let r = r / self.cell;
        let (cols, rows) = (self.cols as f64, self.rows as f64);
        // The border: the distance to the box's sides is least at an end.
        for e in [p, q] {
            if e.x.min(e.y).min(cols - e.x).min(rows - e.y) <= r {
                return Some(false);
            }
        }
        if let Some(clear) = self.centre_walk(p, q, r) {
            return Some(clear);
        }
        Some(self.pieces_clear(p, q, r))
    }

    /// The exact verdict on a segment (ends inside the grid) by halves: a piece whose box,
    /// grown by `r`, holds no blocked cell is clear (one lookup of the summed-area table);
    /// a short one that does goes to the band test; a longer one is halved. The pieces
    /// cover the segment, so it is clear iff every piece is. A long segment across open
    /// space costs a few lookups per free stretch, not a walk of its cells.
    fn pieces_clear(&self, p: P, q: P, r: f64) -> bool {
        // A segment of up to 16 cells (most of the ants' and the refinement's on Moving AI
        // maps) goes to the band at once: there the box seldom is free, and testing it
        // first cost 1-4 % more in the colony.
        if (q.x - p.x).abs().max((q.y - p.y).abs()) <= 16.0 {
            return self.band_segment_clear(p, q, r);
        }
        /// Pieces up to this many cells along go to the band test whole.
        const SHORT: f64 = 2.0;
        /// Pieces up to this many cells along whose boxes hold one blocked cell in
        /// [`DENSE`] or more are not halved either.
        const LONG: f64 = 16.0;
        const DENSE: usize = 8;
        // Grown a little more than r, so that a square touching the grown box counts.
        let m = r + 1e-9;
        let mut stack = [(p, q); 24];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (a, b) = stack[top];
            let lo = P {
                x: a.x.min(b.x),
                y: a.y.min(b.y),
            };
            let hi = P {
                x: a.x.max(b.x),
                y: a.y.max(b.y),
            };
            let cells = self.cell_box(lo, hi, m);
            let blocked = self.blocked_in_box(cells);
            if blocked == 0 {
                continue;
            }
            let area = cells.area();
            // Halved only where the box's obstacles are sparse, so that its halves' boxes may
            // be free: in a maze, walls line every piece, and halving only added tests.
            let long = (b.x - a.x).abs().max((b.y - a.y).abs());
            let dense = long <= LONG && blocked * DENSE >= area;
            if long <= SHORT || dense || top + 2 > stack.len() {
                if !self.band_segment_clear(a, b, r) {
                    return false;
                }
                continue;
            }
            let mid = P {
                x: a.x + (b.x - a.x) * 0.5,
                y: a.y + (b.y - a.y) * 0.5,
            };
            stack[top] = (mid, b);
            stack[top + 1] = (a, mid);
            top += 2;
        }
        true
    }

    /// The exact verdict on a segment by the band of cells round it.
    fn band_segment_clear(&self, p: P, q: P, r: f64) -> bool {
        let mut clear = true;
        self.band(&[p, q], r, |i, j| {
            let d2 = segment_square_dist2(p, q, i as f64, j as f64);
            if d2 <= r * r {
                clear = false;
            }
            clear
        });
        clear
    }

    /// The cells whose squares meet the box from `lo` to `hi` grown by `m` (grid units),
    /// clamped to the grid: the pieces' boxes.
    #[inline]
    fn cell_box(&self, lo: P, hi: P, m: f64) -> CellBox {
        let (last_col, last_row) = (self.cols as i64 - 1, self.rows as i64 - 1);
        CellBox {
            i0: floor(lo.x - m).clamp(0, last_col) as usize,
            i1: floor(hi.x + m).clamp(0, last_col) as usize,
            j0: floor(lo.y - m).clamp(0, last_row) as usize,
            j1: floor(hi.y + m).clamp(0, last_row) as usize,
        }
    }

    /// The blocked cells of a [`CellBox`] ([`Grid::blocked_in`]).
    #[inline]
    fn blocked_in_box(&self, b: CellBox) -> usize {
        self.blocked_in(b.i0, b.j0, b.i1, b.j1) as usize
    }

    /// [`Grid::exact_segment_clear`] for the segment between the centres of cells `a` and
    /// `b`, from their columns and rows alone (no conversion of world coordinates): Theta*'s
    /// sight checks, one per expansion. The walk of the cells crossed where it decides,
    /// else by pieces (a line long enough to pass a corner within `r`); `None` where the
    /// grid is not cell-exact or `r` is 0.49 of a cell or more (the fixed-point pieces'
    /// boxes must stay inside the grid).
    pub fn exact_cells_clear(&self, a: CellId, b: CellId, r: f64) -> Option<bool> {
        if !self.cell_exact {
            return None;
        }
        let r = r / self.cell;
        let ((ai, aj), (bi, bj)) = (self.coords(a), self.coords(b));
        let (dx, dy) = (ai.abs_diff(bi) as f64, aj.abs_diff(bj) as f64);
        let len = (dx * dx + dy * dy).sqrt();
        // Centres are half a cell from the border; see `centre_walk` for the corners.
        if r >= 0.49 {
            return None;
        }
        if !walk_decides(len, r) {
            // Long enough to pass a corner within r: by pieces, in fixed point.
            return Some(self.centre_pieces_clear((ai, aj), (bi, bj), r));
        }
        Some(self.line_free(a, b))
    }

    /// [`Grid::pieces_clear`] for the segment between the centres of cells `a` and `b`
    /// (columns and rows; `r` under 0.49 cells), with the pieces' ends in fixed point: a
    /// box's cells are shifts, not the four `f64` floors and clamps a piece cost in
    /// `pieces_clear` (a large share of Theta*'s time on large maps). Halving
    /// keeps the ends exact (multiples of 2^-FIX cells, FIX above the stack's depth), and
    /// the band measures the pieces it is given in `f64` exactly, so the verdict is the same.
    fn centre_pieces_clear(&self, a: (usize, usize), b: (usize, usize), r: f64) -> bool {
        const FIX: u32 = 32;
        let one = (1u64 << FIX) as f64;
        let fixed = |(i, j): (usize, usize)| {
            (
                (2 * i as i64 + 1) << (FIX - 1),
                (2 * j as i64 + 1) << (FIX - 1),
            )
        };
        let (p, q) = (fixed(a), fixed(b));
        let point = |(x, y): (i64, i64)| P {
            x: x as f64 / one,
            y: y as f64 / one,
        };
        if (q.0 - p.0).abs().max((q.1 - p.1).abs()) <= 16 << FIX {
            return self.band_segment_clear(point(p), point(q), r);
        }
        // The pieces' boxes grown by at least r: 2^-32 cells over it at most. Centres are
        // half a cell inside the grid and r < 0.49, so no box leaves it.
        let m = ((r + 1e-9) * one).ceil() as i64;
        let (short, long_max) = (2i64 << FIX, 16i64 << FIX);
        let mut stack = [(p, q); 24];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (a, b) = stack[top];
            let (x0, x1) = (a.0.min(b.0), a.0.max(b.0));
            let (y0, y1) = (a.1.min(b.1), a.1.max(b.1));
            let cells = CellBox {
                i0: ((x0 - m) >> FIX) as usize,
                i1: ((x1 + m) >> FIX) as usize,
                j0: ((y0 - m) >> FIX) as usize,
                j1: ((y1 + m) >> FIX) as usize,
            };
            let blocked = self.blocked_in_box(cells);
            if blocked == 0 {
                continue;
            }
            // As in `pieces_clear` (its loop, in integers: one generic loop shared with it
            // was slower): short or dense pieces go to the band whole.
            let long = (x1 - x0).max(y1 - y0);
            let dense = long <= long_max && blocked * 8 >= cells.area();
            if long <= short || dense || top + 2 > stack.len() {
                if !self.band_segment_clear(point(a), point(b), r) {
                    return false;
                }
                continue;
            }
            let mid = ((a.0 + b.0) >> 1, (a.1 + b.1) >> 1);
            // The half at b first: Theta*'s b is the node expanded, whose assumed parent a
            // saw its predecessor, so a line that fails tends to fail near b.
            stack[top] = (a, mid);
            stack[top + 1] = (mid, b);
            top += 2;
        }
        true
    }

    /// The exact verdict on a segment between two cell centres by the integer walk of the
    /// cells it crosses, where that is exact; `None` for other segments or where it is not.
    fn centre_walk(&self, p: P, q: P, r: f64) -> Option<bool> {
        // Between two cell centres the integer walk of the cells crossed is exact: a line
        // through two centres passes a cell corner at 0 or at least 0.5 / length cells
        // (|integer + (dx - dy) / 2| / length), so where that exceeds r, clear means no
        // blocked cell crossed and, where it passes through a corner, none beside it.
        let centre = |e: P| {
            let (fx, fy) = (e.x - 0.5, e.y - 0.5);
            if !(e.x >= 0.0 && e.y >= 0.0) {
                return None;
            }
            // Truncation is rounding here (x >= 0) and needs no library call.
            let (i, j) = ((e.x as i64) as f64, (e.y as i64) as f64);
            let on_grid = i < self.cols as f64 && j < self.rows as f64;
            (on_grid && (fx - i).abs() < 1e-6 && (fy - j).abs() < 1e-6)
                .then(|| self.id(i as usize, j as usize))
        };
        let (ca, cb) = (centre(p)?, centre(q)?);
        let len = ((q.x - p.x).powi(2) + (q.y - p.y).powi(2)).sqrt();
        walk_decides(len, r).then(|| self.line_free(ca, cb))
    }

    /// On a [cell-exact](Grid::is_cell_exact) grid, whether the filled triangle abc meets no
    /// obstacle and stays inside the world; `None` on other grids.
    pub fn exact_triangle_clear(&self, a: Vec2, b: Vec2, c: Vec2) -> Option<bool> {
        if !self.cell_exact {
            return None;
        }
        let t = [self.to_units(a), self.to_units(b), self.to_units(c)];
        let (cols, rows) = (self.cols as f64, self.rows as f64);
        if t.iter()
            .any(|e| e.x.min(e.y).min(cols - e.x).min(rows - e.y) <= 0.0)
        {
            return Some(false);
        }
        Some(self.triangle_pieces_clear(t))
    }

    /// The exact verdict on a filled triangle (inside the grid) by halves, as
    /// [`Grid::exact_segment_clear`] takes a segment's: a piece whose box holds no blocked
    /// cell is clear; a small one (up to 16 cells across, or 2 once cut), or one whose box
    /// has a blocked cell in 8 or more, goes to the band test; others are cut in two at
    /// the middle of their longest side. The two halves fill the triangle, so it is clear
    /// iff both are. The colony's fans over a straight run cross open ground on large
    /// maps, where halving pays. Where boxes are dense at every size (city blocks) the band
    /// takes the triangle whole: halving there only adds tests.
    fn triangle_pieces_clear(&self, t: [P; 3]) -> bool {
        let bounds = |t: &[P; 3]| {
            let (mut lo, mut hi) = (t[0], t[0]);
            for e in &t[1..] {
                (lo.x, lo.y) = (lo.x.min(e.x), lo.y.min(e.y));
                (hi.x, hi.y) = (hi.x.max(e.x), hi.y.max(e.y));
            }
            (lo, hi)
        };
        let extent = |(lo, hi): (P, P)| (hi.x - lo.x).max(hi.y - lo.y);
        if extent(bounds(&t)) <= 16.0 {
            return self.band_triangle_clear(&t);
        }
        // A sliver of a cell's millionth round it, as the band's: touching counts as meeting.
        let m = 1e-6 + 1e-9;
        let mut stack = [t; 24];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let t = stack[top];
            let (lo, hi) = bounds(&t);
            let cells = self.cell_box(lo, hi, m);
            let blocked = self.blocked_in_box(cells);
            if blocked == 0 {
                continue;
            }
            let long = extent((lo, hi));
            let dense = blocked * 8 >= cells.area();
            if long <= 2.0 || dense || top + 2 > stack.len() {
                if !self.band_triangle_clear(&t) {
                    return false;
                }
                continue;
            }
            // Cut the longest side in two.
            let len2 = |a: P, b: P| (a.x - b.x).powi(2) + (a.y - b.y).powi(2);
            let k = (0..3)
                .max_by(|&u, &v| len2(t[u], t[(u + 1) % 3]).total_cmp(&len2(t[v], t[(v + 1) % 3])))
                .unwrap_or(0);
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            let mid = P {
                x: a.x + (b.x - a.x) * 0.5,
                y: a.y + (b.y - a.y) * 0.5,
            };
            stack[top] = [mid, b, c];
            stack[top + 1] = [a, mid, c];
            top += 2;
        }
        true
    }

    /// The exact verdict on a filled triangle by the band of cells round it.
    fn band_triangle_clear(&self, t: &[P; 3]) -> bool {
        let mut clear = true;
        // A sliver of a cell's millionth round it: touching counts as meeting.
        self.band(t, 1e-6, |i, j| {
            if triangle_meets_square(t, i as f64, j as f64) {
                clear = false;
            }
            clear
        });
        clear
    }

    /// Visit the blocked cells whose squares come within `m` (in the maximum norm, a
    /// superset of the Euclidean band) of the convex hull of `pts` (a segment or a
    /// triangle, inside the grid), row by row, while `visit` returns `true`. In each row the
    /// hull's x-extent is that of its edges clipped to the row's strip: the extreme points
    /// of the convex hull cut by the strip are ends of those clipped edges.
    fn band(&self, pts: &[P], m: f64, mut visit: impl FnMut(usize, usize) -> bool) {
        let (ylo, yhi) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
        let last_row = self.rows as i64 - 1;
        let last_col = self.cols as i64 - 1;
        let j0 = floor(ylo - m).clamp(0, last_row);
        let j1 = floor(yhi + m).clamp(0, last_row);
        // The hull's edges, each with its y-range and slope worked out once: per row only
        // multiply-adds (dividing per row and edge was a third of a fan test's time).
        let n = if pts.len() == 2 { 1 } else { pts.len() };
        let edges: [Edge; 3] = std::array::from_fn(|k| {
            if k < n {
                Edge::new(pts[k], pts[(k + 1) % pts.len()])
            } else {
                Edge::EMPTY
            }
        });
        for j in j0..=j1 {
            let (s0, s1) = (j as f64 - m, j as f64 + 1.0 + m);
            let (mut xl, mut xh) = (f64::INFINITY, f64::NEG_INFINITY);
            for e in &edges[..n] {
                if let Some((x0, x1)) = e.clip_x(s0, s1) {
                    xl = xl.min(x0);
                    xh = xh.max(x1);
                }
            }
            if xl > xh {
                continue;
            }
            let i0 = floor(xl - m).clamp(0, last_col) as usize;
            let i1 = floor(xh + m).clamp(0, last_col) as usize;
            let base = j as usize * (self.cols + 1);
            if self.row_blocked[base + i1 + 1] == self.row_blocked[base + i0] {
                continue;
            }
            let row = &self.blocked[j as usize * self.cols..(j as usize + 1) * self.cols];
            for (i, _) in row[i0..=i1].iter().enumerate().filter(|(_, b)| **b) {
                if !visit(i0 + i, j as usize) {
                    return;
                }
            }
        }
    }
}

/// Whether the walk of the cells crossed decides a line of `len` cells between two cell
/// centres for a disc of radius `r` cells: such a line passes a cell corner at 0 or at
/// least 0.5 / `len` cells (see `Grid::centre_walk`).
#[inline]
fn walk_decides(len: f64, r: f64) -> bool {
    0.5 / len.max(1.0) > 2.0 * r + 1e-5
}

/// `x.floor()` as an integer without the library call that `floor` is on x86-64 without
/// SSE 4.1 (measurable on city maps).
#[inline]
fn floor(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x { t - 1 } else { t }
}

/// An edge of a hull [`Grid::band`] walks: clipped to each row's strip in turn.
struct Edge {
    u: P,
    ylo: f64,
    yhi: f64,
    /// dx / dy; `None` for a horizontal edge.
    slope: Option<f64>,
    xlo: f64,
    xhi: f64,
}

impl Edge {
    const EMPTY: Edge = Edge {
        u: P { x: 0.0, y: 0.0 },
        ylo: f64::INFINITY,
        yhi: f64::NEG_INFINITY,
        slope: None,
        xlo: 0.0,
        xhi: 0.0,
    };

    fn new(u: P, v: P) -> Edge {
        let dy = v.y - u.y;
        Edge {
            u,
            ylo: u.y.min(v.y),
            yhi: u.y.max(v.y),
            slope: (dy.abs() >= 1e-300).then(|| (v.x - u.x) / dy),
            xlo: u.x.min(v.x),
            xhi: u.x.max(v.x),
        }
    }

    /// The x-extent of the edge clipped to the strip s0 <= y <= s1, widened by a few ulps
    /// (the band is a superset; the visits measure exactly).
    #[inline]
    fn clip_x(&self, s0: f64, s1: f64) -> Option<(f64, f64)> {
        let (y0, y1) = (self.ylo.max(s0), self.yhi.min(s1));
        if y0 > y1 {
            return None;
        }
        let Some(slope) = self.slope else {
            return Some((self.xlo, self.xhi));
        };
        let (xa, xb) = (
            self.u.x + (y0 - self.u.y) * slope,
            self.u.x + (y1 - self.u.y) * slope,
        );
        let slack = 1e-12 * (1.0 + xa.abs().max(xb.abs()));
        Some((
            xa.min(xb).max(self.xlo) - slack,
            xa.max(xb).min(self.xhi) + slack,
        ))
    }
}

/// Squared distance from segment pq to the closed unit square with lower corner (i, j).
fn segment_square_dist2(p: P, q: P, i: f64, j: f64) -> f64 {
    let (lo, hi) = (
        P { x: i, y: j },
        P {
            x: i + 1.0,
            y: j + 1.0,
        },
    );
    if segment_meets_box(p, q, lo, hi) {
        return 0.0;
    }
    // Disjoint convex sets: the nearest pair has a vertex of one of them.
    let point_box = |e: P| {
        let dx = (lo.x - e.x).max(0.0).max(e.x - hi.x);
        let dy = (lo.y - e.y).max(0.0).max(e.y - hi.y);
        dx * dx + dy * dy
    };
    let mut d2 = point_box(p).min(point_box(q));
    for c in [lo, P { x: hi.x, y: lo.y }, hi, P { x: lo.x, y: hi.y }] {
        d2 = d2.min(point_segment_dist2(c, p, q));
    }
    d2
}

fn point_segment_dist2(c: P, p: P, q: P) -> f64 {
    let (dx, dy) = (q.x - p.x, q.y - p.y);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((c.x - p.x) * dx + (c.y - p.y) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (p.x + dx * t - c.x, p.y + dy * t - c.y);
    ex * ex + ey * ey
}

/// Whether segment pq meets the closed box [lo, hi] (Liang-Barsky clipping).
fn segment_meets_box(p: P, q: P, lo: P, hi: P) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (o, d, l, h) in [(p.x, q.x - p.x, lo.x, hi.x), (p.y, q.y - p.y, lo.y, hi.y)] {
        if d == 0.0 {
            if o < l || o > h {
                return false;
            }
        } else {
            let (a, b) = ((l - o) / d, (h - o) / d);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Whether the filled triangle meets the closed unit square with lower corner (i, j):
/// separating axes, the square's two and the triangle's three edge normals.
fn triangle_meets_square(t: &[P; 3], i: f64, j: f64) -> bool {
    let (xl, xh) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            (l.min(p.x), h.max(p.x))
        });
    let (yl, yh) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            (l.min(p.y), h.max(p.y))
        });
    if xh < i || xl > i + 1.0 || yh < j || yl > j + 1.0 {
        return false;
    }
    let corners = [(i, j), (i + 1.0, j), (i + 1.0, j + 1.0), (i, j + 1.0)];
    for k in 0..3 {
        let (u, v, w) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let (nx, ny) = (v.y - u.y, u.x - v.x);
        let side = |x: f64, y: f64| (x - u.x) * nx + (y - u.y) * ny;
        let s = side(w.x, w.y);
        if s == 0.0 {
            continue;
        }
        // Every corner strictly on the side away from the triangle's third vertex.
        if corners.iter().all(|&(x, y)| side(x, y) * s.signum() < 0.0) {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::GridMap;
    use crate::math::Pose2;
    use crate::world::{Shape, WorldSpec};
    use rand::{RngExt, SeedableRng};
    use rapier2d::parry::query;
    use rapier2d::parry::shape::Triangle;

    fn random_map(seed: u64, cols: usize, rows: usize, origin: Vec2, res: f64) -> World {
        random_map_with(seed, cols, rows, origin, res, 0.3)
    }

    fn random_map_with(
        seed: u64,
        cols: usize,
        rows: usize,
        origin: Vec2,
        res: f64,
        share: f64,
    ) -> World {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
        let occupied = (0..cols * rows).map(|_| rng.random_bool(share)).collect();
        GridMap {
            name: "random".into(),
            cols,
            rows,
            resolution: res,
            occupied,
            origin,
            start: None,
            goal: None,
            units: None,
        }
        .to_world()
        .unwrap()
    }

    /// Long segments and large triangles across sparse maps (where halving into pieces
    /// whose boxes are free decides most of them) get the verdict of the distance to every
    /// blocked square (for a point's disc and wider ones), clear and blocked alike.
    #[test]
    fn long_segments_by_pieces_are_exact_on_sparse_maps() {
        for (seed, share, res) in [(5u64, 0.01, 0.05f64), (6, 0.03, 1.0)] {
            let (cols, rows) = (160, 120);
            let origin = Vec2::new(-3.0, 1.5);
            let w = random_map_with(seed, cols, rows, origin, res, share);
            let g = Grid::from_world(&w);
            assert!(g.is_cell_exact());
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
            let size = Vec2::new(cols as f64, rows as f64) * res;
            let blocked: Vec<(f64, f64)> = (0..g.len())
                .filter(|&k| g.blocked[k])
                .map(|k| (g.coords(k).0 as f64, g.coords(k).1 as f64))
                .collect();
            let (mut clear, mut hit) = (0, 0);
            for _ in 0..3000 {
                let mut point = || {
                    let u = Vec2::new(rng.random_range(0.01..0.99), rng.random_range(0.01..0.99));
                    origin + u * size
                };
                let (a, b) = (point(), point());
                let r = [1e-4, 0.01 * res, 0.3 * res][rng.random_range(0..3)];
                let (p, q) = (g.to_units(a), g.to_units(b));
                let gap = blocked
                    .iter()
                    .map(|&(i, j)| segment_square_dist2(p, q, i, j).sqrt())
                    .fold(f64::MAX, f64::min);
                let border = w.border_distance(a).min(w.border_distance(b)) / res;
                let gap = gap.min(border.max(0.0)) * res;
                // Within rounding of touching, either verdict is fair.
                if (gap - r).abs() < 1e-9 {
                    continue;
                }
                let truth = gap > r;
                assert_eq!(
                    g.exact_segment_clear(a, b, r),
                    Some(truth),
                    "seed {seed}: {a:?} -> {b:?}, r {r}, gap {gap}"
                );
                if truth { clear += 1 } else { hit += 1 }
            }
            assert!(clear > 200 && hit > 200, "{clear} clear, {hit} blocked");
            // Filled triangles, large and small, against every blocked square.
            let (mut open, mut met) = (0, 0);
            for _ in 0..1500 {
                let mut point = || {
                    let u = Vec2::new(rng.random_range(0.01..0.99), rng.random_range(0.01..0.99));
                    origin + u * size
                };
                let (a, pb, pc) = (point(), point(), point());
                let scale = [1.0, 0.2, 0.05][rng.random_range(0..3)];
                let (b, c) = (a + (pb - a) * scale, a + (pc - a) * scale);
                let t = [g.to_units(a), g.to_units(b), g.to_units(c)];
                let meets = blocked
                    .iter()
                    .any(|&(i, j)| triangle_meets_square(&t, i, j));
                assert_eq!(
                    g.exact_triangle_clear(a, b, c),
                    Some(!meets),
                    "seed {seed}: triangle {a:?} {b:?} {c:?}"
                );
                if meets { met += 1 } else { open += 1 }
            }
            assert!(open > 100 && met > 100, "{open} clear, {met} meeting");
        }
    }

    /// `Grid::blocked_in` counts the blocked cells of any box: boxes of one cell to the
    /// whole grid, at its edges and inside, on sparse and dense maps.
    #[test]
    fn blocked_in_counts_every_box() {
        for (seed, share, cols, rows) in
            [(11u64, 0.002, 61, 45), (12, 0.05, 37, 29), (13, 0.4, 16, 9)]
        {
            let w = random_map_with(seed, cols, rows, Vec2::ZERO, 1.0, share);
            let g = Grid::from_world(&w);
            assert!(g.is_cell_exact());
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
            let (mut empty, mut some) = (0, 0);
            for _ in 0..4000 {
                // Sides up to 2 cells, 12, or the grid's.
                let side = [2, 12, cols.max(rows)][rng.random_range(0..3)];
                let (i0, j0) = (rng.random_range(0..cols), rng.random_range(0..rows));
                let i1 = (i0 + rng.random_range(0..side)).min(cols - 1);
                let j1 = (j0 + rng.random_range(0..side)).min(rows - 1);
                let truth = (j0..=j1)
                    .flat_map(|j| (i0..=i1).map(move |i| (i, j)))
                    .filter(|&(i, j)| g.blocked[g.id(i, j)])
                    .count() as u32;
                assert_eq!(
                    g.blocked_in(i0, j0, i1, j1),
                    truth,
                    "seed {seed}: {i0}..{i1} x {j0}..{j1}"
                );
                if truth == 0 { empty += 1 } else { some += 1 }
            }
            assert!(empty > 100 && some > 100, "{empty} empty, {some} not");
        }
    }

    /// Theta*'s sight between cell centres ([`Grid::exact_cells_clear`]), whose long lines go
    /// by pieces in fixed point, gets the verdict of the distance to every blocked square
    /// and the verdict of the pieces in `f64`, clear and blocked alike: lines up to the
    /// whole map long, for a point's disc (the walk decides only lines under 125 cells) and
    /// for discs a third and nearly half a cell wide (where corners passed near count).
    #[test]
    fn centre_lines_by_fixed_pieces_are_exact() {
        for (seed, share, res) in [(7u64, 0.001, 0.05f64), (8, 0.005, 0.05), (9, 0.02, 1.0)] {
            let (cols, rows) = (300, 200);
            let w = random_map_with(seed, cols, rows, Vec2::new(1.0, -2.0), res, share);
            let g = Grid::from_world(&w);
            assert!(g.is_cell_exact());
            let blocked: Vec<(f64, f64)> = (0..g.len())
                .filter(|&k| g.blocked[k])
                .map(|k| (g.coords(k).0 as f64, g.coords(k).1 as f64))
                .collect();
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
            let (mut clear, mut hit, mut long) = (0, 0, 0);
            for _ in 0..2500 {
                // Lines of every length: b within a square of a half-side of 40, 150 or 300.
                let reach = [40, 150, 300][rng.random_range(0..3)];
                let mut cell = |near: (usize, usize)| loop {
                    let (i0, i1) = (near.0.saturating_sub(reach), (near.0 + reach).min(cols - 1));
                    let (j0, j1) = (near.1.saturating_sub(reach), (near.1 + reach).min(rows - 1));
                    let c = g.id(rng.random_range(i0..=i1), rng.random_range(j0..=j1));
                    if !g.blocked[c] {
                        return c;
                    }
                };
                let a = cell((cols / 2, rows / 2));
                let b = cell(g.coords(a));
                let r = [1e-4, 0.3 * res, 0.45 * res][rng.random_range(0..3)];
                let centre = |c: CellId| P {
                    x: g.coords(c).0 as f64 + 0.5,
                    y: g.coords(c).1 as f64 + 0.5,
                };
                let (p, q) = (centre(a), centre(b));
                let rc = r / res;
                let gap = blocked
                    .iter()
                    .map(|&(i, j)| segment_square_dist2(p, q, i, j).sqrt())
                    .fold(f64::MAX, f64::min);
                if (gap - rc).abs() < 1e-9 {
                    continue;
                }
                let truth = gap > rc;
                assert_eq!(
                    g.exact_cells_clear(a, b, r),
                    Some(truth),
                    "seed {seed}: {:?} -> {:?}, r {r}, gap {gap}",
                    g.coords(a),
                    g.coords(b)
                );
                assert_eq!(g.pieces_clear(p, q, rc), truth);
                let len = ((q.x - p.x).powi(2) + (q.y - p.y).powi(2)).sqrt();
                if !walk_decides(len, rc) {
                    long += 1;
                }
                if truth { clear += 1 } else { hit += 1 }
            }
            assert!(
                clear > 150 && hit > 150 && long > 1000,
                "{clear} clear, {hit} blocked, {long} by pieces"
            );
        }
    }

    /// The walk along the longer axis ([`Grid::line_free`]) decides every segment between
    /// cell centres as the walk of its cells does, blocked and free alike, on maps from
    /// sparse to dense (every pair of cells of a small map: corners passed exactly, steep
    /// and shallow lines).
    #[test]
    fn the_walk_along_decides_centre_lines_as_the_cell_walk() {
        for (seed, share) in [(1u64, 0.02), (2, 0.1), (3, 0.3)] {
            let w = random_map_with(seed, 23, 17, Vec2::ZERO, 1.0, share);
            let g = Grid::from_world(&w);
            assert!(g.is_cell_exact());
            let (mut free, mut blocked) = (0, 0);
            for a in 0..g.len() {
                for b in 0..g.len() {
                    let walk = g.line_walk(a, b, usize::MAX) != Some(false);
                    assert_eq!(g.line_free(a, b), walk, "{a} -> {b}");
                    if walk { free += 1 } else { blocked += 1 }
                }
            }
            assert!(
                free > 1000 && blocked > 1000,
                "{free} free, {blocked} blocked"
            );
        }
    }

    /// On random maps (at the origin and off it, cells of 1 and of 0.05) the grid's verdict
    /// on random segments, from cell centres, from points near corners and from anywhere,
    /// is parry's, blocked and clear alike; so is the triangles'.
    #[test]
    fn the_grid_verdict_is_parrys_on_random_maps() {
        for (seed, origin, res) in [
            (1u64, Vec2::ZERO, 1.0f64),
            (2, Vec2::new(-10.0, -7.5), 0.05),
            (3, Vec2::new(3.0, 2.0), 0.5),
        ] {
            let (cols, rows) = (40, 30);
            let w = random_map(seed, cols, rows, origin, res);
            let g = Grid::from_world(&w);
            assert_eq!(why_not_cell_exact(&w, &g), None, "seed {seed}");
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed + 100);
            let map = MapFrame {
                origin,
                size: Vec2::new(cols as f64, rows as f64) * res,
                res,
            };
            let (mut clear, mut blocked, mut triangles) = (0, 0, 0);
            for _ in 0..4000 {
                let a = map.point(&mut rng);
                let b = map.segment_end(&mut rng, a);
                let r = if rng.random_bool(0.5) {
                    1e-4
                } else {
                    0.1 * res
                };
                if segment_verdict_is_the_truth((&w, &g, res), (a, b), r, seed) {
                    clear += 1;
                } else {
                    blocked += 1;
                }
                let c = map.point(&mut rng);
                if a.distance(b) > 1e-3 && b.distance(c) > 1e-3 && a.distance(c) > 1e-3 {
                    triangle_verdict_is_the_truth((&w, &g, res), [a, b, c], seed);
                    triangles += 1;
                }
            }
            assert!(
                clear > 300 && blocked > 300,
                "{clear} clear, {blocked} blocked"
            );
            assert!(triangles > 1000, "{triangles} triangles");
        }
    }

    /// Where random points of [`the_grid_verdict_is_parrys_on_random_maps`] fall: a map of
    /// `size` world units from `origin`, cells of `res`.
    struct MapFrame {
        origin: Vec2,
        size: Vec2,
        res: f64,
    }

    impl MapFrame {
        /// A cell centre, a point next to a cell corner, or any point, a third of the time
        /// each: the ends where the exact test's cases are.
        fn point(&self, rng: &mut rand::rngs::ChaCha8Rng) -> Vec2 {
            let (origin, res) = (self.origin, self.res);
            let u = Vec2::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)) * self.size;
            match rng.random_range(0..3) {
                // A cell centre.
                0 => origin + ((u / res).floor() + Vec2::splat(0.5)) * res,
                // Next to a cell corner.
                1 => {
                    origin
                        + ((u / res).round()
                            + Vec2::new(
                                rng.random_range(-1e-3..1e-3),
                                rng.random_range(-1e-3..1e-3),
                            ))
                            * res
                }
                _ => origin + u,
            }
        }

        /// The far end of a segment from `a`: mostly within 4 cells (a long one across 30 %
        /// random walls is blocked), else another random point.
        fn segment_end(&self, rng: &mut rand::rngs::ChaCha8Rng, a: Vec2) -> Vec2 {
            if rng.random_bool(0.8) {
                let d = Vec2::new(rng.random_range(-4.0..4.0), rng.random_range(-4.0..4.0));
                // Whole cells keep the kind of end (a centre, next to a corner).
                let step = if rng.random_bool(0.5) { d.round() } else { d };
                (a + step * self.res).clamp(self.origin, self.origin + self.size)
            } else {
                self.point(rng)
            }
        }
    }

    /// The grid `g` of the map `w` (cells of `res`): its verdict on the disc of radius `r`
    /// swept from `a` to `b` is the truth,
    /// every blocked square and the border measured in f64, and parry's where that is
    /// clear-cut; returns whether the segment is clear.
    fn segment_verdict_is_the_truth(
        (w, g, res): (&World, &Grid, f64),
        (a, b): (Vec2, Vec2),
        r: f64,
        seed: u64,
    ) -> bool {
        let (p, q) = (g.to_units(a), g.to_units(b));
        let mut gap = f64::MAX;
        for (k, _) in g.blocked.iter().enumerate().filter(|(_, b)| **b) {
            let (i, j) = g.coords(k);
            gap = gap.min(segment_square_dist2(p, q, i as f64, j as f64).sqrt());
        }
        let border = w.border_distance(a).min(w.border_distance(b)) / res;
        let gap = gap.min(border.max(0.0)) * res;
        let truth = gap > r;
        assert_eq!(
            g.exact_segment_clear(a, b, r),
            Some(truth),
            "seed {seed}: {a:?} -> {b:?}, r {r}, gap {gap}"
        );
        // And parry agrees where it is clear-cut: its GJK distances are off by up to 1e-5
        // of a segment's length (0 for a gap of 1.4e-4 along 12.7). (The border is left
        // out: parry's test against its thick slabs missed a segment ending on it.)
        let tol = 2e-5 * a.distance(b).max(res);
        let off_border = border * res > r + tol;
        if (gap - r).abs() > tol && off_border {
            assert_eq!(w.segment_clear(a, b, r), truth, "parry: {a:?} -> {b:?}");
        }
        truth
    }

    /// The grid `g` of the map `w` (cells of `res`): its verdict on the triangle `a b c` is
    /// the truth in f64 over every blocked
    /// square (and the border), and parry agrees where it is clear-cut. (Its intersection
    /// test calls thin triangles touching a box that they miss, GJK's tolerance on the safe
    /// side, and its distances round to 0 within 1e-5 of a corner.)
    fn triangle_verdict_is_the_truth(
        (w, g, res): (&World, &Grid, f64),
        [a, b, c]: [Vec2; 3],
        seed: u64,
    ) {
        let t = [g.to_units(a), g.to_units(b), g.to_units(c)];
        let meets = g.blocked.iter().enumerate().any(|(k, &bl)| {
            let (i, j) = g.coords(k);
            bl && triangle_meets_square(&t, i as f64, j as f64)
        });
        let inside = [a, b, c].iter().all(|&p| w.border_distance(p) > 0.0);
        assert_eq!(
            g.exact_triangle_clear(a, b, c),
            Some(!meets && inside),
            "seed {seed}: triangle {a:?} {b:?} {c:?}"
        );
        let tri = Triangle::new(a, b, c);
        let gap = w
            .query()
            .intersect_shape(Pose2::IDENTITY, &tri)
            .map(|(_, co)| {
                query::distance(co.position(), co.shape(), &Pose2::IDENTITY, &tri)
                    .unwrap()
                    .distance
            })
            .fold(f64::MAX, |m, d| m.min(d));
        let centroid = (a + b + c) / 3.0;
        let shrunk = |p: Vec2| centroid + (p - centroid) * 0.99;
        if gap > 1e-4 * res {
            assert!(!meets, "parry: {a:?} {b:?} {c:?} {gap}");
        } else if !w.triangle_clear(shrunk(a), shrunk(b), shrunk(c)) {
            assert!(meets, "parry: {a:?} {b:?} {c:?} meets deep");
        }
    }

    /// A segment through a wall, one grazing a corner within the radius, one along a wall
    /// within it, and one leaving the world are refused; their clear neighbours pass.
    #[test]
    fn catches_walls_corners_and_the_border() {
        // Column 5 blocked from row 0 to row 9 of a 20 x 20 map.
        let occupied = (0..400).map(|k| k % 20 == 5 && k / 20 < 10).collect();
        let w = GridMap {
            name: "wall".into(),
            cols: 20,
            rows: 20,
            resolution: 1.0,
            occupied,
            origin: Vec2::ZERO,
            start: None,
            goal: None,
            units: None,
        }
        .to_world()
        .unwrap();
        let g = Grid::from_world(&w);
        assert!(g.is_cell_exact());
        let clear = |a: (f64, f64), b: (f64, f64), r: f64| {
            g.exact_segment_clear(Vec2::new(a.0, a.1), Vec2::new(b.0, b.1), r)
                .unwrap()
        };
        assert!(!clear((2.5, 5.5), (8.5, 5.5), 1e-4));
        assert!(clear((2.5, 12.5), (8.5, 12.5), 1e-4));
        // Past the wall's top corner (5, 10) and (6, 10): 0.05 above it.
        assert!(!clear((2.0, 10.05), (9.0, 10.05), 0.1));
        assert!(clear((2.0, 10.05), (9.0, 10.05), 0.04));
        // Along the wall's side x = 5, 0.02 from it.
        assert!(!clear((4.98, 1.0), (4.98, 9.0), 0.05));
        assert!(clear((4.98, 1.0), (4.98, 9.0), 0.01));
        // The border.
        assert!(!clear((0.05, 15.0), (3.0, 15.0), 0.1));
        assert!(!clear((1.0, 15.0), (21.0, 15.0), 1e-4));
        let tri = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
            g.exact_triangle_clear(
                Vec2::new(a.0, a.1),
                Vec2::new(b.0, b.1),
                Vec2::new(c.0, c.1),
            )
            .unwrap()
        };
        // A triangle round the wall's top, its sides clear of it, holds it.
        assert!(!tri((2.0, 12.0), (9.0, 12.0), (5.5, 9.5)));
        assert!(tri((2.0, 12.0), (9.0, 12.0), (5.5, 10.5)));
    }

    #[test]
    fn worlds_that_are_not_their_grid_are_not_cell_exact() {
        let with = |shape: Shape| {
            let w = World::new(
                WorldSpec::new("one", 20.0, 20.0)
                    .with_start(Vec2::new(1.0, 1.0))
                    .with_goal(Vec2::new(19.0, 19.0))
                    .with_robot(0.0, 0.0)
                    .with_shapes([shape]),
            )
            .unwrap();
            Grid::from_world(&w).is_cell_exact()
        };
        let square = |center: Vec2, angle_deg: f64| Shape::Rectangle {
            center,
            size: Vec2::new(2.0, 2.0),
            angle_deg,
        };
        // On the grid's lines it is; off them, turned, or round it is not.
        assert!(with(square(Vec2::new(10.0, 10.0), 0.0)));
        assert!(!with(square(Vec2::new(10.25, 10.0), 0.0)));
        assert!(!with(square(Vec2::new(10.0, 10.0), 30.0)));
        assert!(!with(Shape::Circle {
            center: Vec2::new(10.0, 10.0),
            radius: 2.0,
        }));
        // A map's own world is, until the robot has a size.
        let mut w = random_map(5, 20, 20, Vec2::ZERO, 1.0);
        assert!(Grid::from_world(&w).is_cell_exact());
        w.override_robot(Some(0.2), None, None).unwrap();
        assert!(!Grid::from_world(&w).is_cell_exact());
    }

    /// A cell-exact grid pooled `k` times coarser has the cells the world rasterised at that size
    /// has, and clearances that never overstate its exact ones and are within a fine cell's
    /// diagonal of them near obstacles: on maps sparse and dense, an origin off zero, and sides the
    /// factor does not divide (the last coarse cells reach past the border). Where the cell's side
    /// is not exact in `f64` (0.05), a coarse centre on an obstacle's edge, or on the seam of two
    /// of the map's rectangles, is one the rasteriser's rounding decides (its distance comes out a
    /// little above 0): only such centres may differ there, and the pooled grid is right (the
    /// centre touches an obstacle). A rule that looked at fewer of the four cells round a coarse
    /// centre would fail it: the cell up and right of the centre alone disagrees on every map.
    #[test]
    fn pooled_cells_are_the_rasterised_ones() {
        let mut disagreed = 0;
        for (seed, share, res, (cols, rows)) in [
            (11u64, 0.03, 1.0f64, (64, 48)),
            (12, 0.3, 0.25, (90, 70)),
            (13, 0.6, 0.5, (101, 37)),
            (14, 0.1, 1.0, (33, 65)),
            (15, 0.3, 0.05, (90, 70)),
        ] {
            let w = random_map_with(seed, cols, rows, Vec2::new(-3.0, 1.5), res, share);
            let g = Grid::from_world(&w);
            assert!(g.is_cell_exact());
            for k in [2usize, 4, 8] {
                let pooled = g.pooled(k).unwrap();
                let ras = g.resampled(&w, g.cell * k as f64);
                assert_eq!(
                    (pooled.cols, pooled.rows),
                    (ras.cols, ras.rows),
                    "seed {seed} k {k}"
                );
                assert_eq!(pooled.origin, ras.origin);
                assert_eq!(pooled.cell, ras.cell);
                assert_eq!(pooled.inflation, ras.inflation);
                // The four fine cells round coarse cell c's centre (off the grid: blocked).
                let round = |c: usize| {
                    let (ci, cj) = pooled.coords(c);
                    let (x, y) = (ci * k + k / 2, cj * k + k / 2);
                    [(x - 1, y - 1), (x, y - 1), (x - 1, y), (x, y)]
                        .map(|(i, j)| i >= g.cols || j >= g.rows || g.is_blocked(g.id(i, j)))
                };
                let differ: Vec<usize> = (0..ras.len())
                    .filter(|&c| pooled.is_blocked(c) != ras.is_blocked(c))
                    .collect();
                if res == 0.05 {
                    // Only centres the rasteriser put within rounding of an obstacle (the
                    // f64 rounding of these coordinates, as the cell-exact check allows):
                    // on an edge, or on the seam of two of the map's rectangles inside one.
                    let size = g.cols.max(g.rows) as f64 * g.cell;
                    let tol = 16.0 * f64::EPSILON * (g.origin.abs().max_element() + size);
                    assert!(
                        differ.iter().all(|&c| ras.clearance(c) <= tol),
                        "seed {seed} k {k}"
                    );
                    assert!(!differ.is_empty(), "seed {seed} k {k}: none on an edge?");
                } else {
                    assert!(differ.is_empty(), "seed {seed} k {k}: cells {differ:?}");
                    for c in 0..ras.len() {
                        assert_eq!(pooled.step_mask(c), ras.step_mask(c), "seed {seed} k {k}");
                    }
                }
                // The weaker rule: only the fine cell up and right of the coarse centre.
                disagreed += (0..ras.len()).any(|c| round(c)[3] != ras.is_blocked(c)) as usize;
                // The clearances never overstate the rasteriser's where those are exact
                // (below its cap), and are within a fine cell's diagonal of them where the
                // fine grid's own are exact (below its cap).
                let size = g.cols.max(g.rows) as f64 * g.cell;
                let tol =
                    16.0 * f64::EPSILON * (g.origin.abs().max_element() + size) + 1e-5 * g.cell;
                let half_diagonal = g.cell * std::f64::consts::FRAC_1_SQRT_2;
                assert_eq!(pooled.cap, ras.cap);
                for c in 0..ras.len() {
                    let (p, r) = (pooled.clearance(c), ras.clearance(c));
                    if r < ras.cap {
                        assert!(p <= r + tol, "seed {seed} k {k} cell {c}: {p} over {r}");
                    }
                    if r < g.cap - half_diagonal && !pooled.is_blocked(c) {
                        assert!(
                            p >= r - 2.0 * half_diagonal - tol,
                            "seed {seed} k {k} cell {c}: {p} vs {r}"
                        );
                    }
                }
            }
        }
        assert_eq!(disagreed, 15);
        // Only cell-exact grids pool, and only by even factors.
        let inflated = {
            let mut w = random_map_with(15, 40, 40, Vec2::ZERO, 1.0, 0.1);
            w.override_robot(Some(0.2), None, None).unwrap();
            w
        };
        assert!(Grid::from_world(&inflated).pooled(4).is_none());
        let w = random_map_with(16, 40, 40, Vec2::ZERO, 1.0, 0.1);
        assert!(Grid::from_world(&w).pooled(3).is_none());
    }
}
