//! Sinks: where a report goes (terminal table, JSON, CSV), and how it gets
//! there without leaving half a file behind.

pub mod arrow;
pub mod columns;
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
    let mut one = Staged::default();
    one.add(path, contents)?;
    one.commit().map(drop)
}

/// A run's outputs, each written whole into a temporary beside it and all
/// put in place together by [`Staged::commit`]: an error on the way (a file
/// that cannot be written, a plot that fails) or an interrupt leaves none
/// of them, not the first few. A folder made for them is removed again if
/// nothing was put into it.
#[derive(Debug, Default)]
pub struct Staged {
    files: Vec<Temporary>,
    made: Vec<PathBuf>,
}

impl Staged {
    /// Make folder `dir` for outputs to come (kept only if one lands in it).
    pub fn folder(&mut self, dir: &Path) -> Result<(), Error> {
        // The folders made here, innermost first (kept outermost first, so
        // that Drop removes them innermost first).
        let missing: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|a| !a.as_os_str().is_empty() && !a.is_dir())
            .map(Path::to_path_buf)
            .collect();
        std::fs::create_dir_all(dir).map_err(|source| Error::Write {
            path: dir.to_path_buf(),
            source,
        })?;
        self.made.extend(missing.into_iter().rev());
        Ok(())
    }

    /// Write `contents` for `path`, not yet in place.
    pub fn add(&mut self, path: &Path, contents: &[u8]) -> Result<(), Error> {
        let (tmp, mut file) = Temporary::beside(path)?;
        file.write_all(contents).map_err(|source| Error::Write {
            path: path.to_path_buf(),
            source,
        })?;
        tmp.sync(&file)?;
        self.files.push(tmp);
        Ok(())
    }

    /// Put every output in place, in the order added: their paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, Error> {
        let mut placed = Vec::with_capacity(self.files.len());
        for tmp in std::mem::take(&mut self.files) {
            placed.push(tmp.target().to_path_buf());
            tmp.persist()?;
        }
        self.made.clear();
        Ok(placed)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        // The temporaries remove themselves; then the folders made for
        // them, if empty (remove_dir refuses a folder with anything in it).
        self.files.clear();
        for dir in self.made.iter().rev() {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

/// Fail early, before long work, if folder `dir` (made later, when its
/// outputs are ready) cannot be one: something else already has its name.
pub fn check_folder(dir: &Path, flag: &str) -> Result<(), Error> {
    if dir.exists() && !dir.is_dir() {
        return Err(Error::Usage(format!(
            "{flag} {}: a file has that name; {flag} takes a folder (made if missing)",
            dir.display()
        )));
    }
    Ok(())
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
    if dir.is_file() {
        return Err(write_err(format!(
            "{} is a file, not a folder; choose another path",
            dir.display()
        )));
    }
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

/// Refuse two outputs on one file (`--rows x -o x`): the one written last
/// would replace the other. Paths are compared made absolute, as written
/// (a link to the same file is not followed).
pub fn check_distinct(outputs: &[(&str, &Path)]) -> Result<(), Error> {
    let at = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    for (i, (flag, path)) in outputs.iter().enumerate() {
        if let Some((other, _)) = outputs[..i].iter().find(|(_, q)| at(q) == at(path)) {
            return Err(Error::Usage(format!(
                "{other} and {flag} are the same file, {}: the second would replace the first; \
                 give each its own path",
                path.display()
            )));
        }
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
