//! A scenario file, over a fixed world file beside it (`world = "w.toml"`).
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

const WORLD: &str = "name = 'w'\nwidth = 40\nheight = 30\ncell = 1\nstart = [2, 2]\ngoal = [38, 28]\n\
[robot]\nradius = 0.5\nsafety = 0.1\n[[obstacles]]\nname = 'box'\nshape = 'rectangle'\ncenter = [20, 15]\nsize = [4, 10]\n";

fuzz_target!(|data: &[u8]| {
    common::file("w.toml", WORLD.as_bytes());
    let p = common::file("s.toml", data);
    if let Ok(mut s) = antnav::runs::scenario::Scenario::from_file(&p) {
        // Apply every event, as a run would.
        let mut hook = antnav::runs::scenario::ScenarioHook::new(
            &s.events,
            antnav::planner::HacoConfig::default(),
            antnav::runs::scenario::Replan::Warm,
            s.world.spec.goal,
            s.world.spec.robot.clone(),
        );
        let start = s.world.spec.start;
        hook.apply_due(f64::MAX, &mut s.world, Some(start));
    }
});
