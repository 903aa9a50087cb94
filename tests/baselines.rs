//! Baselines and map imports (issue #6).

use crate::common;

use std::path::Path;

use antnav::Grid;
use antnav::maps;
use antnav::math::Vec2;
use antnav::planner::Algo;
use antnav::planner::{HacoConfig, Problem, baselines};

/// Octile length of a cell path, from the steps between consecutive cell centres.
fn octile_len(grid: &Grid, cells: &[usize]) -> f64 {
    cells
        .windows(2)
        .map(|w| {
            let (a, b) = (grid.coords(w[0]), grid.coords(w[1]));
            let diag = a.0 != b.0 && a.1 != b.1;
            if diag { std::f64::consts::SQRT_2 } else { 1.0 }
        })
        .sum::<f64>()
        * grid.cell
}

#[test]
fn astar_equals_the_scen_optimum_on_every_shipped_moving_ai_scenario() {
    for map in ["arena", "den312d", "Berlin_0_256"] {
        let mp = format!("tests/data/{map}.map");
        let world = maps::load_world(Path::new(&mp)).unwrap();
        let grid = Grid::from_world(&world);
        let m = maps::read_movingai(Path::new(&mp)).unwrap();
        let pairs = maps::read_scen(Path::new(&format!("{mp}.scen"))).unwrap();
        assert!(pairs.len() > 50, "{map}: {} pairs", pairs.len());
        for (k, p) in pairs.iter().enumerate() {
            let (s, g) = (
                m.centre_top(p.start.0, p.start.1),
                m.centre_top(p.goal.0, p.goal.1),
            );
            let prob = Problem::new(&world, &grid, s, g)
                .unwrap_or_else(|e| panic!("{map} pair {k}: {e:?}"));
            let cells =
                baselines::astar_cells(&prob).unwrap_or_else(|| panic!("{map} pair {k}: no path"));
            let len = octile_len(&grid, &cells);
            // The files print lengths to about 6 significant digits.
            assert!(
                (len - p.optimal).abs() <= 1e-4 * p.optimal.max(1.0),
                "{map} pair {k}: A* {len} vs .scen {}",
                p.optimal
            );
        }
    }
}

#[test]
fn the_classic_aco_map_matches_its_reference_lengths() {
    let path = Path::new("tests/data/classic_20x20.txt");
    let world = maps::load_world(path).unwrap();
    let grid = Grid::from_world(&world);
    let (s, g) = (world.spec.start, world.spec.goal);
    let run = |algo| {
        let cfg = HacoConfig {
            algo,
            ..HacoConfig::default()
        };
        antnav::Planner::on_grid(&world, &grid, cfg.clone())
            .unwrap()
            .run(s, g)
            .report
            .length
            .unwrap() as f64
    };
    // 8-connected without corner cutting: 37.8995 (the file's header).
    assert!((run(Algo::Astar) - 37.8995).abs() < 1e-3);
    // True Euclidean shortest path round the obstacle squares: 32.7581, which the
    // visibility graph may exceed by its stated bound only.
    let opt = run(Algo::Optimal);
    assert!(
        opt >= 32.7581 - 1e-3 && opt <= 32.7581 * (1.0 + baselines::optimal_error_bound()) + 1e-2,
        "{opt}"
    );
    // Any-angle planners land between the two.
    let theta = run(Algo::Thetastar);
    assert!(theta < 37.8995 && theta > opt, "{theta}");
}

#[test]
fn optimal_is_a_lower_bound_for_every_planner_on_the_shipped_worlds() {
    for w in ["paper", "zigzag", "u_trap"] {
        let world = antnav::World::from_file(Path::new(&format!("worlds/{w}.toml"))).unwrap();
        let grid = Grid::from_world(&world);
        let (s, g) = (world.spec.start, world.spec.goal);
        let len = |algo| {
            let cfg = HacoConfig {
                algo,
                ..HacoConfig::default()
            };
            antnav::Planner::on_grid(&world, &grid, cfg.clone())
                .unwrap()
                .run(s, g)
                .report
        };
        let opt = len(Algo::Optimal);
        let o = opt.length.unwrap();
        assert!(
            world
                .path_hit(&opt.path.points, world.inflation() * 0.999)
                .is_none(),
            "{w}: optimal path collides"
        );
        for algo in [Algo::Haco, Algo::Astar, Algo::Thetastar] {
            let l = len(algo).length.unwrap();
            assert!(l >= o * (1.0 - 1e-4), "{w} {algo:?}: {l} < optimal {o}");
        }
        // The default HACO is within 2 % of the optimum (issue #6 target).
        let h = len(Algo::Haco).length.unwrap();
        assert!(h <= o * 1.02, "{w}: HACO {h} vs optimal {o}");
    }
}

#[test]
fn a_ros_map_plans_and_its_obstacles_are_where_the_image_says() {
    let world = maps::load_world(Path::new("tests/data/nav2_crop.yaml")).unwrap();
    assert_eq!(world.spec.cell, 0.05);
    assert_eq!((world.spec.width, world.spec.height), (12.0, 8.0));
    let grid = Grid::from_world(&world);
    let m = maps::read_ros(Path::new("tests/data/nav2_crop.yaml")).unwrap();
    // Every occupied pixel's centre is inside a collider; every free one is not.
    for j in 0..m.rows {
        for i in 0..m.cols {
            let c = Vec2::new((i as f64 + 0.5) * 0.05, (j as f64 + 0.5) * 0.05);
            assert_eq!(
                world.clearance(c) == 0.0,
                m.is_occupied(i, j),
                "pixel {i},{j}"
            );
        }
    }
    assert!(grid.blocked_fraction() > 0.01);
    let r = antnav::Planner::on_grid(&world, &grid, HacoConfig::default())
        .unwrap()
        .run(Vec2::new(0.5, 0.5), Vec2::new(11.5, 7.5))
        .report;
    assert!(r.found);
}

#[test]
fn a_ros_map_origin_puts_the_world_in_the_map_frame() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy("tests/data/nav2_crop.pgm", dir.path().join("nav2_crop.pgm")).unwrap();
    let yaml = std::fs::read_to_string("tests/data/nav2_crop.yaml").unwrap();
    let shifted = yaml.replace(
        "origin: [0.0, 0.000000, 0.000000]",
        "origin: [-6.0, -4.0, 0.0]",
    );
    assert_ne!(shifted, yaml);
    let p = dir.path().join("shifted.yaml");
    std::fs::write(&p, &shifted).unwrap();
    let world = maps::load_world(&p).unwrap();
    assert_eq!(world.origin, Vec2::new(-6.0, -4.0));
    let m = maps::read_ros(&p).unwrap();
    for j in (0..m.rows).step_by(7) {
        for i in (0..m.cols).step_by(7) {
            let c = Vec2::new(
                -6.0 + (i as f64 + 0.5) * 0.05,
                -4.0 + (j as f64 + 0.5) * 0.05,
            );
            assert_eq!(
                world.clearance(c) == 0.0,
                m.is_occupied(i, j),
                "pixel {i},{j}"
            );
        }
    }
    let grid = Grid::from_world(&world);
    let (s, g) = (Vec2::new(-5.5, -3.5), Vec2::new(5.5, 3.5));
    assert!(world.check_endpoint(s, "start").is_ok());
    assert!(
        world
            .check_endpoint(Vec2::new(0.5, 0.5) + Vec2::new(6.0, 4.0), "goal")
            .is_err(),
        "outside the shifted world"
    );
    let r = antnav::Planner::on_grid(&world, &grid, HacoConfig::default())
        .unwrap()
        .run(s, g)
        .report;
    assert!(r.found);
    assert_eq!(r.path.points[0], s);
    for p in &r.path.points {
        assert!(
            p.x >= -6.0 && p.x <= 6.0 && p.y >= -4.0 && p.y <= 4.0,
            "{p:?}"
        );
    }
    assert!(world.path_hit(&r.path.points, 1e-4).is_none());
    // The same plan as in the unshifted map, moved: the colony sees the same geometry.
    let plain = maps::load_world(Path::new("tests/data/nav2_crop.yaml")).unwrap();
    let pg = Grid::from_world(&plain);
    let off = Vec2::new(6.0, 4.0);
    let r0 = antnav::Planner::on_grid(&plain, &pg, HacoConfig::default())
        .unwrap()
        .run(s + off, g + off)
        .report;
    let (l0, l1) = (r0.length.unwrap(), r.length.unwrap());
    assert!((l0 - l1).abs() <= 0.01 * l0, "{l0} vs {l1}");
    // A rotated map frame is refused.
    let q = dir.path().join("yaw.yaml");
    std::fs::write(
        &q,
        yaml.replace(
            "origin: [0.0, 0.000000, 0.000000]",
            "origin: [0.0, 0.0, 0.5]",
        ),
    )
    .unwrap();
    let e = maps::load_world(&q).err().unwrap().to_string();
    assert!(e.contains("yaw.yaml") && e.contains("origin: a yaw"), "{e}");
}

#[test]
fn random_pairs_are_free_connected_and_far_enough_apart() {
    let world = antnav::World::from_file(Path::new("worlds/clutter.toml")).unwrap();
    let grid = Grid::from_world(&world);
    let pairs = antnav::runs::bench::random_pairs(&world, &grid, 12, 50.0, 3);
    assert_eq!(pairs.len(), 12);
    for (s, g) in &pairs {
        assert!(s.distance(*g) >= 50.0);
        assert!(
            world.check_endpoint(*s, "start").is_ok() && world.check_endpoint(*g, "goal").is_ok()
        );
        let p = Problem::new(&world, &grid, *s, *g).unwrap();
        assert!(
            baselines::astar_cells(&p).is_some(),
            "{s:?} -> {g:?} not connected"
        );
    }
    assert_eq!(
        pairs,
        antnav::runs::bench::random_pairs(&world, &grid, 12, 50.0, 3),
        "seeded"
    );
}

fn optimal_len(world: &antnav::World) -> Option<f64> {
    let grid = Grid::from_world(world);
    let cfg = HacoConfig {
        algo: Algo::Optimal,
        ..HacoConfig::default()
    };
    let r = antnav::Planner::on_grid(world, &grid, cfg.clone())
        .unwrap()
        .run(world.spec.start, world.spec.goal);
    if r.report.length.is_some() {
        // Exact-safe, by the independent validator.
        let v = antnav::validate::validate(
            world,
            &r.report.path.points,
            &antnav::validate::Checks::default(),
        );
        assert!(v.valid, "{:?}", v.problems);
    }
    r.report.length
}

/// Round a disc: two tangents and the arc between them (centre `d` from both ends).
fn round_disc(radius: f64, d: f64) -> f64 {
    let t = (d * d - radius * radius).sqrt();
    let a = (radius / d).acos();
    2.0 * t + radius * (std::f64::consts::PI - 2.0 * a)
}

#[test]
fn optimal_keeps_its_bound_in_a_large_world_and_a_long_narrow_one() {
    // Issue #12: 2.15 % above the analytic optimum in a 10,000 x 10,000 world (the margin
    // grew with the world), and "no path" in a 1e6 x 60 world.
    let big = antnav::World::from_toml(
        "name = 'b'\nwidth = 10000\nheight = 10000\ncell = 4\nstart = [5000, 5010]\n\
         goal = [5040, 5010]\n[robot]\nradius = 0.5\nsafety = 0\n[[obstacles]]\n\
         shape = 'circle'\ncenter = [5020, 5010]\nradius = 5\n",
        None,
    )
    .unwrap();
    let want = round_disc(5.5, 20.0);
    let got = optimal_len(&big).unwrap();
    let bound = baselines::optimal_error_bound();
    assert!(
        got >= want * (1.0 - 1e-5) && got <= want * (1.0 + bound),
        "{got} vs {want} (bound {bound})"
    );
    // A wall from the floor to 2/3 of the height: over it, in a 1e6 m corridor.
    let long = antnav::World::from_toml(
        "name = 'l'\nwidth = 1000000\nheight = 60\ncell = 5\nstart = [10, 20]\n\
         goal = [999990, 20]\n[robot]\nradius = 1\nsafety = 0\n[[obstacles]]\n\
         shape = 'rectangle'\ncenter = [500000, 20]\nsize = [10, 40]\n",
        None,
    )
    .unwrap();
    let got = optimal_len(&long).expect("a path over the wall");
    assert!(got >= 999_980.0, "{got}");
}

#[test]
fn optimal_plans_among_hundreds_of_rectangles() {
    // Issue #12: it gave up at about 60 rectangles (4,000 vertices) though the README
    // promised 4,000 corners; with the bitangent filter 250 take about a second.
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(5);
    let mut text = String::from(
        "name = 'r'\nwidth = 300\nheight = 300\ncell = 1\nstart = [2, 2]\ngoal = [298, 298]\n\
         [robot]\nradius = 0.5\nsafety = 0.2\n",
    );
    let mut placed: Vec<(f64, f64)> = Vec::new();
    while placed.len() < 250 {
        let (x, y) = (
            rng.random_range(10.0..290.0f64),
            rng.random_range(10.0..290.0f64),
        );
        if placed
            .iter()
            .any(|(a, b)| (x - a).powi(2) + (y - b).powi(2) < 100.0)
        {
            continue;
        }
        placed.push((x, y));
        text.push_str(&format!(
            "[[obstacles]]\nshape = 'rectangle'\ncenter = [{x}, {y}]\nsize = [{}, {}]\nangle_deg = {}\n",
            rng.random_range(2.0..8.0f64),
            rng.random_range(2.0..8.0f64),
            rng.random_range(0.0..90.0f64)
        ));
    }
    let world = antnav::World::from_toml(&text, None).unwrap();
    let opt = optimal_len(&world).expect("the visibility graph is built");
    let grid = Grid::from_world(&world);
    let theta = antnav::Planner::on_grid(
        &world,
        &grid,
        HacoConfig {
            algo: Algo::Thetastar,
            ..HacoConfig::default()
        },
    )
    .unwrap()
    .run(world.spec.start, world.spec.goal)
    .report
    .length
    .unwrap();
    assert!(
        opt <= theta * (1.0 + 1e-6),
        "optimal {opt} vs Theta* {theta}"
    );
    let straight = 296.0f64 * 2f64.sqrt();
    assert!(opt >= straight, "{opt}");
}

/// A world file of `n` x `n` discs of `radius`, `spacing` apart from (`first`, `first`),
/// every other column shifted by `shift`, in a square world of `side` (cell `cell`) from
/// (`start`, `start`) to (`side - start`, `side - start`), for a robot of radius 0.4-0.5 +
/// safety 0.1: the exact optimum's worst inputs (64 corners per disc).
struct Lattice {
    side: f64,
    cell: f64,
    start: f64,
    robot: f64,
    n: usize,
    first: f64,
    spacing: f64,
    shift: f64,
    radius: f64,
}

impl Lattice {
    fn write(&self, dir: &tempfile::TempDir, name: &str) -> String {
        let Lattice {
            side,
            cell,
            start,
            robot,
            n,
            first,
            spacing,
            shift,
            radius,
        } = *self;
        let mut text = format!(
            "name = '{name}'\nwidth = {side}\nheight = {side}\ncell = {cell}\n\
             start = [{start}, {start}]\ngoal = [{g}, {g}]\n[robot]\nradius = {robot}\n\
             safety = 0.1\n",
            g = side - start
        );
        for i in 0..n {
            for j in 0..n {
                let y = first + spacing * j as f64 + if i % 2 == 0 { 0.0 } else { shift };
                text.push_str(&format!(
                    "[[obstacles]]\nshape = 'circle'\ncenter = [{}, {y}]\nradius = {radius}\n",
                    first + spacing * i as f64
                ));
            }
        }
        common::write(dir, &format!("{name}.toml"), &text)
    }
}

/// `--time-limit` bounds the exact optimum's search: out of time it is a refusal (exit 8,
/// `refused` and `time_limited`), never a no-path claim.
#[test]
fn the_exact_optimum_out_of_time_is_a_refusal() {
    // 60 x 60 discs of 64 corners: 230,000 vertices, far more than 0.05 s of search.
    let dir = tempfile::tempdir().unwrap();
    let f = Lattice {
        side: 200.0,
        cell: 1.0,
        start: 1.5,
        robot: 0.4,
        n: 60,
        first: 5.0,
        spacing: 3.2,
        shift: 1.6,
        radius: 0.6,
    }
    .write(&dir, "field");
    let (code, v) = common::run_json("plan", &[&f, "--algo", "optimal", "--time-limit", "0.05"]);
    assert_eq!(code, 8, "{v}");
    assert_eq!(v["refused"], true);
    assert_eq!(v["time_limited"], true);
    assert_eq!(v["no_path_proven"], false);
    assert!(
        v["reason"].as_str().unwrap().contains("time limit"),
        "{}",
        v["reason"]
    );
}

#[test]
fn a_visibility_graph_over_its_limit_is_a_refusal_not_a_no_path_claim() {
    // Issue #11: over its limit `optimal` exited 3 ("no path") although a path exists.
    // 126 x 126 discs of 64 corners each: over the 1,000,000 vertices of the limit.
    let dir = tempfile::tempdir().unwrap();
    let f = Lattice {
        side: 420.0,
        cell: 2.0,
        start: 2.0,
        robot: 0.5,
        n: 126,
        first: 6.0,
        spacing: 3.25,
        shift: 0.0,
        radius: 0.5,
    }
    .write(&dir, "many");
    let (code, v) = common::run_json("plan", &[&f, "--algo", "optimal"]);
    assert_eq!(code, 8, "{v}");
    assert_eq!(v["refused"], true);
    assert_eq!(v["no_path_proven"], false);
    assert!(
        v["reason"].as_str().unwrap().contains("1000000 vertices"),
        "{}",
        v["reason"]
    );
    // bench says so instead of counting a failure.
    let out = common::run(["bench", &f, "--algos", "optimal"]);
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(table.contains("| optimal | 1 | refused |"), "{table}");
    // HACO plans it.
    common::expect(0, ["plan", &f]);
}
