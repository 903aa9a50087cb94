//! Paths as other planners write them (issue #13): antnav's own JSON, a plain JSON list of
//! points, CSV, a Nav2 `nav_msgs/Path` as `ros2 topic echo --once /plan` prints it, and
//! OMPL's `PathGeometric::printAsMatrix` text. The format is told from the content unless
//! given.

use std::path::Path as FsPath;

use serde::Serialize;

use crate::error::{Error, Location, Result};
use crate::math::Vec2;
use crate::world::file::MAX_LENGTH;

/// Most points a path file may hold: a path sampled every centimetre over 10 km.
pub const MAX_PATH_POINTS: usize = 1_000_000;

/// A path file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PathFormat {
    /// Tell the format from the content.
    Auto,
    /// antnav's `plan --json` (an object with a `path` key), or a plain list of `[x, y]` or
    /// `{"x": .., "y": ..}` points.
    Json,
    /// `x,y` per line, with or without a header; fields split at the first line's `,`, `;`
    /// or tab, and with `;` or tabs a decimal comma (`9,9;6,2`) is read as one; every row
    /// has as many fields as the header (or the first row), further columns are ignored.
    Csv,
    /// A `nav_msgs/Path` in YAML (`poses[].pose.position.{x,y}`), as `ros2 topic echo` prints.
    Nav2,
    /// One state per line, numbers separated by spaces (`x y [yaw ...]`), as OMPL's
    /// `PathGeometric::printAsMatrix` prints.
    Ompl,
}

impl PathFormat {
    /// The format's name as the command line takes it (`auto`, `json`, `csv`, `nav2`, `ompl`).
    pub fn name(self) -> &'static str {
        match self {
            PathFormat::Auto => "auto",
            PathFormat::Json => "json",
            PathFormat::Csv => "csv",
            PathFormat::Nav2 => "nav2",
            PathFormat::Ompl => "ompl",
        }
    }
}

impl std::str::FromStr for PathFormat {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Ok(match s.to_ascii_lowercase().as_str() {
            "auto" => PathFormat::Auto,
            "json" => PathFormat::Json,
            "csv" => PathFormat::Csv,
            "nav2" | "ros" | "yaml" => PathFormat::Nav2,
            "ompl" | "matrix" => PathFormat::Ompl,
            _ => {
                return Err(format!(
                    "unknown path format {s:?} (auto, json, csv, nav2, ompl)"
                ));
            }
        })
    }
}

/// A path read from a file, with what the file said about where it came from.
#[derive(Debug, Clone)]
pub struct PathFile {
    /// The waypoints, world coordinates (x and y only; headings and other columns are
    /// dropped).
    pub points: Vec<Vec2>,
    /// The format it was read as.
    pub format: PathFormat,
    /// The world the path was planned on, when the file names it (antnav's JSON `world`).
    pub world: Option<String>,
    /// The frame the path is given in, when the file names it (Nav2's `header.frame_id`).
    pub frame: Option<String>,
}

/// Read a path file in `format` (or the one its content shows, for [`PathFormat::Auto`]).
pub fn read_path(file: &FsPath, format: PathFormat) -> Result<PathFile> {
    let text = crate::input::read_text(file)?;
    parse_path(&text, format).map_err(|e| e.in_file(file))
}

/// Parse a path from text; errors carry the line (and column where the format has one).
pub fn parse_path(text: &str, format: PathFormat) -> Result<PathFile> {
    let format = match format {
        PathFormat::Auto => detect(text),
        f => f,
    };
    let mut out = match format {
        PathFormat::Json => parse_json(text)?,
        PathFormat::Csv => parse_columns(text, true)?,
        PathFormat::Ompl => parse_columns(text, false)?,
        PathFormat::Nav2 => parse_nav2(text)?,
        PathFormat::Auto => unreachable!("detect gives a format"),
    };
    out.format = format;
    if out.points.is_empty() {
        return Err(Error::input(format!(
            "no points in the path (read as {})",
            format.name()
        )));
    }
    Ok(out)
}

/// The format the text looks like: JSON starts with a bracket, a Nav2 path has `poses:`,
/// a first line with a comma, a semicolon or a tab is CSV, anything else numbers by spaces
/// (OMPL).
pub fn detect(text: &str) -> PathFormat {
    let body = text.trim_start_matches('\u{feff}').trim_start();
    if body.starts_with('{') || body.starts_with('[') {
        return PathFormat::Json;
    }
    if text.lines().any(|l| {
        let l = l.trim_start();
        l.starts_with("poses:") || l.starts_with("header:")
    }) {
        return PathFormat::Nav2;
    }
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'));
    match first {
        Some(l) if l.contains([',', ';', '\t']) => PathFormat::Csv,
        _ => PathFormat::Ompl,
    }
}

fn at(line: usize, column: usize, what: String) -> Error {
    Error::Input {
        file: None,
        location: Some(Location { line, column }),
        what,
    }
}

fn point(x: f64, y: f64) -> Option<Vec2> {
    (x.is_finite() && y.is_finite() && x.abs() <= MAX_LENGTH && y.abs() <= MAX_LENGTH)
        .then(|| Vec2::new(x, y))
}

fn too_many() -> Error {
    Error::input(format!(
        "more than {MAX_PATH_POINTS} points: too many for one path"
    ))
}

fn bad_point(field: String, got: &dyn std::fmt::Display) -> String {
    format!("{field}: expected a point with finite x and y within +-{MAX_LENGTH:e}, got {got}")
}

fn parse_json(text: &str) -> Result<PathFile> {
    let doc: serde_json::Value = serde_json::from_str(text).map_err(|e| Error::Input {
        file: None,
        location: Some(Location {
            line: e.line(),
            column: e.column(),
        }),
        what: e.to_string(),
    })?;
    let (list, key, world) = match &doc {
        serde_json::Value::Array(a) => (a, "", None),
        serde_json::Value::Object(o) => {
            let world = o.get("world").and_then(|w| w.as_str()).map(str::to_owned);
            if let Some(serde_json::Value::Array(a)) = o.get("path") {
                (a, "path", world)
            } else if let Some(serde_json::Value::Array(a)) = o.get("poses") {
                (a, "poses", world)
            } else {
                return Err(Error::input(
                    "path: missing, or not a list of [x, y] points (expected antnav's \
                     `plan --json` output or a list of points)",
                ));
            }
        }
        _ => {
            return Err(Error::input(
                "expected a JSON object with a `path` key or a list of points",
            ));
        }
    };
    if list.len() > MAX_PATH_POINTS {
        return Err(too_many());
    }
    let mut points = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let field = if key.is_empty() {
            format!("[{i}]")
        } else {
            format!("{key}[{i}]")
        };
        let num = |v: Option<&serde_json::Value>| v.and_then(|v| v.as_f64());
        let xy = match p {
            serde_json::Value::Array(a) if a.len() >= 2 => num(a.first()).zip(num(a.get(1))),
            serde_json::Value::Object(o) => {
                // {"x":..,"y":..}, or a pose as Nav2 writes it: {"pose": {"position": {..}}}.
                let pos = o
                    .get("pose")
                    .and_then(|p| p.get("position"))
                    .and_then(|p| p.as_object())
                    .unwrap_or(o);
                num(pos.get("x")).zip(num(pos.get("y")))
            }
            _ => None,
        };
        match xy.and_then(|(x, y)| point(x, y)) {
            Some(v) => points.push(v),
            None => return Err(Error::input(bad_point(field, p))),
        }
    }
    Ok(PathFile {
        points,
        format: PathFormat::Json,
        world,
        frame: None,
    })
}

/// What separates a line's fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Delimiter {
    Comma,
    Semicolon,
    Tab,
    /// Runs of white space (OMPL's matrix, or a CSV file with none of the others).
    Space,
}

impl Delimiter {
    /// The delimiter of a CSV file, from its first line: a tab, else `;`, else `,` (a tab or
    /// `;` file may hold decimal commas, so a comma is the delimiter only without the
    /// others), else white space.
    fn of(first: &str) -> Delimiter {
        if first.contains('\t') {
            Delimiter::Tab
        } else if first.contains(';') {
            Delimiter::Semicolon
        } else if first.contains(',') {
            Delimiter::Comma
        } else {
            Delimiter::Space
        }
    }

    fn is(self, c: char) -> bool {
        match self {
            Delimiter::Comma => c == ',',
            Delimiter::Semicolon => c == ';',
            Delimiter::Tab => c == '\t',
            Delimiter::Space => c.is_whitespace(),
        }
    }

    /// Whether a number's comma is its decimal separator (`9,9` is 9.9): in a file whose
    /// fields are split at `;` or tabs, as spreadsheets in many locales write CSV.
    fn decimal_comma(self) -> bool {
        matches!(self, Delimiter::Semicolon | Delimiter::Tab)
    }
}

/// The fields of `line`, each with the column (from 1, in characters) it starts at, trimmed
/// of white space and quotes.
fn fields(line: &str, delim: Delimiter) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    // Byte offset and column of the field being read.
    let mut start: Option<(usize, usize)> = None;
    let mut column = 0;
    for (i, c) in line.char_indices() {
        column += 1;
        if delim.is(c) {
            if let Some((s, col)) = start.take() {
                out.push((col, &line[s..i]));
            } else if delim != Delimiter::Space {
                out.push((column, ""));
            }
            continue;
        }
        if start.is_none() {
            start = Some((i, column));
        }
    }
    if let Some((s, col)) = start {
        out.push((col, &line[s..]));
    } else if delim != Delimiter::Space && !line.is_empty() {
        out.push((column + 1, ""));
    }
    out.into_iter()
        .map(|(col, f)| {
            let lead = f.len() - f.trim_start().len();
            let col = col + f[..lead].chars().count();
            (col, f.trim().trim_matches('"').trim())
        })
        .collect()
}

/// A field as a number: the whole field, never a prefix of it; with `decimal_comma`, a
/// single comma is the decimal separator.
fn number(field: &str, decimal_comma: bool) -> Option<f64> {
    if decimal_comma && field.matches(',').count() == 1 && !field.contains('.') {
        return field.replace(',', ".").parse().ok();
    }
    field.parse().ok()
}

/// CSV (`csv`: fields split at the first line's delimiter, `,`, `;`, a tab or white space;
/// a first line that is not numbers is a header, and names the `x` and `y` columns if it
/// has them) or OMPL's matrix (fields split at white space, no header). `#` comments and
/// blank lines are skipped; every row has as many fields as the header (or the first row).
fn parse_columns(text: &str, csv: bool) -> Result<PathFile> {
    let mut cols = (0usize, 1usize);
    let mut points = Vec::new();
    // The delimiter, and the field count with what set it, once the first line is read.
    let mut shape: Option<(Delimiter, usize, &str)> = None;
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let l = if n == 0 {
            raw.trim_start_matches('\u{feff}')
        } else {
            raw
        };
        // Trailing white space is no field, but a trailing tab ends an empty one.
        let l = l.trim_end_matches(|c: char| c.is_whitespace() && c != '\t');
        let t = l.trim_start();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let delim = match shape {
            Some((d, ..)) => d,
            None if csv => Delimiter::of(t),
            None => Delimiter::Space,
        };
        let fields = fields(l, delim);
        let Some((delim, count, what)) = shape else {
            let header = csv
                && fields
                    .iter()
                    .all(|(_, f)| number(f, delim.decimal_comma()).is_none());
            if header {
                // Find x and y by name, else keep the first two columns.
                let find = |name: &str| {
                    fields.iter().position(|(_, f)| {
                        f.eq_ignore_ascii_case(name) || f.ends_with(&format!(".{name}"))
                    })
                };
                if let (Some(x), Some(y)) = (find("x"), find("y")) {
                    cols = (x, y);
                }
            }
            if fields.len() <= cols.0.max(cols.1) {
                return Err(at(
                    line,
                    1,
                    format!(
                        "expected at least 2 fields (x and y) split at {}, got {}",
                        match delim {
                            Delimiter::Comma => "commas",
                            Delimiter::Semicolon => "semicolons",
                            Delimiter::Tab => "tabs",
                            Delimiter::Space => "spaces",
                        },
                        fields.len()
                    ),
                ));
            }
            shape = Some((
                delim,
                fields.len(),
                if header {
                    "the header"
                } else {
                    "the first row"
                },
            ));
            if header {
                continue;
            }
            push_point(&mut points, &fields, cols, delim, line, l)?;
            continue;
        };
        if fields.len() != count {
            // The first extra field, or the end of a short line.
            let column = match fields.get(count) {
                Some((c, _)) => *c,
                None => l.chars().count() + 1,
            };
            return Err(at(
                line,
                column,
                format!("{} fields, {what} has {count}", fields.len()),
            ));
        }
        push_point(&mut points, &fields, cols, delim, line, l)?;
    }
    Ok(PathFile {
        points,
        format: if csv {
            PathFormat::Csv
        } else {
            PathFormat::Ompl
        },
        world: None,
        frame: None,
    })
}

/// The point of one row's fields: `x` and `y` from columns `cols`.
fn push_point(
    points: &mut Vec<Vec2>,
    fields: &[(usize, &str)],
    cols: (usize, usize),
    delim: Delimiter,
    line: usize,
    l: &str,
) -> Result<()> {
    let get = |i: usize, name: &str| -> Result<f64> {
        let (column, f) = fields[i];
        number(f, delim.decimal_comma()).ok_or_else(|| {
            at(
                line,
                column,
                format!("{name}: expected a number, got {f:?}"),
            )
        })
    };
    let (x, y) = (get(cols.0, "x")?, get(cols.1, "y")?);
    let Some(p) = point(x, y) else {
        return Err(at(line, 1, bad_point("point".into(), &l.trim())));
    };
    if points.len() >= MAX_PATH_POINTS {
        return Err(too_many());
    }
    points.push(p);
    Ok(())
}

#[derive(serde::Deserialize)]
struct RosPath {
    #[serde(default)]
    header: Option<RosHeader>,
    poses: Vec<RosPoseStamped>,
}

#[derive(serde::Deserialize)]
struct RosHeader {
    #[serde(default)]
    frame_id: Option<String>,
}

#[derive(serde::Deserialize)]
struct RosPoseStamped {
    pose: RosPose,
}

#[derive(serde::Deserialize)]
struct RosPose {
    position: RosPoint,
}

#[derive(serde::Deserialize)]
struct RosPoint {
    x: f64,
    y: f64,
}

/// A `nav_msgs/Path`: `ros2 topic echo --once` ends the message with a `---` line, and
/// `ros2 topic echo` without `--once` prints one message after another; the first is read.
fn parse_nav2(text: &str) -> Result<PathFile> {
    let mut doc = String::new();
    let mut first_line = 1;
    for (n, l) in text.lines().enumerate() {
        if l.trim_end() == "---" || l.trim_end() == "..." {
            if doc.trim().is_empty() {
                doc.clear();
                first_line = n + 2;
                continue;
            }
            break;
        }
        doc.push_str(l);
        doc.push('\n');
    }
    let msg: RosPath = serde_yaml_ng::from_str(&doc).map_err(|e| {
        let location = e.location().map(|l| Location {
            line: l.line() + first_line - 1,
            column: l.column(),
        });
        Error::Input {
            file: None,
            location,
            what: format!("not a nav_msgs/Path ({e})"),
        }
    })?;
    if msg.poses.len() > MAX_PATH_POINTS {
        return Err(too_many());
    }
    let mut points = Vec::with_capacity(msg.poses.len());
    for (i, p) in msg.poses.iter().enumerate() {
        let q = &p.pose.position;
        match point(q.x, q.y) {
            Some(v) => points.push(v),
            None => {
                return Err(Error::input(bad_point(
                    format!("poses[{i}].pose.position"),
                    &format!("[{}, {}]", q.x, q.y),
                )));
            }
        }
    }
    Ok(PathFile {
        points,
        format: PathFormat::Nav2,
        world: None,
        frame: msg.header.and_then(|h| h.frame_id),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(text: &str) -> (PathFormat, Vec<[f64; 2]>) {
        let p = parse_path(text, PathFormat::Auto).unwrap();
        (p.format, p.points.iter().map(|v| [v.x, v.y]).collect())
    }

    #[test]
    fn every_format_is_detected_and_read() {
        let want = vec![[1.0, 2.0], [3.5, 4.0]];
        assert_eq!(
            pts(r#"{"world": "w", "path": [[1, 2], [3.5, 4]]}"#),
            (PathFormat::Json, want.clone())
        );
        assert_eq!(pts("[[1,2],[3.5,4]]"), (PathFormat::Json, want.clone()));
        assert_eq!(
            pts(r#"[{"x":1,"y":2},{"x":3.5,"y":4}]"#),
            (PathFormat::Json, want.clone())
        );
        assert_eq!(pts("x,y\n1,2\n3.5,4\n"), (PathFormat::Csv, want.clone()));
        assert_eq!(pts("1,2,0.1\n3.5,4,9\n"), (PathFormat::Csv, want.clone()));
        assert_eq!(
            pts("t,y,x\n0,2,1\n1,4,3.5\n"),
            (PathFormat::Csv, want.clone())
        );
        assert_eq!(
            pts("1 2 0.0\n3.5 4 1.57\n\n"),
            (PathFormat::Ompl, want.clone())
        );
        let nav2 = "header:\n  stamp:\n    sec: 1\n    nanosec: 5\n  frame_id: map\nposes:\n\
- header:\n    stamp:\n      sec: 0\n      nanosec: 0\n    frame_id: map\n  pose:\n    position:\n      x: 1.0\n      y: 2.0\n      z: 0.0\n    orientation:\n      x: 0.0\n      y: 0.0\n      z: 0.0\n      w: 1.0\n\
- header:\n    stamp:\n      sec: 0\n      nanosec: 0\n    frame_id: map\n  pose:\n    position:\n      x: 3.5\n      y: 4.0\n      z: 0.0\n    orientation:\n      x: 0.0\n      y: 0.0\n      z: 0.0\n      w: 1.0\n---\n";
        assert_eq!(pts(nav2), (PathFormat::Nav2, want.clone()));
        let p = parse_path(nav2, PathFormat::Auto).unwrap();
        assert_eq!(p.frame.as_deref(), Some("map"));
        let j = parse_path(r#"{"world": "paper", "path": [[0,0]]}"#, PathFormat::Auto).unwrap();
        assert_eq!(j.world.as_deref(), Some("paper"));
    }

    #[test]
    fn bad_paths_say_where() {
        let e = parse_path("x,y\n1,2\n3,oops\n", PathFormat::Auto).unwrap_err();
        assert!(e.to_string().starts_with("line 3, column 3:"), "{e}");
        let e = parse_path("[[1,2],[3]]", PathFormat::Auto).unwrap_err();
        assert!(e.to_string().contains("[1]"), "{e}");
        let e = parse_path("[[1,2],[NaN, 3]]", PathFormat::Auto).unwrap_err();
        assert!(e.to_string().contains("line 1"), "{e}");
        let e = parse_path("1 2\n1e99 3\n", PathFormat::Auto).unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
        let e = parse_path("", PathFormat::Auto).unwrap_err();
        assert!(e.to_string().contains("no points"), "{e}");
        let e = parse_path("poses: 3\n", PathFormat::Auto).unwrap_err();
        assert!(e.to_string().contains("nav_msgs/Path"), "{e}");
        let e = parse_path(r#"{"plan": []}"#, PathFormat::Auto).unwrap_err();
        assert!(e.to_string().contains("path: missing"), "{e}");
    }

    #[test]
    fn csv_delimiters_and_decimal_commas() {
        let want = vec![[9.9, 6.2], [1.0, -2.5]];
        for text in [
            "x;y\n9,9;6,2\n1;-2,5\n",
            "x\ty\n9,9\t6,2\n1\t-2,5\n",
            "\u{feff}\"x\";\"y\"\n\"9,9\";\"6,2\"\n1;-2.5\n",
            "9,9;6,2\n1;-2,5\n",
            "x,y\n9.9,6.2\n1,-2.5\n",
        ] {
            assert_eq!(pts(text), (PathFormat::Csv, want.clone()), "{text:?}");
        }
        // A comma file has no decimal commas: `9,9,6,2` is four fields, not two numbers.
        let e = parse_path("x,y\n9,9,6,2\n", PathFormat::Auto).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2, column 5: 4 fields, the header has 2"
        );
        // Nor is a field ever read in part.
        let e = parse_path("x;y\n9,9,1;6\n", PathFormat::Auto).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2, column 1: x: expected a number, got \"9,9,1\""
        );
        let e = parse_path("1 2\n3 4abc\n", PathFormat::Auto).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2, column 3: y: expected a number, got \"4abc\""
        );
        // Empty fields count: a trailing delimiter is one more field.
        let e = parse_path("x,y\n1,2\n3,4,\n", PathFormat::Auto).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 3, column 5: 3 fields, the header has 2"
        );
        assert_eq!(pts("x,y,\n1,2,\n3,4,\n").1, vec![[1.0, 2.0], [3.0, 4.0]]);
    }
}
