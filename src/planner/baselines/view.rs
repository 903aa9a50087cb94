//! Which cells of a grid a point may see: the visibility graph's way to find the corners
//! worth an exact line-of-sight test without testing every pair (issue #11, section 3).
//!
//! A cell is *opaque* when no segment that is clear for the disc can touch it: on a
//! cell-exact grid its square is an obstacle; on any grid, every point of it is nearer
//! than the disc's radius to an obstacle ([`Grid::may_be_free`] fails: its centre's
//! clearance plus the half diagonal is under the radius, the clearance being 1-Lipschitz). The sweep walks rows of cells away from
//! the viewer in four quarter-plane cones, keeping the set of slopes not yet cut by an
//! opaque cell (shadowcasting, as roguelike field-of-view algorithms do, here from any point,
//! not only from a cell's centre), and reports every cell that a ray of an uncut slope
//! reaches. Every point that a clear segment from the viewer reaches lies in a reported cell;
//! reported cells may be more (a ray can be cut inside the cell's own row): the exact line
//! of sight decides.

use crate::grid::{CellId, Grid};
use crate::math::Vec2;

/// Slopes are cut a little less than the opaque squares span, so that rounding can only
/// report a cell too many.
const SLOPE_SLACK: f64 = 1e-9;

/// The sweep's state, reused from viewer to viewer: which cells are opaque, which were
/// reported for the current viewer, and the slope intervals.
pub(crate) struct View<'g> {
    grid: &'g Grid,
    opaque: Vec<bool>,
    stamp: Vec<u32>,
    now: u32,
    open: Vec<(f64, f64)>,
    next: Vec<(f64, f64)>,
    cut: Vec<(f64, f64)>,
}

/// One quarter-plane cone: rows run along `a` away from the viewer, cells across them along
/// `b`; `flip` negates `a`, `swap` makes `a` the x axis.
#[derive(Clone, Copy)]
struct Cone {
    swap: bool,
    flip: bool,
}

impl<'g> View<'g> {
    /// The sweep over `grid` for its own disc (radius = its inflation, the visibility
    /// graph's): opaque where the cell holds no point clear for the disc
    /// ([`Grid::may_be_free`], the outer approximation of the free space), or where it is
    /// an obstacle's square on a cell-exact grid.
    pub(crate) fn new(grid: &'g Grid) -> Self {
        let exact = grid.is_cell_exact();
        let opaque = (0..grid.len())
            .map(|id| (exact && grid.is_blocked(id)) || !grid.may_be_free(id))
            .collect();
        View {
            grid,
            opaque,
            stamp: vec![0; grid.len()],
            now: 0,
            open: Vec::new(),
            next: Vec::new(),
            cut: Vec::new(),
        }
    }

    /// Call `visit` once for every cell that `p` may see (see the module's text); opaque
    /// cells are never reported.
    #[cfg(test)]
    pub(crate) fn sweep(&mut self, p: Vec2, visit: impl FnMut(CellId)) {
        assert!(self.sweep_within(p, usize::MAX, visit));
    }

    /// [`View::sweep`] that gives up after examining `budget` cells: `false` if it did,
    /// having reported only some of the cells (the caller then finds its candidates
    /// otherwise; where sight is long, a sweep costs more than testing every vertex).
    pub(crate) fn sweep_within(
        &mut self,
        p: Vec2,
        mut budget: usize,
        mut visit: impl FnMut(CellId),
    ) -> bool {
        self.now = self.now.wrapping_add(1);
        if self.now == 0 {
            self.stamp.fill(0);
            self.now = 1;
        }
        let g = self.grid;
        let q = (p - g.origin) / g.cell;
        let (x, y) = (q.x, q.y);
        for cone in [
            Cone {
                swap: false,
                flip: false,
            },
            Cone {
                swap: false,
                flip: true,
            },
            Cone {
                swap: true,
                flip: false,
            },
            Cone {
                swap: true,
                flip: true,
            },
        ] {
            if !self.sweep_cone(cone, x, y, &mut budget, &mut visit) {
                return false;
            }
        }
        true
    }

    fn sweep_cone(
        &mut self,
        cone: Cone,
        x: f64,
        y: f64,
        budget: &mut usize,
        visit: &mut impl FnMut(CellId),
    ) -> bool {
        let g = self.grid;
        let (ua, ub) = match (cone.swap, cone.flip) {
            (false, f) => (if f { -y } else { y }, x),
            (true, f) => (if f { -x } else { x }, y),
        };
        let (a_len, b_len) = if cone.swap {
            (g.cols as i64, g.rows as i64)
        } else {
            (g.rows as i64, g.cols as i64)
        };
        // The grid's rows along `a` in the cone's coordinates: m in [lo, hi).
        let (m_lo, m_hi) = if cone.flip { (-a_len, 0) } else { (0, a_len) };
        let cell = |m: i64, k: i64| -> Option<CellId> {
            if k < 0 || k >= b_len || m < m_lo || m >= m_hi {
                return None;
            }
            let a = if cone.flip { -m - 1 } else { m } as usize;
            Some(if cone.swap {
                g.id(a, k as usize)
            } else {
                g.id(k as usize, a)
            })
        };
        self.open.clear();
        self.open.push((-1.0, 1.0));
        let mut m = ua.floor() as i64;
        if m < m_lo {
            return true;
        }
        while m < m_hi && !self.open.is_empty() {
            let (d0, d1) = ((m as f64 - ua).max(0.0), m as f64 + 1.0 - ua);
            self.cut.clear();
            for &(s0, s1) in &self.open {
                let b0 = ub + (s0 * d0).min(s0 * d1);
                let b1 = ub + (s1 * d0).max(s1 * d1);
                let (k0, k1) = (b0.floor() as i64, b1.floor() as i64);
                let span = (k1 - k0 + 1) as usize;
                if span > *budget {
                    return false;
                }
                *budget -= span;
                for k in k0..=k1 {
                    match cell(m, k) {
                        Some(id) if !self.opaque[id] => {
                            if self.stamp[id] != self.now {
                                self.stamp[id] = self.now;
                                visit(id);
                            }
                        }
                        // Opaque, or off the grid (the border): the slopes of every ray
                        // through the square within this row are cut.
                        _ => {
                            let (nk, nk1) = (k as f64 - ub, k as f64 + 1.0 - ub);
                            let lo = if nk >= 0.0 {
                                nk / d1
                            } else if d0 > 0.0 {
                                nk / d0
                            } else {
                                f64::NEG_INFINITY
                            };
                            let hi = if nk1 <= 0.0 {
                                nk1 / d1
                            } else if d0 > 0.0 {
                                nk1 / d0
                            } else {
                                f64::INFINITY
                            };
                            let (lo, hi) = (lo + SLOPE_SLACK, hi - SLOPE_SLACK);
                            if lo < hi {
                                self.cut.push((lo, hi));
                            }
                        }
                    }
                }
            }
            if !self.cut.is_empty() {
                subtract(&self.open, &mut self.cut, &mut self.next);
                std::mem::swap(&mut self.open, &mut self.next);
            }
            m += 1;
        }
        true
    }
}

/// `open` (sorted, disjoint) less the union of `cut`, into `out`.
fn subtract(open: &[(f64, f64)], cut: &mut [(f64, f64)], out: &mut Vec<(f64, f64)>) {
    cut.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.clear();
    let mut c = 0;
    for &(s0, s1) in open {
        let mut from = s0;
        while c < cut.len() && cut[c].1 <= from {
            c += 1;
        }
        let mut k = c;
        while from < s1 {
            // The next cut reaching past `from`.
            while k < cut.len() && cut[k].1 <= from {
                k += 1;
            }
            if k == cut.len() || cut[k].0 >= s1 {
                out.push((from, s1));
                break;
            }
            if cut[k].0 > from {
                out.push((from, cut[k].0));
            }
            from = from.max(cut[k].1);
            k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subtracting_cuts_leaves_the_gaps_between_them() {
        let mut out = Vec::new();
        let mut cut = vec![(0.5, 0.7), (-0.2, 0.1), (0.0, 0.3)];
        subtract(&[(-1.0, 1.0)], &mut cut, &mut out);
        assert_eq!(out, vec![(-1.0, -0.2), (0.3, 0.5), (0.7, 1.0)]);
        let mut cut = vec![(-2.0, 2.0)];
        subtract(&[(-1.0, 0.0), (0.5, 1.0)], &mut cut, &mut out);
        assert!(out.is_empty());
        let mut cut = vec![(0.2, 0.6)];
        subtract(&[(-1.0, 0.3), (0.5, 1.0)], &mut cut, &mut out);
        assert_eq!(out, vec![(-1.0, 0.2), (0.6, 1.0)]);
    }

    /// A 20 x 20 open grid with a wall across x = 10 from row 0 to row 15: cells behind the
    /// wall are hidden from a viewer in front of it, cells round its end are seen.
    fn walled() -> Grid {
        let (cols, rows) = (20, 20);
        let mut blocked = vec![false; cols * rows];
        for j in 0..16 {
            blocked[j * cols + 10] = true;
        }
        Grid::from_blocked(cols, rows, 1.0, blocked)
    }

    #[test]
    fn a_wall_hides_what_is_behind_it_and_not_what_is_beside_it() {
        let g = walled();
        let mut view = View::new(&g);
        // from_blocked grids are not cell-exact: the blocked cells' clearance is 0, under
        // 0.4 - 0.707, is false; mark the wall opaque as a cell-exact map would.
        for j in 0..16 {
            view.opaque[j * 20 + 10] = true;
        }
        let seen = seen_from(&mut view, Vec2::new(5.5, 5.5));
        assert!(seen[g.id(5, 5)] && seen[g.id(9, 5)] && seen[g.id(9, 0)]);
        assert!(!seen[g.id(11, 5)] && !seen[g.id(15, 5)] && !seen[g.id(19, 1)]);
        assert!(!seen[g.id(10, 5)], "opaque cells are never reported");
        // Above the wall's end (rays passing over its top at y = 16), and not beyond the
        // shadow's edge: the ray to (15.5, 19.5) meets the wall at y = 11.8.
        assert!(seen[g.id(10, 17)] && seen[g.id(10, 19)]);
        assert!(!seen[g.id(15, 19)]);
        // Every cell is reported at most once: a second sweep from the same point reports
        // the same set.
        let mut count = 0;
        view.sweep(Vec2::new(5.5, 5.5), |_| count += 1);
        assert_eq!(count, seen.iter().filter(|&&s| s).count());
    }

    /// Whether segment pq meets the square [i - d, i + 1 + d] x [j - d, j + 1 + d]
    /// (Liang-Barsky clipping).
    fn meets(p: Vec2, q: Vec2, i: usize, j: usize, d: f64) -> bool {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let e = q - p;
        for (delta, lo, hi, at) in [
            (e.x, i as f64 - d, i as f64 + 1.0 + d, p.x),
            (e.y, j as f64 - d, j as f64 + 1.0 + d, p.y),
        ] {
            if delta == 0.0 {
                if at < lo || at > hi {
                    return false;
                }
                continue;
            }
            let (mut a, mut b) = ((lo - at) / delta, (hi - at) / delta);
            if a > b {
                std::mem::swap(&mut a, &mut b);
            }
            t0 = t0.max(a);
            t1 = t1.min(b);
        }
        t0 <= t1
    }

    /// Each of `view`'s cells opaque with probability `share`.
    fn randomise(view: &mut View, rng: &mut rand::rngs::ChaCha8Rng, share: f64) {
        use rand::RngExt;
        for o in view.opaque.iter_mut() {
            *o = rng.random_bool(share);
        }
    }

    /// The opaque squares of `view`, as (column, row).
    fn opaque_squares(view: &View) -> Vec<(usize, usize)> {
        (0..view.grid.len())
            .filter(|&id| view.opaque[id])
            .map(|id| view.grid.coords(id))
            .collect()
    }

    /// Whether segment pq keeps 0.001 off every one of `squares`.
    fn keeps_off(squares: &[(usize, usize)], p: Vec2, q: Vec2) -> bool {
        squares.iter().all(|&(i, j)| !meets(p, q, i, j, 1e-3))
    }

    /// Which cells the sweep from `p` reports.
    fn seen_from(view: &mut View, p: Vec2) -> Vec<bool> {
        let mut seen = vec![false; view.grid.len()];
        view.sweep(p, |id| seen[id] = true);
        seen
    }

    /// Viewers on cell borders and corners, on the grid's edge, on grids one cell wide or
    /// tall: no panic, and the promise below still holds.
    #[test]
    fn viewers_on_borders_and_thin_grids_keep_the_promise() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(11);
        for (cols, rows) in [(1, 1), (1, 7), (9, 1), (2, 3), (6, 6)] {
            let g = Grid::from_blocked(cols, rows, 1.0, vec![false; cols * rows]);
            for _ in 0..30 {
                let mut view = View::new(&g);
                randomise(&mut view, &mut rng, 0.3);
                // Integer and half-integer coordinates, the edges included.
                let x = rng.random_range(0..=2 * cols) as f64 / 2.0;
                let y = rng.random_range(0..=2 * rows) as f64 / 2.0;
                let p = Vec2::new(x, y);
                let Some(own) = g.cell_of(p) else { continue };
                view.opaque[own] = false;
                let opaque = opaque_squares(&view);
                let seen = seen_from(&mut view, p);
                for j in 0..rows {
                    for i in 0..cols {
                        let q = Vec2::new(i as f64 + 0.5, j as f64 + 0.5);
                        if !view.opaque[g.id(i, j)] && keeps_off(&opaque, p, q) {
                            assert!(seen[g.id(i, j)], "{cols} x {rows}: ({i}, {j}) from {p}");
                        }
                    }
                }
            }
        }
    }

    /// The sweep's promise: every point that a segment keeping clear of every opaque square
    /// reaches lies in a reported cell. Checked on random grids, from viewers off the cells'
    /// centres, against segments to three points of every cell (a segment counts as clear
    /// when it keeps 0.001 off every opaque square: the sweep may cut rays that only graze
    /// one, which no clear segment of a disc does).
    #[test]
    fn every_point_a_clear_segment_reaches_is_in_a_reported_cell() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
        let (cols, rows) = (24, 17);
        let g = Grid::from_blocked(cols, rows, 1.0, vec![false; cols * rows]);
        for _ in 0..20 {
            let mut view = View::new(&g);
            randomise(&mut view, &mut rng, 0.2);
            let vx = rng.random_range(0..cols);
            let vy = rng.random_range(0..rows);
            view.opaque[vy * cols + vx] = false;
            let p = Vec2::new(
                vx as f64 + rng.random_range(0.05..0.95),
                vy as f64 + rng.random_range(0.05..0.95),
            );
            let opaque = opaque_squares(&view);
            let seen = seen_from(&mut view, p);
            let (mut hidden, mut shown) = (0, 0);
            for j in 0..rows {
                for i in 0..cols {
                    for t in [
                        Vec2::new(0.5, 0.5),
                        Vec2::new(0.1, 0.9),
                        Vec2::new(0.9, 0.2),
                    ] {
                        let q = Vec2::new(i as f64, j as f64) + t;
                        if keeps_off(&opaque, p, q) {
                            assert!(seen[g.id(i, j)], "({i}, {j}) seen from {p}");
                            shown += 1;
                        } else {
                            hidden += 1;
                        }
                    }
                }
            }
            assert!(
                hidden > 0 && shown > 0,
                "a grid a fifth opaque hides something"
            );
            // Reported cells are few more than the ones a clear segment reaches: fewer than
            // all the free ones, where anything is hidden.
            let reported = seen.iter().filter(|&&s| s).count();
            assert!(reported < g.len() - opaque.len());
        }
    }
}
