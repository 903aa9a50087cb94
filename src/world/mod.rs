//! The world: static obstacles as rapier2d colliders.
//!
//! This collider set is the one model of the world. The planning grid, the planner's exact
//! line-of-sight tests, clearance figures and (later) the simulation all query it through
//! rapier's query pipeline, so no stage can disagree with another about where obstacles are.

pub(crate) mod blocks;
mod convex;
pub mod drive;
pub mod dynamic;
pub mod file;
mod footprint;
pub mod motion;

pub use drive::{
    CarSpec, DriveKeyError, DriveKeys, DriveKind, DriveSpec, OmniSpec, SteerAxle, drive_key_error,
};
pub use dynamic::{Knowledge, Motion, MoverMode, MoverSpec, SensorSpec};
pub(crate) use footprint::point_segment as footprint_point_segment;
pub use footprint::{Footprint, MAX_FOOTPRINT_POINTS, parse_points};

use std::path::Path;

use rapier2d::parry::query::{self, ShapeCastOptions};
use rapier2d::parry::shape::{Ball, Capsule, ConvexPolygon, Segment, Triangle};
use rapier2d::prelude::*;

use crate::error::{Error, Result};
use crate::math::{Pose2, Vec2};

/// Disc robot parameters from the `[robot]` table. Only `radius` and `safety` matter to the
/// planner; the rest belong to the simulation and are kept here so one file describes a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RobotSpec {
    /// Radius of the disc footprint.
    pub radius: f64,
    /// Clearance the planner keeps on top of the radius.
    pub safety: f64,
    /// Distance between the wheels, world units; `None`: 1.6 s, s the robot's scale (its
    /// radius, or the cell for a point robot; see
    /// [`DiffDrive::from_spec`](crate::sim::DiffDrive::from_spec)).
    pub wheel_base: Option<f64>,
    /// Top speed of either wheel, world units per second; `None`: 4 s per second.
    pub max_wheel_speed: Option<f64>,
    /// Top acceleration of either wheel, world units per second²; `None`: 4 s per second².
    pub max_wheel_accel: Option<f64>,
    /// Initial heading, degrees counter-clockwise from +x; `None`: along the path's first
    /// segment.
    pub start_heading_deg: Option<f64>,
    /// The range sensor (`[robot.sensor]`), and with it what the robot knows; `None`: no
    /// sensor, global knowledge.
    pub sensor: Option<SensorSpec>,
    /// The robot's outline (`footprint`, issue #35); `None`: the disc of `radius`. With a
    /// footprint, `radius` is the disc round it (its circumscribed radius), so that a stage
    /// that checks the disc stays safe for the footprint.
    pub footprint: Option<Footprint>,
    /// How it moves (`drive`, issue #36): the differential drive unless the file says
    /// otherwise.
    pub drive: DriveSpec,
    /// The heading the robot must have at the goal, degrees counter-clockwise from +x
    /// (`goal_heading_deg`, issue #36: a parking manoeuvre); `None`: any.
    pub goal_heading_deg: Option<f64>,
}

impl RobotSpec {
    /// A disc of `radius`, planned with `safety` on top; wheels, speeds and heading at their
    /// defaults, no sensor.
    pub fn disc(radius: f64, safety: f64) -> Self {
        RobotSpec {
            radius,
            safety,
            ..RobotSpec::default()
        }
    }

    /// The robot's length scale, which left-out speeds and tunings are counted in: the disc
    /// inside its footprint, else its radius, else `cell` for a point robot.
    pub fn scale(&self, cell: f64) -> f64 {
        match &self.footprint {
            // A footprint robot's wheels sit within its width: its scale is the disc inside it.
            Some(fp) if fp.inscribed_radius() > 0.0 => fp.inscribed_radius(),
            _ if self.radius > 0.0 => self.radius,
            _ => cell,
        }
    }

    /// Radius + safety: how far every planned point keeps from every collider.
    pub fn inflation(&self) -> f64 {
        self.radius + self.safety
    }

    /// How far a start or goal must keep from every collider: radius + safety, or for a
    /// footprint robot the disc inside the footprint + safety (the disc round it need not
    /// fit there: a long robot may end in a narrow aisle; the planner checks the footprint).
    pub fn end_inflation(&self) -> f64 {
        match &self.footprint {
            Some(fp) => fp.inscribed_radius() + self.safety,
            None => self.inflation(),
        }
    }

    /// This robot with the `--radius` and `--safety` flags' values where given, checked as
    /// the flags are (finite, >= 0, at most the largest length a file may give; the error
    /// names the flag): the robot a run or a plan is given as a value (issue #34), the
    /// world's own table left as the file says.
    pub fn overridden(&self, radius: Option<f64>, safety: Option<f64>) -> Result<RobotSpec> {
        let max = file::MAX_LENGTH;
        for (v, flag) in [(radius, "--radius"), (safety, "--safety")] {
            if let Some(x) = v
                && !(x >= 0.0 && x <= max)
            {
                return Err(Error::input(format!(
                    "{flag}: must be a finite number >= 0 and at most {max:e}, got {x}"
                )));
            }
        }
        Ok(RobotSpec {
            radius: radius.unwrap_or(self.radius),
            safety: safety.unwrap_or(self.safety),
            // A radius given replaces the footprint: the robot is that disc.
            footprint: self.footprint.clone().filter(|_| radius.is_none()),
            ..self.clone()
        })
    }

    /// This robot with the body `fp`; its `radius` becomes the disc round the footprint.
    pub fn with_footprint(self, fp: Footprint) -> Self {
        RobotSpec {
            radius: fp.circumscribed_radius(),
            footprint: Some(fp),
            ..self
        }
    }

    /// The checks a world file's `[robot]` table gets, for a robot built in code: radius
    /// and safety finite, >= 0 and at most the largest length a file may give; wheel base,
    /// speed and acceleration finite and > 0; the heading finite.
    pub fn check(&self) -> Result<()> {
        let max = file::MAX_LENGTH;
        for (v, key) in [(self.radius, "robot.radius"), (self.safety, "robot.safety")] {
            if !(v >= 0.0 && v <= max) {
                return Err(Error::input(format!(
                    "{key}: must be a finite number >= 0 and at most {max:e}, got {v}"
                )));
            }
        }
        for (v, key) in [
            (self.wheel_base, "robot.wheel_base"),
            (self.max_wheel_speed, "robot.max_wheel_speed"),
            (self.max_wheel_accel, "robot.max_wheel_accel"),
        ] {
            if let Some(x) = v
                && !(x > 0.0 && x.is_finite())
            {
                return Err(Error::input(format!(
                    "{key}: must be a finite number > 0, got {x}"
                )));
            }
        }
        for (v, key) in [
            (self.start_heading_deg, "robot.start_heading_deg"),
            (self.goal_heading_deg, "robot.goal_heading_deg"),
        ] {
            if let Some(h) = v
                && !h.is_finite()
            {
                return Err(Error::input(format!("{key}: must be finite, got {h}")));
            }
        }
        self.drive.check()
    }
}

/// One obstacle's geometry, in world coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A simple polygon, convex or not, either winding.
    Polygon {
        /// Corners in order, world coordinates.
        points: Vec<Vec2>,
    },
    /// A rectangle of full `size`, rotated counter-clockwise by `angle_deg` about its centre.
    Rectangle {
        /// Centre, world coordinates.
        center: Vec2,
        /// Full width (along x before turning) and height, world units.
        size: Vec2,
        /// Counter-clockwise rotation about the centre, degrees.
        angle_deg: f64,
    },
    /// A disc.
    Circle {
        /// Centre, world coordinates.
        center: Vec2,
        /// Radius, world units.
        radius: f64,
    },
}

impl Shape {
    /// The same shape moved by `d`.
    pub fn translated(&self, d: Vec2) -> Shape {
        match self {
            Shape::Polygon { points } => Shape::Polygon {
                points: points.iter().map(|p| *p + d).collect(),
            },
            Shape::Rectangle {
                center,
                size,
                angle_deg,
            } => Shape::Rectangle {
                center: *center + d,
                size: *size,
                angle_deg: *angle_deg,
            },
            Shape::Circle { center, radius } => Shape::Circle {
                center: *center + d,
                radius: *radius,
            },
        }
    }
}

/// One static obstacle (a world file's `[[obstacles]]` entry, say).
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// The name messages, reports and what-if events (`move`, `remove`) know it by; unnamed
    /// obstacles are `#index`.
    pub name: Option<String>,
    /// Its geometry.
    pub shape: Shape,
}

/// Whether the disc of radius `r` swept from `a` to `b` (the capsule) meets collider `co`:
/// whether the bare segment comes within `r` of it, by parry's distance (GJK on two
/// polytopes, which converges exactly). A degenerate segment, or a shape parry cannot
/// measure, counts as meeting (callers test a point's disc themselves).
///
/// Not parry's intersection test of the rounded capsule: for a long capsule that grazes a
/// polygon's edge nearly parallel it reports an intersection where there is a gap (seen: a
/// 20-unit segment 0.0017 clear of a triangle's edge; the distance gives the gap right).
/// Keeping its "no" and checking each "yes" by the distance cost more than the distance
/// alone, for the same path.
pub fn capsule_meets(co: &Collider, a: Vec2, b: Vec2, r: f64) -> bool {
    if a.distance_squared(b) < 1e-12 {
        return true;
    }
    let segment = Segment::new(a, b);
    query::distance(&Pose2::IDENTITY, &segment, co.position(), co.shape())
        .map_or(true, |d| d.distance <= r)
}

/// A validated world description, before it becomes colliders.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldSpec {
    /// Name of the world (the `name` key, else the file's stem); reports name the world by it.
    pub name: String,
    /// Free text from the file's `description`, for a human reader.
    pub description: Option<String>,
    /// Width of the world along x, world units.
    pub width: f64,
    /// Height of the world along y, world units.
    pub height: f64,
    /// Side of the planning grid's cells, world units.
    pub cell: f64,
    /// Where the robot starts, world coordinates.
    pub start: Vec2,
    /// Where the robot must get to, world coordinates.
    pub goal: Vec2,
    /// The `[robot]` table.
    pub robot: RobotSpec,
    /// Every obstacle, by index; one removed by a what-if event stays here, inactive (see
    /// [`World::is_active`]), so indices never shift.
    pub obstacles: Vec<Obstacle>,
    /// Indices in `obstacles` of the `[[unmapped]]` ones: in the world, not in the map a
    /// robot with `knowledge = "sensed"` is given.
    pub unmapped: Vec<usize>,
    /// Moving obstacles (`[[movers]]`), rapier kinematic bodies; never in a plan.
    pub movers: Vec<MoverSpec>,
    /// The unit of every length (`units = "m"`; a ROS map's are metres), printed with
    /// lengths and speeds in the text output; none when the file does not say.
    pub units: Option<String>,
}

impl WorldSpec {
    /// An empty world of `width` x `height` world units at cell 1, a point robot, start and
    /// goal in opposite corners one unit in; set the rest with the `with_` methods.
    /// [`World::new`] checks the result.
    ///
    /// ```
    /// use antnav::math::Vec2;
    /// use antnav::world::{Shape, WorldSpec};
    /// let spec = WorldSpec::new("pillar", 100.0, 60.0)
    ///     .with_cell(0.5)
    ///     .with_robot(1.0, 0.25)
    ///     .with_start(Vec2::new(5.0, 30.0))
    ///     .with_goal(Vec2::new(95.0, 30.0))
    ///     .with_obstacle("pillar", Shape::Circle { center: Vec2::new(50.0, 30.0), radius: 8.0 });
    /// let world = antnav::World::new(spec)?;
    /// assert_eq!(world.spec.obstacles.len(), 1);
    /// # Ok::<(), antnav::Error>(())
    /// ```
    pub fn new(name: impl Into<String>, width: f64, height: f64) -> Self {
        WorldSpec {
            name: name.into(),
            description: None,
            width,
            height,
            cell: 1.0,
            start: Vec2::new(1.0, 1.0),
            goal: Vec2::new(width - 1.0, height - 1.0),
            robot: RobotSpec::default(),
            obstacles: Vec::new(),
            unmapped: Vec::new(),
            movers: Vec::new(),
            units: None,
        }
    }

    /// The grid's cell side, world units.
    pub fn with_cell(mut self, cell: f64) -> Self {
        self.cell = cell;
        self
    }

    /// Where the robot starts.
    pub fn with_start(mut self, start: Vec2) -> Self {
        self.start = start;
        self
    }

    /// Where it is to go.
    pub fn with_goal(mut self, goal: Vec2) -> Self {
        self.goal = goal;
        self
    }

    /// A disc robot of `radius`, planned with `safety` on top.
    pub fn with_robot(mut self, radius: f64, safety: f64) -> Self {
        self.robot.radius = radius;
        self.robot.safety = safety;
        self
    }

    /// One more obstacle; an empty `name` leaves it unnamed.
    pub fn with_obstacle(mut self, name: &str, shape: Shape) -> Self {
        self.obstacles.push(Obstacle {
            name: (!name.is_empty()).then(|| name.to_string()),
            shape,
        });
        self
    }

    /// Obstacles, unnamed.
    pub fn with_shapes(mut self, shapes: impl IntoIterator<Item = Shape>) -> Self {
        self.obstacles.extend(
            shapes
                .into_iter()
                .map(|shape| Obstacle { name: None, shape }),
        );
        self
    }
}

/// What a collider stands for; stored in the collider's `user_data`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColliderTag {
    /// The obstacle of this index in [`WorldSpec::obstacles`].
    Obstacle(usize),
    /// One of the four slabs walling the world in.
    Border,
    /// The mover of this index in [`WorldSpec::movers`].
    Mover(usize),
}

/// The exactness contract's tolerance, as a share of the world's size (issue #41): every
/// safety figure antnav reports (a plan's clearance, `validate`'s verdict, a run's
/// collisions and clearances) holds in f64 against the input as given to within this
/// share of the larger of the world's width and height ([`World::tolerance`]).
pub const TOLERANCE_OF_SIZE: f64 = 1e-9;

/// Above this many times the world's size, a coordinate's own rounding (half an f64 unit in
/// the last place, 2^-53 of it) exceeds [`TOLERANCE_OF_SIZE`]: such a world is refused.
pub const MAX_EXTENT_OF_SIZE: f64 = TOLERANCE_OF_SIZE * (1u64 << 53) as f64;

/// Above this many times the world's size (2^16), the few dozen roundings of a distance
/// query (each up to 2^-53 of the coordinates) may add up to the tolerance: such a world
/// gets a warning.
pub const WARN_EXTENT_OF_SIZE: f64 = 65_536.0;

pub(crate) const BORDER_TAG: u128 = u128::MAX;
/// Movers' colliders are tagged `MOVER_TAG + k`.
const MOVER_TAG: u128 = 1 << 64;

/// The world as rapier colliders, plus the description it came from.
pub struct World {
    /// The description the colliders were built from; what-if moves and additions update it
    /// (removed obstacles stay in it, inactive).
    pub spec: WorldSpec,
    /// Every set and pipeline rapier needs; the simulation steps this same object.
    pub physics: PhysicsWorld,
    /// The collider of each obstacle, by obstacle index; `None` once removed.
    pub obstacle_colliders: Vec<Option<ColliderHandle>>,
    /// Rotation applied to each polygon since it was read (what-if moves), degrees.
    polygon_turn: Vec<f64>,
    /// The world is `[origin, origin + (width, height)]`: zero for world files, a ROS map's
    /// `origin` for an imported map, so coordinates are those of the map frame.
    pub origin: Vec2,
    /// Each mover's kinematic body and collider, in the order of `spec.movers`.
    pub movers: Vec<(RigidBodyHandle, ColliderHandle)>,
}

impl World {
    /// Read, validate and build a world file (TOML). A grid map (ROS YAML, Moving AI,
    /// ACO matrix) is refused with an error naming [`crate::maps::load_world`], which reads
    /// every input the command line reads.
    pub fn from_file(path: &Path) -> Result<World> {
        refuse_grid_map(path)?;
        let src = crate::input::read_text(path)?;
        Self::from_toml(&src, Some(path))
    }

    /// Build a world from TOML text; `file` names it in error messages.
    pub fn from_toml(src: &str, file: Option<&Path>) -> Result<World> {
        Self::from_toml_checking(src, file, true, true)
    }

    /// [`World::from_file`] leaving the start and/or the goal unchecked, for a caller that
    /// replaces them (`--start`, `--goal`) and checks its own.
    pub fn from_file_checking(path: &Path, check_start: bool, check_goal: bool) -> Result<World> {
        refuse_grid_map(path)?;
        let src = crate::input::read_text(path)?;
        Self::from_toml_checking(&src, Some(path), check_start, check_goal)
    }

    fn from_toml_checking(
        src: &str,
        file: Option<&Path>,
        check_start: bool,
        check_goal: bool,
    ) -> Result<World> {
        let (spec, spans) = file::parse_world(src, file)?;
        let world = World::new(spec)?;
        let with_loc = |e: Error, loc: Option<crate::error::Location>| match e {
            Error::Input { what, .. } => Error::Input {
                file: file.map(Path::to_path_buf),
                location: loc,
                what,
            },
            other => other,
        };
        if check_start {
            world
                .check_endpoint(world.spec.start, "start")
                .map_err(|e| with_loc(e, spans.start.clone()))?;
        }
        if check_goal {
            world
                .check_endpoint(world.spec.goal, "goal")
                .map_err(|e| with_loc(e, spans.goal.clone()))?;
        }
        Ok(world)
    }

    /// Build the colliders of a validated spec. Start and goal are not checked here (see
    /// [`World::check_endpoint`]), so a caller may override them first.
    pub fn new(spec: WorldSpec) -> Result<World> {
        Self::new_at(spec, Vec2::ZERO)
    }

    /// [`World::new`] for a world whose lower-left corner is at `origin` (obstacles, start
    /// and goal given in that frame).
    pub fn new_at(spec: WorldSpec, origin: Vec2) -> Result<World> {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vec2::ZERO;
        let mut obstacle_colliders = Vec::with_capacity(spec.obstacles.len());
        for (i, o) in spec.obstacles.iter().enumerate() {
            let builder = collider_for(&o.shape).ok_or_else(|| {
                Error::input(format!(
                    "obstacles[{i}]: shape: cannot be turned into a collider (degenerate)"
                ))
            })?;
            let h = physics.insert_collider(builder.user_data(i as u128), None);
            obstacle_colliders.push(Some(h));
        }
        // The border is a wall: four thick slabs just outside [0, w] x [0, h]. Thick, so that
        // nothing tunnels through them, and colliders, so that clearance and collision
        // checks see them like any obstacle.
        let (w, h) = (spec.width, spec.height);
        let t = w.max(h);
        let (ox, oy) = (origin.x, origin.y);
        for (cx, cy, hx, hy) in [
            (-t / 2.0, h / 2.0, t / 2.0, h / 2.0 + t),
            (w + t / 2.0, h / 2.0, t / 2.0, h / 2.0 + t),
            (w / 2.0, -t / 2.0, w / 2.0 + t, t / 2.0),
            (w / 2.0, h + t / 2.0, w / 2.0 + t, t / 2.0),
        ] {
            physics.insert_collider(
                ColliderBuilder::cuboid(hx, hy)
                    .translation(Vec2::new(cx + ox, cy + oy))
                    .user_data(BORDER_TAG),
                None,
            );
        }
        let mut movers = Vec::with_capacity(spec.movers.len());
        for (k, m) in spec.movers.iter().enumerate() {
            let builder = collider_for(&m.shape).ok_or_else(|| {
                Error::input(format!(
                    "movers[{k}]: shape: cannot be turned into a collider (degenerate)"
                ))
            })?;
            // The body starts at the origin, so the collider sits where the file puts it and
            // the body's translation is the mover's offset.
            let body = physics.insert_body(RigidBodyBuilder::kinematic_position_based());
            let h = physics.insert_collider(builder.user_data(MOVER_TAG + k as u128), Some(body));
            movers.push((body, h));
        }
        let polygon_turn = vec![0.0; spec.obstacles.len()];
        let size = spec.width.max(spec.height);
        let extent = extent_of(&physics, origin, spec.width, spec.height);
        if extent > MAX_EXTENT_OF_SIZE * size {
            return Err(Error::input(format!(
                "coordinates reach {extent:e}, more than {MAX_EXTENT_OF_SIZE:.3e} times the \
                 world's size {size}: f64 cannot hold them to the exactness tolerance of \
                 {TOLERANCE_OF_SIZE:e} of the size; give the world in a frame nearer its own \
                 origin"
            )));
        }
        let mut world = World {
            spec,
            physics,
            obstacle_colliders,
            polygon_turn,
            origin,
            movers,
        };
        world.refresh();
        Ok(world)
    }

    /// Refill rapier's broad-phase BVH after colliders changed. Scene queries see nothing
    /// until this runs (rapier 0.36 fills the BVH during collision detection).
    pub fn refresh(&mut self) {
        self.physics.detect_collisions(&(), &());
    }

    /// Whether obstacle `i` is still in the world (not removed by a what-if event).
    pub fn is_active(&self, i: usize) -> bool {
        self.obstacle_colliders.get(i).is_some_and(Option::is_some)
    }

    /// The obstacles still in the world, with their indices.
    pub fn active_obstacles(&self) -> impl Iterator<Item = (usize, &Obstacle)> {
        self.spec
            .obstacles
            .iter()
            .enumerate()
            .filter(|(i, _)| self.is_active(*i))
    }

    /// The index of the active obstacle called `name`.
    pub fn find_obstacle(&self, name: &str) -> Option<usize> {
        self.active_obstacles()
            .find(|(_, o)| o.name.as_deref() == Some(name))
            .map(|(i, _)| i)
    }

    /// Add an obstacle (a what-if event); returns its index.
    pub fn add_obstacle(&mut self, o: Obstacle) -> Result<usize> {
        let i = self.insert_obstacle(o).ok_or_else(|| {
            Error::input("add: shape: cannot be turned into a collider (degenerate)")
        })?;
        self.refresh();
        Ok(i)
    }

    /// The collider and bookkeeping of a new obstacle, without refreshing the query
    /// pipeline; `None` for a shape that cannot be a collider.
    fn insert_obstacle(&mut self, o: Obstacle) -> Option<usize> {
        let builder = collider_for(&o.shape)?;
        let i = self.spec.obstacles.len();
        let h = self
            .physics
            .insert_collider(builder.user_data(i as u128), None);
        self.spec.obstacles.push(o);
        self.obstacle_colliders.push(Some(h));
        self.polygon_turn.push(0.0);
        Some(i)
    }

    /// Add obstacles at once (one refresh of the query pipeline); their indices.
    pub fn add_obstacles(&mut self, obstacles: Vec<Obstacle>) -> Vec<usize> {
        let idx = obstacles
            .into_iter()
            .filter_map(|o| self.insert_obstacle(o))
            .collect();
        self.refresh();
        idx
    }

    /// Remove the obstacles of these indices at once (those still there; one refresh).
    pub fn remove_obstacles_at(&mut self, idx: &[usize]) {
        for &i in idx {
            if let Some(h) = self.obstacle_colliders.get_mut(i).and_then(Option::take) {
                self.physics.remove_collider(h);
            }
        }
        self.refresh();
    }

    /// Remove the obstacle called `name` (a what-if event).
    pub fn remove_obstacle(&mut self, name: &str) -> Result<usize> {
        let i = self
            .find_obstacle(name)
            .ok_or_else(|| Error::input(format!("remove: no obstacle named \"{name}\"")))?;
        if let Some(h) = self.obstacle_colliders[i].take() {
            self.physics.remove_collider(h);
        }
        self.refresh();
        Ok(i)
    }

    /// Move the obstacle called `name` so its centre (a polygon's: the mean of its corners)
    /// is at `center`, turned to `angle_deg` (a polygon's: relative to how it was read).
    pub fn move_obstacle(
        &mut self,
        name: &str,
        center: Vec2,
        angle_deg: Option<f64>,
    ) -> Result<usize> {
        let i = self
            .find_obstacle(name)
            .ok_or_else(|| Error::input(format!("move: no obstacle named \"{name}\"")))?;
        self.move_obstacle_at(i, center, angle_deg)?;
        Ok(i)
    }

    /// The centre [`World::move_obstacle`] moves: a circle's or rectangle's centre, the mean
    /// of a polygon's corners.
    pub fn obstacle_center(&self, i: usize) -> Vec2 {
        match &self.spec.obstacles[i].shape {
            Shape::Circle { center, .. } | Shape::Rectangle { center, .. } => *center,
            Shape::Polygon { points } => points.iter().copied().sum::<Vec2>() / points.len() as f64,
        }
    }

    /// The shape obstacle `i` would have moved to `center`, turned to `angle_deg` (see
    /// [`World::move_obstacle`]).
    pub fn moved_shape(&self, i: usize, center: Vec2, angle_deg: Option<f64>) -> Shape {
        match &self.spec.obstacles[i].shape {
            Shape::Circle { radius, .. } => Shape::Circle {
                center,
                radius: *radius,
            },
            Shape::Rectangle {
                size, angle_deg: a, ..
            } => Shape::Rectangle {
                center,
                size: *size,
                angle_deg: angle_deg.unwrap_or(*a),
            },
            Shape::Polygon { points } => {
                let c = points.iter().copied().sum::<Vec2>() / points.len() as f64;
                let turn = angle_deg.map(|a| a - self.polygon_turn[i]).unwrap_or(0.0);
                let (s, co) = turn.to_radians().sin_cos();
                Shape::Polygon {
                    points: points
                        .iter()
                        .map(|p| {
                            let d = *p - c;
                            center + Vec2::new(co * d.x - s * d.y, s * d.x + co * d.y)
                        })
                        .collect(),
                }
            }
        }
    }

    /// Whether an obstacle of `shape` would touch the disc of `radius` at `p` (checked
    /// before an event is applied: an event landing on the robot's start waits for the run).
    pub fn shape_touches_disc(&self, shape: &Shape, p: Vec2, radius: f64) -> bool {
        let Some(builder) = collider_for(shape) else {
            return false;
        };
        let co = builder.build();
        query::intersection_test(
            co.position(),
            co.shape(),
            &Pose2::translation(p.x, p.y),
            &Ball::new(radius.max(1e-3)),
        )
        .map(|t| t.intersecting)
        .unwrap_or(false)
    }

    /// [`World::move_obstacle`] by index.
    pub fn move_obstacle_at(
        &mut self,
        i: usize,
        center: Vec2,
        angle_deg: Option<f64>,
    ) -> Result<()> {
        let name = self.label_of(i);
        let new_shape = self.moved_shape(i, center, angle_deg);
        if let (Some(a), Shape::Polygon { .. }) = (angle_deg, &self.spec.obstacles[i].shape) {
            self.polygon_turn[i] = a;
        }
        let builder = collider_for(&new_shape)
            .ok_or_else(|| Error::input(format!("move: \"{name}\" became degenerate")))?;
        if let Some(h) = self.obstacle_colliders[i].take() {
            self.physics.remove_collider(h);
        }
        let h = self
            .physics
            .insert_collider(builder.user_data(i as u128), None);
        self.obstacle_colliders[i] = Some(h);
        self.spec.obstacles[i].shape = new_shape;
        self.refresh();
        Ok(())
    }

    /// Mistakes in the description that do not make it invalid: obstacles that lie wholly
    /// outside the world (their bounding box misses it), which nothing can meet.
    pub fn warnings(&self) -> Vec<String> {
        let (lo, hi) = (
            self.origin,
            self.origin + Vec2::new(self.spec.width, self.spec.height),
        );
        let mut out = Vec::new();
        let extent = extent_of(
            &self.physics,
            self.origin,
            self.spec.width,
            self.spec.height,
        );
        if extent > WARN_EXTENT_OF_SIZE * self.size() {
            out.push(format!(
                "coordinates reach {extent:e}, {:.0} times the world's size {}: distances are \
                 rounded by up to about {:.1e}, which may exceed the exactness tolerance of \
                 {:e} (give the world in a frame nearer its own origin)",
                extent / self.size(),
                self.size(),
                64.0 * extent * f64::EPSILON / 2.0,
                self.tolerance()
            ));
        }
        for (i, h) in self.obstacle_colliders.iter().enumerate() {
            let Some(co) = h.and_then(|h| self.physics.colliders.get(h)) else {
                continue;
            };
            let b = co.compute_aabb();
            if b.maxs.x <= lo.x || b.maxs.y <= lo.y || b.mins.x >= hi.x || b.mins.y >= hi.y {
                let which = match &self.spec.obstacles[i].name {
                    Some(n) => format!("obstacle {n} (obstacles[{i}])"),
                    None => format!("obstacles[{i}]"),
                };
                out.push(format!(
                    "{which} lies wholly outside the world [{}, {}] x [{}, {}]: it has no effect",
                    lo.x, hi.x, lo.y, hi.y
                ));
            }
        }
        out
    }

    /// The larger of the world's width and height.
    pub fn size(&self) -> f64 {
        self.spec.width.max(self.spec.height)
    }

    /// The exactness contract's tolerance for this world: [`TOLERANCE_OF_SIZE`] of its size.
    /// A plan's path keeps at least radius + safety minus this from every collider, a path
    /// `validate` calls valid keeps at least the radius minus this, and every clearance
    /// reported is the f64 truth within it.
    pub fn tolerance(&self) -> f64 {
        TOLERANCE_OF_SIZE * self.size()
    }

    /// An obstacle's name, else `#index`.
    pub fn label_of(&self, i: usize) -> String {
        match &self.spec.obstacles[i].name {
            Some(n) => n.clone(),
            None => format!("#{i}"),
        }
    }

    /// Override the robot's radius and safety and the planning cell (flags); checked like
    /// the file's own values. The commands do not call it: they build the flags' robot as a
    /// value ([`RobotSpec::overridden`]) and leave the world's as the file had it, setting
    /// only the cell ([`World::set_cell`]); it stays for tests that want a world whose own
    /// robot is another.
    pub fn override_robot(
        &mut self,
        radius: Option<f64>,
        safety: Option<f64>,
        cell: Option<f64>,
    ) -> Result<()> {
        let robot = self.spec.robot.overridden(radius, safety)?;
        if let Some(c) = cell {
            self.set_cell(c)?;
        }
        self.spec.robot = robot;
        Ok(())
    }

    /// Plan on cells of side `cell` (`--cell`), checked like the file's own `cell` and
    /// named as the flag. The cell is the world's grid, not the robot's: unlike radius and
    /// safety it is the world's to carry, and every grid and point robot's scale reads it
    /// from here.
    pub fn set_cell(&mut self, cell: f64) -> Result<()> {
        let max = file::MAX_LENGTH;
        if !(cell > 0.0 && cell <= max) {
            return Err(Error::input(format!(
                "--cell: must be a finite number > 0 and at most {max:e}, got {cell}"
            )));
        }
        file::check_grid_size(self.spec.width, self.spec.height, cell)
            .map_err(|why| Error::input(format!("--cell: {why}")))?;
        self.spec.cell = cell;
        Ok(())
    }

    /// Where the world's robot starts.
    pub fn start(&self) -> Vec2 {
        self.spec.start
    }

    /// Where the world's robot is to go.
    pub fn goal(&self) -> Vec2 {
        self.spec.goal
    }

    /// Radius + safety: how far every planned point keeps from every collider.
    pub fn inflation(&self) -> f64 {
        self.spec.robot.inflation()
    }

    /// A query pipeline over the static colliders only (a robot body is never an obstacle).
    pub fn query(&self) -> QueryPipeline<'_> {
        self.physics
            .query_pipeline_with_filter(QueryFilter::only_fixed())
    }

    /// What a collider stands for.
    pub fn tag(&self, handle: ColliderHandle) -> Option<ColliderTag> {
        let co = self.physics.colliders.get(handle)?;
        Some(match co.user_data {
            BORDER_TAG => ColliderTag::Border,
            k if k >= MOVER_TAG => ColliderTag::Mover((k - MOVER_TAG) as usize),
            i => ColliderTag::Obstacle(i as usize),
        })
    }

    /// A human label for a collider: the obstacle's name, else `#index`, or `border`.
    pub fn label(&self, handle: ColliderHandle) -> String {
        match self.tag(handle) {
            Some(ColliderTag::Border) => "border".to_string(),
            Some(ColliderTag::Obstacle(i)) => match &self.spec.obstacles[i].name {
                Some(n) => n.clone(),
                None => format!("#{i}"),
            },
            Some(ColliderTag::Mover(k)) => match &self.spec.movers[k].name {
                Some(n) => n.clone(),
                None => format!("mover #{k}"),
            },
            None => "?".to_string(),
        }
    }

    /// Put every mover where it is at time `t` (the next physics step moves it there, so
    /// rapier gives it the velocity that pushes what it meets).
    pub fn move_movers(&mut self, t: f64) {
        for (k, m) in self.spec.movers.iter().enumerate() {
            let (offset, _) = m.offset_at(t);
            if let Some(body) = self.physics.bodies.get_mut(self.movers[k].0) {
                body.set_next_kinematic_translation(offset);
            }
        }
    }

    /// Each mover's shape where it is at time `t`.
    pub fn mover_shapes(&self, t: f64) -> Vec<Shape> {
        self.spec
            .movers
            .iter()
            .map(|m| m.shape.translated(m.offset_at(t).0))
            .collect()
    }

    /// A query pipeline over what a sensor sees and a robot can hit: the static colliders
    /// and the movers (not the robot's own dynamic body).
    pub fn query_with_movers(&self) -> QueryPipeline<'_> {
        self.physics
            .query_pipeline_with_filter(QueryFilter::exclude_dynamic())
    }

    /// Distance from `p` to the nearest obstacle or border, 0 inside one (parry).
    pub fn clearance(&self, p: Vec2) -> f64 {
        match self.query().project_point(p, f64::MAX, true) {
            Some((_, proj)) if proj.is_inside => 0.0,
            Some((_, proj)) => proj.point.distance(p),
            None => f64::MAX,
        }
    }

    /// [`World::clearance`] counting the movers where they are now (the simulation's
    /// clearance; without movers the same as `clearance`).
    pub fn clearance_with_movers(&self, p: Vec2) -> f64 {
        if self.movers.is_empty() {
            return self.clearance(p);
        }
        match self.query_with_movers().project_point(p, f64::MAX, true) {
            Some((_, proj)) if proj.is_inside => 0.0,
            Some((_, proj)) => proj.point.distance(p),
            None => f64::MAX,
        }
    }

    /// The exact sweep test behind every line of sight: does a disc of `radius` moved
    /// straight from `a` to `b` touch any collider? Returns the first collider hit and the
    /// hit point on it.
    pub fn sweep_hit(&self, a: Vec2, b: Vec2, radius: f64) -> Option<(ColliderHandle, Vec2)> {
        let ball = Ball::new(radius.max(1e-4));
        let pose = Pose2::translation(a.x, a.y);
        let d = b - a;
        let q = self.query();
        if d.length_squared() < 1e-12 {
            return q
                .intersect_shape(pose, &ball)
                .next()
                .map(|(h, co)| (h, co.position().translation));
        }
        let opts = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: 0.0,
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: true,
        };
        q.cast_shape(&pose, d, &ball, opts)
            .map(|(h, hit)| (h, hit.witness1))
    }

    /// Whether a disc of `radius` can move straight from `a` to `b` without touching anything.
    ///
    /// The swept disc is exactly the capsule of that radius round the segment, so this is
    /// one intersection test per nearby collider instead of a time-of-impact search.
    pub fn segment_clear(&self, a: Vec2, b: Vec2, radius: f64) -> bool {
        if a.distance_squared(b) < 1e-12 {
            return self.sweep_hit(a, a, radius).is_none();
        }
        let r = radius.max(1e-4);
        let capsule = Capsule::new(a, b, r);
        self.query()
            .intersect_shape(Pose2::IDENTITY, &capsule)
            .all(|(_, co)| !capsule_meets(co, a, b, r))
    }

    /// Whether the filled triangle abc meets no collider.
    pub fn triangle_clear(&self, a: Vec2, b: Vec2, c: Vec2) -> bool {
        let tri = Triangle::new(a, b, c);
        self.query()
            .intersect_shape(Pose2::IDENTITY, &tri)
            .next()
            .is_none()
    }

    /// A border slab at the border point `p` (the one across the side `p` is on; either at
    /// a corner): the collider a contact with the border is recorded against.
    pub fn border_collider_at(&self, p: Vec2) -> Option<ColliderHandle> {
        let e = self.tolerance().max(1e-9);
        let aabb =
            rapier2d::parry::bounding_volume::Aabb::new(p - Vec2::splat(e), p + Vec2::splat(e));
        self.query()
            .intersect_aabb_conservative(aabb)
            .find(|(_, co)| co.user_data == BORDER_TAG)
            .map(|(h, _)| h)
    }

    /// Distance from `p` to the world's border, counted inwards (negative outside). The
    /// border's slabs are as thick as the world is large, and parry's GJK distance between
    /// such a slab and a long segment is unreliable in a large world (0 for 7.5 in a 1e6 m
    /// one): distances to the border are taken from the box itself.
    pub fn border_distance(&self, p: Vec2) -> f64 {
        let lo = self.origin;
        let hi = lo + Vec2::new(self.spec.width, self.spec.height);
        (p.x - lo.x).min(hi.x - p.x).min(p.y - lo.y).min(hi.y - p.y)
    }

    /// Distance from the segment ab to the border, 0 when it leaves the world: the distance
    /// to the box's sides is least at an end of a segment inside the box.
    pub fn segment_border_distance(&self, a: Vec2, b: Vec2) -> f64 {
        self.border_distance(a)
            .min(self.border_distance(b))
            .max(0.0)
    }

    /// Exact distance from the segment ab to the nearest collider (parry; the border from its
    /// box, see [`World::border_distance`]), 0 if it touches.
    pub fn segment_clearance(&self, a: Vec2, b: Vec2) -> f64 {
        self.segment_nearest(a, b).map_or(f64::MAX, |(d, _, _)| d)
    }

    /// The segment's closest approach to the colliders: the distance, the point of the
    /// segment where it occurs (where the segment first meets a collider it touches), and
    /// the collider (`None`: the border, measured from the world's box).
    pub fn segment_nearest(&self, a: Vec2, b: Vec2) -> Option<(f64, Vec2, Option<ColliderHandle>)> {
        // The clearance of an end point bounds the answer from above, so only colliders
        // within that distance of the segment's box can be nearer.
        let bound = self.clearance(a).min(self.clearance(b));
        if !bound.is_finite() {
            return None;
        }
        let segment = Segment::new(a, b);
        let aabb = rapier2d::parry::bounding_volume::BoundingVolume::loosened(
            &rapier2d::parry::bounding_volume::Aabb::new(a.min(b), a.max(b)),
            bound + 1e-4,
        );
        let mut best: Option<(f64, Vec2, Option<ColliderHandle>)> = None;
        for (h, co) in self.query().intersect_aabb_conservative(aabb) {
            if co.user_data == BORDER_TAG {
                continue;
            }
            let (at, d) = if a.distance_squared(b) < 1e-12 {
                let p = co.shape().project_point(co.position(), a, true);
                (
                    a,
                    if p.is_inside {
                        0.0
                    } else {
                        p.point.distance(a)
                    },
                )
            } else {
                match query::closest_points(
                    &Pose2::IDENTITY,
                    &segment,
                    co.position(),
                    co.shape(),
                    bound + 1e-4,
                ) {
                    Ok(query::ClosestPoints::WithinMargin(p1, p2)) => (p1, p1.distance(p2)),
                    Ok(query::ClosestPoints::Intersecting) => {
                        // Where the centre line first meets the collider.
                        let t = query::cast_shapes(
                            &Pose2::translation(a.x, a.y),
                            b - a,
                            &Ball::new(1e-6),
                            co.position(),
                            Vec2::ZERO,
                            co.shape(),
                            ShapeCastOptions::with_max_time_of_impact(1.0),
                        )
                        .ok()
                        .flatten()
                        .map_or(0.0, |hit| hit.time_of_impact);
                        (a + (b - a) * t, 0.0)
                    }
                    _ => continue,
                }
            };
            if best.is_none_or(|(m, _, _)| d < m) {
                best = Some((d, at, Some(h)));
            }
        }
        let (da, db) = (self.border_distance(a), self.border_distance(b));
        let (at, d) = if da <= db { (a, da) } else { (b, db) };
        let d = d.max(0.0);
        if best.is_none_or(|(m, _, _)| d < m) {
            best = Some((d, at, None));
        }
        best
    }

    /// Minimum clearance along a polyline (0 if it touches an obstacle).
    pub fn path_clearance(&self, points: &[Vec2]) -> f64 {
        match points {
            [] => f64::MAX,
            [p] => self.clearance(*p),
            _ => points
                .windows(2)
                .map(|w| self.segment_clearance(w[0], w[1]))
                .fold(f64::MAX, f64::min),
        }
    }

    /// The first collider a disc of `radius` swept along the polyline touches, if any.
    pub fn path_hit(&self, points: &[Vec2], radius: f64) -> Option<(usize, ColliderHandle, Vec2)> {
        if let [p] = points {
            return self.sweep_hit(*p, *p, radius).map(|(h, q)| (0, h, q));
        }
        points
            .windows(2)
            .enumerate()
            .find_map(|(i, w)| self.sweep_hit(w[0], w[1], radius).map(|(h, q)| (i, h, q)))
    }

    /// A start or goal must lie in the world and keep `radius + safety` from every obstacle.
    pub fn check_endpoint(&self, p: Vec2, field: &str) -> Result<()> {
        self.check_endpoint_for(p, field, self.spec.robot.end_inflation())
    }

    /// [`World::check_endpoint`] for a disc grown to `inflation` (a robot other than the
    /// world's own).
    pub fn check_endpoint_for(&self, p: Vec2, field: &str, inflation: f64) -> Result<()> {
        let s = &self.spec;
        let (lo, hi) = (self.origin, self.origin + Vec2::new(s.width, s.height));
        if !p.is_finite() || p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y {
            return Err(Error::input(format!(
                "{field}: [{}, {}] is outside the world [{}, {}] x [{}, {}]",
                p.x, p.y, lo.x, hi.x, lo.y, hi.y
            )));
        }
        let r = inflation;
        if let Some((h, _)) = self.sweep_hit(p, p, r) {
            return Err(Error::input(format!(
                "{field}: [{}, {}] is inside obstacle {} grown by radius + safety = {r} \
                 (clearance {:.3})",
                p.x,
                p.y,
                self.label(h),
                self.clearance(p)
            )));
        }
        Ok(())
    }
}

/// The largest coordinate magnitude of the world's box and its obstacles' colliders (the
/// border's slabs aside): what f64's rounding is relative to.
fn extent_of(physics: &PhysicsWorld, origin: Vec2, width: f64, height: f64) -> f64 {
    let mut m = origin
        .abs()
        .max((origin + Vec2::new(width, height)).abs())
        .max_element();
    for (_, co) in physics.colliders.iter() {
        if co.user_data == BORDER_TAG {
            continue;
        }
        let b = co.compute_aabb();
        m = m.max(b.mins.abs().max(b.maxs.abs()).max_element());
    }
    m
}

/// A grid map given to [`World::from_file`] (a ROS map YAML, a Moving AI `.map`, an ACO
/// matrix `.txt`): refused with the function that reads it, not a TOML parse error. The world
/// module cannot read maps itself (`maps` builds on it).
fn refuse_grid_map(path: &Path) -> Result<()> {
    match crate::input::MapFormat::of(path) {
        Some(format) => Err(Error::Input {
            file: Some(path.to_path_buf()),
            location: None,
            what: format!(
                "this looks like {}, not a world TOML file: read it with \
                 antnav::maps::load_world, which reads every input the command line does",
                format.describe()
            ),
        }),
        None => Ok(()),
    }
}

/// The corners of a rectangle of full `size`, turned by `angle_deg` about `center`,
/// counter-clockwise from the lower left.
pub fn rectangle_corners(center: Vec2, size: Vec2, angle_deg: f64) -> [Vec2; 4] {
    let (s, c) = angle_deg.to_radians().sin_cos();
    let h = size / 2.0;
    [(-h.x, -h.y), (h.x, -h.y), (h.x, h.y), (-h.x, h.y)]
        .map(|(x, y)| center + Vec2::new(c * x - s * y, s * x + c * y))
}

/// `n` points evenly round a circle, the first on the +x side.
pub fn circle_points(center: Vec2, radius: f64, n: usize) -> Vec<Vec2> {
    (0..n)
        .map(|k| {
            let a = k as f64 / n as f64 * std::f64::consts::TAU;
            center + Vec2::new(a.cos(), a.sin()) * radius
        })
        .collect()
}

/// One collider per obstacle. A non-convex polygon becomes a compound of convex parts:
/// earcut triangulates it, Hertel-Mehlhorn (the `convex` module, linear time) merges the
/// triangles back into few convex pieces.
pub(crate) fn collider_for(shape: &Shape) -> Option<ColliderBuilder> {
    match shape {
        Shape::Circle { center, radius } => {
            Some(ColliderBuilder::ball(*radius).translation(*center))
        }
        Shape::Rectangle {
            center,
            size,
            angle_deg,
        } => Some(
            ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0)
                .translation(*center)
                .rotation(angle_deg.to_radians()),
        ),
        Shape::Polygon { points } => {
            let pieces = convex_parts(points)?;
            let mut parts: Vec<SharedShape> = pieces.iter().flat_map(|p| part_shapes(p)).collect();
            match parts.len() {
                0 => None,
                1 => Some(ColliderBuilder::new(parts.pop()?)),
                _ => Some(ColliderBuilder::new(SharedShape::compound(
                    parts.into_iter().map(|s| (Pose2::IDENTITY, s)).collect(),
                ))),
            }
        }
    }
}

/// The shapes of one convex piece, covering all of it: its convex hull as a convex polygon,
/// plus a fan of triangles over each run of corners parry left out. parry's convex polygon
/// drops every corner that turns by less than about 1.5 degrees; a corner left out takes a
/// sliver off the obstacle (0.05 deep on a traced outline with 20-long edges: points inside
/// the polygon had clearance), so the slivers are added back as exact triangles. A hull
/// parry refuses altogether (a sliver, a many-sided arc) is a fan of triangles; only
/// triangles of zero area are dropped.
pub(crate) fn part_shapes(piece: &[Vec2]) -> Vec<SharedShape> {
    // A convex piece of many vertices is cut in halves along a chord, recursively, down to
    // pieces of at most 64: a support point is a scan of all vertices, and the grid asks for
    // one per cell (a 20,000-gon took seconds); halves, not a fan, so the parts' boxes
    // hardly overlap.
    const MAX_PIECE: usize = 64;
    if piece.len() > MAX_PIECE {
        let half = piece.len() / 2;
        let mut out = part_shapes(&piece[..=half]);
        let mut rest = piece[half..].to_vec();
        rest.push(piece[0]);
        out.extend(part_shapes(&rest));
        return out;
    }
    let hull = rapier2d::parry::transformation::convex_hull(piece);
    let fan = |chain: &[Vec2]| -> Vec<SharedShape> {
        (1..chain.len().saturating_sub(1))
            .filter_map(|k| {
                let (a, b, c) = (chain[0], chain[k], chain[k + 1]);
                ((b - a).perp_dot(c - a) != 0.0).then(|| SharedShape::triangle(a, b, c))
            })
            .collect()
    };
    let Some(poly) = ConvexPolygon::from_convex_polyline(hull.clone()) else {
        return fan(if hull.len() >= 3 { &hull } else { piece });
    };
    let kept = poly.points();
    let mut out = vec![SharedShape::new(poly.clone())];
    // Runs of hull corners between two kept ones: each run and its chord bound a convex
    // sliver the polygon lacks.
    let n = hull.len();
    let is_kept: Vec<bool> = hull.iter().map(|p| kept.contains(p)).collect();
    if let Some(start) = is_kept.iter().position(|&k| k) {
        let mut i = start;
        loop {
            let mut j = (i + 1) % n;
            while !is_kept[j] {
                j = (j + 1) % n;
            }
            if (j + n - i) % n > 1 {
                let chain: Vec<Vec2> = (0..=((j + n - i) % n)).map(|m| hull[(i + m) % n]).collect();
                out.extend(fan(&chain));
            }
            i = j;
            if i == start {
                break;
            }
        }
    }
    out
}

/// Split a simple polygon (either winding) into convex pieces.
pub fn convex_parts(points: &[Vec2]) -> Option<Vec<Vec<Vec2>>> {
    let mut ccw: Vec<Vec2> = points.to_vec();
    let area2: f64 = (0..ccw.len())
        .map(|i| ccw[i].perp_dot(ccw[(i + 1) % ccw.len()]))
        .sum();
    if area2 < 0.0 {
        ccw.reverse();
    }
    let mut tris: Vec<u32> = Vec::new();
    let mut earcut = earcut::Earcut::new();
    earcut.earcut(ccw.iter().map(|p| [p.x, p.y]), &[] as &[u32], &mut tris);
    if tris.is_empty() {
        return None;
    }
    let mut triangles: Vec<[u32; 3]> = tris.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
    // Hertel-Mehlhorn wants counter-clockwise triangles. earcut winds all its triangles the
    // same way, so all are turned alike, by the sign of their summed area (in f64): turned
    // one by one, a sliver whose f64 area had the wrong sign ran against its neighbours, and
    // the pieces merged across it came out tangled.
    let area: f64 = triangles
        .iter()
        .map(|t| {
            let (a, b, c) = (ccw[t[0] as usize], ccw[t[1] as usize], ccw[t[2] as usize]);
            (b - a).perp_dot(c - a)
        })
        .sum();
    if area < 0.0 {
        for t in &mut triangles {
            t.swap(1, 2);
        }
    }
    Some(convex::hertel_mehlhorn(&ccw, &triangles))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Obstacles whose bounding box misses the world are named; one that reaches in by a
    /// little, or touches the border from inside, is not.
    #[test]
    fn obstacles_wholly_outside_are_warned_about() {
        let o = |name: Option<&str>, center: Vec2, radius: f64| Obstacle {
            name: name.map(str::to_string),
            shape: Shape::Circle { center, radius },
        };
        let mut s = spec(vec![
            o(Some("far"), Vec2::new(500.0, 50.0), 2.0),
            o(None, Vec2::new(-3.0, 20.0), 2.0),
            o(Some("reaching"), Vec2::new(-1.0, 20.0), 2.0),
            o(Some("inside"), Vec2::new(40.0, 40.0), 2.0),
        ]);
        s.obstacles.push(Obstacle {
            name: Some("turned".into()),
            shape: Shape::Rectangle {
                center: Vec2::new(50.0, -1.0),
                size: Vec2::new(4.0, 1.0),
                angle_deg: 45.0,
            },
        });
        let world = World::new(s).unwrap();
        let w = world.warnings();
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[0].starts_with("obstacle far (obstacles[0]) lies wholly outside"),
            "{w:?}"
        );
        assert!(
            w[1].starts_with("obstacles[1] lies wholly outside"),
            "{w:?}"
        );
        assert!(w[0].contains("[0, 100] x [0, 60]"), "{w:?}");
    }

    /// A long segment grazing a sharp triangle's edge, nearly parallel, a little more than
    /// the disc's radius away: parry's GJK on the capsule alone called it touching, which
    /// cost the exact optimum its corridor (issue #11's suite, a large world). The same
    /// segment moved 0.001 closer than the radius must still be refused, by the world, the
    /// collider blocks' line of sight and the validator.
    #[test]
    fn capsule_grazing_an_edge_is_measured_not_guessed() {
        let (p0, p1) = (
            Vec2::new(28.347452, 12.201092),
            Vec2::new(9.779752, 5.37004),
        );
        let triangle = Obstacle {
            name: None,
            shape: Shape::Polygon {
                points: vec![p0, p1, Vec2::new(16.543274, 0.42632246)],
            },
        };
        let mut s = spec(vec![triangle]);
        (s.width, s.height, s.cell) = (300.0, 200.0, 0.25);
        (s.start, s.goal) = (Vec2::new(5.0, 30.0), Vec2::new(60.0, 30.0));
        let world = World::new(s).unwrap();
        let grid = crate::Grid::from_world(&world);
        let los = crate::planner::LineOfSight::new(&world, &grid);
        let r = los.radius();
        // Outward normal of the edge p0 -> p1 (the triangle lies to its left).
        let along = (p1 - p0).normalize();
        let out = Vec2::new(along.y, -along.x);
        let offset = |gap: f64| {
            let (a, b) = (p0 + out * (r + gap), p1 + out * (r + gap));
            (a + along * 0.2, b - along * 0.2)
        };
        // The validator's verdict on the segment alone, start and goal its ends.
        let validate = |(a, b): (Vec2, Vec2)| {
            let checks = crate::validate::Checks {
                start: Some(a),
                goal: Some(b),
                ..Default::default()
            };
            crate::validate::validate(&world, &[a, b], &checks)
        };
        let (a, b) = offset(0.0017);
        assert!(world.segment_clearance(a, b) > r);
        assert!(world.segment_clear(a, b, r), "a gap of 0.0017 is clear");
        assert!(los.clear(a, b));
        let v = validate((a, b));
        assert_eq!(v.collision_count + v.safety_count, 0, "{:?}", v.problems);
        let (a, b) = offset(-0.001);
        assert!(
            !world.segment_clear(a, b, r),
            "0.001 inside the radius touches"
        );
        assert!(!los.clear(a, b));
        let v = validate((a, b));
        assert!(v.safety_count > 0, "within radius + safety");
        // The validator's collisions are the robot's radius: 0.001 inside it.
        let (a, b) = offset(world.spec.robot.radius - r - 0.001);
        let v = validate((a, b));
        assert!(v.collision_count > 0);
    }

    pub(crate) fn spec(obstacles: Vec<Obstacle>) -> WorldSpec {
        let mut spec = WorldSpec::new("t", 100.0, 60.0)
            .with_start(Vec2::new(5.0, 30.0))
            .with_goal(Vec2::new(95.0, 30.0))
            .with_robot(1.0, 0.5);
        spec.obstacles = obstacles;
        spec
    }

    fn circle(x: f64, y: f64, r: f64) -> Obstacle {
        Obstacle {
            name: Some("c".into()),
            shape: Shape::Circle {
                center: Vec2::new(x, y),
                radius: r,
            },
        }
    }

    #[test]
    fn clearance_sees_obstacles_and_border() {
        let w = World::new(spec(vec![circle(50.0, 30.0, 10.0)])).unwrap();
        assert!((w.clearance(Vec2::new(30.0, 30.0)) - 10.0).abs() < 1e-3);
        assert_eq!(w.clearance(Vec2::new(50.0, 30.0)), 0.0);
        // Near the bottom border, far from the circle.
        assert!((w.clearance(Vec2::new(10.0, 2.0)) - 2.0).abs() < 1e-3);
    }

    #[test]
    fn sweep_catches_a_segment_through_an_obstacle() {
        let w = World::new(spec(vec![circle(50.0, 30.0, 10.0)])).unwrap();
        let hit = w.sweep_hit(Vec2::new(10.0, 30.0), Vec2::new(90.0, 30.0), 1.5);
        let (h, p) = hit.expect("must hit the circle");
        assert_eq!(w.label(h), "c");
        assert!((p.x - 40.0).abs() < 0.1, "{p:?}");
        // Passing 11.6 above the centre misses a radius-10 circle with a 1.5 disc...
        assert!(w.segment_clear(Vec2::new(10.0, 41.6), Vec2::new(90.0, 41.6), 1.5));
        // ...but 11.4 above does not.
        assert!(!w.segment_clear(Vec2::new(10.0, 41.4), Vec2::new(90.0, 41.4), 1.5));
    }

    #[test]
    fn non_convex_polygon_is_split_and_its_notch_is_free() {
        // A U shape opening upwards; the notch between its arms is free space.
        let u = vec![
            Vec2::new(30.0, 10.0),
            Vec2::new(70.0, 10.0),
            Vec2::new(70.0, 50.0),
            Vec2::new(60.0, 50.0),
            Vec2::new(60.0, 20.0),
            Vec2::new(40.0, 20.0),
            Vec2::new(40.0, 50.0),
            Vec2::new(30.0, 50.0),
        ];
        let parts = convex_parts(&u).unwrap();
        assert!(parts.len() >= 3);
        let w = World::new(spec(vec![Obstacle {
            name: None,
            shape: Shape::Polygon { points: u },
        }]))
        .unwrap();
        assert!(w.clearance(Vec2::new(50.0, 35.0)) > 9.9);
        assert_eq!(w.clearance(Vec2::new(35.0, 40.0)), 0.0);
        assert_eq!(w.clearance(Vec2::new(50.0, 15.0)), 0.0);
    }

    #[test]
    fn endpoint_inside_grown_obstacle_is_refused() {
        let w = World::new(spec(vec![circle(50.0, 30.0, 10.0)])).unwrap();
        let e = w
            .check_endpoint(Vec2::new(39.0, 30.0), "start")
            .unwrap_err();
        assert!(e.to_string().contains("inside obstacle c"), "{e}");
        assert!(w.check_endpoint(Vec2::new(37.0, 30.0), "start").is_ok());
    }

    #[test]
    fn path_clearance_is_exact_for_a_segment_passing_a_circle() {
        let w = World::new(spec(vec![circle(50.0, 30.0, 10.0)])).unwrap();
        let c = w.path_clearance(&[Vec2::new(20.0, 45.0), Vec2::new(80.0, 45.0)]);
        assert!((c - 5.0).abs() < 1e-3, "{c}");
    }

    /// Issue #12: simple polygons with sliver pieces (a concave pentagon, star-shaped
    /// outlines of hundreds of vertices, a fine regular polygon) become colliders that cover
    /// exactly their inside: a point is in a collider if and only if it is in the polygon.
    #[test]
    fn thin_pieces_of_simple_polygons_still_become_colliders_that_cover_them() {
        use rand::{RngExt, SeedableRng};
        let inside = |p: Vec2, poly: &[Vec2]| {
            let mut c = false;
            for i in 0..poly.len() {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)
                {
                    c = !c;
                }
            }
            c
        };
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(5);
        let mut polys = vec![
            [
                [85.3, 143.1],
                [60.2, 154.3],
                [98.3, 122.7],
                [71.6, 68.9],
                [152.3, 40.8],
            ]
            .iter()
            .map(|a| Vec2::new(a[0] - 40.0, a[1] - 20.0))
            .collect::<Vec<_>>(),
            circle_points(Vec2::new(100.0, 80.0), 50.0, 300),
        ];
        for _ in 0..5 {
            let n = rng.random_range(200..400);
            let mut a: Vec<f64> = (0..n)
                .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
                .collect();
            a.sort_by(f64::total_cmp);
            polys.push(
                a.iter()
                    .map(|&t| {
                        Vec2::new(100.0, 80.0)
                            + Vec2::new(t.cos(), t.sin()) * rng.random_range(15.0..60.0)
                    })
                    .collect(),
            );
        }
        for poly in polys {
            let mut sp = spec(vec![Obstacle {
                name: None,
                shape: Shape::Polygon {
                    points: poly.clone(),
                },
            }]);
            (sp.width, sp.height) = (200.0, 160.0);
            let w = World::new(sp).expect("a simple polygon loads");
            for _ in 0..400 {
                let p = Vec2::new(rng.random_range(30.0..170.0), rng.random_range(10.0..150.0));
                let d = w.clearance(p);
                // Off the outline by more than rounding: inside means touching (0).
                let edge = (0..poly.len())
                    .map(|i| {
                        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                        let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                        p.distance(a + (b - a) * t)
                    })
                    .fold(f64::MAX, f64::min);
                if edge < 1e-2 {
                    continue;
                }
                assert_eq!(d == 0.0, inside(p, &poly), "{p:?}: clearance {d}");
            }
        }
    }

    #[test]
    fn corners_that_turn_by_less_than_parrys_tolerance_still_bound_the_obstacle() {
        // parry's convex polygon drops corners turning by under ~1.5 degrees: a 2,000-gon
        // (0.18 degrees a corner) must still cover its whole disc, and nothing beyond.
        let n = 2000;
        let pts: Vec<Vec2> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                Vec2::new(50.0 + 25.0 * a.cos(), 30.0 + 25.0 * a.sin())
            })
            .collect();
        let w = World::new(spec(vec![Obstacle {
            name: None,
            shape: Shape::Polygon { points: pts },
        }]))
        .unwrap();
        for k in 0..720 {
            let a = std::f64::consts::TAU * k as f64 / 720.0;
            let dir = Vec2::new(a.cos(), a.sin());
            let inside = Vec2::new(50.0, 30.0) + dir * 24.95;
            let outside = Vec2::new(50.0, 30.0) + dir * 25.05;
            assert_eq!(w.clearance(inside), 0.0, "{inside:?}");
            let d = w.clearance(outside);
            assert!((d - 0.05).abs() < 5e-3, "{outside:?}: {d}");
        }
    }
}
