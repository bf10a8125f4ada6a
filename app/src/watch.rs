//! Watching the files the editor has open (live reload): the look, the shot and its look,
//! the sequence with its shots and looks, the volumes, and the glTF scene with its buffers
//! and images, so that a file another program rewrites (a DCC re-export, a text editor)
//! comes back into the editor within a second.
//!
//! 1. The folders of the files are watched (`notify`: inotify, FSEvents, ReadDirectoryChanges),
//!    not the files: editors and exporters save by writing a temporary file and renaming it
//!    over the old one, which a watch on the file itself would lose.
//! 2. Every event for a watched file marks it; once no event has come for
//!    [`SETTLE`] (a writer that writes in pieces has finished), the file is reported.
//! 3. A report is only a change when the file's content differs from what the editor last
//!    read or wrote there ([`Watcher::remember`]): lookdev's own saves never trigger a
//!    reload, nor does a `touch`.
//! 4. The watcher thread wakes the UI (`wake`) so that an idle editor notices, and only for
//!    an event naming a followed file ([`followed_paths`]): other files written into the
//!    same folders (renders, logs, an exporter's temporary files) cost no repaint.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};
use std::sync::{Arc, RwLock};
use std::time::{Duration, Instant};

use notify::Watcher as _;
use sha2::Digest;

/// Events that can change a file: not opens, reads and closes without writing.
trait FilterAccess {
    fn filter_access(self) -> Option<notify::Event>;
}

impl FilterAccess for notify::Result<notify::Event> {
    fn filter_access(self) -> Option<notify::Event> {
        let event = self.ok()?;
        match event.kind {
            notify::EventKind::Access(notify::event::AccessKind::Close(notify::event::AccessMode::Write)) => {
                Some(event)
            }
            notify::EventKind::Access(_) => None,
            _ => Some(event),
        }
    }
}

/// The paths of `event` that are followed files (`followed` holds them as [`key`] makes
/// them): empty for an event about other files of a watched folder. A rename names both
/// ends, so a temporary file renamed onto a followed file counts; an event that says events
/// were lost (a rescan) counts for every followed file.
pub fn followed_paths(event: &notify::Event, followed: &BTreeSet<PathBuf>) -> Vec<PathBuf> {
    if event.need_rescan() {
        return followed.iter().cloned().collect();
    }
    event.paths.iter().map(|p| key(p)).filter(|p| followed.contains(p)).collect()
}

/// How long a file must stay quiet after its last event before it is reported.
pub const SETTLE: Duration = Duration::from_millis(150);

/// The watcher: the files it follows, their last known content, and what is pending.
pub struct Watcher {
    inner: Option<notify::RecommendedWatcher>,
    events: Receiver<PathBuf>,
    /// The folders watched.
    folders: BTreeSet<PathBuf>,
    /// The files followed, with the SHA-256 of the content last read or written (None: not
    /// there then).
    files: BTreeMap<PathBuf, Option<[u8; 32]>>,
    /// Files with events, and when the last one came.
    pending: BTreeMap<PathBuf, Instant>,
    /// Why watching is off, when it is (one sentence).
    pub error: Option<String>,
    /// The files followed, as the watcher thread filters its events by them.
    followed: Arc<RwLock<BTreeSet<PathBuf>>>,
}

fn digest(path: &Path) -> Option<[u8; 32]> {
    std::fs::read(path).ok().map(|bytes| sha2::Sha256::digest(&bytes).into())
}

/// A path as the watcher keys it: absolute, so notify's paths match.
fn key(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

impl Watcher {
    /// A watcher whose thread calls `wake` after each event it queues.
    pub fn new(wake: impl Fn() + Send + 'static) -> Watcher {
        let (tx, events) = channel();
        let followed: Arc<RwLock<BTreeSet<PathBuf>>> = Arc::default();
        let filter = followed.clone();
        let handler = move |result: notify::Result<notify::Event>| {
            // Reading a file (the digest below among others) is no change.
            let Some(event) = result.filter_access() else { return };
            let paths = match filter.read() {
                Ok(followed) => followed_paths(&event, &followed),
                Err(_) => return,
            };
            if paths.is_empty() {
                return;
            }
            for path in paths {
                let _ = tx.send(path);
            }
            wake();
        };
        let (inner, error) = match notify::recommended_watcher(handler) {
            Ok(w) => (Some(w), None),
            Err(e) => (None, Some(format!("files are not watched for changes: {e}"))),
        };
        Watcher {
            inner,
            events,
            folders: BTreeSet::new(),
            files: BTreeMap::new(),
            pending: BTreeMap::new(),
            error,
            followed,
        }
    }

    /// Follow exactly `paths` from now on (their content as it is now is the known one,
    /// for a file newly followed).
    pub fn follow(&mut self, paths: &[PathBuf]) {
        let wanted: BTreeSet<PathBuf> = paths.iter().map(|p| key(p)).collect();
        self.files.retain(|p, _| wanted.contains(p));
        for path in &wanted {
            if !self.files.contains_key(path) {
                self.files.insert(path.clone(), digest(path));
            }
        }
        let folders: BTreeSet<PathBuf> = wanted.iter().filter_map(|p| p.parent().map(Path::to_path_buf)).collect();
        if let Ok(mut followed) = self.followed.write() {
            followed.clone_from(&wanted);
        }
        let Some(inner) = self.inner.as_mut() else { return };
        for gone in self.folders.difference(&folders) {
            let _ = inner.unwatch(gone);
        }
        for new in folders.difference(&self.folders) {
            if let Err(e) = inner.watch(new, notify::RecursiveMode::NonRecursive) {
                self.error = Some(format!("{} is not watched for changes: {e}", new.display()));
            }
        }
        self.folders = folders;
    }

    /// The editor read or wrote `path` itself: its content now is the known one.
    pub fn remember(&mut self, path: &Path) {
        let path = key(path);
        if let Some(known) = self.files.get_mut(&path) {
            *known = digest(&path);
        }
        self.pending.remove(&path);
    }

    /// The followed files that changed since last known and have settled, at `now`. Each
    /// becomes the known content as it is reported.
    pub fn changed(&mut self, now: Instant) -> Vec<PathBuf> {
        while let Ok(path) = self.events.try_recv() {
            let path = key(&path);
            if self.files.contains_key(&path) {
                self.pending.insert(path, now);
            }
        }
        let settled: Vec<PathBuf> =
            self.pending.iter().filter(|(_, at)| now.duration_since(**at) >= SETTLE).map(|(p, _)| p.clone()).collect();
        let mut changed = Vec::new();
        for path in settled {
            self.pending.remove(&path);
            let now_digest = digest(&path);
            if let Some(known) = self.files.get_mut(&path)
                && *known != now_digest
            {
                *known = now_digest;
                changed.push(path);
            }
        }
        changed
    }

    /// Whether events wait to settle (the editor should look again after [`SETTLE`]).
    pub fn waiting(&self) -> bool {
        !self.pending.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wait_for(w: &mut Watcher, limit: Duration) -> Vec<PathBuf> {
        let start = Instant::now();
        loop {
            let changed = w.changed(Instant::now());
            if !changed.is_empty() || start.elapsed() > limit {
                return changed;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn event(kind: notify::EventKind, paths: &[&Path]) -> notify::Event {
        paths.iter().fold(notify::Event::new(kind), |e, p| e.add_path(p.to_path_buf()))
    }

    #[test]
    fn only_events_naming_a_followed_file_count() {
        use notify::event::{CreateKind, DataChange, EventKind, Flag, ModifyKind, RenameMode};
        let dir = std::path::absolute(Path::new("watched-folder")).unwrap();
        let (look, buffer) = (dir.join("a.look.ron"), dir.join("scene.bin"));
        let followed: BTreeSet<PathBuf> = [key(&look), key(&buffer)].into();
        let write = EventKind::Modify(ModifyKind::Data(DataChange::Any));
        // Another file written into the same folder: nothing.
        let other = dir.join("render-0001.exr");
        assert!(followed_paths(&event(write, &[&other]), &followed).is_empty());
        assert!(
            followed_paths(&event(EventKind::Create(CreateKind::File), &[&dir.join(".tmp")]), &followed).is_empty()
        );
        // A followed file (the look, a scene's buffer) written: it.
        assert_eq!(followed_paths(&event(write, &[&look]), &followed), [key(&look)]);
        assert_eq!(followed_paths(&event(write, &[&buffer]), &followed), [key(&buffer)]);
        // A temporary file renamed onto a followed one, as editors save: the followed end.
        let tmp = dir.join(".a.look.ron.tmp");
        let both = EventKind::Modify(ModifyKind::Name(RenameMode::Both));
        assert_eq!(followed_paths(&event(both, &[&tmp, &look]), &followed), [key(&look)]);
        let to = EventKind::Modify(ModifyKind::Name(RenameMode::To));
        assert_eq!(followed_paths(&event(to, &[&look]), &followed), [key(&look)]);
        // A rename of other files only: nothing.
        assert!(followed_paths(&event(both, &[&tmp, &other]), &followed).is_empty());
        // Lost events: every followed file is looked at again.
        let rescan = notify::Event::new(EventKind::Other).set_flag(Flag::Rescan);
        assert_eq!(followed_paths(&rescan, &followed).len(), 2);
    }

    #[test]
    fn a_write_of_another_file_in_the_folder_does_not_wake_the_editor() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let dir = crate::temp_dir("watch-wake");
        let file = dir.join("a.look.ron");
        std::fs::write(&file, "one").unwrap();
        let wakes = Arc::new(AtomicUsize::new(0));
        let counter = wakes.clone();
        let mut w = Watcher::new(move || {
            counter.fetch_add(1, Ordering::SeqCst);
        });
        w.follow(std::slice::from_ref(&file));
        for i in 0..5 {
            std::fs::write(dir.join(format!("frame-{i}.png")), "x").unwrap();
        }
        std::thread::sleep(Duration::from_millis(400));
        assert_eq!(wakes.load(Ordering::SeqCst), 0, "unrelated files woke the editor");
        assert!(w.changed(Instant::now()).is_empty() && !w.waiting());
        std::fs::write(&file, "two").unwrap();
        assert_eq!(wait_for(&mut w, Duration::from_secs(2)), [key(&file)]);
        assert!(wakes.load(Ordering::SeqCst) > 0, "the followed file woke it");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_rewrite_by_another_program_is_reported_once_settled_and_the_editors_own_is_not() {
        let dir = crate::temp_dir("watch");
        let file = dir.join("a.look.ron");
        std::fs::write(&file, "one").unwrap();
        let mut w = Watcher::new(|| {});
        assert!(w.error.is_none(), "{:?}", w.error);
        w.follow(std::slice::from_ref(&file));
        // Written through a rename, as editors save.
        std::fs::write(dir.join(".tmp"), "two").unwrap();
        std::fs::rename(dir.join(".tmp"), &file).unwrap();
        assert_eq!(wait_for(&mut w, Duration::from_secs(2)), [key(&file)]);
        // The same content again (a touch) is no change.
        std::fs::write(&file, "two").unwrap();
        assert!(wait_for(&mut w, Duration::from_millis(600)).is_empty());
        // The editor's own save, remembered, is no change either.
        std::fs::write(&file, "three").unwrap();
        w.remember(&file);
        assert!(wait_for(&mut w, Duration::from_millis(600)).is_empty());
        // A file not followed is never reported.
        std::fs::write(dir.join("other.look.ron"), "x").unwrap();
        assert!(wait_for(&mut w, Duration::from_millis(400)).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
