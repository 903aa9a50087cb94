//! HACO: the hybrid ant colony of the paper (§3.2-3.9, §4), with PPACO and MPPACO as its two
//! pure cases.
//!
//! Each iteration (§3.9, Steps 3-7): every ant starts at its own point of the neighbouring
//! area (path0), walks cell by cell (path1, [`Colony::walk`]) until it enters the smell area,
//! goes straight to the goal (path2), and is adjusted ([`adjust`]). Invalid ants (Definition 1)
//! are dropped. The valid ones deposit P / L_k on the (cell, direction) pairs they left by, all
//! pheromone evaporates by ρ, and the best adjusted path is kept.
//!
//! PPACO ants choose by pheromone, MPPACO ants (the modified Step 4 of §4) choose at random;
//! HACO mixes K random ants into N.
//!
//! The file in the paper's order: the settings ([`HacoConfig`]) and what a run produces
//! ([`Walk`], [`ColonyOutcome`]); the colony ([`Colony::new`]: τ0, the longest walk, P) and
//! its iterations ([`Colony::run`], §3.9); then one ant's Steps 3-5 (`Ants::ant`: path0 from
//! the neighbouring area of §3.2, the walk of Step 4 with eq. (1) and the choice rule of
//! §3.6, the smell area's path2, the adjusting of §3.5), Step 6 (`update`, eqs. 3-5) and
//! Step 7 (`Convergence`, the best path kept). What only makes it fast (the random ants
//! worked out ahead, the caches, the tabu list's stamps) is in `planner::speed`, called by
//! name.

pub mod adjust;
mod neighbourhood;
mod pheromone;

use crate::named::named_enum;
use std::time::Instant;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

use crate::grid::CellId;
use crate::math::Vec2;
use crate::path::polyline_length;
use crate::planner::moves::{self, Moves};
use crate::planner::speed::ahead::{PHASE_TASKS, PHASE_WINDOW, RandomAnts};
use crate::planner::speed::cache::{Verdicts, WalkCache};
use crate::planner::speed::pow;
use crate::planner::speed::tabu::{TabuList, with_tabu};
use crate::planner::{Budget, Problem};
pub use neighbourhood::{AreaShape, NeighbouringArea};
pub use pheromone::Pheromone;

named_enum! {
    /// Which colony (paper §3.9 and §4).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "lowercase")]
    pub enum Algo {
        /// Pheromone ants and random ants mixed (`--random-ants K` of `--ants N`).
        Haco = "haco",
        /// Every ant follows pheromone.
        Ppaco = "ppaco",
        /// Every ant chooses at random (Step 4 modified).
        Mppaco = "mppaco",
        /// Baseline: 8-connected grid A* on the same inflated grid, no corner cutting, every step
        /// exact-safe.
        Astar = "astar",
        /// Baseline: any-angle Theta* with the same exact line of sight as adjusting.
        Thetastar = "thetastar",
        /// Baseline: the Euclidean shortest path for the disc robot (visibility graph).
        Optimal = "optimal",
    }
}

impl Algo {
    /// Whether this is one of the colony variants (as opposed to a baseline).
    pub fn is_colony(self) -> bool {
        matches!(self, Algo::Haco | Algo::Ppaco | Algo::Mppaco)
    }
}

named_enum! {
    /// How a pheromone ant turns the probabilities of eq. (1) into a choice.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "lowercase")]
    pub enum ChoiceRule {
        /// §3.6: at random when the probabilities are equal, else the most probable direction
        /// (ties among the most probable broken at random).
        Paper = "paper",
        /// Sample a direction with the probabilities of eq. (1).
        Roulette = "roulette",
    }
}

named_enum! {
    /// η of eq. (1).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "kebab-case")]
    pub enum Heuristic {
        /// η = 1, which gives eq. (2): the paper's setting.
        None = "none",
        /// η = 1 / (1 + detour/cell), where detour is how much the step lengthens the shortest
        /// grid route to the goal (from the distance field): 0 for a step on such a route.
        DistanceField = "distance-field",
    }
}

/// Iterations without a shorter best path before the default colony stops: 2 found paths as
/// short as 5 for far fewer instructions, and keeps a second unimproved iteration in hand.
pub const DEFAULT_PATIENCE: usize = 2;

/// Colony settings. `HacoConfig::default()` is antnav's measured default, `paper()` the
/// paper's own.
#[derive(Debug, Clone, Serialize)]
pub struct HacoConfig {
    /// Which colony runs (§3.9, §4), or which grid baseline instead.
    pub algo: Algo,
    /// N_ant.
    pub ants: usize,
    /// Random (MPPACO) ants among them, for HACO.
    pub random_ants: usize,
    /// Iterations to run at most (§3.9); `patience` and `time_limit` may stop the colony
    /// sooner. Under `auto` the forward probe iterations count towards it.
    pub iterations: usize,
    /// Wall-clock budget in seconds. Anytime: the colony stops when it is spent, inside an
    /// iteration if need be (walks look at the clock every few hundred steps), and keeps the
    /// best valid path found so far.
    pub time_limit: Option<f64>,
    /// Beyond the paper: stop once the best length has not improved for this many
    /// iterations after the first valid path (the stagnation stop of ACO practice; `None`
    /// runs every iteration, as the paper does): once converged, further iterations rarely
    /// shorten the best path. The default is [`DEFAULT_PATIENCE`].
    pub patience: Option<usize>,
    /// Beyond the paper (issue #11): pull the final path tight in the exact geometry
    /// ([`crate::planner::refine::taut`]). `None`: on for the colony variants, off for the
    /// grid baselines; `--preset paper` turns it off.
    pub refine: Option<bool>,
    /// Beyond the paper (issue #11): also pull tight the corridor Lazy Theta* finds (on a
    /// coarser grid over 262,144 cells, on the grid itself on smaller grids of shapes where
    /// the route is open) and the best path through a gap the grid closes, and keep the
    /// shortest ([`crate::planner::corridor`], `planner::gaps`). `None`: on
    /// wherever the path is refined; `--preset paper` turns it off.
    pub corridor_candidate: Option<bool>,
    /// Seed of the random source: each ant's generator derives from (seed, iteration, ant), so
    /// a run repeats exactly (unless a time limit stops it).
    pub seed: u64,
    /// Which cells an ant may step to (§3.6); `auto` switches from forward3 to all8 when
    /// forward ants find nothing (see `probe_iterations`).
    pub moves: Moves,
    /// How a pheromone ant turns the probabilities of eq. (1) into a choice.
    pub choice: ChoiceRule,
    /// α and β of eq. (1).
    pub alpha: f64,
    /// β (see [`HacoConfig::alpha`]); all8 ants use at least 2.
    pub beta: f64,
    /// η for the forward moves (the paper: none). all8 always uses the distance field.
    pub heuristic: Heuristic,
    /// ρ of eq. (3): the pheromone left after evaporation.
    pub rho: f64,
    /// Initial τ.
    pub tau0: f64,
    /// P of eq. (5); `None` = the straight distance from start to goal, so that deposits
    /// are of order one whatever the world's units.
    pub deposit: Option<f64>,
    /// Shape of the neighbouring area the ants start in (§3.2).
    pub area: AreaShape,
    /// Opening angle of the neighbouring area, degrees.
    pub opening_deg: f64,
    /// Definition 1 (4): the longest walk, in cells. `None`: 4 x (cols + rows), or three times
    /// the grid distance to the goal if that is more.
    pub max_steps: Option<usize>,
    /// With `moves = auto`: forward iterations without a single valid ant before switching
    /// to all8.
    pub probe_iterations: usize,
    /// Keep every iteration's walks in [`ColonyOutcome::history`] (for the HTML replay's
    /// iteration slider); off by default, since a long maze run's walks are megabytes.
    /// Not a planner setting: it changes what is recorded, never what is found.
    #[serde(skip)]
    pub keep_walks: bool,
}

impl Default for HacoConfig {
    fn default() -> Self {
        HacoConfig {
            algo: Algo::Haco,
            ants: 10,
            random_ants: 5,
            iterations: 40,
            time_limit: None,
            patience: Some(DEFAULT_PATIENCE),
            refine: None,
            corridor_candidate: None,
            seed: 1,
            moves: Moves::Auto,
            choice: ChoiceRule::Paper,
            alpha: 1.0,
            beta: 2.0,
            heuristic: Heuristic::DistanceField,
            rho: 0.9,
            tau0: 1.0,
            deposit: None,
            area: AreaShape::Sector,
            opening_deg: 140.0,
            max_steps: None,
            probe_iterations: 3,
            keep_walks: false,
        }
    }
}

impl HacoConfig {
    /// Exactly the paper's settings (§3.6, §3.8, §4): forward3, its choice rule, η = 1,
    /// ρ = 0.9, 10 ants of which 5 random, 40 iterations, ants on a side of a 140° triangle.
    pub fn paper() -> Self {
        HacoConfig {
            algo: Algo::Haco,
            ants: 10,
            random_ants: 5,
            iterations: 40,
            moves: Moves::Forward3,
            choice: ChoiceRule::Paper,
            alpha: 1.0,
            beta: 1.0,
            heuristic: Heuristic::None,
            rho: 0.9,
            tau0: 1.0,
            area: AreaShape::Triangle,
            opening_deg: 140.0,
            patience: None,
            refine: Some(false),
            corridor_candidate: Some(false),
            ..HacoConfig::default()
        }
    }

    /// Whether the found path is pulled tight ([`HacoConfig::refine`]).
    pub fn refines(&self) -> bool {
        self.refine.unwrap_or(self.algo.is_colony())
    }

    /// Whether a colony's path is compared with the coarse grid's corridor
    /// ([`HacoConfig::corridor_candidate`]).
    pub fn compares_corridors(&self) -> bool {
        self.algo.is_colony() && self.corridor_candidate.unwrap_or(self.refines())
    }

    /// How many of the ants choose at random.
    pub fn random_count(&self) -> usize {
        match self.algo {
            Algo::Haco => self.random_ants.min(self.ants),
            Algo::Mppaco => self.ants,
            _ => 0,
        }
    }
}

/// Why an ant's walk ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WalkEnd {
    /// Entered the smell area at this cell: a valid path (Definition 2).
    Smell(CellId),
    /// Every candidate cell blocked, off the map or already visited (Definition 1, 2-3).
    DeadEnd,
    /// Longer than the maximum (Definition 1, 4).
    TooLong,
    /// Valid walk, but the adjusting step found a raw step the exact disc does not clear.
    Unsafe,
    /// Stopped by the time limit before it ended.
    TimedOut,
}

/// One ant's walk: path1 as cells, with the pheromone slot it left each cell by.
#[derive(Debug, Clone)]
pub struct Walk {
    /// Index k of the ant among the N of its iteration (the last K are the random ones).
    pub ant: usize,
    /// Whether the ant chose at random (an MPPACO ant).
    pub random: bool,
    /// The cells walked, from the ant's start in the neighbouring area to where the walk
    /// ended.
    pub cells: Vec<CellId>,
    /// The pheromone slot each cell was left by, so one fewer than `cells`.
    pub slots: Vec<u8>,
    /// Why the walk ended; only a walk ending in the smell area can be valid.
    pub end: WalkEnd,
    /// The adjusted path and its length, for a valid ant.
    pub adjusted: Option<(Vec<Vec2>, f64)>,
}

/// One line of the convergence convergence.
#[derive(Debug, Clone, Serialize)]
pub struct IterationStats {
    /// Iteration number, from 1.
    pub iteration: usize,
    /// Best adjusted length so far (null before the first valid ant).
    pub best_length: Option<f64>,
    /// This iteration's best.
    pub iteration_best: Option<f64>,
    /// Ants of this iteration with a valid adjusted path (the ones that deposited pheromone).
    pub valid_ants: usize,
    /// Moves the iteration's ants used (all8 once `auto` has fallen back).
    pub moves: Moves,
}

/// What a colony run produced.
#[derive(Debug, Clone)]
pub struct ColonyOutcome {
    /// The shortest adjusted path over all iterations and its length, world units; `None` when
    /// no ant was valid.
    pub best: Option<(Vec<Vec2>, f64)>,
    /// The best ant's raw walk (path0 + path1 + path2 before adjusting).
    pub best_walk: Option<Walk>,
    /// The convergence convergence, one entry per iteration run.
    pub stats: Vec<IterationStats>,
    /// Every ant's walk in the final iteration (for pictures).
    pub last_walks: Vec<Walk>,
    /// Every iteration's walks, in order, when [`HacoConfig::keep_walks`] asked for them
    /// (else empty); the last entry is `last_walks`.
    pub history: Vec<Vec<Walk>>,
    /// Moves the colony ended with (all8 once `auto` has fallen back).
    pub moves_used: Moves,
    /// Whether `auto` switched to all8 because forward ants found no valid path in
    /// `probe_iterations` iterations.
    pub fell_back_to_all8: bool,
    /// The time limit stopped the run (before its iterations or its patience ran out).
    pub time_limited: bool,
    /// The run stopped because the best length stagnated ([`HacoConfig::patience`]).
    pub stagnated: bool,
    /// The neighbouring area the ants started from (§3.2).
    pub area: NeighbouringArea,
    /// Wall time of the run, ms: what `--time-limit` bounds.
    pub elapsed_ms: f64,
}

/// The colony: pheromone, the random source and the scratch space of its ants.
pub struct Colony<'p, 'a> {
    /// The planning query the colony works on.
    pub problem: &'p Problem<'a>,
    /// The settings it runs with.
    pub config: HacoConfig,
    /// τ per (cell, slot), carried over from iteration to iteration (and from plan to plan by
    /// [`ColonyMemory`](crate::planner::ColonyMemory)).
    pub pheromone: Pheromone,
    moves: Moves,
    /// Exact verdict on a smell cell's path2: 0 unknown, 1 clear, 2 blocked. Shared by the
    /// ants of all threads; a verdict is a pure function of the cell, so races are benign.
    smell_verdict: Verdicts,
    max_steps: usize,
    deposit: f64,
    /// Adjusted result per distinct walk: pheromone ants repeat walks once they converge.
    /// Shared by every ant of every thread and filled as soon as a result is known: the
    /// pheromone ants of one iteration often walk the same cells, and a long maze walk
    /// costs tens of thousands of exact tests to adjust. A result is a pure function of the
    /// walk, so which thread computes it first does not change it.
    adjusted_cache: WalkCache<Adjusted>,
}

impl<'p, 'a> Colony<'p, 'a> {
    /// A colony for `problem`: τ0 everywhere, forward3 moves under `auto`, and the longest
    /// walk and the deposit P as `config` says or by default ([`HacoConfig::max_steps`],
    /// [`HacoConfig::deposit`]).
    pub fn new(problem: &'p Problem<'a>, config: HacoConfig) -> Self {
        let moves = match config.moves {
            Moves::Auto => Moves::Forward3,
            m => m,
        };
        let g = problem.grid;
        let to_goal = problem.field().get(problem.start_cell);
        let mut default_steps = 4 * (g.cols + g.rows);
        if to_goal.is_finite() {
            default_steps = default_steps.max((3.0 * to_goal / g.cell) as usize);
        }
        let max_steps = config.max_steps.unwrap_or(default_steps);
        let deposit = config
            .deposit
            .unwrap_or_else(|| problem.start.distance(problem.goal).max(g.cell));
        Colony {
            problem,
            pheromone: Pheromone::new(g.len(), moves.slots(), config.tau0 as f32),
            moves,
            smell_verdict: Verdicts::new(g.len()),
            max_steps,
            deposit,
            adjusted_cache: WalkCache::new(),
            config,
        }
    }

    /// Start from remembered pheromone (warm replanning) instead of τ0 everywhere; `false`
    /// (and τ0) where it does not fit these settings' moves.
    pub fn warm_start(&mut self, pheromone: Pheromone, moves: Moves) -> bool {
        let fits = pheromone.slots() == moves.slots()
            && (self.config.moves == Moves::Auto || self.config.moves == moves);
        if fits {
            self.pheromone = pheromone;
            self.moves = moves;
        }
        fits
    }

    /// The read-only side of the colony that walking ants see.
    fn ants(&self) -> Ants<'_, 'p, 'a> {
        Ants {
            problem: self.problem,
            config: &self.config,
            moves: self.moves,
            max_steps: self.max_steps,
            smell_verdict: &self.smell_verdict,
            budget: &super::budget::UNLIMITED,
            adjusted: &self.adjusted_cache,
        }
    }

    /// Run the iterations (§3.9: repeat Steps 3-7 until the iteration count or the time
    /// limit) and keep the best path; the time limit is the settings' `time_limit`, from now.
    pub fn run(&mut self) -> ColonyOutcome {
        self.run_within(&Budget::seconds(self.config.time_limit))
    }

    /// [`Colony::run`] within `budget` (a plan's: its deadline counts from the plan's start,
    /// and its cancel flag stops the ants too).
    pub fn run_within(&mut self, budget: &Budget) -> ColonyOutcome {
        // The whole run on one of rayon's workers, so that the ants it hands out start
        // there instead of this thread handing work to the pool and sleeping until it is
        // done (a costly handover: BENCHMARKS.md, issue #34).
        if rayon::current_thread_index().is_none() {
            return rayon::scope(|_| self.run_here(budget));
        }
        self.run_here(budget)
    }

    fn run_here(&mut self, budget: &Budget) -> ColonyOutcome {
        let t0 = Instant::now();
        let area = NeighbouringArea::build(
            self.problem,
            self.config.area,
            self.config.opening_deg,
            self.config.ants.max(1),
        );
        let mut convergence = Convergence {
            keep_walks: self.config.keep_walks,
            ..Convergence::default()
        };
        let mut fell_back = false;
        let mut iteration = 0;
        let mut left = self.config.iterations;
        let mut time_limited = false;
        let mut stagnated = false;
        while left > 0 {
            // One phase: iterations with the same moves. Under `auto`, while forward ants
            // have found nothing, a phase ends when they have had their probe iterations.
            let probing = self.config.moves == Moves::Auto
                && self.moves != Moves::All8
                && convergence.best.is_none();
            let len = if probing {
                self.config
                    .probe_iterations
                    .saturating_sub(iteration)
                    .max(1)
                    .min(left)
            } else {
                left
            };
            // At most this many iterations' random ants are laid out at a time, so memory
            // stays small whatever --iterations and --ants say.
            let random = self
                .config
                .random_count()
                .min(self.config.ants.max(1))
                .max(1);
            let len = len.min(PHASE_WINDOW).min((PHASE_TASKS / random).max(1));
            let (ran, stop) = self.phase(&area, iteration + 1, len, &mut convergence, budget);
            iteration += ran;
            left -= ran;
            let time_up = stop == Some(Stop::TimeUp);
            time_limited |= time_up && left > 0;
            stagnated |= stop == Some(Stop::Stagnated) && left > 0;
            // Beyond the paper: forward-only ants die in dead angles. Under `auto`, all8 ants
            // take the rest of the budget once forward ants have shown they find nothing
            // (--iterations counts both).
            if probing && convergence.best.is_none() && iteration >= self.config.probe_iterations {
                self.moves = Moves::All8;
                self.pheromone =
                    Pheromone::new(self.problem.grid.len(), 8, self.config.tau0 as f32);
                fell_back = true;
            }
            if stop.is_some() {
                break;
            }
        }
        ColonyOutcome {
            best: convergence.best,
            best_walk: convergence.best_walk,
            stats: convergence.stats,
            last_walks: convergence.last_walks,
            history: convergence.history,
            moves_used: self.moves,
            fell_back_to_all8: fell_back,
            time_limited,
            stagnated,
            area,
            elapsed_ms: t0.elapsed().as_secs_f64() * 1e3,
        }
    }

    /// Iterations `first .. first + len` with the current moves. Returns how many ran and
    /// whether the time limit or stagnation stopped them.
    ///
    /// The random ants (MPPACO's, §4) never read pheromone, so each one's walk and adjusted
    /// path depend only on (seed, iteration, ant): they are worked out ahead by the other
    /// threads, in iteration order up to the iterations the colony is sure to run, while
    /// this thread runs the pheromone ants iteration by iteration (in parallel: a worker
    /// at that horizon takes some) and takes the random ants' results as it reaches them
    /// (computing any not yet started itself), with [`RandomAnts`]. Results are exactly those
    /// of running the iterations one after the other; it keeps every core busy where
    /// splitting each iteration's ants across threads did not.
    fn phase(
        &mut self,
        area: &NeighbouringArea,
        first: usize,
        len: usize,
        convergence: &mut Convergence,
        budget: &Budget,
    ) -> (usize, Option<Stop>) {
        let n = self.config.ants.max(1);
        let random = self.config.random_count().min(n);
        let ants = Ants {
            problem: self.problem,
            config: &self.config,
            moves: self.moves,
            max_steps: self.max_steps,
            smell_verdict: &self.smell_verdict,
            budget,
            adjusted: &self.adjusted_cache,
        };
        let patience = self.config.patience;
        // The iterations the colony is sure to run from iteration t (of this phase) on: with
        // a patience p, those before the stagnation stop could come (p - since_better after
        // a first valid path, p before one); without, all of the phase.
        let sure_from = |t: usize, convergence: &Convergence| -> usize {
            match patience {
                None => len,
                Some(p) if convergence.best.is_some() => {
                    t + p.max(1).saturating_sub(convergence.since_better).max(1)
                }
                Some(p) => t + p.max(1),
            }
        };
        let ahead = RandomAnts::new(first, len, n - random, random, sure_from(0, convergence));
        let random_ant = |iteration: usize, k: usize| ants.ant(None, area, iteration, k);
        let spent = || ants.past_deadline();
        let pheromone = &mut self.pheromone;
        let deposit = self.deposit;
        let workers = if random > 0 {
            rayon::current_num_threads().saturating_sub(1).max(1)
        } else {
            0
        };
        rayon::scope(|s| {
            ahead.top_up(s, workers, &random_ant, &spent);
            let mut ran = 0;
            let mut stop = None;
            for t in 0..len {
                let iteration = first + t;
                let tau: &Pheromone = pheromone;
                let one = |k: usize| ants.ant(Some(tau), area, iteration, k);
                let mut outs: Vec<Walk> = (0..n - random).into_par_iter().map(one).collect();
                outs.extend((0..random).map(|j| ahead.take(t * random + j, &random_ant)));
                let walks = update(pheromone, deposit, ants.config.rho, outs);
                convergence.iteration(iteration, walks, ants.moves);
                ran += 1;
                if ants.past_deadline() {
                    stop = Some(Stop::TimeUp);
                    break;
                }
                if convergence.best.is_some()
                    && patience.is_some_and(|p| convergence.since_better >= p.max(1))
                {
                    stop = Some(Stop::Stagnated);
                    break;
                }
                ahead.advance(sure_from(t, convergence));
                if workers > 0 {
                    ahead.top_up(s, workers, &random_ant, &spent);
                }
            }
            ahead.stop();
            (ran, stop)
        })
    }

    /// One iteration on its own: walk every ant, adjust the valid ones, update the
    /// pheromone. ([`Colony::run`] runs iterations the same way, with the random ants
    /// worked out ahead.)
    pub fn iterate(&mut self, area: &NeighbouringArea, iteration: usize) -> Vec<Walk> {
        let n = self.config.ants.max(1);
        let ants = self.ants();
        let tau = &self.pheromone;
        let outs: Vec<Walk> = (0..n)
            .into_par_iter()
            .map(|k| ants.ant(Some(tau), area, iteration, k))
            .collect();
        let rho = self.config.rho;
        update(&mut self.pheromone, self.deposit, rho, outs)
    }

    /// path0 + path1 + path2 as one polyline: start, the walk's cell centres, goal.
    pub fn raw_polyline(&self, w: &Walk) -> Vec<Vec2> {
        self.ants().raw_polyline(w)
    }

    /// Step 4 repeated: one ant walks from `from` until it smells the food or dies.
    pub fn walk(&self, ant: usize, from: CellId, random: bool, rng: &mut ChaCha8Rng) -> Walk {
        self.ants()
            .walk(Some(&self.pheromone), ant, from, random, rng)
    }

    /// A pheromone ant's choice among candidates with weights (eq. 1).
    #[cfg(test)]
    fn choose(&self, cand: &[(u8, CellId, f64)], rng: &mut ChaCha8Rng) -> usize {
        self.ants().choose(cand, rng)
    }
}

/// Why a phase ended before its iterations did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stop {
    TimeUp,
    Stagnated,
}

/// What walking ants read: the problem, the settings and the current moves. Pheromone is
/// passed to each walk, for random ants not at all.
struct Ants<'c, 'p, 'a> {
    problem: &'p Problem<'a>,
    config: &'c HacoConfig,
    moves: Moves,
    max_steps: usize,
    smell_verdict: &'c Verdicts,
    /// When the ants must stop (the plan's time limit, or its cancel flag).
    budget: &'c Budget,
    adjusted: &'c WalkCache<Adjusted>,
}

/// An adjusted path and its length, or `None` where the exact disc does not clear a raw step.
type Adjusted = Option<(Vec<Vec2>, f64)>;

/// Walk steps between looks at the clock.
const CLOCK_EVERY: usize = 256;

impl Ants<'_, '_, '_> {
    fn past_deadline(&self) -> bool {
        self.budget.spent()
    }

    /// Steps 3-5 for ant `k` of `iteration`: it sets out from its point of the neighbouring
    /// area (path0, §3.2), walks (path1, Step 4) until it smells the food (path2), and a
    /// valid walk is adjusted (§3.5). Random ants are the last K of N and get no
    /// pheromone: they never read it.
    fn ant(
        &self,
        pheromone: Option<&Pheromone>,
        area: &NeighbouringArea,
        iteration: usize,
        k: usize,
    ) -> Walk {
        let n = self.config.ants.max(1);
        let is_random = k >= n - self.config.random_count().min(n);
        // Past the time limit an ant does not set out: with a huge colony the late ants'
        // first steps (before a walk looks at the clock) would overrun a short limit.
        if self.past_deadline() {
            return Walk {
                ant: k,
                random: is_random,
                cells: vec![area.cells[k]],
                slots: Vec::new(),
                end: WalkEnd::TimedOut,
                adjusted: None,
            };
        }
        let mut rng = ant_rng(self.config.seed, iteration, k);
        let mut w = self.walk(pheromone, k, area.cells[k], is_random, &mut rng);
        if let WalkEnd::Smell(_) = w.end {
            match self.adjust(&w) {
                Ok(Some(r)) => w.adjusted = Some(r),
                Ok(None) => w.end = WalkEnd::Unsafe,
                Err(adjust::TimedOut) => w.end = WalkEnd::TimedOut,
            }
        }
        w
    }

    /// Step 5 (§3.5): a valid walk's adjusted path and its length, `None` where a raw step
    /// is not clear for the exact disc; remembered per walk ([`WalkCache`]), since pheromone
    /// ants repeat walks once they converge.
    fn adjust(&self, w: &Walk) -> Result<Adjusted, adjust::TimedOut> {
        let key = WalkCache::<Adjusted>::key(&w.cells);
        if let Some(known) = self.adjusted.get(key) {
            return Ok(known);
        }
        let raw = self.raw_polyline(w);
        // Every walk step is an exact grid step (`Problem::safe_step`).
        let los = &self.problem.los;
        let cell = self.problem.grid.cell;
        let r = adjust::adjust_until(los, &raw, cell, true, self.budget)?.map(|pts| {
            let len = polyline_length(&pts);
            (pts, len)
        });
        self.adjusted.insert(key, r.clone());
        Ok(r)
    }

    fn raw_polyline(&self, w: &Walk) -> Vec<Vec2> {
        let p = self.problem;
        let mut pts = Vec::with_capacity(w.cells.len() + 2);
        pts.push(p.start);
        pts.extend(w.cells.iter().map(|&c| p.grid.center(c)));
        pts.push(p.goal);
        pts.dedup();
        pts
    }

    /// Step 4 repeated: the ant walks from `from`, each step to a cell of J_k(i) chosen by
    /// eq. (1), never twice to a cell (its tabu list, [`with_tabu`]), until it enters the
    /// smell area where path2 is clear, dies (Definition 1) or runs out of time.
    fn walk(
        &self,
        pheromone: Option<&Pheromone>,
        ant: usize,
        from: CellId,
        random: bool,
        rng: &mut ChaCha8Rng,
    ) -> Walk {
        with_tabu(self.problem.grid.len(), |tabu| {
            self.walk_with(pheromone, ant, from, random, rng, tabu)
        })
    }

    /// [`Ants::walk`] with its tabu list.
    fn walk_with(
        &self,
        pheromone: Option<&Pheromone>,
        ant: usize,
        from: CellId,
        random: bool,
        rng: &mut ChaCha8Rng,
        tabu: &mut TabuList,
    ) -> Walk {
        let p = self.problem;
        let g = p.grid;
        let mut cells = Vec::with_capacity(512);
        cells.push(from);
        let mut slots = Vec::with_capacity(512);
        tabu.insert(from);
        let mut here = from;
        // Beyond the paper: on all8 a uniformly random walk almost never reaches a far goal,
        // so random ants there ignore pheromone but keep the heuristic (roulette on η^β).
        let all8 = self.moves == Moves::All8;
        // The cell's column and row, tracked as the ant moves (no division per step).
        let (ci, cj) = g.coords(from);
        let (mut ci, mut cj) = (ci as i32, cj as i32);
        let end = loop {
            if p.smell().contains(here) && self.smells(here) {
                break WalkEnd::Smell(here);
            }
            if cells.len() > self.max_steps {
                break WalkEnd::TooLong;
            }
            if cells.len().is_multiple_of(CLOCK_EVERY) && self.past_deadline() {
                break WalkEnd::TimedOut;
            }
            let centre =
                g.origin + Vec2::new((ci as f64 + 0.5) * g.cell, (cj as f64 + 0.5) * g.cell);
            let (dirs, nd) = moves::directions_for_bearing(self.moves, p.goal - centre);
            // J_k(i): the directions whose cell is on the map, free and not tabu.
            let mut cand: [(u8, CellId, f64); 8] = [(0, 0, 0.0); 8];
            let mut cand_dir = [0u8; 8];
            let mut nc = 0;
            for &(slot, dir) in &dirs[..nd] {
                if let Some(next) = p.safe_step(here, dir as usize)
                    && !tabu.contains(next)
                {
                    let w = if random && !all8 {
                        1.0
                    } else {
                        self.weight(pheromone, here, slot as usize, dir as usize, next, random)
                    };
                    cand[nc] = (slot, next, w);
                    cand_dir[nc] = dir;
                    nc += 1;
                }
            }
            if nc == 0 {
                break WalkEnd::DeadEnd;
            }
            let pick = if random && !all8 {
                rng.random_range(0..nc)
            } else if random {
                roulette(rng, &cand[..nc])
            } else {
                self.choose(&cand[..nc], rng)
            };
            let (slot, next, _) = cand[pick];
            let (di, dj) = moves::DIRS8[cand_dir[pick] as usize];
            ci += di;
            cj += dj;
            slots.push(slot);
            cells.push(next);
            tabu.insert(next);
            here = next;
        };
        Walk {
            ant,
            random,
            cells,
            slots,
            end,
            adjusted: None,
        }
    }

    /// The numerator of eq. (1): τ^α · η^β (η^β alone when `heuristic_only`).
    fn weight(
        &self,
        pheromone: Option<&Pheromone>,
        here: CellId,
        slot: usize,
        dir: usize,
        next: CellId,
        heuristic_only: bool,
    ) -> f64 {
        let tau = match pheromone {
            Some(p) if !heuristic_only => pow(p.get(here, slot), self.config.alpha),
            _ => 1.0,
        };
        let use_field =
            self.moves == Moves::All8 || self.config.heuristic == Heuristic::DistanceField;
        if !use_field {
            return tau;
        }
        let p = self.problem;
        let (di, dj) = moves::DIRS8[dir];
        let step = if di != 0 && dj != 0 {
            p.grid.cell * std::f64::consts::SQRT_2
        } else {
            p.grid.cell
        };
        let field = p.field();
        let (f_next, f_here) = (field.get(next), field.get(here));
        // Outside the settled part of the field (a walk that strayed far from every short
        // route): a step further out is worth nothing, a step back in is on course.
        let eta = if !f_next.is_finite() {
            if f_here.is_finite() { 0.0 } else { 1.0 }
        } else if !f_here.is_finite() {
            1.0
        } else {
            let detour = (step + f_next - f_here).max(0.0) / p.grid.cell;
            1.0 / (1.0 + detour)
        };
        // all8 needs the heuristic to reach a far goal: at least β = 2 there.
        let beta = if self.moves == Moves::All8 {
            self.config.beta.max(2.0)
        } else {
            self.config.beta
        };
        tau * pow(eta, beta)
    }

    /// A pheromone ant's choice among candidates with weights (eq. 1).
    fn choose(&self, cand: &[(u8, CellId, f64)], rng: &mut ChaCha8Rng) -> usize {
        match self.config.choice {
            ChoiceRule::Paper => {
                let max = cand.iter().map(|c| c.2).fold(f64::MIN, f64::max);
                let tol = max.abs() * 1e-6;
                let mut top = [0usize; 8];
                let mut nt = 0;
                for (i, c) in cand.iter().enumerate() {
                    if c.2 >= max - tol {
                        top[nt] = i;
                        nt += 1;
                    }
                }
                // All equal: at random. Otherwise the most probable (ties at random).
                if nt == 0 {
                    // Only NaN weights: nothing to prefer.
                    rng.random_range(0..cand.len())
                } else if nt == 1 {
                    top[0]
                } else {
                    top[rng.random_range(0..nt)]
                }
            }
            ChoiceRule::Roulette => roulette(rng, cand),
        }
    }

    /// The exact verdict on a smell cell: is the straight path2 to the goal clear?
    fn smells(&self, cell: CellId) -> bool {
        let p = self.problem;
        self.smell_verdict
            .get_or(cell, || p.los.clear(p.grid.center(cell), p.goal))
    }
}

/// Step 6, eq. (3): τ ← ρτ + Δτ, Δτ from eqs. (4)-(5) over the valid ants only.
fn update(pheromone: &mut Pheromone, deposit: f64, rho: f64, walks: Vec<Walk>) -> Vec<Walk> {
    pheromone.evaporate(rho as f32);
    for w in &walks {
        if let Some((_, len)) = &w.adjusted {
            let amount = deposit / (*len).max(1e-6);
            for (c, s) in w.cells.iter().zip(&w.slots) {
                pheromone.deposit(*c, *s as usize, amount);
            }
        }
    }
    walks
}

/// Step 7: the best adjusted path so far and the convergence record, one line per
/// iteration ([`IterationStats`]), with how long the best has not improved (for
/// [`HacoConfig::patience`]).
#[derive(Default)]
struct Convergence {
    /// Iterations since the best length last improved.
    since_better: usize,
    best: Option<(Vec<Vec2>, f64)>,
    best_walk: Option<Walk>,
    stats: Vec<IterationStats>,
    last_walks: Vec<Walk>,
    /// Every iteration's walks, when kept.
    keep_walks: bool,
    history: Vec<Vec<Walk>>,
}

impl Convergence {
    /// Keep the iteration's best adjusted path if it beats the best so far, and log it.
    fn iteration(&mut self, iteration: usize, walks: Vec<Walk>, moves: Moves) {
        let it_best = walks
            .iter()
            .filter_map(|w| w.adjusted.as_ref().map(|a| (w, a.1)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        self.since_better += 1;
        if let Some((w, len)) = it_best
            && self.best.as_ref().is_none_or(|(_, b)| len < *b)
        {
            // Gains below a part in a million are rounding, not progress.
            if self
                .best
                .as_ref()
                .is_none_or(|(_, b)| len < *b * (1.0 - 1e-6))
            {
                self.since_better = 0;
            }
            self.best = w.adjusted.clone();
            self.best_walk = Some(w.clone());
        }
        self.stats.push(IterationStats {
            iteration,
            best_length: self.best.as_ref().map(|b| b.1),
            iteration_best: it_best.map(|b| b.1),
            valid_ants: walks.iter().filter(|w| w.adjusted.is_some()).count(),
            moves,
        });
        if self.keep_walks {
            self.history.push(walks.clone());
        }
        self.last_walks = walks;
    }
}

/// SplitMix64: spreads (seed, iteration, ant) into independent generator seeds.
fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// The generator of one ant in one iteration.
fn ant_rng(seed: u64, iteration: usize, ant: usize) -> ChaCha8Rng {
    let k = splitmix(((iteration as u64) << 32) ^ ant as u64);
    ChaCha8Rng::seed_from_u64(splitmix(seed ^ k))
}

/// Sample an index with probability proportional to the candidates' weights.
fn roulette(rng: &mut ChaCha8Rng, cand: &[(u8, CellId, f64)]) -> usize {
    let total: f64 = cand.iter().map(|c| c.2).sum();
    if !(total.is_finite() && total > 0.0) {
        return rng.random_range(0..cand.len());
    }
    let mut x = rng.random::<f64>() * total;
    for (i, c) in cand.iter().enumerate() {
        x -= c.2;
        if x <= 0.0 {
            return i;
        }
    }
    cand.len() - 1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::planner::Problem;
    use crate::world::{Shape, World, WorldSpec};

    fn wall_world() -> World {
        World::new(
            WorldSpec::new("wall", 120.0, 80.0)
                .with_cell(2.0)
                .with_start(Vec2::new(10.0, 40.0))
                .with_goal(Vec2::new(110.0, 40.0))
                .with_robot(2.0, 1.0)
                .with_obstacle(
                    "wall",
                    Shape::Rectangle {
                        center: Vec2::new(60.0, 40.0),
                        size: Vec2::new(6.0, 50.0),
                        angle_deg: 0.0,
                    },
                ),
        )
        .unwrap()
    }

    #[test]
    fn forward3_ants_follow_the_wall_and_find_a_path() {
        let w = wall_world();
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let mut c = Colony::new(&p, HacoConfig::paper());
        let out = c.run();
        let (pts, len) = out.best.expect("a path round the wall");
        assert_eq!(pts[0], w.spec.start);
        assert_eq!(*pts.last().unwrap(), w.spec.goal);
        assert!(w.path_hit(&pts, 3.0).is_none());
        // Round a 50-high wall: at least the taut path over a corner, at most 30% more.
        let taut = 2.0 * (47.0f64).hypot(28.0);
        assert!(len >= taut * 0.99 && len < taut * 1.3, "{len} vs {taut}");
        assert_eq!(out.stats.len(), 40);
        assert!(!out.fell_back_to_all8);
    }

    #[test]
    fn same_seed_same_result_other_seed_other_walks() {
        let w = wall_world();
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let run = |seed| {
            let mut c = Colony::new(
                &p,
                HacoConfig {
                    seed,
                    ..HacoConfig::default()
                },
            );
            let o = c.run();
            (
                o.best.unwrap(),
                o.last_walks
                    .iter()
                    .map(|w| w.cells.clone())
                    .collect::<Vec<_>>(),
            )
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7).1, run(8).1);
    }

    #[test]
    fn the_update_applies_eqs_3_to_5_over_valid_ants_only() {
        // Eq. (3): τ ← ρτ + Σ_k Δτ_k; eqs. (4)-(5): Δτ_k = P / L_k on the (cell, direction)
        // pairs ant k left by, for valid ants only. P = 10, ρ = 0.9, τ0 = 1.
        let walk = |cells: Vec<CellId>, slots: Vec<u8>, len: Option<f64>| Walk {
            ant: 0,
            random: false,
            end: if len.is_some() {
                WalkEnd::Smell(*cells.last().unwrap())
            } else {
                WalkEnd::DeadEnd
            },
            adjusted: len.map(|l| (vec![Vec2::ZERO, Vec2::new(l, 0.0)], l)),
            cells,
            slots,
        };
        let mut tau = Pheromone::new(10, 3, 1.0);
        let walks = update(
            &mut tau,
            10.0,
            0.9,
            vec![
                walk(vec![3, 4], vec![1, 0], Some(100.0)),
                walk(vec![3], vec![1], Some(200.0)),
                walk(vec![5, 6], vec![2, 2], None),
            ],
        );
        assert_eq!(walks.len(), 3);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-6;
        assert!(
            close(tau.get(3, 1), 0.9 + 10.0 / 100.0 + 10.0 / 200.0),
            "{}",
            tau.get(3, 1)
        );
        assert!(close(tau.get(4, 0), 0.9 + 10.0 / 100.0));
        // The invalid ant deposits nothing; untouched pairs only evaporate.
        assert!(close(tau.get(5, 2), 0.9) && close(tau.get(6, 2), 0.9));
        assert!(close(tau.get(3, 0), 0.9) && close(tau.get(4, 1), 0.9));
    }

    #[test]
    fn random_ants_worked_out_ahead_change_nothing() {
        // `run` computes random ants ahead on other threads; the result must be that of
        // plain iterations one after the other, whatever the number of threads.
        let w = wall_world();
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let config = HacoConfig {
            iterations: 12,
            ..HacoConfig::paper()
        };
        let summary = |o: &ColonyOutcome| {
            (
                o.best.clone().unwrap(),
                o.stats
                    .iter()
                    .map(|s| (s.iteration_best, s.valid_ants))
                    .collect::<Vec<_>>(),
                o.last_walks
                    .iter()
                    .map(|w| (w.cells.clone(), w.end))
                    .collect::<Vec<_>>(),
            )
        };
        let in_pool = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| summary(&Colony::new(&p, config.clone()).run()))
        };
        let one = in_pool(1);
        assert_eq!(one, in_pool(3));
        // The same iterations, one at a time.
        let mut c = Colony::new(&p, config.clone());
        let area = NeighbouringArea::build(&p, config.area, config.opening_deg, config.ants);
        let mut convergence = Convergence::default();
        for it in 1..=config.iterations {
            let walks = c.iterate(&area, it);
            // Fresh adjusted results are remembered: every walk that reached the smell area
            // has its entry in the shared cache.
            for w in walks.iter().filter(|w| matches!(w.end, WalkEnd::Smell(_))) {
                assert!(c.adjusted_cache.contains(&w.cells));
            }
            convergence.iteration(it, walks, Moves::Forward3);
        }
        assert_eq!(one.0, convergence.best.clone().unwrap());
        assert_eq!(
            one.1,
            convergence
                .stats
                .iter()
                .map(|s| (s.iteration_best, s.valid_ants))
                .collect::<Vec<_>>()
        );
        let last: Vec<_> = convergence
            .last_walks
            .iter()
            .map(|w| (w.cells.clone(), w.end))
            .collect();
        assert_eq!(one.2, last);
        // Half the ants are random ones, and some of them found a way.
        assert!(
            one.2.len() == 10 && convergence.last_walks.iter().filter(|w| w.random).count() == 5
        );
    }

    #[test]
    fn diagonal_reading_dies_at_a_facing_wall_where_forward3_follows_it() {
        // From the middle of a wall's face, the goal straight behind it.
        let w = wall_world();
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let at_wall = g.cell_of(Vec2::new(53.0, 41.0)).unwrap();
        assert!(g.is_free(at_wall) && g.is_blocked(g.offset(at_wall, 1, 0).unwrap()));
        for (moves, survives) in [(Moves::Forward3Diagonal, false), (Moves::Forward3, true)] {
            let c = Colony::new(
                &p,
                HacoConfig {
                    moves,
                    ..HacoConfig::paper()
                },
            );
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            let ends: Vec<WalkEnd> = (0..20)
                .map(|k| c.walk(k, at_wall, true, &mut rng).end)
                .collect();
            let valid = ends
                .iter()
                .filter(|e| matches!(e, WalkEnd::Smell(_)))
                .count();
            if survives {
                assert!(valid > 0, "{moves:?}: {ends:?}");
            } else {
                assert_eq!(valid, 0, "{moves:?}: {ends:?}");
                assert!(ends.iter().all(|e| *e == WalkEnd::DeadEnd));
            }
        }
    }

    #[test]
    fn paper_rule_picks_the_strongest_pheromone() {
        let w = wall_world();
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let c = Colony::new(&p, HacoConfig::paper());
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let cand = [(0u8, 0usize, 1.0), (1, 1, 3.0), (2, 2, 1.0)];
        for _ in 0..20 {
            assert_eq!(c.choose(&cand, &mut rng), 1);
        }
        // All equal: every direction comes up.
        let eq = [(0u8, 0usize, 1.0), (1, 1, 1.0), (2, 2, 1.0)];
        let mut seen = [false; 3];
        for _ in 0..100 {
            seen[c.choose(&eq, &mut rng)] = true;
        }
        assert_eq!(seen, [true; 3]);
    }
}
