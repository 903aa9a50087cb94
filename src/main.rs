#![forbid(unsafe_code)]
//! The `antnav` command line: a thin layer over the library (clap, and the printing). It
//! lives in the binary, so the flags are not part of the library's API.

mod cli;

fn main() {
    std::process::exit(cli::main());
}
