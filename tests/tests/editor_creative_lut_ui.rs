//! The creative LUT in the editor (issue 31): the Look tab's grading section has the LUT's
//! file field and mix; typing a `.cube` path into the field (Enter applies) sets the look's
//! `grading.lut_file` as one undo step, the viewport reads the file and the picture is
//! graded by it; a broken file keeps the picture ungraded and the viewport says why.

use egui::{Key, Role, Vec2};
use egui_kittest::kittest::Queryable;
use lookdev::ui::tonemap_panel::LUT_FIELD_LABEL;
use lookdev_tests::editor::{state_dir, story_editor};

/// A `.cube` at 2 points that maps every colour to its negative.
const INVERT: &str = "LUT_3D_SIZE 2\n1 1 1\n0 1 1\n1 0 1\n0 0 1\n1 1 0\n0 1 0\n1 0 0\n0 0 0\n";

fn type_into_lut_field(harness: &mut egui_kittest::Harness<'_, lookdev::editor::EditorApp>, text: &str) {
    // The grading section sits below the tone curve's rows: scroll the field into view.
    harness.get_by_role_and_label(Role::TextInput, LUT_FIELD_LABEL).scroll_to_me();
    harness.run();
    harness.get_by_role_and_label(Role::TextInput, LUT_FIELD_LABEL).focus();
    harness.run();
    harness.get_by_role_and_label(Role::TextInput, LUT_FIELD_LABEL).type_text(text);
    harness.run();
    eprintln!("DEBUG value {:?}", harness.get_by_role_and_label(Role::TextInput, LUT_FIELD_LABEL).value());
    harness.key_press(Key::Enter);
    harness.run();
    harness.run();
}

#[test]
fn typing_a_lut_path_grades_the_viewport_with_it() {
    let dir = state_dir("creative-lut");
    let invert = dir.join("invert.cube");
    std::fs::write(&invert, INVERT).unwrap();
    let broken = dir.join("broken.cube");
    std::fs::write(&broken, "LUT_3D_SIZE 2\n0 0 0\n").unwrap();
    let mut harness = story_editor(Vec2::new(1100.0, 900.0), &dir);
    let pixels = |h: &egui_kittest::Harness<'_, lookdev::editor::EditorApp>| h.state().viewport_pixels().unwrap();
    let plain = pixels(&harness);

    type_into_lut_field(&mut harness, &invert.display().to_string());
    assert_eq!(harness.state().state.look().grading.lut_file, invert.display().to_string());
    let inverted = pixels(&harness);
    let is_negative =
        plain.chunks(4).zip(inverted.chunks(4)).all(|(p, i)| (0..3).all(|c| (255 - p[c]).abs_diff(i[c]) <= 2));
    assert!(is_negative, "the inverting LUT makes the viewport its negative");

    harness.state_mut().state.undo();
    harness.run();
    assert!(harness.state().state.look().grading.lut_file.is_empty(), "one undo step takes the LUT off");
    assert_eq!(pixels(&harness), plain);

    type_into_lut_field(&mut harness, &broken.display().to_string());
    assert_eq!(pixels(&harness), plain, "a LUT that cannot be read grades nothing");
    let said = format!("{}:2: the file ends after 1 entries, and LUT_3D_SIZE 2 needs 8", broken.display());
    assert!(
        harness.state().viewport_messages().iter().any(|m| m.contains(&said)),
        "the viewport says why: {:?}",
        harness.state().viewport_messages()
    );
    let _ = std::fs::remove_dir_all(&dir);
}
