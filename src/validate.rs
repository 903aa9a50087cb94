//! Path validation (issue #13): is a path from any planner drivable by this robot in this
//! world? A static, exact check against the world's colliders with parry, independent of the
//! planner's grid and line-of-sight code.
//!
//! What is checked, in the order a reader needs it:
//! 1. **inside the world**: every point within the bounds (a path in another frame is the
//!    most common mistake; the report suggests the likely offset);
//! 2. **endpoints**: the first point within `start_tolerance` of the start, the last within
//!    `goal_tolerance` of the goal;
//! 3. **clearance**: the disc of the robot's radius swept along every segment touches no
//!    collider (the swept disc is the capsule round the segment, so this is exact); each
//!    touch is reported with the segment, the first point of contact, the obstacle and the
//!    depth. The same sweep with radius + safety is reported separately, as a warning;
//! 4. **feasibility** (warnings unless a limit is asked for): sharp turns, segments shorter
//!    than the cell, repeated points;
//! 5. **length**, and its ratio to the exact optimum where the world admits one;
//! 6. **drivability** for a car-like robot (issue #36; [`DriveCheck`]): the curvature of
//!    the curve through the points under 1 / the minimum turning radius, no turn in place,
//!    no reversal unless the car may reverse, no heading jump it cannot make, and that curve
//!    within the safety margin of the segments the clearance check swept.
//!
//! ```
//! use antnav::math::Vec2;
//! use antnav::validate::{Checks, Verdict, validate};
//! let world = antnav::World::from_toml(
//!     "name = 'w'\nwidth = 10\nheight = 10\ncell = 0.5\nstart = [1, 5]\ngoal = [9, 5]\n\
//!      [robot]\nradius = 0.3\nsafety = 0.1\n\
//!      [[obstacles]]\nshape = 'circle'\ncenter = [5, 5]\nradius = 1\nname = 'pillar'\n",
//!     None,
//! )?;
//! let straight = [Vec2::new(1.0, 5.0), Vec2::new(9.0, 5.0)];
//! let v = validate(&world, &straight, &Checks::default());
//! assert_eq!(v.verdict, Verdict::Collision);
//! assert_eq!(v.collisions[0].obstacle, "pillar");
//! let round = [Vec2::new(1.0, 5.0), Vec2::new(5.0, 7.0), Vec2::new(9.0, 5.0)];
//! assert!(validate(&world, &round, &Checks::default()).valid);
//! # Ok::<(), antnav::Error>(())
//! ```

use rapier2d::parry::query::{self, ShapeCastOptions};
use rapier2d::parry::shape::{Ball, Capsule, Segment};
use rapier2d::prelude::ColliderHandle;
use serde::Serialize;

use crate::math::{Pose2, Vec2};
use crate::world::motion::{Move, PathMove, Pose};
use crate::world::{ColliderTag, RobotSpec, World};

/// At most this many entries of each list are kept in a report (the counts stay exact).
pub const MAX_LISTED: usize = 1000;

/// Turns sharper than this are listed as warnings when no `max_turn_deg` is asked for.
pub const REPORTED_TURN_DEG: f64 = 90.0;

/// What to check beyond the always-on checks, and against which endpoints.
#[derive(Debug, Clone, Default)]
pub struct Checks {
    /// Where the path must start and end; the world's start and goal when `None`.
    pub start: Option<Vec2>,
    /// The goal the path must end at; the world's when `None`.
    pub goal: Option<Vec2>,
    /// How far off the start and goal the path's ends may be; `None` takes
    /// [`default_tolerance`] (what `simulate` counts as arriving).
    pub start_tolerance: Option<f64>,
    /// How far off the goal the last point may be, world units; `None` takes
    /// [`default_tolerance`].
    pub goal_tolerance: Option<f64>,
    /// Turns sharper than this (degrees, 0 = straight on) make the path infeasible.
    pub max_turn_deg: Option<f64>,
    /// Segments shorter than this make the path infeasible (repeated points excepted: see
    /// `reject_duplicates`).
    pub min_segment: Option<f64>,
    /// Repeated consecutive points make the path infeasible.
    pub reject_duplicates: bool,
    /// Compute the exact optimum between the path's ends and the length ratio to it.
    pub optimum: bool,
    /// The heading at each point (radians), as a path file with orientations gives them
    /// ([`crate::path::PathFile::yaws`]); `None`: the robot faces along each segment and
    /// turns in place at the corners ([`crate::world::motion::poses_of`]). Only a footprint
    /// robot's check reads them (a disc is the same at every heading).
    pub headings: Option<Vec<f64>>,
}

/// What [`validate`] found of a car-like robot's drivability (issue #36), `drive` in the
/// JSON; null for a robot that turns in place.
///
/// A path file is points: the car drives a curve through them. The curvature at an
/// interior point is that of the circle through it and its two neighbours (Menger's
/// curvature: exactly 1 / R for points sampled anywhere on an arc of radius R, at any
/// spacing). That curve leaves the straight segments the clearance check swept by at most
/// the circle's sagitta over each segment (`max_chord_deviation`); more than the safety
/// margin, and the swept segments no longer cover what the car drives: infeasible. A
/// point where the direction of travel turns by more than 90 degrees is a reversal (a
/// cusp): the car stops and drives on the other way, which needs `reverse`. With the path
/// file's headings, a repeated point with a new heading is a turn in place, and a heading
/// change between two points faster than the circle of radius R turns over their
/// distance a jump the car cannot make.
#[derive(Debug, Clone, Serialize)]
pub struct DriveCheck {
    /// `ackermann`.
    pub kind: &'static str,
    /// The limit checked against.
    pub min_turning_radius: f64,
    /// Whether reversals are allowed.
    pub reverse: bool,
    /// The largest curvature at an interior point (reversals apart), and that point.
    pub max_curvature: f64,
    /// The index of that point; null for a straight path.
    pub max_curvature_at: Option<usize>,
    /// The points where the direction of travel reverses.
    pub reversals: Vec<usize>,
    /// How far the curve through the points strays from the segments at most.
    pub max_chord_deviation: f64,
}

/// The default endpoint tolerance for the world file's own robot: pure pursuit's goal
/// tolerance, half the robot's radius (or the cell for a point robot).
pub fn default_tolerance(world: &World) -> f64 {
    default_tolerance_for(&world.spec.robot, world.spec.cell)
}

/// [`default_tolerance`] for `robot` on a world of planning cell `cell` (a point robot's
/// scale): a robot given as a value ([`Validator::for_robot`]) arrives as `simulate`
/// drives it.
pub fn default_tolerance_for(robot: &RobotSpec, cell: f64) -> f64 {
    0.5 * crate::sim::robot::scale(robot, cell)
}

/// The outcome, worst first: a path that leaves the world or misses its ends answers another
/// question than the one asked, so it is named before a collision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// A point lies outside the world.
    Outside,
    /// The path does not start at the start or does not reach the goal.
    Disconnected,
    /// The robot's disc swept along the path touches a collider.
    Collision,
    /// A limit asked for (turn, segment length, repeated points) is broken.
    Infeasible,
    /// Every check passed; warnings may remain.
    Valid,
}

impl Verdict {
    /// The name the JSON uses for it (`outside`, `valid`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Outside => "outside",
            Verdict::Disconnected => "disconnected",
            Verdict::Collision => "collision",
            Verdict::Infeasible => "infeasible",
            Verdict::Valid => "valid",
        }
    }
}

/// Where a swept disc touches an obstacle.
#[derive(Debug, Clone, Serialize)]
pub struct Contact {
    /// Segment `i` runs from point `i` to point `i + 1`.
    pub segment: usize,
    /// The robot's centre at the first touch along the segment.
    pub at: [f64; 2],
    /// The first point of contact, on the obstacle.
    pub point: [f64; 2],
    /// The obstacle's name, `#index`, or `border`.
    pub obstacle: String,
    /// How far the disc reaches into the obstacle at its deepest along the segment.
    pub depth: f64,
    /// A footprint robot's pose at the first touch, `[x, y, yaw]` (yaw in radians); null
    /// for a disc.
    pub pose: Option<[f64; 3]>,
    /// Whether the touch is in a turn in place at point `segment` (a footprint robot's
    /// rotation sweeping into the obstacle), not on the segment from it.
    pub turning: bool,
}

/// The path's closest approach to an obstacle.
#[derive(Debug, Clone, Serialize)]
pub struct Nearest {
    /// Index of the segment that comes closest (segment `i` runs from point `i` to `i + 1`).
    pub segment: usize,
    /// The point of the path nearest to the obstacle.
    pub at: [f64; 2],
    /// The obstacle's name, `#index`, or `border`.
    pub obstacle: String,
    /// Distance from the path to the obstacle (0 when the path's line touches it).
    pub clearance: f64,
}

/// A turn at an interior point.
#[derive(Debug, Clone, Serialize)]
pub struct Turn {
    /// The index of the point the path turns at.
    pub index: usize,
    /// 0 straight on, 180 back the way it came.
    pub angle_deg: f64,
}

/// The report of [`validate`]. Field names are part of `antnav validate --json`.
#[derive(Debug, Clone, Serialize)]
pub struct Validation {
    /// Whether the verdict is `valid`.
    pub valid: bool,
    /// The kind of the worst problem (see [`Verdict`]); `valid` when there is none.
    pub verdict: Verdict,
    /// Every problem that makes the path invalid, the one to read first first.
    pub problems: Vec<String>,
    /// What is worth knowing but does not make the path invalid.
    pub warnings: Vec<String>,
    /// Number of points in the path.
    pub points: usize,
    /// Length of the path, world units.
    pub length: f64,
    /// Robot radius the collision sweep used, world units (a footprint robot's: the disc
    /// round its footprint).
    pub radius: f64,
    /// The footprint checked, `[[x, y], ...]` in the robot's frame (padding applied); null
    /// for a round robot.
    pub footprint: Option<Vec<[f64; 2]>>,
    /// Where a footprint robot's headings came from: `given` (the path file's) or
    /// `along_segments` (facing along each segment, turning in place at the corners); null
    /// for a round robot.
    pub headings: Option<&'static str>,
    /// Safety margin, world units: the warning sweep uses radius + safety.
    pub safety: f64,
    /// The start checked against, `[x, y]`: [`Checks::start`], else the world's.
    pub start: [f64; 2],
    /// The goal checked against, `[x, y]`: [`Checks::goal`], else the world's.
    pub goal: [f64; 2],
    /// Distance from the path's first point to the start, and from its last to the goal.
    pub start_offset: f64,
    /// Distance from the last point to the goal, world units (see `start_offset`).
    pub goal_offset: f64,
    /// How far the first point may be from the start, world units.
    pub start_tolerance: f64,
    /// How far the last point may be from the goal, world units.
    pub goal_tolerance: f64,
    /// Points outside the world, and the first of them.
    pub outside_points: usize,
    /// Index of the first of them; null when every point is inside.
    pub first_outside: Option<usize>,
    /// The smallest distance from the path (the robot's centre line) to any collider.
    pub min_clearance: f64,
    /// Where that closest approach is, and to what.
    pub min_clearance_at: Option<Nearest>,
    /// Segments where the disc of `radius` touches a collider (every one counted, the
    /// first [`MAX_LISTED`] listed).
    pub collision_count: usize,
    /// The contacts of the disc of `radius`, one per segment and obstacle touched (the first
    /// [`MAX_LISTED`]).
    pub collisions: Vec<Contact>,
    /// The same for the disc of `radius + safety` (a warning, not a verdict).
    pub safety_count: usize,
    /// The contacts of the disc of `radius + safety` (the first [`MAX_LISTED`]).
    pub safety_violations: Vec<Contact>,
    /// The sharpest turn, and the turns above `max_turn_deg` (or 90 degrees).
    pub max_turn_deg: f64,
    /// Turns sharper than the limit, in path order (the first [`MAX_LISTED`]).
    pub sharp_turns: Vec<Turn>,
    /// Segments shorter than the cell (or `min_segment`), by index; repeated points apart.
    pub short_segments: Vec<usize>,
    /// Indices of points equal to the one before.
    pub duplicates: Vec<usize>,
    /// The exact optimum between the path's ends for radius + safety (as antnav plans it;
    /// a footprint robot's: the disc inside the footprint's, a lower bound on its own),
    /// within [`crate::planner::baselines::optimal_error_bound`]; the path may be shorter when
    /// it keeps less than the safety margin.
    pub optimum_length: Option<f64>,
    /// `length / optimum_length`; null without an optimum (or with one of length 0).
    pub length_ratio: Option<f64>,
    /// Why there is no optimum, when asked for and not given.
    pub optimum_note: Option<String>,
    /// When most of the path lies outside the world: the shift that would bring it in.
    pub frame_hint: Option<String>,
    /// The movers (by name) whose shape at t = 0 the disc of `radius` swept along the path
    /// touches, each with the first segment that does: a warning, not a verdict.
    pub movers_on_path: Vec<MoverOnPath>,
    /// A car-like robot's drivability ([`DriveCheck`]); null for a robot that turns in
    /// place.
    pub drive: Option<DriveCheck>,
}

/// A mover standing on the path at t = 0.
#[derive(Debug, Clone, Serialize)]
pub struct MoverOnPath {
    /// The mover's name (`mover #k` when unnamed).
    pub mover: String,
    /// The first segment whose swept disc touches it.
    pub segment: usize,
}

/// The movers whose colliders (where they stand now: t = 0 for a fresh world) the disc of
/// `r` swept along `segments` touches, with the first segment that does.
fn movers_met(world: &World, segments: &[(usize, Vec2, Vec2)], r: f64) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    if world.movers.is_empty() {
        return out;
    }
    let mut seen: Vec<ColliderHandle> = Vec::new();
    // Movers are kinematic bodies' colliders: the query sees only them.
    let q = world
        .physics
        .query_pipeline_with_filter(rapier2d::prelude::QueryFilter::only_kinematic());
    for &(i, a, b) in segments {
        for h in swept_disc_hits(&q, a, b, r) {
            if matches!(world.tag(h), Some(ColliderTag::Mover(_))) && !seen.contains(&h) {
                seen.push(h);
                out.push((world.label(h), i));
            }
        }
    }
    out
}

impl Validation {
    /// The problem to read first, or the length and clearance of a valid path.
    pub fn headline(&self) -> String {
        match self.problems.first() {
            Some(p) => p.clone(),
            None if self.footprint.is_some() => format!(
                "length {:.3}, min clearance {:.3} from the footprint",
                self.length, self.min_clearance
            ),
            None => format!(
                "length {:.3}, min clearance {:.3} (radius {})",
                self.length, self.min_clearance, self.radius
            ),
        }
    }
}

fn xy(v: Vec2) -> [f64; 2] {
    [v.x, v.y]
}

/// Validate `points` on `world` (see the module docs for what is checked). For several
/// paths on one world, a [`Validator`] rasterises the optimum's grid once.
pub fn validate(world: &World, points: &[Vec2], checks: &Checks) -> Validation {
    Validator::new(world).validate(points, checks)
}

/// Validates any number of paths on one world for one robot; the grid the exact optimum
/// needs is built once, when first asked for.
pub struct Validator<'w> {
    world: &'w World,
    /// The robot whose disc is swept (radius, and radius + safety) and whose scale sets the
    /// default tolerances.
    robot: RobotSpec,
    grid: std::sync::OnceLock<crate::grid::Grid>,
}

impl<'w> Validator<'w> {
    /// A validator for `world` and the world file's own robot (its `[robot]` table); the
    /// optimum's grid is rasterised when first needed.
    pub fn new(world: &'w World) -> Self {
        Self::for_robot(world, world.spec.robot.clone())
    }

    /// A validator for `robot` on `world` (`--radius`, `--safety`: the robot given as a
    /// value, the world's `[robot]` table not read). It is not checked again: a robot from
    /// [`RobotSpec::overridden`] or a world file has been.
    pub fn for_robot(world: &'w World, robot: RobotSpec) -> Self {
        Validator {
            world,
            robot,
            grid: std::sync::OnceLock::new(),
        }
    }

    /// The robot the paths are checked for.
    pub fn robot(&self) -> &RobotSpec {
        &self.robot
    }

    /// See [`validate`].
    pub fn validate(&self, points: &[Vec2], checks: &Checks) -> Validation {
        check(self, points, checks)
    }
}

/// What the checks found: the problems (each with the verdict it stands for) and the
/// warnings, in the order found. The report sorts the problems by verdict, stably, so
/// that within a verdict the order here is the order read.
#[derive(Default)]
struct Findings {
    problems: Vec<(Verdict, String)>,
    warnings: Vec<String>,
}

/// The five checks of the module docs in their order, then the report. Each check is its
/// own helper; this one only fixes the robot, the ends and their tolerances they share.
fn check(v: &Validator, points: &[Vec2], checks: &Checks) -> Validation {
    let world = v.world;
    let spec = &world.spec;
    let (radius, safety) = (v.robot.radius, v.robot.safety);
    let start = checks.start.unwrap_or(spec.start);
    let goal = checks.goal.unwrap_or(spec.goal);
    let tol = default_tolerance_for(&v.robot, spec.cell);
    let start_tolerance = checks.start_tolerance.unwrap_or(tol);
    let goal_tolerance = checks.goal_tolerance.unwrap_or(tol);
    let mut found = Findings::default();
    let n = points.len();
    let length = crate::path::polyline_length(points);

    // 1. Inside the world.
    let (outside, frame_hint) = check_inside(world, points, &mut found);

    // 2. Endpoints.
    let (first, last) = (points[0], points[n - 1]);
    let (start_offset, goal_offset) = check_ends(
        (first, last),
        (start, start_tolerance),
        (goal, goal_tolerance),
        &mut found,
    );

    // 3. Clearance: the swept disc of radius (a verdict) and radius + safety (a warning).
    let segments = segments_of(points);
    let sweep = match &v.robot.footprint {
        None => Sweep::along(world, &segments, radius, safety),
        Some(fp) => Sweep::of_footprint(world, fp, &footprint_moves(points, checks), safety),
    };
    sweep.report(radius, safety, v.robot.footprint.is_some(), &mut found);
    // Movers where they stand at t = 0: not obstacles of the static check (they move on),
    // but a path through one parked there is worth a warning (issue #41: it was silent).
    let movers_on_path = movers_met(world, &segments, radius);
    warn_movers_on_path(&movers_on_path, &mut found);

    // 4. Feasibility.
    let mut shape = Feasibility::of(points, checks, spec.cell);
    if let Some(yaws) = checks.headings.as_deref().filter(|y| y.len() == n) {
        // A point repeated with another heading is a turn in place, not a repeat.
        shape
            .duplicates
            .retain(|&i| crate::world::motion::wrap(yaws[i] - yaws[i - 1]).abs() <= 1e-12);
    }
    if v.robot.drive.car().is_some() && checks.min_segment.is_none() {
        // A car's path is a curve sampled densely (antnav writes a point every 2 degrees of
        // turning): its short segments are the samples, not a flaw; `--min-segment` still
        // holds it to a limit.
        shape.short_segments.clear();
    }
    shape.report(points, checks, &mut found);
    if n == 1 {
        found
            .warnings
            .push("a single point: the path has no segment".into());
    }

    // 6 (read before the optimum, reported after the shape). Drivability of a car.
    let drive = v
        .robot
        .drive
        .car()
        .map(|car| drive_check(points, checks.headings.as_deref(), car, safety, &mut found));

    // 5. The optimum.
    let (optimum_length, optimum_note) = match checks.optimum {
        false => (None, None),
        true => optimum_between(v, first, last)
            .map_or_else(|why| (None, Some(why)), |l| (Some(l), None)),
    };
    let length_ratio = optimum_length.filter(|&o| o > 0.0).map(|o| length / o);

    let Findings {
        mut problems,
        warnings,
    } = found;
    problems.sort_by_key(|(v, _)| *v);
    let verdict = problems.first().map_or(Verdict::Valid, |(v, _)| *v);
    Validation {
        valid: verdict == Verdict::Valid,
        verdict,
        problems: problems.into_iter().map(|(_, p)| p).collect(),
        warnings,
        points: n,
        length,
        radius,
        footprint: v.robot.footprint.as_ref().map(|fp| fp.to_pairs()),
        headings: v.robot.footprint.as_ref().map(|_| match checks.headings {
            Some(_) => "given",
            None => "along_segments",
        }),
        safety,
        start: xy(start),
        goal: xy(goal),
        start_offset,
        goal_offset,
        start_tolerance,
        goal_tolerance,
        outside_points: outside.len(),
        first_outside: outside.first().copied(),
        min_clearance: sweep.nearest.as_ref().map_or(f64::MAX, |m| m.clearance),
        min_clearance_at: sweep.nearest,
        collision_count: sweep.collision_count,
        collisions: sweep.collisions,
        safety_count: sweep.safety_count,
        safety_violations: sweep.safety_violations,
        max_turn_deg: shape.max_turn_deg,
        sharp_turns: shape.sharp_turns,
        short_segments: shape.short_segments.into_iter().take(MAX_LISTED).collect(),
        duplicates: shape.duplicates.into_iter().take(MAX_LISTED).collect(),
        optimum_length,
        movers_on_path: movers_on_path
            .into_iter()
            .map(|(mover, segment)| MoverOnPath { mover, segment })
            .collect(),
        length_ratio,
        optimum_note,
        frame_hint,
        drive,
    }
}

/// Check 6 ([`DriveCheck`]): the curve through `points` against the car's limits; each
/// break is an infeasibility with the point and the value.
fn drive_check(
    points: &[Vec2],
    yaws: Option<&[f64]>,
    car: &crate::world::CarSpec,
    safety: f64,
    found: &mut Findings,
) -> DriveCheck {
    let radius = car.min_turning_radius();
    let limit = 1.0 / radius;
    // Curvatures are compared with a relative slack of 1e-9 (points rounded in a file).
    let over = |k: f64| k > limit * (1.0 + 1e-9);
    let n = points.len();
    let scale = points
        .iter()
        .fold(1.0f64, |m, p| m.max(p.abs().max_element()));
    let same = |a: Vec2, b: Vec2| a.distance(b) <= 1e-9 * scale;
    // The points without repeats, each with its index in the file.
    let mut idx: Vec<usize> = Vec::with_capacity(n);
    let mut spins: Vec<(usize, f64)> = Vec::new();
    for i in 0..n {
        let repeat = idx.last().copied().filter(|&j| same(points[i], points[j]));
        let Some(j) = repeat else {
            idx.push(i);
            continue;
        };
        if let Some(y) = yaws.filter(|y| y.len() == n) {
            let turn = crate::world::motion::wrap(y[i] - y[j]).abs();
            if turn > 1e-6 {
                spins.push((j, turn));
            }
        }
    }
    if let Some(&(j, turn)) = spins.first() {
        found.problems.push((
            Verdict::Infeasible,
            format!(
                "turn in place at point {j}: {:.1} degrees; a car-like robot cannot turn \
                 without driving ({} such points)",
                turn.to_degrees(),
                spins.len()
            ),
        ));
    }
    let mut max_curvature = 0.0f64;
    let mut max_at = None;
    let mut reversals = Vec::new();
    let mut deviation = 0.0f64;
    let mut worst_curve: Option<(usize, f64)> = None;
    let mut worst_dev: Option<(usize, f64)> = None;
    for w in idx.windows(3) {
        let (a, b, c) = (points[w[0]], points[w[1]], points[w[2]]);
        let (u, v) = (b - a, c - b);
        if u.dot(v) < 0.0 {
            // The direction of travel turns by more than 90 degrees: a cusp.
            reversals.push(w[1]);
            continue;
        }
        // Menger: 4 x area / product of the sides = 2 |u x v| / (|u| |v| |c - a|).
        let k = 2.0 * u.perp_dot(v).abs() / (u.length() * v.length() * (c - a).length());
        if k > max_curvature {
            max_curvature = k;
            max_at = Some(w[1]);
        }
        if over(k) && worst_curve.is_none_or(|(_, x)| k > x) {
            worst_curve = Some((w[1], k));
        }
        if k > 0.0 {
            for (seg, l) in [(w[0], u.length()), (w[1], v.length())] {
                let half = (0.5 * l * k).min(1.0);
                let s = (1.0 - (1.0 - half * half).sqrt()) / k;
                deviation = deviation.max(s);
                if s > safety && worst_dev.is_none_or(|(_, x)| s > x) {
                    worst_dev = Some((seg, s));
                }
            }
        }
    }
    if let Some((i, k)) = worst_curve {
        found.problems.push((
            Verdict::Infeasible,
            format!(
                "curvature {k:.4} at point {i} (a turn of radius {:.4}): over the car's \
                 limit 1 / {radius:.4}",
                1.0 / k
            ),
        ));
    }
    if let Some((seg, s)) = worst_dev {
        found.problems.push((
            Verdict::Infeasible,
            format!(
                "the curve a car drives through the points strays {s:.4} from segment {seg}, \
                 more than the safety margin {safety}: the segments checked are not what it \
                 drives (sample the path more densely)"
            ),
        ));
    }
    if let Some(&i) = reversals.first()
        && !car.reverse
    {
        found.problems.push((
            Verdict::Infeasible,
            format!(
                "reversal at point {i}: the path turns back on itself, and this car may not \
                 reverse (reverse = false); {} such points",
                reversals.len()
            ),
        ));
    }
    if let Some(y) = yaws.filter(|y| y.len() == n) {
        // Between two points, the heading can change no faster than the circle of radius R
        // turns over their chord: |dyaw| <= 2 asin(chord / 2R).
        let mut worst: Option<(usize, f64, f64, f64)> = None;
        for w in idx.windows(2) {
            let chord = points[w[0]].distance(points[w[1]]);
            let turn = crate::world::motion::wrap(y[w[1]] - y[w[0]]).abs();
            let most = if chord >= 2.0 * radius {
                std::f64::consts::PI
            } else {
                2.0 * (0.5 * chord / radius).asin()
            };
            if turn > most * (1.0 + 1e-9) + 1e-12 && worst.is_none_or(|(_, t, ..)| turn > t) {
                worst = Some((w[0], turn, most, chord));
            }
        }
        if let Some((i, turn, most, chord)) = worst {
            found.problems.push((
                Verdict::Infeasible,
                format!(
                    "heading jump on segment {i}: {:.2} degrees over {:.4}, where a turn of \
                     radius {radius:.4} allows {:.2}",
                    turn.to_degrees(),
                    chord,
                    most.to_degrees()
                ),
            ));
        }
    }
    DriveCheck {
        kind: "ackermann",
        min_turning_radius: radius,
        reverse: car.reverse,
        max_curvature,
        max_curvature_at: max_at,
        reversals,
        max_chord_deviation: deviation,
    }
}

/// Check 1: the points outside the world's bounds, by index. The first is a problem; when
/// most are outside, the path is likely in another frame, and the shift that would bring it
/// in (if one does) is a second problem and the report's `frame_hint`.
fn check_inside(
    world: &World,
    points: &[Vec2],
    found: &mut Findings,
) -> (Vec<usize>, Option<String>) {
    let spec = &world.spec;
    let n = points.len();
    let (lo, hi) = (
        world.origin,
        world.origin + Vec2::new(spec.width, spec.height),
    );
    let inside = |p: Vec2| p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y;
    let outside: Vec<usize> = (0..n).filter(|&i| !inside(points[i])).collect();
    let mut frame_hint = None;
    if let Some(&i) = outside.first() {
        let p = points[i];
        found.problems.push((
            Verdict::Outside,
            format!(
                "leaves the world: point {i} [{}, {}] is outside [{}, {}] x [{}, {}] \
                 ({} of {n} points outside)",
                p.x,
                p.y,
                lo.x,
                hi.x,
                lo.y,
                hi.y,
                outside.len()
            ),
        ));
        if 2 * outside.len() > n {
            frame_hint = frame_hint_for(world, points);
            if let Some(h) = &frame_hint {
                found.problems.push((Verdict::Outside, h.clone()));
            }
        }
    }
    (outside, frame_hint)
}

/// Check 2: how far the path's `first` and `last` points are from the start and the goal;
/// farther than the tolerance is a problem (the start's named before the goal's).
fn check_ends(
    (first, last): (Vec2, Vec2),
    (start, start_tolerance): (Vec2, f64),
    (goal, goal_tolerance): (Vec2, f64),
    found: &mut Findings,
) -> (f64, f64) {
    let (start_offset, goal_offset) = (first.distance(start), last.distance(goal));
    if start_offset > start_tolerance {
        found.problems.push((
            Verdict::Disconnected,
            format!(
                "does not start at the start: the first point [{}, {}] is {start_offset:.3} \
                 from [{}, {}] (tolerance {start_tolerance})",
                first.x, first.y, start.x, start.y
            ),
        ));
    }
    if goal_offset > goal_tolerance {
        found.problems.push((
            Verdict::Disconnected,
            format!(
                "does not reach the goal: the last point [{}, {}] is {goal_offset:.3} from \
                 [{}, {}] (tolerance {goal_tolerance})",
                last.x, last.y, goal.x, goal.y
            ),
        ));
    }
    (start_offset, goal_offset)
}

/// The path's segments as (index, from, to); a single point is one segment of length 0, so
/// that the disc standing there is checked too.
fn segments_of(points: &[Vec2]) -> Vec<(usize, Vec2, Vec2)> {
    let n = points.len();
    if n == 1 {
        vec![(0, points[0], points[0])]
    } else {
        (0..n - 1).map(|i| (i, points[i], points[i + 1])).collect()
    }
}

/// Check 3's findings: the contacts of the disc of the robot's radius swept along the path
/// (a verdict) and of radius + safety (a warning), each list kept to [`MAX_LISTED`] but
/// counted in full (segments that touch), and the path's closest approach to any collider.
struct Sweep {
    collision_count: usize,
    collisions: Vec<Contact>,
    safety_count: usize,
    safety_violations: Vec<Contact>,
    nearest: Option<Nearest>,
}

impl Sweep {
    /// Sweep the discs of `radius` and (when `safety` > 0) `radius + safety` along every
    /// segment against the static colliders, and find the closest approach.
    fn along(world: &World, segments: &[(usize, Vec2, Vec2)], radius: f64, safety: f64) -> Self {
        let (mut collision_count, mut collisions) = (0, Vec::new());
        let (mut safety_count, mut safety_violations) = (0, Vec::new());
        let mut nearest: Option<Nearest> = None;
        for &(i, a, b) in segments {
            let touched = contacts(world, i, a, b, radius);
            if !touched.is_empty() {
                collision_count += 1;
                collisions.extend(
                    touched
                        .into_iter()
                        .take(MAX_LISTED - collisions.len().min(MAX_LISTED)),
                );
            }
            if safety > 0.0 {
                let close = contacts(world, i, a, b, radius + safety);
                if !close.is_empty() {
                    safety_count += 1;
                    safety_violations.extend(
                        close
                            .into_iter()
                            .take(MAX_LISTED - safety_violations.len().min(MAX_LISTED)),
                    );
                }
            }
            if let Some(near) = closest(world, i, a, b)
                && nearest
                    .as_ref()
                    .is_none_or(|m| near.clearance < m.clearance)
            {
                nearest = Some(near);
            }
        }
        Sweep {
            collision_count,
            collisions,
            safety_count,
            safety_violations,
            nearest,
        }
    }

    /// The first collision as a problem; else the first breach of the safety margin as a
    /// warning (a path that collides need not be told it is also too close).
    fn report(&self, radius: f64, safety: f64, footprint: bool, found: &mut Findings) {
        let more = |n: usize| {
            if n > 1 {
                format!("; {n} motions collide")
            } else {
                String::new()
            }
        };
        if let Some(c) = self.collisions.first() {
            let collision_count = self.collision_count;
            let what = match (footprint, c.pose) {
                (true, Some([x, y, yaw])) => format!(
                    "collision: the footprint {} touches {} at [{:.3}, {:.3}] (the robot at \
                     [{x:.3}, {y:.3}] facing {:.1} degrees), {:.3} deep{}",
                    where_in(c),
                    c.obstacle,
                    c.point[0],
                    c.point[1],
                    yaw.to_degrees(),
                    c.depth,
                    more(collision_count)
                ),
                _ => format!(
                    "collision: segment {} touches {} at [{:.3}, {:.3}] (the robot's centre at \
                     [{:.3}, {:.3}]), {:.3} deep for radius {radius}{}",
                    c.segment,
                    c.obstacle,
                    c.point[0],
                    c.point[1],
                    c.at[0],
                    c.at[1],
                    c.depth,
                    if collision_count > 1 {
                        format!("; {collision_count} segments collide")
                    } else {
                        String::new()
                    }
                ),
            };
            found.problems.push((Verdict::Collision, what));
        } else if let Some(c) = self.safety_violations.first() {
            found.warnings.push(if footprint {
                format!(
                    "within the safety margin: the footprint {} comes {:.3} closer to {} than \
                     safety = {safety} ({} motions)",
                    where_in(c),
                    c.depth,
                    c.obstacle,
                    self.safety_count
                )
            } else {
                format!(
                    "within the safety margin: segment {} comes {:.3} closer to {} than radius + \
                     safety = {} ({} segments)",
                    c.segment,
                    c.depth,
                    c.obstacle,
                    radius + safety,
                    self.safety_count
                )
            });
        }
    }

    /// Check 3 for a footprint robot: every motion (straight, turn in place, or both, see
    /// [`footprint_moves`]) checked exactly with [`World::footprint_hits`] against margin 0
    /// (a verdict) and `safety` (a warning); the clearance is the footprint's.
    fn of_footprint(
        world: &World,
        fp: &crate::world::Footprint,
        moves: &[PathMove],
        safety: f64,
    ) -> Self {
        let (mut collision_count, mut collisions) = (0, Vec::new());
        let (mut safety_count, mut safety_violations) = (0, Vec::new());
        let mut nearest: Option<Nearest> = None;
        let contact = |fm: &PathMove, hit: crate::world::motion::MoveHit| Contact {
            segment: fm.index,
            at: xy(hit.pose.at),
            point: xy(hit.point),
            obstacle: hit
                .collider
                .map_or_else(|| "border".into(), |h| world.label(h)),
            depth: hit.depth,
            pose: Some(hit.pose.to_triple()),
            turning: fm.turning,
        };
        for fm in moves {
            let touched = world.footprint_hits(fp, &fm.motion, 0.0);
            if !touched.is_empty() {
                collision_count += 1;
                for hit in touched {
                    if collisions.len() < MAX_LISTED {
                        collisions.push(contact(fm, hit));
                    }
                }
            }
            if safety > 0.0 {
                let close = world.footprint_hits(fp, &fm.motion, safety);
                if !close.is_empty() {
                    safety_count += 1;
                    for hit in close {
                        if safety_violations.len() < MAX_LISTED {
                            safety_violations.push(contact(fm, hit));
                        }
                    }
                }
            }
            let (clearance, t) = world.footprint_clearance(fp, &fm.motion);
            if nearest.as_ref().is_none_or(|m| clearance < m.clearance) {
                let pose = fm.motion.at(t);
                nearest = Some(Nearest {
                    segment: fm.index,
                    at: xy(pose.at),
                    obstacle: nearest_label(world, fp, pose),
                    clearance,
                });
            }
        }
        // Within each list, the contacts in path order, the first contact of a motion first.
        Sweep {
            collision_count,
            collisions,
            safety_count,
            safety_violations,
            nearest,
        }
    }
}

/// "on segment 3" or "turning in place at point 3".
fn where_in(c: &Contact) -> String {
    crate::world::motion::place(c.segment, c.turning)
}

/// The name of the collider (or `border`) nearest the footprint at `pose`.
fn nearest_label(world: &World, fp: &crate::world::Footprint, pose: Pose) -> String {
    let d = world.footprint_distance(fp, pose);
    if world.border_distance(pose.at) - fp.circumscribed_radius() <= d {
        let corners = fp.placed(&pose.to_pose2());
        if corners
            .iter()
            .any(|&c| world.border_distance(c) <= d + world.tolerance())
        {
            return "border".into();
        }
    }
    let single = crate::world::motion::Move {
        from: pose,
        to: pose,
    };
    world
        .footprint_hits(fp, &single, d + world.tolerance())
        .into_iter()
        .find_map(|h| h.collider)
        .map_or_else(|| "border".into(), |h| world.label(h))
}

/// The motions a footprint robot makes along `points`: with [`Checks::headings`], from each
/// pose straight to the next (position and heading together, segment `i` from point `i`);
/// without, facing along each segment and turning in place at its corners, the shorter way
/// round (the rule [`crate::world::motion::poses_of`] states). A single point is the robot
/// standing there.
fn footprint_moves(points: &[Vec2], checks: &Checks) -> Vec<PathMove> {
    use crate::world::motion::Pose as P;
    if let Some(yaws) = checks
        .headings
        .as_deref()
        .filter(|y| y.len() == points.len())
    {
        let poses: Vec<P> = points
            .iter()
            .zip(yaws)
            .map(|(&p, &y)| P::new(p, y))
            .collect();
        return crate::world::motion::moves_of(&poses)
            .into_iter()
            .enumerate()
            .map(|(i, motion)| PathMove {
                index: i,
                turning: motion.from.at == motion.to.at && motion.turns(),
                motion,
            })
            .collect();
    }
    let mut out = crate::world::motion::rule_moves(points);
    if out.is_empty() {
        let p = P::new(points[0], 0.0);
        out.push(PathMove {
            index: 0,
            turning: false,
            motion: Move { from: p, to: p },
        });
    }
    out
}

/// The warning for movers that stand on the path at t = 0 (the first named, with how many
/// in all): the static check leaves them out, the simulation does not.
fn warn_movers_on_path(movers: &[(String, usize)], found: &mut Findings) {
    if let Some((name, seg)) = movers.first() {
        found.warnings.push(format!(
            "mover {name} stands on the path at t = 0 (segment {seg}{}): the static check \
             leaves movers out; `antnav simulate` drives their motion",
            if movers.len() > 1 {
                format!("; {} movers in all", movers.len())
            } else {
                String::new()
            }
        ));
    }
}

/// Check 4's findings, the path's shape: repeated points, segments shorter than the limit
/// (the cell, or `min_segment`), and the turns between successive segments of non-zero
/// length. Each is a warning unless its limit was asked for ([`Feasibility::report`]).
struct Feasibility {
    duplicates: Vec<usize>,
    short_segments: Vec<usize>,
    short_limit: f64,
    turn_limit: f64,
    max_turn_deg: f64,
    /// The first [`MAX_LISTED`] turns over `turn_limit`, and how many there are in all.
    sharp_turns: Vec<Turn>,
    sharp_count: usize,
}

impl Feasibility {
    /// Measure `points` against `checks`' limits, the short-segment limit `cell` by default.
    fn of(points: &[Vec2], checks: &Checks, cell: f64) -> Self {
        let n = points.len();
        // A step this short counts as a repeated point, not a segment.
        let repeated = |i: usize, d: f64| d <= 1e-6 * (1.0 + points[i].abs().max_element());
        let mut duplicates = Vec::new();
        let mut short_segments = Vec::new();
        let short_limit = checks.min_segment.unwrap_or(cell);
        for i in 1..n {
            let d = points[i].distance(points[i - 1]);
            if repeated(i, d) {
                duplicates.push(i);
            } else if d < short_limit {
                short_segments.push(i - 1);
            }
        }
        let turn_limit = checks.max_turn_deg.unwrap_or(REPORTED_TURN_DEG);
        let mut max_turn_deg = 0.0f64;
        let mut sharp_turns = Vec::new();
        let mut sharp_count = 0usize;
        let mut prev: Option<Vec2> = None;
        for i in 1..n {
            let d = points[i] - points[i - 1];
            if repeated(i, d.length()) {
                continue;
            }
            if let Some(p) = prev {
                let angle = p.perp_dot(d).atan2(p.dot(d)).abs().to_degrees();
                max_turn_deg = max_turn_deg.max(angle);
                if angle > turn_limit {
                    sharp_count += 1;
                    if sharp_turns.len() < MAX_LISTED {
                        sharp_turns.push(Turn {
                            index: i - 1,
                            angle_deg: angle,
                        });
                    }
                }
            }
            prev = Some(d);
        }
        Feasibility {
            duplicates,
            short_segments,
            short_limit,
            turn_limit,
            max_turn_deg,
            sharp_turns,
            sharp_count,
        }
    }

    /// The first sharp turn, short segment and repeated point, in that order: each a
    /// problem when `checks` asked for its limit, a warning otherwise.
    fn report(&self, points: &[Vec2], checks: &Checks, found: &mut Findings) {
        let mut feasibility = Vec::new();
        if let Some(t) = self.sharp_turns.first() {
            feasibility.push((
                checks.max_turn_deg.is_some(),
                format!(
                    "sharp turn: {:.1} degrees at point {} (limit {}; {} such turns)",
                    t.angle_deg, t.index, self.turn_limit, self.sharp_count
                ),
            ));
        }
        if let Some(&s) = self.short_segments.first() {
            feasibility.push((
                checks.min_segment.is_some(),
                format!(
                    "short segment: segment {s} is {:.4} long, under {} ({} such segments)",
                    points[s].distance(points[s + 1]),
                    self.short_limit,
                    self.short_segments.len()
                ),
            ));
        }
        if let Some(&d) = self.duplicates.first() {
            feasibility.push((
                checks.reject_duplicates,
                format!(
                    "repeated point: point {d} equals point {} ({} repeats)",
                    d - 1,
                    self.duplicates.len()
                ),
            ));
        }
        for (is_error, what) in feasibility {
            if is_error {
                found.problems.push((Verdict::Infeasible, what));
            } else {
                found.warnings.push(what);
            }
        }
    }
}

/// The colliders `q` sees that the disc of radius `r` (at least 1e-4) swept from `a` to `b`
/// touches.
fn swept_disc_hits(
    q: &rapier2d::prelude::QueryPipeline<'_>,
    a: Vec2,
    b: Vec2,
    r: f64,
) -> Vec<ColliderHandle> {
    let r = r.max(1e-4);
    if a.distance_squared(b) < 1e-12 {
        q.intersect_shape(Pose2::translation(a.x, a.y), &Ball::new(r))
            .map(|(h, _)| h)
            .collect()
    } else {
        // A touch parry's test reports for a graze it cannot resolve is checked by the
        // segment's distance (`capsule_meets`).
        q.intersect_shape(Pose2::IDENTITY, &Capsule::new(a, b, r))
            .filter(|(_, co)| crate::world::capsule_meets(co, a, b, r))
            .map(|(h, _)| h)
            .collect()
    }
}

/// Every collider the disc of radius `r` touches moving from `a` to `b`, with the first
/// contact along the segment and the deepest reach into the collider.
fn contacts(world: &World, seg: usize, a: Vec2, b: Vec2, r: f64) -> Vec<Contact> {
    let r = r.max(1e-4);
    let hits = swept_disc_hits(&world.query(), a, b, r);
    let d = b - a;
    let opts = ShapeCastOptions {
        max_time_of_impact: 1.0,
        target_distance: 0.0,
        stop_at_penetration: true,
        compute_impact_geometry_on_penetration: false,
    };
    hits.into_iter()
        .map(|h| {
            let co = &world.physics.colliders[h];
            if world.tag(h) == Some(ColliderTag::Border) {
                return border_contact(world, seg, a, b, r);
            }
            let (pos, shape) = (co.position(), co.shape());
            // The first touch along the segment: a time of impact of the disc on this collider.
            let t = query::cast_shapes(
                &Pose2::translation(a.x, a.y),
                d,
                &Ball::new(r),
                pos,
                Vec2::ZERO,
                shape,
                opts,
            )
            .ok()
            .flatten()
            .map_or(0.0, |hit| hit.time_of_impact.clamp(0.0, 1.0));
            let at = a + d * t;
            let point = shape.project_point(pos, at, false).point;
            // Deepest reach: the radius minus the segment's signed distance to the collider.
            let depth = if a.distance_squared(b) < 1e-12 {
                let p = shape.project_point(pos, a, false);
                let dist = p.point.distance(a);
                r + if p.is_inside { dist } else { -dist }
            } else {
                let segment = Segment::new(a, b);
                match query::distance(&Pose2::IDENTITY, &segment, pos, shape) {
                    Ok(dist) if dist.distance > 0.0 => r - dist.distance,
                    _ => match query::contact(&Pose2::IDENTITY, &segment, pos, shape, 0.0) {
                        Ok(Some(c)) => r - c.dist.min(0.0),
                        _ => r,
                    },
                }
            };
            Contact {
                segment: seg,
                at: xy(at),
                point: xy(point),
                obstacle: world.label(h),
                depth: depth.max(0.0),
                pose: None,
                turning: false,
            }
        })
        .collect()
}

/// Where the disc of radius `r` moving from `a` to `b` first comes within `r` of the
/// border, from the world's box: each side's distance is linear along the segment.
fn border_contact(world: &World, seg: usize, a: Vec2, b: Vec2, r: f64) -> Contact {
    let lo = world.origin;
    let hi = lo + Vec2::new(world.spec.width, world.spec.height);
    // (distance at a, at b, the point on the side for a centre c)
    type OnSide = fn(Vec2, Vec2, Vec2) -> Vec2;
    let sides: [(f64, f64, OnSide); 4] = [
        (a.x - lo.x, b.x - lo.x, |c, lo, _| Vec2::new(lo.x, c.y)),
        (hi.x - a.x, hi.x - b.x, |c, _, hi| Vec2::new(hi.x, c.y)),
        (a.y - lo.y, b.y - lo.y, |c, lo, _| Vec2::new(c.x, lo.y)),
        (hi.y - a.y, hi.y - b.y, |c, _, hi| Vec2::new(c.x, hi.y)),
    ];
    let mut first = (f64::MAX, Vec2::ZERO);
    for (da, db, on_side) in sides {
        let t = if da <= r {
            0.0
        } else if db < r {
            ((da - r) / (da - db)).clamp(0.0, 1.0)
        } else {
            continue;
        };
        if t < first.0 {
            let c = a + (b - a) * t;
            first = (t, on_side(c, lo, hi));
        }
    }
    let t = if first.0 == f64::MAX { 0.0 } else { first.0 };
    Contact {
        segment: seg,
        at: xy(a + (b - a) * t),
        point: xy(first.1),
        obstacle: "border".into(),
        // Deepest at an end: the distance to the sides is least there.
        depth: (r - world.border_distance(a).min(world.border_distance(b))).max(0.0),
        pose: None,
        turning: false,
    }
}

/// The segment's closest approach to any collider ([`World::segment_nearest`]).
fn closest(world: &World, seg: usize, a: Vec2, b: Vec2) -> Option<Nearest> {
    let (clearance, at, h) = world.segment_nearest(a, b)?;
    Some(Nearest {
        segment: seg,
        at: xy(at),
        obstacle: h.map_or_else(|| "border".to_string(), |h| world.label(h)),
        clearance,
    })
}

/// The exact optimum between two points for the disc of radius + safety.
fn optimum_between(v: &Validator, a: Vec2, b: Vec2) -> Result<f64, String> {
    let world = v.world;
    use crate::planner::baselines::{MAX_VISIBILITY_VERTICES, visibility_graph_path};
    // A footprint robot's optimum is its inscribed disc's: a lower bound on the footprint's.
    let r = v.robot.end_inflation();
    for (p, which) in [(a, "first"), (b, "last")] {
        if world.clearance(p) <= r {
            return Err(format!(
                "no optimum: the path's {which} point keeps less than radius + safety = {r} \
                 from the obstacles"
            ));
        }
    }
    if world.spec.obstacles.len() > MAX_VISIBILITY_VERTICES / 4 {
        return Err(format!(
            "no optimum: {} obstacles are too many for the visibility graph",
            world.spec.obstacles.len()
        ));
    }
    let grid = v.grid.get_or_init(|| {
        let robot = match &v.robot.footprint {
            Some(fp) => RobotSpec::disc(fp.inscribed_radius(), v.robot.safety),
            None => v.robot.clone(),
        };
        crate::grid::Grid::for_robot(world, &robot)
    });
    let los = crate::planner::LineOfSight::new(world, grid);
    match visibility_graph_path(&los, a, b, MAX_VISIBILITY_VERTICES) {
        Ok(Some(p)) => Ok(crate::path::polyline_length(&p)),
        Ok(None) => Err("no optimum: no path joins the path's ends for radius + safety".into()),
        Err(why) => Err(format!("no optimum: {why}")),
    }
}

/// When the path lies mostly outside the world: the shift (a ROS map's origin, cells read as
/// metres, or the offset between the two boxes) that brings all of it inside.
fn frame_hint_for(world: &World, points: &[Vec2]) -> Option<String> {
    let spec = &world.spec;
    let (lo, hi) = (
        world.origin,
        world.origin + Vec2::new(spec.width, spec.height),
    );
    let fits = |f: &dyn Fn(Vec2) -> Vec2| {
        points.iter().all(|&p| {
            let q = f(p);
            q.x >= lo.x && q.y >= lo.y && q.x <= hi.x && q.y <= hi.y
        })
    };
    let (pmin, pmax) = points.iter().fold(
        (Vec2::splat(f64::MAX), Vec2::splat(f64::MIN)),
        |(a, b), &p| (a.min(p), b.max(p)),
    );
    let span = format!(
        "the path spans [{}, {}] x [{}, {}]",
        pmin.x, pmax.x, pmin.y, pmax.y
    );
    let o = world.origin;
    if o != Vec2::ZERO {
        if fits(&|p| p + o) {
            return Some(format!(
                "wrong frame? {span}; shifted by the map's origin [{}, {}] it lies inside",
                o.x, o.y
            ));
        }
        if fits(&|p| p - o) {
            return Some(format!(
                "wrong frame? {span}; shifted by minus the map's origin [{}, {}] it lies inside",
                -o.x, -o.y
            ));
        }
    }
    let c = spec.cell;
    if c > 0.0 && c != 1.0 && fits(&|p| o + p * c) {
        return Some(format!(
            "wrong frame? {span}; read as cells ({c} per cell, from the origin) it lies inside"
        ));
    }
    let to_start = spec.start - points[0];
    if fits(&|p| p + to_start) {
        return Some(format!(
            "wrong frame? {span}; shifted by [{}, {}] (its first point onto the start) it lies \
             inside",
            to_start.x, to_start.y
        ));
    }
    let size = pmax - pmin;
    if size.x <= spec.width && size.y <= spec.height {
        let shift = (lo + hi) * 0.5 - (pmin + pmax) * 0.5;
        return Some(format!(
            "wrong frame? {span}; shifted by [{}, {}] it would lie inside the world",
            shift.x, shift.y
        ));
    }
    Some(format!(
        "wrong frame? {span}, larger than the world ({} x {})",
        spec.width, spec.height
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 x 1 robot turning 90 degrees where its front nearly meets a wall: both straight
    /// segments are clear, the turn in place sweeps a corner into the wall. `validate`
    /// names the turn; the same path with headings that turn away from the wall is valid.
    #[test]
    fn a_turn_in_place_that_sweeps_into_a_wall_is_a_collision() {
        let world = World::from_toml(
            "name = 'w'\nwidth = 10\nheight = 10\ncell = 0.25\nstart = [2, 5]\ngoal = [5, 8]\n\
             [robot]\nfootprint = [[1, 0.5], [-1, 0.5], [-1, -0.5], [1, -0.5]]\n\
             [[obstacles]]\nname = 'wall'\nshape = 'rectangle'\ncenter = [8, 5]\nsize = [3.9, 10]\n",
            None,
        )
        .unwrap();
        let pts = [
            Vec2::new(2.0, 5.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(5.0, 8.0),
        ];
        let v = validate(&world, &pts, &Checks::default());
        assert_eq!(v.verdict, Verdict::Collision, "{:?}", v.problems);
        assert_eq!(v.collision_count, 1, "{:?}", v.collisions);
        let c = &v.collisions[0];
        assert!(c.turning && c.segment == 1 && c.obstacle == "wall", "{c:?}");
        assert!(
            v.problems[0].contains("turning in place at point 1"),
            "{}",
            v.problems[0]
        );
        // The contact is inside the turn, not at either end.
        let yaw = c.pose.unwrap()[2];
        assert!(
            yaw > 0.01 && yaw < std::f64::consts::FRAC_PI_2 - 0.01,
            "{yaw}"
        );
        // As the disc round it, the first segment already collides (a false collision for
        // the robot, whose front keeps 0.05 from the wall there).
        let disc = validate_disc(&world, &pts);
        assert!(disc.collisions.iter().any(|c| !c.turning && c.segment == 0));
        // The same motions given as headings (a point per heading): the same verdict.
        let checks = Checks {
            headings: Some(vec![
                0.0,
                0.0,
                std::f64::consts::FRAC_PI_2,
                std::f64::consts::FRAC_PI_2,
            ]),
            ..Checks::default()
        };
        let posed = [pts[0], pts[1], pts[1], pts[2]];
        let g = validate(&world, &posed, &checks);
        assert_eq!(g.verdict, Verdict::Collision);
        assert!(g.collisions.iter().all(|c| c.turning), "{:?}", g.collisions);
        assert!(g.duplicates.is_empty());
    }

    fn validate_disc(world: &World, pts: &[Vec2]) -> Validation {
        let robot = RobotSpec {
            footprint: None,
            ..world.spec.robot.clone()
        };
        Validator::for_robot(world, robot).validate(pts, &Checks::default())
    }

    fn world() -> World {
        World::from_toml(
            "name = 'w'\nwidth = 20\nheight = 10\ncell = 0.5\nstart = [1, 5]\ngoal = [19, 5]\n\
             [robot]\nradius = 0.3\nsafety = 0.2\n\
             [[obstacles]]\nshape = 'rectangle'\ncenter = [10, 5]\nsize = [0.2, 6]\nname = 'wall'\n",
            None,
        )
        .unwrap()
    }

    fn v(pts: &[[f64; 2]], checks: &Checks) -> Validation {
        let p: Vec<Vec2> = pts.iter().map(|&[x, y]| Vec2::new(x, y)).collect();
        validate(&world(), &p, checks)
    }

    #[test]
    fn a_validator_for_another_robot_sweeps_its_disc_and_leaves_the_world_alone() {
        let w = world();
        let own = w.spec.robot.clone();
        // 0.4 past the wall's end (y 2 to 8): clear of the file's 0.3, not of a 0.5 disc.
        let p = [
            Vec2::new(1.0, 5.0),
            Vec2::new(10.0, 8.4),
            Vec2::new(19.0, 5.0),
        ];
        assert!(Validator::new(&w).validate(&p, &Checks::default()).valid);
        let wide = own.overridden(Some(0.5), Some(0.0)).unwrap();
        let v = Validator::for_robot(&w, wide.clone());
        assert_eq!(v.robot(), &wide);
        let r = v.validate(&p, &Checks::default());
        assert_eq!(r.verdict, Verdict::Collision, "{:?}", r.problems);
        assert_eq!((r.radius, r.safety), (0.5, 0.0));
        // Its tolerances are its own: half of 0.5.
        assert_eq!(r.goal_tolerance, 0.25);
        assert_eq!(w.spec.robot, own);
    }

    #[test]
    fn a_good_path_passes_and_each_bad_one_is_named() {
        let c = Checks::default();
        let good = v(&[[1.0, 5.0], [10.0, 8.7], [19.0, 5.0]], &c);
        assert!(good.valid, "{:?}", good.problems);
        assert!(good.min_clearance > 0.3 && good.min_clearance < 1.0);
        // Through the wall between two far points: a collision on segment 0, with depth.
        let thin = v(&[[1.0, 5.0], [19.0, 5.0]], &c);
        assert_eq!(thin.verdict, Verdict::Collision);
        assert_eq!(thin.collisions[0].obstacle, "wall");
        assert!(
            (thin.collisions[0].at[0] - 9.6).abs() < 1e-3,
            "{:?}",
            thin.collisions
        );
        assert!(thin.collisions[0].depth > 0.3);
        assert_eq!(thin.min_clearance, 0.0);
        // Clipping the wall's end: the disc touches though the centre line does not.
        let clip = v(&[[1.0, 5.0], [10.0, 8.2], [19.0, 5.0]], &c);
        assert_eq!(clip.verdict, Verdict::Collision, "{:?}", clip.problems);
        assert!(clip.min_clearance > 0.0 && clip.min_clearance < 0.3);
        assert!(clip.collisions[0].depth < 0.3);
        // Short of the goal.
        let short = v(&[[1.0, 5.0], [10.0, 8.7], [15.0, 5.0]], &c);
        assert_eq!(short.verdict, Verdict::Disconnected);
        assert!(short.problems[0].contains("does not reach the goal"));
        // Outside the world.
        let out = v(&[[1.0, 5.0], [10.0, 12.0], [19.0, 5.0]], &c);
        assert_eq!(out.verdict, Verdict::Outside);
        assert_eq!(out.first_outside, Some(1));
        // Too close for the safety margin only: valid with a warning.
        let near = v(&[[1.0, 5.0], [10.0, 8.45], [19.0, 5.0]], &c);
        assert!(near.valid, "{:?}", near.problems);
        assert!(near.safety_count > 0 && !near.warnings.is_empty());
    }

    #[test]
    fn feasibility_is_an_error_only_when_asked() {
        let zig = [
            [1.0, 5.0],
            [5.0, 9.0],
            [4.0, 9.0],
            [4.0, 9.0],
            [19.0, 8.8],
            [19.0, 5.0],
        ];
        let loose = v(&zig, &Checks::default());
        assert!(loose.valid, "{:?}", loose.problems);
        assert!(loose.max_turn_deg > 130.0);
        assert_eq!(loose.duplicates, vec![3]);
        assert!(!loose.warnings.is_empty());
        let strict = v(
            &zig,
            &Checks {
                max_turn_deg: Some(100.0),
                ..Checks::default()
            },
        );
        assert_eq!(strict.verdict, Verdict::Infeasible);
        let dup = v(
            &zig,
            &Checks {
                reject_duplicates: true,
                ..Checks::default()
            },
        );
        assert_eq!(dup.verdict, Verdict::Infeasible);
    }

    #[test]
    fn a_path_in_another_frame_gets_a_hint() {
        let far = v(
            &[[101.0, 205.0], [110.0, 208.7], [119.0, 205.0]],
            &Checks::default(),
        );
        assert_eq!(far.verdict, Verdict::Outside);
        let hint = far.frame_hint.unwrap();
        assert!(hint.contains("shifted by [-100, -200]"), "{hint}");
    }

    #[test]
    fn the_optimum_ratio_is_at_least_one_for_a_safe_path() {
        let good = v(
            &[[1.0, 5.0], [10.0, 8.7], [19.0, 5.0]],
            &Checks {
                optimum: true,
                ..Checks::default()
            },
        );
        let ratio = good.length_ratio.unwrap();
        assert!((1.0..1.05).contains(&ratio), "{ratio}");
    }
}
