//! Batches on a scheduler (issue #18): `--shard auto` from a Slurm array's or a Kubernetes
//! Indexed Job's environment, and a merge that refuses parts of different batches and
//! names the runs no part has.

use crate::common;

use std::ffi::OsStr;
use std::path::Path;

use common::antnav;

fn lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn batch(out: &Path, extra: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    let mut c = antnav();
    c.args([
        "batch",
        "worlds/u_trap.toml",
        "worlds/clutter.toml",
        "--seeds",
        "1..3",
        "--out",
    ])
    .arg(out)
    .args(extra);
    for k in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
    ] {
        c.env_remove(k);
    }
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

#[test]
fn shard_auto_takes_the_slurm_array_task() {
    let dir = tempfile::tempdir().unwrap();
    let fixed = dir.path().join("fixed.jsonl");
    let auto = dir.path().join("auto.jsonl");
    assert!(batch(&fixed, &["--shard", "2/3"], &[]).status.success());
    let out = batch(
        &auto,
        &["--shard", "auto"],
        &[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("shard 2/3"));
    let key = |v: &serde_json::Value| (v["input"].to_string(), v["seed"].as_u64());
    // Runs finish in parallel, so records come in any order.
    let sorted = |p: &Path| {
        let mut v: Vec<_> = lines(p).iter().map(key).collect();
        v.sort();
        v
    };
    let a = sorted(&fixed);
    let b = sorted(&auto);
    assert_eq!(a, b);
    assert_eq!(a.len(), 2, "6 runs in 3 shards");
    // A Kubernetes Indexed Job: index 0 of 3 is the first shard.
    let k8s = dir.path().join("k8s.jsonl");
    let out = batch(
        &k8s,
        &["--shard", "auto", "--shards", "3"],
        &[("JOB_COMPLETION_INDEX", "1")],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(sorted(&k8s), a);
}

#[test]
fn shard_auto_without_a_scheduler_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = batch(&dir.path().join("r.jsonl"), &["--shard", "auto"], &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no scheduler environment") && err.contains("SLURM_ARRAY_TASK_ID"),
        "{err}"
    );
    let out = batch(
        &dir.path().join("r.jsonl"),
        &["--shard", "auto"],
        &[("JOB_COMPLETION_INDEX", "0")],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--shards N"));
}

#[test]
fn merge_names_the_missing_runs_and_refuses_other_batches() {
    let dir = tempfile::tempdir().unwrap();
    let p1 = dir.path().join("p1.jsonl");
    let p2 = dir.path().join("p2.jsonl");
    assert!(batch(&p1, &["--shard", "1/2"], &[]).status.success());
    // Only one of two parts: three runs are in none.
    let err = common::expect(2, [OsStr::new("merge"), p1.as_os_str()]).stderr;
    assert!(
        err.contains("3 of the batch's 6 runs") && err.contains("seed 2"),
        "{err}"
    );
    let r = common::expect(
        0,
        [
            OsStr::new("merge"),
            OsStr::new("--allow-missing"),
            p1.as_os_str(),
        ],
    );
    assert!(r.stderr.contains("warning"));
    // The other part, of the same batch: they merge.
    assert!(batch(&p2, &["--shard", "2/2"], &[]).status.success());
    common::expect(0, [OsStr::new("merge"), p1.as_os_str(), p2.as_os_str()]);
    // A part of another batch (other settings): refused, naming both files.
    let other = dir.path().join("other.jsonl");
    assert!(
        batch(&other, &["--shard", "2/2", "--jitter", "1.0"], &[])
            .status
            .success()
    );
    let err = common::expect(2, [OsStr::new("merge"), p1.as_os_str(), other.as_os_str()]).stderr;
    assert!(
        err.contains("parts of different batches")
            && err.contains("p1.jsonl")
            && err.contains("other.jsonl"),
        "{err}"
    );
}

/// `antnav ARGS...` with its address space limited to `kb` KiB (`ulimit -v`): a batch whose
/// memory grew with the number of its runs fails under it.
fn bounded(kb: u64, args: &[&OsStr]) -> common::Ran {
    let bin = assert_cmd::cargo::cargo_bin("antnav");
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kb} && exec \"$0\" \"$@\""))
        .arg(&bin)
        .args(args)
        .output()
        .unwrap();
    common::Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Issue #41: 10,000,000 runs (5 swept colony sizes x 2 inputs x a million seeds), a shard
/// of four. Each run is decoded from its index, so the shard runs exactly its own four
/// (runs 2, 2,500,002, 5,000,002 and 7,500,002 of the product: sweeps slowest, then inputs,
/// then seeds), in a bounded address space, and the settings file describes the batch
/// instead of listing its runs (it was 127 MB for 100,000 combinations).
#[test]
fn a_shard_of_ten_million_runs_runs_its_own_and_nothing_else() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("part.jsonl");
    let args: Vec<&OsStr> = [
        "batch",
        "worlds/u_trap.toml",
        "worlds/clutter.toml",
        "--seeds",
        "1..=1000000",
        "--sweep",
        "planner.ants=6,7,8,9,10",
        "--shard",
        "3/2500000",
        "--out",
    ]
    .iter()
    .map(OsStr::new)
    .chain([out.as_os_str()])
    .collect();
    let ran = bounded(400_000, &args);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let mut runs: Vec<(String, u64, u64)> = lines(&out)
        .iter()
        .map(|r| {
            (
                r["input"].as_str().unwrap().to_string(),
                r["seed"].as_u64().unwrap(),
                r["params"]["planner.ants"].as_u64().unwrap(),
            )
        })
        .collect();
    runs.sort();
    let want = |i: &str, s, a| (format!("worlds/{i}.toml"), s, a);
    assert_eq!(
        runs,
        vec![
            want("clutter", 3, 8),
            want("clutter", 500003, 9),
            want("u_trap", 3, 6),
            want("u_trap", 500003, 7),
        ]
    );
    let side = dir.path().join("part.jsonl.settings.json");
    let size = std::fs::metadata(&side).unwrap().len();
    assert!(size < 4096, "{} is {size} bytes", side.display());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
    assert_eq!(s["batch"]["runs"], 10_000_000);
    assert_eq!(
        s["batch"]["seeds"],
        serde_json::json!({"first": 1, "last": 1000000})
    );
    // Resuming finds them done; merging the one part names the runs no part has, found
    // without listing the batch.
    let again = bounded(400_000, &args);
    assert!(
        again.stderr.contains("4 of 4 runs already"),
        "{}",
        again.stderr
    );
    let merge = bounded(400_000, &[OsStr::new("merge"), out.as_os_str()]);
    assert_eq!(merge.code, 2, "{}", merge.stderr);
    assert!(
        merge
            .stderr
            .contains("9999996 of the batch's 10000000 runs")
            && merge
                .stderr
                .contains("worlds/u_trap.toml seed 1 [planner.ants=6]"),
        "{}",
        merge.stderr
    );
}

/// Issue #41: 100,000 sweep combinations x 100 seeds, and `--seeds 10000000`: a shard of
/// one or two runs starts at once, in a bounded address space (they took 2.6 GB and 854 MB,
/// and 100,000 combinations were each parsed before the first run); a product over the
/// limit is refused before anything is made (exit 2), not by the allocator.
#[test]
fn a_shard_of_a_huge_product_costs_only_its_runs() {
    let dir = tempfile::tempdir().unwrap();
    let ten = "1,2,3,4,5,6,7,8,9,10";
    let sweeps = [
        "planner.ants=6,7,8,9,10,11,12,13,14,15".to_string(),
        format!("planner.iterations={ten}"),
        "robot.radius=1.0,1.1,1.2,1.3,1.4,1.5,1.6,1.7,1.8,1.9".to_string(),
        format!("controller.lookahead={ten}"),
        "sim.max_time=51,52,53,54,55,56,57,58,59,60".to_string(),
    ];
    let out = dir.path().join("sweep.jsonl");
    let mut args: Vec<&OsStr> = ["batch", "worlds/u_trap.toml", "--seeds", "100"]
        .iter()
        .map(OsStr::new)
        .collect();
    for s in &sweeps {
        args.extend([OsStr::new("--sweep"), OsStr::new(s)]);
    }
    args.extend([
        OsStr::new("--shard"),
        OsStr::new("1/5000000"),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    let ran = bounded(400_000, &args);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let recs = lines(&out);
    // Runs 0 and 5,000,000: seed 1 of the first combination and of the 50,001st.
    assert_eq!(recs.len(), 2);
    let mut ants: Vec<u64> = recs
        .iter()
        .map(|r| r["params"]["planner.ants"].as_u64().unwrap())
        .collect();
    ants.sort();
    assert_eq!(ants, vec![6, 11]);
    assert!(recs.iter().all(|r| r["seed"] == 1));
    let size = std::fs::metadata(dir.path().join("sweep.jsonl.settings.json"))
        .unwrap()
        .len();
    assert!(size < 8192, "the settings file is {size} bytes");
    // Ten million seeds of one input: a range, not a list.
    let seeds = dir.path().join("seeds.jsonl");
    let ran = bounded(
        400_000,
        &[
            OsStr::new("batch"),
            OsStr::new("worlds/u_trap.toml"),
            OsStr::new("--seeds"),
            OsStr::new("10000000"),
            OsStr::new("--shard"),
            OsStr::new("10000000/10000000"),
            OsStr::new("--out"),
            seeds.as_os_str(),
        ],
    );
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let recs = lines(&seeds);
    assert_eq!(recs.len(), 1);
    assert_eq!(recs[0]["seed"], 10_000_000);
    // 10^5 combinations x 10^7 seeds is over the limit: refused, saying so.
    let mut over: Vec<&OsStr> = args[..2].to_vec();
    over.extend(["--seeds", "10000000"].map(OsStr::new));
    for s in &sweeps {
        over.extend([OsStr::new("--sweep"), OsStr::new(s)]);
    }
    over.extend([OsStr::new("--out"), seeds.as_os_str()]);
    let ran = bounded(400_000, &over);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("more than the limit of 4294967296 runs"),
        "{}",
        ran.stderr
    );
}

/// Issue #41: merge counted records outside the batch its settings describe (a batch of
/// two seeds on a file holding four: merge said four), and a corrupted line in the middle of
/// a part was dropped silently. Now each is named and counted, and the summary says how
/// many were left out and why.
#[test]
fn merge_checks_every_record_against_the_batch() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.jsonl");
    let one = |seeds: &str| {
        let mut c = antnav();
        c.args(["batch", "worlds/u_trap.toml", "--seeds", seeds, "--out"])
            .arg(&p);
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    one("1..4");
    // The same file, now a batch of seeds 1 and 2: its settings say so, and the records of
    // seeds 3 and 4 are still in it.
    one("1..2");
    assert_eq!(lines(&p).len(), 4);
    let merged = dir.path().join("m.jsonl");
    let r = common::expect(
        0,
        [
            OsStr::new("merge"),
            p.as_os_str(),
            OsStr::new("--out"),
            merged.as_os_str(),
        ],
    );
    assert!(
        r.stderr.contains("2 records are of runs outside the batch")
            && r.stderr.contains("worlds/u_trap.toml seed 3 (")
            && r.stderr
                .contains("2 runs from 4 records in 1 files; left out: 2 outside the batch"),
        "{}",
        r.stderr
    );
    assert!(
        r.stdout.contains("| worlds/u_trap.toml | 2 |"),
        "{}",
        r.stdout
    );
    assert_eq!(lines(&merged).len(), 2);
    // A line cut in the middle of the file: a warning with the file and line, counted, and
    // its run is missing (refused without --allow-missing).
    one("1..4");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut rows: Vec<String> = text.lines().map(str::to_string).collect();
    assert_eq!(rows.len(), 4);
    let half = rows[1].len() / 2;
    rows[1].truncate(half);
    std::fs::write(&p, rows.join("\n") + "\n").unwrap();
    let r = common::expect(2, [OsStr::new("merge"), p.as_os_str()]);
    assert!(
        r.stderr.contains("p.jsonl:2:") && r.stderr.contains("not a run record"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("1 of the batch's 4 runs"), "{}", r.stderr);
    let r = common::expect(
        0,
        [
            OsStr::new("merge"),
            OsStr::new("--allow-missing"),
            p.as_os_str(),
        ],
    );
    assert!(
        r.stderr
            .contains("3 runs from 3 records in 1 files; left out: 1 lines that are not records")
            && r.stderr.contains("p.jsonl:2)"),
        "{}",
        r.stderr
    );
    // A last line cut off (a run killed mid-write) is a run not done, with a note.
    let cut = rows[3].len() / 2;
    rows[3].truncate(cut);
    std::fs::write(&p, rows.join("\n")).unwrap();
    let r = common::expect(
        0,
        [
            OsStr::new("merge"),
            OsStr::new("--allow-missing"),
            p.as_os_str(),
        ],
    );
    assert!(
        r.stderr.contains("p.jsonl:4: the last line is cut off")
            && r.stderr.contains("2 of the batch's 4 runs"),
        "{}",
        r.stderr
    );
    // Resuming a batch on a file with a corrupted middle line is refused, naming it:
    // neither dropped nor cut off by rewriting the file.
    let mut c = antnav();
    c.args(["batch", "worlds/u_trap.toml", "--seeds", "1..4", "--out"])
        .arg(&p);
    let o = c.output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("p.jsonl:2:") && err.contains("not a run record"),
        "{err}"
    );
    assert!(std::fs::read_to_string(&p).unwrap().contains(&rows[1]));
}

/// A part whose settings file an antnav before issue #41 wrote (every seed listed, the
/// sweeps as `--sweep` gave them, a settings entry per combination) still merges, with a
/// part of the same batch written now.
#[test]
fn merge_reads_an_older_settings_file() {
    let dir = tempfile::tempdir().unwrap();
    let part = |k: &str| {
        let p = dir.path().join(format!("p{k}.jsonl"));
        let shard = format!("{k}/2");
        let mut c = antnav();
        c.args([
            "batch",
            "worlds/u_trap.toml",
            "--seeds",
            "1..2",
            "--sweep",
            "planner.ants=6,7",
            "--shard",
            &shard,
            "--out",
        ])
        .arg(&p);
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        p
    };
    let p1 = part("1");
    let side = dir.path().join("p1.jsonl.settings.json");
    let mut s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
    s["batch"]["seeds"] = serde_json::json!([1, 2]);
    s["batch"]["sweep"] = serde_json::json!(["planner.ants=6,7"]);
    s["sweep"] = serde_json::json!(["planner.ants=6,7"]);
    s["combinations"] = serde_json::json!([
        {"params": {"planner.ants": 6}},
        {"params": {"planner.ants": 7}},
    ]);
    std::fs::write(&side, s.to_string()).unwrap();
    let err = common::expect(2, [OsStr::new("merge"), p1.as_os_str()]).stderr;
    assert!(
        err.contains("2 of the batch's 4 runs")
            && err.contains("worlds/u_trap.toml seed 2 [planner.ants=6]"),
        "{err}"
    );
    let p2 = part("2");
    let r = common::expect(0, [OsStr::new("merge"), p1.as_os_str(), p2.as_os_str()]);
    assert!(
        r.stderr.contains("4 runs from 4 records in 2 files"),
        "{}",
        r.stderr
    );
}
