//! Footprint motion checks (issue #35) against an independent exact geometry.
//!
//! `World::footprint_hits` and `World::footprint_clearance` (parry's distances, swept hulls,
//! conservative advancement) are checked here against a plain-f64 geometry written for this
//! test alone, which shares nothing with parry or with antnav's own geometry:
//! - distances between simple polygons (convex or not) and between a polygon and a disc;
//! - a **translation** at a fixed heading: the region swept by a polygon P along d is
//!   P ∪ (P + d) ∪ every edge swept along d (parallelograms), so its distance to an obstacle
//!   is the least over those pieces, exactly;
//! - a **turn in place** about the footprint's origin: the least distance over the turn is
//!   attained either at the start (two polygons may cross with no corner in the other) or at
//!   a configuration where a corner of one is nearest the other, so it is the least of the
//!   start pose's distance, every footprint corner's arc against the obstacle and every
//!   obstacle corner's reverse arc (in the footprint's frame) against the footprint, with an
//!   exact arc–segment distance. A disc's least distance is its centre's reverse arc's
//!   distance to the footprint minus the radius;
//! - the border: signed distance of the corners to the box; over a turn, the corners' arcs'
//!   exact bounding boxes;
//! - a move that drives and turns at once: a Lipschitz branch and bound on the exact pose
//!   distance (every point moves at most |Δp| + R |Δθ| per unit of time), which decides
//!   "within the margin" or "clear" or gives up as a graze.
//!
//! The sweep compares, for 2,000 seeded random worlds (a footprint and nine moves each, at
//! margins 0, random, and 10 tolerances either side of the least distance), which colliders
//! antnav reports against which ones this geometry says the footprint comes within the margin
//! of; answers within 1e-7 of the world's size of the threshold (5 tolerances for the tight
//! margins) are grazes and skipped (counted). It checks each hit's time too (in [0, 1], the
//! first contact) and, for a sample of moves, `footprint_clearance`'s value and time. A
//! deliberately wrong checker (the ends of a move only) is run through the same comparison to
//! show it fails.
//!
//! Two findings of the sweep in `footprint_clearance` are kept as tests of their own:
//! [`footprint_clearance_gives_the_time_of_its_least`] (t = 0 for a least at the move's end)
//! and [`footprint_clearance_of_a_long_turn_finds_its_least`] (an evaluation cap cutting the
//! search short: a clearance overstated).

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt::Write as _;
use std::time::Instant;

use antnav::World;
use antnav::math::Vec2;
use antnav::world::motion::{Move, Pose};
use antnav::world::{ColliderTag, Footprint};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

// ------------------------------------------------------------------------------------------
// The independent geometry.
// ------------------------------------------------------------------------------------------

pub(crate) fn v2(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

fn dot(a: Vec2, b: Vec2) -> f64 {
    a.x * b.x + a.y * b.y
}

fn norm(a: Vec2) -> f64 {
    (a.x * a.x + a.y * a.y).sqrt()
}

pub(crate) fn dist(a: Vec2, b: Vec2) -> f64 {
    norm(a - b)
}

fn angle_of(a: Vec2) -> f64 {
    a.y.atan2(a.x)
}

pub(crate) fn unit(angle: f64) -> Vec2 {
    let (s, c) = angle.sin_cos();
    v2(c, s)
}

/// `p` turned counter-clockwise by `a` about the origin.
pub(crate) fn rot(p: Vec2, a: f64) -> Vec2 {
    let (s, c) = a.sin_cos();
    v2(c * p.x - s * p.y, s * p.x + c * p.y)
}

/// The robot-frame outline placed at (at, yaw).
pub(crate) fn place(outline: &[Vec2], at: Vec2, yaw: f64) -> Vec<Vec2> {
    outline.iter().map(|&p| at + rot(p, yaw)).collect()
}

fn point_seg(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let d = b - a;
    let l2 = dot(d, d);
    let t = if l2 > 0.0 {
        (dot(p - a, d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist(p, a + d * t)
}

/// Distance between segments ab and cd: 0 when they cross, else an end against the other.
fn seg_seg(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    let d1 = cross(b - a, c - a);
    let d2 = cross(b - a, d - a);
    let d3 = cross(d - c, a - c);
    let d4 = cross(d - c, b - c);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return 0.0;
    }
    point_seg(a, c, d)
        .min(point_seg(b, c, d))
        .min(point_seg(c, a, b))
        .min(point_seg(d, a, b))
}

fn edges(poly: &[Vec2]) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
    (0..poly.len()).map(move |i| (poly[i], poly[(i + 1) % poly.len()]))
}

/// Whether `p` is in the polygon (crossing number; a point on an edge counts as in).
fn inside(p: Vec2, poly: &[Vec2]) -> bool {
    let mut odd = false;
    for (a, b) in edges(poly) {
        if point_seg(p, a, b) == 0.0 {
            return true;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                odd = !odd;
            }
        }
    }
    odd
}

/// Distance from a point to a polygon's region (0 inside).
pub(crate) fn point_region(p: Vec2, poly: &[Vec2]) -> f64 {
    if inside(p, poly) {
        return 0.0;
    }
    edges(poly)
        .map(|(a, b)| point_seg(p, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// Distance between two simple polygons' regions: 0 when edges cross or one holds a corner
/// of the other (with no crossing, one is inside the other or they are apart).
fn poly_poly(p: &[Vec2], q: &[Vec2]) -> f64 {
    let mut best = f64::INFINITY;
    for (a, b) in edges(p) {
        for (c, d) in edges(q) {
            best = best.min(seg_seg(a, b, c, d));
            if best == 0.0 {
                return 0.0;
            }
        }
    }
    if inside(p[0], q) || inside(q[0], p) {
        return 0.0;
    }
    best
}

/// An obstacle as this geometry sees it.
#[derive(Debug, Clone)]
pub(crate) enum Geom {
    Poly(Vec<Vec2>),
    Circle(Vec2, f64),
}

/// Distance from a polygon region (world coordinates) to an obstacle.
fn region_obstacle(poly: &[Vec2], o: &Geom) -> f64 {
    match o {
        Geom::Poly(q) => poly_poly(poly, q),
        Geom::Circle(c, r) => (point_region(*c, poly) - r).max(0.0),
    }
}

/// The footprint at a pose against an obstacle.
pub(crate) fn pose_obstacle(outline: &[Vec2], at: Vec2, yaw: f64, o: &Geom) -> f64 {
    region_obstacle(&place(outline, at, yaw), o)
}

/// Signed distance of the footprint at a pose to the box [0, w] x [0, h] (negative when a
/// corner is outside): the least over corners, since the nearest point to a side is a corner.
pub(crate) fn pose_border(outline: &[Vec2], at: Vec2, yaw: f64, w: f64, h: f64) -> f64 {
    place(outline, at, yaw)
        .iter()
        .map(|p| p.x.min(w - p.x).min(p.y).min(h - p.y))
        .fold(f64::INFINITY, f64::min)
}

/// A translation at a fixed heading: the least distance from the swept region to `o`, as the
/// least over the pieces P(from), P(to) and every edge's parallelogram.
fn translation_obstacle(outline: &[Vec2], from: Vec2, to: Vec2, yaw: f64, o: &Geom) -> f64 {
    let p0 = place(outline, from, yaw);
    let p1 = place(outline, to, yaw);
    let mut best = region_obstacle(&p0, o).min(region_obstacle(&p1, o));
    let n = outline.len();
    for i in 0..n {
        if best == 0.0 {
            break;
        }
        let j = (i + 1) % n;
        let piece = [p0[i], p0[j], p1[j], p1[i]];
        best = best.min(region_obstacle(&piece, o));
    }
    best
}

/// A translation against the border: each corner's distance to each side is linear in t,
/// so the least is at an end.
fn translation_border(outline: &[Vec2], from: Vec2, to: Vec2, yaw: f64, w: f64, h: f64) -> f64 {
    pose_border(outline, from, yaw, w, h).min(pose_border(outline, to, yaw, w, h))
}

/// A circular arc: centre, radius, angles a0 <= a1 (a1 - a0 <= 2 pi).
#[derive(Debug, Clone, Copy)]
struct Arc {
    o: Vec2,
    r: f64,
    a0: f64,
    a1: f64,
}

impl Arc {
    fn at(&self, a: f64) -> Vec2 {
        self.o + unit(a) * self.r
    }

    fn start(&self) -> Vec2 {
        self.at(self.a0)
    }

    fn end(&self) -> Vec2 {
        self.at(self.a1)
    }

    /// Whether the direction `b` (radians, any turn) is in the arc's range.
    fn covers(&self, b: f64) -> bool {
        self.a0 + (b - self.a0).rem_euclid(TAU) <= self.a1
    }

    /// The arc's exact bounding box: its ends plus the extreme points of the circle it covers.
    fn bbox(&self) -> (Vec2, Vec2) {
        let (s, e) = (self.start(), self.end());
        let (mut lo, mut hi) = (s.min(e), s.max(e));
        if self.covers(0.0) {
            hi.x = self.o.x + self.r;
        }
        if self.covers(PI) {
            lo.x = self.o.x - self.r;
        }
        if self.covers(FRAC_PI_2) {
            hi.y = self.o.y + self.r;
        }
        if self.covers(-FRAC_PI_2) {
            lo.y = self.o.y - self.r;
        }
        (lo, hi)
    }
}

/// Distance from a point to an arc: the arc's point nearest in angle.
fn point_arc(p: Vec2, arc: &Arc) -> f64 {
    let d = p - arc.o;
    let l = norm(d);
    if l == 0.0 {
        return arc.r;
    }
    if arc.covers(angle_of(d)) {
        (l - arc.r).abs()
    } else {
        dist(p, arc.start()).min(dist(p, arc.end()))
    }
}

/// Exact distance between an arc and the segment pq. The least of |arc(α) - seg(σ)| over the
/// box of (α, σ) is at a crossing (0), on the box's sides (an end of one against the other)
/// or at an interior critical point, where the joining line is normal to both: through the
/// centre and perpendicular to the segment, i.e. the arc's point o ± r n against the foot of
/// the centre on the segment's line.
fn arc_seg(arc: &Arc, p: Vec2, q: Vec2) -> f64 {
    let mut best = point_arc(p, arc)
        .min(point_arc(q, arc))
        .min(point_seg(arc.start(), p, q))
        .min(point_seg(arc.end(), p, q));
    let d = q - p;
    let a = dot(d, d);
    if a == 0.0 {
        return best;
    }
    // Crossings: |p + s d - o| = r.
    let w = p - arc.o;
    let b = 2.0 * dot(w, d);
    let c = dot(w, w) - arc.r * arc.r;
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let sq = disc.sqrt();
        for s in [(-b - sq) / (2.0 * a), (-b + sq) / (2.0 * a)] {
            if (0.0..=1.0).contains(&s) && arc.covers(angle_of(p + d * s - arc.o)) {
                return 0.0;
            }
        }
    }
    // The interior critical points.
    let s = -dot(w, d) / a;
    if (0.0..=1.0).contains(&s) {
        let foot = p + d * s;
        let n = v2(-d.y, d.x) / a.sqrt();
        for m in [n, -n] {
            if arc.covers(angle_of(m)) {
                best = best.min(dist(arc.o + m * arc.r, foot));
            }
        }
    }
    best
}

/// Distance from an arc to a polygon's region (0 if any of it is inside).
fn arc_region(arc: &Arc, poly: &[Vec2]) -> f64 {
    if inside(arc.start(), poly) {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for (a, b) in edges(poly) {
        best = best.min(arc_seg(arc, a, b));
        if best == 0.0 {
            break;
        }
    }
    best
}

/// The arc a robot-frame point `p` describes in the world when the footprint turns about `c`
/// through the yaws [lo, hi].
fn corner_arc(p: Vec2, c: Vec2, lo: f64, hi: f64) -> Arc {
    let a = angle_of(p);
    Arc {
        o: c,
        r: norm(p),
        a0: lo + a,
        a1: hi + a,
    }
}

/// The arc a world point `w` describes in the footprint's frame over the same turn.
fn reverse_arc(w: Vec2, c: Vec2, lo: f64, hi: f64) -> Arc {
    let d = w - c;
    let a = angle_of(d);
    Arc {
        o: Vec2::ZERO,
        r: norm(d),
        a0: a - hi,
        a1: a - lo,
    }
}

/// A turn in place about `c` from yaw `ya` to yaw `yb` against an obstacle: exact (see the
/// module docs).
fn turn_obstacle(outline: &[Vec2], c: Vec2, ya: f64, yb: f64, o: &Geom) -> f64 {
    let (lo, hi) = (ya.min(yb), ya.max(yb));
    match o {
        Geom::Circle(centre, r) => {
            (arc_region(&reverse_arc(*centre, c, lo, hi), outline) - r).max(0.0)
        }
        Geom::Poly(q) => {
            let mut best = pose_obstacle(outline, c, ya, o).min(pose_obstacle(outline, c, yb, o));
            for &p in outline {
                if best == 0.0 {
                    return 0.0;
                }
                best = best.min(arc_region(&corner_arc(p, c, lo, hi), q));
            }
            for &w in q {
                if best == 0.0 {
                    return 0.0;
                }
                best = best.min(arc_region(&reverse_arc(w, c, lo, hi), outline));
            }
            best
        }
    }
}

/// A turn in place against the border: each corner's arc's bounding box.
fn turn_border(outline: &[Vec2], c: Vec2, ya: f64, yb: f64, w: f64, h: f64) -> f64 {
    let (lo, hi) = (ya.min(yb), ya.max(yb));
    outline
        .iter()
        .map(|&p| {
            let (a, b) = corner_arc(p, c, lo, hi).bbox();
            a.x.min(w - b.x).min(a.y).min(h - b.y)
        })
        .fold(f64::INFINITY, f64::min)
}

/// What a branch and bound over a move decides about "within the margin".
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Verdict {
    Hit,
    Clear,
    Graze,
}

/// For `f` over [0, 1] changing by at most `lip` per unit of t: `Hit` when some f(t) <=
/// margin - band (or 0), `Clear` when f > margin + band everywhere (proved by the cones between
/// samples), `Graze` otherwise or when `budget` evaluations do not settle it.
pub(crate) fn decide(
    f: &dyn Fn(f64) -> f64,
    lip: f64,
    margin: f64,
    band: f64,
    budget: usize,
) -> Verdict {
    let (f0, f1) = (f(0.0), f(1.0));
    if within(f0.min(f1), margin, band) {
        return Verdict::Hit;
    }
    let mut stack = vec![(0.0f64, 1.0f64, f0, f1)];
    let mut evals = 2;
    let mut unsure = false;
    while let Some((a, b, fa, fb)) = stack.pop() {
        // The least f on [a, b] is at least where the two cones from the ends meet.
        let lower = 0.5 * (fa + fb) - 0.5 * lip * (b - a);
        if lower > margin + band {
            continue;
        }
        if evals >= budget {
            unsure = true;
            continue;
        }
        let m = 0.5 * (a + b);
        let fm = f(m);
        evals += 1;
        if within(fm, margin, band) {
            return Verdict::Hit;
        }
        stack.push((m, b, fm, fb));
        stack.push((a, m, fa, fm));
    }
    if unsure {
        Verdict::Graze
    } else {
        Verdict::Clear
    }
}

/// Within the margin for sure: by more than the band, or overlapping (a distance of exactly 0,
/// which this geometry gives only where the two cross or one holds the other; antnav's
/// answer there is "within" for every margin, its tolerance being far above f64's rounding).
fn within(d: f64, margin: f64, band: f64) -> bool {
    d <= margin - band || d <= 0.0
}

fn classify(d: f64, margin: f64, band: f64) -> Verdict {
    if within(d, margin, band) {
        Verdict::Hit
    } else if d > margin + band {
        Verdict::Clear
    } else {
        Verdict::Graze
    }
}

// ------------------------------------------------------------------------------------------
// Unit tests of the geometry on hand-computed cases.
// ------------------------------------------------------------------------------------------

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

fn square(c: Vec2, half: f64) -> Vec<Vec2> {
    vec![
        c + v2(-half, -half),
        c + v2(half, -half),
        c + v2(half, half),
        c + v2(-half, half),
    ]
}

pub(crate) fn rect_outline(len: f64, width: f64) -> Vec<Vec2> {
    let (x, y) = (len / 2.0, width / 2.0);
    vec![v2(x, y), v2(-x, y), v2(-x, -y), v2(x, -y)]
}

#[test]
fn arc_segment_and_arc_point_distances_by_hand() {
    let quarter = Arc {
        o: Vec2::ZERO,
        r: 1.0,
        a0: 0.0,
        a1: FRAC_PI_2,
    };
    // A vertical segment at x = 2 facing the arc's start (1, 0).
    assert!(close(arc_seg(&quarter, v2(2.0, -1.0), v2(2.0, 1.0)), 1.0));
    // Beyond the arc's end (0, 1): end against the segment's end.
    assert!(close(arc_seg(&quarter, v2(-2.0, 0.5), v2(-2.0, 1.0)), 2.0));
    // Crossing the arc.
    assert_eq!(arc_seg(&quarter, Vec2::ZERO, v2(1.0, 1.0)), 0.0);
    // Inside the circle: the segment's end (0.4, 0.3), 0.5 from the centre, in range.
    assert!(close(arc_seg(&quarter, v2(0.3, 0.3), v2(0.4, 0.3)), 0.5));
    // The interior critical case: y = 2 over x in [-1, 1] against the upper half circle,
    // nearest at the arc's (0, 1) and the foot (0, 2); its ends give sqrt(5) - 1 only.
    let upper = Arc { a1: PI, ..quarter };
    assert!(close(arc_seg(&upper, v2(-1.0, 2.0), v2(1.0, 2.0)), 1.0));
    // The same segment against an arc that does not reach 90 degrees: its end (cos 45, sin 45).
    let right = Arc {
        a0: -PI / 4.0,
        a1: PI / 4.0,
        ..quarter
    };
    assert!(close(
        arc_seg(&right, v2(-1.0, 2.0), v2(1.0, 2.0)),
        2.0 - 0.5f64.sqrt()
    ));
    // A segment through the centre, inside the circle: the arc's ends (1, 0) and (-1, 0)
    // are 0.5 from the segment's ends; the arc's top is 1 from the foot at the centre.
    assert!(close(arc_seg(&upper, v2(-0.5, 0.0), v2(0.5, 0.0)), 0.5));
    // Point to arc.
    assert!(close(point_arc(v2(0.0, -3.0), &quarter), 10f64.sqrt()));
    assert!(close(point_arc(v2(3.0, 3.0), &quarter), 18f64.sqrt() - 1.0));
    assert!(close(point_arc(Vec2::ZERO, &quarter), 1.0));
    // Ranges given in any turn.
    let wrapped = Arc {
        a0: 3.0 * TAU,
        a1: 3.0 * TAU + FRAC_PI_2,
        ..quarter
    };
    assert!(close(point_arc(v2(3.0, 3.0), &wrapped), 18f64.sqrt() - 1.0));
    // The bounding box of an arc over the top.
    let (lo, hi) = Arc {
        o: v2(1.0, 1.0),
        r: 2.0,
        a0: PI / 4.0,
        a1: 3.0 * PI / 4.0,
    }
    .bbox();
    assert!(close(lo.x, 1.0 - 2f64.sqrt()) && close(hi.x, 1.0 + 2f64.sqrt()));
    assert!(close(lo.y, 1.0 + 2f64.sqrt()) && close(hi.y, 3.0));
}

#[test]
fn polygon_and_circle_distances_by_hand() {
    let a = square(Vec2::ZERO, 0.5);
    assert!(close(poly_poly(&a, &square(v2(2.0, 0.0), 0.5)), 1.0));
    assert!(close(
        poly_poly(&a, &square(v2(2.0, 2.0), 0.5)),
        2f64.sqrt()
    ));
    assert_eq!(poly_poly(&a, &square(v2(0.5, 0.5), 0.5)), 0.0);
    // One inside the other, no edges crossing.
    assert_eq!(poly_poly(&a, &square(Vec2::ZERO, 3.0)), 0.0);
    assert_eq!(poly_poly(&square(Vec2::ZERO, 3.0), &a), 0.0);
    // A plus sign: edges cross, no corner inside the other.
    let long = vec![v2(-2.0, -0.1), v2(2.0, -0.1), v2(2.0, 0.1), v2(-2.0, 0.1)];
    let tall: Vec<Vec2> = long.iter().map(|&p| rot(p, FRAC_PI_2)).collect();
    assert_eq!(poly_poly(&long, &tall), 0.0);
    // A non-convex L: the point in its notch is outside.
    let l = vec![
        v2(0.0, 0.0),
        v2(2.0, 0.0),
        v2(2.0, 1.0),
        v2(1.0, 1.0),
        v2(1.0, 2.0),
        v2(0.0, 2.0),
    ];
    assert!(close(point_region(v2(1.8, 1.8), &l), 0.8));
    assert!(close(point_region(v2(2.6, 1.8), &l), 0.6f64.hypot(0.8)));
    assert!(close(
        region_obstacle(&a, &Geom::Circle(v2(3.0, 0.0), 1.0)),
        1.5
    ));
    assert_eq!(region_obstacle(&a, &Geom::Circle(Vec2::ZERO, 0.1)), 0.0);
}

#[test]
fn a_translation_sweeps_the_parallelograms_between_its_ends() {
    let unit = square(Vec2::ZERO, 0.5);
    // Past a unit box centred 2 above the path's middle: 1 between them.
    let o = Geom::Poly(square(v2(5.0, 2.0), 0.5));
    assert!(close(
        translation_obstacle(&unit, Vec2::ZERO, v2(10.0, 0.0), 0.0, &o),
        1.0
    ));
    // The ends alone are far from it.
    assert!(pose_obstacle(&unit, Vec2::ZERO, 0.0, &o) > 4.0);
    // A diamond (the square at 45 degrees) goes by 2 - 0.5 - sqrt(0.5).
    assert!(close(
        translation_obstacle(&unit, Vec2::ZERO, v2(10.0, 0.0), PI / 4.0, &o),
        1.5 - 0.5f64.sqrt()
    ));
    // A small box the sweep passes right over, inside no end.
    let tiny = Geom::Poly(square(v2(5.0, 0.0), 0.1));
    assert_eq!(
        translation_obstacle(&unit, Vec2::ZERO, v2(10.0, 0.0), 0.0, &tiny),
        0.0
    );
    // A circle just off the swept band.
    let c = Geom::Circle(v2(5.0, 1.0), 0.25);
    assert!(close(
        translation_obstacle(&unit, Vec2::ZERO, v2(10.0, 0.0), 0.0, &c),
        0.25
    ));
}

#[test]
fn a_two_by_one_box_turning_near_a_wall_touches_it_only_while_turning() {
    // 1.0 above the bottom wall, half-width 0.5 down at yaw 0 and at yaw pi: both ends 0.5
    // clear; its half-diagonal sqrt(1.25) = 1.118 points straight down on the way round.
    let fp = rect_outline(2.0, 1.0);
    let c = v2(5.0, 1.0);
    let (w, h) = (10.0, 10.0);
    assert!(close(pose_border(&fp, c, 0.0, w, h), 0.5));
    assert!(close(pose_border(&fp, c, PI, w, h), 0.5));
    assert!(close(
        turn_border(&fp, c, 0.0, PI, w, h),
        1.0 - 1.25f64.sqrt()
    ));
    // A quarter turn ends touching (its half-length 1.0 points down) and cuts in on the way
    // (the diagonal points down at yaw atan 2 = 63.4 degrees).
    assert!(close(pose_border(&fp, c, FRAC_PI_2, w, h), 0.0));
    assert!(close(
        turn_border(&fp, c, 0.0, FRAC_PI_2, w, h),
        1.0 - 1.25f64.sqrt()
    ));
    // Turning to 30 degrees only, its reach down (sin + cos / 2, rising up to 63.4 degrees)
    // is greatest at the end.
    let b = 30f64.to_radians();
    let reach = b.sin() + 0.5 * b.cos();
    assert!(close(turn_border(&fp, c, 0.0, b, w, h), 1.0 - reach));

    // A corner obstacle (a wedge's tip) 1.2 from the turn's centre at 55 degrees: both
    // ends clear (by 1.2 sin 55 - 0.5 = 0.483 and 1.2 cos 55 - 0.5 = 0.188), the turn comes
    // within 1.2 - sqrt(1.25) = 0.082.
    let tip = c + unit(55f64.to_radians()) * 1.2;
    let out = unit(55f64.to_radians());
    let wedge = Geom::Poly(vec![tip, tip + rot(out, 0.3), tip + rot(out, -0.3)]);
    let d0 = pose_obstacle(&fp, c, 0.0, &wedge);
    let d1 = pose_obstacle(&fp, c, FRAC_PI_2, &wedge);
    let (s55, c55) = 55f64.to_radians().sin_cos();
    assert!(
        close(d0, 1.2 * s55 - 0.5) && close(d1, 1.2 * c55 - 0.5),
        "{d0} {d1}"
    );
    let turn = turn_obstacle(&fp, c, 0.0, FRAC_PI_2, &wedge);
    assert!(close(turn, 1.2 - 1.25f64.sqrt()), "{turn}");
    // The other way round, the same.
    assert!(close(
        turn_obstacle(&fp, c, FRAC_PI_2, 0.0, &wedge),
        1.2 - 1.25f64.sqrt()
    ));
    // Nearer, the tip is cut into.
    let tip = c + unit(55f64.to_radians()) * 1.05;
    let wedge = Geom::Poly(vec![tip, tip + rot(out, 0.3), tip + rot(out, -0.3)]);
    assert!(pose_obstacle(&fp, c, 0.0, &wedge) > 0.3);
    assert!(pose_obstacle(&fp, c, FRAC_PI_2, &wedge) > 0.05);
    assert_eq!(turn_obstacle(&fp, c, 0.0, FRAC_PI_2, &wedge), 0.0);
    // A disc there: the least is its centre's distance to the corner's arc, minus the radius.
    let disc = Geom::Circle(c + unit(55f64.to_radians()) * 1.5, 0.2);
    assert!(close(
        turn_obstacle(&fp, c, 0.0, FRAC_PI_2, &disc),
        1.5 - 1.25f64.sqrt() - 0.2
    ));

    // And antnav agrees on the wall: within margin 0 during the turn, not at either end.
    let world = World::from_toml(
        "name = 'wall'\nwidth = 10\nheight = 10\ncell = 0.5\nstart = [5, 5]\ngoal = [6, 5]\n\
         [robot]\nradius = 0.1\nsafety = 0.0\n",
        None,
    )
    .unwrap();
    let foot = Footprint::rectangle(2.0, 1.0).unwrap();
    let turn = Move {
        from: Pose::new(c, 0.0),
        to: Pose::new(c, PI),
    };
    let hits = world.footprint_hits(&foot, &turn, 0.0);
    assert!(hits.len() == 1 && hits[0].collider.is_none(), "{hits:?}");
    assert!(hits[0].t > 0.0 && hits[0].t < 1.0);
    for end in [turn.from, turn.to] {
        let still = Move { from: end, to: end };
        assert!(world.footprint_hits(&foot, &still, 0.0).is_empty());
    }
}

/// The closed forms against dense sampling of the pose distance (independent of antnav):
/// the exact least is no more than the least sample and no less than it minus L h / 2.
#[test]
fn the_closed_forms_agree_with_dense_sampling() {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let n = 4000;
    let mut checked = 0;
    for _ in 0..300 {
        let fp = random_footprint(&mut rng).0;
        let r = fp.iter().map(|&p| norm(p)).fold(0.0, f64::max);
        let o = random_obstacle(&mut rng, 10.0, 10.0).1;
        let c = v2(rng.random_range(2.0..8.0), rng.random_range(2.0..8.0));
        let ya = rng.random_range(-PI..PI);
        let yb = ya + rng.random_range(-PI..PI);
        let exact = turn_obstacle(&fp, c, ya, yb, &o);
        let lip = r * (yb - ya).abs();
        let sampled = (0..=n)
            .map(|k| {
                let t = k as f64 / n as f64;
                pose_obstacle(&fp, c, ya + (yb - ya) * t, &o)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            exact <= sampled + 1e-12 && exact >= sampled - lip / n as f64 / 2.0 - 1e-12,
            "turn: exact {exact}, sampled {sampled}, fp {fp:?} obstacle {o:?} at {c} {ya} -> {yb}"
        );
        let eb = turn_border(&fp, c, ya, yb, 10.0, 10.0);
        let sb = (0..=n)
            .map(|k| {
                let t = k as f64 / n as f64;
                pose_border(&fp, c, ya + (yb - ya) * t, 10.0, 10.0)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(eb <= sb + 1e-12 && eb >= sb - lip / n as f64 / 2.0 - 1e-12);

        let to = c + unit(rng.random_range(-PI..PI)) * rng.random_range(0.0..4.0);
        let exact = translation_obstacle(&fp, c, to, ya, &o);
        let lip = dist(c, to);
        let sampled = (0..=n)
            .map(|k| {
                let t = k as f64 / n as f64;
                pose_obstacle(&fp, c + (to - c) * t, ya, &o)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            exact <= sampled + 1e-12 && exact >= sampled - lip / n as f64 / 2.0 - 1e-12,
            "translation: exact {exact}, sampled {sampled}"
        );
        checked += 1;
    }
    assert_eq!(checked, 300);
}

// ------------------------------------------------------------------------------------------
// Random worlds, footprints and moves.
// ------------------------------------------------------------------------------------------

/// One obstacle: its TOML entry and its geometry.
pub(crate) fn rect_geom(center: Vec2, size: Vec2, angle_deg: f64) -> Geom {
    let a = angle_deg.to_radians();
    let (hx, hy) = (size.x / 2.0, size.y / 2.0);
    Geom::Poly(
        [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
            .iter()
            .map(|&(x, y)| center + rot(v2(x, y), a))
            .collect(),
    )
}

pub(crate) fn toml_rect(center: Vec2, size: Vec2, angle_deg: f64) -> String {
    format!(
        "[[obstacles]]\nshape = 'rectangle'\ncenter = [{:?}, {:?}]\nsize = [{:?}, {:?}]\n\
         angle_deg = {:?}\n",
        center.x, center.y, size.x, size.y, angle_deg
    )
}

pub(crate) fn toml_circle(center: Vec2, r: f64) -> String {
    format!(
        "[[obstacles]]\nshape = 'circle'\ncenter = [{:?}, {:?}]\nradius = {:?}\n",
        center.x, center.y, r
    )
}

fn toml_poly(points: &[Vec2]) -> String {
    let mut s = String::from("[[obstacles]]\nshape = 'polygon'\npoints = [");
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        let _ = write!(s, "[{:?}, {:?}]", p.x, p.y);
    }
    s.push_str("]\n");
    s
}

/// A random obstacle in a w x h world: rectangles (some axis-aligned), circles, L shapes and
/// star-shaped polygons (convex or not).
pub(crate) fn random_obstacle(rng: &mut ChaCha8Rng, w: f64, h: f64) -> (String, Geom) {
    let c = v2(
        rng.random_range(0.5..w - 0.5),
        rng.random_range(0.5..h - 0.5),
    );
    match rng.random_range(0..4u32) {
        0 => {
            let size = v2(rng.random_range(0.2..4.0), rng.random_range(0.2..4.0));
            let angle = if rng.random_bool(0.2) {
                0.0
            } else {
                rng.random_range(0.0..360.0)
            };
            (toml_rect(c, size, angle), rect_geom(c, size, angle))
        }
        1 => {
            let r = rng.random_range(0.2..2.0);
            (toml_circle(c, r), Geom::Circle(c, r))
        }
        2 => {
            let (a, b) = (rng.random_range(0.6..3.5), rng.random_range(0.6..3.5));
            let (t1, t2) = (
                rng.random_range(0.15..0.8 * b),
                rng.random_range(0.15..0.8 * a),
            );
            let turn = rng.random_range(-PI..PI);
            let pts: Vec<Vec2> = [
                v2(0.0, 0.0),
                v2(a, 0.0),
                v2(a, t1),
                v2(t2, t1),
                v2(t2, b),
                v2(0.0, b),
            ]
            .iter()
            .map(|&p| c + rot(p - v2(a / 3.0, b / 3.0), turn))
            .collect();
            (toml_poly(&pts), Geom::Poly(pts))
        }
        _ => {
            let n = rng.random_range(3..8usize);
            let s = rng.random_range(0.4..2.0);
            let turn = rng.random_range(-PI..PI);
            let pts: Vec<Vec2> = (0..n)
                .map(|k| {
                    let a = turn + (k as f64 + rng.random_range(-0.3..0.3)) * TAU / n as f64;
                    c + unit(a) * (s * rng.random_range(0.4..1.0))
                })
                .collect();
            (toml_poly(&pts), Geom::Poly(pts))
        }
    }
}

/// A random footprint's corners (robot frame) and a description of its kind.
pub(crate) fn random_footprint(rng: &mut ChaCha8Rng) -> (Vec<Vec2>, &'static str) {
    match rng.random_range(0..7u32) {
        0 => (
            rect_outline(rng.random_range(0.3..3.0), rng.random_range(0.2..1.5)),
            "rectangle",
        ),
        1 => {
            // Long and thin, 3 x 0.2, the origin anywhere along it.
            let off = rng.random_range(-1.4..1.4);
            let pts = rect_outline(3.0, 0.2)
                .into_iter()
                .map(|p| p + v2(off, 0.0))
                .collect();
            (pts, "thin 3x0.2")
        }
        2 => {
            // The origin off the centre (a rear axle), sometimes outside the body.
            let (l, w) = (rng.random_range(0.4..2.5), rng.random_range(0.3..1.2));
            let off = v2(
                rng.random_range(-0.8..0.8) * l,
                rng.random_range(-0.8..0.8) * w,
            );
            let pts = rect_outline(l, w).into_iter().map(|p| p + off).collect();
            (pts, "offset rectangle")
        }
        3 | 4 => {
            let (a, b) = (rng.random_range(0.5..2.0), rng.random_range(0.5..2.0));
            let (t1, t2) = (
                rng.random_range(0.15..0.8 * b),
                rng.random_range(0.15..0.8 * a),
            );
            let off = v2(
                rng.random_range(-0.5..0.5) * a,
                rng.random_range(-0.5..0.5) * b,
            );
            let pts = [
                v2(0.0, 0.0),
                v2(a, 0.0),
                v2(a, t1),
                v2(t2, t1),
                v2(t2, b),
                v2(0.0, b),
            ]
            .iter()
            .map(|&p| p - v2(a / 3.0, b / 3.0) + off)
            .collect();
            (pts, "L shape")
        }
        5 => {
            let pts = vec![
                v2(rng.random_range(0.3..1.5), 0.0),
                v2(-0.4, rng.random_range(0.2..0.8)),
                v2(-0.4, -rng.random_range(0.2..0.8)),
            ];
            (pts, "triangle")
        }
        _ => {
            let n = rng.random_range(4..9usize);
            let s = rng.random_range(0.3..1.2);
            let pts = (0..n)
                .map(|k| {
                    let a = (k as f64 + rng.random_range(-0.3..0.3)) * TAU / n as f64;
                    unit(a) * (s * rng.random_range(0.5..1.0))
                })
                .collect();
            (pts, "star polygon")
        }
    }
}

/// One random world as TOML and as this geometry sees it.
struct Gen {
    w: f64,
    h: f64,
    obstacles: Vec<Geom>,
    toml: String,
}

impl Gen {
    fn size(&self) -> f64 {
        self.w.max(self.h)
    }
}

/// A free point (for the world's start and goal) by this geometry, if one is found.
pub(crate) fn free_point(rng: &mut ChaCha8Rng, w: f64, h: f64, obstacles: &[Geom]) -> Option<Vec2> {
    (0..200).find_map(|_| {
        let p = v2(
            rng.random_range(0.5..w - 0.5),
            rng.random_range(0.5..h - 0.5),
        );
        let clear = obstacles.iter().all(|o| match o {
            Geom::Poly(q) => point_region(p, q) > 0.3,
            Geom::Circle(c, r) => dist(p, *c) - r > 0.3,
        });
        clear.then_some(p)
    })
}

fn world_toml(w: f64, h: f64, start: Vec2, goal: Vec2, obstacles: &[String]) -> String {
    let mut s = format!(
        "name = 'fp'\nwidth = {w:?}\nheight = {h:?}\ncell = 0.5\nstart = [{:?}, {:?}]\n\
         goal = [{:?}, {:?}]\n[robot]\nradius = 0.1\nsafety = 0.0\n",
        start.x, start.y, goal.x, goal.y
    );
    for o in obstacles {
        s.push('\n');
        s.push_str(o);
    }
    s
}

/// The kinds of move the sweep makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Translation,
    Turn,
    /// A turn next to an obstacle corner, wedge or disc put where its farthest corner cuts
    /// through on the way round.
    ClipTurn,
    /// A turn next to a wall, at a distance between the ends' reach and the turn's.
    WallTurn,
    Combined,
}

struct Case {
    kind: Kind,
    mv: Move,
}

/// A turn that makes the footprint's farthest corner cut `depth` into an obstacle put at the
/// middle of its arc: a rectangle's corner, a wedge's tip or a disc.
fn clip_turn(rng: &mut ChaCha8Rng, fp: &[Vec2], w: f64, h: f64) -> (Move, String, Geom) {
    let (far, r) = fp
        .iter()
        .map(|&p| (p, norm(p)))
        .fold((Vec2::ZERO, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let pad = r + 1.0;
    let c = v2(
        rng.random_range(pad.min(w / 2.0)..(w - pad).max(w / 2.0 + 1e-3)),
        rng.random_range(pad.min(h / 2.0)..(h - pad).max(h / 2.0 + 1e-3)),
    );
    let ya = rng.random_range(-PI..PI);
    let turn = rng.random_range(0.6..PI) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let yb = ya + turn;
    let mid = angle_of(far) + ya + turn / 2.0;
    // Sometimes it stops short of the corner (a near miss by a little).
    let depth = r * rng.random_range(-0.05..0.15);
    let tip = c + unit(mid) * (r - depth);
    let mv = Move {
        from: Pose::new(c, ya),
        to: Pose::new(c, yb),
    };
    match rng.random_range(0..3u32) {
        0 => {
            // A rectangle whose corner (-hx, -hy) is the tip, its diagonal pointing outwards.
            let (hx, hy): (f64, f64) = (rng.random_range(0.2..1.5), rng.random_range(0.2..1.5));
            let gamma = mid - hy.atan2(hx) + rng.random_range(-0.3..0.3);
            let centre = tip + rot(v2(hx, hy), gamma);
            let size = v2(2.0 * hx, 2.0 * hy);
            let deg = gamma.to_degrees();
            (
                mv,
                toml_rect(centre, size, deg),
                rect_geom(centre, size, deg),
            )
        }
        1 => {
            let out = unit(mid + rng.random_range(-0.3..0.3));
            let (l, s) = (rng.random_range(0.3..2.0), rng.random_range(0.1..0.6));
            let pts = vec![tip, tip + rot(out, s) * l, tip + rot(out, -s) * l];
            (mv, toml_poly(&pts), Geom::Poly(pts))
        }
        _ => {
            let rad = rng.random_range(0.1..1.0);
            let centre = tip + unit(mid) * rad;
            (mv, toml_circle(centre, rad), Geom::Circle(centre, rad))
        }
    }
}

/// A turn about a point set between the reach of the two end poses towards a wall and the
/// reach during the turn (when the turn reaches further), so that it touches the wall only
/// while turning.
fn wall_turn(rng: &mut ChaCha8Rng, fp: &[Vec2], w: f64, h: f64) -> Option<Move> {
    let r = fp.iter().map(|&p| norm(p)).fold(0.0, f64::max);
    for _ in 0..20 {
        let ya = rng.random_range(-PI..PI);
        let yb = ya + rng.random_range(-PI..PI);
        let (lo, hi) = (ya.min(yb), ya.max(yb));
        // Reach towards the four walls: -x, +x, -y, +y.
        let reach_at = |yaw: f64| {
            fp.iter().fold([f64::MIN; 4], |m, &p| {
                let q = rot(p, yaw);
                [m[0].max(-q.x), m[1].max(q.x), m[2].max(-q.y), m[3].max(q.y)]
            })
        };
        let (ea, eb) = (reach_at(ya), reach_at(yb));
        let turning = fp.iter().fold([f64::MIN; 4], |m, &p| {
            let (a, b) = corner_arc(p, Vec2::ZERO, lo, hi).bbox();
            [m[0].max(-a.x), m[1].max(b.x), m[2].max(-a.y), m[3].max(b.y)]
        });
        let side = rng.random_range(0..4usize);
        let ends = ea[side].max(eb[side]);
        if turning[side] - ends < 0.02 {
            continue;
        }
        let d = rng.random_range(ends + 0.005..turning[side] - 0.005);
        let along_x = rng.random_range((r + 0.5).min(w / 2.0)..(w - r - 0.5).max(w / 2.0 + 1e-3));
        let along_y = rng.random_range((r + 0.5).min(h / 2.0)..(h - r - 0.5).max(h / 2.0 + 1e-3));
        let c = match side {
            0 => v2(d, along_y),
            1 => v2(w - d, along_y),
            2 => v2(along_x, d),
            _ => v2(along_x, h - d),
        };
        return Some(Move {
            from: Pose::new(c, ya),
            to: Pose::new(c, yb),
        });
    }
    None
}

/// One world: its obstacles (one put for a clip turn among them), one footprint, its moves.
struct Trial {
    spec: Gen,
    outline: Vec<Vec2>,
    fp: Footprint,
    fp_kind: &'static str,
    cases: Vec<Case>,
}

fn random_trial(rng: &mut ChaCha8Rng) -> Trial {
    loop {
        let w = rng.random_range(8.0..25.0f64).round();
        let h = rng.random_range(8.0..25.0f64).round();
        let (pts, fp_kind) = random_footprint(rng);
        let padding = if rng.random_bool(0.3) {
            rng.random_range(0.0..0.1)
        } else {
            0.0
        };
        let Ok(fp) = Footprint::polygon(&pts, padding) else {
            continue;
        };
        let outline = fp.outline().to_vec();
        let mut tomls = Vec::new();
        let mut obstacles = Vec::new();
        let (clip, t, g) = clip_turn(rng, &outline, w, h);
        tomls.push(t);
        obstacles.push(g);
        for _ in 0..rng.random_range(1..5usize) {
            let (t, g) = random_obstacle(rng, w, h);
            tomls.push(t);
            obstacles.push(g);
        }
        let (Some(start), Some(goal)) = (
            free_point(rng, w, h, &obstacles),
            free_point(rng, w, h, &obstacles),
        ) else {
            continue;
        };
        let toml = world_toml(w, h, start, goal, &tomls);
        let spec = Gen {
            w,
            h,
            obstacles,
            toml,
        };
        let anywhere = |rng: &mut ChaCha8Rng| {
            v2(
                rng.random_range(-0.5..w + 0.5),
                rng.random_range(-0.5..h + 0.5),
            )
        };
        let mut cases = vec![Case {
            kind: Kind::ClipTurn,
            mv: clip,
        }];
        if let Some(mv) = wall_turn(rng, &outline, w, h) {
            cases.push(Case {
                kind: Kind::WallTurn,
                mv,
            });
        }
        for _ in 0..3 {
            let from = anywhere(rng);
            let yaw = rng.random_range(-PI..PI);
            let len = if rng.random_bool(0.1) {
                rng.random_range(0.0..0.1)
            } else {
                rng.random_range(0.1..6.0)
            };
            let to = from + unit(rng.random_range(-PI..PI)) * len;
            cases.push(Case {
                kind: Kind::Translation,
                mv: Move {
                    from: Pose::new(from, yaw),
                    to: Pose::new(to, yaw),
                },
            });
        }
        for _ in 0..3 {
            let c = anywhere(rng);
            let ya = rng.random_range(-PI..PI);
            let yb = ya + rng.random_range(-PI..=PI);
            cases.push(Case {
                kind: Kind::Turn,
                mv: Move {
                    from: Pose::new(c, ya),
                    to: Pose::new(c, yb),
                },
            });
        }
        let from = anywhere(rng);
        let to = from + unit(rng.random_range(-PI..PI)) * rng.random_range(0.1..3.0);
        let ya = rng.random_range(-PI..PI);
        cases.push(Case {
            kind: Kind::Combined,
            mv: Move {
                from: Pose::new(from, ya),
                to: Pose::new(to, ya + rng.random_range(-PI..PI)),
            },
        });
        return Trial {
            spec,
            outline,
            fp,
            fp_kind,
            cases,
        };
    }
}

// ------------------------------------------------------------------------------------------
// The comparison.
// ------------------------------------------------------------------------------------------

/// Which collider a checker says the footprint comes within the margin of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Who {
    Border,
    Obstacle(usize),
    /// A collider that is neither (a mover, a border slab): always wrong here.
    Other,
}

/// A reported contact: with what and when.
#[derive(Debug, Clone, Copy)]
struct Reported {
    who: Who,
    t: f64,
}

/// The thing under test: the colliders within `margin` along the move.
type Checker = dyn Fn(&World, &Trial, &Move, f64) -> Vec<Reported>;

fn antnav_checker(world: &World, trial: &Trial, mv: &Move, margin: f64) -> Vec<Reported> {
    world
        .footprint_hits(&trial.fp, mv, margin)
        .iter()
        .map(|h| Reported {
            who: match h.collider {
                None => Who::Border,
                Some(c) => match world.tag(c) {
                    Some(ColliderTag::Obstacle(i)) => Who::Obstacle(i),
                    _ => Who::Other,
                },
            },
            t: h.t,
        })
        .collect()
}

/// A deliberately wrong checker: a move's two end poses only (by this test's own exact pose
/// distances), as a check that sampled nothing in between would be.
fn ends_only_checker(_: &World, trial: &Trial, mv: &Move, margin: f64) -> Vec<Reported> {
    let g = &trial.spec;
    let mut out = Vec::new();
    for (t, p) in [(0.0, mv.from), (1.0, mv.to)] {
        if pose_border(&trial.outline, p.at, p.yaw, g.w, g.h) <= margin {
            out.push(Reported {
                who: Who::Border,
                t,
            });
        }
        for (i, o) in g.obstacles.iter().enumerate() {
            if pose_obstacle(&trial.outline, p.at, p.yaw, o) <= margin {
                out.push(Reported {
                    who: Who::Obstacle(i),
                    t,
                });
            }
        }
    }
    out.sort_by_key(|r| match r.who {
        Who::Border => 0,
        Who::Obstacle(i) => i + 1,
        Who::Other => usize::MAX,
    });
    out.dedup_by_key(|r| r.who);
    out
}

/// The exact least distance of a translation or a turn to each collider (obstacles, then the
/// border, signed); `None` for a move that does both.
fn exact_per_collider(trial: &Trial, mv: &Move) -> Option<Vec<f64>> {
    let (g, fp) = (&trial.spec, &trial.outline);
    let (a, b) = (mv.from, mv.to);
    let mut out = Vec::with_capacity(g.obstacles.len() + 1);
    if a.yaw == b.yaw {
        for o in &g.obstacles {
            out.push(translation_obstacle(fp, a.at, b.at, a.yaw, o));
        }
        out.push(translation_border(fp, a.at, b.at, a.yaw, g.w, g.h));
    } else if a.at == b.at {
        for o in &g.obstacles {
            out.push(turn_obstacle(fp, a.at, a.yaw, b.yaw, o));
        }
        out.push(turn_border(fp, a.at, a.yaw, b.yaw, g.w, g.h));
    } else {
        return None;
    }
    Some(out)
}

/// The exact least distance over a sub-move [0, t] to collider `k` (the border is the last).
fn exact_until(trial: &Trial, mv: &Move, t: f64, k: usize) -> Option<f64> {
    let part = Move {
        from: mv.from,
        to: mv.at(t),
    };
    exact_per_collider(trial, &part).map(|d| d[k])
}

/// The distance at one pose to collider `k` (the border last, signed).
fn pose_distance(trial: &Trial, p: Pose, k: usize) -> f64 {
    let g = &trial.spec;
    if k == g.obstacles.len() {
        pose_border(&trial.outline, p.at, p.yaw, g.w, g.h)
    } else {
        pose_obstacle(&trial.outline, p.at, p.yaw, &g.obstacles[k])
    }
}

#[derive(Debug, Default)]
struct Stats {
    worlds: usize,
    moves: usize,
    cases: usize,
    hits: usize,
    clears: usize,
    grazes: usize,
    per_kind: Vec<(String, usize, usize, usize)>,
    collider_checks: usize,
    collider_grazes: usize,
    turn_only_clips: usize,
    /// Cases with the margin 10 tolerances above or below the least distance.
    tight_hits: usize,
    tight_clears: usize,
    clearance_checks: usize,
    first_contact_checks: usize,
    /// Worlds antnav refused to load (never expected).
    refused: usize,
    /// (what, the case): the case's world, footprint, move and margin, both answers.
    disagreements: Vec<(String, String)>,
    /// Time in antnav's footprint_hits (or the checker), footprint_clearance, this geometry.
    time_checker: f64,
    time_clearance: f64,
    time_mine: f64,
}

impl Stats {
    fn disagree(&mut self, what: &str, case: String) {
        self.disagreements.push((what.to_string(), case));
    }

    /// How many disagreements of each kind.
    fn tally(&self) -> Vec<(String, usize)> {
        let mut out: Vec<(String, usize)> = Vec::new();
        for (what, _) in &self.disagreements {
            match out.iter_mut().find(|e| &e.0 == what) {
                Some(e) => e.1 += 1,
                None => out.push((what.clone(), 1)),
            }
        }
        out
    }

    fn kind(&mut self, k: Kind) -> &mut (String, usize, usize, usize) {
        let name = format!("{k:?}");
        if let Some(i) = self.per_kind.iter().position(|e| e.0 == name) {
            &mut self.per_kind[i]
        } else {
            self.per_kind.push((name, 0, 0, 0));
            self.per_kind.last_mut().unwrap()
        }
    }
}

fn describe(trial: &Trial, case: &Case, margin: Option<f64>) -> String {
    format!(
        "--- world TOML:\n{}--- footprint ({}): Footprint::parse_nav2(\"{:?}\", 0.0) (its outline, \
         padding applied)\n--- move ({:?}): from ({:?}, {:?}, yaw {:?}) to ({:?}, {:?}, yaw {:?}){}",
        trial.spec.toml,
        trial.fp_kind,
        trial.outline.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
        case.kind,
        case.mv.from.at.x,
        case.mv.from.at.y,
        case.mv.from.yaw,
        case.mv.to.at.x,
        case.mv.to.at.y,
        case.mv.to.yaw,
        margin
            .map(|m| format!("; margin {m:?}"))
            .unwrap_or_default()
    )
}

/// Per-collider verdicts of this geometry: exact for translations and turns, the branch and
/// bound for combined moves.
fn expected(trial: &Trial, mv: &Move, margin: f64, band: f64) -> (Vec<Verdict>, Verdict) {
    let n = trial.spec.obstacles.len() + 1;
    if let Some(d) = exact_per_collider(trial, mv) {
        let each: Vec<Verdict> = d.iter().map(|&x| classify(x, margin, band)).collect();
        let least = d.iter().copied().fold(f64::INFINITY, f64::min);
        return (each, classify(least, margin, band));
    }
    let r = trial.outline.iter().map(|&p| norm(p)).fold(0.0, f64::max);
    let lip = dist(mv.from.at, mv.to.at) + r * (mv.to.yaw - mv.from.yaw).abs();
    let each: Vec<Verdict> = (0..n)
        .map(|k| {
            let f = |t: f64| pose_distance(trial, mv.at(t), k);
            decide(&f, lip, margin, band, 20_000)
        })
        .collect();
    let all = if each.contains(&Verdict::Hit) {
        Verdict::Hit
    } else if each.contains(&Verdict::Graze) {
        Verdict::Graze
    } else {
        Verdict::Clear
    };
    (each, all)
}

/// What a sweep checks.
#[derive(Clone, Copy)]
enum Under<'a> {
    /// A checker's hits at each margin; with `full`, also each hit's first contact.
    Hits { checker: &'a Checker, full: bool },
    /// antnav's footprint_clearance, on a sample of the moves.
    Clearance,
}

/// Run `worlds` seeded trials (the same worlds and moves for a seed, whatever is checked).
fn sweep(seed: u64, worlds: usize, under: Under) -> Stats {
    let (checker, full) = match under {
        Under::Hits { checker, full } => (Some(checker), full),
        Under::Clearance => (None, false),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut st = Stats::default();
    for wi in 0..worlds {
        let trial = random_trial(&mut rng);
        let world = match World::from_toml(&trial.spec.toml, None) {
            Ok(w) => w,
            Err(e) => {
                st.refused += 1;
                st.disagree(
                    "refused",
                    format!("antnav refused a world: {e}\n{}", trial.spec.toml),
                );
                continue;
            }
        };
        st.worlds += 1;
        // The graze band: 1e-7 of the world's size, 100 times antnav's tolerance.
        let band = 1e-7 * trial.spec.size();
        assert!((world.tolerance() * 100.0 - band).abs() <= 1e-12 * band);
        let n_obs = trial.spec.obstacles.len();
        let who_index = |w: Who| match w {
            Who::Border => Some(n_obs),
            Who::Obstacle(i) if i < n_obs => Some(i),
            _ => None,
        };
        let clock = Instant::now();
        let exacts: Vec<Option<Vec<f64>>> = trial
            .cases
            .iter()
            .map(|c| exact_per_collider(&trial, &c.mv))
            .collect();
        st.time_mine += clock.elapsed().as_secs_f64();
        // footprint_clearance is slow (tens of ms a move, up to a second where the least is 0,
        // a plateau its branch and bound cannot prune): one move every other world with a
        // positive least distance, taken in turn, and a move at 0 every 100th world.
        let least = |k: usize| {
            exacts[k]
                .as_ref()
                .map(|d| d.iter().copied().fold(f64::INFINITY, f64::min))
        };
        let n_cases = trial.cases.len();
        let order = || (0..n_cases).map(|k| (wi + k) % n_cases);
        let mut picks: Vec<usize> = order()
            .filter(|&k| least(k).is_some_and(|d| d > 0.0))
            .take(if wi % 2 == 0 { 1 } else { 0 })
            .collect();
        if wi % 100 == 0 {
            picks.extend(
                order()
                    .filter(|&k| least(k).is_some_and(|d| d <= 0.0))
                    .take(1),
            );
        }
        for (ci, case) in trial.cases.iter().enumerate() {
            st.moves += 1;
            let mv = &case.mv;
            let exact = exacts[ci].clone();
            // Clearance: antnav's includes the border and is clamped at 0.
            if checker.is_none()
                && picks.contains(&ci)
                && let Some(d) = &exact
            {
                let mine = d.iter().copied().fold(f64::INFINITY, f64::min).max(0.0);
                let clock = Instant::now();
                let (theirs, at) = world.footprint_clearance(&trial.fp, mv);
                st.time_clearance += clock.elapsed().as_secs_f64();
                st.clearance_checks += 1;
                let there = (0..=n_obs)
                    .map(|k| pose_distance(&trial, mv.at(at), k))
                    .fold(f64::INFINITY, f64::min)
                    .max(0.0);
                // Where the heading changes, antnav's least is a certified lower bound
                // (never above the truth) within the motion's bound over 2^12
                // (`motion::MAX_MIN_EVALS`); at a fixed heading, exact.
                let acc = if mv.from.yaw != mv.to.yaw {
                    (mv.from.at.distance(mv.to.at)
                        + trial.fp.circumscribed_radius() * (mv.to.yaw - mv.from.yaw).abs())
                        / 4096.0
                } else {
                    0.0
                };
                let value_ok = theirs <= mine + band + 1e-9 && theirs >= mine - acc - band - 1e-9;
                let time_ok = there >= theirs - band - 1e-9 && there <= theirs + acc + band + 1e-9;
                if !(value_ok && time_ok) {
                    let end = (0..=n_obs)
                        .map(|k| pose_distance(&trial, mv.to, k))
                        .fold(f64::INFINITY, f64::min)
                        .max(0.0);
                    st.disagree(
                        if value_ok && (end - theirs).abs() <= band + 1e-9 && at == 0.0 {
                            CLEARANCE_AT_END
                        } else if value_ok {
                            "clearance's time (the value right)"
                        } else {
                            "clearance's value"
                        },
                        format!(
                            "footprint_clearance {theirs:?} at t = {at:?} (this geometry's \
                             distance at that pose {there:?}, at t = 1 {end:?}); this \
                             geometry's least distance {mine:?}\n{}",
                            describe(&trial, case, None)
                        ),
                    );
                }
            }
            // Margins 0 and random, graze band 1e-7 of the size; and for a translation or a
            // turn that keeps clear, a tight one: 10 tolerances (1e-8 of the size) either side
            // of its least distance, graze band 5 tolerances.
            let tol = world.tolerance();
            let mut margins = vec![
                (0.0, band, false),
                (rng.random_range(0.01..0.6), band, false),
            ];
            if let Some(d) = &exact {
                let d = d.iter().copied().fold(f64::INFINITY, f64::min);
                let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                if d > 20.0 * tol {
                    margins.push((d + side * 10.0 * tol, 5.0 * tol, true));
                }
            }
            let Some(checker) = checker else {
                continue;
            };
            for (margin, case_band, tight) in margins {
                st.cases += 1;
                let clock = Instant::now();
                let (each, all) = expected(&trial, mv, margin, case_band);
                st.time_mine += clock.elapsed().as_secs_f64();
                let clock = Instant::now();
                let got = checker(&world, &trial, mv, margin);
                st.time_checker += clock.elapsed().as_secs_f64();
                let e = st.kind(case.kind);
                match all {
                    Verdict::Hit => e.1 += 1,
                    Verdict::Clear => e.2 += 1,
                    Verdict::Graze => e.3 += 1,
                }
                match all {
                    Verdict::Hit => st.hits += 1,
                    Verdict::Clear => st.clears += 1,
                    Verdict::Graze => st.grazes += 1,
                }
                if tight {
                    match all {
                        Verdict::Hit => st.tight_hits += 1,
                        Verdict::Clear => st.tight_clears += 1,
                        Verdict::Graze => {}
                    }
                }
                let reported_any = !got.is_empty();
                let right = all == Verdict::Graze || (all == Verdict::Hit) == reported_any;
                if !right {
                    st.disagree(
                        if got.is_empty() { "missed" } else { "spurious" },
                        format!(
                            "{}: this geometry says {all:?} (per collider, obstacles then the \
                         border: {each:?}{}), the checker reported {got:?}\n{}",
                            if got.is_empty() { "MISSED" } else { "SPURIOUS" },
                            exact
                                .as_ref()
                                .map(|d| format!("; least distances {d:?}"))
                                .unwrap_or_default(),
                            describe(&trial, case, Some(margin))
                        ),
                    );
                }
                // A turn that comes within the margin with both ends clear.
                if exact.is_some() && mv.from.at == mv.to.at && all == Verdict::Hit {
                    let end = |p: Pose| {
                        (0..=n_obs)
                            .map(|k| pose_distance(&trial, p, k))
                            .fold(f64::INFINITY, f64::min)
                    };
                    if end(mv.from) > margin + band && end(mv.to) > margin + band {
                        st.turn_only_clips += 1;
                    }
                }
                // Collider by collider.
                for (k, &v) in each.iter().enumerate() {
                    st.collider_checks += 1;
                    let reported = got.iter().any(|r| who_index(r.who) == Some(k));
                    let ok = match v {
                        Verdict::Hit => reported,
                        Verdict::Clear => !reported,
                        Verdict::Graze => {
                            st.collider_grazes += 1;
                            true
                        }
                    };
                    if !ok && all != Verdict::Graze && right {
                        // Counted once: the move's overall answer was right, this collider not.
                        st.disagree(
                            "collider",
                            format!(
                                "collider {} ({}): this geometry says {v:?}{}, the checker {}\n{}",
                                k,
                                if k == n_obs { "border" } else { "obstacle" },
                                exact
                                    .as_ref()
                                    .map(|d| format!(" (least distance {:?})", d[k]))
                                    .unwrap_or_default(),
                                if reported {
                                    "reported it"
                                } else {
                                    "did not report it"
                                },
                                describe(&trial, case, Some(margin))
                            ),
                        );
                    }
                }
                for r in &got {
                    let Some(k) = who_index(r.who) else {
                        st.disagree(
                            "other collider",
                            format!(
                                "a hit on a collider that is no obstacle nor the border: {r:?}\n{}",
                                describe(&trial, case, Some(margin))
                            ),
                        );
                        continue;
                    };
                    if !(0.0..=1.0).contains(&r.t) {
                        st.disagree(
                            "t outside [0, 1]",
                            format!(
                                "a hit's t = {:?} outside [0, 1]\n{}",
                                r.t,
                                describe(&trial, case, Some(margin))
                            ),
                        );
                        continue;
                    }
                    if !full || exact.is_none() || each[k] != Verdict::Hit {
                        continue;
                    }
                    // The first contact: within the margin at t, not before.
                    st.first_contact_checks += 1;
                    let at = pose_distance(&trial, mv.at(r.t), k);
                    let before = exact_until(&trial, mv, r.t, k).unwrap();
                    if at > margin + band || (r.t > 0.0 && before < margin - band) {
                        st.disagree(
                            "first contact",
                            format!(
                                "first contact with collider {k} at t = {:?}: this geometry's \
                             distance there {at:?}, least before it {before:?}\n{}",
                                r.t,
                                describe(&trial, case, Some(margin))
                            ),
                        );
                    }
                }
            }
        }
    }
    st
}

fn report(name: &str, st: &Stats, secs: f64) {
    println!(
        "{name}: {} worlds, {} moves, {} (move, margin) cases in {secs:.1} s: {} within the \
         margin, {} clear, {} grazes skipped; {} collider verdicts ({} grazes); {} turn-only \
         clips; tight margins (10 tolerances off the least distance): {} within, {} clear; {} \
         clearance checks; {} first-contact checks; {} disagreements",
        st.worlds,
        st.moves,
        st.cases,
        st.hits,
        st.clears,
        st.grazes,
        st.collider_checks,
        st.collider_grazes,
        st.turn_only_clips,
        st.tight_hits,
        st.tight_clears,
        st.clearance_checks,
        st.first_contact_checks,
        st.disagreements.len()
    );
    for (k, h, c, g) in &st.per_kind {
        println!("  {k}: {h} within, {c} clear, {g} grazes");
    }
    println!(
        "  time: checker {:.1} s, footprint_clearance {:.1} s, this geometry {:.1} s",
        st.time_checker, st.time_clearance, st.time_mine
    );
    for (what, n) in st.tally() {
        println!("  disagreements: {n} {what}");
    }
}

/// How many worlds a sweep runs: the environment variable `name` (more, or fewer to try
/// something), else `default`.
pub(crate) fn sweep_count(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// How many worlds the motion sweeps run: 2,000, or FOOTPRINT_SWEEP_WORLDS.
fn sweep_worlds() -> usize {
    sweep_count("FOOTPRINT_SWEEP_WORLDS", 2000)
}

/// The first few disagreements of each kind, in full.
fn print_disagreements(st: &Stats) {
    for (what, _) in st.tally() {
        for (_, d) in st.disagreements.iter().filter(|d| d.0 == what).take(3) {
            println!("DISAGREEMENT ({what})\n{d}\n");
        }
    }
}

#[test]
fn footprint_hits_agree_with_the_independent_geometry() {
    let t0 = Instant::now();
    let worlds = sweep_worlds();
    let st = sweep(
        35,
        worlds,
        Under::Hits {
            checker: &antnav_checker,
            full: true,
        },
    );
    report(
        "footprint_hits vs exact geometry",
        &st,
        t0.elapsed().as_secs_f64(),
    );
    print_disagreements(&st);
    assert_eq!(st.refused, 0);
    assert!(st.worlds >= worlds);
    assert!(st.hits >= 300 && st.clears >= 300);
    // Both outcomes, in the hundreds, for each kind of move made at random.
    for kind in ["Translation", "Turn", "Combined"] {
        let e = st.per_kind.iter().find(|e| e.0 == kind).unwrap();
        assert!(e.1 >= 100 && e.2 >= 100, "{e:?}");
    }
    assert!(st.tight_hits >= 100 && st.tight_clears >= 100);
    assert!(st.turn_only_clips >= 50, "{}", st.turn_only_clips);
    assert!(
        st.grazes * 100 <= st.cases,
        "too many grazes: {}",
        st.grazes
    );
    assert!(
        st.disagreements.is_empty(),
        "{} disagreements (the first of each kind above): {:?}",
        st.disagreements.len(),
        st.tally()
    );
}

/// footprint_clearance's value on a sample of the same worlds' translations and turns (one
/// move every other world, one whose least is 0 every 100th: it is slow), and its time.
#[test]
fn footprint_clearance_agrees_with_the_independent_geometry() {
    let t0 = Instant::now();
    let st = sweep(35, sweep_worlds(), Under::Clearance);
    report(
        "footprint_clearance vs exact geometry",
        &st,
        t0.elapsed().as_secs_f64(),
    );
    print_disagreements(&st);
    assert!(st.clearance_checks >= 900, "{}", st.clearance_checks);
    // Its time where the least is at the move's end is wrong (the value right): shown by
    // footprint_clearance_gives_the_time_of_its_least, counted here apart from the rest,
    // which must be none.
    let others: Vec<_> = st
        .disagreements
        .iter()
        .filter(|d| d.0 != CLEARANCE_AT_END)
        .collect();
    assert!(
        others.is_empty(),
        "{} disagreements (the first of each kind above): {:?}",
        others.len(),
        st.tally()
    );
}

/// What the sweep finds in footprint_clearance's time: t = 0 for a least at t = 1.
const CLEARANCE_AT_END: &str = "clearance's time: t = 0 given for a least at t = 1";

/// footprint_clearance's time is where its least distance is: here the end of a drive towards
/// the wall (no obstacles). Found by the sweep: it starts from (least of the ends, t = 0) and
/// replaces it only by a strictly smaller distance, so a least at t = 1 is reported at t = 0.
#[test]
fn footprint_clearance_gives_the_time_of_its_least() {
    let world = World::from_toml(
        "name = 'empty'\nwidth = 10\nheight = 10\ncell = 0.5\nstart = [1, 1]\ngoal = [9, 9]\n",
        None,
    )
    .unwrap();
    let fp = Footprint::rectangle(1.0, 1.0).unwrap();
    let drive = Move {
        from: Pose::new(v2(5.0, 5.0), 0.0),
        to: Pose::new(v2(8.0, 5.0), 0.0),
    };
    let (d, t) = world.footprint_clearance(&fp, &drive);
    // 10 - 8.5 from the right wall at the end, 4.5 at the start.
    assert!(close(d, 1.5), "{d}");
    let there = pose_border(&rect_outline(1.0, 1.0), drive.at(t).at, 0.0, 10.0, 10.0);
    assert!(
        close(there, d),
        "footprint_clearance says {d} at t = {t}, where the distance is {there}"
    );
}

/// The sweep can fail: a checker that looks at a turn's two ends only is caught, on the
/// turns that touch only on the way round.
#[test]
fn the_sweep_catches_a_checker_of_the_ends_only() {
    let st = sweep(
        36,
        150,
        Under::Hits {
            checker: &ends_only_checker,
            full: false,
        },
    );
    report("ends-only checker", &st, 0.0);
    assert!(st.turn_only_clips >= 10, "{}", st.turn_only_clips);
    // Every turn that touches only on the way round is a move it missed.
    let missed_turns = st
        .disagreements
        .iter()
        .filter(|d| {
            d.0 == "missed"
                && ["(Turn)", "(ClipTurn)", "(WallTurn)"]
                    .iter()
                    .any(|k| d.1.contains(&format!("--- move {k}")))
        })
        .count();
    assert!(
        missed_turns >= st.turn_only_clips,
        "{missed_turns} turns missed for {} turn-only clips",
        st.turn_only_clips
    );
    // Only misses (of moves, and of colliders on moves whose answer was right), never a
    // report of something clear.
    assert!(
        st.disagreements
            .iter()
            .all(|d| d.0 == "missed" || (d.0 == "collider" && d.1.contains("did not report it"))),
        "{:?}",
        st.tally()
    );
}

/// footprint_clearance of a long turn finds its least: a 3 x 0.2 footprint, its origin near
/// one end, turning 162 degrees about a point 1.58 below the top wall swings its long arm
/// within 0.839 of a polygon; footprint_hits sees it (within a margin of 1), but
/// footprint_clearance says 1.249 (the top wall's distance). Found by the sweep; the same
/// branch and bound run here on this test's distances gives 1.2490027194172733 at t =
/// 0.6660339832305908 (antnav's figures to the last digit) when it stops at 100,000
/// evaluations, the cap of antnav's `lipschitz_min` (MAX_ADVANCE_STEPS), and 0.839 after
/// 159,807 without it: the cap drops the part of the turn not yet searched.
#[test]
fn footprint_clearance_of_a_long_turn_finds_its_least() {
    let points = [
        v2(11.413578616439862, 11.949280732034282),
        v2(10.507488948236048, 11.944742676481813),
        v2(10.509701464876159, 11.502981123509262),
        v2(10.701061588127306, 11.503939530718078),
        v2(10.702218943601087, 11.272856454473581),
        v2(11.416948488553757, 11.276436102817234),
    ];
    let toml = world_toml(
        18.0,
        16.0,
        v2(11.7, 2.4),
        v2(10.9, 3.7),
        &[toml_poly(&points)],
    );
    let world = World::from_toml(&toml, None).unwrap();
    let fp = Footprint::parse_nav2(
        "[[0.31667929503798353, 0.1], [-2.6833207049620165, 0.1], \
         [-2.6833207049620165, -0.1], [0.31667929503798353, -0.1]]",
        0.0,
    )
    .unwrap();
    let c = v2(13.92799117071681, 14.418904257612123);
    let (ya, yb) = (-0.005698282174652292, 2.8205268473604113);
    let turn = Move {
        from: Pose::new(c, ya),
        to: Pose::new(c, yb),
    };
    let ol = fp.outline();
    let obstacle = turn_obstacle(ol, c, ya, yb, &Geom::Poly(points.to_vec()));
    let border = turn_border(ol, c, ya, yb, 18.0, 16.0);
    assert!((obstacle - 0.8392045896386).abs() < 1e-9, "{obstacle}");
    assert!((border - 1.2490027194172).abs() < 1e-9, "{border}");
    // footprint_hits finds the polygon within a margin of 1.
    let hits = world.footprint_hits(&fp, &turn, 1.0);
    assert!(
        hits.iter().any(|h| h.collider.is_some()),
        "footprint_hits: {hits:?}"
    );
    let (d, t) = world.footprint_clearance(&fp, &turn);
    // A certified lower bound, within the turn's bound over 2^12 (see the sweep).
    let acc = fp.circumscribed_radius() * (yb - ya).abs() / 4096.0;
    assert!(
        d <= obstacle + world.tolerance() && d >= obstacle - acc - world.tolerance(),
        "footprint_clearance says {d} (at t = {t}); the polygon comes within {obstacle}, which \
         footprint_hits agrees is within 1"
    );
}

// ------------------------------------------------------------------------------------------
// Every planner's paths, driven by the footprint (issue #35).
// ------------------------------------------------------------------------------------------

/// A wall across the world at `x0` (thickness `t`) with one gap `[gy, gy + g]`.
#[derive(Debug, Clone, Copy)]
struct Door {
    gy: f64,
    g: f64,
}

/// A world for the planners: a footprint robot with a safety, obstacles, start and goal.
struct PlanWorld {
    w: f64,
    h: f64,
    obstacles: Vec<Geom>,
    outline: Vec<Vec2>,
    fp_kind: &'static str,
    safety: f64,
    start: Vec2,
    goal: Vec2,
    door: Option<Door>,
    toml: String,
}

impl PlanWorld {
    fn size(&self) -> f64 {
        self.w.max(self.h)
    }
}

/// A point whose disc of `r` keeps clear of every obstacle and the border, by this geometry.
fn free_point_for(
    rng: &mut ChaCha8Rng,
    (xlo, xhi): (f64, f64),
    h: f64,
    r: f64,
    obstacles: &[Geom],
) -> Option<Vec2> {
    if xhi - xlo < 2.0 * r + 0.1 || h < 2.0 * r + 0.1 {
        return None;
    }
    (0..200).find_map(|_| {
        let p = v2(
            rng.random_range(xlo + r + 0.05..xhi - r - 0.05),
            rng.random_range(r + 0.05..h - r - 0.05),
        );
        let clear = obstacles.iter().all(|o| match o {
            Geom::Poly(q) => point_region(p, q) > r + 0.02,
            Geom::Circle(c, rad) => dist(p, *c) - rad > r + 0.02,
        });
        clear.then_some(p)
    })
}

fn plan_world_toml(pw: &PlanWorld, cell: f64, tomls: &[String]) -> String {
    let mut s = format!(
        "name = 'fp-plan'\nwidth = {:?}\nheight = {:?}\ncell = {cell:?}\nstart = [{:?}, {:?}]\n\
         goal = [{:?}, {:?}]\n[robot]\nfootprint = [",
        pw.w, pw.h, pw.start.x, pw.start.y, pw.goal.x, pw.goal.y
    );
    for (i, p) in pw.outline.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        let _ = write!(s, "[{:?}, {:?}]", p.x, p.y);
    }
    let _ = writeln!(s, "]\nsafety = {:?}", pw.safety);
    for o in tomls {
        s.push('\n');
        s.push_str(o);
    }
    s
}

/// A random small world for the planners; a third of them a wall with a door narrower than
/// the disc round the footprint (grown by safety) and wider than the footprint across its
/// heading (grown by safety), start on one side and goal on the other.
fn random_plan_world(rng: &mut ChaCha8Rng) -> PlanWorld {
    loop {
        let w = rng.random_range(8.0..12.0f64).round();
        let h = rng.random_range(8.0..12.0f64).round();
        let cell = if rng.random_bool(0.5) { 0.25 } else { 0.5 };
        let (pts, fp_kind) = random_footprint(rng);
        let Ok(fp) = Footprint::polygon(&pts, 0.0) else {
            continue;
        };
        let outline = fp.outline().to_vec();
        let safety = rng.random_range(0.001..0.2);
        let r_out = outline.iter().map(|&p| norm(p)).fold(0.0, f64::max);
        let r_in = fp.inscribed_radius();
        let (ylo, yhi) = outline
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.y), b.max(p.y)));
        let across = yhi - ylo;
        let mut tomls = Vec::new();
        let mut obstacles = Vec::new();
        let mut door = None;
        let (mut left, mut right) = ((0.0, w), (0.0, w));
        if rng.random_bool(1.0 / 3.0) {
            let (lo, hi) = (across + 2.0 * safety + 0.15, 2.0 * (r_out + safety) - 0.05);
            if lo >= hi {
                continue;
            }
            let g = rng.random_range(lo..hi);
            if g + 2.0 > h {
                continue;
            }
            let gy = rng.random_range(1.0..h - 1.0 - g);
            let x0 = (w / 2.0).round();
            let t = rng.random_range(0.2..0.5);
            for (y0, y1) in [(0.0, gy), (gy + g, h)] {
                let c = v2(x0, (y0 + y1) / 2.0);
                let size = v2(t, y1 - y0);
                tomls.push(toml_rect(c, size, 0.0));
                obstacles.push(rect_geom(c, size, 0.0));
            }
            let mouth = v2(x0, gy + g / 2.0);
            for _ in 0..rng.random_range(0..3usize) {
                let (t, g) = random_obstacle(rng, w, h);
                let far = match &g {
                    Geom::Poly(q) => point_region(mouth, q),
                    Geom::Circle(c, r) => dist(mouth, *c) - r,
                };
                if far > r_out + 1.0 {
                    tomls.push(t);
                    obstacles.push(g);
                }
            }
            door = Some(Door { gy, g });
            left = (0.0, x0 - t / 2.0);
            right = (x0 + t / 2.0, w);
        } else {
            for _ in 0..rng.random_range(1..6usize) {
                let (t, g) = random_obstacle(rng, w, h);
                tomls.push(t);
                obstacles.push(g);
            }
        }
        // The planner's end check needs the disc inside the footprint (grown by safety);
        // most ends get room for the disc round it, so that few worlds are searched in vain.
        let r = if rng.random_bool(0.25) { r_in } else { r_out } + safety;
        let (Some(start), Some(goal)) = (
            free_point_for(rng, left, h, r, &obstacles),
            free_point_for(rng, right, h, r, &obstacles),
        ) else {
            continue;
        };
        let (start, goal) = if rng.random_bool(0.5) {
            (start, goal)
        } else {
            (goal, start)
        };
        let mut pw = PlanWorld {
            w,
            h,
            obstacles,
            outline,
            fp_kind,
            safety,
            start,
            goal,
            door,
            toml: String::new(),
        };
        pw.toml = plan_world_toml(&pw, cell, &tomls);
        return pw;
    }
}

/// The least distance, by this geometry, from the footprint to any obstacle or the border
/// (signed) over the moves of `poses` (each a translation or a turn in place), with the
/// move where it is least; `Err` for a move that does both.
fn poses_clearance(pw: &PlanWorld, poses: &[Pose]) -> Result<(f64, usize), String> {
    let fp = &pw.outline;
    let mut best = (f64::INFINITY, 0);
    for (i, mv) in antnav::world::motion::moves_of(poses).iter().enumerate() {
        let (a, b) = (mv.from, mv.to);
        let d = if a.yaw == b.yaw {
            pw.obstacles
                .iter()
                .map(|o| translation_obstacle(fp, a.at, b.at, a.yaw, o))
                .fold(
                    translation_border(fp, a.at, b.at, a.yaw, pw.w, pw.h),
                    f64::min,
                )
        } else if a.at == b.at {
            pw.obstacles
                .iter()
                .map(|o| turn_obstacle(fp, a.at, a.yaw, b.yaw, o))
                .fold(turn_border(fp, a.at, a.yaw, b.yaw, pw.w, pw.h), f64::min)
        } else {
            return Err(format!("move {i} drives and turns at once: {mv:?}"));
        };
        if d < best.0 {
            best = (d, i);
        }
    }
    Ok(best)
}

/// Whether the footprint keeps `safety` (less 1e-9 of the world's size) along `poses`.
fn poses_safe(pw: &PlanWorld, poses: &[Pose]) -> Result<bool, String> {
    poses_clearance(pw, poses).map(|(d, _)| d >= pw.safety - 1e-9 * pw.size())
}

const ALGOS: [(antnav::planner::Algo, &str); 4] = [
    (antnav::planner::Algo::Haco, "haco"),
    (antnav::planner::Algo::Astar, "astar"),
    (antnav::planner::Algo::Thetastar, "thetastar"),
    (antnav::planner::Algo::Optimal, "optimal"),
];
const STAGES: [&str; 3] = ["circumscribed", "inscribed", "lattice"];

/// 2,000 seeded small worlds (`FOOTPRINT_PLAN_WORLDS` to change), the algorithm cycling over
/// haco, astar, thetastar and optimal: every path found, turned into moves by the heading
/// rule (face along each segment, turn in place the shorter way at corners), keeps the
/// footprint `safety` (less 1e-9 of the world's size) from every obstacle and the border by
/// this file's exact translation and turn distances. Safety is drawn from [0.001, 0.2): an
/// obstacle's distance is 0 when they overlap, so a margin of 0 could not tell overlap from
/// touching. A third of the worlds are a wall with a door narrower than the disc round the
/// footprint, which only the inscribed or lattice stage can pass.
#[test]
fn every_planner_returns_paths_the_footprint_drives_safely() {
    let worlds = sweep_count("FOOTPRINT_PLAN_WORLDS", 2000);
    let t0 = Instant::now();
    let mut rng = ChaCha8Rng::seed_from_u64(0x35_0002);
    // Per algorithm: found, no path, found per stage, seconds.
    let mut found = [0usize; 4];
    let mut no_path = [0usize; 4];
    let mut by_stage = [[0usize; 3]; 4];
    let mut secs = [0f64; 4];
    let mut why_none: std::collections::BTreeMap<String, usize> = Default::default();
    let (mut doors, mut door_narrow, mut door_none, mut door_wide) = (0, 0, 0, 0);
    let mut fp_kinds: std::collections::BTreeMap<&str, usize> = Default::default();
    let (mut unsafe_paths, mut bad) = (Vec::new(), Vec::new());
    let mut negative: Option<(PlanWorld, Vec<Vec2>)> = None;
    let (mut none_secs, mut slowest) = (0.0, (0.0, 0, ""));
    for wi in 0..worlds {
        let pw = random_plan_world(&mut rng);
        let world = World::from_toml(&pw.toml, None)
            .unwrap_or_else(|e| panic!("antnav refused a world: {e}\n{}", pw.toml));
        world.check_endpoint(pw.start, "start").unwrap();
        world.check_endpoint(pw.goal, "goal").unwrap();
        *fp_kinds.entry(pw.fp_kind).or_default() += 1;
        let k = wi % 4;
        let (algo, name) = ALGOS[k];
        let config = antnav::PlanConfig {
            algo,
            ..antnav::PlanConfig::default()
        };
        let t = Instant::now();
        let outcome = antnav::Planner::new(&world, config)
            .unwrap()
            .plan(pw.start, pw.goal);
        let took = t.elapsed().as_secs_f64();
        secs[k] += took;
        if outcome.is_err() {
            none_secs += took;
        }
        if took > slowest.0 {
            slowest = (took, wi, name);
        }
        doors += usize::from(pw.door.is_some());
        let plan = match outcome {
            Ok(p) => p,
            Err(e) => {
                no_path[k] += 1;
                door_none += usize::from(pw.door.is_some());
                let kind = format!("{e}");
                let kind = kind.split(':').next().unwrap_or("").to_string();
                *why_none.entry(format!("{name}: {kind}")).or_default() += 1;
                continue;
            }
        };
        found[k] += 1;
        let points = plan.path.points.clone();
        let poses = antnav::world::motion::poses_of(&points, None);
        let triples: Vec<[f64; 3]> = poses.iter().map(|p| p.to_triple()).collect();
        if plan.report.poses != triples {
            bad.push(format!(
                "world {wi} ({name}): report.poses {:?} != the rule's {triples:?}",
                plan.report.poses
            ));
        }
        let stage = plan
            .report
            .footprint
            .as_ref()
            .and_then(|f| f.stage)
            .and_then(|s| STAGES.iter().position(|&x| x == s));
        match stage {
            Some(s) => {
                by_stage[k][s] += 1;
                if pw.door.is_some() {
                    if s > 0 {
                        door_narrow += 1;
                    } else {
                        door_wide += 1;
                    }
                }
            }
            None => bad.push(format!(
                "world {wi} ({name}): report.footprint {:?}",
                plan.report.footprint
            )),
        }
        match poses_clearance(&pw, &poses) {
            Ok((d, i)) if d < pw.safety - 1e-9 * pw.size() => unsafe_paths.push(format!(
                "world {wi}, algo {name}, stage {:?}: the footprint comes within {d} of a \
                 collider (safety {}) on move {i} of {:?}\npath: {points:?}\nworld:\n{}",
                plan.report.footprint.as_ref().and_then(|f| f.stage),
                pw.safety,
                antnav::world::motion::moves_of(&poses).get(i),
                pw.toml
            )),
            Ok(_) => {}
            Err(e) => bad.push(format!("world {wi} ({name}): {e}")),
        }
        if negative.is_none() && pw.door.is_some() && stage.is_some_and(|s| s > 0) {
            negative = Some((pw, points));
        }
    }
    let total = t0.elapsed().as_secs_f64();
    println!("{worlds} worlds in {total:.1} s; footprints {fp_kinds:?}");
    for (k, (_, name)) in ALGOS.iter().enumerate() {
        println!(
            "  {name:>9}: {} found ({} circumscribed, {} inscribed, {} lattice), {} no path, \
             {:.1} s",
            found[k], by_stage[k][0], by_stage[k][1], by_stage[k][2], no_path[k], secs[k]
        );
    }
    println!("  no path: {why_none:?}, {none_secs:.1} s; slowest plan {slowest:?}");
    println!(
        "  door worlds: {doors}; through stage inscribed/lattice {door_narrow}, \
         circumscribed {door_wide}, no path {door_none}"
    );
    println!("  unsafe paths: {}", unsafe_paths.len());
    for u in unsafe_paths.iter().take(3) {
        println!("UNSAFE {u}\n");
    }
    for b in bad.iter().take(5) {
        println!("BAD {b}");
    }
    assert!(
        bad.is_empty(),
        "{} reports disagree with the rule",
        bad.len()
    );
    assert!(
        unsafe_paths.is_empty(),
        "{} paths the footprint does not drive safely",
        unsafe_paths.len()
    );
    assert_eq!(
        found.iter().sum::<usize>() + no_path.iter().sum::<usize>(),
        worlds
    );
    if worlds >= 2000 {
        assert!(
            door_narrow >= 50,
            "only {door_narrow} door worlds found a path through stage inscribed/lattice"
        );
    }

    // The check can fail: the door path shifted along the wall by the door's width, so that
    // it crosses the wall where the wall is.
    let (pw, points) = negative.expect("a door path through stage inscribed or lattice");
    let door = pw.door.unwrap();
    let dy = if door.gy + 2.0 * door.g <= pw.h - 0.5 {
        door.g
    } else {
        -door.g
    };
    let shifted: Vec<Vec2> = points.iter().map(|&p| p + v2(0.0, dy)).collect();
    let poses = antnav::world::motion::poses_of(&shifted, None);
    assert!(
        !poses_safe(&pw, &poses).unwrap(),
        "the shifted path passes the check: {shifted:?}\n{}",
        pw.toml
    );
    let poses = antnav::world::motion::poses_of(&points, None);
    assert!(poses_safe(&pw, &poses).unwrap());
}

// ------------------------------------------------------------------------------------------
// Simulated runs: every contact recorded, none made up, clearance exact.
// ------------------------------------------------------------------------------------------

/// The least distance from the footprint to obstacle `k` (the border last) over the step
/// between two trajectory samples, the pose linear in time between them (the heading the
/// shorter way round), as the simulation's own between-step check takes it: `Hit`, `Clear`
/// or `Graze` (within the band, or not settled in the budget) by the Lipschitz bound.
fn step_verdict(trial: &Trial, a: Pose, b: Pose, k: usize, band: f64) -> Verdict {
    let r = trial.outline.iter().map(|p| norm(*p)).fold(0.0, f64::max);
    let dyaw = antnav::world::motion::wrap(b.yaw - a.yaw);
    let at = |t: f64| Pose::new(a.at + (b.at - a.at) * t, a.yaw + dyaw * t);
    let f = |t: f64| pose_distance(trial, at(t), k);
    decide(&f, dist(a.at, b.at) + r * dyaw.abs(), 0.0, band, 4096)
}

#[derive(Debug, Default)]
struct RunStats {
    runs: usize,
    steps: usize,
    /// Runs whose first contact the independent geometry finds (some on a turn in place).
    contacts: usize,
    turning_contacts: usize,
    border_contacts: usize,
    /// Contacts recorded where the solver held the footprint within 1e-6 of the size off.
    held_off: usize,
    missed: Vec<String>,
    spurious: Vec<String>,
    clearance: Vec<String>,
    grazes: usize,
}

/// Drive the trial's footprint along a path that ignores the obstacles (start, one or two
/// random waypoints, goal) or one that turns in place at the trial's clipping turn, until
/// the first collision, and hold the run to this file's geometry.
fn check_run(seed: u64, st: &mut RunStats) {
    let (trial, o) = drive_trial(seed);
    judge_run(seed, &trial, &o, st);
}

/// The trial of `seed` and its run (see [`check_run`]).
fn drive_trial(seed: u64) -> (Trial, antnav::SimOutcome) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let trial = random_trial(&mut rng);
    let g = &trial.spec;
    let mut world = World::from_toml(&g.toml, None).expect("the trial's world loads");
    world.spec.robot = world.spec.robot.clone().with_footprint(trial.fp.clone());
    let inside = |p: Vec2| v2(p.x.clamp(0.3, g.w - 0.3), p.y.clamp(0.3, g.h - 0.3));
    let points = if rng.random_bool(0.5) {
        // Up to the clipping turn's centre along its first heading, then away along its last.
        let c = &trial.cases[0].mv;
        let l = rng.random_range(1.0..3.0);
        vec![
            inside(c.from.at - unit(c.from.yaw) * l),
            c.from.at,
            inside(c.from.at + unit(c.to.yaw) * l),
        ]
    } else {
        let mut pts = vec![world.spec.start];
        for _ in 0..rng.random_range(1..3usize) {
            pts.push(v2(
                rng.random_range(0.3..g.w - 0.3),
                rng.random_range(0.3..g.h - 0.3),
            ));
        }
        pts.push(world.spec.goal);
        pts
    };
    // Long steps in half the runs: the robot moves a good part of its size between two
    // samples, so the motion between them is what has to be checked.
    let dt = if rng.random_bool(0.5) {
        0.2
    } else {
        1.0 / 60.0
    };
    let cfg = antnav::SimConfig {
        dt,
        stop_on_collision: true,
        max_time: Some(60.0),
        ..antnav::SimConfig::default()
    };
    let path = antnav::Path::new(points);
    let o = antnav::Simulation::new(&mut world, &path, cfg).run();
    (trial, o)
}

/// Hold the run `o` of `trial` to this file's geometry (see [`check_run`]).
fn judge_run(seed: u64, trial: &Trial, o: &antnav::SimOutcome, st: &mut RunStats) {
    let g = &trial.spec;
    let band = 1e-9 * g.size();
    st.runs += 1;
    let tr = &o.trajectory;
    st.steps += tr.len().saturating_sub(1);
    let first = o.collisions.iter().find(|c| !c.moving);
    let colliders = g.obstacles.len() + 1;
    let name = |k: usize| {
        if k == g.obstacles.len() {
            "border".to_string()
        } else {
            format!("#{k}")
        }
    };
    let pose = |s: &antnav::sim::Sample| Pose::new(v2(s.x, s.y), s.heading);
    for (i, s) in tr.iter().enumerate() {
        // The sample's clearance against the truth, until the first contact.
        if first.is_none_or(|c| s.t < c.t) {
            let truth = (0..colliders)
                .map(|k| pose_distance(trial, pose(s), k))
                .fold(f64::INFINITY, f64::min);
            if truth > band && (s.clearance - truth).abs() > band {
                st.clearance.push(format!(
                    "seed {seed}: at t = {} the run says clearance {} where it is {truth}",
                    s.t, s.clearance
                ));
            }
        }
        if i == 0 {
            continue;
        }
        let (a, b) = (pose(&tr[i - 1]), pose(s));
        let verdicts: Vec<Verdict> = (0..colliders)
            .map(|k| step_verdict(trial, a, b, k, band))
            .collect();
        st.grazes += verdicts.iter().filter(|v| **v == Verdict::Graze).count();
        if let Some(k) = verdicts.iter().position(|v| *v == Verdict::Hit) {
            // The footprint meets collider k in this step: the run must have recorded a
            // contact by the step's end.
            st.contacts += 1;
            st.turning_contacts += (dist(a.at, b.at) < 1e-3
                && antnav::world::motion::wrap(b.yaw - a.yaw) != 0.0)
                as usize;
            st.border_contacts += (k == g.obstacles.len()) as usize;
            if first.is_none_or(|c| c.t > s.t + 1e-9) {
                st.missed.push(format!(
                    "seed {seed} ({}): the footprint meets {} between t = {} and {} \
                     ({a:?} -> {b:?}); the run recorded {:?}",
                    trial.fp_kind,
                    name(k),
                    tr[i - 1].t,
                    s.t,
                    first.map(|c| (c.t, &c.obstacle))
                ));
            }
            return;
        }
        if let Some(c) = first
            && c.t <= s.t + 1e-9
        {
            // The run says contact here: the geometry must not prove the step clear of the
            // collider it names.
            let k = (0..colliders).find(|&k| name(k) == c.obstacle);
            // Driven into an obstacle or the border, the robot is stopped by rapier's contact
            // solver a hair before touching (1e-8 to 2e-7 here): a contact, recorded, that
            // this geometry sees as a gap. Within 1e-6 of the world's size it is counted as
            // held off, not made up.
            if let Some(k) = k
                && verdicts[k] == Verdict::Clear
                && pose_distance(trial, b, k) <= 1e-6 * g.size()
            {
                st.held_off += 1;
                return;
            }
            if k.is_none_or(|k| verdicts[k] == Verdict::Clear) {
                st.spurious.push(format!(
                    "seed {seed} ({}): the run records {} at t = {} where the footprint \
                     stays clear of it ({a:?} -> {b:?}; {:?} at the step's ends, clearance {})",
                    trial.fp_kind,
                    c.obstacle,
                    c.t,
                    k.map(|k| (pose_distance(trial, a, k), pose_distance(trial, b, k))),
                    s.clearance
                ));
            }
            return;
        }
    }
}

/// Seeded simulated runs of random footprints (`FOOTPRINT_RUN_WORLDS`, default 100; 2,000
/// in BENCHMARKS.md) on this file's random worlds, on paths that cross obstacles or turn in
/// place where a corner cuts through one, half of them at a step of 0.2 s: the first step in which this geometry finds the
/// footprint touching an obstacle or the border must have a collision recorded by its end
/// (no contact missed between steps), a recorded collision must not be proved clear (but
/// where rapier's solver stopped the robot within 1e-6 of the world's size of it, counted),
/// and every sample's clearance before it is exact within 1e-9 of the world's size.
#[test]
fn simulated_runs_record_every_contact_of_the_footprint() {
    let runs = sweep_count("FOOTPRINT_RUN_WORLDS", 100) as u64;
    let t0 = Instant::now();
    let mut st = RunStats::default();
    for seed in 0..runs {
        check_run(0x35_0003 + seed, &mut st);
    }
    eprintln!(
        "{} runs, {} steps, {} first contacts ({} turning in place, {} the border), \
         {} held off by the solver, {} grazes skipped; missed {}, spurious {}, clearance off \
         {}; {:.1} s",
        st.runs,
        st.steps,
        st.contacts,
        st.turning_contacts,
        st.border_contacts,
        st.held_off,
        st.grazes,
        st.missed.len(),
        st.spurious.len(),
        st.clearance.len(),
        t0.elapsed().as_secs_f64()
    );
    for m in st
        .missed
        .iter()
        .chain(&st.spurious)
        .chain(&st.clearance)
        .take(10)
    {
        eprintln!("  {m}");
    }
    assert!(st.missed.is_empty() && st.spurious.is_empty() && st.clearance.is_empty());
    // The sweep must reach the cases it is for: contacts, some of them turning in place.
    assert!(
        st.contacts * 4 >= st.runs,
        "{} contacts in {} runs",
        st.contacts,
        st.runs
    );
    assert!(
        st.turning_contacts > 0,
        "no contact was made turning in place"
    );
}

/// The run check catches a run that lies: the same runs with their collisions dropped are
/// found to have missed contacts, a collision made up at the start of a run that stays clear
/// of everything there is found spurious, and a clearance moved by a thousandth is found off.
#[test]
fn the_run_check_catches_missed_made_up_and_wrong_contacts() {
    let (mut missed, mut spurious, mut clearance) = (0, 0, 0);
    for seed in 0..40u64 {
        let (trial, o) = drive_trial(0x35_0003 + seed);
        let mut dropped = o.clone();
        dropped.collisions.clear();
        let mut st = RunStats::default();
        judge_run(seed, &trial, &dropped, &mut st);
        missed += st.missed.len();
        // A collision with obstacle #0 at the first step, where the footprint keeps a
        // clearance of a tenth at least from everything.
        if o.trajectory.len() > 2 && o.trajectory[1].clearance > 0.1 {
            let mut made_up = o.clone();
            made_up.collisions.insert(
                0,
                antnav::sim::Collision {
                    t: o.trajectory[1].t,
                    x: o.trajectory[1].x,
                    y: o.trajectory[1].y,
                    obstacle: "#0".into(),
                    moving: false,
                    relative_speed: 0.0,
                },
            );
            let mut st = RunStats::default();
            judge_run(seed, &trial, &made_up, &mut st);
            spurious += st.spurious.len();
        }
        let mut off = o.clone();
        if let Some(s) = off.trajectory.get_mut(1) {
            s.clearance += 1e-3;
        }
        let mut st = RunStats::default();
        judge_run(seed, &trial, &off, &mut st);
        clearance += st.clearance.len();
    }
    assert!(missed > 0, "dropping every collision went unnoticed");
    assert!(spurious > 0, "a made-up collision went unnoticed");
    assert!(
        clearance > 0,
        "a clearance off by a thousandth went unnoticed"
    );
}
