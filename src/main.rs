//! The `antnav` command line: a thin layer over the library.

fn main() {
    std::process::exit(antnav::cli::main());
}
