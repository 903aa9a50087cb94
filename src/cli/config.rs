//! `--config FILE`: a study in one file (issue #17). The file's settings are the layer of
//! the settings tree ([`antnav::settings::Settings`]) under the command line's flags: a
//! flag overrides the file.
//!
//! ```toml
//! [planner]        # the plan flags without dashes: ants, random_ants, iterations, algo, ...
//! ants = 20
//! [robot]          # radius, safety, cell, footprint, footprint_padding
//! radius = 0.3     # or footprint = [[0.6, 0.3], [0.6, -0.3], [-0.6, -0.3], [-0.6, 0.3]]
//! [controller]     # lookahead, cruise_speed, goal_tolerance
//! cruise_speed = 0.5
//! [sim]            # dt, max_time, stop_on_collision, stall_time, jitter, replan
//! dt = 0.02
//! ```
//!
//! YAML (`.yaml`, `.yml`) takes the same sections and keys. A key a subcommand does not use
//! is left out for it (one file serves `plan`, `simulate` and `batch`); a key no section
//! knows is an error that names the file, the line and the key. Every value is checked
//! against its key's [`Kind`] (a string where a boolean or a number belongs, a NaN, a name
//! the setting does not take: an error with the file, the value's line and column, the key,
//! what was expected and what was got). `[robot]` gives a radius or a footprint (a list of
//! `[x, y]` or Nav2's string form), not both.
//!
//! A Nav2 params file (YAML with `global_costmap:` or `local_costmap:`, or a node's
//! `ros__parameters:`, and none of antnav's sections) gives the robot: from
//! `global_costmap: global_costmap: ros__parameters:` (preferred, the planner's costmap), or
//! else `local_costmap: local_costmap: ros__parameters:`, `footprint` (Nav2's string;
//! `"[]"` is none) is `robot.footprint` and `footprint_padding` (Nav2's default 0.01 where not
//! given) is `robot.footprint_padding`; without a footprint, `robot_radius` is
//! `robot.radius`. Every other key is ignored; a note on stderr says what was read.

use std::ffi::OsString;
use std::path::Path;

use antnav::error::{Error, Location, Result};

use Kind::{Bool, Count, Name, Number, Point};
pub use antnav::settings::{KEYS as SECTIONS, Kind};
use antnav::settings::{Outline, Settings};

/// Whether `section.key` is a key of the config file (and so of `--sweep`).
pub fn known(section: &str, key: &str) -> bool {
    SECTIONS
        .iter()
        .any(|(s, keys)| *s == section && keys.iter().any(|(k, _)| *k == key))
}

/// The kind of `key` (the keys are unique over the sections).
fn kind_of(key: &str) -> Option<Kind> {
    SECTIONS
        .iter()
        .flat_map(|(_, keys)| keys.iter())
        .find(|(k, _)| *k == key)
        .map(|&(_, kind)| kind)
}

/// The names a [`Kind::Name`] key takes, each shown in messages.
fn names_of(key: &str) -> Vec<(String, bool)> {
    antnav::settings::names_of(key)
        .into_iter()
        .map(|n| (n.to_string(), true))
        .collect()
}

/// A config value as the file gave it, before any check: TOML, YAML and a sweep's JSON
/// values alike (a NaN stays a NaN here, where JSON would make it null).
#[derive(Debug, Clone)]
pub enum Raw {
    /// `~` or nothing (YAML), JSON's null.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// A whole number.
    Int(i128),
    /// A floating-point number, NaN and infinities included.
    Float(f64),
    /// A string.
    Str(String),
    /// A list.
    List(Vec<Raw>),
    /// A table (mapping), its keys as strings.
    Table(Vec<(String, Raw)>),
    /// Anything else: a TOML date, a YAML tagged value.
    Other(&'static str),
}

impl Raw {
    fn from_toml(v: &toml::Value) -> Raw {
        match v {
            toml::Value::String(s) => Raw::Str(s.clone()),
            toml::Value::Integer(i) => Raw::Int(i128::from(*i)),
            toml::Value::Float(f) => Raw::Float(*f),
            toml::Value::Boolean(b) => Raw::Bool(*b),
            toml::Value::Datetime(_) => Raw::Other("a date"),
            toml::Value::Array(a) => Raw::List(a.iter().map(Raw::from_toml).collect()),
            toml::Value::Table(t) => Raw::Table(
                t.iter()
                    .map(|(k, v)| (k.clone(), Raw::from_toml(v)))
                    .collect(),
            ),
        }
    }

    /// A YAML or JSON number, as a whole number where it is one.
    fn number(i: Option<i64>, u: Option<u64>, f: Option<f64>) -> Raw {
        match (i, u, f) {
            (Some(i), _, _) => Raw::Int(i128::from(i)),
            (_, Some(u), _) => Raw::Int(i128::from(u)),
            (_, _, Some(f)) => Raw::Float(f),
            _ => Raw::Other("a number"),
        }
    }

    fn from_yaml(v: &serde_yaml_ng::Value) -> Raw {
        use serde_yaml_ng::Value as Y;
        match v {
            Y::Null => Raw::Null,
            Y::Bool(b) => Raw::Bool(*b),
            Y::Number(n) => Raw::number(n.as_i64(), n.as_u64(), n.as_f64()),
            Y::String(s) => Raw::Str(s.clone()),
            Y::Sequence(a) => Raw::List(a.iter().map(Raw::from_yaml).collect()),
            Y::Mapping(m) => Raw::Table(
                m.iter()
                    .map(|(k, v)| {
                        let key = match k {
                            Y::String(s) => s.clone(),
                            other => serde_yaml_ng::to_string(other)
                                .unwrap_or_default()
                                .trim_end()
                                .to_string(),
                        };
                        (key, Raw::from_yaml(v))
                    })
                    .collect(),
            ),
            Y::Tagged(_) => Raw::Other("a tagged value"),
        }
    }

    /// A JSON value (a `--sweep` value, a batch record's params).
    pub fn from_json(v: &serde_json::Value) -> Raw {
        use serde_json::Value as J;
        match v {
            J::Null => Raw::Null,
            J::Bool(b) => Raw::Bool(*b),
            J::Number(n) => Raw::number(n.as_i64(), n.as_u64(), n.as_f64()),
            J::String(s) => Raw::Str(s.clone()),
            J::Array(a) => Raw::List(a.iter().map(Raw::from_json).collect()),
            J::Object(o) => Raw::Table(
                o.iter()
                    .map(|(k, v)| (k.clone(), Raw::from_json(v)))
                    .collect(),
            ),
        }
    }

    /// A finite number, whole or not.
    fn finite(&self) -> Option<f64> {
        match *self {
            Raw::Int(i) => Some(i as f64),
            Raw::Float(f) if f.is_finite() => Some(f),
            _ => None,
        }
    }

    fn show(&self, top: bool) -> String {
        match self {
            Raw::Null => "nothing (null)".into(),
            Raw::Bool(b) => b.to_string(),
            Raw::Int(i) => i.to_string(),
            Raw::Float(f) => format!("{f:?}"),
            Raw::Str(s) if top => format!("the string {s:?}"),
            Raw::Str(s) => format!("{s:?}"),
            Raw::List(a) => format!(
                "[{}]",
                a.iter()
                    .map(|v| v.show(false))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Raw::Table(_) => "a table".into(),
            Raw::Other(what) => (*what).into(),
        }
    }
}

impl std::fmt::Display for Raw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.show(true))
    }
}

/// `value` checked against `key`'s kind, as the JSON value a setting is kept as; the error
/// says what was expected and what was got (without the key).
pub fn check(key: &str, value: &Raw) -> std::result::Result<serde_json::Value, String> {
    let Some(kind) = kind_of(key) else {
        return Err("not a config key".into());
    };
    let got = || format!("got {value}");
    match kind {
        Bool => match value {
            Raw::Bool(b) => Ok(serde_json::json!(b)),
            _ => Err(format!("expected true or false, {}", got())),
        },
        Count => match value {
            Raw::Int(i) if (0..=i128::from(u64::MAX)).contains(i) => {
                Ok(serde_json::json!(*i as u64))
            }
            _ => Err(format!("expected a whole number >= 0, {}", got())),
        },
        Number => match (value, value.finite()) {
            (Raw::Int(i), _) if i64::try_from(*i).is_ok() => Ok(serde_json::json!(*i as i64)),
            (_, Some(f)) => Ok(serde_json::json!(f)),
            _ => Err(format!("expected a finite number, {}", got())),
        },
        Name => {
            let names = names_of(key);
            match value {
                Raw::Str(s) if names.iter().any(|(n, _)| n == s) => Ok(serde_json::json!(s)),
                _ => {
                    let shown: Vec<&str> = names
                        .iter()
                        .filter(|(_, shown)| *shown)
                        .map(|(n, _)| n.as_str())
                        .collect();
                    Err(format!("expected one of {}, {}", shown.join(", "), got()))
                }
            }
        }
        Kind::Outline => {
            let expected = || {
                format!(
                    "expected a footprint, a list of [x, y] points or Nav2's string \
                     \"[[x, y], ...]\", {}",
                    got()
                )
            };
            let outline = match value {
                Raw::Str(s) => Outline::parse(s)?,
                Raw::List(a) => Outline(
                    a.iter()
                        .map(|p| match p {
                            Raw::List(xy) if xy.len() == 2 => {
                                Some([xy[0].finite()?, xy[1].finite()?])
                            }
                            _ => None,
                        })
                        .collect::<Option<Vec<_>>>()
                        .ok_or_else(expected)?,
                ),
                _ => return Err(expected()),
            };
            outline.footprint(0.0)?;
            Ok(serde_json::json!(outline.0))
        }
        Point => match value {
            Raw::List(a) if a.len() == 2 => match (a[0].finite(), a[1].finite()) {
                // The bound `--start X,Y` has: a point beyond it is no place in a world.
                (Some(x), Some(y))
                    if x.abs() > antnav::world::file::MAX_LENGTH
                        || y.abs() > antnav::world::file::MAX_LENGTH =>
                {
                    Err(format!(
                        "expected coordinates within +-{:e}, {}",
                        antnav::world::file::MAX_LENGTH,
                        got()
                    ))
                }
                (Some(x), Some(y)) => Ok(serde_json::json!([x, y])),
                _ => Err(format!("expected [x, y] with finite x and y, {}", got())),
            },
            _ => Err(format!("expected [x, y] with finite x and y, {}", got())),
        },
    }
}

/// The flags `key = value` stands for, if the subcommand takes that flag (`has(long)` says
/// whether it does), for a command line shown to a person (a batch record's `replay`): the
/// value is checked against the key's kind first (the error, without the key, says what
/// was expected and got), and goes on as one argument, `--key=value`, so that nothing in it
/// can be read as a flag of its own. No setting is read back through it.
pub fn flags_for(
    key: &str,
    value: &serde_json::Value,
    has: &dyn Fn(&str) -> bool,
) -> std::result::Result<Vec<OsString>, String> {
    let value = check(key, &Raw::from_json(value))?;
    let long = key.replace('_', "-");
    if !has(&long) {
        return Ok(Vec::new());
    }
    Ok(match value {
        serde_json::Value::Bool(true) => vec![format!("--{long}").into()],
        serde_json::Value::Bool(false) => {
            let no = format!("no-{long}");
            if has(&no) {
                vec![format!("--{no}").into()]
            } else {
                Vec::new()
            }
        }
        serde_json::Value::Number(n) => vec![format!("--{long}={n}").into()],
        serde_json::Value::String(s) => vec![format!("--{long}={s}").into()],
        // A footprint, in Nav2's form.
        serde_json::Value::Array(a) if a.iter().all(|p| p.is_array()) => {
            let outline: Outline = serde_json::from_value(serde_json::Value::Array(a))
                .map_err(|e| format!("{long}: {e}"))?;
            vec![format!("--{long}={outline}").into()]
        }
        serde_json::Value::Array(a) => {
            let xy: Vec<String> = a
                .iter()
                .map(|v| v.as_f64().unwrap_or(f64::NAN).to_string())
                .collect();
            vec![format!("--{long}={}", xy.join(",")).into()]
        }
        other => unreachable!("check gives a bool, a number, a string or a point, not {other}"),
    })
}

/// Where the value of `section.key` starts in a TOML document (its span).
fn toml_value_at(src: &str, section: &str, key: &str) -> Option<Location> {
    let doc = toml::de::DeTable::parse(src).ok()?;
    let value = doc.get_ref().get(section)?.get_ref().as_table()?.get(key)?;
    Some(antnav::error::location_of(src, value.span().start))
}

/// Where the value of `section.key` starts in a YAML document: serde_yaml_ng gives no
/// positions but with its errors, so the value is visited with a visitor that refuses it.
fn yaml_value_at(src: &str, section: &str, key: &str) -> Option<Location> {
    yaml_at(src, &[section, key])
}

/// Where the value at `path` (mapping keys from the top) starts in a YAML document.
fn yaml_at(src: &str, path: &[&str]) -> Option<Location> {
    use serde::de::{DeserializeSeed, Deserializer, IgnoredAny, MapAccess, Visitor};
    struct Find<'a> {
        path: &'a [&'a str],
        depth: usize,
    }
    struct Refuse;
    impl<'de> Visitor<'de> for Refuse {
        type Value = ();
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("nothing (a position is sought)")
        }
    }
    impl<'de> DeserializeSeed<'de> for Find<'_> {
        type Value = ();
        fn deserialize<D: Deserializer<'de>>(self, d: D) -> std::result::Result<(), D::Error> {
            if self.depth == self.path.len() {
                d.deserialize_any(Refuse)
            } else {
                d.deserialize_map(self)
            }
        }
    }
    impl<'de> Visitor<'de> for Find<'_> {
        type Value = ();
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a mapping")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> std::result::Result<(), A::Error> {
            while let Some(k) = m.next_key::<serde_yaml_ng::Value>()? {
                if k.as_str() == Some(self.path[self.depth]) {
                    m.next_value_seed(Find {
                        path: self.path,
                        depth: self.depth + 1,
                    })?;
                } else {
                    m.next_value::<IgnoredAny>()?;
                }
            }
            Ok(())
        }
    }
    let seek = Find { path, depth: 0 };
    let e = seek
        .deserialize(serde_yaml_ng::Deserializer::from_str(src))
        .err()?;
    e.location().map(|l| Location {
        line: l.line(),
        column: l.column(),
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

/// A config file's setting: section, key, value (checked against the key's kind), and
/// where the key is in the file.
pub type Setting = (String, String, serde_json::Value, Option<Location>);

/// The settings of a config file, checked against [`SECTIONS`]: every key known, every
/// value of its key's kind (a mistake names the file, the line and column of the value,
/// the key, what was expected and what was got).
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
    let doc = if yaml {
        let v: serde_yaml_ng::Value = serde_yaml_ng::from_str(&src).map_err(|e| {
            let loc = e.location().map(|l| Location {
                line: l.line(),
                column: l.column(),
            });
            bad(loc, e.to_string())
        })?;
        if let Some(nav2) = nav2_settings(path, &src, &v)? {
            return Ok(nav2);
        }
        Raw::from_yaml(&v)
    } else {
        let t: toml::Table = toml::from_str(&src).map_err(|e| {
            let loc = e.span().map(|s| antnav::error::location_of(&src, s.start));
            bad(loc, e.message().to_string())
        })?;
        Raw::from_toml(&toml::Value::Table(t))
    };
    let Raw::Table(top) = doc else {
        return Err(bad(
            None,
            "expected sections [planner], [robot], [controller], [sim]".into(),
        ));
    };
    let mut out = Vec::new();
    for (section, body) in &top {
        if !SECTIONS.iter().any(|(s, _)| s == section) {
            return Err(bad(
                line_of(&src, "", section).or_else(|| line_of_header(&src, section)),
                format!(
                    "{section}: unknown section, expected one of planner, robot, controller, sim"
                ),
            ));
        }
        let Raw::Table(table) = body else {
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
                    .map(|(_, k)| k.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", "))
                    .unwrap_or_default();
                return Err(bad(
                    line_of(&src, section, key),
                    format!("{section}.{key}: unknown key; [{section}] takes {keys}"),
                ));
            }
            let value = check(key, value).map_err(|what| {
                let at = if yaml {
                    yaml_value_at(&src, section, key)
                } else {
                    toml_value_at(&src, section, key)
                };
                bad(
                    at.or_else(|| line_of(&src, section, key)),
                    format!("{section}.{key}: {what}"),
                )
            })?;
            out.push((
                section.clone(),
                key.clone(),
                value,
                line_of(&src, section, key),
            ));
        }
    }
    // One file, one shape: a later key would silently replace the other.
    let given = |k: &str| out.iter().find(|(s, key, ..)| s == "robot" && key == k);
    if let (Some(_), Some(fp)) = (given("radius"), given("footprint")) {
        return Err(bad(
            fp.3.clone(),
            "robot.radius and robot.footprint: give either a radius (a round robot) or a \
             footprint, not both"
                .into(),
        ));
    }
    Ok(out)
}

/// Nav2's default `footprint_padding` (nav2_costmap_2d), applied to a footprint given
/// without one, as Nav2 applies it.
const NAV2_DEFAULT_PADDING: f64 = 0.01;

/// A Nav2 params file's robot (`--config nav2_params.yaml`): `None` when `doc` is no Nav2
/// params file (antnav's own sections). From the `ros__parameters` of
/// `global_costmap: global_costmap:` (preferred: the planner's costmap) or else
/// `local_costmap: local_costmap:`: `footprint` (Nav2's string, or a list; `"[]"` is none)
/// becomes `robot.footprint` and `footprint_padding` (Nav2's default 0.01 where not given)
/// `robot.footprint_padding`; without a footprint, `robot_radius` becomes `robot.radius`.
/// Every other key is ignored; a note on stderr says what was read. A bad value names the
/// file, its line and column and its key.
fn nav2_settings(
    path: &Path,
    src: &str,
    doc: &serde_yaml_ng::Value,
) -> Result<Option<Vec<Setting>>> {
    let Some(top) = doc.as_mapping() else {
        return Ok(None);
    };
    let antnav_section = top
        .keys()
        .any(|k| SECTIONS.iter().any(|(s, _)| k.as_str() == Some(s)));
    let nav2 = top.iter().any(|(k, v)| {
        matches!(k.as_str(), Some("global_costmap" | "local_costmap"))
            || v.get("ros__parameters").is_some()
    });
    if antnav_section || !nav2 {
        return Ok(None);
    }
    let params = |c: &str| {
        doc.get(c)
            .and_then(|v| v.get(c))
            .and_then(|v| v.get("ros__parameters"))
    };
    let footprint_of = |p: &serde_yaml_ng::Value| {
        p.get("footprint")
            .filter(|f| f.as_str().is_none_or(|s| s.replace(' ', "") != "[]"))
            .cloned()
    };
    let gives = |c: &&&str| {
        params(c).is_some_and(|p| footprint_of(p).is_some() || p.get("robot_radius").is_some())
    };
    let costmaps = ["global_costmap", "local_costmap"];
    let Some(costmap) = costmaps.iter().find(gives) else {
        return Err(Error::Input {
            file: Some(path.to_path_buf()),
            location: None,
            what: "a Nav2 params file, but neither global_costmap.global_costmap.ros__parameters \
                   nor local_costmap.local_costmap.ros__parameters gives a footprint or a \
                   robot_radius (antnav reads those, and footprint_padding)"
                .into(),
        });
    };
    let p = params(costmap).expect("the costmap gives a key");
    let at = |key: &str| yaml_at(src, &[costmap, costmap, "ros__parameters", key]);
    // A value of the key, checked as antnav's own `key` is; the error names the Nav2 key.
    let read = |nav2_key: &str, key: &str, v: &serde_yaml_ng::Value| {
        let value = check(key, &Raw::from_yaml(v)).and_then(|value| match value.as_f64() {
            Some(x) if x < 0.0 => Err(format!("expected a number >= 0, got {x}")),
            _ => Ok(value),
        });
        value.map_err(|what| Error::Input {
            file: Some(path.to_path_buf()),
            location: at(nav2_key),
            what: format!("{costmap}.{costmap}.ros__parameters.{nav2_key}: {what}"),
        })
    };
    let mut out: Vec<Setting> = Vec::new();
    let mut said: Vec<String> = Vec::new();
    let mut ignored: Vec<String> = Vec::new();
    if let Some(f) = footprint_of(p) {
        out.push((
            "robot".into(),
            "footprint".into(),
            read("footprint", "footprint", &f)?,
            at("footprint"),
        ));
        said.push("footprint (robot.footprint)".into());
        let padding = match p.get("footprint_padding") {
            Some(v) => {
                let value = read("footprint_padding", "footprint_padding", v)?;
                said.push(format!(
                    "footprint_padding {value} (robot.footprint_padding)"
                ));
                value
            }
            None => {
                said.push(format!(
                    "no footprint_padding: Nav2's default {NAV2_DEFAULT_PADDING} \
                     (robot.footprint_padding)"
                ));
                serde_json::json!(NAV2_DEFAULT_PADDING)
            }
        };
        out.push((
            "robot".into(),
            "footprint_padding".into(),
            padding,
            at("footprint_padding"),
        ));
        if p.get("robot_radius").is_some() {
            ignored.push("robot_radius (a footprint is given: Nav2 uses it)".into());
        }
    } else if let Some(r) = p.get("robot_radius") {
        out.push((
            "robot".into(),
            "radius".into(),
            read("robot_radius", "radius", r)?,
            at("robot_radius"),
        ));
        said.push("robot_radius (robot.radius)".into());
        if p.get("footprint_padding").is_some() {
            ignored.push("footprint_padding (it pads a footprint, and none is given)".into());
        }
    }
    for other in costmaps.iter().filter(|c| *c != costmap) {
        if params(other).is_some() {
            ignored.push(format!("{other}'s parameters ({costmap} is preferred)"));
        }
    }
    ignored.push("every other key".into());
    errln!(
        "antnav: note: {}: a Nav2 params file: read {costmap}.{costmap}.ros__parameters' {}; \
         ignored {}",
        path.display(),
        said.join(", "),
        ignored.join(", ")
    );
    Ok(Some(out))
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

/// The settings of a config file ([`read`]) as the one schema's tree: the layer under
/// the command line's flags.
pub fn settings(path: &Path) -> Result<Settings> {
    let mut out = Settings::default();
    for (section, key, value, location) in read(path)? {
        out.set(&format!("{section}.{key}"), &value)
            .map_err(|what| Error::Input {
                file: Some(path.to_path_buf()),
                location,
                what,
            })?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use std::any::TypeId;

    use super::*;

    /// Every key's kind is its flag's, in every subcommand that has the flag.
    #[test]
    fn every_kind_is_its_flags() {
        use clap::CommandFactory;
        let cmd = super::super::Cli::command();
        for (section, keys) in SECTIONS {
            for &(key, kind) in *keys {
                let long = key.replace('_', "-");
                let mut seen = false;
                for sub in cmd.get_subcommands() {
                    let Some(a) = sub
                        .get_arguments()
                        .find(|a| a.get_long() == Some(long.as_str()))
                    else {
                        continue;
                    };
                    seen = true;
                    let t = a.get_value_parser().type_id();
                    let ok = match kind {
                        Bool => matches!(a.get_action(), clap::ArgAction::SetTrue),
                        Count => t == TypeId::of::<usize>() || t == TypeId::of::<u64>(),
                        Number => t == TypeId::of::<f64>(),
                        Point => t == TypeId::of::<antnav::math::Vec2>(),
                        Kind::Outline => t == TypeId::of::<Outline>(),
                        Name => !a.get_possible_values().is_empty(),
                    };
                    assert!(ok, "{section}.{key} in {}: not {kind:?}", sub.get_name());
                }
                assert!(seen, "{section}.{key}: no subcommand has --{long}");
                if kind == Name {
                    assert!(!names_of(key).is_empty(), "{section}.{key}: no names");
                }
            }
        }
    }

    #[test]
    fn a_value_is_one_argument_and_of_its_kind() {
        let all = |_: &str| true;
        let flags = |key: &str, v: serde_json::Value| flags_for(key, &v, &all);
        let one = |s: &str| Ok(vec![OsString::from(s)]);
        assert_eq!(flags("algo", serde_json::json!("haco")), one("--algo=haco"));
        assert_eq!(flags("ants", serde_json::json!(6)), one("--ants=6"));
        assert_eq!(flags("cell", serde_json::json!(0.5)), one("--cell=0.5"));
        assert_eq!(
            flags("start", serde_json::json!([-1, 2.5])),
            one("--start=-1,2.5")
        );
        assert_eq!(flags("refine", serde_json::json!(true)), one("--refine"));
        assert_eq!(
            flags("refine", serde_json::json!(false)),
            one("--no-refine")
        );
        for (key, v) in [
            ("stop_on_collision", serde_json::json!("--shard=1/3")),
            ("algo", serde_json::json!("--shard=1/3")),
            ("ants", serde_json::json!("--shard=1/3")),
            ("ants", serde_json::json!(-1)),
            ("ants", serde_json::json!(1.5)),
            ("cell", serde_json::json!(null)),
            ("start", serde_json::json!("1,2")),
            ("start", serde_json::json!([1, 2, 3])),
        ] {
            assert!(flags(key, v.clone()).is_err(), "{key} = {v}");
        }
        let far = check("start", &Raw::List(vec![Raw::Float(1e300), Raw::Int(5)])).unwrap_err();
        assert!(far.starts_with("expected coordinates within"), "{far}");
        let e = check("rho", &Raw::Float(f64::NAN)).unwrap_err();
        assert_eq!(e, "expected a finite number, got NaN");
    }
}
