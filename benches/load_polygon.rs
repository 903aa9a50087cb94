//! Loading polygon obstacles (issue #12): parse, check simplicity, triangulate, merge into
//! convex pieces, build the colliders. Combs (many reflex corners, one piece per tooth) and
//! star outlines (vertices at random radii round a centre, like a traced scan) of 1k-16k
//! vertices: the cost should grow like n log n (a 4k comb took 12 s, 8k 103 s before).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

fn world_text(points: &[(f64, f64)], w: f64, h: f64) -> String {
    let pts: Vec<String> = points.iter().map(|(x, y)| format!("[{x}, {y}]")).collect();
    format!(
        "name = 'poly'\nwidth = {w}\nheight = {h}\ncell = 1\nstart = [1, 1]\ngoal = [{}, {}]\n\
         [[obstacles]]\nshape = 'polygon'\npoints = [{}]\n",
        w - 1.0,
        h - 1.0,
        pts.join(", ")
    )
}

fn comb(n: usize) -> String {
    let teeth = n / 4;
    let mut pts = Vec::new();
    for i in 0..teeth {
        let x = 10.0 + 2.0 * i as f64;
        pts.extend([(x, 10.0), (x, 50.0), (x + 1.0, 50.0), (x + 1.0, 12.0)]);
    }
    let end = 10.0 + 2.0 * teeth as f64;
    pts.extend([(end, 12.0), (end, 8.0), (10.0, 8.0)]);
    world_text(&pts, end + 20.0, 60.0)
}

fn star(n: usize) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    let pts: Vec<(f64, f64)> = angles
        .iter()
        .map(|a| {
            let r = rng.random_range(20.0..90.0f64);
            (100.0 + r * a.cos(), 100.0 + r * a.sin())
        })
        .collect();
    world_text(&pts, 200.0, 200.0)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("load_polygon");
    g.sample_size(10);
    for n in [1_000usize, 4_000, 16_000] {
        for (name, text) in [("comb", comb(n)), ("star", star(n))] {
            g.bench_with_input(BenchmarkId::new(name, n), &text, |b, t| {
                b.iter(|| antnav::World::from_toml(t, None).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // No plots: the machine has no fonts for criterion's charts.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
