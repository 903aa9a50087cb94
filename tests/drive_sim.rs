//! The car-like and omnidirectional drives in the simulation (issue #36): driven in rapier
//! along paths built here, in an empty world, with the same collision checks as the
//! differential drive; and the differential drive's outcome unchanged.

use crate::common;

use std::f64::consts::{FRAC_PI_2, PI};

use antnav::math::Vec2;
use antnav::sim::{HolonomicPursuit, SimOutcome, Vehicle};
use antnav::world::{CarSpec, DriveSpec, Footprint, OmniSpec, WorldSpec};
use antnav::{RobotSpec, SimConfig, Simulation, World};

/// The car of these tests: a disc of radius 0.5, axle 1, minimum turning radius 2.
const R_MIN: f64 = 2.0;

/// Relative slack on the driven curvature 1 / R_MIN. With no contact, rapier moves the body
/// each step by its velocity (along the step's starting heading) and turns it by its yaw
/// rate, so a step's heading change over its length is the model's ω / v = tan(δ) / L
/// exactly but for rounding: positions of about 10 and headings rounded at 1e-16, over a
/// step of at least 5e-4 (the first, from rest), leave under 1e-12. A thousand times that
/// still catches a curvature over the limit by a millionth.
const CURVATURE_SLACK: f64 = 1e-9;

fn car(reverse: bool) -> RobotSpec {
    RobotSpec {
        drive: DriveSpec::Ackermann(CarSpec {
            reverse,
            ..CarSpec::with_radius(1.0, R_MIN)
        }),
        ..RobotSpec::disc(0.5, 0.0)
    }
}

/// A 20 x 20 world with nothing in it but its border.
fn empty() -> World {
    let mut spec = WorldSpec::new("empty", 20.0, 20.0);
    spec.cell = 0.25;
    World::new(spec).unwrap()
}

/// Points every `step` from `a` to `b` (both included).
fn line(a: Vec2, b: Vec2, step: f64) -> Vec<Vec2> {
    let n = (a.distance(b) / step).ceil().max(1.0) as usize;
    (0..=n).map(|k| a.lerp(b, k as f64 / n as f64)).collect()
}

/// Points every `step` along the arc of `centre` and `radius` from angle `a0` to `a1`.
fn arc(centre: Vec2, radius: f64, a0: f64, a1: f64, step: f64) -> Vec<Vec2> {
    let n = ((a1 - a0).abs() * radius / step).ceil().max(1.0) as usize;
    (0..=n)
        .map(|k| {
            let a = a0 + (a1 - a0) * k as f64 / n as f64;
            centre + Vec2::new(a.cos(), a.sin()) * radius
        })
        .collect()
}

/// `pieces` joined, each joint point once.
fn join(pieces: &[Vec<Vec2>]) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = Vec::new();
    for p in pieces {
        let skip = usize::from(out.last().is_some_and(|l| l.distance(p[0]) < 1e-9));
        out.extend_from_slice(&p[skip..]);
    }
    out
}

/// A straight of 5, a quarter turn left of radius 3 sampled every 5 cm, a straight of 5.
fn bend() -> Vec<Vec2> {
    join(&[
        line(Vec2::new(2.0, 2.0), Vec2::new(7.0, 2.0), 0.05),
        arc(Vec2::new(7.0, 5.0), 3.0, -FRAC_PI_2, 0.0, 0.05),
        line(Vec2::new(10.0, 5.0), Vec2::new(10.0, 10.0), 0.05),
    ])
}

/// Forward 6 along +x, a cusp at (8, 5), then backwards on a quarter arc of radius 3 into
/// (5, 2), where the car faces +y: a parking manoeuvre.
fn parking() -> Vec<Vec2> {
    join(&[
        line(Vec2::new(2.0, 5.0), Vec2::new(8.0, 5.0), 0.05),
        arc(Vec2::new(8.0, 2.0), 3.0, FRAC_PI_2, PI, 0.05),
    ])
}

fn drive(world: &mut World, path: &[Vec2], robot: RobotSpec) -> SimOutcome {
    Simulation::new(
        world,
        &antnav::Path::new(path.to_vec()),
        SimConfig::default(),
    )
    .with_robot(robot)
    .unwrap()
    .run()
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// The largest curvature of the driven trajectory, from consecutive samples (heading change
/// over distance, steps shorter than 1e-6 left out: a stop), and the largest from the
/// recorded steering angle (tan(δ) / L, L = 1).
fn driven_curvature(out: &SimOutcome) -> (f64, f64) {
    let t = &out.trajectory;
    let from_motion = t
        .windows(2)
        .filter_map(|w| {
            let ds = Vec2::new(w[0].x, w[0].y).distance(Vec2::new(w[1].x, w[1].y));
            (ds > 1e-6).then(|| wrap(w[1].heading - w[0].heading).abs() / ds)
        })
        .fold(0.0, f64::max);
    let from_steer = out
        .drive_trace
        .iter()
        .map(|d| d.steer.tan().abs())
        .fold(0.0, f64::max);
    (from_motion, from_steer)
}

#[test]
fn a_car_drives_a_curvature_bounded_bend_within_its_turning_radius() {
    let mut world = empty();
    let path = bend();
    let out = drive(&mut world, &path, car(false));
    assert!(out.reached_goal(), "{:?}", out.end_reason);
    assert!(out.collisions().is_empty(), "{:?}", out.collisions());
    assert_eq!(out.drive_trace.len(), out.trajectory.len());
    let end = out.trajectory.last().unwrap();
    assert!(Vec2::new(end.x, end.y).distance(Vec2::new(10.0, 10.0)) <= 0.25 + 1e-9);
    let (motion, steer) = driven_curvature(&out);
    let limit = (1.0 + CURVATURE_SLACK) / R_MIN;
    assert!(motion <= limit, "driven curvature {motion} > 1/{R_MIN}");
    assert!(steer <= limit, "steered curvature {steer} > 1/{R_MIN}");
    // It did turn: the arc's 1/3, a little more entering it (0.345).
    assert!(motion > 0.3, "{motion}");
    assert!(out.trajectory.iter().all(|s| s.v >= 0.0));
    // A car never turns in place: no yaw at rest.
    assert!(out.trajectory.iter().all(|s| s.v != 0.0 || s.omega == 0.0));
    assert!(out.max_tracking_error < 0.2, "{}", out.max_tracking_error);
}

#[test]
fn a_sharp_corner_is_driven_at_the_tightest_turn_and_no_tighter() {
    // A polyline with a right angle asks for more than a car can turn: it goes round on its
    // tightest arc, forward, without turning in place, and gets to the goal.
    let mut world = empty();
    let path = vec![
        Vec2::new(2.0, 2.0),
        Vec2::new(12.0, 2.0),
        Vec2::new(12.0, 14.0),
    ];
    let out = drive(&mut world, &path, car(false));
    assert!(out.reached_goal(), "{:?}", out.end_reason);
    assert!(out.collisions().is_empty());
    let (motion, steer) = driven_curvature(&out);
    let limit = (1.0 + CURVATURE_SLACK) / R_MIN;
    assert!(motion <= limit && steer <= limit, "{motion} {steer}");
    assert!(motion > 0.999 / R_MIN, "the limit binds: {motion}");
    assert!(out.trajectory.iter().all(|s| s.v >= 0.0));
}

#[test]
fn a_car_that_may_reverse_drives_a_cusp_to_its_end() {
    let mut world = empty();
    let path = parking();
    let out = drive(&mut world, &path, car(true));
    assert!(out.reached_goal(), "{:?}", out.end_reason);
    assert!(out.collisions().is_empty());
    let t = &out.trajectory;
    let first_back = t.iter().position(|s| s.v < 0.0).expect("it reversed");
    assert!(t[..first_back].iter().all(|s| s.v >= 0.0));
    assert!(t[first_back..].iter().all(|s| s.v <= 0.0));
    // It stopped at the cusp (8, 5) before backing.
    let stop = &t[first_back - 1];
    assert_eq!(stop.v, 0.0);
    assert!(
        Vec2::new(stop.x, stop.y).distance(Vec2::new(8.0, 5.0)) < 0.05,
        "{stop:?}"
    );
    let end = t.last().unwrap();
    assert!(Vec2::new(end.x, end.y).distance(Vec2::new(5.0, 2.0)) <= 0.25 + 1e-9);
    // Facing +y within 15 degrees: the goal tolerance stops it 0.25 short of the arc's end,
    // where the path's own heading is 5 degrees short of +y, and the pursuit lags a little.
    assert!(
        (end.heading - FRAC_PI_2).abs() < 15f64.to_radians(),
        "{end:?}"
    );
    let (motion, steer) = driven_curvature(&out);
    let limit = (1.0 + CURVATURE_SLACK) / R_MIN;
    assert!(motion <= limit && steer <= limit, "{motion} {steer}");
}

#[test]
fn without_reverse_a_car_never_drives_backward() {
    // Facing away from its path: with reverse it backs along it; without, it drives
    // forward round a loop (of radius >= 2) and on to the goal.
    let path = line(Vec2::new(5.0, 10.0), Vec2::new(15.0, 10.0), 0.05);
    let facing_away = |reverse: bool| RobotSpec {
        start_heading_deg: Some(180.0),
        ..car(reverse)
    };
    let mut world = empty();
    let backed = drive(&mut world, &path, facing_away(true));
    assert!(backed.reached_goal());
    assert!(backed.trajectory.iter().skip(1).all(|s| s.v < 0.0));
    let out = drive(&mut world, &path, facing_away(false));
    assert!(out.reached_goal(), "{:?}", out.end_reason);
    assert!(out.collisions().is_empty());
    assert!(out.trajectory.iter().all(|s| s.v >= 0.0));
    let swing = out
        .trajectory
        .iter()
        .map(|s| (s.y - 10.0).abs())
        .fold(0.0, f64::max);
    assert!(swing > R_MIN, "turned on a loop: {swing}");
    // At full lock, and no tighter: the limit binds.
    let (motion, steer) = driven_curvature(&out);
    let limit = (1.0 + CURVATURE_SLACK) / R_MIN;
    assert!(motion <= limit && steer <= limit, "{motion} {steer}");
    assert!(motion > 0.999 / R_MIN, "{motion}");
    // The cusp path too: forward throughout, whatever becomes of it.
    let cusp = drive(&mut world, &parking(), car(false));
    assert!(cusp.trajectory.iter().all(|s| s.v >= 0.0));
}

#[test]
fn an_omni_robot_drives_sideways_holding_its_heading() {
    let robot = RobotSpec {
        drive: DriveSpec::Omni(OmniSpec::default()),
        start_heading_deg: Some(0.0),
        ..RobotSpec::disc(0.5, 0.0)
    };
    let mut world = empty();
    let path = vec![Vec2::new(5.0, 2.0), Vec2::new(5.0, 12.0)];
    let vehicle = Vehicle::from_spec(&robot, world.spec.cell);
    let params = vehicle.controller_params();
    let speed = params.desired_speed;
    let mut ctrl = HolonomicPursuit::new(path.clone(), params).holding(0.0);
    let out = antnav::sim::run_vehicle(
        &mut world,
        &path,
        vehicle,
        &mut ctrl,
        &SimConfig::default(),
        speed,
        None,
    );
    assert!(out.reached_goal(), "{:?}", out.end_reason);
    assert!(out.collisions().is_empty());
    assert!(out.trajectory.iter().all(|s| s.heading.abs() < 1e-12));
    assert!(out.trajectory.iter().all(|s| s.v.abs() < 1e-9));
    let sideways = out.drive_trace.iter().map(|d| d.vy).fold(0.0, f64::max);
    assert!(sideways > 0.9 * speed, "{sideways}");
    let end = out.trajectory.last().unwrap();
    assert!((end.y - 12.0).abs() <= 0.25 + 1e-9 && (end.x - 5.0).abs() < 1e-6);
    // Simulation's default for an omni base turns it along the path while it goes.
    let out = drive(&mut world, &path, robot);
    assert!(out.reached_goal());
    let end = out.trajectory.last().unwrap();
    assert!((end.heading - FRAC_PI_2).abs() < 0.01, "{end:?}");
}

#[test]
fn the_diff_drive_on_the_paper_world_is_unchanged() {
    // The README's run: 81.17 s, 4870 steps, 434.91 travelled.
    let (code, v) = common::run_json("simulate", &["worlds/paper.toml"]);
    assert_eq!(code, 0);
    assert_eq!(v["steps"], 4870);
    assert_eq!(v["time_s"].as_f64(), Some(81.1666666667));
    assert_eq!(v["distance"].as_f64(), Some(434.909169153));
    // The controller's JSON has no car keys for a differential drive.
    let c = v["controller"].as_object().unwrap();
    assert!(!c.contains_key("min_turning_radius") && !c.contains_key("reverse"));
}

#[test]
fn simulate_drives_a_world_files_car_with_the_car_follower() {
    // `[robot] drive = "ackermann"` in the file: the job's controller is the car's (its
    // turning radius in the JSON), its top speed caps the cruise speed, and the bend is
    // driven to the goal.
    let dir = tempfile::tempdir().unwrap();
    let world = common::write(
        &dir,
        "car.toml",
        "name = \"car\"\nwidth = 20.0\nheight = 20.0\ncell = 0.25\nstart = [2.0, 2.0]\n\
         goal = [10.0, 10.0]\n\n[robot]\nradius = 0.5\nsafety = 0.2\ndrive = \"ackermann\"\n\
         axle_distance = 1.0\nmin_turning_radius = 2.0\nmax_speed = 1.5\n",
    );
    let pts: Vec<[f64; 2]> = bend().iter().map(|p| [p.x, p.y]).collect();
    let path = common::write(&dir, "bend.json", &serde_json::to_string(&pts).unwrap());
    let (code, v) = common::run_json(
        "simulate",
        &[&world, "--path", &path, "--cruise-speed", "3"],
    );
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["end_reason"], "goal_reached");
    assert_eq!(v["controller"]["min_turning_radius"].as_f64(), Some(2.0));
    assert_eq!(v["controller"]["desired_speed"].as_f64(), Some(1.5));
    let warned = v["warnings"].as_array().unwrap();
    assert!(
        warned.iter().any(|w| w
            .as_str()
            .unwrap()
            .contains("above the robot's top speed 1.5")),
        "{warned:?}"
    );
}

/// The largest sideways share of a step's motion of the reference point (sideways over
/// distance, steps shorter than 1e-6 left out).
fn sideways_share(out: &SimOutcome) -> f64 {
    out.trajectory
        .windows(2)
        .filter_map(|w| {
            let d = Vec2::new(w[1].x - w[0].x, w[1].y - w[0].y);
            let h = w[0].heading;
            let side = -d.x * h.sin() + d.y * h.cos();
            (d.length() > 1e-6).then(|| side.abs() / d.length())
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_car_with_a_footprint_ahead_of_its_axle_turns_about_the_axle() {
    // The body's centre of mass is 0.6 ahead of the rear axle, where rapier turns it: the
    // run drives it so that the axle's middle still moves along the heading (a share of
    // 1e-7 sideways, rapier's linearised turn; 0.24 if the offset were not made up for)
    // and the driven curvature stays within the car's.
    let fp = Footprint::polygon(
        &[
            Vec2::new(1.6, 0.5),
            Vec2::new(1.6, -0.5),
            Vec2::new(-0.4, -0.5),
            Vec2::new(-0.4, 0.5),
        ],
        0.0,
    )
    .unwrap();
    let robot = car(false).with_footprint(fp);
    let mut world = empty();
    let out = drive(&mut world, &bend(), robot);
    assert!(out.reached_goal(), "{:?}", out.end_reason);
    assert!(out.collisions().is_empty());
    let side = sideways_share(&out);
    assert!(side < 1e-5, "the axle slid sideways: {side}");
    let (motion, steer) = driven_curvature(&out);
    let limit = (1.0 + CURVATURE_SLACK) / R_MIN;
    assert!(motion <= limit && steer <= limit, "{motion} {steer}");
    assert!(motion > 0.3, "{motion}");
    assert!(out.max_tracking_error < 0.2, "{}", out.max_tracking_error);
}

#[test]
fn the_shipped_car_worlds_are_driven_to_their_goals_within_the_turning_radius() {
    // The tugger (forward only, 90-degree aisles) and the parking manoeuvre (one reversal),
    // planned and driven by `simulate`: the goal, no collision, the trajectory's curvature
    // (heading change over distance, from the CSV) within 1 / the turning radius.
    let dir = tempfile::tempdir().unwrap();
    for (world, reversals) in [("worlds/tugger.toml", 0), ("worlds/parking.toml", 1)] {
        let csv = dir.path().join("run.csv");
        let (code, v) =
            common::run_json("simulate", &[world, "--trajectory", csv.to_str().unwrap()]);
        assert_eq!(code, 0, "{world}: {}", v["end_reason"]);
        assert_eq!(v["end_reason"], "goal_reached", "{world}");
        assert_eq!(v["collisions"].as_array().unwrap().len(), 0, "{world}");
        let r = v["controller"]["min_turning_radius"].as_f64().unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        let rows: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        // t,x,y,heading,v,omega,clearance
        let mut kappa: f64 = 0.0;
        let mut flips = 0;
        for w in rows.windows(2) {
            let ds = Vec2::new(w[0][1], w[0][2]).distance(Vec2::new(w[1][1], w[1][2]));
            if ds > 1e-6 {
                kappa = kappa.max(wrap(w[1][3] - w[0][3]).abs() / ds);
            }
            if w[1][4] < 0.0 && w[0][4] >= 0.0 {
                flips += 1;
            }
        }
        assert!(
            kappa <= (1.0 + CURVATURE_SLACK) / r,
            "{world}: curvature {kappa} > 1/{r}"
        );
        assert!(
            kappa > 0.9 / r,
            "{world}: it turned near its limit: {kappa}"
        );
        assert_eq!(flips, reversals, "{world}");
    }
}
