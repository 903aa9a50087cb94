//! One interface for every search (nav2_core's `GlobalPlanner::createPlan` in spirit): the
//! colony (HACO, PPACO, MPPACO), grid A*, Theta* and the exact optimum each implement
//! [`GlobalPlanner`], and the pipeline ([`super::pipeline`]) calls whichever the settings
//! name. What a search did is returned as typed [`Record`]s, never written into a report.

use crate::math::Vec2;

use super::haco::{self, Algo, Colony, ColonyOutcome, HacoConfig, Pheromone};
use super::record::{ColonyRun, Record};
use super::{Budget, ColonyMemory, Problem, baselines};

/// What a search found.
#[derive(Debug, Clone)]
pub enum Found {
    /// A path, from the start's cell to the goal's (or from start to goal).
    Route(Vec<Vec2>),
    /// Nothing: why, and whether the budget stopped it.
    Nothing {
        /// For the report's `reason`.
        why: String,
        /// The budget ran out.
        timed_out: bool,
    },
    /// It refused the problem over a limit, which says nothing about whether a path exists.
    Refused {
        /// The limit.
        why: String,
        /// The budget was spent when it refused.
        timed_out: bool,
    },
}

/// A search's answer: what it found, what it did, and the colony's run (for pictures).
pub struct Searched {
    /// The path, or why there is none.
    pub found: Found,
    /// What it did, in order.
    pub records: Vec<Record>,
    /// The colony's run; `None` for the grid baselines.
    pub colony: Option<ColonyOutcome>,
}

/// A search over one [`Problem`] within a [`Budget`].
pub trait GlobalPlanner {
    /// The algorithm, as the report's `algo` spells it.
    fn name(&self) -> &'static str;
    /// Whether the problem needs the distance field before the search (the colony's ants
    /// do; the grid searches find an unreachable goal themselves).
    fn needs_field(&self) -> bool {
        false
    }
    /// Search `problem`, stopping when `budget` is spent.
    fn search(&mut self, problem: &Problem, budget: &Budget) -> Searched;
}

/// The search the settings name; `memory` is the colony's pheromone from the last plan
/// (warm replanning, issue #5), which the grid searches ignore.
pub fn for_config<'c>(
    config: &'c HacoConfig,
    memory: Option<&'c mut Option<ColonyMemory>>,
) -> Box<dyn GlobalPlanner + 'c> {
    match config.algo {
        Algo::Astar => Box::new(AStar),
        Algo::Thetastar => Box::new(ThetaStar),
        Algo::Optimal => Box::new(Optimal),
        Algo::Haco | Algo::Ppaco | Algo::Mppaco => Box::new(Haco { config, memory }),
    }
}

/// Grid A* with exact steps (issue #6).
pub struct AStar;

/// Any-angle Theta* (issue #6).
pub struct ThetaStar;

/// The exact Euclidean shortest path over the grown obstacles (issue #6).
pub struct Optimal;

/// A grid search's answer: found or not, nothing else to say.
fn grid_search(name: &str, found: Option<Vec<Vec2>>) -> Searched {
    Searched {
        found: match found {
            Some(pts) => Found::Route(pts),
            None => Found::Nothing {
                why: format!("{name} found no path"),
                timed_out: false,
            },
        },
        records: Vec::new(),
        colony: None,
    }
}

impl GlobalPlanner for AStar {
    fn name(&self) -> &'static str {
        "astar"
    }
    fn search(&mut self, problem: &Problem, _: &Budget) -> Searched {
        grid_search(self.name(), baselines::astar_path(problem))
    }
}

impl GlobalPlanner for ThetaStar {
    fn name(&self) -> &'static str {
        "thetastar"
    }
    fn search(&mut self, problem: &Problem, _: &Budget) -> Searched {
        grid_search(self.name(), baselines::thetastar_path(problem))
    }
}

impl GlobalPlanner for Optimal {
    fn name(&self) -> &'static str {
        "optimal"
    }
    fn search(&mut self, problem: &Problem, budget: &Budget) -> Searched {
        match baselines::optimal_path_until(problem, budget) {
            Ok(found) => {
                let mut s = grid_search(self.name(), found);
                if matches!(s.found, Found::Route(_)) {
                    s.records.push(Record::OptimalBound {
                        inflation: problem.grid.inflation,
                        bound: baselines::optimal_error_bound(),
                    });
                }
                s
            }
            Err(why) => Searched {
                found: Found::Refused {
                    why,
                    timed_out: budget.spent(),
                },
                records: Vec::new(),
                colony: None,
            },
        }
    }
}

/// The colony of the paper (§3.2-3.9, §4), warm from `memory` where it fits the grid, with
/// its own rescue: where no ant finds a path, the exact-edge grid A*, adjusted (issue #2).
pub struct Haco<'c> {
    /// The colony's settings.
    pub config: &'c HacoConfig,
    /// The last plan's pheromone, and where this plan's is left.
    pub memory: Option<&'c mut Option<ColonyMemory>>,
}

impl GlobalPlanner for Haco<'_> {
    fn name(&self) -> &'static str {
        match self.config.algo {
            Algo::Ppaco => "ppaco",
            Algo::Mppaco => "mppaco",
            _ => "haco",
        }
    }

    fn needs_field(&self) -> bool {
        true
    }

    fn search(&mut self, problem: &Problem, budget: &Budget) -> Searched {
        let mut records = vec![Record::SmellArea {
            cells: problem.smell().len(),
        }];
        let (out, warm_started) = self.run_colony(problem, budget);
        records.push(Record::Colony(Box::new(ColonyRun {
            iterations: out.stats.clone(),
            moves_used: out.moves_used,
            area: out.area.clone(),
            time_limited: out.time_limited,
            stagnated: out.stagnated,
            elapsed_ms: out.elapsed_ms,
            warm_started,
            fell_back_to_all8: out.fell_back_to_all8,
            time_limit: self.config.time_limit,
            cancelled: out.time_limited && budget.cancelled(),
            probe_iterations: self.config.probe_iterations,
        })));
        let found = match out.best.clone() {
            Some((pts, _)) => Found::Route(pts),
            None => {
                let (rescued, timed_out) = exact_fallback(problem, budget);
                records.push(Record::ExactFallback {
                    found: rescued.is_some(),
                    timed_out,
                });
                match rescued {
                    Some(pts) => Found::Route(pts),
                    None => Found::Nothing {
                        why: no_path_reason(self.config, problem, &out, (timed_out, budget)),
                        timed_out,
                    },
                }
            }
        };
        Searched {
            found,
            records,
            colony: Some(out),
        }
    }
}

impl Haco<'_> {
    /// The colony's run, warm from the memory where it fits this grid, leaving its
    /// pheromone there for the next plan; and whether it started warm.
    fn run_colony(&mut self, problem: &Problem, budget: &Budget) -> (ColonyOutcome, bool) {
        let grid = problem.grid;
        let mut colony = Colony::new(problem, self.config.clone());
        let mut warm = false;
        if let Some(Some(m)) = self.memory.as_deref_mut()
            && m.blocked.len() == grid.len()
        {
            m.invalidate(grid);
            warm = colony.warm_start(m.pheromone.clone(), m.moves);
        }
        let out = colony.run_within(budget);
        if let Some(memory) = self.memory.as_deref_mut() {
            *memory = Some(ColonyMemory {
                pheromone: std::mem::replace(&mut colony.pheromone, Pheromone::new(0, 1, 1.0)),
                blocked: grid.blocked().to_vec(),
                moves: out.moves_used,
            });
        }
        (out, warm)
    }
}

/// No ant found a path: a user must never get "no path" where one exists, so the grid A*
/// with exact edges runs (within the budget), adjusted (§3.5); past the budget its path is
/// kept unadjusted (every edge of it is exactly clear). The path, and whether the budget
/// stopped the A*.
fn exact_fallback(problem: &Problem, budget: &Budget) -> (Option<Vec<Vec2>>, bool) {
    let Ok(exact) = baselines::exact_grid_path_until(problem, budget) else {
        return (None, true);
    };
    let Some(pts) = exact else {
        return (None, false);
    };
    let cell = problem.grid.cell;
    let best = match haco::adjust::adjust_until(&problem.los, &pts, cell, true, budget) {
        Ok(adjusted) => adjusted.unwrap_or(pts),
        Err(_) => pts,
    };
    (Some(best), false)
}

/// Why the colony and its rescue found nothing.
fn no_path_reason(
    config: &HacoConfig,
    problem: &Problem,
    out: &ColonyOutcome,
    (fallback_timed_out, budget): (bool, &Budget),
) -> String {
    if fallback_timed_out && budget.cancelled() {
        format!(
            "the plan was cancelled before any path was found (the ants found none in {} \
             iterations, and the exact-edge grid A* was stopped)",
            out.stats.len()
        )
    } else if fallback_timed_out {
        format!(
            "the time limit of {} s ran out before any path was found (the ants found \
             none in {} iterations, and the exact-edge grid A* was stopped by the limit)",
            config.time_limit.unwrap_or(0.0),
            out.stats.len()
        )
    } else {
        // The exact-edge A* searched every grid route: the grid joins start and goal
        // only through gaps the robot disc (grown by safety) touches.
        format!(
            "the goal cannot be reached from the start by the robot disc: the grid's only \
             routes squeeze past obstacles closer than radius + safety = {} (the ants \
             searched {} iterations); a smaller cell may find a way",
            problem.grid.inflation,
            out.stats.len()
        )
    }
}
