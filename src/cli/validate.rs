//! `antnav validate`: check paths from any planner against a world (issue #13).

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::Exit;
use antnav::error::{Error, Result};
use antnav::math::Vec2;
use antnav::path::{PathFormat, read_path};
use antnav::validate::{Checks, Validation, Validator, Verdict};
use antnav::world::{RobotSpec, World};

#[derive(Args, Debug, Clone)]
#[command(
    after_help = "Examples:\n  antnav plan worlds/paper.toml --json > plan.json && antnav validate worlds/paper.toml plan.json\n  antnav validate map.yaml plan.yaml --radius 0.25 --safety 0.05 --start 1,1 --goal 8,3   (ros2 topic echo --once /plan > plan.yaml)\n  antnav validate worlds/clutter.toml ompl_path.txt --format ompl --json\n  antnav validate worlds/paper.toml a.json b.csv c.txt --max-turn-deg 100\n  antnav validate worlds/tugger.toml plan.json --drive ackermann --min-turning-radius 1.5\n\nExit codes: 0 every path valid, 4 collision, 6 leaves the world or does not connect start and goal,\n7 breaks a limit asked for (--max-turn-deg, --min-segment, --reject-duplicates) or a car's\n(--drive ackermann --min-turning-radius R: curvature, turn in place, reversal, heading jump), 2 bad input.\nWith several paths the code is that of the worst (6, then 4, then 7)."
)]
pub struct ValidateArgs {
    /// The world: a world file (TOML), a scenario (its world at t = 0), or a grid map
    /// (Moving AI .map, ROS .yaml, ACO .txt).
    pub world: PathBuf,
    /// Path files: antnav JSON (`plan --json`), a JSON list of points, CSV (x,y), a Nav2
    /// nav_msgs/Path as `ros2 topic echo --once /plan` prints it, or OMPL's printAsMatrix.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// The paths' format [default: told from each file's content].
    #[arg(
        long,
        value_name = "auto|json|csv|nav2|ompl",
        default_value = "auto",
        help_heading = "Input"
    )]
    pub format: PathFormat,
    /// Where the paths must start, as X,Y [default: the world's start].
    #[arg(long, value_name = "X,Y", value_parser = super::plan::parse_point, help_heading = "Input")]
    pub start: Option<Vec2>,
    /// Where the paths must end, as X,Y [default: the world's goal].
    #[arg(long, value_name = "X,Y", value_parser = super::plan::parse_point, help_heading = "Input")]
    pub goal: Option<Vec2>,
    /// How far from the start the first point may be [default: half the robot radius, or
    /// half a cell for a point robot: what simulate counts as arriving].
    #[arg(long, value_name = "D", help_heading = "Checks")]
    pub start_tolerance: Option<f64>,
    /// How far from the goal the last point may be [default: as --start-tolerance].
    #[arg(long, value_name = "D", help_heading = "Checks")]
    pub goal_tolerance: Option<f64>,
    /// Turns sharper than this many degrees (0 = straight on) make a path invalid
    /// [default: reported only].
    #[arg(long, value_name = "DEG", help_heading = "Checks")]
    pub max_turn_deg: Option<f64>,
    /// Segments shorter than this make a path invalid [default: shorter than the cell is
    /// reported only].
    #[arg(long, value_name = "L", help_heading = "Checks")]
    pub min_segment: Option<f64>,
    /// Repeated consecutive points make a path invalid [default: reported only].
    #[arg(long, help_heading = "Checks")]
    pub reject_duplicates: bool,
    /// Skip the exact optimum (and the length ratio to it).
    #[arg(long, help_heading = "Checks")]
    pub no_optimum: bool,
    /// The robot's radius [default: the world's; imported grid maps: a point robot].
    #[arg(long, help_heading = "Robot")]
    pub radius: Option<f64>,
    /// The safety margin, reported separately from collisions [default: the world's].
    #[arg(long, help_heading = "Robot")]
    pub safety: Option<f64>,
    /// The robot's outline in its frame (x forward, y left), Nav2's form:
    /// "[[0.6, 0.3], [0.6, -0.3], [-0.6, -0.3], [-0.6, 0.3]]" [default: the world's].
    #[arg(
        long,
        value_name = "[[X, Y], ...]",
        value_parser = super::plan::parse_footprint,
        conflicts_with = "radius",
        help_heading = "Robot"
    )]
    pub footprint: Option<antnav::settings::Outline>,
    /// Nav2's footprint_padding: each corner moved out by this in x and y [default: 0].
    #[arg(long, value_name = "D", requires = "footprint", help_heading = "Robot")]
    pub footprint_padding: Option<f64>,
    /// The drive the paths are checked for: `ackermann` adds the car's checks (curvature
    /// under 1 / the minimum turning radius, no turn in place, no reversal without
    /// --reverse, no heading jump) [default: the world's robot's drive].
    #[arg(long, value_parser = super::named::<antnav::world::DriveKind>(), help_heading = "Robot")]
    pub drive: Option<antnav::world::DriveKind>,
    /// A car's minimum turning radius (implies --drive ackermann) [default: the world's
    /// car's].
    #[arg(long, value_name = "R", help_heading = "Robot")]
    pub min_turning_radius: Option<f64>,
    /// A car may reverse: points where the path turns back on itself are reversals, not
    /// infeasible [default: the world's car's, else no].
    #[arg(long, help_heading = "Robot")]
    pub reverse: bool,
    /// Print one JSON document (every path's report and a summary) instead of text.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// The `--config` file's settings, under these flags (filled in after parsing).
    #[arg(skip)]
    pub file: antnav::settings::Settings,
}

impl ValidateArgs {
    /// These flags with what they do not give taken from the config file: `[planner]`'s
    /// start and goal, `[controller]`'s goal tolerance, `[robot]`'s radius (or footprint and
    /// its padding) and safety; a shape flag replaces the file's shape.
    fn with_file(&self) -> ValidateArgs {
        let f = &self.file;
        let point = |p: Option<[f64; 2]>| p.map(|[x, y]| Vec2::new(x, y));
        let shape_flag = self.radius.is_some() || self.footprint.is_some();
        let file_footprint = f.robot.footprint.as_ref().filter(|_| !shape_flag);
        ValidateArgs {
            start: self.start.or(point(f.planner.start)),
            goal: self.goal.or(point(f.planner.goal)),
            goal_tolerance: self.goal_tolerance.or(f.controller.goal_tolerance),
            radius: self.radius.or(f.robot.radius.filter(|_| !shape_flag)),
            footprint: self.footprint.clone().or(file_footprint.cloned()),
            footprint_padding: self
                .footprint_padding
                .or(f.robot.footprint_padding.filter(|_| self.radius.is_none())),
            safety: self.safety.or(f.robot.safety),
            ..self.clone()
        }
    }
}

/// One path's row: its file, how it was read, and the validator's report.
#[derive(Serialize)]
struct Row {
    file: String,
    format: &'static str,
    #[serde(flatten)]
    validation: Validation,
}

#[derive(Serialize, Default)]
struct Summary {
    paths: usize,
    valid: usize,
    invalid: usize,
    outside: usize,
    disconnected: usize,
    collision: usize,
    infeasible: usize,
}

pub fn run(args: &ValidateArgs) -> Result<i32> {
    run_inner(&args.with_file())
}

/// The world (a scenario's at t = 0), the robot the paths are checked for (the file's, with
/// `--radius` and `--safety` over it; the world's own table left as the file has it), and
/// whether the input names a start and a goal.
fn load(args: &ValidateArgs) -> Result<(World, RobotSpec, bool)> {
    let file = &args.world;
    let kind = antnav::maps::kind_of(file);
    let world = match kind {
        antnav::maps::InputKind::Scenario => antnav::runs::scenario::Scenario::from_file(file)?
            .world_at_zero()
            .map_err(|e| e.in_file(file))?,
        _ => antnav::maps::load_world_checking(file, false, false)?,
    };
    let robot = world
        .spec
        .robot
        .overridden(args.radius, args.safety)
        .map_err(|e| e.in_file(file))?;
    let robot = match &args.footprint {
        None => robot,
        Some(outline) => {
            let fp = outline
                .footprint(args.footprint_padding.unwrap_or(0.0))
                .map_err(|why| Error::input(format!("--footprint: {why}")))?;
            robot.with_footprint(fp)
        }
    };
    let robot = with_drive_flags(args, robot)?;
    // Moving AI and ROS maps name no start or goal: the endpoints are checked only when given.
    let has_endpoints = !matches!(
        kind,
        antnav::maps::InputKind::MovingAi | antnav::maps::InputKind::Ros
    );
    Ok((world, robot, has_endpoints))
}

fn run_inner(args: &ValidateArgs) -> Result<i32> {
    check_flags(args)?;
    let (world, robot, has_endpoints) = load(args)?;
    // Every path is read before any is checked: a bad file is bad input, exit 2, whatever
    // the others say.
    let files = args
        .paths
        .iter()
        .map(|f| read_path(f, args.format).map(|p| (f, p)))
        .collect::<Result<Vec<_>>>()?;
    let validator = Validator::for_robot(&world, robot);
    let rows: Vec<Row> = files
        .into_iter()
        .map(|(file, pf)| validate_file(args, &validator, &world, has_endpoints, file, pf))
        .collect();
    let summary = Summary::of(&rows);
    let worst = rows
        .iter()
        .map(|r| r.validation.verdict)
        .min()
        .unwrap_or(Verdict::Valid);
    if args.json {
        print_json(args, &world, &rows, &summary, worst)?;
    } else {
        for r in &rows {
            print_row(r);
        }
        if rows.len() > 1 {
            summary.print();
        }
    }
    Ok(exit_of(worst).code())
}

/// The robot with `--drive`, `--min-turning-radius` and `--reverse` over its own drive: a
/// car's radius from the flag, else the world's car's; a car asked for without either is
/// refused (there is no radius to check against).
fn with_drive_flags(args: &ValidateArgs, mut robot: RobotSpec) -> Result<RobotSpec> {
    use antnav::world::{DriveKeys, DriveKind};
    // `--min-turning-radius` alone asks for a car's checks: the radius to hold the path to.
    let drive = args
        .drive
        .or(args.min_turning_radius.map(|_| DriveKind::Ackermann));
    let car = drive.unwrap_or(robot.drive.kind()) == DriveKind::Ackermann;
    if car && robot.drive.car().is_none() && args.min_turning_radius.is_none() {
        return Err(Error::input(
            "--drive ackermann: give --min-turning-radius (the world's robot is not a car, so \
             there is no radius to check against)",
        ));
    }
    if args.reverse && !car {
        return Err(Error::input(
            "--reverse: a car's setting; give --drive ackermann (or --min-turning-radius) too",
        ));
    }
    // The same keys as a world file's `[robot]` and a config's (one reading of them).
    let keys = DriveKeys {
        drive,
        min_turning_radius: args.min_turning_radius,
        reverse: args.reverse.then_some(true),
        ..DriveKeys::default()
    };
    keys.apply_to(&mut robot)
        .map_err(|e| antnav::world::drive_key_error(&e))?;
    Ok(robot)
}

/// The checks' flags, before any file is read: tolerances and the shortest segment finite
/// and >= 0, the sharpest turn between 0 and 180 degrees.
fn check_flags(args: &ValidateArgs) -> Result<()> {
    for (flag, v) in [
        ("--start-tolerance", args.start_tolerance),
        ("--goal-tolerance", args.goal_tolerance),
        ("--min-segment", args.min_segment),
    ] {
        if let Some(x) = v
            && !(x >= 0.0 && x.is_finite())
        {
            return Err(Error::input(format!("{flag}: must be >= 0, got {x}")));
        }
    }
    if let Some(a) = args.max_turn_deg
        && !(0.0..=180.0).contains(&a)
    {
        return Err(Error::input(format!(
            "--max-turn-deg: must be between 0 and 180, got {a}"
        )));
    }
    Ok(())
}

/// One path file's row: the validator's report with the flags' checks, and the warnings
/// only the command can give (a map with no ends to check against, a path planned on
/// another world or given in another frame).
fn validate_file(
    args: &ValidateArgs,
    validator: &Validator,
    world: &World,
    has_endpoints: bool,
    file: &std::path::Path,
    pf: antnav::path::PathFile,
) -> Row {
    let mut checks = Checks {
        start: args.start,
        goal: args.goal,
        start_tolerance: args.start_tolerance,
        goal_tolerance: args.goal_tolerance,
        max_turn_deg: args.max_turn_deg,
        min_segment: args.min_segment,
        reject_duplicates: args.reject_duplicates,
        optimum: !args.no_optimum,
        headings: pf.yaws.clone(),
    };
    let unknown_start = !has_endpoints && args.start.is_none();
    let unknown_goal = !has_endpoints && args.goal.is_none();
    // With no start or goal to check against, the path's own end stands for it.
    if unknown_start {
        checks.start = pf.points.first().copied();
    }
    if unknown_goal {
        checks.goal = pf.points.last().copied();
    }
    let mut v = validator.validate(&pf.points, &checks);
    if unknown_start || unknown_goal {
        v.warnings.push(format!(
            "{} names no start or goal: give --start and --goal to check the path's ends",
            args.world.display()
        ));
    }
    if let Some(w) = &pf.world
        && *w != world.spec.name
    {
        v.warnings.push(format!(
            "the path file says it was planned on world {w:?}, this is {:?}",
            world.spec.name
        ));
    }
    if let Some(f) = &pf.frame
        && !f.is_empty()
        && f != "map"
    {
        v.warnings.push(format!(
            "the path is given in frame {f:?}; the world's coordinates are the map frame's"
        ));
    }
    Row {
        file: file.display().to_string(),
        format: pf.format.name(),
        validation: v,
    }
}

impl Summary {
    /// How many of `rows` got each verdict.
    fn of(rows: &[Row]) -> Self {
        let mut summary = Summary {
            paths: rows.len(),
            ..Summary::default()
        };
        for r in rows {
            match r.validation.verdict {
                Verdict::Valid => summary.valid += 1,
                Verdict::Outside => summary.outside += 1,
                Verdict::Disconnected => summary.disconnected += 1,
                Verdict::Collision => summary.collision += 1,
                Verdict::Infeasible => summary.infeasible += 1,
            }
        }
        summary.invalid = summary.paths - summary.valid;
        summary
    }

    /// The text report's last line, under several paths' rows.
    fn print(&self) {
        outln!(
            "{} paths: {} valid, {} invalid ({} outside, {} disconnected, {} collision, {} \
             infeasible)",
            self.paths,
            self.valid,
            self.invalid,
            self.outside,
            self.disconnected,
            self.collision,
            self.infeasible
        );
    }
}

/// `--json`'s one document: the world, the worst verdict, every path's row, the summary.
fn print_json(
    args: &ValidateArgs,
    world: &World,
    rows: &[Row],
    summary: &Summary,
    worst: Verdict,
) -> Result<()> {
    let doc = serde_json::json!({
        "world": world.spec.name,
        "world_file": args.world.display().to_string(),
        "valid": worst == Verdict::Valid,
        "verdict": worst,
        "paths": rows,
        "summary": summary,
    });
    outln!(
        "{}",
        antnav::output::report_json(&doc)
            .map_err(|e| Error::output(format!("cannot encode the report: {e}")))?
    );
    Ok(())
}

/// The verdict's exit code (a contract, see the README): 0 valid, 4 collision, 6 leaves the
/// world or does not connect start and goal, 7 infeasible for the robot.
fn exit_of(v: Verdict) -> Exit {
    match v {
        Verdict::Valid => Exit::Ok,
        Verdict::Collision => Exit::Collision,
        Verdict::Outside | Verdict::Disconnected => Exit::Disconnected,
        Verdict::Infeasible => Exit::Infeasible,
    }
}

fn print_row(r: &Row) {
    let v = &r.validation;
    let verdict = if v.valid {
        "VALID".to_string()
    } else {
        format!("INVALID ({})", v.verdict.name())
    };
    outln!("{}: {verdict}: {}", r.file, v.headline());
    for p in v.problems.iter().skip(1) {
        outln!("  also: {p}");
    }
    for w in &v.warnings {
        outln!("  warning: {w}");
    }
    let ratio = match (v.length_ratio, &v.optimum_note) {
        (Some(q), _) => format!(
            ", {q:.4} x the optimum {:.3}",
            v.optimum_length.unwrap_or(0.0)
        ),
        (None, Some(n)) => format!(" ({n})"),
        _ => String::new(),
    };
    let at = v
        .min_clearance_at
        .as_ref()
        .map(|m| format!(" at [{:.3}, {:.3}] to {}", m.at[0], m.at[1], m.obstacle))
        .unwrap_or_default();
    let body = match (&v.footprint, v.headings) {
        (Some(fp), rule) => format!(
            "footprint {}, headings {}",
            antnav::output::corners(fp),
            match rule {
                Some("given") => "from the file",
                _ => "along each segment, turning in place at corners",
            }
        ),
        (None, _) => format!("radius {}", v.radius),
    };
    outln!(
        "  {} points ({}), length {:.3}{ratio}; min clearance {:.3}{at} ({body}, safety {}); \
         start off by {:.3}, goal by {:.3}; sharpest turn {:.1} deg",
        v.points,
        r.format,
        v.length,
        v.min_clearance,
        v.safety,
        v.start_offset,
        v.goal_offset,
        v.max_turn_deg
    );
    if let Some(d) = &v.drive {
        outln!(
            "  car: min turning radius {:.4}, largest curvature {:.4}{} (limit {:.4}); {} \
             reversal(s){}; curve within {:.2e} of the segments",
            d.min_turning_radius,
            d.max_curvature,
            d.max_curvature_at
                .map(|i| format!(" at point {i}"))
                .unwrap_or_default(),
            1.0 / d.min_turning_radius,
            d.reversals.len(),
            if d.reverse { "" } else { " (may not reverse)" },
            d.max_chord_deviation
        );
    }
}
