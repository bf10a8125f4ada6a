//! Story mode through egui_kittest on the real `EditorApp`: K keys the camera, a key is
//! dragged on the timeline with snapping to frames, its interpolation changed from the
//! context menu, deleted with Delete, each step undone; scrubbing the ruler moves the
//! camera; lock once writes a focal-depth key; a parameter's key button shows its three
//! states.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use egui::{Key, PointerButton, Pos2, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use lookdev::editor::EditorApp;
use lookdev::state::KeyState;
use lookdev::timeline::curve::Interpolation;
use lookdev::timeline::edit::{KeyRef, TrackRef};

fn editor() -> Harness<'static, EditorApp> {
    lookdev_tests::editor::story_editor(Vec2::new(1400.0, 1000.0), &lookdev_tests::editor::state_dir("story"))
}

fn camera_keys(h: &Harness<'_, EditorApp>) -> Vec<f32> {
    h.state().state.session.shot().camera.keys.iter().map(|k| k.time_s).collect()
}

/// The ruler position of time `t`, from where the widget drew the playhead's ruler.
fn ruler_pos(h: &Harness<'_, EditorApp>, t: f32) -> Pos2 {
    let tl = &h.state().state.timeline;
    let ruler = tl.ruler_rect.expect("the timeline drew its ruler");
    Pos2::new(ruler.left() + (t - tl.view_start_s) * tl.px_per_s, ruler.center().y)
}

fn click_at(h: &mut Harness<'_, EditorApp>, pos: Pos2, button: PointerButton) {
    h.hover_at(pos);
    h.run();
    h.event(egui::Event::PointerButton { pos, button, pressed: true, modifiers: egui::Modifiers::NONE });
    h.event(egui::Event::PointerButton { pos, button, pressed: false, modifiers: egui::Modifiers::NONE });
    h.run();
}

/// Click the ruler at time `t`.
fn scrub(h: &mut Harness<'_, EditorApp>, t: f32) {
    let pos = ruler_pos(h, t);
    click_at(h, pos, PointerButton::Primary);
}

fn diamond(h: &Harness<'_, EditorApp>, key: &KeyRef) -> Pos2 {
    h.state().state.timeline.key_rects.iter().find(|(k, _)| k == key).expect("the key's diamond was drawn").1.center()
}

#[test]
fn key_drag_snap_interpolate_delete_and_undo() {
    let mut harness = editor();
    harness.get_by_label("Story mode").click();
    harness.run();
    assert!(harness.state().state.playback.story_mode);

    // K keys the camera at the playhead (0 s).
    harness.key_press(Key::K);
    harness.run();
    assert_eq!(camera_keys(&harness), [0.0]);
    assert_eq!(harness.state().state.session.history().undo_name(), Some("Key camera"));
    harness.state_mut().state.undo();
    assert!(camera_keys(&harness).is_empty(), "undo takes the key back");
    harness.state_mut().state.redo();
    assert_eq!(camera_keys(&harness), [0.0]);

    // Scrub to 2 s on the ruler, orbit the camera there and key it again.
    scrub(&mut harness, 2.0);
    let t = harness.state().state.playback.time_s;
    assert!((t - 2.0).abs() < 0.05, "the ruler click moved the playhead to {t}");
    assert_eq!((t * 24.0).fract(), 0.0, "the playhead snaps to frames");
    {
        let state = &mut harness.state_mut().state;
        let mut camera = *state.camera();
        state.controller.orbit(&mut camera, glam::Vec2::new(80.0, 0.0));
        state.set_camera(camera, "Orbit camera");
    }
    assert!(!harness.state().state.through_shot_camera(), "moving off a key leaves the shot camera for the free one");
    harness.key_press(Key::K);
    harness.run();
    assert_eq!(camera_keys(&harness).len(), 2);

    // Scrubbing between the keys moves the camera.
    scrub(&mut harness, 0.0);
    let at0 = harness.state().state.camera().eye;
    scrub(&mut harness, 1.0);
    let at1 = harness.state().state.camera().eye;
    assert!((at1 - at0).length() > 0.05, "scrubbing to 1 s moved the camera ({at0} -> {at1})");

    // Drag the second key about 1 s later: it lands on a frame.
    let key = KeyRef { track: TrackRef::Camera, index: 1 };
    let start = diamond(&harness, &key);
    let px_per_s = harness.state().state.timeline.px_per_s;
    harness.drag_at(start);
    harness.run();
    for f in [0.2, 0.5, 0.8, 1.03] {
        harness.hover_at(start + Vec2::new(px_per_s * f, 0.0));
        harness.run();
    }
    harness.drop_at(start + Vec2::new(px_per_s * 1.03, 0.0));
    harness.run();
    let moved = camera_keys(&harness)[1];
    println!("dragged the camera key from 2 s to {moved} s");
    assert!((moved - 3.0).abs() < 0.1, "{moved}");
    assert!(((moved * 24.0) - (moved * 24.0).round()).abs() < 1e-3, "snapped to a frame: {moved}");
    assert_eq!(harness.state().state.session.history().undo_name(), Some("Move keys"));
    harness.state_mut().state.undo();
    assert_eq!(camera_keys(&harness)[1], 2.0, "the whole drag is one undo step");
    harness.state_mut().state.redo();
    harness.run();

    // The context menu sets the interpolation.
    let pos = diamond(&harness, &key);
    click_at(&mut harness, pos, PointerButton::Secondary);
    harness.get_by_label("Constant (hold)").click();
    harness.run();
    assert_eq!(harness.state().state.session.shot().camera.keys[1].interpolation, Interpolation::Constant);
    harness.state_mut().state.undo();
    assert_eq!(harness.state().state.session.shot().camera.keys[1].interpolation, Interpolation::Smooth);
    harness.run();

    // Select it and delete it.
    let pos = diamond(&harness, &key);
    click_at(&mut harness, pos, PointerButton::Primary);
    assert_eq!(harness.state().state.timeline.selection, std::slice::from_ref(&key));
    harness.key_press(Key::Delete);
    harness.run();
    assert_eq!(camera_keys(&harness), [0.0]);
    harness.state_mut().state.undo();
    assert_eq!(camera_keys(&harness).len(), 2, "undo brings the key back");
}

#[test]
fn lock_once_keys_the_focus_and_key_buttons_show_three_states() {
    let mut harness = editor();
    harness.get_by_label("Story mode").click();
    harness.run();
    // Lock once (L) over the middle of the viewport writes a focal-depth key at the playhead.
    let rect = harness.state().viewport_rect().unwrap();
    harness.hover_at(rect.center());
    harness.run();
    harness.key_press(Key::L);
    harness.run();
    let shot = harness.state().state.session.shot().clone();
    let track = shot.track("dof.focal_depth_m").expect("lock once wrote a focal-depth track");
    assert_eq!(track.keys.len(), 1);
    assert_eq!(track.keys[0].time_s, 0.0);
    println!("lock once keyed the focus at {} m", track.keys[0].value);

    // The exposure's key button: not animated, then keyed at the playhead, then animated.
    let path = "tonemap.exposure_ev";
    assert_eq!(harness.state().state.key_state(path), KeyState::NotAnimated);
    harness.get_by_label(&lookdev::ui::key_button_label(path)).click();
    harness.run();
    assert_eq!(harness.state().state.key_state(path), KeyState::KeyedHere);
    scrub(&mut harness, 1.5);
    assert_eq!(harness.state().state.key_state(path), KeyState::Animated);
    // An edit of an animated parameter keys it at the playhead.
    harness.state_mut().state.set_param(path, lookdev_renderer::settings::ParamValue::Float(1.0));
    assert_eq!(harness.state().state.key_state(path), KeyState::KeyedHere);
    assert_eq!(harness.state().state.session.shot().track(path).unwrap().keys.len(), 2);
    assert_eq!(harness.state().state.session.look().tonemap.exposure_ev, 0.0, "the base look is untouched");
}

#[test]
fn the_timeline_frames_the_shot_and_home_over_it_frames_it_again_without_moving_the_camera() {
    let mut harness = editor();
    harness.get_by_label("Story mode").click();
    harness.run();
    let duration = harness.state().state.session.shot().duration_s;
    let ruler = harness.state().state.timeline.ruler_rect.expect("the timeline drew its ruler");
    let (start, end) = (ruler_pos(&harness, 0.0).x, ruler_pos(&harness, duration).x);
    assert!(start > ruler.left() && end < ruler.right(), "the whole shot is in view: {start}..{end} in {ruler:?}");
    assert!(end - start > 0.9 * ruler.width(), "the shot fills the canvas: {start}..{end} in {ruler:?}");
    let fitted = harness.state().state.timeline.px_per_s;

    // Give the viewport the keyboard (its Home frames the scene) and move the camera.
    let view = harness.state().viewport_rect().unwrap();
    click_at(&mut harness, view.center(), PointerButton::Primary);
    {
        let state = &mut harness.state_mut().state;
        let mut camera = *state.camera();
        state.controller.orbit(&mut camera, glam::Vec2::new(120.0, 0.0));
        state.set_camera(camera, "Orbit camera");
        state.timeline.px_per_s = fitted * 0.25;
    }
    harness.run();
    let eye = harness.state().state.camera().eye;

    // Home over the timeline frames the shot again, and only that.
    harness.hover_at(ruler_pos(&harness, duration * 0.5));
    harness.run();
    harness.key_press(Key::Home);
    harness.run();
    harness.run();
    let px_per_s = harness.state().state.timeline.px_per_s;
    assert!((px_per_s - fitted).abs() < 1e-3, "Home framed the shot again: {px_per_s} points/s against {fitted}");
    assert_eq!(harness.state().state.camera().eye, eye, "Home over the timeline left the camera alone");
}
