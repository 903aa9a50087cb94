//! Path-following control: a small [`Controller`] trait and a Regulated Pure Pursuit
//! controller after Nav2's `nav2_regulated_pure_pursuit_controller`.
//!
//! The controller sees only a [`RobotState`] (pose, speed, clearance) and returns a
//! [`Command`] (v, ω), so it is tested without rapier.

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
    /// Distance from the robot's edge to the nearest obstacle (centre clearance - radius).
    pub margin: f64,
}

/// Forward speed and turn rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Forward speed, world units per second.
    pub v: f64,
    /// Turn rate, radians per second, counter-clockwise positive.
    pub omega: f64,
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
            Some(limit) => corners_of(&path, limit.to_radians()),
            None => Vec::new(),
        };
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
        let mut end = (self.segment + 8).min(n - 1);
        while end < n - 1 && self.arc[end] <= horizon {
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

    /// Lookahead distance for the current speed.
    pub fn lookahead(&self, v: f64) -> f64 {
        let p = &self.params;
        p.fixed_lookahead
            .unwrap_or_else(|| (p.lookahead_time * v.abs()).clamp(p.min_lookahead, p.max_lookahead))
    }
}

impl Controller for PurePursuit {
    fn command(&mut self, st: &RobotState) -> Command {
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
            };
        }
        // κ = 2y / L², ω = vκ.
        let kappa = 2.0 * y / dist2;
        let mut v = prm.desired_speed;
        // Curvature regulation.
        if kappa.abs() > 1e-6 {
            let radius = 1.0 / kappa.abs();
            if radius < prm.regulated_min_radius {
                v *= radius / prm.regulated_min_radius;
            }
        }
        // Proximity regulation.
        if st.margin < prm.slow_margin {
            v *= (st.margin / prm.slow_margin).max(0.0);
        }
        v = v.max(prm.min_speed);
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
            margin: 10.0,
        });
        let near = c.command(&RobotState {
            position: Vec2::new(10.0, 0.0),
            heading: 0.0,
            v: 4.0,
            margin: 0.3,
        });
        assert!((far.v - prm.desired_speed).abs() < 1e-4);
        assert!(near.v < far.v * 0.5);
        let at_goal = c.command(&RobotState {
            position: Vec2::new(99.8, 0.0),
            heading: 0.0,
            v: 1.0,
            margin: 10.0,
        });
        assert_eq!(at_goal, Command::default());
        assert!(c.goal_reached());
    }
}
