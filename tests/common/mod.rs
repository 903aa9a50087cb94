//! One way for the integration tests to run the `antnav` binary and read what it prints
//! (issue #14). Each test crate uses a part of it.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::process::Output;

use serde_json::Value;

/// The binary under test.
pub fn antnav() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("antnav").unwrap()
}

/// Run `antnav ARGS...` to the end: its exit status and what it printed.
pub fn run<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    antnav().args(args).output().unwrap()
}

/// Standard output as one JSON document; a test that expected JSON and got none fails with
/// what the run printed.
pub fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}), exit {:?}:\n{}\nstderr:\n{}",
            out.status.code(),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// Run `antnav SUBCOMMAND ARGS... --json`: the exit code and the document it printed.
pub fn run_json(subcommand: &str, args: &[&str]) -> (i32, Value) {
    let out = run(std::iter::once(subcommand)
        .chain(args.iter().copied())
        .chain(["--json"]));
    let v = json(&out);
    (out.status.code().expect("the binary exited normally"), v)
}

/// Write `text` to `name` in `dir`; the file's path.
pub fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// A scenario on the paper world in which a rock lands on the robot 2 s into its drive
/// (about 20 along its way from (20, 150) towards (77, 189)): a run with a collision.
pub fn rock_on_robot(dir: &tempfile::TempDir) -> String {
    let world = std::fs::canonicalize("worlds/paper.toml").unwrap();
    write(
        dir,
        "drop.toml",
        &format!(
            "world = {world:?}\n[[events]]\nat = 2.0\nadd = {{ shape = \"circle\", center = [30.0, 157.0], radius = 8.0, name = \"rock\" }}\n"
        ),
    )
}
