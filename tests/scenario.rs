//! What-if scenarios and batches (issue #5).

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use antnav::planner::{HacoConfig, Moves};
use antnav::runs::batch::{self, RunRecord};
use antnav::runs::job::{self, JobOptions};
use antnav::runs::scenario::{Replan, Scenario};
use serde_json::Value;

use crate::common;

use common::antnav;

/// Iterations to the first valid ant of the replan after the crate lands, per seed.
fn replan_iterations(replan: Replan, seeds: std::ops::RangeInclusive<u64>) -> Vec<usize> {
    let input = Path::new("worlds/scenarios/zigzag_blocked.toml");
    seeds
        .filter_map(|seed| {
            let opts = JobOptions {
                config: HacoConfig {
                    seed,
                    moves: Moves::Forward3,
                    iterations: 120,
                    ..HacoConfig::paper()
                },
                replan,
                ..JobOptions::default()
            };
            let j = job::run(input, &opts).unwrap();
            let r = j.replans.first()?;
            // A replan the colony could not solve counts as the whole budget.
            Some(r.iterations_to_valid.unwrap_or(120))
        })
        .collect()
}

#[test]
fn warm_replanning_finds_a_valid_path_in_fewer_iterations_than_cold() {
    // The paper's ants (forward3, eta = 1) in the zig-zag: a cold colony has to find its way
    // through the remaining baffles again; a warm one keeps its trails.
    let warm = replan_iterations(Replan::Warm, 1..=8);
    let cold = replan_iterations(Replan::Cold, 1..=8);
    assert!(
        warm.len() >= 6 && cold.len() >= 6,
        "replans: {warm:?} {cold:?}"
    );
    let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len() as f64;
    let (w, c) = (mean(&warm), mean(&cold));
    eprintln!("iterations to a valid path: warm {warm:?} (mean {w}), cold {cold:?} (mean {c})");
    assert!(w <= 2.0, "warm {warm:?}");
    assert!(c >= 3.0 * w, "warm {w} vs cold {c}: {warm:?} {cold:?}");
}

#[test]
fn scenario_json_has_events_and_replans_and_the_robot_arrives() {
    let out = common::run(["simulate", "worlds/scenarios/paper_blocked.toml", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: Value = common::json(&out);
    let events = v["events"].as_array().unwrap();
    assert_eq!(events.len(), 2);
    assert_eq!(events[0]["kind"], "add");
    assert_eq!(events[0]["obstacle"], "box-1");
    assert_eq!(events[0]["blocked_path"], true);
    assert_eq!(events[1]["kind"], "remove");
    let replans = v["replans"].as_array().unwrap();
    assert_eq!(replans.len(), 1);
    for key in ["t", "trigger", "length", "plan_ms", "iterations_to_valid"] {
        assert!(!replans[0][key].is_null(), "replans[0].{key}");
    }
    assert_eq!(replans[0]["trigger"], "event");
    assert!(replans[0]["cause"].as_str().unwrap().contains("box-1"));
    // The colony's replan started from the first plan's pheromone; a grid baseline keeps
    // none, so its replan is not warm whatever --replan says.
    assert_eq!(replans[0]["warm"], true);
    let (_, astar) = common::run_json(
        "simulate",
        &["worlds/scenarios/paper_blocked.toml", "--algo", "astar"],
    );
    assert_eq!(astar["replans"][0]["warm"], false, "{}", astar["replans"]);
    assert_eq!(v["collisions"].as_array().unwrap().len(), 0);
    // --scenario works too, and a cold replan is marked as such.
    let out = common::run([
        "simulate",
        "--scenario",
        "worlds/scenarios/paper_blocked.toml",
        "--replan",
        "cold",
        "--json",
    ]);
    let v: Value = common::json(&out);
    assert_eq!(v["replans"][0]["warm"], false);
}

#[test]
fn an_obstacle_landing_on_the_robot_is_a_recorded_collision() {
    let dir = tempfile::tempdir().unwrap();
    let world = std::fs::canonicalize("worlds/paper.toml").unwrap();
    let p = dir.path().join("drop.toml");
    // At t = 2 s the robot is about 20 along its way from (20, 150) towards (77, 189).
    std::fs::write(
        &p,
        format!(
            "world = {world:?}\n[[events]]\nat = 2.0\nadd = {{ shape = \"circle\", center = [30.0, 157.0], radius = 8.0, name = \"rock\" }}\n"
        ),
    )
    .unwrap();
    let out = common::run([OsStr::new("simulate"), p.as_os_str(), OsStr::new("--json")]);
    let v: Value = common::json(&out);
    assert_eq!(v["events"][0]["on_robot"], true, "{}", v["events"]);
    let hits = v["collisions"].as_array().unwrap();
    assert!(hits.iter().any(|h| h["obstacle"] == "rock"), "{hits:?}");
    assert_eq!(out.status.code(), Some(4));
}

#[test]
fn an_obstacle_landing_on_the_start_at_t_0_is_what_it_is_a_moment_later() {
    // Issue #12: at = 0 gave "no path" (exit 3, on_robot false), at = 0.001 a collision.
    let dir = tempfile::tempdir().unwrap();
    let world = std::fs::canonicalize("worlds/paper.toml").unwrap();
    let mut seen = Vec::new();
    for at in ["0.0", "0.001"] {
        let p = dir.path().join(format!("drop_{at}.toml"));
        std::fs::write(
            &p,
            format!(
                "world = {world:?}\n[[events]]\nat = {at}\nadd = {{ shape = \"circle\", center = [20.0, 150.0], radius = 5.0, name = \"drop\" }}\n\
                 [[events]]\nat = 0.0\nadd = {{ shape = \"circle\", center = [200.0, 30.0], radius = 5.0, name = \"far\" }}\n"
            ),
        )
        .unwrap();
        let out = common::run([OsStr::new("simulate"), p.as_os_str(), OsStr::new("--json")]);
        let v: Value = common::json(&out);
        let drop = v["events"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["obstacle"] == "drop")
            .cloned()
            .unwrap();
        assert_eq!(drop["on_robot"], true, "at = {at}: {}", v["events"]);
        let hits = v["collisions"].as_array().unwrap();
        assert!(
            hits.iter().any(|h| h["obstacle"] == "drop"),
            "at = {at}: {hits:?}"
        );
        seen.push((out.status.code(), v["end_reason"].clone()));
    }
    assert_eq!(seen[0], seen[1]);
    assert_eq!(seen[0].0, Some(4));
}

#[test]
fn bad_scenarios_are_refused_with_the_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let world = std::fs::canonicalize("worlds/paper.toml").unwrap();
    let cases = [
        (
            "[[events]]\nat = 1.0\nremove = \"nothing\"\n",
            "events[0].remove: no obstacle named \"nothing\"",
        ),
        (
            "[[events]]\nat = 1.0\nremove = \"b1\"\nadd = { shape = \"circle\", center = [1.0, 1.0], radius = 1.0 }\n",
            "needs exactly one of add, remove, move",
        ),
        (
            "[[events]]\nat = -1.0\nremove = \"b1\"\n",
            "at: must be a finite time >= 0",
        ),
        (
            "[[events]]\nat = 1.0\nadd = { shape = \"blob\", center = [1.0, 1.0] }\n",
            "unknown shape \"blob\"",
        ),
        (
            "[[events]]\nat = 1.0\nmove = { name = \"b1\", centre = [1.0, 1.0] }\n",
            "centre",
        ),
    ];
    for (k, (events, expect)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("bad{k}.toml"));
        std::fs::write(&p, format!("world = {world:?}\n{events}")).unwrap();
        let e = match Scenario::from_file(&p) {
            Ok(_) => panic!("case {k} accepted"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(&format!("bad{k}.toml:")), "{e}");
        assert!(e.contains(expect), "case {k}: {e}");
    }
    let p = dir.path().join("noworld.toml");
    std::fs::write(&p, "world = \"missing.toml\"\n").unwrap();
    let e = Scenario::from_file(&p).err().unwrap().to_string();
    assert!(e.contains("noworld.toml:1:9: world: no world file"), "{e}");
}

fn batch(args: &[&str], out: &Path) -> Vec<RunRecord> {
    common::batch(args, out);
    let mut r: Vec<RunRecord> = batch::read_records(out)
        .unwrap()
        .iter()
        .map(RunRecord::without_timing)
        .collect();
    r.sort_by(|a, b| a.input.cmp(&b.input).then(a.seed.cmp(&b.seed)));
    r
}

#[test]
fn an_interrupted_batch_resumes_to_the_same_results() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "worlds/clutter.toml",
        "worlds/scenarios/clutter_moves.toml",
        "--seeds",
        "1..4",
        "--jobs",
        "2",
    ];
    let full = batch(&args, &dir.path().join("full.jsonl"));
    assert_eq!(full.len(), 8);
    // Interrupt: keep three finished lines and half of a fourth.
    let text = std::fs::read_to_string(dir.path().join("full.jsonl")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let partial = format!(
        "{}\n{}\n{}\n{}",
        lines[0],
        lines[1],
        lines[2],
        &lines[3][..lines[3].len() / 2]
    );
    let resumed_path = dir.path().join("resumed.jsonl");
    std::fs::write(&resumed_path, partial).unwrap();
    let resumed = batch(&args, &resumed_path);
    assert_eq!(resumed, full);
    // Running again does nothing new.
    let again = batch(&args, &resumed_path);
    assert_eq!(again, full);
    assert_eq!(
        std::fs::read_to_string(&resumed_path)
            .unwrap()
            .lines()
            .count(),
        8
    );
}

#[test]
fn the_union_of_the_shards_is_the_whole_batch() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "worlds/clutter.toml",
        "worlds/u_trap.toml",
        "--seeds",
        "1..3",
    ];
    let whole = batch(&args, &dir.path().join("whole.jsonl"));
    let mut parts: Vec<PathBuf> = Vec::new();
    for k in 1..=3 {
        let p = dir.path().join(format!("part{k}.jsonl"));
        let mut a = args.to_vec();
        let shard = format!("{k}/3");
        a.extend(["--shard", &shard]);
        batch(&a, &p);
        parts.push(p);
    }
    let merged = dir.path().join("merged.jsonl");
    let mut merge: Vec<&OsStr> = vec![OsStr::new("merge")];
    merge.extend(parts.iter().map(|p| p.as_os_str()));
    merge.extend([OsStr::new("--out"), merged.as_os_str()]);
    let table = common::expect(0, merge).stdout;
    assert!(table.contains("| worlds/u_trap.toml | 3 |"), "{table}");
    let mut m: Vec<RunRecord> = batch::read_records(&merged)
        .unwrap()
        .iter()
        .map(RunRecord::without_timing)
        .collect();
    m.sort_by(|a, b| a.input.cmp(&b.input).then(a.seed.cmp(&b.seed)));
    assert_eq!(m, whole);
    // A part that is missing is an error that names it, not a smaller summary (issue #12).
    let gone = dir.path().join("part9.jsonl");
    let r = common::expect(
        2,
        [OsStr::new("merge"), parts[0].as_os_str(), gone.as_os_str()],
    );
    assert!(r.stderr.contains("part9.jsonl"));
}

#[test]
fn jitter_moves_obstacles_reproducibly() {
    let dir = tempfile::tempdir().unwrap();
    let a = batch(
        &["worlds/clutter.toml", "--seeds", "1..3", "--jitter", "3"],
        &dir.path().join("a.jsonl"),
    );
    let b = batch(
        &["worlds/clutter.toml", "--seeds", "1..3", "--jitter", "3"],
        &dir.path().join("b.jsonl"),
    );
    let c = batch(
        &["worlds/clutter.toml", "--seeds", "1..3"],
        &dir.path().join("c.jsonl"),
    );
    assert_eq!(a, b);
    assert_ne!(
        a.iter().map(|r| r.length).collect::<Vec<_>>(),
        c.iter().map(|r| r.length).collect::<Vec<_>>()
    );
    assert!(a.iter().all(|r| r.jitter == 3.0));
}

#[test]
fn resume_reuses_only_records_made_the_same_way_and_says_what_differs() {
    // Issue #12: resuming with --jitter 5 --algo astar reused results made without them.
    let dir = tempfile::tempdir().unwrap();
    let world = dir.path().join("w.toml");
    std::fs::copy("worlds/paper.toml", &world).unwrap();
    let w = world.to_str().unwrap();
    let out = dir.path().join("r.jsonl");
    let first = batch(&[w, "--seeds", "1..2"], &out);
    assert!(
        first
            .iter()
            .all(|r| r.settings_sha256.is_some() && r.input_sha256.is_some())
    );
    let o = jittered_batch(w, &out);
    assert_eq!(o.status.code(), Some(0));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("made with other settings"), "{err}");
    assert!(
        err.contains("jitter: 0.0 -> 5.0") && err.contains("planner.algo"),
        "{err}"
    );
    let now = batch::read_records(&out).unwrap();
    assert_eq!(now.len(), 2);
    assert!(now.iter().all(|r| r.jitter == 5.0), "{now:?}");
    // Nothing is lost: the old records are set aside.
    let aside = batch::read_records(&dir.path().join("r.jsonl.stale.jsonl")).unwrap();
    assert_eq!(aside.len(), 2);
    assert!(aside.iter().all(|r| r.jitter == 0.0));
    // The same settings again reuse everything; an edited input file is run again.
    let o = jittered_batch(w, &out);
    assert!(String::from_utf8_lossy(&o.stderr).contains("2 of 2 runs already in"));
    let text = std::fs::read_to_string(&world).unwrap();
    std::fs::write(
        &world,
        text.replace("name = \"paper\"", "name = \"paper2\""),
    )
    .unwrap();
    let o = jittered_batch(w, &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("another content of the input file"), "{err}");
}

#[test]
fn a_second_batch_on_the_same_output_is_refused() {
    // Issue #12: two batches on one --out wrote every (input, seed) twice.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let held = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&out)
        .unwrap();
    held.lock().unwrap();
    let err = common::expect(
        2,
        [
            OsStr::new("batch"),
            OsStr::new("worlds/paper.toml"),
            OsStr::new("--seeds"),
            OsStr::new("1"),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    )
    .stderr;
    assert!(err.contains("another antnav batch is writing"), "{err}");
    held.unlock().unwrap();
    assert_eq!(batch(&["worlds/paper.toml", "--seeds", "1"], &out).len(), 1);
}

/// `antnav batch W --seeds 1..2 --jitter 5 --algo astar --out OUT`.
fn jittered_batch(w: &str, out: &Path) -> std::process::Output {
    antnav()
        .args([
            "batch", w, "--seeds", "1..2", "--jitter", "5", "--algo", "astar", "--out",
        ])
        .arg(out)
        .output()
        .unwrap()
}

/// Issue #41: a stale batch's message listed differences that were only float noise
/// (`rho 0.9 -> 0.8999999761581421`, `dt 0.01666667 -> 0.01666666753590107`): the settings
/// file's rounding, or an f32 an older antnav held. Values compare at the precision they
/// were written with and print in their shortest form.
#[test]
fn stale_settings_list_real_differences_only_in_their_shortest_form() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let side = dir.path().join("r.jsonl.settings.json");
    let run = |extra: &[&str]| -> String {
        let o = antnav()
            .args([
                "batch",
                "worlds/u_trap.toml",
                "--seeds",
                "1",
                "--dt",
                "0.016666666666666666",
            ])
            .args(extra)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    run(&[]);
    // Another jitter: that, and nothing else, differs (dt has all its digits).
    let err = run(&["--jitter", "0.5"]);
    assert!(err.contains("made with other settings"), "{err}");
    assert!(err.contains("(jitter: 0.0 -> 0.5)"), "{err}");
    // A settings file of an older antnav: rho as the f32 it held, dt at 7 digits.
    let edit = |rho: f64, dt: f64| {
        let mut s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
        s["settings"]["planner"]["rho"] = serde_json::json!(rho);
        s["settings"]["sim"]["dt"] = serde_json::json!(dt);
        std::fs::write(&side, s.to_string()).unwrap();
    };
    edit(0.8999999761581421, 0.01666667);
    let err = run(&["--jitter", "1"]);
    assert!(err.contains("(jitter: 0.5 -> 1.0)"), "{err}");
    assert!(!err.contains("rho") && !err.contains("sim.dt"), "{err}");
    // A real difference prints each side in its shortest form.
    edit(0.8999999761581421, 0.016666666666666666);
    let err = run(&["--jitter", "1", "--rho", "0.8"]);
    assert!(err.contains("planner.rho: 0.9 -> 0.8"), "{err}");
    assert!(!err.contains("0.8999999761581421"), "{err}");
}
