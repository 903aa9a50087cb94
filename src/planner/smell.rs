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
    pub fn compute(grid: &Grid, goal: CellId) -> SmellArea {
        let mut visible = vec![false; grid.len()];
        let (gx, gy) = grid.coords(goal);
        let (ox, oy) = (gx as i64, gy as i64);
        visible[goal] = grid.is_free(goal);
        let mut count = usize::from(visible[goal]);
        let cols = grid.cols as i64;
        let rows = grid.rows as i64;
        // Opaque: blocked or off the grid.
        let wall = |x: i64, y: i64| -> bool {
            x < 0
                || y < 0
                || x >= cols
                || y >= rows
                || grid.is_blocked(grid.id(x as usize, y as usize))
        };
        for quadrant in 0..4u8 {
            let transform = |depth: i64, col: i64| -> (i64, i64) {
                match quadrant {
                    0 => (ox + col, oy + depth), // north (y up)
                    1 => (ox + col, oy - depth), // south
                    2 => (ox + depth, oy + col), // east
                    _ => (ox - depth, oy + col), // west
                }
            };
            // Rows to scan: (depth, start slope, end slope), slopes as fractions (num, den).
            let mut stack: Vec<(i64, Slope, Slope)> = vec![(1, (-1, 1), (1, 1))];
            while let Some((depth, mut start, end)) = stack.pop() {
                if depth > cols.max(rows) + 1 {
                    continue;
                }
                // Columns of this row: round_ties_up(depth * start) ..= round_ties_down(depth * end)
                let min_col = round_ties_up(depth * start.0, start.1);
                let max_col = round_ties_down(depth * end.0, end.1);
                let mut prev: Option<bool> = None; // Some(is_wall)
                for col in min_col..=max_col {
                    let (x, y) = transform(depth, col);
                    let is_wall = wall(x, y);
                    let symmetric =
                        col * start.1 >= depth * start.0 && col * end.1 <= depth * end.0;
                    if symmetric && !is_wall {
                        let id = grid.id(x as usize, y as usize);
                        // The octants share their edges: count each cell once.
                        count += usize::from(!visible[id]);
                        visible[id] = true;
                    }
                    if prev == Some(true) && !is_wall {
                        // slope(tile) = (2col - 1) / (2depth)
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
                let p = a + (b - a) * (k as f32 / 100.0);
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
