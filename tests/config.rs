//! A study in one file and parameter sweeps (issue #17): `--config FILE` (TOML or YAML)
//! sets the flags, flags override it, mistakes name the file and line; `batch --sweep`
//! runs every combination, records its params, summarises per (input, params), resumes and
//! shards over the whole product.

use crate::common;

use common::{run, run_json, write};
use serde_json::Value;

#[test]
fn a_config_file_sets_the_flags_and_a_flag_overrides_it() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        &dir,
        "study.toml",
        "[planner]\nants = 6\nrandom_ants = 2\niterations = 7\nrefine = false\n[robot]\nradius = 2.5\n[controller]\ncruise_speed = 4.0\n[sim]\ndt = 0.02\n",
    );
    let (code, v) = run_json("plan", &["worlds/paper.toml", "--config", &cfg]);
    assert_eq!(code, 0);
    assert_eq!(v["ants"], 6);
    assert_eq!(v["random_ants"], 2);
    assert_eq!(v["config"]["iterations"], 7);
    assert_eq!(v["refined"], false);
    // radius 2.5 + the world's safety 1.
    assert_eq!(v["grid"]["inflation"], 3.5);
    let (_, v) = run_json(
        "plan",
        &[
            "worlds/paper.toml",
            "--config",
            &cfg,
            "--ants",
            "9",
            "--refine",
        ],
    );
    assert_eq!(v["ants"], 9);
    assert_eq!(v["refined"], true);
    // simulate takes the controller and sim sections too.
    let (_, v) = run_json("simulate", &["worlds/paper.toml", "--config", &cfg]);
    assert_eq!(v["dt"], 0.02);
    assert_eq!(v["controller"]["desired_speed"], 4.0);
    // And YAML.
    let yaml = write(
        &dir,
        "study.yaml",
        "planner:\n  ants: 4\n  random_ants: 1\n",
    );
    let (_, v) = run_json("plan", &["worlds/paper.toml", "--config", &yaml]);
    assert_eq!(v["ants"], 4);
}

#[test]
fn config_mistakes_name_the_file_the_line_and_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, want) in [
        (
            "key.toml",
            "[planner]\nants = 3\nbogus = 1\n",
            ":3:1: planner.bogus: unknown key",
        ),
        (
            "section.toml",
            "[planer]\nants = 3\n",
            "planer: unknown section",
        ),
        ("syntax.toml", "[planner]\nants = = 3\n", ":2:"),
        (
            "type.toml",
            "[planner]\nstart = [1.0]\n",
            "planner.start: expected [x, y]",
        ),
    ] {
        let f = write(&dir, name, text);
        let err = common::expect(2, ["plan", "worlds/paper.toml", "--config", &f]).stderr;
        assert!(err.contains(name) && err.contains(want), "{name}: {err}");
    }
}

#[test]
fn the_shipped_configs_run() {
    for (cmd, world, cfg) in [
        ("plan", "worlds/clutter.toml", "configs/quick.toml"),
        ("plan", "worlds/paper.toml", "configs/paper.toml"),
        (
            "simulate",
            "worlds/scenarios/warehouse_pallet.toml",
            "configs/conservative.toml",
        ),
    ] {
        let (code, v) = run_json(cmd, &[world, "--config", cfg]);
        assert_eq!(code, 0, "{cfg}: {v}");
    }
    let (_, v) = run_json(
        "plan",
        &["worlds/paper.toml", "--config", "configs/paper.toml"],
    );
    assert_eq!(v["config"]["moves"], "forward3");
    assert_eq!(v["refined"], false);
}

fn lines(path: &std::path::Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn a_sweep_runs_every_combination_and_records_its_params() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let summary = dir.path().join("s.json");
    let sweep = [
        "--sweep",
        "robot.radius=1.5,2.0",
        "--sweep",
        "planner.ants=6,10",
    ];
    let mut args = vec!["worlds/u_trap.toml", "--seeds", "1..2"];
    args.extend_from_slice(&sweep);
    args.extend_from_slice(&["--summary", summary.to_str().unwrap()]);
    let recs = common::batch(&args, &out);
    assert_eq!(recs.len(), 8, "2 radii x 2 colony sizes x 2 seeds");
    let mut combos: Vec<String> = recs.iter().map(|r| r["params"].to_string()).collect();
    combos.sort();
    combos.dedup();
    assert_eq!(combos.len(), 4, "{combos:?}");
    assert!(recs.iter().all(
        |r| r["params"]["robot.radius"].is_number() && r["params"]["planner.ants"].is_number()
    ));
    // The swept values really were used: a wider robot keeps a wider margin.
    let clear = |radius: f64| -> f64 {
        recs.iter()
            .filter(|r| r["params"]["robot.radius"].as_f64() == Some(radius))
            .map(|r| r["min_clearance"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min)
    };
    assert!(clear(2.0) > clear(1.5), "{} vs {}", clear(2.0), clear(1.5));
    let s: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let rows = s.as_array().unwrap();
    assert_eq!(rows.len(), 4);
    assert!(
        rows.iter()
            .all(|r| r["runs"] == 2 && r["params"].is_object())
    );
    // Resume: nothing left to run.
    let again = common::expect(
        0,
        ["batch"]
            .iter()
            .chain(&args)
            .chain(&["--out", out.to_str().unwrap()]),
    );
    assert!(again.stderr.contains("8 of 8 runs already"));
    assert_eq!(lines(&out).len(), 8);
    // Shards cover the whole product, each run once.
    let mut parts = Vec::new();
    for k in 1..=3 {
        let part = dir.path().join(format!("p{k}.jsonl"));
        let shard = format!("{k}/3");
        let mut a = vec!["worlds/u_trap.toml", "--seeds", "1..2", "--shard", &shard];
        a.extend_from_slice(&sweep);
        common::batch(&a, &part);
        parts.push(part);
    }
    let merged = dir.path().join("m.jsonl");
    let mut m = vec!["merge".to_string()];
    m.extend(parts.iter().map(|p| p.to_string_lossy().into_owned()));
    m.extend(["--out".into(), merged.to_string_lossy().into_owned()]);
    common::expect(0, &m);
    let strip = |mut v: Vec<Value>| {
        for r in &mut v {
            r["plan_ms"] = Value::Null;
        }
        let mut s: Vec<String> = v.iter().map(|r| r.to_string()).collect();
        s.sort();
        s
    };
    assert_eq!(strip(lines(&merged)), strip(lines(&out)));
}

#[test]
fn bad_sweeps_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    for (sweep, extra, want) in [
        ("robot.wings=1,2", None, "unknown key robot.wings"),
        ("radius=1,2", None, "the key is section.key"),
        ("robot.radius=", None, "no values"),
        (
            "robot.radius=1,2",
            Some("--radius"),
            "--radius is given as well",
        ),
        // Issue #41: a value twice ran every run twice.
        (
            "planner.ants=5,5",
            None,
            "planner.ants: the value 5 is given twice",
        ),
        (
            "robot.radius=1,1.0",
            None,
            "robot.radius: the values 1 and 1.0 are the same value",
        ),
    ] {
        let mut args = vec![
            "batch",
            "worlds/u_trap.toml",
            "--seeds",
            "1",
            "--out",
            out.to_str().unwrap(),
            "--sweep",
            sweep,
        ];
        if let Some(f) = extra {
            args.extend_from_slice(&[f, "1.0"]);
        }
        let err = common::expect(2, &args).stderr;
        assert!(err.contains(want), "{sweep}: {err}");
    }
}

/// Issue #41: `--sweep k=5 --sweep k=6` silently kept 6; a key a config file sets and a
/// sweep sweeps said `--radius is given as well` of a flag nobody gave.
#[test]
fn a_sweep_key_is_given_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let out = out.to_str().unwrap();
    let base = ["batch", "worlds/u_trap.toml", "--seeds", "1", "--out", out];
    let mut twice = base.to_vec();
    twice.extend(["--sweep", "planner.ants=5", "--sweep", "planner.ants=6"]);
    let err = common::expect(2, &twice).stderr;
    assert!(
        err.contains("--sweep planner.ants: the key is given twice")
            && err.contains("--sweep planner.ants=5 and --sweep planner.ants=6"),
        "{err}"
    );
    assert!(!std::path::Path::new(out).exists(), "nothing ran");
    let cfg = write(&dir, "study.toml", "[robot]\nradius = 2.0\n");
    let mut both = base.to_vec();
    both.extend(["--config", &cfg, "--sweep", "robot.radius=1,2"]);
    let err = common::expect(2, &both).stderr;
    assert!(
        err.contains("--sweep robot.radius: the config file")
            && err.contains("study.toml sets robot.radius as well"),
        "{err}"
    );
}

#[test]
fn plan_on_a_scenario_and_batch_seed_say_what_to_do_instead() {
    let r = common::expect(2, ["plan", "worlds/scenarios/paper_blocked.toml"]);
    assert!(r.stderr.contains("antnav simulate"));
    let dir = tempfile::tempdir().unwrap();
    let r = dir.path().join("r.jsonl");
    let ran = common::expect(
        2,
        [
            "batch",
            "worlds/paper.toml",
            "--seeds",
            "1",
            "--seed",
            "3",
            "--out",
            r.to_str().unwrap(),
        ],
    );
    assert!(ran.stderr.contains("give --seeds"));
}

#[test]
fn every_subcommand_lists_its_exit_codes() {
    for c in [
        "plan", "simulate", "batch", "merge", "validate", "bench", "paper",
    ] {
        let out = run([c, "--help"]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("Exit codes:"), "{c} --help:\n{text}");
        assert!(text.contains("--config"), "{c} --help has no --config");
    }
}

/// Each subcommand's flags sit under headings, in the order of the data flow (input,
/// planner, robot, controller, simulation, runs, output), with none left among "Options".
#[test]
fn help_groups_flags_under_headings() {
    let want: &[(&str, &[&str])] = &[
        ("plan", &["Input:", "Planner:", "Robot:", "Output:"]),
        (
            "simulate",
            &[
                "Input:",
                "Planner:",
                "Robot:",
                "Controller:",
                "Simulation:",
                "Output:",
            ],
        ),
        (
            "batch",
            &[
                "Input:",
                "Planner:",
                "Robot:",
                "Simulation:",
                "Runs:",
                "Output:",
            ],
        ),
        (
            "bench",
            &["Input:", "Planner:", "Robot:", "Runs:", "Output:"],
        ),
        ("validate", &["Input:", "Checks:", "Robot:", "Output:"]),
    ];
    for (c, headings) in want {
        let out = run([c, "--help"]);
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        let lines: Vec<&str> = text.lines().collect();
        let mut last = 0;
        for h in *headings {
            let at = lines
                .iter()
                .position(|l| l == h)
                .unwrap_or_else(|| panic!("{c} --help has no {h}:\n{text}"));
            assert!(at > last, "{c} --help: {h} out of order:\n{text}");
            last = at;
        }
        // "Options:" keeps only --help (and -V at the top level).
        let opts = lines.iter().position(|l| *l == "Options:").unwrap();
        let next = lines[opts + 1..]
            .iter()
            .position(|l| l.ends_with(':') && !l.starts_with(' '))
            .unwrap();
        let flags: Vec<&&str> = lines[opts + 1..opts + 1 + next]
            .iter()
            .filter(|l| l.trim_start().starts_with('-'))
            .collect();
        assert_eq!(
            flags.len(),
            1,
            "{c} --help: flags without a heading: {flags:?}"
        );
    }
}

#[test]
fn mistakes_are_said_plainly() {
    let dir = tempfile::tempdir().unwrap();
    // A missing output folder is named, not a temporary file in it.
    let err = common::expect(
        2,
        [
            "plan",
            "worlds/paper.toml",
            "--svg",
            "/nonexistent-antnav/dir/x.svg",
        ],
    )
    .stderr;
    assert!(
        err.contains("the folder /nonexistent-antnav/dir does not exist") && !err.contains(".tmp"),
        "{err}"
    );
    // serde's type names become words.
    let w = write(
        &dir,
        "w.toml",
        "width = 10\nheight = 10\ncell = \"a\"\nstart = [1, 1]\ngoal = [9, 9]\n",
    );
    let out = run(["plan", &w]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("expected a number") && !err.contains("f64"),
        "{err}"
    );
    // A grid map's stand-in endpoints are said, and the text output prints start and goal.
    let out = run(["plan", "tests/data/arena.map"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("names no start or goal; using start"), "{err}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("  task     start ("));
}

/// A negative value reaches the flag's own check (which names the valid range) instead of
/// clap's tip to write `-- -1`, and a point may have negative coordinates, as a ROS map's
/// often do.
#[test]
fn negative_values_reach_the_flags_checks() {
    let err = common::expect(2, ["plan", "worlds/paper.toml", "--cell", "-1"]).stderr;
    assert!(
        err.contains("--cell: must be a finite number > 0") && !err.contains("-- -1"),
        "{err}"
    );
    let err = common::expect(2, ["plan", "worlds/paper.toml", "--start", "-1,20"]).stderr;
    assert!(
        err.contains("--start: [-1, 20] is outside the world"),
        "{err}"
    );
    let out = run(["simulate", "worlds/paper.toml", "--dt", "-0.5"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--dt: must be between"), "{err}");
}

/// Mistakes that do not stop a run are warned about: an obstacle wholly outside the world
/// (plan and simulate, and in simulate's JSON), a cruise speed above the wheels' top speed
/// (with the speed the robot cruises at instead).
#[test]
fn harmless_mistakes_are_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(
        &dir,
        "w.toml",
        "name = \"w\"\nwidth = 10\nheight = 10\ncell = 0.5\nstart = [1, 1]\ngoal = [9, 9]\n\
         [[obstacles]]\nname = \"lost\"\nshape = \"circle\"\ncenter = [50, 5]\nradius = 1\n",
    );
    let err = common::expect(0, ["plan", &w]).stderr;
    assert!(
        err.contains("warning") && err.contains("obstacle lost (obstacles[0]) lies wholly outside"),
        "{err}"
    );
    let (code, v) = run_json("simulate", &[&w, "--cruise-speed", "100"]);
    assert_eq!(code, 0);
    let warnings: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[1].contains("--cruise-speed 100 is above"),
        "{warnings:?}"
    );
    let top = v["robot"]["max_wheel_speed"].as_f64().unwrap();
    assert!(
        warnings[1].ends_with(&format!("it cruises at {top}")),
        "{warnings:?}"
    );
    // Without the mistakes: no warnings.
    let (_, v) = run_json("simulate", &["worlds/paper.toml"]);
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(0));
}

/// A ROS map whose image is there only gzipped (`map.pgm.gz` beside the YAML that names
/// `map.pgm`), or named as `.gz`, is read; the same cells as the plain image.
#[test]
fn a_gzipped_map_image_is_read() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let pgm = std::fs::read("tests/data/nav2_crop.pgm").unwrap();
    let yaml = std::fs::read_to_string("tests/data/nav2_crop.yaml").unwrap();
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(&pgm).unwrap();
    std::fs::write(dir.path().join("nav2_crop.pgm.gz"), gz.finish().unwrap()).unwrap();
    let beside = write(&dir, "beside.yaml", &yaml);
    let named = write(
        &dir,
        "named.yaml",
        &yaml.replace("nav2_crop.pgm", "nav2_crop.pgm.gz"),
    );
    let (code, plain) = run_json("plan", &["tests/data/nav2_crop.yaml", "--algo", "astar"]);
    assert_eq!(code, 0, "{plain}");
    for y in [&beside, &named] {
        let (code, v) = run_json("plan", &[y, "--algo", "astar"]);
        assert_eq!(code, 0, "{y}: {v}");
        assert_eq!(v["length"], plain["length"], "{y}");
        assert_eq!(v["path"], plain["path"], "{y}");
    }
    // A corrupt one is named, with what is wrong.
    std::fs::write(dir.path().join("bad.pgm.gz"), b"\x1f\x8b\x08\x00garbage").unwrap();
    let bad = write(
        &dir,
        "bad.yaml",
        &yaml.replace("nav2_crop.pgm", "bad.pgm.gz"),
    );
    let err = common::expect(2, ["plan", &bad]).stderr;
    assert!(
        err.contains("bad.pgm.gz: cannot read the map image"),
        "{err}"
    );
}

/// `antnav paper` outside the repository uses the built-in copy of the paper's world, and
/// says so.
#[test]
fn paper_runs_outside_the_repository() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::antnav()
        .current_dir(dir.path())
        .args(["paper", "--seeds", "1", "--out", "out"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("using the copy built into antnav"), "{err}");
    assert!(dir.path().join("out/table1.md").exists());
}

/// Every batch record carries the command that replays it alone, and the text summary
/// lists the worst runs with theirs: run as printed (picture and trajectory included), the
/// replay gives the record's own run.
#[test]
fn a_batch_record_replays_alone() {
    let dir = tempfile::tempdir().unwrap();
    let drop = common::rock_on_robot(&dir);
    let out_file = dir.path().join("r.jsonl");
    let out = common::antnav()
        .current_dir(dir.path())
        .args([
            "batch",
            &drop,
            "--seeds",
            "2",
            "--max-time",
            "8",
            "--jitter",
            "0.5",
            "--sweep",
            "planner.ants=6,8",
            "--out",
            out_file.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(text.contains("4 of 4 runs went wrong"), "{text}");
    let records: Vec<Value> = std::fs::read_to_string(&out_file)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(records.len(), 4);
    // The summary lists three of them, with their commands.
    let listed = records
        .iter()
        .filter(|r| text.contains(r["replay"].as_str().unwrap()))
        .count();
    assert_eq!(listed, 3, "{text}");
    for r in &records {
        let cmd = r["replay"].as_str().expect("a replay command");
        let words: Vec<&str> = cmd.split(' ').collect();
        assert_eq!(&words[..3], &["antnav", "simulate", drop.as_str()], "{cmd}");
        assert!(
            !cmd.contains("--out") && !cmd.contains("--seeds") && !cmd.contains("--sweep"),
            "{cmd}"
        );
        let replay = common::antnav()
            .current_dir(dir.path())
            .args(&words[1..])
            .arg("--json")
            .output()
            .unwrap();
        let v = common::json(&replay);
        for key in ["collisions", "end_reason", "reached_goal"] {
            let got = if key == "collisions" {
                Value::from(v["collisions"].as_array().unwrap().len())
            } else {
                v[key].clone()
            };
            assert_eq!(got, r[key], "{key}: {cmd}");
        }
        assert_eq!(v["distance"], r["distance"], "{cmd}");
        assert_eq!(v["plan"]["length"], r["length"], "{cmd}");
        // Named after the seed and the swept value: the two combinations' files differ.
        let tag = format!("drop-seed{}-ants{}", r["seed"], r["params"]["planner.ants"]);
        assert!(dir.path().join(format!("{tag}.png")).exists(), "{cmd}");
        assert!(dir.path().join(format!("{tag}.csv")).exists(), "{cmd}");
    }
}

/// The controller's keys sweep too (the issue's own example), and batch takes every
/// controller and simulation flag simulate takes: a slower cruise takes longer.
#[test]
fn controller_settings_sweep_in_a_batch() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let recs = common::batch(
        [
            "worlds/u_trap.toml",
            "--seeds",
            "1",
            "--stop-on-collision",
            "--goal-tolerance",
            "0.5",
            "--sweep",
            "controller.cruise_speed=2,4",
            "--sweep",
            "controller.lookahead=1.0,2.0",
            "--max-time",
            "1000",
        ],
        &out,
    );
    assert_eq!(recs.len(), 4);
    let time = |v: f64| -> f64 {
        recs.iter()
            .filter(|r| r["params"]["controller.cruise_speed"].as_f64() == Some(v))
            .map(|r| r["time_s"].as_f64().unwrap())
            .fold(0.0, f64::max)
    };
    assert!(recs.iter().all(|r| r["reached_goal"] == true), "{recs:?}");
    assert!(
        time(2.0) > 1.5 * time(4.0),
        "{} against {}",
        time(2.0),
        time(4.0)
    );
}

/// `units = "m"` in a world file (and a ROS map, in metres) puts the unit after every
/// length and speed in the text output, and in the JSON's `units`; the clearance is given
/// from the robot's centre and from its edge. A unit that is not one is refused with its
/// line.
#[test]
fn units_are_printed_with_lengths_and_speeds() {
    let dir = tempfile::tempdir().unwrap();
    let base = "name = \"w\"\nwidth = 10\nheight = 10\ncell = 0.5\nstart = [1, 1]\ngoal = [9, 9]\n\
                [robot]\nradius = 0.5\n";
    let w = write(&dir, "w.toml", &format!("units = \"m\"\n{base}"));
    let out = run(["simulate", &w]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("length 11.31 m, "), "{text}");
    assert!(text.contains("top wheel speed "), "{text}");
    assert!(
        text.contains(" m/s, accel ") && text.contains(" m/s²"),
        "{text}"
    );
    assert!(
        text.contains("travelled 1") && text.contains(" m\n"),
        "{text}"
    );
    assert!(
        text.contains("from the centre (") && text.contains(" m from the edge)"),
        "{text}"
    );
    let (_, v) = run_json("plan", &[&w]);
    assert_eq!(v["units"], "m");
    assert_eq!(v["robot_radius"], 0.5);
    // Without units: numbers alone.
    let bare = write(&dir, "bare.toml", base);
    let text = String::from_utf8_lossy(&run(["plan", &bare]).stdout).to_string();
    assert!(
        text.contains("length 11.31, ") && !text.contains(" m,"),
        "{text}"
    );
    // A ROS map is in metres.
    let (_, v) = run_json("plan", &["tests/data/nav2_crop.yaml", "--algo", "astar"]);
    assert_eq!(v["units"], "m");
    // Not a unit.
    let bad = write(&dir, "bad.toml", &format!("units = \"two metres\"\n{base}"));
    let err = common::expect(2, ["plan", &bad]).stderr;
    assert!(
        err.contains("bad.toml:") && err.contains("units: expected a unit"),
        "{err}"
    );
}

/// Ctrl-C on a batch says how to resume and leaves only whole records behind (exit 130).
#[cfg(unix)]
#[test]
fn an_interrupted_batch_says_how_to_resume() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let bin = assert_cmd::cargo::cargo_bin("antnav");
    let child = std::process::Command::new(bin)
        .args([
            "batch",
            "worlds/paper.toml",
            "--seeds",
            "1..2000",
            "--jobs",
            "1",
        ])
        .arg("--out")
        .arg(&out)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first record, then interrupt.
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&out).map_or(true, |t| t.lines().count() < 1) {
        assert!(t0.elapsed().as_secs() < 120, "no record after 120 s");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let done = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted after") && err.contains("Run the same command again to resume"),
        "{err}"
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let whole = text
        .lines()
        .filter(|l| serde_json::from_str::<Value>(l).is_ok())
        .count();
    assert!((1..2000).contains(&whole), "{whole} records");
}

/// `--layers paper` adds the paper's layers to a picture; without it they are left out.
#[test]
fn paper_layers_are_drawn_on_request() {
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain.svg");
    let paper = dir.path().join("paper.svg");
    for (file, extra) in [(&plain, None), (&paper, Some("paper"))] {
        let mut args = vec![
            "plan",
            "worlds/clutter.toml",
            "--svg",
            file.to_str().unwrap(),
        ];
        if let Some(l) = extra {
            args.extend(["--layers", l]);
        }
        common::expect(0, args);
    }
    let plain = std::fs::read_to_string(plain).unwrap();
    let paper = std::fs::read_to_string(paper).unwrap();
    assert!(!plain.contains("smell area") && !plain.contains("path0"));
    assert!(paper.contains("smell area") && paper.contains("path0"));
    // Obstacles are named on the map.
    assert!(plain.contains("o12"), "no obstacle names");
}

/// `bench --algo X` runs X alone (as `--algos X`), both together are refused, and a
/// picture's file is named when written.
#[test]
fn bench_honours_algo_and_pictures_say_where_they_went() {
    let (code, v) = run_json("bench", &["worlds/u_trap.toml", "--algo", "astar"]);
    assert_eq!(code, 0);
    let algos: Vec<&str> = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["algo"].as_str().unwrap())
        .collect();
    assert_eq!(algos, ["astar"]);
    common::expect(
        2,
        [
            "bench",
            "worlds/u_trap.toml",
            "--algo",
            "astar",
            "--algos",
            "haco",
        ],
    );
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("p.png");
    let out = run(["plan", "worlds/u_trap.toml", "--png", png.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("antnav: wrote {}", png.display())),
        "{err}"
    );
}
