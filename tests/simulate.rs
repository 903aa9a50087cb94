//! `antnav simulate` end to end: the robot drives the plan without touching anything, a path
//! through an obstacle is caught, and runs reproduce.

use crate::common;

use std::ffi::OsStr;

use common::run_json;
use serde_json::Value;

fn simulate(args: &[&str]) -> (i32, Value) {
    run_json("simulate", args)
}

#[test]
fn every_shipped_world_with_a_path_is_driven_safely_to_the_goal() {
    for (world, radius) in [
        ("worlds/paper.toml", 3.0),
        ("worlds/clutter.toml", 2.0),
        ("worlds/zigzag.toml", 2.5),
        ("worlds/u_trap.toml", 2.0),
    ] {
        let (code, v) = simulate(&[world]);
        assert_eq!(code, 0, "{world}: {}", v["end_reason"]);
        assert_eq!(v["reached_goal"], true, "{world}");
        assert_eq!(v["end_reason"], "goal_reached", "{world}");
        assert_eq!(v["collisions"].as_array().unwrap().len(), 0, "{world}");
        let c = v["min_clearance"].as_f64().unwrap();
        assert!(c >= radius, "{world}: min clearance {c} < radius {radius}");
        for key in [
            "time_s",
            "distance",
            "steps",
            "max_tracking_error",
            "sim_ms",
        ] {
            assert!(v[key].is_number(), "{world}: {key}");
        }
        // The plan object is the one `plan --json` prints.
        assert_eq!(v["plan"]["found"], true);
        assert!(v["plan"]["path"].is_array() && v["plan"]["grid"]["cols"].is_number());
        // Travelled about the path's length (pure pursuit cuts corners a little).
        let (d, l) = (
            v["distance"].as_f64().unwrap(),
            v["plan"]["length"].as_f64().unwrap(),
        );
        assert!(d > 0.95 * l && d < 1.05 * l, "{world}: {d} vs {l}");
    }
}

#[test]
fn a_path_through_an_obstacle_is_a_collision_with_that_obstacle() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("straight.json");
    std::fs::write(&p, r#"{"path": [[20.0, 150.0], [430.0, 150.0]]}"#).unwrap();
    let (code, v) = simulate(&["worlds/paper.toml", "--path", p.to_str().unwrap()]);
    assert_eq!(code, 4);
    let hits = v["collisions"].as_array().unwrap();
    assert!(!hits.is_empty());
    // b1's left side is at x = 80: the disc of radius 3 touches it at x = 77.
    assert_eq!(hits[0]["obstacle"], "b1");
    assert!(
        (hits[0]["x"].as_f64().unwrap() - 77.0).abs() < 0.5,
        "{}",
        hits[0]
    );
    assert!(hits[0]["t"].as_f64().unwrap() > 0.0);
    assert_eq!(v["plan"]["algo"], "given");
    assert!(
        v["contact_events"].as_u64().unwrap() >= 1,
        "rapier saw the contact too"
    );
    // With --stop-on-collision the run ends there.
    let (code, v) = simulate(&[
        "worlds/paper.toml",
        "--path",
        p.to_str().unwrap(),
        "--stop-on-collision",
    ]);
    assert_eq!(code, 4);
    assert_eq!(v["end_reason"], "collision");
    assert_eq!(v["reached_goal"], false);
}

#[test]
fn a_plan_from_plan_json_drives_as_the_planned_run() {
    let dir = tempfile::tempdir().unwrap();
    let plan = common::run(["plan", "worlds/clutter.toml", "--json"]);
    let p = dir.path().join("plan.json");
    std::fs::write(&p, &plan.stdout).unwrap();
    let (code, given) = simulate(&["worlds/clutter.toml", "--path", p.to_str().unwrap()]);
    let (_, planned) = simulate(&["worlds/clutter.toml"]);
    assert_eq!(code, 0);
    assert_eq!(given["time_s"], planned["time_s"]);
    assert_eq!(given["distance"], planned["distance"]);
}

#[test]
fn same_seed_same_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    for f in [&a, &b] {
        common::expect(
            0,
            [
                OsStr::new("simulate"),
                OsStr::new("worlds/paper.toml"),
                OsStr::new("--seed"),
                OsStr::new("4"),
                OsStr::new("--trajectory"),
                f.as_os_str(),
            ],
        );
    }
    let (ta, tb) = (
        std::fs::read_to_string(&a).unwrap(),
        std::fs::read_to_string(&b).unwrap(),
    );
    assert_eq!(ta, tb);
    let mut lines = ta.lines();
    assert_eq!(lines.next(), Some("t,x,y,heading,v,omega,clearance"));
    assert!(lines.count() > 1000);
}

#[test]
fn endings_have_their_own_exit_codes() {
    let (code, v) = simulate(&["worlds/paper.toml", "--max-time", "5"]);
    assert_eq!(code, 5);
    assert_eq!(v["end_reason"], "max_time");
    let (code, v) = simulate(&["worlds/sealed.toml"]);
    assert_eq!(code, 3);
    assert_eq!(v["end_reason"], "no_path");
    common::expect(2, ["simulate", "worlds/paper.toml", "--dt", "0"]);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.json");
    std::fs::write(&p, r#"{"path": [[1.0, "x"]]}"#).unwrap();
    let e = common::expect(
        2,
        [
            OsStr::new("simulate"),
            OsStr::new("worlds/paper.toml"),
            OsStr::new("--path"),
            p.as_os_str(),
        ],
    )
    .stderr;
    assert!(e.contains("bad.json") && e.contains("path[0]"), "{e}");
}

/// Issue #12: the closest-point search looks ahead by arc length, so a path sampled every
/// centimetre (tens of thousands of points) drives as the plan's own few waypoints do; a
/// window of 8 segments once lost it (a collision, the goal 40 s late).
#[test]
fn a_densely_sampled_path_drives_like_the_plan() {
    let (code, plan) = simulate(&["worlds/paper.toml"]);
    assert_eq!(code, 0);
    let pts = plan["plan"]["path"].as_array().unwrap().clone();
    let mut dense: Vec<[f64; 2]> = Vec::new();
    for w in pts.windows(2) {
        let a = [w[0][0].as_f64().unwrap(), w[0][1].as_f64().unwrap()];
        let b = [w[1][0].as_f64().unwrap(), w[1][1].as_f64().unwrap()];
        let n = ((b[0] - a[0]).hypot(b[1] - a[1]) / 0.01).ceil().max(1.0) as usize;
        for k in 0..n {
            let t = k as f64 / n as f64;
            dense.push([a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]);
        }
    }
    let last = pts.last().unwrap();
    dense.push([last[0].as_f64().unwrap(), last[1].as_f64().unwrap()]);
    assert!(dense.len() > 10_000);
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("dense.json");
    std::fs::write(&f, serde_json::json!({ "path": dense }).to_string()).unwrap();
    let (code, run) = simulate(&["worlds/paper.toml", "--path", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{}", run["end_reason"]);
    assert_eq!(run["reached_goal"], true);
    assert_eq!(run["collisions"].as_array().unwrap().len(), 0);
    let (t0, t1) = (
        plan["time_s"].as_f64().unwrap(),
        run["time_s"].as_f64().unwrap(),
    );
    assert!(
        (t1 - t0).abs() < 0.05 * t0,
        "{t1} s against the plan's {t0} s"
    );
}

#[test]
fn a_jittered_batch_record_is_replayed_alone_by_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("r.jsonl");
    let records = common::batch(
        ["worlds/clutter.toml", "--seeds", "3..3", "--jitter", "2.0"],
        &results,
    );
    let rec = &records[0];
    let (_, v) = common::run_json(
        "simulate",
        &["worlds/clutter.toml", "--seed", "3", "--jitter", "2.0"],
    );
    assert_eq!(v["plan"]["length"], rec["length"], "{rec}");
    assert_eq!(v["end_reason"], rec["end_reason"], "{rec}");
    assert_eq!(v["time_s"], rec["time_s"], "{rec}");
    // Without the jitter the world, and so the plan, differ.
    let (_, plain) = common::run_json("simulate", &["worlds/clutter.toml", "--seed", "3"]);
    assert_ne!(plain["plan"]["length"], rec["length"]);
}
