//! Paths a car-like robot can drive (issue #36), after the polyline's stages.
//!
//! A car cannot turn in place, so a polyline's corners are not drivable. Its plan is a
//! sequence of [`Arc`]s (straights and circles no tighter than the minimum turning radius
//! R, forward or, with `reverse`, backward), every one checked exactly for the robot's body
//! (disc or footprint) keeping `safety` from every collider ([`World::arc_clear`]):
//! 1. **smoothed**: the polyline the configured algorithm found (HACO, A*, Theta*, the
//!    optimum) joined pose to pose by the shortest Dubins words (Reeds-Shepp with `reverse`)
//!    of radius R. Each interior point is passed facing along the bisector of its two
//!    segments, so the curve passes through the polyline's corners (which hug the grown
//!    obstacles) and bulges to the free side of each turn instead of cutting into it. Where
//!    a connection is not clear, the next shortest of that pair is tried.
//! 2. **hybrid_astar**: where no connection clears, a Hybrid-A* search (Dolgov et al. 2008,
//!    as Nav2's Smac Hybrid-A*): states in (x, y, heading) bins of one cell and 72 headings,
//!    moves along arcs of curvature 0 and ±1/R, the grid distance of the disc's inflated
//!    grid to the goal as the obstacle heuristic, the Dubins or Reeds-Shepp length as the
//!    non-holonomic one, and an analytic shot to the goal from every node near it.
//!
//! A car path is never returned unchecked: where neither stage gives a clear path the plan
//! says "no path found" (undecided), not a path the robot cannot drive.
//!
//! The path is written as points on the arcs: the ends of each straight, and along each
//! turn at most [`sample_step`] apart; each arc is
//! checked with the margin grown by twice the chords' sagitta, so the polyline through the
//! points keeps `safety` too (the chords stay within the sagitta of the arcs, and a pose
//! on a chord within that of the arc's pose of the same heading).

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use serde::Serialize;

use crate::grid::Grid;
use crate::math::Vec2;
use crate::path::Path;
use crate::world::motion::{Arc, Body, Pose, wrap};
use crate::world::{CarSpec, RobotSpec, World};

use super::{Budget, Outcome, PlanResult};

/// What driving backwards costs per unit of length, against 1 forwards: Nav2 Smac's
/// `reverse_penalty` default.
pub const REVERSE_PENALTY: f64 = 2.0;

/// What each change between forward and reverse costs, in turning radii of driving (a stop,
/// and the wheels turned).
pub const CUSP_PENALTY: f64 = 1.0;

/// What a length of turning costs against one of driving straight: Nav2 Smac's
/// `non_straight_penalty` is 1.2; a little keeps the search's paths from weaving.
pub const TURN_PENALTY: f64 = 1.05;

/// Heading bins of the Hybrid-A* search (5 degrees each).
pub const HEADINGS: usize = 72;

/// Most nodes the Hybrid-A* search expands.
pub const MAX_EXPANSIONS: usize = 400_000;

/// A car's path: arcs end to end, from the start pose.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CarPath {
    /// The moves in order; each starts where the one before ends.
    pub pieces: Vec<Arc>,
}

impl CarPath {
    /// Length driven, forwards and backwards.
    pub fn length(&self) -> f64 {
        self.pieces.iter().map(|a| a.length.abs()).sum()
    }

    /// What a connection is chosen by: its length, reverse at [`REVERSE_PENALTY`], each cusp
    /// [`CUSP_PENALTY`] radii (forwards only, the length itself: the Dubins optimum comes
    /// first). The search's steps also weigh turning ([`TURN_PENALTY`]).
    pub fn cost(&self, radius: f64) -> f64 {
        let mut c = 0.0;
        for a in &self.pieces {
            c += a.length.abs() * if a.reverse() { REVERSE_PENALTY } else { 1.0 };
        }
        c + self.reversals().len() as f64 * CUSP_PENALTY * radius
    }

    /// Append `other`'s arcs, an arc that goes on as the last one did (same curvature and
    /// direction) merged into it.
    pub fn extend(&mut self, other: CarPath) {
        for a in other.pieces {
            match self.pieces.last_mut() {
                Some(l) if l.curvature == a.curvature && l.reverse() == a.reverse() => {
                    l.length += a.length;
                }
                _ => self.pieces.push(a),
            }
        }
    }

    /// Where it ends.
    pub fn end(&self) -> Option<Pose> {
        self.pieces.last().map(Arc::end)
    }

    /// Points where the car changes between forward and reverse.
    pub fn reversals(&self) -> Vec<Vec2> {
        let mut out = Vec::new();
        let mut last: Option<bool> = None;
        for a in self.pieces.iter().filter(|a| a.length != 0.0) {
            if last.is_some_and(|r| r != a.reverse()) {
                out.push(a.from.at);
            }
            last = Some(a.reverse());
        }
        out
    }

    /// The largest curvature along it and where (the start of the first arc that has it);
    /// `(0, start)` for straights only.
    pub fn max_curvature(&self) -> (f64, Vec2) {
        let mut best = (0.0, self.pieces.first().map_or(Vec2::ZERO, |a| a.from.at));
        for a in &self.pieces {
            if a.length != 0.0 && a.curvature.abs() > best.0 {
                best = (a.curvature.abs(), a.from.at);
            }
        }
        best
    }

    /// Poses along it: each straight's ends, and along each turn at most `step` apart (each
    /// piece's ends included once).
    pub fn sample(&self, step: f64) -> Vec<Pose> {
        let mut out: Vec<Pose> = Vec::new();
        for a in &self.pieces {
            if out.is_empty() {
                out.push(a.from);
            }
            let n = if a.curvature == 0.0 {
                1
            } else {
                (a.length.abs() / step).ceil().max(1.0) as usize
            };
            for k in 1..=n {
                out.push(a.at(k as f64 / n as f64));
            }
        }
        out
    }
}

fn piece_cost(a: &Arc) -> f64 {
    let mut c = a.length.abs();
    if a.reverse() {
        c *= REVERSE_PENALTY;
    }
    if a.curvature != 0.0 {
        c *= TURN_PENALTY;
    }
    c
}

/// The spacing of a car path's points along its turns of radius `radius`: 2 degrees of
/// turning (the chords then stray 1.5e-4 R from the arc), at most a cell `cell`.
pub fn sample_step(radius: f64, cell: f64) -> f64 {
    cell.min(radius * 2f64.to_radians()).max(1e-6)
}

/// The shortest ways from `from` to `to` with turning radius `radius`, cheapest first
/// ([`CarPath::cost`]): the six Dubins words, and with `reverse` the Reeds-Shepp words too.
/// Each is integrated and kept only if it ends at `to` (within 1e-9 of the distance
/// between the ends and the radius): the crates' words are checked, not trusted.
pub fn connections(from: Pose, to: Pose, radius: f64, reverse: bool) -> Vec<CarPath> {
    let mut out = Vec::new();
    let scale = radius.max(from.at.distance(to.at)).max(1.0);
    let ok = |p: &CarPath| {
        let e = p.end().unwrap_or(from);
        e.at.distance(to.at) <= 1e-9 * scale && wrap(e.yaw - to.yaw).abs() <= 1e-9
    };
    // Already there: the empty way.
    let none = CarPath::default();
    if ok(&none) {
        return vec![none];
    }
    let full = std::f64::consts::TAU * radius;
    {
        use dubins_paths::PathType;
        use dubins_paths::f64::{DubinsPath, PosRot};
        let q0 = PosRot::from_floats(from.at.x, from.at.y, from.yaw);
        let q1 = PosRot::from_floats(to.at.x, to.at.y, to.yaw);
        for ty in PathType::ALL {
            let Ok(d) = DubinsPath::new(q0, q1, radius, ty) else {
                continue;
            };
            let mut pieces = Vec::with_capacity(3);
            let mut pose = from;
            for (i, seg) in ty.to_segment_types().iter().enumerate() {
                let mut len = d.segment_length(i);
                if !(len.is_finite()) {
                    pieces.clear();
                    break;
                }
                let curvature = match seg {
                    dubins_paths::SegmentType::L => 1.0 / radius,
                    dubins_paths::SegmentType::R => -1.0 / radius,
                    dubins_paths::SegmentType::S => 0.0,
                };
                // The crate wraps a turn a rounding below 0 to a full circle (its `mod2pi`):
                // a full circle is never part of a shortest word. The end is checked below.
                if curvature != 0.0 && len >= full * (1.0 - 1e-9) {
                    len -= full;
                }
                push(&mut pieces, &mut pose, curvature, len.max(0.0));
            }
            let p = CarPath { pieces };
            if ok(&p) {
                out.push(p);
            }
        }
    }
    let dubins_best = out
        .iter()
        .map(CarPath::length)
        .fold(f64::INFINITY, f64::min);
    // The Reeds-Shepp words: all of them with reversing, the forwards-only ones without (they
    // hold the CSC words, and catch the Dubins crate's misses: it refuses a word whose
    // squared length is a rounding below 0, as when the goal is one turn away).
    {
        use reeds_shepp_lib::{Gear, Pose as RsPose, Steering};
        // The crate's words are for a unit radius: the goal in the start's frame, scaled.
        let local = |p: Pose| RsPose {
            x: p.at.x / radius,
            y: p.at.y / radius,
            theta_degree: p.yaw.to_degrees(),
        };
        for word in reeds_shepp_lib::get_all_paths(local(from), local(to)) {
            let mut pieces = Vec::with_capacity(word.len());
            let mut pose = from;
            let mut finite = true;
            for e in &word {
                let len = e.param * radius;
                finite &= len.is_finite();
                let curvature = match e.steering {
                    Steering::Left => 1.0 / radius,
                    Steering::Right => -1.0 / radius,
                    Steering::Straight => 0.0,
                };
                let signed = if e.gear == Gear::Backwards { -len } else { len };
                push(&mut pieces, &mut pose, curvature, signed);
            }
            let p = CarPath { pieces };
            // Forwards only, a word is kept only where it beats the Dubins crate's best
            // (its misses): the same curves twice would crowd the few tried.
            let forwards = p.pieces.iter().all(|a| !a.reverse());
            let beats = p.length() < dubins_best * (1.0 - 1e-9);
            if finite && (reverse || (forwards && beats)) && ok(&p) {
                out.push(p);
            }
        }
    }
    out.sort_by(|a, b| a.cost(radius).total_cmp(&b.cost(radius)));
    // The same curve from both crates (a CSC word is in both) once.
    let same = |a: &CarPath, b: &CarPath| {
        a.pieces.len() == b.pieces.len()
            && a.pieces.iter().zip(&b.pieces).all(|(x, y)| {
                x.curvature == y.curvature && (x.length - y.length).abs() <= 1e-9 * scale
            })
    };
    out.dedup_by(|b, a| same(a, b));
    out
}

/// Append the arc of `curvature` and signed `length` from `pose` (skipping empty ones) and
/// move `pose` to its end.
fn push(pieces: &mut Vec<Arc>, pose: &mut Pose, curvature: f64, length: f64) {
    if length.abs() <= 1e-12 {
        return;
    }
    let a = Arc {
        from: *pose,
        curvature,
        length,
    };
    *pose = a.end();
    pieces.push(a);
}

/// What `plan --json` says about a car-like robot's plan (`drive`).
#[derive(Debug, Clone, Serialize)]
pub struct DriveReport {
    /// `ackermann`.
    pub kind: &'static str,
    /// The turning radius the path keeps to (axle_distance / tan(max_steer)).
    pub min_turning_radius: f64,
    /// Whether reversing was allowed.
    pub reverse: bool,
    /// The stage that gave the path: `smoothed` or `hybrid_astar`; null with no path.
    pub stage: Option<&'static str>,
    /// The path's largest curvature (1 / radius) and where it starts; null with no path.
    pub max_curvature: Option<f64>,
    /// Where the largest curvature is, `[x, y]`.
    pub max_curvature_at: Option<[f64; 2]>,
    /// Where the car changes between forward and reverse, `[x, y]` each.
    pub reversals: Vec<[f64; 2]>,
    /// How many arcs and straights the path is made of.
    pub pieces: usize,
    /// The body's smallest distance to any collider or the border along the arcs (a disc's
    /// from its centre, as `min_clearance`); never above the truth, within 1e-6 of the
    /// world's size.
    pub clearance: Option<f64>,
    /// The spacing of the path's points along the arcs.
    pub sample_step: f64,
}

/// The car stages for `robot` (drive `car`) after the polyline's plan in `result`: the path
/// replaced by a drivable one, or the plan said to have none (see the module docs).
pub(crate) fn finish(
    world: &World,
    robot: &RobotSpec,
    car: &CarSpec,
    grid: &Grid,
    (start, goal): (Vec2, Vec2),
    budget: &Budget,
    result: &mut PlanResult,
) {
    let t0 = std::time::Instant::now();
    let radius = car.min_turning_radius();
    let step = sample_step(radius, world.spec.cell);
    let body = match &robot.footprint {
        Some(fp) => Body::Footprint(fp),
        None => Body::Disc(robot.radius),
    };
    // The arcs keep safety plus what the chords between the samples may stray (twice the
    // sagitta bounds a chord's pose from its arc's at the same heading).
    let turn = Arc {
        from: Pose::new(start, 0.0),
        curvature: 1.0 / radius,
        length: step,
    };
    let sag = 2.0 * turn.sagitta(step);
    let margin = robot.safety + sag - world.tolerance();
    let report = &mut result.report;
    let polyline = report.found.then(|| report.path.points.clone());
    let along = |pts: &[Vec2]| {
        pts.iter()
            .find(|p| p.distance(start) > 1e-9)
            .map(|p| (*p - start).y.atan2((*p - start).x))
    };
    let start_yaw = match robot.start_heading_deg {
        Some(d) => d.to_radians(),
        None => polyline
            .as_deref()
            .and_then(along)
            .unwrap_or_else(|| (goal - start).y.atan2((goal - start).x)),
    };
    let goal_yaw = robot.goal_heading_deg.map(f64::to_radians);
    let from = Pose::new(start, start_yaw);
    let mut found: Option<(&'static str, CarPath)> = None;
    let mut notes = Vec::new();
    if let Some(pts) = &polyline {
        match smooth(world, body, margin, car, pts, from, goal_yaw) {
            Ok(p) => found = Some(("smoothed", p)),
            Err(why) => notes.push(format!(
                "the {} path smoothed for the turning radius {radius} is not clear ({why}): \
                 searched in (x, y, heading)",
                report.algo
            )),
        }
    }
    let proven = report.outcome == Outcome::Proven;
    let mut why_not = None;
    if found.is_none() && !proven && !budget.spent() {
        match hybrid_astar(
            world,
            body,
            margin,
            car,
            (from, goal, goal_yaw),
            grid,
            budget,
        ) {
            Ok(p) => found = Some(("hybrid_astar", p)),
            Err(why) => why_not = Some(why),
        }
    }
    let mut drive = DriveReport {
        kind: "ackermann",
        min_turning_radius: radius,
        reverse: car.reverse,
        stage: None,
        max_curvature: None,
        max_curvature_at: None,
        reversals: Vec::new(),
        pieces: 0,
        clearance: None,
        sample_step: step,
    };
    report.notes.append(&mut notes);
    match found {
        Some((stage, path)) => {
            let poses = path.sample(step);
            report.path = Path::new(poses.iter().map(|p| p.at).collect());
            report.poses = poses.iter().map(|p| p.to_triple()).collect();
            report.length = Some(path.length());
            report.found = true;
            report.outcome = Outcome::Found;
            // The figures are lower bounds within 1e-6 of the world's size (the checks above
            // are the exact ones).
            let eps = 1e-6 * world.size();
            let least = |b: Body| {
                path.pieces
                    .iter()
                    .map(|a| world.arc_clearance_within(b, a, eps).0)
                    .fold(f64::MAX, f64::min)
            };
            report.min_clearance = Some(least(Body::Disc(0.0)));
            let (k, at) = path.max_curvature();
            drive.stage = Some(stage);
            drive.max_curvature = Some(k);
            drive.max_curvature_at = Some([at.x, at.y]);
            drive.reversals = path.reversals().iter().map(|p| [p.x, p.y]).collect();
            drive.pieces = path.pieces.len();
            drive.clearance = Some(match body {
                Body::Disc(_) => report.min_clearance.unwrap_or(f64::MAX),
                Body::Footprint(_) => least(body),
            });
            if let Some(fp) = &mut report.footprint {
                fp.clearance = drive.clearance;
                fp.headings = "along_arcs";
            }
        }
        None if proven => {}
        None => {
            report.found = false;
            report.outcome = if budget.spent() {
                Outcome::TimedOut
            } else {
                Outcome::Undecided
            };
            report.length = None;
            report.min_clearance = None;
            report.path = Path::default();
            report.poses = Vec::new();
            let before = report.reason.take();
            report.reason = Some(match (polyline.is_some(), before) {
                (true, _) => format!(
                    "a path exists for the robot turning in place, but none a car of turning \
                     radius {radius} can drive was found: {}",
                    why_not.unwrap_or_else(|| "the time limit ran out".into())
                ),
                (false, b) => format!(
                    "{}; the car's own search found none: {}",
                    b.unwrap_or_default(),
                    why_not.unwrap_or_else(|| "the time limit ran out".into())
                ),
            });
        }
    }
    report.drive = Some(drive);
    let spent = t0.elapsed().as_secs_f64() * 1e3;
    report.search_ms += spent;
    report.plan_ms += spent;
}

/// Whether every arc of `path` keeps `margin` for `body`: exact, an arc grazing the margin
/// for longer than [`CHECK_STEPS`] evaluations counted as not clear.
fn clear(world: &World, body: Body, margin: f64, path: &CarPath) -> bool {
    // Most curves tried fail somewhere along them: a few poses first (a body's length
    // apart), so that a failing one costs a few distances, not the advancement up to its
    // contact; then the exact check of each arc.
    let gap = (2.0 * body.reach()).max(world.spec.cell);
    let sampled = path.pieces.iter().all(|a| {
        let n = (a.length.abs() / gap).ceil().max(1.0) as usize;
        (1..=n).all(|k| world.body_distance(body, a.at(k as f64 / n as f64)) > margin)
    });
    sampled
        && path
            .pieces
            .iter()
            .all(|a| world.arc_clear_within(body, a, margin, CHECK_STEPS))
}

/// Most distance evaluations one arc's check makes in the car's stages: a curve that runs
/// along an obstacle at a hair over the margin costs the advancement a step per hair, and
/// the stages try many curves (on the taut path round a corner, 261,000 evaluations for
/// one plan); such a curve counts as not clear, the next one is tried.
pub const CHECK_STEPS: usize = 2000;

/// Stage 1: the polyline `pts` joined pose to pose (see the module docs). The poses tried
/// are the polyline's corners (facing along the bisector of their segments, else along the
/// segment into or out of them) and points along its segments a turning radius apart
/// (facing along the segment, so a curve to one cuts a corner as a fillet does). From each
/// pose reached, the farthest later one that a clear curve reaches without a loop is taken:
/// fewer pieces and reversals than joining every corner. A polyline that needs a loop (its
/// corners too close for the turning radius) is left to the search.
fn smooth(
    world: &World,
    body: Body,
    margin: f64,
    car: &CarSpec,
    pts: &[Vec2],
    from: Pose,
    goal_yaw: Option<f64>,
) -> Result<CarPath, String> {
    let radius = car.min_turning_radius();
    let mut pts: Vec<Vec2> = pts.to_vec();
    pts.dedup_by(|a, b| a.distance(*b) <= 1e-12);
    let n = pts.len();
    if n < 2 {
        return Err("the path has one point".into());
    }
    let dir = |a: Vec2, b: Vec2| (b - a).y.atan2((b - a).x);
    // The poses to try, in path order: (point, headings).
    let mut cands: Vec<(Vec2, Vec<f64>)> = Vec::new();
    for k in 0..n - 1 {
        let (a, b) = (pts[k], pts[k + 1]);
        let along = dir(a, b);
        if k > 0 {
            let into = dir(pts[k - 1], a);
            cands.push((a, vec![into + 0.5 * wrap(along - into), into, along]));
        }
        let m = (a.distance(b) / radius).floor() as usize;
        for t in 1..m {
            cands.push((a.lerp(b, t as f64 / m as f64), vec![along]));
        }
    }
    cands.push((
        pts[n - 1],
        vec![goal_yaw.unwrap_or_else(|| dir(pts[n - 2], pts[n - 1]))],
    ));
    let c = cands.len();
    // Only poses in the body's line of sight are tried beyond the next one (the disc
    // inside it, grown by the margin, along the straight line): a point behind an obstacle
    // is rarely reached by a curve, and each try costs its curves' checks.
    let inner = match body {
        Body::Disc(r) => r,
        Body::Footprint(fp) => fp.inscribed_radius(),
    };
    let sight = |a: Vec2, b: Vec2| world.segment_clear(a, b, inner);
    // A curve that turns half a circle more than its ends ask for holds a loop (or a
    // manoeuvre): one is taken only to a goal whose heading is given.
    let looped = |w: &CarPath, from: Pose, to: Pose| {
        let turning: f64 = w
            .pieces
            .iter()
            .map(|a| (a.curvature * a.length).abs())
            .sum();
        turning > wrap(to.yaw - from.yaw).abs() + std::f64::consts::PI
    };
    let mut out = CarPath::default();
    let (mut i, mut pose) = (None::<usize>, from);
    loop {
        let first = i.map_or(0, |k| k + 1);
        if first >= c {
            break;
        }
        // The poses in sight beyond the next one, nearest first. Reaching them is nearly
        // monotone along the path (a curve that clears to a far pose mostly clears to a
        // nearer one): the farthest, then a bisection between the next pose and it, then
        // the next pose, then (rarely) every one in sight; each try costs its curves'
        // checks.
        let in_sight: Vec<usize> = (first + 1..c)
            .filter(|&j| sight(pose.at, cands[j].0))
            .collect();
        let reach = |j: usize| -> Option<(usize, Pose, CarPath)> {
            cands[j].1.iter().find_map(|&yaw| {
                let to = Pose::new(cands[j].0, yaw);
                let mut ways = connections(pose, to, radius, car.reverse);
                if j + 1 < c {
                    // On the way, the curves that turn least first (the search's cost): they
                    // keep off the corners the polyline hugs. To the goal, the shortest.
                    let weigh = |w: &CarPath| {
                        w.pieces.iter().map(piece_cost).sum::<f64>()
                            + w.reversals().len() as f64 * CUSP_PENALTY * radius
                    };
                    ways.sort_by(|a, b| weigh(a).total_cmp(&weigh(b)));
                }
                ways.into_iter()
                    .take(SHOTS)
                    // A heading the goal asks for may need a loop; a pose on the way (or a
                    // goal facing along the last segment) has others to try.
                    .filter(|w| (j + 1 == c && goal_yaw.is_some()) || !looped(w, pose, to))
                    .find(|w| clear(world, body, margin, w))
                    .map(|w| (j, to, w))
            })
        };
        let mut next = in_sight.last().and_then(|&j| reach(j));
        if next.is_none() && in_sight.len() > 1 {
            let (mut lo, mut hi) = (-1isize, in_sight.len() as isize - 1);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                match reach(in_sight[mid as usize]) {
                    Some(found) => {
                        next = Some(found);
                        lo = mid;
                    }
                    None => hi = mid,
                }
            }
        }
        if next.is_none() {
            next = reach(first);
        }
        if next.is_none() {
            next = in_sight.iter().rev().find_map(|&j| reach(j));
        }
        let Some((j, to, way)) = next else {
            return Err(format!(
                "no Dubins{} connection without a loop from ({:.3}, {:.3}) to a later point \
                 keeps clear",
                if car.reverse { " or Reeds-Shepp" } else { "" },
                pose.at.x,
                pose.at.y
            ));
        };
        out.extend(way);
        (i, pose) = (Some(j), to);
    }
    Ok(out)
}

/// How many of the cheapest connections between two poses are checked.
const SHOTS: usize = 4;

/// A node of the Hybrid-A* search.
struct Node {
    pose: Pose,
    g: f64,
    parent: u32,
    /// The move from the parent (unchecked until the node is expanded).
    arc: Option<Arc>,
}

/// Stage 2: the Hybrid-A* search (see the module docs).
fn hybrid_astar(
    world: &World,
    body: Body,
    margin: f64,
    car: &CarSpec,
    (from, goal, goal_yaw): (Pose, Vec2, Option<f64>),
    grid: &Grid,
    budget: &Budget,
) -> Result<CarPath, String> {
    let radius = car.min_turning_radius();
    let cell = grid.cell;
    let bin_yaw = std::f64::consts::TAU / HEADINGS as f64;
    // Each move leaves its cell, and a turn turns by at least one heading bin.
    let step = (1.5 * cell).max(radius * bin_yaw);
    let field = grid.cell_of(goal).and_then(|id| {
        grid.is_free(id)
            .then(|| super::distance_field::DistanceField::compute(grid, id))
    });
    let goal_poses = |p: Pose| -> Vec<Pose> {
        match goal_yaw {
            Some(y) => vec![Pose::new(goal, y)],
            None => {
                let towards = (goal - p.at).y.atan2((goal - p.at).x);
                [0.0, 0.5, -0.5, 1.0, -1.0]
                    .iter()
                    .map(|k| Pose::new(goal, towards + k * std::f64::consts::FRAC_PI_2))
                    .collect()
            }
        }
    };
    let h = |p: Pose| -> f64 {
        let straight = p.at.distance(goal);
        let grid_h = match (&field, grid.cell_of(p.at)) {
            (Some(f), Some(id)) => {
                let d = f.get(id);
                if d.is_finite() {
                    d - cell * std::f64::consts::FRAC_1_SQRT_2
                } else {
                    f64::INFINITY
                }
            }
            _ => straight,
        };
        let car_h = match goal_yaw {
            Some(y) => connections(p, Pose::new(goal, y), radius, car.reverse)
                .first()
                .map_or(straight, CarPath::length),
            None => straight,
        };
        straight.max(grid_h).max(car_h)
    };
    let key = |p: Pose| -> Option<u64> {
        let id = grid.cell_of(p.at)?;
        let k = (p.yaw.rem_euclid(std::f64::consts::TAU) / bin_yaw) as u64 % HEADINGS as u64;
        Some((id as u64) * HEADINGS as u64 + k)
    };
    let mut nodes = vec![Node {
        pose: from,
        g: 0.0,
        parent: u32::MAX,
        arc: None,
    }];
    let mut best: HashMap<u64, f64> = HashMap::new();
    let mut closed: std::collections::HashSet<u64> = Default::default();
    let mut open = BinaryHeap::new();
    open.push((Reverse(OrdF64(h(from))), 0u32));
    let mut expansions = 0usize;
    let shot_range = 4.0 * radius + 2.0 * step;
    while let Some((_, idx)) = open.pop() {
        if expansions >= MAX_EXPANSIONS {
            return Err(format!(
                "the search expanded {MAX_EXPANSIONS} states without reaching the goal"
            ));
        }
        if expansions.is_multiple_of(256) && budget.spent() {
            return Err("the time limit ran out in the (x, y, heading) search".into());
        }
        let node = &nodes[idx as usize];
        let Some(k) = key(node.pose) else { continue };
        if closed.contains(&k) {
            continue;
        }
        if let Some(a) = &node.arc
            && !world.arc_clear_within(body, a, margin, CHECK_STEPS)
        {
            continue;
        }
        closed.insert(k);
        expansions += 1;
        let pose = node.pose;
        let g = node.g;
        if pose.at.distance(goal) <= shot_range || expansions.is_multiple_of(16) {
            let mut shots: Vec<CarPath> = goal_poses(pose)
                .into_iter()
                .flat_map(|to| connections(pose, to, radius, car.reverse))
                .collect();
            shots.sort_by(|a, b| a.cost(radius).total_cmp(&b.cost(radius)));
            if let Some(shot) = shots
                .into_iter()
                .take(SHOTS)
                .find(|s| clear(world, body, margin, s))
            {
                let mut path = CarPath::default();
                path.extend(CarPath {
                    pieces: trace(&nodes, idx),
                });
                path.extend(shot);
                return Ok(path);
            }
        }
        let last_reverse = nodes[idx as usize].arc.map(|a| a.reverse());
        for dirn in [1.0, -1.0] {
            if dirn < 0.0 && !car.reverse {
                continue;
            }
            for kappa in [1.0 / radius, 0.0, -1.0 / radius] {
                let arc = Arc {
                    from: pose,
                    curvature: kappa,
                    length: dirn * step,
                };
                let end = arc.end();
                let Some(kk) = key(end) else { continue };
                if closed.contains(&kk) || world.border_distance(end.at) < 0.0 {
                    continue;
                }
                let mut cost = g + piece_cost(&arc);
                if last_reverse.is_some_and(|r| r != arc.reverse()) {
                    cost += CUSP_PENALTY * radius;
                }
                if best.get(&kk).is_some_and(|&b| b <= cost) {
                    continue;
                }
                let hv = h(end);
                if !hv.is_finite() {
                    continue;
                }
                best.insert(kk, cost);
                nodes.push(Node {
                    pose: end,
                    g: cost,
                    parent: idx,
                    arc: Some(arc),
                });
                open.push((Reverse(OrdF64(cost + hv)), (nodes.len() - 1) as u32));
            }
        }
    }
    Err(format!(
        "every (x, y, heading) state reachable with turning radius {radius} was searched"
    ))
}

/// The arcs from the start to node `idx`.
fn trace(nodes: &[Node], mut idx: u32) -> Vec<Arc> {
    let mut out = Vec::new();
    while idx != u32::MAX {
        let n = &nodes[idx as usize];
        if let Some(a) = n.arc {
            out.push(a);
        }
        idx = n.parent;
    }
    out.reverse();
    out
}

/// An f64 ordered by `total_cmp`, for the queue.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OrdF64(f64);

impl Eq for OrdF64 {}

impl PartialOrd for OrdF64 {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for OrdF64 {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn every_connection_ends_at_its_goal_and_the_shortest_comes_first() {
        let from = Pose::new(Vec2::new(0.0, 0.0), 0.0);
        for &(x, y, yaw) in &[
            (10.0, 0.0, 0.0),
            (3.0, 4.0, 1.0),
            (-2.0, 1.0, 3.0),
            (0.5, -0.5, -2.0),
        ] {
            let to = Pose::new(Vec2::new(x, y), yaw);
            for reverse in [false, true] {
                let ways = connections(from, to, 2.0, reverse);
                assert!(!ways.is_empty(), "{to:?} reverse {reverse}");
                for w in &ways {
                    let e = w.end().unwrap();
                    assert!(e.at.distance(to.at) < 1e-8 && wrap(e.yaw - to.yaw).abs() < 1e-8);
                    assert!(w.max_curvature().0 <= 0.5 + 1e-12);
                    if !reverse {
                        assert!(w.reversals().is_empty() && w.pieces.iter().all(|a| !a.reverse()));
                    }
                }
                let costs: Vec<f64> = ways.iter().map(|w| w.cost(2.0)).collect();
                assert!(costs.windows(2).all(|c| c[0] <= c[1]));
            }
        }
        // Straight ahead: the shortest is the straight line.
        let ahead = connections(from, Pose::new(Vec2::new(10.0, 0.0), 0.0), 2.0, false);
        assert!((ahead[0].length() - 10.0).abs() < 1e-9);
        // Just behind, facing the same way: with reversing, the reverse straight (cost
        // 2 x 3) beats any forward loop.
        let behind = Pose::new(Vec2::new(-3.0, 0.0), 0.0);
        let rs = connections(from, behind, 2.0, true);
        assert!((rs[0].length() - 3.0).abs() < 1e-9, "{:?}", rs[0]);
        assert!(rs[0].pieces.iter().all(Arc::reverse));
        let dubins = connections(from, behind, 2.0, false);
        assert!(dubins[0].length() > 3.0 + 2.0);
    }

    /// The Dubins crate's misses (found against OMPL's `DubinsStateSpace`, benches/ompl): a
    /// goal one turn away, where rounding makes a word's squared length a hair below 0 or a
    /// turn a full circle; and a goal where the car already is.
    #[test]
    fn a_goal_one_turn_away_is_that_turn_and_one_already_reached_is_no_way_at_all() {
        let from = Pose::new(Vec2::ZERO, 0.0);
        let quarter = connections(from, Pose::new(Vec2::new(1.0, 1.0), FRAC_PI_2), 1.0, false);
        assert!(
            (quarter[0].length() - FRAC_PI_2).abs() < 1e-9,
            "{:?}",
            quarter[0]
        );
        for k in 1..100 {
            // Goals on the left circle of radius 2, a turn of k/100 of a half circle away.
            let a = PI * f64::from(k) / 100.0;
            let to = Pose::new(Vec2::new(2.0 * a.sin(), 2.0 - 2.0 * a.cos()), a);
            let w = &connections(from, to, 2.0, false)[0];
            assert!(
                (w.length() - 2.0 * a).abs() < 1e-9,
                "{k}: {} for {}",
                w.length(),
                2.0 * a
            );
        }
        for reverse in [false, true] {
            let here = connections(from, from, 1.5, reverse);
            assert_eq!(here[0].length(), 0.0);
            assert!(here[0].pieces.is_empty());
        }
    }
}
