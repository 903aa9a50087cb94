//! The exact Euclidean shortest path for the disc robot: the reduced visibility graph over
//! the obstacles grown by radius + safety.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::view::View;
use crate::grid::Grid;
use crate::math::Vec2;
use crate::planner::{Budget, LineOfSight, Problem};
use crate::world::Shape;

/// Arcs are replaced by polygons circumscribing them with at most this angle per side.
pub(crate) const ARC_STEP: f64 = std::f64::consts::TAU / 64.0;

/// The relative error bound of [`optimal_path`]: the polygons circumscribe the grown
/// obstacles, so the path is never shorter than the true optimum and at most this much longer
/// (1 / cos(ARC_STEP / 2) - 1 = 0.12 %, plus 0.02 % for the small outward push that keeps
/// grazing segments in sight of parry's f64 tests): 0.14 % in all.
pub fn optimal_error_bound() -> f64 {
    1.0 / (ARC_STEP / 2.0).cos() - 1.0 + 2e-4
}

/// Visibility graphs beyond this many vertices are not built (about 60 bytes each with the
/// search's arrays: 60 MB). A grown rectangle takes 4 arcs of 18 vertices (72), a grown
/// circle 64; only the union's convex corners count (a grid map's cells that meet do not).
/// The search asks the exact line of sight only of the vertices it expands and the corners
/// they may see, so time grows with the map's corners in sight, not with their pairs.
pub const MAX_VISIBILITY_VERTICES: usize = 1_000_000;

/// The corner a ring vertex stands for: the part's corner and its two neighbours on the part
/// (`None` on a circle).
type CornerOf = Option<(Vec2, Vec2, Vec2)>;

/// The obstacles grown by `r` as rings of vertices, counter-clockwise, each with its corner:
/// each ring is the polygon circumscribing one convex part grown by `r` (see
/// [`optimal_error_bound`]), pushed out by `eps` more.
fn grown_rings_by_corner(shape: &Shape, r: f64, eps: f64) -> Vec<Vec<(Vec2, CornerOf)>> {
    let push = 1.0 + 1e-4;
    let arc = |c: Vec2, a0: f64, sweep: f64, out: &mut Vec<Vec2>| {
        if r <= 0.0 {
            // A point robot: the corner itself, nudged outwards along the bisector.
            let mid = a0 + sweep / 2.0;
            out.push(c + Vec2::new(mid.cos(), mid.sin()) * eps);
            return;
        }
        let k = (sweep / ARC_STEP).ceil().max(1.0) as usize;
        let step = sweep / k as f64;
        let rr = r / (step / 2.0).cos() * push + eps;
        // Circumscribing polygon: the two ends on the arc, and between them a vertex at
        // each half step, where the tangents at two whole steps meet (k of them: with one
        // fewer, the side from the last one to the end cut into the grown corner).
        out.push(c + Vec2::new(a0.cos(), a0.sin()) * (r * push + eps));
        for m in 1..=k {
            let a = a0 + step * (m as f64 - 0.5);
            out.push(c + Vec2::new(a.cos(), a.sin()) * rr);
        }
        let a1 = a0 + sweep;
        out.push(c + Vec2::new(a1.cos(), a1.sin()) * (r * push + eps));
    };
    let convex: Vec<Vec<Vec2>> = match shape {
        Shape::Circle { center, radius } => {
            let rr = radius + r;
            let k = 64;
            let step = std::f64::consts::TAU / k as f64;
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
        let area2: f64 = (0..hull.len())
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
                sweep += std::f64::consts::TAU;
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
    delta: f64,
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

/// The Euclidean shortest path for the disc robot: A* over the visibility graph of the
/// start, the goal and the corners of the obstacles grown by radius + safety, every edge
/// tested by the exact line of sight. `Err` says why it was not built or not finished.
pub fn optimal_path(p: &Problem) -> Result<Option<Vec<Vec2>>, String> {
    optimal_path_until(p, &Budget::unlimited())
}

/// [`optimal_path`] that gives up at `budget` (`--time-limit`): `Err` then, a refusal,
/// never a claim that there is no path.
pub fn optimal_path_until(p: &Problem, budget: &Budget) -> Result<Option<Vec<Vec2>>, String> {
    let verts = graph_vertices(&p.los, p.start, p.goal, MAX_VISIBILITY_VERTICES, true)?;
    shortest_path(&p.los, &verts, budget)
}

/// [`optimal_path`] without a [`Problem`]: needs only the exact line of sight, so it also
/// runs where the grid joins no route (tests check "no path" proofs with it).
pub fn visibility_graph_path(
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
    max_vertices: usize,
) -> Result<Option<Vec<Vec2>>, String> {
    visibility_graph(los, start, goal, max_vertices, true, &Budget::unlimited())
}

/// [`visibility_graph_path`] that gives up (`Err`) when `budget` is spent: the ladder's
/// last resort within the plan's budget.
pub fn visibility_graph_path_within(
    los: &LineOfSight,
    (start, goal): (Vec2, Vec2),
    max_vertices: usize,
    budget: &Budget,
) -> Result<Option<Vec<Vec2>>, String> {
    visibility_graph(los, start, goal, max_vertices, true, budget)
}

/// [`visibility_graph_path`] with every corner in free space a vertex, the union's convex
/// corners or not: slower, for checking that the filter loses no path.
pub fn visibility_graph_path_all_corners(
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
    max_vertices: usize,
) -> Result<Option<Vec<Vec2>>, String> {
    visibility_graph(los, start, goal, max_vertices, false, &Budget::unlimited())
}

fn visibility_graph(
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
    max_vertices: usize,
    union_corners_only: bool,
    budget: &Budget,
) -> Result<Option<Vec<Vec2>>, String> {
    let verts = graph_vertices(los, start, goal, max_vertices, union_corners_only)?;
    shortest_path(los, &verts, budget)
}

/// The visibility graph's vertices: the start (0), the goal (1), and the corners of the
/// grown obstacles' rings in free space inside the world (only the union's convex ones if
/// `union_corners_only`); `Err` over `max_vertices`.
fn graph_vertices(
    los: &LineOfSight,
    start: Vec2,
    goal: Vec2,
    max_vertices: usize,
    union_corners_only: bool,
) -> Result<Vec<Corner>, String> {
    let world = los.world;
    let r = los.radius();
    let (w, h) = (world.spec.width, world.spec.height);
    let org = world.origin;
    // The corners stand a little off the grown obstacles: parry's f64 tests need a margin to
    // see a segment that grazes a grown corner as clear. It is a few rounding steps of the
    // largest coordinate, not a share of the world's size (which made the path 2 % long in a
    // 10,000 m world, and left a 1e6 x 60 world's corridor without a corner).
    let extent = (org.abs() + Vec2::new(w, h)).max_element();
    // 1e-3 stays above parry's 1e-4 disc for a point robot, whose segments graze corners
    // pushed out along their bisectors.
    let eps = 16.0 * f64::EPSILON * extent + 1e-3;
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
    let delta = (1e-3 * world.spec.cell).max(64.0 * f64::EPSILON * extent);
    let mut corner_ok: std::collections::HashMap<[u64; 4], bool> = Default::default();
    // Whether a corner stands in free space: the grid's clearance of the cell's centre
    // decides where it is more than half a diagonal from the disc's radius (clearances are
    // 1-Lipschitz; a cell that holds no clear point at all fails `may_be_free`), parry
    // elsewhere, sparing most of the distance queries.
    let grid = los.grid;
    let half_diag = (0.5 * std::f64::consts::SQRT_2 + 1e-3) * grid.cell;
    let clear_of = |v: Vec2| {
        if let Some(id) = grid.cell_of(v) {
            if !grid.may_be_free(id) {
                return false;
            }
            if grid.clearance(id) - half_diag > r {
                return true;
            }
        }
        world.clearance(v) > r
    };
    for (_, o) in world.active_obstacles() {
        for ring in grown_rings_by_corner(&o.shape, r, eps) {
            let n = ring.len();
            for i in 0..n {
                let (v, corner) = ring[i];
                // Only corners in free space, inside the world, matter, and of those only
                // the union's convex corners.
                let l = v - org;
                if !(l.x > r && l.y > r && l.x < w - r && l.y < h - r && clear_of(v)) {
                    continue;
                }
                if let Some((prev, cur, next)) = corner
                    && union_corners_only
                    && !*corner_ok
                        .entry([cur.x, cur.y, prev.x, prev.y].map(f64::to_bits))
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
    Ok(verts)
}

/// A vertex's sweep gives up after examining one cell per this many vertices of the graph
/// (see [`shortest_path`]): a sweep's cell costs a few times a vertex's bitangent test.
/// 4 was the best of the settings tried on mazes, rooms, cities and worlds of shapes.
const VERTICES_PER_SWEPT_CELL: usize = 4;

/// A* over the visibility graph of `verts` (vertex 0 the start, 1 the goal), its edges
/// found as each vertex is expanded: the bitangents to vertices not yet closed, tested by
/// the exact line of sight when they come off the heap. The candidates of
/// a vertex are the vertices in the cells it may see ([`View`]: the sweep costs the
/// cells in sight, short on mazes, rooms and cluttered maps), or every vertex where the
/// sweep runs past a cell per [`VERTICES_PER_SWEPT_CELL`] vertices (long sight over open
/// space, few corners: the worlds of shapes). Both are supersets of the vertices in
/// sight, so the graph is the one of every bitangent pair and the path as short; but only
/// the vertices A* expands pay, instead of every pair of corners (quadratic).
///
/// `Err` where `budget` passed, the heap outgrew [`MAX_WAITING_EDGES`] (memory stays
/// bounded) or more than [`MAX_OFFERS`] candidates were offered (time stays bounded): a
/// refusal, not a claim that no path exists.
fn shortest_path(
    los: &LineOfSight,
    verts: &[Corner],
    budget: &Budget,
) -> Result<Option<Vec<Vec2>>, String> {
    let limits = Limits {
        sweep_cells: verts.len() / VERTICES_PER_SWEPT_CELL,
        offers: MAX_OFFERS,
        waiting: MAX_WAITING_EDGES,
    };
    shortest_path_within(los, verts, limits, budget)
}

/// The search's bounds: cells per sweep before it gives up (see
/// [`VERTICES_PER_SWEPT_CELL`]), candidates offered and edges waiting before it refuses.
#[derive(Clone, Copy)]
struct Limits {
    sweep_cells: usize,
    offers: u64,
    waiting: usize,
}

/// At most this many edges wait on the search's heap (24 bytes each: 384 MB).
pub(crate) const MAX_WAITING_EDGES: usize = 16_000_000;

/// At most this many corners are offered as candidate edges in one search (some seconds),
/// so that the search ends without `--time-limit` too, even on a lattice of discs whose
/// corners each see thousands of others; the Moving AI and Nav2 maps stay below.
pub(crate) const MAX_OFFERS: u64 = 1 << 28;

/// [`shortest_path`] within `limits`.
fn shortest_path_within(
    los: &LineOfSight,
    verts: &[Corner],
    limits: Limits,
    budget: &Budget,
) -> Result<Option<Vec<Vec2>>, String> {
    let grid = los.grid;
    let n = verts.len();
    // The vertices by cell, for the sweep: `in_cell[first[c]..first[c + 1]]`.
    let (first, in_cell) = vertices_by_cell(grid, verts);
    let mut view = View::new(grid);
    let goal = verts[1].at;
    let h = |i: usize| verts[i].at.distance(goal);
    let mut parent = vec![u32::MAX; n];
    let mut closed = vec![false; n];
    // The vertex whose expansion last offered an edge to each vertex: a sweep that gave up
    // and the pass over every vertex after it offer each edge once.
    let mut offered = vec![u32::MAX; n];
    // Entries (f, g, vertex, parent): the edge to the parent is tested only when the entry
    // comes off the heap (lazy weighted A*, Cohen, Phillips and Likhachev 2014). A vertex
    // is closed by its first entry whose edge is clear; with a consistent heuristic that
    // entry has the least cost of any clear edge from a closed vertex, as in A*, so the
    // path is the graph's shortest. Most offered edges never come off (their f is over the
    // optimum), and the exact tests are most of the time.
    let mut heap = BinaryHeap::new();
    heap.push(Reverse((h(0).to_bits(), 0f64.to_bits(), 0u32, u32::MAX)));
    let mut pops = 0u32;
    let mut offers = 0u64;
    while let Some(Reverse((_, g_bits, u, from))) = heap.pop() {
        pops = pops.wrapping_add(1);
        limits.check(offers, pops, heap.len(), budget)?;
        let u = u as usize;
        if closed[u] || (from != u32::MAX && !los.clear(verts[from as usize].at, verts[u].at)) {
            continue;
        }
        closed[u] = true;
        parent[u] = from;
        if u == 1 {
            return Ok(Some(path_back(&parent, verts)));
        }
        let (at, gu) = (verts[u].at, f64::from_bits(g_bits));
        let mut offer = |v: usize| {
            offers += 1;
            if closed[v] || offered[v] == u as u32 {
                return;
            }
            let b = verts[v].at;
            // The tangency at `u` first: no square root, and it rejects most corners.
            if !verts[u].tangent_towards(b) || !verts[v].tangent_towards(at) {
                return;
            }
            offered[v] = u as u32;
            let t = gu + at.distance(b);
            heap.push(Reverse((
                (t + h(v)).to_bits(),
                t.to_bits(),
                v as u32,
                u as u32,
            )));
        };
        let swept = view.sweep_within(at, limits.sweep_cells, |c| {
            for &v in &in_cell[first[c] as usize..first[c + 1] as usize] {
                offer(v as usize);
            }
        });
        if !swept {
            (0..n).for_each(offer);
        }
    }
    Ok(None)
}

/// The vertices by grid cell: `in_cell[first[c]..first[c + 1]]` are those in cell c (a
/// vertex off the grid is in none).
fn vertices_by_cell(grid: &Grid, verts: &[Corner]) -> (Vec<u32>, Vec<u32>) {
    let cells: Vec<u32> = verts
        .iter()
        .map(|v| grid.cell_of(v.at).map_or(u32::MAX, |c| c as u32))
        .collect();
    let mut first = vec![0u32; grid.len() + 1];
    for &c in cells.iter().filter(|&&c| c != u32::MAX) {
        first[c as usize + 1] += 1;
    }
    for c in 0..grid.len() {
        first[c + 1] += first[c];
    }
    let mut fill = first.clone();
    let mut in_cell = vec![0u32; first[grid.len()] as usize];
    for (i, &c) in cells.iter().enumerate().filter(|(_, c)| **c != u32::MAX) {
        in_cell[fill[c as usize] as usize] = i as u32;
        fill[c as usize] += 1;
    }
    (first, in_cell)
}

impl Limits {
    /// `Err` once the search has offered too many candidates, the time is up (looked at
    /// every 256 pops) or too many edges wait on its heap.
    fn check(&self, offers: u64, pops: u32, waiting: usize, budget: &Budget) -> Result<(), String> {
        if offers > self.offers {
            return Err(format!(
                "more than {} candidate edges offered in the visibility graph's search: too \
                 many corners in sight of each other",
                self.offers
            ));
        }
        if pops.is_multiple_of(256) && budget.spent() {
            return Err("the time limit ran out in the visibility graph's search".into());
        }
        if waiting > self.waiting {
            return Err(format!(
                "more than {} edges waiting in the visibility graph's search: too many for \
                 its memory",
                self.waiting
            ));
        }
        Ok(())
    }
}

/// The goal's path back to the start (vertices 1 and 0) through `parent`, as points.
fn path_back(parent: &[u32], verts: &[Corner]) -> Vec<Vec2> {
    let mut ids = vec![1usize];
    while ids[ids.len() - 1] != 0 {
        ids.push(parent[ids[ids.len() - 1]] as usize);
    }
    ids.iter().rev().map(|&i| verts[i].at).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::synth::suite::{self, Family};
    use crate::world::World;

    /// Dijkstra over every bitangent pair in clear sight: the graph before the search
    /// found its edges lazily.
    fn every_pair_length(los: &LineOfSight, verts: &[Corner]) -> Option<f64> {
        let n = verts.len();
        let mut adj = vec![Vec::new(); n];
        for i in 0..n {
            for j in (i + 1)..n {
                let (a, b) = (verts[i].at, verts[j].at);
                if verts[i].tangent_towards(b) && verts[j].tangent_towards(a) && los.clear(a, b) {
                    let c = (a.distance(b) * 1e9) as u64;
                    adj[i].push((j, c));
                    adj[j].push((i, c));
                }
            }
        }
        pathfinding::prelude::dijkstra(&0usize, |&i| adj[i].clone(), |&i| i == 1)
            .map(|(_, c)| c as f64 / 1e9)
    }

    fn same_length(world: &World, start: Vec2, goal: Vec2, what: &str) {
        let grid = Grid::from_world(world);
        let los = LineOfSight::new(world, &grid);
        let verts = graph_vertices(&los, start, goal, 100_000, true).unwrap();
        let lazy = shortest_path(&los, &verts, &Budget::unlimited())
            .unwrap()
            .map(|p| crate::path::polyline_length(&p));
        let every = every_pair_length(&los, &verts);
        // Every one of these worlds has a path.
        let (a, b) = (lazy.unwrap(), every.unwrap());
        assert!((a - b).abs() <= 1e-4 * b, "{what}: {a} vs {b}");
    }

    /// The lazy search, sweeping or testing every vertex, finds a path exactly as short as
    /// Dijkstra over every pair, on worlds of shapes (the grids not cell-exact) and on
    /// mazes and block maps (cell-exact, where sight is short and the sweep runs).
    #[test]
    fn the_lazy_search_is_as_short_as_the_graph_of_every_pair() {
        for family in [
            Family::UTrap,
            Family::DiscGap,
            Family::Clutter,
            Family::Baffles,
        ] {
            for seed in 1..=2 {
                let spec = suite::world(family, seed).unwrap();
                let (start, goal) = (spec.start, spec.goal);
                let world = World::new(spec).unwrap();
                same_length(&world, start, goal, &format!("{} {seed}", family.name()));
            }
        }
        for (name, map) in [
            ("maze", crate::synth::maze(33, 2, 3)),
            ("blocks", crate::synth::blocks(60, 1.0, 0.2, 3, 4)),
        ] {
            let world = map.to_world().unwrap();
            let grid = Grid::from_world(&world);
            let free: Vec<usize> = (0..grid.len()).filter(|&c| grid.is_free(c)).collect();
            let (a, b) = (grid.center(free[0]), grid.center(free[free.len() - 1]));
            same_length(&world, a, b, name);
        }
    }

    /// Forced to sweep every vertex's sight (no budget) or never to sweep, the search
    /// finds the same length: the sweep loses no edge.
    #[test]
    fn sweeping_and_testing_every_vertex_agree() {
        let world = crate::synth::maze(41, 1, 9).to_world().unwrap();
        let grid = Grid::from_world(&world);
        assert!(grid.is_cell_exact());
        let los = LineOfSight::new(&world, &grid);
        let free: Vec<usize> = (0..grid.len()).filter(|&c| grid.is_free(c)).collect();
        let (a, b) = (grid.center(free[0]), grid.center(free[free.len() - 1]));
        let verts = graph_vertices(&los, a, b, 100_000, true).unwrap();
        let len = |sweep_cells| {
            let limits = Limits {
                sweep_cells,
                offers: MAX_OFFERS,
                waiting: MAX_WAITING_EDGES,
            };
            shortest_path_within(&los, &verts, limits, &Budget::unlimited())
                .unwrap()
                .map(|p| crate::path::polyline_length(&p))
                .unwrap()
        };
        let (swept, every) = (len(usize::MAX), len(0));
        assert!((swept - every).abs() <= 1e-4 * every, "{swept} vs {every}");
    }

    /// Over either bound the search refuses, saying which, instead of running on (or
    /// answering "no path"); within both it finds the path.
    #[test]
    fn the_search_refuses_past_its_bounds() {
        let world = crate::synth::maze(33, 2, 3).to_world().unwrap();
        let grid = Grid::from_world(&world);
        let los = LineOfSight::new(&world, &grid);
        let free: Vec<usize> = (0..grid.len()).filter(|&c| grid.is_free(c)).collect();
        let (a, b) = (grid.center(free[0]), grid.center(free[free.len() - 1]));
        let verts = graph_vertices(&los, a, b, 100_000, true).unwrap();
        let run = |offers, waiting| {
            let limits = Limits {
                sweep_cells: verts.len() / VERTICES_PER_SWEPT_CELL,
                offers,
                waiting,
            };
            shortest_path_within(&los, &verts, limits, &Budget::unlimited())
        };
        let why = run(10, MAX_WAITING_EDGES).unwrap_err();
        assert!(why.contains("more than 10 candidate edges"), "{why}");
        let why = run(MAX_OFFERS, 1).unwrap_err();
        assert!(why.contains("more than 1 edges waiting"), "{why}");
        assert!(run(MAX_OFFERS, MAX_WAITING_EDGES).unwrap().is_some());
    }
}
