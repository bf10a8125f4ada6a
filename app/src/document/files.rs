//! Saving without ever leaving a half-written file, and where lookdev keeps its own state.
//!
//! [`write_atomic`]: the bytes go to a temporary file in the target's folder, which is
//! flushed and synced, the previous file is kept as `NAME.bak`, and the temporary file is
//! renamed over the target (then the folder is synced). A failure at any step leaves the
//! old file as it was and removes the temporary file. Every writer in lookdev (looks,
//! renders, bench JSON, exports, recovery) uses it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Context, Result, anyhow, bail};

/// Checks that `path` can be written before any work is spent on what goes in it: its
/// folder exists and is a folder, and the path is not a folder itself.
pub fn check_writable(path: &Path) -> Result<()> {
    if path.is_dir() {
        bail!("cannot write {}: it is a folder", path.display());
    }
    let dir = folder_of(path);
    if !dir.is_dir() {
        bail!("cannot write {}: the folder {} does not exist", path.display(), dir.display());
    }
    Ok(())
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Where the previous version of `path` is kept: `NAME.bak` beside it.
pub fn backup_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".bak");
    path.with_file_name(name)
}

/// Write a file atomically with `write`, which gets the temporary path to write to (for
/// encoders that want a path), keeping the previous version as `NAME.bak` when `keep_backup`.
pub fn write_atomic_with(path: &Path, keep_backup: bool, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    check_writable(path)?;
    let dir = folder_of(path);
    let name = path.file_name().ok_or_else(|| anyhow!("cannot write {}: it has no file name", path.display()))?;
    let ext = path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_else(|| "tmp".into());
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}-{}.partial.{ext}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
    let tmp = dir.join(tmp_name);
    let result = (|| -> Result<()> {
        write(&tmp)?;
        // Flush the data to the disk before the rename makes it the file.
        std::fs::File::open(&tmp)
            .and_then(|f| f.sync_all())
            .with_context(|| format!("cannot write {}", path.display()))?;
        if keep_backup && path.is_file() {
            // A hard link keeps the old file as it is, and never leaves the target missing.
            let backup = backup_path(path);
            let _ = std::fs::remove_file(&backup);
            if std::fs::hard_link(path, &backup).is_err() {
                std::fs::copy(path, &backup)
                    .with_context(|| format!("cannot keep the previous version as {}", backup.display()))?;
            }
        }
        std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
        #[cfg(unix)]
        if let Ok(d) = std::fs::File::open(&dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Write `bytes` to `path` atomically, keeping the previous version as `NAME.bak`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, true, |tmp| {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(tmp)
            .with_context(|| format!("cannot write {}", path.display()))?;
        f.write_all(bytes).and_then(|_| f.flush()).with_context(|| format!("cannot write {}", path.display()))
    })
}

/// lookdev's own state folder: `$XDG_STATE_HOME/lookdev` or `~/.local/state/lookdev` (the
/// recovery file and the recent-files list live here). `LOOKDEV_STATE_DIR` overrides it
/// (tests use their own).
pub fn state_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("LOOKDEV_STATE_DIR") {
        return PathBuf::from(dir);
    }
    if let Some(dir) = std::env::var_os("XDG_STATE_HOME").filter(|d| !d.is_empty()) {
        return PathBuf::from(dir).join("lookdev");
    }
    match std::env::var_os("HOME") {
        Some(home) => PathBuf::from(home).join(".local/state/lookdev"),
        None => std::env::temp_dir().join("lookdev-state"),
    }
}

/// The recently opened or saved files, newest first, kept across restarts in
/// `state_dir()/recent.txt` (one path per line).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecentFiles {
    pub paths: Vec<PathBuf>,
    /// Where the list is kept; None keeps it in memory only.
    pub store: Option<PathBuf>,
}

impl RecentFiles {
    pub const MAX: usize = 10;

    /// The list kept in `dir` (empty when there is none yet).
    pub fn load(dir: &Path) -> RecentFiles {
        let store = dir.join("recent.txt");
        let paths = std::fs::read_to_string(&store)
            .map(|text| text.lines().filter(|l| !l.trim().is_empty()).map(PathBuf::from).take(Self::MAX).collect())
            .unwrap_or_default();
        RecentFiles { paths, store: Some(store) }
    }

    /// Put `path` first and save the list (failures to save the list are not worth an
    /// error: it is a convenience).
    pub fn add(&mut self, path: &Path) {
        let path = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        self.paths.retain(|p| *p != path);
        self.paths.insert(0, path);
        self.paths.truncate(Self::MAX);
        if let Some(store) = &self.store {
            let _ = std::fs::create_dir_all(folder_of(store));
            let text: String = self.paths.iter().map(|p| format!("{}\n", p.display())).collect();
            let _ = write_atomic_with(store, false, |tmp| Ok(std::fs::write(tmp, &text)?));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saves_keep_the_previous_version_and_leave_no_temporary_files() {
        let dir = crate::temp_dir("files-bak");
        let path = dir.join("a.look.ron");
        write_atomic(&path, b"one").unwrap();
        assert!(!backup_path(&path).exists(), "nothing to back up the first time");
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        assert_eq!(std::fs::read(backup_path(&path)).unwrap(), b"one");
        let mut names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        names.sort();
        assert_eq!(names, ["a.look.ron", "a.look.ron.bak"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_save_leaves_the_old_file() {
        let dir = crate::temp_dir("files-fail");
        let path = dir.join("a.look.ron");
        write_atomic(&path, b"old").unwrap();
        let err = write_atomic_with(&path, true, |_| bail!("the disk is full")).unwrap_err();
        assert!(err.to_string().contains("the disk is full"));
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        let err = write_atomic(&dir, b"x").unwrap_err().to_string();
        assert!(err.contains("it is a folder"), "{err}");
        let err = write_atomic(&dir.join("none/a.look.ron"), b"x").unwrap_err().to_string();
        assert!(err.contains("does not exist"), "{err}");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no temporary file left");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn recent_files_survive_a_restart() {
        let dir = crate::temp_dir("files-recent");
        let mut recent = RecentFiles::load(&dir);
        assert!(recent.paths.is_empty());
        recent.add(Path::new("/x/a.look.ron"));
        recent.add(Path::new("/x/b.look.ron"));
        recent.add(Path::new("/x/a.look.ron"));
        let again = RecentFiles::load(&dir);
        assert_eq!(again.paths, [PathBuf::from("/x/a.look.ron"), PathBuf::from("/x/b.look.ron")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
