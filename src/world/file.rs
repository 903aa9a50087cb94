//! The TOML world file: parsing and validation into a [`WorldSpec`].
//!
//! The keys are a contract (issue #2). Every problem is reported with the file, the obstacle
//! (index and name), the field, and the line and column of the offending value.

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::{
    Knowledge, Motion, MoverMode, MoverSpec, Obstacle, RobotSpec, SensorSpec, Shape, WorldSpec,
};
use crate::error::{Error, Location, Result, location_of};
use crate::math::Vec2;

/// Grids above this many cells are refused: at about 48 bytes a cell (clearance, pheromone for
/// eight directions, distance field, bookkeeping) this is a little over 1 GiB.
pub const MAX_CELLS: u64 = 25_000_000;

/// Bytes a planning cell costs at most (see [`MAX_CELLS`]).
pub(crate) const BYTES_PER_CELL: u64 = 48;

/// Refuse a grid of more than [`MAX_CELLS`] cells, saying how large it would be. In f64:
/// integer products of huge column counts would wrap.
pub(crate) fn check_grid_size(
    width: f64,
    height: f64,
    cell: f64,
) -> std::result::Result<(), String> {
    let cols = (width / cell).ceil();
    let rows = (height / cell).ceil();
    let cells = cols * rows;
    if cells <= MAX_CELLS as f64 {
        return Ok(());
    }
    let gib = cells * BYTES_PER_CELL as f64 / (1u64 << 30) as f64;
    let n = |x: f64| {
        if x < 1e15 {
            format!("{x}")
        } else {
            format!("{x:.3e}")
        }
    };
    Err(format!(
        "a {} x {} grid ({} cells, about {} GiB) is too large; the limit is {MAX_CELLS} \
         cells: use a larger cell",
        n(cols),
        n(rows),
        n(cells),
        if gib < 1e6 {
            format!("{gib:.1}")
        } else {
            format!("{gib:.1e}")
        }
    ))
}

/// Largest length or coordinate a world file may hold. Everything is `f64` inside (rapier's
/// and parry's precision): beyond this a cell of a few units can no longer be told apart.
pub const MAX_LENGTH: f64 = 1e7;

/// Most beams a `[robot.sensor]` may have (issue #41: 100,000 took minutes to simulate; a
/// 2D lidar has a few hundred to a few thousand).
pub const MAX_BEAMS: usize = 4096;

/// Most movers a world or scenario may hold (issue #41: 5,000 took over five minutes).
pub const MAX_MOVERS: usize = 1000;

/// A point `[x, y]`: exactly two numbers (a third would otherwise be dropped silently).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Xy(pub [f64; 2]);

impl<'de> Deserialize<'de> for Xy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        match v[..] {
            [x, y] => Ok(Xy([x, y])),
            _ => Err(serde::de::Error::custom(format!(
                "expected a point [x, y] of 2 numbers, got {} numbers",
                v.len()
            ))),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWorld {
    name: Option<String>,
    description: Option<String>,
    units: Option<Spanned<String>>,
    width: Spanned<f64>,
    height: Spanned<f64>,
    cell: Spanned<f64>,
    start: Spanned<Xy>,
    goal: Spanned<Xy>,
    robot: Option<RawRobot>,
    #[serde(default)]
    obstacles: Vec<Spanned<RawObstacle>>,
    #[serde(default)]
    unmapped: Vec<Spanned<RawObstacle>>,
    #[serde(default)]
    movers: Vec<Spanned<RawMover>>,
}

/// A `[robot.sensor]` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSensor {
    range: Spanned<f64>,
    fov_deg: Option<Spanned<f64>>,
    beams: Option<Spanned<i64>>,
    rate_hz: Option<Spanned<f64>>,
    knowledge: Option<Spanned<String>>,
}

/// A `[[movers]]` entry: an obstacle's shape keys and how it moves.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMover {
    shape: Spanned<String>,
    name: Option<String>,
    points: Option<Spanned<Vec<Xy>>>,
    center: Option<Spanned<Xy>>,
    size: Option<Spanned<Xy>>,
    angle_deg: Option<Spanned<f64>>,
    radius: Option<Spanned<f64>>,
    waypoints: Option<Spanned<Vec<Xy>>>,
    speed: Option<Spanned<f64>>,
    times: Option<Spanned<Vec<f64>>>,
    mode: Option<Spanned<String>>,
    velocity: Option<Spanned<Xy>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRobot {
    radius: Option<Spanned<f64>>,
    safety: Option<Spanned<f64>>,
    wheel_base: Option<Spanned<f64>>,
    max_wheel_speed: Option<Spanned<f64>>,
    max_wheel_accel: Option<Spanned<f64>>,
    start_heading_deg: Option<Spanned<f64>>,
    sensor: Option<Spanned<RawSensor>>,
    footprint: Option<Spanned<RawFootprint>>,
    footprint_padding: Option<Spanned<f64>>,
    goal_heading_deg: Option<Spanned<f64>>,
    drive: Option<Spanned<String>>,
    axle_distance: Option<Spanned<f64>>,
    max_steer_deg: Option<Spanned<f64>>,
    min_turning_radius: Option<Spanned<f64>>,
    steer_rate_deg: Option<Spanned<f64>>,
    max_speed: Option<Spanned<f64>>,
    max_accel: Option<Spanned<f64>>,
    reverse: Option<Spanned<bool>>,
    steer_axle: Option<Spanned<String>>,
    max_lateral_speed: Option<Spanned<f64>>,
    max_turn_rate_deg: Option<Spanned<f64>>,
}

/// `footprint = [[x, y], ...]`, or Nav2's string form `"[[x, y], ...]"`.
#[derive(Deserialize)]
#[serde(untagged)]
pub(crate) enum RawFootprint {
    Points(Vec<Xy>),
    Text(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    shape: Spanned<String>,
    name: Option<String>,
    points: Option<Spanned<Vec<Xy>>>,
    center: Option<Spanned<Xy>>,
    size: Option<Spanned<Xy>>,
    angle_deg: Option<Spanned<f64>>,
    radius: Option<Spanned<f64>>,
}

/// Spans of values that can only be checked once the world is built (start and goal against
/// the grown obstacles), so that those errors can point into the file as well.
#[derive(Debug, Clone, Default)]
pub struct SourceSpans {
    /// Line and column of the `start` value.
    pub start: Option<Location>,
    /// Line and column of the `goal` value.
    pub goal: Option<Location>,
}

pub(crate) struct Ctx<'a> {
    pub src: &'a str,
    pub file: Option<&'a Path>,
}

impl Ctx<'_> {
    pub(crate) fn err(&self, span: std::ops::Range<usize>, what: impl Into<String>) -> Error {
        Error::Input {
            file: self.file.map(Path::to_path_buf),
            location: Some(location_of(self.src, span.start)),
            what: what.into(),
        }
    }

    pub(crate) fn finite_pos(&self, v: &Spanned<f64>, field: &str) -> Result<f64> {
        let x = *v.get_ref();
        if !x.is_finite() || x <= 0.0 || x > MAX_LENGTH {
            return Err(self.err(
                v.span(),
                format!(
                    "{field}: must be a finite number > 0 and at most {MAX_LENGTH:e}, got {}",
                    num(x)
                ),
            ));
        }
        Ok(x)
    }

    pub(crate) fn finite_nonneg(&self, v: &Spanned<f64>, field: &str) -> Result<f64> {
        let x = *v.get_ref();
        if !x.is_finite() || !(0.0..=MAX_LENGTH).contains(&x) {
            return Err(self.err(
                v.span(),
                format!(
                    "{field}: must be a finite number >= 0 and at most {MAX_LENGTH:e}, got {}",
                    num(x)
                ),
            ));
        }
        Ok(x)
    }

    pub(crate) fn point(&self, v: &Spanned<Xy>, field: &str) -> Result<Vec2> {
        let Xy([x, y]) = *v.get_ref();
        if !coordinate_ok(x) || !coordinate_ok(y) {
            return Err(self.err(
                v.span(),
                format!(
                    "{field}: coordinates must be finite and within +-{MAX_LENGTH:e}, got [{}, {}]",
                    num(x),
                    num(y)
                ),
            ));
        }
        Ok(Vec2::new(x, y))
    }
}

/// A number as a message shows it: huge ones in exponent form.
fn num(x: f64) -> String {
    if x.is_finite() && x.abs() >= 1e9 {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn coordinate_ok(x: f64) -> bool {
    x.is_finite() && x.abs() <= MAX_LENGTH
}

/// A TOML or schema error (unknown key, wrong type, missing field) as an input error that
/// also names the array-of-tables entry it sits in (`obstacles[2] ("wall")`, `events[0]`) and
/// the key on its line, which the parser's own message may leave out.
pub(crate) fn toml_error(src: &str, file: Option<&Path>, e: &toml::de::Error) -> Error {
    // serde's type names mean nothing to a robotics user: say what kind of value it wants.
    let message = e
        .message()
        .trim()
        .replace("expected f64", "expected a number")
        .replace("expected f64", "expected a number")
        .replace("expected i64", "expected a whole number")
        .replace("expected u64", "expected a whole number >= 0")
        .replace("expected usize", "expected a whole number >= 0");
    let Some(span) = e.span() else {
        return Error::Input {
            file: file.map(Path::to_path_buf),
            location: None,
            what: message,
        };
    };
    let at = span.start.min(src.len());
    let mut context = Vec::new();
    let before = &src[..at];
    // The last table header at or before the error (`[[obstacles]]` as the n-th of its kind,
    // or `[robot]`), skipping multi-line strings and the lines of multi-line arrays.
    let mut header: Option<(&str, Option<usize>, usize)> = None; // (table, index, line end)
    let mut counts: Vec<(&str, usize)> = Vec::new();
    let mut offset = 0;
    let mut in_string: Option<&str> = None;
    for line in src.split_inclusive('\n') {
        if offset > at {
            break;
        }
        let end = offset + line.len();
        offset = end;
        if let Some(delim) = in_string {
            if line.contains(delim) {
                in_string = None;
            }
            continue;
        }
        if let Some((name, array)) = table_header(line) {
            let index = array.then(|| match counts.iter_mut().find(|(k, _)| *k == name) {
                Some((_, n)) => {
                    *n += 1;
                    *n
                }
                None => {
                    counts.push((name, 0));
                    0
                }
            });
            header = Some((name, index, end));
            continue;
        }
        for delim in ["\"\"\"", "'''"] {
            if line.matches(delim).count() % 2 == 1 {
                in_string = Some(delim);
            }
        }
    }
    if let Some((table, index, body_start)) = header {
        // The entry's own `name = "..."`, if it has one, before the next header.
        let name = src[body_start.min(src.len())..]
            .split_inclusive('\n')
            .take_while(|l| table_header(l).is_none())
            .find_map(|l| {
                let (k, v) = l.split_once('=')?;
                if k.trim() != "name" {
                    return None;
                }
                let v = v.trim_start();
                let quote = v.chars().next().filter(|c| *c == '"' || *c == '\'')?;
                v[1..].split(quote).next().map(str::to_string)
            });
        context.push(match (index, name) {
            (None, _) => table.to_string(),
            (Some(i), Some(n)) => format!("{table}[{i}] (\"{n}\")"),
            (Some(i), None) => format!("{table}[{i}]"),
        });
    }
    // The key on the error's line, unless the message names it already.
    let line = before.rsplit('\n').next().unwrap_or("");
    let rest_of_line = src[at..].split('\n').next().unwrap_or("");
    let whole = format!("{line}{rest_of_line}");
    if let Some((key, _)) = whole.split_once('=') {
        let key = key.trim();
        if !key.is_empty() && !key.starts_with('[') && !message.contains(&format!("`{key}`")) {
            context.push(key.to_string());
        }
    }
    context.push(message);
    Error::Input {
        file: file.map(Path::to_path_buf),
        location: Some(location_of(src, at)),
        what: context.join(": "),
    }
}

/// A table header line, `[name]` or `[[name]]` (with an optional comment after it), as the
/// name and whether it is an array of tables. Array values that span lines (`[20, 20],`)
/// are not headers: a header names a key, which starts with a letter, `_` or a quote.
fn table_header(line: &str) -> Option<(&str, bool)> {
    let t = line.trim();
    let (array, rest) = match t.strip_prefix("[[") {
        Some(r) => (true, r),
        None => (false, t.strip_prefix('[')?),
    };
    let close = if array { "]]" } else { "]" };
    let (name, after) = rest.split_once(close)?;
    let after = after.trim();
    if !(after.is_empty() || after.starts_with('#')) {
        return None;
    }
    let name = name.trim();
    let first = name.chars().next()?;
    let key_like = (first.is_alphabetic() || first == '_' || first == '"' || first == '\'')
        && name
            .chars()
            .all(|c| c.is_alphanumeric() || "_-.\"' ".contains(c));
    key_like.then_some((name, array))
}

/// Parse and validate a world file's text. `file` is used in error messages only.
pub fn parse_world(src: &str, file: Option<&Path>) -> Result<(WorldSpec, SourceSpans)> {
    let ctx = Ctx { src, file };
    let raw: RawWorld = toml::from_str(src).map_err(|e| toml_error(src, file, &e))?;

    let width = ctx.finite_pos(&raw.width, "width")?;
    let height = ctx.finite_pos(&raw.height, "height")?;
    let cell = ctx.finite_pos(&raw.cell, "cell")?;
    if let Err(why) = check_grid_size(width, height, cell) {
        return Err(ctx.err(raw.cell.span(), format!("cell: {why}")));
    }

    let start = ctx.point(&raw.start, "start")?;
    let goal = ctx.point(&raw.goal, "goal")?;
    for (p, v, field) in [(start, &raw.start, "start"), (goal, &raw.goal, "goal")] {
        if p.x < 0.0 || p.y < 0.0 || p.x > width || p.y > height {
            return Err(ctx.err(
                v.span(),
                format!(
                    "{field}: [{}, {}] is outside the world [0, {width}] x [0, {height}]",
                    p.x, p.y
                ),
            ));
        }
    }

    let mut robot = RobotSpec::default();
    if let Some(r) = &raw.robot {
        robot_into(&ctx, r, &mut robot)?;
    }

    let mut obstacles = Vec::with_capacity(raw.obstacles.len() + raw.unmapped.len());
    for (i, o) in raw.obstacles.iter().enumerate() {
        obstacles.push(obstacle(&ctx, &who(i, o.get_ref()), o)?);
    }
    let (unmapped, movers) = dynamic_into(&ctx, &raw.unmapped, &raw.movers, &mut obstacles)?;

    let name = raw.name.unwrap_or_else(|| {
        file.and_then(|f| f.file_stem())
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "world".to_string())
    });
    let units = match raw.units {
        None => None,
        Some(u) => {
            let at = Some(location_of(src, u.span().start));
            let u = u.into_inner();
            let ok = !u.is_empty()
                && u.chars().count() <= 16
                && u.chars()
                    .all(|c| c.is_alphanumeric() || "/^_.µ°".contains(c));
            if !ok {
                return Err(Error::Input {
                    file: file.map(Path::to_path_buf),
                    location: at,
                    what: format!(
                        "units: expected a unit such as \"m\" (1 to 16 letters or digits), got {u:?}"
                    ),
                });
            }
            Some(u)
        }
    };
    let spec = WorldSpec {
        name,
        description: raw.description,
        width,
        height,
        cell,
        start,
        goal,
        robot,
        obstacles,
        unmapped,
        movers,
        units,
    };
    let spans = SourceSpans {
        start: Some(location_of(src, raw.start.span().start)),
        goal: Some(location_of(src, raw.goal.span().start)),
    };
    Ok((spec, spans))
}

/// `obstacles[i] ("name")`, how messages name an obstacle of a world file.
pub(crate) fn who(i: usize, raw: &RawObstacle) -> String {
    match &raw.name {
        Some(n) => format!("obstacles[{i}] (\"{n}\")"),
        None => format!("obstacles[{i}]"),
    }
}

/// Apply a `[robot]` table's keys onto `robot`.
pub(crate) fn robot_into(ctx: &Ctx, r: &RawRobot, robot: &mut RobotSpec) -> Result<()> {
    if let Some(v) = &r.radius {
        robot.radius = ctx.finite_nonneg(v, "robot.radius")?;
    }
    if let Some(v) = &r.safety {
        robot.safety = ctx.finite_nonneg(v, "robot.safety")?;
    }
    if let Some(v) = &r.wheel_base {
        robot.wheel_base = Some(ctx.finite_pos(v, "robot.wheel_base")?);
    }
    if let Some(v) = &r.max_wheel_speed {
        robot.max_wheel_speed = Some(ctx.finite_pos(v, "robot.max_wheel_speed")?);
    }
    if let Some(v) = &r.max_wheel_accel {
        robot.max_wheel_accel = Some(ctx.finite_pos(v, "robot.max_wheel_accel")?);
    }
    if let Some(v) = &r.start_heading_deg {
        let x = *v.get_ref();
        if !x.is_finite() {
            return Err(ctx.err(v.span(), "robot.start_heading_deg: must be finite"));
        }
        robot.start_heading_deg = Some(x);
    }
    if let Some(v) = &r.goal_heading_deg {
        let x = *v.get_ref();
        if !x.is_finite() {
            return Err(ctx.err(v.span(), "robot.goal_heading_deg: must be finite"));
        }
        robot.goal_heading_deg = Some(x);
    }
    if let Some(sn) = &r.sensor {
        robot.sensor = Some(sensor(ctx, sn)?);
    }
    footprint_into(ctx, r, robot)?;
    drive_into(ctx, r, robot)
}

/// `drive` and the keys of each drive (issue #36), applied by [`super::DriveKeys::apply`]
/// (the settings' `[robot]` reads them the same way); its errors point at the key's value.
fn drive_into(ctx: &Ctx, r: &RawRobot, robot: &mut RobotSpec) -> Result<()> {
    use super::{DriveKeys, DriveKind, SteerAxle};
    use crate::named::Named;
    let named = |v: &Spanned<String>, key: &str, values: &[(&'static str, bool)]| -> Result<()> {
        if values.iter().any(|(n, _)| *n == v.get_ref().as_str()) {
            return Ok(());
        }
        let list: Vec<String> = values.iter().map(|(n, _)| format!("\"{n}\"")).collect();
        Err(ctx.err(
            v.span(),
            format!(
                "robot.{key}: unknown value \"{}\", expected one of {}",
                v.get_ref(),
                list.join(", ")
            ),
        ))
    };
    let kinds: Vec<(&'static str, bool)> = DriveKind::VALUES.iter().map(|v| (v.1, true)).collect();
    let axles: Vec<(&'static str, bool)> = SteerAxle::VALUES.iter().map(|v| (v.1, true)).collect();
    if let Some(v) = &r.drive {
        named(v, "drive", &kinds)?;
    }
    if let Some(v) = &r.steer_axle {
        named(v, "steer_axle", &axles)?;
    }
    let num = |v: &Option<Spanned<f64>>| v.as_ref().map(|v| *v.get_ref());
    let keys = DriveKeys {
        drive: r
            .drive
            .as_ref()
            .and_then(|v| DriveKind::from_name(v.get_ref())),
        axle_distance: num(&r.axle_distance),
        max_steer_deg: num(&r.max_steer_deg),
        min_turning_radius: num(&r.min_turning_radius),
        steer_rate_deg: num(&r.steer_rate_deg),
        max_speed: num(&r.max_speed),
        max_accel: num(&r.max_accel),
        reverse: r.reverse.as_ref().map(|v| *v.get_ref()),
        steer_axle: r
            .steer_axle
            .as_ref()
            .and_then(|v| SteerAxle::from_name(v.get_ref())),
        max_lateral_speed: num(&r.max_lateral_speed),
        max_turn_rate_deg: num(&r.max_turn_rate_deg),
        // Read (with their positions) by `robot_into`.
        start_heading_deg: None,
        goal_heading_deg: None,
    };
    let scale = robot.scale(0.0);
    keys.apply(&mut robot.drive, scale).map_err(|e| {
        let span = match e.key {
            "axle_distance" => r.axle_distance.as_ref().map(|v| v.span()),
            "max_steer_deg" => r.max_steer_deg.as_ref().map(|v| v.span()),
            "min_turning_radius" => r.min_turning_radius.as_ref().map(|v| v.span()),
            "steer_rate_deg" => r.steer_rate_deg.as_ref().map(|v| v.span()),
            "max_speed" => r.max_speed.as_ref().map(|v| v.span()),
            "max_accel" => r.max_accel.as_ref().map(|v| v.span()),
            "reverse" => r.reverse.as_ref().map(|v| v.span()),
            "steer_axle" => r.steer_axle.as_ref().map(|v| v.span()),
            "max_lateral_speed" => r.max_lateral_speed.as_ref().map(|v| v.span()),
            "max_turn_rate_deg" => r.max_turn_rate_deg.as_ref().map(|v| v.span()),
            _ => None,
        }
        .or(r.drive.as_ref().map(|v| v.span()))
        .unwrap_or(0..0);
        ctx.err(span, format!("robot.{}: {}", e.key, e.what))
    })
}

/// `footprint` and `footprint_padding` (issue #35): a footprint replaces the disc (its
/// radius becomes the disc round it); giving `radius` too is refused, as is a padding
/// without a footprint.
fn footprint_into(ctx: &Ctx, r: &RawRobot, robot: &mut RobotSpec) -> Result<()> {
    let padding = match &r.footprint_padding {
        Some(v) => ctx.finite_nonneg(v, "robot.footprint_padding")?,
        None => 0.0,
    };
    let Some(f) = &r.footprint else {
        if let Some(v) = &r.footprint_padding {
            return Err(ctx.err(
                v.span(),
                "robot.footprint_padding: pads a footprint; give `footprint = [[x, y], ...]` \
                 too (or grow `radius`)",
            ));
        }
        if r.radius.is_some() {
            robot.footprint = None;
        }
        return Ok(());
    };
    if r.radius.is_some() {
        return Err(ctx.err(
            f.span(),
            "robot.footprint: give either `radius` (a round robot) or `footprint`, not both",
        ));
    }
    let points = match f.get_ref() {
        RawFootprint::Points(p) => p.iter().map(|&Xy([x, y])| Vec2::new(x, y)).collect(),
        RawFootprint::Text(t) => super::parse_points(t)
            .map_err(|why| ctx.err(f.span(), format!("robot.footprint: {why}")))?,
    };
    let fp = super::Footprint::polygon(&points, padding)
        .map_err(|why| ctx.err(f.span(), format!("robot.footprint: {why}")))?;
    *robot = std::mem::take(robot).with_footprint(fp);
    Ok(())
}

/// `[[unmapped]]` (appended to `obstacles`; their indices returned) and `[[movers]]`.
pub(crate) fn dynamic_into(
    ctx: &Ctx,
    unmapped: &[Spanned<RawObstacle>],
    movers: &[Spanned<RawMover>],
    obstacles: &mut Vec<Obstacle>,
) -> Result<(Vec<usize>, Vec<MoverSpec>)> {
    let mut idx = Vec::with_capacity(unmapped.len());
    for (i, o) in unmapped.iter().enumerate() {
        let who = match &o.get_ref().name {
            Some(n) => format!("unmapped[{i}] (\"{n}\")"),
            None => format!("unmapped[{i}]"),
        };
        idx.push(obstacles.len());
        obstacles.push(obstacle(ctx, &who, o)?);
    }
    if movers.len() > MAX_MOVERS {
        return Err(ctx.err(
            movers[MAX_MOVERS].span(),
            format!(
                "movers: at most {MAX_MOVERS} (each is a body rapier steps and the sensor \
                 sees), got {}",
                movers.len()
            ),
        ));
    }
    let movers = movers
        .iter()
        .enumerate()
        .map(|(i, m)| mover(ctx, i, m))
        .collect::<Result<Vec<_>>>()?;
    Ok((idx, movers))
}

/// The `[[movers]]` entry `m`, the `i`th: its shape read as an obstacle's, then its motion
/// ([`motion`]); errors name it (`movers[2] ("cart")`) and point at the key at fault.
fn mover(ctx: &Ctx, i: usize, m: &Spanned<RawMover>) -> Result<MoverSpec> {
    let r = m.get_ref();
    let who = match &r.name {
        Some(n) => format!("movers[{i}] (\"{n}\")"),
        None => format!("movers[{i}]"),
    };
    let as_obstacle = Spanned::new(
        m.span(),
        RawObstacle {
            shape: r.shape.clone(),
            name: r.name.clone(),
            points: r.points.clone(),
            center: r.center.clone(),
            size: r.size.clone(),
            angle_deg: r.angle_deg.clone(),
            radius: r.radius.clone(),
        },
    );
    let shape = obstacle(ctx, &who, &as_obstacle)?.shape;
    Ok(MoverSpec {
        name: r.name.clone(),
        shape,
        motion: motion(ctx, &who, m)?,
    })
}

/// How the mover `m` (named `who` in errors) moves: a constant `velocity`, or `waypoints`
/// ([`waypoint_motion`]), exactly one of the two.
fn motion(ctx: &Ctx, who: &str, m: &Spanned<RawMover>) -> Result<Motion> {
    let r = m.get_ref();
    match (&r.waypoints, &r.velocity) {
        (Some(_), Some(v)) => Err(ctx.err(
            v.span(),
            format!("{who}: velocity: give either waypoints or velocity, not both"),
        )),
        (None, Some(v)) => Ok(Motion::Velocity(ctx.point(v, &format!("{who}: velocity"))?)),
        (None, None) => Err(ctx.err(
            m.span(),
            format!("{who}: waypoints: missing (or a velocity = [vx, vy])"),
        )),
        (Some(w), None) => waypoint_motion(ctx, who, r, w),
    }
}

/// A motion through the waypoints `w`: at the given `times` (one per waypoint), or at
/// `speed` in a `mode` (back and forth by default), exactly one of `times` and `speed`.
fn waypoint_motion(ctx: &Ctx, who: &str, r: &RawMover, w: &Spanned<Vec<Xy>>) -> Result<Motion> {
    let pts = waypoints(ctx, who, w)?;
    match (&r.speed, &r.times) {
        (Some(_), Some(t)) => Err(ctx.err(
            t.span(),
            format!("{who}: times: give either speed or times, not both"),
        )),
        (None, Some(t)) => {
            let times: Vec<f64> = t.get_ref().to_vec();
            if times.len() != pts.len()
                || !times.iter().all(|x| x.is_finite())
                || times.windows(2).any(|p| p[1] < p[0])
            {
                return Err(ctx.err(
                    t.span(),
                    format!(
                        "{who}: times: one finite, non-decreasing time per waypoint \
                         ({} waypoints, {} times)",
                        pts.len(),
                        times.len()
                    ),
                ));
            }
            Ok(Motion::Timed { points: pts, times })
        }
        (Some(v), None) => Ok(Motion::Waypoints {
            points: pts,
            speed: ctx.finite_pos(v, &format!("{who}: speed"))?,
            mode: mover_mode(ctx, who, r)?,
        }),
        (None, None) => Err(ctx.err(
            w.span(),
            format!("{who}: speed: missing (or times = [...])"),
        )),
    }
}

/// The waypoints `w`: at least one, every coordinate finite and within the largest length.
fn waypoints(ctx: &Ctx, who: &str, w: &Spanned<Vec<Xy>>) -> Result<Vec<Vec2>> {
    let pts: Vec<Vec2> = w
        .get_ref()
        .iter()
        .map(|p| Vec2::new(p.0[0], p.0[1]))
        .collect();
    if pts.is_empty()
        || !w
            .get_ref()
            .iter()
            .all(|p| coordinate_ok(p.0[0]) && coordinate_ok(p.0[1]))
    {
        return Err(ctx.err(
            w.span(),
            format!("{who}: waypoints: at least one point [x, y] of finite numbers"),
        ));
    }
    Ok(pts)
}

/// How a mover at a speed goes along its waypoints: `back-and-forth` (the default),
/// `loop` or `once`.
fn mover_mode(ctx: &Ctx, who: &str, r: &RawMover) -> Result<MoverMode> {
    match r.mode.as_ref().map(|m| (m.get_ref().as_str(), m.span())) {
        None | Some(("back-and-forth", _)) => Ok(MoverMode::BackAndForth),
        Some(("loop", _)) => Ok(MoverMode::Loop),
        Some(("once", _)) => Ok(MoverMode::Once),
        Some((other, span)) => Err(ctx.err(
            span,
            format!(
                "{who}: mode: unknown mode \"{other}\", expected \"back-and-forth\", \"loop\" \
                 or \"once\""
            ),
        )),
    }
}

fn sensor(ctx: &Ctx, s: &Spanned<RawSensor>) -> Result<SensorSpec> {
    let r = s.get_ref();
    let range = ctx.finite_pos(&r.range, "robot.sensor.range")?;
    let fov_deg = match &r.fov_deg {
        Some(v) => {
            let x = ctx.finite_pos(v, "robot.sensor.fov_deg")?;
            if x > 360.0 {
                return Err(ctx.err(
                    v.span(),
                    format!("robot.sensor.fov_deg: at most 360, got {x}"),
                ));
            }
            x
        }
        None => 360.0,
    };
    let beams = match &r.beams {
        Some(v) => {
            let n = *v.get_ref();
            if !(1..=MAX_BEAMS as i64).contains(&n) {
                return Err(ctx.err(
                    v.span(),
                    format!("robot.sensor.beams: 1 to {MAX_BEAMS}, got {n}"),
                ));
            }
            n as usize
        }
        None => 360,
    };
    let rate_hz = match &r.rate_hz {
        Some(v) => {
            let x = ctx.finite_pos(v, "robot.sensor.rate_hz")?;
            if x > 1000.0 {
                return Err(ctx.err(
                    v.span(),
                    format!("robot.sensor.rate_hz: at most 1000, got {x}"),
                ));
            }
            x
        }
        None => 10.0,
    };
    let knowledge = match r
        .knowledge
        .as_ref()
        .map(|k| (k.get_ref().as_str(), k.span()))
    {
        None | Some(("global", _)) => Knowledge::Global,
        Some(("sensed", _)) => Knowledge::Sensed,
        Some((other, span)) => {
            return Err(ctx.err(
                span,
                format!(
                    "robot.sensor.knowledge: unknown \"{other}\", expected \"global\" or \"sensed\""
                ),
            ));
        }
    };
    Ok(SensorSpec {
        range,
        fov_deg,
        beams,
        rate_hz,
        knowledge,
    })
}

/// Validate one obstacle table; `who` names it in messages.
pub(crate) fn obstacle(ctx: &Ctx, who: &str, o: &Spanned<RawObstacle>) -> Result<Obstacle> {
    let raw = o.get_ref();
    let shape_name = raw.shape.get_ref().as_str();
    // Which optional fields each shape takes; anything else is a mistake worth reporting.
    let allowed: &[&str] = match shape_name {
        "polygon" => &["points"],
        "rectangle" => &["center", "size", "angle_deg"],
        "circle" => &["center", "radius"],
        other => {
            return Err(ctx.err(
                raw.shape.span(),
                format!(
                    "{who}: shape: unknown shape \"{other}\", expected one of \"polygon\", \
                     \"rectangle\", \"circle\""
                ),
            ));
        }
    };
    let present: [(&str, Option<std::ops::Range<usize>>); 5] = [
        ("points", raw.points.as_ref().map(Spanned::span)),
        ("center", raw.center.as_ref().map(Spanned::span)),
        ("size", raw.size.as_ref().map(Spanned::span)),
        ("angle_deg", raw.angle_deg.as_ref().map(Spanned::span)),
        ("radius", raw.radius.as_ref().map(Spanned::span)),
    ];
    for (field, span) in &present {
        if let Some(span) = span
            && !allowed.contains(field)
        {
            return Err(ctx.err(
                span.clone(),
                format!("{who}: {field}: not a field of shape \"{shape_name}\""),
            ));
        }
    }
    let missing = |field: &str| {
        ctx.err(
            o.span(),
            format!("{who}: {field}: missing, shape \"{shape_name}\" needs it"),
        )
    };
    let shape = match shape_name {
        "polygon" => polygon(ctx, who, raw, &missing)?,
        "rectangle" => rectangle(ctx, who, raw, &missing)?,
        _ => circle(ctx, who, raw, &missing)?,
    };
    Ok(Obstacle {
        name: raw.name.clone(),
        shape,
    })
}

/// `shape = "polygon"`: `points`, a simple polygon that can become a collider.
fn polygon(
    ctx: &Ctx,
    who: &str,
    raw: &RawObstacle,
    missing: &dyn Fn(&str) -> Error,
) -> Result<Shape> {
    let pts = raw.points.as_ref().ok_or_else(|| missing("points"))?;
    if pts
        .get_ref()
        .iter()
        .any(|Xy([x, y])| !coordinate_ok(*x) || !coordinate_ok(*y))
    {
        return Err(ctx.err(
            pts.span(),
            format!("{who}: points: coordinates must be finite and within +-{MAX_LENGTH:e}"),
        ));
    }
    let points: Vec<Vec2> = pts
        .get_ref()
        .iter()
        .map(|&Xy([x, y])| Vec2::new(x, y))
        .collect();
    if let Err(why) = check_simple_polygon(&points) {
        return Err(ctx.err(pts.span(), format!("{who}: points: {why}")));
    }
    let shape = Shape::Polygon { points };
    if super::collider_for(&shape).is_none() {
        return Err(ctx.err(
            pts.span(),
            format!("{who}: points: the polygon is too thin to become a collider (degenerate)"),
        ));
    }
    Ok(shape)
}

/// `shape = "rectangle"`: `center`, `size` (both sides > 0), `angle_deg` (default 0).
fn rectangle(
    ctx: &Ctx,
    who: &str,
    raw: &RawObstacle,
    missing: &dyn Fn(&str) -> Error,
) -> Result<Shape> {
    let center = ctx.point(
        raw.center.as_ref().ok_or_else(|| missing("center"))?,
        &format!("{who}: center"),
    )?;
    let size_v = raw.size.as_ref().ok_or_else(|| missing("size"))?;
    let Xy([w, h]) = *size_v.get_ref();
    let ok = |v: f64| v.is_finite() && v > 0.0 && v <= MAX_LENGTH;
    if !(ok(w) && ok(h)) {
        return Err(ctx.err(
            size_v.span(),
            format!(
                "{who}: size: width and height must be finite, > 0 and at most \
                 {MAX_LENGTH:e}, got [{}, {}]",
                num(w),
                num(h)
            ),
        ));
    }
    let angle_deg = match &raw.angle_deg {
        Some(a) if !a.get_ref().is_finite() => {
            return Err(ctx.err(a.span(), format!("{who}: angle_deg: must be finite")));
        }
        Some(a) => *a.get_ref(),
        None => 0.0,
    };
    Ok(Shape::Rectangle {
        center,
        size: Vec2::new(w, h),
        angle_deg,
    })
}

/// `shape = "circle"`: `center` and `radius` > 0.
fn circle(
    ctx: &Ctx,
    who: &str,
    raw: &RawObstacle,
    missing: &dyn Fn(&str) -> Error,
) -> Result<Shape> {
    let c = raw.center.as_ref().ok_or_else(|| missing("center"))?;
    let center = ctx.point(c, &format!("{who}: center"))?;
    let r = raw.radius.as_ref().ok_or_else(|| missing("radius"))?;
    let radius = ctx.finite_pos(r, &format!("{who}: radius"))?;
    Ok(Shape::Circle { center, radius })
}

/// A polygon must have at least three distinct corners, a non-zero area and no two edges that
/// cross or touch (other than neighbours sharing their corner).
pub fn check_simple_polygon(points: &[Vec2]) -> std::result::Result<(), String> {
    let n = points.len();
    if n < 3 {
        return Err(format!("a polygon needs at least 3 points, got {n}"));
    }
    for i in 0..n {
        let j = (i + 1) % n;
        if points[i].distance(points[j]) <= f64::EPSILON * points[i].length().max(1.0) {
            return Err(format!("points {i} and {j} coincide"));
        }
    }
    // Each edge against the edges near it, through parry's BVH over pieces of the edges no
    // longer than the spacing of n points spread over the polygon's box: two edges that
    // cross have pieces whose boxes meet at the crossing. Whole edges' boxes were not
    // enough: a star outline's long radial edges each met O(n) boxes (a pass over all pairs
    // took most of the load time of a 20,000-vertex outline before).
    use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
    use rapier2d::parry::partitioning::{Bvh, BvhBuildStrategy};
    let scale = points
        .iter()
        .fold(1.0f64, |m, p| m.max(p.abs().max_element()));
    let (lo, hi) = points
        .iter()
        .fold((points[0], points[0]), |(a, b), &p| (a.min(p), b.max(p)));
    let total: f64 = (0..n)
        .map(|i| points[i].distance(points[(i + 1) % n]))
        .sum();
    let size = hi - lo;
    let spacing = ((size.x * size.y).max(0.0) / n as f64).sqrt();
    // At most 32 pieces per edge on average, so memory stays linear.
    let piece = spacing.max(total / (32.0 * n as f64)).max(1e-6);
    let grow = 4.0 * f64::EPSILON * scale;
    let mut boxes: Vec<Aabb> = Vec::new();
    let mut owner: Vec<u32> = Vec::new();
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        let k = ((a.distance(b) / piece).ceil() as usize).max(1);
        for m in 0..k {
            let p = a + (b - a) * (m as f64 / k as f64);
            let q = if m + 1 == k {
                b
            } else {
                a + (b - a) * ((m + 1) as f64 / k as f64)
            };
            // Consecutive pieces share their ends; loosened by a few rounding steps, so that
            // the pieces' boxes cover the edge as computed.
            boxes.push(Aabb::new(p.min(q), p.max(q)).loosened(grow));
            owner.push(i as u32);
        }
    }
    let bvh = Bvh::from_leaves(BvhBuildStrategy::default(), &boxes);
    let mut first: Option<(usize, usize)> = None;
    for (leaf, bx) in boxes.iter().enumerate() {
        let i = owner[leaf] as usize;
        if first.is_some_and(|(fi, _)| fi < i) {
            break;
        }
        let (a, b) = (points[i], points[(i + 1) % n]);
        for other in bvh.intersect_aabb(bx) {
            let j = owner[other as usize] as usize;
            // Each pair once; neighbouring edges share a corner.
            if j <= i || j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            let (c, d) = (points[j], points[(j + 1) % n]);
            if segments_touch(a, b, c, d) && first.is_none_or(|f| (i, j) < f) {
                first = Some((i, j));
            }
        }
    }
    if let Some((i, j)) = first {
        let (a, b) = (points[i], points[(i + 1) % n]);
        let (c, d) = (points[j], points[(j + 1) % n]);
        let pt = |p: Vec2| format!("({}, {})", p.x, p.y);
        return Err(format!(
            "the polygon is self-intersecting: edge {i} ({} -> {}) meets edge {j} ({} -> {})",
            pt(a),
            pt(b),
            pt(c),
            pt(d)
        ));
    }
    let area2: f64 = (0..n)
        .map(|i| points[i].perp_dot(points[(i + 1) % n]))
        .sum::<f64>();
    if area2.abs() <= 1e-9 {
        return Err("the polygon has zero area".to_string());
    }
    Ok(())
}

/// Whether closed segments ab and cd share a point.
fn segments_touch(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let o = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp_dot(r - p);
    let on = |p: Vec2, q: Vec2, r: Vec2| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pair of edges, the check as it was before the BVH.
    fn simple_by_all_pairs(points: &[Vec2]) -> bool {
        let n = points.len();
        for i in 0..n {
            for j in (i + 1)..n {
                if j == i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                let (a, b) = (points[i], points[(i + 1) % n]);
                let (c, d) = (points[j], points[(j + 1) % n]);
                if segments_touch(a, b, c, d) {
                    return false;
                }
            }
        }
        true
    }

    #[test]
    fn the_simplicity_check_agrees_with_all_pairs_on_random_polygons() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
        let (mut simple, mut crossing) = (0, 0);
        for case in 0..3000 {
            let n = rng.random_range(3..40);
            // Random points (mostly self-intersecting), and star outlines (simple), some
            // with long radial edges, on a coarse lattice so that touching ends and
            // collinear overlaps occur too.
            let star = case % 2 == 0;
            let mut angles: Vec<f64> = (0..n)
                .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
                .collect();
            angles.sort_by(f64::total_cmp);
            let pts: Vec<Vec2> = (0..n)
                .map(|k| {
                    if star {
                        let r = rng.random_range(1.0..30.0f64);
                        Vec2::new(50.0 + r * angles[k].cos(), 50.0 + r * angles[k].sin())
                    } else {
                        Vec2::new(
                            rng.random_range(0..20) as f64 * 5.0,
                            rng.random_range(0..20) as f64 * 5.0,
                        )
                    }
                })
                .collect();
            if (0..n).any(|i| pts[i].distance(pts[(i + 1) % n]) == 0.0) {
                continue;
            }
            let want = simple_by_all_pairs(&pts);
            let got = check_simple_polygon(&pts);
            // Zero area is refused after the crossing test: compare the crossing verdict.
            let got_simple = match &got {
                Ok(()) => true,
                Err(e) => !e.contains("self-intersecting"),
            };
            assert_eq!(got_simple, want, "case {case}: {pts:?} -> {got:?}");
            if want { simple += 1 } else { crossing += 1 }
        }
        assert!(
            simple > 500 && crossing > 500,
            "{simple} simple, {crossing} crossing"
        );
    }

    const OK: &str = r#"
name = "t"
width = 100.0
height = 50
cell = 1.0
start = [5.0, 25.0]
goal = [95.0, 25.0]
[robot]
radius = 1.0
safety = 0.5
[[obstacles]]
shape = "circle"
center = [50.0, 25.0]
radius = 10.0
"#;

    fn err(src: &str) -> String {
        parse_world(src, Some(Path::new("w.toml")))
            .map(|_| ())
            .unwrap_err()
            .to_string()
    }

    /// Issue #36: the drives' keys, and each refusal naming the key, its line and column.
    #[test]
    fn drive_keys_are_read_and_each_mistake_is_named_where_it_is() {
        let with = |keys: &str| OK.replace("safety = 0.5\n", &format!("safety = 0.5\n{keys}\n"));
        let (w, _) = parse_world(
            &with("drive = \"ackermann\"\naxle_distance = 1.2\nmin_turning_radius = 3\nreverse = true"),
            None,
        )
        .unwrap();
        let car = w.robot.drive.car().unwrap();
        assert!((car.min_turning_radius() - 3.0).abs() < 1e-12 && car.reverse);
        assert_eq!(car.steer_axle, super::super::SteerAxle::Front);
        // Left out: 2 radii between the axles, 35 degrees of steering.
        let (w, _) = parse_world(&with("drive = \"ackermann\""), None).unwrap();
        let car = w.robot.drive.car().unwrap();
        assert_eq!((car.axle_distance, car.max_steer_deg), (2.0, 35.0));
        let (w, _) = parse_world(&with("drive = \"omni\"\nmax_lateral_speed = 0.5"), None).unwrap();
        assert!(
            matches!(&w.robot.drive, super::super::DriveSpec::Omni(o) if o.max_lateral_speed == Some(0.5))
        );
        let e = err(&with("drive = \"tank\""));
        assert!(
            e.contains("w.toml:11:9") && e.contains("robot.drive") && e.contains("\"ackermann\""),
            "{e}"
        );
        let e = err(&with("axle_distance = 1.0"));
        assert!(
            e.contains("w.toml:11:17") && e.contains("drive = \"ackermann\""),
            "{e}"
        );
        let e = err(&with(
            "drive = \"ackermann\"\nmax_steer_deg = 30\nmin_turning_radius = 2",
        ));
        assert!(e.contains("w.toml:13:22") && e.contains("not both"), "{e}");
        let e = err(&with("drive = \"ackermann\"\nmax_steer_deg = 90"));
        assert!(e.contains("w.toml:12:17") && e.contains("(0, 90)"), "{e}");
        let e = err(&with("drive = \"omni\"\nreverse = true"));
        assert!(
            e.contains("robot.reverse") && e.contains("drive is \"omni\""),
            "{e}"
        );
        let e = err(&with("drive = \"ackermann\"\nsteer_axle = \"middle\""));
        assert!(
            e.contains("robot.steer_axle") && e.contains("\"rear\""),
            "{e}"
        );
        let e = err(&with("drive = \"ackermann\"\nmax_speed = -1"));
        assert!(e.contains("robot.max_speed") && e.contains("> 0"), "{e}");
    }

    #[test]
    fn parses_a_valid_world() {
        let (w, spans) = parse_world(OK, None).unwrap();
        assert_eq!(w.width, 100.0);
        assert_eq!(w.height, 50.0);
        assert_eq!(w.robot.radius, 1.0);
        assert_eq!(w.obstacles.len(), 1);
        assert_eq!(spans.start.unwrap().line, 6);
    }

    #[test]
    fn unknown_key_is_reported_with_position() {
        let e = err(&OK.replace("cell = 1.0", "cell = 1.0\ncel = 2"));
        assert!(e.starts_with("w.toml:6:1: "), "{e}");
        assert!(e.contains("cel"), "{e}");
    }

    #[test]
    fn unknown_shape_names_obstacle_and_field() {
        let e = err(&OK.replace("\"circle\"", "\"hexagon\""));
        assert!(e.contains("obstacles[0]"), "{e}");
        assert!(e.contains("shape: unknown shape \"hexagon\""), "{e}");
        assert!(e.starts_with("w.toml:12:9: "), "{e}");
    }

    #[test]
    fn negative_radius_and_bad_cell_are_refused() {
        let e = err(&OK.replace("radius = 10.0", "radius = -10.0"));
        assert!(e.contains("obstacles[0]: radius"), "{e}");
        let e = err(&OK.replace("cell = 1.0", "cell = 0.0"));
        assert!(e.contains("cell: must be a finite number > 0"), "{e}");
        let e = err(&OK.replace("width = 100.0", "width = inf"));
        assert!(e.contains("width"), "{e}");
    }

    #[test]
    fn start_outside_world_is_refused() {
        let e = err(&OK.replace("start = [5.0, 25.0]", "start = [500.0, 25.0]"));
        assert!(e.contains("start: [500, 25] is outside"), "{e}");
    }

    #[test]
    fn huge_grid_is_refused_with_its_size() {
        let e = err(&OK.replace("cell = 1.0", "cell = 0.0001"));
        assert!(e.contains("too large"), "{e}");
        assert!(e.contains("GiB"), "{e}");
    }

    #[test]
    fn polygons_are_checked() {
        assert!(check_simple_polygon(&[Vec2::ZERO, Vec2::X]).is_err());
        // A bow tie crosses itself.
        let bow = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        let e = check_simple_polygon(&bow).unwrap_err();
        assert!(e.contains("self-intersecting"), "{e}");
        // Points as a person writes them, not as Rust debug-prints them.
        assert!(
            e.contains("edge 0 ((0, 0) -> (1, 1))") && !e.contains("Vec2"),
            "{e}"
        );
        // A non-convex L shape, either winding, is fine.
        let mut l = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        assert!(check_simple_polygon(&l).is_ok());
        l.reverse();
        assert!(check_simple_polygon(&l).is_ok());
    }

    #[test]
    fn wrong_field_for_shape_is_named() {
        let e = err(&OK.replace("radius = 10.0", "radius = 10.0\nsize = [1.0, 2.0]"));
        assert!(e.contains("size: not a field of shape \"circle\""), "{e}");
    }
}

#[cfg(test)]
mod toml_error_tests {
    use super::*;

    /// `footprint` (issue #35): the list and Nav2's string form read alike, the radius
    /// becomes the disc round it; both with `radius`, a padding without a footprint, and a
    /// crossing outline are refused at the key.
    #[test]
    fn footprints_are_read_in_both_forms_and_bad_ones_refused() {
        let head =
            "name = 'f'\nwidth = 10\nheight = 10\ncell = 0.5\nstart = [2, 2]\ngoal = [8, 8]\n";
        let read = |robot: &str| parse_world(&format!("{head}[robot]\n{robot}\n"), None);
        let list = read("footprint = [[0.6, 0.3], [0.6, -0.3], [-0.6, -0.3], [-0.6, 0.3]]")
            .unwrap()
            .0;
        let text = read("footprint = \"[[0.6, 0.3], [0.6, -0.3], [-0.6, -0.3], [-0.6, 0.3]]\"")
            .unwrap()
            .0;
        assert_eq!(list.robot, text.robot);
        let fp = list.robot.footprint.as_ref().unwrap();
        assert_eq!(list.robot.radius, fp.circumscribed_radius());
        let padded = read("footprint = [[0.5, 0.2], [0.5, -0.2], [-0.5, -0.2], [-0.5, 0.2]]\nfootprint_padding = 0.1")
            .unwrap()
            .0;
        let got = padded.robot.footprint.as_ref().unwrap().outline();
        assert!(
            got.iter()
                .zip(fp.outline())
                .all(|(a, b)| a.distance(*b) < 1e-12),
            "{got:?}"
        );
        let err = |robot: &str| read(robot).unwrap_err().to_string();
        let both = err("radius = 0.5\nfootprint = [[1, 0], [0, 1], [-1, 0]]");
        assert!(
            both.contains("robot.footprint: give either `radius`") && both.contains("line 9"),
            "{both}"
        );
        assert!(err("footprint_padding = 0.1").contains("pads a footprint"));
        assert!(err("footprint = [[0, 0], [1, 1], [1, 0], [0, 1]]").contains("self-intersecting"));
        assert!(err("footprint = \"[0.5, 0.3]\"").contains("not a list of [x, y] points"));
    }

    fn message(src: &str) -> String {
        match parse_world(src, None) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("accepted: {src}"),
        }
    }

    const HEAD: &str =
        "width = 100.0\nheight = 100.0\ncell = 1.0\nstart = [5.0, 5.0]\ngoal = [90.0, 90.0]\n";

    #[test]
    fn schema_errors_name_the_entry_and_the_key() {
        // Second obstacle, name after a multi-line points array, a comment after the name.
        let src = format!(
            "{HEAD}\n[[obstacles]]\nshape = \"circle\"\ncenter = [20.0, 20.0]\nradius = 2.0\n\n\
             [[obstacles]]\nshape = \"polygon\"\npoints = [\n  [40.0, 40.0],\n  [60.0, 40.0],\n  \
             [50.0, 60.0],\n]\nname = \"tri\" # the triangle\nbogus = 3\n"
        );
        let e = message(&src);
        assert!(
            e.contains("obstacles[1] (\"tri\"): unknown field `bogus`"),
            "{e}"
        );
        assert!(e.starts_with("line 20, column 1"), "{e}");
        // A header inside a multi-line string is not a header.
        let src = format!(
            "description = \"\"\"\n[[obstacles]]\n\"\"\"\n{HEAD}\n[[obstacles]]\nname = \"real\"\n\
             shape = \"circle\"\ncenter = [20.0, 20.0]\nradius = \"big\"\n"
        );
        let e = message(&src);
        assert!(
            e.contains("obstacles[0] (\"real\"): radius: invalid type"),
            "{e}"
        );
        // A plain table, and text that is not ASCII.
        let src = format!("name = \"café ✓\"\n{HEAD}\n[robot]\nradius = 1.0\nspeed = 3\n");
        let e = message(&src);
        assert!(e.contains("robot: unknown field `speed`"), "{e}");
    }
}
