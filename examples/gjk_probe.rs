use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::query;
use rapier2d::parry::shape::{ConvexPolygon, Segment};

fn ps(p: Vector, a: Vector, b: Vector) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).length()
}
fn main() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst: f64 = 0.0;
    for _ in 0..200000 {
        let c = Vector::new(rng.random_range(0.0..40.0), rng.random_range(0.0..30.0));
        let n = rng.random_range(3..9);
        let pts: Vec<Vector> = (0..n)
            .map(|_| {
                let a: f64 = rng.random_range(0.0..6.283);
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
        let d = query::distance(&Pose::IDENTITY, &seg, &Pose::IDENTITY, &poly)
            .unwrap()
            .distance;
        let v = poly.points();
        let mut best = f64::MAX;
        for i in 0..v.len() {
            let (p, q) = (v[i], v[(i + 1) % v.len()]);
            best = best
                .min(ps(a, p, q))
                .min(ps(b, p, q))
                .min(ps(p, a, b))
                .min(ps(q, a, b));
        }
        if d > 0.0 && best > 1e-6 {
            worst = worst.max((d - best).abs());
        }
        let cp =
            query::closest_points(&Pose::IDENTITY, &seg, &Pose::IDENTITY, &poly, 100.0).unwrap();
        if let query::ClosestPoints::WithinMargin(p1, p2) = cp {
            if best > 1e-6 {
                worst = worst.max((p1.distance(p2) - best).abs());
            }
        }
    }
    println!("worst abs error {worst:e}");
}
