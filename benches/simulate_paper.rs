//! `simulate_paper`: 60 s of simulated driving at 60 Hz on the paper world (issue #3,
//! target: at least 1000x real time, i.e. at most 60 ms of wall time), and the same with a
//! 360-beam range sensor at 10 Hz feeding a sensed map and the collision monitor (issue
//! #16, the same target).

use std::hint::black_box;
use std::path::Path;

use antnav::planner::HacoConfig;
use antnav::runs::scenario::{Replan, ScenarioHook};
use antnav::sim::{self, DiffDrive, PurePursuit, PurePursuitParams, SimConfig};
use antnav::world::{Knowledge, SensorSpec};
use antnav::{Grid, World};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/paper.toml");
    let mut world = World::from_file(&path).unwrap();
    let grid = Grid::from_world(&world);
    let (s, g) = (world.spec.start, world.spec.goal);
    let plan = antnav::Planner::on_grid(&world, &grid, HacoConfig::default())
        .unwrap()
        .run(s, g)
        .report;
    let drive = DiffDrive::from_spec(&world.spec.robot, world.spec.cell);
    let params = PurePursuitParams::scaled(world.spec.robot.radius, drive.max_wheel_speed);
    let cfg = SimConfig {
        max_time: Some(60.0),
        ..SimConfig::default()
    };
    let mut group = c.benchmark_group("simulate_paper");
    group.sample_size(20);
    group.bench_function("60s_at_60hz", |b| {
        b.iter(|| {
            let mut ctrl = PurePursuit::new(plan.path.points.clone(), params.clone());
            let out = sim::run(
                &mut world,
                &plan.path.points,
                &drive,
                &mut ctrl,
                &cfg,
                params.desired_speed,
            );
            assert_eq!(out.steps, 3600);
            black_box(out.min_clearance)
        })
    });
    // The same drive, sensing: 600 scans of 360 parry ray casts, the occupancy update and
    // the monitor's look ahead every step.
    let mut sensing = World::from_file(&path).unwrap();
    sensing.spec.robot.sensor = Some(SensorSpec {
        range: 30.0,
        fov_deg: 270.0,
        beams: 360,
        rate_hz: 10.0,
        knowledge: Knowledge::Sensed,
    });
    group.bench_function("60s_at_60hz_sensing_360_beams_10hz", |b| {
        b.iter(|| {
            let robot = sensing.spec.robot.clone();
            let mut hook = ScenarioHook::new(&[], HacoConfig::default(), Replan::Warm, g, robot);
            hook.enable_sensing(&sensing, params.desired_speed, drive.max_wheel_accel)
                .unwrap();
            let mut ctrl = PurePursuit::new(plan.path.points.clone(), params.clone());
            let out = sim::run_with_hook(
                &mut sensing,
                &plan.path.points,
                &drive,
                &mut ctrl,
                &cfg,
                params.desired_speed,
                Some(&mut hook),
            );
            assert_eq!(out.steps, 3600);
            black_box(out.min_clearance)
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // Figures are read from the terminal; criterion's plots need system fonts.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
