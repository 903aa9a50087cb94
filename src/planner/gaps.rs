//! Narrow gaps the grid closes (issue #11, section 2): beyond the paper.
//!
//! A grid blocks a cell when its centre is within radius + safety of an obstacle, so a gap
//! between two obstacles a little wider than the disc (the quality suite's slits, 5-30 %
//! wider than the robot with its safety) is closed on the grid unless a cell centre happens
//! to fall in the thin band of free centres. Every grid planner then goes the long way round:
//! the colony, A* and Theta* alike were up to 1.9 times the exact optimum there. The
//! fallback ladder's finer grids run only where no route exists at all.
//!
//! So, after the corridor comparison, the planner looks for such gaps: pairs of colliders
//! (obstacles and the border's slabs) more than the disc's width but less than
//! `GAP_CELLS` cells more apart, whose middle point is exactly clear. From the middle it
//! steps out both ways, across the line between the two closest points, to the first point
//! on a free cell it reaches exactly; the gap counts where no grid route joins the two
//! sides in a few more steps than the passage is long. For the gaps through which a path could beat the
//! colony's (by the straight-line bound through both sides), at most `MAX_GAPS`, it joins
//! a Lazy Theta* path from the start to one side, the two exact segments through the gap and
//! a Lazy Theta* path from the other side to the goal (each the grid-sight search made
//! exact-safe, [`super::corridor`]'s guide; on grids large enough for the coarse corridor,
//! the coarse grid's Theta* pulled tight), pulls the whole tight
//! ([`refine::taut_until`]) and keeps it if it is shorter. Every segment is tested exactly,
//! so the path is exact-safe whatever the grid. Not on cell-exact grids (the grid is the
//! world there and closes no gap) and not under `--preset paper`.

use rapier2d::parry::bounding_volume::BoundingVolume;
use rapier2d::parry::query;

use super::{Budget, LineOfSight, Problem, refine};
use crate::grid::{CellId, Grid};
use crate::math::Vec2;
use crate::world::{ColliderTag, World};

/// A gap counts when it is wider than the disc by less than this many cells: wider gaps
/// hold a free cell centre across (a row of centres one cell apart lies in any band of
/// free centres a cell wide, and the diagonal adds the rest).
pub(crate) const GAP_CELLS: f64 = 2.0;

/// At most this many gaps are tried per plan, the most promising first.
pub(crate) const MAX_GAPS: usize = 3;

/// Worlds with more colliders than this are not searched for gaps (the pairs are found
/// through the BVH, but each near pair costs a closest-points query).
pub const MAX_COLLIDERS: usize = 4096;

/// A gap counts as closed where the grid joins its two sides in no fewer than this many
/// times the steps of the straight passage (plus 2).
const DETOUR: f64 = 1.2;

/// How far from a gap's middle its sides are looked for, in cells.
const MAX_EXIT_CELLS: f64 = 32.0;

/// A gap the grid closes: its exactly clear middle and a free, exactly visible point on
/// each side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gap {
    /// The middle of the two obstacles' closest points.
    pub mid: Vec2,
    /// A point on a free cell each way along the gap's axis, in the disc's straight reach
    /// from the middle.
    pub sides: [Vec2; 2],
}

/// The gaps the grid closes between pairs of colliders (see the module's text); none on a
/// cell-exact grid or a world of over [`MAX_COLLIDERS`] colliders.
pub fn closed_gaps(world: &World, grid: &Grid, los: &LineOfSight) -> Vec<Gap> {
    let colliders = &world.physics.colliders;
    if grid.is_cell_exact() || colliders.len() > MAX_COLLIDERS {
        return Vec::new();
    }
    let infl = grid.inflation;
    let reach = 2.0 * infl + GAP_CELLS * grid.cell;
    let query = world.query();
    let mut gaps = Vec::new();
    for (ha, a) in colliders.iter() {
        if matches!(world.tag(ha), None | Some(ColliderTag::Mover(_))) {
            continue;
        }
        let aabb = a.compute_aabb().loosened(reach);
        for (hb, b) in query.intersect_aabb_conservative(aabb) {
            // Each pair once; the query holds the static colliders only.
            if hb.into_raw_parts() <= ha.into_raw_parts() {
                continue;
            }
            let Ok(query::ClosestPoints::WithinMargin(pa, pb)) =
                query::closest_points(a.position(), a.shape(), b.position(), b.shape(), reach)
            else {
                continue;
            };
            let d = pa.distance(pb);
            if d <= 2.0 * infl || d > reach {
                continue;
            }
            if let Some(gap) = open_gap(world, grid, los, pa, pb) {
                gaps.push(gap);
            }
        }
    }
    gaps
}

/// The gap between closest points `pa` and `pb`, if the grid closes it and its sides are
/// found.
fn open_gap(world: &World, grid: &Grid, los: &LineOfSight, pa: Vec2, pb: Vec2) -> Option<Gap> {
    let mid = (pa + pb) * 0.5;
    // Clear in the world (the grid's verdict on the middle's cell says little: a free cell
    // there may still join nothing on either side).
    if world.clearance(mid) <= grid.inflation {
        return None;
    }
    let across = (pb - pa).normalize_or_zero();
    let along = Vec2::new(-across.y, across.x);
    let step = 0.5 * grid.cell;
    let side = |sign: f64, spare: f64| -> Option<Vec2> {
        // Along the gap's axis to the first points on free cells (with `spare` clearance
        // beyond the disc's), the first the disc reaches straight from the middle (a point
        // off the axis, a free cell's centre, would leave a slit's thin band of free
        // centres).
        let mut t = step;
        let mut tries = 0;
        while t <= MAX_EXIT_CELLS * grid.cell {
            let q = mid + along * (sign * t);
            let c = grid.cell_of(q)?;
            if grid.is_free(c) && grid.clearance(c) > grid.inflation + spare {
                if los.clear(mid, q) {
                    return Some(q);
                }
                tries += 1;
                if tries == 4 {
                    return None;
                }
            }
            t += step;
        }
        None
    };
    // Closed on the grid: no grid route joins the two sides in a few more steps than the
    // gap is long (a longer one, round by a door, is a detour the gap may save). The sides
    // are the first free cells either way, else the first a cell freer than the disc
    // needs: the first free cells may lie in a pocket of the gap's thin band of free
    // centres that joins neither side (a disc and a triangle's edge 0.3 wider apart than
    // the disc, quality suite large 56: the gap was not seen, the path 2.8 % long).
    let closed = |sides: [Vec2; 2]| -> Option<bool> {
        let direct = sides[0].distance(sides[1]) / grid.cell;
        let steps = (DETOUR * direct).ceil() as usize + 2;
        Some(!grid_joins_within(
            grid,
            grid.cell_of(sides[0])?,
            grid.cell_of(sides[1])?,
            steps,
        ))
    };
    [0.0, grid.cell].into_iter().find_map(|spare| {
        let sides = [side(1.0, spare)?, side(-1.0, spare)?];
        closed(sides)?.then_some(Gap { mid, sides })
    })
}

/// Whether the grid's steps join cells `a` and `b` in at most `steps` steps (a
/// breadth-first search of at most (2 steps + 1)² cells).
fn grid_joins_within(grid: &Grid, a: CellId, b: CellId, steps: usize) -> bool {
    let mut seen = std::collections::HashSet::from([a]);
    let mut todo = std::collections::VecDeque::from([(a, 0usize)]);
    while let Some((c, k)) = todo.pop_front() {
        if c == b {
            return true;
        }
        if k == steps {
            continue;
        }
        for d in 0..8 {
            if let Some(n) = grid.step(c, d)
                && seen.insert(n)
            {
                todo.push_back((n, k + 1));
            }
        }
    }
    false
}

/// The shortest path through a gap the grid closes, pulled tight, of those tried: the gaps
/// through which a path could be shorter than `mine_len` (the colony's, say), by the
/// straight-line bound. `None` where none was tried or the budget passed first.
pub fn through_gaps(problem: &Problem, mine_len: f64, budget: &Budget) -> Option<Vec<Vec2>> {
    let (world, grid, los) = (problem.world, problem.grid, &problem.los);
    let (start, goal) = (problem.start, problem.goal);
    // Each gap in the direction that passes it shorter, with the straight-line bound of a
    // path through it.
    let mut tries: Vec<(f64, Vec2, Vec2, Vec2)> = closed_gaps(world, grid, los)
        .into_iter()
        .map(|g| {
            let via = |a: Vec2, b: Vec2| {
                start.distance(a) + a.distance(g.mid) + g.mid.distance(b) + b.distance(goal)
            };
            let [p, q] = g.sides;
            if via(p, q) <= via(q, p) {
                (via(p, q), p, g.mid, q)
            } else {
                (via(q, p), q, g.mid, p)
            }
        })
        .filter(|t| t.0 < mine_len * (1.0 - 1e-6))
        .collect();
    tries.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<(f64, Vec<Vec2>)> = None;
    let coarse = super::corridor::coarse_factor(grid).is_some();
    for (bound, a, mid, b) in tries.into_iter().take(MAX_GAPS) {
        if budget.spent() {
            break;
        }
        // Worth a try only if it could beat both the colony's path and the best tried.
        let beat = best.as_ref().map_or(mine_len, |b| b.0.min(mine_len));
        if bound >= beat * (1.0 - 1e-6) {
            continue;
        }
        // On grids large enough for the coarse corridor, the legs come from the coarse
        // grid's Lazy Theta* pulled tight (a few milliseconds): the fine grid's guide cost
        // the quality suite's 1200 x 800 worlds 0.5-1.5 s a plan where gaps were tried.
        let leg = |from: Vec2, to: Vec2| {
            if coarse {
                super::corridor::coarse_corridor(world, grid, los, from, to, budget)
            } else {
                super::corridor::guided_path(world, grid, los, from, to)
            }
        };
        let (Some(first), Some(second)) = (leg(start, a), leg(b, goal)) else {
            continue;
        };
        let mut pts = first;
        pts.push(mid);
        pts.extend(second);
        pts.dedup();
        let pulled = refine::taut_until(los, &pts, grid.cell, budget).points;
        let len = crate::path::polyline_length(&pulled);
        if best.as_ref().is_none_or(|b| len < b.0) {
            best = Some((len, pulled));
        }
    }
    best.map(|b| b.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Shape, WorldSpec};

    /// A wall at x = 50, 2 thick, with a slit at y = 40 `width` wide and a door near the
    /// top; a disc of radius + safety 1.5 on a grid of cell 1.
    fn slit_world(width: f64) -> World {
        let rect = |y0: f64, y1: f64| Shape::Rectangle {
            center: Vec2::new(50.0, (y0 + y1) / 2.0),
            size: Vec2::new(2.0, y1 - y0),
            angle_deg: 0.0,
        };
        World::new(
            WorldSpec::new("slit", 100.0, 80.0)
                .with_start(Vec2::new(20.0, 40.0))
                .with_goal(Vec2::new(80.0, 40.0))
                .with_robot(1.0, 0.5)
                .with_shapes([
                    rect(-1.0, 40.0 - width / 2.0),
                    rect(40.0 + width / 2.0, 70.0),
                    rect(76.0, 81.0),
                ]),
        )
        .unwrap()
    }

    #[test]
    fn a_slit_the_grid_closes_is_found_and_passed_exactly() {
        // 3.3 wide for a disc 3 wide: free centres only in y (39.85, 40.15), where no cell
        // centre (y = 39.5, 40.5) lies.
        let w = slit_world(3.3);
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let gaps = closed_gaps(&w, &g, &p.los);
        assert!(
            gaps.iter().any(|gap| (gap.mid.y - 40.0).abs() < 0.2),
            "{gaps:?}"
        );
        // The grid's own path goes round by the door, over 60 long; through the slit the
        // path is the straight line, 60.
        let around = crate::planner::baselines::astar_path(&p).unwrap();
        let around_len = crate::path::polyline_length(&around);
        assert!(around_len > 70.0, "{around_len}");
        let through = through_gaps(&p, around_len, &Budget::unlimited()).expect("a shorter path");
        let len = crate::path::polyline_length(&through);
        assert!(len < 60.01, "{len}: {through:?}");
        assert!(w.path_hit(&through, 1.5).is_none(), "{through:?}");
        assert!(w.path_clearance(&through) >= 1.5 - 1e-4);
    }

    /// A disc and a triangle's edge 0.31 wider apart than the disc (from the quality
    /// suite's large world 56): the grid's first free cells either way of the middle lie
    /// in one pocket of the gap's thin band, joined to each other but to neither side.
    /// The gap is seen by the sides a cell freer than the disc needs, and passed.
    #[test]
    fn a_gap_whose_band_holds_a_pocket_of_free_cells_is_still_seen() {
        let w = World::new(
            WorldSpec::new("pocket", 40.0, 40.0)
                .with_start(Vec2::new(14.0, 20.0))
                .with_goal(Vec2::new(36.0, 26.0))
                .with_robot(1.308331, 0.22754523)
                .with_cell(0.25)
                .with_shapes([
                    Shape::Circle {
                        center: Vec2::new(21.9209, 28.245422),
                        radius: 6.7402415,
                    },
                    Shape::Polygon {
                        points: vec![
                            Vec2::new(27.8406, 19.72095),
                            Vec2::new(21.33173, 17.076527),
                            Vec2::new(25.58972, 8.091976),
                        ],
                    },
                ]),
        )
        .unwrap();
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        let gaps = closed_gaps(&w, &g, &p.los);
        assert!(
            gaps.iter()
                .any(|gap| gap.mid.distance(Vec2::new(25.095, 20.433)) < 0.1),
            "{gaps:?}"
        );
        let around = crate::planner::baselines::astar_path(&p).unwrap();
        let around_len = crate::path::polyline_length(&around);
        let through = through_gaps(&p, around_len, &Budget::unlimited()).expect("a shorter path");
        assert!(crate::path::polyline_length(&through) < around_len);
        assert!(w.path_hit(&through, w.inflation()).is_none(), "{through:?}");
    }

    #[test]
    fn a_gap_too_narrow_for_the_disc_is_not_a_gap() {
        // 2.9 wide for a disc 3 wide: closed in the world too.
        let w = slit_world(2.9);
        let g = Grid::from_world(&w);
        let p = Problem::new(&w, &g, w.spec.start, w.spec.goal).unwrap();
        assert!(
            closed_gaps(&w, &g, &p.los)
                .iter()
                .all(|gap| (gap.mid.y - 40.0).abs() > 1.0)
        );
        assert!(
            through_gaps(&p, 1e6, &Budget::unlimited()).is_none_or(|pts| {
                // Whatever it finds goes by the door, never through the slit.
                w.path_hit(&pts, 1.5).is_none()
                    && pts.windows(2).all(|s| {
                        let crosses = (s[0].x - 50.0) * (s[1].x - 50.0) <= 0.0;
                        !crosses || s[0].y.max(s[1].y) > 70.0
                    })
            })
        );
    }
}
