//! Issue #13: `antnav validate` and `simulate --path`, each check against the bad case it
//! exists for and a good path that must pass; and the validator's verdict against an
//! independent f64 geometry written here, on random paths in random worlds.

use crate::common;

use common::{WALL, validate_json, write};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde_json::Value;

use antnav::math::Vec2;
use antnav::validate::{Checks, Verdict, validate};
use antnav::world::{Shape, World, WorldSpec};

fn row(doc: &Value) -> &Value {
    &doc["paths"][0]
}

#[test]
fn each_check_catches_its_bad_case_and_a_good_path_passes() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(&dir, "wall.toml", WALL);
    // Good: over the top of the wall.
    let good = write(&dir, "good.csv", "x,y\n2,4\n10,10\n18,4\n");
    let (code, doc) = validate_json(&[&w, &good]);
    assert_eq!(code, 0, "{doc}");
    assert_eq!(row(&doc)["verdict"], "valid");
    assert_eq!(row(&doc)["format"], "csv");
    let ratio = row(&doc)["length_ratio"].as_f64().unwrap();
    assert!((1.0..1.2).contains(&ratio), "{ratio}");
    // Through the thin wall between two far points.
    let thin = write(&dir, "thin.csv", "2,4\n18,4\n");
    let (code, doc) = validate_json(&[&w, &thin]);
    assert_eq!(code, 4, "{doc}");
    let c = &row(&doc)["collisions"][0];
    assert_eq!(c["obstacle"], "wall");
    assert_eq!(c["segment"], 0);
    assert!((c["point"][0].as_f64().unwrap() - 9.95).abs() < 1e-3, "{c}");
    assert!(c["depth"].as_f64().unwrap() > 0.3);
    // A clipped corner: the centre line passes the wall's top left corner (9.95, 9) at
    // |(8, 5.15) x (7.95, 5)| / |(8, 5.15)| = 0.0991, inside the radius 0.3.
    let clip = write(&dir, "clip.csv", "2,4\n10,9.15\n18,4\n");
    let (code, doc) = validate_json(&[&w, &clip]);
    assert_eq!(code, 4, "{doc}");
    let want = (8.0f64 * 5.0 - 5.15 * 7.95).abs() / (8.0f64.powi(2) + 5.15f64.powi(2)).sqrt();
    let mc = row(&doc)["min_clearance"].as_f64().unwrap();
    assert!((mc - want).abs() < 1e-3, "{mc} vs {want}");
    let depth = row(&doc)["collisions"][0]["depth"].as_f64().unwrap();
    assert!((depth - (0.3 - want)).abs() < 1e-3, "{depth}");
    // Outside the world.
    let out = write(&dir, "out.csv", "2,4\n10,13\n18,4\n");
    let (code, doc) = validate_json(&[&w, &out]);
    assert_eq!(code, 6, "{doc}");
    assert_eq!(row(&doc)["verdict"], "outside");
    assert_eq!(row(&doc)["first_outside"], 1);
    // Short of the goal, and off the start.
    let short = write(&dir, "short.csv", "2,4\n10,10\n16,4\n");
    let (code, doc) = validate_json(&[&w, &short]);
    assert_eq!(code, 6, "{doc}");
    assert_eq!(row(&doc)["verdict"], "disconnected");
    assert!((row(&doc)["goal_offset"].as_f64().unwrap() - 2.0).abs() < 1e-4);
    let (code, _) = validate_json(&[&w, &short, "--goal", "16,4"]);
    assert_eq!(code, 0, "--goal moves the goal");
    let (code, _) = validate_json(&[&w, &short, "--goal-tolerance", "2.5"]);
    assert_eq!(code, 0, "--goal-tolerance widens it");
    // A sharp turn is reported, and an error only when asked.
    let (code, doc) = validate_json(&[&w, &good, "--max-turn-deg", "60"]);
    assert_eq!(code, 7, "{doc}");
    assert_eq!(row(&doc)["verdict"], "infeasible");
    // Several paths: one row each, a summary, the worst code.
    let (code, doc) = validate_json(&[&w, &good, &thin, &out]);
    assert_eq!(code, 6);
    assert_eq!(doc["summary"]["paths"], 3);
    assert_eq!(doc["summary"]["valid"], 1);
    assert_eq!(doc["summary"]["collision"], 1);
    assert_eq!(doc["paths"].as_array().unwrap().len(), 3);
}

#[test]
fn text_output_names_the_first_problem_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(&dir, "wall.toml", WALL);
    let thin = write(&dir, "thin.txt", "2 4 0\n18 4 0\n");
    let text = common::expect(4, ["validate", &w, &thin]).stdout;
    let first = text.lines().next().unwrap();
    assert!(
        first.contains("INVALID (collision)") && first.contains("wall"),
        "{text}"
    );
    assert!(text.contains("(ompl)"), "{text}");
}

#[test]
fn every_path_format_reads() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(&dir, "wall.toml", WALL);
    let pts = [(2.0, 4.0), (10.0, 10.0), (18.0, 4.0)];
    let antnav_json = format!(
        "{{\"world\": \"wall\", \"path\": {}}}",
        serde_json::to_string(&pts.map(|(x, y)| [x, y])).unwrap()
    );
    let list = serde_json::to_string(&pts.map(|(x, y)| [x, y])).unwrap();
    let csv = "t,x,y,theta\n0,2,4,0\n1,10,10,0\n2,18,4,0\n".to_string();
    let ompl = "2 4 0.0\n10 10 0.5\n18 4 1.0\n".to_string();
    let mut nav2 =
        "header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: map\nposes:\n".to_string();
    for (x, y) in pts {
        nav2.push_str(&format!(
            "- header:\n    stamp:\n      sec: 0\n      nanosec: 0\n    frame_id: map\n  pose:\n    position:\n      x: {x:.1}\n      y: {y:.1}\n      z: 0.0\n    orientation:\n      x: 0.0\n      y: 0.0\n      z: 0.0\n      w: 1.0\n"
        ));
    }
    nav2.push_str("---\n");
    for (name, text, format) in [
        ("a.json", antnav_json, "json"),
        ("b.json", list, "json"),
        ("c.csv", csv, "csv"),
        ("d.txt", ompl, "ompl"),
        ("e.yaml", nav2, "nav2"),
    ] {
        let f = write(&dir, name, &text);
        let (code, doc) = validate_json(&[&w, &f]);
        assert_eq!(code, 0, "{name}: {doc}");
        assert_eq!(row(&doc)["format"], format, "{name}");
        assert_eq!(row(&doc)["points"], 3, "{name}");
        let (code, _) = validate_json(&[&w, &f, "--format", format]);
        assert_eq!(code, 0, "{name} with --format {format}");
    }
    let bad = write(&dir, "bad.csv", "x,y\n1,2\n3,four\n");
    let err = common::expect(2, ["validate", &w, &bad]).stderr;
    assert!(err.contains("bad.csv:3:3:"), "{err}");
}

#[test]
fn a_ros_path_in_the_wrong_frame_gets_the_origin_as_the_likely_offset() {
    let dir = tempfile::tempdir().unwrap();
    // A 40 x 20 map of 0.5 m cells whose lower-left corner is at (-10, -5) in the map frame.
    let (cols, rows) = (40usize, 20usize);
    let mut pgm = format!("P5\n{cols} {rows}\n255\n").into_bytes();
    for y in 0..rows {
        for x in 0..cols {
            // A wall at x in [0, 0.5] from y = -1.5 up: image rows are top first.
            pgm.push(if x == 20 && y < 13 { 0 } else { 254 });
        }
    }
    std::fs::write(dir.path().join("m.pgm"), &pgm).unwrap();
    let yaml = write(
        &dir,
        "m.yaml",
        "image: m.pgm\nresolution: 0.5\norigin: [-10.0, -5.0, 0.0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n",
    );
    // Planned in the map frame, then (wrongly) given relative to the image's corner.
    let path = write(&dir, "p.csv", "1,1\n10.2,2\n19,1\n");
    let (code, doc) = validate_json(&[&yaml, &path]);
    assert_eq!(code, 6, "{doc}");
    let hint = row(&doc)["frame_hint"].as_str().unwrap();
    assert!(hint.contains("origin [-10, -5]"), "{hint}");
    // Shifted into the map frame, it passes the gap below the wall.
    let fixed = write(&dir, "q.csv", "-9,-4\n0.2,-3\n9,-4\n");
    let (code, doc) = validate_json(&[&yaml, &fixed, "--radius", "0.2"]);
    assert_eq!(code, 0, "{doc}");
    let warnings = row(&doc)["warnings"].to_string();
    assert!(warnings.contains("names no start or goal"), "{warnings}");
}

#[test]
fn simulate_path_refuses_what_cannot_start_and_never_calls_a_short_path_arrived() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(&dir, "wall.toml", WALL);
    // Stops 8 m short of the goal: path_ended_short, exit 5.
    let short = write(&dir, "short.csv", "2,4\n10,10\n10.5,10\n");
    let out = common::run(["simulate", &w, "--path", &short, "--json"]);
    assert_eq!(out.status.code(), Some(5));
    let doc: Value = common::json(&out);
    assert_eq!(doc["end_reason"], "path_ended_short");
    assert_eq!(doc["reached_goal"], false);
    assert_eq!(doc["validation"]["verdict"], "disconnected");
    // A one-point path at the start is short too.
    let one = write(&dir, "one.csv", "2,4\n");
    common::expect(5, ["simulate", &w, "--path", &one]);
    // Starting inside the wall, or outside the world: refused with the reason.
    let inside = write(&dir, "inside.csv", "10,4\n18,4\n");
    let err = common::expect(2, ["simulate", &w, "--path", &inside]).stderr;
    assert!(
        err.contains("inside obstacle wall") && err.contains("inside.csv"),
        "{err}"
    );
    let outside = write(&dir, "outside.csv", "102,104\n110,110\n");
    let err = common::expect(2, ["simulate", &w, "--path", &outside]).stderr;
    assert!(err.contains("outside the world"), "{err}");
    // Another world's path: a warning; a too-close path: the static verdict before the run.
    let other = write(
        &dir,
        "other.json",
        r#"{"world": "paper", "path": [[2, 4], [10, 9.15], [18, 4]]}"#,
    );
    let out = common::run(["simulate", &w, "--path", &other]);
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("planned on world \"paper\""), "{err}");
    assert!(
        err.contains("path check") && err.contains("collision"),
        "{err}"
    );
    // A good path is driven to the world's goal.
    let good = write(&dir, "good.csv", "2,4\n10,10\n18,4\n");
    let out = common::run(["simulate", &w, "--path", &good, "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let doc: Value = common::json(&out);
    assert_eq!(doc["end_reason"], "goal_reached");
    assert_eq!(doc["validation"]["valid"], true);
}

// ---------------------------------------------------------------------------------------
// The property test: an independent geometry, in f64, sharing nothing with the validator.

// The sweep's f64 geometry (tests/support/sweep.rs), shared, not the validator's code.
use crate::support::sweep;
use sweep::{Geo, distance};

/// A random world of circles, rotated rectangles and star-shaped (simple, mostly concave)
/// polygons, as the library's types and as the independent geometry.
fn random_world(rng: &mut ChaCha8Rng) -> (World, Vec<Geo>, f64) {
    let (w, h) = (40.0f64, 30.0f64);
    let radius = rng.random_range(0.1..1.0f64);
    let mut spec = WorldSpec::new("random", w, h)
        .with_cell(0.5)
        .with_robot(radius, 0.1);
    let mut geo = Vec::new();
    for k in 0..rng.random_range(1..7) {
        let c = [
            rng.random_range(4.0..w - 4.0),
            rng.random_range(4.0..h - 4.0),
        ];
        let (shape, g) = match rng.random_range(0..3) {
            0 => {
                let r = rng.random_range(0.5..4.0);
                (
                    Shape::Circle {
                        center: Vec2::new(c[0], c[1]),
                        radius: r,
                    },
                    Geo::Circle(c, r),
                )
            }
            1 => {
                let (sx, sy) = (rng.random_range(0.2..8.0), rng.random_range(0.2..8.0));
                let angle: f64 = rng.random_range(0.0..180.0);
                let (s, co) = angle.to_radians().sin_cos();
                let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .map(|(x, y)| {
                        let (x, y) = (x * sx / 2.0, y * sy / 2.0);
                        [c[0] + co * x - s * y, c[1] + s * x + co * y]
                    })
                    .to_vec();
                (
                    Shape::Rectangle {
                        center: Vec2::new(c[0], c[1]),
                        size: Vec2::new(sx, sy),
                        angle_deg: angle,
                    },
                    Geo::Polygon(corners),
                )
            }
            _ => sweep::polygon(&sweep::star(rng, c, 0.8, 4.0)),
        };
        spec = spec.with_obstacle(&format!("o{k}"), shape);
        geo.push(g);
    }
    (World::new(spec).expect("a valid world"), geo, radius)
}

#[test]
fn the_verdict_agrees_with_an_independent_geometry_on_2000_random_paths() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let (mut cases, mut skipped, mut colliding) = (0, 0, 0);
    let mut disagreements = Vec::new();
    while cases < 2000 {
        let (world, geo, r) = random_world(&mut rng);
        for _ in 0..10 {
            let n = rng.random_range(2..6);
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    [
                        rng.random_range(0.5..39.5f64),
                        rng.random_range(0.5..29.5f64),
                    ]
                })
                .collect();
            // Independent: the smallest distance from the centre line to an obstacle or the
            // border (inside the box, the distance to its sides is least at a segment's ends).
            let mut d = pts
                .iter()
                .map(|p| p[0].min(40.0 - p[0]).min(p[1]).min(30.0 - p[1]))
                .fold(f64::MAX, f64::min);
            for w in pts.windows(2) {
                for g in &geo {
                    d = d.min(distance(g, w[0], w[1]));
                }
            }
            // f64 geometry on one side, f64 on the other: too close to call is skipped.
            if (d - r).abs() < 2e-3 {
                skipped += 1;
                continue;
            }
            let path: Vec<Vec2> = pts.iter().map(|p| Vec2::new(p[0], p[1])).collect();
            let checks = Checks {
                start: Some(path[0]),
                goal: Some(path[n - 1]),
                ..Checks::default()
            };
            let v = validate(&world, &path, &checks);
            let collides = d < r;
            colliding += collides as usize;
            let says = v.verdict == Verdict::Collision;
            let clearance_ok = (v.min_clearance as f64 - d).abs() < 2e-3 * (1.0 + d);
            if says != collides || !clearance_ok || (!collides && !v.valid) {
                disagreements.push(format!(
                    "{pts:?} r {r}: independent distance {d}, validator {:?} min clearance {}",
                    v.verdict, v.min_clearance
                ));
            }
            cases += 1;
        }
    }
    assert!(
        disagreements.is_empty(),
        "{} of {cases} disagree (first: {})",
        disagreements.len(),
        disagreements[0]
    );
    // Both verdicts were exercised, and few cases were too close to call.
    assert!(
        colliding > 400 && cases - colliding > 400,
        "{colliding} of {cases}"
    );
    assert!(skipped < 100, "{skipped}");
}

#[test]
fn counts_in_messages_stay_exact_beyond_the_listed_entries() {
    // 1,500 zigzag turns of 90 degrees in an empty world: 1,000 are listed, all are counted.
    let world = World::new(
        WorldSpec::new("open", 2000.0, 20.0)
            .with_start(Vec2::new(1.0, 5.0))
            .with_goal(Vec2::new(1502.0, 5.0))
            .with_robot(0.3, 0.1),
    )
    .unwrap();
    let pts: Vec<Vec2> = (0..=1501)
        .map(|i| Vec2::new(1.0 + i as f64, if i % 2 == 0 { 5.0 } else { 6.0 }))
        .collect();
    let checks = Checks {
        goal: Some(*pts.last().unwrap()),
        max_turn_deg: Some(45.0),
        ..Checks::default()
    };
    let v = validate(&world, &pts, &checks);
    assert_eq!(v.verdict, Verdict::Infeasible, "{:?}", v.problems);
    assert_eq!(v.sharp_turns.len(), antnav::validate::MAX_LISTED);
    assert!(
        v.problems[0].contains("1500 such turns"),
        "{}",
        v.problems[0]
    );
}
