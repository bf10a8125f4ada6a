//! The timeline's canvas: the ruler with the playhead and one row of key diamonds per
//! track, with scrubbing, zoom and pan, selection (click, Shift, box) and key drags snapped
//! to frames, the playhead and other keys.
//!
//! [`canvas_ui`] paints, then handles the pointer: [`paint_ruler`], [`paint_rows`] (which
//! returns where each diamond went, for hit testing), [`paint_playhead`], then
//! [`zoom_and_pan`], [`start_drag`], [`continue_drag`] (with the pure [`snap_key_time`]),
//! [`finish_drag`], clicks and the keys' context menu.

use egui::{Color32, CursorIcon, PointerButton, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2};

use super::{
    CUT_COLOR, DIAMOND, Drag, NAMES_WIDTH, PLAYHEAD_COLOR, ROW_HEIGHT, RULER_HEIGHT, SELECTED_COLOR, SNAP_POINTS,
    TimelineUi, key_at, set_time, snap_to_frame,
};
use crate::state::{EditorState, TimelineSpan};
use crate::timeline::curve::Interpolation;
use crate::timeline::edit::{self, KeyRef, TrackRef};
use crate::timeline::shot::Shot;

/// Where the canvas lies this frame and how time maps to x.
#[derive(Clone, Copy)]
struct Canvas {
    /// The whole widget, track names included.
    outer: Rect,
    /// The track-name column.
    names: Rect,
    /// The keys' area, right of the names, ruler included.
    area: Rect,
    ruler: Rect,
    /// The time at the area's left edge, seconds.
    view_start_s: f32,
    /// Points per second.
    px_per_s: f32,
    /// The timeline's time (the sequence's, with one open) minus this is the edited shot's.
    shot_offset_s: f32,
}

impl Canvas {
    fn x_of(&self, t: f32) -> f32 {
        self.area.left() + (t - self.view_start_s) * self.px_per_s
    }

    fn t_of(&self, x: f32) -> f32 {
        self.view_start_s + (x - self.area.left()) / self.px_per_s
    }

    /// Where a key at shot time `t` is drawn.
    fn key_x(&self, t: f32) -> f32 {
        self.x_of(t + self.shot_offset_s)
    }

    /// The shot time at `x`.
    fn key_t(&self, x: f32) -> f32 {
        self.t_of(x) - self.shot_offset_s
    }

    /// Track row `i`, below the ruler.
    fn row_rect(&self, i: usize) -> Rect {
        Rect::from_min_size(
            Pos2::new(self.area.left(), self.area.top() + RULER_HEIGHT + ROW_HEIGHT * i as f32),
            Vec2::new(self.area.width(), ROW_HEIGHT),
        )
    }
}

/// Zoom to the whole shot (or sequence) when asked (`fit_pending`), before the sequence
/// track and the canvas draw with the view.
pub(super) fn fit_if_asked(ui: &egui::Ui, state: &mut EditorState) {
    if state.timeline.fit_pending {
        let width = ui.available_width() - NAMES_WIDTH;
        (state.timeline.view_start_s, state.timeline.px_per_s) = fit_view(state.span().duration_s, width);
        state.timeline.fit_pending = false;
    }
}

pub(super) fn canvas_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let shot = state.session.shot().clone();
    let span = state.span();
    let rows = edit::tracks(&shot);
    let height = RULER_HEIGHT + ROW_HEIGHT * rows.len().max(3) as f32 + 4.0;
    let (outer, response) = ui.allocate_exact_size(Vec2::new(ui.available_width(), height), Sense::click_and_drag());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Timeline"));
    let painter = ui.painter_at(outer);
    let area = Rect::from_min_max(Pos2::new(outer.left() + NAMES_WIDTH, outer.top()), outer.max);
    let tl = &state.timeline;
    let canvas = Canvas {
        outer,
        names: Rect::from_min_size(outer.min, Vec2::new(NAMES_WIDTH, height)),
        area,
        ruler: Rect::from_min_size(area.min, Vec2::new(area.width(), RULER_HEIGHT)),
        view_start_s: tl.view_start_s,
        px_per_s: tl.px_per_s,
        shot_offset_s: span.shot_offset_s,
    };
    let visuals = ui.visuals().clone();
    paint_ruler(&painter, &canvas, &visuals, span, state.playback.loop_range);
    paint_cuts(&painter, &canvas, state);
    let rects = paint_rows(&painter, &canvas, &visuals, &shot, &rows, &tl.selection);
    paint_playhead(&painter, &canvas, state.playback.time_s);
    state.timeline.ruler_rect = Some(canvas.ruler);
    state.timeline.key_rects = rects.clone();

    zoom_and_pan(&response, &canvas, &mut state.timeline);
    start_drag(&response, &canvas, &rects, &shot, state);
    let pointer = response.interact_pointer_pos().or(ui.input(|i| i.pointer.hover_pos()));
    if response.dragged()
        && let Some(p) = pointer
    {
        continue_drag(&response, &painter, &canvas, (&shot, span), &rows, p, state);
    }
    if response.drag_stopped() {
        finish_drag(pointer, &rects, state);
    }
    click(&response, &canvas, &rects, span, state);
    key_menu(&response, state);
}

/// The canvas's background, the shot's extent, the ruler's ticks in seconds and frames, and
/// the loop range as a band on the ruler.
fn paint_ruler(
    painter: &egui::Painter,
    canvas: &Canvas,
    visuals: &egui::Visuals,
    span: TimelineSpan,
    loop_range: Option<(f32, f32)>,
) {
    let (area, ruler) = (canvas.area, canvas.ruler);
    let fps = span.frame_rate;
    painter.rect_filled(canvas.outer, 2.0, visuals.extreme_bg_color);
    painter.rect_filled(ruler, 0.0, visuals.faint_bg_color);
    let (start_x, end_x) = (canvas.x_of(0.0), canvas.x_of(span.duration_s));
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
        .find(|s| s * canvas.px_per_s >= 60.0)
        .unwrap_or(120.0);
    let frame_px = canvas.px_per_s / fps;
    let first = (canvas.t_of(area.left()) / step_s).floor() as i64;
    let last = (canvas.t_of(area.right()) / step_s).ceil() as i64;
    for i in first..=last {
        let t = i as f32 * step_s;
        let x = canvas.x_of(t);
        painter.line_segment(
            [Pos2::new(x, ruler.top() + 12.0), Pos2::new(x, area.bottom())],
            Stroke::new(1.0, visuals.weak_text_color().gamma_multiply(0.35)),
        );
        let frame = (t * fps).round() as i64;
        painter.text(
            Pos2::new(x + 3.0, ruler.top() + 2.0),
            egui::Align2::LEFT_TOP,
            format!("{t}s · {frame}"),
            egui::FontId::proportional(10.0),
            visuals.text_color(),
        );
    }
    if frame_px >= 5.0 {
        let f0 = (canvas.t_of(area.left()) * fps).floor() as i64;
        let f1 = (canvas.t_of(area.right()) * fps).ceil() as i64;
        for f in f0..=f1 {
            let x = canvas.x_of(f as f32 / fps);
            painter.line_segment(
                [Pos2::new(x, ruler.bottom() - 5.0), Pos2::new(x, ruler.bottom())],
                Stroke::new(1.0, visuals.weak_text_color()),
            );
        }
    }
    if let Some((a, b)) = loop_range {
        let band = Rect::from_min_max(
            Pos2::new(canvas.x_of(a).max(area.left()), ruler.top()),
            Pos2::new(canvas.x_of(b).min(area.right()), ruler.bottom()),
        );
        painter.rect_filled(band, 0.0, Color32::from_rgb(90, 160, 255).gamma_multiply(0.35));
    }
}

/// Each track's name and its keys: a square for a hold key, a diamond otherwise (as
/// Blender draws them), the selected ones highlighted. Returns where each visible key was
/// drawn.
fn paint_rows(
    painter: &egui::Painter,
    canvas: &Canvas,
    visuals: &egui::Visuals,
    shot: &Shot,
    rows: &[TrackRef],
    selection: &[KeyRef],
) -> Vec<(KeyRef, Rect)> {
    let area = canvas.area;
    let mut rects = Vec::new();
    for (i, track) in rows.iter().enumerate() {
        let r = canvas.row_rect(i);
        let name_rect =
            Rect::from_min_size(Pos2::new(canvas.names.left(), r.top()), Vec2::new(NAMES_WIDTH, ROW_HEIGHT));
        painter.text(
            name_rect.left_center() + Vec2::new(6.0, 0.0),
            egui::Align2::LEFT_CENTER,
            track.label(),
            egui::FontId::proportional(12.0),
            visuals.text_color(),
        );
        painter.line_segment(
            [r.left_bottom(), r.right_bottom()],
            Stroke::new(1.0, visuals.widgets.noninteractive.bg_stroke.color),
        );
        for (index, t) in edit::key_times(shot, track).into_iter().enumerate() {
            let key = KeyRef { track: track.clone(), index };
            let c = Pos2::new(canvas.key_x(t), r.center().y);
            if c.x < area.left() - DIAMOND || c.x > area.right() + DIAMOND {
                continue;
            }
            let selected = selection.contains(&key);
            let interp = edit::key_interpolation(shot, &key).unwrap_or_default();
            let fill = if selected { SELECTED_COLOR } else { Color32::from_gray(210) };
            let d = DIAMOND;
            let points = match interp {
                Interpolation::Constant => {
                    vec![c + Vec2::new(-d, -d), c + Vec2::new(d, -d), c + Vec2::new(d, d), c + Vec2::new(-d, d)]
                }
                _ => vec![c + Vec2::new(0.0, -d), c + Vec2::new(d, 0.0), c + Vec2::new(0.0, d), c + Vec2::new(-d, 0.0)],
            };
            painter.add(egui::Shape::convex_polygon(points, fill, Stroke::new(1.0, Color32::BLACK)));
            rects.push((key, Rect::from_center_size(c, Vec2::splat(2.0 * d))));
        }
    }
    rects
}

/// With a sequence open: a cut line at every cut, and the edited cut's span lit on the rows
/// (its keys outside it are not seen in the sequence).
fn paint_cuts(painter: &egui::Painter, canvas: &Canvas, state: &EditorState) {
    let Some(sequence) = &state.session.document().sequence else { return };
    let rows = Rect::from_min_max(Pos2::new(canvas.area.left(), canvas.ruler.bottom()), canvas.area.max);
    let spans = sequence.cut_spans_s();
    let (start, length) = spans[sequence.editing];
    let (a, b) = (canvas.x_of(start).max(rows.left()), canvas.x_of(start + length).min(rows.right()));
    if b > a {
        let lit = Rect::from_min_max(Pos2::new(a, rows.top()), Pos2::new(b, rows.bottom()));
        painter.rect_filled(lit, 0.0, Color32::from_rgba_unmultiplied(120, 200, 255, 22));
    }
    for (start, length) in spans {
        for x in [canvas.x_of(start), canvas.x_of(start + length)] {
            if x >= rows.left() && x <= rows.right() {
                let line = [Pos2::new(x, canvas.area.top()), Pos2::new(x, rows.bottom())];
                painter.line_segment(line, Stroke::new(1.5, CUT_COLOR));
            }
        }
    }
}

/// The playhead: a line over the rows with a handle on the ruler.
fn paint_playhead(painter: &egui::Painter, canvas: &Canvas, time_s: f32) {
    let px = canvas.x_of(time_s);
    let (area, ruler) = (canvas.area, canvas.ruler);
    painter.line_segment([Pos2::new(px, area.top()), Pos2::new(px, area.bottom())], Stroke::new(2.0, PLAYHEAD_COLOR));
    painter.rect_filled(
        Rect::from_center_size(Pos2::new(px, ruler.top() + 6.0), Vec2::new(10.0, 10.0)),
        2.0,
        PLAYHEAD_COLOR,
    );
}

/// The view that shows a shot of `duration_s` across `width` points, with a margin of 4 %
/// of the shot on either side: (time at the left edge, points per second).
fn fit_view(duration_s: f32, width: f32) -> (f32, f32) {
    let margin_s = duration_s.max(0.1) * 0.04;
    let px_per_s = (width / (duration_s.max(0.1) + 2.0 * margin_s)).clamp(4.0, 2000.0);
    (-margin_s, px_per_s)
}

/// The wheel zooms around the pointer; Shift+wheel pans; Home asks for the whole shot.
fn zoom_and_pan(response: &egui::Response, canvas: &Canvas, timeline: &mut TimelineUi) {
    if !response.hovered() {
        return;
    }
    // Taken from the input, so the viewport's Home (frame the scene) does not see it too.
    if response.ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Home)) {
        timeline.fit_pending = true;
    }
    let (scroll, pointer, shift) =
        response.ctx.input(|i| (i.smooth_scroll_delta, i.pointer.hover_pos(), i.modifiers.shift));
    let Some(p) = pointer else { return };
    if shift && (scroll.y != 0.0 || scroll.x != 0.0) {
        timeline.view_start_s -= (scroll.y + scroll.x) / canvas.px_per_s;
    } else if scroll.y != 0.0 {
        let at = canvas.t_of(p.x);
        let zoom = (scroll.y * 0.004).exp();
        let px_per_s = (canvas.px_per_s * zoom).clamp(4.0, 2000.0);
        timeline.px_per_s = px_per_s;
        timeline.view_start_s = at - (p.x - canvas.area.left()) / px_per_s;
    }
}

/// What a drag that starts here does: the middle button pans; on the ruler it scrubs; on a
/// key it moves the selection (the key joins it, or replaces it without Shift); elsewhere it
/// draws a selection box.
fn start_drag(
    response: &egui::Response,
    canvas: &Canvas,
    rects: &[(KeyRef, Rect)],
    shot: &Shot,
    state: &mut EditorState,
) {
    let press = response.ctx.input(|i| i.pointer.press_origin());
    let (true, Some(p)) = (response.drag_started(), press) else { return };
    let (middle, shift) = response.ctx.input(|i| (i.pointer.button_down(PointerButton::Middle), i.modifiers.shift));
    state.timeline.drag = Some(if middle {
        Drag::Pan { start_s: canvas.view_start_s }
    } else if canvas.ruler.contains(p) {
        Drag::Scrub
    } else if let Some(key) = key_at(rects, p) {
        if !state.timeline.selection.contains(&key) {
            if !shift {
                state.timeline.selection.clear();
            }
            state.timeline.selection.push(key);
        }
        let origin =
            state.timeline.selection.iter().filter_map(|k| Some((k.clone(), edit::key_time(shot, k)?))).collect();
        state.session.end_gesture();
        Drag::Keys { origin, grab_s: canvas.key_t(p.x) }
    } else {
        if !shift {
            state.timeline.selection.clear();
        }
        Drag::Box { start: p }
    });
}

/// The drag in progress, with the pointer at `p`, over the shot and its tracks as this frame
/// began.
fn continue_drag(
    response: &egui::Response,
    painter: &egui::Painter,
    canvas: &Canvas,
    (shot, span): (&Shot, TimelineSpan),
    rows: &[TrackRef],
    p: Pos2,
    state: &mut EditorState,
) {
    let fps = shot.frame_rate;
    match state.timeline.drag.clone() {
        Some(Drag::Scrub) => set_time(state, snap_to_frame(canvas.t_of(p.x), span.frame_rate, span.duration_s)),
        Some(Drag::Pan { start_s }) => {
            let total = response.total_drag_delta().unwrap_or_default();
            state.timeline.view_start_s = start_s - total.x / canvas.px_per_s;
        }
        Some(Drag::Box { start }) => {
            let r = Rect::from_two_pos(start, p);
            painter.rect(
                r,
                0.0,
                SELECTED_COLOR.gamma_multiply(0.15),
                Stroke::new(1.0, SELECTED_COLOR),
                StrokeKind::Inside,
            );
        }
        Some(Drag::Keys { origin, grab_s }) => {
            let moving: Vec<&KeyRef> = origin.iter().map(|(k, _)| k).collect();
            let others: Vec<f32> = rows
                .iter()
                .flat_map(|tr| {
                    edit::key_times(shot, tr)
                        .into_iter()
                        .enumerate()
                        .map(move |(index, t)| (KeyRef { track: tr.clone(), index }, t))
                })
                .filter(|(k, _)| !moving.contains(&k))
                .map(|(_, t)| t)
                .chain(std::iter::once(state.shot_time_s()))
                .collect();
            let anchor = origin.first().map(|(_, t)| *t).unwrap_or(0.0);
            let wanted = anchor + canvas.key_t(p.x) - grab_s;
            let delta = snap_key_time(wanted, &others, canvas.px_per_s, fps, shot.duration_s) - anchor;
            let moves: Vec<(KeyRef, f32)> = origin.iter().map(|(k, t)| (k.clone(), t + delta)).collect();
            // Apply to the shot as it was when the drag began (so keys never merge mid-drag).
            let mut moved = Vec::new();
            let start_shot = state.timeline.drag_origin_shot.get_or_insert_with(|| shot.clone()).clone();
            state.session.edit("Move keys", |doc| {
                doc.shot = start_shot;
                moved = edit::set_key_times(&mut doc.shot, &moves);
            });
            state.timeline.selection = moved;
            response.ctx.set_cursor_icon(CursorIcon::ResizeHorizontal);
        }
        None => {}
    }
}

/// Where a dragged key wanted at `wanted_s` lands: on the nearest of `others` (the other
/// keys and the playhead) within [`SNAP_POINTS`] at `px_per_s`, else on the nearest frame of
/// the shot.
fn snap_key_time(wanted_s: f32, others: &[f32], px_per_s: f32, fps: f32, duration_s: f32) -> f32 {
    others
        .iter()
        .copied()
        .filter(|t| (t - wanted_s).abs() * px_per_s <= SNAP_POINTS)
        .min_by(|a, b| (a - wanted_s).abs().total_cmp(&(b - wanted_s).abs()))
        .unwrap_or_else(|| snap_to_frame(wanted_s, fps, duration_s))
}

/// The end of a drag: a selection box adds the keys it touches; the drag's edits become one
/// undo step.
fn finish_drag(pointer: Option<Pos2>, rects: &[(KeyRef, Rect)], state: &mut EditorState) {
    if let (Some(Drag::Box { start }), Some(p)) = (state.timeline.drag.clone(), pointer) {
        let r = Rect::from_two_pos(start, p);
        for (k, kr) in rects {
            if r.intersects(*kr) && !state.timeline.selection.contains(k) {
                state.timeline.selection.push(k.clone());
            }
        }
    }
    state.timeline.drag = None;
    state.timeline.drag_origin_shot = None;
    state.session.end_gesture();
}

/// A click on the ruler moves the playhead; on a key it selects it (Shift adds); elsewhere
/// it clears the selection (unless Shift). A right-click on an unselected key selects it
/// alone, for its context menu.
fn click(
    response: &egui::Response,
    canvas: &Canvas,
    rects: &[(KeyRef, Rect)],
    span: TimelineSpan,
    state: &mut EditorState,
) {
    let shift = response.ctx.input(|i| i.modifiers.shift);
    if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
    {
        if canvas.ruler.contains(p) {
            set_time(state, snap_to_frame(canvas.t_of(p.x), span.frame_rate, span.duration_s));
        } else if let Some(key) = key_at(rects, p) {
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
        && let Some(key) = key_at(rects, p)
        && !state.timeline.selection.contains(&key)
    {
        state.timeline.selection = vec![key];
    }
}

/// The selected keys' context menu: their interpolation, and Delete.
fn key_menu(response: &egui::Response, state: &mut EditorState) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_view_shows_the_whole_shot_with_a_margin() {
        let (start, px_per_s) = fit_view(6.0, 1080.0);
        assert!((start + 0.24).abs() < 1e-6, "{start}");
        assert!((px_per_s - 1080.0 / 6.48).abs() < 1e-3, "{px_per_s}");
        // The shot's end lands inside the canvas, one margin from its right edge.
        let end_x = (6.0 - start) * px_per_s;
        assert!((end_x - (1080.0 - 0.24 * px_per_s)).abs() < 1e-2, "{end_x}");
        // An hour-long shot keeps the widest zoom-out; a tiny canvas never zooms past it.
        assert_eq!(fit_view(3600.0, 500.0).1, 4.0);
        assert_eq!(fit_view(0.5, 100_000.0).1, 2000.0);
    }

    #[test]
    fn a_dragged_key_snaps_to_a_near_key_or_the_playhead_else_to_a_frame() {
        // At 60 points per second SNAP_POINTS (6) reach 0.1 s.
        let others = [1.0, 2.0];
        assert_eq!(snap_key_time(1.05, &others, 60.0, 24.0, 10.0), 1.0, "within reach of the key at 1 s");
        assert_eq!(snap_key_time(1.96, &others, 60.0, 24.0, 10.0), 2.0);
        assert_eq!(snap_key_time(1.53, &others, 60.0, 24.0, 10.0), 37.0 / 24.0, "out of reach: frame 36.72 -> 37");
        assert_eq!(snap_key_time(-3.0, &others, 60.0, 24.0, 10.0), 0.0, "clamped into the shot");
        assert_eq!(snap_key_time(1.3, &others, 6.0, 24.0, 10.0), 1.0, "zoomed out, a key 0.3 s away is in reach");
    }
}
