//! The scene panel: pick a built-in scene or open a glTF file, and put the camera back; the
//! scene's objects and local lights listed, a light selectable (its volume is outlined in
//! the viewport).
//! A file that cannot be loaded leaves the current scene in place and shows the error as one
//! red sentence.

use lookdev_renderer::DebugView;
use lookdev_renderer::scene::builtin;

use crate::state::EditorState;

pub fn scene_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let mut changed = choose_scene_ui(ui, state);
    changed |= scene_facts_ui(ui, state);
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
