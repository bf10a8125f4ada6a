//! The timeline: a widget of our own (no timeline crate exists for egui 0.37).
//!
//! A toolbar (story mode, play/pause, frame and key stepping, loop, auto-key, K camera key,
//! interpolation of the selection, retime, looking through the shot camera) over a canvas:
//! a ruler in seconds and frames with the playhead, and one row per track (the camera
//! first, then each keyed parameter) with its keys as diamonds. On the canvas:
//! - click or drag on the ruler scrubs; the wheel zooms around the pointer, Shift+wheel or
//!   a middle-button drag pans;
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

use egui::{Color32, CursorIcon, Key, Modifiers, PointerButton, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2};
use egui_plot::{Line, Plot, PlotBounds, PlotPoint, PlotPoints, Points};

use super::curve::{self, Interpolation};
use super::edit::{self, Clip, KeyRef, TrackRef};
use crate::state::EditorState;

/// A deferred edit of the shot, applied once the inspector has been drawn.
type ShotEdit = Box<dyn FnOnce(&mut super::shot::Shot)>;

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

/// A drag in progress on the canvas.
#[derive(Clone, Debug, PartialEq)]
pub enum Drag {
    Scrub,
    Pan {
        start_s: f32,
    },
    Box {
        start: Pos2,
    },
    /// Selected keys, with their times when the drag began and the time grabbed.
    Keys {
        origin: Vec<(KeyRef, f32)>,
        grab_s: f32,
    },
}

/// The timeline's state; none of it is saved with the document.
#[derive(Clone, Debug, PartialEq)]
pub struct TimelineUi {
    /// Story mode: the viewport shows the shot at the playhead and edits write keys.
    pub story_mode: bool,
    /// The playhead, seconds.
    pub time_s: f32,
    pub playing: bool,
    pub looping: bool,
    /// The loop range (in, out), seconds; None: the whole shot.
    pub loop_range: Option<(f32, f32)>,
    /// Record every edit as a key at the playhead.
    pub auto_key: bool,
    /// Look through the shot's camera (else the free camera).
    pub through_shot_camera: bool,
    /// The time at the canvas's left edge, seconds.
    pub view_start_s: f32,
    /// Zoom: points per second.
    pub px_per_s: f32,
    pub selection: Vec<KeyRef>,
    pub drag: Option<Drag>,
    pub clipboard: Vec<Clip>,
    /// The retime factor the toolbar applies.
    pub retime_factor: f32,
    /// Where each diamond was drawn last frame (hit testing and tests).
    pub key_rects: Vec<(KeyRef, Rect)>,
    /// The canvas's ruler, last frame (tests scrub on it).
    pub ruler_rect: Option<Rect>,
    /// The shot as it was when a key drag began (the drag re-applies its offset to it).
    pub drag_origin_shot: Option<super::shot::Shot>,
    /// The curve view's key being dragged: its track and index.
    pub curve_drag: Option<(String, usize)>,
    last_tick: Option<f64>,
}

impl Default for TimelineUi {
    fn default() -> Self {
        TimelineUi {
            story_mode: false,
            time_s: 0.0,
            playing: false,
            looping: true,
            loop_range: None,
            auto_key: false,
            through_shot_camera: true,
            view_start_s: -0.25,
            px_per_s: 60.0,
            selection: Vec::new(),
            drag: None,
            clipboard: Vec::new(),
            retime_factor: 1.0,
            key_rects: Vec::new(),
            ruler_rect: None,
            drag_origin_shot: None,
            curve_drag: None,
            last_tick: None,
        }
    }
}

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
    let timeline = &mut state.timeline;
    if !timeline.playing {
        timeline.last_tick = None;
        return;
    }
    let shot = state.session.shot();
    let (duration, fps) = (shot.duration_s, shot.frame_rate);
    let dt = timeline.last_tick.map_or(0.0, |last| (now - last) as f32);
    timeline.last_tick = Some(now);
    let (start, end) = timeline.loop_range.filter(|_| timeline.looping).unwrap_or((0.0, duration));
    let mut t = timeline.time_s + dt.clamp(0.0, 0.5);
    if t > end || t < start {
        if timeline.looping {
            t = start + (t - start).rem_euclid((end - start).max(1.0 / fps));
        } else {
            t = duration.min(t);
            if t >= duration {
                timeline.playing = false;
            }
        }
    }
    timeline.time_s = t;
    // While playing the viewport shows the shot camera.
    timeline.through_shot_camera = true;
    state.sync_shown();
    ctx.request_repaint();
}

/// Set the playhead.
/// Set the playhead. Scrubbing (like playing) looks through the shot camera again.
pub fn set_time(state: &mut EditorState, t: f32) {
    let duration = state.session.shot().duration_s;
    state.timeline.time_s = t.clamp(0.0, duration);
    state.timeline.through_shot_camera = true;
    state.sync_shown();
}

/// The next (or previous) key time after (before) the playhead, over every track.
fn neighbour_key(state: &EditorState, forward: bool) -> Option<f32> {
    let shot = state.session.shot();
    let t = state.timeline.time_s;
    let eps = 0.25 / shot.frame_rate.max(1.0);
    let times = edit::tracks(shot).into_iter().flat_map(|tr| edit::key_times(shot, &tr));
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
    let fps = state.session.shot().frame_rate;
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
    if !state.timeline.story_mode {
        return;
    }
    if space {
        state.timeline.playing = !state.timeline.playing;
    }
    if left || right {
        state.timeline.playing = false;
        let step = if right { 1.0 } else { -1.0 };
        let t = snap_to_frame(state.timeline.time_s, fps, f32::MAX) + step / fps;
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
        let (clips, t) = (state.timeline.clipboard.clone(), state.timeline.time_s);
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
    let before = (state.session.revision(), state.timeline.time_s, state.timeline.story_mode);
    toolbar_ui(ui, state);
    if state.timeline.story_mode {
        canvas_ui(ui, state);
        ui.columns(2, |cols| {
            curve_view_ui(&mut cols[0], state);
            key_inspector_ui(&mut cols[1], state);
        });
    } else {
        ui.weak("Story mode is off: the viewport shows the free camera and the look. Turn it on to key the camera (K) and parameters over time.");
    }
    let after = (state.session.revision(), state.timeline.time_s, state.timeline.story_mode);
    if after != before {
        state.sync_shown();
    }
    after != before
}

fn toolbar_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    ui.horizontal_wrapped(|ui| {
        let t = &mut state.timeline;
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
        let fps = shot.frame_rate;
        if ui.button("|<").on_hover_text("To the start").clicked() {
            set_time(state, 0.0);
        }
        if ui.button("< key").on_hover_text("Previous key (Down)").clicked()
            && let Some(k) = neighbour_key(state, false)
        {
            set_time(state, k);
        }
        let play = if state.timeline.playing { "Pause" } else { "Play" };
        if ui.button(play).on_hover_text("Play / pause (Space)").clicked() {
            state.timeline.playing = !state.timeline.playing;
        }
        if ui.button("key >").on_hover_text("Next key (Up)").clicked()
            && let Some(k) = neighbour_key(state, true)
        {
            set_time(state, k);
        }
        let mut time = state.timeline.time_s;
        let frame = (time * fps).round() as u32;
        if ui
            .add(
                egui::DragValue::new(&mut time)
                    .range(0.0..=shot.duration_s)
                    .speed(1.0 / fps)
                    .suffix(" s")
                    .max_decimals(3),
            )
            .on_hover_text("The playhead, seconds (Left/Right step a frame)")
            .changed()
        {
            set_time(state, time);
        }
        ui.weak(format!("frame {frame} / {}", shot.frame_count().saturating_sub(1)));
        let t = &mut state.timeline;
        ui.checkbox(&mut t.looping, "Loop").on_hover_text("Play the shot (or the loop range) over and over");
        let now = t.time_s;
        if ui.small_button("In").on_hover_text("Start the loop range at the playhead").clicked() {
            let out = t.loop_range.map_or(shot.duration_s, |r| r.1).max(now + 1.0 / fps);
            t.loop_range = Some((now, out.min(shot.duration_s)));
        }
        if ui.small_button("Out").on_hover_text("End the loop range at the playhead").clicked() {
            let start = t.loop_range.map_or(0.0, |r| r.0).min(now - 1.0 / fps).max(0.0);
            t.loop_range = Some((start, now));
        }
        if t.loop_range.is_some() && ui.small_button("Clear range").on_hover_text("Loop the whole shot").clicked() {
            t.loop_range = None;
        }
        ui.toggle_value(&mut t.auto_key, "Auto-key").on_hover_text("Record every edit as a key at the playhead");
        if ui.button("Key camera (K)").on_hover_text("Key the camera at the playhead").clicked() {
            state.key_camera();
        }
        let has_camera = !state.session.shot().camera.keys.is_empty();
        ui.add_enabled_ui(has_camera, |ui| {
            ui.checkbox(&mut state.timeline.through_shot_camera, "Shot camera")
                .on_hover_text("Look through the shot's camera (off: the free camera)");
        });
        ui.separator();
        let selection = state.timeline.selection.clone();
        ui.add_enabled_ui(!selection.is_empty(), |ui| {
            let current = selection.first().and_then(|k| edit::key_interpolation(state.session.shot(), k));
            egui::ComboBox::new("timeline interpolation", "Interpolation")
                .selected_text(current.map(|i| i.label()).unwrap_or("-"))
                .show_ui(ui, |ui| {
                    for interp in Interpolation::ALL {
                        if ui.selectable_label(current == Some(interp), interp.label()).clicked() {
                            state.session.end_gesture();
                            state.session.edit_shot("Key interpolation", |shot| {
                                edit::set_interpolation(shot, &selection, interp)
                            });
                            state.session.end_gesture();
                        }
                    }
                })
                .response
                .on_hover_text("How the curve leaves the selected keys");
            ui.add(egui::DragValue::new(&mut state.timeline.retime_factor).range(0.05..=20.0).speed(0.01).prefix("× "))
                .on_hover_text("Retime factor: scales the selection's timing around the playhead");
            if ui.button("Retime").clicked() {
                let (pivot, factor) = (state.timeline.time_s, state.timeline.retime_factor);
                let mut moved = Vec::new();
                state.session.end_gesture();
                state
                    .session
                    .edit_shot("Retime keys", |shot| moved = edit::retime_keys(shot, &selection, pivot, factor));
                state.session.end_gesture();
                state.timeline.selection = moved;
            }
        });
        ui.separator();
        let mut duration = shot.duration_s;
        let mut rate = shot.frame_rate;
        let d =
            ui.add(egui::DragValue::new(&mut duration).range(0.5..=3600.0).speed(0.1).prefix("length ").suffix(" s"));
        let r = ui.add(egui::DragValue::new(&mut rate).range(1.0..=240.0).speed(0.5).suffix(" fps"));
        if d.changed() || r.changed() {
            state.session.edit_shot("Shot timing", |shot| {
                shot.duration_s = duration.max(shot.camera.keys.iter().map(|k| k.time_s).fold(0.5, f32::max));
                shot.frame_rate = rate;
            });
        }
    });
}

fn canvas_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let shot = state.session.shot().clone();
    let rows = edit::tracks(&shot);
    let height = RULER_HEIGHT + ROW_HEIGHT * rows.len().max(3) as f32 + 4.0;
    let (outer, response) = ui.allocate_exact_size(Vec2::new(ui.available_width(), height), Sense::click_and_drag());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Timeline"));
    let painter = ui.painter_at(outer);
    let names = Rect::from_min_size(outer.min, Vec2::new(NAMES_WIDTH, height));
    let area = Rect::from_min_max(Pos2::new(outer.left() + NAMES_WIDTH, outer.top()), outer.max);
    let ruler = Rect::from_min_size(area.min, Vec2::new(area.width(), RULER_HEIGHT));
    state.timeline.ruler_rect = Some(ruler);
    let tl = state.timeline.clone();
    let x_of = |t: f32| area.left() + (t - tl.view_start_s) * tl.px_per_s;
    let t_of = |x: f32| tl.view_start_s + (x - area.left()) / tl.px_per_s;
    let row_rect = |i: usize| {
        Rect::from_min_size(
            Pos2::new(area.left(), area.top() + RULER_HEIGHT + ROW_HEIGHT * i as f32),
            Vec2::new(area.width(), ROW_HEIGHT),
        )
    };
    let visuals = ui.visuals().clone();
    painter.rect_filled(outer, 2.0, visuals.extreme_bg_color);
    painter.rect_filled(ruler, 0.0, visuals.faint_bg_color);

    // The shot's extent, the ruler's ticks in seconds and frames.
    let (start_x, end_x) = (x_of(0.0), x_of(shot.duration_s));
    painter.rect_filled(
        Rect::from_min_max(
            Pos2::new(start_x.max(area.left()), area.top() + RULER_HEIGHT),
            Pos2::new(end_x.min(area.right()), area.bottom()),
        ),
        0.0,
        visuals.faint_bg_color,
    );
    let step_s = [0.1f32, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 60.0]
        .into_iter()
        .find(|s| s * tl.px_per_s >= 60.0)
        .unwrap_or(120.0);
    let frame_px = tl.px_per_s / shot.frame_rate;
    let first = (t_of(area.left()) / step_s).floor() as i64;
    let last = (t_of(area.right()) / step_s).ceil() as i64;
    let text_color = visuals.text_color();
    for i in first..=last {
        let t = i as f32 * step_s;
        let x = x_of(t);
        painter.line_segment(
            [Pos2::new(x, ruler.top() + 12.0), Pos2::new(x, area.bottom())],
            Stroke::new(1.0, visuals.weak_text_color().gamma_multiply(0.35)),
        );
        let frame = (t * shot.frame_rate).round() as i64;
        painter.text(
            Pos2::new(x + 3.0, ruler.top() + 2.0),
            egui::Align2::LEFT_TOP,
            format!("{t}s · {frame}"),
            egui::FontId::proportional(10.0),
            text_color,
        );
    }
    if frame_px >= 5.0 {
        let f0 = (t_of(area.left()) * shot.frame_rate).floor() as i64;
        let f1 = (t_of(area.right()) * shot.frame_rate).ceil() as i64;
        for f in f0..=f1 {
            let x = x_of(f as f32 / shot.frame_rate);
            painter.line_segment(
                [Pos2::new(x, ruler.bottom() - 5.0), Pos2::new(x, ruler.bottom())],
                Stroke::new(1.0, visuals.weak_text_color()),
            );
        }
    }

    // The loop range, as a band on the ruler.
    if let Some((a, b)) = tl.loop_range {
        let band = Rect::from_min_max(
            Pos2::new(x_of(a).max(area.left()), ruler.top()),
            Pos2::new(x_of(b).min(area.right()), ruler.bottom()),
        );
        painter.rect_filled(band, 0.0, Color32::from_rgb(90, 160, 255).gamma_multiply(0.35));
    }

    // Rows: names and diamonds.
    let mut rects = Vec::new();
    for (i, track) in rows.iter().enumerate() {
        let r = row_rect(i);
        let name_rect = Rect::from_min_size(Pos2::new(names.left(), r.top()), Vec2::new(NAMES_WIDTH, ROW_HEIGHT));
        painter.text(
            name_rect.left_center() + Vec2::new(6.0, 0.0),
            egui::Align2::LEFT_CENTER,
            track.label(),
            egui::FontId::proportional(12.0),
            text_color,
        );
        painter.line_segment(
            [r.left_bottom(), r.right_bottom()],
            Stroke::new(1.0, visuals.widgets.noninteractive.bg_stroke.color),
        );
        for (index, t) in edit::key_times(&shot, track).into_iter().enumerate() {
            let key = KeyRef { track: track.clone(), index };
            let c = Pos2::new(x_of(t), r.center().y);
            if c.x < area.left() - DIAMOND || c.x > area.right() + DIAMOND {
                continue;
            }
            let selected = tl.selection.contains(&key);
            let interp = edit::key_interpolation(&shot, &key).unwrap_or_default();
            let fill = if selected { SELECTED_COLOR } else { Color32::from_gray(210) };
            let d = DIAMOND;
            let points = match interp {
                // A square for a hold key, a diamond otherwise (as Blender draws them).
                Interpolation::Constant => {
                    vec![c + Vec2::new(-d, -d), c + Vec2::new(d, -d), c + Vec2::new(d, d), c + Vec2::new(-d, d)]
                }
                _ => vec![c + Vec2::new(0.0, -d), c + Vec2::new(d, 0.0), c + Vec2::new(0.0, d), c + Vec2::new(-d, 0.0)],
            };
            painter.add(egui::Shape::convex_polygon(points, fill, Stroke::new(1.0, Color32::BLACK)));
            rects.push((key, Rect::from_center_size(c, Vec2::splat(2.0 * d))));
        }
    }
    state.timeline.key_rects = rects.clone();

    // The playhead.
    let px = x_of(tl.time_s);
    painter.line_segment([Pos2::new(px, area.top()), Pos2::new(px, area.bottom())], Stroke::new(2.0, PLAYHEAD_COLOR));
    painter.rect_filled(
        Rect::from_center_size(Pos2::new(px, ruler.top() + 6.0), Vec2::new(10.0, 10.0)),
        2.0,
        PLAYHEAD_COLOR,
    );

    // Input.
    let fps = shot.frame_rate;
    let shift = ui.input(|i| i.modifiers.shift);
    if response.hovered() {
        let (scroll, pointer) = ui.input(|i| (i.smooth_scroll_delta, i.pointer.hover_pos()));
        if let Some(p) = pointer {
            if shift && (scroll.y != 0.0 || scroll.x != 0.0) {
                state.timeline.view_start_s -= (scroll.y + scroll.x) / tl.px_per_s;
            } else if scroll.y != 0.0 {
                let at = t_of(p.x);
                let zoom = (scroll.y * 0.004).exp();
                let px_per_s = (tl.px_per_s * zoom).clamp(4.0, 2000.0);
                state.timeline.px_per_s = px_per_s;
                state.timeline.view_start_s = at - (p.x - area.left()) / px_per_s;
            }
        }
    }
    let press = ui.input(|i| i.pointer.press_origin());
    if response.drag_started()
        && let Some(p) = press
    {
        let middle = ui.input(|i| i.pointer.button_down(PointerButton::Middle));
        state.timeline.drag = Some(if middle {
            Drag::Pan { start_s: tl.view_start_s }
        } else if ruler.contains(p) {
            Drag::Scrub
        } else if let Some(key) = key_at(&rects, p) {
            if !state.timeline.selection.contains(&key) {
                if !shift {
                    state.timeline.selection.clear();
                }
                state.timeline.selection.push(key);
            }
            let origin =
                state.timeline.selection.iter().filter_map(|k| Some((k.clone(), edit::key_time(&shot, k)?))).collect();
            state.session.end_gesture();
            Drag::Keys { origin, grab_s: t_of(p.x) }
        } else {
            if !shift {
                state.timeline.selection.clear();
            }
            Drag::Box { start: p }
        });
    }
    let pointer = response.interact_pointer_pos().or(ui.input(|i| i.pointer.hover_pos()));
    match (state.timeline.drag.clone(), pointer) {
        (Some(Drag::Scrub), Some(p)) if response.dragged() => {
            set_time(state, snap_to_frame(t_of(p.x), fps, shot.duration_s))
        }
        (Some(Drag::Pan { start_s }), Some(_)) if response.dragged() => {
            let total = response.total_drag_delta().unwrap_or_default();
            state.timeline.view_start_s = start_s - total.x / tl.px_per_s;
        }
        (Some(Drag::Box { start }), Some(p)) if response.dragged() => {
            let r = Rect::from_two_pos(start, p);
            painter.rect(
                r,
                0.0,
                SELECTED_COLOR.gamma_multiply(0.15),
                Stroke::new(1.0, SELECTED_COLOR),
                StrokeKind::Inside,
            );
        }
        (Some(Drag::Keys { origin, grab_s }), Some(p)) if response.dragged() => {
            let delta = t_of(p.x) - grab_s;
            // Snap the grabbed key: to the playhead or another key within reach, else to a frame.
            let moving: Vec<&KeyRef> = origin.iter().map(|(k, _)| k).collect();
            let others: Vec<f32> = rows
                .iter()
                .flat_map(|tr| {
                    edit::key_times(&shot, tr)
                        .into_iter()
                        .enumerate()
                        .map(move |(index, t)| (KeyRef { track: tr.clone(), index }, t))
                })
                .filter(|(k, _)| !moving.contains(&k))
                .map(|(_, t)| t)
                .chain(std::iter::once(tl.time_s))
                .collect();
            let anchor = origin.first().map(|(_, t)| *t).unwrap_or(0.0);
            let wanted = anchor + delta;
            let snapped = others
                .iter()
                .copied()
                .filter(|t| (t - wanted).abs() * tl.px_per_s <= SNAP_POINTS)
                .min_by(|a, b| (a - wanted).abs().total_cmp(&(b - wanted).abs()))
                .unwrap_or_else(|| snap_to_frame(wanted, fps, shot.duration_s));
            let delta = snapped - anchor;
            let moves: Vec<(KeyRef, f32)> = origin.iter().map(|(k, t)| (k.clone(), t + delta)).collect();
            // Apply to the shot as it was when the drag began (so keys never merge mid-drag).
            let mut moved = Vec::new();
            let start_shot = state.timeline.drag_origin_shot.get_or_insert_with(|| shot.clone()).clone();
            state.session.edit("Move keys", |doc| {
                doc.shot = start_shot;
                moved = edit::set_key_times(&mut doc.shot, &moves);
            });
            state.timeline.selection = moved;
            ui.ctx().set_cursor_icon(CursorIcon::ResizeHorizontal);
        }
        _ => {}
    }
    if response.drag_stopped() {
        if let (Some(Drag::Box { start }), Some(p)) = (state.timeline.drag.clone(), pointer) {
            let r = Rect::from_two_pos(start, p);
            for (k, kr) in &rects {
                if r.intersects(*kr) && !state.timeline.selection.contains(k) {
                    state.timeline.selection.push(k.clone());
                }
            }
        }
        state.timeline.drag = None;
        state.timeline.drag_origin_shot = None;
        state.session.end_gesture();
    }
    if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
    {
        if ruler.contains(p) {
            set_time(state, snap_to_frame(t_of(p.x), fps, shot.duration_s));
        } else if let Some(key) = key_at(&rects, p) {
            if !shift {
                state.timeline.selection.clear();
            }
            if !state.timeline.selection.contains(&key) {
                state.timeline.selection.push(key);
            }
        } else if !shift {
            state.timeline.selection.clear();
        }
    }
    if response.secondary_clicked()
        && let Some(p) = response.interact_pointer_pos()
        && let Some(key) = key_at(&rects, p)
        && !state.timeline.selection.contains(&key)
    {
        state.timeline.selection = vec![key];
    }
    let selection = state.timeline.selection.clone();
    response.context_menu(|ui| {
        if selection.is_empty() {
            ui.weak("Right-click a key");
            return;
        }
        ui.label(format!("{} key(s)", selection.len()));
        for interp in Interpolation::ALL {
            if ui.button(interp.label()).clicked() {
                state.session.end_gesture();
                state.session.edit_shot("Key interpolation", |shot| edit::set_interpolation(shot, &selection, interp));
                state.session.end_gesture();
                ui.close();
            }
        }
        ui.separator();
        if ui.button("Delete").clicked() {
            state.session.end_gesture();
            state.session.edit_shot("Delete keys", |shot| edit::delete_keys(shot, &selection));
            state.session.end_gesture();
            state.timeline.selection.clear();
            ui.close();
        }
    });
}

/// Colours of the curve view's tracks, in order.
const CURVE_COLORS: [Color32; 4] = [
    Color32::from_rgb(120, 190, 255),
    Color32::from_rgb(255, 160, 90),
    Color32::from_rgb(140, 230, 140),
    Color32::from_rgb(230, 130, 230),
];

/// The curve view: the selected parameter tracks (those with a selected key; else the first
/// track) over time, their keys (drag them in time and value) and the tangents of smooth
/// keys, one colour per track.
fn curve_view_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let shot = state.session.shot().clone();
    let mut paths: Vec<String> = state
        .timeline
        .selection
        .iter()
        .filter_map(|k| match &k.track {
            TrackRef::Param(p) => Some(p.clone()),
            TrackRef::Camera => None,
        })
        .collect();
    paths.sort();
    paths.dedup();
    if paths.is_empty()
        && let Some(first) = shot.tracks.first()
    {
        paths.push(first.path.clone());
    }
    let tracks: Vec<(String, Vec<curve::ScalarKey>, lookdev_renderer::settings::ParamDesc)> = paths
        .iter()
        .filter_map(|p| Some((p.clone(), shot.track(p)?.keys.clone(), *lookdev_renderer::LookSettings::param(p)?)))
        .take(CURVE_COLORS.len())
        .collect();
    if tracks.is_empty() {
        ui.weak("Key a parameter (its key button, or auto-key) to see its curve here.");
        return;
    }
    ui.horizontal_wrapped(|ui| {
        ui.label("Curves:");
        for (i, (path, _, param)) in tracks.iter().enumerate() {
            let unit = if param.unit.is_empty() { String::new() } else { format!(" ({})", param.unit) };
            ui.colored_label(CURVE_COLORS[i], format!("{path}{unit}"));
        }
    });
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for (_, keys, _) in &tracks {
        for k in keys {
            lo = lo.min(k.value);
            hi = hi.max(k.value);
        }
    }
    let pad = ((hi - lo) * 0.15).max(0.05 * hi.abs().max(1.0));
    let playhead = state.timeline.time_s;
    // Every key shown, as (track, key index, time, value).
    let points: Vec<(usize, usize, [f64; 2])> = tracks
        .iter()
        .enumerate()
        .flat_map(|(ti, (_, keys, _))| {
            keys.iter().enumerate().map(move |(ki, k)| (ti, ki, [f64::from(k.time_s), f64::from(k.value)]))
        })
        .collect();
    let response = Plot::new("timeline curves")
        .height(150.0)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_axis_label("s")
        .show(ui, |pui| {
            pui.set_plot_bounds(PlotBounds::from_min_max(
                [-0.1, f64::from(lo - pad)],
                [f64::from(shot.duration_s) + 0.1, f64::from(hi + pad)],
            ));
            for (ti, (path, keys, _)) in tracks.iter().enumerate() {
                let color = CURVE_COLORS[ti];
                let line: Vec<[f64; 2]> = (0..=240)
                    .map(|i| {
                        let t = shot.duration_s * i as f32 / 240.0;
                        [f64::from(t), f64::from(curve::sample_scalar(keys, t).unwrap_or_default())]
                    })
                    .collect();
                pui.line(Line::new(path.clone(), PlotPoints::from(line)).color(color).width(2.0));
                for (i, k) in keys.iter().enumerate().filter(|(_, k)| k.interpolation == Interpolation::Smooth) {
                    let (m_in, m_out) = curve::key_tangents(keys, i);
                    let h = f64::from(shot.duration_s) * 0.04;
                    let (t, v) = (f64::from(k.time_s), f64::from(k.value));
                    let tangent = vec![[t - h, v - h * f64::from(m_in)], [t, v], [t + h, v + h * f64::from(m_out)]];
                    pui.line(
                        Line::new(format!("{path} tangent {i}"), PlotPoints::from(tangent))
                            .color(Color32::from_gray(150))
                            .width(1.0),
                    );
                }
                let pts: Vec<[f64; 2]> = keys.iter().map(|k| [f64::from(k.time_s), f64::from(k.value)]).collect();
                pui.points(Points::new(format!("{path} keys"), PlotPoints::from(pts)).radius(5.0).color(color));
            }
            pui.vline(egui_plot::VLine::new("playhead", f64::from(playhead)).color(PLAYHEAD_COLOR));
        });
    let plot = response.response;
    let transform = response.transform;
    let screen = |k: &[f64; 2]| transform.position_from_point(&PlotPoint::new(k[0], k[1]));
    if plot.drag_started()
        && let Some(p) = ui.input(|i| i.pointer.press_origin())
    {
        let nearest = points
            .iter()
            .map(|(ti, ki, k)| ((*ti, *ki), screen(k).distance(p)))
            .filter(|(_, d)| *d <= 10.0)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        state.timeline.curve_drag = nearest.map(|((ti, ki), _)| (tracks[ti].0.clone(), ki));
        state.session.end_gesture();
    }
    if let Some((path, i)) = state.timeline.curve_drag.clone()
        && plot.dragged()
        && let Some(p) = plot.interact_pointer_pos()
        && let Some((_, _, param)) = tracks.iter().find(|(tp, _, _)| *tp == path)
    {
        let v = transform.value_from_position(p);
        let t = snap_to_frame(v.x as f32, shot.frame_rate, shot.duration_s);
        let value =
            param.clamp(&lookdev_renderer::settings::ParamValue::Float(v.y as f32)).as_f32().unwrap_or_default();
        state.session.edit("Move key", |doc| {
            if let Some(track) = doc.shot.tracks.iter_mut().find(|tr| tr.path == path)
                && let Some(k) = track.keys.get_mut(i)
            {
                k.time_s = t;
                k.value = value;
            }
            doc.shot.normalize();
        });
        state.sync_shown();
    }
    if plot.drag_stopped() {
        state.timeline.curve_drag = None;
        state.session.end_gesture();
    }
}

/// The selected key's fields: time, interpolation, and its value and tangents (a parameter
/// key) or position, field of view and roll (a camera key). Each edit is one undo step.
fn key_inspector_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    ui.strong("Key");
    let [key] = state.timeline.selection.as_slice() else {
        ui.weak(if state.timeline.selection.is_empty() {
            "Select a key to edit it here."
        } else {
            "Several keys are selected."
        });
        return;
    };
    let key = key.clone();
    let shot = state.session.shot().clone();
    let Some(mut time) = edit::key_time(&shot, &key) else { return };
    ui.label(key.track.label());
    let mut edited: Option<ShotEdit> = None;
    let mut new_time = None;
    egui::Grid::new("timeline key inspector").num_columns(2).show(ui, |ui| {
        ui.label("Time");
        if ui
            .add(egui::DragValue::new(&mut time).range(0.0..=shot.duration_s).speed(1.0 / shot.frame_rate).suffix(" s"))
            .changed()
        {
            new_time = Some(snap_to_frame(time, shot.frame_rate, shot.duration_s));
        }
        ui.end_row();
        match &key.track {
            TrackRef::Param(path) => {
                let Some(k) = shot.track(path).and_then(|t| t.keys.get(key.index)).copied() else { return };
                let param = lookdev_renderer::LookSettings::param(path);
                ui.label("Value");
                let mut v = k.value;
                let (lo, hi) = match param.map(|p| p.kind) {
                    Some(lookdev_renderer::settings::ParamKind::Float { min, max, .. }) => (min, max),
                    _ => (f32::MIN, f32::MAX),
                };
                let unit = param.map(|p| p.unit).unwrap_or("");
                if ui
                    .add(
                        egui::DragValue::new(&mut v)
                            .range(lo..=hi)
                            .speed(((hi - lo) / 1000.0).min(0.05))
                            .suffix(format!(" {unit}")),
                    )
                    .changed()
                {
                    let (path, index) = (path.clone(), key.index);
                    edited = Some(Box::new(move |s| {
                        if let Some(k) =
                            s.tracks.iter_mut().find(|t| t.path == path).and_then(|t| t.keys.get_mut(index))
                        {
                            k.value = v;
                        }
                    }));
                }
                ui.end_row();
                ui.label("Tangents");
                let mut explicit = k.tangents.is_some();
                let (mut m_in, mut m_out) = k.tangents.unwrap_or_else(|| {
                    curve::key_tangents(&shot.track(path).map(|t| t.keys.clone()).unwrap_or_default(), key.index)
                });
                ui.horizontal(|ui| {
                    let c = ui
                        .checkbox(&mut explicit, "explicit")
                        .on_hover_text("Off: automatic, clamped so the curve never overshoots its keys");
                    let a = ui.add_enabled(explicit, egui::DragValue::new(&mut m_in).speed(0.01).prefix("in "));
                    let b = ui.add_enabled(explicit, egui::DragValue::new(&mut m_out).speed(0.01).prefix("out "));
                    if c.changed() || a.changed() || b.changed() {
                        let (path, index) = (path.clone(), key.index);
                        let tangents = explicit.then_some((m_in, m_out));
                        edited = Some(Box::new(move |s| {
                            if let Some(k) =
                                s.tracks.iter_mut().find(|t| t.path == path).and_then(|t| t.keys.get_mut(index))
                            {
                                k.tangents = tangents;
                            }
                        }));
                    }
                });
                ui.end_row();
            }
            TrackRef::Camera => {
                let Some(k) = shot.camera.keys.get(key.index).copied() else { return };
                let index = key.index;
                ui.label("Position (m)");
                let mut p = k.position;
                ui.horizontal(|ui| {
                    let mut changed = false;
                    for (c, name) in p.iter_mut().zip(["x ", "y ", "z "]) {
                        changed |= ui.add(egui::DragValue::new(c).speed(0.01).prefix(name)).changed();
                    }
                    if changed {
                        edited = Some(Box::new(move |s| {
                            if let Some(k) = s.camera.keys.get_mut(index) {
                                k.position = p;
                            }
                        }));
                    }
                });
                ui.end_row();
                ui.label("Field of view");
                let mut fov = k.fov_y_deg;
                if ui.add(egui::DragValue::new(&mut fov).range(1.0..=170.0).speed(0.1).suffix("°")).changed() {
                    edited = Some(Box::new(move |s| {
                        if let Some(k) = s.camera.keys.get_mut(index) {
                            k.fov_y_deg = fov;
                        }
                    }));
                }
                ui.end_row();
                ui.label("Roll");
                let mut roll = super::shot::roll_deg(k.quat());
                if ui
                    .add(egui::DragValue::new(&mut roll).range(-180.0..=180.0).speed(0.2).suffix("°"))
                    .on_hover_text("Rotation around the view axis; 0 keeps the horizon level")
                    .changed()
                {
                    edited = Some(Box::new(move |s| {
                        if let Some(k) = s.camera.keys.get_mut(index) {
                            k.orientation = super::shot::with_roll(k.quat(), roll).to_array();
                        }
                    }));
                }
                ui.end_row();
            }
        }
        ui.label("");
        let current = edit::key_interpolation(&shot, &key).unwrap_or_default();
        egui::ComboBox::new("inspector interpolation", "Interpolation").selected_text(current.label()).show_ui(
            ui,
            |ui| {
                for interp in Interpolation::ALL {
                    if ui.selectable_label(current == interp, interp.label()).clicked() {
                        let k = key.clone();
                        edited = Some(Box::new(move |s| edit::set_interpolation(s, &[k], interp)));
                    }
                }
            },
        );
        ui.end_row();
    });
    if let Some(t) = new_time {
        let mut moved = Vec::new();
        state.session.edit_shot("Edit key", |s| moved = edit::set_key_times(s, &[(key.clone(), t)]));
        state.timeline.selection = moved;
    }
    if let Some(change) = edited {
        state.session.edit_shot("Edit key", change);
    }
    state.sync_shown();
}
