//! Exact checks of a footprint's motion (issue #35): translation and rotation together,
//! never sampling alone.
//!
//! A [`Move`] takes the robot from one [`Pose`] to the next, position and heading linear in
//! time (a straight drive, a turn in place, or both at once as a path with its own headings
//! may ask). Two checks, both exact:
//! - **at a fixed heading** the region a convex piece sweeps is the convex hull of the piece
//!   at the two ends, so one distance query per piece and nearby collider answers "does it
//!   come within the margin"; parry's linear shape cast gives the first contact;
//! - **where the heading changes**, conservative advancement: no point of the footprint moves
//!   faster than `|Δp| + R |Δθ|` (R the circumscribed radius), so the distance to a collider
//!   cannot fall by more than that per unit of time; the next time tried is the current one
//!   plus the distance left over the margin divided by that speed. A collider is never
//!   stepped over; a contact is found to within the world's tolerance
//!   ([`World::tolerance`]), the exactness contract of every other check.
//!
//! The border is measured from the world's box (as [`World::border_distance`]): the nearest
//! point of a polygon to a side is a corner, so the corners' distances are the footprint's.

use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::parry::query::{self, ShapeCastOptions};
use rapier2d::prelude::ColliderHandle;

use super::{BORDER_TAG, Footprint, World};
use crate::math::{Pose2, Vec2};

/// Most distance evaluations one conservative advancement makes before it calls the move a
/// contact (a graze closer than the tolerance over a long turn); reported as such.
pub const MAX_ADVANCE_STEPS: usize = 100_000;

/// Where the robot is and which way it faces: x, y and yaw (radians, counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The point the path describes (the footprint's origin), world coordinates.
    pub at: Vec2,
    /// Heading, radians.
    pub yaw: f64,
}

impl Pose {
    /// The pose at `at` facing `yaw`.
    pub fn new(at: Vec2, yaw: f64) -> Self {
        Pose { at, yaw }
    }

    /// As rapier's pose.
    pub fn to_pose2(self) -> Pose2 {
        Pose2::new(self.at, self.yaw)
    }

    /// `[x, y, yaw]`, as reports write it.
    pub fn to_triple(self) -> [f64; 3] {
        [self.at.x, self.at.y, self.yaw]
    }
}

/// One motion between two poses, position and heading linear in time `t` in [0, 1]. The
/// turn is `to.yaw - from.yaw` as given: callers that want the shorter way round give it so
/// ([`moves_of`] does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    /// Where it starts.
    pub from: Pose,
    /// Where it ends.
    pub to: Pose,
}

impl Move {
    /// The pose at time `t`.
    pub fn at(&self, t: f64) -> Pose {
        Pose {
            at: self.from.at + (self.to.at - self.from.at) * t,
            yaw: self.from.yaw + (self.to.yaw - self.from.yaw) * t,
        }
    }

    /// Whether the heading changes along it.
    pub fn turns(&self) -> bool {
        self.to.yaw != self.from.yaw
    }

    /// The fastest any point of `fp` moves, world units per unit of `t`.
    fn speed_bound(&self, fp: &Footprint) -> f64 {
        self.from.at.distance(self.to.at)
            + fp.circumscribed_radius() * (self.to.yaw - self.from.yaw).abs()
    }
}

/// A car's move (issue #36): the pose's point drives `length` along a circle of signed
/// `curvature` (counter-clockwise positive; 0 a straight line), facing along it; a negative
/// `length` drives it backwards (the heading still the car's, opposite to the travel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Where it starts.
    pub from: Pose,
    /// 1 / radius, signed: > 0 turns left (counter-clockwise) when driving forwards.
    pub curvature: f64,
    /// Arc length, signed: < 0 in reverse.
    pub length: f64,
}

impl Arc {
    /// The pose after driving `s` (signed, as `length`) along it. The chord form
    /// (`2 sin(κs/2) / κ` along the mean heading) stays exact as κ goes to 0.
    pub fn at_distance(&self, s: f64) -> Pose {
        let half = 0.5 * self.curvature * s;
        let sinc = if half.abs() < 1e-4 {
            1.0 - half * half / 6.0
        } else {
            half.sin() / half
        };
        let chord = s * sinc;
        let dir = self.from.yaw + half;
        Pose {
            at: self.from.at + Vec2::new(dir.cos(), dir.sin()) * chord,
            yaw: self.from.yaw + 2.0 * half,
        }
    }

    /// The pose at time `t` in [0, 1].
    pub fn at(&self, t: f64) -> Pose {
        self.at_distance(t * self.length)
    }

    /// Where it ends.
    pub fn end(&self) -> Pose {
        self.at_distance(self.length)
    }

    /// Whether it drives backwards.
    pub fn reverse(&self) -> bool {
        self.length < 0.0
    }

    /// The fastest any point within `reach` of the pose's point moves, per unit of t: the
    /// point's speed plus the turn rate times `reach`.
    pub fn speed_bound(&self, reach: f64) -> f64 {
        self.length.abs() * (1.0 + self.curvature.abs() * reach)
    }

    /// How far the chords between samples `step` apart stray from it at most: the sagitta
    /// `R (1 - cos(step / 2R))` (0 on a straight line).
    pub fn sagitta(&self, step: f64) -> f64 {
        let k = self.curvature.abs();
        if k == 0.0 {
            return 0.0;
        }
        let a = (0.5 * step * k).min(std::f64::consts::PI);
        (1.0 - a.cos()) / k
    }
}

/// What drives along an [`Arc`]: a disc of a radius, or a footprint.
#[derive(Debug, Clone, Copy)]
pub enum Body<'a> {
    /// A round robot of this radius (0: a point).
    Disc(f64),
    /// A robot with an outline.
    Footprint(&'a Footprint),
}

impl Body<'_> {
    /// The disc round it.
    pub fn reach(&self) -> f64 {
        match self {
            Body::Disc(r) => *r,
            Body::Footprint(fp) => fp.circumscribed_radius(),
        }
    }
}

/// The heading rule for a path without headings (issue #35, said in reports): the robot
/// faces along each segment and turns in place at the corners, the shorter way round; a
/// corner where it turns appears once per heading. `start_yaw`, when given, is a turn in
/// place at the first point before the first segment; repeated points are skipped.
pub fn poses_of(points: &[Vec2], start_yaw: Option<f64>) -> Vec<Pose> {
    let mut out: Vec<Pose> = Vec::with_capacity(2 * points.len());
    let mut yaw: Option<f64> = start_yaw;
    if let (Some(y), Some(&p)) = (yaw, points.first()) {
        out.push(Pose::new(p, y));
    }
    for w in points.windows(2) {
        let d = w[1] - w[0];
        if d.length_squared() <= 1e-24 * (1.0 + w[0].length_squared()) {
            continue;
        }
        let along = d.y.atan2(d.x);
        let along = match yaw {
            // Unwrapped to the shorter turn from the heading before.
            Some(y) => y + wrap(along - y),
            None => along,
        };
        if yaw != Some(along) {
            out.push(Pose::new(w[0], along));
        }
        out.push(Pose::new(w[1], along));
        yaw = Some(along);
    }
    if out.is_empty()
        && let Some(&p) = points.first()
    {
        out.push(Pose::new(p, start_yaw.unwrap_or(0.0)));
    }
    out
}

/// One move of a path driven by the heading rule ([`poses_of`]), and where in the path it
/// is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathMove {
    /// The segment it drives along, or the point it turns at (`turning`).
    pub index: usize,
    /// Whether it turns in place at point `index`.
    pub turning: bool,
    /// The motion.
    pub motion: Move,
}

impl PathMove {
    /// "on segment 3" or "turning in place at point 3".
    pub fn place(&self) -> String {
        place(self.index, self.turning)
    }
}

/// Where on a path a move is, as every report says it: "on segment 3", or "turning in place
/// at point 3".
pub fn place(index: usize, turning: bool) -> String {
    if turning {
        format!("turning in place at point {index}")
    } else {
        format!("on segment {index}")
    }
}

/// The moves of the heading rule along `points`: a turn in place (the shorter way) at each
/// corner, then the drive along the segment; repeated points skipped. Empty for a path of
/// fewer than two distinct points.
pub fn rule_moves(points: &[Vec2]) -> Vec<PathMove> {
    let mut out = Vec::new();
    let mut yaw: Option<f64> = None;
    for i in 0..points.len().saturating_sub(1) {
        let (a, b) = (points[i], points[i + 1]);
        let d = b - a;
        if d.length_squared() <= 1e-24 * (1.0 + a.length_squared()) {
            continue;
        }
        let along = d.y.atan2(d.x);
        if let Some(y) = yaw {
            let turn = wrap(along - y);
            if turn != 0.0 {
                out.push(PathMove {
                    index: i,
                    turning: true,
                    motion: Move {
                        from: Pose::new(a, y),
                        to: Pose::new(a, y + turn),
                    },
                });
            }
        }
        out.push(PathMove {
            index: i,
            turning: false,
            motion: Move {
                from: Pose::new(a, along),
                to: Pose::new(b, along),
            },
        });
        yaw = Some(along);
    }
    out
}

/// `a` wrapped into (-pi, pi].
pub fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI { r - t } else { r }
}

/// The moves between successive poses, each turning the shorter way round.
pub fn moves_of(poses: &[Pose]) -> Vec<Move> {
    if let [p] = poses {
        return vec![Move { from: *p, to: *p }];
    }
    poses
        .windows(2)
        .map(|w| Move {
            from: w[0],
            to: Pose::new(w[1].at, w[0].yaw + wrap(w[1].yaw - w[0].yaw)),
        })
        .collect()
}

/// A collider the footprint comes within the margin of along a move.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveHit {
    /// The collider; `None` for the world's border.
    pub collider: Option<ColliderHandle>,
    /// Time of the first contact along the move, in [0, 1].
    pub t: f64,
    /// The robot's pose then.
    pub pose: Pose,
    /// The point of the obstacle touched first.
    pub point: Vec2,
    /// How far the footprint reaches inside the margin: margin minus the distance at the
    /// deepest pose checked (exact for moves at a fixed heading; for turns the deepest of the
    /// first contact, the move's end and its middle).
    pub depth: f64,
}

/// The footprint's distance to the collider `h` at `pose` (0 when they overlap).
fn distance_at(world: &World, fp: &Footprint, pose: Pose, h: ColliderHandle) -> f64 {
    let co = &world.physics.colliders[h];
    let p = pose.to_pose2();
    fp.shapes()
        .iter()
        .map(|s| {
            query::distance(&p, s.as_ref(), co.position(), co.shape()).map_or(0.0, |d| d.distance)
        })
        .fold(f64::MAX, f64::min)
}

/// The regions a move at a fixed heading sweeps, in world coordinates: for each convex piece
/// of the footprint, the convex hull of its two ends (a convex set translated along a segment
/// sweeps exactly that hull), cut as the footprint's own pieces are ([`super::part_shapes`]).
fn swept_shapes(fp: &Footprint, m: &Move) -> Vec<rapier2d::parry::shape::SharedShape> {
    let (a, b) = (m.from.to_pose2(), m.to.to_pose2());
    fp.pieces()
        .iter()
        .flat_map(|piece| {
            let pts: Vec<Vec2> = piece.iter().flat_map(|&v| [a * v, b * v]).collect();
            super::part_shapes(&rapier2d::parry::transformation::convex_hull(&pts))
        })
        .collect()
}

/// The footprint's distance to the border at `pose` (negative when a corner is outside).
fn border_at(world: &World, fp: &Footprint, pose: Pose) -> f64 {
    let p = pose.to_pose2();
    fp.outline()
        .iter()
        .map(|&v| world.border_distance(p * v))
        .fold(f64::MAX, f64::min)
}

impl World {
    /// Every collider (and the border) that `fp` comes within `margin` of along `m`, with
    /// the first contact and the depth: exact (see the module docs), so an empty answer
    /// means the footprint keeps more than `margin` minus [`World::tolerance`] from
    /// everything at every instant of the move.
    pub fn footprint_hits(&self, fp: &Footprint, m: &Move, margin: f64) -> Vec<MoveHit> {
        let mut out = Vec::new();
        let eps = self.tolerance();
        for h in self.candidates(fp, m, margin) {
            let hit = if m.turns() {
                self.turning_hit(fp, m, margin, eps, h)
            } else {
                self.straight_hit(fp, m, margin, h)
            };
            out.extend(hit);
        }
        // The border: every corner's distance to the box.
        let f = |t: f64| border_at(self, fp, m.at(t));
        let first = if m.turns() {
            advance(&f, m.speed_bound(fp), margin, eps)
        } else {
            // At a fixed heading each corner's distance to a side is linear in t.
            linear_first(self, fp, m, margin)
        };
        if let Some(t) = first {
            let pose = m.at(t);
            let depth = [t, 0.5 * (t + 1.0), 1.0]
                .iter()
                .map(|&s| margin - f(s))
                .fold(f64::MIN, f64::max);
            out.push(MoveHit {
                collider: None,
                t,
                pose,
                point: self.nearest_border_point(fp, pose),
                depth: depth.max(0.0),
            });
        }
        out
    }

    /// Whether `fp` keeps more than `margin` from every collider and the border along `m`:
    /// [`World::footprint_hits`] is empty, answered with the first contact found (and with
    /// one distance query where the disc round the footprint is clear).
    pub fn footprint_clear(&self, fp: &Footprint, m: &Move, margin: f64) -> bool {
        let r = fp.circumscribed_radius();
        let eps = self.tolerance();
        let line = if m.from.at == m.to.at {
            self.clearance(m.from.at)
        } else {
            self.segment_clearance(m.from.at, m.to.at)
        };
        if line > r + margin + eps {
            return true;
        }
        // The disc inside the footprint (about the origin, which moves along the segment)
        // is part of it at every heading: where that disc comes within the margin, so does
        // the footprint. Free: `line` is the segment's clearance already.
        let inner = fp.inscribed_radius();
        if inner > 0.0 && line < inner + margin {
            return false;
        }
        let f = |t: f64| border_at(self, fp, m.at(t));
        let border = if m.turns() {
            advance(&f, m.speed_bound(fp), margin, eps)
        } else {
            linear_first(self, fp, m, margin)
        };
        if border.is_some() {
            return false;
        }
        let cand = self.candidates(fp, m, margin);
        if m.turns() {
            return cand.into_iter().all(|h| {
                let f = |t: f64| distance_at(self, fp, m.at(t), h);
                advance(&f, m.speed_bound(fp), margin, eps).is_none()
            });
        }
        let swept = if cand.is_empty() {
            Vec::new()
        } else {
            swept_shapes(fp, m)
        };
        cand.into_iter().all(|h| {
            let co = &self.physics.colliders[h];
            swept.iter().all(|s| {
                query::distance(&Pose2::IDENTITY, s.as_ref(), co.position(), co.shape())
                    .is_ok_and(|d| d.distance > margin)
            })
        })
    }

    /// The body's distance to the nearest collider or the border at `pose` (0 when it
    /// touches one; a disc's from its centre less its radius).
    pub fn body_distance(&self, body: Body, pose: Pose) -> f64 {
        match body {
            Body::Disc(r) => {
                (self.clearance(pose.at).min(self.border_distance(pose.at)) - r).max(0.0)
            }
            Body::Footprint(fp) => self.footprint_distance(fp, pose),
        }
    }

    /// Whether `body` keeps more than `margin` from every collider and the border along
    /// `arc` (issue #36): conservative advancement on the distance, which no point of the
    /// body within its disc changes faster than [`Arc::speed_bound`]; a contact is found to
    /// within [`World::tolerance`], as every other exact check.
    pub fn arc_clear(&self, body: Body, arc: &Arc, margin: f64) -> bool {
        self.arc_clear_within(body, arc, margin, MAX_ADVANCE_STEPS)
    }

    /// [`World::arc_clear`] settled within `steps` distance evaluations: an arc that grazes
    /// the margin for so long that they do not settle it counts as not clear (never a miss;
    /// a planner trying many curves gives up on a graze sooner).
    pub fn arc_clear_within(&self, body: Body, arc: &Arc, margin: f64, steps: usize) -> bool {
        let f = |t: f64| self.body_distance(body, arc.at(t));
        let lip = arc.speed_bound(body.reach());
        advance_within(&f, lip, margin, self.tolerance(), steps).is_none()
    }

    /// The smallest distance from `body` to any collider or the border along `arc`, and the
    /// time it occurs: within [`World::tolerance`], never above the truth.
    pub fn arc_clearance(&self, body: Body, arc: &Arc) -> (f64, f64) {
        self.arc_clearance_within(body, arc, self.tolerance())
    }

    /// [`World::arc_clearance`] within `eps` (never above the truth): a report's figure
    /// asks for less than the checks' tolerance, at a fraction of the evaluations.
    pub fn arc_clearance_within(&self, body: Body, arc: &Arc, eps: f64) -> (f64, f64) {
        let f = |t: f64| self.body_distance(body, arc.at(t));
        let (d, t) = lipschitz_min(&f, arc.speed_bound(body.reach()), eps);
        (d.max(0.0), t)
    }

    /// Whether `fp` moving along `m` comes within `margin` of `shape` placed at `pose` (a
    /// mover's collider, or a point the sensor saw as a tiny ball): the same exact checks as
    /// [`World::footprint_hits`], against one shape outside the world's colliders. The
    /// collision monitor's stopping region is the footprint swept along the path ahead.
    pub fn footprint_meets(
        &self,
        fp: &Footprint,
        m: &Move,
        margin: f64,
        (shape, pose): (&dyn rapier2d::parry::shape::Shape, &Pose2),
    ) -> bool {
        let dist = |s: &dyn rapier2d::parry::shape::Shape, at: &Pose2| {
            query::distance(at, s, pose, shape).map_or(0.0, |d| d.distance)
        };
        if m.turns() {
            let f = |t: f64| {
                let p = m.at(t).to_pose2();
                fp.shapes()
                    .iter()
                    .map(|s| dist(s.as_ref(), &p))
                    .fold(f64::MAX, f64::min)
            };
            return advance(&f, m.speed_bound(fp), margin, self.tolerance()).is_some();
        }
        swept_shapes(fp, m)
            .iter()
            .any(|s| dist(s.as_ref(), &Pose2::IDENTITY) <= margin)
    }

    /// The smallest distance from `fp` to any collider or the border along `m`, and the time
    /// it occurs: exact at a fixed heading; within [`World::tolerance`] where it turns.
    pub fn footprint_clearance(&self, fp: &Footprint, m: &Move) -> (f64, f64) {
        self.footprint_clearance_within(fp, m, self.tolerance())
    }

    /// [`World::footprint_clearance`] where the heading changes within `eps` (never above the
    /// truth): a run's many small steps ask for less than the exactness tolerance.
    pub fn footprint_clearance_within(&self, fp: &Footprint, m: &Move, eps: f64) -> (f64, f64) {
        let (d0, d1) = (
            self.footprint_distance(fp, m.from),
            self.footprint_distance(fp, m.to),
        );
        let mut best = if d0 <= d1 { (d0, 0.0) } else { (d1, 1.0) };
        // Only colliders within the ends' clearance of the region swept can be nearer.
        let cand = self.candidates(fp, m, best.0);
        if !m.turns() {
            // Exact: the swept hulls' distances; the border's least is at an end.
            let swept = if cand.is_empty() {
                Vec::new()
            } else {
                swept_shapes(fp, m)
            };
            for &h in &cand {
                let co = &self.physics.colliders[h];
                for s in &swept {
                    let d =
                        query::distance(&Pose2::IDENTITY, s.as_ref(), co.position(), co.shape())
                            .map_or(0.0, |d| d.distance);
                    if d < best.0 {
                        // Where along the move: the piece's own nearest pose.
                        best = (d, self.nearest_time(fp, m, h));
                    }
                }
            }
            return (best.0.max(0.0), best.1);
        }
        // A collider can come nearer than the ends' least only if it starts within the
        // motion's bound of it: the rest cost one distance each, not the search's many.
        let lip = m.speed_bound(fp);
        let cand: Vec<ColliderHandle> = cand
            .into_iter()
            .filter(|&h| distance_at(self, fp, m.from, h) - lip < best.0)
            .collect();
        let border = border_at(self, fp, m.from) - lip < best.0;
        if cand.is_empty() && !border {
            return (best.0.max(0.0), best.1);
        }
        let f = |t: f64| {
            let pose = m.at(t);
            let b = if border {
                border_at(self, fp, pose)
            } else {
                f64::MAX
            };
            cand.iter()
                .map(|&h| distance_at(self, fp, pose, h))
                .fold(b, f64::min)
        };
        let (d, t) = lipschitz_min(&f, lip, eps);
        if d < best.0 {
            best = (d, t);
        }
        (best.0.max(0.0), best.1)
    }

    /// At a fixed heading, the time along `m` the footprint is nearest `h` (the distance is
    /// convex in time for convex pieces: golden-section search on each piece's, to 1e-12).
    fn nearest_time(&self, fp: &Footprint, m: &Move, h: ColliderHandle) -> f64 {
        let f = |t: f64| distance_at(self, fp, m.at(t), h);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if f(x1) <= f(x2) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        0.5 * (lo + hi)
    }

    /// The footprint's distance to the nearest collider or the border at `pose` (0 when it
    /// touches one).
    pub fn footprint_distance(&self, fp: &Footprint, pose: Pose) -> f64 {
        let r = fp.circumscribed_radius();
        let bound = self.clearance(pose.at).max(0.0) + r;
        let aabb = Aabb::new(pose.at, pose.at).loosened(bound + 1e-9);
        self.query()
            .intersect_aabb_conservative(aabb)
            .filter(|(_, co)| co.user_data != BORDER_TAG)
            .map(|(h, _)| distance_at(self, fp, pose, h))
            .fold(border_at(self, fp, pose), f64::min)
            .max(0.0)
    }

    /// Colliders (border slabs apart) whose boxes come within `margin` of the region the
    /// footprint can reach along `m`.
    fn candidates(&self, fp: &Footprint, m: &Move, margin: f64) -> Vec<ColliderHandle> {
        let reach = if m.turns() {
            let r = fp.circumscribed_radius();
            Aabb::new(m.from.at.min(m.to.at), m.from.at.max(m.to.at)).loosened(r)
        } else {
            let (a, b) = (m.from.to_pose2(), m.to.to_pose2());
            let pts: Vec<Vec2> = fp.outline().iter().flat_map(|&v| [a * v, b * v]).collect();
            Aabb::from_points(pts.iter().copied())
        };
        let aabb = reach.loosened(margin.max(0.0) + 1e-9);
        self.query()
            .intersect_aabb_conservative(aabb)
            .filter(|(_, co)| co.user_data != BORDER_TAG)
            .map(|(h, _)| h)
            .collect()
    }

    /// At a fixed heading: the swept hull of each piece against `h`, the first contact by
    /// parry's linear cast.
    fn straight_hit(
        &self,
        fp: &Footprint,
        m: &Move,
        margin: f64,
        h: ColliderHandle,
    ) -> Option<MoveHit> {
        let co = &self.physics.colliders[h];
        let least = swept_shapes(fp, m)
            .iter()
            .map(|s| {
                query::distance(&Pose2::IDENTITY, s.as_ref(), co.position(), co.shape())
                    .map_or(0.0, |d| d.distance)
            })
            .fold(f64::MAX, f64::min);
        if least > margin {
            return None;
        }
        let depth = if least > 0.0 {
            margin - least
        } else {
            // Overlapping: how deep at the deeper end or at the first contact.
            margin
                + self
                    .penetration(fp, m.from, h)
                    .max(self.penetration(fp, m.to, h))
        };
        let opts = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: margin.max(0.0),
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: true,
        };
        let vel = m.to.at - m.from.at;
        let t = fp
            .shapes()
            .iter()
            .filter_map(|s| {
                query::cast_shapes(
                    &m.from.to_pose2(),
                    vel,
                    s.as_ref(),
                    co.position(),
                    Vec2::ZERO,
                    co.shape(),
                    opts,
                )
                .ok()
                .flatten()
                .map(|hit| hit.time_of_impact)
            })
            .fold(f64::MAX, f64::min);
        // The cast can miss a contact only the hull test saw (a graze at the margin): the
        // pose nearest the collider along the move stands for it.
        let t = if t <= 1.0 { t.clamp(0.0, 1.0) } else { 0.0 };
        let pose = m.at(t);
        Some(MoveHit {
            collider: Some(h),
            t,
            pose,
            point: self.touch_point(fp, pose, h),
            depth: depth.max(0.0),
        })
    }

    /// Where the heading changes: conservative advancement against `h`.
    fn turning_hit(
        &self,
        fp: &Footprint,
        m: &Move,
        margin: f64,
        eps: f64,
        h: ColliderHandle,
    ) -> Option<MoveHit> {
        let f = |t: f64| distance_at(self, fp, m.at(t), h);
        let t = advance(&f, m.speed_bound(fp), margin, eps)?;
        let pose = m.at(t);
        let depth = [t, 0.5 * (t + 1.0), 1.0]
            .iter()
            .map(|&s| {
                let p = m.at(s);
                let d = distance_at(self, fp, p, h);
                if d > 0.0 {
                    margin - d
                } else {
                    margin + self.penetration(fp, p, h)
                }
            })
            .fold(f64::MIN, f64::max);
        Some(MoveHit {
            collider: Some(h),
            t,
            pose,
            point: self.touch_point(fp, pose, h),
            depth: depth.max(0.0),
        })
    }

    /// How deep the footprint at `pose` reaches into `h` (0 when apart).
    fn penetration(&self, fp: &Footprint, pose: Pose, h: ColliderHandle) -> f64 {
        let co = &self.physics.colliders[h];
        let p = pose.to_pose2();
        fp.shapes()
            .iter()
            .filter_map(|s| {
                query::contact(&p, s.as_ref(), co.position(), co.shape(), 0.0)
                    .ok()
                    .flatten()
                    .map(|c| (-c.dist).max(0.0))
            })
            .fold(0.0, f64::max)
    }

    /// The point of `h` nearest the footprint at `pose`.
    fn touch_point(&self, fp: &Footprint, pose: Pose, h: ColliderHandle) -> Vec2 {
        let co = &self.physics.colliders[h];
        let mut best = (f64::MAX, co.position().translation);
        let p = pose.to_pose2();
        for s in fp.shapes() {
            if let Ok(Some(c)) = query::contact(&p, s.as_ref(), co.position(), co.shape(), f64::MAX)
                && c.dist < best.0
            {
                best = (c.dist, c.point2);
            }
        }
        best.1
    }

    /// The point of the border nearest the footprint's corners at `pose`.
    fn nearest_border_point(&self, fp: &Footprint, pose: Pose) -> Vec2 {
        let p = pose.to_pose2();
        let lo = self.origin;
        let hi = lo + Vec2::new(self.spec.width, self.spec.height);
        let mut best = (f64::MAX, pose.at);
        for &v in fp.outline() {
            let c = p * v;
            for (d, q) in [
                (c.x - lo.x, Vec2::new(lo.x, c.y)),
                (hi.x - c.x, Vec2::new(hi.x, c.y)),
                (c.y - lo.y, Vec2::new(c.x, lo.y)),
                (hi.y - c.y, Vec2::new(c.x, hi.y)),
            ] {
                if d < best.0 {
                    best = (d, q);
                }
            }
        }
        best.1
    }
}

/// At a fixed heading, the first time any corner comes within `margin` of the border (each
/// corner's distance to each side is linear in t).
fn linear_first(world: &World, fp: &Footprint, m: &Move, margin: f64) -> Option<f64> {
    let (a, b) = (m.from.to_pose2(), m.to.to_pose2());
    let mut first: Option<f64> = None;
    for &v in fp.outline() {
        let (da, db) = (world.border_distance(a * v), world.border_distance(b * v));
        let t = if da <= margin {
            0.0
        } else if db <= margin {
            // The least of four linear sides is concave: its first crossing is found by
            // bisection on the exact distance (each step exact, 60 halvings).
            let (mut lo, mut hi) = (0.0f64, 1.0f64);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                let p = Pose2::new(m.at(mid).at, m.from.yaw) * v;
                if world.border_distance(p) <= margin {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            hi
        } else {
            continue;
        };
        first = Some(first.map_or(t, |f: f64| f.min(t)));
    }
    first
}

/// Conservative advancement: the first `t` in [0, 1] where `f(t) <= margin + eps`, for an
/// `f` that changes by at most `lip` per unit of t; `None` when there is none. After
/// [`MAX_ADVANCE_STEPS`] the current time is called a contact (a graze within a few
/// tolerances along the whole move): never a miss.
fn advance(f: &dyn Fn(f64) -> f64, lip: f64, margin: f64, eps: f64) -> Option<f64> {
    advance_within(f, lip, margin, eps, MAX_ADVANCE_STEPS)
}

/// [`advance`] with at most `steps` evaluations before it calls the move a contact.
fn advance_within(
    f: &dyn Fn(f64) -> f64,
    lip: f64,
    margin: f64,
    eps: f64,
    steps: usize,
) -> Option<f64> {
    let mut t = 0.0;
    for _ in 0..steps {
        let d = f(t);
        if d <= margin + eps {
            return Some(t);
        }
        if lip <= 0.0 {
            return None;
        }
        if t >= 1.0 {
            return None;
        }
        t = (t + (d - margin) / lip).min(1.0);
    }
    Some(t)
}

/// Most evaluations the clearance's branch and bound makes: a distance that hardly changes along a move
/// (a turn about a point beside a wall) leaves every interval open to the end.
pub const MAX_MIN_EVALS: usize = 4096;

/// A lower bound on the least of `f` over [0, 1] within `eps` of it (branch and bound
/// with the Lipschitz constant `lip`), and where the least found is. Never above the
/// truth: after [`MAX_MIN_EVALS`] evaluations the least of the open intervals' bounds is
/// given (within `lip / 2^12` of it).
fn lipschitz_min(f: &dyn Fn(f64) -> f64, lip: f64, eps: f64) -> (f64, f64) {
    let (f0, f1) = (f(0.0), f(1.0));
    let mut best = if f0 <= f1 { (f0, 0.0) } else { (f1, 1.0) };
    // Intervals (a, b, f(a), f(b)), widest first; a lower bound over one is where the two
    // cones from its ends meet.
    let mut open = std::collections::VecDeque::from([(0.0f64, 1.0f64, f0, f1)]);
    let bound = |(a, b, fa, fb): (f64, f64, f64, f64)| 0.5 * (fa + fb) - 0.5 * lip * (b - a);
    let mut evals = 0usize;
    while let Some(iv) = open.pop_front() {
        if best.0 <= 0.0 {
            // Touching: nothing is less (distances stop at 0).
            return (0.0, best.1);
        }
        if bound(iv) >= best.0 - eps {
            continue;
        }
        if evals >= MAX_MIN_EVALS {
            open.push_front(iv);
            break;
        }
        let (a, b, fa, fb) = iv;
        let mid = 0.5 * (a + b);
        let fm = f(mid);
        evals += 1;
        if fm < best.0 {
            best = (fm, mid);
        }
        open.push_back((a, mid, fa, fm));
        open.push_back((mid, b, fm, fb));
    }
    let floor = open.into_iter().map(bound).fold(best.0, f64::min);
    (floor, best.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_without_headings_faces_along_and_turns_at_corners() {
        let pts = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
        ];
        let poses = poses_of(&pts, None);
        let yaws: Vec<f64> = poses.iter().map(|p| p.yaw).collect();
        let half = std::f64::consts::FRAC_PI_2;
        assert_eq!(yaws, vec![0.0, 0.0, half, half]);
        assert_eq!(poses[1].at, poses[2].at);
        let moves = moves_of(&poses);
        assert_eq!(moves.len(), 3);
        assert!(!moves[0].turns() && moves[1].turns() && !moves[2].turns());
        // A turn of 270 degrees one way is 90 the other.
        let back = poses_of(
            &[Vec2::ZERO, Vec2::new(-1.0, 0.0), Vec2::new(-1.0, -1.0)],
            None,
        );
        let m = moves_of(&back);
        assert!(((m[1].to.yaw - m[1].from.yaw).abs() - half).abs() < 1e-12);
    }

    #[test]
    fn an_arc_ends_where_the_circle_says_and_a_straight_one_where_the_line_does() {
        let from = Pose::new(Vec2::new(1.0, 2.0), 0.3);
        let quarter = Arc {
            from,
            curvature: 0.5,
            length: std::f64::consts::PI, // a quarter of a circle of radius 2
        };
        let centre = from.at + Vec2::new(-(0.3f64).sin(), (0.3f64).cos()) * 2.0;
        for k in 0..=10 {
            let p = quarter.at(f64::from(k) / 10.0);
            assert!((p.at.distance(centre) - 2.0).abs() < 1e-12, "{p:?}");
        }
        let end = quarter.end();
        assert!((end.yaw - (0.3 + std::f64::consts::FRAC_PI_2)).abs() < 1e-12);
        // Backwards on the same circle: the heading turns the other way.
        let back = Arc {
            length: -std::f64::consts::PI,
            ..quarter
        };
        assert!((back.end().yaw - (0.3 - std::f64::consts::FRAC_PI_2)).abs() < 1e-12);
        assert!((back.end().at.distance(centre) - 2.0).abs() < 1e-12);
        let line = Arc {
            from,
            curvature: 0.0,
            length: 5.0,
        };
        let d = line.end().at - from.at;
        assert!((d.length() - 5.0).abs() < 1e-12 && (d.y.atan2(d.x) - 0.3).abs() < 1e-12);
        // A tiny curvature is the line within rounding.
        let near = Arc {
            curvature: 1e-12,
            ..line
        };
        assert!(near.end().at.distance(line.end().at) < 1e-10);
        assert!((quarter.sagitta(0.1) - 2.0 * (1.0 - (0.025f64).cos())).abs() < 1e-15);
    }

    /// `arc_clear` catches an arc through an obstacle and one that grazes inside the margin,
    /// for a disc and for a footprint whose corner swings into a wall the centre line misses;
    /// and passes one that keeps clear. The quarter circle of radius 2 about (5, 5) from
    /// (5, 3) to (7, 5): its centre line reaches x = 7.
    #[test]
    fn an_arc_through_or_grazing_an_obstacle_is_not_clear() {
        let world = |x0: f64| {
            World::from_toml(
                &format!(
                    "name = 'a'\nwidth = 20\nheight = 20\ncell = 0.5\nstart = [1, 1]\n\
                     goal = [2, 2]\n[[obstacles]]\nshape = 'rectangle'\ncenter = [{}, 5]\n\
                     size = [2, 6]\n",
                    x0 + 1.0
                ),
                None,
            )
            .unwrap()
        };
        let arc = Arc {
            from: Pose::new(Vec2::new(5.0, 3.0), 0.0),
            curvature: 0.5,
            length: std::f64::consts::PI,
        };
        let disc = Body::Disc(0.2);
        // A wall from x = 7.5: the disc's edge reaches 7.2.
        assert!(world(7.5).arc_clear(disc, &arc, 0.1));
        assert!(
            !world(7.5).arc_clear(disc, &arc, 0.35),
            "grazes inside the margin"
        );
        assert!(!world(6.5).arc_clear(disc, &arc, 0.0), "through the wall");
        let (d, t) = world(7.5).arc_clearance(disc, &arc);
        assert!(
            (d - 0.3).abs() < 1e-6 && (t - 1.0).abs() < 1e-3,
            "{d} at {t}"
        );
        // A footprint 1.6 long ahead of the axle: at the end (heading +y) its corners are at
        // x = 7.4, past the wall at 7.3 that the disc of 0.2 keeps off.
        let fp = Footprint::polygon(
            &[
                Vec2::new(1.6, 0.4),
                Vec2::new(1.6, -0.4),
                Vec2::new(-0.2, -0.4),
                Vec2::new(-0.2, 0.4),
            ],
            0.0,
        )
        .unwrap();
        assert!(world(7.3).arc_clear(disc, &arc, 0.0));
        assert!(!world(7.3).arc_clear(Body::Footprint(&fp), &arc, 0.0));
    }

    #[test]
    fn advancement_finds_the_first_dip_and_never_steps_over_it() {
        // A narrow dip below the margin at t = 0.7, of slope 10.
        let f = |t: f64| 1.0f64.min(10.0 * (t - 0.7).abs());
        let t = advance(&f, 10.0, 0.05, 1e-9).expect("the dip is found");
        assert!((t - 0.695).abs() < 1e-6, "{t}");
        assert_eq!(advance(&|_| 1.0, 10.0, 0.5, 1e-9), None);
        let (m, at) = lipschitz_min(&f, 10.0, 1e-9);
        assert!(m < 1e-8 && (at - 0.7).abs() < 1e-8, "{m} at {at}");
    }
}
