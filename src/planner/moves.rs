//! Grid moves: the eight neighbour directions and the paper's three forward directions.

use crate::named::named_enum;
use serde::Serialize;

use crate::math::Vec2;

/// The grid's eight neighbour directions, by octant (they belong to the grid, whose steps
/// are precomputed by them).
pub use crate::grid::DIRS8;

/// The octile distance of `dx` columns and `dy` rows in cells: the length of the shortest
/// 8-connected route on an open grid (straight steps 1, diagonal ones sqrt 2), the grid
/// searches' heuristic and lower bound.
#[inline]
pub(crate) fn octile(dx: f64, dy: f64) -> f64 {
    dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)
}

named_enum! {
    /// Which cells an ant may step to (paper §3.6, Fig. 6, and the extension beyond it).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "kebab-case")]
    pub enum Moves {
        /// forward3 first; all8 when forward ants find no valid path in the first iterations.
        Auto = "auto",
        /// Left, ahead, right: the 4-neighbour direction nearest the bearing to the goal and the
        /// two perpendicular to it. Ants can follow a wall they meet.
        Forward3 = "forward3",
        /// The 8-neighbour direction nearest the bearing and its two 45-degree neighbours. An
        /// ant dies at a wall that faces it.
        Forward3Diagonal = "forward3-diagonal",
        /// All eight neighbours, with the tabu list and a distance-field heuristic.
        All8 = "all8",
    }
}

impl Moves {
    /// Pheromone values per cell: one per direction an ant can leave the cell by.
    pub fn slots(self) -> usize {
        match self {
            Moves::All8 => 8,
            _ => 3,
        }
    }
}

/// The octant (0..8) nearest to the direction `v`.
pub fn octant(v: Vec2) -> usize {
    let a = v.y.atan2(v.x);
    ((a / std::f64::consts::FRAC_PI_4).round() as i32).rem_euclid(8) as usize
}

/// The 4-neighbour direction (as an octant 0, 2, 4 or 6) nearest to `v`; ties go to x.
pub fn quadrant(v: Vec2) -> usize {
    if v.x.abs() >= v.y.abs() {
        if v.x >= 0.0 { 0 } else { 4 }
    } else if v.y >= 0.0 {
        2
    } else {
        6
    }
}

/// The directions an ant in `cell` may consider, as (pheromone slot, octant) pairs, before
/// blocked and tabu cells are removed. For the forward modes, slot 0 is left, 1 ahead and 2
/// right of the bearing from the cell centre to `goal`. (The colony calls
/// [`directions_for_bearing`] with the bearing it has; this is the tests' way in.)
#[cfg(test)]
pub fn directions(
    moves: Moves,
    grid: &crate::grid::Grid,
    cell: crate::grid::CellId,
    goal: Vec2,
) -> ([(u8, u8); 8], usize) {
    directions_for_bearing(moves, goal - grid.center(cell))
}

/// [`directions`] given the bearing from the cell centre to the goal.
#[inline]
pub fn directions_for_bearing(moves: Moves, bearing: Vec2) -> ([(u8, u8); 8], usize) {
    let mut out = [(0u8, 0u8); 8];
    match moves {
        Moves::Forward3 | Moves::Auto => {
            let ahead = quadrant(bearing);
            out[0] = (0, ((ahead + 2) % 8) as u8);
            out[1] = (1, ahead as u8);
            out[2] = (2, ((ahead + 6) % 8) as u8);
            (out, 3)
        }
        Moves::Forward3Diagonal => {
            let ahead = octant(bearing);
            out[0] = (0, ((ahead + 1) % 8) as u8);
            out[1] = (1, ahead as u8);
            out[2] = (2, ((ahead + 7) % 8) as u8);
            (out, 3)
        }
        Moves::All8 => {
            for (k, o) in out.iter_mut().enumerate() {
                *o = (k as u8, k as u8);
            }
            (out, 8)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;

    #[test]
    fn forward3_is_left_ahead_right_of_the_bearing() {
        let g = Grid::from_blocked(10, 10, 1.0, vec![false; 100]);
        let c = g.id(2, 5);
        // Goal to the east, a bit north: ahead = east, left = north, right = south.
        let (d, n) = directions(Moves::Forward3, &g, c, Vec2::new(9.5, 7.0));
        assert_eq!(n, 3);
        assert_eq!(&d[..3], &[(0, 2), (1, 0), (2, 6)]);
        // Diagonal reading: the goal at 45 degrees gives ahead = NE, left = N, right = E.
        let (d, _) = directions(Moves::Forward3Diagonal, &g, c, Vec2::new(7.5, 10.5));
        assert_eq!(&d[..3], &[(0, 2), (1, 1), (2, 0)]);
    }

    #[test]
    fn diagonal_steps_do_not_cut_corners() {
        let mut b = vec![false; 9];
        b[1] = true; // cell (1, 0)
        let g = Grid::from_blocked(3, 3, 1.0, b);
        let c = g.id(0, 1);
        assert_eq!(g.step(c, 7), None); // to (1, 0): blocked itself
        let c = g.id(0, 0);
        assert_eq!(g.step(c, 1), None); // to (1, 1) past blocked (1, 0)
        assert_eq!(g.step(c, 2), Some(g.id(0, 1)));
        assert_eq!(g.step(c, 4), None); // off the grid
    }
}
