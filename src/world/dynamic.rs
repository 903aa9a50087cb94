//! What the map does not say (issue #16): obstacles that move, obstacles missing from the
//! robot's map, and the range sensor that finds them.
//!
//! A mover is a rapier kinematic (position-based) body: it moves every step, pushes the
//! robot as a wall would, and stays out of every planning query (the world's queries see
//! fixed colliders only), so the planner plans on the map, never on where a person
//! happened to stand when the plan was made.

use serde::Serialize;

use crate::math::Vec2;
use crate::world::Shape;

/// What the robot knows of the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Knowledge {
    /// Every obstacle and every change, everywhere, at once (antnav's behaviour before
    /// sensing; the default).
    #[default]
    Global,
    /// The map it was given plus what its sensor has seen.
    Sensed,
}

/// A planar range sensor (a lidar): `beams` rays over `fov_deg` centred on the heading, out
/// to `range`, `rate_hz` scans a second (`[robot.sensor]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensorSpec {
    /// Longest range, world units.
    pub range: f64,
    /// Field of view, degrees, centred on the robot's heading.
    pub fov_deg: f64,
    /// Rays per scan.
    pub beams: usize,
    /// Scans per second.
    pub rate_hz: f64,
    /// What the robot plans on.
    pub knowledge: Knowledge,
}

impl SensorSpec {
    /// The directions of one scan's beams for a robot heading `heading` (radians): evenly
    /// over the field of view, both ends included (a full circle without repeating its end).
    pub fn directions(&self, heading: f64) -> impl Iterator<Item = Vec2> + '_ {
        let fov = self.fov_deg.to_radians();
        let n = self.beams.max(1);
        let full = self.fov_deg >= 359.999;
        let step = if n == 1 {
            0.0
        } else if full {
            fov / n as f64
        } else {
            fov / (n - 1) as f64
        };
        let first = if n == 1 { 0.0 } else { -fov / 2.0 };
        (0..n).map(move |k| {
            let a = heading + first + step * k as f64;
            Vec2::new(a.cos(), a.sin())
        })
    }
}

/// How a mover follows its waypoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MoverMode {
    /// To the last waypoint, then stand there.
    Once,
    /// Round and round: after the last waypoint, back to the first and on.
    Loop,
    /// To the last waypoint and back, again and again.
    BackAndForth,
}

/// How a mover moves.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Along `points` at `speed` (world units per second), its reference point starting at
    /// the first.
    Waypoints {
        /// The waypoints, world coordinates.
        points: Vec<Vec2>,
        /// Speed along them, world units per second.
        speed: f64,
        /// What happens at the last one.
        mode: MoverMode,
    },
    /// A constant velocity, world units per second (it leaves the world eventually).
    Velocity(Vec2),
    /// Given times for the waypoints: linear in between, still before the first and after
    /// the last.
    Timed {
        /// The waypoints, world coordinates.
        points: Vec<Vec2>,
        /// When the reference point is at each waypoint, seconds, increasing.
        times: Vec<f64>,
    },
}

/// A moving obstacle (`[[movers]]`): a shape, and how it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct MoverSpec {
    /// The name collisions and reports know it by.
    pub name: Option<String>,
    /// Its shape at time 0.
    pub shape: Shape,
    /// How it moves.
    pub motion: Motion,
}

impl MoverSpec {
    /// How far the shape has moved from where it is at time 0, and its velocity, at `t`.
    pub fn offset_at(&self, t: f64) -> (Vec2, Vec2) {
        match &self.motion {
            Motion::Velocity(v) => (*v * t, *v),
            Motion::Waypoints {
                points,
                speed,
                mode,
            } => {
                let (p, v) = along(points, *speed, *mode, t);
                (p - points[0], v)
            }
            Motion::Timed { points, times } => {
                let (p, v) = timed(points, times, t);
                (p - points[0], v)
            }
        }
    }
}

/// At most this many corners of a mover's motion are honoured within one step; beyond
/// them (a mover circling a tiny loop many times a step) the step is cut evenly into this
/// many pieces instead.
pub(crate) const MAX_CORNERS_PER_STEP: usize = 64;

impl MoverSpec {
    /// The times strictly between `t0` and `t1` at which the mover's velocity changes (it
    /// reaches a waypoint, turns back, stops, jumps): between two of them it moves in a
    /// straight line at a constant speed, so a swept test over each piece is exact. At most
    /// `MAX_CORNERS_PER_STEP`; a mover that turns more often within the step (a tiny loop
    /// at a huge speed) gets an even cut into that many pieces instead.
    pub fn corner_times(&self, t0: f64, t1: f64) -> Vec<f64> {
        let mut out = Vec::new();
        if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
            return out;
        }
        let even = |n: usize| -> Vec<f64> {
            (1..n)
                .map(|i| t0 + (t1 - t0) * i as f64 / n as f64)
                .collect()
        };
        let inside = |x: f64| x > t0 && x < t1;
        match &self.motion {
            Motion::Velocity(_) => {}
            Motion::Timed { times, .. } => {
                // Sorted (the file checks it): the ones inside by binary search.
                let lo = times.partition_point(|&x| x <= t0);
                let hi = times.partition_point(|&x| x < t1);
                out.extend(times[lo..hi.max(lo)].iter().copied());
            }
            Motion::Waypoints {
                points,
                speed,
                mode,
            } => {
                // The arc length at each waypoint (and back at the first, for a loop).
                let closing = (*mode == MoverMode::Loop && points.len() > 1).then(|| points[0]);
                let mut arc = vec![0.0];
                for w in points.windows(2) {
                    arc.push(arc.last().unwrap() + w[0].distance(w[1]));
                }
                if let Some(first) = closing {
                    arc.push(arc.last().unwrap() + points[points.len() - 1].distance(first));
                }
                let total = *arc.last().unwrap();
                if !(total > 0.0 && *speed > 0.0 && speed.is_finite()) {
                    return out;
                }
                // The corners of one period, in time, sorted.
                let (period, marks): (f64, Vec<f64>) = match mode {
                    MoverMode::Once => (f64::INFINITY, arc.iter().map(|a| a / speed).collect()),
                    MoverMode::Loop => (total / speed, arc.iter().map(|a| a / speed).collect()),
                    MoverMode::BackAndForth => {
                        let mut m: Vec<f64> = arc.iter().map(|a| a / speed).collect();
                        m.extend(arc.iter().rev().map(|a| (2.0 * total - a) / speed));
                        (2.0 * total / speed, m)
                    }
                };
                if !period.is_finite() {
                    out.extend(marks.into_iter().filter(|&m| inside(m)));
                } else {
                    // The periods the step overlaps, counted in integers; more than a
                    // handful (or a period under f64's reach of t) is a tiny loop.
                    let (first, last) = ((t0 / period).floor(), (t1 / period).floor());
                    if !(first.is_finite() && last.is_finite())
                        || last - first > MAX_CORNERS_PER_STEP as f64
                        || first >= 2f64.powi(52)
                    {
                        return even(MAX_CORNERS_PER_STEP);
                    }
                    for k in 0..=(last - first) as u64 {
                        let base = (first + k as f64) * period;
                        let lo = marks.partition_point(|&m| base + m <= t0);
                        for &m in &marks[lo..] {
                            let x = base + m;
                            if x >= t1 {
                                break;
                            }
                            out.push(x);
                            if out.len() > MAX_CORNERS_PER_STEP {
                                return even(MAX_CORNERS_PER_STEP);
                            }
                        }
                    }
                }
            }
        }
        out.retain(|&x| inside(x));
        out.sort_by(f64::total_cmp);
        out.dedup();
        if out.len() > MAX_CORNERS_PER_STEP {
            return even(MAX_CORNERS_PER_STEP);
        }
        out
    }

    /// The fastest the mover ever moves, world units per second (infinite where a `times`
    /// entry repeats: a jump): how far it can get in a step, without tracing its corners.
    pub fn top_speed(&self) -> f64 {
        match &self.motion {
            Motion::Velocity(v) => v.length(),
            Motion::Waypoints { speed, .. } => *speed,
            Motion::Timed { points, times } => points
                .windows(2)
                .zip(times.windows(2))
                .map(|(p, t)| {
                    let d = p[0].distance(p[1]);
                    if d == 0.0 { 0.0 } else { d / (t[1] - t[0]) }
                })
                .fold(0.0, f64::max),
        }
    }

    /// Where the mover's offset is at `a` and at `b`, two times between which it moves in a
    /// straight line at a constant speed (no corner strictly between them): taken from its
    /// position and velocity at the middle, so that a jump at `a` or `b` (a `times` entry
    /// repeated) is not swept through as if the mover slid along it.
    pub fn piece_offsets(&self, a: f64, b: f64) -> (Vec2, Vec2) {
        let mid = 0.5 * (a + b);
        let (m, v) = self.offset_at(mid);
        (m + v * (a - mid), m + v * (b - mid))
    }
}

/// The point `speed x t` along the polyline (closed for `Loop`, mirrored for
/// `BackAndForth`), and its velocity.
fn along(points: &[Vec2], speed: f64, mode: MoverMode, t: f64) -> (Vec2, Vec2) {
    let mut pts: Vec<Vec2> = points.to_vec();
    if mode == MoverMode::Loop && pts.len() > 1 {
        pts.push(pts[0]);
    }
    let seg: Vec<f64> = pts.windows(2).map(|w| w[0].distance(w[1])).collect();
    let total: f64 = seg.iter().sum();
    if pts.len() < 2 || total <= 0.0 || speed <= 0.0 {
        return (pts[0], Vec2::ZERO);
    }
    let s = speed * t.max(0.0);
    let total64 = total;
    let (mut d, backwards) = match mode {
        MoverMode::Once => {
            if s >= total64 {
                return (*pts.last().unwrap_or(&pts[0]), Vec2::ZERO);
            }
            (s, false)
        }
        MoverMode::Loop => ((s % total64), false),
        MoverMode::BackAndForth => {
            let r = s % (2.0 * total64);
            if r <= total64 {
                (r, false)
            } else {
                ((2.0 * total64 - r), true)
            }
        }
    };
    for (k, len) in seg.iter().enumerate() {
        if d <= *len || k + 1 == seg.len() {
            let dir = if *len > 0.0 {
                (pts[k + 1] - pts[k]) / *len
            } else {
                Vec2::ZERO
            };
            let p = pts[k] + dir * d.min(*len);
            let v = if backwards { -dir * speed } else { dir * speed };
            return (p, v);
        }
        d -= len;
    }
    (pts[0], Vec2::ZERO)
}

fn timed(points: &[Vec2], times: &[f64], t: f64) -> (Vec2, Vec2) {
    if t <= times[0] {
        return (points[0], Vec2::ZERO);
    }
    for k in 0..points.len() - 1 {
        if t <= times[k + 1] {
            let dt = times[k + 1] - times[k];
            let f = if dt > 0.0 { (t - times[k]) / dt } else { 1.0 };
            let v = if dt > 0.0 {
                (points[k + 1] - points[k]) / dt
            } else {
                Vec2::ZERO
            };
            return (points[k] + (points[k + 1] - points[k]) * f, v);
        }
    }
    (*points.last().unwrap_or(&points[0]), Vec2::ZERO)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mover(points: Vec<Vec2>, mode: MoverMode) -> MoverSpec {
        MoverSpec {
            name: None,
            shape: Shape::Circle {
                center: points[0],
                radius: 1.0,
            },
            motion: Motion::Waypoints {
                points,
                speed: 2.0,
                mode,
            },
        }
    }

    #[test]
    fn movers_follow_their_waypoints_in_each_mode() {
        let pts = vec![Vec2::ZERO, Vec2::new(10.0, 0.0), Vec2::new(10.0, 10.0)];
        let once = mover(pts.clone(), MoverMode::Once);
        assert_eq!(once.offset_at(2.5).0, Vec2::new(5.0, 0.0));
        assert_eq!(once.offset_at(7.5).0, Vec2::new(10.0, 5.0));
        assert_eq!(once.offset_at(100.0), (Vec2::new(10.0, 10.0), Vec2::ZERO));
        let back = mover(pts.clone(), MoverMode::BackAndForth);
        // 20 out, then 5 back: at (10, 5) heading down.
        let (p, v) = back.offset_at(12.5);
        assert!((p - Vec2::new(10.0, 5.0)).length() < 1e-4, "{p}");
        assert!((v - Vec2::new(0.0, -2.0)).length() < 1e-4, "{v}");
        let lp = mover(pts, MoverMode::Loop);
        // Perimeter 20 + 14.14: after 30 units it is on the closing diagonal.
        let (p, _) = lp.offset_at(15.0);
        assert!((p.x - p.y).abs() < 1e-3 && p.x < 10.0, "{p}");
    }

    #[test]
    fn a_full_circle_scan_does_not_repeat_its_first_beam() {
        let s = SensorSpec {
            range: 10.0,
            fov_deg: 360.0,
            beams: 4,
            rate_hz: 10.0,
            knowledge: Knowledge::Sensed,
        };
        let d: Vec<Vec2> = s.directions(0.0).collect();
        assert_eq!(d.len(), 4);
        assert!((d[0] - Vec2::new(-1.0, 0.0)).length() < 1e-5, "{:?}", d);
        assert!((d[2] - Vec2::new(1.0, 0.0)).length() < 1e-5, "{:?}", d);
        let half = SensorSpec {
            fov_deg: 180.0,
            beams: 3,
            ..s
        };
        let d: Vec<Vec2> = half.directions(0.0).collect();
        assert!((d[0] - Vec2::new(0.0, -1.0)).length() < 1e-5);
        assert!((d[2] - Vec2::new(0.0, 1.0)).length() < 1e-5);
    }

    fn with_motion(motion: Motion) -> MoverSpec {
        MoverSpec {
            name: None,
            shape: Shape::Circle {
                center: Vec2::ZERO,
                radius: 0.5,
            },
            motion,
        }
    }

    fn way(points: &[(f64, f64)], speed: f64, mode: MoverMode) -> MoverSpec {
        with_motion(Motion::Waypoints {
            points: points.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
            speed,
            mode,
        })
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
    }

    #[test]
    fn corner_times_are_where_the_motion_turns() {
        let v = with_motion(Motion::Velocity(Vec2::new(3.0, 0.0)));
        assert!(v.corner_times(0.0, 100.0).is_empty());
        let once = way(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], 1.0, MoverMode::Once);
        assert!(close(&once.corner_times(0.5, 2.5), &[1.0, 2.0]));
        assert!(once.corner_times(2.5, 9.0).is_empty());
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let lp = way(&square, 1.0, MoverMode::Loop);
        assert!(close(&lp.corner_times(3.5, 6.5), &[4.0, 5.0, 6.0]));
        let bf = way(&[(0.0, 0.0), (2.0, 0.0)], 1.0, MoverMode::BackAndForth);
        assert!(close(&bf.corner_times(1.0, 9.0), &[2.0, 4.0, 6.0, 8.0]));
        let timed = with_motion(Motion::Timed {
            points: vec![Vec2::ZERO, Vec2::X, Vec2::Y],
            times: vec![0.0, 2.0, 3.0],
        });
        assert!(close(&timed.corner_times(1.0, 2.5), &[2.0]));
        assert!(close(&timed.corner_times(-1.0, 9.0), &[0.0, 2.0, 3.0]));
    }

    #[test]
    fn a_loop_of_many_waypoints_keeps_its_real_corners_in_a_short_step() {
        // 100 corners a lap; a step of 0.15 s at 1 unit/s holds at most two of them.
        let ring: Vec<(f64, f64)> = (0..100)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 100.0;
                (10.0 * a.cos(), 10.0 * a.sin())
            })
            .collect();
        let m = way(&ring, 1.0, MoverMode::Loop);
        let side = 2.0 * 10.0 * (std::f64::consts::PI / 100.0).sin();
        let c = m.corner_times(100.0 * side + 0.5 * side, 100.0 * side + 0.5 * side + 0.15);
        assert!(c.len() <= 1, "{c:?}");
        let c = m.corner_times(3.0 * side - 0.05, 3.0 * side + 0.1);
        assert!(close(&c, &[3.0 * side]), "{c:?}");
    }

    #[test]
    fn a_tiny_fast_loop_is_cut_evenly_and_does_not_hang() {
        let m = way(&[(0.0, 0.0), (1e-10, 0.0)], 1e300, MoverMode::Loop);
        for (a, b) in [(0.0, 1.0), (1.0, 2.0), (1e9, 1e9 + 1.0)] {
            let c = m.corner_times(a, b);
            assert!(c.len() < MAX_CORNERS_PER_STEP, "{}", c.len());
        }
        let nan = way(&[(0.0, 0.0), (1.0, 0.0)], 1.0, MoverMode::Loop);
        assert!(nan.corner_times(f64::NAN, 1.0).is_empty());
    }

    #[test]
    fn top_speed_bounds_every_motion() {
        assert_eq!(
            with_motion(Motion::Velocity(Vec2::new(3.0, 4.0))).top_speed(),
            5.0
        );
        assert_eq!(
            way(&[(0.0, 0.0), (1.0, 0.0)], 2.5, MoverMode::Loop).top_speed(),
            2.5
        );
        let timed = |times: Vec<f64>| {
            with_motion(Motion::Timed {
                points: vec![Vec2::ZERO, Vec2::new(4.0, 0.0), Vec2::new(4.0, 1.0)],
                times,
            })
        };
        assert_eq!(timed(vec![0.0, 1.0, 3.0]).top_speed(), 4.0);
        // A jump has no bound: the culling must not skip such a mover.
        assert!(timed(vec![0.0, 1.0, 1.0]).top_speed().is_infinite());
    }

    #[test]
    fn a_jump_is_not_swept_as_a_slide() {
        // At t = 5 the mover jumps from B to C: the piece after it starts at C.
        let (a, b, c, d) = (
            Vec2::ZERO,
            Vec2::new(1.0, 0.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(6.0, 5.0),
        );
        let m = with_motion(Motion::Timed {
            points: vec![a, b, c, d],
            times: vec![0.0, 5.0, 5.0, 10.0],
        });
        assert!(close(&m.corner_times(4.0, 6.0), &[5.0]));
        let (p, q) = m.piece_offsets(5.0, 6.0);
        assert!((p - (c - a)).length() < 1e-12, "{p:?}");
        assert!((q - (c + (d - c) * 0.2 - a)).length() < 1e-12, "{q:?}");
        let (p, q) = m.piece_offsets(4.0, 5.0);
        assert!(
            (p - (b * 0.8)).length() < 1e-12 && (q - b).length() < 1e-12,
            "{p:?} {q:?}"
        );
    }
}
