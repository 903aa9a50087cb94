//! The paper's experiment (§4, Figs. 8-10, Table 1): PPACO against HACO with 5 and 10 ants,
//! 40 iterations, over several seeds, plus antnav's defaults as a third row.

use rayon::prelude::*;
use serde::Serialize;

use crate::grid::Grid;
use crate::planner::haco::{Algo, IterationStats};
use crate::planner::{HacoConfig, PlanResult, Planner};
use crate::world::World;

/// One cell of Table 1: a variant at one colony size.
#[derive(Debug, Clone, Serialize)]
pub struct Variant {
    /// Row: "PPACO", "HACO" or "defaults".
    pub row: String,
    /// Column: N_ant.
    pub ants: usize,
    /// How many of them choose at random (MPPACO ants): 0 for PPACO.
    pub random_ants: usize,
    /// How the variant is built, for the record.
    pub config: HacoConfig,
}

/// A variant's results over the seeds.
#[derive(Debug, Clone, Serialize)]
pub struct CellResult {
    /// The variant run.
    pub variant: Variant,
    /// The seeds it ran with, in the order of `lengths`.
    pub seeds: Vec<u64>,
    /// Final length per seed (null where no path was found).
    pub lengths: Vec<Option<f64>>,
    /// Mean of the lengths found, world units; null when no seed found a path.
    pub mean: Option<f64>,
    /// Shortest length found, world units.
    pub best: Option<f64>,
    /// Longest length found, world units.
    pub worst: Option<f64>,
    /// Mean over seeds of the first iteration that reached the run's final best length.
    pub mean_convergence_iteration: Option<f64>,
    /// Mean over seeds of the best length so far, per iteration (Figs. 9-10).
    pub mean_curve: Vec<Option<f64>>,
    /// Mean wall time of a plan, ms (the seeds run in parallel, so they share the cores).
    pub mean_plan_ms: f64,
}

/// The variants of Table 1: PPACO and HACO (3 + 2 and 5 + 5 random ants) with the paper's
/// settings, and antnav's defaults with 5 and 10 ants (2 and 5 of them random).
pub fn paper_variants() -> Vec<Variant> {
    let mut v = Vec::new();
    for (ants, random) in [(5, 2), (10, 5)] {
        let ppaco = HacoConfig {
            algo: Algo::Ppaco,
            ants,
            random_ants: 0,
            ..HacoConfig::paper()
        };
        v.push(Variant {
            row: "PPACO".into(),
            ants,
            random_ants: 0,
            config: ppaco,
        });
        let haco = HacoConfig {
            algo: Algo::Haco,
            ants,
            random_ants: random,
            ..HacoConfig::paper()
        };
        v.push(Variant {
            row: "HACO".into(),
            ants,
            random_ants: random,
            config: haco,
        });
        let defaults = HacoConfig {
            ants,
            random_ants: random,
            ..HacoConfig::default()
        };
        v.push(Variant {
            row: "defaults".into(),
            ants,
            random_ants: random,
            config: defaults,
        });
    }
    v
}

/// The iteration (1-based) at which the final best length was first reached.
pub fn convergence_iteration(stats: &[IterationStats]) -> Option<usize> {
    let last = stats.last()?.best_length?;
    stats
        .iter()
        .find(|s| s.best_length == Some(last))
        .map(|s| s.iteration)
}

/// Run every variant over `seeds` (in parallel); also returns one full plan per variant
/// (the first seed's), for pictures.
pub fn run(
    world: &World,
    grid: &Grid,
    seeds: &[u64],
) -> crate::error::Result<(Vec<CellResult>, Vec<PlanResult>)> {
    let variants = paper_variants();
    let (s, g) = (world.spec.start, world.spec.goal);
    let mut cells = Vec::new();
    let mut samples = Vec::new();
    for v in variants {
        let runs: Vec<PlanResult> = seeds
            .par_iter()
            .map(|&seed| {
                let config = HacoConfig {
                    seed,
                    ..v.config.clone()
                };
                Ok(Planner::on_grid(world, grid, config)?.run(s, g))
            })
            .collect::<crate::error::Result<_>>()?;
        let lengths: Vec<Option<f64>> = runs.iter().map(|r| r.report.length).collect();
        let found: Vec<f64> = lengths.iter().flatten().copied().collect();
        let mean = (!found.is_empty()).then(|| found.iter().sum::<f64>() / found.len() as f64);
        let best = found.iter().copied().reduce(f64::min);
        let worst = found.iter().copied().reduce(f64::max);
        let conv: Vec<usize> = runs
            .iter()
            .filter_map(|r| convergence_iteration(&r.report.iterations))
            .collect();
        let mean_conv =
            (!conv.is_empty()).then(|| conv.iter().sum::<usize>() as f64 / conv.len() as f64);
        let n_it = runs
            .iter()
            .map(|r| r.report.iterations.len())
            .max()
            .unwrap_or(0);
        let mean_curve = (0..n_it)
            .map(|i| {
                let vals: Vec<f64> = runs
                    .iter()
                    .filter_map(|r| r.report.iterations.get(i).and_then(|s| s.best_length))
                    .collect();
                // Only once every seed has a path, so the mean is over the same runs.
                (vals.len() == runs.len() && !vals.is_empty())
                    .then(|| vals.iter().sum::<f64>() / vals.len() as f64)
            })
            .collect();
        let mean_plan_ms =
            runs.iter().map(|r| r.report.plan_ms).sum::<f64>() / runs.len().max(1) as f64;
        cells.push(CellResult {
            variant: v,
            seeds: seeds.to_vec(),
            lengths,
            mean,
            best,
            worst,
            mean_convergence_iteration: mean_conv,
            mean_curve,
            mean_plan_ms,
        });
        samples.push(runs.into_iter().next().expect("at least one seed"));
    }
    Ok((cells, samples))
}

/// Table 1 in the paper's layout, with mean / best length and mean iterations to
/// convergence per cell, and the paper's own figures for comparison.
pub fn table(cells: &[CellResult], world: &str, seeds: usize) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "Table 1  Comparison between PPACO and HACO ({world}, 40 iterations, {seeds} seeds)\n\n"
    ));
    out.push_str("| Algorithm | N_ant = 5: mean / best (conv. it.) | N_ant = 10: mean / best (conv. it.) |\n");
    out.push_str("|---|---|---|\n");
    let fmt = |c: Option<&CellResult>| match c {
        Some(c) => match (c.mean, c.best) {
            (Some(m), Some(b)) => format!(
                "{m:.1} / {b:.1} ({})",
                c.mean_convergence_iteration
                    .map(|x| format!("{x:.1}"))
                    .unwrap_or_else(|| "-".into())
            ),
            _ => "no path".into(),
        },
        None => "-".into(),
    };
    for row in ["PPACO", "HACO", "defaults"] {
        let find = |n| {
            cells
                .iter()
                .find(|c| c.variant.row == row && c.variant.ants == n)
        };
        let name = match row {
            "HACO" => "HACO (3+2, 5+5 random)",
            "defaults" => "antnav defaults (2, 5 random)",
            r => r,
        };
        out.push_str(&format!(
            "| {name} | {} | {} |\n",
            fmt(find(5)),
            fmt(find(10))
        ));
    }
    out.push_str(
        "\nThe paper's Table 1 (its own map): PPACO 482 / 476, HACO 472 / 472 (N_ant = 5 / 10).\n",
    );
    let mean_of = |row: &str, n: usize| {
        cells
            .iter()
            .find(|c| c.variant.row == row && c.variant.ants == n)
            .and_then(|c| c.mean)
    };
    for n in [5, 10] {
        if let (Some(p), Some(h)) = (mean_of("PPACO", n), mean_of("HACO", n)) {
            let verdict = if h < p - 1e-3 {
                "HACO is shorter, as in the paper"
            } else if h > p + 1e-3 {
                "HACO is longer: the paper's claim does not hold here"
            } else {
                "no difference"
            };
            out.push_str(&format!(
                "N_ant = {n}: HACO mean {h:.2} vs PPACO {p:.2} ({:+.2} %): {verdict}.\n",
                100.0 * (h - p) / p
            ));
        }
    }
    out
}
