//! The simulation: a robot, a dynamic rapier body, follows a path with a [`Controller`];
//! parry checks every step for collisions and clearance.
//!
//! Each step (fixed `dt`): the controller's (v, vy, ω) become the drive's velocities within
//! its limits ([`DriveModel::step`]: a differential drive's wheel speeds,
//! [`DiffDrive::limit`]; a car's speed and steering angle; an omnidirectional base's
//! velocities), those become the body's velocities, rapier steps (contacts with static
//! colliders push back, as walls do), and then the robot disc is tested against the static
//! colliders through the query pipeline.

mod control;
pub mod robot;

use std::sync::mpsc;
use std::time::Instant;

use rapier2d::parry::shape::{Ball, SharedShape};
use rapier2d::prelude::*;
use serde::Serialize;

use crate::math::{Pose2, Vec2};
use crate::world::{RobotSpec, World};
pub use control::{
    Command, Controller, FOOTPRINT_CORNER_DEG, HolonomicPursuit, PurePursuit, PurePursuitParams,
    RobotState,
};
pub use robot::{Ackermann, CarState, DiffDrive, DriveModel, DriveState, Omni};

/// [`SimConfig::stall_time`]'s default, seconds.
pub const DEFAULT_STALL_TIME: f64 = 30.0;

/// A run keeps at most this many trajectory samples (2^20, about 56 MB): a longer run keeps
/// every second step's, then every fourth's, and so on ([`SimOutcome::trajectory_stride`]),
/// so that its memory stays bounded whatever `--max-time` allows.
pub const MAX_TRAJECTORY_SAMPLES: usize = 1 << 20;

/// Run settings.
#[derive(Debug, Clone, Serialize)]
pub struct SimConfig {
    /// Fixed time step, seconds (default 1/60).
    pub dt: f64,
    /// Give up after this much simulated time; `None`: 10 s + 3 x the path length at
    /// cruise speed (+ 3 s for each corner a footprint robot turns in place at).
    pub max_time: Option<f64>,
    /// End the run at the first collision.
    pub stop_on_collision: bool,
    /// End the run when progress along the path has not grown by a tenth of the robot's
    /// scale for this long, seconds (default 5).
    pub stuck_time: f64,
    /// End the run [`EndReason::Stalled`] when the robot has not moved a tenth of its scale
    /// for this long, seconds (default 30), whatever kept it: a collision monitor holding
    /// it behind a mover that never leaves, or replans that each give it the same blocked
    /// path. Waiting does not count as stuck ([`SimConfig::stuck_time`]); waiting forever is
    /// stalled (issue #41: with `--max-time 1e12` such a run never ended).
    pub stall_time: f64,
    /// Most trajectory samples kept ([`MAX_TRAJECTORY_SAMPLES`] by default); beyond, every
    /// second step's, then every fourth's, ...
    pub max_trajectory_samples: usize,
    /// Where the run must end and within what distance (issue #13): when the controller
    /// reaches the end of its path farther than this from it, the run ends
    /// [`EndReason::PathEndedShort`]. `None`: the path's end is the goal (a planned path).
    #[serde(skip)]
    pub goal: Option<(Vec2, f64)>,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: 1.0 / 60.0,
            max_time: None,
            stop_on_collision: false,
            stuck_time: 5.0,
            stall_time: DEFAULT_STALL_TIME,
            max_trajectory_samples: MAX_TRAJECTORY_SAMPLES,
            goal: None,
        }
    }
}

/// One run of a robot along a path (issue #14): its drive (differential, car-like or
/// omnidirectional, issue #36) and that drive's follower ([`Vehicle::follower`]) from a
/// [`RobotSpec`] (the world's `[robot]` table unless [`Simulation::with_robot`] gives
/// another) with their defaults ([`Vehicle::controller_params`], or
/// [`Simulation::with_controller`]'s), stepped by rapier and checked by parry every step.
///
/// The robot and the controller's settings are values the simulation holds: the world only
/// lends its colliders (and the body it steps, for the run), and its `[robot]` table is
/// never written (issue #34: it used to be swapped in and out for the run).
pub struct Simulation<'w> {
    world: &'w mut World,
    path: Vec<Vec2>,
    config: SimConfig,
    robot: RobotSpec,
    controller: Option<PurePursuitParams>,
}

impl<'w> Simulation<'w> {
    /// A run of `world`'s robot along `path` with `config`; nothing moves until
    /// [`Simulation::run`].
    pub fn new(world: &'w mut World, path: &crate::path::Path, config: SimConfig) -> Self {
        let robot = world.spec.robot.clone();
        Simulation {
            world,
            path: path.points.clone(),
            config,
            robot,
            controller: None,
        }
    }

    /// Drive `robot` instead of the world file's own (checked as a `[robot]` table is).
    ///
    /// ```
    /// use antnav::{PlanConfig, Planner, RobotSpec, SimConfig, Simulation, World};
    /// let mut world = World::from_file(std::path::Path::new("worlds/paper.toml"))?;
    /// let robot = RobotSpec::disc(1.0, 0.2);
    /// let plan = Planner::for_robot(&world, robot.clone(), PlanConfig::default())?
    ///     .plan(world.start(), world.goal())
    ///     .expect("a path");
    /// let run = Simulation::new(&mut world, &plan.path, SimConfig::default())
    ///     .with_robot(robot)?
    ///     .run();
    /// assert!(run.reached_goal() && run.collisions().is_empty());
    /// assert_eq!(world.spec.robot.radius, 3.0); // the file's robot, as it was
    /// # Ok::<(), antnav::Error>(())
    /// ```
    pub fn with_robot(mut self, robot: RobotSpec) -> crate::error::Result<Self> {
        robot.check()?;
        self.robot = robot;
        Ok(self)
    }

    /// Follow the path with these pure-pursuit settings instead of the defaults scaled to
    /// the robot ([`PurePursuitParams::scaled`]); their `desired_speed` also sets the
    /// default time limit ([`SimConfig::max_time`]).
    pub fn with_controller(mut self, params: PurePursuitParams) -> Self {
        self.controller = Some(params);
        self
    }

    /// Drive the path to its end (or the time limit, a collision with
    /// `stop_on_collision`, or no progress).
    pub fn run(self) -> SimOutcome {
        if self.path.is_empty() {
            return SimOutcome::empty();
        }
        let vehicle = Vehicle::from_spec(&self.robot, self.world.spec.cell);
        let params = self
            .controller
            .unwrap_or_else(|| vehicle.controller_params());
        let speed = params.desired_speed;
        let mut controller = vehicle.follower(self.path.clone(), params);
        let (world, config) = (self.world, &self.config);
        run_vehicle(
            world,
            &self.path,
            vehicle,
            controller.as_mut(),
            config,
            speed,
            None,
        )
    }
}

/// The robot a run drives, as values (issue #34): its drive, the length it
/// measures progress and stillness in (a tenth of it counts as moving), and its heading at
/// the start. [`Vehicle::from_spec`] builds one from a [`RobotSpec`]; a run given one never
/// reads the world's `[robot]` table.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Wheels, limits and the disc's radius: the differential drive's limits, and the disc
    /// of every drive (kept whatever the model, as the callers that pass a [`DiffDrive`]
    /// read it).
    pub drive: DiffDrive,
    /// How the body moves (issue #36): [`DriveModel::Diff`] (with `drive`'s limits), a
    /// car, or an omnidirectional base.
    pub model: DriveModel,
    /// The robot's length scale ([`robot::scale`]): its radius, or the cell for a point.
    pub scale: f64,
    /// Initial heading, degrees counter-clockwise from +x; `None`: along the path's first
    /// segment.
    pub start_heading_deg: Option<f64>,
    /// The body's outline (issue #35); `None`: the disc of the drive's radius.
    pub footprint: Option<crate::world::Footprint>,
}

impl Vehicle {
    /// The robot `spec` describes on a world of planning cell `cell` (the scale of a point
    /// robot), its drive's left-out values at their defaults ([`DiffDrive::from_spec`]).
    pub fn from_spec(spec: &RobotSpec, cell: f64) -> Self {
        let scale = robot::scale(spec, cell);
        Vehicle {
            drive: DiffDrive::from_spec(spec, cell),
            model: DriveModel::from_spec(spec, scale),
            scale,
            start_heading_deg: spec.start_heading_deg,
            footprint: spec.footprint.clone(),
        }
    }

    /// `drive` as the world's `[robot]` table places and scales it: what [`run`],
    /// [`run_with_hook`] and [`Run::start`] drive, for the callers that keep their robot
    /// in the world.
    fn of_world(world: &World, drive: &DiffDrive) -> Self {
        Vehicle {
            drive: drive.clone(),
            ..Vehicle::from_spec(&world.spec.robot, world.spec.cell)
        }
    }

    /// The top speed along the heading (a differential drive's top wheel speed), of which
    /// the controller cruises at a fraction.
    pub fn top_speed(&self) -> f64 {
        self.model.top_speed(&self.drive)
    }

    /// The top acceleration along the heading (a differential drive's wheel's).
    pub fn top_accel(&self) -> f64 {
        self.model.top_accel(&self.drive)
    }

    /// The controller's defaults for this robot: [`PurePursuitParams::scaled`] to its scale
    /// and top speed; a footprint robot that turns in place turns at its path's corners (it
    /// drives the motions its plan was checked for); a car gets its minimum turning radius
    /// and whether it may reverse.
    pub fn controller_params(&self) -> PurePursuitParams {
        let mut p = PurePursuitParams::scaled(self.scale, self.top_speed());
        match &self.model {
            DriveModel::Ackermann(car) => {
                p.min_turning_radius = Some(car.min_turning_radius());
                p.reverse = car.reverse;
            }
            DriveModel::Diff if self.footprint.is_some() => {
                p.rotate_at_corners_deg = Some(control::FOOTPRINT_CORNER_DEG);
            }
            _ => {}
        }
        p
    }

    /// The path follower of this robot's drive with `params`: [`PurePursuit`] for a
    /// differential drive or a car, [`HolonomicPursuit`] for an omnidirectional base.
    pub fn follower(&self, path: Vec<Vec2>, params: PurePursuitParams) -> Box<dyn Controller> {
        match self.model {
            DriveModel::Omni(_) => Box::new(HolonomicPursuit::new(path, params)),
            _ => Box::new(PurePursuit::new(path, params)),
        }
    }
}

impl SimOutcome {
    /// Whether the run ended at the goal.
    pub fn reached_goal(&self) -> bool {
        self.reached_goal
    }

    /// Every collision, in order.
    pub fn collisions(&self) -> &[Collision] {
        &self.collisions
    }

    /// The outcome of a run with nothing to drive.
    fn empty() -> SimOutcome {
        SimOutcome {
            reached_goal: false,
            end_reason: EndReason::Stuck,
            time_s: 0.0,
            distance: 0.0,
            steps: 0,
            collisions: Vec::new(),
            min_clearance: f64::MAX,
            max_tracking_error: 0.0,
            contact_events: 0,
            sim_ms: 0.0,
            trajectory: Vec::new(),
            drive_trace: Vec::new(),
            trajectory_stride: 1,
        }
    }
}

/// One collision: the robot disc started touching an obstacle.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Collision {
    /// Simulated time the contact began, seconds.
    pub t: f64,
    /// x of the robot centre at that moment, world units.
    pub x: f64,
    /// y of the robot centre at that moment, world units.
    pub y: f64,
    /// The obstacle's name, `#index`, or `border`.
    pub obstacle: String,
    /// Whether it was a moving obstacle (a `[[movers]]` entry).
    pub moving: bool,
    /// Speed of the robot relative to the obstacle at that moment, world units per second
    /// (the robot's own speed for a static one; an obstacle walking into a stopped robot
    /// has its own).
    pub relative_speed: f64,
}

/// One row of the trajectory.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Sample {
    /// Simulated time, seconds (0 for the start, then one sample per step).
    pub t: f64,
    /// x of the robot centre, world units.
    pub x: f64,
    /// y of the robot centre, world units.
    pub y: f64,
    /// Heading, radians, counter-clockwise from +x.
    pub heading: f64,
    /// Forward speed set on the body this step (the command within the wheel limits), world
    /// units per second.
    pub v: f64,
    /// Turn rate set on the body this step, radians per second, counter-clockwise positive.
    pub omega: f64,
    /// Distance from the robot centre to the nearest obstacle or border.
    pub clearance: f64,
}

/// What a row of the trajectory says of a drive other than the differential one (issue
/// #36), kept beside it ([`SimOutcome::drive_trace`]) so that the trajectory's CSV columns
/// stay as they are.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Default)]
pub struct DriveSample {
    /// Sideways speed set on the body this step, robot frame, left positive (an
    /// omnidirectional base's; 0 for the others), world units per second.
    pub vy: f64,
    /// A car's steering angle this step, radians (0 for the others): its driven curvature
    /// is ±tan(steer) / axle_distance.
    pub steer: f64,
}

/// Why a run ended (`end_reason` in the JSON).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// The controller reached the end of the path within its goal tolerance (and that end is
    /// the goal, where [`SimConfig::goal`] names one).
    GoalReached,
    /// The simulated time reached the run's limit ([`SimConfig::max_time`]).
    MaxTime,
    /// Progress along the path stalled for [`SimConfig::stuck_time`]; also a run with no path
    /// to drive.
    Stuck,
    /// The robot did not move for [`SimConfig::stall_time`] although it was waiting (held by
    /// its collision monitor, or replanning onto the same blocked way).
    Stalled,
    /// The robot touched an obstacle and [`SimConfig::stop_on_collision`] was set.
    Collision,
    /// A replan after a what-if event found no path.
    Blocked,
    /// The robot reached the end of a given path, and that end is not the goal.
    PathEndedShort,
}

impl EndReason {
    /// The name the JSON uses for it (`goal_reached`, `path_ended_short`, ...).
    pub fn name(self) -> &'static str {
        match self {
            EndReason::GoalReached => "goal_reached",
            EndReason::MaxTime => "max_time",
            EndReason::Stuck => "stuck",
            EndReason::Stalled => "stalled",
            EndReason::Collision => "collision",
            EndReason::Blocked => "blocked",
            EndReason::PathEndedShort => "path_ended_short",
        }
    }
}

/// What a run measured.
#[derive(Debug, Clone, Serialize)]
pub struct SimOutcome {
    /// Whether the run ended `goal_reached`.
    pub reached_goal: bool,
    /// Why the run ended.
    pub end_reason: EndReason,
    /// Simulated time at the end of the run, seconds.
    pub time_s: f64,
    /// Distance travelled.
    pub distance: f64,
    /// Steps of `dt` simulated.
    pub steps: usize,
    /// Every collision, in order: one each time the disc starts touching an obstacle.
    pub collisions: Vec<Collision>,
    /// Smallest distance from the robot centre to any obstacle or border over the run: to
    /// the static ones along the whole motion (each step's chord, exactly), to movers at the
    /// samples; the robot touched nothing while this stays above its radius (touches between
    /// samples are in `collisions` either way).
    pub min_clearance: f64,
    /// Largest distance from the robot centre to the planned path.
    pub max_tracking_error: f64,
    /// Collision-start events reported by rapier's narrow phase (a cross-check of
    /// `collisions`, which come from parry queries).
    pub contact_events: usize,
    /// Wall time of the run, ms.
    pub sim_ms: f64,
    /// One sample per step, the start first (not in the JSON; `simulate --trajectory` writes
    /// it as CSV); every `trajectory_stride`-th step's in a run of more than
    /// [`MAX_TRAJECTORY_SAMPLES`] steps.
    #[serde(skip)]
    pub trajectory: Vec<Sample>,
    /// The drive's side of each sample of `trajectory`, index for index (not in the JSON):
    /// the sideways speed and the steering angle.
    #[serde(skip)]
    pub drive_trace: Vec<DriveSample>,
    /// 1, or the steps between two kept samples of a run too long to keep every one.
    pub trajectory_stride: usize,
}

/// What a [`Hook`] wants after looking at the world before a step.
pub enum HookAction {
    /// Carry on as before.
    Continue,
    /// Drive at most this fast this step (a collision monitor slowing down; 0 stops): the
    /// path stays, and time spent held does not count as stuck.
    Hold(f64),
    /// Follow this path from now on.
    NewPath(Vec<Vec2>),
    /// End the run (no way on).
    Stop,
}

/// Called before every step: the place for what-if events and replanning (issue #5).
pub trait Hook {
    /// Called at simulated time `t` (seconds) with the robot centre at `position`: may change
    /// the world, and says how the run goes on. A change that lands on the robot counts as a
    /// collision.
    fn before_step(
        &mut self,
        t: f64,
        world: &mut World,
        robot: &RobotState,
        controller: &dyn Controller,
    ) -> HookAction;
}

/// Drive `path` on `world` with `controller`. The robot body is added to the world's rapier
/// set for the run and removed afterwards. The robot is `drive` placed and scaled as the
/// world's `[robot]` table says ([`run_vehicle`] takes it as a value instead).
pub fn run(
    world: &mut World,
    path: &[Vec2],
    drive: &DiffDrive,
    controller: &mut dyn Controller,
    cfg: &SimConfig,
    cruise_speed: f64,
) -> SimOutcome {
    run_with_hook(world, path, drive, controller, cfg, cruise_speed, None)
}

/// [`run`] with a [`Hook`] called before every step.
pub fn run_with_hook(
    world: &mut World,
    path: &[Vec2],
    drive: &DiffDrive,
    controller: &mut dyn Controller,
    cfg: &SimConfig,
    cruise_speed: f64,
    hook: Option<&mut dyn Hook>,
) -> SimOutcome {
    let vehicle = Vehicle::of_world(world, drive);
    run_vehicle(world, path, vehicle, controller, cfg, cruise_speed, hook)
}

/// Drive `path` on `world` with `vehicle` and `controller`, `hook` (if any) called before
/// every step: [`run_with_hook`] with the robot a value, whatever the world's `[robot]`
/// table says (issue #34). `cruise_speed` sets the default time limit.
pub fn run_vehicle(
    world: &mut World,
    path: &[Vec2],
    vehicle: Vehicle,
    controller: &mut dyn Controller,
    cfg: &SimConfig,
    cruise_speed: f64,
    hook: Option<&mut dyn Hook>,
) -> SimOutcome {
    Run::start_vehicle(world, path, vehicle, controller, cfg, cruise_speed).drive_to_end(hook)
}

/// A run in progress (issue #14): the robot's rapier body in the world, its controller,
/// and the monitor of collisions, clearance, tracking and progress, advanced one fixed
/// step at a time by [`Run::step`] ([`run_with_hook`] is that loop) and ended by
/// [`Run::finish`], which takes the body out of the world again.
///
/// ```
/// use antnav::sim::{PurePursuit, PurePursuitParams, Run, SimConfig, Vehicle};
/// use antnav::{PlanConfig, Planner, World};
/// let mut world = World::from_file(std::path::Path::new("worlds/paper.toml"))?;
/// let path = Planner::new(&world, PlanConfig::default())?
///     .plan(world.start(), world.goal())
///     .expect("a path")
///     .path;
/// let vehicle = Vehicle::from_spec(&world.spec.robot, world.spec.cell);
/// let params = PurePursuitParams::scaled(vehicle.scale, vehicle.drive.max_wheel_speed);
/// let speed = params.desired_speed;
/// let mut controller = PurePursuit::new(path.points.clone(), params);
/// let config = SimConfig::default();
/// let mut run =
///     Run::start_vehicle(&mut world, &path.points, vehicle, &mut controller, &config, speed);
/// let mut steps = 0;
/// let end = loop {
///     if let Some(end) = run.step(None) {
///         break end;
///     }
///     steps += 1; // a caller's own work between steps: drawing, logging, a hook of its own
/// };
/// let outcome = run.finish(end);
/// assert!(outcome.reached_goal() && outcome.steps == steps);
/// # Ok::<(), antnav::Error>(())
/// ```
pub struct Run<'a> {
    world: &'a mut World,
    vehicle: Vehicle,
    controller: &'a mut dyn Controller,
    cfg: &'a SimConfig,
    cruise_speed: f64,
    body: RigidBodyHandle,
    robot_collider: ColliderHandle,
    events: ChannelEventCollector,
    contacts: mpsc::Receiver<CollisionEvent>,
    // The collector's other channels, kept open for the run.
    _forces: mpsc::Receiver<ContactForceEvent>,
    _tears: mpsc::Receiver<SoftBodyTearEvent>,
    monitor: Monitor,
    max_time: f64,
    t: f64,
    steps: usize,
    /// The drive's state (a differential drive's wheel speeds, a car's speed and steering
    /// angle, ...).
    drive_state: DriveState,
    /// The body's centre of mass in its frame, where it is off the reference point (the
    /// pose): a footprint not centred on it. `None` for a disc or a centred footprint.
    com: Option<Vec2>,
    pos: Vec2,
    heading: f64,
    t0: Instant,
}

impl<'a> Run<'a> {
    /// Put the robot at the start of `path` (heading from the world's `[robot]`, else along
    /// the path) and get ready to drive it with `controller` and `drive`'s limits, its
    /// scale the world's robot's ([`Run::start_vehicle`] takes the robot as a value).
    pub fn start(
        world: &'a mut World,
        path: &[Vec2],
        drive: &DiffDrive,
        controller: &'a mut dyn Controller,
        cfg: &'a SimConfig,
        cruise_speed: f64,
    ) -> Self {
        let vehicle = Vehicle::of_world(world, drive);
        Self::start_vehicle(world, path, vehicle, controller, cfg, cruise_speed)
    }

    /// Put `vehicle` at the start of `path` (its start heading, else along the path) and get
    /// ready to drive it with `controller`; the world's `[robot]` table is not read.
    pub fn start_vehicle(
        world: &'a mut World,
        path: &[Vec2],
        vehicle: Vehicle,
        controller: &'a mut dyn Controller,
        cfg: &'a SimConfig,
        cruise_speed: f64,
    ) -> Self {
        let t0 = Instant::now();
        let start = path[0];
        let heading0 = start_heading(vehicle.start_heading_deg, path);
        let radius = vehicle.drive.radius.max(1e-3);
        let max_time = cfg
            .max_time
            .unwrap_or_else(|| Self::limit_for(&vehicle, cruise_speed, 0.0, path));
        world.physics.integration_parameters.dt = cfg.dt;
        let (body, robot_collider) =
            spawn_robot(world, start, heading0, radius, vehicle.footprint.as_ref());
        let (cs, contacts) = mpsc::channel();
        let (fs, forces) = mpsc::channel();
        let (ss, tears) = mpsc::channel();
        let events = ChannelEventCollector::new(cs, fs, ss);
        // Reserved for a minute of steps at most: the duration is the user's (`--max-time
        // 1e12` once asked for petabytes up front), and a run stops long before it when
        // stuck.
        let capacity = ((max_time / cfg.dt) as usize).min(1 << 16) + 2;
        let mut monitor = Monitor::new(world, path, radius, heading0, capacity);
        if let Some(fp) = &vehicle.footprint {
            monitor.set_footprint(world, fp.clone(), path[0]);
        }
        monitor.max_samples = cfg.max_trajectory_samples;
        let drive_state = vehicle.model.rest();
        let com = world.physics.bodies[body].local_center_of_mass();
        let com = (com.length() > 1e-9 * vehicle.scale).then_some(com);
        Run {
            world,
            vehicle,
            controller,
            cfg,
            cruise_speed,
            body,
            robot_collider,
            events,
            contacts,
            _forces: forces,
            _tears: tears,
            monitor,
            max_time,
            t: 0.0,
            steps: 0,
            drive_state,
            com,
            pos: start,
            heading: heading0,
            t0,
        }
    }

    /// The default time limit of `path` from time `t`: 10 s + 3 x its length at cruise speed,
    /// and for a footprint robot (which stops to turn at its corners) 3 s for each corner.
    fn limit_for(vehicle: &Vehicle, cruise_speed: f64, t: f64, path: &[Vec2]) -> f64 {
        let len = crate::path::polyline_length(path);
        let corners = match vehicle.footprint {
            Some(_) => control::corners_of(path, control::FOOTPRINT_CORNER_DEG.to_radians()).len(),
            None => 0,
        };
        t + 10.0 + 3.0 * len / cruise_speed.max(1e-6) + 3.0 * corners as f64
    }

    /// Step until the run is over, `hook` (if any) called before every step, and finish it.
    fn drive_to_end(mut self, mut hook: Option<&mut dyn Hook>) -> SimOutcome {
        let end = loop {
            if let Some(end) = self.step(hook.as_deref_mut()) {
                break end;
            }
        };
        self.finish(end)
    }

    /// Simulated time so far, seconds.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The robot's centre and heading now.
    pub fn pose(&self) -> (Vec2, f64) {
        (self.pos, self.heading)
    }

    /// One fixed step: the end checks (goal, time limit, no progress), `hook` (events,
    /// replans), the controller's command within the wheel limits, rapier's step, and the
    /// monitor's checks. `Some(reason)` when the run is over (then call [`Run::finish`]).
    pub fn step<'r, 'h: 'r>(&mut self, hook: Option<&'r mut (dyn Hook + 'h)>) -> Option<EndReason> {
        let cfg = self.cfg;
        if let Some(end) = self.ended() {
            return Some(end);
        }
        let (t, pos, heading) = (self.t, self.pos, self.heading);
        let rb = &self.world.physics.bodies[self.body];
        // The reference point's velocity: rapier's linvel is the centre of mass's.
        let robot_vel = match self.com {
            Some(_) => rb.velocity_at_point(pos),
            None => rb.linvel(),
        };
        let v_now = robot_vel.dot(Vec2::new(heading.cos(), heading.sin()));
        let state = RobotState {
            position: pos,
            heading,
            v: v_now,
            vy: robot_vel.dot(Vec2::new(-heading.sin(), heading.cos())),
            margin: match self.monitor.footprint {
                Some(_) => self.monitor.clearance,
                None => self.monitor.clearance - self.vehicle.drive.radius,
            },
        };
        let cap = match hook {
            Some(h) => match self.consult(h, &state, robot_vel) {
                Ok(cap) => cap,
                Err(end) => return Some(end),
            },
            None => f64::INFINITY,
        };
        let mut cmd = self.controller.command(&state);
        // The speed over the ground: a car's backwards, an omnidirectional base's sideways
        // too (for a differential drive, v >= 0 and vy = 0: cmd.v itself).
        let speed = cmd.v.hypot(cmd.vy);
        if speed > cap {
            // Slowing down on a curve keeps its radius (and a sideways motion its direction).
            let f = if speed > 0.0 { cap / speed } else { 0.0 };
            cmd.v = if cmd.vy == 0.0 {
                cap * cmd.v.signum()
            } else {
                cmd.v * f
            };
            cmd.vy *= f;
            cmd.omega *= f;
        }
        if !self.world.movers.is_empty() {
            self.world.move_movers(t + cfg.dt);
        }
        let c = self
            .vehicle
            .model
            .step(&self.vehicle.drive, cmd, &mut self.drive_state, cfg.dt);
        let (sin, cos) = heading.sin_cos();
        let mut linvel = if c.vy == 0.0 {
            Vec2::new(heading.cos(), heading.sin()) * c.v
        } else {
            Vec2::new(cos * c.v - sin * c.vy, sin * c.v + cos * c.vy)
        };
        if let Some(com) = self.com {
            // rapier turns the body about its centre of mass, `com` off the reference point
            // (a footprint round a car's rear axle): the centre of mass then moves by the
            // chord its offset turns through, so that the reference point moves by
            // `linvel` * dt along the heading and the body turns by ω * dt about it.
            let turned = heading + c.omega * cfg.dt;
            let at = |h: f64| Vec2::new(h.cos(), h.sin()).rotate(com);
            linvel += (at(turned) - at(heading)) / cfg.dt;
        }
        let rb = &mut self.world.physics.bodies[self.body];
        rb.set_linvel(linvel, true);
        rb.set_angvel(c.omega, true);
        self.world.physics.step_with_events(&(), &self.events);
        self.steps += 1;
        self.t = self.steps as f64 * cfg.dt;
        let rb = &self.world.physics.bodies[self.body];
        let new_pos = rb.translation();
        self.heading = rb.rotation().angle();
        self.monitor.distance += new_pos.distance(pos);
        self.pos = new_pos;
        while let Ok(ev) = self.contacts.try_recv() {
            if let CollisionEvent::Started(a, b, _) = ev
                && (a == self.robot_collider || b == self.robot_collider)
            {
                self.monitor.contact_events += 1;
            }
        }
        let vel = self.world.physics.bodies[self.body].linvel();
        let new_collision = self.monitor.after_step(
            self.world,
            (pos, self.pos),
            self.heading,
            (t, self.t),
            (c, self.drive_state.steer()),
            self.controller.progress(),
            self.vehicle.scale,
            vel,
        );
        (new_collision && cfg.stop_on_collision).then_some(EndReason::Collision)
    }

    /// Why the run is over before this step, if it is: the end of the path reached (at the
    /// goal, or short of it), the time limit, no progress, or no motion for too long.
    fn ended(&self) -> Option<EndReason> {
        let cfg = self.cfg;
        if self.controller.goal_reached() {
            return Some(match cfg.goal {
                Some((g, tol)) if self.pos.distance(g) > tol => EndReason::PathEndedShort,
                _ => EndReason::GoalReached,
            });
        }
        if self.t >= self.max_time {
            return Some(EndReason::MaxTime);
        }
        if self.t - self.monitor.last_progress_t > cfg.stuck_time {
            return Some(EndReason::Stuck);
        }
        if self.t - self.monitor.moved_t > cfg.stall_time {
            return Some(EndReason::Stalled);
        }
        None
    }

    /// Ask `hook` how the run goes on with the robot in `state` (moving at `robot_vel`),
    /// and do it: the speed cap of this step (infinite but for a hold), or why the run
    /// ends (a stop, or a collision the hook's change caused with `stop_on_collision`).
    fn consult(
        &mut self,
        hook: &mut dyn Hook,
        state: &RobotState,
        robot_vel: Vec2,
    ) -> Result<f64, EndReason> {
        let (cfg, t, pos) = (self.cfg, self.t, self.pos);
        let mut cap = f64::INFINITY;
        let action = hook.before_step(t, self.world, state, &*self.controller);
        // What the hook changed may have landed on the robot: that is a collision now.
        let hit = self.monitor.after_change(self.world, pos, t, robot_vel);
        match action {
            HookAction::Continue => {}
            HookAction::Hold(v) => {
                cap = v.max(0.0);
                // Waiting for the way to clear is not being stuck.
                self.monitor.last_progress_t = t;
            }
            HookAction::NewPath(p) => {
                if cfg.max_time.is_none() {
                    // The default limit is the new path's from now, if that is later.
                    self.max_time =
                        self.max_time
                            .max(Self::limit_for(&self.vehicle, self.cruise_speed, t, &p));
                }
                self.controller.set_path(p.clone());
                self.monitor.new_path(p, t);
            }
            HookAction::Stop => return Err(EndReason::Blocked),
        }
        if hit && cfg.stop_on_collision {
            return Err(EndReason::Collision);
        }
        Ok(cap)
    }

    /// End the run for `end`: the robot's body leaves the world, and the monitor's record
    /// is the outcome.
    pub fn finish(self, end: EndReason) -> SimOutcome {
        self.world
            .physics
            .remove_body_with_colliders(self.body, true);
        self.world.refresh();
        let ms = self.t0.elapsed().as_secs_f64() * 1e3;
        self.monitor.outcome(end, self.t, self.steps, ms)
    }
}

/// The robot's heading at the start: its `start_heading_deg`, else along the path's first
/// segment of some length.
fn start_heading(start_heading_deg: Option<f64>, path: &[Vec2]) -> f64 {
    let start = path[0];
    match start_heading_deg {
        Some(deg) => deg.to_radians(),
        None => path
            .iter()
            .find(|p| p.distance(start) > 1e-6)
            .map(|p| (*p - start).y.atan2((*p - start).x))
            .unwrap_or(0.0),
    }
}

/// The robot as a rapier body that never sleeps and reports its contacts: a dynamic disc,
/// or the footprint's convex pieces (issue #35).
fn spawn_robot(
    world: &mut World,
    start: Vec2,
    heading: f64,
    radius: f64,
    footprint: Option<&crate::world::Footprint>,
) -> (RigidBodyHandle, ColliderHandle) {
    let body = world.physics.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(start)
            .rotation(heading)
            .can_sleep(false),
    );
    let builder = match footprint {
        Some(fp) => ColliderBuilder::new(footprint_shape(fp)),
        None => ColliderBuilder::ball(radius),
    };
    let collider = world.physics.insert_collider(
        builder
            .friction(0.0)
            .restitution(0.0)
            .active_events(ActiveEvents::COLLISION_EVENTS),
        Some(body),
    );
    (body, collider)
}

/// What a run watches at every step: collisions with the static colliders (parry, through
/// the query pipeline), rapier's contact events, clearance, tracking error, progress along
/// the path (for "stuck"), and the trajectory.
struct Monitor {
    disc: Ball,
    /// A footprint robot's outline, its shape (robot frame), and its heading at the last
    /// sample: collisions and clearance are the footprint's.
    footprint: Option<(crate::world::Footprint, SharedShape)>,
    heading: f64,
    touching: Vec<ColliderHandle>,
    collisions: Vec<Collision>,
    contact_events: usize,
    clearance: f64,
    min_clearance: f64,
    max_tracking: f64,
    best_progress: f64,
    last_progress_t: f64,
    distance: f64,
    /// The path being followed (replaced on a replan), for the tracking error.
    tracked: Vec<Vec2>,
    trajectory: Vec<Sample>,
    /// Steps between two kept samples (doubled each time the trajectory fills up), and the
    /// steps since the last kept one.
    stride: usize,
    since_kept: usize,
    max_samples: usize,
    /// The drive's side of each kept sample ([`DriveSample`]), index for index.
    drive_trace: Vec<DriveSample>,
    /// The last sample, when the stride skipped it: the trajectory still ends at the end.
    skipped: Option<(Sample, DriveSample)>,
    /// Where the robot was when it last moved a tenth of its scale, and when (for
    /// [`EndReason::Stalled`]).
    moved_from: Vec2,
    moved_t: f64,
}

impl Monitor {
    /// Watching from the path's start, where the first sample is taken.
    fn new(world: &World, path: &[Vec2], radius: f64, heading: f64, capacity: usize) -> Self {
        let pos = path[0];
        let clearance = world.clearance(pos);
        let mut trajectory = Vec::with_capacity(capacity);
        trajectory.push(Sample {
            t: 0.0,
            x: pos.x,
            y: pos.y,
            heading,
            v: 0.0,
            omega: 0.0,
            clearance,
        });
        Monitor {
            disc: Ball::new(radius),
            footprint: None,
            heading,
            touching: Vec::new(),
            collisions: Vec::new(),
            contact_events: 0,
            clearance,
            min_clearance: clearance,
            max_tracking: 0.0,
            best_progress: 0.0,
            last_progress_t: 0.0,
            distance: 0.0,
            tracked: path.to_vec(),
            trajectory,
            drive_trace: {
                let mut d = Vec::with_capacity(capacity);
                d.push(DriveSample::default());
                d
            },
            stride: 1,
            since_kept: 0,
            max_samples: MAX_TRAJECTORY_SAMPLES,
            skipped: None,
            moved_from: pos,
            moved_t: 0.0,
        }
    }

    /// Watch the footprint `fp` instead of the disc, its clearance at the start `pos` first.
    fn set_footprint(&mut self, world: &World, fp: crate::world::Footprint, pos: Vec2) {
        let shape = footprint_shape(&fp);
        let pose = crate::world::motion::Pose::new(pos, self.heading);
        self.clearance = footprint_clearance_now(world, &fp, &shape, pose);
        self.min_clearance = self.clearance;
        if let Some(s) = self.trajectory.first_mut() {
            s.clearance = self.clearance;
        }
        self.footprint = Some((fp, shape));
    }

    /// Keep `sample` (and the drive's side of it), every `stride`-th step's; when the
    /// trajectory is full, every other sample kept so far is dropped and the stride doubles.
    fn keep(&mut self, sample: Sample, drive: DriveSample) {
        self.since_kept += 1;
        if self.since_kept < self.stride {
            self.skipped = Some((sample, drive));
            return;
        }
        self.since_kept = 0;
        self.skipped = None;
        // Even, so that every other sample dropped leaves an even stride's gaps.
        if self.trajectory.len() >= self.max_samples.max(2) & !1 {
            let mut k = 0;
            self.trajectory.retain(|_| {
                k += 1;
                k % 2 == 1
            });
            let mut k = 0;
            self.drive_trace.retain(|_| {
                k += 1;
                k % 2 == 1
            });
            self.stride *= 2;
        }
        self.trajectory.push(sample);
        self.drive_trace.push(drive);
    }

    /// After the world changed under the robot (a scenario's event): a new collision?
    fn after_change(&mut self, world: &World, pos: Vec2, t: f64, vel: Vec2) -> bool {
        let heading = self.heading;
        self.sense(world, (pos, heading), t, vel, None)
    }

    /// A new path to follow from time `t`: progress counts afresh.
    fn new_path(&mut self, path: Vec<Vec2>, t: f64) {
        self.tracked = path;
        self.best_progress = 0.0;
        self.last_progress_t = t;
    }

    /// After a physics step to `pos`: a new collision?
    #[allow(clippy::too_many_arguments)]
    fn after_step(
        &mut self,
        world: &World,
        (prev, pos): (Vec2, Vec2),
        heading: f64,
        (t0, t): (f64, f64),
        (cmd, steer): (control::Command, f64),
        progress: f64,
        scale: f64,
        vel: Vec2,
    ) -> bool {
        let new_collision = self.sense(world, (pos, heading), t, vel, Some((prev, t0)));
        self.max_tracking = self
            .max_tracking
            .max(distance_to_polyline(pos, &self.tracked));
        if progress > self.best_progress + 0.1 * scale {
            self.best_progress = progress;
            self.last_progress_t = t;
        }
        if pos.distance(self.moved_from) > 0.1 * scale {
            (self.moved_from, self.moved_t) = (pos, t);
        }
        self.keep(
            Sample {
                t,
                x: pos.x,
                y: pos.y,
                heading,
                v: cmd.v,
                omega: cmd.omega,
                clearance: self.clearance,
            },
            DriveSample { vy: cmd.vy, steer },
        );
        new_collision
    }

    /// Collisions (new ones recorded; `true` if any) and clearance at `pos`; with `prev`
    /// (where the robot was, and when), the motion since is checked too.
    fn sense(
        &mut self,
        world: &World,
        (pos, heading): (Vec2, f64),
        t: f64,
        vel: Vec2,
        prev: Option<(Vec2, f64)>,
    ) -> bool {
        if let Some((fp, shape)) = &self.footprint {
            use crate::world::motion::Pose;
            let from = prev.map(|(p0, t0)| (Pose::new(p0, self.heading), t0));
            // rapier's angle is wrapped to (-pi, pi]: the move turns the shorter way from
            // the last heading (unwrapped from it), not nearly a full turn back across pi.
            let heading = match from {
                Some((f, _)) => f.yaw + crate::world::motion::wrap(heading - f.yaw),
                None => heading,
            };
            let to = Pose::new(pos, heading);
            let new_collision = check_footprint_collisions(
                world,
                (fp, shape),
                (to, vel),
                (from, t),
                &mut self.touching,
                &mut self.collisions,
            );
            self.heading = heading;
            let before = self.clearance;
            self.clearance = footprint_clearance_now(world, fp, shape, to);
            self.min_clearance = self.min_clearance.min(self.clearance);
            if let Some((from, _)) = from {
                // Between the samples the distance falls by at most the motion's bound, so
                // it is at least (c0 + c1 - bound) / 2; only where that is under the least so
                // far is the static colliders' exact least distance along the move taken
                // (movers: at the samples).
                let m = crate::world::motion::Move { from, to };
                let bound =
                    from.at.distance(to.at) + fp.circumscribed_radius() * (to.yaw - from.yaw).abs();
                let lower = 0.5 * (before + self.clearance - bound);
                if lower < self.min_clearance {
                    // Within a thousandth of the robot's size between samples where it
                    // turns (exact where it does not), never above the truth.
                    let eps = world.tolerance().max(1e-3 * fp.inscribed_radius());
                    let (d, _) = world.footprint_clearance_within(fp, &m, eps);
                    self.min_clearance = self.min_clearance.min(d);
                }
            }
            return new_collision;
        }
        self.heading = heading;
        let new_collision = check_collisions(
            world,
            (pos, vel),
            &self.disc,
            (prev, t),
            &mut self.touching,
            &mut self.collisions,
        );
        let before = self.clearance;
        self.clearance = world.clearance_with_movers(pos);
        self.min_clearance = self.min_clearance.min(self.clearance);
        if let Some((p0, _)) = prev {
            // Between the samples: the distance is 1-Lipschitz, so along the chord it is at
            // least (c0 + c1 - length) / 2; only where that bound is under the least so far
            // can the chord come closer than the samples say, and then the exact distance
            // from the chord to the static colliders decides (movers: at the samples).
            let lower = 0.5 * (before + self.clearance - p0.distance(pos));
            if lower < self.min_clearance {
                self.min_clearance = self.min_clearance.min(world.segment_clearance(p0, pos));
            }
        }
        new_collision
    }

    fn outcome(self, end: EndReason, t: f64, steps: usize, sim_ms: f64) -> SimOutcome {
        SimOutcome {
            reached_goal: end == EndReason::GoalReached,
            end_reason: end,
            time_s: t,
            distance: self.distance,
            steps,
            collisions: self.collisions,
            min_clearance: self.min_clearance,
            max_tracking_error: self.max_tracking,
            contact_events: self.contact_events,
            sim_ms,
            trajectory: {
                let mut t = self.trajectory;
                t.extend(self.skipped.map(|s| s.0));
                t
            },
            drive_trace: {
                let mut d = self.drive_trace;
                d.extend(self.skipped.map(|s| s.1));
                d
            },
            trajectory_stride: self.stride,
        }
    }
}

/// The footprint's convex pieces as one shape in the robot's frame (each piece exactly: see
/// `world::part_shapes`).
fn footprint_shape(fp: &crate::world::Footprint) -> SharedShape {
    let parts: Vec<(Pose2, SharedShape)> = fp
        .pieces()
        .iter()
        .flat_map(|p| crate::world::part_shapes(p))
        .map(|s| (Pose2::IDENTITY, s))
        .collect();
    SharedShape::compound(parts)
}

/// The footprint's distance at `pose` to the nearest static collider, border or mover where
/// it stands now (0 when touching).
fn footprint_clearance_now(
    world: &World,
    fp: &crate::world::Footprint,
    shape: &SharedShape,
    pose: crate::world::motion::Pose,
) -> f64 {
    let mut d = world.footprint_distance(fp, pose);
    let p = pose.to_pose2();
    for &(_, ch) in &world.movers {
        if let Some(co) = world.physics.colliders.get(ch)
            && let Ok(dist) =
                rapier2d::parry::query::distance(&p, shape.as_ref(), co.position(), co.shape())
        {
            d = d.min(dist.distance);
        }
    }
    d.max(0.0)
}

/// [`check_collisions`] for a footprint robot: the colliders the footprint at `to` touches
/// and, with `from` (the pose at the last sample, and its time), those it touched on the way
/// there: the static ones by the exact motion check ([`World::footprint_hits`], turning and
/// driving together), the movers by conservative advancement on the two motions (a mover
/// the disc round the footprint cannot reach in the step is skipped), the border by the
/// same exact check (a corner may cross it and come back within a step).
fn check_footprint_collisions(
    world: &World,
    (fp, shape): (&crate::world::Footprint, &SharedShape),
    (to, vel): (crate::world::motion::Pose, Vec2),
    (from, t): (Option<(crate::world::motion::Pose, f64)>, f64),
    touching: &mut Vec<ColliderHandle>,
    collisions: &mut Vec<Collision>,
) -> bool {
    use crate::world::motion::Move;
    let now: Vec<ColliderHandle> = world
        .query_with_movers()
        .intersect_shape(to.to_pose2(), shape.as_ref())
        .map(|(h, _)| h)
        .collect();
    let mut new: Vec<(ColliderHandle, f64, Vec2)> = Vec::new();
    if let Some((from, t0)) = from {
        let m = Move { from, to };
        // One distance query answers most steps; the hits are looked for only where the
        // footprint is not clear of the static colliders by the exact check.
        let hits = if world.footprint_clear(fp, &m, 0.0) {
            Vec::new()
        } else {
            world.footprint_hits(fp, &m, 0.0)
        };
        for hit in hits {
            // The border too: a corner can cross it and come back within one step.
            if let Some(h) = hit.collider.or_else(|| world.border_collider_at(hit.point))
                && !touching.contains(&h)
            {
                new.push((h, t0 + hit.t * (t - t0), hit.pose.at));
            }
        }
        for (k, &(_, ch)) in world.movers.iter().enumerate() {
            if touching.contains(&ch) || new.iter().any(|n| n.0 == ch) {
                continue;
            }
            if let Some((tc, at)) = mover_footprint_contact(world, fp, shape, &m, (t0, t), k) {
                new.push((ch, tc, at));
            }
        }
    }
    for &h in now.iter().filter(|h| !touching.contains(h)) {
        if !new.iter().any(|n| n.0 == h) {
            new.push((h, t, to.at));
        }
    }
    record_new(world, &mut new, vel, collisions);
    // Still touching: what overlaps now, and what was touching or a swept check met that is
    // still within the tolerance (a graze the overlap test sees one moment and not the
    // next is one contact, not several).
    let mut still = now;
    let p = to.to_pose2();
    let met: Vec<ColliderHandle> = new
        .iter()
        .map(|n| n.0)
        .chain(touching.iter().copied())
        .collect();
    for h in met {
        if !still.contains(&h)
            && let Some(co) = world.physics.colliders.get(h)
            && rapier2d::parry::query::distance(&p, shape.as_ref(), co.position(), co.shape())
                .is_ok_and(|d| d.distance <= 2.0 * world.tolerance())
        {
            still.push(h);
        }
    }
    *touching = still;
    !new.is_empty()
}

/// The first contact of the footprint moving along `m` over `(t0, t1)` with mover `k`, by
/// conservative advancement: no point of either moves faster than the footprint's bound
/// plus the mover's top speed, so the distance falls by at most that; within the world's
/// tolerance, never stepped over.
fn mover_footprint_contact(
    world: &World,
    fp: &crate::world::Footprint,
    shape: &SharedShape,
    m: &crate::world::motion::Move,
    (t0, t1): (f64, f64),
    k: usize,
) -> Option<(f64, Vec2)> {
    let (_, ch) = world.movers[k];
    let co = world.physics.colliders.get(ch)?;
    let spec = world.spec.movers.get(k)?;
    let span = t1 - t0;
    if span.is_nan() || span <= 0.0 {
        return None;
    }
    // The collider's place without the mover's offset (the body started at the origin).
    let now = spec.offset_at(t1).0;
    let base = co.position().translation - now;
    let r = fp.circumscribed_radius();
    let reach = spec.top_speed() * span;
    let aabb = co.compute_aabb();
    let centre = 0.5 * (aabb.mins + aabb.maxs);
    let half = 0.5 * (aabb.maxs - aabb.mins).length();
    let seg = crate::world::footprint_point_segment(centre, m.from.at, m.to.at);
    // A jump is not swept (as for the disc); a mover out of reach in the step is skipped.
    if !reach.is_finite() || seg > half + r + reach + 1e-9 {
        return None;
    }
    let lip = m.from.at.distance(m.to.at) + r * (m.to.yaw - m.from.yaw).abs() + reach;
    let f = |s: f64| {
        let tc = t0 + s * span;
        let mut pose = *co.position();
        pose.translation = base + spec.offset_at(tc).0;
        rapier2d::parry::query::distance(&m.at(s).to_pose2(), shape.as_ref(), &pose, co.shape())
            .map_or(0.0, |d| d.distance)
    };
    let eps = world.tolerance();
    let mut s = 0.0;
    for _ in 0..crate::world::motion::MAX_ADVANCE_STEPS {
        let d = f(s);
        if d <= eps {
            return Some((t0 + s * span, m.at(s).at));
        }
        if s >= 1.0 || lip <= 0.0 {
            return None;
        }
        s = (s + d / lip).min(1.0);
    }
    Some((t0 + s * span, m.at(s).at))
}

/// Record the new contacts `new` (collider, time, robot centre) in time order, each with its
/// relative speed to the robot moving at `vel` (a mover's own velocity then taken off).
fn record_new(
    world: &World,
    new: &mut [(ColliderHandle, f64, Vec2)],
    vel: Vec2,
    collisions: &mut Vec<Collision>,
) {
    new.sort_by(|a, b| a.1.total_cmp(&b.1));
    for &(h, tc, at) in new.iter() {
        let mover = match world.tag(h) {
            Some(crate::world::ColliderTag::Mover(k)) => Some(k),
            _ => None,
        };
        let other = mover.map_or(Vec2::ZERO, |k| world.spec.movers[k].offset_at(tc).1);
        collisions.push(Collision {
            t: tc,
            x: at.x,
            y: at.y,
            obstacle: world.label(h),
            moving: mover.is_some(),
            relative_speed: (vel - other).length(),
        });
    }
}

/// Record the colliders (static ones and movers) the robot disc at `pos`, moving at `vel`,
/// newly touches; returns whether there was one. With `prev` (the robot's centre at the
/// last sample, and its time) the motion between the two samples is checked too (issue
/// #41: a fast mover, or a coarse `--dt`, can pass through the robot between two samples):
/// each collider the disc did not touch at the last sample gets an exact time of first
/// contact over the step from parry's shape cast of the two motions ([`swept_contacts`]),
/// and the collision is recorded at that time and place, whether or not the two still
/// touch at the step's end.
fn check_collisions(
    world: &World,
    (pos, vel): (Vec2, Vec2),
    disc: &Ball,
    (prev, t): (Option<(Vec2, f64)>, f64),
    touching: &mut Vec<ColliderHandle>,
    collisions: &mut Vec<Collision>,
) -> bool {
    let now: Vec<ColliderHandle> = world
        .query_with_movers()
        .intersect_shape(Pose2::translation(pos.x, pos.y), disc)
        .map(|(h, _)| h)
        .collect();
    let mut new: Vec<(ColliderHandle, f64, Vec2)> = match prev {
        Some((p0, t0)) => swept_contacts(world, disc, (p0, t0), (pos, t), touching),
        None => Vec::new(),
    };
    for &h in now.iter().filter(|h| !touching.contains(h)) {
        if !new.iter().any(|n| n.0 == h) {
            new.push((h, t, pos));
        }
    }
    record_new(world, &mut new, vel, collisions);
    *touching = now;
    !new.is_empty()
}

/// The colliders the robot's disc, moving in a straight line from `p0` at `t0` to `p1` at
/// `t1` (as rapier integrated it), touches during the step, but for those in `skip`
/// (touching already at `t0`), each with the time of first contact and the disc's centre
/// then: the static colliders first ([`static_contacts`]), then the movers
/// ([`mover_contacts`]). Static colliders stand still; a mover follows its motion, piece by
/// piece between the corners it turns at within the step, each piece a straight line at a
/// constant speed, so parry's shape cast of the two linear motions gives the exact first
/// contact. Movers whose box along their pieces misses the robot's swept box are skipped
/// without a cast.
fn swept_contacts(
    world: &World,
    disc: &Ball,
    (p0, t0): (Vec2, f64),
    (p1, t1): (Vec2, f64),
    skip: &[ColliderHandle],
) -> Vec<(ColliderHandle, f64, Vec2)> {
    let mut out = Vec::new();
    let span = t1 - t0;
    if span.is_nan() || span <= 0.0 {
        return out;
    }
    let r = Vec2::splat(disc.radius);
    let step = StepSweep {
        disc,
        p0,
        t0,
        t1,
        d: p1 - p0,
        span,
        bounds: rapier2d::parry::bounding_volume::Aabb::new(p0.min(p1) - r, p0.max(p1) + r),
    };
    static_contacts(world, &step, skip, &mut out);
    mover_contacts(world, &step, skip, &mut out);
    out
}

/// The robot's disc moving in a straight line over one step, from `p0` at `t0` by `d` to
/// `t1` (`span` = t1 - t0 > 0), and the box it sweeps: what [`swept_contacts`] casts.
struct StepSweep<'a> {
    disc: &'a Ball,
    p0: Vec2,
    t0: f64,
    t1: f64,
    d: Vec2,
    span: f64,
    bounds: rapier2d::parry::bounding_volume::Aabb,
}

impl StepSweep<'_> {
    /// The disc's centre at time `t` of the step.
    fn at(&self, t: f64) -> Vec2 {
        self.p0 + self.d * ((t - self.t0) / self.span)
    }

    /// Whether the box from `lo` to `hi` meets the swept box.
    fn meets(&self, lo: Vec2, hi: Vec2) -> bool {
        let b = &self.bounds;
        !(lo.x > b.maxs.x || lo.y > b.maxs.y || hi.x < b.mins.x || hi.y < b.mins.y)
    }
}

/// The shape casts' options: the whole step (time of impact 0 to 1), touching counts, and
/// a disc already in contact is a hit at 0 (its impact geometry is not needed).
fn step_cast_options() -> rapier2d::parry::query::ShapeCastOptions {
    rapier2d::parry::query::ShapeCastOptions {
        max_time_of_impact: 1.0,
        target_distance: 0.0,
        stop_at_penetration: true,
        compute_impact_geometry_on_penetration: false,
    }
}

/// The static colliders (but those in `skip`) in the step's swept box that the moving
/// disc touches, each with the time and the disc's centre of the first contact.
fn static_contacts(
    world: &World,
    step: &StepSweep,
    skip: &[ColliderHandle],
    out: &mut Vec<(ColliderHandle, f64, Vec2)>,
) {
    let p0 = step.p0;
    for (h, co) in world.query().intersect_aabb_conservative(step.bounds) {
        if skip.contains(&h) {
            continue;
        }
        if let Ok(Some(hit)) = rapier2d::parry::query::cast_shapes(
            &Pose2::translation(p0.x, p0.y),
            step.d,
            step.disc,
            co.position(),
            Vec2::ZERO,
            co.shape(),
            step_cast_options(),
        ) {
            let f = hit.time_of_impact.clamp(0.0, 1.0);
            out.push((h, step.t0 + f * step.span, p0 + step.d * f));
        }
    }
}

/// The movers (but those in `skip`) the moving disc touches during the step, each with
/// the time and the disc's centre of the first contact ([`mover_first_contact`]). A mover
/// whose box, moved as far as its top speed takes it in the step, misses the swept box is
/// skipped first: most movers are far away, and cost neither their corners nor a cast.
fn mover_contacts(
    world: &World,
    step: &StepSweep,
    skip: &[ColliderHandle],
    out: &mut Vec<(ColliderHandle, f64, Vec2)>,
) {
    // Buffers reused from mover to mover.
    let mut times = Vec::new();
    let mut pieces: Vec<(f64, f64, Vec2, Vec2)> = Vec::new();
    for (k, &(_, ch)) in world.movers.iter().enumerate() {
        if skip.contains(&ch) {
            continue;
        }
        let (Some(co), Some(spec)) = (world.physics.colliders.get(ch), world.spec.movers.get(k))
        else {
            continue;
        };
        let aabb = co.compute_aabb();
        let reach = Vec2::splat(spec.top_speed() * step.span);
        if reach.is_finite() && !step.meets(aabb.mins - reach, aabb.maxs + reach) {
            continue;
        }
        if let Some((t, at)) = mover_first_contact(step, (co, aabb), spec, &mut times, &mut pieces)
        {
            out.push((ch, t, at));
        }
    }
}

/// The first contact of the moving disc with the mover `spec` (its collider `co`, whose box
/// is `aabb`) during the step: the mover's motion cut at the corners it turns at within the
/// step ([`MoverSpec::corner_times`]) into pieces of constant velocity
/// ([`MoverSpec::piece_offsets`]: a jump is not swept), each cast against the disc's motion
/// over the same times; `None` when the box along the pieces misses the swept box, or no
/// piece touches. `times` and `pieces` are scratch buffers.
///
/// [`MoverSpec::corner_times`]: crate::world::MoverSpec::corner_times
/// [`MoverSpec::piece_offsets`]: crate::world::MoverSpec::piece_offsets
fn mover_first_contact(
    step: &StepSweep,
    (co, aabb): (&Collider, rapier2d::parry::bounding_volume::Aabb),
    spec: &crate::world::MoverSpec,
    times: &mut Vec<f64>,
    pieces: &mut Vec<(f64, f64, Vec2, Vec2)>,
) -> Option<(f64, Vec2)> {
    // The collider's place without the mover's offset (the body started at the origin).
    let now = spec.offset_at(step.t1).0;
    let base = co.position().translation - now;
    times.clear();
    times.push(step.t0);
    times.extend(spec.corner_times(step.t0, step.t1));
    times.push(step.t1);
    pieces.clear();
    pieces.extend(times.windows(2).map(|w| {
        let (ma, mb) = spec.piece_offsets(w[0], w[1]);
        (w[0], w[1], ma, mb)
    }));
    // Then the box along the pieces themselves.
    let (mut lo, mut hi) = (aabb.mins, aabb.maxs);
    for &(_, _, ma, mb) in pieces.iter() {
        for m in [ma, mb] {
            lo = lo.min(aabb.mins + (m - now));
            hi = hi.max(aabb.maxs + (m - now));
        }
    }
    if !step.meets(lo, hi) {
        return None;
    }
    for &(a, b, ma, mb) in pieces.iter() {
        let (ra, rb) = (step.at(a), step.at(b));
        let mut pose = *co.position();
        pose.translation = base + ma;
        if let Ok(Some(hit)) = rapier2d::parry::query::cast_shapes(
            &Pose2::translation(ra.x, ra.y),
            rb - ra,
            step.disc,
            &pose,
            mb - ma,
            co.shape(),
            step_cast_options(),
        ) {
            let f = hit.time_of_impact.clamp(0.0, 1.0);
            return Some((a + f * (b - a), ra + (rb - ra) * f));
        }
    }
    None
}

/// Distance from `p` to the polyline.
pub fn distance_to_polyline(p: Vec2, path: &[Vec2]) -> f64 {
    if path.len() == 1 {
        return p.distance(path[0]);
    }
    path.windows(2)
        .map(|w| {
            let ab = w[1] - w[0];
            let l2 = ab.length_squared();
            let t = if l2 > 0.0 {
                ((p - w[0]).dot(ab) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            p.distance(w[0] + ab * t)
        })
        .fold(f64::MAX, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PlanConfig, Planner};

    /// A robot given as a value (issue #34) drives exactly as the same robot written into
    /// the world's `[robot]` table, by [`Simulation`] and by [`run`] alike, and the world's
    /// own table is left as it was; pure-pursuit settings given as a value are the ones
    /// driven.
    #[test]
    fn a_robot_given_as_a_value_drives_as_the_same_robot_in_the_world() {
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/paper.toml");
        let mut world = World::from_file(&file).unwrap();
        let robot = RobotSpec {
            start_heading_deg: Some(30.0),
            max_wheel_speed: Some(6.0),
            ..RobotSpec::disc(2.0, 0.5)
        };
        let plan = Planner::for_robot(&world, robot.clone(), PlanConfig::default())
            .unwrap()
            .plan(world.start(), world.goal())
            .expect("a path");
        let own = world.spec.robot.clone();
        let by_value = Simulation::new(&mut world, &plan.path, SimConfig::default())
            .with_robot(robot.clone())
            .unwrap()
            .run();
        assert_eq!(world.spec.robot, own);
        assert!(by_value.reached_goal() && by_value.collisions().is_empty());
        assert_eq!(by_value.trajectory[0].heading, 30f64.to_radians());

        world.spec.robot = robot.clone();
        let in_world = Simulation::new(&mut world, &plan.path, SimConfig::default()).run();
        assert_eq!(by_value.trajectory, in_world.trajectory);
        assert_eq!(by_value.end_reason, in_world.end_reason);
        let drive = DiffDrive::from_spec(&robot, world.spec.cell);
        let params = PurePursuitParams::scaled(robot.radius, drive.max_wheel_speed);
        let speed = params.desired_speed;
        let mut controller = PurePursuit::new(plan.path.points.clone(), params.clone());
        let pts = &plan.path.points;
        let cfg = SimConfig::default();
        let by_run = run(&mut world, pts, &drive, &mut controller, &cfg, speed);
        assert_eq!(by_value.trajectory, by_run.trajectory);

        world.spec.robot = own;
        let slow = PurePursuitParams {
            desired_speed: 0.5 * params.desired_speed,
            ..params.clone()
        };
        let given = |world: &mut World, p: PurePursuitParams| {
            Simulation::new(world, &plan.path, SimConfig::default())
                .with_robot(robot.clone())
                .unwrap()
                .with_controller(p)
                .run()
        };
        assert_eq!(given(&mut world, params).trajectory, by_value.trajectory);
        let slowly = given(&mut world, slow);
        assert!(slowly.reached_goal() && slowly.time_s > by_value.time_s);
    }
}
