//! antnav's side of the OMPL anchors for car-like plans (issue #36), machine-readable, for
//! `benches/ompl/run.sh` (which compares them with OMPL's `DubinsStateSpace` and
//! `ReedsSheppStateSpace`).
//!
//! ```text
//! cargo run --release --example car_anchor -- pairs N SEED OUT.csv
//!     N seeded random pose pairs and turning radii, then 20 hand-picked edge cases and 100
//!     goals on a circle of the start; for each the shortest Dubins length
//!     (the minimum over `connections(.., false)`, and the first, cheapest one) and the
//!     shortest Reeds-Shepp length (the minimum over `connections(.., true)`), with the
//!     words, written to OUT.csv; the time per `connections` call printed as JSON.
//! cargo run --release --example car_anchor -- world WORLD.toml
//!     The world's box, start, goal, footprint, safety, turning radius and obstacles (each
//!     as a polygon or a circle), one item a line, for the C++ side to check states against.
//! cargo run --release --example car_anchor -- check WORLD.toml ARCS.txt
//!     The exact clearance (antnav's `World::arc_clearance`, the footprint along the arcs)
//!     of a path given as arcs, one `x y yaw curvature length` a line: OMPL's paths checked
//!     by antnav's own geometry. Prints JSON.
//! ```
//!
//! Only the public API: `antnav::planner::car::connections`, `antnav::world::motion`.

use std::hint::black_box;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

use antnav::World;
use antnav::math::Vec2;
use antnav::planner::car::{CarPath, connections};
use antnav::world::Shape;
use antnav::world::motion::{Arc, Body, Pose};

/// A seeded generator (SplitMix64): the pairs are the same on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// The word of a path: `L`, `S` or `R` and the signed length of each piece, `;` between.
fn word(p: &CarPath) -> String {
    p.pieces
        .iter()
        .map(|a| {
            let k = if a.curvature > 0.0 {
                'L'
            } else if a.curvature < 0.0 {
                'R'
            } else {
                'S'
            };
            format!("{k}{:.17e}", a.length)
        })
        .collect::<Vec<_>>()
        .join(";")
}

fn shortest(ways: &[CarPath]) -> Option<&CarPath> {
    ways.iter().min_by(|a, b| a.length().total_cmp(&b.length()))
}

/// How many [`one_turn`] pairs follow the edge cases.
const ONE_TURN: usize = 100;

/// Hand-picked pairs where the words' formulas meet their edge cases (the same pose, straight
/// ahead and behind, on one circle, half a turn on the spot, goals exactly 2 and 4 radii
/// away, headings a hair off), all from the origin facing +x with radius 1.
fn edge_cases() -> Vec<(Pose, Pose, f64)> {
    let pi = std::f64::consts::PI;
    let o = Pose::new(Vec2::new(0.0, 0.0), 0.0);
    let to = |x: f64, y: f64, yaw: f64| (o, Pose::new(Vec2::new(x, y), yaw), 1.0);
    vec![
        to(0.0, 0.0, 0.0),
        to(5.0, 0.0, 0.0),
        to(-5.0, 0.0, 0.0),
        to(1e-9, 0.0, 0.0),
        to(5.0, 1e-9, 1e-9),
        to(1.0, 1.0, 0.5 * pi),
        to(0.0, 2.0, pi),
        to(0.0, -2.0, pi),
        to(0.0, 0.0, pi),
        to(0.0, 0.0, 0.5 * pi),
        to(2.0, 0.0, pi),
        to(4.0, 0.0, 0.0),
        to(4.0, 0.0, pi),
        to(0.0, 4.0, 0.0),
        to(-2.0, 0.0, 0.0),
        to(-4.0, 0.0, pi),
        to(3.0, 3.0, -0.5 * pi),
        to(1.0, 0.0, 1e-12),
        to(0.0, 1e-6, pi - 1e-9),
        to(-1e-3, 1e-3, -pi + 1e-6),
    ]
}

/// `n` seeded goals on one circle of the start: a single left or right turn of radius rho
/// and angle in (0, 2 pi) (the Dubins words' middle piece of length exactly 0).
fn one_turn(n: usize, seed: u64) -> Vec<(Pose, Pose, f64)> {
    let mut rng = Rng(seed ^ 0xA5A5_A5A5);
    let pi = std::f64::consts::PI;
    (0..n)
        .map(|i| {
            let rho = rng.uniform(0.5, 5.0);
            let from = Pose::new(
                Vec2::new(rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)),
                rng.uniform(-pi, pi),
            );
            let k = if i % 2 == 0 { 1.0 } else { -1.0 } / rho;
            let arc = Arc {
                from,
                curvature: k,
                length: rho * rng.uniform(0.01, 2.0 * pi - 0.01),
            };
            (from, arc.end(), rho)
        })
        .collect()
}

/// The pairs: a third each with the goal within 2 radii, within 6 radii, and within 30 m of
/// the start; headings uniform; radii uniform in [0.5, 5]; then [`edge_cases`] and
/// [`one_turn`].
fn pairs(n: usize, seed: u64) -> Vec<(Pose, Pose, f64)> {
    let mut rng = Rng(seed);
    let pi = std::f64::consts::PI;
    let mut out: Vec<(Pose, Pose, f64)> = (0..n)
        .map(|i| {
            let rho = rng.uniform(0.5, 5.0);
            let from = Pose::new(
                Vec2::new(rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)),
                rng.uniform(-pi, pi),
            );
            let reach = match i % 3 {
                0 => 2.0 * rho,
                1 => 6.0 * rho,
                _ => 30.0,
            };
            let (r, a) = (rng.uniform(0.0, reach), rng.uniform(-pi, pi));
            let to = Pose::new(
                from.at + Vec2::new(r * a.cos(), r * a.sin()),
                rng.uniform(-pi, pi),
            );
            (from, to, rho)
        })
        .collect();
    out.extend(edge_cases());
    out.extend(one_turn(ONE_TURN, seed));
    out
}

fn run_pairs(n: usize, seed: u64, out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let ps = pairs(n, seed);
    let random = n;
    let n = ps.len();
    let mut f = std::io::BufWriter::new(std::fs::File::create(out)?);
    writeln!(
        f,
        "i,x0,y0,yaw0,x1,y1,yaw1,rho,dubins_min,dubins_first,dubins_words,dubins_word,rs_min,rs_first,rs_words,rs_word,kind"
    )?;
    let (mut empty_d, mut empty_rs) = (0usize, 0usize);
    for (i, (a, b, rho)) in ps.iter().enumerate() {
        let d = connections(*a, *b, *rho, false);
        let rs = connections(*a, *b, *rho, true);
        let dm = shortest(&d);
        let rm = shortest(&rs);
        empty_d += dm.is_none() as usize;
        empty_rs += rm.is_none() as usize;
        let len = |p: Option<&CarPath>| p.map_or(f64::NAN, CarPath::length);
        writeln!(
            f,
            "{i},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{},{},{:.17e},{:.17e},{},{},{}",
            a.at.x,
            a.at.y,
            a.yaw,
            b.at.x,
            b.at.y,
            b.yaw,
            rho,
            len(dm),
            len(d.first()),
            d.len(),
            dm.map(word).unwrap_or_default(),
            len(rm),
            len(rs.first()),
            rs.len(),
            rm.map(word).unwrap_or_default(),
            if i < random {
                "random"
            } else if i < ps.len() - ONE_TURN {
                "edge"
            } else {
                "edge_one_turn"
            },
        )?;
    }
    f.flush()?;
    // Time per call: every pair, `reps` times a round, the fastest of `ROUNDS` rounds (the
    // machine may be shared); each side of the crate's `connections` (all the words
    // integrated, checked and sorted, as the planner calls it).
    const ROUNDS: usize = 5;
    let timed = &ps[..random.min(1000)];
    let reps = (20_000 / timed.len().max(1)).max(1);
    let mut timing = Vec::new();
    for reverse in [false, true] {
        let mut best = f64::INFINITY;
        for _ in 0..ROUNDS {
            let t0 = Instant::now();
            for _ in 0..reps {
                for (a, b, rho) in timed {
                    black_box(connections(black_box(*a), black_box(*b), *rho, reverse));
                }
            }
            best = best.min(t0.elapsed().as_secs_f64() * 1e9 / (reps * timed.len()) as f64);
        }
        timing.push(format!(
            "\"{}_ns_per_call\": {best:.1}",
            if reverse { "reeds_shepp" } else { "dubins" }
        ));
    }
    println!(
        "{{\"pairs\": {n}, \"seed\": {seed}, \"calls_per_round\": {}, \"rounds\": {ROUNDS}, {}, \"no_dubins\": {empty_d}, \"no_reeds_shepp\": {empty_rs}}}",
        reps * timed.len(),
        timing.join(", ")
    );
    Ok(())
}

fn polygon_of(shape: &Shape) -> Option<Vec<Vec2>> {
    match shape {
        Shape::Polygon { points } => Some(points.clone()),
        Shape::Rectangle {
            center,
            size,
            angle_deg,
        } => {
            let (s, c) = angle_deg.to_radians().sin_cos();
            let (hx, hy) = (0.5 * size.x, 0.5 * size.y);
            Some(
                [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
                    .iter()
                    .map(|&(x, y)| *center + Vec2::new(c * x - s * y, s * x + c * y))
                    .collect(),
            )
        }
        Shape::Circle { .. } => None,
    }
}

fn points(pts: &[Vec2]) -> String {
    let mut s = format!("{}", pts.len());
    for p in pts {
        s += &format!(" {:.17e} {:.17e}", p.x, p.y);
    }
    s
}

fn run_world(file: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let world = World::from_file(file)?;
    let spec = &world.spec;
    let robot = &spec.robot;
    let car = robot
        .drive
        .car()
        .ok_or("the world's robot is not car-like (drive = \"ackermann\")")?;
    let lo = world.origin;
    println!(
        "bounds {} {} {} {}",
        lo.x,
        lo.y,
        lo.x + spec.width,
        lo.y + spec.height
    );
    let start_yaw = robot.start_heading_deg.unwrap_or(0.0).to_radians();
    println!("start {} {} {}", spec.start.x, spec.start.y, start_yaw);
    match robot.goal_heading_deg {
        Some(d) => println!("goal {} {} {}", spec.goal.x, spec.goal.y, d.to_radians()),
        None => println!("goal {} {} free", spec.goal.x, spec.goal.y),
    }
    println!("radius {:.17e}", car.min_turning_radius());
    println!("reverse {}", car.reverse as u8);
    println!("safety {}", robot.safety);
    match &robot.footprint {
        Some(fp) => println!("footprint {}", points(fp.outline())),
        None => println!("disc {}", robot.radius),
    }
    for (_, o) in world.active_obstacles() {
        match (&o.shape, polygon_of(&o.shape)) {
            (_, Some(p)) => println!("polygon {}", points(&p)),
            (Shape::Circle { center, radius }, None) => {
                println!("circle {} {} {}", center.x, center.y, radius)
            }
            _ => unreachable!(),
        }
    }
    Ok(())
}

fn run_check(file: &Path, arcs: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let world = World::from_file(file)?;
    let robot = &world.spec.robot;
    let body = match &robot.footprint {
        Some(fp) => Body::Footprint(fp),
        None => Body::Disc(robot.radius),
    };
    let text = std::fs::read_to_string(arcs)?;
    let (mut clearance, mut length, mut gap, mut n) = (f64::INFINITY, 0.0, 0.0f64, 0usize);
    let mut last: Option<Pose> = None;
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()?;
        let [x, y, yaw, curvature, len] = v[..] else {
            return Err(format!("not `x y yaw curvature length`: {line}").into());
        };
        let arc = Arc {
            from: Pose::new(Vec2::new(x, y), yaw),
            curvature,
            length: len,
        };
        if let Some(p) = last {
            gap = gap.max(p.at.distance(arc.from.at));
        }
        last = Some(arc.end());
        clearance = clearance.min(world.arc_clearance(body, &arc).0);
        length += len.abs();
        n += 1;
    }
    println!(
        "{{\"arcs\": {n}, \"length\": {length:.6}, \"clearance\": {clearance:.6}, \"safety\": {}, \"keeps_safety\": {}, \"largest_gap_between_arcs\": {gap:.3e}}}",
        robot.safety,
        clearance >= robot.safety - world.tolerance()
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage =
        "usage: car_anchor pairs N SEED OUT.csv | world WORLD.toml | check WORLD.toml ARCS.txt";
    match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["pairs", n, seed, out] => run_pairs(n.parse()?, seed.parse()?, Path::new(out)),
        ["world", file] => run_world(Path::new(file)),
        ["check", file, arcs] => run_check(Path::new(file), Path::new(arcs)),
        _ => Err(usage.into()),
    }
}
