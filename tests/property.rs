//! Over random worlds: every path found starts at the start, ends at the goal, and an
//! independent parry sweep of the robot disc along it touches nothing. And the sweep does
//! catch a path through an obstacle.

use antnav::math::Vec2;
use antnav::planner::{self, HacoConfig};
use antnav::world::{Obstacle, Shape, WorldSpec};
use antnav::{Grid, World};
use proptest::prelude::*;
use rapier2d::parry::query::ShapeCastOptions;
use rapier2d::parry::shape::Ball;
use rapier2d::prelude::QueryFilter;

/// Sweep the disc along each segment with parry's shape cast, straight on rapier's pipeline,
/// independent of the planner's line-of-sight code. A thousandth narrower than `radius`:
/// the cast's time-of-impact search reports a touch for a segment that runs parallel to an
/// edge 1.4e-3 beyond the radius (an independent f64 distance and the exact capsule test
/// both say clear), so only a real overlap counts.
fn sweep_touches(world: &World, path: &[Vec2], radius: f64) -> Option<usize> {
    let q = world
        .physics
        .query_pipeline_with_filter(QueryFilter::only_fixed());
    let ball = Ball::new(radius - 1e-3);
    path.windows(2).position(|w| {
        let opts = ShapeCastOptions {
            max_time_of_impact: 1.0,
            stop_at_penetration: true,
            ..Default::default()
        };
        q.cast_shape(
            &antnav::math::Pose2::translation(w[0].x, w[0].y),
            w[1] - w[0],
            &ball,
            opts,
        )
        .is_some()
    })
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    prop_oneof![
        (20.0f64..100.0, 5.0f64..75.0, 2.0f64..12.0).prop_map(|(x, y, r)| Obstacle {
            name: None,
            shape: Shape::Circle {
                center: Vec2::new(x, y),
                radius: r
            },
        }),
        (
            20.0f64..100.0,
            5.0f64..75.0,
            2.0f64..25.0,
            2.0f64..25.0,
            0.0f64..180.0
        )
            .prop_map(|(x, y, w, h, a)| Obstacle {
                name: None,
                shape: Shape::Rectangle {
                    center: Vec2::new(x, y),
                    size: Vec2::new(w, h),
                    angle_deg: a,
                },
            }),
        // Star-shaped polygons, convex or not: corners at evenly spread angles (jittered) and
        // random radii, so the polygon is always simple.
        (
            20.0f64..100.0,
            5.0f64..75.0,
            prop::collection::vec((3.0f64..14.0, -0.3f64..0.3), 4..9),
        )
            .prop_map(|(x, y, corners)| {
                let n = corners.len() as f64;
                let points = corners
                    .iter()
                    .enumerate()
                    .map(|(k, &(r, jitter))| {
                        let a = (k as f64 + jitter) / n * std::f64::consts::TAU;
                        Vec2::new(x + r * a.cos(), y + r * a.sin())
                    })
                    .collect();
                Obstacle {
                    name: None,
                    shape: Shape::Polygon { points },
                }
            }),
    ]
}

proptest! {
    // A fixed seed: CI runs the same 64 worlds every time (plus the saved regressions); change
    // the seed locally to explore new ones.
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261213),
        ..ProptestConfig::default()
    })]

    #[test]
    fn found_paths_are_exact_and_collision_free(
        obstacles in prop::collection::vec(obstacle(), 0..12),
        sy in 10.0f64..70.0,
        gy in 10.0f64..70.0,
        seed in 0u64..1000,
    ) {
        let mut spec = WorldSpec::new("prop", 120.0, 80.0)
            .with_cell(1.5)
            .with_start(Vec2::new(6.0, sy))
            .with_goal(Vec2::new(114.0, gy))
            .with_robot(1.5, 0.5);
        spec.obstacles = obstacles;
        let world = World::new(spec).unwrap();
        // Worlds whose start or goal is inside an obstacle are bad input, not a test case.
        prop_assume!(world.check_endpoint(world.spec.start, "start").is_ok());
        prop_assume!(world.check_endpoint(world.spec.goal, "goal").is_ok());
        let grid = Grid::from_world(&world);
        let config = HacoConfig { iterations: 6, ants: 8, random_ants: 4, seed, ..HacoConfig::default() };
        let r = antnav::Planner::on_grid(&world, &grid, config.clone()).unwrap().run(world.spec.start, world.spec.goal).report;
        if r.found {
            let pts = &r.path.points;
            prop_assert_eq!(pts[0], world.spec.start);
            prop_assert_eq!(*pts.last().unwrap(), world.spec.goal);
            prop_assert_eq!(sweep_touches(&world, pts, 2.0), None);
            prop_assert!(r.min_clearance.unwrap() >= 2.0 - 1e-3);
        } else {
            // "No path" only when the grid really has none, and either proven or said to be
            // undecided.
            let why = r.reason.unwrap();
            prop_assert!(why.contains("cannot be reached"), "{}", why);
            prop_assert!(r.no_path_proven || why.contains("undecided"), "{}", why);
            if r.no_path_proven {
                // A proof must survive the continuous planner: the visibility graph over the
                // grown obstacles finds nothing either (it refuses only on size).
                let los = planner::LineOfSight::new(&world, &grid);
                let vg = planner::baselines::visibility_graph_path(&los, world.spec.start, world.spec.goal, 4000);
                prop_assert!(!matches!(vg, Ok(Some(_))), "proof contradicted: {:?}", vg);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261214),
        ..ProptestConfig::default()
    })]

    /// A wall across the world with one gap: a path exists exactly when the gap is wider
    /// than the disc (radius + safety = 2, so 4). Wide enough for the finest grid tried
    /// (cell 1.5 / 4): found. Narrower by more than that grid's cell diagonal: proven to
    /// have no path. In between the answer may be undecided, but never wrong.
    #[test]
    fn no_path_claims_hold_against_a_known_gap(
        gap in 1.0f64..7.0,
        gy in 20.0f64..60.0,
        wx in 40.0f64..80.0,
        thick in 1.0f64..6.0,
        sy in 10.0f64..70.0,
        seed in 0u64..1000,
    ) {
        let wall = |y0: f64, y1: f64| Shape::Rectangle {
            center: Vec2::new(wx, (y0 + y1) / 2.0),
            size: Vec2::new(thick, y1 - y0),
            angle_deg: 0.0,
        };
        let spec = WorldSpec::new("gap", 120.0, 80.0)
            .with_cell(1.5)
            .with_start(Vec2::new(6.0, sy))
            .with_goal(Vec2::new(114.0, 80.0 - sy))
            .with_robot(1.5, 0.5)
            .with_shapes([wall(-1.0, gy - gap / 2.0), wall(gy + gap / 2.0, 81.0)]);
        let world = World::new(spec).unwrap();
        let grid = Grid::from_world(&world);
        let config = HacoConfig { iterations: 6, ants: 8, random_ants: 4, seed, ..HacoConfig::default() };
        let r = antnav::Planner::on_grid(&world, &grid, config.clone()).unwrap().run(world.spec.start, world.spec.goal).report;
        if r.found {
            prop_assert!(gap > 4.0, "a path through a gap of {} for a disc of 4", gap);
            prop_assert_eq!(sweep_touches(&world, &r.path.points, 2.0), None);
        } else {
            prop_assert!(gap < 4.0 + 0.4, "no path through a gap of {}: {:?}", gap, r.reason);
        }
        if r.no_path_proven {
            prop_assert!(!r.found && gap <= 4.0, "proof of no path through a gap of {}", gap);
        }
        if gap < 4.0 - 0.6 {
            prop_assert!(r.no_path_proven, "gap {} not proven closed: {:?}", gap, r.reason);
        }
    }
}

#[test]
fn the_sweep_catches_a_path_through_an_obstacle() {
    let world = World::new(
        WorldSpec::new("x", 100.0, 60.0)
            .with_start(Vec2::new(5.0, 30.0))
            .with_goal(Vec2::new(95.0, 30.0))
            .with_robot(1.0, 0.0)
            .with_obstacle(
                "block",
                Shape::Rectangle {
                    center: Vec2::new(50.0, 45.0),
                    size: Vec2::new(10.0, 10.0),
                    angle_deg: 0.0,
                },
            ),
    )
    .unwrap();
    let through = [
        Vec2::new(5.0, 30.0),
        Vec2::new(50.0, 45.0),
        Vec2::new(95.0, 30.0),
    ];
    assert_eq!(sweep_touches(&world, &through, 1.0), Some(0));
    // Grazing the block's bottom (y = 40) with a radius-1 disc at y = 38.9 is clear,
    // at y = 39.1 it is not.
    let below = [Vec2::new(5.0, 38.9), Vec2::new(95.0, 38.9)];
    assert_eq!(sweep_touches(&world, &below, 1.0), None);
    let grazing = [Vec2::new(5.0, 39.1), Vec2::new(95.0, 39.1)];
    assert_eq!(sweep_touches(&world, &grazing, 1.0), Some(0));
    // The library's own checker agrees and names the obstacle.
    let (seg, h, _) = world.path_hit(&through, 1.0).unwrap();
    assert_eq!((seg, world.label(h)), (0, "block".to_string()));
}
