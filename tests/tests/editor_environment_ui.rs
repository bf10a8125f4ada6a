//! The environment in the editor (issue 31): the Look tab's Lighting & shadows section has
//! the environment's rows; typing an HDRI's path into its file field (Enter applies) sets
//! the look's `environment.file`, the viewport reads the file and the picture is lit by it.

use egui::{Key, Role, Vec2};
use egui_kittest::kittest::Queryable;
use lookdev_renderer::environment::{Panorama, hdri};
use lookdev_renderer::settings::EnvironmentSource;
use lookdev_tests::editor::{mean_rgb, state_dir, story_editor};

#[test]
fn typing_an_hdri_path_lights_the_viewport_with_it() {
    let dir = state_dir("environment");
    let bright = dir.join("bright.hdr");
    std::fs::write(&bright, hdri::encode_hdr(&Panorama::uniform(64, 32, [6.0; 3]))).unwrap();
    let mut harness = story_editor(Vec2::new(1100.0, 800.0), &dir);
    let mean =
        |h: &egui_kittest::Harness<'_, lookdev::editor::EditorApp>| mean_rgb(&h.state().viewport_pixels().unwrap());
    let flat = mean(&harness);
    let mut look = harness.state().state.look().clone();
    look.environment.source = EnvironmentSource::Hdri;
    harness.state_mut().state.set_look(look);
    harness.run();
    assert!((mean(&harness) - flat).abs() < 0.5, "an HDRI look without a file keeps the flat ambient");

    let field = harness.get_by_role_and_label(Role::TextInput, lookdev::ui::environment_panel::FILE_FIELD_LABEL);
    field.focus();
    harness.run();
    harness
        .get_by_role_and_label(Role::TextInput, lookdev::ui::environment_panel::FILE_FIELD_LABEL)
        .type_text(&bright.display().to_string());
    harness.run();
    harness.key_press(Key::Enter);
    harness.run();
    harness.run();
    assert_eq!(harness.state().state.look().environment.file, bright.display().to_string());
    let lit = mean(&harness);
    assert!(lit > flat + 10.0, "the bright HDRI lights the room: {flat:.1} -> {lit:.1}");
    let _ = std::fs::remove_dir_all(&dir);
}
