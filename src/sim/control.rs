//! Path-following control: a small [`Controller`] trait, a Regulated Pure Pursuit
//! controller after Nav2's `nav2_regulated_pure_pursuit_controller` (for a differential
//! drive, and with [`PurePursuitParams::min_turning_radius`] for a car, reversing at the
//! path's cusps where it may), and [`HolonomicPursuit`] for an omnidirectional base.
//!
//! The controller sees only a [`RobotState`] (pose, speed, clearance) and returns a
//! [`Command`] (v, vy, ω), so it is tested without rapier.

use serde::Serialize;

use crate::math::Vec2;

/// What a controller knows of the robot each step.
#[derive(Debug, Clone, Copy)]
pub struct RobotState {
    /// Robot centre, world coordinates.
    pub position: Vec2,
    /// Heading, radians, counter-clockwise from +x.
    pub heading: f64,
    /// Current forward speed.
    pub v: f64,
    /// Current sideways speed (robot frame, left positive): an omnidirectional base's.
    pub vy: f64,
    /// Distance from the robot's edge to the nearest obstacle (centre clearance - radius).
    pub margin: f64,
}

/// Forward speed, turn rate and (for an omnidirectional base) sideways speed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Forward speed, world units per second.
    pub v: f64,
    /// Turn rate, radians per second, counter-clockwise positive.
    pub omega: f64,
    /// Sideways speed, robot frame, left positive, world units per second (0 but for an
    /// omnidirectional base).
    pub vy: f64,
}

/// A path follower: turns the robot's state into a (v, ω) command each step and keeps track of
/// how far along its path the robot has got.
pub trait Controller {
    /// The command for this step.
    fn command(&mut self, state: &RobotState) -> Command;
    /// Whether the robot is within the goal tolerance (the controller then commands a stop).
    fn goal_reached(&self) -> bool;
    /// How far along the path the robot has got (arc length of its closest point).
    fn progress(&self) -> f64;
    /// Follow a new path from now on (after a replan).
    fn set_path(&mut self, path: Vec<Vec2>);
    /// The part of the path still ahead: the closest point, then the remaining waypoints.
    fn remaining(&self) -> Vec<Vec2>;
}

/// Parameters of [`PurePursuit`], with defaults scaled to the robot (see
/// [`PurePursuitParams::scaled`]).
#[derive(Debug, Clone, Serialize)]
pub struct PurePursuitParams {
    /// Cruise speed.
    pub desired_speed: f64,
    /// Lookahead = lookahead_time · v, clamped to [min_lookahead, max_lookahead] ...
    pub lookahead_time: f64,
    /// Shortest lookahead, world units.
    pub min_lookahead: f64,
    /// Longest lookahead, world units.
    pub max_lookahead: f64,
    /// ... unless a fixed lookahead distance is given.
    pub fixed_lookahead: Option<f64>,
    /// Curvature regulation: below this turning radius, speed scales with radius / it.
    pub regulated_min_radius: f64,
    /// Proximity regulation: closer to an obstacle than this margin, speed scales with
    /// margin / it.
    pub slow_margin: f64,
    /// Approach regulation: within this distance of the goal, speed scales with distance / it.
    pub approach_distance: f64,
    /// Regulation never slows the robot below this (except the final stop).
    pub min_speed: f64,
    /// Rotate in place when the heading error to the lookahead point exceeds this (radians).
    pub rotate_threshold: f64,
    /// Turn rate when rotating in place.
    pub rotate_speed: f64,
    /// Stop within this distance of the goal.
    pub goal_tolerance: f64,
    /// Drive the path as its plan has it (issue #35): the lookahead stops at each corner that
    /// turns by more than this many degrees, the robot slows to it, turns in place there to
    /// the next segment's heading, and goes on; `None`: pure pursuit cuts the corners. On by
    /// default (5 degrees) for a robot with a footprint, whose plan is checked for exactly
    /// these motions.
    pub rotate_at_corners_deg: Option<f64>,
    /// A car's tightest turning radius (issue #36): then the robot never turns in place
    /// (neither `rotate_threshold` nor `rotate_at_corners_deg` applies), the pursuit's
    /// curvature is cut to ±1 / it, and the lookahead is never shorter than half of it
    /// (see [`PurePursuit::lookahead`]). `None`: a robot that turns in place.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_turning_radius: Option<f64>,
    /// With `min_turning_radius`: the car may drive backwards, so the path is split at its
    /// cusps (a segment turning by more than 90 degrees from the one before) and each piece
    /// is driven forward or backward in turn, stopping at each cusp.
    #[serde(skip_serializing_if = "is_false")]
    pub reverse: bool,
}

/// serde's test for a `false` flag left out of the JSON.
fn is_false(b: &bool) -> bool {
    !*b
}

impl PurePursuitParams {
    /// Defaults for a robot of scale `s` (its radius, or the grid cell for a point robot)
    /// and top speed `max_speed`: cruise at 80 %, lookahead 1 s of travel between 1.5 s and
    /// 4 s, slow below a turning radius of 2 s, within 1.5 s of an obstacle and the last
    /// 4 s to the goal, never below 15 % of cruise, rotate in place beyond 60 degrees, stop
    /// within 0.5 s of the goal.
    pub fn scaled(s: f64, max_speed: f64) -> Self {
        let v = 0.8 * max_speed;
        PurePursuitParams {
            desired_speed: v,
            lookahead_time: 1.0,
            min_lookahead: 1.5 * s,
            max_lookahead: 4.0 * s,
            fixed_lookahead: None,
            regulated_min_radius: 2.0 * s,
            slow_margin: 1.5 * s,
            approach_distance: 4.0 * s,
            min_speed: 0.15 * v,
            rotate_threshold: 60f64.to_radians(),
            rotate_speed: (v / s).min(std::f64::consts::PI),
            goal_tolerance: 0.5 * s,
            rotate_at_corners_deg: None,
            min_turning_radius: None,
            reverse: false,
        }
    }

    /// The corner at which a robot turning in place there counts as on it: a tenth of
    /// the goal tolerance.
    pub fn corner_tolerance(&self) -> f64 {
        0.1 * self.goal_tolerance
    }
}

/// Regulated Pure Pursuit on a polyline path.
pub struct PurePursuit {
    path: Vec<Vec2>,
    /// Arc length at each path point.
    arc: Vec<f64>,
    /// The tuning it drives with.
    pub params: PurePursuitParams,
    /// Index of the segment the robot was last closest to: the search only moves forward,
    /// so a path passing close to itself is not short-cut.
    segment: usize,
    progress: f64,
    reached: bool,
    /// With `rotate_at_corners_deg`: the corners' indices into `path`, and how many are
    /// behind the robot.
    corners: Vec<usize>,
    passed: usize,
    /// Turning in place at the next corner.
    turning: bool,
    /// The last point of each piece the path is driven in (indices into `path`): a car
    /// that may reverse has one piece from cusp to cusp, every other robot one piece.
    ends: Vec<usize>,
    /// The piece being driven.
    piece: usize,
    /// Whether the first piece is driven backwards (the pieces alternate after it): decided
    /// at the first command, from the robot's heading.
    first_backward: Option<bool>,
    /// Stopped (or stopping) at the end of the piece before driving the next one.
    stopping: bool,
}

impl PurePursuit {
    /// Follow `path` from its first point with `params`.
    pub fn new(path: Vec<Vec2>, params: PurePursuitParams) -> Self {
        let mut arc = Vec::with_capacity(path.len());
        let mut s = 0.0;
        for (i, p) in path.iter().enumerate() {
            if i > 0 {
                s += path[i - 1].distance(*p);
            }
            arc.push(s);
        }
        let corners = match params.rotate_at_corners_deg {
            // A car turns in place nowhere.
            Some(limit) if params.min_turning_radius.is_none() => {
                corners_of(&path, limit.to_radians())
            }
            _ => Vec::new(),
        };
        let mut ends = match params.min_turning_radius {
            Some(_) if params.reverse => corners_of(&path, std::f64::consts::FRAC_PI_2),
            _ => Vec::new(),
        };
        ends.push(path.len().saturating_sub(1));
        PurePursuit {
            path,
            arc,
            params,
            segment: 0,
            progress: 0.0,
            reached: false,
            corners,
            passed: 0,
            turning: false,
            ends,
            piece: 0,
            first_backward: None,
            stopping: false,
        }
    }

    /// With `rotate_at_corners_deg`: at the next corner, turn in place to the next segment
    /// (then it is passed), or, short of it, where the lookahead and the approach stop.
    fn at_corner(&mut self, st: &RobotState) -> Result<Option<(f64, Vec2)>, Command> {
        let Some(&i) = self.corners.get(self.passed) else {
            return Ok(None);
        };
        let prm = &self.params;
        let corner = self.path[i];
        let tol = prm.corner_tolerance();
        if self.turning || st.position.distance(corner) <= tol {
            // Latched: a body drifting while it turns stays at this corner until aligned.
            self.turning = true;
            let d = self.path[i + 1] - corner;
            let err = crate::world::motion::wrap(d.y.atan2(d.x) - st.heading);
            if err.abs() > 1f64.to_radians() {
                // Slower as it lines up, so a step does not overshoot.
                let w = prm.rotate_speed.min(4.0 * err.abs());
                return Err(Command {
                    v: 0.0,
                    omega: w * err.signum(),
                    vy: 0.0,
                });
            }
            self.turning = false;
            self.passed += 1;
            return self.at_corner(st);
        }
        if self.progress > self.arc[i] + tol {
            // Past it without stopping (started beyond it, or pushed): not gone back for.
            self.passed += 1;
            return self.at_corner(st);
        }
        Ok(Some((self.arc[i], corner)))
    }

    /// Arc length of the whole path, world units.
    pub fn length(&self) -> f64 {
        *self.arc.last().unwrap_or(&0.0)
    }

    /// The path point at arc length `s` (clamped to the path).
    pub fn point_at(&self, s: f64) -> Vec2 {
        let n = self.path.len();
        if n == 1 || s <= 0.0 {
            return self.path[0];
        }
        if s >= self.length() {
            return self.path[n - 1];
        }
        let i = self
            .arc
            .partition_point(|&a| a <= s)
            .saturating_sub(1)
            .min(n - 2);
        let seg = self.arc[i + 1] - self.arc[i];
        let t = if seg > 0.0 {
            (s - self.arc[i]) / seg
        } else {
            0.0
        };
        self.path[i].lerp(self.path[i + 1], t)
    }

    /// Advance the closest-point search from the last segment, within a window of arc
    /// length ahead (twice the longest lookahead, and at least 8 segments): a window counted
    /// in segments lost a path sampled every millimetre, which ended at `max_time`.
    fn update_progress(&mut self, p: Vec2) {
        let n = self.path.len();
        if n < 2 {
            return;
        }
        let mut best = (f64::MAX, self.segment, self.progress);
        let reach = 2.0
            * self
                .params
                .max_lookahead
                .max(self.params.fixed_lookahead.unwrap_or(0.0));
        let horizon = self.arc[self.segment] + reach;
        // Never past the piece's end: a cusp is reached before the next piece counts.
        let last = self.ends[self.piece];
        let mut end = (self.segment + 8).min(last);
        while end < last && self.arc[end] <= horizon {
            end += 1;
        }
        for i in self.segment..end {
            let (a, b) = (self.path[i], self.path[i + 1]);
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 {
                ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = p.distance(a + ab * t);
            if d < best.0 {
                best = (d, i, self.arc[i] + t * ab.length());
            }
        }
        self.segment = best.1;
        self.progress = self.progress.max(best.2);
    }

    /// Lookahead distance for the current speed; for a car, never shorter than half its
    /// minimum turning radius R. Pure pursuit steers onto the arc through the lookahead
    /// point, of curvature 2·sin(α)/L for a bearing α: the car's 1/R binds once the bearing
    /// is off by asin(L / 2R), and a car held at full lock by a carrot too close to reach
    /// steers bang-bang, or circles it. At L ≥ R/2 that takes 14.5 degrees off; an arc of
    /// radius ≥ R is tracked exactly at any L ≤ 2R, but a longer L cuts the path's bends
    /// and its turns from one full lock to the other more (as L²): the shipped
    /// `worlds/parking.toml`, all full-lock arcs, is tracked within 0.13 with L ≥ R/2,
    /// and with L ≥ R strays 1.8 and never reaches its bay.
    pub fn lookahead(&self, v: f64) -> f64 {
        let p = &self.params;
        let l = p.fixed_lookahead.unwrap_or_else(|| {
            (p.lookahead_time * v.abs()).clamp(p.min_lookahead, p.max_lookahead)
        });
        match p.min_turning_radius {
            Some(r) => l.max(0.5 * r),
            None => l,
        }
    }

    /// Whether piece `k` is driven backwards (the first as decided, then alternating).
    fn backward(&self, k: usize) -> bool {
        self.first_backward.unwrap_or(false) ^ (k % 2 == 1)
    }

    /// The unit direction of the last segment of some length up to `path[end]` (+x for a
    /// path of one point).
    fn direction_into(&self, end: usize) -> Vec2 {
        (1..=end)
            .rev()
            .map(|i| self.path[i] - self.path[i - 1])
            .find(|d| d.length_squared() > 1e-24)
            .map_or(Vec2::X, Vec2::normalize)
    }

    /// The car's command ([`PurePursuitParams::min_turning_radius`]): pure pursuit of the
    /// current piece, forward or backward (on the flipped heading, v < 0), its curvature
    /// within ±1/R and the lookahead at least R/2; at a piece's end (within the corner
    /// tolerance, or abreast of it) a stop, then the next piece the other way.
    fn car_command(&mut self, st: &RobotState) -> Command {
        let prm = self.params.clone();
        let r_min = prm.min_turning_radius.unwrap_or(0.0).max(1e-9);
        let n = self.path.len();
        let goal = self.path[n - 1];
        let last = self.piece + 1 == self.ends.len();
        if self.reached || (last && st.position.distance(goal) <= prm.goal_tolerance) {
            self.reached = true;
            return Command::default();
        }
        if self.first_backward.is_none() {
            // Forward when the first segment points within 90 degrees of the heading.
            let d = self.path.get(1).map_or(Vec2::ZERO, |p| *p - self.path[0]);
            let h = Vec2::new(st.heading.cos(), st.heading.sin());
            self.first_backward = Some(prm.reverse && d.dot(h) < 0.0);
        }
        self.update_progress(st.position);
        let end = self.ends[self.piece];
        let (at, s_end, along) = (self.path[end], self.arc[end], self.direction_into(end));
        if !last {
            let passed = self.progress >= s_end - prm.corner_tolerance()
                && (st.position - at).dot(along) >= 0.0;
            if self.stopping || passed || st.position.distance(at) <= prm.corner_tolerance() {
                self.stopping = true;
                if st.v.abs() > 1e-3 * prm.desired_speed {
                    return Command::default();
                }
                self.stopping = false;
                self.piece += 1;
                self.segment = end;
                self.progress = self.progress.max(s_end);
                return self.car_command(st);
            }
        }
        let l = self.lookahead(st.v.abs().max(prm.min_speed));
        // Past the piece's end the carrot goes on along its last segment, so that the
        // lookahead keeps its length up to the cusp (or the goal).
        let carrot = if self.progress + l <= s_end {
            self.point_at(self.progress + l)
        } else {
            at + along * (self.progress + l - s_end)
        };
        let back = self.backward(self.piece);
        let heading = if back {
            st.heading + std::f64::consts::PI
        } else {
            st.heading
        };
        let d = carrot - st.position;
        let (sin, cos) = heading.sin_cos();
        let (x, y) = (cos * d.x + sin * d.y, -sin * d.x + cos * d.y);
        let kappa = if x < 0.0 {
            // Behind: at full lock toward it (2y / L² is 0 for a carrot right behind, which
            // a car would drive away from).
            if y < 0.0 { -1.0 / r_min } else { 1.0 / r_min }
        } else {
            (2.0 * y / (x * x + y * y).max(1e-9)).clamp(-1.0 / r_min, 1.0 / r_min)
        };
        let mut v = regulated(&prm, kappa, st.margin);
        let remaining = (s_end - self.progress).max(st.position.distance(at));
        if remaining < prm.approach_distance {
            v = v
                .min(prm.desired_speed * (remaining / prm.approach_distance))
                .max(0.05 * prm.desired_speed);
        }
        // Backwards the yaw rate is that of the flipped heading driven forwards.
        Command {
            v: if back { -v } else { v },
            omega: v * kappa,
            vy: 0.0,
        }
    }
}

/// The regulated cruise speed for a pursuit of curvature `kappa` with `margin` to the
/// nearest obstacle: slower on turns tighter than `regulated_min_radius` and near
/// obstacles, never below `min_speed`.
fn regulated(prm: &PurePursuitParams, kappa: f64, margin: f64) -> f64 {
    let mut v = prm.desired_speed;
    // Curvature regulation.
    if kappa.abs() > 1e-6 {
        let radius = 1.0 / kappa.abs();
        if radius < prm.regulated_min_radius {
            v *= radius / prm.regulated_min_radius;
        }
    }
    // Proximity regulation.
    if margin < prm.slow_margin {
        v *= (margin / prm.slow_margin).max(0.0);
    }
    v.max(prm.min_speed)
}

impl Controller for PurePursuit {
    fn command(&mut self, st: &RobotState) -> Command {
        if self.params.min_turning_radius.is_some() {
            return self.car_command(st);
        }
        let prm = self.params.clone();
        let goal = *self.path.last().unwrap();
        if self.reached || st.position.distance(goal) <= prm.goal_tolerance {
            self.reached = true;
            return Command::default();
        }
        self.update_progress(st.position);
        let corner = match self.at_corner(st) {
            Ok(c) => c,
            Err(turn) => return turn,
        };
        let l = self.lookahead(st.v.max(prm.min_speed));
        let carrot = match corner {
            // Towards the corner, never past it: its point itself once the lookahead
            // reaches it (the approach below slows the robot onto it).
            Some((arc, at)) if self.progress + l >= arc => at,
            _ => self.point_at(self.progress + l),
        };
        // The carrot in the robot frame.
        let d = carrot - st.position;
        let (sin, cos) = st.heading.sin_cos();
        let (x, y) = (cos * d.x + sin * d.y, -sin * d.x + cos * d.y);
        let dist2 = (x * x + y * y).max(1e-9);
        let angle = y.atan2(x);
        if angle.abs() > prm.rotate_threshold {
            return Command {
                v: 0.0,
                omega: prm.rotate_speed * angle.signum(),
                vy: 0.0,
            };
        }
        // κ = 2y / L², ω = vκ.
        let kappa = 2.0 * y / dist2;
        let mut v = regulated(&prm, kappa, st.margin);
        // Approach regulation: slow down on the last stretch (no floor below the final stop).
        // A corner is approached over a quarter of the goal's distance: the robot stops
        // there only to turn.
        let (remaining, approach) = match corner {
            Some((arc, at)) => (
                (arc - self.progress).max(st.position.distance(at)),
                0.25 * prm.approach_distance,
            ),
            None => (
                (self.length() - self.progress).max(st.position.distance(goal)),
                prm.approach_distance,
            ),
        };
        if remaining < approach {
            v = v
                .min(prm.desired_speed * (remaining / approach))
                .max(0.05 * prm.desired_speed);
        }
        Command {
            v,
            omega: v * kappa,
            vy: 0.0,
        }
    }

    fn goal_reached(&self) -> bool {
        self.reached
    }

    fn progress(&self) -> f64 {
        self.progress
    }

    fn set_path(&mut self, path: Vec<Vec2>) {
        // A new path's corners are all ahead.
        let params = self.params.clone();
        *self = PurePursuit::new(path, params);
    }

    fn remaining(&self) -> Vec<Vec2> {
        let mut out = vec![self.point_at(self.progress)];
        let next = self.arc.partition_point(|&a| a <= self.progress);
        out.extend_from_slice(&self.path[next.min(self.path.len())..]);
        out
    }
}

/// A holonomic path follower for an omnidirectional base (issue #36): it moves straight
/// toward the lookahead point in the world frame at the regulated speed (slower near
/// obstacles and on the approach to the goal, as [`PurePursuit`]), whatever its heading,
/// and turns the body meanwhile toward the path's direction (or holds a heading, see
/// [`HolonomicPursuit::holding`]) at most at `rotate_speed`. Its command is (vx, vy, ω) in
/// the robot's frame.
pub struct HolonomicPursuit {
    /// The path, its progress and lookahead, as pure pursuit keeps them.
    track: PurePursuit,
    /// The heading to keep; `None`: the direction of the path's segment the robot is on.
    hold: Option<f64>,
}

impl HolonomicPursuit {
    /// Follow `path` from its first point with `params` (their turn-in-place settings
    /// aside: an omnidirectional base never stops to turn), heading along the path.
    pub fn new(path: Vec<Vec2>, params: PurePursuitParams) -> Self {
        let params = PurePursuitParams {
            rotate_at_corners_deg: None,
            min_turning_radius: None,
            ..params
        };
        HolonomicPursuit {
            track: PurePursuit::new(path, params),
            hold: None,
        }
    }

    /// Keep the heading `heading` (radians) all the way instead of turning along the path:
    /// a base driving sideways.
    pub fn holding(mut self, heading: f64) -> Self {
        self.hold = Some(heading);
        self
    }

    /// The tuning it drives with.
    pub fn params(&self) -> &PurePursuitParams {
        &self.track.params
    }

    /// The direction of the path where the robot is: its current segment's, or the last
    /// one of some length before it.
    fn path_heading(&self) -> Option<f64> {
        let t = &self.track;
        let n = t.path.len();
        let i = (t.segment + 1).min(n.saturating_sub(1));
        (i > 0).then(|| t.direction_into(i)).map(|d| d.y.atan2(d.x))
    }
}

impl Controller for HolonomicPursuit {
    fn command(&mut self, st: &RobotState) -> Command {
        let prm = self.track.params.clone();
        let goal = *self.track.path.last().unwrap();
        if self.track.reached || st.position.distance(goal) <= prm.goal_tolerance {
            self.track.reached = true;
            return Command::default();
        }
        self.track.update_progress(st.position);
        let l = self.track.lookahead(st.v.hypot(st.vy).max(prm.min_speed));
        let progress = self.track.progress;
        let carrot = self.track.point_at(progress + l);
        let mut v = regulated(&prm, 0.0, st.margin);
        let remaining = (self.track.length() - progress).max(st.position.distance(goal));
        if remaining < prm.approach_distance {
            v = v
                .min(prm.desired_speed * (remaining / prm.approach_distance))
                .max(0.05 * prm.desired_speed);
        }
        let d = carrot - st.position;
        let world = if d.length() > 1e-9 {
            d.normalize() * v
        } else {
            Vec2::ZERO
        };
        let (sin, cos) = st.heading.sin_cos();
        let omega = match self.hold.or_else(|| self.path_heading()) {
            // As at a corner: slower as it lines up, so that a step does not overshoot.
            Some(h) => {
                let err = crate::world::motion::wrap(h - st.heading);
                (4.0 * err).clamp(-prm.rotate_speed, prm.rotate_speed)
            }
            None => 0.0,
        };
        Command {
            v: cos * world.x + sin * world.y,
            vy: -sin * world.x + cos * world.y,
            omega,
        }
    }

    fn goal_reached(&self) -> bool {
        self.track.reached
    }

    fn progress(&self) -> f64 {
        self.track.progress
    }

    fn set_path(&mut self, path: Vec<Vec2>) {
        let params = self.track.params.clone();
        self.track = PurePursuit::new(path, params);
    }

    fn remaining(&self) -> Vec<Vec2> {
        self.track.remaining()
    }
}

/// The corner a footprint robot turns in place at, degrees ([`PurePursuitParams::rotate_at_corners_deg`]'s
/// default for it).
pub const FOOTPRINT_CORNER_DEG: f64 = 5.0;

/// The interior points of `path` where it turns by more than `limit` radians (between its
/// neighbouring segments of some length).
pub(crate) fn corners_of(path: &[Vec2], limit: f64) -> Vec<usize> {
    let mut out = Vec::new();
    let mut prev: Option<Vec2> = None;
    for i in 0..path.len().saturating_sub(1) {
        let d = path[i + 1] - path[i];
        if d.length_squared() <= 1e-24 {
            continue;
        }
        if let Some(p) = prev
            && p.perp_dot(d).atan2(p.dot(d)).abs() > limit
        {
            out.push(i);
        }
        prev = Some(d);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrate a unicycle exactly as commanded (no rapier), return the states.
    /// Issue #35: with `rotate_at_corners_deg` the robot drives an L as planned, straight
    /// to the corner, turning there in place, straight on; pure pursuit alone cuts it.
    #[test]
    fn corners_are_turned_in_place_when_asked() {
        let path = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(5.0, 0.0),
            Vec2::new(5.0, 5.0),
        ];
        let off_path = |trace: &[(Vec2, f64)]| {
            trace
                .iter()
                .map(|(p, _)| crate::sim::distance_to_polyline(*p, &path))
                .fold(0.0, f64::max)
        };
        let mut prm = PurePursuitParams::scaled(0.3, 1.2);
        let mut cut = PurePursuit::new(path.clone(), prm.clone());
        let cutting = drive(&mut cut, path[0], 0.0, 3000, 0.01);
        assert!(off_path(&cutting) > 0.1, "{}", off_path(&cutting));
        prm.rotate_at_corners_deg = Some(5.0);
        let tol = prm.corner_tolerance();
        let mut c = PurePursuit::new(path.clone(), prm);
        let trace = drive(&mut c, path[0], 0.0, 6000, 0.01);
        assert!(c.goal_reached());
        assert!(
            off_path(&trace) <= tol + 1e-9,
            "{} > {tol}",
            off_path(&trace)
        );
        // It turned at the corner: every pose with a heading between the two segments'
        // is within the tolerance of it.
        assert!(
            trace
                .iter()
                .filter(|(_, h)| *h > 0.05 && *h < std::f64::consts::FRAC_PI_2 - 0.05)
                .all(|(p, _)| p.distance(path[1]) <= tol + 1e-9)
        );
    }

    fn drive(
        ctrl: &mut PurePursuit,
        mut p: Vec2,
        mut h: f64,
        steps: usize,
        dt: f64,
    ) -> Vec<(Vec2, f64)> {
        let mut out = Vec::new();
        let mut v = 0.0;
        for _ in 0..steps {
            let c = ctrl.command(&RobotState {
                position: p,
                heading: h,
                v,
                vy: 0.0,
                margin: 100.0,
            });
            v = c.v;
            h += c.omega * dt;
            p += Vec2::new(h.cos(), h.sin()) * c.v * dt;
            out.push((p, h));
        }
        out
    }

    fn dist_to_polyline(p: Vec2, path: &[Vec2]) -> f64 {
        path.windows(2)
            .map(|w| {
                let ab = w[1] - w[0];
                let t = ((p - w[0]).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
                p.distance(w[0] + ab * t)
            })
            .fold(f64::MAX, f64::min)
    }

    #[test]
    fn converges_onto_a_straight_line() {
        let path = vec![Vec2::new(0.0, 0.0), Vec2::new(100.0, 0.0)];
        let mut c = PurePursuit::new(path.clone(), PurePursuitParams::scaled(1.0, 5.0));
        // Start 3 off the line, heading 30 degrees away from it.
        let states = drive(&mut c, Vec2::new(0.0, 3.0), 0.5, 4000, 0.02);
        let after: Vec<f64> = states[1500..].iter().map(|(p, _)| p.y.abs()).collect();
        assert!(
            after.iter().all(|&e| e < 0.05),
            "max error {}",
            after.iter().cloned().fold(0.0, f64::max)
        );
        assert!(c.goal_reached());
        let (end, _) = states.last().unwrap();
        assert!(end.distance(Vec2::new(100.0, 0.0)) <= 0.5 + 1e-3);
    }

    #[test]
    fn converges_onto_a_circle() {
        // A circle of radius 20 as a 200-gon, driven once round.
        let path: Vec<Vec2> = (0..=200)
            .map(|k| {
                let a = k as f64 / 200.0 * std::f64::consts::TAU;
                Vec2::new(20.0 * a.cos(), 20.0 * a.sin())
            })
            .collect();
        let mut c = PurePursuit::new(path.clone(), PurePursuitParams::scaled(1.0, 5.0));
        // Start on the circle's start, heading a little off the tangent (+y).
        let states = drive(&mut c, Vec2::new(21.0, 0.0), 1.3, 3000, 0.02);
        // After the transient the robot stays on the circle within a small band (pure pursuit
        // cuts inside by about L²/(2R) = 0.06 here).
        for (p, _) in &states[400..] {
            assert!(dist_to_polyline(*p, &path) < 0.15, "{p:?}");
        }
        assert!(c.progress() > 100.0);
    }

    #[test]
    fn rotates_in_place_when_facing_away() {
        let path = vec![Vec2::new(0.0, 0.0), Vec2::new(100.0, 0.0)];
        let mut c = PurePursuit::new(path, PurePursuitParams::scaled(1.0, 5.0));
        let cmd = c.command(&RobotState {
            position: Vec2::ZERO,
            heading: std::f64::consts::PI,
            v: 0.0,
            vy: 0.0,
            margin: 10.0,
        });
        assert_eq!(cmd.v, 0.0);
        assert!(cmd.omega.abs() > 0.0);
    }

    #[test]
    fn slows_near_obstacles_and_stops_at_the_goal() {
        let path = vec![Vec2::new(0.0, 0.0), Vec2::new(100.0, 0.0)];
        let prm = PurePursuitParams::scaled(1.0, 5.0);
        let mut c = PurePursuit::new(path, prm.clone());
        let far = c.command(&RobotState {
            position: Vec2::new(10.0, 0.0),
            heading: 0.0,
            v: 4.0,
            vy: 0.0,
            margin: 10.0,
        });
        let near = c.command(&RobotState {
            position: Vec2::new(10.0, 0.0),
            heading: 0.0,
            v: 4.0,
            vy: 0.0,
            margin: 0.3,
        });
        assert!((far.v - prm.desired_speed).abs() < 1e-4);
        assert!(near.v < far.v * 0.5);
        let at_goal = c.command(&RobotState {
            position: Vec2::new(99.8, 0.0),
            heading: 0.0,
            v: 1.0,
            vy: 0.0,
            margin: 10.0,
        });
        assert_eq!(at_goal, Command::default());
        assert!(c.goal_reached());
    }

    use crate::sim::robot::{Ackermann, CarState, Omni};
    use crate::world::{CarSpec, OmniSpec};
    use std::f64::consts::{FRAC_PI_2, PI};

    /// Points every `step` from `a` to `b` (both included).
    fn line(a: Vec2, b: Vec2, step: f64) -> Vec<Vec2> {
        let n = (a.distance(b) / step).ceil().max(1.0) as usize;
        (0..=n).map(|k| a.lerp(b, k as f64 / n as f64)).collect()
    }

    /// Points every `step` along the arc of `centre` and `radius` from angle `a0` to `a1`.
    fn arc(centre: Vec2, radius: f64, a0: f64, a1: f64, step: f64) -> Vec<Vec2> {
        let n = ((a1 - a0).abs() * radius / step).ceil().max(1.0) as usize;
        (0..=n)
            .map(|k| {
                let a = a0 + (a1 - a0) * k as f64 / n as f64;
                centre + Vec2::new(a.cos(), a.sin()) * radius
            })
            .collect()
    }

    /// `pieces` joined, each joint point once.
    fn join(pieces: &[Vec<Vec2>]) -> Vec<Vec2> {
        let mut out: Vec<Vec2> = Vec::new();
        for p in pieces {
            let skip = usize::from(out.last().is_some_and(|l| l.distance(p[0]) < 1e-9));
            out.extend_from_slice(&p[skip..]);
        }
        out
    }

    /// A straight of 5, a quarter turn left of radius 3, a straight of 5: curvature <= 1/3.
    fn bend() -> Vec<Vec2> {
        join(&[
            line(Vec2::ZERO, Vec2::new(5.0, 0.0), 0.05),
            arc(Vec2::new(5.0, 3.0), 3.0, -FRAC_PI_2, 0.0, 0.05),
            line(Vec2::new(8.0, 3.0), Vec2::new(8.0, 8.0), 0.05),
        ])
    }

    /// Forward 6 along +x, a cusp, then backwards on a quarter arc of radius 3 into (3, -3),
    /// where the car faces +y.
    fn parking() -> Vec<Vec2> {
        join(&[
            line(Vec2::ZERO, Vec2::new(6.0, 0.0), 0.05),
            arc(Vec2::new(6.0, -3.0), 3.0, FRAC_PI_2, PI, 0.05),
        ])
    }

    /// A car of axle 1 and minimum turning radius 2, scale 0.5; reversing if asked.
    fn car(reverse: bool) -> (Ackermann, PurePursuitParams) {
        let spec = CarSpec {
            reverse,
            ..CarSpec::with_radius(1.0, 2.0)
        };
        let car = Ackermann::from_spec(&spec, 0.5);
        let mut prm = PurePursuitParams::scaled(0.5, car.max_speed);
        prm.min_turning_radius = Some(car.min_turning_radius());
        prm.reverse = reverse;
        (car, prm)
    }

    /// One step of a car's trace: position, heading, the command, the car's state after it.
    type CarStep = (Vec2, f64, Command, CarState);

    /// Drive `car` with `ctrl` from (`p`, `h`) for at most `steps` of `dt`, integrating its
    /// kinematics as the simulation's body moves (along the heading of the step's start,
    /// turning at the model's ω), until the goal is reached.
    fn drive_car(
        ctrl: &mut dyn Controller,
        car: &Ackermann,
        (mut p, mut h): (Vec2, f64),
        steps: usize,
        dt: f64,
    ) -> Vec<CarStep> {
        let mut s = CarState::default();
        let mut out = Vec::new();
        for _ in 0..steps {
            if ctrl.goal_reached() {
                break;
            }
            let c = ctrl.command(&RobotState {
                position: p,
                heading: h,
                v: s.v,
                vy: 0.0,
                margin: 100.0,
            });
            s = car.limit(c, s, dt);
            let b = car.body(s);
            p += Vec2::new(h.cos(), h.sin()) * b.v * dt;
            h += b.omega * dt;
            out.push((p, h, c, s));
        }
        out
    }

    #[test]
    fn a_car_follows_a_bend_within_its_turning_radius() {
        let (car, prm) = car(false);
        let path = bend();
        let mut c = PurePursuit::new(path.clone(), prm.clone());
        let trace = drive_car(&mut c, &car, (Vec2::ZERO, 0.0), 4000, 1.0 / 60.0);
        assert!(c.goal_reached(), "ended at {:?}", trace.last().map(|t| t.0));
        let end = trace.last().unwrap().0;
        assert!(end.distance(Vec2::new(8.0, 8.0)) <= prm.goal_tolerance + 1e-9);
        // Every command: forward, on a curvature within 1 / R (no turn in place).
        for (_, _, cmd, s) in &trace {
            if *cmd != Command::default() {
                assert!(cmd.v > 0.0, "{cmd:?}");
                assert!(cmd.omega.abs() <= cmd.v / 2.0 + 1e-12, "{cmd:?}");
            }
            assert!(s.steer.abs() <= car.max_steer + 1e-12);
        }
        // Near the path: the lookahead (1.6) cuts the bend's ends a little.
        let off = trace
            .iter()
            .map(|t| dist_to_polyline(t.0, &path))
            .fold(0.0, f64::max);
        assert!(off < 0.2, "off the path by {off}");
    }

    #[test]
    fn a_car_never_turns_in_place_at_a_sharp_corner() {
        // An L: a differential drive turns in place at its corner; a car goes round it on
        // arcs of radius 2, forward throughout.
        let path = vec![Vec2::ZERO, Vec2::new(10.0, 0.0), Vec2::new(10.0, 10.0)];
        let (car, prm) = car(false);
        let mut diff = PurePursuit::new(path.clone(), PurePursuitParams::scaled(0.5, 2.0));
        let spun = (0..2000).any(|_| {
            let cmd = diff.command(&RobotState {
                position: Vec2::new(10.0, 0.0),
                heading: 0.0,
                v: 0.0,
                vy: 0.0,
                margin: 100.0,
            });
            cmd.v == 0.0 && cmd.omega != 0.0
        });
        assert!(
            spun,
            "the differential drive's pursuit turns in place there"
        );
        let mut c = PurePursuit::new(path, prm);
        let trace = drive_car(&mut c, &car, (Vec2::ZERO, 0.0), 4000, 1.0 / 60.0);
        assert!(c.goal_reached());
        // Round the corner on arcs, overshooting the new heading by 15 degrees (0.27), and
        // back onto the second leg.
        let turned = trace.iter().map(|t| t.1).fold(0.0, f64::max);
        assert!(turned > FRAC_PI_2 && turned < FRAC_PI_2 + 0.35, "{turned}");
        let last = trace.last().unwrap().1;
        assert!((last - FRAC_PI_2).abs() < 0.1, "{last}");
        assert!(trace.iter().all(|t| t.3.v >= 0.0));
        assert!(
            trace
                .iter()
                .all(|t| t.2 == Command::default() || t.2.omega.abs() <= t.2.v / 2.0 + 1e-12)
        );
    }

    #[test]
    fn a_car_that_may_reverse_drives_a_cusp_forward_then_backward() {
        let (car, prm) = car(true);
        let path = parking();
        let total = crate::path::polyline_length(&path);
        let cusp = Vec2::new(6.0, 0.0);
        let mut c = PurePursuit::new(path.clone(), prm.clone());
        assert_eq!(c.ends.len(), 2);
        assert_eq!(path[c.ends[0]], cusp);
        let mut progress = Vec::new();
        let mut s = CarState::default();
        let (mut p, mut h) = (Vec2::ZERO, 0.0);
        let dt = 1.0 / 60.0;
        let mut trace = Vec::new();
        let mut remaining_at_switch = None;
        for _ in 0..6000 {
            if c.goal_reached() {
                break;
            }
            let piece = c.piece;
            let cmd = c.command(&RobotState {
                position: p,
                heading: h,
                v: s.v,
                vy: 0.0,
                margin: 100.0,
            });
            if piece == 0 && c.piece == 1 {
                remaining_at_switch = Some((p, c.remaining()));
            }
            s = car.limit(cmd, s, dt);
            let b = car.body(s);
            p += Vec2::new(h.cos(), h.sin()) * b.v * dt;
            h += b.omega * dt;
            progress.push(c.progress());
            trace.push((p, h, s));
        }
        assert!(c.goal_reached(), "ended at {p:?}");
        assert!(p.distance(Vec2::new(3.0, -3.0)) <= prm.goal_tolerance + 1e-9);
        // Backed into the spot: facing +y within 10 degrees.
        assert!((h - FRAC_PI_2).abs() < 10f64.to_radians(), "{h}");
        // Forward to the cusp, stopped there, then backwards.
        let first_back = trace.iter().position(|t| t.2.v < 0.0).expect("reversed");
        assert!(trace[..first_back].iter().all(|t| t.2.v >= 0.0));
        assert!(trace[first_back..].iter().all(|t| t.2.v <= 0.0));
        let stop = &trace[first_back - 1];
        assert_eq!(stop.2.v, 0.0);
        assert!(stop.0.distance(cusp) < 0.1, "stopped at {:?}", stop.0);
        // Progress grows through the cusp to the end, and what remains after it starts at it.
        assert!(progress.windows(2).all(|w| w[1] >= w[0]));
        assert!(*progress.last().unwrap() > total - prm.goal_tolerance - 0.05);
        let (at, rest) = remaining_at_switch.expect("switched pieces");
        // (the new piece's closest point to the robot, stopped just short of the cusp).
        assert!(at.distance(cusp) <= prm.corner_tolerance() + 1e-9, "{at:?}");
        assert!(
            rest[0].distance(cusp) <= prm.corner_tolerance() + 1e-9,
            "{:?}",
            rest[0]
        );
        assert_eq!(*rest.last().unwrap(), *path.last().unwrap());
        // Every step within the car's curvature.
        assert!(
            trace
                .iter()
                .all(|t| t.2.steer.abs() <= car.max_steer + 1e-12)
        );
    }

    #[test]
    fn a_car_facing_away_backs_along_the_first_piece_only_if_it_may() {
        let path = line(Vec2::ZERO, Vec2::new(8.0, 0.0), 0.05);
        let (back_car, back) = car(true);
        let mut c = PurePursuit::new(path.clone(), back);
        let trace = drive_car(&mut c, &back_car, (Vec2::ZERO, PI), 3000, 1.0 / 60.0);
        assert!(c.goal_reached());
        assert!(trace.iter().all(|t| t.3.v <= 0.0) && trace.iter().any(|t| t.3.v < 0.0));
        assert!(
            trace.iter().all(|t| (t.1 - PI).abs() < 1e-9),
            "backed straight"
        );
        // Without reverse: forward all the way, round a loop to turn.
        let (fwd_car, fwd) = car(false);
        let mut c = PurePursuit::new(path, fwd);
        let trace = drive_car(&mut c, &fwd_car, (Vec2::ZERO, PI), 6000, 1.0 / 60.0);
        assert!(c.goal_reached());
        assert!(trace.iter().all(|t| t.3.v >= 0.0));
        let swing = trace.iter().map(|t| t.0.y.abs()).fold(0.0, f64::max);
        assert!(
            swing > 2.0,
            "turned round on a loop of radius >= 2: {swing}"
        );
    }

    /// Drive an omnidirectional base with `ctrl`, integrating (vx, vy, ω) in the robot frame.
    fn drive_omni(
        ctrl: &mut dyn Controller,
        base: &Omni,
        (mut p, mut h): (Vec2, f64),
        steps: usize,
        dt: f64,
    ) -> Vec<(Vec2, f64, Command)> {
        let mut s = Command::default();
        let mut out = Vec::new();
        for _ in 0..steps {
            if ctrl.goal_reached() {
                break;
            }
            let c = ctrl.command(&RobotState {
                position: p,
                heading: h,
                v: s.v,
                vy: s.vy,
                margin: 100.0,
            });
            s = base.limit(c, s, dt);
            let (sin, cos) = h.sin_cos();
            p += Vec2::new(cos * s.v - sin * s.vy, sin * s.v + cos * s.vy) * dt;
            h += s.omega * dt;
            out.push((p, h, s));
        }
        out
    }

    #[test]
    fn an_omni_base_drives_sideways_holding_its_heading() {
        let base = Omni::from_spec(&OmniSpec::default(), 0.5);
        let prm = PurePursuitParams::scaled(0.5, base.max_speed);
        let path = vec![Vec2::ZERO, Vec2::new(0.0, 5.0), Vec2::new(3.0, 5.0)];
        let mut c = HolonomicPursuit::new(path.clone(), prm.clone()).holding(0.0);
        let trace = drive_omni(&mut c, &base, (Vec2::ZERO, 0.0), 3000, 1.0 / 60.0);
        assert!(c.goal_reached());
        assert!(trace.last().unwrap().0.distance(Vec2::new(3.0, 5.0)) <= prm.goal_tolerance);
        assert!(trace.iter().all(|t| t.1 == 0.0), "the heading held");
        // Up the first leg, until the lookahead (at most 2) reaches round the corner, it
        // moved sideways (vy) only.
        let up: Vec<_> = trace.iter().filter(|t| t.0.y < 2.9).collect();
        assert!(up.len() > 30 && up.iter().all(|t| t.2.vy >= 0.0 && t.2.v.abs() < 1e-9));
        assert!(up.iter().any(|t| t.2.vy > 0.5 * prm.desired_speed));
        let off = trace
            .iter()
            .map(|t| dist_to_polyline(t.0, &path))
            .fold(0.0, f64::max);
        // Heading for a lookahead point 1.6 ahead cuts the corner (by 0.50).
        assert!(off < 0.6, "{off}");
        // Along the path instead, it turns to face the leg, no faster than rotate_speed.
        let mut c = HolonomicPursuit::new(path, prm.clone());
        let trace = drive_omni(&mut c, &base, (Vec2::ZERO, 0.0), 3000, 1.0 / 60.0);
        assert!(c.goal_reached());
        let mid = trace.iter().find(|t| t.0.y > 3.5).unwrap();
        assert!((mid.1 - FRAC_PI_2).abs() < 0.05, "{}", mid.1);
        assert!(
            trace
                .iter()
                .all(|t| t.2.omega.abs() <= prm.rotate_speed + 1e-12)
        );
        assert!(
            trace
                .iter()
                .any(|t| t.2.omega.abs() > 0.5 * prm.rotate_speed)
        );
    }
}
