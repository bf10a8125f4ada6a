//! Sequences in the editor, through egui_kittest on the real `EditorApp`: the shipped
//! sequence opens with one block per cut on the sequence track; scrubbing and playing run
//! across the cuts, switching camera and look at each cut as `render --sequence` does; a
//! double-click edits a cut's shot in place (its keys drawn in sequence time, edits keying
//! it); dragging a block reorders the cuts and dragging its end trims it, each one undo
//! step; Save Sequence writes the sequence and the shot that changed, and they read back
//! as edited.
//!
//! A missing graphics adapter fails the test with what to install; it is never skipped.

use std::path::{Path, PathBuf};

use egui::{PointerButton, Pos2, Vec2};
use egui_kittest::Harness;
use lookdev::document::sequence_doc::SequenceDoc;
use lookdev::editor::EditorApp;
use lookdev::timeline::edit::{KeyRef, TrackRef};
use lookdev::timeline::sequence::Sequence;
use lookdev::timeline::shot::Shot;
use lookdev_renderer::LookSettings;
use lookdev_renderer::settings::ParamValue;

const FILES: [&str; 5] = lookdev_tests::editor::SEQUENCE_FILES;

fn sequence_folder(name: &str) -> PathBuf {
    lookdev_tests::editor::sequence_folder(name)
}

fn editor(dir: &Path) -> Harness<'static, EditorApp> {
    lookdev_tests::editor::sequence_editor(dir, "sequence")
}

fn sequence(h: &Harness<'_, EditorApp>) -> SequenceDoc {
    h.state().state.session.document().sequence.clone().expect("a sequence is open")
}

fn cut_order(h: &Harness<'_, EditorApp>) -> Vec<(String, f32)> {
    let doc = sequence(h);
    (0..doc.sequence.cuts.len()).map(|i| (doc.cut_label(i), doc.sequence.cuts[i].in_s)).collect()
}

/// The ruler position of timeline time `t`.
fn ruler_pos(h: &Harness<'_, EditorApp>, t: f32) -> Pos2 {
    let tl = &h.state().state.timeline;
    let ruler = tl.ruler_rect.expect("the timeline drew its ruler");
    Pos2::new(ruler.left() + (t - tl.view_start_s) * tl.px_per_s, ruler.center().y)
}

fn click_at(h: &mut Harness<'_, EditorApp>, pos: Pos2, times: usize) {
    h.hover_at(pos);
    h.run();
    // Every press and release into one frame's input: the harness gives each queued event
    // a frame of its own, 0.25 s apart, too slow for a double-click's 0.3 s.
    for _ in 0..times {
        for pressed in [true, false] {
            h.input_mut().events.push(egui::Event::PointerButton {
                pos,
                button: PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            });
        }
    }
    h.run();
}

fn drag(h: &mut Harness<'_, EditorApp>, from: Pos2, to: Pos2) {
    h.drag_at(from);
    h.run();
    for f in [0.25, 0.5, 0.75, 1.0] {
        h.hover_at(from + (to - from) * f);
        h.run();
    }
    h.drop_at(to);
    h.run();
}

fn cut_rect(h: &Harness<'_, EditorApp>, i: usize) -> egui::Rect {
    h.state().state.timeline.cut_rects[i]
}

/// What the command line shows at sequence time `t`: `Sequence::at` over the files on disk.
fn cli_camera_eye(dir: &Path, t: f32) -> glam::Vec3 {
    let path = dir.join(FILES[0]);
    let sequence = Sequence::read(&path).unwrap().value;
    let shots: Vec<Shot> =
        (0..sequence.cuts.len()).map(|i| Shot::read(&sequence.shot_path(i, &path)).unwrap().value).collect();
    let durations: Vec<f32> = shots.iter().map(|s| s.duration_s).collect();
    let at = sequence.at(t, &durations).unwrap();
    let fallback = lookdev_renderer::scene::builtin::by_name("story").unwrap().default_camera();
    shots[at.cut].sample(at.shot_time_s, &LookSettings::default(), &fallback).camera.eye
}

#[test]
fn scrub_and_play_across_cuts_switch_camera_and_look_as_the_command_line_does() {
    let dir = sequence_folder("seq-ui-play");
    let mut harness = editor(&dir);
    assert!(harness.state().state.playback.story_mode);
    assert_eq!(harness.state().state.timeline.cut_rects.len(), 3, "one block per cut");
    let (a, b) = (cut_rect(&harness, 0), cut_rect(&harness, 1));
    assert!((a.right() - b.left()).abs() < 0.5 && b.width() > a.width(), "blocks abut, 2 s then 3 s");
    lookdev_tests::editor::assert_named(&harness);

    for t in [1.0, 2.5, 4.0, 5.5, 6.5] {
        let pos = ruler_pos(&harness, t);
        click_at(&mut harness, pos, 1);
        let state = &harness.state().state;
        let eye = state.camera().eye;
        let want = cli_camera_eye(&dir, state.playback.time_s);
        assert!((eye - want).length() < 1e-4, "at {t} s the editor shows {eye}, the command line {want}");
        let in_side_push = (2.0..5.0).contains(&state.playback.time_s);
        let exposure = state.look().tonemap.exposure_ev;
        assert_eq!(exposure, if in_side_push { 0.5 } else { 0.0 }, "at {t} s: the cut's look, no blend");
    }

    // Playing from just before the first cut runs into the second shot.
    {
        let state = &mut harness.state_mut().state;
        state.playback.time_s = 1.9;
        state.playback.looping = false;
        state.playback.playing = true;
    }
    for _ in 0..3 {
        harness.step();
    }
    let state = &harness.state().state;
    assert!(state.playback.time_s > 2.0 && state.playback.playing, "played on to {} s", state.playback.time_s);
    let want = cli_camera_eye(&dir, state.playback.time_s);
    assert!((state.camera().eye - want).length() < 1e-4, "playing shows the second cut's camera");
    assert_eq!(state.look().tonemap.exposure_ev, 0.5);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn double_click_edits_a_cut_in_place_drags_reorder_and_trim_each_one_undo_step_and_save_writes_them() {
    let dir = sequence_folder("seq-ui-edit");
    let mut harness = editor(&dir);
    let original = cut_order(&harness);

    // Double-click the second block: its shot's keys fill the rows, in sequence time.
    let pos = cut_rect(&harness, 1).center();
    click_at(&mut harness, pos, 2);
    assert_eq!(sequence(&harness).editing, 1);
    assert_eq!(harness.state().state.session.history().undo_name(), Some("Edit cut 2: story-side-push · warm-dusk"));
    let side_push = Shot::read(&dir.join(FILES[2])).unwrap().value;
    assert_eq!(harness.state().state.session.shot(), &side_push, "the rows show the side push");
    let first_key = KeyRef { track: TrackRef::Camera, index: 0 };
    let diamond = harness.state().state.timeline.key_rects.iter().find(|(k, _)| *k == first_key).unwrap().1.center();
    let at_cut = ruler_pos(&harness, 2.0 + side_push.camera.keys[0].time_s);
    assert!((diamond.x - at_cut.x).abs() < 0.5, "its first key sits at the cut, 2 s into the sequence");

    // An edit at a playhead inside the cut keys the side push at its own time (1 s).
    let pos = ruler_pos(&harness, 3.0);
    click_at(&mut harness, pos, 1);
    harness.state_mut().state.toggle_param_key("tonemap.exposure_ev");
    harness.state_mut().state.set_param("tonemap.exposure_ev", ParamValue::Float(1.25));
    let track = harness.state().state.session.shot().track("tonemap.exposure_ev").cloned().expect("keyed");
    assert_eq!(track.keys.iter().map(|k| k.time_s).collect::<Vec<_>>(), [1.0], "keyed at shot time 1 s");

    // Drag the first block past the others: it goes last, one undo step.
    let (from, to) = (cut_rect(&harness, 0).center(), cut_rect(&harness, 2).right_center() - Vec2::new(10.0, 0.0));
    drag(&mut harness, from, to);
    let order = cut_order(&harness);
    assert_eq!(order[2], original[0], "the first cut moved last: {order:?}");
    assert_eq!(sequence(&harness).editing, 0, "the edited cut (the side push) is first now");
    assert_eq!(harness.state().state.session.history().undo_name(), Some("Reorder cuts"));
    harness.state_mut().state.undo();
    assert_eq!(cut_order(&harness), original, "undo puts the cuts back");
    harness.state_mut().state.redo();
    harness.run();

    // Drag the last block's end (the dolly's 0..2 s) half a second right: out 2.5 s.
    let end = cut_rect(&harness, 2).right_center() - Vec2::new(2.0, 0.0);
    let px_per_s = harness.state().state.timeline.px_per_s;
    drag(&mut harness, end, end + Vec2::new(0.5 * px_per_s, 0.0));
    let out = sequence(&harness).sequence.cuts[2].out_s.unwrap();
    assert!((out - 2.5).abs() < 1.5 / 24.0, "trimmed to {out}");
    assert_eq!((out * 24.0).fract(), 0.0, "on a frame");
    assert_eq!(harness.state().state.session.history().undo_name(), Some("Trim cut 3"));
    harness.state_mut().state.undo();
    assert_eq!(sequence(&harness).sequence.cuts[2].out_s, Some(2.0), "the whole trim drag was one step");
    harness.state_mut().state.redo();

    // Save Sequence: the sequence and the edited shot are written, and read back as edited.
    assert!(harness.state().state.session.is_dirty());
    let app = harness.state_mut();
    app.files.save_sequence_to(&mut app.state, &dir.join(FILES[0])).unwrap();
    assert!(!harness.state().state.session.is_dirty(), "saved: nothing left unsaved");
    let reread = SequenceDoc::read(&dir.join(FILES[0])).unwrap().doc;
    let shown = sequence(&harness);
    assert_eq!(reread.sequence, shown.sequence, "the file holds the cut list the editor shows");
    for i in 0..shown.sequence.cuts.len() {
        assert_eq!(reread.cut_shot(i), shown.cut_shot(i), "cut {i}'s shot");
        assert_eq!(reread.cut_look(i), shown.cut_look(i), "cut {i}'s look");
    }
    let saved_shot = Shot::read(&dir.join(FILES[2])).unwrap().value;
    assert!(saved_shot.track("tonemap.exposure_ev").is_some(), "the side push was saved with its new key");
    let text = std::fs::read_to_string(dir.join(FILES[0])).unwrap();
    assert!(text.contains("shot: \"story-side-push.shot.ron\""), "paths stay relative:\n{text}");

    // Undo runs back through every sequence edit to the opened sequence.
    while harness.state().state.session.history().undo_name() != Some("Open sequence") {
        assert!(harness.state_mut().state.undo().is_some());
    }
    assert_eq!(cut_order(&harness), original);
    std::fs::remove_dir_all(&dir).ok();
}
