//! A path file in any format, then validated against a fixed world.
#![no_main]
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

const WORLD: &str = "name = 'w'\nwidth = 40\nheight = 30\ncell = 1\nstart = [2, 2]\ngoal = [38, 28]\n\
[robot]\nradius = 0.5\nsafety = 0.1\n[[obstacles]]\nname = 'box'\nshape = 'rectangle'\ncenter = [20, 15]\nsize = [4, 10]\n\
[[obstacles]]\nname = 'disc'\nshape = 'circle'\ncenter = [10, 20]\nradius = 3\n";

fuzz_target!(|data: &[u8]| {
    static W: OnceLock<antnav::World> = OnceLock::new();
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(p) = antnav::path::parse_path(text, antnav::path::PathFormat::Auto) else {
        return;
    };
    // Long paths are valid input, but each point costs parry queries: keep iterations fast.
    if p.points.len() > 2000 {
        return;
    }
    let world = W.get_or_init(|| antnav::World::from_toml(WORLD, None).unwrap());
    let checks = antnav::validate::Checks::default();
    let _ = antnav::validate::validate(world, &p.points, &checks);
});
