//! Grid maps from elsewhere, turned into worlds of rectangle colliders: ROS map_server maps
//! (YAML + PGM/PNG), Moving AI `.map` files (with `.scen` scenarios), and the 0/1 matrices
//! of the ACO literature.
//!
//! Occupied cells become static colliders: runs of occupied cells in a row are merged, then
//! identical runs in consecutive rows, into rectangles. Planning and simulation then work on
//! them unchanged. An imported map is a point robot (radius 0, safety 0) with one planning
//! cell per map cell, unless flags say otherwise.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Location, Result};
use crate::math::Vec2;
use crate::world::file::MAX_LENGTH;
use crate::world::{Obstacle, RobotSpec, Shape, World, WorldSpec};

/// A map as occupied flags, row 0 at the **bottom** (y up), and its metadata.
#[derive(Debug, Clone)]
pub struct GridMap {
    /// Name for the world: the file's stem.
    pub name: String,
    /// Number of columns (map cells along x).
    pub cols: usize,
    /// Number of rows (map cells along y).
    pub rows: usize,
    /// Side of a map cell in world units.
    pub resolution: f32,
    /// Occupied flags, row-major, row 0 at the bottom.
    pub occupied: Vec<bool>,
    /// World position of the map's lower-left corner (a ROS map's `origin`).
    pub origin: Vec2,
    /// Suggested start and goal (the ACO matrices have them), as world points.
    pub start: Option<Vec2>,
    /// Suggested goal, as a world point.
    pub goal: Option<Vec2>,
}

impl GridMap {
    /// Whether map cell (column `i`, row `j` counted from the bottom) is occupied.
    pub fn is_occupied(&self, i: usize, j: usize) -> bool {
        self.occupied[j * self.cols + i]
    }

    /// The centre of map cell (column `x`, row `y` counted from the top, as Moving AI and
    /// images count them).
    pub fn centre_top(&self, x: usize, y: usize) -> Vec2 {
        let r = self.resolution;
        self.origin + Vec2::new((x as f32 + 0.5) * r, ((self.rows - 1 - y) as f32 + 0.5) * r)
    }

    /// Occupied cells as few rectangles: row runs, merged down identical runs.
    pub fn rectangles(&self) -> Vec<(usize, usize, usize, usize)> {
        // (i0, i1 exclusive, j0, j1 exclusive)
        let mut open: Vec<(usize, usize, usize)> = Vec::new(); // (i0, i1, j0) still growing
        let mut done = Vec::new();
        for j in 0..=self.rows {
            let mut runs = Vec::new();
            if j < self.rows {
                let mut i = 0;
                while i < self.cols {
                    if self.is_occupied(i, j) {
                        let i0 = i;
                        while i < self.cols && self.is_occupied(i, j) {
                            i += 1;
                        }
                        runs.push((i0, i));
                    } else {
                        i += 1;
                    }
                }
            }
            let mut next = Vec::with_capacity(runs.len());
            for &(i0, i1) in &runs {
                if let Some(k) = open.iter().position(|&(a, b, _)| a == i0 && b == i1) {
                    next.push(open.swap_remove(k));
                } else {
                    next.push((i0, i1, j));
                }
            }
            for (a, b, j0) in open.drain(..) {
                done.push((a, b, j0, j));
            }
            open = next;
        }
        done
    }

    /// A world of rectangle colliders; start and goal default to the map's suggestion or
    /// the first and last free cells (flags usually override them).
    pub fn to_world(&self) -> Result<World> {
        let r = self.resolution;
        let obstacles = self
            .rectangles()
            .into_iter()
            .map(|(i0, i1, j0, j1)| Obstacle {
                name: None,
                shape: Shape::Rectangle {
                    center: self.origin
                        + Vec2::new((i0 + i1) as f32 * r / 2.0, (j0 + j1) as f32 * r / 2.0),
                    size: Vec2::new((i1 - i0) as f32 * r, (j1 - j0) as f32 * r),
                    angle_deg: 0.0,
                },
            })
            .collect();
        let free = |rev: bool| {
            let mut ids: Box<dyn Iterator<Item = usize>> = if rev {
                Box::new((0..self.occupied.len()).rev())
            } else {
                Box::new(0..self.occupied.len())
            };
            ids.find(|&k| !self.occupied[k]).map(|k| {
                let (i, j) = (k % self.cols, k / self.cols);
                self.origin + Vec2::new((i as f32 + 0.5) * r, (j as f32 + 0.5) * r)
            })
        };
        let start = self
            .start
            .or_else(|| free(false))
            .unwrap_or(self.origin + Vec2::splat(r / 2.0));
        let goal = self
            .goal
            .or_else(|| free(true))
            .unwrap_or(self.origin + Vec2::splat(r / 2.0));
        World::new_at(
            WorldSpec {
                name: self.name.clone(),
                description: Some(format!(
                    "imported grid map, {} x {} cells of {}",
                    self.cols, self.rows, r
                )),
                width: self.cols as f32 * r,
                height: self.rows as f32 * r,
                cell: r,
                start,
                goal,
                robot: RobotSpec::default(),
                obstacles,
            },
            self.origin,
        )
    }
}

fn bad(file: &Path, line: Option<usize>, what: impl Into<String>) -> Error {
    Error::Input {
        file: Some(file.to_path_buf()),
        location: line.map(|line| Location { line, column: 1 }),
        what: what.into(),
    }
}

fn read(file: &Path) -> Result<std::sync::Arc<str>> {
    crate::input::read_text(file)
}

/// Refuse a map of more than [`MAX_CELLS`](crate::world::file::MAX_CELLS) cells (the same
/// limit as world files' grids) before allocating for it; `w * h` in u128, so a header's
/// huge sizes cannot wrap.
fn check_cells(file: &Path, w: usize, h: usize) -> Result<()> {
    let cells = w as u128 * h as u128;
    if cells > crate::world::file::MAX_CELLS as u128 {
        return Err(bad(
            file,
            None,
            format!(
                "a {w} x {h} map ({cells} cells) is too large; the limit is {} cells",
                crate::world::file::MAX_CELLS
            ),
        ));
    }
    Ok(())
}

fn stem(file: &Path) -> String {
    let s = file
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    s.split('.').next().unwrap_or("map").to_string()
}

/// A Moving AI `.map`: `type octile`, `height H`, `width W`, `map`, then H rows; row 0 is the
/// top. Passable: `.` `G` `S`; everything else is blocked.
pub fn read_movingai(file: &Path) -> Result<GridMap> {
    let text = read(file)?;
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r'));
    let (mut h, mut w) = (None, None);
    let mut n = 0;
    for l in lines.by_ref() {
        n += 1;
        let mut it = l.split_whitespace();
        match (it.next(), it.next()) {
            (Some("type"), _) => {}
            (Some("height"), Some(v)) => h = v.parse::<usize>().ok(),
            (Some("width"), Some(v)) => w = v.parse::<usize>().ok(),
            (Some("map"), None) => break,
            _ => return Err(bad(file, Some(n), format!("unexpected header line {l:?}"))),
        }
    }
    let (Some(h), Some(w)) = (h, w) else {
        return Err(bad(file, None, "header: missing height or width"));
    };
    if h == 0 || w == 0 {
        return Err(bad(file, None, "header: empty map"));
    }
    check_cells(file, w, h)?;
    // The body must hold the rows the header promises before anything is allocated for them.
    let body = lines.clone().count();
    if body < h {
        return Err(bad(
            file,
            None,
            format!("map: {h} rows expected (the header's height), found {body}"),
        ));
    }
    let mut occupied = vec![false; w * h];
    for y in 0..h {
        let Some(row) = lines.next() else {
            return Err(bad(
                file,
                None,
                format!("map: {h} rows expected, found {y}"),
            ));
        };
        let row: Vec<char> = row.chars().collect();
        if row.len() < w {
            return Err(bad(
                file,
                Some(n + y + 1),
                format!("map: row {y} has {} cells, expected {w}", row.len()),
            ));
        }
        for (x, c) in row.iter().take(w).enumerate() {
            occupied[(h - 1 - y) * w + x] = !matches!(c, '.' | 'G' | 'S');
        }
    }
    Ok(GridMap {
        name: stem(file),
        cols: w,
        rows: h,
        resolution: 1.0,
        occupied,
        origin: Vec2::ZERO,
        start: None,
        goal: None,
    })
}

/// One `.scen` row: cells counted from the top-left, and the octile optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenPair {
    /// Its line in the file, from 1.
    pub line: usize,
    /// The pair's bucket (Moving AI groups pairs of similar optimal length into buckets).
    pub bucket: u32,
    /// Start cell (x, y), counted from the top-left.
    pub start: (usize, usize),
    /// Goal cell (x, y), counted from the top-left.
    pub goal: (usize, usize),
    /// The file's octile optimum, in map cells (a diagonal step √2).
    pub optimal: f64,
}

/// A Moving AI `.scen` file: `version 1`, then tab-separated bucket, map, width, height,
/// start x, start y, goal x, goal y, optimal length.
pub fn read_scen(file: &Path) -> Result<Vec<ScenPair>> {
    let text = read(file)?;
    let mut out = Vec::new();
    for (n, l) in text.lines().enumerate() {
        let l = l.trim_end_matches('\r');
        if n == 0 && l.starts_with("version") || l.trim().is_empty() {
            continue;
        }
        // Tab-separated (version 1); the older files (version 1.0, e.g. bg512) separate by
        // spaces, and their map names hold none.
        let f: Vec<&str> = if l.contains('\t') {
            l.split('\t').collect()
        } else {
            l.split_whitespace().collect()
        };
        if f.len() < 9 {
            return Err(bad(
                file,
                Some(n + 1),
                format!("expected 9 tab-separated fields, got {}", f.len()),
            ));
        }
        let num = |k: usize| -> Result<f64> {
            match f[k].trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(bad(
                    file,
                    Some(n + 1),
                    format!("field {}: not a finite number: {:?}", k + 1, f[k]),
                )),
            }
        };
        // A cell index: a whole number within the row's own map size.
        let index = |k: usize, size: usize, what: &str| -> Result<usize> {
            let v = num(k)?;
            if v < 0.0 || v.fract() != 0.0 || v >= size as f64 {
                return Err(bad(
                    file,
                    Some(n + 1),
                    format!(
                        "field {} ({what}): {v} is not a cell index below {size}",
                        k + 1
                    ),
                ));
            }
            Ok(v as usize)
        };
        let size = |k: usize, what: &str| -> Result<usize> {
            let v = num(k)?;
            if v < 1.0 || v.fract() != 0.0 || v > 1e9 {
                return Err(bad(
                    file,
                    Some(n + 1),
                    format!("field {} ({what}): {v} is not a map size", k + 1),
                ));
            }
            Ok(v as usize)
        };
        let (w, h) = (size(2, "map width")?, size(3, "map height")?);
        let optimal = num(8)?;
        if optimal < 0.0 {
            return Err(bad(
                file,
                Some(n + 1),
                format!("field 9 (optimal length): {optimal} is negative"),
            ));
        }
        out.push(ScenPair {
            line: n + 1,
            bucket: num(0)?.clamp(0.0, u32::MAX as f64) as u32,
            start: (index(4, w, "start x")?, index(5, h, "start y")?),
            goal: (index(6, w, "goal x")?, index(7, h, "goal y")?),
            optimal,
        });
    }
    Ok(out)
}

/// An ACO-literature 0/1 matrix: rows of 0 (free) and 1 (obstacle), `#` comments, the first
/// row at the top, cells 1 x 1; start at the top-left cell, goal at the bottom-right one.
pub fn read_aco(file: &Path) -> Result<GridMap> {
    let text = read(file)?;
    let mut rows: Vec<Vec<bool>> = Vec::new();
    for (n, l) in text.lines().enumerate() {
        let l = l.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        let mut row = Vec::new();
        for tok in l
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
        {
            match tok {
                "0" => row.push(false),
                "1" => row.push(true),
                t => {
                    return Err(bad(
                        file,
                        Some(n + 1),
                        format!("expected 0 or 1, got {t:?}"),
                    ));
                }
            }
        }
        if let Some(first) = rows.first()
            && first.len() != row.len()
        {
            return Err(bad(
                file,
                Some(n + 1),
                format!("row has {} cells, the first had {}", row.len(), first.len()),
            ));
        }
        rows.push(row);
    }
    if rows.is_empty() || rows[0].is_empty() {
        return Err(bad(file, None, "no matrix rows"));
    }
    let (h, w) = (rows.len(), rows[0].len());
    check_cells(file, w, h)?;
    let mut occupied = vec![false; w * h];
    for (y, row) in rows.iter().enumerate() {
        for (x, &o) in row.iter().enumerate() {
            occupied[(h - 1 - y) * w + x] = o;
        }
    }
    let mut m = GridMap {
        name: stem(file),
        cols: w,
        rows: h,
        resolution: 1.0,
        occupied,
        origin: Vec2::ZERO,
        start: None,
        goal: None,
    };
    m.start = Some(m.centre_top(0, 0));
    m.goal = Some(m.centre_top(w - 1, h - 1));
    Ok(m)
}

#[derive(Deserialize)]
struct RosYaml {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    #[serde(default)]
    negate: i64,
    occupied_thresh: f64,
    free_thresh: f64,
    #[serde(default)]
    mode: Option<String>,
}

/// A ROS map_server map: YAML (`image`, `resolution`, `origin`, `negate`,
/// `occupied_thresh`, `free_thresh`, `mode`) plus a PGM or PNG, read as map_server reads it:
/// p = (255 - v) / 255 (v / 255 with `negate`), v the mean of the colour channels; p >
/// occupied_thresh is occupied, p < free_thresh is free, anything between is unknown (and in
/// `trinary` and `scale` modes a fully transparent pixel is unknown). `raw` mode takes v
/// itself: 100 occupied, 0 free. Unknown cells are treated as obstacles, as Nav2's planners
/// do unless told to allow unknown space. The world is in the map frame: its lower-left
/// corner is at `origin` (x, y; a yaw other than 0 is refused, since a rotated map frame
/// cannot be an axis-aligned world).
pub fn read_ros(file: &Path) -> Result<GridMap> {
    let text = read(file)?;
    let y: RosYaml = serde_yaml_ng::from_str(&text).map_err(|e| {
        bad(
            file,
            e.location().map(|l| l.line()),
            format!("not a map_server YAML: {e}"),
        )
    })?;
    if !(y.resolution >= 1e-6 && y.resolution <= MAX_LENGTH) {
        return Err(bad(
            file,
            None,
            format!(
                "resolution: must be between 1e-6 and {MAX_LENGTH:e} (metres a pixel), got {}",
                y.resolution
            ),
        ));
    }
    if y.origin.len() != 3 {
        return Err(bad(file, None, "origin: expected [x, y, yaw]"));
    }
    if y.origin[2].abs() > 1e-9 {
        return Err(bad(
            file,
            None,
            format!("origin: a yaw of {} is not supported (0 only)", y.origin[2]),
        ));
    }
    if !(y.origin[0].abs() <= MAX_LENGTH && y.origin[1].abs() <= MAX_LENGTH) {
        return Err(bad(
            file,
            None,
            format!("origin: x and y must be finite and within +-{MAX_LENGTH:e}"),
        ));
    }
    for (key, v) in [
        ("occupied_thresh", y.occupied_thresh),
        ("free_thresh", y.free_thresh),
    ] {
        if !(0.0..=1.0).contains(&v) {
            return Err(bad(
                file,
                None,
                format!("{key}: must be a number in [0, 1], got {v}"),
            ));
        }
    }
    if y.free_thresh > y.occupied_thresh {
        return Err(bad(
            file,
            None,
            format!(
                "free_thresh {} is above occupied_thresh {}",
                y.free_thresh, y.occupied_thresh
            ),
        ));
    }
    if !y.origin.iter().all(|v| v.is_finite()) {
        return Err(bad(
            file,
            None,
            "origin: x, y and yaw must be finite numbers",
        ));
    }
    let mode = y.mode.as_deref().unwrap_or("trinary");
    if !matches!(mode, "trinary" | "scale" | "raw") {
        return Err(bad(
            file,
            None,
            format!("mode: unknown mode {mode:?} (trinary, scale or raw)"),
        ));
    }
    let img_path: PathBuf = file.parent().unwrap_or(Path::new(".")).join(&y.image);
    let img_err = |e: &dyn std::fmt::Display| Error::Input {
        file: Some(img_path.clone()),
        location: None,
        what: format!("cannot read the map image: {e}"),
    };
    // Its size from the header, checked before the pixels are decoded.
    let (iw, ih) = image::ImageReader::open(&img_path)
        .and_then(|r| r.with_guessed_format())
        .map_err(|e| img_err(&e))?
        .into_dimensions()
        .map_err(|e| img_err(&e))?;
    if iw == 0 || ih == 0 {
        return Err(img_err(&format!("the image is {iw} x {ih} pixels: empty")));
    }
    check_cells(&img_path, iw as usize, ih as usize)?;
    let img = image::open(&img_path).map_err(|e| img_err(&e))?;
    let rgba = img.to_rgba8();
    let (w, h) = (rgba.width() as usize, rgba.height() as usize);
    let has_alpha = img.color().has_alpha();
    let mut occupied = vec![false; w * h];
    for (x, yy, px) in rgba.enumerate_pixels() {
        let [r, g, b, a] = px.0;
        let v = if img.color().has_color() {
            (r as f64 + g as f64 + b as f64) / 3.0
        } else {
            r as f64
        };
        let occ = if mode == "raw" {
            v >= 100.0 || (v > 0.0 && v < 100.0 && v / 100.0 > y.free_thresh)
        } else {
            let p = if y.negate != 0 {
                v / 255.0
            } else {
                (255.0 - v) / 255.0
            };
            let unknown = (has_alpha && a == 0) || (p <= y.occupied_thresh && p >= y.free_thresh);
            p > y.occupied_thresh || unknown
        };
        occupied[(h - 1 - yy as usize) * w + x as usize] = occ;
    }
    Ok(GridMap {
        name: stem(file),
        cols: w,
        rows: h,
        resolution: y.resolution as f32,
        occupied,
        origin: Vec2::new(y.origin[0] as f32, y.origin[1] as f32),
        start: None,
        goal: None,
    })
}

/// What kind of input a path names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// A TOML world file.
    World,
    /// A TOML scenario file (one with a top-level `world` key).
    Scenario,
    /// A Moving AI `.map` file.
    MovingAi,
    /// A ROS map_server YAML file (`.yaml`, `.yml`) naming its PGM or PNG image.
    Ros,
    /// A 0/1 matrix of the ACO literature (`.txt`).
    Aco,
}

/// Whether TOML text is a scenario (it has a top-level `world` key) rather than a world.
pub fn is_scenario(src: &str) -> bool {
    src.parse::<toml::Table>()
        .map(|t| t.get("world").is_some_and(|v| v.is_str()))
        .unwrap_or(false)
}

/// Whether the file at `path` is a scenario.
pub fn is_scenario_file(path: &Path) -> bool {
    crate::input::read_text(path).is_ok_and(|s| is_scenario(&s))
}

/// What kind of input `path` names: from its extension, and for TOML from its content.
pub fn kind_of(path: &Path) -> InputKind {
    let name = path.to_string_lossy().to_lowercase();
    if name.ends_with(".map") {
        InputKind::MovingAi
    } else if name.ends_with(".yaml") || name.ends_with(".yml") {
        InputKind::Ros
    } else if name.ends_with(".txt") {
        InputKind::Aco
    } else if is_scenario_file(path) {
        InputKind::Scenario
    } else {
        InputKind::World
    }
}

/// A world from any grid map input.
pub fn grid_world(path: &Path) -> Result<Option<World>> {
    let map = match kind_of(path) {
        InputKind::MovingAi => read_movingai(path)?,
        InputKind::Ros => read_ros(path)?,
        InputKind::Aco => read_aco(path)?,
        _ => return Ok(None),
    };
    map.to_world().map(Some).map_err(|e| e.in_file(path))
}

/// Any input that is a world: a TOML world file or a grid map.
pub fn load_world(path: &Path) -> Result<World> {
    load_world_checking(path, true, true)
}

/// [`load_world`], leaving a world file's start and/or goal unchecked for a caller that
/// replaces them.
pub fn load_world_checking(path: &Path, check_start: bool, check_goal: bool) -> Result<World> {
    match grid_world(path)? {
        Some(w) => {
            // A map's own start and goal are checked as a world file's are (exit 2 from
            // plan and simulate alike).
            for (check, p, field) in [
                (check_start, w.spec.start, "start"),
                (check_goal, w.spec.goal, "goal"),
            ] {
                if check {
                    w.check_endpoint(p, field).map_err(|e| e.in_file(path))?;
                }
            }
            Ok(w)
        }
        None => World::from_file_checking(path, check_start, check_goal),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangles_cover_exactly_the_occupied_cells() {
        let rows = ["#..##", "#..##", "###..", "....#"];
        let (h, w) = (rows.len(), rows[0].len());
        let mut occupied = vec![false; w * h];
        for (y, r) in rows.iter().enumerate() {
            for (x, c) in r.chars().enumerate() {
                occupied[(h - 1 - y) * w + x] = c == '#';
            }
        }
        let m = GridMap {
            name: "t".into(),
            cols: w,
            rows: h,
            resolution: 1.0,
            occupied: occupied.clone(),
            origin: Vec2::ZERO,
            start: None,
            goal: None,
        };
        let rects = m.rectangles();
        let mut cover = vec![0; w * h];
        for (i0, i1, j0, j1) in &rects {
            for j in *j0..*j1 {
                for i in *i0..*i1 {
                    cover[j * w + i] += 1;
                }
            }
        }
        for k in 0..w * h {
            assert_eq!(cover[k], occupied[k] as i32, "cell {k}");
        }
        // The two 2-row blocks merge: fewer rectangles than row runs.
        assert!(rects.len() <= 5, "{rects:?}");
    }

    #[test]
    fn moving_ai_rows_are_top_first() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.map");
        std::fs::write(
            &p,
            "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n@..\r\n.T.\r\n",
        )
        .unwrap();
        let m = read_movingai(&p).unwrap();
        assert!(m.is_occupied(0, 1)); // top-left '@'
        assert!(m.is_occupied(1, 0)); // bottom-middle 'T'
        assert!(!m.is_occupied(0, 0));
        assert_eq!(m.centre_top(0, 0), Vec2::new(0.5, 1.5));
        let bad = dir.path().join("bad.map");
        std::fs::write(&bad, "type octile\nheight 3\nwidth 3\nmap\n...\n").unwrap();
        let e = read_movingai(&bad).unwrap_err().to_string();
        assert!(
            e.contains("bad.map") && e.contains("3 rows expected"),
            "{e}"
        );
    }

    #[test]
    fn ros_map_thresholds_follow_map_server() {
        let dir = tempfile::tempdir().unwrap();
        // 4 pixels: 0, 100, 200, 255 with negate 0: p = 1, 0.61, 0.22, 0.
        let pgm = [b"P5\n4 1\n255\n".as_slice(), &[0u8, 100, 200, 255]].concat();
        std::fs::write(dir.path().join("m.pgm"), pgm).unwrap();
        let yaml = "image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
        std::fs::write(dir.path().join("m.yaml"), yaml).unwrap();
        let m = read_ros(&dir.path().join("m.yaml")).unwrap();
        // occupied, unknown (0.61 between the thresholds: an obstacle), unknown (0.216), free
        assert_eq!(m.occupied, vec![true, true, true, false]);
        assert_eq!(m.resolution, 0.5);
        std::fs::write(
            dir.path().join("n.yaml"),
            yaml.replace("negate: 0", "negate: 1"),
        )
        .unwrap();
        // negate: p = v / 255 = 0, 0.39, 0.78, 1
        let n = read_ros(&dir.path().join("n.yaml")).unwrap();
        assert_eq!(n.occupied, vec![false, true, true, true]);
        std::fs::write(
            dir.path().join("x.yaml"),
            yaml.replace("resolution: 0.5", "resolution: -1"),
        )
        .unwrap();
        assert!(
            read_ros(&dir.path().join("x.yaml"))
                .unwrap_err()
                .to_string()
                .contains("resolution")
        );
    }

    #[test]
    fn aco_matrix_has_its_corners_as_start_and_goal() {
        let m = read_aco(Path::new("tests/data/classic_20x20.txt")).unwrap();
        assert_eq!((m.cols, m.rows), (20, 20));
        assert_eq!(m.start, Some(Vec2::new(0.5, 19.5)));
        assert_eq!(m.goal, Some(Vec2::new(19.5, 0.5)));
        // Top row: 0 0 0 0 0 0 1 1 1 0 ...
        assert!(m.is_occupied(6, 19) && !m.is_occupied(5, 19));
    }
}
