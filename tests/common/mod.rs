//! One way for the integration tests to run the `antnav` binary and read what it prints
//! (issue #14). Each test crate uses a part of it.
#![allow(dead_code)]

use std::ffi::{OsStr, OsString};
use std::path::Path;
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

/// The text of a finished run: its exit code (-1 if a signal ended it), stdout and stderr.
pub struct Ran {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Run `antnav ARGS...`, failing (with args, stdout, stderr) unless it exits `code`: its text.
pub fn expect<I, S>(code: i32, args: I) -> Ran
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let args: Vec<OsString> = args.into_iter().map(|a| a.as_ref().to_owned()).collect();
    let out = run(&args);
    let ran = Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert_eq!(
        ran.code, code,
        "antnav {args:?}: exit {} ({}), expected {code}\nstdout:\n{}\nstderr:\n{}",
        ran.code, out.status, ran.stdout, ran.stderr
    );
    ran
}

/// Run `antnav batch ARGS... --out OUT` to success; OUT's records, one JSON value a line.
pub fn batch<I, S>(args: I, out: &Path) -> Vec<Value>
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut all: Vec<OsString> = vec!["batch".into()];
    all.extend(args.into_iter().map(|a| a.as_ref().to_owned()));
    all.extend(["--out".into(), out.as_os_str().to_owned()]);
    expect(0, &all);
    std::fs::read_to_string(out)
        .unwrap_or_else(|e| panic!("{}: {e}", out.display()))
        .lines()
        .map(|l| {
            serde_json::from_str(l)
                .unwrap_or_else(|e| panic!("{}: not a JSON record ({e}): {l}", out.display()))
        })
        .collect()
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

/// A 20 x 12 world with a thin wall across the middle (x 9.95..10.05, y up to 9), open at
/// the top.
pub const WALL: &str = "name = 'wall'\nwidth = 20\nheight = 12\ncell = 0.25\n\
start = [2, 4]\ngoal = [18, 4]\n[robot]\nradius = 0.3\nsafety = 0.1\n\
[[obstacles]]\nname = 'wall'\nshape = 'rectangle'\ncenter = [10, 4.5]\nsize = [0.1, 9]\n";

/// Run validate with `args`; the exit code and the JSON document.
/// (Null where bad input printed no document.)
pub fn validate_json(args: &[&str]) -> (i32, Value) {
    let out = run(["validate"].iter().chain(args).chain(&["--json"]));
    let code = out.status.code().unwrap();
    (
        code,
        serde_json::from_slice(&out.stdout).unwrap_or(Value::Null),
    )
}
