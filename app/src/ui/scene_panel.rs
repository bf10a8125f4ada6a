//! The scene panel: pick a built-in scene or open a glTF file, and put the camera back; the
//! look volumes ([`super::volumes_panel`]); "Turntable shot", which makes the document's shot
//! the scene's turntable ([`crate::timeline::turntable`], as `lookdev turntable` does); the
//! scene's objects and local lights listed, a light selectable (its volume is outlined in
//! the viewport).
//! A file that cannot be loaded leaves the current scene in place and shows the error as one
//! red sentence.

use lookdev_renderer::scene::builtin;
use lookdev_renderer::{DebugView, LookSettings};

use crate::state::EditorState;
use crate::timeline::turntable::{ENVIRONMENT_ROTATION, MAX_FRAMES, TurntableMode, turntable_shot};

pub fn scene_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = choose_scene_ui(ui, state);
    changed |= scene_facts_ui(ui, state);
    changed |= turntable_ui(ui, state);
    ui.separator();
    changed |= super::volumes_panel::volumes_ui(ui, state);
    ui.separator();
    contents_ui(ui, state);
    changed
}

/// The built-in scene's combo box and the glTF path field with Open and Add; a failed load
/// leaves its error under them. Returns whether the scene changed.
fn choose_scene_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    let mut pick: Option<String> = None;
    egui::ComboBox::from_label("Scene")
        .selected_text(scene_label(state.scene_name()))
        .show_ui(ui, |ui| {
            for &name in builtin::NAMES {
                if ui.selectable_label(state.scene_name() == name, name).clicked() && state.scene_name() != name {
                    pick = Some(name.to_string());
                }
            }
        })
        .response
        .on_hover_text("A built-in procedural scene");

    // Right to left: the button first, then the field takes exactly what is left (sizing
    // the field from the panel's width would widen the panel a little every frame).
    let row = egui::vec2(ui.available_width(), ui.spacing().interact_size.y);
    let mut add: Option<String> = None;
    ui.allocate_ui_with_layout(row, egui::Layout::right_to_left(egui::Align::Center), |ui| {
        let has_path = !state.gltf_path.trim().is_empty();
        if ui
            .add_enabled(has_path, egui::Button::new("Add"))
            .on_hover_text("Add the file's contents to this scene, in the same world frame (a multi-part scene)")
            .clicked()
        {
            add = Some(state.gltf_path.trim().to_string());
        }
        let open = ui
            .add_enabled(has_path, egui::Button::new("Open glTF…"))
            .on_hover_text("Load the .gltf or .glb file named in the field");
        let field = ui.add(
            egui::TextEdit::singleline(&mut state.gltf_path)
                .hint_text("path/to/scene.gltf or .glb")
                .desired_width(ui.available_width()),
        );
        let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if (open.clicked() || enter) && !state.gltf_path.trim().is_empty() {
            pick = Some(state.gltf_path.trim().to_string());
        }
    });

    if let Some(name) = pick {
        // On failure the error is kept in the state and shown below.
        changed |= state.load_scene(&name).is_ok();
    }
    if let Some(path) = add {
        changed |= state.add_scene(&path).is_ok();
    }
    if let Some(error) = &state.scene_error {
        ui.colored_label(ui.visuals().error_fg_color, error);
    }

    changed
}

/// What the scene holds and costs, Frame scene, and the scene file's own cameras to look
/// through (an undo step). Returns whether the camera changed.
fn scene_facts_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = false;
    let stats = format!(
        "{} objects · {} lights{} · {} textures, {:.1} MiB on the GPU · loaded in {:.2} s",
        state.scene.objects.len(),
        state.scene.lights.len(),
        if state.scene.sun.is_some() { " · sun" } else { "" },
        state.scene.textures.len(),
        state.scene_texture_bytes as f64 / (1024.0 * 1024.0),
        state.scene_load_s
    );
    ui.add(egui::Label::new(egui::RichText::new(stats).weak()).wrap()).on_hover_text(
        "Texture memory includes the mip chains generated on upload; load time is reading, parsing and decoding the files",
    );
    ui.horizontal(|ui| {
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            if ui
                .small_button("Frame scene")
                .on_hover_text("Put the camera back to the scene's own view (Home)")
                .clicked()
            {
                state.reset_camera();
                changed = true;
            }
        });
    });
    // The scene file's own cameras: look through one (an undo step).
    if !state.scene.cameras.is_empty() {
        ui.horizontal_wrapped(|ui| {
            ui.weak("Cameras:");
            for (i, named) in state.scene.cameras.clone().into_iter().enumerate() {
                let name = &named.id.name;
                let tip = format!(
                    "Look through camera {i} \"{name}\" of the scene file, {} (--camera {i})",
                    named.id.origin()
                );
                if ui.small_button(name).on_hover_text(tip).clicked() {
                    state.session.end_gesture();
                    state.set_camera(named.camera, &format!("Use camera {name}"));
                    state.session.end_gesture();
                    changed = true;
                }
            }
        });
    }
    changed
}

/// The Scene tab's button that makes the turntable shot.
pub const TURNTABLE_LABEL: &str = "Turntable shot";

/// "Turntable shot" with its frame count and mode (kept in egui's memory): the document's
/// shot becomes the scene's turntable. Returns whether the shot changed.
fn turntable_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let id = ui.make_persistent_id("turntable settings");
    let (mut frames, mut mode) = ui.data_mut(|d| *d.get_temp_mut_or(id, (36u32, TurntableMode::Camera)));
    let has_environment = LookSettings::param(ENVIRONMENT_ROTATION).is_some();
    let in_sequence = state.session.document().sequence.is_some();
    let mut clicked = false;
    ui.horizontal(|ui| {
        clicked = ui
            .add_enabled(!in_sequence, egui::Button::new(TURNTABLE_LABEL))
            .on_hover_text(
                "Make the shot a turntable of the scene: the camera orbits its bounds (or the environment \
                 turns), one key per frame, the last frame one step short of the first (an undo step)",
            )
            .on_disabled_hover_text("Close the sequence first: a turntable is a shot of its own")
            .clicked();
        ui.add(egui::DragValue::new(&mut frames).range(2..=MAX_FRAMES).suffix(" frames"));
        egui::ComboBox::new("turntable mode", "mode")
            .selected_text(if mode == TurntableMode::Camera { "camera orbits" } else { "environment turns" })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut mode, TurntableMode::Camera, "camera orbits");
                ui.add_enabled_ui(has_environment, |ui| {
                    ui.selectable_value(&mut mode, TurntableMode::Environment, "environment turns")
                        .on_disabled_hover_text("Needs the look's environment section");
                });
            });
    });
    ui.data_mut(|d| d.insert_temp(id, (frames, mode)));
    if !clicked {
        return false;
    }
    match make_turntable_shot(state, frames, mode) {
        Ok(changed) => changed,
        Err(message) => {
            state.scene_error = Some(message);
            false
        }
    }
}

/// The document's shot made the scene's turntable of `frames` frames ([`turntable_shot`]
/// over the loaded scene's bounds; the shot keeps its name, scene and look), as one undo
/// step, then story mode at its start through its camera with the timeline fitted to it.
pub fn make_turntable_shot(state: &mut EditorState, frames: u32, mode: TurntableMode) -> Result<bool, String> {
    let made = turntable_shot(state.scene.bounds(), state.scene_name(), frames, mode)?;
    state.session.end_gesture();
    let changed = state.session.edit_shot(TURNTABLE_LABEL, |shot| {
        shot.duration_s = made.duration_s;
        shot.frame_rate = made.frame_rate;
        shot.camera = made.camera;
        shot.tracks = made.tracks;
    });
    state.session.end_gesture();
    state.playback.story_mode = true;
    state.playback.through_shot_camera = true;
    state.playback.time_s = 0.0;
    state.timeline.selection.clear();
    state.timeline.fit_pending = true;
    state.sync_shown();
    Ok(changed)
}

/// The combo box's text: the built-in name, or a file's name without its folders.
fn scene_label(name: &str) -> String {
    std::path::Path::new(name).file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_else(|| name.to_string())
}

/// The Scene tab's button that shows the selected light's reach in the heatmap.
pub const SHOW_REACH_LABEL: &str = "Show its reach in the heatmap";

/// The scene's objects and local lights; clicking a light selects it (again: deselects).
fn contents_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    const SHOWN: usize = 200;
    ui.separator();
    let lights = &state.scene.lights;
    if state.selected_light.is_some_and(|i| i >= lights.len()) {
        state.selected_light = None;
    }
    egui::CollapsingHeader::new(format!("Lights ({})", lights.len())).id_salt("scene lights").default_open(true).show(
        ui,
        |ui| {
            if lights.is_empty() {
                ui.weak("No local lights (the look's default sun lights the scene).");
            }
            // Always there (greyed without a selection), so the list never moves under the pointer.
            let can_show = state.selected_light.is_some() && state.view != DebugView::Heatmap;
            if ui
                .add_enabled(can_show, egui::Button::new(SHOW_REACH_LABEL))
                .on_hover_text("Switch the viewport to the Heatmap view, with the selected light's reach marked")
                .on_disabled_hover_text("Select a light below (in any view but the heatmap)")
                .clicked()
            {
                state.view = DebugView::Heatmap;
            }
            let mut clicked = None;
            for (i, light) in lights.iter().enumerate().take(SHOWN) {
                let kind = match light.kind {
                    lookdev_renderer::scene::LocalLightKind::Point => "point",
                    lookdev_renderer::scene::LocalLightKind::Spot { .. } => "spot",
                };
                let text = format!("{} · {kind} · {:.0} cd · {:.1} m", light.name, light.intensity_cd, light.range_m);
                if ui
                    .selectable_label(state.selected_light == Some(i), text)
                    .on_hover_text(
                        "Select: its volume is outlined in the viewport, and the Heatmap view dims every \
                         pixel it does not reach (click again to deselect)",
                    )
                    .clicked()
                {
                    clicked = Some(i);
                }
            }
            if lights.len() > SHOWN {
                ui.weak(format!("… and {} more", lights.len() - SHOWN));
            }
            if let Some(i) = clicked {
                state.selected_light = if state.selected_light == Some(i) { None } else { Some(i) };
            }
        },
    );
    let objects = &state.scene.objects;
    egui::CollapsingHeader::new(format!("Objects ({})", objects.len())).id_salt("scene objects").show(ui, |ui| {
        for object in objects.iter().take(SHOWN) {
            ui.label(&object.name);
        }
        if objects.len() > SHOWN {
            ui.weak(format!("… and {} more", objects.len() - SHOWN));
        }
    });
}
