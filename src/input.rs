//! Reading input files: bounded in size, and each read from the system once.
//!
//! A world path of `/dev/zero` was read without end, and an input given as a FIFO or a
//! process substitution (`antnav plan <(cat world.toml)`) was read twice (once to tell a
//! scenario from a world, once to parse it), the second time empty. Every text input goes
//! through [`read_text`]: at most [`MAX_INPUT_BYTES`], and the text of a file that cannot be
//! read again (anything but a regular file) is kept for the process's later reads of it.

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use crate::error::{Error, Result};

/// Largest input file read, bytes (256 MiB; the 2000 x 2000 Nav2 maps are 4 MB).
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Texts of inputs that are not regular files, by path, once read.
fn kept() -> &'static Mutex<HashMap<PathBuf, Arc<str>>> {
    static KEPT: OnceLock<Mutex<HashMap<PathBuf, Arc<str>>>> = OnceLock::new();
    KEPT.get_or_init(Default::default)
}

/// The grid-map formats a file's name says it is in (the world TOML and scenarios are not
/// grid maps): one list for the map loader and for the world reader's refusal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapFormat {
    /// A ROS `map_server` YAML (`.yaml`, `.yml`) with its image.
    Ros,
    /// A Moving AI `.map`.
    MovingAi,
    /// The ACO classic's 0/1 matrix (`.txt`).
    Aco,
}

impl MapFormat {
    /// The format `path`'s name says, if it is a grid map's.
    pub fn of(path: &Path) -> Option<MapFormat> {
        let name = path.to_string_lossy().to_lowercase();
        if name.ends_with(".map") {
            Some(MapFormat::MovingAi)
        } else if name.ends_with(".yaml") || name.ends_with(".yml") {
            Some(MapFormat::Ros)
        } else if name.ends_with(".txt") {
            Some(MapFormat::Aco)
        } else {
            None
        }
    }

    /// What a message calls it ("a ROS map YAML").
    pub fn describe(self) -> &'static str {
        match self {
            MapFormat::Ros => "a ROS map YAML",
            MapFormat::MovingAi => "a Moving AI map",
            MapFormat::Aco => "an ACO grid matrix",
        }
    }
}

/// The UTF-8 text of `path`, refusing more than [`MAX_INPUT_BYTES`].
pub fn read_text(path: &Path) -> Result<Arc<str>> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    if let Some(t) = kept().lock().ok().and_then(|k| k.get(path).cloned()) {
        return Ok(t);
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let regular = file.metadata().map(|m| m.is_file()).unwrap_or(false);
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(Error::Input {
            file: Some(path.to_path_buf()),
            location: None,
            what: format!(
                "larger than {} MiB, the limit for an input file",
                MAX_INPUT_BYTES >> 20
            ),
        });
    }
    let text: Arc<str> = String::from_utf8(bytes)
        .map_err(|e| {
            io(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
            ))
        })?
        .into();
    if !regular && let Ok(mut k) = kept().lock() {
        k.insert(path.to_path_buf(), text.clone());
    }
    Ok(text)
}
