//! The Scene tab's look volumes: the list (each with its priority, weight and influence at
//! the camera now), add a box or a sphere where the camera looks, duplicate, delete, and the
//! selected volume's name, shape, blend distance, weight and priority. Selecting a volume
//! draws its shape and handles in the viewport and turns the Look tab to its overrides.
//! Every edit is an undo step (a drag is one).

use std::path::Path;

use glam::Vec3;

use super::file_ui::{FileUi, PathPurpose, StatusKind};
use crate::state::EditorState;
use crate::volumes::{LookVolume, Shape};

/// The list's accessible label prefix (tests find a row by "volume NAME").
pub fn row_label(name: &str) -> String {
    format!("volume {name}")
}

pub fn volumes_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let before = state.session.revision();
    ui.strong("Look volumes");
    let file = state.session.volumes_file.path.as_ref().map(|p| p.display().to_string());
    let dirty = if state.session.volumes_dirty() { " (unsaved)" } else { "" };
    ui.weak(format!("{}{dirty}", file.unwrap_or_else(|| "not saved yet (File > Save Volumes As…)".into())));
    add_buttons_ui(ui, state);
    list_ui(ui, state);
    if let Some(i) = state.selected_volume {
        ui.separator();
        selected_ui(ui, state, i);
    }
    let changed = state.session.revision() != before;
    if changed {
        state.sync_shown();
    }
    changed
}

/// A name not yet taken: `base`, else `base 2`, `base 3`...
fn free_name(state: &EditorState, base: &str) -> String {
    let taken = |n: &str| state.session.document().volumes.volume(n).is_some();
    (1..).map(|i| if i == 1 { base.to_string() } else { format!("{base} {i}") }).find(|n| !taken(n)).unwrap_or_default()
}

fn add_volume(state: &mut EditorState, volume: LookVolume) {
    let name = format!("Add volume {}", volume.name);
    state.session.end_gesture();
    state.session.edit_volumes(&name, |set| set.volumes.push(volume));
    state.session.end_gesture();
    state.selected_volume = Some(state.session.document().volumes.volumes.len() - 1);
}

/// Add box, Add sphere (2 m across, where the camera looks), Duplicate, Delete.
fn add_buttons_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let at = state.camera().target.to_array();
    let blank = |name: String, shape: Shape| LookVolume {
        name,
        shape,
        blend_distance_m: 1.0,
        weight: 1.0,
        priority: 0,
        overrides: Default::default(),
    };
    ui.horizontal_wrapped(|ui| {
        if ui.button("Add box").on_hover_text("A 2 m box where the camera looks, with a 1 m blend").clicked() {
            let shape = Shape::Box { center: at, half_extents_m: [1.0; 3], rotation: [0.0, 0.0, 0.0, 1.0] };
            add_volume(state, blank(free_name(state, "box"), shape));
        }
        if ui.button("Add sphere").on_hover_text("A 1 m sphere where the camera looks, with a 1 m blend").clicked() {
            add_volume(state, blank(free_name(state, "sphere"), Shape::Sphere { center: at, radius_m: 1.0 }));
        }
        let selected = state.volume().cloned();
        if ui.add_enabled(selected.is_some(), egui::Button::new("Duplicate")).clicked()
            && let Some(mut copy) = selected.clone()
        {
            copy.name = free_name(state, &format!("{} copy", copy.name));
            add_volume(state, copy);
        }
        if ui.add_enabled(selected.is_some(), egui::Button::new("Delete")).clicked()
            && let (Some(i), Some(volume)) = (state.selected_volume, selected)
        {
            state.session.end_gesture();
            state.session.edit_volumes(&format!("Delete volume {}", volume.name), |set| {
                set.volumes.remove(i);
            });
            state.session.end_gesture();
            state.selected_volume = None;
        }
    });
}

/// One row per volume: select it (click again to deselect), its priority, weight and its
/// influence at the camera now.
fn list_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let influences = state.volume_influences();
    let volumes = state.session.document().volumes.volumes.clone();
    if volumes.is_empty() {
        ui.weak("No volumes: the whole scene has the global look.");
        return;
    }
    egui::Grid::new("lookdev volumes list").num_columns(3).striped(true).show(ui, |ui| {
        for (i, (volume, influence)) in volumes.iter().zip(influences).enumerate() {
            let selected = state.selected_volume == Some(i);
            let row = ui.selectable_label(selected, &volume.name);
            row.widget_info(|| egui::WidgetInfo::selected(egui::Role::Button, true, selected, row_label(&volume.name)));
            if row.on_hover_text("Select: its handles in the viewport, its overrides in the Look tab").clicked() {
                state.selected_volume = if selected { None } else { Some(i) };
            }
            ui.weak(format!("priority {} · weight {:.2}", volume.priority, volume.weight));
            ui.add(egui::ProgressBar::new(influence).desired_width(90.0).text(format!("{influence:.2} here")))
                .on_hover_text(
                    "Its influence at the camera now: weight × (1 inside, falling to 0 over the blend distance)",
                );
            ui.end_row();
        }
    });
}

/// The selected volume's name, shape, blend distance, weight and priority.
fn selected_ui(ui: &mut egui::Ui, state: &mut EditorState, i: usize) {
    let Some(mut volume) = state.volume().cloned() else { return };
    let original = volume.clone();
    let mut key_weight = None;
    egui::Grid::new("lookdev volume fields").num_columns(2).show(ui, |ui| {
        let label = ui.label("Name");
        ui.text_edit_singleline(&mut volume.name).labelled_by(label.id);
        ui.end_row();
        shape_rows_ui(ui, &mut volume.shape);
        ui.label("Blend distance");
        ui.add(egui::DragValue::new(&mut volume.blend_distance_m).range(0.0..=100.0).speed(0.02).suffix(" m"))
            .on_hover_text(
                "How far outside the shape its influence fades to nothing. Unit: m. Range: 0–100. Default: 1.",
            );
        ui.end_row();
        ui.label("Weight");
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut volume.weight, 0.0..=1.0))
                .on_hover_text("Its influence inside the shape. Range: 0–1. Default: 1.");
            if state.playback.story_mode
                && ui
                    .button("Key")
                    .on_hover_text("Key this weight at the playhead: the shot's track volumes.NAME.weight")
                    .clicked()
            {
                key_weight = Some(volume.weight);
            }
        });
        ui.end_row();
        ui.label("Priority");
        ui.add(egui::DragValue::new(&mut volume.priority).range(-100..=100))
            .on_hover_text("Higher priorities apply later, over lower ones (ties by name). Default: 0.");
        ui.end_row();
    });
    if volume.name.trim().is_empty()
        || state.session.document().volumes.volumes.iter().enumerate().any(|(j, v)| j != i && v.name == volume.name)
    {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 90), "Each volume needs a name of its own.");
        volume.name = original.name.clone();
    }
    if volume != original {
        let step = format!("Edit volume {}", original.name);
        state.session.edit_volumes(&step, |set| set.volumes[i] = volume);
    }
    if let Some(weight) = key_weight {
        state.key_volume_weight(&original.name, weight);
    }
}

/// A box's centre, half extents and rotation (yaw, degrees), or a sphere's centre and
/// radius.
fn shape_rows_ui(ui: &mut egui::Ui, shape: &mut Shape) {
    let vec3_ui = |ui: &mut egui::Ui, v: &mut [f32; 3], min: f32, help: &str| {
        ui.horizontal(|ui| {
            for c in v.iter_mut() {
                ui.add(egui::DragValue::new(c).range(min..=1000.0).speed(0.02).suffix(" m")).on_hover_text(help);
            }
        });
    };
    match shape {
        Shape::Box { center, half_extents_m, rotation } => {
            ui.label("Box centre");
            vec3_ui(ui, center, -1000.0, "The box's centre, X Y Z. Unit: m.");
            ui.end_row();
            ui.label("Half extents");
            vec3_ui(ui, half_extents_m, 0.01, "Half the box's size along its axes, X Y Z. Unit: m. Range: 0.01–1000.");
            ui.end_row();
            let q = glam::Quat::from_array(*rotation);
            let (mut yaw, pitch, roll) = q.to_euler(glam::EulerRot::YXZ);
            let mut yaw_deg = yaw.to_degrees();
            ui.label("Yaw");
            if ui
                .add(egui::DragValue::new(&mut yaw_deg).range(-180.0..=180.0).speed(0.5).suffix("°"))
                .on_hover_text("The box's turn about the vertical axis. Unit: degrees.")
                .changed()
            {
                yaw = yaw_deg.to_radians();
                *rotation = glam::Quat::from_euler(glam::EulerRot::YXZ, yaw, pitch, roll).to_array();
            }
            ui.end_row();
        }
        Shape::Sphere { center, radius_m } => {
            ui.label("Sphere centre");
            vec3_ui(ui, center, -1000.0, "The sphere's centre, X Y Z. Unit: m.");
            ui.end_row();
            ui.label("Radius");
            ui.add(egui::DragValue::new(radius_m).range(0.01..=1000.0).speed(0.02).suffix(" m"))
                .on_hover_text("Unit: m. Range: 0.01–1000.");
            ui.end_row();
        }
    }
}

/// Where a box's or sphere's handles are: the centre and each axis (world), the size along
/// it (half extent or radius).
pub fn axes(shape: &Shape) -> (Vec3, [(Vec3, f32); 3]) {
    match *shape {
        Shape::Box { center, half_extents_m, rotation } => {
            let q = glam::Quat::from_array(rotation).normalize();
            let h = half_extents_m;
            (Vec3::from(center), [(q * Vec3::X, h[0]), (q * Vec3::Y, h[1]), (q * Vec3::Z, h[2])])
        }
        Shape::Sphere { center, radius_m } => {
            (Vec3::from(center), [(Vec3::X, radius_m), (Vec3::Y, radius_m), (Vec3::Z, radius_m)])
        }
    }
}

impl FileUi {
    /// The File menu's volume items: Open Volumes…, Save Volumes, Save Volumes As….
    pub(super) fn volumes_menu_ui(&mut self, ui: &mut egui::Ui, state: &mut EditorState) {
        if ui.button("Open Volumes…").on_hover_text("Open a .volumes.ron: looks placed in this scene").clicked() {
            self.ask_path(state, PathPurpose::OpenVolumes);
        }
        if ui.button("Save Volumes").on_hover_text("Save the look volumes (.volumes.ron)").clicked() {
            match state.session.volumes_file.path.clone() {
                Some(path) => {
                    let _ = self.save_volumes_to(state, &path);
                }
                None => self.ask_path(state, PathPurpose::SaveVolumesAs),
            }
        }
        if ui.button("Save Volumes As…").clicked() {
            self.ask_path(state, PathPurpose::SaveVolumesAs);
        }
    }

    /// Open the volumes at `path`, reporting the result.
    pub fn open_volumes_path(&mut self, state: &mut EditorState, path: &Path) -> Result<(), String> {
        match state.session.open_volumes(path) {
            Ok(warnings) => {
                for w in warnings {
                    self.say(StatusKind::Warning, w);
                }
                state.selected_volume = None;
                state.sync_shown();
                self.recent.add(path);
                let count = state.session.document().volumes.volumes.len();
                self.say(StatusKind::Info, format!("Opened {count} look volume(s) from {}.", path.display()));
                Ok(())
            }
            Err(e) => self.failed(e),
        }
    }

    /// Save the volumes to `path`.
    pub fn save_volumes_to(&mut self, state: &mut EditorState, path: &Path) -> Result<(), String> {
        match state.session.save_volumes_to(path) {
            Ok(()) => {
                let saved = state.session.volumes_file.path.clone().unwrap_or_else(|| path.to_path_buf());
                self.say(StatusKind::Info, format!("Saved the look volumes {}.", saved.display()));
                Ok(())
            }
            Err(e) => self.failed(e),
        }
    }
}
