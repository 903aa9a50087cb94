//! `antnav plan WORLD`.

use std::path::PathBuf;

use clap::Args;

use super::Exit;
use antnav::Named;
use antnav::error::{Error, Result};
use antnav::grid::Grid;
use antnav::maps::Endpoint;
use antnav::math::Vec2;
use antnav::planner::{self, HacoConfig, Moves, PlanReport, Planner};
use antnav::planner::{Algo, AreaShape, ChoiceRule, Heuristic};
use antnav::settings::{Outline, Preset, Settings};
use antnav::world::{RobotSpec, World};

/// Planner flags, shared by every command that plans.
#[derive(Args, Debug, Clone)]
#[command(
    after_help = "Examples:\n  antnav plan worlds/paper.toml\n  antnav plan worlds/paper.toml --preset paper --json > plan.json\n  antnav plan worlds/clutter.toml --algo ppaco --ants 10 --seed 3\n  antnav plan worlds/paper.toml --start 20,40 --goal 430,260\n  antnav plan map.yaml --start 2,2 --goal 98,98 --time-limit 0.2   (anytime: best path by then)\n  antnav plan arena.map --start-cell 1,13 --goal-cell 4,12   (a .scen line's cells, rows from the top)\n  antnav plan maze.map --patience 0   (every iteration, as the paper)\n  antnav plan worlds/zigzag.toml --no-refine --json   (the path before the taut refinement)\n  antnav plan worlds/paper.toml --html plan.html   (the colony iteration by iteration, in a browser)\n\nExit codes: 0 path found, 3 no path, 8 refused (over a limit), 2 bad input."
)]
pub struct PlanFlags {
    /// Override the world's start, as X,Y [default: the world's].
    #[arg(long, value_name = "X,Y", value_parser = parse_point, help_heading = "Input")]
    pub start: Option<Vec2>,
    /// Override the world's goal, as X,Y [default: the world's].
    #[arg(long, value_name = "X,Y", value_parser = parse_point, help_heading = "Input")]
    pub goal: Option<Vec2>,
    /// The start as a cell of the map: column C, row R counted from the top, as a Moving
    /// AI .scen file (and an image editor) counts them.
    #[arg(long, value_name = "C,R", value_parser = parse_cell, conflicts_with = "start", help_heading = "Input")]
    pub start_cell: Option<(u32, u32)>,
    /// The goal as a cell of the map (see --start-cell).
    #[arg(long, value_name = "C,R", value_parser = parse_cell, conflicts_with = "goal", help_heading = "Input")]
    pub goal_cell: Option<(u32, u32)>,
    /// Colony variant (paper §3.9 and §4).
    #[arg(long, value_parser = super::named::<Algo>(), help_heading = "Planner")]
    pub algo: Option<Algo>,
    /// Number of ants, N_ant [default: 10].
    #[arg(long, help_heading = "Planner")]
    pub ants: Option<usize>,
    /// HACO: how many of the ants choose at random [default: 5].
    #[arg(long, help_heading = "Planner")]
    pub random_ants: Option<usize>,
    /// Colony iterations [default: 40].
    #[arg(long, help_heading = "Planner")]
    pub iterations: Option<usize>,
    /// Stop the colony (and its retries on finer grids), its adjusting, the grid A* fallback
    /// and the refinement after this many seconds of wall time from the plan's start;
    /// rasterising comes before and is not bounded by it, setting up the problem spends it
    /// but is not cut short [default: no limit].
    #[arg(long, value_name = "S", help_heading = "Planner")]
    pub time_limit: Option<f64>,
    /// Stop the colony once its best length has not improved for N iterations (0: run
    /// every iteration) [default: 2; --preset paper: 0].
    #[arg(long, value_name = "N", help_heading = "Planner")]
    pub patience: Option<usize>,
    /// Pull the found path tight in the exact geometry (the locally shortest path in its
    /// corridor) [default: on for haco, ppaco, mppaco; off for astar, thetastar and with
    /// --preset paper].
    #[arg(long, overrides_with = "no_refine", help_heading = "Planner")]
    pub refine: bool,
    /// Do not refine the found path.
    #[arg(long, overrides_with = "refine", help_heading = "Planner")]
    pub no_refine: bool,
    /// Also pull tight the corridor Lazy Theta* finds (on a coarser grid over 262,144
    /// cells) and the best path through a gap the grid closes, and keep the shortest (the
    /// default for HACO and its variants where they refine; beyond the paper).
    #[arg(
        long,
        overrides_with = "no_corridor_candidate",
        help_heading = "Planner"
    )]
    pub corridor_candidate: bool,
    /// Keep the colony's corridor, whatever Theta* or a narrow gap offers.
    #[arg(long, overrides_with = "corridor_candidate", help_heading = "Planner")]
    pub no_corridor_candidate: bool,
    /// Random seed; the same seed gives the same result [default: 1].
    #[arg(long, help_heading = "Planner")]
    pub seed: Option<u64>,
    /// Which neighbours an ant may step to [default: auto].
    #[arg(long, value_parser = super::named::<Moves>(), help_heading = "Planner")]
    pub moves: Option<Moves>,
    /// Start from a named set of settings; other flags override it [default: antnav's
    /// defaults, as each flag shows].
    #[arg(long, value_parser = super::named::<Preset>(), help_heading = "Planner")]
    pub preset: Option<Preset>,
    /// How a pheromone ant chooses [default: paper].
    #[arg(long, value_parser = super::named::<ChoiceRule>(), help_heading = "Planner")]
    pub choice: Option<ChoiceRule>,
    /// Shape of the neighbouring area [default: sector].
    #[arg(long, value_parser = super::named::<AreaShape>(), help_heading = "Planner")]
    pub area: Option<AreaShape>,
    /// Opening angle of the neighbouring area, degrees [default: 140].
    #[arg(long, help_heading = "Planner")]
    pub opening: Option<f64>,
    /// rho of eq. (3): pheromone kept after evaporation [default: 0.9].
    #[arg(long, help_heading = "Planner")]
    pub rho: Option<f64>,
    /// Initial pheromone [default: 1].
    #[arg(long, help_heading = "Planner")]
    pub tau0: Option<f64>,
    /// alpha of eq. (1) [default: 1].
    #[arg(long, help_heading = "Planner")]
    pub alpha: Option<f64>,
    /// beta of eq. (1) [default: 2; --preset paper: 1]; all8 uses at least 2.
    #[arg(long, help_heading = "Planner")]
    pub beta: Option<f64>,
    /// eta for the forward moves [default: distance-field; --preset paper: none]; all8
    /// always uses the distance field.
    #[arg(long, value_parser = super::named::<Heuristic>(), help_heading = "Planner")]
    pub heuristic: Option<Heuristic>,
    /// Longest walk in cells (Definition 1, case 4) [default: 4 x (columns + rows), or 3 x
    /// the grid distance to the goal in cells where that is more].
    #[arg(long, help_heading = "Planner")]
    pub max_steps: Option<usize>,
    /// Override the planning cell size [default: the world's; imported maps: one cell per
    /// map cell].
    #[arg(long, help_heading = "Planner")]
    pub cell: Option<f64>,
    /// Override the robot radius [default: the world's; imported grid maps: a point robot].
    #[arg(long, help_heading = "Robot")]
    pub radius: Option<f64>,
    /// Override the safety margin [default: the world's; imported maps: 0].
    #[arg(long, help_heading = "Robot")]
    pub safety: Option<f64>,
    /// The robot's outline in its frame (x forward, y left), Nav2's form, instead of the
    /// world's disc or footprint: "[[0.6, 0.3], [0.6, -0.3], [-0.6, -0.3], [-0.6, 0.3]]"
    /// [default: the world's].
    #[arg(
        long,
        value_name = "[[X, Y], ...]",
        value_parser = parse_footprint,
        conflicts_with = "radius",
        help_heading = "Robot"
    )]
    pub footprint: Option<Outline>,
    /// Nav2's footprint_padding: each corner of the footprint moved out by this in x and y
    /// [default: 0].
    #[arg(long, value_name = "D", help_heading = "Robot")]
    pub footprint_padding: Option<f64>,
    /// The robot's drive: `ackermann` (car-like: no turn in place, paths of bounded
    /// curvature; its keys in the world file's [robot] or a --config's), `omni` or `diff`
    /// [default: the world's].
    #[arg(long, value_parser = super::named::<antnav::world::DriveKind>(), help_heading = "Robot")]
    pub drive: Option<antnav::world::DriveKind>,
    /// A car's minimum turning radius (robot.min_turning_radius; with --drive ackermann, or
    /// a car-like world) [default: the world's car's].
    #[arg(long, value_name = "R", help_heading = "Robot")]
    pub min_turning_radius: Option<f64>,
    /// A car may reverse (robot.reverse): its plans may hold reversals [default: the
    /// world's car's].
    #[arg(long, conflicts_with = "no_reverse", help_heading = "Robot")]
    pub reverse: bool,
    /// A car drives forwards only (robot.reverse = false).
    #[arg(long, help_heading = "Robot")]
    pub no_reverse: bool,
    /// A car's front-to-rear axle distance (robot.axle_distance).
    #[arg(long, value_name = "L", help_heading = "Robot")]
    pub axle_distance: Option<f64>,
    /// A car's largest steering angle, degrees (robot.max_steer_deg; or --min-turning-radius).
    #[arg(long, value_name = "DEG", help_heading = "Robot")]
    pub max_steer_deg: Option<f64>,
    /// A car's steering rate, degrees per second (robot.steer_rate_deg).
    #[arg(long, value_name = "DEG", help_heading = "Robot")]
    pub steer_rate_deg: Option<f64>,
    /// Which axle of a car steers (robot.steer_axle).
    #[arg(long, value_parser = super::named::<antnav::world::SteerAxle>(), help_heading = "Robot")]
    pub steer_axle: Option<antnav::world::SteerAxle>,
    /// A car's or an omni base's top speed (robot.max_speed; the differential drive's is
    /// max_wheel_speed).
    #[arg(long, value_name = "V", help_heading = "Robot")]
    pub max_speed: Option<f64>,
    /// A car's or an omni base's top acceleration (robot.max_accel).
    #[arg(long, value_name = "A", help_heading = "Robot")]
    pub max_accel: Option<f64>,
    /// An omni base's top sideways speed (robot.max_lateral_speed).
    #[arg(long, value_name = "V", help_heading = "Robot")]
    pub max_lateral_speed: Option<f64>,
    /// An omni base's top turn rate, degrees per second (robot.max_turn_rate_deg).
    #[arg(long, value_name = "DEG", help_heading = "Robot")]
    pub max_turn_rate_deg: Option<f64>,
    /// The robot's heading at the start, degrees counter-clockwise from +x
    /// (robot.start_heading_deg) [default: the world's, else along the path].
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        help_heading = "Robot"
    )]
    pub start_heading_deg: Option<f64>,
    /// The heading a plan must end with, degrees (robot.goal_heading_deg; a car's plan ends
    /// facing it) [default: the world's, else any].
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        help_heading = "Robot"
    )]
    pub goal_heading_deg: Option<f64>,
    /// The `--config` file's settings, under these flags (filled in after parsing).
    #[arg(skip)]
    pub file: Settings,
}

#[derive(Args, Debug)]
pub struct PlanArgs {
    /// World file (TOML).
    pub world: PathBuf,
    #[command(flatten)]
    pub flags: PlanFlags,
    /// Print one JSON document on stdout instead of a summary.
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    #[command(flatten)]
    pub pictures: PictureFlags,
}

/// Picture outputs, shared by `plan` and `simulate`.
#[derive(Args, Debug, Clone, Default)]
pub struct PictureFlags {
    /// Draw the world, the colony and the path as SVG.
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub svg: Option<PathBuf>,
    /// The same picture as PNG.
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub png: Option<PathBuf>,
    /// A self-contained HTML replay to open in a browser: the map (pan, zoom), the colony
    /// iteration by iteration, and for a run the robot over time with synced plots.
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub html: Option<PathBuf>,
    /// Layers of --svg and --png beyond the world, the plan and the run: `paper` adds the
    /// paper's own (the smell area of §3.3, the best ant's path0, path1 and path2 of §3.4).
    #[arg(long, value_enum, value_name = "SET", help_heading = "Output")]
    pub layers: Option<Layers>,
}

/// Extra picture layers (`--layers`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Layers {
    /// The smell area and the best ant's path0, path1 and path2.
    Paper,
}

impl PictureFlags {
    pub fn wanted(&self) -> bool {
        self.svg.is_some() || self.png.is_some()
    }
}

/// A run's layers beyond the plan: the replanned paths (with labels) and the robot's
/// sensed cells.
pub type ExtraLayers<'a> = (&'a [(Vec<Vec2>, String)], &'a [[f64; 4]]);

/// Draw a plan (and a run, if given) into the files the flags name: `world` with its
/// obstacles grown for `robot` (the robot planned and driven, which may not be the world
/// file's).
pub fn draw(
    flags: &PictureFlags,
    (world, robot): (&World, &RobotSpec),
    grid: &Grid,
    result: Option<&planner::PlanResult>,
    report: &PlanReport,
    run: Option<&antnav::sim::SimOutcome>,
    (other_paths, sensed): ExtraLayers,
) -> Result<()> {
    if !flags.wanted() {
        return Ok(());
    }
    let mut title = match report.length {
        Some(l) => format!("{}: {} path, length {:.2}", world.spec.name, report.algo, l),
        None => format!("{}: no path", world.spec.name),
    };
    if let Some(o) = run {
        title.push_str(&format!(
            "; run {} in {:.1} s, {} collision{}",
            o.end_reason.name(),
            o.time_s,
            o.collisions.len(),
            if o.collisions.len() == 1 { "" } else { "s" }
        ));
    }
    let mut scene = antnav::render::Scene::new(world, title);
    scene.robot = robot;
    scene.grid = Some(grid);
    scene.paper_layers = flags.layers == Some(Layers::Paper);
    scene.path = &report.path.points;
    scene.poses = &report.poses;
    if report.algo == "given" {
        scene.path_label = "given path".into();
    }
    if let Some(r) = result {
        scene.smell = r.smell.as_deref();
        if let Some(c) = &r.colony {
            scene.area = Some(&c.area);
            scene.walks = &c.last_walks;
            scene.best_walk = c.best_walk.as_ref();
        }
    }
    if let Some(p) = report.path.points.first() {
        scene.start = *p;
    }
    if let Some(p) = report.path.points.last() {
        scene.goal = *p;
    }
    if let Some(o) = run {
        scene.track = &o.trajectory;
        scene.collisions = &o.collisions;
    }
    scene.other_paths = other_paths;
    scene.sensed = sensed;
    let svg = antnav::render::scene_svg(&scene)?;
    antnav::render::write_pictures(&svg, flags.svg.as_deref(), flags.png.as_deref())?;
    // Say where each picture went (stderr: stdout stays the report).
    for p in [&flags.svg, &flags.png].into_iter().flatten() {
        let kb = std::fs::metadata(p).map_or(0, |m| m.len().div_ceil(1024));
        errln!("antnav: wrote {} ({kb} KB)", p.display());
    }
    Ok(())
}

/// `C,R`: a column and a row, non-negative integers.
fn parse_cell(s: &str) -> std::result::Result<(u32, u32), String> {
    let bad = || format!("expected C,R (column, row from the top, whole numbers), got {s:?}");
    let (c, r) = s.split_once(',').ok_or_else(bad)?;
    Ok((
        c.trim().parse().map_err(|_| bad())?,
        r.trim().parse().map_err(|_| bad())?,
    ))
}

pub(crate) fn parse_point(s: &str) -> std::result::Result<Vec2, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(format!("expected X,Y, got {s:?}"));
    }
    let x: f64 = parts[0].parse().map_err(|_| format!("bad X in {s:?}"))?;
    let y: f64 = parts[1].parse().map_err(|_| format!("bad Y in {s:?}"))?;
    let max = antnav::world::file::MAX_LENGTH;
    if !(x.abs() <= max && y.abs() <= max) {
        return Err(format!(
            "coordinates must be finite and within +-{max:e}, got {s:?}"
        ));
    }
    Ok(Vec2::new(x, y))
}

/// `--footprint "[[X, Y], ...]"`: Nav2's string form of a footprint, a simple polygon.
pub(crate) fn parse_footprint(s: &str) -> std::result::Result<Outline, String> {
    let outline = Outline::parse(s)?;
    // The polygon is checked here, unpadded, so that a bad one is the flag's error.
    outline.footprint(0.0)?;
    Ok(outline)
}

impl PlanFlags {
    /// The start the settings give, as a point or a cell (`--start`, `--start-cell`, the
    /// file's `start`).
    pub fn start_endpoint(&self) -> Option<Endpoint> {
        let cell = self
            .start_cell
            .map(|(col, row)| Endpoint::Cell { col, row });
        let point = self.settings().planner.start;
        cell.or(point.map(|[x, y]| Endpoint::Point(Vec2::new(x, y))))
    }

    /// The goal the settings give (`--goal`, `--goal-cell`, the file's `goal`).
    pub fn goal_endpoint(&self) -> Option<Endpoint> {
        let cell = self.goal_cell.map(|(col, row)| Endpoint::Cell { col, row });
        let point = self.settings().planner.goal;
        cell.or(point.map(|[x, y]| Endpoint::Point(Vec2::new(x, y))))
    }

    /// The robot the settings give on a loaded world: its `[robot]` with the radius and
    /// safety over it, or the footprint in place of its disc or footprint, as a value (the
    /// world's own table is left as the file has it); and the cell they give set in the
    /// world, whose grid it is. The robot's values are checked before the cell.
    pub fn robot(&self, world: &mut World) -> Result<RobotSpec> {
        let r = self.settings().robot;
        let footprint = r.footprint()?;
        let mut robot = world.spec.robot.overridden(r.radius, r.safety)?;
        if let Some(fp) = footprint {
            robot = robot.with_footprint(fp);
        }
        r.drive_keys()
            .apply_to(&mut robot)
            .map_err(|e| antnav::world::drive_key_error(&e))?;
        if let Some(c) = r.cell {
            world.set_cell(c)?;
        }
        Ok(robot)
    }

    /// The settings these flags give themselves: the layer over the config file's.
    pub fn layer(&self) -> Settings {
        let mut s = Settings::default();
        let p = &mut s.planner;
        (p.algo, p.ants, p.random_ants, p.iterations) =
            (self.algo, self.ants, self.random_ants, self.iterations);
        (p.time_limit, p.patience, p.seed, p.moves) =
            (self.time_limit, self.patience, self.seed, self.moves);
        (p.choice, p.area, p.opening, p.rho, p.tau0) =
            (self.choice, self.area, self.opening, self.rho, self.tau0);
        (p.alpha, p.beta, p.heuristic, p.max_steps) =
            (self.alpha, self.beta, self.heuristic, self.max_steps);
        p.preset = self.preset;
        p.start = self.start.map(|v| [v.x, v.y]);
        p.goal = self.goal.map(|v| [v.x, v.y]);
        let given = |on: bool, off: bool| (on || off).then_some(on);
        p.refine = given(self.refine, self.no_refine);
        p.corridor_candidate = given(self.corridor_candidate, self.no_corridor_candidate);
        let r = &mut s.robot;
        (r.radius, r.safety, r.cell) = (self.radius, self.safety, self.cell);
        (r.footprint, r.footprint_padding) = (self.footprint.clone(), self.footprint_padding);
        (r.drive, r.min_turning_radius) = (self.drive, self.min_turning_radius);
        r.reverse = given(self.reverse, self.no_reverse);
        (
            r.axle_distance,
            r.max_steer_deg,
            r.steer_rate_deg,
            r.steer_axle,
        ) = (
            self.axle_distance,
            self.max_steer_deg,
            self.steer_rate_deg,
            self.steer_axle,
        );
        (
            r.max_speed,
            r.max_accel,
            r.max_lateral_speed,
            r.max_turn_rate_deg,
        ) = (
            self.max_speed,
            self.max_accel,
            self.max_lateral_speed,
            self.max_turn_rate_deg,
        );
        (r.start_heading_deg, r.goal_heading_deg) = (self.start_heading_deg, self.goal_heading_deg);
        s
    }

    /// Every setting: the config file's, then these flags.
    pub fn settings(&self) -> Settings {
        self.file.overlay(&self.layer())
    }

    /// The colony settings: defaults or the preset, then every setting given, checked.
    pub fn config(&self) -> Result<HacoConfig> {
        self.settings().plan_config()
    }
}

/// A world with the flags' start, goal and cell applied, and the robot the flags give
/// ([`PlanFlags::robot`]); the ends checked for that robot.
pub fn load_world(path: &std::path::Path, flags: &PlanFlags) -> Result<(World, RobotSpec)> {
    // The file's start and goal are checked unless a flag replaces them.
    let (start, goal) = (flags.start_endpoint(), flags.goal_endpoint());
    let mut world = antnav::maps::load_world_checking(path, start.is_none(), goal.is_none())?;
    for w in world.warnings() {
        errln!("antnav: warning: {}: {w}", path.display());
    }
    // Cells name the map's own cells, before --cell changes the planning cell.
    let (start, goal) = Endpoint::resolve_pair(start, goal, &world, path)?;
    let imported = !path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if imported && (start.is_none() || goal.is_none()) {
        // A grid map names no start or goal: say which points stand in for them.
        errln!(
            "antnav: note: {} names no start or goal; using start ({}, {}) and goal ({}, {}) \
             (give --start X,Y and --goal X,Y)",
            path.display(),
            world.spec.start.x,
            world.spec.start.y,
            world.spec.goal.x,
            world.spec.goal.y
        );
    }
    let robot = flags.robot(&mut world).map_err(|e| e.in_file(path))?;
    // A footprint robot's ends keep the disc inside it clear (as a run checks them).
    let inflation = robot.end_inflation();
    let (start_flag, goal_flag) = (
        if flags.start_cell.is_some() {
            "--start-cell"
        } else {
            "--start"
        },
        if flags.goal_cell.is_some() {
            "--goal-cell"
        } else {
            "--goal"
        },
    );
    if let Some(s) = start {
        world
            .check_endpoint_for(s, start_flag, inflation)
            .map_err(|e| e.in_file(path))?;
        world.spec.start = s;
    }
    if let Some(g) = goal {
        world
            .check_endpoint_for(g, goal_flag, inflation)
            .map_err(|e| e.in_file(path))?;
        world.spec.goal = g;
    }
    // A larger --radius, --safety or --footprint can put the file's own start or goal inside
    // a grown obstacle: bad input, not "no path".
    let flagged = flags.settings().robot;
    if flagged.radius.is_some() || flagged.safety.is_some() || flagged.footprint.is_some() {
        for (p, name, given) in [
            (world.spec.start, "start", start.is_some()),
            (world.spec.goal, "goal", goal.is_some()),
        ] {
            if !given {
                let shape = if flagged.footprint.is_some() {
                    "--footprint"
                } else {
                    "--radius"
                };
                let field = format!("{name} (with {shape}/--safety)");
                world
                    .check_endpoint_for(p, &field, inflation)
                    .map_err(|e| e.in_file(path))?;
            }
        }
    }
    Ok((world, robot))
}

/// What [`plan_world`] gives: the world, the robot planned for, the grid, the plan.
pub type Planned = (World, RobotSpec, Grid, planner::PlanResult);

/// Load, rasterise and plan for the flags' robot: what `plan` and (later) `simulate`
/// share.
pub fn plan_world(path: &std::path::Path, flags: &PlanFlags, keep_walks: bool) -> Result<Planned> {
    let mut config = flags.config()?;
    config.keep_walks = keep_walks;
    // The flags' shape, before any file is read: a mistake there is no world file's.
    flags.settings().robot.footprint()?;
    let (world, robot) = load_world(path, flags)?;
    let planner = Planner::for_robot(&world, robot.clone(), config)?;
    let result = planner.run(world.spec.start, world.spec.goal);
    let grid = planner.into_grid();
    Ok((world, robot, grid, result))
}

pub fn run(args: &PlanArgs) -> Result<i32> {
    if antnav::runs::scenario::is_scenario_file(&args.world) {
        return Err(Error::Input {
            file: Some(args.world.clone()),
            location: None,
            what: "this is a scenario (it has a `world` key): plan its world file, or run it \
                   with `antnav simulate`"
                .into(),
        });
    }
    let html = args.pictures.html.is_some();
    let (world, robot, grid, result) = plan_world(&args.world, &args.flags, html)?;
    let r = &result.report;
    draw(
        &args.pictures,
        (&world, &robot),
        &grid,
        Some(&result),
        r,
        None,
        (&[], &[]),
    )?;
    if let Some(html) = &args.pictures.html {
        let page = antnav::render::replay::plan_page(&world, &robot, &grid, &result)?;
        antnav::output::write_atomic(html, page.as_bytes())?;
        errln!(
            "antnav: wrote {} ({} KB)",
            html.display(),
            page.len().div_ceil(1024)
        );
    }
    if args.json {
        let s = antnav::output::report_json(r)
            .map_err(|e| Error::output(format!("cannot encode the report: {e}")))?;
        outln!("{s}");
    } else {
        print_summary(&args.world, r);
    }
    Ok(if r.found {
        Exit::Ok.code()
    } else if r.refused {
        Exit::Refused.code()
    } else {
        Exit::NoPath.code()
    })
}

/// A clearance as the text output prints it: from the robot's centre, and for a robot with
/// a radius also from its edge (the centre's clearance minus the radius, as Nav2 reads it).
pub fn clearance_text(clearance: f64, radius: f64, u: &str) -> String {
    if radius > 0.0 {
        format!(
            "min clearance {clearance:.2}{u} from the centre ({:.2}{u} from the edge)",
            clearance - radius
        )
    } else {
        format!("min clearance {clearance:.2}{u}")
    }
}

/// A plan's clearance as the text output prints it: a footprint robot's from its footprint
/// (every move, turns in place included), with the stage that gave the path; else
/// [`clearance_text`].
pub fn plan_clearance_text(r: &PlanReport, u: &str) -> String {
    match &r.footprint {
        Some(f) => format!(
            "min clearance {:.3}{u} from the footprint{}",
            f.clearance.unwrap_or(f64::NAN),
            f.stage.map(|s| format!(" ({s} stage)")).unwrap_or_default()
        ),
        None => clearance_text(r.min_clearance.unwrap_or(f64::NAN), r.robot_radius, u),
    }
}

/// A car's plan in a line (issue #36): its turning radius, the largest curvature and where,
/// the reversals and the stage.
pub fn car_text(d: &antnav::planner::car::DriveReport, u: &str) -> String {
    let at = d
        .max_curvature_at
        .map(|[x, y]| format!(" from ({x:.2}, {y:.2})"))
        .unwrap_or_default();
    let rev = match d.reversals.as_slice() {
        [] if d.reverse => "no reversal".to_string(),
        [] => "forwards only".to_string(),
        [p] => format!("1 reversal at ({:.2}, {:.2})", p[0], p[1]),
        ps => format!(
            "{} reversals, the first at ({:.2}, {:.2})",
            ps.len(),
            ps[0][0],
            ps[0][1]
        ),
    };
    format!(
        "min turning radius {:.3}{u}, largest curvature {:.3}{at}, {rev}; {} stage, {} arcs",
        d.min_turning_radius,
        d.max_curvature.unwrap_or(f64::NAN),
        d.stage.unwrap_or("no"),
        d.pieces
    )
}

pub fn print_summary(path: &std::path::Path, r: &PlanReport) {
    let u = super::unit(r.units.as_deref());
    outln!("antnav plan: {} ({})", r.world, path.display());
    outln!(
        "  grid     {} x {} cells of {}{u}, {:.1}% blocked (inflation {}{u}), {:.1} ms",
        r.grid.cols,
        r.grid.rows,
        antnav::output::num(r.grid.cell),
        100.0 * r.grid.blocked_fraction,
        antnav::output::num(r.grid.inflation),
        r.grid_ms
    );
    outln!(
        "  task     start ({}, {}), goal ({}, {})",
        r.start[0],
        r.start[1],
        r.goal[0],
        r.goal[1]
    );
    outln!(
        "  planner  {}, {} ants ({} random), {} iterations, moves {} (used {}), seed {}",
        r.algo,
        r.ants,
        r.random_ants,
        r.iterations.len(),
        r.moves.name(),
        r.moves_used.name(),
        r.seed
    );
    for n in &r.notes {
        outln!("  note     {n}");
    }
    if r.found {
        let first = antnav::runs::experiment::convergence_iteration(&r.iterations);
        outln!(
            "  path     length {:.2}{u}, {} waypoints, {}",
            r.length.unwrap_or(f64::NAN),
            r.path.points.len(),
            plan_clearance_text(r, &u)
        );
        if let Some(d) = &r.drive {
            outln!("  car      {}", car_text(d, &u));
        }
        if let Some(it) = first {
            outln!("  best     first reached at iteration {it}");
        }
    } else {
        outln!(
            "  no path  {}",
            r.reason.as_deref().unwrap_or("no path found")
        );
    }
    outln!(
        "  time     {:.1} ms (grid {:.1} ms, search {:.1} ms)",
        r.plan_ms,
        r.grid_ms,
        r.search_ms
    );
}
