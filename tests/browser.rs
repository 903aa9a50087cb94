//! The HTML replays opened in a real browser (issue #15): headless Chromium loads each page
//! from `file://`, the page's test hook (`#test=1`) writes what it shows into
//! `<pre id="test-state">`, and `--dump-dom` hands that back.
//!
//! Chromium is found as `$ANTNAV_CHROMIUM`, else `chromium`, `chromium-browser` or
//! `google-chrome` on the PATH. Without one these tests say so and pass, unless
//! `ANTNAV_REQUIRE_BROWSER=1` (set by `.ci/run`, which installs Debian's `chromium`).

use crate::common;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use serde_json::Value;

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("ANTNAV_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// The browser, or `None` (and a message) where the tests may be skipped.
fn browser() -> Option<PathBuf> {
    match chromium() {
        Some(p) => Some(p),
        None if std::env::var("ANTNAV_REQUIRE_BROWSER").as_deref() == Ok("1") => {
            panic!("ANTNAV_REQUIRE_BROWSER=1 but no chromium found (set ANTNAV_CHROMIUM)")
        }
        None => {
            eprintln!("browser tests skipped: no chromium on the PATH (set ANTNAV_CHROMIUM)");
            None
        }
    }
}

/// Chromium with the flags a sandboxed, offline machine needs, and a profile of its own.
fn chrome(bin: &Path, profile: &Path) -> Command {
    let mut c = Command::new(bin);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        "--disable-dev-shm-usage",
        "--window-size=1400,1300",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

fn url(file: &Path, hash: &str) -> String {
    let abs = std::fs::canonicalize(file).unwrap();
    format!("file://{}#{hash}", abs.display())
}

/// Open `file` at `#hash&test=1` and read the state the page reports, checking that it
/// loaded without a JavaScript error.
fn page_state(bin: &Path, dir: &Path, file: &Path, hash: &str) -> Value {
    let v = raw_state(bin, dir, file, hash);
    assert_eq!(v["errors"], serde_json::json!([]), "JavaScript errors: {v}");
    assert_eq!(v["ready"], true, "{v}");
    v
}

/// The state the page reports, errors and all.
fn raw_state(bin: &Path, dir: &Path, file: &Path, hash: &str) -> Value {
    let t = Instant::now();
    let out = chrome(bin, &dir.join("profile"))
        .args(["--virtual-time-budget=5000", "--dump-dom"])
        .arg(url(file, &format!("{hash}&test=1")))
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&out.stdout);
    eprintln!(
        "opened {} #{hash} in {:.0} ms",
        file.display(),
        t.elapsed().as_secs_f64() * 1e3
    );
    let start = dom.find("<pre id=\"test-state\">").unwrap_or_else(|| {
        panic!(
            "no test state in the page; stderr:\n{}",
            String::from_utf8_lossy(&out.stderr)
        )
    }) + "<pre id=\"test-state\">".len();
    let end = start + dom[start..].find("</pre>").unwrap();
    let text = dom[start..end]
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

fn antnav_ok(args: &[&OsStr]) -> std::process::Output {
    let out = common::run(args);
    assert!(
        out.status.code().is_some_and(|c| c == 0 || c == 4),
        "{:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A `--trajectory` CSV's rows (t, x, y, heading, ...), the header skipped.
fn trajectory_rows(csv: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// The row recorded nearest time `t`.
fn row_at(rows: &[Vec<f64>], t: f64) -> &[f64] {
    rows.iter()
        .min_by(|a, b| (a[0] - t).abs().total_cmp(&(b[0] - t).abs()))
        .unwrap()
}

#[test]
fn a_run_replay_shows_the_robot_where_the_trajectory_has_it() {
    let Some(bin) = browser() else { return };
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("run.html");
    let csv = dir.path().join("run.csv");
    let out = antnav_ok(&[
        OsStr::new("simulate"),
        OsStr::new("worlds/scenarios/paper_blocked.toml"),
        OsStr::new("--html"),
        html.as_os_str(),
        OsStr::new("--trajectory"),
        csv.as_os_str(),
        OsStr::new("--json"),
    ]);
    let run = common::json(&out);
    let size = std::fs::metadata(&html).unwrap().len();
    assert!(
        size < 2_000_000,
        "the paper world's run page is {size} bytes"
    );
    // The recorded position at t = 30 s.
    let rows = trajectory_rows(&csv);
    let at = row_at(&rows, 30.0);
    let v = page_state(&bin, dir.path(), &html, "t=30");
    assert_eq!(v["kind"], "run");
    let (x, y) = (
        v["robot"]["x"].as_f64().unwrap(),
        v["robot"]["y"].as_f64().unwrap(),
    );
    // Sample times are rounded to 1e-4 s in the page; the robot moves < 10 units/s.
    assert!(
        (x - at[1]).abs() < 0.01 && (y - at[2]).abs() < 0.01,
        "page ({x}, {y}), trajectory ({}, {}) at t = {}",
        at[1],
        at[2],
        at[0]
    );
    // The paper world's 9 obstacles, and box-1 between its events at 8 s and 40 s.
    let world = antnav::World::from_file(Path::new("worlds/paper.toml")).unwrap();
    let n = world.spec.obstacles.len() as u64;
    assert_eq!(v["obstacles_drawn"], n + 1, "{v}");
    assert_eq!(v["paths_drawn"], 2, "the plan and the replan at 8 s: {v}");
    let early = page_state(&bin, dir.path(), &html, "t=5");
    assert_eq!(early["obstacles_drawn"], n, "{early}");
    assert_eq!(early["paths_drawn"], 1, "{early}");
    let late = page_state(&bin, dir.path(), &html, "t=50");
    assert_eq!(late["obstacles_drawn"], n, "box-1 removed at 40 s: {late}");
    let t_end = run["time_s"].as_f64().unwrap();
    assert!(
        (late["t_end"].as_f64().unwrap() - t_end).abs() < 1e-3,
        "{late}"
    );
    // Every event, the plan, the replan and the end are on the timeline.
    let events = run["events"].as_array().unwrap().len() as u64;
    let replans = run["replans"].as_array().unwrap().len() as u64;
    assert_eq!(late["timeline_items"], events + replans + 2, "{late}");
}

#[test]
fn a_collision_is_marked_from_its_time_on() {
    let Some(bin) = browser() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scenario = std::path::PathBuf::from(common::rock_on_robot(&dir));
    let html = dir.path().join("drop.html");
    let out = antnav_ok(&[
        OsStr::new("simulate"),
        scenario.as_os_str(),
        OsStr::new("--html"),
        html.as_os_str(),
        OsStr::new("--json"),
    ]);
    let run = common::json(&out);
    let hits = run["collisions"].as_array().unwrap();
    assert!(!hits.is_empty(), "the scenario must collide: {run}");
    let first = hits[0]["t"].as_f64().unwrap();
    let before = page_state(&bin, dir.path(), &html, &format!("t={}", first - 0.5));
    assert_eq!(before["collisions_drawn"], 0, "{before}");
    let end = run["time_s"].as_f64().unwrap();
    let after = page_state(&bin, dir.path(), &html, &format!("t={end}"));
    assert_eq!(after["collisions_drawn"], hits.len() as u64, "{after}");
}

#[test]
fn a_plan_replay_shows_each_iterations_ants() {
    let Some(bin) = browser() else { return };
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("plan.html");
    let out = antnav_ok(&[
        OsStr::new("plan"),
        OsStr::new("worlds/paper.toml"),
        OsStr::new("--patience"),
        OsStr::new("0"),
        OsStr::new("--iterations"),
        OsStr::new("8"),
        OsStr::new("--html"),
        html.as_os_str(),
        OsStr::new("--json"),
    ]);
    let plan = common::json(&out);
    let its = plan["iterations"].as_array().unwrap();
    assert_eq!(its.len(), 8);
    let ants = plan["ants"].as_u64().unwrap();
    for k in [1usize, 4, 8] {
        let v = page_state(&bin, dir.path(), &html, &format!("iter={k}"));
        assert_eq!(v["kind"], "plan");
        assert_eq!(v["iteration"], k as u64, "{v}");
        assert_eq!(v["iterations"], 8, "{v}");
        // Every ant of the iteration is drawn, and as many valid ones as the plan counted.
        assert_eq!(v["walks_drawn"], ants, "{v}");
        assert_eq!(v["valid_walks_drawn"], its[k - 1]["valid_ants"], "{v}");
        assert_eq!(v["paths_drawn"], 1, "{v}");
        assert!(v["robot"].is_null(), "{v}");
    }
}

#[test]
fn a_batch_report_lists_every_run_the_worst_first() {
    let Some(bin) = browser() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scenario = std::path::PathBuf::from(common::rock_on_robot(&dir));
    let results = dir.path().join("results.jsonl");
    let html = dir.path().join("batch.html");
    common::batch(
        [
            OsStr::new("worlds/u_trap.toml"),
            scenario.as_os_str(),
            OsStr::new("--seeds"),
            OsStr::new("1..3"),
            OsStr::new("--html"),
            html.as_os_str(),
        ],
        &results,
    );
    let v = page_state(&bin, dir.path(), &html, "");
    assert_eq!(v["kind"], "batch");
    assert_eq!(v["rows"], 6, "{v}");
    assert_eq!(v["inputs"], 2, "{v}");
    assert!(v["first_row"]["collisions"].as_u64().unwrap() > 0, "{v}");
}

#[test]
fn a_screenshot_of_a_replay_is_not_blank() {
    let Some(bin) = browser() else { return };
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("run.html");
    antnav_ok(&[
        OsStr::new("simulate"),
        OsStr::new("worlds/scenarios/paper_blocked.toml"),
        OsStr::new("--html"),
        html.as_os_str(),
    ]);
    let shot = dir.path().join("shot.png");
    let t = Instant::now();
    let out = chrome(&bin, &dir.path().join("profile"))
        .args(["--virtual-time-budget=5000"])
        .arg(format!("--screenshot={}", shot.display()))
        .arg(url(&html, "t=30"))
        .output()
        .unwrap();
    eprintln!("screenshot in {:.0} ms", t.elapsed().as_secs_f64() * 1e3);
    assert!(shot.is_file(), "{}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(&shot).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (1400, 1300));
    // The map's dark obstacles, the path's blue and the track's green are all there.
    let count = |f: &dyn Fn(&image::Rgb<u8>) -> bool| img.pixels().filter(|p| f(p)).count();
    let dark = count(&|p| p[0] < 90 && p[1] < 90 && p[2] < 90);
    let blue = count(&|p| p[2] > 150 && p[0] < 60 && p[1] < 110);
    let green = count(&|p| p[1] > 90 && p[0] < 40 && p[2] < 90);
    assert!(
        dark > 20_000 && blue > 300 && green > 100,
        "dark {dark}, blue {blue}, green {green}"
    );
    if let Ok(keep) = std::env::var("ANTNAV_KEEP_SCREENSHOT") {
        std::fs::copy(&shot, keep).unwrap();
    }
}

#[test]
fn the_error_hook_catches_a_script_error() {
    let Some(bin) = browser() else { return };
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("plan.html");
    antnav_ok(&[
        OsStr::new("plan"),
        OsStr::new("worlds/u_trap.toml"),
        OsStr::new("--html"),
        html.as_os_str(),
    ]);
    // A page whose later script fails: the hook must report it, not hide it.
    let page = std::fs::read_to_string(&html).unwrap();
    let broken = dir.path().join("broken.html");
    std::fs::write(
        &broken,
        page.replace("</body>", "<script>null.boom;</script></body>"),
    )
    .unwrap();
    let v = raw_state(&bin, dir.path(), &broken, "");
    let errors = v["errors"].as_array().unwrap();
    assert!(
        errors.iter().any(|e| e.as_str().unwrap().contains("boom")),
        "{v}"
    );
}

#[test]
fn a_mover_is_replayed_where_it_was() {
    let Some(bin) = browser() else { return };
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("forklift.html");
    let out = antnav_ok(&[
        OsStr::new("simulate"),
        OsStr::new("worlds/scenarios/warehouse_forklift.toml"),
        OsStr::new("--html"),
        html.as_os_str(),
        OsStr::new("--json"),
    ]);
    let run = common::json(&out);
    // The forklift leaves (50, 58) at 10 s and is at (50, -10) at 18.5 s: 8 units/s down.
    for (t, y) in [(5.0, 58.0), (14.0, 58.0 - 8.0 * 4.0), (20.0, -10.0)] {
        let v = page_state(&bin, dir.path(), &html, &format!("t={t}"));
        assert_eq!(v["movers_drawn"], 1, "{v}");
        let p = &v["mover_positions"][0];
        let (x, yy) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        assert!(
            (x - 50.0).abs() < 0.05 && (yy - y).abs() < 0.2,
            "t = {t}: ({x}, {yy})"
        );
    }
    // Its collision and the monitor's stop are on the timeline.
    let v = page_state(&bin, dir.path(), &html, "t=30");
    let stops = run["stops"].as_array().unwrap().len() as u64;
    let hits = run["collisions"].as_array().unwrap().len() as u64;
    assert_eq!(v["collisions_drawn"], hits);
    assert_eq!(v["timeline_items"], 2 + stops + hits, "{v}");
}

/// A footprint robot is replayed as its polygon, turned to the heading the trajectory has
/// (issue #35): at a time on the first leg and one after the turn at the corner, the page's
/// corners are the footprint placed at the recorded pose.
#[test]
fn a_footprint_robot_is_replayed_as_its_polygon_at_its_heading() {
    let Some(bin) = browser() else { return };
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("door.html");
    let csv = dir.path().join("door.csv");
    antnav_ok(&[
        OsStr::new("simulate"),
        OsStr::new("worlds/footprint_door.toml"),
        OsStr::new("--html"),
        html.as_os_str(),
        OsStr::new("--trajectory"),
        csv.as_os_str(),
    ]);
    let world = antnav::World::from_file(Path::new("worlds/footprint_door.toml")).unwrap();
    let outline = world
        .spec
        .robot
        .footprint
        .clone()
        .unwrap()
        .outline()
        .to_vec();
    let rows = trajectory_rows(&csv);
    let mut headings = Vec::new();
    for t in [3.0, 20.0] {
        let at = row_at(&rows, t);
        let v = page_state(&bin, dir.path(), &html, &format!("t={t}"));
        let corners = v["robot"]["corners"]
            .as_array()
            .expect("the polygon's corners");
        assert_eq!(corners.len(), outline.len(), "{v}");
        let (x, y, h) = (at[1], at[2], at[3]);
        for (c, p) in corners.iter().zip(&outline) {
            let (cx, cy) = (c[0].as_f64().unwrap(), c[1].as_f64().unwrap());
            let (wx, wy) = (
                x + h.cos() * p.x - h.sin() * p.y,
                y + h.sin() * p.x + h.cos() * p.y,
            );
            // Sample times are rounded to 1e-4 s in the page; the robot is slow.
            assert!(
                (cx - wx).abs() < 0.01 && (cy - wy).abs() < 0.01,
                "t = {t}: page corner ({cx}, {cy}), footprint at the recorded pose ({wx}, {wy})"
            );
        }
        headings.push(v["robot"]["heading"].as_f64().unwrap());
    }
    // The robot turned at the corner between the two times: the polygon turned with it.
    assert!(
        (headings[0] - headings[1]).abs() > 0.5,
        "headings {headings:?}"
    );
}
