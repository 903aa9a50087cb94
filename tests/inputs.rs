//! Issue #41, "exact means exact", for the files antnav reads: a path CSV is split at the
//! delimiter its header uses and reads decimal commas; a row with more or fewer fields than
//! the header is refused with its line; a config value is type-checked against its key
//! before anything becomes an argument (a string can never become a flag); a Moving AI row
//! must be exactly as wide as the header says, and there must be exactly as many rows.

use crate::common;

use common::{WALL, validate_json, write};

fn length(points: &[(f64, f64)]) -> f64 {
    points
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum()
}

/// `10,10;9,0` is (10.1, 9.0), beside the wall's top: once it was read as (10, 10), over
/// the wall, and the path called valid.
#[test]
fn a_csv_with_semicolons_reads_decimal_commas() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(&dir, "wall.toml", WALL);
    let p = write(&dir, "eu.csv", "x;y\n2;4\n10,10;9,0\n18;4\n");
    let (code, doc) = validate_json(&[&w, &p]);
    assert_eq!(code, 4, "{doc}");
    let row = &doc["paths"][0];
    assert_eq!(row["verdict"], "collision", "{doc}");
    assert_eq!(row["points"], 3);
    let want = length(&[(2.0, 4.0), (10.1, 9.0), (18.0, 4.0)]);
    let got = row["length"].as_f64().unwrap();
    assert!((got - want).abs() < 1e-9, "length {got}, want {want}");
    // Tab-separated with decimal commas too, and a header-less `;` file.
    for (name, text) in [
        ("eu.tsv", "x\ty\n2\t4\n10,10\t9,0\n18\t4\n"),
        ("bare.csv", "2;4\n10,10;9,0\n18;4\n"),
    ] {
        let p = write(&dir, name, text);
        let (code, doc) = validate_json(&[&w, &p]);
        assert_eq!(code, 4, "{name}: {doc}");
        let got = doc["paths"][0]["length"].as_f64().unwrap();
        assert!(
            (got - want).abs() < 1e-9,
            "{name}: length {got}, want {want}"
        );
    }
    // A plain comma file still reads its decimal points.
    let p = write(&dir, "us.csv", "x,y\n2,4\n10.1,9.0\n18,4\n");
    let (_, doc) = validate_json(&[&w, &p]);
    let got = doc["paths"][0]["length"].as_f64().unwrap();
    assert!((got - want).abs() < 1e-9, "length {got}, want {want}");
}

#[test]
fn a_row_whose_field_count_differs_from_the_headers_is_refused_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(&dir, "wall.toml", WALL);
    for (name, text, want) in [
        // One field too many: the column is the extra field's.
        (
            "long.csv",
            "x,y\n2,4\n10,10,5\n18,4\n",
            "long.csv:3:7: 3 fields, the header has 2",
        ),
        // One too few: the column is the line's end.
        (
            "short.csv",
            "x;y;t\n2;4;0\n10;10\n18;4;2\n",
            "short.csv:3:6: 2 fields, the header has 3",
        ),
        // No header: the first row sets the count.
        (
            "bare.csv",
            "2,4,0\n10,10,1\n18,4\n",
            "bare.csv:3:5: 2 fields, the first row has 3",
        ),
        // OMPL's matrix likewise.
        (
            "m.txt",
            "2 4 0\n10 10 1 7\n18 4 2\n",
            "m.txt:2:9: 4 fields, the first row has 3",
        ),
        // A comma in a `;` file that is not a decimal comma is no number.
        (
            "two.csv",
            "x;y\n2;4\n1,0,0;9\n18;4\n",
            "two.csv:3:1: x: expected a number, got \"1,0,0\"",
        ),
    ] {
        let p = write(&dir, name, text);
        let err = common::expect(2, ["validate", &w, &p]).stderr;
        assert!(err.contains(want), "{name}: {err}");
    }
}

/// A config value of the wrong type once went on as a command-line argument: a string for a
/// boolean became a flag of its own.
#[test]
fn a_config_string_for_a_boolean_is_refused_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let traj = dir.path().join("x.csv");
    let cfg = write(
        &dir,
        "inject.toml",
        &format!(
            "[sim]\nstop_on_collision = \"--trajectory={}\"\n",
            traj.display()
        ),
    );
    let err = common::expect(2, ["simulate", "worlds/paper.toml", "--config", &cfg]).stderr;
    assert!(
        err.contains("inject.toml:2:21: sim.stop_on_collision: expected true or false, got the string \"--trajectory="),
        "{err}"
    );
    assert!(!traj.exists(), "the value became a flag and wrote {traj:?}");
    // YAML says where too.
    let cfg = write(
        &dir,
        "inject.yaml",
        &format!(
            "sim:\n  stop_on_collision: \"--trajectory={}\"\n",
            traj.display()
        ),
    );
    let err = common::expect(2, ["simulate", "worlds/paper.toml", "--config", &cfg]).stderr;
    assert!(
        err.contains("inject.yaml:2:22: sim.stop_on_collision: expected true or false"),
        "{err}"
    );
    assert!(!traj.exists());
}

#[test]
fn a_batch_config_value_cannot_choose_the_shard() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let batch = |cfg: &str| {
        common::run([
            "batch",
            "worlds/u_trap.toml",
            "--seeds",
            "1..6",
            "--ants",
            "4",
            "--random-ants",
            "2",
            "--iterations",
            "2",
            "--max-time",
            "1",
            "--config",
            cfg,
            "--out",
            out.to_str().unwrap(),
        ])
    };
    // The same batch with a boolean given as one runs all six.
    let cfg = write(&dir, "ok.toml", "[sim]\nstop_on_collision = true\n");
    let ran = batch(&cfg);
    assert_eq!(ran.status.code(), Some(0), "{ran:?}");
    let runs = std::fs::read_to_string(&out).unwrap().lines().count();
    assert_eq!(runs, 6);
    std::fs::remove_file(&out).unwrap();
    for (name, text, want) in [
        (
            "bool.toml",
            "[sim]\nstop_on_collision = \"--shard=1/3\"\n",
            "bool.toml:2:21: sim.stop_on_collision: expected true or false, got the string \"--shard=1/3\"",
        ),
        (
            "name.toml",
            "[planner]\nalgo = \"--shard=1/3\"\n",
            "name.toml:2:8: planner.algo: expected one of ",
        ),
        (
            "point.toml",
            "[planner]\nstart = \"--shard=1/3\"\n",
            "point.toml:2:9: planner.start: expected [x, y]",
        ),
    ] {
        let cfg = write(&dir, name, text);
        let ran = batch(&cfg);
        let err = String::from_utf8_lossy(&ran.stderr);
        assert_eq!(ran.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
        assert!(!out.exists(), "{name}: a batch ran");
    }
    // Nor can a swept value.
    let ran = common::run([
        "batch",
        "worlds/u_trap.toml",
        "--seeds",
        "1..6",
        "--out",
        out.to_str().unwrap(),
        "--sweep",
        "sim.stop_on_collision=--shard=1/3",
    ]);
    let err = String::from_utf8_lossy(&ran.stderr);
    assert_eq!(ran.status.code(), Some(2), "{err}");
    assert!(
        err.contains("sim.stop_on_collision: expected true or false"),
        "{err}"
    );
    assert!(!out.exists(), "a batch ran");
}

#[test]
fn config_values_are_type_checked_with_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, want) in [
        (
            "nan.toml",
            "[planner]\nrho = nan\n",
            "nan.toml:2:7: planner.rho: expected a finite number, got NaN",
        ),
        (
            "inf.toml",
            "[robot]\nradius = -inf\n",
            "inf.toml:2:10: robot.radius: expected a finite number, got -inf",
        ),
        (
            "nan.yaml",
            "planner:\n  rho: .nan\n",
            "nan.yaml:2:8: planner.rho: expected a finite number, got NaN",
        ),
        (
            "count.toml",
            "[planner]\nants = \"many\"\n",
            "count.toml:2:8: planner.ants: expected a whole number >= 0, got the string \"many\"",
        ),
        (
            "neg.toml",
            "[planner]\nants = -3\n",
            "neg.toml:2:8: planner.ants: expected a whole number >= 0, got -3",
        ),
        (
            "frac.yaml",
            "planner:\n  iterations: 2.5\n",
            "frac.yaml:2:15: planner.iterations: expected a whole number >= 0, got 2.5",
        ),
        (
            "num.toml",
            "[controller]\ncruise_speed = \"fast\"\n",
            "num.toml:2:16: controller.cruise_speed: expected a finite number, got the string \"fast\"",
        ),
        (
            "bool.toml",
            "[planner]\nrefine = 1\n",
            "bool.toml:2:10: planner.refine: expected true or false, got 1",
        ),
        (
            "point.toml",
            "[planner]\ngoal = [1, nan]\n",
            "point.toml:2:8: planner.goal: expected [x, y] with finite x and y, got [1, NaN]",
        ),
        (
            "moves.toml",
            "[planner]\nmoves = \"sideways\"\n",
            "moves.toml:2:9: planner.moves: expected one of ",
        ),
    ] {
        let f = write(&dir, name, text);
        let err = common::expect(2, ["plan", "worlds/paper.toml", "--config", &f]).stderr;
        assert!(err.contains(want), "{name}: {err}");
        assert!(!err.contains("null"), "{name}: {err}");
    }
    // A value of the right type still works, names given exactly.
    let f = write(
        &dir,
        "ok.toml",
        "[planner]\nalgo = \"haco\"\nmoves = \"all8\"\nants = 4\nrandom_ants = 2\nrho = 0.5\nstart = [20, 150]\nrefine = false\n",
    );
    let (code, v) = common::run_json("plan", &["worlds/paper.toml", "--config", &f]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["ants"], 4);
    assert_eq!(v["config"]["moves"], "all8");
    assert_eq!(v["refined"], false);
}

fn map(rows: &[&str], w: usize, h: usize) -> String {
    let mut s = format!("type octile\nheight {h}\nwidth {w}\nmap\n");
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

#[test]
fn a_moving_ai_map_must_be_exactly_as_wide_and_high_as_its_header() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, want) in [
        (
            "long.map",
            map(&["...", "...@", "..."], 3, 3),
            "long.map:6:4: map: row 1 has 4 cells, the header's width is 3",
        ),
        (
            "short.map",
            map(&["...", "..", "..."], 3, 3),
            "short.map:6:3: map: row 1 has 2 cells, the header's width is 3",
        ),
        (
            "tall.map",
            map(&["...", "...", "...", "..@"], 3, 3),
            "tall.map:8:1: map: more rows than the header's height 3",
        ),
    ] {
        let f = write(&dir, name, &text);
        let err =
            common::expect(2, ["plan", &f, "--start-cell", "0,0", "--goal-cell", "2,2"]).stderr;
        assert!(err.contains(want), "{name}: {err}");
    }
    // Exact sizes read, CRLF line ends and a trailing blank line too.
    let ok = map(&["...", ".@.", "..."], 3, 3).replace('\n', "\r\n") + "\r\n";
    let f = write(&dir, "ok.map", &ok);
    common::expect(0, ["plan", &f, "--start-cell", "0,0", "--goal-cell", "2,2"]);
}

/// `World::from_file` on a grid map (issue #39): not a TOML parse error, but an error that
/// names the file and the function that reads it; that function reads it.
#[test]
fn world_from_file_on_a_grid_map_names_the_loader_that_reads_it() {
    for map in [
        "tests/data/nav2_crop.yaml",
        "tests/data/arena.map",
        "tests/data/classic_20x20.txt",
    ] {
        let path = std::path::Path::new(map);
        let Err(e) = antnav::World::from_file(path) else {
            panic!("{map}: read as a world file");
        };
        let text = e.to_string();
        assert!(
            matches!(e, antnav::Error::Input { .. })
                && text.contains(map)
                && text.contains("antnav::maps::load_world")
                && !text.contains("TOML parse"),
            "{map}: {text}"
        );
        antnav::maps::load_world(path).unwrap_or_else(|e| panic!("{map}: {e}"));
    }
}
