//! Where a plan's time goes on a large map: grid, problem set-up (distance field, smell
//! area), the colony (with walk statistics), A* and Theta*, each timed alone.
//!
//! `cargo run --release --example scale_profile -- MAP [SX,SY GX,GY]`
//! (a `.map` without points takes the longest pair of its `.scen`).

use std::path::Path;
use std::time::Instant;

use antnav::Grid;
use antnav::maps;
use antnav::math::Vec2;
use antnav::planner::WalkEnd;
use antnav::planner::{Colony, HacoConfig, Problem, baselines};

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn point(s: &str) -> Vec2 {
    let v: Vec<f64> = s.split(',').map(|x| x.parse().expect("number")).collect();
    Vec2::new(v[0], v[1])
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let input = Path::new(&args[1]);
    let t = Instant::now();
    let world = maps::load_world(input).expect("world");
    println!("load        {:8.1} ms", ms(t));
    let t = Instant::now();
    let grid = Grid::from_world(&world);
    println!(
        "grid        {:8.1} ms ({} x {})",
        ms(t),
        grid.cols,
        grid.rows
    );
    let (start, goal) = if args.len() >= 4 {
        (point(&args[2]), point(&args[3]))
    } else {
        let scen = maps::read_scen(Path::new(&format!("{}.scen", input.display()))).expect("scen");
        let p = scen
            .iter()
            .max_by(|a, b| a.optimal.total_cmp(&b.optimal))
            .expect("pair");
        let rows = grid.rows as f64;
        let c = |(x, y): (usize, usize)| Vec2::new(x as f64 + 0.5, rows - 1.0 - y as f64 + 0.5);
        println!("pair        optimal {:.2}", p.optimal);
        (c(p.start), c(p.goal))
    };
    let t = Instant::now();
    let bare = Problem::new(&world, &grid, start, goal).expect("problem");
    println!("bare problem{:8.1} ms", ms(t));
    let t = Instant::now();
    let _ = bare.field();
    println!("field       {:8.1} ms", ms(t));
    let t = Instant::now();
    let full = antnav::planner::DistanceField::compute(&grid, bare.goal_cell);
    println!(
        "full field  {:8.1} ms ({} reachable)",
        ms(t),
        (0..grid.len()).filter(|&c| full.reachable(c)).count()
    );
    let f = bare.field();
    println!(
        "            bounded settles {}",
        (0..grid.len()).filter(|&c| f.reachable(c)).count()
    );
    let t = Instant::now();
    let _ = bare.smell();
    println!("smell       {:8.1} ms", ms(t));
    drop(bare);
    let t = Instant::now();
    let problem = Problem::with_field(&world, &grid, start, goal).expect("problem");
    println!(
        "problem     {:8.1} ms (smell cells {})",
        ms(t),
        problem.smell().len()
    );
    let t = Instant::now();
    let a = baselines::astar_path(&problem);
    println!(
        "astar       {:8.1} ms length {:?}",
        ms(t),
        a.map(|p| antnav::path::polyline_length(&p))
    );
    let config = HacoConfig::default();
    // COLONY=N runs the colony N times more first (for perf).
    if let Some(n) = std::env::var("COLONY")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
    {
        for _ in 0..n {
            let _ = Colony::new(&problem, config.clone()).run();
        }
    }
    let t = Instant::now();
    let mut colony = Colony::new(&problem, config);
    let out = colony.run();
    println!(
        "colony      {:8.1} ms best {:?}, {} iterations, moves {:?}, LOS {} parry {}",
        ms(t),
        out.best.as_ref().map(|b| b.1),
        out.stats.len(),
        out.moves_used,
        problem.los.queries(),
        problem.los.casts()
    );
    let lens: Vec<usize> = out.last_walks.iter().map(|w| w.cells.len()).collect();
    let ends: Vec<&str> = out
        .last_walks
        .iter()
        .map(|w| match w.end {
            WalkEnd::Smell(_) => "smell",
            WalkEnd::DeadEnd => "dead",
            WalkEnd::TooLong => "long",
            WalkEnd::Unsafe => "unsafe",
            WalkEnd::TimedOut => "timed-out",
        })
        .collect();
    println!("last walks  {lens:?} {ends:?}");
    if let Some(n) = std::env::var_os("THETA") {
        // THETA=N plans N times (for perf).
        let n: usize = n.to_str().and_then(|s| s.parse().ok()).unwrap_or(1);
        for _ in 0..n.max(1) {
            let t = Instant::now();
            let th = baselines::thetastar_path(&problem);
            println!(
                "thetastar   {:8.1} ms length {:?}",
                ms(t),
                th.map(|p| antnav::path::polyline_length(&p))
            );
        }
    }
}
