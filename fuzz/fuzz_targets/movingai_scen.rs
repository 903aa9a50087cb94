//! A Moving AI `.scen` file.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let p = common::file("m.map.scen", data);
    let _ = antnav::maps::read_scen(&p);
});
