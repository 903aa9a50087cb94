//! A plan's stages, in one place ([`plan`] reads as the list of them). Each stage takes the
//! route so far and appends a typed [`Record`] of what it did; the report is derived from
//! the records ([`PlanReport::derive`]).
//!
//! 1. **set-up**: the [`Problem`] on the grid (the colony's needs its distance field);
//! 2. **search**: the algorithm the settings name ([`GlobalPlanner`]), the colony with its
//!    own rescue (the exact-edge grid A*);
//! 3. **finish** ([`FINISH`]): the colony's shortcut, the taut refinement, the corridor's
//!    and the gaps' second opinions (beyond the paper, issue #11);
//! 4. **ladder**, where nothing was found: the proof, finer grids, the continuous last
//!    resorts ([`super::fallback`], issue #2);
//! 5. **gate**: the exact clearance check every path passes or is replaced (issue #41).

use std::time::Instant;

use crate::grid::Grid;
use crate::math::Vec2;
use crate::world::World;

use super::fallback::{Ladder, Rung};
use super::haco::{self, ColonyOutcome, HacoConfig};
use super::record::{Record, Route};
use super::report::{Query, route as route_of};
use super::search::{self, Found};
use super::{
    Budget, ColonyMemory, GridReport, PlanReport, PlanResult, Problem, Unsolvable, baselines,
    corridor, gaps, refine,
};

/// Everything a plan is asked with: the world, its grid (inflated for the robot), the
/// robot's radius (for the report), the settings and the rasterising time.
pub(crate) struct Context<'a> {
    pub world: &'a World,
    pub grid: &'a Grid,
    pub robot_radius: f64,
    pub config: &'a HacoConfig,
    pub grid_ms: f64,
}

/// The whole plan from `start` to `goal`: stages 1-5 on the context's grid.
pub(crate) fn plan(
    cx: &Context,
    (start, goal): (Vec2, Vec2),
    budget: &Budget,
    memory: Option<&mut Option<ColonyMemory>>,
) -> PlanResult {
    let t0 = Instant::now();
    let mut run = on_grid(cx.world, cx.grid, (start, goal), cx.config, budget, memory);
    if run.route.is_none() && !run.refused {
        ladder(cx, (start, goal), budget, &mut run);
    }
    gate(cx, (start, goal), budget, &mut run);
    let query = Query {
        world: cx.world,
        grid: cx.grid,
        start,
        goal,
        config: cx.config,
        robot_radius: cx.robot_radius,
        grid_ms: cx.grid_ms,
    };
    let report = PlanReport::derive(&query, &run.records, t0.elapsed().as_secs_f64() * 1e3);
    PlanResult {
        report,
        colony: run.colony,
        smell: run.smell,
        records: run.records,
    }
}

/// What the stages on one grid left.
pub(crate) struct GridRun {
    /// The records, in order.
    pub records: Vec<Record>,
    /// The path, where one was found.
    pub route: Option<Route>,
    /// Why not, where none was.
    pub why: String,
    /// The search refused the problem over a limit.
    pub refused: bool,
    /// The colony's run (for pictures and warm memory).
    pub colony: Option<ColonyOutcome>,
    /// The smell area's cells (for pictures).
    pub smell: Option<Vec<bool>>,
    /// The finer grid the ladder found the path on, if it did.
    pub finer: Option<Grid>,
}

/// Stages 1-3 on `grid`.
pub(crate) fn on_grid(
    world: &World,
    grid: &Grid,
    (start, goal): (Vec2, Vec2),
    config: &HacoConfig,
    budget: &Budget,
    memory: Option<&mut Option<ColonyMemory>>,
) -> GridRun {
    let mut searcher = search::for_config(config, memory);
    let set_up = if searcher.needs_field() {
        Problem::with_field
    } else {
        Problem::new
    };
    let mut run = GridRun {
        records: Vec::new(),
        route: None,
        why: String::new(),
        refused: false,
        colony: None,
        smell: None,
        finer: None,
    };
    let problem = match set_up(world, grid, start, goal) {
        Ok(p) => p,
        Err(Unsolvable(why)) => {
            run.records.push(Record::Unsolvable(why.clone()));
            run.why = why;
            return run;
        }
    };
    let searched = searcher.search(&problem, budget);
    run.records.extend(searched.records);
    run.colony = searched.colony;
    match searched.found {
        Found::Route(pts) => {
            let mut finishing = Finishing {
                problem: &problem,
                config,
                budget,
                records: &mut run.records,
                early: None,
            };
            let pts = FINISH
                .iter()
                .filter(|stage| (stage.applies)(config))
                .fold(pts, |pts, stage| (stage.run)(&mut finishing, pts));
            let r = route_of(world, start, goal, pts);
            run.records.push(Record::Route(r.clone()));
            run.route = Some(r);
        }
        Found::Nothing { why, timed_out } => {
            run.records.push(Record::NoRoute {
                why: why.clone(),
                timed_out,
            });
            run.why = why;
        }
        Found::Refused { why, timed_out } => {
            run.records.push(Record::Refused {
                why: why.clone(),
                timed_out,
            });
            run.why = why;
            run.refused = true;
        }
    }
    run.records.push(Record::Queries {
        los: problem.los.queries(),
        casts: problem.los.casts(),
    });
    // The smell area goes to the pictures as it is: on a 2000 x 2000 grid a copy is 4 MB.
    run.smell = problem.into_smell().map(super::SmellArea::into_cells);
    run
}

/// What the finishing stages share: the problem, the settings, the budget, the records.
pub(crate) struct Finishing<'a, 'p> {
    problem: &'a Problem<'p>,
    config: &'a HacoConfig,
    budget: &'a Budget,
    records: &'a mut Vec<Record>,
    /// The corridor's first half ([`corridor::prepare`]), run beside the refinement: it
    /// needs only a bound on the path's length, which the refinement can only shorten.
    early: Option<corridor::Early>,
}

/// A finishing stage: when it applies, and what it does to a found path.
pub(crate) struct Stage {
    /// Whether the settings ask for it.
    pub applies: fn(&HacoConfig) -> bool,
    /// The path after it (shorter, or as it was), its record appended.
    pub run: fn(&mut Finishing, Vec<Vec2>) -> Vec<Vec2>,
}

/// The stages a found path goes through, in order. A new one (a footprint check, a
/// curvature smoother) is one more entry.
pub(crate) const FINISH: [Stage; 4] = [
    // Shortcut (§3.5's path adjusting, once more over the whole path)
    Stage {
        applies: |c| c.algo.is_colony(),
        run: |f, pts| haco::adjust::shortcut(&f.problem.los, &pts),
    },
    // Taut refinement
    Stage {
        applies: |c| c.refines() && c.algo != haco::Algo::Optimal,
        run: refine_stage,
    },
    // The corridor's second opinion
    Stage {
        applies: HacoConfig::compares_corridors,
        run: corridor_stage,
    },
    // The gaps' second opinion
    Stage {
        applies: HacoConfig::compares_corridors,
        run: gaps_stage,
    },
];

/// The taut refinement ([`refine::taut`]); for the colony, with the corridor's first half
/// beside it.
fn refine_stage(f: &mut Finishing, pts: Vec<Vec2>) -> Vec<Vec2> {
    let (problem, budget) = (f.problem, f.budget);
    let corridor = f.config.compares_corridors();
    let loose = crate::path::polyline_length(&pts);
    let ends = (pts[0], pts[pts.len() - 1]);
    let (r, early) = rayon::join(
        || refine::taut_until(&problem.los, &pts, problem.grid.cell, budget),
        || corridor.then(|| corridor::prepare(problem, ends, loose, budget)),
    );
    f.early = early;
    f.records.push(Record::Refined { gain: r.gain });
    r.points
}

/// The length a second opinion must beat, unless the budget is spent or the path is the
/// straight line (within rounding): then no opinion can be shorter.
fn to_beat(pts: &[Vec2], budget: &Budget) -> Option<f64> {
    let mine = crate::path::polyline_length(pts);
    let open = mine > pts[0].distance(pts[pts.len() - 1]) * (1.0 + 1e-5);
    (open && !budget.spent()).then_some(mine)
}

/// The share `theirs` takes off `mine`, where it is shorter.
fn gain(mine: f64, theirs: f64) -> Option<f64> {
    (theirs < mine * (1.0 - 1e-6)).then(|| 1.0 - theirs / mine)
}

/// The corridor Lazy Theta* finds ([`corridor`]), pulled tight, kept where it is shorter.
fn corridor_stage(f: &mut Finishing, pts: Vec<Vec2>) -> Vec<Vec2> {
    let early = f.early.take().unwrap_or(corridor::Early::Later);
    let ends = (pts[0], pts[pts.len() - 1]);
    let Some(mine) = to_beat(&pts, f.budget) else {
        return pts;
    };
    let Some((other, coarser)) = corridor::finish(early, f.problem, ends, mine, f.budget) else {
        return pts;
    };
    let theirs = crate::path::polyline_length(&other);
    let shorter_by = gain(mine, theirs);
    f.records.push(Record::Corridor {
        length: theirs,
        shorter_by,
        coarser,
    });
    if shorter_by.is_some() { other } else { pts }
}

/// The best path through a gap the grid closes ([`gaps`]), kept where it is shorter.
fn gaps_stage(f: &mut Finishing, pts: Vec<Vec2>) -> Vec<Vec2> {
    let Some(mine) = to_beat(&pts, f.budget) else {
        return pts;
    };
    let Some(other) = gaps::through_gaps(f.problem, mine, f.budget) else {
        return pts;
    };
    let theirs = crate::path::polyline_length(&other);
    let shorter_by = gain(mine, theirs);
    f.records.push(Record::Gap {
        length: theirs,
        shorter_by,
    });
    if shorter_by.is_some() { other } else { pts }
}

/// Stage 4, where the grid plan found nothing: the proof, finer grids, the continuous last
/// resorts ([`Ladder`]). A start or goal closer to an obstacle than radius + safety (a
/// robot replanning from where it stands) is no valid place for the disc: no finer grid
/// changes that.
fn ladder(cx: &Context, (start, goal): (Vec2, Vec2), budget: &Budget, run: &mut GridRun) {
    let (world, grid, inflation) = (cx.world, cx.grid, cx.grid.inflation);
    if world.clearance(start) <= inflation || world.clearance(goal) <= inflation {
        return;
    }
    let mut ladder = Ladder::new(world, grid, (start, goal), cx.config);
    let original = std::mem::take(&mut run.why);
    let on_finer = |finer: &Grid, config: &HacoConfig| {
        Some(on_grid(world, finer, (start, goal), config, budget, None))
            .filter(|r| r.route.is_some())
    };
    match ladder.climb_grids(budget, on_finer) {
        Rung::Proven { cell } => {
            let claim = if original.contains("cannot be reached") {
                "and no path of the disc exists at all"
            } else {
                "the goal cannot be reached from the start by any path of the disc"
            };
            run.records.push(Record::Proven {
                cell,
                reason: format!(
                    "{original}; {claim} (radius + safety = {inflation}; proof: on the grid \
                     of cell {cell}, the cells that may hold a clear point do not join start \
                     and goal)"
                ),
            });
        }
        Rung::FinerGrid { cell, finer, found } => {
            let found = *found;
            let superseded = std::mem::take(&mut run.records);
            run.route = found.route;
            run.records.push(Record::FinerGrid {
                from_cell: grid.cell,
                cell,
                grid: GridReport::of(&finer),
                records: found.records,
                superseded,
            });
            run.finer = Some(*finer);
        }
        Rung::Undecided(why) => match ladder.last_resort(budget) {
            // Undecided on every grid: the continuous planners have the last word where
            // they are cheap, the straight segment and a small visibility graph.
            Some((pts, how)) => {
                let r = route_of(world, start, goal, pts);
                run.records.push(Record::LastResort {
                    finest: ladder.finest(),
                    how,
                    route: r.clone(),
                });
                run.route = Some(r);
            }
            None => run.records.push(Record::Undecided {
                reason: format!("{original} (undecided: {why})"),
            }),
        },
    }
}

/// Whether a path of clearance `got` keeps what a plan for `inflation` promises.
fn keeps(world: &World, inflation: f64, got: f64) -> bool {
    if inflation > world.tolerance() {
        got >= inflation - world.tolerance()
    } else {
        got > 0.0
    }
}

/// Stage 5, the last of every plan: the exact gate ([`gate_route`]) on the route found, on
/// the grid it was found on (a finer one after the `finer-grid` fallback).
fn gate(cx: &Context, ends: (Vec2, Vec2), budget: &Budget, run: &mut GridRun) {
    let Some(route) = &run.route else {
        return;
    };
    let on = run.finer.as_ref().unwrap_or(cx.grid);
    let algo = format!("{:?}", cx.config.algo).to_lowercase();
    if let Some(record) = gate_route(cx.world, on, &algo, ends, budget, route) {
        run.route = record.route().cloned();
        run.records.push(record);
    }
}

/// The exact gate (issue #41): the path's clearance, measured exactly (f64 parry distances
/// from every segment to every collider, [`World::path_clearance`]), must be at least
/// radius + safety less the world's tolerance ([`World::tolerance`]); for a point robot
/// without safety, more than 0 (the path must not touch a collider). Every stage before
/// tests its segments exactly, so a path that fails here is a defect of one of them; it is
/// not returned as it is. It is replaced by the exact-edge grid A* path on `grid` (every
/// step passed the exact test), shortcut by the exact line of sight and measured again
/// ([`Record::Repaired`], with by how much the first path failed); where that fails too,
/// [`Record::Rejected`] says why. `None`: the path keeps its clearance.
pub(crate) fn gate_route(
    world: &World,
    grid: &Grid,
    algo: &str,
    (start, goal): (Vec2, Vec2),
    budget: &Budget,
    route: &Route,
) -> Option<Record> {
    let (got, inflation) = (route.clearance, grid.inflation);
    if keeps(world, inflation, got) {
        return None;
    }
    let why = format!(
        "the {algo} path came {got} from an obstacle, under radius + safety = {inflation} \
         (by {:.3e})",
        inflation - got
    );
    let mut timed_out = false;
    let repaired = Problem::new(world, grid, start, goal).ok().and_then(|p| {
        match baselines::exact_grid_path_until(&p, budget) {
            Ok(found) => found.map(|pts| haco::adjust::shortcut(&p.los, &pts)),
            Err(_) => {
                timed_out = true;
                None
            }
        }
    });
    let repaired = repaired
        .map(|pts| route_of(world, start, goal, pts))
        .filter(|r| keeps(world, inflation, r.clearance));
    Some(match repaired {
        Some(route) => Record::Repaired { why, route },
        None => Record::Rejected {
            reason: if timed_out && budget.cancelled() {
                format!(
                    "{why}, and the plan was cancelled before the exact-edge grid A* that replaces it found one"
                )
            } else if timed_out {
                format!("{why}, and the time limit stopped the exact-edge grid A* that replaces it")
            } else {
                format!("{why}, and the exact-edge grid A* found no path that keeps it")
            },
            timed_out,
        },
    })
}
