//! Plans a footprint can drive (issue #35), after the disc's pipeline.
//!
//! A robot with a footprint is planned in up to three stages, each exact-safe for the
//! footprint (it keeps `safety` from every collider at every instant, turns in place
//! included, by the checks of [`crate::world::motion`]):
//! 1. **circumscribed**: the configured algorithm (HACO, A*, Theta*, the optimum) for the
//!    disc round the footprint, as for any round robot. A path that keeps radius + safety
//!    from everything is safe for the footprint at every heading. Most plans end here.
//! 2. **inscribed**: where that disc finds none (a long robot through a door lengthwise), the
//!    same algorithm for the disc inside the footprint, its path then checked exactly for
//!    the footprint facing along each segment and turning in place at the corners.
//! 3. **lattice**: where that path clips something (mostly while turning), a search in
//!    (x, y, heading): a lattice anchored at the start, one cell apart, 16 headings (the
//!    directions of the lattice's short moves), moves forward to the next lattice point and
//!    turns in place to the next heading, every move checked exactly; then the path pulled
//!    straight where the checks allow. Where it finds none, one lattice of half the step
//!    (within the state budget).
//!
//! Where nothing is found: proven when the inscribed disc is proven to have no path and the
//! footprint holds its origin (the disc, grown by safety, is inside the footprint grown by
//! safety); otherwise undecided. The exact optimum stays the disc's bound.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use serde::Serialize;

use crate::grid::Grid;
use crate::math::Vec2;
use crate::world::motion::{Move, Pose, wrap};
use crate::world::{Footprint, RobotSpec, World};

use super::{Budget, HacoConfig, Outcome, PlanReport, PlanResult};

/// Most (position, heading) states one lattice may hold: 16 headings over 250,000 points,
/// about 50 MB of search arrays.
pub const MAX_LATTICE_STATES: usize = 4_000_000;

/// How many lattices, each half the step of the one before, are tried at most. A third
/// found 2.4 % more of the planner sweep's door paths (539 against 526 of 589) for twice
/// its time (the no-path worlds search every state: 74 s against 37 s for 2,000 worlds).
const LATTICE_LEVELS: usize = 2;

/// The lattice's short moves, one per heading, counter-clockwise from +x.
const DIRS: [(i32, i32); 16] = [
    (1, 0),
    (2, 1),
    (1, 1),
    (1, 2),
    (0, 1),
    (-1, 2),
    (-1, 1),
    (-2, 1),
    (-1, 0),
    (-2, -1),
    (-1, -1),
    (-1, -2),
    (0, -1),
    (1, -2),
    (1, -1),
    (2, -1),
];

/// What `plan --json` says about a footprint robot's plan (`footprint`).
#[derive(Debug, Clone, Serialize)]
pub struct FootprintReport {
    /// The corners, robot frame, padding applied.
    pub outline: Vec<[f64; 2]>,
    /// Nav2's `footprint_padding` applied to the corners.
    pub padding: f64,
    /// The disc round the footprint (stage 1's robot).
    pub circumscribed_radius: f64,
    /// The disc inside it (stage 2's robot; 0 when the origin is outside the footprint).
    pub inscribed_radius: f64,
    /// The stage that gave the path: `circumscribed`, `inscribed` or `lattice`; null with
    /// no path.
    pub stage: Option<&'static str>,
    /// The footprint's smallest distance to any collider or the border along the path
    /// (every move, turns in place included); null with no path.
    pub clearance: Option<f64>,
    /// How the headings are chosen: facing along each segment, turning in place at corners.
    pub headings: &'static str,
}

/// Stages 2 and 3 for `robot`'s footprint `fp`, after stage 1 gave `result` (the disc's
/// plan); the report says the stage, the footprint's clearance and, without a path, why.
/// The clearance is measured unless `measure` is false (a car's stage replaces the path
/// and measures its own).
pub(crate) fn finish(
    world: &World,
    robot: &RobotSpec,
    config: &HacoConfig,
    (start, goal): (Vec2, Vec2),
    budget: &Budget,
    result: &mut PlanResult,
    measure: bool,
) {
    let Some(fp) = &robot.footprint else {
        return;
    };
    let t0 = std::time::Instant::now();
    // The disc's plan's times; this stage's whole time (checks and report included) is
    // added at the end.
    let (plan_ms, search_ms) = (result.report.plan_ms, result.report.search_ms);
    let safety = robot.safety;
    let mut stage = None;
    if result.report.outcome == Outcome::Found {
        stage = Some("circumscribed");
    } else if !budget.spent() {
        let why_disc = result.report.reason.clone().unwrap_or_default();
        let inner = RobotSpec {
            radius: fp.inscribed_radius(),
            footprint: None,
            ..robot.clone()
        };
        let grid = Grid::for_robot(world, &inner);
        // The settings were checked when the disc's planner was built, so this holds; were
        // it ever refused, the answer is an honest "undecided", not a panic.
        let planner = match super::Planner::on_grid_for(world, inner, &grid, config.clone()) {
            Ok(p) => p,
            Err(e) => {
                let report = &mut result.report;
                report.outcome = Outcome::Undecided;
                report.no_path_proven = false;
                report.reason = Some(format!(
                    "no path for the disc round the footprint ({why_disc}), and the inscribed \
                     disc's planner was refused: {e}"
                ));
                report.footprint = Some(FootprintReport::of(world, fp, None, &[]));
                return;
            }
        };
        let r = planner.run_with(start, goal, budget, None);
        let inscribed_proven = r.report.outcome == Outcome::Proven;
        let mut found = None;
        if r.report.outcome == Outcome::Found {
            match first_clip(world, fp, &r.report.path.points, safety) {
                None => {
                    found = Some(("inscribed", r.report.clone()));
                }
                Some(at) => result.report.notes.push(format!(
                    "the inscribed disc's path clips the footprint {at}: searched in (x, y, \
                     heading)"
                )),
            }
        }
        if found.is_none() {
            match lattice_search(
                world,
                fp,
                safety,
                (start, goal),
                (world.spec.cell, Some(&grid)),
                budget,
            ) {
                Ok(pts) => {
                    let mut rep = PlanReport::given(world, robot, &grid, pts, config.seed);
                    rep.algo = r.report.algo.clone();
                    rep.config = r.report.config.clone();
                    rep.notes = vec![format!(
                        "the disc round the footprint has no path ({why_disc}); the lattice \
                         search in (x, y, heading) found this one"
                    )];
                    found = Some(("lattice", rep));
                }
                Err(why) => {
                    let proven = inscribed_proven && fp.contains(Vec2::ZERO);
                    let report = &mut result.report;
                    report.outcome = if proven {
                        Outcome::Proven
                    } else {
                        Outcome::Undecided
                    };
                    report.no_path_proven = proven;
                    report.reason = Some(if proven {
                        format!(
                            "no path for the disc inside the footprint (radius {}): {}",
                            fp.inscribed_radius(),
                            r.report.reason.clone().unwrap_or_default()
                        )
                    } else {
                        format!(
                            "no path for the disc round the footprint ({why_disc}), and none \
                             for the footprint found: {why}"
                        )
                    });
                }
            }
        }
        if let Some((name, mut rep)) = found {
            stage = Some(name);
            rep.grid_ms = result.report.grid_ms;
            rep.robot_radius = robot.radius;
            let mut notes = std::mem::take(&mut result.report.notes);
            notes.append(&mut rep.notes);
            rep.notes = notes;
            if name == "inscribed" {
                rep.notes.push(format!(
                    "the disc round the footprint has no path ({why_disc}); the path of the \
                     disc inside it (radius {}) was checked for the footprint and kept",
                    fp.inscribed_radius()
                ));
            }
            result.report = rep;
            result.colony = r.colony;
            result.smell = r.smell;
        }
    }
    let measured: &[Vec2] = if measure {
        &result.report.path.points
    } else {
        &[]
    };
    let mut rep = FootprintReport::of(world, fp, stage, measured);
    if stage.is_none() {
        rep.clearance = None;
    }
    result.report.footprint = Some(rep);
    let spent = t0.elapsed().as_secs_f64() * 1e3;
    result.report.search_ms = search_ms + spent;
    result.report.plan_ms = plan_ms + spent;
}

impl FootprintReport {
    /// The report for `fp` on the path `points` (its clearance measured; `stage` as given:
    /// null for a path not planned).
    pub fn of(world: &World, fp: &Footprint, stage: Option<&'static str>, points: &[Vec2]) -> Self {
        FootprintReport {
            outline: fp.to_pairs(),
            padding: fp.padding(),
            circumscribed_radius: fp.circumscribed_radius(),
            inscribed_radius: fp.inscribed_radius(),
            stage,
            clearance: (!points.is_empty()).then(|| path_clearance(world, fp, points)),
            headings: "along_segments",
        }
    }
}

/// The moves a footprint robot makes along `points` (the heading rule,
/// [`crate::world::motion::rule_moves`]), each with where it is ("on segment 3", "turning in
/// place at point 3").
pub fn path_moves(points: &[Vec2]) -> Vec<(String, Move)> {
    crate::world::motion::rule_moves(points)
        .into_iter()
        .map(|m| (m.place(), m.motion))
        .collect()
}

/// Where the footprint moving along `points` first comes within `margin` of a collider or the
/// border, or `None` where it keeps more everywhere.
pub fn first_clip(world: &World, fp: &Footprint, points: &[Vec2], margin: f64) -> Option<String> {
    let margin = margin - world.tolerance();
    path_moves(points)
        .into_iter()
        .find(|(_, m)| !world.footprint_clear(fp, m, margin))
        .map(|(w, _)| w)
}

/// The footprint's smallest distance to anything along `points`.
pub fn path_clearance(world: &World, fp: &Footprint, points: &[Vec2]) -> f64 {
    let moves = path_moves(points);
    if moves.is_empty() {
        return points.first().map_or(f64::MAX, |&p| {
            world.footprint_distance(fp, Pose::new(p, 0.0))
        });
    }
    moves
        .iter()
        .map(|(_, m)| world.footprint_clearance(fp, m).0)
        .fold(f64::MAX, f64::min)
}

/// The lattice search of stage 3 (see the module docs), at step `cell` and finer: the path,
/// pulled straight, or why none was found.
///
/// `guide`, a grid of the disc inside the footprint (stage 2's), gives the search its
/// heuristic: that disc's grid distance to the goal, as Hybrid-A*'s obstacle heuristic
/// (Dolgov et al. 2008; Nav2 Smac's 2D cost). Without it, or where the grid cannot reach a
/// point, the straight-line distance.
pub fn lattice_search(
    world: &World,
    fp: &Footprint,
    safety: f64,
    (start, goal): (Vec2, Vec2),
    (cell, guide): (f64, Option<&Grid>),
    budget: &Budget,
) -> Result<Vec<Vec2>, String> {
    let field = guide.and_then(|g| {
        let id = g.cell_of(goal)?;
        g.is_free(id)
            .then(|| (g, super::distance_field::DistanceField::compute(g, id)))
    });
    let h = |p: Vec2| {
        let straight = p.distance(goal);
        match &field {
            // The cell's distance is its centre's: less half a diagonal for a point in it.
            Some((g, f)) => match g.cell_of(p).map(|id| f.get(id)) {
                Some(d) if d.is_finite() => {
                    straight.max(d - g.cell * std::f64::consts::FRAC_1_SQRT_2)
                }
                _ => straight,
            },
            None => straight,
        }
    };
    let mut step = cell;
    let mut last = String::from("no lattice was small enough to search");
    for _ in 0..LATTICE_LEVELS {
        let lattice = Lattice::new(world, fp, safety, start, step);
        if lattice.states() > MAX_LATTICE_STATES {
            break;
        }
        match lattice.search(goal, &h, budget) {
            Ok(poses) => {
                // The pulled path, else the lattice's own corners; each checked whole (a
                // lattice turn of more than half a turn is driven the other way round by
                // the heading rule, so its corners are checked again too).
                let pulled = pull_straight(world, fp, safety, &poses);
                let mut raw: Vec<Vec2> = poses.iter().map(|p| p.at).collect();
                raw.dedup();
                for pts in [pulled, raw] {
                    match first_clip(world, fp, &pts, safety) {
                        None => return Ok(pts),
                        Some(at) => last = format!("the lattice's path clips the footprint {at}"),
                    }
                }
            }
            Err(why) => last = why,
        }
        if budget.spent() {
            break;
        }
        step *= 0.5;
    }
    Err(last)
}

/// A lattice of (position, heading) states anchored at the start.
struct Lattice<'a> {
    world: &'a World,
    fp: &'a Footprint,
    margin: f64,
    start: Vec2,
    step: f64,
    /// Lattice indices of the world's lower corner, and the lattice's size.
    lo: (i32, i32),
    nx: usize,
    ny: usize,
    yaws: [f64; 16],
    /// What a radian of turning in place costs, in world units of driving.
    turn_cost: f64,
}

impl<'a> Lattice<'a> {
    fn new(world: &'a World, fp: &'a Footprint, safety: f64, start: Vec2, step: f64) -> Self {
        let lo_w = world.origin;
        let hi_w = lo_w + Vec2::new(world.spec.width, world.spec.height);
        let lo = (
            ((lo_w.x - start.x) / step).ceil() as i32,
            ((lo_w.y - start.y) / step).ceil() as i32,
        );
        let hi = (
            ((hi_w.x - start.x) / step).floor() as i32,
            ((hi_w.y - start.y) / step).floor() as i32,
        );
        let mut yaws = [0.0; 16];
        for (k, &(dx, dy)) in DIRS.iter().enumerate() {
            yaws[k] = f64::from(dy).atan2(f64::from(dx));
        }
        Lattice {
            world,
            fp,
            margin: safety - world.tolerance(),
            start,
            step,
            lo,
            nx: (hi.0 - lo.0 + 1).max(0) as usize,
            ny: (hi.1 - lo.1 + 1).max(0) as usize,
            yaws,
            turn_cost: 0.5 * fp.circumscribed_radius(),
        }
    }

    fn states(&self) -> usize {
        self.nx.saturating_mul(self.ny).saturating_mul(16)
    }

    fn point(&self, i: i32, j: i32) -> Vec2 {
        self.start + Vec2::new(f64::from(i), f64::from(j)) * self.step
    }

    fn index(&self, i: i32, j: i32, k: usize) -> Option<usize> {
        let (x, y) = (i - self.lo.0, j - self.lo.1);
        (x >= 0 && y >= 0 && (x as usize) < self.nx && (y as usize) < self.ny)
            .then(|| ((y as usize * self.nx + x as usize) << 4) | k)
    }

    fn unpack(&self, s: usize) -> (i32, i32, usize) {
        let k = s & 15;
        let c = s >> 4;
        (
            (c % self.nx) as i32 + self.lo.0,
            (c / self.nx) as i32 + self.lo.1,
            k,
        )
    }

    fn clear(&self, m: &Move) -> bool {
        // Where the disc inside the footprint does not fit, `footprint_clear` says so from
        // one distance, before the motion's checks.
        self.world.footprint_clear(self.fp, m, self.margin)
    }

    /// A* over the states, from every heading the footprint fits at the start; near the goal
    /// (within two long moves) it tries to turn towards the goal and drive there.
    ///
    /// Lazy in its checks (lazy A*, as in Lazy Theta* and lazy PRM): a move is pushed
    /// unchecked and checked exactly only when its end is taken from the queue, so the moves
    /// to states never expanded (most of them, with a good heuristic) are never checked. A
    /// move that fails leaves its end open to the others that reach it, so the search is as
    /// complete as the eager one and finds the same costs.
    fn search(
        &self,
        goal: Vec2,
        h: &dyn Fn(Vec2) -> f64,
        budget: &Budget,
    ) -> Result<Vec<Pose>, String> {
        let n = self.states();
        // Per state, once closed: its parent (u32::MAX at the start).
        let mut parent = vec![u32::MAX; n];
        let mut closed = vec![false; n];
        // (f, state, parent state or u32::MAX at the start, g).
        let mut heap: BinaryHeap<Reverse<(Key, usize, u32, Key)>> = BinaryHeap::new();
        for k in 0..16 {
            let pose = Pose::new(self.start, self.yaws[k]);
            if let Some(s) = self.index(0, 0, k)
                && self.clear(&Move {
                    from: pose,
                    to: pose,
                })
            {
                heap.push(Reverse((Key(h(self.start)), s, u32::MAX, Key(0.0))));
            }
        }
        if heap.is_empty() {
            return Err("the footprint fits at the start at none of 16 headings".into());
        }
        let reach = 2.0 * 5f64.sqrt() * self.step;
        let mut expanded = 0usize;
        while let Some(Reverse((_, s, from, Key(gs)))) = heap.pop() {
            if closed[s] {
                continue;
            }
            let (i, j, k) = self.unpack(s);
            let p = self.point(i, j);
            let yaw = self.yaws[k];
            if from != u32::MAX {
                let (fi, fj, fk) = self.unpack(from as usize);
                let a = self.yaws[fk];
                let m = Move {
                    from: Pose::new(self.point(fi, fj), a),
                    to: Pose::new(p, a + wrap(yaw - a)),
                };
                if !self.clear(&m) {
                    // Other moves into `s` (costlier ones too) may be clear.
                    continue;
                }
            }
            closed[s] = true;
            parent[s] = from;
            expanded += 1;
            if expanded.is_multiple_of(256) && budget.spent() {
                return Err(format!(
                    "the time limit ran out after {expanded} lattice states (step {})",
                    self.step
                ));
            }
            if p.distance(goal) <= reach
                && let Some(tail) = self.reach_goal(p, yaw, goal)
            {
                let mut poses = self.trace(&parent, s);
                poses.extend(tail);
                return Ok(poses);
            }
            // Forward, and turns in place to the neighbouring headings.
            let (dx, dy) = DIRS[k];
            let fwd = (i + dx, j + dy, k);
            let turns = [(i, j, (k + 1) % 16), (i, j, (k + 15) % 16)];
            for (ni, nj, nk) in std::iter::once(fwd).chain(turns) {
                let Some(t) = self.index(ni, nj, nk) else {
                    continue;
                };
                if closed[t] {
                    continue;
                }
                let q = self.point(ni, nj);
                let cost = if nk == k {
                    p.distance(q)
                } else {
                    self.turn_cost * wrap(self.yaws[nk] - yaw).abs()
                };
                let ng = gs + cost;
                heap.push(Reverse((Key(ng + h(q)), t, s as u32, Key(ng))));
            }
        }
        Err(format!(
            "no (x, y, heading) path on the lattice of step {} ({expanded} states reached)",
            self.step
        ))
    }

    /// From `p` facing `yaw`: turn in place towards the goal and drive there, if both moves
    /// are clear; the poses after `p`'s.
    fn reach_goal(&self, p: Vec2, yaw: f64, goal: Vec2) -> Option<Vec<Pose>> {
        let d = goal - p;
        if d.length_squared() == 0.0 {
            return Some(Vec::new());
        }
        let face = yaw + wrap(d.y.atan2(d.x) - yaw);
        let turn = Move {
            from: Pose::new(p, yaw),
            to: Pose::new(p, face),
        };
        let drive = Move {
            from: Pose::new(p, face),
            to: Pose::new(goal, face),
        };
        (self.clear(&turn) && self.clear(&drive))
            .then(|| vec![Pose::new(p, face), Pose::new(goal, face)])
    }

    /// The poses from a start state to `s`.
    fn trace(&self, parent: &[u32], mut s: usize) -> Vec<Pose> {
        let mut out = Vec::new();
        loop {
            let (i, j, k) = self.unpack(s);
            out.push(Pose::new(self.point(i, j), self.yaws[k]));
            match parent[s] {
                u32::MAX => break,
                p => s = p as usize,
            }
        }
        out.reverse();
        out
    }
}

/// An f64 key for the heap, ordered by `total_cmp`.
#[derive(Clone, Copy, PartialEq)]
struct Key(f64);
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Key {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// The lattice's poses as a polyline, pulled straight: from each corner, the farthest later
/// corner reachable by a turn in place and a straight drive, both clear, whose own turn on
/// to the lattice path's next corner is clear too (so the pull never strands the robot: the
/// lattice's own continuation stays open). Every move of the result is one of the moves
/// checked, so it is as safe as the lattice's.
fn pull_straight(world: &World, fp: &Footprint, safety: f64, poses: &[Pose]) -> Vec<Vec2> {
    // The corners: where the lattice path turns, and its ends.
    let mut corners: Vec<Vec2> = Vec::new();
    for p in poses {
        if corners.last() != Some(&p.at) {
            corners.push(p.at);
        }
    }
    let margin = safety - world.tolerance();
    let clear = |m: &Move| world.footprint_clear(fp, m, margin);
    let along = |a: Vec2, b: Vec2| {
        let d = b - a;
        d.y.atan2(d.x)
    };
    let n = corners.len();
    let mut out = vec![corners[0]];
    let mut yaw: Option<f64> = None;
    let mut i = 0;
    while i + 1 < n {
        let c = corners[i];
        let mut next = i + 1;
        let mut next_yaw = along(c, corners[i + 1]);
        for j in (i + 2..n).rev() {
            // The drive first: where the disc inside the footprint cannot drive the chord,
            // `footprint_clear` rejects it from one distance, before the turns' checks.
            let y = along(c, corners[j]);
            let face = match yaw {
                Some(y0) => y0 + wrap(y - y0),
                None => y,
            };
            if !clear(&Move {
                from: Pose::new(c, face),
                to: Pose::new(corners[j], face),
            }) {
                continue;
            }
            if let Some(y0) = yaw
                && !clear(&Move {
                    from: Pose::new(c, y0),
                    to: Pose::new(c, face),
                })
            {
                continue;
            }
            if j + 1 < n {
                let on = along(corners[j], corners[j + 1]);
                if !clear(&Move {
                    from: Pose::new(corners[j], face),
                    to: Pose::new(corners[j], face + wrap(on - face)),
                }) {
                    continue;
                }
            }
            next = j;
            next_yaw = y;
            break;
        }
        out.push(corners[next]);
        yaw = Some(next_yaw);
        i = next;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Algo;
    use crate::{PlanConfig, Planner};

    /// The door world: the disc round the robot has no path; every planner finds one the
    /// footprint drives (checked move by move), through the door lengthwise.
    #[test]
    fn every_planner_takes_the_long_robot_through_the_door() {
        let world = World::from_file(std::path::Path::new("worlds/footprint_door.toml")).unwrap();
        let robot = world.spec.robot.clone();
        let fp = robot
            .footprint
            .clone()
            .expect("the door world's robot has a footprint");
        // The disc round it: refused (no path).
        let disc = RobotSpec {
            footprint: None,
            ..robot.clone()
        };
        let (s, g) = (world.start(), world.goal());
        assert!(
            Planner::for_robot(&world, disc, PlanConfig::default())
                .unwrap()
                .run(s, g)
                .report
                .outcome
                != Outcome::Found
        );
        for algo in [Algo::Haco, Algo::Astar, Algo::Thetastar, Algo::Optimal] {
            let config = PlanConfig {
                algo,
                ..PlanConfig::default()
            };
            let plan = Planner::new(&world, config)
                .unwrap()
                .plan(s, g)
                .unwrap_or_else(|e| panic!("{algo:?}: {e}"));
            let f = plan.report.footprint.as_ref().unwrap();
            assert!(
                matches!(f.stage, Some("inscribed" | "lattice")),
                "{algo:?}: {:?}",
                f.stage
            );
            let pts = &plan.path.points;
            assert_eq!(first_clip(&world, &fp, pts, robot.safety), None, "{algo:?}");
            assert!(f.clearance.unwrap() >= robot.safety - world.tolerance());
            // One pose per heading; a turn in place repeats the point.
            assert!(plan.report.poses.len() >= pts.len());
        }
    }

    /// The lattice alone, where the door is offset from the lattice's rows by less than the
    /// step: found, or the finer lattice finds it.
    #[test]
    fn the_lattice_finds_a_way_and_its_path_is_checked() {
        let world = World::from_file(std::path::Path::new("worlds/footprint_door.toml")).unwrap();
        let fp = world.spec.robot.footprint.clone().unwrap();
        let start = Vec2::new(1.53, 1.02);
        let pts = lattice_search(
            &world,
            &fp,
            0.1,
            (start, world.goal()),
            (0.25, None),
            &Budget::unlimited(),
        )
        .expect("a path");
        assert_eq!(pts[0], start);
        assert_eq!(*pts.last().unwrap(), world.goal());
        assert_eq!(first_clip(&world, &fp, &pts, 0.1), None);
        // A path the checker must refuse: straight at the wall.
        let bad = [start, Vec2::new(4.6, 1.0), world.goal()];
        assert!(first_clip(&world, &fp, &bad, 0.1).is_some());
    }
}
