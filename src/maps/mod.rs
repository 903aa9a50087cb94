//! Grid maps from elsewhere, turned into worlds of rectangle colliders: ROS map_server maps
//! (YAML + PGM/PNG), Moving AI `.map` files (with `.scen` scenarios), and the 0/1 matrices
//! of the ACO literature.
//!
//! Occupied cells become static colliders: runs of occupied cells in a row are merged, then
//! identical runs in consecutive rows, into rectangles. Planning and simulation then work on
//! them unchanged. An imported map is a point robot (radius 0, safety 0) with one planning
//! cell per map cell, unless flags say otherwise.

use std::path::Path;

use crate::error::{Error, Location, Result};
use crate::math::Vec2;
use crate::world::{Obstacle, RobotSpec, Shape, World, WorldSpec};

mod aco;
mod movingai;
pub(crate) mod ros;

pub use aco::read_aco;
pub use movingai::{ScenPair, read_movingai, read_scen};
pub use ros::read_ros;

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
    pub resolution: f64,
    /// Occupied flags, row-major, row 0 at the bottom.
    pub occupied: Vec<bool>,
    /// World position of the map's lower-left corner (a ROS map's `origin`).
    pub origin: Vec2,
    /// Suggested start and goal (the ACO matrices have them), as world points.
    pub start: Option<Vec2>,
    /// Suggested goal, as a world point.
    pub goal: Option<Vec2>,
    /// The unit of its lengths where the format says (`m` for ROS maps).
    pub units: Option<String>,
}

impl GridMap {
    /// A map of `cols` x `rows` cells of side 1 at the origin, with no suggested start or
    /// goal (set the fields that differ).
    pub fn new(name: impl Into<String>, cols: usize, rows: usize, occupied: Vec<bool>) -> Self {
        GridMap {
            name: name.into(),
            cols,
            rows,
            resolution: 1.0,
            occupied,
            origin: Vec2::ZERO,
            start: None,
            goal: None,
            units: None,
        }
    }

    /// Whether map cell (column `i`, row `j` counted from the bottom) is occupied.
    pub fn is_occupied(&self, i: usize, j: usize) -> bool {
        self.occupied[j * self.cols + i]
    }

    /// The centre of map cell (column `x`, row `y` counted from the top, as Moving AI and
    /// images count them).
    pub fn centre_top(&self, x: usize, y: usize) -> Vec2 {
        let r = self.resolution;
        self.origin + Vec2::new((x as f64 + 0.5) * r, ((self.rows - 1 - y) as f64 + 0.5) * r)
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
                        + Vec2::new((i0 + i1) as f64 * r / 2.0, (j0 + j1) as f64 * r / 2.0),
                    size: Vec2::new((i1 - i0) as f64 * r, (j1 - j0) as f64 * r),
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
                self.origin + Vec2::new((i as f64 + 0.5) * r, (j as f64 + 0.5) * r)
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
                width: self.cols as f64 * r,
                height: self.rows as f64 * r,
                cell: r,
                start,
                goal,
                robot: RobotSpec::default(),
                obstacles,
                unmapped: Vec::new(),
                movers: Vec::new(),
                units: self.units.clone(),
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
    use crate::input::MapFormat;
    match MapFormat::of(path) {
        Some(MapFormat::MovingAi) => InputKind::MovingAi,
        Some(MapFormat::Ros) => InputKind::Ros,
        Some(MapFormat::Aco) => InputKind::Aco,
        None if is_scenario_file(path) => InputKind::Scenario,
        None => InputKind::World,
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

/// A start or goal as a user gives it: a point in world coordinates (`--start X,Y`), or a
/// cell of the world's grid (`--start-cell C,R`): column C from the left and row R counted
/// from the top, as a Moving AI `.scen` file and an image editor count them, so that the
/// numbers copied from either plan as they read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Endpoint {
    /// World coordinates.
    Point(Vec2),
    /// Column and row (from the top) of the world's own cells (`cell` of its file, a
    /// map's resolution), at the cell's centre.
    Cell {
        /// Column, from 0 at the left.
        col: u32,
        /// Row, from 0 at the top.
        row: u32,
    },
}

impl Endpoint {
    /// A start and a goal resolved in `world` ([`Endpoint::resolve`]), errors naming
    /// `--start-cell` / `--goal-cell` and the file `input`: what every command that takes
    /// them does right after loading the world, before any `--cell` override.
    pub fn resolve_pair(
        start: Option<Endpoint>,
        goal: Option<Endpoint>,
        world: &World,
        input: &Path,
    ) -> Result<(Option<Vec2>, Option<Vec2>)> {
        let one = |e: Option<Endpoint>, flag: &str| {
            e.map(|e| e.resolve(world, flag))
                .transpose()
                .map_err(|err| err.in_file(input))
        };
        Ok((one(start, "--start-cell")?, one(goal, "--goal-cell")?))
    }

    /// The point this names in `world`, before any `--cell` changes the planning cell; a
    /// cell off the map is bad input naming `flag`.
    pub fn resolve(&self, world: &World, flag: &str) -> Result<Vec2> {
        match *self {
            Endpoint::Point(p) => Ok(p),
            Endpoint::Cell { col, row } => {
                let c = world.spec.cell;
                let cols = (world.spec.width / c).round() as u64;
                let rows = (world.spec.height / c).round() as u64;
                if col as u64 >= cols || row as u64 >= rows {
                    return Err(Error::input(format!(
                        "{flag}: cell {col},{row} is off the map ({cols} columns x {rows} rows \
                         of {c}; rows count from the top)"
                    )));
                }
                Ok(world.origin
                    + Vec2::new(
                        (col as f64 + 0.5) * c,
                        world.spec.height - (row as f64 + 0.5) * c,
                    ))
            }
        }
    }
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
            units: None,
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
