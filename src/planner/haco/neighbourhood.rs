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

use serde::Serialize;

use crate::grid::CellId;
use crate::math::Vec2;
use crate::planner::Problem;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum AreaShape {
    Sector,
    Triangle,
}

#[derive(Debug, Clone, Serialize)]
pub struct NeighbouringArea {
    pub shape: AreaShape,
    /// The nest, A.
    pub apex: Vec2Json,
    /// d: the sector's radius or the triangle's height.
    pub radius: f32,
    /// Direction the area faces (towards the goal), radians.
    pub heading: f32,
    pub opening_deg: f32,
    /// Each ant's starting point (a cell centre, or the start itself).
    pub positions: Vec<Vec2Json>,
    #[serde(skip)]
    pub cells: Vec<CellId>,
}

/// `[x, y]` in JSON.
pub type Vec2Json = [f32; 2];

impl NeighbouringArea {
    pub fn build(p: &Problem, shape: AreaShape, opening_deg: f32, ants: usize) -> Self {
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
            let phi = -half + (2.0 * half) * (k as f32 + 0.5) / ants as f32;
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

/// The farthest usable cell centre along `dir` up to `reach`, else the start's own cell.
fn place(p: &Problem, start: Vec2, dir: Vec2, reach: f32) -> (Vec2, CellId) {
    let mut r = reach;
    while r >= p.grid.cell * 0.5 {
        if let Some(c) = p.grid.cell_of(start + dir * r) {
            let centre = p.grid.center(c);
            if p.grid.is_free(c) && p.field.reachable(c) && p.los.clear(start, centre) {
                return (centre, c);
            }
        }
        r -= p.grid.cell * 0.5;
    }
    (p.grid.center(p.start_cell), p.start_cell)
}
