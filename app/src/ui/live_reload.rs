//! Live reload in the editor: the files the document and the scene were read from are
//! watched ([`crate::watch::Watcher`]), and one another program rewrote comes back within a
//! second: a look, shot, sequence or volumes file as an undo step (its own edits stay
//! reachable by undo), the glTF scene (or one of its buffers and images) reloaded with the
//! camera and selection kept, the look's HDRI or creative LUT read again by the viewport. A file that no longer reads keeps the last good version, and
//! the status line says why. lookdev's own saves are no change: the file then holds what was
//! saved.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::file_ui::{FileUi, StatusKind};
use crate::state::EditorState;
use crate::watch::{SETTLE, Watcher};

/// The live-reload state the File UI keeps.
#[derive(Default)]
pub struct LiveReload {
    pub watcher: Option<Watcher>,
    /// The files followed, as last handed to the watcher.
    followed: Vec<PathBuf>,
    /// How many files were reloaded (the Log says which).
    pub reloads: usize,
}

impl FileUi {
    /// Follow the document's and the scene's files, and reload those that changed. Call
    /// once per frame.
    pub(super) fn live_reload(&mut self, ctx: &egui::Context, state: &mut EditorState) {
        let wake = ctx.clone();
        let watcher = self.live.watcher.get_or_insert_with(|| Watcher::new(move || wake.request_repaint()));
        let mut files = state.session.document_files();
        files.extend(state.scene_files());
        files.extend(state.look_files());
        files.sort();
        files.dedup();
        if files != self.live.followed {
            watcher.follow(&files);
            self.live.followed = files;
        }
        let changed = watcher.changed(Instant::now());
        if watcher.waiting() {
            ctx.request_repaint_after(SETTLE);
        }
        for path in changed {
            self.reload(state, &path);
        }
    }

    /// Reload what `path` is to the document.
    fn reload(&mut self, state: &mut EditorState, path: &Path) {
        let session = &state.session;
        let is = |p: &Option<PathBuf>| p.as_deref().is_some_and(|p| same_file(p, path));
        let in_sequence = session.document().sequence.as_ref().is_some_and(|doc| {
            doc.shots.iter().any(|s| same_file(&s.path, path)) || doc.looks.iter().any(|l| same_file(&l.path, path))
        });
        let look_file = state.look_files().iter().any(|p| same_file(p, path));
        let result = if look_file {
            // The HDRI or the creative LUT: the viewport reads it again (and says why, over
            // the picture, if it no longer reads). No undo step: the look did not change.
            state.look_files_changed();
            Ok(true)
        } else if is(&session.sequence_file.path) || in_sequence {
            state.session.reload_sequence().map_err(|e| format!("{e:#}"))
        } else if is(&session.file.path) {
            state.session.reload_look(path).map_err(|e| format!("{e:#}"))
        } else if is(&session.shot_file.path) {
            state.session.reload_shot(path).map_err(|e| format!("{e:#}"))
        } else if is(&session.story_look_file.path) {
            state.session.reload_story_look(path).map_err(|e| format!("{e:#}"))
        } else if is(&session.volumes_file.path) {
            state.session.reload_volumes(path).map_err(|e| format!("{e:#}"))
        } else {
            state.reload_scene().map(|()| true)
        };
        match result {
            Ok(true) => {
                self.live.reloads += 1;
                state.sync_shown();
                state.mark_changed();
                self.say(
                    StatusKind::Info,
                    format!("Reloaded {}: it changed on disk (undo goes back).", path.display()),
                );
            }
            Ok(false) => {}
            Err(e) => self.say(
                StatusKind::Error,
                format!("{} changed on disk but does not read, so the last good version stays: {e}", path.display()),
            ),
        }
    }
}

/// Whether `a` and `b` name the same file (absolute or relative to here).
fn same_file(a: &Path, b: &Path) -> bool {
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    abs(a) == abs(b)
}
