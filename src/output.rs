//! Writing outputs whole or not at all: into a temporary file beside the target, then an
//! atomic rename, so a reader never sees half a file and a failed run leaves no debris.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::sim::Sample;

/// Write `bytes` to `path` atomically: a regular file (or a new one) through a temporary
/// file and a rename; a symlink's target the same way (the link stays a link); a device, a
/// FIFO or a socket written in place (renaming over `/dev/null` would replace the device
/// with a file).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
        // A dangling link names the file to create.
        let target = match std::fs::canonicalize(path) {
            Ok(t) => t,
            Err(_) => {
                let to = std::fs::read_link(path).map_err(io)?;
                path.parent().unwrap_or(Path::new(".")).join(to)
            }
        };
        return write_atomic(&target, bytes);
    }
    if let Ok(m) = std::fs::metadata(path)
        && !m.is_file()
    {
        if m.is_dir() {
            return Err(io(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory",
            )));
        }
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io)?;
        return f.write_all(bytes).and_then(|()| f.flush()).map_err(io);
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        // Say which folder is missing (not the temporary file's name).
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("the folder {} does not exist", dir.display()),
        )));
    }
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| {
        io(std::io::Error::new(
            e.kind(),
            format!("cannot create a file in {}: {e}", dir.display()),
        ))
    })?;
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
            .map_err(|e| Error::output(format!("cannot encode the trajectory: {e}")))?;
    }
    w.into_inner()
        .map_err(|e| Error::output(format!("cannot encode the trajectory: {e}")))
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

    #[cfg(unix)]
    #[test]
    fn a_symlink_keeps_pointing_at_its_target_and_a_device_stays_a_device() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.txt");
        std::fs::write(&target, b"old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        // /dev/null is written in place, not replaced by a file (when it can be written).
        let null = Path::new("/dev/null");
        if null.exists() {
            write_atomic(null, b"x").unwrap();
            assert!(!std::fs::metadata(null).unwrap().is_file());
        }
        assert!(write_atomic(dir.path(), b"x").is_err());
    }
}
