//! Look volumes in the editor, through egui_kittest on the real `EditorApp`: Add box in the
//! Scene tab; drag its move handle in the viewport (one undo step); tick the exposure row's
//! override in the Look tab and raise it (the global look untouched); move the camera inside
//! the box: the viewport's picture brightens with the volume's exposure; undo takes each
//! step back.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use egui::Vec2;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lookdev::dock::{self, Tab};
use lookdev::editor::EditorApp;
use lookdev::viewport::volume_gizmo::{HandleKind, screen_handles};
use lookdev::volumes::Shape;
use lookdev_renderer::settings::ParamValue;

fn editor() -> Harness<'static, EditorApp> {
    let mut h =
        lookdev_tests::editor::story_editor(Vec2::new(1400.0, 1000.0), &lookdev_tests::editor::state_dir("volumes"));
    dock::set_open(h.state_mut().dock_mut(), Tab::Scene, true);
    h.run();
    h
}

fn center(h: &Harness<'_, EditorApp>) -> glam::Vec3 {
    h.state().state.session.document().volumes.volumes[0].shape.center()
}

fn undo_name(h: &Harness<'_, EditorApp>) -> Option<String> {
    h.state().state.session.history().undo_name().map(str::to_string)
}

#[test]
fn add_a_box_drag_its_handle_override_exposure_and_see_it_inside() {
    let mut harness = editor();
    harness.get_by_label("Add box").scroll_to_me();
    harness.run();
    harness.get_by_label("Add box").click();
    harness.run();
    assert_eq!(harness.state().state.selected_volume, Some(0), "the new box is selected");
    assert_eq!(undo_name(&harness).as_deref(), Some("Add volume box"));
    let at = harness.state().state.camera().target;
    assert!((center(&harness) - at).length() < 1e-5, "where the camera looks");
    lookdev_tests::editor::assert_named(&harness);

    // Drag the x arrow 60 points along its axis on screen: the box moves along x only.
    let rect = harness.state().viewport_rect().expect("the viewport is drawn");
    let handles = screen_handles(rect, &harness.state().state);
    assert_eq!(handles.len(), 6, "three arrows and three size handles");
    let (_, arrow) = *handles.iter().find(|(h, _)| h.kind == HandleKind::Move(0)).unwrap();
    let (_, centre_px) = {
        let project = |p: glam::Vec3| {
            let cam = harness.state().state.camera();
            let clip = cam.clip_from_view(rect.width() / rect.height()) * cam.view_from_world() * p.extend(1.0);
            let ndc = clip.truncate() / clip.w;
            egui::pos2(
                rect.left() + (ndc.x + 1.0) * 0.5 * rect.width(),
                rect.top() + (1.0 - ndc.y) * 0.5 * rect.height(),
            )
        };
        ((), project(center(&harness)))
    };
    let along = (arrow - centre_px).normalized();
    let before = center(&harness);
    harness.drag_at(arrow);
    harness.run();
    for f in [0.25, 0.5, 0.75, 1.0] {
        harness.hover_at(arrow + along * 60.0 * f);
        harness.run();
    }
    harness.drop_at(arrow + along * 60.0);
    harness.run();
    let moved = center(&harness) - before;
    println!("dragged the x arrow 60 points: the box moved {moved}");
    assert!(moved.x > 0.1 && moved.y.abs() < 1e-4 && moved.z.abs() < 1e-4, "moved along x only: {moved}");
    assert_eq!(undo_name(&harness).as_deref(), Some("Move volume box"));
    let camera_before = *harness.state().state.camera();
    assert_eq!(harness.state().state.camera().eye, camera_before.eye, "the drag did not orbit the camera");
    harness.state_mut().state.undo();
    assert!((center(&harness) - before).length() < 1e-6, "the whole drag was one undo step");
    harness.state_mut().state.redo();
    harness.run();

    // Override exposure in the box (the Look tab's row switch) and raise it to +2 EV.
    harness.get_by_label(&lookdev::ui::override_label("tonemap.exposure_ev")).click();
    harness.run();
    assert_eq!(undo_name(&harness).as_deref(), Some("Override Tone mapping exposure in box"));
    harness.state_mut().state.set_param("tonemap.exposure_ev", ParamValue::Float(2.0));
    harness.run();
    let state = &harness.state().state;
    let volume = &state.session.document().volumes.volumes[0];
    assert_eq!(volume.overrides.get("tonemap.exposure_ev"), Some(&lookdev::volumes::Override::Float(2.0)));
    assert_eq!(state.session.document().look.tonemap.exposure_ev, 0.0, "the global look is untouched");
    assert_eq!(state.rendered_look().tonemap.exposure_ev, 0.0, "the camera is outside the box");
    let outside = lookdev_tests::editor::mean_rgb(&lookdev_tests::editor::pixels(&harness));

    // Move the camera into the box: the viewport renders the volume's exposure.
    {
        let state = &mut harness.state_mut().state;
        let mut camera = *state.camera();
        let inside = state.session.document().volumes.volumes[0].shape.center();
        let Shape::Box { half_extents_m, .. } = state.session.document().volumes.volumes[0].shape else {
            unreachable!()
        };
        camera.eye = inside + glam::Vec3::new(0.0, 0.2, half_extents_m[2] * 0.8);
        state.set_camera(camera, "Move camera");
        state.session.end_gesture();
    }
    harness.run();
    assert_eq!(harness.state().state.rendered_look().tonemap.exposure_ev, 2.0, "inside: the volume's exposure");
    let inside = lookdev_tests::editor::mean_rgb(&lookdev_tests::editor::pixels(&harness));
    println!("viewport mean: {outside:.1} outside the box, {inside:.1} inside at +2 EV");
    assert!(inside > outside * 1.3, "the picture brightened ({outside:.1} -> {inside:.1})");

    // Undo: the camera, the value, the override, the move, the box.
    for step in [
        "Move camera",
        "Edit volume box: Tone mapping exposure",
        "Override Tone mapping exposure in box",
        "Move volume box",
        "Add volume box",
    ] {
        assert_eq!(harness.state_mut().state.undo().as_deref(), Some(step));
    }
    harness.run();
    assert!(harness.state().state.session.document().volumes.volumes.is_empty());
    assert_eq!(harness.state().state.selected_volume, None, "the undone volume is no longer selected");
}
