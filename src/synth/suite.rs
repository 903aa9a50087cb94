//! Seeded random worlds of the quality suite (issue #11, section 4): the obstacle layouts
//! where a planner's path is most often longer than it need be. Each family is a kind of
//! place robots meet: U-traps, gaps between discs, slits just wider than the robot, dense
//! clutter, baffles, and a large cluttered map of a million cells.
//!
//! ```
//! use antnav::synth::suite::{self, Family};
//! let spec = suite::world(Family::Slit, 3).unwrap();
//! let again = suite::world(Family::Slit, 3).unwrap();
//! assert_eq!(spec, again); // the same seed, the same world
//! let world = antnav::World::new(spec).unwrap();
//! assert!(world.check_endpoint(world.spec.start, "start").is_ok());
//! ```

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;

use crate::math::Vec2;
use crate::world::{Obstacle, RobotSpec, Shape, World, WorldSpec};

/// The suite's families.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// A U-shaped obstacle between start and goal, open towards or away from the start,
    /// the start sometimes inside it.
    UTrap,
    /// A column of discs across the world with gaps of random width between them, some
    /// narrower than the robot.
    DiscGap,
    /// A wall across the world with a slit 5-30 % wider than the robot (with its safety)
    /// and a wide door farther off.
    Slit,
    /// 15-40 rotated rectangles, convex polygons and discs.
    Clutter,
    /// Walls from the top and the bottom in turn, each leaving a gap at the other side.
    Baffles,
    /// A 300 x 200 world at cell 0.25 (1200 x 800 cells) with 60-120 obstacles.
    Large,
}

impl Family {
    /// Every family, in the quality suite's order.
    pub const ALL: [Family; 6] = [
        Family::UTrap,
        Family::DiscGap,
        Family::Slit,
        Family::Clutter,
        Family::Baffles,
        Family::Large,
    ];

    /// The family's name, as its worlds are named (`u-trap-7`) and reports list it.
    pub fn name(self) -> &'static str {
        match self {
            Family::UTrap => "u-trap",
            Family::DiscGap => "disc-gap",
            Family::Slit => "slit",
            Family::Clutter => "clutter",
            Family::Baffles => "baffles",
            Family::Large => "large",
        }
    }
}

/// Draws per world before giving up on start and goal clear of every obstacle.
const TRIES: usize = 50;

/// The world of `family` for `seed`, with start and goal clear of the obstacles grown by
/// radius + safety; `None` if no such layout came up in a few dozen draws (rare).
pub fn world(family: Family, seed: u64) -> Option<WorldSpec> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ ((family as u64 + 1) << 48));
    for _ in 0..TRIES {
        let spec = draw(family, seed, &mut rng);
        let Ok(w) = World::new(spec.clone()) else {
            continue;
        };
        if w.check_endpoint(spec.start, "start").is_ok()
            && w.check_endpoint(spec.goal, "goal").is_ok()
            && spec.start.distance(spec.goal) > 10.0 * spec.cell
        {
            return Some(spec);
        }
    }
    None
}

fn rect(c: Vec2, size: Vec2, angle_deg: f64) -> Obstacle {
    Obstacle {
        name: None,
        shape: Shape::Rectangle {
            center: c,
            size,
            angle_deg,
        },
    }
}

fn disc(c: Vec2, r: f64) -> Obstacle {
    Obstacle {
        name: None,
        shape: Shape::Circle {
            center: c,
            radius: r,
        },
    }
}

/// A convex polygon of `k` corners at random angles round `c`, radii in [r/2, r].
fn blob(rng: &mut ChaCha8Rng, c: Vec2, r: f64) -> Obstacle {
    let k = rng.random_range(3..=6);
    let mut angles: Vec<f64> = (0..k)
        .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    let pts: Vec<Vec2> = angles
        .iter()
        .map(|&a| c + Vec2::new(a.cos(), a.sin()) * rng.random_range(0.5 * r..r))
        .collect();
    // The convex hull keeps it convex; fewer than 3 distinct corners falls back to a disc.
    let hull = rapier2d::parry::transformation::convex_hull(&pts);
    if hull.len() < 3 {
        return disc(c, 0.5 * r);
    }
    Obstacle {
        name: None,
        shape: Shape::Polygon { points: hull },
    }
}

fn clutter(rng: &mut ChaCha8Rng, n: usize, w: f64, h: f64, scale: f64) -> Vec<Obstacle> {
    (0..n)
        .map(|_| {
            let c = Vec2::new(
                rng.random_range(0.05 * w..0.95 * w),
                rng.random_range(0.0..h),
            );
            match rng.random_range(0..3) {
                0 => rect(
                    c,
                    Vec2::new(
                        rng.random_range(1.0..6.0) * scale,
                        rng.random_range(1.0..6.0) * scale,
                    ),
                    rng.random_range(0.0..180.0),
                ),
                1 => {
                    let r = rng.random_range(1.5..5.0) * scale;
                    blob(rng, c, r)
                }
                _ => disc(c, rng.random_range(0.8..3.0) * scale),
            }
        })
        .collect()
}

/// The size, cell and ends every family's world starts from, drawn before its obstacles;
/// a family may move the ends (a start inside the U-trap, clutter's corners) or resize the
/// world (the large map).
struct Frame {
    w: f64,
    h: f64,
    cell: f64,
    start: Vec2,
    goal: Vec2,
}

impl Frame {
    /// 100-200 x 60-120 at cell 1, the start 4-10 in from the left, the goal as far in from
    /// the right, both in the middle 60 % of the height.
    fn draw(rng: &mut ChaCha8Rng) -> Self {
        let w = rng.random_range(100.0f64..200.0).round();
        let h = rng.random_range(60.0f64..120.0).round();
        let start = Vec2::new(
            rng.random_range(4.0..10.0),
            rng.random_range(0.2 * h..0.8 * h),
        );
        let goal = Vec2::new(
            w - rng.random_range(4.0..10.0),
            rng.random_range(0.2 * h..0.8 * h),
        );
        Frame {
            w,
            h,
            cell: 1.0,
            start,
            goal,
        }
    }
}

/// One draw of `family`'s world for `seed`: the robot, the frame, then the family's
/// obstacles, every value from `rng` in that order (a seed's world is the same world
/// whatever else changes). The start and goal may still be blocked: [`world`] draws again.
fn draw(family: Family, seed: u64, rng: &mut ChaCha8Rng) -> WorldSpec {
    let robot = RobotSpec {
        radius: rng.random_range(0.3..1.5),
        safety: rng.random_range(0.1..0.5),
        ..Default::default()
    };
    let infl = robot.radius + robot.safety;
    let mut f = Frame::draw(rng);
    let obstacles = match family {
        Family::UTrap => u_trap(rng, &mut f),
        Family::DiscGap => disc_gap(rng, &f, infl),
        Family::Slit => slit(rng, &f, infl),
        Family::Clutter => corner_to_corner_clutter(rng, &mut f),
        Family::Baffles => baffles(rng, &f),
        Family::Large => large(rng, &mut f),
    };
    WorldSpec {
        name: format!("{}-{seed}", family.name()),
        description: Some(format!("quality suite: {}, seed {seed}", family.name())),
        units: None,
        width: f.w,
        height: f.h,
        cell: f.cell,
        start: f.start,
        goal: f.goal,
        robot,
        obstacles,
        unmapped: Vec::new(),
        movers: Vec::new(),
    }
}

/// A U of wall thickness 2-5 in the middle, open towards the start or away from it, the
/// start inside it 40 % of the time; up to 5 pieces of clutter about.
fn u_trap(rng: &mut ChaCha8Rng, f: &mut Frame) -> Vec<Obstacle> {
    let (w, h) = (f.w, f.h);
    let (uw, uh) = (
        rng.random_range(20.0..0.4 * w),
        rng.random_range(20.0..0.7 * h),
    );
    let t = rng.random_range(2.0..5.0);
    let c = Vec2::new(0.5 * w, 0.5 * h);
    let (x0, x1, y0, y1) = (
        c.x - uw / 2.0,
        c.x + uw / 2.0,
        c.y - uh / 2.0,
        c.y + uh / 2.0,
    );
    // Open to the left (towards the start) or to the right.
    let open_left = rng.random_bool(0.5);
    let pts = if open_left {
        vec![
            [x0, y0],
            [x1, y0],
            [x1, y1],
            [x0, y1],
            [x0, y1 - t],
            [x1 - t, y1 - t],
            [x1 - t, y0 + t],
            [x0, y0 + t],
        ]
    } else {
        vec![
            [x1, y0],
            [x0, y0],
            [x0, y1],
            [x1, y1],
            [x1, y1 - t],
            [x0 + t, y1 - t],
            [x0 + t, y0 + t],
            [x1, y0 + t],
        ]
    };
    if rng.random_bool(0.4) {
        // Start inside the trap.
        f.start = Vec2::new(c.x + rng.random_range(-0.2..0.2) * uw, c.y);
    }
    let mut obs = vec![Obstacle {
        name: Some("u".into()),
        shape: Shape::Polygon {
            points: pts.into_iter().map(|[x, y]| Vec2::new(x, y)).collect(),
        },
    }];
    let n = rng.random_range(0..6);
    obs.extend(clutter(rng, n, w, h, 1.0));
    obs
}

/// A column of discs of radius 4-14 across the middle, bottom to top, with gaps of 0.8 to
/// 3 times the inflated robot's width between them (the narrow ones it cannot pass).
fn disc_gap(rng: &mut ChaCha8Rng, f: &Frame, infl: f64) -> Vec<Obstacle> {
    let x = 0.5 * f.w;
    let mut y = 0.0;
    let mut obs = Vec::new();
    while y < f.h {
        let r = rng.random_range(4.0..14.0);
        let gap = 2.0 * infl * rng.random_range(0.8..3.0);
        obs.push(disc(Vec2::new(x + rng.random_range(-3.0..3.0), y + r), r));
        y += 2.0 * r + gap;
    }
    obs
}

/// A wall across the world with a slit 5-30 % wider than the inflated robot near the
/// middle and a wide door near the top or the bottom; up to 7 pieces of clutter about.
fn slit(rng: &mut ChaCha8Rng, f: &Frame, infl: f64) -> Vec<Obstacle> {
    let (w, h) = (f.w, f.h);
    let x = rng.random_range(0.35..0.65) * w;
    let t = rng.random_range(1.0..4.0);
    let slit = 2.0 * infl * rng.random_range(1.05..1.3);
    let door = rng.random_range(4.0..8.0) * infl;
    let ys = rng.random_range(0.3..0.7) * h;
    let yd = if rng.random_bool(0.5) {
        rng.random_range(0.05..0.2) * h
    } else {
        rng.random_range(0.8..0.95) * h
    };
    // Wall pieces between the openings, sorted bottom to top.
    let mut cuts = [
        (ys - slit / 2.0, ys + slit / 2.0),
        (yd - door / 2.0, yd + door / 2.0),
    ];
    cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut obs = Vec::new();
    let mut lo = 0.0f64;
    for (a, b) in cuts.into_iter().chain([(h, h)]) {
        if a > lo {
            obs.push(rect(
                Vec2::new(x, (lo + a) / 2.0),
                Vec2::new(t, a - lo),
                0.0,
            ));
        }
        lo = lo.max(b);
    }
    let n = rng.random_range(0..8);
    obs.extend(clutter(rng, n, w, h, 1.0));
    obs
}

/// 15-40 pieces of clutter, the start near the lower-left corner and the goal near the
/// upper-right one (a diagonal through all of it).
fn corner_to_corner_clutter(rng: &mut ChaCha8Rng, f: &mut Frame) -> Vec<Obstacle> {
    f.start = Vec2::new(rng.random_range(3.0..8.0), rng.random_range(3.0..8.0));
    f.goal = Vec2::new(
        f.w - rng.random_range(3.0..8.0),
        f.h - rng.random_range(3.0..8.0),
    );
    let n = rng.random_range(15..=40);
    clutter(rng, n, f.w, f.h, 1.5)
}

/// 3-6 walls tilted up to 15 degrees, evenly spaced, from the bottom and the top in turn,
/// each 60-85 % of the height: the way snakes round their free ends.
fn baffles(rng: &mut ChaCha8Rng, f: &Frame) -> Vec<Obstacle> {
    let (w, h) = (f.w, f.h);
    let k = rng.random_range(3..=6);
    let t = rng.random_range(1.0..3.0);
    (0..k)
        .map(|i| {
            let x = w * (i as f64 + 1.0) / (k as f64 + 1.0);
            let len = h * rng.random_range(0.6..0.85);
            let y = if i % 2 == 0 { len / 2.0 } else { h - len / 2.0 };
            let tilt = rng.random_range(-15.0..15.0);
            rect(Vec2::new(x, y), Vec2::new(t, len), tilt)
        })
        .collect()
}

/// The large map: 300 x 200 at cell 0.25 whatever the frame drew, the ends near the left
/// and right sides, and 60-120 pieces of clutter of 2.5 times the usual size.
fn large(rng: &mut ChaCha8Rng, f: &mut Frame) -> Vec<Obstacle> {
    (f.w, f.h, f.cell) = (300.0, 200.0, 0.25);
    f.start = Vec2::new(rng.random_range(3.0..10.0), rng.random_range(3.0..197.0));
    f.goal = Vec2::new(rng.random_range(290.0..297.0), rng.random_range(3.0..197.0));
    let n = rng.random_range(60..=120);
    clutter(rng, n, f.w, f.h, 2.5)
}
