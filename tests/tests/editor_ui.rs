//! The editor end to end through egui_kittest: widgets drive state, state drives pixels.
//!
//! Opens the real `EditorApp` on the story scene in a harness with a wgpu device (lavapipe
//! where there is no GPU), finds the Exposure slider through the accessibility tree, moves it
//! with the keyboard and checks that the viewport's picture gets brighter (and darker when it
//! goes the other way), both in the renderer's output and in the composited egui frame. It
//! also checks that frames where nothing changed render nothing.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.
//! With `LOOKDEV_UI_DUMP=DIR` the test writes each window frame and renderer output it
//! measures to DIR as PNGs, to look at when it fails.

use egui::{Key, Modifiers, Role, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lookdev::editor::EditorApp;
use lookdev_tests::editor::{mean_rgb, screen_mean};

fn viewport_mean(harness: &Harness<'_, EditorApp>) -> f64 {
    let pixels = harness.state().viewport_pixels().expect("the viewport has rendered a frame and it reads back");
    let (w, h) = harness.state().viewport_size();
    assert_eq!(pixels.len(), (w * h * 4) as usize);
    mean_rgb(&pixels)
}

fn press(harness: &mut Harness<'_, EditorApp>, key: Key, times: usize) {
    for _ in 0..times {
        harness.key_press(key);
    }
    harness.run();
}

#[test]
fn exposure_slider_changes_viewport_brightness() {
    // The harness acquires the adapter; no adapter fails there with install steps
    // (apt-get install mesa-vulkan-drivers libvulkan1).
    let dir = lookdev_tests::editor::state_dir("editor");
    let mut harness = lookdev_tests::editor::story_editor(Vec2::new(1100.0, 800.0), &dir);

    assert_eq!(harness.state().state.scene_name(), "story");
    assert!(harness.state().state.frames_rendered >= 1, "the viewport rendered the scene");
    let (w, h) = harness.state().viewport_size();
    assert!(w >= 400 && h >= 400, "the renderer is sized to the viewport's area, got {w}x{h}");
    let exposure0 = harness.state().state.look().tonemap.exposure_ev;
    let before = viewport_mean(&harness);
    let before_screen = screen_mean(&mut harness);
    assert!(before > 5.0 && before < 250.0, "the story scene is neither black nor white at 0 EV (mean {before:.1})");
    assert!(
        (before_screen - before).abs() < 40.0,
        "the egui frame shows the renderer's picture: screen mean {before_screen:.1}, output mean {before:.1}"
    );

    // Nothing changes: no new render.
    let rendered = harness.state().state.frames_rendered;
    harness.run_steps(5);
    assert_eq!(harness.state().state.frames_rendered, rendered, "idle frames must not re-render the viewport");

    // Raise exposure with the keyboard on the slider found by its accessible label.
    harness.get_by_role_and_label(Role::Slider, "Exposure").focus();
    harness.run();
    press(&mut harness, Key::ArrowRight, 12);
    let exposure1 = harness.state().state.look().tonemap.exposure_ev;
    assert!(
        exposure1 > exposure0 + 0.5,
        "12 arrow presses raise the exposure slider (from {exposure0} to {exposure1})"
    );
    assert!(harness.state().state.frames_rendered > rendered, "the change re-rendered the viewport");
    let brighter = viewport_mean(&harness);
    let brighter_screen = screen_mean(&mut harness);
    assert!(
        brighter > before + 5.0,
        "raising exposure {exposure0} -> {exposure1} EV brightens the viewport: mean {before:.1} -> {brighter:.1}"
    );
    assert!(
        brighter_screen > before_screen + 5.0,
        "...and the window shows it: mean {before_screen:.1} -> {brighter_screen:.1}"
    );

    // Lower it below where it started: darker than at first.
    press(&mut harness, Key::ArrowLeft, 24);
    let exposure2 = harness.state().state.look().tonemap.exposure_ev;
    assert!(exposure2 < exposure0 - 0.5, "arrow-left lowers exposure (now {exposure2})");
    let darker = viewport_mean(&harness);
    assert!(
        darker < before - 5.0,
        "lowering exposure to {exposure2} EV darkens the viewport: mean {before:.1} -> {darker:.1}"
    );
    assert!(screen_mean(&mut harness) < before_screen - 5.0, "...in the window too");

    // Ctrl+Z takes back the last arrow press (one undo step each): a little brighter again.
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run();
    let exposure3 = harness.state().state.look().tonemap.exposure_ev;
    assert!(exposure3 > exposure2, "Ctrl+Z undoes the last exposure step ({exposure2} -> {exposure3})");
    assert!(viewport_mean(&harness) > darker, "the undone look is what the viewport shows");
}
