//! Plans a car-like robot can drive (issue #36): the smoother, the Hybrid-A* search and
//! `validate --drive`.
//!
//! The planner's claim for a car is a curve: arcs of curvature at most 1 / R between the
//! path's poses, each keeping `safety` for the robot's body. The sweep here rebuilds that
//! curve from `plan`'s poses alone (the arc from each pose to the next is fixed by the two
//! headings and the chord) and checks it with this file's own f64 geometry (the footprint
//! geometry of `footprint_exact`, a Lipschitz branch and bound along each arc), for every
//! planner.

use std::f64::consts::PI;

use antnav::math::Vec2;
use antnav::planner::Algo;
use antnav::validate::{Checks, Validator, Verdict as Valid};
use antnav::world::{CarSpec, DriveSpec};
use antnav::{PlanConfig, Planner, RobotSpec, World};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::footprint_exact::{
    Geom, Verdict, decide, dist, free_point, place, pose_border, pose_obstacle, random_footprint,
    random_obstacle, sweep_count, v2,
};

/// One arc rebuilt from two consecutive poses: start, signed curvature, signed length.
#[derive(Debug, Clone, Copy)]
struct CarArc {
    at: Vec2,
    yaw: f64,
    kappa: f64,
    len: f64,
}

impl CarArc {
    /// The pose after `t` of it, by the circle's centre (not antnav's chord form).
    fn at(&self, t: f64) -> (Vec2, f64) {
        let s = t * self.len;
        if self.kappa == 0.0 {
            return (self.at + v2(self.yaw.cos(), self.yaw.sin()) * s, self.yaw);
        }
        let r = 1.0 / self.kappa;
        let c = self.at + v2(-self.yaw.sin(), self.yaw.cos()) * r;
        let yaw = self.yaw + self.kappa * s;
        (c + v2(yaw.sin(), -yaw.cos()) * r, yaw)
    }
}

/// The arc from pose `a` to pose `b`, if the two are joined by one (the chord's direction
/// the mean of the headings, forwards or backwards), with how far `b` is from its end.
fn arc_between(a: [f64; 3], b: [f64; 3]) -> (CarArc, f64) {
    let (p, q) = (v2(a[0], a[1]), v2(b[0], b[1]));
    let d = q - p;
    let chord = d.length();
    let turn = (b[2] - a[2] + PI).rem_euclid(2.0 * PI) - PI;
    let back = d.dot(v2(a[2].cos(), a[2].sin())) < 0.0;
    // s = chord (θ/2) / sin(θ/2), θ the turn; κ = θ / s.
    let half = 0.5 * turn;
    let s = if half.abs() < 1e-9 {
        chord
    } else {
        chord * half / half.sin()
    };
    let len = if back { -s } else { s };
    // A turn of a rounding error is a straight line (a circle of radius 1e15 is not one
    // this geometry can place).
    let kappa = if s <= 0.0 {
        f64::INFINITY
    } else if turn.abs() <= 1e-12 {
        0.0
    } else {
        turn / len
    };
    let arc = CarArc {
        at: p,
        yaw: a[2],
        kappa,
        len,
    };
    let end = if kappa.is_finite() { arc.at(1.0).0 } else { p };
    (arc, dist(end, q))
}

/// The body a sweep world's car has.
#[derive(Debug, Clone)]
enum Shape {
    Disc(f64),
    Outline(Vec<Vec2>),
}

/// The body's distance to the obstacles and the border at a pose, by this geometry.
fn body_distance(
    shape: &Shape,
    obstacles: &[Geom],
    (w, h): (f64, f64),
    (p, yaw): (Vec2, f64),
) -> f64 {
    match shape {
        Shape::Disc(r) => {
            let border = p.x.min(w - p.x).min(p.y).min(h - p.y) - r;
            obstacles
                .iter()
                .map(|o| match o {
                    Geom::Poly(q) => crate::footprint_exact::point_region(p, q) - r,
                    Geom::Circle(c, rr) => dist(p, *c) - rr - r,
                })
                .fold(border, f64::min)
                .max(0.0)
        }
        Shape::Outline(fp) => obstacles
            .iter()
            .map(|o| pose_obstacle(fp, p, yaw, o))
            .fold(pose_border(fp, p, yaw, w, h), f64::min)
            .max(0.0),
    }
}

fn reach(shape: &Shape) -> f64 {
    match shape {
        Shape::Disc(r) => *r,
        Shape::Outline(fp) => fp.iter().map(|p| p.length()).fold(0.0, f64::max),
    }
}

/// What the independent check of one plan found.
#[derive(Debug, Default)]
struct Checked {
    arcs: usize,
    /// Arcs this geometry proves within the margin (by more than the band).
    hits: Vec<String>,
    /// Poses not joined by an arc (a corner, a turn in place, a sideways step).
    broken: Vec<String>,
    /// Arcs tighter than the car may turn.
    tight: Vec<String>,
}

/// Check a plan's poses as a car's curve (see the module docs).
fn check_plan(
    poses: &[[f64; 3]],
    shape: &Shape,
    obstacles: &[Geom],
    (w, h): (f64, f64),
    (safety, radius): (f64, f64),
) -> Checked {
    let size = w.max(h);
    let band = 1e-9 * size;
    let mut out = Checked::default();
    for (i, pair) in poses.windows(2).enumerate() {
        let (arc, miss) = arc_between(pair[0], pair[1]);
        out.arcs += 1;
        if !arc.kappa.is_finite() || miss > 1e-9 * size {
            out.broken.push(format!(
                "poses {i}-{}: {pair:?} (end off by {miss:e})",
                i + 1
            ));
            continue;
        }
        if arc.kappa.abs() > (1.0 + 1e-6) / radius {
            out.tight
                .push(format!("arc {i}: curvature {} over 1/{radius}", arc.kappa));
        }
        let f = |t: f64| body_distance(shape, obstacles, (w, h), arc.at(t));
        let lip = arc.len.abs() * (1.0 + arc.kappa.abs() * reach(shape));
        if decide(&f, lip, safety, band, 100_000) == Verdict::Hit {
            out.hits
                .push(format!("arc {i} from {:?}: {arc:?}", pair[0]));
        }
    }
    out
}

/// A random car world: its TOML, obstacles, body, safety and turning radius.
struct CarWorld {
    toml: String,
    obstacles: Vec<Geom>,
    shape: Shape,
    w: f64,
    h: f64,
    safety: f64,
    radius: f64,
}

fn random_car_world(rng: &mut ChaCha8Rng) -> Option<CarWorld> {
    let (w, h) = (rng.random_range(12.0..30.0), rng.random_range(10.0..25.0));
    let mut obstacles = Vec::new();
    let mut tomls = Vec::new();
    for _ in 0..rng.random_range(2..9) {
        let (t, g) = random_obstacle(rng, w, h);
        tomls.push(t);
        obstacles.push(g);
    }
    let start = free_point(rng, w, h, &obstacles)?;
    let goal = free_point(rng, w, h, &obstacles)?;
    let safety = rng.random_range(0.0..0.15);
    let radius = rng.random_range(0.6..3.0);
    let (shape, body) = if rng.random_bool(0.5) {
        let r = rng.random_range(0.1..0.4);
        (Shape::Disc(r), format!("radius = {r:?}\n"))
    } else {
        let (fp, _) = random_footprint(rng);
        // Cars are small against their worlds here: a footprint scaled to at most 1.2 m.
        let k = 0.6 / fp.iter().map(|p| p.length()).fold(0.0, f64::max).max(0.6);
        let fp: Vec<Vec2> = fp.iter().map(|p| *p * k).collect();
        let pts: Vec<String> = fp
            .iter()
            .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
            .collect();
        (
            Shape::Outline(fp),
            format!("footprint = [{}]\n", pts.join(", ")),
        )
    };
    let reverse = rng.random_bool(0.5);
    let heading = rng.random_range(-180.0..180.0);
    let goal_heading = if rng.random_bool(0.5) {
        format!("goal_heading_deg = {:?}\n", rng.random_range(-180.0..180.0))
    } else {
        String::new()
    };
    let mut toml = format!(
        "name = 'car'\nwidth = {w:?}\nheight = {h:?}\ncell = 0.25\nstart = [{:?}, {:?}]\n\
         goal = [{:?}, {:?}]\n[robot]\n{body}safety = {safety:?}\ndrive = 'ackermann'\n\
         axle_distance = 1.0\nmin_turning_radius = {radius:?}\nreverse = {reverse}\n\
         start_heading_deg = {heading:?}\n{goal_heading}",
        start.x, start.y, goal.x, goal.y
    );
    for t in &tomls {
        toml.push('\n');
        toml.push_str(t);
    }
    Some(CarWorld {
        toml,
        obstacles,
        shape,
        w,
        h,
        safety,
        radius,
    })
}

/// Issue #36: every planner's car path, rebuilt from its poses alone, is a curve of
/// curvature at most 1 / R that keeps `safety` for the body, by an independent geometry;
/// and a path found starts at the start with the start heading and ends at the goal.
#[test]
fn car_paths_of_every_planner_are_drivable_and_clear_by_an_independent_geometry() {
    let worlds = sweep_count("CAR_PLAN_WORLDS", 24);
    let mut rng = ChaCha8Rng::seed_from_u64(36);
    let algos = [Algo::Haco, Algo::Astar, Algo::Thetastar, Algo::Optimal];
    let (mut found, mut tried, mut arcs) = (0usize, 0usize, 0usize);
    let mut stages = std::collections::BTreeMap::<String, usize>::new();
    let mut failures = Vec::new();
    let mut made = 0;
    while made < worlds {
        let Some(cw) = random_car_world(&mut rng) else {
            continue;
        };
        let Ok(world) = World::from_toml(&cw.toml, None) else {
            continue;
        };
        made += 1;
        for algo in algos {
            let config = PlanConfig {
                algo,
                time_limit: Some(5.0),
                ..PlanConfig::default()
            };
            let planner = Planner::new(&world, config).expect("a planner");
            tried += 1;
            let Ok(plan) = planner.plan(world.start(), world.goal()) else {
                continue;
            };
            found += 1;
            let drive = plan
                .report
                .drive
                .as_ref()
                .expect("a car's plan reports its drive");
            *stages
                .entry(drive.stage.unwrap_or("none").to_string())
                .or_default() += 1;
            let poses = &plan.report.poses;
            assert_eq!(poses.len(), plan.path.points.len());
            let first = poses[0];
            let last = poses[poses.len() - 1];
            let heading = world.spec.robot.start_heading_deg.unwrap().to_radians();
            assert!(
                dist(v2(first[0], first[1]), world.start()) == 0.0
                    && ((first[2] - heading + PI).rem_euclid(2.0 * PI) - PI).abs() < 1e-9,
                "{first:?}"
            );
            assert!(dist(v2(last[0], last[1]), world.goal()) < 1e-9 * cw.w.max(cw.h));
            if let Some(g) = world.spec.robot.goal_heading_deg {
                assert!(((last[2] - g.to_radians() + PI).rem_euclid(2.0 * PI) - PI).abs() < 1e-6);
            }
            let c = check_plan(
                poses,
                &cw.shape,
                &cw.obstacles,
                (cw.w, cw.h),
                (cw.safety, cw.radius),
            );
            arcs += c.arcs;
            if !(c.hits.is_empty() && c.broken.is_empty() && c.tight.is_empty()) {
                failures.push(format!(
                    "{algo:?} stage {:?}: hits {:?} broken {:?} tight {:?}\n{}",
                    drive.stage,
                    &c.hits[..c.hits.len().min(3)],
                    &c.broken[..c.broken.len().min(3)],
                    &c.tight[..c.tight.len().min(3)],
                    cw.toml
                ));
            }
        }
    }
    println!("car plans: {found} of {tried} found, {arcs} arcs checked, stages {stages:?}");
    assert!(
        failures.is_empty(),
        "{} unsafe or undrivable:\n{}",
        failures.len(),
        failures[0]
    );
    // The sweep is not vacuous: most problems are solved, by both stages.
    assert!(found * 2 >= tried, "{found} of {tried}");
    assert!(arcs > 1000, "{arcs}");
}

/// The check above catches what it must: a pose moved into an obstacle, a polyline corner
/// (a turn in place), and an arc tighter than the car turns.
#[test]
fn the_car_path_check_catches_a_collision_a_corner_and_a_tight_turn() {
    let wall = Geom::Poly(vec![v2(4.0, 4.0), v2(6.0, 4.0), v2(6.0, 6.0), v2(4.0, 6.0)]);
    let shape = Shape::Disc(0.2);
    let line =
        |y: f64| -> Vec<[f64; 3]> { (2..=18).map(|k| [0.5 * f64::from(k), y, 0.0]).collect() };
    let size = (10.0, 10.0);
    let clear = check_plan(
        &line(2.0),
        &shape,
        std::slice::from_ref(&wall),
        size,
        (0.1, 1.0),
    );
    assert!(clear.hits.is_empty() && clear.broken.is_empty() && clear.tight.is_empty());
    // Through the wall.
    let through = check_plan(
        &line(5.0),
        &shape,
        std::slice::from_ref(&wall),
        size,
        (0.1, 1.0),
    );
    assert!(!through.hits.is_empty());
    // Grazing within the margin (edge 0.05 from the wall, margin 0.1).
    let graze = check_plan(
        &line(3.75),
        &shape,
        std::slice::from_ref(&wall),
        size,
        (0.1, 1.0),
    );
    assert!(!graze.hits.is_empty());
    // A corner: along x, then up, the heading jumping at the corner.
    let corner = vec![
        [0.0, 1.0, 0.0],
        [2.0, 1.0, 0.0],
        [2.0, 1.0, PI / 2.0],
        [2.0, 3.0, PI / 2.0],
    ];
    assert!(
        !check_plan(&corner, &shape, &[], size, (0.1, 1.0))
            .broken
            .is_empty()
    );
    // A quarter circle of radius 1 sampled every 5 degrees: fine for R = 1, tight for 1.5.
    let quarter: Vec<[f64; 3]> = (0..=18)
        .map(|k| {
            let a = f64::from(k) * 5f64.to_radians();
            [5.0 + a.sin(), 2.0 - a.cos(), a]
        })
        .collect();
    assert!(
        check_plan(&quarter, &shape, &[], size, (0.1, 1.0))
            .tight
            .is_empty()
    );
    assert!(
        !check_plan(&quarter, &shape, &[], size, (0.1, 1.5))
            .tight
            .is_empty()
    );
    // A footprint on the same circle: its corners swing out; a wall beside the circle is
    // hit by the corner, not by the centre line.
    let fp = Shape::Outline(place(
        &[v2(0.8, 0.3), v2(0.8, -0.3), v2(-0.2, -0.3), v2(-0.2, 0.3)],
        v2(0.0, 0.0),
        0.0,
    ));
    let beside = Geom::Poly(vec![
        v2(6.25, 0.0),
        v2(7.0, 0.0),
        v2(7.0, 4.0),
        v2(6.25, 4.0),
    ]);
    assert!(
        check_plan(
            &quarter,
            &shape,
            std::slice::from_ref(&beside),
            size,
            (0.0, 1.0)
        )
        .hits
        .is_empty()
    );
    assert!(
        !check_plan(
            &quarter,
            &fp,
            std::slice::from_ref(&beside),
            size,
            (0.0, 1.0)
        )
        .hits
        .is_empty()
    );
}

/// The shipped examples: the tugger's path is smoothed from the polyline and drives
/// forwards only; the parking manoeuvre has exactly one reversal and ends facing out; both
/// pass `validate` for the world's car.
#[test]
fn the_tugger_and_the_parking_manoeuvre_are_planned_drivable() {
    for (file, reversals) in [("worlds/tugger.toml", 0usize), ("worlds/parking.toml", 1)] {
        let world = World::from_file(std::path::Path::new(file)).unwrap();
        let car = world.spec.robot.drive.car().unwrap().clone();
        let plan = Planner::new(&world, PlanConfig::default())
            .unwrap()
            .plan(world.start(), world.goal())
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        let d = plan.report.drive.clone().unwrap();
        assert_eq!(d.reversals.len(), reversals, "{file}: {d:?}");
        assert!(d.max_curvature.unwrap() <= 1.0 / car.min_turning_radius() + 1e-12);
        assert!(d.clearance.unwrap() > world.spec.robot.safety, "{d:?}");
        let yaws: Vec<f64> = plan.report.poses.iter().map(|p| p[2]).collect();
        let v = Validator::new(&world).validate(
            &plan.path.points,
            &Checks {
                headings: Some(yaws),
                ..Checks::default()
            },
        );
        assert_eq!(v.verdict, Valid::Valid, "{file}: {:?}", v.problems);
        // The dense samples of a car's curve are not "short segments".
        assert!(
            v.warnings.iter().all(|w| !w.contains("short segment")),
            "{:?}",
            v.warnings
        );
        let dc = v.drive.unwrap();
        assert_eq!(dc.reversals.len(), reversals, "{file}");
        assert!(dc.max_curvature <= 1.0 / car.min_turning_radius() * (1.0 + 1e-6));
        // The same world's robot turning in place plans a polyline a car cannot drive.
        let diff = RobotSpec {
            drive: DriveSpec::Diff,
            ..world.spec.robot.clone()
        };
        let poly = Planner::for_robot(&world, diff, PlanConfig::default())
            .unwrap()
            .plan(world.start(), world.goal())
            .unwrap();
        let v = Validator::new(&world).validate(&poly.path.points, &Checks::default());
        assert_eq!(v.verdict, Valid::Infeasible, "{file}: {:?}", v.problems);
    }
}

/// A car whose turning circle fits nowhere in the world gets no path, said so: never a path
/// it cannot drive.
#[test]
fn a_car_that_cannot_turn_in_the_world_gets_no_path_and_is_told_why() {
    let toml = "name = 'narrow'\nwidth = 12\nheight = 6\ncell = 0.1\nstart = [2, 1.5]\n\
                goal = [2, 4.5]\n[robot]\nradius = 0.3\nsafety = 0.05\ndrive = 'ackermann'\n\
                axle_distance = 1.0\nmin_turning_radius = 8.0\nstart_heading_deg = 0\n\
                [[obstacles]]\nshape = 'rectangle'\ncenter = [5, 3]\nsize = [10, 1]\n";
    let world = World::from_toml(toml, None).unwrap();
    let planner = Planner::new(
        &world,
        PlanConfig {
            time_limit: Some(10.0),
            ..PlanConfig::default()
        },
    )
    .unwrap();
    let e = planner.plan(world.start(), world.goal()).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(
            e,
            antnav::NoPath::Undecided(_) | antnav::NoPath::TimedOut(_)
        ),
        "{e:?}"
    );
    assert!(
        text.contains("turning") && text.contains("radius 8"),
        "{text}"
    );
    // The same robot turning in place has a path.
    let diff = RobotSpec {
        drive: DriveSpec::Diff,
        ..world.spec.robot.clone()
    };
    assert!(
        Planner::for_robot(&world, diff, PlanConfig::default())
            .unwrap()
            .plan(world.start(), world.goal())
            .is_ok()
    );
}

fn car(radius: f64, reverse: bool) -> RobotSpec {
    RobotSpec {
        drive: DriveSpec::Ackermann(CarSpec {
            reverse,
            ..CarSpec::with_radius(1.0, radius)
        }),
        ..RobotSpec::disc(0.2, 0.1)
    }
}

fn open_world() -> World {
    World::from_toml(
        "name = 'open'\nwidth = 20\nheight = 20\ncell = 0.5\nstart = [2, 2]\ngoal = [18, 18]\n",
        None,
    )
    .unwrap()
}

fn check(robot: RobotSpec, pts: &[Vec2], yaws: Option<Vec<f64>>) -> antnav::validate::Validation {
    let world = open_world();
    let checks = Checks {
        start: pts.first().copied(),
        goal: pts.last().copied(),
        headings: yaws,
        optimum: false,
        ..Checks::default()
    };
    Validator::for_robot(&world, robot).validate(pts, &checks)
}

/// `validate`'s car checks, each catching its case and passing the drivable one.
#[test]
fn validate_tells_a_drivable_car_path_from_each_kind_of_undrivable_one() {
    // A quarter circle of radius 2 sampled every 2 degrees: drivable for R = 2, not 2.1.
    let arc: Vec<Vec2> = (0..=45)
        .map(|k| {
            let a = f64::from(k) * 2f64.to_radians();
            v2(10.0 + 2.0 * a.sin(), 8.0 - 2.0 * a.cos())
        })
        .collect();
    let ok = check(car(2.0, false), &arc, None);
    assert_eq!(ok.verdict, Valid::Valid, "{:?}", ok.problems);
    let d = ok.drive.unwrap();
    assert!((d.max_curvature - 0.5).abs() < 1e-9, "{}", d.max_curvature);
    let tight = check(car(2.1, false), &arc, None);
    assert_eq!(tight.verdict, Valid::Infeasible);
    assert!(
        tight.problems[0].contains("curvature 0.5000"),
        "{:?}",
        tight.problems
    );
    // A coarse right angle: the circle through its three points has radius 3.54, but it
    // strays a metre from the segments the clearance check swept.
    let corner = [v2(5.0, 5.0), v2(10.0, 5.0), v2(10.0, 10.0)];
    let v = check(car(3.0, false), &corner, None);
    assert_eq!(v.verdict, Valid::Infeasible);
    assert!(
        v.problems.iter().any(|p| p.contains("strays")),
        "{:?}",
        v.problems
    );
    // Out and back: a reversal, refused without `reverse`, listed with it.
    let back = [v2(5.0, 5.0), v2(8.0, 5.0), v2(6.0, 5.0)];
    let no = check(car(1.0, false), &back, None);
    assert_eq!(no.verdict, Valid::Infeasible);
    assert!(
        no.problems
            .iter()
            .any(|p| p.contains("reversal at point 1")),
        "{:?}",
        no.problems
    );
    let yes = check(car(1.0, true), &back, None);
    assert_eq!(yes.verdict, Valid::Valid, "{:?}", yes.problems);
    assert_eq!(yes.drive.unwrap().reversals, vec![1]);
    // A turn in place, as a path with headings gives it.
    let spin = [v2(5.0, 5.0), v2(8.0, 5.0), v2(8.0, 5.0), v2(8.0, 8.0)];
    let v = check(
        car(1.0, false),
        &spin,
        Some(vec![0.0, 0.0, PI / 2.0, PI / 2.0]),
    );
    assert!(
        v.problems
            .iter()
            .any(|p| p.contains("turn in place at point 1")),
        "{:?}",
        v.problems
    );
    // A heading jump: 90 degrees over 0.5 m, where R = 1 allows 28.96.
    let jump = [v2(5.0, 5.0), v2(5.5, 5.0), v2(9.0, 5.0)];
    let v = check(car(1.0, false), &jump, Some(vec![0.0, PI / 2.0, PI / 2.0]));
    assert!(
        v.problems
            .iter()
            .any(|p| p.contains("heading jump on segment 0")),
        "{:?}",
        v.problems
    );
    // The robot that turns in place is not held to any of it.
    let v = check(RobotSpec::disc(0.2, 0.1), &corner, None);
    assert_eq!(v.verdict, Valid::Valid);
    assert!(v.drive.is_none());
}

/// The command line: `validate --drive ackermann --min-turning-radius R` exits 7 on a
/// polyline with corners, 0 on the car's own plan; the JSON has `drive`.
#[test]
fn validate_with_a_turning_radius_exits_7_on_corners_and_0_on_a_car_plan() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("plan.json");
    let out = crate::common::antnav()
        .args(["plan", "worlds/paper.toml", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    std::fs::write(&plan, &out.stdout).unwrap();
    let v = crate::common::antnav()
        .args(["validate", "worlds/paper.toml"])
        .arg(&plan)
        .args([
            "--drive",
            "ackermann",
            "--min-turning-radius",
            "5",
            "--json",
        ])
        .output()
        .unwrap();
    assert_eq!(
        v.status.code(),
        Some(7),
        "{}",
        String::from_utf8_lossy(&v.stdout)
    );
    let j: serde_json::Value = serde_json::from_slice(&v.stdout).unwrap();
    let row = &j["paths"][0];
    assert_eq!(row["verdict"], "infeasible");
    assert_eq!(row["drive"]["min_turning_radius"], 5.0);
    // Without the flags the same path is valid for the robot that turns in place.
    let ok = crate::common::antnav()
        .args(["validate", "worlds/paper.toml"])
        .arg(&plan)
        .output()
        .unwrap();
    assert_eq!(ok.status.code(), Some(0));
    // The tugger's own plan passes for its own car.
    let tug = dir.path().join("tugger.json");
    let out = crate::common::antnav()
        .args(["plan", "worlds/tugger.toml", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    std::fs::write(&tug, &out.stdout).unwrap();
    let v = crate::common::antnav()
        .args(["validate", "worlds/tugger.toml"])
        .arg(&tug)
        .output()
        .unwrap();
    assert_eq!(
        v.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&v.stdout)
    );
    assert!(String::from_utf8_lossy(&v.stdout).contains("car: min turning radius 1.4281"));
    // Bad flags: exit 2 with the flag named.
    let bad = crate::common::antnav()
        .args(["validate", "worlds/paper.toml"])
        .arg(&plan)
        .args(["--drive", "ackermann"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--min-turning-radius"));
}

/// Issue #36, "measured": the shipped car examples reach their goals with 0 collisions, and
/// the driven path's curvature (heading change over distance between the trajectory's
/// samples, and the recorded steering angle) never exceeds 1 / the minimum turning radius;
/// the tugger never drives backwards, the parking car does, once.
#[test]
fn the_shipped_cars_drive_their_plans_within_their_turning_radius() {
    use antnav::runs::job::{JobOptions, run};
    for (file, reverses) in [("worlds/tugger.toml", false), ("worlds/parking.toml", true)] {
        let job = run(std::path::Path::new(file), &JobOptions::default()).unwrap();
        let out = job.outcome.as_ref().expect("a run");
        assert!(out.reached_goal(), "{file}: {:?}", out.end_reason);
        assert!(
            out.collisions().is_empty(),
            "{file}: {:?}",
            out.collisions()
        );
        let car = job.robot.drive.car().unwrap();
        let limit = 1.0 / car.min_turning_radius();
        let tr = &out.trajectory;
        assert_eq!(out.trajectory_stride, 1);
        let (mut worst, mut backwards, mut flips) = (0.0f64, 0usize, 0usize);
        let mut last_sign = 0.0;
        for w in tr.windows(2) {
            let ds = v2(w[1].x - w[0].x, w[1].y - w[0].y).length();
            let turn = ((w[1].heading - w[0].heading + PI).rem_euclid(2.0 * PI) - PI).abs();
            if ds > 1e-6 {
                worst = worst.max(turn / ds);
            } else {
                // Standing: a car does not turn.
                assert!(
                    turn < 1e-9,
                    "{file}: turned {turn} on the spot at t = {}",
                    w[1].t
                );
            }
            if w[1].v < -1e-9 {
                backwards += 1;
            }
            let sign = if w[1].v > 1e-6 {
                1.0
            } else if w[1].v < -1e-6 {
                -1.0
            } else {
                0.0
            };
            if sign != 0.0 {
                if last_sign != 0.0 && sign != last_sign {
                    flips += 1;
                }
                last_sign = sign;
            }
        }
        assert!(
            worst <= limit * (1.0 + 1e-6),
            "{file}: curvature {worst} over {limit}"
        );
        let steer = out
            .drive_trace
            .iter()
            .map(|d| d.steer.abs().tan() / car.axle_distance)
            .fold(0.0, f64::max);
        assert!(
            steer <= limit * (1.0 + 1e-9),
            "{file}: steering {steer} over {limit}"
        );
        assert!(
            worst > 0.5 * limit,
            "{file}: the run never turned ({worst})"
        );
        if reverses {
            assert!(
                backwards > 0 && flips == 1,
                "{file}: {backwards} steps back, {flips} flips"
            );
        } else {
            assert_eq!(backwards, 0, "{file}");
        }
    }
}

/// In a world with nothing in the way, a forwards-only car's plan is the Dubins optimum
/// between its start and goal poses, for every planner (the smoother's first try is the
/// direct curve); with reversing, it costs no more than the cheapest Reeds-Shepp word by the
/// same cost (reversing at twice the length, a cusp a turning radius).
#[test]
fn in_an_empty_world_a_car_plan_is_the_dubins_optimum() {
    use antnav::planner::car::{CarPath, connections};
    use antnav::world::motion::Pose;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..12 {
        let (s, g) = (
            v2(rng.random_range(20.0..30.0), rng.random_range(20.0..30.0)),
            v2(rng.random_range(30.0..40.0), rng.random_range(20.0..40.0)),
        );
        let (hs, hg) = (
            rng.random_range(-180.0..180.0),
            rng.random_range(-180.0..180.0),
        );
        let r = rng.random_range(1.0..4.0);
        for reverse in [false, true] {
            let toml = format!(
                "name = 'open'\nwidth = 60\nheight = 60\ncell = 0.5\nstart = [{:?}, {:?}]\n\
                 goal = [{:?}, {:?}]\n[robot]\nradius = 0.3\nsafety = 0.1\ndrive = 'ackermann'\n\
                 axle_distance = 1.0\nmin_turning_radius = {r:?}\nreverse = {reverse}\n\
                 start_heading_deg = {hs:?}\ngoal_heading_deg = {hg:?}\n",
                s.x, s.y, g.x, g.y
            );
            let world = World::from_toml(&toml, None).unwrap();
            let from = Pose::new(s, f64::to_radians(hs));
            let to = Pose::new(g, f64::to_radians(hg));
            let best: &CarPath = &connections(from, to, r, reverse)[0];
            for algo in [Algo::Haco, Algo::Astar, Algo::Thetastar] {
                let config = PlanConfig {
                    algo,
                    ..PlanConfig::default()
                };
                let plan = Planner::new(&world, config)
                    .unwrap()
                    .plan(s, g)
                    .unwrap_or_else(|e| panic!("{algo:?}: {e}\n{toml}"));
                // The report's length is the curve's (the polyline through its points is
                // shorter by the chords, at most 5e-5 of it).
                let got = plan.report.length.unwrap();
                let want = best.length();
                assert!(plan.length() <= got && plan.length() >= got * (1.0 - 5.1e-5));
                if reverse {
                    // The cost of the plan's curve (lengths from the JSON's drive report are
                    // the curve's) is at most the best word's: here they are the same curve.
                    assert!(
                        got <= want * (1.0 + 1e-9) || (got - want).abs() < 1e-9,
                        "{algo:?} {got} > {want}"
                    );
                } else {
                    assert!(
                        (got - want).abs() <= 1e-9 * want.max(1.0),
                        "{algo:?}: {got} against the Dubins optimum {want}\n{toml}"
                    );
                }
            }
        }
    }
}
