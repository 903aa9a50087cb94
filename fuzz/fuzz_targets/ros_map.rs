//! A ROS map_server map: the input is the YAML, a NUL byte, then the image's bytes (written
//! as both `m.pgm` and `m.png`, so `image: m.pgm` or `image: m.png` finds it).
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let (yaml, image) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    common::file("m.pgm", image);
    common::file("m.png", image);
    let p = common::file("m.yaml", yaml);
    if let Ok(map) = antnav::maps::read_ros(&p) {
        let _ = map.to_world();
    }
});
