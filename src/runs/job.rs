//! One full headless run: load a world or scenario, jitter it, plan, drive, with events and
//! replanning. `antnav simulate` prints one; `antnav batch` runs thousands.

use std::path::Path;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::math::Vec2;
use crate::planner::{HacoConfig, PlanReport, PlanResult};
use crate::runs::scenario::{self, EventRecord, Replan, ReplanRecord, Scenario, ScenarioHook};
use crate::sim::{self, DiffDrive, PurePursuitParams, SimConfig, SimOutcome};
use crate::world::{RobotSpec, World};

/// Everything that shapes a run besides the input file.
#[derive(Debug, Clone)]
pub struct JobOptions {
    /// Planner settings of the first plan and every replan; its seed also seeds the jitter.
    pub config: HacoConfig,
    /// Start instead of the world's (`--start X,Y` or `--start-cell C,R`).
    pub start: Option<crate::maps::Endpoint>,
    /// Goal instead of the world's (`--goal X,Y` or `--goal-cell C,R`).
    pub goal: Option<crate::maps::Endpoint>,
    /// Simulation settings.
    pub sim: SimConfig,
    /// Whether replans after a scenario's events start warm or cold.
    pub replan: Replan,
    /// Move every obstacle by up to this distance, seeded by `config.seed`.
    pub jitter: f64,
    /// Drive this path instead of planning.
    pub path: Option<Vec<Vec2>>,
    /// Fixed pure-pursuit lookahead, world units (`--lookahead`); `None`: scaled with speed.
    pub lookahead: Option<f64>,
    /// Cruise speed, world units per second, capped at the top wheel speed; `None`: 80 % of
    /// it.
    pub cruise_speed: Option<f64>,
    /// How close to the goal counts as arrived, world units; `None`: half the robot's scale. A
    /// given path's last point is checked against it too.
    pub goal_tolerance: Option<f64>,
    /// Robot radius instead of the world's (`--radius`), world units: the run's robot is the
    /// world file's with this and `safety` over it ([`JobResult::robot`]); the world's own
    /// `[robot]` table is left as the file has it.
    pub radius: Option<f64>,
    /// Safety margin instead of the world's (`--safety`), world units.
    pub safety: Option<f64>,
    /// Planning cell instead of the world's (`--cell`), world units: a property of the
    /// world's grid, so it is set in the world.
    pub cell: Option<f64>,
    /// The robot's outline instead of the world's disc or footprint (`--footprint`, padded
    /// by `--footprint-padding`); the robot's radius becomes the disc round it. Not with
    /// `radius`.
    pub footprint: Option<crate::world::Footprint>,
    /// The drive and headings over the world's robot's (issue #36: `--drive`,
    /// `--min-turning-radius`, a config's or a sweep's `robot.drive`, ...).
    pub drive: crate::world::DriveKeys,
}

impl Default for JobOptions {
    fn default() -> Self {
        JobOptions {
            config: HacoConfig::default(),
            start: None,
            goal: None,
            sim: SimConfig::default(),
            replan: Replan::Warm,
            jitter: 0.0,
            path: None,
            lookahead: None,
            cruise_speed: None,
            goal_tolerance: None,
            radius: None,
            safety: None,
            cell: None,
            footprint: None,
            drive: crate::world::DriveKeys::default(),
        }
    }
}

/// What a run produced.
pub struct JobResult {
    /// The world as it ended (after every event).
    pub world: World,
    /// The grid of the first plan.
    pub grid: Grid,
    /// The obstacles present when the first plan was made (index in the world's list,
    /// obstacle): with `events`, the obstacles at every moment of the run.
    pub initial: Vec<(usize, crate::world::Obstacle)>,
    /// The first plan, with its colony (None for a given path).
    pub first: Option<PlanResult>,
    /// The first plan's report (`algo: "given"` for a given path).
    pub plan: PlanReport,
    /// None when there was no path to drive.
    pub outcome: Option<SimOutcome>,
    /// The what-if events as they were applied.
    pub events: Vec<EventRecord>,
    /// Every replan the events caused.
    pub replans: Vec<ReplanRecord>,
    /// The robot the run planned, drove and checked for: the world file's `[robot]` with
    /// the options' radius, safety or footprint over it (`world.spec.robot` stays the file's).
    pub robot: RobotSpec,
    /// The differential drive the run used.
    pub drive: DiffDrive,
    /// The pure-pursuit tuning the run used (the robot's defaults with the options applied).
    pub controller: PurePursuitParams,
    /// Whether the input was a scenario file rather than a world or map.
    pub is_scenario: bool,
    /// The static check of a given path (`--path`), made before driving it.
    pub validation: Option<crate::validate::Validation>,
    /// The collision monitor's stops (issue #16).
    pub stops: Vec<scenario::StopRecord>,
    /// What the sensor found that the robot's map did not have, when (a sensed map only).
    pub sensed: Vec<crate::runs::sensing::SensedRecord>,
    /// The robot's own map at the end (a sensed map only): its sensed cells as
    /// `[x0, y0, x1, y1]` squares.
    pub sensed_cells: Vec<[f64; 4]>,
    /// Mistakes that did not stop the run: obstacles wholly outside the world
    /// ([`World::warnings`]), a cruise speed above what the wheels allow.
    pub warnings: Vec<String>,
}

/// Move every obstacle by a random offset of length at most `d` (uniform over the disc).
pub fn jitter(world: &mut World, d: f64, seed: u64) -> Result<()> {
    if d <= 0.0 {
        return Ok(());
    }
    // Its own stream, so the colony's draws do not depend on whether jitter is on.
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6a09_e667_f3bc_c908);
    for i in 0..world.spec.obstacles.len() {
        if !world.is_active(i) {
            continue;
        }
        let r = d * rng.random::<f64>().sqrt();
        let a = rng.random::<f64>() * std::f64::consts::TAU;
        let c = world.obstacle_center(i) + Vec2::new(a.cos(), a.sin()) * r;
        world.move_obstacle_at(i, c, None)?;
    }
    Ok(())
}

/// Load `input` (a world or a scenario file), then plan and drive it.
pub fn run(input: &Path, opts: &JobOptions) -> Result<JobResult> {
    let (mut world, robot, events, is_scenario) = load(input, opts)?;
    let mut warnings = world.warnings();
    let (vehicle, params) = controller(&robot, world.spec.cell, opts, &mut warnings);
    let drive = vehicle.drive.clone();
    // The run's goal is the world's (or --goal), never merely a given path's last point.
    let goal = world.spec.goal;
    let config = opts.config.clone();
    let mut hook = ScenarioHook::new(&events, config, opts.replan, goal, robot.clone());
    hook.enable_sensing(&world, params.desired_speed, vehicle.top_accel())
        .map_err(|e| e.in_file(input))?;
    // Events at t = 0 happen before planning, unless they land on the robot (where a given
    // path puts it: its first point).
    let start = opts.path.as_ref().map_or(world.spec.start, |p| p[0]);
    hook.apply_initial(&mut world, start);
    // A given path is checked before it is driven, against the world at t = 0 (issue #41:
    // the events at t = 0 were not yet applied, so a path through an obstacle they add was
    // called valid): one that starts outside the world, away from the start, or inside an
    // obstacle is refused; the rest is reported (issue #13).
    let validation = match &opts.path {
        Some(pts) => Some(check_given_path(&world, &robot, pts, opts)?),
        None => None,
    };
    let initial: Vec<(usize, crate::world::Obstacle)> = world
        .active_obstacles()
        .map(|(i, o)| (i, o.clone()))
        .collect();
    let (grid, first, plan) = first_plan(&world, &robot, &mut hook, opts)?;
    let mut sim_cfg = opts.sim.clone();
    if opts.path.is_some() {
        sim_cfg.goal = Some((goal, params.goal_tolerance));
    }
    let outcome = plan.found.then(|| {
        // The follower of the robot's drive: pure pursuit, or the holonomic one for omni.
        let mut controller = vehicle.follower(plan.path.points.clone(), params.clone());
        let outcome = sim::run_vehicle(
            &mut world,
            &plan.path.points,
            vehicle,
            controller.as_mut(),
            &sim_cfg,
            params.desired_speed,
            Some(&mut hook),
        );
        hook.finish(outcome.time_s);
        outcome
    });
    let logs = Logs::of(&mut hook, outcome.is_some());
    Ok(JobResult {
        world,
        grid,
        initial,
        first,
        plan,
        outcome,
        events: logs.events,
        replans: logs.replans,
        robot,
        drive,
        controller: params,
        is_scenario,
        validation,
        stops: logs.stops,
        sensed: logs.sensed,
        sensed_cells: logs.sensed_cells,
        warnings,
    })
}

/// What [`load`] gives a run: the world with the options applied, the run's robot, the
/// scenario's events, and whether it was a scenario.
type Loaded = (World, RobotSpec, Vec<scenario::Event>, bool);

/// The world (or the scenario's world and its events) with the options applied: the
/// cell, the jitter, the start and goal; the run's robot, the world file's (or the
/// scenario's) with the options' radius, safety or footprint, as a value, the world's own table
/// left as it is; and whether it was a scenario. Planned-for ends that the robot's disc
/// does not fit are refused here, naming the flag or the field (and the jitter, where it
/// moved an obstacle onto one).
fn load(input: &Path, opts: &JobOptions) -> Result<Loaded> {
    let is_scenario = scenario::is_scenario_file(input);
    let (mut world, events) = if is_scenario {
        let s = Scenario::from_file(input)?;
        (s.world, s.events)
    } else {
        (crate::maps::load_world(input)?, Vec::new())
    };
    // Cells name the map's own cells, before --cell changes the planning cell.
    let (start, goal) = crate::maps::Endpoint::resolve_pair(opts.start, opts.goal, &world, input)?;
    // Checked in the order the flags always were: the robot's, then the cell.
    let mut robot = world
        .spec
        .robot
        .overridden(opts.radius, opts.safety)
        .map_err(|e| e.in_file(input))?;
    if let Some(fp) = &opts.footprint {
        if opts.radius.is_some() {
            return Err(Error::input(
                "--radius and --footprint: give either a radius (a round robot) or a footprint, \
                 not both",
            ));
        }
        robot = robot.with_footprint(fp.clone());
    }
    opts.drive
        .apply_to(&mut robot)
        .map_err(|e| crate::world::drive_key_error(&e).in_file(input))?;
    if let Some(c) = opts.cell {
        world.set_cell(c).map_err(|e| e.in_file(input))?;
    }
    jitter(&mut world, opts.jitter, opts.config.seed).map_err(|e| e.in_file(input))?;
    if let Some(s) = start {
        world.spec.start = s;
    }
    if let Some(g) = goal {
        world.spec.goal = g;
    }
    // Name the file, and say when the jitter is what moved an obstacle onto an endpoint.
    let with_flag = |e: Error| match e {
        Error::Input { what, .. } => Error::Input {
            file: Some(input.to_path_buf()),
            location: None,
            what: if opts.jitter > 0.0 {
                format!("{what} (after --jitter {})", opts.jitter)
            } else {
                what
            },
        },
        other => other,
    };
    if opts.path.is_none() {
        let ends = [
            (world.spec.start, opts.start.is_some(), "--start", "start"),
            (world.spec.goal, opts.goal.is_some(), "--goal", "goal"),
        ];
        for (p, by_flag, flag, field) in ends {
            let name = if by_flag { flag } else { field };
            world
                .check_endpoint_for(p, name, robot.end_inflation())
                .map_err(with_flag)?;
        }
    }
    Ok((world, robot, events, is_scenario))
}

/// The robot (its drive) and the controller's tuning of the run's `robot` on a world of
/// planning cell `cell` (a point robot's scale): the robot's own defaults for its drive
/// ([`sim::Vehicle::controller_params`]: a footprint robot turning at corners, a car's
/// turning radius), with the options' lookahead, cruise speed (capped at the top speed,
/// a differential drive's top wheel speed, with a warning) and goal tolerance.
fn controller(
    robot: &RobotSpec,
    cell: f64,
    opts: &JobOptions,
    warnings: &mut Vec<String>,
) -> (sim::Vehicle, PurePursuitParams) {
    let vehicle = sim::Vehicle::from_spec(robot, cell);
    let mut params = vehicle.controller_params();
    params.fixed_lookahead = opts.lookahead;
    if let Some(v) = opts.cruise_speed {
        let top = vehicle.top_speed();
        if v > top {
            let what = match vehicle.model {
                sim::DriveModel::Diff => "top wheel speed",
                _ => "top speed",
            };
            warnings.push(format!(
                "--cruise-speed {v} is above the robot's {what} {top}: it cruises at {top}"
            ));
        }
        params.desired_speed = v.min(top);
        params.min_speed = 0.15 * params.desired_speed;
    }
    if let Some(g) = opts.goal_tolerance {
        params.goal_tolerance = g;
    }
    (vehicle, params)
}

/// The path to drive: the given one (reported as `given`, on the grid grown for `robot`),
/// or the first plan (the hook plans for the same robot).
fn first_plan(
    world: &World,
    robot: &RobotSpec,
    hook: &mut ScenarioHook,
    opts: &JobOptions,
) -> Result<(Grid, Option<PlanResult>, PlanReport)> {
    Ok(match &opts.path {
        Some(pts) => {
            let grid = Grid::for_robot(world, robot);
            let plan = PlanReport::given(world, robot, &grid, pts.clone(), opts.config.seed);
            (grid, None, plan)
        }
        None => {
            let (r, grid) = hook.plan(world, world.spec.start)?;
            let plan = r.report.clone();
            (grid, Some(r), plan)
        }
    })
}

/// What the scenario hook logged during the run.
struct Logs {
    events: Vec<EventRecord>,
    replans: Vec<ReplanRecord>,
    stops: Vec<scenario::StopRecord>,
    sensed: Vec<crate::runs::sensing::SensedRecord>,
    sensed_cells: Vec<[f64; 4]>,
}

impl Logs {
    /// The hook's logs; the sensing's (stops, the robot's map) only where the robot drove.
    fn of(hook: &mut ScenarioHook, drove: bool) -> Logs {
        let events = std::mem::take(&mut hook.event_log);
        let replans = std::mem::take(&mut hook.replans);
        let sensed = hook.sensed_log();
        let (stops, sensed_cells) = match hook.sensing.take().filter(|_| drove) {
            Some(s) => (
                s.stops,
                s.belief.map(|b| b.confirmed_cells()).unwrap_or_default(),
            ),
            None => (Vec::new(), Vec::new()),
        };
        Logs {
            events,
            replans,
            stops,
            sensed,
            sensed_cells,
        }
    }
}

/// The static check of a path given to drive, for the run's `robot`: `Err` (bad input)
/// when it starts outside the world or with the robot's disc in an obstacle, where no run
/// can begin.
fn check_given_path(
    world: &World,
    robot: &RobotSpec,
    pts: &[Vec2],
    opts: &JobOptions,
) -> Result<crate::validate::Validation> {
    let checks = crate::validate::Checks {
        goal_tolerance: opts.goal_tolerance,
        ..crate::validate::Checks::default()
    };
    let v = crate::validate::Validator::for_robot(world, robot.clone()).validate(pts, &checks);
    let p = pts[0];
    if v.first_outside == Some(0) {
        let mut what = format!(
            "--path: the first point [{}, {}] is outside the world",
            p.x, p.y
        );
        if let Some(h) = &v.frame_hint {
            what.push_str(&format!(" ({h})"));
        }
        return Err(Error::input(what));
    }
    let r = robot.radius;
    if let Some((h, _)) = world.sweep_hit(p, p, r) {
        return Err(Error::input(format!(
            "--path: the first point [{}, {}] puts the robot (radius {r}) inside obstacle {} \
             (clearance {:.3})",
            p.x,
            p.y,
            world.label(h),
            world.clearance(p)
        )));
    }
    if v.start_offset > v.start_tolerance {
        // The robot would start where the path does, not at the run's start: a path from
        // elsewhere (say one that starts at the goal) is another run's (issue #41: it ended
        // `goal_reached`, distance 0, exit 0).
        return Err(Error::input(format!(
            "--path: the first point [{}, {}] is {:.3} from the start [{}, {}] (tolerance \
             {}): the run starts at the world's start, or --start; give a path that starts \
             there",
            p.x, p.y, v.start_offset, v.start[0], v.start[1], v.start_tolerance
        )));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: &str = "worlds/paper.toml";

    /// `--radius 2 --safety 0.5` on the paper world (its file says 3 and 1).
    fn flags() -> JobOptions {
        JobOptions {
            radius: Some(2.0),
            safety: Some(0.5),
            ..JobOptions::default()
        }
    }

    /// The paper world's file with the flags' robot written into its `[robot]` table: the
    /// run a run with the flags must be.
    fn paper_saying_the_flags(dir: &tempfile::TempDir) -> std::path::PathBuf {
        let text = std::fs::read_to_string(PAPER).unwrap();
        let table = "[robot]\nradius = 3.0\nsafety = 1.0\n";
        assert!(
            text.contains(table),
            "the paper world's [robot] table moved"
        );
        let p = dir.path().join("paper.toml");
        std::fs::write(
            &p,
            text.replace(table, "[robot]\nradius = 2.0\nsafety = 0.5\n"),
        )
        .unwrap();
        p
    }

    #[test]
    fn the_flags_robot_is_planned_driven_and_checked_while_the_world_keeps_the_files() {
        let file_robot = World::from_file(Path::new(PAPER)).unwrap().spec.robot;
        assert_eq!((file_robot.radius, file_robot.safety), (3.0, 1.0));
        let dir = tempfile::tempdir().unwrap();
        let filed = run(&paper_saying_the_flags(&dir), &JobOptions::default()).unwrap();
        let flagged = run(Path::new(PAPER), &flags()).unwrap();
        // The world is the file's; the run's robot is the flags'.
        assert_eq!(flagged.world.spec.robot, file_robot);
        assert_eq!(flagged.robot, filed.robot);
        assert_eq!((flagged.robot.radius, flagged.robot.safety), (2.0, 0.5));
        // The plan: grown by the flags' 2.5, reported for radius 2, the same path as the
        // file that says so (a dropped override plans for 3 + 1 and differs).
        assert_eq!(flagged.grid.inflation, 2.5);
        assert_eq!(flagged.plan.robot_radius, 2.0);
        assert_eq!(flagged.plan.path.points, filed.plan.path.points);
        // The run: the flags' disc, the same drive and trajectory.
        assert_eq!(flagged.drive.radius, 2.0);
        let (a, b) = (flagged.outcome.unwrap(), filed.outcome.unwrap());
        assert!(a.reached_goal());
        assert_eq!(a.trajectory, b.trajectory);
        assert_eq!(a.min_clearance, b.min_clearance);
    }

    #[test]
    fn a_given_path_is_checked_and_reported_for_the_flags_robot() {
        let planned = run(Path::new(PAPER), &flags()).unwrap().plan.path.points;
        let given = JobOptions {
            path: Some(planned),
            ..flags()
        };
        let j = run(Path::new(PAPER), &given).unwrap();
        assert_eq!(
            (j.world.spec.robot.radius, j.world.spec.robot.safety),
            (3.0, 1.0)
        );
        let v = j.validation.unwrap();
        assert_eq!((v.radius, v.safety), (2.0, 0.5));
        // Planned for 2 + 0.5: clear of the flags' disc, within the file's 3 + 1.
        assert!(v.valid, "{:?}", v.problems);
        assert!(v.safety_count == 0 && v.min_clearance < 4.0);
        assert_eq!(j.plan.robot_radius, 2.0);
        assert_eq!(j.grid.inflation, 2.5);
        assert!(j.outcome.unwrap().reached_goal());
    }

    #[test]
    fn the_ends_are_checked_for_the_flags_robot() {
        // 3.5 from the border: inside the file's 3 + 1, clear of the flags' 2 + 0.5.
        let near = JobOptions {
            goal: Some(crate::maps::Endpoint::Point(Vec2::new(446.5, 150.0))),
            ..JobOptions::default()
        };
        let e = run(Path::new(PAPER), &near).err().unwrap().to_string();
        assert!(
            e.contains("--goal") && e.contains("radius + safety = 4"),
            "{e}"
        );
        let flagged = JobOptions {
            goal: near.goal,
            ..flags()
        };
        let j = run(Path::new(PAPER), &flagged).unwrap();
        assert!(j.outcome.unwrap().reached_goal());
        assert_eq!(j.world.spec.robot.radius, 3.0);
    }
}
