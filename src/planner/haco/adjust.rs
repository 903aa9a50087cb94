//! Adjusting a path (paper §3.5, Fig. 5).
//!
//! "First find point Q from point S so that the line between S and the point next Q crosses
//! the barrier while the line between Q and S does not cross the barrier, then connect Q and
//! S, and find the point D which is nearest to barrier on QS. The line SD is the part of
//! final path. Lastly let S = D, find the next D until S = G."
//!
//! Reading: "the barrier" is the one the line from S to the point after Q meets; D is the
//! point of segment SQ nearest to where that line first touches it (the contact point of the
//! exact sweep, projected onto SQ). D hugs the corner the path bends round, which is what
//! makes SDG shorter than SQG. When D would sit (almost) on S, D = Q, so the walk always
//! advances. Every segment is tested by the exact line of sight, so the adjusted path is
//! safe by construction. A path whose raw step from one point to the next is itself not
//! clear under the exact test is refused (`None`): the grid let it through a gap the disc
//! does not fit.

use crate::math::Vec2;
use crate::planner::Budget;
use crate::planner::los::LineOfSight;

/// Shorten the polyline `pts` (first = S, last = G) by line-of-sight steps.
///
/// `interior_steps_clear`: the caller knows that every step between two interior points
/// (`pts[i]` to `pts[i + 1]` for `1 <= i < n - 2`) is clear for the disc, as a walk of exact
/// grid steps is; the fan test over a straight run of them then skips testing the run.
/// Without a budget: the tests' form of [`adjust_until`].
#[cfg(test)]
pub fn adjust(
    los: &LineOfSight,
    pts: &[Vec2],
    min_progress: f64,
    interior_steps_clear: bool,
) -> Option<Vec<Vec2>> {
    adjust_until(
        los,
        pts,
        min_progress,
        interior_steps_clear,
        &Budget::unlimited(),
    )
    .unwrap_or(None)
}

/// The clock ran out before an adjusting finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimedOut;

/// The fewest steps of a straight run that [`adjust_until`] skips by one fan test, where the
/// grid is the world ([`crate::grid::Grid::is_cell_exact`]): a fan costs a sight test and
/// a triangle about twice a segment's, so over a run of two or three points it saves
/// nothing. Against colliders parry's triangle test is cheap beside its segment tests, and
/// fans over runs of 2 still pay.
const FAN_RUN_CELL_EXACT: usize = 4;

/// Points between looks at the clock in [`adjust_until`].
const CLOCK_EVERY: usize = 64;

/// [`adjust`] that gives up at `budget` (a maze walk of thousands of cells takes
/// milliseconds to adjust, and an anytime colony must stop on time).
pub fn adjust_until(
    los: &LineOfSight,
    pts: &[Vec2],
    min_progress: f64,
    interior_steps_clear: bool,
    budget: &Budget,
) -> Result<Option<Vec<Vec2>>, TimedOut> {
    let fan_run = if los.grid.is_cell_exact() {
        FAN_RUN_CELL_EXACT
    } else {
        2
    };
    adjust_with_fans(
        los,
        pts,
        min_progress,
        interior_steps_clear,
        budget,
        fan_run,
    )
}

/// [`adjust_until`] skipping straight runs of `fan_run` or more steps by one fan test.
/// Fans only prove points in sight that the scan would find in sight one by one, so the
/// result does not depend on `fan_run` (tested), only the cost.
fn adjust_with_fans(
    los: &LineOfSight,
    pts: &[Vec2],
    min_progress: f64,
    interior_steps_clear: bool,
    budget: &Budget,
    fan_run: usize,
) -> Result<Option<Vec<Vec2>>, TimedOut> {
    let n = pts.len();
    if n < 2 {
        return Ok(Some(pts.to_vec()));
    }
    // run_end[i]: the last index of the straight, evenly spaced run that starts at i.
    let mut run_end: Vec<usize> = (0..n).collect();
    for i in (0..n.saturating_sub(2)).rev() {
        let (d0, d1) = (pts[i + 1] - pts[i], pts[i + 2] - pts[i + 1]);
        if (d0 - d1).length_squared() <= 1e-10 * d0.length_squared().max(1e-12) {
            run_end[i] = run_end[i + 1];
        } else {
            run_end[i] = i + 1;
        }
    }
    let mut out = vec![pts[0]];
    let mut s = pts[0];
    // Invariant: s sees pts[k].
    let mut k = 0usize;
    let mut tests = 0usize;
    loop {
        if k + 1 == n {
            if out.last() != Some(&pts[k]) {
                out.push(pts[k]);
            }
            return Ok(Some(out));
        }
        let mut blocker = None;
        while k + 1 < n {
            tests += 1;
            if tests.is_multiple_of(CLOCK_EVERY) && budget.spent() {
                return Err(TimedOut);
            }
            // Skip along a straight run of the walk when the whole fan from s over it is
            // clear: the result is the same Q as testing every point of the run.
            let m = run_end[k];
            let run_known_clear = interior_steps_clear && k >= 1 && m + 2 <= n;
            if m - k >= fan_run && los.fan_clear(s, pts[k], pts[m], run_known_clear) {
                k = m;
                continue;
            }
            match los.hit(s, pts[k + 1]) {
                None => k += 1,
                Some(h) => {
                    blocker = Some(h);
                    break;
                }
            }
        }
        let Some(h) = blocker else {
            // Reached the last point.
            continue;
        };
        let q = pts[k];
        if s.distance(q) <= 1e-6 {
            // Not even the next raw point is in sight: the grid path squeezes past an
            // obstacle the exact disc touches.
            return Ok(None);
        }
        let sq = q - s;
        let t = ((h - s).dot(sq) / sq.length_squared()).clamp(0.0, 1.0);
        let mut d = s + sq * t;
        if d.distance(s) < min_progress {
            d = q;
        }
        out.push(d);
        s = d;
    }
}

/// How many blocked waypoints in a row [`shortcut`] looks past for a farther visible one.
const SHORTCUT_LOOKAHEAD: usize = 6;

/// A final clean-up beyond the paper: drop every waypoint whose neighbours see each other,
/// greedily from the start. Adjusting leaves runs of nearly collinear D points along an
/// obstacle's side; this removes them and can only shorten the path (triangle inequality).
/// Every kept segment passes the exact test.
///
/// From each kept point the scan goes forward and keeps the farthest waypoint in sight,
/// giving up after `SHORTCUT_LOOKAHEAD` (6) blocked ones in a row: linear in the path's
/// waypoints. (Trying the farthest waypoint first, as this pass once did, is quadratic: on a
/// maze path of a thousand waypoints it took seconds, a thousand times the colony's time.)
pub fn shortcut(los: &LineOfSight, pts: &[Vec2]) -> Vec<Vec2> {
    if pts.len() <= 2 {
        return pts.to_vec();
    }
    let n = pts.len();
    let mut out = vec![pts[0]];
    let mut i = 0;
    while i + 1 < n {
        // pts[i + 1] is in sight of pts[i]: consecutive waypoints of a valid path are.
        let mut best = i + 1;
        let mut misses = 0;
        let mut k = i + 2;
        while k < n && misses < SHORTCUT_LOOKAHEAD {
            if los.clear(pts[i], pts[k]) {
                best = k;
                misses = 0;
            } else {
                misses += 1;
            }
            k += 1;
        }
        out.push(pts[best]);
        i = best;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::path::polyline_length;
    use crate::world::{Shape, World, WorldSpec};

    #[test]
    fn a_staircase_round_a_box_becomes_two_segments_hugging_its_corner() {
        // A box x in [40, 60], y in [0, 30] rising from the floor; go from (10, 10) to
        // (90, 10) over it along a snaky staircase. Point robot, so the taut path touches the
        // corners (40, 30) and (60, 30).
        let w = World::new(
            WorldSpec::new("adj", 100.0, 60.0)
                .with_start(Vec2::new(10.0, 10.0))
                .with_goal(Vec2::new(90.0, 10.0))
                .with_robot(0.5, 0.0)
                .with_shapes([Shape::Rectangle {
                    center: Vec2::new(50.0, 15.0),
                    size: Vec2::new(20.0, 30.0),
                    angle_deg: 0.0,
                }]),
        )
        .unwrap();
        let g = Grid::from_world(&w);
        let los = LineOfSight::new(&w, &g);
        // Raw walk: up the left side in a zig-zag, across the top, down the right side.
        let mut pts = vec![Vec2::new(10.0, 10.0)];
        for k in 0..12 {
            pts.push(Vec2::new(
                20.0 + (k % 2) as f64 * 5.0,
                12.0 + 2.0 * k as f64,
            ));
        }
        for k in 0..9 {
            pts.push(Vec2::new(
                30.0 + 5.0 * k as f64,
                40.0 + (k % 2) as f64 * 3.0,
            ));
        }
        pts.push(Vec2::new(80.0, 30.0));
        pts.push(Vec2::new(90.0, 10.0));
        let raw = polyline_length(&pts);
        let out = adjust(&los, &pts, 0.5, false).expect("valid");
        let len = polyline_length(&out);
        assert!(len < raw * 0.8, "{len} vs {raw}");
        // Every segment clears the box exactly.
        for s in out.windows(2) {
            assert!(w.segment_clear(s[0], s[1], 0.5));
        }
        // The optimum wraps the box grown by 0.5: (10,10) -> (39.5,30.5) -> (60.5,30.5) ->
        // (90,10), about 92.8.
        let best = 2.0 * 29.5f64.hypot(20.5) + 21.0;
        assert!(len < best * 1.08, "{len} vs optimum about {best}");
        assert_eq!(out.first(), pts.first());
        assert_eq!(out.last(), pts.last());
        // The clean-up keeps the ends, never lengthens, and stays clear.
        let short = shortcut(&los, &out);
        assert!(polyline_length(&short) <= len + 1e-3);
        assert!(short.len() <= out.len() && short.len() >= 3);
        assert_eq!(
            (short[0], *short.last().unwrap()),
            (pts[0], *pts.last().unwrap())
        );
        for s in short.windows(2) {
            assert!(w.segment_clear(s[0], s[1], 0.5));
        }
    }

    /// The fans are certificates only: on grid maps (where they skip runs of 4 steps) and
    /// against colliders, adjusting exact-safe A* paths gives the same points with fans
    /// over runs of 2, of 4, or none at all.
    #[test]
    fn fans_change_the_cost_and_never_the_path() {
        use crate::maps::GridMap;
        use crate::planner::{Problem, baselines};
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        let (cols, rows) = (60, 40);
        let map = GridMap {
            name: "fans".into(),
            cols,
            rows,
            resolution: 1.0,
            occupied: (0..cols * rows).map(|_| rng.random_bool(0.08)).collect(),
            origin: Vec2::ZERO,
            start: None,
            goal: None,
            units: None,
        };
        let cell_exact = map.to_world().unwrap();
        let shapes =
            World::new(
                WorldSpec::new("fans", 60.0, 40.0).with_shapes([Shape::Rectangle {
                    center: Vec2::new(30.0, 20.0),
                    size: Vec2::new(6.0, 14.0),
                    angle_deg: 30.0,
                }]),
            )
            .unwrap();
        let mut compared = 0;
        for w in [&cell_exact, &shapes] {
            let g = Grid::from_world(w);
            let los = LineOfSight::new(w, &g);
            for _ in 0..40 {
                let mut point = || {
                    Vec2::new(
                        rng.random_range(0..cols) as f64 + 0.5,
                        rng.random_range(0..rows) as f64 + 0.5,
                    )
                };
                let (a, b) = (point(), point());
                let Ok(p) = Problem::new(w, &g, a, b) else {
                    continue;
                };
                let Some(path) = baselines::exact_grid_path(&p) else {
                    continue;
                };
                let runs = |fan_run| {
                    adjust_with_fans(&los, &path, 0.5, false, &Budget::unlimited(), fan_run)
                };
                let none = runs(usize::MAX).unwrap();
                assert!(none.is_some(), "{a:?} -> {b:?}");
                assert_eq!(runs(2).unwrap(), none, "{a:?} -> {b:?}");
                assert_eq!(runs(4).unwrap(), none, "{a:?} -> {b:?}");
                compared += 1;
            }
        }
        assert!(compared > 40, "{compared}");
    }

    #[test]
    fn a_raw_step_through_an_obstacle_is_refused() {
        let w = World::new(
            WorldSpec::new("adj", 100.0, 60.0)
                .with_start(Vec2::new(10.0, 30.0))
                .with_goal(Vec2::new(90.0, 30.0))
                .with_shapes([Shape::Rectangle {
                    center: Vec2::new(50.0, 30.0),
                    size: Vec2::new(2.0, 70.0),
                    angle_deg: 0.0,
                }]),
        )
        .unwrap();
        let g = Grid::from_world(&w);
        let los = LineOfSight::new(&w, &g);
        let pts = [
            Vec2::new(10.0, 30.0),
            Vec2::new(45.0, 30.0),
            Vec2::new(55.0, 30.0),
            Vec2::new(90.0, 30.0),
        ];
        assert_eq!(adjust(&los, &pts, 0.5, false), None);
    }
}
