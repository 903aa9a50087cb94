//! Baselines beside HACO, with the same output: grid A*, any-angle Theta*, and the exact
//! Euclidean shortest path (issue #6).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use pathfinding::prelude::dijkstra;

use crate::grid::CellId;
use crate::math::Vec2;
use crate::planner::moves::DIRS8;
use crate::planner::{LineOfSight, Problem};
use crate::world::Shape;

/// Scale of the integer costs: 1e-9 world units, so ordering is exact to rounding.
const UNIT: f64 = 1e9;

fn step_len(cell: f32, dir: usize) -> f64 {
    let (di, dj) = DIRS8[dir];
    if di != 0 && dj != 0 {
        cell as f64 * std::f64::consts::SQRT_2
    } else {
        cell as f64
    }
}

/// The cells of the shortest 8-connected grid path (no corner cutting) between the start
/// and goal cells: the Moving AI octile optimum.
pub fn astar_cells(p: &Problem) -> Option<Vec<CellId>> {
    astar_cells_with(p, |c, d| p.grid.step(c, d))
}

/// Grid A* over the steps `step(cell, octant)` allows: the grid's own ([`astar_cells`]) or
/// only those the exact disc clears too (the colony's safety net).
///
/// Flat arrays indexed by cell and one binary heap, nothing allocated per node: on a
/// 2000 x 2000 grid the generic `pathfinding::astar` (a hash map of visited nodes and a
/// vector of successors per expansion) took three times as long. Costs in f64; among equal
/// f the deeper node is expanded first, which settles long straight corridors without
/// expanding their ties. The octile heuristic is consistent, so a node is closed once.
pub fn astar_cells_with(
    p: &Problem,
    step: impl Fn(CellId, usize) -> Option<CellId>,
) -> Option<Vec<CellId>> {
    let g = p.grid;
    let n = g.len();
    let (gi, gj) = g.coords(p.goal_cell);
    let (gi, gj) = (gi as i64, gj as i64);
    let cell = g.cell as f64;
    let cols = g.cols;
    // Rounded down a little, so it never overestimates.
    let h = |c: CellId| -> f64 {
        let (i, j) = ((c % cols) as i64, (c / cols) as i64);
        let dx = (i - gi).unsigned_abs() as f64;
        let dy = (j - gj).unsigned_abs() as f64;
        (dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)) * cell * (1.0 - 1e-12)
    };
    let mut cost = vec![f64::INFINITY; n];
    let mut parent = vec![u32::MAX; n];
    let mut closed = vec![false; n];
    // (f, inverted g, cell): non-negative f64s order like their bit patterns.
    let mut heap: BinaryHeap<Reverse<(u64, u64, u32)>> = BinaryHeap::new();
    let s = p.start_cell;
    cost[s] = 0.0;
    parent[s] = s as u32;
    heap.push(Reverse((h(s).to_bits(), u64::MAX, s as u32)));
    while let Some(Reverse((_, _, c))) = heap.pop() {
        let c = c as usize;
        if closed[c] {
            continue;
        }
        closed[c] = true;
        if c == p.goal_cell {
            return Some(trace_back(&parent, c));
        }
        let gc = cost[c];
        for d in 0..8 {
            let Some(nb) = step(c, d) else {
                continue;
            };
            if closed[nb] {
                continue;
            }
            let ng = gc + step_len(g.cell, d);
            if ng < cost[nb] {
                cost[nb] = ng;
                parent[nb] = c as u32;
                heap.push(Reverse((
                    (ng + h(nb)).to_bits(),
                    u64::MAX - ng.to_bits(),
                    nb as u32,
                )));
            }
        }
    }
    None
}

/// Grid A*: start, the cell centres, goal.
pub fn astar_path(p: &Problem) -> Option<Vec<Vec2>> {
    let cells = astar_cells(p)?;
    Some(with_ends(
        p,
        cells.iter().map(|&c| p.grid.center(c)).collect(),
    ))
}

/// The colony's safety net: grid A* whose every edge the exact disc clears, so a user never
/// gets "no path" where the grid has one; start, cell centres, goal.
pub fn exact_grid_path(p: &Problem) -> Option<Vec<Vec2>> {
    exact_grid_path_until(p, None).unwrap_or(None)
}

/// [`exact_grid_path`] that gives up at `deadline` (`Err`): the clock is read every 4,096
/// steps; past it no step is offered, so the search empties its open list and stops.
pub fn exact_grid_path_until(
    p: &Problem,
    deadline: Option<std::time::Instant>,
) -> Result<Option<Vec<Vec2>>, super::haco::adjust::TimedOut> {
    let calls = std::cell::Cell::new(0usize);
    let late = std::cell::Cell::new(false);
    let found = astar_cells_with(p, |c, d| {
        if let Some(limit) = deadline {
            calls.set(calls.get() + 1);
            if late.get()
                || (calls.get().is_multiple_of(4096) && std::time::Instant::now() >= limit)
            {
                late.set(true);
                return None;
            }
        }
        p.safe_step(c, d)
    });
    if late.get() {
        return Err(super::haco::adjust::TimedOut);
    }
    let Some(cells) = found else {
        return Ok(None);
    };
    Ok(Some(with_ends(
        p,
        cells.iter().map(|&c| p.grid.center(c)).collect(),
    )))
}

/// The cells from the search's root (its own parent) to `end`, following `parent`.
fn trace_back(parent: &[u32], end: CellId) -> Vec<CellId> {
    let mut cells = vec![end];
    let mut k = end;
    while parent[k] as usize != k {
        k = parent[k] as usize;
        cells.push(k);
    }
    cells.reverse();
    cells
}

fn with_ends(p: &Problem, mid: Vec<Vec2>) -> Vec<Vec2> {
    let mut pts = Vec::with_capacity(mid.len() + 2);
    pts.push(p.start);
    pts.extend(mid);
    pts.push(p.goal);
    pts.dedup();
    pts
}

/// Lazy Theta* (Nash, Koenig and Tovey 2010): A* whose nodes take their grand-parent as
/// parent, assuming it in sight, and check that sight once, when the node is expanded; where
/// it fails, the best closed grid neighbour becomes the parent. Theta* checks sight for
/// every neighbour of every expansion; the lazy form checks once per expansion.
///
/// Sight is the exact line of sight of the colony's adjusting, kept to the grid's free
/// cells ([`LineOfSight::clear_in_free_cells`]): the clearance field proves most of a
/// segment clear in a few leaps; each piece next to an obstacle is refused if it crosses a
/// blocked cell, else tested by parry. Every segment of the path is exact-safe. (A walk of
/// all the cells first cost more than it saved on open maps: 98.5 % of the sight checks on a
/// 2000 x 2000 map passed it, 250 cells each on average.) Nodes are
/// opened along the grid's steps; a step a node keeps as its edge must be exact-safe
/// ([`Problem::safe_step`]), checked lazily as sight is, so most of the steps never need an
/// exact test (measured on a 512 x 512 maze: checking every step of every expansion was
/// 40 % of the search).
pub fn thetastar_path(p: &Problem) -> Option<Vec<Vec2>> {
    let g = p.grid;
    let n = g.len();
    let goal_c = g.center(p.goal_cell);
    let mut gcost = vec![f64::INFINITY; n];
    let mut parent = vec![u32::MAX; n];
    let mut closed = vec![false; n];
    let mut heap: BinaryHeap<Reverse<(u64, u32)>> = BinaryHeap::new();
    let s = p.start_cell;
    gcost[s] = 0.0;
    parent[s] = s as u32;
    let dist = |a: CellId, b: CellId| g.center(a).distance(g.center(b)) as f64;
    let key = |c: CellId, gc: f64| -> u64 { (gc + g.center(c).distance(goal_c) as f64).to_bits() };
    let in_sight = |a: CellId, b: CellId| -> bool {
        let ((ai, aj), (bi, bj)) = (g.coords(a), g.coords(b));
        let (di, dj) = (bi as i64 - ai as i64, bj as i64 - aj as i64);
        if di.abs() <= 1 && dj.abs() <= 1 {
            // A grid step: its exact verdict is cached.
            let dir = DIRS8.iter().position(|&d| d == (di as i32, dj as i32));
            return dir.is_some_and(|d| p.safe_step(a, d).is_some());
        }
        p.los.clear_in_free_cells(g.center(a), g.center(b))
    };
    heap.push(Reverse((key(s, 0.0), s as u32)));
    while let Some(Reverse((_, c))) = heap.pop() {
        let c = c as usize;
        if closed[c] {
            continue;
        }
        let pc = parent[c] as usize;
        if pc != c && !in_sight(pc, c) {
            // The assumed parent is out of sight: the best closed neighbour joined to c by
            // an exact-safe step instead.
            let mut best = (f64::INFINITY, usize::MAX);
            for d in 0..8 {
                if let Some(nb) = p.safe_step(c, d)
                    && closed[nb]
                {
                    let via = gcost[nb] + step_len(g.cell, d);
                    if via < best.0 {
                        best = (via, nb);
                    }
                }
            }
            if best.1 == usize::MAX {
                // No safe way in yet: open again if a later node offers one.
                gcost[c] = f64::INFINITY;
                parent[c] = u32::MAX;
                continue;
            }
            gcost[c] = best.0;
            parent[c] = best.1 as u32;
        }
        closed[c] = true;
        if c == p.goal_cell {
            let cells = trace_back(&parent, c);
            return Some(with_ends(p, cells.iter().map(|&c| g.center(c)).collect()));
        }
        let pc = parent[c] as usize;
        for d in 0..8 {
            // The grid's steps; whether the exact disc clears the one a node keeps is
            // checked when it is expanded (`in_sight`, or the safe step to its new parent).
            let Some(nb) = g.step(c, d) else {
                continue;
            };
            if closed[nb] {
                continue;
            }
            let cand = gcost[pc] + dist(pc, nb);
            if cand < gcost[nb] {
                gcost[nb] = cand;
                parent[nb] = pc as u32;
                heap.push(Reverse((key(nb, cand), nb as u32)));
            }
        }
    }
    None
}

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
