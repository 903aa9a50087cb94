//! The fallback ladder (beyond the paper, issue #2): a user must never get "no path" where a
//! path exists.
//!
//! On one grid the colony has two fallbacks of its own: `all8` ants when the paper's forward
//! ants find nothing, and the exact-edge grid A* when no ant does. When even that finds
//! nothing, the grid may have missed a gap the disc fits through (or joined start and goal
//! only through gaps it does not), so [`Ladder`] climbs, rung by rung, until one answers:
//!
//! 1. **the proof**: the outer approximation of the free space ([`Grid::may_connect`]) does
//!    not join start and goal, so no path of the disc exists at any resolution;
//! 2. **a finer grid**: the whole plan again on a grid of half the cell, at most
//!    [`MAX_REFINEMENTS`] times and never over [`MAX_REFINED_CELLS`] cells (then the proof
//!    is tried on it first);
//! 3. **the continuous planners**: the straight segment, then a visibility graph of at most
//!    [`FALLBACK_VISIBILITY_VERTICES`] corners, exact edges both.
//!
//! Whatever is left is "undecided": no path was found and none is proven impossible.

use serde::Serialize;

use super::{Budget, HacoConfig, LineOfSight, baselines};
use crate::grid::Grid;
use crate::math::Vec2;
use crate::world::World;

/// Finer grids the ladder tries, each halving the cell ...
pub(crate) const MAX_REFINEMENTS: usize = 2;
/// ... and none with more cells than this (memory and time stay bounded on large maps).
pub(crate) const MAX_REFINED_CELLS: usize = 4_000_000;
/// The visibility graph is the last resort only up to this many corners (a traced outline
/// of 300 corners was over the 1,000 allowed at first and its gap went unfound; 8,000 until
/// the graph's lazy search of session 12, which plans a 2000 x 2000 Nav2 map's 57,000
/// corners for a 0.2 m disc in about 3 s, and a 512 x 512 maze's in 0.2 s).
pub(crate) const FALLBACK_VISIBILITY_VERTICES: usize = 50_000;

/// What found the path when the colony's own search on the world's grid did not: the
/// report's `fallback` key (`null` when nothing had to).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Fallback {
    /// The paper's forward ants found no valid path; ants with all eight moves did.
    #[serde(rename = "all8")]
    All8,
    /// No ant found a valid path; the exact-edge grid A*'s path, adjusted, is the answer.
    #[serde(rename = "astar")]
    Astar,
    /// Nothing on the world's grid; the plan on a finer grid found a path.
    #[serde(rename = "finer-grid")]
    FinerGrid,
    /// Nothing on any grid; the straight segment or the visibility graph over the grown
    /// obstacles found one.
    #[serde(rename = "visibility-graph")]
    VisibilityGraph,
}

impl std::fmt::Display for Fallback {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Fallback::All8 => "all8",
            Fallback::Astar => "astar",
            Fallback::FinerGrid => "finer-grid",
            Fallback::VisibilityGraph => "visibility-graph",
        })
    }
}

/// Where the grids of the ladder left a plan; `R` is what a plan on a finer grid found.
pub(super) enum Rung<R> {
    /// No path of the disc exists: the grid of `cell` proves it.
    Proven {
        /// The cell of the grid whose outer approximation separates start and goal.
        cell: f64,
    },
    /// The plan on a finer grid of `cell` found a path.
    FinerGrid {
        /// That grid's cell.
        cell: f64,
        /// That grid.
        finer: Box<Grid>,
        /// What that plan found.
        found: Box<R>,
    },
    /// No grid found a route and none proves there is none: why the grids stopped.
    Undecided(String),
}

/// The climb after the world's grid found no route: the grids tried so far.
pub(super) struct Ladder<'a> {
    world: &'a World,
    grid: &'a Grid,
    start: Vec2,
    goal: Vec2,
    config: &'a HacoConfig,
    /// The cells of the finer grids planned on, in order.
    tried: Vec<f64>,
}

impl<'a> Ladder<'a> {
    /// The ladder for a plan of `config` on `grid` that found nothing.
    pub fn new(
        world: &'a World,
        grid: &'a Grid,
        (start, goal): (Vec2, Vec2),
        config: &'a HacoConfig,
    ) -> Self {
        Ladder {
            world,
            grid,
            start,
            goal,
            config,
            tried: Vec::new(),
        }
    }

    /// The cell of the finest grid planned on (the world's own if none finer was).
    pub fn finest(&self) -> f64 {
        self.tried.last().copied().unwrap_or(self.grid.cell)
    }

    /// Rungs 1 and 2: the proof on each grid, then a finer one, until a proof, a path, or
    /// a limit (refinements, cells, time; the grid baselines take no finer grid). `plan`
    /// is the whole plan on one grid with the given settings: what it finds, if anything
    /// (the pipeline's stages 1-3; the ladder knows nothing of them).
    pub fn climb_grids<R>(
        &mut self,
        budget: &Budget,
        mut plan: impl FnMut(&Grid, &HacoConfig) -> Option<R>,
    ) -> Rung<R> {
        let mut finer: Option<Grid> = None;
        loop {
            let g = finer.as_ref().unwrap_or(self.grid);
            if !g.may_connect(self.start, self.goal) {
                return Rung::Proven { cell: g.cell };
            }
            let cell = g.cell / 2.0;
            let spec = &self.world.spec;
            let cells = (spec.width / cell).ceil() * (spec.height / cell).ceil();
            if !self.config.algo.is_colony()
                || self.tried.len() == MAX_REFINEMENTS
                || cells > MAX_REFINED_CELLS as f64
            {
                return Rung::Undecided(if self.tried.is_empty() {
                    "a path through gaps narrower than the cell may exist".to_string()
                } else {
                    let cells: Vec<String> = self.tried.iter().map(f64::to_string).collect();
                    format!(
                        "finer grids of cell {} found no route either",
                        cells.join(", ")
                    )
                });
            }
            let remaining = budget.remaining_s();
            if budget.spent() {
                let by = if budget.cancelled() {
                    "the plan was cancelled"
                } else {
                    "the time limit stopped the search"
                };
                return Rung::Undecided(format!("{by} before a finer grid of cell {cell}"));
            }
            let refined = self.grid.resampled(self.world, cell);
            self.tried.push(cell);
            // The settings as the finer plan's notes name them: the time left.
            let limited = HacoConfig {
                time_limit: remaining.map(|r| r.max(1e-3)),
                ..self.config.clone()
            };
            if let Some(found) = plan(&refined, &limited) {
                return Rung::FinerGrid {
                    cell,
                    finer: Box::new(refined),
                    found: Box::new(found),
                };
            }
            finer = Some(refined);
        }
    }

    /// Rung 3, for a colony plan with time left: the straight segment if it is clear, else
    /// a path through a visibility graph of at most [`FALLBACK_VISIBILITY_VERTICES`]
    /// corners, with how it was found.
    pub fn last_resort(&self, budget: &Budget) -> Option<(Vec<Vec2>, &'static str)> {
        if !self.config.algo.is_colony() || budget.spent() {
            return None;
        }
        let los = LineOfSight::new(self.world, self.grid);
        if los.clear(self.start, self.goal) {
            return Some((
                vec![self.start, self.goal],
                "the straight segment from start to goal is clear",
            ));
        }
        let ends = (self.start, self.goal);
        baselines::visibility_graph_path_within(&los, ends, FALLBACK_VISIBILITY_VERTICES, budget)
            .ok()
            .flatten()
            .map(|pts| {
                (
                    pts,
                    "the visibility graph over the grown obstacles found this path",
                )
            })
    }
}
