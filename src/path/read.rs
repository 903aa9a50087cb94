//! Paths as other planners write them (issue #13): antnav's own JSON, a plain JSON list of
//! points, CSV, a Nav2 `nav_msgs/Path` as `ros2 topic echo --once /plan` prints it, and
//! OMPL's `PathGeometric::printAsMatrix` text. The format is told from the content unless
//! given.
//!
//! Headings (issue #35, for footprints that are not discs) are read where the file gives
//! them: the third number of antnav's `poses` (`[x, y, yaw]`) or of a plain list's points,
//! a `yaw` key of `{"x", "y", "yaw"}` points, Nav2's `pose.orientation` quaternions, a CSV
//! column named `yaw` or `theta` (radians) or `yaw_deg` or `heading_deg` (degrees), and the
//! third number of an OMPL SE(2) state. [`PathFile::yaws`] has them when the file gives a
//! heading for every point, none when it gives none; a file that gives some and not others
//! is an error naming the first point without one.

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
    /// antnav's `plan --json` (an object with a `poses` key of `[x, y, yaw]` poses, or a
    /// `path` key of `[x, y]` points), or a plain list of `[x, y]`, `[x, y, yaw]`,
    /// `{"x": .., "y": ..}` or `{"x": .., "y": .., "yaw": ..}` points (yaw in radians).
    /// When an object has `poses` the path is read from it, headings and all, and `path` is
    /// not read: `poses` holds a point where the robot turns in place once per heading, so
    /// it may have more entries than `path`. A point's third number, when it has one, is its
    /// heading; a pose written as Nav2 does, `{"pose": {"position": .., "orientation": ..}}`,
    /// has its quaternion's heading (as for [`PathFormat::Nav2`]).
    Json,
    /// `x,y` per line, with or without a header; fields split at the first line's `,`, `;`
    /// or tab, and with `;` or tabs a decimal comma (`9,9;6,2`) is read as one; every row
    /// has as many fields as the header (or the first row), further columns are ignored.
    /// Headings come from a header's column named `yaw` or `theta` (radians) or `yaw_deg`
    /// or `heading_deg` (degrees), the first of these names it has (also after a `.`, as in
    /// `pose.yaw`); an empty field there is a point without one. A file without a
    /// header has no headings: a third column is not read as one.
    Csv,
    /// A `nav_msgs/Path` in YAML (`poses[].pose.position.{x,y}`), as `ros2 topic echo` prints.
    /// A pose's heading is the yaw of its `pose.orientation` quaternion (as `tf2::getYaw`
    /// gives it, `atan2(2(wz + xy), 1 - 2(y² + z²))`); a quaternion that is all zeros or
    /// not of norm 1 (within 1e-3) is an error, a missing component is ROS's default (0 for
    /// `x`, `y`, `z`, 1 for `w`). `ros2 topic echo` of a planner that fills no orientation
    /// prints the identity (`w: 1.0`) for every pose: that is read as it says, heading 0.
    /// Without `orientation` in any pose there are no headings.
    Nav2,
    /// One state per line, numbers separated by spaces (`x y [yaw ...]`), as OMPL's
    /// `PathGeometric::printAsMatrix` prints. With 3 or more numbers a line (every line has
    /// as many), the third is the heading in radians, as an SE(2) state prints `x y yaw`;
    /// with 2, there are no headings. A state of a 3-D space (`R^3`'s `x y z`) prints 3
    /// numbers too and would be misread so: neither the content nor `--format` tells them
    /// apart.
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
    /// The waypoints, world coordinates (x and y; columns other than the heading are
    /// dropped). From antnav's JSON `poses`, a point where the robot turns in place appears
    /// once per heading.
    pub points: Vec<Vec2>,
    /// The heading at each point, radians counter-clockwise from +x, as the file gives it
    /// (not wrapped; degrees converted): `Some` with one per point when the file gives a
    /// heading for every point, `None` when it gives none. Every heading is finite.
    pub yaws: Option<Vec<f64>>,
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

/// The headings of a path's points as they are read: every point has one, or none has.
/// `L` says where a point is (its index, or its line and column).
struct Yaws<L> {
    yaws: Vec<f64>,
    /// Where the first point with a heading is.
    given: Option<L>,
    /// Where the first point without one is.
    missing: Option<L>,
}

impl<L> Yaws<L> {
    fn new() -> Self {
        Yaws {
            yaws: Vec::new(),
            given: None,
            missing: None,
        }
    }

    /// The next point's heading, if it has one, and where the point is.
    fn push(&mut self, yaw: Option<f64>, at: impl FnOnce() -> L) {
        match yaw {
            Some(y) => {
                if self.given.is_none() {
                    self.given = Some(at());
                }
                self.yaws.push(y);
            }
            None => {
                if self.missing.is_none() {
                    self.missing = Some(at());
                }
            }
        }
    }

    /// One heading per point, or none; `Err((first without, first with))` when some points
    /// have one and some do not.
    fn finish(self) -> std::result::Result<Option<Vec<f64>>, (L, L)> {
        match (self.given, self.missing) {
            (Some(given), Some(missing)) => Err((missing, given)),
            (Some(_), None) => Ok(Some(self.yaws)),
            (None, _) => Ok(None),
        }
    }
}

/// The end of the message for a point without a heading in a path whose other points have
/// one (`other` says where one with a heading is).
fn some_without(other: &str) -> String {
    format!("{other} has one (give a heading for every point or for none)")
}

/// The heading of the rotation quaternion `(x, y, z, w)` (normalised first): the yaw of its
/// Z-Y-X Euler angles, as `tf2::getYaw` gives it. An error unless it is finite and of norm 1
/// within 1e-3 (an all-zero quaternion is no rotation).
fn quat_yaw([x, y, z, w]: [f64; 4]) -> std::result::Result<f64, String> {
    let n = (x * x + y * y + z * z + w * w).sqrt();
    if n == 0.0 {
        return Err(
            "expected a unit quaternion (x, y, z, w), got all zeros, which is no rotation".into(),
        );
    }
    if !n.is_finite() || (n - 1.0).abs() > 1e-3 {
        return Err(format!(
            "expected a unit quaternion (x, y, z, w), got ({x}, {y}, {z}, {w}) of norm {n}"
        ));
    }
    let (x, y, z, w) = (x / n, y / n, z / n, w / n);
    Ok((2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z)))
}

fn bad_heading(field: String, got: &dyn std::fmt::Display) -> String {
    format!("{field}: expected a finite heading (radians), got {got}")
}

/// A JSON point's heading: the third number of `[x, y, yaw]`, the `yaw` of
/// `{"x", "y", "yaw"}`, or the quaternion of a Nav2 pose's `pose.orientation`.
fn json_yaw(p: &serde_json::Value, field: &str) -> Result<Option<f64>> {
    let finite = |v: &serde_json::Value, f: String| {
        v.as_f64()
            .filter(|y| y.is_finite())
            .ok_or_else(|| Error::input(bad_heading(f, v)))
    };
    match p {
        serde_json::Value::Array(a) => match a.get(2) {
            Some(v) => finite(v, format!("{field}[2]")).map(Some),
            None => Ok(None),
        },
        serde_json::Value::Object(o) => {
            if let Some(v) = o.get("yaw") {
                return finite(v, format!("{field}.yaw")).map(Some);
            }
            let Some(q) = o.get("pose").and_then(|p| p.get("orientation")) else {
                return Ok(None);
            };
            let field = format!("{field}.pose.orientation");
            let Some(q) = q.as_object() else {
                return Err(Error::input(format!(
                    "{field}: expected a quaternion {{\"x\", \"y\", \"z\", \"w\"}}, got {q}"
                )));
            };
            // ROS's defaults for what is left out: the identity.
            let mut xyzw = [0.0, 0.0, 0.0, 1.0];
            for (v, k) in xyzw.iter_mut().zip(["x", "y", "z", "w"]) {
                if let Some(got) = q.get(k) {
                    *v = got.as_f64().ok_or_else(|| {
                        Error::input(format!("{field}.{k}: expected a number, got {got}"))
                    })?;
                }
            }
            quat_yaw(xyzw)
                .map(Some)
                .map_err(|e| Error::input(format!("{field}: {e}")))
        }
        _ => Ok(None),
    }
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
            // `poses` first: antnav's plan JSON has both, and `poses` has the headings.
            if let Some(serde_json::Value::Array(a)) = o.get("poses") {
                (a, "poses", world)
            } else if let Some(serde_json::Value::Array(a)) = o.get("path") {
                (a, "path", world)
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
    let field = |i: usize| {
        if key.is_empty() {
            format!("[{i}]")
        } else {
            format!("{key}[{i}]")
        }
    };
    let mut points = Vec::with_capacity(list.len());
    let mut yaws = Yaws::new();
    for (i, p) in list.iter().enumerate() {
        let field = field(i);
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
        yaws.push(json_yaw(p, &field)?, || i);
    }
    let yaws = yaws.finish().map_err(|(missing, given)| {
        Error::input(format!(
            "{}: no heading, but {}",
            field(missing),
            some_without(&field(given))
        ))
    })?;
    Ok(PathFile {
        points,
        yaws,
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

/// A column of headings.
#[derive(Debug, Clone, Copy)]
struct YawColumn<'a> {
    index: usize,
    /// Its name, as the header writes it (`yaw` for OMPL's).
    name: &'a str,
    /// Whether it is in degrees (else radians).
    degrees: bool,
}

/// CSV header names of a heading column, by preference, and whether each is in degrees.
const YAW_NAMES: [(&str, bool); 4] = [
    ("yaw", false),
    ("theta", false),
    ("yaw_deg", true),
    ("heading_deg", true),
];

/// CSV (`csv`: fields split at the first line's delimiter, `,`, `;`, a tab or white space;
/// a first line that is not numbers is a header, and names the `x` and `y` columns if it
/// has them, and the heading's) or OMPL's matrix (fields split at white space, no header;
/// the third number is the heading when there is one). `#` comments and blank lines are
/// skipped; every row has as many fields as the header (or the first row).
fn parse_columns(text: &str, csv: bool) -> Result<PathFile> {
    let mut cols = (0usize, 1usize);
    let mut yaw_col: Option<YawColumn> = None;
    let mut points = Vec::new();
    // Where a point is: its line and its heading's column.
    let mut yaws: Yaws<(usize, usize)> = Yaws::new();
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
                yaw_col = YAW_NAMES.iter().find_map(|&(name, degrees)| {
                    find(name).map(|index| YawColumn {
                        index,
                        name: fields[index].1,
                        degrees,
                    })
                });
            } else if !csv && fields.len() >= 3 {
                // OMPL's SE(2) state: x y yaw.
                yaw_col = Some(YawColumn {
                    index: 2,
                    name: "yaw",
                    degrees: false,
                });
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
            push_yaw(&mut yaws, &fields, yaw_col, delim, line)?;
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
        push_yaw(&mut yaws, &fields, yaw_col, delim, line)?;
    }
    let yaws = yaws.finish().map_err(|((line, column), (given, _))| {
        let name = yaw_col.map_or("yaw", |c| c.name);
        at(
            line,
            column,
            format!(
                "{name}: no heading, but {}",
                some_without(&format!("line {given}"))
            ),
        )
    })?;
    Ok(PathFile {
        points,
        yaws,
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

/// The heading of one row, from column `col` if there is one: an empty field is none.
fn push_yaw(
    yaws: &mut Yaws<(usize, usize)>,
    fields: &[(usize, &str)],
    col: Option<YawColumn>,
    delim: Delimiter,
    line: usize,
) -> Result<()> {
    let Some(col) = col else {
        return Ok(());
    };
    let (column, f) = fields[col.index];
    let yaw = if f.is_empty() {
        None
    } else {
        let v = number(f, delim.decimal_comma()).ok_or_else(|| {
            at(
                line,
                column,
                format!("{}: expected a number, got {f:?}", col.name),
            )
        })?;
        let v = if col.degrees { v.to_radians() } else { v };
        if !v.is_finite() {
            return Err(at(
                line,
                column,
                format!("{}: expected a finite heading, got {f:?}", col.name),
            ));
        }
        Some(v)
    };
    yaws.push(yaw, || (line, column));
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
    #[serde(default)]
    orientation: Option<RosQuaternion>,
}

/// A `geometry_msgs/Quaternion`; what is left out is ROS's default, the identity.
#[derive(serde::Deserialize)]
struct RosQuaternion {
    #[serde(default)]
    x: f64,
    #[serde(default)]
    y: f64,
    #[serde(default)]
    z: f64,
    #[serde(default = "one")]
    w: f64,
}

fn one() -> f64 {
    1.0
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
    // An error about pose `i`, at its `pose` key's `key` (or at its `pose` without one).
    let at_pose = |i: usize, key: Option<&str>, what: String| {
        let mut path = vec![Step::Key("poses"), Step::Index(i), Step::Key("pose")];
        path.extend(key.map(Step::Key));
        match locate(&doc, &path) {
            Some(l) => at(l.line() + first_line - 1, l.column(), what),
            None => Error::input(what),
        }
    };
    let mut points = Vec::with_capacity(msg.poses.len());
    let mut yaws = Yaws::new();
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
        let yaw = match &p.pose.orientation {
            Some(o) => Some(quat_yaw([o.x, o.y, o.z, o.w]).map_err(|e| {
                at_pose(
                    i,
                    Some("orientation"),
                    format!("poses[{i}].pose.orientation: {e}"),
                )
            })?),
            None => None,
        };
        yaws.push(yaw, || i);
    }
    let yaws = yaws.finish().map_err(|(missing, given)| {
        at_pose(
            missing,
            None,
            format!(
                "poses[{missing}].pose: no orientation, but {}",
                some_without(&format!("poses[{given}]"))
            ),
        )
    })?;
    Ok(PathFile {
        points,
        yaws,
        format: PathFormat::Nav2,
        world: None,
        frame: msg.header.and_then(|h| h.frame_id),
    })
}

/// A step into a YAML document: a mapping's key, or a sequence's item.
#[derive(Debug, Clone, Copy)]
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

/// Where the key that ends `path` is in the YAML document `doc` (`None` if it is not
/// there): the parsed message keeps no positions, so the document is read again by a seed
/// that follows `path` and fails at that key, and the parser puts its position on the error.
fn locate(doc: &str, path: &[Step]) -> Option<serde_yaml_ng::Location> {
    use serde::de::DeserializeSeed;
    Find(Some(path))
        .deserialize(serde_yaml_ng::Deserializer::from_str(doc))
        .err()?
        .location()
}

/// Follows the rest of a [`locate`] path through a value, or skips the value (`None`).
struct Find<'p, 'a>(Option<&'p [Step<'a>]>);

impl<'de> serde::de::DeserializeSeed<'de> for Find<'_, '_> {
    type Value = ();
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> std::result::Result<(), D::Error> {
        match self.0 {
            Some([Step::Key(_), ..]) => d.deserialize_map(self),
            Some([Step::Index(_), ..]) => d.deserialize_seq(self),
            _ => <serde::de::IgnoredAny as serde::Deserialize>::deserialize(d).map(drop),
        }
    }
}

impl<'de> serde::de::Visitor<'de> for Find<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a mapping or a sequence")
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut map: A,
    ) -> std::result::Result<(), A::Error> {
        let Some([Step::Key(name), rest @ ..]) = self.0 else {
            return Err(serde::de::Error::custom("not a mapping"));
        };
        let stop = rest.is_empty();
        while let Some(hit) = map.next_key_seed(KeyIs { name, stop })? {
            if hit {
                map.next_value_seed(Find(Some(rest)))?;
            } else {
                map.next_value::<serde::de::IgnoredAny>()?;
            }
        }
        Ok(())
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> std::result::Result<(), A::Error> {
        let Some([Step::Index(n), rest @ ..]) = self.0 else {
            return Err(serde::de::Error::custom("not a sequence"));
        };
        let mut i = 0;
        while seq
            .next_element_seed(Find((i == *n).then_some(rest)))?
            .is_some()
        {
            i += 1;
        }
        Ok(())
    }
}

/// Reads a mapping's key: whether it is `name`, failing there (so the error has the key's
/// position) when it is and `stop` says so.
struct KeyIs<'a> {
    name: &'a str,
    stop: bool,
}

impl<'de> serde::de::DeserializeSeed<'de> for KeyIs<'_> {
    type Value = bool;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> std::result::Result<bool, D::Error> {
        d.deserialize_str(self)
    }
}

impl<'de> serde::de::Visitor<'de> for KeyIs<'_> {
    type Value = bool;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a key")
    }

    fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<bool, E> {
        match v == self.name {
            true if self.stop => Err(E::custom("found")),
            hit => Ok(hit),
        }
    }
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

    fn yaws(text: &str) -> Option<Vec<f64>> {
        parse_path(text, PathFormat::Auto).unwrap().yaws
    }

    fn err(text: &str) -> String {
        parse_path(text, PathFormat::Auto).unwrap_err().to_string()
    }

    /// A `nav_msgs/Path` as `ros2 topic echo` prints it; each pose's orientation is
    /// `[x, y, z, w]`, or left out.
    fn nav2(poses: &[([f64; 2], Option<[f64; 4]>)]) -> String {
        let mut s = String::from(
            "header:\n  stamp:\n    sec: 1\n    nanosec: 5\n  frame_id: map\nposes:\n",
        );
        for ([x, y], q) in poses {
            s += &format!(
                "- header:\n    stamp:\n      sec: 0\n      nanosec: 0\n    frame_id: map\n  \
                 pose:\n    position:\n      x: {x:?}\n      y: {y:?}\n      z: 0.0\n"
            );
            if let Some([qx, qy, qz, qw]) = q {
                s += &format!(
                    "    orientation:\n      x: {qx:?}\n      y: {qy:?}\n      z: {qz:?}\n      \
                     w: {qw:?}\n"
                );
            }
        }
        s + "---\n"
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-12)
    }

    #[test]
    fn files_without_headings_have_none() {
        for text in [
            r#"{"world": "w", "path": [[1, 2], [3.5, 4]]}"#,
            "[[1,2],[3.5,4]]",
            r#"[{"x":1,"y":2},{"x":3.5,"y":4}]"#,
            "x,y\n1,2\n3.5,4\n",
            // Without a header a third column is not a heading.
            "1,2,0.1\n3.5,4,9\n",
            "t,y,x\n0,2,1\n1,4,3.5\n",
            "x,y,yaw\n1,2,\n3.5,4,\n",
            "1 2\n3.5 4\n",
        ] {
            assert_eq!(yaws(text), None, "{text:?}");
        }
        assert_eq!(yaws(&nav2(&[([1.0, 2.0], None), ([3.5, 4.0], None)])), None);
    }

    #[test]
    fn json_headings() {
        // antnav's plan JSON: `poses` has the turn in place at (1, 0) that `path` has not.
        let plan = r#"{"world": "w", "path": [[0, 0], [1, 0], [1, 1]],
            "poses": [[0, 0, 0], [1, 0, 0], [1, 0, 1.5707963267948966], [1, 1, 1.5707963267948966]]}"#;
        let p = parse_path(plan, PathFormat::Auto).unwrap();
        assert_eq!(
            p.points.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>(),
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
        );
        let q = std::f64::consts::FRAC_PI_2;
        assert_eq!(p.yaws, Some(vec![0.0, 0.0, q, q]));
        assert_eq!(p.world.as_deref(), Some("w"));
        // Unwrapped headings stay as given.
        assert_eq!(yaws("[[0,0,-4],[1,0,7.5]]"), Some(vec![-4.0, 7.5]));
        assert_eq!(
            yaws(r#"[{"x":1,"y":2,"yaw":0.5},{"x":3.5,"y":4,"yaw":-1}]"#),
            Some(vec![0.5, -1.0])
        );
        let s = (0.25f64).sin();
        let c = (0.25f64).cos();
        let nav = format!(
            r#"{{"poses": [{{"pose": {{"position": {{"x": 1, "y": 2}},
                "orientation": {{"x": 0, "y": 0, "z": {s}, "w": {c}}}}}}},
                {{"pose": {{"position": {{"x": 3, "y": 4}}, "orientation": {{"w": 1}}}}}}]}}"#
        );
        assert!(close(&yaws(&nav).unwrap(), &[0.5, 0.0]));
        // Some points with a heading and some without: the first without is named.
        assert_eq!(
            err("[[1,2,0.5],[3,4]]"),
            "[1]: no heading, but [0] has one (give a heading for every point or for none)"
        );
        assert_eq!(
            err(r#"{"poses": [[1,2],[3,4],[5,6,1]]}"#),
            "poses[0]: no heading, but poses[2] has one (give a heading for every point or \
             for none)"
        );
        assert_eq!(
            err(r#"[[1,2,"east"]]"#),
            "[0][2]: expected a finite heading (radians), got \"east\""
        );
        assert_eq!(
            err(r#"[{"x":1,"y":2,"yaw":null}]"#),
            "[0].yaw: expected a finite heading (radians), got null"
        );
        let e = err(
            r#"[{"pose": {"position": {"x": 1, "y": 2}, "orientation": {"x": 0, "y": 0, "z": 0, "w": 0}}}]"#,
        );
        assert!(
            e.starts_with("[0].pose.orientation: expected a unit quaternion"),
            "{e}"
        );
    }

    #[test]
    fn csv_headings() {
        let q = std::f64::consts::FRAC_PI_2;
        assert_eq!(yaws("x,y,yaw\n1,2,0.5\n3,4,-1\n"), Some(vec![0.5, -1.0]));
        assert_eq!(
            yaws("t,x,y,Theta\n0,1,2,0.5\n1,3,4,-1\n"),
            Some(vec![0.5, -1.0])
        );
        assert_eq!(yaws("x,y,pose.yaw\n1,2,0.5\n"), Some(vec![0.5]));
        assert!(close(
            &yaws("x,y,yaw_deg\n1,2,90\n3,4,-180\n").unwrap(),
            &[q, -std::f64::consts::PI]
        ));
        assert!(close(
            &yaws("x;y;heading_deg\n1;2;22,5\n3;4;90\n").unwrap(),
            &[q / 4.0, q]
        ));
        // `yaw` before `yaw_deg` when a file has both.
        assert_eq!(yaws("yaw_deg,x,y,yaw\n90,1,2,0.5\n").unwrap(), vec![0.5]);
        assert_eq!(
            err("x,y,yaw\n1,2,0.5\n3,4,\n5,6,1\n"),
            "line 3, column 5: yaw: no heading, but line 2 has one (give a heading for every \
             point or for none)"
        );
        assert_eq!(
            err("x,y,yaw_deg\n1,2,\n3,4,90\n"),
            "line 2, column 5: yaw_deg: no heading, but line 3 has one (give a heading for \
             every point or for none)"
        );
        assert_eq!(
            err("x,y,yaw\n1,2,0.5\n3,4,east\n"),
            "line 3, column 5: yaw: expected a number, got \"east\""
        );
        assert_eq!(
            err("x,y,yaw\n1,2,NaN\n"),
            "line 2, column 5: yaw: expected a finite heading, got \"NaN\""
        );
        // Other columns are still ignored, numbers or not.
        assert_eq!(yaws("x,y,yaw,note\n1,2,0.5,start\n").unwrap(), vec![0.5]);
    }

    #[test]
    fn ompl_headings() {
        let p = parse_path("1 2 0.0\n3.5 4 1.57\n\n", PathFormat::Auto).unwrap();
        assert_eq!(p.format, PathFormat::Ompl);
        assert_eq!(p.yaws, Some(vec![0.0, 1.57]));
        // More numbers than x y yaw: the third is still the heading.
        assert_eq!(yaws("1 2 -3 7 8\n3 4 3 7 8\n"), Some(vec![-3.0, 3.0]));
        assert_eq!(
            err("1 2 0\n3 4 inf\n"),
            "line 2, column 5: yaw: expected a finite heading, got \"inf\""
        );
        // A line with fewer numbers is the field count's error, as before.
        assert_eq!(
            err("1 2 0\n3 4\n"),
            "line 2, column 4: 2 fields, the first row has 3"
        );
    }

    #[test]
    fn nav2_quaternions_give_headings() {
        let thetas = [0.0, 0.3, 1.0, 2.5, -2.0, std::f64::consts::PI, -1.2];
        let poses: Vec<_> = thetas
            .iter()
            .enumerate()
            .map(|(i, &t)| {
                let h: f64 = t / 2.0;
                ([i as f64, 0.0], Some([0.0, 0.0, h.sin(), h.cos()]))
            })
            .collect();
        let got = yaws(&nav2(&poses)).unwrap();
        for (g, t) in got.iter().zip(thetas) {
            // pi and -pi are one heading.
            assert!(
                crate::world::motion::wrap(g - t).abs() < 1e-12,
                "{g} for {t}"
            );
        }
        // The identity, as a planner that fills no orientation prints it: heading 0.
        let id = nav2(&[([1.0, 2.0], Some([0.0, 0.0, 0.0, 1.0])); 2]);
        assert_eq!(yaws(&id), Some(vec![0.0, 0.0]));
        // -q is the same rotation; one off norm 1 by less than 1e-3 (digits cut) is normalised.
        let h: f64 = 0.35;
        let q = nav2(&[
            ([0.0, 0.0], Some([0.0, 0.0, -h.sin(), -h.cos()])),
            ([1.0, 0.0], Some([0.0, 0.0, 0.707, 0.707])),
        ]);
        assert!(close(
            &yaws(&q).unwrap(),
            &[0.7, std::f64::consts::FRAC_PI_2]
        ));
        // Flow style, and a message after the first `---` is not read.
        let flow = "---\nposes:\n  - pose: {position: {x: 1, y: 2}, orientation: {z: 1.0, w: 0.0}}\n---\nposes: []\n";
        assert!(close(&yaws(flow).unwrap(), &[std::f64::consts::PI]));
        // Roll and pitch do not change the yaw of Z-Y-X angles: (yaw 0.5, roll 0.4).
        let (cy, sy, cr, sr) = (0.25f64.cos(), 0.25f64.sin(), 0.2f64.cos(), 0.2f64.sin());
        let tilted = nav2(&[([0.0, 0.0], Some([sr * cy, sr * sy, cr * sy, cr * cy]))]);
        assert!(close(&yaws(&tilted).unwrap(), &[0.5]));
    }

    #[test]
    fn bad_nav2_orientations_say_where() {
        // The second pose's `orientation:` is on line 7 + 15 + 10 = 32 (see `nav2`).
        let zero = nav2(&[
            ([0.0, 0.0], Some([0.0, 0.0, 0.0, 1.0])),
            ([1.0, 0.0], Some([0.0, 0.0, 0.0, 0.0])),
        ]);
        assert_eq!(
            err(&zero),
            "line 32, column 5: poses[1].pose.orientation: expected a unit quaternion (x, y, \
             z, w), got all zeros, which is no rotation"
        );
        let long = nav2(&[([0.0, 0.0], Some([0.0, 0.0, 0.5, 1.0]))]);
        assert_eq!(
            err(&long),
            "line 17, column 5: poses[0].pose.orientation: expected a unit quaternion (x, y, \
             z, w), got (0, 0, 0.5, 1) of norm 1.118033988749895"
        );
        // YAML's `.nan` is a number, but no heading.
        let nan = nav2(&[([0.0, 0.0], Some([0.0, 0.0, 0.0, 1.0]))])
            .replace("z: 0.0\n      w", "z: .nan\n      w");
        assert!(
            err(&nan).ends_with("got (0, 0, NaN, 1) of norm NaN"),
            "{}",
            err(&nan)
        );
        // Orientation in some poses and not others: the first without, at its `pose:`.
        let mixed = nav2(&[
            ([0.0, 0.0], Some([0.0, 0.0, 0.0, 1.0])),
            ([1.0, 0.0], None),
            ([2.0, 0.0], Some([0.0, 0.0, 0.0, 1.0])),
        ]);
        assert_eq!(
            err(&mixed),
            "line 27, column 3: poses[1].pose: no orientation, but poses[0] has one (give a \
             heading for every point or for none)"
        );
        let mixed = nav2(&[([0.0, 0.0], None), ([1.0, 0.0], Some([0.0, 0.0, 0.0, 1.0]))]);
        assert_eq!(
            err(&mixed),
            "line 12, column 3: poses[0].pose: no orientation, but poses[1] has one (give a \
             heading for every point or for none)"
        );
        // Lines count from the file's start when messages before it are skipped.
        let later = format!("---\n{}", long);
        assert!(
            err(&later).starts_with("line 18, column 5:"),
            "{}",
            err(&later)
        );
    }
}
