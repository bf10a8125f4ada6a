//! The path dialog: a modal with a path field that completes file names (Tab) and lists
//! the matches, for desktops without a native file dialog (or when it fails, or with
//! `LOOKDEV_NO_NATIVE_DIALOGS=1`); and the native dialog (rfd) on a thread of its own.

use std::path::{Path, PathBuf};

use egui::{Color32, Key, Modifiers};

use super::file_ui::{FileUi, PATH_FIELD_LABEL, PathDialog, PathPurpose};
use crate::state::EditorState;

impl FileUi {
    /// The path dialog for open, save as, import and export: a path field with Tab
    /// completion and the matching files, the error of the last try, Enter or the button to
    /// go, Escape to cancel.
    pub(super) fn path_modal(&mut self, ctx: &egui::Context, state: &mut EditorState, mut dialog: PathDialog) {
        let mut action = None;
        egui::Modal::new(egui::Id::unique("lookdev path dialog")).show(ctx, |ui| {
            ui.heading(dialog.purpose.title());
            // Enter confirms (taken before the text field sees it, so it keeps the focus).
            let enter = ui.input_mut(|i| i.consume_key(Modifiers::NONE, Key::Enter));
            let label = ui.label(PATH_FIELD_LABEL);
            let edit = ui
                .add(
                    egui::TextEdit::singleline(&mut dialog.text)
                        .desired_width(420.0)
                        .id(egui::Id::unique("lookdev path field")),
                )
                .labelled_by(label.id);
            if !edit.has_focus() && !ui.memory(|m| m.focused().is_some()) {
                edit.request_focus();
            }
            if edit.has_focus() && ui.input_mut(|i| i.consume_key(Modifiers::NONE, Key::Tab)) {
                dialog.text = complete(&dialog.text);
            }
            let matches = completions(&dialog.text);
            if !matches.is_empty() {
                egui::ScrollArea::vertical().max_height(120.0).show(ui, |ui| {
                    for m in matches.iter().take(8) {
                        if ui.selectable_label(false, m).clicked() {
                            dialog.text = m.clone();
                        }
                    }
                });
            }
            if let Some(error) = &dialog.error {
                ui.colored_label(Color32::from_rgb(255, 110, 90), error);
            }
            ui.horizontal(|ui| {
                if ui.button(dialog.purpose.button()).clicked() || enter {
                    action = Some(true);
                }
                if ui.button("Cancel").clicked() || ui.input(|i| i.key_pressed(Key::Escape)) {
                    action = Some(false);
                }
            });
        });
        match action {
            Some(true) => {
                let path = PathBuf::from(dialog.text.trim());
                let result = self.perform(state, dialog.purpose, &path);
                match result {
                    Ok(()) => self.dialog = None,
                    Err(e) => {
                        dialog.error = Some(e);
                        self.dialog = Some(dialog);
                    }
                }
            }
            Some(false) => self.dialog = None,
            None => self.dialog = Some(dialog),
        }
    }
}

/// Show the native dialog for `purpose` on its own thread (the UI keeps drawing); the
/// answer (None: cancelled) arrives on the channel.
pub(super) fn spawn_native_dialog(purpose: PathPurpose, start: &str) -> std::sync::mpsc::Receiver<Option<PathBuf>> {
    let (tx, rx) = std::sync::mpsc::channel();
    let start = PathBuf::from(start);
    let (dir, name) = if start.is_dir() {
        (start.clone(), None)
    } else {
        (
            start.parent().map(Path::to_path_buf).unwrap_or_default(),
            start.file_name().map(|n| n.to_string_lossy().into_owned()),
        )
    };
    let show = move || {
        let mut dialog = rfd::FileDialog::new().set_title(purpose.title());
        if dir.is_dir() {
            dialog = dialog.set_directory(&dir);
        }
        dialog = match purpose {
            PathPurpose::ExportGame => dialog.add_filter("Game export", &["ron"]),
            PathPurpose::ExportLut => dialog.add_filter("3D LUT", &["cube"]),
            PathPurpose::OpenSequence | PathPurpose::SaveSequenceAs => dialog.add_filter("Sequence", &["ron"]),
            PathPurpose::AddCut => dialog.add_filter("Shot", &["ron"]),
            _ => dialog.add_filter("Look preset", &["ron"]).add_filter("glTF scene", &["gltf", "glb"]),
        };
        if let Some(name) = &name {
            dialog = dialog.set_file_name(name);
        }
        let answer = if purpose.saves() { dialog.save_file() } else { dialog.pick_file() };
        let _ = tx.send(answer);
    };
    if cfg!(target_os = "macos") {
        // macOS dialogs must run on the main thread.
        show();
    } else {
        std::thread::spawn(show);
    }
    rx
}

/// The folder part and the file-name prefix of a typed path.
fn split_typed(text: &str) -> (PathBuf, String) {
    if text.ends_with('/') || text.is_empty() {
        return (PathBuf::from(if text.is_empty() { "." } else { text }), String::new());
    }
    let path = Path::new(text);
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    (dir, path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default())
}

/// Entries of the typed folder whose names start with the typed prefix (folders end in
/// `/`), sorted; hidden files only when the prefix starts with a dot.
pub fn completions(text: &str) -> Vec<String> {
    let (dir, prefix) = split_typed(text);
    let Ok(entries) = std::fs::read_dir(&dir) else { return Vec::new() };
    let base = if text.ends_with('/') || text.is_empty() {
        text.to_string()
    } else {
        text[..text.len() - prefix.len()].to_string()
    };
    let mut out: Vec<String> = entries
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            if !name.starts_with(&prefix) || (name.starts_with('.') && !prefix.starts_with('.')) {
                return None;
            }
            let folder = e.file_type().map(|t| t.is_dir()).unwrap_or(false);
            Some(format!("{base}{name}{}", if folder { "/" } else { "" }))
        })
        .collect();
    out.sort();
    out.truncate(200);
    out
}

/// The typed path extended by the longest prefix every completion shares.
pub fn complete(text: &str) -> String {
    let matches = completions(text);
    let Some(first) = matches.first() else { return text.to_string() };
    let mut common = first.clone();
    for m in &matches[1..] {
        let n = common.chars().zip(m.chars()).take_while(|(a, b)| a == b).count();
        common = common.chars().take(n).collect();
    }
    if common.len() > text.len() { common } else { text.to_string() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tab_completes_the_common_prefix() {
        let dir = crate::temp_dir("complete");
        std::fs::create_dir_all(dir.join("looks")).unwrap();
        std::fs::write(dir.join("warm-dusk.look.ron"), "").unwrap();
        std::fs::write(dir.join("warm-day.look.ron"), "").unwrap();
        let base = format!("{}/", dir.display());
        assert_eq!(complete(&format!("{base}wa")), format!("{base}warm-d"));
        assert_eq!(complete(&format!("{base}lo")), format!("{base}looks/"));
        assert_eq!(completions(&format!("{base}warm-d")).len(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
