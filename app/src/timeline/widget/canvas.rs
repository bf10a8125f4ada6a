//! The timeline's canvas: the ruler with the playhead and one row of key diamonds per
//! track, with scrubbing, zoom and pan, selection (click, Shift, box) and key drags snapped
//! to frames, the playhead and other keys.

use egui::{Color32, CursorIcon, PointerButton, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2};

use super::{
    DIAMOND, Drag, NAMES_WIDTH, PLAYHEAD_COLOR, ROW_HEIGHT, RULER_HEIGHT, SELECTED_COLOR, SNAP_POINTS, key_at,
    set_time, snap_to_frame,
};
use crate::state::EditorState;
use crate::timeline::curve::Interpolation;
use crate::timeline::edit::{self, KeyRef};

pub(super) fn canvas_ui(ui: &mut egui::Ui, state: &mut EditorState) {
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
