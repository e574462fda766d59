//! The temporary file an output is written into before it is renamed into
//! place, and what becomes of it when a run stops early.
//!
//! An output `NAME` is written as `.NAME.PID.XXXXXX.tmp` in its own folder
//! (PID the process, XXXXXX tempfile's random name part), then renamed over
//! `NAME` once whole: tempfile's `NamedTempFile` creates it (exclusively)
//! and renames or removes it; this room keeps the list the signal handler
//! empties and the clean-up after a killed run. A temporary that does not
//! become its output is removed:
//!
//! - on an error on the way (a full disk, a failed landing): when dropped;
//! - on SIGINT, SIGTERM or SIGHUP: by the handler that
//!   [`remove_on_interrupt`] installs, which then exits 130, 143 or 129 as
//!   a shell does;
//! - after SIGKILL or a power cut, which no process can clean up after: by
//!   the next run that writes the same output, which removes the
//!   temporaries of processes no longer running and says so on stderr.
//!
//! An output that is a device or a pipe (`-o /dev/null`, a FIFO) has no
//! temporary: it is written in place, since a rename over it would put a
//! regular file where the device was.

use crate::error::Error;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use tempfile::TempPath;

/// Every temporary of this process not yet renamed or removed. The signal
/// handler empties it; a rename holds the lock, so a file is either whole
/// in place or gone, never half-written under its name.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// A file being written beside its output. Dropped without
/// [`Temporary::persist`], it is removed.
#[derive(Debug)]
pub struct Temporary {
    path: PathBuf,
    target: PathBuf,
    /// The temporary tempfile removes when dropped; none once renamed
    /// into place, or for an output written in place (a device).
    temp: Option<TempPath>,
}

fn write_error(path: &Path, source: std::io::Error) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

impl Temporary {
    /// Create an empty temporary beside `target`, after removing any that
    /// dead processes left for the same output.
    pub fn beside(target: &Path) -> Result<(Self, File), Error> {
        super::check_writable(target)?;
        if is_device(target) {
            let file = File::options()
                .write(true)
                .open(target)
                .map_err(|e| write_error(target, e))?;
            let in_place = Temporary {
                path: target.to_path_buf(),
                target: target.to_path_buf(),
                temp: None,
            };
            return Ok((in_place, file));
        }
        remove_stale(target);
        let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
        let prefix = format!(".{}.{}.", file_name(target), std::process::id());
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // An output's mode is a created file's (0666 less the umask), not
        // a temporary's private 0600, which would outlive the rename.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let (file, temp) = builder
            .tempfile_in(super::folder(target))
            .map_err(|e| write_error(target, e))?
            .into_parts();
        live.push(temp.to_path_buf());
        Ok((
            Temporary {
                path: temp.to_path_buf(),
                target: target.to_path_buf(),
                temp: Some(temp),
            },
            file,
        ))
    }

    /// Where the temporary is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The output it becomes.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Put what was written to `file` on disk before the rename, so that a
    /// power cut leaves the old output or the new, whole. A device written
    /// in place has no disk to sync (and fsync refuses it).
    pub fn sync(&self, file: &File) -> Result<(), Error> {
        if self.temp.is_none() {
            return Ok(());
        }
        file.sync_all().map_err(|e| write_error(&self.target, e))
    }

    /// Rename the temporary over its output.
    pub fn persist(mut self) -> Result<(), Error> {
        let Some(temp) = self.temp.take() else {
            return Ok(()); // written in place
        };
        let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
        live.retain(|p| p != &self.path);
        // A failed rename hands the path back; dropping it removes the file.
        temp.persist(&self.target)
            .map(drop)
            .map_err(|e| write_error(&self.target, e.error))
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if self.temp.is_some() {
            let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
            live.retain(|p| p != &self.path);
            // The TempPath removes the file as it drops, under the lock.
            self.temp = None;
        }
    }
}

/// Whether `path` is a device or a pipe (`/dev/null`, `/dev/stdout`, a
/// FIFO).
fn is_device(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The process that left `name`, if it is a temporary of `output`:
/// `.OUTPUT.PID.X.tmp`, X tempfile's letters and digits or, as earlier
/// versions named them, a count (or `.OUTPUT.PID.tmp`, as they named a
/// recording's).
fn left_by(name: &str, output: &str) -> Option<u32> {
    let rest = name
        .strip_prefix('.')?
        .strip_prefix(output)?
        .strip_prefix('.')?
        .strip_suffix(".tmp")?;
    let pid = match rest.split_once('.') {
        Some((pid, n)) if n.bytes().all(|b| b.is_ascii_alphanumeric()) && !n.is_empty() => pid,
        Some(_) => return None,
        None => rest,
    };
    if pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` is running. Where that cannot be told, it is
/// taken to be, so nothing of a live run is ever removed.
fn running(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// Remove the temporaries of `target` that processes no longer running
/// left behind, saying so on stderr.
fn remove_stale(target: &Path) {
    let output = file_name(target);
    let Ok(entries) = std::fs::read_dir(super::folder(target)) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = left_by(&name.to_string_lossy(), &output) else {
            continue;
        };
        if pid == std::process::id() || running(pid) {
            continue;
        }
        if std::fs::remove_file(entry.path()).is_ok() {
            eprintln!(
                "touchdown: removed {}, left by an earlier run (process {pid}) that was stopped before it finished",
                entry.path().display()
            );
        }
    }
}

/// Remove this process's temporaries now; for the signal handler.
fn remove_live() {
    let live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    for path in live.iter() {
        let _ = std::fs::remove_file(path);
    }
    // The lock is held on to: no rename may follow the removal.
    std::mem::forget(live);
}

/// On SIGINT, SIGTERM or SIGHUP, remove every live temporary and exit as
/// the signal would have (128 + its number). For a binary's `main`; once.
pub fn remove_on_interrupt() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            remove_live();
            std::process::exit(128 + signal);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_of_temporaries_are_read_back() {
        assert_eq!(left_by(".a.rrd.123.0.tmp", "a.rrd"), Some(123));
        assert_eq!(left_by(".a.rrd.123.tmp", "a.rrd"), Some(123));
        assert_eq!(left_by(".a.rrd.123.tmp", "b.rrd"), None);
        assert_eq!(left_by(".a.rrd.123.Xy7q0Z.tmp", "a.rrd"), Some(123));
        assert_eq!(left_by(".a.rrd.x.0.tmp", "a.rrd"), None);
        assert_eq!(left_by(".a.rrd.1.2.3.tmp", "a.rrd"), None);
        assert_eq!(left_by("a.rrd.123.tmp", "a.rrd"), None);
        assert_eq!(left_by(".a.rrd..tmp", "a.rrd"), None);
    }

    /// An output reads as a file `File::create` made beside it (the
    /// umask's mode), not as a private temporary.
    #[cfg(unix)]
    #[test]
    fn an_output_has_a_created_files_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let created = dir.path().join("created.csv");
        File::create(&created).unwrap();
        let target = dir.path().join("rows.csv");
        let (tmp, file) = Temporary::beside(&target).unwrap();
        drop(file);
        tmp.persist().unwrap();
        // Under the usual umask 022: 0644, not 0600.
        assert_eq!(mode(&target), mode(&created));
    }

    #[test]
    fn a_dead_processs_temporary_is_removed_a_live_ones_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.json");
        // No process has pid 4,000,000,000 (Linux caps them at 2^22).
        let dead = dir.path().join(".x.json.4000000000.0.tmp");
        let live = dir
            .path()
            .join(format!(".x.json.{}.7.tmp", std::process::id()));
        let other = dir.path().join(".y.json.4000000000.0.tmp");
        for p in [&dead, &live, &other] {
            std::fs::write(p, b"part").unwrap();
        }
        let (tmp, _) = Temporary::beside(&target).unwrap();
        assert_eq!(dead.exists(), !cfg!(target_os = "linux"));
        assert!(live.exists() && other.exists());
        drop(tmp);
        // The temporary made and dropped is gone too.
        let left = std::fs::read_dir(dir.path()).unwrap().count();
        assert_eq!(left, if cfg!(target_os = "linux") { 2 } else { 3 });
    }
}
