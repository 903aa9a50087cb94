//! The quality suite of issue #11: seeded random worlds of every family in
//! [`antnav::synth::suite`], each planned by HACO (defaults, defaults without refinement,
//! `--preset paper`), Theta*, A* and the exact optimum; prints, per family and planner, the
//! distribution of length / exact optimum and how often HACO is no longer than Theta*.
//!
//! `cargo run --release --example quality_suite -- [--per-family N] [--seeds S] [--json F]
//! [--family NAME ...] [--planners haco,thetastar]` (defaults: 84 worlds per family, 504 in
//! all; HACO over seeds 1-5; every family and planner).

use std::collections::BTreeMap;
use std::io::Write;

use clap::Parser;
use rayon::prelude::*;

use antnav::planner::Algo;
use antnav::planner::HacoConfig;
use antnav::synth::suite::{self, Family};
use antnav::{Grid, World};

#[derive(Parser)]
struct Args {
    /// Worlds per family (seeds 1..=N).
    #[arg(long, default_value_t = 84)]
    per_family: u64,
    /// Colony seeds per world.
    #[arg(long, default_value_t = 5)]
    seeds: u64,
    /// Write one JSON record per plan here.
    #[arg(long)]
    json: Option<std::path::PathBuf>,
    /// Only these families (u-trap, disc-gap, slit, clutter, baffles, large); repeatable.
    #[arg(long)]
    family: Vec<String>,
    /// Only these planners (comma-separated, of haco, haco-unrefined, haco-paper,
    /// thetastar, astar); "<= Theta*" needs thetastar among them.
    #[arg(long, value_delimiter = ',')]
    planners: Vec<String>,
    /// Print world K of FAMILY (as FAMILY:K, e.g. large:56) as a world file and exit, to
    /// look at one world with `antnav plan`.
    #[arg(long, value_name = "FAMILY:K")]
    dump: Option<String>,
}

/// `spec` as a TOML world file (the shapes of the suite: polygons, rectangles, discs).
fn world_toml(spec: &antnav::world::WorldSpec) -> String {
    use antnav::world::Shape;
    let p = |v: antnav::math::Vec2| format!("[{}, {}]", v.x, v.y);
    let mut s = format!(
        "name = {:?}\nwidth = {}\nheight = {}\ncell = {}\nstart = {}\ngoal = {}\n\n\
         [robot]\nradius = {}\nsafety = {}\n",
        spec.name,
        spec.width,
        spec.height,
        spec.cell,
        p(spec.start),
        p(spec.goal),
        spec.robot.radius,
        spec.robot.safety
    );
    for o in &spec.obstacles {
        s += "\n[[obstacles]]\n";
        match &o.shape {
            Shape::Polygon { points } => {
                let pts: Vec<String> = points.iter().map(|&v| p(v)).collect();
                s += &format!("shape = \"polygon\"\npoints = [{}]\n", pts.join(", "));
            }
            Shape::Rectangle {
                center,
                size,
                angle_deg,
            } => {
                s += &format!(
                    "shape = \"rectangle\"\ncenter = {}\nsize = {}\nangle_deg = {}\n",
                    p(*center),
                    p(*size),
                    angle_deg
                );
            }
            Shape::Circle { center, radius } => {
                s += &format!(
                    "shape = \"circle\"\ncenter = {}\nradius = {}\n",
                    p(*center),
                    radius
                );
            }
        }
    }
    s
}

#[derive(serde::Serialize, Clone)]
struct Record {
    family: &'static str,
    world: u64,
    planner: &'static str,
    seed: u64,
    length: Option<f64>,
    optimal: Option<f64>,
    plan_ms: f64,
    refined_gain: Option<f64>,
}

const PLANNERS: [&str; 5] = ["haco", "haco-unrefined", "haco-paper", "thetastar", "astar"];

fn config(planner: &str, seed: u64) -> HacoConfig {
    match planner {
        "haco" => HacoConfig {
            seed,
            ..HacoConfig::default()
        },
        "haco-unrefined" => HacoConfig {
            seed,
            refine: Some(false),
            ..HacoConfig::default()
        },
        "haco-paper" => HacoConfig {
            seed,
            ..HacoConfig::paper()
        },
        "thetastar" => HacoConfig {
            algo: Algo::Thetastar,
            ..HacoConfig::default()
        },
        "astar" => HacoConfig {
            algo: Algo::Astar,
            ..HacoConfig::default()
        },
        _ => HacoConfig {
            algo: Algo::Optimal,
            ..HacoConfig::default()
        },
    }
}

fn run_world(family: Family, k: u64, seeds: u64, planners: &[&'static str]) -> Vec<Record> {
    let Some(spec) = suite::world(family, k) else {
        return Vec::new();
    };
    let world = World::new(spec).expect("suite worlds are valid");
    let grid = Grid::from_world(&world);
    let (s, g) = (world.spec.start, world.spec.goal);
    let plan = |c: &HacoConfig| {
        antnav::Planner::on_grid(&world, &grid, c.clone())
            .unwrap()
            .run(s, g)
            .report
    };
    let opt = plan(&config("optimal", 1)).length;
    let mut out = Vec::new();
    for &name in planners {
        let n = if name.starts_with("haco") { seeds } else { 1 };
        for seed in 1..=n {
            let r = plan(&config(name, seed));
            out.push(Record {
                family: family.name(),
                world: k,
                planner: name,
                seed,
                length: r.length,
                optimal: opt,
                plan_ms: r.plan_ms,
                refined_gain: r.refined_gain,
            });
        }
    }
    out
}

fn quantile(v: &[f64], q: f64) -> f64 {
    let i = ((v.len() - 1) as f64 * q).round() as usize;
    v[i]
}

fn main() {
    let args = Args::parse();
    if let Some(d) = &args.dump {
        let found = d.split_once(':').and_then(|(f, k)| {
            let f = Family::ALL.iter().find(|x| x.name() == f)?;
            suite::world(*f, k.parse().ok()?)
        });
        let Some(spec) = found else {
            eprintln!("quality_suite: --dump {d:?}: no such world (FAMILY:K, K from 1)");
            std::process::exit(2);
        };
        print!("{}", world_toml(&spec));
        return;
    }
    for f in &args.family {
        if !Family::ALL.iter().any(|x| x.name() == f) {
            eprintln!("quality_suite: no family {f:?}");
            std::process::exit(2);
        }
    }
    for p in &args.planners {
        if !PLANNERS.contains(&p.as_str()) {
            eprintln!("quality_suite: no planner {p:?}");
            std::process::exit(2);
        }
    }
    let planners: Vec<&'static str> = PLANNERS
        .into_iter()
        .filter(|p| args.planners.is_empty() || args.planners.iter().any(|x| x == p))
        .collect();
    let jobs: Vec<(Family, u64)> = Family::ALL
        .iter()
        .filter(|f| args.family.is_empty() || args.family.iter().any(|x| x == f.name()))
        .flat_map(|&f| (1..=args.per_family).map(move |k| (f, k)))
        .collect();
    let records: Vec<Record> = jobs
        .par_iter()
        .flat_map_iter(|&(f, k)| run_world(f, k, args.seeds, &planners))
        .collect();
    if let Some(path) = &args.json {
        let mut f = std::fs::File::create(path).expect("json file");
        for r in &records {
            writeln!(f, "{}", serde_json::to_string(r).unwrap()).unwrap();
        }
    }
    let worlds: std::collections::BTreeSet<(&str, u64)> =
        records.iter().map(|r| (r.family, r.world)).collect();
    println!(
        "{} worlds ({} per family asked), HACO seeds 1-{}",
        worlds.len(),
        args.per_family,
        args.seeds
    );
    println!();
    println!(
        "| family | planner | found | with optimum | median / opt | p95 / opt | worst / opt | median plan ms | <= Theta* |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let theta: BTreeMap<(&str, u64), f64> = records
        .iter()
        .filter(|r| r.planner == "thetastar")
        .filter_map(|r| r.length.map(|l| ((r.family, r.world), l)))
        .collect();
    let families: Vec<&str> = Family::ALL
        .iter()
        .map(|f| f.name())
        .chain(["all"])
        .collect();
    for fam in families {
        for name in PLANNERS {
            let rs: Vec<&Record> = records
                .iter()
                .filter(|r| (fam == "all" || r.family == fam) && r.planner == name)
                .collect();
            if rs.is_empty() {
                continue;
            }
            let found = rs.iter().filter(|r| r.length.is_some()).count();
            let mut ratios: Vec<f64> = rs
                .iter()
                .filter_map(|r| Some(r.length? / r.optimal?))
                .collect();
            ratios.sort_by(f64::total_cmp);
            let mut ms: Vec<f64> = rs.iter().map(|r| r.plan_ms).collect();
            ms.sort_by(f64::total_cmp);
            let vs_theta: Vec<bool> = rs
                .iter()
                .filter_map(|r| {
                    let t = theta.get(&(r.family, r.world))?;
                    Some(r.length? <= t * (1.0 + 1e-6))
                })
                .collect();
            let (med, p95, worst) = if ratios.is_empty() {
                ("-".into(), "-".into(), "-".into())
            } else {
                (
                    format!("{:.4}", quantile(&ratios, 0.5)),
                    format!("{:.4}", quantile(&ratios, 0.95)),
                    format!("{:.4}", ratios.last().unwrap()),
                )
            };
            println!(
                "| {fam} | {name} | {:.0} % | {} | {med} | {p95} | {worst} | {:.2} | {:.1} % |",
                100.0 * found as f64 / rs.len() as f64,
                ratios.len(),
                quantile(&ms, 0.5),
                100.0 * vs_theta.iter().filter(|&&b| b).count() as f64
                    / vs_theta.len().max(1) as f64
            );
        }
    }
}
