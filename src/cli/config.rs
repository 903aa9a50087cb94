//! `--config FILE`: a study in one file (issue #17). The file's settings become the
//! subcommand's flags, but those the command line gives itself: a flag overrides the file.
//!
//! ```toml
//! [planner]        # the plan flags without dashes: ants, random_ants, iterations, algo, ...
//! ants = 20
//! [robot]          # radius, safety, cell
//! radius = 0.3
//! [controller]     # lookahead, cruise_speed, goal_tolerance
//! cruise_speed = 0.5
//! [sim]            # dt, max_time, stop_on_collision, jitter, replan
//! dt = 0.02
//! ```
//!
//! YAML (`.yaml`, `.yml`) takes the same sections and keys. A key a subcommand has no flag
//! for is left out for it (one file serves `plan`, `simulate` and `batch`); a key no section
//! knows is an error that names the file, the line and the key.

use std::ffi::OsString;
use std::path::Path;

use antnav::error::{Error, Location, Result};

/// The keys of each section: the flag is `--` and the key with `-` for `_`.
pub const SECTIONS: &[(&str, &[&str])] = &[
    (
        "planner",
        &[
            "algo",
            "ants",
            "random_ants",
            "iterations",
            "time_limit",
            "patience",
            "refine",
            "corridor_candidate",
            "seed",
            "start",
            "goal",
            "moves",
            "preset",
            "choice",
            "area",
            "opening",
            "rho",
            "tau0",
            "alpha",
            "beta",
            "heuristic",
            "max_steps",
        ],
    ),
    ("robot", &["radius", "safety", "cell"]),
    (
        "controller",
        &["lookahead", "cruise_speed", "goal_tolerance"],
    ),
    (
        "sim",
        &["dt", "max_time", "stop_on_collision", "jitter", "replan"],
    ),
];

/// Whether `section.key` is a key of the config file (and so of `--sweep`).
pub fn known(section: &str, key: &str) -> bool {
    SECTIONS
        .iter()
        .any(|(s, keys)| *s == section && keys.contains(&key))
}

/// The flags `section.key = value` stands for, if the subcommand takes that flag
/// (`has(long)` says whether it does).
pub fn flags_for(
    key: &str,
    value: &serde_json::Value,
    has: &dyn Fn(&str) -> bool,
) -> std::result::Result<Vec<OsString>, String> {
    let long = key.replace('_', "-");
    if !has(&long) {
        return Ok(Vec::new());
    }
    let flag = format!("--{long}");
    Ok(match value {
        serde_json::Value::Bool(true) => vec![flag.into()],
        serde_json::Value::Bool(false) => {
            let no = format!("no-{long}");
            if has(&no) {
                vec![format!("--{no}").into()]
            } else {
                Vec::new()
            }
        }
        serde_json::Value::Number(n) => vec![flag.into(), n.to_string().into()],
        serde_json::Value::String(s) => vec![flag.into(), s.into()],
        serde_json::Value::Array(a) => {
            let parts: Option<Vec<String>> = a
                .iter()
                .map(|x| x.as_f64().map(|v| v.to_string()))
                .collect();
            match parts {
                Some(p) if p.len() == 2 => vec![flag.into(), p.join(",").into()],
                _ => return Err(format!("{key}: expected [x, y], got {value}")),
            }
        }
        other => {
            return Err(format!(
                "{key}: expected a number, a string or true/false, got {other}"
            ));
        }
    })
}

/// The 1-based line of `key = ...` (TOML) or `key:` (YAML) in section `section` of `src`.
fn line_of(src: &str, section: &str, key: &str) -> Option<Location> {
    let mut in_section = false;
    for (n, line) in src.lines().enumerate() {
        let t = line.trim();
        if t.starts_with('[') {
            in_section = t.trim_matches(|c| c == '[' || c == ']').trim() == section;
            continue;
        }
        if !line.starts_with(' ') && !line.starts_with('\t') && t.ends_with(':') {
            in_section = t.trim_end_matches(':') == section;
            continue;
        }
        let name = t.split(['=', ':']).next().unwrap_or("").trim();
        if name == key && (in_section || section.is_empty()) {
            let col = line.find(key).unwrap_or(0) + 1;
            return Some(Location {
                line: n + 1,
                column: col,
            });
        }
    }
    None
}

/// A config file's setting: section, key, value, and where the key is in the file.
pub type Setting = (String, String, serde_json::Value, Option<Location>);

/// The settings of a config file, checked against [`SECTIONS`].
pub fn read(path: &Path) -> Result<Vec<Setting>> {
    let src = antnav::input::read_text(path)?;
    let bad = |loc: Option<Location>, what: String| Error::Input {
        file: Some(path.to_path_buf()),
        location: loc,
        what,
    };
    let yaml = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"));
    let doc: serde_json::Value = if yaml {
        serde_yaml_ng::from_str(&src).map_err(|e| {
            let loc = e.location().map(|l| Location {
                line: l.line(),
                column: l.column(),
            });
            bad(loc, e.to_string())
        })?
    } else {
        let t: toml::Table = toml::from_str(&src).map_err(|e| {
            let loc = e.span().map(|s| antnav::error::location_of(&src, s.start));
            bad(loc, e.message().to_string())
        })?;
        serde_json::to_value(t).map_err(|e| bad(None, e.to_string()))?
    };
    let Some(top) = doc.as_object() else {
        return Err(bad(
            None,
            "expected sections [planner], [robot], [controller], [sim]".into(),
        ));
    };
    let mut out = Vec::new();
    for (section, body) in top {
        if !SECTIONS.iter().any(|(s, _)| s == section) {
            return Err(bad(
                line_of(&src, "", section).or_else(|| line_of_header(&src, section)),
                format!(
                    "{section}: unknown section, expected one of planner, robot, controller, sim"
                ),
            ));
        }
        let Some(table) = body.as_object() else {
            return Err(bad(
                line_of_header(&src, section),
                format!("{section}: expected a table of settings"),
            ));
        };
        for (key, value) in table {
            if !known(section, key) {
                let keys = SECTIONS
                    .iter()
                    .find(|(s, _)| s == section)
                    .map(|(_, k)| k.join(", "))
                    .unwrap_or_default();
                return Err(bad(
                    line_of(&src, section, key),
                    format!("{section}.{key}: unknown key; [{section}] takes {keys}"),
                ));
            }
            out.push((
                section.clone(),
                key.clone(),
                value.clone(),
                line_of(&src, section, key),
            ));
        }
    }
    Ok(out)
}

fn line_of_header(src: &str, section: &str) -> Option<Location> {
    src.lines().enumerate().find_map(|(n, l)| {
        let t = l.trim();
        (t == format!("[{section}]") || t == format!("{section}:")).then_some(Location {
            line: n + 1,
            column: 1,
        })
    })
}

/// The process arguments with `--config FILE` replaced by the flags it stands for, put
/// right after the subcommand; `has(subcommand, long)` says which flags a subcommand takes.
pub fn expand(args: Vec<OsString>, has: &dyn Fn(&str, &str) -> bool) -> Result<Vec<OsString>> {
    let Some(pos) = args
        .iter()
        .position(|a| a == "--config" || a.to_string_lossy().starts_with("--config="))
    else {
        return Ok(args);
    };
    let mut args = args;
    let arg = args.remove(pos).to_string_lossy().into_owned();
    let file = match arg.strip_prefix("--config=") {
        Some(f) => f.to_string(),
        None => {
            if pos >= args.len() {
                return Err(Error::input("--config: missing FILE"));
            }
            args.remove(pos).to_string_lossy().into_owned()
        }
    };
    let Some(sub) = args.get(1).map(|s| s.to_string_lossy().into_owned()) else {
        return Err(Error::input(
            "--config: give it after a subcommand (antnav plan --config FILE)",
        ));
    };
    let path = Path::new(&file);
    // A flag the command line gives itself wins over the file's.
    let given: std::collections::HashSet<String> = args[2..]
        .iter()
        .filter_map(|a| a.to_str())
        .filter(|a| a.starts_with("--"))
        .map(|a| {
            let name = a.trim_start_matches("--");
            let name = name.split('=').next().unwrap_or(name);
            name.strip_prefix("no-").unwrap_or(name).to_string()
        })
        .collect();
    let mut flags = Vec::new();
    for (section, key, value, location) in read(path)? {
        if given.contains(&key.replace('_', "-")) {
            continue;
        }
        let f = flags_for(&key, &value, &|long| has(&sub, long)).map_err(|what| Error::Input {
            file: Some(path.to_path_buf()),
            location,
            what: format!("{section}.{what}"),
        })?;
        flags.extend(f);
    }
    let mut out = args[..2].to_vec();
    out.extend(flags);
    out.extend(args[2..].iter().cloned());
    Ok(out)
}
