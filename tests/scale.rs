//! The planners on the map families of issue #10 (mazes with 1- and 2-wide corridors,
//! Nav2-like scattered blocks), checked with parry's own sweep over rapier's BVH: an
//! independent test from the planners' collider blocks. Not timed.

use antnav::Grid;
use antnav::maps::GridMap;
use antnav::math::Vec2;
use antnav::planner::Algo;
use antnav::planner::{self, DistanceField, HacoConfig, PlanReport, Problem};
use antnav::synth;
use antnav::world::World;

fn plan(world: &World, grid: &Grid, config: &HacoConfig) -> PlanReport {
    antnav::Planner::on_grid(world, grid, config.clone())
        .unwrap()
        .run(world.spec.start, world.spec.goal)
        .report
}

/// The plan of `algo` with otherwise default settings.
fn plan_algo(world: &World, grid: &Grid, algo: Algo) -> PlanReport {
    let config = HacoConfig {
        algo,
        ..HacoConfig::default()
    };
    plan(world, grid, &config)
}

/// Found, from exactly the start to exactly the goal, and no point of the swept disc touches
/// a collider (parry's cast through rapier's BVH, not the planner's own test).
fn assert_exact_safe(world: &World, r: &PlanReport, what: &str) {
    assert!(r.found, "{what}: {:?}", r.reason);
    let pts = &r.path.points;
    assert_eq!(pts[0], world.spec.start, "{what}");
    assert_eq!(*pts.last().unwrap(), world.spec.goal, "{what}");
    assert_eq!(world.path_hit(pts, world.inflation()), None, "{what}");
}

fn families() -> Vec<(String, GridMap)> {
    vec![
        ("1-wide maze".into(), synth::maze(97, 1, 5)),
        ("2-wide maze".into(), synth::maze(97, 2, 6)),
        (
            "Nav2-like blocks, 10 %".into(),
            synth::blocks(240, 0.05, 0.10, 8, 7),
        ),
    ]
}

#[test]
fn haco_astar_and_thetastar_paths_are_exact_safe_on_mazes_and_nav2_like_maps() {
    for (name, map) in families() {
        let world = map.to_world().unwrap();
        let grid = Grid::from_world(&world);
        let run = |algo| plan_algo(&world, &grid, algo);
        let (haco, astar, theta) = (run(Algo::Haco), run(Algo::Astar), run(Algo::Thetastar));
        for (r, algo) in [(&haco, "haco"), (&astar, "astar"), (&theta, "thetastar")] {
            assert_exact_safe(&world, r, &format!("{name}: {algo}"));
        }
        // A* is the octile optimum: the full distance field's value at the start.
        let p = Problem::new(&world, &grid, world.spec.start, world.spec.goal).unwrap();
        let octile = DistanceField::compute(&grid, p.goal_cell).get(p.start_cell);
        let (a, t, h) = (
            astar.length.unwrap(),
            theta.length.unwrap(),
            haco.length.unwrap(),
        );
        // Start and goal are the start and goal cells' centres here.
        assert!(
            (a - octile).abs() <= 1e-3 * octile,
            "{name}: A* {a} vs {octile}"
        );
        // Any-angle paths are no longer than the octile one, and no shorter than the
        // straight line.
        let straight = world.spec.start.distance(world.spec.goal);
        for (len, algo) in [(t, "thetastar"), (h, "haco")] {
            assert!(len <= a * (1.0 + 1e-4), "{name}: {algo} {len} vs A* {a}");
            assert!(len >= straight * (1.0 - 1e-5), "{name}: {algo} {len}");
        }
    }
}

#[test]
fn the_default_colony_stops_when_its_best_stagnates_and_the_paper_preset_does_not() {
    let world = synth::maze(97, 2, 6).to_world().unwrap();
    let grid = Grid::from_world(&world);
    let r = plan(&world, &grid, &HacoConfig::default());
    assert!(r.stagnated);
    assert!(r.iterations.len() < 40);
    // The last `patience` iterations found nothing shorter than the best before them, but
    // for gains below a part in a million (rounding, which the stop does not count; f64
    // rounds that bound itself by an ulp).
    let n = r.iterations.len();
    let p = r.config.as_ref().unwrap().patience.unwrap();
    let before = r.iterations[n - p - 1].best_length.unwrap();
    let last = r.iterations[n - 1].best_length.unwrap();
    assert!(last <= before, "{last} vs {before}");
    assert!(
        before - last <= before * 1e-6 + 2.0 * f64::EPSILON * before,
        "{last} vs {before}"
    );
    // The paper runs every iteration.
    let paper = plan(
        &world,
        &grid,
        &HacoConfig {
            moves: planner::Moves::Auto,
            ..HacoConfig::paper()
        },
    );
    assert!(!paper.stagnated);
    assert_eq!(paper.iterations.len(), 40);
}

#[test]
fn a_time_limit_returns_the_best_valid_path_found_by_then() {
    // A long 1-wide maze and far more iterations than the limit allows.
    let world = synth::maze(193, 1, 9).to_world().unwrap();
    let grid = Grid::from_world(&world);
    let config = HacoConfig {
        time_limit: Some(0.05),
        patience: None,
        iterations: 1_000_000,
        ..HacoConfig::default()
    };
    let r = plan(&world, &grid, &config);
    assert!(r.time_limited, "{:?}", r.notes);
    assert!(r.iterations.len() < 1_000_000);
    assert!(
        r.notes.iter().any(|n| n.contains("time limit")),
        "{:?}",
        r.notes
    );
    assert!(r.colony_ms.is_some());
    assert_exact_safe(&world, &r, "time-limited haco");
    // The path is the best the colony had (or a fallback's, if it had none).
    if r.fallback != Some(antnav::planner::Fallback::Astar) {
        let best = r.iterations.last().unwrap().best_length.unwrap();
        assert!(r.length.unwrap() <= best + 1e-3);
    }
}

#[test]
fn the_bounded_distance_field_is_exact_where_it_is_finite_and_settles_the_start() {
    let world = synth::blocks(240, 0.05, 0.15, 8, 3).to_world().unwrap();
    let grid = Grid::from_world(&world);
    // A short pair in the middle: the bounded field settles far fewer cells than the full
    // one, and agrees with it on every cell it settles.
    let (s, g) = (Vec2::new(5.0, 5.0), Vec2::new(7.0, 6.0));
    let p = Problem::new(&world, &grid, s, g).unwrap();
    let full = DistanceField::compute(&grid, p.goal_cell);
    let bounded = DistanceField::toward(&grid, p.goal_cell, p.start_cell);
    assert!(bounded.reachable(p.start_cell));
    let (mut settled, mut reachable) = (0, 0);
    for c in 0..grid.len() {
        if full.reachable(c) {
            reachable += 1;
        }
        if bounded.reachable(c) {
            settled += 1;
            assert!((bounded.get(c) - full.get(c)).abs() <= 1e-3, "cell {c}");
        }
    }
    assert!(settled * 4 < reachable, "{settled} of {reachable}");
}

/// On a cell-exact map above 262,144 cells the corridor's second opinion searches a grid
/// pooled from the map's own cells ([`Grid::pooled`]): its path is exact-safe by
/// parry's sweep over rapier's BVH, joins start and goal, is no longer than the octile
/// optimum, and the plan that compares it stays exact-safe and no longer than either.
#[test]
fn the_coarse_corridor_of_a_large_map_is_pooled_and_exact_safe() {
    let world = synth::blocks(600, 0.05, 0.10, 8, 9).to_world().unwrap();
    let grid = Grid::from_world(&world);
    assert!(grid.is_cell_exact());
    let k = planner::corridor::coarse_factor(&grid).expect("a large grid");
    let pooled = grid.pooled(k).expect("a cell-exact grid pools");
    assert_eq!((pooled.cols, pooled.rows), (600 / k, 600 / k));
    let los = planner::LineOfSight::new(&world, &grid);
    let (s, g) = (world.spec.start, world.spec.goal);
    let alone = planner::corridor::coarse_corridor(
        &world,
        &grid,
        &los,
        s,
        g,
        &planner::Budget::unlimited(),
    )
    .expect("the coarse grid has a route");
    assert_eq!((alone[0], *alone.last().unwrap()), (s, g));
    assert_eq!(world.path_hit(&alone, world.inflation()), None);
    let run = |algo| plan_algo(&world, &grid, algo);
    let (haco, astar) = (run(Algo::Haco), run(Algo::Astar));
    let octile = astar.length.unwrap();
    assert!(antnav::path::polyline_length(&alone) <= octile);
    assert_exact_safe(&world, &haco, "600 x 600 blocks: haco");
    let candidate = haco.corridor_candidate.expect("a large grid is compared");
    assert!(haco.length.unwrap() <= candidate + 1e-3);
}
