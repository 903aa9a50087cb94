//! `antnav bench`.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;

use super::plan::PlanFlags;
use antnav::error::{Error, Result};
use antnav::planner::Algo;
use antnav::runs::bench::{self, BenchSpec};

#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  antnav bench worlds/paper.toml worlds/clutter.toml\n  antnav bench tests/data/arena.map --algos astar,thetastar,haco --pairs 20\n  antnav bench map.yaml --start 1,1 --goal 90,90 --algos haco,astar --json > rows.json\n  antnav bench nav2_map.yaml --random-pairs 100 --min-distance 3 --algos haco,astar\n\n  antnav bench maze512-2-0.map --bucket longest --algos haco,astar,thetastar --seeds 3\n\nA .map file picks up MAP.scen beside it; --scen names one.\n\nExit codes: 0 done, 2 bad input."
)]
pub struct BenchArgs {
    /// Worlds or maps (TOML, Moving AI .map, ROS .yaml, ACO .txt).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// A Moving AI .scen file with start/goal pairs and octile optima.
    #[arg(long, help_heading = "Input")]
    pub scen: Option<PathBuf>,
    /// Only the first N pairs of the .scen file.
    #[arg(long, help_heading = "Input")]
    pub pairs: Option<usize>,
    /// Draw N random start/goal pairs (free, connected, --min-distance apart) instead.
    #[arg(long, value_name = "N", help_heading = "Input")]
    pub random_pairs: Option<usize>,
    /// Least distance between a random pair's start and goal.
    #[arg(long, default_value_t = 3.0, help_heading = "Input")]
    pub min_distance: f64,
    /// Seed of the random pairs.
    #[arg(long, default_value_t = 1, help_heading = "Input")]
    pub pair_seed: u64,
    /// Only the .scen pairs of bucket B (`longest`: the highest bucket, the longest pairs).
    #[arg(long, value_name = "B", help_heading = "Input")]
    pub bucket: Option<bench::Bucket>,
    /// Comma-separated: haco, ppaco, mppaco, astar, thetastar, optimal.
    /// [default: haco,astar,thetastar,optimal; --algo X alone: X]
    #[arg(
        long,
        value_delimiter = ',',
        value_parser = super::named::<Algo>(),
        conflicts_with = "algo",
        help_heading = "Planner"
    )]
    pub algos: Option<Vec<Algo>>,
    #[command(flatten)]
    pub flags: PlanFlags,
    /// Seeds for the colony variants: N (1..N), A..B or A..=B (both ends included).
    #[arg(long, default_value = "5", value_parser = super::parse_seed_list, help_heading = "Runs")]
    pub seeds: super::SeedList,
    /// Plans run at once [default: 1, so that each plan is timed alone; a colony uses
    /// the other cores itself].
    #[arg(long, default_value_t = 1, value_name = "N", help_heading = "Runs")]
    pub jobs: usize,
    /// One JSON document with `results` instead of the table.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
}

pub fn run(args: &BenchArgs) -> Result<()> {
    let robot = args.flags.settings().robot;
    if robot.footprint.is_some() {
        // Refused, not ignored: the bench's tables are the disc's.
        return Err(Error::input(
            "--footprint: `antnav bench` measures round robots only (give --radius); plan, \
             simulate, batch and validate take a footprint",
        ));
    }
    let spec = BenchSpec {
        inputs: args.inputs.clone(),
        scen: args.scen.clone(),
        // `--algo X` is `--algos X`: one of the two, never one ignored.
        algos: match (&args.algos, args.flags.settings().planner.algo) {
            (Some(a), _) => a.clone(),
            (None, Some(a)) => vec![a],
            (None, None) => vec![Algo::Haco, Algo::Astar, Algo::Thetastar, Algo::Optimal],
        },
        seeds: args.seeds.to_vec(),
        pairs: args.pairs,
        config: args.flags.config()?,
        radius: robot.radius,
        safety: robot.safety,
        cell: robot.cell,
        start: args.flags.start_endpoint(),
        goal: args.flags.goal_endpoint(),
        random_pairs: args.random_pairs,
        min_distance: args.min_distance,
        pair_seed: args.pair_seed,
        bucket: args.bucket,
        jobs: args.jobs,
    };
    // Progress on a terminal only: pipes and logs get the table alone.
    let bar = indicatif::ProgressBar::new(0);
    if std::io::stderr().is_terminal() {
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg} {bar:30} {pos}/{len} plans, {elapsed} elapsed, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let rows = bench::run_with_progress(&spec, &|input, done, total| {
        if done == 0 {
            bar.set_message(input.to_string());
            bar.set_length(total as u64);
            bar.set_position(0);
        } else {
            bar.inc(1);
        }
    });
    bar.finish_and_clear();
    let mut rows = rows?;
    rows.sort_by(|a, b| a.map.cmp(&b.map).then(a.pair.cmp(&b.pair)));
    if args.json {
        let doc = serde_json::json!({ "results": rows });
        outln!("{}", antnav::output::report_json(&doc).unwrap_or_default());
    } else {
        outln!("{}", bench::table(&rows));
    }
    Ok(())
}
