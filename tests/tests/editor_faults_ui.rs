//! The editor through a lost GPU device (issue 12), driven through egui_kittest on the real
//! `EditorApp`. The loss is reported through the editor's device-loss flag, the path wgpu's
//! device-lost callback takes (destroying the device would also take the harness's own
//! drawing with it; `hostile.rs` destroys a device of its own to prove the callback fires):
//! the editor writes the recovery file at once, says what happened, rebuilds the renderer
//! and keeps the document, and the rebuilt renderer draws the same picture.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use egui::Vec2;
use lookdev::document::recovery::{Recovery, recovery_path};
use lookdev_renderer::settings::ParamValue;

#[test]
fn a_lost_device_rebuilds_the_renderer_and_keeps_the_document() {
    let state_dir = lookdev_tests::editor::state_dir("faults");
    let mut harness = lookdev_tests::editor::story_editor(Vec2::new(1024.0, 700.0), &state_dir);
    {
        let state = &mut harness.state_mut().state;
        state.session.set_param("tonemap.exposure_ev", ParamValue::Float(1.25));
        state.session.end_gesture();
    }
    harness.run();
    let before = harness.state().viewport_pixels().expect("a rendered frame");
    let rendered = harness.state().state.frames_rendered;
    assert!(!recovery_path(&state_dir).exists(), "no recovery file before the loss (autosave waits 30 s)");

    harness.state().device_loss().report("simulated by the test");
    harness.run();

    let app = harness.state();
    let (_, status) = app.files.status.clone().expect("the editor says what happened");
    println!("{status}");
    assert!(
        status.starts_with("The GPU device was lost (simulated by the test); the renderer was rebuilt"),
        "{status}"
    );
    assert!(app.gpu_lost().is_none(), "the window's device still works, so the renderer is back");
    assert!(app.device_loss().lost().is_none(), "a new watch on the rebuilt renderer's device");
    assert_eq!(app.state.look().tonemap.exposure_ev, 1.25, "the document is kept");
    assert!(app.state.session.is_dirty(), "...with its unsaved changes still unsaved");
    let recovery =
        Recovery::read(&recovery_path(&state_dir)).unwrap().expect("the recovery file was written at the loss");
    assert_eq!(recovery.document().look.tonemap.exposure_ev, 1.25, "...and holds the edit");
    assert!(app.state.frames_rendered > rendered, "the rebuilt renderer drew a frame");
    let after = app.viewport_pixels().expect("the rebuilt renderer's frame reads back");
    assert_eq!(after, before, "the rebuilt renderer draws the same picture");
    let _ = std::fs::remove_dir_all(&state_dir);
}
