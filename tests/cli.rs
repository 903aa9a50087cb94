//! The `antnav` binary end to end: outputs, exit codes and error messages are contracts.

use crate::common;

use std::ffi::OsStr;

use common::{antnav, run_json, write};
use serde_json::Value;

fn plan_json(args: &[&str]) -> (i32, Value) {
    run_json("plan", args)
}

const SMALL: &str = r#"name = "small"
width = 100.0
height = 60.0
cell = 1.0
start = [10.0, 30.0]
goal = [90.0, 30.0]

[robot]
radius = 2.0
safety = 0.5

[[obstacles]]
name = "pillar"
shape = "circle"
center = [50.0, 30.0]
radius = 10.0
"#;

#[test]
fn plan_json_has_the_contract_keys_and_an_exact_safe_path() {
    let (code, v) = plan_json(&["worlds/paper.toml"]);
    assert_eq!(code, 0);
    assert_eq!(v["found"], true);
    let path = v["path"].as_array().unwrap();
    assert_eq!(path.first().unwrap(), &serde_json::json!([20.0, 150.0]));
    assert_eq!(path.last().unwrap(), &serde_json::json!([430.0, 150.0]));
    let len = v["length"].as_f64().unwrap();
    // At least the straight distance; a detour round the field, not a tour of the map.
    assert!((410.0..520.0).contains(&len), "{len}");
    for key in ["plan_ms", "seed", "iterations", "grid", "min_clearance"] {
        assert!(!v[key].is_null(), "missing {key}");
    }
    let it = v["iterations"].as_array().unwrap();
    // The default colony stops when its best has not improved for --patience iterations.
    assert_eq!(v["stagnated"], it.len() < 40);
    assert!(it.len() <= 40);
    for key in ["best_length", "iteration_best", "valid_ants"] {
        assert!(
            it.last().unwrap().get(key).is_some(),
            "iterations[] lacks {key}"
        );
    }
    // --patience 0 runs every iteration.
    let (_, all) = plan_json(&["worlds/paper.toml", "--patience", "0"]);
    assert_eq!(all["iterations"].as_array().unwrap().len(), 40);
    assert_eq!(all["stagnated"], false);
    for key in ["cols", "rows", "cell", "blocked_fraction"] {
        assert!(!v["grid"][key].is_null(), "grid lacks {key}");
    }
    assert_eq!(v["grid"]["cols"], 225);
    assert_eq!(v["grid"]["rows"], 150);
    // Radius 3 + safety 1: the path keeps at least 4 from everything.
    assert!(v["min_clearance"].as_f64().unwrap() >= 4.0 - 1e-3);
}

#[test]
fn same_seed_gives_identical_json_apart_from_wall_times() {
    let strip = |mut v: Value| {
        for k in ["plan_ms", "grid_ms", "search_ms", "colony_ms"] {
            v.as_object_mut().unwrap().remove(k);
        }
        v
    };
    let (_, a) = plan_json(&["worlds/clutter.toml", "--seed", "11"]);
    let (_, b) = plan_json(&["worlds/clutter.toml", "--seed", "11"]);
    assert_eq!(strip(a.clone()), strip(b));
    let (_, c) = plan_json(&["worlds/clutter.toml", "--seed", "12"]);
    assert_ne!(a["iterations"], c["iterations"]);
}

#[test]
fn sealed_goal_exits_3_quickly() {
    let (code, v) = plan_json(&["worlds/sealed.toml"]);
    assert_eq!(code, 3);
    assert_eq!(v["found"], false);
    assert!(v["length"].is_null());
    assert!(v["reason"].as_str().unwrap().contains("cannot be reached"));
    // Not merely "not found on this grid": proven for every resolution.
    assert_eq!(v["no_path_proven"], true);
    // Reported before any colony iteration ran.
    assert_eq!(v["iterations"].as_array().unwrap().len(), 0);
}

#[test]
fn u_trap_falls_back_to_all8_and_says_so() {
    let (code, v) = plan_json(&["worlds/u_trap.toml"]);
    assert_eq!(code, 0);
    assert_eq!(v["moves_used"], "all8");
    assert_eq!(v["fallback"], "all8");
    assert!(v["notes"][0].as_str().unwrap().contains("switched to all8"));
    // Forced forward-only ants find nothing; the exact grid A* still gives a path.
    let (code, v) = plan_json(&[
        "worlds/u_trap.toml",
        "--moves",
        "forward3",
        "--iterations",
        "5",
    ]);
    assert_eq!(code, 0);
    assert_eq!(v["fallback"], "astar");
    assert!(
        v["iterations"]
            .as_array()
            .unwrap()
            .iter()
            .all(|i| i["valid_ants"] == 0)
    );
}

#[test]
fn preset_paper_is_the_papers_settings() {
    let (code, v) = plan_json(&["worlds/paper.toml", "--preset", "paper"]);
    assert_eq!(code, 0);
    assert_eq!(v["ants"], 10);
    assert_eq!(v["random_ants"], 5);
    assert_eq!(v["moves"], "forward3");
    assert_eq!(v["iterations"].as_array().unwrap().len(), 40);
    assert_eq!(v["neighbouring_area"]["shape"], "triangle");
    // The rest of §3.6-3.8: the paper's choice rule, eta = 1 (no heuristic, beta 1), rho 0.9.
    let c = &v["config"];
    assert_eq!(c["choice"], "paper");
    assert_eq!(c["heuristic"], "none");
    assert_eq!(
        (c["alpha"].as_f64(), c["beta"].as_f64()),
        (Some(1.0), Some(1.0))
    );
    assert!((c["rho"].as_f64().unwrap() - 0.9).abs() < 1e-6);
    assert_eq!(c["moves"], "forward3");
    assert_eq!(
        (c["ants"].as_u64(), c["random_ants"].as_u64()),
        (Some(10), Some(5))
    );
    // The defaults differ where they were measured to do better.
    let (_, d) = plan_json(&["worlds/paper.toml"]);
    assert_eq!(d["config"]["heuristic"], "distance-field");
    assert_eq!(d["config"]["moves"], "auto");
    // Flags still override the preset.
    let (_, v) = plan_json(&[
        "worlds/paper.toml",
        "--preset",
        "paper",
        "--ants",
        "6",
        "--iterations",
        "3",
    ]);
    assert_eq!(v["ants"], 6);
    assert_eq!(v["iterations"].as_array().unwrap().len(), 3);
}

#[test]
fn algos_ppaco_and_mppaco_set_the_random_share() {
    let (_, v) = plan_json(&[
        "worlds/clutter.toml",
        "--algo",
        "ppaco",
        "--iterations",
        "5",
    ]);
    assert_eq!(v["random_ants"], 0);
    let (_, v) = plan_json(&[
        "worlds/clutter.toml",
        "--algo",
        "mppaco",
        "--iterations",
        "5",
        "--ants",
        "8",
    ]);
    assert_eq!(v["random_ants"], 8);
}

#[test]
fn start_and_goal_flags_override_the_world() {
    let (code, v) = plan_json(&[
        "worlds/paper.toml",
        "--start",
        "20,40",
        "--goal",
        "430,260",
        "--iterations",
        "10",
    ]);
    assert_eq!(code, 0);
    let path = v["path"].as_array().unwrap();
    assert_eq!(path[0], serde_json::json!([20.0, 40.0]));
    assert_eq!(path[path.len() - 1], serde_json::json!([430.0, 260.0]));
}

#[test]
fn human_summary_names_the_world_and_the_length() {
    let s = common::expect(0, ["plan", "worlds/paper.toml"]).stdout;
    assert!(s.contains("antnav plan: paper"), "{s}");
    assert!(s.contains("length"), "{s}");
}

fn bad(text: &str, flags: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "bad.toml", text);
    let e = common::expect(2, ["plan", p.as_str()].iter().chain(flags)).stderr;
    assert!(e.contains("bad.toml"), "error must name the file: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

/// SMALL's pillar, as the text a case replaces.
const PILLAR: &str = "shape = \"circle\"\ncenter = [50.0, 30.0]\nradius = 10.0";

#[test]
fn bad_input_gets_a_clear_error_and_exit_2() {
    // (what to replace in SMALL, with what, extra flags, what the error must say)
    #[rustfmt::skip]
    let cases: &[(&str, &str, &[&str], &[&str])] = &[
        ("\"circle\"", "\"blob\"", &[],
         &["bad.toml:14:9: obstacles[0] (\"pillar\"): shape: unknown shape \"blob\""]),
        ("radius = 10.0", "radius = -1.0", &[], &["obstacles[0] (\"pillar\"): radius"]),
        ("cell = 1.0", "cell = 0.0", &[], &[":4:8: cell"]),
        ("cell = 1.0", "cell = 0.00001", &[], &["too large"]),
        ("safety = 0.5", "safety = 0.5\ncolour = \"red\"", &[], &["colour", ":11:1"]),
        ("start = [10.0, 30.0]", "start = [41.0, 30.0]", &[],
         &[":5:9: start: [41, 30] is inside obstacle pillar"]),
        ("goal = [90.0, 30.0]", "goal = [190.0, 30.0]", &[],
         &["goal: [190, 30] is outside the world"]),
        (PILLAR, "shape = \"polygon\"\npoints = [[40.0, 20.0], [60.0, 40.0], [60.0, 20.0], [40.0, 40.0]]",
         &[], &["points: the polygon is self-intersecting"]),
        (PILLAR, "shape = \"polygon\"\npoints = [[40.0, 20.0], [60.0, 40.0]]", &[],
         &["at least 3 points"]),
        ("", "", &["--start", "50,30"], &["--start: [50, 30] is inside obstacle pillar"]),
        // Too large for 32-bit floats: refused, never an infinite (vanishing) obstacle.
        ("radius = 10.0", "radius = 1e39", &[],
         &["obstacles[0] (\"pillar\"): radius: must be", "1e39"]),
        // A point is exactly two numbers.
        ("start = [10.0, 30.0]", "start = [10.0, 30.0, 5.0]", &[],
         &[":5:9: start: expected a point [x, y] of 2 numbers, got 3"]),
        // Schema errors name the obstacle and the key as well as the line.
        ("radius = 10.0", "radius = \"big\"", &[],
         &["obstacles[0] (\"pillar\"): radius: invalid type"]),
        // A polygon of no area is caught at its line, not while building colliders.
        (PILLAR, "shape = \"polygon\"\npoints = [[40.0, 20.0], [60.0, 20.0], [50.0, 20.0]]", &[],
         &["bad.toml:15:10", "points:"]),
        // A robot grown by flags over the file's start.
        ("", "", &["--radius", "12"], &["start (with --radius/--safety)"]),
    ];
    for (from, to, flags, wanted) in cases {
        let text = if from.is_empty() {
            SMALL.to_string()
        } else {
            assert!(SMALL.contains(from), "the case's text is in SMALL: {from}");
            SMALL.replace(from, to)
        };
        let e = bad(&text, flags);
        for w in *wanted {
            assert!(
                e.contains(w),
                "{from:?} -> {to:?} {flags:?}: wanted {w:?} in\n{e}"
            );
        }
    }

    // A sliver of some area is a simple polygon and loads (issue #12).
    let sliver = SMALL.replace(
        PILLAR,
        "shape = \"polygon\"\npoints = [[40.0, 20.0], [60.0, 20.0], [50.0, 20.0001]]",
    );
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "sliver.toml", &sliver);
    common::expect(0, ["plan", &p]);
}

#[test]
fn missing_file_and_bad_flags_exit_2() {
    let r = common::expect(2, ["plan", "no/such/world.toml"]);
    assert!(r.stderr.contains("no/such/world.toml"));
    common::expect(2, ["plan", "worlds/paper.toml", "--moves", "sideways"]);
    common::expect(2, ["plan", "worlds/paper.toml", "--ants", "0"]);
    common::expect(2, ["plan", "worlds/paper.toml", "--start", "1;2"]);
    for (flag, args) in [
        ("--alpha", ["--alpha", "nan"]),
        ("--beta", ["--beta=-3", "--seed=1"]),
        ("--iterations", ["--iterations", "18446744073709551615"]),
        // A grid of 1e65 cells: its size must not wrap round to a small number.
        ("--cell", ["--cell", "1e-30"]),
    ] {
        let e = common::expect(2, ["plan", "worlds/paper.toml"].into_iter().chain(args)).stderr;
        assert!(e.contains(flag) && !e.contains("panicked"), "{e}");
    }
}

#[test]
fn help_shows_examples() {
    let s = common::expect(0, ["plan", "--help"]).stdout;
    assert!(s.contains("Examples:"), "{s}");
    assert!(s.contains("--preset"), "{s}");
    let s = common::expect(0, ["validate", "--help"]).stdout;
    assert!(s.contains("Examples:") && s.contains("Exit codes:"), "{s}");
    assert!(
        s.contains("ros2 topic echo") && s.contains("--format"),
        "{s}"
    );
}

#[test]
fn pictures_are_written_by_plan_and_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let (svg, png) = (dir.path().join("p.svg"), dir.path().join("p.png"));
    common::expect(
        0,
        [
            OsStr::new("plan"),
            OsStr::new("worlds/clutter.toml"),
            OsStr::new("--svg"),
            svg.as_os_str(),
            OsStr::new("--png"),
            png.as_os_str(),
        ],
    );
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let run = dir.path().join("run.svg");
    common::expect(
        0,
        [
            OsStr::new("simulate"),
            OsStr::new("worlds/clutter.toml"),
            OsStr::new("--svg"),
            run.as_os_str(),
        ],
    );
    assert!(
        std::fs::read_to_string(&run)
            .unwrap()
            .contains("robot track")
    );
    // A picture that cannot be written is bad input, and nothing half-written is left.
    common::expect(
        2,
        ["plan", "worlds/clutter.toml", "--png", "/no/such/dir/x.png"],
    );
}

#[test]
fn paper_experiment_prints_table_1_and_writes_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let table = common::expect(
        0,
        [
            OsStr::new("paper"),
            OsStr::new("--seeds"),
            OsStr::new("2"),
            OsStr::new("--out"),
            dir.path().as_os_str(),
        ],
    )
    .stdout;
    for row in [
        "| PPACO |",
        "| HACO (3+2, 5+5 random) |",
        "| antnav defaults",
    ] {
        assert!(table.contains(row), "{table}");
    }
    assert!(table.contains("N_ant = 10: HACO mean"), "{table}");
    for f in [
        "table1.md",
        "table1.json",
        "fig8.svg",
        "fig8.png",
        "fig9.svg",
        "fig9.png",
        "fig10.svg",
        "fig10.png",
    ] {
        assert!(dir.path().join(f).exists(), "{f} missing");
    }
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("table1.json")).unwrap())
            .unwrap();
    assert_eq!(json.as_array().unwrap().len(), 6);
    assert_eq!(json[0]["lengths"].as_array().unwrap().len(), 2);
}

#[test]
fn grid_maps_are_accepted_wherever_a_world_is() {
    let (code, v) = plan_json(&[
        "tests/data/arena.map",
        "--start",
        "1.5,37.5",
        "--goal",
        "40.5,10.5",
        "--algo",
        "astar",
    ]);
    assert_eq!(code, 0);
    assert_eq!(v["grid"]["cols"], 49);
    assert_eq!(v["grid"]["inflation"], 0.0);
    let (code, v) = plan_json(&["tests/data/classic_20x20.txt", "--algo", "optimal"]);
    assert_eq!(code, 0);
    assert!((v["length"].as_f64().unwrap() - 32.7581).abs() < 0.05);
    // A robot radius from the flags, planned and driven.
    let task = [
        "tests/data/nav2_crop.yaml",
        "--start",
        "0.5,0.5",
        "--goal",
        "11.5,7.5",
        "--radius",
        "0.1",
    ];
    let (_, v) = plan_json(&task);
    assert!((v["grid"]["inflation"].as_f64().unwrap() - 0.1).abs() < 1e-6);
    common::expect(0, ["simulate"].iter().chain(&task).chain(&["--json"]));
    // A broken map names the file.
    let dir = tempfile::tempdir().unwrap();
    let bad = write(&dir, "bad.map", "type octile\nheight 2\nwidth 2\nmap\n..\n");
    assert!(common::expect(2, ["plan", &bad]).stderr.contains("bad.map"));
}

#[test]
fn bench_prints_a_table_and_json_rows() {
    let t = common::expect(
        0,
        [
            "bench",
            "tests/data/arena.map",
            "--algos",
            "astar,haco",
            "--pairs",
            "3",
            "--seeds",
            "2",
        ],
    )
    .stdout;
    assert!(
        t.contains("| tests/data/arena.map | astar | 3 | 100 % |"),
        "{t}"
    );
    assert!(t.contains("| 1.0000 |"), "A* equals the .scen optimum: {t}");
    let out = common::run([
        "bench",
        "worlds/u_trap.toml",
        "--algos",
        "haco,optimal",
        "--seeds",
        "2",
        "--json",
    ]);
    let v: Value = common::json(&out);
    let rows = v["results"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for key in [
        "algo", "start", "goal", "found", "length", "optimal", "plan_ms",
    ] {
        assert!(rows[0].get(key).is_some(), "{key}");
    }
    assert!(rows[0]["optimal"].is_null());
}

#[test]
fn a_flag_may_replace_an_invalid_start_or_goal_of_the_file() {
    let dir = tempfile::tempdir().unwrap();
    // The file's goal sits inside the pillar: refused as it is, planned with --goal.
    let p = write(
        &dir,
        "goal_in.toml",
        &SMALL.replace("goal = [90.0, 30.0]", "goal = [50.0, 30.0]"),
    );
    assert!(
        common::expect(2, ["plan", &p])
            .stderr
            .contains(":6:8: goal")
    );
    let out = antnav()
        .arg("plan")
        .arg(&p)
        .args(["--goal", "90,30", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = common::json(&out);
    assert_eq!(v["goal"], serde_json::json!([90.0, 30.0]));
}

/// Issue #12, crashes: a header's sizes are checked against the limit and the body before
/// anything is allocated (a huge height once indexed out of bounds, 10^6 x 10^6 aborted).
#[test]
fn moving_ai_headers_with_impossible_sizes_are_refused_not_crashed() {
    let dir = tempfile::tempdir().unwrap();
    for (name, header) in [
        (
            "wrap.map",
            "type octile\nheight 9223372036854775808\nwidth 2\nmap\n..\n",
        ),
        (
            "huge.map",
            "type octile\nheight 1000000\nwidth 1000000\nmap\n..\n",
        ),
        ("short.map", "type octile\nheight 5\nwidth 2\nmap\n..\n..\n"),
    ] {
        let f = write(&dir, name, header);
        let err = common::expect(2, ["plan", &f]).stderr;
        assert!(
            err.contains(name) && !err.contains("panicked"),
            "{name}: {err}"
        );
    }
    let f = write(
        &dir,
        "huge2.map",
        "type octile\nheight 1000000\nwidth 1000000\nmap\n..\n",
    );
    let err = String::from_utf8_lossy(&common::run(["plan", &f]).stderr).into_owned();
    assert!(err.contains("too large"), "{err}");
}

/// Issue #12: a user-given duration is never a preallocation.
#[test]
fn huge_max_time_and_tiny_cruise_speed_end_quickly() {
    for flags in [
        &["--max-time", "1e12"][..],
        &["--max-time", "1e8"],
        &["--cruise-speed", "1e-6"],
    ] {
        let out = antnav()
            .args(["simulate", "worlds/paper.toml"])
            .args(flags)
            .timeout(std::time::Duration::from_secs(60))
            .output()
            .unwrap();
        let code = out.status.code();
        assert!(matches!(code, Some(0) | Some(5)), "{flags:?}: {code:?}");
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    }
}

/// Issue #12: a full stdout is an error with exit 2; a closed pipe ends quietly.
#[test]
fn a_full_stdout_is_an_error_and_a_closed_pipe_ends_quietly() {
    if std::path::Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_antnav"))
            .args(["plan", "worlds/paper.toml", "--json"])
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("cannot write to stdout"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // Read 10 bytes of an output longer than a pipe's buffer (110 KB), then close the pipe.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args([
            "bench",
            "tests/data/den312d.map",
            "--algos",
            "astar",
            "--json",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 10];
    use std::io::Read;
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    // stdout is dropped (closed) here.
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
}

/// Issue #12: `.scen` pairs are range-checked with their line; the older space-separated
/// format loads.
#[test]
fn scen_pairs_out_of_range_are_refused_with_their_line_and_old_scen_files_load() {
    let dir = tempfile::tempdir().unwrap();
    let map = write(
        &dir,
        "m.map",
        "type octile\nheight 4\nwidth 6\nmap\n......\n......\n......\n......\n",
    );
    let ok = "version 1\n0\tm.map\t6\t4\t0\t0\t5\t3\t5.8284\n";
    for (name, row) in [
        ("neg.scen", "0\tm.map\t6\t4\t-3\t0\t5\t3\t5.8284"),
        ("nan.scen", "0\tm.map\t6\t4\t0\t0\t5\t3\tnan"),
        ("far.scen", "0\tm.map\t6\t4\t0\t0\t9\t3\t5.8284"),
        ("frac.scen", "0\tm.map\t6\t4\t0.5\t0\t5\t3\t5.8284"),
    ] {
        let scen = write(&dir, name, &format!("{ok}{row}\n"));
        let err = common::expect(2, ["bench", &map, "--scen", &scen, "--algos", "astar"]).stderr;
        assert!(err.contains(name) && err.contains(":3"), "{name}: {err}");
    }
    // The map's own size bounds the pairs too: a scen written for a larger map.
    let big = write(
        &dir,
        "big.scen",
        "version 1\n0\tm.map\t60\t40\t0\t0\t50\t3\t50\n",
    );
    let r = common::expect(2, ["bench", &map, "--scen", &big, "--algos", "astar"]);
    assert!(r.stderr.contains("outside the map"));
    let old = write(
        &dir,
        "old.scen",
        "version 1.0\n0 m.map 6 4 0 0 5 3 5.8284\n",
    );
    let out = common::run(["bench", &map, "--scen", &old, "--algos", "astar", "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = common::json(&out);
    assert_eq!(v["results"][0]["found"], true);
}

/// Issue #12: every number of a ROS map YAML is checked (NaN thresholds once made a wall
/// vanish).
#[test]
fn ros_yaml_nan_thresholds_and_origin_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    // A 4 x 1 PGM: free, wall, wall, free.
    std::fs::write(dir.path().join("m.pgm"), b"P5\n4 1\n255\n\xff\x00\x00\xff").unwrap();
    let good = "image: m.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    for (name, yaml) in [
        (
            "nan.yaml",
            good.replace("occupied_thresh: 0.65", "occupied_thresh: .nan")
                .replace("free_thresh: 0.196", "free_thresh: .nan"),
        ),
        ("yaw.yaml", good.replace("0.0, 0.0]", "0.0, .nan]")),
        (
            "order.yaml",
            good.replace("free_thresh: 0.196", "free_thresh: 0.9"),
        ),
    ] {
        let f = write(&dir, name, &yaml);
        let err = common::expect(2, ["plan", &f]).stderr;
        assert!(err.contains(name), "{name}: {err}");
    }
}

/// Issue #12: a time step the simulation cannot drive correctly is refused, by simulate and
/// by batch alike.
#[test]
fn time_steps_outside_the_documented_range_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out_file = dir.path().join("b.jsonl");
    for dt in ["1e-5", "0", "-1", "nan", "2"] {
        let flag = format!("--dt={dt}");
        let err = common::expect(2, ["simulate", "worlds/paper.toml", &flag]).stderr;
        assert!(err.contains("--dt"), "{err}");
        common::expect(
            2,
            [
                OsStr::new("batch"),
                OsStr::new("worlds/paper.toml"),
                OsStr::new("--seeds"),
                OsStr::new("1"),
                OsStr::new(&flag),
                OsStr::new("--out"),
                out_file.as_os_str(),
            ],
        );
    }
}

/// Issue #12: inputs are bounded in size and read once: `/dev/zero` is refused, and a
/// world given through a FIFO (as `<(cat world.toml)` gives it) plans.
#[cfg(unix)]
#[test]
fn endless_inputs_are_refused_and_a_fifo_is_read_once() {
    if std::path::Path::new("/dev/zero").exists() {
        let out = antnav()
            .args(["plan", "/dev/zero"])
            .timeout(std::time::Duration::from_secs(60))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("/dev/zero") && err.contains("limit"), "{err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("world");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return;
    }
    let text = std::fs::read("worlds/clutter.toml").unwrap();
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::write(fifo, text).unwrap())
    };
    let out = antnav()
        .arg("simulate")
        .arg(&fifo)
        .timeout(std::time::Duration::from_secs(60))
        .output()
        .unwrap();
    writer.join().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
}

/// Issue #12: a map whose start cell is blocked is bad input for plan as for simulate.
#[test]
fn a_map_with_a_blocked_start_is_bad_input_for_plan_and_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        &dir,
        "blocked.txt",
        "1 0 0 0 0\n0 0 0 0 0\n0 0 1 0 0\n0 0 0 0 0\n0 0 0 0 0\n",
    );
    for cmd in ["plan", "simulate"] {
        let err = common::expect(2, [cmd, &f]).stderr;
        assert!(
            err.contains("blocked.txt") && err.contains("start"),
            "{cmd}: {err}"
        );
    }
}

#[test]
fn control_characters_in_names_are_escaped_in_text_and_kept_in_json() {
    // Issue #12: names with escape sequences were printed raw (a terminal acts on them).
    let dir = tempfile::tempdir().unwrap();
    let w = write(
        &dir,
        "evil.toml",
        "name = \"evil\\u001b[31mRED\\u202e\"\nwidth = 20\nheight = 20\ncell = 1\nstart = [1, 1]\ngoal = [19, 19]\n\
         [[obstacles]]\nname = \"o\\u0007\"\nshape = \"circle\"\ncenter = [10, 10]\nradius = 2\n",
    );
    let text = common::expect(0, ["plan", &w]).stdout;
    assert!(
        !text.contains('\u{1b}') && !text.contains('\u{202e}'),
        "{text:?}"
    );
    assert!(text.contains("evil\\u001b[31mRED\\u202e"), "{text}");
    let (code, doc) = plan_json(&[&w]);
    assert_eq!(code, 0);
    assert_eq!(doc["world"], "evil\u{1b}[31mRED\u{202e}");
    // An error naming the file escapes it too.
    let bad = write(&dir, "bad\u{1b}[2J.toml", "name = 1\n");
    let err = common::expect(2, ["plan", &bad]).stderr;
    assert!(
        !err.contains('\u{1b}') && err.contains("bad\\u001b[2J.toml"),
        "{err}"
    );
}

#[test]
fn the_time_limit_holds_inside_iterations_for_huge_colonies() {
    // Issue #12: `--ants 100000 --time-limit 0.05` took 6.8 s (11 s in a debug build): every
    // late ant still walked its first 256 steps, and 64 iterations of random ants were laid
    // out at once. The bound here is generous (a debug build on a busy machine); the
    // figures are in BENCHMARKS.md.
    let (code, v) = plan_json(&[
        "worlds/paper.toml",
        "--ants",
        "100000",
        "--time-limit",
        "0.05",
    ]);
    assert_eq!(code, 0);
    assert_eq!(v["time_limited"], true);
    let colony = v["colony_ms"].as_f64().unwrap();
    assert!(colony < 1000.0, "colony ran {colony} ms for a 50 ms limit");
    // The refinement after it is bounded by the same limit.
    let search = v["search_ms"].as_f64().unwrap();
    assert!(search < 1500.0, "search {search} ms");
}

#[test]
fn the_time_limit_also_bounds_the_grid_a_star_fallback() {
    // Forward-only ants never leave the U: the colony finds nothing, and the exact-edge A*
    // fallback used to run past the limit. Now it stops at it, and says so.
    let (code, v) = plan_json(&[
        "worlds/u_trap.toml",
        "--moves",
        "forward3",
        "--patience",
        "0",
        "--iterations",
        "1000000",
        "--time-limit",
        "0.001",
    ]);
    assert_eq!(code, 3, "{v}");
    assert_eq!(v["found"], false);
    assert_eq!(v["time_limited"], true);
    assert_eq!(v["no_path_proven"], false);
    assert!(
        v["reason"].as_str().unwrap().contains("time limit"),
        "{}",
        v["reason"]
    );
    // With time to spare, the same fallback finds the way out.
    let (code, v) = plan_json(&[
        "worlds/u_trap.toml",
        "--moves",
        "forward3",
        "--iterations",
        "5",
        "--time-limit",
        "30",
    ]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["fallback"], "astar");
}

/// Issue #17: `--seeds` has one grammar in every command: N is 1..N, A..B and A..=B include
/// both ends; 0 and ranges over the limit are refused with exit 2, naming the flag.
#[test]
fn seeds_mean_the_same_in_every_command() {
    let seeds_of = |args: &[&str]| -> Vec<u64> {
        let (code, v) = common::run_json("bench", args);
        assert_eq!(code, 0, "{args:?}");
        let mut s: Vec<u64> = v["results"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["seed"].as_u64().unwrap())
            .collect();
        s.sort();
        s.dedup();
        s
    };
    let base = ["worlds/u_trap.toml", "--algos", "haco"];
    for (spec, want) in [
        ("3", vec![1, 2, 3]),
        ("4..5", vec![4, 5]),
        ("2..=3", vec![2, 3]),
        ("7..7", vec![7]),
    ] {
        let mut a = base.to_vec();
        a.extend(["--seeds", spec]);
        assert_eq!(seeds_of(&a), want, "bench --seeds {spec}");
    }
    let dir = tempfile::tempdir().unwrap();
    let out_file = dir.path().join("s.jsonl");
    let records = common::batch(
        ["worlds/u_trap.toml", "--algo", "astar", "--seeds", "2"],
        &out_file,
    );
    let mut seeds: Vec<u64> = records
        .iter()
        .map(|r| r["seed"].as_u64().unwrap())
        .collect();
    seeds.sort();
    assert_eq!(seeds, vec![1, 2], "batch --seeds 2 is seeds 1 and 2");
    for bad in ["0", "3..1", "1..99999999999", "x"] {
        for cmd in ["bench", "paper"] {
            let err = common::expect(2, [cmd, "--seeds", bad]).stderr;
            assert!(err.contains("--seeds"), "{err}");
        }
    }
}

/// Issue #17: `--start-cell C,R` / `--goal-cell C,R` take a Moving AI map's own column and
/// row (rows from the top, as in .scen): the .scen file's third pair, copied as it reads,
/// plans its octile optimum with A*, in plan, simulate and bench alike; a cell off the map
/// is bad input naming the flag; a point and a cell for the same end conflict.
#[test]
fn start_and_goal_cells_read_as_the_scen_file_counts_them() {
    let cells = [
        "--start-cell",
        "1,13",
        "--goal-cell",
        "4,12",
        "--algo",
        "astar",
    ];
    let (code, v) = common::run_json("plan", &[&["tests/data/arena.map"][..], &cells].concat());
    assert_eq!(code, 0, "{v}");
    // Cell (C, R) of a 49-row map: x = C + 0.5, y = 49 - R - 0.5.
    assert_eq!(v["start"], serde_json::json!([1.5, 35.5]));
    assert_eq!(v["goal"], serde_json::json!([4.5, 36.5]));
    let len = v["length"].as_f64().unwrap();
    assert!((len - 3.41421).abs() < 1e-3, "{len}");
    let (code, v) = common::run_json(
        "simulate",
        &[&["tests/data/arena.map"][..], &cells].concat(),
    );
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["plan"]["start"], serde_json::json!([1.5, 35.5]));
    // bench: a copy of the map without its .scen beside it (else the .scen's pairs run).
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("arena.map");
    std::fs::copy("tests/data/arena.map", &map).unwrap();
    let map = map.to_string_lossy().into_owned();
    let (code, v) = common::run_json(
        "bench",
        &[
            &map,
            "--start-cell",
            "1,13",
            "--goal-cell",
            "4,12",
            "--algos",
            "astar",
        ],
    );
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["results"][0]["start"], serde_json::json!([1.5, 35.5]));
    assert_eq!(v["results"][0]["goal"], serde_json::json!([4.5, 36.5]));
    let err = common::expect(
        2,
        [
            "plan",
            "tests/data/arena.map",
            "--start-cell",
            "49,0",
            "--goal-cell",
            "4,12",
        ],
    )
    .stderr;
    assert!(
        err.contains("--start-cell") && err.contains("off the map"),
        "{err}"
    );
    common::expect(
        2,
        [
            "plan",
            "tests/data/arena.map",
            "--start-cell",
            "1,13",
            "--start",
            "1,1",
        ],
    );
}

/// A batch record's replay writes files of its own (issue #39, friction 1): it leaves out the
/// batch's `--html` (which it rewrote with a single run's page) and names its picture and
/// trajectory after the swept values, so two combinations never share one. Run, the replay
/// leaves the batch's report as it was.
#[test]
fn batch_replays_write_names_of_their_own() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("runs.jsonl");
    let html = dir.path().join("report.html");
    let world = std::fs::canonicalize("worlds/paper.toml").unwrap();
    let records = common::batch(
        [
            world.to_str().unwrap(),
            "--seeds",
            "1",
            "--iterations",
            "3",
            "--sweep",
            "planner.ants=5,6",
            "--html",
            html.to_str().unwrap(),
        ],
        &out,
    );
    assert_eq!(records.len(), 2);
    let report = std::fs::read(&html).unwrap();
    let mut pngs = Vec::new();
    for r in &records {
        let replay = r["replay"].as_str().unwrap();
        assert!(!replay.contains("--html"), "{replay}");
        let png = replay
            .split_whitespace()
            .skip_while(|w| *w != "--png")
            .nth(1)
            .unwrap();
        let ants = r["params"]["planner.ants"].as_i64().unwrap();
        assert_eq!(png, format!("paper-seed1-ants{ants}.png"), "{replay}");
        pngs.push(png.to_string());
        // Run the replay beside the batch's report: it writes its own files, not the report.
        let words: Vec<&str> = replay.split_whitespace().skip(1).collect();
        let ran = antnav()
            .args(&words)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            ran.status.success(),
            "{}",
            String::from_utf8_lossy(&ran.stderr)
        );
        for f in [png.to_string(), png.replace(".png", ".csv")] {
            assert!(dir.path().join(&f).is_file(), "{f} not written");
        }
    }
    assert_ne!(pngs[0], pngs[1]);
    assert_eq!(
        std::fs::read(&html).unwrap(),
        report,
        "the batch's report was rewritten"
    );
}
