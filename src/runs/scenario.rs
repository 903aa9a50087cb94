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

use std::path::{Path, PathBuf};
use std::time::Instant;

use rapier2d::parry::shape::Ball;
use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::math::{Pose2, Vec2};
use crate::planner::{self, ColonyMemory, HacoConfig, PlanResult};
use crate::sim::{Controller, Hook, HookAction};
use crate::world::file::{
    Ctx, RawMover, RawObstacle, RawRobot, Xy, dynamic_into, obstacle, robot_into, toml_error,
};
use crate::world::{Obstacle, World};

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
        angle_deg: Option<f32>,
    },
}

/// One timed what-if event (an `[[events]]` entry of a scenario file).
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Simulation time, s; 0 = before planning.
    pub at: f32,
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
    let mut order: Vec<(usize, f32)> = Vec::new();
    for (i, e) in raw.events.iter().enumerate() {
        let at = *e.get_ref().at.get_ref();
        if !(at.is_finite() && (0.0..=1e9).contains(&at)) {
            return Err(ctx.err(
                e.get_ref().at.span(),
                format!("events[{i}]: at: must be a finite time >= 0 and at most 1e9 s, got {at}"),
            ));
        }
        order.push((i, at as f32));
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
    at: f32,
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
    at: f32,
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
        Some(a) => Some(*a.get_ref() as f32),
        None => None,
    };
    Ok(Action::Move {
        name: n.clone(),
        center,
        angle_deg,
    })
}

/// How a replan starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Replan {
    /// Keep the colony's pheromone; reset only the cells the change touched.
    Warm,
    /// Start afresh.
    Cold,
}

/// An event as it happened.
#[derive(Debug, Clone, Serialize)]
pub struct EventRecord {
    /// The event's time from the file, simulated seconds (applied at the first step at or
    /// after it; 0 before planning).
    pub t: f32,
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
    pub t: f32,
    /// What made the robot replan.
    pub trigger: String,
    /// Whether this replan started warm: `--replan warm`, a colony algorithm, and the
    /// remembered pheromone fitted the colony's moves (false for `--replan cold` and for the
    /// grid baselines, which keep no pheromone).
    pub warm: bool,
    /// Whether a path was found; if not, the robot tries again every 0.5 s, up to 10 times.
    pub found: bool,
    /// Length of the new path from the robot's position, world units; null when none was
    /// found.
    pub length: Option<f32>,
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
    /// The planner settings of every plan and replan.
    pub config: HacoConfig,
    /// Whether replans start warm or cold.
    pub replan: Replan,
    /// The pheromone the last colony plan left, for warm replans; `None` before the first
    /// colony plan.
    pub memory: Option<ColonyMemory>,
    /// Where every plan heads, world coordinates.
    pub goal: Vec2,
    /// Robot radius, world units: whether an event lands on the robot, and which nearby cell a
    /// replan from too close to an obstacle may start from.
    pub robot_radius: f32,
    /// Every event applied, in order.
    pub event_log: Vec<EventRecord>,
    /// Every replan, in order.
    pub replans: Vec<ReplanRecord>,
    /// A replan that failed (the robot inside a new obstacle, say) is retried from here on.
    retry_at: Option<(f32, usize, String)>,
}

impl<'e> ScenarioHook<'e> {
    /// A hook that has applied none of `events` yet; `goal` and `robot_radius` as the fields.
    pub fn new(
        events: &'e [Event],
        config: HacoConfig,
        replan: Replan,
        goal: Vec2,
        robot_radius: f32,
    ) -> Self {
        ScenarioHook {
            events,
            next: 0,
            config,
            replan,
            memory: None,
            goal,
            robot_radius,
            event_log: Vec::new(),
            replans: Vec::new(),
            retry_at: None,
        }
    }

    /// Apply the events at t = 0 before the first plan, as far as the first that would land
    /// on the robot standing at `start`: that one and those after it wait for the run's first
    /// step, where they are what an event at t = 0.001 is (a collision on the robot, then a
    /// replan), not a start blocked before planning (issue #12). Returns how many it applied.
    pub fn apply_initial(&mut self, world: &mut World, start: Vec2) -> usize {
        let mut n = 0;
        while let Some(e) = self.events.get(self.next).filter(|e| e.at <= 1e-6) {
            let lands = match &e.action {
                Action::Add(o) => world.shape_touches_disc(&o.shape, start, self.robot_radius),
                Action::Move {
                    name,
                    center,
                    angle_deg,
                } => world.find_obstacle(name).is_some_and(|i| {
                    let shape = world.moved_shape(i, *center, *angle_deg);
                    world.shape_touches_disc(&shape, start, self.robot_radius)
                }),
                Action::Remove(_) => false,
            };
            if lands {
                break;
            }
            n += self.apply_next(world, None);
        }
        n
    }

    /// Apply every event due by `t`; `robot`: where the robot stands, to say whether an event
    /// lands on it.
    pub fn apply_due(&mut self, t: f32, world: &mut World, robot: Option<Vec2>) -> usize {
        let mut n = 0;
        while self.next < self.events.len() && self.events[self.next].at <= t + 1e-6 {
            n += self.apply_next(world, robot);
        }
        n
    }

    /// Apply the next event.
    fn apply_next(&mut self, world: &mut World, robot: Option<Vec2>) -> usize {
        {
            let e = &self.events[self.next];
            self.next += 1;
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
                    let disc = Ball::new(self.robot_radius.max(1e-3));
                    world
                        .query()
                        .intersect_shape(Pose2::translation(p.x, p.y), &disc)
                        .any(|(hh, _)| hh == h)
                }
                _ => false,
            };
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

    /// Plan from `start` on the world as it is now, warm or cold.
    pub fn plan(&mut self, world: &World, start: Vec2) -> (PlanResult, Grid) {
        let t = Instant::now();
        let grid = Grid::from_world(world);
        let grid_ms = t.elapsed().as_secs_f64() * 1e3;
        if self.replan == Replan::Cold {
            self.memory = None;
        }
        let mut r = planner::plan_with_memory(
            world,
            &grid,
            start,
            self.goal,
            &self.config,
            grid_ms,
            &mut self.memory,
        );
        if !r.report.found {
            // Replanning from where the robot stands, which may be closer to an obstacle
            // than radius + safety (pure pursuit cuts corners): start from the nearest free
            // cell the bare robot reaches, then prepend the robot's position.
            if let Some(c) = nearest_reachable_cell(world, &grid, start, self.robot_radius) {
                let mut r2 = planner::plan_with_memory(
                    world,
                    &grid,
                    c,
                    self.goal,
                    &self.config,
                    grid_ms,
                    &mut self.memory,
                );
                if r2.report.found {
                    // The failed first attempt's time is part of this replan.
                    r2.report.search_ms += r.report.search_ms;
                    r2.report.plan_ms += r.report.search_ms;
                    r2.report.path.points.insert(0, start);
                    r2.report.length = Some(r2.report.path.length());
                    r2.report.start = [start.x, start.y];
                    r = r2;
                }
            }
        }
        (r, grid)
    }
}

fn nearest_reachable_cell(world: &World, grid: &Grid, p: Vec2, radius: f32) -> Option<Vec2> {
    let own = grid.cell_of(p)?;
    let mut best: Option<(f32, Vec2)> = None;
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
        t: f32,
        world: &mut World,
        robot: &crate::sim::RobotState,
        controller: &dyn Controller,
    ) -> HookAction {
        let position = robot.position;
        let before = self.event_log.len();
        let retry = self.retry_at.take();
        let applied = self.apply_due(t, world, Some(position));
        if applied == 0 {
            match retry {
                Some((at, n, trigger)) if t >= at => {
                    return self.replan_now(t, world, position, trigger, n);
                }
                Some(r) => {
                    self.retry_at = Some(r);
                    return HookAction::Continue;
                }
                None => return HookAction::Continue,
            }
        }
        // Global knowledge: is the rest of the path still free? The exact sweep of the disc
        // grown by safety, from the robot's place on the path onwards.
        let rest = controller.remaining();
        let inflation = world.inflation();
        if world.path_hit(&rest, inflation).is_none() {
            return HookAction::Continue;
        }
        let trigger = self.event_log[before..]
            .iter()
            .map(|e| format!("{} {}", e.kind, e.obstacle))
            .collect::<Vec<_>>()
            .join(", ");
        for e in &mut self.event_log[before..] {
            e.blocked_path = true;
        }
        self.replan_now(
            t,
            world,
            position,
            format!("path blocked after: {trigger}"),
            0,
        )
    }
}

impl ScenarioHook<'_> {
    /// Replan now; on failure try again every half second, up to 10 times (the robot may be
    /// inside a new obstacle that rapier is pushing it out of), then give up.
    fn replan_now(
        &mut self,
        t: f32,
        world: &mut World,
        position: Vec2,
        trigger: String,
        tries: usize,
    ) -> HookAction {
        let (r, _grid) = self.plan(world, position);
        let shown = if tries == 0 {
            trigger.clone()
        } else {
            format!("retry {tries}: {trigger}")
        };
        self.replans.push(ReplanRecord {
            t,
            trigger: shown,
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
            self.retry_at = Some((t + 0.5, tries + 1, trigger));
            HookAction::Continue
        } else {
            HookAction::Stop
        }
    }
}
