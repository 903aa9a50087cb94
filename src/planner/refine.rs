//! Taut refinement (issue #11): the locally shortest path in the same corridor.
//!
//! Beyond the paper. After adjusting (§3.7) and the shortcut pass a path's waypoints are
//! grid points (cell centres, or points of the adjusted walk), so its bends stand off the
//! obstacles' corners by up to a cell. Here each interior waypoint slides towards the chord
//! of its neighbours, as a string pulled tight, until the disc (radius + safety) would touch
//! the obstacle it turns around. A move is taken only where the whole region it sweeps is
//! clear (two [`LineOfSight::fan_clear`] tests: every segment from each neighbour to a point
//! of the move is clear), so the path never crosses an obstacle while it moves: it keeps its
//! corridor (homotopy class), stays exact-safe, and can only get shorter (|a v| + |v c| is
//! convex in v and least on the chord ac). Where the path wraps a round obstacle (a disc,
//! or any corner grown by the robot's radius) one bend cannot follow the arc, so sharp bends
//! are split into three points on the path itself and pulled again.

use crate::math::Vec2;
use crate::path::polyline_length;
use crate::planner::{Budget, LineOfSight};

/// Passes over the waypoints per round, at most.
const MAX_PASSES: usize = 64;
/// Bisection steps when a full move towards the chord is blocked: the bend stops within
/// 1/2^6 of the way from where it could go.
const BISECTIONS: usize = 6;
/// Rounds of splitting sharp bends.
const SPLIT_ROUNDS: usize = 5;
/// Bends sharper than this (radians) are split.
const SHARP: f64 = 8.0 * std::f64::consts::PI / 180.0;
/// Paths with more waypoints than this are pulled but not split.
const MAX_SPLIT_POINTS: usize = 2000;

/// The refined path and what it gained.
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// The refined waypoints; the ends are those of the input.
    pub points: Vec<Vec2>,
    /// Length before less length after (>= 0).
    pub gain: f64,
}

/// Pull `pts` (a valid path: every segment clear for `los`) tight. `cell` sets the scale of
/// "no longer moving". The ends never move.
pub fn taut(los: &LineOfSight, pts: &[Vec2], cell: f64) -> Refined {
    taut_until(los, pts, cell, &Budget::unlimited())
}

/// [`taut`] that stops pulling when `clock` is spent (`--time-limit` bounds the whole search): every
/// move kept so far left the path valid, so it stops with what it has.
pub fn taut_until(los: &LineOfSight, pts: &[Vec2], cell: f64, clock: &Budget) -> Refined {
    let before = polyline_length(pts);
    let mut p = pts.to_vec();
    // Fan checks allowed in all: bounded by the path's size, so a maze path of thousands of
    // waypoints costs a bounded multiple of its shortcut pass.
    let mut budget = 2000 + 100 * pts.len();
    // Splitting pays where a bend wraps an arc (a disc, a corner grown by the robot's
    // radius) or several corners (an obstacle made of grid cells); where a round of it
    // gains less than 1e-5 of the length (bends at single sharp corners, as in a maze)
    // the next round would not either.
    let mut dirty = vec![true; p.len()];
    for round in 0..=SPLIT_ROUNDS {
        let length = polyline_length(&p);
        pull(los, &mut p, &mut dirty, cell, &mut budget, clock);
        if round > 0 && length - polyline_length(&p) < 1e-5 * length {
            break;
        }
        let late = clock.spent();
        if late || round == SPLIT_ROUNDS || p.len() > MAX_SPLIT_POINTS {
            break;
        }
        match split_sharp(&p, &dirty, cell) {
            Some((split, flags)) => (p, dirty) = (split, flags),
            None => break,
        }
    }
    drop_collinear(los, &mut p, cell);
    let after = polyline_length(&p);
    if after > before {
        // Never longer (rounding of dropped points could only add ulps): keep the input.
        return Refined {
            points: pts.to_vec(),
            gain: 0.0,
        };
    }
    Refined {
        points: p,
        gain: before - after,
    }
}

/// What one bend's pull does: nothing, a move to a point, or onto the chord (the bend is
/// dropped).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Move {
    Stay,
    To(Vec2),
    Drop,
}

/// The share of the way a bisection's first probe moves (its finest step).
const FINEST: f64 = 1.0 / (1 << BISECTIONS) as f64;

/// The most budget one bend's pull uses: the chord, the finest step and [`BISECTIONS`]
/// tests (2 each), and two slides of a finest step and [`BISECTIONS`] tests (1 each).
const MOVE_UNITS: usize = 2 * (2 + BISECTIONS) + 2 * (1 + BISECTIONS);

/// Passes of moving each interior waypoint towards its neighbours' chord, dropping those
/// that reach it, until nothing moves by more than a thousandth of a cell.
///
/// A pass moves the odd-numbered bends, then the even ones (red-black order): a bend's move
/// is tested with both its neighbours held where they are, so bends two apart move
/// independently, on rayon's threads, and every segment's sweep was tested with its other
/// end fixed. The result does not depend on the number of threads.
fn pull(
    los: &LineOfSight,
    p: &mut Vec<Vec2>,
    dirty: &mut Vec<bool>,
    cell: f64,
    budget: &mut usize,
    clock: &Budget,
) {
    use rayon::prelude::*;
    let tol = 1e-3 * cell;
    // A margin beyond touching (the collider blocks' spare, about a thousandth of a cell):
    // pulled right onto a corner, the capsule test and a time-of-impact sweep can disagree
    // by rounding, and the path must be clear by both.
    let extra = los.spare();
    let mut todo: Vec<usize> = Vec::new();
    for _ in 0..MAX_PASSES {
        let length = polyline_length(p);
        let mut gain = 0.0f64;
        for parity in [1, 0] {
            // Each phase may use up to MOVE_UNITS per bend: the budget is checked before it,
            // so the total stays within the budget plus one phase.
            if *budget < 2 || clock.spent() {
                return;
            }
            todo.clear();
            todo.extend((1..p.len().saturating_sub(1)).filter(|&i| i % 2 == parity && dirty[i]));
            if todo.is_empty() {
                continue;
            }
            let pts: &[Vec2] = p;
            let moves: Vec<(Move, usize)> = todo
                .par_iter()
                .with_min_len(2)
                .map(|&i| {
                    // Checked per bend, as before the phases ran in parallel: a phase of a
                    // maze path's thousand bends would run well past the limit.
                    if clock.spent() {
                        return (Move::Stay, 0);
                    }
                    pull_bend(los, pts[i - 1], pts[i], pts[i + 1], tol, extra)
                })
                .collect();
            // Applied in order: the gain's sum, and the new waypoints and flags.
            let mut next = Vec::with_capacity(p.len());
            let mut flags = Vec::with_capacity(p.len());
            let mut k = 0;
            for (i, &v) in p.iter().enumerate() {
                let mv = if k < todo.len() && todo[k] == i {
                    let (mv, units) = moves[k];
                    *budget = budget.saturating_sub(units);
                    k += 1;
                    dirty[i] = false;
                    mv
                } else {
                    Move::Stay
                };
                let (a, c) = (p[i.saturating_sub(1)], p[(i + 1).min(p.len() - 1)]);
                match mv {
                    Move::Stay => {
                        next.push(v);
                        flags.push(dirty[i]);
                    }
                    Move::Drop => {
                        // Its neighbours' chords moved.
                        gain += a.distance(v) + v.distance(c) - a.distance(c);
                        if let Some(f) = flags.last_mut() {
                            *f = true;
                        }
                        dirty[i + 1] = true;
                    }
                    Move::To(w) => {
                        gain += a.distance(v) + v.distance(c) - (a.distance(w) + w.distance(c));
                        // It may go on from there (towards the chord along another line),
                        // and its neighbours' chords moved.
                        next.push(w);
                        if let Some(f) = flags.last_mut() {
                            *f = true;
                        }
                        flags.push(true);
                        dirty[i + 1] = true;
                    }
                }
            }
            *p = next;
            *dirty = flags;
        }
        // Converged: a pass that takes less than 1e-8 of the length off.
        if gain <= 1e-8 * length {
            return;
        }
    }
}

/// The pull of one bend `v` between `a` and `c`, both held: towards the chord `ac` as far
/// as the fans from `a` and `c` sweep clear space, then along its segments onto the corner
/// it wraps. The move and the budget it used.
fn pull_bend(los: &LineOfSight, a: Vec2, v: Vec2, c: Vec2, tol: f64, extra: f64) -> (Move, usize) {
    let mut budget = MOVE_UNITS;
    let q = closest_on_segment(v, a, c);
    // Nothing worth a test to gain: on the chord already (a point of a split, say), or so
    // nearly straight that the bend is worth less than the tolerance. Dropped at the end if
    // it is still on the chord.
    if v.distance(q) <= tol || a.distance(v) + v.distance(c) - a.distance(c) <= tol {
        return (Move::Stay, 0);
    }
    // The two fans a-[v, w] and c-[v, w]: their sides a-w and w-c by the wider test (which
    // implies the plain one), v-w, then the filled triangles.
    let ok = |w: Vec2, budget: &mut usize| {
        *budget = budget.saturating_sub(2);
        los.clear_wider(a, w, extra)
            && los.clear_wider(w, c, extra)
            && los.clear(v, w)
            && los.fan_inside_clear(a, v, w)
            && los.fan_inside_clear(c, v, w)
    };
    if ok(q, &mut budget) {
        // Pulled onto the chord, the whole way clear: the bend is gone.
        return (Move::Drop, MOVE_UNITS - budget);
    }
    // The finest step first: most bends tested again (a neighbour moved a little) still
    // rest on their corner, and then the bisection's other steps would all fail too.
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    if ok(v + (q - v) * FINEST, &mut budget) {
        lo = FINEST;
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if ok(v + (q - v) * mid, &mut budget) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    let w = v + (q - v) * lo;
    // Blocked short of the chord: one of the two segments now rests on a corner, and the
    // bend may stand off it (moving straight to the chord cannot go on). Slide it along
    // each segment towards that neighbour: the segment only shortens, the other one sweeps
    // a fan, and the bend ends on the corner it wraps.
    let w = slide(los, a, w, c, extra, tol, &mut budget);
    let w = slide(los, c, w, a, extra, tol, &mut budget);
    let used = MOVE_UNITS - budget;
    if w.distance(v) > tol {
        (Move::To(w), used)
    } else {
        (Move::Stay, used)
    }
}

/// Slide bend `v` along its segment towards `toward` (the segment `toward`-v only
/// shortens, so stays clear), as far as the other segment, to `other`, sweeps clear space:
/// bisected, never onto `toward` itself (the chord, already refused). Returns where it
/// stops (`v` when it cannot move by more than `tol`).
fn slide(
    los: &LineOfSight,
    toward: Vec2,
    v: Vec2,
    other: Vec2,
    extra: f64,
    tol: f64,
    budget: &mut usize,
) -> Vec2 {
    if v.distance(toward) <= 2.0 * tol {
        return v;
    }
    let ok = |w: Vec2, budget: &mut usize| {
        *budget = budget.saturating_sub(1);
        los.clear_wider(w, other, extra) && los.fan_inside_clear(other, v, w)
    };
    // The finest step first, as in `pull_bend`.
    if !ok(v + (toward - v) * FINEST, budget) {
        return v;
    }
    let (mut lo, mut hi) = (FINEST, 1.0f64);
    for _ in 0..BISECTIONS {
        if *budget < 1 {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if ok(v + (toward - v) * mid, budget) {
            lo = mid;
        } else {
            hi = mid;
        }
        if (hi - lo) * v.distance(toward) <= tol {
            break;
        }
    }
    let w = v + (toward - v) * lo;
    // The shortened segment is part of a clear one, but maybe only by the plain test (an
    // adjusted path's): everything the pull makes is clear by the wider one.
    if w.distance(v) > tol && los.clear_wider(toward, w, extra) {
        w
    } else {
        v
    }
}

/// Split every bend sharper than [`SHARP`] by adding a point on each of its two segments,
/// close to it: the path is unchanged (the new points lie on it), but the next pull can
/// spread the bend along an arc. The split path and which of its points the pull should
/// test (the three of each split and their neighbours, and those `dirty` still marks: the
/// others rest where the last pull left them), or `None` where no bend was split.
fn split_sharp(p: &[Vec2], dirty_before: &[bool], cell: f64) -> Option<(Vec<Vec2>, Vec<bool>)> {
    let mut out = Vec::with_capacity(p.len() * 2);
    let mut dirty = Vec::with_capacity(p.len() * 2);
    let mut split = false;
    out.push(p[0]);
    dirty.push(false);
    // Whether the last point pushed was a split's: its next neighbour is dirty.
    let mut after_split = false;
    for i in 1..p.len() - 1 {
        let (a, v, c) = (p[i - 1], p[i], p[i + 1]);
        let (u, w) = (v - a, c - v);
        let turn = u.perp_dot(w).atan2(u.dot(w)).abs();
        let (lu, lw) = (u.length(), w.length());
        if turn > SHARP && lu > 0.1 * cell && lw > 0.1 * cell {
            let d = (0.25 * lu.min(lw)).min(4.0 * cell);
            if let Some(f) = dirty.last_mut() {
                *f = true;
            }
            out.extend([v - u / lu * d, v, v + w / lw * d]);
            dirty.extend([true; 3]);
            split = true;
            after_split = true;
        } else {
            out.push(v);
            dirty.push(after_split || dirty_before[i]);
            after_split = false;
        }
    }
    out.push(*p.last().unwrap());
    dirty.push(false);
    split.then_some((out, dirty))
}

/// Drop the waypoints that lie on their neighbours' chord (within a thousandth of a cell)
/// where the chord is clear: split points that the pull left where they were.
fn drop_collinear(los: &LineOfSight, p: &mut Vec<Vec2>, cell: f64) {
    let tol = 1e-3 * cell;
    let mut i = 1;
    while i + 1 < p.len() {
        let (a, v, c) = (p[i - 1], p[i], p[i + 1]);
        if v.distance(closest_on_segment(v, a, c)) <= tol && los.clear(a, c) {
            p.remove(i);
        } else {
            i += 1;
        }
    }
}

fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2 <= 0.0 {
        return a;
    }
    a + ab * ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::world::{Obstacle, Shape, World, WorldSpec};

    fn world(obstacles: Vec<Obstacle>, radius: f64) -> World {
        let mut spec = WorldSpec::new("taut", 100.0, 60.0)
            .with_start(Vec2::new(10.0, 30.0))
            .with_goal(Vec2::new(90.0, 30.0))
            .with_robot(radius, 0.0);
        spec.obstacles = obstacles;
        World::new(spec).unwrap()
    }

    /// Every segment of `pts` clear by the exact line of sight.
    fn assert_clear(los: &LineOfSight, pts: &[Vec2]) {
        for s in pts.windows(2) {
            assert!(los.clear(s[0], s[1]), "{s:?}");
        }
    }

    fn disc(x: f64, y: f64, r: f64) -> Obstacle {
        Obstacle {
            name: None,
            shape: Shape::Circle {
                center: Vec2::new(x, y),
                radius: r,
            },
        }
    }

    #[test]
    fn a_loose_path_round_a_disc_is_pulled_onto_its_arc() {
        // Round a disc of radius 10 grown by 1 from (10, 30) to (90, 30): the shortest path
        // is two tangents and the arc between, 2 sqrt(40^2 - 11^2) + 11 (pi - 2 acos(11/40)).
        let w = world(vec![disc(50.0, 30.0, 10.0)], 1.0);
        let g = Grid::from_world(&w);
        let los = LineOfSight::new(&w, &g);
        let loose = [
            Vec2::new(10.0, 30.0),
            Vec2::new(30.0, 45.0),
            Vec2::new(50.0, 48.0),
            Vec2::new(70.0, 45.0),
            Vec2::new(90.0, 30.0),
        ];
        assert_clear(&los, &loose);
        let r = taut(&los, &loose, g.cell);
        let best = 2.0 * (40.0f64 * 40.0 - 121.0).sqrt()
            + 11.0 * (std::f64::consts::PI - 2.0 * (11.0f64 / 40.0).acos());
        let len = polyline_length(&r.points);
        assert!(
            len >= best * 0.9999,
            "{len} shorter than the optimum {best}"
        );
        assert!(
            len <= best * 1.002,
            "{len} against the optimum {best}: {:?}",
            r.points
        );
        assert!((r.gain - (polyline_length(&loose) - len)).abs() < 1e-3);
        // Exact-safe, ends kept, still above the disc.
        for s in r.points.windows(2) {
            assert!(w.segment_clearance(s[0], s[1]) >= 1.0 - 1e-3);
        }
        assert_eq!(r.points[0], loose[0]);
        assert_eq!(r.points.last(), loose.last());
        assert!(r.points.iter().all(|p| p.y >= 30.0 - 1e-3));
    }

    #[test]
    fn a_path_through_a_gap_keeps_its_corridor_and_never_lengthens() {
        // Two discs with a gap between them; the path goes through the gap and must not be
        // pulled round the outside (nor through a disc).
        let w = world(vec![disc(50.0, 20.0, 8.0), disc(50.0, 40.0, 8.0)], 0.5);
        let g = Grid::from_world(&w);
        let los = LineOfSight::new(&w, &g);
        let through = [
            Vec2::new(10.0, 30.0),
            Vec2::new(40.0, 33.0),
            Vec2::new(50.0, 29.0),
            Vec2::new(60.0, 33.0),
            Vec2::new(90.0, 30.0),
        ];
        assert_clear(&los, &through);
        let r = taut(&los, &through, g.cell);
        let len = polyline_length(&r.points);
        assert!(len <= polyline_length(&through));
        // Through the gap: straight, 80 long.
        assert!((len - 80.0).abs() < 1e-2, "{len}");
        assert_clear(&los, &r.points);
    }

    #[test]
    fn the_check_refuses_a_move_across_an_obstacle() {
        // A thin wall between the path's bend and its chord: the bend may not jump it, so
        // the path stays on its side.
        let wall = Obstacle {
            name: None,
            shape: Shape::Rectangle {
                center: Vec2::new(50.0, 36.0),
                size: Vec2::new(1.0, 4.0),
                angle_deg: 0.0,
            },
        };
        let w = world(vec![wall], 0.3);
        let g = Grid::from_world(&w);
        let los = LineOfSight::new(&w, &g);
        let over = [
            Vec2::new(10.0, 30.0),
            Vec2::new(50.0, 45.0),
            Vec2::new(90.0, 30.0),
        ];
        let r = taut(&los, &over, g.cell);
        // Pulled down onto the wall's top (38 + 0.3), never below it.
        let bend = r
            .points
            .iter()
            .filter(|p| (p.x - 50.0).abs() < 1.0)
            .map(|p| p.y)
            .fold(f64::MAX, f64::min);
        assert!(bend < 40.0 && bend > 38.0, "{:?}", r.points);
        assert_clear(&los, &r.points);
    }

    /// The pull moves bends two apart side by side (red-black order): the same points on
    /// one thread as on four, and the moves keep the path clear and no longer.
    #[test]
    fn the_pull_gives_the_same_path_on_any_number_of_threads() {
        let w = world(
            vec![
                disc(30.0, 30.0, 6.0),
                disc(50.0, 26.0, 6.0),
                disc(70.0, 34.0, 6.0),
            ],
            1.0,
        );
        let g = Grid::from_world(&w);
        let los = LineOfSight::new(&w, &g);
        // A loose, wavy path over the three discs.
        let loose = [
            Vec2::new(10.0, 30.0),
            Vec2::new(20.0, 45.0),
            Vec2::new(30.0, 44.0),
            Vec2::new(40.0, 46.0),
            Vec2::new(50.0, 40.0),
            Vec2::new(60.0, 47.0),
            Vec2::new(70.0, 48.0),
            Vec2::new(80.0, 45.0),
            Vec2::new(90.0, 30.0),
        ];
        assert_clear(&los, &loose);
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| taut(&los, &loose, g.cell))
        };
        let one = on(1);
        assert_eq!(one, on(4));
        assert!(one.gain > 1.0, "{}", one.gain);
        assert_clear(&los, &one.points);
    }
}
