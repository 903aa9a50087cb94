//! `antnav simulate WORLD`: plan, then drive the plan with the simulated robot.

use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use super::Exit;
use super::plan::{PictureFlags, PlanFlags, draw};
use antnav::error::{Error, Result};
use antnav::output::{trajectory_csv, write_atomic};
use antnav::planner::PlanReport;
use antnav::runs::job::{self, JobOptions};
use antnav::runs::scenario::{EventRecord, Replan, ReplanRecord};
use antnav::settings::Settings;
use antnav::sim::{DiffDrive, PurePursuitParams, SimOutcome};

#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  antnav simulate worlds/paper.toml\n  antnav simulate worlds/paper.toml --json --trajectory run.csv\n  antnav plan worlds/paper.toml --json > plan.json && antnav simulate worlds/paper.toml --path plan.json\n  antnav simulate worlds/clutter.toml --dt 0.01 --max-time 120 --stop-on-collision\n  antnav simulate worlds/scenarios/paper_blocked.toml --html run.html   (open run.html#t=30 in a browser)\n\nExit codes: 0 goal reached without collision, 4 collision, 5 goal not reached, 3 no path, 2 bad input."
)]
pub struct SimulateArgs {
    /// World file, or a scenario file (recognised by its `world` key).
    pub world: Option<PathBuf>,
    /// A scenario file (world + timed obstacle events); the same as giving it as WORLD.
    #[arg(long, value_name = "FILE", help_heading = "Input")]
    pub scenario: Option<PathBuf>,
    /// Drive this path instead of planning one: antnav JSON (`plan --json`), a JSON list of
    /// points, CSV, a Nav2 nav_msgs/Path (YAML) or OMPL's printAsMatrix. It is checked first
    /// as `antnav validate` checks it; the run reaches the goal only at the world's goal (or
    /// --goal), and ends `path_ended_short` (exit 5) when the path stops before it.
    #[arg(long, value_name = "FILE", help_heading = "Input")]
    pub path: Option<PathBuf>,
    /// The format of --path [default: told from the content].
    #[arg(
        long,
        value_name = "auto|json|csv|nav2|ompl",
        default_value = "auto",
        help_heading = "Input"
    )]
    pub path_format: antnav::path::PathFormat,
    #[command(flatten)]
    pub flags: PlanFlags,
    #[command(flatten)]
    pub drive: DriveFlags,
    /// Write the trajectory as CSV: t,x,y,heading,v,omega,clearance per step.
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub trajectory: Option<PathBuf>,
    /// Print one JSON document on stdout instead of a summary.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    #[command(flatten)]
    pub pictures: PictureFlags,
}

/// How the robot is driven: the controller's and the simulation's flags, the same for
/// `simulate` and `batch` (so that any batch record can be replayed alone).
#[derive(Args, Debug, Clone)]
pub struct DriveFlags {
    /// Pure pursuit: a fixed lookahead distance instead of lookahead_time x speed [default:
    /// 1 s of travel, between 1.5 and 4 robot radii].
    #[arg(long, value_name = "D", help_heading = "Controller")]
    pub lookahead: Option<f64>,
    /// Pure pursuit: cruise speed [default: 80 % of the top wheel speed].
    #[arg(long, value_name = "V", help_heading = "Controller")]
    pub cruise_speed: Option<f64>,
    /// Pure pursuit: stop within this distance of the goal [default: radius / 2].
    #[arg(long, value_name = "D", help_heading = "Controller")]
    pub goal_tolerance: Option<f64>,
    /// Fixed time step, seconds (1e-4 to 1) [default: 0.016666666666666666]
    #[arg(long, value_name = "S", help_heading = "Simulation")]
    pub dt: Option<f64>,
    /// Simulated time limit, seconds [default: 10 + 3 x path length / cruise speed, + 3 s a
    /// corner a footprint robot turns in place at].
    #[arg(long, value_name = "S", help_heading = "Simulation")]
    pub max_time: Option<f64>,
    /// End the run at the first collision.
    #[arg(long, help_heading = "Simulation")]
    pub stop_on_collision: bool,
    /// End the run `stalled` (exit 5) when the robot has not moved a tenth of its radius
    /// (or cell) for this long, seconds, though it waited (held by its collision monitor
    /// behind a mover, or replanning onto the same blocked way) [default: 30]
    #[arg(long, value_name = "S", help_heading = "Simulation")]
    pub stall_time: Option<f64>,
    /// Move every obstacle by up to D, seeded by the run's seed (a batch record's run is
    /// replayed alone with its --seed and the same --jitter) [default: 0]
    #[arg(long, value_name = "D", help_heading = "Simulation")]
    pub jitter: Option<f64>,
    /// After an event blocks the path: keep the colony's pheromone (warm) or start afresh [default: warm]
    #[arg(long, value_parser = super::named::<Replan>(), help_heading = "Simulation")]
    pub replan: Option<Replan>,
}

impl DriveFlags {
    /// The settings these flags give themselves: the `[controller]` and `[sim]` layer over
    /// the config file's.
    pub fn layer(&self) -> Settings {
        let mut s = Settings::default();
        let c = &mut s.controller;
        (c.lookahead, c.cruise_speed, c.goal_tolerance) =
            (self.lookahead, self.cruise_speed, self.goal_tolerance);
        let sim = &mut s.sim;
        (sim.dt, sim.max_time, sim.stall_time) = (self.dt, self.max_time, self.stall_time);
        (sim.jitter, sim.replan) = (self.jitter, self.replan);
        sim.stop_on_collision = self.stop_on_collision.then_some(true);
        s
    }

    /// The job options these flags, the planner's and the config file's settings describe,
    /// checked; no given path.
    pub fn options(&self, flags: &PlanFlags) -> Result<JobOptions> {
        let mut opts = flags.settings().overlay(&self.layer()).job_options()?;
        (opts.start, opts.goal) = (flags.start_endpoint(), flags.goal_endpoint());
        Ok(opts)
    }
}

/// What `antnav simulate --json` prints.
#[derive(Serialize)]
pub struct SimulateReport {
    #[serde(flatten)]
    pub outcome: SimOutcome,
    pub robot: DiffDrive,
    /// How the body moved (issue #36): `{"kind": "diff"}`, or a car's or an omnidirectional
    /// base's geometry and limits as the run used them (defaults applied).
    pub drive: antnav::sim::robot::DriveModel,
    pub controller: PurePursuitParams,
    pub dt: f64,
    /// What-if events as they happened (scenarios).
    pub events: Vec<EventRecord>,
    /// Replans: after an event blocked the path, a sensed obstacle, or a long stop.
    pub replans: Vec<ReplanRecord>,
    /// The collision monitor's stops: `{t, duration, reason}`.
    pub stops: Vec<antnav::runs::scenario::StopRecord>,
    /// What the robot's sensor found that its map lacked, when (`knowledge = "sensed"`).
    pub sensed: Vec<antnav::runs::sensing::SensedRecord>,
    /// `global` or `sensed`.
    pub knowledge: antnav::world::Knowledge,
    /// Length of the first plan, world units.
    pub planned_length: Option<f64>,
    /// Distance driven minus the first plan's length, world units (detours, replans,
    /// corner cutting).
    pub driven_minus_planned: Option<f64>,
    /// The first plan driven: the object `plan --json` prints.
    pub plan: PlanReport,
    /// The static check of a given `--path` (the report `antnav validate` prints).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation: Option<antnav::validate::Validation>,
    /// Mistakes that did not stop the run (also printed on stderr).
    pub warnings: Vec<String>,
}

pub fn run(args: &SimulateArgs) -> Result<i32> {
    run_inner(args)
}

/// The input file: the positional WORLD (a world or a scenario) or `--scenario`.
fn input_of(args: &SimulateArgs) -> Result<PathBuf> {
    match (&args.world, &args.scenario) {
        (Some(_), Some(_)) => Err(Error::input(
            "give either WORLD or --scenario FILE, not both",
        )),
        (Some(w), None) => Ok(w.clone()),
        (None, Some(s)) => Ok(s.clone()),
        (None, None) => Err(Error::input("missing WORLD (a world or scenario file)")),
    }
}

/// The job options the flags describe, and the `--path` file as read.
fn job_options(args: &SimulateArgs) -> Result<(JobOptions, Option<antnav::path::PathFile>)> {
    let mut opts = args.drive.options(&args.flags)?;
    let path_file = match &args.path {
        Some(file) => Some(antnav::path::read_path(file, args.path_format)?),
        None => None,
    };
    opts.path = path_file.as_ref().map(|p| p.points.clone());
    // The replay shows the first plan's colony iteration by iteration.
    opts.config.keep_walks = args.pictures.html.is_some();
    Ok((opts, path_file))
}

fn run_inner(args: &SimulateArgs) -> Result<i32> {
    let input = input_of(args)?;
    let (opts, path_file) = job_options(args)?;
    let mut job = job::run(&input, &opts).map_err(|e| in_path_file(args, e))?;
    for w in &job.warnings {
        errln!("antnav: warning: {}: {w}", input.display());
    }
    if let (Some(file), Some(v)) = (&args.path, &job.validation) {
        print_path_check(file, v, path_file.as_ref(), &job.world.spec.name);
    }
    if let Some(html) = &args.pictures.html {
        write_replay(html, &job)?;
    }
    let extra = replan_paths(&job);
    let Some(outcome) = job.outcome.take() else {
        return no_path(args, &input, &job, &extra);
    };
    if let Some(csv) = &args.trajectory {
        write_atomic(csv, &trajectory_csv(&outcome.trajectory)?)?;
    }
    draw(
        &args.pictures,
        (&job.world, &job.robot),
        &job.grid,
        job.first.as_ref(),
        &job.plan,
        Some(&outcome),
        (&extra, &job.sensed_cells),
    )?;
    let code = exit_code(&outcome);
    let report = SimulateReport::new(job, outcome, opts.sim.dt);
    if args.json {
        let s = antnav::output::report_json(&report)
            .map_err(|e| Error::output(format!("cannot encode the report: {e}")))?;
        outln!("{s}");
    } else {
        print_summary(&input, &report);
    }
    Ok(code)
}

/// A `--path` mistake the job found names the `--path` file (the job knows only its
/// points); every other error is the job's as it is.
fn in_path_file(args: &SimulateArgs, e: Error) -> Error {
    match (&args.path, e) {
        (
            Some(file),
            Error::Input {
                file: None,
                location,
                what,
            },
        ) if what.starts_with("--path") => Error::Input {
            file: Some(file.clone()),
            location,
            what,
        },
        (_, e) => e,
    }
}

/// The static check of a given `--path` file, on stderr before the run (so the run's own
/// output stays as it was): the verdict, its warnings, and a path planned on another world.
fn print_path_check(
    file: &Path,
    v: &antnav::validate::Validation,
    path_file: Option<&antnav::path::PathFile>,
    world: &str,
) {
    errln!(
        "antnav: path check of {}: {}: {}",
        file.display(),
        if v.valid { "valid" } else { v.verdict.name() },
        v.headline()
    );
    for w in &v.warnings {
        errln!("antnav: warning: {w}");
    }
    if let Some(named) = path_file.and_then(|p| p.world.as_ref())
        && named != world
    {
        errln!(
            "antnav: warning: {} says it was planned on world {named:?}, this is {world:?}",
            file.display()
        );
    }
}

/// `--html`: the run's replay page, and a note of its size on stderr.
fn write_replay(html: &Path, job: &job::JobResult) -> Result<()> {
    let page = antnav::render::replay::run_page(job)?;
    write_atomic(html, page.as_bytes())?;
    errln!(
        "antnav: wrote {} ({} KB)",
        html.display(),
        page.len().div_ceil(1024)
    );
    Ok(())
}

/// The replans that found a path, each with its label, drawn over the first plan.
fn replan_paths(job: &job::JobResult) -> Vec<(Vec<antnav::math::Vec2>, String)> {
    job.replans
        .iter()
        .filter(|r| r.found)
        .map(|r| (r.path.clone(), format!("replan at t = {:.1} s", r.t)))
        .collect()
}

/// No path to drive: the pictures and the plan's report (or a short JSON document saying
/// `no_path`), exit 3, or the refusal's code when the planner refused the input.
fn no_path(
    args: &SimulateArgs,
    input: &Path,
    job: &job::JobResult,
    extra: &[(Vec<antnav::math::Vec2>, String)],
) -> Result<i32> {
    draw(
        &args.pictures,
        (&job.world, &job.robot),
        &job.grid,
        job.first.as_ref(),
        &job.plan,
        None,
        (extra, &job.sensed_cells),
    )?;
    if args.json {
        let doc = serde_json::json!({
            "reached_goal": false,
            "end_reason": "no_path",
            "collisions": [],
            "events": job.events,
            "replans": job.replans,
            "plan": job.plan,
        });
        outln!("{}", antnav::output::report_json(&doc).unwrap_or_default());
    } else {
        super::plan::print_summary(input, &job.plan);
    }
    Ok(if job.plan.refused {
        Exit::Refused.code()
    } else {
        Exit::NoPath.code()
    })
}

impl SimulateReport {
    /// The report of `job`'s run, its `outcome` taken out of it, stepped at `dt`.
    fn new(job: job::JobResult, outcome: SimOutcome, dt: f64) -> Self {
        let knowledge = job
            .robot
            .sensor
            .as_ref()
            .map(|s| s.knowledge)
            .unwrap_or_default();
        let planned_length = job.plan.length;
        SimulateReport {
            driven_minus_planned: planned_length.map(|l| outcome.distance - l),
            outcome,
            robot: job.drive,
            drive: antnav::sim::Vehicle::from_spec(&job.robot, job.world.spec.cell).model,
            controller: job.controller,
            dt,
            events: job.events,
            replans: job.replans,
            stops: job.stops,
            sensed: job.sensed,
            knowledge,
            planned_length,
            plan: job.plan,
            validation: job.validation,
            warnings: job.warnings,
        }
    }
}

/// 0 reached without collision, 4 collision, 5 not reached.
pub fn exit_code(o: &SimOutcome) -> i32 {
    if !o.collisions.is_empty() {
        Exit::Collision.code()
    } else if !o.reached_goal {
        Exit::NotReached.code()
    } else {
        Exit::Ok.code()
    }
}

/// The text report: the plan, the run's timeline, the robot, how the run ended, its
/// safety record and collisions (the first five), and the wall time.
fn print_summary(path: &Path, r: &SimulateReport) {
    let o = &r.outcome;
    let p = &r.plan;
    let u = super::unit(p.units.as_deref());
    let clearance = |c: f64| match &p.footprint {
        // A footprint robot's run measures from its footprint.
        Some(_) => format!("min clearance {c:.3}{u} from the footprint"),
        None => super::plan::clearance_text(c, r.robot.radius, &u),
    };
    outln!("antnav simulate: {} ({})", p.world, path.display());
    outln!(
        "  plan     {}: length {:.2}{u}, {} waypoints, {}, {:.1} ms",
        p.algo,
        p.length.unwrap_or(f64::NAN),
        p.path.points.len(),
        super::plan::plan_clearance_text(p, &u),
        p.plan_ms
    );
    for line in timeline(r, &u) {
        outln!("{line}");
    }
    print_robot(r, &u);
    outln!(
        "  run      {} after {:.2} s ({} steps of {:.4} s), travelled {:.2}{u}",
        o.end_reason.name(),
        o.time_s,
        o.steps,
        r.dt,
        o.distance
    );
    outln!(
        "  safety   {} collision{}, {}, max tracking error {:.2}{u}",
        o.collisions.len(),
        if o.collisions.len() == 1 { "" } else { "s" },
        clearance(o.min_clearance),
        o.max_tracking_error
    );
    for c in o.collisions.iter().take(5) {
        outln!(
            "  hit      t = {:.2} s at ({:.2}, {:.2}): {}",
            c.t,
            c.x,
            c.y,
            c.obstacle
        );
    }
    outln!("  time     {:.1} ms wall for the simulation", o.sim_ms);
}

/// The run's happenings as one timeline in time order, lengths in unit `u`: events, what
/// the sensor found, the collision monitor's stops, replans (at the same time, in that
/// order: an event is what a replan answers).
fn timeline(r: &SimulateReport, u: &str) -> Vec<String> {
    let mut timeline: Vec<(f64, usize, String)> = Vec::new();
    for e in &r.events {
        timeline.push((e.t, 0, event_line(e, r.knowledge)));
    }
    for sn in &r.sensed {
        timeline.push((
            sn.t,
            1,
            format!(
                "  sensed   t = {:.2} s: {} ({}) at ({:.2}, {:.2})",
                sn.t, sn.obstacle, sn.kind, sn.x, sn.y
            ),
        ));
    }
    for st in &r.stops {
        timeline.push((
            st.t,
            2,
            format!(
                "  stop     t = {:.2} s for {:.2} s: {}",
                st.t,
                st.duration,
                st.reason.replace('_', " ")
            ),
        ));
    }
    for rp in &r.replans {
        timeline.push((rp.t, 3, replan_line(rp, u)));
    }
    timeline.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    timeline.into_iter().map(|(_, _, line)| line).collect()
}

/// A what-if event's line: what happened to which obstacle, and what it did to the path
/// (a robot that only senses is not told of it).
fn event_line(e: &EventRecord, knowledge: antnav::world::Knowledge) -> String {
    let effect = if e.blocked_path {
        ", blocks the path"
    } else if knowledge == antnav::world::Knowledge::Sensed {
        " (the robot is not told)"
    } else {
        ": path unaffected"
    };
    format!(
        "  event    t = {:.2} s: {} {}{}{}",
        e.t,
        e.kind,
        e.obstacle,
        if e.on_robot {
            ", lands on the robot"
        } else {
            ""
        },
        effect
    )
}

/// A replan's line: where, warm or cold, why, what it found (lengths in unit `u`), and
/// from which colony iteration its path was valid.
fn replan_line(rp: &ReplanRecord, u: &str) -> String {
    let result = match rp.length {
        Some(l) => format!("length {l:.2}{u}"),
        None => "no path".into(),
    };
    format!(
        "  replan   t = {:.2} s at ({:.2}, {:.2}) ({}, {}: {}): {}, {:.1} ms, valid from iteration {}",
        rp.t,
        rp.x,
        rp.y,
        if rp.warm { "warm" } else { "cold" },
        rp.trigger,
        rp.cause,
        result,
        rp.plan_ms,
        rp.iterations_to_valid
            .map(|i| i.to_string())
            .unwrap_or_else(|| "-".into())
    )
}

/// The robot's line: its drive's geometry and limits and the controller's cruise speed,
/// speeds per second and accelerations per second squared of the world's unit `u`.
fn print_robot(r: &SimulateReport, u: &str) {
    use antnav::output::num;
    let (per_s, per_s2) = match r.plan.units.as_deref() {
        Some(x) => (format!(" {x}/s"), format!(" {x}/s²")),
        None => (" /s".to_string(), " /s²".to_string()),
    };
    let body = match &r.plan.footprint {
        Some(f) => format!(
            "footprint {}{u} (the disc round it {}{u})",
            antnav::output::corners(&f.outline),
            num(f.circumscribed_radius)
        ),
        None => format!("radius {}{u}", num(r.robot.radius)),
    };
    use antnav::sim::robot::DriveModel;
    let drive = match &r.drive {
        DriveModel::Diff => format!(
            "wheel base {}{u}, top wheel speed {}{per_s}, accel {}{per_s2}",
            num(r.robot.wheel_base),
            num(r.robot.max_wheel_speed),
            num(r.robot.max_wheel_accel)
        ),
        DriveModel::Ackermann(c) => format!(
            "car: axles {}{u} apart, steering {} deg (turning radius {:.3}{u}), top speed \
             {}{per_s}, accel {}{per_s2}, {}",
            num(c.axle_distance),
            num(c.max_steer.to_degrees()),
            c.axle_distance / c.max_steer.tan(),
            num(c.max_speed),
            num(c.max_accel),
            if c.reverse {
                "may reverse"
            } else {
                "forwards only"
            }
        ),
        DriveModel::Omni(o) => format!(
            "omni: top speed {}{per_s}, sideways {}{per_s}, turn {} deg/s, accel {}{per_s2}",
            num(o.max_speed),
            num(o.max_lateral_speed),
            num(o.max_turn_rate.to_degrees()),
            num(o.max_accel)
        ),
    };
    outln!(
        "  robot    {body}, {drive}, cruise {}{per_s}",
        num(r.controller.desired_speed)
    );
}
