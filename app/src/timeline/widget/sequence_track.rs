//! The sequence track: with a sequence open, one block per cut above the shot's rows, in
//! sequence time on the canvas's time axis, each named after its shot (and its own look),
//! with a cut line at every cut and the edited cut outlined.
//!
//! - Double-click a block to edit that cut's shot in place: the rows below show its keys
//!   in sequence time, and edits key it.
//! - Drag a block to move the cut: it drops between the cuts nearest the pointer (a marker
//!   shows where).
//! - Drag a block's end (within [`EDGE_POINTS`]) to trim the cut: the start moves its in
//!   point, the end its out point, snapped to the sequence's frames and kept inside the
//!   shot; the cuts after it close up (a ripple trim).
//!
//! Every drag is one undo step ("Reorder cuts", "Trim cut N").

use egui::{Color32, CursorIcon, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2};

use super::{CUT_COLOR, NAMES_WIDTH, SELECTED_COLOR, SEQUENCE_TRACK_HEIGHT};
use crate::document::sequence_doc::SequenceDoc;
use crate::state::EditorState;
use crate::timeline::view::{CutDrag, CutEnd};

/// How near (points) to a block's end a drag trims instead of moving the cut.
pub const EDGE_POINTS: f32 = 6.0;

/// The block fills, in turn.
const BLOCK_FILLS: [Color32; 2] = [Color32::from_rgb(58, 86, 120), Color32::from_rgb(74, 104, 92)];

/// How the track maps time to x this frame.
#[derive(Clone, Copy)]
struct Track {
    area: Rect,
    view_start_s: f32,
    px_per_s: f32,
}

impl Track {
    fn x_of(&self, t: f32) -> f32 {
        self.area.left() + (t - self.view_start_s) * self.px_per_s
    }

    fn t_of(&self, x: f32) -> f32 {
        self.view_start_s + (x - self.area.left()) / self.px_per_s
    }
}

pub(super) fn sequence_track_ui(ui: &mut egui::Ui, state: &mut EditorState) {
    let Some(sequence) = state.session.document().sequence.clone() else {
        state.timeline.cut_rects.clear();
        return;
    };
    let size = Vec2::new(ui.available_width(), SEQUENCE_TRACK_HEIGHT);
    let (outer, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Sequence track"));
    let painter = ui.painter_at(outer);
    let area = Rect::from_min_max(Pos2::new(outer.left() + NAMES_WIDTH, outer.top()), outer.max);
    let track = Track { area, view_start_s: state.timeline.view_start_s, px_per_s: state.timeline.px_per_s };
    let rects = paint_blocks(&painter, ui.visuals(), outer, &track, &sequence);
    state.timeline.cut_rects = rects.clone();
    let pointer = response.interact_pointer_pos().or(ui.input(|i| i.pointer.hover_pos()));
    if let Some(p) = pointer.filter(|_| response.hovered() || response.dragged()) {
        let icon = match hit(&rects, p) {
            Some((_, Some(_))) => CursorIcon::ResizeHorizontal,
            Some((_, None)) => CursorIcon::Grab,
            None => CursorIcon::Default,
        };
        ui.ctx().set_cursor_icon(icon);
    }
    if response.double_clicked()
        && let Some((cut, _)) = pointer.and_then(|p| hit(&rects, p))
    {
        state.edit_cut(cut);
    }
    start_drag(&response, &track, &rects, &sequence, state);
    if response.dragged()
        && let Some(p) = pointer
    {
        continue_drag(&painter, &track, &rects, &sequence, p, state);
    }
    if response.drag_stopped() {
        finish_drag(pointer, &rects, state);
    }
}

/// The name column, each cut's block with its label, the cut lines and the edited cut's
/// outline. Returns each block's rectangle.
fn paint_blocks(
    painter: &egui::Painter,
    visuals: &egui::Visuals,
    outer: Rect,
    track: &Track,
    sequence: &SequenceDoc,
) -> Vec<Rect> {
    painter.rect_filled(outer, 2.0, visuals.extreme_bg_color);
    let names = Rect::from_min_size(outer.min, Vec2::new(NAMES_WIDTH, outer.height()));
    painter.with_clip_rect(names).text(
        names.left_center() + Vec2::new(6.0, 0.0),
        egui::Align2::LEFT_CENTER,
        format!("Sequence: {}", sequence.sequence.name),
        egui::FontId::proportional(12.0),
        visuals.strong_text_color(),
    );
    let area = track.area;
    let mut rects = Vec::new();
    for (i, (start, length)) in sequence.cut_spans_s().into_iter().enumerate() {
        let block = Rect::from_min_max(
            Pos2::new(track.x_of(start), area.top() + 3.0),
            Pos2::new(track.x_of(start + length), area.bottom() - 3.0),
        );
        rects.push(block);
        let visible = block.intersect(area);
        if visible.width() <= 0.0 {
            continue;
        }
        painter.rect_filled(visible, 3.0, BLOCK_FILLS[i % BLOCK_FILLS.len()]);
        let label = format!("{} · {}", i + 1, sequence.cut_label(i));
        painter.with_clip_rect(visible.shrink(2.0)).text(
            Pos2::new(block.left().max(area.left()) + 6.0, block.center().y),
            egui::Align2::LEFT_CENTER,
            label,
            egui::FontId::proportional(12.0),
            Color32::WHITE,
        );
        for x in [block.left(), block.right()] {
            painter
                .line_segment([Pos2::new(x, outer.top()), Pos2::new(x, outer.bottom())], Stroke::new(1.5, CUT_COLOR));
        }
        if i == sequence.editing {
            painter.rect_stroke(visible, 3.0, Stroke::new(2.0, SELECTED_COLOR), StrokeKind::Inside);
        }
    }
    rects
}

/// The cut under `p`, and the end of it `p` is on (within [`EDGE_POINTS`]), if any. Where
/// two cuts meet, the pointer's side of the cut line picks the end: left of it the out
/// point of the cut before, right of it the in point of the cut after.
fn hit(rects: &[Rect], p: Pos2) -> Option<(usize, Option<CutEnd>)> {
    let mut nearest: Option<(f32, usize, CutEnd)> = None;
    for (i, r) in rects.iter().enumerate() {
        if p.y < r.top() - 3.0 || p.y > r.bottom() + 3.0 {
            continue;
        }
        for (x, end) in [(r.left(), CutEnd::In), (r.right(), CutEnd::Out)] {
            let distance = (p.x - x).abs();
            let on_its_side = match end {
                CutEnd::In => p.x >= x,
                CutEnd::Out => p.x <= x,
            };
            let rank = distance - if on_its_side { 0.01 } else { 0.0 };
            if distance <= EDGE_POINTS && nearest.is_none_or(|(best, _, _)| rank < best) {
                nearest = Some((rank, i, end));
            }
        }
    }
    if let Some((_, i, end)) = nearest {
        return Some((i, Some(end)));
    }
    rects.iter().position(|r| r.contains(p)).map(|i| (i, None))
}

/// A drag that starts on a block's end trims it; on its body it moves the cut.
fn start_drag(
    response: &egui::Response,
    track: &Track,
    rects: &[Rect],
    sequence: &SequenceDoc,
    state: &mut EditorState,
) {
    let press = response.ctx.input(|i| i.pointer.press_origin());
    let (true, Some(p)) = (response.drag_started(), press) else { return };
    let Some((cut, end)) = hit(rects, p) else { return };
    state.session.end_gesture();
    state.timeline.cut_drag = Some(match end {
        Some(end) => {
            let c = &sequence.sequence.cuts[cut];
            let out_s = c.out_s.unwrap_or(sequence.cut_shot(cut).duration_s);
            CutDrag::Trim { cut, end, in_s: c.in_s, out_s, grab_s: track.t_of(p.x) }
        }
        None => CutDrag::Move { cut },
    });
}

/// Where a moved cut drops with the pointer at `x`: the number of the other cuts whose
/// middle lies left of it.
fn drop_index(rects: &[Rect], moving: usize, x: f32) -> usize {
    rects.iter().enumerate().filter(|(i, r)| *i != moving && r.center().x < x).count()
}

fn continue_drag(
    painter: &egui::Painter,
    track: &Track,
    rects: &[Rect],
    sequence: &SequenceDoc,
    p: Pos2,
    state: &mut EditorState,
) {
    match state.timeline.cut_drag.clone() {
        Some(CutDrag::Trim { cut, end, in_s, out_s, grab_s }) => {
            let fps = sequence.sequence.frame_rate;
            let moved_s = ((track.t_of(p.x) - grab_s) * fps).round() / fps;
            let (new_in, new_out) = match end {
                CutEnd::In => (in_s + moved_s, out_s),
                CutEnd::Out => (in_s, out_s + moved_s),
            };
            state.session.edit_sequence(&format!("Trim cut {}", cut + 1), |s| s.trim(cut, new_in, new_out, 1.0 / fps));
            state.sync_shown();
        }
        Some(CutDrag::Move { cut }) => {
            let to = drop_index(rects, cut, p.x);
            let others: Vec<&Rect> = rects.iter().enumerate().filter(|(i, _)| *i != cut).map(|(_, r)| r).collect();
            let x = match others.get(to) {
                Some(r) => r.left(),
                None => others.last().map_or(track.area.left(), |r| r.right()),
            };
            let r = rects[cut];
            painter.rect_stroke(
                r.translate(Vec2::new(p.x - r.center().x, 0.0)),
                3.0,
                Stroke::new(1.5, SELECTED_COLOR),
                StrokeKind::Inside,
            );
            painter.line_segment(
                [Pos2::new(x, r.top() - 3.0), Pos2::new(x, r.bottom() + 3.0)],
                Stroke::new(3.0, SELECTED_COLOR),
            );
        }
        None => {}
    }
}

/// A moved cut drops where the pointer is; the drag's edits are one undo step.
fn finish_drag(pointer: Option<Pos2>, rects: &[Rect], state: &mut EditorState) {
    if let (Some(CutDrag::Move { cut }), Some(p)) = (state.timeline.cut_drag.clone(), pointer) {
        let to = drop_index(rects, cut, p.x);
        if to != cut {
            state.session.edit_sequence("Reorder cuts", |s| s.move_cut(cut, to));
            state.sync_shown();
        }
    }
    state.timeline.cut_drag = None;
    state.session.end_gesture();
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blocks() -> Vec<Rect> {
        [(0.0, 100.0), (100.0, 250.0), (250.0, 300.0)]
            .iter()
            .map(|&(a, b)| Rect::from_min_max(Pos2::new(a, 0.0), Pos2::new(b, 20.0)))
            .collect()
    }

    #[test]
    fn a_press_on_a_block_moves_it_and_on_its_ends_trims_them() {
        let rects = blocks();
        assert_eq!(hit(&rects, Pos2::new(50.0, 10.0)), Some((0, None)));
        assert_eq!(hit(&rects, Pos2::new(2.0, 10.0)), Some((0, Some(CutEnd::In))));
        assert_eq!(hit(&rects, Pos2::new(97.0, 10.0)), Some((0, Some(CutEnd::Out))));
        assert_eq!(hit(&rects, Pos2::new(102.0, 10.0)), Some((1, Some(CutEnd::In))), "past the cut: the next start");
        assert_eq!(hit(&rects, Pos2::new(304.0, 10.0)), Some((2, Some(CutEnd::Out))));
        assert_eq!(hit(&rects, Pos2::new(320.0, 10.0)), None);
    }

    #[test]
    fn a_moved_cut_drops_among_the_others_by_their_middles() {
        let rects = blocks();
        assert_eq!(drop_index(&rects, 0, 10.0), 0, "not past the others' middles: stays");
        assert_eq!(drop_index(&rects, 0, 200.0), 1, "past the second's middle");
        assert_eq!(drop_index(&rects, 0, 299.0), 2, "past both: last");
        assert_eq!(drop_index(&rects, 2, 20.0), 0, "the last to the front");
    }
}
