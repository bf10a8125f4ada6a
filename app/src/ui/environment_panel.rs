//! The environment's rows in the lighting panel: the source (flat ambient, procedural sky,
//! HDRI file), the HDRI's file (a text field, applied on Enter or when it loses focus, and
//! an Open… button with the native dialog on a thread of its own; a file inside the look's
//! folder is kept relative to it, as the look saves it), rotation, intensity and the
//! background. The viewport reads the file (viewport/environment.rs) and shows its error.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use lookdev_renderer::settings::{EnvironmentBackground, EnvironmentSettings, EnvironmentSource};

use crate::state::EditorState;
use crate::ui::{choice, float_slider};

/// The accessible label of the HDRI file field (tests find it by this).
pub const FILE_FIELD_LABEL: &str = "HDRI file";

/// The file of the look the panels edit (story mode's look in story mode), if it has one:
/// what its environment's file is relative to.
pub fn look_file(state: &EditorState) -> Option<&Path> {
    state.look_file_path()
}

/// The rows; `look_dir` is the folder of the look's file, if it has one.
pub fn environment_rows(ui: &mut egui::Ui, env: &mut EnvironmentSettings, look_dir: Option<&Path>) -> bool {
    let mut changed = choice(ui, &mut env.source, &EnvironmentSettings::SOURCE);
    ui.add_enabled_ui(env.source == EnvironmentSource::Hdri, |ui| {
        changed |= file_row(ui, &HDRI_FIELD, &mut env.file, look_dir);
        changed |= float_slider(ui, &mut env.rotation_deg, &EnvironmentSettings::ROTATION_DEG);
    });
    ui.add_enabled_ui(env.is_on(), |ui| {
        changed |= float_slider(ui, &mut env.intensity_ev, &EnvironmentSettings::INTENSITY_EV);
        changed |= choice(ui, &mut env.background, &EnvironmentSettings::BACKGROUND);
        ui.add_enabled_ui(env.background == EnvironmentBackground::Blurred, |ui| {
            changed |= float_slider(ui, &mut env.background_blur, &EnvironmentSettings::BACKGROUND_BLUR);
        });
    })
    .response
    .on_disabled_hover_text("The flat ambient: choose the procedural sky or an HDRI file");
    changed
}

/// What the native dialog answered, polled each frame (None inside: cancelled).
type Answer = Arc<Mutex<Option<Option<PathBuf>>>>;

/// A file field of the look (the HDRI, the creative LUT): its label (also its accessible
/// name), the hint and tooltip of its text, and what its Open… dialog offers.
pub struct FileField {
    pub label: &'static str,
    pub hint: &'static str,
    pub help: &'static str,
    pub dialog_title: &'static str,
    pub filter_name: &'static str,
    pub extensions: &'static [&'static str],
}

/// The HDRI's file field.
const HDRI_FIELD: FileField = FileField {
    label: FILE_FIELD_LABEL,
    hint: "studio.hdr",
    help: "An equirectangular .hdr or .exr panorama, relative to the look file (Enter applies)",
    dialog_title: "Open HDRI",
    filter_name: "HDRI",
    extensions: &["hdr", "exr"],
};

/// A text field with an Open… button for one of the look's files: typing applies on Enter
/// or when the field loses the focus; a file picked inside `look_dir` is kept relative to
/// it, as the look saves it. True when `file` changed.
pub fn file_row(ui: &mut egui::Ui, field: &FileField, file: &mut String, look_dir: Option<&Path>) -> bool {
    let text_id = egui::Id::unique(("lookdev look file text", field.label));
    let answer_id = egui::Id::unique(("lookdev look file dialog", field.label));
    // The text being typed, and whether the field had the focus last frame: leaving it
    // (Enter, a click elsewhere) applies the text.
    let (mut text, mut editing) = ui.data(|d| d.get_temp::<(String, bool)>(text_id)).unwrap_or((file.clone(), false));
    let mut changed = false;
    ui.horizontal(|ui| {
        let label = ui.label(field.label);
        let edit = ui
            .add(egui::TextEdit::singleline(&mut text).hint_text(field.hint).desired_width(170.0))
            .labelled_by(label.id)
            .on_hover_text(field.help);
        if edit.has_focus() {
            editing = true;
        } else if editing {
            editing = false;
            if text.trim() != file.trim() {
                *file = text.trim().to_string();
                changed = true;
            }
        } else {
            text = file.clone();
        }
        let native = std::env::var_os("LOOKDEV_NO_NATIVE_DIALOGS").is_none();
        let open = ui.add_enabled(native, egui::Button::new("Open…")).on_hover_text(field.dialog_title);
        if open.clicked() {
            let answer = spawn_dialog(field, look_dir);
            ui.data_mut(|d| d.insert_temp(answer_id, answer));
        }
    });
    let answer: Option<Answer> = ui.data(|d| d.get_temp(answer_id));
    if let Some(picked) = answer.and_then(|a| a.lock().ok().and_then(|mut a| a.take())) {
        ui.data_mut(|d| d.remove::<Answer>(answer_id));
        if let Some(path) = picked {
            *file = relative_to(&path, look_dir);
            text = file.clone();
            changed = true;
        }
    }
    ui.data_mut(|d| d.insert_temp(text_id, (text, editing)));
    changed
}

/// `path` relative to `dir` when it lies inside it (as the look saves it), else as it is.
pub fn relative_to(path: &Path, dir: Option<&Path>) -> String {
    let inside = dir.and_then(|dir| path.strip_prefix(dir).ok());
    inside.unwrap_or(path).to_string_lossy().replace('\\', "/")
}

/// The native open dialog for `field` on a thread of its own (macOS: on this one).
fn spawn_dialog(field: &FileField, look_dir: Option<&Path>) -> Answer {
    let answer: Answer = Arc::new(Mutex::new(None));
    let (reply, dir) = (answer.clone(), look_dir.map(Path::to_path_buf));
    let (title, filter_name, extensions) = (field.dialog_title, field.filter_name, field.extensions);
    let show = move || {
        let mut dialog = rfd::FileDialog::new().set_title(title).add_filter(filter_name, extensions);
        if let Some(dir) = dir.filter(|d| d.is_dir()) {
            dialog = dialog.set_directory(dir);
        }
        let picked = dialog.pick_file();
        if let Ok(mut slot) = reply.lock() {
            *slot = Some(picked);
        }
    };
    if cfg!(target_os = "macos") {
        show();
    } else {
        std::thread::spawn(show);
    }
    answer
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_inside_the_looks_folder_is_kept_relative() {
        let dir = Path::new("/looks");
        assert_eq!(relative_to(Path::new("/looks/hdri/a.hdr"), Some(dir)), "hdri/a.hdr");
        assert_eq!(relative_to(Path::new("/elsewhere/a.hdr"), Some(dir)), "/elsewhere/a.hdr");
        assert_eq!(relative_to(Path::new("/elsewhere/a.hdr"), None), "/elsewhere/a.hdr");
    }
}
