//! The compare panel: "Compare with…" picks a second look (B); the panel lists every
//! parameter where the document's look (A, "mine") and B ("theirs") differ, each as its
//! path with "take theirs" (one undo step through the document's funnel) and "keep mine"
//! (the row is put aside) over a line with both values, so a narrow panel clips nothing.
//! "A/B wipe" shows A left and B right of a draggable line in the viewport, both rendered
//! from the same camera. What is compared is [`crate::compare::Compare`].

use lookdev_renderer::LookSettings;

use crate::document::param_step_name;
use crate::state::EditorState;

/// Take B's value of `path` into the document (one undo step). Returns whether it changed.
pub fn take_theirs(state: &mut EditorState, path: &str) -> bool {
    let (Some(active), Some(param)) = (&state.compare.active, LookSettings::param(path)) else { return false };
    let Some(value) = active.theirs.get(path) else { return false };
    let name = format!("Take theirs: {}", param_step_name(param));
    state.session.end_gesture();
    let changed = state.session.edit(&name, |doc| {
        doc.look.set(path, &value);
    });
    state.session.end_gesture();
    changed
}

pub fn compare_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let Some(active) = state.compare.active.clone() else {
        ui.horizontal(|ui| {
            if ui.button("Compare with…").on_hover_text("Pick a second look to compare with this one").clicked() {
                state.compare.wants_path = true;
            }
            ui.weak("(A = this look, B = the other)");
        });
        return false;
    };
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(format!("B: {}", active.name())).on_hover_text(active.path.display().to_string());
        if ui.small_button("Stop comparing").clicked() {
            state.compare.active = None;
            changed = true;
        }
    });
    let Some(compare) = state.compare.active.as_mut() else { return true };
    changed |= ui
        .checkbox(&mut compare.wipe, "A/B wipe in the viewport")
        .on_hover_text("A (this look) left of the line, B right; drag the line")
        .changed();

    let diffs: Vec<_> =
        state.look().diff(&active.theirs).into_iter().filter(|d| !active.kept.contains(d.param.path)).collect();
    if diffs.is_empty() {
        ui.weak(if active.kept.is_empty() { "The looks are the same." } else { "No differences left to resolve." });
        return changed;
    }
    ui.label(format!("{} parameter(s) differ:", diffs.len()));
    let mut take = None;
    let mut keep = None;
    // Two lines per parameter, so the panel's width never clips a value or a button: its
    // path with the actions, then A's and B's values (wrapped when long).
    for (i, d) in diffs.iter().enumerate() {
        let unit = if d.param.unit.is_empty() { String::new() } else { format!(" {}", d.param.unit) };
        if i > 0 {
            ui.separator();
        }
        ui.horizontal(|ui| {
            ui.strong(d.param.path).on_hover_text(d.param.tooltip());
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if ui.small_button("keep mine").on_hover_text("Keep A's value and hide the row").clicked() {
                    keep = Some(d.param.path);
                }
                if ui.small_button("take theirs").on_hover_text(format!("Set {} to B's value", d.param.path)).clicked()
                {
                    take = Some(d.param.path);
                }
            });
        });
        ui.horizontal_wrapped(|ui| {
            ui.weak("A (mine)");
            ui.label(format!("{}{unit}", d.mine));
            ui.add_space(12.0);
            ui.weak("B (theirs)");
            ui.label(format!("{}{unit}", d.theirs));
        });
    }
    if let Some(path) = take {
        changed |= take_theirs(state, path);
    }
    if let Some(path) = keep
        && let Some(active) = state.compare.active.as_mut()
    {
        active.kept.insert(path);
    }
    changed
}
