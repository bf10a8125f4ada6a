//! The Scene tab's "Turntable shot" through egui_kittest on the real `EditorApp`: one click
//! makes the document's shot the scene's turntable (the same shot `lookdev turntable` makes),
//! turns story mode on through the shot's camera, and is one undo step.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use egui::Vec2;
use egui_kittest::kittest::Queryable;
use lookdev::dock::{self, Tab};
use lookdev::timeline::turntable::{TurntableMode, turntable_shot};
use lookdev::ui::scene_panel::TURNTABLE_LABEL;

#[test]
fn turntable_shot_makes_the_orbit_in_story_mode_as_one_undo_step() {
    let mut harness =
        lookdev_tests::editor::story_editor(Vec2::new(1400.0, 1000.0), &lookdev_tests::editor::state_dir("turntable"));
    dock::set_open(harness.state_mut().dock_mut(), Tab::Scene, true);
    harness.run();
    let before = harness.state().state.session.shot().clone();
    assert!(!harness.state().state.playback.story_mode);

    harness.get_by_label(TURNTABLE_LABEL).click();
    harness.run();
    let state = &harness.state().state;
    let expected = turntable_shot(state.scene.bounds(), state.scene_name(), 36, TurntableMode::Camera).unwrap();
    let shot = state.session.shot();
    assert_eq!(
        (&shot.camera, &shot.tracks, shot.duration_s),
        (&expected.camera, &expected.tracks, expected.duration_s)
    );
    assert_eq!((&shot.name, &shot.scene), (&before.name, &before.scene), "the shot keeps its name and scene");
    assert!(state.playback.story_mode && state.through_shot_camera());
    let eye = state.camera().eye;
    assert!((eye - glam::Vec3::from(expected.camera.keys[0].position)).length() < 1e-4, "the viewport shows frame 0");
    assert_eq!(state.session.history().undo_name(), Some(TURNTABLE_LABEL));
    lookdev_tests::editor::assert_named(&harness);

    harness.state_mut().state.undo();
    harness.run();
    assert_eq!(harness.state().state.session.shot(), &before, "undo brings the shot back");
}
