//! Batches on a scheduler (issue #18): `--shard auto` from a Slurm array's or a Kubernetes
//! Indexed Job's environment, and a merge that refuses parts of different batches and
//! names the runs no part has.

mod common;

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
