//! The File menu's sequence items and what they do: New Sequence (of the open shot), Open
//! Sequence…, Save Sequence, Save Sequence As…, Add Shot to Sequence…, Remove Cut, Close
//! Sequence; and opening a shot or a sequence from a path (Open…, a dropped file, the
//! command line). Each is an undo step; each says what happened in the status line.

use std::path::Path;

use super::file_ui::{FileUi, PathPurpose, StatusKind};
use crate::state::EditorState;

impl FileUi {
    /// The sequence items of the File menu.
    pub(super) fn sequence_menu_ui(&mut self, ui: &mut egui::Ui, state: &mut EditorState) {
        let open = state.session.document().sequence.is_some();
        if ui
            .button("New Sequence")
            .on_hover_text("A sequence of one cut: the open shot (save the shot first)")
            .clicked()
        {
            match state.session.new_sequence() {
                Ok(()) => {
                    start_sequence(state);
                    self.say(
                        StatusKind::Info,
                        "New sequence of the open shot: add shots with File > Add Shot to Sequence….",
                    );
                }
                Err(e) => self.say(StatusKind::Error, format!("{e:#}")),
            }
        }
        if ui.button("Open Sequence…").on_hover_text("Open a .sequence.ron: its shots cut together").clicked() {
            self.ask_path(state, PathPurpose::OpenSequence);
        }
        if ui
            .add_enabled(open, egui::Button::new("Save Sequence"))
            .on_hover_text("Save the sequence, and each of its shots and looks that changed")
            .clicked()
        {
            match state.session.sequence_file.path.clone() {
                Some(path) => {
                    let _ = self.save_sequence_to(state, &path);
                }
                None => self.ask_path(state, PathPurpose::SaveSequenceAs),
            }
        }
        if ui.add_enabled(open, egui::Button::new("Save Sequence As…")).clicked() {
            self.ask_path(state, PathPurpose::SaveSequenceAs);
        }
        if ui
            .add_enabled(open, egui::Button::new("Add Shot to Sequence…"))
            .on_hover_text("Append a cut of a whole .shot.ron (trim it on the sequence track)")
            .clicked()
        {
            self.ask_path(state, PathPurpose::AddCut);
        }
        let editing = state.session.document().sequence.as_ref().map(|s| (s.editing, s.sequence.cuts.len()));
        let can_remove = editing.is_some_and(|(_, n)| n > 1);
        if ui
            .add_enabled(can_remove, egui::Button::new("Remove Edited Cut"))
            .on_hover_text("Take the outlined cut out of the sequence (its shot file stays)")
            .clicked()
            && let Some((cut, _)) = editing
        {
            state.session.end_gesture();
            state.session.edit_sequence(&format!("Remove cut {}", cut + 1), |s| {
                s.remove_cut(cut);
            });
            state.session.end_gesture();
            state.sync_shown();
        }
        if ui
            .add_enabled(open, egui::Button::new("Close Sequence"))
            .on_hover_text("Back to the edited cut's shot alone (undoable)")
            .clicked()
        {
            state.session.close_sequence();
            state.playback.time_s = state.shot_time_s().max(0.0);
            state.timeline.fit_pending = true;
            state.sync_shown();
        }
    }

    /// Open the shot at `path` in story mode, reporting the result.
    pub fn open_shot_path(&mut self, state: &mut EditorState, path: &Path) -> bool {
        match super::file_ui::open_shot(state, path) {
            Ok(warnings) => {
                self.recent.add(path);
                self.report_opened("the shot", path, &warnings);
                true
            }
            Err(e) => {
                self.say(StatusKind::Error, e);
                false
            }
        }
    }

    /// Open the sequence at `path` (its scene loaded when it differs), reporting the result.
    pub fn open_sequence_path(&mut self, state: &mut EditorState, path: &Path) -> bool {
        match open_sequence(state, path) {
            Ok(warnings) => {
                self.recent.add(path);
                self.report_opened("the sequence", path, &warnings);
                true
            }
            Err(e) => {
                self.say(StatusKind::Error, e);
                false
            }
        }
    }

    fn report_opened(&mut self, what: &str, path: &Path, warnings: &[String]) {
        for w in warnings {
            self.say(StatusKind::Warning, w.clone());
        }
        if warnings.is_empty() {
            self.say(StatusKind::Info, format!("Opened {what} {}.", path.display()));
        } else {
            self.say(
                StatusKind::Warning,
                format!("Opened {what} {} with {} warning(s) (see the log).", path.display(), warnings.len()),
            );
        }
    }

    /// Save the sequence (and its changed shots and looks) to `path`.
    pub fn save_sequence_to(&mut self, state: &mut EditorState, path: &Path) -> Result<(), String> {
        match state.session.save_sequence_to(path) {
            Ok(()) => {
                // A new look's files may have been rebased to its folder.
                state.sync_shown();
                let saved = state.session.sequence_file.path.clone().unwrap_or_else(|| path.to_path_buf());
                self.recent.add(&saved);
                self.say(StatusKind::Info, format!("Saved the sequence {}.", saved.display()));
                Ok(())
            }
            Err(e) => self.failed(e),
        }
    }

    /// Append a cut of the shot at `path` to the open sequence.
    pub fn add_cut_path(&mut self, state: &mut EditorState, path: &Path) -> Result<(), String> {
        let result = add_cut(state, path);
        match &result {
            Ok(()) => self.say(StatusKind::Info, format!("Added {} to the sequence.", path.display())),
            Err(e) => self.say(StatusKind::Error, e.clone()),
        }
        result
    }
}

/// Story mode at the sequence's start, the timeline framing it.
fn start_sequence(state: &mut EditorState) {
    state.playback.story_mode = true;
    state.playback.through_shot_camera = true;
    state.playback.time_s = 0.0;
    state.playback.loop_range = None;
    state.timeline.selection.clear();
    state.timeline.fit_pending = true;
    state.sync_shown();
}

/// Open a sequence: every shot and look of it, its scene, story mode at its start.
pub fn open_sequence(state: &mut EditorState, path: &Path) -> Result<Vec<String>, String> {
    let (mut warnings, scene) = state.session.open_sequence(path).map_err(|e| format!("{e:#}"))?;
    if scene != state.scene_name() {
        state.load_scene(&scene)?;
    }
    // The volumes the sequence (else its first shot) is seen through.
    let doc = state.session.document().sequence.as_ref().expect("just opened");
    let volumes = doc.sequence.volumes.clone().or_else(|| doc.cut_shot(0).volumes_path(&doc.sequence.cuts[0].shot));
    if let Some(volumes) = volumes {
        warnings.extend(state.session.open_volumes(&volumes).map_err(|e| format!("{e:#}"))?);
    }
    start_sequence(state);
    Ok(warnings)
}

/// Append a cut of the whole shot at `path` (of the sequence's scene) as an undo step.
pub fn add_cut(state: &mut EditorState, path: &Path) -> Result<(), String> {
    let shot = crate::timeline::shot::Shot::read(path).map_err(|e| format!("{e:#}"))?.value;
    let scene = shot.scene_ref(path);
    if scene != state.scene_name() {
        return Err(format!(
            "{} is of the scene \"{scene}\", the sequence's is \"{}\": a sequence shows one scene",
            path.display(),
            state.scene_name()
        ));
    }
    let mut result = Ok(());
    state.session.end_gesture();
    state.session.edit_sequence("Add cut", |s| {
        if let Err(e) = s.add_cut(path) {
            result = Err(format!("{e:#}"));
        }
    });
    state.session.end_gesture();
    state.sync_shown();
    result
}
