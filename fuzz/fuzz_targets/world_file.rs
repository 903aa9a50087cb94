//! A world file: parsed, validated and built into rapier colliders; then the grid when the
//! world is small enough to rasterise quickly.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(world) = antnav::World::from_toml(text, None) {
        let cells = (world.spec.width / world.spec.cell) as f64 * (world.spec.height / world.spec.cell) as f64;
        if cells < 250_000.0 {
            let _ = antnav::Grid::from_world(&world);
        }
    }
});
