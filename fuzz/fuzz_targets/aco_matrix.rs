//! An ACO-literature 0/1 matrix (`.txt`), read and turned into a world.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let p = common::file("m.txt", data);
    if let Ok(map) = antnav::maps::read_aco(&p) {
        let _ = map.to_world();
    }
});
