//! The safety sweep's CI share (issues #12, #41): 300 seeded random worlds, every planner's
//! path, every clearance claim, every simulated run (movers crossing between steps
//! included) and `validate` on grazing paths checked by an independent f64 geometry
//! (tests/support/sweep.rs) at 1e-9 of the world's size.
//! `cargo run --release --example safety_sweep` runs 10,000.

use crate::support::sweep;

#[test]
fn three_hundred_random_worlds_give_no_unsafe_path_no_missed_collision_no_wrong_claim() {
    let mut total = sweep::Tally::default();
    let mut details = Vec::new();
    for seed in 0..300 {
        total.add(&sweep::run_case(seed, seed % 3 == 0, &mut details));
    }
    assert_eq!(total.worlds, 300);
    assert!(total.bad() == 0, "{total:?}: {details:#?}");
    // The sweep exercised what it checks: paths of every planner, runs driven, movers met
    // between two steps, grazing paths validated.
    assert!(total.paths > 1000 && total.runs > 50, "{total:?}");
    assert!(
        total.mover_runs > 20 && total.between_step_contacts > 0,
        "{total:?}"
    );
    assert!(total.validations > 1000, "{total:?}");
}

#[test]
fn the_independent_geometry_catches_a_path_through_an_obstacle() {
    // A checker must fail on the bad case: the straight line between the ends of a world
    // with a wall across it.
    let c = (0..200)
        .map(sweep::case)
        .find(|c| c.geo.len() >= 2 && c.world.spec.obstacles.len() >= 2)
        .unwrap();
    let g = &c.geo[0];
    let (a, b) = match g {
        sweep::Geo::Circle(p, r) => ([p[0] - r - 1.0, p[1]], [p[0] + r + 1.0, p[1]]),
        sweep::Geo::Polygon(pts) => {
            let cx = pts.iter().map(|p| p[0]).sum::<f64>() / pts.len() as f64;
            let cy = pts.iter().map(|p| p[1]).sum::<f64>() / pts.len() as f64;
            ([cx - 10.0, cy], [cx + 10.0, cy])
        }
    };
    assert_eq!(sweep::distance(g, a, b), 0.0);
    let pts = [
        antnav::math::Vec2::new(a[0], a[1]),
        antnav::math::Vec2::new(b[0], b[1]),
    ];
    assert!(c.path_clearance(&pts) < c.radius);
}

#[test]
fn the_collider_check_catches_an_obstacle_that_is_not_where_its_geometry_says() {
    // Move an obstacle's collider away: the points its geometry covers now have clearance.
    let mut c = sweep::case(3);
    let far = antnav::math::Vec2::new(2.0, 2.0);
    c.world.move_obstacle_at(0, far, None).unwrap();
    let mut found = Vec::new();
    assert!(sweep::collider_mismatches(&c, 3, &mut found) > 0);
    assert!(sweep::collider_mismatches(&sweep::case(3), 3, &mut Vec::new()) == 0);
}

#[test]
fn a_gap_no_grid_resolves_is_found_by_the_visibility_graph() {
    // Sweep world 6356: a traced outline of a few hundred corners put the last-resort
    // visibility graph over its old 1,000-corner cap, and the gap went unfound ("no path",
    // undecided) while the exact optimum passes it.
    let mut details = Vec::new();
    let t = sweep::run_case(6356, false, &mut details);
    assert!(t.paths >= 1, "{details:?}");
    assert_eq!(t.bad(), 0, "{details:?}");
}

#[test]
fn the_independent_closest_approach_sees_a_meeting_between_two_samples() {
    // Two discs that cross between samples: 1.41 apart at both ends, 0 in between. The
    // sweep's mover check rests on this; a check at the samples alone would miss it.
    let (a0, a1) = ([0.0, 0.0], [2.0, 0.0]);
    let (b0, b1) = ([1.0, -1.0], [1.0, 1.0]);
    assert!(sweep::closest_approach(a0, a0, b0, b0) > 1.4);
    assert!(sweep::closest_approach(a1, a1, b1, b1) > 1.4);
    assert!(sweep::closest_approach(a0, a1, b0, b1) < 1e-12);
    // Moving side by side, they never meet.
    assert!((sweep::closest_approach(a0, a1, [0.0, 1.0], [2.0, 1.0]) - 1.0).abs() < 1e-12);
}
