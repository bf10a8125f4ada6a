//! The Log tab: every message the editor gave this session (saves, loads, exports,
//! warnings of a preset or a glTF file, errors), newest last, each with the time it came;
//! the same messages arrive as notifications and in the status line, and stay here.

use egui::Color32;

use crate::ui::file_ui::{FileUi, StatusKind};

pub fn log_ui(ui: &mut egui::Ui, files: &mut FileUi) {
    ui.horizontal(|ui| {
        ui.label(format!("{} messages", files.log.len()));
        if ui.small_button("Clear").on_hover_text("Forget the messages so far").clicked() {
            files.log.clear();
        }
        if ui.small_button("Copy").on_hover_text("Copy every message to the clipboard").clicked() {
            let text: Vec<String> = files.log.iter().map(|e| format!("{} {}", e.time, e.message)).collect();
            ui.ctx().copy_text(text.join("\n"));
        }
    });
    ui.separator();
    if files.log.is_empty() {
        ui.weak("Nothing yet.");
    }
    for entry in &files.log {
        let color = match entry.kind {
            StatusKind::Info => ui.visuals().text_color(),
            StatusKind::Warning => Color32::from_rgb(240, 190, 80),
            StatusKind::Error => Color32::from_rgb(255, 110, 90),
        };
        ui.horizontal_wrapped(|ui| {
            ui.weak(&entry.time);
            ui.colored_label(color, &entry.message);
        });
    }
}
