//! `antnav bench`: planners side by side on worlds and benchmark maps (issue #6).

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;

use crate::error::Result;
use crate::grid::Grid;
use crate::maps::{self, InputKind};
use crate::math::Vec2;
use crate::planner::haco::Algo;
use crate::planner::{HacoConfig, Planner};
use crate::world::World;

/// One row of `bench --json`: a (map, pair, algorithm, seed).
#[derive(Debug, Clone, Serialize)]
pub struct BenchRow {
    /// The input as given on the command line.
    pub map: String,
    /// Index of the start/goal pair among the map's, from 0.
    pub pair: usize,
    /// The algorithm in lowercase (`haco`, `astar`, ...).
    pub algo: String,
    /// The colony's seed, one of `--seeds`; 0 for the grid baselines, which run once.
    pub seed: u64,
    /// Start as `[x, y]`, world units (a .scen cell's centre).
    pub start: [f64; 2],
    /// Goal as `[x, y]`, world units.
    pub goal: [f64; 2],
    /// Whether a path was found.
    pub found: bool,
    /// The planner refused the pair over a limit (`optimal`'s visibility graph): no claim
    /// about a path, and not counted as a failure in the success rate.
    pub refused: bool,
    /// Length of the path found, world units; null when none was.
    pub length: Option<f64>,
    /// The .scen file's octile optimum, else null.
    pub optimal: Option<f64>,
    /// The exact Euclidean optimum (the `optimal` algorithm) of this pair, if computed.
    pub exact: Option<f64>,
    /// Wall time of the plan, ms, on the map's grid rasterised beforehand (once per map, not
    /// counted).
    pub plan_ms: f64,
}

/// What to run.
#[derive(Debug, Clone)]
pub struct BenchSpec {
    /// Worlds and maps to run, in any format [`maps`] reads.
    pub inputs: Vec<PathBuf>,
    /// A Moving AI .scen file of start/goal pairs (`--scen`); without it a .map file picks up
    /// `<map>.scen` beside it, if there is one.
    pub scen: Option<PathBuf>,
    /// Planners to run on every pair.
    pub algos: Vec<Algo>,
    /// The colony variants' seeds; the grid baselines run once per pair.
    pub seeds: Vec<u64>,
    /// Keep only the first this many pairs (not applied to `random_pairs`).
    pub pairs: Option<usize>,
    /// Colony settings every plan starts from; `algo` and `seed` are set per plan.
    pub config: HacoConfig,
    /// Robot radius for every input instead of its own (`--radius`), world units.
    pub radius: Option<f64>,
    /// Safety margin for every input instead of its own (`--safety`), world units.
    pub safety: Option<f64>,
    /// Grid cell for every input instead of its own (`--cell`), world units.
    pub cell: Option<f64>,
    /// Start and goal for inputs without a .scen file (a point, or a cell of each input).
    pub start: Option<maps::Endpoint>,
    /// The goal of that pair; `None` keeps each input's own.
    pub goal: Option<maps::Endpoint>,
    /// Draw this many random start/goal pairs instead (free, connected cells at least
    /// `min_distance` apart, as Nav2's planner benchmark does), seeded by `pair_seed`.
    pub random_pairs: Option<usize>,
    /// Least straight-line distance between a random pair's start and goal, world units.
    pub min_distance: f64,
    /// Seed of the random pairs.
    pub pair_seed: u64,
    /// Only the .scen pairs of this bucket.
    pub bucket: Option<Bucket>,
    /// Plans run at once. 1 (the default) times each plan on a quiet machine: a colony
    /// uses the other cores itself, and plans running side by side slow each other down
    /// unevenly (an A* next to a colony measured 2-7x its time alone).
    pub jobs: usize,
}

/// Which bucket of a Moving AI scenario file to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bucket {
    /// The highest bucket number: the longest pairs, the hard cases.
    Longest,
    /// The bucket of this number, as the .scen file numbers them.
    Number(u32),
}

impl std::str::FromStr for Bucket {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        if s == "longest" {
            return Ok(Bucket::Longest);
        }
        s.parse::<u32>()
            .map(Bucket::Number)
            .map_err(|_| format!("expected a bucket number or `longest`, got {s:?}"))
    }
}

/// Random start/goal pairs on free cells of one connected region, `min_distance` apart,
/// each end keeping the grid's inflation (the radius + safety of the robot it was grown
/// for, not necessarily the world file's) from every obstacle.
pub fn random_pairs(
    world: &World,
    grid: &Grid,
    n: usize,
    min_distance: f64,
    seed: u64,
) -> Vec<(Vec2, Vec2)> {
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};
    // Connected regions of the grid (the same steps the planners take).
    let mut region = vec![u32::MAX; grid.len()];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for c in 0..grid.len() {
        if grid.is_blocked(c) || region[c] != u32::MAX {
            continue;
        }
        region[c] = next;
        stack.push(c);
        while let Some(x) = stack.pop() {
            for d in 0..8 {
                if let Some(y) = grid.step(x, d)
                    && region[y] == u32::MAX
                {
                    region[y] = next;
                    stack.push(y);
                }
            }
        }
        next += 1;
    }
    let free: Vec<usize> = (0..grid.len()).filter(|&c| grid.is_free(c)).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    let mut tries = 0;
    while out.len() < n && tries < 100 * n.max(1) && !free.is_empty() {
        tries += 1;
        let a = free[rng.random_range(0..free.len())];
        let b = free[rng.random_range(0..free.len())];
        let (pa, pb) = (grid.center(a), grid.center(b));
        if region[a] == region[b]
            && pa.distance(pb) >= min_distance
            && world
                .check_endpoint_for(pa, "start", grid.inflation)
                .is_ok()
            && world.check_endpoint_for(pb, "goal", grid.inflation).is_ok()
        {
            out.push((pa, pb));
        }
    }
    out
}

fn algo_name(a: Algo) -> String {
    format!("{a:?}").to_lowercase()
}

/// Start/goal pairs of an input: from a .scen file (given, or `<map>.scen` beside a .map),
/// else the world's own.
fn pairs_for(
    input: &Path,
    world: &World,
    grid: &Grid,
    spec: &BenchSpec,
) -> Result<Vec<(Vec2, Vec2, Option<f64>)>> {
    let scen = spec.scen.clone().or_else(|| {
        let p = PathBuf::from(format!("{}.scen", input.display()));
        (maps::kind_of(input) == InputKind::MovingAi && p.is_file()).then_some(p)
    });
    if let Some(n) = spec.random_pairs {
        return Ok(
            random_pairs(world, grid, n, spec.min_distance, spec.pair_seed)
                .into_iter()
                .map(|(a, b)| (a, b, None))
                .collect(),
        );
    }
    let mut out = match scen {
        Some(s) => {
            let rows = world.spec.height / world.spec.cell;
            let r = world.spec.cell;
            let o = world.origin;
            let mut scen = maps::read_scen(&s)?;
            let want = match spec.bucket {
                Some(Bucket::Longest) => scen.iter().map(|p| p.bucket).max(),
                Some(Bucket::Number(b)) => Some(b),
                None => None,
            };
            if let Some(b) = want {
                scen.retain(|p| p.bucket == b);
            }
            let cols = world.spec.width / world.spec.cell;
            for p in &scen {
                for (what, (x, y)) in [("start", p.start), ("goal", p.goal)] {
                    if x as f64 >= cols || y as f64 >= rows {
                        return Err(crate::error::Error::Input {
                            file: Some(s.clone()),
                            location: Some(crate::error::Location {
                                line: p.line,
                                column: 1,
                            }),
                            what: format!(
                                "{what} ({x}, {y}) is outside the map of {cols} x {rows} cells"
                            ),
                        });
                    }
                }
            }
            scen.into_iter()
                .map(|p| {
                    let c = |(x, y): (usize, usize)| {
                        o + Vec2::new((x as f64 + 0.5) * r, (rows - 1.0 - y as f64 + 0.5) * r)
                    };
                    (c(p.start), c(p.goal), Some(p.optimal))
                })
                .collect()
        }
        None => vec![(world.spec.start, world.spec.goal, None)],
    };
    if let Some(n) = spec.pairs {
        out.truncate(n);
    }
    Ok(out)
}

/// Run the benchmark: every input x pair x algorithm (x seed for the colonies).
pub fn run(spec: &BenchSpec) -> Result<Vec<BenchRow>> {
    run_with_progress(spec, &|_, _, _| {})
}

/// [`run`], telling `progress(input, plans done, plans of this input)` after each plan (a
/// large map's bench runs for minutes: a terminal shows how far it is).
pub fn run_with_progress(
    spec: &BenchSpec,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<Vec<BenchRow>> {
    let mut rows = Vec::new();
    for input in &spec.inputs {
        let mut world = maps::load_world_checking(input, false, false)?;
        // Cells name the map's own cells, before --cell changes the planning cell.
        let (start, goal) = maps::Endpoint::resolve_pair(spec.start, spec.goal, &world, input)?;
        // The flags' robot as a value (checked before the cell, as the flags always were);
        // the world's `[robot]` table stays the file's.
        let robot = world
            .spec
            .robot
            .overridden(spec.radius, spec.safety)
            .map_err(|e| e.in_file(input))?;
        if let Some(c) = spec.cell {
            world.set_cell(c).map_err(|e| e.in_file(input))?;
        }
        if let Some(s) = start {
            world.spec.start = s;
        }
        if let Some(g) = goal {
            world.spec.goal = g;
        }
        // One grid, grown for the flags' robot, shared by every plan.
        let grid = Grid::for_robot(&world, &robot);
        let pairs = pairs_for(input, &world, &grid, spec)?;
        let name = input.to_string_lossy().into_owned();
        let mut jobs: Vec<(usize, Algo, u64)> = Vec::new();
        for k in 0..pairs.len() {
            for &a in &spec.algos {
                if a.is_colony() {
                    jobs.extend(spec.seeds.iter().map(|&s| (k, a, s)));
                } else {
                    jobs.push((k, a, 0));
                }
            }
        }
        let done = std::sync::atomic::AtomicUsize::new(0);
        progress(&name, 0, jobs.len());
        let one = |&(k, algo, seed): &(usize, Algo, u64)| -> Result<BenchRow> {
            let (s, g, optimal) = pairs[k];
            let config = HacoConfig {
                algo,
                seed: seed.max(1),
                ..spec.config.clone()
            };
            let r = Planner::on_grid_for(&world, robot.clone(), &grid, config)?
                .run(s, g)
                .report;
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(&name, d, jobs.len());
            Ok(BenchRow {
                map: name.clone(),
                pair: k,
                algo: algo_name(algo),
                seed,
                start: [s.x, s.y],
                goal: [g.x, g.y],
                found: r.found,
                refused: r.refused,
                length: r.length,
                optimal,
                exact: None,
                plan_ms: r.search_ms,
            })
        };
        let out: Result<Vec<BenchRow>> = if spec.jobs <= 1 {
            jobs.iter().map(one).collect()
        } else {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(spec.jobs)
                .build()
                .map_err(|e| crate::error::Error::input(format!("--jobs: {e}")))?;
            pool.install(|| jobs.par_iter().map(one).collect())
        };
        let mut out = out?;
        // Fill in the exact optimum of each pair where it was computed.
        let exact: Vec<Option<f64>> = (0..pairs.len())
            .map(|k| {
                out.iter()
                    .find(|r| r.pair == k && r.algo == "optimal")
                    .and_then(|r| r.length)
            })
            .collect();
        for r in &mut out {
            r.exact = exact[r.pair];
        }
        rows.extend(out);
    }
    Ok(rows)
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

fn p95(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let rank = ((0.95 * v.len() as f64).ceil() as usize).clamp(1, v.len());
    Some(v[rank - 1])
}

/// The Markdown table: per map and algorithm.
pub fn table(rows: &[BenchRow]) -> String {
    let f = |x: Option<f64>, d: usize| x.map_or("-".to_string(), |v| format!("{v:.d$}"));
    let mut out = String::from(
        "| map | algo | runs | success | mean length | best / worst | / exact optimum | / .scen optimum | plan ms median | p95 |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut keys: Vec<(String, String)> = rows
        .iter()
        .map(|r| (r.map.clone(), r.algo.clone()))
        .collect();
    keys.dedup();
    let mut seen = std::collections::HashSet::new();
    for (map, algo) in keys {
        if !seen.insert((map.clone(), algo.clone())) {
            continue;
        }
        let rs: Vec<&BenchRow> = rows
            .iter()
            .filter(|r| r.map == map && r.algo == algo)
            .collect();
        let found: Vec<&BenchRow> = rs.iter().copied().filter(|r| r.found).collect();
        let lens: Vec<f64> = found.iter().filter_map(|r| r.length).collect();
        let mean = (!lens.is_empty()).then(|| lens.iter().sum::<f64>() / lens.len() as f64);
        let best = lens.iter().copied().reduce(f64::min);
        let worst = lens.iter().copied().reduce(f64::max);
        let ratio = |get: &dyn Fn(&BenchRow) -> Option<f64>| {
            let v: Vec<f64> = found
                .iter()
                .filter_map(|r| Some(r.length? / get(r)?))
                .collect();
            (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
        };
        let exact = ratio(&|r| r.exact);
        let scen = ratio(&|r| r.optimal);
        let mut ms: Vec<f64> = rs.iter().map(|r| r.plan_ms).collect();
        // Refused pairs are no failures: the success rate is over the pairs planned.
        let refused = rs.iter().filter(|r| r.refused).count();
        let success = if refused == rs.len() {
            "refused".to_string()
        } else if refused > 0 {
            format!(
                "{:.0} % ({refused} refused)",
                100.0 * found.len() as f64 / (rs.len() - refused) as f64
            )
        } else {
            format!(
                "{:.0} %",
                100.0 * found.len() as f64 / rs.len().max(1) as f64
            )
        };
        out.push_str(&format!(
            "| {map} | {algo} | {} | {success} | {} | {} / {} | {} | {} | {} | {} |\n",
            rs.len(),
            f(mean, 2),
            f(best, 2),
            f(worst, 2),
            f(exact, 4),
            f(scen, 4),
            f(median(&mut ms), 2),
            f(p95(&mut ms), 2),
        ));
    }
    out
}
