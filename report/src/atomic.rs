//! Atomic writes and the temporaries they use.
//!
//! A temporary sits next to its target as `.NAME.<pid>.tmp` (NAME carries a per-process
//! counter, `motion.json~3`, so two writers in one process never share one). Every error path
//! removes it; a temporary left by a killed process is swept by the next write to that
//! folder once its pid is no longer a live process.

use crate::error::ReportError;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// The [`ReportError::Io`] for `path`.
pub fn io_error(path: &Path, reason: impl std::fmt::Display) -> ReportError {
    ReportError::Io {
        path: path.display().to_string(),
        reason: reason.to_string(),
    }
}

/// A fresh temporary name for `name`: `.name~N.<pid>.tmp`.
pub fn temp_name(name: &str) -> String {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    format!(".{name}~{n}.{}.tmp", std::process::id())
}

/// The pid of a temporary's name (`.NAME.<pid>.tmp`), `None` for any other name.
fn temp_pid(file_name: &str) -> Option<u32> {
    let inner = file_name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (name, pid) = inner.rsplit_once('.')?;
    if name.is_empty() || pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    pid.parse().ok()
}

/// Whether `pid` may be a live process. Only Linux with `/proc` can say no; elsewhere every
/// pid counts as live, so nothing is swept.
fn may_be_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if cfg!(target_os = "linux") && Path::new("/proc/self").exists() {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// Removes the temporaries (`.NAME.<pid>.tmp`, files or folders) in `dir` whose process is
/// gone; returns what it removed. Unreadable folders and undeletable entries are left as
/// they are: sweeping is housekeeping, never a reason to fail a write.
pub fn sweep_stale(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(temp_pid) else {
            continue;
        };
        if may_be_alive(pid) {
            continue;
        }
        let path = entry.path();
        let is_dir = entry.file_type().map(|t| t.is_dir()).unwrap_or(false);
        let gone = if is_dir {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
        if gone.is_ok() {
            removed.push(path);
        }
    }
    removed.sort();
    removed
}

/// A temporary removed when dropped unless kept.
pub struct TempGuard {
    path: PathBuf,
    armed: bool,
}

impl TempGuard {
    /// Guards `path` (not yet created).
    pub fn new(path: PathBuf) -> Self {
        TempGuard { path, armed: true }
    }
    /// The guarded path.
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// The temporary became the real thing (renamed away): nothing to remove.
    pub fn keep(mut self) {
        self.armed = false;
    }
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if self.armed {
            match std::fs::symlink_metadata(&self.path) {
                Ok(m) if m.is_dir() => drop(std::fs::remove_dir_all(&self.path)),
                Ok(_) => drop(std::fs::remove_file(&self.path)),
                Err(_) => {}
            }
        }
    }
}

/// Writes `bytes` to `path` atomically (creating the folder if needed): a temporary in the
/// same folder, synced, then renamed over `path`. On any error no temporary is left, and
/// stale temporaries of dead processes in that folder are swept first.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let err = |e: std::io::Error| io_error(path, e);
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(err)?;
    sweep_stale(dir);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| io_error(path, "not a file name"))?;
    let tmp = TempGuard::new(dir.join(temp_name(&name)));
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(tmp.path())
        .map_err(err)?;
    f.write_all(bytes).and_then(|_| f.sync_all()).map_err(err)?;
    drop(f);
    std::fs::rename(tmp.path(), path).map_err(err)?;
    tmp.keep();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_parse_back_to_this_pid() {
        let name = temp_name("motion.json");
        assert_eq!(temp_pid(&name), Some(std::process::id()));
        assert_eq!(temp_pid(".a.12.tmp"), Some(12));
        for other in [
            "a.12.tmp",
            ".a.tmp",
            "..12.tmp",
            ".a.12x.tmp",
            ".a.12.tmpx",
            ".a..tmp",
        ] {
            assert_eq!(temp_pid(other), None, "{other}");
        }
    }

    #[test]
    fn own_pid_is_alive() {
        assert!(may_be_alive(std::process::id()));
    }
}
