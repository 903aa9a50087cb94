//! Writing outputs whole or not at all: into a temporary file beside the target, then an
//! atomic rename, so a reader never sees half a file and a failed run leaves no debris.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::sim::Sample;

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    // A temporary file is private (0600); the output is an ordinary file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644)).map_err(io)?;
    }
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// The trajectory as CSV: `t,x,y,heading,v,omega,clearance`, one row per step.
pub fn trajectory_csv(samples: &[Sample]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for s in samples {
        w.serialize(s)
            .map_err(|e| Error::input(format!("cannot encode the trajectory: {e}")))?;
    }
    w.into_inner()
        .map_err(|e| Error::input(format!("cannot encode the trajectory: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_the_header_and_one_row_per_sample() {
        let s = Sample {
            t: 0.5,
            x: 1.0,
            y: 2.0,
            heading: 0.25,
            v: 3.0,
            omega: -0.5,
            clearance: 4.0,
        };
        let text = String::from_utf8(trajectory_csv(&[s, s]).unwrap()).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "t,x,y,heading,v,omega,clearance");
        assert_eq!(lines[1], "0.5,1.0,2.0,0.25,3.0,-0.5,4.0");
        assert_eq!(lines.len(), 3);
    }

    #[test]
    fn atomic_write_replaces_whole_files() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.txt");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        let bad = dir.path().join("no/such/dir/out.txt");
        assert!(write_atomic(&bad, b"x").is_err());
    }
}
