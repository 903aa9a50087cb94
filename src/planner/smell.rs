//! The smell area (paper §3.3): "scanning the area from food toward nest, and the area before
//! meeting barrier is smell area".
//!
//! Computed in one sweep with symmetric shadowcasting (Albert Ford, 2021): the field of view
//! of the goal cell over the blocked cells, every cell visited at most once per octant
//! quadrant, with exact rational slopes. A free visible cell is a smell cell. The grid's view
//! is an approximation of the robot's; an ant that enters a smell cell still has its path2
//! verified by the exact sweep (see [`crate::planner::haco`]).

use crate::grid::{CellId, Grid};

/// Cells that see the goal across the grid.
#[derive(Debug, Clone)]
pub struct SmellArea {
    visible: Vec<bool>,
    /// How many cells are visible, counted as they are marked (a scan of a 2000 x 2000
    /// grid's cells per plan cost more than a millisecond).
    count: usize,
}

impl SmellArea {
    /// Shadowcast from `goal` over `grid`'s blocked cells.
    ///
    /// Each row's columns are clipped to the grid first (the cells beyond it are walls:
    /// all they can do is end the row, which is done once), and walked by flat index; only
    /// a row's two end columns can lie outside its slopes (the symmetry test). The same
    /// cells as the textbook loop (kept in the tests), for fewer instructions.
    pub fn compute(grid: &Grid, goal: CellId) -> SmellArea {
        let mut visible = vec![false; grid.len()];
        let (gx, gy) = grid.coords(goal);
        let (ox, oy) = (gx as i64, gy as i64);
        let blocked = grid.blocked();
        visible[goal] = grid.is_free(goal);
        let mut count = usize::from(visible[goal]);
        let (cols, rows) = (grid.cols as i64, grid.rows as i64);
        for quadrant in 0..4u8 {
            // Row `depth` of the quadrant: the cell of column `col` is `(x, y)` below; along
            // a row, cells are `stride` apart. `across` is the extent along the row, `along`
            // the one the depth runs in, `o_across` the goal's coordinate along the row.
            let (stride, across, along, o_across, o_along, sign) = match quadrant {
                0 => (1, cols, rows, ox, oy, 1),     // north (y up)
                1 => (1, cols, rows, ox, oy, -1),    // south
                2 => (cols, rows, cols, oy, ox, 1),  // east
                _ => (cols, rows, cols, oy, ox, -1), // west
            };
            let id_of = |depth: i64, col: i64| -> usize {
                let (x, y) = match quadrant {
                    0 => (ox + col, oy + depth),
                    1 => (ox + col, oy - depth),
                    2 => (ox + depth, oy + col),
                    _ => (ox - depth, oy + col),
                };
                (y * cols + x) as usize
            };
            // Columns on the grid: o_across + col in [0, across).
            let (col_lo, col_hi) = (-o_across, across - 1 - o_across);
            // Rows: (depth, start slope, end slope), slopes as fractions (num, den).
            let mut stack: Vec<(i64, Slope, Slope)> = vec![(1, (-1, 1), (1, 1))];
            while let Some((depth, mut start, end)) = stack.pop() {
                let line = o_along + sign * depth;
                if line < 0 || line >= along {
                    // Off the grid: every cell a wall, nothing seen, nothing further.
                    continue;
                }
                // Columns of this row: round_ties_up(depth * start) ..= round_ties_down(depth * end)
                let min_col = round_ties_up(depth * start.0, start.1);
                let max_col = round_ties_down(depth * end.0, end.1);
                let (first, last) = (min_col.max(col_lo), max_col.min(col_hi));
                if first > last {
                    // Every column off the grid.
                    continue;
                }
                // Columns before `first` are walls (off the grid).
                let mut prev: Option<bool> = (min_col < first).then_some(true);
                let mut id = id_of(depth, first);
                for col in first..=last {
                    let is_wall = blocked[id];
                    if !is_wall {
                        let symmetric = (col != min_col || col * start.1 >= depth * start.0)
                            && (col != max_col || col * end.1 <= depth * end.0);
                        if symmetric {
                            // The octants share their edges: count each cell once.
                            count += usize::from(!visible[id]);
                            visible[id] = true;
                        }
                        if prev == Some(true) {
                            // slope(tile) = (2col - 1) / (2depth)
                            start = (2 * col - 1, 2 * depth);
                        }
                    } else if prev == Some(false) {
                        stack.push((depth + 1, start, (2 * col - 1, 2 * depth)));
                    }
                    prev = Some(is_wall);
                    id = id.wrapping_add(stride as usize);
                }
                if max_col > last {
                    // The next column is off the grid: a wall that ends the row.
                    if prev == Some(false) {
                        let col = last + 1;
                        stack.push((depth + 1, start, (2 * col - 1, 2 * depth)));
                    }
                    prev = Some(true);
                }
                if prev == Some(false) {
                    stack.push((depth + 1, start, end));
                }
            }
        }
        SmellArea { visible, count }
    }

    /// Whether a free cell sees the goal on the grid.
    #[inline]
    pub fn contains(&self, id: CellId) -> bool {
        self.visible[id]
    }

    /// Number of smell cells.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether no cell smells the goal (only when the goal cell itself is blocked).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Per cell (row-major, as [`Grid::blocked`]), whether it is a smell cell.
    pub fn cells(&self) -> &[bool] {
        &self.visible
    }

    /// The per-cell flags, without a copy (for the pictures, once the plan is done).
    pub fn into_cells(self) -> Vec<bool> {
        self.visible
    }
}

/// A slope as an exact fraction (numerator, denominator > 0).
type Slope = (i64, i64);

/// floor(n/d + 1/2) for d > 0.
fn round_ties_up(n: i64, d: i64) -> i64 {
    (2 * n + d).div_euclid(2 * d)
}

/// ceil(n/d - 1/2) for d > 0.
fn round_ties_down(n: i64, d: i64) -> i64 {
    -((-2 * n + d).div_euclid(2 * d))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid from rows of text, top row first; '#' is blocked.
    fn grid(rows: &[&str]) -> Grid {
        let h = rows.len();
        let w = rows[0].len();
        let mut blocked = vec![false; w * h];
        for (r, line) in rows.iter().enumerate() {
            for (i, ch) in line.chars().enumerate() {
                blocked[(h - 1 - r) * w + i] = ch == '#';
            }
        }
        Grid::from_blocked(w, h, 1.0, blocked)
    }

    fn render(g: &Grid, s: &SmellArea) -> Vec<String> {
        (0..g.rows)
            .rev()
            .map(|j| {
                (0..g.cols)
                    .map(|i| {
                        let id = g.id(i, j);
                        if g.is_blocked(id) {
                            '#'
                        } else if s.contains(id) {
                            'o'
                        } else {
                            '.'
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// The textbook loop (Albert Ford's symmetric shadowcasting, cell by cell, every
    /// column of every row with its symmetry test): the oracle for [`SmellArea::compute`].
    fn reference(grid: &Grid, goal: CellId) -> Vec<bool> {
        let mut visible = vec![false; grid.len()];
        let (gx, gy) = grid.coords(goal);
        let (ox, oy) = (gx as i64, gy as i64);
        visible[goal] = grid.is_free(goal);
        let (cols, rows) = (grid.cols as i64, grid.rows as i64);
        let wall = |x: i64, y: i64| {
            x < 0
                || y < 0
                || x >= cols
                || y >= rows
                || grid.is_blocked(grid.id(x as usize, y as usize))
        };
        for quadrant in 0..4u8 {
            let transform = |depth: i64, col: i64| match quadrant {
                0 => (ox + col, oy + depth),
                1 => (ox + col, oy - depth),
                2 => (ox + depth, oy + col),
                _ => (ox - depth, oy + col),
            };
            let mut stack: Vec<(i64, Slope, Slope)> = vec![(1, (-1, 1), (1, 1))];
            while let Some((depth, mut start, end)) = stack.pop() {
                if depth > cols.max(rows) + 1 {
                    continue;
                }
                let min_col = round_ties_up(depth * start.0, start.1);
                let max_col = round_ties_down(depth * end.0, end.1);
                let mut prev: Option<bool> = None;
                for col in min_col..=max_col {
                    let (x, y) = transform(depth, col);
                    let is_wall = wall(x, y);
                    let symmetric =
                        col * start.1 >= depth * start.0 && col * end.1 <= depth * end.0;
                    if symmetric && !is_wall {
                        visible[grid.id(x as usize, y as usize)] = true;
                    }
                    if prev == Some(true) && !is_wall {
                        start = (2 * col - 1, 2 * depth);
                    }
                    if prev == Some(false) && is_wall {
                        stack.push((depth + 1, start, (2 * col - 1, 2 * depth)));
                    }
                    prev = Some(is_wall);
                }
                if prev == Some(false) {
                    stack.push((depth + 1, start, end));
                }
            }
        }
        visible
    }

    /// The clipped, flat-index sweep marks exactly the textbook loop's cells: on random
    /// grids of several shapes and densities, from goals in the middle, on the edges and in
    /// the corners (where most rows run off the grid), and the count is the cells marked.
    #[test]
    fn the_clipped_sweep_sees_what_the_textbook_loop_sees() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        let mut differing_shapes = 0;
        for (w, h, share) in [
            (40, 30, 0.1),
            (17, 61, 0.3),
            (64, 64, 0.02),
            (25, 9, 0.5),
            (1, 12, 0.1),
        ] {
            let blocked: Vec<bool> = (0..w * h).map(|_| rng.random_bool(share)).collect();
            let g = Grid::from_blocked(w, h, 1.0, blocked);
            let mut goals = vec![
                0,
                w - 1,
                g.id(0, h - 1),
                g.id(w - 1, h - 1),
                g.id(w / 2, h / 2),
            ];
            goals.extend((0..20).map(|_| rng.random_range(0..g.len())));
            for goal in goals {
                let want = reference(&g, goal);
                let s = SmellArea::compute(&g, goal);
                assert_eq!(s.cells(), &want[..], "{w} x {h}, goal {:?}", g.coords(goal));
                assert_eq!(s.len(), want.iter().filter(|&&v| v).count());
                // Not all-or-nothing: shadows were cast.
                let seen = s.len();
                differing_shapes += usize::from(
                    seen > 1 && seen < g.len() - g.blocked().iter().filter(|&&b| b).count(),
                );
            }
        }
        assert!(differing_shapes > 50, "{differing_shapes}");
    }

    #[test]
    fn rounding_helpers() {
        assert_eq!(round_ties_up(1, 2), 1);
        assert_eq!(round_ties_up(-1, 2), 0);
        assert_eq!(round_ties_down(1, 2), 0);
        assert_eq!(round_ties_down(-1, 2), -1);
        assert_eq!(round_ties_up(3, 1), 3);
        assert_eq!(round_ties_down(-3, 1), -3);
    }

    #[test]
    fn the_count_is_the_cells_marked() {
        // Counted while marking (the octants share their edges); the same as a scan.
        let g = grid(&[
            "..........",
            "..#....#..",
            "....##....",
            ".#........",
            "......#...",
        ]);
        for goal in [g.id(0, 0), g.id(5, 3), g.id(9, 4), g.id(2, 1)] {
            let s = SmellArea::compute(&g, goal);
            assert_eq!(s.len(), s.cells().iter().filter(|&&v| v).count());
        }
    }

    #[test]
    fn open_grid_is_all_smell() {
        let g = grid(&["......", "......", "......"]);
        let s = SmellArea::compute(&g, g.id(5, 1));
        assert_eq!(s.len(), 18);
    }

    #[test]
    fn a_wall_casts_a_shadow_towards_the_nest() {
        // Goal at the right; a wall in the middle hides the cells straight behind it.
        let g = grid(&[
            ".........",
            "....#....",
            "....#....",
            "....#...G",
            "....#....",
            "....#....",
            ".........",
        ]);
        let goal = g.id(8, 3);
        let s = SmellArea::compute(&g, goal);
        let r = render(&g, &s);
        // Right of the wall everything smells the food.
        for line in &r {
            assert!(line[5..].chars().all(|c| c == 'o'), "{r:#?}");
        }
        // Directly behind the wall, at the goal's height, no smell.
        assert_eq!(&r[3][0..4], "....", "{r:#?}");
        // Past the wall's ends the top row sees the goal; further left its line of sight
        // grazes the wall's top cell and is cut.
        assert_eq!(r[0], "....ooooo", "{r:#?}");
        assert_eq!(r[6], "....ooooo", "{r:#?}");
    }

    #[test]
    fn visibility_is_symmetric_with_a_bresenham_like_line() {
        // Every smell cell's centre line to the goal crosses no blocked cell centre region
        // by a coarse check: sample the segment and look at the cells it passes.
        let g = grid(&[
            "..........",
            "..#....#..",
            "......#...",
            "...#......",
            "........#.",
            "..........",
        ]);
        let goal = g.id(0, 0);
        let s = SmellArea::compute(&g, goal);
        for id in 0..g.len() {
            if !s.contains(id) {
                continue;
            }
            let (a, b) = (g.center(goal), g.center(id));
            for k in 1..100 {
                let p = a + (b - a) * (k as f64 / 100.0);
                let c = g.cell_of(p).unwrap();
                // The symmetric algorithm lets lines graze corners; interior passes never
                // go through the middle of a wall.
                if g.is_blocked(c) {
                    let d = (p - g.center(c)).abs();
                    assert!(
                        d.x > 0.2 || d.y > 0.2,
                        "cell {:?} sees through {:?}",
                        g.coords(id),
                        g.coords(c)
                    );
                }
            }
        }
    }
}
