//! What the targets share: each input is written to a file of its own in a directory of this
//! process (the readers take paths, as the CLI gives them), then read as antnav reads it.

use std::path::PathBuf;

/// This process's scratch directory.
pub fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("antnav-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write `bytes` to `name` in the scratch directory.
pub fn file(name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir().join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}
