//! Errors and the exit codes the CLI maps them to.
//!
//! Exit codes are a contract (issue #2): 0 path found, 2 bad input, 3 no path.

use std::path::PathBuf;

/// Where in an input file a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, counted in characters (not bytes).
    pub column: usize,
}

/// Everything that can go wrong in antnav's library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input (a world file, a flag value) is wrong. The message names the file, the
    /// obstacle and the field, with a line and column where the format has them.
    #[error("{}", display_input(file, location, what))]
    Input {
        /// The file at fault; `None` for flags and for worlds built in code.
        file: Option<PathBuf>,
        /// Line and column of the offending value, where the format has them.
        location: Option<Location>,
        /// What is wrong, usually led by the field or flag concerned (`cell: must be > 0`).
        what: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file that could not be read or written.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// An output could not be made: a report or record that would not encode, a picture
    /// that would not draw. Not the input's fault, so not [`Error::Input`].
    #[error("{what}")]
    Output {
        /// What could not be made and why (`cannot draw the picture: ...`).
        what: String,
    },
}

fn display_input(file: &Option<PathBuf>, location: &Option<Location>, what: &str) -> String {
    match (file, location) {
        (Some(f), Some(l)) => format!("{}:{}:{}: {what}", f.display(), l.line, l.column),
        (Some(f), None) => format!("{}: {what}", f.display()),
        (None, Some(l)) => format!("line {}, column {}: {what}", l.line, l.column),
        (None, None) => what.to_string(),
    }
}

impl Error {
    /// A bad-input error with no file attached (flags, programmatic worlds).
    pub fn input(what: impl Into<String>) -> Self {
        Error::Input {
            file: None,
            location: None,
            what: what.into(),
        }
    }

    /// An output that could not be made ([`Error::Output`]).
    pub fn output(what: impl Into<String>) -> Self {
        Error::Output { what: what.into() }
    }

    /// Attach the file name to an input error that has none yet.
    pub fn in_file(self, path: impl Into<PathBuf>) -> Self {
        match self {
            Error::Input {
                file: None,
                location,
                what,
            } => Error::Input {
                file: Some(path.into()),
                location,
                what,
            },
            other => other,
        }
    }

    /// The process exit code for this error: 2 for all of them (bad input, a file that
    /// cannot be read or written, an output that cannot be made), as the README documents.
    pub fn exit_code(&self) -> i32 {
        2
    }
}

/// A result whose error is antnav's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Line and column (both 1-based, column in characters) of a byte offset in `src`.
pub fn location_of(src: &str, offset: usize) -> Location {
    let offset = offset.min(src.len());
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let column = before[line_start..].chars().count() + 1;
    Location { line, column }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_counts_lines_and_columns() {
        let src = "a = 1\nbb = 2\n";
        assert_eq!(location_of(src, 0), Location { line: 1, column: 1 });
        assert_eq!(location_of(src, 6), Location { line: 2, column: 1 });
        assert_eq!(location_of(src, 9), Location { line: 2, column: 4 });
    }

    #[test]
    fn input_error_names_file_and_position() {
        let e = Error::Input {
            file: Some("w.toml".into()),
            location: Some(Location { line: 3, column: 7 }),
            what: "cell: must be > 0".into(),
        };
        assert_eq!(e.to_string(), "w.toml:3:7: cell: must be > 0");
        assert_eq!(e.exit_code(), 2);
    }
}
