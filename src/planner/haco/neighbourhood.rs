//! The neighbouring area (paper §3.2, Fig. 2): where each ant starts.
//!
//! "Find the shortest distance d towards food from nest to barriers, and then build the sector
//! or triangular region towards food with the shortest distance as the radius or triangle's
//! height." d is the start's clearance minus radius + safety, so every point within d of the
//! start is safe for the robot. The experiment (§4) places the ants "simply on a side of
//! triangle area": here ant k of N sits at the k-th of N evenly spaced angles across the
//! opening, on the arc of the sector or on the far side of the triangle, snapped to its cell
//! centre. A position whose cell is blocked or whose segment from the start (path0) is not
//! clear is pulled towards the start until it is.

use crate::named::named_enum;
use serde::Serialize;

use crate::grid::CellId;
use crate::math::Vec2;
use crate::planner::Problem;

named_enum! {
    /// Shape of the neighbouring area (§3.2, Fig. 2).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "lowercase")]
    pub enum AreaShape {
        /// A circular sector of radius d: the ants sit on its arc.
        Sector = "sector",
        /// An isosceles triangle of height d: the ants sit on its far side, as in the paper's
        /// experiment (§4).
        Triangle = "triangle",
    }
}

/// The neighbouring area of a start and each ant's starting point in it (`neighbouring_area`
/// in the plan report).
#[derive(Debug, Clone, Serialize)]
pub struct NeighbouringArea {
    /// Sector or triangle.
    pub shape: AreaShape,
    /// The nest, A.
    pub apex: Vec2Json,
    /// d: the sector's radius or the triangle's height.
    pub radius: f64,
    /// Direction the area faces (towards the goal), radians.
    pub heading: f64,
    /// Opening angle at the apex, degrees.
    pub opening_deg: f64,
    /// Each ant's starting point (a cell centre, or the start itself).
    pub positions: Vec<Vec2Json>,
    /// Each ant's starting cell, in the order of `positions` (not in the JSON).
    #[serde(skip)]
    pub cells: Vec<CellId>,
}

/// `[x, y]` in JSON.
pub type Vec2Json = [f64; 2];

impl NeighbouringArea {
    /// Lay out `ants` starting points over the area of `shape` and `opening_deg` at `p`'s
    /// start, facing its goal (see the module doc).
    pub fn build(p: &Problem, shape: AreaShape, opening_deg: f64, ants: usize) -> Self {
        let start = p.start;
        let to_goal = p.goal - start;
        let heading = to_goal.y.atan2(to_goal.x);
        let d = (p.world.clearance(start) - p.grid.inflation)
            .min(to_goal.length())
            .max(0.0);
        let half = opening_deg.to_radians() / 2.0;
        let mut positions = Vec::with_capacity(ants);
        let mut cells = Vec::with_capacity(ants);
        for k in 0..ants {
            let phi = -half + (2.0 * half) * (k as f64 + 0.5) / ants as f64;
            let reach = match shape {
                AreaShape::Sector => d,
                // On the far side of an isosceles triangle of height d.
                AreaShape::Triangle => d / phi.cos().max(0.2),
            };
            let dir = Vec2::new((heading + phi).cos(), (heading + phi).sin());
            let (pos, cell) = place(p, start, dir, reach);
            positions.push([pos.x, pos.y]);
            cells.push(cell);
        }
        NeighbouringArea {
            shape,
            apex: [start.x, start.y],
            radius: d,
            heading,
            opening_deg,
            positions,
            cells,
        }
    }
}

/// The farthest usable cell centre along `dir` up to `reach`, else the start's own cell:
/// a free cell whose path0 (the segment from the start) the robot clears. Such a cell is in
/// the start's component, so it needs no look at the distance field, which is only known
/// within a few cells of the shortest route (`FIELD_MARGIN_CELLS`): asking it dropped the
/// arc's outer positions, which the paper's neighbouring area (§3.3) keeps.
fn place(p: &Problem, start: Vec2, dir: Vec2, reach: f64) -> (Vec2, CellId) {
    let mut r = reach;
    while r >= p.grid.cell * 0.5 {
        if let Some(c) = p.grid.cell_of(start + dir * r) {
            let centre = p.grid.center(c);
            if p.grid.is_free(c) && p.los.clear(start, centre) {
                return (centre, c);
            }
        }
        r -= p.grid.cell * 0.5;
    }
    (p.grid.center(p.start_cell), p.start_cell)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::world::{Shape, World, WorldSpec};

    /// Start at (20, 30); a pillar of radius 5 at (20, 50) is the nearest barrier:
    /// clearance 15, minus inflation 2 gives d = 13.
    fn world() -> World {
        World::new(
            WorldSpec::new("na", 100.0, 60.0)
                .with_start(Vec2::new(20.0, 30.0))
                .with_goal(Vec2::new(90.0, 30.0))
                .with_robot(1.5, 0.5)
                .with_shapes([Shape::Circle {
                    center: Vec2::new(20.0, 50.0),
                    radius: 5.0,
                }]),
        )
        .unwrap()
    }

    #[test]
    fn sector_radius_is_the_grown_clearance_and_ants_face_the_goal() {
        let w = world();
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let a = NeighbouringArea::build(&p, AreaShape::Sector, 140.0, 7);
        assert!((a.radius - 13.0).abs() < 1e-3, "{}", a.radius);
        assert!(a.heading.abs() < 1e-6);
        assert_eq!(a.positions.len(), 7);
        let start = w.spec.start;
        let mut distinct = a.cells.clone();
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), 7, "every ant has its own cell");
        for (pos, &c) in a.positions.iter().zip(&a.cells) {
            let v = Vec2::new(pos[0], pos[1]) - start;
            // On the arc (within a cell's snapping), inside the 140 degree opening.
            assert!((v.length() - 13.0).abs() <= 0.75, "{pos:?}");
            assert!(v.y.atan2(v.x).abs() <= 70f64.to_radians() + 0.08, "{pos:?}");
            assert!(g.is_free(c));
            // path0 is safe for the robot.
            assert!(w.segment_clear(start, Vec2::new(pos[0], pos[1]), 2.0));
        }
        // The middle ant heads straight for the goal.
        assert_eq!(a.positions[3], [33.5, 30.5]);
    }

    #[test]
    fn triangle_puts_ants_on_its_far_side() {
        let w = world();
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let a = NeighbouringArea::build(&p, AreaShape::Triangle, 140.0, 5);
        // Far side at x = 20 + 13 where nothing is in the way; snapped to cell centres.
        for pos in &a.positions {
            if pos[1] < 40.0 {
                assert!((pos[0] - 33.5).abs() <= 0.5, "{pos:?}");
            }
        }
    }
}
