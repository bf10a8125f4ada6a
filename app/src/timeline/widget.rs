//! The timeline: a widget of our own (no timeline crate exists for egui 0.37).
//!
//! A toolbar (story mode, play/pause, frame and key stepping, loop, auto-key, K camera key,
//! interpolation of the selection, retime, looking through the shot camera) over a canvas:
//! a ruler in seconds and frames with the playhead, and one row per track (the camera
//! first, then each keyed parameter) with its keys as diamonds. On the canvas:
//! - click or drag on the ruler scrubs; the wheel zooms around the pointer, Shift+wheel or
//!   a middle-button drag pans; Home (or the toolbar's Fit) frames the whole shot, as the
//!   canvas does when it first shows a shot;
//! - click a diamond to select it (Shift adds), drag on empty rows to box-select, drag
//!   selected keys to move them in time, snapped to frames and, within 6 points, to the
//!   playhead and other keys;
//! - right-click a key for its interpolation and Delete.
//!
//! Keys: Space plays/pauses, ←/→ step a frame, ↑/↓ jump to the next/previous key, Delete
//! removes the selection, Ctrl+C/Ctrl+V copy and paste at the playhead, K keys the camera.
//! Every edit goes through the document's funnel (one undo step per drag). Below the rows
//! the curve view plots the selected parameter track over time with its keys (draggable in
//! time and value) and the tangents of its smooth keys.
//!
//! This file holds the playback tick, the shortcuts and the toolbar (the widget's state is
//! `timeline/view.rs`, which the editor state holds without depending on the widget);
//! `widget/canvas.rs` the ruler and the rows, `widget/curve_view.rs` the curve view and the
//! key inspector.

use egui::{Color32, Key, Modifiers, Pos2, Rect};

use super::curve::Interpolation;
use super::edit::{self, KeyRef};
use super::shot::Shot;
pub use super::view::{Drag, TimelineUi};
use crate::state::{EditorState, TimelineSpan};

mod canvas;
mod curve_view;
mod sequence_track;

use canvas::{canvas_ui, fit_if_asked};
use curve_view::{curve_view_ui, key_inspector_ui};
use sequence_track::sequence_track_ui;

/// A deferred edit of the shot, applied once the inspector has been drawn.
type ShotEdit = Box<dyn FnOnce(&mut Shot)>;

/// Width of the track-name column, points.
const NAMES_WIDTH: f32 = 170.0;
const RULER_HEIGHT: f32 = 26.0;
const ROW_HEIGHT: f32 = 22.0;
/// Half the size of a key diamond, points.
const DIAMOND: f32 = 5.5;
/// How close (points) a dragged key must come to the playhead or a key to snap to it.
const SNAP_POINTS: f32 = 6.0;
const PLAYHEAD_COLOR: Color32 = Color32::from_rgb(255, 90, 70);
const SELECTED_COLOR: Color32 = Color32::from_rgb(255, 200, 60);
/// The cut lines of a sequence.
const CUT_COLOR: Color32 = Color32::from_rgb(120, 200, 255);
/// The sequence track's height, points.
const SEQUENCE_TRACK_HEIGHT: f32 = 30.0;

/// The key nearest the pointer within a diamond's reach.
fn key_at(rects: &[(KeyRef, Rect)], pos: Pos2) -> Option<KeyRef> {
    rects
        .iter()
        .filter(|(_, r)| r.expand(2.0).contains(pos))
        .min_by(|a, b| a.1.center().distance(pos).total_cmp(&b.1.center().distance(pos)))
        .map(|(k, _)| k.clone())
}

/// The playhead snapped to the shot's frames and clamped into it.
fn snap_to_frame(t: f32, fps: f32, duration: f32) -> f32 {
    ((t * fps).round() / fps).clamp(0.0, duration)
}

/// Advance the playhead while playing; call once per frame.
pub fn tick(ctx: &egui::Context, state: &mut EditorState) {
    let now = ctx.input(|i| i.time);
    let span = state.span();
    let (duration, fps) = (span.duration_s, span.frame_rate);
    if !state.playback.advance(now, duration, fps) {
        return;
    }
    // While playing the viewport shows the shot camera.
    state.playback.through_shot_camera = true;
    state.sync_shown();
    ctx.request_repaint();
}

/// Set the playhead (sequence time when a sequence is open). Scrubbing (like playing) looks
/// through the shot camera again.
pub fn set_time(state: &mut EditorState, t: f32) {
    let duration = state.span().duration_s;
    state.playback.time_s = t.clamp(0.0, duration);
    state.playback.through_shot_camera = true;
    state.sync_shown();
}

/// The next (or previous) key time after (before) the playhead, over every track.
fn neighbour_key(state: &EditorState, forward: bool) -> Option<f32> {
    let shot = state.session.shot();
    let span = state.span();
    let t = state.playback.time_s;
    let eps = 0.25 / span.frame_rate.max(1.0);
    let times =
        edit::tracks(shot).into_iter().flat_map(|tr| edit::key_times(shot, &tr)).map(|k| k + span.shot_offset_s);
    if forward {
        times.filter(|k| *k > t + eps).min_by(f32::total_cmp)
    } else {
        times.filter(|k| *k < t - eps).max_by(f32::total_cmp)
    }
}

/// The keyboard: Space, arrows, Delete, copy/paste, K. Only when no text field has focus.
pub fn shortcuts(ctx: &egui::Context, state: &mut EditorState) {
    if ctx.text_edit_focused() {
        return;
    }
    let fps = state.span().frame_rate;
    let (space, left, right, up, down, delete, k) = ctx.input(|i| {
        (
            i.key_pressed(Key::Space),
            i.key_pressed(Key::ArrowLeft),
            i.key_pressed(Key::ArrowRight),
            i.key_pressed(Key::ArrowUp),
            i.key_pressed(Key::ArrowDown),
            i.key_pressed(Key::Delete) || i.key_pressed(Key::Backspace),
            i.key_pressed(Key::K) && i.modifiers.is_none(),
        )
    });
    let copy = ctx.input_mut(|i| i.consume_shortcut(&egui::KeyboardShortcut::new(Modifiers::COMMAND, Key::C)));
    let paste = ctx.input_mut(|i| i.consume_shortcut(&egui::KeyboardShortcut::new(Modifiers::COMMAND, Key::V)));
    if k {
        state.key_camera();
    }
    if !state.playback.story_mode {
        return;
    }
    if space {
        state.playback.playing = !state.playback.playing;
    }
    if left || right {
        state.playback.playing = false;
        let step = if right { 1.0 } else { -1.0 };
        let t = snap_to_frame(state.playback.time_s, fps, f32::MAX) + step / fps;
        set_time(state, t);
    }
    if (up || down)
        && let Some(t) = neighbour_key(state, up)
    {
        set_time(state, t);
    }
    if delete && !state.timeline.selection.is_empty() {
        let selection = std::mem::take(&mut state.timeline.selection);
        state.session.end_gesture();
        state.session.edit_shot("Delete keys", |shot| edit::delete_keys(shot, &selection));
        state.session.end_gesture();
        state.sync_shown();
    }
    if copy && !state.timeline.selection.is_empty() {
        state.timeline.clipboard = edit::copy_keys(state.session.shot(), &state.timeline.selection);
    }
    if paste && !state.timeline.clipboard.is_empty() {
        let (clips, t) = (state.timeline.clipboard.clone(), state.shot_time_s());
        let mut pasted = Vec::new();
        state.session.end_gesture();
        state.session.edit_shot("Paste keys", |shot| pasted = edit::paste_keys(shot, &clips, t));
        state.session.end_gesture();
        state.timeline.selection = pasted;
        state.sync_shown();
    }
}

/// The whole timeline panel: toolbar, canvas and curve view. Returns whether the picture
/// may have changed.
pub fn timeline_ui(ui: &mut egui::Ui, state: &mut EditorState) -> bool {
    let before = (state.session.revision(), state.playback.time_s, state.playback.story_mode);
    toolbar_ui(ui, state);
    if state.playback.story_mode {
        fit_if_asked(ui, state);
        sequence_track_ui(ui, state);
        canvas_ui(ui, state);
        ui.columns(2, |cols| {
            curve_view_ui(&mut cols[0], state);
            key_inspector_ui(&mut cols[1], state);
        });
    } else {
        ui.weak("Story mode is off: the viewport shows the free camera and the look. Turn it on to key the camera (K) and parameters over time.");
    }
    let after = (state.session.revision(), state.playback.time_s, state.playback.story_mode);
    if after != before {
        state.sync_shown();
    }
    after != before
}

/// The toolbar: the story-mode switch and, in story mode, the transport, the loop range,
/// keying, the selected keys' interpolation and retiming, and the shot's length and rate.
fn toolbar_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    ui.horizontal_wrapped(|ui| {
        let t = &mut state.playback;
        if ui
            .toggle_value(&mut t.story_mode, "Story mode")
            .on_hover_text("Show the shot at the playhead; edits of animated parameters write keys")
            .changed()
        {
            t.playing = false;
        }
        if !t.story_mode {
            return;
        }
        // One switch: story mode leaves game mode.
        state.game_mode = false;
        let shot = state.session.shot().clone();
        let span = state.span();
        transport_ui(ui, state, span);
        loop_range_ui(ui, state, span);
        keying_ui(ui, state);
        ui.separator();
        selection_ui(ui, state);
        ui.separator();
        shot_timing_ui(ui, state, &shot);
    });
}

/// To the start, previous key, play / pause, next key, and the playhead in seconds with its
/// frame.
fn transport_ui(ui: &mut egui::Ui, state: &mut EditorState, span: TimelineSpan) {
    let fps = span.frame_rate;
    if ui.button("|<").on_hover_text("To the start").clicked() {
        set_time(state, 0.0);
    }
    if ui.button("< key").on_hover_text("Previous key (Down)").clicked()
        && let Some(k) = neighbour_key(state, false)
    {
        set_time(state, k);
    }
    let play = if state.playback.playing { "Pause" } else { "Play" };
    if ui.button(play).on_hover_text("Play / pause (Space)").clicked() {
        state.playback.playing = !state.playback.playing;
    }
    if ui.button("key >").on_hover_text("Next key (Up)").clicked()
        && let Some(k) = neighbour_key(state, true)
    {
        set_time(state, k);
    }
    let mut time = state.playback.time_s;
    let frame = (time * fps).round() as u32;
    if ui
        .add(egui::DragValue::new(&mut time).range(0.0..=span.duration_s).speed(1.0 / fps).suffix(" s").max_decimals(3))
        .on_hover_text("The playhead, seconds (of the sequence when one is open; Left/Right step a frame)")
        .changed()
    {
        set_time(state, time);
    }
    let last_frame = (span.duration_s * fps).round() as u32;
    ui.weak(format!("frame {frame} / {last_frame}"));
    if ui
        .button("Fit")
        .on_hover_text("Zoom the timeline to the whole shot or sequence (Home over the timeline)")
        .clicked()
    {
        state.timeline.fit_pending = true;
    }
}

/// Loop on / off and the loop range: In and Out at the playhead, Clear range.
fn loop_range_ui(ui: &mut egui::Ui, state: &mut EditorState, span: TimelineSpan) {
    let (fps, duration_s) = (span.frame_rate, span.duration_s);
    let t = &mut state.playback;
    ui.checkbox(&mut t.looping, "Loop").on_hover_text("Play the shot (or the loop range) over and over");
    let now = t.time_s;
    if ui.small_button("In").on_hover_text("Start the loop range at the playhead").clicked() {
        let out = t.loop_range.map_or(duration_s, |r| r.1).max(now + 1.0 / fps);
        t.loop_range = Some((now, out.min(duration_s)));
    }
    if ui.small_button("Out").on_hover_text("End the loop range at the playhead").clicked() {
        let start = t.loop_range.map_or(0.0, |r| r.0).min(now - 1.0 / fps).max(0.0);
        t.loop_range = Some((start, now));
    }
    if t.loop_range.is_some() && ui.small_button("Clear range").on_hover_text("Loop the whole shot").clicked() {
        t.loop_range = None;
    }
}

/// Auto-key, Key camera, and whether to look through the shot's camera.
fn keying_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let t = &mut state.playback;
    ui.toggle_value(&mut t.auto_key, "Auto-key").on_hover_text("Record every edit as a key at the playhead");
    if ui.button("Key camera (K)").on_hover_text("Key the camera at the playhead").clicked() {
        state.key_camera();
    }
    let has_camera = !state.session.shot().camera.keys.is_empty();
    ui.add_enabled_ui(has_camera, |ui| {
        ui.checkbox(&mut state.playback.through_shot_camera, "Shot camera")
            .on_hover_text("Look through the shot's camera (off: the free camera)");
    });
}

/// The selected keys' interpolation, and retiming them by a factor around the playhead.
fn selection_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let selection = state.timeline.selection.clone();
    ui.add_enabled_ui(!selection.is_empty(), |ui| {
        let current = selection.first().and_then(|k| edit::key_interpolation(state.session.shot(), k));
        egui::ComboBox::new("timeline interpolation", "Interpolation")
            .selected_text(current.map(|i| i.label()).unwrap_or("-"))
            .show_ui(ui, |ui| {
                for interp in Interpolation::ALL {
                    if ui.selectable_label(current == Some(interp), interp.label()).clicked() {
                        state.session.end_gesture();
                        state
                            .session
                            .edit_shot("Key interpolation", |shot| edit::set_interpolation(shot, &selection, interp));
                        state.session.end_gesture();
                    }
                }
            })
            .response
            .on_hover_text("How the curve leaves the selected keys");
        ui.add(egui::DragValue::new(&mut state.timeline.retime_factor).range(0.05..=20.0).speed(0.01).prefix("× "))
            .on_hover_text("Retime factor: scales the selection's timing around the playhead");
        if ui.button("Retime").clicked() {
            let (pivot, factor) = (state.shot_time_s(), state.timeline.retime_factor);
            let mut moved = Vec::new();
            state.session.end_gesture();
            state.session.edit_shot("Retime keys", |shot| moved = edit::retime_keys(shot, &selection, pivot, factor));
            state.session.end_gesture();
            state.timeline.selection = moved;
        }
    });
}

/// The shot's length (never shorter than its last camera key) and frame rate.
fn shot_timing_ui(ui: &mut egui::Ui, state: &mut EditorState, shot: &Shot) {
    let mut duration = shot.duration_s;
    let mut rate = shot.frame_rate;
    let d = ui.add(egui::DragValue::new(&mut duration).range(0.5..=3600.0).speed(0.1).prefix("length ").suffix(" s"));
    let r = ui.add(egui::DragValue::new(&mut rate).range(1.0..=240.0).speed(0.5).suffix(" fps"));
    if d.changed() || r.changed() {
        state.session.edit_shot("Shot timing", |shot| {
            shot.duration_s = duration.max(shot.camera.keys.iter().map(|k| k.time_s).fold(0.5, f32::max));
            shot.frame_rate = rate;
        });
    }
}
