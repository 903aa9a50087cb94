//! The safety sweep (issues #12, #41): seeded random worlds (concave polygons, rotated
//! rectangles, circles, narrow gaps, thin walls that cover no cell centre, safety 0), each
//! planned by every planner and driven (some with movers that cross the robot's way between
//! two steps), every path, every clearance claim, every run and `validate` on grazing paths
//! checked by an independent f64 geometry written here, which shares nothing with the
//! planner's line of sight or the validator, at a tolerance of 1e-9 of the world's size.
//! `examples/safety_sweep.rs` runs 10,000 worlds; the test runs a sample.

#![allow(dead_code)]

use antnav::math::Vec2;
use antnav::planner::HacoConfig;
use antnav::world::{Obstacle, RobotSpec, Shape, World, WorldSpec};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// An obstacle as the independent geometry sees it.
#[derive(Debug, Clone)]
pub enum Geo {
    Circle([f64; 2], f64),
    /// A simple polygon, either winding.
    Polygon(Vec<[f64; 2]>),
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

pub fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 == 0.0 {
        0.0
    } else {
        (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0)
    };
    let q = [a[0] + ab[0] * t, a[1] + ab[1] * t];
    dot(sub(p, q), sub(p, q)).sqrt()
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let d1 = cross(sub(b, a), sub(c, a));
    let d2 = cross(sub(b, a), sub(d, a));
    let d3 = cross(sub(d, c), sub(a, c));
    let d4 = cross(sub(d, c), sub(b, c));
    (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0)
}

pub fn inside_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from the segment ab to the obstacle (0 when they meet).
pub fn distance(g: &Geo, a: [f64; 2], b: [f64; 2]) -> f64 {
    match g {
        Geo::Circle(c, r) => (point_segment(*c, a, b) - r).max(0.0),
        Geo::Polygon(poly) => {
            if inside_polygon(a, poly) || inside_polygon(b, poly) {
                return 0.0;
            }
            let n = poly.len();
            let mut best = f64::MAX;
            for i in 0..n {
                let (c, d) = (poly[i], poly[(i + 1) % n]);
                if segments_cross(a, b, c, d) {
                    return 0.0;
                }
                best = best
                    .min(point_segment(a, c, d))
                    .min(point_segment(b, c, d))
                    .min(point_segment(c, a, b))
                    .min(point_segment(d, a, b));
            }
            best
        }
    }
}

/// Distance from `p` to the obstacle's outline (inside or out).
pub fn outline_distance(g: &Geo, p: [f64; 2]) -> f64 {
    match g {
        Geo::Circle(c, r) => (dot(sub(p, *c), sub(p, *c)).sqrt() - r).abs(),
        Geo::Polygon(poly) => (0..poly.len())
            .map(|i| point_segment(p, poly[i], poly[(i + 1) % poly.len()]))
            .fold(f64::MAX, f64::min),
    }
}

/// Whether `p` lies inside the obstacle.
pub fn inside(g: &Geo, p: [f64; 2]) -> bool {
    match g {
        Geo::Circle(c, r) => dot(sub(p, *c), sub(p, *c)).sqrt() < *r,
        Geo::Polygon(poly) => inside_polygon(p, poly),
    }
}

/// One world of the sweep, in both forms.
pub struct Case {
    pub world: World,
    pub geo: Vec<Geo>,
    pub size: [f64; 2],
    pub radius: f64,
    pub safety: f64,
}

impl Case {
    /// Distance from the segment to the nearest obstacle or the border.
    pub fn clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        let border = |p: [f64; 2]| {
            p[0].min(self.size[0] - p[0])
                .min(p[1])
                .min(self.size[1] - p[1])
        };
        let mut d = border(a).min(border(b));
        for g in &self.geo {
            d = d.min(distance(g, a, b));
        }
        d
    }

    /// The smallest clearance along a polyline.
    pub fn path_clearance(&self, pts: &[Vec2]) -> f64 {
        let p: Vec<[f64; 2]> = pts.iter().map(|v| [v.x, v.y]).collect();
        if p.len() == 1 {
            return self.clearance(p[0], p[0]);
        }
        p.windows(2)
            .map(|w| self.clearance(w[0], w[1]))
            .fold(f64::MAX, f64::min)
    }
}

/// A random star-shaped (so simple) polygon round `c`, its corners `r0..r1` from it, in
/// f64 so that antnav's colliders and this geometry hold the very same polygon.
pub fn star(rng: &mut ChaCha8Rng, c: [f64; 2], r0: f64, r1: f64) -> Vec<[f64; 2]> {
    let n = rng.random_range(3..14);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup_by(|a, b| (*a - *b).abs() < 0.05);
    // Simple by construction only when every gap between the rays is under pi.
    let ok = angles.len() >= 3
        && angles
            .windows(2)
            .map(|w| w[1] - w[0])
            .chain([angles[0] + std::f64::consts::TAU - angles[angles.len() - 1]])
            .all(|g| g < 3.0);
    if !ok {
        angles = vec![0.3, 2.4, 4.5];
    }
    angles
        .iter()
        .map(|a| {
            let r = rng.random_range(r0..r1);
            // f64 corners, so both geometries hold the very same polygon.
            [(c[0] + r * a.cos()), (c[1] + r * a.sin())]
        })
        .collect()
}

/// The obstacle shape and this geometry's polygon of the same corners.
pub fn polygon(points: &[[f64; 2]]) -> (Shape, Geo) {
    (
        Shape::Polygon {
            points: points.iter().map(|p| Vec2::new(p[0], p[1])).collect(),
        },
        Geo::Polygon(points.to_vec()),
    )
}

/// World `seed` of the sweep: 40 x 30, 2 to 9 obstacles, sometimes a wall with a gap near
/// the robot's width.
pub fn case(seed: u64) -> Case {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5afe_5eed);
    let (w, h) = (40.0f64, 30.0f64);
    // One world in three has thin walls that cover no cell centre (issue #41): the disc
    // grown by safety fits between the wall and the cell centres on both sides, so the grid
    // sees nothing there. Such a world has cells of 1 and a small robot.
    let thin = rng.random_bool(0.35);
    let cell = if thin { 1.0 } else { 0.5 };
    let (radius, safety) = if thin {
        let r = rng.random_range(0.05..0.3f64);
        let s = if rng.random_bool(0.5) {
            0.0
        } else {
            rng.random_range(0.0..0.05f64)
        };
        (r, s)
    } else {
        let r = rng.random_range(0.2..1.0f64);
        // Safety 0 in one world of four: the path may touch radius exactly.
        let s = if rng.random_bool(0.25) {
            0.0
        } else {
            rng.random_range(0.0..0.3f64)
        };
        (r, s)
    };
    let mut obstacles = Vec::new();
    let mut geo = Vec::new();
    let mut push = |shape: Shape, g: Geo, obstacles: &mut Vec<Obstacle>| {
        obstacles.push(Obstacle {
            name: Some(format!("o{}", obstacles.len())),
            shape,
        });
        geo.push(g);
    };
    if rng.random_bool(0.4) {
        // A wall across the world with a gap from a little under to a little over the
        // disc's width (grown by safety): the narrow gaps where rounding decides.
        let x = rng.random_range(12.0..28.0f64);
        let gap = 2.0 * (radius + safety) * rng.random_range(0.9..1.3f64);
        let y0 = rng.random_range(5.0..25.0 - gap);
        let y1 = y0 + gap;
        for (lo, hi) in [(-1.0, y0), (y1, h + 1.0)] {
            let pts = [[x - 0.3, lo], [x + 0.3, lo], [x + 0.3, hi], [x - 0.3, hi]];
            let (s, g) = polygon(&pts);
            push(s, g, &mut obstacles);
        }
    }
    if thin {
        // Walls 0.02 to 0.2 thick centred on a line between two rows or columns of cell
        // centres, 3 to 15 long, some turned by a few degrees (then they cross the lines).
        for _ in 0..rng.random_range(2..7) {
            let th = rng.random_range(0.02..0.2f64);
            let len = rng.random_range(3.0..15.0f64);
            let along_x = rng.random_bool(0.5);
            let k = rng.random_range(3..27) as f64;
            let m = rng.random_range(2.0..(if along_x { w } else { h }) - 2.0 - len);
            let turn: f64 = if rng.random_bool(0.3) {
                rng.random_range(-4.0..4.0f64).to_radians()
            } else {
                0.0
            };
            let (c, half) = if along_x {
                ([m + len / 2.0, k], [len / 2.0, th / 2.0])
            } else {
                ([k, m + len / 2.0], [th / 2.0, len / 2.0])
            };
            let (sn, cs) = turn.sin_cos();
            let pts: Vec<[f64; 2]> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(x, y): &(f64, f64)| {
                    let (x, y) = (x * half[0], y * half[1]);
                    [c[0] + cs * x - sn * y, c[1] + sn * x + cs * y]
                })
                .collect();
            let (s, g) = polygon(&pts);
            push(s, g, &mut obstacles);
        }
    }
    if rng.random_bool(0.15) {
        // An outline of a few hundred corners, as traced from a scan: most corners turn by
        // less than parry's convex polygons keep.
        let c = [
            rng.random_range(8.0..w - 8.0),
            rng.random_range(8.0..h - 8.0),
        ];
        let n = rng.random_range(100..300);
        let mut angles: Vec<f64> = (0..n)
            .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
            .collect();
        angles.sort_by(f64::total_cmp);
        angles.dedup_by(|a, b| (*a - *b).abs() < 1e-3);
        let r0 = rng.random_range(2.0..6.0f64);
        let pts: Vec<[f64; 2]> = angles
            .iter()
            .map(|a| {
                let r = r0 * (1.0 + 0.15 * (3.0 * a).sin()) + rng.random_range(0.0..0.05);
                [(c[0] + r * a.cos()), (c[1] + r * a.sin())]
            })
            .collect();
        let (s, g) = polygon(&pts);
        push(s, g, &mut obstacles);
    }
    for _ in 0..rng.random_range(2..9) {
        let c = [
            rng.random_range(3.0..w - 3.0),
            rng.random_range(3.0..h - 3.0),
        ];
        match rng.random_range(0..3) {
            0 => {
                let r = rng.random_range(0.5..3.0f64);
                let cc = [c[0], c[1]];
                push(
                    Shape::Circle {
                        center: Vec2::new(cc[0], cc[1]),
                        radius: r,
                    },
                    Geo::Circle(cc, r),
                    &mut obstacles,
                );
            }
            1 => {
                // A rotated rectangle, given as its four corners (the independent side
                // turns it itself).
                let (sx, sy) = (rng.random_range(0.2..7.0f64), rng.random_range(0.2..7.0f64));
                let angle: f64 = rng.random_range(0.0..180.0);
                let (s, co) = angle.to_radians().sin_cos();
                let pts: Vec<[f64; 2]> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .iter()
                    .map(|&(x, y): &(f64, f64)| {
                        let (x, y) = (x * sx / 2.0, y * sy / 2.0);
                        [(c[0] + co * x - s * y), (c[1] + s * x + co * y)]
                    })
                    .collect();
                let (s, g) = polygon(&pts);
                push(s, g, &mut obstacles);
            }
            _ => {
                let pts = star(&mut rng, c, 0.6, 3.5);
                let (s, g) = polygon(&pts);
                push(s, g, &mut obstacles);
            }
        }
    }
    let spec = WorldSpec {
        name: format!("sweep-{seed}"),
        description: None,
        width: w,
        height: h,
        cell,
        start: Vec2::new(1.0, 1.0),
        goal: Vec2::new(39.0, 29.0),
        robot: RobotSpec {
            radius,
            safety,
            ..RobotSpec::default()
        },
        obstacles,
        unmapped: Vec::new(),
        movers: Vec::new(),
        units: None,
    };
    let mut c = Case {
        world: World::new(spec).expect("a sweep world is valid"),
        geo,
        size: [w, h],
        radius,
        safety,
    };
    // Start and goal: free points (by the independent geometry), far apart.
    let margin = radius + safety + 0.05;
    let pick = |rng: &mut ChaCha8Rng, x0: f64, x1: f64| loop {
        let p = [rng.random_range(x0..x1), rng.random_range(1.0..h - 1.0)];
        if c.clearance(p, p) > margin {
            return Vec2::new(p[0], p[1]);
        }
    };
    let start = pick(&mut rng, 1.0, 10.0);
    let goal = pick(&mut rng, 30.0, 39.0);
    c.world.spec.start = start;
    c.world.spec.goal = goal;
    c
}

/// What one world gave.
#[derive(Debug, Default, Clone, Copy)]
pub struct Tally {
    pub worlds: usize,
    pub paths: usize,
    /// Paths closer than radius + safety to an obstacle (beyond f64 rounding).
    pub unsafe_paths: usize,
    /// Runs whose robot disc entered an obstacle with no collision recorded.
    pub missed_collisions: usize,
    pub runs: usize,
    pub runs_with_collisions: usize,
    /// "No path" where the exact optimum found one that is safe.
    pub wrong_no_path: usize,
    pub no_path: usize,
    pub crashes: usize,
    /// Sample points where the world's colliders and the independent geometry disagree on
    /// the clearance (an obstacle shrunk or grown by its colliders).
    pub collider_mismatches: usize,
    /// Plans whose reported `min_clearance` differs from the truth by more than [`TOL`].
    pub wrong_clearance: usize,
    /// Runs with movers crossing the robot's way, and the steps in which the independent
    /// geometry saw the robot's disc meet a mover's (at a sample or between two).
    pub mover_runs: usize,
    pub mover_contacts: usize,
    /// Of those, contacts that happened between two samples only (at neither end).
    pub between_step_contacts: usize,
    /// Grazing paths given to `validate`, and its wrong verdicts either way.
    pub validations: usize,
    pub false_valid: usize,
    pub false_collision: usize,
}

impl Tally {
    pub fn add(&mut self, o: &Tally) {
        self.worlds += o.worlds;
        self.paths += o.paths;
        self.unsafe_paths += o.unsafe_paths;
        self.missed_collisions += o.missed_collisions;
        self.runs += o.runs;
        self.runs_with_collisions += o.runs_with_collisions;
        self.wrong_no_path += o.wrong_no_path;
        self.no_path += o.no_path;
        self.crashes += o.crashes;
        self.collider_mismatches += o.collider_mismatches;
        self.wrong_clearance += o.wrong_clearance;
        self.mover_runs += o.mover_runs;
        self.mover_contacts += o.mover_contacts;
        self.between_step_contacts += o.between_step_contacts;
        self.validations += o.validations;
        self.false_valid += o.false_valid;
        self.false_collision += o.false_collision;
    }

    /// Every finding that breaks a safety claim.
    pub fn bad(&self) -> usize {
        self.unsafe_paths
            + self.missed_collisions
            + self.wrong_no_path
            + self.crashes
            + self.collider_mismatches
            + self.wrong_clearance
            + self.false_valid
            + self.false_collision
    }
}

/// The exactness contract's tolerance: 1e-9 of the world's size (40).
pub const TOL: f64 = 1e-9 * 40.0;

/// Every planner the sweep checks.
pub const ALGOS: [antnav::planner::Algo; 6] = {
    use antnav::planner::Algo::*;
    [Haco, Ppaco, Mppaco, Astar, Thetastar, Optimal]
};

/// Plan world `seed` with HACO's defaults, check the path, drive it, check the run.
/// `details` collects a line per finding.
pub fn run_case(seed: u64, simulate: bool, details: &mut Vec<String>) -> Tally {
    let (mut t, found) =
        std::panic::catch_unwind(|| check_case(seed, simulate)).unwrap_or_else(|_| {
            let crashed = Tally {
                crashes: 1,
                ..Tally::default()
            };
            (crashed, vec![format!("seed {seed}: panicked")])
        });
    details.extend(found);
    t.worlds = 1;
    t
}

/// Sample points where `c`'s colliders and its independent geometry disagree.
pub fn collider_mismatches(c: &Case, seed: u64, found: &mut Vec<String>) -> usize {
    let mut n = 0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xc011_1de5);
    for _ in 0..256 {
        let p = [
            rng.random_range(0.5..c.size[0] - 0.5),
            rng.random_range(0.5..c.size[1] - 0.5),
        ];
        if c.geo.iter().any(|g| outline_distance(g, p) < TOL) {
            continue;
        }
        let want = if c.geo.iter().any(|g| inside(g, p)) {
            0.0
        } else {
            c.clearance(p, p)
        };
        let got = c.world.clearance(Vec2::new(p[0], p[1]));
        if (got - want).abs() > TOL * (1.0 + want) {
            n += 1;
            found.push(format!(
                "seed {seed}: at {p:?} the colliders say {got}, the geometry {want}"
            ));
        }
    }
    n
}

fn check_case(seed: u64, simulate: bool) -> (Tally, Vec<String>) {
    let mut t = Tally::default();
    let mut found = Vec::new();
    let mut c = case(seed);
    // The colliders against the geometry they were made from, at random points.
    t.collider_mismatches = collider_mismatches(&c, seed, &mut found);
    let grid = antnav::Grid::from_world(&c.world);
    let (s, g) = (c.world.spec.start, c.world.spec.goal);
    let inflation = c.radius + c.safety;
    let mut first_path = None;
    // Every planner; in the CI sample the colony variants other than HACO take turns.
    for (k, &algo) in ALGOS.iter().enumerate() {
        use antnav::planner::Algo;
        if matches!(algo, Algo::Ppaco | Algo::Mppaco)
            && !simulate
            && (seed + k as u64).is_multiple_of(2)
        {
            continue;
        }
        let cfg = HacoConfig {
            seed,
            algo,
            ..HacoConfig::default()
        };
        let r = antnav::Planner::on_grid(&c.world, &grid, cfg.clone())
            .unwrap()
            .run(s, g);
        let name = r.report.algo.clone();
        if r.report.found {
            t.paths += 1;
            let d = c.path_clearance(&r.report.path.points);
            if d < inflation - TOL {
                t.unsafe_paths += 1;
                found.push(format!(
                    "seed {seed} {name}: path clearance {d} < radius + safety {inflation}"
                ));
            }
            let claimed = r.report.min_clearance.unwrap_or(f64::NAN);
            if claimed.is_nan() || (claimed - d).abs() > TOL {
                t.wrong_clearance += 1;
                found.push(format!(
                    "seed {seed} {name}: min_clearance {claimed} claimed, the truth is {d}"
                ));
            }
            if first_path.is_none() {
                first_path = Some(r.report.path.points.clone());
            }
        } else if !r.report.refused {
            t.no_path += 1;
            // The grid baselines take no finer grid: their "no path" is honest when it says
            // it is undecided; only a proof can be wrong. The colony's never may be.
            if !algo.is_colony() && !r.report.no_path_proven {
                continue;
            }
            // The exact optimum over every corner (not the planner's union-corner filter),
            // its path checked by the independent geometry too.
            let los = antnav::planner::LineOfSight::new(&c.world, &grid);
            if let Ok(Some(p)) = antnav::planner::baselines::visibility_graph_path_all_corners(
                &los,
                s,
                g,
                antnav::planner::baselines::MAX_VISIBILITY_VERTICES,
            ) && c.path_clearance(&p) >= inflation + TOL
            {
                t.wrong_no_path += 1;
                found.push(format!(
                    "seed {seed} {name}: no path claimed ({:?}), the optimum found one",
                    r.report.reason
                ));
            }
        }
    }
    graze_validations(&c, seed, &mut t, &mut found);
    if let (true, Some(pts)) = (simulate, first_path) {
        drive_and_check(&mut c, &pts, seed, &mut t, &mut found);
    }
    (t, found)
}

/// `validate` on paths made to graze an obstacle by 1e-4 to 1e-6 inside or outside the
/// robot's radius: its verdict must be the independent geometry's.
fn graze_validations(c: &Case, seed: u64, t: &mut Tally, found: &mut Vec<String>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x0061_a2e0);
    let r = c.radius;
    for _ in 0..12 {
        let gi = rng.random_range(0..c.geo.len());
        let delta = [1e-4, 1e-5, 1e-6][rng.random_range(0..3)]
            * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let (a, b) = match &c.geo[gi] {
            Geo::Circle(ctr, rc) => {
                // A tangent segment at radius + rc + delta from the centre.
                let ang: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let n = [ang.cos(), ang.sin()];
                let d = rc + r + delta;
                let p = [ctr[0] + n[0] * d, ctr[1] + n[1] * d];
                let tl = rng.random_range(0.5..3.0);
                (
                    [p[0] - n[1] * tl, p[1] + n[0] * tl],
                    [p[0] + n[1] * tl, p[1] - n[0] * tl],
                )
            }
            Geo::Polygon(poly) => {
                // Parallel to an edge, offset outwards by radius + delta, as long as it.
                let k = rng.random_range(0..poly.len());
                let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
                let e = sub(q, p);
                let l = dot(e, e).sqrt();
                if l < 1e-3 {
                    continue;
                }
                let mut n = [e[1] / l, -e[0] / l];
                let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
                if inside_polygon([mid[0] + n[0] * 1e-3, mid[1] + n[1] * 1e-3], poly) {
                    n = [-n[0], -n[1]];
                }
                let d = r + delta;
                let f = rng.random_range(0.1..0.45);
                (
                    [p[0] + e[0] * f + n[0] * d, p[1] + e[1] * f + n[1] * d],
                    [q[0] - e[0] * f + n[0] * d, q[1] - e[1] * f + n[1] * d],
                )
            }
        };
        let inside = |p: [f64; 2]| p[0] > 0.0 && p[1] > 0.0 && p[0] < c.size[0] && p[1] < c.size[1];
        if !inside(a) || !inside(b) {
            continue;
        }
        let truth = c.clearance(a, b);
        if (truth - r).abs() <= TOL {
            continue;
        }
        let pts = [Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1])];
        let checks = antnav::validate::Checks {
            start: Some(pts[0]),
            goal: Some(pts[1]),
            ..Default::default()
        };
        let v = antnav::validate::validate(&c.world, &pts, &checks);
        t.validations += 1;
        let collides = v.verdict == antnav::validate::Verdict::Collision;
        if truth > r && collides {
            t.false_collision += 1;
            found.push(format!(
                "seed {seed}: validate says collision for {a:?}-{b:?}, clearance {truth} > radius {r}"
            ));
        } else if truth < r && v.valid {
            t.false_valid += 1;
            found.push(format!(
                "seed {seed}: validate says VALID for {a:?}-{b:?}, clearance {truth} < radius {r}"
            ));
        }
        if (v.min_clearance - truth).abs() > TOL {
            t.wrong_clearance += 1;
            found.push(format!(
                "seed {seed}: validate's min_clearance {} for {a:?}-{b:?}, the truth {truth}",
                v.min_clearance
            ));
        }
    }
}

/// Distance at closest approach of two points moving linearly from `a0` to `a1` and `b0`
/// to `b1` over the same interval.
pub fn closest_approach(a0: [f64; 2], a1: [f64; 2], b0: [f64; 2], b1: [f64; 2]) -> f64 {
    let r0 = sub(a0, b0);
    let dv = sub(sub(a1, a0), sub(b1, b0));
    let vv = dot(dv, dv);
    let tau = if vv == 0.0 {
        0.0
    } else {
        (-dot(r0, dv) / vv).clamp(0.0, 1.0)
    };
    let r = [r0[0] + dv[0] * tau, r0[1] + dv[1] * tau];
    dot(r, r).sqrt()
}

/// Drive `pts` (with fast movers crossing it in one run of two, some at a coarse step) and
/// check every step, and the motion between steps, by the independent geometry.
fn drive_and_check(c: &mut Case, pts: &[Vec2], seed: u64, t: &mut Tally, found: &mut Vec<String>) {
    use antnav::world::{Motion, MoverSpec};
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x00c0_55ed);
    let with_movers = rng.random_bool(0.5);
    let dt = if with_movers && rng.random_bool(0.5) {
        0.25
    } else {
        1.0 / 60.0
    };
    let drive = antnav::sim::DiffDrive::from_spec(&c.world.spec.robot, c.world.spec.cell);
    let scale = antnav::sim::robot::scale(&c.world.spec.robot, c.world.spec.cell);
    let params = antnav::sim::PurePursuitParams::scaled(scale, drive.max_wheel_speed);
    let speed = params.desired_speed;
    // Movers: discs that cross the path at right angles, fast (8 to 30 units/s: several
    // times their own size per step at dt = 0.25), timed to pass a point of the path about
    // when the robot gets there.
    let mut movers: Vec<([f64; 2], [f64; 2], f64)> = Vec::new();
    if with_movers {
        let len = antnav::path::polyline_length(pts);
        for _ in 0..3 {
            let s_at = rng.random_range(0.2..0.8) * len;
            let (mut acc, mut p, mut dir) = (0.0, pts[0], Vec2::X);
            for w in pts.windows(2) {
                let l = w[0].distance(w[1]);
                if acc + l >= s_at && l > 0.0 {
                    dir = (w[1] - w[0]) / l;
                    p = w[0] + dir * (s_at - acc);
                    break;
                }
                acc += l;
            }
            let when = s_at / speed * rng.random_range(0.8..1.3);
            let v = rng.random_range(8.0..30.0);
            let n = Vec2::new(-dir.y, dir.x) * v;
            let c0 = p - n * when;
            let rm = rng.random_range(0.1..0.4);
            movers.push(([c0.x, c0.y], [n.x, n.y], rm));
        }
        c.world.spec.movers = movers
            .iter()
            .enumerate()
            .map(|(k, (c0, v, rm))| MoverSpec {
                name: Some(format!("m{k}")),
                shape: Shape::Circle {
                    center: Vec2::new(c0[0], c0[1]),
                    radius: *rm,
                },
                motion: Motion::Velocity(Vec2::new(v[0], v[1])),
            })
            .collect();
        let spec = c.world.spec.clone();
        c.world = World::new(spec).expect("movers are valid");
        t.mover_runs = 1;
    }
    let mut controller = antnav::sim::PurePursuit::new(pts.to_vec(), params);
    let cfg = antnav::sim::SimConfig {
        dt,
        ..antnav::sim::SimConfig::default()
    };
    let o = antnav::sim::run(&mut c.world, pts, &drive, &mut controller, &cfg, speed);
    t.runs = 1;
    t.runs_with_collisions = (!o.collisions.is_empty()) as usize;
    // Every step's disc by the independent geometry, static obstacles.
    let entered = o.trajectory.iter().find(|p| {
        let q = [p.x, p.y];
        c.clearance(q, q) < c.radius - TOL
    });
    if let Some(p) = entered
        && !o.collisions.iter().any(|k| !k.moving && k.t <= p.t + 1e-9)
    {
        t.missed_collisions = 1;
        found.push(format!(
            "seed {seed}: the robot entered an obstacle at t = {} ({}, {}) unrecorded",
            p.t, p.x, p.y
        ));
    }
    // The static clearance each sample reports, against the truth (runs without movers).
    if !with_movers
        && let Some(p) = o.trajectory.iter().find(|p| {
            let q = [p.x, p.y];
            let truth = if c.geo.iter().any(|g| inside(g, q)) {
                0.0
            } else {
                c.clearance(q, q)
            };
            (p.clearance - truth).abs() > TOL
        })
    {
        t.wrong_clearance += 1;
        found.push(format!(
            "seed {seed}: the run's clearance at t = {} is {}, the truth {}",
            p.t,
            p.clearance,
            c.clearance([p.x, p.y], [p.x, p.y])
        ));
    }
    // The run's least clearance is the truth along every step's chord (runs without movers).
    if !with_movers {
        let truth = o
            .trajectory
            .windows(2)
            .map(|w| c.clearance([w[0].x, w[0].y], [w[1].x, w[1].y]))
            .fold(f64::MAX, f64::min);
        if (o.min_clearance - truth).abs() > TOL {
            t.wrong_clearance += 1;
            found.push(format!(
                "seed {seed}: the run's min_clearance {} where the truth along its motion is {truth}",
                o.min_clearance
            ));
        }
    }
    // Static obstacles between the samples: a step whose chord comes closer than the radius
    // (beyond the tolerance) must have a static collision recorded by its end.
    if let Some(w) = o
        .trajectory
        .windows(2)
        .find(|w| c.clearance([w[0].x, w[0].y], [w[1].x, w[1].y]) < c.radius - TOL)
        && !o
            .collisions
            .iter()
            .any(|k| !k.moving && k.t <= w[1].t + 1e-9)
    {
        t.missed_collisions = 1;
        found.push(format!(
            "seed {seed}: the robot's motion from t = {} to {} met an obstacle unrecorded",
            w[0].t, w[1].t
        ));
    }
    // Movers: between samples k and k + 1 both move linearly (the robot as rapier
    // integrated it, the movers by their constant velocity), so their closest approach is
    // exact. Every contact must be recorded as a collision with a mover by the end of
    // that step; none may be recorded where the discs stayed apart.
    for (mi, (c0, v, rm)) in movers.iter().enumerate() {
        let at = |tt: f64| [c0[0] + v[0] * tt, c0[1] + v[1] * tt];
        let reach = c.radius + rm;
        let name = format!("m{mi}");
        for w in o.trajectory.windows(2) {
            let (a0, a1) = ([w[0].x, w[0].y], [w[1].x, w[1].y]);
            let (b0, b1) = (at(w[0].t), at(w[1].t));
            let d = closest_approach(a0, a1, b0, b1);
            if d >= reach - TOL {
                continue;
            }
            t.mover_contacts += 1;
            let ends = dot(sub(a0, b0), sub(a0, b0))
                .sqrt()
                .min(dot(sub(a1, b1), sub(a1, b1)).sqrt());
            if ends >= reach {
                t.between_step_contacts += 1;
            }
            let recorded = o
                .collisions
                .iter()
                .any(|k| k.moving && k.obstacle == name && k.t <= w[1].t + 1e-9);
            if !recorded {
                t.missed_collisions = 1;
                found.push(format!(
                    "seed {seed}: mover {name} met the robot between t = {} and {} (closest {d}, \
                     reach {reach}) unrecorded",
                    w[0].t, w[1].t
                ));
                break;
            }
        }
        for k in o
            .collisions
            .iter()
            .filter(|k| k.moving && k.obstacle == name)
        {
            // The contact recorded at k.t: at that very time (the robot on its chord through
            // the step, the mover on its line) the discs are within reach, and where the step
            // began apart, k.t is the first contact: the discs just touch.
            let step = o
                .trajectory
                .windows(2)
                .find(|w| w[0].t - 1e-9 <= k.t && k.t <= w[1].t + 1e-9);
            if let Some(w) = step {
                let span = w[1].t - w[0].t;
                let f = if span > 0.0 {
                    (k.t - w[0].t) / span
                } else {
                    0.0
                };
                let r = [
                    w[0].x + (w[1].x - w[0].x) * f,
                    w[0].y + (w[1].y - w[0].y) * f,
                ];
                let m = at(k.t);
                let d = dot(sub(r, m), sub(r, m)).sqrt();
                let apart_before = dot(
                    sub([w[0].x, w[0].y], at(w[0].t)),
                    sub([w[0].x, w[0].y], at(w[0].t)),
                )
                .sqrt()
                    > reach;
                if d > reach + 1e-6 || (apart_before && k.t > w[0].t + 1e-9 && d < reach - 1e-6) {
                    t.false_collision += 1;
                    found.push(format!(
                        "seed {seed}: a collision with {name} recorded at t = {} where the discs \
                         are {d} apart (reach {reach})",
                        k.t
                    ));
                }
            }
        }
    }
}
