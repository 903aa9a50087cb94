//! What-if scenarios (issue #5): a world plus timed obstacle events, and the replanning
//! robot that lives through them (the paper's Fig. 1: an obstacle appears on the trail and
//! the colony finds the new shortest way).
//!
//! ```toml
//! world = "../worlds/paper.toml"   # relative to the scenario file
//! # optional overrides: start, goal, [robot] keys
//! [[events]]
//! at = 3.0                          # simulation time in s; 0 = before planning
//! add = { shape = "circle", center = [250.0, 136.0], radius = 14.0, name = "box-1" }
//! [[events]]
//! at = 8.0
//! remove = "box-1"                  # or: move = { name = "...", center = [x, y], angle_deg = 0.0 }
//! ```

use crate::named::named_enum;
use std::path::{Path, PathBuf};

use rapier2d::parry::shape::Ball;
use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::math::{Pose2, Vec2};
use crate::planner::{Budget, ColonyMemory, HacoConfig, PlanResult, Planner};
use crate::sim::{Controller, Hook, HookAction};
use crate::world::file::{
    Ctx, RawMover, RawObstacle, RawRobot, Xy, dynamic_into, obstacle, robot_into, toml_error,
};
use crate::world::{Obstacle, RobotSpec, World};

/// One what-if change to the world.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Add this obstacle.
    Add(Obstacle),
    /// Remove the obstacle of this name.
    Remove(String),
    /// Move the obstacle of this name (see [`World::move_obstacle`]).
    Move {
        /// The obstacle's name.
        name: String,
        /// Where its centre goes (a polygon's: the mean of its corners), world coordinates.
        center: Vec2,
        /// Its new rotation, degrees counter-clockwise (a polygon's relative to how it was
        /// read); `None` keeps the current one.
        angle_deg: Option<f64>,
    },
}

/// One timed what-if event (an `[[events]]` entry of a scenario file).
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Simulation time, s; 0 = before planning.
    pub at: f64,
    /// The change it makes.
    pub action: Action,
}

/// A world and its events.
pub struct Scenario {
    /// The scenario file it was read from.
    pub file: PathBuf,
    /// The world file it names, resolved against the scenario file's directory.
    pub world_file: PathBuf,
    /// The world with the scenario's overrides, before any event.
    pub world: World,
    /// Sorted by time (stable: events at the same time keep their order in the file).
    pub events: Vec<Event>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    world: Spanned<String>,
    name: Option<String>,
    description: Option<String>,
    start: Option<Spanned<Xy>>,
    goal: Option<Spanned<Xy>>,
    robot: Option<RawRobot>,
    #[serde(default)]
    unmapped: Vec<Spanned<RawObstacle>>,
    #[serde(default)]
    movers: Vec<Spanned<RawMover>>,
    #[serde(default)]
    events: Vec<Spanned<RawEvent>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEvent {
    at: Spanned<f64>,
    add: Option<Spanned<RawObstacle>>,
    remove: Option<Spanned<String>>,
    #[serde(rename = "move")]
    moves: Option<Spanned<RawMove>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMove {
    name: Spanned<String>,
    center: Spanned<Xy>,
    angle_deg: Option<Spanned<f64>>,
}

pub use crate::maps::{is_scenario, is_scenario_file};

impl Scenario {
    /// The world at t = 0, as `validate` checks it: the file's world with every event at
    /// t = 0 applied in the file's order (issue #41: they were ignored, so a path through an
    /// obstacle added at t = 0 was called valid). A run applies the same events before it
    /// plans ([`ScenarioHook::apply_initial`]), but for one that lands on the robot where it
    /// stands, which it applies at its first step.
    pub fn world_at_zero(self) -> Result<World> {
        let mut world = self.world;
        for e in self.events.iter().filter(|e| e.at <= 1e-6) {
            match &e.action {
                Action::Add(o) => {
                    world.add_obstacle(o.clone())?;
                }
                Action::Remove(name) => {
                    world.remove_obstacle(name)?;
                }
                Action::Move {
                    name,
                    center,
                    angle_deg,
                } => {
                    world.move_obstacle(name, *center, *angle_deg)?;
                }
            }
        }
        Ok(world)
    }

    /// Read and check a scenario file: its world (any format [`crate::maps`] reads), the
    /// overrides, and the events, each `remove` and `move` naming an obstacle present at its
    /// time.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let src = crate::input::read_text(path)?;
        let ctx = Ctx {
            src: &src,
            file: Some(path),
        };
        let raw: RawScenario =
            toml::from_str(&src).map_err(|e| toml_error(&src, Some(path), &e))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let world_file = dir.join(raw.world.get_ref());
        if !world_file.is_file() {
            return Err(ctx.err(
                raw.world.span(),
                format!("world: no world file at {}", world_file.display()),
            ));
        }
        let world = scenario_world(&ctx, &raw, &world_file)?;
        let events = scenario_events(&ctx, &raw, &world)?;
        Ok(Scenario {
            file: path.to_path_buf(),
            world_file,
            world,
            events,
        })
    }
}

/// The scenario's world: its world file, with the scenario's name, description, robot,
/// start and goal over it.
fn scenario_world(ctx: &Ctx, raw: &RawScenario, world_file: &Path) -> Result<World> {
    let mut world = crate::maps::load_world(world_file)?;
    if let Some(n) = &raw.name {
        world.spec.name = n.clone();
    }
    if raw.description.is_some() {
        world.spec.description = raw.description.clone();
    }
    if let Some(r) = &raw.robot {
        // Colliders do not depend on the robot: the grid and the checks read the spec.
        robot_into(ctx, r, &mut world.spec.robot)?;
    }
    if !raw.unmapped.is_empty() || !raw.movers.is_empty() {
        // Obstacles the map lacks and movers, on top of the world file's: the colliders are
        // built again with them.
        let mut spec = world.spec.clone();
        let (unmapped, movers) =
            dynamic_into(ctx, &raw.unmapped, &raw.movers, &mut spec.obstacles)?;
        spec.unmapped.extend(unmapped);
        spec.movers.extend(movers);
        world = World::new_at(spec, world.origin).map_err(|e| e.in_file(world_file))?;
    }
    for (v, field) in [(&raw.start, "start"), (&raw.goal, "goal")] {
        if let Some(v) = v {
            let p = ctx.point(v, field)?;
            world.check_endpoint(p, field).map_err(|e| match e {
                Error::Input { what, .. } => ctx.err(v.span(), what),
                other => other,
            })?;
            if field == "start" {
                world.spec.start = p;
            } else {
                world.spec.goal = p;
            }
        }
    }
    Ok(world)
}

/// The events in time order, each checked against the obstacles that exist at its time
/// (names as they come and go: a remove or move must name one that is there).
fn scenario_events(ctx: &Ctx, raw: &RawScenario, world: &World) -> Result<Vec<Event>> {
    let mut names: Vec<String> = world
        .spec
        .obstacles
        .iter()
        .filter_map(|o| o.name.clone())
        .collect();
    let mut order: Vec<(usize, f64)> = Vec::new();
    for (i, e) in raw.events.iter().enumerate() {
        let at = *e.get_ref().at.get_ref();
        if !(at.is_finite() && (0.0..=1e9).contains(&at)) {
            return Err(ctx.err(
                e.get_ref().at.span(),
                format!("events[{i}]: at: must be a finite time >= 0 and at most 1e9 s, got {at}"),
            ));
        }
        order.push((i, at));
    }
    order.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut events = Vec::with_capacity(order.len());
    for (i, at) in order {
        let e = raw.events[i].get_ref();
        let given = [e.add.is_some(), e.remove.is_some(), e.moves.is_some()]
            .iter()
            .filter(|&&b| b)
            .count();
        if given != 1 {
            return Err(ctx.err(
                raw.events[i].span(),
                format!("events[{i}]: needs exactly one of add, remove, move (got {given})"),
            ));
        }
        let action = if let Some(a) = &e.add {
            add_event(ctx, i, a, &mut names)?
        } else if let Some(r) = &e.remove {
            remove_event(ctx, i, at, r, &mut names)?
        } else {
            move_event(ctx, i, at, e.moves.as_ref().expect("one of three"), &names)?
        };
        events.push(Event { at, action });
    }
    Ok(events)
}

/// `add = { ... }`: an obstacle of any shape; its name, if any, must be free.
fn add_event(
    ctx: &Ctx,
    i: usize,
    a: &Spanned<RawObstacle>,
    names: &mut Vec<String>,
) -> Result<Action> {
    let o = obstacle(ctx, &format!("events[{i}].add"), a)?;
    if let Some(n) = &o.name {
        if names.contains(n) {
            return Err(ctx.err(
                a.span(),
                format!("events[{i}].add: name \"{n}\" is already taken"),
            ));
        }
        names.push(n.clone());
    }
    Ok(Action::Add(o))
}

/// `remove = "name"`: an obstacle there at that time.
fn remove_event(
    ctx: &Ctx,
    i: usize,
    at: f64,
    r: &Spanned<String>,
    names: &mut Vec<String>,
) -> Result<Action> {
    let n = r.get_ref();
    let Some(k) = names.iter().position(|x| x == n) else {
        return Err(ctx.err(
            r.span(),
            format!("events[{i}].remove: no obstacle named \"{n}\" at t = {at}"),
        ));
    };
    names.remove(k);
    Ok(Action::Remove(n.clone()))
}

/// `move = { name, center, angle_deg }`: an obstacle there at that time, to a new pose.
fn move_event(
    ctx: &Ctx,
    i: usize,
    at: f64,
    m: &Spanned<RawMove>,
    names: &[String],
) -> Result<Action> {
    let m = m.get_ref();
    let n = m.name.get_ref();
    if !names.contains(n) {
        return Err(ctx.err(
            m.name.span(),
            format!("events[{i}].move: no obstacle named \"{n}\" at t = {at}"),
        ));
    }
    let center = ctx.point(&m.center, &format!("events[{i}].move.center"))?;
    let angle_deg = match &m.angle_deg {
        Some(a) if !a.get_ref().is_finite() => {
            return Err(ctx.err(
                a.span(),
                format!("events[{i}].move.angle_deg: must be finite"),
            ));
        }
        Some(a) => Some(*a.get_ref()),
        None => None,
    };
    Ok(Action::Move {
        name: n.clone(),
        center,
        angle_deg,
    })
}

named_enum! {
    /// How a replan starts.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "lowercase")]
    pub enum Replan {
        /// Keep the colony's pheromone; reset only the cells the change touched.
        Warm = "warm",
        /// Start afresh.
        Cold = "cold",
    }
}

/// An event as it happened.
#[derive(Debug, Clone, Serialize)]
pub struct EventRecord {
    /// The event's time from the file, simulated seconds (applied at the first step at or
    /// after it; 0 before planning).
    pub t: f64,
    /// `add`, `remove` or `move`.
    pub kind: String,
    /// The obstacle's name (`(unnamed)` for an added obstacle without one).
    pub obstacle: String,
    /// The changed obstacle now overlaps the robot (a collision is recorded too).
    pub on_robot: bool,
    /// The rest of the path was no longer free, so the robot replanned.
    pub blocked_path: bool,
    /// The obstacle's index in the world's list (`None` when the event failed).
    #[serde(skip)]
    pub index: Option<usize>,
    /// The obstacle's shape after the event (`None` for a removal): for the replay's
    /// obstacles over time.
    #[serde(skip)]
    pub shape: Option<crate::world::Shape>,
}

/// A replan as it happened.
#[derive(Debug, Clone, Serialize)]
pub struct ReplanRecord {
    /// Simulated time of the replan, seconds.
    pub t: f64,
    /// What made the robot replan: `event` (a scenario event blocked the path, global
    /// knowledge), `sensed` (the path ahead crosses an obstacle the sensor found) or
    /// `blocked_ahead` (the collision monitor held the robot for
    /// `BLOCKED_WAIT` s).
    pub trigger: String,
    /// What it was about: the events (`add box-1`), the obstacle sensed, or how long the
    /// robot was held.
    pub cause: String,
    /// 0 for a replan, else which retry after a failed one (every 0.5 s, up to 10).
    pub retry: usize,
    /// x of the robot when it replanned, world units.
    pub x: f64,
    /// y of the robot when it replanned, world units.
    pub y: f64,
    /// Whether this replan started warm: `--replan warm`, a colony algorithm, and the
    /// remembered pheromone fitted the colony's moves (false for `--replan cold` and for the
    /// grid baselines, which keep no pheromone).
    pub warm: bool,
    /// Whether a path was found; if not, the robot tries again every 0.5 s, up to 10 times.
    pub found: bool,
    /// Length of the new path from the robot's position, world units; null when none was
    /// found.
    pub length: Option<f64>,
    /// Wall time of the replan, grid included, ms.
    pub plan_ms: f64,
    /// The first colony iteration with a valid ant (null: none, or a fallback found it).
    pub iterations_to_valid: Option<usize>,
    /// The path planned (for pictures).
    #[serde(skip)]
    pub path: Vec<Vec2>,
}

/// Applies the events as their time comes, checks the path, and replans.
pub struct ScenarioHook<'e> {
    /// The scenario's events, sorted by time.
    pub events: &'e [Event],
    next: usize,
    /// Events at t = 0 that would land on the robot where it starts: held back by
    /// [`ScenarioHook::apply_initial`] for the run's first step.
    held: Vec<usize>,
    /// The planner settings of every plan and replan.
    pub config: HacoConfig,
    /// Whether replans start warm or cold.
    pub replan: Replan,
    /// The pheromone the last colony plan left, for warm replans; `None` before the first
    /// colony plan.
    pub memory: Option<ColonyMemory>,
    /// Where every plan heads, world coordinates.
    pub goal: Vec2,
    /// The robot of the run, as a value (the flags' radius and safety over the world file's
    /// `[robot]`, which the world keeps as the file has it): every plan and replan is grown
    /// by its radius + safety, its radius says whether an event lands on it and which nearby
    /// cell a replan from too close to an obstacle may start from, and its sensor is the one
    /// that scans.
    pub robot: RobotSpec,
    /// Every event applied, in order.
    pub event_log: Vec<EventRecord>,
    /// Every replan, in order.
    pub replans: Vec<ReplanRecord>,
    /// A replan that failed (the robot inside a new obstacle, say) is retried from here on:
    /// (time, retry, trigger, cause).
    retry_at: Option<(f64, usize, &'static str, String)>,
    /// The range sensor, the robot's own map and the collision monitor (issue #16).
    pub sensing: Option<Sensing>,
}

/// How long the collision monitor holds the robot before it replans (`blocked_ahead`), s.
pub(crate) const BLOCKED_WAIT: f64 = 3.0;

/// A stop of the collision monitor.
#[derive(Debug, Clone, Serialize)]
pub struct StopRecord {
    /// When the robot was held to a standstill, simulated seconds.
    pub t: f64,
    /// For how long, seconds (to the end of the run if it never went on).
    pub duration: f64,
    /// `obstacle_ahead`: something within the stopping distance ahead on the path.
    pub reason: String,
}

/// The robot's sensor, its map and its collision monitor.
pub struct Sensing {
    /// The sensor, if the robot has one.
    pub sensor: Option<crate::world::SensorSpec>,
    /// The robot's own map (`knowledge = "sensed"`); `None`: global knowledge.
    pub belief: Option<super::sensing::Belief>,
    next_scan: f64,
    last_unknown: Vec<Vec2>,
    /// Stopping distance at cruise speed plus the robot's radius, world units.
    stop_distance: f64,
    cruise: f64,
    /// Radius + safety: how near the path ahead counts as in the way.
    reach: f64,
    held_since: Option<f64>,
    last_replan_hold: f64,
    /// Every stop, in order.
    pub stops: Vec<StopRecord>,
    /// A footprint robot's outline and safety: its stopping region is the footprint swept
    /// along the path ahead (turning in place at the corners), not a disc (issue #35).
    footprint: Option<(crate::world::Footprint, f64)>,
}

impl<'e> ScenarioHook<'e> {
    /// A hook that has applied none of `events` yet; `goal` and `robot` as the fields.
    pub fn new(
        events: &'e [Event],
        config: HacoConfig,
        replan: Replan,
        goal: Vec2,
        robot: RobotSpec,
    ) -> Self {
        ScenarioHook {
            events,
            next: 0,
            held: Vec::new(),
            config,
            replan,
            memory: None,
            goal,
            robot,
            event_log: Vec::new(),
            replans: Vec::new(),
            retry_at: None,
            sensing: None,
        }
    }

    /// Sense and monitor for the hook's robot (its sensor) on `world` (its movers) driving
    /// at `cruise` with wheels that brake at `accel`: nothing to do without a sensor or
    /// movers, whose runs stay as they were.
    pub fn enable_sensing(&mut self, world: &World, cruise: f64, accel: f64) -> Result<()> {
        let sensor = self.robot.sensor.clone();
        if sensor.is_none() && world.spec.movers.is_empty() {
            return Ok(());
        }
        let belief = match &sensor {
            Some(s) if s.knowledge == crate::world::Knowledge::Sensed => {
                Some(super::sensing::Belief::new(world)?)
            }
            _ => None,
        };
        let r = self.robot.radius;
        self.sensing = Some(Sensing {
            sensor,
            belief,
            next_scan: 0.0,
            last_unknown: Vec::new(),
            stop_distance: cruise * cruise / (2.0 * accel.max(1e-6)) + r,
            cruise,
            reach: self.robot.inflation(),
            held_since: None,
            last_replan_hold: f64::NEG_INFINITY,
            stops: Vec::new(),
            footprint: self
                .robot
                .footprint
                .clone()
                .map(|fp| (fp, self.robot.safety)),
        });
        Ok(())
    }

    /// Close an open stop at the end of the run (time `t`).
    pub fn finish(&mut self, t: f64) {
        if let Some(s) = &mut self.sensing
            && let Some(since) = s.held_since.take()
        {
            s.stops.push(StopRecord {
                t: since,
                duration: t - since,
                reason: "obstacle_ahead".into(),
            });
        }
    }

    /// What the sensor found, in order (empty without a sensed map).
    pub fn sensed_log(&self) -> Vec<super::sensing::SensedRecord> {
        self.sensing
            .as_ref()
            .and_then(|s| s.belief.as_ref())
            .map(|b| b.log.clone())
            .unwrap_or_default()
    }

    /// Apply the events at t = 0 before the first plan, in the file's order, but those that
    /// would land on the robot standing at `start`: they wait for the run's first step, where
    /// they are what an event at t = 0.001 is (a collision on the robot, then a replan), not
    /// a start blocked before planning (issue #12). The others are applied now (issue #41:
    /// once the first landing event held back every later one too, so a `--path` was
    /// checked against a world without them). Returns how many it applied.
    pub fn apply_initial(&mut self, world: &mut World, start: Vec2) -> usize {
        let mut n = 0;
        let mut i = self.next;
        while let Some(e) = self.events.get(i).filter(|e| e.at <= 1e-6) {
            let lands = match &e.action {
                Action::Add(o) => world.shape_touches_disc(&o.shape, start, self.robot.radius),
                Action::Move {
                    name,
                    center,
                    angle_deg,
                } => world.find_obstacle(name).is_some_and(|i| {
                    let shape = world.moved_shape(i, *center, *angle_deg);
                    world.shape_touches_disc(&shape, start, self.robot.radius)
                }),
                Action::Remove(_) => false,
            };
            if lands {
                self.held.push(i);
            } else {
                n += self.apply(i, world, None);
            }
            i += 1;
        }
        self.next = i;
        n
    }

    /// Apply every event due by `t`; `robot`: where the robot stands, to say whether an event
    /// lands on it.
    pub fn apply_due(&mut self, t: f64, world: &mut World, robot: Option<Vec2>) -> usize {
        let mut n = 0;
        for i in std::mem::take(&mut self.held) {
            n += self.apply(i, world, robot);
        }
        while self.next < self.events.len() && self.events[self.next].at <= t + 1e-6 {
            self.next += 1;
            n += self.apply(self.next - 1, world, robot);
        }
        n
    }

    /// Apply event `i` (the next in time, or one [`ScenarioHook::apply_initial`] held back).
    fn apply(&mut self, i: usize, world: &mut World, robot: Option<Vec2>) -> usize {
        {
            let e = &self.events[i];
            let mut removed = None;
            let (kind, name, idx) = match &e.action {
                Action::Add(o) => {
                    let label = o.name.clone().unwrap_or_else(|| "(unnamed)".into());
                    ("add", label, world.add_obstacle(o.clone()).ok())
                }
                Action::Remove(name) => ("remove", name.clone(), {
                    removed = world.remove_obstacle(name).ok();
                    None
                }),
                Action::Move {
                    name,
                    center,
                    angle_deg,
                } => (
                    "move",
                    name.clone(),
                    world.move_obstacle(name, *center, *angle_deg).ok(),
                ),
            };
            let on_robot = match (robot, idx.and_then(|i| world.obstacle_colliders[i])) {
                (Some(p), Some(h)) => {
                    let disc = Ball::new(self.robot.radius.max(1e-3));
                    world
                        .query()
                        .intersect_shape(Pose2::translation(p.x, p.y), &disc)
                        .any(|(hh, _)| hh == h)
                }
                _ => false,
            };
            if let Some(b) = self.sensing.as_mut().and_then(|s| s.belief.as_mut())
                && let Some(i) = idx.or(removed)
            {
                b.truth_changed(i, kind == "remove");
            }
            self.event_log.push(EventRecord {
                t: e.at,
                kind: kind.into(),
                obstacle: name,
                on_robot,
                blocked_path: false,
                index: idx.or(removed),
                shape: idx.map(|i| world.spec.obstacles[i].shape.clone()),
            });
        }
        1
    }

    /// Plan from `start` on the world as the robot knows it now (the world itself with
    /// global knowledge, its own map with a sensed one), warm or cold.
    pub fn plan(&mut self, world: &World, start: Vec2) -> Result<(PlanResult, Grid)> {
        if let Some(b) = self.sensing.as_mut().and_then(|s| s.belief.as_mut()) {
            b.sync();
        }
        let mut sensing = self.sensing.take();
        let known = match sensing.as_ref().and_then(|s| s.belief.as_ref()) {
            Some(b) => &b.map,
            None => world,
        };
        let out = self.plan_on(known, start);
        std::mem::swap(&mut self.sensing, &mut sensing);
        out
    }

    /// [`ScenarioHook::plan`] on `world` (the truth or the robot's map, whose own `[robot]`
    /// is the file's): for the hook's robot, not the world's table.
    fn plan_on(&mut self, world: &World, start: Vec2) -> Result<(PlanResult, Grid)> {
        let planner = Planner::for_robot(world, self.robot.clone(), self.config.clone())?;
        if self.replan == Replan::Cold {
            self.memory = None;
        }
        let budget = Budget::seconds(self.config.time_limit);
        let mut r = planner.run_with(start, self.goal, &budget, Some(&mut self.memory));
        if !r.report.found {
            // Replanning from where the robot stands, which may be closer to an obstacle
            // than radius + safety (pure pursuit cuts corners): start from the nearest free
            // cell the bare robot reaches, then prepend the robot's position.
            if let Some(c) = nearest_reachable_cell(world, planner.grid(), start, self.robot.radius)
            {
                let budget = Budget::seconds(self.config.time_limit);
                let mut r2 = planner.run_with(c, self.goal, &budget, Some(&mut self.memory));
                if r2.report.found {
                    // The failed first attempt's time is part of this replan.
                    r2.report.search_ms += r.report.search_ms;
                    r2.report.plan_ms += r.report.search_ms;
                    r2.report.path.points.insert(0, start);
                    r2.report.length = Some(r2.report.path.length());
                    r2.report.set_poses();
                    r2.report.start = [start.x, start.y];
                    r = r2;
                }
            }
        }
        Ok((r, planner.into_grid()))
    }
}

fn nearest_reachable_cell(world: &World, grid: &Grid, p: Vec2, radius: f64) -> Option<Vec2> {
    let own = grid.cell_of(p)?;
    let mut best: Option<(f64, Vec2)> = None;
    for dj in -6i32..=6 {
        for di in -6i32..=6 {
            if let Some(c) = grid.offset(own, di, dj)
                && grid.is_free(c)
            {
                let q = grid.center(c);
                let d = q.distance(p);
                if best.is_none_or(|(bd, _)| d < bd) && world.segment_clear(p, q, radius) {
                    best = Some((d, q));
                }
            }
        }
    }
    best.map(|b| b.1)
}

/// The first iteration with a valid ant.
pub fn iterations_to_valid(r: &PlanResult) -> Option<usize> {
    r.report
        .iterations
        .iter()
        .find(|s| s.valid_ants > 0)
        .map(|s| s.iteration)
}

impl Hook for ScenarioHook<'_> {
    fn before_step(
        &mut self,
        t: f64,
        world: &mut World,
        robot: &crate::sim::RobotState,
        controller: &dyn Controller,
    ) -> HookAction {
        let position = robot.position;
        let before = self.event_log.len();
        let retry = self.retry_at.take();
        let applied = self.apply_due(t, world, Some(position));
        let sensed = self.sense(t, world, robot, controller);
        if let Some(cause) = sensed {
            return self.replan_now(t, world, position, "sensed", cause, 0);
        }
        let global = self.sensing.as_ref().is_none_or(|s| s.belief.is_none());
        if applied > 0 && global {
            // Global knowledge: is the rest of the path still free? The exact distance of
            // each segment from the robot's place on the path onwards to the colliders
            // (the validator's measure; parry's time-of-impact sweep called a taut path
            // along a wall's edge, 2.5008 from it, a hit at 2.5).
            let rest = controller.remaining();
            let inflation = self.robot.inflation();
            if rest
                .windows(2)
                .any(|s| world.segment_clearance(s[0], s[1]) < inflation.max(1e-4))
            {
                let cause = self.event_log[before..]
                    .iter()
                    .map(|e| format!("{} {}", e.kind, e.obstacle))
                    .collect::<Vec<_>>()
                    .join(", ");
                for e in &mut self.event_log[before..] {
                    e.blocked_path = true;
                }
                return self.replan_now(t, world, position, "event", cause, 0);
            }
        } else if applied == 0 {
            match retry {
                Some((at, n, trigger, cause)) if t >= at => {
                    return self.replan_now(t, world, position, trigger, cause, n);
                }
                Some(r) => self.retry_at = Some(r),
                None => {}
            }
        }
        self.monitor(t, world, position, controller)
    }
}

impl ScenarioHook<'_> {
    /// A scan when one is due; with a sensed map, the cause of a replan when a newly
    /// confirmed obstacle is in the way of the rest of the path.
    fn sense(
        &mut self,
        t: f64,
        world: &World,
        robot: &crate::sim::RobotState,
        controller: &dyn Controller,
    ) -> Option<String> {
        let s = self.sensing.as_mut()?;
        let sensor = s.sensor.as_ref()?;
        if t + 1e-6 < s.next_scan {
            return None;
        }
        s.next_scan += 1.0 / sensor.rate_hz;
        match s.belief.as_mut() {
            Some(b) => {
                let scan = b.scan(world, sensor, (robot.position, robot.heading), t);
                s.last_unknown = scan.unknown;
                if scan.confirmed.is_empty() {
                    return None;
                }
                let rest = controller.remaining();
                b.blocks(&scan.confirmed, &rest, s.reach).then(|| {
                    let names: Vec<String> = b
                        .log
                        .iter()
                        .rev()
                        .take(1)
                        .map(|r| r.obstacle.clone())
                        .collect();
                    format!("obstacle sensed on the path ({})", names.join(", "))
                })
            }
            None => None,
        }
    }

    /// The collision monitor: hold the robot (slow, or stop) while something the robot
    /// knows of (a mover with global knowledge, the last scan's unexplained hits with a
    /// sensed map) is within the stopping distance ahead on its path; replan
    /// (`blocked_ahead`) after `BLOCKED_WAIT` s held with a sensed map.
    fn monitor(
        &mut self,
        t: f64,
        world: &mut World,
        position: Vec2,
        controller: &dyn Controller,
    ) -> HookAction {
        let Some(s) = self.sensing.as_mut() else {
            return HookAction::Continue;
        };
        let watching = match &s.belief {
            Some(_) => !s.last_unknown.is_empty(),
            None => !world.movers.is_empty(),
        };
        // Nothing to watch for (the common case): no copy of the rest of the path.
        let rest = if watching {
            controller.remaining()
        } else {
            Vec::new()
        };
        let zone = (s.stop_distance, 2.0 * s.stop_distance);
        let cap = match (&s.belief, &s.footprint) {
            _ if !watching => None,
            (_, Some((fp, safety))) => {
                let points = s.belief.as_ref().map(|_| s.last_unknown.as_slice());
                super::sensing::monitor_cap(&rest, zone, s.reach, s.cruise, |piece, _| {
                    footprint_near(world, fp, *safety, piece, points)
                })
            }
            (Some(_), None) => {
                super::sensing::monitor_cap(&rest, zone, s.reach, s.cruise, |piece, r| {
                    super::sensing::point_near(&s.last_unknown, piece, r)
                })
            }
            (None, None) if !world.movers.is_empty() => {
                super::sensing::monitor_cap(&rest, zone, s.reach, s.cruise, |piece, r| {
                    movers_near(world, piece, r)
                })
            }
            (None, None) => None,
        };
        match (cap, s.held_since) {
            (Some(0.0), None) => s.held_since = Some(t),
            (Some(v), Some(since)) if v > 0.0 => {
                s.stops.push(StopRecord {
                    t: since,
                    duration: t - since,
                    reason: "obstacle_ahead".into(),
                });
                s.held_since = None;
            }
            (None, Some(since)) => {
                s.stops.push(StopRecord {
                    t: since,
                    duration: t - since,
                    reason: "obstacle_ahead".into(),
                });
                s.held_since = None;
            }
            _ => {}
        }
        if let (Some(since), Some(b)) = (s.held_since, s.belief.as_mut())
            && t - since.max(s.last_replan_hold) >= BLOCKED_WAIT
        {
            // Held long enough: what is in the way is taken as an obstacle, and the robot
            // looks for another way.
            s.last_replan_hold = t;
            b.confirm_points(&s.last_unknown);
            let cause = format!("held for {:.1} s", t - since);
            return self.replan_now(t, world, position, "blocked_ahead", cause, 0);
        }
        match cap {
            Some(v) => HookAction::Hold(v),
            None => HookAction::Continue,
        }
    }

    /// Replan now; on failure try again every half second, up to 10 times (the robot may be
    /// inside a new obstacle that rapier is pushing it out of), then give up.
    fn replan_now(
        &mut self,
        t: f64,
        world: &mut World,
        position: Vec2,
        trigger: &'static str,
        cause: String,
        tries: usize,
    ) -> HookAction {
        // The settings were checked before the run: a planner that cannot be built stops it.
        let Ok((r, _grid)) = self.plan(world, position) else {
            return HookAction::Stop;
        };
        self.replans.push(ReplanRecord {
            t,
            trigger: trigger.into(),
            cause: cause.clone(),
            retry: tries,
            x: position.x,
            y: position.y,
            warm: r.report.warm_started,
            found: r.report.found,
            length: r.report.length,
            plan_ms: r.report.plan_ms,
            iterations_to_valid: iterations_to_valid(&r),
            path: r.report.path.points.clone(),
        });
        if r.report.found {
            HookAction::NewPath(r.report.path.points)
        } else if tries < 10 {
            self.retry_at = Some((t + 0.5, tries + 1, trigger, cause));
            HookAction::Continue
        } else {
            HookAction::Stop
        }
    }
}

/// Whether a mover's collider, where it is now, is within `r` of the polyline.
/// Whether the footprint `fp`, swept along `path` (facing along it, turning in place at
/// its corners), comes within `safety` of a mover, or with `points` (a sensed map's
/// unexplained hits) of one of them.
fn footprint_near(
    world: &World,
    fp: &crate::world::Footprint,
    safety: f64,
    path: &[Vec2],
    points: Option<&[Vec2]>,
) -> bool {
    use rapier2d::parry::shape::Ball;
    let moves: Vec<crate::world::motion::Move> = crate::planner::footprint::path_moves(path)
        .into_iter()
        .map(|(_, m)| m)
        .collect();
    let dot = Ball::new(1e-9);
    // Only what is within the footprint's reach of the piece can meet it.
    let Some(&first) = path.first() else {
        return false;
    };
    let (lo, hi) = path
        .iter()
        .fold((first, first), |(a, b), &p| (a.min(p), b.max(p)));
    let reach = Vec2::splat(fp.circumscribed_radius() + safety + 1e-9);
    let (lo, hi) = (lo - reach, hi + reach);
    let inside = |a: Vec2, b: Vec2| !(a.x > hi.x || a.y > hi.y || b.x < lo.x || b.y < lo.y);
    match points {
        Some(pts) => pts.iter().filter(|p| inside(**p, **p)).any(|p| {
            let at = Pose2::translation(p.x, p.y);
            moves
                .iter()
                .any(|m| world.footprint_meets(fp, m, safety, (&dot, &at)))
        }),
        None => world.movers.iter().any(|&(_, h)| {
            world.physics.colliders.get(h).is_some_and(|co| {
                let b = co.compute_aabb();
                inside(b.mins, b.maxs)
                    && moves
                        .iter()
                        .any(|m| world.footprint_meets(fp, m, safety, (co.shape(), co.position())))
            })
        }),
    }
}

fn movers_near(world: &World, path: &[Vec2], r: f64) -> bool {
    use rapier2d::parry::query;
    use rapier2d::parry::shape::Segment;
    world.movers.iter().any(|&(_, h)| {
        let Some(co) = world.physics.colliders.get(h) else {
            return false;
        };
        path.windows(2).any(|w| {
            let seg = Segment::new(w[0], w[1]);
            query::distance(&Pose2::IDENTITY, &seg, co.position(), co.shape())
                .is_ok_and(|d| d.distance <= r)
        })
    })
}
