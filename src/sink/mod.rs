//! Sinks: where a report goes (terminal table, JSON, CSV), and how it gets
//! there without leaving half a file behind.

pub mod arrow;
pub mod csv;
pub mod plot;
pub mod rerun;
pub mod style;
pub mod temporary;
pub mod terminal;

use crate::error::Error;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
pub use temporary::Temporary;

/// A report as pretty JSON, with a trailing newline.
pub fn json<T: Serialize>(report: &T) -> String {
    let mut s = serde_json::to_string_pretty(report).expect("reports serialise");
    s.push('\n');
    s
}

/// Write `contents` to `path` atomically: into a temporary file beside it,
/// then renamed over it, so that a failure leaves no partial file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), Error> {
    let (tmp, mut file) = Temporary::beside(path)?;
    file.write_all(contents).map_err(|source| Error::Write {
        path: path.to_path_buf(),
        source,
    })?;
    tmp.sync(&file)?;
    drop(file);
    tmp.persist()
}

/// The folder `path` goes into (`.` for a bare file name).
pub(crate) fn folder(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Fail early, before long work, if `path` cannot take an output: its
/// folder must exist and it must not be a folder itself. (The write itself
/// stays atomic; this only saves the user a wasted run.)
pub fn check_writable(path: &Path) -> Result<(), Error> {
    let write_err = |problem: String| Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(problem),
    };
    let dir = folder(path);
    if !dir.is_dir() {
        return Err(write_err(format!(
            "folder {} does not exist; create it or choose another path",
            dir.display()
        )));
    }
    if path.is_dir() {
        return Err(write_err("it is a directory; give a file name".into()));
    }
    Ok(())
}

/// Where a command's document goes: standard output, or a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    Stdout,
    File(PathBuf),
}

impl Destination {
    pub fn emit(&self, text: &str) -> Result<(), Error> {
        match self {
            Destination::Stdout => {
                let mut out = std::io::stdout().lock();
                // A closed pipe (`| head`) is not an error worth reporting.
                match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
                    Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                    r => r.map_err(|source| Error::Write {
                        path: PathBuf::from("<stdout>"),
                        source,
                    }),
                }
            }
            Destination::File(path) => write_atomic(path, text.as_bytes()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_whole_and_fails_cleanly() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.json");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        let missing = dir.path().join("no/such/dir/out.json");
        let err = write_atomic(&missing, b"x").unwrap_err();
        assert!(err.to_string().contains("cannot write"), "{err}");
        // Nothing but the one file: no temporaries left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    /// `-o /dev/null` writes into the device; a rename would have put a
    /// regular file in its place.
    #[cfg(unix)]
    #[test]
    fn a_device_is_written_in_place() {
        use std::os::unix::fs::FileTypeExt;
        write_atomic(Path::new("/dev/null"), b"gone").unwrap();
        let kind = std::fs::metadata("/dev/null").unwrap().file_type();
        assert!(kind.is_char_device(), "/dev/null is no longer a device");
    }
}
