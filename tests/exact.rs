//! Exact means exact (issue #41): each of the reproducers, rebuilt, and checked
//! against an independent f64 geometry (tests/support/sweep.rs) at 1e-9 of the world's size.

use antnav::math::Vec2;
use antnav::planner::{self, Algo, HacoConfig};
use antnav::validate::{Checks, Verdict, validate};
use antnav::world::{Obstacle, RobotSpec, Shape, World, WorldSpec};

use crate::common;
use crate::support::sweep;

use common::{expect, write};

fn rect(name: &str, center: [f64; 2], size: [f64; 2]) -> Obstacle {
    Obstacle {
        name: Some(name.into()),
        shape: Shape::Rectangle {
            center: Vec2::new(center[0], center[1]),
            size: Vec2::new(size[0], size[1]),
            angle_deg: 0.0,
        },
    }
}

/// A 20 x 10 world, cell 1, radius 0.3, safety 0, with a wall 0.2 thick on x = 10 (a line
/// between two columns of cell centres, 0.4 from each) from y = 0 to y = 8: it covers no
/// cell centre, so the grid is open across it.
fn thin_wall() -> World {
    World::new(WorldSpec {
        name: "thin".into(),
        description: None,
        width: 20.0,
        height: 10.0,
        cell: 1.0,
        start: Vec2::new(5.5, 4.5),
        goal: Vec2::new(14.5, 4.5),
        robot: RobotSpec::disc(0.3, 0.0),
        obstacles: vec![rect("wall", [10.0, 4.0], [0.2, 8.0])],
        unmapped: Vec::new(),
        movers: Vec::new(),
        units: None,
    })
    .unwrap()
}

/// The independent distance from a polyline to the thin wall's box and the border.
fn thin_wall_clearance(pts: &[Vec2]) -> f64 {
    let poly = vec![[9.9, 0.0], [10.1, 0.0], [10.1, 8.0], [9.9, 8.0]];
    let geo = sweep::Geo::Polygon(poly);
    pts.windows(2)
        .map(|w| sweep::distance(&geo, [w[0].x, w[0].y], [w[1].x, w[1].y]))
        .fold(f64::MAX, f64::min)
}

#[test]
fn every_planner_goes_round_a_wall_that_covers_no_cell_centre() {
    let world = thin_wall();
    let grid = antnav::Grid::from_world(&world);
    // The wall is invisible to the grid: the straight row of cells crosses it.
    let row = grid.cell_of(Vec2::new(9.5, 4.5)).unwrap();
    assert!(grid.is_free(row) && grid.is_free(row + 1));
    let (s, g) = (world.spec.start, world.spec.goal);
    for algo in sweep::ALGOS {
        let cfg = HacoConfig {
            algo,
            ..HacoConfig::default()
        };
        let r = antnav::Planner::on_grid(&world, &grid, cfg.clone())
            .unwrap()
            .run(s, g)
            .report;
        assert!(r.found, "{algo:?}: {:?}", r.reason);
        let d = thin_wall_clearance(&r.path.points);
        assert!(d >= 0.3 - 1e-8, "{algo:?} passes {d} from the wall");
        // The claim is the truth (the border is farther than the wall here).
        let claimed = r.min_clearance.unwrap();
        assert!(
            (claimed - d).abs() <= 2e-8,
            "{algo:?}: claims {claimed}, truth {d}"
        );
    }
    // The grid's own steps (the Moving AI octile search) cross it: the fix is the exact step.
    let p = planner::Problem::new(&world, &grid, s, g).unwrap();
    let cells = planner::baselines::astar_cells(&p).unwrap();
    let pts: Vec<Vec2> = cells.iter().map(|&c| grid.center(c)).collect();
    assert_eq!(thin_wall_clearance(&pts), 0.0);
}

#[test]
fn simulate_with_astar_does_not_hit_the_thin_wall() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(
        &dir,
        "thin.toml",
        "name = 'thin'\nwidth = 20\nheight = 10\ncell = 1\nstart = [5.5, 4.5]\ngoal = [14.5, 4.5]\n\
         [robot]\nradius = 0.3\nsafety = 0\n\
         [[obstacles]]\nname = 'wall'\nshape = 'rectangle'\ncenter = [10, 4]\nsize = [0.2, 8]\n",
    );
    let ran = expect(0, ["simulate", &w, "--algo", "astar", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap();
    assert_eq!(
        v["collisions"].as_array().unwrap().len(),
        0,
        "{}",
        ran.stdout
    );
    assert!(v["plan"]["min_clearance"].as_f64().unwrap() >= 0.3 - 1e-8);
}

#[test]
fn the_exact_gate_catches_a_path_into_an_obstacle_and_repairs_it() {
    // A checker must catch the bad case: hand the gate a straight path through the wall.
    let world = thin_wall();
    let grid = antnav::Grid::from_world(&world);
    let (s, g) = (world.spec.start, world.spec.goal);
    let mut r = antnav::Planner::on_grid(&world, &grid, HacoConfig::default())
        .unwrap()
        .run(s, g)
        .report;
    assert!(!r.repaired);
    r.path = antnav::Path::new(vec![s, g]);
    r.min_clearance = Some(world.path_clearance(&[s, g]));
    assert_eq!(r.min_clearance, Some(0.0));
    planner::exact_gate(&world, &grid, (s, g), &mut r);
    assert!(r.found && r.repaired, "{r:?}");
    assert!(
        r.notes.iter().any(|n| n.contains("replaced")),
        "{:?}",
        r.notes
    );
    assert!(thin_wall_clearance(&r.path.points) >= 0.3 - 1e-8);
}

/// A 10 x 10 world with `o`, radius `r`, safety 0, start and goal far from it.
fn world_with(o: Obstacle, r: f64, origin: Vec2) -> World {
    World::new_at(
        WorldSpec {
            name: "w".into(),
            description: None,
            width: 10.0,
            height: 10.0,
            cell: 0.5,
            start: origin + Vec2::new(1.0, 1.0),
            goal: origin + Vec2::new(9.0, 9.0),
            robot: RobotSpec::disc(r, 0.0),
            obstacles: vec![o],
            unmapped: Vec::new(),
            movers: Vec::new(),
            units: None,
        },
        origin,
    )
    .unwrap()
}

#[test]
fn validate_catches_a_graze_of_a_ten_thousandth() {
    // A point 2.0e-4 inside a 0.01-thick wall's disc, and a segment 2.1e-4 into a 0.2-thick
    // wall's: both collisions, and the same paths 2e-4 outside are valid.
    for (thick, depth) in [(0.01, 2.0e-4), (0.2, 2.1e-4)] {
        let w = world_with(rect("wall", [5.0, 5.0], [thick, 4.0]), 0.5, Vec2::ZERO);
        let x = 5.0 - thick / 2.0 - 0.5;
        for (dx, bad) in [(depth, true), (-depth, false)] {
            let a = Vec2::new(x + dx, 3.5);
            let b = Vec2::new(x + dx, 6.5);
            let checks = Checks {
                start: Some(a),
                goal: Some(b),
                ..Checks::default()
            };
            let point = validate(
                &w,
                &[a],
                &Checks {
                    goal: Some(a),
                    ..checks.clone()
                },
            );
            let seg = validate(&w, &[a, b], &checks);
            for v in [&point, &seg] {
                assert_eq!(v.verdict == Verdict::Collision, bad, "{thick} {dx}: {v:?}");
                let truth = 0.5 - dx;
                assert!(
                    (v.min_clearance - truth).abs() < 1e-12,
                    "{}",
                    v.min_clearance
                );
            }
        }
    }
}

#[test]
fn a_plan_keeps_the_disc_off_a_wall_it_grazes() {
    // The straight segment 2.1e-4 into the wall's reach was returned by haco and optimal,
    // claiming 0.5000321 where the truth was 0.499791.
    let w = world_with(rect("wall", [5.0, 5.0], [0.2, 4.0]), 0.5, Vec2::ZERO);
    let x = 5.0 - 0.1 - 0.5 + 2.1e-4;
    let (s, g) = (Vec2::new(x, 1.0), Vec2::new(x, 9.0));
    let grid = antnav::Grid::from_world(&w);
    let geo = sweep::Geo::Polygon(vec![[4.9, 3.0], [5.1, 3.0], [5.1, 7.0], [4.9, 7.0]]);
    for algo in [Algo::Haco, Algo::Optimal, Algo::Astar, Algo::Thetastar] {
        let cfg = HacoConfig {
            algo,
            ..HacoConfig::default()
        };
        let r = antnav::Planner::on_grid(&w, &grid, cfg.clone())
            .unwrap()
            .run(s, g)
            .report;
        assert!(r.found, "{algo:?}");
        let d = r
            .path
            .points
            .windows(2)
            .map(|p| sweep::distance(&geo, [p[0].x, p[0].y], [p[1].x, p[1].y]))
            .fold(f64::MAX, f64::min);
        assert!(d >= 0.5 - 1e-8, "{algo:?}: {d}");
        assert!((r.min_clearance.unwrap() - d).abs() < 1e-8 || r.min_clearance.unwrap() < d);
        // The wall is the nearest thing to every path here (the border is 1 away at the
        // ends): the claim is the truth.
        assert!(
            (r.min_clearance.unwrap() - d).abs() < 1e-8,
            "{algo:?}: {:?} vs {d}",
            r.min_clearance
        );
    }
}

#[test]
fn coordinates_near_a_million_are_exact_and_farther_ones_are_refused_or_warned() {
    // A 10 x 10 world at (1e6, 1e6): a path 0.29 from a box corner for radius 0.3 collides
    // (f32 rounded it to 0.312 and said VALID).
    let o = Vec2::new(1e6, 1e6);
    let w = world_with(
        Obstacle {
            name: Some("box".into()),
            shape: Shape::Rectangle {
                center: o + Vec2::new(5.0, 5.0),
                size: Vec2::new(2.0, 2.0),
                angle_deg: 0.0,
            },
        },
        0.3,
        o,
    );
    let x = o.x + 4.0 - 0.29;
    let pts = [Vec2::new(x, o.y + 1.0), Vec2::new(x, o.y + 9.0)];
    let checks = Checks {
        start: Some(pts[0]),
        goal: Some(pts[1]),
        ..Checks::default()
    };
    let v = validate(&w, &pts, &checks);
    assert_eq!(v.verdict, Verdict::Collision, "{v:?}");
    assert!((v.min_clearance - 0.29).abs() < 1e-8, "{}", v.min_clearance);
    // 1e6 is 1e5 times the size: a warning that the tolerance may not hold.
    assert!(
        w.warnings().iter().any(|m| m.contains("coordinates reach")),
        "{:?}",
        w.warnings()
    );
    // 1e8 is 1e7 times the size: f64 cannot even hold the coordinates to 1e-9 of it.
    let far = Vec2::new(1e8, 0.0);
    let spec = WorldSpec::new("far", 10.0, 10.0)
        .with_start(far + Vec2::new(1.0, 1.0))
        .with_goal(far + Vec2::new(9.0, 9.0));
    let err = World::new_at(spec, far).err().expect("refused").to_string();
    assert!(err.contains("exactness tolerance"), "{err}");
    // A world at its own origin gets no such warning.
    assert!(thin_wall().warnings().is_empty());
}

/// A straight corridor world with a mover crossing it; `dt` the step.
fn crossing(dir: &tempfile::TempDir, mover: &str) -> String {
    write(
        dir,
        "cross.toml",
        &format!(
            "name = 'cross'\nwidth = 40\nheight = 20\ncell = 0.5\nstart = [2, 10]\ngoal = [38, 10]\n\
             [robot]\nradius = 0.3\nsafety = 0.05\n{mover}"
        ),
    )
}

#[test]
fn a_person_crossing_between_two_steps_is_a_collision() {
    // The person walks at 1.5 across the robot's line; with --dt 1 their centres were 0.157
    // apart between two samples (radii summing to 0.6) and nothing was recorded.
    let dir = tempfile::tempdir().unwrap();
    // The robot cruises at 0.96 (radius 0.3: top wheel speed 1.2, 80 %): it passes x = 10
    // at about t = 8.3. The person crosses y = 10 at x = 10 at t = 8.
    let w = crossing(
        &dir,
        "[[movers]]\nname = 'person'\nshape = 'circle'\ncenter = [10, -2]\nradius = 0.3\nvelocity = [0, 1.5]\n",
    );
    let ran = expect(4, ["simulate", &w, "--dt", "1", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap();
    let hits = v["collisions"].as_array().unwrap();
    let hit = hits
        .iter()
        .find(|c| c["obstacle"] == "person" && c["moving"] == true)
        .unwrap_or_else(|| panic!("{}", ran.stdout));
    // At the exact time of first contact, inside a step of 1 s, not at a sample (the check
    // at the samples alone recorded it at t = 8, where the discs overlapped by 0.2).
    let t = hit["t"].as_f64().unwrap();
    assert!((t - t.round()).abs() > 1e-6, "{hit}");
    // There the two discs touch: the person's centre is at (10, -2 + 1.5 t).
    let (x, y) = (hit["x"].as_f64().unwrap(), hit["y"].as_f64().unwrap());
    let d = ((x - 10.0).powi(2) + (y - (-2.0 + 1.5 * t)).powi(2)).sqrt();
    assert!((d - 0.6).abs() < 1e-6, "{hit}: {d}");
}

#[test]
fn a_fast_mover_passing_through_the_robot_between_steps_is_recorded_with_its_time() {
    // A bar 0.2 wide and 30 long sweeps across the robot's line at 60 units/s: 1 unit per
    // step at the default step, more than the bar's width and the robot's diameter
    // together, so at no sample do they touch. The recorded time lies inside a step.
    let dir = tempfile::tempdir().unwrap();
    let w = crossing(
        &dir,
        "[[movers]]\nname = 'dart'\nshape = 'rectangle'\ncenter = [18, -470]\nsize = [30, 0.2]\nvelocity = [0, 60]\n",
    );
    let ran = expect(
        4,
        [
            "simulate",
            &w,
            "--json",
            "--trajectory",
            &dir.path().join("t.csv").to_string_lossy(),
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap();
    let hit = v["collisions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["obstacle"] == "dart")
        .unwrap_or_else(|| panic!("{}", ran.stdout))
        .clone();
    let t = hit["t"].as_f64().unwrap();
    // The bar's centre line is at y = -470 + 60 t: at first contact its near edge is the
    // robot's radius from the robot's centre (0.1 + 0.3 from the line).
    let y = hit["y"].as_f64().unwrap();
    let dy = (-470.0 + 60.0 * t - y).abs();
    assert!((dy - 0.4).abs() <= 1e-6, "{hit}: {dy}");
    // Not at a sample: at the default step of 1/60 s, the contact time is no multiple of it.
    let steps = t * 60.0;
    assert!((steps - steps.round()).abs() > 1e-6, "{t}");
}

#[test]
fn validate_and_simulate_path_see_the_events_at_t_zero_and_warn_of_parked_movers() {
    let dir = tempfile::tempdir().unwrap();
    let w = crossing(
        &dir,
        "[[movers]]\nname = 'cart'\nshape = 'circle'\ncenter = [30, 10]\nradius = 0.5\nvelocity = [0, 0]\n",
    );
    let scen = write(
        &dir,
        "s.toml",
        &format!(
            "world = {w:?}\n[[events]]\nat = 0.0\nadd = {{ shape = \"rectangle\", center = [20.0, 10.0], size = [1.0, 4.0], name = \"crate\" }}\n"
        ),
    );
    let path = write(&dir, "p.csv", "x,y\n2,10\n38,10\n");
    // The crate added at t = 0 stands on the path: a collision, not VALID.
    let ran = expect(4, ["validate", &scen, &path, "--json", "--no-optimum"]);
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap();
    let row = &v["paths"][0];
    assert_eq!(row["verdict"], "collision", "{}", ran.stdout);
    assert_eq!(row["collisions"][0]["obstacle"], "crate");
    // The parked cart is warned of.
    assert_eq!(row["movers_on_path"][0]["mover"], "cart", "{}", ran.stdout);
    // A path that keeps off the cart gets no such warning.
    let round = write(&dir, "r.csv", "x,y\n2,10\n20,16\n38,10\n");
    let (_, v) = common::validate_json(&[&w, &round, "--no-optimum"]);
    assert_eq!(
        v["paths"][0]["movers_on_path"],
        serde_json::json!([]),
        "{v}"
    );
    // simulate --path checks the same world: its check says collision before driving.
    let ran = expect(4, ["simulate", &scen, "--path", &path, "--json"]);
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap();
    assert_eq!(v["validation"]["verdict"], "collision", "{}", ran.stdout);
}

#[test]
fn simulate_path_that_starts_at_the_goal_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let w = crossing(&dir, "");
    let path = write(&dir, "p.csv", "x,y\n38,10\n38.1,10\n");
    let ran = expect(2, ["simulate", &w, "--path", &path]);
    assert!(ran.stderr.contains("from the start"), "{}", ran.stderr);
}

#[test]
fn a_mover_parked_across_the_way_ends_the_run_instead_of_holding_it_forever() {
    // Sensed knowledge: the collision monitor holds the robot behind the parked cart. With
    // --max-time 1e12 the run never ended and its trajectory grew 10 MB/s.
    let dir = tempfile::tempdir().unwrap();
    let w = crossing(
        &dir,
        "[robot.sensor]\nrange = 8\nbeams = 90\nrate_hz = 10\nknowledge = 'sensed'\n\
         [[movers]]\nname = 'cart'\nshape = 'rectangle'\ncenter = [20, 10]\nsize = [1, 19.8]\nvelocity = [0, 0]\n",
    );
    let ran = expect(5, ["simulate", &w, "--max-time", "1e12", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap();
    assert_eq!(v["end_reason"], "blocked", "{}", ran.stdout);
    assert!(v["time_s"].as_f64().unwrap() < 60.0, "{}", v["time_s"]);
}

/// A hook that holds the robot where it stands, for ever (a collision monitor behind
/// something that never leaves, whose replans give the same way back).
struct HoldForever;

impl antnav::sim::Hook for HoldForever {
    fn before_step(
        &mut self,
        _t: f64,
        _world: &mut World,
        _robot: &antnav::sim::RobotState,
        _controller: &dyn antnav::sim::Controller,
    ) -> antnav::sim::HookAction {
        antnav::sim::HookAction::Hold(0.0)
    }
}

#[test]
fn a_robot_held_for_ever_ends_stalled_after_the_stall_time() {
    use antnav::sim::{EndReason, SimConfig};
    let mut world = thin_wall();
    let pts = vec![Vec2::new(5.5, 9.0), Vec2::new(14.5, 9.0)];
    let drive = antnav::sim::DiffDrive::from_spec(&world.spec.robot, world.spec.cell);
    let scale = antnav::sim::robot::scale(&world.spec.robot, world.spec.cell);
    let params = antnav::sim::PurePursuitParams::scaled(scale, drive.max_wheel_speed);
    let speed = params.desired_speed;
    for stall in [30.0, 7.5] {
        let mut controller = antnav::sim::PurePursuit::new(pts.clone(), params.clone());
        let cfg = SimConfig {
            max_time: Some(1e12),
            stall_time: stall,
            ..SimConfig::default()
        };
        let o = antnav::sim::run_with_hook(
            &mut world,
            &pts,
            &drive,
            &mut controller,
            &cfg,
            speed,
            Some(&mut HoldForever),
        );
        // Held, so never "stuck"; not moving, so stalled once the stall time is over.
        assert_eq!(o.end_reason, EndReason::Stalled, "{o:?}");
        assert!((o.time_s - stall).abs() < 0.1, "{}", o.time_s);
        assert!(o.distance < 1e-6);
    }
}

#[test]
fn too_many_beams_or_movers_are_refused_with_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let w = crossing(&dir, "[robot.sensor]\nrange = 8\nbeams = 100000\n");
    let ran = expect(2, ["plan", &w]);
    assert!(ran.stderr.contains("cross.toml:12:9:"), "{}", ran.stderr);
    assert!(
        ran.stderr.contains("robot.sensor.beams: 1 to 4096"),
        "{}",
        ran.stderr
    );
    let movers: String = (0..1001)
        .map(|k| format!("[[movers]]\nshape = 'circle'\ncenter = [{}, 18]\nradius = 0.01\nvelocity = [0, 0]\n", 1.0 + k as f64 * 0.03))
        .collect();
    let w = crossing(&dir, &movers);
    let ran = expect(2, ["plan", &w]);
    assert!(
        ran.stderr.contains("movers: at most 1000"),
        "{}",
        ran.stderr
    );
    // At the 1001st mover: the world's nine lines, then five a mover.
    let at = ran.stderr.split("cross.toml:").nth(1).unwrap_or_default();
    let line: usize = at
        .split(':')
        .next()
        .unwrap_or_default()
        .parse()
        .unwrap_or(0);
    assert!((5010..5015).contains(&line), "{}", ran.stderr);
}

#[test]
fn the_trajectory_of_a_long_run_stays_bounded() {
    use antnav::sim::{MAX_TRAJECTORY_SAMPLES, SimConfig};
    assert_eq!(
        SimConfig::default().max_trajectory_samples,
        MAX_TRAJECTORY_SAMPLES
    );
    // A run of more steps than the cap keeps at most the cap, every stride-th step.
    let mut world = thin_wall();
    let path = antnav::Path::new(vec![Vec2::new(5.5, 9.0), Vec2::new(14.5, 9.0)]);
    let cfg = SimConfig {
        max_trajectory_samples: 200,
        ..SimConfig::default()
    };
    let o = antnav::Simulation::new(&mut world, &path, cfg).run();
    assert!(o.reached_goal && o.steps > 400, "{} steps", o.steps);
    assert!(o.trajectory.len() <= 202, "{}", o.trajectory.len());
    assert!(o.trajectory_stride >= 2);
    let w = &o.trajectory;
    let dt = w[w.len() - 2].t - w[w.len() - 3].t;
    assert!(
        (dt - o.trajectory_stride as f64 / 60.0).abs() < 1e-9,
        "{dt}"
    );
    // It ends where the run ended.
    let last = w[w.len() - 1].t;
    assert!((last - o.time_s).abs() < 1e-9, "{last} {}", o.time_s);
}

#[test]
fn the_exact_gate_holds_a_point_robot_off_the_walls_too() {
    // Radius and safety 0: "radius + safety less the tolerance" is below 0, so the gate asks
    // for a clearance above 0 instead: a path through the wall is still caught.
    let mut spec = thin_wall().spec.clone();
    spec.robot = RobotSpec::disc(0.0, 0.0);
    let world = World::new(spec).unwrap();
    let grid = antnav::Grid::from_world(&world);
    let (s, g) = (world.spec.start, world.spec.goal);
    let mut r = antnav::Planner::on_grid(&world, &grid, HacoConfig::default())
        .unwrap()
        .run(s, g)
        .report;
    assert!(r.found && thin_wall_clearance(&r.path.points) > 0.0);
    r.path = antnav::Path::new(vec![s, g]);
    r.min_clearance = Some(world.path_clearance(&[s, g]));
    planner::exact_gate(&world, &grid, (s, g), &mut r);
    assert!(r.found && r.repaired, "{r:?}");
    assert!(thin_wall_clearance(&r.path.points) > 0.0);
}

#[test]
fn an_event_held_back_for_landing_on_the_robot_does_not_hold_back_the_others() {
    // [a box on the start, a crate on the path], both at t = 0: the box waits for the first
    // step (a collision then), the crate is in the world the --path is checked against.
    let dir = tempfile::tempdir().unwrap();
    let w = crossing(&dir, "");
    let scen = write(
        &dir,
        "s.toml",
        &format!(
            "world = {w:?}\n\
             [[events]]\nat = 0.0\nadd = {{ shape = \"circle\", center = [2.0, 10.0], radius = 0.5, name = \"box\" }}\n\
             [[events]]\nat = 0.0\nadd = {{ shape = \"rectangle\", center = [20.0, 10.0], size = [1.0, 4.0], name = \"crate\" }}\n"
        ),
    );
    let path = write(&dir, "p.csv", "x,y\n2,10\n38,10\n");
    let ran = expect(4, ["simulate", &scen, "--path", &path, "--json"]);
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap();
    assert_eq!(v["validation"]["verdict"], "collision", "{}", ran.stdout);
    assert_eq!(
        v["validation"]["collisions"][0]["obstacle"], "crate",
        "{}",
        ran.stdout
    );
    // The box came at the first step, on the robot: a collision.
    assert!(
        v["collisions"]
            .as_array()
            .unwrap()
            .iter()
            .any(|c| c["obstacle"] == "box"),
        "{}",
        ran.stdout
    );
}
