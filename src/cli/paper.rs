//! `antnav paper`: the paper's experiment, Table 1 and Figs. 8-10.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use antnav::error::{Error, Result};
use antnav::grid::Grid;
use antnav::output::write_atomic;
use antnav::render::{self, Curve, Scene};
use antnav::runs::experiment::{self, CellResult};

#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  antnav paper\n  antnav paper --seeds 30 --out results/paper\n  antnav paper --world worlds/clutter.toml --seeds 5 --out /tmp/clutter\n\nWrites table1.md, table1.json and fig8/fig9/fig10 as SVG and PNG into --out.\n\nExit codes: 0 done, 2 bad input."
)]
pub struct PaperArgs {
    /// The world to run the experiment on [default: worlds/paper.toml, or outside the
    /// repository the copy of it built into antnav].
    #[arg(long, help_heading = "Input")]
    pub world: Option<PathBuf>,
    /// Seeds for every variant: N (1..N), A..B or A..=B (both ends included).
    #[arg(long, default_value = "10", value_parser = super::parse_seed_list, help_heading = "Runs")]
    pub seeds: super::SeedList,
    /// Where the table and the figures go (created if missing).
    #[arg(long, default_value = "paper-out", help_heading = "Output")]
    pub out: PathBuf,
}

pub fn run(args: &PaperArgs) -> Result<()> {
    run_inner(args)
}

fn curve(cells: &[CellResult], row: &str, ants: usize, name: &str) -> Option<Curve> {
    let c = cells
        .iter()
        .find(|c| c.variant.row == row && c.variant.ants == ants)?;
    Some(Curve {
        name: name.to_string(),
        values: c.mean_curve.clone(),
    })
}

/// The paper's world as shipped, for `antnav paper` run outside the repository.
const PAPER_WORLD: &str = include_str!("../../worlds/paper.toml");

/// The world `--world` names, else `worlds/paper.toml` where it exists, else the built-in
/// copy of it (saying so).
fn paper_world(args: &PaperArgs) -> Result<antnav::World> {
    if let Some(w) = &args.world {
        return antnav::maps::load_world(w);
    }
    let shipped = std::path::Path::new("worlds/paper.toml");
    if shipped.exists() {
        return antnav::maps::load_world(shipped);
    }
    errln!(
        "antnav paper: no worlds/paper.toml here: using the copy built into antnav (give \
         --world FILE for another)"
    );
    antnav::World::from_toml(
        PAPER_WORLD,
        Some(std::path::Path::new("paper.toml (built in)")),
    )
}

fn run_inner(args: &PaperArgs) -> Result<()> {
    let world = paper_world(args)?;
    let grid = Grid::from_world(&world);
    std::fs::create_dir_all(&args.out).map_err(|source| Error::Io {
        path: args.out.clone(),
        source,
    })?;
    let seeds: Vec<u64> = args.seeds.to_vec();
    let t = Instant::now();
    errln!(
        "antnav paper: {} variants x {} seeds on {} ...",
        experiment::paper_variants().len(),
        seeds.len(),
        world.spec.name
    );
    let (cells, samples) = experiment::run(&world, &grid, &seeds)?;
    errln!("antnav paper: done in {:.1} s", t.elapsed().as_secs_f64());
    let table = experiment::table(&cells, &world.spec.name, seeds.len());
    outln!("{table}");
    write_atomic(&args.out.join("table1.md"), table.as_bytes())?;
    let json = serde_json::to_string_pretty(&cells)
        .map_err(|e| Error::output(format!("cannot encode the results: {e}")))?;
    write_atomic(&args.out.join("table1.json"), json.as_bytes())?;

    // Fig. 8: the result of one HACO run (N_ant = 10, 5 random, seed 1).
    let idx = cells
        .iter()
        .position(|c| c.variant.row == "HACO" && c.variant.ants == 10)
        .expect("HACO 10 is a variant");
    let sample = &samples[idx];
    let report = &sample.report;
    let mut scene = Scene::new(
        &world,
        format!(
            "Fig. 8 analogue: HACO, 10 ants (5 random), seed 1, length {:.2}",
            report.length.unwrap_or(f64::NAN)
        ),
    );
    scene.grid = Some(&grid);
    scene.path = &report.path.points;
    scene.smell = sample.smell.as_deref();
    if let Some(c) = &sample.colony {
        scene.area = Some(&c.area);
        scene.walks = &c.last_walks;
        scene.best_walk = c.best_walk.as_ref();
    }
    let svg = render::scene_svg(&scene)?;
    render::write_pictures(
        &svg,
        Some(&args.out.join("fig8.svg")),
        Some(&args.out.join("fig8.png")),
    )?;

    let n = seeds.len();
    let fig9: Vec<Curve> = [
        curve(&cells, "PPACO", 5, "1: PPACO, N_ant = 5"),
        curve(&cells, "PPACO", 10, "2: PPACO, N_ant = 10"),
    ]
    .into_iter()
    .flatten()
    .collect();
    let svg = render::convergence_svg(
        &format!("Fig. 9 analogue: convergence of PPACO (mean of {n} seeds)"),
        &fig9,
    )?;
    render::write_pictures(
        &svg,
        Some(&args.out.join("fig9.svg")),
        Some(&args.out.join("fig9.png")),
    )?;
    let fig10: Vec<Curve> = [
        curve(&cells, "HACO", 5, "1: HACO, 3 PPACO + 2 MPPACO ants"),
        curve(&cells, "HACO", 10, "2: HACO, 5 PPACO + 5 MPPACO ants"),
        curve(&cells, "PPACO", 10, "PPACO, N_ant = 10 (for reference)"),
        curve(&cells, "defaults", 10, "antnav defaults, 10 ants"),
    ]
    .into_iter()
    .flatten()
    .collect();
    let svg = render::convergence_svg(
        &format!("Fig. 10 analogue: convergence of HACO (mean of {n} seeds)"),
        &fig10,
    )?;
    render::write_pictures(
        &svg,
        Some(&args.out.join("fig10.svg")),
        Some(&args.out.join("fig10.png")),
    )?;
    errln!(
        "antnav paper: wrote table1.md, table1.json, fig8, fig9, fig10 (.svg, .png) to {}",
        args.out.display()
    );
    Ok(())
}
