//! The shipped what-if stories of issue #16 behave as their files say: a person crossing
//! (stop and go), an unmapped pallet (sensed, replanned round), a closed door found on
//! arrival (a long detour), and a forklift that stopping cannot avoid (a recorded
//! collision). And a robot with global knowledge drives exactly as before.

use crate::common;

use common::{run, run_json, write};
use serde_json::Value;

fn simulate(file: &str) -> (i32, Value) {
    run_json("simulate", &[file])
}

fn names(v: &Value, key: &str, field: &str) -> Vec<String> {
    v[key]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r[field].as_str().unwrap_or_default().to_string())
        .collect()
}

#[test]
fn a_person_crossing_stops_the_robot_and_it_goes_on() {
    let (code, v) = simulate("worlds/scenarios/warehouse_person.toml");
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["knowledge"], "sensed");
    assert_eq!(v["reached_goal"], true);
    assert_eq!(
        v["collisions"].as_array().unwrap().len(),
        0,
        "{}",
        v["collisions"]
    );
    let stops = v["stops"].as_array().unwrap();
    assert!(!stops.is_empty(), "no stop: {v}");
    for s in stops {
        assert_eq!(s["reason"], "obstacle_ahead");
        let d = s["duration"].as_f64().unwrap();
        assert!(d > 0.0 && d < 3.0, "stop and go, not a long wait: {s}");
    }
    // A passer-by is waited for, not planned round.
    assert_eq!(
        v["replans"].as_array().unwrap().len(),
        0,
        "{}",
        v["replans"]
    );
    let sensed = v["sensed"].as_array().unwrap();
    assert!(
        sensed
            .iter()
            .any(|s| s["obstacle"] == "person" && s["kind"] == "moving"),
        "{sensed:?}"
    );
}

#[test]
fn an_unmapped_pallet_is_sensed_and_planned_round() {
    let (code, v) = simulate("worlds/scenarios/warehouse_pallet.toml");
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["reached_goal"], true);
    assert_eq!(v["collisions"].as_array().unwrap().len(), 0);
    // The first plan knows nothing of the pallet: straight down aisle A.
    assert!(
        (v["plan"]["length"].as_f64().unwrap() - 92.0).abs() < 0.01,
        "{}",
        v["plan"]["length"]
    );
    let triggers = names(&v, "replans", "trigger");
    assert!(
        !triggers.is_empty() && triggers.iter().all(|t| t == "sensed"),
        "{triggers:?}"
    );
    let sensed = v["sensed"].as_array().unwrap();
    let pallet = sensed
        .iter()
        .find(|s| s["obstacle"] == "pallet")
        .expect("pallet sensed");
    assert_eq!(pallet["kind"], "unmapped");
    // Seen from afar (30 m range): well before the robot reached it at x = 68.
    let at = pallet["t"].as_f64().unwrap();
    assert!(at < 15.0, "{pallet}");
    assert!(
        v["driven_minus_planned"].as_f64().unwrap() > 5.0,
        "a way round: {v}"
    );
}

#[test]
fn the_same_pallet_known_from_the_start_needs_no_replan() {
    // With global knowledge the pallet is part of the map: the first plan goes round it.
    let dir = tempfile::tempdir().unwrap();
    let src = std::fs::read_to_string("worlds/scenarios/warehouse_pallet.toml")
        .unwrap()
        .replace("knowledge = \"sensed\"", "knowledge = \"global\"")
        .replace(
            "world = \"../warehouse.toml\"",
            &format!(
                "world = {:?}",
                std::fs::canonicalize("worlds/warehouse.toml").unwrap()
            ),
        );
    let file = write(&dir, "global.toml", &src);
    let (code, v) = simulate(&file);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["knowledge"], "global");
    assert_eq!(v["replans"].as_array().unwrap().len(), 0);
    assert!(
        v["plan"]["length"].as_f64().unwrap() > 95.0,
        "{}",
        v["plan"]["length"]
    );
}

#[test]
fn a_closed_door_is_found_on_arrival_and_means_a_long_detour() {
    let (code, v) = simulate("worlds/scenarios/warehouse_door.toml");
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["reached_goal"], true);
    assert_eq!(v["collisions"].as_array().unwrap().len(), 0);
    let sensed = v["sensed"].as_array().unwrap();
    let door = sensed
        .iter()
        .find(|s| s["obstacle"] == "fire-door")
        .expect("door sensed");
    // An 8 m sensor: found within 8 of the door at x = 89, late in the first plan's drive.
    let replans = v["replans"].as_array().unwrap();
    assert!(!replans.is_empty());
    assert_eq!(replans[0]["trigger"], "sensed");
    let x = replans[0]["x"].as_f64().unwrap();
    assert!(x > 78.0, "replanned at x = {x}: {door}");
    assert!(v["driven_minus_planned"].as_f64().unwrap() > 60.0, "{v}");
}

#[test]
fn a_forklift_that_stopping_cannot_avoid_is_a_recorded_collision() {
    let (code, v) = simulate("worlds/scenarios/warehouse_forklift.toml");
    assert_eq!(code, 4, "a collision: {v}");
    let hits = v["collisions"].as_array().unwrap();
    let hit = hits
        .iter()
        .find(|h| h["obstacle"] == "forklift")
        .expect("the forklift hit");
    assert_eq!(hit["moving"], true);
    assert!(hit["relative_speed"].as_f64().unwrap() > 3.0, "{hit}");
    // The monitor stopped the robot first: the collision is what it could not prevent.
    let stops = v["stops"].as_array().unwrap();
    assert!(!stops.is_empty(), "{v}");
    assert!(stops[0]["t"].as_f64().unwrap() <= hit["t"].as_f64().unwrap());
}

#[test]
fn a_static_hit_is_not_moving() {
    // The robot driving into a parked obstacle: moving false, relative speed its own.
    let dir = tempfile::tempdir().unwrap();
    let file = common::rock_on_robot(&dir);
    let (_, v) = simulate(&file);
    let hit = &v["collisions"][0];
    assert_eq!(hit["moving"], false, "{hit}");
    assert!(hit["relative_speed"].as_f64().is_some());
}

#[test]
fn a_sensor_with_global_knowledge_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let world = std::fs::canonicalize("worlds/scenarios/paper_blocked.toml").unwrap();
    let src = std::fs::read_to_string(&world).unwrap().replace(
        "world = \"../paper.toml\"",
        &format!(
            "world = {:?}",
            std::fs::canonicalize("worlds/paper.toml").unwrap()
        ),
    ) + "\n[robot.sensor]\nrange = 30.0\nknowledge = \"global\"\n";
    // The sensor table must come before [[events]] in TOML terms: put it first.
    let src = {
        let (head, events) = src.split_at(src.find("[[events]]").unwrap());
        let sensor = "[robot.sensor]\nrange = 30.0\nknowledge = \"global\"\n";
        format!("{head}{sensor}\n{}", events.replace(sensor, ""))
    };
    let with = write(&dir, "with.toml", &src);
    let a = dir.path().join("a.csv");
    let b = dir.path().join("b.csv");
    let out = run([
        "simulate",
        "worlds/scenarios/paper_blocked.toml",
        "--trajectory",
        a.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let out = run(["simulate", &with, "--trajectory", b.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn bad_movers_and_sensors_are_refused_with_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let world = std::fs::canonicalize("worlds/warehouse.toml").unwrap();
    for (body, want) in [
        (
            "[[movers]]\nshape = \"circle\"\ncenter = [5.0, 5.0]\nradius = 1.0\nwaypoints = [[5.0, 5.0]]\nvelocity = [1.0, 0.0]\n",
            "give either waypoints or velocity",
        ),
        (
            "[[movers]]\nshape = \"circle\"\ncenter = [5.0, 5.0]\nradius = 1.0\nwaypoints = [[5.0, 5.0], [9.0, 5.0]]\nspeed = 1.0\nmode = \"bounce\"\n",
            "mode: unknown mode \"bounce\"",
        ),
        (
            "[[movers]]\nshape = \"circle\"\ncenter = [5.0, 5.0]\nradius = 1.0\nwaypoints = [[5.0, 5.0], [9.0, 5.0]]\n",
            "speed: missing",
        ),
        (
            "[[movers]]\nshape = \"circle\"\ncenter = [5.0, 5.0]\nradius = 1.0\nwaypoints = [[5.0, 5.0], [9.0, 5.0]]\ntimes = [2.0, 1.0]\n",
            "times: one finite, non-decreasing time per waypoint",
        ),
        (
            "[robot.sensor]\nrange = 10.0\nfov_deg = 400.0\n",
            "robot.sensor.fov_deg: at most 360",
        ),
        (
            "[robot.sensor]\nrange = 10.0\nknowledge = \"psychic\"\n",
            "robot.sensor.knowledge: unknown \"psychic\"",
        ),
        ("[robot.sensor]\nrange = -1.0\n", "robot.sensor.range"),
    ] {
        let file = write(&dir, "bad.toml", &format!("world = {world:?}\n{body}"));
        let out = run(["simulate", &file]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {err}");
        assert!(
            err.contains(want) && err.contains("bad.toml"),
            "{body}: {err}"
        );
    }
}

#[test]
fn a_mapped_obstacle_removed_unseen_stays_in_the_robots_map_until_sensed_gone() {
    // An event removes the second row's east rack at 0.5 s; the robot's map keeps it (it
    // was not told) until a beam passes through where it was.
    let dir = tempfile::tempdir().unwrap();
    let world = std::fs::canonicalize("worlds/warehouse.toml").unwrap();
    let file = write(
        &dir,
        "gone.toml",
        &format!(
            "world = {world:?}\n[robot.sensor]\nrange = 30.0\nfov_deg = 270.0\nbeams = 360\nrate_hz = 10.0\nknowledge = \"sensed\"\n[[events]]\nat = 0.5\nremove = \"rack-2e\"\n"
        ),
    );
    let (code, v) = simulate(&file);
    assert_eq!(code, 0, "{v}");
    let sensed = v["sensed"].as_array().unwrap();
    let gone = sensed
        .iter()
        .find(|s| s["obstacle"] == "rack-2e")
        .unwrap_or_else(|| panic!("not sensed gone: {sensed:?}"));
    assert_eq!(gone["kind"], "gone");
    assert!(gone["t"].as_f64().unwrap() > 0.5);
    // The event does not make the robot replan: it did not know of it.
    assert_eq!(v["events"][0]["blocked_path"], false);
    // With global knowledge the same event is known at once, and nothing is "sensed".
    let global = write(
        &dir,
        "global.toml",
        &std::fs::read_to_string(&file)
            .unwrap()
            .replace("\"sensed\"", "\"global\""),
    );
    let (_, g) = simulate(&global);
    assert_eq!(g["sensed"].as_array().unwrap().len(), 0);
}
