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

/// A report as pretty JSON with every scalar number printed to 12 significant digits, free of
/// f64's summation noise (`0.3`, not `0.30000000000000004`; `84.2333333333`, not
/// `84.23333333333297`). The rounding is at most 5e-13 of the value: for a clearance, a
/// length or a time, far under the exactness tolerance of 1e-9 of the world's size. Scalars
/// keyed `x` or `y` (a point's coordinates) keep every digit, as do arrays of numbers
/// (coordinates: a path, a start, a goal), so a path read back from a report is the one
/// planned, to the bit.
pub fn report_json<T: serde::Serialize>(value: &T) -> serde_json::Result<String> {
    let mut v = serde_json::to_value(value)?;
    tidy(&mut v);
    serde_json::to_string_pretty(&v)
}

/// [`report_json`] on one line (a JSON Lines record).
pub fn report_json_line<T: serde::Serialize>(value: &T) -> serde_json::Result<String> {
    let mut v = serde_json::to_value(value)?;
    tidy(&mut v);
    serde_json::to_string(&v)
}

/// Round the scalar floats of `v` (see [`report_json`]).
fn tidy(v: &mut serde_json::Value) {
    use serde_json::Value;
    match v {
        Value::Number(n) if n.is_f64() => {
            if let Some(x) = n.as_f64().map(round_significant)
                && let Some(m) = serde_json::Number::from_f64(x)
            {
                *n = m;
            }
        }
        Value::Array(items) if !items.iter().all(Value::is_number) => {
            items.iter_mut().for_each(tidy)
        }
        // A point's coordinates as scalars (a collision's or a replan's `x` and `y`) keep
        // every digit, as coordinate arrays do: 12 digits of 1e6 is 1e-6.
        Value::Object(map) => map
            .iter_mut()
            .filter(|(k, _)| !matches!(k.as_str(), "x" | "y"))
            .for_each(|(_, v)| tidy(v)),
        _ => {}
    }
}

/// A footprint's corners as a report prints them: `[[0.6, 0.3], [-0.6, 0.3], ...]`, each
/// number as [`num`] writes it.
pub fn corners(points: &[[f64; 2]]) -> String {
    let each: Vec<String> = points
        .iter()
        .map(|[x, y]| format!("[{}, {}]", num(*x), num(*y)))
        .collect();
    format!("[{}]", each.join(", "))
}

/// A value computed in f64 as the text output prints it: 6 significant digits, trailing
/// zeros dropped (`0.08`, not `0.080000006`, for a wheel base of 1.6 cells of 0.05).
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let v: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    v.to_string()
}

/// `x` to 12 significant digits, as the nearest f64.
fn round_significant(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    // Through the decimal form: the shortest f64 of the rounded digits.
    format!("{x:.11e}").parse().unwrap_or(x)
}

#[cfg(test)]
mod tidy_tests {
    use super::*;

    #[test]
    fn scalars_lose_their_float_noise_and_coordinates_keep_every_digit() {
        let doc = serde_json::json!({
            "time_s": 84.23333333333297f64,
            "sum": 0.1f64 + 0.2f64,
            "plan_ms": 6.701400999999999f64,
            "clearance": 0.499791234567f64,
            "tiny": 7.62939453125e-06f64,
            "count": 5,
            "path": [[0.1f64 + 0.2f64, 2.5f64]],
            "nested": {"dt": 1.0f64 / 60.0},
            "collision": {"x": 1e6 + 0.1234567891, "y": 0.1f64 + 0.2f64, "t": 0.1f64 + 0.2f64},
        });
        let s = report_json(&doc).unwrap();
        let back: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(back["time_s"], serde_json::json!(84.2333333333));
        assert_eq!(back["sum"], serde_json::json!(0.3));
        assert_eq!(back["plan_ms"], serde_json::json!(6.7014010000));
        assert_eq!(back["clearance"], serde_json::json!(0.499791234567));
        assert_eq!(back["tiny"], serde_json::json!(7.62939453125e-6));
        assert_eq!(back["count"], serde_json::json!(5));
        assert_eq!(back["nested"]["dt"], serde_json::json!(0.0166666666667));
        assert_eq!(back["collision"]["x"].as_f64().unwrap(), 1e6 + 0.1234567891);
        assert_eq!(back["collision"]["y"].as_f64().unwrap(), 0.1 + 0.2);
        assert_eq!(back["collision"]["t"], serde_json::json!(0.3));
        // The coordinate keeps every bit: 0.30000000000000004, not rounded.
        assert_eq!(back["path"][0][0].as_f64().unwrap(), 0.1f64 + 0.2f64);
        assert!(!s.contains("84.23333333333297"), "{s}");
    }

    #[test]
    fn text_numbers_have_the_precision_they_carry() {
        assert_eq!(num(1.6 * 0.05), "0.08");
        assert_eq!(num(0.8 * 0.2), "0.16");
        assert_eq!(num(0.48000002), "0.48");
        assert_eq!(num(12.0), "12");
        assert_eq!(num(1234567.0), "1234570");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-2.5), "-2.5");
    }
}
