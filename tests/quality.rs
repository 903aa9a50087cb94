//! The quality suite's small fixed sample (issue #11): on worlds of every family, the
//! refined HACO path is never longer than the unrefined one, stays exact-safe, and says what
//! it gained. The full suite is `examples/quality_suite.rs`.

use antnav::planner::{self, HacoConfig, PlanReport};
use antnav::synth::suite::{self, Family};
use antnav::{Grid, World};

fn plan(world: &World, grid: &Grid, config: &HacoConfig) -> PlanReport {
    antnav::Planner::on_grid(world, grid, config.clone())
        .unwrap()
        .run(world.spec.start, world.spec.goal)
        .report
}

#[test]
fn the_generator_is_seeded_and_gives_valid_worlds_of_every_family() {
    for family in Family::ALL {
        let a = suite::world(family, 11).expect("a world");
        assert_eq!(Some(&a), suite::world(family, 11).as_ref(), "{family:?}");
        assert_ne!(Some(&a), suite::world(family, 12).as_ref(), "{family:?}");
        let w = World::new(a).unwrap();
        assert!(w.check_endpoint(w.spec.start, "start").is_ok());
        assert!(w.check_endpoint(w.spec.goal, "goal").is_ok());
    }
}

#[test]
fn refinement_never_lengthens_and_stays_exact_safe_on_the_sample() {
    let mut gained = 0;
    for family in Family::ALL {
        // The large family is a million cells: one world of it.
        let worlds = if family == Family::Large { 1 } else { 2 };
        for k in 1..=worlds {
            let spec = suite::world(family, k).expect("a world");
            let world = World::new(spec).unwrap();
            let grid = Grid::from_world(&world);
            let loose = plan(
                &world,
                &grid,
                &HacoConfig {
                    refine: Some(false),
                    ..HacoConfig::default()
                },
            );
            let taut = plan(&world, &grid, &HacoConfig::default());
            let what = format!("{family:?} {k}");
            assert!(loose.found && taut.found, "{what}");
            assert!(!loose.refined && loose.refined_gain.is_none(), "{what}");
            assert!(taut.refined, "{what}");
            let (l0, l1) = (loose.length.unwrap(), taut.length.unwrap());
            assert!(l1 <= l0 + 1e-3, "{what}: refined {l1} > unrefined {l0}");
            let gain = taut.refined_gain.unwrap();
            assert!(gain >= 0.0, "{what}");
            if gain > 1e-3 {
                gained += 1;
            }
            // Exact-safe by parry's own sweep over rapier's BVH, from start to goal.
            let pts = &taut.path.points;
            assert_eq!(pts[0], world.spec.start, "{what}");
            assert_eq!(*pts.last().unwrap(), world.spec.goal, "{what}");
            assert_eq!(world.path_hit(pts, world.inflation()), None, "{what}");
        }
    }
    // The refinement does something on most of them.
    assert!(
        gained >= 6,
        "refinement shortened only {gained} of 11 paths"
    );
}

#[test]
fn the_coarse_corridor_is_compared_on_large_grids_only_and_never_lengthens() {
    let spec = suite::world(Family::Large, 2).expect("a world");
    let world = World::new(spec).unwrap();
    let grid = Grid::from_world(&world);
    let colony_only = plan(
        &world,
        &grid,
        &HacoConfig {
            corridor_candidate: Some(false),
            ..HacoConfig::default()
        },
    );
    let compared = plan(&world, &grid, &HacoConfig::default());
    assert_eq!(colony_only.corridor_candidate, None);
    let candidate = compared
        .corridor_candidate
        .expect("a large grid is compared");
    let (mine, best) = (colony_only.length.unwrap(), compared.length.unwrap());
    assert!(best <= mine + 1e-3, "{best} > {mine}");
    assert!(best <= candidate + 1e-3, "{best} > candidate {candidate}");
    assert_eq!(compared.corridor_taken, candidate < mine * (1.0 - 1e-6));
    let pts = &compared.path.points;
    assert_eq!(pts[0], world.spec.start);
    assert_eq!(*pts.last().unwrap(), world.spec.goal);
    assert_eq!(world.path_hit(pts, world.inflation()), None);

    // The candidate alone: exact-safe, and no longer than the fine grid's octile path.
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
    .unwrap();
    assert_eq!(world.path_hit(&alone, world.inflation()), None);
    let astar = plan(
        &world,
        &grid,
        &HacoConfig {
            algo: planner::Algo::Astar,
            ..HacoConfig::default()
        },
    );
    assert!(antnav::path::polyline_length(&alone) <= astar.length.unwrap());

    // The paper's preset never runs it.
    let paper = plan(&world, &grid, &HacoConfig::paper());
    assert_eq!(paper.corridor_candidate, None);
    // A small cluttered world of shapes gets the guide on its own grid; a winding route
    // (the shipped zigzag world, 1.6 times the straight line) and a cell-exact map do not.
    let small = World::new(suite::world(Family::Clutter, 1).unwrap()).unwrap();
    let small_grid = Grid::from_world(&small);
    assert_eq!(planner::corridor::coarse_factor(&small_grid), None);
    let r = plan(&small, &small_grid, &HacoConfig::default());
    let theirs = r.corridor_candidate.expect("an open route is compared");
    assert!(r.length.unwrap() <= theirs + 1e-3);
    assert_eq!(small.path_hit(&r.path.points, small.inflation()), None);
    let zigzag = World::from_file(std::path::Path::new("worlds/zigzag.toml")).unwrap();
    let zigzag_grid = Grid::from_world(&zigzag);
    assert_eq!(
        plan(&zigzag, &zigzag_grid, &HacoConfig::default()).corridor_candidate,
        None
    );
    let map =
        antnav::maps::load_world(std::path::Path::new("tests/data/classic_20x20.txt")).unwrap();
    let map_grid = Grid::from_world(&map);
    assert!(map_grid.is_cell_exact());
    assert_eq!(
        plan(&map, &map_grid, &HacoConfig::default()).corridor_candidate,
        None
    );
}

#[test]
fn a_path_through_a_slit_the_grid_closes_is_found_and_exact_safe() {
    // The quality suite's slit worlds: before the gap search every grid planner went round
    // by the door on some of them (up to 1.9 times the optimum). Each plan stays
    // exact-safe; where a gap was taken it is shorter than what the colony had.
    let mut taken = 0;
    for k in 1..=12 {
        let world = World::new(suite::world(Family::Slit, k).unwrap()).unwrap();
        let grid = Grid::from_world(&world);
        let r = plan(&world, &grid, &HacoConfig::default());
        assert_eq!(
            world.path_hit(&r.path.points, world.inflation()),
            None,
            "slit {k}"
        );
        if r.gap_taken {
            taken += 1;
            let without = plan(
                &world,
                &grid,
                &HacoConfig {
                    corridor_candidate: Some(false),
                    ..HacoConfig::default()
                },
            );
            assert!(!without.gap_taken && without.gap_candidate.is_none());
            assert!(r.length.unwrap() < without.length.unwrap(), "slit {k}");
        }
    }
    assert!(taken >= 1, "no slit world took a gap");
}
