//! How exact parry2d-f64's distances are (issue #41): 200,000 random segments against
//! random convex polygons, parry's `distance` and `closest_points` (GJK) against the closed
//! form (the least of the four point-to-segment distances per edge, where the two do not
//! meet). The exactness contract needs them within 1e-9 of the world's size.
//!
//! ```sh
//! cargo run --release --example gjk_precision
//! ```

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::query;
use rapier2d::parry::shape::{ConvexPolygon, Segment};

fn point_segment(p: Vector, a: Vector, b: Vector) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).length()
}

fn main() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst: f64 = 0.0;
    let mut measured = 0usize;
    for _ in 0..200_000 {
        let c = Vector::new(rng.random_range(0.0..40.0), rng.random_range(0.0..30.0));
        let n = rng.random_range(3..9);
        let pts: Vec<Vector> = (0..n)
            .map(|_| {
                let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let r: f64 = rng.random_range(0.1..4.0);
                c + Vector::new(a.cos() * r, a.sin() * r)
            })
            .collect();
        let Some(poly) = ConvexPolygon::from_convex_hull(&pts) else {
            continue;
        };
        let a = Vector::new(rng.random_range(0.0..40.0), rng.random_range(0.0..30.0));
        let b = a + Vector::new(rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0));
        let seg = Segment::new(a, b);
        let v = poly.points();
        let mut best = f64::MAX;
        for i in 0..v.len() {
            let (p, q) = (v[i], v[(i + 1) % v.len()]);
            best = best
                .min(point_segment(a, p, q))
                .min(point_segment(b, p, q))
                .min(point_segment(p, a, b))
                .min(point_segment(q, a, b));
        }
        // Apart by more than a micrometre: the closed form holds (they do not cross).
        if best <= 1e-6 {
            continue;
        }
        measured += 1;
        let d = query::distance(&Pose::IDENTITY, &seg, &Pose::IDENTITY, &poly)
            .unwrap()
            .distance;
        worst = worst.max((d - best).abs());
        let cp = query::closest_points(&Pose::IDENTITY, &seg, &Pose::IDENTITY, &poly, 100.0);
        if let Ok(query::ClosestPoints::WithinMargin(p1, p2)) = cp {
            worst = worst.max((p1.distance(p2) - best).abs());
        }
    }
    println!("{measured} segment-polygon pairs apart: worst |parry - closed form| = {worst:e}");
}
