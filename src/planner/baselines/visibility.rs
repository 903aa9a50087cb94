//! The exact Euclidean shortest path for the disc robot: the reduced visibility graph over
//! the obstacles grown by radius + safety.

use pathfinding::prelude::dijkstra;

use super::UNIT;
use crate::math::Vec2;
use crate::planner::{LineOfSight, Problem};
use crate::world::Shape;

/// Arcs are replaced by polygons circumscribing them with at most this angle per side.
pub const ARC_STEP: f32 = std::f32::consts::TAU / 64.0;

/// The relative error bound of [`optimal_path`]: the polygons circumscribe the grown
/// obstacles, so the path is never shorter than the true optimum and at most this much longer
/// (1 / cos(ARC_STEP / 2) - 1 = 0.12 %, plus 0.02 % for the small outward push that keeps
/// grazing segments in sight of parry's f32 tests): 0.14 % in all.
pub fn optimal_error_bound() -> f64 {
    1.0 / (ARC_STEP as f64 / 2.0).cos() - 1.0 + 2e-4
}

/// Visibility graphs beyond this many vertices are not built. A grown rectangle takes 4 arcs
/// of 18 vertices (72), a grown circle 64; with the bitangent filter below, the edges tested
/// grow with the pairs of obstacles, not of vertices.
pub const MAX_VISIBILITY_VERTICES: usize = 20_000;

/// The corner a ring vertex stands for: the part's corner and its two neighbours on the part
/// (`None` on a circle).
type CornerOf = Option<(Vec2, Vec2, Vec2)>;

/// The obstacles grown by `r` as rings of vertices, counter-clockwise, each with its corner:
/// each ring is the polygon circumscribing one convex part grown by `r` (see
/// [`optimal_error_bound`]), pushed out by `eps` more.
fn grown_rings_by_corner(shape: &Shape, r: f32, eps: f32) -> Vec<Vec<(Vec2, CornerOf)>> {
    let push = 1.0 + 1e-4;
    let arc = |c: Vec2, a0: f32, sweep: f32, out: &mut Vec<Vec2>| {
        if r <= 0.0 {
            // A point robot: the corner itself, nudged outwards along the bisector.
            let mid = a0 + sweep / 2.0;
            out.push(c + Vec2::new(mid.cos(), mid.sin()) * eps);
            return;
        }
        let k = (sweep / ARC_STEP).ceil().max(1.0) as usize;
        let step = sweep / k as f32;
        let rr = r / (step / 2.0).cos() * push + eps;
        // Circumscribing polygon: the two ends on the arc, and between them a vertex at
        // each half step, where the tangents at two whole steps meet (k of them: with one
        // fewer, the side from the last one to the end cut into the grown corner).
        out.push(c + Vec2::new(a0.cos(), a0.sin()) * (r * push + eps));
        for m in 1..=k {
            let a = a0 + step * (m as f32 - 0.5);
            out.push(c + Vec2::new(a.cos(), a.sin()) * rr);
        }
        let a1 = a0 + sweep;
        out.push(c + Vec2::new(a1.cos(), a1.sin()) * (r * push + eps));
    };
    let convex: Vec<Vec<Vec2>> = match shape {
        Shape::Circle { center, radius } => {
            let rr = radius + r;
            let k = 64;
            let step = std::f32::consts::TAU / k as f32;
            let rad = rr / (step / 2.0).cos() * push + eps;
            return vec![
                crate::world::circle_points(*center, rad, k)
                    .into_iter()
                    .map(|v| (v, None))
                    .collect(),
            ];
        }
        Shape::Rectangle {
            center,
            size,
            angle_deg,
        } => vec![crate::world::rectangle_corners(*center, *size, *angle_deg).to_vec()],
        Shape::Polygon { points } => crate::world::convex_parts(points).unwrap_or_default(),
    };
    let mut rings = Vec::new();
    for part in convex {
        let mut hull = rapier2d::parry::transformation::convex_hull(&part);
        let area2: f32 = (0..hull.len())
            .map(|i| hull[i].perp_dot(hull[(i + 1) % hull.len()]))
            .sum();
        if area2 < 0.0 {
            hull.reverse();
        }
        let n = hull.len();
        let mut ring = Vec::new();
        for i in 0..n {
            let (prev, cur, next) = (hull[(i + n - 1) % n], hull[i], hull[(i + 1) % n]);
            // Outward normals of the two edges meeting at `cur` (hull is counter-clockwise).
            let e0 = (cur - prev).normalize_or_zero();
            let e1 = (next - cur).normalize_or_zero();
            let n0 = Vec2::new(e0.y, -e0.x);
            let n1 = Vec2::new(e1.y, -e1.x);
            let a0 = n0.y.atan2(n0.x);
            let mut sweep = n1.y.atan2(n1.x) - a0;
            while sweep < 0.0 {
                sweep += std::f32::consts::TAU;
            }
            let mut arc_points = Vec::new();
            arc(cur, a0, sweep, &mut arc_points);
            ring.extend(arc_points.into_iter().map(|v| (v, Some((prev, cur, next)))));
        }
        rings.push(ring);
    }
    rings
}

/// Whether `cur` (with neighbours `prev`, `next` on its convex part, counter-clockwise) is a
/// convex corner of the union of all obstacles: just past it along both of its edges, and
/// diagonally out, there must be free space. A corner where a neighbouring cell or part goes
/// on (a grid map's rectangles, a polygon's convex pieces) is no corner a shortest path
/// wraps: the grown union's convex arcs are all centred on the union's convex corners.
fn union_corner(
    world: &crate::world::World,
    prev: Vec2,
    cur: Vec2,
    next: Vec2,
    delta: f32,
) -> bool {
    let (e0, e1) = (
        (cur - prev).normalize_or_zero(),
        (next - cur).normalize_or_zero(),
    );
    let (n0, n1) = (Vec2::new(e0.y, -e0.x), Vec2::new(e1.y, -e1.x));
    let d = delta
        .min(0.25 * cur.distance(prev))
        .min(0.25 * cur.distance(next));
    let free = |p: Vec2| world.clearance(p) > 0.0;
    // On each edge's line just past the corner: outside this part (it is convex), on the
    // boundary of a neighbour that goes on in line (a grid map's next cell), inside one that
    // overlaps. Only a neighbour rejects the corner; rounding can only keep one too many.
    free(cur + e0 * d) && free(cur - e1 * d) && free(cur + (n0 + n1).normalize_or_zero() * d)
}

/// A vertex of the visibility graph and its two neighbours on its ring (none for the start
/// and the goal).
struct Corner {
    at: Vec2,
    ring: Option<(Vec2, Vec2)>,
}

impl Corner {
    /// Whether a shortest path can leave this corner towards `to`: the line from it to `to`
    /// must not cut into the ring there (both neighbours on one side). A path through a corner
    /// that is not tangent there could be shortened, so such edges never lie on an optimum;
    /// skipping them leaves the bitangents of the reduced visibility graph.
    fn tangent_towards(&self, to: Vec2) -> bool {
        let Some((prev, next)) = self.ring else {
            return true;
        };
        let d = to - self.at;
        let (a, b) = (d.perp_dot(prev - self.at), d.perp_dot(next - self.at));
        let tol = 1e-6 * d.length() * (prev - self.at).length().max((next - self.at).length());
        !(a > tol && b < -tol || a < -tol && b > tol)
    }
}

/// The Euclidean shortest path for the disc robot: Dijkstra over the visibility graph of
/// the start, the goal and the corners of the obstacles grown by radius + safety, every edge
/// tested by the exact line of sight. `Err` says why it was not built.
pub fn optimal_path(p: &Problem) -> Result<Option<Vec<Vec2>>, String> {
    visibility_graph_path(&p.los, p.start, p.goal, MAX_VISIBILITY_VERTICES)
}

/// [`optimal_path`] without a [`Problem`]: needs only the exact line of sight, so it also
/// runs where the grid joins no route (tests check "no path" proofs with it).
pub fn visibility_graph_path(
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
    max_vertices: usize,
) -> Result<Option<Vec<Vec2>>, String> {
    visibility_graph(los, start, goal, max_vertices, true)
}

/// [`visibility_graph_path`] with every corner in free space a vertex, the union's convex
/// corners or not: slower, for checking that the filter loses no path.
pub fn visibility_graph_path_all_corners(
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
    max_vertices: usize,
) -> Result<Option<Vec<Vec2>>, String> {
    visibility_graph(los, start, goal, max_vertices, false)
}

fn visibility_graph(
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
    max_vertices: usize,
    union_corners_only: bool,
) -> Result<Option<Vec<Vec2>>, String> {
    let world = los.world;
    let r = los.radius();
    let (w, h) = (world.spec.width, world.spec.height);
    let org = world.origin;
    // The corners stand a little off the grown obstacles: parry's f32 tests need a margin to
    // see a segment that grazes a grown corner as clear. It is a few rounding steps of the
    // largest coordinate, not a share of the world's size (which made the path 2 % long in a
    // 10,000 m world, and left a 1e6 x 60 world's corridor without a corner).
    let extent = (org.abs() + Vec2::new(w, h)).max_element();
    // 1e-3 stays above parry's 1e-4 disc for a point robot, whose segments graze corners
    // pushed out along their bisectors.
    let eps = 16.0 * f32::EPSILON * extent + 1e-3;
    let mut verts = vec![
        Corner {
            at: start,
            ring: None,
        },
        Corner {
            at: goal,
            ring: None,
        },
    ];
    // How far past a corner its test points stand (see `union_corner`).
    let delta = (1e-3 * world.spec.cell).max(64.0 * f32::EPSILON * extent);
    let mut corner_ok: std::collections::HashMap<[u32; 4], bool> = Default::default();
    for (_, o) in world.active_obstacles() {
        for ring in grown_rings_by_corner(&o.shape, r, eps) {
            let n = ring.len();
            for i in 0..n {
                let (v, corner) = ring[i];
                // Only corners in free space, inside the world, matter, and of those only
                // the union's convex corners.
                let l = v - org;
                if !(l.x > r && l.y > r && l.x < w - r && l.y < h - r && world.clearance(v) > r) {
                    continue;
                }
                if let Some((prev, cur, next)) = corner
                    && union_corners_only
                    && !*corner_ok
                        .entry([cur.x, cur.y, prev.x, prev.y].map(f32::to_bits))
                        .or_insert_with(|| union_corner(world, prev, cur, next, delta))
                {
                    continue;
                }
                verts.push(Corner {
                    at: v,
                    ring: (n >= 3).then(|| (ring[(i + n - 1) % n].0, ring[(i + 1) % n].0)),
                });
            }
        }
        if verts.len() > max_vertices {
            return Err(format!(
                "more than {max_vertices} vertices of grown obstacles: too many for the \
                 visibility graph"
            ));
        }
    }
    let n = verts.len();
    let mut adj: Vec<Vec<(usize, u64)>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in (i + 1)..n {
            let (a, b) = (verts[i].at, verts[j].at);
            if verts[i].tangent_towards(b) && verts[j].tangent_towards(a) && los.clear(a, b) {
                let c = (a.distance(b) as f64 * UNIT) as u64;
                adj[i].push((j, c));
                adj[j].push((i, c));
            }
        }
    }
    let found = dijkstra(&0usize, |&i| adj[i].clone(), |&i| i == 1);
    Ok(found.map(|(ids, _)| ids.iter().map(|&i| verts[i].at).collect()))
}
