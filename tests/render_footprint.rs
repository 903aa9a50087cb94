//! A footprint robot's pictures and replay (issue #35): the track shows the polygon at each
//! drawn sample's heading, a plan picture shows it at the plan's poses, the replay's data
//! carries the outline; a round robot's pictures stay discs.

use antnav::render::{self, Scene};
use antnav::runs::job::{self, JobOptions, JobResult};
use std::path::Path;

fn run(world: &str) -> JobResult {
    job::run(Path::new(world), &JobOptions::default()).unwrap()
}

/// The points of every `<polyline>` drawn in `stroke` (as plotters writes it, `#RRGGBB`)
/// with `stroke-width="1"`, in pixels; not the legend's marks (two points each).
fn rings(svg: &str, stroke: &str) -> Vec<Vec<(f64, f64)>> {
    let tag = format!("stroke=\"{stroke}\" stroke-width=\"1\" points=\"");
    svg.match_indices(&tag)
        .map(|(i, _)| {
            let rest = &svg[i + tag.len()..];
            let pts = &rest[..rest.find('"').unwrap()];
            pts.split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect::<Vec<_>>()
        })
        .filter(|p| p.len() > 2)
        .collect()
}

/// The picture of a job's run: its plan's path under the robot's track.
fn run_svg(job: &JobResult, robot: &antnav::world::RobotSpec) -> String {
    let outcome = job.outcome.as_ref().expect("a run");
    let mut scene = Scene::new(&job.world, "footprint test");
    scene.robot = robot;
    scene.grid = Some(&job.grid);
    scene.path = &job.plan.path.points;
    scene.track = &outcome.trajectory;
    scene.collisions = &outcome.collisions;
    render::scene_svg(&scene).unwrap()
}

/// The data a replay page embeds.
fn replay_data(html: &str) -> serde_json::Value {
    let start = html.find("id=\"replay-data\">").unwrap() + "id=\"replay-data\">".len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

const TRACK: &str = "#00783C";
const PLAN: &str = "#1446C8";

/// Undirected line angle in [0, pi).
fn line_angle(a: f64) -> f64 {
    a.rem_euclid(std::f64::consts::PI)
}

#[test]
fn a_footprint_robot_is_drawn_as_its_polygon_at_its_heading() {
    let job = run("worlds/footprint_door.toml");
    assert!(job.robot.footprint.is_some());
    let outcome = job.outcome.as_ref().unwrap();
    let svg = run_svg(&job, &job.robot);
    let polys = rings(&svg, TRACK);
    assert!(polys.len() >= 6, "only {} footprints drawn", polys.len());
    // Each is the 1.2 x 0.6 rectangle, closed, its long side along the heading of the
    // sample it was drawn at (the first one: the run's first sample).
    let first_heading = outcome.trajectory[0].heading;
    for (k, p) in polys.iter().enumerate() {
        assert_eq!(p.len(), 5, "a rectangle, closed: {p:?}");
        assert_eq!(p[0], p[4]);
        let side = |i: usize| {
            let (a, b) = (p[i], p[i + 1]);
            ((b.0 - a.0).hypot(b.1 - a.1), (a.1 - b.1).atan2(b.0 - a.0))
        };
        let (l0, a0) = side(0);
        let (l1, a1) = side(1);
        let (long, short, along) = if l0 > l1 { (l0, l1, a0) } else { (l1, l0, a1) };
        assert!(
            (long / short - 2.0).abs() < 0.1,
            "sides {long} and {short} px: {p:?}"
        );
        if k == 0 {
            let d = (line_angle(along) - line_angle(first_heading)).abs();
            let d = d.min(std::f64::consts::PI - d);
            assert!(
                d < 0.05,
                "long side at {along} rad, heading {first_heading}"
            );
        }
    }
    // The headings drawn differ: the robot turns towards the door.
    let angles: Vec<f64> = polys
        .iter()
        .map(|p| line_angle((p[0].1 - p[1].1).atan2(p[1].0 - p[0].0)))
        .collect();
    let spread = angles.iter().cloned().fold(f64::MIN, f64::max)
        - angles.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread > 0.3, "the footprints all face one way: {angles:?}");
    assert!(svg.contains("robot track, footprint every"));

    // The same run drawn for the disc round it: rings of 33 points, no rectangles.
    let mut disc = job.robot.clone();
    disc.footprint = None;
    let round = run_svg(&job, &disc);
    let discs = rings(&round, TRACK);
    assert_eq!(discs.len(), polys.len());
    assert!(discs.iter().all(|r| r.len() == 33), "{discs:?}");
}

#[test]
fn a_plan_picture_shows_the_footprint_at_the_plans_poses() {
    let job = run("worlds/footprint_door.toml");
    let picture = |robot: &antnav::world::RobotSpec| {
        let mut scene = Scene::new(&job.world, "footprint plan");
        scene.robot = robot;
        scene.path = &job.plan.path.points;
        render::scene_svg(&scene).unwrap()
    };
    let svg = picture(&job.robot);
    let polys = rings(&svg, PLAN);
    assert!(
        polys.len() == job.plan.poses.len() || polys.len() == 2,
        "{} outlines for {} poses",
        polys.len(),
        job.plan.poses.len()
    );
    assert!(polys.iter().all(|p| p.len() == 5 && p[0] == p[4]));
    assert!(svg.contains("footprint at the"), "legend");
    // The first at the start: its centre is the first path point's pixel.
    let centre = |p: &[(f64, f64)]| {
        (
            p[..4].iter().map(|q| q.0).sum::<f64>() / 4.0,
            p[..4].iter().map(|q| q.1).sum::<f64>() / 4.0,
        )
    };
    let (s, g) = (centre(&polys[0]), centre(polys.last().unwrap()));
    // About 100 px a metre each way (1000 px for the 10 m world's width), y down: the
    // outlines' centres are as far apart as the start and the goal.
    let start = job.plan.path.points[0];
    let goal = *job.plan.path.points.last().unwrap();
    let (sx, sy) = (
        (g.0 - s.0) / (goal.x - start.x),
        (s.1 - g.1) / (goal.y - start.y),
    );
    assert!(
        (90.0..110.0).contains(&sx) && (90.0..110.0).contains(&sy),
        "start {s:?}, goal {g:?} px: {sx} and {sy} px a metre"
    );
    // A round robot's plan picture has none.
    let mut disc = job.robot.clone();
    disc.footprint = None;
    let round = picture(&disc);
    assert!(rings(&round, PLAN).is_empty());
    assert!(!round.contains("footprint at the"));
}

#[test]
fn the_replay_carries_the_outline_and_a_disc_robot_none() {
    let job = run("worlds/footprint_door.toml");
    let d = replay_data(&render::replay::run_page(&job).unwrap());
    let outline: Vec<[f64; 2]> = serde_json::from_value(d["world"]["footprint"].clone()).unwrap();
    let want: Vec<[f64; 2]> = job
        .robot
        .footprint
        .as_ref()
        .unwrap()
        .outline()
        .iter()
        .map(|p| [p.x, p.y])
        .collect();
    assert_eq!(outline, want);
    // The track has the headings the page turns it by.
    assert_eq!(
        d["track"]["heading"].as_array().unwrap().len(),
        d["track"]["x"].as_array().unwrap().len()
    );

    let round = run("worlds/clutter.toml");
    assert!(round.robot.footprint.is_none());
    let d = replay_data(&render::replay::run_page(&round).unwrap());
    assert!(d["world"]["footprint"].is_null(), "{}", d["world"]);
}
