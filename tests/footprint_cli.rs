//! A footprint given on the command line, in a config file or in a Nav2 params file
//! (`--footprint`, `[robot] footprint`, `--config nav2_params.yaml`): the robot planned and
//! driven is that outline, in place of the world's disc.

use crate::common;

use common::{expect, run_json, write};
use serde_json::Value;

/// The paper world's disc (radius 3) as a 4.8 x 3.6 box: corners at distance 3.
const BOX: &str = "[[2.4,1.8],[2.4,-1.8],[-2.4,-1.8],[-2.4,1.8]]";

/// The corners of `v`'s `footprint.outline`, sorted (the outline's winding and first corner
/// are the planner's).
fn corners(v: &Value) -> Vec<[f64; 2]> {
    let outline = v["footprint"]["outline"]
        .as_array()
        .unwrap_or_else(|| panic!("no footprint.outline in {v}"));
    let mut c: Vec<[f64; 2]> = outline
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    c.sort_by(|a, b| a.partial_cmp(b).unwrap());
    c
}

/// `corners` equal `want` (any order) to 1e-9.
fn assert_corners(v: &Value, want: &[[f64; 2]]) {
    let got = corners(v);
    let mut want = want.to_vec();
    want.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g[0] - w[0]).abs() < 1e-9 && (g[1] - w[1]).abs() < 1e-9,
            "{got:?} vs {want:?}"
        );
    }
}

/// The box of half-sizes `hx`, `hy`.
fn rect(hx: f64, hy: f64) -> Vec<[f64; 2]> {
    vec![[hx, hy], [hx, -hy], [-hx, -hy], [-hx, hy]]
}

#[test]
fn plan_footprint_flag_plans_for_that_outline() {
    let (code, v) = run_json("plan", &["worlds/paper.toml", "--footprint", BOX]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["found"], true);
    assert_corners(&v, &rect(2.4, 1.8));
    assert_eq!(v["footprint"]["padding"], 0.0);
    assert!((v["footprint"]["circumscribed_radius"].as_f64().unwrap() - 3.0).abs() < 1e-12);
    // With a padding: every corner moved out in x and y.
    let (code, v) = run_json(
        "plan",
        &[
            "worlds/paper.toml",
            "--footprint",
            BOX,
            "--footprint-padding",
            "0.1",
        ],
    );
    assert_eq!(code, 0, "{v}");
    assert_corners(&v, &rect(2.5, 1.9));
    assert_eq!(v["footprint"]["padding"], 0.1);
}

#[test]
fn radius_and_footprint_together_are_refused_naming_both() {
    for sub in ["plan", "simulate"] {
        let r = expect(
            2,
            [
                sub,
                "worlds/paper.toml",
                "--radius",
                "2",
                "--footprint",
                BOX,
            ],
        );
        assert!(
            r.stderr.contains("--radius") && r.stderr.contains("--footprint"),
            "{sub}: {}",
            r.stderr
        );
    }
    // A padding with no footprint to pad.
    let r = expect(
        2,
        ["plan", "worlds/paper.toml", "--footprint-padding", "0.1"],
    );
    assert!(r.stderr.contains("--footprint-padding"), "{}", r.stderr);
    // Not a polygon: the flag's own error.
    let r = expect(
        2,
        [
            "plan",
            "worlds/paper.toml",
            "--footprint",
            "[[0,0],[1,0],[2,0]]",
        ],
    );
    assert!(r.stderr.contains("--footprint"), "{}", r.stderr);
}

#[test]
fn simulate_drives_the_flags_footprint() {
    let (code, v) = run_json("simulate", &["worlds/paper.toml", "--footprint", BOX]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["end_reason"], "goal_reached");
    assert_corners(&v["plan"], &rect(2.4, 1.8));
}

#[test]
fn a_config_files_robot_footprint_is_the_robot() {
    let dir = tempfile::tempdir().unwrap();
    let toml = write(
        &dir,
        "fp.toml",
        &format!("[robot]\nfootprint = {BOX}\nfootprint_padding = 0.1\n"),
    );
    let (code, v) = run_json("plan", &["--config", &toml, "worlds/paper.toml"]);
    assert_eq!(code, 0, "{v}");
    assert_corners(&v, &rect(2.5, 1.9));
    // Nav2's string form too.
    let text = write(
        &dir,
        "text.toml",
        &format!("[robot]\nfootprint = \"{BOX}\"\n"),
    );
    let (code, v) = run_json("plan", &["--config", &text, "worlds/paper.toml"]);
    assert_eq!(code, 0, "{v}");
    assert_corners(&v, &rect(2.4, 1.8));
    // A --radius flag over the file's footprint: the disc.
    let (code, v) = run_json(
        "plan",
        &["--config", &toml, "worlds/paper.toml", "--radius", "2"],
    );
    assert_eq!(code, 0, "{v}");
    assert!(v["footprint"].is_null(), "{}", v["footprint"]);
    assert_eq!(v["robot_radius"], 2.0);
    // One file, one shape.
    let both = write(
        &dir,
        "both.toml",
        &format!("[robot]\nradius = 2.0\nfootprint = {BOX}\n"),
    );
    let r = expect(2, ["--config", &both, "plan", "worlds/paper.toml"]);
    assert!(
        r.stderr.contains("both.toml:3") && r.stderr.contains("robot.radius and robot.footprint"),
        "{}",
        r.stderr
    );
    // A bad footprint: the file, the line and the key.
    let bad = write(&dir, "bad.toml", "[robot]\nfootprint = \"[[0, 0], [1\"\n");
    let r = expect(2, ["--config", &bad, "plan", "worlds/paper.toml"]);
    assert!(
        r.stderr.contains("bad.toml:2") && r.stderr.contains("robot.footprint"),
        "{}",
        r.stderr
    );
}

/// A Nav2 params file as nav2_bringup's: nodes' `ros__parameters`, both costmaps.
fn nav2_params(footprint: &str) -> String {
    format!(
        "controller_server:
  ros__parameters:
    controller_frequency: 20.0
local_costmap:
  local_costmap:
    ros__parameters:
      update_frequency: 5.0
      robot_radius: 0.22
global_costmap:
  global_costmap:
    ros__parameters:
      resolution: 0.05
      footprint: \"{footprint}\"
      footprint_padding: 0.01
      plugins: [\"static_layer\", \"inflation_layer\"]
"
    )
}

#[test]
fn a_nav2_params_file_gives_the_global_costmaps_padded_footprint() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = write(
        &dir,
        "nav2_params.yaml",
        &nav2_params("[[0.6, 0.3], [0.6, -0.3], [-0.6, -0.3], [-0.6, 0.3]]"),
    );
    let out = common::run(["--config", &yaml, "plan", "worlds/paper.toml", "--json"]);
    let v = common::json(&out);
    assert_eq!(out.status.code(), Some(0), "{v}");
    assert_corners(&v, &rect(0.61, 0.31));
    assert_eq!(v["footprint"]["padding"], 0.01);
    // The note says what was read, from which costmap, and what was not.
    let note = String::from_utf8_lossy(&out.stderr);
    assert!(
        note.contains("global_costmap.global_costmap.ros__parameters")
            && note.contains("footprint_padding 0.01")
            && note.contains("local_costmap"),
        "{note}"
    );
    // Without a footprint ("[]" is Nav2's none) the local costmap's robot_radius is the disc.
    let radius = write(&dir, "radius.yaml", &nav2_params("[]"));
    let (code, v) = run_json("plan", &["--config", &radius, "worlds/paper.toml"]);
    assert_eq!(code, 0, "{v}");
    assert!(v["footprint"].is_null());
    assert_eq!(v["robot_radius"], 0.22);
}

#[test]
fn a_bad_footprint_in_a_nav2_params_file_names_the_file_and_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (name, footprint) in [
        ("unclosed.yaml", "[[0.6, 0.3], [0.6, -0.3], [-0.6"),
        ("coincide.yaml", "[[0.6, 0.3], [0.6, 0.3], [-0.6, -0.3]]"),
    ] {
        let yaml = write(&dir, name, &nav2_params(footprint));
        let r = expect(2, ["--config", &yaml, "plan", "worlds/paper.toml"]);
        // The line of the footprint (13) and its column.
        assert!(
            r.stderr.contains(&format!("{name}:13:"))
                && r.stderr
                    .contains("global_costmap.global_costmap.ros__parameters.footprint"),
            "{}",
            r.stderr
        );
    }
}

#[test]
fn a_batch_sweeps_the_footprint_padding() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("runs.jsonl");
    let records = common::batch(
        [
            "worlds/paper.toml",
            "--footprint",
            BOX,
            "--sweep",
            "robot.footprint_padding=0,0.2",
            "--seeds",
            "1",
            "--iterations",
            "5",
        ],
        &out,
    );
    assert_eq!(records.len(), 2);
    for r in &records {
        assert!(r["replay"].as_str().unwrap().contains("--footprint"), "{r}");
    }
}

#[test]
fn bench_refuses_a_footprint_rather_than_ignoring_it() {
    let r = expect(2, ["bench", "worlds/paper.toml", "--footprint", BOX]);
    assert!(
        r.stderr.contains("--footprint") && r.stderr.contains("round robots only"),
        "{}",
        r.stderr
    );
}

/// `--sweep robot.footprint=A;B`: footprints hold commas, so their values are split at
/// semicolons as points are; each run is planned and replayed with its own outline, and an
/// outline that is no polygon is refused naming the key.
#[test]
fn a_batch_sweeps_footprints_given_between_semicolons() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("runs.jsonl");
    let small = "[[1.5,1],[1.5,-1],[-1.5,-1],[-1.5,1]]";
    let records = common::batch(
        [
            "worlds/paper.toml",
            "--sweep",
            &format!("robot.footprint={BOX};{small}"),
            "--seeds",
            "1",
            "--iterations",
            "5",
        ],
        &out,
    );
    assert_eq!(records.len(), 2);
    let mut seen = Vec::new();
    for r in &records {
        let fp = r["params"]["robot.footprint"].as_str().unwrap().to_string();
        let replay = r["replay"].as_str().unwrap().replace(' ', "");
        assert!(replay.contains(&format!("--footprint={fp}")), "{r}");
        assert_eq!(r["error"], Value::Null, "{r}");
        seen.push(fp);
    }
    seen.sort();
    let mut want = vec![BOX.to_string(), small.to_string()];
    want.sort();
    assert_eq!(seen, want);
    // Two corners are no polygon.
    let bad = common::run([
        "batch",
        "worlds/paper.toml",
        "--sweep",
        "robot.footprint=[[0,0],[1,0]]",
        "--seeds",
        "1",
        "--out",
        dir.path().join("bad.jsonl").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("robot.footprint"), "{stderr}");
}
